//! The force pass of one step (MODEL §1.5–§1.7): every domain computes its
//! beams' forces and moments and its candidate pairs' contact forces at the
//! predicted state, each into its own slot, then sums the slots of each of
//! its polygons in a fixed order — the same sums for any number of domains.

use super::domain::Domain;
use super::slots::{BeamSlot, PairSlot};
use crate::beam::{Beams, rule_terms};
use crate::bed::{Bed, SharedSide};
use crate::bodies::Bodies;
use crate::config::{BondedContact, Config, Integrator};
use crate::contact::{Body, ContactLaw};
use crate::loading::Boundary;
use glam::DVec2;

/// Screening threshold of the breaking test. The rule value
/// (ε/ε_max)² + max|θ|/θ_max is computed at the predicted state in the force
/// pass; only beams above this are tested exactly at the corrected state. The
/// corrector moves a polygon by c0 Δt²/2 Δa per step, orders of magnitude
/// less than the strain (0.5 ε_max ≈ 0.015 l_0) or angle (0.5°) needed to cross
/// the margin, so the test is exactly the rule applied to every beam.
pub(super) const SCREEN: f64 = 0.5;

/// What every domain reads in the force pass: the predicted state (centres,
/// angles, rates, world vertices) and the topology.
pub(super) struct ForceInputs<'a> {
    pub(super) cfg: &'a Config,
    pub(super) law: &'a ContactLaw,
    pub(super) bodies: &'a Bodies,
    pub(super) beams: &'a Beams,
    pub(super) pos: &'a [DVec2],
    pub(super) phi: &'a [f64],
    /// Predicted r1: v_x, v_y, ω of every polygon.
    pub(super) rate: &'a [f64],
    pub(super) world: &'a [DVec2],
    pub(super) pairs: &'a [(u32, u32)],
    /// The intact beam joining each pair, or [`super::NO_BEAM`].
    pub(super) pair_beam: &'a [u32],
    /// Under `bonded_overlap = "bed"`, each beam's shared side; empty
    /// otherwise.
    pub(super) bonded_sides: &'a [Option<SharedSide>],
    pub(super) boundary: &'a Boundary,
    /// The time of the predicted state (s): where moving walls stand.
    pub(super) time: f64,
}

impl ForceInputs<'_> {
    /// Beam forces and moments of the domain's beams, one slot each; the
    /// beams it owns that are near breaking.
    #[inline(never)] // a stage of the step: keep it visible in profiles
    pub(super) fn beam_forces(&self, d: &mut Domain) {
        let (beams, pos, phi) = (self.beams, self.pos, self.phi);
        d.near_breaking.clear();
        for (slot, &b) in d.beam_slots.iter_mut().zip(&d.beams) {
            let b = b as usize;
            if !beams.intact[b] {
                *slot = BeamSlot::default();
                continue;
            }
            let (i, j) = (beams.i[b] as usize, beams.j[b] as usize);
            let k = beams.kinematics(b, pos[i], pos[j], phi[i], phi[j]);
            let resp = beams.response(b, &k);
            let (stretch, bend) = rule_terms(&k, self.cfg);
            let near_breaking = stretch + bend > SCREEN;
            *slot = BeamSlot {
                force_i: resp.force_on_i(k.axis),
                moments: [resp.moment_i, resp.moment_j],
            };
            if near_breaking && (d.lo..d.hi).contains(&i) {
                d.near_breaking.push(b as u32);
            }
        }
    }

    /// Contact forces of the domain's candidate pairs, one slot each.
    #[inline(never)] // a stage of the step: keep it visible in profiles
    pub(super) fn contact_forces(&self, d: &mut Domain) {
        let (b, world, pos, law, r1) = (self.bodies, self.world, self.pos, self.law, self.rate);
        let no_bonded_friction = self.cfg.bonded_contact == BondedContact::NoFriction;
        let (scratch, owned_from) = (&mut d.scratch, d.owned_from);
        d.owned_power.clear();
        d.owned_parts.clear();
        d.touching.clear();
        let book_parts = self.cfg.integrator == Integrator::Verlet;
        let bed_tolerance = self.cfg.bonded_overlap_tolerance;
        for (n, (slot, &p)) in d.pair_slots.iter_mut().zip(&d.pairs).enumerate() {
            let p = p as usize;
            let (i, j) = self.pairs[p];
            let (i, j) = (i as usize, j as usize);
            // The slot keeps its separating-edge hint. Only slots in
            // contact are read (gather): listing them is enough.
            let mut hint = slot.hint;
            let reach = b.radius_bound[i] + b.radius_bound[j];
            if pos[i].distance_squared(pos[j]) >= reach * reach {
                continue;
            }
            let verts = |k: usize| &world[b.start[k]..b.start[k + 1]];
            let (vi, vj) = (verts(i), verts(j));
            let beam = self.pair_beam[p];
            // A pair joined by an intact beam whose side is known: the bed
            // decides it while within its bound (a pair's side is found for
            // the beam's order of ends; the overlap does not depend on it).
            let side = self
                .bonded_sides
                .get(beam as usize)
                .and_then(|s| s.as_ref());
            let bed = side.map(|s| {
                let (bi, bj) = if self.beams.i[beam as usize] as usize == i {
                    (vi, vj)
                } else {
                    (vj, vi)
                };
                s.overlap(bi, bj, law.touch_tolerance, law.min_area, bed_tolerance)
            });
            if n >= owned_from {
                match bed {
                    Some(Bed::Beyond) => d.bed_counts.clip += 1,
                    Some(Bed::Decided(_)) => d.bed_counts.bed += 1,
                    None => {}
                }
            }
            let ov = match bed {
                Some(Bed::Decided(ov)) => ov,
                _ => {
                    let ov = law.overlap(scratch, vi, vj, &mut hint);
                    slot.hint = hint;
                    ov
                }
            };
            let Some(ov) = ov else {
                continue;
            };
            let body = |k: usize, verts| {
                let q = &r1[3 * k..3 * k + 3];
                Body {
                    verts,
                    x: pos[k],
                    v: DVec2::new(q[0], q[1]),
                    omega: q[2],
                    mass: b.mass[k],
                    radius_eq: b.radius_eq[k],
                }
            };
            let friction = !(no_bonded_friction && beam != super::NO_BEAM);
            if let Some(f) = law.force_of(ov, &body(i, vi), &body(j, vj), friction) {
                *slot = PairSlot {
                    force_on_j: f.force_on_j,
                    torques: [f.torque_i, f.torque_j],
                    hint,
                };
                d.touching.push(n as u32);
                if n >= owned_from {
                    // Verlet books the power later, at the step's end
                    // velocities, from the parts; Gear takes it now.
                    if book_parts {
                        d.owned_parts.push((i as u32, j as u32, f.parts));
                    } else {
                        d.owned_power.push(f.power);
                    }
                }
            }
        }
    }

    /// Sum each of the domain's polygons' beam slots (by beam id), then its
    /// pair slots (by list position) into its `force`, in that fixed order.
    ///
    /// The beams are gathered per polygon. The pairs are added by one pass
    /// over the domain's pairs in contact (`touching`, in list order): each
    /// polygon still receives its pairs in ascending position, after its
    /// beams, so the sums are those a per-polygon gather of every pair slot
    /// would give. Skipping the rest is exact: a pair without contact exerts
    /// ±0, and a running sum that starts at +0 is never −0 (x + ±0 = x for
    /// x ≠ −0). So such slots are not cleared, only left out of `touching`.
    /// A fifth or fewer of the listed pairs touch (1 in 8 early in the paper
    /// run), so this reads that share of the pair slots, and no other.
    #[inline(never)] // a stage of the step: keep it visible in profiles
    pub(super) fn gather_forces(&self, d: &mut Domain) {
        let (lo, bs) = (d.lo, &d.beam_slots);
        for (n, f) in d.force.chunks_exact_mut(3).enumerate() {
            let (mut fx, mut fy, mut t) = (0.0, 0.0, 0.0);
            // Branch-free: the end picks the moment by index and the
            // force's sign; x + (−1)·y is exactly x − y, so this is
            // the same sum as with a branch per end.
            for (b, end) in d.beam_adj.of(lo + n) {
                let s = &bs[b];
                let sign = 1.0 - 2.0 * end as u8 as f64;
                (fx, fy, t) = (
                    fx + sign * s.force_i.x,
                    fy + sign * s.force_i.y,
                    t - s.moments[end as usize],
                );
            }
            f[0] = fx;
            f[1] = fy;
            f[2] = t;
        }
        let (force, hi) = (&mut d.force, d.hi);
        for &n in &d.touching {
            let (s, p) = (&d.pair_slots[n as usize], d.pairs[n as usize]);
            let (i, j) = self.pairs[p as usize];
            let (i, j) = (i as usize, j as usize);
            if (lo..hi).contains(&i) {
                let i = 3 * (i - lo);
                force[i] -= s.force_on_j.x;
                force[i + 1] -= s.force_on_j.y;
                force[i + 2] += s.torques[0];
            }
            if (lo..hi).contains(&j) {
                let j = 3 * (j - lo);
                force[j] += s.force_on_j.x;
                force[j + 1] += s.force_on_j.y;
                force[j + 2] += s.torques[1];
            }
        }
    }
}

impl ForceInputs<'_> {
    /// The loading's boundary force on each of the domain's polygons, added
    /// after its beams and pairs (so in the same order for any number of
    /// domains), wall by wall; the contacts kept in polygon order for the
    /// power and the walls' force.
    #[inline(never)] // a stage of the step: keep it visible in profiles
    pub(super) fn boundary_forces(&self, d: &mut Domain) {
        d.boundary.clear();
        d.boundary_polygons.clear();
        let walls = self.boundary.walls();
        if walls.is_empty() {
            return;
        }
        let (b, pos, r1) = (self.bodies, self.pos, self.rate);
        // Where each wall stands at the predicted state (at most two).
        let lines = [0, 1].map(|w| walls.get(w).map_or(0.0, |p| p.line_at(self.time)));
        for k in d.lo..d.hi {
            for (w, wall) in walls.iter().enumerate() {
                let line = lines[w];
                if wall.facing * (pos[k].x - line) + b.radius_bound[k] <= 0.0 {
                    continue;
                }
                let q = &r1[3 * k..3 * k + 3];
                let body = Body {
                    verts: &self.world[b.start[k]..b.start[k + 1]],
                    x: pos[k],
                    v: DVec2::new(q[0], q[1]),
                    omega: q[2],
                    mass: b.mass[k],
                    radius_eq: b.radius_eq[k],
                };
                if let Some(mut c) = wall.contact(self.law, &body, line) {
                    c.wall = w as u8;
                    let f = &mut d.force[3 * (k - d.lo)..3 * (k - d.lo) + 3];
                    f[0] += c.force.x;
                    f[1] += c.force.y;
                    f[2] += c.torque;
                    d.boundary.push(c);
                    d.boundary_polygons.push(k as u32);
                }
            }
        }
    }
}
