//! Issue 13, item 2: plots on huge finite values. Each reproducer once made `trajopt solve` panic
//! inside plotters (exit 101, `.tmp-` files left) or spin for minutes while drawing; now every
//! plot is drawn in bounded time, what cannot be drawn is clipped or left out, and the SVG says
//! so in a note. A watchdog (not a timing assertion) fails a run that does not end. Since the
//! input bound of ±1e9 on every number (docs/problem-format.md, "Size limits") the 1e308 cases
//! are refused at input (tests/reliability.rs); the largest accepted value, 1e9, is drawn here.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::repo;

/// Longest a reproducer may run before it counts as hung (they take well under a second each).
const WATCHDOG: Duration = Duration::from_secs(120);

fn wait(mut child: Child) -> i32 {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("trajopt runs") {
            return status.code().expect("an exit code, not a signal");
        }
        if start.elapsed() > WATCHDOG {
            let _ = child.kill();
            panic!("trajopt did not finish within {WATCHDOG:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// `trajopt solve PROBLEM -o OUT -q --set SET`; the exit code.
fn solve(problem: &Path, out: &Path, set: &str) -> i32 {
    let child = Command::new(env!("CARGO_BIN_EXE_trajopt"))
        .current_dir(repo(""))
        .arg("solve")
        .arg(problem)
        .arg("-o")
        .arg(out)
        .args(["-q", "--no-html", "--set", set])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("trajopt starts");
    wait(child)
}

/// The plots of a finished run, their text unescaped; checks the folder holds no temporaries.
fn plots(out: &Path) -> [String; 3] {
    for entry in std::fs::read_dir(out.join("plots")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp-"), "leftover {name}");
    }
    ["convergence.svg", "joints.svg", "ee_path.svg"].map(|name| {
        let text = std::fs::read_to_string(out.join("plots").join(name)).unwrap();
        assert!(text.trim_end().ends_with("</svg>"), "{name}");
        assert!(!text.contains("NaN"), "{name}");
        text.replace("&apos;", "'")
    })
}

fn problem(name: &str) -> PathBuf {
    repo("problems").join(name)
}

#[test]
fn a_waypoint_tolerance_of_1e9_is_left_out_of_the_path_plot_with_a_note() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let code = solve(
        &problem("fr3v2_pick_place.toml"),
        &out,
        "waypoints.0.tolerance=1e9",
    );
    assert!(code == 0 || code == 1, "exit {code}");
    let [_, _, ee] = plots(&out);
    assert!(
        ee.contains("tolerance circle (r = 1.000e9 m) lies outside the view, not drawn"),
        "{ee}"
    );
}

#[test]
fn an_obstacle_at_1e9_is_left_out_of_the_path_plot_with_a_note() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let code = solve(
        &problem("fr3v2_pick_place.toml"),
        &out,
        "obstacles.0.center=[1e9, 0, 0]",
    );
    assert!(code == 0 || code == 1, "exit {code}");
    let [_, _, ee] = plots(&out);
    assert!(
        ee.contains("obstacle 'ball' lies outside the view, not drawn"),
        "{ee}"
    );
}

#[test]
fn a_velocity_limit_of_1e9_keeps_the_velocity_panels_scaled_to_the_data() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let code = solve(&problem("fr3v2_pick_place.toml"), &out, "limits.qd_max=1e9");
    assert!(code == 0 || code == 1, "exit {code}");
    let [_, joints, _] = plots(&out);
    // Scaled to the data: the limit is a ratio in the panel, not a line at 1e9.
    assert!(joints.contains("% of the limit 1.000e9"), "{joints}");
}

#[test]
fn a_box_of_half_extent_1e9_is_clipped_to_the_view_and_1_8e308_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let code = solve(
        &problem("fr3v2_table_box.toml"),
        &out,
        "obstacles.0.half_extents=[1e9, 0.06, 0.1]",
    );
    assert!(code == 0 || code == 1, "exit {code}");
    let [_, _, ee] = plots(&out);
    assert!(
        ee.contains("obstacle 'box' reaches beyond the view, clipped"),
        "{ee}"
    );
    // 1.8e308 is past the largest double: the problem file cannot hold it.
    let refused = tmp.path().join("refused");
    let code = solve(
        &problem("fr3v2_table_box.toml"),
        &refused,
        "obstacles.0.half_extents=[1.8e308, 0.06, 0.1]",
    );
    assert_eq!(code, 2);
    assert!(!refused.exists(), "nothing written for bad input");
}
