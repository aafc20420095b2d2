//! Floor: the end-effector stays above a height, `z ≥ floor` ⇒ `g = floor − z_ee`.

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
        let n = grad_q.len();
        for (j, g) in grad_q.iter_mut().enumerate() {
            *g = -at.jacobian_column(j, n, &p).z;
        }
    }
}
