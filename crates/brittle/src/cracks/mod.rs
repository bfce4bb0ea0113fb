//! Crack statistics of one run: every broken beam's crack (the Voronoi side
//! the two polygons shared) classified by its direction relative to the line
//! from the impact point to the side's midpoint — **radial** within a chosen
//! angle α of that line, **transverse** within α of perpendicular, otherwise
//! **oblique** — and by the term that dominated the breaking rule.
//!
//! The impact point is the loading's ([`crate::loading::Setup::impact_point`]):
//! the initial centre of mass of the projectile's centre polygon (MODEL §1.9),
//! or of the polygon that meets the plate, where two discs first touch, or
//! the centre of an explosion. The paper's claims to check: radial cracks form first,
//! transverse ones later, and transverse ones appear only near E_c.
//!
//! **On other specimens** the classes keep this definition, relative to the
//! impact point, and mean what they mean near it. On a disc the line from
//! the impact point through the centre is a diameter, so a radial crack
//! runs towards the far side and a transverse one along the circle of
//! constant distance from the impact, the shape of the compressive front.
//! On a rectangle struck at the middle of its +x end (or an outline at the
//! middle of its right side), the classes are still about the line to the
//! struck point P. Near P they fan: a radial crack points at P, a
//! transverse one runs around it (along the struck side itself that is
//! along x). Far from P (distance d ≫ the height) the lines to P are
//! nearly along x, so a crack along the specimen's length is radial where
//! |y| ≤ d tan α (at α = 30° most of the far half of a 2:1 rectangle) and
//! one across it transverse. Neither class refers to the specimen's own
//! axes, nor to the shape of a front: under a plate or platens the whole
//! face is loaded, but the classes still measure from P. On a ring the
//! impact point is on the outer edge, as on a disc; the hole does not
//! change the classes. Under the platens P is the polygon the right platen
//! or grip first holds (the one an impact would strike), so a Brazilian
//! test's splitting crack along the loaded diameter is radial, and a crack
//! across a tension test's gauge length is transverse where |y| ≤ d tan α,
//! d its distance from P along x (all of it at the middle of a 20 × 10 cm
//! specimen, d = 10 cm; only its middle next to the right grip).

pub mod paths;

use crate::beam::BreakMode;
use crate::sim::Simulation;
use glam::DVec2;
use serde::Serialize;

/// Direction class of a crack.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CrackClass {
    /// Along the line from the impact point.
    Radial,
    /// Perpendicular to it.
    Transverse,
    /// In between.
    Oblique,
}

/// Angle ψ ∈ [0, π/2] (rad) between the crack `a`–`b` and the line from
/// `impact` to its midpoint, and its class for the half-width `alpha` (rad).
pub fn classify(a: DVec2, b: DVec2, impact: DVec2, alpha: f64) -> (f64, CrackClass) {
    let along = (b - a).normalize_or_zero();
    let radial = (0.5 * (a + b) - impact).normalize_or_zero();
    let psi = libm::acos(along.dot(radial).abs().min(1.0));
    let class = if psi <= alpha {
        CrackClass::Radial
    } else if psi >= std::f64::consts::FRAC_PI_2 - alpha {
        CrackClass::Transverse
    } else {
        CrackClass::Oblique
    };
    (psi, class)
}

/// One crack.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Crack {
    /// Beam id.
    pub beam: usize,
    /// Time of the break (s).
    pub time: f64,
    /// Midpoint of the side at t = 0 (cm).
    pub x: f64,
    /// Midpoint of the side at t = 0 (cm).
    pub y: f64,
    /// ψ, angle between crack and radial line (rad).
    pub angle: f64,
    /// Direction class.
    pub class: CrackClass,
    /// Dominant term of the breaking rule.
    pub mode: BreakMode,
    /// Elastic energy released (erg).
    pub energy: f64,
}

/// The impact point (cm, at t = 0) of the run's loading.
pub fn impact_point(sim: &Simulation) -> DVec2 {
    sim.loading().impact_point
}

/// The Voronoi sides of a run's broken beams, in order of breaking (the
/// order of [`cracks`]), for [`paths::crack_paths`].
pub fn broken_sides(sim: &Simulation) -> Vec<paths::BrokenSide> {
    sim.breaks()
        .iter()
        .map(|e| {
            let [a, b] = sim.beams().side[e.beam];
            paths::BrokenSide {
                a,
                b,
                time: e.time,
                mode: e.mode,
            }
        })
        .collect()
}

/// The crack-path classifier's input of a run whose fragments are
/// `frag_of` (fragment of each polygon) with `frag_sizes` polygons each.
pub fn crack_input(sim: &Simulation, frag_of: &[usize], frag_sizes: &[usize]) -> paths::CrackInput {
    paths::CrackInput {
        sides: broken_sides(sim),
        impact: impact_point(sim),
        singles: (0..sim.bodies().len())
            .filter(|&k| frag_sizes[frag_of[k]] == 1)
            .map(|k| (sim.bodies().x0[k], sim.bodies().mass[k]))
            .collect(),
    }
}

/// The cracks of a run, in order of breaking.
pub fn cracks(sim: &Simulation, alpha: f64) -> Vec<Crack> {
    let impact = impact_point(sim);
    sim.breaks()
        .iter()
        .map(|e| {
            let [a, b] = sim.beams().side[e.beam];
            let (angle, class) = classify(a, b, impact, alpha);
            let m = 0.5 * (a + b);
            Crack {
                beam: e.beam,
                time: e.time,
                x: m.x,
                y: m.y,
                angle,
                class,
                mode: e.mode,
                energy: e.energy,
            }
        })
        .collect()
}

/// Counts and timing of the cracks, for `summary.json`.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct CrackSummary {
    /// α, the half-width of the radial and transverse classes (degrees).
    pub class_angle_deg: f64,
    /// Radial cracks.
    pub radial: usize,
    /// Transverse cracks.
    pub transverse: usize,
    /// Oblique cracks.
    pub oblique: usize,
    /// Breaks dominated by stretching.
    pub stretching: usize,
    /// Breaks dominated by bending.
    pub bending: usize,
    /// Time by which half of the radial cracks had formed (s); null if none.
    pub half_time_radial: Option<f64>,
    /// Same for transverse cracks (s).
    pub half_time_transverse: Option<f64>,
    /// Same for oblique cracks (s).
    pub half_time_oblique: Option<f64>,
}

/// The time by which half of `times` (ascending) had happened: the ⌈n/2⌉-th.
fn half_time(times: &[f64]) -> Option<f64> {
    (!times.is_empty()).then(|| times[times.len().div_ceil(2) - 1])
}

/// Summarise cracks classified with half-width `alpha_deg` (degrees).
pub fn summarize(cracks: &[Crack], alpha_deg: f64) -> CrackSummary {
    let times = |c: CrackClass| -> Vec<f64> {
        cracks
            .iter()
            .filter(|k| k.class == c)
            .map(|k| k.time)
            .collect()
    };
    let (r, t, o) = (
        times(CrackClass::Radial),
        times(CrackClass::Transverse),
        times(CrackClass::Oblique),
    );
    CrackSummary {
        class_angle_deg: alpha_deg,
        radial: r.len(),
        transverse: t.len(),
        oblique: o.len(),
        stretching: cracks
            .iter()
            .filter(|k| k.mode == BreakMode::Stretching)
            .count(),
        bending: cracks
            .iter()
            .filter(|k| k.mode == BreakMode::Bending)
            .count(),
        half_time_radial: half_time(&r),
        half_time_transverse: half_time(&t),
        half_time_oblique: half_time(&o),
    }
}

/// Breaks per time bin and class: `bins` equal bins over [0, `t_end`] (s).
/// Each row: (bin start, bin end, radial, transverse, oblique).
pub fn histogram(
    cracks: &[Crack],
    t_end: f64,
    bins: usize,
) -> Vec<(f64, f64, usize, usize, usize)> {
    let w = t_end / bins as f64;
    let mut rows: Vec<_> = (0..bins)
        .map(|k| (k as f64 * w, (k + 1) as f64 * w, 0, 0, 0))
        .collect();
    for c in cracks {
        let k = ((c.time / w) as usize).min(bins - 1);
        match c.class {
            CrackClass::Radial => rows[k].2 += 1,
            CrackClass::Transverse => rows[k].3 += 1,
            CrackClass::Oblique => rows[k].4 += 1,
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALPHA: f64 = std::f64::consts::PI / 6.0; // 30°

    #[test]
    fn radial_transverse_and_oblique_sides() {
        let impact = DVec2::new(20.0, 0.0);
        // A side along the line from the impact point: radial.
        let (psi, c) = classify(DVec2::new(10.0, 0.0), DVec2::new(11.0, 0.0), impact, ALPHA);
        assert_eq!(c, CrackClass::Radial);
        assert!(psi.abs() < 1e-12);
        // Perpendicular to it: transverse.
        let (psi, c) = classify(DVec2::new(10.0, -0.5), DVec2::new(10.0, 0.5), impact, ALPHA);
        assert_eq!(c, CrackClass::Transverse);
        assert!((psi - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // At 45°: oblique, and the direction of the side does not matter.
        let m = DVec2::new(10.0, 0.0);
        let d = DVec2::new(0.5, 0.5);
        for (a, b) in [(m - d, m + d), (m + d, m - d)] {
            let (psi, c) = classify(a, b, impact, ALPHA);
            assert_eq!(c, CrackClass::Oblique);
            assert!((psi - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        }
        // Off-axis radial: a side pointing at the impact point from above.
        let (_, c) = classify(DVec2::new(20.0, 10.0), DVec2::new(20.0, 9.0), impact, ALPHA);
        assert_eq!(c, CrackClass::Radial);
    }

    fn crack(time: f64, class: CrackClass, mode: BreakMode) -> Crack {
        Crack {
            beam: 0,
            time,
            x: 0.0,
            y: 0.0,
            angle: 0.0,
            class,
            mode,
            energy: 1.0,
        }
    }

    #[test]
    fn summary_counts_and_half_times() {
        use BreakMode::*;
        use CrackClass::*;
        let c = [
            crack(1.0, Radial, Stretching),
            crack(2.0, Radial, Bending),
            crack(3.0, Transverse, Stretching),
            crack(4.0, Radial, Stretching),
            crack(5.0, Transverse, Bending),
        ];
        let s = summarize(&c, 30.0);
        assert_eq!(
            (s.radial, s.transverse, s.oblique, s.stretching, s.bending),
            (3, 2, 0, 3, 2)
        );
        assert_eq!(s.half_time_radial, Some(2.0));
        assert_eq!(s.half_time_transverse, Some(3.0));
        assert_eq!(s.half_time_oblique, None);
        let h = histogram(&c, 5.0, 5);
        assert_eq!(h.iter().map(|r| r.2 + r.3 + r.4).sum::<usize>(), 5);
        // Bins of width 1: t = 1 falls in [1, 2); t = 5, the end, in the last bin.
        assert_eq!((h[0].2, h[1].2, h[4].2, h[4].3), (0, 1, 1, 1));
    }
}
