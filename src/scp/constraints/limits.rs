//! Joint-position and joint-velocity limits, one side of one joint each:
//! `g = q_j − q_max` / `g = q_min − q_j`, and `g = q̇_j − q̇_max` / `g = −q̇_max − q̇_j`.
//!
//! They read one coordinate of the point and need no kinematics. The diagonal model's torque
//! limits are no path constraint: its torque is the control, linear between nodes (first-order
//! hold), so the subproblem's node boxes hold it everywhere; other models' are (`torque.rs`).

use crate::problem::Problem;

use super::{Gradient, PathConstraint, PointKinematics};

/// Which bound of a joint quantity a limit is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Side {
    Upper,
    Lower,
}

impl Side {
    /// +1 for the upper bound, −1 for the lower: ∂g/∂(the bounded quantity).
    pub fn sign(self) -> f64 {
        match self {
            Side::Upper => 1.0,
            Side::Lower => -1.0,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Side::Upper => "upper",
            Side::Lower => "lower",
        }
    }
}

/// `q_j ≤ bound` (upper) or `q_j ≥ bound` (lower).
#[derive(Clone, Debug)]
pub struct JointLimit {
    pub joint: usize,
    pub bound: f64,
    pub side: Side,
}

impl PathConstraint for JointLimit {
    #[inline]
    fn value(&self, at: &PointKinematics) -> f64 {
        match self.side {
            Side::Upper => at.q[self.joint] - self.bound,
            Side::Lower => self.bound - at.q[self.joint],
        }
    }

    fn gradient(&self, _at: &PointKinematics, grad: &mut Gradient) {
        grad.q.fill(0.0);
        grad.qd.fill(0.0);
        grad.q[self.joint] = self.side.sign();
    }

    fn describe(&self, problem: &Problem) -> String {
        let name = &problem.chain.joints()[self.joint].name;
        format!("{} limit of joint '{name}'", self.side.name())
    }

    fn joints(&self, _n: usize) -> usize {
        0
    }

    fn single_joint(&self) -> Option<usize> {
        Some(self.joint)
    }
}

/// `q̇_j ≤ max` (upper) or `q̇_j ≥ −max` (lower), with `max` > 0.
#[derive(Clone, Debug)]
pub struct VelocityLimit {
    pub joint: usize,
    pub max: f64,
    pub side: Side,
}

impl PathConstraint for VelocityLimit {
    #[inline]
    fn value(&self, at: &PointKinematics) -> f64 {
        match self.side {
            Side::Upper => at.qd[self.joint] - self.max,
            Side::Lower => -self.max - at.qd[self.joint],
        }
    }

    fn gradient(&self, _at: &PointKinematics, grad: &mut Gradient) {
        grad.q.fill(0.0);
        grad.qd.fill(0.0);
        grad.qd[self.joint] = self.side.sign();
    }

    fn describe(&self, problem: &Problem) -> String {
        let name = &problem.chain.joints()[self.joint].name;
        format!("velocity limit of joint '{name}'")
    }

    fn joints(&self, _n: usize) -> usize {
        0
    }

    fn single_joint(&self) -> Option<usize> {
        Some(self.joint)
    }

    fn velocity_limit(&self) -> Option<&VelocityLimit> {
        Some(self)
    }
}
