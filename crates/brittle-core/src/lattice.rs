//! The vectorizable random lattice (MODEL §1.2), cut to a disc with a smooth
//! surface (§1.3), and the shared sides that become beams.
//!
//! Voronoi cells are built by local half-plane clipping: each cell starts as
//! the 5×5 block of squares around its own and is clipped by the bisectors of
//! the 36 stencil sites (|di|, |dj| ≤ 3, |di| + |dj| ≤ 4), which \[SRC:5\] proves
//! sufficient. Chosen over a Delaunay crate because it is O(1) per cell, needs
//! no exact-predicate machinery (every site is confined to its own square), and
//! labels every edge with the site that made it, which gives the beams directly.

use crate::config::{Config, Specimen};
use crate::geometry::{LabeledPolygon, area_centroid};
use crate::outline::Outline;
use crate::rng::{Purpose, Stream};
use glam::DVec2;

/// Edge label of the disc's outer surface.
pub const SURFACE: u32 = u32::MAX - 1;
/// Edge label of the initial 5×5 block (never survives inside the disc).
const BLOCK: u32 = u32::MAX;

/// One polygon of the cut disc, in world coordinates at t = 0.
#[derive(Clone, Debug)]
pub struct Cell {
    /// The Voronoi generator point (cm).
    pub generator: DVec2,
    /// The clipped cell; edge labels are cell indices, or [`SURFACE`].
    pub polygon: LabeledPolygon,
    /// Area (cm²).
    pub area: f64,
    /// Centroid (cm).
    pub centroid: DVec2,
}

impl Cell {
    /// Whether the cell lies on the disc's surface.
    pub fn on_surface(&self) -> bool {
        self.polygon.labels.contains(&SURFACE)
    }
}

/// A side shared by two cells, the future beam (MODEL §1.5).
#[derive(Clone, Copy, Debug)]
pub struct Side {
    /// Lower cell index.
    pub i: usize,
    /// Higher cell index.
    pub j: usize,
    /// End points of the common side (cm).
    pub a: DVec2,
    /// End points of the common side (cm).
    pub b: DVec2,
}

/// The cut disc: cells and their shared sides.
#[derive(Clone, Debug)]
pub struct Lattice {
    /// Cells kept, in a fixed order (row-major over the lattice squares).
    pub cells: Vec<Cell>,
    /// Shared sides longer than the tolerance, one per neighbouring pair, sorted by (i, j).
    pub sides: Vec<Side>,
    /// Where the disc centre is (cm): the origin by construction.
    pub center: DVec2,
    /// The regular polygon approximating the circle (cm), CCW.
    pub surface: Vec<DVec2>,
    /// Area of the discarded slivers (cm²).
    pub discarded_area: f64,
    /// Number of slivers discarded.
    pub discarded: usize,
    /// The first cell of each disc, then the number of cells: `[0, n]` for
    /// one disc, `[0, n_1, n]` for a collision's two.
    pub discs: Vec<usize>,
}

/// Stencil of \[SRC:5\]: offsets with |di|, |dj| ≤ 3 and |di| + |dj| ≤ 4, without (0, 0).
fn stencil() -> impl Iterator<Item = (i64, i64)> {
    (-3i64..=3)
        .flat_map(|di| (-3i64..=3).map(move |dj| (di, dj)))
        .filter(|&(di, dj)| di.abs() + dj.abs() <= 4 && (di, dj) != (0, 0))
}

/// The regular N_c-gon inscribed in the circle of radius R, N_c = ⌈2πR/(f a)⌉
/// so that every edge is at most f·a long (f = `cut_edge_fraction`).
pub fn surface_polygon(cfg: &Config) -> Vec<DVec2> {
    let nc = (std::f64::consts::TAU * cfg.radius / (cfg.cut_edge_fraction * cfg.cell_size)).ceil()
        as usize;
    let nc = nc.max(8);
    (0..nc)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / nc as f64;
            DVec2::new(cfg.radius * libm::cos(t), cfg.radius * libm::sin(t))
        })
        .collect()
}

/// The sides `cells` share (their edges labelled with cell indices): an
/// edge of i labelled j matched by an edge of j labelled i, one per pair,
/// sorted by (i, j).
pub fn shared_sides(cells: &[Cell]) -> Vec<Side> {
    let mut sides = Vec::new();
    for (i, cell) in cells.iter().enumerate() {
        let m = cell.polygon.verts.len();
        for k in 0..m {
            let j = cell.polygon.labels[k];
            if j == SURFACE || (j as usize) <= i {
                continue;
            }
            if cells[j as usize].polygon.labels.contains(&(i as u32)) {
                let (pa, pb) = (cell.polygon.verts[k], cell.polygon.verts[(k + 1) % m]);
                sides.push(Side {
                    i,
                    j: j as usize,
                    a: pa,
                    b: pb,
                });
            }
        }
    }
    sides.sort_by_key(|s| (s.i, s.j));
    sides
}

/// The corners of the rectangle specimen, counter-clockwise from (−w/2, −h/2).
pub fn rectangle_corners(cfg: &Config) -> [DVec2; 4] {
    let (w, h) = (
        cfg.width.expect("a validated rectangle has its width"),
        cfg.height.expect("a validated rectangle has its height"),
    );
    let (x, y) = (0.5 * w, 0.5 * h);
    [
        DVec2::new(-x, -y),
        DVec2::new(x, -y),
        DVec2::new(x, y),
        DVec2::new(-x, y),
    ]
}

/// Voronoi cell of `sites[c]` on a square lattice of `n × n` squares of side `a`
/// whose site `(i, j)` has index `i * n + j`, clipped by the stencil's bisectors.
/// Edge labels are site indices.
fn voronoi_cell(sites: &[DVec2], n: i64, a: f64, origin: DVec2, i: i64, j: i64) -> LabeledPolygon {
    let p = sites[(i * n + j) as usize];
    let lo = origin + DVec2::new((i - 2) as f64, (j - 2) as f64) * a;
    let hi = origin + DVec2::new((i + 3) as f64, (j + 3) as f64) * a;
    let mut poly = LabeledPolygon::rectangle(lo, hi, BLOCK);
    for (di, dj) in stencil() {
        let (qi, qj) = (i + di, j + dj);
        if qi < 0 || qj < 0 || qi >= n || qj >= n {
            continue;
        }
        let idx = (qi * n + qj) as usize;
        let q = sites[idx];
        let normal = q - p;
        poly.clip(normal, normal.dot(0.5 * (p + q)), idx as u32);
    }
    poly
}

impl Lattice {
    /// Build the disc of `cfg` for `cfg.seed` (MODEL §1.2–1.3).
    pub fn generate(cfg: &Config) -> Lattice {
        Lattice::generate_keyed(cfg, Purpose::LatticePoints, Purpose::DiscOffset)
    }

    /// The disc of `cfg` from the random streams of `points` (the generator
    /// points) and `offset` (the disc's position in a cell): a collision's
    /// second disc has its own.
    pub fn generate_keyed(cfg: &Config, points: Purpose, offset: Purpose) -> Lattice {
        let a = cfg.cell_size;
        // Lattice squares covering a box of side ≥ 2R + 8a around the disc.
        let n = ((2.0 * cfg.extent()) / a).ceil() as i64 + 8;
        let mut offset_rng = Stream::new(cfg.seed, offset);
        let shift = DVec2::new(offset_rng.uniform(), offset_rng.uniform()) * a;
        // Disc centre at the origin, placed at a random position within a square.
        let origin = DVec2::splat(-(n as f64) * a * 0.5) - shift;
        let sites = disordered_sites(cfg, n, origin, points);
        let outline = (cfg.specimen == Specimen::Polygon).then(|| {
            Outline::new(
                cfg.outline
                    .as_deref()
                    .expect("a validated polygon has its outline"),
            )
            .expect("a validated outline")
        });
        let surface = match (cfg.specimen, &outline) {
            (Specimen::Disc | Specimen::Ring, _) => surface_polygon(cfg),
            (Specimen::Rectangle, _) => rectangle_corners(cfg).to_vec(),
            (Specimen::Polygon, o) => o.as_ref().expect("built above").rings[0].clone(),
        };
        let bounds = outline.as_ref().map(Outline::bounds);
        let nc = surface.len();
        // Cells wholly inside the inscribed circle of the N_c-gon need no cut.
        let r_in = cfg.radius * libm::cos(std::f64::consts::PI / nc as f64);
        let tol = cfg.min_side_fraction * a;
        // Pass 1: the cut cell of every square whose 5×5 block meets the disc.
        let mut by_site: Vec<Option<LabeledPolygon>> = vec![None; (n * n) as usize];
        for i in 2..n - 2 {
            for j in 2..n - 2 {
                let centre = origin + DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * a;
                let far = match cfg.specimen {
                    Specimen::Disc | Specimen::Ring => centre.length() > cfg.radius + 4.0 * a,
                    Specimen::Rectangle => {
                        let corner = surface[2];
                        centre.x.abs() > corner.x + 4.0 * a || centre.y.abs() > corner.y + 4.0 * a
                    }
                    Specimen::Polygon => {
                        let (lo, hi) = bounds.expect("built above");
                        let margin = DVec2::splat(4.0 * a);
                        centre.cmplt(lo - margin).any() || centre.cmpgt(hi + margin).any()
                    }
                };
                if far {
                    continue;
                }
                let mut poly = voronoi_cell(&sites, n, a, origin, i, j);
                // The convex outline (the disc's N_c-gon, the rectangle):
                // clipped by each side's half-plane where a vertex may be
                // outside.
                let inscribed = match cfg.specimen {
                    Specimen::Disc | Specimen::Ring => poly.verts.iter().any(|v| v.length() > r_in),
                    Specimen::Rectangle => true,
                    Specimen::Polygon => false,
                };
                if inscribed {
                    for k in 0..nc {
                        let (p, q) = (surface[k], surface[(k + 1) % nc]);
                        // Keep the left of each CCW edge: n = (q − p) rotated −90°.
                        let nrm = DVec2::new(q.y - p.y, p.x - q.x);
                        poly.clip(nrm, nrm.dot(p), SURFACE);
                        if poly.verts.is_empty() {
                            break;
                        }
                    }
                }
                if cfg.specimen == Specimen::Ring {
                    let hole = cfg.inner_radius.expect("a validated ring has its hole");
                    poly.cut_hole(DVec2::ZERO, hole, SURFACE);
                }
                if let Some(o) = &outline {
                    o.cut(&mut poly, SURFACE);
                }
                poly.drop_short_edges(tol);
                if !poly.verts.is_empty() {
                    by_site[(i * n + j) as usize] = Some(poly);
                }
            }
        }
        // Pass 2: keep non-slivers, renumber, relabel edges by cell index.
        let (cells, discarded_area, discarded) = kept_cells(cfg, &sites, &by_site);
        let sides = shared_sides(&cells);
        let cells_len = cells.len();
        Lattice {
            cells,
            sides,
            center: DVec2::ZERO,
            surface,
            discarded_area,
            discarded,
            discs: vec![0, cells_len],
        }
    }

    /// Indices of the cells sharing a side with each cell.
    pub fn neighbors(&self) -> Vec<Vec<usize>> {
        let mut nb = vec![Vec::new(); self.cells.len()];
        for s in &self.sides {
            nb[s.i].push(s.j);
            nb[s.j].push(s.i);
        }
        nb
    }
}

/// The generators of the lattice's n × n squares of side `cell_size` from
/// `origin` (cm): each square's centre moved by ξ (u − ½, w − ½) a, `disorder`
/// ξ, u and w uniform from the seed's `points` stream, row by row.
fn disordered_sites(cfg: &Config, n: i64, origin: DVec2, points: Purpose) -> Vec<DVec2> {
    let (a, xi) = (cfg.cell_size, cfg.disorder);
    let mut rng = Stream::new(cfg.seed, points);
    let mut sites = Vec::with_capacity((n * n) as usize);
    for i in 0..n {
        for j in 0..n {
            let u = rng.uniform();
            let w = rng.uniform();
            sites.push(
                origin
                    + DVec2::new(
                        i as f64 + 0.5 + xi * (u - 0.5),
                        j as f64 + 0.5 + xi * (w - 0.5),
                    ) * a,
            );
        }
    }
    sites
}

/// The cut cells that are not slivers (area ≥ `sliver_fraction` a²), in
/// site order, their sides labelled by the kept neighbour's index (or
/// [`SURFACE`] where it was discarded or never built), with the discarded
/// slivers' total area (cm²) and count.
fn kept_cells(
    cfg: &Config,
    sites: &[DVec2],
    by_site: &[Option<LabeledPolygon>],
) -> (Vec<Cell>, f64, usize) {
    let a = cfg.cell_size;
    let mut cell_of_site = vec![u32::MAX; by_site.len()];
    let mut cells = Vec::new();
    let (mut discarded_area, mut discarded) = (0.0, 0);
    for (s, poly) in by_site.iter().enumerate() {
        if let Some(poly) = poly {
            let (area, centroid) = area_centroid(&poly.verts);
            if area < cfg.sliver_fraction * a * a {
                discarded_area += area;
                discarded += 1;
                continue;
            }
            cell_of_site[s] = cells.len() as u32;
            cells.push(Cell {
                generator: sites[s],
                polygon: poly.clone(),
                area,
                centroid,
            });
        }
    }
    for cell in &mut cells {
        for l in &mut cell.polygon.labels {
            if *l != SURFACE {
                // A neighbour that was discarded, or never built, leaves a free side.
                let c = cell_of_site[*l as usize];
                *l = if c == u32::MAX { SURFACE } else { c };
            }
        }
    }
    (cells, discarded_area, discarded)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{area, overlap};

    fn cfg(radius: f64, seed: u64) -> Config {
        Config {
            radius,
            seed,
            ..Config::default()
        }
    }

    /// A rectangle is cut exactly by its four sides: the cells and the
    /// slivers tile it, every vertex inside it.
    #[test]
    fn cells_tile_the_cut_rectangle() {
        let c = Config {
            specimen: Specimen::Rectangle,
            width: Some(13.0),
            height: Some(5.5),
            ..cfg(20.0, 4)
        };
        c.validate().unwrap();
        let lat = Lattice::generate(&c);
        let total: f64 = lat.cells.iter().map(|c| c.area).sum::<f64>() + lat.discarded_area;
        assert!((total / (13.0 * 5.5) - 1.0).abs() < 1e-9, "{total}");
        let eps = 1e-9;
        for v in lat.cells.iter().flat_map(|c| &c.polygon.verts) {
            assert!(v.x.abs() <= 6.5 + eps && v.y.abs() <= 2.75 + eps, "{v}");
        }
    }

    /// A ring: the outer N_c-gon as the disc's, the hole faceted by chords.
    /// Cells and slivers tile the N_c-gon minus the hole to within the
    /// circular segments the chords leave: chords of length s ≤ 2a over the
    /// hole's perimeter leave segments of area ≈ s³/(12 r) each, at most
    /// π (2a)²/6 in all; edges that only dip into the hole add at most as
    /// much again. No vertex lies farther into the hole than a chord's
    /// sagitta (2a)²/(8r).
    #[test]
    fn cells_tile_the_ring_to_the_chords_segments() {
        let (r_out, r_in, a) = (10.0, 4.0, 1.0);
        let c = Config {
            specimen: Specimen::Ring,
            inner_radius: Some(r_in),
            ..cfg(r_out, 5)
        };
        c.validate().unwrap();
        let lat = Lattice::generate(&c);
        let total: f64 = lat.cells.iter().map(|c| c.area).sum::<f64>() + lat.discarded_area;
        let exact = area(&lat.surface) - std::f64::consts::PI * r_in * r_in;
        let bound = 2.0 * std::f64::consts::PI * (2.0 * a) * (2.0 * a) / 6.0;
        assert!(
            total >= exact - 1e-9 && total <= exact + bound,
            "{total} against {exact} + [0, {bound}]"
        );
        let sagitta = (2.0 * a) * (2.0 * a) / (8.0 * r_in);
        for v in lat.cells.iter().flat_map(|c| &c.polygon.verts) {
            assert!(v.length() >= r_in - sagitta, "{v}: {}", v.length());
        }
        // The inner surface is surface: polygons there are marked so.
        let inner = lat
            .cells
            .iter()
            .filter(|c| c.on_surface() && c.centroid.length() < 0.5 * (r_in + r_out))
            .count();
        assert!(
            inner as f64 > 2.0 * std::f64::consts::PI * r_in / (2.0 * a),
            "{inner}"
        );
    }

    /// An outline from a file's rings: an L (20 × 20 cm less its upper
    /// right quarter) with a 3 × 3 cm square hole. Straight sides and convex
    /// corners are cut exactly, so the cells and slivers tile the region but
    /// at its five reflex corners (the L's inner corner, the hole's four),
    /// where each crossing cell keeps at most its share of the corner's
    /// wedge beyond the chord, ≤ (2a)²/2 each.
    #[test]
    fn cells_tile_an_outline_with_a_hole_to_its_reflex_corners() {
        let l = vec![
            [-10.0, -10.0],
            [10.0, -10.0],
            [10.0, 0.0],
            [0.0, 0.0],
            [0.0, 10.0],
            [-10.0, 10.0],
        ];
        let hole = vec![[-6.5, -6.5], [-3.5, -6.5], [-3.5, -3.5], [-6.5, -3.5]];
        let c = Config {
            specimen: Specimen::Polygon,
            outline: Some(vec![l, hole]),
            ..cfg(20.0, 6)
        };
        c.validate().unwrap();
        let lat = Lattice::generate(&c);
        let total: f64 = lat.cells.iter().map(|c| c.area).sum::<f64>() + lat.discarded_area;
        let exact = 300.0 - 9.0;
        let bound = 5.0 * 4.0 / 2.0;
        assert!(
            total >= exact - 1e-9 && total <= exact + bound,
            "{total} against {exact} + [0, {bound}]"
        );
        // Every vertex inside the L's box, none deep in the hole.
        let eps = 1e-9;
        for v in lat.cells.iter().flat_map(|c| &c.polygon.verts) {
            assert!(v.x.abs() <= 10.0 + eps && v.y.abs() <= 10.0 + eps, "{v}");
            assert!(
                !(v.x > 0.0 + 2.0 && v.y > 0.0 + 2.0),
                "{v} in the L's missing quarter"
            );
            assert!(
                (v + DVec2::splat(5.0)).abs().max_element() >= 1.5 - 1.0,
                "{v} deep in the hole"
            );
        }
    }

    #[test]
    fn cells_tile_the_cut_disc() {
        let c = cfg(8.0, 3);
        let lat = Lattice::generate(&c);
        let total: f64 = lat.cells.iter().map(|c| c.area).sum::<f64>() + lat.discarded_area;
        let target = area(&lat.surface);
        assert!(
            ((total - target) / target).abs() < 1e-9,
            "{total} vs {target}"
        );
        // No two cells overlap (beyond round-off on shared sides).
        for (i, a) in lat.cells.iter().enumerate() {
            for b in &lat.cells[i + 1..] {
                if a.centroid.distance(b.centroid) < 4.0 {
                    let ov =
                        overlap(&a.polygon.verts, &b.polygon.verts, 0.0).map_or(0.0, |o| o.area);
                    assert!(ov < 1e-12, "overlap {ov}");
                }
            }
        }
    }

    #[test]
    fn points_in_a_cell_are_nearest_its_generator() {
        let c = cfg(6.0, 11);
        let lat = Lattice::generate(&c);
        let mut rng = Stream::new(99, Purpose::DiscOffset);
        for cell in &lat.cells {
            for _ in 0..20 {
                // Random convex combination of the vertices: a point in the cell.
                let w: Vec<f64> = cell.polygon.verts.iter().map(|_| rng.uniform()).collect();
                let s: f64 = w.iter().sum();
                let p = cell
                    .polygon
                    .verts
                    .iter()
                    .zip(&w)
                    .map(|(v, w)| *v * *w)
                    .sum::<DVec2>()
                    / s;
                let d = p.distance(cell.generator);
                for other in &lat.cells {
                    assert!(d <= p.distance(other.generator) + 1e-12);
                }
            }
        }
    }

    #[test]
    fn every_shared_side_has_one_beam_of_its_length() {
        let c = cfg(8.0, 5);
        let lat = Lattice::generate(&c);
        let tol = c.min_side_fraction * c.cell_size;
        let mut seen = std::collections::BTreeSet::new();
        for s in &lat.sides {
            assert!(seen.insert((s.i, s.j)), "duplicate side {:?}", (s.i, s.j));
        }
        // Independently: every pair of cells whose polygons share a boundary segment
        // longer than tol appears exactly once; the side's length is that segment's.
        for (i, a) in lat.cells.iter().enumerate() {
            for (j, b) in lat.cells.iter().enumerate().skip(i + 1) {
                let common = common_boundary_length(&a.polygon.verts, &b.polygon.verts);
                let side = lat.sides.iter().find(|s| (s.i, s.j) == (i, j));
                if common > 10.0 * tol {
                    let s = side.unwrap_or_else(|| panic!("no beam for {i}-{j}, side {common}"));
                    assert!((s.a.distance(s.b) - common).abs() < 1e-9);
                } else if common < 0.1 * tol {
                    assert!(side.is_none());
                }
            }
        }
    }

    /// Length of the collinear overlap of the two polygons' boundaries, from
    /// edge pairs that are anti-parallel and on one line.
    fn common_boundary_length(p: &[DVec2], q: &[DVec2]) -> f64 {
        let mut total = 0.0;
        for k in 0..p.len() {
            let (a, b) = (p[k], p[(k + 1) % p.len()]);
            let t = (b - a).normalize();
            for m in 0..q.len() {
                let (c, d) = (q[m], q[(m + 1) % q.len()]);
                let dist_c = crate::geometry::cross(t, c - a).abs();
                let dist_d = crate::geometry::cross(t, d - a).abs();
                if dist_c < 1e-9 && dist_d < 1e-9 {
                    let (s0, s1) = (0.0f64, (b - a).dot(t));
                    let (u0, u1) = ((c - a).dot(t), (d - a).dot(t));
                    let (u0, u1) = (u0.min(u1), u0.max(u1));
                    total += (s1.min(u1) - s0.max(u0)).max(0.0);
                }
            }
        }
        total
    }

    #[test]
    fn interior_cells_have_six_neighbours_on_average() {
        let mut deg_sum = 0usize;
        let mut count = 0usize;
        for seed in 1..=4 {
            let lat = Lattice::generate(&cfg(30.0, seed));
            let nb = lat.neighbors();
            for (k, cell) in lat.cells.iter().enumerate() {
                // Interior: no surface edge, and all neighbours interior too.
                if cell.on_surface() || nb[k].iter().any(|&j| lat.cells[j].on_surface()) {
                    continue;
                }
                deg_sum += nb[k].len();
                count += 1;
            }
        }
        let mean = deg_sum as f64 / count as f64;
        assert!((mean - 6.0).abs() < 0.1, "mean degree {mean} over {count}");
    }

    #[test]
    fn polygon_count_and_mean_area() {
        let c = cfg(20.0, 1);
        let lat = Lattice::generate(&c);
        // Interior cells have mean area a² (one site per square).
        let interior: Vec<f64> = lat
            .cells
            .iter()
            .filter(|c| !c.on_surface())
            .map(|c| c.area)
            .collect();
        let mean = interior.iter().sum::<f64>() / interior.len() as f64;
        assert!((mean - 1.0).abs() < 0.02, "mean interior area {mean}");
        // MODEL §5.10: m_tot ≈ ρπR²h ≈ 6.28 kg; slivers take well under 1%.
        let kept: f64 = lat.cells.iter().map(|c| c.area).sum();
        let disc = std::f64::consts::PI * 400.0;
        assert!((kept / disc - 1.0).abs() < 0.005, "{kept} vs {disc}");
        // N ≈ πR²/a² plus the partial cells of the surface.
        let n = lat.cells.len() as f64;
        assert!(
            n > 1257.0 && n < 1257.0 + 2.0 * std::f64::consts::PI * 20.0,
            "{n}"
        );
    }

    #[test]
    fn same_seed_same_disc_other_seed_other_disc() {
        let a = Lattice::generate(&cfg(5.0, 4));
        let b = Lattice::generate(&cfg(5.0, 4));
        let c = Lattice::generate(&cfg(5.0, 5));
        assert_eq!(a.cells.len(), b.cells.len());
        for (x, y) in a.cells.iter().zip(&b.cells) {
            assert_eq!(x.polygon.verts, y.polygon.verts);
        }
        assert_ne!(a.cells[0].generator, c.cells[0].generator);
    }
}
