//! Obstacle clearance of one link capsule from one sphere: the exact distance from the sphere's
//! centre c to the capsule's segment [a, b], minus both radii and the margin, must be ≥ 0:
//! `g = margin + r_sphere + r_capsule − |c − x*|`, x* the closest point of the segment.
//!
//! Gradient: with n = (x* − c)/|x* − c| and x* = a + t(b − a), `∂|c − x*| = n · ((1 − t) ∂a + t ∂b)`
//! (the ∂t term vanishes: n ⟂ (b − a) at an interior t, and t is constant when clamped).

use nalgebra::Vector3;

use crate::kinematics::point_jacobian;
use crate::problem::{Keypoint, LinkCapsule, SphereObstacle};

use super::PointKinematics;

#[derive(Clone, Debug)]
pub struct CapsuleClearance {
    pub obstacle: usize,
    pub capsule: usize,
    center: Vector3<f64>,
    from: Keypoint,
    to: Keypoint,
    /// Sphere radius + capsule radius + margin (m).
    reach: f64,
}

/// The segment parameter t ∈ [0, 1] of the point of [a, b] closest to c.
pub fn closest_parameter(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 < 1e-24 {
        return 0.0; // a point capsule (coincident keypoints): a sphere
    }
    ((c - a).dot(&ab) / len2).clamp(0.0, 1.0)
}

impl CapsuleClearance {
    pub fn new(
        obstacle: usize,
        capsule: usize,
        sphere: &SphereObstacle,
        link: &LinkCapsule,
        margin: f64,
    ) -> Self {
        CapsuleClearance {
            obstacle,
            capsule,
            center: sphere.center,
            from: link.from,
            to: link.to,
            reach: sphere.radius + link.radius + margin,
        }
    }

    pub fn value(&self, at: &PointKinematics) -> f64 {
        let (a, _) = at.keypoint(self.from);
        let (b, _) = at.keypoint(self.to);
        let t = closest_parameter(&a, &b, &self.center);
        self.reach - (a + (b - a) * t - self.center).norm()
    }

    pub fn gradient(&self, at: &PointKinematics, grad_q: &mut [f64]) {
        let (a, na) = at.keypoint(self.from);
        let (b, nb) = at.keypoint(self.to);
        let t = closest_parameter(&a, &b, &self.center);
        let offset = a + (b - a) * t - self.center;
        let distance = offset.norm();
        grad_q.iter_mut().for_each(|g| *g = 0.0);
        if distance < 1e-12 {
            return; // centre on the segment: no direction to push (never at a feasible point)
        }
        let normal = offset / distance;
        let ja = point_jacobian(&at.frames, na, &a);
        let jb = point_jacobian(&at.frames, nb, &b);
        for (j, g) in grad_q.iter_mut().enumerate() {
            let dx = ja.column(j) * (1.0 - t) + jb.column(j) * t;
            *g = -normal.dot(&dx);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_matches_dense_sampling() {
        let a = Vector3::new(0.1, -0.2, 0.3);
        let b = Vector3::new(0.5, 0.4, -0.1);
        for c in [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(0.3, 0.1, 0.1),
        ] {
            let t = closest_parameter(&a, &b, &c);
            let exact = (a + (b - a) * t - c).norm();
            let sampled = (0..=100_000)
                .map(|i| (a + (b - a) * (i as f64 / 100_000.0) - c).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                exact <= sampled + 1e-15 && sampled - exact < 1e-9,
                "{exact} vs {sampled}"
            );
        }
        // Degenerate segment.
        assert_eq!(closest_parameter(&a, &a, &b), 0.0);
    }
}
