//! The error of the `brittle` crate's commands: what a run, a sweep, an
//! analysis or a comparison returns when it cannot finish, one variant per
//! kind, each with the exit status `main` gives it (a user's mistake 2, a
//! numerical blow-up 3).

use crate::config::ConfigError;
use crate::sim::BlowUp;
use std::path::PathBuf;

/// Why a run did not produce its folder.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A user's mistake: bad configuration value or output path (exit status 2).
    #[error("{0}")]
    Usage(#[from] ConfigError),
    /// The simulation blew up.
    #[error(transparent)]
    BlowUp(#[from] BlowUp),
    /// Another process is writing the same run folder (its lock is held).
    #[error(
        "invalid `--out` = {0}: another process is writing it now (its lock file is held); \
         wait for it, or choose another folder"
    )]
    Busy(PathBuf),
    /// A file of a folder given to the command does not parse (a damaged
    /// or foreign run folder; exit status 2, as for a bad configuration file).
    #[error("invalid file {path}{}: {why}", line.map_or(String::new(), |l| format!(", line {l}")))]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Its line, when known (1-based).
        line: Option<u64>,
        /// What is wrong.
        why: String,
    },
    /// Reading a file failed (not a parse error: the file system's).
    #[error("reading {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// Writing the outputs failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// Standard output's reader went away (`brittle analyze DIR | head -1`)
    /// after the outputs were complete: a quiet end, exit status 0.
    #[error("standard output was closed")]
    StdoutClosed,
    /// A user's mistake that is not one key's value: flags that exclude
    /// each other, a configuration or plan file that does not parse, a flag
    /// that does not apply (exit status 2). The words name the flag or file.
    #[error("{0}")]
    Input(String),
    /// Runs of a sweep failed; each was reported as it failed, and the sweep
    /// went on with the others (exit status 3 when every one was a numerical
    /// blow-up, recorded in runs.csv; 1 otherwise).
    #[error("{failed} run(s) failed{}", if *blow_ups { ", every one a numerical blow-up" } else { "" })]
    RunsFailed {
        /// How many.
        failed: usize,
        /// Whether every one was a blow-up.
        blow_ups: bool,
    },
}

impl RunError {
    /// The exit status of the command that returns it: 2 for a user's
    /// mistake (a bad value, a busy or damaged folder), 3 for a numerical
    /// blow-up, 1 for a failure to write and for failed runs that were not
    /// all blow-ups.
    pub fn exit_status(&self) -> u8 {
        match self {
            RunError::Usage(_)
            | RunError::Busy(_)
            | RunError::Corrupt { .. }
            | RunError::Input(_) => 2,
            RunError::BlowUp(_) => 3,
            RunError::RunsFailed { blow_ups, .. } => {
                if *blow_ups {
                    3
                } else {
                    1
                }
            }
            RunError::Io { .. } | RunError::Read { .. } => 1,
            RunError::StdoutClosed => 0,
        }
    }
}
