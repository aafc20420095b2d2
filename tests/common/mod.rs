//! Helpers shared by the command-line tests: the binary, run from the repository root, and its
//! output as text. Each test file uses a subset, hence the allowance.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Output;

use assert_cmd::Command;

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
