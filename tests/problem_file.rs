//! Problem files that resolve: `trajopt::problem` on the reference problem and on variants of it
//! (defaults, names, other ways of writing the same), with the real robot model
//! robots/fr3v2.xml. Files that must be refused are in `tests/bad_inputs.rs`.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use trajopt::dynamics::DynamicsModel;
use trajopt::problem::ScpSettings;
use trajopt::problem::{self, Keypoint, Problem, load};

mod common;

use common::{REFERENCE, edited_reference, reference_text, repo};

/// Resolves problem text as if it were a file in `problems/` (so `../robots/fr3v2.xml` is the
/// repository's model).
fn resolve(text: &str) -> (Problem, ScpSettings) {
    let path = repo("problems/edited.toml");
    let parsed = problem::parse(&path, text).unwrap_or_else(|e| panic!("{e}"));
    let model = problem::load_model(&parsed).unwrap_or_else(|e| panic!("{e}"));
    problem::resolve(&parsed, &model).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn reference_problem_resolves_to_the_example() {
    let (p, scp) = load(&repo(REFERENCE)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(p.name, "fr3v2_pick_place");
    assert_eq!(p.nq(), 7);
    assert_eq!(p.chain.ee_name(), "fr3v2_link8");
    assert_eq!(p.n_nodes, 11);
    let nodes: Vec<usize> = p.waypoints.iter().map(|w| w.node).collect();
    assert_eq!(nodes, [0, 2, 4, 6, 8, 10]);
    let names: Vec<&str> = p.waypoints.iter().map(|w| w.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "home",
            "pre_grasp",
            "grasp",
            "pre_grasp",
            "pre_place",
            "place"
        ]
    );
    let positions = [
        [0.45, 0.0, 0.55],
        [0.45, -0.25, 0.21],
        [0.45, -0.25, 0.06],
        [0.45, -0.25, 0.21],
        [0.45, 0.25, 0.21],
        [0.45, 0.25, 0.06],
    ];
    let down = UnitQuaternion::from_quaternion(Quaternion::new(0.0, 1.0, 0.0, 0.0));
    for (w, pos) in p.waypoints.iter().zip(positions) {
        assert_eq!(w.position, Vector3::from(pos));
        assert_eq!(w.tolerance, 0.01);
        assert!(w.orientation.angle_to(&down) < 1e-12);
    }
    check_windows(&p, &down);
    check_limits_and_seed(&p);
    check_collision_geometry(&p);
    assert_eq!(p.time.max_duration, 5.0);
    assert_eq!(p.time.horizon_guess, 5.0);
    assert_eq!(p.time.dilation, [1.5, 15.0]);
    let [lo, hi] = p.interval_bounds();
    assert!((lo - 0.15).abs() < 1e-15 && (hi - 1.5).abs() < 1e-15);
    assert_eq!(p.output_period, 0.01);
    assert_eq!(scp, ScpSettings::default());
}

/// The reference's orientation windows: node spans, angles, targets pointing down.
fn check_windows(p: &Problem, down: &UnitQuaternion<f64>) {
    let windows: Vec<(usize, usize, f64)> = p
        .orientation_windows
        .iter()
        .map(|w| (w.start, w.end, w.max_angle))
        .collect();
    assert_eq!(
        windows,
        [
            (2, 10, 60f64.to_radians()),
            (2, 6, 5f64.to_radians()),
            (8, 10, 5f64.to_radians())
        ]
    );
    assert!((p.orientation_windows[0].max_angle - std::f64::consts::FRAC_PI_3).abs() < 1e-15);
    for w in &p.orientation_windows {
        assert!(w.target.angle_to(down) < 1e-12);
    }
}

/// The reference's joint limits, inertia and IK seed (the `home` keyframe).
fn check_limits_and_seed(p: &Problem) {
    let l = &p.limits;
    assert_eq!(
        l.q_min,
        [-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159]
    );
    assert_eq!(
        l.q_max,
        [2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159]
    );
    assert_eq!(l.qd_max, [2.5; 7]);
    assert_eq!(l.tau_max, [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]);
    assert_eq!(
        p.dynamics.diagonal(),
        Some(&[0.10, 0.08, 0.07, 0.06, 0.03, 0.02, 0.01][..])
    );
    assert!(p.start.is_none());
    let home = [0.0, 0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, -FRAC_PI_4];
    for (s, h) in p.ik_seed.iter().zip(home) {
        assert!((s - h).abs() < 1e-12, "ik_seed {:?}", p.ik_seed);
    }
}

/// The reference's floor, obstacle, capsules and their keypoints.
fn check_collision_geometry(p: &Problem) {
    assert_eq!(p.floor, Some(0.0));
    assert_eq!(p.obstacles.len(), 1);
    assert_eq!(
        p.obstacles[0].shape,
        trajopt::geometry::Shape::Sphere(trajopt::geometry::Sphere {
            center: Vector3::new(0.45, 0.0, 0.28),
            radius: 0.055
        })
    );
    assert_eq!(p.obstacles[0].margin, 0.0);
    use Keypoint::{Base, Ee, Joint as J};
    let capsules: Vec<(Keypoint, Keypoint, f64)> = p
        .capsules
        .iter()
        .map(|c| (c.from, c.to, c.radius))
        .collect();
    assert_eq!(
        capsules,
        [
            (Base, J(0), 0.065),
            (J(0), J(1), 0.055),
            (J(1), J(2), 0.052),
            (J(2), J(3), 0.048),
            (J(3), J(4), 0.042),
            (J(4), J(5), 0.038),
            (J(5), J(6), 0.035),
            (J(6), Ee, 0.032),
        ]
    );
    // The keypoints are the example's joint anchors at q = 0 (_joint_zero_pos).
    let anchors = [
        [0.0, 0.0, 0.333],
        [0.0, 0.0, 0.333],
        [0.0, 0.0, 0.649],
        [0.0825, 0.0, 0.649],
        [0.0, 0.0, 1.033],
        [0.0, 0.0, 1.033],
        [0.088, 0.0, 1.033],
    ];
    for (j, a) in p.chain.joints().iter().zip(anchors) {
        assert!(
            (j.anchor_home - Vector3::from(a)).norm() < 1e-6,
            "{}: {}",
            j.name,
            j.anchor_home
        );
    }
}

#[test]
fn self_collision_skips_adjacent_excluded_and_touching_pairs() {
    let (p, _) = resolve(&reference_text());
    // 8 capsules: 28 pairs, 7 adjacent, 3 touching in the home pose (link0–link2,
    // link2–link4, link4–link6 around coincident anchors).
    assert_eq!(p.self_collision.len(), 18);
    assert_eq!(p.self_collision_skipped.len(), 10);
    assert!(p.self_collision.contains(&[0, 7]) && !p.self_collision.contains(&[0, 2]));
    let (p, _) = resolve(&edited_reference(
        0,
        "enabled = true",
        "exclude = [[\"link7\", \"link0\"]]",
    ));
    assert_eq!(p.self_collision.len(), 17);
    assert!(
        p.self_collision_skipped
            .iter()
            .any(|(pair, why)| *pair == [0, 7] && why.contains("excluded"))
    );
    let (p, _) = resolve(&edited_reference(0, "enabled = true", "enabled = false"));
    assert!(p.self_collision.is_empty());
}

#[test]
fn defaults_apply() {
    let text = reference_text()
        .replace("name = \"fr3v2_pick_place\"\n", "")
        .replace("ik_seed = \"home\"", "")
        .replace("tau_max = \"model\"", "")
        .replace("dilation = [1.5, 15.0]", "")
        .replace("guess = 5.0", "");
    let text = &text[..text.find("[output]").expect("an [output] table")];
    let (p, scp) = resolve(text);
    assert_eq!(p.name, "edited");
    assert_eq!(p.time.horizon_guess, 5.0);
    // [0.02, 3] · guess: a lower bound that does not pin the final time (issue 11).
    assert_eq!(p.time.dilation, [0.1, 15.0]);
    assert_eq!(p.limits.tau_max, [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]);
    assert_eq!(p.output_period, 0.01);
    assert_eq!(scp, ScpSettings::default());
    // Zeros clipped into the limits: joints 4 and 6 exclude 0.
    assert_eq!(p.ik_seed, [0.0, 0.0, 0.0, -0.1518, 0.0, 0.5445, 0.0]);
}

#[test]
fn model_ranges_are_the_default_limits_and_windows_take_names() {
    let text = reference_text()
        .replace("q_min = [", "# q_min = [")
        .replace("q_max = [", "# q_max = [")
        .replace("from = 4 ", "from = \"pre_place\" ")
        .replace("to = 5 ", "to = \"place\" ");
    let (p, _) = resolve(&text);
    assert_eq!(p.limits.q_min[1], -1.8361);
    assert_eq!(p.limits.q_max[5], 4.6216);
    assert_eq!(p.orientation_windows[2].start, 8);
    assert_eq!(p.orientation_windows[0].end, 10);
}

#[test]
fn nodes_may_be_given_as_a_total() {
    let (p, _) = resolve(&edited_reference(0, "nodes_per_segment = 2", "nodes = 16"));
    assert_eq!(p.n_nodes, 16);
    assert_eq!(p.waypoints[5].node, 15);
    let both = edited_reference(
        0,
        "nodes_per_segment = 2",
        "nodes_per_segment = 2\nnodes = 11",
    );
    assert_eq!(resolve(&both).0.n_nodes, 11);
}

#[test]
fn keypoints_may_name_chain_joints_and_quaternions_are_normalised() {
    let (p, _) = resolve(&edited_reference(
        0,
        "to = \"joint1\"",
        "to = \"fr3v2_joint1\"",
    ));
    assert_eq!(p.capsules[0].to, Keypoint::Joint(0));
    let (p, _) = resolve(&edited_reference(
        0,
        "[0.0, 1.0, 0.0, 0.0]",
        "[0.0, 2.0, 0.0, 0.0]",
    ));
    assert!((p.waypoints[0].orientation.quaternion().norm() - 1.0).abs() < 1e-15);
}
