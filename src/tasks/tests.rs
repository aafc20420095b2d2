//! Tests of the task generator and the certificates, on the shipped FR3 v2 and UR5e problems.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::certificate::{certify, certify_with};
use super::*;
use crate::kinematics::{Frames, fk};
use crate::planning::{PlannerSettings, RrtSettings};
use crate::problem::{Keypoint, Obstacle, Shape};
use crate::verify::point_segment_distance;

fn base(name: &str) -> Base {
    Base::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("problems")
            .join(name),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Where the task files would go (nothing is written).
fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("out/bench-test")
}

/// World capsule segments of `p` at `q`.
fn segments(p: &Problem, q: &[f64]) -> Vec<[Vector3<f64>; 2]> {
    let frames = Frames::new(&p.chain, q);
    p.capsules
        .iter()
        .map(|c| [c.from.position(&frames), c.to.position(&frames)])
        .collect()
}

#[test]
fn the_same_seed_gives_byte_identical_tasks_and_other_seeds_differ() {
    let b = base("fr3v2_pick_place.toml");
    let one = generate(&b, 7, 2, &dir()).unwrap_or_else(|e| panic!("{e}"));
    let two = generate(&b, 7, 2, &dir()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(one.toml, two.toml);
    assert_eq!(one.certificate_json, two.certificate_json);
    let other_seed = generate(&b, 8, 2, &dir()).unwrap_or_else(|e| panic!("{e}"));
    let other_task = generate(&b, 7, 3, &dir()).unwrap_or_else(|e| panic!("{e}"));
    assert_ne!(one.content.configs, other_seed.content.configs);
    assert_ne!(one.content.configs, other_task.content.configs);
    // The robot is referenced relative to the task's folder.
    assert!(
        one.toml.contains("model = \"../../robots/fr3v2.xml\""),
        "{}",
        one.toml
    );
    assert!(one.toml.starts_with("# trajopt benchmark task 2 of seed 7"));
}

#[test]
fn generated_waypoints_and_spheres_keep_their_invariants() {
    let mut windows = 0;
    let mut spheres = 0;
    for (name, count) in [("fr3v2_pick_place.toml", 8), ("ur5e_pick_place.toml", 4)] {
        let b = base(name);
        for i in 0..count {
            let t = generate(&b, 11, i, &dir()).unwrap_or_else(|e| panic!("{e}"));
            let (p, c) = (&t.problem, &t.content);
            assert!((3..=6).contains(&c.configs.len()));
            assert_eq!(p.waypoints.len(), c.configs.len());
            let margin = p.self_collision_margin;
            for (k, q) in c.configs.iter().enumerate() {
                for (j, v) in q.iter().enumerate() {
                    assert!(*v >= p.limits.q_min[j] && *v <= p.limits.q_max[j]);
                }
                // The file's waypoint is the configuration's forward kinematics.
                let pose = fk(&p.chain, q);
                let w = &p.waypoints[k];
                assert!((pose.translation.vector - w.position).norm() < 1e-6);
                assert!(pose.rotation.angle_to(&w.orientation) < 1e-6);
                assert!((0.005..=0.02).contains(&w.tolerance));
                let seg = segments(p, q);
                for &[a, b2] in &p.self_collision {
                    let gap = crate::geometry::segment_distance(
                        &seg[a][0],
                        &seg[a][1],
                        &seg[b2][0],
                        &seg[b2][1],
                    ) - p.capsules[a].radius
                        - p.capsules[b2].radius;
                    assert!(
                        gap > margin,
                        "{name} task {i} wp{k}: capsules {a}, {b2} gap {gap}"
                    );
                }
                if let Some(z) = p.floor {
                    assert!(pose.translation.vector.z > z);
                    for (s, cap) in seg.iter().zip(&p.capsules) {
                        let fixed =
                            |kp: &Keypoint| matches!(kp, Keypoint::Base | Keypoint::Joint(0));
                        if !(fixed(&cap.from) && fixed(&cap.to)) {
                            assert!(
                                s[0].z.min(s[1].z) - cap.radius >= z,
                                "{} below the floor",
                                cap.name
                            );
                        }
                    }
                }
                for o in &p.obstacles {
                    let Shape::Sphere(crate::geometry::Sphere { center, radius }) = o.shape else {
                        panic!("only spheres are generated")
                    };
                    for (s, cap) in seg.iter().zip(&p.capsules) {
                        let d = point_segment_distance(&center, &s[0], &s[1]) - radius - cap.radius;
                        assert!(
                            d > o.margin,
                            "{name} task {i}: {} touches {} at wp{k}",
                            o.name,
                            cap.name
                        );
                    }
                }
            }
            assert!(p.obstacles.len() <= 2 && p.obstacles.len() == c.spheres.len());
            spheres += p.obstacles.len();
            for (w, pw) in c.windows.iter().zip(&p.orientation_windows) {
                windows += 1;
                assert!((15.0..=60.0).contains(&w.max_angle_deg));
                assert!(w.end_angle_deg <= w.max_angle_deg);
                // The target is the orientation at the window's first waypoint.
                let start = fk(&p.chain, &c.configs[w.from]).rotation;
                assert!(pw.target.angle_to(&start) < 1e-6);
                assert_eq!(pw.start, p.waypoints[w.from].node);
                assert_eq!(pw.end, p.waypoints[w.from + 1].node);
            }
            // time.max is the drawn multiple of the reference duration.
            assert!(p.time.max_duration > 0.0);
            if t.certificate.certified {
                let ratio = p.time.max_duration / t.certificate.duration;
                assert!((2.0..3.001).contains(&ratio), "{ratio}");
            }
        }
    }
    assert!(
        windows > 0 && spheres > 0,
        "{windows} windows, {spheres} spheres"
    );
}

/// A two-waypoint problem on the FR3 v2: joint 1 from −0.8 to 0.8 rad at home, no windows,
/// no obstacles.
fn swing() -> (Problem, Vec<Vec<f64>>) {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    let b = base("fr3v2_pick_place.toml");
    let mut p = b.problem.clone();
    let q = |j1: f64| vec![j1, 0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, -FRAC_PI_4];
    let configs = vec![q(-0.8), q(0.8)];
    p.waypoints.truncate(2);
    p.waypoints[1].node = p.n_nodes - 1;
    for (w, c) in p.waypoints.iter_mut().zip(&configs) {
        w.position = fk(&p.chain, c).translation.vector;
    }
    p.orientation_windows.clear();
    p.obstacles.clear();
    (p, configs)
}

#[test]
fn a_certificate_fails_on_a_path_through_an_obstacle_and_a_time_limit_too_short() {
    let (mut p, configs) = swing();
    let straight_only = PlannerSettings {
        rrt: RrtSettings {
            max_samples: 0,
            ..RrtSettings::default()
        },
        ..PlannerSettings::default()
    };
    let clear = certify_with(&p, &configs, 1, &straight_only);
    assert!(clear.certified, "{:?}", clear.reason);
    assert_eq!(clear.method(), Some(crate::planning::Method::Straight));
    // A ball where the flange passes halfway.
    let mid: Vec<f64> = configs[0]
        .iter()
        .zip(&configs[1])
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    p.obstacles = vec![Obstacle::sphere(
        "ball",
        fk(&p.chain, &mid).translation.vector,
        0.05,
    )];
    let blocked = certify_with(&p, &configs, 1, &straight_only);
    assert!(!blocked.certified);
    let reason = blocked.reason.clone().unwrap_or_default();
    assert!(
        reason.contains("segment wp0 → wp1") && reason.contains("obstacle clearance -"),
        "{reason}"
    );
    // The planner goes around it, and the certificate says by how much it clears it.
    let around = certify(&p, &configs, 1);
    assert!(around.certified, "{:?}", around.reason);
    assert_eq!(around.method(), Some(crate::planning::Method::Rrt));
    let c = around.clearance.expect("measured");
    assert!(c.obstacle >= around.settings.clearance && c.self_gap >= around.settings.clearance);
    // Independently, finer than the checker: every capsule stays off the ball all along.
    let Shape::Sphere(crate::geometry::Sphere { center, radius }) = p.obstacles[0].shape else {
        unreachable!()
    };
    for piece in around.segments[0].knots.windows(2) {
        for k in 0..=2000 {
            let s = k as f64 / 2000.0;
            let q: Vec<f64> = piece[0]
                .iter()
                .zip(&piece[1])
                .map(|(a, b)| a + s * (b - a))
                .collect();
            for (seg, cap) in segments(&p, &q).iter().zip(&p.capsules) {
                assert!(
                    point_segment_distance(&center, &seg[0], &seg[1]) - radius - cap.radius > 0.0
                );
            }
        }
    }
    // A time limit below the motion's duration is no certificate.
    let mut short = around.clone();
    p.time.max_duration = 0.5 * around.duration;
    short.judge(&p);
    assert!(!short.certified);
    assert!(short.reason.unwrap_or_default().contains("time.max"));
}

#[test]
fn a_waypoint_configuration_inside_an_obstacle_is_no_certificate() {
    let (mut p, configs) = swing();
    let end = fk(&p.chain, &configs[1]).translation.vector;
    p.obstacles = vec![Obstacle::sphere("ball", end, 0.05)];
    let cert = certify(&p, &configs, 1);
    assert!(!cert.certified);
    assert!(
        cert.reason
            .unwrap_or_default()
            .contains("the goal is not valid")
    );
}
