//! Random benchmark tasks with feasibility certificates, from a base problem file.
//!
//! A task keeps the base's robot, limits, grid, floor, capsules, self-collision, collision
//! margin, output and solver settings, and draws its own content ([`generate`]): 3–6 waypoints
//! at the forward kinematics of random valid joint configurations, 5 mm–2 cm tolerances, 0–2
//! spheres near the motion, orientation windows on some segments. Each task is then certified
//! ([`certificate`]) and given a `time.max` of 2–3 times the certificate's rest-to-rest duration
//! (the straight joint path's when there is no certificate), and the format's default interval
//! bounds (the base's `time.guess` and `time.dilation` are dropped unless
//! [`Base::time_bounds`] keeps them: an explicit lower bound pinned most final times, issue 11).
//!
//! Task `i` of seed `S` draws from `Rng::new(derive_seed(S, i))`, and its planner from streams
//! derived from that task seed, so a task does not depend on how many others are generated or
//! on threads. Same seed, same base and the same place of the output folder relative to the
//! robot file ⇒ byte-identical files.

pub mod certificate;
mod error;
pub mod generate;
mod write;

use std::path::{Component, Path, PathBuf};

use crate::model::RobotModel;
use crate::planning::rng::{Rng, derive_seed};
use crate::problem::{self, Problem};

pub use certificate::Certificate;
pub use error::TaskError;
pub use generate::Content;
pub use write::TimeBounds;

/// Bumped whenever the same seed would give other tasks.
pub const GENERATOR_VERSION: u32 = 2;

/// A base problem file, read and resolved once.
#[derive(Clone, Debug)]
pub struct Base {
    /// The file's name (no directories: the tasks must not depend on where it was read from).
    pub file_name: String,
    /// The problem's name.
    pub name: String,
    pub fnv: u64,
    /// The file as a TOML table.
    table: toml::Table,
    pub problem: Problem,
    model: RobotModel,
    /// The robot model file, absolute.
    model_path: PathBuf,
    /// `time.max` of the base.
    time_max: f64,
    /// Whether the tasks keep the base's `time.guess` and `time.dilation` (default: no).
    pub time_bounds: TimeBounds,
}

impl Base {
    /// Reads, parses and resolves the base problem file. `Err` is a message naming the file.
    pub fn load(path: &Path) -> Result<Base, TaskError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| TaskError::Io { path, source }
        };
        let base_error = |message: String| TaskError::Base {
            path: path.to_path_buf(),
            message,
        };
        let bytes = std::fs::read(path).map_err(io(path))?;
        let text = String::from_utf8(bytes.clone())
            .map_err(|_| base_error("the base problem is not UTF-8 text".into()))?;
        let parsed = problem::parse(path, &text)?;
        let model_path = parsed.model_path();
        let model = crate::model::load(&model_path)?;
        let (problem, _) = problem::resolve(&parsed, &model)?;
        let model_path = std::path::absolute(&model_path).map_err(io(&model_path))?;
        let mut table: toml::Table = text.parse().map_err(|e| base_error(format!("{e}")))?;
        // The grid as nodes per segment: a node count fits only the base's waypoint count.
        let segments = problem.waypoints.len().saturating_sub(1).max(1);
        let mut grid = toml::Table::new();
        grid.insert(
            "nodes_per_segment".into(),
            toml::Value::Integer(((problem.n_nodes - 1) / segments) as i64),
        );
        table.insert("grid".into(), toml::Value::Table(grid));
        Ok(Base {
            file_name: path
                .file_name()
                .map_or_else(|| "base.toml".into(), |n| n.to_string_lossy().into_owned()),
            name: problem.name.clone(),
            fnv: crate::output::fnv1a64(&bytes),
            table,
            time_max: problem.time.max_duration,
            time_bounds: TimeBounds::Default,
            problem,
            model,
            model_path,
        })
    }

    /// Resolves a task's text as the solver would read it from `path`.
    pub fn resolve(&self, path: &Path, text: &str) -> Result<Problem, TaskError> {
        let parsed = problem::parse(path, text)?;
        Ok(problem::resolve(&parsed, &self.model).map(|(p, _)| p)?)
    }
}

/// One generated task.
#[derive(Clone, Debug)]
pub struct Task {
    pub index: usize,
    pub task_seed: u64,
    /// `task-007`.
    pub stem: String,
    pub toml: String,
    /// The certificate JSON, pretty-printed.
    pub certificate_json: String,
    pub certificate: Certificate,
    pub content: Content,
    pub problem: Problem,
}

/// `robot.model` for a task file in `dir`: the model's path relative to `dir` (both made
/// absolute and lexically normalised), or absolute when they share no root.
pub fn model_reference(base: &Base, dir: &Path) -> Result<String, TaskError> {
    let dir = std::path::absolute(dir).map_err(|source| TaskError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    Ok(relative(&normal(&dir), &normal(&base.model_path))
        .to_string_lossy()
        .replace('\\', "/"))
}

fn normal(p: &Path) -> Vec<Component<'_>> {
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

fn relative(from: &[Component], to: &[Component]) -> PathBuf {
    let common = from.iter().zip(to).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return to.iter().collect();
    }
    let mut out = PathBuf::new();
    for _ in common..from.len() {
        out.push("..");
    }
    for c in &to[common..] {
        out.push(c.as_os_str());
    }
    out
}

/// Generates and certifies task `index` of `seed` for a file in `dir` (whose path only serves
/// the robot reference and error messages).
pub fn generate(base: &Base, seed: u64, index: usize, dir: &Path) -> Result<Task, TaskError> {
    let task_seed = derive_seed(seed, index as u64);
    let mut rng = Rng::new(task_seed);
    let start = base.problem.start.as_deref();
    let content = generate::draw(&base.problem, start, &mut rng)?;
    let stem = format!("task-{index:03}");
    let name = format!("{}-seed{seed}-{stem}", base.name);
    let path = dir.join(format!("{stem}.toml"));
    let model = model_reference(base, dir)?;
    let header = |certificate: &str, time: &write::TimeSpec, content: &Content| {
        write::render(
            &base.table,
            &write::Header {
                name: &name,
                index,
                seed,
                task_seed,
                base_file: &base.file_name,
                base_fnv: base.fnv,
                model: &model,
                certificate,
                time,
            },
            content,
        )
    };
    // A provisional time limit first: the paths do not depend on it.
    let provisional = write::TimeSpec {
        max: base.time_max,
        reference: base.time_max,
        reference_kind: "base's time.max",
        scale: 1.0,
        bounds: base.time_bounds,
    };
    let draft = base.resolve(&path, &header("pending", &provisional, &content))?;
    let planner_seed = derive_seed(task_seed, u64::MAX);
    let mut cert = certificate::certify(&draft, &content.configs, planner_seed);
    let (reference, kind) = if cert.segments.iter().all(|s| s.method.is_some()) {
        (
            cert.segments.iter().map(|s| s.duration).sum::<f64>(),
            "certificate's rest-to-rest duration",
        )
    } else {
        (
            certificate::straight_duration(&draft, &cert.configs),
            "straight joint path's rest-to-rest duration (uncertified)",
        )
    };
    // At least a millisecond, rounded up to one.
    let max = (content.time_factor * reference * 1e3).ceil().max(1.0) / 1e3;
    let time = write::TimeSpec {
        max,
        reference,
        reference_kind: kind,
        scale: max / base.time_max,
        bounds: base.time_bounds,
    };
    let summary = |c: &Certificate| match c.method() {
        Some(m) => format!(
            "{} joint path, {:.3} s rest to rest at the limits ({stem}.cert.json)",
            m.name(),
            c.duration
        ),
        None => format!("none ({})", c.reason.as_deref().unwrap_or("not certified")),
    };
    // The final file: judged again on what it says, then written with the verdict.
    let mut text = header(&summary(&cert), &time, &content);
    let problem = base.resolve(&path, &text)?;
    cert.judge(&problem);
    let line = summary(&cert);
    text = header(&line, &time, &content);
    let problem = base.resolve(&path, &text)?;
    let mut json = cert.to_json(&problem, &content.configs);
    json["task"] = stem.clone().into();
    json["task_seed"] = format!("{task_seed:#018x}").into();
    json["generator_version"] = GENERATOR_VERSION.into();
    let certificate_json = serde_json::to_string_pretty(&json)? + "\n";
    Ok(Task {
        index,
        task_seed,
        stem,
        toml: text,
        certificate_json,
        certificate: cert,
        content,
        problem,
    })
}

#[cfg(test)]
mod tests;
