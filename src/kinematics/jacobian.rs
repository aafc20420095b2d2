//! Jacobians of the chain: the space Jacobian and the Jacobian of any point fixed to a link.
//!
//! With twists `Jᵢ = [vᵢ; ωᵢ] = Ad_{prefix[i]} ξᵢ` (see [`Frames`]), a point p (world
//! coordinates) fixed to a link moved by the first m joints has velocity
//! `ṗ = Σ_{i<m} (vᵢ + ωᵢ × p) q̇ᵢ`, and the end-effector's angular velocity is `Σ ωᵢ q̇ᵢ`.

use nalgebra::{Matrix3xX, Matrix6xX, Vector3};

use super::Frames;

/// The 6×n space Jacobian (rows `[v; ω]`): the spatial twist of the end-effector is `J q̇`.
pub fn space_jacobian(frames: &Frames) -> Matrix6xX<f64> {
    Matrix6xX::from_columns(&frames.twists)
}

/// The 3×n Jacobian of world point `p` fixed to a link moved by the first `n_joints` joints:
/// `ṗ = J q̇`. Columns of joints beyond `n_joints` are zero.
pub fn point_jacobian(frames: &Frames, n_joints: usize, p: &Vector3<f64>) -> Matrix3xX<f64> {
    let mut jac = Matrix3xX::zeros(frames.twists.len());
    for i in 0..n_joints {
        jac.set_column(i, &point_jacobian_column(frames, i, p));
    }
    jac
}

/// Column `joint` of [`point_jacobian`] for a point that joint moves, `vᵢ + ωᵢ × p`, without
/// building the matrix (gradients in the solver's inner loop need one column at a time).
pub fn point_jacobian_column(frames: &Frames, joint: usize, p: &Vector3<f64>) -> Vector3<f64> {
    let twist = &frames.twists[joint];
    twist.fixed_rows::<3>(0) + twist.fixed_rows::<3>(3).cross(p)
}

/// The 3×n Jacobian of the end-effector's angular velocity (space frame).
pub fn angular_jacobian(frames: &Frames) -> Matrix3xX<f64> {
    Matrix3xX::from_columns(
        &frames
            .twists
            .iter()
            .map(|t| t.fixed_rows::<3>(3).into_owned())
            .collect::<Vec<_>>(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{Chain, fk, test_chain};
    use nalgebra::Point3;

    const STEP: f64 = 1e-6;

    #[test]
    fn point_and_space_jacobians_match_finite_differences() {
        let (model, q) = test_chain::skewed_arm();
        let chain = Chain::from_model(&model, None).expect("test chain");
        let frames = Frames::new(&chain, &q);
        let link = chain.links().len() - 2;
        let n_joints = chain.links()[link].n_joints;
        let local = Vector3::new(0.05, -0.02, 0.1);
        let point = |q: &[f64]| {
            (Frames::new(&chain, q).link_pose(&chain, link) * Point3::from(local)).coords
        };
        let jac = point_jacobian(&frames, n_joints, &point(&q));
        let jw = angular_jacobian(&frames);
        let js = space_jacobian(&frames);
        for i in 0..q.len() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += STEP;
            qm[i] -= STEP;
            let fd = (point(&qp) - point(&qm)) / (2.0 * STEP);
            assert!((fd - jac.column(i)).norm() < 1e-8, "point column {i}");
            // Angular velocity: R(q+h) R(q-h)ᵀ ≈ exp([ω 2h]×).
            let rp = fk(&chain, &qp).rotation;
            let rm = fk(&chain, &qm).rotation;
            let w = (rp * rm.inverse()).scaled_axis() / (2.0 * STEP);
            assert!((w - jw.column(i)).norm() < 1e-8, "angular column {i}");
            // Space Jacobian: the EE origin moves with v + ω × p_ee.
            let origin_vel = (fk(&chain, &qp).translation.vector
                - fk(&chain, &qm).translation.vector)
                / (2.0 * STEP);
            let p_ee = frames.ee.translation.vector;
            let v_from_js = js.fixed_view::<3, 1>(0, i) + js.fixed_view::<3, 1>(3, i).cross(&p_ee);
            assert!((origin_vel - v_from_js).norm() < 1e-8, "space column {i}");
        }
    }
}
