//! Successive convexification: the penalised-trust-region (PTR) loop with continuous-time
//! constraint satisfaction (CTCS), convex subproblems solved by a conic solver (`conic/`).
//!
//! From the initial guess (`init.rs`), each iteration (`Ptr::iteration`):
//! 1. convexifies at the reference z: its linearisation (`discretize/`, path constraints from
//!    `constraints/`) becomes the convex subproblem (`subproblem/`), screened and solved;
//! 2. judges the step on the nonlinear problem: the candidate is corrected, linearised and
//!    valued by the exact-penalty merit (`candidate.rs`, `merit.rs`), the trust region accepts
//!    or rejects it (`trust_region.rs`), and an accepted, well-predicted step is extended;
//! 3. stops when z is stationary and feasible; stationary but infeasible, it weighs the
//!    violations ten times more, up to a limit.
//!
//! [`solve`] runs that loop once, from the `ik_seed` guess. [`solve_verified`] (what `trajopt
//! solve` runs) is the multi-start solve (`multistart.rs`): further starts from task-aware
//! guesses (`starts/`) until one passes the caller's dense verification, and the verdict
//! (`converged` ⇔ it passes) as the status; [`active_constraints`] (`active.rs`) says what set
//! the final time.

mod active;
mod candidate;
mod conic;
mod constraints;
mod correction;
mod discretize;
mod init;
mod interval;
mod joint_vec;
mod layout;
mod merit;
mod multistart;
mod quadrature;
mod sparse;
mod starts;
mod status;
mod subproblem;
mod time_bound;
mod trust_region;

use std::time::Instant;

pub use active::active_constraints;
pub use conic::ConicStatus;
pub use multistart::{DenseCheck, solve_verified};
pub use status::{IterationRecord, ScpStatus, Solution, StartReport};

use candidate::Judge;
use discretize::{Discretizer, Linearization, Workspace};
use init::InitialGuess;
use layout::Layout;
use subproblem::{Scales, Step, Subproblem, Weights};
use trust_region::Verdict;

use crate::dynamics::DynamicsModel;
use crate::problem::{NodeTrajectory, Problem, ScpSettings};

/// Largest factor the penalty weights may grow to, relative to their initial values.
const PENALTY_GROWTH_LIMIT: f64 = 1e4;

/// Solves `problem` from the initial guess of `problem.ik_seed`, calling `observe` after every
/// iteration. Never fails: how it ended is the solution's [`ScpStatus`]. One start, no dense
/// verification: [`solve_verified`] is the multi-start solve the command line runs.
pub fn solve(
    problem: &Problem,
    settings: &ScpSettings,
    observe: &mut dyn FnMut(&IterationRecord),
) -> Solution {
    let clock = Instant::now();
    let disc = Discretizer::new(problem, settings);
    let guess = init::initial_guess(problem, &disc.layout);
    let ms_initial_guess = ms(clock);
    let mut solution = run(&disc, settings, guess, settings.deadline(clock), observe);
    solution.ms_initial_guess = ms_initial_guess;
    solution.starts = vec![StartReport {
        index: 0,
        guess: init::IK_SEED_GUESS.into(),
        seed: 0,
        status: solution.status.code(),
        verified: false,
        iterations: solution.iterations.len(),
        final_time: solution.nodes.time.last().copied().unwrap_or(0.0),
    }];
    solution
}

/// The PTR loop from `guess` to its end (no loop when the guess itself shows that its
/// configurations cannot be held against gravity).
fn run(
    disc: &Discretizer,
    settings: &ScpSettings,
    guess: InitialGuess,
    deadline: Option<Instant>,
    observe: &mut dyn FnMut(&IterationRecord),
) -> Solution {
    let problem = disc.problem;
    if let Some(evidence) = guess.infeasible {
        return Solution {
            status: ScpStatus::ProvablyInfeasible { evidence },
            nodes: node_trajectory(problem, &disc.layout, &guess.z),
            iterations: Vec::new(),
            ms_initial_guess: 0.0,
            starts: Vec::new(),
        };
    }
    let mut ptr = Ptr::new(disc, settings, guess);
    let mut records = Vec::new();
    let mut status = None;
    for iteration in 1..=settings.max_iterations {
        let (record, ended) = ptr.iteration(iteration);
        observe(&record);
        records.push(record);
        if ended.is_some() {
            status = ended;
            break;
        }
        if past(deadline) {
            status = Some(ScpStatus::TimeLimit {
                violated: ptr.violated(),
            });
            break;
        }
    }
    let status = status.unwrap_or_else(|| ScpStatus::IterationLimit {
        violated: ptr.violated(),
    });
    Solution {
        status,
        nodes: node_trajectory(problem, &disc.layout, &ptr.z),
        iterations: records,
        ms_initial_guess: 0.0,
        starts: Vec::new(),
    }
}

/// Whether the solve's time limit, if it has one, has passed.
fn past(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d)
}

/// The state of the PTR loop: the reference trajectory z with its linearisation, the weights,
/// and what the next iteration reuses.
struct Ptr<'a> {
    disc: &'a Discretizer<'a>,
    settings: &'a ScpSettings,
    subproblem: Subproblem,
    weights: Weights,
    z: Vec<f64>,
    lin: Linearization,
    /// Where linearisations evaluate their points, and a second workspace that judges a
    /// doubled step on another processor while the first judges the step itself.
    ws: Workspace,
    spare: Option<Workspace>,
    /// The step expected next, for the screening to look ahead along.
    trend: Option<Vec<f64>>,
    inv_inertia: Vec<f64>,
}

impl<'a> Ptr<'a> {
    fn new(disc: &'a Discretizer<'a>, settings: &'a ScpSettings, guess: InitialGuess) -> Self {
        let mut ws = disc.workspace();
        let spare = (settings.step_doublings > 0 && crate::parallel::threads() > 1)
            .then(|| disc.workspace());
        let lin = disc.linearize(&mut ws, &guess.z);
        Ptr {
            disc,
            settings,
            subproblem: Subproblem::new(disc, settings, &guess.start),
            weights: Weights::initial(settings),
            z: guess.z,
            lin,
            ws,
            spare,
            trend: None,
            inv_inertia: disc.inv_inertia.clone(),
        }
    }

    /// One iteration: convexify at z and solve the subproblem, judge its step on the nonlinear
    /// problem and take it or not, then decide whether to stop. Returns the iteration's record
    /// and, if the loop ends here, how.
    fn iteration(&mut self, iteration: usize) -> (IterationRecord, Option<ScpStatus>) {
        let mut record = IterationRecord {
            iteration,
            trust_weight: self.weights.trust,
            ..Default::default()
        };
        let scales = merit::scales(self.disc.problem, &self.disc.layout, &self.z);
        let step = self.solve_subproblem(&scales, &mut record);
        if !step.solved() {
            let status = ScpStatus::SubproblemFailed {
                subproblem_status: step.status,
            };
            return (record, Some(status));
        }
        let (verdict, stationary, next_trust) = self.judge_step(&step, &scales, &mut record);
        let ended = self.ended(verdict, stationary);
        self.weights.trust = next_trust;
        (record, ended)
    }

    /// The subproblem at z, screened, assembled and solved.
    fn solve_subproblem(&mut self, scales: &Scales, record: &mut IterationRecord) -> Step {
        let t = Instant::now();
        let (disc, z) = (self.disc, &self.z);
        self.subproblem
            .assemble(disc, z, self.trend.as_deref(), &self.lin);
        record.ms_assemble = ms(t);
        let t = Instant::now();
        let step = self
            .subproblem
            .solve(disc, z, &self.lin, scales, &self.weights);
        record.ms_conic = ms(t);
        record.subproblem_status = step.status;
        record.subproblem_iterations = step.iterations;
        step
    }

    /// Judges the step on the nonlinear problem (its merit against the model's) and takes it if
    /// accepted, extended while it keeps paying off; returns the trust region's verdict, whether
    /// z is stationary for the penalised problem, and the next trust weight.
    fn judge_step(
        &mut self,
        step: &Step,
        scales: &Scales,
        record: &mut IterationRecord,
    ) -> (Verdict, bool, f64) {
        let (disc, settings) = (self.disc, self.settings);
        let merit = merit::merit(
            disc,
            &self.subproblem,
            &self.lin,
            &self.z,
            scales,
            &self.weights,
        );
        let t = Instant::now();
        let judge = Judge {
            sub: &self.subproblem,
            scales,
            weights: &self.weights,
            settings,
            inv_inertia: &self.inv_inertia,
        };
        let workspaces = (&mut self.ws, self.spare.as_mut());
        let (candidate, doubled) = judge.candidates(disc, workspaces, &self.z, &step.z);
        record.ms_discretize = ms(t);
        let predicted = merit - step.model_merit;
        let actual = merit - candidate.merit;
        record.cost = total_time(&disc.layout, &candidate.z);
        record.trust_step = step.trust_step;
        record.virtual_control = merit::step_defect(disc, &step.z, scales);
        record.buffer = step.buffer;
        record.predicted_reduction = predicted;
        record.actual_reduction = actual;
        record.step_scale = 1.0;
        // Stationary for the penalised problem: done if feasible, else weigh violations more.
        let stationary = predicted.abs() <= settings.tol_reduction * merit.abs().max(1.0);
        let (verdict, mut next_trust) =
            trust_region::judge(settings, predicted, actual, self.weights.trust);
        record.accepted = verdict == Verdict::Accept;
        if record.accepted {
            let mut taken = candidate;
            if actual > settings.rho[1] * predicted {
                let t = Instant::now();
                record.step_scale =
                    judge.extend(disc, &mut self.ws, &self.z, &step.z, &mut taken, doubled);
                record.ms_discretize += ms(t);
                // A step that held up at s times its length was s times too short, and the
                // trust term's step goes as 1/weight.
                next_trust = (next_trust / record.step_scale).max(settings.trust_weight_bounds[0]);
                record.cost = total_time(&disc.layout, &taken.z);
            }
            // The next step, expected as long as the subproblem's step at the next weight:
            // the one taken, times the weight it was solved at over the next.
            let growth = self.weights.trust / (next_trust * record.step_scale);
            self.trend = Some(
                (taken.z.iter().zip(&self.z))
                    .map(|(a, b)| growth * (a - b))
                    .collect(),
            );
            self.z = taken.z;
            self.lin = taken.lin;
        }
        (verdict, stationary, next_trust)
    }

    /// How the loop ends after an iteration, if it does: converged when stationary and
    /// feasible; when stationary but infeasible, the penalty weights grow tenfold, up to their
    /// limit; a rejected step at the tightest trust region ends it too.
    fn ended(&mut self, verdict: Verdict, stationary: bool) -> Option<ScpStatus> {
        let settings = self.settings;
        let violation = self.violation();
        if stationary {
            match violation {
                None => Some(ScpStatus::Converged),
                Some(_) if self.weights.buffer < settings.lam_vb * PENALTY_GROWTH_LIMIT => {
                    self.weights.virtual_control *= 10.0;
                    self.weights.buffer *= 10.0;
                    None
                }
                Some(violated) => Some(ScpStatus::Stalled { violated }),
            }
        } else if verdict == Verdict::Reject
            && self.weights.trust >= settings.trust_weight_bounds[1]
        {
            let violated = violation.unwrap_or_else(|| NOTHING_VIOLATED.into());
            Some(ScpStatus::TrustRegionCollapsed { violated })
        } else {
            None
        }
    }

    /// The worst violation at z, if any.
    fn violation(&self) -> Option<String> {
        let (disc, sub) = (self.disc, &self.subproblem);
        merit::violations(disc, sub, &self.lin, &self.z, self.settings)
    }

    /// What is still violated at z, for a status.
    fn violated(&self) -> String {
        self.violation().unwrap_or_else(|| NOTHING_VIOLATED.into())
    }
}

/// What an unconverged status names when z is feasible.
const NOTHING_VIOLATED: &str = "nothing (feasible, but not stationary)";

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

fn total_time(layout: &Layout, z: &[f64]) -> f64 {
    z[layout.t_final()]
}

/// The physical node trajectory: h = T r, q̇ = w / T, q̈ = a / (T² s), and the model's torques:
/// a / T² for the diagonal model (its torque is the control), ID(q, q̇, q̈) otherwise.
fn node_trajectory(problem: &Problem, layout: &Layout, z: &[f64]) -> NodeTrajectory {
    let n = layout.nq;
    let t_final = z[layout.t_final()];
    let durations: Vec<f64> = (0..layout.n_intervals())
        .map(|k| t_final * z[layout.r(k)])
        .collect();
    let mut time = vec![0.0];
    for d in &durations {
        time.push(time.last().copied().unwrap_or(0.0) + d);
    }
    let column = |offset: usize, scale: f64| -> Vec<Vec<f64>> {
        (0..layout.n_nodes)
            .map(|k| {
                z[layout.node(k)][offset..offset + n]
                    .iter()
                    .map(|v| v / scale)
                    .collect()
            })
            .collect()
    };
    let (q, qd, scaled) = (
        column(0, 1.0),
        column(n, t_final),
        column(2 * n, t_final * t_final),
    );
    let dynamics = &problem.dynamics;
    let s = dynamics.nominal_inertia();
    let qdd: Vec<Vec<f64>> = (scaled.iter())
        .map(|u| u.iter().zip(s).map(|(u, s)| u / s).collect())
        .collect();
    let tau = if dynamics.diagonal().is_some() {
        scaled
    } else {
        let mut data = dynamics.data();
        (0..layout.n_nodes)
            .map(|k| {
                let mut tau = vec![0.0; n];
                dynamics.torque(&mut data, &q[k], &qd[k], &qdd[k], &mut tau);
                tau
            })
            .collect()
    };
    NodeTrajectory {
        time,
        durations,
        q,
        qd,
        qdd,
        tau,
    }
}

/// The reference problem of the repository, for the solver's unit tests.
#[cfg(test)]
fn reference_problem() -> (Problem, ScpSettings) {
    crate::problem::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/problems/fr3v2_pick_place.toml"
    )))
    .unwrap_or_else(|e| panic!("{e}"))
}
