//! Conservation laws in impact runs.

use crate::common::small_impact;
use brittle_core::config::{BondedOverlap, BreakMoment, Config, TimeStep};
use brittle_core::sim::Simulation;

/// At the paper's Δt = 1e-7 s, where Gear's truncation error is below
/// round-off (the tolerances below are derived for it).
fn paper_step() -> Config {
    Config {
        time_step: TimeStep::Fixed(1e-7),
        ..small_impact()
    }
}

/// With either overlap of bonded pairs (the bed's forces come in pairs at
/// one point as the clip's do), and with breaks at their crossing (the
/// impulse back to it comes in pairs, its torque balanced about the
/// polygons' centres).
#[test]
fn momentum_is_conserved_in_an_impact() {
    for bonded_overlap in [BondedOverlap::Clip, BondedOverlap::Bed] {
        momentum_is_conserved_with(Config {
            bonded_overlap,
            ..paper_step()
        });
    }
    momentum_is_conserved_with(Config {
        break_moment: BreakMoment::Crossing,
        ..paper_step()
    });
}

fn momentum_is_conserved_with(cfg: Config) {
    let mut sim = Simulation::new(&cfg).unwrap();
    let (p0, l0) = sim.momentum();
    let scale_p = p0.length();
    // Angular momentum scale: |P| R.
    let scale_l = scale_p * cfg.radius;
    for _ in 0..5000 {
        sim.step();
    }
    assert!(
        !sim.breaks().is_empty(),
        "the test wants breaking in the run"
    );
    let (p, l) = sim.momentum();
    // Forces come in equal and opposite pairs and the Gear update is linear, so
    // P changes only by round-off of the force sums: ~1e-16 per step.
    let dp = (p - p0).length() / scale_p;
    let dl = (l - l0).abs() / scale_l;
    eprintln!(
        "{:?}, {:?}: relative change of P {dp:e}, of L {dl:e}, {} broken",
        cfg.bonded_overlap,
        cfg.break_moment,
        sim.breaks().len()
    );
    assert!(dp < 1e-12, "relative momentum change {dp:e}");
    // Beam and contact torques balance exactly; L is quadratic in the state, so
    // Gear keeps it to its truncation error, which at Δt = 1e-7 s is below
    // round-off (measured 4e-15).
    assert!(dl < 1e-12, "relative angular momentum change {dl:e}");
}

/// With either overlap of bonded pairs: the ledger books the contacts'
/// work from the forces that act, so the bed's forces (and their switch to
/// the clip's beyond its bound, a jump of at most 1% of the force) keep it
/// to the same bound.
#[test]
fn energy_is_conserved_without_damping_friction_and_breaking() {
    for bonded_overlap in [BondedOverlap::Clip, BondedOverlap::Bed] {
        energy_is_conserved_with(Config {
            damping_ratio: 0.0,
            friction: 0.0,
            breaking: false,
            duration: Some(2e-3),
            bonded_overlap,
            ..paper_step()
        });
    }
}

fn energy_is_conserved_with(cfg: Config) {
    let mut sim = Simulation::new(&cfg).unwrap();
    let e0 = sim.initial_energy();
    assert!(
        (e0 - cfg.energy).abs() < 1e-9 * cfg.energy,
        "E_0 given exactly"
    );
    let mut worst: f64 = 0.0;
    while !sim.finished() {
        sim.step();
        if sim.steps().is_multiple_of(100) {
            worst = worst.max(sim.energy_balance().error.abs() / e0);
        }
    }
    let b = sim.energy_balance();
    eprintln!(
        "{:?}: worst ledger error {worst:e} of E_0; at the end {b:?}; bed {:?}",
        cfg.bonded_overlap,
        sim.bed_counts()
    );
    if cfg.bonded_overlap == BondedOverlap::Bed {
        let c = sim.bed_counts().expect("counted under the bed");
        assert!(c.bed > c.clip, "the bed decides most bonded pairs: {c:?}");
    }
    assert!(
        b.beam_elastic > 0.01 * e0,
        "the impact must load the beams: {b:?}"
    );
    assert!(worst < 1e-4, "energy ledger error {worst:e} of E_0 ({b:?})");
}

/// The default run (R = 20 cm, E_0 = 1.6e8 erg, seed 1, the default step
/// `"auto"`, to its stop rule) closes its energy ledger within 5e-3 E_0,
/// the bound of issue 19 for a default step (measured: 7.7e-5). At the
/// default step Gear's truncation error is no longer below round-off, so
/// linear momentum is still conserved to round-off (forces come in pairs)
/// while angular momentum keeps to ~1e-9 (measured 1.5e-10 on the small
/// impact above).
#[test]
fn default_run_closes_its_ledger() {
    let cfg = Config::default();
    let mut sim = Simulation::new(&cfg).unwrap();
    assert_eq!(
        sim.time_step(),
        sim.critical().time_step * cfg.time_step_safety()
    );
    let (p0, l0) = sim.momentum();
    sim.in_pool(|sim| {
        while !sim.finished() {
            sim.step();
        }
    });
    let error = sim.energy_balance().error / sim.initial_energy();
    assert!(error.abs() < 5e-3, "ledger error {error:e} E_0");
    let (p, l) = sim.momentum();
    assert!((p - p0).length() < 1e-12 * p0.length(), "P {p} vs {p0}");
    assert!(
        (l - l0).abs() < 1e-9 * p0.length() * cfg.radius,
        "L {l} vs {l0}"
    );
}
