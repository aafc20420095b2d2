//! Enclosing capsules: the smallest-volume capsule along an axis around a primitive shape or a
//! point cloud, in the shape's own frame (cylinders and capsules along local z).
//!
//! | shape | capsule |
//! | --- | --- |
//! | cylinder ([`fit_cylinder`]) | the smallest-volume capsule along the cylinder's axis that encloses it: radius r ≥ R, segment ±(h − √(r² − R²)), r chosen by a 1-D search (for a long cylinder r is a hair above R and the segment a little shorter than the cylinder, so the caps overhang its ends by less than R) |
//! | box ([`fit_box`]) | the smallest-volume enclosing capsule along one of the box's axes (all three are tried, the longest first): for radius r ≥ ρ = half-diagonal of the other two half-extents, the segment is ±(e − √(r² − ρ²)); r by the same search (for a cube this is smaller than both its circumscribed sphere and the capsule of radius √2·e) |
//! | ellipsoid ([`fit_ellipsoid`]) | along the longest semi-axis a, radius the middle semi-axis b, segment ±(a − b): encloses it, and is the smallest-volume enclosing capsule along that axis |
//! | points ([`fit_points`]) | for each principal axis of the points' covariance (largest first) the smallest-volume capsule along it enclosing every point, its line through the centre of the smallest circle enclosing the points' projections across the axis; the smallest of the three. Enclosing the vertices of a mesh encloses their convex hull, hence the mesh |
//!
//! Every fit is closed-form given the radius; only the radius comes from a deterministic 1-D
//! search (grid then golden section), and whatever radius it returns, the final radius is
//! recomputed as the largest distance of the shape's extreme points (box corners, cylinder
//! rims, points) to the segment, so the capsule always encloses.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::golden_section;
use super::shape::{Capsule, capsule_volume};

/// The smallest-volume capsule along z enclosing the cylinder of `radius` between
/// z = ±`half_length`.
pub fn fit_cylinder(radius: f64, half_length: f64) -> Capsule {
    fit_along(
        &Vector3::zeros(),
        &Vector3::z(),
        &[(-half_length, radius), (half_length, radius)],
    )
}

/// The smallest-volume capsule along one of the axes of the box |x| ≤ `e` that encloses it.
pub fn fit_box(e: &Vector3<f64>) -> Capsule {
    let mut axes = [0, 1, 2];
    axes.sort_by(|&i, &j| e[j].total_cmp(&e[i])); // longest first (stable on ties)
    let along = |k: usize| {
        let rho = (e.norm_squared() - e[k] * e[k]).max(0.0).sqrt();
        fit_along(&Vector3::zeros(), &unit(k), &[(-e[k], rho), (e[k], rho)])
    };
    let mut best = along(axes[0]);
    for &k in &axes[1..] {
        let c = along(k);
        if c.volume() < best.volume() * (1.0 - 1e-12) {
            best = c;
        }
    }
    best
}

/// The capsule along the longest semi-axis of the ellipsoid with semi-axes `r`, of the middle
/// semi-axis' radius.
pub fn fit_ellipsoid(r: &Vector3<f64>) -> Capsule {
    let k = (0..3).fold(0, |m, i| if r[i] > r[m] { i } else { m });
    let middle = (0..3).filter(|&i| i != k).map(|i| r[i]).fold(0.0, f64::max);
    let half = (r[k] - middle).max(0.0);
    Capsule {
        a: -unit(k) * half,
        b: unit(k) * half,
        radius: middle,
    }
}

/// A capsule enclosing every point: along each principal axis of the points' covariance (largest
/// variance first, through the centre of the smallest circle enclosing the points projected
/// across it) the smallest-volume enclosing capsule, and of those the smallest. `None` for no
/// points.
pub fn fit_points(points: &[Vector3<f64>]) -> Option<Capsule> {
    if points.is_empty() {
        return None;
    }
    let n = points.len() as f64;
    let centre = points.iter().sum::<Vector3<f64>>() / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - centre;
        cov += d * d.transpose();
    }
    cov /= n;
    let eigen = SymmetricEigen::new(cov);
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| eigen.eigenvalues[j].total_cmp(&eigen.eigenvalues[i]));
    let mut best: Option<Capsule> = None;
    for k in order {
        let axis = eigen.eigenvectors.column(k).normalize();
        if !axis.iter().all(|x| x.is_finite()) {
            continue;
        }
        // The line through the centre of the smallest circle enclosing the points' projections.
        let (u, v) = plane_basis(&axis);
        let flat: Vec<[f64; 2]> = points
            .iter()
            .map(|p| [(p - centre).dot(&u), (p - centre).dot(&v)])
            .collect();
        let (circle, _) = smallest_circle(&flat);
        let through = centre + u * circle[0] + v * circle[1];
        let td: Vec<(f64, f64)> = points
            .iter()
            .map(|p| {
                let d = p - through;
                let t = d.dot(&axis);
                (t, (d - axis * t).norm())
            })
            .collect();
        let c = fit_along(&through, &axis, &td);
        if best.is_none_or(|b| c.volume() < b.volume() * (1.0 - 1e-12)) {
            best = Some(c);
        }
    }
    Some(
        best.unwrap_or(Capsule {
            a: centre,
            b: centre,
            radius: points
                .iter()
                .map(|p| (p - centre).norm())
                .fold(0.0, f64::max),
        }),
    )
}

/// Two unit vectors completing `axis` (unit) to an orthonormal basis.
fn plane_basis(axis: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = axis.cross(&helper).normalize();
    (u, axis.cross(&u))
}

/// Smallest circle enclosing 2-D points (Welzl's algorithm, iterative, over a fixed
/// pseudo-random order so it is deterministic): (centre, radius).
fn smallest_circle(points: &[[f64; 2]]) -> ([f64; 2], f64) {
    let mut pts = points.to_vec();
    // Fisher–Yates with a fixed LCG: expected linear time, same answer every run.
    let mut state = 0x2545_F491_4F6C_DD1D_u64;
    for i in (1..pts.len()).rev() {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        pts.swap(i, (state >> 33) as usize % (i + 1));
    }
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let inside = |c: ([f64; 2], f64), p: [f64; 2]| dist(c.0, p) <= c.1 * (1.0 + 1e-12) + 1e-15;
    let two = |a: [f64; 2], b: [f64; 2]| {
        let c = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        (c, dist(c, a))
    };
    let three = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        let (bx, by) = (b[0] - a[0], b[1] - a[1]);
        let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
        let d = 2.0 * (bx * cy - by * cx);
        if d.abs() < 1e-300 {
            // Collinear: the circle on the two farthest apart.
            let cands = [two(a, b), two(a, c), two(b, c)];
            return cands
                .into_iter()
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap_or(two(a, b));
        }
        let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
        let ux = (cy * b2 - by * c2) / d;
        let uy = (bx * c2 - cx * b2) / d;
        let centre = [a[0] + ux, a[1] + uy];
        (centre, ux.hypot(uy))
    };
    let Some(&first) = pts.first() else {
        return ([0.0, 0.0], 0.0);
    };
    let mut circle = (first, 0.0);
    for i in 1..pts.len() {
        if inside(circle, pts[i]) {
            continue;
        }
        circle = (pts[i], 0.0);
        for j in 0..i {
            if inside(circle, pts[j]) {
                continue;
            }
            circle = two(pts[i], pts[j]);
            for k in 0..j {
                if !inside(circle, pts[k]) {
                    circle = three(pts[i], pts[j], pts[k]);
                }
            }
        }
    }
    circle
}

fn unit(k: usize) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    v[k] = 1.0;
    v
}

/// The smallest-volume capsule along the line `centre + t·axis` (unit axis) enclosing points given
/// by their axial coordinate t and distance d from the line.
///
/// For a radius r ≥ max d, the shortest enclosing segment is [max(tᵢ − √(r² − dᵢ²)),
/// min(tᵢ + √(r² − dᵢ²))] (a point between them when they cross); the volume of that capsule is
/// minimised over r ∈ [max d, max d + (t_max − t_min)] (at the upper end the segment is a point).
fn fit_along(centre: &Vector3<f64>, axis: &Vector3<f64>, td: &[(f64, f64)]) -> Capsule {
    let d_max = td.iter().map(|&(_, d)| d).fold(0.0, f64::max);
    let t_min = td.iter().map(|&(t, _)| t).fold(f64::INFINITY, f64::min);
    let t_max = td.iter().map(|&(t, _)| t).fold(f64::NEG_INFINITY, f64::max);
    let segment = |r: f64| {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &(t, d) in td {
            let w = (r * r - d * d).max(0.0).sqrt();
            hi = hi.max(t - w);
            lo = lo.min(t + w);
        }
        if hi < lo {
            let m = 0.5 * (lo + hi);
            (m, m)
        } else {
            (lo, hi)
        }
    };
    let volume = |r: f64| {
        let (lo, hi) = segment(r);
        capsule_volume(r, hi - lo)
    };
    let span = t_max - t_min;
    let mut r_best = d_max;
    if span > 0.0 {
        const GRID: usize = 64;
        let r_at = |k: usize| d_max + span * k as f64 / GRID as f64;
        let k_best = (0..=GRID)
            .min_by(|&i, &j| volume(r_at(i)).total_cmp(&volume(r_at(j))))
            .unwrap_or(0);
        r_best = r_at(k_best);
        // Golden section between the grid neighbours.
        let (a, b) = (r_at(k_best.saturating_sub(1)), r_at((k_best + 1).min(GRID)));
        let r_golden = golden_section(&volume, a, b, 100);
        if volume(r_golden) < volume(r_best) {
            r_best = r_golden;
        }
    }
    let (lo, hi) = segment(r_best);
    // Whatever the search returned, the radius is the largest distance to the segment.
    let radius = td
        .iter()
        .map(|&(t, d)| (t - t.clamp(lo, hi)).hypot(d))
        .fold(0.0, f64::max);
    Capsule {
        a: centre + axis * lo,
        b: centre + axis * hi,
        radius,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// SplitMix64 → [0, 1).
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }

        fn sym(&mut self) -> f64 {
            2.0 * self.next() - 1.0
        }

        /// A uniformly random unit vector.
        fn direction(&mut self) -> Vector3<f64> {
            loop {
                let v = Vector3::new(self.sym(), self.sym(), self.sym());
                let n = v.norm();
                if n > 1e-3 && n <= 1.0 {
                    return v / n;
                }
            }
        }
    }

    const TOL: f64 = 1e-12;

    /// Asserts that every point is inside `c` (up to rounding), naming `what` otherwise.
    pub(crate) fn all_inside(c: &Capsule, points: &[Vector3<f64>], what: &str) {
        for p in points {
            let excess = c.axis_distance(p) - c.radius;
            assert!(
                excess <= TOL,
                "{what}: point {p:?} outside by {excess:e} ({c:?})"
            );
        }
    }

    /// The primitives with a fit of their own.
    #[derive(Debug)]
    enum Primitive {
        Cylinder(f64, f64),
        Box(Vector3<f64>),
        Ellipsoid(Vector3<f64>),
    }

    impl Primitive {
        fn fit(&self) -> Capsule {
            match self {
                Primitive::Cylinder(radius, half_length) => fit_cylinder(*radius, *half_length),
                Primitive::Box(e) => fit_box(e),
                Primitive::Ellipsoid(r) => fit_ellipsoid(r),
            }
        }

        /// Points on the surface (most of them) and inside.
        fn sample(&self, rng: &mut Rng, n: usize) -> Vec<Vector3<f64>> {
            (0..n)
                .map(|i| {
                    let s = if i % 4 == 0 { rng.next() } else { 1.0 }; // inside / on the surface
                    match *self {
                        Primitive::Cylinder(radius, half_length) => {
                            let phi = std::f64::consts::TAU * rng.next();
                            let rho = if i % 3 == 0 {
                                radius
                            } else {
                                radius * rng.next().sqrt()
                            };
                            let z = if i % 3 == 0 {
                                half_length * rng.sym()
                            } else {
                                half_length * rng.sym().signum()
                            };
                            Vector3::new(rho * phi.cos(), rho * phi.sin(), z) * s
                        }
                        Primitive::Box(e) => {
                            let mut p = Vector3::new(rng.sym(), rng.sym(), rng.sym());
                            if i % 2 == 1 {
                                let k = i % 3;
                                p[k] = p[k].signum(); // on a face
                            }
                            if i % 7 == 0 {
                                p = p.map(f64::signum); // a corner
                            }
                            p.component_mul(&e) * s
                        }
                        Primitive::Ellipsoid(radii) => rng.direction().component_mul(&radii) * s,
                    }
                })
                .collect()
        }
    }

    #[test]
    fn every_primitive_fit_encloses_its_shape() {
        let mut rng = Rng(7);
        for shape in [
            Primitive::Cylinder(0.04, 0.15),
            Primitive::Cylinder(0.1, 0.01),
            Primitive::Box(Vector3::new(0.02, 0.2, 0.05)),
            Primitive::Box(Vector3::repeat(0.1)),
            Primitive::Box(Vector3::new(0.3, 0.3, 0.01)),
            Primitive::Ellipsoid(Vector3::new(0.05, 0.03, 0.12)),
            Primitive::Ellipsoid(Vector3::repeat(0.05)),
        ] {
            let c = shape.fit();
            all_inside(&c, &shape.sample(&mut rng, 4000), &format!("{shape:?}"));
        }
    }

    #[test]
    fn box_cylinder_and_ellipsoid_capsules_are_tight_along_their_axis() {
        // Cube: smaller than both its circumscribed sphere and the capsule of radius √2 e,
        // length 2e.
        let cube = fit_box(&Vector3::repeat(0.1));
        let sphere = capsule_volume(0.1 * 3f64.sqrt(), 0.0);
        let side = capsule_volume(0.1 * 2f64.sqrt(), 0.2);
        assert!(cube.volume() < sphere.min(side), "{cube:?}");
        // A long box: along its longest axis, radius near the half-diagonal of the cross-section.
        let long = fit_box(&Vector3::new(0.02, 0.2, 0.05));
        let rho = (0.02f64 * 0.02 + 0.05 * 0.05).sqrt();
        assert!((long.b - long.a).normalize().y.abs() > 1.0 - 1e-12);
        assert!(
            long.radius >= rho - TOL && long.radius < rho * 1.1,
            "{long:?}"
        );
        let naive = capsule_volume(rho, 0.4);
        assert!(long.volume() <= naive, "{} vs {naive}", long.volume());
        // A long cylinder: radius within a few % of the cylinder's, caps overhang less than R.
        let cyl = fit_cylinder(0.04, 0.15);
        assert!(cyl.radius >= 0.04 && cyl.radius < 0.044, "{cyl:?}");
        assert!(cyl.length() <= 0.3 && cyl.length() / 2.0 + cyl.radius < 0.15 + 0.04);
        assert!(cyl.volume() <= capsule_volume(0.04, 0.3));
        // Ellipsoid: along the longest semi-axis, radius the middle one.
        let ell = fit_ellipsoid(&Vector3::new(0.05, 0.03, 0.12));
        assert_eq!(ell.radius, 0.05);
        assert!((ell.b - Vector3::new(0.0, 0.0, 0.07)).norm() < 1e-15);
    }

    #[test]
    fn smallest_circle_is_exact_on_known_sets() {
        let (c, r) = smallest_circle(&[[0.0, 0.0], [0.1, 0.0], [0.0, 0.08]]);
        assert!((c[0] - 0.05).abs() < 1e-15 && (c[1] - 0.04).abs() < 1e-15);
        assert!((r - 0.05f64.hypot(0.04)).abs() < 1e-15);
        let square: Vec<[f64; 2]> = (0..100)
            .map(|i| [(i % 10) as f64 / 9.0, (i / 10) as f64 / 9.0])
            .collect();
        let (c, r) = smallest_circle(&square);
        assert!((c[0] - 0.5).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12);
        assert!((r - 0.5 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(smallest_circle(&[[1.0, 2.0]]), ([1.0, 2.0], 0.0));
    }

    #[test]
    fn fitted_capsules_enclose_point_clouds() {
        let mut rng = Rng(11);
        // A rotated, shifted, elongated cloud.
        let rot = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        let points: Vec<Vector3<f64>> = (0..2000)
            .map(|_| {
                rot * Vector3::new(0.3 * rng.sym(), 0.05 * rng.sym(), 0.02 * rng.sym())
                    + Vector3::new(0.1, -0.2, 0.5)
            })
            .collect();
        let c = fit_points(&points).unwrap();
        all_inside(&c, &points, "cloud");
        // Along the cloud's long axis.
        let dir = (c.b - c.a).normalize();
        assert!(dir.dot(&(rot * Vector3::x())).abs() > 0.99, "{c:?}");
        assert!(c.radius < 0.07, "{c:?}");
        // One point: a zero-radius sphere; none: no capsule.
        let one = fit_points(&[Vector3::new(1.0, 2.0, 3.0)]).unwrap();
        assert_eq!((one.radius, one.length()), (0.0, 0.0));
        assert_eq!(fit_points(&[]), None);
    }
}
