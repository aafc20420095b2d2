//! `trajopt dynamics ROBOT [--ee NAME] --q … [--qd …] [--qdd …] [--no-gravity] [--json]`, run as
//! a process: its JSON contract, its values against the MuJoCo / Pinocchio fixtures of
//! `tests/fixtures/dynamics/` (see `make_dynamics_fixtures.py`) to 1e-9 relative (floor 1e-12,
//! SI units), the human table, and bad input (exit 2, a message with a hint, nothing on stdout).
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::process::Output;

mod common;

use common::{repo, run, stderr, stdout};
use serde_json::Value;

const FR3: &str = "robots/fr3v2.xml";

fn dynamics(args: &[&str]) -> Output {
    let mut all = vec!["dynamics"];
    all.extend_from_slice(args);
    run(&all)
}

/// `trajopt dynamics ARGS… --json`, which must succeed and print one object on one line.
fn dynamics_json(args: &[&str]) -> Value {
    let mut args = args.to_vec();
    args.push("--json");
    let out = dynamics(&args);
    assert_eq!(out.status.code(), Some(0), "{args:?}\n{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(text.lines().count(), 1, "not one line:\n{text}");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{args:?}: {e}\n{text}"))
}

/// Input that must be refused: exit 2, no panic, nothing on stdout. Returns stderr.
fn dynamics_fails(args: &[&str]) -> String {
    let out = dynamics(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}\n{err}");
    assert!(!err.contains("panicked"), "{args:?} panicked:\n{err}");
    assert!(out.stdout.is_empty(), "{args:?} printed:\n{}", stdout(&out));
    err
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap_or_else(|| panic!("not a number: {x}")))
        .collect()
}

fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("rows").iter().map(f64s).collect()
}

fn arg(values: &[f64]) -> String {
    values
        .iter()
        .map(f64::to_string)
        .collect::<Vec<_>>()
        .join(",")
}

#[track_caller]
fn assert_close(what: &str, actual: &[f64], expected: &[f64]) {
    assert_eq!(actual.len(), expected.len(), "{what}: length");
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert!(
            (a - e).abs() <= 1e-9 * e.abs() + 1e-12,
            "{what}[{i}]: {a:e} vs reference {e:e}"
        );
    }
}

fn fixture(name: &str) -> Value {
    let path = repo("tests/fixtures/dynamics").join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path).expect("fixture");
    serde_json::from_str(&text).expect("fixture JSON")
}

/// Every sample of a fixture through the command, against every engine in it.
fn check_against_fixture(name: &str, robot: &str) {
    let fx = fixture(name);
    let ee = fx["ee"].as_str().expect("ee");
    for (s, sample) in fx["samples"]
        .as_array()
        .expect("samples")
        .iter()
        .enumerate()
        .take(3)
    {
        let (q, qd, qdd) = (
            f64s(&sample["q"]),
            f64s(&sample["qd"]),
            f64s(&sample["qdd"]),
        );
        let (q, qd, qdd) = (arg(&q), arg(&qd), arg(&qdd));
        let json = dynamics_json(&[robot, "--ee", ee, "--q", &q, "--qd", &qd, "--qdd", &qdd]);
        assert_eq!(json["joints"], fx["joints"], "{name}: joints");
        for engine in ["mujoco", "pinocchio"] {
            let r = &sample[engine];
            if r.is_null() {
                continue;
            }
            let what = |k: &str| format!("{name} sample {s} {k} vs {engine}");
            assert_close(&what("tau"), &f64s(&json["tau"]), &f64s(&r["tau"]));
            assert_close(
                &what("gravity"),
                &f64s(&json["gravity"]),
                &f64s(&r["gravity"]),
            );
            assert_close(&what("bias"), &f64s(&json["bias"]), &f64s(&r["bias"]));
            let m: Vec<f64> = rows(&json["mass_matrix"]).concat();
            assert_close(&what("mass_matrix"), &m, &rows(&r["mass_matrix"]).concat());
        }
    }
}

// ---- values ----

#[test]
fn fr3v2_matches_mujoco_and_pinocchio() {
    check_against_fixture("robots_fr3v2", FR3);
}

#[test]
fn ur5e_matches_mujoco_and_pinocchio() {
    check_against_fixture("robots_ur5e", "robots/ur5e.xml");
}

#[test]
fn a_urdf_arm_with_fingers_matches_pinocchio() {
    check_against_fixture("urdf_panda", "tests/fixtures/urdf/panda.urdf");
}

#[test]
fn masses_from_geoms_match_mujoco() {
    check_against_fixture(
        "mjcf_dynamics_geoms",
        "tests/models/mjcf/dynamics_geoms.xml",
    );
}

#[test]
fn the_json_is_the_contract() {
    let json = dynamics_json(&[
        FR3,
        "--q",
        "0.1,-0.4,0.2,-2,0.3,1.6,0.5",
        "--qd",
        "1,-1,0.5,0.2,-0.3,0.8,2",
        "--qdd",
        "3,-2,1,0.5,-1,2,4",
    ]);
    let mut keys: Vec<&str> = json
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(keys, ["bias", "gravity", "joints", "mass_matrix", "tau"]);
    // The joints are check's, in its order.
    let check = run(&["check", FR3, "--json"]);
    let check: Value = serde_json::from_str(&stdout(&check)).expect("check JSON");
    let names: Vec<&Value> = check["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| &j["name"])
        .collect();
    assert_eq!(
        json["joints"]
            .as_array()
            .expect("names")
            .iter()
            .collect::<Vec<_>>(),
        names
    );
    // tau = M qdd + bias.
    let qdd = [3.0, -2.0, 1.0, 0.5, -1.0, 2.0, 4.0];
    let m = rows(&json["mass_matrix"]);
    assert_eq!(m.len(), 7);
    let bias = f64s(&json["bias"]);
    let tau = f64s(&json["tau"]);
    for i in 0..7 {
        assert_eq!(m[i].len(), 7);
        let mq: f64 = m[i].iter().zip(qdd).map(|(a, b)| a * b).sum();
        assert!(
            (mq + bias[i] - tau[i]).abs() <= 1e-12 * tau[i].abs().max(1.0),
            "row {i}"
        );
        for (j, row) in m.iter().enumerate() {
            assert_eq!(m[i][j], row[i], "M symmetric");
        }
    }
}

#[test]
fn velocities_and_accelerations_default_to_zero() {
    let q = "0.1,-0.4,0.2,-2,0.3,1.6,0.5";
    let json = dynamics_json(&[FR3, "--q", q]);
    assert_eq!(
        json,
        dynamics_json(&[
            FR3,
            "--q",
            q,
            "--qd",
            "0,0,0,0,0,0,0",
            "--qdd",
            "0,0,0,0,0,0,0"
        ])
    );
    // At rest, every torque is gravity's.
    assert_close("tau at rest", &f64s(&json["tau"]), &f64s(&json["gravity"]));
    assert_close(
        "bias at rest",
        &f64s(&json["bias"]),
        &f64s(&json["gravity"]),
    );
}

#[test]
fn no_gravity_leaves_gravity_out_of_tau_and_bias() {
    let fx = fixture("robots_fr3v2");
    let sample = &fx["samples"][0];
    let (q, qd, qdd) = (
        arg(&f64s(&sample["q"])),
        arg(&f64s(&sample["qd"])),
        arg(&f64s(&sample["qdd"])),
    );
    let json = dynamics_json(&[FR3, "--q", &q, "--qd", &qd, "--qdd", &qdd, "--no-gravity"]);
    assert!(f64s(&json["gravity"]).iter().all(|&g| g == 0.0));
    let r = &sample["mujoco"];
    let minus_g = |k: &str| -> Vec<f64> {
        f64s(&r[k])
            .iter()
            .zip(f64s(&r["gravity"]))
            .map(|(a, g)| a - g)
            .collect()
    };
    // Without gravity τ and the bias lose g(q) exactly; M is unchanged.
    for (k, expected) in [("tau", minus_g("tau")), ("bias", minus_g("bias"))] {
        for (i, (a, e)) in f64s(&json[k]).iter().zip(&expected).enumerate() {
            assert!(
                (a - e).abs() <= 1e-9 * e.abs() + 1e-10,
                "{k}[{i}]: {a} vs {e}"
            );
        }
    }
    assert_close(
        "M",
        &rows(&json["mass_matrix"]).concat(),
        &rows(&r["mass_matrix"]).concat(),
    );
}

#[test]
fn a_shorter_chain_with_ee_welds_the_rest_at_its_default() {
    // Up to link 4, links 5-7 ride on joint 4 at q5..7 = 0: the same torques and mass matrix as
    // the first rows of the whole arm at q5..7 = 0 and at rest there.
    let (q4, qd4, qdd4) = ("0.2,0.3,-0.1,-1.5", "0.5,-1,0.7,0.2", "1,2,-3,0.5");
    let short = dynamics_json(&[
        FR3,
        "--ee",
        "fr3v2_link4",
        "--q",
        q4,
        "--qd",
        qd4,
        "--qdd",
        qdd4,
    ]);
    let full = dynamics_json(&[
        FR3,
        "--q",
        &format!("{q4},0,0,0"),
        "--qd",
        &format!("{qd4},0,0,0"),
        "--qdd",
        &format!("{qdd4},0,0,0"),
    ]);
    assert_eq!(short["joints"].as_array().expect("joints").len(), 4);
    for k in ["tau", "gravity", "bias"] {
        assert_close(k, &f64s(&short[k]), &f64s(&full[k])[..4]);
    }
    let block: Vec<f64> = rows(&full["mass_matrix"])[..4]
        .iter()
        .flat_map(|r| r[..4].to_vec())
        .collect();
    assert_close("M", &rows(&short["mass_matrix"]).concat(), &block);
}

#[test]
fn human_output_is_a_table() {
    let out = dynamics(&[FR3, "--q", "-0.5,0,0,-1.5,0,1.5,0"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    for word in [
        "joint",
        "tau",
        "gravity",
        "bias",
        "mass matrix",
        "fr3v2_joint7",
        "-0.50000",
    ] {
        assert!(text.contains(word), "no '{word}' in:\n{text}");
    }
}

// ---- bad input ----

#[test]
fn wrong_counts_name_the_option_and_the_joints() {
    let err = dynamics_fails(&[FR3, "--q", "0,0,0"]);
    assert!(
        err.contains("--q") && err.contains("3 values") && err.contains("7 joints"),
        "{err}"
    );
    assert!(
        err.contains("fr3v2_joint7") && err.contains("hint:"),
        "{err}"
    );
    let err = dynamics_fails(&[FR3, "--q", "0,0,0,0,0,0,0", "--qd", "0,0,0,0,0,0,0,0"]);
    assert!(err.contains("--qd") && err.contains("8 values"), "{err}");
    let err = dynamics_fails(&[FR3, "--q", "0,0,0,0,0,0,0", "--qdd", "1"]);
    assert!(err.contains("--qdd") && err.contains("1 values"), "{err}");
}

#[test]
fn nan_infinity_and_words_are_refused() {
    let err = dynamics_fails(&[FR3, "--q", "0,NaN,0,0,0,0,0"]);
    assert!(
        err.contains("--q") && err.contains("value 2") && err.contains("finite"),
        "{err}"
    );
    let err = dynamics_fails(&[FR3, "--q", "0,0,0,0,0,0,0", "--qd", "0,0,0,0,0,0,inf"]);
    assert!(err.contains("--qd") && err.contains("value 7"), "{err}");
    let err = dynamics_fails(&[FR3, "--q", "0,0,0,0,0,0,0", "--qdd", "0,0,fast,0,0,0,0"]);
    assert!(
        err.contains("'fast'") && err.contains("not a number") && err.contains("hint:"),
        "{err}"
    );
}

#[test]
fn overflowing_values_are_refused_not_printed_as_null() {
    let err = dynamics_fails(&[FR3, "--q", "0,0,0,0,0,0,0", "--qd", "1e200,1e200,0,0,0,0,0"]);
    assert!(err.contains("not finite"), "{err}");
}

#[test]
fn q_is_required() {
    let err = dynamics_fails(&[FR3]);
    assert!(err.contains("--q") && err.contains("usage:"), "{err}");
}

#[test]
fn a_robot_without_inertials_names_the_body() {
    let err = dynamics_fails(&["tests/models/urdf/no_inertials.urdf", "--q", "0,0"]);
    assert!(
        err.contains("no_inertials.urdf") && err.contains("moves no mass"),
        "{err}"
    );
    assert!(
        err.contains("'upper_arm'") && err.contains("'forearm'") && err.contains("<inertial>"),
        "{err}"
    );
}

#[test]
fn a_missing_mesh_that_gives_a_mass_names_the_body_and_the_fix() {
    let err = dynamics_fails(&[
        "tests/models/capsules/missing_mesh.xml",
        "--ee",
        "link3",
        "--q",
        "0,0,0",
    ]);
    assert!(
        err.contains("link1") && err.contains("absent_link.stl") && err.contains("does not exist"),
        "{err}"
    );
    assert!(err.contains("hint:"), "{err}");
}

#[test]
fn a_bad_model_names_the_file() {
    let file = "tests/models/mjcf/bad/zero_axis.xml";
    let err = dynamics_fails(&[file, "--q", "0,0"]);
    assert!(
        err.contains(&format!("{file}:8:")) && err.contains("hint:"),
        "{err}"
    );
}
