//! The individual checks on a rolled-out trajectory, and the geometry they need.
//!
//! Every worst-case here propagates NaN (a NaN anywhere makes the worst value NaN, which then
//! fails its check) instead of silently dropping it as `f64::max` would.

use nalgebra::{Point3, Vector3};

use super::rollout::{JointFlow, Propagation};
use crate::kinematics::{Chain, Frames};
use crate::problem::{Keypoint, LinkCapsule, Obstacle, Problem, Shape};

/// The larger of two values; NaN if either is NaN.
pub fn worse(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The smaller of two values; NaN if either is NaN.
pub fn lesser(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

/// Exact Euclidean distance from point `p` to the segment [a, b]; a zero-length segment is the
/// point a.
pub fn point_segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let ap = p - a;
    if len2 == 0.0 || !len2.is_finite() {
        return ap.norm();
    }
    let t = (ap.dot(&d) / len2).clamp(0.0, 1.0);
    (ap - d * t).norm()
}

/// World position of a keypoint in the configuration `frames` describes.
pub fn keypoint_position(chain: &Chain, frames: &Frames, keypoint: Keypoint) -> Vector3<f64> {
    match keypoint {
        Keypoint::Base => Vector3::zeros(),
        Keypoint::Joint(i) => {
            // The anchor lies on joint i's axis, so joint i itself does not move it: only the
            // joints before it do.
            let anchor = Point3::from(chain.joints()[i].anchor_home);
            (frames.prefix[i] * anchor).coords
        }
        Keypoint::Ee => frames.ee.translation.vector,
        Keypoint::Link { n_joints, home, .. } => {
            (frames.prefix[n_joints] * Point3::from(home)).coords
        }
    }
}

/// Smallest clearance of any capsule from an obstacle: signed distance from the capsule's
/// segment to the shape, minus the capsule radius and the obstacle's margin (negative:
/// penetration). Written apart from the solver's closed forms: the signed distance from a point
/// sliding along the segment to a convex shape is convex in the slide parameter, so one
/// golden-section search over it serves every shape.
pub fn obstacle_clearance(
    chain: &Chain,
    frames: &Frames,
    capsules: &[LinkCapsule],
    obstacle: &Obstacle,
) -> f64 {
    capsules.iter().fold(f64::INFINITY, |worst, c| {
        let a = keypoint_position(chain, frames, c.from);
        let b = keypoint_position(chain, frames, c.to);
        let d = convex_minimum(&|s| point_shape_distance(&(a + (b - a) * s), &obstacle.shape));
        lesser(worst, d - c.radius - obstacle.margin)
    })
}

/// Signed distance from a point to a shape.
fn point_shape_distance(x: &Vector3<f64>, shape: &Shape) -> f64 {
    match shape {
        Shape::Sphere { center, radius } => (x - center).norm() - radius,
        Shape::Capsule { a, b, radius } => point_segment_distance(x, a, b) - radius,
        Shape::HalfSpace { point, normal } => normal.dot(&(x - point)),
        Shape::Box {
            center,
            half_extents,
            rotation,
        } => {
            let u = rotation.inverse() * (x - center);
            let q = u.abs() - half_extents;
            let outside = q.map(|v| v.max(0.0)).norm();
            outside + q.max().min(0.0)
        }
    }
}

/// The minimum over s ∈ [0, 1] of a convex function (golden section, then the ends).
fn convex_minimum(f: &dyn Fn(f64) -> f64) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let (m1, m2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if f(m1) <= f(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    f(0.5 * (lo + hi)).min(f(0.0)).min(f(1.0))
}

/// Smallest gap between two capsules (segment distance minus both radii), by the same search.
pub fn capsule_gap(chain: &Chain, frames: &Frames, a: &LinkCapsule, b: &LinkCapsule) -> f64 {
    let (a0, a1) = (
        keypoint_position(chain, frames, a.from),
        keypoint_position(chain, frames, a.to),
    );
    let (b0, b1) = (
        keypoint_position(chain, frames, b.from),
        keypoint_position(chain, frames, b.to),
    );
    convex_minimum(&|s| point_segment_distance(&(a0 + (a1 - a0) * s), &b0, &b1))
        - a.radius
        - b.radius
}

/// Real roots of `c0 + c1 s + c2 s²` strictly inside (0, h).
fn quadratic_roots_in(c0: f64, c1: f64, c2: f64, h: f64) -> Vec<f64> {
    let mut roots = Vec::new();
    if c2 == 0.0 {
        if c1 != 0.0 {
            roots.push(-c0 / c1);
        }
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc >= 0.0 {
            // Numerically stable pair.
            let sq = disc.sqrt();
            let sign = if c1 >= 0.0 { 1.0 } else { -1.0 };
            let qq = -0.5 * (c1 + sign * sq);
            if qq != 0.0 {
                roots.push(qq / c2);
                roots.push(c0 / qq);
            } else {
                roots.push(0.0);
            }
        }
    }
    roots.retain(|&s| s > 0.0 && s < h);
    roots
}

/// Extreme values (min, max) of the joint value over an interval, exactly: the cubic q(s) at the
/// interval ends and where q̇(s) = 0 inside it.
pub(crate) fn q_range(f: &JointFlow) -> (f64, f64) {
    let mut lo = lesser(f.q_at(0.0), f.q_at(f.h));
    let mut hi = worse(f.q_at(0.0), f.q_at(f.h));
    for s in quadratic_roots_in(f.qd, f.a, f.b / 2.0, f.h) {
        let v = f.q_at(s);
        lo = lesser(lo, v);
        hi = worse(hi, v);
    }
    (lo, hi)
}

/// Largest |q̇| over an interval, exactly: the quadratic q̇(s) at the ends and at its vertex.
pub(crate) fn max_abs_qd(f: &JointFlow) -> f64 {
    let mut m = worse(f.qd_at(0.0).abs(), f.qd_at(f.h).abs());
    if f.b != 0.0 {
        let s = -f.a / f.b;
        if s > 0.0 && s < f.h {
            m = worse(m, f.qd_at(s).abs());
        }
    }
    m
}

/// Worst excess of the joint values over [q_min, q_max] on the whole trajectory (exact per
/// interval); negative = the smallest margin.
pub(crate) fn joint_limit_excess(problem: &Problem, prop: &Propagation) -> f64 {
    let lim = &problem.limits;
    let mut worst = f64::NEG_INFINITY;
    for j in 0..problem.nq() {
        let mut visit = |lo: f64, hi: f64| {
            worst = worse(worst, lim.q_min[j] - lo);
            worst = worse(worst, hi - lim.q_max[j]);
        };
        if prop.intervals() == 0 {
            let q = prop.node_q[0][j];
            visit(q, q);
        }
        for k in 0..prop.intervals() {
            let (lo, hi) = q_range(&prop.flow(k, j));
            visit(lo, hi);
        }
    }
    worst
}

/// Worst |q̇| − qd_max on the whole trajectory (exact per interval).
pub(crate) fn velocity_excess(problem: &Problem, prop: &Propagation) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for j in 0..problem.nq() {
        let qd_max = problem.limits.qd_max[j];
        if prop.intervals() == 0 {
            worst = worse(worst, prop.node_qd[0][j].abs() - qd_max);
        }
        for k in 0..prop.intervals() {
            worst = worse(worst, max_abs_qd(&prop.flow(k, j)) - qd_max);
        }
    }
    worst
}

/// Worst |τ| − tau_max: the torque is linear between nodes, so the node torques are its extremes.
pub(crate) fn torque_excess(problem: &Problem, tau: &[Vec<f64>]) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for row in tau {
        for (j, t) in row.iter().enumerate().take(problem.nq()) {
            worst = worse(worst, t.abs() - problem.limits.tau_max[j]);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers in [−1, 1).
    fn rng(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn brute_force(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, n: usize) -> f64 {
        (0..=n)
            .map(|i| (p - (a + (b - a) * (i as f64 / n as f64))).norm())
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn point_segment_distance_matches_dense_sampling() {
        let mut s = 12345u64;
        let n = 20_000;
        for case in 0..300 {
            let v = |s: &mut u64| Vector3::new(rng(s), rng(s), rng(s));
            let a = v(&mut s);
            // Some short, some long segments, some points near the segment's line.
            let b = if case % 5 == 0 {
                a + v(&mut s) * 1e-3
            } else {
                v(&mut s)
            };
            let p = if case % 3 == 0 {
                a + (b - a) * (1.5 * rng(&mut s)) + v(&mut s) * 0.01
            } else {
                v(&mut s) * 2.0
            };
            let exact = point_segment_distance(&p, &a, &b);
            let sampled = brute_force(&p, &a, &b, n);
            // The exact distance is never above a sampled one, and within the sample spacing.
            let spacing = (b - a).norm() / n as f64;
            assert!(exact <= sampled + 1e-15, "case {case}: {exact} > {sampled}");
            assert!(
                sampled - exact <= spacing + 1e-15,
                "case {case}: {exact} vs {sampled}"
            );
        }
    }

    #[test]
    fn zero_length_segment_is_a_point() {
        let a = Vector3::new(0.1, 0.2, 0.3);
        let p = Vector3::new(1.1, 0.2, 0.3);
        assert_eq!(point_segment_distance(&p, &a, &a), 1.0);
        assert_eq!(point_segment_distance(&a, &a, &a), 0.0);
    }

    #[test]
    fn distance_to_segment_interior_and_ends() {
        let a = Vector3::zeros();
        let b = Vector3::new(2.0, 0.0, 0.0);
        let d = |p: Vector3<f64>| point_segment_distance(&p, &a, &b);
        assert!((d(Vector3::new(1.0, 3.0, 4.0)) - 5.0).abs() < 1e-15);
        assert!((d(Vector3::new(-3.0, 4.0, 0.0)) - 5.0).abs() < 1e-15);
        assert!((d(Vector3::new(5.0, 0.0, 4.0)) - 5.0).abs() < 1e-15);
    }

    #[test]
    fn exact_extremes_of_a_cubic_interval() {
        // q̇ = 1 − 2s·… : a = −2, b = 0, q̇0 = 1 ⇒ q̇ = 1 − 2s, q = s − s², max 1/4 at s = 1/2.
        let f = JointFlow::new(0.0, 1.0, -2.0, -2.0, 1.0, 1.0);
        let (lo, hi) = q_range(&f);
        assert!((hi - 0.25).abs() < 1e-15);
        assert!(lo.abs() < 1e-15);
        assert!((max_abs_qd(&f) - 1.0).abs() < 1e-15);
        // Vertex of q̇ inside: τ from −2 to 2 on h = 2, I = 1: q̇ = −2s + s²/2, vertex at s = 2,
        // which is the end; use h = 3 ⇒ b = 4/3, vertex at 1.5: q̇ = −3 + 1.5 = −1.5.
        let f = JointFlow::new(0.0, 0.0, -2.0, 2.0, 1.0, 3.0);
        assert!((max_abs_qd(&f) - 1.5).abs() < 1e-14);
        // Compare q_range with dense sampling on a few flows.
        let mut s = 99u64;
        for _ in 0..200 {
            let f = JointFlow::new(
                rng(&mut s),
                rng(&mut s) * 3.0,
                rng(&mut s) * 5.0,
                rng(&mut s) * 5.0,
                0.5 + rng(&mut s).abs(),
                0.1 + rng(&mut s).abs(),
            );
            let (lo, hi) = q_range(&f);
            let n = 10_000;
            let samples: Vec<f64> = (0..=n).map(|i| f.q_at(f.h * i as f64 / n as f64)).collect();
            let smax = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let smin = samples.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(hi >= smax - 1e-12 && hi - smax < 1e-6, "{hi} vs {smax}");
            assert!(lo <= smin + 1e-12 && smin - lo < 1e-6, "{lo} vs {smin}");
            let vmax = (0..=n)
                .map(|i| f.qd_at(f.h * i as f64 / n as f64).abs())
                .fold(0.0, f64::max);
            let m = max_abs_qd(&f);
            assert!(m >= vmax - 1e-12 && m - vmax < 1e-6, "{m} vs {vmax}");
        }
    }

    #[test]
    fn worst_case_helpers_propagate_nan() {
        assert!(worse(1.0, f64::NAN).is_nan());
        assert!(worse(f64::NAN, 1.0).is_nan());
        assert!(lesser(f64::NAN, 1.0).is_nan());
        assert_eq!(worse(1.0, 2.0), 2.0);
        assert_eq!(lesser(1.0, 2.0), 1.0);
    }
}
