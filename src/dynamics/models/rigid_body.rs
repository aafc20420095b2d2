//! The rigid-body model τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + damping ∘ q̇ of a chain, from its
//! robot file's inertials, armature, damping and gravity (see [`crate::dynamics::Model`]):
//! recursive Newton–Euler for τ, its analytic derivatives for ∂τ/∂q, ∂τ/∂q̇ and M = ∂τ/∂q̈, the
//! articulated-body algorithm for q̈.
//!
//! Time scaling: run α times slower, q̇/α and q̈/α² give M q̈/α² + C(q, q̇/α) q̇/α = (M q̈ +
//! C q̇)/α² (C is linear in q̇), damping ∘ q̇/α, and g(q) unchanged.

use super::{DynamicsData, DynamicsModel, TimeScaling, TorqueDerivatives};
use crate::dynamics::{Data, Model, Singular, aba, crba, gravity, rnea, rnea_derivatives};

/// The rigid-body dynamics of a chain, with the mass matrix's diagonal at a nominal
/// configuration as its nominal inertia.
#[derive(Clone, Debug)]
pub struct RigidBody {
    model: Model,
    nominal_inertia: Vec<f64>,
}

impl RigidBody {
    /// `model`, with its nominal inertia the diagonal of M at `nominal` (one value per joint: a
    /// configuration the robot works near, such as the IK seed).
    pub fn new(model: Model, nominal: &[f64]) -> Self {
        let mut data = Data::new(&model);
        let m = crba(&model, &mut data, nominal);
        let nominal_inertia = (0..model.dof()).map(|j| m[(j, j)]).collect();
        RigidBody {
            model,
            nominal_inertia,
        }
    }

    /// The rigid-body model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The rigid-body workspace inside `data`, made for this model if it is not yet.
    fn workspace<'d>(&self, data: &'d mut DynamicsData) -> &'d mut Data {
        let n = self.model.dof();
        if data.rigid.as_ref().is_some_and(|d| d.tau.len() != n) {
            data.rigid = None;
        }
        data.rigid.get_or_insert_with(|| Data::new(&self.model))
    }
}

impl DynamicsModel for RigidBody {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    fn nominal_inertia(&self) -> &[f64] {
        &self.nominal_inertia
    }

    fn torque(&self, data: &mut DynamicsData, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let data = self.workspace(data);
        tau.copy_from_slice(rnea(&self.model, data, q, qd, qdd).as_slice());
    }

    fn torque_derivatives(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TorqueDerivatives,
    ) {
        let data = self.workspace(data);
        rnea_derivatives(&self.model, data, q, qd, qdd);
        out.tau.copy_from_slice(data.tau.as_slice());
        out.dq.copy_from(&data.dtau_dq);
        out.dqd.copy_from(&data.dtau_dqd);
        out.dqdd.copy_from(&data.mass_matrix);
    }

    fn time_scaling(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TimeScaling,
    ) {
        let data = self.workspace(data);
        out.static_
            .copy_from_slice(gravity(&self.model, data, q).as_slice());
        let tau = rnea(&self.model, data, q, qd, qdd);
        for j in 0..self.model.dof() {
            out.viscous[j] = self.model.damping()[j] * qd[j];
            out.inertial[j] = tau[j] - out.viscous[j] - out.static_[j];
        }
    }

    fn acceleration(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), Singular> {
        let data = self.workspace(data);
        qdd.copy_from_slice(aba(&self.model, data, q, qd, tau)?.as_slice());
        Ok(())
    }
}
