//! Macroscopic crack paths (issue 21): the broken Voronoi sides of a run
//! joined into chains, as a physicist draws cracks, and each chain
//! classified by its overall direction.
//!
//! A macroscopic crack is a zig-zag of sides in every orientation, so the
//! per-side classes of [`super::classify`] look isotropic at every energy.
//! Here:
//!
//! 1. The graph: its nodes are the Voronoi vertices (the sides' endpoints at
//!    t = 0, merged within [`VERTEX_TOLERANCE`]), its edges the broken sides.
//! 2. The **comminution zone**: the broken sides whose midpoint lies within
//!    `zone_radius` of the impact point, counted apart (crushed material,
//!    not cracks).
//! 3. **Segments**: the rest split into maximal paths between junctions
//!    (degree ≥ 3) and tips (degree 1); a closed ring of degree-2 vertices
//!    is one segment.
//! 4. **Chains**: at each junction, the branches are paired, straightest
//!    first: a chain goes on through the branch whose direction deviates
//!    least from its own, if by at most `max_turn_deg`. A branch's direction
//!    at the junction is that of the chord to its vertex `direction_length`
//!    along it (a single side's direction is the lattice's, not the
//!    crack's). Chains shorter than `min_length` (along the path) are
//!    dropped.
//! 5. **Class**: the angle ψ between the chain's chord (start to end; for a
//!    closed chain, start to its farthest vertex) and the line from the
//!    impact point to the chord's midpoint, radial within α of it,
//!    transverse within α of perpendicular, else oblique.
//!
//! A pure function of the sides' geometry and break times, so that it runs
//! on a run folder's files as well as on a simulation. Deterministic: ties
//! are broken by index, and the result does not depend on the sides' order
//! but through those ties.

use super::{CrackClass, classify};
use crate::beam::BreakMode;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Endpoints closer than this (cm) are one Voronoi vertex.
pub const VERTEX_TOLERANCE: f64 = 1e-6;

/// The classifier's parameters (lengths in cm, angles in degrees).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathOptions {
    /// Radius around the impact point of the comminution zone (cm).
    pub zone_radius: f64,
    /// Largest turn of a chain through a junction (degrees).
    pub max_turn_deg: f64,
    /// Shortest chain kept, along the path (cm).
    pub min_length: f64,
    /// Length of a branch over which its direction at a junction is taken (cm).
    pub direction_length: f64,
}

impl Default for PathOptions {
    fn default() -> Self {
        PathOptions {
            zone_radius: 3.0,
            max_turn_deg: 45.0,
            min_length: 2.0,
            direction_length: 1.5,
        }
    }
}

/// The Voronoi side of a broken beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrokenSide {
    /// One end at t = 0 (cm).
    pub a: DVec2,
    /// The other end at t = 0 (cm).
    pub b: DVec2,
    /// Time of the break (s).
    pub time: f64,
    /// Dominant term of the breaking rule.
    pub mode: BreakMode,
}

/// One macroscopic crack.
#[derive(Clone, Debug, PartialEq)]
pub struct CrackPath {
    /// Rank in order of first break (0-based).
    pub id: usize,
    /// Direction class of the chord.
    pub class: CrackClass,
    /// Length along the path: the sum of its sides (cm).
    pub length: f64,
    /// Its chord (cm).
    pub chord: f64,
    /// ψ, angle between chord and the line from the impact point (rad).
    pub angle: f64,
    /// First break (s).
    pub t_first: f64,
    /// Median break, the ⌈n/2⌉-th (s).
    pub t_median: f64,
    /// Last break (s).
    pub t_last: f64,
    /// Share of its breaks dominated by bending (1).
    pub bending_fraction: f64,
    /// Start of the path (cm).
    pub start: DVec2,
    /// End of the path (cm); for a closed path, its vertex farthest from
    /// the start (the chord's other end).
    pub end: DVec2,
    /// Its sides (indices into the input), in order along the path.
    pub sides: Vec<usize>,
    /// Its vertices in order along the path (cm): one more than its sides,
    /// the first `start`; a closed path ends where it began.
    pub vertices: Vec<DVec2>,
}

/// The classifier's result.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Paths {
    /// The chains kept, by id.
    pub paths: Vec<CrackPath>,
    /// The sides of the comminution zone (indices into the input).
    pub zone: Vec<usize>,
    /// The sides of chains shorter than `min_length`, and sides of no length.
    pub dropped: Vec<usize>,
}

/// What a broken side belongs to ([`Paths::parts`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SidePart {
    /// A kept crack path, by its id.
    Path(usize),
    /// The comminution zone around the impact point.
    Zone,
    /// A chain shorter than `min_length`, or a side of no length.
    Short,
}

impl SidePart {
    /// Its name in crack_sides.csv's `part` column.
    pub fn name(self) -> &'static str {
        match self {
            SidePart::Path(_) => "path",
            SidePart::Zone => "zone",
            SidePart::Short => "short",
        }
    }

    /// The path's id, if it is one.
    pub fn path(self) -> Option<usize> {
        match self {
            SidePart::Path(id) => Some(id),
            _ => None,
        }
    }
}

impl Paths {
    /// What each of the `n` broken sides of the input (in its order) belongs to.
    pub fn parts(&self, n: usize) -> Vec<SidePart> {
        let mut part = vec![SidePart::Short; n];
        self.zone.iter().for_each(|&k| part[k] = SidePart::Zone);
        for p in &self.paths {
            p.sides.iter().for_each(|&k| part[k] = SidePart::Path(p.id));
        }
        part
    }
}

/// Merge endpoints into vertices: each side's two vertex ids, and the
/// vertices' positions.
fn vertices(sides: &[BrokenSide]) -> (Vec<[usize; 2]>, Vec<DVec2>) {
    let mut grid: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    let mut pos: Vec<DVec2> = Vec::new();
    let mut id = |p: DVec2| -> usize {
        let key = (
            (p.x / VERTEX_TOLERANCE).round() as i64,
            (p.y / VERTEX_TOLERANCE).round() as i64,
        );
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(&v) = grid
                    .get(&(key.0 + dx, key.1 + dy))
                    .and_then(|vs| vs.iter().find(|&&v| pos[v].distance(p) <= VERTEX_TOLERANCE))
                {
                    return v;
                }
            }
        }
        grid.entry(key).or_default().push(pos.len());
        pos.push(p);
        pos.len() - 1
    };
    let ends = sides.iter().map(|s| [id(s.a), id(s.b)]).collect();
    (ends, pos)
}

/// A maximal path between vertices of degree ≠ 2: its sides in order and
/// its vertices (one more).
struct Segment {
    sides: Vec<usize>,
    verts: Vec<usize>,
}

/// Split the graph of the `kept` sides into segments.
fn segments(kept: &[usize], ends: &[[usize; 2]], n_verts: usize) -> Vec<Segment> {
    let mut inc: Vec<Vec<usize>> = vec![Vec::new(); n_verts];
    for &s in kept {
        inc[ends[s][0]].push(s);
        inc[ends[s][1]].push(s);
    }
    let other = |s: usize, v: usize| {
        if ends[s][0] == v {
            ends[s][1]
        } else {
            ends[s][0]
        }
    };
    let mut used = vec![false; ends.len()];
    let mut out = Vec::new();
    let walk = |start: usize, first: usize, used: &mut Vec<bool>| {
        let (mut v, mut s) = (start, first);
        let mut seg = Segment {
            sides: Vec::new(),
            verts: vec![start],
        };
        loop {
            used[s] = true;
            seg.sides.push(s);
            let w = other(s, v);
            seg.verts.push(w);
            if inc[w].len() != 2 {
                break;
            }
            let next = if inc[w][0] == s { inc[w][1] } else { inc[w][0] };
            if used[next] {
                break;
            }
            (v, s) = (w, next);
        }
        seg
    };
    for v in 0..n_verts {
        if inc[v].len() != 2 {
            for k in 0..inc[v].len() {
                let s = inc[v][k];
                if !used[s] {
                    out.push(walk(v, s, &mut used));
                }
            }
        }
    }
    // What is left are rings of degree-2 vertices.
    for &s in kept {
        if !used[s] {
            out.push(walk(ends[s][0], s, &mut used));
        }
    }
    out
}

/// Where each segment end continues: at a junction (a vertex of three or
/// more segment ends), the pairs of ends that turn least are linked, least
/// turn first, while the turn is at most `max_turn_deg`. `link[g][e]` is
/// the segment end that end `e` (0 first, 1 last) of segment `g` continues
/// into, if any.
fn junction_links(
    segs: &[Segment],
    pos: &[DVec2],
    opt: &PathOptions,
) -> Vec<[Option<(usize, usize)>; 2]> {
    // The segment ends at each vertex: (segment, 0 for its first vertex, 1 for its last).
    let mut at: BTreeMap<usize, Vec<(usize, usize)>> = BTreeMap::new();
    for (g, seg) in segs.iter().enumerate() {
        at.entry(seg.verts[0]).or_default().push((g, 0));
        at.entry(*seg.verts.last().expect("a segment has vertices"))
            .or_default()
            .push((g, 1));
    }
    // Direction of a segment leaving its end e: towards its vertex
    // `direction_length` along it (or its far end).
    let leaving = |g: usize, e: usize| -> DVec2 {
        let verts = &segs[g].verts;
        let step = |k: usize| {
            if e == 0 {
                verts[k]
            } else {
                verts[verts.len() - 1 - k]
            }
        };
        let origin = pos[step(0)];
        let mut along = 0.0;
        let mut tip = origin;
        for k in 1..verts.len() {
            along += pos[step(k)].distance(pos[step(k - 1)]);
            tip = pos[step(k)];
            if along >= opt.direction_length {
                break;
            }
        }
        (tip - origin).normalize_or_zero()
    };
    let max_turn = opt.max_turn_deg.to_radians();
    let mut link: Vec<[Option<(usize, usize)>; 2]> = vec![[None, None]; segs.len()];
    for list in at.values().filter(|l| l.len() >= 3) {
        let dirs: Vec<DVec2> = list.iter().map(|&(g, e)| leaving(g, e)).collect();
        let mut pairs = Vec::new();
        for i in 0..list.len() {
            for j in i + 1..list.len() {
                if list[i].0 != list[j].0 {
                    let turn = libm::acos((-dirs[i].dot(dirs[j])).clamp(-1.0, 1.0));
                    pairs.push((turn, i, j));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
        for (turn, i, j) in pairs {
            let ((gi, ei), (gj, ej)) = (list[i], list[j]);
            if turn <= max_turn && link[gi][ei].is_none() && link[gj][ej].is_none() {
                link[gi][ei] = Some((gj, ej));
                link[gj][ej] = Some((gi, ei));
            }
        }
    }
    link
}

/// The chains of linked segments, each its sides and its vertices in order:
/// first from each free segment end, then the rings of linked segments.
fn chains(segs: &[Segment], link: &[[Option<(usize, usize)>; 2]]) -> Vec<(Vec<usize>, Vec<usize>)> {
    let mut seen = vec![false; segs.len()];
    let mut chains: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
    let follow = |g0: usize, e0: usize, seen: &mut Vec<bool>| {
        let (mut sides_out, mut verts_out) = (Vec::new(), Vec::new());
        let (mut g, mut entry) = (g0, e0);
        loop {
            seen[g] = true;
            let seg = &segs[g];
            let (s_iter, v_iter): (Vec<usize>, Vec<usize>) = if entry == 0 {
                (seg.sides.clone(), seg.verts.clone())
            } else {
                (
                    seg.sides.iter().rev().copied().collect(),
                    seg.verts.iter().rev().copied().collect(),
                )
            };
            if verts_out.is_empty() {
                verts_out.push(v_iter[0]);
            }
            sides_out.extend(s_iter);
            verts_out.extend_from_slice(&v_iter[1..]);
            match link[g][1 - entry] {
                Some((next, next_entry)) if !seen[next] => (g, entry) = (next, next_entry),
                _ => break,
            }
        }
        (sides_out, verts_out)
    };
    for g in 0..segs.len() {
        if !seen[g] {
            if link[g][0].is_none() {
                chains.push(follow(g, 0, &mut seen));
            } else if link[g][1].is_none() {
                chains.push(follow(g, 1, &mut seen));
            }
        }
    }
    for g in 0..segs.len() {
        if !seen[g] {
            chains.push(follow(g, 0, &mut seen));
        }
    }
    chains
}

/// The crack path of one chain (its `chain_sides` and `chain_verts`, ids
/// into `sides` and `pos`), its id still 0: length, chord, class, times.
fn path_of_chain(
    sides: &[BrokenSide],
    pos: &[DVec2],
    (chain_sides, chain_verts): (Vec<usize>, Vec<usize>),
    length: f64,
    impact: DVec2,
    alpha: f64,
) -> CrackPath {
    let start = pos[chain_verts[0]];
    let last = *chain_verts.last().expect("a chain has vertices");
    let end = if last == chain_verts[0] {
        // A closed chain: its chord is its longest reach from the start.
        chain_verts
            .iter()
            .map(|&v| pos[v])
            .max_by(|p, q| p.distance(start).total_cmp(&q.distance(start)))
            .expect("a chain has vertices")
    } else {
        pos[last]
    };
    let (angle, class) = classify(start, end, impact, alpha);
    let mut times: Vec<f64> = chain_sides.iter().map(|&k| sides[k].time).collect();
    times.sort_by(f64::total_cmp);
    let bending = chain_sides
        .iter()
        .filter(|&&k| sides[k].mode == BreakMode::Bending)
        .count();
    CrackPath {
        id: 0,
        class,
        length,
        chord: start.distance(end),
        angle,
        t_first: times[0],
        t_median: times[times.len().div_ceil(2) - 1],
        t_last: times[times.len() - 1],
        bending_fraction: bending as f64 / chain_sides.len() as f64,
        start,
        end,
        vertices: chain_verts.iter().map(|&v| pos[v]).collect(),
        sides: chain_sides,
    }
}

/// The macroscopic cracks of the broken `sides`, for the impact point
/// `impact` (cm) and the class half-width `alpha` (rad).
pub fn crack_paths(sides: &[BrokenSide], impact: DVec2, alpha: f64, opt: &PathOptions) -> Paths {
    let (ends, pos) = vertices(sides);
    let mut result = Paths::default();
    let mut kept = Vec::new();
    for (k, s) in sides.iter().enumerate() {
        if ends[k][0] == ends[k][1] {
            result.dropped.push(k); // a side of no length joins nothing
            continue;
        }
        if (0.5 * (s.a + s.b)).distance(impact) <= opt.zone_radius {
            result.zone.push(k);
        } else {
            kept.push(k);
        }
    }
    let segs = segments(&kept, &ends, pos.len());
    let link = junction_links(&segs, &pos, opt);
    let mut paths: Vec<CrackPath> = Vec::new();
    for chain in chains(&segs, &link) {
        let length: f64 = chain
            .0
            .iter()
            .map(|&k| sides[k].a.distance(sides[k].b))
            .sum();
        if length < opt.min_length {
            result.dropped.extend(chain.0);
            continue;
        }
        paths.push(path_of_chain(sides, &pos, chain, length, impact, alpha));
    }
    paths.sort_by(|p, q| {
        p.t_first
            .total_cmp(&q.t_first)
            .then(p.start.x.total_cmp(&q.start.x))
            .then(p.start.y.total_cmp(&q.start.y))
            .then(p.sides.cmp(&q.sides))
    });
    for (id, p) in paths.iter_mut().enumerate() {
        p.id = id;
    }
    result.paths = paths;
    result.dropped.sort_unstable();
    result
}

/// Per class: how many chains, their total length (cm) and the median of
/// their median break times (s; `None` without chains).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassTotals {
    /// Chains of the class.
    pub count: usize,
    /// Their total length along the paths (cm).
    pub length: f64,
    /// The median of their `t_median` (s).
    pub median_time: Option<f64>,
}

/// [`ClassTotals`] of the chains of `class`.
pub fn totals(paths: &[CrackPath], class: CrackClass) -> ClassTotals {
    let mut times: Vec<f64> = paths
        .iter()
        .filter(|p| p.class == class)
        .map(|p| p.t_median)
        .collect();
    times.sort_by(f64::total_cmp);
    ClassTotals {
        count: times.len(),
        length: paths
            .iter()
            .filter(|p| p.class == class)
            .map(|p| p.length)
            // From +0: an empty float sum() is −0, which prints as "-0".
            .fold(0.0, |a, l| a + l),
        median_time: (!times.is_empty()).then(|| times[times.len().div_ceil(2) - 1]),
    }
}

/// The comminution zone of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ZoneTotals {
    /// Broken sides in it.
    pub n_sides: usize,
    /// Their total length (cm).
    pub length: f64,
    /// Mass of the single-polygon fragments whose polygon's centre lies
    /// in it at t = 0 (g).
    pub single_polygon_mass: f64,
}

/// The crack paths of a run, for `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathSummary {
    /// The classifier's parameters.
    #[serde(flatten)]
    pub options: PathOptions,
    /// α, the half-width of the radial and transverse classes (degrees).
    pub class_angle_deg: f64,
    /// Radial chains.
    pub radial: ClassTotals,
    /// Transverse chains.
    pub transverse: ClassTotals,
    /// Oblique chains.
    pub oblique: ClassTotals,
    /// Sides in chains shorter than `min_length`.
    pub dropped_sides: usize,
    /// The comminution zone.
    pub zone: ZoneTotals,
}

impl PathSummary {
    /// The summary of `paths` found among `sides` with `options` and α =
    /// `class_angle_deg`; `single_polygon_mass` (g) is the zone's.
    pub fn of(
        paths: &Paths,
        sides: &[BrokenSide],
        options: PathOptions,
        class_angle_deg: f64,
        single_polygon_mass: f64,
    ) -> PathSummary {
        PathSummary {
            options,
            class_angle_deg,
            radial: totals(&paths.paths, CrackClass::Radial),
            transverse: totals(&paths.paths, CrackClass::Transverse),
            oblique: totals(&paths.paths, CrackClass::Oblique),
            dropped_sides: paths.dropped.len(),
            zone: ZoneTotals {
                n_sides: paths.zone.len(),
                length: paths
                    .zone
                    .iter()
                    .map(|&k| sides[k].a.distance(sides[k].b))
                    .sum(),
                single_polygon_mass,
            },
        }
    }

    /// The totals of `class`.
    pub fn class(&self, class: CrackClass) -> &ClassTotals {
        match class {
            CrackClass::Radial => &self.radial,
            CrackClass::Transverse => &self.transverse,
            CrackClass::Oblique => &self.oblique,
        }
    }
}

/// What the classifier needs of a run: the broken sides in order of
/// breaking, the impact point, and the single-polygon fragments' positions
/// at t = 0 with their masses, in polygon order. Built from a simulation
/// ([`super::crack_input`]) or from a full run folder's files
/// ([`crate::output::read::read_crack_input`]), which give the same.
#[derive(Clone, Debug, PartialEq)]
pub struct CrackInput {
    /// The broken sides, in order of breaking.
    pub sides: Vec<BrokenSide>,
    /// The impact point (cm).
    pub impact: DVec2,
    /// Single-polygon fragments: position at t = 0 (cm) and mass (g).
    pub singles: Vec<(DVec2, f64)>,
}

impl CrackInput {
    /// The crack paths for α = `class_angle_deg` and `options`.
    pub fn paths(&self, class_angle_deg: f64, options: &PathOptions) -> Paths {
        crack_paths(
            &self.sides,
            self.impact,
            class_angle_deg.to_radians(),
            options,
        )
    }

    /// The summary of `paths` (found by [`CrackInput::paths`] with the
    /// same arguments), as summary.json holds it.
    pub fn summary(
        &self,
        paths: &Paths,
        class_angle_deg: f64,
        options: PathOptions,
    ) -> PathSummary {
        let zone_singles = self
            .singles
            .iter()
            .filter(|(x, _)| x.distance(self.impact) <= options.zone_radius)
            .map(|(_, m)| m)
            .sum();
        PathSummary::of(paths, &self.sides, options, class_angle_deg, zone_singles)
    }
}

/// Cumulative crack length (cm) per class at each of `times` (s): the
/// sides of each class's chains broken by then.
pub fn cumulative_length(
    paths: &[CrackPath],
    sides: &[BrokenSide],
    times: &[f64],
) -> Vec<[f64; 3]> {
    let mut by_class: [Vec<(f64, f64)>; 3] = Default::default();
    for p in paths {
        for &k in &p.sides {
            by_class[p.class as usize].push((sides[k].time, sides[k].a.distance(sides[k].b)));
        }
    }
    for v in &mut by_class {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    times
        .iter()
        .map(|&t| {
            let mut row = [0.0; 3];
            for (c, v) in by_class.iter().enumerate() {
                row[c] = v.iter().take_while(|s| s.0 <= t).map(|s| s.1).sum();
            }
            row
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const ALPHA: f64 = PI / 6.0;

    /// A small deterministic generator for the zig-zags.
    struct Lcg(u64);
    impl Lcg {
        fn uniform(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A zig-zag of short sides along `centre(u)`, u from 0 to 1, with
    /// vertices displaced by up to ±`wiggle` along `normal(u)`; break times
    /// `t0 + u · dt`.
    fn zigzag(
        rng: &mut Lcg,
        n: usize,
        centre: impl Fn(f64) -> DVec2,
        normal: impl Fn(f64) -> DVec2,
        wiggle: f64,
        t0: f64,
    ) -> Vec<BrokenSide> {
        let pts: Vec<DVec2> = (0..=n)
            .map(|k| {
                let u = k as f64 / n as f64;
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                centre(u) + normal(u) * (sign * wiggle * (0.3 + 0.7 * rng.uniform()))
            })
            .collect();
        pts.windows(2)
            .enumerate()
            .map(|(k, w)| BrokenSide {
                a: w[0],
                b: w[1],
                time: t0 + 1e-4 * k as f64,
                mode: if k % 3 == 0 {
                    BreakMode::Bending
                } else {
                    BreakMode::Stretching
                },
            })
            .collect()
    }

    fn radial_arm(rng: &mut Lcg, impact: DVec2, deg: f64, r0: f64, r1: f64) -> Vec<BrokenSide> {
        let dir = DVec2::from_angle(deg.to_radians());
        let n = ((r1 - r0) / 0.5) as usize;
        zigzag(
            rng,
            n,
            |u| impact + dir * (r0 + u * (r1 - r0)),
            |_| dir.perp(),
            0.3,
            0.0,
        )
    }

    fn length(sides: &[BrokenSide]) -> f64 {
        sides.iter().map(|s| s.a.distance(s.b)).sum()
    }

    #[test]
    fn a_zigzag_radial_crack_is_one_radial_chain_of_its_length() {
        let impact = DVec2::new(20.0, 0.0);
        let mut rng = Lcg(1);
        let sides = radial_arm(&mut rng, impact, 180.0, 4.0, 16.0);
        let p = crack_paths(&sides, impact, ALPHA, &PathOptions::default());
        assert_eq!(p.paths.len(), 1, "{:?}", p.paths);
        let c = &p.paths[0];
        assert_eq!(c.class, CrackClass::Radial);
        assert_eq!(c.sides.len(), sides.len());
        assert!((c.length - length(&sides)).abs() < 1e-12);
        assert!(
            c.length > 1.2 * c.chord,
            "a zig-zag: {} vs {}",
            c.length,
            c.chord
        );
        // Its sides one by one point every way: per side, few are radial.
        let radial_sides = sides
            .iter()
            .filter(|s| classify(s.a, s.b, impact, ALPHA).1 == CrackClass::Radial)
            .count();
        assert!(
            radial_sides < sides.len() / 2,
            "{radial_sides} of {}",
            sides.len()
        );
        assert_eq!(
            (c.t_first, c.t_last),
            (0.0, 1e-4 * (sides.len() - 1) as f64)
        );
        assert!(p.zone.is_empty() && p.dropped.is_empty());
    }

    #[test]
    fn an_arc_shaped_zigzag_is_one_transverse_chain() {
        let impact = DVec2::new(20.0, 0.0);
        let mut rng = Lcg(2);
        let (r, a0, a1) = (12.0, 150f64.to_radians(), 210f64.to_radians());
        let at = |u: f64| DVec2::from_angle(a0 + u * (a1 - a0));
        let sides = zigzag(&mut rng, 25, |u| impact + at(u) * r, at, 0.25, 1e-3);
        let p = crack_paths(&sides, impact, ALPHA, &PathOptions::default());
        assert_eq!(p.paths.len(), 1);
        assert_eq!(p.paths[0].class, CrackClass::Transverse);
        assert_eq!(p.paths[0].sides.len(), sides.len());
    }

    #[test]
    fn a_star_of_radial_cracks_gives_one_radial_chain_per_arm_and_the_zone_apart() {
        let impact = DVec2::new(20.0, 0.0);
        let mut rng = Lcg(3);
        let arms = [130.0, 155.0, 180.0, 205.0, 230.0];
        let mut sides = Vec::new();
        for deg in arms {
            // From the impact point itself: the inner part is in the zone.
            sides.extend(radial_arm(&mut rng, impact, deg, 0.2, 14.0));
        }
        // A crushed zone of short random sides around the impact point.
        for _ in 0..40 {
            let c = impact + DVec2::from_angle(PI * (0.5 + rng.uniform())) * (2.5 * rng.uniform());
            let d = DVec2::from_angle(2.0 * PI * rng.uniform()) * 0.2;
            sides.push(BrokenSide {
                a: c - d,
                b: c + d,
                time: 0.0,
                mode: BreakMode::Stretching,
            });
        }
        let opt = PathOptions::default();
        let p = crack_paths(&sides, impact, ALPHA, &opt);
        assert_eq!(p.paths.len(), arms.len(), "{:?}", p.paths);
        assert!(p.paths.iter().all(|c| c.class == CrackClass::Radial));
        assert!(p.zone.len() >= 40);
        for &k in &p.zone {
            assert!((0.5 * (sides[k].a + sides[k].b)).distance(impact) <= opt.zone_radius);
        }
        // No chain has a side in the zone.
        assert!(
            p.paths
                .iter()
                .all(|c| c.sides.iter().all(|k| !p.zone.contains(k)))
        );
    }

    #[test]
    fn a_chain_goes_straight_through_a_junction_and_the_branch_is_its_own() {
        // A radial crack with a transverse branch leaving its middle, the
        // vertices of the junction given twice within the tolerance.
        let impact = DVec2::new(20.0, 0.0);
        let mut rng = Lcg(4);
        let mut main = radial_arm(&mut rng, impact, 180.0, 4.0, 16.0);
        let junction = main[12].b;
        main[13].a = junction + DVec2::new(3e-7, -2e-7);
        let branch = zigzag(
            &mut rng,
            12,
            |u| junction + DVec2::new(0.0, 6.0 * u),
            |_| DVec2::X,
            0.25,
            2e-3,
        );
        let mut sides = main.clone();
        sides.extend(branch.iter().copied());
        sides[main.len()].a = junction;
        let p = crack_paths(&sides, impact, ALPHA, &PathOptions::default());
        assert_eq!(p.paths.len(), 2, "{:?}", p.paths);
        let radial = p
            .paths
            .iter()
            .find(|c| c.class == CrackClass::Radial)
            .unwrap();
        assert_eq!(radial.sides.len(), main.len());
        let other = p
            .paths
            .iter()
            .find(|c| c.class != CrackClass::Radial)
            .unwrap();
        assert_eq!(other.sides.len(), branch.len());
        assert_eq!(other.class, CrackClass::Transverse);
        // The same whatever the order of the sides.
        let mut reversed = sides.clone();
        reversed.reverse();
        let q = crack_paths(&reversed, impact, ALPHA, &PathOptions::default());
        let lengths = |p: &Paths| {
            let mut l: Vec<(u8, u64)> = p
                .paths
                .iter()
                .map(|c| (c.class as u8, (c.length * 1e9).round() as u64))
                .collect();
            l.sort();
            l
        };
        assert_eq!(lengths(&p), lengths(&q));
    }

    #[test]
    fn short_chains_are_dropped_and_totals_add_up() {
        let impact = DVec2::new(20.0, 0.0);
        let mut rng = Lcg(5);
        let mut sides = radial_arm(&mut rng, impact, 180.0, 4.0, 16.0);
        let short = radial_arm(&mut rng, impact, 140.0, 10.0, 11.0);
        sides.extend(short.iter().copied());
        let p = crack_paths(&sides, impact, ALPHA, &PathOptions::default());
        assert_eq!(p.paths.len(), 1);
        assert_eq!(p.dropped.len(), short.len());
        let t = totals(&p.paths, CrackClass::Radial);
        assert_eq!(t.count, 1);
        assert!((t.length - p.paths[0].length).abs() < 1e-12);
        assert_eq!(t.median_time, Some(p.paths[0].t_median));
        assert_eq!(totals(&p.paths, CrackClass::Transverse).median_time, None);
    }
}
