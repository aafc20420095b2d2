//! `[robot]`: the chain to the end-effector, the fixed start, and the IK seed.

use super::super::error::ProblemError;
use super::super::file::JointValues;
use super::super::read::ParsedProblem;
use super::super::{JointLimits, Waypoint};
use super::Resolver;
use crate::kinematics::{Chain, fk};
use crate::model::RobotModel;

/// The chain from the model's root to `robot.ee` (default: the model's unique leaf).
pub(super) fn chain(parsed: &ParsedProblem, model: &RobotModel) -> Result<Chain, ProblemError> {
    let ee = parsed.file.robot.ee.as_deref();
    let chain = Chain::from_model(model, ee).map_err(|source| {
        let key = if ee.is_some() {
            "robot.ee"
        } else {
            "robot.model"
        };
        parsed.model_error(key, "cannot build the kinematic chain", source)
    })?;
    if chain.dof() == 0 {
        return Err(parsed
            .error(
                "robot.ee",
                format!(
                    "the chain to end-effector '{}' has no movable joints",
                    chain.ee_name()
                ),
            )
            .with_hint("choose an end-effector further from the root"));
    }
    Ok(chain)
}

impl Resolver<'_> {
    /// `robot.start`: within the limits, and at the first waypoint (which sits at node 0).
    pub(super) fn start(
        &self,
        limits: &JointLimits,
        waypoints: &[Waypoint],
    ) -> Result<Option<Vec<f64>>, ProblemError> {
        let Some(q) = &self.file.robot.start else {
            return Ok(None);
        };
        self.per_joint("robot.start", q)?;
        let names = self.joint_names();
        for i in 0..self.nq() {
            let (lo, hi) = (limits.q_min[i], limits.q_max[i]);
            if !(q[i] >= lo && q[i] <= hi) {
                return Err(self
                    .error(
                        &format!("robot.start[{i}]"),
                        format!(
                            "joint {}: {} is outside the limits [{lo}, {hi}]",
                            names[i], q[i]
                        ),
                    )
                    .with_hint("the start configuration must satisfy limits.q_min/q_max"));
            }
        }
        let p = fk(&self.chain, q).translation.vector;
        let w0 = &waypoints[0];
        let d = (p - w0.position).norm();
        if d > w0.tolerance {
            return Err(self.error(
                "robot.start",
                format!(
                    "puts the end-effector at ({:.4}, {:.4}, {:.4}), {d:.4} m from the first waypoint '{}' (tolerance {} m)",
                    p.x, p.y, p.z, w0.name, w0.tolerance
                ),
            )
            .with_hint("the first waypoint is reached at node 0, where the arm is at the start: move the waypoint, or drop robot.start to solve for it by IK"));
        }
        Ok(Some(q.clone()))
    }

    /// `robot.ik_seed` (joint values or a keyframe of the model; default zeros), clipped into
    /// the position limits.
    pub(super) fn ik_seed(&self, limits: &JointLimits) -> Result<Vec<f64>, ProblemError> {
        let seed = match &self.file.robot.ik_seed {
            None => vec![0.0; self.nq()],
            Some(JointValues::Values(v)) => {
                self.per_joint("robot.ik_seed", v)?;
                v.clone()
            }
            Some(JointValues::Keyframe(k)) => self.keyframe("robot.ik_seed", k)?,
        };
        Ok(clip(seed, limits))
    }

    /// `self_collision.touching_at`: where the pairs that touch are excluded (joint values or a
    /// keyframe; default the model's `home` keyframe when it has one, else q = 0), clipped into
    /// the position limits, and how it is named in the reasons.
    pub(super) fn touching_at(
        &self,
        limits: &JointLimits,
    ) -> Result<(Vec<f64>, String), ProblemError> {
        const KEY: &str = "self_collision.touching_at";
        let given = self
            .file
            .self_collision
            .as_ref()
            .and_then(|s| s.touching_at.as_ref());
        let (q, name) = match given {
            Some(JointValues::Values(v)) => {
                self.per_joint(KEY, v)?;
                (
                    v.clone(),
                    "the configuration self_collision.touching_at".into(),
                )
            }
            Some(JointValues::Keyframe(k)) => (self.keyframe(KEY, k)?, format!("keyframe '{k}'")),
            None if self.model.keyframes.iter().any(|k| k.name == "home") => {
                (self.keyframe(KEY, "home")?, "keyframe 'home'".into())
            }
            None => (vec![0.0; self.nq()], "q = 0".into()),
        };
        Ok((clip(q, limits), name))
    }

    /// The chain's joint values in the model's keyframe `name`, for the file's key `key`.
    fn keyframe(&self, key: &str, name: &str) -> Result<Vec<f64>, ProblemError> {
        let keyframes = &self.model.keyframes;
        let Some(frame) = keyframes.iter().find(|k| k.name == name) else {
            let hint = if keyframes.is_empty() {
                format!("the model has no keyframes: give {key} as joint values")
            } else {
                let names: Vec<&str> = keyframes.iter().map(|k| k.name.as_str()).collect();
                format!("the model's keyframes: {}", names.join(", "))
            };
            return Err(self
                .error(key, format!("no keyframe named '{name}' in the model"))
                .with_hint(hint));
        };
        self.joint_names()
            .iter()
            .map(|j| {
                let value = frame.qpos.iter().find(|(n, _)| n == j).map(|(_, v)| *v);
                value.ok_or_else(|| {
                    self.error(key, format!("keyframe '{name}' has no value for joint {j}"))
                        .with_hint(format!("give {key} as joint values instead"))
                })
            })
            .collect()
    }
}

/// `q` clipped into the position limits.
fn clip(q: Vec<f64>, limits: &JointLimits) -> Vec<f64> {
    (q.into_iter().enumerate())
        .map(|(i, v)| v.clamp(limits.q_min[i], limits.q_max[i]))
        .collect()
}
