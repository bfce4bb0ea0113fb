//! Integration tests, built as one binary (see `autotests = false` in Cargo.toml).

mod common;

mod breaking;
mod checkpoint;
mod cli;
mod conservation;
mod corpus;
mod crack_paths;
mod golden;
mod loadings;
mod overlap;
mod pictures;
mod reference;
mod run_folder;
mod sweep;
mod timestep;
mod voronoi;
mod vtk;
