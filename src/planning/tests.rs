//! Tests of the planner on the reference FR3 v2 problem and on a mixed prismatic/revolute arm.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::*;
use crate::kinematics::{Chain, Frames};
use crate::model::{Body, Joint, JointKind, ModelFormat, RobotModel};
use crate::problem::{Keypoint, LinkCapsule, Obstacle};

fn reference() -> Problem {
    crate::problem::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/problems/fr3v2_pick_place.toml"
    )))
    .unwrap_or_else(|e| panic!("{e}"))
    .0
}

/// The FR3 v2 at home with joint 1 at `j1`.
fn home_turned(j1: f64) -> Vec<f64> {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    vec![j1, 0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, -FRAC_PI_4]
}

/// The reference problem with one ball where the end-effector is halfway along the straight
/// path from joint 1 at −0.8 rad to +0.8 rad, so that the straight path runs into it.
fn blocked() -> (Problem, Vec<f64>, Vec<f64>) {
    let mut p = reference();
    let (qa, qb) = (home_turned(-0.8), home_turned(0.8));
    let mid = crate::kinematics::fk(&p.chain, &home_turned(0.0));
    p.obstacles = vec![Obstacle::sphere("ball", mid.translation.vector, 0.06)];
    p.orientation_windows.clear();
    (p, qa, qb)
}

fn body(
    name: &str,
    parent: usize,
    offset: Vector3<f64>,
    joint: Option<(JointKind, Vector3<f64>)>,
) -> Body {
    Body {
        name: name.into(),
        parent: Some(parent),
        parent_from_body: Isometry3::from_parts(
            Translation3::from(offset),
            UnitQuaternion::identity(),
        ),
        joints: joint
            .map(|(kind, axis)| Joint {
                name: format!("{name}_joint"),
                kind,
                axis: Unit::new_normalize(axis),
                anchor: Vector3::zeros(),
                reference: 0.0,
                limits: None,
                effort: None,
                velocity: None,
                damping: 0.0,
                armature: 0.0,
                mimic: None,
                line: None,
            })
            .into_iter()
            .collect(),
        inertial: None,
        geoms: vec![],
        sites: vec![],
        line: None,
    }
}

/// A slide along x, a turn about z, a slide along z, a turn about y and a tip: the density
/// bound's prismatic terms all matter here.
fn mixed_arm() -> Problem {
    let world = Body {
        parent: None,
        parent_from_body: Isometry3::identity(),
        ..body("world", 0, Vector3::zeros(), None)
    };
    let (rev, pri) = (JointKind::Revolute, JointKind::Prismatic);
    let bodies = vec![
        world,
        body(
            "carriage",
            0,
            Vector3::new(0.0, 0.0, 0.2),
            Some((pri, Vector3::x())),
        ),
        body(
            "turret",
            1,
            Vector3::new(0.1, 0.0, 0.1),
            Some((rev, Vector3::z())),
        ),
        body(
            "mast",
            2,
            Vector3::new(0.3, 0.0, 0.0),
            Some((pri, Vector3::z())),
        ),
        body(
            "arm",
            3,
            Vector3::new(0.0, 0.1, 0.2),
            Some((rev, Vector3::y())),
        ),
        body("tip", 4, Vector3::new(0.4, 0.0, 0.0), None),
    ];
    let model = RobotModel {
        name: "mixed".into(),
        format: ModelFormat::Mjcf,
        source: "mixed.xml".into(),
        bodies,
        keyframes: vec![],
    };
    let chain = Chain::from_model(&model, None).expect("mixed chain");
    let mut p = reference();
    p.chain = chain;
    p.limits.q_min = vec![-0.5, -3.0, -0.3, -2.0];
    p.limits.q_max = vec![0.5, 3.0, 0.4, 2.0];
    p.limits.qd_max = vec![1.0; 4];
    p.limits.tau_max = vec![10.0; 4];
    p.inertia = vec![1.0; 4];
    let cap = |from, to| LinkCapsule {
        name: String::new(),
        from,
        to,
        radius: 0.02,
    };
    p.capsules = vec![
        cap(Keypoint::Base, Keypoint::Joint(0)),
        cap(Keypoint::Joint(1), Keypoint::Joint(2)),
        cap(Keypoint::Joint(2), Keypoint::Joint(3)),
        cap(Keypoint::Joint(3), Keypoint::Ee),
    ];
    p.self_collision.clear();
    p.obstacles.clear();
    p.orientation_windows.clear();
    p.floor = None;
    p
}

/// Every capsule keypoint and the end-effector, in world coordinates at `q`.
fn points(p: &Problem, q: &[f64]) -> (Vec<Vector3<f64>>, UnitQuaternion<f64>) {
    let frames = Frames::new(&p.chain, q);
    let mut out = Vec::new();
    for c in &p.capsules {
        out.push(c.from.position(&frames));
        out.push(c.to.position(&frames));
    }
    out.push(frames.ee.translation.vector);
    (out, frames.ee.rotation)
}

fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

fn random_config(p: &Problem, rng: &mut Rng) -> Vec<f64> {
    (0..p.nq())
        .map(|j| rng.range(p.limits.q_min[j], p.limits.q_max[j]))
        .collect()
}

#[test]
fn the_density_bound_limits_every_point_motion_between_checks() {
    for p in [reference(), mixed_arm()] {
        let checker = Checker::new(&p, CheckSettings::default());
        let s = CheckSettings::default();
        let mut rng = Rng::new(3);
        let mut tightest: f64 = 0.0;
        for _ in 0..40 {
            let (qa, qb) = (random_config(&p, &mut rng), random_config(&p, &mut rng));
            let n = checker.samples(&qa, &qb).expect("checkable");
            // Between check k and k + 1, measured on a grid 16 times finer: how far each point
            // gets from where it was at check k (the chord bounds nothing; the arc is what the
            // bound covers, and the chord from the start of the step is at most the arc).
            let fine = 16;
            for k in (0..n).step_by((n / 25).max(1)) {
                let (p0, r0) = points(&p, &lerp(&qa, &qb, k as f64 / n as f64));
                for i in 1..=fine {
                    let u = (k as f64 + i as f64 / fine as f64) / n as f64;
                    let (pi, ri) = points(&p, &lerp(&qa, &qb, u));
                    for (x0, xi) in p0.iter().zip(&pi) {
                        let moved = (xi - x0).norm();
                        assert!(moved <= s.step * (1.0 + 1e-9), "{moved} > {}", s.step);
                        tightest = tightest.max(moved / s.step);
                    }
                    assert!(r0.angle_to(&ri) <= s.angle_step * (1.0 + 1e-9));
                }
            }
        }
        // The bound is not vacuous: somewhere a point moves at least a fifth of a step.
        assert!(
            tightest > 0.2,
            "{} joints: the bound is far too loose ({tightest})",
            p.nq()
        );
    }
}

#[test]
fn the_density_bound_matches_a_hand_computed_case() {
    // The mixed arm turning joint 2 (about z, anchor (0.1, 0, 0.3)) alone: the tip at home is
    // (0.5, 0.1, 0.5), the chain of anchors gives H = |a3 − a2| + max|q3| + |tip − a3| with
    // a3 = (0.4, 0, 0.3) and a4 = (0.4, 0.1, 0.5) on the way: 0.3 + 0.4 + 0.2236 + 0.4.
    let p = mixed_arm();
    let bound = MotionBound::new(&p);
    let qa = [0.0, 0.0, 0.0, 0.0];
    let qb = [0.0, 1.0, 0.0, 0.0];
    let expected = 0.3 + 0.4 + (0.1f64.powi(2) + 0.2f64.powi(2)).sqrt() + 0.4;
    assert!((bound.point_motion(&qa, &qb) - expected).abs() < 1e-12);
    assert!((bound.rotation(&qa, &qb) - 1.0).abs() < 1e-12);
    // A slide moves every later point by exactly its travel, and turns nothing.
    let qc = [0.25, 0.0, 0.0, 0.0];
    assert!((bound.point_motion(&qa, &qc) - 0.25).abs() < 1e-12);
    assert_eq!(bound.rotation(&qa, &qc), 0.0);
}

#[test]
fn a_path_through_an_obstacle_fails_and_its_clearance_says_by_how_much() {
    let (p, qa, qb) = blocked();
    let mut checker = Checker::new(&p, CheckSettings::default());
    assert!(checker.valid(&qa) && checker.valid(&qb));
    assert!(!checker.segment_valid(&qa, &qb));
    let c = checker.segment_clearance(&qa, &qb).expect("checkable");
    // The end-effector's capsule passes through the ball's centre: deeper than its radius.
    assert!(c.obstacle < -0.06, "{}", c.obstacle);
    assert_eq!(c.nearest_obstacle, Some(0));
    // The same path is valid once the ball is gone.
    let mut free = p.clone();
    free.obstacles.clear();
    assert!(Checker::new(&free, CheckSettings::default()).segment_valid(&qa, &qb));
}

#[test]
fn rrt_connect_routes_around_a_blocked_straight_path() {
    let (p, qa, qb) = blocked();
    let settings = PlannerSettings::default();
    let plan = connect(&p, 0, &qa, &qb, &settings).expect("a path around the ball");
    assert_eq!(plan.method, Method::Rrt);
    assert_eq!(plan.path.first(), Some(&qa));
    assert_eq!(plan.path.last(), Some(&qb));
    assert!(plan.path.len() >= 3);
    // Independently of the checker's density: every piece sampled at 0.2 mm of point motion
    // keeps the ball clear.
    let ball = crate::problem::Shape::Sphere(crate::geometry::Sphere {
        center: match &p.obstacles[0].shape {
            crate::problem::Shape::Sphere(s) => s.center,
            _ => unreachable!(),
        },
        radius: 0.06,
    });
    let bound = MotionBound::new(&p);
    for w in plan.path.windows(2) {
        let n = (bound.point_motion(&w[0], &w[1]) / 2e-4).ceil() as usize;
        for k in 0..=n {
            let q = lerp(&w[0], &w[1], k as f64 / n as f64);
            let frames = Frames::new(&p.chain, &q);
            for c in &p.capsules {
                let (a, b) = (c.from.position(&frames), c.to.position(&frames));
                let d = crate::geometry::segment_shape_signed_distance(&a, &b, &ball) - c.radius;
                assert!(d > 0.0, "capsule {} is {d} m from the ball", c.name);
            }
            for (j, v) in q.iter().enumerate() {
                assert!(*v >= p.limits.q_min[j] && *v <= p.limits.q_max[j]);
            }
        }
    }
    // Shortcutting left a path far shorter than the RRT's wanderings would be.
    assert!(path_length(&plan.path) < 4.0 * path_length(&[qa.clone(), qb.clone()]));
}

#[test]
fn plans_are_deterministic_for_a_seed() {
    let (p, qa, qb) = blocked();
    let settings = PlannerSettings::default();
    let one = connect(&p, 0, &qa, &qb, &settings).expect("path");
    let two = connect(&p, 0, &qa, &qb, &settings).expect("path");
    assert_eq!(one, two);
    let other = connect(
        &p,
        0,
        &qa,
        &qb,
        &PlannerSettings {
            seed: 99,
            ..settings
        },
    )
    .expect("path");
    assert_ne!(one.path, other.path);
}

#[test]
fn a_clear_straight_path_is_returned_as_is_and_invalid_ends_are_named() {
    let mut p = reference();
    p.obstacles.clear();
    p.orientation_windows.clear();
    let (qa, qb) = (home_turned(-0.3), home_turned(0.3));
    let plan = connect(&p, 0, &qa, &qb, &PlannerSettings::default()).expect("straight");
    assert_eq!(plan.method, Method::Straight);
    assert_eq!(plan.path, vec![qa.clone(), qb.clone()]);
    let mut outside = qb.clone();
    outside[3] = 0.0; // above q_max = −0.1518
    assert!(matches!(
        connect(&p, 0, &qa, &outside, &PlannerSettings::default()),
        Err(PlanError::InvalidGoal(c)) if c.limits < 0.0
    ));
}

#[test]
fn orientation_windows_of_the_segment_are_enforced() {
    // Waypoint segment 1 → 2 of the reference lies in the 5° "grasp" window: turning joint 7
    // by 0.5 rad leaves it.
    let mut p = reference();
    p.obstacles.clear();
    let checker = Checker::for_segment(&p, 1, CheckSettings::default());
    let names: Vec<&str> = checker
        .windows()
        .iter()
        .map(|&k| p.orientation_windows[k].name.as_str())
        .collect();
    assert_eq!(names, ["transit", "grasp"]);
    assert!(
        Checker::for_segment(&p, 0, CheckSettings::default())
            .windows()
            .is_empty()
    );
    // The home pose with joint 7 at 0 has the flange pointing straight down, x forward: the
    // windows' target.
    let mut checker = checker;
    let mut down = home_turned(0.0);
    down[6] = 0.0;
    assert!(checker.clearance(&down).window > 0.05);
    let mut turned = down.clone();
    turned[5] += 0.5;
    assert!(checker.clearance(&turned).window < 0.0);
    assert!(!checker.segment_valid(&down, &turned));
}

#[test]
fn the_time_scaling_meets_the_limits_with_one_of_them_active() {
    let p = reference();
    let (qa, qb) = (home_turned(-1.0), home_turned(0.4));
    let mut qb = qb;
    qb[6] += 2.0;
    let t = timing::piece_duration(&p, &qa, &qb);
    let (mut v_ratio, mut tau_ratio): (f64, f64) = (0.0, 0.0);
    for k in 0..=1000 {
        let time = t * k as f64 / 1000.0;
        let (q, qd, tau) = timing::piece_state(&p, &qa, &qb, t, time);
        for j in 0..p.nq() {
            v_ratio = v_ratio.max(qd[j].abs() / p.limits.qd_max[j]);
            tau_ratio = tau_ratio.max(tau[j].abs() / p.limits.tau_max[j]);
            // q̇ is the derivative of q (central differences).
            let fd = crate::testing::derivative(
                |s| timing::piece_state(&p, &qa, &qb, t, s).0[j],
                time.clamp(1e-4, t - 1e-4),
                1e-6,
            );
            let (_, qd_at, _) = timing::piece_state(&p, &qa, &qb, t, time.clamp(1e-4, t - 1e-4));
            crate::testing::assert_close(qd_at[j], fd, 1e-6, 1e-8, || format!("q̇{j}"));
        }
        if k == 0 || k == 1000 {
            assert!(qd.iter().all(|v| v.abs() < 1e-12), "at rest at both ends");
            let end = if k == 0 { &qa } else { &qb };
            assert!(q.iter().zip(end).all(|(a, b)| (a - b).abs() < 1e-12));
        }
    }
    assert!(v_ratio <= 1.0 + 1e-12 && tau_ratio <= 1.0 + 1e-9);
    assert!(
        (v_ratio.max(tau_ratio) - 1.0).abs() < 1e-6,
        "{v_ratio} {tau_ratio}"
    );
}
