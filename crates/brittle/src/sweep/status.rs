//! `brittle sweep --status`: how far a sweep folder is, radius by radius,
//! and how long the rest will take.

use super::{Job, cost_weight};
use crate::output::read::{check_run_folder, read_summary};
use std::path::Path;

/// How far a sweep folder is with the jobs of one radius.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiusStatus {
    /// Disc radius (cm).
    pub radius: f64,
    /// Jobs of this radius in the plan (or shard).
    pub planned: usize,
    /// Of those, runs whose folder is finished.
    pub finished: usize,
    /// Sum of their `wall_seconds` (s), as measured by whatever ran them.
    pub wall_seconds: f64,
    /// Estimated run time of the missing runs (s, summed over runs): their
    /// number times the median `wall_seconds` of this radius's finished
    /// runs, or, with none finished yet, the median over the finished runs
    /// of all radii of `wall_seconds` / R³, times R³ ([`cost_weight`]).
    /// The median, not the mean: a run whose process was stopped for a
    /// while (a suspended machine, a paused job) has a wall time that says
    /// nothing about the others. `None` with nothing finished anywhere.
    pub seconds_left: Option<f64>,
    /// Folders under a run's name whose files do not parse, each named by
    /// its error: not finished (the sweep runs them again).
    pub damaged: Vec<String>,
}

/// How much of a run folder [`status`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Check {
    /// Every file the analysis reads ([`check_run_folder`]), as [`super::sweep()`]
    /// decides what is finished: for `--status`.
    Whole,
    /// Only `summary.json` (its wall time): for the estimate a sweep prints
    /// after each run, which would otherwise read every fragment table of
    /// the folder after every run.
    Summary,
}

/// What `sweep_dir` holds of `jobs`, per radius (ascending). A job counts
/// as finished when its folder's files parse, as far as `check` reads them;
/// reads only.
pub fn status(jobs: &[Job], sweep_dir: &Path, check: Check) -> Vec<RadiusStatus> {
    let mut radii: Vec<f64> = jobs.iter().map(|j| j.radius).collect();
    radii.sort_by(f64::total_cmp);
    radii.dedup();
    // Per job: whether its folder is finished, its wall time, and why not
    // if its folder is there but damaged.
    let state = |job: &Job| -> (bool, Option<f64>, Option<String>) {
        let dir = sweep_dir.join("runs").join(job.name());
        if !dir.is_dir() {
            return (false, None, None);
        }
        let summary = match check {
            Check::Whole => check_run_folder(&dir).map(|r| r.0),
            Check::Summary => read_summary(&dir),
        };
        match summary {
            Ok(s) => (true, Some(s.wall_seconds), None),
            Err(e) => (false, None, Some(e.to_string())),
        }
    };
    let per_radius: Vec<(RadiusStatus, Vec<f64>)> = radii
        .iter()
        .map(|&radius| {
            let states: Vec<(bool, Option<f64>, Option<String>)> = jobs
                .iter()
                .filter(|j| j.radius == radius)
                .map(state)
                .collect();
            let walls: Vec<f64> = states.iter().filter_map(|s| s.1).collect();
            let status = RadiusStatus {
                radius,
                planned: states.len(),
                finished: states.iter().filter(|s| s.0).count(),
                wall_seconds: walls.iter().sum(),
                seconds_left: None,
                damaged: states.iter().filter_map(|s| s.2.clone()).collect(),
            };
            (status, walls)
        })
        .collect();
    // Wall time per unit of cost over every timed run, for radii without any.
    let per_cost: Vec<f64> = per_radius
        .iter()
        .flat_map(|(s, walls)| walls.iter().map(|w| w / cost_weight(s.radius)))
        .collect();
    let per_cost = median(per_cost);
    per_radius
        .into_iter()
        .map(|(mut s, walls)| {
            let missing = (s.planned - s.finished) as f64;
            s.seconds_left = median(walls)
                .or(per_cost.map(|c| c * cost_weight(s.radius)))
                .map(|per_run| missing * per_run);
            s
        })
        .collect()
}

/// Wall time left (s) with `workers` runs at once: the missing runs'
/// estimated run time ([`RadiusStatus::seconds_left`]) summed over the radii
/// and shared among the workers. Runs under way count as missing, so near
/// the end of a sweep this is high by up to one run. `None` while a radius
/// has no estimate (nothing finished anywhere).
pub fn time_left(status: &[RadiusStatus], workers: usize) -> Option<f64> {
    let run_time = status
        .iter()
        .try_fold(0.0, |t, s| Some(t + s.seconds_left?))?;
    Some(run_time / workers.max(1) as f64)
}

/// The median of `values` (the mean of the middle two for an even count);
/// `None` when empty.
pub(super) fn median(mut values: Vec<f64>) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(values[n / 2]),
        _ => Some(0.5 * (values[n / 2 - 1] + values[n / 2])),
    }
}

/// A duration for people: "45 s", "12 min", "3.4 h".
pub fn human_duration(seconds: f64) -> String {
    if seconds < 90.0 {
        format!("{seconds:.0} s")
    } else if seconds < 5400.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}
