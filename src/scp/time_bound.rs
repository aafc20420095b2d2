//! A lower bound on the duration of every trajectory the velocity limits allow, from the
//! end-effector's largest Cartesian speed: the evidence that a `time.max` below it cannot be
//! met, so that the solve ends `infeasible` at once instead of spending its starts.
//!
//! # The bound
//!
//! The end-effector moves at `v = Σⱼ q̇ⱼ Jⱼ(q)`, and `|Jⱼ(q)| ≤ wⱼ` in every configuration
//! ([`crate::planning::MotionBound`]: for a revolute joint the chain of home distances between
//! successive joint anchors from joint j to the end-effector, plus the reach of the prismatic
//! joints between; 1 for a prismatic joint). With `|q̇ⱼ| ≤ qd_maxⱼ`,
//!
//! ```text
//! |v| ≤ S = Σⱼ qd_maxⱼ wⱼ.
//! ```
//!
//! Waypoint k must be reached within its tolerance tol_k of p_k at its node, so between the
//! nodes of two waypoints consecutive in time the end-effector travels at least
//! `g_k = max(0, |p_{k+1} − p_k| − tol_k − tol_{k+1})`, and those stretches of time do not
//! overlap:
//!
//! ```text
//! T ≥ D / S,   D = Σ_k g_k.
//! ```
//!
//! Torques give no tighter bound here without a bound on the inertia over every configuration
//! (the rigid-body model's), so the bound uses the velocity limits alone: loose, but rigorous.

use super::discretize::Discretizer;
use super::init::{self, IK_SEED_GUESS};
use super::status::{ScpStatus, Solution, StartReport};
use super::{DenseCheck, ScpSettings, run};
use crate::planning::MotionBound;
use crate::problem::Problem;

/// Relative margin below the bound before `time.max` is called impossible: rounding in the
/// distances and sums must not turn a limit exactly at the bound into evidence.
const MARGIN: f64 = 1e-9;

/// The bound and what it is made of.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeBound {
    /// The shortest duration any trajectory can have (s).
    pub seconds: f64,
    /// The least distance the end-effector travels between the waypoint balls (m).
    pub distance: f64,
    /// The largest end-effector speed the velocity limits allow (m/s).
    pub speed: f64,
    /// Each pair of waypoints (indices, consecutive in time) with the least distance between
    /// their balls, when positive.
    pub gaps: Vec<(usize, usize, f64)>,
}

/// The bound of `problem`; `None` when the end-effector must travel no distance, or its speed
/// bound is not a positive finite number (then no duration is ruled out).
pub fn time_bound(problem: &Problem) -> Option<TimeBound> {
    let weights = MotionBound::new(problem);
    let speed: f64 = (weights.ee_weights().iter())
        .zip(&problem.limits.qd_max)
        .map(|(w, v)| w * v.abs())
        .sum();
    let mut order: Vec<usize> = (0..problem.waypoints.len()).collect();
    order.sort_by_key(|&k| problem.waypoints[k].node);
    let gaps: Vec<(usize, usize, f64)> = order
        .windows(2)
        .filter_map(|pair| {
            let (a, b) = (&problem.waypoints[pair[0]], &problem.waypoints[pair[1]]);
            let gap = (b.position - a.position).norm() - a.tolerance - b.tolerance;
            (gap > 0.0).then_some((pair[0], pair[1], gap))
        })
        .collect();
    let distance: f64 = gaps.iter().map(|g| g.2).sum();
    let seconds = distance / speed;
    (distance > 0.0 && speed > 0.0 && seconds.is_finite()).then_some(TimeBound {
        seconds,
        distance,
        speed,
        gaps,
    })
}

/// Why `problem.time.max` cannot be met, if the bound shows it.
pub fn evidence(problem: &Problem) -> Option<String> {
    let bound = time_bound(problem)?;
    let max = problem.time.max_duration;
    if max >= bound.seconds * (1.0 - MARGIN) {
        return None;
    }
    const SHOWN: usize = 6;
    let mut pairs: Vec<String> = (bound.gaps.iter().take(SHOWN))
        .map(|&(a, b, gap)| {
            let w = &problem.waypoints;
            format!("{} → {} {gap:.3} m", w[a].name, w[b].name)
        })
        .collect();
    if bound.gaps.len() > SHOWN {
        pairs.push(format!("{} more", bound.gaps.len() - SHOWN));
    }
    // Rounded up, so that the suggested limit is at least the bound.
    let at_least = (bound.seconds * 1e3).ceil() / 1e3;
    Some(format!(
        "time.max = {max} s is shorter than the end-effector needs: between the waypoints' \
         tolerance balls it travels at least {:.3} m ({}), at most {:.3} m/s (Σ qd_max × the \
         joint's reach to the end-effector), so every trajectory takes at least {:.3} s; raise \
         time.max to at least {at_least:.3} s",
        bound.distance,
        pairs.join(", "),
        bound.speed,
        bound.seconds,
    ))
}

/// The solve's result when `time.max` is below the bound: the `ik_seed` guess, not iterated,
/// with the evidence as its status (`converged` only if, against the bound, it passes the dense
/// checks).
pub(super) fn impossible(
    disc: &Discretizer,
    settings: &ScpSettings,
    check: &DenseCheck,
) -> Option<Solution> {
    let clock = std::time::Instant::now();
    let problem = disc.problem;
    let evidence = evidence(problem)?;
    let nodes_q = init::node_configurations(problem);
    let mut guess = init::timed_guess(problem, &disc.layout, nodes_q);
    guess.infeasible = Some(evidence.clone());
    let mut solution = run(disc, settings, guess, None, &mut |_| {});
    let passed = check(&solution.nodes).is_empty();
    solution.starts = vec![StartReport {
        index: 0,
        guess: IK_SEED_GUESS.into(),
        seed: 0,
        status: solution.status.code(),
        verified: passed,
        iterations: 0,
        final_time: solution.nodes.time.last().copied().unwrap_or(0.0),
    }];
    solution.ms_initial_guess = super::ms(clock);
    solution.status = if passed {
        ScpStatus::Converged
    } else {
        ScpStatus::Infeasible { evidence }
    };
    Some(solution)
}

#[cfg(test)]
mod tests;
