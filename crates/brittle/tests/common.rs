//! Shared helpers of the command line's tests; the fixtures both crates'
//! tests use (lattices, a quick configuration, Python) are `brittle_fixtures`.

pub use brittle_fixtures::{python_has, small_impact};

/// The fields of summary.json that a clock sets: they differ between
/// identical runs, so comparisons of runs leave them out.
pub const CLOCK_KEYS: [&str; 3] = ["wall_seconds", "polygon_steps_per_second", "stage_seconds"];

/// `summary.json`'s counts over the steps one process took, like the clock
/// (the bonded-side law's `bed_counts`, present with `bonded_overlap =
/// "bed"` only): a run resumed from a checkpoint counts from there.
pub const PROCESS_KEYS: [&str; 1] = ["bed_counts"];

/// Run the `brittle` binary with `args` in `cwd`.
pub fn brittle(args: &[&str], cwd: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("runs")
}
