//! Helpers shared by the command-line tests: the binary, run from the repository root, and its
//! output as text; the reference problem and edits of it; the bad-input snapshots. Each test file
//! uses a subset, hence the allowance.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

pub mod bad_input;

use std::path::{Path, PathBuf};
use std::process::Output;

use assert_cmd::Command;

/// The reference problem, relative to the repository root.
pub const REFERENCE: &str = "problems/fr3v2_pick_place.toml";

/// A path inside the repository.
pub fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The `trajopt` binary, run from the repository root so that relative paths start there.
pub fn trajopt() -> Command {
    let mut cmd = Command::cargo_bin("trajopt").expect("the trajopt binary is built");
    cmd.current_dir(repo(""));
    cmd
}

/// `trajopt ARGS…`, run to the end.
pub fn run(args: &[&str]) -> Output {
    trajopt().args(args).output().expect("trajopt runs")
}

pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The text of the reference problem file.
pub fn reference_text() -> String {
    std::fs::read_to_string(repo(REFERENCE)).expect("the reference problem")
}

/// `text` with the `nth` (0-based) occurrence of `from` replaced by `to`.
pub fn edit(text: &str, nth: usize, from: &str, to: &str) -> String {
    let (i, _) = text
        .match_indices(from)
        .nth(nth)
        .unwrap_or_else(|| panic!("occurrence {nth} of {from:?} to edit"));
    format!("{}{}{}", &text[..i], to, &text[i + from.len()..])
}

/// The reference problem with the `nth` (0-based) occurrence of `from` replaced by `to`.
pub fn edited_reference(nth: usize, from: &str, to: &str) -> String {
    edit(&reference_text(), nth, from, to)
}

/// 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> usize {
    let i = text.find(needle).expect("needle");
    text[..i].matches('\n').count() + 1
}
