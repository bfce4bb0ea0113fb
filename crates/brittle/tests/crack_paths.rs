//! Crack paths on whole runs (issue 21): an observable, not a tuning
//! target. The paper says that at low energy (0.5e8 erg at R = 20 cm) the
//! cracks are almost only radial; the model is asked the same, at the
//! default configuration.
//!
//! Per run the statement is at the level of the noise: at the default of
//! session 24, seeds 1–12, radial paths are longer than transverse ones in
//! 7 runs of 12 (23.3 against 12.0 cm a run on average; the per-seed
//! difference scatters by 14 cm, docs/cracks/README.md). One seed, as this
//! test had until then, flips with any change of the arithmetic (seed 1:
//! 15 against 12 cm at 0.25, 14 against 18 cm at 0.375). So it asks the
//! mean over seeds 1–6: radial longer than transverse by 11 ± 6 cm (a
//! standard error), a test that fails when the mean difference changes sign,
//! not when the ratio moves within [1, 2].

use brittle::config::Config;
use brittle::options::RunOptions;
use brittle::run::run;

#[test]
fn at_low_energy_radial_cracks_are_longer_than_transverse_ones() {
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        lean: true,
        threads: 2,
        ..RunOptions::default()
    };
    let (mut radial, mut transverse) = (0.0, 0.0);
    for seed in 1..=6 {
        let cfg = Config {
            radius: 20.0,
            energy: 5e7,
            seed,
            ..Config::default()
        };
        let out = dir.path().join(format!("seed{seed}"));
        let s = run(&cfg, &opts, &out, false, &mut |_| {}).unwrap();
        let p = s.crack_paths.expect("crack paths in the summary");
        radial += p.radial.length;
        transverse += p.transverse.length;
        // The crushed zone at the impact point is there, and counted apart.
        assert!(
            p.zone.n_sides > 0 && p.zone.single_polygon_mass > 0.0,
            "seed {seed}"
        );
    }
    assert!(
        radial > transverse,
        "over seeds 1–6: radial {} cm, transverse {} cm a run",
        radial / 6.0,
        transverse / 6.0
    );
}
