//! Writing results: CSV, JSON, atomically.
//!
//! [`write_run`] writes the four result files of a run into one directory through
//! [`atomic::write_outputs`], the only file writer: `trajectory.csv` (the dense rollout),
//! `nodes.csv` (the solver's nodes), `iterations.csv` (one row per SCP iteration) and
//! `summary.json`.

pub mod atomic;
pub mod csv;
pub mod summary;

use std::io;
use std::path::Path;

pub use atomic::write_outputs;
pub use summary::{Timings, summary_json};

use crate::problem::Problem;
use crate::scp::Solution;
use crate::verify::{DenseTrajectory, Verification};

pub const TRAJECTORY_CSV: &str = "trajectory.csv";
pub const NODES_CSV: &str = "nodes.csv";
pub const ITERATIONS_CSV: &str = "iterations.csv";
pub const SUMMARY_JSON: &str = "summary.json";

/// Everything the output files are made of.
#[derive(Clone, Copy, Debug)]
pub struct Report<'a> {
    pub problem: &'a Problem,
    /// The problem file as given on the command line.
    pub problem_file: &'a Path,
    /// The robot model file the problem names.
    pub robot_model: &'a Path,
    pub solution: &'a Solution,
    /// `verify::rollout(problem, &solution.nodes)`.
    pub dense: &'a DenseTrajectory,
    /// `verify::verify(problem, &solution.nodes, dense)`.
    pub verification: &'a Verification,
    pub timings: Timings,
}

/// The four result files, (name, contents), in the order they are written.
pub fn render(report: &Report) -> Vec<(&'static str, String)> {
    let chain = &report.problem.chain;
    vec![
        (TRAJECTORY_CSV, csv::trajectory_csv(chain, report.dense)),
        (NODES_CSV, csv::nodes_csv(chain, &report.solution.nodes)),
        (
            ITERATIONS_CSV,
            csv::iterations_csv(&report.solution.iterations),
        ),
        (SUMMARY_JSON, summary_json(report)),
    ]
}

/// Writes `trajectory.csv`, `nodes.csv`, `iterations.csv` and `summary.json` into `dir`
/// (created if needed), atomically: all or none.
pub fn write_run(dir: &Path, report: &Report) -> io::Result<()> {
    write_outputs(dir, &render(report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scp::{IterationRecord, ScpStatus};
    use crate::verify::{rollout, test_problem, verify};

    #[test]
    fn write_run_writes_the_four_files_and_nothing_else() {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let verification = verify(&problem, &nodes, &dense);
        let solution = Solution {
            status: ScpStatus::Converged,
            nodes,
            iterations: vec![IterationRecord::default(); 2],
            ms_initial_guess: 0.0,
        };
        let report = Report {
            problem: &problem,
            problem_file: Path::new("p.toml"),
            robot_model: Path::new("r.xml"),
            solution: &solution,
            dense: &dense,
            verification: &verification,
            timings: Timings::default(),
        };
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        write_run(&dir, &report).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "iterations.csv",
                "nodes.csv",
                "summary.json",
                "trajectory.csv"
            ]
        );
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(SUMMARY_JSON)).unwrap())
                .unwrap();
        assert_eq!(summary["verified"], true);
        assert_eq!(summary["converged"], true);
        let iterations = std::fs::read_to_string(dir.join(ITERATIONS_CSV)).unwrap();
        assert_eq!(iterations.lines().count(), 3);
        let trajectory = std::fs::read_to_string(dir.join(TRAJECTORY_CSV)).unwrap();
        assert_eq!(trajectory.lines().count(), 1 + dense.time.len());
    }
}
