//! Impact on a hard plate (MODEL §1.15; Behera, Kun, McNamara & Herrmann,
//! J. Phys.: Condens. Matter 17, S2439, 2005), `loading = "plate"`.
//!
//! The plate is the rigid, frictionless half-plane x ≥ x_p, just beyond the
//! disc (`plate_offset`). The whole disc starts with the velocity
//! v (cos α, sin α): its normal part v cos α drives it onto the plate, its
//! part v sin α along the plate (`impact_angle_deg` = α). E_0 = ½ m_tot v².
//!
//! A polygon i that overlaps the plate by the area A_ov feels, at the
//! overlap's centroid, the polygon–polygon law with the plate as a body of
//! infinite radius and mass (MODEL §1.7): F_el = E_p h A_ov / L_c with
//! L_c = 2 r_i, viscous normal damping γ_n m_i v_n with
//! γ_n = 2 ζ_n √(k_c / m_i), k_c = E_p h ℓ_c / L_c (ℓ_c the chord of the
//! polygon on the plate's line), the sum clipped at zero, along −x̂, and no
//! friction. So momentum along the plate is conserved exactly.

use super::{Boundary, Parameters, Setup, struck_polygon};
use crate::bodies::Bodies;
use crate::config::Config;
use crate::contact::{Body, ContactLaw, ContactPower, PowerParts};
use crate::geometry::{cross, wall_overlap};
use glam::DVec2;

/// The plate: the half-plane x ≥ `line_x`; or a platen
/// ([`crate::loading::platens`]), either half-plane, moving along x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plate {
    /// Its surface at t = 0, the line x = `line_x` (cm).
    pub line_x: f64,
    /// 1: it fills x ≥ its line (the plate, the right platen); −1: x ≤ its
    /// line (the left platen).
    pub facing: f64,
    /// Its velocity along x (cm/s): 0 for the plate.
    pub velocity: f64,
}

impl Plate {
    /// The fixed plate filling x ≥ `line_x` (cm).
    pub fn fixed(line_x: f64) -> Plate {
        Plate {
            line_x,
            facing: 1.0,
            velocity: 0.0,
        }
    }

    /// Its surface at time `t` (s): x = `line_x` + `velocity` t (cm).
    pub fn line_at(&self, t: f64) -> f64 {
        self.line_x + self.velocity * t
    }
}

/// One polygon's contact with the plate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateContact {
    /// Force on the polygon (dyne).
    pub force: DVec2,
    /// Torque on it about its centre of mass (dyne cm).
    pub torque: f64,
    /// Power of the force's parts on the polygon (erg/s): the pair law's
    /// F·(v_j − v_i), the plate as j at its velocity.
    pub power: ContactPower,
    /// Its parts, the polygon as i and the plate as j.
    pub parts: PowerParts,
    /// Which of the boundary's walls ([`crate::loading::Boundary::walls`]).
    pub wall: u8,
}

/// The force on the plate at the end of one step that touched it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlateForce {
    /// Simulated time (s).
    pub time: f64,
    /// The force on the plate along its normal, +x (dyne): minus the sum of
    /// its forces on the polygons, in polygon order.
    pub force: f64,
    /// Polygons touching it.
    pub contacts: u32,
}

impl Plate {
    /// The force of the plate on polygon `body` with the plate's surface at
    /// `line` (cm), or `None` without overlap (at least `law.min_area`).
    pub fn contact(&self, law: &ContactLaw, body: &Body, line: f64) -> Option<PlateContact> {
        let ov = wall_overlap(body.verts, line, self.facing, law.min_area)?;
        let l_c = 2.0 * body.radius_eq;
        let f_el = law.modulus_thickness * ov.area / l_c;
        let r = ov.centroid - body.x;
        // Normal velocity of the plate relative to the polygon's contact
        // point, along the normal from polygon to plate (facing x̂):
        // negative while they approach.
        let vn = self.facing * (self.velocity - (body.v + r.perp() * body.omega).x);
        let contact_len = if ov.line_length > 0.0 {
            ov.line_length
        } else {
            l_c
        };
        let k_c = law.modulus_thickness * contact_len / l_c;
        let gamma_n = 2.0 * law.damping_ratio * (k_c / body.mass).sqrt();
        let f_n = (f_el - gamma_n * body.mass * vn).max(0.0);
        let force = DVec2::new(-self.facing * f_n, 0.0);
        let parts = PowerParts {
            normal: ov.normal,
            elastic: f_el,
            damping: f_n - f_el,
            friction: 0.0,
            ri: r,
            rj: DVec2::ZERO,
        };
        Some(PlateContact {
            force,
            torque: cross(r, force),
            power: parts.power_at(vn, 0.0),
            parts,
            wall: 0,
        })
    }
}

/// The disc flying onto the plate: every polygon at v (cos α, sin α), the
/// plate `plate_offset` beyond the disc's outermost vertex.
pub fn set_up(cfg: &Config, bodies: &Bodies) -> Setup {
    let m_tot = bodies.total_mass();
    let v = cfg
        .impact_speed
        .unwrap_or_else(|| (2.0 * cfg.energy / m_tot).sqrt());
    let alpha = cfg.impact_angle_deg.to_radians();
    let velocity = DVec2::new(v * libm::cos(alpha), v * libm::sin(alpha));
    let line_x = (0..bodies.len())
        .flat_map(|k| bodies.initial_verts(k))
        .map(|p| p.x)
        .fold(f64::NEG_INFINITY, f64::max)
        + cfg.plate_offset;
    Setup {
        velocities: vec![velocity; bodies.len()],
        energy: cfg.impact_speed.map_or(cfg.energy, |v| 0.5 * m_tot * v * v),
        projectile: Vec::new(),
        projectile_mass: 0.0,
        max_speed: v,
        contact_delay: cfg.plate_offset / velocity.x,
        impact_point: bodies.x0[struck_polygon(bodies, cfg)],
        boundary: Boundary::Plate(Plate::fixed(line_x)),
        grips: Default::default(),
        parameters: Parameters {
            impact_speed: Some(v),
            normal_speed: Some(velocity.x),
            impact_angle_deg: Some(cfg.impact_angle_deg),
            plate_x: Some(line_x),
            ..Parameters::default()
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::tests::square;

    fn law(damping_ratio: f64) -> ContactLaw {
        ContactLaw {
            modulus_thickness: 1e10,
            damping_ratio,
            tangential_damping: 1.0,
            friction: 0.3,
            min_area: 1e-12,
            touch_tolerance: 1e-12,
        }
    }

    #[test]
    fn plate_force_on_a_pressed_square_is_the_formula_by_hand() {
        // A unit square (m = 5 g, r = 1/√π) pressed 0.01 cm into the plate:
        // F = E_p h (s d) / (2 r) along −x at the overlap's centroid, which
        // is on the square's axis: no torque. At rest: no damping.
        let (s, d) = (1.0, 0.01);
        let x = DVec2::new(3.0, 1.0);
        let verts = square(x, s);
        let r = (s * s / std::f64::consts::PI).sqrt();
        let plate = Plate::fixed(x.x + 0.5 * s - d);
        let body = Body {
            verts: &verts,
            x,
            v: DVec2::ZERO,
            omega: 0.0,
            mass: 5.0,
            radius_eq: r,
        };
        let c = plate.contact(&law(0.1), &body, plate.line_x).unwrap();
        let by_hand = 1e10 * s * d / (2.0 * r);
        assert!((c.force.x + by_hand).abs() <= 1e-12 * by_hand, "{c:?}");
        assert_eq!(c.force.y, 0.0);
        assert!(c.torque.abs() <= 1e-12 * by_hand * s);
        assert_eq!(c.power.elastic, 0.0);
        // Moving onto the plate at u: damping γ_n m u added, with
        // k_c = E_p h s / (2r); power −F_el u (elastic) and −γ m u² (damping).
        let u = 300.0;
        let moving = Body {
            v: DVec2::new(u, 40.0),
            ..body
        };
        let c = plate.contact(&law(0.1), &moving, plate.line_x).unwrap();
        let gamma = 2.0 * 0.1 * (1e10 * s / (2.0 * r) / 5.0).sqrt();
        let total = by_hand + gamma * 5.0 * u;
        assert!((c.force.x + total).abs() <= 1e-12 * total, "{c:?}");
        assert!((c.power.elastic + by_hand * u).abs() <= 1e-12 * by_hand * u);
        assert!((c.power.damping + gamma * 5.0 * u * u).abs() <= 1e-9 * gamma * 5.0 * u * u);
        // Off the plate's line: nothing; leaving it fast: clipped at zero.
        let clear = Plate::fixed(x.x + 0.5 * s + 1e-3);
        assert!(clear.contact(&law(0.1), &body, clear.line_x).is_none());
        let leaving = Body {
            v: DVec2::new(-1e6, 0.0),
            ..body
        };
        let c = plate.contact(&law(0.1), &leaving, plate.line_x).unwrap();
        assert_eq!(c.force, DVec2::ZERO);
    }

    #[test]
    fn an_off_centre_overlap_turns_the_polygon_away() {
        // A square sheared so that its upper-right corner reaches furthest:
        // it enters the plate first.
        let x = DVec2::ZERO;
        let verts: Vec<DVec2> = square(x, 1.0)
            .into_iter()
            .map(|p| DVec2::new(p.x + 0.1 * p.y, p.y))
            .collect();
        // Lower-right corner at (0.45, −0.5), upper-right at (0.55, 0.5).
        let plate = Plate::fixed(0.5);
        let body = Body {
            verts: &verts,
            x,
            v: DVec2::ZERO,
            omega: 0.0,
            mass: 5.0,
            radius_eq: 0.56,
        };
        let c = plate.contact(&law(0.0), &body, plate.line_x).unwrap();
        // Centroid above the centre, force along −x: r × F = −r_y F_x > 0.
        assert!(c.force.x < 0.0 && c.torque > 0.0, "{c:?}");
    }
}
