//! `brittle sweep`: radii × energies × seeds, one run per worker, resumable and
//! crash-safe. Instead of energies, a sweep may vary the loading's own
//! control parameter ([`Control`]: the plate's or the collision's speed,
//! the explosion's strain rate); E_0 then follows run by run.
//!
//! * A run is finished when its folder `DIR/runs/<name>` exists: [`crate::run`]
//!   writes it under a temporary name and renames it last, so a killed sweep
//!   (SIGKILL included) leaves at most temporary folders, which the next start
//!   removes and runs again.
//! * `runs.csv` is rebuilt from the finished folders' `summary.json` after
//!   every sweep, sorted by radius, sweep point, seed (`run_order`), so it
//!   cannot disagree with them.
//! * A run that fails (a numerical blow-up, exit status 3 for `brittle run`)
//!   leaves no folder but a record `DIR/runs/<name>.failed.json` (its
//!   radius, energy, seed and reason), which `runs.csv` lists with
//!   `status = failed`; the sweep goes on with the rest. The next sweep runs
//!   it again (and removes the record if it then finishes).
//! * Each run is a pure function of its resolved configuration, so results do
//!   not depend on the number of workers or on the order they finish in.
//! * `--shard K/N` takes the runs whose index in the sorted list is ≡ K−1 (mod N):
//!   the shards of one plan partition it exactly.
//! * Runs start seed by seed within each radius (all energies of seed 1, then
//!   of seed 2, …; see [`execution_order`]), so a sweep stopped part-way has
//!   every energy at its first seeds: its analysis is a smaller study, not a
//!   truncated energy axis.
//! * `DIR/fingerprint.toml` records the arithmetic fingerprint
//!   ([`crate::fingerprint`]) of the build that made the runs. A build whose
//!   fingerprint differs is refused before it adds a run (exit 2), unless the
//!   mix is allowed on purpose; see [`check_fingerprint`].

use crate::config::{Config, ConfigError, Control};

use crate::fingerprint;
use crate::output::read::{Frag, check_run_folder, read_summary};
use crate::output::{RunOptions, Summary, write_atomic};
use crate::run::{RunError, run};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The most runs a plan may have: more is a mistake (a typo in `--seeds`),
/// refused before anything is allocated or written.
pub const MAX_RUNS: usize = 1_000_000;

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
fn run_order(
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
fn name_tag(control: Control) -> &'static str {
    match control {
        Control::Energy => "E",
        Control::ImpactSpeed => "v",
        Control::CollisionSpeed => "V",
        Control::StrainRate => "rate",
    }
}

/// What a run's folder name (`R20_v1.5e2_seed1`, or a failure record's)
/// says its value is; `None` for a name of another shape.
fn control_of_name(name: &str) -> Option<Control> {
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
    fn order_key(&self) -> (f64, Control, f64, u64) {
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

/// The relative cost of a run of radius `radius` (cm): R³, its polygon
/// count (∝ R²) times its duration (∝ R: the waves cross a larger disc
/// for longer) up to a constant. [`status`] scales by it, from the other
/// radii, the run time of a radius with no timed run yet; it uses each
/// radius's own runs once it has some. Measured at the default step
/// (docs/timestep/): median run 12.2 s at R = 20 cm, 38.4 s at R = 30, a
/// ratio of 3.1 against R³'s 3.4 (R² would say 2.25).
pub fn cost_weight(radius: f64) -> f64 {
    radius.powi(3)
}

/// A sweep: what to run, and the configuration every run shares.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Disc radii (cm).
    pub radii: Vec<f64>,
    /// Input energies E_0 (erg). For radii other than the first, each energy
    /// is scaled by (R/R₀)² when `scale_energy_with_mass` is set. Empty when
    /// the plan has `speeds` or `strain_rates`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub energies: Vec<f64>,
    /// Instead of energies: the plate's `impact_speed` or the collision's
    /// `collision_speed` (cm/s), the same at every radius.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub speeds: Vec<f64>,
    /// Instead of energies: the explosion's `strain_rate` (1/s), the same at
    /// every radius.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub strain_rates: Vec<f64>,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// Scale the energies with the disc mass, E₀ × (R/R₀)², so every radius
    /// sees the same specific energies.
    #[serde(default)]
    pub scale_energy_with_mass: bool,
    /// R₀ (cm), the radius the energies are given for when they are scaled;
    /// absent: the first radius. The `paper` preset's is 20, so
    /// `--preset paper --radii 30` gives R = 30's energies of the study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_radius: Option<f64>,
    /// Fewer runs at some radii than the product radii × energies × seeds:
    /// a large disc's seeds capped, or its energies kept to a window around
    /// the peak, where its cost buys most (the `scaling` preset). A limit
    /// for a radius the plan does not have is ignored.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub limits: Vec<RadiusLimit>,
    /// The configuration shared by all runs (radius, energy and seed are set per run).
    #[serde(deserialize_with = "config_from_table")]
    pub config: Config,
}

/// A plan's `[config]`, read like a config.toml ([`Config::from_table`]).
fn config_from_table<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Config, D::Error> {
    let table = <toml::Table as serde::Deserialize>::deserialize(d)?;
    Config::from_table(table).map_err(serde::de::Error::custom)
}

/// What one radius of a [`Plan`] leaves out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RadiusLimit {
    /// The radius it applies to (cm).
    pub radius: f64,
    /// At most this many seeds there: the first of the plan's seeds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_seeds: Option<usize>,
    /// Only the plan's energies E with lo ≤ E ≤ hi there (erg, as the plan
    /// lists them, before any scaling with the disc's mass; for a plan of
    /// speeds or strain rates, in their unit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy_window: Option<[f64; 2]>,
}

impl RadiusLimit {
    /// Whether the plan's energy `e` (before scaling, erg) and its `k`-th
    /// seed (0-based) run at this radius.
    fn keeps(&self, e: f64, k: usize) -> bool {
        self.max_seeds.is_none_or(|n| k < n)
            && self.energy_window.is_none_or(|[lo, hi]| lo <= e && e <= hi)
    }
}

/// What a caller asks of a plan beyond its file or preset: the flags of
/// `brittle sweep`, the keywords of Python's `brittle.sweep`. Each field
/// given replaces the plan's; [`Plan::with_changes`] applies them.
#[derive(Debug, Clone, Default)]
pub struct PlanChanges {
    /// Disc radii (cm).
    pub radii: Vec<f64>,
    /// Projectile energies (erg).
    pub energies: Vec<f64>,
    /// Energies as `MIN:MAX:N[:log]` (erg; [`parse_energy_range`]).
    pub energy_range: Option<String>,
    /// Impact speeds (cm/s: plate, collision).
    pub speeds: Vec<f64>,
    /// Strain rates (1/s: explosion).
    pub strain_rates: Vec<f64>,
    /// Seeds 1..=N.
    pub seed_count: Option<u64>,
    /// Explicit seeds.
    pub seeds: Vec<u64>,
    /// Scale each energy by m_tot(R)/m_tot(reference radius).
    pub scale_energy_with_mass: bool,
    /// The radius (cm) the plan's energies are given for.
    pub reference_radius: Option<f64>,
}

impl Plan {
    /// The plan of a sweep without a file or preset: R = 20 cm, seed 1, the
    /// default configuration, no values yet (they come as [`PlanChanges`]).
    pub fn bare() -> Plan {
        Plan {
            radii: vec![20.0],
            energies: vec![],
            speeds: vec![],
            strain_rates: vec![],
            seeds: vec![1],
            scale_energy_with_mass: false,
            reference_radius: None,
            limits: vec![],
            config: Config::default(),
        }
    }

    /// The plan a sweep starts from: a plan file, a named preset, or
    /// neither ([`Plan::bare`]); both is a mistake. The error names the
    /// flag (`--plan`, `--preset`) and what is wrong.
    pub fn from_source(plan: Option<&Path>, preset: Option<&str>) -> Result<Plan, String> {
        match (plan, preset) {
            (Some(_), Some(_)) => {
                Err("`--plan` and `--preset` exclude each other: give one".into())
            }
            (Some(path), None) => Plan::load(path),
            (None, Some(name)) => Plan::preset(name).ok_or_else(|| {
                format!(
                    "invalid `--preset` = {name}: must be one of {}",
                    Plan::PRESETS.join(", ")
                )
            }),
            (None, None) => Ok(Plan::bare()),
        }
    }

    /// A plan file (TOML); the error names the file and what is wrong.
    pub fn load(path: &Path) -> Result<Plan, String> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            format!(
                "invalid `--plan` = {}: must be a readable TOML file ({e})",
                path.display()
            )
        })?;
        toml::from_str::<Plan>(&text).map_err(|e| format!("in {}: {e}", path.display()))
    }

    /// The plan with `changes` applied, then checked ([`Plan::validate`]).
    /// The error is a user's mistake, in words that name the flag or key.
    pub fn with_changes(mut self, changes: &PlanChanges) -> Result<Plan, String> {
        let c = changes;
        if !c.radii.is_empty() {
            self.radii = c.radii.clone();
        }
        let axes = [
            ("--energies", !c.energies.is_empty()),
            ("--energy-range", c.energy_range.is_some()),
            ("--speeds", !c.speeds.is_empty()),
            ("--strain-rates", !c.strain_rates.is_empty()),
        ];
        let given: Vec<&str> = axes.iter().filter(|a| a.1).map(|a| a.0).collect();
        if let [first, second, ..] = given[..] {
            return Err(format!(
                "invalid `{second}` together with `{first}`: give one of them"
            ));
        }
        // One axis given replaces the plan's, whichever it was.
        if !given.is_empty() {
            (self.energies, self.speeds, self.strain_rates) = (vec![], vec![], vec![]);
        }
        if let Some(r) = &c.energy_range {
            self.energies = parse_energy_range(r).map_err(|e| e.to_string())?;
        }
        if !c.energies.is_empty() {
            self.energies = c.energies.clone();
        }
        if !c.speeds.is_empty() {
            self.speeds = c.speeds.clone();
        }
        if !c.strain_rates.is_empty() {
            self.strain_rates = c.strain_rates.clone();
        }
        if let Some(n) = c.seed_count {
            if n == 0 || n > MAX_RUNS as u64 {
                return Err(format!(
                    "invalid `--seeds` = {n}: must be from 1 to {MAX_RUNS} (a larger plan is a mistake)"
                ));
            }
            self.seeds = (1..=n).collect();
        }
        if !c.seeds.is_empty() {
            self.seeds = c.seeds.clone();
        }
        if c.scale_energy_with_mass {
            self.scale_energy_with_mass = true;
        }
        if c.reference_radius.is_some() {
            self.reference_radius = c.reference_radius;
        }
        self.validate().map_err(|e| e.to_string())?;
        Ok(self)
    }
}

/// An energy range `MIN:MAX:N[:log]` (erg): N values, linear or logarithmic.
pub fn parse_energy_range(text: &str) -> Result<Vec<f64>, ConfigError> {
    let bad = || ConfigError {
        key: "--energy-range".into(),
        value: text.into(),
        allowed: format!(
            "MIN:MAX:N or MIN:MAX:N:log, with 0 < MIN < MAX (erg) and 2 ≤ N ≤ {MAX_RUNS}"
        ),
    };
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() < 3
        || parts.len() > 4
        || (parts.len() == 4 && parts[3] != "log" && parts[3] != "lin")
    {
        return Err(bad());
    }
    let lo: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let hi: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo && (2..=MAX_RUNS).contains(&n)) {
        return Err(bad());
    }
    let log = parts.get(3) == Some(&"log");
    Ok((0..n)
        .map(|k| {
            let f = k as f64 / (n - 1) as f64;
            if log {
                lo * libm::pow(hi / lo, f)
            } else {
                lo + f * (hi - lo)
            }
        })
        .collect())
}

impl Plan {
    /// Names of the built-in plans.
    pub const PRESETS: [&'static str; 3] = ["paper", "quick", "scaling"];

    /// A built-in plan: `paper` (the paper's study: R = 20 and 30 cm, 14
    /// energies from 0.5 to 6e8 erg dense around E_c = 1.6e8, scaled by
    /// (R/20)² so both radii see the same specific energies, 20 seeds: 560
    /// runs), `quick` (R = 10 cm, 6 energies, 3 seeds, 3 ms: a smoke test)
    /// or `scaling` (finite-size scaling: the paper's grid of specific
    /// energies at R = 10, 15, 20, 30, 40 and 60 cm, 20 seeds, 10 at R = 40,
    /// and at R = 60 6 seeds and only the 8 energies around the peak,
    /// 1.2–2.4e8 erg at R = 20: 1,308 runs; its R = 20 and 30 runs are the
    /// paper preset's, so a copy of those is reused).
    pub fn preset(name: &str) -> Option<Plan> {
        let paper_energies = [
            0.5, 0.8, 1.0, 1.2, 1.4, 1.5, 1.6, 1.7, 1.8, 2.0, 2.4, 3.0, 4.0, 6.0,
        ]
        .map(|e| e * 1e8)
        .to_vec();
        match name {
            "paper" => Some(Plan {
                radii: vec![20.0, 30.0],
                energies: paper_energies,
                speeds: vec![],
                strain_rates: vec![],
                seeds: (1..=20).collect(),
                scale_energy_with_mass: true,
                reference_radius: Some(20.0),
                limits: vec![],
                config: Config::default(),
            }),
            "scaling" => Some(Plan {
                radii: vec![10.0, 15.0, 20.0, 30.0, 40.0, 60.0],
                energies: paper_energies,
                speeds: vec![],
                strain_rates: vec![],
                seeds: (1..=20).collect(),
                scale_energy_with_mass: true,
                reference_radius: Some(20.0),
                limits: vec![
                    RadiusLimit {
                        radius: 40.0,
                        max_seeds: Some(10),
                        energy_window: None,
                    },
                    RadiusLimit {
                        radius: 60.0,
                        max_seeds: Some(6),
                        energy_window: Some([1.2e8, 2.4e8]),
                    },
                ],
                config: Config::default(),
            }),
            "quick" => Some(Plan {
                radii: vec![10.0],
                energies: [0.1, 0.2, 0.4, 0.6, 1.0, 2.0].map(|e| e * 1e8).to_vec(),
                speeds: vec![],
                strain_rates: vec![],
                seeds: (1..=3).collect(),
                scale_energy_with_mass: false,
                reference_radius: None,
                limits: vec![],
                config: Config {
                    duration: Some(3e-3),
                    ..Config::default()
                },
            }),
            _ => None,
        }
    }

    /// Check the plan; errors name the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |key: &str, value: String, allowed: &str| ConfigError {
            key: key.into(),
            value,
            allowed: allowed.into(),
        };
        if self.radii.is_empty() {
            return Err(bad("radii", "[]".into(), "at least one radius (cm)"));
        }
        if let Some(r) = self.radii.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
            return Err(bad("radii", r.to_string(), "finite radii > 0 cm"));
        }
        if let Some(r) = self
            .reference_radius
            .filter(|r| !(r.is_finite() && *r > 0.0))
        {
            return Err(bad(
                "reference_radius",
                r.to_string(),
                "a finite radius > 0 cm",
            ));
        }
        for l in &self.limits {
            if !(l.radius.is_finite() && l.radius > 0.0) {
                return Err(bad(
                    "limits.radius",
                    l.radius.to_string(),
                    "finite radii > 0 cm",
                ));
            }
            if l.max_seeds == Some(0) {
                return Err(bad("limits.max_seeds", "0".into(), "at least 1 seed"));
            }
            let (control, values) = self.axis();
            if let Some([lo, hi]) = l.energy_window
                && !(lo.is_finite()
                    && hi.is_finite()
                    && 0.0 <= lo
                    && lo <= hi
                    && values.iter().any(|v| lo <= *v && *v <= hi))
            {
                return Err(bad(
                    "limits.energy_window",
                    format!("[{lo}, {hi}]"),
                    &format!(
                        "[lo, hi] with 0 ≤ lo ≤ hi ({}, as the plan's {} are given) \
                         keeping at least one of them",
                        control.unit(),
                        if control.is_energy() {
                            "energies"
                        } else {
                            control.key()
                        }
                    ),
                ));
            }
        }
        let given: Vec<&str> = [
            ("energies", &self.energies),
            ("speeds", &self.speeds),
            ("strain_rates", &self.strain_rates),
        ]
        .iter()
        .filter(|(_, v)| !v.is_empty())
        .map(|(k, _)| *k)
        .collect();
        let loading = self.config.loading.name();
        match given[..] {
            [] => {
                return Err(bad(
                    "energies",
                    "[]".into(),
                    "at least one energy (erg), or speeds (cm/s) or strain_rates (1/s)",
                ));
            }
            [_] => {}
            _ => {
                return Err(bad(
                    given[1],
                    format!("given with {}", given[0]),
                    "one of energies, speeds and strain_rates",
                ));
            }
        }
        if !self.speeds.is_empty() && self.axis().0.is_energy() {
            return Err(bad(
                "speeds",
                format!("{:?} with loading = \"{loading}\"", self.speeds),
                "speeds only with loading = \"plate\" (impact_speed) or \"collision\" \
                 (collision_speed); energies for the others",
            ));
        }
        if !self.strain_rates.is_empty() && self.axis().0.is_energy() {
            return Err(bad(
                "strain_rates",
                format!("{:?} with loading = \"{loading}\"", self.strain_rates),
                "strain_rates only with loading = \"explosion\"; energies for the others",
            ));
        }
        let (control, values) = self.axis();
        let (given_control, _) = self.config.control();
        if !given_control.is_energy() {
            return Err(bad(
                given_control.key(),
                "set in the plan's [config]".into(),
                "absent from the shared configuration: a sweep sets it per run \
                 (speeds or strain_rates)",
            ));
        }
        if let Some(v) = values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(bad(
                given[0],
                v.to_string(),
                &format!("finite values > 0 {}", control.unit()),
            ));
        }
        if self.scale_energy_with_mass && !control.is_energy() {
            return Err(bad(
                "scale_energy_with_mass",
                "true".into(),
                &format!(
                    "false with {}: a {} is the same at every radius, not scaled with the mass",
                    given[0],
                    control.key()
                ),
            ));
        }
        let runs = self.radii.len() * values.len() * self.seeds.len();
        if runs > MAX_RUNS {
            return Err(bad(
                "seeds",
                format!(
                    "{} radii × {} {} × {} seeds",
                    self.radii.len(),
                    values.len(),
                    given[0],
                    self.seeds.len()
                ),
                &format!("a plan of at most {MAX_RUNS} runs"),
            ));
        }
        if self.seeds.is_empty() {
            return Err(bad("seeds", "[]".into(), "at least one seed"));
        }
        for job in self.jobs() {
            job.config(&self.config).validate()?;
        }
        Ok(())
    }

    /// What the plan varies, and its values: `energies`, else `speeds` (the
    /// plate's `impact_speed`, the collision's `collision_speed`), else
    /// `strain_rates` (the explosion's). Speeds or strain rates under a
    /// loading without that key give `Energy` ([`Plan::validate`] refuses
    /// them).
    pub fn axis(&self) -> (Control, &[f64]) {
        let of = |rate| Control::of_loading(self.config.loading, rate);
        if !self.speeds.is_empty() {
            (of(false).unwrap_or(Control::Energy), &self.speeds)
        } else if !self.strain_rates.is_empty() {
            (of(true).unwrap_or(Control::Energy), &self.strain_rates)
        } else {
            (Control::Energy, &self.energies)
        }
    }

    /// Every run, sorted by (radius, value, seed), duplicates removed.
    pub fn jobs(&self) -> Vec<Job> {
        let (control, values) = self.axis();
        let r0 = self.reference_radius.unwrap_or(self.radii[0]);
        let mut jobs = Vec::new();
        for &radius in &self.radii {
            let scale = if self.scale_energy_with_mass && control.is_energy() {
                (radius / r0).powi(2)
            } else {
                1.0
            };
            let limit = self.limits.iter().find(|l| l.radius == radius);
            for &e in values {
                for (k, &seed) in self.seeds.iter().enumerate() {
                    if limit.is_none_or(|l| l.keeps(e, k)) {
                        jobs.push(Job {
                            radius,
                            control,
                            value: e * scale,
                            seed,
                        });
                    }
                }
            }
        }
        jobs.sort_by(|a, b| {
            a.radius
                .total_cmp(&b.radius)
                .then(a.value.total_cmp(&b.value))
                .then(a.seed.cmp(&b.seed))
        });
        jobs.dedup();
        jobs
    }
}

/// A deterministic part `K/N` of a sweep (1 ≤ K ≤ N).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let msg = || format!("invalid shard `{s}`: must be K/N with 1 ≤ K ≤ N");
        let (k, n) = s.split_once('/').ok_or_else(msg)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| msg())?,
            n.trim().parse().map_err(|_| msg())?,
        );
        if index == 0 || index > count {
            return Err(msg());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The jobs of this shard: every N-th, starting at K−1.
    pub fn select(&self, jobs: Vec<Job>) -> Vec<Job> {
        jobs.into_iter()
            .enumerate()
            .filter(|(k, _)| k % self.count == self.index - 1)
            .map(|(_, j)| j)
            .collect()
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

fn finished() -> String {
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
    fn job(&self) -> Job {
        Job {
            radius: self.radius,
            control: self.control,
            value: self.energy,
            seed: self.seed,
        }
    }
}

/// Where a job's failure record lives.
fn failure_path(runs: &Path, job: &Job) -> PathBuf {
    runs.join(format!("{}{FAILED_SUFFIX}", job.name()))
}

const FAILED_SUFFIX: &str = ".failed.json";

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
fn run_columns() -> Vec<String> {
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

/// What happened to one job.
#[derive(Debug)]
pub enum Outcome {
    /// Ran now.
    Ran,
    /// Ran now, going on from the checkpoint of a killed run of it at this
    /// simulated time (s).
    Resumed(f64),
    /// Ran again: a folder under its name was damaged (the reason; see
    /// [`check_run_folder`]), and was removed.
    Redone(String),
    /// Its folder already existed.
    Skipped,
    /// Another process (a second sweep, a shard) is running it now.
    Busy,
    /// It failed.
    Failed(RunError),
}

/// A finished run counts for a job only if it was made with the job's resolved
/// configuration: a folder of the same name from another configuration (an
/// earlier sweep with other `--set` values into the same `--out`) is refused
/// before anything runs, rather than silently reused.
/// A sweep folder holds runs of one axis: energies, or one loading's
/// speeds or strain rates. Runs over another axis (their names say it) are
/// refused, naming one: the analysis would set two families side by side
/// at different E_0 as one curve.
fn refuse_another_axis(plan: &Plan, runs: &Path) -> Result<(), RunError> {
    let (mine, _) = plan.axis();
    let entries = std::fs::read_dir(runs).map_err(|source| RunError::Io {
        path: runs.into(),
        source,
    })?;
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    if let Some((name, other)) = names
        .iter()
        .filter_map(|n| Some((n, control_of_name(n)?)))
        .find(|(_, c)| *c != mine)
    {
        let flag = |c: Control| match c {
            Control::Energy => "--energies",
            Control::ImpactSpeed | Control::CollisionSpeed => "--speeds",
            Control::StrainRate => "--strain-rates",
        };
        return Err(RunError::Usage(ConfigError {
            key: flag(mine).into(),
            value: format!("(runs over {})", mine.key()),
            allowed: format!(
                "runs of the folder's own axis: {} holds runs over {} ({name}); use another --out",
                runs.display(),
                other.key()
            ),
        }));
    }
    Ok(())
}

fn refuse_foreign_runs(plan: &Plan, jobs: &[Job], runs: &Path) -> Result<(), RunError> {
    for job in jobs {
        let folder = runs.join(job.name());
        // A damaged folder is not a run of either configuration: the sweep
        // runs it again.
        if !folder.exists() || check_run_folder(&folder).is_err() {
            continue;
        }
        // Compared as configurations, not as text: a config.toml written
        // before a key existed means what it meant (Config::from_toml).
        let made_with = std::fs::read_to_string(folder.join("config.toml"))
            .ok()
            .and_then(|t| Config::from_toml(&t).ok());
        if made_with.as_ref() != Some(&job.config(&plan.config)) {
            return Err(RunError::Usage(ConfigError {
                key: "--out".into(),
                value: folder.display().to_string(),
                allowed: "a sweep folder whose finished runs have this sweep's configuration \
                          (that run's config.toml differs: use a new --out, or remove the run)"
                    .into(),
            }));
        }
    }
    Ok(())
}

/// The file of a sweep folder that names the arithmetic of its runs.
pub const FINGERPRINT_FILE: &str = "fingerprint.toml";

/// `DIR/fingerprint.toml`: the arithmetic fingerprint of the build that
/// started the sweep, and of any other build allowed to add runs to it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FolderFingerprint {
    /// [`fingerprint::arithmetic`] of the sweep's base configuration, computed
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

fn read_fingerprint(sweep_dir: &Path) -> Result<Option<FolderFingerprint>, RunError> {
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

/// Compare this build's arithmetic for `plan` with the record in `sweep_dir`.
/// Runs the reference impact (~0.2 s); writes nothing.
pub fn fingerprint_check(plan: &Plan, sweep_dir: &Path) -> Result<FingerprintCheck, RunError> {
    let mine = fingerprint::arithmetic(&plan.config)?;
    Ok(match read_fingerprint(sweep_dir)? {
        None => FingerprintCheck::Unrecorded(mine),
        Some(rec) if rec.arithmetic == mine || rec.mixed.contains(&mine) => {
            FingerprintCheck::Same(mine)
        }
        Some(rec) => FingerprintCheck::Differs(mine, rec),
    })
}

/// Whether `runs` holds any finished run folder.
fn has_finished_runs(runs: &Path) -> bool {
    std::fs::read_dir(runs).is_ok_and(|entries| {
        entries
            .flatten()
            .any(|e| !e.file_name().to_string_lossy().starts_with('.') && e.path().is_dir())
    })
}

/// Make sure the runs this build adds to `sweep_dir` compute like those
/// already there, and record its fingerprint.
///
/// * No record: this build's is written. If finished runs are already there
///   (a folder from a build before the record), they cannot be checked; a
///   note on stderr says so.
/// * The same: nothing to do.
/// * Another, and finished runs are there: refused (exit 2, key `--out`) —
///   unless `allow_mixed`, which adds this build's fingerprint to `mixed`
///   so the record shows that the folder holds two arithmetics. Without
///   finished runs the record is simply replaced.
pub fn check_fingerprint(plan: &Plan, sweep_dir: &Path, allow_mixed: bool) -> Result<(), RunError> {
    let path = sweep_dir.join(FINGERPRINT_FILE);
    let finished = has_finished_runs(&sweep_dir.join("runs"));
    let fresh = |mine| FolderFingerprint {
        arithmetic: mine,
        version: crate::VERSION.into(),
        mixed: Vec::new(),
    };
    let record = match fingerprint_check(plan, sweep_dir)? {
        FingerprintCheck::Same(_) => return Ok(()),
        FingerprintCheck::Unrecorded(mine) => {
            if finished {
                // A note to a closed stderr is dropped, not a panic.
                let _ = writeln!(
                    std::io::stderr(),
                    "note: {} had no {FINGERPRINT_FILE}; recording this build's arithmetic \
                     ({mine}); the runs already there were not checked against it",
                    sweep_dir.display()
                );
            }
            fresh(mine)
        }
        FingerprintCheck::Differs(mine, mut rec) => {
            if !finished {
                fresh(mine)
            } else if allow_mixed {
                let _ = writeln!(
                    std::io::stderr(),
                    "warning: this build's arithmetic ({mine}) differs from that of the runs \
                     in {} ({}); adding runs anyway (--allow-mixed-builds), recorded in {FINGERPRINT_FILE}",
                    sweep_dir.display(),
                    rec.arithmetic
                );
                rec.mixed.push(mine);
                rec
            } else {
                return Err(RunError::Usage(ConfigError {
                    key: "--out".into(),
                    value: sweep_dir.display().to_string(),
                    allowed: format!(
                        "a sweep folder whose runs this build would repeat bit for bit: its \
                         runs were made by a build with arithmetic fingerprint {} (brittle {}), \
                         this build's is {mine}, so its runs would not be comparable with them \
                         (use a new --out, the build that made them, or --allow-mixed-builds)",
                        rec.arithmetic, rec.version
                    ),
                }));
            }
        }
    };
    let text = toml::to_string(&record).expect("a fingerprint record serialises");
    write_atomic(&path, text.as_bytes()).map_err(|source| RunError::Io { path, source })
}

/// The order in which [`sweep`] starts `jobs` (indices into it): by radius,
/// then seed, then energy. Any prefix of it holds whole seeds' energy scans.
/// Results do not depend on it; only what a stopped sweep has finished does.
pub fn execution_order(jobs: &[Job]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| {
        let (a, b) = (&jobs[a], &jobs[b]);
        a.radius
            .total_cmp(&b.radius)
            .then(a.seed.cmp(&b.seed))
            .then(a.value.total_cmp(&b.value))
    });
    order
}

/// The names of the runs in `runs` whose dead temporary holds a checkpoint.
fn checkpointed_runs(runs: &Path) -> std::io::Result<Vec<String>> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(runs)? {
        let entry = entry?;
        if let Some(name) = crate::run::temporary_of(&entry.file_name().to_string_lossy())
            && crate::checkpoint::has_checkpoint(&entry.path())
        {
            names.push(name.to_string());
        }
    }
    names.sort();
    Ok(names)
}

/// Run the `jobs` of `plan` into `sweep_dir` with `workers` runs at once,
/// each with `run_opts` (its threads; `lean` folders or full ones);
/// `report(job, outcome, done, total)` is called as each finishes. A build
/// whose arithmetic differs from the folder's runs is refused unless
/// `allow_mixed` ([`check_fingerprint`]). Returns the outcomes in job order.
pub fn sweep(
    plan: &Plan,
    jobs: &[Job],
    sweep_dir: &Path,
    workers: usize,
    run_opts: &RunOptions,
    allow_mixed: bool,
    report: &(dyn Fn(&Job, &Outcome, usize, usize) + Sync),
) -> Result<Vec<Outcome>, RunError> {
    plan.validate()?;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| RunError::Io { path, source }
    };
    let runs = sweep_dir.join("runs");
    if sweep_dir.join("summary.json").is_file() {
        return Err(RunError::Usage(ConfigError {
            key: "--out".into(),
            value: sweep_dir.display().to_string(),
            allowed: "a sweep folder, not a run folder (it has a summary.json)".into(),
        }));
    }
    std::fs::create_dir_all(&runs).map_err(|e| {
        RunError::Usage(ConfigError {
            key: "--out".into(),
            value: sweep_dir.display().to_string(),
            allowed: format!("a writable folder ({e})"),
        })
    })?;
    crate::run::clean_dead_temporaries(&runs).map_err(io(&runs))?;
    refuse_foreign_runs(plan, jobs, &runs)?;
    refuse_another_axis(plan, &runs)?;
    check_fingerprint(plan, sweep_dir, allow_mixed)?;
    // The plan of the latest command: a sweep extended with more energies or
    // seeds records the extended plan (runs.csv lists every finished run).
    let plan_path = sweep_dir.join("plan.toml");
    let text = toml::to_string(plan).expect("a plan serialises");
    write_atomic(&plan_path, text.as_bytes()).map_err(io(&plan_path))?;
    // Killed runs with a checkpoint first: they go on from it and finish soonest.
    let mut order = execution_order(jobs);
    let in_flight = checkpointed_runs(&runs).map_err(io(&runs))?;
    order.sort_by_key(|&k| !in_flight.contains(&jobs[k].name()));
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let outcomes: Mutex<Vec<Option<Outcome>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..workers.max(1).min(jobs.len().max(1)) {
            s.spawn(|| {
                while let Some(&k) = order.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let job = &jobs[k];
                    let out: PathBuf = runs.join(job.name());
                    // A folder under the run's name that does not parse
                    // is not finished: it goes, and the run runs again.
                    let damaged = match out.exists() {
                        true => check_run_folder(&out).err(),
                        false => None,
                    };
                    let removed = match &damaged {
                        Some(_) => std::fs::remove_dir_all(&out).map_err(|source| RunError::Io {
                            path: out.clone(),
                            source,
                        }),
                        None => Ok(()),
                    };
                    let outcome = if out.exists() && damaged.is_none() {
                        Outcome::Skipped
                    } else if let Err(e) = removed {
                        Outcome::Failed(e)
                    } else {
                        let record = failure_path(&runs, job);
                        let mut from = None;
                        let result = run(
                            &job.config(&plan.config),
                            run_opts,
                            &out,
                            false,
                            &mut |sim| {
                                from.get_or_insert((sim.steps, sim.time));
                            },
                        );
                        // A record of an earlier failure goes when the run
                        // finishes; a blow-up (not an I/O or usage error,
                        // which says nothing about the run) writes one.
                        match result {
                            Ok(_) => {
                                let _ = std::fs::remove_file(&record);
                                match (&damaged, from) {
                                    (Some(why), _) => Outcome::Redone(why.to_string()),
                                    (None, Some((steps, t))) if steps > 0 => Outcome::Resumed(t),
                                    (None, _) => Outcome::Ran,
                                }
                            }
                            Err(RunError::Busy(_)) => Outcome::Busy,
                            // Finished by another process since the check above.
                            Err(RunError::Usage(_)) if out.exists() => Outcome::Skipped,
                            Err(e) => {
                                if matches!(e, RunError::BlowUp(_)) {
                                    let text = serde_json::to_string_pretty(&FailureRecord {
                                        radius: job.radius,
                                        control: job.control,
                                        energy: job.value,

                                        seed: job.seed,
                                        failure: e.to_string(),
                                    })
                                    .expect("a record serialises");
                                    let _ = write_atomic(&record, text.as_bytes());
                                }
                                Outcome::Failed(e)
                            }
                        }
                    };
                    let n = done.fetch_add(1, Ordering::SeqCst) + 1;
                    report(job, &outcome, n, jobs.len());
                    outcomes.lock().expect("no worker panicked")[k] = Some(outcome);
                }
            });
        }
    });
    write_runs_csv(sweep_dir).map_err(io(sweep_dir))?;
    Ok(outcomes
        .into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|o| o.expect("every job ran"))
        .collect())
}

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
    /// Every file the analysis reads ([`check_run_folder`]), as [`sweep`]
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
fn median(mut values: Vec<f64>) -> Option<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A finished run folder for `job` in the sweep folder `dir`: the golden
    /// run's summary (its wall time set to `wall`) and fragments, and a
    /// configuration.
    fn finished_folder(dir: &Path, job: &Job, wall: f64) {
        let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/R10_E4e7_seed1");
        let run = dir.join("runs").join(job.name());
        std::fs::create_dir_all(&run).unwrap();
        let text = std::fs::read_to_string(golden.join("summary.json")).unwrap();
        let mut summary: serde_json::Value = serde_json::from_str(&text).unwrap();
        summary["wall_seconds"] = wall.into();
        std::fs::write(run.join("summary.json"), summary.to_string()).unwrap();
        std::fs::copy(golden.join("fragments.csv"), run.join("fragments.csv")).unwrap();
        std::fs::write(run.join("config.toml"), Config::default().to_toml()).unwrap();
    }

    #[test]
    fn a_run_name_says_its_axis() {
        for (name, c) in [
            ("R20_E1.6e8_seed1", Some(Control::Energy)),
            ("R20_v1.5e2_seed3", Some(Control::ImpactSpeed)),
            ("R7.5_V3e2_seed1.failed.json", Some(Control::CollisionSpeed)),
            ("R20_rate1.3e1_seed2", Some(Control::StrainRate)),
            ("notes.txt", None),
            ("R20_Ex_seed1", None),
        ] {
            assert_eq!(control_of_name(name), c, "{name}");
        }
        for control in [Control::Energy, Control::ImpactSpeed, Control::StrainRate] {
            let job = Job {
                radius: 20.0,
                control,
                value: 150.0,
                seed: 1,
            };
            assert_eq!(control_of_name(&job.name()), Some(control));
        }
    }

    /// Runs over speeds in a folder of energies: refused before anything
    /// runs, naming the axis and a run of the other.
    #[test]
    fn a_folder_holds_one_axis() {
        let dir = tempfile::tempdir().unwrap();
        let runs = dir.path().join("runs");
        std::fs::create_dir_all(runs.join("R20_E1e8_seed1")).unwrap();
        let mut plan = Plan::bare();
        plan.energies = vec![2e8];
        refuse_another_axis(&plan, &runs).unwrap();
        plan.config.loading = crate::config::Loading::Plate;
        plan.speeds = vec![150.0];
        plan.energies = vec![];
        let e = refuse_another_axis(&plan, &runs).unwrap_err().to_string();
        assert!(
            e.contains("--speeds") && e.contains("R20_E1e8_seed1"),
            "{e}"
        );
    }

    /// A runs.csv row is its summary: every field they share has the same
    /// value, and the row's own fields are only these few. A field added to
    /// RunRow and not mapped in [`RunRow::of`] fails here (one added to
    /// Summary alone is not a column, and need not be).
    #[test]
    fn a_run_row_is_its_summary() {
        let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/R10_E4e7_seed1");
        let summary = crate::output::read::read_summary(&golden).unwrap();
        let row = RunRow::of(&summary, "runs/x".into());
        let (s, r) = (
            serde_json::to_value(&summary).unwrap(),
            serde_json::to_value(&row).unwrap(),
        );
        let (s, r) = (s.as_object().unwrap(), r.as_object().unwrap());
        let mut own = vec![];
        for (key, value) in r {
            match s.get(key) {
                Some(v) => assert_eq!(v, value, "{key}"),
                None => own.push(key.as_str()),
            }
        }
        own.sort_unstable();
        // `control` is left out of an energy run's summary.json.
        assert_eq!(
            own,
            [
                "control",
                "control_value",
                "dir",
                "energy_error",
                "failure",
                "status"
            ]
        );
        assert_eq!(row.control, summary.control);
        assert_eq!(r["energy_error"], s["energy_balance"]["error"]);
        assert_eq!(row.control_value, summary.control_value());
        // Not a column, but the summary's too.
        assert_eq!(row.wall_seconds, summary.wall_seconds);
    }

    #[test]
    fn status_counts_finished_folders_and_scales_the_rest_by_r_cubed() {
        let dir = tempfile::tempdir().unwrap();
        let job = |radius, seed| Job {
            radius,
            control: Control::Energy,
            value: 4e7,
            seed,
        };
        let jobs = [job(10.0, 1), job(10.0, 2), job(20.0, 1)];
        let wall = 42.0;
        let before = status(&jobs, dir.path(), Check::Whole);
        assert!(
            before
                .iter()
                .all(|s| s.finished == 0 && s.seconds_left.is_none())
        );
        finished_folder(dir.path(), &jobs[0], wall);
        let s = status(&jobs, dir.path(), Check::Whole);
        assert_eq!(
            s[0],
            RadiusStatus {
                radius: 10.0,
                planned: 2,
                finished: 1,
                wall_seconds: wall,
                seconds_left: Some(wall),
                damaged: vec![],
            }
        );
        // No R = 20 run yet: 8× the R = 10 run's time (R³ = 8000 against 1000).
        assert_eq!((s[1].planned, s[1].finished), (1, 0));
        assert!((s[1].seconds_left.unwrap() - 8.0 * wall).abs() < 1e-9 * wall);
        // A folder whose summary does not read is damaged, not finished,
        // and named.
        std::fs::create_dir_all(dir.path().join("runs").join(jobs[2].name())).unwrap();
        let s = status(&jobs, dir.path(), Check::Whole);
        assert_eq!((s[1].finished, s[1].wall_seconds), (0, 0.0));
        assert_eq!(s[1].damaged.len(), 1);
        assert!(
            s[1].damaged[0].contains("R20_E4e7_seed1"),
            "{:?}",
            s[1].damaged
        );
        assert_eq!(s[0].seconds_left, Some(wall));
    }

    #[test]
    fn status_estimate_ignores_a_run_that_was_stopped_for_a_while() {
        let dir = tempfile::tempdir().unwrap();
        let job = |seed| Job {
            radius: 10.0,
            control: Control::Energy,
            value: 4e7,
            seed,
        };
        let jobs: Vec<Job> = (1..=5).map(job).collect();
        // Three finished runs of 100, 120 and 900 s (the last one paused).
        for (job, wall) in jobs.iter().zip([100.0, 120.0, 900.0]) {
            finished_folder(dir.path(), job, wall);
        }
        let s = status(&jobs, dir.path(), Check::Whole);
        assert_eq!((s[0].finished, s[0].wall_seconds), (3, 1120.0));
        // Two left at the median, 120 s each (the mean would say 373 s).
        assert_eq!(s[0].seconds_left, Some(240.0));
        assert_eq!(time_left(&s, 1), Some(240.0));
        assert_eq!(time_left(&s, 2), Some(120.0));
        // A radius with no finished run is scaled from the others by R³:
        // R = 20 is 8× R = 10, so 8 × 120 s for its one run.
        let more: Vec<Job> = jobs
            .iter()
            .cloned()
            .chain([Job {
                radius: 20.0,
                ..jobs[0]
            }])
            .collect();
        let s = status(&more, dir.path(), Check::Whole);
        assert_eq!(s[1].seconds_left, Some(960.0));
        assert_eq!(time_left(&s, 2), Some(600.0));
        // With nothing finished anywhere there is no estimate.
        let empty = tempfile::tempdir().unwrap();
        assert_eq!(
            time_left(&status(&jobs, empty.path(), Check::Whole), 2),
            None
        );
    }

    #[test]
    fn median_of_odd_even_and_no_values() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(vec![]), None);
    }

    #[test]
    fn energy_ranges() {
        assert_eq!(parse_energy_range("1:3:3").unwrap(), vec![1.0, 2.0, 3.0]);
        let l = parse_energy_range("1e7:1e9:3:log").unwrap();
        assert!((l[1] - 1e8).abs() < 1e-6);
        for bad in ["1:3", "3:1:4", "0:1:3", "1:2:1", "1:2:3:cubic", "a:b:c"] {
            assert_eq!(
                parse_energy_range(bad).unwrap_err().key,
                "--energy-range",
                "{bad}"
            );
        }
    }

    fn plan() -> Plan {
        Plan {
            radii: vec![20.0, 10.0],
            energies: vec![2.0e8, 1.0e8],
            speeds: vec![],
            strain_rates: vec![],
            seeds: vec![2, 1],
            scale_energy_with_mass: true,
            reference_radius: None,
            limits: vec![],
            config: Config::default(),
        }
    }

    #[test]
    fn jobs_are_sorted_and_scaled() {
        let jobs = plan().jobs();
        assert_eq!(jobs.len(), 8);
        assert_eq!(
            jobs[0],
            Job {
                radius: 10.0,
                control: Control::Energy,
                value: 0.25e8,
                seed: 1
            }
        );
        assert_eq!(
            jobs[7],
            Job {
                radius: 20.0,
                control: Control::Energy,
                value: 2.0e8,
                seed: 2
            }
        );
    }

    #[test]
    fn a_plan_of_speeds_runs_and_reads_back() {
        let plan = Plan {
            energies: vec![],
            speeds: vec![250.0, 100.0],
            scale_energy_with_mass: false,
            config: Config {
                loading: crate::config::Loading::Collision,
                ..Config::default()
            },
            ..plan()
        };
        plan.validate().unwrap();
        let jobs = plan.jobs();
        assert_eq!(jobs.len(), 2 * 2 * 2);
        assert!(jobs.iter().all(|j| j.control == Control::CollisionSpeed));
        assert_eq!(jobs[0].name(), "R10_V1e2_seed1");
        let cfg = jobs[0].config(&plan.config);
        assert_eq!(cfg.collision_speed, Some(100.0));
        assert_eq!(cfg.energy, Config::default().energy);
        assert_eq!(cfg.control(), (Control::CollisionSpeed, 100.0));
        // plan.toml keeps the speeds, not an empty energies list.
        let text = toml::to_string(&plan).unwrap();
        assert!(
            text.contains("speeds") && !text.contains("energies"),
            "{text}"
        );
        assert_eq!(toml::from_str::<Plan>(&text).unwrap(), plan);
        // A failure record names its run as the job did.
        let record = FailureRecord {
            radius: 10.0,
            control: Control::CollisionSpeed,
            energy: 100.0,
            seed: 1,
            failure: "x".into(),
        };
        assert_eq!(record.job(), jobs[0]);
        let back: FailureRecord =
            serde_json::from_str(&serde_json::to_string(&record).unwrap()).unwrap();
        assert_eq!(back, record);
    }

    #[test]
    fn presets() {
        let paper = Plan::preset("paper").unwrap();
        paper.validate().unwrap();
        let jobs = paper.jobs();
        assert_eq!(jobs.len(), 2 * 14 * 20);
        // At R = 30 the energies are scaled by (30/20)²: 1.6e8 → 3.6e8 erg.
        assert!(
            jobs.iter()
                .any(|j| j.radius == 30.0 && (j.value - 3.6e8).abs() < 1.0)
        );
        // R = 30 alone keeps R₀ = 20: the study's own R = 30 energies, to the
        // bit (its run names), not R = 20's.
        let r30 = Plan {
            radii: vec![30.0],
            ..paper.clone()
        };
        let names: Vec<String> = r30.jobs().iter().map(|j| j.name()).collect();
        assert!(
            names.contains(&"R30_E1.125e8_seed1".to_string()),
            "{names:?}"
        );
        assert!(names.contains(&"R30_E3.375e8_seed20".to_string()));
        assert_eq!(names.len(), 14 * 20);
        for name in Plan::PRESETS {
            Plan::preset(name).unwrap().validate().unwrap();
        }
        assert!(Plan::preset("nope").is_none());
        // Scaling: 4 radii × 14 × 20, R = 40 at 10 seeds, R = 60 at 6 seeds
        // and the 8 energies 1.2–2.4e8 (scaled by 9: 1.08e9–2.16e9 erg).
        let scaling = Plan::preset("scaling").unwrap();
        let jobs = scaling.jobs();
        let at = |r: f64| jobs.iter().filter(|j| j.radius == r).collect::<Vec<_>>();
        assert_eq!(jobs.len(), 4 * 14 * 20 + 14 * 10 + 8 * 6);
        assert!(at(40.0).iter().all(|j| j.seed <= 10));
        let r60 = at(60.0);
        assert!(r60.iter().all(|j| j.seed <= 6));
        let (lo, hi) = r60.iter().fold((f64::MAX, 0.0_f64), |(a, b), j| {
            (a.min(j.value), b.max(j.value))
        });
        assert!(
            (lo - 1.08e9).abs() < 1.0 && (hi - 2.16e9).abs() < 1.0,
            "{lo} {hi}"
        );
        // Its R = 20 and 30 runs are the paper preset's, to the name.
        let paper_names: Vec<String> = paper.jobs().iter().map(|j| j.name()).collect();
        let shared = jobs
            .iter()
            .filter(|j| j.radius == 20.0 || j.radius == 30.0)
            .map(|j| j.name())
            .collect::<Vec<_>>();
        assert_eq!(shared, paper_names);
        // A limit survives the plan file's round trip, and bad ones are refused.
        let text = toml::to_string(&scaling).unwrap();
        assert_eq!(toml::from_str::<Plan>(&text).unwrap(), scaling);
        // A plan written before `projectile_mass` had "fraction" as its
        // default keeps its shells.
        let old = "radii = [20.0]\nenergies = [1e8]\nseeds = [1]\n\
                   [config]\nprojectile_shells = 1\n";
        let old: Plan = toml::from_str(old).unwrap();
        assert_eq!(
            old.config.projectile_mass,
            crate::config::ProjectileMass::Shells
        );
        let e = toml::from_str::<Plan>(
            "radii = [20.0]\nenergies = [1e8]\nseeds = [1]\n[config]\nradus = 3.0\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("radus"), "{e}");
        for (limit, key) in [
            (
                RadiusLimit {
                    radius: 40.0,
                    max_seeds: Some(0),
                    energy_window: None,
                },
                "limits.max_seeds",
            ),
            (
                RadiusLimit {
                    radius: 40.0,
                    max_seeds: None,
                    energy_window: Some([2.0, 1.0]),
                },
                "limits.energy_window",
            ),
            (
                RadiusLimit {
                    radius: -1.0,
                    max_seeds: None,
                    energy_window: None,
                },
                "limits.radius",
            ),
        ] {
            let bad = Plan {
                limits: vec![limit],
                ..scaling.clone()
            };
            assert_eq!(bad.validate().unwrap_err().key, key);
        }
    }

    #[test]
    fn runs_start_seed_by_seed() {
        let jobs = plan().jobs();
        let order: Vec<_> = execution_order(&jobs)
            .into_iter()
            .map(|k| &jobs[k])
            .collect();
        assert_eq!(order.len(), jobs.len());
        // Within a radius, seeds never decrease and each seed scans energy upward.
        for w in order.windows(2) {
            let (a, b) = (w[0], w[1]);
            assert!(a.radius <= b.radius);
            if a.radius == b.radius {
                assert!(a.seed < b.seed || (a.seed == b.seed && a.value < b.value));
            }
        }
    }

    #[test]
    fn shards_partition_the_plan() {
        let jobs = plan().jobs();
        let mut union: Vec<Job> = (1..=3)
            .flat_map(|k| Shard { index: k, count: 3 }.select(jobs.clone()))
            .collect();
        union.sort_by(|a, b| {
            a.radius
                .total_cmp(&b.radius)
                .then(a.value.total_cmp(&b.value))
                .then(a.seed.cmp(&b.seed))
        });
        assert_eq!(union, jobs);
        assert!(
            "0/3".parse::<Shard>().is_err()
                && "4/3".parse::<Shard>().is_err()
                && "x".parse::<Shard>().is_err()
        );
    }

    #[test]
    fn human_durations() {
        assert_eq!(human_duration(45.0), "45 s");
        assert_eq!(human_duration(720.0), "12 min");
        assert_eq!(human_duration(3.4 * 3600.0), "3.4 h");
    }
}
