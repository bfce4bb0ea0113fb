//! What a finished run found, computed from its simulation without writing
//! anything: the fragments, the cracks and crack paths, and the summary. A
//! run folder is this value written out ([`crate::output::write_run`]);
//! Python gets the summary from it too (`Simulation.summary()`).

use crate::cracks::paths::{CrackInput, Paths};
use crate::cracks::{Crack, crack_input, cracks, summarize};
use crate::fragments::Fragment;
use crate::options::RunOptions;
use crate::output::Summary;
use crate::sim::Simulation;

/// The result of a run: everything its folder's files are written from.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Fragments, largest first.
    pub fragments: Vec<Fragment>,
    /// The fragment of each polygon (index into `fragments`).
    pub fragment_of: Vec<usize>,
    /// The broken beams as cracks, classed at `opts.crack_angle_deg`.
    pub cracks: Vec<Crack>,
    /// The broken sides, impact point and single-polygon fragments the
    /// crack paths are found from.
    pub crack_input: CrackInput,
    /// The crack paths.
    pub paths: Paths,
    /// A platen test's binned record (platens.csv); `None` otherwise.
    pub platen_rows: Option<Vec<crate::loading::platens::PlatenRow>>,
    /// summary.json.
    pub summary: Summary,
}

impl RunResult {
    /// The result of `sim` as it stands, with the crack options of `opts`,
    /// for a run that took `n_snapshots` snapshots and `wall_seconds` (s).
    pub fn of(
        sim: &Simulation,
        opts: &RunOptions,
        n_snapshots: usize,
        wall_seconds: f64,
    ) -> RunResult {
        let (fragments, fragment_of) = sim.fragments();
        let crack_list = cracks(sim, opts.crack_angle_deg.to_radians());
        let sizes: Vec<usize> = fragments.iter().map(|f| f.polygons.len()).collect();
        let input = crack_input(sim, &fragment_of, &sizes);
        let paths = input.paths(opts.crack_angle_deg, &opts.crack_paths);
        let (platen_rows, platens) = sim.platen_test().unzip();
        let mut summary = Summary::of(
            sim,
            &fragments,
            summarize(&crack_list, opts.crack_angle_deg),
            input.summary(&paths, opts.crack_angle_deg, opts.crack_paths),
            n_snapshots,
            wall_seconds,
        );
        summary.platens = platens;
        RunResult {
            fragments,
            fragment_of,
            cracks: crack_list,
            crack_input: input,
            paths,
            platen_rows,
            summary,
        }
    }
}
