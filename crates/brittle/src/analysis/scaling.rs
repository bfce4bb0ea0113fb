//! Finite-size scaling of the damage–fragmentation transition, for a sweep
//! of three or more radii on one grid of specific energy e = E_0/m_tot.
//!
//! At each radius R, the curves y_R(e) of m_2/m_tot and of M2/M1 have a
//! peak; its position e_c(R), height h(R) and full width at half maximum
//! w(R) are measured ([`peak_shape`]), and power laws h ∝ R^{s_h} and
//! w ∝ R^{s_w} fitted in log–log (the γ/ν-like and −1/ν-like exponents of
//! a continuous transition). The data collapse finds a, b and e_c^∞ that
//! make the curves y_R(e) R^a against (e − e_c^∞) R^b one curve
//! ([`observable_scaling`]), by minimising their spread ([`spread`]).
//!
//! The size is the linear size L = R/a in cells ([`SizeCurve::size`]), and
//! the analysis feeds M2/M1 in units of a cell's mass ρ h a²
//! (`RadiusResult::cell_mass`): the standard variables, in which the
//! exponents are those of grams and R (constant factors), so R below reads
//! as L.
//!
//! Every interval is a bootstrap: at each radius the runs are drawn as
//! [`Resampling`] says (seeds with all their runs, or each energy's runs
//! apart), and every quantity (shapes, both power laws, the collapse) is
//! measured again on the same replicate, so the intervals of exponents
//! carry the scatter of all radii at once.

use super::Interval;
use super::stats::{self, Resampling, linear_fit, mean_stderr, peak_point};
use crate::rng::{Purpose, Stream};
use rayon::prelude::*;
use serde::Serialize;

/// The fewest radii for which finite-size scaling is analysed.
pub const MIN_RADII: usize = 3;

/// The points of a curve that enter the collapse: the contiguous stretch
/// around its grid maximum where its mean is at least this fraction of the
/// maximum. Far below the peak (damage: m_2 → 0 at every size) and far above
/// it (shattering) the curves carry no information on the transition and
/// would only dilute the spread; this level keeps the peak and its flanks
/// down to a quarter of its height.
pub const COLLAPSE_LEVEL: f64 = 0.25;

/// Where the collapse searches: a in [−`A_MAX`, `A_MAX`], b in
/// [`B_MIN`, `B_MAX`], e_c^∞ over the specific energies of the collapsed
/// points. An optimum at an edge is reported as such ([`Collapse::at_search_edge`]).
pub const A_MAX: f64 = 3.0;
/// See [`A_MAX`].
pub const B_MIN: f64 = -1.0;
/// See [`A_MAX`].
pub const B_MAX: f64 = 3.0;

/// Grid points per parameter of the collapse's first search ([`best_collapse`]).
const GRID: usize = 13;

/// Nelder–Mead's steps before it gives up, and its tolerance on the spread.
const NM_STEPS: usize = 500;
const NM_TOL: f64 = 1e-9;

/// One observable against specific energy at one radius.
#[derive(Clone, Debug, PartialEq)]
pub struct SizeCurve {
    /// R (cm): which disc.
    pub radius: f64,
    /// L = R/a (1), the disc's linear size in cells: the size every power
    /// law, collapse and shift below is taken in.
    pub size: f64,
    /// Specific energies e = E_0/m̄_tot (erg/g), ascending.
    pub e: Vec<f64>,
    /// The runs' values at each energy (one per seed).
    pub samples: Vec<Vec<f64>>,
    /// The seed of each of those runs, in their order (a bootstrap over
    /// seeds draws a seed's runs at every energy together).
    pub seeds: Vec<Vec<u64>>,
}

impl SizeCurve {
    /// The mean and standard error at each energy.
    pub fn means(&self) -> (Vec<f64>, Vec<f64>) {
        self.samples.iter().map(|s| mean_stderr(s)).unzip()
    }

    /// A bootstrap replicate, its runs drawn as `how` says.
    fn resample(&self, how: Resampling, rng: &mut Stream) -> SizeCurve {
        self.drawn(&draws(self, how, rng))
    }
}

/// Draws for a bootstrap replicate of curves made of the same runs
/// ([`stats::bootstrap_draws`] of `c`'s seeds): per energy of `c`, the run
/// indices drawn.
fn draws(c: &SizeCurve, how: Resampling, rng: &mut Stream) -> Vec<Vec<usize>> {
    stats::bootstrap_draws(&c.seeds, how, rng)
}

impl SizeCurve {
    /// The replicate of `draws` ([`draws`]): the same runs for every
    /// observable of them.
    fn drawn(&self, draws: &[Vec<usize>]) -> SizeCurve {
        SizeCurve {
            samples: self
                .samples
                .iter()
                .zip(draws)
                .map(|(s, d)| d.iter().map(|&k| s[k]).collect())
                .collect(),
            seeds: self
                .seeds
                .iter()
                .zip(draws)
                .map(|(s, d)| d.iter().map(|&k| s[k]).collect())
                .collect(),
            ..self.clone()
        }
    }

    /// Its mean at `e` (erg/g), linear between grid points, the end values
    /// beyond them.
    fn mean_at(&self, e: f64) -> f64 {
        let (m, _) = self.means();
        let j = self.e.partition_point(|&x| x <= e);
        match j {
            0 => m[0],
            j if j == m.len() => m[m.len() - 1],
            j => {
                let t = (e - self.e[j - 1]) / (self.e[j] - self.e[j - 1]);
                m[j - 1] + t * (m[j] - m[j - 1])
            }
        }
    }
}

/// One observable read at each radius's pseudo-critical point, and its
/// power law in R: m_max/m_tot at e_c(R) ∝ R^{−β/ν}.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AtCritical {
    /// Per radius, ascending: (L = R/a, the value with its interval).
    pub per_radius: Vec<(f64, Interval)>,
    /// value ∝ L^s.
    pub law: Option<PowerLaw>,
}

/// The mean of `value` at the peak of `peak` (its position on the mean
/// curve, located as `by` says), radius by radius, curves of the same runs
/// (one per radius, the same energies and runs in the same order), and its
/// power law; intervals from `resamples` replicates in which both curves
/// are redrawn with the same runs (replicate k from its own stream of
/// `seed`). `None` for fewer than [`MIN_RADII`] curves.
pub fn at_critical(
    peak: &[SizeCurve],
    value: &[SizeCurve],
    resamples: usize,
    seed: u64,
    (by, how): (PeakBy, Resampling),
) -> Option<AtCritical> {
    if peak.len() < MIN_RADII || peak.len() != value.len() {
        return None;
    }
    let read = |p: &[SizeCurve], v: &[SizeCurve]| -> Vec<(f64, f64)> {
        p.iter()
            .zip(v)
            .map(|(p, v)| (p.size, v.mean_at(curve_peak_shape(p, by).position)))
            .collect()
    };
    let data = read(peak, value);
    let replicates: Vec<Vec<(f64, f64)>> = (0..resamples)
        .into_par_iter()
        .map(|k| {
            let mut rng = Stream::new(
                seed.wrapping_mul(1_000_003).wrapping_add(k as u64),
                Purpose::Bootstrap,
            );
            let (p, v): (Vec<SizeCurve>, Vec<SizeCurve>) = peak
                .iter()
                .zip(value)
                .map(|(p, v)| {
                    let d = draws(p, how, &mut rng);
                    (p.drawn(&d), v.drawn(&d))
                })
                .unzip();
            read(&p, &v)
        })
        .collect();
    let per_radius = data
        .iter()
        .enumerate()
        .map(|(i, &(r, y))| (r, interval(y, replicates.iter().map(|rep| Some(rep[i].1)))))
        .collect();
    let law = power_law_line(&data).map(|(ln_c, s)| PowerLaw {
        exponent: interval(
            s,
            replicates
                .iter()
                .map(|rep| power_law_line(rep).map(|f| f.1)),
        ),
        prefactor: ln_c.exp(),
        n_radii: data.len(),
    });
    Some(AtCritical { per_radius, law })
}

/// The peak of a curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PeakShape {
    /// Its position: the vertex of the parabola through the grid maximum and
    /// its neighbours ([`stats::peak_point`]) (erg/g).
    pub position: f64,
    /// Its height: the parabola's value there (the observable's unit).
    pub height: f64,
    /// Full width at half `height` (erg/g): between the crossings of the
    /// curve, linear between grid points, nearest the maximum on each side;
    /// `None` if the curve does not fall to half its height on both sides
    /// within the grid.
    pub fwhm: Option<f64>,
}

/// How a curve's peak is located for the scaling: the vertex of the
/// parabola through the grid maximum and its neighbours (`analyze`'s
/// default), or the fit of the top ([`stats::fit_peak_point`]: the
/// least-squares parabola in ln e through the top above half its maximum,
/// the points weighted by their runs; `analyze --ec fit`), whose error falls
/// with runs on the fine grids of a locating sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PeakBy {
    /// The three-point parabola.
    Parabola,
    /// The fit of the top.
    Fit,
}

/// The peak of `curve` located as `by` says; for the fit, over the top's
/// stretch found on this curve ([`stats::top_stretch`] at
/// [`super::FIT_LEVEL`]; on a bootstrap replicate found again on it, as
/// [`crate::analysis::peak_estimates`] does).
pub fn curve_peak_shape(curve: &SizeCurve, by: PeakBy) -> PeakShape {
    let (y, se) = curve.means();
    match by {
        PeakBy::Parabola => peak_shape(&curve.e, &y),
        PeakBy::Fit => {
            let ln_e: Vec<f64> = curve.e.iter().map(|e| e.ln()).collect();
            let runs: Vec<f64> = curve.samples.iter().map(|s| s.len() as f64).collect();
            let stretch = stats::top_stretch(&y, &se, super::FIT_LEVEL);
            let (ln_position, height) = stats::fit_peak_point(&ln_e, &y, &runs, stretch);
            shape_at(&curve.e, &y, ln_position.exp(), height)
        }
    }
}

/// The peak of `y(x)` (x ascending, at least one point).
pub fn peak_shape(x: &[f64], y: &[f64]) -> PeakShape {
    let (position, height) = peak_point(x, y);
    shape_at(x, y, position, height)
}

/// The peak of `y(x)` at `position` with `height`, its full width at half
/// that height measured on the curve.
fn shape_at(x: &[f64], y: &[f64], position: f64, height: f64) -> PeakShape {
    let k = (0..y.len())
        .max_by(|&a, &b| y[a].total_cmp(&y[b]))
        .expect("non-empty");
    let half = 0.5 * height;
    let cross = |i: usize, j: usize| x[i] + (half - y[i]) / (y[j] - y[i]) * (x[j] - x[i]);
    let left = (1..=k)
        .rev()
        .find(|&i| y[i - 1] < half)
        .map(|i| cross(i - 1, i));
    let right = (k..y.len() - 1)
        .find(|&i| y[i + 1] < half)
        .map(|i| cross(i, i + 1));
    PeakShape {
        position,
        height,
        fwhm: left.zip(right).map(|(l, r)| r - l),
    }
}

/// A power law y = c R^s fitted by least squares on ln y against ln R.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PowerLaw {
    /// The exponent s (1), with its bootstrap interval.
    pub exponent: Interval,
    /// The prefactor c (the observable's unit, R in cm).
    pub prefactor: f64,
    /// Radii fitted.
    pub n_radii: usize,
}

/// (ln c, s) of y = c R^s through the points (R, y), y > 0; `None` for
/// fewer than [`MIN_RADII`] points.
fn power_law_line(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let pts: Vec<&(f64, f64)> = points.iter().filter(|p| p.1 > 0.0).collect();
    if pts.len() < MIN_RADII {
        return None;
    }
    let x: Vec<f64> = pts.iter().map(|p| p.0.ln()).collect();
    let y: Vec<f64> = pts.iter().map(|p| p.1.ln()).collect();
    let (a, b, _) = linear_fit(&x, &y);
    Some((a, b))
}

/// The range of 1/ν the shift law searches ([`shift_line`]): ν from 0.25
/// to 20. An optimum at an end is reported as such ([`ShiftLaw::at_search_edge`]).
pub const THETA_MIN: f64 = 0.05;
/// See [`THETA_MIN`].
pub const THETA_MAX: f64 = 4.0;

/// The fewest radii the shift law is fitted to: three parameters, and at
/// least one degree of freedom left.
pub const MIN_SHIFT_RADII: usize = 4;

/// The shift of the pseudo-critical point with size, e_c(R) = e_c^∞ +
/// A R^{−1/ν}, fitted with e_c^∞ free ([`shift_line`]). The exponents are
/// the same in L = R/a (a the cell size) as in R; only A changes, by a^{1/ν}.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShiftLaw {
    /// ν (1), with its bootstrap interval.
    pub nu: Interval,
    /// e_c^∞ (erg/g), the transition of the infinite disc.
    pub e_c_inf: Interval,
    /// A (erg/g · cm^{1/ν}): positive when e_c falls towards e_c^∞ with size.
    pub amplitude: f64,
    /// Radii fitted.
    pub n_radii: usize,
    /// 1/ν at an end of [`THETA_MIN`]..[`THETA_MAX`]: the data do not
    /// determine ν (a shift too small for its scatter, or not a power law).
    pub at_search_edge: bool,
}

/// The least-squares fit of e = e_∞ + A R^{−θ} through the points (R, e):
/// (e_∞, A, θ, whether θ is at an end of its range). For each θ the model
/// is linear in (e_∞, A), so θ alone is searched: a logarithmic grid of
/// 400 values over [`THETA_MIN`, `THETA_MAX`], then golden-section search
/// between the best one's neighbours. `None` for fewer than
/// [`MIN_SHIFT_RADII`] points.
pub fn shift_line(points: &[(f64, f64)]) -> Option<(f64, f64, f64, bool)> {
    if points.len() < MIN_SHIFT_RADII {
        return None;
    }
    let y: Vec<f64> = points.iter().map(|p| p.1).collect();
    let fit = |theta: f64| {
        let x: Vec<f64> = points.iter().map(|p| p.0.powf(-theta)).collect();
        linear_fit(&x, &y)
    };
    const N: usize = 400;
    let at = |i: usize| THETA_MIN * (THETA_MAX / THETA_MIN).powf(i as f64 / (N - 1) as f64);
    let best = (0..N)
        .min_by(|&a, &b| fit(at(a)).2.total_cmp(&fit(at(b)).2))
        .expect("a grid");
    let theta = golden_min(
        |t| fit(t).2,
        at(best.saturating_sub(1)),
        at((best + 1).min(N - 1)),
    );
    let (e_inf, amplitude, _) = fit(theta);
    let edge = best == 0 || best == N - 1;
    Some((e_inf, amplitude, theta, edge))
}

/// The minimum of `f` on [lo, hi] by 60 steps of golden-section search
/// (the interval shrinks by 0.618 a step: to 3e-13 of its width).
fn golden_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(c) <= f(d) {
            hi = d;
        } else {
            lo = c;
        }
    }
    0.5 * (lo + hi)
}

/// The collapse of the curves y_R(e): y R^a against (e − e_c^∞) R^b.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Collapse {
    /// a (1): y R^a is the collapsed ordinate.
    pub a: Interval,
    /// b (1): (e − e_c^∞) R^b is the collapsed abscissa (1/ν-like).
    pub b: Interval,
    /// e_c^∞ (erg/g), the transition of the infinite disc.
    pub e_c_inf: Interval,
    /// The spread at the optimum ([`spread`]): the mean squared distance of
    /// a curve's point from the other curves in units of their combined
    /// standard error. About 1 when the curves agree within their errors;
    /// much more, when no choice of a, b, e_c^∞ makes them one curve.
    pub spread: f64,
    /// Point–curve comparisons the spread averages at the optimum.
    pub n_terms: usize,
    /// The optimum lies on an edge of the search box: the collapse is not
    /// determined by these data.
    pub at_search_edge: bool,
}

/// A curve as the collapse sees it: its radius (cm) and the points of its
/// [`collapse_window`], (e, mean, standard error).
pub type Window = (f64, Vec<(f64, f64, f64)>);

/// The optimum of a collapse: a, b, e_c (erg/g), its spread and terms
/// ([`spread`]), and whether it lies on an edge of the search box.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Optimum {
    a: f64,
    b: f64,
    ec: f64,
    spread: f64,
    n_terms: usize,
    at_edge: bool,
}

/// The stretch of a curve that enters the collapse: the indices around its
/// grid maximum where its mean is at least [`COLLAPSE_LEVEL`] × the maximum,
/// and those points as (e, mean, standard error).
pub fn collapse_window(c: &SizeCurve) -> (std::ops::RangeInclusive<usize>, Vec<(f64, f64, f64)>) {
    let (m, se) = c.means();
    let k = (0..m.len())
        .max_by(|&a, &b| m[a].total_cmp(&m[b]))
        .expect("non-empty");
    let level = COLLAPSE_LEVEL * m[k];
    let (mut lo, mut hi) = (k, k);
    while lo > 0 && m[lo - 1] >= level {
        lo -= 1;
    }
    while hi + 1 < m.len() && m[hi + 1] >= level {
        hi += 1;
    }
    (lo..=hi, (lo..=hi).map(|i| (c.e[i], m[i], se[i])).collect())
}

/// The spread of the curves `windows` (R, [(e, y, σ_y)]) after scaling:
/// X = (e − e_c) R^b, Y = y R^a, σ = σ_y R^a. For every point of every
/// curve and every other curve whose X range holds it, the other curve is
/// interpolated linearly at X (value and error), and the term
/// (Y − Y_q)² / (σ² + σ_q²) taken; the spread is their mean (the measure of
/// Bhattacharjee & Seno, J. Phys. A 34, 6375 (2001), weighted by the
/// errors as Houdayer & Hartmann, Phys. Rev. B 70, 014418 (2004)).
/// `None` when fewer terms than points overlap (the curves have been pulled
/// apart); a pair of points without any error is left out.
pub fn spread(windows: &[Window], a: f64, b: f64, ec: f64) -> Option<(f64, usize)> {
    let scaled: Vec<Vec<(f64, f64, f64)>> = windows
        .iter()
        .map(|(r, pts)| {
            let (ra, rb) = (r.powf(a), r.powf(b));
            pts.iter()
                .map(|&(e, y, s)| ((e - ec) * rb, y * ra, s * ra))
                .collect()
        })
        .collect();
    let n_points: usize = scaled.iter().map(Vec::len).sum();
    let (mut sum, mut n) = (0.0, 0usize);
    for (p, cp) in scaled.iter().enumerate() {
        for &(x, y, s) in cp {
            for (q, cq) in scaled.iter().enumerate() {
                if q == p || cq.len() < 2 || x < cq[0].0 || x > cq[cq.len() - 1].0 {
                    continue;
                }
                let j = cq.partition_point(|pt| pt.0 <= x).clamp(1, cq.len() - 1);
                let ((x0, y0, s0), (x1, y1, s1)) = (cq[j - 1], cq[j]);
                let t = (x - x0) / (x1 - x0);
                let (yq, sq) = (y0 + t * (y1 - y0), s0 + t * (s1 - s0));
                let var = s * s + sq * sq;
                if var <= 0.0 {
                    // Points without scatter (every seed alike) weigh nothing.
                    continue;
                }
                sum += (y - yq).powi(2) / var;
                n += 1;
            }
        }
    }
    (n >= n_points.max(1)).then(|| (sum / n as f64, n))
}

/// The minimum of `f` over the box `bx` by Nelder–Mead from `x0`, with a
/// first simplex of `step` × the box's width per parameter; points outside
/// the box are projected onto it, and `None` counts as +∞.
fn nelder_mead(
    f: &dyn Fn([f64; 3]) -> Option<f64>,
    x0: [f64; 3],
    bx: [(f64, f64); 3],
    step: f64,
) -> ([f64; 3], f64) {
    let clamp = |p: [f64; 3]| std::array::from_fn(|d| p[d].clamp(bx[d].0, bx[d].1));
    let val = |p: [f64; 3]| f(p).unwrap_or(f64::INFINITY);
    let mut simplex: Vec<([f64; 3], f64)> = (0..4)
        .map(|i| {
            let mut p = x0;
            if i > 0 {
                let d = i - 1;
                let h = step * (bx[d].1 - bx[d].0);
                p[d] = if p[d] + h <= bx[d].1 {
                    p[d] + h
                } else {
                    p[d] - h
                };
            }
            (p, val(p))
        })
        .collect();
    let along =
        |c: [f64; 3], w: [f64; 3], t: f64| clamp(std::array::from_fn(|d| c[d] + t * (w[d] - c[d])));
    for _ in 0..NM_STEPS {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (best, worst) = (simplex[0].1, simplex[3].1);
        if worst.is_finite() && worst - best <= NM_TOL * best.abs().max(1e-300) {
            break;
        }
        let c: [f64; 3] =
            std::array::from_fn(|d| simplex[..3].iter().map(|v| v.0[d]).sum::<f64>() / 3.0);
        let w = simplex[3].0;
        let r = along(c, w, -1.0);
        let fr = val(r);
        if fr < best {
            let e = along(c, w, -2.0);
            let fe = val(e);
            simplex[3] = if fe < fr { (e, fe) } else { (r, fr) };
        } else if fr < simplex[2].1 {
            simplex[3] = (r, fr);
        } else {
            let k = along(c, w, if fr < worst { -0.5 } else { 0.5 });
            let fk = val(k);
            if fk < worst.min(fr) {
                simplex[3] = (k, fk);
            } else {
                let b = simplex[0].0;
                for v in simplex.iter_mut().skip(1) {
                    v.0 = along(b, v.0, 0.5);
                    v.1 = val(v.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex[0]
}

/// The best collapse of `windows` over the box of [`A_MAX`], [`B_MIN`],
/// [`B_MAX`] and the collapsed energies: (a, b, e_c, spread, terms, at an
/// edge of the box). Nelder–Mead from each of `starts` (a bootstrap
/// replicate starts from the data's optimum; the data also from each
/// scenario's collapse, [`class_collapse`]) and, when `grid`, from the best
/// point of a [`GRID`]³ grid over the box; the least spread reached. `None`
/// if no point tried overlaps the curves.
fn best_collapse(windows: &[Window], grid: bool, starts: &[[f64; 3]]) -> Option<Optimum> {
    let es = windows.iter().flat_map(|w| w.1.iter().map(|p| p.0));
    let (e_lo, e_hi) = es.fold((f64::MAX, f64::MIN), |(l, h), e| (l.min(e), h.max(e)));
    let full = [(-A_MAX, A_MAX), (B_MIN, B_MAX), (e_lo, e_hi)];
    let f = |p: [f64; 3]| spread(windows, p[0], p[1], p[2]).map(|s| s.0);
    let mut x0s: Vec<[f64; 3]> = starts
        .iter()
        .map(|p| std::array::from_fn(|d| p[d].clamp(full[d].0, full[d].1)))
        .collect();
    if grid {
        let at =
            |d: usize, i: usize| full[d].0 + (full[d].1 - full[d].0) * i as f64 / (GRID - 1) as f64;
        let mut best: Option<([f64; 3], f64)> = None;
        for i in 0..GRID {
            for j in 0..GRID {
                for k in 0..GRID {
                    let p = [at(0, i), at(1, j), at(2, k)];
                    if let Some(s) = f(p)
                        && best.is_none_or(|b| s < b.1)
                    {
                        best = Some((p, s));
                    }
                }
            }
        }
        x0s.extend(best.map(|b| b.0));
    }
    let (p, _) = x0s
        .into_iter()
        .map(|x0| nelder_mead(&f, x0, full, 0.5 / (GRID - 1) as f64))
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let (s, n) = spread(windows, p[0], p[1], p[2])?;
    let edge = (0..3).any(|d| {
        let tol = 1e-3 * (full[d].1 - full[d].0);
        (p[d] - full[d].0).abs() < tol || (full[d].1 - p[d]).abs() < tol
    });
    Some(Optimum {
        a: p[0],
        b: p[1],
        ec: p[2],
        spread: s,
        n_terms: n,
        at_edge: edge,
    })
}

/// A scenario for the transition in d = 2, by its exponents: the
/// classes it could belong to, and the discontinuous transition their
/// finite-size scaling would be told from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Class {
    /// Its name.
    pub name: &'static str,
    /// ν (1): shift and width of the peak ∝ L^{−1/ν}.
    pub nu: f64,
    /// β/ν (1): m_2/m_tot and m_max/m_tot at e_c ∝ L^{−β/ν}.
    pub beta_nu: f64,
    /// γ/ν (1): the peak of M2/M1 ∝ L^{γ/ν}.
    pub gamma_nu: f64,
}

/// The scenarios every exponent is set against. 2D Ising (ν = 1, β = 1/8,
/// γ = 7/4) and 2D percolation (ν = 4/3, β = 5/36, γ = 43/18). The third
/// is a discontinuous transition in d = 2, whose finite-size scaling
/// (Binder & Landau, Phys. Rev. B 30, 1477 (1984); Challa, Landau &
/// Binder, Phys. Rev. B 34, 1841 (1986)) has shift and width ∝ L^{−d} (ν
/// = 1/d), a peak of the susceptibility ∝ L^d (γ/ν = d) and an order
/// parameter that stays finite (β/ν = 0): here, a second fragment that is
/// a fixed share of the disc at every size, and M2/M1 ∝ m_tot.
pub const CLASSES: [Class; 3] = [
    Class {
        name: "2D Ising",
        nu: 1.0,
        beta_nu: 1.0 / 8.0,
        gamma_nu: 7.0 / 4.0,
    },
    Class {
        name: "2D percolation",
        nu: 4.0 / 3.0,
        beta_nu: 5.0 / 48.0,
        gamma_nu: 43.0 / 24.0,
    },
    Class {
        name: "discontinuous (d = 2)",
        nu: 0.5,
        beta_nu: 0.0,
        gamma_nu: 2.0,
    },
];

/// The two peaked observables of the scaling.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Observable {
    /// m_2/m_tot (1), whose peak height ∝ L^{−β/ν}.
    M2Frac,
    /// M2/M1 (g), whose peak height ∝ L^{γ/ν}.
    M2OverM1,
}

impl Observable {
    /// Its name in summary.json: `m2_frac` or `m2_over_m1`.
    pub fn name(self) -> &'static str {
        match self {
            Observable::M2Frac => "m2_frac",
            Observable::M2OverM1 => "m2_over_m1",
        }
    }

    /// The collapse's (a, b) a class predicts: y L^a against (e − e_c^∞)
    /// L^b with a = β/ν for m_2/m_tot, −γ/ν for M2/M1, and b = 1/ν.
    pub fn class_collapse_exponents(self, c: &Class) -> (f64, f64) {
        let a = match self {
            Observable::M2Frac => c.beta_nu,
            Observable::M2OverM1 => -c.gamma_nu,
        };
        (a, 1.0 / c.nu)
    }
}

/// The collapse at a class's exponents, e_c^∞ alone fitted
/// ([`class_collapse`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ClassCollapse {
    /// The class ([`CLASSES`]).
    pub class: &'static str,
    /// a (1), fixed by the class.
    pub a: f64,
    /// b (1), fixed by the class.
    pub b: f64,
    /// The best e_c^∞ at these a, b (erg/g).
    pub e_c_inf: f64,
    /// The spread there ([`spread`]): against the free optimum's, how much
    /// worse the class's exponents collapse the curves.
    pub spread: f64,
    /// Point–curve comparisons it averages.
    pub n_terms: usize,
}

/// Grid points of e_c^∞ in [`class_collapse`]'s first search.
const EC_GRID: usize = 200;

/// The least spread of `windows` at fixed a and b over e_c^∞ within the
/// collapsed energies: a grid of 200 values (`EC_GRID`), then golden-section
/// search between the best one's neighbours. (e_c^∞, spread, terms), or
/// `None` if no e_c^∞ leaves the curves overlapping.
pub fn class_collapse(windows: &[Window], a: f64, b: f64) -> Option<(f64, f64, usize)> {
    let es = windows.iter().flat_map(|w| w.1.iter().map(|p| p.0));
    let (lo, hi) = es.fold((f64::MAX, f64::MIN), |(l, h), e| (l.min(e), h.max(e)));
    if lo > hi {
        return None;
    }
    let f = |ec: f64| spread(windows, a, b, ec).map_or(f64::INFINITY, |s| s.0);
    let at = |i: usize| lo + (hi - lo) * i as f64 / (EC_GRID - 1) as f64;
    let best = (0..EC_GRID)
        .min_by(|&i, &j| f(at(i)).total_cmp(&f(at(j))))
        .expect("a grid");
    let refined = golden_min(
        f,
        at(best.saturating_sub(1)),
        at((best + 1).min(EC_GRID - 1)),
    );
    // The refined point, unless the spread's kinks (linear interpolation)
    // left it worse than the grid's best.
    let ec = [refined, at(best)]
        .into_iter()
        .min_by(|&x, &y| f(x).total_cmp(&f(y)))
        .expect("two");
    spread(windows, a, b, ec).map(|(s, n)| (ec, s, n))
}

/// The collapse of `curves` at each scenario's exponents for `observable`
/// ([`class_collapse`]), those that leave the curves overlapping.
fn class_collapses(observable: Observable, curves: &[SizeCurve]) -> Vec<ClassCollapse> {
    let windows: Vec<Window> = curves
        .iter()
        .map(|c| (c.size, collapse_window(c).1))
        .collect();
    CLASSES
        .iter()
        .filter_map(|class| {
            let (a, b) = observable.class_collapse_exponents(class);
            class_collapse(&windows, a, b).map(|(e_c_inf, spread, n_terms)| ClassCollapse {
                class: class.name,
                a,
                b,
                e_c_inf,
                spread,
                n_terms,
            })
        })
        .collect()
}

/// The scaling of one observable over the radii.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObservableScaling {
    /// What it is: `m2_frac` (m_2/m_tot, 1) or `m2_over_m1` (M2/M1, g).
    pub name: &'static str,
    /// Per radius, ascending.
    pub per_radius: Vec<RadiusPeak>,
    /// Peak height ∝ R^s (γ/ν-like).
    pub height_law: Option<PowerLaw>,
    /// FWHM ∝ R^s (−1/ν-like), over the radii whose curve has a width.
    pub width_law: Option<PowerLaw>,
    /// e_c(R) = e_c^∞ + A R^{−1/ν}, with e_c^∞ free (at least
    /// [`MIN_SHIFT_RADII`] radii).
    pub shift_law: Option<ShiftLaw>,
    /// The data collapse.
    pub collapse: Option<Collapse>,
    /// The collapse at each class's exponents ([`CLASSES`], those that
    /// leave the curves overlapping), e_c^∞ alone fitted: on the data, no
    /// bootstrap.
    pub class_collapses: Vec<ClassCollapse>,
}

/// The peak of one observable at one radius, with bootstrap intervals.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RadiusPeak {
    /// R (cm).
    pub radius: f64,
    /// L = R/a (1).
    pub size: f64,
    /// e_c(R), the peak's position (erg/g).
    pub position: Interval,
    /// Its height (the observable's unit).
    pub height: Interval,
    /// Its full width at half maximum (erg/g); `None` if the curve does not
    /// fall to half its height on both sides within the grid.
    pub fwhm: Option<Interval>,
}

/// Everything one replicate (or the data) gives: per radius the shape, the
/// two power laws' exponents, the collapse.
struct Measured {
    shapes: Vec<PeakShape>,
    height: Option<(f64, f64)>,
    width: Option<(f64, f64)>,
    shift: Option<(f64, f64, f64, bool)>,
    collapse: Option<Optimum>,
}

/// Where [`measure`] looks for the collapse.
#[derive(Clone, Copy)]
enum Search<'a> {
    /// Not at all (the data had none).
    Skip,
    /// Over the whole box and from these points ([`best_collapse`]): the data.
    Box(&'a [[f64; 3]]),
    /// From (a, b, e_c): a bootstrap replicate, from the data's optimum.
    From([f64; 3]),
}

/// The shapes (located as `by` says), power laws
/// and the collapse of `curves` (searched as `search` says).
fn measure(curves: &[SizeCurve], search: Search, by: PeakBy) -> Measured {
    let shapes: Vec<PeakShape> = curves.iter().map(|c| curve_peak_shape(c, by)).collect();
    let radii = curves.iter().map(|c| c.size);
    let heights: Vec<(f64, f64)> = radii.clone().zip(shapes.iter().map(|s| s.height)).collect();
    let widths: Vec<(f64, f64)> = radii
        .zip(shapes.iter())
        .filter_map(|(r, s)| s.fwhm.map(|w| (r, w)))
        .collect();
    let windows: Vec<_> = curves
        .iter()
        .map(|c| (c.size, collapse_window(c).1))
        .collect();
    let positions: Vec<(f64, f64)> = curves
        .iter()
        .zip(&shapes)
        .map(|(c, s)| (c.size, s.position))
        .collect();
    Measured {
        height: power_law_line(&heights),
        width: power_law_line(&widths),
        shift: shift_line(&positions),
        collapse: match search {
            Search::Skip => None,
            Search::Box(starts) => best_collapse(&windows, true, starts),
            Search::From(p) => best_collapse(&windows, false, &[p]),
        },
        shapes,
    }
}

/// The 95% bootstrap interval of `values` around `value`.
fn interval(value: f64, values: impl Iterator<Item = Option<f64>>) -> Interval {
    let mut v: Vec<f64> = values.flatten().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    Interval {
        value,
        lo: stats::quantile(&v, 0.025),
        hi: stats::quantile(&v, 0.975),
    }
}

/// The finite-size scaling of the observable `name` given by `curves` (one
/// per radius, ascending, at least [`MIN_RADII`]), with `resamples`
/// bootstrap replicates drawn from the stream `seed` (replicate k from its
/// own stream, so the result does not depend on the thread count).
/// `None` for fewer than [`MIN_RADII`] curves.
pub fn observable_scaling(
    observable: Observable,
    curves: &[SizeCurve],
    resamples: usize,
    seed: u64,
    (by, how): (PeakBy, Resampling),
) -> Option<ObservableScaling> {
    if curves.len() < MIN_RADII || curves.iter().any(|c| c.e.is_empty()) {
        return None;
    }
    let class_collapses = class_collapses(observable, curves);
    let class_starts: Vec<[f64; 3]> = class_collapses
        .iter()
        .map(|k| [k.a, k.b, k.e_c_inf])
        .collect();
    let data = measure(curves, Search::Box(&class_starts), by);
    let start = data
        .collapse
        .map_or(Search::Skip, |c| Search::From([c.a, c.b, c.ec]));
    let replicates: Vec<Measured> = (0..resamples)
        .into_par_iter()
        .map(|k| {
            let mut rng = Stream::new(
                seed.wrapping_mul(1_000_003).wrapping_add(k as u64),
                Purpose::Bootstrap,
            );
            let rep: Vec<SizeCurve> = curves.iter().map(|c| c.resample(how, &mut rng)).collect();
            measure(&rep, start, by)
        })
        .collect();
    let per_radius = curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let s = data.shapes[i];
            RadiusPeak {
                radius: c.radius,
                size: c.size,
                position: interval(
                    s.position,
                    replicates.iter().map(|m| Some(m.shapes[i].position)),
                ),
                height: interval(
                    s.height,
                    replicates.iter().map(|m| Some(m.shapes[i].height)),
                ),
                fwhm: s
                    .fwhm
                    .map(|w| interval(w, replicates.iter().map(|m| m.shapes[i].fwhm))),
            }
        })
        .collect();
    let law = |fit: Option<(f64, f64)>, of: fn(&Measured) -> Option<(f64, f64)>, n: usize| {
        fit.map(|(ln_c, s)| PowerLaw {
            exponent: interval(s, replicates.iter().map(|m| of(m).map(|f| f.1))),
            prefactor: ln_c.exp(),
            n_radii: n,
        })
    };
    let n_widths = data.shapes.iter().filter(|s| s.fwhm.is_some()).count();
    let collapse = data.collapse.map(|o| {
        let of =
            |f: fn(&Optimum) -> f64| replicates.iter().map(move |m| m.collapse.as_ref().map(f));
        Collapse {
            a: interval(o.a, of(|c| c.a)),
            b: interval(o.b, of(|c| c.b)),
            e_c_inf: interval(o.ec, of(|c| c.ec)),
            spread: o.spread,
            n_terms: o.n_terms,
            at_search_edge: o.at_edge,
        }
    });
    let shift_law = data.shift.map(|(e_inf, amplitude, theta, at_edge)| {
        let of = |f: fn(&(f64, f64, f64, bool)) -> f64| {
            replicates.iter().map(move |m| m.shift.as_ref().map(f))
        };
        ShiftLaw {
            nu: interval(1.0 / theta, of(|s| 1.0 / s.2)),
            e_c_inf: interval(e_inf, of(|s| s.0)),
            amplitude,
            n_radii: curves.len(),
            at_search_edge: at_edge,
        }
    });
    Some(ObservableScaling {
        name: observable.name(),
        per_radius,
        height_law: law(data.height, |m| m.height, curves.len()),
        width_law: law(data.width, |m| m.width, n_widths),
        shift_law,
        collapse,
        class_collapses,
    })
}

/// The finite-size scaling of a sweep ([`crate::analysis::Analysis::finite_size`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FiniteSize {
    /// How each curve's peak is located ([`PeakBy`]).
    pub peak_by: PeakBy,
    /// Over every radius (its keys at this level of summary.json).
    #[serde(flatten)]
    pub sizes: SizeScaling,
    /// The same without the smallest radius, when at least [`MIN_RADII`]
    /// are left: where the exponents move when it is dropped, the smallest
    /// size is outside the scaling regime (corrections to scaling).
    pub without_smallest: Option<SizeScaling>,
    /// τ at each radius's E_c (the grid energy nearest it), by each of the
    /// analysis's three estimators.
    pub tau: Vec<TauAtSize>,
}

/// The scaling of both peaked observables and of m_max/m_tot at e_c over
/// one set of radii.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SizeScaling {
    /// Radii (cm), ascending.
    pub radii: Vec<f64>,
    /// Their linear sizes L = R/a (1).
    pub sizes: Vec<f64>,
    /// m_2/m_tot (1).
    pub m2_frac: ObservableScaling,
    /// M2/M1 (g).
    pub m2_over_m1: ObservableScaling,
    /// m_max/m_tot at each radius's peak of m_2/m_tot, ∝ R^{−β/ν}.
    pub m_max_at_ec: Option<AtCritical>,
}

/// The curves of one sweep the scaling reads, one per radius, ascending,
/// each over the same runs in the same order.
#[derive(Clone, Copy, Debug)]
pub struct SweepCurves<'a> {
    /// m_2/m_tot (1).
    pub m2_frac: &'a [SizeCurve],
    /// M2/M1 (g).
    pub m2_over_m1: &'a [SizeCurve],
    /// m_max/m_tot (1).
    pub m1_frac: &'a [SizeCurve],
}

impl SweepCurves<'_> {
    /// The same curves without the first (smallest) radius.
    pub fn without_smallest(&self) -> Self {
        SweepCurves {
            m2_frac: self.m2_frac.get(1..).unwrap_or(&[]),
            m2_over_m1: self.m2_over_m1.get(1..).unwrap_or(&[]),
            m1_frac: self.m1_frac.get(1..).unwrap_or(&[]),
        }
    }
}

/// The scaling of `curves` ([`observable_scaling`] of each peaked
/// observable, [`at_critical`] of m_max/m_tot at m_2's peak) with
/// `resamples` replicates drawn as `how` says, each quantity from its own
/// stream; `None` for fewer than [`MIN_RADII`] radii.
pub fn size_scaling(
    curves: SweepCurves,
    resamples: usize,
    by: PeakBy,
    how: Resampling,
) -> Option<SizeScaling> {
    let reading = (by, how);
    Some(SizeScaling {
        radii: curves.m2_frac.iter().map(|c| c.radius).collect(),
        sizes: curves.m2_frac.iter().map(|c| c.size).collect(),
        m2_frac: observable_scaling(Observable::M2Frac, curves.m2_frac, resamples, 5, reading)?,
        m2_over_m1: observable_scaling(
            Observable::M2OverM1,
            curves.m2_over_m1,
            resamples,
            6,
            reading,
        )?,
        m_max_at_ec: at_critical(curves.m2_frac, curves.m1_frac, resamples, 7, reading),
    })
}

/// τ at one radius.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TauAtSize {
    /// R (cm).
    pub radius: f64,
    /// The specific energy it is measured at (erg/g).
    pub specific_energy: f64,
    /// τ_MLE (1), with its bootstrap interval.
    pub tau: Interval,
    /// τ by maximum likelihood above the fixed x_min 2 ρ h a², with its
    /// bootstrap interval.
    pub tau_mle_fixed: Option<Interval>,
    /// τ by least squares on the log-binned density.
    pub tau_lsq: Option<f64>,
}

/// Collapsed points per curve and grid point ([`collapsed`]).
pub type Collapsed = Vec<Vec<Option<(f64, f64)>>>;

/// The collapsed points of `curves` at the collapse `c`: per curve and per
/// grid point, (X, Y) = ((e − e_c^∞) L^b, mean L^a) inside the stretch the
/// fit used ([`collapse_window`]), `None` outside it.
pub fn collapsed(curves: &[SizeCurve], c: &Collapse) -> Collapsed {
    curves
        .iter()
        .map(|curve| {
            let window = collapse_window(curve).0;
            let (ra, rb) = (curve.size.powf(c.a.value), curve.size.powf(c.b.value));
            let (m, _) = curve.means();
            curve
                .e
                .iter()
                .zip(m)
                .enumerate()
                .map(|(i, (e, y))| {
                    window
                        .contains(&i)
                        .then(|| ((e - c.e_c_inf.value) * rb, y * ra))
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::analysis::stats::normal;

    /// m_2/m_tot's scaling of `curves` by the three-point parabola, seeds
    /// resampled, from bootstrap stream 1.
    fn m2_scaling(curves: &[SizeCurve], resamples: usize) -> ObservableScaling {
        let reading = (PeakBy::Parabola, Resampling::Seeds);
        observable_scaling(Observable::M2Frac, curves, resamples, 1, reading).unwrap()
    }

    /// The curve `mean(e)` at radius `r` over the energies `e`, `seeds`
    /// samples each with Gaussian noise of standard deviation `noise`.
    fn gaussian_curve(
        r: f64,
        e: Vec<f64>,
        mean: impl Fn(f64) -> f64,
        noise: f64,
        seeds: usize,
        rng: &mut Stream,
    ) -> SizeCurve {
        let samples = e
            .iter()
            .map(|&x| {
                let y = mean(x);
                (0..seeds).map(|_| y + noise * normal(rng)).collect()
            })
            .collect();
        let seed_labels = vec![(1..=seeds as u64).collect(); e.len()];
        SizeCurve {
            radius: r,
            size: r,
            e,
            samples,
            seeds: seed_labels,
        }
    }

    /// Curves y_R(e) = R^{−a} F((e − e_c) R^b), F(x) = exp(−x²/2), at
    /// `seeds` samples per energy with Gaussian noise of `noise` × the height.
    fn synthetic(a: f64, b: f64, ec: f64, noise: f64, seeds: usize) -> Vec<SizeCurve> {
        let mut rng = Stream::new(7, Purpose::Bootstrap);
        [10.0, 15.0, 20.0, 30.0, 40.0]
            .iter()
            .map(|&r: &f64| {
                let e: Vec<f64> = (0..31).map(|k| 0.4 + 0.04 * k as f64).collect();
                let (h, noise) = (r.powf(-a), noise * r.powf(-a));
                gaussian_curve(
                    r,
                    e,
                    |e| h * (-0.5 * ((e - ec) * r.powf(b)).powi(2)).exp(),
                    noise,
                    seeds,
                    &mut rng,
                )
            })
            .collect()
    }

    #[test]
    fn fwhm_of_a_gaussian() {
        // exp(−(x − 1)²/(2σ²)): FWHM = 2 √(2 ln 2) σ, to the grid's
        // linear interpolation (error ∝ spacing², here < 1e-3 relative).
        let sigma = 0.1;
        let x: Vec<f64> = (0..201).map(|k| 0.5 + 0.005 * k as f64).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|v| (-(v - 1.0f64).powi(2) / (2.0 * sigma * sigma)).exp())
            .collect();
        let s = peak_shape(&x, &y);
        let exact = 2.0 * (2.0 * 2f64.ln()).sqrt() * sigma;
        assert!((s.fwhm.unwrap() / exact - 1.0).abs() < 1e-3, "{:?}", s);
        assert!((s.position - 1.0).abs() < 1e-9 && (s.height - 1.0).abs() < 1e-6);
        // A curve that does not fall to half on the right has no width.
        let cut = &y[..110];
        assert_eq!(peak_shape(&x[..110], cut).fwhm, None);
    }

    #[test]
    fn power_laws_of_exact_heights() {
        let pts: Vec<(f64, f64)> = [10.0, 20.0, 40.0f64]
            .iter()
            .map(|&r| (r, 3.0 * r.powf(-0.7)))
            .collect();
        let (ln_c, s) = power_law_line(&pts).unwrap();
        assert!((s + 0.7).abs() < 1e-12 && (ln_c.exp() - 3.0).abs() < 1e-12);
        assert_eq!(power_law_line(&pts[..2]), None);
    }

    #[test]
    fn spread_of_exact_curves_is_zero_at_the_true_exponents() {
        let curves = synthetic(0.3, 0.5, 1.0, 0.0, 1);
        // Without noise the errors are zero: give every point the same one.
        let windows: Vec<_> = curves
            .iter()
            .map(|c| {
                let (r, pts) = (c.radius, collapse_window(c).1);
                (
                    r,
                    pts.into_iter()
                        .map(|(e, y, _)| (e, y, 1e-3 * r.powf(-0.3)))
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let (s_true, n) = spread(&windows, 0.3, 0.5, 1.0).unwrap();
        let (s_off, _) = spread(&windows, 0.3, 0.8, 1.0).unwrap();
        assert!(n > 0);
        // The true collapse leaves only the linear interpolation's error.
        assert!(s_true < 1e-2 * s_off, "{s_true} {s_off}");
    }

    #[test]
    fn collapse_recovers_known_exponents_within_its_intervals() {
        let (a, b, ec) = (0.3, 0.5, 1.0);
        let curves = synthetic(a, b, ec, 0.05, 20);
        let fs = m2_scaling(&curves, 100);
        let c = fs.collapse.unwrap();
        let within = |i: Interval, v: f64| i.lo.unwrap() <= v && v <= i.hi.unwrap();
        assert!(within(c.a, a), "{:?}", c.a);
        assert!(within(c.b, b), "{:?}", c.b);
        assert!(within(c.e_c_inf, ec), "{:?}", c.e_c_inf);
        assert!(!c.at_search_edge);
        // The curves agree within their errors at the optimum: spread ≈ 1.
        assert!(c.spread > 0.3 && c.spread < 3.0, "{}", c.spread);
        // Intervals narrow enough to mean something.
        assert!(c.b.hi.unwrap() - c.b.lo.unwrap() < 0.3, "{:?}", c.b);
        // Height ∝ R^{−a}, width ∝ R^{−b}, each within its interval.
        let h = fs.height_law.unwrap().exponent;
        let w = fs.width_law.unwrap().exponent;
        assert!(within(h, -a), "{h:?}");
        assert!(within(w, -b), "{w:?}");
        // Peak positions at e_c at every radius.
        for p in &fs.per_radius {
            assert!(within(p.position, ec), "{p:?}");
        }
        // The same answer on any thread count: replicates have their own streams.
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let again = one.install(|| m2_scaling(&curves, 100));
        assert_eq!(again, fs);
    }

    #[test]
    fn curves_of_other_shapes_do_not_collapse() {
        // Above R = 20 the peak is a Lorentzian with the Gaussian's height
        // and width: no a, b, e_c makes the curves one within their errors.
        let mut curves = synthetic(0.3, 0.5, 1.0, 0.02, 20);
        for c in curves.iter_mut().filter(|c| c.radius > 20.0) {
            for (e, s) in c.e.iter().zip(c.samples.iter_mut()) {
                let x = (e - 1.0) * c.radius.powf(0.5);
                let g = c.radius.powf(-0.3) * (-0.5 * x * x).exp();
                let l = c.radius.powf(-0.3) / (1.0 + 0.5 * x * x);
                for v in s.iter_mut() {
                    *v += l - g;
                }
            }
        }
        let fs = m2_scaling(&curves, 20);
        assert!(fs.collapse.unwrap().spread > 10.0, "{:?}", fs.collapse);
    }

    /// Curves whose peak moves with size as e_c(R) = e_c^∞ + A R^{−1/ν}
    /// (1 + B R^{−ω}), width ∝ R^{−1/ν} and height ∝ R^{−a}, at the sizes
    /// of the scaling study to R = 120, with Gaussian noise.
    fn shifting(nu: f64, a: f64, correction: f64, noise: f64, seeds: usize) -> Vec<SizeCurve> {
        shifting_shaped(nu, a, correction, noise, seeds, false)
    }

    /// [`shifting`], the bump Gaussian in ln e (a log-normal bump of the same
    /// centre and relative width) when `in_ln`: the shape the fit of the top
    /// assumes, and the one nearer the real curves (a fast rise, a slow fall).
    fn shifting_shaped(
        nu: f64,
        a: f64,
        correction: f64,
        noise: f64,
        seeds: usize,
        in_ln: bool,
    ) -> Vec<SizeCurve> {
        let (ec, amp, omega) = (1.0, 3.0, 1.0);
        let mut rng = Stream::new(11, Purpose::Bootstrap);
        [10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 120.0]
            .iter()
            .map(|&r: &f64| {
                let centre = ec + amp * r.powf(-1.0 / nu) * (1.0 + correction * r.powf(-omega));
                let width = 2.0 * r.powf(-1.0 / nu);
                // 41 energies across ±3 widths of the peak at every size, as a
                // locate would place them.
                let e: Vec<f64> = (0..41)
                    .map(|k| centre + width * (-3.0 + 0.15 * k as f64))
                    .collect();
                let (h, noise) = (r.powf(-a), noise * r.powf(-a));
                let bump = |e: f64| {
                    let z = if in_ln {
                        (e / centre).ln() / (width / centre)
                    } else {
                        (e - centre) / width
                    };
                    h * (-0.5 * z * z).exp()
                };
                gaussian_curve(r, e, bump, noise, seeds, &mut rng)
            })
            .collect()
    }

    #[test]
    fn shift_line_of_exact_positions() {
        for nu in [1.0, 4.0 / 3.0, 2.5] {
            let pts: Vec<(f64, f64)> = [10.0, 20.0, 40.0, 80.0f64]
                .iter()
                .map(|&r| (r, 0.7 + 2.0 * r.powf(-1.0 / nu)))
                .collect();
            let (e_inf, amp, theta, edge) = shift_line(&pts).unwrap();
            assert!((1.0 / theta - nu).abs() < 1e-6 * nu, "{nu}: {theta}");
            assert!((e_inf - 0.7).abs() < 1e-7 && (amp - 2.0).abs() < 1e-6);
            assert!(!edge);
        }
        // No shift at all: 1/ν runs to an end of its range.
        let flat: Vec<(f64, f64)> = [10.0, 20.0, 40.0, 80.0].map(|r| (r, 1.0)).to_vec();
        assert!(shift_line(&flat).unwrap().3);
        assert_eq!(shift_line(&flat[..3]), None);
    }

    /// ν of 2D Ising and of 2D percolation, each recovered within its
    /// interval from noisy curves, with the peaks located by the
    /// three-point parabola (bumps Gaussian in e) and by the fit of the top
    /// (bumps Gaussian in ln e, the shape it assumes); and with a correction
    /// to scaling of 50% at R = 10 (B = 5, ω = 1), the fit over every size
    /// is pulled, less so without the smallest. The fit's ν intervals are
    /// 4–8 × narrower than the parabola's (0.999 [0.980, 1.015] against
    /// 0.920 [0.853, 1.063] for ν = 1).
    ///
    /// The fit on bumps Gaussian in e instead (a shape it does not assume,
    /// skewed in ln e by an amount that shrinks with size) is biased: ν =
    /// 1.019 [0.998, 1.037] for 1 and 1.381 [1.339, 1.413] for 4/3, and the
    /// height's exponent −0.1285 [−0.1322, −0.1263] for −0.125; 3% of each,
    /// against the 33% between the classes' ν.
    #[test]
    fn shift_law_recovers_nu_from_noisy_curves() {
        let within = |i: Interval, v: f64| i.lo.unwrap() <= v && v <= i.hi.unwrap();
        for (nu, by) in [1.0, 4.0 / 3.0]
            .into_iter()
            .flat_map(|nu| [(nu, PeakBy::Parabola), (nu, PeakBy::Fit)])
        {
            let curves = shifting_shaped(nu, 0.125, 0.0, 0.05, 20, by == PeakBy::Fit);
            let fs =
                observable_scaling(Observable::M2Frac, &curves, 100, 3, (by, Resampling::Seeds))
                    .unwrap();
            let shift = fs.shift_law.unwrap();
            assert!(within(shift.nu, nu), "ν = {nu}: {:?}", shift.nu);
            assert!(within(shift.e_c_inf, 1.0), "{:?}", shift.e_c_inf);
            assert!(!shift.at_search_edge);
            // Narrow enough to tell the two classes apart: the other's ν
            // is outside the interval.
            let other = if nu == 1.0 { 4.0 / 3.0 } else { 1.0 };
            assert!(!within(shift.nu, other), "ν = {nu}: {:?}", shift.nu);
            // The width law gives −1/ν, the height law −a.
            assert!(within(fs.width_law.unwrap().exponent, -1.0 / nu));
            let height = fs.height_law.unwrap().exponent;
            match by {
                PeakBy::Parabola => assert!(within(height, -0.125), "{height:?}"),
                // The fit's height is the fitted parabola's top, a fixed
                // share of the bump's only where the grid samples every
                // size alike in ln e (here it is alike in e): −0.1266
                // [−0.1304, −0.1242] for ν = 1, −0.1284 [−0.1321, −0.1259]
                // for 4/3, a bias of up to 0.0034 that its interval (4 ×
                // narrower than the parabola's) shows; far below the 0.02
                // between the classes' β/ν, so allowed up to 0.005.
                PeakBy::Fit => assert!((height.value + 0.125).abs() < 0.005, "{height:?}"),
            }
        }
        let corrected = shifting(1.0, 0.125, 5.0, 0.0, 1);
        let pts = |cs: &[SizeCurve]| -> Vec<(f64, f64)> {
            cs.iter()
                .map(|c| (c.radius, peak_shape(&c.e, &c.means().0).position))
                .collect()
        };
        let all = 1.0 / shift_line(&pts(&corrected)).unwrap().2;
        let large = 1.0 / shift_line(&pts(&corrected[3..])).unwrap().2;
        assert!(
            (large - 1.0).abs() < (all - 1.0).abs(),
            "all sizes {all}, R ≥ 30 {large}"
        );
    }

    /// An order parameter m ∝ R^{−β/ν} at the peak of another curve of the
    /// same runs, read on a slope (m falls linearly through the peak): its
    /// exponent is recovered within its interval.
    #[test]
    fn the_value_at_the_peak_gives_its_exponent() {
        let beta_nu = 0.125;
        let peaks = shifting(4.0 / 3.0, 0.2, 0.0, 0.05, 20);
        let mut rng = Stream::new(5, Purpose::Bootstrap);
        let values: Vec<SizeCurve> = peaks
            .iter()
            .map(|c| {
                let centre = 1.0 + 3.0 * c.radius.powf(-0.75);
                let samples =
                    c.e.iter()
                        .zip(&c.samples)
                        .map(|(e, s)| {
                            let m = c.radius.powf(-beta_nu) * (1.0 - 0.3 * (e - centre));
                            s.iter()
                                .map(|_| m * (1.0 + 0.02 * normal(&mut rng)))
                                .collect()
                        })
                        .collect();
                SizeCurve {
                    samples,
                    ..c.clone()
                }
            })
            .collect();
        let at = at_critical(
            &peaks,
            &values,
            100,
            2,
            (PeakBy::Parabola, Resampling::Seeds),
        )
        .unwrap();
        let s = at.law.unwrap().exponent;
        assert!(
            s.lo.unwrap() <= -beta_nu && -beta_nu <= s.hi.unwrap(),
            "{s:?}"
        );
        assert_eq!(at.per_radius.len(), peaks.len());
        assert!(
            at_critical(
                &peaks[..2],
                &values[..2],
                10,
                2,
                (PeakBy::Parabola, Resampling::Seeds)
            )
            .is_none()
        );
    }

    /// Curves made with each scenario's exponents (the M2/M1 peak ∝
    /// L^{γ/ν}, shift and width ∝ L^{−1/ν}, noise 5% of the height, 20
    /// samples per energy, R = 10–120): the collapse at the true scenario's
    /// exponents is as good as the free optimum (spread ≈ 1, the noise), at
    /// any other scenario's several times worse; and the analysis gives the
    /// true ν and γ/ν within their intervals, the discontinuous scenario's
    /// ν = 1/2 and γ/ν = 2 included.
    #[test]
    fn each_scenario_collapses_only_its_own_curves() {
        let within = |i: Interval, v: f64| i.lo.unwrap() <= v && v <= i.hi.unwrap();
        for truth in &CLASSES {
            let curves = shifting(truth.nu, -truth.gamma_nu, 0.0, 0.05, 20);
            let fs = observable_scaling(
                Observable::M2OverM1,
                &curves,
                40,
                4,
                (PeakBy::Parabola, Resampling::Seeds),
            )
            .unwrap();
            let spread_of = |name: &str| {
                fs.class_collapses
                    .iter()
                    .find(|k| k.class == name)
                    .map_or(f64::INFINITY, |k| k.spread)
            };
            let own = spread_of(truth.name);
            let free = fs.collapse.unwrap().spread;
            assert!(
                own < 2.0 && own < 1.5 * free.max(0.5),
                "{}: own {own}, free {free}",
                truth.name
            );
            for other in CLASSES.iter().filter(|c| c.name != truth.name) {
                let s = spread_of(other.name);
                assert!(
                    s > 3.0 * own,
                    "{} curves at {}'s exponents: {s} against {own}",
                    truth.name,
                    other.name
                );
            }
            let k = fs
                .class_collapses
                .iter()
                .find(|k| k.class == truth.name)
                .unwrap();
            assert!(
                (k.e_c_inf - 1.0).abs() < 0.05,
                "{}: e_c^∞ {}",
                truth.name,
                k.e_c_inf
            );
            let shift = fs.shift_law.unwrap();
            assert!(
                within(shift.nu, truth.nu),
                "{}: ν {:?}",
                truth.name,
                shift.nu
            );
            let h = fs.height_law.unwrap().exponent;
            assert!(within(h, truth.gamma_nu), "{}: γ/ν {h:?}", truth.name);
        }
    }

    /// With a correction to scaling that is 50% of the shift at R = 10
    /// (B = 5, ω = 1), the fit over every size is pulled and the fit
    /// without the smallest less so; [`size_scaling`] over
    /// [`SweepCurves::without_smallest`] drops exactly one radius, and
    /// gives nothing below [`MIN_RADII`].
    #[test]
    fn dropping_the_smallest_radius_reduces_the_correction() {
        let curves = shifting(1.0, -1.75, 5.0, 0.0, 2);
        let sweep = SweepCurves {
            m2_frac: &curves,
            m2_over_m1: &curves,
            m1_frac: &curves,
        };
        let all = size_scaling(sweep, 4, PeakBy::Parabola, Resampling::Seeds).unwrap();
        let large = size_scaling(
            sweep.without_smallest(),
            4,
            PeakBy::Parabola,
            Resampling::Seeds,
        )
        .unwrap();
        assert_eq!(large.radii, all.radii[1..].to_vec());
        let nu = |s: &SizeScaling| s.m2_over_m1.shift_law.unwrap().nu.value;
        assert!(
            (nu(&large) - 1.0).abs() < (nu(&all) - 1.0).abs(),
            "{} {}",
            nu(&all),
            nu(&large)
        );
        let three = SweepCurves {
            m2_frac: &curves[..3],
            m2_over_m1: &curves[..3],
            m1_frac: &curves[..3],
        };
        assert!(size_scaling(three, 4, PeakBy::Parabola, Resampling::Seeds).is_some());
        assert!(
            size_scaling(
                three.without_smallest(),
                4,
                PeakBy::Parabola,
                Resampling::Seeds
            )
            .is_none()
        );
    }

    #[test]
    fn too_few_radii_give_no_scaling() {
        let curves = synthetic(0.3, 0.5, 1.0, 0.05, 5);
        assert!(
            observable_scaling(
                Observable::M2Frac,
                &curves[..2],
                10,
                1,
                (PeakBy::Parabola, Resampling::Seeds)
            )
            .is_none()
        );
    }
}
