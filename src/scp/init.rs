//! The initial guess: sequential damped-least-squares IK through waypoints interpolated to every
//! node, then the velocities and torques that make those nodes follow the dynamics exactly.

use nalgebra::{Isometry3, Translation3};

use super::correction::consistent_motion;

use super::layout::Layout;
use crate::kinematics::ik::{self, IkSettings};
use crate::problem::Problem;

/// How [`initial_guess`]'s guess is named in a start's report.
pub const IK_SEED_GUESS: &str = "ik_seed";

/// The initial trajectory vector and the starting configuration it fixes.
pub struct InitialGuess {
    pub z: Vec<f64>,
    pub start: Vec<f64>,
}

/// Builds the guess; the start is `problem.start` or the IK solution at the first waypoint.
pub fn initial_guess(problem: &Problem, layout: &Layout) -> InitialGuess {
    guess_from_nodes(problem, layout, ik_nodes(problem))
}

/// One configuration per node by IK, each seeded with the previous node's solution (the first
/// with `problem.ik_seed`), towards the interpolated waypoint poses.
pub fn ik_nodes(problem: &Problem) -> Vec<Vec<f64>> {
    let limits = &problem.limits;
    let settings = IkSettings::default();
    let mut seed = problem.ik_seed.clone();
    let mut nodes_q = Vec::with_capacity(problem.n_nodes);
    for k in 0..problem.n_nodes {
        let target = node_target(problem, k);
        let solution = ik::solve(
            &problem.chain,
            &target,
            &seed,
            &limits.q_min,
            &limits.q_max,
            &settings,
        );
        seed = solution.q.clone();
        nodes_q.push(solution.q);
    }
    nodes_q
}

/// The guess through the given node configurations (`problem.start`, when fixed, replaces the
/// first), timed within the limits, with velocities and torques that follow the dynamics.
pub fn guess_from_nodes(
    problem: &Problem,
    layout: &Layout,
    mut nodes_q: Vec<Vec<f64>>,
) -> InitialGuess {
    let n = problem.nq();
    let limits = &problem.limits;
    let start = match &problem.start {
        Some(q) => q.clone(),
        None => nodes_q[0].clone(),
    };
    nodes_q[0] = start.clone();
    let durations = interval_durations(problem, &nodes_q);
    let t_final: f64 = durations.iter().sum();
    let mut z = vec![0.0; layout.n_trajectory()];
    z[layout.t_final()] = t_final;
    for (k, &h) in durations.iter().enumerate() {
        z[layout.r(k)] = h / t_final;
    }
    for j in 0..n {
        let q: Vec<f64> = nodes_q.iter().map(|q| q[j]).collect();
        let (qd, tau) = consistent_motion(&q, &durations, 1.0 / problem.inertia[j])
            .unwrap_or_else(|| (vec![0.0; problem.n_nodes], vec![0.0; problem.n_nodes]));
        for k in 0..problem.n_nodes {
            z[layout.q(k, j)] = q[k];
            z[layout.w(k, j)] = t_final * qd[k].clamp(-limits.qd_max[j], limits.qd_max[j]);
            z[layout.a(k, j)] =
                t_final * t_final * tau[k].clamp(-limits.tau_max[j], limits.tau_max[j]);
        }
    }
    InitialGuess { z, start }
}

/// Interval durations for the guess: each segment between waypoints gets time in proportion to
/// its largest joint travel over the velocity limit, then all are scaled together until the
/// consistent motion keeps every node velocity and torque within its limit (time scaling by α
/// divides velocities by α and torques by α²), within the problem's duration bounds.
fn interval_durations(problem: &Problem, nodes_q: &[Vec<f64>]) -> Vec<f64> {
    let limits = &problem.limits;
    let [h_min, h_max] = problem.interval_bounds();
    let intervals = problem.n_nodes - 1;
    let travel = |k: usize| -> f64 {
        (0..problem.nq())
            .map(|j| (nodes_q[k + 1][j] - nodes_q[k][j]).abs() / limits.qd_max[j])
            .fold(0.0, f64::max)
    };
    // Half the travel time at full speed per interval is a scale-free start; α fixes the scale.
    let mut durations: Vec<f64> = (0..intervals).map(|k| travel(k).max(1e-3)).collect();
    for _ in 0..3 {
        let mut alpha: f64 = 0.0;
        for j in 0..problem.nq() {
            let q: Vec<f64> = nodes_q.iter().map(|q| q[j]).collect();
            let Some((qd, tau)) = consistent_motion(&q, &durations, 1.0 / problem.inertia[j])
            else {
                continue;
            };
            let v = qd.iter().fold(0.0, |a: f64, v| a.max(v.abs())) / limits.qd_max[j];
            let t = tau.iter().fold(0.0, |a: f64, t| a.max(t.abs())) / limits.tau_max[j];
            alpha = alpha.max(v).max(t.sqrt());
        }
        // A margin of 20 % keeps the guess's interior velocities inside their limits too.
        let alpha = 1.2 * alpha.max(1e-6);
        for d in &mut durations {
            *d = (*d * alpha).clamp(h_min, h_max);
        }
    }
    let total: f64 = durations.iter().sum();
    if total > problem.time.max_duration {
        let shrink = problem.time.max_duration / total;
        for d in &mut durations {
            *d = (*d * shrink).max(h_min);
        }
    }
    durations
}

/// The end-effector pose wanted at node k: waypoints at their nodes, linear interpolation of
/// positions and slerp of orientations in between.
fn node_target(problem: &Problem, k: usize) -> Isometry3<f64> {
    let waypoints = &problem.waypoints;
    let next = waypoints
        .iter()
        .position(|w| w.node >= k)
        .unwrap_or(waypoints.len() - 1);
    let b = &waypoints[next];
    if next == 0 || b.node == k {
        return Isometry3::from_parts(Translation3::from(b.position), b.orientation);
    }
    let a = &waypoints[next - 1];
    let s = (k - a.node) as f64 / (b.node - a.node) as f64;
    let position = a.position + (b.position - a.position) * s;
    let orientation = a
        .orientation
        .try_slerp(&b.orientation, s, 1e-9)
        .unwrap_or(b.orientation);
    Isometry3::from_parts(Translation3::from(position), orientation)
}
