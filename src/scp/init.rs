//! The initial guess, in two stages with one boundary between them:
//!
//! 1. [`node_configurations`]: which configuration the arm is in at each node — sequential
//!    damped-least-squares IK through the waypoints interpolated to every node;
//! 2. [`timed_guess`]: those configurations timed — interval durations, and the node velocities
//!    and accelerations that make the nodes follow the motion exactly, slowed down as a whole
//!    until the guess keeps the velocity limits and the dynamics model's torque limits.
//!
//! Time scaling by α (every duration × α) divides velocities by α and accelerations by α², so
//! the torque of the same path becomes A/α² + B/α + G ([`TimeScaling`]): the inertial part falls
//! fastest, damping slower, and gravity not at all. A waypoint where gravity alone needs more
//! than a joint's limit cannot be held however slowly the arm moves: the problem is then
//! infeasible, and [`timed_guess`] says so with that evidence.

use nalgebra::{Isometry3, Translation3};

use super::correction::consistent_motion;
use super::interval::{IntervalPoint, IntervalRef};
use super::layout::Layout;
use crate::dynamics::{DynamicsModel, TimeScaling};
use crate::kinematics::ik::{self, IkSettings};
use crate::problem::Problem;

/// How [`initial_guess`]'s guess is named in a start's report.
pub const IK_SEED_GUESS: &str = "ik_seed";

/// The initial trajectory vector and the starting configuration it fixes.
pub struct InitialGuess {
    pub z: Vec<f64>,
    pub start: Vec<f64>,
    /// Why no trajectory through these configurations can exist, if so: a waypoint where
    /// gravity alone exceeds a torque limit (the guess is timed without it).
    pub infeasible: Option<String>,
}

/// Where the scaled torques of a guess are looked at within each interval, besides the nodes
/// (σ = t/h). The diagonal model's torque is linear between nodes, so its nodes are enough.
const TORQUE_SAMPLES: [f64; 3] = [0.25, 0.5, 0.75];

/// Slack on the time scaling: 20 % slower than the limits allow keeps the guess's interior
/// velocities and torques inside their limits too.
const SLACK: f64 = 1.2;

/// The guess: [`node_configurations`] timed by [`timed_guess`].
pub fn initial_guess(problem: &Problem, layout: &Layout) -> InitialGuess {
    timed_guess(problem, layout, node_configurations(problem))
}

/// The configuration at every node, node 0 the start (`problem.start`, or the IK solution at the
/// first waypoint): IK onto [`node_target`] node after node, each seeded by the last.
pub fn node_configurations(problem: &Problem) -> Vec<Vec<f64>> {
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
    if let Some(q) = &problem.start {
        nodes_q[0] = q.clone();
    }
    nodes_q
}

/// The trajectory vector through `nodes_q` (one configuration per node; `problem.start`, when
/// fixed, replaces the first): durations from [`interval_durations`], and per joint the node
/// velocities and accelerations of the motion through the configurations
/// ([`consistent_motion`]), velocities clipped to their limits (and the diagonal model's torques
/// to theirs); `infeasible` when gravity alone exceeds a torque limit at a waypoint.
pub fn timed_guess(problem: &Problem, layout: &Layout, mut nodes_q: Vec<Vec<f64>>) -> InitialGuess {
    if let Some(q) = &problem.start {
        nodes_q[0] = q.clone();
    }
    let n = problem.nq();
    let limits = &problem.limits;
    let inertia = problem.dynamics.nominal_inertia();
    let (durations, infeasible) = interval_durations(problem, &nodes_q);
    let t_final: f64 = durations.iter().sum();
    let mut z = vec![0.0; layout.n_trajectory()];
    z[layout.t_final()] = t_final;
    for (k, &h) in durations.iter().enumerate() {
        z[layout.r(k)] = h / t_final;
    }
    // The diagonal model's control is its torque, boxed at the nodes.
    let torque_boxes = problem.dynamics.diagonal().is_some();
    for j in 0..n {
        let q: Vec<f64> = nodes_q.iter().map(|q| q[j]).collect();
        let (qd, u) = consistent_motion(&q, &durations, 1.0 / inertia[j])
            .unwrap_or_else(|| (vec![0.0; problem.n_nodes], vec![0.0; problem.n_nodes]));
        let u_max = if torque_boxes {
            limits.tau_max[j]
        } else {
            f64::INFINITY
        };
        for k in 0..problem.n_nodes {
            z[layout.q(k, j)] = q[k];
            z[layout.w(k, j)] = t_final * qd[k].clamp(-limits.qd_max[j], limits.qd_max[j]);
            z[layout.a(k, j)] = t_final * t_final * u[k].clamp(-u_max, u_max);
        }
    }
    let start = nodes_q.into_iter().next().unwrap_or_default();
    InitialGuess {
        z,
        start,
        infeasible,
    }
}

/// Interval durations for the guess: each segment between waypoints gets time in proportion to
/// its largest joint travel over the velocity limit, then all are scaled together by the α that
/// keeps every velocity and torque of the consistent motion within its limit (with [`SLACK`]),
/// within the problem's duration bounds (three rounds, as the bounds clip); with the evidence
/// of a waypoint gravity alone keeps out of reach, if any.
fn interval_durations(problem: &Problem, nodes_q: &[Vec<f64>]) -> (Vec<f64>, Option<String>) {
    let limits = &problem.limits;
    let [h_min, h_max] = problem.interval_bounds();
    let intervals = problem.n_nodes - 1;
    let inertia = problem.dynamics.nominal_inertia();
    let travel = |k: usize| -> f64 {
        (0..problem.nq())
            .map(|j| (nodes_q[k + 1][j] - nodes_q[k][j]).abs() / limits.qd_max[j])
            .fold(0.0, f64::max)
    };
    // Half the travel time at full speed per interval is a scale-free start; α fixes the scale.
    let mut durations: Vec<f64> = (0..intervals).map(|k| travel(k).max(1e-3)).collect();
    let mut infeasible = None;
    for _ in 0..3 {
        let mut alpha: f64 = 0.0;
        let mut motion = Vec::with_capacity(problem.nq());
        for j in 0..problem.nq() {
            let q: Vec<f64> = nodes_q.iter().map(|q| q[j]).collect();
            let joint = consistent_motion(&q, &durations, 1.0 / inertia[j]);
            if let Some((qd, u)) = &joint {
                let v = qd.iter().fold(0.0, |a: f64, v| a.max(v.abs())) / limits.qd_max[j];
                alpha = alpha.max(v);
                if problem.dynamics.diagonal().is_some() {
                    // The control is the torque, linear between nodes: its nodes bound it.
                    let t = u.iter().fold(0.0, |a: f64, t| a.max(t.abs())) / limits.tau_max[j];
                    alpha = alpha.max(t.sqrt());
                }
            }
            motion.push(joint);
        }
        if problem.dynamics.diagonal().is_none() {
            let (slowdown, unholdable) = torque_slowdown(problem, nodes_q, &durations, &motion);
            alpha = alpha.max(slowdown);
            infeasible = infeasible.or(unholdable);
        }
        let alpha = SLACK * alpha.max(1e-6);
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
    (durations, infeasible)
}

/// Per joint, the node velocities and controls of the consistent motion (`None`: singular).
type Motion = Vec<Option<(Vec<f64>, Vec<f64>)>>;

/// The least α ≥ 0 that brings the model's torque of the motion (`durations`, `motion`) within
/// every limit at the nodes and at [`TORQUE_SAMPLES`] in every interval: for each sample and
/// joint, the torque A/α² + B/α + G must stay within ±τ_max for all slower motions, so α is at
/// least 1/x* with x* the first positive root of A x² + B x + G = ±τ_max (x = 1/α). Samples where
/// gravity alone exceeds a limit cannot be helped by time (the solver has to move the path
/// there); at a waypoint that is the evidence returned with α.
fn torque_slowdown(
    problem: &Problem,
    nodes_q: &[Vec<f64>],
    durations: &[f64],
    motion: &Motion,
) -> (f64, Option<String>) {
    let n = problem.nq();
    let dynamics = &problem.dynamics;
    let inv_inertia: Vec<f64> = dynamics.nominal_inertia().iter().map(|s| 1.0 / s).collect();
    // Node k's velocities (part 0) or controls (part 1), every joint.
    let joint = |k: usize, part: usize| -> Vec<f64> {
        (motion.iter())
            .map(|m| m.as_ref().map_or(0.0, |(qd, u)| [qd, u][part][k]))
            .collect()
    };
    let mut data = dynamics.data();
    let mut split = TimeScaling::zeros(n);
    let mut point = IntervalPoint::zeros(n);
    let mut qdd = vec![0.0; n];
    let mut alpha: f64 = 0.0;
    let mut unheld = None;
    for k in 0..durations.len() {
        let (qd0, u0, u1) = (joint(k, 0), joint(k, 1), joint(k + 1, 1));
        let iv = IntervalRef {
            q0: &nodes_q[k],
            qd0: &qd0,
            a0: &u0,
            a1: &u1,
            h: durations[k],
            inv_inertia: &inv_inertia,
        };
        let last = k + 1 == durations.len();
        let sigmas = std::iter::once(0.0)
            .chain(TORQUE_SAMPLES)
            .chain(last.then_some(1.0));
        for sigma in sigmas {
            iv.point_into(sigma, &mut point);
            for (a, (u, m)) in qdd.iter_mut().zip(point.a.iter().zip(&inv_inertia)) {
                *a = u * m;
            }
            dynamics.time_scaling(&mut data, &point.q, &point.qd, &qdd, &mut split);
            match split.least_slowdown(&problem.limits.tau_max) {
                Ok(least) => alpha = alpha.max(least),
                Err(j) => {
                    let node = match sigma {
                        0.0 => Some(k),
                        1.0 => Some(k + 1),
                        _ => None,
                    };
                    let waypoint =
                        node.and_then(|k| problem.waypoints.iter().find(|w| w.node == k));
                    if let (Some(w), None) = (waypoint, &unheld) {
                        let limit = problem.limits.tau_max[j];
                        unheld = Some(unholdable(problem, j, &w.name, split.static_[j], limit));
                    }
                }
            }
        }
    }
    (alpha, unheld)
}

/// The evidence that joint `j` cannot hold waypoint `waypoint`: gravity alone needs `g` there.
fn unholdable(problem: &Problem, j: usize, waypoint: &str, g: f64, limit: f64) -> String {
    let name = &problem.chain.joints()[j].name;
    format!(
        "gravity alone needs {:.2} N·m at joint '{name}' to hold the arm at waypoint '{waypoint}' \
         (its limit is {limit} N·m), and no slower motion lowers it",
        g.abs()
    )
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
