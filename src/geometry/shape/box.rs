//! An oriented box: `world = center + rotation · local`, |local| ≤ half_extents componentwise.
//!
//! The signed distance of a point to a box is convex, and so is its restriction to the
//! segment: a golden-section search over s finds the minimum. In the box frame, with
//! q = |u| − e, the distance is |max(q, 0)| outside (n along the clamped offset: a face, edge or
//! corner normal) and max qᵢ inside (n the nearest face's normal).

use nalgebra::{Rotation3, Vector3};

use super::{Away, Nearest, Solid};
use crate::geometry::{Aabb, golden_minimum, point_at};

/// An oriented box: `world = center + rotation · local`, |local| ≤ half_extents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    pub center: Vector3<f64>,
    pub half_extents: Vector3<f64>,
    pub rotation: Rotation3<f64>,
}

impl Solid for Cuboid {
    fn nearest(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Nearest {
        let local = |s: f64| self.rotation.inverse() * (point_at(a, b, s) - self.center);
        let sd = |s: f64| box_signed_distance(&local(s), &self.half_extents).0;
        let s = golden_minimum(&sd);
        let (distance, n_local) = box_signed_distance(&local(s), &self.half_extents);
        Nearest {
            distance,
            s,
            away: Away::Unit(self.rotation * n_local),
        }
    }

    fn bounds(&self) -> Option<Aabb> {
        let extent = self.rotation.matrix().abs() * self.half_extents;
        Some(Aabb {
            lo: self.center - extent,
            hi: self.center + extent,
        })
    }
}

/// Signed distance from local point u to the box |u| ≤ e, and its gradient (the outward
/// direction to the nearest surface point).
fn box_signed_distance(u: &Vector3<f64>, e: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let q = u.abs() - e;
    let outside = q.map(|v| v.max(0.0));
    if outside.norm() > 0.0 {
        let n = outside.component_mul(&u.map(|v| if v < 0.0 { -1.0 } else { 1.0 }));
        return (outside.norm(), n.normalize());
    }
    // Inside: the nearest face is the one with the largest (least negative) q.
    let i = (0..3).max_by(|&i, &j| q[i].total_cmp(&q[j])).unwrap_or(0);
    let mut n = Vector3::zeros();
    n[i] = if u[i] < 0.0 { -1.0 } else { 1.0 };
    (q[i], n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::{Shape, check::check};

    /// The signed distance of a local point the slow obvious way: outside, the distance to its
    /// clamp into the box; inside, minus the distance to the nearest face.
    fn reference(u: &Vector3<f64>, e: &Vector3<f64>) -> f64 {
        let clamped = Vector3::from_fn(|i, _| u[i].clamp(-e[i], e[i]));
        if clamped != *u {
            return (u - clamped).norm();
        }
        -(0..3)
            .map(|i| e[i] - u[i].abs())
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn box_distances_gradients_and_bounds() {
        let v = Vector3::new;
        let mut checked = 0;
        for (center, half_extents, rotation) in [
            (
                v(0.5, 0.0, 0.3),
                v(0.2, 0.1, 0.05),
                Rotation3::from_euler_angles(0.3, -0.2, 0.7),
            ),
            (v(0.0, 0.3, 0.1), v(0.15, 0.25, 0.1), Rotation3::identity()),
        ] {
            let shape = Shape::Box(Cuboid {
                center,
                half_extents,
                rotation,
            });
            let sd =
                |x: &Vector3<f64>| reference(&(rotation.transpose() * (x - center)), &half_extents);
            checked += check(&shape, sd, false);
        }
        assert!(checked >= 8, "{checked} gradients checked");
    }
}
