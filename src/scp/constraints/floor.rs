//! Floor: the end-effector stays above a height, `z ≥ floor` ⇒ `g = floor − z_ee`.

use crate::problem::Problem;

use super::{Gradient, PathConstraint, PointKinematics};

/// `g = z − z_ee(q)` with `z` the floor height plus the solver's margin (m).
#[derive(Clone, Debug)]
pub struct Floor {
    pub z: f64,
}

impl PathConstraint for Floor {
    fn value(&self, at: &PointKinematics) -> f64 {
        self.z - at.frames.ee.translation.vector.z
    }

    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        grad.qd.fill(0.0);
        let p = at.frames.ee.translation.vector;
        let n = grad.q.len();
        for (j, g) in grad.q.iter_mut().enumerate() {
            *g = -at.jacobian_column(j, n, &p).z;
        }
    }

    fn describe(&self, _problem: &Problem) -> String {
        "floor".into()
    }
}
