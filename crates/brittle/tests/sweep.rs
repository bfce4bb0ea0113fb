//! Sweeps: resumable after SIGKILL, shards that partition the plan, and results
//! independent of the number of workers.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

fn sweep_cmd(out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_brittle"));
    c.args(["sweep", "--out"]).arg(out);
    c.args([
        "--radii",
        "4",
        "--energies",
        "5e6,1e7,2e7",
        "--seeds",
        "3",
        "--set",
        "duration=1e-3",
    ]);
    c.args(extra);
    c
}

fn runs_csv(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("runs.csv")).unwrap()
}

/// Every file of every run folder, as bytes, keyed by relative path, with the
/// wall-clock fields of summary.json removed.
fn folder_contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let runs = dir.join("runs");
    let mut names: Vec<_> = std::fs::read_dir(&runs)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    for n in names {
        let mut files: Vec<_> = std::fs::read_dir(runs.join(&n))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for f in files {
            let mut bytes = std::fs::read(&f).unwrap();
            if f.file_name().unwrap() == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                let o = v.as_object_mut().unwrap();
                for key in crate::common::CLOCK_KEYS {
                    o.remove(key);
                }
                bytes = serde_json::to_vec(&v).unwrap();
            }
            out.push((
                format!(
                    "{}/{}",
                    n.to_string_lossy(),
                    f.file_name().unwrap().to_string_lossy()
                ),
                bytes,
            ));
        }
    }
    out
}

#[test]
fn killed_sweep_resumes_to_the_same_result() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, killed) = (dir.path().join("whole"), dir.path().join("killed"));
    let out = sweep_cmd(&whole, &["--jobs", "1"]).output().unwrap();
    assert!(out.status.success());
    // Not a terminal: a line per run, each but the last with the time left.
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with('[')).collect();
    assert_eq!(lines.len(), 9, "{err}");
    for l in &lines[..8] {
        assert!(l.contains(" done (about ") && l.ends_with(" left)"), "{l}");
    }
    assert!(lines[8].starts_with("[9/9]") && lines[8].ends_with(" done"));
    // Kill (SIGKILL) at several moments, then finish.
    for wait in [150, 400] {
        let mut child = sweep_cmd(&killed, &["--jobs", "1"])
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(wait));
        child.kill().unwrap();
        child.wait().unwrap();
    }
    let out = sweep_cmd(&killed, &["--jobs", "1"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(runs_csv(&whole), runs_csv(&killed));
    assert_eq!(runs_csv(&whole).lines().count(), 1 + 9);
    // No temporary folder survives the restart.
    let leftovers: Vec<_> = std::fs::read_dir(killed.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // Starting again runs nothing.
    let again = sweep_cmd(&killed, &["--jobs", "1"]).output().unwrap();
    assert!(String::from_utf8_lossy(&again.stdout).contains("0 run now"));
}

#[test]
fn shards_union_is_the_whole_and_workers_do_not_matter() {
    let dir = tempfile::tempdir().unwrap();
    let (one, two, merged) = (
        dir.path().join("one"),
        dir.path().join("two"),
        dir.path().join("merged"),
    );
    assert!(
        sweep_cmd(&one, &["--jobs", "1"])
            .output()
            .unwrap()
            .status
            .success()
    );
    assert!(
        sweep_cmd(&two, &["--jobs", "2"])
            .output()
            .unwrap()
            .status
            .success()
    );
    assert_eq!(
        folder_contents(&one),
        folder_contents(&two),
        "1 and 2 workers differ"
    );
    // --status counts what is there and writes nothing.
    let status = |dir: &Path| {
        let out = sweep_cmd(dir, &["--status"]).output().unwrap();
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    assert!(status(&one).contains("R = 4 cm        9 of 9 runs finished"));
    let nothing = dir.path().join("nothing");
    assert!(status(&nothing).contains("0 of 9 runs finished; 9 left\n"));
    assert!(!nothing.exists());
    for k in 1..=3 {
        let shard = dir.path().join(format!("shard{k}"));
        let s = format!("{k}/3");
        assert!(
            sweep_cmd(&shard, &["--shard", &s])
                .output()
                .unwrap()
                .status
                .success()
        );
        // Merge the shard's run folders into one sweep folder.
        std::fs::create_dir_all(merged.join("runs")).unwrap();
        for e in std::fs::read_dir(shard.join("runs")).unwrap() {
            let e = e.unwrap();
            std::fs::rename(e.path(), merged.join("runs").join(e.file_name())).unwrap();
        }
    }
    brittle::sweep::write_runs_csv(&merged).unwrap();
    assert_eq!(runs_csv(&merged), runs_csv(&one));
    std::fs::copy(one.join("plan.toml"), merged.join("plan.toml")).unwrap();
    // Every shard and the whole sweep record the same arithmetic (one build).
    let record = std::fs::read_to_string(one.join("fingerprint.toml")).unwrap();
    for k in 1..=3 {
        let shard = dir.path().join(format!("shard{k}"));
        assert_eq!(
            std::fs::read_to_string(shard.join("fingerprint.toml")).unwrap(),
            record
        );
    }
    std::fs::write(merged.join("fingerprint.toml"), &record).unwrap();
    // The merged folder analyses like the whole one.
    let analyze = |dir: &Path| {
        let out = Command::new(env!("CARGO_BIN_EXE_brittle"))
            .arg("analyze")
            .arg(dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    assert!(!analyze(&merged).contains("unfinished"));
    let a = merged.join("analysis");
    for f in [
        "fig3_largest_fragments",
        "fig4_average_fragment_mass",
        "fig5_order_parameter",
        "fig6_mass_distribution",
        "fig7_velocity_distributions",
        "fig8_cracking_efficiency",
        "fig9_energy_distribution",
        "fig12_crack_classes",
    ] {
        for ext in ["png", "svg", "csv"] {
            assert!(a.join(format!("{f}.{ext}")).is_file(), "{f}.{ext}");
        }
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    let r = &s["radii"][0];
    assert_eq!(s["n_runs"], 9);
    assert_eq!(r["points"].as_array().unwrap().len(), 3);
    assert_eq!(r["points"][0]["n_runs"], 3);
    // Every run records its crack paths, and the report has their section.
    assert_eq!(r["points"][0]["crack_paths"]["n_runs"], 3);
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(report.contains("## Crack paths") && report.contains("fig12_crack_classes.png"));
    // m_max/m_tot is a fraction and falls (weakly) with energy at this size.
    let m0 = r["points"][0]["m_max_frac"]["mean"].as_f64().unwrap();
    let m2 = r["points"][2]["m_max_frac"]["mean"].as_f64().unwrap();
    assert!(m0 <= 1.0 && m2 <= m0, "{m0} {m2}");
    assert_eq!(s["n_planned"], 9);
    // Every E_c estimate lies on the grid's span; the default one is used.
    assert_eq!(s["ec_estimator"], "parabola");
    assert_eq!(r["ec"], r["ec_m2"]["parabola"]);
    let (e_lo, e_hi) = (
        r["points"][0]["energy"].as_f64().unwrap(),
        r["points"][2]["energy"].as_f64().unwrap(),
    );
    for how in ["parabola", "top_centre", "fit"] {
        let e = r["ec_m2"][how]["value"].as_f64().unwrap();
        assert!((e_lo..=e_hi).contains(&e), "{how}: {e}");
    }
    // The largest ledger error is that of the worst run's summary.json, and
    // the projectile masses span those of the runs.
    let runs: Vec<serde_json::Value> = std::fs::read_dir(merged.join("runs"))
        .unwrap()
        .map(|e| {
            let path = e.unwrap().path().join("summary.json");
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
        })
        .collect();
    let worst = runs
        .iter()
        .map(|run| {
            let error = run["energy_balance"]["error"].as_f64().unwrap();
            (error / run["energy"].as_f64().unwrap()).abs()
        })
        .fold(0.0, f64::max);
    assert!(worst > 0.0);
    assert_eq!(r["max_ledger_error"].as_f64().unwrap(), worst);
    let mut masses: Vec<f64> = runs
        .iter()
        .map(|run| run["projectile_mass"].as_f64().unwrap())
        .collect();
    masses.sort_by(f64::total_cmp);
    let spread = r["projectile_mass"].as_array().unwrap();
    assert_eq!(spread[0].as_f64().unwrap(), masses[0]);
    assert_eq!(spread[2].as_f64().unwrap(), masses[masses.len() - 1]);
    assert!(masses.contains(&spread[1].as_f64().unwrap()));
    assert!(
        runs_csv(&merged)
            .lines()
            .next()
            .unwrap()
            .ends_with(",projectile_mass,time_step,control,control_value,status,failure")
    );
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(report.contains("| quantity | R (cm) | paper | measured |"));
    assert!(report.contains(&format!(
        "| energy ledger, largest \\|error\\|/E_0 of a run | 4 | — | {worst:.1e} |"
    )));
    assert!(report.contains("9 finished runs of the 9 the plan lists"));
    // The arithmetic the runs were made with, from the folder's record.
    let fp = s["arithmetic"].as_array().unwrap();
    assert_eq!(fp.len(), 1);
    let fp = fp[0].as_str().unwrap();
    assert_eq!(fp.len(), 16);
    assert!(report.contains(&format!("made by one arithmetic (fingerprint `{fp}`)")));
    // Lean run folders hold the same config, summary and fragments, and
    // analyse to the same numbers.
    let lean = dir.path().join("lean");
    assert!(
        sweep_cmd(&lean, &["--jobs", "2", "--lean"])
            .output()
            .unwrap()
            .status
            .success()
    );
    let full: Vec<_> = folder_contents(&one)
        .into_iter()
        .filter(|(name, _)| {
            brittle::output::LEAN_FILES
                .iter()
                .any(|f| name.ends_with(&format!("/{f}")))
        })
        .collect();
    assert_eq!(folder_contents(&lean), full, "lean folders differ");
    analyze(&lean);
    assert_eq!(
        std::fs::read_to_string(lean.join("analysis/summary.json")).unwrap(),
        std::fs::read_to_string(a.join("summary.json")).unwrap()
    );
    // With a run missing the analysis says the sweep is unfinished.
    let first = std::fs::read_dir(merged.join("runs"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    std::fs::remove_dir_all(first.path()).unwrap();
    assert!(analyze(&merged).contains("8 runs of 9 planned (unfinished sweep"));
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(
        report.contains("8 finished runs of the 9 the plan lists: **the sweep is unfinished**")
    );
    // The same run failed instead: the sweep is finished, one run short.
    let summary = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(a.join(name)).unwrap()).unwrap()
    };
    let removed = first.file_name().to_string_lossy().into_owned();
    let record = |seed: u64| {
        let fields: Vec<&str> = removed.split('_').collect();
        format!(
            "{{\"radius\": {}, \"energy\": {}, \"seed\": {seed}, \"failure\": \"numerical blow-up (test)\"}}",
            &fields[0][1..],
            &fields[1][1..],
        )
    };
    let seed: u64 = removed.rsplit("seed").next().unwrap().parse().unwrap();
    let failed = merged.join(format!("runs/{removed}.failed.json"));
    std::fs::write(&failed, record(seed)).unwrap();
    // A record of a run the plan does not list is not counted, nor a stale
    // record beside a run that finished (made again, or merged in).
    let stray = merged.join(format!("runs/{removed}0.failed.json"));
    std::fs::write(&stray, record(seed * 10)).unwrap();
    let other_seed = if seed == 1 { 2 } else { 1 };
    let other = removed.replace(&format!("seed{seed}"), &format!("seed{other_seed}"));
    assert!(merged.join("runs").join(&other).is_dir(), "{other}");
    let stale = merged.join(format!("runs/{other}.failed.json"));
    std::fs::write(&stale, record(other_seed)).unwrap();
    let said = analyze(&merged);
    assert!(
        said.contains("8 runs and 1 failed of 9 planned;") && !said.contains("unfinished"),
        "{said}"
    );
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(
        report.contains("8 finished runs and 1 failed (a numerical blow-up each")
            && !report.contains("unfinished"),
        "{report}"
    );
    assert_eq!(summary("summary.json")["n_failed"], 1);
    std::fs::remove_file(&failed).unwrap();
    std::fs::remove_file(&stray).unwrap();
    std::fs::remove_file(&stale).unwrap();
    // With runs at one energy only, the report says why there is no E_c
    // yet rather than blaming the grid.
    let energy_of = |p: &Path| {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        name.split('_').nth(1).unwrap().to_string()
    };
    let runs: Vec<_> = std::fs::read_dir(merged.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let kept = energy_of(&runs[0]);
    for r in runs.iter().filter(|r| energy_of(r) != kept) {
        std::fs::remove_dir_all(r).unwrap();
    }
    let out = analyze(&merged);
    assert!(
        out.contains("(runs at 1 energy so far: a peak needs 3)"),
        "{out}"
    );
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(report.contains("— runs at 1 energy so far: a peak needs 3 |"));
    assert!(!report.contains("edge of the energy grid"));
}

#[test]
fn bad_sweep_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    for (args, name) in [
        (vec!["--energy-range", "3:1:4"], "--energy-range"),
        (vec!["--shard", "4/3"], "shard"),
        (vec!["--set", "strain_max=-1"], "strain_max"),
        (vec!["--preset", "nope"], "--preset"),
        // Issue 22: absurd sizes refused before any allocation.
        (vec!["--seeds", "100000000000"], "--seeds"),
        (
            vec!["--energy-range", "1e7:2e7:100000000"],
            "--energy-range",
        ),
        (vec!["--seeds", "0"], "--seeds"),
        (vec!["--threads", "0"], "--threads"),
        (vec!["--jobs", "0"], "--jobs"),
        (vec!["--energy-range", "1e7:2e7:3"], "--energy-range"),
        // Negative numbers reach our check, not clap's bare "unexpected argument".
        (vec!["--seed-list", "-1"], "seed"),
        (vec!["--radii", "-3"], "radii"),
        (
            vec!["--reference-radius", "-20", "--scale-energy-with-mass"],
            "reference_radius",
        ),
    ] {
        let mut c = Command::new(env!("CARGO_BIN_EXE_brittle"));
        c.args(["sweep", "--out"])
            .arg(dir.path().join("s"))
            .args(["--energies", "1e7"])
            .args(&args);
        let o = c.output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(name),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    assert!(!dir.path().join("s").exists());
    // A run folder is not a sweep folder: nothing written into it.
    let run = dir.path().join("run");
    std::fs::create_dir(&run).unwrap();
    std::fs::write(run.join("summary.json"), "{}").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(["sweep", "--energies", "1e7", "--out"])
        .arg(&run)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a run folder"));
    assert_eq!(std::fs::read_dir(&run).unwrap().count(), 1);
    // analyze of a sweep folder without finished runs leaves runs.csv alone.
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(empty.join("runs")).unwrap();
    std::fs::write(empty.join("runs.csv"), "kept").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .arg("analyze")
        .arg(&empty)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(empty.join("runs.csv")).unwrap(),
        "kept"
    );
}

#[test]
fn a_sweep_refuses_runs_made_with_another_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let first = sweep_cmd(&out, &[]).output().unwrap();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let before = runs_csv(&out);
    let other = sweep_cmd(&out, &["--set", "friction=0.1"])
        .output()
        .unwrap();
    assert_eq!(other.status.code(), Some(2));
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(
        err.contains("--out") && err.contains("config.toml"),
        "{err}"
    );
    assert_eq!(runs_csv(&out), before);
    // The same command again is a resume, not a conflict.
    let again = sweep_cmd(&out, &[]).output().unwrap();
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
}

#[test]
fn a_sweep_refuses_to_mix_in_runs_of_other_arithmetic() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let ok = |o: std::process::Output| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    ok(sweep_cmd(&out, &[]).output().unwrap());
    let record_path = out.join("fingerprint.toml");
    let record = std::fs::read_to_string(&record_path).unwrap();
    let mine = record
        .lines()
        .find_map(|l| l.strip_prefix("arithmetic = \""))
        .and_then(|l| l.strip_suffix('"'))
        .unwrap()
        .to_string();
    assert_eq!(mine.len(), 16, "{record}");
    let status = ok(sweep_cmd(&out, &["--status"]).output().unwrap());
    assert!(
        status.contains(&mine) && status.contains("the same"),
        "{status}"
    );

    // A folder whose runs another build made, two of them still to do:
    // refused before any run.
    let other = record.replace(&mine, "0123456789abcdef");
    std::fs::write(&record_path, &other).unwrap();
    for run in ["R4_E5e6_seed2", "R4_E2e7_seed3"] {
        std::fs::remove_dir_all(out.join("runs").join(run)).unwrap();
    }
    let before = runs_csv(&out);
    let refused = sweep_cmd(&out, &[]).output().unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains("--out") && err.contains(&mine) && err.contains("0123456789abcdef"),
        "{err}"
    );
    assert_eq!(runs_csv(&out), before);
    assert_eq!(std::fs::read_dir(out.join("runs")).unwrap().count(), 7);
    let status = ok(sweep_cmd(&out, &["--status"]).output().unwrap());
    assert!(status.contains("DIFFERS"), "{status}");

    // Allowed on purpose: the runs are added and the record names both builds.
    ok(sweep_cmd(&out, &["--allow-mixed-builds"]).output().unwrap());
    assert_eq!(std::fs::read_dir(out.join("runs")).unwrap().count(), 9);
    let mixed = std::fs::read_to_string(&record_path).unwrap();
    assert!(
        mixed.contains("arithmetic = \"0123456789abcdef\"") && mixed.contains(&mine),
        "{mixed}"
    );
    // And from then on this build is one of the folder's.
    ok(sweep_cmd(&out, &[]).output().unwrap());
    // The analysis says that its runs come from two arithmetics.
    ok(Command::new(env!("CARGO_BIN_EXE_brittle"))
        .arg("analyze")
        .arg(&out)
        .output()
        .unwrap());
    let report = std::fs::read_to_string(out.join("analysis/report.md")).unwrap();
    assert!(
        report.contains("2 different arithmetics")
            && report.contains("`0123456789abcdef`")
            && report.contains(&mine),
        "{report}"
    );
}

/// `brittle compare` of a sweep with a rerun of itself at another step:
/// the report, the table of tests and the figure are written, the sweep
/// folders are left as they were, and a bad level is refused (exit 2).
#[test]
fn compare_writes_its_report_and_refuses_a_bad_level() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    for (out, step) in [(&a, "time_step=1e-7"), (&b, "time_step=2e-7")] {
        let s = sweep_cmd(out, &["--set", step]).output().unwrap();
        assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    }
    let before = folder_contents(&a);
    let bin = env!("CARGO_BIN_EXE_brittle");
    let out = Command::new(bin)
        .arg("compare")
        .args([&a, &b])
        .arg("--out")
        .arg(dir.path().join("cmp"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("tests reject at a family-wise 0.05"),
        "{text}"
    );
    for f in [
        "compare.md",
        "tests.csv",
        "fig_mmax_m2.png",
        "fig_mmax_m2.svg",
        "fig_mmax_m2.csv",
    ] {
        assert!(dir.path().join("cmp").join(f).is_file(), "{f}");
    }
    // 3 energies × 5 tests + 4 pooled, a header.
    let tests = std::fs::read_to_string(dir.path().join("cmp/tests.csv")).unwrap();
    assert_eq!(tests.lines().count(), 1 + 19, "{tests}");
    assert_eq!(folder_contents(&a), before);
    let bad = Command::new(bin)
        .arg("compare")
        .args([&a, &b])
        .args(["--alpha", "2"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--alpha"));
}

/// The "N run now" count of a sweep's summary.
fn run_now(out: &std::process::Output) -> usize {
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find(|l| l.contains(" run now"))
        .unwrap_or_else(|| panic!("no summary in {text}"));
    let before = line.split(" run now").next().unwrap();
    before.rsplit(' ').next().unwrap().parse().unwrap()
}

/// Two sweeps of one plan on one folder share it (issue 22): each claims
/// runs through their lock files, neither removes the other's live
/// temporaries, no run is made twice, and the folder ends as one sweep's
/// would. Before, the second sweep's start-up deleted the first one's
/// running folders and the first failed. The same with two concurrent
/// shards of the plan on one shared folder.
#[test]
fn concurrent_sweeps_and_shards_on_one_folder_share_it() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    assert!(
        sweep_cmd(&whole, &["--jobs", "1"])
            .output()
            .unwrap()
            .status
            .success()
    );
    for (name, a_args, b_args) in [
        ("twice", ["--jobs", "1", "", ""], ["--jobs", "1", "", ""]),
        (
            "shards",
            ["--jobs", "1", "--shard", "1/2"],
            ["--jobs", "1", "--shard", "2/2"],
        ),
    ] {
        let shared = dir.path().join(name);
        let args =
            |a: [&'static str; 4]| a.into_iter().filter(|s| !s.is_empty()).collect::<Vec<_>>();
        let first = sweep_cmd(&shared, &args(a_args))
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(300));
        let second = sweep_cmd(&shared, &args(b_args)).output().unwrap();
        let first = first.wait_with_output().unwrap();
        for out in [&first, &second] {
            assert!(
                out.status.success(),
                "{name}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        assert_eq!(
            run_now(&first) + run_now(&second),
            9,
            "{name}: a run made twice or not at all"
        );
        assert_eq!(runs_csv(&shared), runs_csv(&whole), "{name}");
        let hidden: Vec<_> = std::fs::read_dir(shared.join("runs"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(hidden.is_empty(), "{name}: {hidden:?}");
    }
}

/// A run in progress holds its folder: a second `brittle run --out` of it
/// is refused (exit 2). SIGKILLed, it leaves its temporary folder, which the
/// next run of that folder removes (before, it stayed for ever).
#[test]
fn a_live_run_is_refused_and_a_killed_runs_temporary_goes() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_brittle");
    let long = [
        "run",
        "--radius",
        "6",
        "--duration",
        "0.05",
        "--threads",
        "1",
        "--out",
        "o",
    ];
    let mut first = Command::new(bin)
        .args(long)
        .current_dir(dir.path())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let temporary = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .find(|n| n.starts_with(".o.tmp-"))
    };
    let start = std::time::Instant::now();
    while temporary().is_none() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "the run never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let second = Command::new(bin)
        .args(["run", "--radius", "4", "--duration", "1e-5", "--out", "o"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(second.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&second.stderr).contains("another process is writing it"));
    first.kill().unwrap();
    first.wait().unwrap();
    assert!(temporary().is_some(), "SIGKILL leaves the temporary folder");
    let third = Command::new(bin)
        .args(["run", "--radius", "4", "--duration", "1e-5", "--out", "o"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        third.status.success(),
        "{}",
        String::from_utf8_lossy(&third.stderr)
    );
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        ["o"],
        "the dead temporary and the lock file are gone"
    );
}

#[test]
fn three_radii_get_finite_size_scaling() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fss");
    let ok = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(["sweep", "--out"])
        .arg(&out)
        .args([
            "--radii",
            "3,4,5",
            "--energies",
            "2e6,5e6,1e7,2e7",
            "--seeds",
            "2",
            "--scale-energy-with-mass",
            "--set",
            "duration=1e-3",
            "--lean",
        ])
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let an = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .arg("analyze")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        an.status.success(),
        "{}",
        String::from_utf8_lossy(&an.stderr)
    );
    assert!(String::from_utf8_lossy(&an.stdout).contains("finite size     m_2/m_tot: height"));
    let a = out.join("analysis");
    for f in ["fig10_finite_size", "fig11_collapse"] {
        for ext in ["png", "svg", "csv"] {
            assert!(a.join(format!("{f}.{ext}")).is_file(), "{f}.{ext}");
        }
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    let fs = &json["finite_size"];
    assert_eq!(fs["radii"].as_array().unwrap().len(), 3);
    assert_eq!(fs["m2_frac"]["per_radius"].as_array().unwrap().len(), 3);
    // Each scenario's collapse is tried; two radii are left without the
    // smallest, too few to scale.
    assert!(fs["m2_over_m1"]["class_collapses"].is_array());
    assert!(fs["without_smallest"].is_null());
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(report.contains("## Finite-size scaling"));
    assert!(
        report.contains(
            "| exponent | measured | 2D Ising | 2D percolation | discontinuous (d = 2) |"
        )
    );
    assert!(!report.contains("### Without the smallest radius"));
    // A row per (radius, energy) in Fig. 11's numbers.
    let csv = std::fs::read_to_string(a.join("fig11_collapse.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3 * 4);
}

/// A cap at or below the stop rule's least duration (1.5 ms at R = 3 cm)
/// is warned of when the sweep starts, and the analysis counts the runs it
/// stopped; runs of a fixed duration are never counted.
#[test]
fn runs_the_cap_stopped_are_warned_of_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let count = |extra: &[&str], name: &str| {
        let out = dir.path().join(name);
        let ok = Command::new(env!("CARGO_BIN_EXE_brittle"))
            .args(["sweep", "--out"])
            .arg(&out)
            .args([
                "--radii",
                "3",
                "--energies",
                "5e6,1e7",
                "--seeds",
                "2",
                "--lean",
            ])
            .args(extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&ok.stderr).to_string();
        assert!(ok.status.success(), "{err}");
        let an = Command::new(env!("CARGO_BIN_EXE_brittle"))
            .arg("analyze")
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            an.status.success(),
            "{}",
            String::from_utf8_lossy(&an.stderr)
        );
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("analysis/summary.json")).unwrap(),
        )
        .unwrap();
        let n = json["radii"][0]["stopped_at_cap"].as_u64().unwrap();
        (n, err.contains("stop rule's least duration"))
    };
    assert_eq!(count(&["--set", "max_duration=1e-3"], "capped"), (4, true));
    // A fixed duration over the cap: no rule, no cap, nothing counted.
    assert_eq!(
        count(
            &["--set", "duration=1e-3", "--set", "max_duration=1e-3"],
            "fixed"
        ),
        (0, false)
    );
}

#[test]
fn damaged_run_folders_are_named_and_run_again() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    assert!(
        sweep_cmd(&out, &["--lean"])
            .output()
            .unwrap()
            .status
            .success()
    );
    let before = folder_contents(&out);
    let runs = out.join("runs");
    // A summary cut in half, a NaN mass, a fragments.csv without rows.
    let summary = runs.join("R4_E5e6_seed1/summary.json");
    let text = std::fs::read_to_string(&summary).unwrap();
    std::fs::write(&summary, &text[..text.len() / 2]).unwrap();
    let frags = runs.join("R4_E1e7_seed2/fragments.csv");
    let text = std::fs::read_to_string(&frags).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mass_col = lines[0].split(',').position(|c| c == "mass").unwrap();
    let mut cells: Vec<&str> = lines[1].split(',').collect();
    cells[mass_col] = "NaN";
    lines[1] = cells.join(",");
    std::fs::write(&frags, lines.join("\n") + "\n").unwrap();
    let empty = runs.join("R4_E2e7_seed3/fragments.csv");
    let header = std::fs::read_to_string(&empty)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    std::fs::write(&empty, header + "\n").unwrap();
    // --status counts them unfinished and names each.
    let status = sweep_cmd(&out, &["--status"]).output().unwrap();
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(text.contains("6 of 9 runs finished"), "{text}");
    assert_eq!(text.matches("damaged, not finished").count(), 3, "{text}");
    assert!(
        text.contains("R4_E5e6_seed1") && text.contains("summary.json"),
        "{text}"
    );
    assert!(
        text.contains("fragments.csv, line 2: `mass` = \"NaN\""),
        "{text}"
    );
    assert!(text.contains("no fragments"), "{text}");
    // analyze refuses (exit 2), naming the file and its line, and writes nothing.
    let an = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .arg("analyze")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(an.status.code(), Some(2));
    let err = String::from_utf8_lossy(&an.stderr);
    assert!(
        err.contains("invalid file") && err.contains(", line "),
        "{err}"
    );
    assert!(err.contains("3 damaged run folders"), "{err}");
    assert!(!out.join("analysis").exists());
    // The sweep runs the three again, to the same bytes.
    let again = sweep_cmd(&out, &["--lean"]).output().unwrap();
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert!(String::from_utf8_lossy(&again.stdout).contains("3 run now"));
    assert_eq!(folder_contents(&out), before);
}

/// `examples/slurm_sweep.sh` as SLURM runs it (its environment set by hand):
/// two array tasks, one of which dies and is resubmitted alone, merged twice
/// by `examples/merge_shards.sh`, give the unsharded sweep's runs.csv.
#[test]
fn the_slurm_example_resubmits_and_merges_again() {
    let dir = tempfile::tempdir().unwrap();
    // The workspace root: examples/ is the project's, beside crates/.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let task = |k: &str| {
        let o = Command::new("bash")
            .arg(root.join("examples/slurm_sweep.sh"))
            .current_dir(dir.path())
            .env("SLURM_ARRAY_TASK_ID", k)
            .env("BRITTLE_SHARDS", "2")
            .env("BRITTLE", env!("CARGO_BIN_EXE_brittle"))
            .env(
                "BRITTLE_PLAN",
                "--radii 4 --energies 5e6,1e7,2e7 --seeds 3 --set duration=1e-3",
            )
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let merge = |shards: &[&str]| {
        let o = Command::new("bash")
            .arg(root.join("examples/merge_shards.sh"))
            .arg("study")
            .args(shards)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    // Without BRITTLE_SHARDS the task refuses to guess N.
    let o = Command::new("bash")
        .arg(root.join("examples/slurm_sweep.sh"))
        .current_dir(dir.path())
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env_remove("BRITTLE_SHARDS")
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("BRITTLE_SHARDS"));
    task("1");
    task("2");
    // Task 2 "died" after one run: the others are lost.
    let shard2 = dir.path().join("study-shard-2/runs");
    let mut names: Vec<_> = std::fs::read_dir(&shard2)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    names.sort();
    for p in &names[1..] {
        std::fs::remove_dir_all(p).unwrap();
    }
    // One lost run left a failure record (as a blow-up would): it is
    // merged, and removed again once the run finishes.
    let lost = names[1].file_name().unwrap().to_string_lossy().into_owned();
    let record = format!("{lost}.failed.json");
    std::fs::write(shard2.join(&record), "{}").unwrap();
    let said = merge(&["study-shard-1", "study-shard-2"]);
    assert!(
        said.contains("merged 6 new runs") && said.contains("1 failure records"),
        "{said}"
    );
    let merged_record = dir.path().join("study/runs").join(&record);
    assert!(merged_record.is_file());
    std::fs::remove_file(shard2.join(&record)).unwrap();
    task("2"); // resubmitted alone, with the same N
    assert!(merge(&["study-shard-2"]).contains("merged 3 new runs into study/runs (9 in all)"));
    assert!(!merged_record.exists());
    brittle::sweep::write_runs_csv(&dir.path().join("study")).unwrap();
    let whole = dir.path().join("whole");
    assert!(sweep_cmd(&whole, &[]).output().unwrap().status.success());
    assert_eq!(runs_csv(&dir.path().join("study")), runs_csv(&whole));
}

/// A finished run counts only for a sweep of its configuration, compared
/// as configurations: a config.toml from before `projectile_mass` existed
/// (with `projectile_shells`, without `projectile_mass`) is a shells run,
/// and a sweep of another configuration into the folder is refused.
#[test]
fn finished_runs_of_another_configuration_are_refused_old_files_read_as_they_meant() {
    let dir = tempfile::tempdir().unwrap();
    let sweep_into = |out: &str, extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "--radii",
            "4",
            "--energies",
            "1e6",
            "--seeds",
            "1",
            "--set",
            "duration=1e-4",
            "--jobs",
            "1",
            "--lean",
            "--out",
            out,
        ];
        args.extend_from_slice(extra);
        crate::common::brittle(&args, dir.path())
    };
    let sweep = |extra: &[&str]| sweep_into("s", extra);
    let shells = ["--set", "projectile_mass=\"shells\""];
    assert!(sweep(&shells).status.success());
    // Make its config.toml one written before the key existed.
    let cfg = dir.path().join("s/runs/R4_E1e6_seed1/config.toml");
    let old: String = std::fs::read_to_string(&cfg)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("projectile_mass"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(old.contains("projectile_shells") && !old.contains("projectile_mass"));
    std::fs::write(&cfg, &old).unwrap();
    let again = sweep(&shells);
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(again.status.success(), "{err}");
    assert!(err.contains("already finished"), "{err}");
    let damped = [shells[0], shells[1], "--set", "damping_ratio=0.01"];
    for other in [&[][..], &damped[..]] {
        let out = sweep(other);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{other:?}: {err}");
        assert!(err.contains("config.toml differs"), "{err}");
    }
    // Runs written before a default switched (TIMESTEP §9, §11, §12): their
    // config.toml without the key (a Gear run also without its step). A
    // sweep at today's defaults is refused naming the key and the value the
    // run had; naming that value goes on with it.
    let dated: [(&str, [&str; 2], &[&str], &str); 3] = [
        (
            "g",
            ["--set", "integrator=\"gear\""],
            &["integrator", "time_step_safety"],
            "integrator = \"gear\"",
        ),
        (
            "c",
            ["--set", "bonded_overlap=\"clip\""],
            &["bonded_overlap ="],
            "bonded_overlap = \"clip\"",
        ),
        (
            "v",
            ["--set", "time_step_safety=0.25"],
            &["time_step_safety"],
            "time_step_safety = 0.25",
        ),
    ];
    for (folder, named, strip, hint) in dated {
        let run = |extra: &[&str]| sweep_into(folder, extra);
        assert!(run(&named).status.success(), "{folder}");
        let cfg = dir
            .path()
            .join(folder)
            .join("runs/R4_E1e6_seed1/config.toml");
        let old: String = std::fs::read_to_string(&cfg)
            .unwrap()
            .lines()
            .filter(|l| !strip.iter().any(|k| l.starts_with(k)))
            .map(|l| format!("{l}\n"))
            .collect();
        std::fs::write(&cfg, &old).unwrap();
        let out = run(&[]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{folder}: {err}");
        assert!(err.contains(hint), "{folder}: {err}");
        let out = run(&named);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && err.contains("already finished"),
            "{folder}: {err}"
        );
    }
}

/// A full run folder whose summary.json has no crack paths (made before
/// them) is classified from its files by `brittle analyze`, to the same
/// numbers as the run's own.
#[test]
fn analyze_classifies_old_full_folders_from_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = crate::common::brittle(
        &[
            "sweep",
            "--radii",
            "6",
            "--energies",
            "1.44e7",
            "--seeds",
            "1",
            "--set",
            "duration=1e-3",
            "--jobs",
            "1",
            "--out",
            "s",
        ],
        dir.path(),
    );
    assert!(sweep.status.success(), "{sweep:?}");
    let analyze = || {
        let out = crate::common::brittle(&["analyze", "s"], dir.path());
        assert!(out.status.success(), "{out:?}");
        let a: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join("s/analysis/summary.json")).unwrap(),
        )
        .unwrap();
        a["radii"][0]["points"][0]["crack_paths"].clone()
    };
    let own = analyze();
    assert!(
        own["n_runs"] == 1 && own["radial_length"]["mean"].is_number(),
        "{own}"
    );
    let path = dir.path().join("s/runs/R6_E1.44e7_seed1/summary.json");
    let mut summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    summary
        .as_object_mut()
        .unwrap()
        .remove("crack_paths")
        .unwrap();
    std::fs::write(&path, serde_json::to_string_pretty(&summary).unwrap()).unwrap();
    assert_eq!(analyze(), own);
}

/// A `brittle` command's output, asserted successful.
fn brittle_ok(args: &[&str], out: &Path) -> std::process::Output {
    let o = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(args)
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

#[test]
fn a_sweep_over_speeds_or_strain_rates_groups_its_runs_by_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plate");
    let common = ["--radii", "4", "--seeds", "2", "--lean", "--set"];
    let mut args = vec!["sweep"];
    args.extend(common);
    args.extend([
        "duration=1e-3",
        "--set",
        "loading=\"plate\"",
        "--speeds",
        "100,250",
        "--out",
    ]);
    brittle_ok(&args, &out);
    let mut names: Vec<String> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "R4_v1e2_seed1",
            "R4_v1e2_seed2",
            "R4_v2.5e2_seed1",
            "R4_v2.5e2_seed2"
        ]
    );
    // runs.csv names the speed each run was given, and books E_0 = ½ m_tot v².
    let mut csv = csv::Reader::from_path(out.join("runs.csv")).unwrap();
    let header = csv.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let mut speeds = Vec::new();
    for row in csv.records() {
        let row = row.unwrap();
        let f = |name: &str| row[col(name)].parse::<f64>().unwrap();
        assert_eq!(&row[col("control")], "impact_speed");
        let v = f("control_value");
        let e = 0.5 * f("total_mass") * v * v;
        assert!((f("energy") - e).abs() < 1e-12 * e, "{row:?}");
        speeds.push(v);
    }
    assert_eq!(speeds, [100.0, 100.0, 250.0, 250.0]);
    // The analysis has a point per speed, at the mean E_0 of its two seeds.
    brittle_ok(&["analyze"], &out);
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analysis/summary.json")).unwrap())
            .unwrap();
    let points = a["radii"][0]["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    for (p, v) in points.iter().zip([100.0, 250.0]) {
        assert_eq!(p["n_runs"], 2);
        assert_eq!(p["given"]["key"], "impact_speed");
        assert_eq!(p["given"]["value"], v);
        let e = p["energy"].as_f64().unwrap();
        let m = p["total_mass"].as_f64().unwrap();
        assert!((e - 0.5 * m * v * v).abs() < 1e-12 * e);
    }
    let report = std::fs::read_to_string(out.join("analysis/report.md")).unwrap();
    assert!(
        report.contains("(mean; impact_speed = 250 cm/s)"),
        "{report}"
    );

    // The explosion by strain rates.
    let out = dir.path().join("explosion");
    let mut args = vec!["sweep"];
    args.extend(common);
    args.extend([
        "duration=5e-4",
        "--set",
        "loading=\"explosion\"",
        "--strain-rates",
        "20",
        "--out",
    ]);
    brittle_ok(&args, &out);
    assert!(out.join("runs/R4_rate2e1_seed2").is_dir());
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("runs/R4_rate2e1_seed2/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["control"], "strain_rate");
    assert_eq!(s["strain_rate"], 20.0);

    // What does not fit is refused, naming the key.
    for (extra, key) in [
        (vec!["--speeds", "100"], "speeds"),
        (
            vec!["--set", "loading=\"plate\"", "--strain-rates", "10"],
            "strain_rates",
        ),
        (
            vec![
                "--set",
                "loading=\"plate\"",
                "--speeds",
                "100",
                "--energies",
                "1e7",
            ],
            "--speeds",
        ),
        (
            vec!["--set", "loading=\"plate\"", "--speeds", "-100"],
            "speeds",
        ),
        (
            vec![
                "--set",
                "loading=\"plate\"",
                "--speeds",
                "100",
                "--scale-energy-with-mass",
            ],
            "scale_energy_with_mass",
        ),
        // A speed in the shared configuration would drive runs named by energy.
        (
            vec![
                "--set",
                "loading=\"plate\"",
                "--set",
                "impact_speed=100",
                "--energies",
                "1.6e8",
            ],
            "impact_speed",
        ),
        // The scaling preset's window is in erg: it keeps no speed.
        (
            vec![
                "--preset",
                "scaling",
                "--set",
                "loading=\"plate\"",
                "--speeds",
                "100",
            ],
            "limits.energy_window",
        ),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_brittle"))
            .args(["sweep", "--radii", "4", "--out"])
            .arg(dir.path().join("refused"))
            .args(&extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(key), "{extra:?}: {err}");
    }
    assert!(!dir.path().join("refused").exists());
}

/// A locate on a real small disc: it adds rounds beyond the grid, writes
/// them down, keeps every run of them in runs.csv within its budget, and a
/// second call runs nothing. Two shards of the same locate started together
/// share its rounds and reach the same runs and the same record.
#[test]
fn a_locate_sweep_on_a_small_disc_adds_rounds_and_shards_reach_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let locate = |out: &Path, radii: &str, extra: &[&str]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_brittle"));
        c.args(["sweep", "--out"]).arg(out).args([
            "--radii",
            radii,
            "--energies",
            "2e6,1e7,5e7",
            "--seeds",
            "2",
            "--set",
            "duration=1e-3",
            // The step this test was written at: at the default 0.375 the
            // R = 3 disc's grid, extended to 1.25e9 erg (≈ 350 × the
            // paper's specific E_c, the projectile crossing several cells a
            // step), blows up, and the blow-up guard refuses it (exit 3) as
            // it should; this test is about the locate's rounds and shards.
            "--set",
            "time_step_safety=0.25",
            "--locate-width",
            "0.25",
            "--locate-max-runs",
            "14",
            "--lean",
        ]);
        c.args(extra);
        c
    };
    let one = dir.path().join("one");
    let out = locate(&one, "4", &["--jobs", "2"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("R = 4 cm, round 1:"), "{err}");
    let record = std::fs::read_to_string(one.join("locate.toml")).unwrap();
    let parsed: toml::Table = toml::from_str(&record).unwrap();
    let radius = &parsed["radius"].as_array().unwrap()[0];
    let rounds = radius["rounds"].as_array().unwrap();
    assert!(rounds.len() >= 2, "{record}");
    let spent = radius["spent"].as_integer().unwrap() as usize;
    assert!((7..=14).contains(&spent), "{record}");
    let csv = runs_csv(&one);
    assert_eq!(csv.lines().count() - 1, spent, "{csv}");
    // Energies beyond the grid's three were run.
    let energies: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert!(energies.len() > 3, "{csv}");
    // Done: a second call runs nothing and changes nothing.
    let again = locate(&one, "4", &["--jobs", "2"]).output().unwrap();
    assert!(again.status.success());
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(!err.contains(" done"), "{err}");
    assert_eq!(
        std::fs::read_to_string(one.join("locate.toml")).unwrap(),
        record
    );
    assert_eq!(runs_csv(&one), csv);
    let status = locate(&one, "4", &["--status"]).output().unwrap();
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(text.contains("round") && text.contains("E_c = "), "{text}");
    // Its analysis counts the runs of its rounds, not the grid's 6.
    analyze_ok(&one, &[]);
    let report = std::fs::read_to_string(one.join("analysis/report.md")).unwrap();
    let counted = format!("{spent} finished runs of the {spent} its located rounds have so far,");
    assert!(report.contains(&counted), "{report}");
    // Two shards at once, one worker each.
    let two = dir.path().join("two");
    let shards: Vec<_> = ["1/2", "2/2"]
        .iter()
        .map(|s| {
            locate(&two, "4", &["--jobs", "1", "--shard", s])
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap()
        })
        .collect();
    for mut s in shards {
        assert!(s.wait().unwrap().success());
    }
    assert_eq!(
        std::fs::read_to_string(two.join("locate.toml")).unwrap(),
        record
    );
    assert_eq!(runs_csv(&two), csv);
    // Radii go on independently: with R = 3 beside it, R = 4 reaches the
    // same runs as alone, whatever order the two workers took them in.
    let both = dir.path().join("both");
    let out = locate(&both, "3,4", &["--jobs", "2"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r4 = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| l.starts_with("4.0,"))
            .map(String::from)
            .collect()
    };
    assert_eq!(r4(&runs_csv(&both)), r4(&csv));
    assert!(runs_csv(&both).lines().any(|l| l.starts_with("3.0,")));
}

/// A lean sweep of small discs at `radii`, energies 5e6, 1e7 and 2e7 erg,
/// `seeds` seeds, each run lasting `duration_per_radius` × R and observed at
/// `observe` (a TOML list of s/cm), made in `out`.
fn observed_sweep(out: &Path, radii: &str, seeds: &str, duration_per_radius: &str, observe: &str) {
    let made = Command::new(env!("CARGO_BIN_EXE_brittle"))
        .args(["sweep", "--out"])
        .arg(out)
        .args([
            "--radii",
            radii,
            "--energies",
            "5e6,1e7,2e7",
            "--seeds",
            seeds,
            "--lean",
        ])
        .args([
            "--set",
            &format!("duration_per_radius={duration_per_radius}"),
        ])
        .args(["--set", &format!("observe_per_radius={observe}")])
        .output()
        .unwrap();
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
}

/// `brittle analyze OUT EXTRA...`.
fn analyze_sweep(out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_brittle"))
        .arg("analyze")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

/// `brittle analyze OUT EXTRA...`, which must succeed.
fn analyze_ok(out: &Path, extra: &[&str]) {
    let o = analyze_sweep(out, extra);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `OUT/SUB/summary.json` of an analysis.
fn analysis_summary(out: &Path, sub: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join(sub).join("summary.json")).unwrap())
        .unwrap()
}

/// A sweep read by `--observed-at` at the time its runs end is its own
/// analysis (the observation's fragments against the end's, by another
/// path: the beams intact then, fragments.csv's rows); read earlier it
/// differs; a time the runs did not observe is refused, naming the flag.
#[test]
fn a_sweep_observed_at_its_end_is_its_analysis() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    observed_sweep(&out, "3", "3", "1e-3", "[2e-4,1e-3]");
    let analyse = |extra: &[&str]| analyze_sweep(&out, extra);
    let read = |sub: &str| analysis_summary(&out, sub);
    for extra in [
        &[][..],
        &["--observed-at", "1e-3"],
        &["--observed-at", "2e-4"],
    ] {
        analyze_ok(&out, extra);
    }
    let (end, at_end, early) = (
        read("analysis"),
        read("analysis-at-1e-3"),
        read("analysis-at-2e-4"),
    );
    let fields = |a: &serde_json::Value| -> Vec<serde_json::Value> {
        let r = &a["radii"][0];
        let mut v: Vec<serde_json::Value> = ["ec_m2", "ec_mbar", "beta", "tau_mle", "tau_lsq"]
            .iter()
            .map(|k| r[k].clone())
            .collect();
        for p in r["points"].as_array().unwrap() {
            for k in [
                "m_max_frac",
                "m_second_frac",
                "m2_over_m1",
                "n_fragments",
                "cracking_efficiency",
                "tau_mle",
                "tau_lsq",
            ] {
                v.push(p[k].clone());
            }
        }
        v
    };
    assert_eq!(fields(&end), fields(&at_end));
    assert_ne!(fields(&end), fields(&early));
    // Earlier, fewer beams had broken: less cracking energy at every point.
    let ed = |a: &serde_json::Value| -> Vec<f64> {
        a["radii"][0]["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["cracking_efficiency"]["mean"].as_f64().unwrap())
            .collect()
    };
    assert!(ed(&early).iter().zip(ed(&end)).all(|(a, b)| *a <= b));
    let refused = analyse(&["--observed-at", "5e-4"]);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--observed-at") && err.contains("0.0002, 0.001"),
        "{err}"
    );
    assert_eq!(early["observed_at"], 2e-4);
    assert!(end.get("observed_at").is_none());
    let report = std::fs::read_to_string(out.join("analysis-at-2e-4/report.md")).unwrap();
    assert!(report.contains("Read at t = 2e-4 s/cm × R"), "{report}");
    // A folder that lost its observations.csv is damaged, named.
    let run = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.join("observations.csv").is_file())
        .unwrap();
    std::fs::remove_file(run.join("observations.csv")).unwrap();
    let damaged = analyse(&[]);
    let err = String::from_utf8_lossy(&damaged.stderr);
    assert!(
        !damaged.status.success() && err.contains("observations.csv"),
        "{err}"
    );
}

/// `analyze --radii` reads only the runs at those radii: each radius's
/// numbers are the whole folder's analysis's, the others are left out (the
/// plan's count too), the folder is named with them, and a radius without
/// runs is refused, naming the ones there are.
#[test]
fn analyze_of_some_radii_is_the_whole_analysis_at_those_radii() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    observed_sweep(&out, "3,4", "2", "5e-4", "[2e-4]");
    let analyse = |extra: &[&str]| analyze_sweep(&out, extra);
    let read = |sub: &str| analysis_summary(&out, sub);
    for extra in [
        &[][..],
        &["--radii", "4"],
        &["--observed-at", "2e-4"],
        &["--observed-at", "2e-4", "--radii", "3"],
    ] {
        analyze_ok(&out, extra);
    }
    let (all, four) = (read("analysis"), read("analysis-R4"));
    assert_eq!(all["radii"].as_array().unwrap().len(), 2);
    assert_eq!(four["radii"].as_array().unwrap().len(), 1);
    assert_eq!(four["radii"][0], all["radii"][1]);
    assert_eq!(four["only_radii"], serde_json::json!([4.0]));
    assert!(all.get("only_radii").is_none());
    assert_eq!(
        (four["n_runs"].as_u64(), four["n_planned"].as_u64()),
        (Some(6), Some(6))
    );
    assert!(out.join("analysis-R4/fig3_largest_fragments.png").is_file());
    let (all_early, three_early) = (read("analysis-at-2e-4"), read("analysis-at-2e-4-R3"));
    assert_eq!(three_early["radii"][0], all_early["radii"][0]);
    assert_eq!(three_early["observed_at"], 2e-4);
    let report = std::fs::read_to_string(out.join("analysis-R4/report.md")).unwrap();
    assert!(report.contains("Only the runs at R = 4 cm"), "{report}");
    let refused = analyse(&["--radii", "3,5"]);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--radii") && err.contains("5") && err.contains("3, 4"),
        "{err}"
    );
    // Each energy's runs resampled apart: its own folder, said so; the
    // default resamples seeds. The point estimates do not depend on it.
    analyze_ok(&out, &["--radii", "4", "--bootstrap", "runs"]);
    let runs = read("analysis-R4-by-runs");
    assert_eq!(
        (runs["resampling"].as_str(), four["resampling"].as_str()),
        (Some("runs"), Some("seeds"))
    );
    let value = |a: &serde_json::Value| a["radii"][0]["ec_m2"]["parabola"]["value"].clone();
    assert!(value(&four).is_number(), "{four}");
    assert_eq!(value(&runs), value(&four));
    let report = std::fs::read_to_string(out.join("analysis-R4-by-runs/report.md")).unwrap();
    assert!(report.contains("`--bootstrap runs`"), "{report}");
    let bad = analyse(&["--bootstrap", "energies"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--bootstrap"));
}
