//! `trajopt bench --tasks N --seed S BASE`: random certified tasks, solved by a `trajopt solve`
//! process each, on the small three-joint base of tests/problems/bench_small.toml.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

mod common;

use common::{run, stderr, stdout};
use serde_json::Value;

const SMALL: &str = "tests/problems/bench_small.toml";

#[test]
fn three_tasks_are_generated_solved_and_reported_as_json_lines() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("bench");
    let d = dir.to_str().unwrap();
    let o = run(&[
        "bench", "--tasks", "3", "--seed", "7", SMALL, "-o", d, "--json", "-q",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let lines: Vec<Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect();
    assert_eq!(lines.len(), 4, "{}", stdout(&o));
    for (i, line) in lines[..3].iter().enumerate() {
        assert_eq!(line["task"], format!("task-{i:03}"));
        assert!(line["certified"].is_boolean());
        assert!(matches!(line["exit_code"].as_i64(), Some(0 | 1)), "{line}");
        assert!(line["status"].is_string() && line["wall_ms"].as_f64().is_some());
        assert!(line["iterations"].as_u64().is_some() && line["final_time"].as_f64().is_some());
        assert!(dir.join(format!("task-{i:03}.toml")).is_file());
        assert!(dir.join(format!("task-{i:03}.cert.json")).is_file());
        assert!(dir.join(format!("runs/task-{i:03}/summary.json")).is_file());
    }
    let s = &lines[3]["summary"];
    assert_eq!(s["tasks"], 3);
    assert_eq!(s["seed"], 7);
    let exit0 = lines[..3].iter().filter(|l| l["exit_code"] == 0).count();
    assert_eq!(s["success_all"]["exit_0"], exit0);
    let statuses: u64 = s["statuses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["tasks"].as_u64().unwrap())
        .sum();
    assert_eq!(statuses, 3);
    for key in ["median", "p90", "max"] {
        assert!(s["wall_ms"][key].as_f64().is_some() && s["iterations"][key].as_f64().is_some());
    }
    // results.jsonl keeps what was printed.
    assert_eq!(
        std::fs::read_to_string(dir.join("results.jsonl")).unwrap(),
        stdout(&o)
    );
}

#[test]
fn the_same_seed_writes_the_same_files_and_a_task_file_solves_on_its_own() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for dir in [&a, &b] {
        let o = run(&[
            "bench",
            "--tasks",
            "2",
            "--seed",
            "3",
            SMALL,
            "-o",
            dir.to_str().unwrap(),
            "--generate-only",
            "-q",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    for name in [
        "task-000.toml",
        "task-000.cert.json",
        "task-001.toml",
        "task-001.cert.json",
    ] {
        let (x, y) = (
            std::fs::read(a.join(name)).unwrap(),
            std::fs::read(b.join(name)).unwrap(),
        );
        assert!(x == y, "{name} differs");
    }
    // Another seed, other tasks.
    let c = tmp.path().join("c");
    run(&[
        "bench",
        "--tasks",
        "1",
        "--seed",
        "4",
        SMALL,
        "-o",
        c.to_str().unwrap(),
        "--generate-only",
        "-q",
    ]);
    assert_ne!(
        std::fs::read(a.join("task-000.toml")).unwrap(),
        std::fs::read(c.join("task-000.toml")).unwrap()
    );
    // The file is a standalone problem: it solves from anywhere (the robot path is relative to it).
    let out = tmp.path().join("solo");
    let task = a.join("task-000.toml");
    let o = common::trajopt()
        .current_dir(tmp.path())
        .args([
            "solve",
            task.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--quiet",
            "--no-mcap",
            "--no-plots",
        ])
        .output()
        .unwrap();
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    assert!(out.join("summary.json").is_file());
}

#[test]
fn bad_task_counts_and_stray_task_options_are_rejected() {
    let o = run(&["bench", "--tasks", "0", SMALL]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--tasks takes a whole number ≥ 1, got '0'"),
        "{}",
        stderr(&o)
    );
    let o = run(&["bench", "--seed", "3", SMALL]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--tasks"), "{}", stderr(&o));
    let o = run(&["bench", "--tasks", "2", "tests/problems/no_such_base.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no_such_base.toml"), "{}", stderr(&o));
}
