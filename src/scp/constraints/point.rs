//! The kinematics of one trajectory point, evaluated once and read by every constraint there.

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::geometry::Aabb;
use crate::kinematics::{Chain, Frames, point_jacobian_column};
use crate::problem::{Keypoint, LinkCapsule};

/// The kinematics of one trajectory point, shared by every constraint evaluated there.
#[derive(Clone)]
pub struct PointKinematics {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub frames: Frames,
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
            frames: Frames::unevaluated(chain),
            joints: 0,
            twists: false,
        }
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
    }

    /// Evaluates the Jacobians' twists of [`Self::update`]'s joints, unless done already.
    pub fn update_twists(&mut self, chain: &Chain) {
        if !self.twists {
            self.frames.update_twists(chain, self.joints);
            self.twists = true;
        }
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
