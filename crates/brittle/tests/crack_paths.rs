//! Crack paths on a whole run (issue 21): an observable, not a tuning
//! target. The paper says that at low energy (0.5e8 erg at R = 20 cm) the
//! cracks are almost only radial; the model is asked the same, at the
//! default configuration, seed 1.

use brittle::config::Config;
use brittle::output::RunOptions;
use brittle::run::run;

#[test]
fn at_low_energy_radial_cracks_are_longer_than_transverse_ones() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Config {
        radius: 20.0,
        energy: 5e7,
        ..Config::default()
    };
    let opts = RunOptions {
        lean: true,
        threads: 2,
        ..RunOptions::default()
    };
    let s = run(&cfg, &opts, &dir.path().join("run"), false, &mut |_| {}).unwrap();
    let p = s.crack_paths.expect("crack paths in the summary");
    assert!(
        p.radial.length > p.transverse.length,
        "radial {} cm, transverse {} cm",
        p.radial.length,
        p.transverse.length
    );
    // The crushed zone at the impact point is there, and counted apart.
    assert!(p.zone.n_sides > 0 && p.zone.single_polygon_mass > 0.0);
}
