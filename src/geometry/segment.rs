//! Closest points between two segments, and between a point and a segment.
//!
//! A segment [p₀, p₁] is the set `p(s) = p₀ + s (p₁ − p₀)`, s ∈ [0, 1]; a segment whose ends
//! coincide (squared length below [`DEGENERATE`]) is a point. At the closest pair (s, t) of two
//! segments with n = (p(s) − q(t)) / |p(s) − q(t)|, the distance has the gradient
//! `∂|p − q| = n · ((1 − s) ∂p₀ + s ∂p₁ − (1 − t) ∂q₀ − t ∂q₁)`: (s, t) are optimal, or
//! clamped at an end, so their own variation does not count (envelope theorem).

use nalgebra::Vector3;

/// Below this squared length a segment is treated as a point.
pub const DEGENERATE: f64 = 1e-24;

/// The point `a + s (b − a)` of the segment [a, b].
pub fn point_at(a: &Vector3<f64>, b: &Vector3<f64>, s: f64) -> Vector3<f64> {
    a + (b - a) * s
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
    use crate::testing::{assert_matrix_close, jacobian};
    use nalgebra::DMatrix;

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

    fn cases() -> [[Vector3<f64>; 4]; 6] {
        let v = Vector3::new;
        [
            // Crossing at right angles, apart.
            [
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(0.5, 1.0, -1.0),
                v(0.5, 1.0, 1.0),
            ],
            // Parallel, beyond the end.
            [
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(2.0, 1.0, 0.0),
                v(3.0, 1.0, 0.0),
            ],
            // Parallel, overlapping.
            [
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(0.2, 0.5, 0.0),
                v(0.8, 0.5, 0.0),
            ],
            // A point and a segment.
            [
                v(0.1, 0.2, 0.3),
                v(0.1, 0.2, 0.3),
                v(-1.0, 0.0, 0.0),
                v(1.0, 0.5, 0.2),
            ],
            // Two points.
            [
                v(0.1, 0.2, 0.3),
                v(0.1, 0.2, 0.3),
                v(0.4, -0.2, 0.0),
                v(0.4, -0.2, 0.0),
            ],
            // Skew, general.
            [
                v(0.3, -0.4, 0.2),
                v(-0.2, 0.6, 0.9),
                v(0.5, 0.5, 0.5),
                v(-0.7, 0.1, 0.3),
            ],
        ]
    }

    #[test]
    fn distances_match_brute_force_including_parallel_and_degenerate_segments() {
        for [p0, p1, q0, q1] in cases() {
            let exact = segment_distance(&p0, &p1, &q0, &q1);
            let brute = sampled(&p0, &p1, &q0, &q1);
            assert!(
                exact <= brute + 1e-12 && brute - exact < 5e-3,
                "{exact} vs {brute}"
            );
            assert!((exact - segment_distance(&q0, &q1, &p0, &p1)).abs() < 1e-12);
        }
    }

    #[test]
    fn point_parameters_are_the_nearest_points() {
        let v = Vector3::new;
        let (a, b) = (v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0));
        assert_eq!(closest_parameter(&a, &b, &v(0.5, 1.0, 0.0)), 0.25);
        assert_eq!(closest_parameter(&a, &b, &v(-1.0, 1.0, 0.0)), 0.0);
        assert_eq!(closest_parameter(&a, &b, &v(3.0, -1.0, 2.0)), 1.0);
        assert_eq!(closest_parameter(&a, &a, &v(3.0, -1.0, 2.0)), 0.0);
        assert_eq!(point_at(&a, &b, 0.25), v(0.5, 0.0, 0.0));
    }

    /// The gradient of the module docs, from the closest parameters, against central differences
    /// over all twelve end coordinates, where the distance is differentiable: not for the
    /// overlapping parallel pair (the closest pair is not unique) nor for a point (moving one of
    /// its ends makes a segment, whose nearer end then takes over).
    #[test]
    fn the_distance_gradient_from_the_closest_parameters_matches_finite_differences() {
        let ends = |x: &[f64]| -> [Vector3<f64>; 4] {
            std::array::from_fn(|k| Vector3::new(x[3 * k], x[3 * k + 1], x[3 * k + 2]))
        };
        let v = Vector3::new;
        let more = [
            // The closest pair at an end of one segment and inside the other.
            [
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(1.3, -0.4, 0.2),
                v(1.5, 0.6, 0.1),
            ],
            // At the far end of the second, inside the first.
            [
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(2.0, 3.0, 0.4),
                v(0.5, 1.0, 0.1),
            ],
            // At an end of both.
            [
                v(0.0, 0.0, 0.0),
                v(-0.5, 0.2, 0.1),
                v(0.3, 0.4, 0.5),
                v(0.9, 0.5, 0.8),
            ],
        ];
        let general = [0, 1, 5].map(|k| cases()[k]);
        for (k, case) in general.iter().chain(&more).enumerate() {
            let x: Vec<f64> = case.iter().flat_map(|p| p.iter().copied()).collect();
            let [p0, p1, q0, q1] = ends(&x);
            let (s, t) = closest_segment_parameters(&p0, &p1, &q0, &q1);
            let n = (point_at(&p0, &p1, s) - point_at(&q0, &q1, t)).normalize();
            let weights = [1.0 - s, s, -(1.0 - t), -t];
            let analytic = DMatrix::from_fn(1, 12, |_, j| weights[j / 3] * n[j % 3]);
            let fd = jacobian(
                |x| {
                    let [p0, p1, q0, q1] = ends(x);
                    vec![segment_distance(&p0, &p1, &q0, &q1)]
                },
                &x,
                1e-6,
            );
            assert_matrix_close(&analytic, &fd, 1e-6, 1e-8, &format!("case {k}"));
        }
    }
}
