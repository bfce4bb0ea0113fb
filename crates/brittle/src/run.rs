//! One impact simulation into a run folder, crash-safe: the folder is written
//! under a temporary name beside its destination and renamed only when every
//! file is complete, so a run folder that exists is a finished run.
//!
//! While it runs, the process holds an exclusive lock on `.NAME.lock` beside
//! the folder NAME (an OS file lock, released by the kernel when the process
//! dies, however it dies). A second process asked for the same NAME is
//! refused (exit status 2, or skipped by a sweep: [`RunError::Busy`]), and a
//! temporary folder `.NAME.tmp-PID` whose lock is free belongs to a dead
//! process: the next run or sweep of NAME removes it.

use crate::checkpoint::{self, Checkpoint, Header};
use crate::config::{Config, ConfigError};
use crate::options::RunOptions;
use crate::output::{Summary, write_run};
use crate::result::RunResult;
use crate::sim::Simulation;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use crate::error::RunError;

/// Steps between progress callbacks and blow-up checks.
pub const REPORT_EVERY: u64 = 500;

/// The default run folder for a configuration: `runs/R<radius>_E<energy>_seed<seed>`.
pub fn default_out(cfg: &Config) -> PathBuf {
    PathBuf::from("runs").join(format!(
        "R{}_E{:e}_seed{}",
        cfg.radius, cfg.energy, cfg.seed
    ))
}

fn out_error(out: &Path, allowed: &str) -> RunError {
    RunError::Usage(ConfigError {
        key: "--out".into(),
        value: out.display().to_string(),
        allowed: allowed.into(),
    })
}

/// `--force` replaces `out` only if it is a run folder: an entry no run
/// writes (a user's file, a sweep's `runs/`) is refused, exit 2, naming it.
fn refuse_foreign(out: &Path) -> Result<(), RunError> {
    let foreign = crate::output::foreign_entry(out).map_err(|source| RunError::Io {
        path: out.into(),
        source,
    })?;
    match foreign {
        None => Ok(()),
        Some(name) => Err(out_error(
            out,
            &format!(
                "a run folder to replace: it holds `{name}`, which no run writes (--force \
                 replaces only a brittle run folder; move it, or choose another --out)"
            ),
        )),
    }
}

/// A run folder `out` claimed for writing: refused if it exists (unless
/// `force`) or is a file, its parent made, and this process's lock on the
/// name held until the claim is dropped; `tmp` is the temporary folder the
/// files go to before they are renamed into place.
struct Claim {
    parent: PathBuf,
    name: String,
    tmp: PathBuf,
    _lock: OutLock,
}

impl Claim {
    fn of(out: &Path, force: bool) -> Result<Claim, RunError> {
        let exists = || {
            out_error(
                out,
                "a path that does not exist yet (or pass --force to replace it)",
            )
        };
        if out.exists() && !force {
            return Err(exists());
        }
        if out.exists() && !out.is_dir() {
            return Err(out_error(
                out,
                "a folder: --force replaces a run folder, never a file",
            ));
        }
        if out.is_dir() {
            refuse_foreign(out)?;
        }
        let name = out
            .file_name()
            .ok_or_else(|| out_error(out, "a folder path with a final name"))?;
        let parent = crate::files::parent_of(out);
        let name = name.to_string_lossy().into_owned();
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        std::fs::create_dir_all(parent)
            .map_err(|e| out_error(out, &format!("a writable location ({e})")))?;
        let Some(lock) = OutLock::try_new(parent, &name)
            .map_err(|e| out_error(out, &format!("a writable location ({e})")))?
        else {
            return Err(RunError::Busy(out.into()));
        };
        // Another process may have finished it between the check above and the lock.
        if out.exists() && !force {
            return Err(exists());
        }
        Ok(Claim {
            parent: parent.to_path_buf(),
            name,
            tmp,
            _lock: lock,
        })
    }
}

/// Write the run folder of `sim` as it is now (stepped by its caller: a
/// loop of one's own, Python's `Simulation`) to `out`, with the rules of
/// [`run`]: refused if it exists unless `force`, written under a temporary
/// name and renamed. `wall_seconds` is what the summary reports as the
/// run's wall time. No snapshots (they are taken during a run).
pub fn write_simulation(
    sim: &Simulation,
    opts: &RunOptions,
    out: &Path,
    force: bool,
    wall_seconds: f64,
) -> Result<Summary, RunError> {
    opts.validate()?;
    let claim = Claim::of(out, force)?;
    let tmp = &claim.tmp;
    let io = |source| RunError::Io {
        path: claim.parent.clone(),
        source,
    };
    remove_dead_temporaries(&claim.parent, &claim.name, |_| false).map_err(io)?;
    std::fs::create_dir(tmp).map_err(|e| out_error(out, &format!("a writable location ({e})")))?;
    let found = RunResult::of(sim, opts, 0, wall_seconds);
    let result = write_run(tmp, sim, &found, opts, &[])
        .map_err(io)
        .and_then(|()| {
            put_in_place(tmp, out, force)?;
            Ok(found.summary)
        });
    if result.is_err() {
        let _ = std::fs::remove_dir_all(tmp);
    }
    result
}

/// Run `cfg` and write its folder to `out`. An existing `out` is refused
/// unless `force`. `opts` says what is written beyond the standard files.
/// `progress` is called before the first step and every [`REPORT_EVERY`]
/// steps, after the blow-up check ([`Simulation::check_health`]).
pub fn run(
    cfg: &Config,
    opts: &RunOptions,
    out: &Path,
    force: bool,
    progress: &mut (dyn FnMut(&Simulation) + Send),
) -> Result<Summary, RunError> {
    cfg.validate()?;
    opts.validate()?;
    let claim = Claim::of(out, force)?;
    let (parent, name, tmp) = (claim.parent.as_path(), claim.name.as_str(), &claim.tmp);
    let io = |source| RunError::Io {
        path: parent.into(),
        source,
    };
    let taken = take_over(parent, name, cfg, opts, out)?;
    let adopted = taken.as_ref().map(|(dir, _)| dir.clone());
    remove_dead_temporaries(parent, name, |d| Some(d) == adopted.as_deref()).map_err(io)?;
    let resumed = match taken {
        Some((dir, ck)) => {
            std::fs::rename(&dir, tmp).map_err(io)?;
            Some(ck)
        }
        None => {
            std::fs::create_dir(tmp)
                .map_err(|e| out_error(out, &format!("a writable location ({e})")))?;
            None
        }
    };
    let result = simulate_into(cfg, opts, tmp, resumed, progress).and_then(|summary| {
        put_in_place(tmp, out, force)?;
        Ok(summary)
    });
    // A failed run's folder goes, but for one that failed writing (a full
    // disk) with a checkpoint: the next run of NAME goes on from it.
    let keep = matches!(result, Err(RunError::Io { .. })) && checkpoint::has_checkpoint(tmp);
    if result.is_err() && !keep {
        let _ = std::fs::remove_dir_all(tmp);
    }
    result
}

/// What `brittle run --resume PATH` goes on with: the run folder PATH is
/// to become (PATH itself, or NAME for a temporary `.NAME.tmp-PID`) and
/// the newest checkpoint among its dead temporaries, whose configuration
/// and outputs the run takes. An error (exit status 2) if there is none
/// this build can read; [`run`] then refuses one of another build.
pub fn checkpoint_to_resume(path: &Path) -> Result<(PathBuf, Checkpoint), RunError> {
    let bad = |allowed: String| {
        RunError::Usage(ConfigError {
            key: "--resume".into(),
            value: path.display().to_string(),
            allowed,
        })
    };
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let Some(file_name) = file_name else {
        return Err(bad("a run folder path with a final name".into()));
    };
    let parent = crate::files::parent_of(path);
    let name = temporary_of(&file_name).unwrap_or(&file_name).to_string();
    let out = parent.join(&name);
    if out.exists() {
        return Err(bad(format!(
            "a run not finished yet: {} is a finished run folder",
            out.display()
        )));
    }
    let found = checkpoint::candidates(parent, &name).map_err(|source| RunError::Io {
        path: parent.into(),
        source,
    })?;
    let mut why = Vec::new();
    for (dir, read) in found {
        match read {
            Ok((_, Some(ck))) => return Ok((out, ck)),
            Ok((h, None)) => why.push(format!("{}: {}", dir.display(), h.format_refusal())),
            Err(e) => why.push(e.to_string()),
        }
    }
    Err(bad(if why.is_empty() {
        format!(
            "a run whose temporary folder ({}/.{name}.tmp-PID) holds a checkpoint: there is none \
             (a run writes them with --checkpoint-every)",
            parent.display()
        )
    } else {
        format!("a run with a readable checkpoint: {}", why.join("; "))
    }))
}

/// The exclusive lock on `parent/.NAME.lock` of a run folder being written.
pub struct OutLock {
    file: std::fs::File,
    path: PathBuf,
}

impl OutLock {
    /// Take the lock of run folder `name` in `parent`; `None` if another
    /// process holds it.
    pub fn try_new(parent: &Path, name: &str) -> std::io::Result<Option<OutLock>> {
        let path = parent.join(format!(".{name}.lock"));
        loop {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&path)?;
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => return Ok(None),
                Err(std::fs::TryLockError::Error(e)) => return Err(e),
            }
            // The holder before us removes the file before it unlocks it
            // (Drop), so the file we locked may be one no longer at `path`:
            // then another process may lock the new one. Only a lock on the
            // file that is at `path` counts.
            if same_file(&file, &path) {
                return Ok(Some(OutLock { file, path }));
            }
        }
    }
}

/// Whether the open `file` is the file now at `path`.
fn same_file(file: &std::fs::File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

impl Drop for OutLock {
    /// Remove the lock file, then release it. A process that opened the file
    /// before its removal may then lock the removed file, but it finds the
    /// run folder finished (or its own check refuses it), so no two
    /// processes write one folder.
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

/// Remove the temporary folders `.NAME.tmp-*` of run folder `name` in
/// `parent` but those `keep` says to keep: the caller holds NAME's lock, so
/// their writers are dead.
fn remove_dead_temporaries(
    parent: &Path,
    name: &str,
    keep: impl Fn(&Path) -> bool,
) -> std::io::Result<()> {
    let prefix = format!(".{name}.tmp-");
    for entry in std::fs::read_dir(parent)? {
        let entry = entry?;
        if entry.file_name().to_string_lossy().starts_with(&prefix) && !keep(&entry.path()) {
            std::fs::remove_dir_all(entry.path())?;
        }
    }
    Ok(())
}

/// The dead temporary of run folder `name` in `parent` whose checkpoint
/// this run goes on from, with it: the newest made by this build for the
/// same configuration and outputs. `None` if there is none; with
/// `opts.resume_only`, that is an error naming why each was not taken.
fn take_over(
    parent: &Path,
    name: &str,
    cfg: &Config,
    opts: &RunOptions,
    out: &Path,
) -> Result<Option<(PathBuf, Checkpoint)>, RunError> {
    let found = checkpoint::candidates(parent, name).map_err(|source| RunError::Io {
        path: parent.into(),
        source,
    })?;
    let mut why = Vec::new();
    if !found.is_empty() {
        let (mine, text, outputs) = (Header::of(cfg)?, cfg.resolved().to_toml(), opts.outputs());
        for (dir, read) in found {
            match read {
                Ok((h, Some(ck))) if h.refusal(&mine).is_none() => {
                    if ck.config == text && ck.outputs == outputs {
                        return Ok(Some((dir, ck)));
                    }
                    why.push(format!(
                        "{}: of another configuration or other output options",
                        dir.display()
                    ));
                }
                Ok((h, _)) => why.push(format!(
                    "{}: {}",
                    dir.display(),
                    h.refusal(&mine).unwrap_or_default()
                )),
                Err(e) => why.push(e.to_string()),
            }
        }
    }
    if !opts.resume_only {
        return Ok(None);
    }
    Err(RunError::Usage(ConfigError {
        key: "--resume".into(),
        value: out.display().to_string(),
        allowed: if why.is_empty() {
            "a run whose temporary folder (.NAME.tmp-PID) holds a checkpoint: there is none \
             (a run writes them with --checkpoint-every)"
                .into()
        } else {
            format!(
                "a run with a checkpoint this build can go on from: {}",
                why.join("; ")
            )
        },
    }))
}

/// The run folder name of a temporary folder `.NAME.tmp-PID`.
pub fn temporary_of(file_name: &str) -> Option<&str> {
    let rest = file_name.strip_prefix('.')?;
    let at = rest.rfind(".tmp-")?;
    let pid = &rest[at + 5..];
    (!pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit())).then(|| &rest[..at])
}

/// Remove every dead temporary run folder in `parent` (`.NAME.tmp-PID`
/// whose NAME's lock is free) but those with a checkpoint, which the next
/// run of NAME goes on from; live ones, of runs in progress in any process,
/// are kept.
pub fn clean_dead_temporaries(parent: &Path) -> std::io::Result<()> {
    if !parent.is_dir() {
        return Ok(());
    }
    let mut names: Vec<String> = std::fs::read_dir(parent)?
        .filter_map(|e| e.ok())
        .filter_map(|e| temporary_of(&e.file_name().to_string_lossy()).map(String::from))
        .collect();
    names.sort();
    names.dedup();
    for name in names {
        if let Some(_lock) = OutLock::try_new(parent, &name)? {
            remove_dead_temporaries(parent, &name, checkpoint::has_checkpoint)?;
        }
    }
    Ok(())
}

/// Rename the finished folder `tmp` to `out`. Without `force`, an `out`
/// that appeared during the run (another process's result) is kept and this
/// run is refused (exit status 2) rather than replacing it. With `force`, an
/// existing `out` is renamed aside first, the new folder renamed in, then
/// the old one deleted: at every moment `out` is one whole run.
fn put_in_place(tmp: &Path, out: &Path, force: bool) -> Result<(), RunError> {
    let io = |source| RunError::Io {
        path: out.into(),
        source,
    };
    if force {
        return crate::files::swap_in(tmp, out).map_err(io);
    }
    if out.exists() {
        return Err(out_error(
            out,
            "a path that does not exist yet: another process wrote it while this run \
             ran (pass --force to replace it)",
        ));
    }
    // Every file on the disk before the folder takes its final name, so a
    // power loss cannot leave a truncated run under it. rename(2) onto a
    // directory that appeared since the check replaces it only if it is
    // empty; a finished run is never empty, so it fails.
    crate::files::sync_tree(tmp).map_err(io)?;
    std::fs::rename(tmp, out).map_err(io)?;
    crate::files::sync_dir(crate::files::parent_of(out)).map_err(io)
}

/// Simulate `cfg` to its end and write the run's files into the existing
/// `dir`: from its start, or from `resumed`, a checkpoint of it (of `cfg`
/// and `opts`' outputs, by this build). With `opts.checkpoint_every`, a
/// checkpoint goes to `dir` as it runs; it is removed before the files are
/// written.
pub fn simulate_into(
    cfg: &Config,
    opts: &RunOptions,
    dir: &Path,
    resumed: Option<Checkpoint>,
    progress: &mut (dyn FnMut(&Simulation) + Send),
) -> Result<Summary, RunError> {
    let corrupt = |why: String| RunError::Corrupt {
        path: dir.join(checkpoint::FILE),
        line: None,
        why,
    };
    let io = |source| RunError::Io {
        path: dir.into(),
        source,
    };
    let (mut sim, resumed) = match resumed {
        Some(ck) => {
            // A write the killed process did not finish.
            checkpoint::remove(dir, false).map_err(io)?;
            (
                ck.simulation().map_err(|e| corrupt(e.to_string()))?,
                Some(ck),
            )
        }
        None => (Simulation::new(cfg)?, None),
    };
    sim.set_threads(opts.threads);
    let dt = sim.time_step();
    if let Some(every) = opts.snapshot_every.filter(|&e| e < dt) {
        return Err(RunError::Usage(ConfigError {
            key: "--snapshot-every".into(),
            value: format!("{every:e}"),
            allowed: format!("at least the time step, {dt:e} s"),
        }));
    }
    let (mut schedule, mut states, mut next_at, wall_before) = match resumed {
        Some(ck) => (ck.schedule, ck.states, ck.next_at, ck.wall_seconds),
        None => {
            let mut schedule = opts.schedule(dt);
            let mut states = Vec::new();
            if schedule.due(0.0) {
                states.push(sim.state());
            }
            (schedule, states, opts.checkpoint_every.unwrap_or(0.0), 0.0)
        }
    };
    let header = match opts.checkpoint_every {
        Some(_) => Some(Header::of(cfg)?),
        None => None,
    };
    let text = cfg.resolved().to_toml();
    progress(&sim);
    let start = Instant::now();
    sim.in_pool(|sim| -> Result<(), RunError> {
        while !sim.finished() {
            sim.step();
            if schedule.due(sim.time()) {
                states.push(sim.state());
            }
            if sim.steps().is_multiple_of(REPORT_EVERY) {
                sim.check_health()?;
                progress(sim);
            }
            if let (Some(every), Some(header)) = (opts.checkpoint_every, &header)
                && sim.time() >= next_at - 0.5 * dt
            {
                while next_at < sim.time() + 0.5 * dt {
                    next_at += every;
                }
                let ck = Checkpoint {
                    config: text.clone(),
                    outputs: opts.outputs(),
                    sim: sim.save(),
                    states: states.clone(),
                    schedule: schedule.clone(),
                    next_at,
                    every,
                    wall_seconds: wall_before + start.elapsed().as_secs_f64(),
                };
                checkpoint::write(dir, header, &ck).map_err(|source| RunError::Io {
                    path: dir.join(checkpoint::FILE),
                    source,
                })?;
            }
        }
        Ok(())
    })?;
    sim.check_health()?;
    let wall = wall_before + start.elapsed().as_secs_f64();
    // The checkpoint goes only once the files are written: a run killed
    // while writing them goes on from it (and writes them again).
    let found = RunResult::of(&sim, opts, states.len(), wall);
    write_run(dir, &sim, &found, opts, &states).map_err(io)?;
    checkpoint::remove(dir, true).map_err(io)?;
    Ok(found.summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A folder made by another process during the run is kept (the run is
    /// refused, exit status 2); `--force` swaps it for the new one.
    #[test]
    fn the_final_rename_never_replaces_without_force() {
        let dir = tempfile::tempdir().unwrap();
        let (tmp, out) = (dir.path().join(".o.tmp-1"), dir.path().join("o"));
        let folder = |p: &Path, text: &str| {
            std::fs::create_dir(p).unwrap();
            std::fs::write(p.join("config.toml"), text).unwrap();
        };
        folder(&tmp, "mine");
        folder(&out, "theirs");
        let err = put_in_place(&tmp, &out, false).unwrap_err();
        assert!(matches!(err, RunError::Usage(_)), "{err}");
        assert_eq!(
            std::fs::read_to_string(out.join("config.toml")).unwrap(),
            "theirs"
        );
        put_in_place(&tmp, &out, true).unwrap();
        assert_eq!(
            std::fs::read_to_string(out.join("config.toml")).unwrap(),
            "mine"
        );
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "only o remains: {left:?}");
    }
}
