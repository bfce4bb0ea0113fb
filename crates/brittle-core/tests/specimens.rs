//! Specimens other than the disc under each loading that makes sense for
//! them: the run goes, momentum is conserved, the struck polygon is where
//! the shape says.

use brittle_core::config::{Config, Loading, Specimen};
use brittle_core::sim::Simulation;

fn ring() -> Config {
    Config {
        radius: 8.0,
        specimen: Specimen::Ring,
        inner_radius: Some(3.0),
        energy: 5e6,
        ..Config::default()
    }
}

fn rectangle() -> Config {
    Config {
        specimen: Specimen::Rectangle,
        width: Some(16.0),
        height: Some(6.0),
        energy: 5e6,
        ..Config::default()
    }
}

/// 400 steps of each specimen under the projectile, the plate and the
/// explosion: every polygon's forces come in equal and opposite pairs, so
/// the momentum of a free specimen changes only by round-off (the plate
/// pushes, so there only the run is asked to go).
#[test]
fn every_loading_runs_on_a_ring_and_a_rectangle() {
    for shape in [ring(), rectangle()] {
        for loading in [Loading::Projectile, Loading::Plate, Loading::Explosion] {
            let cfg = Config {
                loading,
                ..shape.clone()
            };
            cfg.validate().unwrap();
            let mut sim = Simulation::new(&cfg).unwrap();
            let (p0, _) = sim.momentum();
            for _ in 0..400 {
                sim.step();
            }
            sim.check_health().unwrap();
            if loading != Loading::Plate {
                let (p, _) = sim.momentum();
                let scale = p0
                    .length()
                    .max(sim.loading().max_speed * sim.bodies().total_mass() * 1e-3);
                assert!(
                    (p - p0).length() < 1e-10 * scale,
                    "{:?} {loading:?}: ΔP = {}",
                    cfg.specimen,
                    (p - p0).length()
                );
            }
        }
    }
}

/// A rectangle is struck at the middle of its +x side (within a cell of
/// it), not wherever along that flat side a polygon juts out most.
#[test]
fn a_rectangle_is_struck_at_the_middle_of_its_side() {
    let sim = Simulation::new(&rectangle()).unwrap();
    let at = sim.loading().impact_point;
    assert!((at.x - 8.0).abs() < 1.0 && at.y.abs() < 1.0, "{at}");
}

/// A ring is struck on its outer surface, as the disc is (the surface
/// polygon of largest x), not on its hole's.
#[test]
fn a_ring_is_struck_on_its_outer_surface() {
    let sim = Simulation::new(&ring()).unwrap();
    let at = sim.loading().impact_point;
    assert!(at.length() > 8.0 - 1.0 && at.x > 0.0, "{at}");
}

/// An outline is struck at the middle of its +x end: an L's right side
/// (x = 10, y from −10 to 0) at y ≈ −5, not wherever a polygon juts out
/// most.
#[test]
fn an_outline_is_struck_at_the_middle_of_its_right_side() {
    let l = vec![
        [-10.0, -10.0],
        [10.0, -10.0],
        [10.0, 0.0],
        [0.0, 0.0],
        [0.0, 10.0],
        [-10.0, 10.0],
    ];
    let cfg = Config {
        specimen: Specimen::Polygon,
        outline: Some(vec![l]),
        energy: 5e6,
        ..Config::default()
    };
    let sim = Simulation::new(&cfg).unwrap();
    let at = sim.loading().impact_point;
    assert!(
        (at.x - 10.0).abs() < 1.0 && (at.y + 5.0).abs() < 1.0,
        "{at}"
    );
}

/// The radial projectile aims at an outline's centre of mass, not at the
/// origin: a square outline off the origin (x in [20, 40], y in [10, 30],
/// centre (30, 20)) is struck at about (40, 20) towards (30, 20), along −x;
/// towards the origin it would have v_y/v_x = 0.5.
#[test]
fn the_radial_projectile_aims_at_an_outlines_centre_of_mass() {
    let square = vec![[20.0, 10.0], [40.0, 10.0], [40.0, 30.0], [20.0, 30.0]];
    let cfg = Config {
        specimen: Specimen::Polygon,
        outline: Some(vec![square]),
        energy: 5e6,
        projectile_velocity: brittle_core::config::ProjectileVelocity::Radial,
        ..Config::default()
    };
    let sim = Simulation::new(&cfg).unwrap();
    let k = sim.loading().projectile[0];
    let (v, _) = sim.velocity(k);
    let at = sim.loading().impact_point;
    assert!(
        (at.x - 40.0).abs() < 1.0 && (at.y - 20.0).abs() < 1.0,
        "{at}"
    );
    // Towards (30, 20) from about (40, 20): within a few degrees of −x.
    assert!(v.x < 0.0 && (v.y / v.x).abs() < 0.2, "{v}");
}
