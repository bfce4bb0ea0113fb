//! `brittle analyze DIR`: the paper's statistics and figures from a sweep
//! folder (MODEL §1.12, §3.1). `runs.csv` is rebuilt from the finished run
//! folders first, so a folder merged from shards works as it is.
//!
//! Per radius and energy, over seeds: means and standard errors of
//! m_max/m_tot, m_2/m_tot, M2/M1 (per event, then averaged), the number of
//! fragments, E_d/E_0 and the fraction of fragments moving in +x. Then the
//! critical energy E_c (peak of m_2 by two estimators, the parabola through
//! the top three points and the centre of the curve's top, each with a
//! bootstrap interval over seeds; also the peak of M2/M1), the exponent β (E_c varied
//! until m_max/m_tot against E_0 − E_c is straightest on log-log), and τ at E_c
//! (least squares on the log-binned density, and the Clauset–Shalizi–Newman
//! maximum-likelihood estimate with a bootstrap interval).

pub mod compare;
mod figures;
mod report;
pub mod scaling;
pub mod stats;

use figures::write_figures;
pub use report::report;

use crate::config::{Control, Loading};

use crate::cracks::CrackClass;
use crate::cracks::paths::{PathOptions, PathSummary};
use crate::error::RunError;
use crate::files::write_atomic;
use crate::loading::Parameters;
use crate::output::DiscSummary;
use crate::rng::{Purpose, Stream};
use crate::study::{RunRow, scan_runs, write_runs_csv_of};
use serde::Serialize;
use stats::{
    bootstrap, linear_fit, log_binned_density, mean_stderr, peak, power_law_fit, top_centre,
};
use std::path::{Path, PathBuf};

/// Bins per decade of the log-binned densities (Figs. 6 and 9, the τ fit).
const DENSITY_BINS_PER_DECADE: usize = 5;

/// Bootstrap resamples for every interval.
pub const RESAMPLES: usize = 400;

/// The level, as a fraction of the maximum, above which [`top_centre`] takes
/// the centre of m_2(E_0) and M2/M1(E_0). High enough to leave out the flanks,
/// whose different steepness (a fast rise, a slow fall) would pull the centre
/// off the peak; low enough to average over a flat top. Chosen in the fifth
/// session on the 12-seed R = 20 data (docs/CALIBRATION.md, with the
/// estimates at other levels).
pub const TOP_LEVEL: f64 = 0.75;

/// The level, as a fraction of the maximum, above which [`EcEstimator::Fit`]
/// takes the points of the top it fits: the top's stretch at half maximum
/// within the points' errors (at least three points, [`stats::top_stretch`]).
pub const FIT_LEVEL: f64 = 0.5;

/// How E_c is located on m_2(E_0) (and M2/M1(E_0)) for the quantities that
/// depend on it: β's energies above E_c, τ and the fractions "at E_c", the
/// energies of Figs. 6, 7 and 9. Both estimates are always reported.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EcEstimator {
    /// The vertex of the parabola through the grid maximum and its two
    /// neighbours (MODEL §1.12 \[DEFAULT\]).
    #[default]
    Parabola,
    /// The centroid of the curve above [`TOP_LEVEL`] × its maximum
    /// ([`stats::top_centre`]): the centre of a flat top, where noise moves
    /// the grid maximum from point to point.
    TopCentre,
    /// The vertex of the least-squares parabola in ln E_0 through every point
    /// of the top above [`FIT_LEVEL`] × its maximum, each weighted by its
    /// runs ([`stats::fit_vertex`]); the stretch is found on the means, and
    /// found again on every bootstrap resample (which points are the top is
    /// part of the estimate, and its noise part of the interval). On a grid that a locating sweep has
    /// made fine, its interval narrows as 1/√(runs in the top), where the
    /// three-point vertex's does not (docs/locate/README.md). The peak spans a
    /// factor of 2–3 in E_0 and is nearer symmetric in ln E_0, hence ln.
    Fit,
}

/// A peak located by each estimator, each with its bootstrap interval (erg).
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct PeakEstimates {
    /// The three-point parabola.
    pub parabola: Option<Interval>,
    /// The centre of the top.
    pub top_centre: Option<Interval>,
    /// The least-squares parabola through the top at half maximum.
    pub fit: Option<Interval>,
}

impl PeakEstimates {
    /// The estimate of `how`.
    pub fn by(&self, how: EcEstimator) -> Option<Interval> {
        match how {
            EcEstimator::Parabola => self.parabola,
            EcEstimator::TopCentre => self.top_centre,
            EcEstimator::Fit => self.fit,
        }
    }
}

pub use crate::output::read::Frag;
pub use stats::Resampling;

/// One run: its row of `runs.csv`, its fragments and its crack paths.
#[derive(Clone, Debug)]
pub struct Run {
    /// The summary row as the analysis reads it (a collision's: its disc 1,
    /// `first_disc`).
    pub row: RunRow,
    /// The run's own row of runs.csv when `row` is a view of it (a
    /// collision), else `None`.
    pub whole: Option<RunRow>,
    /// The fragments.
    pub frags: Vec<Frag>,
    /// Its crack paths (summary.json's `crack_paths`; absent in runs made
    /// before them).
    pub crack_paths: Option<PathSummary>,
    /// Its loading's resolved parameters (summary.json; none for the
    /// projectile).
    pub parameters: Parameters,
    /// Beams at t = 0.
    pub n_beams: usize,
}

impl Run {
    fn m1_frac(&self) -> f64 {
        self.row.m_max / self.row.total_mass
    }
    fn m2_frac(&self) -> f64 {
        self.row.m_second / self.row.total_mass
    }
    /// M2/M1 (g), 0 for a single fragment.
    fn mbar(&self) -> f64 {
        if self.row.m1 > 0.0 {
            self.row.m2 / self.row.m1
        } else {
            0.0
        }
    }
    fn ed_frac(&self) -> f64 {
        self.row.cracking_energy / self.row.energy
    }
    /// NaN for fragments read at an earlier time ([`observed_at`]), whose
    /// velocities are not kept.
    fn vx_pos_frac(&self) -> f64 {
        if self.frags.iter().any(|f| f.vx.is_nan()) {
            return f64::NAN;
        }
        self.frags.iter().filter(|f| f.vx > 0.0).count() as f64 / self.frags.len().max(1) as f64
    }
}

/// Mean ± standard error.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Estimate {
    /// Mean.
    pub mean: f64,
    /// Standard error of the mean.
    pub stderr: f64,
}

fn estimate(runs: &[&Run], f: impl Fn(&Run) -> f64) -> Estimate {
    let v: Vec<f64> = runs.iter().map(|r| f(r)).collect();
    let (mean, stderr) = mean_stderr(&v);
    Estimate { mean, stderr }
}

/// The speed or strain rate a sweep point's runs were given.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Given {
    /// The configuration key: `impact_speed`, `collision_speed` or `strain_rate`.
    pub key: &'static str,
    /// Its value, in `unit`.
    pub value: f64,
    /// `cm/s` or `1/s`.
    pub unit: &'static str,
}

/// The statistics of one (radius, energy).
#[derive(Clone, Debug, Serialize)]
pub struct EnergyPoint {
    /// E_0 (erg): the mean over the runs when they were given a speed or
    /// strain rate (`given`).
    pub energy: f64,
    /// The speed or strain rate the runs were given, when the sweep varied
    /// it rather than E_0; absent for an energy sweep.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub given: Option<Given>,
    /// Mean m_tot (g).
    pub total_mass: f64,
    /// Runs.
    pub n_runs: usize,
    /// m_max/m_tot.
    pub m_max_frac: Estimate,
    /// m_2/m_tot.
    pub m_second_frac: Estimate,
    /// M2/M1 per event, averaged (g).
    pub m2_over_m1: Estimate,
    /// Number of fragments.
    pub n_fragments: Estimate,
    /// E_d/E_0.
    pub cracking_efficiency: Estimate,
    /// Fraction of fragments with v_x > 0.
    pub fraction_vx_positive: Estimate,
    /// The crack paths, over the runs that record them (none: null).
    pub crack_paths: Option<CrackPoint>,
    /// τ by maximum likelihood (CSN, x_min chosen by the KS distance) of
    /// the pooled fragment masses at this energy; point estimate only (the
    /// interval is computed at E_c): how the exponent moves with E_0.
    pub tau_mle: Option<f64>,
    /// τ by maximum likelihood with x_min fixed at the lower end of
    /// [`RadiusResult::tau_lsq_range`], two cells' mass 2 ρ h a² (g): the
    /// same x_min at every energy and for every lattice, where the KS choice
    /// may jump from the lattice scale to the tail. At least 20 fragments.
    pub tau_mle_fixed: Option<f64>,
    /// τ by least squares on the log-binned density over
    /// [`RadiusResult::tau_lsq_range`], as at E_c.
    pub tau_lsq: Option<f64>,
}

/// The macroscopic crack paths at one (radius, energy) (issue 21): per
/// class, the total length per run and the median formation time, mean ±
/// standard error over the seeds.
#[derive(Clone, Debug, Serialize)]
pub struct CrackPoint {
    /// Runs with crack paths, classified alike (the first run's settings).
    pub n_runs: usize,
    /// Runs left out because their crack paths were found with other
    /// settings (`PathOptions`, α).
    pub other_settings: usize,
    /// Total length of the radial paths of a run (cm).
    pub radial_length: Estimate,
    /// Same, transverse (cm).
    pub transverse_length: Estimate,
    /// Same, oblique (cm).
    pub oblique_length: Estimate,
    /// Mean radial length over mean transverse length (1), with a 95%
    /// bootstrap interval over the seeds; null without transverse paths.
    pub radial_to_transverse: Option<Interval>,
    /// Median formation time of a run's radial paths (s), over the runs
    /// that have some (`n` of them).
    pub radial_time: (Estimate, usize),
    /// Same, transverse (s).
    pub transverse_time: (Estimate, usize),
    /// Same, oblique (s).
    pub oblique_time: (Estimate, usize),
}

/// The [`CrackPoint`] of the runs of one energy (the `k`-th of its radius,
/// which seeds its bootstrap); `None` if none records crack paths.
fn crack_point(runs: &[&Run], k: usize) -> Option<CrackPoint> {
    let all: Vec<&PathSummary> = runs.iter().filter_map(|r| r.crack_paths.as_ref()).collect();
    let first = all.first()?;
    // Only runs classified alike are averaged: those with the first's settings.
    let alike =
        |p: &&PathSummary| p.options == first.options && p.class_angle_deg == first.class_angle_deg;
    let paths: Vec<&PathSummary> = all.iter().copied().filter(alike).collect();
    let other_settings = all.len() - paths.len();
    let length = |c: CrackClass| -> Vec<f64> { paths.iter().map(|p| p.class(c).length).collect() };
    let est = |v: &[f64]| {
        let (mean, stderr) = mean_stderr(v);
        Estimate { mean, stderr }
    };
    let time = |c: CrackClass| {
        let t: Vec<f64> = paths
            .iter()
            .filter_map(|p| p.class(c).median_time)
            .collect();
        (est(&t), t.len())
    };
    let (radial, transverse) = (length(CrackClass::Radial), length(CrackClass::Transverse));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let radial_to_transverse = (mean(&transverse) > 0.0).then(|| {
        let mut rng = Stream::new(1000 + k as u64, Purpose::Bootstrap);
        let n = paths.len();
        // A resample without transverse paths has an infinite ratio: kept,
        // so the interval is not conditioned on having them (its upper end
        // is then open, null, if more than 2.5% of resamples are such).
        let vals = (0..RESAMPLES)
            .map(|_| {
                let (mut r, mut t) = (0.0, 0.0);
                for _ in 0..n {
                    let j = (rng.uniform() * n as f64) as usize;
                    (r, t) = (r + radial[j], t + transverse[j]);
                }
                if t > 0.0 { r / t } else { f64::INFINITY }
            })
            .collect();
        let mut i = bootstrap_interval(mean(&radial) / mean(&transverse), vals);
        i.hi = i.hi.filter(|h| h.is_finite());
        i
    });
    Some(CrackPoint {
        n_runs: paths.len(),
        other_settings,
        radial_length: est(&radial),
        transverse_length: est(&transverse),
        oblique_length: est(&length(CrackClass::Oblique)),
        radial_to_transverse,
        radial_time: time(CrackClass::Radial),
        transverse_time: time(CrackClass::Transverse),
        oblique_time: time(CrackClass::Oblique),
    })
}

/// A value with a confidence interval.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Interval {
    /// Point estimate.
    pub value: f64,
    /// Lower end of the 95% bootstrap interval (null if it could not be formed).
    pub lo: Option<f64>,
    /// Upper end.
    pub hi: Option<f64>,
}

/// E_c as the loading's control parameter: the plate's normal speed
/// v cos α, the collision's relative speed V or the explosion's strain rate
/// ε̇. Each is ∝ √E_0 at a given disc (E_0 = ½ m_tot v², ½ μ V²,
/// ½ ε̇² Σ m r²), so it is k √E_c with k the runs' mean of control/√E_0
/// (their spread is the lattice's ~1% in mass), and the interval maps
/// likewise.
#[derive(Clone, Debug, Serialize)]
pub struct CriticalControl {
    /// Which parameter, with its unit.
    pub name: &'static str,
    /// Its value at E_c, with E_c's interval mapped.
    pub value: Interval,
}

impl CriticalControl {
    fn of(runs: &[&Run], ec: Interval) -> Option<CriticalControl> {
        let (name, pick): (&'static str, fn(&Parameters) -> Option<f64>) =
            match runs.first()?.parameters.loading() {
                Loading::Plate => ("normal speed v cos α at the plate (cm/s)", |p| {
                    p.normal_speed
                }),
                Loading::Collision => ("relative speed V of the two discs (cm/s)", |p| {
                    p.collision_speed
                }),
                Loading::Explosion => ("strain rate ε̇ (1/s)", |p| p.strain_rate),
                Loading::Projectile | Loading::Platens => return None,
            };
        let ratios: Vec<f64> = runs
            .iter()
            .map(|r| pick(&r.parameters).map(|c| c / r.row.energy.sqrt()))
            .collect::<Option<_>>()?;
        let k = ratios.iter().sum::<f64>() / ratios.len() as f64;
        let at = |e: f64| k * e.sqrt();
        Some(CriticalControl {
            name,
            value: Interval {
                value: at(ec.value),
                lo: ec.lo.map(at),
                hi: ec.hi.map(at),
            },
        })
    }
}

/// Everything measured for one radius.
#[derive(Clone, Debug, Serialize)]
pub struct RadiusResult {
    /// R (cm).
    pub radius: f64,
    /// The lattice's cell size a (cm): the unit of the linear size L = R/a.
    pub cell_size: f64,
    /// A cell's mass ρ h a² (g), the mean mass of a polygon inside the disc:
    /// the unit M2/M1 takes in the finite-size scaling.
    pub cell_mass: f64,
    /// Mean m_tot (g).
    pub total_mass: f64,
    /// Per energy, ascending.
    pub points: Vec<EnergyPoint>,
    /// E_c (erg): the peak of m_2 by the chosen estimator
    /// ([`Analysis::ec_estimator`]), used by everything measured at or above E_c.
    pub ec: Option<Interval>,
    /// E_c from the peak of m_2, both estimators (erg).
    pub ec_m2: PeakEstimates,
    /// The grid maximum of m_2 is the first or last energy of the grid: E_c
    /// lies at or beyond it, and the grid must be extended.
    pub ec_at_grid_edge: bool,
    /// The lowest and highest grid energy (erg) of the top of m_2/m_tot that
    /// its maximum does not stand out from by one combined standard error
    /// ([`stats::top_within_errors`]): a flat top, if they differ, over which
    /// the m_2 points do not pin E_c.
    pub m2_top_span: (f64, f64),
    /// E_c from the peak of M2/M1, both estimators (erg).
    pub ec_mbar: PeakEstimates,
    /// E_c/m_tot (erg/g).
    pub ec_specific: Option<f64>,
    /// The loading of its runs (`"projectile"`, …): the paper's numbers
    /// are set beside the projectile's only.
    pub loading: &'static str,
    /// E_c in the loading's own control parameter (plate, collision,
    /// explosion; absent for the projectile).
    pub critical_control: Option<CriticalControl>,
    /// β and the E_c that makes m_max/m_tot ∼ (E_0 − E_c)^(−β) straightest.
    pub beta: Option<Interval>,
    /// That E_c (erg).
    pub ec_beta: Option<f64>,
    /// The fitted line (the one drawn in Fig. 5).
    pub beta_line: Option<BetaLine>,
    /// Why there is no β, when there is none.
    pub beta_note: Option<&'static str>,
    /// Why E_c is not (or not reliably) located, when it is not
    /// ([`RadiusResult::ec_caveat`]): too few energies, or the grid maximum
    /// at the grid's edge. Absent when E_c stands.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ec_note: Option<String>,
    /// Why there is no τ, when there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau_note: Option<&'static str>,
    /// Energy at which τ is measured: the grid energy nearest E_c (erg).
    pub tau_energy: Option<f64>,
    /// τ from least squares on the log-binned density over `tau_lsq_range`.
    pub tau_lsq: Option<f64>,
    /// The fit range [2 m_cell, 0.05 m_tot] (g), m_cell = ρ h a²: above the
    /// single-polygon peak, below the finite-size cut-off.
    pub tau_lsq_range: (f64, f64),
    /// τ by maximum likelihood (CSN), with its bootstrap interval.
    pub tau_mle: Option<Interval>,
    /// x_min of the MLE (g).
    pub tau_mle_xmin: Option<f64>,
    /// τ by maximum likelihood above the fixed x_min 2 ρ h a² (the lower
    /// end of `tau_lsq_range`), with a 95% bootstrap interval over the runs
    /// at that energy (seeds drawn with replacement, their fragments
    /// pooled).
    pub tau_mle_fixed: Option<Interval>,

    /// Maximum of E_d/E_0 over the grid, and where.
    pub max_cracking_efficiency: Option<(f64, f64)>,
    /// The largest |energy-ledger error|/E_0 of any run at this radius (1):
    /// how well each run's energy balance closes (MODEL §1.6).
    pub max_ledger_error: f64,
    /// Runs at this radius that the stop rule's cap stopped (their duration
    /// reached their own `max_duration`, by the rule's test, so the quiet rule
    /// did not end them: they may still have been breaking); runs of a fixed
    /// `duration` are not counted, nor runs without a readable config.toml.
    pub stopped_at_cap: usize,
    /// The projectile mass M_p over the runs (g): smallest, median (nearest
    /// rank), largest.
    /// With `projectile_mass = "shells"` it follows each seed's lattice, a
    /// source of scatter between seeds (docs/CALIBRATION.md); with a
    /// fraction or a mass it is within half a polygon of its target.
    pub projectile_mass: (f64, f64, f64),
}

impl RadiusResult {
    /// The unit of a fraction (1).
    fn one(&self) -> f64 {
        1.0
    }

    /// The unit of M2/M1 in the finite-size scaling: a cell's mass (g).
    fn in_cells(&self) -> f64 {
        self.cell_mass
    }

    /// The span of m_2's top (erg) if it is more than the maximum alone: a
    /// flat top over which the m_2 points do not pin E_c.
    pub fn m2_flat_top(&self) -> Option<(f64, f64)> {
        let (lo, hi) = self.m2_top_span;
        (lo < hi).then_some((lo, hi))
    }

    /// Why E_c is not (or not reliably) located, for the report and the
    /// command line: too few energies with runs for a peak, or a grid
    /// maximum at the end of the grid.
    pub fn ec_caveat(&self) -> Option<String> {
        ec_caveat(self.points.len(), self.ec_at_grid_edge)
    }
}

/// Why E_c is not (or not reliably) located from `n_energies` energies with
/// runs, the grid maximum of m_2 at the grid's edge or not.
fn ec_caveat(n_energies: usize, at_grid_edge: bool) -> Option<String> {
    match n_energies {
        n @ 0..3 => Some(format!(
            "runs at {n} energ{} so far: a peak needs 3",
            if n == 1 { "y" } else { "ies" }
        )),
        _ if at_grid_edge => Some("grid maximum at the edge of the energy grid: extend it".into()),
        _ => None,
    }
}

/// The user's mistake of pointing `brittle analyze` at a folder that is not
/// a sweep (exit status 2, nothing written).
fn not_a_sweep(dir: &Path) -> RunError {
    RunError::Usage(crate::config::ConfigError {
        key: "DIR".into(),
        value: dir.display().to_string(),
        allowed: "a sweep folder with finished runs under runs/".into(),
    })
}

/// Rebuild the sweep folder's `runs.csv`, then read every finished run
/// with its fragments ([`read_runs`]).
pub fn load(dir: &Path) -> Result<Vec<Run>, RunError> {
    if !dir.join("runs").is_dir() {
        return Err(not_a_sweep(dir));
    }
    // A refused command changes nothing: no runs.csv rewritten for a folder
    // without finished runs, or with damaged ones (named by read_runs).
    // Scanned and written under the sweeps' lock: a sweep finishing a run
    // meanwhile writes its runs.csv after this one, not before.
    let _lock = crate::study::lock_runs(dir);
    let runs = read_runs(dir)?;
    if runs.is_empty() {
        return Err(not_a_sweep(dir));
    }
    let rows: Vec<RunRow> = runs
        .iter()
        .map(|r| r.whole.clone().unwrap_or_else(|| r.row.clone()))
        .collect();
    write_runs_csv_of(dir, &rows).map_err(|source| RunError::Io {
        path: dir.into(),
        source,
    })?;
    Ok(runs)
}

/// Every finished run of the sweep folder with its fragments, writing
/// nothing. A damaged run folder (one whose files do not parse,
/// [`crate::output::read::check_run_folder`]) is refused, naming it: the
/// analysis of a study is not silently made smaller.
pub fn read_runs(dir: &Path) -> Result<Vec<Run>, RunError> {
    if !dir.join("runs").is_dir() {
        return Err(not_a_sweep(dir));
    }
    let scan = scan_runs(dir).map_err(|source| RunError::Io {
        path: dir.into(),
        source,
    })?;
    let n = scan.damaged.len();
    if let Some(mut first) = scan.damaged.into_iter().next() {
        if let RunError::Corrupt { why, .. } = &mut first {
            why.push_str(&format!(
                " ({n} damaged run folder{} in {}: `brittle sweep` with the same plan runs {} again)",
                if n == 1 { "" } else { "s" },
                dir.display(),
                if n == 1 { "it" } else { "them" }
            ));
        }
        return Err(first);
    }
    let mut runs = Vec::with_capacity(scan.finished.len());
    for (row, frags, summary) in scan.finished {
        let (whole, (row, frags)) = match &summary.discs {
            Some(discs) => (Some(row.clone()), first_disc(row, frags, &discs[0])),
            None => (None, (row, frags)),
        };
        let alpha = summary.cracks.class_angle_deg;
        // A full folder made before crack paths: classified from its files,
        // at its own α and the default path options.
        // A collision's crack paths are both discs' together: not disc 1's.
        let crack_paths = match summary.crack_paths.filter(|_| whole.is_none()) {
            Some(p) => Some(p),
            None => crate::output::read::read_crack_input(&dir.join(&row.dir))?.map(|input| {
                let options = PathOptions::default();
                input.summary(&input.paths(alpha, &options), alpha, options)
            }),
        };
        runs.push(Run {
            row,
            whole,
            frags,
            crack_paths,
            parameters: summary.loading_parameters,
            n_beams: summary.n_beams,
        });
    }
    Ok(runs)
}

/// A collision run as the analysis sees it: disc 1 alone, the body its
/// partner broke, as the projectile's disc is (disc 2 is its mirror,
/// `tests/loadings.rs`). Its mass, fragments, moments and E_d are disc
/// 1's, and its energy is E_0/2, its share of the kinetic energy in the
/// centre-of-mass frame for equal masses (exactly ½ μ V² · m_2/M; the two
/// discs' masses differ by the lattice's ~1%), so that E_0/m_tot is the
/// disc's specific energy, as for the other loadings. Taking both discs
/// would double the runs without doubling the information: they break
/// together, so their results are correlated. The ledger error is the
/// whole system's, halved with E_0 so that its share of E_0 is kept; the
/// crack paths (both discs') are left out.
fn first_disc(row: RunRow, frags: Vec<Frag>, disc: &DiscSummary) -> (RunRow, Vec<Frag>) {
    let row = RunRow {
        energy: 0.5 * row.energy,
        energy_error: 0.5 * row.energy_error,
        total_mass: disc.total_mass,
        n_fragments: disc.n_fragments,
        m_max: disc.m_max,
        m_second: disc.m_second,
        m1: disc.m1,
        m2: disc.m2,
        cracking_energy: disc.cracking_energy,
        ..row
    };
    let frags = frags.into_iter().filter(|f| f.disc == Some(0)).collect();
    (row, frags)
}

/// Group the runs of one radius by sweep point ([`RunRow::point`]), each
/// at its E_0 (erg), ascending: an energy sweep's energy, or for a sweep
/// of speeds or strain rates the mean E_0 of the point's runs (it differs
/// a little from seed to seed with m_tot).
fn by_energy<'a>(runs: &[&'a Run]) -> Vec<(f64, Vec<&'a Run>)> {
    let mut points: Vec<((Control, f64), Vec<&Run>)> = Vec::new();
    for r in runs {
        let key = r.row.point();
        match points.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(r),
            None => points.push((key, vec![r])),
        }
    }
    let mut groups: Vec<(f64, Vec<&Run>)> = points
        .into_iter()
        .map(|((control, value), g)| {
            let energy = match control {
                Control::Energy => value,
                _ => g.iter().map(|r| r.row.energy).sum::<f64>() / g.len() as f64,
            };
            (energy, g)
        })
        .collect();
    groups.sort_by(|a, b| a.0.total_cmp(&b.0));
    groups
}

/// Per energy group, the values of `f` over its runs.
fn values_of(groups: &[(f64, Vec<&Run>)], f: impl Fn(&Run) -> f64) -> Vec<Vec<f64>> {
    groups
        .iter()
        .map(|g| g.1.iter().map(|r| f(r)).collect())
        .collect()
}

/// Peak location of the mean of `f` over energies by both estimators, each
/// with its bootstrap interval ([`peak_estimates`]).
fn peak_with_interval(
    groups: &[(f64, Vec<&Run>)],
    f: &dyn Fn(&Run) -> f64,
    seed: u64,
    how: Resampling,
) -> PeakEstimates {
    let x: Vec<f64> = groups.iter().map(|g| g.0).collect();
    peak_estimates_resampled(&x, &values_of(groups, f), &seeds_of(groups), seed, how)
}

/// The seeds of the runs at each energy of `groups`, in their order.
fn seeds_of(groups: &[(f64, Vec<&Run>)]) -> Vec<Vec<u64>> {
    groups
        .iter()
        .map(|g| g.1.iter().map(|r| r.row.seed).collect())
        .collect()
}

/// Where the mean of the values peaks over `x` (ascending; `values[i]` the
/// runs' values at `x[i]`, at least one each), by both estimators, each
/// with its bootstrap interval: runs resampled within each point
/// ([`Resampling::Runs`]), the same resamples for both, from the bootstrap
/// stream `seed`. None with fewer than three points. The locating sweep
/// ([`crate::sweep::locate`]) reads E_c through it; `brittle analyze`
/// through [`peak_estimates_resampled`], its seeds resampled by default.
pub fn peak_estimates(x: &[f64], values: &[Vec<f64>], seed: u64) -> PeakEstimates {
    // Per energy the seeds do not matter: any labels will do.
    let labels: Vec<Vec<u64>> = values
        .iter()
        .map(|v| (0..v.len() as u64).collect())
        .collect();
    peak_estimates_resampled(x, values, &labels, seed, Resampling::Runs)
}

/// [`peak_estimates`] with `seeds[i]` the seeds of the runs `values[i]`
/// and the replicates drawn as `how` says ([`stats::bootstrap_draws`]).
pub fn peak_estimates_resampled(
    x: &[f64],
    values: &[Vec<f64>],
    seeds: &[Vec<u64>],
    seed: u64,
    how: Resampling,
) -> PeakEstimates {
    if x.len() < 3 {
        return PeakEstimates {
            parabola: None,
            top_centre: None,
            fit: None,
        };
    }
    let (y, se): (Vec<f64>, Vec<f64>) = values.iter().map(|v| mean_stderr(v)).unzip();
    let centre = |y: &[f64]| top_centre(x, y, TOP_LEVEL);
    let ln_x: Vec<f64> = x.iter().map(|e| e.ln()).collect();
    let runs: Vec<f64> = values.iter().map(|v| v.len() as f64).collect();
    // The stretch is part of the estimator: found again on every resample
    // (its means and standard errors), so the interval holds the noise of
    // which points count as the top; the points weighted by the runs each
    // has in it (with seeds resampled their number changes).
    let fit = |y: &[f64], se: &[f64], w: &[f64]| {
        stats::fit_vertex(&ln_x, y, w, stats::top_stretch(y, se, FIT_LEVEL)).exp()
    };
    let mut rng = Stream::new(seed, Purpose::Bootstrap);
    let mut vals = [Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..RESAMPLES {
        let draw = stats::bootstrap_draws(seeds, how, &mut rng);
        let (yb, seb) = drawn_mean_stderr(values, &draw);
        vals[0].push(peak(x, &yb));
        vals[1].push(centre(&yb));
        let wb: Vec<f64> = draw.iter().map(|d| d.len() as f64).collect();
        vals[2].push(fit(&yb, &seb, &wb));
    }
    let [vals_p, vals_c, vals_f] = vals;
    PeakEstimates {
        parabola: Some(bootstrap_interval(peak(x, &y), vals_p)),
        top_centre: Some(bootstrap_interval(centre(&y), vals_c)),
        fit: Some(bootstrap_interval(fit(&y, &se, &runs), vals_f)),
    }
}

/// One bootstrap replicate: at each point, the values at the indices
/// `draw` ([`stats::bootstrap_draws`]) gives it; their means and standard
/// errors of the mean.
fn drawn_mean_stderr(values: &[Vec<f64>], draw: &[Vec<usize>]) -> (Vec<f64>, Vec<f64>) {
    values
        .iter()
        .zip(draw)
        .map(|(v, d)| {
            let drawn: Vec<f64> = d.iter().map(|&k| v[k]).collect();
            stats::mean_stderr(&drawn)
        })
        .unzip()
}

/// `value` with the 95% interval (2.5% and 97.5% quantiles) of its bootstrap
/// replicates `vals`; no ends when there are none.
fn bootstrap_interval(value: f64, mut vals: Vec<f64>) -> Interval {
    vals.sort_by(f64::total_cmp);
    Interval {
        value,
        lo: stats::quantile(&vals, 0.025),
        hi: stats::quantile(&vals, 0.975),
    }
}

/// Why [`beta_fit`] gives no β.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BetaMiss {
    /// Fewer than three energies above E_c.
    TooFewEnergies,
    /// The straightest line is at an end of the E_c' search range: no E_c'
    /// makes the plot straight (m_max/m_tot does not follow a power law of
    /// E_0 − E_c' there), so β is undetermined.
    AtSearchEdge,
}

impl BetaMiss {
    /// The reason, for the report.
    pub fn reason(self) -> &'static str {
        match self {
            BetaMiss::TooFewEnergies => "fewer than three energies above E_c",
            BetaMiss::AtSearchEdge => {
                "no E_c makes the log-log plot straight (straightest at the edge of the search range)"
            }
        }
    }
}

/// The straight line of the β fit:
/// ln(m_max/m_tot) = `intercept` − β ln(E_0 − `ec`), E_0 in erg.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BetaLine {
    /// β (1).
    pub beta: f64,
    /// The E_c that makes the plot straightest (erg).
    pub ec: f64,
    /// ln of the line's m_max/m_tot at E_0 − E_c = 1 erg.
    pub intercept: f64,
    /// The energies fitted (E_0 above the m_2 peak, erg), ascending.
    pub energies: Vec<f64>,
}

impl BetaLine {
    /// The line's m_max/m_tot at `energy` (erg).
    pub fn at(&self, energy: f64) -> f64 {
        (self.intercept - self.beta * (energy - self.ec).ln()).exp()
    }
}

/// β fit: among E_c' = k/400 × (the smallest energy above `ec`), k = 1…399,
/// the one that makes log(m_max/m_tot) against log(E_0 − E_c') straightest
/// (least residual per degree of freedom), over the energies above `ec`.
pub fn beta_fit(energies: &[f64], m_max_frac: &[f64], ec: f64) -> Result<BetaLine, BetaMiss> {
    const STEPS: usize = 400;
    let above: Vec<usize> = (0..energies.len())
        .filter(|&k| energies[k] > ec && m_max_frac[k] > 0.0)
        .collect();
    if above.len() < 3 {
        return Err(BetaMiss::TooFewEnergies);
    }
    let e_min = energies[above[0]];
    let y: Vec<f64> = above.iter().map(|&i| m_max_frac[i].ln()).collect();
    let mut best: Option<(BetaLine, f64, usize)> = None;
    for k in 1..STEPS {
        let c = e_min * k as f64 / STEPS as f64;
        let x: Vec<f64> = above.iter().map(|&i| (energies[i] - c).ln()).collect();
        let (intercept, slope, rss) = linear_fit(&x, &y);
        let score = rss / (x.len() - 2) as f64;
        if best.as_ref().is_none_or(|b| score < b.1) {
            let line = BetaLine {
                beta: -slope,
                ec: c,
                intercept,
                energies: vec![],
            };
            best = Some((line, score, k));
        }
    }
    match best {
        Some((mut line, _, k)) if k > 1 && k < STEPS - 1 => {
            line.energies = above.iter().map(|&i| energies[i]).collect();
            Ok(line)
        }
        _ => Err(BetaMiss::AtSearchEdge),
    }
}

/// τ by least squares on the log-binned density of `masses` (g) over the
/// bins whose mass is in `range` (g); needs three such bins.
fn tau_lsq(masses: &[f64], range: (f64, f64)) -> Option<f64> {
    let (bins, _) = log_binned_density(masses, DENSITY_BINS_PER_DECADE);
    let fit: Vec<(f64, f64)> = bins
        .iter()
        .filter(|(m, _)| *m >= range.0 && *m <= range.1)
        .copied()
        .collect();
    (fit.len() >= 3).then(|| {
        let x: Vec<f64> = fit.iter().map(|p| p.0.ln()).collect();
        let y: Vec<f64> = fit.iter().map(|p| p.1.ln()).collect();
        -linear_fit(&x, &y).1
    })
}

/// τ by maximum likelihood of `masses` (g) above a fixed `x_min` (g), with
/// at least 20 of them there.
fn tau_mle_above(masses: &[f64], x_min: f64) -> Option<f64> {
    let n = masses.iter().filter(|m| **m >= x_min).count();
    (n >= 20).then(|| stats::power_law_mle(masses, x_min))
}

/// The fragments' masses (g) of `g`'s runs, pooled.
fn pooled(g: &[&Run]) -> Vec<f64> {
    g.iter()
        .flat_map(|r| r.frags.iter().map(|f| f.mass))
        .collect()
}

/// Each energy's estimates over its runs, τ three ways from its pooled
/// fragments (`tau_lsq_range` the least-squares range and fixed x_min, g).
fn energy_points(groups: &[(f64, Vec<&Run>)], tau_lsq_range: (f64, f64)) -> Vec<EnergyPoint> {
    groups
        .iter()
        .enumerate()
        .map(|(k, (e, g))| EnergyPoint {
            energy: *e,
            given: match g[0].row.point() {
                (Control::Energy, _) => None,
                (c, value) => Some(Given {
                    key: c.key(),
                    value,
                    unit: c.unit(),
                }),
            },
            total_mass: g.iter().map(|r| r.row.total_mass).sum::<f64>() / g.len() as f64,
            n_runs: g.len(),
            m_max_frac: estimate(g, Run::m1_frac),
            m_second_frac: estimate(g, Run::m2_frac),
            m2_over_m1: estimate(g, Run::mbar),
            n_fragments: estimate(g, |r| r.row.n_fragments as f64),
            cracking_efficiency: estimate(g, Run::ed_frac),
            fraction_vx_positive: estimate(g, Run::vx_pos_frac),
            crack_paths: crack_point(g, k),
            tau_mle: power_law_fit(&pooled(g), 20).map(|f| f.0),
            tau_mle_fixed: tau_mle_above(&pooled(g), tau_lsq_range.0),
            tau_lsq: tau_lsq(&pooled(g), tau_lsq_range),
        })
        .collect()
}

/// β with its bootstrap interval (runs resampled within each energy), the
/// E_c' of its straightest line, the line, or why there is none.
struct BetaReading {
    beta: Option<Interval>,
    ec_beta: Option<f64>,
    beta_line: Option<BetaLine>,
    beta_note: Option<&'static str>,
}

/// β of m_max/m_tot (`m1`, means at `energies`) above `ec` ([`beta_fit`]),
/// its interval from replicates drawn as `how` says.
fn beta_reading(
    groups: &[(f64, Vec<&Run>)],
    energies: &[f64],
    m1: &[f64],
    ec: Option<Interval>,
    how: Resampling,
) -> BetaReading {
    let (mut beta, mut ec_beta, mut beta_line, mut beta_note) = (None, None, None, None);
    match ec.map(|ec| (ec, beta_fit(energies, m1, ec.value))) {
        Some((_, Err(miss))) => beta_note = Some(miss.reason()),
        Some((ec, Ok(line))) => {
            ec_beta = Some(line.ec);
            let b = line.beta;
            beta_line = Some(line);
            let mut rng = Stream::new(3, Purpose::Bootstrap);
            let m1_values = values_of(groups, Run::m1_frac);
            let seeds = seeds_of(groups);
            let vals = (0..RESAMPLES)
                .filter_map(|_| {
                    let draw = stats::bootstrap_draws(&seeds, how, &mut rng);
                    let (yb, _) = drawn_mean_stderr(&m1_values, &draw);
                    beta_fit(energies, &yb, ec.value).ok().map(|r| r.beta)
                })
                .collect();
            beta = Some(bootstrap_interval(b, vals));
        }
        None => beta_note = Some("E_c not found"),
    }
    BetaReading {
        beta,
        ec_beta,
        beta_line,
        beta_note,
    }
}

/// τ at the grid energy nearest E_c: that energy, least squares over
/// `range`, maximum likelihood with its CSN x_min (g), and above the fixed
/// x_min = `range.0`, each with its bootstrap interval where it has one.
struct TauAtEc {
    energy: Option<f64>,
    lsq: Option<f64>,
    mle: Option<Interval>,
    mle_xmin: Option<f64>,
    mle_fixed: Option<Interval>,
}

/// [`TauAtEc`] of the runs `groups` at `ec`.
fn tau_at_ec(groups: &[(f64, Vec<&Run>)], ec: Option<Interval>, range: (f64, f64)) -> TauAtEc {
    // τ at the grid energy nearest E_c.
    let (mut tau_energy, mut tau_at_ec, mut tau_mle, mut tau_mle_xmin) = (None, None, None, None);
    let mut tau_mle_fixed = None;
    if let Some(ec) = ec
        && let Some((e, g)) = groups
            .iter()
            .min_by(|a, b| (a.0 - ec.value).abs().total_cmp(&(b.0 - ec.value).abs()))
    {
        tau_energy = Some(*e);
        let masses = pooled(g);
        tau_at_ec = tau_lsq(&masses, range);
        if let Some(t) = tau_mle_above(&masses, range.0) {
            // Over the runs: a run's fragments are not independent draws.
            let ci = bootstrap(g, RESAMPLES, 5, 0.025, 0.975, |runs| {
                tau_mle_above(&pooled(runs), range.0)
            });
            tau_mle_fixed = Some(Interval {
                value: t,
                lo: ci.map(|c| c.0),
                hi: ci.map(|c| c.1),
            });
        }
        if let Some((t, xmin, _, _)) = power_law_fit(&masses, 20) {
            tau_mle_xmin = Some(xmin);
            let ci = bootstrap(&masses, RESAMPLES / 4, 4, 0.025, 0.975, |s| {
                power_law_fit(s, 20).map(|f| f.0)
            });
            tau_mle = Some(Interval {
                value: t,
                lo: ci.map(|c| c.0),
                hi: ci.map(|c| c.1),
            });
        }
    }
    TauAtEc {
        energy: tau_energy,
        lsq: tau_at_ec,
        mle: tau_mle,
        mle_xmin: tau_mle_xmin,
        mle_fixed: tau_mle_fixed,
    }
}

fn analyze_radius(
    radius: f64,
    runs: &[&Run],
    cfg: &crate::config::Config,
    stopped_at_cap: usize,
    (ec_from, how): (EcEstimator, Resampling),
) -> RadiusResult {
    let groups = by_energy(runs);
    let total_mass = runs.iter().map(|r| r.row.total_mass).sum::<f64>() / runs.len() as f64;
    // The range of τ's least-squares fit, and the fixed x_min: two cells'
    // mass to 5% of the disc.
    let m_cell = cfg.density * cfg.thickness * cfg.cell_size * cfg.cell_size;
    let tau_lsq_range = (2.0 * m_cell, 0.05 * total_mass);
    let points = energy_points(&groups, tau_lsq_range);
    let ec_m2 = peak_with_interval(&groups, &Run::m2_frac, 1, how);
    let ec = ec_m2.by(ec_from);
    let m2_means: Vec<f64> = points.iter().map(|p| p.m_second_frac.mean).collect();
    let k_max = (0..m2_means.len()).max_by(|&a, &b| m2_means[a].total_cmp(&m2_means[b]));
    let ec_at_grid_edge = k_max.is_some_and(|k| k == 0 || k + 1 == m2_means.len());
    let m2_se: Vec<f64> = points.iter().map(|p| p.m_second_frac.stderr).collect();
    let (top_lo, top_hi) = stats::top_within_errors(&m2_means, &m2_se);
    let m2_top_span = (points[top_lo].energy, points[top_hi].energy);
    let ec_mbar = peak_with_interval(&groups, &Run::mbar, 2, how);
    let energies: Vec<f64> = points.iter().map(|p| p.energy).collect();
    let m1: Vec<f64> = points.iter().map(|p| p.m_max_frac.mean).collect();
    let BetaReading {
        beta,
        ec_beta,
        beta_line,
        beta_note,
    } = beta_reading(&groups, &energies, &m1, ec, how);
    let TauAtEc {
        energy: tau_energy,
        lsq: tau_at_ec,
        mle: tau_mle,
        mle_xmin: tau_mle_xmin,
        mle_fixed: tau_mle_fixed,
    } = tau_at_ec(&groups, ec, tau_lsq_range);
    let max_cracking_efficiency = points
        .iter()
        .max_by(|a, b| {
            a.cracking_efficiency
                .mean
                .total_cmp(&b.cracking_efficiency.mean)
        })
        .map(|p| (p.cracking_efficiency.mean, p.energy));
    let max_ledger_error = runs
        .iter()
        .map(|r| (r.row.energy_error / r.row.energy).abs())
        .fold(0.0, f64::max);
    let mut masses: Vec<f64> = runs.iter().map(|r| r.row.projectile_mass).collect();
    masses.sort_by(f64::total_cmp);
    let projectile_mass = (
        masses[0],
        stats::quantile(&masses, 0.5).expect("a radius has runs"),
        masses[masses.len() - 1],
    );
    let tau_note = if ec.is_none() {
        Some("E_c not found: τ is measured at the grid energy nearest it")
    } else if tau_at_ec.is_none() && tau_mle.is_none() && tau_mle_fixed.is_none() {
        Some("too few fragments at E_c for a power-law fit")
    } else {
        None
    };
    RadiusResult {
        ec_note: ec_caveat(points.len(), ec_at_grid_edge),
        radius,
        cell_size: cfg.cell_size,
        cell_mass: m_cell,
        total_mass,
        ec_specific: ec.map(|e| e.value / total_mass),
        loading: runs
            .first()
            .map_or("projectile", |r| r.parameters.loading().name()),
        critical_control: ec.and_then(|e| CriticalControl::of(runs, e)),
        points,
        ec,
        ec_m2,
        ec_at_grid_edge,
        m2_top_span,
        ec_mbar,
        beta,
        ec_beta,
        beta_line,
        beta_note,
        tau_energy,
        tau_lsq: tau_at_ec,
        tau_lsq_range,
        tau_mle,
        tau_mle_xmin,
        tau_mle_fixed,
        max_cracking_efficiency,
        max_ledger_error,
        stopped_at_cap,
        projectile_mass,
        tau_note,
    }
}

/// The analysis of a whole sweep.
#[derive(Clone, Debug, Serialize)]
pub struct Analysis {
    /// `brittle` version.
    pub version: String,
    /// Finished runs analysed.
    pub n_runs: usize,
    /// Runs the folder's `plan.toml` lists, when it has one (for a locating
    /// plan, the runs of the rounds decided so far): more than `n_runs`
    /// while the sweep is unfinished.
    pub n_planned: Option<usize>,
    /// Runs of those planned that failed (a numerical blow-up, recorded as
    /// `runs/<name>.failed.json`): a sweep whose finished and failed runs
    /// make up `n_planned` is finished, with that many fewer runs.
    pub n_failed: usize,
    /// Whether the folder's plan locates E_c (`[locate]`): the report then
    /// counts `n_planned` as its rounds' runs.
    pub located: bool,
    /// The arithmetic fingerprints of the builds that made the runs, from the
    /// folder's `fingerprint.toml` (the first build's, then any mixed in
    /// with `--allow-mixed-builds`); empty if it has none.
    pub arithmetic: Vec<String>,
    /// The E_c estimator that β, τ and the figures at E_c use.
    pub ec_estimator: EcEstimator,
    /// How every bootstrap interval's replicates were drawn: `seeds` (the
    /// cluster bootstrap, the default) or `runs` (per energy).
    pub resampling: Resampling,
    /// With `--observed-at`: the time per radius (s/cm) the runs were read
    /// at ([`AnalyzeOptions::observed_at`]); absent for the runs' ends.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub observed_at: Option<f64>,
    /// With `--radii`: the radii (cm) read, of a folder that has more;
    /// absent when every radius is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub only_radii: Option<Vec<f64>>,
    /// One entry per radius, ascending.
    pub radii: Vec<RadiusResult>,
    /// Finite-size scaling of the transition, for three or more radii
    /// ([`scaling::MIN_RADII`]) with at least three energies each.
    pub finite_size: Option<scaling::FiniteSize>,
}

impl Analysis {
    /// Whether the folder's plan lists runs that neither finished nor
    /// failed: its figures are then interim.
    pub fn unfinished(&self) -> bool {
        self.n_planned
            .is_some_and(|n| n > self.n_runs + self.n_failed)
    }
}

/// What an analysis of a sweep folder reads and how it locates E_c
/// (`brittle analyze`'s flags).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AnalyzeOptions {
    /// How E_c is located for everything measured at or above it.
    pub ec_from: EcEstimator,
    /// Read the runs as they were at K × R (s/cm), one of the times of
    /// their `observe_per_radius` ([`observed_at`]); their ends if `None`.
    pub observed_at: Option<f64>,
    /// Only the runs at these radii (cm), each of which must have finished
    /// runs; every radius if empty. For a sweep still running at its
    /// largest radius, or the scaling without some sizes.
    pub radii: Vec<f64>,
    /// How the bootstrap replicates are drawn: seeds with all their runs
    /// (the default) or each energy's runs apart.
    pub resampling: Resampling,
}

impl AnalyzeOptions {
    /// The folder of the sweep folder the analysis is written to:
    /// `analysis`, `analysis-at-K` (K as given, `{:e}`), each with
    /// `-R10-R20-R30` appended when only some radii are read, then
    /// `-by-runs` when each energy's runs are resampled apart.
    pub fn folder_name(&self) -> String {
        let mut name = match self.observed_at {
            Some(k) => format!("analysis-at-{k:e}"),
            None => "analysis".to_string(),
        };
        if !self.radii.is_empty() {
            let mut radii = self.radii.clone();
            radii.sort_by(f64::total_cmp);
            radii.dedup();
            for r in radii {
                name.push_str(&format!("-R{r}"));
            }
        }
        if self.resampling == Resampling::Runs {
            name.push_str("-by-runs");
        }
        name
    }
}

/// Run the analysis of the sweep folder `dir` that `opts` asks for and write
/// it to `dir/NAME/` ([`AnalyzeOptions::folder_name`]): summary.json,
/// report.md and, for the runs' ends, the figures. Reading the ends first
/// rebuilds the folder's runs.csv ([`load`]); a reading at an observation
/// leaves it. The folder is written under a temporary name
/// (`.NAME.tmp-PID`), flushed to the disk and swapped in whole
/// ([`crate::files::swap_in`]): `NAME/` is always the whole old analysis or
/// the whole new one, even if the analysis is killed or the disk fills; the
/// temporary is removed if anything fails. A file (not a folder) of that
/// name is the user's and is refused before anything is computed.
pub fn analyze(dir: &Path, opts: &AnalyzeOptions) -> Result<(Analysis, PathBuf), RunError> {
    let name = opts.folder_name();
    let out = dir.join(&name);
    if out.exists() && !out.is_dir() {
        return Err(RunError::Usage(crate::config::ConfigError {
            key: "DIR".into(),
            value: dir.display().to_string(),
            allowed: format!(
                "a sweep folder whose `{name}` is the folder of an earlier analysis or \
                 absent: {} is a file (move it to analyse here)",
                out.display()
            ),
        }));
    }
    let runs = match opts.observed_at {
        None => load(dir)?,
        Some(_) => read_runs(dir)?,
    };
    if runs.is_empty() {
        return Err(not_a_sweep(dir));
    }
    let runs = of_radii(runs, &opts.radii)?;
    let runs = match opts.observed_at {
        Some(k) => observed_at(dir, runs, k)?,
        None => runs,
    };
    let mut analysis = analysis_of(dir, &runs, opts.ec_from, opts.resampling)?;
    analysis.observed_at = opts.observed_at;
    if !opts.radii.is_empty() {
        let planned = planned_jobs(dir, Some(&opts.radii));
        analysis.n_planned = planned.as_ref().map(|p| p.0.len());
        analysis.n_failed = n_failed(dir, planned.as_ref());
        analysis.only_radii = Some(analysis.radii.iter().map(|r| r.radius).collect());
    }
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let written = (|| {
        let _ = std::fs::remove_dir_all(&tmp);
        std::fs::create_dir(&tmp)?;
        if opts.observed_at.is_none() {
            write_figures(&tmp, &runs, &analysis)?;
        }
        let mut json = serde_json::to_string_pretty(&analysis).expect("serialises");
        json.push('\n');
        write_atomic(&tmp.join("summary.json"), json.as_bytes())?;
        write_atomic(&tmp.join("report.md"), report(&analysis).as_bytes())?;
        crate::files::swap_in(&tmp, &out)
    })();
    if written.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    written.map_err(|source| RunError::Io {
        path: out.clone(),
        source,
    })?;
    Ok((analysis, out))
}

/// The runs of `runs` at the radii `radii` (cm; all of them if empty). A
/// radius without finished runs is refused, naming the radii there are.
fn of_radii(runs: Vec<Run>, radii: &[f64]) -> Result<Vec<Run>, RunError> {
    if radii.is_empty() {
        return Ok(runs);
    }
    let mut have: Vec<f64> = runs.iter().map(|r| r.row.radius).collect();
    have.sort_by(f64::total_cmp);
    have.dedup();
    if let Some(&missing) = radii.iter().find(|r| !have.contains(r)) {
        let listed: Vec<String> = have.iter().map(|r| r.to_string()).collect();
        return Err(RunError::Usage(crate::config::ConfigError {
            key: "--radii".into(),
            value: missing.to_string(),
            allowed: format!(
                "radii (cm) of the sweep's finished runs: {}",
                listed.join(", ")
            ),
        }));
    }
    Ok(runs
        .into_iter()
        .filter(|r| radii.contains(&r.row.radius))
        .collect())
}

/// The runs the folder's `plan.toml` lists (at the radii `only`, if given),
/// when it has one; for a locating plan (`[locate]`), the runs of the rounds
/// it has decided so far (its grid and every round after,
/// [`crate::sweep::locate::locations`]), since its grid alone is not what it
/// runs; and whether the plan locates.
fn planned_jobs(dir: &Path, only: Option<&[f64]>) -> Option<(Vec<crate::study::Job>, bool)> {
    // The whole plan, not a shard of it: shards write the same plan.toml.
    let plan = std::fs::read_to_string(dir.join("plan.toml"))
        .ok()
        .and_then(|t| toml::from_str::<crate::sweep::Plan>(&t).ok())?;
    let counted = |radius: f64| only.is_none_or(|radii| radii.contains(&radius));
    let jobs = match &plan.locate {
        Some(locate) => crate::sweep::locate::locations(&plan, locate, dir)
            .iter()
            .filter(|l| counted(l.radius))
            .flat_map(|l| l.rounds.iter().flat_map(|r| r.jobs(l.radius)))
            .collect(),
        None => plan
            .jobs()
            .into_iter()
            .filter(|j| counted(j.radius))
            .collect(),
    };
    Some((jobs, plan.locate.is_some()))
}

/// How many of the jobs `planned` ([`planned_jobs`]) failed: a failure
/// record in the sweep folder `dir` and no finished run folder (a run made
/// again by hand, or merged in from a shard, beside a stale record counts
/// as finished, as the locate takes it). None without a plan, or if the
/// records cannot be read: they then count as not run.
fn n_failed(dir: &Path, planned: Option<&(Vec<crate::study::Job>, bool)>) -> usize {
    let Some((jobs, _)) = planned else {
        return 0;
    };
    crate::study::failed_runs(dir)
        .unwrap_or_default()
        .iter()
        .map(|f| f.job())
        .filter(|j| jobs.contains(j) && !dir.join("runs").join(j.name()).is_dir())
        .count()
}

/// The runs `runs` of the sweep folder `dir` as they were at
/// `time_per_radius` × R (s/cm), one of the times of their
/// `observe_per_radius`: each row's fragment scalars, broken beams and E_d
/// replaced by its summary.json observation then (its duration, energy
/// ledger and projectile stay the end's), its fragments by
/// observations.csv's masses then (their velocities and energies unknown:
/// NaN), its crack paths (the end's) dropped. A run without that
/// observation, or a collision (whose observations are the two discs'
/// together), is refused, naming it.
pub fn observed_at(dir: &Path, runs: Vec<Run>, time_per_radius: f64) -> Result<Vec<Run>, RunError> {
    let usage = |value: String, allowed: String| {
        RunError::Usage(crate::config::ConfigError {
            key: "--observed-at".into(),
            value,
            allowed,
        })
    };
    if !(time_per_radius.is_finite() && time_per_radius > 0.0) {
        return Err(usage(
            time_per_radius.to_string(),
            "a time per radius > 0 s/cm".into(),
        ));
    }
    runs.into_iter()
        .map(|run| {
            let folder = dir.join(&run.row.dir);
            if run.whole.is_some() {
                return Err(usage(
                    time_per_radius.to_string(),
                    format!(
                        "runs of one disc ({} is a collision: its observations are both discs')",
                        run.row.dir
                    ),
                ));
            }
            let summary = crate::output::read::read_summary(&folder)?;
            let Some(o) = summary.observations.iter().find(|o| {
                crate::output::read::same_observation(o.time_per_radius, time_per_radius)
            }) else {
                let had: Vec<String> = summary
                    .observations
                    .iter()
                    .map(|o| o.time_per_radius.to_string())
                    .collect();
                return Err(usage(
                    time_per_radius.to_string(),
                    format!(
                        "a time of every run's observe_per_radius (s/cm); {} has {}",
                        run.row.dir,
                        if had.is_empty() {
                            "none".to_string()
                        } else {
                            had.join(", ")
                        }
                    ),
                ));
            };
            // Checked against the summary's count by read_runs.
            let masses = crate::output::read::read_observed_masses(&folder, o.time_per_radius)?;
            let row = RunRow {
                n_fragments: o.n_fragments,
                m_max: o.m_max,
                m_second: o.m_second,
                m1: o.m1,
                m2: o.m2,
                n_broken: o.n_broken,
                cracking_energy: o.cracking_energy,
                ..run.row
            };
            let frags = masses
                .into_iter()
                .map(|mass| Frag {
                    mass,
                    vx: f64::NAN,
                    vy: f64::NAN,
                    energy: f64::NAN,
                    disc: None,
                })
                .collect();
            Ok(Run {
                row,
                frags,
                crack_paths: None,
                ..run
            })
        })
        .collect()
}

/// The analysis of the runs `runs` loaded from the sweep folder `dir`
/// ([`load`]), written nowhere: E_c located by `ec_from`, every bootstrap
/// interval's replicates drawn as `how` says.
pub fn analysis_of(
    dir: &Path,
    runs: &[Run],
    ec_from: EcEstimator,
    how: Resampling,
) -> Result<Analysis, RunError> {
    if runs.is_empty() {
        return Err(not_a_sweep(dir));
    }
    let mut radii: Vec<f64> = runs.iter().map(|r| r.row.radius).collect();
    radii.sort_by(f64::total_cmp);
    radii.dedup();
    let read_cfg = |r: &Run| {
        std::fs::read_to_string(dir.join(&r.row.dir).join("config.toml"))
            .ok()
            .and_then(|t| crate::config::Config::from_written_toml(&t).ok())
    };
    let cfg_of = |r: &Run| read_cfg(r).unwrap_or_default();
    let results: Vec<RadiusResult> = radii
        .iter()
        .map(|&radius| {
            let rs: Vec<&Run> = runs.iter().filter(|r| r.row.radius == radius).collect();
            // The stop rule's own test; for runs from before their summary
            // gave Δt, within 1e-4 of the cap (their steps were ≥ 1e4 to a run).
            let capped = |r: &&&Run| {
                read_cfg(r).is_some_and(|cfg| {
                    let dt = if r.row.time_step > 0.0 {
                        r.row.time_step
                    } else {
                        2e-4 * cfg.max_duration
                    };
                    cfg.reached_cap(r.row.duration, dt)
                })
            };
            let stopped_at_cap = rs.iter().filter(capped).count();
            analyze_radius(radius, &rs, &cfg_of(rs[0]), stopped_at_cap, (ec_from, how))
        })
        .collect();
    let planned = planned_jobs(dir, None);
    let arithmetic = crate::study::recorded_fingerprint(dir)
        .map(|f| std::iter::once(f.arithmetic).chain(f.mixed).collect())
        .unwrap_or_default();
    let analysis = Analysis {
        version: crate::VERSION.into(),
        n_runs: runs.len(),
        n_planned: planned.as_ref().map(|p| p.0.len()),
        n_failed: n_failed(dir, planned.as_ref()),
        located: planned.as_ref().is_some_and(|p| p.1),
        arithmetic,
        ec_estimator: ec_from,
        resampling: how,
        observed_at: None,
        only_radii: None,
        finite_size: finite_size(runs, &results, ec_from, how),
        radii: results,
    };
    Ok(analysis)
}

/// The curves of `f` against specific energy, one per radius of `results`,
/// each at its linear size L = R/a, and in `unit` (of the radius: 1, or a
/// cell's mass for M2/M1).
fn size_curves(
    runs: &[Run],
    results: &[RadiusResult],
    f: fn(&Run) -> f64,
    unit: fn(&RadiusResult) -> f64,
) -> Vec<scaling::SizeCurve> {
    results
        .iter()
        .map(|res| {
            let rs: Vec<&Run> = runs.iter().filter(|r| r.row.radius == res.radius).collect();
            let groups = by_energy(&rs);
            let u = unit(res);
            scaling::SizeCurve {
                radius: res.radius,
                size: res.radius / res.cell_size,
                e: groups.iter().map(|g| g.0 / res.total_mass).collect(),
                samples: groups
                    .iter()
                    .map(|g| g.1.iter().map(|r| f(r) / u).collect())
                    .collect(),
                seeds: seeds_of(&groups),
            }
        })
        .collect()
}

/// Finite-size scaling over the radii with at least three energies, if
/// there are [`scaling::MIN_RADII`] of them; each curve's peak located by
/// the fit of the top when `ec_from` is [`EcEstimator::Fit`], else by the
/// three-point parabola (the centre of the top has no height).
fn finite_size(
    runs: &[Run],
    results: &[RadiusResult],
    ec_from: EcEstimator,
    how: Resampling,
) -> Option<scaling::FiniteSize> {
    let by = match ec_from {
        EcEstimator::Fit => scaling::PeakBy::Fit,
        EcEstimator::Parabola | EcEstimator::TopCentre => scaling::PeakBy::Parabola,
    };
    let results: Vec<RadiusResult> = results
        .iter()
        .filter(|r| r.points.len() >= 3)
        .cloned()
        .collect();
    let (m2, mbar, m1) = (
        size_curves(runs, &results, Run::m2_frac, RadiusResult::one),
        size_curves(runs, &results, Run::mbar, RadiusResult::in_cells),
        size_curves(runs, &results, Run::m1_frac, RadiusResult::one),
    );
    let curves = scaling::SweepCurves {
        m2_frac: &m2,
        m2_over_m1: &mbar,
        m1_frac: &m1,
    };
    let sizes = scaling::size_scaling(curves, RESAMPLES / 2, by, how)?;
    let without_smallest = scaling::size_scaling(curves.without_smallest(), RESAMPLES / 2, by, how);
    let tau = results
        .iter()
        .filter_map(|r| {
            Some(scaling::TauAtSize {
                radius: r.radius,
                specific_energy: r.tau_energy? / r.total_mass,
                tau: r.tau_mle?,
                tau_mle_fixed: r.tau_mle_fixed,
                tau_lsq: r.tau_lsq,
            })
        })
        .collect();
    Some(scaling::FiniteSize {
        peak_by: by,
        sizes,
        without_smallest,
        tau,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixed-x_min MLE and the fixed-range least squares on samples of
    /// p(m) ∝ m^(−τ), m ≥ 1 (by inversion) under a bump below 1 that both
    /// must ignore: τ within 3 σ = 3 (τ − 1)/√n for the MLE, within 0.05 for
    /// the fit of the log-binned density; too few points above x_min: none.
    #[test]
    fn tau_above_a_fixed_x_min_and_over_a_fixed_range() {
        for (tau, seed) in [(1.9, 21), (2.2, 22)] {
            let mut rng = Stream::new(seed, Purpose::Bootstrap);
            let mut m: Vec<f64> = (0..20_000)
                .map(|_| (1.0 - rng.uniform()).powf(-1.0 / (tau - 1.0)))
                .collect();
            m.extend((0..5_000).map(|_| 0.2 + 0.7 * rng.uniform()));
            let x_min = 2.0;
            let n = m.iter().filter(|v| **v >= x_min).count() as f64;
            let t = tau_mle_above(&m, x_min).unwrap();
            assert!(
                (t - tau).abs() < 3.0 * (tau - 1.0) / n.sqrt(),
                "MLE {t} vs {tau}"
            );
            let t = tau_lsq(&m, (x_min, 200.0)).unwrap();
            assert!((t - tau).abs() < 0.05, "LSQ {t} vs {tau}");
        }
        assert_eq!(tau_mle_above(&[3.0; 19], 2.0), None);
        assert!(tau_mle_above(&[3.0, 4.0].repeat(10), 2.0).is_some());
    }

    /// The fit of the top (ln of its vertex) on a noiseless curve `y` over
    /// `ln_x`, every point of equal weight: what the fit estimates.
    fn noiseless_fit(ln_x: &[f64], y: &[f64]) -> f64 {
        let stretch = stats::top_stretch(y, &vec![0.0; y.len()], FIT_LEVEL);
        stats::fit_vertex(ln_x, y, &vec![1.0; y.len()], stretch)
    }

    /// The fit's 95% interval covers what it estimates at about its nominal
    /// rate because its stretch is found again on every resample. A
    /// surrogate: a Gaussian top in ln E_0 (height 0.25, σ = 0.4) on 13
    /// energies 0.25 apart in ln E_0, 20 runs each with Gaussian noise 0.1
    /// (clipped at 0, as a fraction is), 300 data sets. The target is the
    /// estimator on the noiseless curve. With the stretch found once on the
    /// means and kept (the estimator before session 32) the same data sets
    /// cover it 0.91 of the time; found again, 0.98. The bound 0.93 lies
    /// 3 binomial standard errors (1.5 points at 0.95) under 0.95: it fails
    /// an interval that misses twice as often as it should, not one that is
    /// a point or two short.
    #[test]
    fn the_fits_interval_covers_its_peak_with_the_stretch_found_again() {
        let ln_x: Vec<f64> = (0..13).map(|i| 1.0 + 0.25 * f64::from(i)).collect();
        let x: Vec<f64> = ln_x.iter().map(|l| l.exp()).collect();
        let top = |ln_e: f64| 0.25 * (-(ln_e - 2.57_f64).powi(2) / (2.0 * 0.16)).exp();
        let truth: Vec<f64> = ln_x.iter().map(|&l| top(l)).collect();
        let runs = vec![20.0; 13];
        let target = noiseless_fit(&ln_x, &truth).exp();
        let mut rng = Stream::new(33, Purpose::Bootstrap);
        let (mut found_again, mut kept) = (0, 0);
        let sets = 300;
        for set in 0..sets {
            let values: Vec<Vec<f64>> = truth
                .iter()
                .map(|&t| {
                    (0..20)
                        .map(|_| (t + 0.1 * stats::normal(&mut rng)).max(0.0))
                        .collect()
                })
                .collect();
            let fit = peak_estimates(&x, &values, set + 1).fit.unwrap();
            found_again += usize::from(fit.lo.unwrap() <= target && target <= fit.hi.unwrap());
            // The same data sets, the stretch of the means kept.
            let (y, se): (Vec<f64>, Vec<f64>) = values.iter().map(|v| mean_stderr(v)).unzip();
            let stretch = stats::top_stretch(&y, &se, FIT_LEVEL);
            let mut boot = Stream::new(set + 1, Purpose::Bootstrap);
            let labels: Vec<Vec<u64>> = vec![(0..20).collect(); 13];
            let reps: Vec<f64> = (0..RESAMPLES)
                .map(|_| {
                    let draw = stats::bootstrap_draws(&labels, Resampling::Runs, &mut boot);
                    let (yb, _) = drawn_mean_stderr(&values, &draw);
                    stats::fit_vertex(&ln_x, &yb, &runs, stretch).exp()
                })
                .collect();
            let kept_interval = bootstrap_interval(target, reps);
            kept += usize::from(
                kept_interval.lo.unwrap() <= target && target <= kept_interval.hi.unwrap(),
            );
        }
        let rate = |n: usize| n as f64 / sets as f64;
        assert!(
            rate(found_again) >= 0.93,
            "found again: {}",
            rate(found_again)
        );
        // The surrogate is one where the choice of stretch matters: kept,
        // the interval covers less often.
        assert!(
            rate(kept) < rate(found_again) - 0.03,
            "kept {} found again {}",
            rate(kept),
            rate(found_again)
        );
    }

    /// A seed that carries over from energy to energy (each seed's top
    /// shifted in ln E_0 by its own δ ~ N(0, 0.3²), as a lattice that breaks
    /// early or late at every energy would; a Gaussian top of height 0.25,
    /// σ = 0.4, on 13 energies 0.25 apart, 20 seeds at every energy, per-run
    /// noise 0.05, 300 data sets): the fit's interval with seeds resampled
    /// covers the estimator's value on the mean curve (a Gaussian of
    /// σ² = 0.4² + 0.3² about the same centre) at about its nominal rate, where runs resampled per energy, which break up each seed's
    /// shift, cover it less often (0.94 against 0.88 on these data sets).
    /// The bound 0.92 is 2.3 binomial standard errors (1.3 points at 0.95)
    /// under 0.95.
    #[test]
    fn seeds_resampled_cover_a_peak_that_seeds_shift_together() {
        let ln_x: Vec<f64> = (0..13).map(|i| 1.0 + 0.25 * f64::from(i)).collect();
        let x: Vec<f64> = ln_x.iter().map(|l| l.exp()).collect();
        let centre = 2.57_f64;
        let top = |u: f64| 0.25 * (-u * u / (2.0 * 0.16)).exp();
        // The mean over seeds: the top convolved with the shifts' Gaussian.
        let mean: Vec<f64> = ln_x
            .iter()
            .map(|l| 0.25 * (0.16_f64 / 0.25).sqrt() * (-(l - centre).powi(2) / (2.0 * 0.25)).exp())
            .collect();
        let target = noiseless_fit(&ln_x, &mean);
        let mut rng = Stream::new(34, Purpose::Bootstrap);
        let seeds: Vec<Vec<u64>> = vec![(1..=20).collect(); 13];
        let (mut by_seed, mut by_run) = (0, 0);
        let sets = 300;
        for set in 0..sets {
            let shifts: Vec<f64> = (0..20).map(|_| 0.3 * stats::normal(&mut rng)).collect();
            let values: Vec<Vec<f64>> = ln_x
                .iter()
                .map(|&l| {
                    shifts
                        .iter()
                        .map(|d| (top(l - centre - d) + 0.05 * stats::normal(&mut rng)).max(0.0))
                        .collect()
                })
                .collect();
            let covers = |how| {
                let fit = peak_estimates_resampled(&x, &values, &seeds, set + 1, how)
                    .fit
                    .unwrap();
                let (lo, hi) = (fit.lo.unwrap().ln(), fit.hi.unwrap().ln());
                usize::from(lo <= target && target <= hi)
            };
            by_seed += covers(Resampling::Seeds);
            by_run += covers(Resampling::Runs);
        }
        let rate = |n: usize| n as f64 / sets as f64;
        assert!(rate(by_seed) >= 0.92, "seeds resampled: {}", rate(by_seed));
        assert!(
            rate(by_run) < rate(by_seed) - 0.03,
            "runs {} seeds {}",
            rate(by_run),
            rate(by_seed)
        );
    }

    /// A run that records only its crack paths: radial and transverse
    /// lengths (cm) and the transverse paths' median time (s), if any.
    fn cracked(radial: f64, transverse: f64, t_transverse: Option<f64>) -> Run {
        use crate::cracks::paths::{ClassTotals, PathOptions, ZoneTotals};
        let totals = |length: f64, median_time: Option<f64>| ClassTotals {
            count: usize::from(length > 0.0),
            length,
            median_time,
        };
        Run {
            row: RunRow {
                radius: 20.0,
                energy: 1e8,
                seed: 1,
                total_mass: 1.0,
                ..RunRow::default()
            },
            whole: None,
            frags: vec![],
            crack_paths: Some(PathSummary {
                options: PathOptions::default(),
                class_angle_deg: 30.0,
                radial: totals(radial, Some(1e-3)),
                transverse: totals(transverse, t_transverse),
                oblique: totals(0.0, None),
                dropped_sides: 0,
                zone: ZoneTotals::default(),
            }),
            parameters: Parameters::default(),
            n_beams: 0,
        }
    }

    #[test]
    fn critical_control_is_the_speed_that_carries_e_c() {
        // Plate runs with v = √(2 E_0/m) (m = 500 g, ±1% over seeds): at
        // E_c the normal speed is √(2 E_c/m̄), its interval mapped alike.
        let run = |energy: f64, m: f64| {
            let base = cracked(0.0, 0.0, None);
            Run {
                row: RunRow {
                    energy,
                    ..base.row.clone()
                },
                parameters: Parameters {
                    normal_speed: Some((2.0 * energy / m).sqrt()),
                    ..Parameters::default()
                },
                ..base
            }
        };
        let runs = [run(1e8, 495.0), run(2e8, 505.0), run(4e8, 500.0)];
        let refs: Vec<&Run> = runs.iter().collect();
        let ec = Interval {
            value: 1.5e8,
            lo: Some(1e8),
            hi: None,
        };
        let c = CriticalControl::of(&refs, ec).unwrap();
        assert!(c.name.contains("normal speed"));
        let v = (2.0 * 1.5e8 / 500.0f64).sqrt();
        assert!((c.value.value - v).abs() < 0.005 * v, "{:?}", c.value);
        assert!((c.value.lo.unwrap() - (2.0 * 1e8 / 500.0f64).sqrt()).abs() < 0.01 * v);
        assert_eq!(c.value.hi, None);
        // The projectile has none.
        let plain = [cracked(0.0, 0.0, None)];
        assert!(CriticalControl::of(&plain.iter().collect::<Vec<_>>(), ec).is_none());
    }

    #[test]
    fn crack_point_means_ratio_and_times_over_the_runs_that_have_them() {
        let runs = [
            cracked(10.0, 5.0, Some(2e-3)),
            cracked(12.0, 6.0, Some(4e-3)),
            cracked(14.0, 7.0, None),
            cracked(16.0, 8.0, Some(3e-3)),
        ];
        let mut refs: Vec<&Run> = runs.iter().collect();
        let c = crack_point(&refs, 0).unwrap();
        assert_eq!((c.n_runs, c.other_settings), (4, 0));
        assert!((c.radial_length.mean - 13.0).abs() < 1e-12);
        // Every run has radial = 2 × transverse: so has every resample.
        let r = c.radial_to_transverse.unwrap();
        assert!((r.value - 2.0).abs() < 1e-12);
        assert!((r.lo.unwrap() - 2.0).abs() < 1e-12 && (r.hi.unwrap() - 2.0).abs() < 1e-12);
        // The transverse time over the three runs that have one.
        assert_eq!(c.transverse_time.1, 3);
        assert!((c.transverse_time.0.mean - 3e-3).abs() < 1e-15);
        assert_eq!(c.oblique_time.1, 0);
        // Runs of different ratios give an interval around the ratio of the means.
        let other = cracked(30.0, 5.0, None);
        refs.push(&other);
        let r = crack_point(&refs, 0).unwrap().radial_to_transverse.unwrap();
        assert!(r.lo.unwrap() < r.value && r.value < r.hi.unwrap(), "{r:?}");
        // Resamples without transverse paths count as an infinite ratio:
        // with half the runs lacking them, over 2.5% of resamples are such
        // ((1/2)^4), and the interval's upper end is open.
        let half = [
            cracked(10.0, 5.0, None),
            cracked(12.0, 0.0, None),
            cracked(14.0, 7.0, None),
            cracked(16.0, 0.0, None),
        ];
        let r = crack_point(&half.iter().collect::<Vec<_>>(), 0)
            .unwrap()
            .radial_to_transverse
            .unwrap();
        assert!(r.lo.is_some() && r.hi.is_none(), "{r:?}");
        // Without transverse paths there is no ratio; without crack paths no point.
        let none = [cracked(10.0, 0.0, None)];
        assert!(
            crack_point(&none.iter().collect::<Vec<_>>(), 0)
                .unwrap()
                .radial_to_transverse
                .is_none()
        );
        // A run classified with other settings is left out, and counted.
        let mut zoned = cracked(100.0, 1.0, None);
        zoned.crack_paths.as_mut().unwrap().options.zone_radius = 5.0;
        let mixed = [cracked(10.0, 5.0, None), zoned];
        let c = crack_point(&mixed.iter().collect::<Vec<_>>(), 0).unwrap();
        assert_eq!((c.n_runs, c.other_settings), (1, 1));
        assert!((c.radial_length.mean - 10.0).abs() < 1e-12);
        let old = Run {
            crack_paths: None,
            ..cracked(1.0, 1.0, None)
        };
        assert!(crack_point(&[&old], 0).is_none());
    }

    #[test]
    fn beta_fit_recovers_a_synthetic_power_law() {
        // m_max/m_tot = 0.8 (E − 1.5)^(−0.47) above E_c = 1.5, which is on the
        // search grid (1.6 × 375/400): the fit is exact up to rounding.
        let e: Vec<f64> = (0..12).map(|k| 1.6 + 0.4 * k as f64).collect();
        let m: Vec<f64> = e.iter().map(|x| 0.8 * (x - 1.5f64).powf(-0.47)).collect();
        let line = beta_fit(&e, &m, 1.55).unwrap();
        assert!((line.ec - 1.5).abs() < 1e-12, "E_c {}", line.ec);
        assert!((line.beta - 0.47).abs() < 1e-9, "β {}", line.beta);
        assert!((line.intercept - 0.8f64.ln()).abs() < 1e-9);
        // The line drawn in Fig. 5 goes through the points it fits.
        assert_eq!(line.energies, e);
        for (x, y) in e.iter().zip(&m) {
            let fit = line.at(*x);
            assert!((fit / y - 1.0).abs() < 1e-9, "fit {fit} at {x}, data {y}");
        }
        // Off the grid (E_c = 1.5, e_min = 1.7: grid step 0.004) β is still
        // within 0.01.
        let e: Vec<f64> = (0..12).map(|k| 1.7 + 0.4 * k as f64).collect();
        let m: Vec<f64> = e.iter().map(|x| 0.8 * (x - 1.5f64).powf(-0.47)).collect();
        let line = beta_fit(&e, &m, 1.6).unwrap();
        assert!((line.ec - 1.5).abs() < 0.01, "E_c {}", line.ec);
        assert!((line.beta - 0.47).abs() < 0.01, "β {}", line.beta);
    }

    #[test]
    fn beta_fit_says_when_no_e_c_straightens_the_plot() {
        // A pure power law of E_0 itself is straightest at E_c' → 0: the
        // edge of the search, so β is undetermined.
        let e: Vec<f64> = (0..6).map(|k| 2.0 + 0.5 * k as f64).collect();
        let m: Vec<f64> = e.iter().map(|x| x.powf(-1.3)).collect();
        assert_eq!(beta_fit(&e, &m, 1.9), Err(BetaMiss::AtSearchEdge));
        assert_eq!(
            beta_fit(&e[..2], &m[..2], 1.9),
            Err(BetaMiss::TooFewEnergies)
        );
    }
}
