//! Self-collision: two link capsules stay apart. With closest points P = p₀ + s(p₁ − p₀) and
//! Q = q₀ + t(q₁ − q₀) of the two segments and n = (P − Q)/|P − Q|,
//! `g = margin + r_a + r_b − |P − Q|` and `∂|P − Q| = n · ((1 − s)∂p₀ + s ∂p₁ − (1 − t)∂q₀ − t ∂q₁)`
//! (s, t held: they are optimal, or clamped at an end).

use nalgebra::Matrix3xX;

use crate::kinematics::geometry::closest_segment_parameters;
use crate::kinematics::point_jacobian;
use crate::problem::{Keypoint, LinkCapsule};

use super::PointKinematics;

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

    pub fn value(&self, at: &PointKinematics) -> f64 {
        let [[p0, p1], [q0, q1]] = self.ends.map(|e| e.map(|k| at.keypoint(k).0));
        let (s, t) = closest_segment_parameters(&p0, &p1, &q0, &q1);
        self.reach - ((p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t)).norm()
    }

    pub fn gradient(&self, at: &PointKinematics, grad_q: &mut [f64]) {
        let [[(p0, np0), (p1, np1)], [(q0, nq0), (q1, nq1)]] =
            self.ends.map(|e| e.map(|k| at.keypoint(k)));
        let (s, t) = closest_segment_parameters(&p0, &p1, &q0, &q1);
        let offset = (p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t);
        let distance = offset.norm();
        grad_q.iter_mut().for_each(|g| *g = 0.0);
        if distance < 1e-12 {
            return; // the axes cross: no direction to push (never at a feasible point)
        }
        let normal = offset / distance;
        let jac = |p, n| -> Matrix3xX<f64> { point_jacobian(&at.frames, n, p) };
        let parts = [
            (jac(&p0, np0), 1.0 - s),
            (jac(&p1, np1), s),
            (jac(&q0, nq0), -(1.0 - t)),
            (jac(&q1, nq1), -t),
        ];
        for (j, g) in grad_q.iter_mut().enumerate() {
            let dx: nalgebra::Vector3<f64> = parts.iter().map(|(m, w)| m.column(j) * *w).sum();
            *g = -normal.dot(&dx);
        }
    }
}
