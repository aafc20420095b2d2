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
//! | `/tf` | `foxglove.FrameTransforms` | every dense sample | the kinematic tree ([`super::tf`]): `world` → first chain link → … → last link → `ee`, each frame (named as in the model) in its parent's |
//! | `/robot` | `foxglove.SceneUpdate` | every dense sample | per problem capsule one entity `capsule:<name>` (a cylinder and two end spheres) in frame `world`, not frame-locked; and once at t0, when the model's mesh files exist, one frame-locked `mesh:<i>` model primitive per link mesh: the file's bytes in `data` with its media type ([`Meshes::Embed`], the default: the recording is self-contained), or a `file://` URL ([`Meshes::Link`]) |
//! | `/joint_states` | `foxglove.JointStates` | every dense sample | per joint: name, position, velocity, acceleration (the problem model's, [`super::acceleration`]), effort (τ) |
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

mod convert;
mod metadata;
mod scene;

use std::io::{self, Cursor};
use std::sync::Arc;

use foxglove::messages::{FrameTransforms, JointState, JointStates, Log, SceneUpdate, log};
use foxglove::{Context, Encode, FoxgloveError, McapWriteOptions, PartialMetadata, RawChannel};

use self::convert::{timestamp, transform};
use self::scene::{mesh_scene, robot_scene, world_scene};
use super::acceleration::accelerations;
use super::tf::frame_tree;
use super::{Meshes, Report};
use crate::kinematics::Frames;
use crate::scp::IterationRecord;

/// The frames' former home, kept so older paths compile.
pub use super::tf::{EE_FRAME, WORLD_FRAME};

/// The link meshes' former home, kept so older paths compile.
pub use crate::kinematics::{LinkMesh, link_meshes};

/// Log time of trajectory time 0: 2026-01-01T00:00:00Z in nanoseconds since the Unix epoch.
pub const BASE_TIME_NS: u64 = 1_767_225_600 * 1_000_000_000;
/// Log-time spacing of the SCP iterations on `/scp/iterations` (1 ms).
pub const ITERATION_SPACING_NS: u64 = 1_000_000;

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
    pub subproblem_status: String,
    pub subproblem_iterations: u32,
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
            subproblem_status: r.subproblem_status.to_string(),
            subproblem_iterations: r.subproblem_iterations,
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

/// Every message of the recording with its log time, in writing order.
fn messages(report: &Report, meshes: Meshes) -> Vec<(u64, Message)> {
    let problem = report.problem;
    let chain = &problem.chain;
    let dense = report.dense;
    let t0 = log_time(0.0);
    let mut out: Vec<(u64, Message)> = vec![(t0, Message::World(world_scene(report, t0)))];
    if !report.meshes.is_empty() && meshes != Meshes::None {
        out.push((t0, Message::Robot(mesh_scene(report, t0, meshes))));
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
        let transforms = frame_tree(chain, &frames)
            .iter()
            .map(|e| transform(ns, e.parent, e.child, &e.pose))
            .collect();
        out.push((ns, Message::Tf(FrameTransforms { transforms })));
        out.push((ns, Message::Robot(robot_scene(report, &frames, ns))));
        let acc = accelerations(problem, &dense.tau[i]);
        let joints = chain
            .joints()
            .iter()
            .enumerate()
            .map(|(j, joint)| JointState {
                name: joint.name.clone(),
                position: Some(q[j]),
                velocity: Some(dense.qd[i][j]),
                acceleration: Some(acc[j]),
                effort: Some(dense.tau[i][j]),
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

/// The `trajopt` metadata record of the recordings (see the module docs).
pub(crate) fn metadata_record(report: &Report) -> std::collections::BTreeMap<String, String> {
    metadata::metadata(report)
}

/// Renders `trajectory.mcap` into memory (the atomic writer puts it on disk), with the link
/// meshes as `meshes` says.
pub fn trajectory_mcap(report: &Report, meshes: Meshes) -> io::Result<Vec<u8>> {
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
    for (ns, m) in messages(report, meshes) {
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
        .write_metadata("trajopt", metadata::metadata(report))
        .map_err(io_error)?;
    let cursor = writer.close().map_err(io_error)?;
    Ok(cursor.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::Run;
    use foxglove::Decode;

    #[test]
    fn log_times_are_base_plus_trajectory_time() {
        assert_eq!(log_time(0.0), BASE_TIME_NS);
        assert_eq!(log_time(1.25), BASE_TIME_NS + 1_250_000_000);
        assert_eq!(log_time(f64::NAN), BASE_TIME_NS);
        let ts = timestamp(log_time(0.5));
        assert_eq!((ts.sec(), ts.nsec()), (1_767_225_600, 500_000_000));
    }

    #[test]
    fn a_failed_run_logs_its_failures_and_is_reproducible() {
        let run = Run::failed(1.0);
        let report = Report {
            problem_hash: 42,
            ..run.report()
        };
        let bytes = trajectory_mcap(&report, Meshes::Embed).unwrap();
        assert_eq!(
            bytes,
            trajectory_mcap(&report, Meshes::Embed).unwrap(),
            "deterministic"
        );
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
        assert_eq!(
            stats.message_count,
            1 + 2 + 3 + 3 * run.dense.time.len() as u64
        );
    }
}
