//! The plan of a sweep: its radii, sweep points and seeds, the base
//! configuration, presets, jobs (one run each) and shards.

use super::locate::Locate;
use crate::config::{Config, ConfigError, Control};
use crate::error::RunError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The most runs a plan may have: more is a mistake (a typo in `--seeds`),
/// refused before anything is allocated or written.
pub const MAX_RUNS: usize = 1_000_000;

/// A run's identity and the order of runs live with the study folder that
/// keeps them ([`crate::study`]); the plan makes them.
pub use crate::study::Job;
pub(crate) use crate::study::control_of_name;

/// The relative cost of a run of radius `radius` (cm): R³, its polygon
/// count (∝ R²) times its duration (∝ R: the waves cross a larger disc
/// for longer) up to a constant. [`super::status()`] scales by it, from the other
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
    /// Find E_c by itself: the energies are a coarse grid, and energies and
    /// seeds are added round by round around the peaks until E_c's interval
    /// is as narrow as asked ([`super::locate`]). Absent: run the grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub locate: Option<Locate>,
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
    /// The locate's run budget at this radius, in place of `locate.max_runs`
    /// (the plan's grid at this radius included): a large disc's runs cost
    /// (R/20)³ times a small one's, so its budget is set apart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub locate_max_runs: Option<usize>,
    /// The stop rule's longest run at this radius (s), in place of
    /// `[config]`'s `max_duration`: the rule's least duration grows with the
    /// radius (`min_duration_per_radius` × R), so a cap fit for small discs
    /// cuts large ones short while they still break.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_duration: Option<f64>,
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
    /// Locate E_c ([`Plan::locate`]): the plan's `[locate]`, or the
    /// defaults when it has none.
    pub locate: bool,
    /// The locate's relative half-width goal (`locate.width`); implies `locate`.
    pub locate_width: Option<f64>,
    /// The locate's run budget per radius (`locate.max_runs`); implies `locate`.
    pub locate_max_runs: Option<usize>,
    /// The locate's estimator (`locate.estimator`); implies `locate`.
    pub locate_estimator: Option<crate::analysis::EcEstimator>,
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
            locate: None,
            config: Config::default(),
        }
    }

    /// The plan a sweep starts from: a plan file, a named preset, or
    /// neither ([`Plan::bare`]); both is a mistake. The error names the
    /// flag (`--plan`, `--preset`) and what is wrong.
    pub fn from_source(plan: Option<&Path>, preset: Option<&str>) -> Result<Plan, RunError> {
        match (plan, preset) {
            (Some(_), Some(_)) => Err(RunError::Input(
                "`--plan` and `--preset` exclude each other: give one".into(),
            )),
            (Some(path), None) => Plan::load(path),
            (None, Some(name)) => Plan::preset(name).ok_or_else(|| {
                RunError::Usage(ConfigError {
                    key: "--preset".into(),
                    value: name.into(),
                    allowed: format!("one of {}", Plan::PRESETS.join(", ")),
                })
            }),
            (None, None) => Ok(Plan::bare()),
        }
    }

    /// A plan file (TOML); the error names the file and what is wrong.
    pub fn load(path: &Path) -> Result<Plan, RunError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            RunError::Usage(ConfigError {
                key: "--plan".into(),
                value: path.display().to_string(),
                allowed: format!("a readable TOML file ({e})"),
            })
        })?;
        toml::from_str::<Plan>(&text)
            .map_err(|e| RunError::Input(format!("in {}: {e}", path.display())))
    }

    /// The plan with `changes` applied, then checked ([`Plan::validate`]).
    /// The error is a user's mistake, in words that name the flag or key.
    pub fn with_changes(mut self, changes: &PlanChanges) -> Result<Plan, RunError> {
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
            return Err(RunError::Input(format!(
                "invalid `{second}` together with `{first}`: give one of them"
            )));
        }
        // One axis given replaces the plan's, whichever it was.
        if !given.is_empty() {
            (self.energies, self.speeds, self.strain_rates) = (vec![], vec![], vec![]);
        }
        if let Some(r) = &c.energy_range {
            self.energies = parse_energy_range(r)?;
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
                return Err(RunError::Usage(ConfigError {
                    key: "--seeds".into(),
                    value: n.to_string(),
                    allowed: format!("from 1 to {MAX_RUNS} (a larger plan is a mistake)"),
                }));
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
        if c.locate
            || c.locate_width.is_some()
            || c.locate_max_runs.is_some()
            || c.locate_estimator.is_some()
        {
            let locate = self.locate.get_or_insert_with(Default::default);
            if let Some(w) = c.locate_width {
                locate.width = w;
            }
            if let Some(n) = c.locate_max_runs {
                locate.max_runs = n;
            }
            if let Some(e) = c.locate_estimator {
                locate.estimator = e;
            }
        }
        self.validate()?;
        Ok(self)
    }
}

/// A plan's error: `key` = `value` is not `allowed`.
fn bad(key: &str, value: String, allowed: &str) -> ConfigError {
    ConfigError {
        key: key.into(),
        value,
        allowed: allowed.into(),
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
                locate: None,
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
                        locate_max_runs: None,
                        max_duration: None,
                    },
                    RadiusLimit {
                        radius: 60.0,
                        max_seeds: Some(6),
                        energy_window: Some([1.2e8, 2.4e8]),
                        locate_max_runs: None,
                        max_duration: None,
                    },
                ],
                locate: None,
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
                locate: None,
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
        self.validate_radii()?;
        let given = self.validate_axis()?;
        self.validate_size(given)?;
        for job in self.jobs() {
            self.config_of(&job).validate()?;
        }
        if let Some(locate) = &self.locate {
            locate.validate(self)?;
        }
        Ok(())
    }

    /// The radii, the reference radius and the per-radius limits.
    fn validate_radii(&self) -> Result<(), ConfigError> {
        if self.radii.is_empty() {
            return Err(bad("radii", "[]".into(), "at least one radius (cm)"));
        }
        if let Some(r) = self.radii.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
            return Err(bad("radii", r.to_string(), "finite radii > 0 cm"));
        }
        // A rectangle's or an outline's size is its own keys': radii would
        // run the same specimen again under other names.
        let sized_by_radius = matches!(
            self.config.specimen,
            crate::config::Specimen::Disc | crate::config::Specimen::Ring
        );
        if !sized_by_radius && self.radii.len() > 1 {
            return Err(bad(
                "radii",
                format!("{} radii", self.radii.len()),
                &format!(
                    "one radius for specimen = \"{}\" (its size is its own keys'; a sweep of sizes is one plan per size)",
                    self.config.specimen.name()
                ),
            ));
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
            if let Some(t) = l.max_duration.filter(|t| !(t.is_finite() && *t > 0.0)) {
                return Err(bad(
                    "limits.max_duration",
                    t.to_string(),
                    "a finite duration > 0 s",
                ));
            }
            if let Some(n) = l.locate_max_runs
                && self.locate.is_none()
            {
                return Err(bad(
                    "limits.locate_max_runs",
                    n.to_string(),
                    "a budget of a plan with [locate] (this plan has none)",
                ));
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
        Ok(())
    }

    /// The one axis the plan varies (energies, speeds or strain rates) and
    /// its values, against the loading and the energy scaling; returns the
    /// axis's key.
    fn validate_axis(&self) -> Result<&'static str, ConfigError> {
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
        Ok(given[0])
    }

    /// The plan's size: at most [`MAX_RUNS`] runs, at least one seed.
    fn validate_size(&self, given: &str) -> Result<(), ConfigError> {
        let values = self.axis().1;
        let runs = self.radii.len() * values.len() * self.seeds.len();
        if runs > MAX_RUNS {
            return Err(bad(
                "seeds",
                format!(
                    "{} radii × {} {} × {} seeds",
                    self.radii.len(),
                    values.len(),
                    given,
                    self.seeds.len()
                ),
                &format!("a plan of at most {MAX_RUNS} runs"),
            ));
        }
        if self.seeds.is_empty() {
            return Err(bad("seeds", "[]".into(), "at least one seed"));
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

    /// The configuration of `job`: [`Job::config`] of the plan's `[config]`,
    /// with its radius's `[[limits]]` `max_duration` if it has one. Every
    /// run of the plan is made with this, and checked against it.
    pub fn config_of(&self, job: &Job) -> Config {
        let mut cfg = job.config(&self.config);
        if let Some(t) = self
            .limits
            .iter()
            .find(|l| l.radius == job.radius)
            .and_then(|l| l.max_duration)
        {
            cfg.max_duration = t;
        }
        cfg
    }

    /// The radii at which the stop rule cannot end a run before its cap: its
    /// least duration, `min_duration_per_radius` × the specimen's extent, is
    /// not below `max_duration` (radius cm, least duration s, cap s). Runs
    /// there all stop at the cap, breaking or not. A lower bound of the
    /// runs' own least duration, which starts at the impact (later for a
    /// plate's offset or a collision's gap).
    pub fn cut_short(&self) -> Vec<(f64, f64, f64)> {
        let mut out: Vec<(f64, f64, f64)> = Vec::new();
        for job in self.jobs() {
            let cfg = self.config_of(&job);
            let least = cfg.least_duration();
            let rule =
                cfg.fixed_duration().is_none() && cfg.loading != crate::config::Loading::Platens;
            if rule && least >= cfg.max_duration && out.last().is_none_or(|l| l.0 != job.radius) {
                out.push((job.radius, least, cfg.max_duration));
            }
        }
        out
    }

    /// What a sweep of this plan says of each radius in [`Plan::cut_short`]
    /// before it starts (the CLI and Python alike).
    pub fn cut_short_warnings(&self) -> Vec<String> {
        self.cut_short()
            .into_iter()
            .map(|(radius, least, cap)| {
                format!(
                    "at R = {radius} cm the stop rule's least duration ({least:e} s, \
                     min_duration_per_radius × the specimen's extent, from the impact) is not \
                     below max_duration = {cap:e} s: every run there stops at max_duration, \
                     breaking or not; give the radius a cap of its own ([[limits]] \
                     max_duration in the plan, e.g. {:e} s)",
                    2.5 * least
                )
            })
            .collect()
    }

    /// `locate` as it applies at `radius`: its run budget replaced by the
    /// radius's `[[limits]]` `locate_max_runs`, if it has one.
    pub fn locate_at(&self, locate: &Locate, radius: f64) -> Locate {
        let budget = self
            .limits
            .iter()
            .find(|l| l.radius == radius)
            .and_then(|l| l.locate_max_runs);
        Locate {
            max_runs: budget.unwrap_or(locate.max_runs),
            ..locate.clone()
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
