//! `brittle material`: the lattice of a configuration as an elastic
//! material, over seeds ([`brittle_core::material`] on each seed's
//! specimen as built at t = 0), with 95% bootstrap intervals of the mean.

use crate::analysis::Interval;
use crate::analysis::stats;
use crate::config::{Config, ConfigError, Specimen};
use crate::run::RunError;
use brittle_core::beam::Beams;
use brittle_core::bodies::Bodies;
use brittle_core::lattice::Lattice;
use brittle_core::material::{ElasticConstants, Sides, elastic_constants};
use rayon::prelude::*;
use serde::Serialize;

/// Bootstrap resamples of the seeds for each interval.
pub const RESAMPLES: usize = 2000;

/// One seed's specimen.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeedMaterial {
    /// The seed.
    pub seed: u64,
    /// Polygons.
    pub polygons: usize,
    /// Beams.
    pub beams: usize,
    /// Beams only (tension, shear).
    pub open: ElasticConstants,
    /// Beams and every side's contact bed (all-round compression).
    pub pressed: ElasticConstants,
}

/// The mean over seeds of each constant, with its interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeanConstants {
    /// E (Ba).
    pub young: Interval,
    /// ν (1).
    pub poisson: Interval,
    /// μ (Ba).
    pub shear: Interval,
    /// K (Ba).
    pub bulk: Interval,
    /// Zener ratio (1).
    pub zener: Interval,
    /// P-wave speed (cm/s).
    pub p_wave_speed: Interval,
    /// S-wave speed (cm/s).
    pub s_wave_speed: Interval,
}

/// The material of a configuration over seeds (`material.json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Material {
    /// The specimen: `disc`, `rectangle` or `polygon` (a convex one).
    pub specimen: &'static str,
    /// The disc's radius R (cm), the rectangle's width and height, nothing
    /// for a polygon (its outline is the configuration's).
    pub size: Vec<f64>,
    /// Cell size a (cm).
    pub cell_size: f64,
    /// Disorder ξ (1).
    pub disorder: f64,
    /// Beam modulus E_b (Ba).
    pub beam_modulus: f64,
    /// Contact modulus E_p (Ba).
    pub grain_modulus: f64,
    /// Density ρ (g/cm³).
    pub density: f64,
    /// Per seed.
    pub seeds: Vec<SeedMaterial>,
    /// Means over seeds, sides open.
    pub open: MeanConstants,
    /// Means over seeds, sides pressed.
    pub pressed: MeanConstants,
}

/// The mean of `f` over `seeds` with its 95% bootstrap interval.
fn mean_of(seeds: &[SeedMaterial], f: impl Fn(&SeedMaterial) -> f64) -> Interval {
    let values: Vec<f64> = seeds.iter().map(&f).collect();
    mean_interval(&values)
}

/// The mean of `values` with its 95% bootstrap interval.
fn mean_interval(values: &[f64]) -> Interval {
    let (mean, _) = stats::mean_stderr(values);
    let ci = stats::bootstrap(values, RESAMPLES, 17, 0.025, 0.975, |s| {
        Some(stats::mean_stderr(s).0)
    });
    Interval {
        value: mean,
        lo: ci.map(|c| c.0),
        hi: ci.map(|c| c.1),
    }
}

fn means(seeds: &[SeedMaterial], side: fn(&SeedMaterial) -> &ElasticConstants) -> MeanConstants {
    MeanConstants {
        young: mean_of(seeds, |s| side(s).young),
        poisson: mean_of(seeds, |s| side(s).poisson),
        shear: mean_of(seeds, |s| side(s).shear),
        bulk: mean_of(seeds, |s| side(s).bulk),
        zener: mean_of(seeds, |s| side(s).zener),
        p_wave_speed: mean_of(seeds, |s| side(s).p_wave_speed),
        s_wave_speed: mean_of(seeds, |s| side(s).s_wave_speed),
    }
}

/// The material of `cfg` (validated) over `seeds`, each seed's specimen
/// solved on its own (in parallel, collected in seed order).
pub fn measure(cfg: &Config, seeds: &[u64]) -> Result<Material, RunError> {
    let convex_outline = cfg.outline.as_deref().is_none_or(|rings| {
        brittle_core::outline::Outline::new(rings).is_ok_and(|o| o.is_convex())
    });
    if cfg.specimen == Specimen::Ring || !convex_outline {
        // The stress is averaged over the hull of the surface polygons,
        // which holds the hole: the area of a convex specimen only.
        return Err(RunError::Usage(ConfigError {
            key: "specimen".into(),
            value: format!("\"{}\"", cfg.specimen.name()),
            allowed: "a convex specimen (\"disc\", \"rectangle\", or \"polygon\" with a convex \
                      outline and no hole) for the static solve"
                .into(),
        }));
    }
    let per_seed: Vec<SeedMaterial> = seeds
        .par_iter()
        .map(|&seed| {
            let cfg = Config {
                seed,
                ..cfg.clone()
            };
            let lattice = Lattice::generate(&cfg);
            let bodies = Bodies::from_lattice(&lattice, &cfg);
            let beams = Beams::from_lattice(&lattice, &cfg);
            let solve = |sides| {
                elastic_constants(&bodies, &beams, &cfg, sides)
                    .map_err(|e| RunError::Input(format!("seed {seed}: {e}")))
            };
            Ok(SeedMaterial {
                seed,
                polygons: bodies.len(),
                beams: beams.len(),
                open: solve(Sides::Open)?,
                pressed: solve(Sides::Pressed)?,
            })
        })
        .collect::<Result<_, RunError>>()?;
    Ok(Material {
        specimen: cfg.specimen.name(),
        size: match cfg.specimen {
            Specimen::Rectangle => vec![cfg.width.unwrap_or(0.0), cfg.height.unwrap_or(0.0)],
            Specimen::Polygon => vec![],
            _ => vec![cfg.radius],
        },
        cell_size: cfg.cell_size,
        disorder: cfg.disorder,
        beam_modulus: cfg.beam_modulus,
        grain_modulus: cfg.grain_modulus,
        density: cfg.density,
        open: means(&per_seed, |s| &s.open),
        pressed: means(&per_seed, |s| &s.pressed),
        seeds: per_seed,
    })
}

/// A laboratory strength test of the lattice (`loading = "platens"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StrengthTest {
    /// Direct tension of a rectangle by grips on its end polygons
    /// (`platen_mode = "tension"`): σ_t = F/(H h).
    Tension,
    /// Uniaxial compression of a rectangle between platens: σ_c = F/(H h).
    Compression,
    /// Diametral compression of a disc between platens: σ_t = 2F/(π D h).
    Brazilian,
}

impl StrengthTest {
    /// The three, in the order they are reported.
    pub const ALL: [StrengthTest; 3] = [
        StrengthTest::Tension,
        StrengthTest::Brazilian,
        StrengthTest::Compression,
    ];

    /// Its name in messages and JSON.
    pub fn name(self) -> &'static str {
        match self {
            StrengthTest::Tension => "tension",
            StrengthTest::Compression => "compression",
            StrengthTest::Brazilian => "brazilian",
        }
    }
}

/// A strength of the lattice over seeds, from one kind of platen test
/// ([`brittle_core::loading::platens`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Strength {
    /// Which test.
    pub test: StrengthTest,
    /// The specimen tested (cm): a rectangle's width along the load and
    /// height, or a disc's radius.
    pub size: Vec<f64>,
    /// Each platen's or grip's speed (cm/s).
    pub speed: f64,
    /// The strength of each seed by the test's formula (Ba), in seed order.
    pub per_seed: Vec<f64>,
    /// Their mean (Ba), with its interval.
    pub strength: Interval,
}

/// The direct tensile strength (a [`Strength`] of [`StrengthTest::Tension`]).
pub type TensileStrength = Strength;

/// The platens' or grips' speed of [`strength`] when the configuration does
/// not set `platen_speed` (cm/s): halving it from here moves σ_t in
/// tension by −0.9% [−1.9%, +0.1%] (docs/MATERIAL.md).
pub const STRENGTH_SPEED: f64 = 5.0;

/// The rectangle of the tension and compression tests when the
/// configuration's specimen is not one (width, height in cm):
/// docs/MATERIAL.md's.
pub const STRENGTH_RECTANGLE: [f64; 2] = [20.0, 10.0];

/// The strength of the material of `cfg` (validated) over `seeds` by the
/// test `test`: tension and compression of its rectangle (or of a
/// [`STRENGTH_RECTANGLE`] of its lattice), the Brazilian test of its disc
/// (or of a disc of the default radius), platens or grips at
/// `platen_speed` or [`STRENGTH_SPEED`]; each seed run to failure on one
/// thread, the seeds in parallel, `done` called as each finishes. An error
/// if a seed's test does not fail within `max_duration` (raise it, or the
/// speed).
pub fn strength(
    cfg: &Config,
    seeds: &[u64],
    test: StrengthTest,
    done: &(dyn Fn() + Sync),
) -> Result<Strength, RunError> {
    let d = Config::default();
    let (specimen, width, height, radius, size) = match test {
        StrengthTest::Brazilian => {
            let r = if cfg.specimen == Specimen::Disc {
                cfg.radius
            } else {
                d.radius
            };
            (Specimen::Disc, None, None, r, vec![r])
        }
        _ => {
            let [w, h] = match (cfg.specimen, cfg.width, cfg.height) {
                (Specimen::Rectangle, Some(w), Some(h)) => [w, h],
                _ => STRENGTH_RECTANGLE,
            };
            (Specimen::Rectangle, Some(w), Some(h), d.radius, vec![w, h])
        }
    };
    let mode = match test {
        StrengthTest::Tension => crate::config::PlatenMode::Tension,
        _ => crate::config::PlatenMode::Compression,
    };
    let speed = cfg.platen_speed.unwrap_or(STRENGTH_SPEED);
    // The material's keys from `cfg`; every loading's own keys at their
    // defaults (the test is not the configuration's impact).
    let test_cfg = Config {
        impact_speed: None,
        impact_angle_deg: d.impact_angle_deg,
        plate_offset: d.plate_offset,
        collision_speed: None,
        impact_parameter: d.impact_parameter,
        collision_gap: d.collision_gap,
        strain_rate: None,
        projectile_mass: d.projectile_mass,
        projectile_mass_fraction: d.projectile_mass_fraction,
        projectile_shells: d.projectile_shells,
        projectile_velocity: d.projectile_velocity,
        projectile_beams: d.projectile_beams,
        platen_stop_fraction: cfg.platen_stop_fraction,
        specimen,
        width,
        height,
        radius,
        inner_radius: None,
        outline: None,
        loading: crate::config::Loading::Platens,
        platen_mode: Some(mode),
        platen_speed: Some(speed),
        energy: d.energy,
        duration: None,
        ..cfg.clone()
    };
    test_cfg.validate().map_err(RunError::Usage)?;
    let per_seed: Vec<f64> = seeds
        .par_iter()
        .map(|&seed| {
            let cfg = Config {
                seed,
                ..test_cfg.clone()
            };
            let mut sim = brittle_core::sim::Simulation::new(&cfg).map_err(RunError::Usage)?;
            while !sim.finished() {
                sim.step();
            }
            done();
            let (_, r) = sim.platen_test().expect("a platen test");
            match (r.failed, r.strength) {
                (true, Some(s)) => Ok(s),
                _ => Err(RunError::Input(format!(
                    "seed {seed}: the {} test did not fail within max_duration = {} s \
                     (raise it, or platen_speed)",
                    test.name(),
                    cfg.max_duration
                ))),
            }
        })
        .collect::<Result<_, _>>()?;
    Ok(Strength {
        test,
        size,
        speed,
        strength: mean_interval(&per_seed),
        per_seed,
    })
}

/// The direct tensile strength of the material of `cfg` over `seeds`
/// ([`strength`] of [`StrengthTest::Tension`]).
pub fn tensile_strength(cfg: &Config, seeds: &[u64]) -> Result<TensileStrength, RunError> {
    strength(cfg, seeds, StrengthTest::Tension, &|| {})
}
