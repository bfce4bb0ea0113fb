//! `brittle sweep`: the plan from its flags, the sweep (or its locate
//! rounds), and `--status`.

use super::args::{EcArg, SweepArgs};
use super::config::{apply_sets, load_config};
use brittle::options::RunOptions;
use brittle::run::RunError;
use brittle::sweep::{Outcome, Plan, PlanChanges, sweep};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::Path;

pub(crate) fn resolve_plan(args: &SweepArgs) -> Result<Plan, RunError> {
    let mut plan = Plan::from_source(args.plan.as_deref(), args.preset.as_deref())?;
    plan.config = apply_sets(load_config(args.config.as_ref(), plan.config)?, &args.set)?;
    plan.with_changes(&PlanChanges {
        radii: args.radii.clone(),
        energies: args.energies.clone(),
        energy_range: args.energy_range.clone(),
        speeds: args.speeds.clone(),
        strain_rates: args.strain_rates.clone(),
        seed_count: args.seeds,
        seeds: args.seed_list.clone(),
        scale_energy_with_mass: args.scale_energy_with_mass,
        reference_radius: args.reference_radius,
        locate: args.locate,
        locate_width: args.locate_width,
        locate_max_runs: args.locate_max_runs,
        locate_estimator: args.locate_estimator.map(EcArg::estimator),
    })
}

/// The `sweep --status` report.
pub(crate) fn print_status(
    status: &[brittle::sweep::RadiusStatus],
    out: &Path,
    workers: usize,
) -> Result<(), RunError> {
    use brittle::sweep::human_duration;
    say!("sweep folder    {}", out.display());
    let (mut planned, mut finished) = (0, 0);
    for s in status {
        let ran = if s.finished > 0 {
            format!(" ({} of run time)", human_duration(s.wall_seconds))
        } else {
            String::new()
        };
        let rest = match s.seconds_left {
            _ if s.finished == s.planned => String::new(),
            Some(t) => format!(
                "; {} left, ≈ {} of run time{}",
                s.planned - s.finished,
                human_duration(t),
                if s.finished == 0 {
                    " (scaled by R³)"
                } else {
                    ""
                }
            ),
            None => format!("; {} left", s.planned - s.finished),
        };
        let label = format!("R = {} cm", s.radius);
        say!(
            "{label:<16}{} of {} runs finished{ran}{rest}",
            s.finished,
            s.planned
        );
        for d in &s.damaged {
            say!("                damaged, not finished (a sweep runs it again): {d}");
        }
        planned += s.planned;
        finished += s.finished;
    }
    let left = brittle::sweep::time_left(status, 1).zip(brittle::sweep::time_left(status, workers));
    match left {
        Some((run_time, wall)) if finished < planned => say!(
            "all             {finished} of {planned}; ≈ {} of run time, ≈ {} with {workers} at once (--jobs)",
            human_duration(run_time),
            human_duration(wall)
        ),
        _ => say!("all             {finished} of {planned}"),
    }
    Ok(())
}

/// The `sweep --status` line on the folder's arithmetic.
pub(crate) fn print_fingerprint(check: &brittle::sweep::FingerprintCheck) -> Result<(), RunError> {
    use brittle::sweep::FingerprintCheck::*;
    match check {
        Same(mine) => {
            say!("arithmetic      {mine}: this build's, the same as the folder's runs")
        }
        Differs(mine, rec) => say!(
            "arithmetic      this build's {mine} DIFFERS from the folder's {} (brittle {}): \
             a sweep here is refused without --allow-mixed-builds",
            rec.arithmetic,
            rec.version
        ),
        Unrecorded(mine) => {
            say!("arithmetic      {mine} (this build's); the folder records none yet")
        }
    }
    Ok(())
}

/// What became of a sweep's run, in the words of its progress line.
pub(crate) fn outcome_text(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Ran => "done".to_string(),
        Outcome::Resumed(t) => format!(
            "done (went on from its checkpoint at t = {:.4} ms)",
            t * 1e3
        ),
        Outcome::Redone(why) => format!("done again (its folder was damaged: {why})"),
        Outcome::Skipped => "already finished".to_string(),
        Outcome::Busy => "running in another process, left to it".to_string(),
        Outcome::Failed(e) => format!("FAILED: {e}"),
    }
}

/// The `sweep --status` report of a locate: per radius, its round, the
/// peaks' intervals against the goal, and what it runs next.
pub(crate) fn print_locate_status(
    plan: &Plan,
    locations: &[brittle::sweep::locate::Location],
    out: &Path,
    workers: usize,
) -> Result<(), RunError> {
    use brittle::sweep::human_duration;
    let goal = plan.locate.as_ref().map_or(0.0, |l| l.width);
    say!("sweep folder    {}", out.display());
    let all: Vec<brittle::sweep::Job> = locations
        .iter()
        .flat_map(|l| l.rounds.iter().flat_map(|r| r.jobs(l.radius)))
        .collect();
    let status = brittle::sweep::status(&all, out, brittle::sweep::Check::Summary);
    for l in locations {
        let round = l.rounds.len() - 1;
        let why = &l.rounds[round].why;
        // The budget counts whole rounds; the round under way apart.
        let in_round = l.rounds[round].jobs(l.radius).len();
        let under_way = if l.pending.is_empty() {
            String::new()
        } else {
            format!(
                ", this round {} of its {in_round} finished",
                in_round - l.pending.len()
            )
        };
        say!(
            "{:<16}round {round} ({why}); {} of at most {} runs spent in finished rounds{under_way}",
            format!("R = {} cm", l.radius),
            l.spent,
            l.budget
        );
        for p in &l.peaks {
            let line = match (p.ec, p.half_width) {
                (Some(i), Some(w)) => format!(
                    "E_c = {:.4e} erg [{:.4e}, {:.4e}], ±{:.1}% (goal ±{:.1}%){}",
                    i.value,
                    i.lo.unwrap_or(f64::NAN),
                    i.hi.unwrap_or(f64::NAN),
                    100.0 * w,
                    100.0 * goal,
                    match (p.narrow, p.grid_fine) {
                        (true, _) => ": located",
                        (false, false) => ": the grid around it still coarse",
                        (false, true) => "",
                    }
                ),
                _ => "not located yet".into(),
            };
            say!("                {:<10} {line}", p.observable.label());
        }
        match &l.done {
            Some(why) => say!("                done: {why}"),
            None => {
                let mut energies: Vec<f64> = l.pending.iter().map(|j| j.value).collect();
                energies.dedup();
                let list: Vec<String> = energies.iter().map(|e| format!("{e:e}")).collect();
                let left = status
                    .iter()
                    .find(|s| s.radius == l.radius)
                    .and_then(|s| s.seconds_left)
                    .map_or(String::new(), |t| {
                        format!(", ≈ {} of run time", human_duration(t))
                    });
                say!(
                    "                next: {} runs of this round at {} erg{left}",
                    l.pending.len(),
                    list.join(", ")
                );
            }
        }
    }
    let left = brittle::sweep::time_left(&status, workers);
    if let Some(t) = left.filter(|_| locations.iter().any(|l| l.done.is_none())) {
        say!(
            "this round      ≈ {} with {workers} at once (--jobs); later rounds are decided by its results",
            human_duration(t)
        );
    }
    Ok(())
}

/// `brittle sweep` with a `[locate]`: round by round until E_c is located.
pub(crate) fn cmd_locate(
    args: &SweepArgs,
    plan: &Plan,
    workers: usize,
    run_opts: &RunOptions,
) -> Result<(), RunError> {
    use brittle::sweep::locate::{Location, locate_sweep, locations};
    let locate = plan.locate.as_ref().expect("a locate plan");
    if args.status {
        print_locate_status(
            plan,
            &locations(plan, locate, &args.out),
            &args.out,
            workers,
        )?;
        print_fingerprint(&brittle::sweep::fingerprint_check(plan, &args.out)?)?;
        return Ok(());
    }
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs {msg}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let terminal = std::io::stderr().is_terminal();
    // A run held by another process is named once, not at every look.
    let told_busy = std::sync::Mutex::new(Vec::<String>::new());
    let report = |job: &brittle::sweep::Job, outcome: &Outcome, done: usize, total: usize| {
        if matches!(outcome, Outcome::Busy) {
            let mut told = told_busy.lock().expect("no worker panicked");
            if told.contains(&job.name()) {
                return;
            }
            told.push(job.name());
        }
        if terminal {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            bar.set_message(format!("{} {}", job.name(), outcome_text(outcome)));
        } else {
            complain!("[{done}/{total}] {} {}", job.name(), outcome_text(outcome));
        }
    };
    let on_round = |locations: &[Location]| {
        for l in locations.iter().filter(|l| !l.pending.is_empty()) {
            let round = l.rounds.len() - 1;
            let text = format!(
                "R = {} cm, round {round}: {} runs ({})",
                l.radius,
                l.pending.len(),
                l.rounds[round].why
            );
            if terminal {
                bar.println(text);
            } else {
                complain!("{text}");
            }
        }
    };
    let located = locate_sweep(
        plan,
        &args.out,
        workers,
        run_opts,
        args.shard,
        args.allow_mixed_builds,
        &report,
        &on_round,
    )?;
    bar.finish_and_clear();
    print_locate_status(plan, &located.locations, &args.out, workers)?;
    say!(
        "locate.toml     {}",
        args.out.join(brittle::sweep::locate::LOCATE_FILE).display()
    );
    let failed: Vec<_> = located
        .outcomes
        .iter()
        .filter(|(_, o)| matches!(o, Outcome::Failed(_)))
        .collect();
    for (job, o) in &failed {
        if let Outcome::Failed(e) = o {
            complain!("failed: {}: {e}", job.name());
        }
    }
    if !failed.is_empty() {
        // Every failure a locate goes on past is a blow-up (others stop it).
        return Err(RunError::RunsFailed {
            failed: failed.len(),
            blow_ups: true,
        });
    }
    Ok(())
}

/// How many runs at once: `--jobs`, or every core; 0 is refused.
fn workers(args: &SweepArgs) -> Result<usize, RunError> {
    let workers = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if workers == 0 {
        return Err(RunError::Usage(brittle::config::ConfigError {
            key: "--jobs".into(),
            value: "0".into(),
            allowed: "at least 1".into(),
        }));
    }
    Ok(workers)
}

pub(crate) fn cmd_sweep(args: SweepArgs) -> Result<(), RunError> {
    let plan = resolve_plan(&args)?;
    for w in plan.cut_short_warnings() {
        complain!("warning: {w}");
    }
    let mut jobs = plan.jobs();
    if let Some(shard) = args.shard {
        jobs = shard.select(jobs);
    }
    let workers = workers(&args)?;
    let run_opts = RunOptions {
        threads: args.threads,
        lean: args.lean,
        checkpoint_every: args.checkpoint_every,
        ..RunOptions::default()
    };
    run_opts.validate()?;
    if plan.locate.is_some() {
        return cmd_locate(&args, &plan, workers, &run_opts);
    }
    if args.status {
        plan.validate()?;
        print_status(
            &brittle::sweep::status(&jobs, &args.out, brittle::sweep::Check::Whole),
            &args.out,
            workers,
        )?;
        print_fingerprint(&brittle::sweep::fingerprint_check(&plan, &args.out)?)?;
        return Ok(());
    }
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs {msg}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let terminal = std::io::stderr().is_terminal();
    // Our own estimate, not indicatif's (which would take the runs found
    // finished at the start for speed): `--status`'s, from the median run
    // time of the folder's runs, renewed as each run finishes.
    let report = |job: &brittle::sweep::Job, outcome: &Outcome, done: usize, total: usize| {
        let what = outcome_text(outcome);
        let left = match outcome {
            Outcome::Ran | Outcome::Resumed(_) | Outcome::Redone(_) if done < total => {
                brittle::sweep::time_left(
                    &brittle::sweep::status(&jobs, &args.out, brittle::sweep::Check::Summary),
                    workers,
                )
            }
            _ => None,
        };
        let left = match left {
            Some(t) => format!(" (about {} left)", brittle::sweep::human_duration(t)),
            None => String::new(),
        };
        if terminal {
            bar.set_position(done as u64);
            bar.set_message(format!("{} {what}{left}", job.name()));
        } else {
            // A closed stderr (its reader gone) must not stop the sweep.
            complain!("[{done}/{total}] {} {what}{left}", job.name());
        }
    };
    let outcomes = sweep(
        &plan,
        &jobs,
        &args.out,
        workers,
        &run_opts,
        args.allow_mixed_builds,
        &report,
    )?;
    bar.finish_and_clear();
    summarize_sweep(&args, &jobs, &outcomes)
}

/// What a sweep did, said at its end (its folder, how many runs ran, were
/// finished, were another process's, failed, and each failure), and the
/// error that gives its exit status: 3 when every failure was a blow-up.
fn summarize_sweep(
    args: &SweepArgs,
    jobs: &[brittle::sweep::Job],
    outcomes: &[Outcome],
) -> Result<(), RunError> {
    let failed: Vec<_> = jobs
        .iter()
        .zip(outcomes)
        .filter(|(_, o)| matches!(o, Outcome::Failed(_)))
        .collect();
    let count = |f: fn(&Outcome) -> bool| outcomes.iter().filter(|o| f(o)).count();
    let ran = count(|o| matches!(o, Outcome::Ran | Outcome::Resumed(_) | Outcome::Redone(_)));
    let busy = count(|o| matches!(o, Outcome::Busy));
    say!("sweep folder    {}", args.out.display());
    say!(
        "runs            {} in this sweep: {ran} run now, {} already finished, {busy} running in \
         another process, {} failed",
        jobs.len(),
        jobs.len() - ran - busy - failed.len(),
        failed.len()
    );
    say!(
        "runs.csv        {} finished runs",
        brittle::sweep::finished_runs(&args.out).map_or(0, |r| r.len())
    );
    for (job, o) in &failed {
        if let Outcome::Failed(e) = o {
            complain!("failed: {}: {e}", job.name());
        }
    }
    if !failed.is_empty() {
        // 3 when every failure was a numerical blow-up (recorded in runs.csv).
        let blow_ups = failed
            .iter()
            .all(|(_, o)| matches!(o, Outcome::Failed(RunError::BlowUp(_))));
        return Err(RunError::RunsFailed {
            failed: failed.len(),
            blow_ups,
        });
    }
    Ok(())
}
