//! The time integrators over a flat array of degrees of freedom: for polygon
//! k, entries 3k, 3k+1, 3k+2 are x, y (cm) and φ (rad). Two schemes share one
//! state, the derivatives `r[0..6]` of every DOF ([`Gear`]):
//!
//! * the 6-value (5th-order) Gear predictor–corrector (MODEL §1.8), the
//!   paper's: [`predict_dofs`] and [`correct_dofs`], all six derivatives;
//! * velocity Verlet (`integrator = "verlet"`): [`verlet_drift_dofs`] and
//!   [`verlet_kick_dofs`], which use r0 = x, r1 = v, r2 = a = F/m and leave
//!   r3…r5 at zero.
//!
//! Both are plain loops over arrays, each DOF on its own (rotation in 2D is
//! one angle, so φ is integrated exactly as x and y are).

/// Corrector coefficients for forces that depend on velocity (damping,
/// friction): c0 = 3/16, then 251/360, 1, 11/18, 1/6, 1/60 \[SRC:6,7\].
pub const GEAR_VELOCITY_DEPENDENT: [f64; 6] = [
    3.0 / 16.0,
    251.0 / 360.0,
    1.0,
    11.0 / 18.0,
    1.0 / 6.0,
    1.0 / 60.0,
];
/// Corrector coefficients for position-only forces: c0 = 3/20.
pub const GEAR_POSITION_ONLY: [f64; 6] = [
    3.0 / 20.0,
    251.0 / 360.0,
    1.0,
    11.0 / 18.0,
    1.0 / 6.0,
    1.0 / 60.0,
];

/// Magnitude below which the corrector sets the derivatives r2…r5 to zero
/// (cm/s^k for translations, rad/s^k for rotations, k = 2…5).
///
/// A polygon that flies free (no beam, no contact) keeps r2 = 0 exactly, while
/// its r3…r5 decay through the Gear corrector's spurious modes into the
/// subnormal floats (below 2.2e-308) and stall there: in the paper run, 3–6%
/// of the degrees of freedom from 1 ms on. Every operation on a subnormal
/// takes a microcode assist on x86, ~100× a normal one: 220 such degrees of
/// freedom make predictor + corrector 9× slower (170 µs against 18 µs per
/// step at R = 20). Values this small add nothing to r0 and r1, which are
/// 200+ orders of magnitude larger, and only r0 and r1 enter the forces; so
/// the cut leaves the motion bit for bit as it was
/// (`tiny_derivatives_do_not_move_a_free_body`), and with values ≥ 1e-250
/// every product of the predictor and corrector stays a normal float for
/// Δt ≥ 1e-11 s.
pub const DERIVATIVE_FLOOR: f64 = 1e-250;

/// `x`, or 0 if |x| < [`DERIVATIVE_FLOOR`].
#[inline(always)]
fn floor_tiny(x: f64) -> f64 {
    if x.abs() < DERIVATIVE_FLOOR { 0.0 } else { x }
}

/// Gear state: `r[k][d]` is the k-th time derivative (unscaled) of DOF d.
#[derive(Clone, Debug)]
pub struct Gear {
    /// Derivatives 0..=5 of every DOF.
    pub r: [Vec<f64>; 6],
    /// 1/m for translations, 1/J for rotations.
    pub inv_mass: Vec<f64>,
    /// Time step Δt (s).
    pub dt: f64,
    /// Corrector coefficients c0..c5.
    pub c: [f64; 6],
}

impl Gear {
    /// Gear state with positions `x` and velocities `v`; higher derivatives zero
    /// (the unstressed disc has r2 = 0 at t = 0; call [`Gear::set_acceleration`]
    /// otherwise).
    pub fn new(x: Vec<f64>, v: Vec<f64>, inv_mass: Vec<f64>, dt: f64, c: [f64; 6]) -> Gear {
        let n = x.len();
        assert!(v.len() == n && inv_mass.len() == n);
        Gear {
            r: [x, v, vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            inv_mass,
            dt,
            c,
        }
    }

    /// Number of degrees of freedom.
    pub fn len(&self) -> usize {
        self.r[0].len()
    }

    /// Whether there are no degrees of freedom.
    pub fn is_empty(&self) -> bool {
        self.r[0].is_empty()
    }

    /// Set r2 = F/m from the initial forces.
    pub fn set_acceleration(&mut self, force: &[f64]) {
        for d in 0..self.len() {
            self.r[2][d] = force[d] * self.inv_mass[d];
        }
    }

    /// Predictor: Taylor series of every derivative to 5th order.
    #[inline(never)]
    pub fn predict(&mut self) {
        predict_dofs(self.dt, &mut self.r.each_mut().map(|v| v.as_mut_slice()));
    }

    /// Corrector with the forces (dyne) and torques (dyne cm) evaluated at the
    /// predicted state (see [`correct_dofs`]).
    #[inline(never)]
    pub fn correct(&mut self, force: &[f64]) {
        let mut r = self.r.each_mut().map(|v| v.as_mut_slice());
        correct_dofs(self.dt, &self.c, &mut r, &self.inv_mass, force);
    }
}

/// The derivatives 0..=5 of a range of degrees of freedom (one slice each,
/// all of the same length): what one thread predicts and corrects.
pub type Derivatives<'a> = [&'a mut [f64]; 6];

/// Split `r` at DOF `at`: the first `at` of each derivative, and the rest.
pub fn split_derivatives(r: Derivatives<'_>, at: usize) -> (Derivatives<'_>, Derivatives<'_>) {
    let [a, b, c, d, e, f] = r.map(|s| s.split_at_mut(at));
    (
        [a.0, b.0, c.0, d.0, e.0, f.0],
        [a.1, b.1, c.1, d.1, e.1, f.1],
    )
}

/// Predictor on the DOFs of `r`: Taylor series of every derivative to 5th
/// order over Δt = `dt` (s). Each DOF on its own, so any split of the DOFs
/// gives the same bits.
#[inline(never)] // a stage of the step: keep it visible in profiles
pub fn predict_dofs(dt: f64, r: &mut Derivatives<'_>) {
    // Powers by explicit products, not `powi` (whose precision Rust leaves
    // unspecified): the same bits on every platform.
    let dt2 = dt * dt;
    let dt4 = dt2 * dt2;
    let (c2, c3, c4, c5) = (dt2 / 2.0, dt * dt2 / 6.0, dt4 / 24.0, dt * dt4 / 120.0);
    let [r0, r1, r2, r3, r4, r5] = r;
    for d in 0..r0.len() {
        let (a1, a2, a3, a4, a5) = (r1[d], r2[d], r3[d], r4[d], r5[d]);
        r0[d] += dt * a1 + c2 * a2 + c3 * a3 + c4 * a4 + c5 * a5;
        r1[d] = a1 + dt * a2 + c2 * a3 + c3 * a4 + c4 * a5;
        r2[d] = a2 + dt * a3 + c2 * a4 + c3 * a5;
        r3[d] = a3 + dt * a4 + c2 * a5;
        r4[d] = a4 + dt * a5;
    }
}

/// Corrector on the DOFs of `r`, with coefficients `c` and the forces
/// (dyne) and torques (dyne cm) `force` at the predicted state, `inv_mass`
/// 1/m or 1/J of each DOF: Δa = F/m − r2p, r_k += c_k (Δt²/2) k!/Δt^k Δa;
/// then r2…r5 below [`DERIVATIVE_FLOOR`] are set to 0. Each DOF on its own.
#[inline(never)] // a stage of the step: keep it visible in profiles
pub fn correct_dofs(
    dt: f64,
    c: &[f64; 6],
    r: &mut Derivatives<'_>,
    inv_mass: &[f64],
    force: &[f64],
) {
    let k0 = c[0] * dt * dt / 2.0;
    let k1 = c[1] * dt / 2.0;
    let k2 = c[2];
    let k3 = c[3] * 3.0 / dt;
    let k4 = c[4] * 12.0 / (dt * dt);
    let k5 = c[5] * 60.0 / (dt * dt * dt);
    let [r0, r1, r2, r3, r4, r5] = r;
    for d in 0..r0.len() {
        let da = force[d] * inv_mass[d] - r2[d];
        r0[d] += k0 * da;
        r1[d] += k1 * da;
        r2[d] = floor_tiny(r2[d] + k2 * da);
        r3[d] = floor_tiny(r3[d] + k3 * da);
        r4[d] = floor_tiny(r4[d] + k4 * da);
        r5[d] = floor_tiny(r5[d] + k5 * da);
    }
}

/// Velocity Verlet's first half on the DOFs of `r` over Δt = `dt` (s): the
/// half kick v_{n+½} = v_n + (Δt/2) a_n and the drift
/// x_{n+1} = x_n + Δt v_{n+½}, with a_n = r2 (F/m of the last step). `rate`
/// (one per DOF) gets v_n + Δt a_n, the velocity extrapolated to the step's
/// end, at which the velocity-dependent forces (normal damping, tangential
/// damping and friction) and the contact power are evaluated: first order
/// in Δt, where v_{n+½} (LAMMPS' choice) is off by (Δt/2) a. Each DOF on
/// its own.
#[inline(never)] // a stage of the step: keep it visible in profiles
pub fn verlet_drift_dofs(dt: f64, r: &mut Derivatives<'_>, rate: &mut [f64]) {
    let half = 0.5 * dt;
    let [r0, r1, r2, ..] = r;
    for (((x, v), &a), rate) in r0.iter_mut().zip(r1.iter_mut()).zip(r2.iter()).zip(rate) {
        let v_half = *v + half * a;
        *x += dt * v_half;
        *v = v_half;
        *rate = v_half + half * a;
    }
}

/// Velocity Verlet's second half on the DOFs of `r`: a_{n+1} = F/m from the
/// forces (dyne) and torques (dyne cm) `force` at x_{n+1}, and the half kick
/// v_{n+1} = v_{n+½} + (Δt/2) a_{n+1}; `inv_mass` is 1/m or 1/J of each DOF.
/// Each DOF on its own.
#[inline(never)] // a stage of the step: keep it visible in profiles
pub fn verlet_kick_dofs(dt: f64, r: &mut Derivatives<'_>, inv_mass: &[f64], force: &[f64]) {
    let half = 0.5 * dt;
    let [_, r1, r2, ..] = r;
    for (((v, a), &f), &inv) in r1.iter_mut().zip(r2.iter_mut()).zip(force).zip(inv_mass) {
        *a = f * inv;
        *v += half * *a;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator ẍ = −ω² x, x(0) = 1, v(0) = 0, integrated for `steps`;
    /// returns the maximum error against cos ωt.
    fn oscillator_error(steps_per_period: usize, periods: usize) -> f64 {
        let omega = 2.0 * std::f64::consts::PI; // period 1 s
        let dt = 1.0 / steps_per_period as f64;
        let mut g = Gear::new(vec![1.0], vec![0.0], vec![1.0], dt, GEAR_POSITION_ONLY);
        g.set_acceleration(&[-omega * omega]);
        // Exact higher derivatives at t = 0 so the start does not dominate the error.
        g.r[3][0] = 0.0;
        g.r[4][0] = omega.powi(4);
        g.r[5][0] = 0.0;
        let mut err: f64 = 0.0;
        for s in 1..=steps_per_period * periods {
            g.predict();
            let f = -omega * omega * g.r[0][0];
            g.correct(&[f]);
            let t = s as f64 * dt;
            err = err.max((g.r[0][0] - (omega * t).cos()).abs());
        }
        err
    }

    #[test]
    fn tiny_derivatives_do_not_move_a_free_body() {
        // x, y, φ of a free polygon from the paper run at 20,000 steps, with
        // the subnormal r3, r4 and tiny r5 it had, against the same body with
        // r3…r5 = 0. The tiny ones are set to 0 by the first corrector, and
        // positions and velocities stay bit-identical over 10,000 steps.
        let x = vec![
            -6.1081567241679595,
            -2.5902102888153746,
            5.281743728579376e-3,
        ];
        let v = vec![
            -4.1587835168890386e1,
            -5.987520811414579e1,
            4.990498305820703,
        ];
        let new = || {
            Gear::new(
                x.clone(),
                v.clone(),
                vec![1.0; 3],
                1e-7,
                GEAR_VELOCITY_DEPENDENT,
            )
        };
        let (mut tiny, mut zero) = (new(), new());
        tiny.r[3] = vec![-1.018889e-317, 3.5611397e-317, 7.336777e-317];
        tiny.r[4] = vec![
            1.7606487944783e-310,
            5.6647280180863e-310,
            7.71949819366124e-310,
        ];
        tiny.r[5] = vec![
            1.81487659682268e-303,
            2.955797241917926e-303,
            2.982589461369306e-303,
        ];
        let free = [0.0; 3];
        for step in 0..10_000 {
            for g in [&mut tiny, &mut zero] {
                g.predict();
                g.correct(&free);
            }
            assert!(
                tiny.r[2..].iter().flatten().all(|&r| r == 0.0),
                "step {step}"
            );
            assert_eq!(tiny.r[0], zero.r[0]);
            assert_eq!(tiny.r[1], zero.r[1]);
        }
        // Above the floor nothing is cut: a 1e-200 cm/s³ jerk survives.
        let mut g = new();
        g.r[3][0] = 1e-200;
        g.predict();
        g.correct(&free);
        assert!(g.r[3][0] != 0.0);
    }

    #[test]
    fn harmonic_oscillator_over_1e5_steps() {
        // 1000 steps per period for 100 periods (1e5 steps): close to the
        // paper's resolution of the stiffest contact (≈ 950 steps per period).
        let err = oscillator_error(1000, 100);
        eprintln!("max error over 1e5 steps: {err:e}");
        // Measured 1.7e-12; phase error grows linearly, so 1e-10 leaves room
        // for round-off; a fourth-order scheme would give ~(2π/1000)⁴ per radian, ~1e-6 here.
        assert!(err < 1e-10, "max error {err}");
    }

    #[test]
    fn error_falls_at_the_schemes_order() {
        // Global error over a fixed time span as Δt halves.
        let e1 = oscillator_error(50, 10);
        let e2 = oscillator_error(100, 10);
        let e3 = oscillator_error(200, 10);
        let p1 = (e1 / e2).log2();
        let p2 = (e2 / e3).log2();
        eprintln!("observed orders {p1:.2} {p2:.2}");
        // The scheme is fifth order; on this linear problem it shows 6.0.
        assert!(
            p1 > 4.8 && p2 > 4.8,
            "orders {p1} {p2} (errors {e1} {e2} {e3})"
        );
    }

    #[test]
    fn velocity_dependent_coefficients_on_a_damped_oscillator() {
        // ẍ = −ω²x − 2ζω ẋ, underdamped; exact solution known.
        let (omega, zeta) = (2.0 * std::f64::consts::PI, 0.1);
        let dt = 1e-3;
        let mut g = Gear::new(vec![1.0], vec![0.0], vec![1.0], dt, GEAR_VELOCITY_DEPENDENT);
        g.set_acceleration(&[-omega * omega]);
        // Exact higher derivatives at t = 0, from differentiating the ODE.
        let (w, z) = (omega, zeta);
        g.r[3][0] = 2.0 * z * w.powi(3);
        g.r[4][0] = w.powi(4) * (1.0 - 4.0 * z * z);
        g.r[5][0] = w.powi(5) * (8.0 * z.powi(3) - 4.0 * z);
        let wd = omega * (1.0f64 - zeta * zeta).sqrt();
        let mut err: f64 = 0.0;
        for s in 1..=5000 {
            g.predict();
            let f = -omega * omega * g.r[0][0] - 2.0 * zeta * omega * g.r[1][0];
            g.correct(&[f]);
            let t = s as f64 * dt;
            let exact =
                (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin());
            err = err.max((g.r[0][0] - exact).abs());
        }
        eprintln!("damped oscillator max error {err:e}");
        // Same resolution as the undamped case (1000 steps per period): measured 1.3e-12.
        assert!(err < 1e-10, "{err}");
    }
}
