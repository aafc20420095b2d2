//! `trajectory.json`: the dense trajectory in the shape of ROS 2's
//! `trajectory_msgs/msg/JointTrajectory`, for tools that take that message as JSON (rclpy's
//! `set_message_fields`, roslibjs, a controller's action goal) without reading bags:
//!
//! ```text
//! {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
//!  "joint_names": [chain order],
//!  "points": [
//!   {"positions": [rad | m], "velocities": [rad/s | m/s], "accelerations": [rad/s² | m/s²],
//!    "effort": [N·m | N], "time_from_start": {"sec": s, "nanosec": ns}},
//!   …one per dense sample (the rows of trajectory.csv)…
//!  ]}
//! ```
//!
//! The same message as the ROS 2 bag's `/joint_trajectory` ([`super::ros2`]), written with it
//! (`--ros2`). One point per line; numbers in shortest round-trip form, so they equal
//! trajectory.csv's exactly; `time_from_start` to the nearest nanosecond (the message's
//! resolution); a non-finite number as `null`.

use serde_json::{Value, json};

use super::Report;
use super::acceleration::accelerations;
use super::ros2::msgs::Time;
use super::summary::finite;

fn numbers(values: &[f64]) -> Value {
    Value::Array(values.iter().map(|&v| json!(finite(v))).collect())
}

/// Renders `trajectory.json`.
pub fn trajectory_json(report: &Report) -> String {
    let dense = report.dense;
    let names: Vec<&str> = report
        .problem
        .chain
        .joints()
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    let head = json!({"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}, "joint_names": names});
    let mut out = head.to_string();
    // Reopen the object to append the points, one a line.
    out.pop();
    out.push_str(",\"points\":[");
    for (i, &t) in dense.time.iter().enumerate() {
        let time = Time::from_seconds(t);
        // Keys in the message's field order (serde_json's own maps sort them).
        let point = format!(
            "{{\"positions\":{},\"velocities\":{},\"accelerations\":{},\"effort\":{},\
             \"time_from_start\":{{\"sec\":{},\"nanosec\":{}}}}}",
            numbers(&dense.q[i]),
            numbers(&dense.qd[i]),
            numbers(&accelerations(report.problem, &dense.tau[i])),
            numbers(&dense.tau[i]),
            time.sec,
            time.nanosec
        );
        out.push_str(if i == 0 { "\n" } else { ",\n" });
        out.push_str(&point);
    }
    out.push_str("\n]}\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::Run;

    #[test]
    fn points_are_the_dense_samples_in_joint_trajectory_shape() {
        let run = Run::passing(0);
        let text = trajectory_json(&run.report());
        let v: Value = serde_json::from_str(&text).unwrap();
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(keys, ["header", "joint_names", "points"]);
        let names: Vec<&str> = run
            .problem
            .chain
            .joints()
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        assert_eq!(v["joint_names"], json!(names));
        let points = v["points"].as_array().unwrap();
        assert_eq!(points.len(), run.dense.time.len());
        for (i, p) in points.iter().enumerate() {
            let f = |k: &str| -> Vec<f64> {
                p[k].as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            };
            assert_eq!(f("positions"), run.dense.q[i]);
            assert_eq!(f("velocities"), run.dense.qd[i]);
            assert_eq!(f("effort"), run.dense.tau[i]);
            for (j, a) in f("accelerations").iter().enumerate() {
                assert_eq!(*a, run.dense.tau[i][j] / run.problem.inertia[j]);
            }
            let t = &p["time_from_start"];
            let seconds = t["sec"].as_f64().unwrap() + t["nanosec"].as_f64().unwrap() * 1e-9;
            assert!((seconds - run.dense.time[i]).abs() <= 0.5e-9 + 1e-15);
        }
        assert_eq!(text.lines().count(), 2 + points.len());
    }
}
