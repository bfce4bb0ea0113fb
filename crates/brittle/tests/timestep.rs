//! The time step through the command line: a step count too large refused
//! (exit 2), blow-ups caught with exit status 3 and no folder left, a sweep
//! that records a blow-up and goes on. The time step's physics is
//! brittle-core's tests (`crates/brittle-core/tests/timestep.rs`).

use crate::common::brittle;
use brittle::config::Config;
use brittle::sim::Simulation;

/// A configuration whose step count would be astronomical (Δt_crit ≈ 1e-22 s
/// at density 1e-30) is refused before it runs, exit 2, naming time_step
/// and the count; max_steps lets it through.
#[test]
fn an_astronomical_step_count_is_refused() {
    let cfg = Config {
        density: 1e-30,
        ..crate::common::small_impact()
    };
    let err = Simulation::new(&cfg).err().expect("refused");
    assert_eq!(err.key, "time_step");
    assert!(err.allowed.contains("max_steps = 1e8"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let out = brittle(
        &[
            "run",
            "--out",
            "x",
            "--set",
            "density=1e-30",
            "--duration",
            "1e-3",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("time_step") && stderr.contains("max_steps"),
        "{stderr}"
    );
    assert!(!dir.path().join("x").exists());
    let ok = Config {
        max_steps: 1e30,
        ..cfg
    };
    assert!(Simulation::new(&ok).is_ok());
}

/// Every blow-up of issue 19 stops with exit status 3, a message with the
/// time, the worst polygon, the error and a safe step, and no folder.
#[test]
fn blow_ups_exit_3_and_leave_no_folder() {
    let cases: [&[&str]; 4] = [
        &["--set", "time_step=6.4e-6", "--duration", "4e-3"],
        &[
            "--radius",
            "6",
            "--set",
            "grain_modulus=1e30",
            "--set",
            "time_step=1e-7",
        ],
        &["--radius", "6", "--set", "time_step=1e-5"],
        &["--radius", "6", "--set", "time_step=9.99e-4"],
    ];
    for case in cases {
        let dir = tempfile::tempdir().unwrap();
        // Gear's: its steps above were chosen against its bound (Verlet's
        // is 6.4 × larger, and survives some of them).
        let mut args = vec![
            "run",
            "--threads",
            "1",
            "--out",
            "o",
            "--set",
            "integrator=\"gear\"",
        ];
        args.extend_from_slice(case);
        let out = brittle(&args, dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(3), "{case:?}: {err}");
        for word in [
            "numerical blow-up at t = ",
            "worst polygon",
            "E_0",
            "a step that would be safe: time_step = ",
        ] {
            assert!(err.contains(word), "{case:?}: `{word}` missing in {err}");
        }
        assert!(
            err.contains("warning: time_step = "),
            "{case:?}: no warning before: {err}"
        );
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert!(left.is_empty(), "{case:?} left {left:?}");
    }
}

/// A sweep records a blown-up run as failed in runs.csv, with its reason,
/// goes on with the others, and exits 3; no run folder looks finished.
#[test]
fn sweep_records_a_blow_up_and_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let out = brittle(
        &[
            "sweep",
            "--out",
            "s",
            "--radii",
            "4",
            "--energies",
            "1e6,2e6",
            "--seeds",
            "1",
            "--set",
            "time_step=2e-4",
            "--set",
            "duration=4e-3",
            "--jobs",
            "1",
        ],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    let csv = std::fs::read_to_string(dir.path().join("s/runs.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(lines[0].ends_with(",status,failure"), "{}", lines[0]);
    for l in &lines[1..] {
        assert!(
            l.contains(",failed,") && l.contains("numerical blow-up"),
            "{l}"
        );
    }
    let runs: Vec<_> = std::fs::read_dir(dir.path().join("s/runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(runs.iter().all(|p| p.is_file()), "{runs:?}");
}

/// A snapshot interval below the step is refused (exit 2), not a picture
/// per step; a projectile too fast for the step is warned about.
#[test]
fn snapshot_interval_below_the_step_and_a_too_fast_projectile() {
    let dir = tempfile::tempdir().unwrap();
    let out = brittle(
        &[
            "run",
            "--radius",
            "4",
            "--duration",
            "1e-5",
            "--snapshot-every",
            "1e-12",
            "--out",
            "o",
        ],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--snapshot-every") && err.contains("at least the time step"),
        "{err}"
    );
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    let out = brittle(
        &[
            "run",
            "--radius",
            "4",
            "--energy",
            "1e30",
            "--duration",
            "1e-6",
            "--out",
            "o",
        ],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("warning: the projectile moves"), "{err}");
}
