//! `trajopt check` lists the collision capsules taken from the model's collision geoms and the
//! self-collision gaps of capsule pairs on non-adjacent links, at q = 0 and at every keyframe
//! (the human report, and `--json` with the same content). A model whose collision meshes cannot be
//! read still checks, with a note per geom. Models read in place from `../shared` are skipped,
//! with a message, when that folder is absent.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::path::PathBuf;
use std::process::Output;

use assert_cmd::Command;

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn check(args: &[&str]) -> Output {
    Command::cargo_bin("trajopt")
        .expect("the trajopt binary is built")
        .current_dir(manifest_dir())
        .arg("check")
        .args(args)
        .output()
        .expect("trajopt runs")
}

/// Human report of a check that must succeed.
fn report(args: &[&str]) -> String {
    let out = check(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "check {args:?}\nstderr:\n{err}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The lines of `section` (from its title to the next blank line).
fn section<'a>(text: &'a str, title: &str) -> Vec<&'a str> {
    let mut lines = text.lines().skip_while(|l| !l.starts_with(title));
    assert!(lines.next().is_some(), "no section {title:?} in:\n{text}");
    lines.take_while(|l| !l.trim().is_empty()).collect()
}

/// The gap cells (mm, with a trailing `*` when touching) of the row for a pair.
fn gaps(rows: &[&str], a: &str, b: &str) -> Vec<String> {
    let label = format!("{a} – {b}");
    let row = rows
        .iter()
        .find(|r| r.trim_start().starts_with(&format!("{label} ")))
        .unwrap_or_else(|| panic!("no row {label:?} in:\n{}", rows.join("\n")));
    row.trim_start()[label.len()..]
        .split_whitespace()
        .map(str::to_string)
        .collect()
}

#[test]
fn fr3v2_lists_its_capsules_per_link_and_gaps_at_zero_and_home() {
    let text = report(&["robots/fr3v2.xml"]);
    let caps = section(&text, "collision capsules");
    // Every link with capsules, then its capsules with length and radius (mm).
    let i = caps.iter().position(|l| l.trim() == "fr3v2_link5").unwrap();
    assert!(
        caps[i + 1].contains("fr3v2_link5_capsule ")
            && caps[i + 1].contains("length  100.0 mm  radius  60.0 mm"),
        "{}",
        caps[i + 1]
    );
    assert!(
        caps[i + 2].contains("fr3v2_link5_capsule_back") && caps[i + 2].contains("radius  25.0 mm")
    );
    assert_eq!(caps.iter().filter(|l| l.contains("_capsule")).count(), 10);
    assert!(!caps.iter().any(|l| l.contains("note:")));

    let rows = section(&text, "self-collision distances");
    let header: Vec<&str> = rows[0].split_whitespace().collect();
    assert_eq!(header, ["pair", "q", "=", "0", "home"]);
    // Adjacent links (and link0, welded to the base, against link1) are never paired.
    assert!(
        !rows
            .iter()
            .any(|r| r.contains("fr3v2_link1_capsule – fr3v2_link2_capsule"))
    );
    assert!(
        !rows
            .iter()
            .any(|r| r.contains("fr3v2_link0_capsule – fr3v2_link1_capsule"))
    );
    // link1's capsule ends at z = 0.283, link3's starts at 0.429: 146 mm − 2 × 60 mm.
    assert_eq!(
        gaps(&rows, "fr3v2_link1_capsule", "fr3v2_link3_capsule"),
        ["26.0", "26.0"]
    );
    assert_eq!(rows.len() - 1, 33, "pairs on non-adjacent links");
    assert!(
        text.lines().last().unwrap().starts_with("self-test"),
        "the verdict stays last"
    );
}

#[test]
fn keyframe_columns_mark_touching_pairs_and_meshes_welded_bodies_are_used() {
    let text = report(&["tests/models/capsules/mesh_arm.xml", "--ee", "tcp"]);
    let caps = section(&text, "collision capsules");
    for name in [
        "base_cube",
        "link1_cyl",
        "link2_obj",
        "link3_wedge",
        "hand_box",
        "hand_sphere",
    ] {
        assert!(
            caps.iter().any(|l| l.trim_start().starts_with(name)),
            "{name} missing:\n{text}"
        );
    }
    assert!(
        !caps
            .iter()
            .any(|l| l.contains("floor") || l.contains("link1_visual"))
    );
    let rows = section(&text, "self-collision distances");
    let header: Vec<&str> = rows[0].split_whitespace().collect();
    assert_eq!(header, ["pair", "q", "=", "0", "folded", "crash"]);
    let g = gaps(&rows, "base_cube", "link3_wedge");
    assert!(!g[0].ends_with('*') && !g[1].ends_with('*'), "{g:?}");
    assert!(g[2].ends_with('*') && g[2].starts_with('-'), "{g:?}");
}

#[test]
fn json_output_carries_the_capsules_and_the_gaps_of_the_report() {
    let out = check(&[
        "tests/models/capsules/mesh_arm.xml",
        "--ee",
        "tcp",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON value");
    let text = report(&["tests/models/capsules/mesh_arm.xml", "--ee", "tcp"]);
    let caps = json["capsules"].as_array().unwrap();
    assert!(!caps.is_empty());
    for c in caps {
        assert!(text.contains(c["name"].as_str().unwrap()), "{c}");
    }
    let pairs = json["self_collision"]["pairs"].as_array().unwrap();
    let rows = section(&text, "self-collision distances");
    // A header line, then one row per pair.
    assert_eq!(
        rows.iter().filter(|l| l.contains(" – ")).count(),
        pairs.len()
    );
}

#[test]
fn a_missing_mesh_is_a_note_naming_the_file_not_a_failure() {
    let text = report(&["tests/models/capsules/missing_mesh.xml"]);
    let caps = section(&text, "collision capsules");
    let note = caps.iter().find(|l| l.contains("note:")).expect("a note");
    assert!(
        note.contains("geom 'link1_mesh' of body 'link1'") && note.contains("absent_link.stl"),
        "{note}"
    );
    assert!(caps.iter().any(|l| {
        l.contains("hint: give capsule radii in the problem file ([[capsules]]) instead")
    }));
    assert!(caps.iter().any(|l| l.contains("link3_capsule")));
}

#[test]
fn menagerie_panda_checks_with_notes_for_its_absent_meshes() {
    let panda = manifest_dir().join("../shared/robots/menagerie/panda.xml");
    if !panda.exists() {
        eprintln!("skipping: {} not found", panda.display());
        return;
    }
    let text = report(&["../shared/robots/menagerie/panda.xml", "--ee", "hand"]);
    let caps = section(&text, "collision capsules");
    assert!(
        caps.iter().filter(|l| l.contains("note:")).count() >= 10,
        "{text}"
    );
    assert!(caps.iter().any(|l| l.contains("link1.stl")));
    assert!(
        text.lines()
            .any(|l| l.starts_with("self-test") && l.contains("(ok)"))
    );
}

#[test]
fn ur5e_has_a_capsule_per_link_and_no_touching_pair_at_zero_or_home() {
    let text = report(&["robots/ur5e.xml"]);
    let caps = section(&text, "collision capsules");
    for link in [
        "base",
        "shoulder_link",
        "upper_arm_link",
        "forearm_link",
        "wrist_1_link",
        "wrist_2_link",
        "wrist_3_link",
    ] {
        assert!(
            caps.iter().any(|l| l.trim() == link),
            "{link} has no capsule:\n{text}"
        );
    }
    let rows = section(&text, "self-collision distances");
    assert_eq!(
        rows[0].split_whitespace().collect::<Vec<_>>(),
        ["pair", "q", "=", "0", "home"]
    );
    assert!(rows.len() > 10);
    assert!(
        !rows.iter().any(|r| r.contains('*')),
        "touching pairs:\n{}",
        rows.join("\n")
    );
}
