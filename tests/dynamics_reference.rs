//! Rigid-body dynamics against MuJoCo and Pinocchio.
//!
//! The fixtures in `tests/fixtures/dynamics/*.json` are computed by MuJoCo (MJCF: `mj_inverse`,
//! `mj_fullM`, `qfrc_bias`) and Pinocchio (`rnea`, `crba`, `computeGeneralizedGravity`,
//! `nonLinearEffects`, `computeRNEADerivatives`) with `tests/fixtures/make_dynamics_fixtures.py`
//! (its header gives the command, the versions and the exact semantics, including how bodies off
//! the chain are welded). For every fixture this test loads the model as `trajopt dynamics` does,
//! and checks at each seeded state (q within the limits, q̇, q̈) τ, M, g, the bias τ(q, q̇, 0),
//! ∂τ/∂q and ∂τ/∂q̇ (Pinocchio's) from both the fused call and the single algorithms, and that
//! forward dynamics returns q̈ from the reference τ.
//!
//! Agreement: |trajopt − reference| ≤ 1e-9 |reference| + 1e-12 (SI units; the floor covers
//! entries that are zero but for rounding, such as a vertical joint's gravity torque). q̈ from
//! forward dynamics: ≤ 1e-8 (|q̈| + 1), M⁻¹ amplifying the rounding of τ.
//!
//! One exception, `mjcf_dynamics_meshes`: MuJoCo stores a mesh's unit-density inertia (~1e-7)
//! as principal moments found by a Jacobi iteration that stops once the off-diagonal entries are
//! below 1e-12 in absolute terms, so its masses carry that residual (up to ~2e-10 N·m here, for a
//! mesh read in a turned `refquat` frame); trajopt keeps the exact tensor. Its floor is 1e-9.
//!
//! Models read in place from `../shared` (MuJoCo Menagerie; `TRAJOPT_SHARED` names another
//! folder, e.g. from a git worktree) are skipped, with a message, when that folder is absent.
//! `cargo test --release --test dynamics_reference -- --nocapture` prints the worst differences.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use serde::Deserialize;
use trajopt::dynamics::{self, Data, Model};
use trajopt::kinematics::Chain;
use trajopt::model;

const RTOL: f64 = 1e-9;
const ATOL: f64 = 1e-12;
/// The floor for masses from meshes (see the module docs).
const MESH_ATOL: f64 = 1e-9;

#[derive(Debug, Deserialize)]
struct Fixture {
    model: String,
    source: String,
    ee: String,
    joints: Vec<String>,
    gravity: [f64; 3],
    armature: Vec<f64>,
    damping: Vec<f64>,
    samples: Vec<Sample>,
}

#[derive(Debug, Deserialize)]
struct Sample {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    mujoco: Option<Values>,
    pinocchio: Values,
}

#[derive(Debug, Deserialize)]
struct Values {
    tau: Vec<f64>,
    mass_matrix: Vec<Vec<f64>>,
    gravity: Vec<f64>,
    bias: Vec<f64>,
    dtau_dq: Option<Vec<Vec<f64>>>,
    dtau_dqd: Option<Vec<Vec<f64>>>,
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fixture's model path: relative to the repo root, `../shared/` standing for
/// `$TRAJOPT_SHARED` when that is set.
fn model_path(rel: &str) -> PathBuf {
    match (
        rel.strip_prefix("../shared/"),
        std::env::var_os("TRAJOPT_SHARED"),
    ) {
        (Some(inner), Some(shared)) => Path::new(&shared).join(inner),
        _ => repo().join(rel),
    }
}

/// The worst differences of one quantity: relative (entries with |reference| ≥ 1e-6) and
/// absolute; and whether every entry agrees.
#[derive(Clone, Copy, Default)]
struct Worst {
    rel: f64,
    abs: f64,
}

impl Worst {
    fn add(&mut self, what: &str, actual: &[f64], expected: &[f64], failures: &mut Vec<String>) {
        assert_eq!(actual.len(), expected.len(), "{what}: sizes");
        let atol = if what.contains("mjcf_dynamics_meshes") {
            MESH_ATOL
        } else {
            ATOL
        };
        for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
            let d = (a - e).abs();
            self.abs = self.abs.max(d);
            if e.abs() >= 1e-6 {
                self.rel = self.rel.max(d / e.abs());
            }
            if d.is_nan() || d > RTOL * e.abs() + atol {
                failures.push(format!("{what}[{i}]: trajopt {a:e}, reference {e:e}"));
            }
        }
    }
}

fn flat(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// Row-major entries of a matrix.
fn entries(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

const QUANTITIES: [&str; 6] = ["tau", "M", "g", "bias", "dtau/dq", "dtau/dqd"];

/// Compares one fixture; returns the worst differences per engine and quantity, or None when
/// the model is absent.
fn compare(path: &Path, failures: &mut Vec<String>) -> Option<(Fixture, [[Worst; 6]; 2])> {
    let text = std::fs::read_to_string(path).expect("fixture readable");
    let fx: Fixture = serde_json::from_str(&text).expect("fixture JSON");
    let label = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("?")
        .to_string();
    let file = model_path(&fx.model);
    if fx.model.starts_with("../shared") && !file.exists() {
        eprintln!("skipping {label} ({}): ../shared not found", fx.model);
        return None;
    }
    let (robot, physics) = model::load_with_physics(&file).unwrap_or_else(|e| panic!("{e}"));
    let chain = Chain::from_model(&robot, Some(&fx.ee)).unwrap_or_else(|e| panic!("{e}"));
    let model = Model::new(&robot, &physics, &chain).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, fx.joints, "{label}: joints");
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
    for (i, (a, e)) in model.armature().iter().zip(&fx.armature).enumerate() {
        assert!(close(*a, *e), "{label}: armature {i}: {a} vs {e}");
    }
    for (i, (a, e)) in model.damping().iter().zip(&fx.damping).enumerate() {
        assert!(close(*a, *e), "{label}: damping {i}: {a} vs {e}");
    }
    for k in 0..3 {
        assert!(close(model.gravity()[k], fx.gravity[k]), "{label}: gravity");
    }
    let n = model.dof();
    let mut worst = [[Worst::default(); 6]; 2];
    let mut data = Data::new(&model);
    let mut single = Data::new(&model);
    for (s, sample) in fx.samples.iter().enumerate() {
        let (q, qd, qdd) = (&sample.q, &sample.qd, &sample.qdd);
        dynamics::rnea_derivatives(&model, &mut data, q, qd, qdd);
        let tau = dynamics::rnea(&model, &mut single, q, qd, qdd)
            .as_slice()
            .to_vec();
        let bias = dynamics::rnea(&model, &mut single, q, qd, &vec![0.0; n])
            .as_slice()
            .to_vec();
        let mass = entries(dynamics::crba(&model, &mut single, q));
        let gravity = dynamics::gravity(&model, &mut single, q)
            .as_slice()
            .to_vec();
        let engines = [
            ("mujoco", sample.mujoco.as_ref()),
            ("pinocchio", Some(&sample.pinocchio)),
        ];
        for (e, (engine, values)) in engines.iter().enumerate() {
            let Some(r) = values else { continue };
            let what = |q: &str| format!("{label} sample {s} {q} vs {engine}");
            let w = &mut worst[e];
            w[0].add(&what("tau (fused)"), data.tau.as_slice(), &r.tau, failures);
            w[0].add(&what("tau (rnea)"), &tau, &r.tau, failures);
            w[1].add(
                &what("M (fused)"),
                &entries(&data.mass_matrix),
                &flat(&r.mass_matrix),
                failures,
            );
            w[1].add(&what("M (crba)"), &mass, &flat(&r.mass_matrix), failures);
            w[2].add(
                &what("g (fused)"),
                data.gravity.as_slice(),
                &r.gravity,
                failures,
            );
            w[2].add(&what("g (gravity)"), &gravity, &r.gravity, failures);
            w[3].add(&what("bias"), &bias, &r.bias, failures);
            if let (Some(dq), Some(dqd)) = (&r.dtau_dq, &r.dtau_dqd) {
                w[4].add(
                    &what("dtau/dq"),
                    &entries(&data.dtau_dq),
                    &flat(dq),
                    failures,
                );
                w[5].add(
                    &what("dtau/dqd"),
                    &entries(&data.dtau_dqd),
                    &flat(dqd),
                    failures,
                );
            }
            // Forward dynamics takes the reference τ back to q̈.
            let back = dynamics::aba(&model, &mut single, q, qd, &r.tau).expect("regular");
            let err = (back - DVector::from_row_slice(qdd)).amax();
            let scale = qdd.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
            if err.is_nan() || err > 1e-8 * scale {
                failures.push(format!("{}: forward dynamics off by {err:e}", what("qdd")));
            }
        }
    }
    Some((fx, worst))
}

#[test]
fn dynamics_match_mujoco_and_pinocchio() {
    let dir = repo().join("tests/fixtures/dynamics");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("fixture folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 19, "fixtures missing in {}", dir.display());
    let mut failures = Vec::new();
    let mut table =
        String::from("worst |trajopt − reference|: relative (entries ≥ 1e-6) / absolute\n");
    table += &format!("{:26} {:9}", "fixture", "engine");
    for q in QUANTITIES {
        table += &format!(" {q:>17}");
    }
    table += "\n";
    let mut compared = 0;
    for path in &files {
        let Some((fx, worst)) = compare(path, &mut failures) else {
            continue;
        };
        compared += 1;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("?");
        for (e, engine) in ["mujoco", "pinocchio"].iter().enumerate() {
            if e == 0 && fx.samples.iter().all(|s| s.mujoco.is_none()) {
                continue;
            }
            table += &format!("{stem:26} {engine:9}");
            for (k, w) in worst[e].iter().enumerate() {
                if e == 0 && k >= 4 {
                    table += &format!(" {:>17}", "-");
                } else {
                    table += &format!(" {:>8.1e}/{:<8.1e}", w.rel, w.abs);
                }
            }
            table += "\n";
        }
        assert!(!fx.source.is_empty());
    }
    eprintln!("{table}");
    assert!(compared >= 15, "only {compared} fixtures compared");
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
