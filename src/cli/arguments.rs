//! Command-line argument errors in trajopt's own format. clap finds them (unknown or missing
//! arguments, values it cannot parse, commands that do not exist); this file renders them as every
//! other bad input is rendered: `error: <what>`, naming the argument (`--flag` or `<POSITIONAL>`),
//! then `hint: <fix>` — clap's suggestion ("a similar argument exists: '--runs'"), the valid values
//! where there is a list, and the subcommand's usage with `trajopt <cmd> --help`. Exit code 2.
//! `--help` and `--version` are not errors: clap prints them on stdout, exit code 0.
//!
//! It also holds the value parsers of counts (`--runs`, `--jobs`, …): they take `-1` as a value
//! (so it is not mistaken for a flag) and say "--runs takes a whole number ≥ 1, got -1".

use std::ffi::OsString;
use std::fmt;

use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{CommandFactory, Parser};

use super::{Cli, CliError};

/// Parses the process's arguments. Help and version are printed here (stdout, exit 0); every
/// other clap error comes back as a [`CliError::Argument`] with a hint.
pub fn parse() -> Result<Cli, CliError> {
    parse_from(std::env::args_os())
}

/// [`parse`] on given arguments (the first is the program name).
pub fn parse_from(args: impl IntoIterator<Item = OsString>) -> Result<Cli, CliError> {
    let args: Vec<OsString> = args.into_iter().collect();
    match Cli::try_parse_from(&args) {
        Ok(cli) => Ok(cli),
        // Help and version: stdout, exit code 0 (clap ignores a closed stdout here).
        Err(err) if !err.use_stderr() => err.exit(),
        Err(err) => Err(render(&err, subcommand(&args).as_deref())),
    }
}

/// A count that is not a whole number ≥ `min` (the value parsers' error, read back in [`render`]).
#[derive(Debug)]
pub struct CountError {
    min: u64,
    got: String,
}

impl fmt::Display for CountError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let got = &self.got;
        write!(f, "takes a whole number ≥ {}, got '{got}'", self.min)?;
        let digits = !got.is_empty() && got.bytes().all(|b| b.is_ascii_digit());
        if digits && got.parse::<u64>().is_err() {
            write!(f, " (more than {})", u64::MAX)?;
        } else if !digits
            && got
                .parse::<f64>()
                .is_ok_and(|x| x.fract() == 0.0 && x >= 1.0)
        {
            write!(f, " (write it out in digits)")?;
        }
        Ok(())
    }
}

impl std::error::Error for CountError {}

/// A whole number ≥ `MIN` (e.g. `--runs`, `--jobs`), as a clap value parser.
pub fn count<const MIN: u64>(text: &str) -> Result<usize, CountError> {
    whole::<MIN>(text).and_then(|n| {
        usize::try_from(n).map_err(|_| CountError {
            min: MIN,
            got: text.to_string(),
        })
    })
}

/// A whole number ≥ `MIN` of 64 bits (e.g. `--seed`), as a clap value parser.
pub fn whole<const MIN: u64>(text: &str) -> Result<u64, CountError> {
    let error = || CountError {
        min: MIN,
        got: text.to_string(),
    };
    // `+3` and ` 3` are refused as `u64::from_str` would take the first.
    if !text.bytes().all(|b| b.is_ascii_digit()) {
        return Err(error());
    }
    text.parse::<u64>()
        .ok()
        .filter(|&n| n >= MIN)
        .ok_or_else(error)
}

/// The subcommand named in `args` (its first word after the program name that is one).
fn subcommand(args: &[OsString]) -> Option<String> {
    let cmd = Cli::command();
    let first = args
        .iter()
        .skip(1)
        .find(|a| !a.to_string_lossy().starts_with('-'))?;
    let first = first.to_str()?;
    cmd.find_subcommand(first).map(|c| c.get_name().to_string())
}

/// The usage line of `trajopt <sub>` (or of `trajopt`), and where the full help is. `shown` is
/// clap's usage of the error when it has one (it names the arguments that were given).
fn usage(sub: Option<&str>, shown: &str) -> String {
    let mut cmd = Cli::command();
    cmd.build();
    let (usage, help) = match sub.and_then(|s| cmd.find_subcommand_mut(s)) {
        Some(s) => (s.render_usage(), format!("trajopt {} --help", s.get_name())),
        None => (cmd.render_usage(), "trajopt --help".to_string()),
    };
    let usage = if shown.is_empty() {
        usage.to_string()
    } else {
        shown.to_string()
    };
    let usage = usage.trim().trim_start_matches("Usage: ");
    format!("usage: {usage} (`{help}` lists every argument)")
}

/// The default value of option `flag` of `trajopt <sub>`, if it has one.
fn default_of(sub: Option<&str>, flag: &str) -> Option<String> {
    let long = flag.strip_prefix("--")?;
    let cmd = Cli::command();
    let arg = cmd
        .find_subcommand(sub?)?
        .get_arguments()
        .find(|a| a.get_long() == Some(long))?;
    let values: Vec<String> = arg
        .get_default_values()
        .iter()
        .map(|v| v.to_string_lossy().into_owned())
        .collect();
    (!values.is_empty()).then(|| values.join(","))
}

/// A context value as plain text (styled strings lose their styles).
fn text(value: &ContextValue) -> Vec<String> {
    match value {
        ContextValue::String(s) => vec![s.clone()],
        ContextValue::Strings(v) => v.clone(),
        ContextValue::StyledStr(s) => vec![s.to_string()],
        ContextValue::StyledStrs(v) => v.iter().map(ToString::to_string).collect(),
        ContextValue::Number(n) => vec![n.to_string()],
        _ => Vec::new(),
    }
}

/// The argument's name as the user types it: `--runs` of `--runs <RUNS>`, `<PROBLEM>` as it is,
/// `--q or --q-file` of the group `<--q <Q>|--q-file <Q_FILE>>`.
fn name(shown: &str) -> String {
    if let Some(group) = shown.strip_prefix("<-").and_then(|g| g.strip_suffix('>')) {
        let group = format!("-{group}");
        return group.split('|').map(name).collect::<Vec<_>>().join(" or ");
    }
    match shown.split_once(' ') {
        Some((flag, _)) if shown.starts_with('-') => flag.to_string(),
        _ => shown.to_string(),
    }
}

/// clap's error as `error: <what>` and `hint: <fix>`.
fn render(err: &clap::Error, sub: Option<&str>) -> CliError {
    let get = |kind| err.get(kind).map(text).unwrap_or_default();
    let first = |kind| get(kind).into_iter().next().unwrap_or_default();
    let arg = first(ContextKind::InvalidArg);
    let flag = name(&arg);
    let value = first(ContextKind::InvalidValue);
    let command = sub.map_or("trajopt".to_string(), |s| format!("trajopt {s}"));
    let mut hints: Vec<String> = Vec::new();
    for suggested in get(ContextKind::SuggestedArg) {
        hints.push(format!("a similar argument exists: '{suggested}'"));
    }
    for suggested in get(ContextKind::SuggestedSubcommand) {
        hints.push(format!("a similar command exists: '{suggested}'"));
    }
    for suggested in get(ContextKind::SuggestedValue) {
        hints.push(format!("a similar value exists: '{suggested}'"));
    }
    if let Some(default) = default_of(sub, &flag) {
        hints.push(format!("e.g. {flag} {default} (its default)"));
    }
    let valid = get(ContextKind::ValidValue);
    if !valid.is_empty() {
        hints.push(format!("{flag} takes one of: {}", valid.join(", ")));
    }
    let message = match err.kind() {
        ErrorKind::UnknownArgument => {
            // clap's tips ("to pass '-1' as a value, use '-- -1'") become hints too.
            hints.extend(get(ContextKind::Suggested));
            format!("{command} has no argument '{arg}'")
        }
        ErrorKind::InvalidSubcommand => {
            let unknown = first(ContextKind::InvalidSubcommand);
            if unknown.ends_with(".toml") {
                hints.push(format!("to solve a problem file: trajopt solve {unknown}"));
            }
            let commands: Vec<String> = Cli::command()
                .get_subcommands()
                .map(|c| c.get_name().to_string())
                .collect();
            hints.push(format!("the commands are {}", commands.join(", ")));
            format!("'{unknown}' is not a trajopt command")
        }
        ErrorKind::MissingSubcommand | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            "no command given".to_string()
        }
        ErrorKind::InvalidValue if value.is_empty() => format!("{flag} needs a value"),
        ErrorKind::InvalidValue => format!("{flag} does not take '{value}'"),
        ErrorKind::ValueValidation => match std::error::Error::source(err)
            .and_then(|e| e.downcast_ref::<CountError>())
        {
            Some(count) => format!("{flag} {count}"),
            None => {
                let why = std::error::Error::source(err).map_or(String::new(), |e| e.to_string());
                format!("{flag} does not take '{value}': {why}")
            }
        },
        ErrorKind::MissingRequiredArgument => {
            let missing: Vec<String> = get(ContextKind::InvalidArg)
                .iter()
                .map(|a| name(a))
                .collect();
            format!("{command} needs {}", missing.join(" and "))
        }
        ErrorKind::ArgumentConflict => {
            let others: Vec<String> = get(ContextKind::PriorArg).iter().map(|a| name(a)).collect();
            if others == [flag.clone()] {
                hints.push(format!("give {flag} once"));
                format!("{flag} is given more than once")
            } else {
                hints.push("give only one of them".to_string());
                format!("{flag} cannot be used with {}", others.join(", "))
            }
        }
        ErrorKind::InvalidUtf8 => {
            hints.push("write file names and values in UTF-8".to_string());
            "an argument is not valid UTF-8".to_string()
        }
        _ => clap_message(err),
    };
    hints.push(usage(sub, &first(ContextKind::Usage)));
    CliError::Argument {
        message,
        hint: Some(hints.join("\n  ")),
    }
}

/// clap's own one-line message, for the kinds not worded above (e.g. too many values).
fn clap_message(err: &clap::Error) -> String {
    let rendered = err.render().to_string();
    let line = rendered.lines().next().unwrap_or_default();
    line.trim_start_matches("error: ").to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(args: &[&str]) -> String {
        let args = std::iter::once("trajopt").chain(args.iter().copied());
        match parse_from(args.map(OsString::from)) {
            Ok(_) => "parsed".to_string(),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn counts_refuse_signs_fractions_and_overflow() {
        assert_eq!(count::<1>("3").unwrap(), 3);
        let zero = count::<1>("0").unwrap_err().to_string();
        assert_eq!(zero, "takes a whole number ≥ 1, got '0'");
        assert!(count::<1>("-1").is_err());
        assert!(count::<1>("+3").is_err());
        assert!(count::<0>("").is_err());
        let huge = count::<1>("18446744073709551616").unwrap_err().to_string();
        assert!(huge.contains("more than 18446744073709551615"), "{huge}");
        let float = count::<1>("1e9").unwrap_err().to_string();
        assert!(float.contains("write it out"), "{float}");
        assert_eq!(whole::<0>("0").unwrap(), 0);
    }

    #[test]
    fn a_negative_count_is_named_not_taken_for_a_flag() {
        let m = message(&["bench", "p.toml", "--runs", "-1"]);
        assert!(
            m.starts_with("--runs takes a whole number ≥ 1, got '-1'"),
            "{m}"
        );
        assert!(m.contains("hint: e.g. --runs 10 (its default)"), "{m}");
        assert!(m.contains("usage: trajopt bench"), "{m}");
    }

    #[test]
    fn every_kind_has_a_hint_and_names_the_argument() {
        for (args, named) in [
            (&["bench", "p.toml", "--rnus", "3"][..], "--rnus"),
            (&["bench", "p.toml", "--runs"][..], "--runs"),
            (&["solve"][..], "<PROBLEMS>"),
            (&["slove", "p.toml"][..], "slove"),
            (&["solve", "p.toml", "--meshes", "all"][..], "--meshes"),
            (&["completions", "tcsh"][..], "<SHELL>"),
            (&[][..], "command"),
        ] {
            let m = message(args);
            assert!(m.contains(named), "{args:?}: {m}");
            assert!(m.contains("\n  hint: "), "{args:?}: {m}");
        }
    }
}
