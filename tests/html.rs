//! `trajectory.html` from the command line: written by default by `solve` and `sweep`, left out
//! by `--no-html`, byte-identical across runs, under 3 MB for the reference problem, with nothing
//! in it a browser could fetch, and its embedded data matching the problem and trajectory.csv.
//! What the page draws is checked in a real browser by tests/browser/ (run by .ci/run).
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn trajopt(args: &[&str]) -> i32 {
    Command::new(env!("CARGO_BIN_EXE_trajopt"))
        .args(args)
        .status()
        .expect("trajopt runs")
        .code()
        .expect("exit code")
}

fn solve(problem: &Path, out: &Path, extra: &[&str]) -> i32 {
    let (problem, out) = (problem.to_str().unwrap(), out.to_str().unwrap());
    let mut args = vec!["solve", problem, "-o", out, "-q"];
    args.extend_from_slice(extra);
    trajopt(&args)
}

/// The JSON of the page's data block.
fn data_of(page: &str) -> serde_json::Value {
    let open = r#"<script type="application/json" id="trajopt-data">"#;
    let start = page.find(open).expect("data block") + open.len();
    let end = start
        + page[start..]
            .find("</script>")
            .expect("end of the data block");
    serde_json::from_str(&page[start..end]).expect("the data block is JSON")
}

/// Standard padded base64, decoded.
fn base64(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let mut out = Vec::new();
    for quad in text.as_bytes().chunks(4) {
        let digits: Vec<u32> = quad
            .iter()
            .filter(|&&c| c != b'=')
            .map(|&c| u32::from(value(c)))
            .collect();
        let n = digits.iter().fold(0u32, |n, &d| (n << 6) | d) << (6 * (4 - digits.len()));
        out.extend_from_slice(&n.to_be_bytes()[1..digits.len()]);
    }
    out
}

fn f64s(array: &serde_json::Value) -> Vec<f64> {
    assert_eq!(array["type"], "f64");
    base64(array["base64"].as_str().unwrap())
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn the_reference_page_is_reproducible_offline_small_and_the_problem_s() {
    let tmp = tempfile::tempdir().unwrap();
    let problem_file = repo().join("problems/fr3v2_pick_place.toml");
    let (run1, run2) = (tmp.path().join("run1"), tmp.path().join("run2"));
    assert_eq!(solve(&problem_file, &run1, &[]), 0);
    assert_eq!(solve(&problem_file, &run2, &[]), 0);
    let bytes = std::fs::read(run1.join("trajectory.html")).unwrap();
    assert_eq!(
        bytes,
        std::fs::read(run2.join("trajectory.html")).unwrap(),
        "byte-identical across runs"
    );
    assert!(bytes.len() < 3 << 20, "{} bytes", bytes.len());
    let page = String::from_utf8(bytes).unwrap();

    // Nothing a browser would fetch: no URL, no element or rule that loads anything.
    let lower = page.to_ascii_lowercase();
    for needle in [
        "http://",
        "https://",
        "src=",
        "href=",
        "<link",
        "@import",
        "url(",
        "fetch(",
        "xmlhttprequest",
        "import(",
    ] {
        assert!(
            !lower.contains(needle),
            "trajectory.html contains '{needle}'"
        );
    }

    // The data is the problem's and trajectory.csv's.
    let (problem, _) = trajopt::problem::load(&problem_file).unwrap();
    let data = data_of(&page);
    let len = |key: &str| data[key].as_array().map_or(usize::MAX, Vec::len);
    assert_eq!(len("capsules"), problem.capsules.len());
    assert_eq!(len("obstacles"), problem.obstacles.len());
    assert_eq!(len("waypoints"), problem.waypoints.len());
    assert_eq!(len("windows"), problem.orientation_windows.len());
    assert_eq!(len("joints"), problem.nq());
    assert_eq!(len("meshes"), 0, "robots/fr3v2.xml has no meshes");
    let csv = std::fs::read_to_string(run1.join("trajectory.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    let frames = &data["frames"];
    assert_eq!(frames["count"], rows.len());
    let (time, ee) = (f64s(&frames["time"]), f64s(&frames["ee"]));
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(time[i], row[0]);
        let n = row.len();
        assert_eq!(ee[3 * i..3 * i + 3], row[n - 7..n - 4], "sample {i}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run1.join("summary.json")).unwrap()).unwrap();
    assert_eq!(data["run"]["final_time"], summary["final_time"]);
    assert_eq!(data["run"]["iterations"], summary["iterations"]);
    assert_eq!(
        data["checks"].as_array().unwrap().len(),
        summary["checks"].as_object().unwrap().len()
    );
}

#[test]
fn no_html_leaves_it_out_of_solve_and_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let problem = repo().join("problems/fr3v2_pick_place.toml");
    let quick = ["--set", "scp.max_iterations=2"];
    let out = tmp.path().join("solve");
    solve(&problem, &out, &[&quick[..], &["--no-html"]].concat());
    assert!(out.join("trajectory.csv").is_file());
    assert!(!out.join("trajectory.html").exists());

    let sweep = |out: &Path, extra: &[&str]| {
        let (p, o) = (problem.to_str().unwrap(), out.to_str().unwrap());
        let mut args = vec![
            "sweep",
            p,
            "--grid",
            "scp.max_iterations=1,2",
            "-o",
            o,
            "-q",
        ];
        args.extend_from_slice(extra);
        trajopt(&args)
    };
    let out = tmp.path().join("sweep");
    sweep(&out, &["--no-html"]);
    for run in ["run-000", "run-001"] {
        assert!(out.join(run).join("trajectory.csv").is_file(), "{run}");
        assert!(!out.join(run).join("trajectory.html").exists(), "{run}");
    }
    let out = tmp.path().join("sweep_html");
    sweep(&out, &[]);
    for run in ["run-000", "run-001"] {
        assert!(out.join(run).join("trajectory.html").is_file(), "{run}");
    }
}
