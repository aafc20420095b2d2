//! τ(q, q̇, q̈) with its analytic partial derivatives ∂τ/∂q and ∂τ/∂q̇, the mass matrix
//! (= ∂τ/∂q̈) and g(q), in one pass: the solver's call.
//!
//! The derivation (world frame, after Carpentier & Mansard 2018, "Analytical derivatives of
//! rigid body dynamics algorithms", specialised to a chain). Turning joint i by δ moves the
//! bodies i..n rigidly by X = exp(Sᵢ δ): their twists, inertias and the motion they make
//! relative to body i−1 are carried along, and only the motion of body i−1 (vᵢ₋₁, aᵢ₋₁, gravity
//! included) is seen from the turned frame as X⁻¹vᵢ₋₁, X⁻¹aᵢ₋₁. So a torque τⱼ with j ≥ i, a
//! frame-free scalar, changes only through those inputs, at the rates −uᵢ = −Sᵢ × vᵢ₋₁ and
//! −Sᵢ × aᵢ₋₁. Perturbing the inputs of bodies i..n by δv, δa changes their forces by
//! Bᶜ δv − Iᶜ (δv × vᵢ₋₁) + Iᶜ δa, with Bₖ s = Iₖ (s × vₖ) + s ×* Iₖvₖ + vₖ ×* Iₖ s the
//! Coriolis matrix (see [`super::spatial::coriolis_matrix`]). Hence, with
//! γᵢ = uᵢ × vᵢ₋₁ − Sᵢ × aᵢ₋₁:
//!
//!   j ≥ i:  ∂τⱼ/∂qᵢ = Sⱼ · (Iᶜⱼ γᵢ − Bᶜⱼ uᵢ),
//!   j < i:  ∂τⱼ/∂qᵢ = Sⱼ · ∂Fᵢ/∂qᵢ = Sⱼ · (Sᵢ ×* Fᵢ + Iᶜᵢ γᵢ − Bᶜᵢ uᵢ)
//!
//! (a force is carried along too: X⁻ᵀ gives the Sᵢ ×* Fᵢ term). A joint rate q̇ᵢ adds Sᵢ to
//! vᵢ..vₙ and vᵢ₋₁ × Sᵢ + Sᵢ × (vₖ − vᵢ₋₁) to aₖ, so with m = max(i, j):
//!
//!   ∂τⱼ/∂q̇ᵢ = Sⱼ · (Bᶜₘ Sᵢ − 2 Iᶜₘ uᵢ) + dampingᵢ [i = j].
//!
//! Per joint this is a few 6×6 products; the n² entries are dot products of 6-vectors.

use super::crba::fill_mass_matrix;
use super::data::{Data, base_acceleration};
use super::model::Model;
use super::rnea::{backward, forward};
use super::spatial::{coriolis_matrix, cross_force, cross_motion};

/// Fills `data.tau`, `data.mass_matrix`, `data.gravity`, `data.dtau_dq` and `data.dtau_dqd` at
/// (q, q̇, q̈), one value per chain joint in chain order.
pub fn rnea_derivatives(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = model.dof();
    data.place(model, q);
    forward(model, data, qd, qdd);
    backward(model, data, qd, qdd);
    for i in (0..n).rev() {
        let b = coriolis_matrix(&data.inertia[i], &data.v[i]);
        data.coriolis[i] = b;
        data.composite[i] = data.inertia[i];
        if i + 1 < n {
            let (next_b, next_i) = (data.coriolis[i + 1], data.composite[i + 1]);
            data.coriolis[i] += next_b;
            data.composite[i] += next_i;
        }
    }
    fill_mass_matrix(model, data);
    for j in 0..n {
        data.r[j] = data.composite[j] * data.s[j];
        data.p[j] = data.coriolis[j].transpose() * data.s[j];
    }
    let base = base_acceleration(model);
    for i in 0..n {
        let s = data.s[i];
        let u = data.u[i];
        let (v_before, a_before) = if i == 0 {
            (nalgebra::Vector6::zeros(), base)
        } else {
            (data.v[i - 1], data.a[i - 1])
        };
        let gamma = cross_motion(&u, &v_before) - cross_motion(&s, &a_before);
        let (ic, bc) = (&data.composite[i], &data.coriolis[i]);
        // Column i above the diagonal: Sⱼ · (the rate of Fᵢ), j < i.
        let force_rate = cross_force(&s, &data.force[i]) + ic * gamma - bc * u;
        let momentum_rate = bc * s - 2.0 * (ic * u);
        for j in 0..i {
            data.dtau_dq[(j, i)] = data.s[j].dot(&force_rate);
            data.dtau_dqd[(j, i)] = data.s[j].dot(&momentum_rate);
        }
        // Column i on and below the diagonal, j ≥ i.
        for j in i..n {
            let (r, p) = (&data.r[j], &data.p[j]);
            data.dtau_dq[(j, i)] = r.dot(&gamma) - p.dot(&u);
            data.dtau_dqd[(j, i)] = p.dot(&s) - 2.0 * r.dot(&u);
        }
        data.dtau_dqd[(i, i)] += model.damping()[i];
        data.gravity[i] = data.r[i].dot(&base);
    }
}
