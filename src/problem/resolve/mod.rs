//! Problem file + robot model ⇒ [`Problem`] + [`ScpSettings`]: names resolved to indices, units
//! converted, defaults applied, every value checked. The only source of errors about values.
//!
//! One [`Resolver`] walks the file's sections in order — the robot's chain, limits, waypoints
//! and the grid, orientation windows, obstacles and capsules, start and IK seed, time, output,
//! the workspace box, solver settings — and owns the error reporting: every error names its key path
//! (`waypoints[2].tolerance`) and is positioned at that key's value in the file (see
//! [`ParsedProblem::error`]).

mod dynamics;
mod geometry;
mod limits;
mod robot;
pub mod sizes;
mod time;
mod waypoints;

pub use time::DEFAULT_DILATION;

use super::error::ProblemError;
use super::file::ProblemFile;
use super::read::ParsedProblem;
use super::{Problem, ScpSettings, WorkspaceBox};
use nalgebra::Vector3;

use crate::kinematics::Chain;
use crate::model::RobotModel;

/// Resolves a parsed problem file against its (already loaded) robot model.
pub fn resolve(
    parsed: &ParsedProblem,
    model: &RobotModel,
) -> Result<(Problem, ScpSettings), ProblemError> {
    let name = problem_name(parsed)?;
    let r = Resolver::new(parsed, model)?;
    r.check_counts()?;
    let limits = r.limits()?;
    let (n_nodes, waypoints) = r.waypoints()?;
    let orientation_windows = r.orientation_windows(&waypoints)?;
    let collision_margin = r.collision_margin()?;
    let obstacles = r.obstacles(collision_margin)?;
    let capsules = r.capsules()?;
    let start = r.start(&limits, &waypoints)?;
    let ik_seed = r.ik_seed(&limits)?;
    let touching_at = r.touching_at(&limits)?;
    let dynamics = r.dynamics(&ik_seed)?;
    let (self_collision, self_collision_skipped) = r.self_collision(&capsules, &touching_at)?;
    let time = r.time(n_nodes)?;
    let output_period = r.output_period()?;
    r.check_samples(time.max_duration, output_period)?;
    let scp = r.scp_settings()?;
    r.check_scp(&scp, n_nodes)?;
    let workspace = r.workspace()?;
    let problem = Problem {
        name,
        chain: r.chain,
        limits,
        dynamics,
        n_nodes,
        waypoints,
        start,
        ik_seed,
        orientation_windows,
        floor: parsed.file.floor.as_ref().map(|floor| floor.z),
        workspace,
        capsules,
        obstacles,
        self_collision,
        self_collision_margin: collision_margin,
        self_collision_skipped,
        time,
        output_period,
    };
    Ok((problem, scp))
}

/// The problem's name: the file's `name`, or the file stem.
fn problem_name(parsed: &ParsedProblem) -> Result<String, ProblemError> {
    match &parsed.file.name {
        Some(n) if n.trim().is_empty() => Err(parsed
            .error("name", "must not be empty")
            .with_hint("give the problem a name, or remove the key to use the file's name")),
        Some(n) => Ok(n.clone()),
        None => Ok(parsed
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "problem".into())),
    }
}

/// What every section needs: the file (for error positions), the model and the chain to the
/// end-effector.
struct Resolver<'a> {
    parsed: &'a ParsedProblem,
    file: &'a ProblemFile,
    model: &'a RobotModel,
    chain: Chain,
}

impl<'a> Resolver<'a> {
    /// Builds the chain to the end-effector (`robot.ee`).
    fn new(parsed: &'a ParsedProblem, model: &'a RobotModel) -> Result<Self, ProblemError> {
        Ok(Resolver {
            parsed,
            file: &parsed.file,
            model,
            chain: robot::chain(parsed, model)?,
        })
    }

    /// An error at `key`, positioned in the file (see [`ParsedProblem::error`]).
    fn error(&self, key: &str, message: impl Into<String>) -> ProblemError {
        self.parsed.error(key, message)
    }

    /// Number of chain joints.
    fn nq(&self) -> usize {
        self.chain.dof()
    }

    /// The chain's joint names, root to tip.
    fn joint_names(&self) -> Vec<&str> {
        self.chain
            .joints()
            .iter()
            .map(|j| j.name.as_str())
            .collect()
    }

    /// Checks that the per-joint array at `key` has one value per chain joint.
    fn per_joint(&self, key: &str, values: &[f64]) -> Result<(), ProblemError> {
        let nq = self.nq();
        if values.len() == nq {
            return Ok(());
        }
        Err(self
            .error(
                key,
                format!(
                    "has {} values but the chain has {nq} joints ({})",
                    values.len(),
                    self.joint_names().join(", ")
                ),
            )
            .with_hint(format!(
                "give one value per joint, in chain order ({nq} values)"
            )))
    }

    /// The `[workspace]` box, checked: finite corners, `min` below `max` on every axis.
    fn workspace(&self) -> Result<Option<WorkspaceBox>, ProblemError> {
        let Some(w) = &self.file.workspace else {
            return Ok(None);
        };
        for (key, corner) in [("workspace.min", &w.min), ("workspace.max", &w.max)] {
            if corner.iter().any(|v| !v.is_finite()) {
                return Err(self
                    .error(key, "every coordinate must be a finite number")
                    .with_hint(
                        "a corner of the box the end-effector stays in, [x, y, z] in metres",
                    ));
            }
        }
        if let Some(axis) = (0..3).find(|&i| w.min[i] >= w.max[i]) {
            let name = ["x", "y", "z"][axis];
            return Err(self
                .error(
                    "workspace.max",
                    format!(
                        "{name} = {} is not above workspace.min's {name} = {}",
                        w.max[axis], w.min[axis]
                    ),
                )
                .with_hint("`min` is the box's lower corner and `max` its upper one"));
        }
        Ok(Some(WorkspaceBox {
            min: Vector3::from(w.min),
            max: Vector3::from(w.max),
        }))
    }

    /// The `[scp]` table, checked.
    fn scp_settings(&self) -> Result<ScpSettings, ProblemError> {
        let settings = self.file.scp.clone();
        settings.validate().map_err(|e| {
            self.error(&format!("scp.{}", e.key), e.message)
                .with_hint(e.hint)
        })?;
        Ok(settings)
    }
}

/// `v ≤ 0` or NaN.
fn not_positive(v: f64) -> bool {
    v.is_nan() || v <= 0.0
}

/// A parsed problem and the FR3 v2 model, for the tests of the sections: `text` as if it were a
/// file in `problems/`.
#[cfg(test)]
fn fixture(text: &str) -> (ParsedProblem, RobotModel) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let parsed = super::read::parse(&dir.join("problems/test.toml"), text).expect("parses");
    let model = crate::model::load(&dir.join("robots/fr3v2.xml")).expect("the FR3 v2 model");
    (parsed, model)
}

/// The reference problem with the `nth` occurrence of `from` replaced by `to`.
#[cfg(test)]
fn edited_reference(nth: usize, from: &str, to: &str) -> String {
    let text = include_str!("../../../problems/fr3v2_pick_place.toml");
    let (i, _) = text.match_indices(from).nth(nth).expect("text to edit");
    format!("{}{}{}", &text[..i], to, &text[i + from.len()..])
}
