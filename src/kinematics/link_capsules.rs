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
//! | cylinder | the smallest-volume capsule along its axis ([`fit_cylinder`]) |
//! | box | the smallest-volume capsule along one of its axes ([`fit_box`]) |
//! | ellipsoid | along the longest semi-axis, of the middle semi-axis' radius ([`fit_ellipsoid`]) |
//! | mesh | read from its file ([`mesh::read_vertices`]; the loader resolved the path) and scaled; the smallest capsule enclosing every vertex ([`fit_points`]) |
//! | plane | skipped (not a link part) |

use nalgebra::{Isometry3, Vector3};

use super::chain::Chain;
use super::fk::Frames;
use crate::geometry::{
    Capsule, fit_box, fit_cylinder, fit_ellipsoid, fit_points, segment_distance,
};
use crate::model::{Geom, GeomShape, ModelError, RobotModel, mesh};

/// What to do instead when a collision geom cannot be turned into a capsule.
pub const CAPSULE_HINT: &str = "give capsule radii in the problem file ([[capsules]]) instead";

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
                match geom_capsule(geom) {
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
fn geom_capsule(geom: &Geom) -> Result<Option<Capsule>, String> {
    let GeomShape::Mesh { file, scale } = &geom.shape else {
        return Ok(primitive_capsule(&geom.shape));
    };
    let Some(path) = file else {
        return Err(
            "collision mesh without a file (inline vertices are not read), so no capsule can be fitted"
                .into(),
        );
    };
    if mesh::is_ros_package(path) {
        return Err(format!(
            "collision mesh file {} is a ROS package path, which trajopt cannot resolve, so no capsule can be fitted",
            path.display()
        ));
    }
    let vertices = mesh::read_vertices(path).map_err(|why| {
        format!(
            "collision mesh file {} cannot be used ({why}), so no capsule can be fitted",
            path.display()
        )
    })?;
    let scaled: Vec<Vector3<f64>> = vertices.iter().map(|v| v.component_mul(scale)).collect();
    fit_points(&scaled)
        .map(Some)
        .ok_or_else(|| format!("collision mesh file {} has no vertices", path.display()))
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
        } => Some(fit_cylinder(radius, half_length)),
        GeomShape::Box { half_extents } => Some(fit_box(&half_extents)),
        GeomShape::Ellipsoid { radii } => Some(fit_ellipsoid(&radii)),
        GeomShape::Plane | GeomShape::Mesh { .. } => None,
    }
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
pub(crate) mod tests {
    use super::*;
    use crate::geometry::capsule_fit::tests::all_inside;
    use nalgebra::Point3;
    use std::path::Path;

    /// A model of `tests/models/capsules` and its chain (to the site `tcp` on `mesh_arm.xml`).
    pub(crate) fn test_model(name: &str) -> (RobotModel, Chain) {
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

    fn capsule(c: &LinkCapsuleGeom) -> Capsule {
        Capsule {
            a: c.a,
            b: c.b,
            radius: c.radius,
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
        // The other primitives are the fits of their kind.
        let e = Vector3::new(0.02, 0.2, 0.05);
        let boxed = primitive_capsule(&GeomShape::Box { half_extents: e });
        assert_eq!(boxed, Some(fit_box(&e)));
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
        // Meshes: every vertex (placed by the geom pose, scaled) is inside.
        let cube = mesh_vertices("cube.stl");
        assert_eq!(cube.len(), 36);
        let c = capsule(by_name("base_cube"));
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
        let w = capsule(by_name("link3_wedge"));
        let scaled: Vec<Vector3<f64>> = wedge
            .iter()
            .map(|v| v.component_mul(&Vector3::new(1.0, 2.0, 1.0)))
            .collect();
        all_inside(&w, &scaled, "wedge");
        assert!(
            scaled.iter().any(|v| v.y > 0.079),
            "the mesh scale is applied"
        );
        let obj = capsule(by_name("link2_obj"));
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
        let scaled: Vec<Vector3<f64>> = mesh_vertices("link.obj")
            .iter()
            .map(|v| v.component_mul(&Vector3::new(2.0, 2.0, 1.0)))
            .collect();
        all_inside(&capsule(&caps[0]), &scaled, "urdf mesh");
        std::fs::write(&path, urdf("package://arm/meshes/link.obj")).unwrap();
        let model = crate::model::load(&path).unwrap();
        let err = link_capsules(&model, &chain).unwrap_err().to_string();
        assert!(
            err.contains("package://arm/meshes/link.obj") && err.contains(CAPSULE_HINT),
            "{err}"
        );
    }
}
