//! `trajopt bench PROBLEM [--runs N] [--nodes-per-segment 2,4,8,16] [--json]`: how fast `solve`
//! is (`--json`: the same numbers as one JSON line).
//! With `--tasks N`, the benchmark of random tasks generated from PROBLEM instead
//! (`bench_tasks.rs`).
//!
//! Two measurements: the whole `trajopt solve PROBLEM` process, run N times as a child process
//! (median, min, max wall time), and in-process solves for each grid density, with the median
//! time per SCP iteration split into discretisation, assembly and the conic solver.

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use serde::Serialize;

use trajopt::problem::{self, Problem, ScpSettings};
use trajopt::scp::{self, IterationRecord};

use super::arguments::count;
use super::print::print_line;
use super::{CliError, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Problem file (TOML).
    problem: PathBuf,
    /// Whole-process runs of `trajopt solve` to time.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true, value_parser = count::<1>)]
    runs: usize,
    /// Grid densities (nodes per segment between waypoints) for the per-iteration breakdown.
    #[arg(long, value_delimiter = ',', default_value = "2,4,8,16", allow_hyphen_values = true,
          value_parser = count::<1>)]
    nodes_per_segment: Vec<usize>,
    /// Random tasks from PROBLEM instead (--tasks N): bench_tasks.rs.
    #[command(flatten)]
    tasks: super::bench_tasks::TaskArgs,
}

/// `bench --json`: the whole line of one benchmark.
#[derive(Serialize)]
struct BenchJson {
    problem_file: String,
    runs: usize,
    /// Wall time of the whole `trajopt solve` process (ms).
    whole_process_ms: StatsJson,
    densities: Vec<DensityJson>,
}

#[derive(Serialize)]
struct StatsJson {
    median: f64,
    min: f64,
    max: f64,
}

/// One grid density, solved in-process; `null`s when the waypoint nodes do not scale to it.
#[derive(Serialize)]
struct DensityJson {
    nodes_per_segment: usize,
    nodes: Option<usize>,
    iterations: Option<usize>,
    final_time: Option<f64>,
    solve_ms: Option<f64>,
    /// Median per SCP iteration (ms).
    per_iteration_ms: Option<PerIterationJson>,
    status: Option<&'static str>,
}

#[derive(Serialize)]
struct PerIterationJson {
    discretize: f64,
    assemble: f64,
    conic: f64,
    total: f64,
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    if let Some(n) = args.tasks.tasks {
        return super::bench_tasks::run(&args.problem, n, &args.tasks);
    }
    check_sizes(args)?;
    let (problem, settings) = problem::load(&args.problem)?;
    let segments = problem.waypoints.len().saturating_sub(1).max(1);
    if let Some(&nps) = args
        .nodes_per_segment
        .iter()
        .find(|&&nps| nps.saturating_mul(segments) >= problem::sizes::MAX_NODES)
    {
        return Err(CliError::argument(
            format!(
                "--nodes-per-segment {nps}: {segments} segments of {nps} nodes are more than the {} nodes a grid may have",
                problem::sizes::MAX_NODES
            ),
            "use fewer nodes per segment (docs/problem-format.md, \"Size limits\")",
        ));
    }
    let mut wall = whole_process(args)?;
    let (median, min, max) = stats(&mut wall);
    let base_density = density(&problem);
    let densities = args
        .nodes_per_segment
        .iter()
        .map(|&nps| match with_density(&problem, base_density, nps) {
            Some(refined) => solve_at(&refined, &settings, nps),
            None => DensityJson {
                nodes_per_segment: nps,
                nodes: None,
                iterations: None,
                final_time: None,
                solve_ms: None,
                per_iteration_ms: None,
                status: None,
            },
        })
        .collect();
    let bench = BenchJson {
        problem_file: args.problem.display().to_string(),
        runs: args.runs,
        whole_process_ms: StatsJson { median, min, max },
        densities,
    };
    if args.tasks.json {
        print_line(super::json::line(&bench))
    } else {
        print_table(&bench)
    }?;
    Ok(Outcome::Success)
}

/// Wall times (ms) of `args.runs` whole `trajopt solve` processes.
fn whole_process(args: &Args) -> Result<Vec<f64>, CliError> {
    let exe = std::env::current_exe()
        .map_err(|e| CliError::io("cannot find the trajopt executable", e))?;
    let out = std::env::temp_dir().join(format!("trajopt-bench-{}", std::process::id()));
    let mut wall = Vec::with_capacity(args.runs);
    for _ in 0..args.runs {
        let clock = Instant::now();
        let status = Command::new(&exe)
            .arg("solve")
            .arg(&args.problem)
            .arg("--quiet")
            .arg("-o")
            .arg(&out)
            .status()
            .map_err(|e| CliError::io(format!("cannot run {}", exe.display()), e))?;
        wall.push(clock.elapsed().as_secs_f64() * 1e3);
        if let Some(code @ 2) = status.code() {
            let command = format!("trajopt solve {}", args.problem.display());
            return Err(CliError::Child { command, code });
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    Ok(wall)
}

/// Solves `problem` in-process and times its iterations.
fn solve_at(problem: &Problem, settings: &ScpSettings, nps: usize) -> DensityJson {
    let clock = Instant::now();
    let solution = scp::solve(problem, settings, &mut |_| {});
    let solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    let per = |f: fn(&IterationRecord) -> f64| {
        let mut v: Vec<f64> = solution.iterations.iter().map(f).collect();
        stats(&mut v).0
    };
    let (discretize, assemble, conic) = (
        per(|r| r.ms_discretize),
        per(|r| r.ms_assemble),
        per(|r| r.ms_conic),
    );
    DensityJson {
        nodes_per_segment: nps,
        nodes: Some(problem.n_nodes),
        iterations: Some(solution.iterations.len()),
        final_time: solution.nodes.time.last().copied(),
        solve_ms: Some(solve_ms),
        per_iteration_ms: Some(PerIterationJson {
            discretize,
            assemble,
            conic,
            total: discretize + assemble + conic,
        }),
        status: Some(solution.status.code()),
    }
}

/// The human table of a benchmark.
fn print_table(bench: &BenchJson) -> Result<(), CliError> {
    let w = &bench.whole_process_ms;
    print_line(format_args!(
        "whole process `trajopt solve {}`, {} runs: median {:.1} ms (min {:.1}, max {:.1})\n",
        bench.problem_file, bench.runs, w.median, w.min, w.max
    ))?;
    print_line(
        "nodes/segment  nodes  iterations  final time s  solve ms  per iteration ms: discretize  assemble     conic  total",
    )?;
    for d in &bench.densities {
        let nps = d.nodes_per_segment;
        let (Some(nodes), Some(iterations), Some(solve_ms), Some(p), Some(status)) = (
            d.nodes,
            d.iterations,
            d.solve_ms,
            &d.per_iteration_ms,
            d.status,
        ) else {
            print_line(format_args!(
                "{nps:>13}  (the waypoint nodes do not scale to this density)"
            ))?;
            continue;
        };
        print_line(format_args!(
            "{nps:>13}  {nodes:>5}  {iterations:>10}  {:>12.4}  {solve_ms:>8.1}  {:>28.2}  {:>8.2}  {:>8.2}  {:>5.2}   {status}",
            d.final_time.unwrap_or(f64::NAN),
            p.discretize,
            p.assemble,
            p.conic,
            p.total,
        ))?;
    }
    Ok(())
}

/// The most whole-process runs.
const MAX_RUNS: usize = 10_000;

/// `--runs` in 1..=[`MAX_RUNS`], every `--nodes-per-segment` in 1..= the problem format's limit.
fn check_sizes(args: &Args) -> Result<(), CliError> {
    if !(1..=MAX_RUNS).contains(&args.runs) {
        return Err(CliError::argument(
            format!("--runs {}: must be between 1 and {MAX_RUNS}", args.runs),
            "the median of the whole-process times needs at least one run, e.g. --runs 10",
        ));
    }
    let limit = problem::sizes::MAX_NODES_PER_SEGMENT;
    if let Some(&nps) = args
        .nodes_per_segment
        .iter()
        .find(|&&n| !(1..=limit).contains(&n))
    {
        return Err(CliError::argument(
            format!("--nodes-per-segment {nps}: must be between 1 and {limit}"),
            "grid densities, e.g. --nodes-per-segment 2,4,8,16 (the limit is grid.nodes_per_segment's in docs/problem-format.md)",
        ));
    }
    if args.nodes_per_segment.is_empty() {
        return Err(CliError::argument(
            "--nodes-per-segment: no densities given",
            "e.g. --nodes-per-segment 2,4,8,16",
        ));
    }
    Ok(())
}

/// (median, min, max), sorting `values`.
fn stats(values: &mut [f64]) -> (f64, f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let median = if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    };
    (median, values[0], values[n - 1])
}

/// Nodes per segment of a problem whose waypoints are evenly spaced.
fn density(problem: &Problem) -> usize {
    (problem.n_nodes - 1) / (problem.waypoints.len() - 1).max(1)
}

/// The same problem on a grid with `nps` nodes per segment (node indices scaled).
fn with_density(problem: &Problem, base: usize, nps: usize) -> Option<Problem> {
    let scale = |node: usize| node.is_multiple_of(base).then_some(node / base * nps);
    let mut p = problem.clone();
    p.n_nodes = (problem.n_nodes - 1) / base * nps + 1;
    for w in &mut p.waypoints {
        w.node = scale(w.node)?;
    }
    for window in &mut p.orientation_windows {
        window.start = scale(window.start)?;
        window.end = scale(window.end)?;
    }
    Some(p)
}
