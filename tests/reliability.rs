//! The defects of issue 13, each as a command-line regression test: panics, sizes that used to
//! exhaust the memory or run for minutes, numbers that turned into NaN or infinity, and the
//! messages that lacked a place or a hint. Refused inputs are [`BadInput`] snapshots
//! (`tests/snapshots/<case>.txt`, re-blessed with `TRAJOPT_BLESS=1`), like `tests/bad_inputs.rs`.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

mod common;

use std::time::{Duration, Instant};

use common::bad_input::BadInput;
use common::{edited_reference, reference_text, repo};

macro_rules! cases {
    ($($(#[$doc:meta])* $name:ident: $case:expr;)*) => {
        $(
            $(#[$doc])*
            #[test]
            fn $name() {
                $case.check(stringify!($name));
            }
        )*
    };
}

fn problem(nth: usize, from: &str, to: &str) -> BadInput {
    BadInput::problem(&edited_reference(nth, from, to))
}

fn set(key_value: &str) -> BadInput {
    BadInput::problem(&reference_text()).set(key_value)
}

/// The FR3 v2 model with the first `from` replaced by `to`, as `robots/case.xml` beside the
/// real meshes (the case's `robots` is a link, so the model goes next to it).
fn model(from: &str, to: &str) -> BadInput {
    let text = std::fs::read_to_string(repo("robots/fr3v2.xml")).unwrap();
    assert!(text.contains(from), "{from}");
    let text = text.replacen(from, to, 1);
    BadInput::command(&["check", "case.xml"]).file("case.xml", &text)
}

/// Reference problem, run from the repository root (refused before anything is written).
const REFERENCE: &str = "problems/fr3v2_pick_place.toml";

fn bench(args: &[&str]) -> BadInput {
    BadInput::in_repo(&[&["bench", REFERENCE], args].concat())
}

fn sweep(args: &[&str]) -> BadInput {
    BadInput::in_repo(&[&["sweep", REFERENCE, "-o", "out/never-written"], args].concat())
}

// ---- sizes: bounded before anything is allocated ----
cases! {
    nodes_per_segment_above_its_limit: set("grid.nodes_per_segment=100000");
    nodes_per_segment_at_i64_max: set("grid.nodes_per_segment=9223372036854775807");
    node_count_above_its_limit: set("grid.nodes=1000000001");
    sample_period_too_small: set("output.sample_period=1e-9");
    interior_samples_above_scan_points: set("scp.interior_samples=1000000000");
    scan_points_above_its_limit: set("scp.scan_points=100000");
    quadrature_points_zero_in_the_file: problem(0, "quadrature_points = 8", "quadrature_points = 0");
    bench_nodes_per_segment_zero: bench(&["--nodes-per-segment", "0"]);
    bench_nodes_per_segment_huge: bench(&["--nodes-per-segment", "1000000000"]);
    bench_runs_zero: bench(&["--runs", "0"]);
    sweep_duplicate_grid_key: sweep(&["--grid", "waypoints.1.tolerance=0.01", "--grid", "waypoints.1.tolerance=0.02"]);
    sweep_empty_grid_value: sweep(&["--grid", "waypoints.1.tolerance=0.01,,0.02"]);
}

// ---- numbers that cannot be represented: refused at input ----
cases! {
    tolerance_1e308: set("waypoints.0.tolerance=1e308");
    waypoint_at_1e308: set("waypoints.2.position=[1e308,0,0]");
    obstacle_at_1e308_in_the_file: problem(0, "center = [0.45, 0.0, 0.28]", "center = [1e308, 0.0, 0.28]");
    qd_max_1e308: set("limits.qd_max=1e308");
    time_max_tiny_is_printed_short: set("time.max=1e-300");
    model_body_at_1e308: model("<inertial pos=\"", "<inertial pos=\"1e308 0 0\" x=\"");
}

// ---- files: caps, encodings, XML safety, include chains ----
cases! {
    problem_file_is_dev_zero: BadInput::command(&["solve", "/dev/zero", "-o", "out"]);
    model_file_is_dev_urandom: BadInput::command(&["check", "/dev/urandom"]);
    problem_file_not_utf8: BadInput::command(&["solve", "p.toml", "-o", "out"]).file_bytes("p.toml", b"name = \"x\"\n# caf\xe9\n");
    model_with_a_dtd: BadInput::command(&["check", "m.xml"]).file("m.xml", "<?xml version=\"1.0\"?>\n<!DOCTYPE mujoco [<!ENTITY a \"aaaa\">]>\n<mujoco model=\"m\"><worldbody/></mujoco>\n");
    error_in_an_included_file_names_the_include: BadInput::command(&["check", "m.xml"])
        .file("m.xml", "<mujoco model=\"m\">\n  <include file=\"parts/arm.xml\"/>\n</mujoco>\n")
        .file("parts/arm.xml", "<mujoco>\n  <worldbody>\n    <body name=\"a\">\n      <joint name=\"j\" axis=\"0 0 0\"/>\n    </body>\n  </worldbody>\n</mujoco>\n");
    urdf_number_1e308: BadInput::command(&["check", "r.urdf"]).file("r.urdf", "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/><child link=\"b\"/>\n    <origin xyz=\"1e308 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n</robot>\n");
}

// ---- command-line arguments: every clap error as `error:` naming the argument, then `hint:` ----
cases! {
    args_negative_runs: bench(&["--runs", "-1"]);
    args_runs_not_a_number: bench(&["--runs", "abc"]);
    args_runs_in_exponent_form: bench(&["--runs", "1e9"]);
    args_runs_without_a_value: bench(&["--runs"]);
    args_nodes_per_segment_above_u64: bench(&["--nodes-per-segment", "18446744073709551616"]);
    args_nodes_per_segment_negative_in_a_list: bench(&["--nodes-per-segment", "2,-4"]);
    args_negative_jobs: BadInput::in_repo(&["solve", REFERENCE, "-o", "out/never-written", "-j", "-1"]);
    args_unknown_flag_with_a_suggestion: bench(&["--rnus", "3"]);
    args_unknown_command_with_a_suggestion: BadInput::command(&["slove", "p.toml"]);
    args_problem_file_without_a_command: BadInput::command(&["p.toml"]);
    args_no_command: BadInput::command(&[]);
    args_missing_positional: BadInput::command(&["solve"]);
    args_missing_one_of_a_group: BadInput::command(&["fk", "robots/fr3v2.xml"]);
    args_value_not_among_the_possible_values: BadInput::command(&["completions", "tcsh"]);
    args_value_refused_by_its_parser: BadInput::in_repo(&["solve", REFERENCE, "-o", "out/never-written", "--meshes", "all"]);
    args_option_that_needs_another: bench(&["--seed", "3"]);
    args_option_given_twice: BadInput::command(&["fk", "robots/fr3v2.xml", "--q", "0", "--q", "1"]);
}

/// `--help` and `--version` are not errors: stdout, exit code 0, nothing on stderr.
#[test]
fn help_and_version_go_to_stdout_with_exit_code_0() {
    for args in [
        &["--help"][..],
        &["--version"],
        &["bench", "--help"],
        &["help", "solve"],
        &["-V"],
    ] {
        let out = common::run(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(!common::stdout(&out).is_empty(), "{args:?}");
        assert!(
            common::stderr(&out).is_empty(),
            "{args:?}: {}",
            common::stderr(&out)
        );
    }
}

/// A small problem with an impossible size is refused at once: the bound is checked before any
/// node is allocated (measured: a few milliseconds; 5 s only guards against a hang).
#[test]
fn an_impossible_size_is_refused_at_once() {
    for set in [
        "grid.nodes_per_segment=1000000000",
        "scp.scan_points=1000000000",
        "output.sample_period=1e-12",
    ] {
        let clock = Instant::now();
        let dir = tempfile::tempdir().unwrap();
        let out = common::run(&[
            "solve",
            repo("problems/fr3v2_pick_place.toml").to_str().unwrap(),
            "--set",
            set,
            "-o",
            dir.path().join("out").to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{set}");
        assert!(clock.elapsed() < Duration::from_secs(5), "{set}");
        assert!(!dir.path().join("out").exists());
    }
}

/// `check` on a model whose keyframe name is longer than a format width (u16::MAX) prints the
/// table instead of panicking.
#[test]
fn check_prints_names_longer_than_a_format_width() {
    let text = std::fs::read_to_string(repo("robots/fr3v2.xml")).unwrap();
    let at = text.find("<key name=\"").unwrap() + "<key name=\"".len();
    let end = at + text[at..].find('"').unwrap();
    let long = "k".repeat(70_000);
    let text = format!("{}{long}{}", &text[..at], &text[end..]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.xml");
    std::fs::write(&path, text).unwrap();
    let out = common::run(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    assert!(common::stdout(&out).contains(&long));
}

/// Nested bodies: no stack overflow at 10,000 levels, and the time grows linearly (the old
/// reader took 11.5 s at 2,000). A chain of 10,000 one-joint bodies without geoms (so without the
/// quadratic capsule-pair table of `check`) is read in well under the
/// 20 s bound.
#[test]
fn deep_body_trees_are_read_without_recursion() {
    let depth = 10_000;
    let mut xml = String::from("<mujoco model=\"deep\"><worldbody>");
    for i in 0..depth {
        xml.push_str(&format!(
            "<body name=\"b{i}\" pos=\"0 0 0.01\"><joint name=\"j{i}\" axis=\"0 0 1\" range=\"-1 1\"/>"
        ));
    }
    xml.push_str(&"</body>".repeat(depth));
    xml.push_str("</worldbody></mujoco>");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("deep.xml");
    std::fs::write(&path, xml).unwrap();
    let clock = Instant::now();
    let out = common::run(&["check", path.to_str().unwrap()]);
    assert!(clock.elapsed() < Duration::from_secs(20));
    assert!(out.status.code().is_some(), "killed by a signal");
    assert!(!common::stderr(&out).contains("panicked"));
    assert!(!common::stderr(&out).contains("overflow"));
    // The tree's indentation stops at depth 32 (the depth is printed instead), so the report
    // grows linearly: it was 202 MB at this depth with one indent per level.
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        report.contains("[depth 9999] * b9998"),
        "deepest body not numbered"
    );
    assert!(report.len() < 8_000_000, "report of {} bytes", report.len());
}

/// A reader that goes away (`trajopt check … | head -1`) ends trajopt quietly, not with a panic.
#[test]
fn a_closed_stdout_is_not_a_panic() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("trajopt"))
        .args(["check", repo("robots/fr3v2.xml").to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.code().is_some_and(|c| c != 101),
        "{:?}",
        out.status
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

// ---- signals: a results folder is always one complete run ----

/// Every entry of `dir`, sorted, with `plots/`'s files.
fn run_listing(dir: &std::path::Path) -> Vec<String> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            for inner in std::fs::read_dir(&path).unwrap() {
                let inner = inner.unwrap().file_name().to_string_lossy().into_owned();
                names.push(format!("{name}/{inner}"));
            }
        } else {
            names.push(name);
        }
    }
    names.sort();
    names
}

/// SIGINT and SIGTERM at several moments of a run over an earlier run's folder: each time the
/// folder holds one complete run (the earlier one when the signal came first, else the new
/// one), the process exits 128 + signal or 0, and no temporary folder is left beside it.
#[test]
fn signals_leave_one_complete_run_and_no_temporaries() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let exe = env!("CARGO_BIN_EXE_trajopt");
    let reference = repo(REFERENCE);
    let solve = || {
        let mut c = std::process::Command::new(exe);
        c.arg("solve")
            .arg(&reference)
            .args(["--quiet", "--set", "grid.nodes_per_segment=6", "-o"])
            .arg(&out);
        c
    };
    let first = solve().output().unwrap();
    assert_eq!(first.status.code(), Some(0), "{first:?}");
    let complete = run_listing(&out);
    let mut earlier = std::fs::read(out.join("summary.json")).unwrap();
    for (k, delay_ms) in [5u64, 30, 80, 150, 300, 600].into_iter().enumerate() {
        let signal = if k % 2 == 0 { "-INT" } else { "-TERM" };
        let mut child = solve().spawn().unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        let sent = std::process::Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        let status = child.wait().unwrap();
        let code = status.code();
        assert!(
            code == Some(0) || code == Some(130) || code == Some(143) || !sent.success(),
            "{signal} after {delay_ms} ms: {status:?}"
        );
        assert_eq!(run_listing(&out), complete, "{signal} after {delay_ms} ms");
        let now = std::fs::read(out.join("summary.json")).unwrap();
        if code == Some(0) {
            earlier = now;
        } else {
            assert_eq!(
                now, earlier,
                "{signal} after {delay_ms} ms: not the earlier run"
            );
        }
        let beside: Vec<_> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            beside,
            ["run"],
            "{signal} after {delay_ms} ms left temporaries"
        );
    }
}
