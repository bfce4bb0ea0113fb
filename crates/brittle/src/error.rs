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
    /// Writing the outputs failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}
