//! `brittle`: the command line, outputs, pictures, sweeps and analysis of the
//! 2D discrete element model of *Fragmentation of a circular disc by
//! projectiles* (Behera, Kun, McNamara, Herrmann). The model and its time step
//! are the `brittle-core` crate; its modules are re-exported here under their
//! old paths (`brittle::sim`, `brittle::config`, …).
//!
//! The pipeline: [`lattice`] → [`bodies`] and [`beam`] → [`neighbors`] and
//! [`contact`] → [`integrator`] → breaking ([`beam`]'s rule, [`sim`]'s stage) → [`fragments`] (all
//! in `brittle-core`) → [`cracks`] → [`output`], [`analysis`]. [`run`] is one
//! run with its folder, [`checkpoint`] its exact restart, [`sweep`] many runs.
//! Units are cgs throughout (cm, g, s, dyne, erg).
#![warn(missing_docs)]

pub use brittle_core::{
    beam, bed, bodies, config, contact, fingerprint, fragments, geometry, integrator, lattice,
    loading, neighbors, rng, sim, timestep,
};

pub mod analysis;
pub mod checkpoint;
pub mod cracks;
pub mod error;
pub mod files;
pub mod keys;
pub mod material;
pub mod options;
pub mod output;
pub mod render;
pub mod result;
pub mod run;
pub mod study;
pub mod sweep;

/// The crate version, written into every summary.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
