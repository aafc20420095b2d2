//! Workspace box: the end-effector stays inside an axis-aligned box, `min ≤ p_ee ≤ max`, one
//! constraint per face as the floor is one: `g = p_ee,i − (max_i − margin)` for an upper face
//! and `g = (min_i + margin) − p_ee,i` for a lower one, so ∂g/∂qⱼ = ±(Jⱼ p_ee)_i with Jⱼ the
//! j-th column of the end-effector's point Jacobian.

use crate::problem::Problem;

use super::{Gradient, PathConstraint, PointKinematics, Side};

/// One face of the workspace box: `g = ±(p_ee,axis − bound)`, ≤ 0 inside (m); `bound` is the
/// face moved inwards by the solver's margin.
#[derive(Clone, Debug)]
pub struct WorkspaceFace {
    pub axis: usize,
    pub bound: f64,
    pub side: Side,
}

impl PathConstraint for WorkspaceFace {
    fn value(&self, at: &PointKinematics) -> f64 {
        self.side.sign() * (at.frames.ee.translation.vector[self.axis] - self.bound)
    }

    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        grad.qd.fill(0.0);
        let p = at.frames.ee.translation.vector;
        let n = grad.q.len();
        for (j, g) in grad.q.iter_mut().enumerate() {
            *g = self.side.sign() * at.jacobian_column(j, n, &p)[self.axis];
        }
    }

    fn describe(&self, _problem: &Problem) -> String {
        let side = match self.side {
            Side::Upper => "max",
            Side::Lower => "min",
        };
        format!("workspace {side} {}", ["x", "y", "z"][self.axis])
    }
}
