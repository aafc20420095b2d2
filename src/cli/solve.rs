//! `trajopt solve PROBLEM [-o DIR] [--json] [--quiet]`: solve, verify on the dense rollout,
//! write the results. Exit 0 when converged and every check holds, 1 otherwise (results still
//! written), 2 for bad input (nothing written).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use trajopt::output::{self, Report, Timings};
use trajopt::problem::resolve;
use trajopt::scp::{self, IterationRecord};
use trajopt::verify;

use super::Outcome;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Problem file (TOML; see docs/problem-format.md).
    problem: PathBuf,
    /// Output directory (default: out/<problem file stem>/).
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Print summary.json to stdout.
    #[arg(long)]
    json: bool,
    /// No progress or report on stderr.
    #[arg(short, long)]
    quiet: bool,
}

pub fn run(args: &Args) -> Result<Outcome, String> {
    let clock = Instant::now();
    let parsed = resolve::read(&args.problem).map_err(|e| e.to_string())?;
    let model = resolve::load_model(&parsed).map_err(|e| e.to_string())?;
    let (problem, settings) = resolve::resolve(&parsed, &model).map_err(|e| e.to_string())?;
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_out_dir(&args.problem));
    let ms_parse = ms(clock);

    let progress = Progress::new(args.quiet, settings.max_iterations);
    let solve_clock = Instant::now();
    let solution = scp::solve(&problem, &settings, &mut |record| {
        progress.iteration(record)
    });
    let ms_solve = ms(solve_clock);
    progress.finish();

    let output_clock = Instant::now();
    let dense = verify::rollout(&problem, &solution.nodes);
    let verification = verify::verify(&problem, &solution.nodes, &dense);
    let mut report = Report {
        problem: &problem,
        problem_file: &args.problem,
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
    };
    // Output time covers the rollout and the checks; writing the files themselves is not in it.
    report.timings.output = ms(output_clock);
    report.timings.total = ms(clock);
    output::write_run(&out_dir, &report)
        .map_err(|e| format!("cannot write the results to {}: {e}", out_dir.display()))?;

    if args.json {
        println!("{}", output::summary_json(&report));
    }
    let verified = solution.converged() && verification.passed;
    if !args.quiet {
        eprintln!(
            "{}: {} after {} iterations, final time {:.4} s, {} ({:.0} ms); results in {}",
            problem.name,
            solution.status.message(),
            solution.iterations.len(),
            verification.final_time,
            if verification.passed {
                "all dense checks pass".to_string()
            } else {
                format!("FAILED checks: {}", verification.failures().join("; "))
            },
            report.timings.total,
            out_dir.display()
        );
    }
    Ok(if verified {
        Outcome::Success
    } else {
        Outcome::NotVerified
    })
}

/// `out/<stem>/` of the problem file.
fn default_out_dir(problem: &Path) -> PathBuf {
    let stem = problem
        .file_stem()
        .map_or_else(|| "problem".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(stem)
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Progress on stderr: a bar on a terminal, one plain line per iteration otherwise.
struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
}

impl Progress {
    fn new(quiet: bool, max_iterations: usize) -> Self {
        if quiet {
            return Progress {
                bar: None,
                plain: false,
            };
        }
        if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(
                Some(max_iterations as u64),
                ProgressDrawTarget::stderr(),
            );
            if let Ok(style) =
                ProgressStyle::with_template("{spinner} {elapsed} iteration {pos:>3} {msg}")
            {
                bar.set_style(style);
            }
            Progress {
                bar: Some(bar),
                plain: false,
            }
        } else {
            Progress {
                bar: None,
                plain: true,
            }
        }
    }

    fn iteration(&self, r: &IterationRecord) {
        let line = format!(
            "t_f {:.4} s  virtual control {:.1e}  buffer {:.1e}  trust weight {:.1e}  {}",
            r.cost,
            r.virtual_control,
            r.buffer,
            r.trust_weight,
            if r.accepted { "accepted" } else { "rejected" }
        );
        if let Some(bar) = &self.bar {
            bar.set_position(r.iteration as u64);
            bar.set_message(line);
        } else if self.plain {
            eprintln!("iteration {:>3}  {line}", r.iteration);
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
