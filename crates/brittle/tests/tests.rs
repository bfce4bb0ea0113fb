//! Integration tests, built as one binary (see `autotests = false` in Cargo.toml).

mod common;

mod checkpoint;
mod cli;
mod corpus;
mod crack_paths;
mod golden;
mod loadings;
mod pictures;
mod run_folder;
mod sweep;
mod timestep;
mod vtk;
