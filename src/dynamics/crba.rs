//! The joint-space mass matrix by the composite-rigid-body algorithm: with Iᶜⱼ the composite
//! inertia of the bodies j..n (world frame), M_ji = M_ij = (Iᶜⱼ Sⱼ)·Sᵢ for j ≥ i, plus the
//! armature on the diagonal. The kinetic energy is ½ q̇ᵀ M q̇.

use nalgebra::DMatrix;

use super::data::Data;
use super::model::Model;

/// M(q) into `data.mass_matrix`.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    data.place(model, q);
    data.composites();
    fill_mass_matrix(model, data);
    &data.mass_matrix
}

/// M from the composites and twists of placed bodies.
pub(super) fn fill_mass_matrix(model: &Model, data: &mut Data) {
    let n = model.dof();
    for j in 0..n {
        let r = data.composite[j] * data.s[j];
        for i in 0..=j {
            let m = r.dot(&data.s[i]);
            data.mass_matrix[(j, i)] = m;
            data.mass_matrix[(i, j)] = m;
        }
        data.mass_matrix[(j, j)] += model.armature()[j];
    }
}
