//! The scene entities: `/world` (obstacles, waypoints, the EE path, the floor) and `/robot`
//! (the capsules at every sample, the link meshes once).

use foxglove::messages::{
    CubePrimitive, LinePrimitive, ModelPrimitive, Point3, SceneEntity, SceneUpdate, TextPrimitive,
    Vector3, line_primitive,
};
use nalgebra::UnitQuaternion;

use super::convert::{at, capsule, color, entity, pose, sphere, vector, z_onto};
use crate::geometry::{Capsule, Cuboid, HalfSpace, Shape, Sphere};
use crate::kinematics::Frames;
use crate::output::html::MAX_FILE_BYTES;
use crate::output::{Meshes, Report};
use crate::problem::Obstacle;
use std::path::Path;

/// Side of the square slab that shows a half-space (m) and its thickness.
const HALF_SPACE_SIZE: f64 = 2.0;
const SLAB_THICKNESS: f64 = 0.01;

/// An obstacle in `world`: sphere, capsule (cylinder + spheres), box (cube), or half-space (a
/// thin square slab whose free-side face lies on the boundary plane).
fn obstacle_entity(o: &Obstacle, ns: u64) -> SceneEntity {
    let red = color(0.9, 0.2, 0.2, 0.5);
    let base = entity(ns, format!("obstacle:{}", o.name));
    match &o.shape {
        Shape::Sphere(Sphere { center, radius }) => SceneEntity {
            spheres: vec![sphere(center, 2.0 * radius, red)],
            ..base
        },
        Shape::Capsule(Capsule { a, b, radius }) => {
            let (cylinder, spheres) = capsule(a, b, *radius, red);
            SceneEntity {
                cylinders: vec![cylinder],
                spheres: spheres.to_vec(),
                ..base
            }
        }
        Shape::Box(Cuboid {
            center,
            half_extents,
            rotation,
        }) => SceneEntity {
            cubes: vec![CubePrimitive {
                pose: Some(pose(
                    center,
                    &UnitQuaternion::from_rotation_matrix(rotation),
                )),
                size: Some(vector(&(2.0 * half_extents))),
                color: Some(red),
            }],
            ..base
        },
        Shape::HalfSpace(HalfSpace { point, normal }) => SceneEntity {
            cubes: vec![CubePrimitive {
                pose: Some(pose(
                    &(point - normal * (SLAB_THICKNESS / 2.0)),
                    &z_onto(normal),
                )),
                size: Some(Vector3 {
                    x: HALF_SPACE_SIZE,
                    y: HALF_SPACE_SIZE,
                    z: SLAB_THICKNESS,
                }),
                color: Some(color(0.9, 0.2, 0.2, 0.3)),
            }],
            ..base
        },
    }
}

const CAPSULE_COLOR: (f64, f64, f64, f64) = (0.55, 0.6, 0.7, 0.8);

/// `/robot` at one sample: every capsule as a cylinder and two spheres in `world`.
pub(super) fn robot_scene(report: &Report, frames: &Frames, ns: u64) -> SceneUpdate {
    let (r, g, b, a) = CAPSULE_COLOR;
    let entities = report
        .problem
        .capsules
        .iter()
        .map(|c| {
            let p0 = c.from.position(frames);
            let p1 = c.to.position(frames);
            let (cylinder, spheres) = capsule(&p0, &p1, c.radius, color(r, g, b, a));
            SceneEntity {
                cylinders: vec![cylinder],
                spheres: spheres.to_vec(),
                ..entity(ns, format!("capsule:{}", c.name))
            }
        })
        .collect();
    SceneUpdate {
        deletions: vec![],
        entities,
    }
}

/// `/world` once: obstacles, waypoints, EE path, floor.
pub(super) fn world_scene(report: &Report, ns: u64) -> SceneUpdate {
    let problem = report.problem;
    let mut entities = Vec::new();
    entities.extend(problem.obstacles.iter().map(|o| obstacle_entity(o, ns)));
    for (k, w) in problem.waypoints.iter().enumerate() {
        let mut label = w.position;
        label.z += w.tolerance + 0.03;
        entities.push(SceneEntity {
            spheres: vec![
                sphere(&w.position, 0.015, color(0.1, 0.6, 0.2, 1.0)),
                sphere(&w.position, 2.0 * w.tolerance, color(0.1, 0.8, 0.3, 0.25)),
            ],
            texts: vec![TextPrimitive {
                pose: Some(at(&label)),
                billboard: true,
                font_size: 14.0,
                scale_invariant: true,
                color: Some(color(1.0, 1.0, 1.0, 1.0)),
                text: format!("{k}: {}", w.name),
            }],
            ..entity(ns, format!("waypoint:{k}:{}", w.name))
        });
    }
    entities.push(SceneEntity {
        lines: vec![LinePrimitive {
            r#type: line_primitive::Type::LineStrip as i32,
            pose: Some(at(&nalgebra::Vector3::zeros())),
            thickness: 2.0,
            scale_invariant: true,
            points: report
                .dense
                .ee
                .iter()
                .map(|p| {
                    let v = p.translation.vector;
                    Point3 {
                        x: v.x,
                        y: v.y,
                        z: v.z,
                    }
                })
                .collect(),
            color: Some(color(1.0, 0.7, 0.1, 1.0)),
            colors: vec![],
            indices: vec![],
        }],
        ..entity(ns, "ee_path".into())
    });
    if let Some(z) = problem.floor {
        entities.push(SceneEntity {
            cubes: vec![CubePrimitive {
                pose: Some(at(&nalgebra::Vector3::new(
                    0.0,
                    0.0,
                    z - SLAB_THICKNESS / 2.0,
                ))),
                size: Some(Vector3 {
                    x: HALF_SPACE_SIZE,
                    y: HALF_SPACE_SIZE,
                    z: SLAB_THICKNESS,
                }),
                color: Some(color(0.5, 0.5, 0.5, 0.3)),
            }],
            ..entity(ns, "floor".into())
        });
    }
    SceneUpdate {
        deletions: vec![],
        entities,
    }
}

/// A mesh file's bytes for [`ModelPrimitive::data`], or `None` (then linked by URL) when it
/// cannot be read or is larger than [`MAX_FILE_BYTES`].
fn mesh_bytes(file: &Path) -> Option<Vec<u8>> {
    let size = std::fs::metadata(file).ok()?.len();
    if size > MAX_FILE_BYTES {
        return None;
    }
    std::fs::read(file).ok()
}

/// `/robot` once at t0: the link meshes, frame-locked to their links, embedded or linked as
/// `meshes` says (a file that cannot be read is linked).
pub(super) fn mesh_scene(report: &Report, ns: u64, meshes: Meshes) -> SceneUpdate {
    let entities = report
        .meshes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let media_type = match m
                .file
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase)
                .as_deref()
            {
                Some("stl") => "model/stl",
                Some("obj") => "model/obj",
                Some("dae") => "model/vnd.collada+xml",
                Some("glb") => "model/gltf-binary",
                _ => "",
            };
            let data = match meshes {
                Meshes::Embed => mesh_bytes(&m.file),
                _ => None,
            };
            let url = if data.is_some() {
                String::new()
            } else {
                format!("file://{}", m.file.display())
            };
            SceneEntity {
                frame_id: m.link.clone(),
                id: format!("mesh:{i}"),
                frame_locked: true,
                models: vec![ModelPrimitive {
                    pose: Some(pose(&m.pose.translation.vector, &m.pose.rotation)),
                    scale: Some(vector(&m.scale)),
                    color: None,
                    override_color: false,
                    url,
                    media_type: media_type.into(),
                    data: data.unwrap_or_default().into(),
                }],
                ..entity(ns, String::new())
            }
        })
        .collect();
    SceneUpdate {
        deletions: vec![],
        entities,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::Run;

    #[test]
    fn robot_capsules_are_cylinders_between_their_keypoints_with_end_spheres() {
        let run = Run::passing(0);
        let report = run.report();
        let (problem, dense) = (&run.problem, &run.dense);
        let chain = &problem.chain;
        let i = dense.time.len() / 2;
        let frames = Frames::new(chain, &dense.q[i]);
        let scene = robot_scene(&report, &frames, 7);
        assert_eq!(scene.entities.len(), problem.capsules.len());
        let v = |p: &Vector3| nalgebra::Vector3::new(p.x, p.y, p.z);
        for (e, c) in scene.entities.iter().zip(&problem.capsules) {
            assert_eq!(e.id, format!("capsule:{}", c.name));
            let p0 = c.from.position(&frames);
            let p1 = c.to.position(&frames);
            let cyl = &e.cylinders[0];
            let pose = cyl.pose.unwrap();
            let o = pose.orientation.unwrap();
            let rot =
                UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(o.w, o.x, o.y, o.z));
            let size = cyl.size.unwrap();
            let half = rot * nalgebra::Vector3::z() * (size.z / 2.0);
            let mid = v(&pose.position.unwrap());
            assert!((mid - half - p0).norm() < 1e-12 && (mid + half - p1).norm() < 1e-12);
            assert_eq!((size.x, size.y), (2.0 * c.radius, 2.0 * c.radius));
            let ends: Vec<_> = e
                .spheres
                .iter()
                .map(|s| v(&s.pose.unwrap().position.unwrap()))
                .collect();
            assert!((ends[0] - p0).norm() < 1e-12 && (ends[1] - p1).norm() < 1e-12);
        }
        // The EE keypoint is where /tf puts the ee frame.
        let ee = crate::problem::Keypoint::Ee.position(&frames);
        assert!((ee - dense.ee[i].translation.vector).norm() < 1e-12);
    }
}
