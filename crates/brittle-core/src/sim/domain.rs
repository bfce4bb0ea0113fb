//! How the step's work is shared among threads: a domain decomposition.
//!
//! Each thread owns a contiguous range of polygons (a [`Domain`]) and computes
//! every beam and candidate pair that touches it, those across the boundary
//! on both sides. It writes the results into its own slots, sums its own
//! polygons' forces from them and corrects its own polygons: the force data
//! never leaves the core that made it, and a step is two parallel regions
//! (predict and world vertices, on ranges of their own with the same number
//! of vertices each; forces, gather, correct and the break test of the beams
//! inside the range, on the domains).
//!
//! Results are bit-identical for any number of domains: a slot is a pure
//! function of the predicted state, whichever domain computes it; each
//! polygon sums its beams (ascending beam id) and then its pairs (ascending
//! list position) exactly as one domain would; and what is summed over all
//! pairs or beams (the contact power, the beams near breaking) is taken from
//! the domain that owns each (its first polygon in the range), in global order.
//! So the bounds may move at any step, by any rule: they start from an
//! estimate of the work and then follow each domain's measured time
//! (`Simulation::balance_by_time`), which is the one thing here that depends
//! on the machine.

use super::slots::{BeamSlot, PairSlot};
use super::{BreakEvent, Simulation};
use crate::contact::{ContactPower, PowerParts};
use crate::geometry::OverlapScratch;
use crate::loading::plate::PlateContact;
use rayon::prelude::*;

/// One thread's share of the step: polygons `lo..hi`, and every beam and
/// candidate pair with an end among them.
#[derive(Clone)]
pub(super) struct Domain {
    /// First polygon.
    pub lo: usize,
    /// One past the last polygon.
    pub hi: usize,
    /// Beams with an end in the range, global ids ascending.
    pub beams: Vec<u32>,
    /// Their results, by position in `beams`.
    pub beam_slots: Vec<BeamSlot>,
    /// For each polygon of the range (row `k − lo`), its beams as positions
    /// in `beams`, ascending.
    pub beam_adj: Adjacency,
    /// Candidate pairs with a polygon in the range, neighbour-list positions
    /// ascending. Those it owns (first polygon in the range) are a suffix:
    /// the list is sorted by first polygon.
    pub pairs: Vec<u32>,
    /// Where the owned pairs start in `pairs`.
    pub owned_from: usize,
    /// Their results, by position in `pairs`; only those listed in
    /// `touching` are of this step.
    pub pair_slots: Vec<PairSlot>,
    /// Positions in `pairs` of the pairs in contact this step, ascending
    /// (written by the contact pass, read by the gather).
    pub touching: Vec<u32>,
    /// Clipping buffers.
    pub scratch: OverlapScratch,
    /// Forces and torques on the range's polygons (x, y, φ per polygon).
    pub force: Vec<f64>,
    /// Beams it owns (first end in the range) near breaking, ascending.
    pub near_breaking: Vec<u32>,
    /// Those of them that break in this step (both ends in the range), ascending.
    pub breaks: Vec<BreakEvent>,
    /// Those of them whose second end is in another domain: tested once
    /// every domain is corrected.
    pub across: Vec<u32>,
    /// Contact power of the pairs it owns that are in contact, in list order
    /// (Gear; empty under Verlet).
    pub owned_power: Vec<ContactPower>,
    /// Under velocity Verlet (empty under Gear), the same contacts' pairs and
    /// force parts, in the same order: their power is booked at the step's
    /// end velocities.
    pub owned_parts: Vec<(u32, u32, PowerParts)>,
    /// Its polygons' contacts with the loading's boundary (the plate), in
    /// polygon order.
    pub boundary: Vec<PlateContact>,
    /// The polygon of each of those contacts.
    pub boundary_polygons: Vec<u32>,
    /// Time spent on its force pass since the bounds last moved (s): for
    /// balancing only, never in a result.
    pub busy: f64,
    /// Its force pass's stages in this step (s), taken by the step's end.
    pub stage_seconds: super::StageSeconds,
    /// The bonded pairs it owns that the bed decided or clipped in this
    /// step, taken by the step's end.
    pub bed_counts: crate::bed::BedCounts,
}

impl Domain {
    /// Polygons `lo..hi` and their beams, given as `(i, j)` by id; no pairs yet.
    pub fn new(lo: usize, hi: usize, beams: &[(u32, u32)]) -> Domain {
        let inside = |k: u32| (lo..hi).contains(&(k as usize));
        let ids: Vec<u32> = (0..beams.len() as u32)
            .filter(|&b| {
                let (i, j) = beams[b as usize];
                inside(i) || inside(j)
            })
            .collect();
        let beam_adj = Adjacency::build(lo, hi, ids.iter().map(|&b| beams[b as usize]));
        Domain {
            lo,
            hi,
            beam_slots: vec![BeamSlot::default(); ids.len()],
            beams: ids,
            beam_adj,
            pairs: Vec::new(),
            owned_from: 0,
            pair_slots: Vec::new(),
            touching: Vec::new(),
            scratch: OverlapScratch::default(),
            force: vec![0.0; 3 * (hi - lo)],
            near_breaking: Vec::new(),
            breaks: Vec::new(),
            across: Vec::new(),
            owned_power: Vec::new(),
            owned_parts: Vec::new(),
            boundary: Vec::new(),
            boundary_polygons: Vec::new(),
            busy: 0.0,
            stage_seconds: super::StageSeconds::default(),
            bed_counts: Default::default(),
        }
    }

    /// Take the candidate pairs of a rebuilt neighbour list. Slots keep the
    /// separating-edge hints they had (which only save time, whatever pair
    /// they now belong to).
    pub fn set_pairs(&mut self, pairs: &[(u32, u32)]) {
        let (lo, hi) = (self.lo as u32, self.hi as u32);
        self.pairs.clear();
        self.owned_from = 0;
        for (p, &(i, j)) in pairs.iter().enumerate() {
            if (lo..hi).contains(&i) || (lo..hi).contains(&j) {
                if i < lo {
                    self.owned_from += 1;
                }
                self.pairs.push(p as u32);
            }
        }
        self.pair_slots
            .resize(self.pairs.len(), PairSlot::default());
    }
}

/// Split polygons `0..weights.len()` into `parts` contiguous, non-empty
/// ranges of about equal total weight (fewer if there are fewer polygons).
/// Returns the bounds: `0`, the cuts, `weights.len()`.
pub(super) fn balanced_bounds(weights: &[f64], parts: usize) -> Vec<usize> {
    let n = weights.len();
    let parts = parts.clamp(1, n.max(1));
    let total: f64 = weights.iter().sum();
    let mut bounds = vec![0];
    let mut acc = 0.0;
    for (k, w) in weights.iter().enumerate() {
        let next = bounds.len();
        // Cut before polygon k once the weight so far reaches the next share,
        // or when only one polygon is left for each part still to come.
        let due = acc >= total * next as f64 / parts as f64 || n - k == parts - next;
        if next < parts && due && k > bounds[next - 1] {
            bounds.push(k);
        }
        acc += w;
    }
    bounds.push(n);
    debug_assert_eq!(bounds.len(), parts + 1);
    bounds
}

/// Run `f` on each item of `work`: on the current pool's threads when
/// `parallel` (one task per item), else in order on this thread. Each item
/// holds its own mutable data, so both give the same bits.
pub(super) fn for_each_work<W: Send>(
    parallel: bool,
    work: impl Iterator<Item = W>,
    f: impl Fn(W) + Sync + Send,
) {
    if parallel {
        work.collect::<Vec<W>>().into_par_iter().for_each(f);
    } else {
        work.for_each(f);
    }
}

/// For every polygon of a range, the ids of the links (beams or pairs) it
/// takes part in, ascending, with whether it is their second end: compressed
/// rows.
#[derive(Clone, Debug, Default)]
pub(super) struct Adjacency {
    /// First polygon of the rows.
    lo: usize,
    start: Vec<u32>,
    /// `id << 1 | is_j`.
    items: Vec<u32>,
}

impl Adjacency {
    /// Rows for polygons `lo..hi` from links given as (i, j) in id order; an
    /// end outside the range has no row.
    pub fn build(lo: usize, hi: usize, links: impl Iterator<Item = (u32, u32)> + Clone) -> Self {
        let n = hi - lo;
        let row = |k: u32| (k as usize).checked_sub(lo).filter(|&r| r < n);
        let mut start = vec![0u32; n + 1];
        for (i, j) in links.clone() {
            for r in [row(i), row(j)].into_iter().flatten() {
                start[r + 1] += 1;
            }
        }
        for r in 0..n {
            start[r + 1] += start[r];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; start[n] as usize];
        for (id, (i, j)) in links.enumerate() {
            for (end, is_j) in [(i, 0), (j, 1)] {
                if let Some(r) = row(end) {
                    items[fill[r] as usize] = (id as u32) << 1 | is_j;
                    fill[r] += 1;
                }
            }
        }
        Adjacency { lo, start, items }
    }

    /// Links of polygon `k` (in the range): (id, is_j).
    #[inline]
    pub fn of(&self, k: usize) -> impl Iterator<Item = (usize, bool)> + '_ {
        let r = k - self.lo;
        self.items[self.start[r] as usize..self.start[r + 1] as usize]
            .iter()
            .map(|&v| ((v >> 1) as usize, v & 1 == 1))
    }
}

/// Where the domain bounds lie, and when they move.
impl Simulation {
    /// Move the domain bounds so that each domain's force pass takes about
    /// the same time: each polygon's work estimate (see [`Self::work_estimate`])
    /// is scaled by its domain's measured time per unit of estimate. Only the
    /// split moves, never a result; the split then depends on the machine's
    /// timing, the bits do not.
    pub(super) fn balance_by_time(&mut self) {
        let (fast, slow) = self
            .domains
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), d| {
                (a.min(d.busy), b.max(d.busy))
            });
        if slow <= BALANCE_TOLERANCE * fast {
            for d in &mut self.domains {
                d.busy = 0.0;
            }
            return;
        }
        let weight = self.work_estimate();
        let mut scaled = weight.clone();
        for d in &self.domains {
            let estimate: f64 = weight[d.lo..d.hi].iter().sum();
            let per_unit = d.busy / estimate.max(1.0);
            scaled[d.lo..d.hi].iter_mut().for_each(|w| *w *= per_unit);
        }
        if scaled.iter().all(|&w| w > 0.0) {
            self.move_bounds(&scaled);
        }
        for d in &mut self.domains {
            d.busy = 0.0;
        }
    }

    /// Per polygon, an estimate of its share of the force pass: 1 + its
    /// intact beams + its candidate pairs.
    pub(super) fn work_estimate(&self) -> Vec<f64> {
        let mut weight = vec![1.0; self.bodies.len()];
        for (b, &intact) in self.beams.intact.iter().enumerate() {
            if intact {
                weight[self.beams.i[b] as usize] += 1.0;
                weight[self.beams.j[b] as usize] += 1.0;
            }
        }
        for &(i, j) in &self.neighbors.pairs {
            weight[i as usize] += 1.0;
            weight[j as usize] += 1.0;
        }
        weight
    }

    /// One domain per thread, with bounds that split `weight` evenly; the
    /// present ones are kept if they already do.
    pub(super) fn move_bounds(&mut self, weight: &[f64]) {
        let bounds = balanced_bounds(weight, self.threads);
        let same = self.domains.len() + 1 == bounds.len()
            && self
                .domains
                .iter()
                .zip(bounds.windows(2))
                .all(|(d, w)| d.lo == w[0] && d.hi == w[1]);
        if !same {
            self.set_domains(&bounds);
        }
    }

    /// Give each domain the pairs of the rebuilt neighbour list that touch
    /// it; with several, first move the bounds so that each domain has about
    /// the same number of beams and pairs to compute.
    pub(super) fn share_pairs(&mut self) {
        for d in &mut self.domains {
            d.set_pairs(&self.neighbors.pairs);
        }
        if self.domains.len() > 1 && self.neighbors.builds == 1 {
            // No timing yet: balance by the estimate.
            self.move_bounds(&self.work_estimate());
        }
    }

    /// Domains with these bounds (see [`balanced_bounds`]), with the pairs
    /// of the present neighbour list.
    pub(super) fn set_domains(&mut self, bounds: &[usize]) {
        let links: Vec<(u32, u32)> = (0..self.beams.len())
            .map(|b| (self.beams.i[b], self.beams.j[b]))
            .collect();
        self.domains = bounds
            .windows(2)
            .map(|w| Domain::new(w[0], w[1], &links))
            .collect();
        for d in &mut self.domains {
            d.set_pairs(&self.neighbors.pairs);
        }
    }
}

/// The bounds move only if the slowest domain took longer than this times
/// the fastest since the last move.
const BALANCE_TOLERANCE: f64 = 1.03;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_split_the_weight_evenly_and_cover_every_polygon() {
        assert_eq!(balanced_bounds(&[1.0; 10], 1), vec![0, 10]);
        assert_eq!(balanced_bounds(&[1.0; 10], 2), vec![0, 5, 10]);
        // Heavy tail: the cut moves towards it.
        let w = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 10.0, 10.0];
        assert_eq!(balanced_bounds(&w, 2), vec![0, 7, 8]);
        // More parts than polygons: one polygon each.
        assert_eq!(balanced_bounds(&[1.0; 2], 3), vec![0, 1, 2]);
        assert_eq!(balanced_bounds(&[], 2), vec![0, 0]);
        // All weight at one end: still one polygon per part.
        assert_eq!(balanced_bounds(&[5.0, 0.0, 0.0], 3), vec![0, 1, 2, 3]);
        assert_eq!(balanced_bounds(&[0.0, 0.0, 0.0, 5.0], 2), vec![0, 3, 4]);
    }

    #[test]
    fn domains_take_what_touches_them_and_own_what_starts_in_them() {
        let beams = [(0, 1), (1, 2), (2, 3), (0, 3)];
        let d = Domain::new(2, 4, &beams);
        assert_eq!(d.beams, vec![1, 2, 3]);
        // Polygon 3: beam 2 (second end), then beam 3 (second end), as positions.
        assert_eq!(
            d.beam_adj.of(3).collect::<Vec<_>>(),
            vec![(1, true), (2, true)]
        );
        assert_eq!(
            d.beam_adj.of(2).collect::<Vec<_>>(),
            vec![(0, true), (1, false)]
        );
        let mut d = d;
        d.set_pairs(&[(0, 2), (0, 5), (1, 3), (2, 3), (3, 4), (4, 5)]);
        assert_eq!(d.pairs, vec![0, 2, 3, 4]);
        assert_eq!(d.owned_from, 2);
        assert_eq!(d.pair_slots.len(), 4);
    }

    #[test]
    fn adjacency_of_the_whole_range_lists_every_link_at_both_ends() {
        let links = [(0u32, 1u32), (1, 2), (0, 2)];
        let a = Adjacency::build(0, 3, links.iter().copied());
        assert_eq!(a.of(0).collect::<Vec<_>>(), vec![(0, false), (2, false)]);
        assert_eq!(a.of(1).collect::<Vec<_>>(), vec![(0, true), (1, false)]);
        assert_eq!(a.of(2).collect::<Vec<_>>(), vec![(1, true), (2, true)]);
    }
}
