//! Beams (MODEL §1.5) and their breaking (§1.6).
//!
//! Co-rotational kinematics: strain ε = (l − l_0)/l_0 and end angles
//! θ = wrap(Δφ − Δα) relative to the chord, which has turned by Δα since t = 0.
//! Axial force N = E_b A_b ε; end moments
//! M_i = k_b[(4+Φ)θ_i + (2−Φ)θ_j], M_j = k_b[(2−Φ)θ_i + (4+Φ)θ_j],
//! k_b = E_b I_b/(l_0(1+Φ)); shear T = (M_i + M_j)/l with the *current* length
//! l, which makes the forces exactly −∇U_b and the torque on the pair exactly
//! zero (MODEL writes l_0 here, equal to first order).

use crate::config::{CompressionBreaking, Config};
use crate::geometry::cross;
use crate::lattice::Lattice;
use glam::DVec2;
use std::f64::consts::PI;

/// All beams, as arrays per property. Index = beam id.
#[derive(Clone, Debug)]
pub struct Beams {
    /// First polygon.
    pub i: Vec<u32>,
    /// Second polygon.
    pub j: Vec<u32>,
    /// Rest length l_0 = |X_j − X_i| at t = 0 (cm).
    pub l0: Vec<f64>,
    /// Unit axis e_0 at t = 0.
    pub e0: Vec<DVec2>,
    /// Width d: length of the common side (cm).
    pub width: Vec<f64>,
    /// Axial stiffness E_b A_b / l_0 (dyne/cm), A_b = d h.
    pub k_axial: Vec<f64>,
    /// Bending prefactor k_b = E_b I_b /(l_0 (1+Φ)) (dyne cm), I_b = h d³/12.
    pub k_bend: Vec<f64>,
    /// Timoshenko shear parameter Φ (1).
    pub phi: Vec<f64>,
    /// End points of the common side at t = 0 (cm): the crack when broken.
    pub side: Vec<[DVec2; 2]>,
    /// Whether the beam is intact.
    pub intact: Vec<bool>,
}

/// Strain and end angles of one beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Current length l (cm).
    pub length: f64,
    /// Current unit axis x̂ = (X_j − X_i)/l.
    pub axis: DVec2,
    /// Longitudinal strain ε (1).
    pub strain: f64,
    /// End angle θ_i (rad), in (−π, π].
    pub theta_i: f64,
    /// End angle θ_j (rad), in (−π, π].
    pub theta_j: f64,
}

/// Forces and moments of one beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Response {
    /// Axial force N (dyne), positive in tension.
    pub axial: f64,
    /// Shear force T (dyne).
    pub shear: f64,
    /// End moment M_i (dyne cm).
    pub moment_i: f64,
    /// End moment M_j (dyne cm).
    pub moment_j: f64,
}

impl Response {
    /// The beam's force on its end i (dyne) along the current unit axis
    /// `axis` (i → j): N x̂ − T x̂⊥; end j receives the opposite. The torques
    /// are −M_i on i and −M_j on j.
    #[inline]
    pub fn force_on_i(&self, axis: DVec2) -> DVec2 {
        axis * self.axial - axis.perp() * self.shear
    }
}

/// Wrap an angle into (−π, π].
#[inline]
pub fn wrap(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let mut w = a % (2.0 * PI);
    if w > PI {
        w -= 2.0 * PI;
    } else if w <= -PI {
        w += 2.0 * PI;
    }
    w
}

impl Beams {
    /// One beam per shared side of the lattice, joining the centroids.
    pub fn from_lattice(lat: &Lattice, cfg: &Config) -> Beams {
        let n = lat.sides.len();
        let mut b = Beams {
            i: Vec::with_capacity(n),
            j: Vec::with_capacity(n),
            l0: Vec::with_capacity(n),
            e0: Vec::with_capacity(n),
            width: Vec::with_capacity(n),
            k_axial: Vec::with_capacity(n),
            k_bend: Vec::with_capacity(n),
            phi: Vec::with_capacity(n),
            side: Vec::with_capacity(n),
            intact: Vec::with_capacity(n),
        };
        for s in &lat.sides {
            let d = lat.cells[s.j].centroid - lat.cells[s.i].centroid;
            let width = s.a.distance(s.b);
            b.push(s.i, s.j, d, width, [s.a, s.b], cfg);
        }
        b
    }

    /// Add one beam from polygon `i` to `j` with axis vector `d = X_j − X_i` at t = 0.
    pub fn push(
        &mut self,
        i: usize,
        j: usize,
        d: DVec2,
        width: f64,
        side: [DVec2; 2],
        cfg: &Config,
    ) {
        let l0 = d.length();
        let h = cfg.thickness;
        let phi = cfg.beam_phi(width, l0);
        let area = width * h;
        // Products, not `powi` (unspecified precision): the same bits everywhere.
        let second_moment = h * (width * width * width) / 12.0;
        self.i.push(i as u32);
        self.j.push(j as u32);
        self.l0.push(l0);
        self.e0.push(d / l0);
        self.width.push(width);
        self.k_axial.push(cfg.beam_modulus * area / l0);
        self.k_bend
            .push(cfg.beam_modulus * second_moment / (l0 * (1.0 + phi)));
        self.phi.push(phi);
        self.side.push(side);
        self.intact.push(true);
    }

    /// An empty beam set.
    pub fn empty() -> Beams {
        Beams {
            i: vec![],
            j: vec![],
            l0: vec![],
            e0: vec![],
            width: vec![],
            k_axial: vec![],
            k_bend: vec![],
            phi: vec![],
            side: vec![],
            intact: vec![],
        }
    }

    /// The beams whose `keep` flag is set, in order, their constants
    /// recomputed from `cfg` as when built.
    pub fn retain(&self, keep: &[bool], cfg: &Config) -> Beams {
        let mut out = Beams::empty();
        for b in (0..self.len()).filter(|&b| keep[b]) {
            out.push(
                self.i[b] as usize,
                self.j[b] as usize,
                self.e0[b] * self.l0[b],
                self.width[b],
                self.side[b],
                cfg,
            );
        }
        out
    }

    /// Number of beams.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// Whether there are no beams.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    /// Kinematics of beam `b` for centres `xi`, `xj` and rotations `phi_i`, `phi_j`
    /// (rad, relative to t = 0).
    #[inline]
    pub fn kinematics(&self, b: usize, xi: DVec2, xj: DVec2, phi_i: f64, phi_j: f64) -> Kinematics {
        let d = xj - xi;
        let length = d.length();
        let axis = d / length;
        let e0 = self.e0[b];
        // libm, not the platform's atan2: the same bits on every machine.
        let chord_turn = libm::atan2(cross(e0, axis), e0.dot(axis));
        Kinematics {
            length,
            axis,
            strain: (length - self.l0[b]) / self.l0[b],
            theta_i: wrap(phi_i - chord_turn),
            theta_j: wrap(phi_j - chord_turn),
        }
    }

    /// Forces and moments of beam `b` in the state `k`.
    #[inline]
    pub fn response(&self, b: usize, k: &Kinematics) -> Response {
        let phi = self.phi[b];
        let kb = self.k_bend[b];
        let moment_i = kb * ((4.0 + phi) * k.theta_i + (2.0 - phi) * k.theta_j);
        let moment_j = kb * ((2.0 - phi) * k.theta_i + (4.0 + phi) * k.theta_j);
        Response {
            axial: self.k_axial[b] * (k.length - self.l0[b]),
            shear: (moment_i + moment_j) / k.length,
            moment_i,
            moment_j,
        }
    }

    /// Elastic energy U_b of beam `b` in state `k` (erg):
    /// ½ (E_b A_b/l_0)(l − l_0)² + (k_b/2)[(4+Φ)(θ_i² + θ_j²) + 2(2−Φ)θ_iθ_j].
    #[inline]
    pub fn energy(&self, b: usize, k: &Kinematics) -> f64 {
        let dl = k.length - self.l0[b];
        let phi = self.phi[b];
        let (ti, tj) = (k.theta_i, k.theta_j);
        0.5 * self.k_axial[b] * dl * dl
            + 0.5
                * self.k_bend[b]
                * ((4.0 + phi) * (ti * ti + tj * tj) + 2.0 * (2.0 - phi) * ti * tj)
    }
}

/// Which term of the breaking rule dominated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BreakMode {
    /// (ε/ε_max)² ≥ max|θ|/θ_max.
    Stretching,
    /// max|θ|/θ_max > (ε/ε_max)².
    Bending,
}

/// The two terms of the breaking rule: (max(ε, 0)/ε_max)² and
/// max(|θ_i|, |θ_j|)/θ_max.
#[inline]
pub fn rule_terms(k: &Kinematics, cfg: &Config) -> (f64, f64) {
    let s = k.strain.max(0.0) / cfg.strain_max;
    let stretch = s * s;
    let bend = k.theta_i.abs().max(k.theta_j.abs()) / cfg.theta_max;
    (stretch, bend)
}

/// The breaking rule of MODEL §1.6:
/// `(ε/ε_max)² + max(|θ_i|, |θ_j|)/θ_max ≥ 1` with the side condition ε ≥ 0 read
/// as `cfg.compression_breaking` says. Returns the dominant mode if it breaks.
#[inline]
pub fn breaks(k: &Kinematics, cfg: &Config) -> Option<BreakMode> {
    if cfg.compression_breaking == CompressionBreaking::Never && k.strain < 0.0 {
        return None;
    }
    let (stretch, bend) = rule_terms(k, cfg);
    if stretch + bend >= 1.0 {
        Some(if stretch >= bend {
            BreakMode::Stretching
        } else {
            BreakMode::Bending
        })
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BeamModel;

    /// One beam of width d from (0,0) to (l0, 0) rotated by `dir`.
    fn one_beam(cfg: &Config, l0: f64, d: f64, dir: f64) -> Beams {
        let mut b = Beams::empty();
        let e = DVec2::new(dir.cos(), dir.sin());
        b.push(0, 1, e * l0, d, [DVec2::ZERO, DVec2::ZERO], cfg);
        b
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn a_disc_has_one_entry_per_beam_in_every_array() {
        let cfg = Config {
            radius: 4.0,
            ..Config::default()
        };
        let lat = crate::lattice::Lattice::generate(&cfg);
        let b = Beams::from_lattice(&lat, &cfg);
        assert_eq!(b.len(), lat.sides.len());
        for len in [
            b.j.len(),
            b.l0.len(),
            b.e0.len(),
            b.width.len(),
            b.k_axial.len(),
            b.k_bend.len(),
            b.phi.len(),
            b.side.len(),
            b.intact.len(),
        ] {
            assert_eq!(len, b.len());
        }
    }

    #[test]
    fn pure_stretch_gives_axial_force() {
        let cfg = Config::default();
        let (l0, d, eps) = (1.1, 0.6, 0.01);
        let b = one_beam(&cfg, l0, d, 0.4);
        let e = b.e0[0];
        let k = b.kinematics(0, DVec2::ZERO, e * l0 * (1.0 + eps), 0.0, 0.0);
        let r = b.response(0, &k);
        let expect = cfg.beam_modulus * d * cfg.thickness * eps;
        assert!(rel(r.axial, expect) < 1e-12);
        // Round-off only: the chord turn is ~1e-17 rad.
        let scale = cfg.beam_modulus * d * cfg.thickness * l0;
        assert!(
            r.moment_i.abs() < 1e-12 * scale
                && r.moment_j.abs() < 1e-12 * scale
                && r.shear.abs() < 1e-12 * scale
        );
    }

    #[test]
    fn one_end_rotated_gives_euler_bernoulli_moments() {
        let cfg = Config::default();
        let (l0, d, th) = (1.1, 0.6, 0.004);
        let b = one_beam(&cfg, l0, d, -1.0);
        let k = b.kinematics(0, DVec2::ZERO, b.e0[0] * l0, th, 0.0);
        let r = b.response(0, &k);
        let ei = cfg.beam_modulus * cfg.thickness * d.powi(3) / 12.0;
        assert!(rel(r.moment_i, 4.0 * ei * th / l0) < 1e-12);
        assert!(rel(r.moment_j, 2.0 * ei * th / l0) < 1e-12);
        assert!(rel(r.shear, 6.0 * ei * th / (l0 * l0)) < 1e-12);
    }

    #[test]
    fn one_end_rotated_gives_timoshenko_moments() {
        let cfg = Config {
            beam_model: BeamModel::Timoshenko,
            ..Config::default()
        };
        let (l0, d, th) = (1.1, 0.6, 0.004);
        let b = one_beam(&cfg, l0, d, 2.0);
        let phi = b.phi[0];
        // Φ from its definition, computed independently: 12 E I /(κ G A l²).
        let ei = cfg.beam_modulus * cfg.thickness * d.powi(3) / 12.0;
        let ga = cfg.beam_modulus / (2.0 * 1.25) * d * cfg.thickness;
        assert!(rel(phi, 12.0 * ei / (5.0 / 6.0 * ga * l0 * l0)) < 1e-12);
        let k = b.kinematics(0, DVec2::ZERO, b.e0[0] * l0, th, 0.0);
        let r = b.response(0, &k);
        assert!(rel(r.moment_i, (4.0 + phi) * ei * th / (l0 * (1.0 + phi))) < 1e-12);
        assert!(rel(r.moment_j, (2.0 - phi) * ei * th / (l0 * (1.0 + phi))) < 1e-12);
        assert!(rel(r.shear, 6.0 * ei * th / (l0 * l0 * (1.0 + phi))) < 1e-12);
    }

    #[test]
    fn rigid_motion_gives_nothing() {
        let cfg = Config::default();
        let (l0, d) = (1.0, 0.7);
        let b = one_beam(&cfg, l0, d, 0.3);
        let xj0 = b.e0[0] * l0;
        for turn in [0.0, 1.0, -2.5, PI, 3.5, -4.0, 2.0 * PI + 0.2, 10.0] {
            let (c, s) = (f64::cos(turn), f64::sin(turn));
            let t = DVec2::new(5.0, -3.0);
            let xi = t;
            let xj = DVec2::new(c * xj0.x - s * xj0.y, s * xj0.x + c * xj0.y) + t;
            let k = b.kinematics(0, xi, xj, turn, turn);
            let r = b.response(0, &k);
            assert!(k.strain.abs() < 1e-14, "{turn}");
            assert!(
                k.theta_i.abs() < 1e-12 && k.theta_j.abs() < 1e-12,
                "{turn}: {k:?}"
            );
            let scale = cfg.beam_modulus * d;
            assert!(r.axial.abs() < 1e-12 * scale && r.moment_i.abs() < 1e-12 * scale);
            assert!(b.energy(0, &k) < 1e-18 * scale);
        }
    }

    /// Forces and torques on the polygons from the response, as the step applies them.
    fn generalized_forces(k: &Kinematics, r: &Response) -> [f64; 6] {
        let x = k.axis;
        let y = x.perp();
        let fi = x * r.axial - y * r.shear;
        [fi.x, fi.y, -r.moment_i, -fi.x, -fi.y, -r.moment_j]
    }

    #[test]
    fn forces_are_minus_gradient_of_energy() {
        for model in [BeamModel::EulerBernoulli, BeamModel::Timoshenko] {
            let cfg = Config {
                beam_model: model,
                ..Config::default()
            };
            let b = one_beam(&cfg, 1.05, 0.55, 0.7);
            let q0 = [
                0.01,
                -0.02,
                0.006,
                b.e0[0].x * 1.05 + 0.015,
                b.e0[0].y * 1.05 - 0.01,
                -0.004,
            ];
            let state = |q: &[f64; 6]| {
                b.kinematics(
                    0,
                    DVec2::new(q[0], q[1]),
                    DVec2::new(q[3], q[4]),
                    q[2],
                    q[5],
                )
            };
            let k = state(&q0);
            let f = generalized_forces(&k, &b.response(0, &k));
            for dof in 0..6 {
                let h = 1e-6;
                let (mut qp, mut qm) = (q0, q0);
                qp[dof] += h;
                qm[dof] -= h;
                let grad = (b.energy(0, &state(&qp)) - b.energy(0, &state(&qm))) / (2.0 * h);
                // Central differences: error ~ h² U''' ; relative 1e-6 is ample.
                let scale = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
                assert!(
                    (f[dof] + grad).abs() < 1e-6 * scale,
                    "{model:?} dof {dof}: {} vs {}",
                    f[dof],
                    -grad
                );
            }
        }
    }

    #[test]
    fn net_force_and_torque_vanish() {
        let cfg = Config::default();
        let b = one_beam(&cfg, 1.0, 0.6, 0.0);
        let (xi, xj) = (DVec2::new(0.1, 0.2), DVec2::new(1.05, 0.27));
        let k = b.kinematics(0, xi, xj, 0.01, -0.003);
        let f = generalized_forces(&k, &b.response(0, &k));
        assert!((f[0] + f[3]).abs() < 1e-6 && (f[1] + f[4]).abs() < 1e-6);
        let torque =
            cross(xi, DVec2::new(f[0], f[1])) + cross(xj, DVec2::new(f[3], f[4])) + f[2] + f[5];
        assert!(torque.abs() < 1e-9 * f[2].abs(), "{torque}");
    }

    fn kin(strain: f64, ti: f64, tj: f64) -> Kinematics {
        Kinematics {
            length: 1.0 + strain,
            axis: DVec2::X,
            strain,
            theta_i: ti,
            theta_j: tj,
        }
    }

    #[test]
    fn breaking_rule() {
        let cfg = Config::default();
        assert_eq!(
            breaks(&kin(0.0301, 0.0, 0.0), &cfg),
            Some(BreakMode::Stretching)
        );
        assert_eq!(breaks(&kin(0.0299, 0.0, 0.0), &cfg), None);
        assert_eq!(
            breaks(&kin(0.0, 0.0, -0.0175), &cfg),
            Some(BreakMode::Bending)
        );
        assert_eq!(breaks(&kin(0.0, 0.0174, 0.0), &cfg), None);
        // Combined: (0.02/0.03)² + 0.6 = 1.044.
        assert!(breaks(&kin(0.02, 0.6 * cfg.theta_max, 0.0), &cfg).is_some());
        // Compressed and bent past θ_max: reading (a) never, reading (b) bending.
        assert_eq!(breaks(&kin(-0.01, 0.02, 0.0), &cfg), None);
        let b = Config {
            compression_breaking: CompressionBreaking::Bending,
            ..Config::default()
        };
        assert_eq!(breaks(&kin(-0.01, 0.02, 0.0), &b), Some(BreakMode::Bending));
        assert_eq!(breaks(&kin(-0.01, 0.01, 0.0), &b), None);
    }

    #[test]
    fn wrap_into_half_open_interval() {
        assert!((wrap(2.0 * PI + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrap(-PI) - PI).abs() < 1e-12);
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-0.2) + 0.2).abs() < 1e-15);
    }
}
