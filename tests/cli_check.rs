//! `trajopt check ROBOT [--ee NAME] [--json]`, run as a process.
//!
//! The JSON report is checked against the FR3 v2 reference (Franka's modified DH table, written out
//! below) and the model file; the human report for its self-test line. Bad models are in
//! `tests/bad_inputs.rs`. Models read in place from `../shared/robots/menagerie` are skipped, with a
//! message, when that folder is absent.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::process::Output;

mod common;

use common::{repo, stderr, stdout, trajopt};
use serde_json::Value;

const TOL: f64 = 1e-12;

fn run_check(args: &[&str]) -> Output {
    trajopt()
        .arg("check")
        .args(args)
        .output()
        .expect("trajopt runs")
}

/// `trajopt check ROBOT [extra…] --json`, which must succeed; its stdout parsed as one JSON value.
fn check_json(robot: &str, extra: &[&str]) -> Value {
    let text = check_json_text(robot, extra);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("check --json of {robot}: {e}\n{text}"))
}

fn check_json_text(robot: &str, extra: &[&str]) -> String {
    let mut args = vec![robot];
    args.extend_from_slice(extra);
    args.push("--json");
    let out = run_check(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "check {args:?}\nstderr:\n{}",
        stderr(&out)
    );
    stdout(&out)
}

/// A Menagerie model's path relative to the repo root, or `None` (with a message) when absent.
fn menagerie(name: &str) -> Option<String> {
    let rel = format!("../shared/robots/menagerie/{name}");
    if repo("").join(&rel).is_file() {
        Some(rel)
    } else {
        eprintln!("skipped: {rel} is absent");
        None
    }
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

fn assert_rows_close(what: &str, actual: &[Vec<f64>], expected: &[Vec<f64>], tol: f64) {
    assert_eq!(actual.len(), expected.len(), "{what}: row count");
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert_eq!(a.len(), e.len(), "{what}[{i}]: length");
        for (j, (x, y)) in a.iter().zip(e).enumerate() {
            assert!(
                (x - y).abs() <= tol,
                "{what}[{i}][{j}] = {x}, expected {y} (tol {tol})"
            );
        }
    }
}

// ---- FR3 v2 (robots/fr3v2.xml) ----

const FR3: &str = "robots/fr3v2.xml";

/// The FR3 v2 ranges and efforts as written in robots/fr3v2.xml.
const FR3_LIMITS: [[f64; 2]; 7] = [
    [-2.9007, 2.9007],
    [-1.8361, 1.8361],
    [-2.9007, 2.9007],
    [-3.0770, -0.1169],
    [-2.8763, 2.8763],
    [0.4398, 4.6216],
    [-3.0508, 3.0508],
];
const FR3_EFFORT: [f64; 7] = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];

/// Space-frame screw axes [v; ω] of the FR3 from its DH table.
fn fr3_screw_axes() -> Vec<Vec<f64>> {
    let (d1, d3, a4, d5, d7) = (0.333, 0.316, 0.0825, 0.384, 0.088);
    vec![
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        vec![-d1, 0.0, 0.0, 0.0, 1.0, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        vec![d1 + d3, 0.0, -a4, 0.0, -1.0, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        vec![d1 + d3 + d5, 0.0, 0.0, 0.0, -1.0, 0.0],
        vec![0.0, d7, 0.0, 0.0, 0.0, -1.0],
    ]
}

/// The FR3 flange pose at q = 0.
fn fr3_t_home() -> Vec<Vec<f64>> {
    let (d1, d3, d5, d_ee, d7) = (0.333, 0.316, 0.384, 0.107, 0.088);
    vec![
        vec![1.0, 0.0, 0.0, d7],
        vec![0.0, -1.0, 0.0, 0.0],
        vec![0.0, 0.0, -1.0, d1 + d3 + d5 - d_ee],
        vec![0.0, 0.0, 0.0, 1.0],
    ]
}

#[test]
fn fr3_json_names_seven_revolute_joints_with_the_model_limits() {
    let json = check_json(FR3, &[]);
    assert_eq!(json["format"], "mjcf");
    assert_eq!(json["ee"], "fr3v2_link8");
    let joints = json["joints"].as_array().expect("joints is an array");
    assert_eq!(joints.len(), 7);
    for (i, joint) in joints.iter().enumerate() {
        assert_eq!(joint["name"], format!("fr3v2_joint{}", i + 1), "{joint}");
        assert_eq!(joint["type"], "revolute", "{joint}");
        assert_eq!(f64s(&joint["axis"]), [0.0, 0.0, 1.0], "{joint}");
        assert_eq!(f64s(&joint["limits"]), FR3_LIMITS[i], "{joint}");
        assert_eq!(joint["effort"].as_f64(), Some(FR3_EFFORT[i]), "{joint}");
    }
}

#[test]
fn fr3_json_screw_axes_and_home_pose_match_the_dh_reference() {
    let json = check_json(FR3, &[]);
    assert_rows_close(
        "screw_axes",
        &rows(&json["screw_axes"]),
        &fr3_screw_axes(),
        TOL,
    );
    assert_rows_close("t_home", &rows(&json["t_home"]), &fr3_t_home(), TOL);
}

#[test]
fn fr3_json_is_one_object_with_exactly_the_documented_keys() {
    let json = check_json(FR3, &[]);
    let mut keys: Vec<&str> = json
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "bodies",
            "capsule_notes",
            "capsules",
            "dof",
            "ee",
            "format",
            "joints",
            "keyframes",
            "robot",
            "screw_axes",
            "self_collision",
            "self_test",
            "source",
            "t_home"
        ]
    );
    let mut joint_keys: Vec<&str> = json["joints"][0]
        .as_object()
        .expect("a joint object")
        .keys()
        .map(String::as_str)
        .collect();
    joint_keys.sort_unstable();
    assert_eq!(joint_keys, ["axis", "effort", "limits", "name", "type"]);
}

#[test]
fn fr3_human_report_shows_the_chain_and_a_passing_self_test() {
    let out = run_check(&[FR3]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    for expected in ["fr3v2_link8", "fr3v2_joint7", "screw axes", "T_home"] {
        assert!(text.contains(expected), "no '{expected}' in:\n{text}");
    }
    let line = text
        .lines()
        .find(|l| l.contains("self-test"))
        .unwrap_or_else(|| panic!("no self-test line in:\n{text}"));
    assert!(line.contains("ok"), "self-test did not pass: {line}");
}

#[test]
fn explicit_ee_equal_to_the_leaf_gives_the_same_report() {
    assert_eq!(
        check_json_text(FR3, &["--ee", "fr3v2_link8"]),
        check_json_text(FR3, &[])
    );
}

#[test]
fn an_intermediate_body_as_ee_gives_a_shorter_chain() {
    let json = check_json(FR3, &["--ee", "fr3v2_link4"]);
    assert_eq!(json["ee"], "fr3v2_link4");
    assert_eq!(json["joints"].as_array().map(Vec::len), Some(4));
    assert_rows_close(
        "screw_axes",
        &rows(&json["screw_axes"]),
        &fr3_screw_axes()[..4],
        TOL,
    );
}

// ---- Menagerie models and URDF fixtures ----

#[test]
fn menagerie_models_with_one_leaf_check_ok() {
    for name in ["fr3v2.xml", "iiwa14.xml", "ur5e.xml"] {
        let Some(path) = menagerie(name) else {
            continue;
        };
        let out = run_check(&[&path]);
        assert_eq!(out.status.code(), Some(0), "{path}: {}", stderr(&out));
        assert!(stdout(&out).contains("(ok)"), "{path}:\n{}", stdout(&out));
        let json = check_json(&path, &[]);
        assert_eq!(json["format"], "mjcf", "{path}");
    }
}

#[test]
fn menagerie_panda_with_ee_hand_checks_ok() {
    let Some(path) = menagerie("panda.xml") else {
        return;
    };
    let out = run_check(&[&path, "--ee", "hand"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("(ok)"), "{}", stdout(&out));
    let json = check_json(&path, &["--ee", "hand"]);
    assert_eq!(json["ee"], "hand");
    let names: Vec<&str> = json["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| j["name"].as_str().expect("a name"))
        .collect();
    assert_eq!(
        names,
        [
            "joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7"
        ]
    );
}

const KINOVA: &str = "tests/fixtures/urdf/kinova.urdf";
const KINOVA_EE: &str = "j2s6s200_end_effector";

#[test]
fn urdf_continuous_joints_have_null_limits() {
    let json = check_json(KINOVA, &["--ee", KINOVA_EE]);
    assert_eq!(json["format"], "urdf");
    let joints = json["joints"].as_array().expect("joints");
    assert_eq!(joints.len(), 6);
    for joint in joints {
        let name = joint["name"].as_str().expect("a name");
        assert_eq!(joint["type"], "revolute", "{joint}");
        let continuous = ["j2s6s200_joint_1", "j2s6s200_joint_4", "j2s6s200_joint_6"];
        if continuous.contains(&name) {
            assert!(joint["limits"].is_null(), "{joint}");
        } else {
            let [lo, hi] = f64s(&joint["limits"])[..] else {
                panic!("limits of {name} are not [lo, hi]: {joint}");
            };
            assert!(lo < hi, "{joint}");
        }
        assert!(joint["effort"].as_f64().is_some_and(|e| e > 0.0), "{joint}");
    }
    // From the file: joint 2 limit lower="0.820304748437" upper="5.46288055874" effort="80".
    assert_eq!(f64s(&joints[1]["limits"]), [0.820304748437, 5.46288055874]);
    assert_eq!(joints[1]["effort"].as_f64(), Some(80.0));
}

#[test]
fn json_of_unlimited_joints_has_no_nan_or_infinity() {
    let mut models = vec![
        (KINOVA.to_string(), vec!["--ee", KINOVA_EE]),
        ("tests/models/mjcf/site_ee.xml".to_string(), vec![]),
        (FR3.to_string(), vec![]),
    ];
    if let Some(path) = menagerie("ur5e.xml") {
        models.push((path, vec![]));
    }
    for (path, extra) in &models {
        let text = check_json_text(path, extra);
        for bad in ["NaN", "Infinity"] {
            assert!(!text.contains(bad), "{path}: '{bad}' in the JSON:\n{text}");
        }
        // serde_json writes a non-finite f64 as null: only limits and effort may be null.
        let json: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
        rows(&json["screw_axes"]);
        rows(&json["t_home"]);
        for joint in json["joints"].as_array().expect("joints") {
            f64s(&joint["axis"]);
            assert!(joint["limits"].is_null() || f64s(&joint["limits"]).len() == 2);
            assert!(
                joint["effort"].is_null() || joint["effort"].is_f64(),
                "{joint}"
            );
        }
    }
}

#[test]
fn mjcf_unlimited_joint_has_null_limits() {
    // site_ee.xml: `limited="false"` and `range="0 0"` joints are unlimited.
    let json = check_json("tests/models/mjcf/site_ee.xml", &[]);
    let joints = json["joints"].as_array().expect("joints");
    assert!(
        joints.iter().any(|j| j["limits"].is_null()),
        "no unlimited joint in {json}"
    );
}
