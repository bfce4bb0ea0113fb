//! The largest time step the model allows (MODEL §1.14): the stability bound
//! of the integrator on a harmonic oscillator, and the highest natural
//! frequency ω_max of a built disc, so that Δt_crit = [`GEAR6_STABLE_OMEGA_DT`]
//! / ω_max for the 6-value Gear corrector and [`VERLET_STABLE_OMEGA_DT`] / ω_max
//! for velocity Verlet ([`stable_omega_dt`]).
//!
//! ω_max² is the largest eigenvalue of the mass-normalised stiffness matrix
//! M^{-1/2} K M^{-1/2} of the disc at t = 0, linearised about the rest state,
//! with M = m for x and y and M = J for φ. K is the sum, over every shared
//! side, of
//!
//! * the beam's 2D frame element (axial E_b A_b/l_0; bending and shear from
//!   k_b = E_b I_b/(l_0(1+Φ)), the same stiffness as [`crate::beam`]), and
//! * the contact of the two polygons pressed together along that side: the
//!   area law F = E_p h A_ov/L_c is, for a flat side, a bed of normal springs
//!   of stiffness E_p h/L_c per unit length (a Winkler foundation), whose
//!   stiffness matrix is ∫ g gᵀ ds over the side with g the side's normal
//!   approach per unit of each degree of freedom (exact by 2-point Gauss).
//!
//! The contact is counted as if every side were pressed at once, the
//! stiffest state the lattice reaches; contacts between polygons that were
//! not neighbours (fragments hitting each other) have contact lines no
//! longer than a side and are not counted. The eigenvalue comes from power
//! iteration (a sparse product per element, ~0.1 s at R = 30 cm), capped by
//! Gershgorin's bound max_a Σ_b |K_ab|/√(M_a M_b); for two equal squares
//! both give the axial mode 2(k_a + k_c)/m found by hand (`tests/timestep.rs`).

use crate::beam::Beams;
use crate::bodies::Bodies;
use crate::config::{Config, Integrator};
use glam::DVec2;

/// The 6-value Gear predictor–corrector with the velocity-dependent
/// coefficients c = (3/16, 251/360, 1, 11/18, 1/6, 1/60) is stable on
/// ẍ = −ω² x for ω Δt ≤ this (the spectral radius of one step's 6 × 6
/// amplification matrix is ≤ 1 below it, > 1 above). Found numerically for
/// our integrator by `gear6_stability_bound_is_found_numerically` (0.31297);
/// rounded down. Above it the growth is slow at first (an e-fold in ≈ 5·10⁴
/// steps at ω Δt = 0.4, 5·10³ at 0.5, 130 at 0.8), which is why a too-large
/// step can drift for a whole run before it blows up.
pub const GEAR6_STABLE_OMEGA_DT: f64 = 0.3129;

/// Velocity Verlet is stable on ẍ = −ω² x for ω Δt < 2 (one step is a 2 × 2
/// map of x, v with trace 2 − (ω Δt)² and determinant 1: eigenvalues on the
/// unit circle while |trace| < 2). `verlet_stability_bound_is_found_numerically`
/// finds it from our own half kicks and drift; at 2 itself the eigenvalues
/// meet at −1 and the amplitude grows linearly, above it exponentially
/// (a factor 4 per step at 2.5): unlike Gear's, a step past Verlet's
/// bound fails within tens of steps, not a run. Damping evaluated at the
/// extrapolated velocity lowers the bound by ≈ 4ζ (0.4% at the disc's
/// ζ = 0.002).
pub const VERLET_STABLE_OMEGA_DT: f64 = 2.0;

/// The ω Δt bound of `integrator` on a harmonic oscillator.
pub fn stable_omega_dt(integrator: Integrator) -> f64 {
    match integrator {
        Integrator::Gear => GEAR6_STABLE_OMEGA_DT,
        Integrator::Verlet => VERLET_STABLE_OMEGA_DT,
    }
}

/// The critical time step of a built disc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalStep {
    /// Gershgorin bound on the highest natural frequency ω_max (rad/s).
    pub omega_max: f64,
    /// The polygon whose degree of freedom attains it.
    pub polygon: usize,
    /// Δt_crit = [`stable_omega_dt`] / ω_max (s), for the configured integrator.
    pub time_step: f64,
}

/// Δt_crit of the polygons `bodies` joined by `beams` (all sides at t = 0,
/// intact or not), with the contact modulus of `cfg`: ω_max is the largest
/// eigenvalue of M^{-1/2} K M^{-1/2} by [`POWER_ITERATIONS`] power
/// iterations (its Rayleigh quotient, which approaches it from below),
/// never above the Gershgorin bound.
pub fn critical_step(bodies: &Bodies, beams: &Beams, cfg: &Config) -> CriticalStep {
    let disc = MassStiffness::assemble(bodies, beams, cfg);
    let (_, polygon) = disc.gershgorin();
    let omega_max = disc.largest_eigenvalue().sqrt();
    CriticalStep {
        omega_max,
        polygon,
        time_step: stable_omega_dt(cfg.integrator) / omega_max,
    }
}

/// Power iterations for ω_max²: enough for the Rayleigh quotient to settle
/// to ~1e-3 on the paper's discs (a test compares 2× as many).
pub const POWER_ITERATIONS: usize = 300;

/// The linearised disc: one 6 × 6 element per shared side (beam plus
/// pressed contact) and M^{-1/2} per degree of freedom.
struct MassStiffness {
    /// 1/√M per DOF (M = m for x, y; J for φ).
    inv_sqrt_mass: Vec<f64>,
    /// Per element: its two polygons and K.
    elements: Vec<(usize, usize, Stiffness)>,
}

impl MassStiffness {
    fn assemble(bodies: &Bodies, beams: &Beams, cfg: &Config) -> MassStiffness {
        let inv_sqrt_mass = (0..3 * bodies.len())
            .map(|d| {
                let m = if d % 3 == 2 {
                    bodies.inertia[d / 3]
                } else {
                    bodies.mass[d / 3]
                };
                1.0 / m.sqrt()
            })
            .collect();
        let elements = (0..beams.len())
            .map(|b| {
                let k = side_stiffness(bodies, beams, b, cfg, true);
                (beams.i[b] as usize, beams.j[b] as usize, k)
            })
            .collect();
        MassStiffness {
            inv_sqrt_mass,
            elements,
        }
    }

    fn dofs(i: usize, j: usize) -> [usize; 6] {
        [3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2]
    }

    /// Gershgorin's upper bound on the largest eigenvalue (rad²/s²), the
    /// largest absolute row sum, and the polygon of that row.
    fn gershgorin(&self) -> (f64, usize) {
        let s = &self.inv_sqrt_mass;
        let mut rows = vec![0.0; s.len()];
        for &(i, j, ref k) in &self.elements {
            let dofs = Self::dofs(i, j);
            for (p, &dp) in dofs.iter().enumerate() {
                for (q, &dq) in dofs.iter().enumerate() {
                    rows[dp] += k[p][q].abs() * s[dp] * s[dq];
                }
            }
        }
        let (worst, bound) =
            rows.iter().enumerate().fold(
                (0, 0.0),
                |best, (d, &r)| if r > best.1 { (d, r) } else { best },
            );
        (bound, worst / 3)
    }

    /// y = M^{-1/2} K M^{-1/2} x, element by element in id order.
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let s = &self.inv_sqrt_mass;
        y.iter_mut().for_each(|v| *v = 0.0);
        for &(i, j, ref k) in &self.elements {
            let dofs = Self::dofs(i, j);
            let u: [f64; 6] = dofs.map(|d| s[d] * x[d]);
            for (p, &dp) in dofs.iter().enumerate() {
                y[dp] += s[dp] * (0..6).map(|q| k[p][q] * u[q]).sum::<f64>();
            }
        }
    }

    /// The largest eigenvalue (rad²/s²): the best Rayleigh quotient of
    /// [`POWER_ITERATIONS`] power iterations from a fixed start vector with
    /// a component along every mode, capped by [`Self::gershgorin`].
    fn largest_eigenvalue(&self) -> f64 {
        self.largest_eigenvalue_after(POWER_ITERATIONS)
    }

    fn largest_eigenvalue_after(&self, iterations: usize) -> f64 {
        let n = self.inv_sqrt_mass.len();
        // Deterministic, irregular start: fractional parts of d·φ (golden ratio).
        let mut x: Vec<f64> = (0..n)
            .map(|d| (d as f64 * 0.618_033_988_749_895).fract() - 0.5)
            .collect();
        let mut y = vec![0.0; n];
        let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let scale = norm(&x);
        x.iter_mut().for_each(|a| *a /= scale);
        let mut best: f64 = 0.0;
        for _ in 0..iterations {
            self.apply(&x, &mut y);
            let rayleigh: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
            best = best.max(rayleigh);
            let scale = norm(&y);
            if scale == 0.0 {
                break;
            }
            for (a, b) in x.iter_mut().zip(&y) {
                *a = b / scale;
            }
        }
        best.min(self.gershgorin().0)
    }
}

/// A 6 × 6 stiffness matrix over (x_i, y_i, φ_i, x_j, y_j, φ_j).
pub(crate) type Stiffness = [[f64; 6]; 6];

/// The element of shared side `b`: its beam's frame element, plus its
/// contact bed when the side is `pressed`.
pub(crate) fn side_stiffness(
    bodies: &Bodies,
    beams: &Beams,
    b: usize,
    cfg: &Config,
    pressed: bool,
) -> Stiffness {
    let mut k = beam_stiffness(beams, b);
    if pressed {
        let bed = side_contact_stiffness(bodies, beams, b, cfg);
        for (row, add) in k.iter_mut().zip(&bed) {
            for (x, y) in row.iter_mut().zip(add) {
                *x += y;
            }
        }
    }
    k
}

/// The beam's frame element in world axes (dyne/cm, dyne, dyne cm): in its
/// own axes (u along e_0, v across, θ) the axial block k_a[1 −1; −1 1] on u
/// and k_b [12/l², 6/l, −12/l², 6/l; 6/l, 4+Φ, −6/l, 2−Φ; …] on (v_i, θ_i,
/// v_j, θ_j), the second derivatives of U_b of [`Beams::energy`].
fn beam_stiffness(beams: &Beams, b: usize) -> Stiffness {
    let (l, ka, kb, phi) = (beams.l0[b], beams.k_axial[b], beams.k_bend[b], beams.phi[b]);
    let (e, n) = (beams.e0[b], beams.e0[b].perp());
    // Local (u_i, v_i, θ_i, u_j, v_j, θ_j).
    let kv = 12.0 * kb / (l * l);
    let kvt = 6.0 * kb / l;
    let local: Stiffness = [
        [ka, 0.0, 0.0, -ka, 0.0, 0.0],
        [0.0, kv, kvt, 0.0, -kv, kvt],
        [0.0, kvt, (4.0 + phi) * kb, 0.0, -kvt, (2.0 - phi) * kb],
        [-ka, 0.0, 0.0, ka, 0.0, 0.0],
        [0.0, -kv, -kvt, 0.0, kv, -kvt],
        [0.0, kvt, (2.0 - phi) * kb, 0.0, -kvt, (4.0 + phi) * kb],
    ];
    // Local coordinate p = Σ_a T[p][a] · global a: u = e·(x, y), v = n·(x, y).
    let mut t = [[0.0; 6]; 6];
    for node in [0, 3] {
        t[node][node] = e.x;
        t[node][node + 1] = e.y;
        t[node + 1][node] = n.x;
        t[node + 1][node + 1] = n.y;
        t[node + 2][node + 2] = 1.0;
    }
    let mut k = [[0.0; 6]; 6];
    for a in 0..6 {
        for c in 0..6 {
            let mut s = 0.0;
            for p in 0..6 {
                for q in 0..6 {
                    s += t[p][a] * local[p][q] * t[q][c];
                }
            }
            k[a][c] = s;
        }
    }
    k
}

/// The contact of the beam's two polygons pressed along their shared side,
/// linearised: normal springs of E_p h/L_c per unit length over the side,
/// L_c = 2 r_i r_j/(r_i + r_j) (MODEL §1.7). K = (E_p h/L_c) ∫ g gᵀ ds, where
/// g·(dofs) is the normal approach of the two faces at the side's point s.
fn side_contact_stiffness(bodies: &Bodies, beams: &Beams, b: usize, cfg: &Config) -> Stiffness {
    let (i, j) = (beams.i[b] as usize, beams.j[b] as usize);
    let [a, c] = beams.side[b];
    let (ri, rj) = (bodies.radius_eq[i], bodies.radius_eq[j]);
    let l_c = 2.0 * ri * rj / (ri + rj);
    let per_length = cfg.grain_modulus * cfg.thickness / l_c;
    let along = c - a;
    let width = along.length();
    let mut normal = along.perp() / width;
    if normal.dot(bodies.x0[j] - bodies.x0[i]) < 0.0 {
        normal = -normal;
    }
    let mut k = [[0.0; 6]; 6];
    // 2-point Gauss on [0, 1]: exact for the quadratic g gᵀ.
    let offset = 0.5 / 3f64.sqrt();
    for s in [0.5 - offset, 0.5 + offset] {
        let p = a + along * s;
        // A rotation φ moves the point at r from the centre by φ r⊥.
        let turn = |x: DVec2| normal.dot((p - x).perp());
        let g = [
            -normal.x,
            -normal.y,
            -turn(bodies.x0[i]),
            normal.x,
            normal.y,
            turn(bodies.x0[j]),
        ];
        for (row, gp) in k.iter_mut().zip(&g) {
            for (x, gq) in row.iter_mut().zip(&g) {
                *x += 0.5 * width * per_length * gp * gq;
            }
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::{
        GEAR_POSITION_ONLY, GEAR_VELOCITY_DEPENDENT, Gear, verlet_drift_dofs, verlet_kick_dofs,
    };

    /// One velocity Verlet step of ẍ = −ω² x − 2ζω ẋ with Δt = 1 (h = ω Δt),
    /// through the integrator's own half kicks and drift; the damping takes
    /// the velocity the drift extrapolates, as the contacts do.
    fn verlet_step(g: &mut Gear, h: f64, zeta: f64) {
        let mut rate = [0.0];
        let mut r = g.r.each_mut().map(|v| v.as_mut_slice());
        verlet_drift_dofs(1.0, &mut r, &mut rate);
        let f = -h * h * r[0][0] - 2.0 * zeta * h * rate[0];
        verlet_kick_dofs(1.0, &mut r, &[1.0], &[f]);
    }

    /// The matrix of one Verlet step on (r0, r1, r2), embedded in 6 × 6
    /// (r3…r5 unused: zero rows and columns).
    fn verlet_amplification(h: f64, zeta: f64) -> [[f64; 6]; 6] {
        matrix_of_step(3, GEAR_VELOCITY_DEPENDENT, |g| verlet_step(g, h, zeta))
    }

    #[test]
    fn verlet_stability_bound_is_found_numerically() {
        let rho = |h: f64, zeta: f64| log_spectral_radius(verlet_amplification(h, zeta));
        // ln ρ ≤ 1e-12, not 0: at the bound two eigenvalues meet on the unit
        // circle, and Gelfand's formula resolves ln ρ = 0 only to ~1e-13.
        let bound = |zeta: f64| largest_stable(|h| rho(h, zeta), (0.2, 3.0), 1e-12, 1e-7);
        let undamped = bound(0.0);
        assert!(
            (undamped - 2.0).abs() < 1e-5,
            "ω Δt bound of Verlet: {undamped}"
        );
        assert!(VERLET_STABLE_OMEGA_DT - undamped < 1e-5);
        // Stable on the whole of (0, 2): no unstable island.
        for k in 1..=60 {
            assert!(rho(undamped * k as f64 / 61.0, 0.0) <= 1e-12);
        }
        // Past it the growth is fast: a factor 4 per step at 2.5 (λ² + 4.25 λ + 1 = 0).
        assert!(
            (rho(2.5, 0.0) - 4f64.ln()).abs() < 1e-9,
            "{}",
            rho(2.5, 0.0)
        );
        // Damping at the extrapolated velocity lowers the bound by ≈ 4ζ
        // (measured 1.9216 at ζ = 0.02): 0.4% at the disc's ζ = 0.002,
        // inside the margin every "auto" step below 1 leaves.
        for zeta in [0.002, 0.02] {
            let b = bound(zeta);
            assert!(b < 2.0 && b > 2.0 - 5.0 * zeta, "bound {b} at ζ = {zeta}");
        }
    }

    /// Verlet's bound by direct integration: at 0.95 of it an oscillation
    /// keeps its amplitude (to the scheme's bounded energy error, which at
    /// ω Δt = 1.9 is large but does not grow) over 2·10⁵ steps; at 2.05 it
    /// has grown by orders of magnitude within 100 steps.
    #[test]
    fn verlet_oscillator_amplitude_obeys_the_bound() {
        let amplitude = |h: f64, steps: usize| {
            let mut g = unit_oscillator(h);
            let (mut early, mut late): (f64, f64) = (0.0, 0.0);
            for s in 0..steps {
                verlet_step(&mut g, h, 0.0);
                let a = g.r[0][0].abs();
                if s < 100 {
                    early = early.max(a);
                } else if s >= steps - 100 {
                    late = late.max(a);
                }
            }
            (early, late)
        };
        let (early, late) = amplitude(0.95 * VERLET_STABLE_OMEGA_DT, 200_000);
        // The peak of x over 100 steps samples the (aliased) oscillation: the
        // same envelope at the start and the end, to round-off's drift.
        assert!(
            early > 0.99 && (late / early - 1.0).abs() < 1e-3,
            "{early} {late}"
        );
        let (_, grown) = amplitude(2.05, 200);
        assert!(grown > 1e6, "amplitude {grown}");
    }

    /// One Gear step of ẍ = −ω² x with Δt = 1 (so ω = h = ω Δt), through the
    /// integrator's own predictor and corrector.
    fn step(g: &mut Gear, h: f64) {
        g.predict();
        let f = -h * h * g.r[0][0];
        g.correct(&[f]);
    }

    /// The 6 × 6 matrix of one step on the unscaled (r0 … r5), column by
    /// column: the step applied to each unit vector (the step is linear).
    fn amplification(h: f64, c: [f64; 6]) -> [[f64; 6]; 6] {
        matrix_of_step(6, c, |g| step(g, h))
    }

    /// The matrix of the linear one-step map `step` on the first `dofs`
    /// derivatives of one DOF (Gear coefficients `c`), column by column: the
    /// step applied to each unit vector; the other rows and columns are 0.
    fn matrix_of_step(dofs: usize, c: [f64; 6], step: impl Fn(&mut Gear)) -> [[f64; 6]; 6] {
        let mut a = [[0.0; 6]; 6];
        for col in 0..dofs {
            let mut g = Gear::new(vec![0.0], vec![0.0], vec![1.0], 1.0, c);
            g.r[col][0] = 1.0;
            step(&mut g);
            for row in 0..dofs {
                a[row][col] = g.r[row][0];
            }
        }
        a
    }

    /// ẍ = −h² x at x = 1, v = 0 (Δt = 1), its acceleration set.
    fn unit_oscillator(h: f64) -> Gear {
        let mut g = Gear::new(
            vec![1.0],
            vec![0.0],
            vec![1.0],
            1.0,
            GEAR_VELOCITY_DEPENDENT,
        );
        g.r[2][0] = -h * h;
        g
    }

    /// The largest h in `range` with ln ρ(h) ≤ `slack`, by bisection to
    /// `tol`; the range's ends must be stable and unstable.
    fn largest_stable(
        log_rho: impl Fn(f64) -> f64,
        (mut lo, mut hi): (f64, f64),
        slack: f64,
        tol: f64,
    ) -> f64 {
        assert!(log_rho(lo) <= slack && log_rho(hi) > slack);
        while hi - lo > tol {
            let mid = 0.5 * (lo + hi);
            if log_rho(mid) <= slack {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    fn product(a: &[[f64; 6]; 6], b: &[[f64; 6]; 6]) -> [[f64; 6]; 6] {
        let mut p = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                p[i][j] = (0..6).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        p
    }

    /// ln of the spectral radius by Gelfand's formula, ρ = lim ‖Aⁿ‖^{1/n}:
    /// 48 squarings (n = 2⁴⁸), each renormalised, resolve ln ρ to ~1e-13.
    fn log_spectral_radius(a: [[f64; 6]; 6]) -> f64 {
        let norm = |m: &[[f64; 6]; 6]| m.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
        let (mut m, mut log_norm, mut power) = (a, 0.0, 1.0);
        for _ in 0..48 {
            let s = norm(&m);
            m.iter_mut().flatten().for_each(|x| *x /= s);
            log_norm += s.ln() / power;
            m = product(&m, &m);
            power *= 2.0;
        }
        log_norm + norm(&m).ln() / power
    }

    /// The largest ω Δt in [0.2, 1] with spectral radius ≤ 1, by bisection.
    fn stability_bound(c: [f64; 6]) -> f64 {
        largest_stable(
            |h| log_spectral_radius(amplification(h, c)),
            (0.2, 1.0),
            0.0,
            1e-6,
        )
    }

    #[test]
    fn gear6_stability_bound_is_found_numerically() {
        let bound = stability_bound(GEAR_VELOCITY_DEPENDENT);
        assert!(
            (bound - 0.31297).abs() < 1e-4,
            "ω Δt bound of our corrector: {bound}"
        );
        assert!(GEAR6_STABLE_OMEGA_DT <= bound && bound - GEAR6_STABLE_OMEGA_DT < 1e-3);
        // Stable on the whole of (0, bound]: a scan finds no unstable island.
        for k in 1..=60 {
            let h = bound * k as f64 / 60.0;
            assert!(log_spectral_radius(amplification(h, GEAR_VELOCITY_DEPENDENT)) <= 1e-13);
        }
        // The position-only coefficients (c0 = 3/20) are a different scheme,
        // already (slowly) growing at ω Δt = 0.25: the bound belongs to ours.
        assert!(log_spectral_radius(amplification(0.25, GEAR_POSITION_ONLY)) > 1e-9);
    }

    /// The bound, checked by direct integration: below it an oscillation
    /// keeps its amplitude over 2·10⁵ steps; at 0.5 it grows as the spectral
    /// radius says (an e-fold in ≈ 5,400 steps).
    #[test]
    fn oscillator_amplitude_obeys_the_bound() {
        let amplitude = |h: f64, steps: usize| {
            let mut g = unit_oscillator(h);
            let mut peak: f64 = 0.0;
            for s in 0..steps {
                step(&mut g, h);
                if s >= steps - 100 {
                    let energy = g.r[0][0] * g.r[0][0] * h * h + g.r[1][0] * g.r[1][0];
                    peak = peak.max(energy.sqrt() / h);
                }
            }
            peak
        };
        assert!(amplitude(0.95 * GEAR6_STABLE_OMEGA_DT, 200_000) < 1.01);
        let grown = amplitude(0.5, 20_000);
        let predicted =
            (20_000.0 * log_spectral_radius(amplification(0.5, GEAR_VELOCITY_DEPENDENT))).exp();
        assert!(grown > 10.0, "amplitude {grown}");
        assert!(
            (grown / predicted).ln().abs() < 1.0,
            "{grown} vs {predicted}"
        );
    }
}
