//! `trajopt init ROBOT`: the starting problem it writes solves — converged and verified on the
//! dense rollout — for every robot of `robots/` and of MuJoCo Menagerie (read in place from
//! `../shared`, skipped with a note when it is absent), says where its values come from, and is
//! never written over an existing file without `--force` (bad inputs: `tests/bad_inputs.rs`).
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;

use common::{repo, run, stderr, stdout};

/// `trajopt init ROBOT [--ee EE] -o DIR/problem.toml`, then `trajopt solve` of it: its summary.
fn init_and_solve(robot: &Path, ee: Option<&str>, dir: &Path) -> (String, Value) {
    let file = dir.join("problem.toml");
    let mut args = vec![
        "init",
        robot.to_str().unwrap(),
        "-o",
        file.to_str().unwrap(),
    ];
    if let Some(ee) = ee {
        args.extend(["--ee", ee]);
    }
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "init {robot:?}: {}", stderr(&o));
    let text = std::fs::read_to_string(&file).unwrap();
    let out = dir.join("out");
    let o = run(&[
        "solve",
        file.to_str().unwrap(),
        "-q",
        "--json",
        "--no-html",
        "--no-plots",
        "--no-mcap",
        "-o",
        out.to_str().unwrap(),
    ]);
    let summary: Value = serde_json::from_str(stdout(&o).trim())
        .unwrap_or_else(|e| panic!("solve of init {robot:?}: {e}: {}", stderr(&o)));
    eprintln!(
        "{}: {} after {} iterations, final time {} s, verified {}",
        robot.display(),
        summary["status"],
        summary["iterations"],
        summary["final_time"],
        summary["verified"]
    );
    assert_eq!(o.status.code(), Some(0), "{text}\n{summary:#}");
    (text, summary)
}

#[test]
fn init_problems_of_the_project_robots_converge_and_verify() {
    for robot in ["robots/fr3v2.xml", "robots/ur5e.xml"] {
        let tmp = tempfile::tempdir().unwrap();
        let (text, summary) = init_and_solve(&repo(robot), None, tmp.path());
        assert_eq!(summary["converged"], true, "{robot}");
        assert_eq!(summary["verified"], true, "{robot}");
        // MJCF has no velocity limits: the template says so where it writes one.
        assert!(
            text.contains("PLACEHOLDER: the model gives no velocity limit"),
            "{text}"
        );
        assert!(text.contains("[self_collision]\nenabled = true"), "{text}");
        assert_eq!(text.matches("[[waypoints]]").count(), 2, "{text}");
    }
}

#[test]
fn the_model_path_is_relative_to_the_problem_file() {
    let tmp = tempfile::tempdir_in(repo("target")).unwrap();
    let file = tmp.path().join("p.toml");
    let o = run(&["init", "robots/ur5e.xml", "-o", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&file).unwrap();
    let depth = tmp
        .path()
        .strip_prefix(repo(""))
        .unwrap()
        .components()
        .count();
    let expected = format!("model = \"{}robots/ur5e.xml\"", "../".repeat(depth));
    assert!(text.contains(&expected), "{expected}\n{text}");
    // Printed without -o: relative to the current directory.
    let printed = stdout(&run(&["init", "robots/ur5e.xml"]));
    assert!(printed.contains("model = \"robots/ur5e.xml\""), "{printed}");
}

#[test]
fn fr3v2_capsules_are_sized_from_its_collision_geoms_and_limits_from_the_model() {
    let o = run(&["init", "robots/fr3v2.xml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("ik_seed = \"home\""), "{text}");
    assert!(text.contains("tau_max = \"model\""), "{text}");
    assert!(!text.contains("ESTIMATE:"), "{text}");
    // The model's range of joint 1 exactly (robots/fr3v2.xml).
    let check: Value =
        serde_json::from_str(&stdout(&run(&["check", "robots/fr3v2.xml", "--json"]))).unwrap();
    let lo = check["joints"][0]["limits"][0].as_f64().unwrap();
    let q_min = text.lines().find(|l| l.starts_with("q_min = [")).unwrap();
    assert!(q_min.starts_with(&format!("q_min = [{lo}, ")), "{q_min}");
    // Each capsule's radius is the largest model capsule radius on its links.
    let largest = |link: &str| {
        check["capsules"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["link"] == link)
            .map(|c| c["radius"].as_f64().unwrap())
            .fold(0.0, f64::max)
    };
    let block = text
        .split("[[capsules]]")
        .find(|b| b.contains("name = \"fr3v2_link3\""))
        .expect("a capsule for link 3");
    let radius = block
        .lines()
        .find(|l| l.starts_with("radius = "))
        .and_then(|l| l["radius = ".len()..].split_whitespace().next())
        .unwrap();
    assert_eq!(radius, format!("{:.3}", largest("fr3v2_link3")), "{block}");
}

/// The Menagerie models, read in place: `../shared` beside the repository, or two levels up for
/// a worktree in `wt/<name>`.
fn menagerie() -> Option<PathBuf> {
    [
        "../shared/robots/menagerie",
        "../../shared/robots/menagerie",
    ]
    .iter()
    .map(|p| repo(p))
    .find(|p| p.is_dir())
}

#[test]
fn init_problems_of_the_menagerie_arms_converge_and_verify() {
    let Some(dir) = menagerie() else {
        eprintln!("skipping: ../shared/robots/menagerie not found");
        return;
    };
    // The Panda's hand has two fingers: its end-effector is named.
    for (file, ee) in [
        ("fr3v2.xml", None),
        ("panda.xml", Some("hand")),
        ("ur5e.xml", None),
        ("iiwa14.xml", None),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let (text, summary) = init_and_solve(&dir.join(file), ee, tmp.path());
        assert_eq!(summary["verified"], true, "{file}");
        // The Panda's collision geoms are meshes, absent from ../shared: its capsules are
        // estimates. The iiwa's are primitives.
        match file {
            "panda.xml" => assert!(text.contains("ESTIMATE:"), "{file}: {text}"),
            "iiwa14.xml" => assert!(!text.contains("ESTIMATE:"), "{file}: {text}"),
            _ => {}
        }
    }
}

#[test]
fn an_existing_file_is_kept_unless_force() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("mine.toml");
    std::fs::write(&file, "# mine\n").unwrap();
    let path = file.to_str().unwrap();
    let o = run(&["init", "robots/ur5e.xml", "-o", path]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "# mine\n");
    let o = run(&["init", "robots/ur5e.xml", "-o", path, "--force"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("name = \"mine\""), "{text}");
}
