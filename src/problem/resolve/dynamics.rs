//! `[dynamics]`: which model gives the torque of a motion. `diagonal` (the default, with
//! `limits.inertia`) or `rigid_body` (the robot file's inertials, armature, damping and gravity,
//! with optional `gravity` and `payload` on top).

use nalgebra::Vector3;

use super::super::error::ProblemError;
use super::Resolver;
use crate::dynamics::{Diagonal, Dynamics, Model, RigidBody};

/// The model names `dynamics.model` accepts.
const MODELS: &str = "\"diagonal\" or \"rigid_body\"";

impl Resolver<'_> {
    /// The dynamics model; `ik_seed` is the rigid body's nominal configuration (the solver's
    /// acceleration scale, see `scp::layout`).
    pub(super) fn dynamics(&self, ik_seed: &[f64]) -> Result<Dynamics, ProblemError> {
        let section = self.file.dynamics.as_ref();
        let model = section
            .and_then(|d| d.model.as_deref())
            .unwrap_or("diagonal");
        match model {
            "diagonal" => self.diagonal(),
            "rigid_body" => self.rigid_body(ik_seed),
            other => Err(self
                .error("dynamics.model", format!("unknown model \"{other}\""))
                .with_hint(format!("use {MODELS}"))),
        }
    }

    fn diagonal(&self) -> Result<Dynamics, ProblemError> {
        let section = self.file.dynamics.as_ref();
        for (key, given) in [
            (
                "dynamics.gravity",
                section.is_some_and(|d| d.gravity.is_some()),
            ),
            (
                "dynamics.payload",
                section.is_some_and(|d| d.payload.is_some()),
            ),
        ] {
            if given {
                return Err(self
                    .error(key, "only the rigid-body model has gravity and payloads")
                    .with_hint("set dynamics.model = \"rigid_body\", or remove the key"));
            }
        }
        let Some(inertia) = &self.file.limits.inertia else {
            return Err(self
                .error("limits.inertia", "missing: the diagonal dynamics model needs it")
                .with_hint(
                    "give one inertia per joint (kg·m² or kg), or set [dynamics] model = \"rigid_body\" to plan with the robot file's inertials",
                ));
        };
        let inertia = self.per_joint_positive_values("limits.inertia", inertia)?;
        Ok(Dynamics::Diagonal(Diagonal::new(inertia)))
    }

    fn rigid_body(&self, ik_seed: &[f64]) -> Result<Dynamics, ProblemError> {
        if self.file.limits.inertia.is_some() {
            return Err(self
                .error(
                    "limits.inertia",
                    "is the diagonal model's, but dynamics.model is \"rigid_body\"",
                )
                .with_hint(
                    "remove limits.inertia: the rigid body takes its inertia from the robot file",
                ));
        }
        let section = self.file.dynamics.as_ref();
        let path = self.parsed.model_path();
        let (robot, physics) = crate::model::load_with_physics(&path).map_err(|source| {
            self.parsed
                .model_error("robot.model", "cannot read the robot's physics", source)
        })?;
        let mut model = Model::new(&robot, &physics, &self.chain).map_err(|source| {
            self.parsed.model_error(
                "dynamics.model",
                "\"rigid_body\" needs the robot file's inertials on the chain",
                source,
            )
        })?;
        if let Some(g) = section.and_then(|d| d.gravity) {
            if let Some(i) = g.iter().position(|v| !v.is_finite()) {
                return Err(self
                    .error(&format!("dynamics.gravity[{i}]"), "must be finite")
                    .with_hint(
                        "the gravity vector in the base frame, in m/s², e.g. [0, 0, -9.81]",
                    ));
            }
            model = model.with_gravity(Vector3::from(g));
        }
        if let Some(payload) = section.and_then(|d| d.payload.as_ref()) {
            if !(payload.mass.is_finite() && payload.mass >= 0.0) {
                return Err(self
                    .error(
                        "dynamics.payload.mass",
                        format!("must be ≥ 0 (got {})", payload.mass),
                    )
                    .with_hint("the payload's mass in kg"));
            }
            let com = payload.com.unwrap_or([0.0; 3]);
            if let Some(i) = com.iter().position(|v| !v.is_finite()) {
                return Err(self
                    .error(&format!("dynamics.payload.com[{i}]"), "must be finite")
                    .with_hint(
                        "the payload's centre of mass in the end-effector frame, in metres",
                    ));
            }
            model = model.with_payload(payload.mass, Vector3::from(com));
        }
        Ok(Dynamics::RigidBody(Box::new(RigidBody::new(
            model, ik_seed,
        ))))
    }
}
