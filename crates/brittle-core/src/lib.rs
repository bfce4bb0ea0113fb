//! `brittle-core`: the model of *Fragmentation of a circular disc by
//! projectiles* (Behera, Kun, McNamara, Herrmann) and its time step, without
//! any output, picture or command line (those are the `brittle` crate).
//!
//! A disc is a tessellation of rigid convex Voronoi polygons (the vectorizable
//! random lattice, cut to a disc) glued by elastic Euler–Bernoulli (or
//! Timoshenko) beams along their shared sides. Beams break when stretched or
//! bent too far; polygons that overlap repel with a force proportional to the
//! overlap area, with damping and Coulomb friction. A loading ([`loading`]:
//! projectile, plate, collision, explosion) gives the disc its energy, and
//! velocity Verlet (the default) or the paper's 6-value Gear
//! predictor–corrector follows every polygon. Fragments are the
//! connected components of intact beams. Units are cgs throughout (cm, g, s,
//! dyne, erg).
//!
//! The pipeline, one module each: [`config`] → [`lattice`] → [`bodies`] and
//! [`beam`] → [`neighbors`] and [`contact`] (with [`bed`]) → [`integrator`] →
//! breaking (the rule in [`beam`], the stage in `sim/breaking.rs`) →
//! [`fragments`]. [`sim::Simulation::step`] is the time step, as
//! named and timed stages ([`sim::StageSeconds`]): predict → neighbours → beams →
//! contacts → gather → correct → breaks → ledger. [`timestep`] bounds Δt,
//! [`fingerprint`] names the build's arithmetic. The physics is `MODEL.md`.
//!
//! What a caller needs most is re-exported here:
//!
//! ```
//! use brittle_core::{Config, Simulation};
//!
//! let cfg = Config { radius: 5.0, energy: 1.0e7, ..Config::default() };
//! let mut sim = Simulation::new(&cfg).unwrap();
//! while !sim.finished() {
//!     sim.step();
//! }
//! let (fragments, _) = sim.fragments();
//! assert!(fragments.len() > 1 && sim.breaks().len() > 0);
//! ```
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
pub mod material;
pub mod neighbors;
pub mod outline;
pub mod rng;
pub mod sim;
pub mod timestep;

pub use beam::BreakMode;
pub use config::{Config, ConfigError, Integrator};
pub use fragments::Fragment;
pub use sim::{BlowUp, BreakEvent, EnergyBalance, ResumeError, SavedSim, Simulation, State};

/// Any error of the core, for a caller that wants one type. Each function
/// returns its own, precise one (a configuration can only be refused, a
/// step can only blow up, a checkpoint can only not fit), and `?` turns it
/// into this. An outline's fault ([`outline::OutlineError`]) reaches a
/// caller inside the [`ConfigError`] that names its key.
///
/// ```
/// use brittle_core::{Config, Error, Simulation};
///
/// fn steps(cfg: &Config) -> Result<u64, Error> {
///     let mut sim = Simulation::new(cfg)?;
///     sim.step();
///     sim.check_health()?;
///     Ok(sim.steps())
/// }
/// let bad = Config { radius: -1.0, ..Config::default() };
/// assert!(matches!(steps(&bad), Err(Error::Config(e)) if e.key == "radius"));
/// ```
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A key's value is not allowed ([`Config::validate`]).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The run became numerically unstable ([`Simulation::check_health`]).
    #[error(transparent)]
    BlowUp(#[from] BlowUp),
    /// A saved state does not fit the simulation it is restored into.
    #[error(transparent)]
    Resume(#[from] ResumeError),
    /// A static solve of the lattice failed ([`material::static_solve`]).
    #[error(transparent)]
    Solve(#[from] material::SolveError),
}
