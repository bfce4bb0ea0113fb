//! The lattice as an elastic material: the plane-stress elastic constants
//! of a built specimen from a static solve of its linearised stiffness
//! (the elements of [`crate::timestep`]: each shared side's beam, and its
//! bed of contact springs when the side is pressed), and the Young's
//! modulus, Poisson's ratio and wave speeds of the isotropic material
//! nearest them.
//!
//! **The solve.** Each polygon on the surface is moved as the homogeneous
//! strain ε would move its centroid, u = ε X, without rotation (the spin of
//! a symmetric ε is zero); every other polygon's x, y, φ is solved for, K_ff
//! u_f = −K_fp u_p, by conjugate gradients preconditioned by K's diagonal.
//! The reactions f on the surface polygons give the average stress over the
//! region their centroids enclose (the virial of the boundary forces,
//! equal to the elements' Σ d ⊗ f in equilibrium):
//!
//! σ = (1/(A h)) Σ_p X_p ⊗ f_p,  A = the area of the convex hull of the
//! surface centroids (cm²), h the thickness (cm),
//!
//! symmetrised, so that ½ uᵀ K u = ½ A h εᵀ C ε (tested). Three unit
//! strains (ε_xx, ε_yy, γ_xy) give the 3 × 3 stiffness C in Voigt form, σ
//! = C (ε_xx, ε_yy, γ_xy) (Ba = dyne/cm²).
//!
//! **Open and pressed sides.** A bonded side carries its beam always, and
//! its contact bed only while the two polygons press on each other (MODEL
//! §1.7): the lattice is stiffer in compression than in tension. [`Sides`]
//! chooses: `Open` (beams only: the response to tension, and to shear) or
//! `Pressed` (beams and beds: to an all-round compression). A uniaxial
//! compression presses some sides and opens others (the Poisson effect);
//! its modulus lies between the two.
//!
//! **A kinematic boundary.** Prescribing the surface polygons' rotation
//! too (Voigt-like) stiffens a layer about one cell deep, so C converges
//! to the bulk's as ~ a/R; for a square lattice the finite specimen's C
//! is known in closed form (tested).

use crate::beam::Beams;
use crate::bodies::Bodies;
use crate::config::Config;
use crate::timestep::{Stiffness, side_stiffness};
use glam::DVec2;

/// Which sides of the lattice resist.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sides {
    /// Beams only: the sides open, as in tension.
    Open,
    /// Beams and every side's contact bed: all sides pressed, as in an
    /// all-round compression.
    Pressed,
}

/// Why the elastic constants could not be found.
#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    /// No polygon is free (every one lies on the surface): the specimen is
    /// too small to have an inside.
    NoInterior,
    /// Conjugate gradients did not reach the tolerance (a floppy lattice:
    /// a polygon held by no beam).
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// ‖r‖/‖b‖ reached.
        residual: f64,
    },
}

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveError::NoInterior => write!(
                f,
                "every polygon lies on the surface: the specimen is too small for a static solve"
            ),
            SolveError::NotConverged {
                iterations,
                residual,
            } => write!(
                f,
                "the static solve did not converge ({iterations} iterations, relative residual {residual:.1e}): a polygon without beams?"
            ),
        }
    }
}

impl std::error::Error for SolveError {}

/// Relative residual ‖r‖/‖b‖ at which conjugate gradients stop.
pub const CG_TOLERANCE: f64 = 1e-12;

/// The elastic constants of a specimen in plane stress.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ElasticConstants {
    /// C in Voigt form (Ba): (σ_xx, σ_yy, σ_xy) = C (ε_xx, ε_yy, γ_xy).
    pub stiffness: [[f64; 3]; 3],
    /// The nearest isotropic material: Young's modulus E (Ba).
    pub young: f64,
    /// Poisson's ratio ν (1), plane stress.
    pub poisson: f64,
    /// Shear modulus μ (Ba): the mean of C_66 and (C_11 + C_22)/4 − C_12/2.
    pub shear: f64,
    /// Area bulk modulus K = (C_11 + C_22 + 2 C_12)/4 (Ba).
    pub bulk: f64,
    /// Zener ratio 2 C_66/(C_11 − C_12), C_11 taken as (C_11 + C_22)/2 (1
    /// for an isotropic material).
    pub zener: f64,
    /// |C_11 − C_22|/(C_11 + C_22) (0 for an isotropic material).
    pub axial_anisotropy: f64,
    /// The P-wave speed of a thin plate, √((K + μ)/ρ) = √(E/(ρ(1 − ν²)))
    /// (cm/s).
    pub p_wave_speed: f64,
    /// The S-wave speed √(μ/ρ) (cm/s).
    pub s_wave_speed: f64,
    /// The area the stress is averaged over (cm²).
    pub area: f64,
    /// Conjugate-gradient iterations, summed over the three strains.
    pub iterations: usize,
}

/// The constants of the isotropic material nearest `c` (Voigt, Ba) with
/// density `density` (g/cm³), in plane stress: K = (C_11 + C_22 + 2C_12)/4,
/// μ = ((C_11 + C_22)/2 − C_12 + 2C_66)/4, E = 4Kμ/(K + μ) and
/// ν = (K − μ)/(K + μ). Exact for an isotropic C (C_11 = E/(1 − ν²),
/// C_12 = ν C_11, C_66 = E/(2(1 + ν))).
pub fn isotropic(c: [[f64; 3]; 3], density: f64) -> ElasticConstants {
    let c11 = 0.5 * (c[0][0] + c[1][1]);
    let bulk = 0.5 * (c11 + c[0][1]);
    let shear = 0.25 * (c11 - c[0][1] + 2.0 * c[2][2]);
    ElasticConstants {
        stiffness: c,
        young: 4.0 * bulk * shear / (bulk + shear),
        poisson: (bulk - shear) / (bulk + shear),
        shear,
        bulk,
        zener: 2.0 * c[2][2] / (c11 - c[0][1]),
        axial_anisotropy: (c[0][0] - c[1][1]).abs() / (c[0][0] + c[1][1]),
        p_wave_speed: ((bulk + shear) / density).sqrt(),
        s_wave_speed: (shear / density).sqrt(),
        area: f64::NAN,
        iterations: 0,
    }
}

/// The linearised specimen: one 6 × 6 element per intact beam.
struct Assembly {
    elements: Vec<(usize, usize, Stiffness)>,
    n_dofs: usize,
}

impl Assembly {
    fn new(bodies: &Bodies, beams: &Beams, cfg: &Config, sides: Sides) -> Assembly {
        let elements = (0..beams.len())
            .filter(|&b| beams.intact[b])
            .map(|b| {
                let k = side_stiffness(bodies, beams, b, cfg, sides == Sides::Pressed);
                (beams.i[b] as usize, beams.j[b] as usize, k)
            })
            .collect();
        Assembly {
            elements,
            n_dofs: 3 * bodies.len(),
        }
    }

    fn dofs(i: usize, j: usize) -> [usize; 6] {
        [3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2]
    }

    /// y = K x, element by element in order.
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for &(i, j, ref k) in &self.elements {
            let dofs = Self::dofs(i, j);
            let u = dofs.map(|d| x[d]);
            for (p, &dp) in dofs.iter().enumerate() {
                y[dp] += (0..6).map(|q| k[p][q] * u[q]).sum::<f64>();
            }
        }
    }

    fn diagonal(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.n_dofs];
        for &(i, j, ref k) in &self.elements {
            for (p, &dp) in Self::dofs(i, j).iter().enumerate() {
                d[dp] += k[p][p];
            }
        }
        d
    }

    /// u with u_p = `prescribed` where `fixed`, and K_ff u_f = −K_fp u_p
    /// solved by Jacobi-preconditioned conjugate gradients; the iterations.
    fn solve(&self, fixed: &[bool], prescribed: &[f64]) -> Result<(Vec<f64>, usize), SolveError> {
        let n = self.n_dofs;
        let free = |v: &mut [f64]| {
            for (x, &f) in v.iter_mut().zip(fixed) {
                if f {
                    *x = 0.0;
                }
            }
        };
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut kx = vec![0.0; n];
        self.apply(prescribed, &mut kx);
        let mut r: Vec<f64> = kx.iter().map(|v| -v).collect();
        free(&mut r);
        let b_norm = dot(&r, &r).sqrt();
        let mut u = vec![0.0; n];
        if b_norm == 0.0 {
            return Ok((combine(&u, fixed, prescribed), 0));
        }
        let diag = self.diagonal();
        let precondition = |r: &[f64]| -> Vec<f64> {
            r.iter()
                .zip(&diag)
                .zip(fixed)
                .map(|((x, d), &f)| if f || *d == 0.0 { 0.0 } else { x / d })
                .collect()
        };
        let mut z = precondition(&r);
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let max_iterations = 10 * n;
        for it in 1..=max_iterations {
            self.apply(&p, &mut kx);
            free(&mut kx);
            let alpha = rz / dot(&p, &kx);
            for ((ui, pi), (ri, ki)) in u.iter_mut().zip(&p).zip(r.iter_mut().zip(&kx)) {
                *ui += alpha * pi;
                *ri -= alpha * ki;
            }
            let residual = dot(&r, &r).sqrt() / b_norm;
            if residual <= CG_TOLERANCE {
                return Ok((combine(&u, fixed, prescribed), it));
            }
            if !residual.is_finite() || it == max_iterations {
                return Err(SolveError::NotConverged {
                    iterations: it,
                    residual,
                });
            }
            z = precondition(&r);
            let rz_next = dot(&r, &z);
            let beta = rz_next / rz;
            rz = rz_next;
            for (pi, zi) in p.iter_mut().zip(&z) {
                *pi = zi + beta * *pi;
            }
        }
        unreachable!("the loop returns at its last iteration")
    }
}

/// u_f where free, `prescribed` where `fixed`.
fn combine(u: &[f64], fixed: &[bool], prescribed: &[f64]) -> Vec<f64> {
    u.iter()
        .zip(fixed)
        .zip(prescribed)
        .map(|((u, &f), p)| if f { *p } else { *u })
        .collect()
}

/// The area of the convex hull of `points` (cm²), by Andrew's monotone chain.
pub fn hull_area(points: &[DVec2]) -> f64 {
    let mut p: Vec<DVec2> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return 0.0;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let pts: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in pts {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    let m = hull.len();
    0.5 * (0..m)
        .map(|k| hull[k].perp_dot(hull[(k + 1) % m]))
        .sum::<f64>()
}

/// The plane-stress elastic constants of the specimen `bodies` joined by
/// its intact `beams`, with the contact modulus, thickness and density of
/// `cfg`, the sides `sides`.
pub fn elastic_constants(
    bodies: &Bodies,
    beams: &Beams,
    cfg: &Config,
    sides: Sides,
) -> Result<ElasticConstants, SolveError> {
    let assembly = Assembly::new(bodies, beams, cfg, sides);
    let n = bodies.len();
    if bodies.on_surface.iter().all(|&s| s) {
        return Err(SolveError::NoInterior);
    }
    let fixed: Vec<bool> = (0..3 * n).map(|d| bodies.on_surface[d / 3]).collect();
    let surface: Vec<usize> = (0..n).filter(|&k| bodies.on_surface[k]).collect();
    let area = hull_area(&surface.iter().map(|&k| bodies.x0[k]).collect::<Vec<_>>());
    let volume = area * cfg.thickness;
    // Unit strains (ε_xx, ε_yy, γ_xy) as displacement gradients.
    let strains = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.5, 0.5, 0.0],
    ];
    let mut c = [[0.0; 3]; 3];
    let mut iterations = 0;
    let mut forces = vec![0.0; 3 * n];
    for (col, g) in strains.iter().enumerate() {
        let mut prescribed = vec![0.0; 3 * n];
        for &k in &surface {
            let x = bodies.x0[k];
            prescribed[3 * k] = g[0] * x.x + g[1] * x.y;
            prescribed[3 * k + 1] = g[2] * x.x + g[3] * x.y;
        }
        let (u, it) = assembly.solve(&fixed, &prescribed)?;
        iterations += it;
        assembly.apply(&u, &mut forces);
        let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
        for &k in &surface {
            let (x, f) = (bodies.x0[k], DVec2::new(forces[3 * k], forces[3 * k + 1]));
            sxx += x.x * f.x;
            syy += x.y * f.y;
            sxy += 0.5 * (x.x * f.y + x.y * f.x);
        }
        c[0][col] = sxx / volume;
        c[1][col] = syy / volume;
        c[2][col] = sxy / volume;
    }
    Ok(ElasticConstants {
        area,
        iterations,
        ..isotropic(c, cfg.density)
    })
}

/// The static response of a specimen to prescribed degrees of freedom.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolution {
    /// x, y (cm) and φ (rad) of every polygon's displacement, 3 per polygon:
    /// the prescribed values where fixed, the solve's elsewhere.
    pub displacements: Vec<f64>,
    /// K u (dyne, dyne and dyne·cm per polygon): the reactions on the fixed
    /// degrees of freedom; within the solve's tolerance of 0 elsewhere.
    pub reactions: Vec<f64>,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
}

/// The linear static response of the specimen `bodies` joined by its intact
/// `beams` (the elements of [`elastic_constants`], with `sides`): the
/// degrees of freedom where `fixed` (3 per polygon: x, y, φ) take
/// `prescribed` (cm, rad), the others are solved for, K_ff u_f = −K_fp u_p.
/// A load case [`elastic_constants`] does not cover: a notched or holed
/// specimen, a grip that leaves a side free.
pub fn static_solve(
    bodies: &Bodies,
    beams: &Beams,
    cfg: &Config,
    sides: Sides,
    fixed: &[bool],
    prescribed: &[f64],
) -> Result<StaticSolution, SolveError> {
    let assembly = Assembly::new(bodies, beams, cfg, sides);
    assert!(
        fixed.len() == assembly.n_dofs && prescribed.len() == assembly.n_dofs,
        "3 degrees of freedom per polygon"
    );
    if fixed.iter().all(|&f| f) {
        return Err(SolveError::NoInterior);
    }
    let (displacements, iterations) = assembly.solve(fixed, prescribed)?;
    let mut reactions = vec![0.0; assembly.n_dofs];
    assembly.apply(&displacements, &mut reactions);
    Ok(StaticSolution {
        displacements,
        reactions,
        iterations,
    })
}

/// Each polygon's mean stress (σ_xx, σ_yy, σ_xy in Ba) under the
/// displacements `u` (cm, rad; 3 per polygon), from the forces its
/// elements (as [`static_solve`]'s, with `sides`) exert on it, each at the
/// middle of its shared side (Love–Weber, symmetrised):
///
/// σ_p = (1/(A_p h)) Σ_sides sym((c_s − X_p) ⊗ f_s),
///
/// A_p the polygon's area (cm²), h the thickness, c_s the side's middle at
/// t = 0, X_p the polygon's centroid. The polygon's average of the stress
/// field in equilibrium; a polygon that a prescribed degree of freedom
/// holds carries its reaction besides, which this does not count.
pub fn polygon_stresses(
    bodies: &Bodies,
    beams: &Beams,
    cfg: &Config,
    sides: Sides,
    u: &[f64],
) -> Vec<[f64; 3]> {
    let n = bodies.len();
    let mut sigma = vec![[0.0; 3]; n];
    for b in (0..beams.len()).filter(|&b| beams.intact[b]) {
        let (i, j) = (beams.i[b] as usize, beams.j[b] as usize);
        let k = side_stiffness(bodies, beams, b, cfg, sides == Sides::Pressed);
        let ue = Assembly::dofs(i, j).map(|d| u[d]);
        let middle = 0.5 * (beams.side[b][0] + beams.side[b][1]);
        for (end, p) in [(0, i), (1, j)] {
            // K u is the force that holds the element's end; the side
            // exerts its opposite on the polygon.
            let row = |r: usize| -(0..6).map(|q| k[3 * end + r][q] * ue[q]).sum::<f64>();
            let (f, r) = (DVec2::new(row(0), row(1)), middle - bodies.x0[p]);
            let s = &mut sigma[p];
            s[0] += r.x * f.x;
            s[1] += r.y * f.y;
            s[2] += 0.5 * (r.x * f.y + r.y * f.x);
        }
    }
    for (s, a) in sigma.iter_mut().zip(&bodies.area) {
        let volume = a * cfg.thickness;
        s.iter_mut().for_each(|v| *v /= volume);
    }
    sigma
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{LabeledPolygon, area_centroid};
    use crate::lattice::{Cell, Lattice, SURFACE, shared_sides};

    /// An n × n block of unit squares (side `a`) centred on the origin, as
    /// a lattice: every shared side a beam.
    fn square_lattice(n: usize, a: f64) -> Lattice {
        let idx = |i: usize, j: usize| (i * n + j) as u32;
        let half = 0.5 * n as f64 * a;
        let mut cells = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let lo = DVec2::new(i as f64 * a - half, j as f64 * a - half);
                let hi = lo + DVec2::splat(a);
                let mut poly = LabeledPolygon::rectangle(lo, hi, SURFACE);
                // Edges: bottom, right, top, left.
                let nb = [
                    (j > 0).then(|| idx(i, j - 1)),
                    (i + 1 < n).then(|| idx(i + 1, j)),
                    (j + 1 < n).then(|| idx(i, j + 1)),
                    (i > 0).then(|| idx(i - 1, j)),
                ];
                for (l, nb) in poly.labels.iter_mut().zip(nb) {
                    *l = nb.unwrap_or(SURFACE);
                }
                let (area, centroid) = area_centroid(&poly.verts);
                cells.push(Cell {
                    generator: centroid,
                    polygon: poly,
                    area,
                    centroid,
                });
            }
        }
        let sides = shared_sides(&cells);
        let len = cells.len();
        Lattice {
            cells,
            sides,
            center: DVec2::ZERO,
            surface: vec![],
            discarded_area: 0.0,
            discarded: 0,
            discs: vec![0, len],
        }
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
    }

    /// A square lattice's homogeneous strain is its exact equilibrium, so C
    /// is known by hand: a row of N − 1 beams of axial stiffness E_b h
    /// stretched by ε a each, over the hull (N − 1)² a², gives C_11 = E_b
    /// N/(N − 1); the beams' shear 12 k_b/l² = E_b h/(1 + Φ) under γ a/2
    /// gives C_66 = E_b N/(2(N − 1)(1 + Φ)); no beam couples x to y (C_12
    /// = 0, ν = 0). Pressed, each side's bed adds E_p h a/L_c to the axial
    /// stiffness (L_c = r_eq = a/√π): C_11 = (E_b + √π E_p) N/(N − 1), C_66
    /// unchanged (a bed resists only normal approach).
    #[test]
    fn a_square_lattice_has_the_constants_found_by_hand() {
        let (n, a) = (9usize, 1.0);
        let cfg = Config::default();
        let lat = square_lattice(n, a);
        let bodies = Bodies::from_lattice(&lat, &cfg);
        let beams = Beams::from_lattice(&lat, &cfg);
        let f = n as f64 / (n - 1) as f64;
        let open = elastic_constants(&bodies, &beams, &cfg, Sides::Open).unwrap();
        let c = open.stiffness;
        let tol = 1e-9;
        assert!(close(c[0][0], cfg.beam_modulus * f, tol), "{c:?}");
        assert!(close(c[1][1], cfg.beam_modulus * f, tol), "{c:?}");
        assert!(close(c[2][2], 0.5 * cfg.beam_modulus * f, tol), "{c:?}");
        for (p, q) in [(0, 1), (1, 0), (0, 2), (2, 0), (1, 2), (2, 1)] {
            assert!(c[p][q].abs() < tol * c[0][0], "C[{p}][{q}] = {}", c[p][q]);
        }
        assert!((open.area - ((n - 1) as f64 * a).powi(2)).abs() < 1e-9);
        assert!(open.poisson.abs() < 1e-9);
        let pressed = elastic_constants(&bodies, &beams, &cfg, Sides::Pressed).unwrap();
        let bed = std::f64::consts::PI.sqrt() * cfg.grain_modulus;
        assert!(
            close(pressed.stiffness[0][0], (cfg.beam_modulus + bed) * f, tol),
            "{:?}",
            pressed.stiffness
        );
        assert!(close(pressed.stiffness[2][2], c[2][2], tol));
    }

    /// The inverse formulas are exact on an isotropic C.
    #[test]
    fn the_isotropic_fit_inverts_an_isotropic_stiffness() {
        let (e, nu, rho) = (3.0e10, 0.27, 2.5);
        let c11 = e / (1.0 - nu * nu);
        let c = [
            [c11, nu * c11, 0.0],
            [nu * c11, c11, 0.0],
            [0.0, 0.0, e / (2.0 * (1.0 + nu))],
        ];
        let m = isotropic(c, rho);
        assert!(close(m.young, e, 1e-12) && close(m.poisson, nu, 1e-12));
        assert!(close(m.zener, 1.0, 1e-12) && m.axial_anisotropy == 0.0);
        assert!(close(m.p_wave_speed, (c11 / rho).sqrt(), 1e-12));
        assert!(close(
            m.s_wave_speed,
            (e / (2.0 * (1.0 + nu)) / rho).sqrt(),
            1e-12
        ));
    }

    /// On a random disc: C is symmetric (reciprocity), the stored energy ½
    /// uᵀ K u of each unit strain equals ½ A h εᵀ C ε (the virial's area
    /// is the one the energy fills), and with open sides C ∝ E_b.
    #[test]
    fn a_random_disc_is_reciprocal_and_scales_with_the_beam_modulus() {
        let cfg = Config {
            radius: 6.0,
            ..Config::default()
        };
        let lat = Lattice::generate(&cfg);
        let bodies = Bodies::from_lattice(&lat, &cfg);
        let beams = Beams::from_lattice(&lat, &cfg);
        for sides in [Sides::Open, Sides::Pressed] {
            let m = elastic_constants(&bodies, &beams, &cfg, sides).unwrap();
            let c = m.stiffness;
            for (p, q) in [(0, 1), (0, 2), (1, 2)] {
                assert!(
                    (c[p][q] - c[q][p]).abs() < 1e-8 * c[0][0],
                    "{sides:?}: {c:?}"
                );
            }
            assert!(m.poisson > -1.0 && m.poisson < 1.0 && m.young > 0.0);
        }
        let double = Config {
            beam_modulus: 2.0 * cfg.beam_modulus,
            ..cfg.clone()
        };
        let beams2 = Beams::from_lattice(&lat, &double);
        let one = elastic_constants(&bodies, &beams, &cfg, Sides::Open).unwrap();
        let two = elastic_constants(&bodies, &beams2, &double, Sides::Open).unwrap();
        assert!(close(two.young, 2.0 * one.young, 1e-9));
        assert!((two.poisson - one.poisson).abs() < 1e-9);
        // Energy of γ_xy = 1 stored in the elements against the virial's.
        let assembly = Assembly::new(&bodies, &beams, &cfg, Sides::Open);
        let n = bodies.len();
        let fixed: Vec<bool> = (0..3 * n).map(|d| bodies.on_surface[d / 3]).collect();
        let mut prescribed = vec![0.0; 3 * n];
        for k in (0..n).filter(|&k| bodies.on_surface[k]) {
            prescribed[3 * k] = 0.5 * bodies.x0[k].y;
            prescribed[3 * k + 1] = 0.5 * bodies.x0[k].x;
        }
        let (u, _) = assembly.solve(&fixed, &prescribed).unwrap();
        let mut ku = vec![0.0; 3 * n];
        assembly.apply(&u, &mut ku);
        let stored: f64 = 0.5 * u.iter().zip(&ku).map(|(a, b)| a * b).sum::<f64>();
        let virial = 0.5 * one.area * cfg.thickness * one.stiffness[2][2];
        assert!(close(stored, virial, 1e-9), "{stored} {virial}");
    }

    #[test]
    fn a_specimen_without_inside_is_refused() {
        let cfg = Config::default();
        let lat = square_lattice(2, 1.0);
        let bodies = Bodies::from_lattice(&lat, &cfg);
        let beams = Beams::from_lattice(&lat, &cfg);
        assert_eq!(
            elastic_constants(&bodies, &beams, &cfg, Sides::Open),
            Err(SolveError::NoInterior)
        );
    }

    /// A homogeneous strain is the square lattice's exact equilibrium: each
    /// interior square's stress is that of its four beams, σ_xx = E_b ε_xx
    /// and σ_xy = E_b γ/(2(1 + Φ)) (one beam of axial stiffness E_b h
    /// through each side, the shear 12 k_b/l² = E_b h/(1 + Φ)), σ_yy = 0;
    /// [`static_solve`] holds only the surface, and its interior reactions
    /// vanish.
    #[test]
    fn polygon_stresses_of_a_square_lattice_under_a_homogeneous_strain() {
        let (n, a) = (7usize, 1.0);
        let cfg = Config::default();
        let lat = square_lattice(n, a);
        let bodies = Bodies::from_lattice(&lat, &cfg);
        let beams = Beams::from_lattice(&lat, &cfg);
        let phi = beams.phi[0];
        let fixed: Vec<bool> = (0..3 * bodies.len())
            .map(|d| bodies.on_surface[d / 3])
            .collect();
        for (exx, gxy) in [(1e-3, 0.0), (0.0, 2e-3)] {
            let mut prescribed = vec![0.0; 3 * bodies.len()];
            for k in (0..bodies.len()).filter(|&k| bodies.on_surface[k]) {
                let x = bodies.x0[k];
                prescribed[3 * k] = exx * x.x + 0.5 * gxy * x.y;
                prescribed[3 * k + 1] = 0.5 * gxy * x.x;
            }
            let sol =
                static_solve(&bodies, &beams, &cfg, Sides::Open, &fixed, &prescribed).unwrap();
            let sigma = polygon_stresses(&bodies, &beams, &cfg, Sides::Open, &sol.displacements);
            let e_b = cfg.beam_modulus;
            let want = [e_b * exx, 0.0, e_b * gxy / (2.0 * (1.0 + phi))];
            let scale = e_b * 1e-3;
            for k in (0..bodies.len()).filter(|&k| !bodies.on_surface[k]) {
                for (c, (s, w)) in sigma[k].iter().zip(want).enumerate() {
                    assert!(
                        (s - w).abs() < 1e-8 * scale,
                        "polygon {k}, component {c}: {s:e} against {w:e}"
                    );
                }
                for r in &sol.reactions[3 * k..3 * k + 3] {
                    assert!(r.abs() < 1e-8 * scale, "interior reaction {r:e}");
                }
            }
        }
    }
}
