//! The statistics of the paper's analysis, each small and tested on cases
//! computed by hand or on synthetic data: mean and standard error, the peak of
//! a parabola through the top points, least squares, logarithmic binning,
//! and the Clauset–Shalizi–Newman maximum-likelihood power law.

use crate::rng::{Purpose, Stream};

/// A standard normal deviate (Box–Muller) from `rng`: the noise of the
/// analysis's tests on synthetic data.
#[cfg(test)]
pub(crate) fn normal(rng: &mut Stream) -> f64 {
    let (u, v) = (rng.uniform().max(1e-300), rng.uniform());
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// How a bootstrap replicate redraws the runs of a curve (values at several
/// energies, each run one seed's).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Resampling {
    /// Seeds drawn with replacement from every seed the curve has, each
    /// drawn seed bringing its runs at every energy (the cluster bootstrap):
    /// a seed's lattice carries over from energy to energy
    /// (docs/scaling/HISTORY.md, "Seeds carry over"), so the seeds, not the runs,
    /// are the independent units.
    #[default]
    Seeds,
    /// At each energy its runs drawn with replacement, apart from the other
    /// energies' (the analysis's resampling before session 32, and the
    /// locating sweep's stop rule; the fit's stretch is found again on every
    /// replicate either way).
    Runs,
}

/// One bootstrap replicate's draw of a curve whose energy i has runs of
/// the seeds `seeds[i]`: per energy, the indices of its runs drawn (with
/// repeats), as `how` says. [`Resampling::Runs`]: at each energy in turn
/// as many indices as it has runs, each ⌊u n⌋. [`Resampling::Seeds`]: as
/// many seeds as the curve has distinct ones, drawn from them (sorted)
/// with replacement, each of an energy's runs taken as often as its seed
/// was drawn; a draw that leaves an energy without a run is drawn again
/// (after 100 such draws those energies take a draw of their own runs).
pub fn bootstrap_draws(seeds: &[Vec<u64>], how: Resampling, rng: &mut Stream) -> Vec<Vec<usize>> {
    let per_energy = |n: usize, rng: &mut Stream| -> Vec<usize> {
        (0..n)
            .map(|_| (rng.uniform() * n as f64) as usize)
            .collect()
    };
    if how == Resampling::Runs {
        return seeds.iter().map(|s| per_energy(s.len(), rng)).collect();
    }
    let mut all: Vec<u64> = seeds.iter().flatten().copied().collect();
    all.sort_unstable();
    all.dedup();
    let mut draw = Vec::new();
    for _ in 0..100 {
        let mut times = vec![0_usize; all.len()];
        for _ in 0..all.len() {
            times[(rng.uniform() * all.len() as f64) as usize] += 1;
        }
        draw = seeds
            .iter()
            .map(|s| {
                s.iter()
                    .enumerate()
                    .flat_map(|(i, seed)| {
                        let k = all.binary_search(seed).expect("a seed of the curve");
                        std::iter::repeat_n(i, times[k])
                    })
                    .collect::<Vec<usize>>()
            })
            .collect();
        if draw
            .iter()
            .zip(seeds)
            .all(|(d, s)| !d.is_empty() || s.is_empty())
        {
            return draw;
        }
    }
    for (d, s) in draw.iter_mut().zip(seeds) {
        if d.is_empty() {
            *d = per_energy(s.len(), rng);
        }
    }
    draw
}

/// Mean and standard error of the mean (0 for fewer than two values).
pub fn mean_stderr(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = x.iter().sum::<f64>() / n;
    if x.len() < 2 {
        return (m, 0.0);
    }
    let var = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// Least-squares line y = a + b x; returns (a, b, residual sum of squares).
pub fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let rss = x.iter().zip(y).map(|(u, v)| (v - a - b * u).powi(2)).sum();
    (a, b, rss)
}

/// Location of the maximum of `y(x)` (x ascending): the vertex of the parabola
/// through the largest point and its two neighbours (MODEL §1.12). At an end
/// of the grid, or if the three points are not concave, the grid maximum.
pub fn peak(x: &[f64], y: &[f64]) -> f64 {
    peak_point(x, y).0
}

/// The top of `y(x)` as [`peak`] locates it, (x, y): the parabola's vertex
/// and its value there, or the grid maximum where [`peak`] takes it.
pub fn peak_point(x: &[f64], y: &[f64]) -> (f64, f64) {
    let k = (0..y.len())
        .max_by(|&a, &b| y[a].total_cmp(&y[b]))
        .expect("non-empty");
    if k == 0 || k + 1 == y.len() {
        return (x[k], y[k]);
    }
    let (x0, x1, x2) = (x[k - 1], x[k], x[k + 1]);
    let (y0, y1, y2) = (y[k - 1], y[k], y[k + 1]);
    let denom = (x0 - x1) * (x0 - x2) * (x1 - x2);
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / denom;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / denom;
    if a >= 0.0 {
        return (x1, y1);
    }
    let c = y1 - a * x1 * x1 - b * x1;
    let xv = (-b / (2.0 * a)).clamp(x0, x2);
    (xv, (a * xv * xv + b * xv + c).max(y1))
}

/// Location of the maximum of `y(x)` (x ascending) that a plateau cannot
/// throw about: the centroid ∫x (y − h)₊ dx / ∫(y − h)₊ dx of the part of the
/// curve above h = `level` × max y, over the stretch around the grid maximum
/// where the curve stays above h. The curve is linear between the points.
///
/// On a sharp peak it is close to the maximum (exactly it on a symmetric
/// one). On a plateau, where noise moves the grid maximum among points equal
/// within their errors, it is the plateau's centre and moves little. A lower
/// `level` takes in more of the flanks: on a skewed peak it moves towards the
/// slow side. A stretch that reaches an end of the grid is cut there.
pub fn top_centre(x: &[f64], y: &[f64], level: f64) -> f64 {
    let k = (0..y.len())
        .max_by(|&a, &b| y[a].total_cmp(&y[b]))
        .expect("non-empty");
    let h = level * y[k];
    let (mut lo, mut hi) = (k, k);
    while lo > 0 && y[lo - 1] > h {
        lo -= 1;
    }
    while hi + 1 < y.len() && y[hi + 1] > h {
        hi += 1;
    }
    // Segments from the last point below h on each side (if any).
    let (first, last) = (lo.saturating_sub(1), (hi + 1).min(y.len() - 1));
    let (mut area, mut moment) = (0.0, 0.0);
    for i in first..last {
        let (a, b, fa, fb) = (x[i], x[i + 1], y[i] - h, y[i + 1] - h);
        // The part of the segment where y > h: f is linear, cut at its zero.
        let (a, fa) = if fa < 0.0 {
            (a + fa / (fa - fb) * (b - a), 0.0)
        } else {
            (a, fa)
        };
        let (b, fb) = if fb < 0.0 {
            (b - fb / (fb - fa) * (b - a), 0.0)
        } else {
            (b, fb)
        };
        if b > a && fa + fb > 0.0 {
            area += 0.5 * (fa + fb) * (b - a);
            moment += (b - a) / 6.0 * (a * (2.0 * fa + fb) + b * (fa + 2.0 * fb));
        }
    }
    if area > 0.0 { moment / area } else { x[k] }
}

/// The contiguous stretch `lo..=hi` of points around the grid maximum of
/// `y` above h = `level` × the maximum, bridging a single point that is
/// below h only within its standard error `se` (y_i + se_i > h) when the
/// point beyond it is above h again, so that one point's noise does not cut
/// the top short; the stretch's ends are always above h. Widened by whole
/// points to at least three (the side with the larger neighbour first) when
/// there are three points or more: the points [`fit_vertex`] fits.
pub fn top_stretch(y: &[f64], se: &[f64], level: f64) -> (usize, usize) {
    let k = (0..y.len())
        .max_by(|&a, &b| y[a].total_cmp(&y[b]))
        .expect("non-empty");
    let h = level * y[k];
    let above = |i: usize| y[i] > h;
    let bridged = |i: usize, beyond: Option<usize>| y[i] + se[i] > h && beyond.is_some_and(above);
    let (mut lo, mut hi) = (k, k);
    while lo > 0 {
        if above(lo - 1) {
            lo -= 1;
        } else if bridged(lo - 1, lo.checked_sub(2)) {
            lo -= 2;
        } else {
            break;
        }
    }
    let n = y.len();
    while hi + 1 < n {
        if above(hi + 1) {
            hi += 1;
        } else if bridged(hi + 1, (hi + 2 < n).then_some(hi + 2)) {
            hi += 2;
        } else {
            break;
        }
    }
    while hi - lo < 2 && hi - lo + 1 < y.len() {
        let left = if lo > 0 { y[lo - 1] } else { f64::NEG_INFINITY };
        let right = if hi + 1 < y.len() {
            y[hi + 1]
        } else {
            f64::NEG_INFINITY
        };
        if left >= right {
            lo -= 1;
        } else {
            hi += 1;
        }
    }
    (lo, hi)
}

/// Location of the maximum of `y(x)` (x ascending) from all the points of
/// the stretch `lo..=hi`: the vertex of the weighted least-squares parabola
/// y = a x² + b x + c through them, point i weighted by `w[i]` (the number
/// of runs its mean is of, so that every run counts once), clamped to
/// [x_lo, x_hi]. Where the parabola is not concave, or the stretch has
/// fewer than three points, the grid maximum within it.
///
/// Through exactly three points it is [`peak`]'s vertex. On a finely
/// sampled noisy top its error falls as 1/√(runs in the stretch), where the
/// three-point vertex's grows as the points close in (σ/h).
pub fn fit_vertex(x: &[f64], y: &[f64], w: &[f64], stretch: (usize, usize)) -> f64 {
    fit_peak_point(x, y, w, stretch).0
}

/// The top as [`fit_vertex`] locates it, (x, y): the vertex and the fitted
/// parabola's value there (the top smoothed over the stretch, which can lie
/// below the largest noisy mean), or the stretch's grid maximum (x_k, y_k)
/// where [`fit_vertex`] takes it.
pub fn fit_peak_point(x: &[f64], y: &[f64], w: &[f64], (lo, hi): (usize, usize)) -> (f64, f64) {
    let k = (lo..=hi)
        .max_by(|&a, &b| y[a].total_cmp(&y[b]))
        .expect("non-empty");
    if hi < lo + 2 {
        return (x[k], y[k]);
    }
    // Centred and scaled abscissa u = (x − x̄)/s keeps the normal equations
    // well conditioned whatever the units of x.
    let pts = lo..=hi;
    let sw: f64 = w[lo..=hi].iter().sum();
    let xm = pts.clone().map(|i| w[i] * x[i]).sum::<f64>() / sw;
    let s = (x[hi] - x[lo]) / 2.0;
    // Moments Σ w u^p (p = 0..4) and Σ w u^p y (p = 0..2).
    let (mut m, mut r) = ([0.0_f64; 5], [0.0_f64; 3]);
    for i in pts {
        let u = (x[i] - xm) / s;
        let mut up = 1.0;
        for p in 0..5 {
            m[p] += w[i] * up;
            if p < 3 {
                r[p] += w[i] * up * y[i];
            }
            up *= u;
        }
    }
    // Solve [m0 m1 m2; m1 m2 m3; m2 m3 m4] (c, b, a) = r by Cramer's rule.
    let det3 = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let mat = [[m[0], m[1], m[2]], [m[1], m[2], m[3]], [m[2], m[3], m[4]]];
    let d = det3(mat);
    let with = |col: usize| {
        let mut a = mat;
        for (row, rv) in a.iter_mut().zip(r) {
            row[col] = rv;
        }
        det3(a) / d
    };
    let (c, b, a) = (with(0), with(1), with(2));
    if d == 0.0 || !d.is_finite() || a >= 0.0 || !a.is_finite() || !b.is_finite() {
        return (x[k], y[k]);
    }
    let u = (-b / (2.0 * a)).clamp((x[lo] - xm) / s, (x[hi] - xm) / s);
    (xm + s * u, c + b * u + a * u * u)
}

/// The stretch of grid points around the maximum of `y` that the maximum
/// does not stand out from: the contiguous indices `lo..=hi` around the
/// grid maximum k with y_k − y_i ≤ √(se_i² + se_k²) (one combined standard
/// error). On a sharp peak it is k alone; on a flat top, where the grid
/// maximum is a tie decided by noise, it is the whole top, so the peak's
/// position is not pinned closer than x_lo … x_hi by these points.
pub fn top_within_errors(y: &[f64], se: &[f64]) -> (usize, usize) {
    let k = (0..y.len())
        .max_by(|&a, &b| y[a].total_cmp(&y[b]))
        .expect("non-empty");
    let tied = |i: usize| y[k] - y[i] <= (se[i] * se[i] + se[k] * se[k]).sqrt();
    let (mut lo, mut hi) = (k, k);
    while lo > 0 && tied(lo - 1) {
        lo -= 1;
    }
    while hi + 1 < y.len() && tied(hi + 1) {
        hi += 1;
    }
    (lo, hi)
}

/// Logarithmic bins of `values` (> 0): `per_decade` bins per decade from the
/// smallest value. Returns (geometric bin centre, density) with density
/// n_b /(N Δm_b), so that Σ density·Δm = 1 (∫F dm = 1), and the bin edges.
pub fn log_binned_density(values: &[f64], per_decade: usize) -> (Vec<(f64, f64)>, Vec<f64>) {
    let pos: Vec<f64> = values.iter().copied().filter(|v| *v > 0.0).collect();
    if pos.is_empty() {
        return (vec![], vec![]);
    }
    let lo = pos.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = pos.iter().copied().fold(0.0, f64::max);
    let w = 1.0 / per_decade as f64;
    // Edges 10^(log lo + k w); the last edge lies just above hi.
    let n_bins = (((hi / lo).log10() / w).floor() as usize + 1).max(1);
    let edges: Vec<f64> = (0..=n_bins)
        .map(|k| lo * 10f64.powf(k as f64 * w))
        .collect();
    let mut counts = vec![0usize; n_bins];
    for v in &pos {
        let k = (((v / lo).log10() / w).floor() as usize).min(n_bins - 1);
        counts[k] += 1;
    }
    let n = pos.len() as f64;
    let bins = (0..n_bins)
        .filter(|&k| counts[k] > 0)
        .map(|k| {
            (
                (edges[k] * edges[k + 1]).sqrt(),
                counts[k] as f64 / (n * (edges[k + 1] - edges[k])),
            )
        })
        .collect();
    (bins, edges)
}

/// Maximum-likelihood exponent of a continuous power law p(x) ∝ x^(−τ), x ≥ x_min:
/// τ̂ = 1 + n / Σ ln(x_i/x_min) (Clauset, Shalizi & Newman 2009, eq. 3.1).
pub fn power_law_mle(values: &[f64], x_min: f64) -> f64 {
    let tail: Vec<f64> = values.iter().copied().filter(|v| *v >= x_min).collect();
    let s: f64 = tail.iter().map(|v| (v / x_min).ln()).sum();
    1.0 + tail.len() as f64 / s
}

/// Kolmogorov–Smirnov distance between the tail x ≥ x_min and the fitted power law.
pub fn ks_distance(values: &[f64], x_min: f64, tau: f64) -> f64 {
    let mut tail: Vec<f64> = values.iter().copied().filter(|v| *v >= x_min).collect();
    tail.sort_by(f64::total_cmp);
    let n = tail.len() as f64;
    let mut d: f64 = 0.0;
    for (k, v) in tail.iter().enumerate() {
        let model = 1.0 - (v / x_min).powf(1.0 - tau);
        d = d
            .max((model - k as f64 / n).abs())
            .max((model - (k + 1) as f64 / n).abs());
    }
    d
}

/// Most x_min candidates tried by [`power_law_fit`].
const MAX_XMIN_CANDIDATES: usize = 200;

/// Power-law fit by CSN: x_min chosen among the distinct values (keeping at
/// least `min_tail` points; at most `MAX_XMIN_CANDIDATES` of them, evenly
/// spaced in rank) to minimise the KS distance. Returns (τ, x_min, KS, n_tail).
pub fn power_law_fit(values: &[f64], min_tail: usize) -> Option<(f64, f64, f64, usize)> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| *x > 0.0).collect();
    v.sort_by(f64::total_cmp);
    let mut cands = v.clone();
    cands.dedup();
    if cands.len() > MAX_XMIN_CANDIDATES {
        let n = cands.len();
        cands = (0..MAX_XMIN_CANDIDATES)
            .map(|k| cands[k * n / MAX_XMIN_CANDIDATES])
            .collect();
    }
    let mut best: Option<(f64, f64, f64, usize)> = None;
    for &x_min in &cands {
        let n_tail = v.len() - v.partition_point(|x| *x < x_min);
        if n_tail < min_tail.max(2) {
            break;
        }
        let tau = power_law_mle(&v, x_min);
        if !tau.is_finite() {
            continue;
        }
        let ks = ks_distance(&v, x_min, tau);
        if best.is_none_or(|b| ks < b.2) {
            best = Some((tau, x_min, ks, n_tail));
        }
    }
    best
}

/// A bootstrap interval: the `lo`/`hi` quantiles of `stat` over `resamples`
/// resamples (with replacement) of `data`, drawn from a fixed random stream.
pub fn bootstrap<T: Clone>(
    data: &[T],
    resamples: usize,
    seed: u64,
    lo: f64,
    hi: f64,
    stat: impl Fn(&[T]) -> Option<f64>,
) -> Option<(f64, f64)> {
    if data.is_empty() {
        return None;
    }
    let mut rng = Stream::new(seed, Purpose::Bootstrap);
    let mut vals = Vec::with_capacity(resamples);
    let mut sample = Vec::with_capacity(data.len());
    for _ in 0..resamples {
        sample.clear();
        for _ in 0..data.len() {
            sample.push(data[(rng.uniform() * data.len() as f64) as usize].clone());
        }
        if let Some(v) = stat(&sample)
            && v.is_finite()
        {
            vals.push(v);
        }
    }
    if vals.len() < resamples / 2 {
        return None;
    }
    vals.sort_by(f64::total_cmp);
    Some((quantile(&vals, lo)?, quantile(&vals, hi)?))
}

/// The `p`-quantile of `sorted` (ascending) by nearest rank:
/// `sorted[round(p (n − 1))]`; `None` when it is empty.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let last = sorted.len().checked_sub(1)?;
    sorted
        .get(((p * last as f64).round() as usize).min(last))
        .copied()
}

/// Wilcoxon's signed-rank test of paired differences `d` (two-sided): zeros
/// dropped, ties given their average rank, and the p-value the exact
/// permutation probability, over the 2ⁿ equally likely sign patterns, of a
/// signed-rank sum W⁺ at least as far from its mean n(n+1)/4 as observed
/// (exact with ties too: ranks ×2 are integers, counted by dynamic
/// programming). Returns (W⁺, p, number of non-zero pairs); p = 1 without any.
pub fn wilcoxon_signed_rank(d: &[f64]) -> (f64, f64, usize) {
    let mut a: Vec<(f64, bool)> = d
        .iter()
        .filter(|x| **x != 0.0)
        .map(|x| (x.abs(), *x > 0.0))
        .collect();
    let n = a.len();
    if n == 0 {
        return (0.0, 1.0, 0);
    }
    a.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Doubled average ranks: a tie group over positions i..j (1-based i+1..j)
    // has average rank (i + 1 + j)/2, doubled i + 1 + j.
    let mut rank2 = vec![0usize; n];
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && a[j].0 == a[i].0 {
            j += 1;
        }
        rank2[i..j].iter_mut().for_each(|r| *r = i + 1 + j);
        i = j;
    }
    let w2: usize = (0..n).filter(|&k| a[k].1).map(|k| rank2[k]).sum();
    let total: usize = rank2.iter().sum();
    // counts[s]: number of sign patterns with doubled W⁺ = s (as f64: up to 2ⁿ).
    let mut counts = vec![0.0f64; total + 1];
    counts[0] = 1.0;
    let mut reach = 0;
    for &r in &rank2 {
        for s in (0..=reach).rev() {
            if counts[s] > 0.0 {
                counts[s + r] += counts[s];
            }
        }
        reach += r;
    }
    // Twice the distance from the mean, in doubled units: |2 w2 − total|.
    let far = (2 * w2).abs_diff(total);
    let all: f64 = counts.iter().sum();
    let tail: f64 = counts
        .iter()
        .enumerate()
        .filter(|(s, _)| (2 * s).abs_diff(total) >= far)
        .map(|(_, c)| c)
        .sum();
    (w2 as f64 / 2.0, (tail / all).min(1.0), n)
}

/// Kolmogorov's limiting distribution, Q(λ) = P(√n_e D > λ) =
/// 2 Σ_{k≥1} (−1)^{k−1} exp(−2 k² λ²).
pub fn kolmogorov_q(lambda: f64) -> f64 {
    if lambda < 0.2 {
        return 1.0;
    }
    let mut sum = 0.0;
    for k in 1..=100 {
        let k = k as f64;
        let term = (-2.0 * k * k * lambda * lambda).exp();
        sum += if k as u64 % 2 == 1 { term } else { -term };
        if term < 1e-16 {
            break;
        }
    }
    (2.0 * sum).clamp(0.0, 1.0)
}

/// Two-sample Kolmogorov–Smirnov test: D = sup |F_a − F_b| of the empirical
/// distribution functions, p = Q((√n_e + 0.12 + 0.11/√n_e) D) with
/// n_e = n_a n_b/(n_a + n_b) (Stephens' approximation, as in Numerical
/// Recipes' `kstwo`; conservative with ties). Returns (D, p); (0, 1) if a
/// sample is empty.
pub fn ks_two_sample(a: &[f64], b: &[f64]) -> (f64, f64) {
    if a.is_empty() || b.is_empty() {
        return (0.0, 1.0);
    }
    let mut a = a.to_vec();
    let mut b = b.to_vec();
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let (mut i, mut j, mut d) = (0, 0, 0.0f64);
    while i < a.len() && j < b.len() {
        let x = a[i].min(b[j]);
        while i < a.len() && a[i] <= x {
            i += 1;
        }
        while j < b.len() && b[j] <= x {
            j += 1;
        }
        d = d.max((i as f64 / na - j as f64 / nb).abs());
    }
    let ne = (na * nb / (na + nb)).sqrt();
    (d, kolmogorov_q((ne + 0.12 + 0.11 / ne) * d))
}

/// Holm's step-down adjustment of p-values (family-wise error): the k-th
/// smallest p (k from 0) becomes max over the first k+1 of (m − k) p, capped
/// at 1, in the input order. Reject where the adjusted p ≤ α.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (k, &i) in order.iter().enumerate() {
        running = running.max(((m - k) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::approx_constant)] // 3.14 is a datum of scipy's example, not π
    fn wilcoxon_by_hand() {
        // Five positive differences: W⁺ = 15, the most extreme of 32 sign
        // patterns on either side: p = 2/32.
        let (w, p, n) = wilcoxon_signed_rank(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!((w, n), (15.0, 5));
        assert!((p - 2.0 / 32.0).abs() < 1e-15);
        // Zeros dropped; signs +,−,+ on ranks 1, 2, 3: W⁺ = 4 = the mean 3 + 1:
        // |W⁺ − 3| ≥ 1 for W⁺ ∈ {0,1,2,4,5,6}: 6 of the 8 patterns
        // (W⁺ = 3 twice: {3} and {1,2}).
        let (w, p, n) = wilcoxon_signed_rank(&[0.0, 0.1, -0.2, 0.3]);
        assert_eq!((w, n), (4.0, 3));
        assert!((p - 6.0 / 8.0).abs() < 1e-15, "{p}");
        // Ties: |d| = 1, 1 (ranks 1.5 each) and 2 (rank 3), all positive:
        // W⁺ = 6, its extreme 6 or 0 in 2 of the 8 patterns.
        let (w, p, _) = wilcoxon_signed_rank(&[1.0, 1.0, 2.0]);
        assert_eq!(w, 6.0);
        assert!((p - 0.25).abs() < 1e-15);
        // Balanced: p = 1; nothing: p = 1.
        assert_eq!(wilcoxon_signed_rank(&[1.0, -1.0]).1, 1.0);
        assert_eq!(wilcoxon_signed_rank(&[0.0, 0.0]), (0.0, 1.0, 0));
        // scipy.stats.wilcoxon([1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55,
        // 3.06, 1.30] − [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14,
        // 1.29]) gives p = 0.0390625 (exact: 20 of 512 patterns).
        let x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
        let y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
        let d: Vec<f64> = x.iter().zip(&y).map(|(a, b)| a - b).collect();
        let (_, p, _) = wilcoxon_signed_rank(&d);
        assert!((p - 0.0390625).abs() < 1e-12, "{p}");
    }

    #[test]
    fn kolmogorov_smirnov_and_holm_by_hand() {
        // The 5% critical value of Kolmogorov's distribution is 1.3581.
        assert!((kolmogorov_q(1.3581) - 0.05).abs() < 1e-4);
        assert!((kolmogorov_q(1.2238) - 0.10).abs() < 1e-4);
        let a: Vec<f64> = (0..200).map(|k| k as f64).collect();
        assert_eq!(ks_two_sample(&a, &a), (0.0, 1.0));
        // Shifted by half the range: D = 0.5, far beyond chance.
        let b: Vec<f64> = a.iter().map(|x| x + 100.0).collect();
        let (d, p) = ks_two_sample(&a, &b);
        assert!((d - 0.5).abs() < 1e-12 && p < 1e-10, "{d} {p}");
        // Interleaved samples: D = 1/200 (one step), p = 1.
        let c: Vec<f64> = a.iter().map(|x| x + 0.5).collect();
        let (d, p) = ks_two_sample(&a, &c);
        assert!((d - 0.005).abs() < 1e-12 && p > 0.99);
        // Holm: sorted 0.005·4, 0.01·3, 0.03·2, 0.04·1 → 0.02, 0.03, 0.06, 0.06.
        let adj = holm(&[0.01, 0.04, 0.03, 0.005]);
        let want = [0.03, 0.06, 0.06, 0.02];
        for (a, w) in adj.iter().zip(want) {
            assert!((a - w).abs() < 1e-15, "{adj:?}");
        }
    }

    #[test]
    fn quantile_by_nearest_rank() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&x, 0.0), Some(1.0));
        assert_eq!(quantile(&x, 0.5), Some(3.0));
        // p (n − 1) = 0.3 · 4 = 1.2 → rank 1.
        assert_eq!(quantile(&x, 0.3), Some(2.0));
        assert_eq!(quantile(&x, 1.0), Some(5.0));
        assert_eq!(quantile(&[], 0.5), None);
    }

    #[test]
    fn mean_and_standard_error_by_hand() {
        // 1, 2, 3, 4: mean 2.5, sample variance 5/3, stderr √(5/12).
        let (m, e) = mean_stderr(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        assert!((e - (5.0f64 / 12.0).sqrt()).abs() < 1e-15);
        assert_eq!(mean_stderr(&[7.0]), (7.0, 0.0));
    }

    #[test]
    fn line_through_exact_points() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y: Vec<f64> = x.iter().map(|v| 1.5 - 2.0 * v).collect();
        let (a, b, rss) = linear_fit(&x, &y);
        assert!((a - 1.5).abs() < 1e-14 && (b + 2.0).abs() < 1e-14 && rss < 1e-25);
    }

    #[test]
    fn peak_of_a_sampled_parabola_is_exact() {
        // y = −(x − 1.37)² on an uneven grid: the vertex is recovered exactly.
        let x = [0.5, 0.9, 1.2, 1.6, 2.5];
        let y: Vec<f64> = x.iter().map(|v| -(v - 1.37f64).powi(2)).collect();
        assert!((peak(&x, &y) - 1.37).abs() < 1e-12);
        // And its height: y = 3 − 2 (x − 1.37)² tops at 3.
        let y3: Vec<f64> = y.iter().map(|v| 3.0 + 2.0 * v).collect();
        let (xv, yv) = peak_point(&x, &y3);
        assert!(
            (xv - 1.37).abs() < 1e-12 && (yv - 3.0).abs() < 1e-12,
            "{xv} {yv}"
        );
        // A peaked but non-parabolic curve: close to its true maximum.
        let xs: Vec<f64> = (0..40).map(|k| 0.1 * k as f64).collect();
        let ys: Vec<f64> = xs
            .iter()
            .map(|v| 1.0 / (1.0 + ((v - 1.63) / 0.3f64).powi(2)))
            .collect();
        assert!((peak(&xs, &ys) - 1.63).abs() < 0.01);
        // Maximum at the end of the grid: the grid point.
        assert_eq!(peak(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]), 3.0);
    }

    #[test]
    fn top_centre_is_the_centroid_of_the_top() {
        // The triangle (0, 0), (1, 2), (3, 0): centroid x = (0 + 1 + 3)/3.
        let c = top_centre(&[0.0, 1.0, 3.0], &[0.0, 2.0, 0.0], 0.0);
        assert!((c - 4.0 / 3.0).abs() < 1e-12);
        // Cut at half maximum: the triangle (0.5, 0), (1, 1), (2.5, 0) above
        // y = 1, centroid (0.5 + 1 + 2.5)/3.
        let c = top_centre(&[0.0, 1.0, 4.0], &[0.0, 2.0, 0.0], 0.5);
        assert!((c - 4.0 / 3.0).abs() < 1e-12);
        // Only the stretch around the maximum counts: a second, lower bump
        // above h at x = 8 is left out.
        let c = top_centre(
            &[0.0, 1.0, 4.0, 7.0, 8.0, 9.0],
            &[0.0, 2.0, 0.0, 0.0, 1.8, 0.0],
            0.5,
        );
        assert!((c - 4.0 / 3.0).abs() < 1e-12);
        // A maximum at the end of the grid: the stretch is cut there. Above
        // h = 1, y − h is the triangle (0, 0), (0, 1), (1, 0): centroid 1/3.
        let c = top_centre(&[0.0, 1.0, 2.0], &[2.0, 1.0, 0.0], 0.5);
        assert!((c - 1.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn top_centre_stays_on_a_plateau_where_the_parabola_jumps() {
        // A flat top on [3, 7] with steep sides; noise of 0.01 lifts one
        // plateau point. The three-point parabola follows the lifted point
        // to within one grid step of it; the centre stays near 5.
        let x: Vec<f64> = (0..=10).map(f64::from).collect();
        for lifted in 3..=7 {
            let y: Vec<f64> = x
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let base = (1.0 - (v - 5.0).abs().max(2.0) + 2.0).max(0.0);
                    base + if i == lifted { 0.01 } else { 0.0 }
                })
                .collect();
            let c = top_centre(&x, &y, 0.75);
            assert!((c - 5.0).abs() < 0.1, "lifted {lifted}: centre {c}");
            assert!((peak(&x, &y) - lifted as f64).abs() < 0.5);
        }
    }

    #[test]
    fn fit_vertex_recovers_a_parabola_and_matches_the_three_point_one() {
        // Exact points of y = 3 − 2 (x − 1.37)² on an uneven grid, with any
        // weights: the vertex exactly, over any stretch of three or more.
        let x = [0.5, 0.9, 1.2, 1.6, 2.5, 3.0];
        let y: Vec<f64> = x
            .iter()
            .map(|v| 3.0 - 2.0 * (v - 1.37f64).powi(2))
            .collect();
        let w = [1.0, 5.0, 2.0, 7.0, 3.0, 1.0];
        for stretch in [(0, 5), (1, 3), (1, 4), (2, 4)] {
            let v = fit_vertex(&x, &y, &w, stretch);
            assert!((v - 1.37).abs() < 1e-10, "{stretch:?}: {v}");
            let (_, top) = fit_peak_point(&x, &y, &w, stretch);
            assert!((top - 3.0).abs() < 1e-10, "{stretch:?}: height {top}");
        }
        // Three noisy points: the three-point parabola's vertex, whatever
        // the weights (three points fix a parabola).
        let (x3, y3) = ([1.0e8, 1.4e8, 2.0e8], [0.15, 0.21, 0.18]);
        let v = fit_vertex(&x3, &y3, &[10.0, 80.0, 30.0], (0, 2));
        assert!(
            (v - peak(&x3, &y3)).abs() < 1e-6 * v,
            "{v} {}",
            peak(&x3, &y3)
        );
        // Not concave: the stretch's grid maximum.
        assert_eq!(fit_vertex(&x3, &[0.2, 0.1, 0.3], &[1.0; 3], (0, 2)), 2.0e8);
    }

    #[test]
    fn fit_vertex_weights_count_each_run_once() {
        // Five points at 0..4 of y = −(x − 2)², the one at x = 3 lifted by
        // 0.3. With equal weights the vertex is the equal-weight least-squares
        // parabola's, solved here independently (Gaussian elimination on the
        // uncentred normal equations); a weight of 1e6 at x = 3 pins the
        // parabola through that point and pulls the vertex further its way.
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let mut y: Vec<f64> = x.iter().map(|v| -(v - 2.0f64).powi(2)).collect();
        y[3] += 0.3;
        let even = fit_vertex(&x, &y, &[1.0; 5], (0, 4));
        let (a, b) = {
            let s = |p: i32| x.iter().map(|v| v.powi(p)).sum::<f64>();
            let t = |p: i32| x.iter().zip(&y).map(|(v, w)| v.powi(p) * w).sum::<f64>();
            let m = [[s(4), s(3), s(2)], [s(3), s(2), s(1)], [s(2), s(1), s(0)]];
            let r = [t(2), t(1), t(0)];
            // Gaussian elimination on this small system.
            let mut g = [[0.0; 4]; 3];
            for i in 0..3 {
                g[i][..3].copy_from_slice(&m[i]);
                g[i][3] = r[i];
            }
            for c in 0..3 {
                for rr in c + 1..3 {
                    let f = g[rr][c] / g[c][c];
                    for cc in c..4 {
                        g[rr][cc] -= f * g[c][cc];
                    }
                }
            }
            let cq = g[2][3] / g[2][2];
            let bq = (g[1][3] - g[1][2] * cq) / g[1][1];
            let aq = (g[0][3] - g[0][1] * bq - g[0][2] * cq) / g[0][0];
            (aq, bq)
        };
        assert!((even - (-b / (2.0 * a))).abs() < 1e-12, "{even}");
        let pinned = fit_vertex(&x, &y, &[1.0, 1.0, 1.0, 1e6, 1.0], (0, 4));
        assert!(even > 2.0 && pinned > even, "{even} {pinned}");
    }

    /// Runs resampled per energy are ⌊u n⌋ of the stream, energy after
    /// energy; seeds resampled keep a seed's runs together: a seed drawn k
    /// times brings k copies of its run at every energy that has it, and
    /// as many seeds are drawn as the curve has.
    #[test]
    fn bootstrap_draws_by_runs_and_by_seeds() {
        let seeds = vec![vec![1, 2, 3], vec![1, 2, 3, 4, 5], vec![3, 4]];
        let mut a = Stream::new(9, Purpose::Bootstrap);
        let mut b = Stream::new(9, Purpose::Bootstrap);
        let by_runs = bootstrap_draws(&seeds, Resampling::Runs, &mut a);
        for (d, s) in by_runs.iter().zip(&seeds) {
            let n = s.len();
            let expected: Vec<usize> = (0..n).map(|_| (b.uniform() * n as f64) as usize).collect();
            assert_eq!(*d, expected);
        }
        let mut rng = Stream::new(10, Purpose::Bootstrap);
        for _ in 0..200 {
            let draw = bootstrap_draws(&seeds, Resampling::Seeds, &mut rng);
            let mut times = std::collections::BTreeMap::new();
            for (d, s) in draw.iter().zip(&seeds) {
                assert!(!d.is_empty());
                for (i, seed) in s.iter().enumerate() {
                    let k = d.iter().filter(|&&j| j == i).count();
                    // The same multiplicity wherever the seed was run.
                    assert_eq!(*times.entry(*seed).or_insert(k), k, "{draw:?}");
                }
            }
            assert_eq!(times.values().sum::<usize>(), 5, "{draw:?}");
        }
        // One seed per energy: most draws leave an energy empty, and after
        // 100 of them those energies take a draw of their own runs.
        let single = vec![vec![1], vec![2], vec![3], vec![4], vec![5], vec![6]];
        for _ in 0..50 {
            let draw = bootstrap_draws(&single, Resampling::Seeds, &mut rng);
            assert!(
                draw.iter()
                    .all(|d| !d.is_empty() && d.iter().all(|&i| i == 0)),
                "{draw:?}"
            );
        }
    }

    #[test]
    fn top_stretch_by_hand() {
        // Above 0.5 × 0.2 = 0.1: indices 2..=4.
        let y = [0.01, 0.05, 0.15, 0.2, 0.12, 0.09, 0.11];
        assert_eq!(top_stretch(&y, &[0.0; 7], 0.5), (2, 4));
        // 0.09 ± 0.02 is above within its error and 0.11 beyond it is above:
        // the stretch goes on through it; 0.05 ± 0.02 on the other side is
        // not bridged (below within its error).
        let se = [0.02; 7];
        assert_eq!(top_stretch(&y, &se, 0.5), (2, 6));
        // A point above within its error at the grid's end, or before a
        // point below, is not taken: the ends are above h.
        let y = [0.01, 0.15, 0.2, 0.12, 0.09];
        assert_eq!(top_stretch(&y, &[0.02; 5], 0.5), (1, 3));
        let y = [0.01, 0.15, 0.2, 0.12, 0.09, 0.05];
        assert_eq!(top_stretch(&y, &[0.02; 6], 0.5), (1, 3));
        // A sharp peak alone above the level: widened to three points on
        // the side of the larger neighbour first.
        let y = [0.0, 0.02, 0.2, 0.05, 0.0];
        assert_eq!(top_stretch(&y, &[0.0; 5], 0.5), (1, 3));
        let y = [0.2, 0.05, 0.0];
        assert_eq!(top_stretch(&y, &[0.0; 3], 0.5), (0, 2));
    }

    #[test]
    fn top_within_errors_by_hand() {
        // Maximum 0.20 (se 0.01) at index 2. Index 1: 0.20 − 0.18 = 0.02 >
        // √(0.015² + 0.01²) = 0.018: outside. Index 3: 0.20 − 0.19 =
        // 0.01 ≤ √(0.01² + 0.01²) = 0.0141: inside. Index 4: 0.20 − 0.17 =
        // 0.03 ≤ √(0.03² + 0.01²) = 0.0316: inside. Index 5: 0.15 > 0.051,
        // outside; so index 6, tied with the maximum, is beyond the stretch.
        let y = [0.0, 0.18, 0.20, 0.19, 0.17, 0.05, 0.19];
        let se = [0.0, 0.015, 0.01, 0.01, 0.03, 0.05, 0.05];
        assert_eq!(top_within_errors(&y, &se), (2, 4));
        // Without errors only the maximum itself; equal values are ties.
        assert_eq!(top_within_errors(&[1.0, 3.0, 2.0], &[0.0; 3]), (1, 1));
        assert_eq!(top_within_errors(&[3.0, 3.0, 2.0], &[0.0; 3]), (0, 1));
    }

    #[test]
    fn log_binned_density_integrates_to_one() {
        let mut rng = Stream::new(5, Purpose::Bootstrap);
        let v: Vec<f64> = (0..5000).map(|_| 10f64.powf(4.0 * rng.uniform())).collect();
        let (bins, edges) = log_binned_density(&v, 5);
        let integral: f64 = bins
            .iter()
            .map(|(c, f)| {
                let k = edges
                    .windows(2)
                    .position(|e| e[0] <= *c && *c < e[1])
                    .unwrap();
                f * (edges[k + 1] - edges[k])
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-12, "{integral}");
        // Hand case: values 1, 1, 10 at 1 bin per decade: [1, 10) holds two, [10, 100) one.
        let (b, e) = log_binned_density(&[1.0, 1.0, 10.0], 1);
        assert_eq!(e, vec![1.0, 10.0, 100.0]);
        assert!(
            (b[0].1 - 2.0 / (3.0 * 9.0)).abs() < 1e-15
                && (b[1].1 - 1.0 / (3.0 * 90.0)).abs() < 1e-15
        );
    }

    /// Samples of p(x) ∝ x^(−τ), x ≥ 1, by inversion, below a small-x bump.
    fn synthetic(tau: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Stream::new(seed, Purpose::Bootstrap);
        let mut v: Vec<f64> = (0..n)
            .map(|_| (1.0 - rng.uniform()).powf(-1.0 / (tau - 1.0)))
            .collect();
        // Contamination below x_min = 1 that the KS choice of x_min must exclude.
        v.extend((0..n / 5).map(|_| 0.2 + 0.7 * rng.uniform()));
        v
    }

    #[test]
    fn mle_recovers_tau_within_its_interval() {
        for (tau, seed) in [(1.9, 11), (2.3, 12)] {
            let v = synthetic(tau, 10_000, seed);
            let (t, x_min, _, n_tail) = power_law_fit(&v, 50).unwrap();
            // The contamination below 1 is excluded; any x_min ≥ 1 is a pure power law.
            assert!(x_min >= 0.9, "x_min {x_min}");
            // CSN: standard error (τ − 1)/√n.
            let se = (t - 1.0) / (n_tail as f64).sqrt();
            assert!((t - tau).abs() < 3.0 * se, "τ {t} vs {tau} (σ {se})");
            let (lo, hi) = bootstrap(&v, 100, 3, 0.025, 0.975, |s| {
                power_law_fit(s, 50).map(|f| f.0)
            })
            .unwrap();
            assert!(lo <= tau && tau <= hi, "τ = {tau} outside [{lo}, {hi}]");
            assert!(hi - lo < 0.2, "[{lo}, {hi}]");
        }
    }

    #[test]
    fn bootstrap_of_the_mean_matches_the_standard_error() {
        let mut rng = Stream::new(8, Purpose::Bootstrap);
        let v: Vec<f64> = (0..400).map(|_| rng.uniform()).collect();
        let (m, se) = mean_stderr(&v);
        let (lo, hi) = bootstrap(&v, 2000, 1, 0.025, 0.975, |s| Some(mean_stderr(s).0)).unwrap();
        // ±1.96 σ, within bootstrap noise.
        assert!(((hi - lo) / (2.0 * 1.96 * se) - 1.0).abs() < 0.15);
        assert!(lo < m && m < hi);
    }
}
