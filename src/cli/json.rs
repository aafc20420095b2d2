//! JSON shapes shared by the subcommands' `--json` output.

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

/// Pretty-printed JSON of a value made only of finite numbers (serde_json refuses NaN/∞ by
/// writing `null`; callers make sure there are none).
pub fn to_string<T: Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
