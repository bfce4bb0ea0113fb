//! The loadings other than the projectile (MODEL §1.15): the plate, two
//! discs colliding, the explosion. Conservation laws that each must keep,
//! the E_0 it books, its ledger, and bit-identity across thread counts.

use brittle::config::{Config, Loading, TimeStep};
use brittle::options::RunOptions;
use brittle::run::run;
use brittle::sim::Simulation;

/// A small disc (R = 6 cm) at the paper's specific energy near E_c, for
/// `duration` (s), loaded by `loading`.
fn small(loading: Loading, duration: f64) -> Config {
    let radius: f64 = 6.0;
    Config {
        radius,
        energy: 1.6e8 * (radius / 20.0).powi(2),
        duration: Some(duration),
        loading,
        ..Config::default()
    }
}

/// The run of `cfg` on `threads` threads into `dir`/t`threads`: its
/// summary and folder.
fn run_on(
    cfg: &Config,
    dir: &std::path::Path,
    threads: usize,
) -> (brittle::output::Summary, std::path::PathBuf) {
    let out = dir.join(format!("t{threads}"));
    let opts = RunOptions {
        threads,
        ..RunOptions::default()
    };
    let s = run(cfg, &opts, &out, false, &mut |_| {}).unwrap();
    (s, out)
}

fn run_to_end(sim: &mut Simulation) {
    while !sim.finished() {
        sim.step();
    }
}

#[test]
fn an_oblique_plate_impact_keeps_the_momentum_along_the_plate() {
    // α = 40°: the frictionless plate pushes only along x, so P_y keeps its
    // initial m_tot v sin α to round-off, while P_x turns over.
    let cfg = Config {
        impact_angle_deg: 40.0,
        ..small(Loading::Plate, 2e-3)
    };
    let mut sim = Simulation::new(&cfg).unwrap();
    let (p0, _) = sim.momentum();
    let v = sim.loading().parameters.impact_speed.unwrap();
    let m = sim.bodies().total_mass();
    assert!((p0.y - m * v * 40f64.to_radians().sin()).abs() < 1e-12 * m * v);
    assert!((sim.initial_energy() - cfg.energy).abs() < 1e-12 * cfg.energy);
    run_to_end(&mut sim);
    let (p, _) = sim.momentum();
    assert!(!sim.breaks().is_empty() && !sim.plate_force().is_empty());
    assert!(
        p.x < 0.5 * p0.x,
        "the disc must bounce: P_x {} → {}",
        p0.x,
        p.x
    );
    let drift = (p.y - p0.y).abs() / p0.length();
    assert!(drift < 1e-12, "P_y drifts by {drift:e} of |P|");
    // The plate's force is what changed P_x: ∫ F dt over the steps (the
    // recorded force at each step's end, times Δt) against −ΔP_x, to the
    // rectangle rule's error over the contact (a few per cent at most).
    let impulse: f64 = sim.plate_force().iter().map(|f| f.force).sum::<f64>() * sim.time_step();
    let dp = p0.x - p.x;
    assert!(
        (impulse - dp).abs() < 0.02 * dp,
        "impulse {impulse:e} vs ΔP_x {dp:e}"
    );
    // plate_force.csv's bins keep that impulse, in far fewer rows.
    let bins = brittle::output::plate_force_bins(sim.plate_force(), sim.time_step());
    let binned: f64 = bins.iter().map(|b| b.force).sum::<f64>() * brittle::output::PLATE_FORCE_BIN;
    assert!(
        (binned - impulse).abs() < 1e-12 * impulse,
        "{binned:e} vs {impulse:e}"
    );
    // At most one row per bin width over the recorded span, fewer than the
    // steps (the step is a fraction of the bin: Δt = 2.9e-6 s at the default
    // of session 24 against 1e-5 s).
    let f = sim.plate_force();
    let span = f[f.len() - 1].time - f[0].time;
    let most = (span / brittle::output::PLATE_FORCE_BIN).ceil() as usize + 1;
    assert!(
        bins.len() <= most && bins.len() < f.len(),
        "{} bins for {} steps over {span:e} s",
        bins.len(),
        f.len()
    );
    assert!(bins.windows(2).all(|w| w[0].time < w[1].time));
}

#[test]
fn only_the_normal_speed_sets_a_plate_impact_without_spin() {
    // The same normal speed at 0° and at 30°: the plate sees the same
    // approach, so up to round-off-driven chaos the two runs break alike
    // early on (before the cracks branch apart): the first 0.3 ms.
    let normal = Config {
        impact_speed: Some(400.0),
        energy: Config::default().energy, // not used: the speed sets E_0
        ..small(Loading::Plate, 3e-4)
    };
    let oblique = Config {
        impact_speed: Some(400.0 / 30f64.to_radians().cos()),
        impact_angle_deg: 30.0,
        ..normal.clone()
    };
    let (mut a, mut b) = (
        Simulation::new(&normal).unwrap(),
        Simulation::new(&oblique).unwrap(),
    );
    run_to_end(&mut a);
    run_to_end(&mut b);
    let (na, nb) = (a.breaks().len() as f64, b.breaks().len() as f64);
    assert!(na > 10.0, "{na} breaks");
    assert!((na - nb).abs() <= 0.1 * na, "{na} against {nb} breaks");
}

#[test]
fn a_head_on_collision_keeps_zero_momentum_and_books_its_energy() {
    let cfg = small(Loading::Collision, 2e-3);
    let mut sim = Simulation::new(&cfg).unwrap();
    let split = sim.loading().parameters.second_disc_from.unwrap();
    let n = sim.n_polygons();
    assert!(split > n / 3 && split < 2 * n / 3, "{split} of {n}");
    // No beam joins the two discs.
    for b in 0..sim.beams().len() {
        let (i, j) = (sim.beams().i[b] as usize, sim.beams().j[b] as usize);
        assert_eq!(i < split, j < split, "beam {b} joins the discs");
    }
    let scale: f64 = (0..n)
        .map(|k| sim.bodies().mass[k] * sim.velocity(k).0.length())
        .sum();
    let (p0, _) = sim.momentum();
    assert!(p0.length() < 1e-14 * scale, "P = {p0} at t = 0");
    // E_0 = ½ μ V² is the kinetic energy of the two discs.
    assert!((sim.initial_energy() - cfg.energy).abs() < 1e-12 * cfg.energy);
    run_to_end(&mut sim);
    assert!(!sim.breaks().is_empty());
    let (p, _) = sim.momentum();
    assert!(
        p.length() < 1e-12 * scale,
        "P = {p} at the end, scale {scale:e}"
    );
    let error = sim.energy_balance().error / sim.initial_energy();
    assert!(error.abs() < 1e-3, "ledger error {error:e} E_0");
}

#[test]
fn the_two_discs_of_a_collision_are_mirror_images_in_their_statistics() {
    // Over seeds, disc 1 and disc 2 (independent lattices, turned to face
    // each other) break alike: the paired differences of their broken
    // beams average to zero within three standard errors.
    let mut diffs = Vec::new();
    for seed in 1..=8 {
        let cfg = Config {
            seed,
            ..small(Loading::Collision, 1e-3)
        };
        let mut sim = Simulation::new(&cfg).unwrap();
        let split = sim.loading().parameters.second_disc_from.unwrap();
        run_to_end(&mut sim);
        let first = sim
            .breaks()
            .iter()
            .filter(|e| (sim.beams().i[e.beam] as usize) < split)
            .count() as f64;
        let second = sim.breaks().len() as f64 - first;
        assert!(first + second > 20.0, "seed {seed}: {first}, {second}");
        diffs.push((first - second) / (first + second));
    }
    eprintln!("relative differences disc 1 − disc 2: {diffs:.3?}");
    let n = diffs.len() as f64;
    let mean = diffs.iter().sum::<f64>() / n;
    let sd = (diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(
        mean.abs() < 3.0 * sd / n.sqrt() + 1e-3,
        "mean relative difference {mean:.3} (sd {sd:.3}, {diffs:?})"
    );
}

#[test]
fn the_explosion_books_the_kinetic_energy_of_its_field() {
    // Given ε̇: E_0 = ½ ε̇² Σ m |X − X_c|², computed here independently.
    let cfg = Config {
        strain_rate: Some(80.0),
        energy: Config::default().energy, // not used: the rate sets E_0
        ..small(Loading::Explosion, 1e-3)
    };
    let sim = Simulation::new(&cfg).unwrap();
    let b = sim.bodies();
    let m = b.total_mass();
    let c = (0..b.len()).fold(glam::DVec2::ZERO, |s, k| s + b.x0[k] * b.mass[k]) / m;
    let field: f64 = (0..b.len())
        .map(|k| 0.5 * b.mass[k] * (80.0 * b.x0[k].distance(c)).powi(2))
        .sum();
    assert!((sim.initial_energy() - field).abs() < 1e-12 * field);
    assert!((sim.loading().energy - field).abs() < 1e-12 * field);
    let (p0, _) = sim.momentum();
    assert!(p0.length() < 1e-12 * (2.0 * field * m).sqrt(), "P = {p0}");
    for k in 0..b.len() {
        let (v, w) = sim.velocity(k);
        assert!((v - (b.x0[k] - c) * 80.0).length() < 1e-12 * 80.0 * cfg.radius);
        assert_eq!(w, 0.0);
    }
    // Given E_0: the ε̇ that carries it.
    let by_energy = Simulation::new(&small(Loading::Explosion, 1e-3)).unwrap();
    let e = by_energy.initial_energy();
    assert!((e - by_energy.cfg().energy).abs() < 1e-12 * e);
}

#[test]
fn every_loading_closes_its_ledger_and_is_bit_identical_on_two_threads() {
    for loading in [Loading::Plate, Loading::Collision, Loading::Explosion] {
        let cfg = small(loading, 1.5e-3);
        let dir = tempfile::tempdir().unwrap();
        let mut outs = Vec::new();
        for threads in [1, 2] {
            let (s, out) = run_on(&cfg, dir.path(), threads);
            assert!(s.n_broken > 0, "{loading:?}: no break");
            let error = s.energy_balance.error / s.energy;
            assert!(
                error.abs() < 1e-3,
                "{loading:?}: ledger error {error:e} E_0"
            );
            assert_eq!(s.loading, loading.name());
            outs.push(out);
        }
        let mut files = vec!["polygons.csv", "beams.csv", "fragments.csv", "cracks.csv"];
        if loading == Loading::Plate {
            files.push("plate_force.csv");
        }
        for f in files {
            assert!(
                std::fs::read(outs[0].join(f)).unwrap() == std::fs::read(outs[1].join(f)).unwrap(),
                "{loading:?}: {f} differs between 1 and 2 threads"
            );
        }
    }
}

/// A Brazilian test (R = 6 cm) to its end, on one and two threads: the
/// ledger closes on the platens' work (the summary's E_0), the result is in
/// summary.json, and platens.csv is bit-identical.
#[test]
fn a_platen_test_closes_its_ledger_and_is_bit_identical_on_two_threads() {
    let cfg = Config {
        duration: None,
        energy: Config::default().energy, // refused otherwise: the input is the platens' work
        ..small(Loading::Platens, 0.0)
    };
    let dir = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    for threads in [1, 2] {
        let (s, out) = run_on(&cfg, dir.path(), threads);
        let error = s.energy_balance.error / s.energy;
        assert!(
            s.energy > 0.0 && error.abs() < 1e-3,
            "ledger error {error:e}"
        );
        let p = s.platens.as_ref().unwrap();
        assert!(p.failed && p.strength.unwrap() > 0.0 && s.n_broken > 0);
        let csv = std::fs::read_to_string(out.join("platens.csv")).unwrap();
        assert!(csv.starts_with("time,closure,force_left,force_right,force,contacts\n"));
        outs.push(out);
    }
    for f in ["platens.csv", "fragments.csv"] {
        let read = |o: &std::path::PathBuf| std::fs::read(o.join(f)).unwrap();
        assert!(
            read(&outs[0]) == read(&outs[1]),
            "{f} differs between 1 and 2 threads"
        );
    }
    // The summary but for the wall-clock figures, which differ run to run.
    let summary = |o: &std::path::PathBuf| {
        let text = std::fs::read_to_string(o.join("summary.json")).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        for key in ["wall_seconds", "polygon_steps_per_second", "stage_seconds"] {
            v.as_object_mut().unwrap().remove(key);
        }
        v
    };
    assert_eq!(summary(&outs[0]), summary(&outs[1]));
}

#[test]
fn a_loadings_keys_are_refused_under_another_loading() {
    let cases: [(&str, Config); 5] = [
        (
            "platen_speed",
            Config {
                platen_speed: Some(5.0),
                ..Config::default()
            },
        ),
        (
            "impact_speed",
            Config {
                impact_speed: Some(100.0),
                ..Config::default()
            },
        ),
        (
            "impact_parameter",
            Config {
                impact_parameter: 3.0,
                loading: Loading::Plate,
                ..Config::default()
            },
        ),
        (
            "strain_rate",
            Config {
                strain_rate: Some(10.0),
                loading: Loading::Collision,
                ..Config::default()
            },
        ),
        (
            "impact_angle_deg",
            Config {
                impact_angle_deg: 90.0,
                loading: Loading::Plate,
                ..Config::default()
            },
        ),
    ];
    for (key, cfg) in cases {
        let e = cfg.validate().unwrap_err();
        assert_eq!(e.key, key, "{e}");
    }
    // The projectile's keys under another loading, and `energy` beside a
    // speed key, are refused too.
    let cut = Config {
        loading: Loading::Explosion,
        projectile_beams: brittle::config::ProjectileBeams::Cut,
        ..Config::default()
    };
    assert_eq!(cut.validate().unwrap_err().key, "projectile_beams");
    let both = Config {
        loading: Loading::Plate,
        impact_speed: Some(100.0),
        energy: 3e8,
        ..Config::default()
    };
    assert_eq!(both.validate().unwrap_err().key, "energy");
    Config {
        energy: Config::default().energy,
        ..both
    }
    .validate()
    .unwrap();
    // Grips need flat ends: tension is refused on a disc, naming the key.
    let grips = Config {
        loading: Loading::Platens,
        platen_mode: Some(brittle::config::PlatenMode::Tension),
        ..Config::default()
    };
    assert_eq!(grips.validate().unwrap_err().key, "platen_mode");
    // A platen test has no E_0 to give: energy is refused there.
    let energy = Config {
        loading: Loading::Platens,
        energy: 5e7,
        ..Config::default()
    };
    assert_eq!(energy.validate().unwrap_err().key, "energy");
    // A sweep's fingerprint runs a small disc of the same loading: its
    // lengths scale with it (b = 15 cm is valid at R = 20, not at R = 5).
    let offset = Config {
        loading: Loading::Collision,
        impact_parameter: 15.0,
        collision_gap: 2.0,
        ..Config::default()
    };
    brittle::fingerprint::arithmetic(&offset).unwrap();
    let b_too_large = Config {
        loading: Loading::Collision,
        impact_parameter: 40.0,
        ..Config::default()
    };
    assert_eq!(b_too_large.validate().unwrap_err().key, "impact_parameter");
    // At the paper's step too: nothing about a loading depends on Δt.
    let fixed = Config {
        time_step: TimeStep::Fixed(1e-7),
        ..small(Loading::Plate, 1e-5)
    };
    assert!(Simulation::new(&fixed).is_ok());
}

#[test]
fn a_collision_folder_tells_the_discs_apart_and_analyze_reads_disc_one() {
    // fragments.csv has a `disc` column, summary.json the two discs; a
    // sweep's analysis sees disc 1 alone, at E_0/2 (its share).
    let dir = tempfile::tempdir().unwrap();
    let sweep_dir = dir.path().join("sweep");
    let cfg = small(Loading::Collision, 1e-3);
    let out = sweep_dir.join("runs").join("R6_E1.44e7_seed1");
    std::fs::create_dir_all(out.parent().unwrap()).unwrap();
    let s = run(
        &cfg,
        &RunOptions {
            lean: true,
            ..RunOptions::default()
        },
        &out,
        false,
        &mut |_| {},
    )
    .unwrap();
    let discs = s.discs.clone().expect("a collision has discs");
    assert_eq!(discs[0].n_fragments + discs[1].n_fragments, s.n_fragments);
    assert!((discs[0].total_mass + discs[1].total_mass - s.total_mass).abs() < 1e-9 * s.total_mass);
    assert!(
        (discs[0].cracking_energy + discs[1].cracking_energy - s.cracking_energy).abs()
            <= 1e-12 * s.cracking_energy
    );
    let text = std::fs::read_to_string(out.join("fragments.csv")).unwrap();
    assert!(text.lines().next().unwrap().ends_with(",disc"), "{text}");
    let runs = brittle::analysis::read_runs(&sweep_dir).unwrap();
    assert_eq!(runs.len(), 1);
    let r = &runs[0];
    assert_eq!(r.row.energy, 0.5 * s.energy);
    assert_eq!(r.row.total_mass, discs[0].total_mass);
    assert_eq!(r.frags.len(), discs[0].n_fragments);
    assert!(r.frags.iter().all(|f| f.disc == Some(0)));
}

#[test]
fn discs_with_an_impact_parameter_start_the_gap_apart_along_their_path() {
    // Centres b apart across x and √(4R² − b²) + gap along it: the circles
    // touch once the gap is closed, and the stop rule waits for that.
    let cfg = Config {
        impact_parameter: 5.0,
        collision_gap: 1.0,
        collision_speed: Some(400.0),
        energy: Config::default().energy, // not used: the speed sets E_0
        ..small(Loading::Collision, 1e-3)
    };
    let sim = Simulation::new(&cfg).unwrap();
    let split = sim.loading().parameters.second_disc_from.unwrap();
    let b = sim.bodies();
    let centre = |r: std::ops::Range<usize>| {
        let m: f64 = b.mass[r.clone()].iter().sum();
        r.fold(glam::DVec2::ZERO, |s, k| s + b.x0[k] * b.mass[k]) / m
    };
    let (c1, c2) = (centre(0..split), centre(split..b.len()));
    let along = (4.0 * 36.0 - 25.0f64).sqrt() + 1.0;
    // The lattice's disc is centred on its centre of mass to a fraction of
    // a cell.
    assert!(((c2 - c1).x - along).abs() < 0.2, "{c1} {c2}");
    assert!(((c2 - c1).y - 5.0).abs() < 0.2, "{c1} {c2}");
    assert!((sim.loading().contact_delay - 1.0 / 400.0).abs() < 1e-15);
    assert_eq!(sim.loading().max_speed, 400.0);
}
