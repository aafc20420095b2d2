//! Writing results: CSV, JSON, MCAP and SVG plots, atomically.
//!
//! [`write_run`] writes the result files of a run into one directory through
//! [`atomic::write_rendered`], the only file writer: `trajectory.csv` (the dense rollout),
//! `nodes.csv` (the solver's nodes), `iterations.csv` (one row per SCP iteration),
//! `summary.json`, and unless turned off by [`Extras`] `trajectory.mcap` (for Foxglove, see
//! [`mod@mcap`]), `plots/*.svg` (see [`plots`]) and `trajectory.html` (a self-contained animated
//! view, see [`html`]); when asked for ([`Extras::ros2`]), `trajectory_ros2.mcap` (a ROS 2 bag,
//! see [`ros2`]) and `trajectory.json` (its `JointTrajectory` as JSON, see
//! [`trajectory_json`]). Every file, column, key and channel is documented in
//! `docs/outputs.md`.

pub mod atomic;
pub mod csv;
pub mod html;
pub mod mcap;
pub mod plots;
pub mod ros2;
pub mod summary;
#[cfg(test)]
pub(crate) mod testing;
pub mod tf;
pub mod trajectory_json;

use std::io;
use std::path::Path;

pub use atomic::{remove_pending, write_outputs};
pub use summary::{Timings, summary_json, summary_line};

use crate::kinematics::LinkMesh;
use crate::parallel;
use crate::problem::Problem;
use crate::problem::ScpSettings;
use crate::scp::Solution;
use crate::verify::{DenseTrajectory, Verification};

pub const TRAJECTORY_CSV: &str = "trajectory.csv";
pub const NODES_CSV: &str = "nodes.csv";
pub const ITERATIONS_CSV: &str = "iterations.csv";
pub const SUMMARY_JSON: &str = "summary.json";
pub const TRAJECTORY_MCAP: &str = "trajectory.mcap";
pub const TRAJECTORY_ROS2_MCAP: &str = "trajectory_ros2.mcap";
pub const TRAJECTORY_JSON: &str = "trajectory.json";
pub const TRAJECTORY_HTML: &str = "trajectory.html";
pub const CONVERGENCE_SVG: &str = "plots/convergence.svg";
pub const JOINTS_SVG: &str = "plots/joints.svg";
pub const EE_PATH_SVG: &str = "plots/ee_path.svg";

/// Every file a run may write: a results folder holding only these (or nothing) is replaced by
/// the next run into it; any other file in it makes the run refuse the folder.
pub const ALL_OUTPUTS: &[&str] = &[
    TRAJECTORY_CSV,
    NODES_CSV,
    ITERATIONS_CSV,
    SUMMARY_JSON,
    TRAJECTORY_MCAP,
    TRAJECTORY_ROS2_MCAP,
    TRAJECTORY_JSON,
    TRAJECTORY_HTML,
    CONVERGENCE_SVG,
    JOINTS_SVG,
    EE_PATH_SVG,
];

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
    /// The solver settings of the run (recorded in the MCAP metadata).
    pub settings: &'a ScpSettings,
    /// [`fnv1a64`] of the problem file's bytes (in summary.json and the MCAP metadata).
    pub problem_hash: u64,
    /// `--set KEY=VALUE` overrides applied on top of the file.
    pub overrides: &'a [String],
    /// Link meshes whose files exist (drawn in the MCAP's `/robot`).
    pub meshes: &'a [LinkMesh],
}

/// How `trajectory.mcap` carries the link meshes whose files exist.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Meshes {
    /// The files' bytes inside the recording: it shows the meshes on any machine.
    #[default]
    Embed,
    /// `file://` URLs of the files: a small recording that shows them where the files are.
    Link,
    /// No meshes (the problem's capsules only).
    None,
}

impl std::str::FromStr for Meshes {
    type Err = String;

    /// `embed`, `link` or `none`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "embed" => Ok(Meshes::Embed),
            "link" => Ok(Meshes::Link),
            "none" => Ok(Meshes::None),
            _ => Err(format!(
                "'{s}' is not a mesh mode: use embed (meshes inside the MCAP), link (file:// URLs) \
                 or none"
            )),
        }
    }
}

/// Which of the optional files [`render`] makes besides the CSV and JSON files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Extras {
    /// `trajectory.mcap`.
    pub mcap: bool,
    /// `plots/convergence.svg`, `plots/joints.svg`, `plots/ee_path.svg`.
    pub plots: bool,
    /// `trajectory.html`.
    pub html: bool,
    /// `trajectory_ros2.mcap` and `trajectory.json`.
    pub ros2: bool,
    /// The link meshes in `trajectory.mcap`.
    pub meshes: Meshes,
}

impl Default for Extras {
    /// Every file written by default: all but the ROS 2 ones; meshes embedded.
    fn default() -> Self {
        Extras {
            mcap: true,
            plots: true,
            html: true,
            ros2: false,
            meshes: Meshes::Embed,
        }
    }
}

/// FNV-1a, 64 bit: a stable fingerprint of a file's bytes (not a cryptographic hash).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Renders one result file.
type Renderer<'r> = Box<dyn Fn() -> io::Result<Vec<u8>> + Sync + 'r>;

/// The result files, (name, renderer), in the order they are written: the four CSV/JSON files,
/// then `trajectory.mcap`, the plots and `trajectory.html` as `extras` asks.
fn renderers<'r>(report: &'r Report, extras: Extras) -> Vec<(&'static str, Renderer<'r>)> {
    let chain = &report.problem.chain;
    let iterations = &report.solution.iterations;
    let mut files: Vec<(&'static str, Renderer)> = vec![
        (
            TRAJECTORY_CSV,
            Box::new(|| Ok(csv::trajectory_csv(chain, report.dense).into_bytes())),
        ),
        (
            NODES_CSV,
            Box::new(|| Ok(csv::nodes_csv(chain, &report.solution.nodes).into_bytes())),
        ),
        (
            ITERATIONS_CSV,
            Box::new(|| Ok(csv::iterations_csv(iterations).into_bytes())),
        ),
        (
            SUMMARY_JSON,
            Box::new(|| Ok(summary_json(report).into_bytes())),
        ),
    ];
    if extras.mcap {
        let meshes = extras.meshes;
        files.push((
            TRAJECTORY_MCAP,
            Box::new(move || mcap::trajectory_mcap(report, meshes)),
        ));
    }
    if extras.ros2 {
        files.push((
            TRAJECTORY_ROS2_MCAP,
            Box::new(|| ros2::trajectory_ros2_mcap(report)),
        ));
        files.push((
            TRAJECTORY_JSON,
            Box::new(|| Ok(trajectory_json::trajectory_json(report).into_bytes())),
        ));
    }
    if extras.plots {
        let problem = report.problem;
        files.push((
            CONVERGENCE_SVG,
            Box::new(|| Ok(plots::convergence_svg(iterations, report.settings)?.into_bytes())),
        ));
        files.push((
            JOINTS_SVG,
            Box::new(|| Ok(plots::joints_svg(problem, report.dense)?.into_bytes())),
        ));
        files.push((
            EE_PATH_SVG,
            Box::new(|| Ok(plots::ee_path_svg(problem, report.dense)?.into_bytes())),
        ));
    }
    if extras.html {
        files.push((TRAJECTORY_HTML, Box::new(|| html::trajectory_html(report))));
    }
    files
}

/// The result files, (name, contents), in the order they are written (see [`write_run`]),
/// rendered on the available processors.
pub fn render(report: &Report, extras: Extras) -> io::Result<Vec<(&'static str, Vec<u8>)>> {
    parallel::map(
        &renderers(report, extras),
        parallel::threads(),
        |(name, render)| render().map(|bytes| (*name, bytes)),
    )
    .into_iter()
    .collect()
}

/// Writes the files of [`render`] as the folder `dir` (created if needed), atomically: the
/// folder is one complete run, this one or the earlier one (see `atomic.rs`).
/// Files are rendered and written on the available processors, a file's flush to disk
/// overlapping the rendering of others.
pub fn write_run(dir: &Path, report: &Report, extras: Extras) -> io::Result<()> {
    let files = renderers(report, extras);
    let names: Vec<&str> = files.iter().map(|(name, _)| *name).collect();
    atomic::write_rendered(dir, &names, ALL_OUTPUTS, |i| files[i].1())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::{Run, listing};

    #[test]
    fn fnv1a64_matches_the_reference_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn write_run_writes_the_four_files_and_nothing_else_without_extras() {
        let run = Run::passing(2);
        let report = run.report();
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let none = Extras {
            mcap: false,
            plots: false,
            html: false,
            ..Extras::default()
        };
        write_run(&dir, &report, none).unwrap();
        assert_eq!(
            listing(&dir),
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
        assert_eq!(trajectory.lines().count(), 1 + run.dense.time.len());

        // With the extras: the MCAP file and the plots, in the same write.
        write_run(&dir, &report, Extras::default()).unwrap();
        assert_eq!(
            listing(&dir),
            [
                "iterations.csv",
                "nodes.csv",
                "plots",
                "summary.json",
                "trajectory.csv",
                "trajectory.html",
                "trajectory.mcap"
            ]
        );
        for plot in [CONVERGENCE_SVG, JOINTS_SVG, EE_PATH_SVG] {
            let svg = std::fs::read_to_string(dir.join(plot)).unwrap();
            assert!(svg.contains("<svg"), "{plot}");
        }
        assert!(!std::fs::read(dir.join(TRAJECTORY_MCAP)).unwrap().is_empty());

        // The ROS 2 files only when asked for.
        let ros2 = Extras { ros2: true, ..none };
        let dir = tmp.path().join("ros2");
        write_run(&dir, &report, ros2).unwrap();
        assert_eq!(
            listing(&dir),
            [
                "iterations.csv",
                "nodes.csv",
                "summary.json",
                "trajectory.csv",
                "trajectory.json",
                "trajectory_ros2.mcap"
            ]
        );
    }
}
