//! The run configuration: every parameter of MODEL.md with its unit and default
//! (the paper's table, then MODEL's \[DEFAULT\]s), read from TOML with unknown
//! keys refused, and validated with messages that name the key, the value and
//! what is allowed.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Beam element form (MODEL §1.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeamModel {
    /// Φ = 0 \[DEFAULT\].
    EulerBernoulli,
    /// Φ = 12 E_b I_b /(κ G_b A_b l_0²), G_b = E_b/(2(1+ν)).
    Timoshenko,
}

/// Reading of the breaking rule's side condition "ε ≥ 0" (MODEL §1.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CompressionBreaking {
    /// (a) literal: a compressed beam (ε < 0) never breaks \[DEFAULT\].
    Never,
    /// (b) the ε-term becomes max(ε, 0)²: compressed beams can fail by bending.
    Bending,
}

/// When, within a step, a beam whose rule is crossed breaks (`break_moment`,
/// MODEL §1.6; [`crate::sim`]'s breaking stage).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BreakMoment {
    /// At the step end nearest the crossing t_c: the beam acts until then,
    /// its energy at that step end is booked as cracking. The moment is off
    /// by up to ±Δt/2 with zero mean; the booked energy's bias is second
    /// order in Δt (+0.0022 in E_d/E_0 with Verlet at `time_step_safety` =
    /// 0.5, docs/TIMESTEP.md §7) \[DEFAULT\].
    #[default]
    StepEnd,
    /// At t_c itself, found by bisection along the ends' rates and
    /// accelerations within the half step on either side of the step end: the beam's impulse over
    /// [t_c, step end] (the trapezoid of its load now and at t_c, its torque
    /// balanced about the polygons' centres now) is taken back from, or for
    /// t_c after the step end added to, the two polygons' velocities, and
    /// the beam's energy less the kinetic energy that impulse changed is
    /// booked as cracking: the energy at t_c to second order (an error of
    /// third order in the offset), and the ledger closed. Velocity Verlet
    /// only, and not in a tension test (its grips have no mass to take the
    /// impulse); docs/TIMESTEP.md §14.
    Crossing,
}

impl BreakMoment {
    /// The name used in config files.
    pub fn name(self) -> &'static str {
        match self {
            BreakMoment::StepEnd => "step-end",
            BreakMoment::Crossing => "crossing",
        }
    }
}

/// Default normal damping ζ_n: the value that puts E_c(R = 20 cm) within 10%
/// of the paper's 1.6·10⁸ erg with `bonded_contact = "no-friction"` (the
/// five-seed sweeps of docs/CALIBRATION.md). MODEL.md's \[DEFAULT\] was 0.1,
/// which leaves the disc merely damaged at the paper's E_c.
pub const CALIBRATED_DAMPING_RATIO: f64 = 0.002;

/// Gear's default `time_step_safety`: `time_step = "auto"` takes Δt_crit
/// itself, the linear stability bound of the lattice with every side
/// pressed. At it the paper's study gives the same results as at 1e-7 s,
/// run by run (docs/TIMESTEP.md §3), in a twelfth of the time.
pub const DEFAULT_TIME_STEP_SAFETY: f64 = 1.0;

/// Verlet's default `time_step_safety`: ω_max Δt = 0.75, 0.375 of its
/// bound, 2.4 × Gear's default step. At it the paper's study gives the
/// same results as Gear's at R = 20 and 30 cm within margins fixed before
/// the runs (docs/TIMESTEP.md §12; 0.25 until session 24, §7).
pub const VERLET_TIME_STEP_SAFETY: f64 = 0.375;

/// The time integrator of translation and rotation (`integrator`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// The paper's 6-value (5th-order) Gear predictor–corrector (MODEL
    /// §1.8), stable to ω Δt ≤ 0.3129 ([`crate::timestep::GEAR6_STABLE_OMEGA_DT`]).
    Gear,
    /// Velocity Verlet (kick–drift–kick, 2nd order, symplectic for the
    /// conservative forces), as LAMMPS BPM, LIGGGHTS and Yade use: stable
    /// to ω Δt < 2 ([`crate::timestep::VERLET_STABLE_OMEGA_DT`]), with a
    /// bounded energy error. Velocity-dependent forces (damping, friction)
    /// take the velocity extrapolated to the step's end, v_n + Δt a_n.
    /// The default since it was shown to give the paper's study as Gear
    /// does (docs/TIMESTEP.md §7), at 1.6 × Gear's step.
    #[default]
    Verlet,
}

impl Integrator {
    /// The name used in config files and `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Gear => "gear",
            Integrator::Verlet => "verlet",
        }
    }

    /// Its `time_step_safety` when none is given: [`DEFAULT_TIME_STEP_SAFETY`]
    /// for Gear, [`VERLET_TIME_STEP_SAFETY`] for Verlet, each the step proven
    /// harmless for it.
    pub fn default_safety(self) -> f64 {
        match self {
            Integrator::Gear => DEFAULT_TIME_STEP_SAFETY,
            Integrator::Verlet => VERLET_TIME_STEP_SAFETY,
        }
    }
}

/// A message of the configuration reader in a user's words: Rust's type
/// names in serde's "expected …" (`f64`, `u64`, …) become what a value of
/// that type is. For the command line's and Python's messages.
pub fn plain_words(message: &str) -> String {
    const WORDS: [(&str, &str); 8] = [
        ("expected f64", "expected a number"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected u8", "expected a whole number ≥ 0"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected a boolean", "expected true or false"),
    ];
    WORDS.iter().fold(message.to_string(), |m, (rust, plain)| {
        m.replace(rust, plain)
    })
}

/// A key whose default changed after builds that did not write it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DatedKey {
    /// The key.
    pub key: &'static str,
    /// What a file without it meant (the default of the builds that did not
    /// write it), as TOML: `"gear"`, `0.25`.
    pub then: &'static str,
    /// Only for files of this integrator (as they name it, or as dated);
    /// `None`: every file.
    pub integrator: Option<&'static str>,
    /// The section of docs/TIMESTEP.md that made the switch.
    pub section: &'static str,
    /// Whether input a user writes without it is noted ([`undated_keys`]).
    /// Not for `time_step_safety`: today's configurations leave it unset on
    /// purpose (absent, it follows the integrator), so the note would fire on
    /// every `Config::to_toml` read back.
    pub noted: bool,
}

/// Keys whose default changed after builds that did not write them, each
/// with what a file without it meant: `integrator` (Gear until session 22,
/// TIMESTEP §9), `bonded_overlap` (the exact clip until session 23, §11)
/// and, for Verlet, `time_step_safety` (0.25 until session 24, §12; run
/// folders and checkpoints write it since). [`Config::from_written_toml`] fills them in; input a user writes
/// without them takes today's defaults, which `brittle run --config` and
/// Python's `Config.from_toml` note.
pub const DATED_KEYS: [DatedKey; 3] = [
    DatedKey {
        key: "integrator",
        then: "\"gear\"",
        integrator: None,
        section: "§9",
        noted: true,
    },
    DatedKey {
        key: "bonded_overlap",
        then: "\"clip\"",
        integrator: None,
        section: "§11",
        noted: true,
    },
    DatedKey {
        key: "time_step_safety",
        then: "0.25",
        integrator: Some("verlet"),
        section: "§12",
        noted: false,
    },
];

/// One TOML value written as text (`"gear"`, `0.25`, `[1, 2]`), as a
/// `--set KEY=VALUE` gives it; `None` if it is not one.
pub fn toml_value(text: &str) -> Option<toml::Value> {
    format!("v = {text}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
}

impl DatedKey {
    /// Its value `then`, as a TOML value.
    pub fn value(&self) -> toml::Value {
        toml_value(self.then).expect("a dated key's value is TOML")
    }
}

/// The [`DATED_KEYS`] that the TOML table `t` does not name and that apply
/// to it, in their order, each judged with those before it filled in (so
/// `time_step_safety`'s integrator is the file's, or the dated Gear).
fn dated_missing(t: &toml::Table) -> Vec<DatedKey> {
    let mut filled = t.clone();
    let mut missing = Vec::new();
    for d in DATED_KEYS {
        let integrator = filled.get("integrator").and_then(toml::Value::as_str);
        if !filled.contains_key(d.key) && d.integrator.is_none_or(|i| Some(i) == integrator) {
            filled.insert(d.key.into(), d.value());
            missing.push(d);
        }
    }
    missing
}

/// Every [`DATED_KEYS`] entry that a config.toml brittle wrote (`text`)
/// does not name, noted or not: what [`Config::from_written_toml`] fills in
/// (none if it does not parse).
pub fn dated_in_written(text: &str) -> Vec<DatedKey> {
    match toml::from_str::<toml::Table>(text) {
        Ok(t) => dated_missing(&t),
        Err(_) => vec![],
    }
}

/// The noted [`DATED_KEYS`] that the TOML `text` does not name (none if it
/// does not parse): what `brittle run --config` and `Config.from_toml` note.
pub fn undated_keys(text: &str) -> Vec<DatedKey> {
    match toml::from_str::<toml::Table>(text) {
        Ok(t) => dated_missing(&t).into_iter().filter(|d| d.noted).collect(),
        Err(_) => vec![],
    }
}

/// The note for input that does not name some [`DATED_KEYS`] (`missing`,
/// from [`undated_keys`]): it runs under today's defaults, and what a run
/// made before the switches had; `set` formats one key's setting (its key
/// and its TOML value) as the caller's user types it (`--set k=v`, `k=v`).
/// None if nothing misses.
pub fn dated_keys_note(missing: &[DatedKey], set: impl Fn(&str, &str) -> String) -> Option<String> {
    if missing.is_empty() {
        return None;
    }
    let names: Vec<String> = missing.iter().map(|d| format!("`{}`", d.key)).collect();
    let sections: Vec<&str> = missing.iter().map(|d| d.section).collect();
    let sets: Vec<String> = missing.iter().map(|d| set(d.key, d.then)).collect();
    Some(format!(
        "it does not name {}, so it runs under today's defaults; a run made before their \
         switches (docs/TIMESTEP.md {}) had {}: add {} to repeat it bit for bit",
        names.join(" or "),
        sections.join(", "),
        missing
            .iter()
            .map(|d| format!("{} = {}", d.key, d.then))
            .collect::<Vec<_>>()
            .join(", "),
        sets.join(" ")
    ))
}

/// Default `platen_speed` (cm/s): each platen at 10 cm/s closes a 40 cm
/// disc at a mean strain rate of 0.5 /s, ≈ 20 P-wave crossings to the
/// Brazilian peak of the paper's material (15 ms); halving it moves σ_t by
/// −0.5% [−4.5%, +4.7%] (docs/MATERIAL.md).
pub const DEFAULT_PLATEN_SPEED: f64 = 10.0;

/// Default `platen_stop_fraction` (1).
pub const DEFAULT_PLATEN_STOP_FRACTION: f64 = 0.5;

/// Default `max_steps`: 1e8 time steps, 1000× the longest run of the
/// studies (≈ 6e4 steps at R = 60), an hour per 10 polygons at 3e6
/// polygon-steps/s.
pub const DEFAULT_MAX_STEPS: f64 = 1e8;

/// Which contact forces act between polygons still joined by an intact beam
/// (MODEL §5.8).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BondedContact {
    /// Overlap force, damping and friction, like any other pair (MODEL's \[DEFAULT\]).
    Full,
    /// Overlap force and normal damping, no friction (the calibrated default:
    /// friction between bonded polygons acts like a bulk viscosity).
    NoFriction,
}

/// How the overlap of two polygons still joined by an intact beam is found
/// (`bonded_overlap`; [`crate::bed`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BondedOverlap {
    /// Exact clipping, as for any pair (MODEL §1.7): the default until
    /// session 23, and the only law before session 21.
    Clip,
    /// The bonded-side law: the overlap to first order in the pair's relative
    /// motion, the integral of the penetration along the shared side, while
    /// its bound on the force's relative error stays within
    /// `bonded_overlap_tolerance`; exact clipping beyond \[DEFAULT\], proven
    /// harmless with Gear and with Verlet (docs/TIMESTEP.md §8, §11).
    #[default]
    Bed,
}

impl BondedOverlap {
    /// The name used in config files.
    pub fn name(self) -> &'static str {
        match self {
            BondedOverlap::Clip => "clip",
            BondedOverlap::Bed => "bed",
        }
    }
}

/// Default `bonded_overlap_tolerance`: the bed's force within 1% of the
/// exact clip's.
pub const DEFAULT_BONDED_OVERLAP_TOLERANCE: f64 = 0.01;

/// Direction of the projectile polygons' initial velocity (MODEL §1.9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProjectileVelocity {
    /// All along −x \[DEFAULT\].
    Parallel,
    /// Each aimed at the disc centre.
    Radial,
}

/// Default `projectile_mass_fraction`, M_p/m_tot: the median M_p of the
/// one-shell projectile at R = 20 cm (13.7 g of 6,280 g), on which E_c(R = 20)
/// was calibrated. Scaling M_p with the disc gives the paper's E_c(R = 30)
/// and moves β toward it (docs/projectile); a fixed M_p does neither.
pub const DEFAULT_PROJECTILE_MASS_FRACTION: f64 = 2.18e-3;

/// How the projectile's mass M_p is set (MODEL §1.9, docs/projectile).
/// In TOML: `"fraction"`, `"shells"` or a number of grams.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProjectileMass {
    /// M_p = `projectile_mass_fraction` × m_tot: the projectile grows with
    /// the disc, the same share of its mass at every R \[DEFAULT\].
    Fraction,
    /// The centre polygon and `projectile_shells` shells of its beam
    /// neighbours: M_p follows the lattice (6–20 g over seeds at R = 20 cm)
    /// and does not grow with R. The default before docs/projectile.
    Shells,
    /// A fixed M_p (g), whatever the disc.
    Grams(f64),
}

impl ProjectileMass {
    /// The target M_p (g) for a disc of mass `m_tot` (g), `None` for shells.
    pub fn target(self, fraction: f64, m_tot: f64) -> Option<f64> {
        match self {
            ProjectileMass::Fraction => Some(fraction * m_tot),
            ProjectileMass::Shells => None,
            ProjectileMass::Grams(g) => Some(g),
        }
    }
}

impl Serialize for ProjectileMass {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ProjectileMass::Fraction => s.serialize_str("fraction"),
            ProjectileMass::Shells => s.serialize_str("shells"),
            ProjectileMass::Grams(g) => s.serialize_f64(*g),
        }
    }
}

impl<'de> Deserialize<'de> for ProjectileMass {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Toml {
            Grams(f64),
            Word(String),
        }
        match Toml::deserialize(d)? {
            Toml::Grams(g) => Ok(ProjectileMass::Grams(g)),
            Toml::Word(w) if w == "fraction" => Ok(ProjectileMass::Fraction),
            Toml::Word(w) if w == "shells" => Ok(ProjectileMass::Shells),
            Toml::Word(w) => Err(serde::de::Error::custom(format!(
                "projectile_mass = \"{w}\": must be \"fraction\", \"shells\" or a mass in g"
            ))),
        }
    }
}

/// Whether the projectile polygons keep their beams to the rest of the disc.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProjectileBeams {
    /// They stay part of the disc \[DEFAULT\].
    Keep,
    /// Beams between projectile and target are removed at t = 0.
    Cut,
}

/// The specimen's shape, cut from the random lattice with a smooth
/// boundary (MODEL §1.3): each crossing cell is clipped by the boundary.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Specimen {
    /// The paper's disc of radius `radius`, cut by the inscribed N_c-gon
    /// \[DEFAULT\].
    #[default]
    Disc,
    /// A ring: the disc of radius `radius` with a concentric hole of radius
    /// `inner_radius`, each cell crossing the hole's circle cut by the chord
    /// between its crossings (the hole is faceted at the cell scale: a chord
    /// of length s, about a and at most about 2a, within s²/(8 r_in) of the
    /// circle).
    Ring,
    /// A `width` × `height` rectangle centred on the origin, sides along
    /// x and y, cut exactly by its four sides.
    Rectangle,
    /// Any outline with holes and notches (`outline`), cut as
    /// [`crate::outline`] says: exactly along straight sides and convex
    /// corners, by chords at reflex corners.
    Polygon,
}

impl Specimen {
    /// The name used in TOML and messages.
    pub fn name(self) -> &'static str {
        match self {
            Specimen::Disc => "disc",
            Specimen::Ring => "ring",
            Specimen::Rectangle => "rectangle",
            Specimen::Polygon => "polygon",
        }
    }

    /// Whether it is the default disc (not written to a configuration
    /// file, so that every disc's file reads as before the key existed).
    pub fn is_disc(&self) -> bool {
        *self == Specimen::Disc
    }
}

/// How the energy E_0 enters the body (MODEL §1.9, §1.15). Each loading's
/// set-up and boundary are one module of [`crate::loading`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Loading {
    /// The paper's: a few polygons at the disc's +x edge are given E_0 as a
    /// velocity along −x \[DEFAULT\].
    Projectile,
    /// The whole disc flies onto a rigid frictionless plate (Behera et al.
    /// 2005): speed `impact_speed` at `impact_angle_deg` to its normal.
    Plate,
    /// Two discs, each its own lattice, collide head-on or at an impact
    /// parameter (Kun & Herrmann 1999): relative speed `collision_speed`.
    Collision,
    /// Every polygon starts with the velocity ε̇ (X − X_c) of a uniform
    /// expansion about the disc's centre of mass: strain rate `strain_rate`.
    Explosion,
    /// A displacement-controlled test between two rigid frictionless
    /// platens, the half-planes left and right of the specimen, which start
    /// on its extreme vertices and close at `platen_speed` each: the
    /// Brazilian test of a disc, the uniaxial compression of a rectangle.
    Platens,
}

impl Loading {
    /// The name used in TOML, summary.json and messages.
    pub fn name(self) -> &'static str {
        match self {
            Loading::Projectile => "projectile",
            Loading::Plate => "plate",
            Loading::Collision => "collision",
            Loading::Explosion => "explosion",
            Loading::Platens => "platens",
        }
    }
}

/// How the platens load the specimen (`platen_mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlatenMode {
    /// The platens press on the specimen from both sides \[DEFAULT\].
    #[default]
    Compression,
    /// The platens hold the polygons of the specimen's two ends (every
    /// polygon with a vertex on its extreme x, glued along x, free across
    /// and in rotation: frictionless grips) and pull them apart.
    Tension,
}

impl PlatenMode {
    /// The name used in TOML and messages.
    pub fn name(self) -> &'static str {
        match self {
            PlatenMode::Compression => "compression",
            PlatenMode::Tension => "tension",
        }
    }
}

/// What a run is given its input by, and what a sweep varies: E_0 itself
/// (`energy`, erg), or the loading's own control parameter, from which E_0
/// follows run by run (the plate's `impact_speed` and the collision's
/// `collision_speed`, cm/s; the explosion's `strain_rate`, 1/s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Control {
    /// `energy` (erg) \[DEFAULT\].
    #[default]
    Energy,
    /// `impact_speed` (cm/s), the plate's.
    ImpactSpeed,
    /// `collision_speed` (cm/s), the collision's.
    CollisionSpeed,
    /// `strain_rate` (1/s), the explosion's.
    StrainRate,
}

impl Control {
    /// The configuration key.
    pub fn key(self) -> &'static str {
        match self {
            Control::Energy => "energy",
            Control::ImpactSpeed => "impact_speed",
            Control::CollisionSpeed => "collision_speed",
            Control::StrainRate => "strain_rate",
        }
    }

    /// Its unit (cgs).
    pub fn unit(self) -> &'static str {
        match self {
            Control::Energy => "erg",
            Control::ImpactSpeed | Control::CollisionSpeed => "cm/s",
            Control::StrainRate => "1/s",
        }
    }

    /// Whether it is `energy` (summary.json leaves the default out).
    pub fn is_energy(&self) -> bool {
        *self == Control::Energy
    }

    /// The control parameter a sweep of `loading` varies by speeds
    /// (`Some(false)`) or by strain rates (`Some(true)`); `None` if the
    /// loading has no such key (the projectile: E_0 only, its speed follows
    /// from its mass).
    pub fn of_loading(loading: Loading, strain_rate: bool) -> Option<Control> {
        match (loading, strain_rate) {
            (Loading::Plate, false) => Some(Control::ImpactSpeed),
            (Loading::Collision, false) => Some(Control::CollisionSpeed),
            (Loading::Explosion, true) => Some(Control::StrainRate),
            _ => None,
        }
    }
}

/// The time step Δt: a fixed value, or `"auto"`, `time_step_safety` × the
/// critical step Δt_crit of the built disc ([`crate::timestep`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TimeStepToml", into = "TimeStepToml")]
pub enum TimeStep {
    /// `time_step_safety` × Δt_crit of the disc as built.
    Auto,
    /// This many seconds.
    Fixed(f64),
}

/// How a [`TimeStep`] is written in TOML: a number (s) or the word `"auto"`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum TimeStepToml {
    Seconds(f64),
    Word(String),
}

impl TryFrom<TimeStepToml> for TimeStep {
    type Error = String;
    fn try_from(t: TimeStepToml) -> Result<TimeStep, String> {
        match t {
            TimeStepToml::Seconds(s) => Ok(TimeStep::Fixed(s)),
            TimeStepToml::Word(w) if w == "auto" => Ok(TimeStep::Auto),
            TimeStepToml::Word(w) => Err(format!(
                "time_step = \"{w}\": must be a number of seconds or \"auto\""
            )),
        }
    }
}

impl From<TimeStep> for TimeStepToml {
    fn from(t: TimeStep) -> TimeStepToml {
        match t {
            TimeStep::Auto => TimeStepToml::Word("auto".into()),
            TimeStep::Fixed(s) => TimeStepToml::Seconds(s),
        }
    }
}

impl fmt::Display for TimeStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimeStep::Auto => write!(f, "\"auto\""),
            TimeStep::Fixed(s) => write!(f, "{s:e}"),
        }
    }
}

/// Every parameter of one run. Units are cgs; angles in radians.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Random seed: lattice points and disc offset derive from it.
    pub seed: u64,
    /// Disc radius R (cm), the ring's outer radius. Paper: 20 and 30. Not
    /// used by a rectangle.
    pub radius: f64,
    /// The specimen: `"disc"` \[DEFAULT\], `"ring"` (keys `radius`,
    /// `inner_radius`) or `"rectangle"` (`width`, `height`).
    #[serde(skip_serializing_if = "Specimen::is_disc")]
    pub specimen: Specimen,
    /// Ring: the hole's radius r_in (cm), in [2a, R − 2a].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inner_radius: Option<f64>,
    /// Rectangle: its width along x (cm), at least 2a.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// Rectangle: its height along y (cm), at least 2a.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Polygon: the outline's rings of vertices [[x, y], …] (cm), the outer
    /// boundary first, then the holes, either orientation (`brittle run
    /// --outline FILE` reads them from GeoJSON). The lattice is generated
    /// about the origin: keep the outline near it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outline: Option<Vec<Vec<[f64; 2]>>>,
    /// Input kinetic energy E_0 (erg): the projectile's, the flying disc's
    /// (½ m_tot v²), the two discs' in their centre-of-mass frame, or the
    /// expansion field's. Paper's E_c for R = 20: 1.6e8. A loading's speed
    /// key (`impact_speed`, `collision_speed`, `strain_rate`), when given,
    /// sets E_0 instead, and this key is then not used.
    pub energy: f64,
    /// How E_0 enters: `"projectile"` \[DEFAULT\], `"plate"`, `"collision"`,
    /// `"explosion"` (MODEL §1.15) or `"platens"` (a quasi-static test: E_0
    /// is the platens' work so far). Each has its keys below; setting one
    /// of another loading's keys is an error.
    pub loading: Loading,
    /// Plate: the disc's speed v (cm/s). Absent: from E_0 = ½ m_tot v².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impact_speed: Option<f64>,
    /// Plate: the angle α (degree) of the disc's velocity to the plate's
    /// normal, in [0, 90): normal speed v cos α, along the plate v sin α
    /// (default 0, a normal impact).
    pub impact_angle_deg: f64,
    /// Plate: the gap (cm) between the disc and the plate at t = 0, ≥ 0
    /// (default 0: the disc's outermost vertex on the plate's line).
    pub plate_offset: f64,
    /// Collision: the relative speed V (cm/s) of the two discs, each moving
    /// along x so that the total momentum is zero.
    /// Absent: from E_0 = ½ μ V², μ the reduced mass of the two discs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collision_speed: Option<f64>,
    /// Collision: the impact parameter b (cm), the offset of the two centres
    /// across the line of motion, in [0, 2R) (default 0, head-on).
    pub impact_parameter: f64,
    /// Collision: the gap (cm) the discs close before their circles touch,
    /// ≥ 0: their centres start √(4R² − b²) + gap apart along x (default
    /// 0: the circles touch at t = 0).
    pub collision_gap: f64,
    /// Explosion: the strain rate ε̇ (1/s) of the initial velocity field
    /// v = ε̇ (X − X_c). Absent: from E_0 = ½ ε̇² Σ m |X − X_c|².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strain_rate: Option<f64>,
    /// Platens: the speed (cm/s) at which each platen moves towards the
    /// other, > 0. Absent: [`DEFAULT_PLATEN_SPEED`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platen_speed: Option<f64>,
    /// Platens: the test ends once the platens' mean force has stayed below
    /// this fraction of its peak for `quiet_time`, after a beam broke, in
    /// (0, 1). Absent: [`DEFAULT_PLATEN_STOP_FRACTION`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platen_stop_fraction: Option<f64>,
    /// Platens: `"compression"` (they press, \[DEFAULT\]) or `"tension"`
    /// (they grip the specimen's end polygons and pull; a rectangle or an
    /// outline, whose ends are flat). Absent: compression.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platen_mode: Option<PlatenMode>,
    /// Simulated time (s). Absent: the stop rule (`min_duration_per_radius`,
    /// `quiet_time`, `max_duration`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Simulated time as a multiple of the specimen's extent R (s/cm): the
    /// run lasts this × R from t = 0, in place of the stop rule, so every
    /// size is read at the same time in units of R (docs/scaling/HISTORY.md, "One
    /// end at every size"). Not with `duration`. Read the resolved length
    /// with [`Config::fixed_duration`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration_per_radius: Option<f64>,
    /// Times at which the run also counts its fragments, as multiples of the
    /// specimen's extent R (s/cm), ascending: summary.json's `observations`
    /// (the fragments at t = each × R, from the beams intact then). A read
    /// of the run, not a change to it; times after the run's end are left out.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub observe_per_radius: Vec<f64>,
    /// Stop rule: the run lasts at least this × R (s/cm); 5e-4 gives 10 ms at
    /// R = 20 cm and 15 ms at R = 30 cm \[DEFAULT\].
    pub min_duration_per_radius: f64,
    /// Stop rule: and until no beam has broken for this long (s). Default 4e-3:
    /// MODEL's \[DEFAULT\] 2e-3 ended 1 of 5 paper runs before its last six
    /// breaks (docs/CALIBRATION.md, "Run length").
    pub quiet_time: f64,
    /// Stop rule: never longer than this (s) [DEFAULT 0.05].
    pub max_duration: f64,
    /// Time step Δt (s), or `"auto"`: `time_step_safety` × Δt_crit, the
    /// Gear corrector's stability bound over the disc's highest natural
    /// frequency ([`crate::timestep`]). Default `"auto"`, shown to change no
    /// result of the paper's study at R = 20 and 30 cm (docs/TIMESTEP.md);
    /// the paper's 1e-7 s is `time_step = 1e-7`.
    pub time_step: TimeStep,
    /// With `time_step = "auto"`: Δt as a multiple of Δt_crit (1), in (0, 4];
    /// absent, the integrator's own ([`Integrator::default_safety`]: 1 for
    /// Gear, 0.375 for Verlet). Above 1 the step exceeds the linear stability
    /// bound of the lattice with every side pressed (a warning says so);
    /// contacts press only where a compressive wave passes, so such steps
    /// can still run. Read it with [`Config::time_step_safety`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_step_safety: Option<f64>,
    /// Time integrator: `"verlet"` (velocity Verlet, the default) or
    /// `"gear"` (the paper's 6-value Gear predictor–corrector). Its
    /// stability bound sets Δt_crit, so `"auto"` follows the choice. A
    /// config.toml of a run or checkpoint without this key was written
    /// before it existed, by a build whose only integrator was Gear, and
    /// means Gear ([`Config::from_written_toml`]).
    pub integrator: Integrator,
    /// The most time steps a run may need, (`duration` or `max_duration`)
    /// / Δt (1) [DEFAULT 1e8]. A configuration that would need more (a
    /// Δt_crit of 1e-22 s from `density = 1e-30`, say: 1e19 steps, a run
    /// that never ends) is refused before it starts, naming `time_step`; raise
    /// this to run it anyway. The largest study run needs ≈ 1e5 steps.
    pub max_steps: f64,
    /// A run stops as blown up (exit status 3) when |energy ledger error|
    /// exceeds this × E_0 (1), checked every few hundred steps.
    pub max_energy_error: f64,
    /// Density ρ (g/cm³). Paper: 5.
    pub density: f64,
    /// Slab thickness h (cm) [DEFAULT 1].
    pub thickness: f64,
    /// Polygon (grain) Young's modulus E_p (dyne/cm²). Paper: 1e10.
    pub grain_modulus: f64,
    /// Beam Young's modulus E_b (dyne/cm²). Paper: 1e9.
    pub beam_modulus: f64,
    /// Failure elongation ε_max (1). Paper: 0.03.
    pub strain_max: f64,
    /// Failure bending angle θ_max (rad). Paper: 1° = 0.017453.
    pub theta_max: f64,
    /// Reading of "ε ≥ 0" in the breaking rule [DEFAULT never].
    pub compression_breaking: CompressionBreaking,
    /// When a beam breaks within its step: `"step-end"` (the step end
    /// nearest the rule's crossing) \[DEFAULT\] or `"crossing"` (at the
    /// crossing, its impulse and energy corrected to it; Verlet only).
    pub break_moment: BreakMoment,
    /// Beam element [DEFAULT euler-bernoulli].
    pub beam_model: BeamModel,
    /// Poisson ratio ν of the beam material, Timoshenko only (1) [DEFAULT 0.25].
    pub poisson_ratio: f64,
    /// Shear correction κ, Timoshenko only (1) [DEFAULT 5/6].
    pub shear_coefficient: f64,
    /// Lattice cell size a (cm) ≈ polygon size [DEFAULT 1].
    pub cell_size: f64,
    /// Lattice disorder ξ in [0, 1] (1) [DEFAULT 1].
    pub disorder: f64,
    /// The circle is cut as a regular polygon with edges ≤ this × a, in [0.1, 1] (1) [DEFAULT 0.25].
    pub cut_edge_fraction: f64,
    /// Cells with area below this × a² are discarded (1) [DEFAULT 0.1].
    pub sliver_fraction: f64,
    /// Voronoi sides shorter than this × a are dropped, no beam (1) [DEFAULT 1e-6].
    pub min_side_fraction: f64,
    /// Normal damping ζ_n, fraction of critical (1). Default: calibrated so
    /// that E_c(R = 20 cm) matches the paper (docs/CALIBRATION.md); MODEL's
    /// \[DEFAULT\] was 0.1.
    pub damping_ratio: f64,
    /// Coulomb friction coefficient μ (1) [DEFAULT 0.3].
    pub friction: f64,
    /// Tangential viscous coefficient γ_t as a multiple of γ_n (1) [DEFAULT 1].
    pub tangential_damping: f64,
    /// Contact forces between bonded polygons. Default `no-friction`, chosen
    /// with the damping in the calibration (docs/CALIBRATION.md); MODEL's
    /// \[DEFAULT\] was `full`.
    pub bonded_contact: BondedContact,
    /// How the overlap of polygons joined by an intact beam is found:
    /// `"bed"` (the penetration integrated along their shared side, first
    /// order in their relative motion, with the exact clip wherever its error
    /// bound exceeds `bonded_overlap_tolerance`; docs/TIMESTEP.md §8)
    /// \[DEFAULT\] or `"clip"` (exact, as any pair; the default until
    /// session 23). A config.toml of a run or checkpoint without this key was
    /// written before it existed, when the clip was the only law, and means
    /// the clip ([`Config::from_written_toml`]).
    pub bonded_overlap: BondedOverlap,
    /// With `bonded_overlap = "bed"`: the bound on the bed's relative error
    /// in each part of a contact force (1), in (0, 0.05] \[DEFAULT 0.01\].
    pub bonded_overlap_tolerance: f64,
    /// How M_p is set: `"fraction"` \[DEFAULT\], `"shells"` or a mass in g.
    /// With a fraction or a mass, the projectile is the centre polygon and
    /// the polygons nearest it (by distance between centres of mass at
    /// t = 0), added while each brings M_p closer to the target; M_p is then
    /// within half a polygon of it. A file that sets `projectile_shells` and
    /// not this key means `"shells"` (files written before this key did).
    pub projectile_mass: ProjectileMass,
    /// With `projectile_mass = "fraction"`: M_p/m_tot (1), in (0, 0.5)
    /// \[CALIBRATED 2.18e-3\].
    pub projectile_mass_fraction: f64,
    /// With `projectile_mass = "shells"`: the centre polygon plus this many
    /// shells of beam neighbours (1), in [0, 10].
    pub projectile_shells: u32,
    /// Projectile velocity direction [DEFAULT parallel].
    pub projectile_velocity: ProjectileVelocity,
    /// Projectile polygons keep or cut their beams to the disc [DEFAULT keep].
    pub projectile_beams: ProjectileBeams,
    /// Neighbour-list skin (cm) [DEFAULT 0.1]: numerics only, no physics.
    pub neighbor_skin: f64,
    /// Breaking off: beams never break (diagnostics and tests).
    pub breaking: bool,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            seed: 1,
            radius: 20.0,
            specimen: Specimen::Disc,
            inner_radius: None,
            width: None,
            height: None,
            outline: None,
            energy: 1.6e8,
            loading: Loading::Projectile,
            impact_speed: None,
            impact_angle_deg: 0.0,
            plate_offset: 0.0,
            collision_speed: None,
            impact_parameter: 0.0,
            collision_gap: 0.0,
            strain_rate: None,
            platen_speed: None,
            platen_stop_fraction: None,
            platen_mode: None,
            duration: None,
            duration_per_radius: None,
            observe_per_radius: Vec::new(),
            min_duration_per_radius: 5e-4,
            quiet_time: 4e-3,
            max_duration: 0.05,
            time_step: TimeStep::Auto,
            time_step_safety: None,
            integrator: Integrator::Verlet,
            max_steps: DEFAULT_MAX_STEPS,
            max_energy_error: 0.02,
            density: 5.0,
            thickness: 1.0,
            grain_modulus: 1e10,
            beam_modulus: 1e9,
            strain_max: 0.03,
            theta_max: 1f64.to_radians(),
            compression_breaking: CompressionBreaking::Never,
            break_moment: BreakMoment::StepEnd,
            beam_model: BeamModel::EulerBernoulli,
            poisson_ratio: 0.25,
            shear_coefficient: 5.0 / 6.0,
            cell_size: 1.0,
            disorder: 1.0,
            cut_edge_fraction: 0.25,
            sliver_fraction: 0.1,
            min_side_fraction: 1e-6,
            damping_ratio: CALIBRATED_DAMPING_RATIO,
            friction: 0.3,
            tangential_damping: 1.0,
            bonded_contact: BondedContact::NoFriction,
            bonded_overlap: BondedOverlap::Bed,
            bonded_overlap_tolerance: DEFAULT_BONDED_OVERLAP_TOLERANCE,
            projectile_mass: ProjectileMass::Fraction,
            projectile_mass_fraction: DEFAULT_PROJECTILE_MASS_FRACTION,
            projectile_shells: 1,
            projectile_velocity: ProjectileVelocity::Parallel,
            projectile_beams: ProjectileBeams::Keep,
            neighbor_skin: 0.1,
            breaking: true,
        }
    }
}

/// A user's mistake in the configuration or on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    /// The key or flag at fault.
    pub key: String,
    /// What was given.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid `{}` = {}: must be {}",
            self.key, self.value, self.allowed
        )
    }
}

impl std::error::Error for ConfigError {}

/// `Ok` if `v` is finite and `ok`, else the error naming `key`, `v` and
/// what is `allowed`.
fn check(key: &str, v: f64, ok: bool, allowed: &str) -> Result<(), ConfigError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(ConfigError {
            key: key.into(),
            value: format!("{v}"),
            allowed: allowed.into(),
        })
    }
}

impl Config {
    /// Parse TOML text; unknown keys and wrong types are errors that name the key
    /// with its line and column.
    pub fn from_toml(text: &str) -> Result<Config, toml::de::Error> {
        let mut cfg: Config = toml::from_str(text)?;
        cfg.read_shells_as_before(&toml::from_str(text)?);
        Ok(cfg)
    }

    /// Parse a config.toml that brittle wrote (a run folder's, a
    /// checkpoint's), like [`Config::from_toml`], with a rule for files from
    /// before a key existed: no `integrator` means Gear, the only integrator
    /// then (the default since is Verlet); no `bonded_overlap` means the
    /// exact clip, the only law then (the default since is the bed). Input a
    /// user writes (`--config`, a plan) takes today's defaults instead.
    pub fn from_written_toml(text: &str) -> Result<Config, toml::de::Error> {
        let mut table: toml::Table = toml::from_str(text)?;
        for d in dated_missing(&table) {
            table.insert(d.key.into(), d.value());
        }
        Config::from_table(table)
    }

    /// The time step's multiple of Δt_crit with `time_step = "auto"`: the
    /// given `time_step_safety`, else the integrator's default.
    pub fn time_step_safety(&self) -> f64 {
        self.time_step_safety
            .unwrap_or(self.integrator.default_safety())
    }

    /// This configuration with every default that depends on another key
    /// written out (`time_step_safety`): two configurations that run alike
    /// resolve alike.
    pub fn resolved(&self) -> Config {
        Config {
            time_step_safety: Some(self.time_step_safety()),
            ..self.clone()
        }
    }

    /// Parse a TOML table (a plan's `[config]`), like [`Config::from_toml`].
    pub fn from_table(table: toml::Table) -> Result<Config, toml::de::Error> {
        let mut cfg: Config = table.clone().try_into()?;
        cfg.read_shells_as_before(&table);
        Ok(cfg)
    }

    /// A file that sets `projectile_shells` but not `projectile_mass` asks
    /// for shells. Every config.toml written before `projectile_mass` took
    /// `"fraction"` as its default is such a file, so it still means the
    /// run it made.
    fn read_shells_as_before(&mut self, table: &toml::Table) {
        if table.contains_key("projectile_shells") && !table.contains_key("projectile_mass") {
            self.projectile_mass = ProjectileMass::Shells;
        }
    }

    /// `self` with one key set to `value` (TOML), or back to its default
    /// with `None`: `brittle run --set KEY=VALUE` and Python's
    /// `brittle.Config(**keys)` both go through here, so a key or a type
    /// is refused with the same words. The rules of a config.toml apply
    /// (unknown keys, types, `projectile_shells` read as before); values
    /// are not checked here ([`Config::validate`]).
    pub fn with_key(
        &self,
        key: &str,
        value: Option<toml::Value>,
    ) -> Result<Config, toml::de::Error> {
        let mut table = toml::Table::try_from(self).expect("a Config always serialises");
        match value {
            Some(v) => {
                table.insert(key.to_string(), v);
            }
            None => {
                let defaults =
                    toml::Table::try_from(Config::default()).expect("a Config always serialises");
                match defaults.get(key) {
                    // The default's own value: `projectile_mass` stays
                    // written, so no old-file reading switches on.
                    Some(v) => {
                        table.insert(key.to_string(), v.clone());
                    }
                    None => {
                        // An optional key unset by default (`duration`), or
                        // no key at all: a probe tells (an unknown key is
                        // refused whatever its value).
                        let mut probe = table.clone();
                        probe.insert(key.to_string(), toml::Value::Table(toml::Table::new()));
                        if let Err(e) = Config::from_table(probe)
                            && e.message().contains("unknown field")
                        {
                            return Err(e);
                        }
                        table.remove(key);
                    }
                }
            }
        }
        Config::from_table(table)
    }

    /// The fully resolved configuration as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a Config always serialises")
    }

    /// Check every value; the first violation is returned (the groups in
    /// this order, each key in its group's order).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let pos = "a finite number > 0";
        check("radius", self.radius, self.radius > 0.0, pos)?;
        check("energy", self.energy, self.energy > 0.0, pos)?;
        self.validate_loading()?;
        self.validate_run_length()?;
        self.validate_material()?;
        self.validate_lattice()?;
        // After the lattice's: the shapes' bounds are in cell sizes.
        self.validate_specimen()?;
        self.validate_contacts()?;
        self.validate_projectile()
    }

    /// The specimen's keys: each shape's own given (and positive, at least
    /// two cells across), no other shape's; a collision only of discs.
    fn validate_specimen(&self) -> Result<(), ConfigError> {
        let a = self.cell_size;
        let foreign = |key: &str, value: f64, of: &str| ConfigError {
            key: key.into(),
            value: value.to_string(),
            allowed: format!(
                "unset for specimen = \"{}\" (a key of specimen = \"{of}\")",
                self.specimen.name()
            ),
        };
        let missing = |key: &str, allowed: String| ConfigError {
            key: key.into(),
            value: "unset".into(),
            allowed,
        };
        if self.specimen != Specimen::Ring
            && let Some(r) = self.inner_radius
        {
            return Err(foreign("inner_radius", r, "ring"));
        }
        if self.specimen != Specimen::Rectangle {
            for (key, v) in [("width", self.width), ("height", self.height)] {
                if let Some(v) = v {
                    return Err(foreign(key, v, "rectangle"));
                }
            }
        }
        if self.specimen != Specimen::Polygon && self.outline.is_some() {
            return Err(ConfigError {
                key: "outline".into(),
                value: "given".into(),
                allowed: format!(
                    "unset for specimen = \"{}\" (a key of specimen = \"polygon\")",
                    self.specimen.name()
                ),
            });
        }
        match self.specimen {
            Specimen::Disc => {}
            Specimen::Polygon => {
                let rings = self.outline.as_ref().ok_or_else(|| {
                    missing(
                        "outline",
                        "rings of vertices [[x, y], …] (cm), the outer one first".into(),
                    )
                })?;
                let outline = crate::outline::Outline::new(rings).map_err(|why| ConfigError {
                    key: "outline".into(),
                    value: format!("{} rings", rings.len()),
                    allowed: why,
                })?;
                let (lo, hi) = outline.bounds();
                let size = (hi - lo).min_element();
                check(
                    "outline",
                    size,
                    size >= 2.0 * a && outline.extent() <= 2000.0 * a,
                    &format!(
                        "an outline at least 2 cell sizes across ({} cm) and within 2000 of them of the origin",
                        2.0 * a
                    ),
                )?;
            }
            Specimen::Ring => {
                let allowed = format!(
                    "a hole's radius in [2 cell_size, radius − 2 cell_size] = [{}, {}] cm",
                    2.0 * a,
                    self.radius - 2.0 * a
                );
                let r = self
                    .inner_radius
                    .ok_or_else(|| missing("inner_radius", allowed.clone()))?;
                check(
                    "inner_radius",
                    r,
                    r >= 2.0 * a && r <= self.radius - 2.0 * a,
                    &allowed,
                )?;
            }
            Specimen::Rectangle => {
                for (key, v) in [("width", self.width), ("height", self.height)] {
                    let allowed = format!(
                        "a length in [2 cell_size, 4000 cell_size] = [{}, {}] cm",
                        2.0 * a,
                        4000.0 * a
                    );
                    let v = v.ok_or_else(|| missing(key, allowed.clone()))?;
                    check(key, v, v >= 2.0 * a && v <= 4000.0 * a, &allowed)?;
                }
            }
        }
        if self.specimen != Specimen::Disc && self.loading == Loading::Collision {
            return Err(ConfigError {
                key: "specimen".into(),
                value: format!("\"{}\"", self.specimen.name()),
                allowed: "\"disc\" with loading = \"collision\" (two discs collide)".into(),
            });
        }
        Ok(())
    }

    /// The specimen's extent (cm): the radius of the smallest circle about
    /// the origin that holds it (a disc's and a ring's R, a rectangle's half
    /// diagonal). The lattice is generated over it, and a run's shortest
    /// duration is `min_duration_per_radius` × it.
    pub fn extent(&self) -> f64 {
        match self.specimen {
            Specimen::Disc | Specimen::Ring => self.radius,
            Specimen::Rectangle => {
                let (w, h) = (self.width.unwrap_or(0.0), self.height.unwrap_or(0.0));
                0.5 * (w * w + h * h).sqrt()
            }
            Specimen::Polygon => self.outline.as_ref().map_or(0.0, |rings| {
                rings
                    .first()
                    .into_iter()
                    .flatten()
                    .map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt())
                    .fold(0.0, f64::max)
            }),
        }
    }

    /// The run's length and step: durations, the time step and its safety,
    /// the step and energy-error limits.
    fn validate_run_length(&self) -> Result<(), ConfigError> {
        let pos = "a finite number > 0";
        let nonneg = "a finite number ≥ 0";
        if let Some(d) = self.duration {
            check("duration", d, d > 0.0, "a finite number of seconds > 0")?;
        }
        if let Some(k) = self.duration_per_radius {
            check(
                "duration_per_radius",
                k,
                k > 0.0,
                "a finite number of seconds per cm > 0",
            )?;
            if self.duration.is_some() {
                return Err(ConfigError {
                    key: "duration_per_radius".into(),
                    value: k.to_string(),
                    allowed: "absent when `duration` is given (the run's length is one or the \
                              other)"
                        .into(),
                });
            }
        }
        for (n, &k) in self.observe_per_radius.iter().enumerate() {
            check(
                "observe_per_radius",
                k,
                k > 0.0 && (n == 0 || k > self.observe_per_radius[n - 1]),
                "finite times per cm > 0 (s/cm), ascending",
            )?;
        }
        // A fixed length is known now: an observation after it would be
        // left out of every run.
        if let (Some(d), Some(&k)) = (self.fixed_duration(), self.observe_per_radius.last())
            && k * self.extent() > d * (1.0 + 1e-12)
        {
            return Err(ConfigError {
                key: "observe_per_radius".into(),
                value: k.to_string(),
                allowed: format!(
                    "times within the run: at most its length over the extent, {:e} s/cm",
                    d / self.extent()
                ),
            });
        }
        check(
            "min_duration_per_radius",
            self.min_duration_per_radius,
            self.min_duration_per_radius >= 0.0,
            nonneg,
        )?;
        check(
            "quiet_time",
            self.quiet_time,
            self.quiet_time >= 0.0,
            nonneg,
        )?;
        check(
            "max_duration",
            self.max_duration,
            self.max_duration > 0.0,
            pos,
        )?;
        if let TimeStep::Fixed(dt) = self.time_step {
            check(
                "time_step",
                dt,
                dt > 0.0 && dt < 1e-3,
                "a finite number of seconds in (0, 1e-3), or \"auto\"",
            )?;
        }
        check(
            "time_step_safety",
            self.time_step_safety(),
            self.time_step_safety() > 0.0 && self.time_step_safety() <= 4.0,
            "in (0, 4]",
        )?;
        check(
            "max_steps",
            self.max_steps,
            self.max_steps >= 1.0,
            "a finite number ≥ 1",
        )?;
        check(
            "max_energy_error",
            self.max_energy_error,
            self.max_energy_error > 0.0,
            pos,
        )?;
        if self.break_moment == BreakMoment::Crossing
            && self.loading == Loading::Platens
            && self.platen_mode == Some(PlatenMode::Tension)
        {
            // A grip's x has no mass to take the impulse back to t_c.
            return Err(ConfigError {
                key: "break_moment".into(),
                value: "\"crossing\"".into(),
                allowed: "\"step-end\" in a tension test (platen_mode = \"tension\": its grips \
                          drive their polygons)"
                    .into(),
            });
        }
        if self.break_moment == BreakMoment::Crossing && self.integrator != Integrator::Verlet {
            return Err(ConfigError {
                key: "break_moment".into(),
                value: "\"crossing\"".into(),
                allowed: format!(
                    "\"step-end\" with integrator = \"{}\" (\"crossing\" is for \"verlet\")",
                    self.integrator.name()
                ),
            });
        }
        Ok(())
    }

    /// The material: density, thickness, moduli, the breaking thresholds,
    /// the beam's Poisson ratio and shear coefficient.
    fn validate_material(&self) -> Result<(), ConfigError> {
        let pos = "a finite number > 0";
        check("density", self.density, self.density > 0.0, pos)?;
        check("thickness", self.thickness, self.thickness > 0.0, pos)?;
        check(
            "grain_modulus",
            self.grain_modulus,
            self.grain_modulus > 0.0,
            pos,
        )?;
        check(
            "beam_modulus",
            self.beam_modulus,
            self.beam_modulus > 0.0,
            pos,
        )?;
        check("strain_max", self.strain_max, self.strain_max > 0.0, pos)?;
        check(
            "theta_max",
            self.theta_max,
            self.theta_max > 0.0 && self.theta_max <= std::f64::consts::PI,
            "an angle in (0, π] rad",
        )?;
        check(
            "poisson_ratio",
            self.poisson_ratio,
            self.poisson_ratio > -1.0 && self.poisson_ratio < 0.5,
            "in (−1, 0.5)",
        )?;
        check(
            "shear_coefficient",
            self.shear_coefficient,
            self.shear_coefficient > 0.0,
            pos,
        )?;
        Ok(())
    }

    /// The lattice: cell size (also against the radius), disorder, and the
    /// cut of the boundary.
    fn validate_lattice(&self) -> Result<(), ConfigError> {
        let pos = "a finite number > 0";
        check("cell_size", self.cell_size, self.cell_size > 0.0, pos)?;
        if matches!(self.specimen, Specimen::Disc | Specimen::Ring) {
            check(
                "cell_size",
                self.cell_size,
                self.radius / self.cell_size >= 2.0 && self.radius / self.cell_size <= 2000.0,
                "between radius/2000 and radius/2",
            )?;
        }
        check(
            "disorder",
            self.disorder,
            (0.0..=1.0).contains(&self.disorder),
            "in [0, 1]",
        )?;
        check(
            "cut_edge_fraction",
            self.cut_edge_fraction,
            // Finer cuts give surface polygons more vertices than the overlap
            // kernel holds (geometry::MAX_VERTS = 32).
            self.cut_edge_fraction >= 0.1 && self.cut_edge_fraction <= 1.0,
            "in [0.1, 1]",
        )?;
        check(
            "sliver_fraction",
            self.sliver_fraction,
            (0.0..1.0).contains(&self.sliver_fraction),
            "in [0, 1)",
        )?;
        check(
            "min_side_fraction",
            self.min_side_fraction,
            self.min_side_fraction > 0.0 && self.min_side_fraction < 0.1,
            "in (0, 0.1)",
        )?;
        Ok(())
    }

    /// The contacts: damping, friction, the bonded-side law's tolerance and
    /// the neighbour skin.
    fn validate_contacts(&self) -> Result<(), ConfigError> {
        let nonneg = "a finite number ≥ 0";
        check(
            "damping_ratio",
            self.damping_ratio,
            self.damping_ratio >= 0.0,
            nonneg,
        )?;
        check("friction", self.friction, self.friction >= 0.0, nonneg)?;
        check(
            "tangential_damping",
            self.tangential_damping,
            self.tangential_damping >= 0.0,
            nonneg,
        )?;
        check(
            "bonded_overlap_tolerance",
            self.bonded_overlap_tolerance,
            self.bonded_overlap_tolerance > 0.0 && self.bonded_overlap_tolerance <= 0.05,
            "in (0, 0.05]",
        )?;
        check(
            "neighbor_skin",
            self.neighbor_skin,
            self.neighbor_skin > 0.0 && self.neighbor_skin <= self.cell_size,
            "in (0, cell_size] cm",
        )?;
        Ok(())
    }

    /// The projectile's mass and shells.
    fn validate_projectile(&self) -> Result<(), ConfigError> {
        if let ProjectileMass::Grams(m) = self.projectile_mass {
            check("projectile_mass", m, m > 0.0, "a finite mass in g > 0")?;
        }
        check(
            "projectile_mass_fraction",
            self.projectile_mass_fraction,
            self.projectile_mass_fraction > 0.0 && self.projectile_mass_fraction < 0.5,
            "a share of the disc's mass in (0, 0.5)",
        )?;
        if self.projectile_shells != 1 && self.projectile_mass != ProjectileMass::Shells {
            return Err(ConfigError {
                key: "projectile_shells".into(),
                value: self.projectile_shells.to_string(),
                allowed: format!(
                    "left at 1 unless projectile_mass = \"shells\" (it is {})",
                    toml::Value::try_from(self.projectile_mass)
                        .map(|v| v.to_string())
                        .unwrap_or_default()
                ),
            });
        }
        if self.projectile_shells > 10 {
            return Err(ConfigError {
                key: "projectile_shells".into(),
                value: self.projectile_shells.to_string(),
                allowed: "an integer in [0, 10]".into(),
            });
        }
        Ok(())
    }

    /// Each platen's speed (cm/s): `platen_speed` or its default.
    pub fn platen_speed(&self) -> f64 {
        self.platen_speed.unwrap_or(DEFAULT_PLATEN_SPEED)
    }

    /// `platen_mode` or its default, compression.
    pub fn platen_mode(&self) -> PlatenMode {
        self.platen_mode.unwrap_or_default()
    }

    /// `platen_stop_fraction` or its default (1).
    pub fn platen_stop_fraction(&self) -> f64 {
        self.platen_stop_fraction
            .unwrap_or(DEFAULT_PLATEN_STOP_FRACTION)
    }

    /// What this configuration gives its input by, with the value: `energy`,
    /// or the loading's speed key when it is set (it, not `energy`, then
    /// sets E_0).
    pub fn control(&self) -> (Control, f64) {
        let given = match self.loading {
            Loading::Plate => self.impact_speed.map(|v| (Control::ImpactSpeed, v)),
            Loading::Collision => self.collision_speed.map(|v| (Control::CollisionSpeed, v)),
            Loading::Explosion => self.strain_rate.map(|v| (Control::StrainRate, v)),
            Loading::Projectile | Loading::Platens => None,
        };
        given.unwrap_or((Control::Energy, self.energy))
    }

    /// The same configuration given `value` of `control` instead (the
    /// loading's speed key set, or `energy`).
    pub fn with_control(&self, control: Control, value: f64) -> Config {
        let mut cfg = self.clone();
        match control {
            Control::Energy => cfg.energy = value,
            Control::ImpactSpeed => cfg.impact_speed = Some(value),
            Control::CollisionSpeed => cfg.collision_speed = Some(value),
            Control::StrainRate => cfg.strain_rate = Some(value),
        }
        cfg
    }

    /// The loading's own keys: none of another loading's set, and in range.
    fn validate_loading(&self) -> Result<(), ConfigError> {
        self.refuse_other_loadings_keys()?;
        self.check_loading_values()
    }

    /// None of another loading's keys is set (a key is set when it differs
    /// from its default).
    fn refuse_other_loadings_keys(&self) -> Result<(), ConfigError> {
        let d = Config::default();
        let owned: [(&str, Loading, bool); 15] = [
            ("platen_mode", Loading::Platens, self.platen_mode.is_some()),
            (
                "platen_speed",
                Loading::Platens,
                self.platen_speed.is_some(),
            ),
            (
                "platen_stop_fraction",
                Loading::Platens,
                self.platen_stop_fraction.is_some(),
            ),
            ("impact_speed", Loading::Plate, self.impact_speed.is_some()),
            (
                "impact_angle_deg",
                Loading::Plate,
                self.impact_angle_deg != d.impact_angle_deg,
            ),
            (
                "plate_offset",
                Loading::Plate,
                self.plate_offset != d.plate_offset,
            ),
            (
                "collision_speed",
                Loading::Collision,
                self.collision_speed.is_some(),
            ),
            (
                "impact_parameter",
                Loading::Collision,
                self.impact_parameter != d.impact_parameter,
            ),
            (
                "collision_gap",
                Loading::Collision,
                self.collision_gap != d.collision_gap,
            ),
            (
                "strain_rate",
                Loading::Explosion,
                self.strain_rate.is_some(),
            ),
            (
                "projectile_mass",
                Loading::Projectile,
                self.projectile_mass != d.projectile_mass,
            ),
            (
                "projectile_mass_fraction",
                Loading::Projectile,
                self.projectile_mass_fraction != d.projectile_mass_fraction,
            ),
            (
                "projectile_shells",
                Loading::Projectile,
                self.projectile_shells != d.projectile_shells,
            ),
            (
                "projectile_velocity",
                Loading::Projectile,
                self.projectile_velocity != d.projectile_velocity,
            ),
            (
                "projectile_beams",
                Loading::Projectile,
                self.projectile_beams != d.projectile_beams,
            ),
        ];
        if let Some((key, owner, _)) = owned
            .iter()
            .find(|(_, owner, set)| *set && *owner != self.loading)
        {
            // The value as the user wrote it in TOML.
            let value = toml::Value::try_from(self.clone())
                .ok()
                .and_then(|t| t.get(key).map(|v| v.to_string()))
                .unwrap_or_default();
            let rule = if *owner == Loading::Projectile {
                "left at its default"
            } else {
                "left out"
            };
            return Err(ConfigError {
                key: (*key).into(),
                value,
                allowed: format!(
                    "{rule} unless loading = \"{}\" (it is \"{}\")",
                    owner.name(),
                    self.loading.name()
                ),
            });
        }
        Ok(())
    }

    /// `energy` where the loading takes its input otherwise, and the
    /// loading's values in range.
    fn check_loading_values(&self) -> Result<(), ConfigError> {
        let d = Config::default();
        // A speed key sets E_0: `energy` then stays at its default, unused.
        let (control, _) = self.control();
        if !control.is_energy() && self.energy != d.energy {
            let key = control.key();
            return Err(ConfigError {
                key: "energy".into(),
                value: self.energy.to_string(),
                allowed: format!(
                    "left at its default when {key} is given (E_0 follows from {key})"
                ),
            });
        }
        // A platen test's input is the platens' work, not a given E_0.
        if self.loading == Loading::Platens && self.energy != d.energy {
            return Err(ConfigError {
                key: "energy".into(),
                value: self.energy.to_string(),
                allowed: "left at its default under loading = \"platens\" (the input is the \
                          platens' work; platen_speed sets the test)"
                    .into(),
            });
        }
        if self.platen_mode() == PlatenMode::Tension
            && matches!(self.specimen, Specimen::Disc | Specimen::Ring)
        {
            return Err(ConfigError {
                key: "platen_mode".into(),
                value: "\"tension\"".into(),
                allowed: format!(
                    "\"compression\" for a {} (its ends are single polygons: grips need the flat \
                     ends of a rectangle or an outline)",
                    self.specimen.name()
                ),
            });
        }
        let speed = "a finite speed in cm/s > 0";
        if let Some(v) = self.impact_speed {
            check("impact_speed", v, v > 0.0, speed)?;
        }
        if let Some(v) = self.collision_speed {
            check("collision_speed", v, v > 0.0, speed)?;
        }
        if let Some(v) = self.strain_rate {
            check("strain_rate", v, v > 0.0, "a finite strain rate in 1/s > 0")?;
        }
        if let Some(v) = self.platen_speed {
            check("platen_speed", v, v > 0.0, speed)?;
        }
        if let Some(v) = self.platen_stop_fraction {
            check(
                "platen_stop_fraction",
                v,
                v > 0.0 && v < 1.0,
                "a fraction in (0, 1)",
            )?;
        }
        let a = self.impact_angle_deg;
        check(
            "impact_angle_deg",
            a,
            (0.0..90.0).contains(&a),
            "an angle in degrees in [0, 90)",
        )?;
        let o = self.plate_offset;
        check("plate_offset", o, o >= 0.0, "a finite gap in cm ≥ 0")?;
        let g = self.collision_gap;
        check("collision_gap", g, g >= 0.0, "a finite gap in cm ≥ 0")?;
        let b = self.impact_parameter;
        check(
            "impact_parameter",
            b,
            b >= 0.0 && b < 2.0 * self.radius,
            &format!(
                "an offset in cm in [0, 2 radius) = [0, {})",
                2.0 * self.radius
            ),
        )
    }

    /// The stop rule's least duration (s): `min_duration_per_radius` × the
    /// specimen's extent, counted from the moment the impact can begin.
    pub fn least_duration(&self) -> f64 {
        self.min_duration_per_radius * self.extent()
    }

    /// Whether a run of this configuration at `time` (s), stepping by `dt`
    /// (s), is over by the stop rule's cap: at `max_duration` − Δt/2, the
    /// test [`crate::sim::Simulation::finished`] makes (never under a fixed
    /// `duration`).
    pub fn reached_cap(&self, time: f64, dt: f64) -> bool {
        self.fixed_duration().is_none() && time >= self.max_duration - 0.5 * dt
    }

    /// The run's fixed length (s), if it has one: `duration`, or
    /// `duration_per_radius` × the specimen's extent; `None` under the stop
    /// rule.
    pub fn fixed_duration(&self) -> Option<f64> {
        self.duration
            .or(self.duration_per_radius.map(|k| k * self.extent()))
    }

    /// The times (s) of `observe_per_radius`: each × the specimen's extent.
    pub fn observation_times(&self) -> Vec<f64> {
        self.observe_per_radius
            .iter()
            .map(|k| k * self.extent())
            .collect()
    }

    /// Simulated time the run will last at least (s): `duration`, or the stop
    /// rule's minimum. For progress estimates.
    pub fn planned_duration(&self) -> f64 {
        self.fixed_duration().unwrap_or(
            self.least_duration()
                .max(self.quiet_time)
                .min(self.max_duration),
        )
    }

    /// Timoshenko shear parameter Φ = 12 E_b I_b /(κ G_b A_b l_0²) for a beam of
    /// width d and length l_0 (1); 0 for Euler–Bernoulli.
    pub fn beam_phi(&self, width: f64, l0: f64) -> f64 {
        match self.beam_model {
            BeamModel::EulerBernoulli => 0.0,
            BeamModel::Timoshenko => {
                // I_b/A_b = d²/12, so Φ = E_b d² /(κ G_b l_0²).
                let g = self.beam_modulus / (2.0 * (1.0 + self.poisson_ratio));
                self.beam_modulus * width * width / (self.shear_coefficient * g * l0 * l0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_round_trip() {
        let c = Config::default();
        c.validate().unwrap();
        assert_eq!(Config::from_toml(&c.to_toml()).unwrap(), c);
    }

    #[test]
    fn optional_keys_are_left_out_when_absent_and_round_trip_when_set() {
        // A default config.toml has no `duration`: runs made before it
        // existed have the same file, so a sweep folder's runs still match
        // its configuration (sweep::refuse_foreign_runs).
        let text = Config::default().to_toml();
        assert!(!text.contains("\nduration"));
        for projectile_mass in [
            ProjectileMass::Grams(30.0),
            ProjectileMass::Shells,
            ProjectileMass::Fraction,
        ] {
            let c = Config {
                projectile_mass,
                duration: Some(1e-3),
                ..Config::default()
            };
            assert_eq!(Config::from_toml(&c.to_toml()).unwrap(), c);
        }
    }

    /// A disc's file names no specimen key (so runs made before them match
    /// their sweep's configuration byte for byte); a ring's and a
    /// rectangle's round-trip; each shape needs its keys, refuses another
    /// shape's and a collision, naming the key.
    #[test]
    fn specimens_and_their_keys() {
        let text = Config::default().to_toml();
        for key in ["specimen", "inner_radius", "width", "height"] {
            assert!(!text.contains(key), "{key} in {text}");
        }
        let ring = Config {
            specimen: Specimen::Ring,
            inner_radius: Some(5.0),
            ..Config::default()
        };
        let rectangle = Config {
            specimen: Specimen::Rectangle,
            width: Some(30.0),
            height: Some(10.0),
            ..Config::default()
        };
        for c in [&ring, &rectangle] {
            c.validate().unwrap();
            assert_eq!(&Config::from_toml(&c.to_toml()).unwrap(), c);
        }
        assert_eq!(rectangle.extent(), 0.5 * 1000f64.sqrt());
        assert_eq!(ring.extent(), ring.radius);
        let refused = [
            (
                Config {
                    inner_radius: None,
                    ..ring.clone()
                },
                "inner_radius",
            ),
            (
                Config {
                    inner_radius: Some(19.5),
                    ..ring.clone()
                },
                "inner_radius",
            ),
            (
                Config {
                    inner_radius: Some(1.0),
                    ..ring.clone()
                },
                "inner_radius",
            ),
            (
                Config {
                    height: None,
                    ..rectangle.clone()
                },
                "height",
            ),
            (
                Config {
                    width: Some(1.0),
                    ..rectangle.clone()
                },
                "width",
            ),
            (
                Config {
                    width: Some(3.0),
                    ..Config::default()
                },
                "width",
            ),
            (
                Config {
                    inner_radius: Some(3.0),
                    ..rectangle.clone()
                },
                "inner_radius",
            ),
            (
                Config {
                    loading: Loading::Collision,
                    ..ring.clone()
                },
                "specimen",
            ),
        ];
        for (c, key) in refused {
            assert_eq!(c.validate().unwrap_err().key, key, "{c:?}");
        }
        // A polygon: its rings round-trip through TOML; none, a crossing
        // ring, or rings on a disc are refused naming `outline`.
        let square = vec![[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]];
        let polygon = Config {
            specimen: Specimen::Polygon,
            outline: Some(vec![square.clone()]),
            ..Config::default()
        };
        polygon.validate().unwrap();
        assert_eq!(Config::from_toml(&polygon.to_toml()).unwrap(), polygon);
        assert!((polygon.extent() - 50f64.sqrt()).abs() < 1e-12);
        for c in [
            Config {
                outline: None,
                ..polygon.clone()
            },
            Config {
                outline: Some(vec![vec![[0.0, 0.0], [4.0, 2.0], [4.0, 0.0], [0.0, 3.0]]]),
                ..polygon.clone()
            },
            Config {
                outline: Some(vec![square]),
                ..Config::default()
            },
        ] {
            assert_eq!(c.validate().unwrap_err().key, "outline", "{c:?}");
        }
    }

    #[test]
    fn type_errors_are_in_a_users_words() {
        let message = |k: &str, v: toml::Value| {
            plain_words(
                Config::default()
                    .with_key(k, Some(v))
                    .unwrap_err()
                    .message(),
            )
        };
        assert_eq!(
            message("radius", "big".into()),
            "invalid type: string \"big\", expected a number"
        );
        assert!(message("seed", (-1).into()).ends_with("expected a whole number ≥ 0"));
        assert!(message("breaking", 3.into()).ends_with("expected true or false"));
    }

    #[test]
    fn a_file_from_before_projectile_mass_still_means_shells() {
        // An old config.toml: `projectile_shells`, no `projectile_mass`.
        let old = "radius = 30.0\nprojectile_shells = 1\n";
        assert_eq!(
            Config::from_toml(old).unwrap().projectile_mass,
            ProjectileMass::Shells
        );
        let table: toml::Table = toml::from_str(old).unwrap();
        assert_eq!(
            Config::from_table(table).unwrap().projectile_mass,
            ProjectileMass::Shells
        );
        // A file with neither key takes the default, a fraction of m_tot.
        assert_eq!(
            Config::from_toml("radius = 30.0").unwrap().projectile_mass,
            ProjectileMass::Fraction
        );
        // Both keys: `projectile_mass` decides.
        let both = "projectile_shells = 1\nprojectile_mass = 12.5\n";
        assert_eq!(
            Config::from_toml(both).unwrap().projectile_mass,
            ProjectileMass::Grams(12.5)
        );
        let e = Config::from_toml("projectile_mass = \"heavy\"").unwrap_err();
        assert!(
            e.to_string()
                .contains("\"fraction\", \"shells\" or a mass in g"),
            "{e}"
        );
    }

    #[test]
    fn shells_other_than_one_need_projectile_mass_shells() {
        let c = Config {
            projectile_shells: 2,
            ..Config::default()
        };
        let e = c.validate().unwrap_err();
        assert_eq!(e.key, "projectile_shells");
        assert!(e.allowed.contains("\"fraction\""), "{}", e.allowed);
        Config {
            projectile_mass: ProjectileMass::Shells,
            ..c
        }
        .validate()
        .unwrap();
        for bad in [0.0, 0.5, -1e-3, f64::NAN] {
            let c = Config {
                projectile_mass_fraction: bad,
                ..Config::default()
            };
            assert_eq!(c.validate().unwrap_err().key, "projectile_mass_fraction");
        }
    }

    /// `None` is the key's default, also for a key the old-file rule
    /// reads (`projectile_mass`), and an unknown key is refused with it too.
    #[test]
    fn a_key_set_to_none_is_its_default() {
        let c = Config::default()
            .with_key("projectile_mass", Some("shells".into()))
            .unwrap()
            .with_key("duration", Some(1e-3.into()))
            .unwrap();
        let back = c
            .with_key("projectile_mass", None)
            .unwrap()
            .with_key("duration", None)
            .unwrap();
        assert_eq!(back, Config::default());
        let e = c.with_key("radus", None).unwrap_err();
        assert!(e.message().contains("unknown field `radus`"), "{e}");
    }

    #[test]
    fn unknown_key_is_named() {
        let e = Config::from_toml("radus = 3.0").unwrap_err().to_string();
        assert!(e.contains("radus"), "{e}");
    }

    #[test]
    fn wrong_type_is_named() {
        let e = Config::from_toml("radius = \"big\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("radius"), "{e}");
    }

    #[test]
    fn finest_cut_still_fits_the_overlap_kernel() {
        // The finest allowed cut: every surface polygon within MAX_VERTS.
        let c = Config {
            radius: 8.0,
            cut_edge_fraction: 0.1,
            ..Config::default()
        };
        c.validate().unwrap();
        let lat = crate::lattice::Lattice::generate(&c);
        let most = lat
            .cells
            .iter()
            .map(|c| c.polygon.verts.len())
            .max()
            .unwrap();
        assert!(most <= crate::geometry::MAX_VERTS, "{most} vertices");
        let too_fine = Config {
            cut_edge_fraction: 0.05,
            ..Config::default()
        };
        assert_eq!(too_fine.validate().unwrap_err().key, "cut_edge_fraction");
    }

    #[test]
    fn negative_radius_is_named() {
        let c = Config {
            radius: -1.0,
            ..Config::default()
        };
        assert_eq!(c.validate().unwrap_err().key, "radius");
    }

    #[test]
    fn timoshenko_phi_for_hexagon_like_cell() {
        // MODEL §1.5: d/l ≈ 0.58 gives Φ ≈ 1.0 with ν = 0.25, κ = 5/6.
        let c = Config {
            beam_model: BeamModel::Timoshenko,
            ..Config::default()
        };
        let phi = c.beam_phi(0.58, 1.0);
        assert!((phi - 12.0 * 0.58f64.powi(2) / (12.0 * (5.0 / 6.0) / 2.5)).abs() < 1e-12);
        assert!((phi - 1.0).abs() < 0.05, "{phi}");
    }

    /// `"crossing"` is Verlet's alone, and not for a tension test's grips;
    /// a file without the key means the step end.
    #[test]
    fn break_moment_crossing_is_for_verlet() {
        let d = Config::default();
        assert_eq!(d.break_moment, BreakMoment::StepEnd);
        let crossing = d.with_key("break_moment", Some("crossing".into())).unwrap();
        assert_eq!(crossing.break_moment, BreakMoment::Crossing);
        assert!(crossing.validate().is_ok());
        let gear = crossing
            .with_key("integrator", Some("gear".into()))
            .unwrap();
        let e = gear.validate().unwrap_err();
        assert_eq!(e.key, "break_moment");
        assert!(e.allowed.contains("\"verlet\""), "{e}");
        // Absent from a written file (every one before it existed): the
        // step end, what those runs did.
        let old = "integrator = \"verlet\"\n";
        assert_eq!(
            Config::from_written_toml(old).unwrap().break_moment,
            BreakMoment::StepEnd
        );
        let tension = crossing
            .with_key("loading", Some("platens".into()))
            .and_then(|c| c.with_key("platen_mode", Some("tension".into())))
            .and_then(|c| c.with_key("specimen", Some("rectangle".into())))
            .and_then(|c| c.with_key("width", Some(20.0.into())))
            .and_then(|c| c.with_key("height", Some(10.0.into())))
            .unwrap();
        assert!(
            tension
                .with_key("break_moment", None)
                .unwrap()
                .validate()
                .is_ok()
        );
        assert_eq!(tension.validate().unwrap_err().key, "break_moment");
    }

    /// Verlet is the default, at its own safety; Gear named alone takes
    /// Gear's; a written config.toml without `integrator` (every file from
    /// before it existed) is Gear's, one a user writes today's default.
    #[test]
    fn the_integrator_and_its_default_step() {
        let d = Config::default();
        assert_eq!(
            (d.integrator, d.time_step_safety()),
            (Integrator::Verlet, 0.375)
        );
        let gear = d.with_key("integrator", Some("gear".into())).unwrap();
        assert_eq!(gear.time_step_safety(), 1.0);
        let given = gear.with_key("time_step_safety", Some(0.5.into())).unwrap();
        assert_eq!(given.time_step_safety(), 0.5);
        let back = given.with_key("time_step_safety", None).unwrap();
        assert_eq!(back.time_step_safety, None);
        // Unset, the key is not written, and reads back unset.
        assert!(!d.to_toml().contains("time_step_safety"));
        assert_eq!(Config::from_toml(&d.to_toml()).unwrap(), d);
        let old = "radius = 10.0\ntime_step = \"auto\"\ntime_step_safety = 1.0\n";
        assert_eq!(
            Config::from_written_toml(old).unwrap().integrator,
            Integrator::Gear
        );
        assert_eq!(
            Config::from_toml(old).unwrap().integrator,
            Integrator::Verlet
        );
        let named = "integrator = \"verlet\"\n";
        assert_eq!(
            Config::from_written_toml(named).unwrap().integrator,
            Integrator::Verlet
        );
        // Resolved alike when they run alike.
        assert_eq!(
            d.resolved(),
            given
                .with_key("integrator", Some("verlet".into()))
                .unwrap()
                .with_key("time_step_safety", Some(0.375.into()))
                .unwrap()
                .resolved()
        );
        assert_ne!(d.resolved(), gear.resolved());
    }

    /// A written Verlet file without `time_step_safety` is from before
    /// session 24, when Verlet's default was 0.25 (TIMESTEP §12); a Gear
    /// file's step did not change; input a user writes takes today's.
    #[test]
    fn a_written_verlet_file_without_its_safety_is_dated() {
        let verlet = "integrator = \"verlet\"\nbonded_overlap = \"bed\"\n";
        assert_eq!(
            Config::from_written_toml(verlet)
                .unwrap()
                .time_step_safety(),
            0.25
        );
        assert_eq!(Config::from_toml(verlet).unwrap().time_step_safety(), 0.375);
        let gear = "integrator = \"gear\"\nbonded_overlap = \"clip\"\n";
        assert_eq!(
            Config::from_written_toml(gear).unwrap().time_step_safety(),
            1.0
        );
        assert!(undated_keys(gear).is_empty());
        let named = "integrator = \"verlet\"\nbonded_overlap = \"bed\"\ntime_step_safety = 0.375\n";
        assert_eq!(
            Config::from_written_toml(named).unwrap().time_step_safety(),
            0.375
        );
        // Not noted for input: a configuration of today leaves it unset.
        assert!(undated_keys(verlet).is_empty());
        assert!(undated_keys(&Config::default().to_toml()).is_empty());
    }
}
