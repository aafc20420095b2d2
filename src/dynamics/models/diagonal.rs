//! The diagonal model τ = inertia ∘ q̈: every joint a double integrator of its own inertia, no
//! coupling, no velocity terms, no gravity. The reference example's stand-in for a robot's
//! dynamics (OpenSCvx's arm examples), kept so that problems written for it solve as they did.
//!
//! τ is linear in q̈ alone, so ∂τ/∂q = ∂τ/∂q̇ = 0, ∂τ/∂q̈ = diag(inertia), and time scaling
//! divides the whole torque by α².

use super::{DynamicsData, DynamicsModel, TimeScaling, TorqueDerivatives};
use crate::dynamics::Singular;

/// `inertia ∘ q̈ = τ`, one inertia (kg·m² or kg, > 0) per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagonal {
    inertia: Vec<f64>,
}

impl Diagonal {
    /// The model of these joint inertias, each > 0 (the problem file's values, checked there).
    pub fn new(inertia: Vec<f64>) -> Self {
        Diagonal { inertia }
    }
}

impl DynamicsModel for Diagonal {
    fn dof(&self) -> usize {
        self.inertia.len()
    }

    fn nominal_inertia(&self) -> &[f64] {
        &self.inertia
    }

    fn diagonal(&self) -> Option<&[f64]> {
        Some(&self.inertia)
    }

    fn torque(&self, _: &mut DynamicsData, _q: &[f64], _qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        for ((t, i), a) in tau.iter_mut().zip(&self.inertia).zip(qdd) {
            *t = i * a;
        }
    }

    fn torque_derivatives(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TorqueDerivatives,
    ) {
        self.torque(data, q, qd, qdd, &mut out.tau);
        out.dq.fill(0.0);
        out.dqd.fill(0.0);
        out.dqdd.fill(0.0);
        for (j, i) in self.inertia.iter().enumerate() {
            out.dqdd[(j, j)] = *i;
        }
    }

    fn time_scaling(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TimeScaling,
    ) {
        self.torque(data, q, qd, qdd, &mut out.inertial);
        out.viscous.fill(0.0);
        out.static_.fill(0.0);
    }

    fn acceleration(
        &self,
        _: &mut DynamicsData,
        _q: &[f64],
        _qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), Singular> {
        for ((a, i), t) in qdd.iter_mut().zip(&self.inertia).zip(tau) {
            *a = t / i;
        }
        Ok(())
    }
}
