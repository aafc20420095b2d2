//! `summary.json`: what was solved, how it ended, whether the result verified, and the worst
//! violation of every constraint.
//!
//! Shape (pretty-printed, keys in this order):
//!
//! ```text
//! {
//!   "problem": name, "problem_file": path,
//!   "robot": { "model": path, "ee": name },   // model: lexically normalised (no `.`/`..`)
//!   "trajopt_version": "x.y.z",
//!   "status": code, "status_message": sentence, "converged": bool,
//!   "verified": bool,                       // every check and waypoint passed
//!   "iterations": count, "final_time": s,
//!   "timings_ms": { "parse", "ik", "solve", "output", "total" },
//!   "waypoints": [ { "name", "node", "time", "position_error", "tolerance",
//!                    "orientation_error_deg", "passed" } ],
//!   "checks": { name: { "value", "limit", "passed" } },   // object keyed by check name
//!   "violations": { name: worst violation ≥ 0 },         // checks, then "waypoint:<name>"
//!                                                        // ("waypoint:<name>#<k>" when shared)
//!   "self_collision": { "checked": [[a, b]], "skipped": [ { "pair", "reason" } ] },
//!   "active_constraints": [ "velocity limit joint 4 (…) on 6 of 31 nodes", … ],
//!   "starts": [ { "index", "guess", "seed", "status", "verified", "iterations",
//!                 "final_time" } ]                       // the multi-start solve's starts
//! }
//! ```
//!
//! `checks` is an object keyed by the check name (`s["checks"]["torque"]["passed"]`), in the
//! order the checks were made; `value`/`limit` follow the convention of [`crate::verify`]
//! (value = worst signed excess over the bound, passed = value ≤ limit). Every non-finite number
//! (NaN, ±∞) is written as `null`.

use std::path::{Component, Path, PathBuf};

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use super::Report;

/// Milliseconds spent in each stage, measured by the caller.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    pub parse: f64,
    pub ik: f64,
    pub solve: f64,
    pub output: f64,
    pub total: f64,
}

/// `path` with its `.` segments dropped and each `dir/..` pair removed, without touching the
/// file system (symbolic links are not followed): `problems/../robots/./fr3v2.xml` →
/// `robots/fr3v2.xml`. Leading `..` of a relative path stay; `..` above a root is dropped.
pub fn lexical(path: &Path) -> PathBuf {
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            _ => out.push(c),
        }
    }
    if out.is_empty() {
        return PathBuf::from(".");
    }
    out.iter().collect()
}

/// A JSON number, or `None` (written `null`) when not finite; −0.0 becomes 0.
pub fn finite(x: f64) -> Option<f64> {
    if x.is_finite() {
        Some(if x == 0.0 { 0.0 } else { x })
    } else {
        None
    }
}

/// A JSON object that keeps its entries in the given order (serde_json's own map sorts keys).
struct Ordered<T>(Vec<(String, T)>);

impl<T: Serialize> Serialize for Ordered<T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

#[derive(Serialize)]
struct Robot {
    model: String,
    ee: String,
}

#[derive(Serialize)]
struct TimingsJson {
    parse: Option<f64>,
    ik: Option<f64>,
    solve: Option<f64>,
    output: Option<f64>,
    total: Option<f64>,
}

#[derive(Serialize)]
struct WaypointJson {
    name: String,
    node: usize,
    time: Option<f64>,
    position_error: Option<f64>,
    tolerance: Option<f64>,
    orientation_error_deg: Option<f64>,
    passed: bool,
}

#[derive(Serialize)]
struct CheckJson {
    value: Option<f64>,
    limit: Option<f64>,
    passed: bool,
    /// Where the worst value is (`self_collision`: the capsule pair and the time).
    #[serde(skip_serializing_if = "Option::is_none")]
    pair: Option<[String; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    time: Option<f64>,
}

#[derive(Serialize)]
struct Summary {
    problem: String,
    problem_file: String,
    /// FNV-1a 64 of the problem file's bytes (16 hex digits), to trace results to their input.
    problem_file_fnv1a64: String,
    /// `--set` overrides applied on top of the file, as given.
    overrides: Vec<String>,
    robot: Robot,
    trajopt_version: &'static str,
    status: &'static str,
    status_message: String,
    converged: bool,
    verified: bool,
    iterations: usize,
    final_time: Option<f64>,
    timings_ms: TimingsJson,
    waypoints: Vec<WaypointJson>,
    checks: Ordered<CheckJson>,
    violations: Ordered<Option<f64>>,
    /// Capsule pairs kept apart, and those skipped with the reason (like an SRDF's disabled
    /// collisions).
    self_collision: SelfCollisionJson,
    /// The bounds active at the returned trajectory (what set its final time).
    active_constraints: Vec<String>,
    /// What each start of the multi-start solve did, in start order.
    starts: Vec<StartJson>,
}

#[derive(Serialize)]
struct StartJson {
    index: usize,
    guess: String,
    seed: u64,
    status: &'static str,
    verified: bool,
    iterations: usize,
    final_time: Option<f64>,
}

#[derive(Serialize)]
struct SelfCollisionJson {
    checked: Vec<[String; 2]>,
    skipped: Vec<SkippedPairJson>,
}

#[derive(Serialize)]
struct SkippedPairJson {
    pair: [String; 2],
    reason: String,
}

fn summary(report: &Report) -> Summary {
    let v = report.verification;
    let t = &report.timings;
    Summary {
        problem: report.problem.name.clone(),
        problem_file: report.problem_file.display().to_string(),
        problem_file_fnv1a64: format!("{:016x}", report.problem_hash),
        overrides: report.overrides.to_vec(),
        robot: Robot {
            model: lexical(report.robot_model).display().to_string(),
            ee: report.problem.chain.ee_name().to_string(),
        },
        trajopt_version: env!("CARGO_PKG_VERSION"),
        status: report.solution.status.code(),
        status_message: report.solution.status.message(),
        converged: report.solution.converged(),
        verified: v.passed,
        iterations: report.solution.iterations.len(),
        final_time: finite(v.final_time),
        timings_ms: TimingsJson {
            parse: finite(t.parse),
            ik: finite(t.ik),
            solve: finite(t.solve),
            output: finite(t.output),
            total: finite(t.total),
        },
        waypoints: v
            .waypoints
            .iter()
            .map(|w| WaypointJson {
                name: w.name.clone(),
                node: w.node,
                time: finite(w.time),
                position_error: finite(w.position_error),
                tolerance: finite(w.tolerance),
                orientation_error_deg: finite(w.orientation_error_deg),
                passed: w.passed,
            })
            .collect(),
        checks: Ordered(
            v.checks
                .iter()
                .map(|c| {
                    (
                        c.name.clone(),
                        CheckJson {
                            value: finite(c.value),
                            limit: finite(c.limit),
                            passed: c.passed,
                            pair: c.worst_at.as_ref().map(|w| w.pair.clone()),
                            time: c.worst_at.as_ref().and_then(|w| finite(w.time)),
                        },
                    )
                })
                .collect(),
        ),
        self_collision: {
            let names = |[a, b]: [usize; 2]| {
                let capsules = &report.problem.capsules;
                [capsules[a].name.clone(), capsules[b].name.clone()]
            };
            SelfCollisionJson {
                checked: report
                    .problem
                    .self_collision
                    .iter()
                    .map(|&p| names(p))
                    .collect(),
                skipped: report
                    .problem
                    .self_collision_skipped
                    .iter()
                    .map(|(p, reason)| SkippedPairJson {
                        pair: names(*p),
                        reason: reason.clone(),
                    })
                    .collect(),
            }
        },
        violations: Ordered(
            unique_keys(v.violations())
                .map(|(k, x)| (k, finite(x)))
                .collect(),
        ),
        active_constraints: crate::scp::active_constraints(report.problem, &report.solution.nodes),
        starts: (report.solution.starts.iter())
            .map(|s| StartJson {
                index: s.index,
                guess: s.guess.clone(),
                seed: s.seed,
                status: s.status,
                verified: s.verified,
                iterations: s.iterations,
                final_time: finite(s.final_time),
            })
            .collect(),
    }
}

/// The entries with every key that occurs more than once suffixed `#<k>`, k its 0-based position
/// among the entries of its prefix (`waypoint:pre_grasp` twice ⇒ `waypoint:pre_grasp#1`,
/// `waypoint:pre_grasp#3` for waypoints 1 and 3), so that the JSON object has no duplicate keys.
fn unique_keys(entries: Vec<(String, f64)>) -> impl Iterator<Item = (String, f64)> {
    let count = |k: &str| entries.iter().filter(|(e, _)| e == k).count();
    let counts: Vec<usize> = entries.iter().map(|(k, _)| count(k)).collect();
    // The index among the entries of the same kind (waypoints count from the first waypoint).
    let first_waypoint = entries
        .iter()
        .position(|(k, _)| k.starts_with("waypoint:"))
        .unwrap_or(0);
    entries
        .into_iter()
        .zip(counts)
        .enumerate()
        .map(move |(i, ((k, x), n))| {
            if n > 1 {
                let index = if k.starts_with("waypoint:") {
                    i - first_waypoint
                } else {
                    i
                };
                (format!("{k}#{index}"), x)
            } else {
                (k, x)
            }
        })
}

/// `summary.json`, pretty-printed, with a final newline.
pub fn summary_json(report: &Report) -> String {
    let mut s = serde_json::to_string_pretty(&summary(report))
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// summary.json as one compact line, without the newline: what `solve --json` and `sweep --json`
/// print (JSON Lines), with the same keys in the same order as the file.
pub fn summary_line(report: &Report) -> String {
    serde_json::to_string(&summary(report)).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::Run;
    use serde_json::Value;

    #[test]
    fn shared_waypoint_names_get_their_index_in_violations() {
        let entries = vec![
            ("torque".to_string(), 0.0),
            ("waypoint:home".to_string(), 0.0),
            ("waypoint:pre".to_string(), 1.0),
            ("waypoint:grasp".to_string(), 0.0),
            ("waypoint:pre".to_string(), 2.0),
        ];
        let keys: Vec<(String, f64)> = unique_keys(entries).collect();
        assert_eq!(
            keys,
            [
                ("torque".to_string(), 0.0),
                ("waypoint:home".to_string(), 0.0),
                ("waypoint:pre#1".to_string(), 1.0),
                ("waypoint:grasp".to_string(), 0.0),
                ("waypoint:pre#3".to_string(), 2.0),
            ]
        );
    }

    #[test]
    fn model_paths_are_normalised_lexically() {
        let n = |p: &str| lexical(Path::new(p)).display().to_string();
        assert_eq!(n("problems/../robots/./fr3v2.xml"), "robots/fr3v2.xml");
        assert_eq!(n("./a/b/../../c.xml"), "c.xml");
        assert_eq!(n("../../robots/x.urdf"), "../../robots/x.urdf");
        assert_eq!(n("a/../../x.xml"), "../x.xml");
        assert_eq!(n("/work/p/../r/./m.xml"), "/work/r/m.xml");
        assert_eq!(n("/../m.xml"), "/m.xml");
        assert_eq!(n("a/.."), ".");
        let run = Run::passing(0);
        let report = Report {
            robot_model: Path::new("problems/../robots/fr3v2.xml"),
            ..run.report()
        };
        let s: Value = serde_json::from_str(&summary_json(&report)).unwrap();
        assert_eq!(s["robot"]["model"], "robots/fr3v2.xml");
    }

    #[test]
    fn summary_parses_and_has_every_key() {
        // A non-finite value must come out as null.
        let run = Run::failed(f64::NAN);
        let report = Report {
            problem_file: Path::new("problems/planar.toml"),
            robot_model: Path::new("robots/planar.xml"),
            timings: Timings {
                parse: 1.0,
                ik: 2.0,
                solve: f64::INFINITY,
                output: 0.5,
                total: 10.0,
            },
            ..run.report()
        };
        let text = summary_json(&report);
        assert!(!text.contains("NaN") && !text.contains("inf"));
        let s: Value = serde_json::from_str(&text).expect("valid JSON");
        let keys: Vec<&str> = s.as_object().unwrap().keys().map(String::as_str).collect();
        for k in [
            "problem",
            "problem_file",
            "robot",
            "trajopt_version",
            "status",
            "status_message",
            "converged",
            "verified",
            "iterations",
            "final_time",
            "timings_ms",
            "waypoints",
            "checks",
            "violations",
        ] {
            assert!(keys.contains(&k), "missing {k}");
        }
        assert_eq!(s["problem"], "planar_test");
        assert_eq!(s["problem_file"], "problems/planar.toml");
        assert_eq!(s["robot"]["model"], "robots/planar.xml");
        assert_eq!(s["robot"]["ee"], "tip");
        assert_eq!(s["trajopt_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(s["status"], "iteration_limit");
        assert!(s["status_message"].as_str().unwrap().contains("torque"));
        assert_eq!(s["converged"], false);
        assert_eq!(s["verified"], false);
        assert_eq!(s["iterations"], 3);
        assert!((s["final_time"].as_f64().unwrap() - 1.2).abs() < 1e-12);
        assert_eq!(s["timings_ms"]["ik"], 2.0);
        assert!(s["timings_ms"]["solve"].is_null());
        assert_eq!(s["waypoints"].as_array().unwrap().len(), 2);
        assert_eq!(s["waypoints"][1]["name"], "goal");
        assert_eq!(s["waypoints"][1]["passed"], true);
        assert!(s["checks"]["joint_limit"]["value"].is_null());
        assert_eq!(s["checks"]["joint_limit"]["passed"], false);
        assert_eq!(s["checks"]["torque"]["passed"], true);
        assert_eq!(s["checks"]["obstacle:far"]["limit"], 0.0);
        assert_eq!(s["violations"]["torque"], 0.0);
        assert!(s["violations"]["joint_limit"].is_null());
        assert_eq!(s["violations"]["waypoint:goal"], 0.0);
        assert_eq!(
            s["checks"].as_object().unwrap().len(),
            run.verification.checks.len()
        );
        // Top-level keys and checks appear in their documented order in the text.
        let at = |k: &str| text.find(&format!("\"{k}\"")).unwrap();
        assert!(at("problem") < at("robot") && at("checks") < at("violations"));
        assert!(at("joint_limit") < at("torque") && at("torque") < at("dynamics_consistency"));
    }
}
