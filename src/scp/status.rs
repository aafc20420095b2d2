//! What the solver returns: a [`Solution`] with its [`ScpStatus`] and one [`IterationRecord`] per
//! iteration. Non-convergence is a status, not an error.

use super::conic::ConicStatus;
use crate::problem::NodeTrajectory;

/// How the SCP loop ended.
#[derive(Clone, Debug, PartialEq)]
pub enum ScpStatus {
    /// Feasible and stationary: the predicted reduction fell below tolerance.
    Converged,
    /// The iteration limit was reached first; the message says what was still violated.
    IterationLimit { violated: String },
    /// The solve's wall-clock limit (`scp.time_limit`) was reached first.
    TimeLimit { violated: String },
    /// Stationary but still violating a constraint (named in `violated`) with the penalty
    /// weights at their limit: a local failure, not a proof that the constraint cannot be met.
    Stalled { violated: String },
    /// This start cannot be timed at all (gravity alone exceeds a torque limit at one of its
    /// waypoint configurations), found before iterating: the evidence in `evidence`. Its code is
    /// `infeasible`; the verdict over the starts is [`ScpStatus::Infeasible`] only when every
    /// start that ran ended so.
    ProvablyInfeasible { evidence: String },
    /// The trust region shrank to its limit without an acceptable step.
    TrustRegionCollapsed { violated: String },
    /// The conic solver could not solve a subproblem.
    SubproblemFailed { subproblem_status: ConicStatus },
    /// The verdict over every start ([`crate::scp::solve_verified`]): no start passed the dense
    /// checks; `ended` is how the returned (best) start's loop ended, `failed` what it fails.
    NotConverged { ended: &'static str, failed: String },
    /// No start passed, and there is evidence naming a constraint that cannot be met.
    Infeasible { evidence: String },
}

impl ScpStatus {
    /// Short machine-readable name: `converged`, `iteration_limit`, `stalled`,
    /// `trust_region_collapsed`, `subproblem_failed`, `time_limit` (how one loop ended), `not_converged`,
    /// `infeasible` (the verdict over the starts).
    pub fn code(&self) -> &'static str {
        match self {
            ScpStatus::Converged => "converged",
            ScpStatus::IterationLimit { .. } => "iteration_limit",
            ScpStatus::TimeLimit { .. } => "time_limit",
            ScpStatus::Stalled { .. } => "stalled",
            ScpStatus::ProvablyInfeasible { .. } => "infeasible",
            ScpStatus::TrustRegionCollapsed { .. } => "trust_region_collapsed",
            ScpStatus::SubproblemFailed { .. } => "subproblem_failed",
            ScpStatus::NotConverged { .. } => "not_converged",
            ScpStatus::Infeasible { .. } => "infeasible",
        }
    }

    /// One sentence for people.
    pub fn message(&self) -> String {
        match self {
            ScpStatus::Converged => "converged".into(),
            ScpStatus::IterationLimit { violated } => {
                format!("iteration limit reached; still violated: {violated}")
            }
            ScpStatus::TimeLimit { violated } => {
                format!("time limit (scp.time_limit) reached; still violated: {violated}")
            }
            ScpStatus::Stalled { violated } => {
                format!(
                    "stationary but infeasible with the penalty weights at their limit; still violated: {violated}"
                )
            }
            ScpStatus::ProvablyInfeasible { evidence } => {
                format!("no feasible trajectory exists: {evidence}")
            }
            ScpStatus::TrustRegionCollapsed { violated } => {
                format!(
                    "no acceptable step even with the tightest trust region; still violated: {violated}"
                )
            }
            ScpStatus::SubproblemFailed { subproblem_status } => {
                format!("the convex subproblem could not be solved ({subproblem_status})")
            }
            ScpStatus::NotConverged { ended, failed } => {
                format!(
                    "not converged: no start passed every dense check (best start: {ended}); failed: {failed}"
                )
            }
            ScpStatus::Infeasible { evidence } => format!("infeasible: {evidence}"),
        }
    }
}

/// One SCP iteration, as written to iterations.csv.
#[derive(Clone, Debug, Default)]
pub struct IterationRecord {
    pub iteration: usize,
    /// Final time of the candidate (s), after any step extension.
    pub cost: f64,
    /// Trust-region step norm ‖δz‖₂ in scaled units.
    pub trust_step: f64,
    /// L1 norm of the virtual control the step needs: its scaled defects on the exact dynamics
    /// (the subproblem holds their linearisation; the second-order correction then removes them).
    pub virtual_control: f64,
    /// L1 norm of the virtual buffers (constraint violations of the linearised model).
    pub buffer: f64,
    pub predicted_reduction: f64,
    pub actual_reduction: f64,
    pub accepted: bool,
    /// How far along the subproblem's step the accepted trajectory lies: 1, or 2, 4, … when
    /// the doubled step lowered the merit further (`step_doublings`).
    pub step_scale: f64,
    /// Trust-region weight used for this iteration.
    pub trust_weight: f64,
    /// How the conic solver ended the subproblem's last solve.
    pub subproblem_status: ConicStatus,
    /// The conic solver's iterations, over every solve of the subproblem (screening may add
    /// rows and solve again).
    pub subproblem_iterations: u32,
    /// Wall-clock milliseconds: linearising and judging the candidates, assembling the
    /// subproblem, and solving it.
    pub ms_discretize: f64,
    pub ms_assemble: f64,
    pub ms_conic: f64,
}

/// The result of a solve.
#[derive(Clone, Debug)]
pub struct Solution {
    pub status: ScpStatus,
    pub nodes: NodeTrajectory,
    pub iterations: Vec<IterationRecord>,
    /// Milliseconds spent building the initial guess by IK.
    pub ms_initial_guess: f64,
    /// What each start did, in start order (one entry for a plain [`crate::scp::solve`]).
    pub starts: Vec<StartReport>,
}

/// One start of [`crate::scp::solve_verified`], for summary.json.
#[derive(Clone, Debug, PartialEq)]
pub struct StartReport {
    pub index: usize,
    /// Where its initial guess came from (`ik_seed`, `branches`, …).
    pub guess: String,
    /// Seed of the planner that built the guess's joint paths (0 when none did).
    pub seed: u64,
    /// How its loop ended ([`ScpStatus::code`]).
    pub status: &'static str,
    pub verified: bool,
    pub iterations: usize,
    pub final_time: f64,
}

impl Solution {
    /// Whether the loop converged.
    pub fn converged(&self) -> bool {
        self.status == ScpStatus::Converged
    }
}
