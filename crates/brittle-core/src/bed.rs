//! The bonded-side law (`bonded_overlap = "bed"`, issue 32's third lever):
//! the overlap of two polygons that still share an intact side, to first
//! order in their relative motion, instead of clipping them exactly.
//!
//! Two polygons joined by a beam share a side A–B at t = 0. After a small
//! relative motion their two copies of that side are nearly coincident
//! segments, and the polygons overlap in the thin region between them where
//! j's copy lies inside i: the bed of normal springs along the side whose
//! stiffness `timestep.rs` assembles for ω_max. With s the distance along the
//! side and δ(s) the penetration of j's copy into i (linear in s, both
//! copies being straight),
//!
//!   A_ov = ∫ max(δ(s), 0) ds   over the stretch of s both copies cover,
//!
//! centred at the δ-weighted mean s̄, midway between the copies (exact for a
//! trapezoid of two straight sides); the normal is ⊥ the mean direction of
//! the copies, the contact length ℓ_c the stretch where δ > 0. The contact
//! law ([`crate::contact::ContactLaw::force_of`]) then takes this overlap as
//! it takes the exact one.
//!
//! **Its error against the exact clip** ([`crate::geometry::overlap_with`]),
//! bounded from the state at hand:
//! * the exact overlap's ends are cut by the polygons' adjacent sides, not
//!   ⊥ the shared side: at depth t an end is at max(t cot α_i,
//!   (δ_end − t) cot α_j) from the bed's, so each end adds or removes at most
//!   ¾ κ δ_end², κ the largest |cot| of the four interior angles at A and B
//!   (at least 1, for what the first order leaves out), and over
//!   A_ov = ℓ⁺ (δ_0 + δ_1)/2 the area (and the elastic force ∝ A_ov) is off
//!   by at most e_A = 1.5 κ δ_max/ℓ⁺;
//! * the exact contact line joins the boundary crossings, which lie at
//!   either end on either copy, so within δ_end/2 of the mid-line between the
//!   copies whose normal the bed takes: its direction is within
//!   e_n = δ_max/ℓ⁺ of the bed's (in a wedge, δ_max/ℓ⁺ is the copies'
//!   relative rotation).
//!
//! The bed is used while e_A + e_n = (1.5 κ + 1) δ_max/ℓ⁺ ≤ `tolerance` (the bound on the force's
//! relative error, `bonded_overlap_tolerance`), the exact clip otherwise;
//! `bed_matches_the_exact_clip_within_its_bound` checks both on hand-made
//! and lattice pairs.

use crate::geometry::{Overlap, cross};
use glam::DVec2;

/// The side two bonded polygons share, as vertices of each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SharedSide {
    /// Indices in polygon i of the side's ends A and B (B follows A, CCW).
    pub on_i: [u8; 2],
    /// Indices in polygon j of the same ends A and B (A follows B, CCW).
    pub on_j: [u8; 2],
    /// κ (1): the largest |cot| of the interior angles at A and B of both
    /// polygons, at least 1.
    pub kappa: f64,
}

/// How often the bed decided a bonded pair within reach and how often it
/// left it to the exact clip, over the steps this process took (like
/// [`crate::sim::StageSeconds`], never in a result).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct BedCounts {
    /// Pairs the bed decided (pressed or apart).
    pub bed: u64,
    /// Pairs beyond its bound, clipped exactly.
    pub clip: u64,
}

impl std::ops::AddAssign for BedCounts {
    fn add_assign(&mut self, o: BedCounts) {
        self.bed += o.bed;
        self.clip += o.clip;
    }
}

/// What the bed says of a bonded pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bed {
    /// The pair's overlap, or `None` if its copies do not press (within the
    /// touch tolerance, or below the least area).
    Decided(Option<Overlap>),
    /// The motion is too large for the bound: clip exactly.
    Beyond,
}

fn next(k: usize, n: usize) -> usize {
    if k + 1 == n { 0 } else { k + 1 }
}

fn prev(k: usize, n: usize) -> usize {
    if k == 0 { n - 1 } else { k - 1 }
}

/// |cot| of the angle between `u` and `w` (∞ when they are parallel).
fn abs_cot(u: DVec2, w: DVec2) -> f64 {
    (u.dot(w) / cross(u, w)).abs()
}

impl SharedSide {
    /// The shared side `side` (its two ends, cm) as vertices of the CCW
    /// polygons `vi` and `vj` (world vertices at t = 0, cm), each end within
    /// `tol` (cm) of a vertex of both; `None` if it is not a side of both
    /// (then the pair is always clipped exactly).
    pub fn find(vi: &[DVec2], vj: &[DVec2], side: [DVec2; 2], tol: f64) -> Option<SharedSide> {
        let nearest = |v: &[DVec2], p: DVec2| {
            let (k, d) = v
                .iter()
                .enumerate()
                .map(|(k, q)| (k, q.distance(p)))
                .min_by(|a, b| a.1.total_cmp(&b.1))?;
            (d <= tol).then_some(k)
        };
        let (ni, nj) = (vi.len(), vj.len());
        let (p, q) = (nearest(vi, side[0])?, nearest(vi, side[1])?);
        let (ia, ib) = if next(p, ni) == q {
            (p, q)
        } else if next(q, ni) == p {
            (q, p)
        } else {
            return None;
        };
        let (ja, jb) = (nearest(vj, vi[ia])?, nearest(vj, vi[ib])?);
        if next(jb, nj) != ja || ni > u8::MAX as usize || nj > u8::MAX as usize {
            return None;
        }
        let cots = [
            abs_cot(vi[ib] - vi[ia], vi[prev(ia, ni)] - vi[ia]),
            abs_cot(vi[ia] - vi[ib], vi[next(ib, ni)] - vi[ib]),
            abs_cot(vj[jb] - vj[ja], vj[next(ja, nj)] - vj[ja]),
            abs_cot(vj[ja] - vj[jb], vj[prev(jb, nj)] - vj[jb]),
        ];
        let kappa = cots.iter().fold(1.0_f64, |m, &c| m.max(c));
        kappa.is_finite().then_some(SharedSide {
            on_i: [ia as u8, ib as u8],
            on_j: [ja as u8, jb as u8],
            kappa,
        })
    }

    /// The bed's overlap of the CCW world polygons `vi` and `vj` (cm):
    /// penetrations up to `touch` (cm) are touching, areas below `min_area`
    /// (cm²) no overlap, as for the exact clip; [`Bed::Beyond`] when the
    /// bound on the force's relative error exceeds `tolerance` (1).
    #[inline]
    pub fn overlap(
        &self,
        vi: &[DVec2],
        vj: &[DVec2],
        touch: f64,
        min_area: f64,
        tolerance: f64,
    ) -> Bed {
        let (a, b) = (vi[self.on_i[0] as usize], vi[self.on_i[1] as usize]);
        let (a2, b2) = (vj[self.on_j[0] as usize], vj[self.on_j[1] as usize]);
        let (ti, tj) = (b - a, b2 - a2);
        // Apart at once if no end of either copy lies inside the other
        // polygon's side line (i's inside is left of A → B, j's right): then
        // δ ≤ 0 all along, the usual case of a stretched beam, decided in
        // four cross products as the clip's separating-edge hint would be.
        let into_i = cross(ti, a2 - a).max(cross(ti, b2 - a));
        let into_j = cross(tj, a2 - a).max(cross(tj, a2 - b));
        if into_i <= 0.0 && into_j <= 0.0 {
            return Bed::Decided(None);
        }
        // ê the copies' mean direction (it bisects them: ti/|ti| + tj/|tj|
        // ∝ ti |tj| + tj |ti|), n̂ its right normal: out of i (CCW, A → B)
        // into j.
        let e = (ti * tj.length() + tj * ti.length()).normalize();
        let n = DVec2::new(e.y, -e.x);
        // Each copy in (s, y) = (along ê, along n̂) from A on i.
        let (s_b, y_b) = (ti.dot(e), ti.dot(n));
        let (pa2, pb2) = (a2 - a, b2 - a);
        let (s_a2, y_a2, s_b2, y_b2) = (pa2.dot(e), pa2.dot(n), pb2.dot(e), pb2.dot(n));
        let (lo, hi) = (s_a2.max(0.0), s_b.min(s_b2));
        if hi <= lo || s_b <= 0.0 || s_b2 <= s_a2 {
            return Bed::Beyond;
        }
        let (k_i, k_j) = (y_b / s_b, (y_b2 - y_a2) / (s_b2 - s_a2));
        let y_i = |s: f64| k_i * s;
        let y_j = |s: f64| y_a2 + k_j * (s - s_a2);
        let depth = |s: f64| y_i(s) - y_j(s);
        let (d_lo, d_hi) = (depth(lo), depth(hi));
        let d_max = d_lo.max(d_hi);
        if d_max <= touch {
            return Bed::Decided(None);
        }
        // The stretch where δ > 0, [s0, s1], and δ at its ends.
        let (s0, s1, d0, d1) = if d_lo >= 0.0 && d_hi >= 0.0 {
            (lo, hi, d_lo, d_hi)
        } else {
            let zero = lo + (hi - lo) * (d_lo / (d_lo - d_hi));
            if d_lo > 0.0 {
                (lo, zero, d_lo, 0.0)
            } else {
                (zero, hi, 0.0, d_hi)
            }
        };
        let pressed = s1 - s0;
        // The bound (1.5 κ + 1) δ_max/ℓ⁺ ≤ tolerance, without dividing
        // (false for a NaN of degenerate geometry: then clip).
        let within = (1.5 * self.kappa + 1.0) * d_max <= tolerance * pressed;
        if !within {
            return Bed::Beyond;
        }
        let area = 0.5 * (d0 + d1) * pressed;
        if area < min_area {
            return Bed::Decided(None);
        }
        // Trapezoid of heights d0, d1 over [s0, s1]: centroid at
        // s0 + (s1 − s0)(d0 + 2 d1)/(3 (d0 + d1)), midway between the copies.
        let s = s0 + pressed * (d0 + 2.0 * d1) / (3.0 * (d0 + d1));
        let y = 0.5 * (y_i(s) + y_j(s));
        Bed::Decided(Some(Overlap {
            area,
            centroid: a + e * s + n * y,
            normal: n,
            line_length: pressed,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Body, ContactForce, ContactLaw};
    use crate::geometry::overlap;
    use std::f64::consts::PI;

    /// A regular hexagon of circumradius 1 centred at `c`, CCW.
    fn hexagon(c: DVec2) -> Vec<DVec2> {
        (0..6)
            .map(|k| c + DVec2::from_angle(PI / 6.0 + k as f64 * PI / 3.0))
            .collect()
    }

    /// Rigid motion of `v`: rotation by `angle` about `pivot`, then `shift`.
    fn moved(v: &[DVec2], pivot: DVec2, angle: f64, shift: DVec2) -> Vec<DVec2> {
        let r = DVec2::from_angle(angle);
        v.iter()
            .map(|p| pivot + r.rotate(*p - pivot) + shift)
            .collect()
    }

    fn pair() -> (Vec<DVec2>, Vec<DVec2>, SharedSide) {
        let w = 3f64.sqrt();
        let (vi, vj) = (hexagon(DVec2::ZERO), hexagon(DVec2::new(w, 0.0)));
        let side = [DVec2::new(0.5 * w, -0.5), DVec2::new(0.5 * w, 0.5)];
        let s = SharedSide::find(&vi, &vj, side, 1e-12).expect("a shared side");
        (vi, vj, s)
    }

    #[test]
    fn the_shared_side_is_found_with_its_angles() {
        let (_, _, s) = pair();
        // Interior angles of 120°: |cot| = 1/√3 < 1, so κ = 1.
        assert_eq!(s.kappa, 1.0);
        assert_eq!((s.on_i, s.on_j), ([5, 0], [3, 2]));
        let (vi, vj) = (hexagon(DVec2::ZERO), hexagon(DVec2::new(5.0, 0.0)));
        let far = [DVec2::new(0.8660254, -0.5), DVec2::new(0.8660254, 0.5)];
        assert_eq!(SharedSide::find(&vi, &vj, far, 1e-6), None);
    }

    #[test]
    fn a_uniform_press_is_a_rectangle_of_the_side() {
        // j pressed into i by δ along −x: the exact overlap is the side
        // (length 1) times δ, plus δ²/(4√3) at each end.
        let (vi, vj, s) = pair();
        let d = 1e-3;
        let vj = moved(&vj, DVec2::ZERO, 0.0, DVec2::new(-d, 0.0));
        let Bed::Decided(Some(bed)) = s.overlap(&vi, &vj, 1e-12, 1e-15, 0.01) else {
            panic!("the bed decides a small press");
        };
        assert!((bed.area - d).abs() < 1e-15);
        assert!((bed.normal - DVec2::X).length() < 1e-12);
        let exact = overlap(&vi, &vj, 1e-12).unwrap();
        let ends = d * d / (2.0 * 3f64.sqrt());
        assert!((exact.area - (d + ends)).abs() < 1e-14);
        assert!((bed.centroid - exact.centroid).length() < 1e-12);
    }

    #[test]
    fn apart_or_beyond() {
        let (vi, vj, s) = pair();
        let pulled = moved(&vj, DVec2::ZERO, 0.0, DVec2::new(1e-3, 0.0));
        assert_eq!(
            s.overlap(&vi, &pulled, 1e-12, 1e-15, 0.01),
            Bed::Decided(None)
        );
        // 2% of the side pressed: the bound (1.5 κ + 1) δ/ℓ = 0.05 exceeds 1%.
        let deep = moved(&vj, DVec2::ZERO, 0.0, DVec2::new(-0.02, 0.0));
        assert_eq!(s.overlap(&vi, &deep, 1e-12, 1e-15, 0.01), Bed::Beyond);
        // A 4° turn about the side's middle: a wedge with δ_max/ℓ⁺ ≈ 0.07.
        let turned = moved(&vj, DVec2::new(0.866, 0.0), 0.07, DVec2::new(-1e-4, 0.0));
        assert_eq!(s.overlap(&vi, &turned, 1e-12, 1e-15, 0.01), Bed::Beyond);
    }

    /// splitmix64, for reproducible motions without the run's streams.
    fn uniform(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The contact force of the overlap `ov` of i and j, i at rest and j
    /// moving at `v` (cm/s).
    fn force(ov: Overlap, vi: &[DVec2], vj: &[DVec2], v: DVec2) -> ContactForce {
        let law = ContactLaw {
            modulus_thickness: 1e10,
            damping_ratio: 0.002,
            tangential_damping: 1.0,
            friction: 0.3,
            min_area: 0.0,
            touch_tolerance: 0.0,
        };
        let body = |verts: &[DVec2], v| {
            let (area, x) = crate::geometry::area_centroid(verts);
            Body {
                verts: &[],
                x,
                v,
                omega: 0.0,
                mass: 5.0 * area,
                radius_eq: (area / PI).sqrt(),
            }
        };
        law.force_of(ov, &body(vi, DVec2::ZERO), &body(vj, v), true)
            .expect("a normal")
    }

    /// Bed against exact clip for one moved pair: `Some(taken)` if the bed
    /// decided, `None` if it deferred to the clip. Panics if a decided
    /// bed is off by more than its bound.
    fn check(s: &SharedSide, vi: &[DVec2], vj: &[DVec2], tol: f64, lever: f64) -> Option<bool> {
        let exact = overlap(vi, vj, 1e-12);
        match s.overlap(vi, vj, 1e-12, 0.0, tol) {
            Bed::Beyond => None,
            Bed::Decided(None) => {
                // Apart by the bed: the clip finds no overlap either, or a
                // sliver far below any pressed pair's.
                let area = exact.map_or(0.0, |e| e.area);
                assert!(area < 1e-9 * lever * lever, "bed apart, clip {area:e}");
                Some(false)
            }
            Bed::Decided(Some(bed)) => {
                let exact = exact.expect("the clip overlaps where the bed does");
                for v in [DVec2::ZERO, DVec2::new(-30.0, 20.0)] {
                    let (b, e) = (force(bed, vi, vj, v), force(exact, vi, vj, v));
                    // The bound is on each part of the force (elastic,
                    // damping, friction): the scale is the sum of their
                    // sizes, as a receding pair's net force can cancel.
                    let p = e.parts;
                    let scale = p.elastic.abs() + p.damping.abs() + p.friction.abs();
                    let off = (b.force_on_j - e.force_on_j).length() / scale;
                    assert!(off <= tol, "force {b:?} against {e:?}: {off:e} > {tol}");
                    for (tb, te) in [(b.torque_i, e.torque_i), (b.torque_j, e.torque_j)] {
                        assert!(
                            (tb - te).abs() <= tol * scale * lever,
                            "torque {tb:e} against {te:e}"
                        );
                    }
                }
                Some(true)
            }
        }
    }

    /// Hand-made pairs (two hexagons, j pressed, slid and turned: each alone
    /// and together) and the pairs of a generated disc under random small
    /// motions: wherever the bed decides, its force is within the bound
    /// (1%) of the exact clip's (relative to the sum of the sizes of its
    /// elastic, damping and friction parts), its torques within 1% of that
    /// times the polygon's size; large motions go to the clip.
    #[test]
    fn bed_matches_the_exact_clip_within_its_bound() {
        let tol = 0.01;
        let (vi, vj, s) = pair();
        let mut taken = [0usize; 3];
        let mut count = |r: Option<bool>| taken[r.map_or(2, |t| t as usize)] += 1;
        let mid = DVec2::new(0.5 * 3f64.sqrt(), 0.0);
        for press in [-1e-4, 1e-5, 1e-4, 3e-4, 1e-3] {
            for slide in [0.0, -1e-3, 5e-4] {
                for (pivot, turn) in [(mid, 0.0), (mid, 1e-3), (mid, -4e-3), (DVec2::ZERO, 2e-3)] {
                    let m = moved(&vj, pivot, turn, DVec2::new(-press, slide));
                    count(check(&s, &vi, &m, tol, 1.0));
                }
            }
        }
        assert!(
            taken[1] >= 40,
            "the bed decides most small presses: {taken:?}"
        );
        assert!(
            taken[2] >= 1,
            "and defers the wedges beyond its bound: {taken:?}"
        );

        let cfg = crate::config::Config {
            radius: 5.0,
            ..Default::default()
        };
        let lattice = crate::loading::body(&cfg);
        let bodies = crate::bodies::Bodies::from_lattice(&lattice, &cfg);
        let beams = crate::beam::Beams::from_lattice(&lattice, &cfg);
        let world = |k: usize| -> Vec<DVec2> {
            bodies.verts[bodies.start[k]..bodies.start[k + 1]]
                .iter()
                .map(|v| *v + bodies.x0[k])
                .collect()
        };
        let (mut found, mut state) = (0, 7u64);
        let mut taken = [0usize; 3];
        for b in 0..beams.len() {
            let (i, j) = (beams.i[b] as usize, beams.j[b] as usize);
            let (vi, vj) = (world(i), world(j));
            let Some(s) = SharedSide::find(&vi, &vj, beams.side[b], 1e-9) else {
                continue;
            };
            found += 1;
            let (l, lever) = (
                beams.width[b],
                bodies.radius_bound[i].max(bodies.radius_bound[j]),
            );
            let e = (beams.side[b][1] - beams.side[b][0]) / l;
            let n = beams.e0[b];
            for _ in 0..20 {
                let mut u = || 2.0 * uniform(&mut state) - 1.0;
                let press = 2e-3 * l * u();
                let slide = 2e-3 * l * u();
                let turn = 3e-3 * u();
                let pivot = beams.side[b][0] + e * (l * (0.5 + u()));
                let m = moved(&vj, pivot, turn, -n * press + e * slide);
                let r = check(&s, &vi, &m, tol, lever);
                taken[r.map_or(2, |t| t as usize)] += 1;
            }
        }
        assert!(
            found * 100 >= 95 * beams.len(),
            "{found} of {} sides found",
            beams.len()
        );
        assert!(
            taken[1] * 3 >= taken[1] + taken[2],
            "bed decides most pressed pairs: {taken:?}"
        );
    }
}
