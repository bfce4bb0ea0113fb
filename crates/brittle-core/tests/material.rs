//! The lattice as an elastic material against continuum results: the
//! stress concentration at a circular hole (Kirsch) from a static solve.

use brittle_core::beam::Beams;
use brittle_core::bodies::Bodies;
use brittle_core::config::{Config, Specimen};
use brittle_core::material::{Sides, polygon_stresses, static_solve};
use std::f64::consts::PI;

/// σ_xx/σ_∞ at `p` (cm) of an infinite plate under uniaxial tension σ_∞
/// along x with a hole of radius `a` (cm) centred on the origin (Kirsch),
/// with θ from the x axis and q = a²/r²:
///
/// σ_rr = ½(1 − q) + ½(1 − 4q + 3q²) cos 2θ,
/// σ_θθ = ½(1 + q) − ½(1 + 3q²) cos 2θ,
/// σ_rθ = −½(1 + 2q − 3q²) sin 2θ,
///
/// turned to x: σ_rr cos²θ + σ_θθ sin²θ − σ_rθ sin 2θ. On the y axis 1 +
/// q/2 + 3q²/2, 3 at the hole's edge. A centroid inside r = a (the
/// outline's 64-gon is inscribed) is read at the edge.
fn kirsch_sigma_xx(a: f64, p: glam::DVec2) -> f64 {
    let r = p.length().max(a);
    let t = p.y.atan2(p.x);
    let q = (a / r).powi(2);
    let (c2, s2) = ((2.0 * t).cos(), (2.0 * t).sin());
    let rr = 0.5 * (1.0 - q) + 0.5 * (1.0 - 4.0 * q + 3.0 * q * q) * c2;
    let tt = 0.5 * (1.0 + q) - 0.5 * (1.0 + 3.0 * q * q) * c2;
    let rt = -0.5 * (1.0 + 2.0 * q - 3.0 * q * q) * s2;
    rr * t.cos().powi(2) + tt * t.sin().powi(2) - rt * s2
}

/// Kirsch's field: 3 at the edge across the load, 0 at the edge along it
/// (the free surface's normal stress), 1 far away, and σ_xx on the y axis
/// 1 + q/2 + 3q²/2.
#[test]
fn kirschs_field_has_its_known_values() {
    let a = 2.0;
    let y = |v: f64| glam::DVec2::new(0.0, v);
    assert!((kirsch_sigma_xx(a, y(a)) - 3.0).abs() < 1e-12);
    assert!(kirsch_sigma_xx(a, glam::DVec2::new(a, 0.0)).abs() < 1e-12);
    assert!((kirsch_sigma_xx(a, glam::DVec2::new(1e4, 3e3)) - 1.0).abs() < 1e-6);
    for v in [2.5, 3.0, 5.0] {
        let q = (a / v).powi(2);
        assert!((kirsch_sigma_xx(a, y(v)) - (1.0 + 0.5 * q + 1.5 * q * q)).abs() < 1e-12);
    }
}

/// A `side` × `side` square (cm) with a hole of radius `hole` (cm, a
/// 64-gon) at its centre, uniaxial tension along x: the polygons of the
/// left end (centroid within one cell of x = −side/2) held at u_x = 0, the
/// right end's moved by ε side, every other degree of freedom free but the
/// y of the left end's middle polygon. Returns each polygon's (centroid,
/// σ_xx/σ_∞) with σ_∞ = the right end's reaction over side × h.
fn holed_square(seed: u64, side: f64, hole: f64) -> Vec<(glam::DVec2, f64)> {
    let half = 0.5 * side;
    let square = vec![[-half, -half], [half, -half], [half, half], [-half, half]];
    let circle: Vec<[f64; 2]> = (0..64)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 64.0;
            [hole * t.cos(), hole * t.sin()]
        })
        .collect();
    let cfg = Config {
        seed,
        specimen: Specimen::Polygon,
        outline: Some(vec![square, circle]),
        ..Config::default()
    };
    cfg.validate().unwrap();
    let lattice = brittle_core::loading::body(&cfg);
    let bodies = Bodies::from_lattice(&lattice, &cfg);
    let beams = Beams::from_lattice(&lattice, &cfg);
    let n = bodies.len();
    let a = cfg.cell_size;
    let end = |k: usize| {
        let x = bodies.x0[k].x;
        if x < -half + a {
            Some(0)
        } else if x > half - a {
            Some(1)
        } else {
            None
        }
    };
    let strain = 1e-4;
    let (mut fixed, mut prescribed) = (vec![false; 3 * n], vec![0.0; 3 * n]);
    for k in 0..n {
        if let Some(e) = end(k) {
            fixed[3 * k] = true;
            prescribed[3 * k] = if e == 1 { strain * side } else { 0.0 };
        }
    }
    let anchor = (0..n)
        .filter(|&k| end(k) == Some(0))
        .min_by(|&p, &q| bodies.x0[p].y.abs().total_cmp(&bodies.x0[q].y.abs()))
        .unwrap();
    fixed[3 * anchor + 1] = true;
    let sol = static_solve(&bodies, &beams, &cfg, Sides::Open, &fixed, &prescribed).unwrap();
    let pull: f64 = (0..n)
        .filter(|&k| end(k) == Some(1))
        .map(|k| sol.reactions[3 * k])
        .sum();
    let sigma_inf = pull / (side * cfg.thickness);
    let sigma = polygon_stresses(&bodies, &beams, &cfg, Sides::Open, &sol.displacements);
    (0..n)
        .map(|k| (bodies.x0[k], sigma[k][0] / sigma_inf))
        .collect()
}

/// The rings around the hole the profile is read in: r − a (cm), a the
/// hole's radius, on the strip |x| < 2 cm about the y axis.
const RINGS: [(f64, f64); 6] = [
    (0.0, 1.0),
    (1.0, 2.0),
    (2.0, 4.0),
    (4.0, 8.0),
    (8.0, 16.0),
    (16.0, 30.0),
];

/// A square of side 90 cm with a hole of radius 6 cm (≈ 8,000 polygons),
/// pulled along x, static solve of the open lattice: the polygons'
/// σ_xx/σ_∞ on the strip |x| < 2 cm across the load against Kirsch's
/// infinite plate at the same centroids ([`kirsch_sigma_xx`]), pooled over
/// seeds 1–4, ring by ring of r − a. Measured (lattice / Kirsch,
/// outwards): 1.042, 0.995, 1.009, 1.001, 1.011, 1.006; the first ring
/// 2.51 σ_∞ (Kirsch's 2.41 at its centroids, 3 at the edge).
///
/// The bounds. From one cell out (r − a ≥ 1 cm), ±5%: a ring's pooled
/// mean scatters by ≤ 1.5% (one polygon's σ_xx by 7–9% over 27–460
/// polygons; the disorder), the plate's finite width (d/W = 0.13) raises
/// the field by up to ≈ 2% (Heywood: K_t = 3.06 instead of 3), and a
/// polygon's stress is the mean over its cell of a field whose curvature
/// moves it above the centroid's value by < 1% there. The first ring, the
/// cells the hole cuts, [0.95, 1.10]: the field falls by a third across a
/// cell there and its curvature lifts a cell's mean above its centroid's
/// value by ≈ 2%, with the width's 2% and a scatter of 1.4%; and it must
/// carry ≥ 2.3 σ_∞, the concentration of 3 seen through cells of 1 cm. A
/// lattice without the concentration (1), a stress that lost a factor (the
/// Love–Weber sum's ½), or an anisotropic lattice (K_t = 1 + √(2(√(E_1/E_2)
/// − ν_12) + E_1/G_12) ≠ 3) is outside.
#[test]
fn the_stress_at_a_hole_is_kirschs() {
    let (side, hole) = (90.0, 6.0);
    // Per ring: Σ lattice, Σ Kirsch, Σ lattice², count.
    let mut sums = [[0.0f64; 4]; RINGS.len()];
    for seed in 1..=4 {
        for (x, s) in holed_square(seed, side, hole) {
            if x.x.abs() >= 2.0 {
                continue;
            }
            let r = x.length() - hole;
            if let Some(k) = RINGS.iter().position(|&(lo, hi)| r >= lo && r < hi) {
                let ring = &mut sums[k];
                ring[0] += s;
                ring[1] += kirsch_sigma_xx(hole, x);
                ring[2] += s * s;
                ring[3] += 1.0;
            }
        }
    }
    for (k, ([lattice, kirsch, squares, n], (lo, hi))) in sums.iter().zip(RINGS).enumerate() {
        let (mean, want) = (lattice / n, kirsch / n);
        let sd = ((squares / n - mean * mean) * n / (n - 1.0)).sqrt();
        let ratio = mean / want;
        eprintln!(
            "r − a in [{lo}, {hi}) cm: {n} polygons, σ_xx/σ_∞ {mean:.3} (sd {sd:.3}), Kirsch {want:.3}, ratio {ratio:.3}"
        );
        let bounds = if hi <= 2.0 {
            (0.85, 1.05)
        } else {
            (0.95, 1.05)
        };
        assert!(
            ratio >= bounds.0 && ratio <= bounds.1,
            "ring [{lo}, {hi}): lattice {mean:.3} against Kirsch {want:.3}"
        );
        if k == 0 {
            assert!(mean >= 2.3, "the concentration at the edge: {mean:.3} σ_∞");
        }
    }
}

/// The distance (cm) from the impact point to the polygons within 3 cm of
/// the point opposite it, and the first time (s) one of them moves faster
/// than 1% of the projectile's speed, for a projectile of 1e6 erg × (R/20)²
/// (breaking off: the disc stays whole, the pulse compressive).
fn pulse_arrival(radius: f64) -> (f64, f64) {
    let cfg = Config {
        radius,
        energy: 1e6 * (radius / 20.0).powi(2),
        breaking: false,
        ..Config::default()
    };
    let mut sim = brittle_core::Simulation::new(&cfg).unwrap();
    let (impact, v0) = (sim.loading().impact_point, sim.loading().max_speed);
    let far: Vec<usize> = (0..sim.n_polygons())
        .filter(|&k| (sim.position(k).0 + impact).length() < 3.0)
        .collect();
    let distance = far
        .iter()
        .map(|&k| (sim.position(k).0 - impact).length())
        .sum::<f64>()
        / far.len() as f64;
    while sim.time() < 10.0 * distance / 3e4 {
        sim.step();
        if far.iter().any(|&k| sim.velocity(k).0.length() > 1e-2 * v0) {
            return (distance, sim.time());
        }
    }
    panic!("no pulse reached the far side of R = {radius} cm");
}

/// The compressive pulse of a weak impact crosses the disc at the P-wave
/// speed of the pressed lattice (`elastic_constants`, beams and beds), not
/// of the open one (4 times slower): the speed over the difference of the
/// paths across R = 10 and 20 cm (which cancels the contact's onset)
/// against the static c_p = √(E/(ρ(1 − ν²))) of the R = 20 disc. Measured
/// 1.08 c_p (5.62e4 against 5.20e4 cm/s; docs/MATERIAL.md). Bounds [1.0,
/// 1.15]: the lattice disperses, so a front that broadens as it travels
/// crosses a fixed small threshold early, which biases the speed up by
/// 5–9% (lower with the threshold and the path, MATERIAL.md), and the
/// static c_p of the finite disc is ≈ 1% above the bulk's. Outside: the
/// open lattice's c_p (0.26 of the pressed), and an error of the dynamics
/// alone (the masses, inertias or the integrator's forces; the static
/// solve shares the stiffness, so an error there moves both) that slows
/// the pulse by more than 7% (masses 17% too large) or speeds it by more
/// than 6%.
#[test]
fn a_pulse_crosses_the_disc_at_the_pressed_wave_speed() {
    let (d10, t10) = pulse_arrival(10.0);
    let (d20, t20) = pulse_arrival(20.0);
    let speed = (d20 - d10) / (t20 - t10);
    let cfg = Config::default();
    let lattice = brittle_core::loading::body(&cfg);
    let (bodies, beams) = (
        Bodies::from_lattice(&lattice, &cfg),
        Beams::from_lattice(&lattice, &cfg),
    );
    let c_p = |sides| {
        brittle_core::material::elastic_constants(&bodies, &beams, &cfg, sides)
            .unwrap()
            .p_wave_speed
    };
    let (pressed, open) = (c_p(Sides::Pressed), c_p(Sides::Open));
    eprintln!(
        "arrivals {t10:e} s over {d10:.2} cm, {t20:e} s over {d20:.2} cm: {speed:e} cm/s; \
         static c_p pressed {pressed:e}, open {open:e} cm/s"
    );
    let ratio = speed / pressed;
    assert!(
        (1.0..=1.15).contains(&ratio),
        "{speed:e} cm/s is {ratio:.3} of c_p {pressed:e}"
    );
}
