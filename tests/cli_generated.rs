//! What is generated from the argument definitions: shell completions, the manual page, and
//! `--version` with the commit it was built from (`build.rs`).
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

mod common;

use common::{run, stderr, stdout};

const SUBCOMMANDS: [&str; 9] = [
    "check",
    "fk",
    "dynamics",
    "solve",
    "sweep",
    "bench",
    "init",
    "completions",
    "man",
];

#[test]
fn completions_name_every_subcommand_for_each_shell() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = run(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        for sub in SUBCOMMANDS {
            assert!(script.contains(sub), "{shell}: no {sub}");
        }
        assert!(script.contains("nodes-per-segment"), "{shell}");
    }
    // bash can load it.
    let script = stdout(&run(&["completions", "bash"]));
    let o = std::process::Command::new("bash")
        .arg("-c")
        .arg(format!("{script}\ncomplete -p trajopt"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("trajopt"), "{}", stdout(&o));
}

#[test]
fn an_unknown_shell_is_refused_with_the_known_ones() {
    let o = run(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bash"), "{}", stderr(&o));
}

#[test]
fn the_man_page_is_roff_with_a_section_per_subcommand() {
    let o = run(&["man"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let page = stdout(&o);
    assert!(page.starts_with(".ie"), "{}", &page[..80.min(page.len())]);
    assert!(page.contains(".TH trajopt 1"), "no title");
    for sub in SUBCOMMANDS {
        assert!(
            page.contains(&format!(".TH trajopt-{sub} 1")),
            "no page for {sub}"
        );
    }
    assert!(page.contains("\\-\\-ros2"), "the options of solve");
}

#[test]
fn version_names_the_commit_it_was_built_from() {
    let o = run(&["--version"]);
    assert_eq!(o.status.code(), Some(0));
    let line = stdout(&o);
    let version = format!("trajopt {} (", env!("CARGO_PKG_VERSION"));
    assert!(line.starts_with(&version), "{line}");
    // A hash and a date from git, or the fallback of a tree without git.
    let inside = line
        .trim_end()
        .trim_start_matches(&version)
        .trim_end_matches(')');
    let from_git = inside.split_once(' ').is_some_and(|(hash, date)| {
        hash.len() >= 7 && hash.chars().all(|c| c.is_ascii_hexdigit()) && date.len() == 10
    });
    assert!(from_git || inside == "unknown commit", "{line}");
    // Subcommands say the same.
    assert_eq!(
        stdout(&run(&["solve", "--version"])).replace("trajopt-solve", "trajopt"),
        line
    );
}
