//! Problem file + robot model ⇒ [`Problem`] + [`ScpSettings`]: names resolved to indices, units
//! converted, defaults applied, every value checked. The only source of [`ProblemError`]s.
//!
//! Positions: errors of the TOML parser and of deserialisation carry toml's byte span; errors
//! found here carry a key path (`waypoints[2].tolerance`) that is looked up in a spanned parse of
//! the same text ([`toml::de::DeTable`]), so every error points at the offending value, or at
//! the table that lacks a key.

use std::ops::Range;
use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use toml::de::{DeTable, DeValue};

use super::error::ProblemError;
use super::file::{FromModel, JointValues, ObstacleEntry, PerJoint, ProblemFile, WaypointRef};
use super::overrides::Override;
use super::{
    JointLimits, Keypoint, LinkCapsule, Obstacle, OrientationWindow, Problem, ScpSettings, Shape,
    TimeBounds, Waypoint,
};
use crate::kinematics::{Chain, fk};
use crate::model::{ModelError, RobotModel};

/// Default output sample period (s).
pub const DEFAULT_SAMPLE_PERIOD: f64 = 0.01;
/// Default time-dilation bounds, as fractions of `time.guess`.
pub const DEFAULT_DILATION: [f64; 2] = [0.3, 3.0];

/// A problem file that has been read and deserialised, with the text kept for error positions.
#[derive(Clone, Debug)]
pub struct ParsedProblem {
    pub file: ProblemFile,
    /// The problem file's path, as given.
    pub path: PathBuf,
    /// The file's text, for positions in messages.
    text: String,
    /// `--set` overrides applied on top of the file.
    pub overrides: Vec<Override>,
}

impl ParsedProblem {
    /// The robot model file: `robot.model`, relative to the problem file's directory.
    pub fn model_path(&self) -> PathBuf {
        let model = Path::new(&self.file.robot.model);
        if model.is_absolute() {
            return model.to_path_buf();
        }
        match self.path.parent() {
            Some(dir) => dir.join(model),
            None => model.to_path_buf(),
        }
    }

    /// An error at `key` (dotted/indexed path), positioned at its value in the file or, when the
    /// key is absent, at the closest enclosing table that is present.
    pub fn error(&self, key: &str, message: impl Into<String>) -> ProblemError {
        match self
            .overrides
            .iter()
            .rev()
            .find(|o| key.starts_with(&o.key))
        {
            // The value at fault came from the command line, not from the file.
            Some(o) => ProblemError::new(
                &self.path,
                format!("{} (value from --set {})", message.into(), o.text),
            )
            .with_key(key),
            None => error_at(&self.path, &self.text, key, message),
        }
    }
}

fn error_at(path: &Path, text: &str, key: &str, message: impl Into<String>) -> ProblemError {
    let mut err = ProblemError::new(path, message).with_key(key);
    if let Some(span) = locate(text, key) {
        let (line, col) = line_col(text, span.start);
        err = err.at(line, col);
    }
    err
}

/// Reads and parses the problem file at `path`.
pub fn read(path: &Path) -> Result<ParsedProblem, ProblemError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        let hint = match e.kind() {
            std::io::ErrorKind::NotFound => "check the path of the problem file",
            _ => "check that the path names a readable TOML file",
        };
        ProblemError::new(path, format!("cannot read the problem file: {e}")).with_hint(hint)
    })?;
    parse(path, &text)
}

/// Reads the problem file at `path` with `--set KEY=VALUE` overrides applied to its values.
pub fn read_with_overrides(
    path: &Path,
    overrides: &[String],
) -> Result<ParsedProblem, ProblemError> {
    if overrides.is_empty() {
        return read(path);
    }
    let original = read(path)?;
    let mut table: toml::Table = original
        .text
        .parse()
        .map_err(|e: toml::de::Error| toml_error(path, &original.text, &e, None))?;
    let mut parsed_overrides = Vec::with_capacity(overrides.len());
    for text in overrides {
        let o = Override::parse(text).map_err(|m| ProblemError::new(path, m))?;
        o.apply(&mut table).map_err(|m| {
            ProblemError::new(path, m)
                .with_key(&o.key)
                .with_hint("--set takes a key path of the problem file; see docs/problem-format.md")
        })?;
        parsed_overrides.push(o);
    }
    let text = toml::to_string(&table)
        .map_err(|e| ProblemError::new(path, format!("cannot apply --set: {e}")))?;
    let mut parsed = parse(path, &text).map_err(|mut e| {
        // Positions in the rewritten text mean nothing to the user: name the key and the override.
        e.position = None;
        if let Some(o) = e.key.as_ref().and_then(|k| {
            parsed_overrides
                .iter()
                .rev()
                .find(|o| k.starts_with(&o.key))
        }) {
            e.message = format!("{} (value from --set {})", e.message, o.text);
        }
        e
    })?;
    parsed.text = original.text;
    parsed.overrides = parsed_overrides;
    Ok(parsed)
}

/// Parses problem-file text read from `path`: TOML syntax, then the format's keys and types,
/// then no NaN or infinity anywhere.
pub fn parse(path: &Path, text: &str) -> Result<ParsedProblem, ProblemError> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_error(path, text, &e, None))?;
    let file: ProblemFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let key = key_of(e.path());
        toml_error(path, text, e.inner(), Some(key))
    })?;
    let parsed = ParsedProblem {
        file,
        path: path.to_path_buf(),
        text: text.to_string(),
        overrides: Vec::new(),
    };
    if let Some((key, literal)) = first_non_finite(text) {
        return Err(parsed
            .error(&key, format!("`{literal}` is not allowed: every number must be finite"))
            .with_hint("TOML accepts nan and inf, but no limit, position or setting may be one; write a finite number"));
    }
    Ok(parsed)
}

/// Loads the robot model named by `robot.model`; its errors become errors at that key.
pub fn load_model(parsed: &ParsedProblem) -> Result<RobotModel, ProblemError> {
    let model_path = parsed.model_path();
    crate::model::load(&model_path).map_err(|e| {
        let mut err = parsed.error(
            "robot.model",
            format!("cannot use the robot model: {}", model_error_text(&e)),
        );
        let dir = parsed.path.parent().unwrap_or(Path::new(""));
        let relative = format!(
            "robot.model is relative to the problem file's directory ({})",
            if dir.as_os_str().is_empty() {
                ".".into()
            } else {
                dir.display().to_string()
            }
        );
        err.hint = Some(match &e.hint {
            // The model file itself cannot be read: the loader's hint is about include paths.
            _ if e.file == model_path && e.message.starts_with("cannot read") => relative,
            Some(h) => h.clone(),
            None => relative,
        });
        err
    })
}

/// Resolves a parsed problem file against its (already loaded) robot model.
pub fn resolve(
    parsed: &ParsedProblem,
    model: &RobotModel,
) -> Result<(Problem, ScpSettings), ProblemError> {
    let f = &parsed.file;
    let err = |key: &str, message: String| parsed.error(key, message);

    let name = match &f.name {
        Some(n) if n.trim().is_empty() => return Err(err("name", "must not be empty".into())),
        Some(n) => n.clone(),
        None => parsed
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "problem".into()),
    };

    // Robot and chain.
    let chain = Chain::from_model(model, f.robot.ee.as_deref()).map_err(|e| {
        let key = if f.robot.ee.is_some() {
            "robot.ee"
        } else {
            "robot.model"
        };
        let mut pe = err(key, model_error_text(&e));
        pe.hint = e.hint.clone();
        pe
    })?;
    let nq = chain.dof();
    if nq == 0 {
        return Err(err(
            "robot.ee",
            format!(
                "the chain to end-effector '{}' has no movable joints",
                chain.ee_name()
            ),
        )
        .with_hint("choose an end-effector further from the root"));
    }
    let joint_names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    let per_joint = |key: &str, values: &[f64]| -> Result<(), ProblemError> {
        if values.len() == nq {
            Ok(())
        } else {
            Err(err(
                key,
                format!(
                    "has {} values but the chain has {nq} joints ({})",
                    values.len(),
                    joint_names.join(", ")
                ),
            )
            .with_hint(format!(
                "give one value per joint, in chain order ({nq} values)"
            )))
        }
    };

    // Limits.
    let lim = &f.limits;
    let q_min = position_bounds(parsed, &chain, lim.q_min.as_deref(), "q_min", 0, &per_joint)?;
    let q_max = position_bounds(parsed, &chain, lim.q_max.as_deref(), "q_max", 1, &per_joint)?;
    for i in 0..nq {
        if q_min[i] >= q_max[i] {
            let key = if lim.q_min.is_some() {
                format!("limits.q_min[{i}]")
            } else {
                format!("limits.q_max[{i}]")
            };
            return Err(err(
                &key,
                format!(
                    "joint {}: q_min = {} is not below q_max = {}",
                    joint_names[i], q_min[i], q_max[i]
                ),
            )
            .with_hint("every joint needs q_min < q_max"));
        }
    }
    let qd_max = match &lim.qd_max {
        Some(v) => per_joint_positive(parsed, "limits.qd_max", v, nq, &per_joint)?,
        None => {
            let mut out = Vec::with_capacity(nq);
            for j in chain.joints() {
                match j.velocity {
                    Some(v) if v > 0.0 && v.is_finite() => out.push(v),
                    _ => {
                        return Err(err(
                            "limits.qd_max",
                            format!(
                                "missing, and the model gives no velocity limit for joint {}",
                                j.name
                            ),
                        )
                        .with_hint(
                            "add qd_max = 2.5 (rad/s or m/s for every joint) or an array with one value per joint",
                        ));
                    }
                }
            }
            out
        }
    };
    let tau_max = match &lim.tau_max {
        Some(FromModel::All(v)) => {
            per_joint_positive(parsed, "limits.tau_max", &PerJoint::All(*v), nq, &per_joint)?
        }
        Some(FromModel::Each(v)) => per_joint_positive(
            parsed,
            "limits.tau_max",
            &PerJoint::Each(v.clone()),
            nq,
            &per_joint,
        )?,
        None | Some(FromModel::Model) => {
            let mut out = Vec::with_capacity(nq);
            for j in chain.joints() {
                match j.effort {
                    Some(v) if v > 0.0 && v.is_finite() => out.push(v),
                    other => {
                        let what = match other {
                            Some(v) => format!("an unusable effort limit ({v})"),
                            None => "no effort limit".into(),
                        };
                        return Err(err(
                            "limits.tau_max",
                            format!("\"model\", but the model gives {what} for joint {}", j.name),
                        )
                        .with_hint("give tau_max as a number (N·m or N, every joint) or an array with one value per joint"));
                    }
                }
            }
            out
        }
    };
    let inertia = per_joint_positive(
        parsed,
        "limits.inertia",
        &PerJoint::Each(lim.inertia.clone()),
        nq,
        &per_joint,
    )?;

    // Waypoints and the grid.
    let n_wp = f.waypoints.len();
    if n_wp < 2 {
        return Err(err(
            "waypoints",
            format!("needs at least 2 waypoints (got {n_wp})"),
        )
        .with_hint(
            "add [[waypoints]] tables: the first is reached at the start, the last at the end",
        ));
    }
    let segments = n_wp - 1;
    let nodes_per_segment = grid(parsed, segments)?;
    let n_nodes = nodes_per_segment * segments + 1;
    let mut waypoints = Vec::with_capacity(n_wp);
    for (i, w) in f.waypoints.iter().enumerate() {
        let key = format!("waypoints[{i}]");
        if not_positive(w.tolerance) {
            return Err(err(
                &format!("{key}.tolerance"),
                format!("must be > 0 (got {})", w.tolerance),
            )
            .with_hint("the allowed distance from the position, in metres, e.g. 0.01"));
        }
        let orientation = unit_quaternion(
            parsed,
            &format!("{key}.orientation_wxyz"),
            w.orientation_wxyz,
        )?;
        waypoints.push(Waypoint {
            name: w.name.clone().unwrap_or_else(|| format!("waypoint{i}")),
            node: i * nodes_per_segment,
            position: Vector3::from(w.position),
            tolerance: w.tolerance,
            orientation,
        });
    }

    // Orientation windows.
    let mut orientation_windows = Vec::new();
    for (k, w) in f.orientation_windows.iter().enumerate() {
        let key = format!("orientation_windows[{k}]");
        let from = waypoint_index(parsed, &format!("{key}.from"), &w.from, &waypoints)?;
        let to = waypoint_index(parsed, &format!("{key}.to"), &w.to, &waypoints)?;
        if from >= to {
            return Err(err(
                &format!("{key}.to"),
                format!("must come after from (from = waypoint {from}, to = waypoint {to})"),
            )
            .with_hint("a window spans from an earlier waypoint to a later one"));
        }
        if !(w.max_angle_deg > 0.0 && w.max_angle_deg <= 180.0) {
            return Err(err(
                &format!("{key}.max_angle_deg"),
                format!("must be in (0, 180] degrees (got {})", w.max_angle_deg),
            ));
        }
        let target = match w.target_wxyz {
            Some(q) => unit_quaternion(parsed, &format!("{key}.target_wxyz"), q)?,
            None => waypoints[from].orientation,
        };
        orientation_windows.push(OrientationWindow {
            name: w.name.clone().unwrap_or_else(|| format!("window{k}")),
            start: waypoints[from].node,
            end: waypoints[to].node,
            target,
            max_angle: w.max_angle_deg.to_radians(),
        });
    }

    // Geometry.
    let floor = f.floor.as_ref().map(|fl| fl.z);
    let collision_margin = f.collision_margin.unwrap_or(0.0);
    if collision_margin.is_nan() || collision_margin < 0.0 {
        return Err(err(
            "collision_margin",
            format!("must be ≥ 0 (got {collision_margin})"),
        )
        .with_hint("the safety distance kept from obstacles and between links, in metres"));
    }
    let mut obstacles = Vec::with_capacity(f.obstacles.len());
    for (i, o) in f.obstacles.iter().enumerate() {
        obstacles.push(obstacle(parsed, i, o, collision_margin)?);
    }
    let mut capsules = Vec::with_capacity(f.capsules.len());
    for (i, c) in f.capsules.iter().enumerate() {
        let key = format!("capsules[{i}]");
        let from = keypoint(parsed, &format!("{key}.from"), &c.from, &joint_names)?;
        let to = keypoint(parsed, &format!("{key}.to"), &c.to, &joint_names)?;
        if c.radius.is_nan() || c.radius < 0.0 {
            return Err(err(
                &format!("{key}.radius"),
                format!("must be ≥ 0 (got {})", c.radius),
            )
            .with_hint("the capsule's radius in metres (0 for a bare segment)"));
        }
        capsules.push(LinkCapsule {
            name: c
                .name
                .clone()
                .unwrap_or_else(|| format!("{}-{}", c.from, c.to)),
            from,
            to,
            radius: c.radius,
        });
    }
    match f.robot.capsules.as_deref() {
        None | Some("file") => {}
        Some("model") if !f.capsules.is_empty() => {
            return Err(err("robot.capsules", "\"model\" takes the capsules from the robot model, but the file also lists [[capsules]]".into())
                .with_hint("keep one source: drop the [[capsules]] entries or robot.capsules"));
        }
        Some("model") => capsules = model_capsules(parsed, model, &chain)?,
        Some(other) => {
            return Err(err("robot.capsules", format!("unknown source `{other}`"))
                .with_hint("\"file\" (the [[capsules]] entries, the default) or \"model\" (one capsule per collision geom of the robot model)"));
        }
    }

    // Start and IK seed.
    let start = match &f.robot.start {
        None => None,
        Some(q) => {
            per_joint("robot.start", q)?;
            for i in 0..nq {
                if !(q[i] >= q_min[i] && q[i] <= q_max[i]) {
                    return Err(err(
                        &format!("robot.start[{i}]"),
                        format!(
                            "joint {}: {} is outside the limits [{}, {}]",
                            joint_names[i], q[i], q_min[i], q_max[i]
                        ),
                    )
                    .with_hint("the start configuration must satisfy limits.q_min/q_max"));
                }
            }
            let p = fk(&chain, q).translation.vector;
            let w0 = &waypoints[0];
            let d = (p - w0.position).norm();
            if d > w0.tolerance {
                return Err(err(
                    "robot.start",
                    format!(
                        "puts the end-effector at ({:.4}, {:.4}, {:.4}), {d:.4} m from the first waypoint '{}' (tolerance {} m)",
                        p.x, p.y, p.z, w0.name, w0.tolerance
                    ),
                )
                .with_hint("the first waypoint is reached at node 0, where the arm is at the start: move the waypoint, or drop robot.start to solve for it by IK"));
            }
            Some(q.clone())
        }
    };
    let seed = match &f.robot.ik_seed {
        None => vec![0.0; nq],
        Some(JointValues::Values(v)) => {
            per_joint("robot.ik_seed", v)?;
            v.clone()
        }
        Some(JointValues::Keyframe(k)) => keyframe(parsed, model, k, &joint_names)?,
    };
    let ik_seed: Vec<f64> = (0..nq).map(|i| seed[i].clamp(q_min[i], q_max[i])).collect();
    let (self_collision, self_collision_skipped) =
        self_collision_pairs(parsed, &chain, &capsules, &ik_seed)?;
    let self_collision_margin = collision_margin;

    // Time.
    let t = &f.time;
    if not_positive(t.max) {
        return Err(err("time.max", format!("must be > 0 (got {})", t.max))
            .with_hint("the longest allowed duration, in seconds"));
    }
    let guess = t.guess.unwrap_or(t.max);
    if not_positive(guess) {
        return Err(err("time.guess", format!("must be > 0 (got {guess})")));
    }
    if guess > t.max {
        return Err(err(
            "time.guess",
            format!("{guess} s exceeds time.max = {} s", t.max),
        )
        .with_hint("the initial guess of the duration must be within time.max"));
    }
    let dilation = t
        .dilation
        .unwrap_or([DEFAULT_DILATION[0] * guess, DEFAULT_DILATION[1] * guess]);
    let [lo, hi] = dilation;
    if !(lo > 0.0 && lo < hi) {
        return Err(err(
            "time.dilation",
            format!("[{lo}, {hi}]: need 0 < lower < upper"),
        )
        .with_hint(
            "bounds on the total duration the dilation allows, in seconds, e.g. [1.5, 15.0]",
        ));
    }
    let intervals = (n_nodes - 1) as f64;
    if lo > t.max {
        return Err(err(
            "time.dilation",
            format!(
                "impossible limits: every one of the {} node intervals lasts at least dilation[0]/(N − 1) = {} s, so the trajectory takes at least {lo} s, more than time.max = {} s",
                n_nodes - 1,
                lo / intervals,
                t.max
            ),
        )
        .with_hint(format!(
            "lower time.dilation[0] to at most {} or raise time.max to at least {lo}",
            t.max
        )));
    }
    if guess < lo || guess > hi {
        return Err(err(
            "time.guess",
            format!("{guess} s is outside the dilation bounds [{lo}, {hi}] s"),
        )
        .with_hint("the guessed duration must be one the dilation bounds allow"));
    }
    let time = TimeBounds {
        horizon_guess: guess,
        max_duration: t.max,
        dilation,
    };

    // Output.
    let output_period = f
        .output
        .as_ref()
        .and_then(|o| o.sample_period)
        .unwrap_or(DEFAULT_SAMPLE_PERIOD);
    if not_positive(output_period) {
        return Err(err(
            "output.sample_period",
            format!("must be > 0 (got {output_period})"),
        )
        .with_hint("the period of the dense output trajectory, in seconds, e.g. 0.01"));
    }

    let scp = scp_settings(parsed)?;

    let problem = Problem {
        name,
        chain,
        limits: JointLimits {
            q_min,
            q_max,
            qd_max,
            tau_max,
        },
        inertia,
        n_nodes,
        waypoints,
        start,
        ik_seed,
        orientation_windows,
        floor,
        capsules,
        obstacles,
        self_collision,
        self_collision_margin,
        self_collision_skipped,
        time,
        output_period,
    };
    Ok((problem, scp))
}

/// The model's collision geoms as capsules between points fixed to their links.
fn model_capsules(
    parsed: &ParsedProblem,
    model: &RobotModel,
    chain: &Chain,
) -> Result<Vec<LinkCapsule>, ProblemError> {
    let geoms = crate::kinematics::link_capsules(model, chain).map_err(|e| {
        parsed
            .error(
                "robot.capsules",
                format!(
                    "cannot derive capsules from the model: {}",
                    model_error_text(&e)
                ),
            )
            .with_hint(e.hint.clone().unwrap_or_else(|| {
                "give the capsules in the problem file ([[capsules]]) instead".into()
            }))
    })?;
    if geoms.is_empty() {
        return Err(parsed
            .error(
                "robot.capsules",
                "the model has no collision geoms on the chain",
            )
            .with_hint("give the capsules in the problem file ([[capsules]]) instead"));
    }
    Ok(geoms
        .iter()
        .map(|g| {
            let link = &chain.links()[g.link];
            let point = |p: &Vector3<f64>| Keypoint::Link {
                link: g.link,
                n_joints: link.n_joints,
                home: (link.home * nalgebra::Point3::from(*p)).coords,
            };
            LinkCapsule {
                name: g.name.clone(),
                from: point(&g.a),
                to: point(&g.b),
                radius: g.radius,
            }
        })
        .collect())
}

/// One `[[obstacles]]` entry: its shape from the keys that shape takes.
fn obstacle(
    parsed: &ParsedProblem,
    i: usize,
    o: &ObstacleEntry,
    default_margin: f64,
) -> Result<Obstacle, ProblemError> {
    let key = |k: &str| format!("obstacles[{i}].{k}");
    let shape_name = o.shape.as_deref().unwrap_or("sphere");
    let need = |value: Option<[f64; 3]>, k: &str| {
        value.map(Vector3::from).ok_or_else(|| {
            parsed
                .error(
                    &format!("obstacles[{i}]"),
                    format!("a {shape_name} needs `{k}`"),
                )
                .with_hint(SHAPE_HINT)
        })
    };
    let positive = |value: Option<f64>, k: &str| match value {
        Some(v) if v > 0.0 => Ok(v),
        Some(v) => Err(parsed
            .error(&key(k), format!("must be > 0 (got {v})"))
            .with_hint("a length in metres")),
        None => Err(parsed
            .error(
                &format!("obstacles[{i}]"),
                format!("a {shape_name} needs `{k}`"),
            )
            .with_hint(SHAPE_HINT)),
    };
    let shape = match shape_name {
        "sphere" => Shape::Sphere {
            center: need(o.center, "center")?,
            radius: positive(o.radius, "radius")?,
        },
        "capsule" => Shape::Capsule {
            a: need(o.from, "from")?,
            b: need(o.to, "to")?,
            radius: positive(o.radius, "radius")?,
        },
        "box" => {
            let half_extents = need(o.half_extents, "half_extents")?;
            if half_extents.iter().any(|h| h.is_nan() || *h <= 0.0) {
                return Err(parsed
                    .error(&key("half_extents"), "every half-extent must be > 0")
                    .with_hint("half the box's size along each of its axes, in metres"));
            }
            let rotation = match o.orientation_wxyz {
                None => nalgebra::Rotation3::identity(),
                Some(q) => {
                    unit_quaternion(parsed, &key("orientation_wxyz"), q)?.to_rotation_matrix()
                }
            };
            Shape::Box {
                center: need(o.center, "center")?,
                half_extents,
                rotation,
            }
        }
        "half_space" => {
            let normal = need(o.normal, "normal")?;
            if normal.norm() < 1e-12 {
                return Err(parsed.error(&key("normal"), "the normal has zero length").with_hint("the direction from the obstacle into free space, e.g. [0, 0, 1] for a table top"));
            }
            Shape::HalfSpace {
                point: need(o.point, "point")?,
                normal: normal.normalize(),
            }
        }
        other => {
            return Err(parsed
                .error(&key("shape"), format!("unknown shape `{other}`"))
                .with_hint(SHAPE_HINT));
        }
    };
    let margin = o.margin.unwrap_or(default_margin);
    if margin.is_nan() || margin < 0.0 {
        return Err(parsed
            .error(&key("margin"), format!("must be ≥ 0 (got {margin})"))
            .with_hint("the safety distance in metres"));
    }
    Ok(Obstacle {
        name: o.name.clone().unwrap_or_else(|| format!("obstacle{i}")),
        shape,
        margin,
    })
}

const SHAPE_HINT: &str = "shapes and their keys: sphere (center, radius), capsule (from, to, radius), box (center, half_extents, orientation_wxyz), half_space (point, normal)";

/// Checked capsule pairs, and skipped ones with the reason.
type SelfCollisionPairs = (Vec<[usize; 2]>, Vec<([usize; 2], String)>);

/// The capsule pairs `[self_collision]` keeps apart: every pair except those sharing a keypoint
/// (adjacent links), those the file excludes by name, and those already touching at the IK seed
/// (the home pose), which are reported instead of enforced.
fn self_collision_pairs(
    parsed: &ParsedProblem,
    chain: &Chain,
    capsules: &[LinkCapsule],
    seed: &[f64],
) -> Result<SelfCollisionPairs, ProblemError> {
    let Some(section) = &parsed.file.self_collision else {
        return Ok((Vec::new(), Vec::new()));
    };
    if !section.enabled.unwrap_or(true) {
        return Ok((Vec::new(), Vec::new()));
    }
    let index = |name: &str, key: String| {
        capsules.iter().position(|c| c.name == name).ok_or_else(|| {
            let names: Vec<&str> = capsules.iter().map(|c| c.name.as_str()).collect();
            parsed
                .error(&key, format!("no capsule named '{name}'"))
                .with_hint(format!(
                    "name capsules of [[capsules]]: {}",
                    names.join(", ")
                ))
        })
    };
    let mut excluded = Vec::new();
    for (i, [a, b]) in section.exclude.iter().enumerate() {
        let (a, b) = (
            index(a, format!("self_collision.exclude[{i}][0]"))?,
            index(b, format!("self_collision.exclude[{i}][1]"))?,
        );
        excluded.push([a.min(b), a.max(b)]);
    }
    let frames = crate::kinematics::Frames::new(chain, seed);
    let segment = |c: &LinkCapsule| {
        (
            c.from.position(chain, &frames),
            c.to.position(chain, &frames),
        )
    };
    let (mut pairs, mut skipped) = (Vec::new(), Vec::new());
    for a in 0..capsules.len() {
        for b in a + 1..capsules.len() {
            let (ca, cb) = (&capsules[a], &capsules[b]);
            // Capsules fixed to links are adjacent when their links are (joined by one joint,
            // or welded); keypoint capsules when they share a keypoint.
            let shared = match (ca.from.link(), cb.from.link()) {
                (Some(la), Some(lb)) => crate::kinematics::capsules::links_adjacent(chain, la, lb),
                _ => [ca.from, ca.to]
                    .iter()
                    .any(|k| *k == cb.from || *k == cb.to),
            };
            let ((p0, p1), (q0, q1)) = (segment(ca), segment(cb));
            let gap = crate::kinematics::geometry::segment_distance(&p0, &p1, &q0, &q1)
                - ca.radius
                - cb.radius;
            let reason = if shared {
                Some("adjacent (a shared keypoint)".to_string())
            } else if excluded.contains(&[a, b]) {
                Some("excluded by self_collision.exclude".to_string())
            } else if gap <= 0.0 {
                Some(format!("touching at the IK seed (gap {gap:.4} m)"))
            } else {
                None
            };
            match reason {
                Some(r) => skipped.push(([a, b], r)),
                None => pairs.push([a, b]),
            }
        }
    }
    Ok((pairs, skipped))
}

/// Checks that a per-joint array has one value per chain joint.
type PerJointCheck<'a> = &'a dyn Fn(&str, &[f64]) -> Result<(), ProblemError>;

/// `v ≤ 0` or NaN.
fn not_positive(v: f64) -> bool {
    v.is_nan() || v <= 0.0
}

/// `limits.q_min` (side 0) or `limits.q_max` (side 1): the file's values, checked against the
/// model's ranges, or the model's ranges.
fn position_bounds(
    parsed: &ParsedProblem,
    chain: &Chain,
    given: Option<&[f64]>,
    name: &str,
    side: usize,
    per_joint: PerJointCheck,
) -> Result<Vec<f64>, ProblemError> {
    let key = format!("limits.{name}");
    match given {
        Some(values) => {
            per_joint(&key, values)?;
            for (i, (j, &v)) in chain.joints().iter().zip(values).enumerate() {
                if let Some(range) = j.limits {
                    let outside = if side == 0 {
                        v < range[0] - 1e-9
                    } else {
                        v > range[1] + 1e-9
                    };
                    if outside {
                        let word = if side == 0 { "below" } else { "above" };
                        return Err(parsed
                            .error(
                                &format!("{key}[{i}]"),
                                format!(
                                    "joint {}: {v} is {word} the model's range [{}, {}]",
                                    j.name, range[0], range[1]
                                ),
                            )
                            .with_hint("limits may only tighten the model's joint range"));
                    }
                }
            }
            Ok(values.to_vec())
        }
        None => chain
            .joints()
            .iter()
            .map(|j| {
                j.limits.map(|r| r[side]).ok_or_else(|| {
                    parsed
                        .error(
                            &key,
                            format!("missing, and the model gives no range for joint {}", j.name),
                        )
                        .with_hint(
                            "give limits.q_min and limits.q_max (rad or m, one value per joint)",
                        )
                })
            })
            .collect(),
    }
}

fn per_joint_positive(
    parsed: &ParsedProblem,
    key: &str,
    value: &PerJoint,
    nq: usize,
    per_joint: PerJointCheck,
) -> Result<Vec<f64>, ProblemError> {
    match value {
        PerJoint::All(v) => {
            if not_positive(*v) {
                return Err(parsed.error(key, format!("must be > 0 (got {v})")));
            }
            Ok(vec![*v; nq])
        }
        PerJoint::Each(values) => {
            per_joint(key, values)?;
            for (i, v) in values.iter().enumerate() {
                if not_positive(*v) {
                    return Err(
                        parsed.error(&format!("{key}[{i}]"), format!("must be > 0 (got {v})"))
                    );
                }
            }
            Ok(values.clone())
        }
    }
}

/// Nodes per segment from `[grid]`.
fn grid(parsed: &ParsedProblem, segments: usize) -> Result<usize, ProblemError> {
    let g = &parsed.file.grid;
    let n_wp = segments + 1;
    let mismatch = |n: usize| {
        let below = ((n.saturating_sub(1)) / segments).max(1);
        let above = below + 1;
        parsed
            .error(
                "grid.nodes",
                format!(
                    "waypoint count vs nodes mismatch: {n_wp} waypoints make {segments} segments, so nodes − 1 must be a multiple of {segments} (got nodes = {n})"
                ),
            )
            .with_hint(format!(
                "use nodes = {} or {}, or give nodes_per_segment instead (nodes = nodes_per_segment·{segments} + 1)",
                below * segments + 1,
                above * segments + 1
            ))
    };
    match (g.nodes_per_segment, g.nodes) {
        (Some(0), _) => Err(parsed
            .error("grid.nodes_per_segment", "must be ≥ 1 (got 0)")
            .with_hint("waypoint i sits at node i·nodes_per_segment")),
        (Some(k), None) => Ok(k),
        (Some(k), Some(n)) => {
            if n == k * segments + 1 {
                Ok(k)
            } else {
                Err(parsed
                    .error(
                        "grid.nodes",
                        format!(
                            "waypoint count vs nodes mismatch: nodes = {n}, but nodes_per_segment = {k} with {n_wp} waypoints gives {k}·{segments} + 1 = {}",
                            k * segments + 1
                        ),
                    )
                    .with_hint(format!(
                        "give only one of the two keys, or set nodes = {}",
                        k * segments + 1
                    )))
            }
        }
        (None, Some(n)) => {
            if n >= 2 && (n - 1) % segments == 0 {
                Ok((n - 1) / segments)
            } else {
                Err(mismatch(n))
            }
        }
        (None, None) => Err(parsed
            .error("grid", "needs nodes_per_segment or nodes")
            .with_hint("e.g. nodes_per_segment = 2: waypoint i sits at node 2i")),
    }
}

fn unit_quaternion(
    parsed: &ParsedProblem,
    key: &str,
    [w, x, y, z]: [f64; 4],
) -> Result<UnitQuaternion<f64>, ProblemError> {
    let q = Quaternion::new(w, x, y, z);
    if q.norm().is_nan() || q.norm() <= 1e-9 {
        return Err(parsed.error(key, "quaternion of zero norm").with_hint(
            "give w, x, y, z of a rotation, e.g. [1.0, 0.0, 0.0, 0.0] for none (it is normalised)",
        ));
    }
    Ok(UnitQuaternion::from_quaternion(q))
}

fn waypoint_index(
    parsed: &ParsedProblem,
    key: &str,
    r: &WaypointRef,
    waypoints: &[Waypoint],
) -> Result<usize, ProblemError> {
    let n = waypoints.len();
    match r {
        WaypointRef::Index(i) if *i < n => Ok(*i),
        WaypointRef::Index(i) => Err(parsed
            .error(
                key,
                format!(
                    "waypoint {i} out of range: there are {n} waypoints (0 to {})",
                    n - 1
                ),
            )
            .with_hint("waypoints are numbered from 0 in file order")),
        WaypointRef::Name(name) => {
            let hits: Vec<usize> = (0..n).filter(|&i| waypoints[i].name == *name).collect();
            match hits.as_slice() {
                [i] => Ok(*i),
                [] => Err(parsed
                    .error(key, format!("no waypoint named '{name}'"))
                    .with_hint(format!(
                        "the waypoints are: {}",
                        waypoints
                            .iter()
                            .enumerate()
                            .map(|(i, w)| format!("{i} '{}'", w.name))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))),
                many => Err(parsed
                    .error(
                        key,
                        format!(
                            "'{name}' is ambiguous: it names waypoints {}",
                            many.iter()
                                .map(|i| i.to_string())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                    .with_hint("use the waypoint's 0-based index instead")),
            }
        }
    }
}

fn keypoint(
    parsed: &ParsedProblem,
    key: &str,
    s: &str,
    joint_names: &[&str],
) -> Result<Keypoint, ProblemError> {
    match s {
        "base" => return Ok(Keypoint::Base),
        "ee" => return Ok(Keypoint::Ee),
        _ => {}
    }
    let by_name = joint_names.iter().position(|n| *n == s);
    let by_number = s
        .strip_prefix("joint")
        .and_then(|d| d.parse::<usize>().ok())
        .filter(|&i| i >= 1 && i <= joint_names.len())
        .map(|i| i - 1);
    match (by_name, by_number) {
        (Some(a), Some(b)) if a != b => Err(parsed
            .error(
                key,
                format!(
                    "'{s}' is ambiguous: chain joint {} is named '{s}', but '{s}' also means chain joint {}",
                    a + 1,
                    b + 1
                ),
            )
            .with_hint(format!("write 'joint{}' for the joint named '{s}'", a + 1))),
        (Some(j), _) | (None, Some(j)) => Ok(Keypoint::Joint(j)),
        (None, None) => Err(parsed
            .error(key, format!("unknown keypoint '{s}'"))
            .with_hint(format!(
                "use \"base\", \"joint1\" … \"joint{}\" (1-based, root to tip), \"ee\", or a chain joint name: {}",
                joint_names.len(),
                joint_names.join(", ")
            ))),
    }
}

fn keyframe(
    parsed: &ParsedProblem,
    model: &RobotModel,
    name: &str,
    joint_names: &[&str],
) -> Result<Vec<f64>, ProblemError> {
    let Some(key) = model.keyframes.iter().find(|k| k.name == name) else {
        let hint = if model.keyframes.is_empty() {
            "the model has no keyframes: give ik_seed as joint values".to_string()
        } else {
            format!(
                "the model's keyframes: {}",
                model
                    .keyframes
                    .iter()
                    .map(|k| k.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        return Err(parsed
            .error(
                "robot.ik_seed",
                format!("no keyframe named '{name}' in the model"),
            )
            .with_hint(hint));
    };
    joint_names
        .iter()
        .map(|j| {
            key.qpos
                .iter()
                .find(|(n, _)| n == j)
                .map(|(_, v)| *v)
                .ok_or_else(|| {
                    parsed
                        .error(
                            "robot.ik_seed",
                            format!("keyframe '{name}' has no value for joint {j}"),
                        )
                        .with_hint("give ik_seed as joint values instead")
                })
        })
        .collect()
}

/// The `[scp]` table, checked.
fn scp_settings(parsed: &ParsedProblem) -> Result<ScpSettings, ProblemError> {
    let settings = parsed.file.scp.clone();
    settings.validate().map_err(|e| {
        parsed
            .error(&format!("scp.{}", e.key), e.message)
            .with_hint(e.hint)
    })?;
    Ok(settings)
}

/// A [`ModelError`]'s text without its hint.
fn model_error_text(e: &ModelError) -> String {
    let mut e = e.clone();
    e.hint = None;
    e.to_string()
}

// ---------------------------------------------------------------------------------------------
// Positions.

/// One step of a key path.
#[derive(Clone, Debug, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// `waypoints[2].tolerance` ⇒ [Key(waypoints), Index(2), Key(tolerance)].
fn segments(key: &str) -> Vec<Segment> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            out.push(Segment::Key(name.to_string()));
        }
        while let Some(stripped) = rest.strip_prefix('[') {
            let Some(end) = stripped.find(']') else { break };
            if let Ok(i) = stripped[..end].parse() {
                out.push(Segment::Index(i));
            }
            rest = &stripped[end + 1..];
        }
    }
    out
}

/// Byte span of the value at `key`, or of the deepest enclosing value present.
fn locate(text: &str, key: &str) -> Option<Range<usize>> {
    let root = DeTable::parse(text).ok()?;
    let mut best: Option<Range<usize>> = None;
    let mut table: Option<&DeTable> = Some(root.get_ref());
    let mut value: Option<&DeValue> = None;
    for seg in segments(key) {
        let next = match (&seg, table, value) {
            (Segment::Key(k), Some(t), _) => t.get(k.as_str()),
            (Segment::Index(i), _, Some(DeValue::Array(a))) => a.get(*i),
            _ => None,
        };
        let Some(next) = next else { break };
        best = Some(next.span());
        value = Some(next.get_ref());
        table = match next.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    best
}

/// 1-based line and column (in characters) of byte `offset`.
fn line_col(text: &str, offset: usize) -> (u32, u32) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = before[line_start..].chars().count() + 1;
    (line as u32, col as u32)
}

/// The first (in file order) float that is NaN or infinite: its key path and literal.
fn first_non_finite(text: &str) -> Option<(String, String)> {
    fn walk(v: &DeValue, span: Range<usize>, path: &str, out: &mut Vec<(usize, String, String)>) {
        match v {
            DeValue::Float(f) => {
                let raw = f.as_str();
                let lower = raw.to_ascii_lowercase();
                let finite = !lower.contains("nan")
                    && !lower.contains("inf")
                    && raw
                        .replace('_', "")
                        .parse::<f64>()
                        .is_ok_and(f64::is_finite);
                if !finite {
                    out.push((span.start, path.to_string(), raw.to_string()));
                }
            }
            DeValue::Array(a) => {
                for (i, item) in a.iter().enumerate() {
                    walk(item.get_ref(), item.span(), &format!("{path}[{i}]"), out);
                }
            }
            DeValue::Table(t) => {
                for (k, item) in t.iter() {
                    let p = if path.is_empty() {
                        k.get_ref().to_string()
                    } else {
                        format!("{path}.{}", k.get_ref())
                    };
                    walk(item.get_ref(), item.span(), &p, out);
                }
            }
            _ => {}
        }
    }
    let root = DeTable::parse(text).ok()?;
    let mut found = Vec::new();
    for (k, item) in root.get_ref().iter() {
        walk(item.get_ref(), item.span(), k.get_ref(), &mut found);
    }
    found
        .into_iter()
        .min_by_key(|(start, _, _)| *start)
        .map(|(_, path, raw)| (path, raw))
}

/// serde_path_to_error's path as `a.b[2].c`.
fn key_of(path: &serde_path_to_error::Path) -> String {
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            serde_path_to_error::Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            serde_path_to_error::Segment::Map { key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            serde_path_to_error::Segment::Enum { variant } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(variant);
            }
            serde_path_to_error::Segment::Unknown => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push('?');
            }
        }
    }
    out
}

/// A TOML syntax or deserialisation error as a [`ProblemError`].
fn toml_error(path: &Path, text: &str, e: &toml::de::Error, key: Option<String>) -> ProblemError {
    let raw = e.message().trim().to_string();
    let mut key = key.filter(|k| !k.is_empty() && k != "?");
    let mut hint = None;
    let message = if let Some(rest) = raw.strip_prefix("unknown field `") {
        // serde: "unknown field `x`, expected one of `a`, `b`" / "expected `a`" / "there are no fields"
        let (field, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let valid: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        if key.as_deref().is_none_or(|k| !k.ends_with(field)) {
            key = Some(match key {
                Some(k) => format!("{k}.{field}"),
                None => field.to_string(),
            });
        }
        let near = valid
            .iter()
            .filter(|v| edit_distance(v, field) <= 2)
            .min_by_key(|v| edit_distance(v, field));
        hint = Some(match near {
            Some(n) => format!("did you mean `{n}`? valid keys here: {}", valid.join(", ")),
            None if valid.is_empty() => "this table takes no keys".into(),
            None => format!("valid keys here: {}", valid.join(", ")),
        });
        format!("unknown key `{field}`")
    } else if let Some(rest) = raw.strip_prefix("missing field `") {
        let field = rest.split('`').next().unwrap_or(rest);
        key = Some(match key {
            Some(k) => format!("{k}.{field}"),
            None => field.to_string(),
        });
        hint = Some(format!(
            "add `{field} = …` here (docs/problem-format.md lists every key)"
        ));
        "missing required key".to_string()
    } else if key.is_none() {
        // A syntax error: toml's message may span lines; keep it compact.
        let one_line = raw.lines().map(str::trim).collect::<Vec<_>>().join("; ");
        format!("invalid TOML: {one_line}")
    } else {
        // serde names Rust types; say what the file should contain.
        raw.replace("expected f64", "expected a number")
            .replace("expected usize", "expected a whole number ≥ 0")
            .replace("expected u32", "expected a whole number ≥ 0")
    };
    let mut err = ProblemError::new(path, message);
    if let Some(k) = &key {
        err = err.with_key(k.clone());
    }
    if let Some(h) = hint {
        err = err.with_hint(h);
    }
    let span = e
        .span()
        .or_else(|| key.as_deref().and_then(|k| locate(text, k)));
    if let Some(span) = span {
        let (line, col) = line_col(text, span.start);
        err = err.at(line, col);
    }
    err
}

/// Levenshtein distance, for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_paths_and_positions() {
        use Segment::{Index, Key};
        assert_eq!(
            segments("waypoints[2].position[1]"),
            [
                Key("waypoints".into()),
                Index(2),
                Key("position".into()),
                Index(1)
            ]
        );
        assert_eq!(line_col("a = 1\nbé = 2\n", 10), (2, 4));
        assert_eq!(edit_distance("toleranse", "tolerance"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
    }
}
