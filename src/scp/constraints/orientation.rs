//! Orientation window: `θ(q) = |log(R_targetᵀ R_ee(q))| ≤ θ_max`.
//!
//! The angle itself is a norm of the rotation vector: its linearisation is poor near its own
//! kink at θ = 0, and windows of a few degrees live close to it. The solver uses the equivalent
//! smooth form `cos θ ≥ cos θ_max`, i.e. `tr(R_targetᵀ R) ≥ 1 + 2 cos θ_max`, scaled so that near
//! the bound it reads like an angle:
//!
//! ```text
//! g(q) = (1 + 2 cos θ_max − tr(R_targetᵀ R)) / (2 sin θ_max)   ≈ θ − θ_max.
//! ```
//!
//! With dR/dqⱼ = [ωⱼ]× R (ωⱼ the angular part of the j-th space-Jacobian column),
//! `∂ tr(R_targetᵀ R)/∂qⱼ = −ωⱼ · axial(R R_targetᵀ)`, axial(M) = (M₃₂ − M₂₃, M₁₃ − M₃₁, M₂₁ − M₁₂).

use nalgebra::{Matrix3, Vector3};

use crate::problem;

use super::PointKinematics;

#[derive(Clone, Debug)]
pub struct OrientationWindow {
    /// Index of the window in the problem.
    pub window: usize,
    target: Matrix3<f64>,
    /// 1 + 2 cos θ, for θ the bound minus the solver's angle margin.
    trace_bound: f64,
    /// 2 sin θ of the same angle: the scale that makes g read in radians near the bound.
    scale: f64,
}

impl OrientationWindow {
    pub fn new(window: usize, spec: &problem::OrientationWindow, margin: f64) -> Self {
        let angle = (spec.max_angle - margin).clamp(1e-6, std::f64::consts::PI - 1e-6);
        OrientationWindow {
            window,
            target: spec.target.to_rotation_matrix().into_inner(),
            trace_bound: 1.0 + 2.0 * angle.cos(),
            scale: 2.0 * angle.sin(),
        }
    }

    pub fn value(&self, at: &PointKinematics) -> f64 {
        (self.trace_bound - (self.target.transpose() * at.ee_rotation()).trace()) / self.scale
    }

    pub fn gradient(&self, at: &PointKinematics, grad_q: &mut [f64]) {
        let m = at.ee_rotation() * self.target.transpose();
        let axial = Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        );
        for (g, twist) in grad_q.iter_mut().zip(at.twists()) {
            *g = twist.fixed_rows::<3>(3).dot(&axial) / self.scale;
        }
    }
}
