//! The `trajopt` command: parse the arguments, run one subcommand, map its outcome to an exit
//! code (0 success, 1 solved but not verified, 2 bad input). The library does the work.

mod cli;

use std::io::ErrorKind;
use std::process::ExitCode;

fn main() -> ExitCode {
    cli::signals::install();
    match cli::parse().and_then(cli::run) {
        Ok(outcome) => ExitCode::from(outcome.exit_code()),
        // The reader of stdout has gone (`trajopt … | head`): it has what it wanted.
        Err(cli::CliError::Stdout(e)) if e.kind() == ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(err) => {
            cli::note(format_args!("error: {err}"));
            ExitCode::from(2)
        }
    }
}
