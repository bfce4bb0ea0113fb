//! The command line, one module per job: the flags (`args`), a run's
//! configuration from them (`config`), and the commands (`run`, `analyze`
//! for compare/analyze/render, `sweep`). `main` parses, dispatches, and alone
//! maps an error to the exit status.

pub(crate) mod analyze;
pub(crate) mod args;
pub(crate) mod config;
pub(crate) mod material;
pub(crate) mod run;
pub(crate) mod sweep;

use brittle::run::RunError;

/// What a failed write to standard output means: its reader went away
/// (`brittle analyze DIR | head -1`), a quiet end with status 0 since the
/// outputs are complete; anything else, an error writing it.
pub(crate) fn stdout_error(e: std::io::Error) -> RunError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        RunError::StdoutClosed
    } else {
        RunError::Io {
            path: "standard output".into(),
            source: e,
        }
    }
}
