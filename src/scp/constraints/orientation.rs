//! Orientation window: `θ(q) = |log(R_targetᵀ R_ee(q))| ≤ θ_max`.
//!
//! With e = log(R_targetᵀ R) and ê = e/θ, the angle's gradient is `∂θ/∂qⱼ = (R ê) · ωⱼ` (ωⱼ the
//! angular part of the j-th space-Jacobian column), because eᵀ J_r⁻¹(e) = eᵀ. At θ = 0 the angle
//! is not differentiable; its gradient is taken as 0 there (the constraint is far from active).

use nalgebra::Matrix3;

use crate::kinematics::so3;
use crate::problem;

use super::PointKinematics;

#[derive(Clone, Debug)]
pub struct OrientationWindow {
    /// Index of the window in the problem.
    pub window: usize,
    target_transpose: Matrix3<f64>,
    /// θ_max minus the solver's angle margin (rad).
    bound: f64,
}

impl OrientationWindow {
    pub fn new(window: usize, spec: &problem::OrientationWindow, margin: f64) -> Self {
        OrientationWindow {
            window,
            target_transpose: spec.target.to_rotation_matrix().into_inner().transpose(),
            bound: spec.max_angle - margin,
        }
    }

    pub fn value(&self, at: &PointKinematics) -> f64 {
        so3::angle(&(self.target_transpose * at.ee_rotation())) - self.bound
    }

    pub fn gradient(&self, at: &PointKinematics, grad_q: &mut [f64]) {
        let r = at.ee_rotation();
        let e = so3::log(&(self.target_transpose * r));
        let theta = e.norm();
        if theta < 1e-12 {
            grad_q.iter_mut().for_each(|g| *g = 0.0);
            return;
        }
        let direction = r * (e / theta);
        for (g, twist) in grad_q.iter_mut().zip(&at.frames.twists) {
            *g = direction.dot(&twist.fixed_rows::<3>(3));
        }
    }
}
