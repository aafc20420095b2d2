//! Spatial vector algebra in the world frame, in the project's twist order: a motion is
//! m = [v; ω] (the velocity of the point at the world origin, then the angular velocity), a force
//! is f = [f; n] (the force, then the moment about the world origin), so that m·f is power.
//!
//! - motion cross product  m₁ × m₂ = [ω₁ × v₂ + v₁ × ω₂; ω₁ × ω₂]
//! - force cross product   m ×* f = [ω × f; ω × n + v × f]   (= −(m×)ᵀ f)
//! - spatial inertia of a body of mass m, centre c, rotational inertia I_c about c:
//!   I = [[m 1, −m [c]×], [m [c]×, I_c − m [c]×[c]×]],  momentum h = I m.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// The linear (first) and angular (second) halves of a spatial vector.
#[inline]
pub fn split(m: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (m.fixed_rows::<3>(0).into(), m.fixed_rows::<3>(3).into())
}

#[inline]
pub fn join(top: &Vector3<f64>, bottom: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(top.x, top.y, top.z, bottom.x, bottom.y, bottom.z)
}

/// m₁ × m₂ for motions.
#[inline]
pub fn cross_motion(a: &Vector6<f64>, b: &Vector6<f64>) -> Vector6<f64> {
    let (va, wa) = split(a);
    let (vb, wb) = split(b);
    join(&(wa.cross(&vb) + va.cross(&wb)), &wa.cross(&wb))
}

/// m ×* f, the motion `m` acting on the force `f`.
#[inline]
pub fn cross_force(m: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = split(m);
    let (lin, ang) = split(f);
    join(&w.cross(&lin), &(w.cross(&ang) + v.cross(&lin)))
}

/// The 3×3 cross-product matrix [a]×, with [a]× b = a × b.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The spatial inertia (about the world origin) of mass `m` centred at `c` with rotational
/// inertia `ic` about `c` (world axes).
pub fn inertia_matrix(m: f64, c: &Vector3<f64>, ic: &Matrix3<f64>) -> Matrix6<f64> {
    let cx = skew(c);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * cx));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * cx));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(ic - m * cx * cx));
    out
}

/// The Coriolis matrix of a body of spatial inertia `inertia` moving with `v`:
/// B s = I (s × v) + s ×* (I v) + v ×* (I s), the rate of change of the momentum of a motion
/// perturbed by s, as in Pinocchio's derivative algorithms. With X = I (v×),
/// B = H(I v) − X − Xᵀ, where H(h) s = s ×* h.
pub fn coriolis_matrix(inertia: &Matrix6<f64>, v: &Vector6<f64>) -> Matrix6<f64> {
    let (lin, ang) = split(v);
    let (wx, vx) = (skew(&ang), skew(&lin));
    // v× = [[ω×, v×], [0, ω×]], so X = I (v×) = [I_left ω×, I_left v× + I_right ω×] with
    // I_left, I_right the first and last three columns of I.
    let left = inertia.fixed_columns::<3>(0);
    let right = inertia.fixed_columns::<3>(3);
    let mut x = Matrix6::zeros();
    x.fixed_columns_mut::<3>(0).copy_from(&(left * wx));
    x.fixed_columns_mut::<3>(3)
        .copy_from(&(left * vx + right * wx));
    let h = inertia * v;
    let (hf, hn) = split(&h);
    // s ×* h = [s_ω × h_f; s_ω × h_n + s_v × h_f] = [[0, −[h_f]×], [−[h_f]×, −[h_n]×]] s
    let mut out = -x - x.transpose();
    let (hfx, hnx) = (skew(&hf), skew(&hn));
    let mut top_right = out.fixed_view_mut::<3, 3>(0, 3);
    top_right -= hfx;
    let mut bottom_left = out.fixed_view_mut::<3, 3>(3, 0);
    bottom_left -= hfx;
    let mut bottom_right = out.fixed_view_mut::<3, 3>(3, 3);
    bottom_right -= hnx;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v6(seed: f64) -> Vector6<f64> {
        Vector6::from_fn(|i, _| ((i as f64 + 1.0) * seed).sin())
    }

    #[test]
    fn force_cross_is_minus_the_transpose_of_motion_cross() {
        let (a, b, f) = (v6(0.7), v6(1.3), v6(2.1));
        // (a × b)·f + b·(a ×* f) = 0
        let lhs = cross_motion(&a, &b).dot(&f) + b.dot(&cross_force(&a, &f));
        assert!(lhs.abs() < 1e-14, "{lhs}");
    }

    #[test]
    fn spatial_inertia_gives_momentum_and_kinetic_energy() {
        let (m, c) = (2.5, Vector3::new(0.1, -0.3, 0.2));
        let ic = Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.2, -0.03, 0.02, -0.03, 0.25);
        let i = inertia_matrix(m, &c, &ic);
        let v = v6(0.9);
        let (lin, w) = split(&v);
        let vc = lin + w.cross(&c);
        let energy = 0.5 * (m * vc.norm_squared() + w.dot(&(ic * w)));
        assert!((0.5 * v.dot(&(i * v)) - energy).abs() < 1e-14);
        let h = i * v;
        assert!((split(&h).0 - m * vc).norm() < 1e-14);
        assert!((split(&h).1 - (c.cross(&(m * vc)) + ic * w)).norm() < 1e-14);
    }

    #[test]
    fn coriolis_matrix_is_its_definition() {
        let c = Vector3::new(0.1, -0.3, 0.2);
        let ic = Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.2, -0.03, 0.02, -0.03, 0.25);
        let i = inertia_matrix(1.7, &c, &ic);
        let (v, s) = (v6(0.4), v6(1.9));
        let direct =
            i * cross_motion(&s, &v) + cross_force(&s, &(i * v)) + cross_force(&v, &(i * s));
        assert!((coriolis_matrix(&i, &v) * s - direct).norm() < 1e-13);
    }
}
