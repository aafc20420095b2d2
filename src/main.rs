//! The `trajopt` command: parse the arguments, run one subcommand, map its outcome to an exit
//! code (0 success, 1 solved but not verified, 2 bad input). The library does the work.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(outcome) => ExitCode::from(outcome.exit_code()),
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(2)
        }
    }
}
