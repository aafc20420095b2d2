//! Joint accelerations q̈ of a dense sample, as the problem's dynamics model gives them from the
//! sample's torques. Every output that writes accelerations (the MCAP's `/joint_states`, the
//! ROS 2 bag's `JointTrajectory`, `trajectory.json`) takes them from here.
//!
//! Today's model is the diagonal stand-in `inertia ∘ q̈ = τ` (`[limits] inertia`, see
//! `verify::rollout`), so q̈ⱼ = τⱼ / inertiaⱼ; when the rigid-body model lands, this is the one
//! function to change (q̈ = M(q)⁻¹ (τ − b(q, q̇))).

use crate::problem::Problem;

/// q̈ at one sample from its torques `tau` (one per chain joint; NaN where a value is missing).
pub fn accelerations(problem: &Problem, tau: &[f64]) -> Vec<f64> {
    (0..problem.chain.dof())
        .map(|j| {
            let inertia = problem.inertia.get(j).copied().unwrap_or(f64::NAN);
            tau.get(j).copied().unwrap_or(f64::NAN) / inertia
        })
        .collect()
}
