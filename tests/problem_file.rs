//! Problem files end to end: `trajopt::problem::load` on the reference problem and on bad files,
//! with the real robot model robots/fr3v2.xml.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use trajopt::problem::{Keypoint, ProblemError, load};
use trajopt::scp::ScpSettings;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn reference_text() -> String {
    std::fs::read_to_string(repo("problems/fr3v2_pick_place.toml")).unwrap()
}

/// The reference file with the `nth` (0-based) occurrence of `from` replaced by `to`, and its
/// robot model given by absolute path, written to a temporary directory as `name`.
fn write_edited(
    dir: &tempfile::TempDir,
    name: &str,
    nth: usize,
    from: &str,
    to: &str,
) -> (PathBuf, String) {
    let text = reference_text().replace(
        "\"../robots/fr3v2.xml\"",
        &format!("{:?}", repo("robots/fr3v2.xml").display().to_string()),
    );
    let (i, _) = text.match_indices(from).nth(nth).expect("text to edit");
    let text = format!("{}{}{}", &text[..i], to, &text[i + from.len()..]);
    let path = dir.path().join(name);
    std::fs::write(&path, &text).unwrap();
    (path, text)
}

fn line_of(text: &str, needle: &str) -> u32 {
    let i = text.find(needle).expect("needle");
    text[..i].matches('\n').count() as u32 + 1
}

/// Loads `path`, expects an error naming the file, `key` and `line`, containing `message`.
fn rejects(path: &Path, key: &str, message: &str, line: u32) -> ProblemError {
    let e = load(path).expect_err("the file should be rejected");
    let shown = e.to_string();
    let file = path.file_name().unwrap().to_str().unwrap();
    assert!(
        shown.contains(file),
        "{shown}\n  lacks the file name {file}"
    );
    assert!(
        shown.contains(&format!(":{line}:")),
        "{shown}\n  lacks line {line}"
    );
    assert!(
        shown.contains(&format!("{key}: ")),
        "{shown}\n  lacks the key {key}"
    );
    assert!(shown.contains(message), "{shown}\n  lacks: {message}");
    assert_eq!(e.key.as_deref(), Some(key));
    e
}

#[test]
fn reference_problem_resolves_to_the_example() {
    let (p, scp) = load(&repo("problems/fr3v2_pick_place.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(p.name, "fr3v2_pick_place");
    assert_eq!(p.nq(), 7);
    assert_eq!(p.chain.ee_name(), "fr3v2_link8");
    assert_eq!(p.n_nodes, 11);
    let nodes: Vec<usize> = p.waypoints.iter().map(|w| w.node).collect();
    assert_eq!(nodes, [0, 2, 4, 6, 8, 10]);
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
    for w in &p.orientation_windows {
        assert!(w.target.angle_to(&down) < 1e-12);
    }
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
    assert_eq!(p.inertia, [0.10, 0.08, 0.07, 0.06, 0.03, 0.02, 0.01]);
    assert!(p.start.is_none());
    let home = [0.0, 0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, -FRAC_PI_4];
    for (s, h) in p.ik_seed.iter().zip(home) {
        assert!((s - h).abs() < 1e-12, "ik_seed {:?}", p.ik_seed);
    }
    assert_eq!(p.floor, Some(0.0));
    assert_eq!(p.obstacles.len(), 1);
    assert_eq!(
        p.obstacles[0].shape,
        trajopt::problem::Shape::Sphere(trajopt::geometry::Sphere {
            center: Vector3::new(0.45, 0.0, 0.28),
            radius: 0.055
        })
    );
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
    assert_eq!(p.time.max_duration, 5.0);
    assert_eq!(p.time.horizon_guess, 5.0);
    assert_eq!(p.time.dilation, [1.5, 15.0]);
    let [lo, hi] = p.interval_bounds();
    assert!((lo - 0.15).abs() < 1e-15 && (hi - 1.5).abs() < 1e-15);
    assert_eq!(p.output_period, 0.01);
    assert_eq!(scp, ScpSettings::default());
}

#[test]
fn unknown_key() {
    let dir = tempfile::tempdir().unwrap();
    let (path, text) = write_edited(&dir, "typo.toml", 2, "tolerance = 0.01", "toleranse = 0.01");
    let e = rejects(
        &path,
        "waypoints[2].toleranse",
        "unknown key",
        line_of(&text, "toleranse"),
    );
    assert!(e.hint.unwrap().contains("did you mean `tolerance`?"));
}

#[test]
fn wrong_type() {
    let dir = tempfile::tempdir().unwrap();
    let (path, text) = write_edited(&dir, "type.toml", 0, "radius = 0.055", "radius = \"big\"");
    rejects(
        &path,
        "obstacles[0].radius",
        "invalid type",
        line_of(&text, "\"big\""),
    );
}

#[test]
fn missing_robot_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = reference_text();
    let path = dir.path().join("no_robot.toml");
    std::fs::write(&path, &text).unwrap();
    let e = rejects(
        &path,
        "robot.model",
        "cannot use the robot model",
        line_of(&text, "model ="),
    );
    assert!(e.message.contains("fr3v2.xml"), "{e}");
}

#[test]
fn negative_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let (path, text) = write_edited(&dir, "tol.toml", 2, "tolerance = 0.01", "tolerance = -0.01");
    rejects(
        &path,
        "waypoints[2].tolerance",
        "must be > 0 (got -0.01)",
        line_of(&text, "-0.01"),
    );
}

#[test]
fn waypoint_count_vs_nodes_mismatch() {
    let dir = tempfile::tempdir().unwrap();
    let (path, text) = write_edited(&dir, "grid.toml", 0, "nodes_per_segment = 2", "nodes = 12");
    let e = rejects(
        &path,
        "grid.nodes",
        "waypoint count vs nodes mismatch",
        line_of(&text, "nodes = 12"),
    );
    assert!(e.hint.unwrap().contains("nodes = 11 or 16"));
}

#[test]
fn nan_value() {
    let dir = tempfile::tempdir().unwrap();
    let (path, text) = write_edited(&dir, "nan.toml", 0, "radius = 0.055", "radius = nan");
    rejects(
        &path,
        "obstacles[0].radius",
        "`nan` is not allowed",
        line_of(&text, "= nan"),
    );
}

#[test]
fn window_out_of_range() {
    let dir = tempfile::tempdir().unwrap();
    let (path, text) = write_edited(&dir, "window.toml", 0, "to = 5 ", "to = 6 ");
    rejects(
        &path,
        "orientation_windows[0].to",
        "out of range",
        line_of(&text, "to = 6"),
    );
}

#[test]
fn impossible_time_limits() {
    let dir = tempfile::tempdir().unwrap();
    let (path, text) = write_edited(
        &dir,
        "time.toml",
        0,
        "dilation = [1.5, 15.0]",
        "dilation = [6.0, 15.0]",
    );
    rejects(
        &path,
        "time.dilation",
        "impossible limits",
        line_of(&text, "dilation = [6.0"),
    );
}
