//! Closest points between segments, for capsule distances.

use nalgebra::Vector3;

/// Below this squared length a segment is treated as a point.
const DEGENERATE: f64 = 1e-24;

/// Parameters (s, t) ∈ [0, 1]² of the closest points `p0 + s (p1 − p0)` and `q0 + t (q1 − q0)` of
/// two segments (Ericson, *Real-Time Collision Detection*, §5.1.9). Degenerate segments are
/// points; for parallel segments one of the closest pairs is returned.
pub fn closest_segment_parameters(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> (f64, f64) {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    if a <= DEGENERATE && e <= DEGENERATE {
        return (0.0, 0.0);
    }
    if a <= DEGENERATE {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(&r);
    if e <= DEGENERATE {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(&d2);
    let denominator = a * e - b * b;
    // Parallel segments (denominator 0): start from s = 0, the clamping below finds t.
    let mut s = if denominator > 1e-14 * a * e {
        ((b * f - c * e) / denominator).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    (s, t)
}

/// Distance between two segments.
pub fn segment_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    let (s, t) = closest_segment_parameters(p0, p1, q0, q1);
    ((p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over a fine grid of both parameters.
    fn sampled(p0: &Vector3<f64>, p1: &Vector3<f64>, q0: &Vector3<f64>, q1: &Vector3<f64>) -> f64 {
        let n = 400;
        let mut best = f64::INFINITY;
        for i in 0..=n {
            let p = p0 + (p1 - p0) * (i as f64 / n as f64);
            for j in 0..=n {
                best = best.min((p - (q0 + (q1 - q0) * (j as f64 / n as f64))).norm());
            }
        }
        best
    }

    #[test]
    fn distances_match_brute_force_including_parallel_and_degenerate_segments() {
        let v = Vector3::new;
        let cases = [
            (
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(0.5, 1.0, -1.0),
                v(0.5, 1.0, 1.0),
            ),
            (
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(2.0, 1.0, 0.0),
                v(3.0, 1.0, 0.0),
            ),
            (
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(0.2, 0.5, 0.0),
                v(0.8, 0.5, 0.0),
            ),
            (
                v(0.1, 0.2, 0.3),
                v(0.1, 0.2, 0.3),
                v(-1.0, 0.0, 0.0),
                v(1.0, 0.5, 0.2),
            ),
            (
                v(0.1, 0.2, 0.3),
                v(0.1, 0.2, 0.3),
                v(0.4, -0.2, 0.0),
                v(0.4, -0.2, 0.0),
            ),
            (
                v(0.3, -0.4, 0.2),
                v(-0.2, 0.6, 0.9),
                v(0.5, 0.5, 0.5),
                v(-0.7, 0.1, 0.3),
            ),
        ];
        for (p0, p1, q0, q1) in cases {
            let exact = segment_distance(&p0, &p1, &q0, &q1);
            let brute = sampled(&p0, &p1, &q0, &q1);
            assert!(
                exact <= brute + 1e-12 && brute - exact < 5e-3,
                "{exact} vs {brute}"
            );
            assert!((exact - segment_distance(&q0, &q1, &p0, &p1)).abs() < 1e-12);
        }
    }
}

/// A solid obstacle shape in world coordinates.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Sphere {
        center: Vector3<f64>,
        radius: f64,
    },
    /// The points within `radius` of the segment [a, b].
    Capsule {
        a: Vector3<f64>,
        b: Vector3<f64>,
        radius: f64,
    },
    /// An oriented box: `world = center + rotation · local`, |local| ≤ half_extents.
    Box {
        center: Vector3<f64>,
        half_extents: Vector3<f64>,
        rotation: nalgebra::Rotation3<f64>,
    },
    /// The half-space `normal · (x − point) ≤ 0` (normal unit, pointing to the free side): a
    /// table top or a wall.
    HalfSpace {
        point: Vector3<f64>,
        normal: Vector3<f64>,
    },
}

impl Shape {
    /// An axis-aligned box containing the shape (`None` for a half-space).
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Sphere { center, radius } => Some(Aabb::of_point(center).grown(*radius)),
            Shape::Capsule { a, b, radius } => Some(Aabb::of_segment(a, b).grown(*radius)),
            Shape::Box {
                center,
                half_extents,
                rotation,
            } => {
                let extent = rotation.matrix().abs() * half_extents;
                Some(Aabb {
                    lo: center - extent,
                    hi: center + extent,
                })
            }
            Shape::HalfSpace { .. } => None,
        }
    }
}

/// An axis-aligned box, for distance bounds far cheaper than the distances themselves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub lo: Vector3<f64>,
    pub hi: Vector3<f64>,
}

impl Aabb {
    pub fn of_point(p: &Vector3<f64>) -> Self {
        Aabb { lo: *p, hi: *p }
    }

    pub fn of_segment(a: &Vector3<f64>, b: &Vector3<f64>) -> Self {
        Aabb {
            lo: a.inf(b),
            hi: a.sup(b),
        }
    }

    /// The box grown by `r` on every side.
    pub fn grown(&self, r: f64) -> Self {
        Aabb {
            lo: self.lo.add_scalar(-r),
            hi: self.hi.add_scalar(r),
        }
    }

    /// The squared distance between two boxes (0 if they overlap), at most the squared distance
    /// between anything inside one and anything inside the other.
    pub fn gap_squared(&self, other: &Aabb) -> f64 {
        (0..3)
            .map(|i| {
                let gap = (other.lo[i] - self.hi[i]).max(self.lo[i] - other.hi[i]);
                gap.max(0.0).powi(2)
            })
            .sum()
    }
}

/// The signed distance between segment [a, b] and a shape (negative: penetration), the segment
/// parameter s of the segment's nearest point, and the unit direction n along which moving that
/// point increases the distance: `∂d = n · ((1 − s) ∂a + s ∂b)` (a subgradient where the
/// nearest surface is not unique, which happens only inside a shape).
pub fn segment_shape_distance(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    shape: &Shape,
) -> (f64, f64, Vector3<f64>) {
    let (d, s, away) = nearest_to_shape(a, b, shape);
    (d, s, away.unit())
}

/// The signed distance of [`segment_shape_distance`] alone, without normalising a direction.
pub fn segment_shape_signed_distance(a: &Vector3<f64>, b: &Vector3<f64>, shape: &Shape) -> f64 {
    nearest_to_shape(a, b, shape).0
}

/// The direction in which the segment's nearest point moves away from a shape.
enum Away {
    /// From the shape's nearest point to the segment's: of any length, zero on contact.
    Offset(Vector3<f64>),
    Unit(Vector3<f64>),
}

impl Away {
    fn unit(self) -> Vector3<f64> {
        match self {
            Away::Offset(v) if v.norm() > 1e-12 => v.normalize(),
            Away::Offset(_) => Vector3::z(),
            Away::Unit(n) => n,
        }
    }
}

/// [`segment_shape_distance`] with the direction left unnormalised.
fn nearest_to_shape(a: &Vector3<f64>, b: &Vector3<f64>, shape: &Shape) -> (f64, f64, Away) {
    let along = |s: f64| a + (b - a) * s;
    match shape {
        Shape::Sphere { center, radius } => {
            let s = closest_parameter(a, b, center);
            let offset = along(s) - center;
            (offset.norm() - radius, s, Away::Offset(offset))
        }
        Shape::Capsule {
            a: c0,
            b: c1,
            radius,
        } => {
            let (s, t) = closest_segment_parameters(a, b, c0, c1);
            let offset = along(s) - (c0 + (c1 - c0) * t);
            (offset.norm() - radius, s, Away::Offset(offset))
        }
        Shape::HalfSpace { point, normal } => {
            let (da, db) = (normal.dot(&(a - point)), normal.dot(&(b - point)));
            if da <= db {
                (da, 0.0, Away::Unit(*normal))
            } else {
                (db, 1.0, Away::Unit(*normal))
            }
        }
        Shape::Box {
            center,
            half_extents,
            rotation,
        } => {
            // The signed distance to a convex set is convex, and so is its restriction to the
            // segment: a golden-section search finds the minimum over s.
            let local = |s: f64| rotation.inverse() * (along(s) - center);
            let sd = |s: f64| box_signed_distance(&local(s), half_extents).0;
            let s = golden_minimum(&sd);
            let (d, n_local) = box_signed_distance(&local(s), half_extents);
            (d, s, Away::Unit(rotation * n_local))
        }
    }
}

/// The segment parameter t ∈ [0, 1] of the point of [a, b] closest to c.
pub fn closest_parameter(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 <= DEGENERATE {
        return 0.0;
    }
    ((c - a).dot(&ab) / len2).clamp(0.0, 1.0)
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

/// The minimiser over [0, 1] of a convex function, by golden-section search with the ends.
fn golden_minimum(f: &dyn Fn(f64) -> f64) -> f64 {
    let mid = golden_section(f, 0.0, 1.0, 80);
    [0.0, mid, 1.0]
        .into_iter()
        .min_by(|&p, &q| f(p).total_cmp(&f(q)))
        .unwrap_or(mid)
}

/// Golden-section search for the minimiser of a unimodal `f` inside [lo, hi]; each iteration
/// shrinks the bracket by 0.618.
pub(crate) fn golden_section(
    f: &dyn Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    iterations: usize,
) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut x1, mut x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..iterations {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - ratio * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + ratio * (hi - lo);
            f2 = f(x2);
        }
    }
    if f1 <= f2 { x1 } else { x2 }
}

#[cfg(test)]
mod shape_tests {
    use super::*;
    use nalgebra::Rotation3;

    /// Signed distance from a point to each shape, the slow obvious way.
    fn point_distance(x: &Vector3<f64>, shape: &Shape) -> f64 {
        match shape {
            Shape::Sphere { center, radius } => (x - center).norm() - radius,
            Shape::Capsule { a, b, radius } => {
                (0..=2000)
                    .map(|i| (x - (a + (b - a) * (i as f64 / 2000.0))).norm())
                    .fold(f64::INFINITY, f64::min)
                    - radius
            }
            Shape::HalfSpace { point, normal } => normal.dot(&(x - point)),
            Shape::Box {
                center,
                half_extents,
                rotation,
            } => box_signed_distance(&(rotation.inverse() * (x - center)), half_extents).0,
        }
    }

    fn shapes() -> Vec<Shape> {
        let v = Vector3::new;
        vec![
            Shape::Sphere {
                center: v(0.3, 0.1, 0.2),
                radius: 0.1,
            },
            Shape::Capsule {
                a: v(0.0, 0.5, 0.0),
                b: v(0.4, 0.5, 0.3),
                radius: 0.05,
            },
            Shape::HalfSpace {
                point: v(0.0, 0.0, 0.05),
                normal: v(0.0, 0.0, 1.0),
            },
            Shape::Box {
                center: v(0.5, 0.0, 0.3),
                half_extents: v(0.2, 0.1, 0.05),
                rotation: Rotation3::from_euler_angles(0.3, -0.2, 0.7),
            },
        ]
    }

    #[test]
    fn box_gaps_bound_the_distances() {
        let v = Vector3::new;
        let segments = [
            (v(-0.2, -0.3, 0.4), v(0.6, 0.4, 0.1)),
            (v(0.9, 0.8, 0.6), v(1.1, 0.9, 0.9)),
            (v(-0.6, 0.1, -0.2), v(-0.5, -0.4, 0.1)),
            (v(0.1, 0.2, 0.3), v(0.1, 0.2, 0.3)),
        ];
        let mut separated = 0;
        for shape in shapes() {
            for (a, b) in &segments {
                let Some(bounds) = shape.bounds() else {
                    continue;
                };
                let gap2 = Aabb::of_segment(a, b).gap_squared(&bounds);
                let d = segment_shape_distance(a, b, &shape).0;
                assert!(
                    gap2 <= d.max(0.0).powi(2) + 1e-15,
                    "{shape:?}: {gap2} vs {d}²"
                );
                separated += usize::from(gap2 > 0.0);
            }
        }
        assert!(separated >= 3, "only {separated} separated boxes");
        for ((p0, p1), (q0, q1)) in segments.iter().zip(segments.iter().skip(1)) {
            let gap2 = Aabb::of_segment(p0, p1).gap_squared(&Aabb::of_segment(q0, q1));
            assert!(gap2 <= segment_distance(p0, p1, q0, q1).powi(2) + 1e-15);
        }
    }

    #[test]
    fn segment_distances_match_dense_sampling_and_gradients_match_finite_differences() {
        let v = Vector3::new;
        let segments = [
            (v(-0.2, -0.3, 0.4), v(0.6, 0.4, 0.1)),
            (v(0.45, 0.0, 0.6), v(0.55, 0.05, 0.0)),
            (v(0.1, 0.2, 0.3), v(0.1, 0.2, 0.3)),
        ];
        for shape in shapes() {
            for (a, b) in &segments {
                let (d, s, n) = segment_shape_distance(a, b, &shape);
                let sampled = (0..=4000)
                    .map(|i| point_distance(&(a + (b - a) * (i as f64 / 4000.0)), &shape))
                    .fold(f64::INFINITY, f64::min);
                assert!((d - sampled).abs() < 2e-4, "{shape:?}: {d} vs {sampled}");
                // Moving both ends by δ changes d by n·δ (first order). Inside a shape the nearest
                // surface can switch (a penetrating segment crossing a box's medial plane): the
                // direction is then only a subgradient, so the check is for clear segments.
                if d <= 0.0 {
                    continue;
                }
                let delta = v(1e-6, -2e-6, 1.5e-6);
                let (d2, _, _) = segment_shape_distance(&(a + delta), &(b + delta), &shape);
                assert!(
                    ((d2 - d) - n.dot(&delta)).abs() < 1e-9,
                    "{shape:?} s = {s}: {} vs {}",
                    d2 - d,
                    n.dot(&delta)
                );
            }
        }
    }
}
