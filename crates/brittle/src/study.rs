//! The study folder: what a sweep leaves and an analysis reads, apart from
//! how the runs were made. `DIR/runs/<name>/` are the finished runs,
//! `DIR/runs/<name>.failed.json` the failed ones ([`FailureRecord`]),
//! `DIR/runs.csv` their table ([`RunRow`], rebuilt from the folders under a
//! lock), `DIR/fingerprint.toml` the arithmetic of the build that made them
//! ([`FolderFingerprint`]). [`crate::sweep`] writes it, [`crate::analysis`]
//! and [`crate::analysis::compare`] read it.

use crate::config::{Config, ConfigError, Control};
use crate::error::RunError;
use crate::files::write_atomic;
use crate::output::Summary;
use crate::output::read::{Frag, check_run_folder};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// Disc radius (cm).
    pub radius: f64,
    /// What `value` is: E_0, or the loading's speed or strain rate.
    pub control: Control,
    /// E_0 (erg), a speed (cm/s) or a strain rate (1/s), as `control` says.
    pub value: f64,
    /// Seed.
    pub seed: u64,
}

/// The order of runs in `runs.csv` and in the analysis: radius, then the
/// sweep point (what was given, then its value), then seed. One function
/// for finished rows ([`RunRow::order`]) and failure records alike.
pub(crate) fn run_order(
    (ra, ca, va, sa): (f64, Control, f64, u64),
    (rb, cb, vb, sb): (f64, Control, f64, u64),
) -> std::cmp::Ordering {
    ra.total_cmp(&rb)
        .then((ca as u8).cmp(&(cb as u8)))
        .then(va.total_cmp(&vb))
        .then(sa.cmp(&sb))
}

/// The tag of a run's name that says what its value is: `E` (erg), `v`
/// (the plate's speed), `V` (the collision's), `rate` (the strain rate).
pub(crate) fn name_tag(control: Control) -> &'static str {
    match control {
        Control::Energy => "E",
        Control::ImpactSpeed => "v",
        Control::CollisionSpeed => "V",
        Control::StrainRate => "rate",
    }
}

/// What a run's folder name (`R20_v1.5e2_seed1`, or a failure record's)
/// says its value is; `None` for a name of another shape.
pub(crate) fn control_of_name(name: &str) -> Option<Control> {
    let (_, rest) = name.strip_prefix('R')?.split_once('_')?;
    // Longest tag first: "rate" before the one-letter ones.
    [
        Control::StrainRate,
        Control::Energy,
        Control::ImpactSpeed,
        Control::CollisionSpeed,
    ]
    .into_iter()
    .find(|&c| {
        rest.strip_prefix(name_tag(c))
            .is_some_and(|v| v.starts_with(|ch: char| ch.is_ascii_digit()))
    })
}

impl Job {
    /// Its place in [`run_order`].
    pub(crate) fn order_key(&self) -> (f64, Control, f64, u64) {
        (self.radius, self.control, self.value, self.seed)
    }

    /// An energy sweep's run: E_0 = `energy` (erg).
    pub fn of_energy(radius: f64, energy: f64, seed: u64) -> Job {
        Job {
            radius,
            control: Control::Energy,
            value: energy,
            seed,
        }
    }

    /// The run folder's name: `R<radius>_E<energy>_seed<seed>`, with
    /// `v<speed>` for the plate's impact speed, `V<speed>` for the
    /// collision's speed, `rate<ε̇>` for the explosion's strain rate in place
    /// of the energy.
    pub fn name(&self) -> String {
        let tag = name_tag(self.control);
        format!("R{}_{tag}{:e}_seed{}", self.radius, self.value, self.seed)
    }

    /// The run's configuration: `base` with this radius, control value and seed.
    pub fn config(&self, base: &Config) -> Config {
        Config {
            radius: self.radius,
            seed: self.seed,
            ..base.with_control(self.control, self.value)
        }
    }
}

/// One row of `runs.csv`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
pub struct RunRow {
    /// Disc radius (cm).
    pub radius: f64,
    /// Projectile energy E_0 (erg).
    pub energy: f64,
    /// Seed.
    pub seed: u64,
    /// m_tot (g).
    pub total_mass: f64,
    /// Number of fragments.
    pub n_fragments: usize,
    /// Largest fragment (g).
    pub m_max: f64,
    /// Second-largest fragment (g).
    pub m_second: f64,
    /// M1 (g).
    #[serde(rename = "M1")]
    pub m1: f64,
    /// M2 (g²).
    #[serde(rename = "M2")]
    pub m2: f64,
    /// E_d (erg).
    pub cracking_energy: f64,
    /// Run folder, relative to the sweep folder.
    pub dir: String,
    /// Broken beams.
    pub n_broken: usize,
    /// Simulated time (s).
    pub duration: f64,
    /// Energy-ledger error at the end (erg).
    pub energy_error: f64,
    /// Projectile mass M_p (g).
    pub projectile_mass: f64,
    /// The time step Δt taken (s); 0 for runs older than the field.
    #[serde(default)]
    pub time_step: f64,
    /// What the run was given: `energy`, or the loading's `impact_speed`,
    /// `collision_speed` or `strain_rate` (a sweep over speeds or strain
    /// rates; E_0 then differs a little from seed to seed with m_tot).
    #[serde(default)]
    pub control: Control,
    /// Its value: E_0 (erg; then equal to `energy`), a speed (cm/s) or a
    /// strain rate (1/s). Runs of one sweep point share it.
    #[serde(default)]
    pub control_value: f64,
    /// Wall-clock time of the run (s), from its summary.json; not a column
    /// of runs.csv, which stays the same for the same runs.
    #[serde(skip_serializing, default)]
    pub wall_seconds: f64,
    /// `finished` (a run folder), or `failed` (a failure record, the
    /// observables empty).
    #[serde(default = "finished")]
    pub status: String,
    /// Why it failed; empty when finished.
    #[serde(default)]
    pub failure: String,
}

pub(crate) fn finished() -> String {
    "finished".into()
}

impl RunRow {
    /// The value the runs of one sweep point share: E_0 for an energy
    /// sweep (`energy`, which the analysis may have made a share of the
    /// whole, as for a collision's disc), else `control_value`.
    pub fn point(&self) -> (Control, f64) {
        match self.control {
            Control::Energy => (Control::Energy, self.energy),
            c => (c, self.control_value),
        }
    }

    /// The order of `runs.csv` and of the analysis: radius, then the sweep
    /// point ([`RunRow::point`]), then seed.
    pub fn order(a: &RunRow, b: &RunRow) -> std::cmp::Ordering {
        let key = |r: &RunRow| {
            let (c, v) = r.point();
            (r.radius, c, v, r.seed)
        };
        run_order(key(a), key(b))
    }
}

/// A failed run's record, `DIR/runs/<name>.failed.json`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct FailureRecord {
    /// Disc radius (cm).
    pub radius: f64,
    /// What `energy` is: E_0 itself (left out), or a speed or strain rate
    /// the run was given.
    #[serde(default, skip_serializing_if = "Control::is_energy")]
    pub control: Control,
    /// E_0 (erg), or the speed (cm/s) or strain rate (1/s) of `control`.
    pub energy: f64,
    /// Seed.
    pub seed: u64,
    /// The error, as `brittle run` prints it.
    pub failure: String,
}

impl FailureRecord {
    /// The job that failed.
    pub(crate) fn job(&self) -> Job {
        Job {
            radius: self.radius,
            control: self.control,
            value: self.energy,
            seed: self.seed,
        }
    }
}

/// Where a job's failure record lives.
pub(crate) fn failure_path(runs: &Path, job: &Job) -> PathBuf {
    runs.join(format!("{}{FAILED_SUFFIX}", job.name()))
}

pub(crate) const FAILED_SUFFIX: &str = ".failed.json";

/// The failure records under `sweep_dir/runs`.
pub fn failed_runs(sweep_dir: &Path) -> std::io::Result<Vec<FailureRecord>> {
    let runs = sweep_dir.join("runs");
    let mut out = Vec::new();
    if runs.is_dir() {
        for entry in std::fs::read_dir(&runs)? {
            let path = entry?.path();
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
            if !name.is_some_and(|n| n.ends_with(FAILED_SUFFIX) && !n.starts_with('.')) {
                continue;
            }
            if let Some(r) = std::fs::read_to_string(&path)
                .ok()
                .and_then(|t| serde_json::from_str::<FailureRecord>(&t).ok())
            {
                out.push(r);
            }
        }
    }
    Ok(out)
}

impl RunRow {
    /// The `runs.csv` row of a finished run folder `dir` (relative to the
    /// sweep folder) with the summary `s`: the only way a finished row is
    /// made. Its observables are the summary's fields of the same names
    /// (`energy_error` is `energy_balance.error`, `control_value` is
    /// [`Summary::control_value`]); a flat struct rather than the summary's
    /// fields `#[serde(flatten)]`ed in, because the csv crate cannot write a
    /// flattened struct (rust-csv issues 155, 305). A test holds the two
    /// together: every field of both has the same value.
    pub fn of(s: &Summary, dir: String) -> RunRow {
        RunRow {
            radius: s.radius,
            energy: s.energy,
            seed: s.seed,
            total_mass: s.total_mass,
            n_fragments: s.n_fragments,
            m_max: s.m_max,
            m_second: s.m_second,
            m1: s.m1,
            m2: s.m2,
            cracking_energy: s.cracking_energy,
            dir,
            n_broken: s.n_broken,
            duration: s.duration,
            energy_error: s.energy_balance.error,
            projectile_mass: s.projectile_mass,
            time_step: s.time_step,
            control: s.control,
            control_value: s.control_value(),
            wall_seconds: s.wall_seconds,
            status: finished(),
            failure: String::new(),
        }
    }
}

/// What the run folders under a sweep folder's `runs/` hold.
pub struct RunScan {
    /// The finished runs, sorted by radius, sweep point, seed, with their
    /// fragments and summary.
    pub finished: Vec<(RunRow, Vec<Frag>, Summary)>,
    /// The folders under a run's final name whose files do not parse
    /// ([`check_run_folder`]), each error naming the file: not finished,
    /// so a sweep runs them again.
    pub damaged: Vec<RunError>,
}

/// Read every run folder under `sweep_dir/runs` ([`check_run_folder`]).
pub fn scan_runs(sweep_dir: &Path) -> std::io::Result<RunScan> {
    let runs = sweep_dir.join("runs");
    let (mut finished, mut damaged) = (Vec::new(), Vec::new());
    if runs.is_dir() {
        let mut names: Vec<String> = Vec::new();
        for entry in std::fs::read_dir(&runs)? {
            let entry = entry?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if !name.starts_with('.') && entry.path().is_dir() {
                names.push(name);
            }
        }
        names.sort();
        for name in names {
            match check_run_folder(&runs.join(&name)) {
                Ok((s, frags)) => finished.push((RunRow::of(&s, format!("runs/{name}")), frags, s)),
                Err(e) => damaged.push(e),
            }
        }
    }
    finished.sort_by(|a, b| RunRow::order(&a.0, &b.0));
    Ok(RunScan { finished, damaged })
}

/// Every finished run under `sweep_dir/runs`, sorted by (radius, energy,
/// seed); damaged folders ([`scan_runs`]) left out.
pub fn finished_runs(sweep_dir: &Path) -> std::io::Result<Vec<RunRow>> {
    Ok(scan_runs(sweep_dir)?
        .finished
        .into_iter()
        .map(|r| r.0)
        .collect())
}

/// Rebuild `runs.csv` from the finished folders, then the failure records
/// (`status = failed`, only radius, energy, seed, dir and failure filled),
/// each part sorted by radius, sweep point, seed; written to a temporary name,
/// then renamed. Returns the number of finished runs.
pub fn write_runs_csv(sweep_dir: &Path) -> std::io::Result<usize> {
    // Two sweeps (or shards) ending together on one folder: each scans and
    // writes under the lock, so the last to write is the last to have
    // scanned, and its runs.csv lists every run either finished.
    let _lock = lock_runs(sweep_dir);
    write_runs_csv_of(sweep_dir, &finished_runs(sweep_dir)?)
}

/// An exclusive OS lock (flock) on the folder `sweep_dir/runs` itself, held
/// until the file is dropped; it blocks while another process holds it.
/// A lock on the folder rather than on a file leaves nothing behind. Best
/// effort: where the file system cannot lock a folder (NFS emulates flock
/// with POSIX locks, which need a file open for writing; Lustre without
/// its `flock` option has none) the runs.csv is written unlocked, as
/// before the lock, with a note: a lock must never fail a finished sweep.
pub(crate) fn lock_runs(sweep_dir: &Path) -> Option<std::fs::File> {
    let locked = std::fs::File::open(sweep_dir.join("runs")).and_then(|f| f.lock().map(|()| f));
    match locked {
        Ok(f) => Some(f),
        Err(e) => {
            let _ = writeln!(
                std::io::stderr(),
                "note: could not lock {} ({e}); runs.csv written without the lock",
                sweep_dir.join("runs").display()
            );
            None
        }
    }
}

/// [`write_runs_csv`] with the finished runs' rows `rows` already read
/// (sorted by radius, energy, seed), as `brittle analyze` has them.
pub fn write_runs_csv_of(sweep_dir: &Path, rows: &[RunRow]) -> std::io::Result<usize> {
    let mut failed = failed_runs(sweep_dir)?;
    failed.sort_by(|a, b| run_order(a.job().order_key(), b.job().order_key()));
    let bytes = {
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        let header = run_columns();
        w.write_record(&header).map_err(std::io::Error::other)?;
        for r in rows {
            w.serialize(r).map_err(std::io::Error::other)?;
        }
        for f in &failed {
            let job = f.job();
            let record = header.iter().map(|c| match c.as_str() {
                "radius" => format!("{:?}", f.radius),
                "energy" if f.control.is_energy() => format!("{:?}", f.energy),
                "control" => f.control.key().into(),
                "control_value" => format!("{:?}", f.energy),
                "seed" => f.seed.to_string(),
                "dir" => format!("runs/{}", job.name()),
                "status" => "failed".into(),
                "failure" => f.failure.clone(),
                _ => String::new(),
            });
            w.write_record(record).map_err(std::io::Error::other)?;
        }
        w.into_inner().map_err(|e| e.into_error())?
    };
    write_atomic(&sweep_dir.join("runs.csv"), &bytes)?;
    Ok(rows.len())
}

/// The column names of `runs.csv`: [`RunRow`]'s fields, as csv writes them.
pub(crate) fn run_columns() -> Vec<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(RunRow::default()).expect("a row serialises");
    let text = String::from_utf8(w.into_inner().expect("in memory")).expect("UTF-8");
    text.lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .map(String::from)
        .collect()
}

/// The file of a sweep folder that names the arithmetic of its runs.
pub const FINGERPRINT_FILE: &str = "fingerprint.toml";

/// `DIR/fingerprint.toml`: the arithmetic fingerprint of the build that
/// started the sweep, and of any other build allowed to add runs to it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FolderFingerprint {
    /// [`crate::fingerprint::arithmetic`] of the sweep's base configuration, computed
    /// by the build that made the first runs (16 hex digits).
    pub arithmetic: String,
    /// That build's version (for people; the fingerprint is what is compared).
    pub version: String,
    /// Fingerprints of other builds that added runs with `--allow-mixed-builds`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mixed: Vec<String>,
}

/// How this build's arithmetic compares with a sweep folder's.
#[derive(Clone, Debug, PartialEq)]
pub enum FingerprintCheck {
    /// The folder records this build's fingerprint.
    Same(String),
    /// The folder records another one (this build's, the folder's record).
    Differs(String, FolderFingerprint),
    /// No record yet (a new folder, or one from a build before the record).
    Unrecorded(String),
}

pub(crate) fn read_fingerprint(sweep_dir: &Path) -> Result<Option<FolderFingerprint>, RunError> {
    let path = sweep_dir.join(FINGERPRINT_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(RunError::Io { path, source }),
    };
    toml::from_str(&text).map(Some).map_err(|e| {
        RunError::Usage(ConfigError {
            key: FINGERPRINT_FILE.into(),
            value: path.display().to_string(),
            allowed: format!(
                "a file with arithmetic = \"<16 hex digits>\" and version = \"...\" ({e}); \
                 remove it to record this build's"
            ),
        })
    })
}

/// The arithmetic record of `sweep_dir`, if it has a readable one.
pub fn recorded_fingerprint(sweep_dir: &Path) -> Option<FolderFingerprint> {
    read_fingerprint(sweep_dir).ok().flatten()
}

/// Whether `runs` holds any finished run folder.
pub(crate) fn has_finished_runs(runs: &Path) -> bool {
    std::fs::read_dir(runs).is_ok_and(|entries| {
        entries
            .flatten()
            .any(|e| !e.file_name().to_string_lossy().starts_with('.') && e.path().is_dir())
    })
}
