//! Path constraints `g(q(t), q̇(t)) ≤ 0`, one file per kind, dispatched by [`PathConstraint`].
//!
//! Each kind gives its value and its gradient with respect to the configuration q and velocity
//! q̇ at one point of the trajectory ([`PointKinematics`]). Values are in the constraint's own
//! unit (m, rad, rad/s), already shifted by the solver's safety margin: ≤ 0 means satisfied.

mod floor;
mod obstacle;
mod orientation;
mod self_collision;

use nalgebra::{Point3, UnitQuaternion, Vector3, Vector6};

use crate::kinematics::geometry::Aabb;
use crate::kinematics::{Chain, Frames, point_jacobian_column};
use crate::problem::{Keypoint, LinkCapsule, Problem};

use super::ScpSettings;

/// The kinematics of one trajectory point, shared by every constraint evaluated there.
#[derive(Clone)]
pub struct PointKinematics {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub frames: Frames,
    /// How many leading joints `frames` holds (the chain's dof unless evaluated for one
    /// constraint, see [`PathConstraint::joints`]).
    joints: usize,
    /// Whether `frames.twists` are evaluated too (gradients need them, values do not).
    twists: bool,
}

impl PointKinematics {
    #[cfg(test)]
    pub fn new(chain: &Chain, q: &[f64], qd: &[f64]) -> Self {
        let mut at = PointKinematics::unevaluated(chain);
        at.update(chain, q, qd.iter().copied(), chain.dof());
        at.update_twists(chain);
        at
    }

    /// Storage for [`Self::update`] to fill, holding no point yet.
    pub fn unevaluated(chain: &Chain) -> Self {
        let n = chain.dof();
        PointKinematics {
            q: Vec::with_capacity(n),
            qd: Vec::with_capacity(n),
            frames: Frames::unevaluated(chain),
            joints: 0,
            twists: false,
        }
    }

    /// Re-evaluates in place at (q, q̇), with the kinematics of the first `joints` joints only:
    /// enough for the values of the constraints whose [`PathConstraint::joints`] is at most
    /// that, and for their gradients after [`Self::update_twists`] (many points are only ever
    /// valued).
    pub fn update(
        &mut self,
        chain: &Chain,
        q: &[f64],
        qd: impl IntoIterator<Item = f64>,
        joints: usize,
    ) {
        self.q.clear();
        self.q.extend_from_slice(q);
        self.qd.clear();
        self.qd.extend(qd);
        self.frames.update_poses(chain, q, joints);
        self.joints = joints;
        self.twists = false;
    }

    /// Evaluates the Jacobians' twists of [`Self::update`]'s joints, unless done already.
    pub fn update_twists(&mut self, chain: &Chain) {
        if !self.twists {
            self.frames.update_twists(chain, self.joints);
            self.twists = true;
        }
    }

    /// World position of a keypoint.
    fn position(&self, key: &Keypoint) -> Vector3<f64> {
        debug_assert!(
            joints_moving(key, self.q.len()) <= self.joints,
            "{key:?} beyond the evaluated joints"
        );
        match *key {
            Keypoint::Base => Vector3::zeros(),
            Keypoint::Joint(i) => self.frames.anchors[i],
            Keypoint::Ee => self.frames.ee.translation.vector,
            Keypoint::Link { n_joints, home, .. } => {
                (self.frames.prefix[n_joints] * Point3::from(home)).coords
            }
        }
    }

    /// World position of a keypoint and the number of joints that move it.
    fn keypoint(&self, key: &Keypoint) -> (Vector3<f64>, usize) {
        (self.position(key), joints_moving(key, self.q.len()))
    }

    /// Column j of the Jacobian of a keypoint at `p` moved by the first `moved_by` joints (zero
    /// for the joints after those).
    fn jacobian_column(&self, j: usize, moved_by: usize, p: &Vector3<f64>) -> Vector3<f64> {
        debug_assert!(self.twists, "gradient before update_twists");
        if j < moved_by {
            point_jacobian_column(&self.frames, j, p)
        } else {
            Vector3::zeros()
        }
    }

    /// The space-Jacobian columns.
    fn twists(&self) -> &[Vector6<f64>] {
        debug_assert!(self.twists, "gradient before update_twists");
        &self.frames.twists
    }

    /// End-effector orientation.
    fn ee_orientation(&self) -> UnitQuaternion<f64> {
        debug_assert_eq!(self.joints, self.q.len(), "end-effector not evaluated");
        self.frames.ee.rotation
    }
}

/// The axis-aligned box of each of `capsules`' segments at `at`, into `boxes`: computed once per
/// point for every [`PathConstraint::clearly_satisfied`] there.
pub fn capsule_boxes(capsules: &[LinkCapsule], at: &PointKinematics, boxes: &mut Vec<Aabb>) {
    boxes.clear();
    boxes.extend(
        capsules
            .iter()
            .map(|c| Aabb::of_segment(&at.position(&c.from), &at.position(&c.to))),
    );
}

/// Whether boxes `gap_squared` apart keep shapes in them further than `reach` apart, with a
/// slack (m) far above the rounding of either distance.
fn clears(gap_squared: f64, reach: f64) -> bool {
    const SLACK: f64 = 1e-9;
    gap_squared > (reach.max(0.0) + SLACK).powi(2)
}

/// The number of leading joints (of `n`) that move a keypoint.
fn joints_moving(key: &Keypoint, n: usize) -> usize {
    match *key {
        Keypoint::Base => 0,
        Keypoint::Joint(i) => i,
        Keypoint::Ee => n,
        Keypoint::Link { n_joints, .. } => n_joints,
    }
}

/// One path constraint of the problem.
#[derive(Clone, Debug)]
pub enum PathConstraint {
    JointUpper { joint: usize, bound: f64 },
    JointLower { joint: usize, bound: f64 },
    VelocityUpper { joint: usize, bound: f64 },
    VelocityLower { joint: usize, bound: f64 },
    Floor(floor::Floor),
    Orientation(orientation::OrientationWindow),
    Obstacle(obstacle::CapsuleClearance),
    SelfCollision(self_collision::CapsulePair),
}

/// Gradient of a constraint at a point: `∂g/∂q` and `∂g/∂q̇` (dense, one entry per joint).
#[derive(Clone, Debug, Default)]
pub struct Gradient {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
}

impl Gradient {
    pub fn zeros(n: usize) -> Self {
        Gradient {
            q: vec![0.0; n],
            qd: vec![0.0; n],
        }
    }
}

impl PathConstraint {
    /// Every path constraint of `problem`, in a fixed order.
    pub fn all(problem: &Problem, settings: &ScpSettings) -> Vec<PathConstraint> {
        let mut out = Vec::new();
        let limits = &problem.limits;
        for j in 0..problem.nq() {
            out.push(PathConstraint::JointUpper {
                joint: j,
                bound: limits.q_max[j],
            });
            out.push(PathConstraint::JointLower {
                joint: j,
                bound: limits.q_min[j],
            });
            out.push(PathConstraint::VelocityUpper {
                joint: j,
                bound: limits.qd_max[j],
            });
            out.push(PathConstraint::VelocityLower {
                joint: j,
                bound: -limits.qd_max[j],
            });
        }
        if let Some(z) = problem.floor {
            out.push(PathConstraint::Floor(floor::Floor {
                z: z + settings.margin_distance,
            }));
        }
        for (w, window) in problem.orientation_windows.iter().enumerate() {
            out.push(PathConstraint::Orientation(
                orientation::OrientationWindow::new(w, window, settings.margin_angle),
            ));
        }
        for (o, obstacle) in problem.obstacles.iter().enumerate() {
            for (c, capsule) in problem.capsules.iter().enumerate() {
                out.push(PathConstraint::Obstacle(obstacle::CapsuleClearance::new(
                    o,
                    c,
                    obstacle,
                    capsule,
                    settings.margin_distance,
                )));
            }
        }
        for &pair in &problem.self_collision {
            let [a, b] = pair.map(|c| &problem.capsules[c]);
            out.push(PathConstraint::SelfCollision(
                self_collision::CapsulePair::new(pair, a, b, settings.margin_distance),
            ));
        }
        out
    }

    /// Whether the constraint applies on node interval `k` (k → k + 1).
    pub fn applies_on(&self, problem: &Problem, k: usize) -> bool {
        match self {
            PathConstraint::Orientation(w) => {
                let window = &problem.orientation_windows[w.window];
                window.start <= k && k < window.end
            }
            _ => true,
        }
    }

    /// Whether the constraint gets a row of its own at node k: every kinematic constraint at
    /// every node it covers (limits are node boxes already).
    pub fn applies_at_node(&self, problem: &Problem, k: usize) -> bool {
        match self {
            PathConstraint::Orientation(w) => {
                let window = &problem.orientation_windows[w.window];
                window.start <= k && k <= window.end
            }
            _ => self.single_joint().is_none(),
        }
    }

    /// The CTCS group: 0 for constraints over the whole horizon, 1 + w for window w.
    pub fn ctcs_group(&self) -> usize {
        match self {
            PathConstraint::Orientation(w) => 1 + w.window,
            _ => 0,
        }
    }

    /// g at `at` (≤ 0 satisfied). Joint and velocity limits need no kinematics and are inline.
    #[inline]
    pub fn value(&self, at: &PointKinematics) -> f64 {
        match self {
            PathConstraint::JointUpper { joint, bound } => at.q[*joint] - bound,
            PathConstraint::JointLower { joint, bound } => bound - at.q[*joint],
            PathConstraint::VelocityUpper { joint, bound } => at.qd[*joint] - bound,
            PathConstraint::VelocityLower { joint, bound } => bound - at.qd[*joint],
            PathConstraint::Floor(c) => c.value(at),
            PathConstraint::Orientation(c) => c.value(at),
            PathConstraint::Obstacle(c) => c.value(at),
            PathConstraint::SelfCollision(c) => c.value(at),
        }
    }

    /// For a constraint that bounds a vector's length, `g = |u(q)| − radius` (orientation
    /// windows): u at `at`, with `columns` overwritten by ∂u/∂qⱼ, and the radius. The subproblem
    /// keeps such a constraint as a cone on u's linearisation instead of a row on g's.
    pub fn cone(
        &self,
        at: &PointKinematics,
        columns: &mut [Vector3<f64>],
    ) -> Option<(Vector3<f64>, f64)> {
        match self {
            PathConstraint::Orientation(c) => {
                c.vector_jacobian(at, columns);
                Some((c.vector(at), c.radius))
            }
            _ => None,
        }
    }

    /// Whether g < 0 follows from axis-aligned boxes alone (the capsules' at the point, see
    /// [`capsule_boxes`]), far cheaper than g: true only where g is negative, false says nothing
    /// (CTCS needs g only where it is positive).
    pub fn clearly_satisfied(&self, capsule_boxes: &[Aabb]) -> bool {
        match self {
            PathConstraint::Obstacle(c) => c.clearly_satisfied(capsule_boxes),
            PathConstraint::SelfCollision(c) => c.clearly_satisfied(capsule_boxes),
            _ => false,
        }
    }

    /// Overwrites `grad` with ∂g/∂q and ∂g/∂q̇ at `at`.
    pub fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        grad.q.iter_mut().for_each(|v| *v = 0.0);
        grad.qd.iter_mut().for_each(|v| *v = 0.0);
        match self {
            PathConstraint::JointUpper { joint, .. } => grad.q[*joint] = 1.0,
            PathConstraint::JointLower { joint, .. } => grad.q[*joint] = -1.0,
            PathConstraint::VelocityUpper { joint, .. } => grad.qd[*joint] = 1.0,
            PathConstraint::VelocityLower { joint, .. } => grad.qd[*joint] = -1.0,
            PathConstraint::Floor(c) => c.gradient(at, &mut grad.q),
            PathConstraint::Orientation(c) => c.gradient(at, &mut grad.q),
            PathConstraint::Obstacle(c) => {
                c.gradient(at, &mut grad.q);
            }
            PathConstraint::SelfCollision(c) => {
                c.gradient(at, &mut grad.q);
            }
        }
    }

    /// g at `at`, with `grad` overwritten as by [`Self::gradient`]: capsule constraints find
    /// their closest points once for both.
    pub fn value_and_gradient(&self, at: &PointKinematics, grad: &mut Gradient) -> f64 {
        let zero = |v: &mut Vec<f64>| v.iter_mut().for_each(|v| *v = 0.0);
        match self {
            PathConstraint::Obstacle(c) => {
                zero(&mut grad.qd);
                c.gradient(at, &mut grad.q)
            }
            PathConstraint::SelfCollision(c) => {
                zero(&mut grad.qd);
                c.gradient(at, &mut grad.q)
            }
            _ => {
                self.gradient(at, grad);
                self.value(at)
            }
        }
    }

    /// The number of leading joints of an `n`-joint chain whose kinematics the value and
    /// gradient read: a point evaluated for this constraint alone needs no more.
    pub fn joints(&self, n: usize) -> usize {
        match self {
            PathConstraint::JointUpper { .. }
            | PathConstraint::JointLower { .. }
            | PathConstraint::VelocityUpper { .. }
            | PathConstraint::VelocityLower { .. } => 0,
            PathConstraint::Floor(_) | PathConstraint::Orientation(_) => n,
            PathConstraint::Obstacle(c) => c.joints(n),
            PathConstraint::SelfCollision(c) => c.joints(n),
        }
    }

    /// Whether the gradient touches only one joint (limits), so the row stays sparse.
    pub fn single_joint(&self) -> Option<usize> {
        match self {
            PathConstraint::JointUpper { joint, .. }
            | PathConstraint::JointLower { joint, .. }
            | PathConstraint::VelocityUpper { joint, .. }
            | PathConstraint::VelocityLower { joint, .. } => Some(*joint),
            _ => None,
        }
    }

    /// Short name for messages, e.g. `obstacle 'ball' vs capsule 'link7'`.
    pub fn describe(&self, problem: &Problem) -> String {
        let joint_name = |j: &usize| problem.chain.joints()[*j].name.clone();
        match self {
            PathConstraint::JointUpper { joint, .. } => {
                format!("upper limit of joint '{}'", joint_name(joint))
            }
            PathConstraint::JointLower { joint, .. } => {
                format!("lower limit of joint '{}'", joint_name(joint))
            }
            PathConstraint::VelocityUpper { joint, .. }
            | PathConstraint::VelocityLower { joint, .. } => {
                format!("velocity limit of joint '{}'", joint_name(joint))
            }
            PathConstraint::Floor(_) => "floor".into(),
            PathConstraint::Orientation(w) => {
                format!(
                    "orientation window '{}'",
                    problem.orientation_windows[w.window].name
                )
            }
            PathConstraint::Obstacle(c) => format!(
                "clearance of capsule '{}' from obstacle '{}'",
                problem.capsules[c.capsule].name, problem.obstacles[c.obstacle].name
            ),
            PathConstraint::SelfCollision(c) => format!(
                "self-collision of capsules '{}' and '{}'",
                problem.capsules[c.capsules[0]].name, problem.capsules[c.capsules[1]].name
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::geometry::Shape;
    use crate::kinematics::test_chain;
    use crate::problem::{LinkCapsule, Obstacle, OrientationWindow as Window};
    use nalgebra::UnitQuaternion;

    /// Central differences of g over q and q̇ against the analytic gradient.
    fn check_gradient(c: &PathConstraint, chain: &Chain, q: &[f64], qd: &[f64]) {
        let n = q.len();
        let at = PointKinematics::new(chain, q, qd);
        let mut grad = Gradient::zeros(n);
        c.gradient(&at, &mut grad);
        let eps = 1e-6;
        for j in 0..n {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[j] += eps;
            qm[j] -= eps;
            let fd = (c.value(&PointKinematics::new(chain, &qp, qd))
                - c.value(&PointKinematics::new(chain, &qm, qd)))
                / (2.0 * eps);
            assert!(
                (fd - grad.q[j]).abs() < 1e-7,
                "{c:?}: ∂/∂q{j} fd {fd} vs {}",
                grad.q[j]
            );
            let (mut vp, mut vm) = (qd.to_vec(), qd.to_vec());
            vp[j] += eps;
            vm[j] -= eps;
            let fd = (c.value(&PointKinematics::new(chain, q, &vp))
                - c.value(&PointKinematics::new(chain, q, &vm)))
                / (2.0 * eps);
            assert!((fd - grad.qd[j]).abs() < 1e-7, "{c:?}: ∂/∂q̇{j}");
        }
    }

    #[test]
    fn every_constraint_gradient_matches_finite_differences() {
        let (model, q) = test_chain::skewed_arm();
        let chain = Chain::from_model(&model, None).expect("test chain");
        let qd: Vec<f64> = (0..q.len()).map(|j| 0.3 - 0.1 * j as f64).collect();
        let window = Window {
            name: "w".into(),
            start: 0,
            end: 1,
            target: UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0),
            max_angle: 0.5,
        };
        let obstacles = [
            Obstacle::sphere("o", Vector3::new(0.1, 0.2, 0.5), 0.05),
            Obstacle {
                name: "pipe".into(),
                shape: Shape::Capsule(crate::geometry::Capsule {
                    a: Vector3::new(-0.3, 0.4, 0.6),
                    b: Vector3::new(0.4, 0.3, 0.7),
                    radius: 0.03,
                }),
                margin: 0.01,
            },
            Obstacle {
                name: "crate".into(),
                shape: Shape::Box(crate::geometry::Cuboid {
                    center: Vector3::new(0.3, -0.3, 0.4),
                    half_extents: Vector3::new(0.1, 0.05, 0.08),
                    rotation: nalgebra::Rotation3::from_euler_angles(0.2, 0.1, -0.4),
                }),
                margin: 0.0,
            },
            Obstacle {
                name: "table".into(),
                shape: Shape::HalfSpace(crate::geometry::HalfSpace {
                    point: Vector3::new(0.0, 0.0, 0.2),
                    normal: Vector3::z(),
                }),
                margin: 0.0,
            },
        ];
        let capsules = [
            LinkCapsule {
                name: "a".into(),
                from: Keypoint::Joint(1),
                to: Keypoint::Joint(3),
                radius: 0.04,
            },
            LinkCapsule {
                name: "b".into(),
                from: Keypoint::Joint(4),
                to: Keypoint::Ee,
                radius: 0.03,
            },
            LinkCapsule {
                name: "c".into(),
                from: Keypoint::Base,
                to: Keypoint::Joint(0),
                radius: 0.03,
            },
        ];
        let mut all = vec![
            PathConstraint::JointUpper {
                joint: 2,
                bound: 1.0,
            },
            PathConstraint::VelocityLower {
                joint: 1,
                bound: -1.0,
            },
            PathConstraint::Floor(floor::Floor { z: 0.1 }),
            PathConstraint::Orientation(orientation::OrientationWindow::new(0, &window, 0.0)),
        ];
        for (o, obstacle) in obstacles.iter().enumerate() {
            for (c, capsule) in capsules.iter().enumerate() {
                all.push(PathConstraint::Obstacle(obstacle::CapsuleClearance::new(
                    o, c, obstacle, capsule, 0.0,
                )));
            }
        }
        // Self-collision between two skew links (and a degenerate point capsule).
        let a = &capsules[0];
        let b = LinkCapsule {
            name: "d".into(),
            from: Keypoint::Joint(4),
            to: Keypoint::Ee,
            radius: 0.02,
        };
        let point = LinkCapsule {
            name: "p".into(),
            from: Keypoint::Joint(5),
            to: Keypoint::Joint(5),
            radius: 0.0,
        };
        all.push(PathConstraint::SelfCollision(
            self_collision::CapsulePair::new([0, 1], a, &b, 0.0),
        ));
        all.push(PathConstraint::SelfCollision(
            self_collision::CapsulePair::new([0, 2], a, &point, 0.0),
        ));
        for c in &all {
            check_gradient(c, &chain, &q, &qd);
        }
    }
}
