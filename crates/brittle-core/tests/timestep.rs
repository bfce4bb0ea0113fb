//! The time step (issues 19 and 32): Δt_crit against a case solved by hand,
//! the `"auto"` step of each integrator, a broken beam's load leaving with
//! its break (the ledger error no longer linear in Δt), Verlet's ledger and
//! its second-order energy error. Blow-ups and refusals through the command
//! line are `brittle`'s tests.

use crate::common::bonded_squares;
use brittle_core::config::{BreakMoment, Config, Integrator, ProjectileMass, TimeStep};
use brittle_core::sim::Simulation;
use brittle_core::timestep::{GEAR6_STABLE_OMEGA_DT, VERLET_STABLE_OMEGA_DT};

/// Two unit squares side by side, bonded across their common unit side:
/// m = ρ h, J = m/6, beam k_a = E_b h (d = l_0 = 1), contact along the side
/// k_c = E_p h d / L_c with L_c = r_eq = 1/√π. By hand, the modes are the
/// axial ω² = 2(k_a + k_c)/m (the highest), the counter-rotation
/// (k_a + k_c)/m and the bending 5 E_b h/m.
#[test]
fn critical_step_of_two_bonded_squares_is_their_axial_mode() {
    let cfg = Config {
        projectile_mass: ProjectileMass::Shells,
        projectile_shells: 0,
        time_step: TimeStep::Fixed(1e-7),
        integrator: Integrator::Gear,
        ..Config::default()
    };
    let sim = Simulation::with_lattice(&cfg, bonded_squares()).unwrap();
    let h = cfg.thickness;
    let m = cfg.density * h;
    let k_a = cfg.beam_modulus * h;
    let k_c = cfg.grain_modulus * h * std::f64::consts::PI.sqrt();
    let omega = (2.0 * (k_a + k_c) / m).sqrt();
    let c = sim.critical();
    assert!(
        (c.omega_max - omega).abs() < 1e-9 * omega,
        "ω_max {} vs {omega} by hand",
        c.omega_max
    );
    assert!((c.time_step - GEAR6_STABLE_OMEGA_DT / omega).abs() < 1e-9 * c.time_step);
    // A fixed step stays what it was; "auto" takes time_step_safety × Δt_crit.
    assert_eq!(sim.time_step(), 1e-7);
    let auto = Config {
        time_step: TimeStep::Auto,
        time_step_safety: Some(0.7),
        ..cfg.clone()
    };
    let sim = Simulation::with_lattice(&auto, bonded_squares()).unwrap();
    assert_eq!(sim.time_step(), 0.7 * c.time_step);
    // A stiffer contact raises ω as √E_p (the contact dominates here).
    let stiff = Config {
        grain_modulus: 4.0 * cfg.grain_modulus,
        ..cfg
    };
    let sim = Simulation::with_lattice(&stiff, bonded_squares()).unwrap();
    let omega4 = (2.0 * (k_a + 4.0 * k_c) / m).sqrt();
    assert!((sim.critical().omega_max - omega4).abs() < 1e-9 * omega4);
}

/// Two bonded squares flying apart at ±v along the beam, no damping: the
/// beam stretches, breaks, and its energy is booked as cracking. Before the
/// fix the broken beam's force stayed in r2 for one more predictor step,
/// an impulse ≈ ⅔ Δt F_break whose work made the ledger error linear in Δt;
/// now halving Δt divides the error by 4 (second order) and it is far
/// below that impulse's work.
#[test]
fn a_broken_beam_stops_acting_at_its_break() {
    for (integrator, break_moment) in [
        (Integrator::Gear, BreakMoment::StepEnd),
        (Integrator::Verlet, BreakMoment::StepEnd),
        (Integrator::Verlet, BreakMoment::Crossing),
    ] {
        a_broken_beam_stops_acting_at_its_break_with(integrator, break_moment);
    }
}

fn a_broken_beam_stops_acting_at_its_break_with(integrator: Integrator, break_moment: BreakMoment) {
    let error_at = |dt: f64| {
        let cfg = Config {
            integrator,
            break_moment,
            projectile_mass: ProjectileMass::Shells,
            projectile_shells: 0,
            damping_ratio: 0.0,
            friction: 0.0,
            time_step: TimeStep::Fixed(dt),
            ..Config::default()
        };
        let mut sim = Simulation::with_lattice(&cfg, bonded_squares()).unwrap();
        let v = 500.0;
        sim.set_velocities(&[-v, 0.0, 0.0, v, 0.0, 0.0]).unwrap();
        let e0 = sim.energy_balance().kinetic;
        let steps = (2e-4 / dt).round() as usize;
        for _ in 0..steps {
            sim.step();
        }
        assert_eq!(sim.breaks().len(), 1, "the beam breaks once");
        let b = sim.energy_balance();
        // The impulse's work scale: F_break × relative speed × Δt.
        let f_break = cfg.beam_modulus * cfg.thickness * cfg.strain_max;
        let v_rel = (2.0 * (e0 - sim.breaks()[0].energy) / (0.5 * 5.0)).sqrt();
        (
            b.kinetic + b.cracking + b.beam_elastic - e0,
            f_break * v_rel * dt,
        )
    };
    let (e1, scale1) = error_at(4e-7);
    let (e2, _) = error_at(2e-7);
    eprintln!(
        "{integrator:?}, {break_moment:?}: ledger error {e1} erg at 4e-7 s, {e2} at 2e-7 s; impulse work {scale1}"
    );
    // Before: −0.50 of the impulse work, halved with Δt. Now 1.4e-3 of
    // it, divided by 4 with Δt: second order.
    assert!(
        e1.abs() < 1e-2 * scale1,
        "error {e1} erg vs impulse work {scale1}"
    );
    assert!(e2.abs() < e1.abs() / 3.5, "{e1} at 4e-7 s, {e2} at 2e-7 s");
}

/// Velocity Verlet on two unit squares that collide face on (no beam, no
/// damping, no friction): the contact's work is booked at the step-end
/// velocities, which is the scheme's own work identity, so the ledger
/// balances to round-off once they part, whatever the step; the kinetic
/// energy itself comes back changed by the step's error (≈ 3e-3 at
/// ω Δt = 0.4). Booked at the extrapolated velocity the forces take, the
/// ledger missed 5.7e-3 E_0 at ω Δt = 0.2, (ω Δt)³.
#[test]
fn verlet_books_the_contact_work_its_kicks_do() {
    for omega_dt in [0.1, 0.4, 1.0] {
        let base = Config {
            projectile_mass: ProjectileMass::Shells,
            projectile_shells: 0,
            damping_ratio: 0.0,
            friction: 0.0,
            tangential_damping: 0.0,
            integrator: Integrator::Verlet,
            ..Config::default()
        };
        let omega = Simulation::with_lattice(&base, bonded_squares())
            .unwrap()
            .critical()
            .omega_max;
        let cfg = Config {
            time_step: TimeStep::Fixed(omega_dt / omega),
            ..base
        };
        let mut sim = Simulation::with_lattice(&cfg, bonded_squares()).unwrap();
        let mut saved = sim.save();
        saved.intact[0] = false;
        sim.restore(saved).unwrap();
        let v = 500.0;
        // Square 0 (left) moves right into square 1, which moves left.
        sim.set_velocities(&[v, 0.0, 0.0, -v, 0.0, 0.0]).unwrap();
        let e0 = sim.initial_energy();
        while sim.time() < 2e-4 {
            sim.step();
        }
        let b = sim.energy_balance();
        let (vx, _) = sim.velocity(0);
        assert!(vx.x < 0.0, "the squares parted");
        // The collision changed the kinetic energy (the step's error), and
        // the contact's booked work follows it.
        assert!(b.contact_elastic != 0.0 && b.kinetic != e0);
        eprintln!(
            "ω Δt {omega_dt}: kinetic {:.3e} E_0 changed, ledger error {:.3e} E_0",
            b.kinetic / e0 - 1.0,
            b.error / e0
        );
        assert!(
            b.error.abs() < 1e-12 * e0,
            "ledger error {} E_0 at ω Δt = {omega_dt}",
            b.error / e0
        );
    }
}

/// Velocity Verlet without damping, friction or breaks (R = 10 cm, the
/// projectile pressing into the bonded disc for 1 ms): the energy error is
/// second order. Verlet's error oscillates (it conserves a shadow energy,
/// not E), so what is compared is its mean magnitude over the second half
/// of the run, at the same moments for every step: ÷ 4 when Δt halves
/// (measured 3.5e-4, 8.6e-5, 2.2e-5 E_0 at ω_max Δt = 1, 0.5, 0.25).
#[test]
fn verlet_conserves_energy_to_second_order() {
    let error_at = |safety: f64| {
        let cfg = Config {
            radius: 10.0,
            energy: 4e7,
            duration: Some(1e-3),
            damping_ratio: 0.0,
            friction: 0.0,
            tangential_damping: 0.0,
            breaking: false,
            integrator: Integrator::Verlet,
            time_step_safety: Some(safety),
            ..Config::default()
        };
        let mut sim = Simulation::new(&cfg).unwrap();
        let (mut sum, mut n) = (0.0, 0);
        while !sim.finished() {
            sim.step();
            if sim.time() >= 5e-4 {
                sum += sim.energy_balance().error.abs();
                n += 1;
            }
        }
        let b = sim.energy_balance();
        assert!(b.contact_elastic != 0.0 && b.beam_elastic > 0.0);
        sum / n as f64 / sim.initial_energy()
    };
    let (e1, e2, e3) = (error_at(0.5), error_at(0.25), error_at(0.125));
    eprintln!(
        "Verlet mean |energy error|: {e1:.3e}, {e2:.3e}, {e3:.3e} E_0 at ω_max Δt = 1, 0.5, 0.25"
    );
    assert!(e1 < 1e-3, "{e1}");
    for (big, small) in [(e1, e2), (e2, e3)] {
        let ratio = big / small;
        assert!(
            ratio > 3.0 && ratio < 5.5,
            "ratio {ratio} ({big} / {small})"
        );
    }
}

/// Δt_crit follows the integrator: Verlet's is 2/0.3129 × Gear's for the
/// same disc, and "auto" takes it, at each integrator's own default safety
/// (1 for Gear, 0.25 for Verlet) unless one is given.
#[test]
fn auto_takes_the_integrators_own_bound() {
    let with = |integrator, time_step_safety| {
        Simulation::new(&Config {
            integrator,
            time_step_safety,
            ..crate::common::small_impact()
        })
        .unwrap()
    };
    let (gear, verlet) = (with(Integrator::Gear, None), with(Integrator::Verlet, None));
    assert_eq!(gear.critical().omega_max, verlet.critical().omega_max);
    let bound = VERLET_STABLE_OMEGA_DT / GEAR6_STABLE_OMEGA_DT;
    let ratio = verlet.critical().time_step / gear.critical().time_step;
    assert!((ratio - bound).abs() < 1e-12);
    assert_eq!(gear.time_step(), gear.critical().time_step);
    assert_eq!(
        verlet.time_step(),
        brittle_core::config::VERLET_TIME_STEP_SAFETY * verlet.critical().time_step
    );
    let same = with(Integrator::Verlet, Some(1.0));
    assert!((same.time_step() / gear.time_step() - bound).abs() < 1e-12);
    // The default is Verlet, at the step proven for it (TIMESTEP §12).
    assert_eq!(Config::default().integrator, Integrator::Verlet);
    assert_eq!(Config::default().time_step_safety(), 0.375);
}
