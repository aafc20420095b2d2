//! A solid cylinder with flat caps: the points within `radius` of the axis [a, b] whose
//! projection onto the axis line falls between a and b (a post, a pipe, a column).
//!
//! For a point x, with u the unit axis, c the midpoint, h the half-length, z = (x − c)·u,
//! w = x − c − z u its radial offset (r = |w|, ŵ = w / r) and q = (r − R, |z| − h):
//! - outside (q₀ > 0 or q₁ > 0), `sd = |max(q, 0)|`, n = (max(q₀, 0) ŵ + max(q₁, 0) sign(z) u) / sd
//!   (the nearest surface point is on the side, on a cap, or on a rim circle);
//! - inside, `sd = max(q₀, q₁)`, n = ŵ (side nearer) or sign(z) u (cap nearer).
//!
//! sd is the signed distance of a convex set, so it is convex, and so is its restriction to a
//! segment: a golden-section search over s finds the segment's nearest point, where n gives
//! the gradient (the module docs of [`super`]). On the axis ŵ is any unit vector normal to u.

use nalgebra::Vector3;

use super::{Away, Nearest, Solid};
use crate::geometry::{Aabb, golden_minimum, point_at};

/// The points within `radius` of the axis [a, b], between the planes through a and b normal to
/// it (the caps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Centre of one cap.
    pub a: Vector3<f64>,
    /// Centre of the other cap.
    pub b: Vector3<f64>,
    pub radius: f64,
}

impl Cylinder {
    /// The signed distance of point `x` and its gradient (the unit direction away from the
    /// cylinder), as in the module docs. The axis must have non-zero length.
    pub fn point_distance(&self, x: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let axis = self.b - self.a;
        let half = 0.5 * axis.norm();
        let u = axis / (2.0 * half);
        let p = x - 0.5 * (self.a + self.b);
        let z = p.dot(&u);
        let w = p - u * z;
        let r = w.norm();
        let radial = if r > 1e-12 { w / r } else { normal_to(&u) };
        let along = if z < 0.0 { -u } else { u };
        let q = (r - self.radius, z.abs() - half);
        let outside = (q.0.max(0.0), q.1.max(0.0));
        let sd = outside.0.hypot(outside.1);
        if sd > 0.0 {
            (sd, (radial * outside.0 + along * outside.1) / sd)
        } else if q.0 >= q.1 {
            (q.0, radial)
        } else {
            (q.1, along)
        }
    }
}

/// A unit vector normal to the unit vector `u`.
fn normal_to(u: &Vector3<f64>) -> Vector3<f64> {
    let other = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    u.cross(&other).normalize()
}

impl Solid for Cylinder {
    fn nearest(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Nearest {
        let sd = |s: f64| self.point_distance(&point_at(a, b, s)).0;
        let s = golden_minimum(&sd);
        let (distance, n) = self.point_distance(&point_at(a, b, s));
        Nearest {
            distance,
            s,
            away: Away::Unit(n),
        }
    }

    /// Each cap is a disc of radius R normal to u, whose extent along world axis i is
    /// R √(1 − uᵢ²); the cylinder is their convex hull.
    fn bounds(&self) -> Option<Aabb> {
        let u = (self.b - self.a).normalize();
        let extent = u.map(|ui| self.radius * (1.0 - ui * ui).max(0.0).sqrt());
        Some(Aabb {
            lo: self.a.inf(&self.b) - extent,
            hi: self.a.sup(&self.b) + extent,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::{Shape, check::check};

    /// The signed distance of a point the slow obvious way: in a frame built from the axis, the
    /// nearest point of the solid by clamping the axial coordinate to [0, L] and the radial
    /// offset to R; outside, the distance to it; inside, minus the distance to the nearest of
    /// the side and the two caps.
    fn reference(x: &Vector3<f64>, c: &Cylinder) -> f64 {
        let length = (c.b - c.a).norm();
        let u = (c.b - c.a) / length;
        let t = (x - c.a).dot(&u);
        let radial = x - c.a - u * t;
        let r = radial.norm();
        let scale = if r > c.radius { c.radius / r } else { 1.0 };
        let nearest = c.a + u * t.clamp(0.0, length) + radial * scale;
        if (0.0..=length).contains(&t) && r <= c.radius {
            -(c.radius - r).min(t).min(length - t)
        } else {
            (x - nearest).norm()
        }
    }

    fn cylinders() -> Vec<Cylinder> {
        let v = Vector3::new;
        vec![
            // Vertical, as a post.
            Cylinder {
                a: v(0.3, 0.2, -0.2),
                b: v(0.3, 0.2, 0.5),
                radius: 0.15,
            },
            // Tilted and thick: segments meet its side, caps and rims.
            Cylinder {
                a: v(-0.1, 0.0, 0.1),
                b: v(0.6, 0.3, 0.4),
                radius: 0.2,
            },
            // Short and wide, along y.
            Cylinder {
                a: v(0.5, 0.3, 0.2),
                b: v(0.5, 0.45, 0.2),
                radius: 0.3,
            },
        ]
    }

    #[test]
    fn cylinder_distances_gradients_and_bounds() {
        let mut checked = 0;
        for c in cylinders() {
            checked += check(&Shape::Cylinder(c), |x| reference(x, &c), false);
        }
        assert!(checked >= 8, "{checked} gradients checked");
    }

    /// The point distance's gradient against central differences, at points outside near the
    /// side, a cap and a rim, and inside nearer the side or a cap.
    #[test]
    fn point_gradient_matches_finite_differences() {
        let c = cylinders()[1];
        let v = Vector3::new;
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..200 {
            let x = v(0.25, 0.15, 0.25) + v(next(), next(), next()) * 1.4;
            let (d, n) = c.point_distance(&x);
            assert!((d - reference(&x, &c)).abs() < 1e-12, "{x:?}: {d}");
            let fd = crate::testing::jacobian(
                |y| vec![c.point_distance(&v(y[0], y[1], y[2])).0],
                &[x.x, x.y, x.z],
                1e-7,
            );
            let analytic = nalgebra::DMatrix::from_row_slice(1, 3, n.as_slice());
            crate::testing::assert_matrix_close(&analytic, &fd, 1e-5, 1e-7, &format!("{x:?}"));
        }
    }

    #[test]
    fn on_the_axis_any_normal_direction_is_a_unit_subgradient() {
        let c = cylinders()[0];
        let (d, n) = c.point_distance(&Vector3::new(0.3, 0.2, 0.1));
        assert!((d + 0.15).abs() < 1e-15);
        assert!((n.norm() - 1.0).abs() < 1e-15 && n.z.abs() < 1e-15);
    }

    #[test]
    fn bounds_are_tight_for_an_axis_aligned_cylinder() {
        let b = Shape::Cylinder(cylinders()[0]).bounds().expect("bounded");
        let expected = (
            Vector3::new(0.15, 0.05, -0.2),
            Vector3::new(0.45, 0.35, 0.5),
        );
        assert!((b.lo - expected.0).norm() < 1e-15 && (b.hi - expected.1).norm() < 1e-15);
    }
}
