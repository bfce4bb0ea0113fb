//! The command line: bad input exits with status 2, names the key or flag, and
//! leaves no folder; good input writes the run folder.

use crate::common::brittle;
use std::process::Command;

/// A run of a few steps on a tiny disc into `r`.
const SMALL_RUN: [&str; 9] = [
    "run",
    "--radius",
    "4",
    "--energy",
    "1e6",
    "--duration",
    "1e-5",
    "--out",
    "r",
];

/// Run with `args`, expect exit status 2, a message containing `name`, and
/// nothing written in the working folder except `keep`.
fn refused(args: &[&str], name: &str, keep: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    for k in keep {
        std::fs::write(dir.path().join(k), "radus = 3.0\n").unwrap();
    }
    let out = brittle(args, dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(name),
        "{args:?}: message should name `{name}`: {err}"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), keep.len(), "{args:?} left {left:?}");
}

#[test]
fn unknown_key_in_config() {
    refused(
        &["run", "--config", "bad.toml", "--out", "o"],
        "radus",
        &["bad.toml"],
    );
}

#[test]
fn wrong_type_and_unknown_key_via_set() {
    refused(
        &["run", "--set", "radius=\"big\"", "--out", "o"],
        "radius",
        &[],
    );
    refused(
        &["run", "--set", "frixion=0.2", "--out", "o"],
        "frixion",
        &[],
    );
}

#[test]
fn negative_radius() {
    refused(&["run", "--radius", "-3", "--out", "o"], "radius", &[]);
}

#[test]
fn nan_energy() {
    refused(&["run", "--energy", "NaN", "--out", "o"], "energy", &[]);
}

#[test]
fn zero_duration() {
    refused(&["run", "--duration", "0", "--out", "o"], "duration", &[]);
}

#[test]
fn unwritable_out() {
    // A path below a regular file cannot be created.
    refused(
        &[
            "run",
            "--radius",
            "4",
            "--duration",
            "1e-6",
            "--out",
            "bad.toml/run",
        ],
        "--out",
        &["bad.toml"],
    );
}

#[test]
fn analyze_of_a_folder_that_is_not_a_sweep() {
    // Missing, and present but empty: refused before anything is written
    // (no runs.csv, no analysis/).
    refused(&["analyze", "nosuch"], "DIR", &[]);
    refused(&["analyze", "."], "DIR", &[]);
}

/// A sweep folder whose `analysis` is a file (a user's): refused, exit 2,
/// naming it, the file left as it was (it was once moved aside to a hidden
/// name).
#[test]
fn analyze_refuses_an_analysis_that_is_a_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("runs")).unwrap();
    std::fs::write(dir.path().join("analysis"), "my notes").unwrap();
    let out = brittle(&["analyze", "."], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("analysis") && err.contains("is a file"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("analysis")).unwrap(),
        "my notes"
    );
    let hidden: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
}

#[test]
fn unknown_flag() {
    refused(&["run", "--radios", "4"], "--radios", &[]);
}

#[test]
fn existing_out_needs_force() {
    let dir = tempfile::tempdir().unwrap();
    let args = SMALL_RUN;
    assert!(brittle(&args, dir.path()).status.success());
    let again = brittle(&args, dir.path());
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(brittle(&forced, dir.path()).status.success());
}

/// `--force` replaces a run folder, and only that: a folder holding anything
/// no run writes (a user's notes, a sweep's runs/) is refused before the run,
/// exit 2, naming what is there, and left as it was.
#[test]
fn force_replaces_only_a_run_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join(SMALL_RUN[8]);
    for (foreign, is_dir) in [("notes.txt", false), ("runs", true), (".git", true)] {
        std::fs::create_dir_all(&out).unwrap();
        let path = out.join(foreign);
        if is_dir {
            std::fs::create_dir_all(&path).unwrap();
        } else {
            std::fs::write(&path, "mine").unwrap();
        }
        let mut forced = SMALL_RUN.to_vec();
        forced.push("--force");
        let r = brittle(&forced, dir.path());
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{foreign}: {err}");
        assert!(
            err.contains(&format!("`{foreign}`")) && err.contains("--out"),
            "{err}"
        );
        assert!(path.exists(), "{foreign} must be left where it was");
        std::fs::remove_dir_all(&out).unwrap();
    }
    // A run folder, with a render's frames and a temporary of a file being
    // written, is replaced.
    assert!(brittle(&SMALL_RUN, dir.path()).status.success());
    std::fs::create_dir_all(out.join("frames")).unwrap();
    std::fs::write(out.join(".summary.json.part-123"), "").unwrap();
    let mut forced = SMALL_RUN.to_vec();
    forced.push("--force");
    assert!(brittle(&forced, dir.path()).status.success());
    assert!(!out.join("frames").exists() && out.join("summary.json").exists());
}

/// The write end of a pipe whose reader is already gone, as `| head -1`
/// leaves it once `head` has exited: every write to it fails (EPIPE).
fn closed_pipe() -> std::process::Stdio {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    writer.into()
}

#[test]
fn closed_stdout_ends_quietly_after_the_outputs() {
    // `brittle run | head -1`: the reader is gone before the summary is
    // printed. The run folder is complete and the exit is quiet, not a panic.
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(SMALL_RUN)
        .current_dir(dir.path())
        .stdout(closed_pipe())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("panicked"), "{err}");
    assert!(dir.path().join("r/summary.json").exists());
    // The same for the configuration `--print-config` prints.
    let out = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(["run", "--print-config"])
        .stdout(closed_pipe())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("panicked"), "{err}");
}

#[test]
fn usage_error_to_a_closed_stderr_still_exits_2() {
    // `brittle run --radius -3 2>&-`-like: the message cannot be written, the
    // exit status still says "usage error" (a panic would be 101).
    for args in [
        &["run", "--radius", "-3"][..],
        &["sweep", "--jobs", "0"][..],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_brittle"))
            .args(args)
            .stderr(closed_pipe())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}

#[test]
fn run_prints_summary_and_default_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = brittle(
        &[
            "run",
            "--radius",
            "4",
            "--energy",
            "1e6",
            "--duration",
            "1e-5",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for key in [
        "fragments",
        "m_max/m_tot",
        "m_2/m_tot",
        "E_d/E_0",
        "wall time",
    ] {
        assert!(text.contains(key), "{text}");
    }
    // The projectile line agrees with the summary's M_p.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("runs/R4_E1e6_seed1/summary.json")).unwrap(),
    )
    .unwrap();
    let m_p = summary["projectile_mass"].as_f64().unwrap();
    assert!(
        text.contains(&format!(
            "projectile      {} polygons, M_p = {m_p:.2} g",
            summary["n_projectile"]
        )),
        "{text}"
    );
    // --print-config gives a config that parses back.
    let cfg = brittle(&["run", "--print-config", "--radius", "7"], dir.path());
    let parsed = brittle::config::Config::from_toml(&String::from_utf8_lossy(&cfg.stdout)).unwrap();
    assert_eq!(parsed.radius, 7.0);
}

/// Issue 22: mistakes caught before the run, with the usual message.
#[test]
fn late_errors_come_first() {
    // Negative numbers after a space reach the check, not clap's bare error.
    refused(&["run", "--seed", "-1", "--out", "o"], "--seed", &[]);
    refused(&["run", "--threads", "-1", "--out", "o"], "--threads", &[]);
    refused(
        &["run", "--snapshot-every", "-1e-4", "--out", "o"],
        "--snapshot-every",
        &[],
    );
    refused(&["run", "--radius", "-3", "--out", "o"], "radius", &[]);
    // --force replaces a run folder, never a file, and says so before running.
    refused(
        &["run", "--radius", "4", "--out", "o", "--force"],
        "--out",
        &["o"],
    );
}

#[test]
fn bad_snapshot_flags_and_render_input() {
    refused(
        &["run", "--snapshots", "1e-4,-1", "--out", "o"],
        "--snapshots",
        &[],
    );
    refused(
        &["run", "--snapshot-every", "0", "--out", "o"],
        "--snapshot-every",
        &[],
    );
    refused(
        &["run", "--crack-angle-deg", "60", "--out", "o"],
        "--crack-angle-deg",
        &[],
    );
    refused(&["run", "--threads", "0", "--out", "o"], "--threads", &[]);
    // render: not a run folder, and a run without snapshots.
    refused(&["render", "nowhere", "--gif"], "RUN", &[]);
    let dir = tempfile::tempdir().unwrap();
    let args = SMALL_RUN;
    assert!(brittle(&args, dir.path()).status.success());
    let out = brittle(&["render", "r", "--gif"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("snapshots"));
}

/// A config.toml that does not name the integrator or the bonded-side law
/// runs under today's defaults (Verlet, the bed), and a note names the keys
/// it misses and how to repeat an old run (Gear, the clip); one that names
/// both says nothing.
#[test]
fn a_config_without_the_integrator_is_noted() {
    let dir = tempfile::tempdir().unwrap();
    let run = |file: &str, out: &str| {
        crate::common::brittle(
            &[
                "run",
                "--config",
                file,
                "--radius",
                "4",
                "--duration",
                "1e-5",
                "--out",
                out,
            ],
            dir.path(),
        )
    };
    std::fs::write(dir.path().join("old.toml"), "energy = 1e6\n").unwrap();
    std::fs::write(
        dir.path().join("verlet.toml"),
        "energy = 1e6\nintegrator = \"verlet\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("new.toml"),
        "energy = 1e6\nintegrator = \"gear\"\nbonded_overlap = \"clip\"\n",
    )
    .unwrap();
    let old = run("old.toml", "a");
    let err = String::from_utf8_lossy(&old.stderr);
    assert!(old.status.success(), "{err}");
    assert!(
        err.contains("does not name `integrator` or `bonded_overlap`")
            && err.contains("--set integrator=\"gear\" --set bonded_overlap=\"clip\""),
        "{err}"
    );
    let summary = std::fs::read_to_string(dir.path().join("a/summary.json")).unwrap();
    assert!(summary.contains("\"integrator\": \"verlet\""), "{summary}");
    let config = std::fs::read_to_string(dir.path().join("a/config.toml")).unwrap();
    assert!(config.contains("bonded_overlap = \"bed\""), "{config}");
    // A Verlet file of session 20 (no bonded_overlap): that key alone (its
    // step, unset, is not noted: today's files leave it unset too).
    let verlet = run("verlet.toml", "c");
    let err = String::from_utf8_lossy(&verlet.stderr);
    assert!(
        err.contains("does not name `bonded_overlap`,")
            && !err.contains("--set integrator")
            && !err.contains("time_step_safety"),
        "{err}"
    );
    let new = run("new.toml", "b");
    assert!(new.status.success());
    assert!(!String::from_utf8_lossy(&new.stderr).contains("does not name"));
}

/// A run folder's own config.toml is the run it made: one written before
/// `time_step_safety` (session 24) or `integrator` existed is read as it
/// was made (0.25 Δt_crit, Gear), with a note, so `brittle run --config
/// DIR/config.toml` repeats it; the same file copied out of its folder is
/// input, under today's defaults.
#[test]
fn a_run_folders_config_repeats_the_run_it_made() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| crate::common::brittle(args, dir.path());
    let small = ["--radius", "4", "--duration", "1e-5"];
    let made = run(&[&["run", "--out", "made"][..], &small].concat());
    assert!(made.status.success());
    // As a build before session 24 wrote it: no time_step_safety.
    let path = dir.path().join("made/config.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("time_step_safety = 0.375"), "{text}");
    let without = |text: &str, key: &str| -> String {
        text.lines()
            .filter(|l| !l.starts_with(key))
            .map(|l| format!("{l}\n"))
            .collect()
    };
    let old = without(&text, "time_step_safety");
    std::fs::write(&path, &old).unwrap();
    std::fs::write(dir.path().join("copy.toml"), &old).unwrap();
    let again = run(&["run", "--config", "made/config.toml", "--out", "again"]);
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(again.status.success(), "{err}");
    assert!(
        err.contains("read as it was made") && err.contains("time_step_safety = 0.25"),
        "{err}"
    );
    let written = std::fs::read_to_string(dir.path().join("again/config.toml")).unwrap();
    assert!(written.contains("time_step_safety = 0.25"), "{written}");
    let copied = run(&["run", "--config", "copy.toml", "--out", "copied"]);
    assert!(copied.status.success());
    let written = std::fs::read_to_string(dir.path().join("copied/config.toml")).unwrap();
    assert!(written.contains("time_step_safety = 0.375"), "{written}");
    // Without `integrator` too: Gear, as every build before it.
    let older = without(&old, "integrator");
    std::fs::write(&path, older).unwrap();
    let gear = run(&["run", "--config", "made/config.toml", "--out", "gear"]);
    assert!(gear.status.success());
    let summary = std::fs::read_to_string(dir.path().join("gear/summary.json")).unwrap();
    assert!(summary.contains("\"integrator\": \"gear\""), "{summary}");
}

/// `brittle material`: bad flags refused (exit 2, the flag named, nothing
/// written, an existing --json kept); good ones print the table and write
/// the JSON, each seed's pressed lattice stiffer than its open one.
#[test]
fn material_of_the_lattice() {
    refused(&["material", "--seeds", "0"], "--seeds", &[]);
    refused(&["material", "--radius", "-2"], "--radius", &[]);
    refused(
        &["material", "--seeds", "1", "--json", "m.json"],
        "--json",
        &["m.json"],
    );
    let dir = tempfile::tempdir().unwrap();
    let out = brittle(
        &[
            "material", "--radius", "5", "--seeds", "2", "--json", "m.json",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("means over seeds"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.json")).unwrap()).unwrap();
    let seeds = json["seeds"].as_array().unwrap();
    assert_eq!(seeds.len(), 2);
    for s in seeds {
        let e = |side: &str| s[side]["young"].as_f64().unwrap();
        assert!(e("pressed") > e("open") && e("open") > 0.0, "{s}");
        let nu = s["open"]["poisson"].as_f64().unwrap();
        assert!(nu > -1.0 && nu < 1.0);
    }
    assert!(json["open"]["young"]["lo"].as_f64().is_some());
}

/// `brittle ARGS` in `dir`, which must succeed: its standard output.
fn succeeds(args: &[&str], dir: &std::path::Path) -> String {
    let out = brittle(args, dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The inverse of `brittle material`: the moduli it prints for a target
/// E give that E when run again (C is proportional to E_b and E_p at a
/// fixed ratio, so to round-off); a target ≤ 0 is refused.
#[test]
fn material_inverse_gives_its_target() {
    refused(
        &["material", "--seeds", "1", "--target-young", "-1"],
        "--target-young",
        &[],
    );
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| succeeds(args, dir.path());
    let base = ["material", "--radius", "5", "--seeds", "2"];
    let text = run(&[&base[..], &["--target-young", "3e10"]].concat());
    let line = text.lines().find(|l| l.starts_with("inverse")).unwrap();
    let value = |key: &str| -> String {
        let rest = &line[line.find(key).unwrap() + key.len()..];
        rest.split_whitespace().next().unwrap().to_string()
    };
    let (eb, ep) = (value("beam_modulus = "), value("grain_modulus = "));
    let json = dir.path().join("m.json");
    run(&[
        &base[..],
        &[
            "--set",
            &format!("beam_modulus={eb}"),
            "--set",
            &format!("grain_modulus={ep}"),
            "--json",
            json.to_str().unwrap(),
        ],
    ]
    .concat());
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let e = m["open"]["young"]["value"].as_f64().unwrap();
    // The printed moduli carry 5 significant digits.
    assert!((e / 3e10 - 1.0).abs() < 1e-4, "{e}");
}

/// `brittle material --target-strength`: the thresholds it prints give the
/// target σ_t when the tension tests are run again with them, within 4%:
/// σ_t is proportional to ε_max and θ_max scaled together (the breaking
/// rule is homogeneous in the strains and angles, and the response linear
/// to ~1%: × 0.5 gave 0.508 [0.502, 0.513] over 10 seeds,
/// docs/MATERIAL.md), and the printed thresholds carry 5 digits. A small
/// rectangle (12 × 6 cm), three seeds; a target ≤ 0 is refused.
#[test]
fn material_strength_inverse_gives_its_target() {
    refused(
        &["material", "--seeds", "1", "--target-strength", "0"],
        "--target-strength",
        &[],
    );
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| succeeds(args, dir.path());
    let base = [
        "material",
        "--seeds",
        "3",
        "--set",
        "specimen=\"rectangle\"",
        "--set",
        "width=12",
        "--set",
        "height=6",
    ];
    let target = 7e6;
    let text = run(&[&base[..], &["--target-strength", "7e6"]].concat());
    let value = |text: &str, start: &str, key: &str| -> String {
        let line = text.lines().find(|l| l.starts_with(start)).unwrap();
        let rest = &line[line.find(key).unwrap() + key.len()..];
        rest.split_whitespace()
            .next()
            .unwrap()
            .trim_end_matches(',')
            .to_string()
    };
    let (eps, theta) = (
        value(&text, "inverse", "strain_max = "),
        value(&text, "inverse", "theta_max = "),
    );
    let again = run(&[
        &base[..],
        &[
            "--set",
            &format!("strain_max={eps}"),
            "--set",
            &format!("theta_max={theta}"),
            "--target-strength",
            "7e6",
        ],
    ]
    .concat());
    let sigma: f64 = value(&again, "tension", "σ_t = ").parse().unwrap();
    assert!(
        (sigma / target - 1.0).abs() < 0.04,
        "{sigma:e} against {target:e}"
    );
}

/// `brittle material --strengths`: the three platen tests over the seeds,
/// each seed's strength in the JSON and their mean in the table. An R = 6
/// cm disc (and the 20 × 10 cm rectangle of a disc's lattice), two seeds. Their
/// order is the lattice's (docs/MATERIAL.md at R = 20 and 20 × 10 cm,
/// ten seeds: compression 4.5e7, direct tension 1.1e7, Brazilian 5.7e6
/// Ba): the compressive strength several times the tensile ones (a
/// lattice whose contacts did not resist would not have it), the
/// Brazilian below the direct (its first breaks start at the platens).
#[test]
fn material_strengths_by_three_platen_tests() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("s.json");
    let text = succeeds(
        &[
            "material",
            "--seeds",
            "2",
            "--radius",
            "6",
            "--strengths",
            "--json",
            json.to_str().unwrap(),
        ],
        dir.path(),
    );
    for what in ["tension", "Brazilian", "compression"] {
        assert!(
            text.lines().any(|l| l.trim_start().starts_with(what)),
            "{what} missing:\n{text}"
        );
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(
        m.get("tensile_strength").is_none(),
        "only with --target-strength"
    );
    let by = |test: &str| -> f64 {
        let s = m["strengths"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["test"] == test)
            .unwrap_or_else(|| panic!("{test} in {m}"));
        let per_seed = s["per_seed"].as_array().unwrap();
        assert_eq!(per_seed.len(), 2);
        s["strength"]["value"].as_f64().unwrap()
    };
    let (tension, brazilian, compression) = (by("tension"), by("brazilian"), by("compression"));
    assert!(
        compression > 2.0 * tension && tension > brazilian && brazilian > 0.0,
        "σ_c {compression:e}, σ_t {tension:e}, Brazilian {brazilian:e}"
    );
}

/// `brittle run --outline FILE`: a GeoJSON Feature of a notched, holed
/// polygon runs as specimen = "polygon" and its config.toml holds the
/// rings (the run is a function of its folder's configuration alone), the
/// same lattice as the same rings in a config.toml; a file that is not a
/// Polygon, an open or crossing ring, a hole outside its shell and a
/// metre-scale outline are refused naming the file.
#[test]
fn a_specimen_outline_from_geojson() {
    let dir = tempfile::tempdir().unwrap();
    let feature = r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
        "coordinates": [[[-8, -3], [8, -3], [8, 3], [1, 3], [0, 1], [-1, 3], [-8, 3], [-8, -3]],
                        [[-5, -1], [-5, 1], [-3, 1], [-3, -1], [-5, -1]]]}}"#;
    std::fs::write(dir.path().join("shape.geojson"), feature).unwrap();
    let out = brittle(
        &[
            "run",
            "--outline",
            "shape.geojson",
            "--energy",
            "1e6",
            "--duration",
            "1e-4",
            "--out",
            "r",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cfg = std::fs::read_to_string(dir.path().join("r/config.toml")).unwrap();
    assert!(
        cfg.contains("specimen = \"polygon\"") && cfg.contains("outline"),
        "{cfg}"
    );
    // The same rings written in a configuration file: the same lattice.
    let rings = "[[[-8, -3], [8, -3], [8, 3], [1, 3], [0, 1], [-1, 3], [-8, 3]], \
                 [[-5, -1], [-5, 1], [-3, 1], [-3, -1]]]";
    std::fs::write(
        dir.path().join("shape.toml"),
        format!("specimen = \"polygon\"\noutline = {rings}\n"),
    )
    .unwrap();
    let out = brittle(
        &[
            "run",
            "--config",
            "shape.toml",
            "--energy",
            "1e6",
            "--duration",
            "1e-4",
            "--out",
            "t",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for file in ["polygons.csv", "beams.csv", "fragments.csv"] {
        let read = |run: &str| std::fs::read(dir.path().join(run).join(file)).unwrap();
        assert!(
            read("r") == read("t"),
            "{file} differs between the file and the configuration"
        );
    }
    let point = r#"{"type": "Point", "coordinates": [0, 0]}"#;
    let bow = r#"{"type": "Polygon", "coordinates": [[[0, 0], [4, 2], [4, 0], [0, 3], [0, 0]]]}"#;
    let open = r#"{"type": "Polygon", "coordinates": [[[0, 0], [8, 0], [8, 6], [0, 6]]]}"#;
    let outside = r#"{"type": "Polygon", "coordinates": [[[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]],
        [[20, 1], [22, 1], [22, 3], [20, 1]]]}"#;
    // Metres for centimetres: an 8 × 6 cm plate drawn as 0.08 × 0.06.
    let metres = r#"{"type": "Polygon", "coordinates": [[[0, 0], [0.08, 0], [0.08, 0.06], [0, 0.06], [0, 0]]]}"#;
    for (name, text, words) in [
        ("p.geojson", point, &["p.geojson", "Polygon"][..]),
        ("b.geojson", bow, &["b.geojson", "cross"]),
        ("o.geojson", open, &["o.geojson", "not closed"]),
        ("h.geojson", outside, &["h.geojson", "hole"]),
        ("m.geojson", metres, &["m.geojson", "outline", "cm"]),
    ] {
        refused_with_file(name, text, words);
    }
}

/// `brittle run --outline NAME` with NAME holding `text`: exit 2, each of
/// `words` (the file, what is wrong) in the message, no run folder.
fn refused_with_file(name: &str, text: &str, words: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), text).unwrap();
    let out = brittle(&["run", "--outline", name, "--out", "r"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for w in words {
        assert!(err.contains(w), "{w:?} not in {err}");
    }
    assert!(!dir.path().join("r").exists());
}
