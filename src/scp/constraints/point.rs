//! The kinematics of one trajectory point, evaluated once and read by every constraint there;
//! and, when the problem's torque is a path constraint, the dynamics model's torque there with
//! its derivatives (one inverse dynamics per point for every joint's two torque limits; the
//! derivatives only once a torque limit's gradient asks for them, at few of the points).

use std::cell::RefCell;

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::dynamics::{Dynamics, DynamicsData, DynamicsModel, TorqueDerivatives};
use crate::geometry::Aabb;
use crate::kinematics::{Chain, Frames, point_jacobian_column};
use crate::problem::{Keypoint, LinkCapsule};

/// The kinematics of one trajectory point, shared by every constraint evaluated there.
#[derive(Clone)]
pub struct PointKinematics {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// The physical joint acceleration, set by [`Self::set_acceleration`] (empty before).
    pub qdd: Vec<f64>,
    pub frames: Frames,
    /// The model's torque at (q, q̇, q̈), for problems whose torque is a path constraint.
    torque: Option<Box<RefCell<PointTorque>>>,
    /// How many leading joints `frames` holds (the chain's dof unless evaluated for one
    /// constraint, see [`super::PathConstraint::joints`]).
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
            qdd: Vec::with_capacity(n),
            frames: Frames::unevaluated(chain),
            torque: None,
            joints: 0,
            twists: false,
        }
    }

    /// Storage as [`Self::unevaluated`], which also evaluates `dynamics`' torque at every point
    /// given an acceleration (see [`Self::set_acceleration`]), for a model whose torque is not
    /// the control itself (the node boxes hold the diagonal model's).
    pub fn unevaluated_with(chain: &Chain, dynamics: &Dynamics) -> Self {
        let mut at = PointKinematics::unevaluated(chain);
        if dynamics.diagonal().is_none() {
            let n = chain.dof();
            at.torque = Some(Box::new(RefCell::new(PointTorque {
                dynamics: dynamics.clone(),
                data: dynamics.data(),
                derivatives: TorqueDerivatives::zeros(n),
                evaluated: false,
                derived: false,
            })));
        }
        at
    }

    /// As [`Self::new`], with the acceleration and `dynamics`' torque (tests).
    #[cfg(test)]
    pub fn with_torque(chain: &Chain, dynamics: &Dynamics, [q, qd, qdd]: [&[f64]; 3]) -> Self {
        let mut at = PointKinematics::unevaluated_with(chain, dynamics);
        at.update(chain, q, qd.iter().copied(), chain.dof());
        at.set_acceleration(qdd.iter().copied());
        at.update_twists(chain);
        at
    }

    /// Sets the point's physical acceleration q̈ (after [`Self::update`]) and evaluates the
    /// model's torque there, if this point carries one.
    pub fn set_acceleration(&mut self, qdd: impl IntoIterator<Item = f64>) {
        self.qdd.clear();
        self.qdd.extend(qdd);
        if let Some(torque) = &mut self.torque {
            let t = torque.get_mut();
            let d = &mut t.derivatives;
            t.dynamics
                .torque(&mut t.data, &self.q, &self.qd, &self.qdd, &mut d.tau);
            t.evaluated = self.qdd.len() == self.q.len();
            t.derived = false;
        }
    }

    /// Whether this point evaluates a torque (see [`Self::unevaluated_with`]).
    pub fn has_torque(&self) -> bool {
        self.torque.is_some()
    }

    /// Re-evaluates in place at (q, q̇), with the kinematics of the first `joints` joints only:
    /// enough for the values of the constraints whose [`super::PathConstraint::joints`] is at
    /// most that, and for their gradients after [`Self::update_twists`] (many points are only
    /// ever valued).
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
        self.qdd.clear();
        if let Some(torque) = &mut self.torque {
            let t = torque.get_mut();
            t.evaluated = false;
            t.derived = false;
        }
    }

    /// Evaluates the Jacobians' twists of [`Self::update`]'s joints, unless done already.
    pub fn update_twists(&mut self, chain: &Chain) {
        if !self.twists {
            self.frames.update_twists(chain, self.joints);
            self.twists = true;
        }
    }

    /// The model's torque τ = ID(q, q̇, q̈) at the point: NaN without one (a point evaluated
    /// without an acceleration, or for a model whose torque is the control).
    pub(super) fn torque(&self, joint: usize) -> f64 {
        match &self.torque {
            Some(t) => {
                let t = t.borrow();
                if t.evaluated {
                    t.derivatives.tau[joint]
                } else {
                    f64::NAN
                }
            }
            None => f64::NAN,
        }
    }

    /// `f` of ∂τ/∂q, ∂τ/∂q̇, ∂τ/∂q̈ at the point, evaluated on the first call after
    /// [`Self::set_acceleration`] and kept for the other joints' limits; `None` without a torque.
    pub(super) fn with_torque_derivatives<R>(
        &self,
        f: impl FnOnce(&TorqueDerivatives) -> R,
    ) -> Option<R> {
        let mut t = self.torque.as_ref()?.borrow_mut();
        if !t.evaluated {
            return None;
        }
        if !t.derived {
            let PointTorque {
                dynamics,
                data,
                derivatives,
                ..
            } = &mut *t;
            dynamics.torque_derivatives(data, &self.q, &self.qd, &self.qdd, derivatives);
            t.derived = true;
        }
        Some(f(&t.derivatives))
    }

    /// World position of a keypoint.
    pub(super) fn position(&self, key: &Keypoint) -> Vector3<f64> {
        debug_assert!(
            key.joints_moving(self.q.len()) <= self.joints,
            "{key:?} beyond the evaluated joints"
        );
        key.position(&self.frames)
    }

    /// World position of a keypoint and the number of joints that move it.
    pub(super) fn keypoint(&self, key: &Keypoint) -> (Vector3<f64>, usize) {
        (self.position(key), key.joints_moving(self.q.len()))
    }

    /// Column j of the Jacobian of a keypoint at `p` moved by the first `moved_by` joints (zero
    /// for the joints after those).
    pub(super) fn jacobian_column(
        &self,
        j: usize,
        moved_by: usize,
        p: &Vector3<f64>,
    ) -> Vector3<f64> {
        debug_assert!(self.twists, "gradient before update_twists");
        if j < moved_by {
            point_jacobian_column(&self.frames, j, p)
        } else {
            Vector3::zeros()
        }
    }

    /// The space-Jacobian columns.
    pub(super) fn twists(&self) -> &[Vector6<f64>] {
        debug_assert!(self.twists, "gradient before update_twists");
        &self.frames.twists
    }

    /// End-effector orientation.
    pub(super) fn ee_orientation(&self) -> UnitQuaternion<f64> {
        debug_assert_eq!(self.joints, self.q.len(), "end-effector not evaluated");
        self.frames.ee.rotation
    }
}

/// The dynamics of a point: the model, its workspace and its last answer.
#[derive(Clone)]
struct PointTorque {
    dynamics: Dynamics,
    data: DynamicsData,
    /// τ (valid when `evaluated`) and its derivatives (valid when `derived`).
    derivatives: TorqueDerivatives,
    evaluated: bool,
    derived: bool,
}

/// The axis-aligned box of each of `capsules`' segments at `at`, into `boxes`: computed once per
/// point for every [`super::PathConstraint::clearly_satisfied`] there.
pub fn capsule_boxes(capsules: &[LinkCapsule], at: &PointKinematics, boxes: &mut Vec<Aabb>) {
    boxes.clear();
    boxes.extend(
        capsules
            .iter()
            .map(|c| Aabb::of_segment(&at.position(&c.from), &at.position(&c.to))),
    );
}
