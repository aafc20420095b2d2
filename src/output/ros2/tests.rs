//! The CDR encodings against reference bytes made by rosbags' serializer
//! (`tests/fixtures/ros2/make_cdr_fixtures.py`), and the bag's records read back with the
//! `mcap` crate.

use super::msgs::{self, Time, TrajectoryPoint, TransformStamped};
use super::*;
use crate::output::testing::Run;

fn fixture(name: &str) -> Vec<u8> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/ros2")
        .join(format!("{name}.cdr"));
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn joint_trajectory_matches_the_reference_serializer() {
    let points = [
        TrajectoryPoint {
            positions: &[0.1, -2.5],
            velocities: &[0.0, 1e-300],
            accelerations: &[],
            effort: &[3.0, -4.75],
            time_from_start: Time::default(),
        },
        TrajectoryPoint {
            positions: &[0.30000000000000004, f64::MAX],
            velocities: &[-0.125, 2.5],
            accelerations: &[1.5, -6.0],
            effort: &[0.0, 87.0],
            time_from_start: Time::from_seconds(1.25),
        },
    ];
    let stamp = Time {
        sec: 1_767_225_600,
        nanosec: 500_000_000,
    };
    let bytes =
        msgs::joint_trajectory(stamp, "world", &["j1", "joint_two"], points.into_iter()).unwrap();
    assert_eq!(bytes, fixture("joint_trajectory"));
}

#[test]
fn joint_state_tf_and_string_match_the_reference_serializer() {
    let stamp = Time::from_nanos(1_767_225_601_000_000_007);
    let state = msgs::joint_state(
        stamp,
        "",
        &["a", "bc", "def"],
        &[1.0, -2.0, 3.5],
        &[0.25, 0.0, -0.5],
        &[],
    )
    .unwrap();
    assert_eq!(state, fixture("joint_state"));

    let stamp = Time::from_nanos(1_767_225_600_010_000_000);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let t = |parent, child, translation, rotation| TransformStamped {
        stamp,
        parent,
        child,
        translation,
        rotation,
    };
    let tf = msgs::tf_message(&[
        t("world", "base", [0.0, 0.0, 0.333], [0.0, 0.0, 0.0, 1.0]),
        t(
            "base",
            "fr3v2_link1",
            [-0.1, 0.2, 0.3],
            [0.5, -0.5, 0.5, 0.5],
        ),
        t("fr3v2_link1", "ee", [1e-9, 0.0, -1.0], [0.0, h, 0.0, h]),
    ])
    .unwrap();
    assert_eq!(tf, fixture("tf_message"));
    assert_eq!(
        msgs::string("<robot name=\"r\"/>").unwrap(),
        fixture("string")
    );
}

#[test]
fn definitions_list_each_dependency_once_after_a_separator() {
    let def = msgs::tf_message_type().definition;
    assert!(def.starts_with("geometry_msgs/TransformStamped[] transforms\n"));
    for dep in [
        "geometry_msgs/TransformStamped",
        "std_msgs/Header",
        "builtin_interfaces/Time",
        "geometry_msgs/Transform",
        "geometry_msgs/Vector3",
        "geometry_msgs/Quaternion",
    ] {
        let line = format!("{}\nMSG: {dep}\n", msgs::SEPARATOR);
        assert_eq!(def.matches(&line).count(), 1, "{dep} in\n{def}");
    }
    assert_eq!(msgs::SEPARATOR.len(), 80);
    let def = msgs::joint_trajectory_type().definition;
    assert!(def.contains("MSG: trajectory_msgs/JointTrajectoryPoint\nfloat64[] positions\n"));
    assert!(def.contains("MSG: builtin_interfaces/Duration\nint32 sec\nuint32 nanosec\n"));
}

#[test]
fn times_round_to_the_nanosecond() {
    assert_eq!(
        Time::from_seconds(1.25),
        Time {
            sec: 1,
            nanosec: 250_000_000
        }
    );
    assert_eq!(
        Time::from_seconds(0.1 + 0.2),
        Time {
            sec: 0,
            nanosec: 300_000_000
        }
    );
    assert_eq!(Time::from_seconds(-1.0), Time::default());
    assert_eq!(Time::from_seconds(f64::NAN), Time::default());
    assert_eq!(Time::from_nanos(u64::MAX).sec, i32::MAX);
}

#[test]
fn the_bag_is_a_ros2_profile_mcap_with_one_trajectory_and_a_state_and_tf_per_sample() {
    let run = Run::passing(2);
    let report = run.report();
    let bytes = trajectory_ros2_mcap(&report).unwrap();
    assert_eq!(
        bytes,
        trajectory_ros2_mcap(&report).unwrap(),
        "deterministic"
    );
    // The header record: magic, opcode 1, length, then the profile string.
    assert_eq!(&bytes[..8], b"\x89MCAP0\r\n");
    assert_eq!(bytes[8], 0x01);
    assert_eq!(&bytes[17..21], &4u32.to_le_bytes());
    assert_eq!(&bytes[21..25], b"ros2");

    let summary = ::mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut topics: Vec<(&str, &str, &str, &str)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().unwrap();
            assert!(c.metadata["offered_qos_profiles"].contains("reliability: 1"));
            (
                c.topic.as_str(),
                c.message_encoding.as_str(),
                s.name.as_str(),
                s.encoding.as_str(),
            )
        })
        .collect();
    topics.sort();
    assert_eq!(
        topics,
        [
            (
                "/joint_states",
                "cdr",
                "sensor_msgs/msg/JointState",
                "ros2msg"
            ),
            (
                "/joint_trajectory",
                "cdr",
                "trajectory_msgs/msg/JointTrajectory",
                "ros2msg"
            ),
            ("/tf", "cdr", "tf2_msgs/msg/TFMessage", "ros2msg"),
        ]
    );
    let n = run.dense.time.len();
    let mut counts = BTreeMap::<String, usize>::new();
    let mut last = 0;
    for m in ::mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert!(m.log_time >= last);
        last = m.log_time;
        assert_eq!(&m.data[..4], &cdr::HEADER);
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
    }
    assert_eq!(counts["/joint_trajectory"], 1);
    assert_eq!(counts["/joint_states"], n);
    assert_eq!(counts["/tf"], n);
    let meta = ::mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(meta.name, "trajopt");
}
