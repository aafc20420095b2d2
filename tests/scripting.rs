//! Scripting: `--set` overrides, several problems in one `solve` (in parallel with `-j`), JSON
//! Lines, and `trajopt sweep` (bad overrides: `tests/bad_inputs.rs`).
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::path::Path;

mod common;

use common::{REFERENCE, run};
use serde_json::Value;

const ON_PATH: &str = "tests/problems/fr3v2_obstacle_on_path.toml";

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn summary(dir: &Path) -> Value {
    let raw = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&raw).expect("JSON")
}

/// The bytes of a run's files that do not depend on the wall clock.
fn deterministic_files(dir: &Path) -> Vec<Vec<u8>> {
    let mut s = summary(dir);
    s.as_object_mut().map(|o| o.remove("timings_ms"));
    vec![
        std::fs::read(dir.join("trajectory.csv")).expect("trajectory.csv"),
        std::fs::read(dir.join("nodes.csv")).expect("nodes.csv"),
        s.to_string().into_bytes(),
    ]
}

#[test]
fn set_overrides_a_nested_value_and_is_type_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let o = run(&[
        "solve",
        REFERENCE,
        "-q",
        "-o",
        out.to_str().unwrap(),
        "--set",
        "obstacles.0.radius=0.06",
        "--set",
        "waypoints[5].tolerance=0.02",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let s = summary(&out);
    assert_eq!(s["waypoints"][5]["tolerance"], 0.02);
    // The summary says how the run differs from the file, and which file it was.
    assert_eq!(
        s["overrides"],
        serde_json::json!(["obstacles.0.radius=0.06", "waypoints[5].tolerance=0.02"])
    );
    let hash = s["problem_file_fnv1a64"].as_str().expect("a hash");
    assert!(
        hash.len() == 16 && hash.chars().all(|c| c.is_ascii_hexdigit()),
        "{hash}"
    );
    // The obstacle grew: clearance is measured against the new radius and still holds.
    assert_eq!(s["checks"]["obstacle:ball"]["passed"], true);
}

#[test]
fn parallel_batches_give_the_same_bytes_as_sequential_ones_in_input_order() {
    let tmp = tempfile::tempdir().unwrap();
    let (seq, par) = (tmp.path().join("seq"), tmp.path().join("par"));
    let lines = |dir: &Path, jobs: &str| {
        let o = run(&[
            "solve",
            REFERENCE,
            ON_PATH,
            "-q",
            "--json",
            "-j",
            jobs,
            "-o",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        text(&o.stdout)
            .lines()
            .map(|l| serde_json::from_str::<Value>(l).expect("a JSON line"))
            .collect::<Vec<_>>()
    };
    let (a, b) = (lines(&seq, "1"), lines(&par, "2"));
    assert_eq!(a.len(), 2);
    assert_eq!(a[0]["problem"], "fr3v2_pick_place");
    assert_eq!(b[1]["problem"], "fr3v2_obstacle_on_path");
    for stem in ["fr3v2_pick_place", "fr3v2_obstacle_on_path"] {
        assert_eq!(
            deterministic_files(&seq.join(stem)),
            deterministic_files(&par.join(stem)),
            "{stem}"
        );
    }
}

#[test]
fn a_bad_problem_in_a_batch_is_reported_and_the_others_still_run() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "name = 3\n").unwrap();
    let out = tmp.path().join("out");
    let o = run(&[
        "solve",
        ON_PATH,
        bad.to_str().unwrap(),
        "-q",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let lines: Vec<Value> = text(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["converged"], true);
    assert_eq!(lines[1]["status"], "bad_input");
    assert!(text(&o.stderr).contains("bad.toml"));
    assert!(out.join("fr3v2_obstacle_on_path/summary.json").is_file());
    assert!(!out.join("bad").exists());
}

#[test]
fn sweep_runs_the_grid_product_into_numbered_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let o = run(&[
        "sweep",
        ON_PATH,
        "--grid",
        "obstacles.0.radius=0.045,0.055",
        "-j",
        "2",
        "-q",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let lines: Vec<Value> = text(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    for (i, line) in lines.iter().enumerate() {
        assert_eq!(line["verified"], true, "run {i}");
        assert!(out.join(format!("run-{i:03}/trajectory.csv")).is_file());
    }
}

/// `trajopt … | head`: when the reader of stdout has gone, the command ends quietly with exit code
/// 0, as ripgrep does (it used to panic with exit code 101).
#[test]
fn a_closed_stdout_ends_quietly_with_exit_code_0() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let commands: [&[&str]; 4] = [
        &["check", "robots/fr3v2.xml", "--json"],
        &["check", "robots/fr3v2.xml"],
        &["fk", "robots/fr3v2.xml", "--q", "0,0,0,0,0,0,0"],
        &[
            "solve",
            ON_PATH,
            "-q",
            "--json",
            "-o",
            out.to_str().unwrap(),
        ],
    ];
    for args in commands {
        // A pipe whose reader is closed before trajopt writes: its first write fails (EPIPE).
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = std::process::Command::new(assert_cmd::cargo::cargo_bin("trajopt"))
            .current_dir(common::repo(""))
            .args(args)
            .stdout(writer)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
        assert_eq!(text(&o.stderr), "", "{args:?}");
    }
}
