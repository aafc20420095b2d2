//! The multi-start solve: start 0 from the problem's `ik_seed` guess, when that guess reaches
//! every waypoint with a valid configuration; when it fails the dense checks (or was not
//! fit to go first), further starts from task-aware guesses (`starts/`), two at a time on the
//! available processors, until a batch holds a start that passes; a start 0 that did not go
//! first is the last resort.
//!
//! The result does not depend on thread timing: which starts run is fixed by the outcomes of
//! earlier batches only, and the returned start is chosen over every start run by (1) passing
//! the dense checks, (2) fewest failed checks, (3) least final time, (4) lowest index.
//!
//! Its status is the verdict: `converged` exactly when the returned trajectory passes every
//! dense check; otherwise `infeasible` when IK found a waypoint out of reach (the evidence
//! named), else `not_converged` with what failed. A `time.max` below the velocity limits'
//! lower bound (`time_bound.rs`) is `infeasible` before any start runs.

use std::time::Instant;

use super::discretize::Discretizer;
use super::init::{self, IK_SEED_GUESS};
use super::starts;
use super::status::{IterationRecord, ScpStatus, Solution, StartReport};
use super::{ScpSettings, ms, past, run};
use crate::problem::NodeTrajectory;
use crate::problem::Problem;

/// Planned starts on the problem's grid, at most, then continuations on a denser grid.
const FURTHER_STARTS: usize = 4;
const CONTINUATIONS: usize = 2;
/// Starts run at once.
const BATCH: usize = 2;

/// The dense verification the caller owns (the verifier is the solver's sibling): the names of
/// the checks a node trajectory fails, empty when it passes.
pub type DenseCheck<'a> = dyn Fn(&NodeTrajectory) -> Vec<String> + Sync + 'a;

/// Solves `problem` from as many starts as it takes (see the module doc), calling `observe`
/// on start 0's iterations when it runs first.
pub fn solve_verified(
    problem: &Problem,
    settings: &ScpSettings,
    check: &DenseCheck,
    observe: &mut dyn FnMut(&IterationRecord),
) -> Solution {
    let clock = Instant::now();
    let deadline = settings.deadline(clock);
    let disc = Discretizer::new(problem, settings);
    // A time limit shorter than the velocity limits allow: no start can meet it.
    if let Some(solution) = super::time_bound::impossible(&disc, settings, check) {
        return solution;
    }
    let ik_nodes = init::node_configurations(problem);
    // The `ik_seed` guess goes first only when it respects the task at the waypoints;
    // otherwise it is the last resort.
    let first_ok = starts::respects_task(problem, &ik_nodes);
    let mut ms_guess = ms(clock);
    let mut done = Vec::new();
    let ik_start = |observe: &mut dyn FnMut(&IterationRecord)| {
        let guess = init::timed_guess(problem, &disc.layout, ik_nodes.clone());
        let solution = run(&disc, settings, guess, deadline, observe);
        let failed = check(&solution.nodes);
        Outcome::new(0, IK_SEED_GUESS.into(), 0, solution, failed)
    };
    if first_ok {
        done.push(ik_start(observe));
    }
    let mut evidence = None;
    if !done.iter().any(Outcome::passed) {
        let clock = Instant::now();
        let plans = starts::plans(problem, FURTHER_STARTS, CONTINUATIONS);
        ms_guess += ms(clock);
        evidence = plans.evidence;
        // With a waypoint out of reach no start can pass: do not spend them.
        if evidence.is_none() {
            further(&disc, settings, check, &plans.starts, deadline, &mut done);
        }
    }
    if !first_ok && !done.iter().any(Outcome::passed) && (done.is_empty() || !past(deadline)) {
        done.push(ik_start(&mut |_| {}));
    }
    let starts: Vec<StartReport> = {
        let mut by_index: Vec<&Outcome> = done.iter().collect();
        by_index.sort_by_key(|o| o.index);
        by_index.into_iter().map(Outcome::report).collect()
    };
    // Gravity over a torque limit at the waypoint configurations of every start that ran is
    // evidence too (each start's own, named by the first).
    if evidence.is_none()
        && let Some(ScpStatus::ProvablyInfeasible { evidence: first }) =
            done.first().map(|o| &o.solution.status)
        && done
            .iter()
            .all(|o| matches!(o.solution.status, ScpStatus::ProvablyInfeasible { .. }))
    {
        evidence = Some(format!("{first} (so at every start tried)"));
    }
    // Some start always ran, so `done` is not empty.
    let best = (0..done.len())
        .min_by(|&a, &b| done[a].rank().total_cmp_key(&done[b].rank()))
        .unwrap_or(0);
    let best = done.swap_remove(best);
    let mut solution = best.solution;
    solution.status = if best.failed.is_empty() {
        ScpStatus::Converged
    } else if let Some(evidence) = evidence {
        ScpStatus::Infeasible { evidence }
    } else {
        ScpStatus::NotConverged {
            ended: solution.status.code(),
            failed: best.failed.join("; "),
        }
    };
    solution.ms_initial_guess = ms_guess;
    solution.starts = starts;
    solution
}

/// Runs the planned starts (indices 1, 2, …) `BATCH` at a time, until a batch holds one that
/// passes.
fn further(
    disc: &Discretizer,
    settings: &ScpSettings,
    check: &DenseCheck,
    plans: &[starts::StartPlan],
    deadline: Option<Instant>,
    done: &mut Vec<Outcome>,
) {
    let threads = crate::parallel::threads().min(BATCH);
    for (b, batch) in plans.chunks(BATCH).enumerate() {
        // At the time limit no further batch begins (but the first always runs, so that a
        // solve returns a start of its own).
        if !done.is_empty() && past(deadline) {
            break;
        }
        let results = crate::parallel::map(batch, threads, |plan| {
            let solution = planned(disc, settings, plan, deadline);
            let failed = check(&solution.nodes);
            (solution, failed)
        });
        for (i, (plan, (solution, failed))) in batch.iter().zip(results).enumerate() {
            let index = 1 + b * BATCH + i;
            done.push(Outcome::new(
                index,
                plan.guess.clone(),
                plan.seed,
                solution,
                failed,
            ));
        }
        if done.iter().any(Outcome::passed) {
            break;
        }
    }
}

/// The solve of one planned start: on the problem's grid, or first on the plan's denser grid
/// and then from that solution's configurations at the problem's nodes.
fn planned(
    disc: &Discretizer,
    settings: &ScpSettings,
    plan: &starts::StartPlan,
    deadline: Option<Instant>,
) -> Solution {
    let problem = disc.problem;
    let mut nodes_q = plan.nodes_q.clone();
    if plan.refine > 1
        && let Some(dense) = starts::refine(problem, plan.refine)
    {
        let dense_disc = Discretizer::new(&dense, settings);
        let guess = init::timed_guess(&dense, &dense_disc.layout, nodes_q);
        let first = run(&dense_disc, settings, guess, deadline, &mut |_| {});
        nodes_q = first.nodes.q.into_iter().step_by(plan.refine).collect();
    }
    let guess = init::timed_guess(problem, &disc.layout, nodes_q);
    run(disc, settings, guess, deadline, &mut |_| {})
}

/// A start that ran.
struct Outcome {
    index: usize,
    guess: String,
    seed: u64,
    solution: Solution,
    failed: Vec<String>,
}

impl Outcome {
    fn new(
        index: usize,
        guess: String,
        seed: u64,
        solution: Solution,
        failed: Vec<String>,
    ) -> Self {
        Outcome {
            index,
            guess,
            seed,
            solution,
            failed,
        }
    }

    fn passed(&self) -> bool {
        self.failed.is_empty()
    }

    fn final_time(&self) -> f64 {
        self.solution
            .nodes
            .time
            .last()
            .copied()
            .unwrap_or(f64::INFINITY)
    }

    /// The order of preference: fewer failed checks, shorter, earlier.
    fn rank(&self) -> Rank {
        Rank(self.failed.len(), self.final_time(), self.index)
    }

    fn report(&self) -> StartReport {
        StartReport {
            index: self.index,
            guess: self.guess.clone(),
            seed: self.seed,
            status: self.solution.status.code(),
            verified: self.passed(),
            iterations: self.solution.iterations.len(),
            final_time: self.final_time(),
        }
    }
}

struct Rank(usize, f64, usize);

impl Rank {
    fn total_cmp_key(&self, other: &Rank) -> std::cmp::Ordering {
        (self.0.cmp(&other.0))
            .then(self.1.total_cmp(&other.1))
            .then(self.2.cmp(&other.2))
    }
}
