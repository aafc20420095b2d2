//! The volume, centre of mass and inertia of a mesh as MuJoCo computes them for a mesh geom's
//! mass (`mjCMesh::Process`, `ComputeVolume`, `ComputeInertia`).
//!
//! The vertices are placed in the mesh frame (`refpos`, `refquat`) and scaled (a scale with a
//! negative product turns the faces over). With c̄ the area-weighted centroid of the faces, each
//! face (area A, unit normal n, centroid f) is the base of a pyramid of volume (f − c̄)·n A/3
//! whose centre is ¾ f + ¼ c̄: their sum is the volume, and their volume-weighted centres the centre
//! of mass c. The inertia about c sums, over the tetrahedra (c, D, E, F), with their volume V,
//! the products Pₐᵦ = V/20 (2 Σ DₐDᵦ + DₐEᵦ + DᵦEₐ + DₐFᵦ + DᵦFₐ + EₐFᵦ + EᵦFₐ) (vertices relative
//! to c), and I = [P_yy + P_zz, …; −P_xy, …]; the volume is then recomputed as the sum of these
//! tetrahedra. MuJoCo's default `inertia="legacy"` counts every pyramid and tetrahedron as
//! positive (right for convex meshes, an overestimate otherwise); `exact` keeps their signs and
//! needs a closed, consistently oriented mesh. `convex` (the convex hull's) and `shell` are not
//! computed here.

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Vector3};

use super::MeshInertia;
use super::mesh::Triangles;

/// MuJoCo's `mjMINVAL`.
const MINVAL: f64 = 1e-15;

/// A mesh's volume (m³), centre of mass and inertia about it at unit density (kg·m² per
/// kg/m³), in the mesh's frame.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct MeshMass {
    pub volume: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

/// Area, unit normal and centroid of the triangle (a, b, c); the area is 0 for a degenerate one.
fn triangle(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
) -> (f64, Vector3<f64>, Vector3<f64>) {
    let centre = (a + b + c) / 3.0;
    let normal = (b - a).cross(&(c - a));
    let len = normal.norm();
    if len < MINVAL {
        return (0.0, normal, centre);
    }
    (0.5 * len, normal / len, centre)
}

/// The mass properties of `mesh` scaled by `scale` in the frame `reference` (MuJoCo's
/// `refpos`/`refquat`). `Err` says why they cannot be computed.
pub(crate) fn mesh_mass(
    mesh: &Triangles,
    reference: &Isometry3<f64>,
    scale: &Vector3<f64>,
    mode: MeshInertia,
) -> Result<MeshMass, String> {
    let legacy = match mode {
        MeshInertia::Legacy => true,
        MeshInertia::Exact => false,
        MeshInertia::Convex => {
            return Err("its inertia=\"convex\" needs the mesh's convex hull, which trajopt does not compute".into());
        }
        MeshInertia::Shell => {
            return Err("its inertia=\"shell\" is not computed by trajopt".into());
        }
    };
    if mesh.vertices.len() < 4 {
        return Err("a mesh needs at least 4 vertices".into());
    }
    let inverse = reference.inverse();
    let v: Vec<Vector3<f64>> = mesh
        .vertices
        .iter()
        .map(|p| (inverse * Point3::from(*p)).coords.component_mul(scale))
        .collect();
    let flip = scale.x * scale.y * scale.z < 0.0;
    let faces: Vec<[usize; 3]> = mesh
        .faces
        .iter()
        .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
        .collect();
    if !legacy {
        check_orientation(&v, &faces)?;
    }
    let corners = |f: &[usize; 3]| (&v[f[0]], &v[f[1]], &v[f[2]]);
    // The area-weighted centroid of the faces.
    let mut area = 0.0;
    let mut centroid = Vector3::zeros();
    for f in &faces {
        let (a, b, c) = corners(f);
        let (s, _, centre) = triangle(a, b, c);
        centroid += s * centre;
        area += s;
    }
    if area < MINVAL {
        return Err("the mesh's surface area is too small".into());
    }
    centroid /= area;
    // Volume and centre of mass, from pyramids on the faces with their apex at the centroid.
    let mut volume = 0.0;
    let mut com = Vector3::zeros();
    for f in &faces {
        let (a, b, c) = corners(f);
        let (s, normal, centre) = triangle(a, b, c);
        let mut pyramid = (centre - centroid).dot(&normal) * s / 3.0;
        if legacy {
            pyramid = pyramid.abs();
        }
        volume += pyramid;
        com += pyramid * (centre * 3.0 / 4.0 + centroid / 4.0);
    }
    if volume >= MINVAL {
        com /= volume;
    } else if volume < 0.0 {
        return Err("the mesh's volume is negative (its triangles are misoriented)".into());
    } else {
        return Err("the mesh's volume is too small".into());
    }
    let (volume, inertia) = tetrahedra(&v, &faces, &com, legacy);
    let eig = SymmetricEigen::new(inertia).eigenvalues;
    if eig.min() <= 0.0 {
        return Err("the mesh's inertia has a non-positive principal moment".into());
    }
    let violated = (0..3).any(|i| {
        let (a, b) = (eig[(i + 1) % 3], eig[(i + 2) % 3]);
        a + b < eig[i] * (1.0 - 1e-6) - 1e-9
    });
    if violated {
        return Err("the mesh's principal moments of inertia violate A + B ≥ C".into());
    }
    Ok(MeshMass {
        volume,
        com,
        inertia,
    })
}

/// The volume and the unit-density inertia about `com` of the tetrahedra (com, D, E, F).
fn tetrahedra(
    v: &[Vector3<f64>],
    faces: &[[usize; 3]],
    com: &Vector3<f64>,
    legacy: bool,
) -> (f64, Matrix3<f64>) {
    const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
    let mut p = [0.0; 6];
    let mut volume = 0.0;
    for f in faces {
        let (d, e, g) = (v[f[0]] - com, v[f[1]] - com, v[f[2]] - com);
        let (s, normal, centre) = triangle(&d, &e, &g);
        let mut tetra = centre.dot(&normal) * s / 3.0;
        if legacy {
            tetra = tetra.abs();
        }
        volume += tetra;
        for (k, &(a, b)) in PAIRS.iter().enumerate() {
            p[k] += tetra / 20.0
                * (2.0 * (d[a] * d[b] + e[a] * e[b] + g[a] * g[b])
                    + d[a] * e[b]
                    + d[b] * e[a]
                    + d[a] * g[b]
                    + d[b] * g[a]
                    + e[a] * g[b]
                    + e[b] * g[a]);
        }
    }
    let inertia = Matrix3::new(
        p[1] + p[2],
        -p[3],
        -p[4],
        -p[3],
        p[0] + p[2],
        -p[5],
        -p[4],
        -p[5],
        p[0] + p[1],
    );
    (volume, inertia)
}

/// `inertia="exact"` needs every edge walked once each way: two faces that run along an edge in
/// the same direction are oriented inconsistently (MuJoCo's check, on merged vertices).
fn check_orientation(v: &[Vector3<f64>], faces: &[[usize; 3]]) -> Result<(), String> {
    let mut index: HashMap<[u64; 3], usize> = HashMap::new();
    let merged: Vec<usize> = v
        .iter()
        .map(|p| {
            let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            let next = index.len();
            *index.entry(key).or_insert(next)
        })
        .collect();
    let mut edges = Vec::with_capacity(3 * faces.len());
    for f in faces {
        let (s, _, _) = triangle(&v[f[0]], &v[f[1]], &v[f[2]]);
        if s > MINVAL.sqrt() {
            let [a, b, c] = f.map(|i| merged[i]);
            edges.extend([(a, b), (b, c), (c, a)]);
        }
    }
    edges.sort_unstable();
    if edges.windows(2).any(|w| w[0] == w[1]) {
        return Err(
            "its faces are inconsistently oriented, which inertia=\"exact\" does not allow".into(),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A box of half sizes `h` at `centre`, as 12 outward triangles.
    fn cuboid(h: Vector3<f64>, centre: Vector3<f64>) -> Triangles {
        let mut vertices = Vec::new();
        for k in 0..8 {
            let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
            vertices.push(centre + Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z));
        }
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let faces = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        Triangles { vertices, faces }
    }

    #[test]
    fn a_box_mesh_has_the_box_volume_centre_and_inertia() {
        let h = Vector3::new(0.1, 0.2, 0.3);
        let c = Vector3::new(0.5, -0.2, 1.0);
        for mode in [MeshInertia::Legacy, MeshInertia::Exact] {
            let m = mesh_mass(
                &cuboid(h, c),
                &Isometry3::identity(),
                &Vector3::repeat(1.0),
                mode,
            )
            .unwrap();
            let volume = 8.0 * h.x * h.y * h.z;
            assert!((m.volume - volume).abs() < 1e-14, "{mode:?}");
            assert!((m.com - c).norm() < 1e-14);
            let expected = Matrix3::from_diagonal(&Vector3::new(
                h.y * h.y + h.z * h.z,
                h.x * h.x + h.z * h.z,
                h.x * h.x + h.y * h.y,
            )) * (volume / 3.0);
            assert!(
                (m.inertia - expected).abs().max() < 1e-14,
                "{mode:?}: {}",
                m.inertia
            );
        }
    }

    #[test]
    fn reference_frame_and_scale_move_and_stretch_the_mesh() {
        let h = Vector3::new(0.1, 0.1, 0.1);
        let reference = Isometry3::translation(0.5, 0.0, 0.0);
        let scale = Vector3::new(2.0, 1.0, -1.0);
        let m = mesh_mass(
            &cuboid(h, Vector3::zeros()),
            &reference,
            &scale,
            MeshInertia::Exact,
        )
        .unwrap();
        // Moved by −refpos, then stretched: a 0.4 × 0.2 × 0.2 box centred at x = −1.
        assert!((m.com - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-14);
        assert!((m.volume - 0.016).abs() < 1e-15);
    }

    #[test]
    fn exact_needs_consistently_oriented_faces() {
        let cube = cuboid(Vector3::repeat(0.5), Vector3::zeros());
        let ok = mesh_mass(
            &cube,
            &Isometry3::identity(),
            &Vector3::repeat(1.0),
            MeshInertia::Exact,
        );
        assert!((ok.unwrap().volume - 1.0).abs() < 1e-14);
        let mut flipped = cube.clone();
        let [a, b, c] = flipped.faces[0];
        flipped.faces[0] = [a, c, b];
        let e = mesh_mass(
            &flipped,
            &Isometry3::identity(),
            &Vector3::repeat(1.0),
            MeshInertia::Exact,
        )
        .unwrap_err();
        assert!(e.contains("inconsistently oriented"), "{e}");
        // Legacy does not ask.
        assert!(
            mesh_mass(
                &flipped,
                &Isometry3::identity(),
                &Vector3::repeat(1.0),
                MeshInertia::Legacy
            )
            .is_ok()
        );
    }

    #[test]
    fn unsupported_modes_and_flat_meshes_say_why() {
        let cube = cuboid(Vector3::repeat(0.5), Vector3::zeros());
        for mode in [MeshInertia::Convex, MeshInertia::Shell] {
            assert!(mesh_mass(&cube, &Isometry3::identity(), &Vector3::repeat(1.0), mode).is_err());
        }
        let flat = mesh_mass(
            &cube,
            &Isometry3::identity(),
            &Vector3::new(1.0, 1.0, 0.0),
            MeshInertia::Legacy,
        );
        assert!(flat.unwrap_err().contains("too small"));
    }
}
