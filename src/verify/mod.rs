//! Dense rollout of a solution and its independent checks.
//!
//! [`rollout`] integrates the node accelerations (a first-order hold) from the node-0 state
//! (single shooting, closed form), reads the dynamics model's torques off that motion and samples
//! it at the output period; [`verify`] measures every constraint of the [`Problem`] on that
//! rollout, and replays its torques through the model's forward dynamics with an integrator of
//! its own (`replay.rs`). Nothing here uses solver code: it is the independent re-check of the
//! solver's answer.
//!
//! # Check convention
//!
//! Every [`Check`] has `value` = the *worst signed excess over its bound* (positive = the bound
//! is violated by that much, negative = the smallest margin), `limit` = the tolerance allowed,
//! and `passed = value ≤ limit` (so NaN never passes). Units are those of the constraint:
//!
//! | name | value | limit |
//! |---|---|---|
//! | `joint_limit` | max over joints/time of q_min − q, q − q_max (rad or m) | 1e-3 |
//! | `velocity` | max \|q̇\| − qd_max (rad/s or m/s) | 1e-3 |
//! | `torque` | max \|τ\| − tau_max, τ the model's torque of the motion (N·m or N) | 1e-3 |
//! | `time_bounds` | worst excess of an interval outside [`Problem::interval_bounds`] or of t_f over `max_duration` (s) | 1e-6 |
//! | `floor` | max floor − EE z (m) | 0 |
//! | `workspace` | max over time and axes of min − EE, EE − max: how far the EE is outside the box (m) | 0 |
//! | `orientation:<window>` | max angle(R_targetᵀ R_ee) − max_angle over the window (degrees) | 1e-3 rad in degrees |
//! | `obstacle:<name>` | −(min clearance) = −min(dist(centre, capsule segment) − r_capsule − r_sphere) (m) | 0 |
//! | `self_collision` | −(min gap) over the checked capsule pairs = −min(segment distance − r_a − r_b) (m) | 0 |
//! | `start_at_rest` | max \|q̇(0)\| | 1e-6 |
//! | `end_at_rest` | max \|q̇(t_f)\| of the rollout | 1e-6 |
//! | `dynamics_consistency` | max over nodes of \|node q − rollout q\|, \|node q̇ − rollout q̇\|, \|node time − rollout time\| | 1e-6 |
//! | `replay_drift` | max \|q − q_plan\|, \|q̇ − q̇_plan\| when the torques drive the model's forward dynamics from the start state (RK4) | 1e-6 |
//!
//! Checks of absent constraints (no floor, no workspace, no windows, no obstacles) are not listed.
//! Joint and velocity extremes are exact (the cubic/quadratic per-interval flow is maximised
//! analytically); the torques and the path checks (floor, workspace, orientation, obstacles) are
//! sampled on the union of the output samples, the node times and a grid of at most
//! [`PATH_GRID`] spacing in every interval (exact for the diagonal model's torques, linear
//! between nodes).

mod checks;
mod path;
mod replay;
mod rollout;
#[cfg(test)]
pub(crate) mod test_problem;

pub use checks::point_segment_distance;
pub use rollout::{DenseTrajectory, TIME_EPS, rollout, sample_times};

use crate::kinematics::{Frames, so3};
use crate::problem::{NodeTrajectory, Problem};
use checks::worse;
use path::rotation_matrix;
use rollout::Propagation;

/// Allowed excess over joint position, velocity and torque limits.
pub const LIMIT_TOL: f64 = 1e-3;
/// Allowed excess over an orientation window's max angle (rad).
pub const ANGLE_TOL: f64 = 1e-3;
/// Largest |q̇| still "at rest".
pub const REST_TOL: f64 = 1e-6;
/// Largest node-versus-rollout difference of a dynamically consistent answer.
pub const DYNAMICS_TOL: f64 = 1e-6;
/// Largest drift of the forward-dynamics replay from the plan (rad, m, rad/s, m/s).
pub const REPLAY_TOL: f64 = 1e-6;
/// Allowed excess of the interval durations and final time over their bounds (s).
pub const TIME_TOL: f64 = 1e-6;
/// Numerical slack on waypoint tolerances (m): position error ≤ tolerance + this passes.
pub const WAYPOINT_SLACK: f64 = 1e-6;
/// Largest spacing of the path-check grid (s).
pub const PATH_GRID: f64 = 1e-3;
/// Cap on the number of path-check grid points (the spacing grows past it).
const MAX_PATH_SAMPLES: usize = 200_000;

/// The end-effector at one waypoint, measured on the rollout at the waypoint's node time.
#[derive(Clone, Debug, PartialEq)]
pub struct WaypointCheck {
    pub name: String,
    pub node: usize,
    /// Rollout node time (s).
    pub time: f64,
    /// Distance from the waypoint's position (m).
    pub position_error: f64,
    /// The waypoint's allowed distance (m).
    pub tolerance: f64,
    /// Angle between the EE orientation and the waypoint's orientation (degrees); reported
    /// only: waypoint orientations are not constraints.
    pub orientation_error_deg: f64,
    /// `position_error ≤ tolerance + WAYPOINT_SLACK`.
    pub passed: bool,
}

/// One constraint's worst case; see the module documentation for the convention.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    pub name: String,
    /// Worst signed excess over the bound (positive = violated).
    pub value: f64,
    /// Tolerance: `passed = value ≤ limit`.
    pub limit: f64,
    pub passed: bool,
    /// Where the worst value was found, when the check knows (`self_collision`: the pair).
    pub worst_at: Option<WorstAt>,
}

/// The place of a check's worst value.
#[derive(Clone, Debug, PartialEq)]
pub struct WorstAt {
    /// The two capsules' names.
    pub pair: [String; 2],
    /// Rollout time (s).
    pub time: f64,
}

impl Check {
    fn new(name: impl Into<String>, value: f64, limit: f64) -> Check {
        Check {
            name: name.into(),
            value,
            limit,
            passed: value <= limit,
            worst_at: None,
        }
    }

    /// `name (value > limit)`, with the place when known: `… at upper_arm–wrist_1, t = 1.234 s`.
    pub fn phrase(&self) -> String {
        let at = match &self.worst_at {
            Some(WorstAt { pair: [a, b], time }) => format!(" at {a}–{b}, t = {time:.3} s"),
            None => String::new(),
        };
        format!(
            "{} ({:.3e} > {:.3e}){at}",
            self.name, self.value, self.limit
        )
    }
}

/// Everything [`verify`] measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// Waypoints in problem order.
    pub waypoints: Vec<WaypointCheck>,
    /// One check per constraint, in the order of the module table.
    pub checks: Vec<Check>,
    /// Every waypoint and every check passed.
    pub passed: bool,
    /// Final time of the rollout, Σ durations (s).
    pub final_time: f64,
}

impl Verification {
    /// The worst violation of every constraint, ≥ 0 (0 = satisfied; NaN when it could not be
    /// measured): each check's `max(value, 0)` under its name, then `waypoint:<name>` =
    /// max(position_error − tolerance, 0) per waypoint.
    pub fn violations(&self) -> Vec<(String, f64)> {
        let clip = |v: f64| if v.is_nan() { v } else { v.max(0.0) };
        self.checks
            .iter()
            .map(|c| (c.name.clone(), clip(c.value)))
            .chain(self.waypoints.iter().map(|w| {
                (
                    format!("waypoint:{}", w.name),
                    clip(w.position_error - w.tolerance),
                )
            }))
            .collect()
    }

    /// The checks that failed, as `name (value > limit)` phrases, for messages.
    pub fn failures(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .waypoints
            .iter()
            .filter(|w| !w.passed)
            .map(|w| {
                format!(
                    "waypoint:{} ({:.3e} m > {:.3e} m)",
                    w.name, w.position_error, w.tolerance
                )
            })
            .collect();
        out.extend(self.checks.iter().filter(|c| !c.passed).map(Check::phrase));
        out
    }
}

/// Times at which the path constraints are evaluated: the output samples, every node time, and
/// a grid of spacing ≤ [`PATH_GRID`] (at least 4 points) inside every interval.
fn path_times(prop: &Propagation, dense: &DenseTrajectory) -> Vec<f64> {
    let total = prop.final_time();
    let mut spacing = PATH_GRID;
    if total.is_finite() && total / spacing > MAX_PATH_SAMPLES as f64 {
        spacing = total / MAX_PATH_SAMPLES as f64;
    }
    let mut times: Vec<f64> = dense.time.clone();
    times.extend_from_slice(&prop.node_time);
    for k in 0..prop.intervals() {
        let h = prop.durations[k];
        if !(h.is_finite() && h > 0.0) {
            continue;
        }
        let n = ((h / spacing).ceil() as usize).clamp(4, MAX_PATH_SAMPLES);
        let t0 = prop.node_time[k];
        times.extend((1..n).map(|i| t0 + h * i as f64 / n as f64));
    }
    times.retain(|t| t.is_finite());
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// Measures every constraint of `problem` on the rollout `dense` of `nodes` (which must be
/// `rollout(problem, nodes)`), independently of the solver.
pub fn verify(problem: &Problem, nodes: &NodeTrajectory, dense: &DenseTrajectory) -> Verification {
    let prop = Propagation::new(problem, nodes);
    let chain = &problem.chain;
    let nq = problem.nq();
    let times = path_times(&prop, dense);

    // Waypoints, on the rollout at the node times.
    let waypoints: Vec<WaypointCheck> = problem
        .waypoints
        .iter()
        .map(|w| {
            let (time, position_error, orientation_error_deg) =
                match (prop.node_time.get(w.node), prop.node_q.get(w.node)) {
                    (Some(&t), Some(q)) => {
                        let ee = Frames::new(chain, q).ee;
                        let pos = (ee.translation.vector - w.position).norm();
                        let r = rotation_matrix(&w.orientation).transpose()
                            * rotation_matrix(&ee.rotation);
                        (t, pos, so3::angle(&r).to_degrees())
                    }
                    _ => (f64::NAN, f64::NAN, f64::NAN),
                };
            WaypointCheck {
                name: w.name.clone(),
                node: w.node,
                time,
                position_error,
                tolerance: w.tolerance,
                orientation_error_deg,
                passed: position_error <= w.tolerance + WAYPOINT_SLACK,
            }
        })
        .collect();

    let mut checks = vec![
        Check::new(
            "joint_limit",
            checks::joint_limit_excess(problem, &prop),
            LIMIT_TOL,
        ),
        Check::new(
            "velocity",
            checks::velocity_excess(problem, &prop),
            LIMIT_TOL,
        ),
        Check::new(
            "torque",
            checks::torque_excess(problem, &prop, &times),
            LIMIT_TOL,
        ),
        Check::new("time_bounds", time_bounds_excess(problem, nodes), TIME_TOL),
    ];

    // Path constraints, sampled.
    let path = path::path_worst(problem, &prop, &times);
    if problem.floor.is_some() {
        checks.push(Check::new("floor", path.floor, 0.0));
    }
    if problem.workspace.is_some() {
        checks.push(Check::new("workspace", path.workspace, 0.0));
    }
    for (w, worst) in problem.orientation_windows.iter().zip(&path.windows) {
        checks.push(Check::new(
            format!("orientation:{}", w.name),
            (worst - w.max_angle).to_degrees(),
            ANGLE_TOL.to_degrees(),
        ));
    }
    for (o, c) in problem.obstacles.iter().zip(&path.clearance) {
        checks.push(Check::new(format!("obstacle:{}", o.name), -c, 0.0));
    }
    if !problem.self_collision.is_empty() {
        let mut check = Check::new("self_collision", -path.self_gap, 0.0);
        let name = |c: usize| problem.capsules.get(c).map(|c| c.name.clone());
        check.worst_at = path.self_gap_at.and_then(|(i, time)| {
            let [a, b] = *problem.self_collision.get(i)?;
            Some(WorstAt {
                pair: [name(a)?, name(b)?],
                time,
            })
        });
        checks.push(check);
    }

    // Rest at both ends, on the rollout.
    let max_abs =
        |v: &[f64]| (0..nq).fold(0.0, |m, j| worse(m, v.get(j).map_or(f64::NAN, |x| x.abs())));
    let start_rest = prop.node_qd.first().map_or(f64::NAN, |v| max_abs(v));
    let end_rest = prop.node_qd.last().map_or(f64::NAN, |v| max_abs(v));
    checks.push(Check::new("start_at_rest", start_rest, REST_TOL));
    checks.push(Check::new("end_at_rest", end_rest, REST_TOL));
    checks.push(Check::new(
        "dynamics_consistency",
        dynamics_mismatch(problem, nodes, &prop),
        DYNAMICS_TOL,
    ));
    checks.push(Check::new(
        "replay_drift",
        replay::replay_drift(problem, &prop),
        REPLAY_TOL,
    ));

    let passed = waypoints.iter().all(|w| w.passed) && checks.iter().all(|c| c.passed);
    Verification {
        waypoints,
        checks,
        passed,
        final_time: prop.final_time(),
    }
}

/// Worst excess of an interval duration outside [`Problem::interval_bounds`] or of the final time
/// over `max_duration` (s). NaN for a non-finite duration.
fn time_bounds_excess(problem: &Problem, nodes: &NodeTrajectory) -> f64 {
    let [lo, hi] = if problem.n_nodes > 1 {
        problem.interval_bounds()
    } else {
        [0.0, f64::INFINITY]
    };
    let mut worst = f64::NEG_INFINITY;
    let mut total = 0.0;
    for &h in &nodes.durations {
        worst = worse(worst, worse(lo - h, h - hi));
        total += h;
    }
    worse(worst, total - problem.time.max_duration)
}

/// Max over nodes of |node q − rollout q|, |node q̇ − rollout q̇| and |node time − rollout time|.
/// NaN when the node trajectory is malformed (wrong node count, row lengths or durations).
fn dynamics_mismatch(problem: &Problem, nodes: &NodeTrajectory, prop: &Propagation) -> f64 {
    let n = nodes.q.len();
    let nq = problem.nq();
    let well_formed = n > 0
        && nodes.qd.len() == n
        && nodes.qdd.len() == n
        && nodes.tau.len() == n
        && nodes.time.len() == n
        && nodes.durations.len() == n - 1
        && (n == problem.n_nodes || problem.n_nodes == 0)
        && prop.node_q.len() == n
        && [&nodes.q, &nodes.qd, &nodes.qdd, &nodes.tau]
            .iter()
            .all(|rows| rows.iter().all(|r| r.len() == nq));
    if !well_formed {
        return f64::NAN;
    }
    let mut worst: f64 = 0.0;
    for k in 0..n {
        worst = worse(worst, (nodes.time[k] - prop.node_time[k]).abs());
        for j in 0..nq {
            worst = worse(worst, (nodes.q[k][j] - prop.node_q[k][j]).abs());
            worst = worse(worst, (nodes.qd[k][j] - prop.node_qd[k][j]).abs());
        }
    }
    // Accelerations and torques must be finite for the rollout to mean anything.
    if (nodes.qdd.iter().chain(&nodes.tau))
        .flatten()
        .any(|t| !t.is_finite())
    {
        return f64::NAN;
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Keypoint, LinkCapsule, Obstacle};
    use nalgebra::{UnitQuaternion, Vector3};

    fn run(problem: &Problem, nodes: &NodeTrajectory) -> Verification {
        let dense = rollout(problem, nodes);
        verify(problem, nodes, &dense)
    }

    fn check<'a>(v: &'a Verification, name: &str) -> &'a Check {
        v.checks
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("no check {name}"))
    }

    #[test]
    fn a_good_trajectory_passes_every_check() {
        let (problem, nodes) = test_problem::passing_case();
        let v = run(&problem, &nodes);
        assert!(v.passed, "{:?}", v.failures());
        let names: Vec<&str> = v.checks.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "joint_limit",
                "velocity",
                "torque",
                "time_bounds",
                "floor",
                "orientation:level",
                "obstacle:far",
                "start_at_rest",
                "end_at_rest",
                "dynamics_consistency",
                "replay_drift"
            ]
        );
        assert_eq!(v.waypoints.len(), 2);
        assert!(v.waypoints[1].position_error < 1e-12);
        assert!(v.waypoints[1].orientation_error_deg < 1e-6);
        assert!((v.waypoints[1].time - 1.2).abs() < 1e-12);
        assert!(check(&v, "dynamics_consistency").value < 1e-12);
        // RK4 integrates the cubic motion exactly: rounding only.
        assert!(check(&v, "replay_drift").value < 1e-12);
        // Peak speed of j1 is 2·1.2/(4·0.8) = 0.75 rad/s, exact.
        assert!((check(&v, "velocity").value - (0.75 - 10.0)).abs() < 1e-12);
        // Torque peak 2 vs 50.
        assert!((check(&v, "torque").value - (2.0 - 50.0)).abs() < 1e-12);
        // j3 rises 0.5·1.44/12 = 0.06 m, its upper limit is 0.5; j1 reaches 0.6 (limit 3).
        assert!((check(&v, "joint_limit").value - (0.06 - 0.5)).abs() < 1e-12);
        // EE never goes below its start height 0.3.
        assert!((check(&v, "floor").value + 0.3).abs() < 1e-12);
        // The replay's drift is a rounding-sized distance, the others are exact.
        let violations = v.violations();
        assert!(
            (violations.iter())
                .all(|(name, x)| *x == 0.0 || (name == "replay_drift" && *x < 1e-12))
        );
        assert_eq!(violations.len(), v.checks.len() + v.waypoints.len());
    }

    #[test]
    fn exceeding_a_joint_limit_fails() {
        let (mut problem, nodes) = test_problem::passing_case();
        // j1 travels to 0.6 rad; its bound at 0.5 is crossed by 0.1.
        problem.limits.q_max[0] = 0.5;
        let v = run(&problem, &nodes);
        assert!(!v.passed);
        let c = check(&v, "joint_limit");
        assert!(!c.passed);
        assert!((c.value - 0.1).abs() < 1e-12, "{}", c.value);
    }

    #[test]
    fn an_overshoot_between_nodes_is_caught() {
        // Velocity peaks between nodes: with an even node count the peak instant t_f/2 is not
        // a node; the exact interval maximum still sees it.
        let mut problem = test_problem::problem();
        let nodes = test_problem::ramp_nodes(&problem, 4, 1.2, [2.0, 0.0, 0.0]);
        let node_peak = nodes.qd.iter().map(|v| v[0].abs()).fold(0.0_f64, f64::max);
        assert!(node_peak < 0.75 - 1e-3);
        problem.limits.qd_max[0] = node_peak;
        let v = run(&problem, &nodes);
        let c = check(&v, "velocity");
        assert!(!c.passed, "{c:?}");
        assert!((c.value - (0.75 - node_peak)).abs() < 1e-12);
    }

    #[test]
    fn torque_and_velocity_limits_fail_when_exceeded() {
        let (mut problem, nodes) = test_problem::passing_case();
        problem.limits.tau_max[1] = 0.9;
        problem.limits.qd_max[2] = 0.01;
        let v = run(&problem, &nodes);
        assert!(!check(&v, "torque").passed);
        assert!((check(&v, "torque").value - 0.1).abs() < 1e-12);
        assert!(!check(&v, "velocity").passed);
    }

    #[test]
    fn passing_through_an_obstacle_fails() {
        let (mut problem, nodes) = test_problem::passing_case();
        // The forearm sweeps through the point at 0.7 m from the base at angle 0.3 rad (j1
        // and j2 rotate to 0.6 and −0.48 rad); put a small sphere on the upper arm's path.
        let angle: f64 = 0.3;
        problem.obstacles.push(Obstacle::sphere(
            "in_the_way",
            Vector3::new(0.25 * angle.cos(), 0.25 * angle.sin(), 0.3),
            0.01,
        ));
        let v = run(&problem, &nodes);
        assert!(!v.passed);
        let c = check(&v, "obstacle:in_the_way");
        assert!(!c.passed);
        // The segment passes through the centre: clearance = −(0.05 + 0.01) at worst.
        // Sampled at ≤ 1 ms while the arm turns at ≤ 0.75 rad/s at 0.25 m: within 1e-4 m.
        assert!((c.value - 0.06).abs() < 1e-4, "{}", c.value);
        assert!(check(&v, "obstacle:far").passed);
    }

    #[test]
    fn obstacle_clearance_of_a_static_arm_is_exact() {
        let mut problem = test_problem::problem();
        let nodes = test_problem::nodes_from(
            &problem,
            vec![0.0; 3],
            vec![vec![0.0; 3]; 3],
            vec![0.5, 0.5],
        );
        problem.capsules = test_problem::passing_case().0.capsules;
        problem.obstacles = vec![
            Obstacle::sphere("beside", Vector3::new(0.7, 0.5, 0.3), 0.1),
            Obstacle::sphere("beyond", Vector3::new(1.2, 0.0, 0.7), 0.1),
        ];
        let v = run(&problem, &nodes);
        // 0.5 from the forearm axis − 0.04 − 0.1.
        assert!((check(&v, "obstacle:beside").value + 0.36).abs() < 1e-12);
        // Past the EE end: distance to (0.9, 0, 0.3) is 0.5; minus 0.04 and 0.1.
        assert!((check(&v, "obstacle:beyond").value + 0.36).abs() < 1e-12);
    }

    /// The planar arm with a capsule on its hand, checked against its upper arm, held still at
    /// elbow angle `elbow`.
    fn folded_arm(elbow: f64) -> Verification {
        let mut problem = test_problem::problem();
        let q = vec![0.0, elbow, 0.0];
        let nodes = test_problem::nodes_from(&problem, q, vec![vec![0.0; 3]; 3], vec![0.5, 0.5]);
        problem.capsules = vec![
            LinkCapsule {
                name: "upper".into(),
                from: Keypoint::Joint(0),
                to: Keypoint::Joint(1),
                radius: 0.05,
            },
            LinkCapsule {
                name: "fore".into(),
                from: Keypoint::Joint(1),
                to: Keypoint::Joint(2),
                radius: 0.04,
            },
            LinkCapsule {
                name: "hand".into(),
                from: Keypoint::Joint(2),
                to: Keypoint::Ee,
                radius: 0.02,
            },
        ];
        problem.self_collision = vec![[0, 2]];
        run(&problem, &nodes)
    }

    #[test]
    fn folding_the_arm_into_itself_fails() {
        // Stretched: the hand is 0.4 m beyond the upper arm's end.
        let stretched = folded_arm(0.0);
        let c = check(&stretched, "self_collision");
        assert!(
            c.passed && (c.value + (0.4 - 0.07)).abs() < 1e-9,
            "{}",
            c.value
        );
        // Folded back by 3 rad: the hand sits 0.4 sin 3 = 0.056 m beside the upper arm.
        let v = folded_arm(3.0);
        let c = check(&v, "self_collision");
        assert!(!c.passed && !v.passed);
        assert!(
            (c.value - (0.07 - 0.4 * 3f64.sin())).abs() < 1e-9,
            "{}",
            c.value
        );
        // The failure names its pair and a time within the motion.
        let at = c.worst_at.clone().unwrap_or_else(|| panic!("no place"));
        assert_eq!(at.pair, ["upper".to_string(), "hand".to_string()]);
        assert!((0.0..=v.final_time).contains(&at.time), "{}", at.time);
        let phrase = v.failures().join("; ");
        assert!(phrase.contains("self_collision (") && phrase.contains(" at upper–hand, t = "));
    }

    #[test]
    fn missing_a_waypoint_fails() {
        let (mut problem, nodes) = test_problem::passing_case();
        problem.waypoints[1].position += Vector3::new(0.0, 0.0, 0.01);
        let v = run(&problem, &nodes);
        assert!(!v.passed);
        assert!(!v.waypoints[1].passed);
        assert!((v.waypoints[1].position_error - 0.01).abs() < 1e-12);
        assert!(v.waypoints[0].passed);
        let viol = v.violations();
        let (_, x) = viol.iter().find(|(n, _)| n == "waypoint:goal").unwrap();
        assert!((x - 0.009).abs() < 1e-12);
    }

    #[test]
    fn a_waypoint_missed_by_the_rollout_but_not_by_the_nodes_fails() {
        // Nodes that claim to be at the goal but whose torques do not take them there (the
        // diagonal model's motion is held on its torques).
        let (problem, mut nodes) = test_problem::passing_case();
        for tau in &mut nodes.tau {
            tau[0] *= 0.9;
        }
        let v = run(&problem, &nodes);
        assert!(!v.waypoints[1].passed);
        assert!(!check(&v, "dynamics_consistency").passed);
    }

    #[test]
    fn orientation_window_and_floor_fail_when_violated() {
        let (mut problem, nodes) = test_problem::passing_case();
        // EE yaw = q1 + q2 reaches 0.12 rad at the end.
        problem.orientation_windows[0].max_angle = 0.1;
        problem.floor = Some(0.33);
        let v = run(&problem, &nodes);
        let c = check(&v, "orientation:level");
        assert!(!c.passed);
        assert!(
            (c.value - 0.02_f64.to_degrees()).abs() < 1e-9,
            "{}",
            c.value
        );
        let f = check(&v, "floor");
        assert!(!f.passed);
        assert!((f.value - 0.03).abs() < 1e-12);
        // A window over the first half only sees less rotation: yaw(t_f/2) = 0.12/2.
        let mut problem = test_problem::passing_case().0;
        problem.orientation_windows[0].end = 4;
        problem.orientation_windows[0].max_angle = 0.06;
        let v = run(&problem, &nodes);
        let c = check(&v, "orientation:level");
        assert!(c.value.abs() < 1e-9 && c.passed, "{c:?}");
    }

    #[test]
    fn the_workspace_box_fails_when_the_ee_leaves_it() {
        let (mut problem, nodes) = test_problem::passing_case();
        let inside = crate::problem::WorkspaceBox {
            min: Vector3::new(-2.0, -2.0, 0.0),
            max: Vector3::new(2.0, 2.0, 2.0),
        };
        problem.workspace = Some(inside);
        let v = run(&problem, &nodes);
        let w = check(&v, "workspace");
        assert!(w.passed && w.value < -0.2, "{w:?}");
        // The EE starts at z = 0.3 (q = 0): a lower face at z = 0.31 is 0.01 above it.
        problem.workspace = Some(crate::problem::WorkspaceBox {
            min: Vector3::new(-2.0, -2.0, 0.31),
            ..inside
        });
        let v = run(&problem, &nodes);
        let w = check(&v, "workspace");
        assert!(!w.passed && (w.value - 0.01).abs() < 1e-12, "{w:?}");
        // And absent without a box.
        problem.workspace = None;
        let v = run(&problem, &nodes);
        assert!(v.checks.iter().all(|c| c.name != "workspace"));
    }

    #[test]
    fn not_at_rest_and_inconsistent_nodes_fail() {
        let (problem, mut nodes) = test_problem::passing_case();
        nodes.qd[0][1] = 0.01;
        test_problem::make_consistent(&problem, &mut nodes);
        let v = run(&problem, &nodes);
        assert!(!check(&v, "start_at_rest").passed);
        assert!(!check(&v, "end_at_rest").passed);
        assert!(check(&v, "dynamics_consistency").passed);

        let (problem, mut nodes) = test_problem::passing_case();
        nodes.q[4][2] += 1e-4;
        let v = run(&problem, &nodes);
        let c = check(&v, "dynamics_consistency");
        assert!(!c.passed);
        assert!((c.value - 1e-4).abs() < 1e-12);
    }

    #[test]
    fn malformed_or_non_finite_nodes_fail_without_panicking() {
        let (problem, mut nodes) = test_problem::passing_case();
        nodes.durations.pop();
        let v = run(&problem, &nodes);
        assert!(!v.passed);
        assert!(check(&v, "dynamics_consistency").value.is_nan());

        let (problem, mut nodes) = test_problem::passing_case();
        nodes.tau[3][0] = f64::NAN;
        let v = run(&problem, &nodes);
        assert!(!v.passed);
        assert!(!check(&v, "torque").passed);
        assert!(check(&v, "replay_drift").value.is_nan());

        let (problem, mut nodes) = test_problem::passing_case();
        nodes.tau[3].pop();
        nodes.q[5].pop();
        let v = run(&problem, &nodes);
        assert!(!v.passed);
    }

    #[test]
    fn time_bounds_are_checked() {
        let (mut problem, nodes) = test_problem::passing_case();
        problem.time.max_duration = 1.0;
        let v = run(&problem, &nodes);
        let c = check(&v, "time_bounds");
        assert!(!c.passed);
        assert!((c.value - 0.2).abs() < 1e-12);
    }

    #[test]
    fn waypoint_orientation_error_is_reported_in_degrees() {
        let (mut problem, nodes) = test_problem::passing_case();
        let end = problem.waypoints[1].orientation;
        problem.waypoints[1].orientation =
            end * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.5);
        let v = run(&problem, &nodes);
        assert!((v.waypoints[1].orientation_error_deg - 0.5_f64.to_degrees()).abs() < 1e-9);
        assert!(v.waypoints[1].passed);
    }
}
