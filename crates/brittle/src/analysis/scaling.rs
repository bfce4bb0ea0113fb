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
//! Every interval is a bootstrap over seeds: at each radius and energy the
//! runs are drawn with replacement, and every quantity (shapes, both power
//! laws, the collapse) is measured again on the same replicate, so the
//! intervals of exponents carry the scatter of all radii at once.

use super::Interval;
use super::stats::{self, linear_fit, mean_stderr, peak_point};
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
    /// R (cm).
    pub radius: f64,
    /// Specific energies e = E_0/m̄_tot (erg/g), ascending.
    pub e: Vec<f64>,
    /// The runs' values at each energy (one per seed).
    pub samples: Vec<Vec<f64>>,
}

impl SizeCurve {
    /// The mean and standard error at each energy.
    pub fn means(&self) -> (Vec<f64>, Vec<f64>) {
        self.samples.iter().map(|s| mean_stderr(s)).unzip()
    }

    /// A bootstrap replicate: at each energy its runs drawn with replacement.
    fn resample(&self, rng: &mut Stream) -> SizeCurve {
        let samples = self
            .samples
            .iter()
            .map(|s| {
                (0..s.len())
                    .map(|_| s[(rng.uniform() * s.len() as f64) as usize])
                    .collect()
            })
            .collect();
        SizeCurve {
            samples,
            ..self.clone()
        }
    }
}

/// Draws for a bootstrap replicate of curves made of the same runs: at each
/// energy of `c`, as many run indices drawn with replacement as it has runs.
fn draws(c: &SizeCurve, rng: &mut Stream) -> Vec<Vec<usize>> {
    c.samples
        .iter()
        .map(|s| {
            (0..s.len())
                .map(|_| (rng.uniform() * s.len() as f64) as usize)
                .collect()
        })
        .collect()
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
    /// Per radius, ascending: (R in cm, the value with its interval).
    pub per_radius: Vec<(f64, Interval)>,
    /// value ∝ R^s.
    pub law: Option<PowerLaw>,
}

/// The mean of `value` at the peak of `peak` (the three-point parabola's
/// position on the mean curve), radius by radius, curves of the same runs
/// (one per radius, the same energies and runs in the same order), and its
/// power law; intervals from `resamples` replicates in which both curves
/// are redrawn with the same runs (replicate k from its own stream of
/// `seed`). `None` for fewer than [`MIN_RADII`] curves.
pub fn at_critical(
    peak: &[SizeCurve],
    value: &[SizeCurve],
    resamples: usize,
    seed: u64,
    by: PeakBy,
) -> Option<AtCritical> {
    if peak.len() < MIN_RADII || peak.len() != value.len() {
        return None;
    }
    let stretches: Vec<(usize, usize)> = peak.iter().map(fit_stretch).collect();
    let read = |p: &[SizeCurve], v: &[SizeCurve]| -> Vec<(f64, f64)> {
        p.iter()
            .zip(v)
            .zip(&stretches)
            .map(|((p, v), &s)| (p.radius, v.mean_at(curve_peak_shape(p, by, s).position)))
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
                    let d = draws(p, &mut rng);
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

/// The peak of `curve` located as `by` says; for the fit, over `stretch`
/// (the data's [`fit_stretch`], kept for its bootstrap replicates).
pub fn curve_peak_shape(curve: &SizeCurve, by: PeakBy, stretch: (usize, usize)) -> PeakShape {
    let (y, _) = curve.means();
    match by {
        PeakBy::Parabola => peak_shape(&curve.e, &y),
        PeakBy::Fit => {
            let ln_e: Vec<f64> = curve.e.iter().map(|e| e.ln()).collect();
            let runs: Vec<f64> = curve.samples.iter().map(|s| s.len() as f64).collect();
            let (ln_position, height) = stats::fit_peak_point(&ln_e, &y, &runs, stretch);
            shape_at(&curve.e, &y, ln_position.exp(), height)
        }
    }
}

/// The stretch of `curve`'s top the fit takes ([`stats::top_stretch`] at
/// [`super::FIT_LEVEL`]).
pub fn fit_stretch(curve: &SizeCurve) -> (usize, usize) {
    let (y, se) = curve.means();
    stats::top_stretch(&y, &se, super::FIT_LEVEL)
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
    let (mut lo, mut hi) = (at(best.saturating_sub(1)), at((best + 1).min(N - 1)));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if fit(c).2 <= fit(d).2 {
            hi = d;
        } else {
            lo = c;
        }
    }
    let theta = 0.5 * (lo + hi);
    let (e_inf, amplitude, _) = fit(theta);
    let edge = best == 0 || best == N - 1;
    Some((e_inf, amplitude, theta, edge))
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
/// edge of the box). From `start` if given (a bootstrap replicate starts
/// from the data's optimum), otherwise from the best point of a
/// [`GRID`]³ grid over the box; then Nelder–Mead. `None` if no point tried
/// overlaps the curves.
fn best_collapse(windows: &[Window], start: Option<[f64; 3]>) -> Option<Optimum> {
    let es = windows.iter().flat_map(|w| w.1.iter().map(|p| p.0));
    let (e_lo, e_hi) = es.fold((f64::MAX, f64::MIN), |(l, h), e| (l.min(e), h.max(e)));
    let full = [(-A_MAX, A_MAX), (B_MIN, B_MAX), (e_lo, e_hi)];
    let f = |p: [f64; 3]| spread(windows, p[0], p[1], p[2]).map(|s| s.0);
    let x0 = match start {
        Some(p) => std::array::from_fn(|d| p[d].clamp(full[d].0, full[d].1)),
        None => {
            let at = |d: usize, i: usize| {
                full[d].0 + (full[d].1 - full[d].0) * i as f64 / (GRID - 1) as f64
            };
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
            best?.0
        }
    };
    let (p, _) = nelder_mead(&f, x0, full, 0.5 / (GRID - 1) as f64);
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
}

/// The peak of one observable at one radius, with bootstrap intervals.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RadiusPeak {
    /// R (cm).
    pub radius: f64,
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
enum Search {
    /// Not at all (the data had none).
    Skip,
    /// Over the whole box ([`best_collapse`] with no start): the data.
    Box,
    /// From (a, b, e_c): a bootstrap replicate, from the data's optimum.
    From([f64; 3]),
}

/// The shapes (located as `by` says, the fit over `stretches`), power laws
/// and the collapse of `curves` (searched as `search` says).
fn measure(
    curves: &[SizeCurve],
    search: Search,
    by: PeakBy,
    stretches: &[(usize, usize)],
) -> Measured {
    let shapes: Vec<PeakShape> = curves
        .iter()
        .zip(stretches)
        .map(|(c, &s)| curve_peak_shape(c, by, s))
        .collect();
    let radii = curves.iter().map(|c| c.radius);
    let heights: Vec<(f64, f64)> = radii.clone().zip(shapes.iter().map(|s| s.height)).collect();
    let widths: Vec<(f64, f64)> = radii
        .zip(shapes.iter())
        .filter_map(|(r, s)| s.fwhm.map(|w| (r, w)))
        .collect();
    let windows: Vec<_> = curves
        .iter()
        .map(|c| (c.radius, collapse_window(c).1))
        .collect();
    let positions: Vec<(f64, f64)> = curves
        .iter()
        .zip(&shapes)
        .map(|(c, s)| (c.radius, s.position))
        .collect();
    Measured {
        height: power_law_line(&heights),
        width: power_law_line(&widths),
        shift: shift_line(&positions),
        collapse: match search {
            Search::Skip => None,
            Search::Box => best_collapse(&windows, None),
            Search::From(p) => best_collapse(&windows, Some(p)),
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
    name: &'static str,
    curves: &[SizeCurve],
    resamples: usize,
    seed: u64,
    by: PeakBy,
) -> Option<ObservableScaling> {
    if curves.len() < MIN_RADII || curves.iter().any(|c| c.e.is_empty()) {
        return None;
    }
    let stretches: Vec<(usize, usize)> = curves.iter().map(fit_stretch).collect();
    let data = measure(curves, Search::Box, by, &stretches);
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
            let rep: Vec<SizeCurve> = curves.iter().map(|c| c.resample(&mut rng)).collect();
            measure(&rep, start, by, &stretches)
        })
        .collect();
    let per_radius = curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let s = data.shapes[i];
            RadiusPeak {
                radius: c.radius,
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
        name,
        per_radius,
        height_law: law(data.height, |m| m.height, curves.len()),
        width_law: law(data.width, |m| m.width, n_widths),
        shift_law,
        collapse,
    })
}

/// The finite-size scaling of a sweep ([`crate::analysis::Analysis::finite_size`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FiniteSize {
    /// Radii (cm), ascending.
    pub radii: Vec<f64>,
    /// How each curve's peak is located ([`PeakBy`]).
    pub peak_by: PeakBy,
    /// m_2/m_tot (1).
    pub m2_frac: ObservableScaling,
    /// M2/M1 (g).
    pub m2_over_m1: ObservableScaling,
    /// m_max/m_tot at each radius's peak of m_2/m_tot, ∝ R^{−β/ν}.
    pub m_max_at_ec: Option<AtCritical>,
    /// τ at each radius's E_c (the grid energy nearest it), by each of the
    /// analysis's three estimators.
    pub tau: Vec<TauAtSize>,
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
/// grid point, (X, Y) = ((e − e_c^∞) R^b, mean R^a) inside the stretch the
/// fit used ([`collapse_window`]), `None` outside it.
pub fn collapsed(curves: &[SizeCurve], c: &Collapse) -> Collapsed {
    curves
        .iter()
        .map(|curve| {
            let window = collapse_window(curve).0;
            let (ra, rb) = (curve.radius.powf(c.a.value), curve.radius.powf(c.b.value));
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

    /// A standard normal deviate (Box–Muller) from the analysis stream.
    fn normal(rng: &mut Stream) -> f64 {
        let (u, v) = (rng.uniform().max(1e-300), rng.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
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
        SizeCurve {
            radius: r,
            e,
            samples,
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
        let fs = observable_scaling("m2_frac", &curves, 100, 1, PeakBy::Parabola).unwrap();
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
        let again = one
            .install(|| observable_scaling("m2_frac", &curves, 100, 1, PeakBy::Parabola).unwrap());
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
        let fs = observable_scaling("m2_frac", &curves, 20, 1, PeakBy::Parabola).unwrap();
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
            let fs = observable_scaling("m2_frac", &curves, 100, 3, by).unwrap();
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
        let at = at_critical(&peaks, &values, 100, 2, PeakBy::Parabola).unwrap();
        let s = at.law.unwrap().exponent;
        assert!(
            s.lo.unwrap() <= -beta_nu && -beta_nu <= s.hi.unwrap(),
            "{s:?}"
        );
        assert_eq!(at.per_radius.len(), peaks.len());
        assert!(at_critical(&peaks[..2], &values[..2], 10, 2, PeakBy::Parabola).is_none());
    }

    #[test]
    fn too_few_radii_give_no_scaling() {
        let curves = synthetic(0.3, 0.5, 1.0, 0.05, 5);
        assert!(observable_scaling("m2_frac", &curves[..2], 10, 1, PeakBy::Parabola).is_none());
    }
}
