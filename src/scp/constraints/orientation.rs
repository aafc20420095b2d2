//! Orientation window: `θ(q) = |log(R_targetᵀ R_ee(q))| ≤ θ_max`.
//!
//! With (w, v) the unit quaternion of the error `R_targetᵀ R` (sign chosen so that w ≥ 0), the
//! vector `u = 2v` has length `2 sin(θ/2)`, which grows with θ over [0, π]. The constraint is
//!
//! ```text
//! g(q) = |u(q)| − 2 sin(θ_max/2)   ≈ θ − θ_max near the bound (d|u|/dθ = cos(θ/2)).
//! ```
//!
//! A window is a ball around the target, and a small one is sharply curved: the boundary of a
//! 5° window bends at 1/θ_max ≈ 11 rad⁻¹. A tangent plane of any scalar form of it (the angle,
//! its cosine) lets every step that slides along the boundary overshoot it by that curvature,
//! so the subproblem keeps the ball itself, the cone `|ū + J_u δq| ≤ 2 sin(θ_max/2)`
//! ([`OrientationWindow::vector`]); only u's own, mild, nonlinearity is left.
//!
//! With dR/dqⱼ = \[ωⱼ\]× R (ωⱼ the angular part of the j-th space-Jacobian column), the error
//! moves as `[ω'ⱼ]× R_targetᵀ R` with `ω'ⱼ = R_targetᵀ ωⱼ`, so the quaternion moves as
//! `½ (0, ω'ⱼ) ⊗ (w, v)` and `∂u/∂qⱼ = w ω'ⱼ + ω'ⱼ × v`.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::problem::{self, Problem};

use super::{Gradient, PathConstraint, PointKinematics};

#[derive(Clone, Debug)]
pub struct OrientationWindow {
    /// Index of the window in the problem.
    pub window: usize,
    /// The target's inverse, as a quaternion and as the matrix R_targetᵀ.
    from_target: UnitQuaternion<f64>,
    to_target: Matrix3<f64>,
    /// 2 sin(θ/2), for θ the bound minus the solver's angle margin: the bound on |u|.
    radius: f64,
}

impl OrientationWindow {
    pub fn new(window: usize, spec: &problem::OrientationWindow, margin: f64) -> Self {
        let angle = (spec.max_angle - margin).clamp(1e-6, std::f64::consts::PI - 1e-6);
        OrientationWindow {
            window,
            from_target: spec.target.inverse(),
            to_target: spec.target.inverse().to_rotation_matrix().into_inner(),
            radius: 2.0 * (angle / 2.0).sin(),
        }
    }

    /// The error quaternion's (w, v), with w ≥ 0.
    fn error(&self, at: &PointKinematics) -> (f64, Vector3<f64>) {
        let error = self.from_target * at.ee_orientation();
        let sign = if error.w < 0.0 { -1.0 } else { 1.0 };
        (sign * error.w, sign * error.imag())
    }

    /// u = 2v: the window is |u| ≤ `radius`.
    fn vector(&self, at: &PointKinematics) -> Vector3<f64> {
        2.0 * self.error(at).1
    }

    /// Overwrites `columns` (one per joint) with ∂u/∂qⱼ.
    fn vector_jacobian(&self, at: &PointKinematics, columns: &mut [Vector3<f64>]) {
        let (w, v) = self.error(at);
        for (column, twist) in columns.iter_mut().zip(at.twists()) {
            let omega = self.to_target * twist.fixed_rows::<3>(3);
            *column = w * omega + omega.cross(&v);
        }
    }
}

impl PathConstraint for OrientationWindow {
    fn value(&self, at: &PointKinematics) -> f64 {
        self.vector(at).norm() - self.radius
    }

    /// ∂g/∂qⱼ = û · ∂u/∂qⱼ = w ω'ⱼ · v̂ (ω'ⱼ × v is normal to v); 0 at the target, where |u|
    /// has its kink.
    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        grad.qd.fill(0.0);
        let (w, v) = self.error(at);
        let length = v.norm();
        for (g, twist) in grad.q.iter_mut().zip(at.twists()) {
            *g = if length == 0.0 {
                0.0
            } else {
                w * (self.to_target * twist.fixed_rows::<3>(3)).dot(&v) / length
            };
        }
    }

    fn describe(&self, problem: &Problem) -> String {
        format!(
            "orientation window '{}'",
            problem.orientation_windows[self.window].name
        )
    }

    fn window(&self) -> Option<usize> {
        Some(self.window)
    }

    /// u and ∂u/∂q: the window is the ball |u| ≤ `radius`.
    fn cone(
        &self,
        at: &PointKinematics,
        columns: &mut [Vector3<f64>],
    ) -> Option<(Vector3<f64>, f64)> {
        self.vector_jacobian(at, columns);
        Some((self.vector(at), self.radius))
    }
}
