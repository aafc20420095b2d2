//! Forward dynamics q̈ = M⁻¹ (τ − C q̇ − g − damping ∘ q̇) by the articulated-body algorithm
//! (Featherstone 2008, table 7.1) in the world frame: no transforms between links, every
//! quantity at the world origin. An independent path from the inverse dynamics, for the
//! verifier's rollouts.
//!
//! Pass 1 (outward): Sᵢ, vᵢ, the velocity-product acceleration cᵢ = Ṡᵢ q̇ᵢ = −uᵢ q̇ᵢ, and
//! Iᴬᵢ = Iᵢ, pᴬᵢ = vᵢ ×* Iᵢ vᵢ. Pass 2 (inward): Uᵢ = Iᴬᵢ Sᵢ, Dᵢ = Sᵢ·Uᵢ + armatureᵢ,
//! uᵢ = τᵢ − dampingᵢ q̇ᵢ − Sᵢ·pᴬᵢ, and the parent gains Iᴬᵢ − UᵢUᵢᵀ/Dᵢ and
//! pᴬᵢ + (Iᴬᵢ − UᵢUᵢᵀ/Dᵢ) cᵢ + Uᵢ uᵢ/Dᵢ. Pass 3 (outward, a₋₁ = [−g; 0]):
//! a′ = aᵢ₋₁ + cᵢ, q̈ᵢ = (uᵢ − Uᵢ·a′)/Dᵢ, aᵢ = a′ + Sᵢ q̈ᵢ.

use nalgebra::{DVector, Vector6};

use super::data::{Data, base_acceleration};
use super::model::Model;
use super::spatial::{cross_force, cross_motion};

/// The chain cannot be accelerated: a joint's articulated inertia vanishes at this
/// configuration (it moves a point mass along its own axis, say).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the mass matrix is singular at this configuration: joint '{joint}' moves no inertia")]
pub struct Singular {
    pub joint: String,
}

/// q̈(q, q̇, τ) into `data.qdd`.
pub fn aba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d DVector<f64>, Singular> {
    let n = model.dof();
    debug_assert!(qd.len() == n && tau.len() == n, "one value per chain joint");
    data.place(model, q);
    let mut v = Vector6::zeros();
    for (i, &rate) in qd.iter().enumerate().take(n) {
        let s = data.s[i];
        data.u[i] = cross_motion(&s, &v) * rate;
        v += s * rate;
        data.v[i] = v;
        data.articulated[i] = data.inertia[i];
        data.bias[i] = cross_force(&v, &(data.inertia[i] * v));
    }
    for i in (0..n).rev() {
        let s = data.s[i];
        let big_u = data.articulated[i] * s;
        let d = s.dot(&big_u) + model.armature()[i];
        // Relative to the inertia this joint could move; exact zeros and rounding alike.
        let scale = data.articulated[i].abs().max() + model.armature()[i];
        if d.is_nan() || d <= 1e-12 * scale {
            let joint = model.chain().joints()[i].name.clone();
            return Err(Singular { joint });
        }
        let small_u = tau[i] - model.damping()[i] * qd[i] - s.dot(&data.bias[i]);
        data.big_u[i] = big_u;
        data.d[i] = d;
        data.small_u[i] = small_u;
        if i > 0 {
            let ia = data.articulated[i] - big_u * big_u.transpose() / d;
            // cᵢ = −uᵢ q̇ᵢ is stored (with its sign) in data.u.
            let pa = data.bias[i] - ia * data.u[i] + big_u * (small_u / d);
            data.articulated[i - 1] += ia;
            data.bias[i - 1] += pa;
        }
    }
    let mut a = base_acceleration(model);
    for i in 0..n {
        a -= data.u[i];
        let qdd = (data.small_u[i] - data.big_u[i].dot(&a)) / data.d[i];
        a += data.s[i] * qdd;
        data.qdd[i] = qdd;
    }
    Ok(&data.qdd)
}
