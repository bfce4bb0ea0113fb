//! Issue 32's second lever, measured before it is built: how far below the
//! t = 0 bound does the highest natural frequency of a run fall as its beams
//! break?
//!
//! Δt_crit is computed once, at t = 0, with every shared side's beam and
//! its contact bed pressed (`timestep.rs`). A step that follows the loaded
//! disc could count, at each moment, only the intact beams and the beds of
//! their sides (a bonded pair presses within a vibration's half-period, so
//! an interval of a few hundred steps sees every intact side pressed), and
//! at least the intact beams alone. This prints, every `every` ms of the
//! run, ω_max of (a) all sides as at t = 0, (b) the intact sides with their
//! beds, (c) the intact beams without any contact, and the step (b) would
//! allow relative to t = 0's.
//!
//!   cargo run --release -p brittle-core --example loaded_bound [-- RADIUS_CM SEED EVERY_MS]
use brittle_core::config::Config;
use brittle_core::sim::Simulation;
use brittle_core::timestep::critical_step;

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| {
            a.parse().unwrap_or_else(|_| {
                eprintln!("loaded_bound: {a:?} is not a number (RADIUS_CM SEED EVERY_MS)");
                std::process::exit(2)
            })
        })
        .collect();
    let radius = args.first().copied().unwrap_or(20.0);
    let cfg = Config {
        radius,
        energy: 1.6e8 * (radius / 20.0).powi(2),
        seed: args.get(1).map_or(1, |&s| s as u64),
        ..Config::default()
    };
    let every = args.get(2).copied().unwrap_or(1.0) * 1e-3;
    let mut sim = Simulation::new(&cfg).unwrap_or_else(|e| {
        eprintln!("loaded_bound: {e}");
        std::process::exit(2)
    });
    let no_contact = Config {
        grain_modulus: 1e-30,
        ..cfg.clone()
    };
    let all = critical_step(sim.bodies(), sim.beams(), &cfg).omega_max;
    println!(
        "R = {radius} cm, seed {}, Δt = {:.3e} s",
        cfg.seed,
        sim.time_step()
    );
    println!("t (ms)  broken  ω_all (rad/s)  ω_intact+bed  ω_intact beams  step gain");
    let mut next = 0.0;
    while !sim.finished() {
        if sim.time() >= next {
            let intact = sim.beams().retain(&sim.beams().intact, &cfg);
            let with_bed = critical_step(sim.bodies(), &intact, &cfg).omega_max;
            let beams_only = critical_step(sim.bodies(), &intact, &no_contact).omega_max;
            println!(
                "{:6.2}  {:6}  {all:12.4e}  {with_bed:12.4e}  {beams_only:14.4e}  {:9.3}",
                sim.time() * 1e3,
                sim.breaks().len(),
                all / with_bed
            );
            next += every;
        }
        sim.step();
    }
}
