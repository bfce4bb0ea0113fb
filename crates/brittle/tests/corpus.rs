//! A corpus of bad inputs (issue 22): each command, the exit status it must
//! end with, and words its message must contain. Each case runs in a fresh
//! folder holding the fixtures below; none may panic, and none may leave
//! anything behind but the fixtures (a refused command changes nothing).

use crate::common::brittle;
use std::path::Path;

/// Files and folders every case finds in its working folder.
fn fixtures(dir: &Path) {
    let w = |p: &str, text: &str| {
        let path = dir.join(p);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    w("unknown_key.toml", "radus = 3.0\n");
    w("wrong_type.toml", "radius = \"big\"\n");
    w("negative.toml", "radius = -1.0\n");
    w("not_toml.toml", "radius = = 3\n");
    w("afile", "keep\n");
    w(
        "plan_unknown.toml",
        "radii = [4.0]\nenergies = [1e7]\nseeds = [1]\nfoo = 1\n[config]\n",
    );
    w(
        "plan_negative.toml",
        "radii = [4.0]\nenergies = [-1e7]\nseeds = [1]\n[config]\n",
    );
    w(
        "plan_limit.toml",
        "radii = [4.0]\nenergies = [1e7]\nseeds = [1]\n[[limits]]\nradius = 4.0\nmax_seeds = 0\n[config]\n",
    );
    // A run folder whose files do not parse.
    w("broken_run/config.toml", "radius = 4.0\n");
    w("broken_run/summary.json", "{\"radius\": 4");
    w("broken_run/beams.csv", "id,t_break\nx,1\n");
    // A sweep folder with one damaged run, and one with none.
    w("damaged/runs/R4_E1e7_seed1/config.toml", "radius = 4.0\n");
    w("damaged/runs/R4_E1e7_seed1/summary.json", "{");
    w("damaged/runs/R4_E1e7_seed1/fragments.csv", "mass\n");
    std::fs::create_dir_all(dir.join("no_runs/runs")).unwrap();
}

/// Every path under `dir`, relative, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    out.sort();
    out
}

/// (arguments, exit status, words the message must contain).
const CORPUS: &[(&str, i32, &[&str])] = &[
    // run: the disc and the projectile
    ("run --radius -3 --out o", 2, &["radius", "-3"]),
    ("run --radius 0 --out o", 2, &["radius"]),
    ("run --radius NaN --out o", 2, &["radius"]),
    ("run --radius inf --out o", 2, &["radius"]),
    ("run --radius 1e9 --out o", 2, &["radius"]),
    ("run --energy -1 --out o", 2, &["energy"]),
    ("run --energy 0 --out o", 2, &["energy"]),
    ("run --energy NaN --out o", 2, &["energy"]),
    ("run --duration 0 --out o", 2, &["duration"]),
    ("run --duration -1 --out o", 2, &["duration"]),
    ("run --duration inf --out o", 2, &["duration"]),
    ("run --seed -1 --out o", 2, &["--seed"]),
    ("run --seed 1.5 --out o", 2, &["--seed"]),
    ("run --seed x --out o", 2, &["--seed"]),
    ("run --radius 4 --radius 5 --out o", 2, &["--radius"]),
    // run: the run's options
    ("run --threads 0 --out o", 2, &["--threads"]),
    ("run --threads -1 --out o", 2, &["--threads"]),
    ("run --snapshot-every 0 --out o", 2, &["--snapshot-every"]),
    (
        "run --snapshot-every -1e-4 --out o",
        2,
        &["--snapshot-every"],
    ),
    (
        "run --radius 4 --snapshot-every 1e-12 --out o",
        2,
        &["--snapshot-every", "time step"],
    ),
    ("run --snapshots 1e-4,-1 --out o", 2, &["--snapshots"]),
    ("run --snapshots abc --out o", 2, &["--snapshots"]),
    (
        "run --crack-angle-deg 60 --out o",
        2,
        &["--crack-angle-deg"],
    ),
    (
        "run --crack-angle-deg -5 --out o",
        2,
        &["--crack-angle-deg"],
    ),
    ("run --radios 4 --out o", 2, &["--radios"]),
    ("nosuchcommand", 2, &["nosuchcommand"]),
    // run: configuration keys
    ("run --set frixion=0.2 --out o", 2, &["frixion"]),
    ("run --set radius=\"big\" --out o", 2, &["radius"]),
    ("run --set radius --out o", 2, &["radius", "KEY=VALUE"]),
    ("run --set =3 --out o", 2, &["KEY=VALUE"]),
    ("run --set time_step=-1 --out o", 2, &["time_step"]),
    (
        "run --set time_step=\"fast\" --out o",
        2,
        &["time_step", "auto"],
    ),
    (
        "run --set time_step_safety=5 --out o",
        2,
        &["time_step_safety"],
    ),
    (
        "run --set time_step_safety=0 --out o",
        2,
        &["time_step_safety"],
    ),
    (
        "run --set max_energy_error=-1 --out o",
        2,
        &["max_energy_error"],
    ),
    ("run --set density=0 --out o", 2, &["density"]),
    ("run --set grain_modulus=-1 --out o", 2, &["grain_modulus"]),
    ("run --set cell_size=0 --out o", 2, &["cell_size"]),
    (
        "run --set damping_ratio=-0.1 --out o",
        2,
        &["damping_ratio"],
    ),
    ("run --set strain_max=-1 --out o", 2, &["strain_max"]),
    (
        "run --set projectile_mass=-5 --out o",
        2,
        &["projectile_mass"],
    ),
    (
        "run --set projectile_shells=11 --out o",
        2,
        &["projectile_shells"],
    ),
    (
        "run --set projectile_shells=2 --out o",
        2,
        &["projectile_shells", "\"shells\""],
    ),
    (
        "run --set projectile_mass=\"heavy\" --out o",
        2,
        &["projectile_mass", "\"fraction\""],
    ),
    (
        "run --crack-zone -1 --out o",
        2,
        &["--crack-zone", "≥ 0 cm"],
    ),
    (
        "run --crack-turn-deg 100 --out o",
        2,
        &["--crack-turn-deg", "[0, 90]"],
    ),
    (
        "run --crack-direction-length 0 --out o",
        2,
        &["--crack-direction-length"],
    ),
    (
        "run --checkpoint-every 0 --out o",
        2,
        &["--checkpoint-every", "> 0 s"],
    ),
    (
        "run --checkpoint-every -1e-3 --out o",
        2,
        &["--checkpoint-every"],
    ),
    ("run --resume o --energy 1e7", 2, &["--resume", "--energy"]),
    (
        "run --resume nowhere",
        2,
        &["--resume", "holds a checkpoint"],
    ),
    (
        "sweep --radii 6 --energies 1e7 --seeds 1 --checkpoint-every nan --out s",
        2,
        &["--checkpoint-every"],
    ),
    (
        "run --set projectile_mass_fraction=0.6 --out o",
        2,
        &["projectile_mass_fraction", "(0, 0.5)"],
    ),
    ("run --set beam_model=\"timo\" --out o", 2, &["beam_model"]),
    ("run --set poisson_ratio=0.7 --out o", 2, &["poisson_ratio"]),
    ("run --set friction=-1 --out o", 2, &["friction"]),
    // run: configuration files and the output folder
    ("run --config nosuch.toml --out o", 2, &["nosuch.toml"]),
    ("run --config unknown_key.toml --out o", 2, &["radus"]),
    ("run --config wrong_type.toml --out o", 2, &["radius"]),
    ("run --config negative.toml --out o", 2, &["radius"]),
    ("run --config not_toml.toml --out o", 2, &["not_toml.toml"]),
    ("run --radius 4 --out afile", 2, &["--out", "afile"]),
    (
        "run --radius 4 --out afile --force",
        2,
        &["--out", "a folder"],
    ),
    ("run --radius 4 --out afile/inside", 2, &["--out"]),
    // sweep: the plan
    ("sweep --out s --energy-range 3:1:4", 2, &["--energy-range"]),
    ("sweep --out s --energy-range 1:2", 2, &["--energy-range"]),
    ("sweep --out s --energy-range a:b:3", 2, &["--energy-range"]),
    (
        "sweep --out s --energy-range 1e7:2e7:1",
        2,
        &["--energy-range"],
    ),
    (
        "sweep --out s --energy-range 1e7:2e7:100000000",
        2,
        &["--energy-range"],
    ),
    (
        "sweep --out s --energy-range 1e7:2e7:3:cubic",
        2,
        &["--energy-range"],
    ),
    (
        "sweep --out s --energies 1e7 --energy-range 1e7:2e7:3",
        2,
        &["--energy-range"],
    ),
    ("sweep --out s --energies -1e7", 2, &["energies"]),
    ("sweep --out s --energies 0", 2, &["energies"]),
    ("sweep --out s --energies x", 2, &["--energies"]),
    ("sweep --out s --energies 1e7 --shard 4/3", 2, &["shard"]),
    ("sweep --out s --energies 1e7 --shard 0/3", 2, &["shard"]),
    ("sweep --out s --energies 1e7 --shard a/b", 2, &["shard"]),
    ("sweep --out s --preset nope", 2, &["--preset", "scaling"]),
    ("sweep --out s --plan nosuch.toml", 2, &["nosuch.toml"]),
    ("sweep --out s --plan plan_unknown.toml", 2, &["foo"]),
    ("sweep --out s --plan plan_negative.toml", 2, &["energies"]),
    (
        "sweep --out s --plan plan_limit.toml",
        2,
        &["limits.max_seeds"],
    ),
    (
        "sweep --out s --plan plan_negative.toml --preset paper",
        2,
        &["--plan", "--preset"],
    ),
    ("sweep --out s --energies 1e7 --seeds 0", 2, &["--seeds"]),
    (
        "sweep --out s --energies 1e7 --seeds 100000000000",
        2,
        &["--seeds"],
    ),
    ("sweep --out s --energies 1e7 --seed-list -1", 2, &["seed"]),
    (
        "sweep --out s --energies 1e7 --threads 0",
        2,
        &["--threads"],
    ),
    ("sweep --out s --energies 1e7 --jobs 0", 2, &["--jobs"]),
    ("sweep --out s --energies 1e7 --radii -3", 2, &["radii"]),
    ("sweep --out s --energies 1e7 --radii 0", 2, &["radii"]),
    (
        "sweep --out s --energies 1e7 --reference-radius -20 --scale-energy-with-mass",
        2,
        &["reference_radius"],
    ),
    (
        "sweep --out s --energies 1e7 --set strain_max=-1",
        2,
        &["strain_max"],
    ),
    (
        "sweep --out s --energies 1e7 --set frixion=1",
        2,
        &["frixion"],
    ),
    ("sweep --out afile --energies 1e7", 2, &["--out"]),
    (
        "sweep --out broken_run --energies 1e7",
        2,
        &["not a run folder"],
    ),
    (
        "sweep --out s --energies 1e7 --status --seeds 100000000000",
        2,
        &["--seeds"],
    ),
    // analyze, compare, render
    ("analyze nosuch", 2, &["DIR", "nosuch"]),
    ("analyze .", 2, &["DIR"]),
    ("analyze no_runs", 2, &["DIR", "no_runs"]),
    (
        "analyze damaged",
        2,
        &[
            "invalid file",
            "summary.json",
            "line",
            "1 damaged run folder",
        ],
    ),
    ("analyze --ec nope damaged", 2, &["--ec"]),
    ("compare nosuch no_runs", 2, &["nosuch"]),
    ("compare no_runs damaged --alpha 2", 2, &["--alpha"]),
    ("compare no_runs damaged --alpha 0", 2, &["--alpha"]),
    ("compare no_runs", 2, &["OTHERS"]),
    ("render nowhere --gif", 2, &["RUN"]),
    ("render broken_run", 2, &["broken_run"]),
];

#[test]
fn every_bad_input_is_refused_with_its_status_and_words() {
    assert!(CORPUS.len() > 60, "{} cases", CORPUS.len());
    let mut failures = Vec::new();
    for &(line, status, words) in CORPUS {
        let dir = tempfile::tempdir().unwrap();
        fixtures(dir.path());
        let before = listing(dir.path());
        let args: Vec<&str> = line.split(' ').collect();
        let out = brittle(&args, dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        let mut why = Vec::new();
        if out.status.code() != Some(status) {
            why.push(format!("exit {:?}, not {status}", out.status.code()));
        }
        for w in words {
            if !err.contains(w) {
                why.push(format!("no `{w}` in the message"));
            }
        }
        if err.contains("panicked") {
            why.push("panicked".into());
        }
        let after = listing(dir.path());
        if after != before {
            let new: Vec<_> = after.iter().filter(|p| !before.contains(p)).collect();
            why.push(format!("left {new:?}"));
        }
        if !why.is_empty() {
            failures.push(format!(
                "`brittle {line}`: {}\n    {}",
                why.join("; "),
                err.trim()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases:\n{}",
        failures.len(),
        CORPUS.len(),
        failures.join("\n")
    );
}
