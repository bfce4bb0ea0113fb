//! Rigid polygons (MODEL §1.4): mass, centre of mass, polar moment of inertia,
//! equivalent radius and body-frame vertices, stored as arrays per property.

use crate::config::Config;
use crate::geometry::{MAX_VERTS, polar_moment};
use crate::lattice::Lattice;
use glam::DVec2;

/// The static properties of all polygons. Index = polygon id.
#[derive(Clone, Debug)]
pub struct Bodies {
    /// Mass m = ρ h A (g).
    pub mass: Vec<f64>,
    /// Area A (cm²).
    pub area: Vec<f64>,
    /// Polar moment of inertia about the centroid J (g cm²).
    pub inertia: Vec<f64>,
    /// Equivalent radius r = √(A/π) (cm), used in L_c (§1.7).
    pub radius_eq: Vec<f64>,
    /// Bounding radius: largest centroid–vertex distance (cm).
    pub radius_bound: Vec<f64>,
    /// Centre of mass at t = 0 (cm).
    pub x0: Vec<DVec2>,
    /// Voronoi generator point (cm).
    pub generator: Vec<DVec2>,
    /// `verts[start[k]..start[k+1]]` are polygon k's vertices in the body frame (cm), CCW.
    pub start: Vec<usize>,
    /// Body-frame vertices of all polygons, concatenated.
    pub verts: Vec<DVec2>,
    /// Whether the polygon lies on the disc surface.
    pub on_surface: Vec<bool>,
}

impl Bodies {
    /// The polygons of a lattice, with density and thickness from `cfg`.
    pub fn from_lattice(lat: &Lattice, cfg: &Config) -> Bodies {
        let rho_h = cfg.density * cfg.thickness;
        let n = lat.cells.len();
        let mut b = Bodies {
            mass: Vec::with_capacity(n),
            area: Vec::with_capacity(n),
            inertia: Vec::with_capacity(n),
            radius_eq: Vec::with_capacity(n),
            radius_bound: Vec::with_capacity(n),
            x0: Vec::with_capacity(n),
            generator: Vec::with_capacity(n),
            start: vec![0],
            verts: Vec::new(),
            on_surface: Vec::with_capacity(n),
        };
        for cell in &lat.cells {
            let rel: Vec<DVec2> = cell
                .polygon
                .verts
                .iter()
                .map(|v| *v - cell.centroid)
                .collect();
            assert!(
                rel.len() <= MAX_VERTS,
                "polygon with {} vertices",
                rel.len()
            );
            b.mass.push(rho_h * cell.area);
            b.area.push(cell.area);
            b.inertia.push(rho_h * polar_moment(&rel));
            b.radius_eq.push((cell.area / std::f64::consts::PI).sqrt());
            b.radius_bound
                .push(rel.iter().map(|v| v.length()).fold(0.0, f64::max));
            b.x0.push(cell.centroid);
            b.generator.push(cell.generator);
            b.verts.extend_from_slice(&rel);
            b.start.push(b.verts.len());
            b.on_surface.push(cell.on_surface());
        }
        b
    }

    /// Number of polygons.
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    /// Whether there are no polygons.
    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }

    /// Body-frame vertices of polygon `k`.
    pub fn body_verts(&self, k: usize) -> &[DVec2] {
        &self.verts[self.start[k]..self.start[k + 1]]
    }

    /// World-frame vertices of polygon `k` at t = 0.
    pub fn initial_verts(&self, k: usize) -> impl Iterator<Item = DVec2> + '_ {
        self.body_verts(k).iter().map(move |v| *v + self.x0[k])
    }

    /// Total mass (g).
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }
}
