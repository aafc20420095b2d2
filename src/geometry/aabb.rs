//! Axis-aligned bounding boxes, for distance bounds far cheaper than the distances themselves:
//! the gap between two boxes is at most the distance between anything inside one and anything
//! inside the other, so a large gap proves clearance without computing it.

use nalgebra::Vector3;

/// An axis-aligned box `lo ≤ x ≤ hi` (componentwise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub lo: Vector3<f64>,
    pub hi: Vector3<f64>,
}

impl Aabb {
    /// The box of one point.
    pub fn of_point(p: &Vector3<f64>) -> Self {
        Aabb { lo: *p, hi: *p }
    }

    /// The box of the segment [a, b].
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::segment_distance;

    #[test]
    fn segment_box_gaps_bound_the_segment_distances() {
        let v = Vector3::new;
        let segments = [
            (v(-0.2, -0.3, 0.4), v(0.6, 0.4, 0.1)),
            (v(0.9, 0.8, 0.6), v(1.1, 0.9, 0.9)),
            (v(-0.6, 0.1, -0.2), v(-0.5, -0.4, 0.1)),
            (v(0.1, 0.2, 0.3), v(0.1, 0.2, 0.3)),
        ];
        let mut separated = 0;
        for (p0, p1) in &segments {
            for (q0, q1) in &segments {
                let gap2 = Aabb::of_segment(p0, p1).gap_squared(&Aabb::of_segment(q0, q1));
                assert!(gap2 <= segment_distance(p0, p1, q0, q1).powi(2) + 1e-15);
                separated += usize::from(gap2 > 0.0);
            }
        }
        assert!(separated >= 6, "only {separated} separated pairs");
    }

    #[test]
    fn growing_and_points() {
        let b = Aabb::of_point(&Vector3::new(1.0, 2.0, 3.0)).grown(0.5);
        assert_eq!(b.lo, Vector3::new(0.5, 1.5, 2.5));
        assert_eq!(b.hi, Vector3::new(1.5, 2.5, 3.5));
        let far = Aabb::of_point(&Vector3::new(4.5, 2.0, 3.0));
        assert_eq!(b.gap_squared(&far), 9.0);
        assert_eq!(b.gap_squared(&b), 0.0);
    }
}
