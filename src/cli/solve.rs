//! `trajopt solve PROBLEM… [-o DIR] [-j N] [--set KEY=VALUE]… [--json] [--quiet] [--no-mcap]
//! [--no-plots] [--no-html]`: solve, verify on the dense rollout, write the results
//! (`trajectory.mcap`, `plots/*.svg` and `trajectory.html` unless turned off). Exit 0 when every
//! problem converged and passed every dense check, 1 otherwise (results still written), 2 for
//! bad input (nothing written for it).

use std::collections::HashSet;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use trajopt::output::{self, Report, Timings};
use trajopt::parallel;
use trajopt::problem;
use trajopt::scp::{self, IterationRecord};
use trajopt::verify;

use super::json;
use super::print::{note, print_line};
use super::{CliError, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Problem files (TOML; see docs/problem-format.md).
    #[arg(required = true)]
    problems: Vec<PathBuf>,
    /// Output directory of one problem (default out/<stem>/); with several problems, the
    /// directory that holds one <stem>/ folder each (default out/).
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Problems solved at once.
    #[arg(short, long, default_value_t = 1, allow_negative_numbers = true,
          value_parser = super::arguments::count::<0>)]
    jobs: usize,
    /// Override a problem-file value by its key path (repeatable), e.g. --set scp.lam_vc=200.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print summary.json on stdout as one compact line per problem (JSON Lines), keys in the
    /// file's order.
    #[arg(long)]
    json: bool,
    /// No progress or report on stderr.
    #[arg(short, long)]
    quiet: bool,
    /// Do not write trajectory.mcap.
    #[arg(long)]
    no_mcap: bool,
    /// Do not write plots/*.svg.
    #[arg(long)]
    no_plots: bool,
    /// Do not write trajectory.html.
    #[arg(long)]
    no_html: bool,
    /// Also write trajectory_ros2.mcap (a ROS 2 bag) and trajectory.json (its JointTrajectory);
    /// the problem file's `[output] ros2 = true` asks for them too.
    #[arg(long)]
    ros2: bool,
    /// Link meshes in trajectory.mcap: embed (inside the file), link (file:// URLs) or none.
    #[arg(long, value_name = "embed|link|none", default_value = "embed")]
    meshes: output::Meshes,
}

impl Args {
    /// The optional output files asked for.
    fn extras(&self) -> output::Extras {
        output::Extras {
            mcap: !self.no_mcap,
            plots: !self.no_plots,
            html: !self.no_html,
            ros2: self.ros2,
            meshes: self.meshes,
        }
    }
}

/// One finished run.
pub struct Run {
    pub outcome: Outcome,
    /// summary.json as one line.
    pub summary_line: String,
    /// The report line for stderr.
    pub message: String,
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    if let [problem] = args.problems.as_slice() {
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| Path::new("out").join(stem(problem)));
        let progress = Progress::new(args.quiet);
        let run = solve_one(problem, &out, &args.set, &progress, args.extras())?;
        if args.json {
            print_line(&run.summary_line)?;
        }
        if !args.quiet {
            note(&run.message);
        }
        return Ok(run.outcome);
    }
    let base = args.out.clone().unwrap_or_else(|| PathBuf::from("out"));
    let mut seen = HashSet::new();
    let jobs: Vec<(PathBuf, PathBuf, Vec<String>)> = args
        .problems
        .iter()
        .map(|p| {
            let name = stem(p);
            if !seen.insert(name.clone()) {
                return Err(CliError::argument(
                    format!(
                        "two problems are called '{name}' and would write to the same folder {}",
                        base.join(&name).display()
                    ),
                    "give the problem files distinct names",
                ));
            }
            Ok((p.clone(), base.join(name), args.set.clone()))
        })
        .collect::<Result<_, _>>()?;
    run_batch_with(&jobs, args.jobs, args.json, args.quiet, args.extras())
}

/// Runs `(problem, output dir, overrides)` jobs on `threads` threads, printing results in input
/// order; returns the worst outcome (bad input counts as such: exit code 2). `Err` only when
/// stdout cannot be written.
pub fn run_batch_with(
    jobs: &[(PathBuf, PathBuf, Vec<String>)],
    threads: usize,
    json: bool,
    quiet: bool,
    extras: output::Extras,
) -> Result<Outcome, CliError> {
    let results = parallel::map(jobs, threads.max(1), |(problem, out, set)| {
        solve_one(problem, out, set, &Progress::new(true), extras)
    });
    let mut worst = Outcome::Success;
    for ((problem, _, _), result) in jobs.iter().zip(results) {
        match result {
            Ok(run) => {
                if json {
                    print_line(&run.summary_line)?;
                }
                if !quiet {
                    note(&run.message);
                }
                worst = worst.max(run.outcome);
            }
            Err(error) => {
                if json {
                    print_line(json::line(&json::BadInputLine::new(problem, &error)))?;
                }
                note(format_args!("error: {error}"));
                worst = Outcome::BadInput;
            }
        }
    }
    Ok(worst)
}

/// Solves one problem into `out`. `Err` is bad input (nothing written).
pub fn solve_one(
    problem_file: &Path,
    out: &Path,
    set: &[String],
    progress: &Progress,
    extras: output::Extras,
) -> Result<Run, CliError> {
    let clock = Instant::now();
    let parsed = problem::read_with_overrides(problem_file, set)?;
    let extras = output::Extras {
        ros2: extras.ros2 || parsed.file.output.as_ref().and_then(|o| o.ros2) == Some(true),
        ..extras
    };
    // The fingerprint of the file as read (before any --set) goes into the MCAP metadata, the
    // settings after the overrides.
    let problem_hash = output::fnv1a64(parsed.text().as_bytes());
    let model = problem::load_model(&parsed)?;
    let (problem, settings) = problem::resolve(&parsed, &model)?;
    let ms_parse = ms(clock);

    progress.start(settings.max_iterations);
    let solve_clock = Instant::now();
    // Each start is verified on the dense rollout; the solver keeps the best.
    let dense_check = |nodes: &problem::NodeTrajectory| {
        let dense = verify::rollout(&problem, nodes);
        verify::verify(&problem, nodes, &dense).failures()
    };
    let solution = scp::solve_verified(&problem, &settings, &dense_check, &mut |record| {
        progress.iteration(record)
    });
    let ms_solve = ms(solve_clock);
    progress.finish();

    let output_clock = Instant::now();
    let dense = verify::rollout(&problem, &solution.nodes);
    let verification = verify::verify(&problem, &solution.nodes, &dense);
    let mut report = Report {
        problem: &problem,
        problem_file,
        robot_model: &parsed.model_path(),
        solution: &solution,
        dense: &dense,
        verification: &verification,
        timings: Timings {
            parse: ms_parse,
            ik: solution.ms_initial_guess,
            solve: ms_solve - solution.ms_initial_guess,
            output: 0.0,
            total: 0.0,
        },
        settings: &settings,
        problem_hash,
        overrides: set,
        meshes: &trajopt::kinematics::link_meshes(&model, &problem.chain),
    };
    // Output time covers the rollout and the checks; writing the files themselves is not in it.
    report.timings.output = ms(output_clock);
    report.timings.total = ms(clock);
    output::write_run(out, &report, extras)
        .map_err(|e| CliError::io(format!("cannot write the results to {}", out.display()), e))?;

    // The exit code follows the dense verification (`converged` says the same).
    let verified = verification.passed;
    let checks = if verification.passed {
        "all dense checks pass".to_string()
    } else {
        format!("FAILED checks: {}", verification.failures().join("; "))
    };
    let active = scp::active_constraints(&problem, &solution.nodes);
    let active = if active.is_empty() {
        "no bound active".to_string()
    } else {
        format!("active: {}", active.join(", "))
    };
    let starts = match solution.starts.len() {
        0 | 1 => String::new(),
        n => format!(" ({n} starts)"),
    };
    let message = format!(
        "{}: {}{starts} after {} iterations, final time {:.4} s ({active}), {checks} ({:.0} ms); results in {}",
        problem.name,
        solution.status.message(),
        solution.iterations.len(),
        verification.final_time,
        report.timings.total,
        out.display()
    );
    Ok(Run {
        outcome: if verified {
            Outcome::Success
        } else {
            Outcome::NotVerified
        },
        summary_line: output::summary_line(&report),
        message,
    })
}

/// The file stem of a problem file.
pub fn stem(problem: &Path) -> String {
    problem
        .file_stem()
        .map_or_else(|| "problem".into(), |s| s.to_string_lossy().into_owned())
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Progress on stderr: a bar on a terminal, one plain line per iteration otherwise.
pub struct Progress {
    quiet: bool,
    bar: std::sync::Mutex<Option<ProgressBar>>,
}

impl Progress {
    pub fn new(quiet: bool) -> Self {
        Progress {
            quiet,
            bar: std::sync::Mutex::new(None),
        }
    }

    fn start(&self, max_iterations: usize) {
        if self.quiet || !std::io::stderr().is_terminal() {
            return;
        }
        let bar = ProgressBar::with_draw_target(
            Some(max_iterations as u64),
            ProgressDrawTarget::stderr(),
        );
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} {elapsed} iteration {pos:>3} {msg}")
        {
            bar.set_style(style);
        }
        if let Ok(mut slot) = self.bar.lock() {
            *slot = Some(bar);
        }
    }

    fn iteration(&self, r: &IterationRecord) {
        if self.quiet {
            return;
        }
        let line = format!(
            "t_f {:.4} s  virtual control {:.1e}  buffer {:.1e}  trust weight {:.1e}  {}",
            r.cost,
            r.virtual_control,
            r.buffer,
            r.trust_weight,
            if r.accepted { "accepted" } else { "rejected" }
        );
        match self.bar.lock().ok().as_deref() {
            Some(Some(bar)) => {
                bar.set_position(r.iteration as u64);
                bar.set_message(line);
            }
            _ => note(format_args!("iteration {:>3}  {line}", r.iteration)),
        }
    }

    fn finish(&self) {
        if let Ok(mut slot) = self.bar.lock()
            && let Some(bar) = slot.take()
        {
            bar.finish_and_clear();
        }
    }
}
