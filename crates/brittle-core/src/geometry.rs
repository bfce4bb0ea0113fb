//! Convex-polygon kernel: area, centroid, polar moment (MODEL §1.4), half-plane
//! clipping with edge labels (the Voronoi construction, §1.2–1.3) and the exact
//! overlap of two convex polygons with its contact line (§1.7).
//!
//! Polygons are slices of vertices in counter-clockwise order. Lengths in cm.

use glam::DVec2;

/// 2D cross product `a × b = a_x b_y − a_y b_x`.
#[inline]
pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Signed area `A = ½ Σ (x_k y_{k+1} − x_{k+1} y_k)` (cm²), positive for CCW.
pub fn area(p: &[DVec2]) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    for k in 0..n {
        s += cross(p[k], p[(k + 1) % n]);
    }
    0.5 * s
}

/// Area (cm²) and centroid (cm) of a simple polygon (shoelace formulas of §1.4).
/// A degenerate polygon (|A| below 1e-300) returns its vertex mean.
pub fn area_centroid(p: &[DVec2]) -> (f64, DVec2) {
    let n = p.len();
    if n == 0 {
        return (0.0, DVec2::ZERO);
    }
    // Work relative to the first vertex: better conditioned for small polygons far
    // from the origin.
    let o = p[0];
    let mut a2 = 0.0;
    let mut c = DVec2::ZERO;
    for k in 0..n {
        let u = p[k] - o;
        let v = p[(k + 1) % n] - o;
        let ck = cross(u, v);
        a2 += ck;
        c += (u + v) * ck;
    }
    if a2.abs() < 1e-300 {
        let mean = p.iter().copied().sum::<DVec2>() / n as f64;
        return (0.0, mean);
    }
    (0.5 * a2, o + c / (3.0 * a2))
}

/// Polar second moment of area about the origin,
/// `(1/12) Σ c_k (x_k² + x_k x_{k+1} + x_{k+1}² + y_k² + y_k y_{k+1} + y_{k+1}²)` (cm⁴).
/// Multiply by ρh for the moment of inertia; pass vertices relative to the
/// centroid to get it about the centroid.
pub fn polar_moment(p: &[DVec2]) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    for k in 0..n {
        let a = p[k];
        let b = p[(k + 1) % n];
        s += cross(a, b) * (a.dot(a) + a.dot(b) + b.dot(b));
    }
    s / 12.0
}

/// A polygon whose every edge carries a label: `labels[k]` names the edge from
/// `verts[k]` to `verts[k+1]`. The Voronoi construction labels each edge with
/// the lattice site that produced it.
#[derive(Clone, Debug, Default)]
pub struct LabeledPolygon {
    /// Vertices, counter-clockwise (cm).
    pub verts: Vec<DVec2>,
    /// Label of the edge starting at the vertex of the same index.
    pub labels: Vec<u32>,
}

impl LabeledPolygon {
    /// An axis-aligned rectangle with all edges labelled `label`.
    pub fn rectangle(lo: DVec2, hi: DVec2, label: u32) -> Self {
        LabeledPolygon {
            verts: vec![lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)],
            labels: vec![label; 4],
        }
    }

    /// Keep the half-plane `n·x ≤ c` (Sutherland–Hodgman for one line). The new
    /// edge along the line is labelled `label`; cut edges keep theirs.
    pub fn clip(&mut self, n: DVec2, c: f64, label: u32) {
        let m = self.verts.len();
        if m == 0 {
            return;
        }
        let dist: Vec<f64> = self.verts.iter().map(|v| n.dot(*v) - c).collect();
        if dist.iter().all(|&d| d <= 0.0) {
            return;
        }
        let mut verts = Vec::with_capacity(m + 1);
        let mut labels = Vec::with_capacity(m + 1);
        for k in 0..m {
            let k1 = (k + 1) % m;
            let (a, b, da, db, l) = (
                self.verts[k],
                self.verts[k1],
                dist[k],
                dist[k1],
                self.labels[k],
            );
            let ain = da <= 0.0;
            let bin = db <= 0.0;
            if ain {
                verts.push(a);
                labels.push(l);
                if !bin {
                    verts.push(a + (b - a) * (da / (da - db)));
                    labels.push(label);
                }
            } else if bin {
                verts.push(a + (b - a) * (da / (da - db)));
                labels.push(l);
            }
        }
        self.verts = verts;
        self.labels = labels;
    }

    /// Cut away the hole |x − `centre`| < `r` (cm): where the polygon's
    /// boundary runs into the hole and out again, the part beyond the chord
    /// between the two crossings goes (the chord labelled `label`, the cut
    /// edges keep theirs), so the polygon stays convex and the hole is
    /// faceted by chords (each within its sagitta, ≤ s²/(8r) for a chord of
    /// length s, of the circle). A polygon with every vertex in the hole
    /// lies in it (both are convex) and is emptied; an edge whose ends are
    /// both outside is kept whole, however far it dips in.
    pub fn cut_hole(&mut self, centre: DVec2, r: f64, label: u32) {
        let in_hole: Vec<bool> = self
            .verts
            .iter()
            .map(|v| v.distance_squared(centre) < r * r)
            .collect();
        if !in_hole.contains(&true) {
            return;
        }
        if !in_hole.contains(&false) {
            self.verts.clear();
            self.labels.clear();
            return;
        }
        // The crossing of edge a → b with the circle, a and b on either side.
        let crossing = |a: DVec2, b: DVec2, entering: bool| {
            let d = b - a;
            let (qa, qb, qc) = (
                d.dot(d),
                2.0 * d.dot(a - centre),
                (a - centre).length_squared() - r * r,
            );
            let root = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
            let t = if entering {
                (-qb - root) / (2.0 * qa)
            } else {
                (-qb + root) / (2.0 * qa)
            };
            a + d * t.clamp(0.0, 1.0)
        };
        self.cut_by_chords(&in_hole, crossing, label);
    }

    /// Cut away, for each run of vertices marked `gone`, the part beyond the
    /// chord from where the boundary leaves the kept region to where it
    /// comes back: `crossing(a, b, leaving)` is that boundary's crossing of
    /// the edge a → b (leaving: a kept, b gone; else a gone, b kept). The
    /// chords are labelled `label`; the polygon stays convex. Needs at least
    /// one vertex kept and one gone.
    pub fn cut_by_chords(
        &mut self,
        gone: &[bool],
        crossing: impl Fn(DVec2, DVec2, bool) -> DVec2,
        label: u32,
    ) {
        let m = self.verts.len();
        let start = (0..m)
            .find(|&k| !gone[k] && gone[(k + 1) % m])
            .expect("a vertex kept and one gone");
        let mut chords = Vec::new();
        let mut k = start;
        loop {
            let k1 = (k + 1) % m;
            if !gone[k] && gone[k1] {
                let leave = crossing(self.verts[k], self.verts[k1], true);
                let mut j = k1;
                while gone[(j + 1) % m] {
                    j = (j + 1) % m;
                }
                let back = crossing(self.verts[j], self.verts[(j + 1) % m], false);
                chords.push((leave, back, self.verts[k1]));
                k = j;
            } else {
                k = k1;
            }
            if k == start {
                break;
            }
        }
        for (leave, back, gone_vertex) in chords {
            if leave.distance(back) == 0.0 {
                continue;
            }
            let mut n = (back - leave).perp();
            if n.dot(gone_vertex - leave) < 0.0 {
                n = -n;
            }
            self.clip(n, n.dot(leave), label);
        }
    }

    /// Remove edges shorter than `tol` (cm): the previous edge is extended over
    /// the removed one. Leaves an empty polygon if fewer than 3 vertices remain.
    pub fn drop_short_edges(&mut self, tol: f64) {
        let mut k = 0;
        while self.verts.len() >= 3 && k < self.verts.len() {
            let n = self.verts.len();
            if self.verts[k].distance(self.verts[(k + 1) % n]) < tol {
                // Edge k is tiny: remove its start vertex, so edge k−1 now ends
                // where edge k ended and keeps its own label.
                self.verts.remove(k);
                self.labels.remove(k);
            } else {
                k += 1;
            }
        }
        if self.verts.len() < 3 {
            self.verts.clear();
            self.labels.clear();
        }
    }
}

/// Maximum vertices of a body polygon handled by the overlap kernel.
pub const MAX_VERTS: usize = 32;
/// Capacity of the overlap scratch buffers: the intersection of an n-gon and an
/// m-gon has at most n + m vertices.
const BUF: usize = 2 * MAX_VERTS;

/// Result of [`overlap`]: the intersection polygon of two convex polygons.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overlap {
    /// Overlap area A_ov (cm²).
    pub area: f64,
    /// Centroid x_c of the overlap polygon (cm): where the contact force acts.
    pub centroid: DVec2,
    /// Unit normal ⊥ the contact line S₁S₂, oriented from polygon `a` towards
    /// polygon `b`'s side (see [`overlap`]); not yet oriented by centres.
    pub normal: DVec2,
    /// Length ℓ_c = |S₂ − S₁| of the contact line (cm); 0 when it is undefined.
    pub line_length: f64,
}

/// Fixed-capacity polygon with per-edge owner flags, for the allocation-free
/// clipping in [`overlap_with`]. `own[k]` is `false` when edge k lies on the
/// first polygon's boundary, `true` when it lies on the second's.
#[derive(Clone)]
struct Clipped {
    v: [DVec2; BUF],
    own: [bool; BUF],
    n: usize,
}

/// Reusable buffers of [`overlap_with`]; one per thread of work.
#[derive(Clone)]
pub struct OverlapScratch {
    front: Clipped,
    back: Clipped,
    side: [f64; BUF],
}

impl Default for OverlapScratch {
    fn default() -> Self {
        let c = Clipped {
            v: [DVec2::ZERO; BUF],
            own: [false; BUF],
            n: 0,
        };
        OverlapScratch {
            front: c.clone(),
            back: c,
            side: [0.0; BUF],
        }
    }
}

/// No separating-edge hint for [`overlap_with`].
pub const NO_HINT: u8 = u8::MAX;

/// [`overlap_with`] with fresh buffers and no hint: for tests and set-up, not
/// the hot loop.
pub fn overlap(a: &[DVec2], b: &[DVec2], tol: f64) -> Option<Overlap> {
    let mut no_hint = NO_HINT;
    overlap_with(&mut OverlapScratch::default(), a, b, tol, &mut no_hint)
}

/// Exact overlap of two convex CCW polygons by Sutherland–Hodgman clipping of
/// `a` by every edge line of `b` (MODEL §1.7, step 1).
///
/// The boundary intersection points S are the vertices where the edge owner
/// changes (an edge of `a` meets an edge of `b`). The contact line is S₁S₂ for
/// the two such points farthest apart; its normal is returned as it comes, and
/// the caller orients it by the centres. When there are fewer than two such
/// points (one polygon inside the other) `line_length` is 0 and `normal` is
/// zero: the caller uses the line of centres.
///
/// Returns `None` when the polygons do not overlap: empty intersection, or an
/// edge line of `b` that `a` crosses by at most `tol` (cm). Clipping starts at
/// the edge of `b` nearest to `a`, which is the separating one for most
/// disjoint neighbours, so those cost one pass over `a`.
///
/// `hint` is an edge index of `b` that separated the pair before (or
/// [`NO_HINT`]; any value is allowed). If every vertex of `a` lies on or
/// outside that edge line, the result is `None` at once; otherwise the
/// clipping runs as without a hint. When an edge separates the pair, its
/// index is stored in `hint`. A pair that touches or is apart mostly stays so
/// from step to step, so the hinted test ends most rejections with one pass
/// over `a`, without the nearest-edge search.
///
/// The hint does not change a result beyond round-off slivers: clipping
/// keeps every vertex within rounding of the convex hull of `a`, so when all
/// of `a` lies on or outside an edge line of `b`, the unhinted path either
/// finds that edge separating (`tol` ≫ rounding) or ends with a sliver of
/// width at the rounding level, far below any force threshold. The test
/// `hint_never_changes_the_overlap` checks this on random and touching pairs.
pub fn overlap_with(
    scratch: &mut OverlapScratch,
    a: &[DVec2],
    b: &[DVec2],
    tol: f64,
    hint: &mut u8,
) -> Option<Overlap> {
    debug_assert!(a.len() <= MAX_VERTS && b.len() <= MAX_VERTS);
    let nb = b.len();
    let h = *hint as usize;
    if h < nb {
        let (p, q) = (b[h], b[if h + 1 == nb { 0 } else { h + 1 }]);
        let t = q - p;
        if a.iter().all(|v| cross(t, *v - p) <= 0.0) {
            return None;
        }
    }
    let a_mean = a.iter().copied().sum::<DVec2>() / a.len() as f64;
    // Nearest edge midpoint ½(b_e + b_{e+1}): compare |b_e + b_{e+1} − 2 ā|²,
    // exactly 4× the squared distance, so the same edge wins.
    let a_mean2 = 2.0 * a_mean;
    let mut first = 0;
    let mut best = f64::INFINITY;
    for e in 0..nb {
        let d = (b[e] + b[if e + 1 == nb { 0 } else { e + 1 }]).distance_squared(a_mean2);
        if d < best {
            (best, first) = (d, e);
        }
    }
    let OverlapScratch { front, back, side } = scratch;
    // Clip from `cur` into `next`, then swap the references, not the buffers.
    let (mut cur, mut next) = (front, back);
    // Which side of the edge line p + s t each vertex of `from` lies on
    // (cross(t, x − p) ≥ 0 is inside, the left of a CCW edge): whether all are
    // inside, and the largest side value.
    let sides = |from: &[DVec2], p: DVec2, t: DVec2, side: &mut [f64; BUF]| {
        let mut all_in = true;
        let mut s_max = f64::NEG_INFINITY;
        for (k, v) in from.iter().enumerate() {
            let s = cross(t, *v - p);
            side[k] = s;
            all_in &= s >= 0.0;
            s_max = if s > s_max { s } else { s_max };
        }
        (all_in, s_max)
    };
    let separated =
        |s_max: f64, t: DVec2| s_max <= 0.0 || s_max * s_max <= tol * tol * t.length_squared();
    // The first edge is tested on `a` itself: most disjoint neighbours stop
    // here, before anything is copied.
    let mut e = first;
    let mut first_pass = {
        let p = b[e];
        let t = b[if e + 1 == nb { 0 } else { e + 1 }] - p;
        let (all_in, s_max) = sides(a, p, t, side);
        if !all_in && separated(s_max, t) {
            *hint = e as u8;
            return None;
        }
        Some(all_in)
    };
    cur.n = a.len();
    cur.v[..a.len()].copy_from_slice(a);
    cur.own[..a.len()].fill(false);
    for _ in 0..nb {
        let edge = e;
        let p = b[edge];
        e = if e + 1 == nb { 0 } else { e + 1 };
        let t = b[e] - p;
        let m = cur.n;
        let all_in = match first_pass.take() {
            Some(all_in) => all_in,
            None => {
                let (all_in, s_max) = sides(&cur.v[..m], p, t, side);
                if !all_in && separated(s_max, t) {
                    *hint = edge as u8;
                    return None;
                }
                all_in
            }
        };
        if all_in {
            continue;
        }
        next.n = 0;
        let mut push = |v: DVec2, own: bool| {
            next.v[next.n] = v;
            next.own[next.n] = own;
            next.n += 1;
        };
        for k in 0..m {
            let k1 = if k + 1 == m { 0 } else { k + 1 };
            let (va, vb, sa, sb) = (cur.v[k], cur.v[k1], side[k], side[k1]);
            let ain = sa >= 0.0;
            let bin = sb >= 0.0;
            if ain {
                push(va, cur.own[k]);
                if !bin {
                    push(va + (vb - va) * (sa / (sa - sb)), true);
                }
            } else if bin {
                push(va + (vb - va) * (sa / (sa - sb)), cur.own[k]);
            }
        }
        std::mem::swap(&mut cur, &mut next);
        if cur.n < 3 {
            return None;
        }
    }
    let poly = &cur.v[..cur.n];
    let (area, centroid) = area_centroid(poly);
    if area <= 0.0 {
        return None;
    }
    // Boundary intersection points: where the owner of consecutive edges changes.
    // (Indices into `cur.v`, not points: a 64-byte array, not a 1 KB one to zero.)
    let mut s_at = [0u8; BUF];
    let mut ns = 0;
    for k in 0..cur.n {
        let prev = if k == 0 { cur.n - 1 } else { k - 1 };
        if cur.own[prev] != cur.own[k] {
            s_at[ns] = k as u8;
            ns += 1;
        }
    }
    let s_pt = |i: usize| cur.v[s_at[i] as usize];
    let (mut normal, mut line_length) = (DVec2::ZERO, 0.0);
    if ns >= 2 {
        let (mut best, mut bi, mut bj) = (-1.0, 0, 1);
        for i in 0..ns {
            for j in i + 1..ns {
                let d = s_pt(i).distance_squared(s_pt(j));
                if d > best {
                    (best, bi, bj) = (d, i, j);
                }
            }
        }
        line_length = best.sqrt();
        if line_length > 0.0 {
            let t = (s_pt(bj) - s_pt(bi)) / line_length;
            normal = DVec2::new(t.y, -t.x);
        }
    }
    Some(Overlap {
        area,
        centroid,
        normal,
        line_length,
    })
}

/// The part of the convex polygon `p` (CCW, at most [`MAX_VERTS`] vertices)
/// beyond the line x = `line_x`, where a rigid plate fills x ≥ `line_x`
/// (MODEL §1.15): one Sutherland–Hodgman clip. Its normal is +x̂ (from the
/// polygon into the plate) and its contact line is the chord of `p` on the
/// line. `None` if less than `min_area` (cm²) lies beyond.
pub fn plate_overlap(p: &[DVec2], line_x: f64, min_area: f64) -> Option<Overlap> {
    wall_overlap(p, line_x, 1.0, min_area)
}

/// [`plate_overlap`] with a wall that fills x ≥ `line_x` (`facing` = 1) or
/// x ≤ `line_x` (`facing` = −1): the normal is `facing` x̂. With `facing` =
/// 1 every product by it is exact, so the plate's overlap is unchanged.
pub fn wall_overlap(p: &[DVec2], line_x: f64, facing: f64, min_area: f64) -> Option<Overlap> {
    let n = p.len();
    let mut out = [DVec2::ZERO; MAX_VERTS + 1];
    let (mut m, mut chord) = (0, [DVec2::ZERO; 2]);
    let mut crossings = 0;
    for k in 0..n {
        let (a, b) = (p[k], p[(k + 1) % n]);
        let (da, db) = (facing * (a.x - line_x), facing * (b.x - line_x));
        if da >= 0.0 {
            out[m] = a;
            m += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            // The crossing, on the line exactly (x is set to it).
            let t = da / (da - db);
            let c = DVec2::new(line_x, a.y + t * (b.y - a.y));
            out[m] = c;
            m += 1;
            if crossings < 2 {
                chord[crossings] = c;
            }
            crossings += 1;
        }
    }
    if m < 3 {
        return None;
    }
    let (area, centroid) = area_centroid(&out[..m]);
    (area >= min_area).then(|| Overlap {
        area,
        centroid,
        normal: DVec2::new(facing, 0.0),
        line_length: if crossings == 2 {
            chord[0].distance(chord[1])
        } else {
            0.0
        },
    })
}

/// Rotation of body-frame vertices by the angle whose cosine and sine are given,
/// then translation by `x`: `x_k = R(φ) x_k^body + X`.
#[inline]
pub fn to_world(body: DVec2, cos: f64, sin: f64, x: DVec2) -> DVec2 {
    DVec2::new(
        cos * body.x - sin * body.y + x.x,
        sin * body.x + cos * body.y + x.y,
    )
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A hole cuts a unit square along the chord between its crossings: a
    /// circle of radius 2.3 about (−2, 0.5) crosses y = 0 and y = 1 at
    /// x = √(2.3² − 0.5²) − 2, so the square keeps [x, 1] × [0, 1], the
    /// chord labelled as asked and the cut sides keeping theirs; a square
    /// wholly in the hole is emptied, one wholly out (or with an edge that
    /// only dips in) kept.
    #[test]
    fn a_hole_cuts_along_its_chord() {
        let mut p = LabeledPolygon::rectangle(DVec2::ZERO, DVec2::ONE, 7);
        p.cut_hole(DVec2::new(-2.0, 0.5), 2.3, 99);
        let x = (2.3f64 * 2.3 - 0.25).sqrt() - 2.0;
        assert!((area(&p.verts) - (1.0 - x)).abs() < 1e-12, "{:?}", p.verts);
        assert_eq!(p.verts.len(), 4);
        assert_eq!(p.labels.iter().filter(|&&l| l == 99).count(), 1);
        assert!(p.verts.iter().all(|v| v.x >= x - 1e-12));
        let mut inside = LabeledPolygon::rectangle(DVec2::ZERO, DVec2::ONE, 7);
        inside.cut_hole(DVec2::splat(0.5), 2.0, 99);
        assert!(inside.verts.is_empty());
        let mut outside = LabeledPolygon::rectangle(DVec2::ZERO, DVec2::ONE, 7);
        outside.cut_hole(DVec2::new(5.0, 5.0), 1.0, 99);
        assert_eq!(outside.verts.len(), 4);
        // The circle about (0.5, −0.9) of radius 1 dips 0.1 into the bottom
        // edge without reaching a vertex: the edge is kept whole.
        let mut dipped = LabeledPolygon::rectangle(DVec2::ZERO, DVec2::ONE, 7);
        dipped.cut_hole(DVec2::new(0.5, -0.9), 1.0, 99);
        assert!((area(&dipped.verts) - 1.0).abs() < 1e-15);
    }

    /// The axis-aligned square of side `s` (cm) centred on `c`, CCW.
    pub(crate) fn square(c: DVec2, s: f64) -> Vec<DVec2> {
        let h = 0.5 * s;
        vec![
            c + DVec2::new(-h, -h),
            c + DVec2::new(h, -h),
            c + DVec2::new(h, h),
            c + DVec2::new(-h, h),
        ]
    }

    fn regular(n: usize, r: f64, rot: f64, c: DVec2) -> Vec<DVec2> {
        (0..n)
            .map(|k| {
                let a = rot + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                c + DVec2::new(r * a.cos(), r * a.sin())
            })
            .collect()
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn plate_overlap_of_a_square_pressed_to_a_known_depth() {
        // A square of side s whose right side is a depth d past the line:
        // area s d, centroid d/2 inside the line, chord s.
        let (s, d) = (1.5, 0.02);
        let c = DVec2::new(4.0, -2.0);
        let line = c.x + 0.5 * s - d;
        let ov = plate_overlap(&square(c, s), line, 0.0).unwrap();
        assert!(close(ov.area, s * d, 1e-12), "{}", ov.area);
        assert!(ov.centroid.distance(DVec2::new(line + 0.5 * d, c.y)) < 1e-13);
        assert!(close(ov.line_length, s, 1e-14));
        assert_eq!(ov.normal, DVec2::X);
        // A corner first (a square turned by 45°): a triangle of area d²
        // with a chord 2d, centroid d/3 from the line.
        let h = 0.5 * s * std::f64::consts::SQRT_2;
        let diamond = regular(4, h, 0.0, c);
        let ov = plate_overlap(&diamond, c.x + h - d, 0.0).unwrap();
        assert!(close(ov.area, d * d, 1e-9), "{}", ov.area);
        assert!(close(ov.line_length, 2.0 * d, 1e-9));
        assert!((ov.centroid.x - (c.x + h - d + d / 3.0)).abs() < 1e-12);
        // Clear of the line, or below the area floor: no overlap.
        assert!(plate_overlap(&square(c, s), c.x + s, 0.0).is_none());
        assert!(plate_overlap(&square(c, s), line, 1.0).is_none());
        // Wholly past the line: the whole square, no contact line.
        let all = plate_overlap(&square(c, s), c.x - s, 0.0).unwrap();
        assert!(close(all.area, s * s, 1e-14));
        assert_eq!(all.line_length, 0.0);
    }

    #[test]
    fn square_area_centroid_inertia() {
        let s = 2.5;
        let c = DVec2::new(3.0, -1.0);
        let p = square(c, s);
        let (a, g) = area_centroid(&p);
        assert!(close(a, s * s, 1e-14));
        assert!(g.distance(c) < 1e-14);
        let rel: Vec<_> = p.iter().map(|v| *v - g).collect();
        // J/(ρh) = A (s² + s²)/12 for a square about its centre.
        assert!(close(polar_moment(&rel), s.powi(4) / 6.0, 1e-14));
    }

    #[test]
    fn triangle_area_centroid_inertia() {
        // Right triangle with legs b (x) and h (y): A = bh/2, centroid (b/3, h/3),
        // polar moment about centroid = A (b² + h²)/18.
        let (b, h) = (3.0, 2.0);
        let p = vec![DVec2::ZERO, DVec2::new(b, 0.0), DVec2::new(0.0, h)];
        let (a, g) = area_centroid(&p);
        assert!(close(a, b * h / 2.0, 1e-14));
        assert!(g.distance(DVec2::new(b / 3.0, h / 3.0)) < 1e-14);
        let rel: Vec<_> = p.iter().map(|v| *v - g).collect();
        assert!(close(polar_moment(&rel), a * (b * b + h * h) / 18.0, 1e-13));
    }

    #[test]
    fn hexagon_area_centroid_inertia() {
        // Regular hexagon of side s: A = 3√3 s²/2, J/(ρh) = 5√3 s⁴/8.
        let s = 1.3;
        let c = DVec2::new(-2.0, 5.0);
        let p = regular(6, s, 0.3, c);
        let (a, g) = area_centroid(&p);
        assert!(close(a, 1.5 * 3f64.sqrt() * s * s, 1e-14));
        assert!(g.distance(c) < 1e-13);
        let rel: Vec<_> = p.iter().map(|v| *v - g).collect();
        assert!(close(
            polar_moment(&rel),
            5.0 * 3f64.sqrt() * s.powi(4) / 8.0,
            1e-13
        ));
    }

    #[test]
    fn overlap_of_axis_aligned_squares() {
        // Unit squares offset by (0.3, 0.4): overlap (1−0.3)(1−0.4) = 0.42, centred
        // halfway between the centres.
        let a = square(DVec2::ZERO, 1.0);
        let b = square(DVec2::new(0.3, 0.4), 1.0);
        let o = overlap(&a, &b, 0.0).unwrap();
        assert!(close(o.area, 0.42, 1e-14));
        assert!(o.centroid.distance(DVec2::new(0.15, 0.2)) < 1e-14);
        // The contact line joins (0.5, −0.1) and (−0.2, 0.5).
        assert!(close(
            o.line_length,
            (0.7f64 * 0.7 + 0.6 * 0.6).sqrt(),
            1e-14
        ));
    }

    #[test]
    fn overlap_of_square_and_rotated_square() {
        // A unit square and itself turned by 45°: a regular octagon of inradius ½,
        // area 8 r² tan(π/8) = 2(√2 − 1).
        let a = square(DVec2::ZERO, 1.0);
        let b = regular(4, 0.5 * 2f64.sqrt(), 0.0, DVec2::ZERO);
        let o = overlap(&a, &b, 0.0).unwrap();
        assert!(close(o.area, 2.0 * (2f64.sqrt() - 1.0), 1e-14));
        assert!(o.centroid.length() < 1e-14);
    }

    #[test]
    fn shared_edge_has_no_overlap() {
        let a = square(DVec2::ZERO, 1.0);
        let b = square(DVec2::new(1.0, 0.3), 1.0);
        let area = overlap(&a, &b, 0.0).map_or(0.0, |o| o.area);
        assert!(area < 1e-12, "area {area}");
    }

    #[test]
    fn contained_polygon_has_no_contact_line() {
        let a = square(DVec2::ZERO, 2.0);
        let b = square(DVec2::new(0.1, 0.0), 0.5);
        let o = overlap(&a, &b, 0.0).unwrap();
        assert!(close(o.area, 0.25, 1e-14));
        assert_eq!(o.line_length, 0.0);
    }

    #[test]
    fn labeled_clip_keeps_and_creates_labels() {
        let mut p = LabeledPolygon::rectangle(DVec2::ZERO, DVec2::new(2.0, 1.0), 7);
        p.clip(DVec2::X, 1.0, 42); // keep x ≤ 1
        assert_eq!(p.verts.len(), 4);
        assert!(close(area(&p.verts), 1.0, 1e-15));
        assert_eq!(p.labels.iter().filter(|&&l| l == 42).count(), 1);
        let k = p.labels.iter().position(|&l| l == 42).unwrap();
        assert!((p.verts[k].x - 1.0).abs() < 1e-15 && (p.verts[(k + 1) % 4].x - 1.0).abs() < 1e-15);
    }

    fn arb_convex() -> impl Strategy<Value = Vec<DVec2>> {
        // Random convex polygon: sorted random angles on a circle of random radius.
        (
            3usize..10,
            0.3f64..2.0,
            prop::collection::vec(0.0f64..1.0, 10),
            -1.0f64..1.0,
            -1.0f64..1.0,
        )
            .prop_map(|(n, r, u, cx, cy)| {
                let mut ang: Vec<f64> = u[..n].iter().map(|x| x * std::f64::consts::TAU).collect();
                ang.sort_by(|a, b| a.partial_cmp(b).unwrap());
                ang.dedup_by(|a, b| (*a - *b).abs() < 0.05);
                let mut p: Vec<DVec2> = ang
                    .iter()
                    .map(|a| DVec2::new(cx + r * a.cos(), cy + r * a.sin()))
                    .collect();
                if p.len() < 3 {
                    p = regular(3, r, 0.0, DVec2::new(cx, cy));
                }
                p
            })
    }

    proptest! {
        #[test]
        fn overlap_symmetric_and_rigid_invariant(
            a in arb_convex(), b in arb_convex(),
            rot in -7.0f64..7.0, tx in -50.0f64..50.0, ty in -50.0f64..50.0,
        ) {
            let ab = overlap(&a, &b, 0.0);
            let ba = overlap(&b, &a, 0.0);
            let (c, s) = (rot.cos(), rot.sin());
            let t = DVec2::new(tx, ty);
            let mv = |p: &Vec<DVec2>| p.iter().map(|v| to_world(*v, c, s, t)).collect::<Vec<_>>();
            let moved = overlap(&mv(&a), &mv(&b), 0.0);
            let area = |o: Option<Overlap>| o.map_or(0.0, |o| o.area);
            let scale = 1e-12 * (1.0 + t.length()) * 10.0;
            prop_assert!((area(ab) - area(ba)).abs() <= scale);
            prop_assert!((area(ab) - area(moved)).abs() <= scale);
            if let (Some(o1), Some(o2), Some(o3)) = (ab, ba, moved)
                && o1.area > 1e-6
            {
                prop_assert!(o1.centroid.distance(o2.centroid) <= 1e-9);
                let expect = to_world(o1.centroid, c, s, t);
                prop_assert!(expect.distance(o3.centroid) <= 1e-9 * (1.0 + t.length()));
                prop_assert!((o1.line_length - o3.line_length).abs() <= 1e-9 * (1.0 + t.length()));
            }
        }

        /// A separating-edge hint, right or wrong, never changes an overlap
        /// (after the force threshold), on random pairs and on neighbours
        /// sharing an edge, moved apart or together from 1e-15 cm to 1e-3 cm
        /// (the touching pairs of the intact disc, where rounding decides).
        #[test]
        fn hint_never_changes_the_overlap(
            a in arb_convex(), other in arb_convex(), k in 0usize..10,
            kind in prop::sample::select(vec![0.0, 1e-15, 1e-13, 1e-12, 1e-11, 1e-9, 1e-3]),
            rot in -1.0f64..1.0, sx in -1.0f64..1.0, sy in -1.0f64..1.0,
        ) {
            let (tol, min_area) = (1e-12, 1e-12);
            // `kind` 1e-3 also uses an independent random polygon.
            let b = if kind == 1e-3 && k % 2 == 0 {
                other
            } else {
                let (p, q) = (a[k % a.len()], a[(k + 1) % a.len()]);
                let t = (q - p).normalize();
                let n = DVec2::new(t.y, -t.x);
                let m = 0.5 * (p + q);
                let (c, s) = ((rot * kind).cos(), (rot * kind).sin());
                let shift = DVec2::new(sx, sy) * kind;
                [q, p, p + 0.7 * n, q + 0.7 * n]
                    .iter()
                    .map(|v| to_world(*v - m, c, s, m + shift))
                    .collect()
            };
            let mut scratch = OverlapScratch::default();
            let mut run = |hint: u8| {
                let mut h = hint;
                overlap_with(&mut scratch, &a, &b, tol, &mut h).filter(|o| o.area >= min_area)
            };
            let reference = run(NO_HINT);
            for hint in 0..=b.len() as u8 {
                prop_assert_eq!(run(hint), reference, "hint {}", hint);
            }
        }
    }
}
