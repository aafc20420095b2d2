//! Recursive Newton–Euler inverse dynamics, τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + damping ∘ q̇, and
//! the gravity torques g(q), in the world frame (Featherstone's RNEA with every quantity
//! expressed at the world origin, as Pinocchio's derivative algorithms do).
//!
//! Forward, joint by joint (v₋₁ = 0, a₋₁ = [−g; 0], gravity as an upward acceleration of the
//! base), with Sᵢ the joint's world twist, whose rate is Ṡᵢ = vᵢ × Sᵢ = vᵢ₋₁ × Sᵢ = −uᵢ:
//!
//!   vᵢ = vᵢ₋₁ + Sᵢ q̇ᵢ,   uᵢ = Sᵢ × vᵢ₋₁,   aᵢ = aᵢ₋₁ + Sᵢ q̈ᵢ − uᵢ q̇ᵢ,
//!   fᵢ = Iᵢ aᵢ + vᵢ ×* Iᵢ vᵢ   (the body's rate of change of momentum, gravity included);
//!
//! backward: Fᵢ = fᵢ + Fᵢ₊₁ (the force joint i transmits), τᵢ = Sᵢ·Fᵢ + armatureᵢ q̈ᵢ +
//! dampingᵢ q̇ᵢ. Armature is MuJoCo's: a rotor inertia felt only along its own joint.

use nalgebra::DVector;

use super::data::{Data, base_acceleration};
use super::model::Model;
use super::spatial::{cross_force, cross_motion};

/// τ(q, q̇, q̈) into `data.tau` (radians/metres, one value per chain joint, chain order).
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'d DVector<f64> {
    data.place(model, q);
    forward(model, data, qd, qdd);
    backward(model, data, qd, qdd);
    &data.tau
}

/// g(q) into `data.gravity`: τ at rest, Sᵢ · Iᶜᵢ [−g; 0].
pub fn gravity<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DVector<f64> {
    data.place(model, q);
    data.composites();
    let base = base_acceleration(model);
    for i in 0..model.dof() {
        data.gravity[i] = data.s[i].dot(&(data.composite[i] * base));
    }
    &data.gravity
}

/// The forward pass on placed bodies: vᵢ, uᵢ, aᵢ, and each body's own force fᵢ in
/// `data.force`.
pub(super) fn forward(model: &Model, data: &mut Data, qd: &[f64], qdd: &[f64]) {
    let n = model.dof();
    debug_assert!(qd.len() == n && qdd.len() == n, "one value per chain joint");
    let mut v = nalgebra::Vector6::zeros();
    let mut a = base_acceleration(model);
    for i in 0..n {
        let s = data.s[i];
        let u = cross_motion(&s, &v);
        v += s * qd[i];
        a += s * qdd[i] - u * qd[i];
        let inertia = &data.inertia[i];
        data.u[i] = u;
        data.v[i] = v;
        data.a[i] = a;
        data.force[i] = inertia * a + cross_force(&v, &(inertia * v));
    }
}

/// The backward pass: Fᵢ accumulated in `data.force`, τ in `data.tau`.
pub(super) fn backward(model: &Model, data: &mut Data, qd: &[f64], qdd: &[f64]) {
    let n = model.dof();
    for i in (0..n).rev() {
        if i + 1 < n {
            let next = data.force[i + 1];
            data.force[i] += next;
        }
        data.tau[i] = data.s[i].dot(&data.force[i])
            + model.armature()[i] * qdd[i]
            + model.damping()[i] * qd[i];
    }
}
