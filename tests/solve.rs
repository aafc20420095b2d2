//! `trajopt solve` end to end: the reference problem, determinism, a perturbed and an infeasible
//! variant, and the `--json` / `--quiet` flags (bad problem files: `tests/bad_inputs.rs`).
//!
//! The reference problem is solved twice (once plainly, once with `--json --quiet`), shared by
//! the tests that need it; each solve takes a second or two.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

mod common;

use common::{REFERENCE, repo, run, stderr, stdout};
use serde_json::Value;

/// Exit code, with both streams in the message if it is not `expected`.
fn assert_exit(o: &Output, expected: i32) {
    assert_eq!(
        o.status.code(),
        Some(expected),
        "exit status {:?}, expected {expected}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        stdout(o),
        stderr(o)
    );
}

/// One solve: the output directory (kept alive with its temp dir, if any) and the process
/// output.
struct Run {
    _tmp: Option<tempfile::TempDir>,
    dir: PathBuf,
    output: Output,
}

impl Run {
    fn read(&self, name: &str) -> String {
        std::fs::read_to_string(self.dir.join(name))
            .unwrap_or_else(|e| panic!("{}: {e}", self.dir.join(name).display()))
    }

    fn summary(&self) -> Value {
        serde_json::from_str(&self.read("summary.json")).expect("summary.json is JSON")
    }
}

/// `trajopt solve problem -o <fresh temp dir>/run extra…`.
fn solve(problem: &Path, extra: &[&str]) -> Run {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    solve_into(problem, dir, Some(tmp), extra)
}

/// A run shared by several tests lives in a static, which is never dropped: it goes to a fixed
/// directory under Cargo's per-target temp dir instead of a temp dir that would be left behind.
fn shared_solve(name: &str, problem: &Path, extra: &[&str]) -> Run {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("solve-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    solve_into(problem, dir, None, extra)
}

fn solve_into(problem: &Path, dir: PathBuf, tmp: Option<tempfile::TempDir>, extra: &[&str]) -> Run {
    let mut args = vec![
        "solve",
        problem.to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let output = run(&args);
    Run {
        _tmp: tmp,
        dir,
        output,
    }
}

/// The reference problem, solved plainly (progress and report on stderr).
fn reference_run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| shared_solve("reference", &repo(REFERENCE), &[]))
}

/// The reference problem, solved again with `--json --quiet`.
fn reference_run_json_quiet() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        shared_solve(
            "reference_json_quiet",
            &repo(REFERENCE),
            &["--json", "--quiet"],
        )
    })
}

/// A CSV file as its header and rows of numbers.
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn parse(text: &str) -> Csv {
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .expect("a header")
            .split(',')
            .map(str::to_string)
            .collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| {
                let row: Vec<f64> = l
                    .split(',')
                    .map(|f| f.parse().unwrap_or_else(|_| panic!("number: {f:?}")))
                    .collect();
                assert_eq!(row.len(), header.len(), "row {l}");
                row
            })
            .collect();
        Csv { header, rows }
    }

    /// Indices of the columns whose name starts with `prefix`.
    fn columns(&self, prefix: &str) -> Vec<usize> {
        self.header
            .iter()
            .enumerate()
            .filter(|(_, h)| h.starts_with(prefix))
            .map(|(i, _)| i)
            .collect()
    }

    fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }
}

/// The reference problem's limits, written out independently of the solver.
const Q_MIN: [f64; 7] = [-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159];
const Q_MAX: [f64; 7] = [2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159];
const QD_MAX: f64 = 2.5;
const TAU_MAX: [f64; 7] = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
const OBSTACLE: [f64; 3] = [0.45, 0.0, 0.28];
const CLEARANCE: f64 = 0.055 + 0.032;
const LIMIT_SLACK: f64 = 1e-3;

/// Status, convergence, waypoints and checks of a summary that should have verified.
fn assert_verified(s: &Value) {
    assert_eq!(s["status"], "converged", "{s:#}");
    assert_eq!(s["converged"], true, "{s:#}");
    assert_eq!(s["verified"], true, "{s:#}");
    let waypoints = s["waypoints"].as_array().expect("waypoints");
    assert_eq!(waypoints.len(), 6);
    for w in waypoints {
        let error = w["position_error"].as_f64().expect("position_error");
        let tolerance = w["tolerance"].as_f64().expect("tolerance");
        assert!(error <= tolerance, "waypoint {w}");
        assert_eq!(w["passed"], true, "waypoint {w}");
    }
    let checks = s["checks"].as_object().expect("checks");
    assert!(!checks.is_empty());
    for (name, c) in checks {
        assert_eq!(c["passed"], true, "check {name}: {c}");
    }
    for name in [
        "joint_limit",
        "velocity",
        "torque",
        "floor",
        "obstacle:ball",
        "start_at_rest",
        "end_at_rest",
        "dynamics_consistency",
    ] {
        assert!(checks.contains_key(name), "no check {name}");
    }
}

#[test]
fn reference_problem_solves_and_verifies() {
    let run = reference_run();
    assert_exit(&run.output, 0);
    let s = run.summary();
    assert_verified(&s);
    let t_final = s["final_time"].as_f64().expect("final_time");
    assert!((0.5..=5.0).contains(&t_final), "final time {t_final}");
    let report = stderr(&run.output);
    assert!(
        report.contains("all dense checks pass"),
        "stderr:\n{report}"
    );
}

#[test]
fn reference_trajectory_rechecked_from_the_csv() {
    let run = reference_run();
    assert_exit(&run.output, 0);
    let csv = Csv::parse(&run.read("trajectory.csv"));
    let (q, qd, tau) = (csv.columns("q_"), csv.columns("qd_"), csv.columns("tau_"));
    assert_eq!(
        (q.len(), qd.len(), tau.len()),
        (7, 7, 7),
        "{:?}",
        csv.header
    );
    let ee: Vec<usize> = ["ee_x", "ee_y", "ee_z", "ee_qw", "ee_qx", "ee_qy", "ee_qz"]
        .iter()
        .map(|c| csv.column(c))
        .collect();
    // Column order: time, q_*, qd_*, tau_*, ee_x … ee_qz.
    let expected_order: Vec<usize> = std::iter::once(csv.column("time"))
        .chain(q.iter().copied())
        .chain(qd.iter().copied())
        .chain(tau.iter().copied())
        .chain(ee.iter().copied())
        .collect();
    assert_eq!(expected_order, (0..csv.header.len()).collect::<Vec<_>>());

    let rows = &csv.rows;
    assert!(rows.len() > 50, "{} rows", rows.len());
    let time: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(time[0], 0.0);
    for (i, pair) in time.windows(2).enumerate() {
        let dt = pair[1] - pair[0];
        assert!(dt > 0.0, "time not increasing at row {}", i + 1);
        if i + 2 < time.len() {
            assert!((dt - 0.01).abs() < 1e-9, "spacing {dt} at row {}", i + 1);
        } else {
            assert!(dt <= 0.01 + 1e-9, "last spacing {dt}");
        }
    }
    let s = run.summary();
    let t_final = s["final_time"].as_f64().unwrap();
    assert!((time[time.len() - 1] - t_final).abs() < 1e-9);

    let mut closest = f64::INFINITY;
    for (i, r) in rows.iter().enumerate() {
        for j in 0..7 {
            let (qj, vj, tj) = (r[q[j]], r[qd[j]], r[tau[j]]);
            assert!(
                qj >= Q_MIN[j] - LIMIT_SLACK && qj <= Q_MAX[j] + LIMIT_SLACK,
                "row {i}: q{j} = {qj}"
            );
            assert!(vj.abs() <= QD_MAX + LIMIT_SLACK, "row {i}: qd{j} = {vj}");
            assert!(
                tj.abs() <= TAU_MAX[j] + LIMIT_SLACK,
                "row {i}: tau{j} = {tj}"
            );
        }
        let p = [r[ee[0]], r[ee[1]], r[ee[2]]];
        assert!(p[2] >= 0.0, "row {i}: EE below the floor, z = {}", p[2]);
        let d = ((p[0] - OBSTACLE[0]).powi(2)
            + (p[1] - OBSTACLE[1]).powi(2)
            + (p[2] - OBSTACLE[2]).powi(2))
        .sqrt();
        closest = closest.min(d);
        let norm: f64 = ee[3..].iter().map(|&c| r[c] * r[c]).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-9, "row {i}: |quaternion| = {norm}");
    }
    // The EE point is one end of the last capsule (joint7 → ee, radius 0.032), so its distance
    // to the ball's centre bounds the capsule's from above: it must exceed both radii.
    assert!(
        closest >= CLEARANCE - 1e-9,
        "EE within {closest} m of the obstacle centre"
    );
    for r in [&rows[0], &rows[rows.len() - 1]] {
        for &c in &qd {
            assert!(r[c].abs() <= 1e-6, "not at rest at t = {}: {}", r[0], r[c]);
        }
    }

    check_ee_against_fk(rows, &q, &ee);
}

/// The EE pose columns of trajectory.csv against `trajopt fk` on a few rows.
fn check_ee_against_fk(rows: &[Vec<f64>], q: &[usize], ee: &[usize]) {
    let picks: Vec<usize> = vec![
        0,
        rows.len() / 4,
        rows.len() / 2,
        3 * rows.len() / 4,
        rows.len() - 1,
    ];
    let lines: Vec<String> = picks
        .iter()
        .map(|&i| {
            q.iter()
                .map(|&c| format!("{:?}", rows[i][c]))
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    let tmp = tempfile::tempdir().unwrap();
    let q_file = tmp.path().join("q.txt");
    std::fs::write(&q_file, lines.join("\n") + "\n").unwrap();
    let fk = common::run(&[
        "fk",
        "robots/fr3v2.xml",
        "--ee",
        "fr3v2_link8",
        "--q-file",
        q_file.to_str().unwrap(),
        "--json",
    ]);
    assert_exit(&fk, 0);
    // JSON Lines: one pose per configuration.
    let poses: Vec<Value> = stdout(&fk)
        .lines()
        .map(|l| serde_json::from_str(l).expect("fk --json"))
        .collect();
    assert_eq!(poses.len(), picks.len());
    for (pose, &i) in poses.iter().zip(&picks) {
        let expected: Vec<f64> = pose["position"]
            .as_array()
            .unwrap()
            .iter()
            .chain(pose["quaternion_wxyz"].as_array().unwrap())
            .map(|v| v.as_f64().unwrap())
            .collect();
        for (k, (&c, e)) in ee.iter().zip(&expected).enumerate() {
            assert!(
                (rows[i][c] - e).abs() <= 1e-9,
                "row {i}, {}: csv {} vs fk {e}",
                ["ee_x", "ee_y", "ee_z", "ee_qw", "ee_qx", "ee_qy", "ee_qz"][k],
                rows[i][c]
            );
        }
    }
}

/// `iterations.csv` without its `ms_*` (timing) columns.
fn iterations_without_timings(text: &str) -> Vec<Vec<String>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<bool> = header.iter().map(|h| !h.starts_with("ms_")).collect();
    assert!(keep.iter().any(|k| !k), "no ms_ columns in {header:?}");
    std::iter::once(text.lines().next().unwrap())
        .chain(lines)
        .map(|l| {
            // No field of this file is quoted unless the subproblem status needs it; it never
            // contains a comma, so a plain split is exact.
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{l}");
            fields
                .iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(f, _)| f.to_string())
                .collect()
        })
        .collect()
}

#[test]
fn solving_twice_gives_identical_outputs() {
    let (a, b) = (reference_run(), reference_run_json_quiet());
    assert_exit(&a.output, 0);
    assert_exit(&b.output, 0);
    for name in ["trajectory.csv", "nodes.csv"] {
        assert!(a.read(name) == b.read(name), "{name} differs between runs");
    }
    let strip = |mut s: Value| {
        let object = s.as_object_mut().unwrap();
        assert!(object.remove("timings_ms").is_some());
        s
    };
    assert_eq!(strip(a.summary()), strip(b.summary()));
    let (ia, ib) = (
        iterations_without_timings(&a.read("iterations.csv")),
        iterations_without_timings(&b.read("iterations.csv")),
    );
    assert!(ia.len() > 2);
    assert_eq!(ia, ib);
}

#[test]
fn json_prints_the_summary_and_quiet_is_silent() {
    let run = reference_run_json_quiet();
    assert_exit(&run.output, 0);
    assert_eq!(stderr(&run.output), "", "--quiet wrote to stderr");
    let printed: Value = serde_json::from_str(&stdout(&run.output)).expect("stdout is JSON");
    let file = run.summary();
    assert!(printed["final_time"].as_f64().is_some());
    assert_eq!(printed["final_time"], file["final_time"]);
    assert_eq!(printed["status"], file["status"]);
    assert_eq!(printed["verified"], true);
    // The same report as the file, timings included.
    assert_eq!(printed, file);
}

#[test]
fn obstacle_on_the_straight_path_still_solves() {
    let run = solve(
        &repo("tests/problems/fr3v2_obstacle_on_path.toml"),
        &["--quiet"],
    );
    assert_exit(&run.output, 0);
    let s = run.summary();
    assert_verified(&s);
    // The EE must go around the ball, which sits on the straight pre_grasp → pre_place line.
    let csv = Csv::parse(&run.read("trajectory.csv"));
    let ee: Vec<usize> = ["ee_x", "ee_y", "ee_z"]
        .iter()
        .map(|c| csv.column(c))
        .collect();
    let centre = [0.45, 0.0, 0.21];
    let closest = csv
        .rows
        .iter()
        .map(|r| {
            (0..3)
                .map(|i| (r[ee[i]] - centre[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(closest >= 0.05 + 0.032 - 1e-9, "EE within {closest} m");
}

#[test]
fn unreachable_waypoint_exits_1_with_outputs() {
    let run = solve(&repo("tests/problems/fr3v2_unreachable.toml"), &[]);
    assert_exit(&run.output, 1);
    for name in [
        "trajectory.csv",
        "nodes.csv",
        "iterations.csv",
        "summary.json",
    ] {
        assert!(run.dir.join(name).is_file(), "{name} not written");
    }
    let s = run.summary();
    assert!(s["converged"] == false || s["verified"] == false, "{s:#}");
    assert_eq!(s["verified"], false);
    let message = s["status_message"].as_str().unwrap();
    let report = stderr(&run.output);
    assert!(
        message.contains("waypoint") && message.contains("pre_place"),
        "status message: {message}"
    );
    assert!(
        report.contains("waypoint:pre_place"),
        "stderr does not name the failed waypoint:\n{report}"
    );
    let pre_place = s["waypoints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["name"] == "pre_place")
        .unwrap();
    assert_eq!(pre_place["passed"], false);
}

/// Every row of `summary.json`'s `checks` has a value, a limit and a pass flag consistent with
/// them (`passed = value ≤ limit`).
#[test]
fn summary_checks_are_consistent() {
    let s = reference_run().summary();
    let mut seen = HashMap::new();
    for (name, c) in s["checks"].as_object().unwrap() {
        let (v, l) = (c["value"].as_f64().unwrap(), c["limit"].as_f64().unwrap());
        assert_eq!(c["passed"].as_bool().unwrap(), v <= l, "{name}: {c}");
        seen.insert(name.clone(), v);
        assert_eq!(
            s["violations"][name].as_f64().unwrap(),
            v.max(0.0),
            "{name}"
        );
    }
    assert!(seen.len() >= 8);
}

/// `status = "iteration_limit"` ("iteration limit reached") should mean the iteration limit was
/// reached. On the unreachable problem the loop stops after ~102 of its 200 iterations, when the
/// penalty weights hit their growth limit (`PENALTY_GROWTH_LIMIT` in src/scp/mod.rs), and still
/// reports `iteration_limit`.
#[test]
fn iteration_limit_status_means_the_limit_was_reached() {
    let run = solve(&repo("tests/problems/fr3v2_unreachable.toml"), &["--quiet"]);
    assert_exit(&run.output, 1);
    let s = run.summary();
    if s["status"] == "iteration_limit" {
        assert_eq!(s["iterations"], 200, "{}", s["status_message"]);
    } else {
        assert_eq!(s["status"], "infeasible", "{}", s["status_message"]);
    }
}

#[test]
fn table_box_problem_solves_with_self_collision_and_margins() {
    let run = solve(&repo("problems/fr3v2_table_box.toml"), &["--quiet"]);
    assert_exit(&run.output, 0);
    let s = run.summary();
    assert_eq!(s["verified"], true, "{}", s["status_message"]);
    // The 1 cm collision margin is part of both checks: a passing value is ≤ 0 after it.
    for check in ["obstacle:box", "self_collision"] {
        assert_eq!(s["checks"][check]["passed"], true, "{check}");
        assert!(s["checks"][check]["value"].as_f64().unwrap() <= 0.0);
    }
}

/// The cylinder obstacle and the workspace box together: FR3 v2 carries a part round a post
/// inside a box; the solve converges, verifies, and both constraints are active (within 2 mm of
/// their bound, which the solver's 1 mm margin keeps it short of).
#[test]
fn post_workspace_problem_solves_round_the_cylinder_inside_the_box() {
    let run = solve(
        &repo("problems/fr3v2_post_workspace.toml"),
        &["--quiet", "--no-mcap", "--no-plots", "--no-html"],
    );
    assert_exit(&run.output, 0);
    let s = run.summary();
    assert_eq!(s["verified"], true, "{}", s["status_message"]);
    for check in ["obstacle:post", "workspace", "self_collision"] {
        assert_eq!(s["checks"][check]["passed"], true, "{check}");
    }
    for check in ["obstacle:post", "workspace"] {
        let value = s["checks"][check]["value"].as_f64().unwrap();
        assert!((-2e-3..=0.0).contains(&value), "{check}: {value}");
    }
    // The end-effector stays inside the box on every output sample too.
    let csv = Csv::parse(&run.read("trajectory.csv"));
    let ee = ["ee_x", "ee_y", "ee_z"].map(|c| csv.column(c));
    let (lo, hi) = ([0.2, -0.45, 0.02], [0.75, 0.45, 0.6]);
    for (i, row) in csv.rows.iter().enumerate() {
        for k in 0..3 {
            let p = row[ee[k]];
            assert!((lo[k]..=hi[k]).contains(&p), "row {i}: ee[{k}] = {p}");
        }
    }
}

#[test]
fn reference_problem_checks_self_collision() {
    let s = reference_run().summary();
    assert_eq!(s["checks"]["self_collision"]["passed"], true);
    // Checked and skipped pairs are reported: 28 pairs of 8 capsules, 7 adjacent, 3 touching
    // in the home pose.
    assert_eq!(
        s["self_collision"]["checked"].as_array().map(Vec::len),
        Some(18)
    );
    let skipped = s["self_collision"]["skipped"]
        .as_array()
        .expect("skipped pairs");
    assert_eq!(skipped.len(), 10);
    assert!(
        skipped
            .iter()
            .any(|p| p["reason"].as_str().is_some_and(|r| r.contains("touching")))
    );
}

#[test]
fn ur5e_problem_solves_among_two_obstacles() {
    let run = solve(&repo("problems/ur5e_pick_place.toml"), &["--quiet"]);
    assert_exit(&run.output, 0);
    let s = run.summary();
    assert_eq!(s["verified"], true, "{}", s["status_message"]);
    for check in ["obstacle:lamp", "obstacle:crate", "self_collision"] {
        assert_eq!(s["checks"][check]["passed"], true, "{check}");
    }
}

#[test]
fn capsules_derived_from_the_model_solve_the_reference_problem() {
    let run = solve(
        &repo("tests/problems/fr3v2_model_capsules.toml"),
        &["--quiet", "--no-mcap", "--no-plots"],
    );
    assert_exit(&run.output, 0);
    let s = run.summary();
    assert_eq!(s["verified"], true, "{}", s["status_message"]);
    assert_eq!(s["checks"]["obstacle:ball"]["passed"], true);
    assert_eq!(s["checks"]["self_collision"]["passed"], true);
}

/// A task whose `ik_seed` guess does not solve: the further starts do, the summary lists every
/// start, the chosen one passes, and a second solve writes byte-identical results (the choice
/// does not depend on which thread finished first).
#[test]
fn multi_start_solves_and_is_deterministic() {
    let problem = repo("tests/problems/fr3v2_multistart.toml");
    let a = solve(&problem, &["--quiet"]);
    assert_exit(&a.output, 0);
    let s = a.summary();
    assert_eq!(s["status"], "converged", "{}", s["status_message"]);
    let starts = s["starts"].as_array().unwrap();
    assert!(starts.len() >= 2, "{starts:?}");
    assert!(starts.iter().any(|x| x["verified"] == true));
    let b = solve(&problem, &["--quiet"]);
    for file in ["trajectory.csv", "nodes.csv"] {
        assert_eq!(a.read(file), b.read(file), "{file}");
    }
    assert_eq!(s["starts"], b.summary()["starts"]);
}

/// The reference task with the FR3 v2's rigid-body dynamics converges and verifies (torques
/// within their limits on every dense sample, the forward-dynamics replay on the plan), and
/// every torque it writes is the rigid body's inverse dynamics of the written motion, as
/// `trajopt dynamics` (tested against MuJoCo and Pinocchio) computes it.
#[test]
fn rigid_body_problem_solves_with_the_models_torques() {
    let run = solve(&repo("problems/fr3v2_pick_place_rigid.toml"), &["--ros2"]);
    assert_exit(&run.output, 0);
    let s = run.summary();
    assert_verified(&s);
    assert!(s["checks"]["replay_drift"]["passed"] == true, "{s:#}");
    let json: Value = serde_json::from_str(&run.read("trajectory.json")).unwrap();
    let points = json["points"].as_array().unwrap();
    let limits = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
    let list = |p: &Value, key: &str| -> Vec<f64> {
        p[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    for p in points {
        for (tau, limit) in list(p, "effort").iter().zip(limits) {
            assert!(tau.abs() <= limit + 1e-3, "|τ| {tau} over {limit}");
        }
    }
    for p in [
        &points[0],
        &points[points.len() / 3],
        &points[points.len() - 1],
    ] {
        let csv = |key: &str| {
            list(p, key)
                .iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(",")
        };
        let (q, qd, qdd) = (csv("positions"), csv("velocities"), csv("accelerations"));
        let robot = repo("robots/fr3v2.xml");
        let o = run_ok(&[
            "dynamics",
            robot.to_str().unwrap(),
            "--ee",
            "fr3v2_link8",
            "--q",
            &q,
            "--qd",
            &qd,
            "--qdd",
            &qdd,
            "--json",
        ]);
        let reference: Value = serde_json::from_str(&stdout(&o)).unwrap();
        let reference: Vec<f64> = list(&reference, "tau");
        for (a, b) in list(p, "effort").iter().zip(&reference) {
            assert!(
                (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                "τ {a} vs trajopt dynamics {b}"
            );
        }
    }
}

/// A torque limit below what gravity alone needs at a waypoint makes the problem infeasible
/// before any iteration, with the joint and the waypoint named.
#[test]
fn gravity_over_a_torque_limit_is_infeasible_with_evidence() {
    let run = solve(
        &repo("problems/fr3v2_pick_place_rigid.toml"),
        &["--set", "limits.tau_max=[87, 1, 87, 87, 12, 12, 12]"],
    );
    assert_exit(&run.output, 1);
    let s = run.summary();
    assert_eq!(s["status"], "infeasible", "{s:#}");
    let message = s["status_message"].as_str().unwrap();
    assert!(
        message.contains("gravity alone") && message.contains("fr3v2_joint2"),
        "{message}"
    );
}

/// `trajopt ARGS…`, which must succeed.
fn run_ok(args: &[&str]) -> Output {
    let o = run(args);
    assert_exit(&o, 0);
    o
}

/// A time limit under the velocity limits' lower bound (0.687107 s on this quarter turn of a
/// one-joint arm, by hand in the file) ends `infeasible` at once with the fix; just over it the
/// solve runs and claims no infeasibility (the true minimum, 0.765 s, is longer still, so it
/// need not converge).
#[test]
fn a_time_limit_under_the_speed_bound_is_infeasible_at_once() {
    let problem = repo("tests/problems/one_joint_time.toml");
    let under = solve(&problem, &["--quiet", "--set", "time.max=0.687"]);
    assert_exit(&under.output, 1);
    let s = under.summary();
    assert_eq!(s["status"], "infeasible", "{s:#}");
    assert_eq!(s["iterations"], 0, "{s:#}");
    let message = s["status_message"].as_str().unwrap();
    for part in ["east → north", "raise time.max to at least 0.688 s"] {
        assert!(message.contains(part), "{part:?} not in {message}");
    }
    let over = solve(&problem, &["--quiet", "--set", "time.max=0.688"]);
    let s = over.summary();
    assert_ne!(s["status"], "infeasible", "{s:#}");
    assert!(s["iterations"].as_u64().unwrap() > 0, "{s:#}");
}

/// `scp.time_limit`: a start that reaches it ends `time_limit` after the iteration it was
/// reached in, and no further start begins. With a limit of 1 ns every start is past it after
/// its first iteration, so the outcome is deterministic: one start, one iteration, exit 1.
#[test]
fn time_limit_stops_the_loop_and_the_further_starts() {
    let run = solve(
        &repo("problems/fr3v2_pick_place.toml"),
        &["--quiet", "--set", "scp.time_limit=1e-9"],
    );
    assert_exit(&run.output, 1);
    let s = run.summary();
    assert_eq!(s["status"], "not_converged", "{}", s["status_message"]);
    let starts = s["starts"].as_array().unwrap();
    assert_eq!(starts.len(), 1, "{starts:?}");
    assert_eq!(starts[0]["status"], "time_limit");
    assert_eq!(starts[0]["iterations"], 1);
    assert!(s["status_message"].as_str().unwrap().contains("time_limit"));
}
