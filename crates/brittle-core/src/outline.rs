//! A specimen's outline read from its configuration (`specimen =
//! "polygon"`, key `outline`): an outer boundary and any number of holes,
//! each a closed polygon of vertices (cm), and how a convex lattice cell is
//! cut by it (MODEL §1.3 generalised).
//!
//! **The cut.** A cell with no vertex outside the region is kept whole (a
//! notch or slot narrower than a cell is not resolved); a cell with every
//! vertex outside is dropped. Otherwise, where the cell's boundary leaves
//! the region and comes back, the part beyond goes: exactly along the
//! outline's edges where every outline vertex inside the cell is convex
//! (a straight side, or a convex corner: the cell is clipped by the
//! half-plane of each outline edge that crosses it), and along the chord
//! between the two crossings where a reflex vertex (a notch's tip, a
//! hole's corner) lies inside it, so that the cell stays convex. Corners
//! are thus resolved to the cell: a reflex corner loses at most the cell's
//! share of its wedge.

use crate::geometry::{LabeledPolygon, area};
use glam::DVec2;

/// The most vertices an outline may have (its checks are O(n²)).
pub const MAX_VERTICES: usize = 10_000;

/// An outline, normalised: the outer ring counter-clockwise, the holes
/// clockwise, so that the region lies to the left of every edge.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// The outer boundary, then the holes (cm).
    pub rings: Vec<Vec<DVec2>>,
}

/// What is wrong with an outline (the configuration names the key).
pub type OutlineError = String;

/// Whether segments a–b and c–d cross or touch (other than at a shared end
/// of consecutive edges, which the caller skips).
fn segments_meet(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let orient = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - p);
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: DVec2, q: DVec2, r: DVec2, o: f64| {
        o == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

impl Outline {
    /// The outline of `rings` (vertices in cm, either orientation, the
    /// closing vertex not repeated or repeated): checked to be an outer
    /// ring of at least 3 vertices holding its holes, no ring crossing
    /// itself or another, at most [`MAX_VERTICES`] in all.
    pub fn new(rings: &[Vec<[f64; 2]>]) -> Result<Outline, OutlineError> {
        if rings.is_empty() {
            return Err("at least an outer ring of 3 vertices".into());
        }
        let mut out = Vec::with_capacity(rings.len());
        for (r, ring) in rings.iter().enumerate() {
            let mut pts: Vec<DVec2> = ring.iter().map(|p| DVec2::new(p[0], p[1])).collect();
            if pts.len() > 1 && pts.first() == pts.last() {
                pts.pop();
            }
            if pts.iter().any(|p| !p.is_finite()) {
                return Err(format!("ring {r}: finite coordinates (cm)"));
            }
            if pts.len() < 3 {
                return Err(format!("ring {r}: at least 3 vertices, not {}", pts.len()));
            }
            let a = area(&pts);
            if a == 0.0 {
                return Err(format!("ring {r}: a polygon of non-zero area"));
            }
            // Outer counter-clockwise (area > 0), holes clockwise.
            if (r == 0) != (a > 0.0) {
                pts.reverse();
            }
            out.push(pts);
        }
        let n: usize = out.iter().map(Vec::len).sum();
        if n > MAX_VERTICES {
            return Err(format!("at most {MAX_VERTICES} vertices, not {n}"));
        }
        let outline = Outline { rings: out };
        let edges: Vec<(usize, usize, DVec2, DVec2)> = outline.edges().collect();
        for (i, &(ri, ki, a, b)) in edges.iter().enumerate() {
            for &(rj, kj, c, d) in &edges[i + 1..] {
                let m = outline.rings[ri].len();
                let adjacent = ri == rj && (kj == ki + 1 || (ki == 0 && kj == m - 1));
                if !adjacent && segments_meet(a, b, c, d) {
                    return Err(format!(
                        "rings that do not cross themselves or each other (ring {ri} edge {ki} meets ring {rj} edge {kj})"
                    ));
                }
            }
        }
        for (r, hole) in outline.rings.iter().enumerate().skip(1) {
            if !Outline::in_ring(&outline.rings[0], hole[0]) {
                return Err(format!("ring {r}: a hole inside the outer ring (ring 0)"));
            }
            if let Some(q) = (1..outline.rings.len())
                .find(|&q| q != r && Outline::in_ring(&outline.rings[q], hole[0]))
            {
                return Err(format!(
                    "ring {r}: a hole outside every other hole (it lies in ring {q})"
                ));
            }
        }
        Ok(outline)
    }

    /// Every edge: (ring, index of its first vertex, its ends).
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize, DVec2, DVec2)> + '_ {
        self.rings.iter().enumerate().flat_map(|(r, ring)| {
            let m = ring.len();
            (0..m).map(move |k| (r, k, ring[k], ring[(k + 1) % m]))
        })
    }

    /// Whether `p` lies inside `ring` (crossing number).
    fn in_ring(ring: &[DVec2], p: DVec2) -> bool {
        let m = ring.len();
        let mut inside = false;
        for k in 0..m {
            let (a, b) = (ring[k], ring[(k + 1) % m]);
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Whether `p` lies in the region: inside the outer ring and no hole.
    pub fn contains(&self, p: DVec2) -> bool {
        Outline::in_ring(&self.rings[0], p)
            && !self.rings[1..].iter().any(|h| Outline::in_ring(h, p))
    }

    /// The region's area (cm²): the outer ring's less its holes'.
    pub fn area(&self) -> f64 {
        self.rings.iter().map(|r| area(r)).sum()
    }

    /// The largest distance of a vertex from the origin (cm).
    pub fn extent(&self) -> f64 {
        self.rings[0].iter().map(|v| v.length()).fold(0.0, f64::max)
    }

    /// The bounding box of the outer ring (cm): (low corner, high corner).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        self.rings[0].iter().fold(
            (DVec2::splat(f64::MAX), DVec2::splat(f64::MIN)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        )
    }

    /// Whether the region is convex: one ring, turning left at every vertex.
    pub fn is_convex(&self) -> bool {
        self.rings.len() == 1 && (0..self.rings[0].len()).all(|k| self.convex(0, k))
    }

    /// Whether the vertex `k` of ring `r` is convex for the region (the
    /// boundary turns left there).
    fn convex(&self, r: usize, k: usize) -> bool {
        let ring = &self.rings[r];
        let m = ring.len();
        let (p, q, s) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
        (q - p).perp_dot(s - q) > 0.0
    }

    /// `poly` (convex, counter-clockwise) cut by the outline as the module
    /// says, the new sides labelled `label`.
    pub fn cut(&self, poly: &mut LabeledPolygon, label: u32) {
        let m = poly.verts.len();
        if m == 0 {
            return;
        }
        let inside: Vec<bool> = poly.verts.iter().map(|v| self.contains(*v)).collect();
        if !inside.contains(&false) {
            return;
        }
        if !inside.contains(&true) {
            poly.verts.clear();
            poly.labels.clear();
            return;
        }
        let within = |p: DVec2| {
            (0..m).all(|k| {
                let (a, b) = (poly.verts[k], poly.verts[(k + 1) % m]);
                (b - a).perp_dot(p - a) >= 0.0
            })
        };
        let reflex_inside = self
            .rings
            .iter()
            .enumerate()
            .any(|(r, ring)| (0..ring.len()).any(|k| !self.convex(r, k) && within(ring[k])));
        if !reflex_inside {
            // Every edge of the outline that meets the cell bounds it there,
            // where the region in the cell is the common part of their
            // half-planes: then no vertex of the region is cut away. A slot
            // narrower than the cell, or a reflex vertex just outside it,
            // would cut away region on one side: the chords instead.
            let crossing: Vec<(DVec2, DVec2)> = self
                .edges()
                .filter(|&(_, _, a, b)| {
                    within(a)
                        || within(b)
                        || (0..m)
                            .any(|k| segments_meet(a, b, poly.verts[k], poly.verts[(k + 1) % m]))
                })
                .map(|(_, _, a, b)| (a, b))
                .collect();
            // The region is left of a → b: keep (b − a).perp()·(x − a) ≥ 0,
            // i.e. n·x ≤ n·a with n = −(b − a).perp().
            let keeps_region = poly.verts.iter().zip(&inside).all(|(v, &i)| {
                !i || crossing.iter().all(|&(a, b)| {
                    let n = -(b - a).perp();
                    n.dot(*v - a) <= 1e-12 * (b - a).length() * (v.length() + 1.0)
                })
            });
            if keeps_region {
                for (a, b) in crossing {
                    let n = -(b - a).perp();
                    poly.clip(n, n.dot(a), label);
                    if poly.verts.is_empty() {
                        return;
                    }
                }
                return;
            }
        }
        self.cut_by_chords(poly, &inside, label);
    }

    /// The chord cut: for each run of vertices outside the region, clip by
    /// the line through the cell boundary's crossings into and out of it.
    fn cut_by_chords(&self, poly: &mut LabeledPolygon, inside: &[bool], label: u32) {
        // The first point where segment a → b meets the outline, from a
        // (for a leaving) or the last (for b entering).
        let meet = |a: DVec2, b: DVec2, first: bool| -> DVec2 {
            let mut best: Option<f64> = None;
            for (_, _, c, d) in self.edges() {
                let (r, s) = (b - a, d - c);
                let den = r.perp_dot(s);
                if den == 0.0 {
                    continue;
                }
                let t = (c - a).perp_dot(s) / den;
                let u = (c - a).perp_dot(r) / den;
                if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
                    best = Some(match best {
                        None => t,
                        Some(x) if first => x.min(t),
                        Some(x) => x.max(t),
                    });
                }
            }
            a + (b - a) * best.unwrap_or(0.5)
        };
        let gone: Vec<bool> = inside.iter().map(|i| !i).collect();
        poly.cut_by_chords(&gone, meet, label);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(c: [f64; 2], s: f64) -> Vec<[f64; 2]> {
        let h = 0.5 * s;
        vec![
            [c[0] - h, c[1] - h],
            [c[0] + h, c[1] - h],
            [c[0] + h, c[1] + h],
            [c[0] - h, c[1] + h],
        ]
    }

    #[test]
    fn outlines_are_checked_and_normalised() {
        // Clockwise outer ring, counter-clockwise hole: both turned.
        let mut outer = square([0.0, 0.0], 10.0);
        outer.reverse();
        let o = Outline::new(&[outer, square([1.0, 1.0], 2.0)]).unwrap();
        assert!(area(&o.rings[0]) > 0.0 && area(&o.rings[1]) < 0.0);
        assert!((o.area() - 96.0).abs() < 1e-12);
        assert!(o.contains(DVec2::new(-3.0, -3.0)) && !o.contains(DVec2::new(1.0, 1.0)));
        assert!(!o.contains(DVec2::new(6.0, 0.0)));
        assert!(Outline::new(&[]).is_err());
        assert!(Outline::new(&[vec![[0.0, 0.0], [1.0, 0.0]]]).is_err());
        // A bow tie crosses itself; a hole outside; a hole crossing the outer ring.
        let bow = vec![[0.0, 0.0], [4.0, 2.0], [4.0, 0.0], [0.0, 3.0]];
        assert!(Outline::new(&[bow]).unwrap_err().contains("cross"));
        let far = Outline::new(&[square([0.0, 0.0], 4.0), square([10.0, 0.0], 1.0)]);
        assert!(far.unwrap_err().contains("inside"));
        let across = Outline::new(&[square([0.0, 0.0], 4.0), square([2.0, 0.0], 1.0)]);
        assert!(across.unwrap_err().contains("cross"));
        // A closing vertex repeated is dropped.
        let mut closed = square([0.0, 0.0], 2.0);
        closed.push(closed[0]);
        assert_eq!(Outline::new(&[closed]).unwrap().rings[0].len(), 4);
    }

    /// A cell across a straight side and one over a convex corner are cut
    /// exactly (their areas by hand); one over a reflex corner (the inner
    /// corner of an L) along the chord between its crossings.
    #[test]
    fn cells_are_cut_exactly_at_sides_and_convex_corners_and_by_chords_at_reflex_ones() {
        // An L: the square [0, 4]² less [2, 4]².
        let l = vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 2.0],
            [2.0, 2.0],
            [2.0, 4.0],
            [0.0, 4.0],
        ];
        let o = Outline::new(&[l]).unwrap();
        assert!((o.area() - 12.0).abs() < 1e-12);
        let cell = |lo: [f64; 2], s: f64| {
            LabeledPolygon::rectangle(DVec2::from(lo), DVec2::from(lo) + DVec2::splat(s), 1)
        };
        // Across the bottom side y = 0: keeps y ≥ 0.
        let mut p = cell([1.0, -0.5], 1.0);
        o.cut(&mut p, 9);
        assert!((area(&p.verts) - 0.5).abs() < 1e-12);
        assert_eq!(p.labels.iter().filter(|&&x| x == 9).count(), 1);
        // Over the convex corner (4, 0): keeps the quarter inside.
        let mut p = cell([3.5, -0.5], 1.0);
        o.cut(&mut p, 9);
        assert!((area(&p.verts) - 0.25).abs() < 1e-12);
        // Over the reflex corner (2, 2): the region holds 3/4 of the cell;
        // the chord from (2.5, 2) to (2, 2.5) cuts away the triangle beyond
        // it (1/8), so the cell keeps the other half of the notch's quarter
        // (the chord lies outside a concave region): 1 − 1/8.
        let mut p = cell([1.5, 1.5], 1.0);
        o.cut(&mut p, 9);
        assert!((area(&p.verts) - 0.875).abs() < 1e-12, "{}", area(&p.verts));
        // Inside and outside cells.
        let mut inside = cell([0.5, 0.5], 1.0);
        o.cut(&mut inside, 9);
        assert!((area(&inside.verts) - 1.0).abs() < 1e-15);
        let mut outside = cell([3.0, 3.0], 0.5);
        o.cut(&mut outside, 9);
        assert!(outside.verts.is_empty());
    }

    /// A slot narrower than a cell (0.4 wide, its tip outside the cell)
    /// must not delete the cell: the half-planes of its two sides have no
    /// common part, so the cell is cut by the chord instead and keeps its
    /// bank on the side of its vertices in the region. A nested hole is
    /// refused; a convex outline is known as one.
    #[test]
    fn a_slot_narrower_than_a_cell_keeps_its_banks() {
        // The square [0, 10]² with a slot x ∈ [4.8, 5.2] from y = 5 up to the top.
        let ring = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 10.0],
            [5.2, 10.0],
            [5.2, 5.0],
            [4.8, 5.0],
            [4.8, 10.0],
            [0.0, 10.0],
        ];
        let o = Outline::new(&[ring]).unwrap();
        assert!(!o.is_convex());
        // A cell [4.3, 5.3] × [7, 8]: its vertices at x = 4.3 are in the
        // region, those at x = 5.3 too, none in the slot; the slot's two
        // sides cross it. Kept whole (a slot with no vertex in it is not
        // resolved).
        let mut p = LabeledPolygon::rectangle(DVec2::new(4.3, 7.0), DVec2::new(5.3, 8.0), 1);
        o.cut(&mut p, 9);
        assert!((area(&p.verts) - 1.0).abs() < 1e-12, "{}", area(&p.verts));
        // A cell [4.5, 5.0] × [7, 8]: two vertices in the slot, two on the
        // left bank: it keeps the bank, x ≤ 4.8 (0.3 of its 0.5 width).
        let mut p = LabeledPolygon::rectangle(DVec2::new(4.5, 7.0), DVec2::new(5.0, 8.0), 1);
        o.cut(&mut p, 9);
        assert!((area(&p.verts) - 0.3).abs() < 1e-12, "{}", area(&p.verts));
        // A cell [4.7, 5.3] × [7, 8] with vertices on both banks and none
        // in the slot: kept whole, not deleted.
        let mut p = LabeledPolygon::rectangle(DVec2::new(4.7, 7.0), DVec2::new(5.3, 8.0), 1);
        o.cut(&mut p, 9);
        assert!(area(&p.verts) > 0.5, "{}", area(&p.verts));
        // A cell with a vertex in the slot and both slot sides across it: the
        // sides' half-planes (x ≤ 4.8, x ≥ 5.2) have no common part, which
        // once emptied the cell; the chord from (5.2, 8.25) to (4.8, 7.75)
        // cuts away only the tip in the slot.
        let mut p = LabeledPolygon {
            verts: vec![
                DVec2::new(4.6, 7.0),
                DVec2::new(5.4, 7.0),
                DVec2::new(5.4, 8.0),
                DVec2::new(5.0, 8.5),
            ],
            labels: vec![1; 4],
        };
        let whole = area(&p.verts);
        let tip = area(&[
            DVec2::new(4.8, 7.75),
            DVec2::new(5.2, 8.25),
            DVec2::new(5.0, 8.5),
        ]);
        o.cut(&mut p, 9);
        assert!(
            (area(&p.verts) - (whole - tip)).abs() < 1e-12,
            "{} {}",
            area(&p.verts),
            whole - tip
        );
        let nested = Outline::new(&[
            square([0.0, 0.0], 10.0),
            square([0.0, 0.0], 4.0),
            square([0.0, 0.0], 1.0),
        ]);
        assert!(nested.unwrap_err().contains("outside every other hole"));
        assert!(
            Outline::new(&[square([0.0, 0.0], 2.0)])
                .unwrap()
                .is_convex()
        );
    }
}
