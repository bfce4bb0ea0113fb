//! The arithmetic of a whole run is unchanged, bit for bit.
//!
//! The committed paper study (`docs/study/paper`) is run across several
//! sessions, so by several builds; its runs are comparable only if every
//! build gives the same numbers. This test runs a whole R = 10 cm impact at
//! the default configuration (every phase: intact, cracking, fragments flying
//! free, the stop rule) and compares its `fragments.csv` and `summary.json`
//! (without the wall-clock fields and the version) with the files committed
//! in `tests/golden/`. The fracture is chaotic, so any change of a rounding
//! anywhere in the step shows in them.
//!
//! It runs on one thread and on two (the domain decomposition of the step
//! must not change a bit either), for four configurations: the default
//! (Verlet at 0.375 with the bonded-side law,
//! `tests/golden/R10_E4e7_seed1_verlet0375_bed`), Verlet at 0.25 with the
//! bed (the default of session 23, `R10_E4e7_seed1_verlet_bed`) and with the
//! exact clip (session 22's, whose sweeps are committed,
//! `R10_E4e7_seed1_verlet`), and the paper's Gear with the clip
//! (`R10_E4e7_seed1`, the arithmetic of the committed studies before).
//!
//! A change that fails this on purpose (new physics, a different rounding)
//! makes the committed study stale: start it again with the new build (see
//! `docs/study/README.md`), and write new golden files with
//! `BRITTLE_BLESS=1 cargo test --release golden`.

use brittle::config::{BondedOverlap, Config, Integrator};
use brittle::options::RunOptions;
use brittle::run::run;
use std::path::Path;

/// `summary.json` without what differs between identical runs.
fn summary_without_clock(path: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let o = v.as_object_mut().unwrap();
    for &key in crate::common::CLOCK_KEYS.iter().chain(&["version"]) {
        o.remove(key);
    }
    v
}

/// Run the golden case with `threads`, `integrator` at `time_step_safety`
/// (`None`: its default) and `bonded_overlap`, and compare it with the
/// committed files of `folder`.
fn check_golden(threads: usize, (integrator, safety, bonded_overlap): Case, folder: &str) {
    let cfg = Config {
        radius: 10.0,
        energy: 4e7,
        seed: 1,
        integrator,
        time_step_safety: safety,
        bonded_overlap,
        ..Config::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let opts = RunOptions {
        lean: true,
        threads,
        ..RunOptions::default()
    };
    run(&cfg, &opts, &out, false, &mut |_| {}).unwrap();
    let golden = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(folder);
    if threads == 1 && std::env::var_os("BRITTLE_BLESS").is_some() {
        std::fs::create_dir_all(&golden).unwrap();
        for f in ["fragments.csv", "summary.json"] {
            std::fs::copy(out.join(f), golden.join(f)).unwrap();
        }
    }
    assert_eq!(
        summary_without_clock(&out.join("summary.json")),
        summary_without_clock(&golden.join("summary.json")),
        "summary.json with {threads} threads differs from tests/golden (see this file's doc comment)"
    );
    assert!(
        std::fs::read(out.join("fragments.csv")).unwrap()
            == std::fs::read(golden.join("fragments.csv")).unwrap(),
        "fragments.csv with {threads} threads differs from tests/golden (see this file's doc comment)"
    );
}

/// A golden configuration: integrator, `time_step_safety`, bonded-side law.
type Case = (Integrator, Option<f64>, BondedOverlap);

const GEAR: Case = (Integrator::Gear, None, BondedOverlap::Clip);
const VERLET_CLIP: Case = (Integrator::Verlet, Some(0.25), BondedOverlap::Clip);
const VERLET_BED: Case = (Integrator::Verlet, Some(0.25), BondedOverlap::Bed);
const DEFAULT: Case = (Integrator::Verlet, None, BondedOverlap::Bed);

#[test]
fn the_default_is_the_golden_default() {
    let d = Config::default();
    assert_eq!(
        (d.integrator, d.time_step_safety, d.bonded_overlap),
        DEFAULT
    );
    assert_eq!(d.time_step_safety(), 0.375);
}

#[test]
fn golden_whole_run_is_bit_identical() {
    check_golden(1, DEFAULT, "R10_E4e7_seed1_verlet0375_bed");
}

/// The same whole run split into two domains (neighbour-list rebuilds,
/// rebalanced bounds, pairs and beams across the boundary, breaking on both
/// sides): the same bits.
#[test]
fn golden_whole_run_is_bit_identical_on_two_threads() {
    check_golden(2, DEFAULT, "R10_E4e7_seed1_verlet0375_bed");
}

/// Verlet at 0.25 with the bed, the default of session 23.
#[test]
fn golden_verlet_bed_run_is_bit_identical() {
    check_golden(1, VERLET_BED, "R10_E4e7_seed1_verlet_bed");
}

#[test]
fn golden_verlet_bed_run_is_bit_identical_on_two_threads() {
    check_golden(2, VERLET_BED, "R10_E4e7_seed1_verlet_bed");
}

/// Verlet with the exact clip, the default of session 22.
#[test]
fn golden_verlet_clip_run_is_bit_identical() {
    check_golden(1, VERLET_CLIP, "R10_E4e7_seed1_verlet");
}

#[test]
fn golden_verlet_clip_run_is_bit_identical_on_two_threads() {
    check_golden(2, VERLET_CLIP, "R10_E4e7_seed1_verlet");
}

/// The paper's integrator, as the committed studies were run.
#[test]
fn golden_gear_run_is_bit_identical() {
    check_golden(1, GEAR, "R10_E4e7_seed1");
}

#[test]
fn golden_gear_run_is_bit_identical_on_two_threads() {
    check_golden(2, GEAR, "R10_E4e7_seed1");
}
