//! Forward kinematics against independent references.
//!
//! The fixtures in `tests/fixtures/fk/*.json` are computed by MuJoCo (MJCF) and Pinocchio (URDF)
//! with `tests/fixtures/make_fixtures.py` (see its header for the command and versions). For each
//! one this test loads the model, builds the chain to the fixture's end-effector and checks the
//! joint names, the space-frame screw axes `[v; ω]` and `T_home` at q = 0, and the PoE forward
//! kinematics of every sampled configuration, all to 1e-9 (max abs element error).
//!
//! q is MuJoCo's `qpos` (a body turns by `qpos − ref` from its modelled pose) and "q = 0" means
//! `qpos = 0`, not `qpos = ref`.
//!
//! Fixtures of models read in place from `../shared` (MuJoCo Menagerie) are skipped, with a
//! message, when that folder is absent.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::path::{Path, PathBuf};

use nalgebra::{Matrix4, Vector6};
use serde::Deserialize;
use trajopt::kinematics::{self, Chain};
use trajopt::model;

const TOL: f64 = 1e-9;

#[derive(Debug, Deserialize)]
struct Fixture {
    /// Model path relative to the repo root (`../shared/...` for models read in place).
    model: String,
    source: String,
    ee: String,
    joints: Vec<String>,
    screw_axes: Vec<[f64; 6]>,
    t_home: [[f64; 4]; 4],
    samples: Vec<Sample>,
    #[serde(default)]
    keyframes: Vec<KeyframeSample>,
}

#[derive(Debug, Deserialize)]
struct Sample {
    q: Vec<f64>,
    matrix: [[f64; 4]; 4],
}

#[derive(Debug, Deserialize)]
struct KeyframeSample {
    name: String,
    q: Vec<f64>,
    matrix: [[f64; 4]; 4],
}

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn matrix4(rows: &[[f64; 4]; 4]) -> Matrix4<f64> {
    Matrix4::from_fn(|i, j| rows[i][j])
}

fn max_abs_diff4(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

fn max_abs_diff6(a: &Vector6<f64>, b: &[f64; 6]) -> f64 {
    (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// Fixture files `tests/fixtures/fk/<prefix>*.json`, sorted.
fn fixture_files(prefix: &str) -> Vec<PathBuf> {
    let dir = manifest_dir().join("tests/fixtures/fk");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| {
            p.extension().is_some_and(|e| e == "json")
                && p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with(prefix))
        })
        .collect();
    files.sort();
    files
}

fn read_fixture(path: &Path) -> Fixture {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("bad fixture {}: {e}", path.display()))
}

/// Outcome of checking one fixture.
enum Outcome {
    /// Worst error over screw axes, T_home, samples and keyframes.
    Passed(f64),
    Skipped,
}

/// The mismatches of one fixture and the worst error seen.
#[derive(Default)]
struct Findings {
    problems: Vec<String>,
    worst: f64,
}

impl Findings {
    /// Records an error: the worst so far, and a problem described by `what` if over [`TOL`].
    fn error(&mut self, err: f64, what: impl FnOnce(f64) -> String) {
        self.worst = self.worst.max(err);
        if err > TOL {
            self.problems.push(what(err));
        }
    }
}

/// Keyframes (MJCF `<key>`): the loader's qpos for the chain joints, and their FK.
fn check_keyframes(model: &model::RobotModel, chain: &Chain, fx: &Fixture, found: &mut Findings) {
    for key in &fx.keyframes {
        let Some(kf) = model.keyframes.iter().find(|k| k.name == key.name) else {
            found.problems.push(format!(
                "keyframe '{}' missing from the loaded model",
                key.name
            ));
            continue;
        };
        let mut q = Vec::with_capacity(fx.joints.len());
        for joint in &fx.joints {
            match kf.qpos.iter().find(|(n, _)| n == joint) {
                Some((_, v)) => q.push(*v),
                None => {
                    found
                        .problems
                        .push(format!("keyframe '{}' has no qpos for {joint}", key.name));
                    q.push(f64::NAN);
                }
            }
        }
        let qerr = q
            .iter()
            .zip(&key.q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if qerr.is_nan() || qerr > 1e-12 {
            found.problems.push(format!(
                "keyframe '{}' qpos {q:?}, expected {:?}",
                key.name, key.q
            ));
            continue;
        }
        let got = kinematics::fk(chain, &q[..]).to_homogeneous();
        found.error(max_abs_diff4(&got, &matrix4(&key.matrix)), |err| {
            format!("keyframe '{}': FK off by {err:.3e}", key.name)
        });
    }
}

/// Checks one fixture; `Err` describes every mismatch found.
fn check_fixture(file: &Path) -> Result<Outcome, String> {
    let fx = read_fixture(file);
    let label = file.file_stem().unwrap().to_string_lossy().into_owned();
    let model_path = manifest_dir().join(&fx.model);
    if fx.model.starts_with("../shared") && !model_path.exists() {
        eprintln!("skipping {label} ({}): ../shared not found", fx.model);
        return Ok(Outcome::Skipped);
    }

    let model =
        model::load(&model_path).map_err(|e| format!("{label}: cannot load {}: {e}", fx.model))?;
    let chain = Chain::from_model(&model, Some(fx.ee.as_str()))
        .map_err(|e| format!("{label}: cannot build the chain to '{}': {e}", fx.ee))?;

    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<&str> = fx.joints.iter().map(String::as_str).collect();
    if names != expected {
        return Err(format!(
            "{label}: chain joints {names:?}, expected {expected:?}"
        ));
    }

    let mut found = Findings::default();
    let screws = chain.screw_axes();
    if screws.len() != fx.screw_axes.len() {
        return Err(format!(
            "{label}: {} screw axes, expected {}",
            screws.len(),
            fx.screw_axes.len()
        ));
    }
    for (i, (got, want)) in screws.iter().zip(&fx.screw_axes).enumerate() {
        found.error(max_abs_diff6(got, want), |err| {
            format!(
                "screw axis {i} ({}): got {:?}, expected {want:?} (error {err:.3e})",
                fx.joints[i],
                got.as_slice()
            )
        });
    }
    let home = chain.home().to_homogeneous();
    found.error(max_abs_diff4(&home, &matrix4(&fx.t_home)), |err| {
        format!("T_home off by {err:.3e}: got {home}")
    });
    for (k, s) in fx.samples.iter().enumerate() {
        let got = kinematics::fk(&chain, &s.q[..]).to_homogeneous();
        found.error(max_abs_diff4(&got, &matrix4(&s.matrix)), |err| {
            format!("sample {k} q = {:?}: FK off by {err:.3e}", s.q)
        });
    }
    check_keyframes(&model, &chain, &fx, &mut found);
    let Findings { problems, worst } = found;

    println!(
        "{label:32} {:<16} ee {:24} {} joints, {} samples: worst error {worst:.3e}",
        fx.source,
        fx.ee,
        fx.joints.len(),
        fx.samples.len()
    );
    if problems.is_empty() {
        Ok(Outcome::Passed(worst))
    } else {
        Err(format!(
            "{label} ({}):\n    {}",
            fx.model,
            problems.join("\n    ")
        ))
    }
}

/// Checks every fixture of a family; fails listing all failing fixtures.
fn check_family(prefix: &str, min_fixtures: usize) {
    let files = fixture_files(prefix);
    assert!(
        files.len() >= min_fixtures,
        "expected at least {min_fixtures} fixtures tests/fixtures/fk/{prefix}*.json, found {}",
        files.len()
    );
    let mut failures = Vec::new();
    let (mut passed, mut skipped) = (0, 0);
    let mut worst = 0.0_f64;
    for file in &files {
        match check_fixture(file) {
            Ok(Outcome::Passed(err)) => {
                passed += 1;
                worst = worst.max(err);
            }
            Ok(Outcome::Skipped) => skipped += 1,
            Err(e) => failures.push(e),
        }
    }
    println!(
        "{prefix}* fixtures: {passed} ok, {} bad, {skipped} skipped; worst error of the good ones {worst:.3e}",
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {} '{prefix}' fixtures failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

/// MuJoCo Menagerie arms, read in place from ../shared/robots/menagerie.
#[test]
fn fk_matches_mujoco_for_menagerie_arms() {
    check_family("menagerie_", 4);
}

/// The project's own robots (robots/*.xml).
#[test]
fn fk_matches_mujoco_for_project_robots() {
    check_family("robots_", 2);
}

/// The hand-written MJCF feature models (tests/models/mjcf/*.xml).
#[test]
fn fk_matches_mujoco_for_handwritten_mjcf() {
    check_family("mjcf_", 13);
}

/// URDF arms from example-robot-data (tests/fixtures/urdf/*.urdf), references by Pinocchio.
#[test]
fn fk_matches_pinocchio_for_urdf_arms() {
    check_family("urdf_", 5);
}

/// robots/fr3v2.xml reproduces the original example's screw axes and T_home exactly
/// (shared/reference/000_65e7ee496bd2083f.txt), to 1e-12.
#[test]
fn fr3v2_matches_the_original_example() {
    let (d1, d3, a4, d5, d7, d_ee) = (0.333, 0.316, 0.0825, 0.384, 0.088, 0.107);
    let z35 = d1 + d3;
    let z567 = d1 + d3 + d5;
    let expected_screws: [[f64; 6]; 7] = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [-d1, 0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [z35, 0.0, -a4, 0.0, -1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [z567, 0.0, 0.0, 0.0, -1.0, 0.0],
        [0.0, d7, 0.0, 0.0, 0.0, -1.0],
    ];
    let expected_home = Matrix4::new(
        1.0,
        0.0,
        0.0,
        d7, //
        0.0,
        -1.0,
        0.0,
        0.0, //
        0.0,
        0.0,
        -1.0,
        z567 - d_ee, //
        0.0,
        0.0,
        0.0,
        1.0,
    );

    let path = manifest_dir().join("robots/fr3v2.xml");
    let model = model::load(&path).unwrap_or_else(|e| panic!("cannot load robots/fr3v2.xml: {e}"));
    for ee in [Some("fr3v2_link8")] {
        let chain = Chain::from_model(&model, ee)
            .unwrap_or_else(|e| panic!("cannot build the FR3 v2 chain (ee {ee:?}): {e}"));
        let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
        let expected_names: Vec<String> = (1..=7).map(|i| format!("fr3v2_joint{i}")).collect();
        assert_eq!(names, expected_names, "ee {ee:?}");
        assert_eq!(chain.screw_axes().len(), 7);
        for (i, (got, want)) in chain.screw_axes().iter().zip(&expected_screws).enumerate() {
            let err = max_abs_diff6(got, want);
            assert!(
                err < 1e-12,
                "screw axis {}: got {:?}, expected {want:?} (error {err:.3e})",
                i + 1,
                got.as_slice()
            );
        }
        let home = chain.home().to_homogeneous();
        let err = max_abs_diff4(&home, &expected_home);
        assert!(err < 1e-12, "T_home off by {err:.3e}: got {home}");
        // q = 0 gives T_home.
        let at_zero = kinematics::fk(&chain, &[0.0; 7][..]).to_homogeneous();
        assert!(
            max_abs_diff4(&at_zero, &expected_home) < 1e-12,
            "fk(0) = {at_zero}"
        );
    }

    // The home keyframe, exactly as the example's q_home (its FK is checked in the fixture test).
    let home_key = model
        .keyframes
        .iter()
        .find(|k| k.name == "home")
        .expect("robots/fr3v2.xml has a 'home' keyframe");
    let expected_q = [
        0.0,
        0.0,
        0.0,
        -std::f64::consts::FRAC_PI_2,
        0.0,
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::FRAC_PI_4,
    ];
    let q: Vec<f64> = home_key.qpos.iter().map(|(_, v)| *v).collect();
    assert_eq!(q.len(), 7, "home keyframe qpos {:?}", home_key.qpos);
    for (got, want) in q.iter().zip(&expected_q) {
        assert!((got - want).abs() < 1e-15, "home qpos {q:?}");
    }
}

/// robots/ur5e.xml is UR's published standard DH table: its PoE forward kinematics equals the DH
/// product Π Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ) at q = 0 and at pseudo-random configurations, to 1e-12,
/// and it carries the published limits, efforts and masses.
#[test]
fn ur5e_matches_the_published_dh_table() {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    use std::f64::consts::{FRAC_PI_2, PI};
    // (a, d, alpha) per joint.
    let dh = [
        (0.0, 0.1625, FRAC_PI_2),
        (-0.425, 0.0, 0.0),
        (-0.3922, 0.0, 0.0),
        (0.0, 0.1333, FRAC_PI_2),
        (0.0, 0.0997, -FRAC_PI_2),
        (0.0, 0.0996, 0.0),
    ];
    let dh_fk = |q: &[f64]| {
        let mut t = Isometry3::identity();
        for (&(a, d, alpha), &theta) in dh.iter().zip(q) {
            t *=
                Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta),
                ) * Isometry3::from_parts(Translation3::new(a, 0.0, d), UnitQuaternion::identity())
                    * Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha),
                    );
        }
        t.to_homogeneous()
    };
    let path = manifest_dir().join("robots/ur5e.xml");
    let model = model::load(&path).unwrap_or_else(|e| panic!("cannot load robots/ur5e.xml: {e}"));
    let chain = Chain::from_model(&model, None).expect("the flange is the unique leaf");
    assert_eq!(chain.ee_name(), "flange");
    assert_eq!(chain.dof(), 6);
    let mut state = 12345_u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut configs = vec![vec![0.0; 6]];
    for _ in 0..20 {
        configs.push((0..6).map(|_| (2.0 * next() - 1.0) * 2.0 * PI).collect());
    }
    for q in &configs {
        let err = max_abs_diff4(&kinematics::fk(&chain, q).to_homogeneous(), &dh_fk(q));
        assert!(err < 1e-12, "q {q:?}: PoE vs DH {err:.3e}");
    }
    let efforts: Vec<f64> = chain.joints().iter().map(|j| j.effort.unwrap()).collect();
    assert_eq!(efforts, [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]);
    for j in chain.joints() {
        let [lo, hi] = j.limits.unwrap();
        assert!(
            (lo + 2.0 * PI).abs() < 1e-12 && (hi - 2.0 * PI).abs() < 1e-12,
            "{}",
            j.name
        );
    }
    let masses: Vec<f64> = chain
        .links()
        .iter()
        .filter(|l| l.n_joints > 0)
        .filter_map(|l| model.bodies[l.body].inertial.as_ref().map(|i| i.mass))
        .collect();
    assert_eq!(masses, [3.761, 8.058, 2.846, 1.37, 1.3, 0.365]);
    assert!(model.keyframes.iter().any(|k| k.name == "home"));
}
