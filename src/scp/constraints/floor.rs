//! Floor: the end-effector stays above a height, `z ≥ floor` ⇒ `g = floor − z_ee`.

use crate::kinematics::point_jacobian;

use super::PointKinematics;

/// `g = z − z_ee(q)` with `z` the floor height plus the solver's margin (m).
#[derive(Clone, Debug)]
pub struct Floor {
    pub z: f64,
}

impl Floor {
    pub fn value(&self, at: &PointKinematics) -> f64 {
        self.z - at.frames.ee.translation.vector.z
    }

    pub fn gradient(&self, at: &PointKinematics, grad_q: &mut [f64]) {
        let p = at.frames.ee.translation.vector;
        let jac = point_jacobian(&at.frames, grad_q.len(), &p);
        for (j, g) in grad_q.iter_mut().enumerate() {
            *g = -jac[(2, j)];
        }
    }
}
