//! Self-collision: two link capsules stay apart. With closest points P = p₀ + s(p₁ − p₀) and
//! Q = q₀ + t(q₁ − q₀) of the two segments and n = (P − Q)/|P − Q|,
//! `g = margin + r_a + r_b − |P − Q|` and `∂|P − Q| = n · ((1 − s)∂p₀ + s ∂p₁ − (1 − t)∂q₀ − t ∂q₁)`
//! (s, t held: they are optimal, or clamped at an end).

use nalgebra::Vector3;

use crate::geometry::{Aabb, closest_segment_parameters, segment_distance};
use crate::problem::{Keypoint, LinkCapsule, Problem};

use super::{Gradient, PathConstraint, PointKinematics, clears};

#[derive(Clone, Debug)]
pub struct CapsulePair {
    /// Indices of the two capsules in the problem.
    pub capsules: [usize; 2],
    ends: [[Keypoint; 2]; 2],
    /// Both radii + margin (m).
    reach: f64,
}

impl CapsulePair {
    pub fn new(capsules: [usize; 2], a: &LinkCapsule, b: &LinkCapsule, margin: f64) -> Self {
        CapsulePair {
            capsules,
            ends: [[a.from, a.to], [b.from, b.to]],
            reach: a.radius + b.radius + margin,
        }
    }
}

impl PathConstraint for CapsulePair {
    fn value(&self, at: &PointKinematics) -> f64 {
        let [[p0, p1], [q0, q1]] = &self.ends;
        let point = |k| at.position(k);
        self.reach - segment_distance(&point(p0), &point(p1), &point(q0), &point(q1))
    }

    fn gradient(&self, at: &PointKinematics, grad: &mut Gradient) {
        self.value_and_gradient(at, grad);
    }

    /// g and ∂g/∂q from the same closest points.
    fn value_and_gradient(&self, at: &PointKinematics, grad: &mut Gradient) -> f64 {
        grad.qd.fill(0.0);
        let grad_q = &mut grad.q;
        let [[a0, a1], [b0, b1]] = &self.ends;
        let ((p0, np0), (p1, np1)) = (at.keypoint(a0), at.keypoint(a1));
        let ((q0, nq0), (q1, nq1)) = (at.keypoint(b0), at.keypoint(b1));
        let (s, t) = closest_segment_parameters(&p0, &p1, &q0, &q1);
        let offset = (p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t);
        let distance = offset.norm();
        grad_q.iter_mut().for_each(|g| *g = 0.0);
        if distance < 1e-12 {
            // The axes cross: no direction to push (never at a feasible point).
            return self.reach - distance;
        }
        let normal = offset / distance;
        let parts = [
            (p0, np0, 1.0 - s),
            (p1, np1, s),
            (q0, nq0, -(1.0 - t)),
            (q1, nq1, -t),
        ];
        // A joint that moves all four ends moves both segments rigidly: the weights sum to zero
        // and Σ wₖ pₖ = P − Q is along the normal, so its entry is zero (the sum below would
        // only give rounding noise).
        let common = np0.min(np1).min(nq0).min(nq1);
        for (j, g) in grad_q.iter_mut().enumerate().skip(common) {
            let dx: Vector3<f64> = parts
                .iter()
                .map(|(p, moved_by, w)| at.jacobian_column(j, *moved_by, p) * *w)
                .sum();
            *g = -normal.dot(&dx);
        }
        self.reach - distance
    }

    fn describe(&self, problem: &Problem) -> String {
        let [a, b] = self.capsules.map(|c| &problem.capsules[c].name);
        format!("self-collision of capsules '{a}' and '{b}'")
    }

    fn joints(&self, n: usize) -> usize {
        self.ends
            .iter()
            .flatten()
            .map(|k| k.joints_moving(n))
            .max()
            .unwrap_or(0)
    }

    /// The two capsules' boxes clear of each other.
    fn clearly_satisfied(&self, capsule_boxes: &[Aabb]) -> bool {
        let [a, b] = self.capsules.map(|c| &capsule_boxes[c]);
        clears(a.gap_squared(b), self.reach)
    }
}
