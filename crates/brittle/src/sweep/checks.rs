//! What a sweep checks of its folder before it adds a run: one axis, no
//! foreign runs, the same arithmetic (the fingerprint record).

use super::{Job, Plan, control_of_name};
use crate::config::{Config, ConfigError, Control};
use crate::error::RunError;
use crate::files::write_atomic;
use crate::fingerprint;
use crate::output::read::check_run_folder;
use crate::study::*;
use std::io::Write;
use std::path::Path;

/// A sweep folder holds runs of one axis: energies, or one loading's
/// speeds or strain rates. Runs over another axis (their names say it) are
/// refused, naming one: the analysis would set two families side by side
/// at different E_0 as one curve.
pub(super) fn refuse_another_axis(plan: &Plan, runs: &Path) -> Result<(), RunError> {
    let (mine, _) = plan.axis();
    let entries = std::fs::read_dir(runs).map_err(|source| RunError::Read {
        path: runs.into(),
        source,
    })?;
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    if let Some((name, other)) = names
        .iter()
        .filter_map(|n| Some((n, control_of_name(n)?)))
        .find(|(_, c)| *c != mine)
    {
        let flag = |c: Control| match c {
            Control::Energy => "--energies",
            Control::ImpactSpeed | Control::CollisionSpeed => "--speeds",
            Control::StrainRate => "--strain-rates",
        };
        return Err(RunError::Usage(ConfigError {
            key: flag(mine).into(),
            value: format!("(runs over {})", mine.key()),
            allowed: format!(
                "runs of the folder's own axis: {} holds runs over {} ({name}); use another --out",
                runs.display(),
                other.key()
            ),
        }));
    }
    Ok(())
}

/// A finished run counts for a job only if it was made with the job's resolved
/// configuration: a folder of the same name from another configuration (an
/// earlier sweep with other `--set` values into the same `--out`) is refused
/// before anything runs, rather than silently reused. One difference is no
/// difference: a run the stop rule's cap did not stop
/// ([`the_cap_did_not_act`]) is the run any other cap it ends before would
/// make, step for step.
pub(super) fn refuse_foreign_runs(plan: &Plan, jobs: &[Job], runs: &Path) -> Result<(), RunError> {
    for job in jobs {
        let folder = runs.join(job.name());
        // A damaged folder is not a run of either configuration: the sweep
        // runs it again.
        let Ok((summary, _)) = check_run_folder(&folder) else {
            continue;
        };
        // Compared as configurations, not as text: a config.toml written
        // before a key existed means what it meant (Config::from_toml).
        let made_with = std::fs::read_to_string(folder.join("config.toml"))
            .ok()
            .and_then(|t| Config::from_written_toml(&t).ok());
        let wanted = plan.config_of(job).resolved();
        let same = made_with.as_ref().is_some_and(|made| {
            let made = made.resolved();
            made == wanted || the_cap_did_not_act(&made, &wanted, &summary)
        });
        if !same {
            // The likeliest cause since a default switched: a sweep of old
            // runs resumed with a plan that does not name a dated key.
            let dated = made_with
                .as_ref()
                .and_then(|m| dated_difference(&m.resolved(), &wanted))
                .map(|(key, made, section)| {
                    format!(
                        "; it was made with {key} = {made} (the default before the switch \
                         of docs/TIMESTEP.md {section}): set it in the plan's [config] or with \
                         --set to go on with it"
                    )
                });
            let capped = made_with.as_ref().and_then(|m| {
                let m = m.resolved();
                (m.max_duration != wanted.max_duration && differs_only_in_cap(&m, &wanted)).then(
                    || {
                        let why = if !m.reached_cap(summary.duration, step_of(&summary)) {
                            format!("it ran to {} s", summary.duration)
                        } else {
                            format!("it was stopped at its max_duration = {} s", m.max_duration)
                        };
                        format!(
                            "; {why}, and this radius's max_duration is {} s: remove it to \
                             make it again with that cap",
                            wanted.max_duration
                        )
                    },
                )
            });
            let hint = dated.or(capped).unwrap_or_default();
            return Err(RunError::Usage(ConfigError {
                key: "--out".into(),
                value: folder.display().to_string(),
                allowed: format!(
                    "a sweep folder whose finished runs have this sweep's configuration \
                     (that run's config.toml differs: use a new --out, or remove the run{hint})"
                ),
            }));
        }
    }
    Ok(())
}

/// Whether a finished run (its resolved configuration `made`, its
/// `summary`) is the run `wanted` would make although the two differ in
/// `max_duration`: they differ in nothing else, and the run ended (by the
/// quiet rule, or at its fixed `duration` or `duration_per_radius`) a step or more before either cap.
/// The cap acts only in the stop rule (a run is over at `max_duration`), so
/// until then the two runs take the same steps, bit for bit; only the run's
/// config.toml still names the cap it was made with.
fn the_cap_did_not_act(made: &Config, wanted: &Config, summary: &crate::output::Summary) -> bool {
    let cap = made.max_duration.min(wanted.max_duration);
    differs_only_in_cap(made, wanted)
        && (made.fixed_duration().is_some() || summary.duration < cap - step_of(summary))
}

/// Whether the configurations `made` and `wanted` are equal but for
/// `max_duration`.
fn differs_only_in_cap(made: &Config, wanted: &Config) -> bool {
    Config {
        max_duration: wanted.max_duration,
        ..made.clone()
    } == *wanted
}

/// The run's time step Δt (s): its summary's, or for a summary from before
/// that field its duration over its steps.
fn step_of(summary: &crate::output::Summary) -> f64 {
    if summary.time_step > 0.0 {
        summary.time_step
    } else {
        summary.duration / summary.steps.max(1) as f64
    }
}

/// The first of the [`crate::config::DATED_KEYS`] in which the resolved
/// configurations `made` and `wanted` differ: its key, `made`'s value (as
/// TOML) and the switch's section of docs/TIMESTEP.md.
fn dated_difference(
    made: &Config,
    wanted: &Config,
) -> Option<(&'static str, String, &'static str)> {
    let (m, w) = (
        toml::Table::try_from(made).ok()?,
        toml::Table::try_from(wanted).ok()?,
    );
    crate::config::DATED_KEYS
        .into_iter()
        .find(|d| m.get(d.key) != w.get(d.key))
        .map(|d| {
            let made = m.get(d.key).map_or("(none)".into(), toml::Value::to_string);
            (d.key, made, d.section)
        })
}

/// Compare this build's arithmetic for `plan` with the record in `sweep_dir`.
/// Runs the reference impact (~0.2 s); writes nothing.
pub fn fingerprint_check(plan: &Plan, sweep_dir: &Path) -> Result<FingerprintCheck, RunError> {
    let mine = fingerprint::arithmetic(&plan.config)?;
    Ok(match read_fingerprint(sweep_dir)? {
        None => FingerprintCheck::Unrecorded(mine),
        Some(rec) if rec.arithmetic == mine || rec.mixed.contains(&mine) => {
            FingerprintCheck::Same(mine)
        }
        Some(rec) => FingerprintCheck::Differs(mine, rec),
    })
}

/// Make sure the runs this build adds to `sweep_dir` compute like those
/// already there, and record its fingerprint.
///
/// * No record: this build's is written. If finished runs are already there
///   (a folder from a build before the record), they cannot be checked; a
///   note on stderr says so.
/// * The same: nothing to do.
/// * Another, and finished runs are there: refused (exit 2, key `--out`) —
///   unless `allow_mixed`, which adds this build's fingerprint to `mixed`
///   so the record shows that the folder holds two arithmetics. Without
///   finished runs the record is simply replaced.
pub fn check_fingerprint(plan: &Plan, sweep_dir: &Path, allow_mixed: bool) -> Result<(), RunError> {
    let path = sweep_dir.join(FINGERPRINT_FILE);
    let finished = has_finished_runs(&sweep_dir.join("runs"));
    let fresh = |mine| FolderFingerprint {
        arithmetic: mine,
        version: crate::VERSION.into(),
        mixed: Vec::new(),
    };
    let record = match fingerprint_check(plan, sweep_dir)? {
        FingerprintCheck::Same(_) => return Ok(()),
        FingerprintCheck::Unrecorded(mine) => {
            if finished {
                // A note to a closed stderr is dropped, not a panic.
                let _ = writeln!(
                    std::io::stderr(),
                    "note: {} had no {FINGERPRINT_FILE}; recording this build's arithmetic \
                     ({mine}); the runs already there were not checked against it",
                    sweep_dir.display()
                );
            }
            fresh(mine)
        }
        FingerprintCheck::Differs(mine, mut rec) => {
            if !finished {
                fresh(mine)
            } else if allow_mixed {
                let _ = writeln!(
                    std::io::stderr(),
                    "warning: this build's arithmetic ({mine}) differs from that of the runs \
                     in {} ({}); adding runs anyway (--allow-mixed-builds), recorded in {FINGERPRINT_FILE}",
                    sweep_dir.display(),
                    rec.arithmetic
                );
                rec.mixed.push(mine);
                rec
            } else {
                return Err(RunError::Usage(ConfigError {
                    key: "--out".into(),
                    value: sweep_dir.display().to_string(),
                    allowed: format!(
                        "a sweep folder whose runs this build would repeat bit for bit: its \
                         runs were made by a build with arithmetic fingerprint {} (brittle {}), \
                         this build's is {mine}, so its runs would not be comparable with them \
                         (use a new --out, the build that made them, or --allow-mixed-builds)",
                        rec.arithmetic, rec.version
                    ),
                }));
            }
        }
    };
    let text = toml::to_string(&record).expect("a fingerprint record serialises");
    write_atomic(&path, text.as_bytes()).map_err(|source| RunError::Io { path, source })
}
