//! A hand-built problem for the verify and output unit tests: a horizontal two-link planar arm
//! (revolute j1, j2 about z, links 0.5 m and 0.4 m, 0.3 m above the base) with a vertical
//! prismatic j3 at the tip. EE at q = 0: (0.9, 0, 0.3), orientation = rotation about z by
//! q1 + q2.

use nalgebra::{UnitQuaternion, Vector3};

use super::rollout::Propagation;
use crate::dynamics::{Diagonal, Dynamics, DynamicsModel};
use crate::kinematics::Chain;
use crate::model::JointKind;
use crate::model::testing::{ModelBuilder, joint, translation};
use crate::problem::{
    JointLimits, Keypoint, LinkCapsule, NodeTrajectory, Obstacle, OrientationWindow, Problem,
    TimeBounds, Waypoint,
};

pub fn chain() -> Chain {
    let revolute = |name: &str| {
        joint(
            name,
            JointKind::Revolute,
            Vector3::z(),
            Vector3::zeros(),
            0.0,
        )
    };
    let model = ModelBuilder::new("planar")
        .body(
            "upper",
            "world",
            translation(0.0, 0.0, 0.3),
            vec![revolute("j1")],
        )
        .body(
            "fore",
            "upper",
            translation(0.5, 0.0, 0.0),
            vec![revolute("j2")],
        )
        .body(
            "tip",
            "fore",
            translation(0.4, 0.0, 0.0),
            vec![joint(
                "j3",
                JointKind::Prismatic,
                Vector3::z(),
                Vector3::zeros(),
                0.0,
            )],
        )
        .build();
    Chain::from_model(&model, None).expect("planar test chain")
}

/// The test problem: generous limits, no path constraints, waypoints at the first and last node
/// (at q = 0 and wherever [`ramp_nodes`] with its default torques ends — tests set them).
pub fn problem() -> Problem {
    Problem {
        name: "planar_test".into(),
        chain: chain(),
        limits: JointLimits {
            q_min: vec![-3.0, -3.0, -0.5],
            q_max: vec![3.0, 3.0, 0.5],
            qd_max: vec![10.0, 10.0, 10.0],
            tau_max: vec![50.0, 50.0, 50.0],
        },
        dynamics: Dynamics::Diagonal(Diagonal::new(vec![0.8, 0.5, 2.0])),
        n_nodes: 9,
        waypoints: vec![],
        start: None,
        ik_seed: vec![0.0; 3],
        orientation_windows: vec![],
        floor: None,
        workspace: None,
        capsules: vec![],
        obstacles: vec![],
        self_collision: vec![],
        self_collision_margin: 0.0,
        self_collision_skipped: vec![],
        time: TimeBounds {
            horizon_guess: 1.0,
            max_duration: 10.0,
            dilation: [0.1, 10.0],
        },
        output_period: 0.01,
    }
}

/// Node trajectory from an initial configuration at rest, node torques and durations, with the
/// node accelerations those torques give (q̈ = τ / inertia) and the node states filled in by
/// the closed-form flow (so it is dynamically consistent).
pub fn nodes_from(
    problem: &Problem,
    q0: Vec<f64>,
    tau: Vec<Vec<f64>>,
    durations: Vec<f64>,
) -> NodeTrajectory {
    let n = tau.len();
    let nq = problem.nq();
    let inertia = problem.dynamics.nominal_inertia();
    let qdd = (tau.iter())
        .map(|t| t.iter().zip(inertia).map(|(t, i)| t / i).collect())
        .collect();
    let mut nodes = NodeTrajectory {
        time: vec![0.0; n],
        durations,
        q: vec![q0; n],
        qd: vec![vec![0.0; nq]; n],
        qdd,
        tau,
    };
    make_consistent(problem, &mut nodes);
    nodes
}

/// Overwrites node times and node states 1… with the rollout from node 0.
pub fn make_consistent(problem: &Problem, nodes: &mut NodeTrajectory) {
    let prop = Propagation::new(problem, nodes);
    let (time, q, qd) = (prop.node_time, prop.node_q, prop.node_qd);
    nodes.time = time;
    nodes.q = q;
    nodes.qd = qd;
}

/// Rest-to-rest motion from q = 0: torque of every joint linear from `peak` to −`peak` over
/// [0, t_f] on `n` equal intervals' worth of nodes. Joint j moves by peak·t_f²/(6 I_j); its peak
/// speed is peak·t_f/(4 I_j) at t_f/2.
pub fn ramp_nodes(problem: &Problem, n: usize, t_final: f64, peak: [f64; 3]) -> NodeTrajectory {
    let h = t_final / (n - 1) as f64;
    let tau = (0..n)
        .map(|k| {
            let f = 1.0 - 2.0 * k as f64 / (n - 1) as f64;
            peak.iter().map(|p| p * f).collect()
        })
        .collect();
    nodes_from(problem, vec![0.0; 3], tau, vec![h; n - 1])
}

/// A full problem around [`ramp_nodes`]`(problem, 9, 1.2, [2, −1, 0.5])`: waypoints at both
/// ends, a loose orientation window, a floor below, capsules and a far obstacle. Everything
/// passes.
pub fn passing_case() -> (Problem, NodeTrajectory) {
    let mut problem = problem();
    let nodes = ramp_nodes(&problem, 9, 1.2, [2.0, -1.0, 0.5]);
    let chain = problem.chain.clone();
    let end = crate::kinematics::fk(&chain, nodes.q.last().expect("nodes"));
    let start = crate::kinematics::fk(&chain, &nodes.q[0]);
    problem.waypoints = vec![
        Waypoint {
            name: "start".into(),
            node: 0,
            position: start.translation.vector,
            tolerance: 1e-3,
            orientation: UnitQuaternion::identity(),
        },
        Waypoint {
            name: "goal".into(),
            node: 8,
            position: end.translation.vector,
            tolerance: 1e-3,
            orientation: end.rotation,
        },
    ];
    problem.orientation_windows = vec![OrientationWindow {
        name: "level".into(),
        start: 0,
        end: 8,
        target: UnitQuaternion::identity(),
        max_angle: 1.0,
    }];
    problem.floor = Some(0.0);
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
            to: Keypoint::Ee,
            radius: 0.04,
        },
        LinkCapsule {
            name: "column".into(),
            from: Keypoint::Base,
            to: Keypoint::Joint(0),
            radius: 0.06,
        },
    ];
    problem.obstacles = vec![Obstacle::sphere("far", Vector3::new(-1.0, -1.0, 0.3), 0.1)];
    (problem, nodes)
}
