//! `trajopt fk ROBOT [--ee NAME] (--q a,b,… | --q-file FILE) [--json]`, run as a process.
//!
//! Poses are compared with the MuJoCo-computed reference `tests/fixtures/fk/robots_fr3v2.json`
//! (samples and the `home` keyframe) to 1e-9, and with the FR3 T_home at q = 0. Bad input is in
//! `tests/bad_inputs.rs`.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::io::Write as _;
use std::process::Output;

mod common;

use common::{repo, stderr, stdout, trajopt};
use serde_json::Value;

const TOL: f64 = 1e-9;
const FR3: &str = "robots/fr3v2.xml";

fn run_fk(args: &[&str]) -> Output {
    trajopt()
        .arg("fk")
        .args(args)
        .output()
        .expect("trajopt runs")
}

/// `trajopt fk ARGS… --json`, which must succeed; its stdout parsed as JSON Lines, one object per
/// configuration: the object itself for `--q`, an array of them for `--q-file`.
fn fk_json(args: &[&str]) -> Value {
    let mut args = args.to_vec();
    args.push("--json");
    let out = run_fk(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "fk {args:?}\nstderr:\n{}",
        stderr(&out)
    );
    let text = stdout(&out);
    let mut lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("fk {args:?}: {e}\n{text}")))
        .collect();
    assert!(lines.iter().all(Value::is_object), "{text}");
    if args.contains(&"--q-file") {
        Value::Array(lines)
    } else {
        assert_eq!(lines.len(), 1, "{text}");
        lines.remove(0)
    }
}

/// `a,b,c` of a configuration, written with full (round-trip) precision.
fn q_arg(q: &[f64]) -> String {
    q.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// A temporary `--q-file` holding `text`.
fn q_file(text: &str) -> tempfile::NamedTempFile {
    let mut file = tempfile::Builder::new()
        .suffix(".txt")
        .tempfile()
        .expect("a temp file");
    file.write_all(text.as_bytes()).expect("written");
    file
}

#[derive(Debug)]
struct Sample {
    q: Vec<f64>,
    matrix: Vec<Vec<f64>>,
}

/// The FR3 v2 reference: its random samples and its `home` keyframe.
fn fr3_reference() -> (Vec<Sample>, Sample) {
    let path = repo("").join("tests/fixtures/fk/robots_fr3v2.json");
    let text = std::fs::read_to_string(&path).expect("fixture readable");
    let json: Value = serde_json::from_str(&text).expect("fixture is JSON");
    let sample = |v: &Value| Sample {
        q: f64s(&v["q"]),
        matrix: rows(&v["matrix"]),
    };
    let samples: Vec<Sample> = json["samples"]
        .as_array()
        .expect("samples")
        .iter()
        .map(sample)
        .collect();
    let home = json["keyframes"]
        .as_array()
        .expect("keyframes")
        .iter()
        .find(|k| k["name"] == "home")
        .map(sample)
        .expect("a home keyframe");
    assert!(samples.len() >= 3, "the fixture has at least 3 samples");
    (samples, home)
}

fn f64s(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("not an array: {value}"))
        .iter()
        .map(|v| v.as_f64().unwrap_or_else(|| panic!("not a number: {v}")))
        .collect()
}

fn rows(value: &Value) -> Vec<Vec<f64>> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("not an array: {value}"))
        .iter()
        .map(f64s)
        .collect()
}

fn assert_close(what: &str, actual: &[f64], expected: &[f64], tol: f64) {
    assert_eq!(actual.len(), expected.len(), "{what}: length");
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert!(
            (a - e).abs() <= tol,
            "{what}[{i}] = {a}, expected {e} (tol {tol})"
        );
    }
}

/// Checks one `fk --json` pose object against a reference matrix: the matrix itself, the position
/// (its last column) and the unit quaternion (as the rotation it stands for).
fn assert_pose(what: &str, pose: &Value, expected: &[Vec<f64>]) {
    let matrix = rows(&pose["matrix"]);
    assert_eq!(matrix.len(), 4, "{what}: matrix rows");
    for (i, (a, e)) in matrix.iter().zip(expected).enumerate() {
        assert_close(&format!("{what}: matrix[{i}]"), a, e, TOL);
    }
    let position: Vec<f64> = expected[..3].iter().map(|row| row[3]).collect();
    assert_close(
        &format!("{what}: position"),
        &f64s(&pose["position"]),
        &position,
        TOL,
    );
    let q = f64s(&pose["quaternion_wxyz"]);
    let [w, x, y, z] = q[..] else {
        panic!("{what}: quaternion_wxyz is not 4 numbers: {pose}");
    };
    assert!(
        ((w * w + x * x + y * y + z * z) - 1.0).abs() <= TOL,
        "{what}: quaternion not unit"
    );
    let r = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    for i in 0..3 {
        assert_close(
            &format!("{what}: rotation of quaternion_wxyz, row {i}"),
            &r[i],
            &expected[i][..3],
            TOL,
        );
    }
}

fn fr3_t_home() -> Vec<Vec<f64>> {
    vec![
        vec![1.0, 0.0, 0.0, 0.088],
        vec![0.0, -1.0, 0.0, 0.0],
        vec![0.0, 0.0, -1.0, 0.926],
        vec![0.0, 0.0, 0.0, 1.0],
    ]
}

// ---- poses ----

#[test]
fn fk_at_zero_is_the_home_pose() {
    let pose = fk_json(&[FR3, "--q", "0,0,0,0,0,0,0"]);
    assert_pose("q = 0", &pose, &fr3_t_home());
    let mut keys: Vec<&str> = pose
        .as_object()
        .expect("one object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(keys, ["matrix", "position", "quaternion_wxyz"]);
}

#[test]
fn fk_at_the_home_keyframe_matches_mujoco() {
    let (_, home) = fr3_reference();
    let q = [
        0.0,
        0.0,
        0.0,
        -std::f64::consts::FRAC_PI_2,
        0.0,
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::FRAC_PI_4,
    ];
    assert_close("keyframe q", &home.q, &q, 0.0);
    let pose = fk_json(&[FR3, "--q", &q_arg(&q)]);
    assert_pose("home keyframe", &pose, &home.matrix);
}

#[test]
fn fk_at_sampled_configurations_matches_mujoco() {
    let (samples, _) = fr3_reference();
    for (i, sample) in samples.iter().enumerate().take(3) {
        let pose = fk_json(&[FR3, "--q", &q_arg(&sample.q)]);
        assert_pose(&format!("sample {i}"), &pose, &sample.matrix);
    }
}

#[test]
fn a_negative_first_value_parses_as_a_joint_value() {
    let (samples, _) = fr3_reference();
    // Sample 0 begins with q1 = -1.603…, which clap must not take for an option.
    let sample = &samples[0];
    assert!(sample.q[0] < 0.0);
    let pose = fk_json(&[FR3, "--q", &q_arg(&sample.q)]);
    assert_pose("negative q1", &pose, &sample.matrix);
    let pose = fk_json(&[FR3, "--q", "-0.4,0.1,0,-1.5,0,1.5,0"]);
    let again = fk_json(&[FR3, "--q=-0.4,0.1,0,-1.5,0,1.5,0"]);
    assert_eq!(pose, again);
    assert_ne!(pose, fk_json(&[FR3, "--q", "0.4,0.1,0,-1.5,0,1.5,0"]));
}

#[test]
fn q_file_with_three_lines_gives_three_json_lines() {
    let (samples, home) = fr3_reference();
    let lines = [&samples[0], &home, &samples[1]];
    let text: String = lines.iter().map(|s| q_arg(&s.q) + "\n").collect();
    let file = q_file(&text);
    let json = fk_json(&[FR3, "--q-file", file.path().to_str().expect("utf-8")]);
    let poses = json.as_array().expect("an array");
    assert_eq!(poses.len(), 3, "{json}");
    for (i, (pose, sample)) in poses.iter().zip(lines).enumerate() {
        assert_pose(&format!("line {}", i + 1), pose, &sample.matrix);
    }
}

#[test]
fn q_file_with_one_line_gives_one_json_line() {
    let file = q_file("0,0,0,0,0,0,0\n");
    let json = fk_json(&[FR3, "--q-file", file.path().to_str().expect("utf-8")]);
    let poses = json.as_array().expect("an array");
    assert_eq!(poses.len(), 1);
    assert_pose("line 1", &poses[0], &fr3_t_home());
}

#[test]
fn q_file_skips_blank_lines_and_accepts_spaces() {
    let file = q_file("\n0, 0, 0, 0, 0, 0, 0\n\n  -0.4,0.1,0,-1.5,0,1.5,0  \n");
    let json = fk_json(&[FR3, "--q-file", file.path().to_str().expect("utf-8")]);
    let poses = json.as_array().expect("an array");
    assert_eq!(poses.len(), 2, "{json}");
    assert_pose("line 2", &poses[0], &fr3_t_home());
    assert_eq!(poses[1], fk_json(&[FR3, "--q", "-0.4,0.1,0,-1.5,0,1.5,0"]));
}

#[test]
fn human_output_prints_the_position_and_quaternion() {
    let out = run_fk(&[FR3, "--q", "0,0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("position"), "{text}");
    assert!(text.contains("quaternion"), "{text}");
    assert!(text.contains("0.088000000"), "{text}");
    assert!(text.contains("0.926000000"), "{text}");
}

#[test]
fn human_output_of_a_q_file_has_one_line_per_configuration() {
    let file = q_file("0,0,0,0,0,0,0\n0,0,0,0,0,0,1\n0,0,0,-1,0,0,0\n");
    let out = run_fk(&[FR3, "--q-file", file.path().to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(
        text.lines().filter(|l| l.contains("position")).count(),
        3,
        "{text}"
    );
}

#[test]
fn ee_selects_a_shorter_chain() {
    // Up to fr3v2_link4 there are 4 joints; at q = 0 link 4 sits at x = a4, z = d1 + d3.
    let pose = fk_json(&[FR3, "--ee", "fr3v2_link4", "--q", "0,0,0,0"]);
    assert_close(
        "link4 position",
        &f64s(&pose["position"]),
        &[0.0825, 0.0, 0.649],
        TOL,
    );
}
