//! JSON shapes shared by the subcommands' `--json` output. Every `--json` prints JSON Lines: one
//! compact object per line (per problem, run, configuration or benchmark), so that a file of
//! several commands' output reads with `pandas.read_json(path, lines=True)` or `jq -c`. Objects
//! are serialised from structs, whose field order is the key order.

use nalgebra::Isometry3;
use serde::Serialize;

use trajopt::kinematics::so3;

/// A pose as printed by `fk --json`.
#[derive(Serialize)]
pub struct PoseJson {
    pub position: [f64; 3],
    pub quaternion_wxyz: [f64; 4],
    pub matrix: [[f64; 4]; 4],
}

impl PoseJson {
    pub fn new(pose: &Isometry3<f64>) -> Self {
        let m = pose.to_homogeneous();
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let q = so3::quaternion_from_matrix(&r);
        let t = pose.translation.vector;
        PoseJson {
            position: [t.x, t.y, t.z],
            quaternion_wxyz: [q.w, q.i, q.j, q.k],
            matrix: matrix4(&m),
        }
    }
}

/// A 4×4 matrix as nested rows.
pub fn matrix4(m: &nalgebra::Matrix4<f64>) -> [[f64; 4]; 4] {
    let mut rows = [[0.0; 4]; 4];
    for (i, row) in rows.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = m[(i, j)];
        }
    }
    rows
}

/// One compact JSON line (no newline) of a value made only of finite numbers (serde_json writes
/// NaN and ∞ as `null`; callers make sure there are none).
pub fn line<T: Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// The `--json` line of a problem of a batch (`solve A B …`, `sweep`) that could not be run: the
/// first keys of summary.json that it has, then the error.
#[derive(Serialize)]
pub struct BadInputLine {
    pub problem_file: String,
    pub status: &'static str,
    pub error: String,
}

impl BadInputLine {
    pub fn new(problem_file: &std::path::Path, error: &super::CliError) -> Self {
        BadInputLine {
            problem_file: problem_file.display().to_string(),
            status: "bad_input",
            error: error.to_string(),
        }
    }
}
