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

/// Default normal damping ζ_n: the value that puts E_c(R = 20 cm) within 10%
/// of the paper's 1.6·10⁸ erg with `bonded_contact = "no-friction"` (the
/// five-seed sweeps of docs/CALIBRATION.md). MODEL.md's \[DEFAULT\] was 0.1,
/// which leaves the disc merely damaged at the paper's E_c.
pub const CALIBRATED_DAMPING_RATIO: f64 = 0.002;

/// Default `time_step_safety`: `time_step = "auto"` takes Δt_crit itself,
/// the linear stability bound of the lattice with every side pressed. At it
/// the paper's study gives the same results as at 1e-7 s, run by run
/// (docs/TIMESTEP.md), in a twelfth of the time.
pub const DEFAULT_TIME_STEP_SAFETY: f64 = 1.0;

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

/// Direction of the projectile polygons' initial velocity (MODEL §1.9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProjectileVelocity {
    /// All along −x \[DEFAULT\].
    Parallel,
    /// Each aimed at the disc centre.
    Radial,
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
    /// Disc radius R (cm). Paper: 20 and 30.
    pub radius: f64,
    /// Projectile kinetic energy E_0 (erg). Paper's E_c for R = 20: 1.6e8.
    pub energy: f64,
    /// Simulated time (s). Absent: the stop rule (`min_duration_per_radius`,
    /// `quiet_time`, `max_duration`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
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
    /// With `time_step = "auto"`: Δt as a multiple of Δt_crit (1), in (0, 4].
    /// Above 1 the step exceeds the linear stability bound of the lattice
    /// with every side pressed (a warning says so); contacts press only
    /// where a compressive wave passes, so such steps can still run.
    pub time_step_safety: f64,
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
    /// Projectile: the centre polygon plus this many shells of beam neighbours [DEFAULT 1].
    pub projectile_shells: u32,
    /// Projectile by mass M_p (g), instead of by shells: the centre polygon
    /// and the polygons nearest it (by distance between centres of mass at
    /// t = 0), added while each brings the mass closer to this value. Absent:
    /// `projectile_shells` decides. The shells' M_p follows the lattice (at
    /// R = 20 cm, 6–20 g over seeds); a mass holds it within half a polygon.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub projectile_mass: Option<f64>,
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
            energy: 1.6e8,
            duration: None,
            min_duration_per_radius: 5e-4,
            quiet_time: 4e-3,
            max_duration: 0.05,
            time_step: TimeStep::Auto,
            time_step_safety: DEFAULT_TIME_STEP_SAFETY,
            max_energy_error: 0.02,
            density: 5.0,
            thickness: 1.0,
            grain_modulus: 1e10,
            beam_modulus: 1e9,
            strain_max: 0.03,
            theta_max: 1f64.to_radians(),
            compression_breaking: CompressionBreaking::Never,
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
            projectile_shells: 1,
            projectile_mass: None,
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

impl Config {
    /// Parse TOML text; unknown keys and wrong types are errors that name the key
    /// with its line and column.
    pub fn from_toml(text: &str) -> Result<Config, toml::de::Error> {
        toml::from_str(text)
    }

    /// The fully resolved configuration as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a Config always serialises")
    }

    /// Check every value; the first violation is returned.
    pub fn validate(&self) -> Result<(), ConfigError> {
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
        let pos = "a finite number > 0";
        let nonneg = "a finite number ≥ 0";
        check("radius", self.radius, self.radius > 0.0, pos)?;
        check("energy", self.energy, self.energy > 0.0, pos)?;
        if let Some(d) = self.duration {
            check("duration", d, d > 0.0, "a finite number of seconds > 0")?;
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
            self.time_step_safety,
            self.time_step_safety > 0.0 && self.time_step_safety <= 4.0,
            "in (0, 4]",
        )?;
        check(
            "max_energy_error",
            self.max_energy_error,
            self.max_energy_error > 0.0,
            pos,
        )?;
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
        check("cell_size", self.cell_size, self.cell_size > 0.0, pos)?;
        check(
            "cell_size",
            self.cell_size,
            self.radius / self.cell_size >= 2.0 && self.radius / self.cell_size <= 2000.0,
            "between radius/2000 and radius/2",
        )?;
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
            "neighbor_skin",
            self.neighbor_skin,
            self.neighbor_skin > 0.0 && self.neighbor_skin <= self.cell_size,
            "in (0, cell_size] cm",
        )?;
        if let Some(m) = self.projectile_mass {
            check("projectile_mass", m, m > 0.0, "a finite mass in g > 0")?;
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

    /// Simulated time the run will last at least (s): `duration`, or the stop
    /// rule's minimum. For progress estimates.
    pub fn planned_duration(&self) -> f64 {
        self.duration.unwrap_or(
            (self.min_duration_per_radius * self.radius)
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
        // A default config.toml has no `projectile_mass` or `duration`: runs
        // made before they existed have the same file, so a sweep folder's
        // runs still match its configuration (sweep::refuse_foreign_runs).
        let text = Config::default().to_toml();
        assert!(!text.contains("projectile_mass") && !text.contains("\nduration"));
        let c = Config {
            projectile_mass: Some(30.0),
            duration: Some(1e-3),
            ..Config::default()
        };
        assert_eq!(Config::from_toml(&c.to_toml()).unwrap(), c);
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
}
