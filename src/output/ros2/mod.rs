//! `trajectory_ros2.mcap`: the run as a ROS 2 bag — an MCAP file with the `ros2` profile, CDR
//! messages and their `ros2msg` definitions embedded as rosbag2 writes them ([`msgs`]), so that
//! `ros2 bag play/info`, rosbags, `mcap-ros2-support`, Foxglove and Rerun read it as any bag.
//!
//! # Topics
//!
//! | topic | type | when | contents |
//! |---|---|---|---|
//! | `/joint_trajectory` | `trajectory_msgs/msg/JointTrajectory` | once, t0 | the whole trajectory: `joint_names` (chain order), one point per dense sample (the rows of `trajectory.csv`) with positions, velocities, accelerations (the problem model's, [`super::acceleration`]), effort (τ) and `time_from_start` (to the nearest nanosecond); `header.stamp` 0 (a controller starts it on receipt), `frame_id` empty — what a `joint_trajectory_controller` or MoveIt executes |
//! | `/joint_states` | `sensor_msgs/msg/JointState` | every dense sample | name, position, velocity, effort of every chain joint |
//! | `/tf` | `tf2_msgs/msg/TFMessage` | every dense sample | the kinematic tree: `world` → first link → … → last link → `ee` ([`super::tf`]), each frame in its parent's |
//!
//! Log times, publish times and header stamps are those of `trajectory.mcap`
//! ([`super::mcap::log_time`]: 2026-01-01T00:00:00Z plus the trajectory time), messages are
//! written in log-time order (ties: the order above) with one sequence counter per topic, and
//! every channel carries rosbag2's `offered_qos_profiles` (reliable, volatile): the same run
//! gives the same bytes. The `trajopt` metadata record is that of `trajectory.mcap`.

pub mod cdr;
pub mod msgs;

use std::collections::BTreeMap;
use std::io::{self, Cursor};

use ::mcap::records::MessageHeader;
use ::mcap::{McapError, WriteOptions, Writer};

use self::msgs::{MessageType, Time, TrajectoryPoint, TransformStamped};
use super::Report;
use super::acceleration::accelerations;
use super::mcap::log_time;
use super::tf::frame_tree;
use crate::kinematics::Frames;

/// The ROS 2 topics, in tie-break order.
pub const JOINT_TRAJECTORY_TOPIC: &str = "/joint_trajectory";
pub const JOINT_STATES_TOPIC: &str = "/joint_states";
pub const TF_TOPIC: &str = "/tf";

/// rosbag2's QoS record of a reliable, volatile publisher (the numbers of rmw's enums, as
/// Humble's rosbag2 writes them; later releases read them too).
const QOS_RELIABLE_VOLATILE: &str = "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  \
deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    \
nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    \
nsec: 854775807\n  avoid_ros_namespace_conventions: false\n";

fn io_error(e: McapError) -> io::Error {
    io::Error::other(format!("cannot write the ROS 2 bag: {e}"))
}

fn too_long(e: cdr::TooLong) -> io::Error {
    io::Error::other(format!("cannot encode a ROS 2 message: {e}"))
}

/// The bag being written: its writer and one sequence counter per channel.
struct Bag {
    writer: Writer<Cursor<Vec<u8>>>,
    sequences: BTreeMap<u16, u32>,
}

impl Bag {
    fn channel(&mut self, topic: &str, ty: &MessageType) -> io::Result<u16> {
        let schema = self
            .writer
            .add_schema(ty.name, "ros2msg", ty.definition.as_bytes())
            .map_err(io_error)?;
        let metadata = BTreeMap::from([(
            "offered_qos_profiles".to_string(),
            QOS_RELIABLE_VOLATILE.to_string(),
        )]);
        self.writer
            .add_channel(schema, topic, "cdr", &metadata)
            .map_err(io_error)
    }

    fn write(&mut self, channel: u16, ns: u64, data: &[u8]) -> io::Result<()> {
        let sequence = self.sequences.entry(channel).or_default();
        let header = MessageHeader {
            channel_id: channel,
            sequence: *sequence,
            log_time: ns,
            publish_time: ns,
        };
        *sequence += 1;
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(io_error)
    }
}

/// The `/joint_trajectory` message: every dense sample as a point.
fn joint_trajectory(report: &Report, names: &[&str]) -> io::Result<Vec<u8>> {
    let dense = report.dense;
    let acc: Vec<Vec<f64>> = dense
        .tau
        .iter()
        .map(|tau| accelerations(report.problem, tau))
        .collect();
    let points = (0..dense.time.len()).map(|i| TrajectoryPoint {
        positions: &dense.q[i],
        velocities: &dense.qd[i],
        accelerations: &acc[i],
        effort: &dense.tau[i],
        time_from_start: Time::from_seconds(dense.time[i]),
    });
    msgs::joint_trajectory(Time::default(), "", names, points).map_err(too_long)
}

/// Renders `trajectory_ros2.mcap` into memory (the atomic writer puts it on disk).
pub fn trajectory_ros2_mcap(report: &Report) -> io::Result<Vec<u8>> {
    let writer = WriteOptions::new()
        .profile("ros2")
        .library(format!("trajopt {}", env!("CARGO_PKG_VERSION")))
        .compression(None)
        .create(Cursor::new(Vec::new()))
        .map_err(io_error)?;
    let mut bag = Bag {
        writer,
        sequences: BTreeMap::new(),
    };
    let trajectory = bag.channel(JOINT_TRAJECTORY_TOPIC, &msgs::joint_trajectory_type())?;
    let states = bag.channel(JOINT_STATES_TOPIC, &msgs::joint_state_type())?;
    let tf = bag.channel(TF_TOPIC, &msgs::tf_message_type())?;

    let chain = &report.problem.chain;
    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    let dense = report.dense;
    bag.write(
        trajectory,
        log_time(0.0),
        &joint_trajectory(report, &names)?,
    )?;
    for (i, &t) in dense.time.iter().enumerate() {
        let ns = log_time(t);
        let stamp = Time::from_nanos(ns);
        let state = msgs::joint_state(stamp, "", &names, &dense.q[i], &dense.qd[i], &dense.tau[i])
            .map_err(too_long)?;
        bag.write(states, ns, &state)?;
        let frames = Frames::new(chain, &dense.q[i]);
        let edges = frame_tree(chain, &frames);
        let transforms: Vec<TransformStamped> = edges
            .iter()
            .map(|e| {
                let (p, r) = (e.pose.translation.vector, e.pose.rotation);
                TransformStamped {
                    stamp,
                    parent: e.parent,
                    child: e.child,
                    translation: [p.x, p.y, p.z],
                    rotation: [r.i, r.j, r.k, r.w],
                }
            })
            .collect();
        bag.write(tf, ns, &msgs::tf_message(&transforms).map_err(too_long)?)?;
    }
    bag.writer
        .write_metadata(&::mcap::records::Metadata {
            name: "trajopt".into(),
            metadata: super::mcap::metadata_record(report),
        })
        .map_err(io_error)?;
    bag.writer.finish().map_err(io_error)?;
    Ok(bag.writer.into_inner().into_inner())
}

#[cfg(test)]
mod tests;
