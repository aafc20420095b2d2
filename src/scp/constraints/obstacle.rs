//! Obstacle clearance of one link capsule from one obstacle (sphere, capsule, box or
//! half-space): the exact signed distance from the capsule's segment [a, b] to the shape, minus
//! the capsule radius, the obstacle's safety margin and the solver's, must be ≥ 0:
//! `g = reach − d([a, b], shape)`.
//!
//! Gradient: with s the parameter of the segment's nearest point and n the direction that
//! increases the distance there ([`segment_shape_distance`]), `∂d = n · ((1 − s) ∂a + s ∂b)`.

use crate::geometry::{Aabb, Shape, segment_shape_distance, segment_shape_signed_distance};
use crate::problem::{Keypoint, LinkCapsule, Obstacle, Problem};

use super::{Gradient, PathConstraint, PointKinematics, clears};

#[derive(Clone, Debug)]
pub struct CapsuleClearance {
    pub obstacle: usize,
    pub capsule: usize,
    shape: Shape,
    bounds: Option<Aabb>,
    from: Keypoint,
    to: Keypoint,
    /// Capsule radius + obstacle margin + solver margin (m).
    reach: f64,
}

impl CapsuleClearance {
    pub fn new(
        obstacle: usize,
        capsule: usize,
        shape: &Obstacle,
        link: &LinkCapsule,
        margin: f64,
    ) -> Self {
        CapsuleClearance {
            obstacle,
            capsule,
            shape: shape.shape.clone(),
            bounds: shape.shape.bounds(),
            from: link.from,
            to: link.to,
            reach: link.radius + shape.margin + margin,
        }
    }
}

impl PathConstraint for CapsuleClearance {
    fn value(&self, at: &PointKinematics) -> f64 {
        let (a, b) = (at.position(&self.from), at.position(&self.to));
        self.reach - segment_shape_signed_distance(&a, &b, &self.shape)
    }

    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        self.value_and_gradient(at, grad);
    }

    /// g and ∂g/∂q from the same nearest point.
    fn value_and_gradient(&self, at: &PointKinematics, grad: &mut Gradient) -> f64 {
        grad.qd.fill(0.0);
        let (a, na) = at.keypoint(&self.from);
        let (b, nb) = at.keypoint(&self.to);
        let (d, s, normal) = segment_shape_distance(&a, &b, &self.shape);
        for (j, g) in grad.q.iter_mut().enumerate() {
            let dx = at.jacobian_column(j, na, &a) * (1.0 - s) + at.jacobian_column(j, nb, &b) * s;
            *g = -normal.dot(&dx);
        }
        self.reach - d
    }

    fn describe(&self, problem: &Problem) -> String {
        format!(
            "clearance of capsule '{}' from obstacle '{}'",
            problem.capsules[self.capsule].name, problem.obstacles[self.obstacle].name
        )
    }

    fn joints(&self, n: usize) -> usize {
        self.from.joints_moving(n).max(self.to.joints_moving(n))
    }

    /// The capsule's box clear of the obstacle's (unbounded shapes never are).
    fn clearly_satisfied(&self, capsule_boxes: &[Aabb]) -> bool {
        self.bounds.is_some_and(|bounds| {
            clears(capsule_boxes[self.capsule].gap_squared(&bounds), self.reach)
        })
    }
}
