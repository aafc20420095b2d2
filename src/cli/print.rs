//! The command's two streams. Results go to stdout through [`print`] and [`print_line`], whose
//! errors end the command: when the reader has gone (`| head`), `main` ends quietly with exit
//! code 0, as ripgrep does. Messages go to stderr through [`note`], which cannot fail the command.
//! (`println!` and `eprintln!` panic on a closed pipe; clippy denies them here too.)

use std::fmt::Display;
use std::io::Write as _;

use super::CliError;

/// Writes `text` to stdout as it is.
pub fn print(text: &str) -> Result<(), CliError> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(CliError::Stdout)
}

/// Writes `text` and a newline to stdout.
pub fn print_line(text: impl Display) -> Result<(), CliError> {
    print(&format!("{text}\n"))
}

/// Writes `text` and a newline to stderr; a stderr that cannot be written loses it.
pub fn note(text: impl Display) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}
