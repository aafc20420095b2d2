//! The page without a browser: its slots, its data against the run, and what it must not hold.
//! (The browser test in tests/browser/ checks what it draws.)

use std::path::Path;

use nalgebra::Vector3;
use serde_json::Value;

use super::encode::decode;
use super::*;
use crate::geometry::Shape;
use crate::output::Timings;
use crate::problem::{Obstacle, ScpSettings};
use crate::scp::{IterationRecord, ScpStatus, Solution};
use crate::verify::{rollout, test_problem, verify};

/// Renders the page of the passing test case with `edit` applied to its problem.
fn page_of(
    edit: impl FnOnce(&mut crate::problem::Problem),
) -> (
    String,
    crate::problem::Problem,
    crate::verify::DenseTrajectory,
) {
    let (mut problem, nodes) = test_problem::passing_case();
    edit(&mut problem);
    let dense = rollout(&problem, &nodes);
    let verification = verify(&problem, &nodes, &dense);
    let solution = Solution {
        status: ScpStatus::Converged,
        nodes,
        iterations: vec![IterationRecord::default(); 4],
        ms_initial_guess: 0.0,
        starts: Vec::new(),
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
    let bytes = trajectory_html(&report).unwrap();
    assert_eq!(
        bytes,
        trajectory_html(&report).unwrap(),
        "the same report gives the same bytes"
    );
    (String::from_utf8(bytes).unwrap(), problem, dense)
}

/// The JSON of the data block.
fn data_of(page: &str) -> Value {
    let open = r#"<script type="application/json" id="trajopt-data">"#;
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

fn every_shape(problem: &mut crate::problem::Problem) {
    problem.obstacles = vec![
        Obstacle::sphere("ball", Vector3::new(-1.0, -1.0, 0.3), 0.1),
        Obstacle {
            name: "rod".into(),
            shape: Shape::Capsule(crate::geometry::Capsule {
                a: Vector3::new(-1.0, 1.0, 0.0),
                b: Vector3::new(-1.0, 1.0, 0.5),
                radius: 0.05,
            }),
            margin: 0.01,
        },
        Obstacle {
            name: "crate".into(),
            shape: Shape::Box(crate::geometry::Cuboid {
                center: Vector3::new(1.5, 1.5, 0.2),
                half_extents: Vector3::new(0.1, 0.2, 0.2),
                rotation: nalgebra::Rotation3::from_euler_angles(0.0, 0.0, 0.4),
            }),
            margin: 0.0,
        },
        Obstacle {
            name: "wall".into(),
            shape: Shape::HalfSpace(crate::geometry::HalfSpace {
                point: Vector3::new(-2.0, 0.0, 0.0),
                normal: Vector3::new(1.0, 0.0, 0.0),
            }),
            margin: 0.0,
        },
    ];
}

#[test]
fn the_page_holds_every_part_of_the_run_in_its_counts() {
    let (page, problem, dense) = page_of(every_shape);
    let data = data_of(&page);
    assert_eq!(data["format"], FORMAT);
    assert_eq!(data["run"]["problem"], "planar_test");
    assert_eq!(data["run"]["verified"], true);
    assert_eq!(data["run"]["iterations"], 4);
    let len = |key: &str| data[key].as_array().map_or(0, Vec::len);
    assert_eq!(len("capsules"), problem.capsules.len());
    assert_eq!(len("obstacles"), 4);
    assert_eq!(len("waypoints"), problem.waypoints.len());
    assert_eq!(len("windows"), problem.orientation_windows.len());
    assert_eq!(len("joints"), problem.nq());
    assert_eq!(len("meshes"), 0);
    let shapes: Vec<&str> = data["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["shape"].as_str().unwrap())
        .collect();
    assert_eq!(shapes, ["sphere", "capsule", "box", "half_space"]);
    let solids = |k: usize| data["obstacles"][k]["primitives"].as_array().unwrap().len();
    assert_eq!((solids(0), solids(1), solids(2), solids(3)), (1, 3, 1, 1));
    // Every check of summary.json, with its unit.
    let checks = data["checks"].as_array().unwrap();
    assert_eq!(
        checks.len(),
        verify(&problem, &test_problem::passing_case().1, &dense)
            .checks
            .len()
    );
    let unit = |name: &str| {
        checks
            .iter()
            .find(|c| c["name"] == name)
            .map(|c| c["unit"].clone())
    };
    assert_eq!(unit("torque"), Some("N·m or N".into()));
    assert_eq!(unit("obstacle:wall"), Some("m".into()));
    assert_eq!(unit("orientation:level"), Some("°".into()));
    assert_eq!(data["floor"], 0.0);
    // Per-sample arrays, one row per sample of trajectory.csv.
    let frames = &data["frames"];
    let n = dense.time.len();
    assert_eq!(frames["count"], n);
    let length = |key: &str| frames[key]["length"].as_u64().unwrap() as usize;
    assert_eq!(length("capsules"), 6 * problem.capsules.len() * n);
    assert_eq!(length("clearance"), 4 * n);
    assert_eq!(length("qd_fraction"), problem.nq() * n);
    assert_eq!(data["nodes"]["time"]["length"], dense.node_time.len());
}

#[test]
fn end_effector_positions_and_times_are_trajectory_csv_to_the_bit() {
    let (page, _, dense) = page_of(|_| {});
    let frames = &data_of(&page)["frames"];
    assert_eq!(frames["time"]["type"], "f64");
    assert_eq!(decode(&frames["time"]).unwrap(), dense.time);
    let ee = decode(&frames["ee"]).unwrap();
    let csv = crate::output::csv::trajectory_csv(&test_problem::chain(), &dense);
    for (i, line) in csv.lines().skip(1).enumerate() {
        let fields: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        let csv_ee = &fields[fields.len() - 7..fields.len() - 4];
        assert_eq!(&ee[3 * i..3 * i + 3], csv_ee, "sample {i}");
    }
}

#[test]
fn capsule_ends_are_the_keypoints_to_f32_precision() {
    let (page, problem, dense) = page_of(|_| {});
    let ends = decode(&data_of(&page)["frames"]["capsules"]).unwrap();
    let chain = &problem.chain;
    let nc = problem.capsules.len();
    for (i, q) in dense.q.iter().enumerate() {
        let frames = crate::kinematics::Frames::new(chain, q);
        for (c, capsule) in problem.capsules.iter().enumerate() {
            for (k, key) in [capsule.from, capsule.to].iter().enumerate() {
                let p = key.position(&frames);
                let o = (i * nc + c) * 6 + 3 * k;
                let page_p = Vector3::new(ends[o], ends[o + 1], ends[o + 2]);
                assert!((page_p - p).norm() < 1e-6, "sample {i} capsule {c}");
            }
        }
    }
}

#[test]
fn nothing_in_the_page_can_reach_the_network() {
    let (page, _, _) = page_of(every_shape);
    let lower = page.to_ascii_lowercase();
    for needle in [
        "http:",
        "https:",
        "//cdn",
        "src=",
        "href=",
        "<link",
        "@import",
        "url(",
        "fetch(",
        "xmlhttprequest",
        "import(",
        "websocket",
        "eventsource",
        "sendbeacon",
        "<iframe",
        "<img",
    ] {
        assert!(!lower.contains(needle), "the page contains '{needle}'");
    }
    // The viewer's own sources, too (a URL in a comment would still be a URL in the file).
    for (name, source) in SCRIPTS {
        assert!(
            !source.to_ascii_lowercase().contains("http"),
            "{name} names a URL"
        );
    }
}

#[test]
fn no_text_of_the_problem_can_close_the_data_block() {
    let (page, _, _) = page_of(|p| {
        p.name = "</script><script>alert(1)</script> & \"more\"".into();
        p.waypoints[0].name = "<!-- </SCRIPT".into();
    });
    // One data block and one script block, closed where the template closes them.
    assert_eq!(page.matches("</script>").count(), 2);
    assert!(!page.to_ascii_lowercase().contains("<!--"));
    let data = data_of(&page);
    assert_eq!(
        data["run"]["problem"],
        "</script><script>alert(1)</script> & \"more\""
    );
    assert_eq!(data["waypoints"][0]["name"], "<!-- </SCRIPT");
    assert!(page.contains("<title>&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;more&quot; — trajopt</title>"));
}

#[test]
fn the_viewer_sources_stay_inside_their_script_and_style_blocks() {
    for (name, source) in SCRIPTS {
        assert!(!source.to_ascii_lowercase().contains("</script"), "{name}");
        assert!(!source.contains("{{"), "{name} holds a template slot");
    }
    assert!(!STYLE.to_ascii_lowercase().contains("</style"));
    for slot in ["{{title}}", "{{style}}", "{{data}}", "{{script}}"] {
        assert_eq!(PAGE.matches(slot).count(), 1, "{slot}");
    }
}

#[test]
fn slots_are_filled_once_and_inserted_text_is_left_alone() {
    let filled = fill("a{{x}}b{{y}}c{{z}}", &[("x", "{{y}}"), ("y", "Y")]);
    assert_eq!(filled, "a{{y}}bYc{{z}}");
    assert_eq!(fill("no slots {{", &[]), "no slots {{");
    assert_eq!(
        escape_html("<a href=\"x\">&"),
        "&lt;a href=&quot;x&quot;&gt;&amp;"
    );
}

#[test]
fn link_meshes_are_embedded_with_their_links() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/capsules");
    let model = crate::model::load(&dir.join("mesh_arm.xml")).expect("test model");
    let chain = crate::kinematics::Chain::from_model(&model, Some("tcp")).expect("chain");
    let meshes = crate::kinematics::link_meshes(&model, &chain);
    let set = meshes::embed(&meshes, &chain);
    let (mut problem, _) = test_problem::passing_case();
    problem.chain = chain;
    problem.capsules.clear();
    problem.obstacles.clear();
    problem.waypoints.clear();
    problem.orientation_windows.clear();
    problem.limits.qd_max = vec![1.0; 3];
    problem.limits.tau_max = vec![1.0; 3];
    let dense = crate::verify::DenseTrajectory {
        time: vec![0.0, 0.5],
        q: vec![vec![0.0; 3], vec![0.3, -0.2, 0.1]],
        qd: vec![vec![0.0; 3]; 2],
        qdd: vec![vec![0.0; 3]; 2],
        tau: vec![vec![0.0; 3]; 2],
        ee: vec![
            crate::kinematics::fk(&problem.chain, &[0.0; 3]),
            crate::kinematics::fk(&problem.chain, &[0.3, -0.2, 0.1]),
        ],
        node_time: vec![0.0, 0.5],
        node_q: vec![vec![0.0; 3], vec![0.3, -0.2, 0.1]],
        node_qd: vec![vec![0.0; 3]; 2],
    };
    let s = frames::samples(&problem, &dense, &set.links);
    // Per sample one pose per mesh link: the PoE link pose.
    assert_eq!(s.links.len(), 2 * 7 * set.links.len());
    let frames1 = crate::kinematics::Frames::new(&problem.chain, &dense.q[1]);
    for (slot, &l) in set.links.iter().enumerate() {
        let pose = frames1.link_pose(&problem.chain, l);
        let o = (set.links.len() + slot) * 7;
        let p = Vector3::new(s.links[o], s.links[o + 1], s.links[o + 2]);
        assert!((p - pose.translation.vector).norm() < 1e-12);
    }
    let json = set.meshes[1].to_json();
    assert_eq!(json["indices"]["type"], "u16");
    assert_eq!(json["link"], 1);
    assert_eq!(
        json["positions"]["length"].as_u64(),
        Some(3 * set.meshes[1].vertices() as u64)
    );
}
