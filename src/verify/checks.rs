//! The individual checks on a rolled-out trajectory, and the geometry they need.
//!
//! Every worst-case here propagates NaN (a NaN anywhere makes the worst value NaN, which then
//! fails its check) instead of silently dropping it as `f64::max` would.

use nalgebra::{Isometry3, Point3, Vector3};

use super::rollout::{JointFlow, Propagation};
use crate::geometry::Shape;
use crate::geometry::{Capsule, Cuboid, Cylinder, HalfSpace, Sphere};
use crate::kinematics::{Chain, se3};
use crate::problem::{Keypoint, Obstacle, Problem};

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
    Segment::new(a, b).distance(p)
}

/// A segment [a, b] set up for many [`point_segment_distance`] queries.
#[derive(Clone, Copy)]
struct Segment {
    a: Vector3<f64>,
    d: Vector3<f64>,
    len2: f64,
}

impl Segment {
    fn new(a: &Vector3<f64>, b: &Vector3<f64>) -> Segment {
        let d = b - a;
        Segment {
            a: *a,
            d,
            len2: d.norm_squared(),
        }
    }

    fn distance(&self, p: &Vector3<f64>) -> f64 {
        let ap = p - self.a;
        if self.len2 == 0.0 || !self.len2.is_finite() {
            return ap.norm();
        }
        let t = (ap.dot(&self.d) / self.len2).clamp(0.0, 1.0);
        (ap - self.d * t).norm()
    }
}

/// The PoE prefix products `prefix[i] = Π_{j<i} exp(ξⱼ qⱼ)` and the end-effector pose of one
/// configuration: the products of [`crate::kinematics::Frames::new`] in its order (so the same
/// numbers), without the twists the checks do not use, in storage reused from one configuration
/// to the next.
pub(crate) struct Poses {
    prefix: Vec<Isometry3<f64>>,
    pub ee: Isometry3<f64>,
}

impl Poses {
    pub fn new(chain: &Chain) -> Poses {
        Poses {
            prefix: Vec::with_capacity(chain.dof() + 1),
            ee: Isometry3::identity(),
        }
    }

    /// Moves to joint values `q`.
    pub fn update(&mut self, chain: &Chain, q: &[f64]) {
        let mut product = Isometry3::identity();
        self.prefix.clear();
        self.prefix.push(product);
        for (xi, &qi) in chain.screw_axes().iter().zip(q) {
            product *= se3::exp(xi, qi);
            self.prefix.push(product);
        }
        self.ee = product * chain.home();
    }

    /// World position of a keypoint.
    pub fn keypoint(&self, chain: &Chain, keypoint: Keypoint) -> Vector3<f64> {
        match keypoint {
            Keypoint::Base => Vector3::zeros(),
            Keypoint::Joint(i) => {
                // The anchor lies on joint i's axis, so joint i itself does not move it: only the
                // joints before it do.
                let anchor = Point3::from(chain.joints()[i].anchor_home);
                (self.prefix[i] * anchor).coords
            }
            Keypoint::Ee => self.ee.translation.vector,
            Keypoint::Link { n_joints, home, .. } => {
                (self.prefix[n_joints] * Point3::from(home)).coords
            }
        }
    }
}

/// One golden-section search: the distance to a target from a point sliding along a capsule's
/// segment. Written apart from the solver's closed forms: the (signed) distance from a point
/// sliding along a segment to a convex set is convex in the slide parameter, so one search
/// serves every shape; the capsule radii and margins are subtracted from its minimum.
#[derive(Clone, Copy)]
pub(crate) struct Search<'a> {
    /// The segment's start and its direction (end − start).
    a: Vector3<f64>,
    ab: Vector3<f64>,
    target: Target<'a>,
}

#[derive(Clone, Copy)]
enum Target<'a> {
    /// An obstacle's shape (signed distance).
    Shape(&'a Shape),
    /// Another capsule's segment.
    Segment(Segment),
}

impl<'a> Search<'a> {
    /// The signed distance from the segment [a, b] to an obstacle's shape.
    pub fn shape([a, b]: &[Vector3<f64>; 2], shape: &'a Shape) -> Search<'a> {
        Search {
            a: *a,
            ab: b - a,
            target: Target::Shape(shape),
        }
    }

    /// The distance between the segments [a0, a1] and [b0, b1].
    pub fn segments([a0, a1]: &[Vector3<f64>; 2], [b0, b1]: &[Vector3<f64>; 2]) -> Search<'a> {
        Search {
            a: *a0,
            ab: a1 - a0,
            target: Target::Segment(Segment::new(b0, b1)),
        }
    }

    fn at(&self, s: f64) -> f64 {
        let x = self.a + self.ab * s;
        match &self.target {
            Target::Shape(shape) => point_shape_distance(&x, shape),
            Target::Segment(segment) => segment.distance(&x),
        }
    }
}

/// Independent searches run by [`minima`] in lockstep: each is a chain of dependent divisions and
/// square roots, so interleaving a few lets the processor overlap them.
pub(crate) const LANES: usize = 4;

/// The minimum of every search: golden section over s ∈ [0, 1], then the ends; for each search
/// exactly the arithmetic of running it alone.
pub(crate) fn minima<const N: usize>(searches: &[Search; N]) -> [f64; N] {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = ([0.0; N], [1.0; N]);
    for _ in 0..60 {
        for (l, search) in searches.iter().enumerate() {
            let (m1, m2) = (
                hi[l] - ratio * (hi[l] - lo[l]),
                lo[l] + ratio * (hi[l] - lo[l]),
            );
            if search.at(m1) <= search.at(m2) {
                hi[l] = m2;
            } else {
                lo[l] = m1;
            }
        }
    }
    std::array::from_fn(|l| {
        let f = |s| searches[l].at(s);
        f(0.5 * (lo[l] + hi[l])).min(f(0.0)).min(f(1.0))
    })
}

/// Signed distance from a point to a shape.
fn point_shape_distance(x: &Vector3<f64>, shape: &Shape) -> f64 {
    match shape {
        Shape::Sphere(Sphere { center, radius }) => (x - center).norm() - radius,
        Shape::Capsule(Capsule { a, b, radius }) => point_segment_distance(x, a, b) - radius,
        Shape::HalfSpace(HalfSpace { point, normal }) => normal.dot(&(x - point)),
        Shape::Box(Cuboid {
            center,
            half_extents,
            rotation,
        }) => {
            let u = rotation.inverse() * (x - center);
            let q = u.abs() - half_extents;
            let outside = q.map(|v| v.max(0.0)).norm();
            outside + q.max().min(0.0)
        }
        Shape::Cylinder(Cylinder { a, b, radius }) => cylinder_distance(x, a, b, *radius),
    }
}

/// Signed distance from `x` to the solid cylinder of `radius` around [a, b], as the distance to
/// its nearest point (axial coordinate clamped to the axis, radial offset to the radius)
/// outside, and minus the depth below the nearest of the side and the two caps inside.
fn cylinder_distance(x: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, radius: f64) -> f64 {
    let length = (b - a).norm();
    let u = (b - a) / length;
    let t = (x - a).dot(&u);
    let radial = x - a - u * t;
    let r = radial.norm();
    if (0.0..=length).contains(&t) && r <= radius {
        return -(radius - r).min(t).min(length - t);
    }
    let scale = if r > radius { radius / r } else { 1.0 };
    (x - (a + u * t.clamp(0.0, length) + radial * scale)).norm()
}

/// A certified lower bound on the distance between the segments [p0, p1] and [q0, q1] (either
/// may be a point); NaN unless every coordinate is finite. The squared distance
/// g(s, t) = |p(s) − q(t)|² is a convex quadratic on [0, 1]², so it lies above its tangent plane
/// at any candidate (s₀, t₀): min g ≥ g₀ + min over the square of ∇g · ((s, t) − (s₀, t₀)). That
/// holds whatever the candidate is, and is tight (the minimum itself, up to rounding) at the
/// closest pair, which the candidate approximates.
pub(crate) fn segment_distance_lower_bound(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    if !all_finite(&[p0, p1, q0, q1]) {
        return f64::NAN;
    }
    let (u, v) = (p1 - p0, q1 - q0);
    let (s, t) = closest_pair_candidate(&(p0 - q0), &u, &v);
    let w = p0 + u * s - (q0 + v * t);
    // The least of a linear function g·(y − x) over y ∈ [0, 1].
    let descent = |g: f64, x: f64| lesser(-g * x, g * (1.0 - x));
    let bound = w.norm_squared() + descent(2.0 * u.dot(&w), s) + descent(-2.0 * v.dot(&w), t);
    if bound < 0.0 { 0.0 } else { bound.sqrt() }
}

fn all_finite(points: &[&Vector3<f64>]) -> bool {
    points.iter().all(|p| p.iter().all(|x| x.is_finite()))
}

/// Parameters (s, t) ∈ [0, 1]² of (nearly) the closest points of p(s) = p0 + s u and
/// q(t) = q0 + t v, `r` = p0 − q0: the unconstrained pair clamped, t re-solved for the clamped s
/// and s for a clamped t. Only a candidate: [`segment_distance_lower_bound`] certifies it.
fn closest_pair_candidate(r: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> (f64, f64) {
    let (uu, vv, uv) = (u.norm_squared(), v.norm_squared(), u.dot(v));
    let (ur, vr) = (u.dot(r), v.dot(r));
    let clamp = |x: f64| if x > 0.0 { x.min(1.0) } else { 0.0 };
    // s minimising |p(s) − q(t)| for a given t; 0 for a point.
    let s_for = |t: f64| {
        if uu > 0.0 {
            clamp((t * uv - ur) / uu)
        } else {
            0.0
        }
    };
    let denom = uu * vv - uv * uv;
    let s = if denom > 0.0 {
        clamp((uv * vr - ur * vv) / denom)
    } else {
        0.0
    };
    if vv > 0.0 {
        let t = (s * uv + vr) / vv;
        if t < 0.0 {
            (s_for(0.0), 0.0)
        } else if t > 1.0 {
            (s_for(1.0), 1.0)
        } else {
            (s, t)
        }
    } else {
        (s_for(0.0), 0.0)
    }
}

/// A certified lower bound (rounding aside) on the minimum of [`Search::shape`] minus `radius`
/// and the obstacle's margin, NaN for non-finite input:
/// exact for a sphere, capsule or half-space; for a box, the clearance from its circumscribed
/// ball, and for a cylinder from the capsule of its axis and radius: each contains the shape and
/// so is nearer everywhere (a signed distance to a convex set is at least the one to any convex
/// superset).
pub(crate) fn clearance_lower_bound(
    [a, b]: &[Vector3<f64>; 2],
    radius: f64,
    obstacle: &Obstacle,
) -> f64 {
    if !all_finite(&[a, b]) {
        return f64::NAN;
    }
    let d = match &obstacle.shape {
        Shape::Sphere(Sphere { center, radius }) => {
            segment_distance_lower_bound(a, b, center, center) - radius
        }
        Shape::Capsule(Capsule {
            a: c0,
            b: c1,
            radius,
        }) => segment_distance_lower_bound(a, b, c0, c1) - radius,
        Shape::HalfSpace(HalfSpace { point, normal }) => {
            // Linear along the segment: the smaller end.
            lesser(normal.dot(&(a - point)), normal.dot(&(b - point)))
        }
        Shape::Box(Cuboid {
            center,
            half_extents,
            ..
        }) => segment_distance_lower_bound(a, b, center, center) - half_extents.norm(),
        // The capsule of the same axis and radius contains the cylinder.
        Shape::Cylinder(Cylinder {
            a: c0,
            b: c1,
            radius,
        }) => segment_distance_lower_bound(a, b, c0, c1) - radius,
    };
    d - radius - obstacle.margin
}

/// A certified lower bound (rounding aside) on the minimum of [`Search::segments`] minus both
/// radii, NaN for non-finite input.
pub(crate) fn gap_lower_bound(
    [a0, a1]: &[Vector3<f64>; 2],
    [b0, b1]: &[Vector3<f64>; 2],
    ra: f64,
    rb: f64,
) -> f64 {
    segment_distance_lower_bound(a0, a1, b0, b1) - ra - rb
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

/// Worst |τ| − tau_max over `times`, τ the dynamics model's torque of the rolled-out motion
/// there (the diagonal model's is linear between nodes, so with the node times among `times` it
/// is exact; the rigid body's is sampled).
pub(crate) fn torque_excess(problem: &Problem, prop: &Propagation, times: &[f64]) -> f64 {
    let nq = problem.nq();
    let dynamics = &problem.dynamics;
    let mut data = dynamics.data();
    let mut state = [Vec::new(), Vec::new(), Vec::new()];
    let mut tau = vec![0.0; nq];
    let mut worst = f64::NEG_INFINITY;
    for &t in times {
        prop.state_into(t, &mut state);
        prop.torque_into(dynamics, &mut data, t, &state, &mut tau);
        for (j, t) in tau.iter().enumerate() {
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

    /// Segment pairs of every kind: general, nearly and exactly parallel, crossing, touching,
    /// collinear, and one or both a point.
    fn segment_pairs() -> Vec<[Vector3<f64>; 4]> {
        let mut s = 777u64;
        let v = |s: &mut u64| Vector3::new(rng(s), rng(s), rng(s));
        let mut pairs = Vec::new();
        for case in 0..600 {
            let (p0, p1) = (v(&mut s), v(&mut s));
            let (q0, q1) = match case % 6 {
                0 => (v(&mut s), v(&mut s)),
                1 => {
                    let q0 = v(&mut s) * 0.3;
                    (q0, q0 + (p1 - p0) * (0.5 + rng(&mut s)) + v(&mut s) * 1e-9)
                }
                2 => {
                    let q0 = p0 + (p1 - p0) * rng(&mut s);
                    (q0, q0 + (p1 - p0) * rng(&mut s))
                }
                3 => {
                    let mid = p0 + (p1 - p0) * (0.5 + 0.5 * rng(&mut s));
                    let d = v(&mut s);
                    (mid - d, mid + d)
                }
                4 => {
                    let q = v(&mut s);
                    (q, q)
                }
                _ => (p1, v(&mut s)),
            };
            pairs.push([p0, p1, q0, q1]);
        }
        pairs.push([
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::x(),
            Vector3::x(),
        ]);
        pairs
    }

    #[test]
    fn the_segment_distance_bound_is_below_and_close_to_the_sampled_distance() {
        let n = 20_000;
        for (case, [p0, p1, q0, q1]) in segment_pairs().iter().enumerate() {
            let bound = segment_distance_lower_bound(p0, p1, q0, q1);
            // Exact distance to [q0, q1] from points of [p0, p1] at spacing |p1 − p0| / n: never
            // below the true minimum, and above it by at most that spacing.
            let sampled = (0..=n)
                .map(|i| point_segment_distance(&(p0 + (p1 - p0) * (i as f64 / n as f64)), q0, q1))
                .fold(f64::INFINITY, f64::min);
            let spacing = (p1 - p0).norm() / n as f64;
            assert!(bound <= sampled + 1e-12, "case {case}: {bound} > {sampled}");
            assert!(
                sampled - bound <= spacing + 1e-9,
                "case {case}: {bound} vs {sampled}"
            );
        }
    }

    #[test]
    fn bounds_are_nan_for_non_finite_segments() {
        let (o, x) = (Vector3::zeros(), Vector3::x());
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let p = Vector3::new(bad, 0.0, 0.0);
            assert!(segment_distance_lower_bound(&p, &x, &o, &x).is_nan());
            assert!(segment_distance_lower_bound(&o, &x, &o, &p).is_nan());
            let half = Obstacle {
                name: "table".into(),
                shape: Shape::HalfSpace(HalfSpace {
                    point: o,
                    normal: Vector3::z(),
                }),
                margin: 0.0,
            };
            assert!(clearance_lower_bound(&[p, x], 0.1, &half).is_nan());
            assert!(gap_lower_bound(&[o, x], &[p, x], 0.1, 0.1).is_nan());
        }
    }

    fn obstacles() -> Vec<Obstacle> {
        let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 0.9);
        [
            Shape::Sphere(Sphere {
                center: Vector3::new(0.2, -0.1, 0.3),
                radius: 0.2,
            }),
            Shape::Capsule(Capsule {
                a: Vector3::new(-0.5, 0.2, 0.1),
                b: Vector3::new(0.4, 0.3, -0.2),
                radius: 0.1,
            }),
            Shape::Box(Cuboid {
                center: Vector3::new(0.1, 0.2, -0.3),
                half_extents: Vector3::new(0.3, 0.1, 0.2),
                rotation,
            }),
            Shape::HalfSpace(HalfSpace {
                point: Vector3::new(0.0, 0.0, -0.4),
                normal: Vector3::new(0.2, 0.3, 0.9).normalize(),
            }),
            Shape::Cylinder(Cylinder {
                a: Vector3::new(-0.2, 0.1, -0.3),
                b: Vector3::new(0.1, 0.0, 0.4),
                radius: 0.15,
            }),
        ]
        .into_iter()
        .map(|shape| Obstacle {
            name: "o".into(),
            shape,
            margin: 0.01,
        })
        .collect()
    }

    #[test]
    fn clearance_bounds_are_below_the_search_and_exact_for_round_shapes() {
        for obstacle in obstacles() {
            for [a, b, _, _] in segment_pairs() {
                let segment = [a, b];
                let search = minima(&[Search::shape(&segment, &obstacle.shape)])[0];
                let value = search - 0.05 - obstacle.margin;
                let bound = clearance_lower_bound(&segment, 0.05, &obstacle);
                assert!(bound <= value + 1e-12, "{obstacle:?}: {bound} > {value}");
                if !matches!(obstacle.shape, Shape::Box(_) | Shape::Cylinder(_)) {
                    assert!(value - bound < 1e-9, "{obstacle:?}: {bound} vs {value}");
                }
            }
        }
    }

    /// The verifier's cylinder distance and the solver's (`geometry/shape/cylinder.rs`), two
    /// formulations, agree at points around, inside and on the axis of a tilted cylinder.
    #[test]
    fn the_cylinder_distance_agrees_with_the_solvers() {
        let (a, b) = (Vector3::new(-0.2, 0.1, -0.3), Vector3::new(0.1, 0.0, 0.4));
        let solver = Cylinder { a, b, radius: 0.15 };
        let mut state = 7u64;
        for i in 0..500 {
            let x = if i % 10 == 0 {
                a + (b - a) * (i as f64 / 500.0)
            } else {
                Vector3::from_fn(|_, _| rng(&mut state) * 0.6)
            };
            let d = cylinder_distance(&x, &a, &b, 0.15);
            assert!(
                (d - solver.point_distance(&x).0).abs() < 1e-12,
                "{x:?}: {d}"
            );
        }
    }

    #[test]
    fn the_gap_bound_is_below_the_search() {
        for [p0, p1, q0, q1] in segment_pairs() {
            let search = minima(&[Search::segments(&[p0, p1], &[q0, q1])])[0];
            let bound = gap_lower_bound(&[p0, p1], &[q0, q1], 0.05, 0.02);
            assert!(bound <= search - 0.05 - 0.02 + 1e-12, "{bound} vs {search}");
        }
    }

    #[test]
    fn searches_in_lockstep_give_the_numbers_of_searches_alone() {
        let pairs = segment_pairs();
        let obstacles = obstacles();
        let mut searches: Vec<Search> = pairs
            .iter()
            .map(|[p0, p1, q0, q1]| Search::segments(&[*p0, *p1], &[*q0, *q1]))
            .collect();
        for (i, [p0, p1, ..]) in pairs.iter().enumerate() {
            searches.push(Search::shape(
                &[*p0, *p1],
                &obstacles[i % obstacles.len()].shape,
            ));
        }
        for chunk in searches.chunks_exact(LANES) {
            let together = minima::<LANES>(chunk.try_into().unwrap());
            for (search, m) in chunk.iter().zip(together) {
                assert_eq!(minima(&[*search])[0].to_bits(), m.to_bits());
            }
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
