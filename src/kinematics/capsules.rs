//! Collision capsules fixed to the links of a chain, taken from the model's collision geoms.
//!
//! Every collision geom of a chain body — or of a body welded to one (no joints, parent on the
//! chain, not itself on the chain: a flange, a hand), folded into the link it is welded to with
//! its pose — becomes one capsule that **encloses** it, expressed in the link frame:
//!
//! | shape | capsule |
//! | --- | --- |
//! | capsule | itself (exact) |
//! | sphere | a zero-length capsule (exact) |
//! | cylinder | the smallest-volume capsule along the cylinder's axis that encloses it: radius r ≥ R, segment ±(h − √(r² − R²)), r chosen by a 1-D search (for a long cylinder r is a hair above R and the segment a little shorter than the cylinder, so the caps overhang its ends by less than R) |
//! | box | the smallest-volume enclosing capsule along one of the box's axes (all three are tried, the longest first): for radius r ≥ ρ = half-diagonal of the other two half-extents, the segment is ±(e − √(r² − ρ²)); r by the same search (for a cube this is smaller than both its circumscribed sphere and the capsule of radius √2·e) |
//! | ellipsoid | along the longest semi-axis a, radius the middle semi-axis b, segment ±(a − b): encloses it, and is the smallest-volume enclosing capsule along that axis |
//! | mesh | read from its file (STL ascii/binary, OBJ) and scaled; for each principal axis of the vertices' covariance (largest first) the smallest-volume capsule along it enclosing every vertex, its line through the centre of the smallest circle enclosing the vertices' projections across the axis; the smallest of the three. Enclosing the vertices encloses their convex hull, hence the mesh |
//! | plane | skipped (not a link part) |
//!
//! Every fit is closed-form given the radius; only the radius of the box, cylinder and mesh fits
//! comes from a deterministic 1-D search (grid then golden section), and whatever radius it
//! returns, the final radius is recomputed as the largest distance of the shape's extreme points
//! (box corners, cylinder rims, mesh vertices) to the segment, so the capsule always encloses.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Vector3};

use super::chain::Chain;
use super::fk::Frames;
use super::geometry::segment_distance;
use crate::model::{Geom, GeomShape, ModelError, ModelFormat, RobotModel, mesh};

/// What to do instead when a collision geom cannot be turned into a capsule.
pub const CAPSULE_HINT: &str = "give capsule radii in the problem file ([[capsules]]) instead";

/// A capsule: the points within `radius` of the segment `a`–`b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub radius: f64,
}

impl Capsule {
    /// Distance from `p` to the segment.
    pub fn axis_distance(&self, p: &Vector3<f64>) -> f64 {
        segment_distance(p, p, &self.a, &self.b)
    }

    /// Whether `p` is inside, allowing `tol` of rounding.
    pub fn contains(&self, p: &Vector3<f64>, tol: f64) -> bool {
        self.axis_distance(p) <= self.radius + tol
    }

    /// Segment length.
    pub fn length(&self) -> f64 {
        (self.b - self.a).norm()
    }

    /// Volume π r² L + 4/3 π r³.
    pub fn volume(&self) -> f64 {
        capsule_volume(self.radius, self.length())
    }

    /// The same capsule in another frame: `pose` maps this capsule's frame into it.
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Capsule {
        Capsule {
            a: (pose * Point3::from(self.a)).coords,
            b: (pose * Point3::from(self.b)).coords,
            radius: self.radius,
        }
    }
}

/// A collision capsule fixed to a chain link.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkCapsuleGeom {
    /// Index into [`Chain::links`].
    pub link: usize,
    /// The geom's name, or `<body>_geom<k>` (k-th geom of its body) when it has none.
    pub name: String,
    /// Segment ends in the link frame.
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub radius: f64,
}

impl LinkCapsuleGeom {
    /// Segment length.
    pub fn length(&self) -> f64 {
        (self.b - self.a).norm()
    }

    /// The capsule in world coordinates for the configuration `frames` was evaluated at.
    pub fn world(&self, chain: &Chain, frames: &Frames) -> Capsule {
        Capsule {
            a: self.a,
            b: self.b,
            radius: self.radius,
        }
        .transformed(&frames.link_pose(chain, self.link))
    }
}

/// The enclosing capsules of every collision geom on the chain (see the module docs); the first
/// geom that cannot be used (an unreadable mesh) is an error naming it, its body and its file.
pub fn link_capsules(
    model: &RobotModel,
    chain: &Chain,
) -> Result<Vec<LinkCapsuleGeom>, ModelError> {
    let (capsules, errors) = link_capsules_lenient(model, chain);
    match errors.into_iter().next() {
        Some(err) => Err(err),
        None => Ok(capsules),
    }
}

/// Like [`link_capsules`], but goes on past unusable geoms: the capsules of the geoms that can be
/// used, and one error per geom that cannot.
pub fn link_capsules_lenient(
    model: &RobotModel,
    chain: &Chain,
) -> (Vec<LinkCapsuleGeom>, Vec<ModelError>) {
    let on_chain: Vec<usize> = chain.links().iter().map(|l| l.body).collect();
    let mut capsules = Vec::new();
    let mut errors = Vec::new();
    for (link, l) in chain.links().iter().enumerate() {
        // The link's own body, then the bodies welded to it (depth first, file order).
        let mut stack = vec![(l.body, Isometry3::identity())];
        while let Some((b, link_from_body)) = stack.pop() {
            let body = &model.bodies[b];
            for (k, geom) in body.geoms.iter().enumerate().filter(|(_, g)| g.collision) {
                let name = geom
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("{}_geom{k}", body.name));
                match geom_capsule(model, geom) {
                    Ok(None) => {}
                    Ok(Some(c)) => {
                        let c = c.transformed(&(link_from_body * geom.frame));
                        capsules.push(LinkCapsuleGeom {
                            link,
                            name,
                            a: c.a,
                            b: c.b,
                            radius: c.radius,
                        });
                    }
                    Err(why) => errors.push(
                        ModelError::new(&model.source, why)
                            .in_element(format!("geom '{name}' of body '{}'", body.name))
                            .with_hint(CAPSULE_HINT),
                    ),
                }
            }
            let welded: Vec<usize> = (0..model.bodies.len())
                .filter(|&c| {
                    model.bodies[c].parent == Some(b)
                        && model.bodies[c].joints.is_empty()
                        && !on_chain.contains(&c)
                })
                .collect();
            for &c in welded.iter().rev() {
                stack.push((c, link_from_body * model.bodies[c].parent_from_body));
            }
        }
    }
    (capsules, errors)
}

/// The enclosing capsule of one geom in the geom's own frame; `None` for a plane; `Err` (the
/// message) for a mesh that cannot be read.
fn geom_capsule(model: &RobotModel, geom: &Geom) -> Result<Option<Capsule>, String> {
    if let GeomShape::Mesh { file, scale } = &geom.shape {
        let Some(file) = file else {
            return Err(
                "collision mesh without a file (inline vertices are not read), so no capsule can be fitted"
                    .into(),
            );
        };
        let path = resolve_mesh_path(model, file)?;
        let vertices = mesh::read_vertices(&path).map_err(|why| {
            format!(
                "collision mesh file {} cannot be used ({why}), so no capsule can be fitted",
                path.display()
            )
        })?;
        let scaled: Vec<Vector3<f64>> = vertices.iter().map(|v| v.component_mul(scale)).collect();
        return Ok(Some(fit_points(&scaled)));
    }
    Ok(primitive_capsule(&geom.shape))
}

/// Where a mesh file is: MJCF paths are already resolved by the loader; URDF paths are relative
/// to the URDF file (`file://` stripped); `package://` cannot be resolved without ROS.
fn resolve_mesh_path(model: &RobotModel, file: &Path) -> Result<PathBuf, String> {
    let text = file.to_string_lossy();
    if text.starts_with("package://") {
        return Err(format!(
            "collision mesh file {text} is a ROS package path, which trajopt cannot resolve, so no capsule can be fitted"
        ));
    }
    let file = match text.strip_prefix("file://") {
        Some(rest) => PathBuf::from(rest),
        None => file.to_path_buf(),
    };
    if model.format == ModelFormat::Urdf && file.is_relative() {
        let dir = model.source.parent().unwrap_or(Path::new(""));
        return Ok(dir.join(file));
    }
    Ok(file)
}

/// The enclosing capsule of an analytic shape in its own frame (see the module docs); `None` for
/// planes and meshes.
pub fn primitive_capsule(shape: &GeomShape) -> Option<Capsule> {
    let z = Vector3::z();
    match *shape {
        GeomShape::Sphere { radius } => Some(Capsule {
            a: Vector3::zeros(),
            b: Vector3::zeros(),
            radius,
        }),
        GeomShape::Capsule {
            radius,
            half_length,
        } => Some(Capsule {
            a: -z * half_length,
            b: z * half_length,
            radius,
        }),
        GeomShape::Cylinder {
            radius,
            half_length,
        } => Some(fit_along(
            &Vector3::zeros(),
            &z,
            &[(-half_length, radius), (half_length, radius)],
        )),
        GeomShape::Box { half_extents: e } => {
            let mut axes = [0, 1, 2];
            axes.sort_by(|&i, &j| e[j].total_cmp(&e[i])); // longest first (stable on ties)
            let mut best: Option<Capsule> = None;
            for k in axes {
                let rho = (e.norm_squared() - e[k] * e[k]).max(0.0).sqrt();
                let c = fit_along(&Vector3::zeros(), &unit(k), &[(-e[k], rho), (e[k], rho)]);
                if best.is_none_or(|b| c.volume() < b.volume() * (1.0 - 1e-12)) {
                    best = Some(c);
                }
            }
            best
        }
        GeomShape::Ellipsoid { radii: r } => {
            let k = (0..3).fold(0, |m, i| if r[i] > r[m] { i } else { m });
            let middle = (0..3).filter(|&i| i != k).map(|i| r[i]).fold(0.0, f64::max);
            let half = (r[k] - middle).max(0.0);
            Some(Capsule {
                a: -unit(k) * half,
                b: unit(k) * half,
                radius: middle,
            })
        }
        GeomShape::Plane | GeomShape::Mesh { .. } => None,
    }
}

/// A capsule enclosing every point: along each principal axis of the points' covariance (largest
/// variance first, through the centre of the smallest circle enclosing the points projected
/// across it) the smallest-volume enclosing capsule, and of those the smallest. Panics on an empty slice.
pub fn fit_points(points: &[Vector3<f64>]) -> Capsule {
    assert!(!points.is_empty(), "fit_points needs at least one point");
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
    best.unwrap_or(Capsule {
        a: centre,
        b: centre,
        radius: points
            .iter()
            .map(|p| (p - centre).norm())
            .fold(0.0, f64::max),
    })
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

fn capsule_volume(radius: f64, length: f64) -> f64 {
    std::f64::consts::PI * radius * radius * (length + 4.0 / 3.0 * radius)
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
        let r_golden = super::geometry::golden_section(&volume, a, b, 100);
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

/// Index groups of chain links that move together (no joint between them), root first: the group
/// of link i is the rank of its joint count among the chain's distinct joint counts.
fn rigid_group(chain: &Chain, link: usize) -> usize {
    let n = chain.links()[link].n_joints;
    let mut counts: Vec<usize> = chain.links().iter().map(|l| l.n_joints).collect();
    counts.dedup();
    counts.iter().position(|&c| c == n).unwrap_or(0)
}

/// Whether two chain links are adjacent: the same link, parent and child, or joined without a
/// joint (welded links count as one, so a link is adjacent to everything welded to its parent
/// and its child).
pub fn links_adjacent(chain: &Chain, i: usize, j: usize) -> bool {
    rigid_group(chain, i).abs_diff(rigid_group(chain, j)) <= 1
}

/// Pairs (i, j), i < j, of indices into `capsules` on non-adjacent links ([`links_adjacent`]):
/// the pairs whose distance self-collision checks care about.
pub fn self_collision_pairs(chain: &Chain, capsules: &[LinkCapsuleGeom]) -> Vec<(usize, usize)> {
    let mut pairs = Vec::new();
    for i in 0..capsules.len() {
        for j in i + 1..capsules.len() {
            if !links_adjacent(chain, capsules[i].link, capsules[j].link) {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

/// Signed gap between two capsules at the configuration of `frames`: segment distance minus the
/// radii (≤ 0 when they touch or overlap).
pub fn capsule_gap(
    chain: &Chain,
    frames: &Frames,
    a: &LinkCapsuleGeom,
    b: &LinkCapsuleGeom,
) -> f64 {
    let (ca, cb) = (a.world(chain, frames), b.world(chain, frames));
    segment_distance(&ca.a, &ca.b, &cb.a, &cb.b) - ca.radius - cb.radius
}

#[cfg(test)]
mod tests {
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

    fn all_inside(c: &Capsule, points: &[Vector3<f64>], what: &str) {
        for p in points {
            let excess = c.axis_distance(p) - c.radius;
            assert!(
                excess <= TOL,
                "{what}: point {p:?} outside by {excess:e} ({c:?})"
            );
        }
    }

    /// Points on the surface (most of them) and inside of each shape.
    fn sample(shape: &GeomShape, rng: &mut Rng, n: usize) -> Vec<Vector3<f64>> {
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let s = if i % 4 == 0 { rng.next() } else { 1.0 }; // inside / on the surface
            let p = match *shape {
                GeomShape::Sphere { radius } => rng.direction() * radius * s,
                GeomShape::Capsule {
                    radius,
                    half_length,
                } => Vector3::z() * half_length * rng.sym() + rng.direction() * radius * s,
                GeomShape::Cylinder {
                    radius,
                    half_length,
                } => {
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
                GeomShape::Box { half_extents: e } => {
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
                GeomShape::Ellipsoid { radii } => rng.direction().component_mul(&radii) * s,
                _ => unreachable!(),
            };
            out.push(p);
        }
        out
    }

    fn shapes() -> Vec<GeomShape> {
        vec![
            GeomShape::Sphere { radius: 0.07 },
            GeomShape::Capsule {
                radius: 0.05,
                half_length: 0.2,
            },
            GeomShape::Cylinder {
                radius: 0.04,
                half_length: 0.15,
            },
            GeomShape::Cylinder {
                radius: 0.1,
                half_length: 0.01,
            },
            GeomShape::Box {
                half_extents: Vector3::new(0.02, 0.2, 0.05),
            },
            GeomShape::Box {
                half_extents: Vector3::repeat(0.1),
            },
            GeomShape::Box {
                half_extents: Vector3::new(0.3, 0.3, 0.01),
            },
            GeomShape::Ellipsoid {
                radii: Vector3::new(0.05, 0.03, 0.12),
            },
            GeomShape::Ellipsoid {
                radii: Vector3::repeat(0.05),
            },
        ]
    }

    #[test]
    fn every_primitive_capsule_encloses_its_shape() {
        let mut rng = Rng(7);
        for shape in shapes() {
            let c = primitive_capsule(&shape).expect("a primitive");
            all_inside(&c, &sample(&shape, &mut rng, 4000), &format!("{shape:?}"));
        }
    }

    #[test]
    fn capsules_and_spheres_are_exact() {
        let c = primitive_capsule(&GeomShape::Capsule {
            radius: 0.05,
            half_length: 0.2,
        })
        .unwrap();
        assert_eq!(c.radius, 0.05);
        assert_eq!(c.a, Vector3::new(0.0, 0.0, -0.2));
        assert_eq!(c.b, Vector3::new(0.0, 0.0, 0.2));
        let s = primitive_capsule(&GeomShape::Sphere { radius: 0.07 }).unwrap();
        assert_eq!((s.radius, s.length()), (0.07, 0.0));
        assert_eq!(primitive_capsule(&GeomShape::Plane), None);
    }

    #[test]
    fn box_cylinder_and_ellipsoid_capsules_are_tight_along_their_axis() {
        // Cube: smaller than both its circumscribed sphere and the capsule of radius √2 e,
        // length 2e.
        let cube = primitive_capsule(&GeomShape::Box {
            half_extents: Vector3::repeat(0.1),
        })
        .unwrap();
        let sphere = capsule_volume(0.1 * 3f64.sqrt(), 0.0);
        let side = capsule_volume(0.1 * 2f64.sqrt(), 0.2);
        assert!(cube.volume() < sphere.min(side), "{cube:?}");
        // A long box: along its longest axis, radius near the half-diagonal of the cross-section.
        let long = primitive_capsule(&GeomShape::Box {
            half_extents: Vector3::new(0.02, 0.2, 0.05),
        })
        .unwrap();
        let rho = (0.02f64 * 0.02 + 0.05 * 0.05).sqrt();
        assert!((long.b - long.a).normalize().y.abs() > 1.0 - 1e-12);
        assert!(
            long.radius >= rho - TOL && long.radius < rho * 1.1,
            "{long:?}"
        );
        let naive = capsule_volume(rho, 0.4);
        assert!(long.volume() <= naive, "{} vs {naive}", long.volume());
        // A long cylinder: radius within a few % of the cylinder's, caps overhang less than R.
        let cyl = primitive_capsule(&GeomShape::Cylinder {
            radius: 0.04,
            half_length: 0.15,
        })
        .unwrap();
        assert!(cyl.radius >= 0.04 && cyl.radius < 0.044, "{cyl:?}");
        assert!(cyl.length() <= 0.3 && cyl.length() / 2.0 + cyl.radius < 0.15 + 0.04);
        assert!(cyl.volume() <= capsule_volume(0.04, 0.3));
        // Ellipsoid: along the longest semi-axis, radius the middle one.
        let ell = primitive_capsule(&GeomShape::Ellipsoid {
            radii: Vector3::new(0.05, 0.03, 0.12),
        })
        .unwrap();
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
        let c = fit_points(&points);
        all_inside(&c, &points, "cloud");
        // Along the cloud's long axis.
        let dir = (c.b - c.a).normalize();
        assert!(dir.dot(&(rot * Vector3::x())).abs() > 0.99, "{c:?}");
        assert!(c.radius < 0.07, "{c:?}");
        // One point: a zero-radius sphere.
        let one = fit_points(&[Vector3::new(1.0, 2.0, 3.0)]);
        assert_eq!((one.radius, one.length()), (0.0, 0.0));
    }

    fn test_model(name: &str) -> (RobotModel, Chain) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/models/capsules")
            .join(name);
        let model = crate::model::load(&path).expect("test model loads");
        let ee = (name == "mesh_arm.xml").then_some("tcp");
        let chain = Chain::from_model(&model, ee).expect("chain");
        (model, chain)
    }

    fn mesh_vertices(file: &str) -> Vec<Vector3<f64>> {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/meshes");
        mesh::read_vertices(&dir.join(file)).expect("fixture mesh")
    }

    #[test]
    fn capsules_of_a_model_cover_every_collision_geom_and_its_welded_bodies() {
        let (model, chain) = test_model("mesh_arm.xml");
        let caps = link_capsules(&model, &chain).expect("every mesh is readable");
        let names: Vec<(&str, &str)> = caps
            .iter()
            .map(|c| (chain.links()[c.link].name.as_str(), c.name.as_str()))
            .collect();
        assert_eq!(
            names,
            [
                ("base", "base_cube"),
                ("link1", "link1_cyl"),
                ("link2", "link2_obj"),
                ("link2", "link2_ellipsoid"),
                ("link3", "link3_capsule"),
                ("link3", "link3_wedge"),
                ("link3", "hand_box"),
                ("link3", "hand_sphere"),
            ]
        );
        let by_name = |n: &str| caps.iter().find(|c| c.name == n).unwrap();
        let cap = |c: &LinkCapsuleGeom| Capsule {
            a: c.a,
            b: c.b,
            radius: c.radius,
        };
        // Meshes: every vertex (placed by the geom pose, scaled) is inside.
        let cube = mesh_vertices("cube.stl");
        assert_eq!(cube.len(), 36);
        let c = cap(by_name("base_cube"));
        all_inside(
            &c,
            &cube
                .iter()
                .map(|v| v + Vector3::z() * 0.05)
                .collect::<Vec<_>>(),
            "cube",
        );
        let wedge = mesh_vertices("wedge_binary.stl");
        assert_eq!(wedge.len(), 24);
        let w = cap(by_name("link3_wedge"));
        let scaled: Vec<Vector3<f64>> = wedge
            .iter()
            .map(|v| v.component_mul(&Vector3::new(1.0, 2.0, 1.0)))
            .collect();
        all_inside(&w, &scaled, "wedge");
        assert!(
            scaled.iter().any(|v| v.y > 0.079),
            "the mesh scale is applied"
        );
        let obj = cap(by_name("link2_obj"));
        all_inside(&obj, &mesh_vertices("link.obj"), "obj");
        assert!((obj.b - obj.a).normalize().z.abs() > 1.0 - 1e-9, "{obj:?}");
        assert!(
            obj.radius < (0.02f64.powi(2) + 0.03f64.powi(2)).sqrt() * 1.1,
            "{obj:?}"
        );
        // Exact shapes, placed in the link frame.
        let lc = by_name("link3_capsule");
        assert!(
            (lc.a - Vector3::zeros()).norm() < 1e-15 && (lc.b - Vector3::z() * 0.2).norm() < 1e-15
        );
        assert_eq!(lc.radius, 0.03);
        // The welded hand: turned by +90° about y, 0.25 up link3's z. Its sphere at hand x = 0.03
        // lands at link3 (0, 0, 0.25 − 0.03).
        let hs = by_name("hand_sphere");
        assert!(
            (hs.a - Vector3::new(0.0, 0.0, 0.22)).norm() < 1e-12,
            "{hs:?}"
        );
        assert_eq!((hs.radius, hs.length()), (0.015, 0.0));
        // Every world capsule follows its link at any q.
        let q = [0.3, -0.8, 1.2];
        let frames = Frames::new(&chain, &q);
        let world = hs.world(&chain, &frames);
        let expected = frames.link_pose(&chain, hs.link) * Point3::new(0.0, 0.0, 0.22);
        assert!((world.a - expected.coords).norm() < 1e-12);
    }

    #[test]
    fn pairs_skip_adjacent_and_welded_links() {
        let (model, chain) = test_model("mesh_arm.xml");
        let caps = link_capsules(&model, &chain).unwrap();
        let pairs = self_collision_pairs(&chain, &caps);
        let names: Vec<(&str, &str)> = pairs
            .iter()
            .map(|&(i, j)| (caps[i].name.as_str(), caps[j].name.as_str()))
            .collect();
        // base–link2 and base/link1–link3 only: link1 is adjacent to base and link2, etc.
        assert!(names.contains(&("base_cube", "link2_obj")));
        assert!(names.contains(&("link1_cyl", "hand_box")));
        assert!(
            !names.iter().any(|(a, b)| a.starts_with("link2")
                && (b.starts_with("link3") || b.starts_with("hand")))
        );
        assert!(!names.contains(&("base_cube", "link1_cyl")));
        assert_eq!(names.len(), 2 + 4 + 4);
        // At the folded keyframe the tool comes back towards the base: gaps shrink.
        let straight = Frames::new(&chain, &[0.0; 3]);
        let folded = Frames::new(&chain, &[0.0, 1.5, 2.5]);
        let (i, j) = pairs[names
            .iter()
            .position(|n| *n == ("base_cube", "hand_box"))
            .unwrap()];
        assert!(
            capsule_gap(&chain, &folded, &caps[i], &caps[j])
                < capsule_gap(&chain, &straight, &caps[i], &caps[j])
        );
    }

    #[test]
    fn a_missing_mesh_is_an_error_naming_the_geom_the_body_and_the_file() {
        let (model, chain) = test_model("missing_mesh.xml");
        let err = link_capsules(&model, &chain).unwrap_err().to_string();
        for part in [
            "geom 'link1_mesh' of body 'link1'",
            "absent_link.stl",
            CAPSULE_HINT,
        ] {
            assert!(err.contains(part), "{part:?} not in: {err}");
        }
        let (caps, errors) = link_capsules_lenient(&model, &chain);
        assert_eq!(errors.len(), 1);
        assert_eq!(caps.len(), 2, "the other geoms still give capsules");
    }

    #[test]
    fn urdf_mesh_paths_are_relative_to_the_urdf_and_package_paths_are_named() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("meshes")).unwrap();
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/meshes/link.obj");
        std::fs::copy(&src, dir.path().join("meshes/link.obj")).unwrap();
        let urdf = |mesh: &str| {
            format!(
                r#"<robot name="r"><link name="base"/><link name="arm"><collision><geometry><mesh filename="{mesh}" scale="2 2 1"/></geometry></collision></link>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
            )
        };
        let path = dir.path().join("r.urdf");
        std::fs::write(&path, urdf("meshes/link.obj")).unwrap();
        let model = crate::model::load(&path).unwrap();
        let chain = Chain::from_model(&model, None).unwrap();
        let caps = link_capsules(&model, &chain).unwrap();
        assert_eq!(caps.len(), 1);
        let c = Capsule {
            a: caps[0].a,
            b: caps[0].b,
            radius: caps[0].radius,
        };
        let scaled: Vec<Vector3<f64>> = mesh_vertices("link.obj")
            .iter()
            .map(|v| v.component_mul(&Vector3::new(2.0, 2.0, 1.0)))
            .collect();
        all_inside(&c, &scaled, "urdf mesh");
        std::fs::write(&path, urdf("package://arm/meshes/link.obj")).unwrap();
        let model = crate::model::load(&path).unwrap();
        let err = link_capsules(&model, &chain).unwrap_err().to_string();
        assert!(
            err.contains("package://arm/meshes/link.obj") && err.contains(CAPSULE_HINT),
            "{err}"
        );
    }
}
