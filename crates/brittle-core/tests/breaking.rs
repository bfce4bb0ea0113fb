//! The breaking rule inside the time step (MODEL §1.6), on two bonded squares.

use crate::common::{bonded_squares, small_impact};
use brittle_core::beam::BreakMode;
use brittle_core::config::{BreakMoment, CompressionBreaking, Config, ProjectileMass};
use brittle_core::sim::{BreakEvent, Simulation};

/// Two bonded squares at rest, with polygon 1 displaced along the beam by
/// `strain`·l_0 and polygon 0 turned by `theta`.
fn pair(cfg: &Config, strain: f64, theta: f64) -> Simulation {
    let cfg = Config {
        projectile_mass: ProjectileMass::Shells,
        projectile_shells: 0,
        ..cfg.clone()
    };
    let mut sim = Simulation::with_lattice(&cfg, bonded_squares()).unwrap();
    let mut saved = sim.save();
    saved.r[1].fill(0.0);
    saved.r[0][3] += strain * 1.0;
    saved.r[0][2] = theta;
    sim.restore(saved).unwrap();
    sim
}

#[test]
fn pulled_past_strain_max_breaks_in_that_step() {
    let cfg = Config::default();
    let mut sim = pair(&cfg, 1.02 * cfg.strain_max, 0.0);
    sim.step();
    assert_eq!(sim.breaks().len(), 1);
    let e = sim.breaks()[0];
    assert_eq!(e.mode, BreakMode::Stretching);
    assert_eq!(e.time, sim.time_step());
    // U_b = ½ (E_b d h / l0) (ε l0)², to the step's tiny motion.
    let expect = 0.5 * cfg.beam_modulus * (1.02 * cfg.strain_max).powi(2);
    assert!(
        (e.energy - expect).abs() < 1e-3 * expect,
        "{} vs {expect}",
        e.energy
    );
    assert_eq!(sim.ledger().cracking, e.energy);
    // Just below the threshold nothing breaks.
    let mut sim = pair(&cfg, 0.98 * cfg.strain_max, 0.0);
    sim.step();
    assert!(sim.breaks().is_empty());
}

#[test]
fn broken_beam_never_acts_again() {
    let cfg = Config::default();
    let mut sim = pair(&cfg, 1.1 * cfg.strain_max, 0.0);
    sim.step();
    assert!(!sim.beams().intact[0]);
    // The beam's pull before its break sets the squares moving towards each
    // other: while their facing sides (unit squares, side by side along x)
    // are apart, no beam and no contact act, so no acceleration at all.
    let mut apart = 0;
    for _ in 0..100 {
        sim.step();
        let gap = sim.position(1).0.x - sim.position(0).0.x - 1.0;
        if gap <= 0.0 {
            break;
        }
        assert!(sim.gear().r[2].iter().all(|&a| a == 0.0), "gap {gap} cm");
        apart += 1;
    }
    assert!(apart >= 20, "the squares met after {apart} steps");
    assert_eq!(sim.breaks().len(), 1);
}

#[test]
fn bent_past_theta_max_breaks() {
    let cfg = Config::default();
    let mut sim = pair(&cfg, 0.0, 1.05 * cfg.theta_max);
    sim.step();
    assert_eq!(sim.breaks().len(), 1);
    assert_eq!(sim.breaks()[0].mode, BreakMode::Bending);
    let mut sim = pair(&cfg, 0.0, 0.95 * cfg.theta_max);
    sim.step();
    assert!(sim.breaks().is_empty());
}

#[test]
fn compressed_and_bent_follows_the_chosen_reading() {
    let literal = Config::default();
    let mut sim = pair(&literal, -0.01, 1.5 * literal.theta_max);
    sim.step();
    assert!(
        sim.breaks().is_empty(),
        "reading (a): compressed beams never break"
    );
    let bending = Config {
        compression_breaking: CompressionBreaking::Bending,
        ..Config::default()
    };
    let mut sim = pair(&bending, -0.01, 1.5 * bending.theta_max);
    sim.step();
    assert_eq!(sim.breaks().len(), 1);
    assert_eq!(sim.breaks()[0].mode, BreakMode::Bending);
}

#[test]
fn breaking_off_keeps_every_beam() {
    let cfg = Config {
        breaking: false,
        ..Config::default()
    };
    let mut sim = pair(&cfg, 2.0 * cfg.strain_max, 0.0);
    sim.step();
    assert!(sim.breaks().is_empty() && sim.beams().intact[0]);
}

/// A beam whose rule crosses 1 inside a step breaks at the step end nearest
/// the crossing: at the end of the step if it crosses within half a step
/// after it, else at the next one. Testing step ends alone broke it on
/// average Δt/2 late, loaded past the rule, which made E_d's bias linear in
/// Δt (docs/TIMESTEP.md).
#[test]
fn a_beam_breaks_at_the_step_end_nearest_its_crossing() {
    let dt = 1e-6;
    let cfg = Config {
        damping_ratio: 0.0,
        time_step: brittle_core::config::TimeStep::Fixed(dt),
        ..Config::default()
    };
    // The ends part at 1000 cm/s: the strain grows by 1e-3 a step (l_0 = 1 cm),
    // slowed by the beam's pull by ≈ 2% over two steps.
    let per_step = 1000.0 * dt;
    for (fraction, breaks_at) in [(0.3, 1), (0.7, 2)] {
        let strain0 = cfg.strain_max - (1.0 + fraction) * per_step;
        let mut sim = pair(&cfg, strain0, 0.0);
        sim.set_velocities(&[-500.0, 0.0, 0.0, 500.0, 0.0, 0.0])
            .unwrap();
        let mut step = 0;
        while sim.breaks().is_empty() {
            sim.step();
            step += 1;
            assert!(step < 5, "no break");
        }
        assert_eq!(
            step, breaks_at,
            "crossing {fraction} of a step after step 1"
        );
        assert_eq!(sim.breaks()[0].time, breaks_at as f64 * dt);
    }
}

/// Under `break_moment = "crossing"` the beam breaks at the rule's crossing
/// itself, and books the energy it holds there. Two unit squares (5 g each,
/// axial stiffness E_b d h / l_0 = 1e9 dyn/cm, ω = √(k/μ) = 2e4 rad/s) part
/// from a strain just below ε_max at 1000 cm/s: their extension is
/// δ(t) = δ_0 cos ωt + (v/ω) sin ωt, so t_c solves δ(t_c) = ε_max l_0 and the
/// energy there is ½ k (ε_max l_0)². The bisection follows the step end's
/// rates and accelerations, so t_c is found to O(u³) (|u| ≤ Δt/2, ω Δt =
/// 0.02) beside Verlet's own trajectory error (measured 1.3e-4 Δt), and the
/// energy booked is the one at t_c to O((ω u)³) ≈ 1e-6 (measured 2e-7). The
/// nearest step end is off by 0.3 Δt and 2% in energy (both rejected);
/// following the rates alone, by ≈ 6e-4 Δt and 4e-5 (the ½ J²/m of the
/// impulse), which the energy bound rejects. The ledger bound checks that the
/// kinetic energy the impulse changed is the one booked.
#[test]
fn under_crossing_a_beam_breaks_at_its_crossing_with_its_energy_there() {
    let dt = 1e-6;
    let cfg = Config {
        damping_ratio: 0.0,
        time_step: brittle_core::config::TimeStep::Fixed(dt),
        break_moment: BreakMoment::Crossing,
        ..Config::default()
    };
    let (k, mu, v) = (cfg.beam_modulus, 2.5, 1000.0);
    let omega: f64 = (k / mu).sqrt();
    let per_step = v * dt;
    let threshold_energy = 0.5 * k * cfg.strain_max.powi(2);
    for fraction in [0.3, 0.7] {
        let strain0 = cfg.strain_max - (1.0 + fraction) * per_step;
        let amplitude = strain0.hypot(v / omega);
        let phase = (v / omega).atan2(strain0);
        let t_c = (phase - (cfg.strain_max / amplitude).acos()) / omega;
        let mut sim = pair(&cfg, strain0, 0.0);
        // Parting at ±v/2, with the beam's pull k δ_0 as Verlet's a_0 (the
        // fixture's r2 is the unstrained pair's zero, a half kick lost).
        let mut saved = sim.save();
        let pull = k * strain0 / 5.0;
        (saved.r[1][0], saved.r[1][3]) = (-0.5 * v, 0.5 * v);
        (saved.r[2][0], saved.r[2][3]) = (pull, -pull);
        sim.restore(saved).unwrap();
        let e0 = sim.energy_balance().kinetic + sim.energy_balance().beam_elastic;
        for _ in 0..4 {
            sim.step();
        }
        assert_eq!(sim.breaks().len(), 1, "crossing {fraction}");
        let e = sim.breaks()[0];
        eprintln!(
            "crossing {fraction}: t {:e} s vs {t_c:e}; energy {:e} vs {threshold_energy:e}",
            e.time, e.energy
        );
        assert!((e.time - t_c).abs() < 1e-3 * dt, "{} vs {t_c}", e.time);
        assert!(
            (e.energy - threshold_energy).abs() < 1e-5 * threshold_energy,
            "{} vs {threshold_energy}",
            e.energy
        );
        // The impulse back to t_c and the energy booked balance exactly: what
        // is left is Verlet's own energy error while the beam acted, within
        // (ω Δt)²/4 of the energy (the modified energy of the harmonic
        // oscillator). The energy at t_c booked without the impulse would
        // miss k ε_max v u ≈ 9e3 erg, 50 × that.
        let b = sim.energy_balance();
        let error = b.kinetic + b.beam_elastic + b.cracking - e0;
        assert!(
            error.abs() < 0.25 * (omega * dt).powi(2) * e0,
            "ledger error {error} erg of {e0}"
        );
    }
}

/// Under `break_moment = "crossing"` an impact (R = 6 cm, 1,500 steps at
/// the default step, dozens of breaks) is bit-identical on one and two
/// threads: the crossings are found beam by beam in the parallel region and
/// the impulses applied in id order after it.
#[test]
fn crossing_is_bit_identical_on_two_threads() {
    let cfg = Config {
        break_moment: BreakMoment::Crossing,
        ..small_impact()
    };
    let run = |threads: usize| {
        let mut sim = Simulation::new(&cfg).unwrap();
        sim.set_threads(threads);
        for _ in 0..1500 {
            sim.step();
        }
        (sim.state(), sim.breaks().to_vec(), sim.ledger().cracking)
    };
    let (one, two) = (run(1), run(2));
    assert!(one.1.len() > 20, "{} breaks", one.1.len());
    // Some crossings fall on either side of their step end.
    let dt = Simulation::new(&cfg).unwrap().time_step();
    let off = |e: &&BreakEvent| (e.time / dt - (e.time / dt).round()).abs() > 1e-6;
    assert!(one.1.iter().filter(off).count() > one.1.len() / 2);
    assert!(one == two, "1 and 2 threads differ");
}

/// Under `"crossing"` a beam that breaks while its polygons press each
/// other (two bonded squares 0.004 cm into each other, polygon 0 turning
/// past θ_max in the third step; `compression_breaking = "bending"`): the
/// impulse back to the crossing changes the velocities between Verlet's two
/// half kicks, and the contact's work must be booked at the velocities each
/// half kick saw. The ledger's error then grows smoothly through the break:
/// its per-step increments (1.7, 6.9, 11.8, 16.3, 20.4 erg, the contact
/// law's own drift at this step) have a second difference of ≈ 0.2 erg at the
/// break. Booked at the velocities before the impulse alone, the step after
/// the break jumped by 18.6 erg (30.4 instead of 11.8); the bound is a tenth
/// of that.
#[test]
fn crossing_books_the_contact_work_beside_a_break() {
    let dt = 1e-6;
    let cfg = Config {
        damping_ratio: 0.0,
        friction: 0.0,
        compression_breaking: CompressionBreaking::Bending,
        time_step: brittle_core::config::TimeStep::Fixed(dt),
        break_moment: BreakMoment::Crossing,
        ..Config::default()
    };
    let mut sim = pair(&cfg, -0.004, 0.975 * cfg.theta_max);
    let mut saved = sim.save();
    saved.r[1][2] = 0.01 * cfg.theta_max / dt;
    sim.restore(saved).unwrap();
    let mut errors = vec![sim.energy_balance().error];
    for _ in 0..6 {
        sim.step();
        errors.push(sim.energy_balance().error);
    }
    assert_eq!(sim.breaks().len(), 1);
    let step = (sim.breaks()[0].time / dt).round() as usize; // the step that removed it
    assert_eq!(step, 3, "{:?}", sim.breaks()[0]);
    let inc: Vec<f64> = errors.windows(2).map(|w| w[1] - w[0]).collect();
    // inc[k] is step k + 1's; the step after the break is inc[step].
    let kink = inc[step] - 0.5 * (inc[step - 1] + inc[step + 1]);
    eprintln!("ledger increments {inc:?} erg; kink after the break {kink} erg");
    assert!(kink.abs() < 1.86, "kink {kink} erg");
}
