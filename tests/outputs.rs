//! `trajopt solve` outputs for viewers: `trajectory.mcap` read back with the `mcap` crate (schemas,
//! channels, message counts, log times, decoded messages against trajectory.csv, metadata,
//! byte-identical reruns) and the SVG plots; `--no-mcap` / `--no-plots` leave them out.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use foxglove::Decode;
use foxglove::messages::{FrameTransforms, JointStates, Log, SceneUpdate};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `trajopt solve <problem> -o <out> -q <extra…>`; returns the exit code.
fn solve(problem: &Path, out: &Path, extra: &[&str]) -> i32 {
    let status = Command::new(env!("CARGO_BIN_EXE_trajopt"))
        .arg("solve")
        .arg(problem)
        .arg("-o")
        .arg(out)
        .arg("-q")
        .args(extra)
        .status()
        .expect("trajopt runs");
    status.code().expect("exit code")
}

fn pick_place() -> PathBuf {
    repo().join("problems/fr3v2_pick_place.toml")
}

/// The pick-and-place problem with a small iteration limit, in `dir` (for the quick runs).
fn quick_problem(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(pick_place()).unwrap();
    let model = repo().join("robots/fr3v2.xml");
    let text = text
        .replace(
            "\"../robots/fr3v2.xml\"",
            &format!("{:?}", model.display().to_string()),
        )
        .replace("max_iterations = 200", "max_iterations = 3");
    let path = dir.join("quick.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// trajectory.csv as (header, rows of numbers).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|f| f.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn mcap_and_plots_of_a_solve() {
    let tmp = tempfile::tempdir().unwrap();
    let run1 = tmp.path().join("run1");
    let run2 = tmp.path().join("run2");
    assert_eq!(solve(&pick_place(), &run1, &[]), 0);
    assert_eq!(solve(&pick_place(), &run2, &[]), 0);

    let bytes = std::fs::read(run1.join("trajectory.mcap")).unwrap();
    assert_eq!(
        bytes,
        std::fs::read(run2.join("trajectory.mcap")).unwrap(),
        "two runs give byte-identical MCAP files"
    );
    check_mcap(&run1, &bytes);
    check_plots(&run1);
}

fn check_mcap(run: &Path, bytes: &[u8]) {
    let (header, rows) = read_csv(&run.join("trajectory.csv"));
    let iterations = std::fs::read_to_string(run.join("iterations.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let q_cols: Vec<usize> = (0..header.len())
        .filter(|&i| header[i].starts_with("q_"))
        .collect();
    assert_eq!(q_cols.len(), 7);

    // Schemas and channels.
    let summary = mcap::Summary::read(bytes)
        .unwrap()
        .expect("a summary section");
    let schemas: BTreeSet<&str> = summary.schemas.values().map(|s| s.name.as_str()).collect();
    for s in [
        "foxglove.FrameTransforms",
        "foxglove.SceneUpdate",
        "foxglove.JointStates",
        "foxglove.Log",
        "scpiteration.ScpIteration",
    ] {
        assert!(schemas.contains(s), "schema {s} in {schemas:?}");
    }
    let channels: BTreeMap<&str, &str> = summary
        .channels
        .values()
        .map(|c| {
            assert_eq!(c.message_encoding, "protobuf");
            (
                c.topic.as_str(),
                c.schema.as_ref().map_or("", |s| s.name.as_str()),
            )
        })
        .collect();
    assert_eq!(
        channels,
        BTreeMap::from([
            ("/joint_states", "foxglove.JointStates"),
            ("/log", "foxglove.Log"),
            ("/robot", "foxglove.SceneUpdate"),
            ("/scp/iterations", "scpiteration.ScpIteration"),
            ("/tf", "foxglove.FrameTransforms"),
            ("/world", "foxglove.SceneUpdate"),
        ])
    );

    // Messages: counts, log times, contents.
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut last_time = 0u64;
    let mut first_time = None;
    let mut samples = 0;
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        assert!(m.log_time >= last_time, "log times in file order");
        last_time = m.log_time;
        first_time.get_or_insert(m.log_time);
        assert_eq!(m.publish_time, m.log_time);
        let topic = m.channel.topic.as_str();
        *counts.entry(topic.to_string()).or_default() += 1;
        match topic {
            "/joint_states" => {
                let js = JointStates::decode(&m.data[..]).unwrap();
                let row = &rows[samples];
                assert_eq!(js.joints.len(), 7);
                for (j, joint) in js.joints.iter().enumerate() {
                    assert_eq!(format!("q_{}", joint.name), header[q_cols[j]]);
                    // trajectory.csv holds shortest round-trip digits: exactly equal.
                    assert_eq!(joint.position, Some(row[q_cols[j]]), "sample {samples}");
                    assert_eq!(
                        joint.velocity,
                        Some(row[col(&format!("qd_{}", joint.name))])
                    );
                    assert_eq!(joint.effort, Some(row[col(&format!("tau_{}", joint.name))]));
                }
                let t = row[col("time")];
                let expected = trajopt::output::mcap::log_time(t);
                assert_eq!(m.log_time, expected);
                let stamp = js.timestamp.unwrap();
                assert_eq!(
                    u64::from(stamp.sec()) * 1_000_000_000 + u64::from(stamp.nsec()),
                    expected
                );
                samples += 1;
            }
            "/tf" => {
                let tf = FrameTransforms::decode(&m.data[..]).unwrap();
                let row = &rows[samples];
                // The kinematic tree: compose parent → child from world down to ee.
                let mut world: BTreeMap<String, Isometry3<f64>> =
                    BTreeMap::from([("world".to_string(), Isometry3::identity())]);
                for t in &tf.transforms {
                    let parent = *world
                        .get(&t.parent_frame_id)
                        .unwrap_or_else(|| panic!("{} before its parent", t.child_frame_id));
                    let (p, r) = (t.translation.unwrap(), t.rotation.unwrap());
                    let pose = Isometry3::from_parts(
                        Translation3::new(p.x, p.y, p.z),
                        UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z)),
                    );
                    world.insert(t.child_frame_id.clone(), parent * pose);
                }
                let parents: BTreeMap<&str, &str> = tf
                    .transforms
                    .iter()
                    .map(|t| (t.child_frame_id.as_str(), t.parent_frame_id.as_str()))
                    .collect();
                assert_eq!(parents["fr3v2_link1"], "fr3v2_link0");
                assert_eq!(parents["fr3v2_link8"], "fr3v2_link7");
                assert_eq!(parents["ee"], "fr3v2_link8");
                let ee = world["ee"].translation.vector;
                for (v, c) in [(ee.x, "ee_x"), (ee.y, "ee_y"), (ee.z, "ee_z")] {
                    assert!((v - row[col(c)]).abs() < 1e-12, "{c}: {v}");
                }
            }
            "/robot" => {
                let s = SceneUpdate::decode(&m.data[..]).unwrap();
                assert_eq!(s.entities.len(), 8, "one entity per capsule");
                for e in &s.entities {
                    assert!(e.id.starts_with("capsule:"));
                    assert_eq!((e.cylinders.len(), e.spheres.len()), (1, 2));
                    assert_eq!(e.frame_id, "world");
                }
            }
            "/world" => {
                let s = SceneUpdate::decode(&m.data[..]).unwrap();
                let ids: Vec<&str> = s.entities.iter().map(|e| e.id.as_str()).collect();
                assert!(ids.contains(&"obstacle:ball"), "{ids:?}");
                assert!(ids.contains(&"ee_path"), "{ids:?}");
                assert!(ids.contains(&"floor"), "{ids:?}");
                assert_eq!(ids.iter().filter(|i| i.starts_with("waypoint:")).count(), 6);
                let ball = &s.entities[ids.iter().position(|i| *i == "obstacle:ball").unwrap()];
                let size = ball.spheres[0].size.unwrap();
                assert!((size.x - 0.11).abs() < 1e-12, "size is the diameter");
                assert_eq!(ball.spheres[0].color.unwrap().a, 0.5);
                let path = &s.entities[ids.iter().position(|i| *i == "ee_path").unwrap()];
                assert_eq!(path.lines[0].points.len(), rows.len());
            }
            "/log" => {
                let log = Log::decode(&m.data[..]).unwrap();
                assert!(log.message.contains("converged"), "{}", log.message);
            }
            _ => {}
        }
    }
    assert_eq!(samples, rows.len());
    assert_eq!(first_time, Some(trajopt::output::mcap::BASE_TIME_NS));
    for topic in ["/tf", "/robot", "/joint_states"] {
        assert_eq!(counts[topic], rows.len(), "{topic}: one per dense sample");
    }
    assert_eq!(counts["/world"], 1);
    assert_eq!(counts["/log"], 1, "converged and verified: the status only");
    assert_eq!(counts["/scp/iterations"], iterations);

    // Metadata.
    assert_eq!(summary.metadata_indexes.len(), 1);
    let meta = mcap::read::metadata(bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(meta.name, "trajopt");
    let m = &meta.metadata;
    assert_eq!(m["trajopt_version"], env!("CARGO_PKG_VERSION"));
    let file = std::fs::read(pick_place()).unwrap();
    assert_eq!(
        m["problem_file_fnv1a64"],
        format!("{:016x}", trajopt::output::fnv1a64(&file))
    );
    assert_eq!(m["status"], "converged");
    assert_eq!(m["scp.max_iterations"], "200");
    assert_eq!(m["scp.rho"], "[0.0, 0.1, 0.9]");
    assert!(m["scp_settings"].starts_with("ScpSettings {"));
}

fn check_plots(run: &Path) {
    let read = |name: &str| {
        let text = std::fs::read_to_string(run.join("plots").join(name)).unwrap();
        assert!(text.starts_with("<svg") || text.contains("<svg"), "{name}");
        assert!(text.trim_end().ends_with("</svg>"), "{name}");
        text
    };
    let polylines = |s: &str| s.matches("<polyline").count();

    let conv = read("convergence.svg");
    for label in [
        "iteration",
        "final time t_f (s)",
        "virtual control",
        "virtual buffers",
        "trust step",
        "scp.tol_constraint",
        "stationary below scp.tol_reduction",
    ] {
        assert!(conv.contains(label), "convergence.svg: {label}");
    }
    assert!(polylines(&conv) >= 4, "one line per series");

    let joints = read("joints.svg");
    assert!(joints.contains("time (s)"), "joints.svg");
    assert!(
        joints.contains("torque of the problem dynamics model"),
        "joints.svg"
    );
    for j in 1..=7 {
        for what in ["position q (rad)", "velocity q̇ (rad/s)", "torque τ (N·m)"] {
            let caption = format!("fr3v2_joint{j} — {what}");
            assert!(joints.contains(&caption), "joints.svg: {caption}");
        }
    }
    // 7 joints × 3 panels.
    assert!(polylines(&joints) >= 21, "{}", polylines(&joints));
    assert!(
        !joints.contains("note:"),
        "nothing left out of the reference plots"
    );

    let ee = read("ee_path.svg");
    for label in [
        "top view",
        "side view",
        "x (m)",
        "y (m)",
        "z (m)",
        "end-effector path",
    ] {
        assert!(ee.contains(label), "ee_path.svg: {label}");
    }
    assert!(polylines(&ee) >= 2);
}

#[test]
fn no_mcap_and_no_plots_leave_them_out() {
    let tmp = tempfile::tempdir().unwrap();
    let problem = quick_problem(tmp.path());
    let listing = |dir: &Path| -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    let base = [
        "iterations.csv",
        "nodes.csv",
        "summary.json",
        "trajectory.csv",
    ];

    let out = tmp.path().join("none");
    // The iteration limit: not converged (exit 1), results written all the same.
    assert_eq!(
        solve(&problem, &out, &["--no-mcap", "--no-plots", "--no-html"]),
        1
    );
    assert_eq!(listing(&out), base);

    let out = tmp.path().join("mcap_only");
    solve(&problem, &out, &["--no-plots", "--no-html"]);
    let mut expected: Vec<&str> = base.to_vec();
    expected.push("trajectory.mcap");
    assert_eq!(listing(&out), expected);
    // Not converged: the status is a warning, and the recording still reads back.
    let bytes = std::fs::read(out.join("trajectory.mcap")).unwrap();
    let first_log = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == "/log")
        .unwrap();
    let log = Log::decode(&first_log.data[..]).unwrap();
    assert_eq!(log.level, foxglove::messages::log::Level::Warning as i32);
    assert!(log.message.contains("iteration_limit"), "{}", log.message);

    let out = tmp.path().join("plots_only");
    solve(&problem, &out, &["--no-mcap", "--no-html"]);
    let mut expected: Vec<&str> = base.to_vec();
    expected.insert(2, "plots");
    assert_eq!(listing(&out), expected);
    assert_eq!(
        listing(&out.join("plots")),
        ["convergence.svg", "ee_path.svg", "joints.svg"]
    );
}

/// The link meshes of a model with mesh files: embedded (the file's bytes, its media type, no
/// URL) by default, `file://` links with `--meshes link`, absent with `--meshes none`.
#[test]
fn meshes_are_embedded_linked_or_left_out() {
    let tmp = tempfile::tempdir().unwrap();
    let problem = repo().join("tests/problems/mesh_arm_reach.toml");
    let models = |mode: &str| -> (u64, Vec<foxglove::messages::ModelPrimitive>) {
        let out = tmp.path().join(mode);
        assert_eq!(
            solve(
                &problem,
                &out,
                &["--no-plots", "--no-html", "--meshes", mode]
            ),
            0
        );
        let bytes = std::fs::read(out.join("trajectory.mcap")).unwrap();
        let mut models = Vec::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            if m.channel.topic == "/robot" {
                let s = SceneUpdate::decode(&m.data[..]).unwrap();
                for e in s.entities.iter().filter(|e| e.id.starts_with("mesh:")) {
                    assert!(e.frame_locked);
                    models.extend(e.models.iter().cloned());
                }
            }
        }
        (bytes.len() as u64, models)
    };
    let meshes = repo().join("tests/models/meshes");
    let files = ["cube.stl", "link.obj", "wedge_binary.stl"];
    let (embedded_size, embedded) = models("embed");
    assert_eq!(embedded.len(), 3);
    for (m, file) in embedded.iter().zip(files) {
        assert_eq!(m.url, "", "{file}: no file beside the recording is needed");
        assert_eq!(
            &m.data[..],
            &std::fs::read(meshes.join(file)).unwrap()[..],
            "{file}"
        );
        let media = if file.ends_with(".obj") {
            "model/obj"
        } else {
            "model/stl"
        };
        assert_eq!(m.media_type, media);
    }
    let (linked_size, linked) = models("link");
    assert_eq!(linked.len(), 3);
    for (m, file) in linked.iter().zip(files) {
        assert!(m.data.is_empty());
        assert!(
            m.url.starts_with("file:///") && m.url.ends_with(file),
            "{}",
            m.url
        );
    }
    let (bare_size, none) = models("none");
    assert!(none.is_empty());
    let total: u64 = files
        .iter()
        .map(|f| std::fs::metadata(meshes.join(f)).unwrap().len())
        .sum();
    assert!(
        embedded_size + 1000 >= linked_size + total,
        "{embedded_size} vs {linked_size}"
    );
    assert!(bare_size < linked_size);
}

/// `--ros2` (or `[output] ros2 = true`) adds the ROS 2 bag and trajectory.json, whose points are
/// trajectory.csv's rows; without either they are not written.
#[test]
fn ros2_files_come_with_the_flag_or_the_output_key() {
    let tmp = tempfile::tempdir().unwrap();
    let problem = quick_problem(tmp.path());
    let plain = tmp.path().join("plain");
    solve(&problem, &plain, &["--no-mcap", "--no-plots", "--no-html"]);
    assert!(!plain.join("trajectory_ros2.mcap").exists());
    assert!(!plain.join("trajectory.json").exists());
    for (name, extra) in [
        ("flag", &["--ros2"][..]),
        ("key", &["--set", "output.ros2=true"][..]),
    ] {
        let out = tmp.path().join(name);
        let mut args = vec!["--no-mcap", "--no-plots", "--no-html"];
        args.extend(extra);
        solve(&problem, &out, &args);
        let bag = std::fs::read(out.join("trajectory_ros2.mcap")).unwrap();
        let summary = mcap::Summary::read(&bag).unwrap().unwrap();
        assert_eq!(summary.channels.len(), 3, "{name}");
        let (header, rows) = read_csv(&out.join("trajectory.csv"));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("trajectory.json")).unwrap())
                .unwrap();
        let points = json["points"].as_array().unwrap();
        assert_eq!(points.len(), rows.len());
        let q1 = header.iter().position(|h| h == "q_fr3v2_joint1").unwrap();
        for (p, row) in points.iter().zip(&rows) {
            assert_eq!(p["positions"][0].as_f64().unwrap(), row[q1]);
        }
    }
}
