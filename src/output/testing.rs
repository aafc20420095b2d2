//! Fixtures for the output tests: a finished run of the planar test problem
//! ([`crate::verify::test_problem::passing_case`]) to make a [`Report`] of, and a sorted listing
//! of a folder.

use std::path::Path;

use super::{Report, Timings};
use crate::problem::Problem;
use crate::problem::ScpSettings;
use crate::scp::{IterationRecord, ScpStatus, Solution};
use crate::verify::{DenseTrajectory, Verification, rollout, test_problem, verify};

/// Everything a [`Report`] borrows, owned.
pub struct Run {
    pub problem: Problem,
    pub solution: Solution,
    pub dense: DenseTrajectory,
    pub verification: Verification,
    pub settings: ScpSettings,
}

impl Run {
    /// The passing case, converged and verified, after `iterations` (default) SCP iterations.
    pub fn passing(iterations: usize) -> Run {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let verification = verify(&problem, &nodes, &dense);
        Run {
            problem,
            solution: Solution {
                status: ScpStatus::Converged,
                nodes,
                iterations: vec![IterationRecord::default(); iterations],
                ms_initial_guess: 0.0,
                starts: Vec::new(),
            },
            dense,
            verification,
            settings: ScpSettings::default(),
        }
    }

    /// The same trajectory stopped at the iteration limit (torque violated) after 3 iterations,
    /// its first check (the joint limits) failed with `value`.
    pub fn failed(value: f64) -> Run {
        let mut run = Run::passing(3);
        run.solution.status = ScpStatus::IterationLimit {
            violated: "torque".into(),
        };
        run.verification.checks[0].value = value;
        run.verification.checks[0].passed = false;
        run.verification.passed = false;
        run
    }

    /// The run's report: problem file `p.toml`, robot `r.xml`, zero timings and hash, no
    /// overrides or meshes (override fields with `Report { .., ..run.report() }`).
    pub fn report(&self) -> Report<'_> {
        Report {
            problem: &self.problem,
            problem_file: Path::new("p.toml"),
            robot_model: Path::new("r.xml"),
            solution: &self.solution,
            dense: &self.dense,
            verification: &self.verification,
            timings: Timings::default(),
            settings: &self.settings,
            problem_hash: 0,
            overrides: &[],
            meshes: &[],
        }
    }
}

/// The names in `dir`, sorted.
pub fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("a readable folder")
        .map(|e| {
            e.expect("a folder entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}
