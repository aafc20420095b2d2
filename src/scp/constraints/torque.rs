//! Joint-torque limits of a model whose torque is an output of the motion (the rigid body): one
//! side of one joint each, as a fraction of the limit,
//!
//! ```text
//! g = τ_j(q, q̇, q̈) / τ_max − 1   (upper),   g = −τ_j(q, q̇, q̈) / τ_max − 1   (lower),
//! ```
//!
//! with τ = ID(q, q̇, q̈) the dynamics model's inverse dynamics, evaluated once per point (see
//! [`PointKinematics::set_acceleration`]), and ∂g/∂(q, q̇, q̈) the rows of its derivatives
//! (∂τ/∂q̈ is the mass matrix). Scaled by the limit, joints of 87 and 12 N·m weigh alike in the
//! merit and the CTCS budget. The diagonal model's torque is the control itself: its node boxes
//! hold it exactly and it gets none of these.

use crate::problem::Problem;

use super::{Gradient, PathConstraint, PointKinematics, Side};

/// `τ_j ≤ max` (upper) or `τ_j ≥ −max` (lower), with `max` > 0.
#[derive(Clone, Debug)]
pub struct TorqueLimit {
    pub joint: usize,
    pub max: f64,
    pub side: Side,
}

impl PathConstraint for TorqueLimit {
    fn value(&self, at: &PointKinematics) -> f64 {
        self.side.sign() * at.torque(self.joint) / self.max - 1.0
    }

    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        let c = self.side.sign() / self.max;
        let j = self.joint;
        let done = at.with_torque_derivatives(|d| {
            for i in 0..grad.q.len() {
                grad.q[i] = c * d.dq[(j, i)];
                grad.qd[i] = c * d.dqd[(j, i)];
                grad.qdd[i] = c * d.dqdd[(j, i)];
            }
        });
        if done.is_none() {
            grad.q.fill(f64::NAN);
            grad.qd.fill(f64::NAN);
            grad.qdd.fill(f64::NAN);
        }
    }

    fn describe(&self, problem: &Problem) -> String {
        let name = &problem.chain.joints()[self.joint].name;
        format!("torque limit of joint '{name}'")
    }
}
