//! `trajopt completions SHELL`: the shell completion script, generated from the argument
//! definitions, on stdout (e.g. `trajopt completions bash > ~/.local/share/bash-completion/completions/trajopt`).

use clap::CommandFactory;

use super::print::print;
use super::{Cli, CliError, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// bash, elvish, fish, powershell or zsh.
    shell: clap_complete::Shell,
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut Cli::command(), "trajopt", &mut script);
    print(&String::from_utf8_lossy(&script))?;
    Ok(Outcome::Success)
}
