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
