//! `brittle-core`: the model of *Fragmentation of a circular disc by
//! projectiles* (Behera, Kun, McNamara, Herrmann) and its time step, without
//! any output, picture or command line (those are the `brittle` crate).
//!
//! A disc is a tessellation of rigid convex Voronoi polygons (the vectorizable
//! random lattice, cut to a disc) glued by elastic Euler–Bernoulli (or
//! Timoshenko) beams along their shared sides. Beams break when stretched or
//! bent too far; polygons that overlap repel with a force proportional to the
//! overlap area, with damping and Coulomb friction. A loading ([`loading`]:
//! projectile, plate, collision, explosion) gives the disc its energy, and a
//! 6-value Gear predictor–corrector follows every polygon. Fragments are the
//! connected components of intact beams. Units are cgs throughout (cm, g, s,
//! dyne, erg).
//!
//! The pipeline, one module each: [`config`] → [`lattice`] → [`bodies`] and
//! [`beam`] → [`neighbors`] and [`contact`] → [`integrator`] → breaking (in
//! [`beam`]) → [`fragments`]. [`sim::Simulation::step`] is the time step, as
//! named and timed stages ([`sim::StageSeconds`]): predict → neighbours → beams →
//! contacts → gather → correct → breaks → ledger. [`timestep`] bounds Δt,
//! [`fingerprint`] names the build's arithmetic. The physics is `MODEL.md`.
#![warn(missing_docs)]

pub mod beam;
pub mod bed;
pub mod bodies;
pub mod config;
pub mod contact;
pub mod fingerprint;
pub mod fragments;
pub mod geometry;
pub mod integrator;
pub mod lattice;
pub mod loading;
pub mod neighbors;
pub mod rng;
pub mod sim;
pub mod timestep;
