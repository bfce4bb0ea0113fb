//! `brittle compare REF OTHER...`: do sweeps of the same plan, made with
//! another setting (a time step, a build, an option), give the same results
//! as a reference sweep? Same seed, same lattice, so runs are compared in
//! pairs:
//!
//! * per (radius, energy), Wilcoxon's signed-rank test, paired by seed, of
//!   m_max/m_tot, m_2/m_tot, the number of fragments and E_d/E_0;
//! * per (radius, energy), the two-sample Kolmogorov–Smirnov test of the
//!   pooled fragment masses;
//! * per radius, the same Wilcoxon tests pooled over every energy (all
//!   pairs of the radius), which see a small systematic shift that 20
//!   pairs at one energy cannot;
//! * Holm's correction over every test of one comparison, so that "no test
//!   rejects" holds at a family-wise level α;
//! * per radius, E_c, β and τ with their bootstrap intervals (seeds
//!   resampled, as `analyze`'s default), each side analysed on the paired
//!   runs only (a sweep of 10 seeds against the
//!   reference's same 10), and whether the intervals overlap; the largest
//!   ledger error and the run time.
//!
//! Sweeps over the loading's own control parameter (the plate's or the
//! collision's speed, the explosion's strain rate) are paired by it and the
//! seed ([`pairing_value`]); every sweep compared must then vary the same one.
//!
//! Runs of an oblique plate impact (α ≠ 0) are paired by their normal
//! energy E_0 cos²α ([`pairing_energy`]), and their E_d/E_0 is taken over
//! it: compared with a normal-impact sweep whose energies are the normal
//! ones, the tests check the plate paper's claim that only v cos α
//! matters (its E_c, β, τ stay on its own E_0 axis). Plate sweeps also get
//! `fig_plate_normal_speed.{png,svg,csv}`: damage and fragment counts
//! against v cos α, a series per sweep.
//!
//! It writes `compare.md`, `tests.csv` (one row per test) and
//! `fig_mmax_m2.{png,svg,csv}` (m_max/m_tot and m_2/m_tot against E_0, a
//! panel per radius, a colour per sweep) into the output folder.

use super::figures::write_chart;
use super::stats::{holm, ks_two_sample, wilcoxon_signed_rank};
use super::{Analysis, EcEstimator, Interval, Resampling, Run, analysis_of, read_runs};
use crate::config::Control;
use crate::error::RunError;
use crate::files::write_atomic;
use crate::output::plots::{LineChart, Series, Style, palette, symmetric};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One test of one comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Test {
    /// The sweep compared with the reference.
    pub sweep: String,
    /// Disc radius (cm).
    pub radius: f64,
    /// Projectile energy E_0 (erg): the sweep point's, or for a sweep of
    /// speeds or strain rates the mean over the reference's runs of the
    /// point; empty for a test pooled over the radius's points.
    pub energy: Option<f64>,
    /// What is compared: `m_max_frac`, `m_second_frac`, `n_fragments`,
    /// `cracking_efficiency` (paired) or `fragment_mass` (pooled).
    pub observable: &'static str,
    /// `wilcoxon-paired` or `ks-two-sample`.
    pub test: &'static str,
    /// Pairs with a non-zero difference (Wilcoxon) or fragments in the
    /// smaller sample (KS).
    pub n: usize,
    /// Mean of the observable in the reference and in the other sweep
    /// (for fragment_mass: the mean fragment mass, g).
    pub mean_reference: f64,
    /// See `mean_reference`.
    pub mean_other: f64,
    /// W⁺ (Wilcoxon) or D (KS).
    pub statistic: f64,
    /// Unadjusted two-sided p-value.
    pub p: f64,
    /// Holm-adjusted p-value within the comparison.
    pub p_holm: f64,
    /// Paired tests: the mean paired difference, other − reference (the
    /// observable's unit); NaN for KS.
    pub difference: f64,
    /// Its 90% interval (normal approximation, mean ± 1.645 s/√n over the
    /// pairs): the two one-sided tests of equivalence at 5% each pass when
    /// it lies inside the margin ([`EQUIVALENCE_MARGINS`]).
    pub difference_low: f64,
    /// See `difference_low`.
    pub difference_high: f64,
    /// The smallest shift of the mean this test would see with 80% power at
    /// an unadjusted two-sided 5%: (1.960 + 0.842) s/√n (a t-test's; the
    /// Wilcoxon test's efficiency on normal data is 0.955 of it).
    pub detectable_shift: f64,
    /// What the sweeps vary: `energy`, `impact_speed`, `collision_speed`
    /// or `strain_rate`.
    pub control: &'static str,
    /// The sweep point's value in its unit (erg, cm/s, 1/s; for an
    /// oblique plate's energy sweep, E_0 cos²α); empty when pooled.
    pub control_value: Option<f64>,
}

/// The equivalence margins of the pooled paired differences, fixed before
/// the runs they judge (docs/TIMESTEP.md, section 7): an absolute margin,
/// or (for the number of fragments) a fraction of the reference's mean.
pub const EQUIVALENCE_MARGINS: [(&str, Margin); 4] = [
    ("m_max_frac", Margin::Absolute(0.02)),
    ("m_second_frac", Margin::Absolute(0.02)),
    ("n_fragments", Margin::OfReference(0.02)),
    ("cracking_efficiency", Margin::Absolute(0.005)),
];

/// An equivalence margin: ± this.
#[derive(Clone, Copy, Debug)]
pub enum Margin {
    /// In the observable's own unit.
    Absolute(f64),
    /// As a fraction of the reference's mean.
    OfReference(f64),
}

impl Test {
    /// The equivalence margin of this test's observable (± in its unit), if
    /// it has one.
    pub fn margin(&self) -> Option<f64> {
        let (_, m) = EQUIVALENCE_MARGINS
            .iter()
            .find(|(name, _)| *name == self.observable)?;
        Some(match *m {
            Margin::Absolute(x) => x,
            Margin::OfReference(f) => f * self.mean_reference.abs(),
        })
    }

    /// Whether the 90% interval of the difference lies inside the margin.
    pub fn equivalent(&self) -> Option<bool> {
        let m = self.margin()?;
        self.difference_low
            .is_finite()
            .then(|| self.difference_low > -m && self.difference_high < m)
    }
}

/// A quantity with its interval in both sweeps.
#[derive(Clone, Debug, Serialize)]
pub struct Pair {
    /// Name, e.g. `E_c (erg)`.
    pub name: &'static str,
    /// The reference sweep's.
    pub reference: Option<Interval>,
    /// The other sweep's.
    pub other: Option<Interval>,
}

impl Pair {
    /// Whether both intervals exist and overlap.
    pub fn overlap(&self) -> Option<bool> {
        let (a, b) = (self.reference?, self.other?);
        let (alo, ahi, blo, bhi) = (a.lo?, a.hi?, b.lo?, b.hi?);
        Some(alo <= bhi && blo <= ahi)
    }
}

/// One radius's side-by-side numbers.
#[derive(Clone, Debug, Serialize)]
pub struct RadiusComparison {
    /// Disc radius (cm).
    pub radius: f64,
    /// Runs paired (same energy and seed in both).
    pub pairs: usize,
    /// E_c, β, τ_MLE.
    pub quantities: Vec<Pair>,
    /// Largest |ledger error|/E_0 of the reference and the other sweep.
    pub max_ledger_error: (f64, f64),
    /// Σ wall_seconds of the paired runs (s), reference and other.
    pub wall_seconds: (f64, f64),
}

/// One sweep against the reference.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The reference sweep folder.
    pub reference: String,
    /// The other sweep folder.
    pub other: String,
    /// The family-wise level.
    pub alpha: f64,
    /// Every test, by radius, energy, observable.
    pub tests: Vec<Test>,
    /// Tests whose Holm-adjusted p ≤ α.
    pub rejected: usize,
    /// Per radius.
    pub radii: Vec<RadiusComparison>,
    /// Whether either side has oblique plate impacts (paired by E_0 cos²α).
    pub oblique: bool,
    /// What the sweeps vary.
    pub control: Control,
}

/// Compare each of `others` with `reference` at family-wise level `alpha`,
/// and write the report into `out` (created; files replaced atomically).
/// The sweep folders are only read.
pub fn compare(
    reference: &Path,
    others: &[PathBuf],
    out: &Path,
    alpha: f64,
) -> Result<Vec<Comparison>, RunError> {
    let ec_from = EcEstimator::Parabola;
    let ref_runs = read_runs(reference)?;
    let mut sweeps = vec![(reference.to_path_buf(), ref_runs)];
    for o in others {
        sweeps.push((o.clone(), read_runs(o)?));
    }
    // Runs are paired by their sweep point and seed: every sweep must vary
    // the same thing (energies, or one loading's speed or strain rate).
    let control = sweeps[0]
        .1
        .first()
        .map_or(Control::Energy, |r| r.row.control);
    for (dir, runs) in &sweeps {
        if let Some(r) = runs.iter().find(|r| r.row.control != control) {
            return Err(RunError::Usage(crate::config::ConfigError {
                key: "SWEEP".into(),
                value: dir.display().to_string(),
                allowed: format!(
                    "sweeps that vary the same thing: runs are paired by their sweep point and \
                     seed, {} varies {} and {} was given {} = {}",
                    sweeps[0].0.display(),
                    control.key(),
                    r.row.dir,
                    r.row.control.key(),
                    r.row.control_value
                ),
            }));
        }
    }
    let key = |r: &Run| {
        (
            r.row.radius.to_bits(),
            pairing_value(r).to_bits(),
            r.row.seed,
        )
    };
    let (r_dir, r_runs) = &sweeps[0];
    let comparisons = sweeps[1..]
        .iter()
        .map(|(dir, runs)| {
            // E_c, β and τ of the paired runs only, on both sides: a sweep
            // with fewer seeds is set against the same seeds of the reference.
            let theirs: std::collections::BTreeSet<_> = runs.iter().map(key).collect();
            let ours: std::collections::BTreeSet<_> = r_runs.iter().map(key).collect();
            let mine: Vec<Run> = r_runs
                .iter()
                .filter(|r| theirs.contains(&key(r)))
                .cloned()
                .collect();
            let other: Vec<Run> = runs
                .iter()
                .filter(|r| ours.contains(&key(r)))
                .cloned()
                .collect();
            let r_analysis = analysis_of(r_dir, &mine, ec_from, Resampling::Seeds)?;
            let o_analysis = analysis_of(dir, &other, ec_from, Resampling::Seeds)?;
            Ok(compare_two(
                r_dir,
                &mine,
                &r_analysis,
                dir,
                &other,
                &o_analysis,
                alpha,
            ))
        })
        .collect::<Result<Vec<Comparison>, RunError>>()?;
    let io = |source| RunError::Io {
        path: out.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(out).map_err(io)?;
    write_atomic(&out.join("compare.md"), report(&comparisons).as_bytes()).map_err(io)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    for c in &comparisons {
        for t in &c.tests {
            w.serialize(t).map_err(|e| io(std::io::Error::other(e)))?;
        }
    }
    let csv = w.into_inner().map_err(|e| io(e.into_error()))?;
    write_atomic(&out.join("tests.csv"), &csv).map_err(io)?;
    let all: Vec<(&Path, &[Run])> = sweeps.iter().map(|(d, r)| (d.as_path(), &r[..])).collect();
    write_figure(out, &all).map_err(io)?;
    if all
        .iter()
        .all(|(_, runs)| runs.iter().all(|r| r.parameters.normal_speed.is_some()))
    {
        write_plate_figure(out, &all).map_err(io)?;
    }
    Ok(comparisons)
}

/// The energy a run is paired by: E_0, or for an oblique plate impact its
/// normal part E_0 cos²α; on both sides rounded to 5 significant digits,
/// so that a sweep at α whose energies are E/cos²α (written to 6 digits)
/// pairs with the normal sweep's E seed by seed. The plate paper's claim
/// is that only the normal velocity matters; so compared, a sweep at α
/// tests it.
pub fn pairing_energy(r: &Run) -> f64 {
    let e = match r.parameters.impact_angle_deg {
        Some(a) if a != 0.0 => {
            let c = libm::cos(a.to_radians());
            r.row.energy * c * c
        }
        _ => r.row.energy,
    };
    format!("{e:.4e}")
        .parse()
        .expect("a formatted float parses")
}

/// The value a run is paired by: in a sweep of energies its
/// [`pairing_energy`]; in a sweep of a loading's speed or strain rate that
/// value (the same for every seed, while E_0 follows each seed's m_tot).
pub fn pairing_value(r: &Run) -> f64 {
    if r.row.control.is_energy() {
        pairing_energy(r)
    } else {
        r.row.control_value
    }
}

/// The runs of `runs` by (radius, sweep point) bits, then seed.
type Grid<'a> = BTreeMap<(u64, u64), BTreeMap<u64, &'a Run>>;

fn grid(runs: &[Run]) -> Grid<'_> {
    let mut g: Grid = BTreeMap::new();
    for r in runs {
        g.entry((r.row.radius.to_bits(), pairing_value(r).to_bits()))
            .or_default()
            .insert(r.row.seed, r);
    }
    g
}

/// A paired observable: its name and its value in a run.
type Observable = (&'static str, fn(&Run) -> f64);

/// The paired observables.
const PAIRED: [Observable; 4] = [
    ("m_max_frac", Run::m1_frac),
    ("m_second_frac", Run::m2_frac),
    ("n_fragments", |r| r.row.n_fragments as f64),
    // E_d over the energy runs are paired by: for an oblique plate impact
    // its normal part, the only part the plate can turn into cracks.
    ("cracking_efficiency", |r| {
        r.row.cracking_energy / pairing_energy(r)
    }),
];

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

/// E_0 (erg) of a sweep point's `pairs`: the point itself in a sweep of
/// energies, else the mean over the reference's runs.
fn point_energy(control: Control, value: f64, pairs: &[(&Run, &Run)]) -> f64 {
    match control {
        Control::Energy => value,
        _ => mean(&pairs.iter().map(|p| p.0.row.energy).collect::<Vec<_>>()),
    }
}

/// The Wilcoxon tests of [`PAIRED`] on `pairs` (reference, other), at the
/// sweep point `point` (its value; `None` pooled) of a sweep of `control`.
fn paired_tests(
    o_dir: &Path,
    radius: f64,
    (control, point): (Control, Option<f64>),
    pairs: &[(&Run, &Run)],
) -> Vec<Test> {
    let energy = point.map(|v| point_energy(control, v, pairs));
    PAIRED
        .iter()
        .map(|&(name, f)| {
            let a: Vec<f64> = pairs.iter().map(|p| f(p.0)).collect();
            let b: Vec<f64> = pairs.iter().map(|p| f(p.1)).collect();
            let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| y - x).collect();
            let (w, p, n) = wilcoxon_signed_rank(&d);
            let difference = mean(&d);
            let se = if d.len() > 1 {
                let var =
                    d.iter().map(|x| (x - difference).powi(2)).sum::<f64>() / (d.len() - 1) as f64;
                (var / d.len() as f64).sqrt()
            } else {
                f64::NAN
            };
            Test {
                difference,
                difference_low: difference - 1.645 * se,
                difference_high: difference + 1.645 * se,
                detectable_shift: (1.960 + 0.842) * se,
                sweep: o_dir.display().to_string(),
                radius,
                energy,
                observable: name,
                test: "wilcoxon-paired",
                n,
                mean_reference: mean(&a),
                mean_other: mean(&b),
                statistic: w,
                p,
                p_holm: f64::NAN,
                control: control.key(),
                control_value: point,
            }
        })
        .collect()
}

/// The two-sample KS test of the fragment masses of `pairs` (reference,
/// other), pooled over their runs, at one sweep point.
fn ks_test(
    o_dir: &Path,
    radius: f64,
    (control, value): (Control, f64),
    pairs: &[(&Run, &Run)],
) -> Test {
    let masses = |side: usize| -> Vec<f64> {
        pairs
            .iter()
            .flat_map(|p| {
                if side == 0 { p.0 } else { p.1 }
                    .frags
                    .iter()
                    .map(|f| f.mass)
            })
            .collect()
    };
    let (a, b) = (masses(0), masses(1));
    let (d, p) = ks_two_sample(&a, &b);
    Test {
        sweep: o_dir.display().to_string(),
        radius,
        energy: Some(point_energy(control, value, pairs)),
        control: control.key(),
        control_value: Some(value),
        observable: "fragment_mass",
        test: "ks-two-sample",
        n: a.len().min(b.len()),
        mean_reference: mean(&a),
        mean_other: mean(&b),
        statistic: d,
        p,
        p_holm: f64::NAN,
        difference: f64::NAN,
        difference_low: f64::NAN,
        difference_high: f64::NAN,
        detectable_shift: f64::NAN,
    }
}

/// Per radius: the pairs, the wall times, E_c, β and τ of both sweeps side
/// by side, and their largest ledger errors. `per_radius` maps a radius's
/// bits to (pairs, reference wall seconds, other wall seconds).
fn radius_comparisons(
    per_radius: &BTreeMap<u64, (usize, f64, f64)>,
    r_analysis: &Analysis,
    o_analysis: &Analysis,
) -> Vec<RadiusComparison> {
    per_radius
        .iter()
        .map(|(&bits, &(pairs, r_wall, o_wall))| {
            let radius = f64::from_bits(bits);
            let find = |a: &Analysis| a.radii.iter().find(|x| x.radius == radius).cloned();
            let (ra, oa) = (find(r_analysis), find(o_analysis));
            let q = |name, f: fn(&super::RadiusResult) -> Option<Interval>| Pair {
                name,
                reference: ra.as_ref().and_then(f),
                other: oa.as_ref().and_then(f),
            };
            RadiusComparison {
                radius,
                pairs,
                quantities: vec![
                    q("E_c, peak of m_2 (erg)", |r| r.ec),
                    q("E_c, peak of M2/M1 (erg)", |r| r.ec_mbar.parabola),
                    q("β", |r| r.beta),
                    q("τ (maximum likelihood)", |r| r.tau_mle),
                ],
                max_ledger_error: (
                    ra.map_or(f64::NAN, |r| r.max_ledger_error),
                    oa.map_or(f64::NAN, |r| r.max_ledger_error),
                ),
                wall_seconds: (r_wall, o_wall),
            }
        })
        .collect()
}

fn compare_two(
    r_dir: &Path,
    r_runs: &[Run],
    r_analysis: &Analysis,
    o_dir: &Path,
    o_runs: &[Run],
    o_analysis: &Analysis,
    alpha: f64,
) -> Comparison {
    // What the sweeps vary: [`compare`] has checked every run varies it.
    let control = r_runs.first().map_or(Control::Energy, |r| r.row.control);
    let (rg, og) = (grid(r_runs), grid(o_runs));
    let mut tests = Vec::new();
    let mut per_radius: BTreeMap<u64, (usize, f64, f64)> = BTreeMap::new();
    for (key, r_seeds) in &rg {
        let Some(o_seeds) = og.get(key) else {
            continue;
        };
        let pairs: Vec<(&Run, &Run)> = r_seeds
            .iter()
            .filter_map(|(s, r)| o_seeds.get(s).map(|o| (*r, *o)))
            .collect();
        if pairs.is_empty() {
            continue;
        }
        let (radius, value) = (f64::from_bits(key.0), f64::from_bits(key.1));
        let e = per_radius.entry(key.0).or_default();
        e.0 += pairs.len();
        e.1 += pairs.iter().map(|p| p.0.row.wall_seconds).sum::<f64>();
        e.2 += pairs.iter().map(|p| p.1.row.wall_seconds).sum::<f64>();
        tests.extend(paired_tests(o_dir, radius, (control, Some(value)), &pairs));
        tests.push(ks_test(o_dir, radius, (control, value), &pairs));
    }
    // Pooled over the energies of each radius.
    for &bits in per_radius.keys() {
        let pairs: Vec<(&Run, &Run)> = rg
            .iter()
            .filter(|(k, _)| k.0 == bits)
            .filter_map(|(k, r_seeds)| og.get(k).map(|o| (r_seeds, o)))
            .flat_map(|(r_seeds, o_seeds)| {
                r_seeds
                    .iter()
                    .filter_map(|(s, r)| o_seeds.get(s).map(|o| (*r, *o)))
            })
            .collect();
        tests.extend(paired_tests(
            o_dir,
            f64::from_bits(bits),
            (control, None),
            &pairs,
        ));
    }
    let adjusted = holm(&tests.iter().map(|t| t.p).collect::<Vec<_>>());
    for (t, a) in tests.iter_mut().zip(adjusted) {
        t.p_holm = a;
    }
    let rejected = tests.iter().filter(|t| t.p_holm <= alpha).count();
    let radii = radius_comparisons(&per_radius, r_analysis, o_analysis);
    let oblique = r_runs
        .iter()
        .chain(o_runs)
        .any(|r| r.parameters.impact_angle_deg.is_some_and(|a| a != 0.0));
    Comparison {
        reference: r_dir.display().to_string(),
        other: o_dir.display().to_string(),
        alpha,
        tests,
        rejected,
        radii,
        oblique,
        control,
    }
}

fn interval(i: &Option<Interval>) -> String {
    match i {
        None => "–".into(),
        Some(i) => match (i.lo, i.hi) {
            (Some(lo), Some(hi)) => format!("{:.3e} [{lo:.3e}, {hi:.3e}]", i.value),
            _ => format!("{:.3e}", i.value),
        },
    }
}

/// `compare.md`.
fn report(comparisons: &[Comparison]) -> String {
    let mut s = String::from("# brittle compare\n\n");
    for c in comparisons {
        let _ = writeln!(s, "## `{}` against `{}`\n", c.other, c.reference);
        let _ = writeln!(
            s,
            "{} tests (Wilcoxon signed-rank paired by seed for m_max/m_tot, m_2/m_tot, \
             the number of fragments and E_d/E_0, per energy and pooled over the \
             energies (`all`); two-sample KS of the pooled fragment masses per energy), \
             Holm-corrected: **{} reject at a family-wise \
             {}**. Smallest adjusted p: {:.3}.\n",
            c.tests.len(),
            c.rejected,
            c.alpha,
            c.tests.iter().map(|t| t.p_holm).fold(1.0, f64::min)
        );
        if c.oblique {
            let _ = writeln!(
                s,
                "Oblique plate impacts are paired by their normal energy E_0 cos²α, \
                 and E_d/E_0 is over it; E_c below stays on each sweep's own E_0 \
                 (multiply an oblique sweep's by cos²α to set it beside the normal one's).\n"
            );
        }
        for r in &c.radii {
            let _ = writeln!(s, "### R = {} cm ({} pairs)\n", r.radius, r.pairs);
            let _ = writeln!(
                s,
                "| quantity | reference | other | intervals overlap |\n|---|---|---|---|"
            );
            for q in &r.quantities {
                let overlap = match q.overlap() {
                    Some(true) => "yes",
                    Some(false) => "**no**",
                    None => "–",
                };
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {overlap} |",
                    q.name,
                    interval(&q.reference),
                    interval(&q.other)
                );
            }
            let _ = writeln!(
                s,
                "| max \\|ledger error\\|/E_0 | {:.2e} | {:.2e} | |",
                r.max_ledger_error.0, r.max_ledger_error.1
            );
            let _ = writeln!(
                s,
                "| Σ wall time of the pairs (h) | {:.2} | {:.2} | ratio {:.2} |\n",
                r.wall_seconds.0 / 3600.0,
                r.wall_seconds.1 / 3600.0,
                r.wall_seconds.0 / r.wall_seconds.1
            );
            equivalence_table(&mut s, c, r.radius);
            let point = match c.control {
                Control::Energy => "E_0 (erg)".to_string(),
                other => format!("{} ({})", other.key(), other.unit()),
            };
            let _ = writeln!(
                s,
                "| {point} | observable | mean ref. | mean other | n | p | p (Holm) |\n|---|---|---|---|---|---|---|"
            );
            for t in c.tests.iter().filter(|t| t.radius == r.radius) {
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.4} | {:.4} | {} | {:.3} | {}{:.3}{} |",
                    t.control_value
                        .map_or("all".to_string(), |e| format!("{e:e}")),
                    t.observable,
                    t.mean_reference,
                    t.mean_other,
                    t.n,
                    t.p,
                    if t.p_holm <= c.alpha { "**" } else { "" },
                    t.p_holm,
                    if t.p_holm <= c.alpha { "**" } else { "" },
                );
            }
            s.push('\n');
        }
    }
    s.push_str(
        "![m_max/m_tot and m_2/m_tot against E_0](fig_mmax_m2.png)\n\n\
         Mean ± standard error over seeds; numbers in `fig_mmax_m2.csv`, every test in `tests.csv`.\n",
    );
    s
}

/// The pooled paired differences of radius `radius` against their
/// equivalence margins (two one-sided tests at 5%: the 90% interval inside
/// ± the margin), with the smallest shift each pooled test could see.
fn equivalence_table(s: &mut String, c: &Comparison, radius: f64) {
    let _ = writeln!(
        s,
        "Equivalence, pooled over the energies (other − reference; 90% interval; \
         margins fixed in advance, docs/TIMESTEP.md §7):\n\n\
         | observable | difference | 90% interval | margin | equivalent | detectable shift (80% power) |\n\
         |---|---|---|---|---|---|"
    );
    for t in c
        .tests
        .iter()
        .filter(|t| t.radius == radius && t.energy.is_none())
    {
        let (Some(m), Some(eq)) = (t.margin(), t.equivalent()) else {
            continue;
        };
        let _ = writeln!(
            s,
            "| {} | {:+.4} | [{:+.4}, {:+.4}] | ±{:.4} | {} | {:.4} |",
            t.observable,
            t.difference,
            t.difference_low,
            t.difference_high,
            m,
            if eq { "yes" } else { "**no**" },
            t.detectable_shift
        );
    }
    s.push('\n');
}

/// m_max/m_tot and m_2/m_tot against E_0, a panel per radius, a colour per
/// sweep (solid m_max, dots m_2).
fn write_figure(out: &Path, sweeps: &[(&Path, &[Run])]) -> std::io::Result<()> {
    let mut radii: Vec<f64> = sweeps
        .iter()
        .flat_map(|(_, runs)| runs.iter().map(|r| r.row.radius))
        .collect();
    radii.sort_by(f64::total_cmp);
    radii.dedup();
    let oblique = sweeps.iter().any(|(_, runs)| {
        runs.iter()
            .any(|r| r.parameters.impact_angle_deg.is_some_and(|a| a != 0.0))
    });
    let control = sweeps
        .iter()
        .find_map(|(_, runs)| runs.first())
        .map_or(Control::Energy, |r| r.row.control);
    let mut rows = Vec::new();
    let mut panels = Vec::new();
    for &radius in &radii {
        let mut series = Vec::new();
        for (k, (dir, runs)) in sweeps.iter().enumerate() {
            let g = grid(runs);
            let label = dir.file_name().map_or_else(
                || dir.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            let mut m1 = Vec::new();
            let mut m2 = Vec::new();
            let (mut e1, mut e2) = (Vec::new(), Vec::new());
            for ((rb, eb), seeds) in &g {
                if f64::from_bits(*rb) != radius {
                    continue;
                }
                let energy = f64::from_bits(*eb);
                let a: Vec<f64> = seeds.values().map(|r| r.m1_frac()).collect();
                let b: Vec<f64> = seeds.values().map(|r| r.m2_frac()).collect();
                let (ma, sa) = super::stats::mean_stderr(&a);
                let (mb, sb) = super::stats::mean_stderr(&b);
                m1.push((energy, ma));
                e1.push(sa);
                m2.push((energy, mb));
                e2.push(sb);
                rows.push(vec![
                    k as f64,
                    radius,
                    energy,
                    ma,
                    sa,
                    mb,
                    sb,
                    a.len() as f64,
                ]);
            }
            series.push(Series {
                label: format!("{label}: m_max/m_tot"),
                color: palette(k),
                style: Style::LinePoints,
                points: m1,
                y_err: symmetric(e1),
            });
            series.push(Series {
                label: format!("{label}: m_2/m_tot"),
                color: palette(k),
                style: Style::Points,
                points: m2,
                y_err: symmetric(e2),
            });
        }
        panels.push(LineChart {
            title: format!("R = {radius} cm"),
            x_label: match control {
                Control::Energy if oblique => "E_0 (erg; oblique plate impacts: E_0 cos²α)".into(),
                Control::Energy => "E_0 (erg)".into(),
                other => format!("{} ({})", other.key(), other.unit()),
            },
            y_label: "fragment mass / m_tot".into(),
            series,
            log_x: true,
            log_y: false,
        });
    }
    write_chart(
        out,
        "fig_mmax_m2",
        &panels,
        panels.len().min(2),
        &[
            "sweep",
            "radius",
            // The sweep point: E_0 (erg), or the speed or strain rate varied.
            control.key(),
            "m_max_frac",
            "m_max_frac_stderr",
            "m_second_frac",
            "m_second_frac_stderr",
            "n_runs",
        ],
        &rows,
    )
}

/// Plate sweeps: the damage (broken beams / beams at t = 0) and the number
/// of fragments against the normal speed v cos α, a series per sweep
/// (`fig_plate_normal_speed.{png,svg,csv}`), means with their standard
/// errors over seeds; the plate paper says only v cos α matters.
fn write_plate_figure(out: &Path, sweeps: &[(&Path, &[Run])]) -> std::io::Result<()> {
    let (mut damage, mut counts, mut rows) = (Vec::new(), Vec::new(), Vec::new());
    for (k, (dir, runs)) in sweeps.iter().enumerate() {
        let angle = runs
            .first()
            .and_then(|r| r.parameters.impact_angle_deg)
            .unwrap_or(0.0);
        let label = format!(
            "{} (α = {angle}°)",
            dir.file_name().map_or_else(
                || dir.display().to_string(),
                |n| n.to_string_lossy().into_owned()
            )
        );
        let (mut d, mut de, mut c, mut ce) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for ((radius, _), seeds) in grid(runs) {
            let speed: Vec<f64> = seeds
                .values()
                .map(|r| r.parameters.normal_speed.unwrap_or(f64::NAN))
                .collect();
            let dmg: Vec<f64> = seeds
                .values()
                .map(|r| r.row.n_broken as f64 / r.n_beams.max(1) as f64)
                .collect();
            let n: Vec<f64> = seeds.values().map(|r| r.row.n_fragments as f64).collect();
            let (v, _) = super::stats::mean_stderr(&speed);
            let ((md, sd), (mn, sn)) = (
                super::stats::mean_stderr(&dmg),
                super::stats::mean_stderr(&n),
            );
            d.push((v, md));
            de.push(sd);
            c.push((v, mn));
            ce.push(sn);
            rows.push(vec![
                k as f64,
                f64::from_bits(radius),
                angle,
                v,
                md,
                sd,
                mn,
                sn,
                dmg.len() as f64,
            ]);
        }
        let series = |points, se: Vec<f64>| Series {
            label: label.clone(),
            color: palette(k),
            style: Style::LinePoints,
            points,
            y_err: symmetric(se),
        };
        damage.push(series(d, de));
        counts.push(series(c, ce));
    }
    let panel = |y_label: &str, series, log_y| LineChart {
        title: String::new(),
        x_label: "normal speed v cos α (cm/s)".into(),
        y_label: y_label.into(),
        series,
        log_x: true,
        log_y,
    };
    let panels = [
        panel("damage: broken / initial beams", damage, false),
        panel("fragments", counts, true),
    ];
    write_chart(
        out,
        "fig_plate_normal_speed",
        &panels,
        2,
        &[
            "sweep",
            "radius",
            "impact_angle_deg",
            "normal_speed",
            "damage",
            "damage_stderr",
            "n_fragments",
            "n_fragments_stderr",
            "n_runs",
        ],
        &rows,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Frag;
    use crate::study::RunRow;

    /// A synthetic run: m_max/m_tot = `m1`, one fragment per 10 g of the rest.
    fn run(energy: f64, seed: u64, m1: f64) -> Run {
        let total = 1000.0;
        let frags: Vec<Frag> = (0..((1.0 - m1) * 100.0) as usize)
            .map(|k| Frag {
                mass: 5.0 + (k as f64 * 0.37 + seed as f64).fract() * 10.0,
                vx: 0.0,
                vy: 0.0,
                energy: 0.0,
                disc: None,
            })
            .collect();
        Run {
            row: RunRow {
                radius: 20.0,
                energy,
                seed,
                total_mass: total,
                n_fragments: frags.len() + 1,
                m_max: m1 * total,
                m_second: 0.1 * total * (1.0 - m1),
                cracking_energy: 0.3 * energy,
                duration: 0.01,
                projectile_mass: 10.0,
                time_step: 1e-7,
                wall_seconds: 1.0,
                status: "finished".into(),
                ..RunRow::default()
            },
            whole: None,
            frags,
            crack_paths: None,
            parameters: Default::default(),
            n_beams: 100,
        }
    }

    fn runs(shift: f64) -> Vec<Run> {
        let mut v = Vec::new();
        for (k, e) in [1e8, 2e8, 4e8].into_iter().enumerate() {
            for seed in 1..=20 {
                // Seed-to-seed scatter larger than the shift, the same in both.
                let scatter = ((seed * 7919) % 101) as f64 / 101.0 * 0.2;
                v.push(run(
                    e,
                    seed,
                    0.5 + 0.1 * k as f64 + scatter + shift * seed as f64 / 20.0,
                ));
            }
        }
        v
    }

    /// A sweep of the plate's speed: runs of one speed have E_0 differing
    /// seed by seed (their m_tot), and still pair by the speed.
    #[test]
    fn sweeps_of_a_speed_pair_by_the_speed() {
        let speeds = |shift: f64| -> Vec<Run> {
            runs(shift)
                .into_iter()
                .map(|mut r| {
                    r.row.control = Control::ImpactSpeed;
                    r.row.control_value = (r.row.energy / 1e4).sqrt();
                    r.row.energy *= 1.0 + 1e-3 * r.row.seed as f64;
                    r
                })
                .collect()
        };
        let (a, b) = (speeds(0.0), speeds(0.0));
        // Every run of a point in one cell: the energies differ, the speed not.
        assert_eq!(grid(&a).len(), 3);
        let c = compare_two(
            Path::new("a"),
            &a,
            &empty(),
            Path::new("b"),
            &b,
            &empty(),
            0.05,
        );
        assert_eq!(c.tests.len(), 19);
        assert_eq!(c.rejected, 0);
        let t = c.tests.iter().find(|t| t.control_value.is_some()).unwrap();
        assert_eq!(t.control, "impact_speed");
        // E_0 is the mean over the point's reference runs.
        let v = t.control_value.unwrap();
        let at: Vec<f64> = a
            .iter()
            .filter(|r| r.row.control_value == v)
            .map(|r| r.row.energy)
            .collect();
        assert!((t.energy.unwrap() - mean(&at)).abs() < 1e-9 * t.energy.unwrap());
        assert!(report(&[c]).contains("| impact_speed (cm/s) |"));
    }

    #[test]
    fn paired_tests_see_a_shift_that_scatter_hides_and_nothing_in_a_copy() {
        let a = runs(0.0);
        let same = compare_two(
            Path::new("a"),
            &a,
            &empty(),
            Path::new("b"),
            &runs(0.0),
            &empty(),
            0.05,
        );
        // 3 energies × (4 Wilcoxon + 1 KS) + 4 pooled.
        assert_eq!(same.tests.len(), 19);
        assert_eq!(same.rejected, 0);
        assert!(same.tests.iter().all(|t| t.p == 1.0 && t.p_holm == 1.0));
        // m_max/m_tot raised by 0.0025–0.05 (a tenth of the scatter on
        // average) in every run: every pair's sign is +, so the paired tests
        // reject (p = 2/2²⁰ per energy) while the means barely differ.
        let shifted = compare_two(
            Path::new("a"),
            &a,
            &empty(),
            Path::new("b"),
            &runs(0.05),
            &empty(),
            0.05,
        );
        let rejected: Vec<&Test> = shifted.tests.iter().filter(|t| t.p_holm <= 0.05).collect();
        assert!(
            rejected
                .iter()
                .any(|t| t.observable == "m_max_frac" && t.energy.is_none())
        );
        assert!(
            rejected
                .iter()
                .filter(|t| t.observable == "m_max_frac")
                .count()
                == 4
        );
        let first = &shifted.tests[0];
        assert!((first.p - 2.0 / 1048576.0).abs() < 1e-15, "{}", first.p);
        // Equivalence: a copy is equivalent in every pooled observable; the
        // shift (pooled differences 0.05 s/20 for s = 1…20 at three
        // energies: mean 0.02625, s = 0.01479, 90% half-width 1.645 s/√60
        // = 0.00314) lies beyond m_max's margin of 0.02.
        let pooled = |c: &Comparison, name: &str| {
            c.tests
                .iter()
                .find(|t| t.energy.is_none() && t.observable == name)
                .cloned()
                .unwrap()
        };
        for (name, _) in EQUIVALENCE_MARGINS {
            let t = pooled(&same, name);
            assert_eq!((t.difference, t.equivalent()), (0.0, Some(true)), "{name}");
        }
        let m = pooled(&shifted, "m_max_frac");
        let d: Vec<f64> = (0..3)
            .flat_map(|_| (1..=20).map(|s| 0.05 * s as f64 / 20.0))
            .collect();
        let mean = d.iter().sum::<f64>() / 60.0;
        let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 59.0).sqrt();
        assert!((m.difference - mean).abs() < 1e-12, "{}", m.difference);
        assert!((m.difference_high - m.difference - 1.645 * sd / 60f64.sqrt()).abs() < 1e-9);
        assert!((m.detectable_shift - 2.802 * sd / 60f64.sqrt()).abs() < 1e-9);
        assert_eq!(m.equivalent(), Some(false));
        assert_eq!(
            pooled(&shifted, "cracking_efficiency").equivalent(),
            Some(true)
        );
        assert!(
            !rejected
                .iter()
                .any(|t| t.observable == "cracking_efficiency")
        );
    }

    #[test]
    fn an_oblique_plate_sweep_pairs_by_its_normal_energy() {
        // A sweep at α = 30° whose energies are E/cos²α (written to 6
        // digits, as a plan would) pairs run by run with the normal sweep's
        // E: same observables, nothing rejects, every energy tested.
        let plate = |angle: f64, r: Run| {
            let c = angle.to_radians().cos();
            // Energies like 7.7e7, whose E/cos²α does not come back to E
            // exactly once written to 6 digits.
            let e = 0.77 * r.row.energy;
            Run {
                row: RunRow {
                    energy: format!("{:.5e}", e / (c * c)).parse().unwrap(),
                    cracking_energy: 0.77 * r.row.cracking_energy,
                    ..r.row
                },
                parameters: crate::loading::Parameters {
                    impact_angle_deg: Some(angle),
                    normal_speed: Some((e / 500.0).sqrt()),
                    ..Default::default()
                },
                ..r
            }
        };
        let normal: Vec<Run> = runs(0.0).into_iter().map(|r| plate(0.0, r)).collect();
        let oblique: Vec<Run> = runs(0.0).into_iter().map(|r| plate(30.0, r)).collect();
        assert!(oblique.iter().all(|r| r.row.energy * 0.75 != 7.7e7));
        let c = compare_two(
            Path::new("a0"),
            &normal,
            &empty(),
            Path::new("a30"),
            &oblique,
            &empty(),
            0.05,
        );
        assert_eq!(c.tests.len(), 19);
        assert_eq!(c.rejected, 0);
        let energies: Vec<f64> = c.tests.iter().filter_map(|t| t.energy).collect();
        assert!(
            energies.contains(&7.7e7) && energies.contains(&3.08e8),
            "{energies:?}"
        );
        // And the figure of damage and fragments against v cos α.
        let dir = tempfile::tempdir().unwrap();
        write_plate_figure(
            dir.path(),
            &[(Path::new("a0"), &normal), (Path::new("a30"), &oblique)],
        )
        .unwrap();
        let csv = std::fs::read_to_string(dir.path().join("fig_plate_normal_speed.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 2 * 3, "{csv}");
        assert!(dir.path().join("fig_plate_normal_speed.png").is_file());
    }

    fn empty() -> Analysis {
        Analysis {
            observed_at: None,
            only_radii: None,
            version: String::new(),
            n_runs: 0,
            n_planned: None,
            n_failed: 0,
            located: false,
            arithmetic: vec![],
            ec_estimator: EcEstimator::Parabola,
            resampling: Resampling::Seeds,
            radii: vec![],
            finite_size: None,
        }
    }
}
