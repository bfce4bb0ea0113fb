//! Two discs colliding (MODEL §1.15; Kun & Herrmann, Phys. Rev. E 59, 2623,
//! 1999), `loading = "collision"`.
//!
//! Disc 1 is the disc of the seed (the projectile's disc); disc 2 is a disc
//! of the same radius from its own keyed random streams, turned by 180° so
//! that its +x side faces disc 1's. Their centres are b = `impact_parameter`
//! apart across x (disc 1 at y = −b/2, disc 2 at +b/2) and
//! √(4R² − b²) + `collision_gap` apart along it, so that their circles
//! would touch after closing the gap. They move along x at the relative
//! speed V (`collision_speed`) with zero total momentum: v_1 = +V m_2/M,
//! v_2 = −V m_1/M. E_0 = ½ μ V², μ = m_1 m_2/M, the kinetic energy in the
//! centre-of-mass frame.

use super::{Boundary, Parameters, Setup, centre_of_mass};
use crate::bodies::Bodies;
use crate::config::{Config, ConfigError};
use crate::lattice::{Lattice, SURFACE};
use crate::rng::Purpose;
use glam::DVec2;

/// The two discs as one lattice: disc 1's cells first, then disc 2's (its
/// neighbour labels shifted by disc 1's count), no side between them.
pub fn two_discs(cfg: &Config) -> Lattice {
    let first = Lattice::generate(cfg);
    let second =
        Lattice::generate_keyed(cfg, Purpose::SecondLatticePoints, Purpose::SecondDiscOffset);
    // Both discs are centred on the origin as generated.
    let (r, b) = (cfg.radius, cfg.impact_parameter);
    let half_dx = 0.5 * ((4.0 * r * r - b * b).sqrt() + cfg.collision_gap);
    let shift_1 = DVec2::new(-half_dx, -0.5 * b);
    let shift_2 = DVec2::new(half_dx, 0.5 * b);
    let place_1 = |p: DVec2| p + shift_1;
    let place_2 = |p: DVec2| shift_2 - p;
    let n1 = first.cells.len();
    let mut cells: Vec<_> = first
        .cells
        .into_iter()
        .map(|mut c| {
            c.polygon.verts.iter_mut().for_each(|v| *v = place_1(*v));
            c.generator = place_1(c.generator);
            c.centroid = place_1(c.centroid);
            c
        })
        .collect();
    cells.extend(second.cells.into_iter().map(|mut c| {
        // A turn by 180° keeps the vertices counter-clockwise.
        c.polygon.verts.iter_mut().for_each(|v| *v = place_2(*v));
        c.polygon
            .labels
            .iter_mut()
            .filter(|l| **l != SURFACE)
            .for_each(|l| *l += n1 as u32);
        c.generator = place_2(c.generator);
        c.centroid = place_2(c.centroid);
        c
    }));
    let mut sides: Vec<_> = first
        .sides
        .into_iter()
        .map(|mut s| {
            (s.a, s.b) = (place_1(s.a), place_1(s.b));
            s
        })
        .collect();
    sides.extend(second.sides.into_iter().map(|mut s| {
        (s.i, s.j) = (s.i + n1, s.j + n1);
        (s.a, s.b) = (place_2(s.a), place_2(s.b));
        s
    }));
    let n = cells.len();
    Lattice {
        cells,
        sides,
        center: DVec2::ZERO,
        surface: first.surface.into_iter().map(place_1).collect(),
        discarded_area: first.discarded_area + second.discarded_area,
        discarded: first.discarded + second.discarded,
        discs: vec![0, n1, n],
    }
}

/// The two discs moving at each other with zero total momentum; an error
/// if `lattice` is not two discs ([`two_discs`]).
pub fn set_up(cfg: &Config, lattice: &Lattice, bodies: &Bodies) -> Result<Setup, ConfigError> {
    let &[0, split, n] = lattice.discs.as_slice() else {
        return Err(ConfigError {
            key: "loading".into(),
            value: "\"collision\"".into(),
            allowed: "a body of two discs (Simulation::new builds them)".into(),
        });
    };
    debug_assert_eq!(n, bodies.len());
    let m1: f64 = bodies.mass[..split].iter().sum();
    let m2: f64 = bodies.mass[split..].iter().sum();
    let total = m1 + m2;
    let mu = m1 * m2 / total;
    let speed = cfg
        .collision_speed
        .unwrap_or_else(|| (2.0 * cfg.energy / mu).sqrt());
    let (v1, v2) = (speed * m2 / total, -speed * m1 / total);
    let velocities = (0..bodies.len())
        .map(|k| DVec2::new(if k < split { v1 } else { v2 }, 0.0))
        .collect();
    // Where the discs first touch, in disc 1's frame at t = 0: on its
    // circle, at the height of the midpoint between the two centres' lines.
    let c1 = centre_of_mass(bodies, 0..split);
    let s = (0.5 * cfg.impact_parameter / cfg.radius).min(1.0);
    let impact_point = c1 + DVec2::new((1.0 - s * s).sqrt(), s) * cfg.radius;
    Ok(Setup {
        velocities,
        energy: cfg.collision_speed.map_or(cfg.energy, |v| 0.5 * mu * v * v),
        projectile: Vec::new(),
        projectile_mass: 0.0,
        max_speed: speed,
        contact_delay: cfg.collision_gap / speed,
        impact_point,
        boundary: Boundary::Free,
        grips: Default::default(),
        parameters: Parameters {
            collision_speed: Some(speed),
            impact_parameter: Some(cfg.impact_parameter),
            second_disc_from: Some(split),
            ..Parameters::default()
        },
    })
}
