//! A sweep that finds E_c by itself (a plan's `[locate]`, `brittle sweep
//! --locate`): the plan's energies are a coarse grid; then, round by round,
//! energies are added around the peaks of m_2/m_tot and of M2/M1 (or seeds
//! where the scatter is largest) until E_c's bootstrap interval is as narrow
//! as asked, or the run budget is spent.
//!
//! * **A pure function of the runs folder.** Round 0 is the plan's grid.
//!   Round r + 1 is decided ([`decide`]) from the runs of rounds 0..=r
//!   only, once all of them have finished (or failed): [`replay`] rebuilds
//!   the rounds from the finished runs, so a killed, re-run, sharded or
//!   doubled locate sweep takes the same decisions from the same runs.
//! * **Every process helps with the round at hand.** With `--shard K/N` a
//!   process runs its share of the round first, then whatever of the round
//!   no other process has started; a run another process holds is waited
//!   for (the round's decision needs it). So N shards share each round, and
//!   one shard alone still finishes the whole locate.
//! * **What was decided is written down**: `DIR/locate.toml`, after every
//!   round: per radius, each round's energies and seeds and why, and the
//!   estimates of E_c with their intervals.
//!
//! Estimates are [`crate::analysis::peak_estimates`], the numbers `brittle
//! analyze --bootstrap runs` reports, with the same bootstrap streams (1 for
//! m_2/m_tot, 2 for M2/M1): each energy's runs resampled apart, so the
//! interval the locate stops at is that analysis's. `analyze`'s default
//! resamples seeds with all their runs (a seed carries over from energy to
//! energy), which gives somewhat different intervals; the locate keeps its
//! own so that its rounds replay as they were decided.

use super::{Job, Outcome, Plan, Shard};
use crate::analysis::stats::{self, top_within_errors};
use crate::analysis::{EcEstimator, FIT_LEVEL, Interval, peak_estimates};
use crate::config::ConfigError;
use crate::error::RunError;
use crate::files::write_atomic;
use crate::options::RunOptions;
use crate::output::read::read_summary;
use crate::study::{RunRow, failure_path};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file a locate sweep writes its rounds and estimates to.
pub const LOCATE_FILE: &str = "locate.toml";

/// A bound on the rounds of one radius: far more than a budget of
/// [`Locate::max_runs`] runs can buy in useful rounds; reached only by a
/// response that keeps moving its peak outwards.
pub const MAX_ROUNDS: usize = 200;

/// Which peak a locate sweep narrows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Observable {
    /// m_2/m_tot, the second largest fragment's mass fraction (the paper's
    /// E_c; `analyze`'s E_c).
    MSecond,
    /// M2/M1, the average fragment mass without the largest (g).
    M2OverM1,
}

impl Observable {
    /// How the report names it.
    pub fn label(self) -> &'static str {
        match self {
            Observable::MSecond => "m_2/m_tot",
            Observable::M2OverM1 => "M2/M1",
        }
    }

    /// Its value for one run.
    fn of(self, o: &Observation) -> f64 {
        match self {
            Observable::MSecond => o.m_second,
            Observable::M2OverM1 => o.m2_over_m1,
        }
    }

    /// The bootstrap stream `brittle analyze` uses for this peak.
    fn bootstrap_seed(self) -> u64 {
        match self {
            Observable::MSecond => 1,
            Observable::M2OverM1 => 2,
        }
    }
}

/// A plan's `[locate]`: how a sweep finds E_c by itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Locate {
    /// The peaks to narrow: `"m_second"` (m_2/m_tot) and/or `"m2_over_m1"`
    /// (M2/M1) [default: both].
    #[serde(default = "Locate::both")]
    pub peaks: Vec<Observable>,
    /// Which estimate of each peak's position is narrowed: `"fit"` (the
    /// least-squares parabola in ln E_0 through the top above half its
    /// maximum), `"parabola"` (the vertex through the top three points,
    /// analyze's default) or `"top-centre"` [default: fit]. On the noise of
    /// real runs the fit's error falls as runs are added on a fine grid and
    /// the parabola's does not (docs/locate/README.md).
    #[serde(default = "Locate::default_estimator")]
    pub estimator: EcEstimator,
    /// The goal: each peak's 95% bootstrap interval no wider than ±`width`
    /// × its estimate (relative; 0.05 is ±5%) [default: 0.05], and the grid
    /// around it fine ([`PeakReading::grid_fine`]).
    #[serde(default = "Locate::default_width")]
    pub width: f64,
    /// At most this many runs per radius, the plan's grid included (finished
    /// and failed) [default: 400].
    #[serde(default = "Locate::default_max_runs")]
    pub max_runs: usize,
    /// Seeds added at once to an energy whose scatter is largest [default:
    /// the number of the plan's seeds].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed_step: Option<usize>,
    /// The fewest runs at each point a peak's estimate rests on (the grid
    /// maximum and its two neighbours) before its interval is believed
    /// [default: 10]: a percentile bootstrap of five values is narrower
    /// than the scatter it stands for.
    #[serde(default = "Locate::default_min_seeds")]
    pub min_seeds: usize,
}

impl Default for Locate {
    fn default() -> Locate {
        Locate {
            peaks: Locate::both(),
            estimator: Locate::default_estimator(),
            width: Locate::default_width(),
            max_runs: Locate::default_max_runs(),
            seed_step: None,
            min_seeds: Locate::default_min_seeds(),
        }
    }
}

impl Locate {
    fn both() -> Vec<Observable> {
        vec![Observable::MSecond, Observable::M2OverM1]
    }
    fn default_estimator() -> EcEstimator {
        EcEstimator::Fit
    }
    fn default_width() -> f64 {
        0.05
    }
    fn default_max_runs() -> usize {
        400
    }
    fn default_min_seeds() -> usize {
        10
    }

    /// Check it against the plan it is part of; errors name the key.
    pub fn validate(&self, plan: &Plan) -> Result<(), ConfigError> {
        let bad = |key: &str, value: String, allowed: String| ConfigError {
            key: format!("locate.{key}"),
            value,
            allowed,
        };
        if self.peaks.is_empty() {
            return Err(bad(
                "peaks",
                "[]".into(),
                "one or both of \"m_second\" and \"m2_over_m1\"".into(),
            ));
        }
        if !(self.width.is_finite() && self.width > 0.0 && self.width < 1.0) {
            return Err(bad(
                "width",
                self.width.to_string(),
                "a relative half-width 0 < width < 1 (0.05 is ±5%)".into(),
            ));
        }
        if self.seed_step == Some(0) {
            return Err(bad("seed_step", "0".into(), "at least 1 seed".into()));
        }
        if self.min_seeds == 0 {
            return Err(bad("min_seeds", "0".into(), "at least 1 run".into()));
        }
        let (control, _) = plan.axis();
        if !control.is_energy() {
            return Err(bad(
                "",
                format!("a sweep of {}", control.key()),
                "a sweep of energies: a locate places energies".into(),
            ));
        }
        if plan.config.loading == crate::config::Loading::Collision {
            return Err(bad(
                "",
                "loading = \"collision\"".into(),
                "a loading of one disc (projectile, plate, explosion): a collision's \
                 two discs have one E_c each"
                    .into(),
            ));
        }
        let jobs = plan.jobs();
        for &radius in &plan.radii {
            let grid: Vec<&Job> = jobs.iter().filter(|j| j.radius == radius).collect();
            let mut energies: Vec<f64> = grid.iter().map(|j| j.value).collect();
            energies.dedup();
            if energies.len() < 3 {
                return Err(ConfigError {
                    key: "energies".into(),
                    value: format!("{} at R = {radius} cm", energies.len()),
                    allowed: "at least 3 energies at every radius for a locate (a peak needs \
                              three points)"
                        .into(),
                });
            }
            let budget = plan.locate_at(self, radius).max_runs;
            if grid.len() > budget {
                let from_limit = plan
                    .limits
                    .iter()
                    .any(|l| l.radius == radius && l.locate_max_runs.is_some());
                return Err(ConfigError {
                    key: if from_limit {
                        "limits.locate_max_runs".into()
                    } else {
                        "locate.max_runs".into()
                    },
                    value: budget.to_string(),
                    allowed: format!(
                        "at least the plan's grid of {} runs at R = {radius} cm",
                        grid.len()
                    ),
                });
            }
        }
        Ok(())
    }
}

/// What a locate reads of one finished run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// E_0 (erg).
    pub energy: f64,
    /// Seed.
    pub seed: u64,
    /// m_2/m_tot.
    pub m_second: f64,
    /// M2/M1 (g), 0 for a single fragment (as `analyze` takes it).
    pub m2_over_m1: f64,
}

impl Observation {
    /// A finished run's row.
    pub fn of(row: &RunRow) -> Observation {
        Observation {
            energy: row.control_value,
            seed: row.seed,
            m_second: row.m_second / row.total_mass,
            m2_over_m1: if row.m1 > 0.0 { row.m2 / row.m1 } else { 0.0 },
        }
    }
}

/// A peak as the runs so far place it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PeakReading {
    /// Which peak.
    pub observable: Observable,
    /// Its position with its 95% bootstrap interval (erg), by the locate's
    /// estimator.
    pub ec: Option<Interval>,
    /// The interval's half-width relative to the estimate, (hi − lo)/2/value.
    pub half_width: Option<f64>,
    /// Whether the grid is as fine as the goal around the peak: the grid
    /// maximum inside the grid, and its neighbours within a factor 1 +
    /// 2 × width of it (the parabola's vertex is then within ±2 × width of
    /// the grid maximum, its bias a small part of that; closer points would
    /// make it noisier, the vertex of three noisy points moving as σ/h). The bootstrap interval holds only the scatter of the
    /// runs, not the error of placing a peak between coarse points (a
    /// parabola through 1, 2 and 4 × 10⁸ erg puts a peak at 1.7 × 10⁸
    /// near 2.3 × 10⁸, with a narrow interval around the wrong place).
    pub grid_fine: bool,
    /// Whether the grid maximum and its neighbours have at least
    /// [`Locate::min_seeds`] runs each.
    pub seeds_enough: bool,
    /// Whether it is located as asked: the interval within ±width, the
    /// grid fine and the seeds enough.
    pub narrow: bool,
}

/// Runs a round adds: at each energy (erg), these seeds.
pub type RoundRuns = Vec<(f64, Vec<u64>)>;

/// What comes after the runs so far.
#[derive(Clone, Debug, PartialEq)]
pub enum Next {
    /// Nothing more: why (located, budget spent, no peak to find).
    Done(String),
    /// These runs, and why.
    Round(String, RoundRuns),
}

/// `x` rounded to `digits` significant digits: the double nearest the
/// short decimal (1.5e7, not the 14999999.999999998 of scaling and back).
fn round_to(x: f64, digits: usize) -> f64 {
    format!("{x:.*e}", digits - 1)
        .parse()
        .expect("a formatted number parses")
}

/// A new energy near `target`, strictly between `lo` and `hi` (erg), with
/// as few significant digits as keep it there and off `taken`: run names
/// like `R20_E1.26e8_seed1`, not the midpoint's seventeen digits.
fn new_energy(target: f64, lo: f64, hi: f64, taken: &[f64]) -> Option<f64> {
    (3..=15)
        .map(|d| round_to(target, d))
        .find(|&e| lo < e && e < hi && !taken.contains(&e))
}

/// The energies the runs so far have, ascending, each with its runs'
/// observations.
fn points(obs: &[Observation]) -> Vec<(f64, Vec<Observation>)> {
    let mut energies: Vec<f64> = obs.iter().map(|o| o.energy).collect();
    energies.sort_by(f64::total_cmp);
    energies.dedup();
    energies
        .into_iter()
        .map(|e| {
            let mut at: Vec<Observation> = obs.iter().filter(|o| o.energy == e).copied().collect();
            at.sort_by_key(|o| o.seed);
            (e, at)
        })
        .collect()
}

/// Where each of `locate`'s peaks is, from `obs`.
pub fn readings(locate: &Locate, obs: &[Observation]) -> Vec<PeakReading> {
    let points = points(obs);
    let x: Vec<f64> = points.iter().map(|p| p.0).collect();
    locate
        .peaks
        .iter()
        .map(|&observable| {
            let values: Vec<Vec<f64>> = points
                .iter()
                .map(|p| p.1.iter().map(|o| observable.of(o)).collect())
                .collect();
            let ec = peak_estimates(&x, &values, observable.bootstrap_seed()).by(locate.estimator);
            let half_width = ec.and_then(|i| Some((i.hi? - i.lo?) / 2.0 / i.value));
            let top = values.iter().flatten().fold(0.0_f64, |a, &b| a.max(b));
            let grid_fine = grid_fine(&x, &values, locate.width, locate.estimator);
            let seeds_enough =
                lacking_seeds(&values, locate.min_seeds, locate.estimator).is_empty();
            PeakReading {
                observable,
                ec,
                half_width,
                grid_fine,
                seeds_enough,
                narrow: top > 0.0
                    && grid_fine
                    && seeds_enough
                    && half_width.is_some_and(|w| w <= locate.width),
            }
        })
        .collect()
}

/// The index of the largest mean of `values` (the last of equal ones, as
/// the analysis's peak takes it) and the means.
fn grid_maximum(values: &[Vec<f64>]) -> (usize, Vec<f64>, Vec<f64>) {
    let (mean, se): (Vec<f64>, Vec<f64>) = values
        .iter()
        .map(|v| crate::analysis::stats::mean_stderr(v))
        .unzip();
    let k = (0..mean.len())
        .max_by(|&a, &b| mean[a].total_cmp(&mean[b]))
        .expect("a point or more");
    (k, mean, se)
}

/// The points an estimate of the peak of `values` rests on: the grid
/// maximum and its two neighbours for the three-point parabola and the
/// centre of the top; the top's stretch above half its maximum
/// ([`stats::top_stretch`]) for the fit.
fn rests_on(values: &[Vec<f64>], estimator: EcEstimator) -> (usize, usize) {
    let (k, mean, se) = grid_maximum(values);
    match estimator {
        EcEstimator::Parabola | EcEstimator::TopCentre => {
            (k.saturating_sub(1), (k + 1).min(values.len() - 1))
        }
        EcEstimator::Fit => stats::top_stretch(&mean, &se, FIT_LEVEL),
    }
}

/// The fewest points the fit of the top needs across its stretch before
/// the grid counts as fine: five, two more than fix a parabola, so that
/// its vertex is a least-squares estimate rather than an interpolation.
pub const FIT_POINTS: usize = 5;

/// The points the estimate rests on ([`rests_on`]) with fewer than `min`
/// runs.
fn lacking_seeds(values: &[Vec<f64>], min: usize, estimator: EcEstimator) -> Vec<usize> {
    let (lo, hi) = rests_on(values, estimator);
    (lo..=hi).filter(|&i| values[i].len() < min).collect()
}

/// Whether the grid is fine around the peak of `values` over `x`
/// ([`PeakReading::grid_fine`]). For the parabola and the centre of the
/// top: the grid maximum inside the grid with both neighbours within a
/// factor 1 + 2 × `width`. For the fit: the top's stretch has
/// [`FIT_POINTS`] points or more and a point below it on each side (the
/// whole top is on the grid).
fn grid_fine(x: &[f64], values: &[Vec<f64>], width: f64, estimator: EcEstimator) -> bool {
    let (k, _, _) = grid_maximum(values);
    match estimator {
        EcEstimator::Parabola | EcEstimator::TopCentre => {
            let finest = 1.0 + 2.0 * width;
            k > 0 && k + 1 < x.len() && x[k] / x[k - 1] <= finest && x[k + 1] / x[k] <= finest
        }
        EcEstimator::Fit => {
            let (lo, hi) = rests_on(values, estimator);
            lo > 0 && hi + 1 < x.len() && hi + 1 - lo >= FIT_POINTS
        }
    }
}

/// The runs that would narrow one peak: `values[i]` at energies `x[i]`
/// (ascending), `seeds[i]` the seeds run there, `first_seeds` those a new
/// energy starts with. Beyond the grid's end when the peak is at an end.
/// Then, until the grid is fine ([`grid_fine`]): for the parabola and the
/// centre of the top, the geometric midpoints of the maximum's two
/// neighbouring intervals that are wider than a factor 1 + 2 × `width`;
/// for the fit, the grid extended where the top's stretch reaches its end,
/// else the midpoints of every interval across the stretch and its two
/// flanks while it has fewer than [`FIT_POINTS`] points. Once it is fine,
/// seeds up to `min_seeds` (at least `step`) at the points the estimate
/// rests on ([`rests_on`]) where they have fewer; then `step` more seeds at
/// the points it rests on (for the parabola and the centre, also the top the
/// maximum does not stand out from) whose standard error is at least half
/// the largest among them.
fn runs_for_peak(
    x: &[f64],
    values: &[Vec<f64>],
    seeds: &[Vec<u64>],
    first_seeds: &[u64],
    (width, step, min_seeds, estimator): (f64, usize, usize, EcEstimator),
) -> (String, RoundRuns) {
    let n = x.len();
    let (k, mean, _) = grid_maximum(values);
    let at = |e: f64| (e, first_seeds.to_vec());
    // A new energy beyond the grid's lower or upper end, a grid step out.
    let beyond = |lower: bool| match lower {
        true => new_energy(x[0] * x[0] / x[1], 0.0, x[0], x),
        false => new_energy(x[n - 1] * x[n - 1] / x[n - 2], x[n - 1], f64::INFINITY, x),
    };
    if mean[k] <= 0.0 {
        // Nothing broke off at any energy yet: go up.
        return (
            "no peak yet: the grid extended upwards".into(),
            beyond(false).map(at).into_iter().collect(),
        );
    }
    if k == 0 || k + 1 == n {
        let side = if k == 0 { "lower" } else { "upper" };
        return (
            format!("the peak at the grid's {side} end: the grid extended"),
            beyond(k == 0).map(at).into_iter().collect(),
        );
    }
    let mut runs: RoundRuns = Vec::new();
    if estimator == EcEstimator::Fit {
        let (lo, hi) = rests_on(values, estimator);
        let mut why = "";
        if lo == 0 || hi + 1 == n {
            why = "the top at half maximum reaches the grid's end: the grid extended";
            if lo == 0 {
                runs.extend(beyond(true).map(at));
            }
            if hi + 1 == n {
                runs.extend(beyond(false).map(at));
            }
        } else if hi + 1 - lo < FIT_POINTS {
            why = "energies added across the top at half maximum";
            for j in lo - 1..=hi {
                let (a, b) = (x[j], x[j + 1]);
                runs.extend(new_energy((a * b).sqrt(), a, b, x).map(at));
            }
        }
        if !runs.is_empty() {
            return (format!("{why} (peak at {:e} erg)", x[k]), runs);
        }
        return more_seeds(x, values, seeds, (step, min_seeds, estimator));
    }
    for j in [k - 1, k + 1] {
        let (lo, hi) = (x[j].min(x[k]), x[j].max(x[k]));
        if hi / lo > 1.0 + 2.0 * width
            && let Some(e) = new_energy((lo * hi).sqrt(), lo, hi, x)
        {
            runs.push(at(e));
        }
    }
    if !runs.is_empty() {
        return (
            format!("energies added around the peak at {:e} erg", x[k]),
            runs,
        );
    }
    more_seeds(x, values, seeds, (step, min_seeds, estimator))
}

/// Seeds where a peak whose grid is fine needs them: up to `min_seeds` (at
/// least `step`) at the points its estimate rests on that have fewer, else
/// `step` more at those of them (and, for the parabola and the centre of
/// the top, of the top the maximum does not stand out from) whose standard
/// error is at least half the largest.
fn more_seeds(
    x: &[f64],
    values: &[Vec<f64>],
    seeds: &[Vec<u64>],
    (step, min_seeds, estimator): (usize, usize, EcEstimator),
) -> (String, RoundRuns) {
    let (k, mean, se) = grid_maximum(values);
    let mut runs: RoundRuns = Vec::new();
    let more = |i: usize, n: usize| {
        let last = seeds[i].iter().copied().max().unwrap_or(0);
        (x[i], (last + 1..=last + n as u64).collect::<Vec<u64>>())
    };
    let lacking = lacking_seeds(values, min_seeds, estimator);
    if !lacking.is_empty() {
        let runs = lacking
            .iter()
            .map(|&i| more(i, step.max(min_seeds - values[i].len())))
            .collect();
        return (
            format!(
                "the grid fine around the peak at {:e} erg: seeds added to {min_seeds} where \
                 it rests on fewer",
                x[k]
            ),
            runs,
        );
    }
    let (lo, hi) = rests_on(values, estimator);
    let window: Vec<usize> = match estimator {
        EcEstimator::Fit => (lo..=hi).collect(),
        EcEstimator::Parabola | EcEstimator::TopCentre => {
            let (top_lo, top_hi) = top_within_errors(&mean, &se);
            (top_lo.min(lo)..=top_hi.max(hi)).collect()
        }
    };
    let largest = window.iter().map(|&i| se[i]).fold(0.0_f64, f64::max);
    for &i in &window {
        if se[i] >= 0.5 * largest {
            runs.push(more(i, step));
        }
    }
    (
        format!(
            "the grid fine around the peak at {:e} erg: seeds added where the scatter is largest",
            x[k]
        ),
        runs,
    )
}

/// The next step of a locate at one radius, from the observations of every
/// finished run of its rounds so far (`spent` runs, the failed ones
/// counted), a pure function of them: its peaks' readings, and what to run
/// next or why nothing.
pub fn decide(
    locate: &Locate,
    first_seeds: &[u64],
    obs: &[Observation],
    spent: usize,
) -> (Vec<PeakReading>, Next) {
    let readings = readings(locate, obs);
    if readings.iter().all(|r| r.narrow) {
        let widths: Vec<String> = readings
            .iter()
            .map(|r| {
                format!(
                    "{} ±{:.1}%",
                    r.observable.label(),
                    100.0 * r.half_width.unwrap_or(0.0)
                )
            })
            .collect();
        return (
            readings,
            Next::Done(format!("located: {}", widths.join(", "))),
        );
    }
    let left = locate.max_runs.saturating_sub(spent);
    if left == 0 {
        return (
            readings,
            Next::Done(format!("run budget spent ({} runs)", locate.max_runs)),
        );
    }
    let points = points(obs);
    let x: Vec<f64> = points.iter().map(|p| p.0).collect();
    let seeds: Vec<Vec<u64>> = points
        .iter()
        .map(|p| p.1.iter().map(|o| o.seed).collect())
        .collect();
    let step = locate.seed_step.unwrap_or(first_seeds.len());
    let mut whys = Vec::new();
    let mut runs: RoundRuns = Vec::new();
    for r in readings.iter().filter(|r| !r.narrow) {
        let values: Vec<Vec<f64>> = points
            .iter()
            .map(|p| p.1.iter().map(|o| r.observable.of(o)).collect())
            .collect();
        let (why, more) = runs_for_peak(
            &x,
            &values,
            &seeds,
            first_seeds,
            (locate.width, step, locate.min_seeds, locate.estimator),
        );
        whys.push(format!("{}: {why}", r.observable.label()));
        for (e, s) in more {
            match runs.iter_mut().find(|(f, _)| *f == e) {
                Some((_, t)) => {
                    t.extend(s);
                    t.sort_unstable();
                    t.dedup();
                }
                None => runs.push((e, s)),
            }
        }
    }
    // Within the budget: whole energies in the order decided, the last cut.
    let mut room = left;
    runs.retain_mut(|(_, s)| {
        s.truncate(room);
        room -= s.len();
        !s.is_empty()
    });
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    if runs.is_empty() {
        return (
            readings,
            Next::Done(format!(
                "nothing left to add that would narrow it ({})",
                whys.join("; ")
            )),
        );
    }
    (readings, Next::Round(whys.join("; "), runs))
}

/// What a locate finds of one of its runs in the folder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunState {
    /// Finished, with what it says.
    Finished(Observation),
    /// Failed (a blow-up record): it counts as spent, and says nothing.
    Failed,
    /// Neither yet.
    Missing,
}

/// One round of a locate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Round {
    /// Why it was run.
    pub why: String,
    /// Its runs: at each energy (erg), these seeds.
    pub runs: RoundRuns,
}

impl Round {
    /// Its jobs at `radius`.
    pub fn jobs(&self, radius: f64) -> Vec<Job> {
        self.runs
            .iter()
            .flat_map(|(e, seeds)| seeds.iter().map(|&s| Job::of_energy(radius, *e, s)))
            .collect()
    }
}

/// Where a locate stands at one radius.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Location {
    /// Disc radius (cm).
    pub radius: f64,
    /// The rounds decided so far, the plan's grid first; the last one may
    /// still be running.
    pub rounds: Vec<Round>,
    /// Runs of the rounds finished or failed.
    pub spent: usize,
    /// The budget ([`Locate::max_runs`]).
    pub budget: usize,
    /// The peaks as the finished rounds place them (none before the grid
    /// has finished).
    pub peaks: Vec<PeakReading>,
    /// Why it is finished, when it is.
    pub done: Option<String>,
    /// The jobs of the last round not finished or failed yet.
    #[serde(skip)]
    pub pending: Vec<Job>,
}

/// The rounds of a locate at `radius`, rebuilt from what `state` says of
/// each of its runs: the plan's `grid` (its jobs at this radius), then each
/// round [`decide`] takes once every run before it is finished or failed.
/// Stops at the first round with runs missing (they are `pending`), or when
/// the locate is done.
pub fn replay(
    locate: &Locate,
    radius: f64,
    grid: &[Job],
    first_seeds: &[u64],
    state: &dyn Fn(&Job) -> RunState,
) -> Location {
    let mut runs: RoundRuns = Vec::new();
    for job in grid {
        match runs.iter_mut().find(|(e, _)| *e == job.value) {
            Some((_, s)) => s.push(job.seed),
            None => runs.push((job.value, vec![job.seed])),
        }
    }
    let mut round = Round {
        why: "the plan's grid".into(),
        runs,
    };
    let mut location = Location {
        radius,
        rounds: Vec::new(),
        spent: 0,
        budget: locate.max_runs,
        peaks: Vec::new(),
        done: None,
        pending: Vec::new(),
    };
    let mut obs = Vec::new();
    loop {
        let jobs = round.jobs(radius);
        location.rounds.push(round);
        let states: Vec<RunState> = jobs.iter().map(state).collect();
        location.pending = jobs
            .iter()
            .zip(&states)
            .filter(|(_, s)| **s == RunState::Missing)
            .map(|(j, _)| j.clone())
            .collect();
        if !location.pending.is_empty() {
            return location;
        }
        location.spent += jobs.len();
        obs.extend(states.iter().filter_map(|s| match s {
            RunState::Finished(o) => Some(*o),
            _ => None,
        }));
        let (peaks, next) = decide(locate, first_seeds, &obs, location.spent);
        location.peaks = peaks;
        match next {
            Next::Done(why) => {
                location.done = Some(why);
                return location;
            }
            Next::Round(..) if location.rounds.len() >= MAX_ROUNDS => {
                location.done = Some(format!("stopped after {MAX_ROUNDS} rounds"));
                return location;
            }
            Next::Round(why, runs) => round = Round { why, runs },
        }
    }
}

/// What the folder `sweep_dir` holds of `job`.
pub fn run_state(sweep_dir: &Path, job: &Job) -> RunState {
    let runs = sweep_dir.join("runs");
    match read_summary(&runs.join(job.name())) {
        Ok(s) => RunState::Finished(Observation::of(&RunRow::of(&s, String::new()))),
        Err(_) if failure_path(&runs, job).is_file() => RunState::Failed,
        Err(_) => RunState::Missing,
    }
}

/// Where the locate of `plan` stands in `sweep_dir`, radius by radius
/// (reads only).
pub fn locations(plan: &Plan, locate: &Locate, sweep_dir: &Path) -> Vec<Location> {
    let jobs = plan.jobs();
    plan.radii
        .iter()
        .map(|&radius| {
            let grid: Vec<Job> = jobs
                .iter()
                .filter(|j| j.radius == radius)
                .cloned()
                .collect();
            let first: Vec<u64> = {
                let mut s: Vec<u64> = grid.iter().map(|j| j.seed).collect();
                s.sort_unstable();
                s.dedup();
                s
            };
            replay(
                &plan.locate_at(locate, radius),
                radius,
                &grid,
                &first,
                &|j| run_state(sweep_dir, j),
            )
        })
        .collect()
}

/// `locate.toml`: the rounds and the readings of every radius.
fn write_record(sweep_dir: &Path, locations: &[Location]) -> Result<(), RunError> {
    #[derive(Serialize)]
    struct Record<'a> {
        radius: &'a [Location],
    }
    let path = sweep_dir.join(LOCATE_FILE);
    let text = toml::to_string(&Record { radius: locations }).expect("a record serialises");
    let text = format!(
        "# Written by `brittle sweep` with [locate] after every round: each radius's rounds \
         (energies in erg, the seeds run at each) and why, and the peaks' 95% bootstrap \
         intervals (erg) from the finished rounds.\n{text}"
    );
    write_atomic(&path, text.as_bytes()).map_err(|source| RunError::Io { path, source })
}

/// What a [`locate_sweep`] reached.
#[derive(Debug)]
pub struct Located {
    /// Where each radius stands.
    pub locations: Vec<Location>,
    /// The last outcome of every run this call ran or found, in the order met.
    pub outcomes: Vec<(Job, Outcome)>,
}

/// How long a run another process holds is left alone before it is
/// looked at again.
const WAIT: std::time::Duration = std::time::Duration::from_secs(5);

/// Every job of every round decided so far.
fn all_jobs(locations: &[Location]) -> Vec<Job> {
    locations
        .iter()
        .flat_map(|l| l.rounds.iter().flat_map(|r| r.jobs(l.radius)))
        .collect()
}

/// What a locate's workers share that does not change: the plan, its
/// locate table, the folder, the run folders found at the start, this
/// process's shard.
struct Context<'a> {
    plan: &'a Plan,
    locate: &'a Locate,
    sweep_dir: &'a Path,
    runs: &'a Path,
    shard: Option<Shard>,
}

/// A worker's next step.
enum WorkerStep {
    /// Run this job; the jobs pending besides it.
    Run(Job, usize),
    /// Every pending job is running or held elsewhere: look again shortly.
    Wait,
    /// Nothing pending and nothing running, or a failure stops the locate.
    Done,
}

/// The next job for a worker, decided under the shared state's lock from
/// the runs folder as it is now: the rounds reached (new ones checked as a
/// sweep's runs are, recorded, and told to `on_round`), then the first
/// pending job that no worker runs and no other process held within
/// [`WAIT`], this shard's part first.
fn next_job(st: &mut Shared, ctx: &Context, on_round: &(dyn Fn(&[Location]) + Sync)) -> WorkerStep {
    if st.error.is_some() {
        return WorkerStep::Done;
    }
    let now = locations(ctx.plan, ctx.locate, ctx.sweep_dir);
    let rounds: usize = now.iter().map(|l| l.rounds.len()).sum();
    if rounds > st.rounds {
        // New rounds: their runs' folders are checked as a sweep's are, and
        // the record written.
        st.rounds = rounds;
        let checked = super::checks::refuse_foreign_runs(ctx.plan, &all_jobs(&now), ctx.runs)
            .and_then(|()| write_record(ctx.sweep_dir, &now));
        if let Err(e) = checked {
            st.error = Some(e);
            return WorkerStep::Done;
        }
        on_round(&now);
    }
    let t = std::time::Instant::now();
    st.busy.retain(|(_, at)| t.duration_since(*at) < WAIT);
    let all: Vec<Job> = now.iter().flat_map(|l| l.pending.clone()).collect();
    let mine = ctx.shard.map_or_else(Vec::new, |sh| sh.select(all.clone()));
    let mut free: Vec<Job> = all
        .iter()
        .filter(|j| !st.running.contains(j) && !st.busy.iter().any(|(b, _)| b == *j))
        .cloned()
        .collect();
    // This shard's part first; the order within each part kept.
    free.sort_by_key(|j| ctx.shard.is_some() && !mine.contains(j));
    match free.into_iter().next() {
        Some(job) => {
            st.running.push(job.clone());
            WorkerStep::Run(job, all.len())
        }
        None if all.is_empty() && st.running.is_empty() => WorkerStep::Done,
        None => WorkerStep::Wait,
    }
}

/// What the workers of one [`locate_sweep`] share.
struct Shared {
    /// Jobs a worker of this process is running.
    running: Vec<Job>,
    /// Jobs another process held, and when that was found.
    busy: Vec<(Job, std::time::Instant)>,
    /// The rounds decided so far, over all radii.
    rounds: usize,
    /// The last outcome of each job met, in the order met.
    outcomes: Vec<(Job, Outcome)>,
    /// Runs ended so far.
    done: usize,
    /// A failure that stops the locate (not a run's own blow-up).
    error: Option<RunError>,
}

/// Run the locate of `plan` (its `[locate]`) into `sweep_dir` with
/// `workers` runs at once, each with `run_opts`, with [`super::sweep()`]'s
/// guarantees for each run. The radii go on independently: a worker that
/// is free takes any run of any radius's round at hand, and a radius whose
/// round has finished has its next round decided at once, not after the
/// other radii's. With `shard`, this process takes its part of each round
/// first ([`Shard::select`] of the round's runs), then what no other
/// process has started; a run another process holds is left to it and
/// looked at again after a few seconds. `report` is called as each run
/// ends, `on_round` with the locations whenever a round is decided.
#[allow(clippy::too_many_arguments)] // sweep()'s, and the shard and the round's report
pub fn locate_sweep(
    plan: &Plan,
    sweep_dir: &Path,
    workers: usize,
    run_opts: &RunOptions,
    shard: Option<Shard>,
    allow_mixed: bool,
    report: &(dyn Fn(&Job, &Outcome, usize, usize) + Sync),
    on_round: &(dyn Fn(&[Location]) + Sync),
) -> Result<Located, RunError> {
    plan.validate()?;
    let locate = plan.locate.clone().ok_or_else(|| {
        RunError::Usage(ConfigError {
            key: "locate".into(),
            value: "absent".into(),
            allowed: "a plan with a [locate] table (or `--locate`)".into(),
        })
    })?;
    let first = locations(plan, &locate, sweep_dir);
    let runs = super::prepare(plan, &all_jobs(&first), sweep_dir, allow_mixed)?;
    let shared = std::sync::Mutex::new(Shared {
        running: Vec::new(),
        busy: Vec::new(),
        rounds: 0,
        outcomes: Vec::new(),
        done: 0,
        error: None,
    });
    let lock = || shared.lock().expect("no worker panicked");
    let ctx = Context {
        plan,
        locate: &locate,
        sweep_dir,
        runs: &runs,
        shard,
    };
    std::thread::scope(|s| {
        for _ in 0..workers.max(1) {
            s.spawn(|| {
                loop {
                    let next = {
                        let mut st = lock();
                        next_job(&mut st, &ctx, on_round)
                    };
                    let (job, left) = match next {
                        WorkerStep::Run(job, left) => (job, left),
                        WorkerStep::Wait => {
                            std::thread::sleep(std::time::Duration::from_secs(2));
                            continue;
                        }
                        WorkerStep::Done => return,
                    };
                    let outcome = super::run_job(plan, &job, &runs, run_opts);
                    let mut st = lock();
                    st.running.retain(|j| *j != job);
                    st.done += 1;
                    let done = st.done;
                    report(&job, &outcome, done, done + left - 1 + st.running.len());
                    match outcome {
                        // A failure that is not the run's own (I/O, a usage
                        // error) leaves no record: the round could not be
                        // finished by running on.
                        Outcome::Failed(e) if !matches!(e, RunError::BlowUp(_)) => {
                            st.error = Some(e);
                            return;
                        }
                        Outcome::Busy => st.busy.push((job.clone(), std::time::Instant::now())),
                        _ => {}
                    }
                    match st.outcomes.iter_mut().find(|(j, _)| *j == job) {
                        Some(slot) => slot.1 = outcome,
                        None => st.outcomes.push((job, outcome)),
                    }
                }
            });
        }
    });
    let st = shared.into_inner().expect("no worker panicked");
    let reached = locations(plan, &locate, sweep_dir);
    let written = write_record(sweep_dir, &reached);
    let csv = crate::study::write_runs_csv(sweep_dir).map_err(|source| RunError::Io {
        path: sweep_dir.into(),
        source,
    });
    if let Some(e) = st.error {
        return Err(e);
    }
    written?;
    csv?;
    Ok(Located {
        locations: reached,
        outcomes: st.outcomes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    /// A surrogate of a sweep's response, fast and with a known peak: m_2 is
    /// a log-normal bump at `peak` (erg) of height 0.1 and log-width 0.25,
    /// M2/M1 one at 1.15 × `peak`, each with noise of standard deviation
    /// `noise` that is a fixed function of (E, seed), as a run is of its
    /// configuration.
    fn surrogate(job: &Job, peak: f64, noise: f64) -> Observation {
        surrogate_drawn(job, peak, noise, 0)
    }

    /// [`surrogate`] with another draw of the noise: `draw` is mixed into
    /// the hash, so each draw is an independent sweep of the same response.
    fn surrogate_drawn(job: &Job, peak: f64, noise: f64, draw: u64) -> Observation {
        let bump = |centre: f64| {
            let l = (job.value / centre).ln() / 0.25;
            0.1 * (-0.5 * l * l).exp()
        };
        // splitmix64 of the energy's bits, the seed and the draw: uniform
        // in [0, 1).
        let uniform = |salt: u64| {
            let mut z = job.value.to_bits()
                ^ job.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ salt
                ^ draw.wrapping_mul(0xD1B5_4A32_D192_ED03);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (z ^ (z >> 31)) as f64 / 2f64.powi(64)
        };
        let noisy = |centre: f64, salt: u64| {
            (bump(centre) + noise * 12f64.sqrt() * (uniform(salt) - 0.5)).max(0.0)
        };
        Observation {
            energy: job.value,
            seed: job.seed,
            m_second: noisy(peak, 1),
            m2_over_m1: 30.0 * noisy(1.15 * peak, 2),
        }
    }

    fn grid(energies: &[f64], seeds: &[u64]) -> Vec<Job> {
        energies
            .iter()
            .flat_map(|&e| seeds.iter().map(move |&s| Job::of_energy(20.0, e, s)))
            .collect()
    }

    /// The runs a locate runs, in order, each round whole, until it is done:
    /// the finished set grows round by round as a sweep would make it.
    fn run_locate(
        locate: &Locate,
        grid: &[Job],
        seeds: &[u64],
        peak: f64,
        noise: f64,
    ) -> (Location, Vec<Job>) {
        run_locate_on(locate, grid, seeds, &|j| surrogate(j, peak, noise))
    }

    /// [`run_locate`] on any response `run`.
    fn run_locate_on(
        locate: &Locate,
        grid: &[Job],
        seeds: &[u64],
        run: &dyn Fn(&Job) -> Observation,
    ) -> (Location, Vec<Job>) {
        let mut ran: Vec<Job> = Vec::new();
        loop {
            let finished: BTreeSet<String> = ran.iter().map(|j| j.name()).collect();
            let state = |j: &Job| match finished.contains(&j.name()) {
                true => RunState::Finished(run(j)),
                false => RunState::Missing,
            };
            let location = replay(locate, 20.0, grid, seeds, &state);
            if location.pending.is_empty() {
                return (location, ran);
            }
            ran.extend(location.pending.iter().cloned());
        }
    }

    const PAPER: [f64; 14] = [
        0.5e8, 0.8e8, 1.0e8, 1.2e8, 1.4e8, 1.5e8, 1.6e8, 1.7e8, 1.8e8, 2.0e8, 2.4e8, 3.0e8, 4.0e8,
        6.0e8,
    ];

    /// From a coarse grid of five energies, the locate narrows both peaks to
    /// the goal, never runs a run twice, and its E_c is the surrogate's
    /// peak within the interval it reports.
    #[test]
    fn locate_finds_a_known_peak_and_never_runs_a_run_twice() {
        let seeds: Vec<u64> = (1..=6).collect();
        let coarse = grid(&[0.5e8, 1.0e8, 2.0e8, 4.0e8, 8.0e8], &seeds);
        let locate = Locate::default();
        let (peak, noise) = (1.7e8, 0.02);
        let (location, ran) = run_locate(&locate, &coarse, &seeds, peak, noise);
        let why = location.done.as_deref().unwrap();
        assert!(why.starts_with("located"), "{why}");
        let names: BTreeSet<String> = ran.iter().map(|j| j.name()).collect();
        assert_eq!(names.len(), ran.len(), "a run ran twice");
        assert_eq!(location.spent, ran.len());
        assert!(location.spent <= locate.max_runs);
        for (p, truth) in location.peaks.iter().zip([peak, 1.15 * peak]) {
            let ec = p.ec.unwrap();
            assert!(p.narrow && p.half_width.unwrap() <= locate.width, "{p:?}");
            let (lo, hi) = (ec.lo.unwrap(), ec.hi.unwrap());
            // The 95% interval holds the truth; an interval that misses it
            // by a hair would be a 1-in-20 event of this fixed noise, so
            // allow a quarter of the goal beyond each end.
            let slack = 0.25 * locate.width * truth;
            assert!(
                lo - slack <= truth && truth <= hi + slack,
                "{:?}: [{lo:e}, {hi:e}] against {truth:e}",
                p.observable
            );
        }
        // Energies were added and the rounds say why.
        assert!(location.rounds.len() > 2, "{:?}", location.rounds);
        assert!(location.rounds[1..].iter().all(|r| !r.why.is_empty()));
    }

    /// At the noise of real runs (per-run scatter half the peak's height,
    /// as m_2/m_tot's 0.1 on 0.2 at R = 10–20 in docs/scaling/located), over
    /// twenty independent draws of a sweep spending its whole budget of 300
    /// runs: the fit of the top lands closer to the true peak than the
    /// three-point parabola, whose vertex on a fine grid follows the noise
    /// of three points (the parabola's reading is analyze's, kept for the
    /// paper), and its 95% interval holds the truth in most draws.
    #[test]
    fn the_fit_of_the_top_narrows_where_the_parabola_follows_the_noise() {
        let seeds: Vec<u64> = (1..=10).collect();
        let coarse = grid(&[0.5e8, 1.0e8, 2.0e8, 4.0e8], &seeds);
        let (peak, noise) = (1.5e8, 0.05);
        let locate = |estimator| Locate {
            peaks: vec![Observable::MSecond],
            estimator,
            width: 0.01,
            max_runs: 300,
            ..Locate::default()
        };
        let draws = 20;
        let mut error = [0.0; 2];
        let mut covered = [0; 2];
        for draw in 0..draws {
            for (i, est) in [EcEstimator::Parabola, EcEstimator::Fit]
                .into_iter()
                .enumerate()
            {
                let (location, ran) = run_locate_on(&locate(est), &coarse, &seeds, &|j| {
                    surrogate_drawn(j, peak, noise, draw)
                });
                assert_eq!(ran.len(), 300, "{est:?}, draw {draw}: the budget is spent");
                let ec = location.peaks[0].ec.unwrap();
                error[i] += (ec.value / peak).ln().powi(2) / draws as f64;
                if ec.lo.unwrap() <= peak && peak <= ec.hi.unwrap() {
                    covered[i] += 1;
                }
            }
        }
        let rms = error.map(f64::sqrt);
        assert!(rms[1] < 0.75 * rms[0], "rms error in ln E_c: {rms:?}");
        assert!(
            covered[1] >= 16,
            "the fit's interval held the peak {covered:?} of {draws}"
        );
    }

    /// A locate killed part-way (any prefix of its runs finished, the last
    /// round partly) takes, from that folder, the rounds it had decided,
    /// and goes on to the same end as one never killed.
    #[test]
    fn a_killed_locate_resumes_to_the_same_decisions() {
        let seeds: Vec<u64> = (1..=4).collect();
        let coarse = grid(&[0.5e8, 1.0e8, 2.0e8, 4.0e8], &seeds);
        let locate = Locate {
            width: 0.08,
            ..Locate::default()
        };
        let (peak, noise) = (1.3e8, 0.015);
        let (whole, ran) = run_locate(&locate, &coarse, &seeds, peak, noise);
        for kill in [
            1,
            coarse.len(),
            coarse.len() + 1,
            ran.len() / 2,
            ran.len() - 1,
        ] {
            // The first `kill` runs finished, in the order the sweep ran them.
            let finished: BTreeSet<String> = ran[..kill].iter().map(|j| j.name()).collect();
            let state = |j: &Job| match finished.contains(&j.name()) {
                true => RunState::Finished(surrogate(j, peak, noise)),
                false => RunState::Missing,
            };
            let at_kill = replay(&locate, 20.0, &coarse, &seeds, &state);
            let n = at_kill.rounds.len();
            assert_eq!(at_kill.rounds[..], whole.rounds[..n], "killed after {kill}");
            // What it runs next is the rest of that round.
            let round: Vec<Job> = whole.rounds[n - 1].jobs(20.0);
            let rest: Vec<&Job> = round
                .iter()
                .filter(|j| !finished.contains(&j.name()))
                .collect();
            assert_eq!(at_kill.pending.iter().collect::<Vec<_>>(), rest);
        }
    }

    /// A peak beyond the grid's top: the grid is extended upwards until it
    /// is inside, then narrowed.
    #[test]
    fn a_peak_beyond_the_grid_extends_it() {
        let seeds: Vec<u64> = (1..=5).collect();
        let coarse = grid(&[4e7, 6e7, 9e7], &seeds);
        let locate = Locate {
            peaks: vec![Observable::MSecond],
            width: 0.1,
            ..Locate::default()
        };
        let (location, ran) = run_locate(&locate, &coarse, &seeds, 1.6e8, 0.005);
        assert!(
            location.rounds[1].why.contains("upper end"),
            "{:?}",
            location.rounds[1]
        );
        assert!(ran.iter().any(|j| j.value > 1.6e8));
        let ec = location.peaks[0].ec.unwrap();
        assert!((ec.value / 1.6e8 - 1.0).abs() < 0.15, "{ec:?}");
        assert!(location.done.unwrap().starts_with("located"));
    }

    /// The budget is a bound: a goal too narrow for the noise stops at
    /// `max_runs` runs exactly, and says so.
    #[test]
    fn the_budget_is_never_exceeded() {
        let seeds: Vec<u64> = (1..=3).collect();
        let coarse = grid(&PAPER, &seeds);
        let locate = Locate {
            width: 0.001,
            max_runs: 100,
            ..Locate::default()
        };
        let (location, ran) = run_locate(&locate, &coarse, &seeds, 1.6e8, 0.03);
        assert_eq!(ran.len(), 100);
        assert!(location.done.unwrap().contains("budget"));
    }

    /// New energies have short names, strictly inside their interval and
    /// off the grid.
    #[test]
    fn new_energies_are_short_and_new() {
        assert_eq!(
            new_energy((1.0e8_f64 * 2.0e8).sqrt(), 1e8, 2e8, &[]),
            Some(1.41e8)
        );
        // Rounding onto an end takes more digits.
        assert_eq!(new_energy(1.0004e8, 1e8, 1.001e8, &[]), Some(1.0004e8));
        assert_eq!(
            new_energy(2f64.sqrt() * 1e8, 1e8, 2e8, &[1.41e8]),
            Some(1.414e8)
        );
        assert_eq!(new_energy(5.0, 1.0, 2.0, &[]), None);
        assert_eq!(
            new_energy(1.5e7 * (1.0 + 1e-12), 1e7, 2e7, &[]),
            Some(1.5e7)
        );
        assert_eq!(Job::of_energy(4.0, 1.5e7, 1).name(), "R4_E1.5e7_seed1");
    }

    #[test]
    fn a_locate_plan_is_checked() {
        let mut plan = Plan::bare();
        plan.energies = vec![1e8, 2e8];
        plan.locate = Some(Locate::default());
        assert_eq!(plan.validate().unwrap_err().key, "energies");
        plan.energies = vec![1e8, 2e8, 3e8];
        plan.validate().unwrap();
        for (bad, key) in [
            (
                Locate {
                    width: 0.0,
                    ..Locate::default()
                },
                "locate.width",
            ),
            (
                Locate {
                    peaks: vec![],
                    ..Locate::default()
                },
                "locate.peaks",
            ),
            (
                Locate {
                    max_runs: 2,
                    ..Locate::default()
                },
                "locate.max_runs",
            ),
            (
                Locate {
                    seed_step: Some(0),
                    ..Locate::default()
                },
                "locate.seed_step",
            ),
        ] {
            plan.locate = Some(bad);
            assert_eq!(plan.validate().unwrap_err().key, key);
        }
        // A plan file's [locate] with its defaults, and an unknown key named.
        let text = "radii = [20.0]\nenergies = [1e8, 2e8, 3e8]\nseeds = [1]\n\
                    [locate]\nwidth = 0.1\n[config]\n";
        let plan: Plan = toml::from_str(text).unwrap();
        assert_eq!(
            plan.locate,
            Some(Locate {
                width: 0.1,
                ..Locate::default()
            })
        );
        let text = toml::to_string(&plan).unwrap();
        assert_eq!(toml::from_str::<Plan>(&text).unwrap(), plan);
        let e = toml::from_str::<Plan>(
            "radii = [20.0]\nenergies = [1e8]\nseeds = [1]\n[locate]\nwidht = 0.1\n[config]\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("widht"), "{e}");
    }

    /// A rectangle's size is its own keys': a plan of several radii for it
    /// is refused naming `radii`; a ring's thickness follows its radius, so
    /// its radii are a sweep.
    #[test]
    fn radii_are_sizes_only_of_discs_and_rings() {
        let text = "radii = [10.0, 20.0]\nenergies = [1e8]\nseeds = [1]\n[config]\n\
                    specimen = \"rectangle\"\nwidth = 10.0\nheight = 5.0\n";
        let plan: Plan = toml::from_str(text).unwrap();
        assert_eq!(plan.validate().unwrap_err().key, "radii");
        let one = Plan {
            radii: vec![10.0],
            ..plan
        };
        one.validate().unwrap();
        let ring = "radii = [8.0, 10.0]\nenergies = [1e8]\nseeds = [1]\n[config]\n\
                    specimen = \"ring\"\ninner_radius = 4.0\n";
        toml::from_str::<Plan>(ring).unwrap().validate().unwrap();
    }

    /// A radius's `[[limits]]` `locate_max_runs` replaces `locate.max_runs`
    /// there and nowhere else: in the plan's check, in the budget its
    /// rounds are replayed with, and read from a plan file.
    #[test]
    fn a_radius_has_its_own_budget() {
        let text = "radii = [10.0, 20.0]
energies = [1e8, 2e8, 3e8]
seeds = [1, 2]
                    [[limits]]
radius = 20.0
locate_max_runs = 6
                    [locate]
max_runs = 50
[config]
";
        let plan: Plan = toml::from_str(text).unwrap();
        plan.validate().unwrap();
        let locate = plan.locate.clone().unwrap();
        assert_eq!(plan.locate_at(&locate, 10.0).max_runs, 50);
        assert_eq!(plan.locate_at(&locate, 20.0).max_runs, 6);
        let dir = tempfile::tempdir().unwrap();
        let budgets: Vec<(f64, usize)> = locations(&plan, &locate, dir.path())
            .iter()
            .map(|l| (l.radius, l.budget))
            .collect();
        assert_eq!(budgets, vec![(10.0, 50), (20.0, 6)]);
        // Below the radius's grid of 3 × 2 runs: refused, the key named.
        let mut small = plan.clone();
        small.limits[0].locate_max_runs = Some(5);
        let e = small.validate().unwrap_err();
        assert_eq!(
            (e.key.as_str(), e.value.as_str()),
            ("limits.locate_max_runs", "5")
        );
    }
}
