//! Explosion (MODEL §1.15; Kun & Herrmann 1996), `loading = "explosion"`:
//! the body is loaded from inside by the velocity field of a uniform
//! expansion, v_k = ε̇ (X_k − X_c) for every polygon's centre of mass X_k
//! about the disc's centre of mass X_c, and no spin (the field has no
//! curl). The strain rate ε̇ (`strain_rate`, 1/s) is the control
//! parameter; E_0 = Σ ½ m_k v_k² = ½ ε̇² Σ m_k |X_k − X_c|².

use super::{Boundary, Parameters, Setup, centre_of_mass};
use crate::bodies::Bodies;
use crate::config::Config;
use glam::DVec2;

/// The expansion field of `strain_rate`, or of the ε̇ whose field carries
/// `energy`.
pub fn set_up(cfg: &Config, bodies: &Bodies) -> Setup {
    let centre = centre_of_mass(bodies, 0..bodies.len());
    // Σ m |X − X_c|² (g cm²): the field's kinetic energy is ½ ε̇² times it.
    let second_moment: f64 = (0..bodies.len())
        .map(|k| bodies.mass[k] * bodies.x0[k].distance_squared(centre))
        .sum();
    let rate = cfg
        .strain_rate
        .unwrap_or_else(|| (2.0 * cfg.energy / second_moment).sqrt());
    let velocities: Vec<DVec2> = bodies.x0.iter().map(|&x| (x - centre) * rate).collect();
    let max_speed = velocities.iter().map(|v| v.length()).fold(0.0, f64::max);
    Setup {
        velocities,
        energy: cfg
            .strain_rate
            .map_or(cfg.energy, |r| 0.5 * r * r * second_moment),
        projectile: Vec::new(),
        projectile_mass: 0.0,
        max_speed,
        contact_delay: 0.0,
        impact_point: centre,
        boundary: Boundary::Free,
        grips: Default::default(),
        parameters: Parameters {
            strain_rate: Some(rate),
            ..Parameters::default()
        },
    }
}
