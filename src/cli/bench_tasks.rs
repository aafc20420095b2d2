//! `trajopt bench --tasks N [--seed S] BASE.toml [-j J] [--json] [-o DIR] [--binary PATH]`:
//! generate N random certified tasks from a base problem (see `bench/README.md`), solve each
//! with a `trajopt solve` process, and report success rates, statuses, iterations and wall
//! times.
//!
//! DIR (default `out/bench-<base stem>-seed<S>/`) receives `task-NNN.toml`, `task-NNN.cert.json`,
//! the solver's outputs under `runs/task-NNN/` and `results.jsonl` (the `--json` lines).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde_json::{Value, json};

use trajopt::parallel;
use trajopt::tasks::{self, Base, Task, TimeBounds};

use super::arguments::{count, whole};
use super::print::{note, print, print_line};
use super::{CliError, Outcome};

/// `println!` through [`print_line`]: a closed stdout ends the command (quietly, in `main`).
macro_rules! out {
    ($($arg:tt)*) => {
        print_line(format_args!($($arg)*))?
    };
}

/// `eprintln!` through [`note`], which a closed stderr cannot fail.
macro_rules! say {
    ($($arg:tt)*) => {
        note(format_args!($($arg)*))
    };
}

#[derive(clap::Args, Debug)]
pub struct TaskArgs {
    /// Generate N random tasks from PROBLEM (the base) and solve each (see bench/README.md).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = count::<1>)]
    pub tasks: Option<usize>,
    /// Seed of the task generator (with --tasks).
    #[arg(long, default_value_t = 1, requires = "tasks", allow_negative_numbers = true,
          value_parser = whole::<0>)]
    pub seed: u64,
    /// Tasks generated and solved at once (with --tasks). Wall times are per process; more
    /// jobs than free cores inflate them.
    #[arg(short, long, default_value_t = 1, requires = "tasks", allow_negative_numbers = true,
          value_parser = count::<0>)]
    pub jobs: usize,
    /// Print JSON Lines: one line of the timings; with --tasks, one line per task, then a
    /// summary line.
    #[arg(long)]
    pub json: bool,
    /// Folder of the tasks, certificates and solver outputs (default out/bench-<stem>-seed<S>).
    #[arg(short, long, requires = "tasks")]
    pub out: Option<PathBuf>,
    /// The trajopt binary that solves the tasks (default: this one), for A/B comparisons.
    #[arg(long, requires = "tasks")]
    pub binary: Option<PathBuf>,
    /// Keep the base's time.guess and time.dilation in the tasks, scaled like time.max (default:
    /// the format's defaults, whose interval bounds do not pin the final time).
    #[arg(long, requires = "tasks")]
    pub keep_time_bounds: bool,
    /// Generate and certify the tasks, solve none.
    #[arg(long, requires = "tasks")]
    pub generate_only: bool,
    /// No per-task progress lines on stderr.
    #[arg(short, long, requires = "tasks")]
    pub quiet: bool,
}

/// Most tasks of one run.
const MAX_TASKS: usize = 100_000;

/// One solved (or not) task.
struct Record {
    line: Value,
    certified: bool,
    method: Option<&'static str>,
    status: String,
    exit: Option<i32>,
    iterations: Option<u64>,
    wall_ms: f64,
    obstacles: bool,
    windows: bool,
    pinned: bool,
}

pub fn run(base_path: &Path, n: usize, args: &TaskArgs) -> Result<Outcome, CliError> {
    if n == 0 || n > MAX_TASKS {
        return Err(CliError::argument(
            format!("--tasks {n}: no task to make, or too many"),
            format!("give between 1 and {MAX_TASKS} tasks"),
        ));
    }
    let base = load_base(base_path, args)?;
    let stem = base_path
        .file_stem()
        .map_or_else(|| "base".into(), |s| s.to_string_lossy().into_owned());
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("bench-{stem}-seed{}", args.seed)));
    std::fs::create_dir_all(&dir)
        .map_err(|e| CliError::io(format!("cannot create {}", dir.display()), e))?;
    clear_old_tasks(&dir)?;
    let binary = match &args.binary {
        Some(b) => b.clone(),
        None => std::env::current_exe()
            .map_err(|e| CliError::io("cannot find the trajopt executable", e))?,
    };
    let jobs = args.jobs.max(1);
    let clock = Instant::now();
    let indices: Vec<usize> = (0..n).collect();
    let generated = parallel::map(&indices, jobs, |&i| {
        tasks::generate(&base, args.seed, i, &dir).map_err(|source| CliError::Task {
            context: format!("{}: task {i} of seed {}", base_path.display(), args.seed),
            source: Box::new(source),
        })
    });
    let tasks: Vec<Task> = generated.into_iter().collect::<Result<_, _>>()?;
    for t in &tasks {
        write(&dir.join(format!("{}.toml", t.stem)), &t.toml)?;
        write(
            &dir.join(format!("{}.cert.json", t.stem)),
            &t.certificate_json,
        )?;
    }
    let certified = tasks.iter().filter(|t| t.certificate.certified).count();
    if !args.quiet {
        say!(
            "{n} tasks from {} (seed {}) in {}: {certified} certified; generated in {:.1} s",
            base_path.display(),
            args.seed,
            dir.display(),
            clock.elapsed().as_secs_f64()
        );
    }
    if args.generate_only {
        for t in &tasks {
            let line = task_line(t);
            if args.json {
                out!("{line}");
            }
        }
        return Ok(Outcome::Success);
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let records = parallel::map(&tasks, jobs, |t| {
        let r = solve(t, &dir, &binary);
        let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if !args.quiet {
            say!(
                "[{k:>4}/{n}] {} {:<13} {:<24} exit {:>4} {:>4} iterations {:>8.0} ms",
                t.stem,
                if r.certified {
                    "certified"
                } else {
                    "uncertified"
                },
                r.status,
                r.exit.map_or("-".into(), |c| c.to_string()),
                r.iterations.map_or("-".into(), |c| c.to_string()),
                r.wall_ms
            );
        }
        r
    });
    let summary = summarise(&records, &base, args, &binary);
    let mut lines: String = records.iter().map(|r| format!("{}\n", r.line)).collect();
    lines.push_str(&format!("{}\n", json!({ "summary": summary })));
    write(&dir.join("results.jsonl"), &lines)?;
    if args.json {
        print(&lines)?;
    } else {
        print_report(&summary)?;
    }
    let broken = records
        .iter()
        .filter(|r| !matches!(r.exit, Some(0) | Some(1)))
        .count();
    if broken > 0 {
        say!("error: {broken} tasks were rejected as bad input or crashed (see results.jsonl)");
        return Ok(Outcome::NotVerified);
    }
    Ok(Outcome::Success)
}

/// The base problem, with the time bounds its tasks take.
fn load_base(base_path: &Path, args: &TaskArgs) -> Result<Base, CliError> {
    let mut base = Base::load(base_path).map_err(|source| CliError::Task {
        context: "cannot use the base problem".into(),
        source: Box::new(source),
    })?;
    if args.keep_time_bounds {
        base.time_bounds = TimeBounds::Base;
    }
    Ok(base)
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text)
        .map_err(|e| CliError::io(format!("cannot write {}", path.display()), e))
}

/// Removes the files an earlier run left in `dir` (task-*.toml, task-*.cert.json, runs/,
/// results.jsonl) so that the folder holds this run alone; nothing else is touched.
fn clear_old_tasks(dir: &Path) -> Result<(), CliError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::io(format!("cannot read {}", dir.display()), e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let ours = name.starts_with("task-")
            && (name.ends_with(".toml") || name.ends_with(".cert.json"))
            || name == "results.jsonl";
        if ours {
            let _ = std::fs::remove_file(entry.path());
        }
    }
    let runs = dir.join("runs");
    if runs.is_dir() {
        std::fs::remove_dir_all(&runs)
            .map_err(|e| CliError::io(format!("cannot clear {}", runs.display()), e))?;
    }
    Ok(())
}

/// What the task is, without the solve.
fn task_line(t: &Task) -> Value {
    let c = &t.certificate;
    json!({
        "task": t.stem,
        "certified": c.certified,
        "certificate": c.method().map(|m| m.name()),
        "uncertified_reason": c.reason,
        "waypoints": t.content.configs.len(),
        "spheres": t.content.spheres.len(),
        "windows": t.content.windows.len(),
        "time_max": t.problem.time.max_duration,
        "dilation_lower": t.problem.time.dilation[0],
    })
}

/// Runs `binary solve` on the task and reads its summary.
fn solve(t: &Task, dir: &Path, binary: &Path) -> Record {
    let file = dir.join(format!("{}.toml", t.stem));
    let out = dir.join("runs").join(&t.stem);
    let clock = Instant::now();
    let result = Command::new(binary)
        .arg("solve")
        .arg(&file)
        .arg("-o")
        .arg(&out)
        .arg("--quiet")
        .arg("--json")
        .output();
    let wall_ms = clock.elapsed().as_secs_f64() * 1e3;
    let (exit, summary, stderr) = match result {
        Ok(o) => (
            o.status.code(),
            serde_json::from_slice::<Value>(&o.stdout).ok(),
            String::from_utf8_lossy(&o.stderr).trim().to_string(),
        ),
        Err(e) => (None, None, format!("cannot run {}: {e}", binary.display())),
    };
    let s = summary.unwrap_or(Value::Null);
    let status = match (exit, s["status"].as_str()) {
        (Some(2), _) => "bad_input".to_string(),
        (_, Some(code)) => code.to_string(),
        (None, _) => "crashed".to_string(),
        _ => "no_summary".to_string(),
    };
    let final_time = s["final_time"].as_f64();
    let lower = t.problem.time.dilation[0];
    // Within 1 % of the shortest duration the dilation bounds allow.
    let pinned = final_time.is_some_and(|f| f <= lower * 1.01);
    let failed: Vec<String> = match s["checks"].as_object() {
        Some(checks) => checks
            .iter()
            .filter(|(_, c)| c["passed"] == Value::Bool(false))
            .map(|(k, _)| k.clone())
            .chain(
                s["waypoints"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter(|w| w["passed"] == Value::Bool(false))
                    .map(|w| format!("waypoint:{}", w["name"].as_str().unwrap_or("?"))),
            )
            .collect(),
        None => vec![],
    };
    let mut line = task_line(t);
    let fields = [
        ("status", json!(status)),
        ("exit_code", json!(exit)),
        ("iterations", s["iterations"].clone()),
        ("final_time", s["final_time"].clone()),
        ("at_dilation_lower_bound", json!(pinned)),
        ("verified", s["verified"].clone()),
        ("wall_ms", json!((wall_ms * 10.0).round() / 10.0)),
        ("failed_checks", json!(failed)),
        (
            "status_message",
            match s["status_message"].as_str() {
                Some(m) => json!(m),
                None if !stderr.is_empty() => json!(stderr),
                None => Value::Null,
            },
        ),
    ];
    for (k, v) in fields {
        line[k] = v;
    }
    Record {
        certified: t.certificate.certified,
        method: t.certificate.method().map(|m| m.name()),
        status,
        exit,
        iterations: s["iterations"].as_u64(),
        wall_ms,
        obstacles: !t.content.spheres.is_empty(),
        windows: !t.content.windows.is_empty(),
        pinned,
        line,
    }
}

/// (median, p90, max) by nearest rank: the ⌈p·n⌉-th smallest.
fn quantiles(values: &mut [f64]) -> Value {
    if values.is_empty() {
        return json!({ "median": null, "p90": null, "max": null });
    }
    values.sort_by(f64::total_cmp);
    let rank =
        |p: f64| values[((p * values.len() as f64).ceil() as usize).clamp(1, values.len()) - 1];
    json!({ "median": rank(0.5), "p90": rank(0.9), "max": values[values.len() - 1] })
}

fn rate(records: &[&Record]) -> Value {
    let ok = records.iter().filter(|r| r.exit == Some(0)).count();
    json!({
        "tasks": records.len(),
        "exit_0": ok,
        "percent": if records.is_empty() { Value::Null } else { json!((1000.0 * ok as f64 / records.len() as f64).round() / 10.0) },
    })
}

fn summarise(records: &[Record], base: &Base, args: &TaskArgs, binary: &Path) -> Value {
    let all: Vec<&Record> = records.iter().collect();
    let subset =
        |f: &dyn Fn(&Record) -> bool| -> Vec<&Record> { records.iter().filter(|r| f(r)).collect() };
    let mut statuses: Vec<(String, usize, usize)> = Vec::new();
    for r in records {
        let key = format!(
            "{} (exit {})",
            r.status,
            r.exit.map_or("-".into(), |c| c.to_string())
        );
        match statuses.iter_mut().find(|(k, _, _)| *k == key) {
            Some(s) => {
                s.1 += 1;
                s.2 += usize::from(r.certified);
            }
            None => statuses.push((key, 1, usize::from(r.certified))),
        }
    }
    statuses.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut iterations: Vec<f64> = records
        .iter()
        .filter_map(|r| r.iterations.map(|i| i as f64))
        .collect();
    let mut wall: Vec<f64> = records.iter().map(|r| r.wall_ms).collect();
    let mut wall_ok: Vec<f64> = records
        .iter()
        .filter(|r| r.exit == Some(0))
        .map(|r| r.wall_ms)
        .collect();
    json!({
        "base": base.file_name,
        "seed": args.seed,
        "tasks": records.len(),
        "binary": binary.display().to_string(),
        "jobs": args.jobs.max(1),
        "generator_version": tasks::GENERATOR_VERSION,
        "keep_time_bounds": args.keep_time_bounds,
        "certified": {
            "total": subset(&|r| r.certified).len(),
            "straight": subset(&|r| r.method == Some("straight")).len(),
            "rrt": subset(&|r| r.method == Some("rrt")).len(),
            "uncertified": subset(&|r| !r.certified).len(),
        },
        "success_certified": rate(&subset(&|r| r.certified)),
        "success_all": rate(&all),
        "success_uncertified": rate(&subset(&|r| !r.certified)),
        "success_by_certificate": {
            "straight": rate(&subset(&|r| r.method == Some("straight"))),
            "rrt": rate(&subset(&|r| r.method == Some("rrt"))),
        },
        "success_by_content": {
            "neither": rate(&subset(&|r| !r.obstacles && !r.windows)),
            "windows": rate(&subset(&|r| r.windows)),
            "obstacles": rate(&subset(&|r| r.obstacles)),
        },
        "statuses": statuses.iter().map(|(k, n, c)| json!({ "status": k, "tasks": n, "certified": c })).collect::<Vec<_>>(),
        "at_dilation_lower_bound": subset(&|r| r.pinned).len(),
        "iterations": quantiles(&mut iterations),
        "wall_ms": quantiles(&mut wall),
        "wall_ms_exit_0": quantiles(&mut wall_ok),
    })
}

fn print_report(s: &Value) -> Result<(), CliError> {
    let pct = |v: &Value| {
        format!(
            "{}/{} ({})",
            v["exit_0"],
            v["tasks"],
            v["percent"]
                .as_f64()
                .map_or("–".into(), |p| format!("{p:.1} %"))
        )
    };
    let num = |x: &Value| x.as_f64().map_or("–".into(), |m| format!("{m:.0}"));
    let q = |v: &Value| {
        format!(
            "median {}, p90 {}, max {}",
            num(&v["median"]),
            num(&v["p90"]),
            num(&v["max"])
        )
    };
    let text = |v: &Value| v.as_str().unwrap_or("?").to_string();
    let c = &s["certified"];
    out!(
        "{} tasks from {} (seed {}), solved by {} ({} at once)",
        s["tasks"],
        text(&s["base"]),
        s["seed"],
        text(&s["binary"]),
        s["jobs"]
    );
    out!(
        "certified: {} (straight {}, rrt {}), uncertified {}",
        c["total"],
        c["straight"],
        c["rrt"],
        c["uncertified"]
    );
    out!(
        "success (exit 0), certified tasks: {}",
        pct(&s["success_certified"])
    );
    out!(
        "success (exit 0), all tasks:       {}",
        pct(&s["success_all"])
    );
    out!(
        "  uncertified:                     {}",
        pct(&s["success_uncertified"])
    );
    let by = &s["success_by_certificate"];
    out!(
        "  straight certificate: {}; rrt certificate: {}",
        pct(&by["straight"]),
        pct(&by["rrt"])
    );
    let by = &s["success_by_content"];
    out!(
        "  no sphere or window: {}; with windows: {}; with spheres: {}",
        pct(&by["neither"]),
        pct(&by["windows"]),
        pct(&by["obstacles"])
    );
    out!("statuses:");
    for st in s["statuses"].as_array().into_iter().flatten() {
        out!(
            "  {:<36} {:>5} ({} certified)",
            st["status"].as_str().unwrap_or("?"),
            st["tasks"],
            st["certified"]
        );
    }
    out!(
        "final time within 1 % of the interval lower bound (time.dilation[0]): {} tasks",
        s["at_dilation_lower_bound"]
    );
    out!("iterations: {}", q(&s["iterations"]));
    let fmt_ms = |v: &Value| {
        format!(
            "median {} ms, p90 {} ms, max {} ms",
            num(&v["median"]),
            num(&v["p90"]),
            num(&v["max"])
        )
    };
    out!("wall time (whole process): {}", fmt_ms(&s["wall_ms"]));
    out!(
        "wall time of exit-0 runs:  {}",
        fmt_ms(&s["wall_ms_exit_0"])
    );
    Ok(())
}
