//! `brittle sweep`: radii × energies × seeds, one run per worker, resumable and
//! crash-safe. Instead of energies, a sweep may vary the loading's own
//! control parameter ([`crate::config::Control`]: the plate's or the collision's speed,
//! the explosion's strain rate); E_0 then follows run by run.
//!
//! * A run is finished when its folder `DIR/runs/<name>` exists: [`crate::run`]
//!   writes it under a temporary name and renames it last, so a killed sweep
//!   (SIGKILL included) leaves at most temporary folders, which the next start
//!   removes and runs again.
//! * `runs.csv` is rebuilt from the finished folders' `summary.json` after
//!   every sweep, sorted by radius, sweep point, seed (`run_order`), so it
//!   cannot disagree with them.
//! * A run that fails (a numerical blow-up, exit status 3 for `brittle run`)
//!   leaves no folder but a record `DIR/runs/<name>.failed.json` (its
//!   radius, energy, seed and reason), which `runs.csv` lists with
//!   `status = failed`; the sweep goes on with the rest. The next sweep runs
//!   it again (and removes the record if it then finishes).
//! * Each run is a pure function of its resolved configuration, so results do
//!   not depend on the number of workers or on the order they finish in.
//! * `--shard K/N` takes the runs whose index in the sorted list is ≡ K−1 (mod N):
//!   the shards of one plan partition it exactly.
//! * Runs start seed by seed within each radius (all energies of seed 1, then
//!   of seed 2, …; see [`execution_order`]), so a sweep stopped part-way has
//!   every energy at its first seeds: its analysis is a smaller study, not a
//!   truncated energy axis.
//! * `DIR/fingerprint.toml` records the arithmetic fingerprint
//!   ([`crate::fingerprint`]) of the build that made the runs. A build whose
//!   fingerprint differs is refused before it adds a run (exit 2), unless the
//!   mix is allowed on purpose; see [`check_fingerprint`].

mod checks;
pub mod locate;
mod plan;
mod status;

pub use checks::{check_fingerprint, fingerprint_check};
pub use locate::{Locate, locate_sweep};
pub use plan::*;
pub use status::*;
// The study folder's table and records, where callers of the sweep found
// them before it had a module of its own.
pub use crate::study::{
    FINGERPRINT_FILE, FailureRecord, FingerprintCheck, FolderFingerprint, RunRow, RunScan,
    failed_runs, finished_runs, recorded_fingerprint, scan_runs, write_runs_csv, write_runs_csv_of,
};

use crate::config::ConfigError;
use crate::error::RunError;
use crate::files::write_atomic;
use crate::options::RunOptions;
use crate::output::read::check_run_folder;
use crate::run::run;
use crate::study::*;
use checks::{refuse_another_axis, refuse_foreign_runs};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What happened to one job.
#[derive(Debug)]
pub enum Outcome {
    /// Ran now.
    Ran,
    /// Ran now, going on from the checkpoint of a killed run of it at this
    /// simulated time (s).
    Resumed(f64),
    /// Ran again: a folder under its name was damaged (the reason; see
    /// [`check_run_folder`]), and was removed.
    Redone(String),
    /// Its folder already existed.
    Skipped,
    /// Another process (a second sweep, a shard) is running it now.
    Busy,
    /// It failed.
    Failed(RunError),
}

/// The order in which [`sweep`] starts `jobs` (indices into it): by radius,
/// then seed, then energy. Any prefix of it holds whole seeds' energy scans.
/// Results do not depend on it; only what a stopped sweep has finished does.
pub fn execution_order(jobs: &[Job]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| {
        let (a, b) = (&jobs[a], &jobs[b]);
        a.radius
            .total_cmp(&b.radius)
            .then(a.seed.cmp(&b.seed))
            .then(a.value.total_cmp(&b.value))
    });
    order
}

/// The names of the runs in `runs` whose dead temporary holds a checkpoint.
fn checkpointed_runs(runs: &Path) -> std::io::Result<Vec<String>> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(runs)? {
        let entry = entry?;
        if let Some(name) = crate::run::temporary_of(&entry.file_name().to_string_lossy())
            && crate::checkpoint::has_checkpoint(&entry.path())
        {
            names.push(name.to_string());
        }
    }
    names.sort();
    Ok(names)
}

/// Run the `jobs` of `plan` into `sweep_dir` with `workers` runs at once,
/// each with `run_opts` (its threads; `lean` folders or full ones);
/// `report(job, outcome, done, total)` is called as each finishes. A build
/// whose arithmetic differs from the folder's runs is refused unless
/// `allow_mixed` ([`check_fingerprint`]). Returns the outcomes in job order.
pub fn sweep(
    plan: &Plan,
    jobs: &[Job],
    sweep_dir: &Path,
    workers: usize,
    run_opts: &RunOptions,
    allow_mixed: bool,
    report: &(dyn Fn(&Job, &Outcome, usize, usize) + Sync),
) -> Result<Vec<Outcome>, RunError> {
    let runs = prepare(plan, jobs, sweep_dir, allow_mixed)?;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| RunError::Io { path, source }
    };
    // Killed runs with a checkpoint first: they go on from it and finish soonest.
    let mut order = execution_order(jobs);
    let in_flight = checkpointed_runs(&runs).map_err(io(&runs))?;
    order.sort_by_key(|&k| !in_flight.contains(&jobs[k].name()));
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let outcomes: Mutex<Vec<Option<Outcome>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..workers.max(1).min(jobs.len().max(1)) {
            s.spawn(|| {
                while let Some(&k) = order.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let job = &jobs[k];
                    let outcome = run_job(plan, job, &runs, run_opts);
                    let n = done.fetch_add(1, Ordering::SeqCst) + 1;
                    report(job, &outcome, n, jobs.len());
                    outcomes.lock().expect("no worker panicked")[k] = Some(outcome);
                }
            });
        }
    });
    write_runs_csv(sweep_dir).map_err(io(sweep_dir))?;
    Ok(outcomes
        .into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|o| o.expect("every job ran"))
        .collect())
}

/// What a sweep does before its first run: the plan checked, the folder
/// made, dead temporaries removed, foreign runs (of `jobs`) and another
/// axis refused, the arithmetic checked, the plan written. Returns the
/// runs folder.
pub(crate) fn prepare(
    plan: &Plan,
    jobs: &[Job],
    sweep_dir: &Path,
    allow_mixed: bool,
) -> Result<PathBuf, RunError> {
    plan.validate()?;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| RunError::Io { path, source }
    };
    let runs = sweep_dir.join("runs");
    if sweep_dir.join("summary.json").is_file() {
        return Err(RunError::Usage(ConfigError {
            key: "--out".into(),
            value: sweep_dir.display().to_string(),
            allowed: "a sweep folder, not a run folder (it has a summary.json)".into(),
        }));
    }
    std::fs::create_dir_all(&runs).map_err(|e| {
        RunError::Usage(ConfigError {
            key: "--out".into(),
            value: sweep_dir.display().to_string(),
            allowed: format!("a writable folder ({e})"),
        })
    })?;
    crate::run::clean_dead_temporaries(&runs).map_err(io(&runs))?;
    refuse_foreign_runs(plan, jobs, &runs)?;
    refuse_another_axis(plan, &runs)?;
    check_fingerprint(plan, sweep_dir, allow_mixed)?;
    // The plan of the latest command: a sweep extended with more energies or
    // seeds records the extended plan (runs.csv lists every finished run).
    let plan_path = sweep_dir.join("plan.toml");
    let text = toml::to_string(plan).expect("a plan serialises");
    write_atomic(&plan_path, text.as_bytes()).map_err(io(&plan_path))?;
    Ok(runs)
}

/// Run one job of `plan` into the runs folder `runs`, as [`sweep`] does: a
/// finished folder is skipped, a damaged one removed and run again, a
/// blow-up recorded (`<name>.failed.json`), a run another process holds
/// left to it ([`Outcome::Busy`]).
pub(crate) fn run_job(plan: &Plan, job: &Job, runs: &Path, run_opts: &RunOptions) -> Outcome {
    let out: PathBuf = runs.join(job.name());
    // A folder under the run's name that does not parse
    // is not finished: it goes, and the run runs again.
    let damaged = match out.exists() {
        true => check_run_folder(&out).err(),
        false => None,
    };
    let removed = match &damaged {
        Some(_) => std::fs::remove_dir_all(&out).map_err(|source| RunError::Io {
            path: out.clone(),
            source,
        }),
        None => Ok(()),
    };
    if out.exists() && damaged.is_none() {
        Outcome::Skipped
    } else if let Err(e) = removed {
        Outcome::Failed(e)
    } else {
        let record = failure_path(runs, job);
        let mut from = None;
        let result = run(&plan.config_of(job), run_opts, &out, false, &mut |sim| {
            from.get_or_insert((sim.steps(), sim.time()));
        });
        // A record of an earlier failure goes when the run
        // finishes; a blow-up (not an I/O or usage error,
        // which says nothing about the run) writes one.
        match result {
            Ok(_) => {
                let _ = std::fs::remove_file(&record);
                match (&damaged, from) {
                    (Some(why), _) => Outcome::Redone(why.to_string()),
                    (None, Some((steps, t))) if steps > 0 => Outcome::Resumed(t),
                    (None, _) => Outcome::Ran,
                }
            }
            Err(RunError::Busy(_)) => Outcome::Busy,
            // Finished by another process since the check above.
            Err(RunError::Usage(_)) if out.exists() => Outcome::Skipped,
            Err(e) => {
                if matches!(e, RunError::BlowUp(_)) {
                    let text = serde_json::to_string_pretty(&FailureRecord {
                        radius: job.radius,
                        control: job.control,
                        energy: job.value,

                        seed: job.seed,
                        failure: e.to_string(),
                    })
                    .expect("a record serialises");
                    let _ = write_atomic(&record, text.as_bytes());
                }
                Outcome::Failed(e)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::status::median;
    use super::*;
    use crate::config::{Config, Control};

    /// A finished run folder for `job` in the sweep folder `dir`: the golden
    /// run's summary (its wall time set to `wall`) and fragments, and a
    /// configuration.
    fn finished_folder(dir: &Path, job: &Job, wall: f64) {
        let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/R10_E4e7_seed1");
        let run = dir.join("runs").join(job.name());
        std::fs::create_dir_all(&run).unwrap();
        let text = std::fs::read_to_string(golden.join("summary.json")).unwrap();
        let mut summary: serde_json::Value = serde_json::from_str(&text).unwrap();
        summary["wall_seconds"] = wall.into();
        std::fs::write(run.join("summary.json"), summary.to_string()).unwrap();
        std::fs::copy(golden.join("fragments.csv"), run.join("fragments.csv")).unwrap();
        std::fs::write(run.join("config.toml"), Config::default().to_toml()).unwrap();
    }

    #[test]
    fn a_run_the_cap_did_not_stop_counts_under_another_cap() {
        // One run at R = 10 cm made under the default cap (0.05 s), which
        // it ended at `duration`; the plan now gives R = 10 its own cap.
        let tmp = tempfile::tempdir().unwrap();
        let job = Job::of_energy(10.0, 4e7, 1);
        let with_cap = |cap: Option<f64>| Plan {
            radii: vec![10.0],
            energies: vec![4e7],
            seeds: vec![1],
            scale_energy_with_mass: false,
            limits: cap
                .map(|t| RadiusLimit {
                    radius: 10.0,
                    max_seeds: None,
                    energy_window: None,
                    locate_max_runs: None,
                    max_duration: Some(t),
                })
                .into_iter()
                .collect(),
            ..plan()
        };
        // A run that ended at `duration` (s) after 1,000 steps, its summary
        // with or without its time step.
        let made_as = |duration: f64, friction: f64, with_step: bool| {
            finished_folder(tmp.path(), &job, 1.0);
            let run = tmp.path().join("runs").join(job.name());
            let text = std::fs::read_to_string(run.join("summary.json")).unwrap();
            let mut summary: serde_json::Value = serde_json::from_str(&text).unwrap();
            summary["duration"] = duration.into();
            summary["steps"] = 1000.into();
            summary["time_step"] = if with_step { duration / 1000.0 } else { 0.0 }.into();
            std::fs::write(run.join("summary.json"), summary.to_string()).unwrap();
            let cfg = Config {
                friction,
                ..with_cap(None).config_of(&job).resolved()
            };
            assert_eq!(cfg.max_duration, 0.05);
            std::fs::write(run.join("config.toml"), cfg.to_toml()).unwrap();
        };
        let made = |duration, friction| made_as(duration, friction, true);
        let check = |cap: Option<f64>| {
            let plan = with_cap(cap);
            assert_eq!(plan.config_of(&job).max_duration, cap.unwrap_or(0.05));
            refuse_foreign_runs(&plan, std::slice::from_ref(&job), &tmp.path().join("runs"))
        };
        let friction = Config::default().friction;
        // Ended at 0.02 s by the quiet rule: the same run under any cap
        // above that, not under one it would have reached.
        made(0.02, friction);
        check(None).unwrap();
        check(Some(0.1)).unwrap();
        check(Some(0.03)).unwrap();
        let e = check(Some(0.015)).unwrap_err().to_string();
        assert!(
            e.contains("it ran to 0.02 s") && e.contains("0.015 s"),
            "{e}"
        );
        // Stopped by its cap: under a larger one it would have gone on.
        made(0.05, friction);
        check(None).unwrap();
        let e = check(Some(0.1)).unwrap_err().to_string();
        assert!(
            e.contains("--out") && e.contains("stopped at its max_duration = 0.05 s"),
            "{e}"
        );
        // Stopped by its cap a fifth of a step before it (Δt = 5e-5 s):
        // refused, also when its summary has no time step (then Δt is its
        // duration over its steps).
        for with_step in [true, false] {
            made_as(0.05 - 1e-5, friction, with_step);
            let e = check(Some(0.1)).unwrap_err().to_string();
            assert!(e.contains("stopped at its max_duration"), "{e}");
        }
        // The plan says where its cap cuts every run short.
        assert_eq!(with_cap(Some(0.1)).cut_short(), vec![]);
        assert_eq!(with_cap(Some(4e-3)).cut_short(), vec![(10.0, 5e-3, 4e-3)]);
        // Another difference besides the cap is a foreign run.
        made(0.02, 2.0 * friction);
        let e = check(Some(0.1)).unwrap_err().to_string();
        assert!(
            e.contains("config.toml differs") && !e.contains("stopped at"),
            "{e}"
        );
    }

    #[test]
    fn a_run_name_says_its_axis() {
        for (name, c) in [
            ("R20_E1.6e8_seed1", Some(Control::Energy)),
            ("R20_v1.5e2_seed3", Some(Control::ImpactSpeed)),
            ("R7.5_V3e2_seed1.failed.json", Some(Control::CollisionSpeed)),
            ("R20_rate1.3e1_seed2", Some(Control::StrainRate)),
            ("notes.txt", None),
            ("R20_Ex_seed1", None),
        ] {
            assert_eq!(control_of_name(name), c, "{name}");
        }
        for control in [Control::Energy, Control::ImpactSpeed, Control::StrainRate] {
            let job = Job {
                radius: 20.0,
                control,
                value: 150.0,
                seed: 1,
            };
            assert_eq!(control_of_name(&job.name()), Some(control));
        }
    }

    /// Runs over speeds in a folder of energies: refused before anything
    /// runs, naming the axis and a run of the other.
    #[test]
    fn a_folder_holds_one_axis() {
        let dir = tempfile::tempdir().unwrap();
        let runs = dir.path().join("runs");
        std::fs::create_dir_all(runs.join("R20_E1e8_seed1")).unwrap();
        let mut plan = Plan::bare();
        plan.energies = vec![2e8];
        refuse_another_axis(&plan, &runs).unwrap();
        plan.config.loading = crate::config::Loading::Plate;
        plan.speeds = vec![150.0];
        plan.energies = vec![];
        let e = refuse_another_axis(&plan, &runs).unwrap_err().to_string();
        assert!(
            e.contains("--speeds") && e.contains("R20_E1e8_seed1"),
            "{e}"
        );
    }

    /// A runs.csv row is its summary: every field they share has the same
    /// value, and the row's own fields are only these few. A field added to
    /// RunRow and not mapped in [`RunRow::of`] fails here (one added to
    /// Summary alone is not a column, and need not be).
    #[test]
    fn a_run_row_is_its_summary() {
        let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/R10_E4e7_seed1");
        let summary = crate::output::read::read_summary(&golden).unwrap();
        let row = RunRow::of(&summary, "runs/x".into());
        let (s, r) = (
            serde_json::to_value(&summary).unwrap(),
            serde_json::to_value(&row).unwrap(),
        );
        let (s, r) = (s.as_object().unwrap(), r.as_object().unwrap());
        let mut own = vec![];
        for (key, value) in r {
            match s.get(key) {
                Some(v) => assert_eq!(v, value, "{key}"),
                None => own.push(key.as_str()),
            }
        }
        own.sort_unstable();
        // `control` is left out of an energy run's summary.json.
        assert_eq!(
            own,
            [
                "control",
                "control_value",
                "dir",
                "energy_error",
                "failure",
                "status"
            ]
        );
        assert_eq!(row.control, summary.control);
        assert_eq!(r["energy_error"], s["energy_balance"]["error"]);
        assert_eq!(row.control_value, summary.control_value());
        // Not a column, but the summary's too.
        assert_eq!(row.wall_seconds, summary.wall_seconds);
    }

    #[test]
    fn status_counts_finished_folders_and_scales_the_rest_by_r_cubed() {
        let dir = tempfile::tempdir().unwrap();
        let job = |radius, seed| Job {
            radius,
            control: Control::Energy,
            value: 4e7,
            seed,
        };
        let jobs = [job(10.0, 1), job(10.0, 2), job(20.0, 1)];
        let wall = 42.0;
        let before = status(&jobs, dir.path(), Check::Whole);
        assert!(
            before
                .iter()
                .all(|s| s.finished == 0 && s.seconds_left.is_none())
        );
        finished_folder(dir.path(), &jobs[0], wall);
        let s = status(&jobs, dir.path(), Check::Whole);
        assert_eq!(
            s[0],
            RadiusStatus {
                radius: 10.0,
                planned: 2,
                finished: 1,
                wall_seconds: wall,
                seconds_left: Some(wall),
                damaged: vec![],
            }
        );
        // No R = 20 run yet: 8× the R = 10 run's time (R³ = 8000 against 1000).
        assert_eq!((s[1].planned, s[1].finished), (1, 0));
        assert!((s[1].seconds_left.unwrap() - 8.0 * wall).abs() < 1e-9 * wall);
        // A folder whose summary does not read is damaged, not finished,
        // and named.
        std::fs::create_dir_all(dir.path().join("runs").join(jobs[2].name())).unwrap();
        let s = status(&jobs, dir.path(), Check::Whole);
        assert_eq!((s[1].finished, s[1].wall_seconds), (0, 0.0));
        assert_eq!(s[1].damaged.len(), 1);
        assert!(
            s[1].damaged[0].contains("R20_E4e7_seed1"),
            "{:?}",
            s[1].damaged
        );
        assert_eq!(s[0].seconds_left, Some(wall));
    }

    #[test]
    fn status_estimate_ignores_a_run_that_was_stopped_for_a_while() {
        let dir = tempfile::tempdir().unwrap();
        let job = |seed| Job {
            radius: 10.0,
            control: Control::Energy,
            value: 4e7,
            seed,
        };
        let jobs: Vec<Job> = (1..=5).map(job).collect();
        // Three finished runs of 100, 120 and 900 s (the last one paused).
        for (job, wall) in jobs.iter().zip([100.0, 120.0, 900.0]) {
            finished_folder(dir.path(), job, wall);
        }
        let s = status(&jobs, dir.path(), Check::Whole);
        assert_eq!((s[0].finished, s[0].wall_seconds), (3, 1120.0));
        // Two left at the median, 120 s each (the mean would say 373 s).
        assert_eq!(s[0].seconds_left, Some(240.0));
        assert_eq!(time_left(&s, 1), Some(240.0));
        assert_eq!(time_left(&s, 2), Some(120.0));
        // A radius with no finished run is scaled from the others by R³:
        // R = 20 is 8× R = 10, so 8 × 120 s for its one run.
        let more: Vec<Job> = jobs
            .iter()
            .cloned()
            .chain([Job {
                radius: 20.0,
                ..jobs[0]
            }])
            .collect();
        let s = status(&more, dir.path(), Check::Whole);
        assert_eq!(s[1].seconds_left, Some(960.0));
        assert_eq!(time_left(&s, 2), Some(600.0));
        // With nothing finished anywhere there is no estimate.
        let empty = tempfile::tempdir().unwrap();
        assert_eq!(
            time_left(&status(&jobs, empty.path(), Check::Whole), 2),
            None
        );
    }

    #[test]
    fn median_of_odd_even_and_no_values() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(vec![]), None);
    }

    #[test]
    fn energy_ranges() {
        assert_eq!(parse_energy_range("1:3:3").unwrap(), vec![1.0, 2.0, 3.0]);
        let l = parse_energy_range("1e7:1e9:3:log").unwrap();
        assert!((l[1] - 1e8).abs() < 1e-6);
        for bad in ["1:3", "3:1:4", "0:1:3", "1:2:1", "1:2:3:cubic", "a:b:c"] {
            assert_eq!(
                parse_energy_range(bad).unwrap_err().key,
                "--energy-range",
                "{bad}"
            );
        }
    }

    fn plan() -> Plan {
        Plan {
            radii: vec![20.0, 10.0],
            energies: vec![2.0e8, 1.0e8],
            speeds: vec![],
            strain_rates: vec![],
            seeds: vec![2, 1],
            scale_energy_with_mass: true,
            reference_radius: None,
            limits: vec![],
            locate: None,
            config: Config::default(),
        }
    }

    #[test]
    fn jobs_are_sorted_and_scaled() {
        let jobs = plan().jobs();
        assert_eq!(jobs.len(), 8);
        assert_eq!(
            jobs[0],
            Job {
                radius: 10.0,
                control: Control::Energy,
                value: 0.25e8,
                seed: 1
            }
        );
        assert_eq!(
            jobs[7],
            Job {
                radius: 20.0,
                control: Control::Energy,
                value: 2.0e8,
                seed: 2
            }
        );
    }

    #[test]
    fn a_plan_of_speeds_runs_and_reads_back() {
        let plan = Plan {
            energies: vec![],
            speeds: vec![250.0, 100.0],
            scale_energy_with_mass: false,
            config: Config {
                loading: crate::config::Loading::Collision,
                ..Config::default()
            },
            ..plan()
        };
        plan.validate().unwrap();
        let jobs = plan.jobs();
        assert_eq!(jobs.len(), 2 * 2 * 2);
        assert!(jobs.iter().all(|j| j.control == Control::CollisionSpeed));
        assert_eq!(jobs[0].name(), "R10_V1e2_seed1");
        let cfg = jobs[0].config(&plan.config);
        assert_eq!(cfg.collision_speed, Some(100.0));
        assert_eq!(cfg.energy, Config::default().energy);
        assert_eq!(cfg.control(), (Control::CollisionSpeed, 100.0));
        // plan.toml keeps the speeds, not an empty energies list.
        let text = toml::to_string(&plan).unwrap();
        assert!(
            text.contains("speeds") && !text.contains("energies"),
            "{text}"
        );
        assert_eq!(toml::from_str::<Plan>(&text).unwrap(), plan);
        // A failure record names its run as the job did.
        let record = FailureRecord {
            radius: 10.0,
            control: Control::CollisionSpeed,
            energy: 100.0,
            seed: 1,
            failure: "x".into(),
        };
        assert_eq!(record.job(), jobs[0]);
        let back: FailureRecord =
            serde_json::from_str(&serde_json::to_string(&record).unwrap()).unwrap();
        assert_eq!(back, record);
    }

    #[test]
    fn presets() {
        let paper = Plan::preset("paper").unwrap();
        paper.validate().unwrap();
        let jobs = paper.jobs();
        assert_eq!(jobs.len(), 2 * 14 * 20);
        // At R = 30 the energies are scaled by (30/20)²: 1.6e8 → 3.6e8 erg.
        assert!(
            jobs.iter()
                .any(|j| j.radius == 30.0 && (j.value - 3.6e8).abs() < 1.0)
        );
        // R = 30 alone keeps R₀ = 20: the study's own R = 30 energies, to the
        // bit (its run names), not R = 20's.
        let r30 = Plan {
            radii: vec![30.0],
            ..paper.clone()
        };
        let names: Vec<String> = r30.jobs().iter().map(|j| j.name()).collect();
        assert!(
            names.contains(&"R30_E1.125e8_seed1".to_string()),
            "{names:?}"
        );
        assert!(names.contains(&"R30_E3.375e8_seed20".to_string()));
        assert_eq!(names.len(), 14 * 20);
        for name in Plan::PRESETS {
            Plan::preset(name).unwrap().validate().unwrap();
        }
        assert!(Plan::preset("nope").is_none());
        // Scaling: 4 radii × 14 × 20, R = 40 at 10 seeds, R = 60 at 6 seeds
        // and the 8 energies 1.2–2.4e8 (scaled by 9: 1.08e9–2.16e9 erg).
        let scaling = Plan::preset("scaling").unwrap();
        let jobs = scaling.jobs();
        let at = |r: f64| jobs.iter().filter(|j| j.radius == r).collect::<Vec<_>>();
        assert_eq!(jobs.len(), 4 * 14 * 20 + 14 * 10 + 8 * 6);
        assert!(at(40.0).iter().all(|j| j.seed <= 10));
        let r60 = at(60.0);
        assert!(r60.iter().all(|j| j.seed <= 6));
        let (lo, hi) = r60.iter().fold((f64::MAX, 0.0_f64), |(a, b), j| {
            (a.min(j.value), b.max(j.value))
        });
        assert!(
            (lo - 1.08e9).abs() < 1.0 && (hi - 2.16e9).abs() < 1.0,
            "{lo} {hi}"
        );
        // Its R = 20 and 30 runs are the paper preset's, to the name.
        let paper_names: Vec<String> = paper.jobs().iter().map(|j| j.name()).collect();
        let shared = jobs
            .iter()
            .filter(|j| j.radius == 20.0 || j.radius == 30.0)
            .map(|j| j.name())
            .collect::<Vec<_>>();
        assert_eq!(shared, paper_names);
        // A limit survives the plan file's round trip, and bad ones are refused.
        let text = toml::to_string(&scaling).unwrap();
        assert_eq!(toml::from_str::<Plan>(&text).unwrap(), scaling);
        // A plan written before `projectile_mass` had "fraction" as its
        // default keeps its shells.
        let old = "radii = [20.0]\nenergies = [1e8]\nseeds = [1]\n\
                   [config]\nprojectile_shells = 1\n";
        let old: Plan = toml::from_str(old).unwrap();
        assert_eq!(
            old.config.projectile_mass,
            crate::config::ProjectileMass::Shells
        );
        let e = toml::from_str::<Plan>(
            "radii = [20.0]\nenergies = [1e8]\nseeds = [1]\n[config]\nradus = 3.0\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("radus"), "{e}");
        for (limit, key) in [
            (
                RadiusLimit {
                    radius: 40.0,
                    max_seeds: Some(0),
                    energy_window: None,
                    locate_max_runs: None,
                    max_duration: None,
                },
                "limits.max_seeds",
            ),
            (
                RadiusLimit {
                    radius: 40.0,
                    max_seeds: None,
                    energy_window: Some([2.0, 1.0]),
                    locate_max_runs: None,
                    max_duration: None,
                },
                "limits.energy_window",
            ),
            (
                RadiusLimit {
                    radius: -1.0,
                    max_seeds: None,
                    energy_window: None,
                    locate_max_runs: None,
                    max_duration: None,
                },
                "limits.radius",
            ),
            (
                // A budget for a locate the plan does not have.
                RadiusLimit {
                    radius: 40.0,
                    max_seeds: None,
                    energy_window: None,
                    locate_max_runs: Some(100),
                    max_duration: None,
                },
                "limits.locate_max_runs",
            ),
            (
                RadiusLimit {
                    radius: 40.0,
                    max_seeds: None,
                    energy_window: None,
                    locate_max_runs: None,
                    max_duration: Some(0.0),
                },
                "limits.max_duration",
            ),
        ] {
            let bad = Plan {
                limits: vec![limit],
                ..scaling.clone()
            };
            assert_eq!(bad.validate().unwrap_err().key, key);
        }
    }

    #[test]
    fn runs_start_seed_by_seed() {
        let jobs = plan().jobs();
        let order: Vec<_> = execution_order(&jobs)
            .into_iter()
            .map(|k| &jobs[k])
            .collect();
        assert_eq!(order.len(), jobs.len());
        // Within a radius, seeds never decrease and each seed scans energy upward.
        for w in order.windows(2) {
            let (a, b) = (w[0], w[1]);
            assert!(a.radius <= b.radius);
            if a.radius == b.radius {
                assert!(a.seed < b.seed || (a.seed == b.seed && a.value < b.value));
            }
        }
    }

    #[test]
    fn shards_partition_the_plan() {
        let jobs = plan().jobs();
        let mut union: Vec<Job> = (1..=3)
            .flat_map(|k| Shard { index: k, count: 3 }.select(jobs.clone()))
            .collect();
        union.sort_by(|a, b| {
            a.radius
                .total_cmp(&b.radius)
                .then(a.value.total_cmp(&b.value))
                .then(a.seed.cmp(&b.seed))
        });
        assert_eq!(union, jobs);
        assert!(
            "0/3".parse::<Shard>().is_err()
                && "4/3".parse::<Shard>().is_err()
                && "x".parse::<Shard>().is_err()
        );
    }

    #[test]
    fn human_durations() {
        assert_eq!(human_duration(45.0), "45 s");
        assert_eq!(human_duration(720.0), "12 min");
        assert_eq!(human_duration(3.4 * 3600.0), "3.4 h");
    }
}
