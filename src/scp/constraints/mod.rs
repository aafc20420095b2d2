//! Path constraints `g(q(t), q̇(t)) ≤ 0`: one file per kind, each implementing
//! [`PathConstraint`], all of them dispatched through the enum [`Constraint`] (as Clarabel's
//! cones are through `SupportedCone`).
//!
//! Each kind gives its value and its gradient with respect to the configuration q, velocity q̇
//! and acceleration q̈ at one point of the trajectory ([`PointKinematics`]; only torque limits
//! read q̈). Values are in the constraint's own
//! unit (m, rad, rad/s), already shifted by the solver's safety margin: ≤ 0 means satisfied.
//! The other methods say how the solver treats a kind, with defaults for the common case (a
//! kinematic constraint over the whole horizon, kept as a row on g's linearisation).
//!
//! A new kind is a file here, a variant of [`Constraint`] with its line in `each_kind!`, its
//! instances in [`Constraint::all`], and whatever exhaustive `match` the compiler then names.

mod floor;
mod limits;
mod obstacle;
mod orientation;
mod point;
mod self_collision;
mod torque;
mod workspace;

use nalgebra::Vector3;

use crate::dynamics::DynamicsModel;
use crate::geometry::Aabb;
use crate::problem::Problem;

use super::ScpSettings;

pub use limits::{Side, VelocityLimit};
pub use point::{PointKinematics, capsule_boxes};

/// One kind of path constraint. Only `value`, `gradient` and `describe` have no default.
pub trait PathConstraint {
    /// g at `at` (≤ 0 satisfied).
    fn value(&self, at: &PointKinematics) -> f64;

    /// Overwrites `grad` with ∂g/∂q and ∂g/∂q̇ at `at`.
    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient);

    /// Short name for messages, e.g. `clearance of capsule 'link7' from obstacle 'ball'`.
    fn describe(&self, problem: &Problem) -> String;

    /// g at `at`, with `grad` overwritten as by [`Self::gradient`] (kinds that find closest
    /// points find them once for both).
    fn value_and_gradient(&self, at: &PointKinematics, grad: &mut Gradient) -> f64 {
        self.gradient(at, grad);
        self.value(at)
    }

    /// The number of leading joints of an `n`-joint chain whose kinematics the value and
    /// gradient read: a point evaluated for this constraint alone needs no more. Default: all.
    fn joints(&self, n: usize) -> usize {
        n
    }

    /// The one joint the gradient touches, if so (limits): its row stays sparse, it needs no
    /// node row (node boxes hold it), and its worst point may be a node. Default: none.
    fn single_joint(&self) -> Option<usize> {
        None
    }

    /// The orientation window (index into the problem's) the constraint holds over, with its
    /// own CTCS group; `None` (the default): the whole horizon, CTCS group 0.
    fn window(&self) -> Option<usize> {
        None
    }

    /// For a constraint that bounds a vector's length, `g = |u(q)| − radius` (orientation
    /// windows): u at `at`, with `columns` overwritten by ∂u/∂qⱼ, and the radius. The subproblem
    /// keeps such a constraint as a cone on u's linearisation instead of a row on g's. Default:
    /// not a length bound.
    fn cone(
        &self,
        _at: &PointKinematics,
        _columns: &mut [Vector3<f64>],
    ) -> Option<(Vector3<f64>, f64)> {
        None
    }

    /// Whether g < 0 follows from axis-aligned bounding boxes alone (the capsules' at the point,
    /// see [`capsule_boxes`]), far cheaper than g: true only where g is negative, false says
    /// nothing (CTCS needs g only where it is positive). Default: false.
    fn clearly_satisfied(&self, _capsule_boxes: &[Aabb]) -> bool {
        false
    }

    /// The velocity limit the constraint is, if it is one: the subproblem holds those over
    /// whole intervals exactly, by a cone, instead of at a worst point. Default: none.
    fn velocity_limit(&self) -> Option<&VelocityLimit> {
        None
    }
}

/// Whether boxes `gap_squared` apart keep shapes in them further than `reach` apart, with a
/// slack (m) far above the rounding of either distance.
fn clears(gap_squared: f64, reach: f64) -> bool {
    const SLACK: f64 = 1e-9;
    gap_squared > (reach.max(0.0) + SLACK).powi(2)
}

/// One path constraint of the problem, of any kind.
#[derive(Clone, Debug)]
pub enum Constraint {
    Joint(limits::JointLimit),
    Velocity(limits::VelocityLimit),
    Floor(floor::Floor),
    Workspace(workspace::WorkspaceFace),
    Orientation(orientation::OrientationWindow),
    Obstacle(obstacle::CapsuleClearance),
    SelfCollision(self_collision::CapsulePair),
    Torque(torque::TorqueLimit),
}

/// `$body` with `$c` bound to the kind inside a [`Constraint`]: the one exhaustive `match` of
/// the dispatch.
macro_rules! each_kind {
    ($constraint:expr, $c:ident => $body:expr) => {
        match $constraint {
            Constraint::Joint($c) => $body,
            Constraint::Velocity($c) => $body,
            Constraint::Floor($c) => $body,
            Constraint::Workspace($c) => $body,
            Constraint::Orientation($c) => $body,
            Constraint::Obstacle($c) => $body,
            Constraint::SelfCollision($c) => $body,
            Constraint::Torque($c) => $body,
        }
    };
}

/// Forwards every method, the defaults included (the lint makes a new one fail to compile
/// until it is forwarded too), so that a kind's own answer is the one taken.
#[deny(clippy::missing_trait_methods)]
impl PathConstraint for Constraint {
    #[inline]
    fn value(&self, at: &PointKinematics) -> f64 {
        each_kind!(self, c => c.value(at))
    }

    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        // Only torque limits read q̈: the other kinds leave its entries alone.
        grad.qdd.fill(0.0);
        each_kind!(self, c => c.gradient(at, grad))
    }

    fn describe(&self, problem: &Problem) -> String {
        each_kind!(self, c => c.describe(problem))
    }

    fn value_and_gradient(&self, at: &PointKinematics, grad: &mut Gradient) -> f64 {
        grad.qdd.fill(0.0);
        each_kind!(self, c => c.value_and_gradient(at, grad))
    }

    fn joints(&self, n: usize) -> usize {
        each_kind!(self, c => c.joints(n))
    }

    fn single_joint(&self) -> Option<usize> {
        each_kind!(self, c => c.single_joint())
    }

    fn window(&self) -> Option<usize> {
        each_kind!(self, c => c.window())
    }

    fn cone(
        &self,
        at: &PointKinematics,
        columns: &mut [Vector3<f64>],
    ) -> Option<(Vector3<f64>, f64)> {
        each_kind!(self, c => c.cone(at, columns))
    }

    fn clearly_satisfied(&self, capsule_boxes: &[Aabb]) -> bool {
        each_kind!(self, c => c.clearly_satisfied(capsule_boxes))
    }

    fn velocity_limit(&self) -> Option<&VelocityLimit> {
        each_kind!(self, c => c.velocity_limit())
    }
}

/// Gradient of a constraint at a point: `∂g/∂q`, `∂g/∂q̇` and `∂g/∂q̈` (dense, one entry per
/// joint; `qdd` is zero but for torque limits).
#[derive(Clone, Debug, Default)]
pub struct Gradient {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

impl Gradient {
    pub fn zeros(n: usize) -> Self {
        Gradient {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }
}

impl Constraint {
    /// Every path constraint of `problem`, in a fixed order.
    pub fn all(problem: &Problem, settings: &ScpSettings) -> Vec<Constraint> {
        let mut out = Vec::new();
        let limits = &problem.limits;
        for joint in 0..problem.nq() {
            for (bound, side) in [
                (limits.q_max[joint], Side::Upper),
                (limits.q_min[joint], Side::Lower),
            ] {
                out.push(Constraint::Joint(limits::JointLimit { joint, bound, side }));
            }
            for side in [Side::Upper, Side::Lower] {
                out.push(Constraint::Velocity(VelocityLimit {
                    joint,
                    max: limits.qd_max[joint],
                    side,
                }));
            }
        }
        // The diagonal model's torque is the control: its node boxes hold it exactly.
        if problem.dynamics.diagonal().is_none() {
            for joint in 0..problem.nq() {
                for side in [Side::Upper, Side::Lower] {
                    out.push(Constraint::Torque(torque::TorqueLimit {
                        joint,
                        max: limits.tau_max[joint],
                        side,
                    }));
                }
            }
        }
        if let Some(z) = problem.floor {
            out.push(Constraint::Floor(floor::Floor {
                z: z + settings.margin_distance,
            }));
        }
        if let Some(w) = &problem.workspace {
            for axis in 0..3 {
                for (bound, side) in [
                    (w.max[axis] - settings.margin_distance, Side::Upper),
                    (w.min[axis] + settings.margin_distance, Side::Lower),
                ] {
                    out.push(Constraint::Workspace(workspace::WorkspaceFace {
                        axis,
                        bound,
                        side,
                    }));
                }
            }
        }
        for (w, window) in problem.orientation_windows.iter().enumerate() {
            out.push(Constraint::Orientation(
                orientation::OrientationWindow::new(w, window, settings.margin_angle),
            ));
        }
        for (o, obstacle) in problem.obstacles.iter().enumerate() {
            for (c, capsule) in problem.capsules.iter().enumerate() {
                out.push(Constraint::Obstacle(obstacle::CapsuleClearance::new(
                    o,
                    c,
                    obstacle,
                    capsule,
                    settings.margin_distance,
                )));
            }
        }
        // Obstacles arrive inflated by `collision_margin`; pairs keep it apart here, as the
        // verifier does, on top of the solver's own safety margin.
        for &pair in &problem.self_collision {
            let [a, b] = pair.map(|c| &problem.capsules[c]);
            out.push(Constraint::SelfCollision(self_collision::CapsulePair::new(
                pair,
                a,
                b,
                settings.margin_distance + problem.self_collision_margin,
            )));
        }
        out
    }

    /// Whether the constraint applies on node interval `k` (k → k + 1).
    pub fn applies_on(&self, problem: &Problem, k: usize) -> bool {
        self.window().is_none_or(|w| {
            let window = &problem.orientation_windows[w];
            window.start <= k && k < window.end
        })
    }

    /// Whether the constraint gets a row of its own at node k: every kinematic constraint at
    /// every node it covers (limits are node boxes already).
    pub fn applies_at_node(&self, problem: &Problem, k: usize) -> bool {
        match self.window() {
            Some(w) => {
                let window = &problem.orientation_windows[w];
                window.start <= k && k <= window.end
            }
            None => self.single_joint().is_none(),
        }
    }

    /// The CTCS group: 0 for constraints over the whole horizon, 1 + w for window w.
    pub fn ctcs_group(&self) -> usize {
        self.window().map_or(0, |w| 1 + w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::kinematics::{Chain, test_chain};
    use crate::problem::{Keypoint, LinkCapsule, Obstacle, OrientationWindow as Window};
    use crate::testing;
    use nalgebra::{DMatrix, UnitQuaternion};

    /// Central differences of g over (q, q̇), and of a length bound's vector u over q, against
    /// the analytic gradient and columns; `value_and_gradient` agrees with both.
    fn check_gradient(c: &Constraint, chain: &Chain, q: &[f64], qd: &[f64]) {
        let n = q.len();
        let what = format!("{c:?}");
        let at = PointKinematics::new(chain, q, qd);
        let mut grad = Gradient::zeros(n);
        c.gradient(&at, &mut grad);
        let value = |x: &[f64]| vec![c.value(&PointKinematics::new(chain, &x[..n], &x[n..]))];
        let fd = testing::jacobian(value, &[q, qd].concat(), 1e-6);
        let analytic = DMatrix::from_row_slice(1, 2 * n, &[&grad.q[..], &grad.qd].concat());
        testing::assert_matrix_close(&analytic, &fd, 0.0, 1e-7, &what);

        let mut both = Gradient::zeros(n);
        let v = c.value_and_gradient(&at, &mut both);
        testing::assert_close(v, c.value(&at), 0.0, 1e-12, || format!("{what}: value"));
        assert_eq!((both.q, both.qd), (grad.q, grad.qd), "{what}");

        let mut columns = vec![Vector3::zeros(); n];
        if c.cone(&at, &mut columns).is_some() {
            let u = |q: &[f64]| {
                let mut scratch = vec![Vector3::zeros(); n];
                let at = PointKinematics::new(chain, q, qd);
                c.cone(&at, &mut scratch)
                    .map_or(vec![], |(u, _)| u.as_slice().to_vec())
            };
            let fd = testing::jacobian(u, q, 1e-6);
            let analytic = DMatrix::from_fn(3, n, |i, j| columns[j][i]);
            testing::assert_matrix_close(&analytic, &fd, 0.0, 1e-7, &format!("{what}: ∂u/∂q"));
        }
    }

    /// An obstacle of every shape.
    fn obstacles() -> [Obstacle; 5] {
        [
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
                name: "post".into(),
                shape: Shape::Cylinder(crate::geometry::Cylinder {
                    a: Vector3::new(0.2, 0.1, 0.0),
                    b: Vector3::new(0.25, 0.1, 0.6),
                    radius: 0.04,
                }),
                margin: 0.01,
            },
            Obstacle {
                name: "table".into(),
                shape: Shape::HalfSpace(crate::geometry::HalfSpace {
                    point: Vector3::new(0.0, 0.0, 0.2),
                    normal: Vector3::z(),
                }),
                margin: 0.0,
            },
        ]
    }

    /// Capsules from a joint to a joint, to the end-effector, and from the base.
    fn capsules() -> [LinkCapsule; 3] {
        [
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
        ]
    }

    /// The test arm at a generic configuration and velocity, and one constraint of every kind
    /// (an obstacle of every shape against three capsules; self-collision between two skew
    /// links and against a degenerate point capsule).
    fn every_kind() -> (Chain, Vec<f64>, Vec<f64>, Vec<Constraint>) {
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
        let (obstacles, capsules) = (obstacles(), capsules());
        let mut all = vec![
            Constraint::Joint(limits::JointLimit {
                joint: 2,
                bound: 1.0,
                side: Side::Upper,
            }),
            Constraint::Velocity(VelocityLimit {
                joint: 1,
                max: 1.0,
                side: Side::Lower,
            }),
            Constraint::Floor(floor::Floor { z: 0.1 }),
            Constraint::Workspace(workspace::WorkspaceFace {
                axis: 0,
                bound: 0.2,
                side: Side::Upper,
            }),
            Constraint::Workspace(workspace::WorkspaceFace {
                axis: 2,
                bound: 0.1,
                side: Side::Lower,
            }),
            Constraint::Orientation(orientation::OrientationWindow::new(0, &window, 0.0)),
        ];
        for (o, obstacle) in obstacles.iter().enumerate() {
            for (c, capsule) in capsules.iter().enumerate() {
                all.push(Constraint::Obstacle(obstacle::CapsuleClearance::new(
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
        all.push(Constraint::SelfCollision(self_collision::CapsulePair::new(
            [0, 1],
            a,
            &b,
            0.0,
        )));
        all.push(Constraint::SelfCollision(self_collision::CapsulePair::new(
            [0, 2],
            a,
            &point,
            0.0,
        )));
        (chain, q, qd, all)
    }

    /// The torque limits of the FR3 v2's rigid body: ∂g/∂(q, q̇, q̈) against central differences
    /// of g through the point's own inverse dynamics.
    #[test]
    fn torque_limit_gradients_match_finite_differences() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/fr3v2.xml");
        let (robot, physics) = crate::model::load_with_physics(&path).expect("FR3 v2");
        let chain = Chain::from_model(&robot, Some("fr3v2_link8")).expect("chain");
        let model = crate::dynamics::Model::new(&robot, &physics, &chain).expect("inertials");
        let home = [0.0, 0.0, 0.0, -1.57, 0.0, 1.57, -0.78];
        let dynamics = crate::dynamics::Dynamics::RigidBody(Box::new(
            crate::dynamics::RigidBody::new(model, &home),
        ));
        let n = chain.dof();
        let wave = |k: f64, a: f64| -> Vec<f64> {
            (0..n).map(|i| a * (k * (i + 1) as f64).sin()).collect()
        };
        let (q, qd, qdd) = (wave(1.3, 1.1), wave(2.1, 1.4), wave(0.7, 5.0));
        for (joint, side) in [(1, Side::Upper), (4, Side::Lower), (6, Side::Upper)] {
            let c = Constraint::Torque(torque::TorqueLimit {
                joint,
                max: [87.0, 12.0][usize::from(joint >= 4)],
                side,
            });
            let at = PointKinematics::with_torque(&chain, &dynamics, [&q, &qd, &qdd]);
            let mut grad = Gradient::zeros(n);
            let v = c.value_and_gradient(&at, &mut grad);
            assert!(v.is_finite());
            let value = |x: &[f64]| {
                let parts = [&x[..n], &x[n..2 * n], &x[2 * n..]];
                vec![c.value(&PointKinematics::with_torque(&chain, &dynamics, parts))]
            };
            let fd = testing::jacobian(value, &[&q[..], &qd, &qdd].concat(), 1e-6);
            let analytic =
                DMatrix::from_row_slice(1, 3 * n, &[&grad.q[..], &grad.qd, &grad.qdd].concat());
            testing::assert_matrix_close(&analytic, &fd, 1e-6, 1e-8, &format!("{c:?}"));
        }
    }

    #[test]
    fn every_constraint_gradient_matches_finite_differences() {
        let (chain, q, qd, all) = every_kind();
        for c in &all {
            check_gradient(c, &chain, &q, &qd);
        }
    }
}
