//! Damped-least-squares inverse kinematics of the end-effector pose.
//!
//! Step `Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e` with `e = [p* − p; log(R* Rᵀ)]` (space-frame errors) and J the
//! matching position/angular Jacobian, clamped to the joint limits after every step.

use nalgebra::{Isometry3, Matrix3, Matrix6, Matrix6xX, Vector3, Vector6};

use super::{Chain, Frames, angular_jacobian, point_jacobian, so3};

/// Settings of [`solve`].
#[derive(Clone, Copy, Debug)]
pub struct IkSettings {
    /// Damping λ of the least-squares step. Default 1e-3.
    pub damping: f64,
    /// Iteration limit. Default 200.
    pub max_iterations: usize,
    /// Stop when ‖e‖ falls below this (m and rad). Default 1e-10.
    pub tolerance: f64,
    /// Largest joint change per iteration (rad or m), for robustness far from the target.
    /// Default 0.5.
    pub max_step: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            damping: 1e-3,
            max_iterations: 200,
            tolerance: 1e-10,
            max_step: 0.5,
        }
    }
}

/// The outcome of [`solve`].
#[derive(Clone, Debug)]
pub struct IkSolution {
    pub q: Vec<f64>,
    /// Remaining position error (m).
    pub position_error: f64,
    /// Remaining orientation error (rad).
    pub orientation_error: f64,
    pub iterations: usize,
}

/// Moves `seed` towards end-effector pose `target`, within `[q_min, q_max]`.
pub fn solve(
    chain: &Chain,
    target: &Isometry3<f64>,
    seed: &[f64],
    q_min: &[f64],
    q_max: &[f64],
    settings: &IkSettings,
) -> IkSolution {
    let n = chain.dof();
    let mut q: Vec<f64> = seed
        .iter()
        .zip(q_min.iter().zip(q_max))
        .map(|(&v, (&lo, &hi))| v.clamp(lo, hi))
        .collect();
    let target_rotation = target.rotation.to_rotation_matrix().into_inner();
    let mut iterations = 0;
    loop {
        let frames = Frames::new(chain, &q);
        let p = frames.ee.translation.vector;
        let r = frames.ee.rotation.to_rotation_matrix().into_inner();
        let dp = target.translation.vector - p;
        let dr = so3::log(&(target_rotation * r.transpose()));
        let e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
        if e.norm() < settings.tolerance || iterations >= settings.max_iterations {
            return IkSolution {
                q,
                position_error: dp.norm(),
                orientation_error: dr.norm(),
                iterations,
            };
        }
        iterations += 1;
        let jp = point_jacobian(&frames, n, &p);
        let jw = angular_jacobian(&frames);
        let mut jac = Matrix6xX::zeros(n);
        jac.fixed_rows_mut::<3>(0).copy_from(&jp);
        jac.fixed_rows_mut::<3>(3).copy_from(&jw);
        let damped = &jac * jac.transpose() + Matrix6::identity() * settings.damping;
        let Some(solve) = damped.cholesky() else {
            return IkSolution {
                q,
                position_error: dp.norm(),
                orientation_error: dr.norm(),
                iterations,
            };
        };
        let dq = jac.transpose() * solve.solve(&e);
        let largest = dq.amax();
        let shrink = if largest > settings.max_step {
            settings.max_step / largest
        } else {
            1.0
        };
        for j in 0..n {
            q[j] = (q[j] + shrink * dq[j]).clamp(q_min[j], q_max[j]);
        }
    }
}

/// Moves `seed` towards end-effector position `target` alone (orientation free), within
/// `[q_min, q_max]`: the same damped step on the three position rows. Returns the configuration
/// and its remaining distance (m).
pub fn solve_position(
    chain: &Chain,
    target: &Vector3<f64>,
    seed: &[f64],
    q_min: &[f64],
    q_max: &[f64],
    settings: &IkSettings,
) -> (Vec<f64>, f64) {
    let n = chain.dof();
    let mut q: Vec<f64> = seed
        .iter()
        .zip(q_min.iter().zip(q_max))
        .map(|(&v, (&lo, &hi))| v.clamp(lo, hi))
        .collect();
    for _ in 0..settings.max_iterations {
        let frames = Frames::new(chain, &q);
        let p = frames.ee.translation.vector;
        let e = target - p;
        if e.norm() < settings.tolerance {
            break;
        }
        let jac = point_jacobian(&frames, n, &p);
        let damped = &jac * jac.transpose() + Matrix3::identity() * settings.damping;
        let Some(solve) = damped.cholesky() else {
            break;
        };
        let dq = jac.transpose() * solve.solve(&e);
        let largest = dq.amax();
        let shrink = if largest > settings.max_step {
            settings.max_step / largest
        } else {
            1.0
        };
        for j in 0..n {
            q[j] = (q[j] + shrink * dq[j]).clamp(q_min[j], q_max[j]);
        }
    }
    let error = (target - Frames::new(chain, &q).ee.translation.vector).norm();
    (q, error)
}
