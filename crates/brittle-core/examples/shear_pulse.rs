//! A shear pulse across the lattice (issue 34: the S-wave speed measured in
//! a dynamic run), to set beside the static solve's c_s and c_p
//! (docs/MATERIAL.md, "The wave speeds measured in a run").
//!
//! An 80 × 40 cm rectangle at rest; its strip x < −36 cm is set moving
//! along y at v = 100 cm/s (a plane shear pulse travelling along x,
//! breaking off). The pulse "arrives" at x when a polygon within 3 cm of
//! (x, 0) first moves along y faster than f·v; the speed is 30 cm over the
//! difference of the arrival times at x = 0 and x = 30 cm (which cancels
//! the start). Prints, per threshold f, the arrivals and the speed, then
//! the static c_s and c_p of the same rectangle, open and pressed.
//!
//!   cargo run --release -p brittle-core --example shear_pulse
use brittle_core::beam::Beams;
use brittle_core::bodies::Bodies;
use brittle_core::config::{Config, Specimen};
use brittle_core::material::{Sides, elastic_constants};
use glam::DVec2;

fn rectangle() -> Config {
    Config {
        specimen: Specimen::Rectangle,
        width: Some(80.0),
        height: Some(40.0),
        energy: 1.0,
        breaking: false,
        ..Config::default()
    }
}

/// The arrival times (s) at each of `probes` (x in cm) for threshold `f`.
fn arrivals(probes: &[f64], f: f64) -> Vec<f64> {
    let mut sim = brittle_core::Simulation::new(&rectangle()).expect("a valid rectangle");
    let n = sim.n_polygons();
    let v = 100.0;
    let mut field = vec![0.0; 3 * n];
    for k in 0..n {
        if sim.position(k).0.x < -36.0 {
            field[3 * k + 1] = v;
        }
    }
    sim.set_velocities(&field).expect("3 n finite velocities");
    let near: Vec<Vec<usize>> = probes
        .iter()
        .map(|&x| {
            (0..n)
                .filter(|&k| (sim.position(k).0 - DVec2::new(x, 0.0)).length() < 3.0)
                .collect()
        })
        .collect();
    let mut out = vec![f64::NAN; probes.len()];
    while out.iter().any(|t| t.is_nan()) && sim.time() < 5e-3 {
        sim.step();
        for (p, ks) in near.iter().enumerate() {
            if out[p].is_nan() && ks.iter().any(|&k| sim.velocity(k).0.y.abs() > f * v) {
                out[p] = sim.time();
            }
        }
    }
    out
}

fn main() {
    println!("threshold f  arrival at x = 0 (ms)  at x = 30 (ms)  speed (cm/s)");
    for f in [0.01, 0.02, 0.05, 0.1] {
        let t = arrivals(&[0.0, 30.0], f);
        println!(
            "{f:11}  {:21.4}  {:14.4}  {:12.4e}",
            t[0] * 1e3,
            t[1] * 1e3,
            30.0 / (t[1] - t[0])
        );
    }
    let cfg = rectangle();
    let lattice = brittle_core::loading::body(&cfg);
    let (bodies, beams) = (
        Bodies::from_lattice(&lattice, &cfg),
        Beams::from_lattice(&lattice, &cfg),
    );
    for (name, sides) in [("open", Sides::Open), ("pressed", Sides::Pressed)] {
        let c = elastic_constants(&bodies, &beams, &cfg, sides).expect("a solvable rectangle");
        println!(
            "static {name:7}  c_s {:.4e} cm/s  c_p {:.4e} cm/s",
            c.s_wave_speed, c.p_wave_speed
        );
    }
}
