//! A displacement-controlled test between two rigid platens,
//! `loading = "platens"`: the Brazilian test of a disc (diametral
//! compression), the uniaxial compression of a rectangle, or the
//! compression of any specimen across x.
//!
//! The platens are the rigid frictionless half-planes x ≤ x_L(t) and
//! x ≥ x_R(t), each the plate's wall ([`super::plate::Plate`], the same
//! contact law, MODEL §1.15), starting on the specimen's extreme vertices
//! (x_L(0) = min x, x_R(0) = max x) and closing at `platen_speed` u each:
//! x_L = x_L(0) + u t, x_R = x_R(0) − u t, so the closure is δ = 2 u t. The
//! specimen starts at rest. The platens are driven, not free: their work
//! W = ∫ Σ F_k · u_k dt (F_k the force of a platen on polygon k, u_k the
//! platen's velocity) is the test's input energy, which the ledger balances
//! as E_0 ([`crate::sim::Simulation::input_energy`]).
//!
//! Under `platen_mode = "tension"` there are no walls: the platens are
//! grips, which hold every polygon with a vertex on the specimen's extreme
//! x (its end faces) along x and leave it free across x and in rotation
//! (frictionless grips), and pull the two ends apart at u each (infinite
//! mass along x: the step keeps their x velocity ∓u). A grip's force is
//! what its polygons' beams and contacts pull them back with.
//!
//! The force on each platen is recorded every step ([`PlatenForce`]); the
//! test ends once their mean has stayed below `platen_stop_fraction` of its
//! peak for `quiet_time`, after a beam broke (or at `max_duration`).

use super::plate::Plate;
use super::{Boundary, Parameters, Setup, struck_polygon};
use crate::bodies::Bodies;
use crate::config::{Config, ConfigError, PlatenMode, Specimen};
use glam::DVec2;

/// The force on the two platens at the end of one step (dyne), each along
/// its own outward normal, so both are positive in compression (the left
/// platen's along −x, the right's along +x); under tension, along the
/// inward normal, so both are positive in tension.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlatenForce {
    /// Simulated time (s).
    pub time: f64,
    /// On the left platen (dyne).
    pub left: f64,
    /// On the right platen (dyne).
    pub right: f64,
    /// Polygons touching either.
    pub contacts: u32,
}

impl PlatenForce {
    /// The mean of the two (dyne): the load of a quasi-static test.
    pub fn mean(&self) -> f64 {
        0.5 * (self.left + self.right)
    }
}

/// A platen test's energies at one moment (erg), sampled every
/// [`ENERGY_EVERY`] steps for the quasi-static check.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlatenEnergy {
    /// Simulated time (s).
    pub time: f64,
    /// The polygons' kinetic energy but for the grips' own motion (their
    /// x velocity is ∓u by construction): what the test sets moving.
    pub kinetic: f64,
    /// Σ U_b of the intact beams plus the contacts' elastic term (minus
    /// the work of their elastic forces): the energy the specimen stores.
    pub elastic: f64,
}

/// Steps between two [`PlatenEnergy`] samples (a pass over the beams each).
pub const ENERGY_EVERY: u64 = 100;

/// Where a platen test stands: the peak of the mean force so far and since
/// when it has stayed below the stop fraction of it (the stop rule's
/// state, a function of the force record: [`Self::of`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlatenProgress {
    /// The largest mean force so far (dyne).
    pub peak: f64,
    /// The time of the first step of the current stretch below
    /// `fraction` × peak (s), if the last step was below it.
    pub below_since: Option<f64>,
}

impl PlatenProgress {
    /// After the step whose force is `f`, with the stop fraction `fraction`.
    pub fn record(&mut self, f: &PlatenForce, fraction: f64) {
        let mean = f.mean();
        self.peak = self.peak.max(mean);
        if mean < fraction * self.peak {
            self.below_since.get_or_insert(f.time);
        } else {
            self.below_since = None;
        }
    }

    /// The progress after the steps `record`, as [`Self::record`] left it.
    pub fn of(record: &[PlatenForce], fraction: f64) -> PlatenProgress {
        let mut p = PlatenProgress::default();
        for f in record {
            p.record(f, fraction);
        }
        p
    }
}

/// Tolerance (× `cell_size`) within which a vertex is on the specimen's
/// extreme x, for the grips: the cut puts the end faces' vertices on it to
/// round-off.
pub const GRIP_TOLERANCE: f64 = 1e-6;

/// The specimen at rest between the two platens on its extreme vertices;
/// under tension, its end polygons gripped and moving apart (an error if a
/// polygon touches both ends: the specimen is too narrow to grip).
pub fn set_up(cfg: &Config, bodies: &Bodies) -> Result<Setup, ConfigError> {
    let u = cfg.platen_speed();
    let xs = (0..bodies.len()).flat_map(|k| bodies.initial_verts(k).map(|p| p.x));
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    });
    let mut velocities = vec![DVec2::ZERO; bodies.len()];
    let (boundary, grips) = match cfg.platen_mode() {
        PlatenMode::Compression => {
            let left = Plate {
                line_x: lo,
                facing: -1.0,
                velocity: u,
            };
            let right = Plate {
                line_x: hi,
                facing: 1.0,
                velocity: -u,
            };
            (Boundary::Platens([left, right]), Default::default())
        }
        PlatenMode::Tension => {
            let tol = GRIP_TOLERANCE * cfg.cell_size;
            let end = |x: f64| -> Vec<usize> {
                (0..bodies.len())
                    .filter(|&k| bodies.initial_verts(k).any(|p| (p.x - x).abs() <= tol))
                    .collect()
            };
            let grips = [end(lo), end(hi)];
            if let Some(k) = grips[0].iter().find(|k| grips[1].contains(k)) {
                return Err(ConfigError {
                    key: "width".into(),
                    value: format!("{} cm", hi - lo),
                    allowed: format!(
                        "a specimen whose two ends no polygon touches both of (polygon {k} \
                         does): wider than two cells for platen_mode = \"tension\""
                    ),
                });
            }
            for &k in &grips[0] {
                velocities[k].x = -u;
            }
            for &k in &grips[1] {
                velocities[k].x = u;
            }
            (Boundary::Free, grips)
        }
    };
    Ok(Setup {
        velocities,
        energy: 0.0,
        projectile: Vec::new(),
        projectile_mass: 0.0,
        max_speed: u,
        contact_delay: 0.0,
        impact_point: bodies.x0[struck_polygon(bodies, cfg)],
        boundary,
        grips,
        parameters: Parameters {
            platen_speed: Some(u),
            ..Parameters::default()
        },
    })
}

/// Width of the time bins of `platens.csv` and of the test's result (s):
/// 10 µs, a tenth of a wave's crossing of a 10 cm specimen, ≈ 1,000 rows
/// per 10 ms of test.
pub const PLATEN_FORCE_BIN: f64 = 1e-5;

/// One row of `platens.csv`: the platens' forces over one bin.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PlatenRow {
    /// Start of the bin (s).
    pub time: f64,
    /// The closure δ = 2 u t at the bin's middle (cm).
    pub closure: f64,
    /// Mean force on the left platen over the bin (dyne, compressive > 0).
    pub force_left: f64,
    /// Mean force on the right platen over the bin (dyne).
    pub force_right: f64,
    /// Their mean (dyne): the load.
    pub force: f64,
    /// The most polygons touching the platens at once in the bin.
    pub contacts: u32,
}

/// The record of the steps (`dt` s each) in bins of [`PLATEN_FORCE_BIN`],
/// each force the mean over the steps in the bin. (Not Σ F Δt / bin: unless
/// Δt divides the bin, bins hold n or n + 1 steps, and that estimate would
/// swing by ±Δt/bin, ±18% at the default run's Δt, and bias the peak up.)
pub fn bins(record: &[PlatenForce], dt: f64, speed: f64) -> Vec<PlatenRow> {
    let mut rows: Vec<(u64, u32, PlatenRow)> = Vec::new();
    for f in record {
        // The step ending at `time` covers (time − dt, time]: its bin is
        // that of its middle.
        let k = ((f.time - 0.5 * dt) / PLATEN_FORCE_BIN).floor() as u64;
        match rows.last_mut() {
            Some((last, n, row)) if *last == k => {
                row.force_left += f.left;
                row.force_right += f.right;
                row.contacts = row.contacts.max(f.contacts);
                *n += 1;
            }
            _ => {
                let time = k as f64 * PLATEN_FORCE_BIN;
                rows.push((
                    k,
                    1,
                    PlatenRow {
                        time,
                        closure: 2.0 * speed * (time + 0.5 * PLATEN_FORCE_BIN),
                        force_left: f.left,
                        force_right: f.right,
                        force: 0.0,
                        contacts: f.contacts,
                    },
                ))
            }
        }
    }
    rows.into_iter()
        .map(|(_, n, mut r)| {
            r.force_left /= n as f64;
            r.force_right /= n as f64;
            r.force = 0.5 * (r.force_left + r.force_right);
            r
        })
        .collect()
}

/// What a platen test measured (summary.json's `platens`). Units: cgs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlatenResult {
    /// `"compression"` or `"tension"` (`platen_mode`).
    pub mode: String,
    /// Each platen's speed u (cm/s).
    pub speed: f64,
    /// The peak of the binned load (dyne).
    pub peak_force: f64,
    /// When it was reached (s, the bin's middle) and the closure then (cm).
    pub time_at_peak: f64,
    /// The closure δ = 2 u t at the peak (cm): under tension, the
    /// extension.
    pub closure_at_peak: f64,
    /// Whether the test failed: the load fell below `platen_stop_fraction`
    /// of its peak for `quiet_time` after breaks (else it ran out of
    /// `max_duration` or `duration`, and the peak is a lower bound).
    pub failed: bool,
    /// How far the test is from quasi-static: the root mean square of the
    /// two platens' difference F_L − F_R over the bins up to the peak, over
    /// the peak load (1). Their difference is the specimen's m a; 0 in
    /// equilibrium.
    pub force_imbalance: f64,
    /// The other check: the largest kinetic over elastic energy
    /// ([`PlatenEnergy`]) of the samples before the peak whose load is at
    /// least 10% of it (1); 0 without such samples.
    pub kinetic_fraction: f64,
    /// The strength by the specimen's standard formula (Ba = dyne/cm²):
    /// a disc's Brazilian tensile strength σ_t = 2 F/(π D h), a rectangle's
    /// uniaxial compressive strength σ_c = F/(H h) (H its height, across
    /// the load), or under tension its tensile strength F/(H h); absent for
    /// rings and outlines, which have none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strength: Option<f64>,
    /// Which formula: `"brazilian"`, `"uniaxial"` or `"tensile"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strength_formula: Option<String>,
    /// The slope dF/dδ of the load against the closure (dyne/cm), least
    /// squares over the bins before the peak whose load is within 10–50%
    /// of it; absent with fewer than three such bins.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// The length L the closure strains (cm): between platens, the
    /// specimen's extent along the load (a rectangle's width W); between
    /// grips, which move their polygons' centroids rigidly, the distance
    /// between the two gripped rows' mean centroids (≈ W − a).
    pub gauge_length: f64,
    /// A rectangle's Young's modulus from the slope (Ba): E = (dF/dδ)
    /// L/(H h), plane stress between frictionless platens or grips, to
    /// compare with `brittle material`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modulus: Option<f64>,
}

/// Fraction of the peak load between which [`PlatenResult::stiffness`] is
/// fitted: above the seating of the first contacts, below the damage
/// before the peak.
pub const STIFFNESS_RANGE: (f64, f64) = (0.1, 0.5);

impl PlatenResult {
    /// The result of the binned record `rows` and the energy samples
    /// `energy` of a test of `cfg`, which `failed` or not.
    /// `gauge` is [`Self::gauge_length`] (cm).
    pub fn of(
        rows: &[PlatenRow],
        energy: &[PlatenEnergy],
        cfg: &Config,
        gauge: f64,
        failed: bool,
    ) -> PlatenResult {
        let speed = cfg.platen_speed();
        let peak = rows
            .iter()
            .copied()
            .reduce(|best, r| if r.force > best.force { r } else { best });
        let (peak_force, time_at_peak) =
            peak.map_or((0.0, 0.0), |r| (r.force, r.time + 0.5 * PLATEN_FORCE_BIN));
        let before: Vec<&PlatenRow> = rows.iter().filter(|r| r.time < time_at_peak).collect();
        let force_imbalance = if before.is_empty() || peak_force <= 0.0 {
            0.0
        } else {
            let sum: f64 = before
                .iter()
                .map(|r| (r.force_left - r.force_right) * (r.force_left - r.force_right))
                .sum();
            (sum / before.len() as f64).sqrt() / peak_force
        };
        // The load at a sample's time: that of the last bin starting by
        // then (the rows ascend).
        let load_at = |t: f64| {
            let n = rows.partition_point(|r| r.time <= t);
            n.checked_sub(1).map_or(0.0, |i| rows[i].force)
        };
        let kinetic_fraction = energy
            .iter()
            .filter(|e| e.time < time_at_peak && load_at(e.time) >= 0.1 * peak_force)
            .filter(|e| e.elastic > 0.0)
            .map(|e| e.kinetic / e.elastic)
            .fold(0.0, f64::max);
        let h = cfg.thickness;
        let (strength, formula) = match cfg.specimen {
            Specimen::Disc => (
                Some(2.0 * peak_force / (std::f64::consts::PI * 2.0 * cfg.radius * h)),
                Some("brazilian"),
            ),
            Specimen::Rectangle => (
                cfg.height.map(|height| peak_force / (height * h)),
                Some(match cfg.platen_mode() {
                    PlatenMode::Compression => "uniaxial",
                    PlatenMode::Tension => "tensile",
                }),
            ),
            Specimen::Ring | Specimen::Polygon => (None, None),
        };
        let (lo, hi) = STIFFNESS_RANGE;
        let fit: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| {
                r.time < time_at_peak && r.force >= lo * peak_force && r.force <= hi * peak_force
            })
            .map(|r| (r.closure, r.force))
            .collect();
        let stiffness = (fit.len() >= 3).then(|| slope(&fit)).flatten();
        let modulus = match (cfg.specimen, cfg.height) {
            (Specimen::Rectangle, Some(height)) => stiffness.map(|k| k * gauge / (height * h)),
            _ => None,
        };
        PlatenResult {
            mode: cfg.platen_mode().name().to_string(),
            speed,
            peak_force,
            time_at_peak,
            closure_at_peak: 2.0 * speed * time_at_peak,
            failed,
            force_imbalance,
            kinetic_fraction,
            strength,
            strength_formula: formula.map(str::to_string),
            stiffness,
            gauge_length: gauge,
            modulus,
        }
    }
}

/// The least-squares slope of y on x over `points` (None if x does not
/// vary).
fn slope(points: &[(f64, f64)]) -> Option<f64> {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_tracks_the_peak_and_the_stretch_below_it() {
        let f = |time: f64, mean: f64| PlatenForce {
            time,
            left: mean,
            right: mean,
            contacts: 1,
        };
        let record = [
            f(1.0, 1.0),
            f(2.0, 4.0),
            f(3.0, 3.0),
            f(4.0, 1.5),
            f(5.0, 1.0),
        ];
        let p = PlatenProgress::of(&record, 0.5);
        assert_eq!(p.peak, 4.0);
        assert_eq!(p.below_since, Some(4.0));
        // Back above the fraction: the stretch starts again.
        let mut q = p;
        q.record(&f(6.0, 2.5), 0.5);
        assert_eq!(q.below_since, None);
        q.record(&f(7.0, 0.1), 0.5);
        assert_eq!((q.peak, q.below_since), (4.0, Some(7.0)));
    }
}
