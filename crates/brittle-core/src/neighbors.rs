//! O(N) broad phase (MODEL §1.7): a uniform cell list (counting sort into
//! arrays) builds a Verlet list of polygon pairs whose bounding circles come
//! within a skin of each other. The list is rebuilt only when some polygon has
//! moved more than half the skin since the last build, and is always in the
//! same order (ascending i, then ascending j), so results never depend on it.

use glam::DVec2;

/// Verlet list of candidate contact pairs.
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// Candidate pairs (i < j), sorted.
    pub pairs: Vec<(u32, u32)>,
    /// Positions at the last build (cm).
    anchor: Vec<DVec2>,
    /// Skin (cm).
    skin: f64,
    /// Number of builds so far.
    pub builds: u64,
    // Scratch of the cell list, kept to avoid allocation.
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    cell_of: Vec<u32>,
}

impl NeighborList {
    /// A list with skin `skin` (cm); build it with [`NeighborList::update`].
    pub fn new(skin: f64) -> Self {
        NeighborList {
            skin,
            ..Default::default()
        }
    }

    /// Positions at the last build (cm), empty before the first.
    pub fn anchor(&self) -> &[DVec2] {
        &self.anchor
    }

    /// The list as it was after `builds` builds, the last at `anchor` with
    /// `pairs`: what [`NeighborList::update`] then does is the same as it
    /// would have been (a restart, [`crate::sim::Simulation::resume`]).
    pub fn restore(&mut self, anchor: Vec<DVec2>, pairs: Vec<(u32, u32)>, builds: u64) {
        self.anchor = anchor;
        self.pairs = pairs;
        self.builds = builds;
    }

    /// Rebuild if any polygon moved more than skin/2 since the last build (or it
    /// was never built). Returns whether it rebuilt.
    #[inline(never)]
    pub fn update(&mut self, pos: &[DVec2], radius: &[f64]) -> bool {
        let half = 0.5 * self.skin;
        let stale = self.anchor.len() != pos.len()
            || pos
                .iter()
                .zip(&self.anchor)
                .any(|(p, a)| p.distance_squared(*a) > half * half);
        if stale {
            self.build(pos, radius);
        }
        stale
    }

    fn build(&mut self, pos: &[DVec2], radius: &[f64]) {
        self.builds += 1;
        self.anchor.clear();
        self.anchor.extend_from_slice(pos);
        self.pairs.clear();
        let n = pos.len();
        if n < 2 {
            return;
        }
        let rmax = radius.iter().copied().fold(0.0, f64::max);
        let reach = 2.0 * rmax + self.skin;
        let (mut lo, mut hi) = (pos[0], pos[0]);
        for p in pos {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        // Cell side ≥ reach, so all candidates lie in the 3×3 block. Cap the grid
        // at ~4 cells per polygon when fragments have flown far apart.
        let extent = hi - lo;
        let mut side = reach;
        let max_cells = (4 * n).max(16) as f64;
        if (extent.x / side + 1.0) * (extent.y / side + 1.0) > max_cells {
            side = ((extent.x + side) * (extent.y + side) / max_cells)
                .sqrt()
                .max(reach);
        }
        let nx = (extent.x / side) as usize + 1;
        let ny = (extent.y / side) as usize + 1;
        let cell_xy = |p: DVec2| {
            let cx = (((p.x - lo.x) / side) as usize).min(nx - 1);
            let cy = (((p.y - lo.y) / side) as usize).min(ny - 1);
            (cx, cy)
        };
        // Counting sort of polygons into cells.
        self.cell_start.clear();
        self.cell_start.resize(nx * ny + 1, 0);
        self.cell_of.clear();
        for p in pos {
            let (cx, cy) = cell_xy(*p);
            let c = (cy * nx + cx) as u32;
            self.cell_of.push(c);
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..nx * ny {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_items.clear();
        self.cell_items.resize(n, 0);
        let mut fill = self.cell_start.clone();
        for (k, &c) in self.cell_of.iter().enumerate() {
            self.cell_items[fill[c as usize] as usize] = k as u32;
            fill[c as usize] += 1;
        }
        // Items within a cell are in ascending order (stable counting sort).
        for i in 0..n {
            let (cx, cy) = cell_xy(pos[i]);
            let first = self.pairs.len();
            for gy in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                for gx in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                    let c = gy * nx + gx;
                    for &j in &self.cell_items
                        [self.cell_start[c] as usize..self.cell_start[c + 1] as usize]
                    {
                        let j = j as usize;
                        if j <= i {
                            continue;
                        }
                        let r = radius[i] + radius[j] + self.skin;
                        if pos[i].distance_squared(pos[j]) < r * r {
                            self.pairs.push((i as u32, j as u32));
                        }
                    }
                }
            }
            self.pairs[first..].sort_unstable();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Purpose, Stream};

    #[test]
    fn matches_brute_force() {
        let mut rng = Stream::new(3, Purpose::DiscOffset);
        let n = 500;
        let pos: Vec<DVec2> = (0..n)
            .map(|_| DVec2::new(rng.uniform() * 30.0, rng.uniform() * 20.0))
            .collect();
        let rad: Vec<f64> = (0..n).map(|_| 0.3 + 0.5 * rng.uniform()).collect();
        let mut nl = NeighborList::new(0.1);
        nl.update(&pos, &rad);
        let mut brute = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                let r = rad[i] + rad[j] + 0.1;
                if pos[i].distance_squared(pos[j]) < r * r {
                    brute.push((i as u32, j as u32));
                }
            }
        }
        assert_eq!(nl.pairs, brute);
        // A far-flung polygon forces a coarse grid but the same answer.
        let mut pos2 = pos.clone();
        pos2[7] = DVec2::new(1e5, -3e4);
        nl.update(&pos2, &rad);
        let brute2: Vec<_> = brute
            .iter()
            .copied()
            .filter(|&(i, j)| i != 7 && j != 7)
            .collect();
        assert_eq!(nl.pairs, brute2);
    }

    #[test]
    fn rebuilds_only_past_half_skin() {
        let pos = vec![DVec2::ZERO, DVec2::new(1.0, 0.0)];
        let rad = vec![0.5, 0.5];
        let mut nl = NeighborList::new(0.2);
        assert!(nl.update(&pos, &rad));
        assert!(!nl.update(&[DVec2::new(0.09, 0.0), pos[1]], &rad));
        assert!(nl.update(&[DVec2::new(0.11, 0.0), pos[1]], &rad));
    }
}
