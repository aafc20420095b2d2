//! The ROS 2 messages of `trajectory_ros2.mcap`: their definitions, as rosbag2 embeds them in a
//! bag's schemas, and their CDR encodings ([`super::cdr`]).
//!
//! A schema holds the message's own `.msg` definition, then every message type it depends on,
//! each once, depth first, after a line of 80 `=` and a `MSG: package/Type` line (rosbag2's
//! `ros2msg` schema encoding, which Foxglove, Rerun, rosbags and `mcap-ros2-support` parse).
//! The definitions are those of ROS 2 (Humble to Rolling: these types have not changed), without
//! their comments.

use super::cdr::{Cdr, TooLong};

/// A message type: its ROS 2 name and its `ros2msg` definition with its dependencies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MessageType {
    /// `package/msg/Type`, the schema name rosbag2 writes.
    pub name: &'static str,
    pub definition: String,
}

const TIME: (&str, &str) = ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n");
const DURATION: (&str, &str) = ("builtin_interfaces/Duration", "int32 sec\nuint32 nanosec\n");
const HEADER: (&str, &str) = (
    "std_msgs/Header",
    "builtin_interfaces/Time stamp\nstring frame_id\n",
);
const JOINT_TRAJECTORY_POINT: (&str, &str) = (
    "trajectory_msgs/JointTrajectoryPoint",
    "float64[] positions\nfloat64[] velocities\nfloat64[] accelerations\nfloat64[] effort\n\
     builtin_interfaces/Duration time_from_start\n",
);
const TRANSFORM_STAMPED: (&str, &str) = (
    "geometry_msgs/TransformStamped",
    "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
);
const TRANSFORM: (&str, &str) = (
    "geometry_msgs/Transform",
    "Vector3 translation\nQuaternion rotation\n",
);
const VECTOR3: (&str, &str) = ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n");
const QUATERNION: (&str, &str) = (
    "geometry_msgs/Quaternion",
    "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
);

/// The line between two definitions of a schema.
pub const SEPARATOR: &str =
    "================================================================================";

/// `main`, then each dependency after a separator and its `MSG:` line.
fn definition(main: &str, dependencies: &[(&str, &str)]) -> String {
    let mut out = main.to_string();
    for (name, text) in dependencies {
        out.push_str(&format!("{SEPARATOR}\nMSG: {name}\n{text}"));
    }
    out
}

pub fn joint_trajectory_type() -> MessageType {
    MessageType {
        name: "trajectory_msgs/msg/JointTrajectory",
        definition: definition(
            "std_msgs/Header header\nstring[] joint_names\nJointTrajectoryPoint[] points\n",
            &[HEADER, TIME, JOINT_TRAJECTORY_POINT, DURATION],
        ),
    }
}

pub fn joint_state_type() -> MessageType {
    MessageType {
        name: "sensor_msgs/msg/JointState",
        definition: definition(
            "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n\
             float64[] effort\n",
            &[HEADER, TIME],
        ),
    }
}

pub fn tf_message_type() -> MessageType {
    MessageType {
        name: "tf2_msgs/msg/TFMessage",
        definition: definition(
            "geometry_msgs/TransformStamped[] transforms\n",
            &[
                TRANSFORM_STAMPED,
                HEADER,
                TIME,
                TRANSFORM,
                VECTOR3,
                QUATERNION,
            ],
        ),
    }
}

pub fn string_type() -> MessageType {
    MessageType {
        name: "std_msgs/msg/String",
        definition: "string data\n".into(),
    }
}

/// `builtin_interfaces/Time` and `builtin_interfaces/Duration` (same fields).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// `ns` nanoseconds as seconds and nanoseconds; seconds past `i32::MAX` saturate.
    pub fn from_nanos(ns: u64) -> Time {
        Time {
            sec: i32::try_from(ns / 1_000_000_000).unwrap_or(i32::MAX),
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }

    /// `t` seconds to the nearest nanosecond (0 for a negative or non-finite `t`).
    pub fn from_seconds(t: f64) -> Time {
        let ns = (t * 1e9).round();
        Time::from_nanos(if ns.is_finite() && ns > 0.0 {
            ns as u64
        } else {
            0
        })
    }

    fn encode(&self, c: &mut Cdr) {
        c.i32(self.sec).u32(self.nanosec);
    }
}

fn header(c: &mut Cdr, stamp: Time, frame_id: &str) -> Result<(), TooLong> {
    stamp.encode(c);
    c.string(frame_id)?;
    Ok(())
}

/// One `trajectory_msgs/JointTrajectoryPoint`.
#[derive(Clone, Copy, Debug)]
pub struct TrajectoryPoint<'a> {
    pub positions: &'a [f64],
    pub velocities: &'a [f64],
    pub accelerations: &'a [f64],
    pub effort: &'a [f64],
    pub time_from_start: Time,
}

/// `trajectory_msgs/msg/JointTrajectory`.
pub fn joint_trajectory<'a, S: AsRef<str>>(
    stamp: Time,
    frame_id: &str,
    joint_names: &[S],
    points: impl ExactSizeIterator<Item = TrajectoryPoint<'a>>,
) -> Result<Vec<u8>, TooLong> {
    let mut c = Cdr::new();
    header(&mut c, stamp, frame_id)?;
    c.strings(joint_names)?.len(points.len())?;
    for p in points {
        c.f64s(p.positions)?
            .f64s(p.velocities)?
            .f64s(p.accelerations)?
            .f64s(p.effort)?;
        p.time_from_start.encode(&mut c);
    }
    Ok(c.into_bytes())
}

/// `sensor_msgs/msg/JointState`.
pub fn joint_state<S: AsRef<str>>(
    stamp: Time,
    frame_id: &str,
    name: &[S],
    position: &[f64],
    velocity: &[f64],
    effort: &[f64],
) -> Result<Vec<u8>, TooLong> {
    let mut c = Cdr::new();
    header(&mut c, stamp, frame_id)?;
    c.strings(name)?
        .f64s(position)?
        .f64s(velocity)?
        .f64s(effort)?;
    Ok(c.into_bytes())
}

/// One `geometry_msgs/TransformStamped`: `child` in `parent`, rotation as (x, y, z, w).
#[derive(Clone, Copy, Debug)]
pub struct TransformStamped<'a> {
    pub stamp: Time,
    pub parent: &'a str,
    pub child: &'a str,
    pub translation: [f64; 3],
    pub rotation: [f64; 4],
}

/// `tf2_msgs/msg/TFMessage`.
pub fn tf_message(transforms: &[TransformStamped]) -> Result<Vec<u8>, TooLong> {
    let mut c = Cdr::new();
    c.len(transforms.len())?;
    for t in transforms {
        header(&mut c, t.stamp, t.parent)?;
        c.string(t.child)?;
        for v in t.translation.iter().chain(&t.rotation) {
            c.f64(*v);
        }
    }
    Ok(c.into_bytes())
}

/// `std_msgs/msg/String`.
pub fn string(data: &str) -> Result<Vec<u8>, TooLong> {
    let mut c = Cdr::new();
    c.string(data)?;
    Ok(c.into_bytes())
}
