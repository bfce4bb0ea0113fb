//! Exact checkpoint/restart (issue 22): a run that goes on from any of its
//! checkpoints, on 1 or 2 threads, writes the same folder, byte for byte,
//! as the run never interrupted (but for summary.json's wall-clock fields);
//! a checkpoint of another build, format or configuration is refused.

use crate::common::{brittle, small_impact};
use brittle::checkpoint::{self, Header};
use brittle::config::{Config, Integrator};
use brittle::options::RunOptions;
use brittle::run::run;
use brittle::sim::Simulation;
use std::collections::BTreeMap;
use std::path::Path;

/// Every file under `dir` by relative path, summary.json without the
/// fields that differ between identical runs.
fn folder(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, out);
                continue;
            }
            let rel = path.strip_prefix(root).unwrap().display().to_string();
            let mut bytes = std::fs::read(&path).unwrap();
            if rel == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                for key in crate::common::CLOCK_KEYS {
                    v.as_object_mut()
                        .unwrap()
                        .remove(key)
                        .expect("a clock field");
                }
                for key in crate::common::PROCESS_KEYS {
                    v.as_object_mut().unwrap().remove(key);
                }
                bytes = v.to_string().into_bytes();
            }
            out.insert(rel, bytes);
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn assert_same_folder(a: &Path, b: &Path) {
    let (fa, fb) = (folder(a), folder(b));
    assert_eq!(
        fa.keys().collect::<Vec<_>>(),
        fb.keys().collect::<Vec<_>>(),
        "the same files"
    );
    for (name, bytes) in &fa {
        assert!(bytes == &fb[name], "{name} differs");
    }
}

/// A short impact with every kind of output: snapshots at three times and
/// the ParaView series, so the snapshot schedule and the states taken so
/// far are part of what a checkpoint must carry.
/// Gear at its default step (its 3 ms take enough steps for the copies a
/// checkpoint every 500 steps gives); Verlet has its own test below.
fn case() -> (Config, RunOptions) {
    let cfg = Config {
        duration: Some(3e-3),
        integrator: Integrator::Gear,
        ..small_impact()
    };
    let opts = RunOptions {
        snapshots: vec![3e-4, 1.7e-3, 2.9e-3],
        vtk: true,
        checkpoint_every: Some(4e-4),
        ..RunOptions::default()
    };
    (cfg, opts)
}

#[test]
fn a_run_resumed_from_any_checkpoint_is_byte_identical() {
    let (cfg, opts) = case();
    resumes_byte_identical(&cfg, &opts);
}

/// The plate: its force record so far is part of the state
/// (plate_force.csv of the resumed run must be the whole run's).
#[test]
fn a_plate_run_resumed_from_any_checkpoint_is_byte_identical() {
    let (cfg, opts) = case();
    let cfg = Config {
        loading: brittle::config::Loading::Plate,
        impact_angle_deg: 20.0,
        ..cfg
    };
    resumes_byte_identical(&cfg, &opts);
}

/// The platens: their force record and the work they did are part of the
/// state (platens.csv and the ledger of the resumed run must be the whole
/// run's).
#[test]
fn a_platen_run_resumed_from_any_checkpoint_is_byte_identical() {
    let (cfg, opts) = case();
    let cfg = Config {
        loading: brittle::config::Loading::Platens,
        platen_speed: Some(40.0),
        energy: Config::default().energy, // the input is the platens' work
        ..cfg
    };
    resumes_byte_identical(&cfg, &opts);
}

/// Velocity Verlet: its state (x, v, a) resumes as exactly as Gear's, and
/// a state made by one integrator is refused by the other, naming both.
#[test]
fn a_verlet_run_resumes_byte_identical_and_not_as_gear() {
    let (cfg, opts) = case();
    // A small fraction of Verlet's bound, so that the 3 ms take as many
    // steps as Gear's (the test copies a checkpoint every 500 steps).
    let verlet = Config {
        integrator: Integrator::Verlet,
        time_step_safety: Some(0.1),
        ..cfg.clone()
    };
    resumes_byte_identical(&verlet, &opts);
    let mut sim = Simulation::new(&cfg).unwrap();
    for _ in 0..10 {
        sim.step();
    }
    let err = Simulation::resume(&verlet, sim.save()).err().unwrap();
    assert!(
        matches!(
            err,
            brittle::sim::ResumeError::Integrator {
                saved: "gear",
                asked: "verlet"
            }
        ),
        "{err}"
    );
    let words = err.to_string();
    assert!(
        words.contains("integrator = \"gear\"") && words.contains("\"verlet\""),
        "{words}"
    );
}

fn resumes_byte_identical(cfg: &Config, opts: &RunOptions) {
    let (cfg, opts) = (cfg.clone(), opts.clone());
    let dir = tempfile::tempdir().unwrap();
    // The whole run, keeping a copy of each checkpoint as it appears (the
    // progress callback comes every 500 steps, the checkpoints every 4e-4 s).
    let tmp = dir
        .path()
        .join(format!(".whole.tmp-{}", std::process::id()));
    let mut copies: Vec<Vec<u8>> = Vec::new();
    run(&cfg, &opts, &dir.path().join("whole"), false, &mut |_| {
        if let Ok(bytes) = std::fs::read(tmp.join(checkpoint::FILE))
            && copies.last() != Some(&bytes)
        {
            copies.push(bytes);
        }
    })
    .unwrap();
    assert!(copies.len() >= 4, "{} checkpoints seen", copies.len());
    assert!(!tmp.exists());
    for (k, threads) in [(0, 1), (copies.len() / 2, 2), (copies.len() - 1, 1)] {
        // A dead run's temporary folder with that checkpoint: the next run
        // of that name goes on from it.
        let name = format!("resumed{k}");
        let dead = dir.path().join(format!(".{name}.tmp-1"));
        std::fs::create_dir(&dead).unwrap();
        std::fs::write(dead.join(checkpoint::FILE), &copies[k]).unwrap();
        // Killed while writing the next one: its partial file goes too.
        std::fs::write(dead.join("..checkpoint.part-1"), &copies[k][..100]).unwrap();
        let mut first_step = None;
        let resumed = dir.path().join(&name);
        let opts = RunOptions {
            threads,
            ..opts.clone()
        };
        run(&cfg, &opts, &resumed, false, &mut |sim| {
            first_step.get_or_insert(sim.steps());
        })
        .unwrap();
        assert!(first_step.unwrap() > 0, "checkpoint {k} was taken up");
        assert!(!dead.exists(), "the dead temporary became the run");
        assert_same_folder(&dir.path().join("whole"), &resumed);
    }
}

#[test]
fn a_checkpoint_of_another_configuration_build_or_format_is_not_taken_up() {
    let (cfg, opts) = case();
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir
        .path()
        .join(format!(".whole.tmp-{}", std::process::id()));
    let mut copy = None;
    run(&cfg, &opts, &dir.path().join("whole"), false, &mut |_| {
        if copy.is_none() {
            copy = std::fs::read(tmp.join(checkpoint::FILE)).ok();
        }
    })
    .unwrap();
    let copy = copy.expect("a checkpoint");
    let (header, body) = {
        let dead = dir.path().join("read");
        std::fs::create_dir(&dead).unwrap();
        std::fs::write(dead.join(checkpoint::FILE), &copy).unwrap();
        let (h, b) = checkpoint::read(&dead.join(checkpoint::FILE)).unwrap();
        (h, b.unwrap())
    };
    assert_eq!(header, Header::of(&cfg).unwrap());
    let plant = |name: &str, header: &Header| {
        let dead = dir.path().join(format!(".{name}.tmp-1"));
        std::fs::create_dir(&dead).unwrap();
        checkpoint::write(&dead, header, &body).unwrap();
        dead
    };
    // Another build: a plain run starts afresh (and removes it) ...
    let foreign = Header {
        arithmetic: "0123456789abcdef".into(),
        ..header.clone()
    };
    let dead = plant("fresh", &foreign);
    let mut first_step = None;
    run(&cfg, &opts, &dir.path().join("fresh"), false, &mut |sim| {
        first_step.get_or_insert(sim.steps());
    })
    .unwrap();
    assert_eq!(first_step, Some(0));
    assert!(!dead.exists());
    assert_same_folder(&dir.path().join("whole"), &dir.path().join("fresh"));
    // ... and `--resume` refuses it, exit status 2, saying why.
    plant("b", &foreign);
    let out = brittle(&["run", "--resume", "b", "--threads", "1"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--resume") && err.contains("arithmetic fingerprint 0123456789abcdef"),
        "{err}"
    );
    // Another format: refused by --resume, named.
    plant(
        "c",
        &Header {
            format: checkpoint::FORMAT + 1,
            ..header.clone()
        },
    );
    let out = brittle(&["run", "--resume", "c"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("format is {}", checkpoint::FORMAT + 1)),
        "{err}"
    );
    // A truncated file, and none at all.
    let dead = dir.path().join(".d.tmp-1");
    std::fs::create_dir(&dead).unwrap();
    std::fs::write(dead.join(checkpoint::FILE), &copy[..copy.len() / 2]).unwrap();
    let out = brittle(&["run", "--resume", "d"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("not a readable checkpoint"), "{err}");
    let out = brittle(&["run", "--resume", "nothing"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--checkpoint-every"), "{err}");
    // Another configuration: a run of it starts afresh.
    plant("other", &header);
    let other = Config {
        seed: cfg.seed + 1,
        ..cfg.clone()
    };
    let mut first_step = None;
    run(
        &other,
        &opts,
        &dir.path().join("other"),
        false,
        &mut |sim| {
            first_step.get_or_insert(sim.steps());
        },
    )
    .unwrap();
    assert_eq!(first_step, Some(0));
}

/// The process killed (SIGKILL) at several moments after its first
/// checkpoint; `brittle run --resume` goes on, on another thread count.
#[test]
fn a_killed_run_resumes_to_the_same_folder() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "run",
        "--radius",
        "6",
        "--energy",
        "1.44e7",
        "--duration",
        "6e-3",
        "--checkpoint-every",
        "3e-4",
        "--snapshots",
        "1e-3,4e-3",
    ];
    let whole = brittle(
        &[&args[..], &["--threads", "1", "--out", "whole"]].concat(),
        dir.path(),
    );
    assert!(whole.status.success(), "{whole:?}");
    for (k, (delay_ms, threads)) in [(0u64, "2"), (60, "1"), (150, "2")].into_iter().enumerate() {
        let name = format!("killed{k}");
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_brittle"))
            .args(args)
            .args(["--threads", "1", "--out", &name])
            .current_dir(dir.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let tmp = dir.path().join(format!(".{name}.tmp-{}", child.id()));
        let t0 = std::time::Instant::now();
        while !tmp.join(checkpoint::FILE).exists() {
            assert!(t0.elapsed().as_secs() < 60, "no checkpoint appeared");
            assert!(
                child.try_wait().unwrap().is_none(),
                "finished before its checkpoint"
            );
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        child.kill().unwrap();
        child.wait().unwrap();
        if dir.path().join(&name).exists() {
            // It finished before the kill: nothing to resume; still the same.
            assert_same_folder(&dir.path().join("whole"), &dir.path().join(&name));
            continue;
        }
        let out = brittle(
            &["run", "--resume", &name, "--threads", threads],
            dir.path(),
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        assert!(err.contains("going on from the checkpoint"), "{err}");
        assert_same_folder(&dir.path().join("whole"), &dir.path().join(&name));
        assert!(!tmp.exists());
    }
}

/// A sweep killed while its run was in flight goes on with that run from
/// its checkpoint when started again, and the run comes out the same as in
/// a sweep never interrupted.
#[test]
fn a_sweep_started_again_goes_on_with_its_killed_runs() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = |out: &str| -> Vec<String> {
        [
            "sweep",
            "--radii",
            "6",
            "--energies",
            "1.44e7",
            "--seeds",
            "1",
            "--set",
            "duration=6e-3",
            "--checkpoint-every",
            "3e-4",
            "--jobs",
            "1",
            "--out",
            out,
        ]
        .map(String::from)
        .to_vec()
    };
    let args = sweep("whole");
    let whole = brittle(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        dir.path(),
    );
    assert!(whole.status.success(), "{whole:?}");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(sweep("killed"))
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let runs = dir.path().join("killed/runs");
    let t0 = std::time::Instant::now();
    let has_checkpoint = || {
        std::fs::read_dir(&runs).is_ok_and(|d| {
            d.filter_map(|e| e.ok())
                .any(|e| e.path().join(checkpoint::FILE).exists())
        })
    };
    while !has_checkpoint() {
        assert!(t0.elapsed().as_secs() < 60, "no checkpoint appeared");
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before its checkpoint"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let again = brittle(
        &sweep("killed")
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        dir.path(),
    );
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(again.status.success(), "{err}");
    assert!(err.contains("went on from its checkpoint at t = "), "{err}");
    let name = "runs/R6_E1.44e7_seed1";
    assert_same_folder(
        &dir.path().join("whole").join(name),
        &dir.path().join("killed").join(name),
    );
    let left: Vec<_> = std::fs::read_dir(&runs)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}
