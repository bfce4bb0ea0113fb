//! Polygon–polygon contact force (MODEL §1.7): elastic repulsion
//! F_n^el = E_p h A_ov / L_c normal to the contact line, acting at the overlap
//! centroid; viscous normal damping F_n^d = −γ_n m_eff v_n with
//! γ_n = 2ζ_n √(k_c/m_eff), k_c = E_p h ℓ_c / L_c; total normal force clipped
//! at zero; viscously regularised Coulomb friction
//! F_t = −sign(v_t) min(γ_t m_eff |v_t|, μ F_n).

use crate::geometry::{NO_HINT, Overlap, OverlapScratch, cross, overlap_with};
use glam::DVec2;

/// Overlap areas below this × a² exert no force (shared Voronoi sides at t = 0).
pub const MIN_AREA_FRACTION: f64 = 1e-12;
/// Penetrations below this × a count as touching, not overlapping: the overlap
/// area is then below ~1e-12 a², the [`MIN_AREA_FRACTION`] threshold.
pub const TOUCH_FRACTION: f64 = 1e-12;

/// Material and law constants of the contact model.
#[derive(Clone, Copy, Debug)]
pub struct ContactLaw {
    /// E_p h (dyne/cm).
    pub modulus_thickness: f64,
    /// ζ_n (1).
    pub damping_ratio: f64,
    /// γ_t / γ_n (1).
    pub tangential_damping: f64,
    /// μ (1).
    pub friction: f64,
    /// Minimum overlap area (cm²).
    pub min_area: f64,
    /// Pairs that a separating line divides up to this penetration (cm) are not
    /// in contact: exactly touching bonded pairs are rejected before clipping.
    pub touch_tolerance: f64,
}

/// The two polygons of a pair as the contact law sees them.
#[derive(Clone, Copy, Debug)]
pub struct Body<'a> {
    /// World vertices, CCW (cm).
    pub verts: &'a [DVec2],
    /// Centre of mass (cm).
    pub x: DVec2,
    /// Velocity (cm/s).
    pub v: DVec2,
    /// Angular velocity (rad/s).
    pub omega: f64,
    /// Mass (g).
    pub mass: f64,
    /// Equivalent radius √(A/π) (cm).
    pub radius_eq: f64,
}

/// Power (erg/s) of the parts of contact forces on their pairs: F·(v_j − v_i)
/// at the contact point. Sums over contacts add field by field.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactPower {
    /// Elastic part, F_el v_n.
    pub elastic: f64,
    /// Normal damping, (F_n − F_el) v_n: ≤ 0 except where the zero clip acts.
    pub damping: f64,
    /// Friction, F_t v_t ≤ 0.
    pub friction: f64,
}

impl std::ops::AddAssign for ContactPower {
    fn add_assign(&mut self, o: ContactPower) {
        self.elastic += o.elastic;
        self.damping += o.damping;
        self.friction += o.friction;
    }
}

/// A contact's force split as the ledger books it, with where it acts:
/// enough to evaluate its power at other velocities of its two polygons.
/// Velocity Verlet books the power at the step's end velocities, known only
/// after the force pass (`Simulation::contact_power`; docs/TIMESTEP.md).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerParts {
    /// Unit normal from i to j; the tangent is its `perp()`.
    pub normal: DVec2,
    /// Elastic normal force F_el on j (dyne).
    pub elastic: f64,
    /// Normal damping F_n − F_el on j (dyne).
    pub damping: f64,
    /// Tangential force f_t on j along the tangent (dyne).
    pub friction: f64,
    /// The contact point from i's centre of mass (cm).
    pub ri: DVec2,
    /// The contact point from j's centre of mass (cm).
    pub rj: DVec2,
}

impl PowerParts {
    /// The power of the parts at centre velocities `vi`, `vj` (cm/s) and
    /// angular velocities `wi`, `wj` (rad/s).
    #[inline]
    pub fn power(&self, vi: DVec2, wi: f64, vj: DVec2, wj: f64) -> ContactPower {
        let v_rel = relative_velocity(vi, wi, self.ri, vj, wj, self.rj);
        self.power_at(v_rel.dot(self.normal), v_rel.dot(self.normal.perp()))
    }

    /// The power of the parts at the normal and tangential relative
    /// velocities `vn`, `vt` (cm/s) of the contact point.
    #[inline]
    pub fn power_at(&self, vn: f64, vt: f64) -> ContactPower {
        ContactPower {
            elastic: self.elastic * vn,
            damping: self.damping * vn,
            friction: self.friction * vt,
        }
    }
}

/// Velocity (cm/s) of the contact point on j relative to that on i, the
/// point at `ri` from i's centre and `rj` from j's.
#[inline]
fn relative_velocity(vi: DVec2, wi: f64, ri: DVec2, vj: DVec2, wj: f64, rj: DVec2) -> DVec2 {
    let vi = vi + ri.perp() * wi;
    let vj = vj + rj.perp() * wj;
    vj - vi
}

/// Force of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// Force on j (dyne); i receives its opposite.
    pub force_on_j: DVec2,
    /// Torque on i (dyne cm).
    pub torque_i: f64,
    /// Torque on j (dyne cm).
    pub torque_j: f64,
    /// Power of the contact's force parts on the pair.
    pub power: ContactPower,
    /// The parts themselves, to evaluate the power at other velocities.
    pub parts: PowerParts,
    /// The overlap geometry.
    pub overlap: Overlap,
}

impl ContactLaw {
    /// Contact force between `i` and `j`, or `None` without overlap.
    /// `with_friction` is false for bonded pairs under `bonded_contact = "no-friction"`.
    pub fn force(
        &self,
        scratch: &mut OverlapScratch,
        i: &Body,
        j: &Body,
        with_friction: bool,
    ) -> Option<ContactForce> {
        let mut no_hint = NO_HINT;
        let ov = self.overlap(scratch, i.verts, j.verts, &mut no_hint)?;
        self.force_of(ov, i, j, with_friction)
    }

    /// The overlap of world polygons `a` and `b` if it is large enough to exert
    /// a force (area ≥ `min_area`): the only part of [`ContactLaw::force`]
    /// that needs the vertices, so the hot loop can reject a pair before it
    /// gathers the rest of the two bodies. `hint`: see [`overlap_with`].
    #[inline]
    pub fn overlap(
        &self,
        scratch: &mut OverlapScratch,
        a: &[DVec2],
        b: &[DVec2],
        hint: &mut u8,
    ) -> Option<Overlap> {
        overlap_with(scratch, a, b, self.touch_tolerance, hint)
            .filter(|ov| ov.area >= self.min_area)
    }

    /// The contact force of the overlap `ov` of `i` and `j` (from
    /// [`ContactLaw::overlap`]); `None` when its normal is undefined.
    pub fn force_of(
        &self,
        ov: Overlap,
        i: &Body,
        j: &Body,
        with_friction: bool,
    ) -> Option<ContactForce> {
        let centres = j.x - i.x;
        // Normal ⊥ contact line, pointing from i to j; the line of centres when
        // the contact line is undefined (one polygon inside the other).
        let mut n = if ov.line_length > 0.0 {
            ov.normal
        } else {
            centres.normalize_or_zero()
        };
        if n.dot(centres) < 0.0 {
            n = -n;
        }
        if n == DVec2::ZERO {
            return None;
        }
        let t = n.perp();
        let l_c = 2.0 * i.radius_eq * j.radius_eq / (i.radius_eq + j.radius_eq);
        let f_el = self.modulus_thickness * ov.area / l_c;
        let xc = ov.centroid;
        let (ri, rj) = (xc - i.x, xc - j.x);
        let v_rel = relative_velocity(i.v, i.omega, ri, j.v, j.omega, rj);
        let (vn, vt) = (v_rel.dot(n), v_rel.dot(t));
        let m_eff = i.mass * j.mass / (i.mass + j.mass);
        // k_c uses ℓ_c, or the equivalent diameter when the line is undefined.
        let contact_len = if ov.line_length > 0.0 {
            ov.line_length
        } else {
            l_c
        };
        let k_c = self.modulus_thickness * contact_len / l_c;
        let gamma_n = 2.0 * self.damping_ratio * (k_c / m_eff).sqrt();
        let f_n = (f_el - gamma_n * m_eff * vn).max(0.0);
        let f_t = if with_friction && self.friction > 0.0 {
            let viscous = self.tangential_damping * gamma_n * m_eff * vt.abs();
            -vt.signum() * viscous.min(self.friction * f_n)
        } else {
            0.0
        };
        let f = n * f_n + t * f_t;
        let parts = PowerParts {
            normal: n,
            elastic: f_el,
            damping: f_n - f_el,
            friction: f_t,
            ri,
            rj,
        };
        Some(ContactForce {
            force_on_j: f,
            torque_i: cross(ri, -f),
            torque_j: cross(rj, f),
            power: parts.power_at(vn, vt),
            parts,
            overlap: ov,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::tests::square;

    fn law() -> ContactLaw {
        ContactLaw {
            modulus_thickness: 1e10,
            damping_ratio: 0.1,
            tangential_damping: 1.0,
            friction: 0.3,
            min_area: 1e-12,
            touch_tolerance: 1e-12,
        }
    }

    fn body(verts: &[DVec2], x: DVec2, v: DVec2) -> Body<'_> {
        Body {
            verts,
            x,
            v,
            omega: 0.0,
            mass: 5.0,
            radius_eq: (1.0 / std::f64::consts::PI).sqrt(),
        }
    }

    #[test]
    fn shared_edge_gives_no_force() {
        let (a, b) = (square(DVec2::ZERO, 1.0), square(DVec2::new(1.0, 0.0), 1.0));
        let f = law().force(
            &mut OverlapScratch::default(),
            &body(&a, DVec2::ZERO, DVec2::ZERO),
            &body(&b, DVec2::new(1.0, 0.0), DVec2::ZERO),
            true,
        );
        assert!(f.is_none());
    }

    #[test]
    fn static_overlap_of_squares_gives_elastic_force_along_x() {
        // Unit squares overlapping by δ = 0.01 along x: A = 0.01, L_c = r, F = E_p h A / r.
        let d = 0.01;
        let (a, b) = (
            square(DVec2::ZERO, 1.0),
            square(DVec2::new(1.0 - d, 0.0), 1.0),
        );
        let bi = body(&a, DVec2::ZERO, DVec2::ZERO);
        let bj = body(&b, DVec2::new(1.0 - d, 0.0), DVec2::ZERO);
        let f = law()
            .force(&mut OverlapScratch::default(), &bi, &bj, true)
            .unwrap();
        let expect = 1e10 * d / bi.radius_eq;
        assert!((f.force_on_j.x - expect).abs() < 1e-9 * expect);
        assert!(f.force_on_j.y.abs() < 1e-9 * expect);
        // Applied at the overlap centroid on the line of centres: no torque.
        assert!(f.torque_i.abs() < 1e-9 * expect && f.torque_j.abs() < 1e-9 * expect);
    }

    #[test]
    fn damping_opposes_approach_and_friction_opposes_sliding() {
        let d = 0.01;
        let (a, b) = (
            square(DVec2::ZERO, 1.0),
            square(DVec2::new(1.0 - d, 0.0), 1.0),
        );
        let bi = body(&a, DVec2::ZERO, DVec2::ZERO);
        let approach = body(&b, DVec2::new(1.0 - d, 0.0), DVec2::new(-10.0, 5.0));
        let still = body(&b, DVec2::new(1.0 - d, 0.0), DVec2::ZERO);
        let fa = law()
            .force(&mut OverlapScratch::default(), &bi, &approach, true)
            .unwrap();
        let fs = law()
            .force(&mut OverlapScratch::default(), &bi, &still, true)
            .unwrap();
        assert!(fa.force_on_j.x > fs.force_on_j.x);
        assert!(fa.force_on_j.y < 0.0, "friction must oppose v_t > 0");
        assert!(fa.power.damping < 0.0 && fa.power.friction < 0.0);
        assert!(fa.force_on_j.y.abs() <= 0.3 * fa.force_on_j.x + 1e-9);
    }
}
