//! The `brittle` command line. User mistakes exit with status 2 and a message
//! naming the key or flag, the value and what is allowed. The commands are in
//! `cli/`; this file parses, dispatches and maps an error to the exit status.

/// `println!` for the summaries printed once the work is written, inside a
/// function that returns `Result<_, RunError>`: a failed write returns its
/// error ([`cli::stdout_error`]: a closed stdout ends quietly with status 0).
macro_rules! say {
    ($($arg:tt)*) => {
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            return Err($crate::cli::stdout_error(e));
        }
    };
}

/// `eprintln!` that cannot panic: a message to a closed stderr
/// (`brittle run 2>&-`) is dropped, and the exit status still tells.
macro_rules! complain {
    ($($arg:tt)*) => {
        let _ = writeln!(std::io::stderr(), $($arg)*);
    };
}

mod cli;

use brittle::run::RunError;
use clap::Parser;
use cli::args::{Cli, Command};
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => cli::run::cmd_run(args),
        Command::Render(args) => cli::analyze::cmd_render(args),
        Command::Sweep(args) => cli::sweep::cmd_sweep(args),
        Command::Analyze(args) => cli::analyze::cmd_analyze(args),
        Command::Compare(args) => cli::analyze::cmd_compare(args),
        Command::Material(args) => cli::material::cmd_material(args),
    };
    match result {
        Ok(()) | Err(RunError::StdoutClosed) => ExitCode::SUCCESS,
        Err(e) => {
            complain!("error: {e}");
            ExitCode::from(e.exit_status())
        }
    }
}
