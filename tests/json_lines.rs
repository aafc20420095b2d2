//! `--json` everywhere is JSON Lines: one compact object per line (per problem, run,
//! configuration or benchmark), so that the output of many commands concatenated into one file
//! reads back line by line (`pandas.read_json(path, lines=True)`, `jq -c`). `solve` and `sweep`
//! lines carry summary.json's keys in summary.json's order; the README's cluster recipe is run
//! here as written.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::fmt;

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::Value;

mod common;

use common::{REFERENCE, repo, run, stderr, stdout};

const ON_PATH: &str = "tests/problems/fr3v2_obstacle_on_path.toml";

/// Every object key of a JSON document in document order, nested keys as `outer.inner` (array
/// elements share their array's prefix): what `serde_json::Value`, whose maps are sorted, loses.
#[derive(Debug, PartialEq)]
struct KeyOrder(Vec<String>);

impl<'de> Deserialize<'de> for KeyOrder {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(KeyOrderVisitor)
    }
}

struct KeyOrderVisitor;

impl<'de> Visitor<'de> for KeyOrderVisitor {
    type Value = KeyOrder;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<KeyOrder, A::Error> {
        let mut keys = Vec::new();
        while let Some(key) = map.next_key::<String>()? {
            let inner: KeyOrder = map.next_value()?;
            keys.push(key.clone());
            keys.extend(inner.0.into_iter().map(|k| format!("{key}.{k}")));
        }
        Ok(KeyOrder(keys))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<KeyOrder, A::Error> {
        let mut keys = Vec::new();
        while let Some(inner) = seq.next_element::<KeyOrder>()? {
            for k in inner.0 {
                if !keys.contains(&k) {
                    keys.push(k);
                }
            }
        }
        Ok(KeyOrder(keys))
    }

    fn visit_bool<E>(self, _: bool) -> Result<KeyOrder, E> {
        Ok(KeyOrder(vec![]))
    }
    fn visit_i64<E>(self, _: i64) -> Result<KeyOrder, E> {
        Ok(KeyOrder(vec![]))
    }
    fn visit_u64<E>(self, _: u64) -> Result<KeyOrder, E> {
        Ok(KeyOrder(vec![]))
    }
    fn visit_f64<E>(self, _: f64) -> Result<KeyOrder, E> {
        Ok(KeyOrder(vec![]))
    }
    fn visit_str<E>(self, _: &str) -> Result<KeyOrder, E> {
        Ok(KeyOrder(vec![]))
    }
    fn visit_unit<E>(self) -> Result<KeyOrder, E> {
        Ok(KeyOrder(vec![]))
    }
}

/// The keys of one JSON document in order.
fn key_order(text: &str) -> Vec<String> {
    serde_json::from_str::<KeyOrder>(text)
        .unwrap_or_else(|e| panic!("{e}: {text}"))
        .0
}

/// The top-level keys of one JSON object in order.
fn top_keys(text: &str) -> Vec<String> {
    key_order(text)
        .into_iter()
        .filter(|k| !k.contains('.'))
        .collect()
}

/// Stdout as JSON Lines: each line one compact JSON object, parsed.
fn json_lines(text: &str) -> Vec<Value> {
    assert!(text.ends_with('\n'), "no final newline: {text:?}");
    text.lines()
        .map(|line| {
            let v: Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {line}"));
            assert!(v.is_object(), "not an object: {line}");
            // Compact: as long as serde_json's compact form of it (whose keys are sorted), so no
            // spaces or indentation.
            assert_eq!(line.len(), v.to_string().len(), "not compact: {line}");
            v
        })
        .collect()
}

/// `trajopt ARGS…`, which must exit 0; its stdout.
fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

#[test]
fn solve_json_is_summary_json_on_one_line_with_its_keys_in_its_order() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let text = ok(&[
        "solve",
        REFERENCE,
        "-q",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]);
    let lines = json_lines(&text);
    assert_eq!(lines.len(), 1);
    let file = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert_eq!(key_order(text.trim_end()), key_order(&file));
    assert_eq!(top_keys(text.trim_end())[..2], ["problem", "problem_file"]);
    // The same content as the file (the timings are the same run's).
    assert_eq!(lines[0], serde_json::from_str::<Value>(&file).unwrap());
}

#[test]
fn sweep_and_solve_lines_have_identical_keys_in_identical_order() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("solve"), tmp.path().join("sweep"));
    let solve = ok(&[
        "solve",
        ON_PATH,
        "-q",
        "--json",
        "--set",
        "obstacles.0.radius=0.05",
        "-o",
        a.to_str().unwrap(),
    ]);
    let sweep = ok(&[
        "sweep",
        ON_PATH,
        "--grid",
        "obstacles.0.radius=0.05,0.045",
        "-q",
        "--json",
        "--no-html",
        "-o",
        b.to_str().unwrap(),
    ]);
    let sweep_lines: Vec<&str> = sweep.lines().collect();
    assert_eq!(json_lines(&sweep).len(), 2);
    for line in sweep_lines {
        assert_eq!(key_order(line), key_order(solve.trim_end()));
    }
}

#[test]
fn a_bad_problem_of_a_batch_gives_a_line_in_summary_order() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "name = 3\n").unwrap();
    let out = tmp.path().join("out");
    let o = run(&[
        "solve",
        ON_PATH,
        bad.to_str().unwrap(),
        "-q",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(json_lines(&text).len(), 2);
    assert_eq!(top_keys(lines[1]), ["problem_file", "status", "error"]);
}

/// The README's Slurm job array, as written, for three tasks run at once, then the folder's
/// per-task files concatenated: one JSON line per run.
#[test]
fn the_readme_slurm_recipe_gives_a_file_of_json_lines() {
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    let start = readme
        .find("radii=(0.04 0.055 0.07)")
        .expect("the Slurm recipe in the README");
    let end = start + readme[start..].find("```").expect("its end");
    let recipe = &readme[start..end];
    let tmp = tempfile::tempdir().unwrap();
    let problems = tmp.path().join("problems");
    std::fs::create_dir_all(&problems).unwrap();
    std::fs::create_dir_all(tmp.path().join("out")).unwrap();
    // The reference problem, its model path made absolute so that it runs from the temp folder.
    let text = common::reference_text().replace(
        "\"../robots/fr3v2.xml\"",
        &format!("\"{}\"", repo("robots/fr3v2.xml").display()),
    );
    std::fs::write(problems.join("fr3v2_pick_place.toml"), text).unwrap();
    let bin = assert_cmd::cargo::cargo_bin("trajopt");
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let script = format!(
        "for SLURM_ARRAY_TASK_ID in 0 1 2; do (\n{recipe}\n) & done; wait\ncat out/radius-0.04.json out/radius-0.055.json out/radius-0.07.json > sweep.jsonl\n"
    );
    let o = std::process::Command::new("bash")
        .arg("-c")
        .arg(&script)
        .current_dir(tmp.path())
        .env("PATH", path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let file = std::fs::read_to_string(tmp.path().join("sweep.jsonl")).unwrap();
    let lines = json_lines(&file);
    assert_eq!(lines.len(), 3, "{file}");
    let radii: Vec<Value> = lines.iter().map(|l| l["overrides"][0].clone()).collect();
    assert_eq!(
        radii,
        [
            "obstacles.0.radius=0.04",
            "obstacles.0.radius=0.055",
            "obstacles.0.radius=0.07"
        ]
    );
    let first = key_order(file.lines().next().unwrap());
    for line in file.lines() {
        assert_eq!(key_order(line), first);
    }
    for dir in ["0.04", "0.055", "0.07"] {
        assert!(
            tmp.path()
                .join(format!("out/radius-{dir}/summary.json"))
                .is_file()
        );
    }
}

#[test]
fn check_fk_and_dynamics_json_are_one_object_per_line() {
    let check = ok(&["check", "robots/fr3v2.xml", "--json"]);
    assert_eq!(json_lines(&check).len(), 1);
    let tmp = tempfile::tempdir().unwrap();
    let q_file = tmp.path().join("q.txt");
    std::fs::write(&q_file, "0,0,0,0,0,0,0\n0.1,0,0,-1.5,0,1.5,0\n").unwrap();
    let fk = ok(&[
        "fk",
        "robots/fr3v2.xml",
        "--q-file",
        q_file.to_str().unwrap(),
        "--json",
    ]);
    let poses = json_lines(&fk);
    assert_eq!(poses.len(), 2);
    assert_eq!(
        top_keys(fk.lines().next().unwrap()),
        ["position", "quaternion_wxyz", "matrix"]
    );
    let dynamics = ok(&[
        "dynamics",
        "robots/fr3v2.xml",
        "--q",
        "0,0,0,-1.5,0,1.5,0",
        "--json",
    ]);
    assert_eq!(json_lines(&dynamics).len(), 1);
}

/// `check --json` carries what the report shows: the tree, keyframes, capsules, the gaps at
/// q = 0 and each keyframe, the self-test — and the same numbers.
#[test]
fn check_json_carries_the_capsules_gaps_and_self_test_of_the_report() {
    let text = ok(&["check", "robots/fr3v2.xml", "--json"]);
    assert_eq!(
        top_keys(text.trim_end()),
        [
            "robot",
            "format",
            "source",
            "ee",
            "dof",
            "bodies",
            "keyframes",
            "joints",
            "screw_axes",
            "t_home",
            "capsules",
            "capsule_notes",
            "self_collision",
            "self_test"
        ]
    );
    let json: Value = serde_json::from_str(&text).unwrap();
    let report = ok(&["check", "robots/fr3v2.xml"]);
    let capsules = json["capsules"].as_array().unwrap();
    assert!(!capsules.is_empty());
    for c in capsules {
        let name = c["name"].as_str().unwrap();
        let line = report
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("{name} not in the report"));
        let mm = format!("radius {:>5.1} mm", c["radius"].as_f64().unwrap() * 1e3);
        assert!(line.contains(&mm), "{line} vs {mm}");
    }
    let sc = &json["self_collision"];
    assert_eq!(sc["configurations"][0], "q = 0");
    assert_eq!(sc["configurations"][1], "home");
    let pair = &sc["pairs"][0];
    let label = format!(
        "{} – {}",
        pair["a"].as_str().unwrap(),
        pair["b"].as_str().unwrap()
    );
    let row = report
        .lines()
        .find(|l| l.trim_start().starts_with(&label))
        .unwrap_or_else(|| panic!("{label} not in the report"));
    let gap0 = format!("{:.1}", pair["gaps"][0].as_f64().unwrap() * 1e3);
    assert!(row.contains(&gap0), "{row} vs {gap0}");
    assert_eq!(json["self_test"]["passed"], true);
    assert!(json["self_test"]["worst_error"].as_f64().unwrap() < 1e-9);
    let bodies = json["bodies"].as_array().unwrap();
    assert!(
        bodies
            .iter()
            .any(|b| b["name"] == "fr3v2_link8" && b["on_chain"] == true)
    );
}

#[test]
fn bench_json_is_one_line_with_the_table_numbers() {
    let text = ok(&[
        "bench",
        ON_PATH,
        "--runs",
        "1",
        "--nodes-per-segment",
        "2,3",
        "--json",
    ]);
    let lines = json_lines(&text);
    assert_eq!(lines.len(), 1);
    let b = &lines[0];
    assert_eq!(b["runs"], 1);
    assert!(b["whole_process_ms"]["median"].as_f64().unwrap() > 0.0);
    let d = b["densities"].as_array().unwrap();
    assert_eq!(d.len(), 2);
    assert_eq!(d[0]["nodes_per_segment"], 2);
    assert!(d[0]["iterations"].as_u64().unwrap() > 0);
    assert!(d[0]["per_iteration_ms"]["total"].as_f64().unwrap() > 0.0);
    assert_eq!(d[0]["status"], "converged");
    assert_eq!(d[1]["nodes_per_segment"], 3);
    assert!(d[1]["nodes"].as_u64().unwrap() > d[0]["nodes"].as_u64().unwrap());
}
