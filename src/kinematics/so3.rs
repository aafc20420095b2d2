//! Rotations: the SO(3) exponential and logarithm, and rotation ⇄ quaternion conversion.
//!
//! `exp` and `log` switch to Taylor series near zero angle, and `log` to an axis extracted from
//! the symmetric part of R near π, so both stay accurate over the whole range.

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

/// Below this angle (rad) the series expansions replace the closed forms.
const SMALL_ANGLE: f64 = 1e-6;

/// The skew-symmetric matrix `[w]×` with `[w]× x = w × x`.
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// `exp([φ]×)`: the rotation by |φ| about φ/|φ| (Rodrigues' formula).
pub fn exp(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta2 = phi.norm_squared();
    let theta = theta2.sqrt();
    let (a, b) = if theta < SMALL_ANGLE {
        (1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0)
    } else {
        (theta.sin() / theta, (1.0 - theta.cos()) / theta2)
    };
    let k = hat(phi);
    Matrix3::identity() + k * a + k * k * b
}

/// `log(R)`: the rotation vector φ with `exp([φ]×) = R`, |φ| ∈ [0, π].
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let cos_theta = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let skew = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    // atan2 keeps θ accurate near 0 and π, where acos of the trace loses half the digits.
    let theta = (0.5 * skew.norm()).atan2(cos_theta);
    if theta < SMALL_ANGLE {
        // θ / (2 sin θ) → 1/2 + θ²/12.
        return skew * (0.5 + theta * theta / 12.0);
    }
    if std::f64::consts::PI - theta > 1e-4 {
        return skew * (theta / (2.0 * theta.sin()));
    }
    // Near π the skew part vanishes; the symmetric part is cos θ·I + (1 − cos θ)·a aᵀ, so a aᵀ
    // is recovered from it. Take its largest column for accuracy, the sign from the skew part.
    let sym = (r + r.transpose()) * 0.5;
    let b = (sym - Matrix3::identity() * cos_theta) / (1.0 - cos_theta);
    let i = (0..3)
        .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
        .unwrap_or(0);
    let mut axis = b.column(i).into_owned();
    axis /= axis.norm();
    if axis.dot(&skew) < 0.0 {
        axis = -axis;
    }
    axis * theta
}

/// The rotation angle |log(R)| in [0, π].
pub fn angle(r: &Matrix3<f64>) -> f64 {
    log(r).norm()
}

/// Unit quaternion of a rotation matrix by Shepperd's method: pivots on the largest of
/// w², x², y², z² so the square root never takes a small, cancellation-prone argument (accurate
/// near 180° where the trace method fails). The result has w ≥ 0.
pub fn quaternion_from_matrix(r: &Matrix3<f64>) -> UnitQuaternion<f64> {
    let t = r.trace();
    let d = [t, r[(0, 0)], r[(1, 1)], r[(2, 2)]];
    let pivot = (0..4).max_by(|&i, &j| d[i].total_cmp(&d[j])).unwrap_or(0);
    let (w, x, y, z);
    match pivot {
        0 => {
            let s = 2.0 * (1.0 + t).sqrt();
            w = 0.25 * s;
            x = (r[(2, 1)] - r[(1, 2)]) / s;
            y = (r[(0, 2)] - r[(2, 0)]) / s;
            z = (r[(1, 0)] - r[(0, 1)]) / s;
        }
        1 => {
            let s = 2.0 * (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt();
            w = (r[(2, 1)] - r[(1, 2)]) / s;
            x = 0.25 * s;
            y = (r[(0, 1)] + r[(1, 0)]) / s;
            z = (r[(0, 2)] + r[(2, 0)]) / s;
        }
        2 => {
            let s = 2.0 * (1.0 - r[(0, 0)] + r[(1, 1)] - r[(2, 2)]).sqrt();
            w = (r[(0, 2)] - r[(2, 0)]) / s;
            x = (r[(0, 1)] + r[(1, 0)]) / s;
            y = 0.25 * s;
            z = (r[(1, 2)] + r[(2, 1)]) / s;
        }
        _ => {
            let s = 2.0 * (1.0 - r[(0, 0)] - r[(1, 1)] + r[(2, 2)]).sqrt();
            w = (r[(1, 0)] - r[(0, 1)]) / s;
            x = (r[(0, 2)] + r[(2, 0)]) / s;
            y = (r[(1, 2)] + r[(2, 1)]) / s;
            z = 0.25 * s;
        }
    }
    let q = Quaternion::new(w, x, y, z);
    let q = if w < 0.0 { -q } else { q };
    UnitQuaternion::new_normalize(q)
}

/// A rotation matrix as a nalgebra rotation (no re-orthogonalisation).
pub fn rotation(r: &Matrix3<f64>) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(*r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64) -> bool {
        (a - b).abs().max() < tol
    }

    #[test]
    fn exp_matches_axis_angle_and_log_inverts_it_over_the_whole_range() {
        for &theta in &[
            0.0,
            1e-9,
            1e-7,
            1e-3,
            0.5,
            2.0,
            3.0,
            3.0,
            std::f64::consts::PI - 1e-9,
        ] {
            let axis = Vector3::new(0.3, -0.5, 0.8).normalize();
            let r = exp(&(axis * theta));
            let reference = Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), theta);
            assert!(close(&r, reference.matrix(), 1e-14), "exp at θ = {theta}");
            let phi = log(&r);
            assert!(
                (phi - axis * theta).norm() < 1e-8,
                "log at θ = {theta}: {phi:?}"
            );
        }
    }

    #[test]
    fn log_of_a_half_turn_recovers_the_axis() {
        let axis = Vector3::new(1.0, 2.0, -2.0) / 3.0;
        let r = exp(&(axis * std::f64::consts::PI));
        let phi = log(&r);
        assert!((phi.norm() - std::f64::consts::PI).abs() < 1e-12);
        assert!((phi.normalize().dot(&axis)).abs() > 1.0 - 1e-12);
    }

    #[test]
    fn shepperd_quaternion_is_accurate_near_a_half_turn() {
        for &theta in &[
            0.0,
            0.7,
            3.0,
            std::f64::consts::PI,
            std::f64::consts::PI - 1e-10,
        ] {
            for axis in [
                Vector3::x(),
                Vector3::y(),
                Vector3::z(),
                Vector3::new(1.0, -1.0, 1.0).normalize(),
            ] {
                let r = exp(&(axis * theta));
                let q = quaternion_from_matrix(&r);
                assert!(q.w >= 0.0);
                assert!(
                    close(&q.to_rotation_matrix().into_inner(), &r, 1e-14),
                    "θ = {theta}"
                );
            }
        }
    }
}
