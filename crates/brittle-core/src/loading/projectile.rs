//! The projectile (MODEL §1.9), `loading = "projectile"`: the surface
//! polygon with the largest x, plus its nearest polygons up to the target
//! M_p (`projectile_mass`: a fraction of m_tot, or grams), or plus
//! `projectile_shells` shells of its beam neighbours, all given the speed
//! v₀ = √(2E_0/M_p) so that their kinetic energy is exactly E_0.

use super::{Boundary, Parameters, Setup, struck_polygon};
use crate::beam::Beams;
use crate::bodies::Bodies;
use crate::config::{Config, ConfigError, ProjectileBeams, ProjectileVelocity, Specimen};
use glam::DVec2;

/// The projectile's polygons and velocities; with `projectile_beams =
/// "cut"`, `beams` loses those between projectile and target.
pub fn set_up(cfg: &Config, bodies: &Bodies, beams: &mut Beams) -> Result<Setup, ConfigError> {
    let projectile = projectile_polygons(bodies, beams, cfg)?;
    if cfg.projectile_beams == ProjectileBeams::Cut {
        let mut is_p = vec![false; bodies.len()];
        projectile.iter().for_each(|&k| is_p[k] = true);
        let keep: Vec<bool> = (0..beams.len())
            .map(|b| is_p[beams.i[b] as usize] == is_p[beams.j[b] as usize])
            .collect();
        *beams = beams.retain(&keep, cfg);
    }
    let (velocities, v0, mass) = initial_velocities(bodies, &projectile, cfg);
    Ok(Setup {
        velocities,
        energy: cfg.energy,
        impact_point: bodies.x0[projectile[0]],
        projectile,
        projectile_mass: mass,
        max_speed: v0,
        contact_delay: 0.0,
        boundary: Boundary::Free,
        grips: Default::default(),
        parameters: Parameters::default(),
    })
}

/// Which polygons form the projectile: the centre polygon first, then the
/// others in ascending id order. An error if the target M_p is half the
/// disc's mass or more (the projectile would be most of the target).
pub fn projectile_polygons(
    bodies: &Bodies,
    beams: &Beams,
    cfg: &Config,
) -> Result<Vec<usize>, ConfigError> {
    let centre = struck_polygon(bodies, cfg);
    let total = bodies.total_mass();
    let member = match cfg
        .projectile_mass
        .target(cfg.projectile_mass_fraction, total)
    {
        None => by_shells(centre, beams, bodies.len(), cfg.projectile_shells),
        Some(target) => {
            if target >= 0.5 * total {
                return Err(ConfigError {
                    key: "projectile_mass".into(),
                    value: target.to_string(),
                    allowed: format!("below half the disc's mass, {:.6e} g", 0.5 * total),
                });
            }
            by_mass(centre, bodies, target)
        }
    };
    let mut all: Vec<usize> = (0..bodies.len())
        .filter(|&k| member[k] && k != centre)
        .collect();
    all.insert(0, centre);
    Ok(all)
}

/// Membership of the centre polygon and `shells` shells of beam neighbours.
fn by_shells(centre: usize, beams: &Beams, n: usize, shells: u32) -> Vec<bool> {
    let mut member = vec![false; n];
    member[centre] = true;
    let mut shell = vec![centre];
    for _ in 0..shells {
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
    member
}

/// Membership of the centre polygon and the polygons nearest it (distance
/// between centres of mass at t = 0, ties by id), taken in that order while
/// each brings the mass closer to `target` (g): while M + m_next/2 < target.
/// M_p is then within half a polygon's mass of `target`, unless the centre
/// polygon alone is heavier.
fn by_mass(centre: usize, bodies: &Bodies, target: f64) -> Vec<bool> {
    let c = bodies.x0[centre];
    let mut nearest: Vec<usize> = (0..bodies.len()).filter(|&k| k != centre).collect();
    nearest.sort_by(|&a, &b| {
        let (da, db) = (
            bodies.x0[a].distance_squared(c),
            bodies.x0[b].distance_squared(c),
        );
        da.total_cmp(&db).then(a.cmp(&b))
    });
    let mut member = vec![false; bodies.len()];
    member[centre] = true;
    let mut mass = bodies.mass[centre];
    for k in nearest {
        if mass + 0.5 * bodies.mass[k] >= target {
            break;
        }
        member[k] = true;
        mass += bodies.mass[k];
    }
    member
}

/// Initial velocities (cm/s) of all polygons: v₀ along −x (or towards the
/// centre: a disc's or a ring's at the origin, another specimen's centre of
/// mass, which an outline need not have at the origin) for the projectile,
/// zero elsewhere. Returns them with v₀ and M_p (g).
fn initial_velocities(
    bodies: &Bodies,
    projectile: &[usize],
    cfg: &Config,
) -> (Vec<DVec2>, f64, f64) {
    let mass: f64 = projectile.iter().map(|&k| bodies.mass[k]).sum();
    let v0 = (2.0 * cfg.energy / mass).sqrt();
    let centre = match cfg.specimen {
        Specimen::Disc | Specimen::Ring => DVec2::ZERO,
        Specimen::Rectangle | Specimen::Polygon => super::centre_of_mass(bodies, 0..bodies.len()),
    };
    let mut v = vec![DVec2::ZERO; bodies.len()];
    for &k in projectile {
        v[k] = match cfg.projectile_velocity {
            ProjectileVelocity::Parallel => DVec2::new(-v0, 0.0),
            ProjectileVelocity::Radial => -(bodies.x0[k] - centre).normalize() * v0,
        };
    }
    (v, v0, mass)
}

#[cfg(test)]
mod tests {
    use crate::config::{Config, ProjectileMass};
    use crate::sim::Simulation;

    fn disc(
        projectile_mass: ProjectileMass,
        seed: u64,
    ) -> Result<Simulation, crate::config::ConfigError> {
        Simulation::new(&Config {
            radius: 10.0,
            seed,
            projectile_mass,
            ..Config::default()
        })
    }

    #[test]
    fn projectile_by_mass_is_the_nearest_polygons_up_to_the_target() {
        for seed in 1..=4 {
            let sim = disc(ProjectileMass::Grams(25.0), seed).unwrap();
            let (b, p) = (sim.bodies(), &sim.loading().projectile);
            let c = b.x0[p[0]];
            let mut member = vec![false; b.len()];
            p.iter().for_each(|&k| member[k] = true);
            // Nearest first: no polygon left out is nearer than one taken.
            let dist = |k: usize| b.x0[k].distance(c);
            let far_in = p.iter().map(|&k| dist(k)).fold(0.0, f64::max);
            let near_out = (0..b.len())
                .filter(|&k| !member[k])
                .map(dist)
                .fold(f64::INFINITY, f64::min);
            assert!(far_in <= near_out, "seed {seed}: {far_in} > {near_out}");
            // The mass: within half a polygon of 25 g, and what v₀ used.
            let m: f64 = p.iter().map(|&k| b.mass[k]).sum();
            let half_largest = 0.5 * b.mass.iter().copied().fold(0.0, f64::max);
            assert!((m - 25.0).abs() <= half_largest, "seed {seed}: M_p = {m}");
            assert_eq!(sim.loading().projectile_mass, m);
            // The centre first, the rest ascending.
            assert!(p[1..].windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn projectile_by_shells_without_a_mass_and_no_heavier_than_half_the_disc() {
        // Without a mass: the centre and exactly the polygons it shares a
        // beam with (one shell, the default).
        let sim = disc(ProjectileMass::Shells, 1).unwrap();
        let (beams, centre) = (sim.beams(), sim.loading().projectile[0]);
        let mut first_shell: Vec<usize> = (0..beams.len())
            .filter_map(|b| {
                let (i, j) = (beams.i[b] as usize, beams.j[b] as usize);
                (i == centre).then_some(j).or((j == centre).then_some(i))
            })
            .collect();
        first_shell.sort_unstable();
        assert_eq!(sim.loading().projectile[1..], first_shell[..]);
        let half = 0.5 * sim.bodies().total_mass();
        let err = disc(ProjectileMass::Grams(half), 1).err().expect("refused");
        assert_eq!(err.key, "projectile_mass");
        assert!(disc(ProjectileMass::Grams(0.99 * half), 1).is_ok());
        for bad in [0.0, -3.0, f64::NAN, f64::INFINITY] {
            let cfg = Config {
                projectile_mass: ProjectileMass::Grams(bad),
                ..Config::default()
            };
            assert_eq!(cfg.validate().unwrap_err().key, "projectile_mass");
        }
    }

    #[test]
    fn projectile_by_fraction_is_that_share_of_each_disc() {
        // The default: M_p = 2.18e-3 m_tot, the same polygons as the mass
        // in grams that the fraction gives for this disc.
        for seed in 1..=3 {
            let sim = disc(ProjectileMass::Fraction, seed).unwrap();
            let m_tot = sim.bodies().total_mass();
            let target = crate::config::DEFAULT_PROJECTILE_MASS_FRACTION * m_tot;
            let half_largest = 0.5 * sim.bodies().mass.iter().copied().fold(0.0, f64::max);
            assert!((sim.loading().projectile_mass - target).abs() <= half_largest);
            let by_grams = disc(ProjectileMass::Grams(target), seed).unwrap();
            assert_eq!(
                sim.loading().projectile,
                by_grams.loading().projectile,
                "seed {seed}"
            );
        }
        // At R = 20 cm the default fraction's target is the 13.7 g of
        // docs/projectile (m_tot ≈ ρ h π R² = 6,283 g; the cut disc's within
        // 1%), and M_p is within half a polygon of it.
        let sim = Simulation::new(&Config::default()).unwrap();
        let target = crate::config::DEFAULT_PROJECTILE_MASS_FRACTION * sim.bodies().total_mass();
        assert!((target - 13.7).abs() < 0.01 * 13.7, "target {target} g");
        let half_largest = 0.5 * sim.bodies().mass.iter().copied().fold(0.0, f64::max);
        assert!((sim.loading().projectile_mass - target).abs() <= half_largest);
    }
}
