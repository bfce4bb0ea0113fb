//! The breaking rule inside the time step (MODEL §1.6), on two bonded squares.

use crate::common::bonded_squares;
use brittle_core::beam::BreakMode;
use brittle_core::config::{CompressionBreaking, Config, ProjectileMass};
use brittle_core::sim::Simulation;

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
