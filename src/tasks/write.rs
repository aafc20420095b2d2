//! A task as a standalone, commented TOML problem file.
//!
//! Everything but the task's own content is the base file's, copied key by key (comments do not
//! survive the copy): the top-level settings, `[robot]` (with `model` re-pointed relative to the
//! task file), `[limits]`, `[grid]` (as `nodes_per_segment`), `[floor]`, `[[capsules]]`,
//! `[self_collision]`, `[output]`, `[scp]` and any other table. The base's `name`,
//! `[[waypoints]]`, `[[orientation_windows]]` and `[[obstacles]]` are replaced, and in `[time]`
//! `max` is the task's. The base's `guess` and `dilation` are dropped, so that the task takes the
//! format's defaults (`guess = max`, interval bounds that do not pin the final time: issue 11);
//! with [`TimeBounds::Base`] they are kept, scaled by the same factor as `max`.

use std::fmt::Write as _;

use super::generate::{
    Content, DECIMALS_ANGLE, DECIMALS_LENGTH, DECIMALS_QUATERNION, DECIMALS_TIME,
    DECIMALS_TOLERANCE, rounded,
};

/// What the file header and `[time]` say beyond the content.
pub struct Header<'a> {
    pub name: &'a str,
    pub index: usize,
    pub seed: u64,
    pub task_seed: u64,
    pub base_file: &'a str,
    pub base_fnv: u64,
    /// `robot.model` relative to the task file.
    pub model: &'a str,
    /// One line on the certificate, e.g. "straight joint path, 1.234 s rest to rest".
    pub certificate: &'a str,
    pub time: &'a TimeSpec,
}

/// The task's `[time]` table.
pub struct TimeSpec {
    pub max: f64,
    /// The duration `max` is a multiple of, and what it is.
    pub reference: f64,
    pub reference_kind: &'static str,
    /// `max / base max`, applied to the base's `guess` and `dilation` when they are kept.
    pub scale: f64,
    pub bounds: TimeBounds,
}

/// Where a task's `time.guess` and `time.dilation` come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TimeBounds {
    /// The format's defaults: the base's are dropped.
    #[default]
    Default,
    /// The base's, scaled like `max` (`bench --keep-time-bounds`).
    Base,
}

const CORE: [&str; 10] = [
    "name",
    "robot",
    "limits",
    "grid",
    "waypoints",
    "orientation_windows",
    "floor",
    "obstacles",
    "capsules",
    "time",
];

fn fixed(x: f64, decimals: i32) -> String {
    format!("{:.*}", decimals.max(0) as usize, rounded(x, decimals))
}

fn vector(v: &[f64], decimals: i32) -> String {
    let parts: Vec<String> = v.iter().map(|x| fixed(*x, decimals)).collect();
    format!("[{}]", parts.join(", "))
}

/// A TOML value as toml writes it (one line for arrays).
fn toml_value(v: &toml::Value) -> String {
    let mut t = toml::Table::new();
    t.insert("v".into(), v.clone());
    let text = toml::to_string(&t).unwrap_or_default();
    text.trim_end()
        .strip_prefix("v = ")
        .unwrap_or(&text)
        .to_string()
}

/// Whether a value is an array of tables (`[[name]]`), which must come after the top level.
fn tables(v: &toml::Value) -> bool {
    v.as_array()
        .is_some_and(|a| !a.is_empty() && a.iter().all(toml::Value::is_table))
}

/// `[name]` and its keys, as toml writes a one-table document.
fn section(out: &mut String, name: &str, table: &toml::Table) {
    let mut doc = toml::Table::new();
    doc.insert(name.into(), toml::Value::Table(table.clone()));
    out.push_str(&toml::to_string(&doc).unwrap_or_default());
}

/// The file text. `base` is the base file's table with `robot.model` and the grid already
/// adjusted (see [`super::Base`]).
pub fn render(base: &toml::Table, h: &Header, c: &Content) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# trajopt benchmark task {} of seed {} (task seed {:#018x}), generator version {}.",
        h.index,
        h.seed,
        h.task_seed,
        super::GENERATOR_VERSION
    );
    let _ = writeln!(
        o,
        "# Base: {} (FNV-1a 64 {:016x}): its robot, limits, grid, floor, capsules, self-collision,",
        h.base_file, h.base_fnv
    );
    o.push_str("# collision margin, output and solver settings. Random: the waypoints (FK of random valid\n");
    o.push_str("# joint configurations), tolerances, spheres, orientation windows and time.max.\n");
    let _ = writeln!(o, "# Certificate: {}.", h.certificate);
    o.push_str("# Made by `trajopt bench --tasks N --seed S BASE`; see bench/README.md. Format: docs/problem-format.md.\n\n");
    let _ = writeln!(o, "name = \"{}\"", h.name);
    for (k, v) in base {
        if !CORE.contains(&k.as_str()) && !v.is_table() && !tables(v) {
            let _ = writeln!(o, "{k} = {}", toml_value(v));
        }
    }
    o.push('\n');
    if let Some(toml::Value::Table(robot)) = base.get("robot") {
        o.push_str("# robot.model is relative to this file.\n");
        let mut robot = robot.clone();
        robot.insert("model".into(), toml::Value::String(h.model.into()));
        section(&mut o, "robot", &robot);
        o.push('\n');
    }
    for name in ["limits", "grid"] {
        if let Some(toml::Value::Table(t)) = base.get(name) {
            section(&mut o, name, t);
            o.push('\n');
        }
    }
    waypoints(&mut o, c);
    windows(&mut o, c);
    if let Some(toml::Value::Table(t)) = base.get("floor") {
        section(&mut o, "floor", t);
        o.push('\n');
    }
    spheres(&mut o, c);
    if let Some(toml::Value::Array(caps)) = base.get("capsules") {
        let mut doc = toml::Table::new();
        doc.insert("capsules".into(), toml::Value::Array(caps.clone()));
        o.push_str(&toml::to_string(&doc).unwrap_or_default());
        o.push('\n');
    }
    time(&mut o, base, h.time);
    for (k, v) in base {
        if CORE.contains(&k.as_str()) {
            continue;
        }
        if let toml::Value::Table(t) = v {
            section(&mut o, k, t);
            o.push('\n');
        } else if tables(v) {
            let mut doc = toml::Table::new();
            doc.insert(k.clone(), v.clone());
            o.push_str(&toml::to_string(&doc).unwrap_or_default());
            o.push('\n');
        }
    }
    while o.ends_with("\n\n") {
        o.pop();
    }
    o
}

fn waypoints(o: &mut String, c: &Content) {
    o.push_str(
        "# Waypoint i is the forward kinematics of configuration q (rad / m, chain order): its\n",
    );
    o.push_str(
        "# position, and its orientation (which seeds the solver's IK; not a constraint).\n",
    );
    for (i, q) in c.configs.iter().enumerate() {
        let r = c.orientations[i];
        let _ = writeln!(o, "[[waypoints]]\nname = \"wp{i}\"");
        let _ = writeln!(
            o,
            "position = {}",
            vector(c.positions[i].as_slice(), DECIMALS_LENGTH)
        );
        let _ = writeln!(
            o,
            "orientation_wxyz = {}",
            vector(&[r.w, r.i, r.j, r.k], DECIMALS_QUATERNION)
        );
        let _ = writeln!(
            o,
            "tolerance = {}   # m",
            fixed(c.tolerances[i], DECIMALS_TOLERANCE)
        );
        let _ = writeln!(o, "# q = {}\n", vector(q, 6));
    }
}

fn windows(o: &mut String, c: &Content) {
    if c.windows.is_empty() {
        return;
    }
    o.push_str(
        "# Windows over one segment each, target the orientation at the segment's start; the end\n",
    );
    o.push_str("# configuration is drawn inside the window (see bench/README.md).\n");
    for w in &c.windows {
        let t = w.target;
        let _ = writeln!(
            o,
            "[[orientation_windows]]\nname = \"win{}\"\nfrom = {}\nto = {}",
            w.from,
            w.from,
            w.from + 1
        );
        let _ = writeln!(
            o,
            "target_wxyz = {}",
            vector(&[t.w, t.i, t.j, t.k], DECIMALS_QUATERNION)
        );
        let _ = writeln!(
            o,
            "max_angle_deg = {}   # wp{} drawn within {:.3}° of wp{}'s orientation{}\n",
            fixed(w.max_angle_deg, DECIMALS_ANGLE),
            w.from + 1,
            w.end_angle_deg,
            w.from,
            if w.connected {
                ", reached from it within the window by the planner"
            } else {
                "; the planner found no motion within the window"
            }
        );
    }
}

fn spheres(o: &mut String, c: &Content) {
    if c.spheres.is_empty() {
        return;
    }
    o.push_str(
        "# Spheres near the straight joint path between two waypoints, clear of every capsule at\n",
    );
    o.push_str("# every waypoint configuration (with the collision margin).\n");
    for (k, s) in c.spheres.iter().enumerate() {
        let _ = writeln!(o, "[[obstacles]]\nname = \"ball{k}\"");
        let _ = writeln!(
            o,
            "center = {}",
            vector(s.center.as_slice(), DECIMALS_LENGTH)
        );
        let _ = writeln!(o, "radius = {}", fixed(s.radius, DECIMALS_LENGTH));
        let _ = writeln!(
            o,
            "# {:.3} m from capsule {}'s axis at {:.0} % of the straight path wp{} → wp{}\n",
            s.offset,
            s.capsule,
            100.0 * s.along,
            s.segment,
            s.segment + 1
        );
    }
}

fn time(o: &mut String, base: &toml::Table, t: &TimeSpec) {
    let base_time = match base.get("time") {
        Some(toml::Value::Table(tt)) => tt.clone(),
        _ => toml::Table::new(),
    };
    let bounds = ["guess", "dilation"];
    let dropped: Vec<&str> = bounds
        .into_iter()
        .filter(|k| t.bounds == TimeBounds::Default && base_time.contains_key(*k))
        .collect();
    if !dropped.is_empty() {
        let [lo, hi] = crate::problem::DEFAULT_DILATION;
        let _ = writeln!(
            o,
            "# The base's time.{} left out: the format's defaults, guess = max and dilation =",
            dropped.join(" and time.")
        );
        let _ = writeln!(
            o,
            "# [{lo}, {hi}] · guess = [{}, {}] s, let the robot's limits set the final time, not an",
            fixed(lo * t.max, DECIMALS_TIME + 2),
            fixed(hi * t.max, DECIMALS_TIME + 2),
        );
        o.push_str(
            "# interval lower bound (issue 11); `bench --keep-time-bounds` keeps the base's.\n",
        );
    }
    o.push_str("[time]\n");
    let _ = writeln!(
        o,
        "max = {}   # s: {:.3} × the {} ({:.3} s)",
        fixed(t.max, DECIMALS_TIME),
        t.max / t.reference,
        t.reference_kind,
        t.reference
    );
    let scaled = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
    for (k, v) in &base_time {
        match k.as_str() {
            "max" => {}
            _ if dropped.contains(&k.as_str()) => {}
            "guess" => {
                if let Some(g) = scaled(v) {
                    let _ = writeln!(
                        o,
                        "guess = {}   # the base's, scaled like max",
                        fixed(g * t.scale, 6)
                    );
                }
            }
            "dilation" => {
                let d: Vec<f64> = v
                    .as_array()
                    .map(|a| a.iter().filter_map(scaled).map(|x| x * t.scale).collect())
                    .unwrap_or_default();
                let _ = writeln!(
                    o,
                    "dilation = {}   # the base's, scaled like max (--keep-time-bounds)",
                    vector(&d, 6)
                );
            }
            _ => {
                let _ = writeln!(o, "{k} = {}", toml_value(v));
            }
        }
    }
    o.push('\n');
}
