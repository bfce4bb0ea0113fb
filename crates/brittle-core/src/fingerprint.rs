//! The arithmetic fingerprint of a build: a hash of every bit of a short
//! reference impact, so that a sweep can tell whether the build resuming it
//! computes exactly as the build that started it.
//!
//! A study is resumed across sessions and machines, so by several builds. Its
//! runs are comparable only if every build gives the same numbers: the
//! fracture is chaotic, and one different rounding anywhere in the step (a
//! compiler, a `libm`, a reordered sum) gives another crack pattern. The
//! version number does not say this (most commits change no bit, some change
//! many); running a little of the physics does.
//!
//! The reference run is the sweep's own base configuration on a small disc:
//! radius [`RADIUS_IN_CELLS`] cells, the same specific energy E_0/R² as the
//! base run, seed 1, [`STEPS`] time steps. Over those steps the projectile
//! compresses the disc, about 10% of the beams break, bonded and broken
//! neighbours touch with damping and friction: every stage of the step runs.
//! The hash covers the whole Gear state (all six derivatives of every degree
//! of freedom), the intact flags, the break events, the energy ledger and the
//! fragments, bit for bit. `tests/golden.rs` checks the same thing at build
//! time on a whole run of the default configuration; the fingerprint checks
//! it at run time, on the configuration of the sweep at hand.
//!
//! It cannot see a change confined to a code path that the reference run does
//! not reach (a beam model or a rule the configuration does not select is not
//! run, and it does not reach the stop rule); it costs ~0.2 s.

use crate::config::{Config, ConfigError, Specimen};
use crate::sim::Simulation;

/// Radius of the reference disc in cells (`radius = RADIUS_IN_CELLS · cell_size`).
pub const RADIUS_IN_CELLS: f64 = 5.0;

/// Time steps of the reference run.
pub const STEPS: u64 = 2000;

/// 64-bit FNV-1a, fed 8 bytes at a time.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }

    fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
}

/// The configuration of the reference run for a sweep whose runs share `base`:
/// a disc of [`RADIUS_IN_CELLS`] cells whatever the specimen (a ring's hole
/// or a rectangle would not fit in it; the step's arithmetic is the same on
/// every shape, and the disc's cut is the reference's), lengths scaled from
/// the specimen's extent.
pub fn reference_config(base: &Config) -> Config {
    let radius = RADIUS_IN_CELLS * base.cell_size;
    let scale = radius / base.extent();
    // The loadings' lengths scale with the disc; a strain rate by 1/scale
    // keeps the field's speeds, and so its specific energy (speeds given
    // directly keep it as they are).
    let platens = base.loading == crate::config::Loading::Platens;
    Config {
        radius,
        // A platen test's energy is not a key (its input is the platens'
        // work); its reference presses the disc (grips need flat ends).
        energy: if !base.control().0.is_energy() || platens {
            base.energy
        } else {
            base.energy * scale * scale
        },
        platen_mode: None,
        seed: 1,
        impact_parameter: base.impact_parameter * scale,
        collision_gap: base.collision_gap * scale,
        plate_offset: base.plate_offset * scale,
        strain_rate: base.strain_rate.map(|r| r / scale),
        specimen: Specimen::Disc,
        inner_radius: None,
        width: None,
        height: None,
        outline: None,
        ..base.clone()
    }
}

/// The fingerprint of this build for runs of `base` (16 hex digits).
/// Fails only if `base` is not a valid configuration.
pub fn arithmetic(base: &Config) -> Result<String, ConfigError> {
    let mut sim = Simulation::new(&reference_config(base))?;
    sim.set_threads(1);
    for _ in 0..STEPS {
        sim.step();
    }
    let mut h = Fnv::new();
    h.u64(sim.n_polygons() as u64);
    for derivative in &sim.gear().r {
        for &x in derivative {
            h.f64(x);
        }
    }
    for &intact in &sim.beams().intact {
        h.bytes(&[intact as u8]);
    }
    // Debug formatting of f64 is the shortest text that reads back to the
    // same bits, so it hashes every bit of these.
    h.bytes(format!("{:?}", sim.breaks()).as_bytes());
    h.bytes(format!("{:?}", sim.energy_balance()).as_bytes());
    for f in sim.fragments().0 {
        h.u64(f.polygons.len() as u64);
        let (m, x, v) = (f.mass, f.x, f.v);
        for q in [
            m,
            x.x,
            x.y,
            v.x,
            v.y,
            f.kinetic_energy,
            f.internal_kinetic_energy,
        ] {
            h.f64(q);
        }
    }
    Ok(format!("{:016x}", h.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_matches_the_published_test_vectors() {
        // FNV-1a 64 test vectors (Fowler, Noll, Vo): "" and "a".
        let mut h = Fnv::new();
        assert_eq!(h.0, 0xcbf29ce484222325);
        h.bytes(b"a");
        assert_eq!(h.0, 0xaf63dc4c8601ec8c);
        let mut h = Fnv::new();
        h.bytes(b"foobar");
        assert_eq!(h.0, 0x85944171f73967e8);
    }

    #[test]
    fn the_reference_run_breaks_beams_and_keeps_the_specific_energy() {
        let base = Config::default();
        let cfg = reference_config(&base);
        assert_eq!(cfg.radius, 5.0 * base.cell_size);
        let specific = |c: &Config| c.energy / (c.radius * c.radius);
        assert!((specific(&cfg) / specific(&base) - 1.0).abs() < 1e-15);
        let mut sim = Simulation::new(&cfg).unwrap();
        for _ in 0..STEPS {
            sim.step();
        }
        let broken = sim.beams().intact.iter().filter(|&&b| !b).count();
        // Every stage runs: beams break, polygons touch with friction.
        assert!(broken >= 5, "{broken} beams broke");
        let e = sim.energy_balance();
        assert!(e.friction > 0.0 && e.damping > 0.0 && e.cracking > 0.0);
    }

    /// A ring's and a rectangle's runs are fingerprinted on the reference
    /// disc with their other keys: the same as a disc's sweep of the same
    /// settings.
    #[test]
    fn other_specimens_share_the_discs_reference() {
        let disc = Config {
            loading: crate::config::Loading::Explosion,
            strain_rate: Some(20.0),
            ..Config::default()
        };
        let ring = Config {
            specimen: Specimen::Ring,
            inner_radius: Some(15.0),
            ..disc.clone()
        };
        ring.validate().unwrap();
        assert_eq!(reference_config(&ring), reference_config(&disc));
        assert_eq!(arithmetic(&ring).unwrap(), arithmetic(&disc).unwrap());
        let rectangle = Config {
            specimen: Specimen::Rectangle,
            width: Some(24.0),
            height: Some(32.0),
            ..disc.clone()
        };
        // The extent (half diagonal) is the disc's R here: 20 cm.
        assert_eq!(reference_config(&rectangle), reference_config(&disc));
    }

    #[test]
    fn fingerprint_is_repeatable_and_sees_one_ulp() {
        let base = Config::default();
        let a = arithmetic(&base).unwrap();
        assert_eq!(a, arithmetic(&base).unwrap());
        assert_eq!(a.len(), 16);
        // One ulp of one modulus is a different arithmetic result.
        let nudged = Config {
            beam_modulus: f64::from_bits(base.beam_modulus.to_bits() + 1),
            ..base.clone()
        };
        assert_ne!(a, arithmetic(&nudged).unwrap());
    }
}
