//! The loadings (MODEL §1.9, §1.15): how the input energy E_0 enters the
//! body. A loading builds the body ([`body`]: one disc, or two for a
//! collision), gives the polygons their initial velocities ([`set_up`]),
//! and may add a boundary force at every step ([`Boundary`]: the plate's).
//! Beams, contacts, the integrator, breaking, fragments and outputs are the
//! same for all of them.
//!
//! | `loading` | set-up | E_0 | control key |
//! |---|---|---|---|
//! | `projectile` | a few polygons at +x move along −x ([`projectile`]) | ½ M_p v₀² | `energy` |
//! | `plate` | the disc flies onto a rigid plate at x = const ([`plate`]) | ½ m_tot v² | `impact_speed` |
//! | `collision` | two discs fly at each other ([`collision`]) | ½ μ V² | `collision_speed` |
//! | `explosion` | v = ε̇ (X − X_c) ([`explosion`]) | Σ ½ m v² | `strain_rate` |
//! | `platens` | at rest between two rigid platens closing at u each ([`platens`]) | their work so far | `platen_speed` |

pub mod collision;
pub mod explosion;
pub mod plate;
pub mod platens;
pub mod projectile;

use crate::beam::Beams;
use crate::bodies::Bodies;
use crate::config::{Config, ConfigError, Loading, Specimen};
use crate::lattice::Lattice;
use glam::DVec2;

/// What a loading sets up at t = 0.
#[derive(Clone, Debug)]
pub struct Setup {
    /// Initial velocity (cm/s) of every polygon; none spins.
    pub velocities: Vec<DVec2>,
    /// The input energy E_0 (erg): `energy`, or what the loading's speed
    /// key gives when it is set (½ m_tot v² for the plate, …).
    pub energy: f64,
    /// The projectile's polygons, its centre first (empty for the other
    /// loadings).
    pub projectile: Vec<usize>,
    /// M_p (g); 0 for the other loadings.
    pub projectile_mass: f64,
    /// The fastest approach at t = 0 (cm/s): the projectile's or the
    /// plate's speed, the two discs' closing speed, the field's largest:
    /// how far contacts close in a step.
    pub max_speed: f64,
    /// When the impact can begin (s): the time to close the gap to the
    /// plate or between the discs at the initial speed; 0 otherwise. The
    /// stop rule counts from it.
    pub contact_delay: f64,
    /// The point (cm, at t = 0) from which crack classes are measured:
    /// where the projectile or the plate strikes, where the two discs
    /// first touch, or the centre of the explosion.
    pub impact_point: DVec2,
    /// The boundary the step applies.
    pub boundary: Boundary,
    /// Polygons whose x is driven at their initial velocity (infinite mass
    /// along x): a tension test's grips, the left end's then the right
    /// end's, ascending (empty for every other loading).
    pub grips: [Vec<usize>; 2],
    /// The loading's resolved control parameters, for summary.json.
    pub parameters: Parameters,
}

/// A loading's resolved control parameters (summary.json); each present
/// only for its loading. Units: cgs, angles in degrees.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Parameters {
    /// Plate: the disc's speed v (cm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_speed: Option<f64>,
    /// Plate: its component v cos α along the plate's normal (cm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_speed: Option<f64>,
    /// Plate: the angle α of the velocity to the plate's normal (degree).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_angle_deg: Option<f64>,
    /// Plate: the plate's line x = const (cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plate_x: Option<f64>,
    /// Collision: the relative speed V (cm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_speed: Option<f64>,
    /// Collision: the impact parameter b (cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_parameter: Option<f64>,
    /// Collision: the first polygon of the second disc (polygons below it
    /// are the first disc's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub second_disc_from: Option<usize>,
    /// Explosion: the strain rate ε̇ (1/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain_rate: Option<f64>,
    /// Platens: each platen's speed u (cm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platen_speed: Option<f64>,
}

impl Parameters {
    /// The loading these are the parameters of (none: the projectile's).
    pub fn loading(&self) -> Loading {
        if self.normal_speed.is_some() {
            Loading::Plate
        } else if self.collision_speed.is_some() {
            Loading::Collision
        } else if self.strain_rate.is_some() {
            Loading::Explosion
        } else if self.platen_speed.is_some() {
            Loading::Platens
        } else {
            Loading::Projectile
        }
    }
}

/// A force the loading adds at every step, beside beams and contacts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Boundary {
    /// None: the body is free.
    Free,
    /// The rigid frictionless plate.
    Plate(plate::Plate),
    /// The two platens, left then right.
    Platens([plate::Plate; 2]),
}

impl Boundary {
    /// Its rigid walls: none, the plate, or the two platens (left, right).
    pub fn walls(&self) -> &[plate::Plate] {
        match self {
            Boundary::Free => &[],
            Boundary::Plate(p) => std::slice::from_ref(p),
            Boundary::Platens(p) => p,
        }
    }
}

/// The body of the loading: the disc of `cfg`, or for a collision the two
/// discs, each its own lattice.
pub fn body(cfg: &Config) -> Lattice {
    match cfg.loading {
        Loading::Collision => collision::two_discs(cfg),
        _ => Lattice::generate(cfg),
    }
}

/// The loading's initial velocities and boundary on the built body; the
/// projectile may cut its beams (`projectile_beams = "cut"`).
pub fn set_up(
    cfg: &Config,
    lattice: &Lattice,
    bodies: &Bodies,
    beams: &mut Beams,
) -> Result<Setup, ConfigError> {
    match cfg.loading {
        Loading::Projectile => projectile::set_up(cfg, bodies, beams),
        Loading::Plate => Ok(plate::set_up(cfg, bodies)),
        Loading::Collision => collision::set_up(cfg, lattice, bodies),
        Loading::Explosion => Ok(explosion::set_up(cfg, bodies)),
        Loading::Platens => platens::set_up(cfg, bodies),
    }
}

/// Where the specimen is struck: the projectile's centre polygon and the
/// plate's impact point. A disc's and a ring's [`outermost_polygon`]; a
/// rectangle's surface polygon nearest the middle of its +x side, and an
/// outline's nearest the middle of its +x end (the y range of its vertices
/// within a cell of its largest x): the largest-x polygon would be anywhere
/// along a flat side (ties: the lowest id).
pub fn struck_polygon(bodies: &Bodies, cfg: &Config) -> usize {
    let nearest = |target: DVec2| {
        (0..bodies.len())
            .filter(|&k| bodies.on_surface[k])
            .min_by(|&a, &b| {
                let d = |k: usize| bodies.x0[k].distance_squared(target);
                d(a).total_cmp(&d(b)).then(a.cmp(&b))
            })
            .expect("a specimen has surface polygons")
    };
    match cfg.specimen {
        Specimen::Disc | Specimen::Ring => outermost_polygon(bodies),
        Specimen::Rectangle => nearest(DVec2::new(
            0.5 * cfg.width.expect("a validated rectangle"),
            0.0,
        )),
        Specimen::Polygon => {
            // The middle of the outline's +x end: of its vertices within a
            // cell of the largest x, the middle of their y.
            let outer = &cfg.outline.as_deref().expect("a validated outline")[0];
            let x = outer.iter().map(|p| p[0]).fold(f64::MIN, f64::max);
            let end = outer.iter().filter(|p| p[0] >= x - cfg.cell_size);
            let (lo, hi) = end.fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p[1]), h.max(p[1])));
            nearest(DVec2::new(x, 0.5 * (lo + hi)))
        }
    }
}

/// The surface polygon whose centre of mass has the largest x (ties: the
/// lowest id): the projectile's centre, the polygon that meets the plate.
pub fn outermost_polygon(bodies: &Bodies) -> usize {
    (0..bodies.len())
        .filter(|&k| bodies.on_surface[k])
        .max_by(|&a, &b| bodies.x0[a].x.total_cmp(&bodies.x0[b].x).then(b.cmp(&a)))
        .expect("a disc has surface polygons")
}

/// The centre of mass (cm) of the polygons `range` at t = 0, summed in id
/// order.
pub fn centre_of_mass(bodies: &Bodies, range: std::ops::Range<usize>) -> DVec2 {
    let mass: f64 = bodies.mass[range.clone()].iter().sum();
    range.fold(DVec2::ZERO, |s, k| s + bodies.x0[k] * bodies.mass[k]) / mass
}
