//! The projectile (MODEL §1.9): the surface polygon with the largest x, plus
//! `projectile_shells` shells of its beam neighbours, all given the speed
//! v₀ = √(2E_0/M_p) so that their kinetic energy is exactly E_0.

use crate::beam::Beams;
use crate::bodies::Bodies;
use crate::config::{Config, ProjectileVelocity};
use glam::DVec2;

/// Which polygons form the projectile: the centre polygon first, then the
/// shells in ascending id order.
pub fn projectile_polygons(bodies: &Bodies, beams: &Beams, cfg: &Config) -> Vec<usize> {
    let centre = (0..bodies.len())
        .filter(|&k| bodies.on_surface[k])
        .max_by(|&a, &b| bodies.x0[a].x.total_cmp(&bodies.x0[b].x).then(b.cmp(&a)))
        .expect("a disc has surface polygons");
    let mut member = vec![false; bodies.len()];
    member[centre] = true;
    let mut shell = vec![centre];
    for _ in 0..cfg.projectile_shells {
        let mut next = Vec::new();
        for b in 0..beams.len() {
            let (i, j) = (beams.i[b] as usize, beams.j[b] as usize);
            for (p, q) in [(i, j), (j, i)] {
                if shell.contains(&p) && !member[q] {
                    member[q] = true;
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        shell = next;
    }
    let mut all: Vec<usize> = (0..bodies.len())
        .filter(|&k| member[k] && k != centre)
        .collect();
    all.insert(0, centre);
    all
}

/// Initial velocities (cm/s) of all polygons: v₀ along −x (or towards the disc
/// centre) for the projectile, zero elsewhere. Returns them with v₀ and M_p (g).
pub fn initial_velocities(
    bodies: &Bodies,
    projectile: &[usize],
    cfg: &Config,
) -> (Vec<DVec2>, f64, f64) {
    let mass: f64 = projectile.iter().map(|&k| bodies.mass[k]).sum();
    let v0 = (2.0 * cfg.energy / mass).sqrt();
    let mut v = vec![DVec2::ZERO; bodies.len()];
    for &k in projectile {
        v[k] = match cfg.projectile_velocity {
            ProjectileVelocity::Parallel => DVec2::new(-v0, 0.0),
            ProjectileVelocity::Radial => -bodies.x0[k].normalize() * v0,
        };
    }
    (v, v0, mass)
}
