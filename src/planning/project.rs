//! Projection of a configuration into the orientation windows a [`Checker`] enforces, as
//! constrained sampling planners do (CBiRRT, Berenson et al. 2009): a random configuration
//! almost never meets a window, its projection usually does.
//!
//! # The step
//!
//! For a window with target T, the angle is `f(q) = |w|` with `w = log(R(q) Tᵀ)` (space frame).
//! A joint change dq turns the end-effector by `J_ω dq` (the space angular Jacobian), so
//! `R Tᵀ ← exp([J_ω dq]×) R Tᵀ` and `w ← w + J_l⁻¹(w) J_ω dq`; since `ŵᵀ J_l⁻¹(w) = ŵᵀ`
//! (w is a fixed vector of J_l⁻¹ and of its transpose), the gradient is exactly
//! `∇f = J_ωᵀ ŵ`. The step to the aim `f = a*` is the minimum-norm Newton step of that scalar
//! equation, `dq = −(f − a*) ∇f / |∇f|²`, clamped to the joint limits; the worst window is
//! treated first.

use nalgebra::DVector;

use super::checker::Checker;
use crate::kinematics::{Frames, angular_jacobian, so3};

/// Newton steps before giving up.
pub const MAX_STEPS: usize = 30;
/// Longest single step (rad or m), so that a far-off start does not jump across the workspace.
const MAX_STEP: f64 = 0.5;

/// `q` moved so that every window of `checker` has angle ≤ max_angle − `slack`, or `None`
/// when the Newton steps do not get there (within the joint limits).
pub fn into_windows(checker: &Checker, q: &[f64], slack: f64) -> Option<Vec<f64>> {
    let p = checker.problem();
    let mut q = q.to_vec();
    if checker.windows().is_empty() {
        return Some(q);
    }
    for _ in 0..=MAX_STEPS {
        let frames = Frames::new(&p.chain, &q);
        let r = frames.ee.rotation.to_rotation_matrix().into_inner();
        // The worst window: the largest excess over its aim.
        let mut worst: Option<(f64, nalgebra::Vector3<f64>)> = None;
        for &k in checker.windows() {
            let w = &p.orientation_windows[k];
            let t = w.target.to_rotation_matrix().into_inner();
            let log = so3::log(&(r * t.transpose()));
            let excess = log.norm() - (w.max_angle - slack);
            if excess > 0.0 && worst.is_none_or(|(e, _)| excess > e) {
                worst = Some((excess, log));
            }
        }
        let Some((excess, log)) = worst else {
            return Some(q);
        };
        let n = log.norm();
        if n <= 0.0 {
            return None;
        }
        let grad: DVector<f64> = angular_jacobian(&frames).transpose() * (log / n);
        let g2 = grad.norm_squared();
        if g2 < 1e-12 {
            return None;
        }
        let mut dq = grad * (-excess / g2);
        let len = dq.norm();
        if len > MAX_STEP {
            dq *= MAX_STEP / len;
        }
        for (j, v) in q.iter_mut().enumerate() {
            *v = (*v + dq[j]).clamp(p.limits.q_min[j], p.limits.q_max[j]);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::{CheckSettings, Rng};

    fn reference() -> crate::problem::Problem {
        crate::problem::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/problems/fr3v2_pick_place.toml"
        )))
        .unwrap_or_else(|e| panic!("{e}"))
        .0
    }

    #[test]
    fn the_angle_gradient_matches_finite_differences() {
        let p = reference();
        let target = p.orientation_windows[0]
            .target
            .to_rotation_matrix()
            .into_inner();
        let angle = |q: &[f64]| {
            let r = Frames::new(&p.chain, q)
                .ee
                .rotation
                .to_rotation_matrix()
                .into_inner();
            so3::log(&(r * target.transpose())).norm()
        };
        let mut rng = Rng::new(5);
        for _ in 0..10 {
            let q: Vec<f64> = (0..7)
                .map(|j| rng.range(p.limits.q_min[j], p.limits.q_max[j]))
                .collect();
            let frames = Frames::new(&p.chain, &q);
            let r = frames.ee.rotation.to_rotation_matrix().into_inner();
            let log = so3::log(&(r * target.transpose()));
            if log.norm() > 3.0 {
                continue; // near π the angle is not differentiable
            }
            let grad = angular_jacobian(&frames).transpose() * (log / log.norm());
            let fd = crate::testing::jacobian(|x| vec![angle(x)], &q, 1e-6);
            for j in 0..7 {
                crate::testing::assert_close(grad[j], fd[(0, j)], 1e-5, 1e-7, || {
                    format!("∂f/∂q{j}")
                });
            }
        }
    }

    #[test]
    fn random_configurations_are_projected_into_the_window() {
        let mut p = reference();
        // Segment 1 → 2 with the 60° transit window alone (with its 5° grasp window too, 17 of
        // these 50 draws get in).
        p.orientation_windows.retain(|w| w.name == "transit");
        let checker = Checker::for_segment(&p, 1, CheckSettings::default());
        assert_eq!(checker.windows().len(), 1);
        let mut rng = Rng::new(11);
        let mut inside = 0;
        for _ in 0..50 {
            let q: Vec<f64> = (0..7)
                .map(|j| rng.range(p.limits.q_min[j], p.limits.q_max[j]))
                .collect();
            if let Some(projected) = into_windows(&checker, &q, 0.02) {
                let rot = Frames::new(&p.chain, &projected).ee.rotation;
                for &k in checker.windows() {
                    let w = &p.orientation_windows[k];
                    assert!(w.target.angle_to(&rot) <= w.max_angle - 0.02 + 1e-9);
                }
                for (j, v) in projected.iter().enumerate() {
                    assert!(*v >= p.limits.q_min[j] && *v <= p.limits.q_max[j]);
                }
                inside += 1;
            }
        }
        assert!(inside >= 40, "only {inside} of 50 projected");
    }
}
