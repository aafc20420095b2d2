//! `trajectory.mcap`: the run as an MCAP recording for Foxglove (and Rerun), written with the
//! Foxglove SDK in protobuf with Foxglove's well-known schemas.
//!
//! # Time
//!
//! Log times (and the `timestamp` fields) are deterministic: [`BASE_TIME_NS`]
//! (2026-01-01T00:00:00Z) plus the trajectory time for the trajectory channels, and
//! [`BASE_TIME_NS`] + k · [`ITERATION_SPACING_NS`] (1 ms) for SCP iteration k. Messages are
//! written in log-time order across all channels (ties: the order of the list below), so two
//! runs on the same problem give byte-identical files.
//!
//! # Channels
//!
//! | topic | schema | when | contents |
//! |---|---|---|---|
//! | `/world` | `foxglove.SceneUpdate` | once, t0 | obstacles (alpha 0.5: spheres; capsules as a cylinder and two spheres; boxes as cubes; half-spaces as a 2 m square slab on the boundary plane), waypoint markers with their tolerance spheres and labels, the EE path as a line strip, the floor as a thin cube — all in frame `world` |
//! | `/log` | `foxglove.Log` | t0 | the final status (info when converged and verified, warning otherwise), then one error per failed check |
//! | `/tf` | `foxglove.FrameTransforms` | every dense sample | `world` → every chain link (named as in the model) and `world` → `ee` |
//! | `/robot` | `foxglove.SceneUpdate` | every dense sample | per problem capsule one entity `capsule:<name>` (a cylinder and two end spheres) in frame `world`, not frame-locked; and once at t0, when the model's mesh files exist, one frame-locked `mesh:<i>` model primitive per link mesh (`file://` URL) |
//! | `/joint_states` | `foxglove.JointStates` | every dense sample | per joint: name, position, velocity, acceleration (τ / inertia), effort (τ) |
//! | `/scp/iterations` | `scpiteration.ScpIteration` | per SCP iteration | the iterations.csv fields but the wall-clock `ms_*` timings (not reproducible) |
//!
//! Capsules are published in `world` at every sample rather than frame-locked to a link: a
//! capsule's two keypoints can be moved by different joints (e.g. `joint1` → `joint3`), so no
//! single link frame carries both. Plot e.g. `/joint_states.joints[0].position` or
//! `/scp/iterations.cost` (against `.iteration` in an XY plot) in Foxglove's Plot panel.
//!
//! File metadata record `trajopt`: `trajopt_version`, `problem`, `problem_file`,
//! `problem_file_fnv1a64` (16 hex digits of [`super::fnv1a64`] of the file's bytes), `overrides`
//! (the `--set` overrides, space-separated),
//! `robot_model`, `status`, `final_time`, `scp_settings` (the settings' `Debug` form) and one
//! `scp.<field>` entry per setting.

use std::collections::BTreeMap;
use std::io::{self, Cursor};
use std::sync::Arc;

use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, JointState,
    JointStates, LinePrimitive, Log, ModelPrimitive, Point3, Pose, Quaternion, SceneEntity,
    SceneUpdate, SpherePrimitive, TextPrimitive, Timestamp, Vector3, line_primitive, log,
};
use foxglove::{Context, Encode, FoxgloveError, McapWriteOptions, PartialMetadata, RawChannel};
use nalgebra::{Isometry3, UnitQuaternion};

use super::Report;
use crate::geometry::{Capsule, Cuboid, HalfSpace, Shape, Sphere};
use crate::kinematics::{Chain, Frames};
use crate::model::{GeomShape, RobotModel};
use crate::problem::Obstacle;
use crate::scp::IterationRecord;

/// Log time of trajectory time 0: 2026-01-01T00:00:00Z in nanoseconds since the Unix epoch.
pub const BASE_TIME_NS: u64 = 1_767_225_600 * 1_000_000_000;
/// Log-time spacing of the SCP iterations on `/scp/iterations` (1 ms).
pub const ITERATION_SPACING_NS: u64 = 1_000_000;
/// The world frame every transform and world entity refers to.
pub const WORLD_FRAME: &str = "world";
/// The frame of the end-effector on `/tf`.
pub const EE_FRAME: &str = "ee";

/// One SCP iteration on `/scp/iterations`: the iterations.csv fields except the wall-clock
/// timings (`ms_*`), which differ from run to run and would make the file non-reproducible.
#[derive(Clone, Debug, PartialEq, foxglove::Encode)]
pub struct ScpIteration {
    pub iteration: u64,
    pub cost: f64,
    pub trust_step: f64,
    pub virtual_control: f64,
    pub buffer: f64,
    pub predicted_reduction: f64,
    pub actual_reduction: f64,
    pub accepted: bool,
    pub step_scale: f64,
    pub trust_weight: f64,
    pub clarabel_status: String,
    pub clarabel_iterations: u32,
}

impl From<&IterationRecord> for ScpIteration {
    fn from(r: &IterationRecord) -> Self {
        ScpIteration {
            iteration: r.iteration as u64,
            cost: r.cost,
            trust_step: r.trust_step,
            virtual_control: r.virtual_control,
            buffer: r.buffer,
            predicted_reduction: r.predicted_reduction,
            actual_reduction: r.actual_reduction,
            accepted: r.accepted,
            step_scale: r.step_scale,
            trust_weight: r.trust_weight,
            clarabel_status: r.clarabel_status.clone(),
            clarabel_iterations: r.clarabel_iterations,
        }
    }
}

/// A message for one channel; the variant order is the tie-break order at equal log times.
enum Message {
    World(SceneUpdate),
    Log(Log),
    Tf(FrameTransforms),
    Robot(SceneUpdate),
    Joints(JointStates),
    Iteration(ScpIteration),
}

impl Message {
    fn rank(&self) -> u8 {
        match self {
            Message::World(_) => 0,
            Message::Log(_) => 1,
            Message::Tf(_) => 2,
            Message::Robot(_) => 3,
            Message::Joints(_) => 4,
            Message::Iteration(_) => 5,
        }
    }
}

fn io_error(e: FoxgloveError) -> io::Error {
    io::Error::other(format!("cannot write the MCAP recording: {e}"))
}

/// Log time of trajectory time `t` (s): [`BASE_TIME_NS`] + t in whole nanoseconds.
pub fn log_time(t: f64) -> u64 {
    let ns = (t * 1e9).round();
    BASE_TIME_NS
        + if ns.is_finite() && ns > 0.0 {
            ns as u64
        } else {
            0
        }
}

fn timestamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn vector(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

fn pose(p: &nalgebra::Vector3<f64>, q: &UnitQuaternion<f64>) -> Pose {
    Pose {
        position: Some(vector(p)),
        orientation: Some(quaternion(q)),
    }
}

fn at(p: &nalgebra::Vector3<f64>) -> Pose {
    pose(p, &UnitQuaternion::identity())
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

fn sphere(center: &nalgebra::Vector3<f64>, diameter: f64, c: Color) -> SpherePrimitive {
    SpherePrimitive {
        pose: Some(at(center)),
        size: Some(Vector3 {
            x: diameter,
            y: diameter,
            z: diameter,
        }),
        color: Some(c),
    }
}

/// The rotation taking local z onto `d` (identity for a zero `d`).
fn z_onto(d: &nalgebra::Vector3<f64>) -> UnitQuaternion<f64> {
    if d.norm() == 0.0 {
        return UnitQuaternion::identity();
    }
    UnitQuaternion::rotation_between(&nalgebra::Vector3::z(), d).unwrap_or_else(|| {
        // Antiparallel: half a turn about x.
        UnitQuaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), std::f64::consts::PI)
    })
}

fn transform(ns: u64, child: &str, pose: &Isometry3<f64>) -> FrameTransform {
    FrameTransform {
        timestamp: Some(timestamp(ns)),
        parent_frame_id: WORLD_FRAME.into(),
        child_frame_id: child.into(),
        translation: Some(vector(&pose.translation.vector)),
        rotation: Some(quaternion(&pose.rotation)),
    }
}

fn entity(ns: u64, id: String) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(ns)),
        frame_id: WORLD_FRAME.into(),
        id,
        lifetime: None,
        frame_locked: false,
        ..Default::default()
    }
}

/// A capsule from `p0` to `p1`: a cylinder along the segment and a sphere at each end.
fn capsule(
    p0: &nalgebra::Vector3<f64>,
    p1: &nalgebra::Vector3<f64>,
    radius: f64,
    c: Color,
) -> (CylinderPrimitive, [SpherePrimitive; 2]) {
    let d = p1 - p0;
    let diameter = 2.0 * radius;
    let cylinder = CylinderPrimitive {
        pose: Some(pose(&((p0 + p1) / 2.0), &z_onto(&d))),
        size: Some(Vector3 {
            x: diameter,
            y: diameter,
            z: d.norm(),
        }),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(c),
    };
    (cylinder, [sphere(p0, diameter, c), sphere(p1, diameter, c)])
}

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
fn robot_scene(report: &Report, frames: &Frames, ns: u64) -> SceneUpdate {
    let chain = &report.problem.chain;
    let (r, g, b, a) = CAPSULE_COLOR;
    let entities = report
        .problem
        .capsules
        .iter()
        .map(|c| {
            let p0 = c.from.position(chain, frames);
            let p1 = c.to.position(chain, frames);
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
fn world_scene(report: &Report, ns: u64) -> SceneUpdate {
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

fn log_message(ns: u64, level: log::Level, message: String) -> Log {
    Log {
        timestamp: Some(timestamp(ns)),
        level: level as i32,
        message,
        name: "trajopt".into(),
        file: String::new(),
        line: 0,
    }
}

/// `/log`: the final status, then every failed check.
fn log_messages(report: &Report, ns: u64) -> Vec<Log> {
    let v = report.verification;
    let ok = report.solution.converged() && v.passed;
    let mut out = vec![log_message(
        ns,
        if ok {
            log::Level::Info
        } else {
            log::Level::Warning
        },
        format!(
            "{}: {} ({}) after {} iterations, final time {:.4} s, {}",
            report.problem.name,
            report.solution.status.message(),
            report.solution.status.code(),
            report.solution.iterations.len(),
            v.final_time,
            if v.passed {
                "all dense checks pass"
            } else {
                "dense checks FAILED"
            }
        ),
    )];
    out.extend(
        v.failures()
            .into_iter()
            .map(|f| log_message(ns, log::Level::Error, format!("failed check: {f}"))),
    );
    out
}

/// A mesh of a chain link, for `/robot`: drawn as a model primitive locked to the link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkMesh {
    /// The link's frame name in `/tf`.
    pub link: String,
    /// Pose of the mesh in the link frame.
    pub pose: Isometry3<f64>,
    /// The mesh file (it exists).
    pub file: std::path::PathBuf,
    pub scale: nalgebra::Vector3<f64>,
}

/// The meshes of the chain's links whose files exist: the visual meshes of a body, or its
/// collision meshes when it has no visual ones.
pub fn link_meshes(model: &RobotModel, chain: &Chain) -> Vec<LinkMesh> {
    let mut meshes = Vec::new();
    for link in chain.links() {
        let geoms = &model.bodies[link.body].geoms;
        let has_visual = geoms
            .iter()
            .any(|g| !g.collision && matches!(g.shape, GeomShape::Mesh { .. }));
        for g in geoms.iter().filter(|g| g.collision != has_visual) {
            if let GeomShape::Mesh {
                file: Some(file),
                scale,
            } = &g.shape
                && file.is_file()
            {
                let file = file.canonicalize().unwrap_or_else(|_| file.clone());
                meshes.push(LinkMesh {
                    link: link.name.clone(),
                    pose: g.frame,
                    file,
                    scale: *scale,
                });
            }
        }
    }
    meshes
}

/// `/robot` once at t0: the link meshes, frame-locked to their links.
fn mesh_scene(report: &Report, ns: u64) -> SceneUpdate {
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
            SceneEntity {
                frame_id: m.link.clone(),
                id: format!("mesh:{i}"),
                frame_locked: true,
                models: vec![ModelPrimitive {
                    pose: Some(pose(&m.pose.translation.vector, &m.pose.rotation)),
                    scale: Some(vector(&m.scale)),
                    color: None,
                    override_color: false,
                    url: format!("file://{}", m.file.display()),
                    media_type: media_type.into(),
                    data: Default::default(),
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

/// Every message of the recording with its log time, in writing order.
fn messages(report: &Report) -> Vec<(u64, Message)> {
    let problem = report.problem;
    let chain = &problem.chain;
    let dense = report.dense;
    let t0 = log_time(0.0);
    let mut out: Vec<(u64, Message)> = vec![(t0, Message::World(world_scene(report, t0)))];
    if !report.meshes.is_empty() {
        out.push((t0, Message::Robot(mesh_scene(report, t0))));
    }
    out.extend(
        log_messages(report, t0)
            .into_iter()
            .map(|l| (t0, Message::Log(l))),
    );
    for (i, &t) in dense.time.iter().enumerate() {
        let ns = log_time(t);
        let q = &dense.q[i];
        let frames = Frames::new(chain, q);
        let mut transforms: Vec<FrameTransform> = chain
            .links()
            .iter()
            .enumerate()
            .map(|(l, link)| transform(ns, &link.name, &frames.link_pose(chain, l)))
            .collect();
        transforms.push(transform(ns, EE_FRAME, &frames.ee));
        out.push((ns, Message::Tf(FrameTransforms { transforms })));
        out.push((ns, Message::Robot(robot_scene(report, &frames, ns))));
        let joints = chain
            .joints()
            .iter()
            .enumerate()
            .map(|(j, joint)| {
                let tau = dense.tau[i][j];
                JointState {
                    name: joint.name.clone(),
                    position: Some(q[j]),
                    velocity: Some(dense.qd[i][j]),
                    acceleration: Some(tau / problem.inertia[j]),
                    effort: Some(tau),
                }
            })
            .collect();
        out.push((
            ns,
            Message::Joints(JointStates {
                timestamp: Some(timestamp(ns)),
                joints,
            }),
        ));
    }
    for (k, r) in report.solution.iterations.iter().enumerate() {
        let ns = BASE_TIME_NS + k as u64 * ITERATION_SPACING_NS;
        out.push((ns, Message::Iteration(ScpIteration::from(r))));
    }
    // Stable: equal keys keep their generation order (samples in time order).
    out.sort_by_key(|(ns, m)| (*ns, m.rank()));
    out
}

/// The `Debug` form `Name { a: 1, b: [2, 3] }` as (`a`, `1`), (`b`, `[2, 3]`); empty if the
/// text does not have that shape.
fn debug_fields(text: &str) -> Vec<(String, String)> {
    let Some(inner) = text
        .split_once(" { ")
        .and_then(|(_, rest)| rest.strip_suffix(" }"))
    else {
        return vec![];
    };
    let mut fields = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    let mut push = |part: &str| {
        if let Some((k, v)) = part.split_once(": ") {
            fields.push((k.trim().to_string(), v.trim().to_string()));
        }
    };
    for (i, ch) in inner.char_indices() {
        match ch {
            '[' | '(' | '{' => depth += 1,
            ']' | ')' | '}' => depth -= 1,
            ',' if depth == 0 => {
                push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    push(&inner[start..]);
    fields
}

/// The `trajopt` metadata record.
fn metadata(report: &Report) -> BTreeMap<String, String> {
    let settings = format!("{:?}", report.settings);
    let mut m = BTreeMap::new();
    m.insert(
        "trajopt_version".into(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    m.insert("problem".into(), report.problem.name.clone());
    m.insert(
        "problem_file".into(),
        report.problem_file.display().to_string(),
    );
    m.insert(
        "problem_file_fnv1a64".into(),
        format!("{:016x}", report.problem_hash),
    );
    m.insert("overrides".into(), report.overrides.join(" "));
    m.insert(
        "robot_model".into(),
        report.robot_model.display().to_string(),
    );
    m.insert("status".into(), report.solution.status.code().into());
    m.insert(
        "final_time".into(),
        format!("{}", report.verification.final_time),
    );
    for (k, v) in debug_fields(&settings) {
        m.insert(format!("scp.{k}"), v);
    }
    m.insert("scp_settings".into(), settings);
    m
}

/// A channel for messages of type `T`: the schema and encoding `build::<T>()` gives it, but raw,
/// so that [`log`] encodes the messages itself.
fn channel<T: Encode>(ctx: &Arc<Context>, topic: &str) -> io::Result<Arc<RawChannel>> {
    ctx.channel_builder(topic)
        .message_encoding(T::get_message_encoding())
        .schema(T::get_schema())
        .build_raw()
        .map_err(io_error)
}

/// Logs `msg` at log time `ns`: the bytes a typed channel would log, encoded into `buf` (reused
/// from message to message) rather than byte by byte into the SDK's stack buffer, which
/// dominated the time to write the file.
fn log<T: Encode>(channel: &RawChannel, buf: &mut Vec<u8>, msg: &T, ns: u64) -> io::Result<()> {
    buf.clear();
    msg.encode(buf)
        .map_err(|e| io::Error::other(format!("cannot encode an MCAP message: {e}")))?;
    channel.log_with_meta(buf, PartialMetadata::with_log_time(ns));
    Ok(())
}

/// Renders `trajectory.mcap` into memory (the atomic writer puts it on disk).
pub fn trajectory_mcap(report: &Report) -> io::Result<Vec<u8>> {
    // One context per file: nothing else can log into it, and the global context stays unused.
    let ctx = Context::new();
    let writer = ctx
        .mcap_writer_with_options(McapWriteOptions::new().compression(None))
        .create(Cursor::new(Vec::new()))
        .map_err(io_error)?;
    let world = channel::<SceneUpdate>(&ctx, "/world")?;
    let logs = channel::<Log>(&ctx, "/log")?;
    let tf = channel::<FrameTransforms>(&ctx, "/tf")?;
    let robot = channel::<SceneUpdate>(&ctx, "/robot")?;
    let joints = channel::<JointStates>(&ctx, "/joint_states")?;
    let iterations = channel::<ScpIteration>(&ctx, "/scp/iterations")?;
    let mut buf = Vec::new();
    for (ns, m) in messages(report) {
        match &m {
            Message::World(s) => log(&world, &mut buf, s, ns),
            Message::Log(l) => log(&logs, &mut buf, l, ns),
            Message::Tf(t) => log(&tf, &mut buf, t, ns),
            Message::Robot(s) => log(&robot, &mut buf, s, ns),
            Message::Joints(j) => log(&joints, &mut buf, j, ns),
            Message::Iteration(r) => log(&iterations, &mut buf, r, ns),
        }?;
    }
    writer
        .write_metadata("trajopt", metadata(report))
        .map_err(io_error)?;
    let cursor = writer.close().map_err(io_error)?;
    Ok(cursor.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::{Timings, fnv1a64};
    use crate::scp::{ScpSettings, ScpStatus, Solution};
    use crate::verify::{rollout, test_problem, verify};
    use foxglove::Decode;
    use std::path::Path;

    #[test]
    fn existing_link_meshes_become_frame_locked_models() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/capsules");
        let model = crate::model::load(&dir.join("mesh_arm.xml")).expect("test model");
        let chain = Chain::from_model(&model, Some("tcp")).expect("chain");
        let meshes = link_meshes(&model, &chain);
        // The chain links' meshes that exist: ASCII STL, OBJ, binary STL.
        let names: Vec<(&str, &str)> = meshes
            .iter()
            .map(|m| {
                (
                    m.link.as_str(),
                    m.file.file_name().and_then(|f| f.to_str()).unwrap_or(""),
                )
            })
            .collect();
        assert_eq!(
            names,
            [
                ("base", "cube.stl"),
                ("link2", "link.obj"),
                ("link3", "wedge_binary.stl")
            ]
        );
        assert!((meshes[0].pose.translation.vector.z - 0.05).abs() < 1e-15);
        let missing = crate::model::load(&dir.join("missing_mesh.xml")).expect("test model");
        let chain_missing = Chain::from_model(&missing, None).expect("chain");
        assert!(link_meshes(&missing, &chain_missing).is_empty());
    }

    #[test]
    fn fnv1a64_matches_the_reference_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn settings_debug_splits_into_fields() {
        let fields = debug_fields(&format!("{:?}", ScpSettings::default()));
        let get = |k: &str| fields.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str());
        assert_eq!(get("max_iterations"), Some("200"));
        assert_eq!(get("trust_weight_bounds"), Some("[0.001, 1000000.0]"));
        assert_eq!(get("second_order_correction"), Some("true"));
        assert_eq!(fields.len(), 21);
        assert!(debug_fields("not a struct").is_empty());
    }

    #[test]
    fn log_times_are_base_plus_trajectory_time() {
        assert_eq!(log_time(0.0), BASE_TIME_NS);
        assert_eq!(log_time(1.25), BASE_TIME_NS + 1_250_000_000);
        assert_eq!(log_time(f64::NAN), BASE_TIME_NS);
        let ts = timestamp(log_time(0.5));
        assert_eq!((ts.sec(), ts.nsec()), (1_767_225_600, 500_000_000));
    }

    #[test]
    fn capsule_cylinders_span_their_keypoints() {
        let d = nalgebra::Vector3::new(0.0, 0.0, -2.0);
        let r = z_onto(&d);
        assert!((r * nalgebra::Vector3::z() - d / 2.0).norm() < 1e-12);
        let d = nalgebra::Vector3::new(1.0, 2.0, 3.0);
        assert!((z_onto(&d) * nalgebra::Vector3::z() - d.normalize()).norm() < 1e-12);
    }

    #[test]
    fn robot_capsules_are_cylinders_between_their_keypoints_with_end_spheres() {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let verification = verify(&problem, &nodes, &dense);
        let solution = Solution {
            status: ScpStatus::Converged,
            nodes,
            iterations: vec![],
            ms_initial_guess: 0.0,
        };
        let settings = ScpSettings::default();
        let report = Report {
            problem: &problem,
            problem_file: Path::new("p.toml"),
            robot_model: Path::new("r.xml"),
            solution: &solution,
            dense: &dense,
            verification: &verification,
            timings: Timings::default(),
            settings: &settings,
            problem_hash: 0,
            overrides: &[],
            meshes: &[],
        };
        let chain = &problem.chain;
        let i = dense.time.len() / 2;
        let frames = Frames::new(chain, &dense.q[i]);
        let scene = robot_scene(&report, &frames, 7);
        assert_eq!(scene.entities.len(), problem.capsules.len());
        let v = |p: &Vector3| nalgebra::Vector3::new(p.x, p.y, p.z);
        for (e, c) in scene.entities.iter().zip(&problem.capsules) {
            assert_eq!(e.id, format!("capsule:{}", c.name));
            let p0 = c.from.position(chain, &frames);
            let p1 = c.to.position(chain, &frames);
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
        let ee = crate::problem::Keypoint::Ee.position(chain, &frames);
        assert!((ee - dense.ee[i].translation.vector).norm() < 1e-12);
    }

    #[test]
    fn a_failed_run_logs_its_failures_and_is_reproducible() {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let mut verification = verify(&problem, &nodes, &dense);
        verification.checks[0].value = 1.0;
        verification.checks[0].passed = false;
        verification.passed = false;
        let solution = Solution {
            status: ScpStatus::IterationLimit {
                violated: "torque".into(),
            },
            nodes,
            iterations: vec![IterationRecord::default(); 3],
            ms_initial_guess: 0.0,
        };
        let settings = ScpSettings::default();
        let report = Report {
            problem: &problem,
            problem_file: Path::new("p.toml"),
            robot_model: Path::new("r.xml"),
            solution: &solution,
            dense: &dense,
            verification: &verification,
            timings: Timings::default(),
            settings: &settings,
            problem_hash: 42,
            overrides: &[],
            meshes: &[],
        };
        let bytes = trajectory_mcap(&report).unwrap();
        assert_eq!(bytes, trajectory_mcap(&report).unwrap(), "deterministic");
        let logs: Vec<Log> = ::mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(Result::unwrap)
            .filter(|m| m.channel.topic == "/log")
            .map(|m| Log::decode(&m.data[..]).unwrap())
            .collect();
        assert_eq!(logs.len(), 2, "{logs:?}");
        assert_eq!(logs[0].level, log::Level::Warning as i32);
        assert!(
            logs[0].message.contains("iteration limit"),
            "{}",
            logs[0].message
        );
        assert_eq!(logs[1].level, log::Level::Error as i32);
        assert!(
            logs[1].message.contains("joint_limit"),
            "{}",
            logs[1].message
        );
        let summary = ::mcap::Summary::read(&bytes).unwrap().unwrap();
        let meta = ::mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
        assert_eq!(meta.metadata["problem_file_fnv1a64"], "000000000000002a");
        assert_eq!(meta.metadata["status"], "iteration_limit");
        let stats = summary.stats.unwrap();
        assert_eq!(stats.message_start_time, BASE_TIME_NS);
        // /world + 2 logs + 3 iterations + 3 per sample.
        assert_eq!(stats.message_count, 1 + 2 + 3 + 3 * dense.time.len() as u64);
    }
}
