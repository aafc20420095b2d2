//! `[limits]`: position bounds (the model's ranges, or tighter), velocity and torque bounds (a
//! number, one per joint, or the model's).

use super::super::JointLimits;
use super::super::error::ProblemError;
use super::super::file::{FromModel, PerJoint};
use super::{Resolver, not_positive};

/// Which end of a joint range.
#[derive(Clone, Copy)]
enum Side {
    Lower,
    Upper,
}
impl Resolver<'_> {
    /// The joint limits, each checked against the model.
    pub(super) fn limits(&self) -> Result<JointLimits, ProblemError> {
        let lim = &self.file.limits;
        let q_min = self.position_bounds(lim.q_min.as_deref(), Side::Lower)?;
        let q_max = self.position_bounds(lim.q_max.as_deref(), Side::Upper)?;
        let names = self.joint_names();
        for i in 0..self.nq() {
            if q_min[i] >= q_max[i] {
                let side = if lim.q_min.is_some() {
                    "q_min"
                } else {
                    "q_max"
                };
                return Err(self
                    .error(
                        &format!("limits.{side}[{i}]"),
                        format!(
                            "joint {}: q_min = {} is not below q_max = {}",
                            names[i], q_min[i], q_max[i]
                        ),
                    )
                    .with_hint("every joint needs q_min < q_max"));
            }
        }
        Ok(JointLimits {
            q_min,
            q_max,
            qd_max: self.qd_max()?,
            tau_max: self.tau_max()?,
        })
    }

    /// One positive value per joint at `key` (`limits.inertia`).
    pub(super) fn per_joint_positive_values(
        &self,
        key: &str,
        values: &[f64],
    ) -> Result<Vec<f64>, ProblemError> {
        self.per_joint_positive(key, &PerJoint::Each(values.to_vec()))
    }

    /// `limits.q_min` or `limits.q_max`: the file's values, checked against the model's ranges,
    /// or the model's ranges.
    fn position_bounds(&self, given: Option<&[f64]>, side: Side) -> Result<Vec<f64>, ProblemError> {
        let (name, end) = match side {
            Side::Lower => ("q_min", 0),
            Side::Upper => ("q_max", 1),
        };
        let key = format!("limits.{name}");
        let Some(values) = given else {
            return self.model_ranges(&key, end);
        };
        self.per_joint(&key, values)?;
        for (i, (j, &v)) in self.chain.joints().iter().zip(values).enumerate() {
            let Some(range) = j.limits else { continue };
            let (outside, word) = match side {
                Side::Lower => (v < range[0] - 1e-9, "below"),
                Side::Upper => (v > range[1] + 1e-9, "above"),
            };
            if outside {
                return Err(self
                    .error(
                        &format!("{key}[{i}]"),
                        format!(
                            "joint {}: {v} is {word} the model's range [{}, {}]",
                            j.name, range[0], range[1]
                        ),
                    )
                    .with_hint("limits may only tighten the model's joint range"));
            }
        }
        Ok(values.to_vec())
    }

    /// End `end` (0 lower, 1 upper) of every chain joint's range in the model.
    fn model_ranges(&self, key: &str, end: usize) -> Result<Vec<f64>, ProblemError> {
        self.chain
            .joints()
            .iter()
            .map(|j| {
                j.limits.map(|r| r[end]).ok_or_else(|| {
                    self.error(
                        key,
                        format!("missing, and the model gives no range for joint {}", j.name),
                    )
                    .with_hint("give limits.q_min and limits.q_max (rad or m, one value per joint)")
                })
            })
            .collect()
    }

    /// `limits.qd_max`, or the model's velocity limits.
    fn qd_max(&self) -> Result<Vec<f64>, ProblemError> {
        if let Some(v) = &self.file.limits.qd_max {
            return self.per_joint_positive("limits.qd_max", v);
        }
        self.chain
            .joints()
            .iter()
            .map(|j| match j.velocity {
                Some(v) if v > 0.0 && v.is_finite() => Ok(v),
                _ => Err(self
                    .error(
                        "limits.qd_max",
                        format!(
                            "missing, and the model gives no velocity limit for joint {}",
                            j.name
                        ),
                    )
                    .with_hint(
                        "add qd_max = 2.5 (rad/s or m/s for every joint) or an array with one value per joint",
                    )),
            })
            .collect()
    }

    /// `limits.tau_max`: a number, one per joint, or the model's effort limits (the default).
    fn tau_max(&self) -> Result<Vec<f64>, ProblemError> {
        let key = "limits.tau_max";
        match &self.file.limits.tau_max {
            Some(FromModel::All(v)) => return self.per_joint_positive(key, &PerJoint::All(*v)),
            Some(FromModel::Each(v)) => {
                return self.per_joint_positive(key, &PerJoint::Each(v.clone()));
            }
            None | Some(FromModel::Model) => {}
        }
        self.chain
            .joints()
            .iter()
            .map(|j| match j.effort {
                Some(v) if v > 0.0 && v.is_finite() => Ok(v),
                other => {
                    let what = match other {
                        Some(v) => format!("an unusable effort limit ({v})"),
                        None => "no effort limit".into(),
                    };
                    Err(self
                        .error(
                            key,
                            format!("\"model\", but the model gives {what} for joint {}", j.name),
                        )
                        .with_hint("give tau_max as a number (N·m or N, every joint) or an array with one value per joint"))
                }
            })
            .collect()
    }

    /// One positive number for every joint, or one positive number per joint.
    fn per_joint_positive(&self, key: &str, value: &PerJoint) -> Result<Vec<f64>, ProblemError> {
        match value {
            PerJoint::All(v) if not_positive(*v) => Err(self
                .error(
                    key,
                    format!("must be > 0 (got {})", crate::diagnostic::Num(*v)),
                )
                .with_hint(positive_hint(key))),
            PerJoint::All(v) => Ok(vec![*v; self.nq()]),
            PerJoint::Each(values) => {
                self.per_joint(key, values)?;
                match values.iter().position(|v| not_positive(*v)) {
                    Some(i) => Err(self
                        .error(
                            &format!("{key}[{i}]"),
                            format!("must be > 0 (got {})", crate::diagnostic::Num(values[i])),
                        )
                        .with_hint(positive_hint(key))),
                    None => Ok(values.clone()),
                }
            }
        }
    }
}

/// The fix for a per-joint value at `key` that is not positive: what it means, in its units.
fn positive_hint(key: &str) -> String {
    let what = match key.rsplit('.').next().unwrap_or(key) {
        "qd_max" => "the speed limit of each joint, in rad/s (m/s for a sliding joint)",
        "tau_max" => "the torque limit of each joint, in N·m (N for a sliding joint)",
        "inertia" => "the inertia each joint drives, in kg·m² (kg for a sliding joint)",
        _ => "a positive bound per joint",
    };
    format!("{what}: one positive number for every joint, or an array of one per joint")
}
