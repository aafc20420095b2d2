//! `trajopt man`: the manual page (roff), generated from the argument definitions, on stdout
//! (e.g. `trajopt man > ~/.local/share/man/man1/trajopt.1`, then `man trajopt`): the command
//! and each subcommand's options.

use clap::CommandFactory;

use super::print::print;
use super::{Cli, CliError, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<Outcome, CliError> {
    let command = Cli::command();
    let mut page = Vec::new();
    clap_mangen::Man::new(command.clone())
        .render(&mut page)
        .map_err(CliError::Stdout)?;
    // One section per subcommand after the main page, as `git help` splits them into pages.
    for sub in command.get_subcommands().filter(|s| !s.is_hide_set()) {
        clap_mangen::Man::new(sub.clone())
            .title(format!("trajopt-{}", sub.get_name()))
            .render(&mut page)
            .map_err(CliError::Stdout)?;
    }
    print(&String::from_utf8_lossy(&page))?;
    Ok(Outcome::Success)
}
