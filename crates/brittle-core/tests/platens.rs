//! The platen test (`loading = "platens"`): a Brazilian test of a small
//! disc run to its end. The ledger balances with the platens' work as its
//! input, the two platens carry the same load while the test is
//! quasi-static, the stop rule ends it after the load has fallen, and the
//! strength is the Brazilian formula of the peak.

use brittle_core::config::{Config, Loading, Specimen};
use brittle_core::sim::Simulation;

fn brazilian(radius: f64) -> Config {
    Config {
        radius,
        loading: Loading::Platens,
        ..Config::default()
    }
}

fn run_to_end(sim: &mut Simulation) {
    let mut n = 0;
    while !sim.finished() {
        sim.step();
        n += 1;
        if n % 500 == 0 {
            sim.check_health().unwrap();
        }
    }
}

#[test]
fn a_brazilian_test_balances_the_platens_work_and_fails_at_its_peak() {
    let cfg = brazilian(6.0);
    cfg.validate().unwrap();
    let mut sim = Simulation::new(&cfg).unwrap();
    assert_eq!(sim.initial_energy(), 0.0, "the specimen starts at rest");
    run_to_end(&mut sim);
    let (rows, result) = sim.platen_test().unwrap();
    // The platens' work is the whole input; the ledger closes on it as on
    // E_0 for the other loadings (same bound as tests/loadings.rs there).
    let input = sim.input_energy();
    assert!(input > 0.0 && sim.ledger().platen_work == input);
    let error = sim.energy_balance().error / input;
    assert!(error.abs() < 1e-3, "ledger error {error:e} of the work");
    // Failed by the stop rule, before max_duration, after breaks: the last
    // bin's load below the stop fraction of the peak.
    assert!(result.failed && !sim.breaks().is_empty());
    assert!(sim.time() < cfg.max_duration);
    let last = rows.last().unwrap();
    assert!(last.force < cfg.platen_stop_fraction() * result.peak_force);
    // Quasi-static up to the peak: the two platens' loads agree (their
    // difference is the specimen's inertia, m a, which a quasi-static test
    // keeps small): in the root mean square over the bins to the peak,
    // 3.2% of the peak here at 10 cm/s (it grows with the speed; a platen
    // that did not push would make it ~50%).
    assert!(result.force_imbalance < 0.05, "{}", result.force_imbalance);
    // And the kinetic energy a small fraction of the stored one on the way
    // to the peak (sampled every 100 steps, from 10% of the peak load).
    assert!(
        result.kinetic_fraction > 0.0 && result.kinetic_fraction < 0.05,
        "{}",
        result.kinetic_fraction
    );
    // σ_t = 2 F/(π D h) of the peak; the closure δ = 2 u t.
    let sigma = 2.0 * result.peak_force / (std::f64::consts::PI * 2.0 * cfg.radius * cfg.thickness);
    assert_eq!(result.strength, Some(sigma));
    assert_eq!(result.strength_formula.as_deref(), Some("brazilian"));
    assert!(
        (result.closure_at_peak - 2.0 * cfg.platen_speed() * result.time_at_peak).abs()
            < 1e-12 * result.closure_at_peak
    );
    // The peak is a bin's load, and the load rose to it from zero.
    assert!(rows.iter().any(|r| r.force == result.peak_force));
    assert!(rows[0].force < 0.01 * result.peak_force);
}

/// The platens press from both sides: the specimen's momentum stays the
/// impulse of the difference of their loads to round-off (each platen's
/// force is the sum of its contacts'), by Verlet's half kicks the
/// trapezoid Σ ½ Δt (F_n + F_{n+1}) from F_0 = 0: the steps' sum less half
/// the last step's.
#[test]
fn the_specimen_takes_the_difference_of_the_platens_impulses() {
    let cfg = Config {
        duration: Some(2e-3),
        ..brazilian(5.0)
    };
    let mut sim = Simulation::new(&cfg).unwrap();
    run_to_end(&mut sim);
    let dt = sim.time_step();
    let net = |f: &brittle_core::loading::platens::PlatenForce| f.left - f.right;
    let record = sim.platen_force();
    let impulse: f64 =
        record.iter().map(|f| net(f) * dt).sum::<f64>() - 0.5 * dt * net(record.last().unwrap());
    let (p, _) = sim.momentum();
    let scale: f64 = sim.platen_force().iter().map(|f| f.left.abs() * dt).sum();
    assert!(scale > 0.0);
    assert!((p.x - impulse).abs() < 1e-9 * scale, "{} vs {impulse}", p.x);
    assert!(
        p.y.abs() < 1e-9 * scale,
        "frictionless platens: P_y = {}",
        p.y
    );
}

/// A rectangle between the platens: its uniaxial strength and a Young's
/// modulus from the slope, which lies between the lattice's open (beams
/// only) and pressed (every bed) moduli, as a uniaxial compression presses
/// some sides and opens others.
#[test]
fn a_rectangle_under_the_platens_has_a_modulus_between_open_and_pressed() {
    let cfg = Config {
        specimen: Specimen::Rectangle,
        width: Some(12.0),
        height: Some(8.0),
        loading: Loading::Platens,
        ..Config::default()
    };
    let mut sim = Simulation::new(&cfg).unwrap();
    run_to_end(&mut sim);
    let (_, r) = sim.platen_test().unwrap();
    assert!(r.failed);
    assert_eq!(r.strength, Some(r.peak_force / (8.0 * cfg.thickness)));
    let e = r.modulus.unwrap();
    let constants = |sides| {
        brittle_core::material::elastic_constants(
            sim.bodies(),
            &{
                let mut b = sim.beams().clone();
                b.intact.iter_mut().for_each(|i| *i = true);
                b
            },
            &cfg,
            sides,
        )
        .unwrap()
        .young
    };
    let (open, pressed) = (
        constants(brittle_core::material::Sides::Open),
        constants(brittle_core::material::Sides::Pressed),
    );
    assert!(open < e && e < pressed, "{open:e} < {e:e} < {pressed:e}");
}

/// A rectangle pulled by frictionless grips on its end polygons: the
/// tension opens the sides (beams only), so the slope's modulus, over the
/// gauge length between the gripped rows' centroids, is the static solve's
/// open E of the same specimen (`material`): the quasi-static test against
/// the static one. At 2.5 cm/s: 1.009, 1.009 and 0.978 of it over seeds
/// 1–3. Bounds ±10% each and ±5% for the mean: the static solve's
/// kinematic boundary and the test's rate each move it by a few percent
/// (docs/MATERIAL.md), while the width W for the gauge (+6% here), a
/// factor of the formula or a pressed lattice (13 ×) would be outside.
#[test]
fn a_tension_test_has_the_static_open_modulus() {
    let mut ratios = Vec::new();
    for seed in 1..=3 {
        let cfg = Config {
            seed,
            specimen: Specimen::Rectangle,
            width: Some(16.0),
            height: Some(8.0),
            loading: Loading::Platens,
            platen_mode: Some(brittle_core::config::PlatenMode::Tension),
            platen_speed: Some(2.5),
            ..Config::default()
        };
        let mut sim = Simulation::new(&cfg).unwrap();
        let open = brittle_core::material::elastic_constants(
            sim.bodies(),
            sim.beams(),
            &cfg,
            brittle_core::material::Sides::Open,
        )
        .unwrap();
        run_to_end(&mut sim);
        let (_, r) = sim.platen_test().unwrap();
        assert!(r.failed && r.strength_formula.as_deref() == Some("tensile"));
        let error = sim.energy_balance().error / sim.input_energy();
        assert!(error.abs() < 1e-3, "seed {seed}: ledger error {error:e}");
        ratios.push(r.modulus.unwrap() / open.young);
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    assert!(
        ratios.iter().all(|&q| (0.9..1.1).contains(&q)),
        "{ratios:?}"
    );
    assert!((0.95..1.05).contains(&mean), "{ratios:?}");
}

/// The Brazilian strength is repeatable over seeds and does not depend on
/// the platens' speed in the quasi-static range: an R = 12 cm disc, seeds
/// 1–4, at 10 and 5 cm/s. Measured: σ_t at 5 cm/s 5.67, 4.68, 6.55, 5.61
/// MBa (mean 5.63, coefficient of variation 14%), kinetic fractions 1–4%
/// (mean 2.1%); the ratio 5 over 10 cm/s 1.04, 0.98, 1.05, 0.94 (mean
/// 1.003, sd 0.047). Bounds: the mean ratio within ±8% of 1 (3.4 standard
/// errors of four pairs; docs/MATERIAL.md finds −0.5% [−4.5, +4.7] over
/// ten seeds at R = 20), a coefficient of variation over seeds ≤ 25% (the
/// disorder's scatter, 11% over ten seeds at R = 20; a strength read from
/// a spurious early peak or a run that did not fail would scatter far
/// more), every test failed, and the slower test quasi-static (its mean
/// kinetic fraction ≤ 5%). What it can see: four pairs with sd 0.047 detect
/// a speed effect above ≈ 10% (80% power), not a smaller one; the ten seeds
/// of docs/MATERIAL.md at R = 20 see ≈ 7%.
#[test]
fn the_brazilian_strength_is_repeatable_and_does_not_depend_on_a_slow_speed() {
    let (mut slow, mut ratios, mut kinetic) = (vec![], vec![], vec![]);
    for seed in 1..=4 {
        let mut strength = vec![];
        for speed in [10.0, 5.0] {
            let cfg = Config {
                seed,
                platen_speed: Some(speed),
                ..brazilian(12.0)
            };
            let mut sim = Simulation::new(&cfg).unwrap();
            run_to_end(&mut sim);
            let (_, r) = sim.platen_test().unwrap();
            assert!(r.failed, "seed {seed} at {speed} cm/s did not fail");
            strength.push(r.strength.unwrap());
            if speed == 5.0 {
                kinetic.push(r.kinetic_fraction);
            }
        }
        slow.push(strength[1]);
        ratios.push(strength[1] / strength[0]);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let sd = |v: &[f64]| {
        let m = mean(v);
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    eprintln!("σ_t at 5 cm/s {slow:?} Ba; 5 over 10 cm/s {ratios:?}; kinetic {kinetic:?}");
    let ratio = mean(&ratios);
    assert!(
        (0.92..=1.08).contains(&ratio),
        "halving the speed: × {ratio:.3} ({ratios:?})"
    );
    let cv = sd(&slow) / mean(&slow);
    assert!(
        cv <= 0.25,
        "σ_t over seeds {slow:?}: coefficient of variation {cv:.3}"
    );
    assert!(mean(&kinetic) <= 0.05, "kinetic fractions {kinetic:?}");
}
