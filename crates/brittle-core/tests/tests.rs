//! The core's integration tests, built as one binary (see `autotests =
//! false` in Cargo.toml): the model against analytic results, conservation
//! laws and independent libraries, without the command line.

mod common;

mod breaking;
mod conservation;
mod material;
mod overlap;
mod platens;
mod reference;
mod specimens;
mod timestep;
mod voronoi;
