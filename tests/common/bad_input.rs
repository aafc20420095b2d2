//! Bad input, end to end: a [`BadInput`] runs `trajopt` on input it must refuse and compares what
//! the user sees — the command, the exit code, stdout, stderr, and the source line each
//! `file:line:col` of the message points at — with its snapshot `tests/snapshots/<name>.txt`.
//!
//! Every case also asserts exit code 2, no panic, and that nothing was written (the `-o` folder
//! of `solve` does not exist). After a deliberate change of a message, re-bless the snapshots
//! with `TRAJOPT_BLESS=1 cargo test --release --test bad_inputs` and review their diff.
//!
//! A case runs in a fresh directory holding `problems/case.toml` (for problem cases) and links
//! `robots` and `tests` to the repository's, so every path in a message is relative and the
//! snapshots are the same on every machine.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Output;

use assert_cmd::Command;

use super::repo;

/// The problem file of a problem case, relative to the case's directory.
pub const CASE_FILE: &str = "problems/case.toml";
/// The output folder `solve` is given, which must not appear.
const OUT: &str = "out";

/// One refused invocation of `trajopt`.
pub struct BadInput {
    dir: tempfile::TempDir,
    args: Vec<String>,
    /// Run from the repository root instead of the case's directory.
    in_repo: bool,
}

impl BadInput {
    /// `trajopt solve problems/case.toml -o out`, the case file holding `text`.
    pub fn problem(text: &str) -> Self {
        BadInput::command(&["solve", CASE_FILE, "-o", OUT]).file(CASE_FILE, text)
    }

    /// `trajopt ARGS…` in the case's directory.
    pub fn command(args: &[&str]) -> Self {
        let dir = tempfile::tempdir().expect("a temp dir");
        for link in ["robots", "tests"] {
            std::os::unix::fs::symlink(repo(link), dir.path().join(link)).expect("a link");
        }
        BadInput {
            dir,
            args: args.iter().map(|a| a.to_string()).collect(),
            in_repo: false,
        }
    }

    /// `trajopt ARGS…` run from the repository root (for files read in place outside it).
    pub fn in_repo(args: &[&str]) -> Self {
        BadInput {
            in_repo: true,
            ..BadInput::command(args)
        }
    }

    /// Writes `text` to `rel` in the case's directory.
    pub fn file(self, rel: &str, text: &str) -> Self {
        let path = self.dir.path().join(rel);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).expect("a folder");
        }
        std::fs::write(&path, text).expect("the file is written");
        self
    }

    /// Writes the bytes `bytes` (not necessarily UTF-8) to `rel` in the case's directory.
    #[allow(dead_code)] // used by some of the test binaries that include `common`
    pub fn file_bytes(self, rel: &str, bytes: &[u8]) -> Self {
        std::fs::write(self.dir.path().join(rel), bytes).expect("the file is written");
        self
    }

    /// Adds `--set KEY=VALUE`.
    pub fn set(mut self, key_value: &str) -> Self {
        self.args
            .extend(["--set".to_string(), key_value.to_string()]);
        self
    }

    /// Removes the `robots` link, so that `../robots/…` does not exist.
    pub fn without_robots(self) -> Self {
        std::fs::remove_file(self.dir.path().join("robots")).expect("the link is removed");
        self
    }

    /// Runs the case: its exit status and output.
    #[allow(dead_code)] // not every test binary that shares this module runs cases by hand
    pub fn run(&self) -> Output {
        Command::cargo_bin("trajopt")
            .expect("the trajopt binary is built")
            .current_dir(self.cwd())
            .args(&self.args)
            .output()
            .expect("trajopt runs")
    }

    fn cwd(&self) -> PathBuf {
        if self.in_repo {
            repo("")
        } else {
            self.dir.path().to_path_buf()
        }
    }

    /// Runs the case, asserts it was refused, and compares it with `tests/snapshots/<name>.txt`.
    pub fn check(self, name: &str) {
        let cwd = self.cwd();
        let output = self.run();
        let shown = self.snapshot(&cwd, &output);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{name}: not refused\n{shown}"
        );
        assert!(!shown.contains("panicked"), "{name}: panicked\n{shown}");
        let out = self.dir.path().join(OUT);
        assert!(!out.exists(), "{name}: wrote {}\n{shown}", out.display());
        compare(name, &shown);
    }

    /// What the user saw, with the source lines the messages point at.
    fn snapshot(&self, cwd: &Path, output: &Output) -> String {
        let clean = |bytes: &[u8]| {
            String::from_utf8_lossy(bytes)
                .replace(&self.dir.path().display().to_string(), "$TMP")
                .replace(&repo("").display().to_string(), "$REPO/")
        };
        let (stdout, stderr) = (clean(&output.stdout), clean(&output.stderr));
        let mut text = format!("$ trajopt {}\n", self.args.join(" "));
        if self.in_repo {
            text.push_str("(from the repository root)\n");
        }
        let code = output.status.code();
        let _ = writeln!(
            text,
            "exit: {}",
            code.map_or("none (a signal)".into(), |c| c.to_string())
        );
        if !stdout.is_empty() {
            let _ = write!(text, "--- stdout\n{stdout}");
        }
        let _ = write!(text, "--- stderr\n{stderr}");
        for (file, line, column) in positions(&stderr) {
            if let Some(excerpt) = excerpt(&cwd.join(&file), line, column) {
                let _ = write!(text, "--- at {file}:{line}\n{excerpt}");
            }
        }
        text
    }
}

/// Every `file:line:col:` (or `file:line:`) in `text` that names an existing file, in order.
fn positions(text: &str) -> Vec<(String, usize, Option<usize>)> {
    let mut found = Vec::new();
    for token in text.split_whitespace() {
        let Some(token) = token.strip_suffix(':') else {
            continue;
        };
        let parts: Vec<&str> = token.split(':').collect();
        let numbers: Vec<usize> = parts[1..].iter().filter_map(|p| p.parse().ok()).collect();
        if parts.len() < 2 || parts.len() > 3 || numbers.len() != parts.len() - 1 {
            continue;
        }
        let position = (parts[0].to_string(), numbers[0], numbers.get(1).copied());
        if !found.contains(&position) {
            found.push(position);
        }
    }
    found
}

/// Line `line` of `path` with a caret under column `column` (in characters).
fn excerpt(path: &Path, line: usize, column: Option<usize>) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    let source = text.lines().nth(line.checked_sub(1)?)?;
    let mut out = format!("{source}\n");
    if let Some(column) = column {
        let pad: String = source
            .chars()
            .take(column.saturating_sub(1))
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let _ = writeln!(out, "{pad}^");
    }
    Some(out)
}

/// Compares `actual` with the snapshot `name`, or writes it when blessing.
fn compare(name: &str, actual: &str) {
    let path: PathBuf = repo("tests/snapshots").join(format!("{name}.txt"));
    if std::env::var_os("TRAJOPT_BLESS").is_some() {
        std::fs::create_dir_all(repo("tests/snapshots")).expect("the snapshot folder");
        std::fs::write(&path, actual).expect("the snapshot is written");
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        expected == actual,
        "{name}: the output differs from {}\n(re-bless with TRAJOPT_BLESS=1 after reviewing)\n\
         --- expected\n{expected}--- actual\n{actual}",
        path.display()
    );
}
