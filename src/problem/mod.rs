//! Problems: a TOML problem file ⇒ a resolved [`Problem`] the solver can run, and the types that
//! pass between the stages above it (the solver settings, the node trajectory).
//!
//! [`Problem`] is what the solver sees: names resolved to indices, units converted (radians,
//! metres, seconds), defaults applied, everything validated. The file format as written lives in
//! `file.rs` (and `settings.rs` for `[scp]`); `read.rs` reads it, with `--set` overrides
//! (`overrides.rs`), and `resolve/` turns it into a [`Problem`], one section per file. Every error
//! names the file, the key path (`key_path.rs`) and its line and column (`diagnostics.rs`).
//! `template.rs` goes the other way: a commented starting file for a robot (`trajopt init`).

mod diagnostics;
mod error;
pub mod file;
mod key_path;
pub mod overrides;
mod read;
mod resolve;
mod settings;
pub mod template;
mod toml_hints;
mod trajectory;

use std::path::Path;

use nalgebra::{UnitQuaternion, Vector3};

pub use crate::dynamics::Dynamics;
use crate::geometry::Shape;
use crate::kinematics::Chain;

pub use error::ProblemError;
pub use key_path::KeyPath;
pub use read::{ParsedProblem, load_model, parse, read, read_with_overrides};
pub use resolve::{DEFAULT_DILATION, resolve, sizes};
pub use settings::{ScpSettings, SettingsError};
pub use template::{TemplateInput, template};
pub use trajectory::NodeTrajectory;

/// The problem of a file under the crate's root, for unit tests (panics with the error).
#[cfg(test)]
pub(crate) fn load_for_test(relative: &str) -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    load(&path).unwrap_or_else(|e| panic!("{e}")).0
}

/// Reads the problem file at `path`, loads its robot model (relative to the file) and resolves
/// both into a [`Problem`] and its solver settings.
pub fn load(path: &Path) -> Result<(Problem, ScpSettings), ProblemError> {
    let parsed = read(path)?;
    let model = load_model(&parsed)?;
    resolve(&parsed, &model)
}

/// A resolved trajectory-optimisation problem: reach the waypoints in order, in minimum time,
/// within every limit and path constraint.
#[derive(Clone, Debug)]
pub struct Problem {
    /// Problem name (the file stem unless the file names it).
    pub name: String,
    /// The robot's kinematic chain, root to end-effector.
    pub chain: Chain,
    /// Per-joint limits, chain order.
    pub limits: JointLimits,
    /// The joint-space dynamics: the torque τ = ID(q, q̇, q̈) each motion needs (the diagonal
    /// stand-in `inertia ∘ q̈` or the robot's rigid-body dynamics).
    pub dynamics: Dynamics,
    /// Number of nodes N of the time grid (node 0 … N − 1).
    pub n_nodes: usize,
    /// Waypoints in order; the first is at node 0 and the last at node N − 1.
    pub waypoints: Vec<Waypoint>,
    /// Starting configuration; `None` ⇒ inverse kinematics onto the first waypoint from `ik_seed`.
    pub start: Option<Vec<f64>>,
    /// Seed of the inverse kinematics that builds the initial guess (e.g. the `home` keyframe).
    pub ik_seed: Vec<f64>,
    /// End-effector orientation windows (angle from a target orientation, over node ranges).
    pub orientation_windows: Vec<OrientationWindow>,
    /// End-effector height bound: EE z ≥ floor (metres); `None` ⇒ no floor.
    pub floor: Option<f64>,
    /// The box the end-effector stays in; `None` ⇒ no workspace bound.
    pub workspace: Option<WorkspaceBox>,
    /// Link capsules used for obstacle clearance.
    pub capsules: Vec<LinkCapsule>,
    /// Obstacles (sphere, capsule, box, cylinder, half-space).
    pub obstacles: Vec<Obstacle>,
    /// Capsule pairs (indices into `capsules`) kept apart: self-collision avoidance.
    pub self_collision: Vec<[usize; 2]>,
    /// Safety distance between self-collision pairs (m).
    pub self_collision_margin: f64,
    /// Capsule pairs not checked, and why (adjacent in the chain, excluded by the file, touching
    /// at the IK seed), like an SRDF's disabled collisions.
    pub self_collision_skipped: Vec<([usize; 2], String)>,
    pub time: TimeBounds,
    /// Sample period of the dense output trajectory (s).
    pub output_period: f64,
}

/// Joint limits, one entry per chain joint.
#[derive(Clone, Debug)]
pub struct JointLimits {
    /// Position bounds (rad or m).
    pub q_min: Vec<f64>,
    pub q_max: Vec<f64>,
    /// Symmetric velocity bound |q̇| ≤ qd_max (rad/s or m/s).
    pub qd_max: Vec<f64>,
    /// Symmetric torque bound |τ| ≤ tau_max (N·m or N).
    pub tau_max: Vec<f64>,
}

/// A point the end-effector must pass through at a given node.
#[derive(Clone, Debug)]
pub struct Waypoint {
    pub name: String,
    /// The node at which the end-effector must be there.
    pub node: usize,
    /// Target position of the end-effector origin (world, m).
    pub position: Vector3<f64>,
    /// Allowed distance from `position` (m).
    pub tolerance: f64,
    /// Desired orientation, used to seed the initial guess by IK (not a constraint; orientation
    /// constraints are [`OrientationWindow`]s).
    pub orientation: UnitQuaternion<f64>,
}

/// `angle(R_targetᵀ R_ee(t)) ≤ max_angle` for every t from node `start` to node `end`.
#[derive(Clone, Debug)]
pub struct OrientationWindow {
    pub name: String,
    pub start: usize,
    pub end: usize,
    pub target: UnitQuaternion<f64>,
    /// Largest allowed rotation angle from `target` (rad).
    pub max_angle: f64,
}

/// A point of the chain that moves with it: the base, a joint anchor, the end-effector, or a
/// point fixed in a link's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Keypoint {
    /// The world origin (the robot base).
    Base,
    /// The anchor of chain joint i (0-based): a point on its axis, moving with link i.
    Joint(usize),
    /// The end-effector origin.
    Ee,
    /// A point fixed to chain link `link` (index into `Chain::links`), moved by its first
    /// `n_joints` joints, at world position `home` at q = 0; the capsules derived from the
    /// model's collision geoms end at such points.
    Link {
        link: usize,
        n_joints: usize,
        home: Vector3<f64>,
    },
}

impl Keypoint {
    /// World position at the configuration of `frames`, which must hold the poses of at least
    /// the [`Self::joints_moving`] first joints.
    #[inline]
    pub fn position(&self, frames: &crate::kinematics::Frames) -> Vector3<f64> {
        match *self {
            Keypoint::Base => Vector3::zeros(),
            // A point on joint i's axis moves with the joints before it only.
            Keypoint::Joint(i) => frames.anchors[i],
            Keypoint::Ee => frames.ee.translation.vector,
            Keypoint::Link { n_joints, home, .. } => {
                (frames.prefix[n_joints] * nalgebra::Point3::from(home)).coords
            }
        }
    }

    /// The number of leading joints (of an `n`-joint chain) that move the keypoint.
    #[inline]
    pub fn joints_moving(&self, n: usize) -> usize {
        match *self {
            Keypoint::Base => 0,
            Keypoint::Joint(i) => i,
            Keypoint::Ee => n,
            Keypoint::Link { n_joints, .. } => n_joints,
        }
    }

    /// The chain link a link-fixed keypoint belongs to.
    pub fn link(&self) -> Option<usize> {
        match *self {
            Keypoint::Link { link, .. } => Some(link),
            _ => None,
        }
    }
}

/// A capsule between two keypoints: the swept sphere of `radius` along the segment.
#[derive(Clone, Debug)]
pub struct LinkCapsule {
    pub name: String,
    pub from: Keypoint,
    pub to: Keypoint,
    pub radius: f64,
}

/// The axis-aligned box the end-effector stays in: `min ≤ p_ee ≤ max` componentwise (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkspaceBox {
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

/// An obstacle every capsule must stay clear of, by at least `margin`.
#[derive(Clone, Debug)]
pub struct Obstacle {
    pub name: String,
    pub shape: Shape,
    /// Safety distance to keep (m).
    pub margin: f64,
}

impl Obstacle {
    /// A sphere without margin.
    pub fn sphere(name: &str, center: Vector3<f64>, radius: f64) -> Obstacle {
        Obstacle {
            name: name.into(),
            shape: Shape::Sphere(crate::geometry::Sphere { center, radius }),
            margin: 0.0,
        }
    }
}

/// Time grid bounds (free final time).
#[derive(Clone, Debug)]
pub struct TimeBounds {
    /// Initial guess of the total duration (s); also the reference of the dilation bounds.
    pub horizon_guess: f64,
    /// Upper bound on the total duration (s).
    pub max_duration: f64,
    /// Bounds of the time dilation s = dt/dτ on τ ∈ [0, 1]: every node interval lasts between
    /// `dilation[0] / (N − 1)` and `dilation[1] / (N − 1)` seconds.
    pub dilation: [f64; 2],
}

impl Problem {
    /// Number of joints.
    pub fn nq(&self) -> usize {
        self.chain.dof()
    }

    /// Bounds on the duration of one node interval (s).
    pub fn interval_bounds(&self) -> [f64; 2] {
        let segments = (self.n_nodes - 1) as f64;
        [
            self.time.dilation[0] / segments,
            self.time.dilation[1] / segments,
        ]
    }
}
