//! Run policy: how a run is carried out (threads, checkpoints, resuming)
//! and which files it writes ([`RunOptions`]), and when it takes its
//! snapshots ([`Schedule`]). None of it changes a run's results; the run
//! itself is [`crate::run`], its files [`crate::output`].

use crate::config::ConfigError;
use crate::cracks::paths::PathOptions;
use serde::Serialize;

/// How a run is carried out and which files it writes. None of it changes
/// the run's results.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct RunOptions {
    /// Worker threads of the time step (results are bit-identical for any number).
    pub threads: usize,
    /// Simulated times (s) of snapshots.
    pub snapshots: Vec<f64>,
    /// A snapshot every this many seconds, from t = 0.
    pub snapshot_every: Option<f64>,
    /// SVG copies of the snapshots.
    pub svg: bool,
    /// The ParaView series (`vtk/series.pvd`); without snapshot times it takes
    /// one every [`DEFAULT_VTK_EVERY`].
    pub vtk: bool,
    /// α, half-width of the radial and transverse crack classes (degrees).
    pub crack_angle_deg: f64,
    /// How broken sides are joined into crack paths.
    pub crack_paths: PathOptions,
    /// Write only [`crate::output::LEAN_FILES`], what `brittle analyze` reads (a study's
    /// runs: ~10–150 kB each instead of ~2 MB).
    pub lean: bool,
    /// Write a checkpoint every this much simulated time (s), from which a
    /// killed run goes on exactly ([`crate::checkpoint`]).
    pub checkpoint_every: Option<f64>,
    /// Only go on from a checkpoint: fail if there is none to go on from
    /// (`brittle run --resume`). Without it a run still goes on from a
    /// checkpoint of its own configuration and outputs when there is one.
    pub resume_only: bool,
}

/// Snapshot interval (s) of `--vtk` when no snapshot times are given.
pub const DEFAULT_VTK_EVERY: f64 = 2.5e-4;

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            threads: 1,
            snapshots: vec![],
            snapshot_every: None,
            svg: false,
            vtk: false,
            crack_angle_deg: 30.0,
            crack_paths: PathOptions::default(),
            lean: false,
            checkpoint_every: None,
            resume_only: false,
        }
    }
}

impl RunOptions {
    /// Check the values; errors name the flag.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |key: &str, value: String, allowed: &str| ConfigError {
            key: key.into(),
            value,
            allowed: allowed.into(),
        };
        if let Some(t) = self.snapshots.iter().find(|t| !t.is_finite() || **t < 0.0) {
            return Err(bad(
                "--snapshots",
                t.to_string(),
                "finite times ≥ 0 s, comma-separated",
            ));
        }
        if let Some(d) = self.snapshot_every
            && !(d.is_finite() && d > 0.0)
        {
            return Err(bad(
                "--snapshot-every",
                d.to_string(),
                "a finite interval > 0 s",
            ));
        }
        if self.threads == 0 || self.threads > 1024 {
            return Err(bad(
                "--threads",
                self.threads.to_string(),
                "between 1 and 1024",
            ));
        }
        if self.lean && (!self.snapshots.is_empty() || self.snapshot_every.is_some() || self.vtk) {
            return Err(bad(
                "--lean",
                "with snapshots or --vtk".into(),
                "a run without snapshots (a lean folder keeps only config.toml, summary.json and fragments.csv, and observations.csv with observe_per_radius)",
            ));
        }
        if !(self.crack_angle_deg > 0.0 && self.crack_angle_deg <= 45.0) {
            return Err(bad(
                "--crack-angle-deg",
                self.crack_angle_deg.to_string(),
                "an angle in (0, 45] degrees",
            ));
        }
        let p = &self.crack_paths;
        for (key, v, ok, allowed) in [
            (
                "--crack-zone",
                p.zone_radius,
                p.zone_radius >= 0.0,
                "a radius ≥ 0 cm",
            ),
            (
                "--crack-turn-deg",
                p.max_turn_deg,
                (0.0..=90.0).contains(&p.max_turn_deg),
                "an angle in [0, 90] degrees",
            ),
            (
                "--crack-min-length",
                p.min_length,
                p.min_length >= 0.0,
                "a length ≥ 0 cm",
            ),
            (
                "--crack-direction-length",
                p.direction_length,
                p.direction_length > 0.0,
                "a length > 0 cm",
            ),
        ] {
            if !(v.is_finite() && ok) {
                return Err(bad(key, v.to_string(), allowed));
            }
        }
        if let Some(d) = self.checkpoint_every
            && !(d.is_finite() && d > 0.0)
        {
            return Err(bad(
                "--checkpoint-every",
                d.to_string(),
                "a finite interval of simulated time > 0 s",
            ));
        }
        Ok(())
    }

    /// What of these options shapes the run folder: all but the threads
    /// and the checkpoint policy. A checkpoint is taken up only by a run
    /// whose outputs are the same.
    pub fn outputs(&self) -> RunOptions {
        RunOptions {
            threads: 1,
            checkpoint_every: None,
            resume_only: false,
            ..self.clone()
        }
    }

    /// The snapshot schedule of these options for time step `dt` (s).
    pub fn schedule(&self, dt: f64) -> Schedule {
        let mut explicit = self.snapshots.clone();
        explicit.sort_by(f64::total_cmp);
        explicit.dedup();
        let every = self
            .snapshot_every
            .or((self.vtk && self.snapshots.is_empty()).then_some(DEFAULT_VTK_EVERY));
        Schedule {
            explicit,
            next: 0,
            every,
            next_every: 0,
            dt,
        }
    }
}

/// When to take snapshots: at the step nearest each requested time.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Schedule {
    explicit: Vec<f64>,
    next: usize,
    every: Option<f64>,
    next_every: u64,
    dt: f64,
}

impl Schedule {
    /// Whether a snapshot is due at time `t` (s); consumes every request it answers.
    pub fn due(&mut self, t: f64) -> bool {
        let half = 0.5 * self.dt;
        let mut due = false;
        while self.next < self.explicit.len() && self.explicit[self.next] <= t + half {
            self.next += 1;
            due = true;
        }
        if let Some(d) = self.every {
            while self.next_every as f64 * d <= t + half {
                self.next_every += 1;
                due = true;
            }
        }
        due
    }
}
