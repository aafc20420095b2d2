//! A starting problem file for a robot (`trajopt init`): commented, valid as written, every value
//! taken from the model where the model has one and marked `PLACEHOLDER` or `ESTIMATE` where it
//! has not, so that a new user edits a working problem instead of writing one from nothing.
//!
//! - **Limits**: the model's joint ranges (±2π, marked, for a joint without one), its velocity
//!   limits (URDF `velocity`; MJCF has none: 1 rad/s or 0.25 m/s, marked) and its torque limits
//!   (`"model"` when every chain joint has one, else the missing ones marked: what gives
//!   10 rad/s² with the inertia below).
//! - **Inertia**: the solver's dynamics are the diagonal model `inertia ∘ q̈ = τ`; the template
//!   takes the diagonal of the model's joint-space mass matrix M(q) at the start pose (CRBA on
//!   the model's inertials, armature included), or 0.1 kg·m² (marked) where that is not positive.
//! - **Capsules**: one per stretch of the chain between joint anchors (`base` → `joint1` → … →
//!   `ee`), so that self-collision has pairs to keep apart. Its radius is the largest of the
//!   model's collision capsules ([`link_capsules_lenient`]) on the links that stretch moves with;
//!   where those links have no readable collision geom, an `ESTIMATE` from the stretch's length.
//! - **Waypoints**: the end-effector at the start pose (the `home` keyframe when it sets every
//!   chain joint, else q = 0 with each joint moved into its range) and at the start pose with one
//!   joint turned by 0.5 rad: forward kinematics of configurations within the limits, so both are
//!   reachable, and the straight joint motion between them keeps every capsule pair's geometry
//!   but that joint's.
//! - **Time**: `max` is four times the rest-to-rest time of that motion at the velocity and
//!   acceleration limits (at least 1 s); the dilation bounds leave the optimum well inside.
//!
//! The text is built here and checked by the caller (`trajopt init` resolves it before writing).

use std::fmt::Write as _;

use crate::dynamics::{self, Data};
use crate::kinematics::{self, Chain, link_capsules_lenient, so3};
use crate::model::{JointKind, Physics, RobotModel};

/// How far the second waypoint's joint turns (rad), or moves (m, for a prismatic joint: scaled
/// by [`PRISMATIC_SCALE`]).
const TURN: f64 = 0.5;
/// Prismatic placeholders and moves are these fractions of the revolute ones (m per rad).
const PRISMATIC_SCALE: f64 = 0.25;
/// Velocity placeholder (rad/s) where the model has no velocity limit.
const QD_PLACEHOLDER: f64 = 1.0;
/// Acceleration (rad/s²) the torque placeholders allow with the template's inertia.
const ACCELERATION_PLACEHOLDER: f64 = 10.0;
/// Inertia placeholder (kg·m²) where the mass matrix gives none.
const INERTIA_PLACEHOLDER: f64 = 0.1;
/// Range placeholder (rad) of a joint the model leaves unlimited.
const RANGE_PLACEHOLDER: f64 = 2.0 * std::f64::consts::PI;
/// Waypoint tolerance (m).
const TOLERANCE: f64 = 0.01;
/// Nodes between the two waypoints.
const NODES_PER_SEGMENT: usize = 10;

/// What the template says about the robot, besides the model itself.
pub struct TemplateInput<'a> {
    pub model: &'a RobotModel,
    pub physics: &'a Physics,
    pub chain: &'a Chain,
    /// `robot.model` as the file will write it (relative to the problem file, or absolute).
    pub model_path: &'a str,
    /// The problem's name.
    pub name: &'a str,
}

/// The problem file's text.
pub fn template(input: &TemplateInput) -> String {
    let chain = input.chain;
    let n = chain.dof();
    let (q_min, q_max, unlimited) = ranges(chain);
    let (start, seed) = start_pose(input.model, chain, &q_min, &q_max);
    let inertia = inertia(input, &start);
    let qd_max: Vec<f64> = chain
        .joints()
        .iter()
        .map(|j| {
            j.velocity
                .filter(|v| v.is_finite() && *v > 0.0)
                .unwrap_or(QD_PLACEHOLDER * unit_scale(j.kind))
        })
        .collect();
    let model_effort = chain
        .joints()
        .iter()
        .all(|j| j.effort.is_some_and(|e| e.is_finite() && e > 0.0));
    let tau_max: Vec<f64> = chain
        .joints()
        .iter()
        .zip(&inertia)
        .map(|(j, m)| {
            j.effort
                .filter(|e| e.is_finite() && *e > 0.0)
                .unwrap_or(ACCELERATION_PLACEHOLDER * m.value * unit_scale(j.kind))
        })
        .collect();
    let (moved, goal) = second_pose(chain, &start, &q_min, &q_max);

    let mut s = String::new();
    header(&mut s, input, &seed);
    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    let _ = writeln!(s, "[limits]\n# Joints, root to tip:{}.", wrapped(&names));
    if unlimited.is_empty() {
        let _ = writeln!(s, "# The model's joint ranges (rad, m for slides).");
    } else {
        let _ = writeln!(
            s,
            "# The model's joint ranges (rad, m for slides). PLACEHOLDER: {} has no range in the\n# model; ±2π is written for it.",
            unlimited.join(", ")
        );
    }
    let _ = writeln!(s, "q_min = {}", exact_list(&q_min));
    let _ = writeln!(s, "q_max = {}", exact_list(&q_max));
    let no_velocity: Vec<&str> = chain
        .joints()
        .iter()
        .filter(|j| !j.velocity.is_some_and(|v| v.is_finite() && v > 0.0))
        .map(|j| j.name.as_str())
        .collect();
    if no_velocity.is_empty() {
        let _ = writeln!(s, "# The model's velocity limits (rad/s, m/s).");
    } else {
        let _ = writeln!(
            s,
            "# PLACEHOLDER: the model gives no velocity limit for {} (MJCF has none); {QD_PLACEHOLDER} rad/s\n# ({} m/s for slides) is written: set your robot's.",
            listed(&no_velocity, n),
            QD_PLACEHOLDER * PRISMATIC_SCALE
        );
    }
    let _ = writeln!(s, "qd_max = {}", exact_list(&qd_max));
    if model_effort {
        let _ = writeln!(
            s,
            "tau_max = \"model\"               # the model's actuator force ranges / efforts: {}",
            exact_list(&tau_max)
        );
    } else {
        let missing: Vec<&str> = chain
            .joints()
            .iter()
            .filter(|j| !j.effort.is_some_and(|e| e.is_finite() && e > 0.0))
            .map(|j| j.name.as_str())
            .collect();
        let _ = writeln!(
            s,
            "# PLACEHOLDER: the model gives no torque limit for {}; written is what allows\n# {ACCELERATION_PLACEHOLDER} rad/s² with the inertia below: set your robot's (N·m, N for slides).",
            listed(&missing, n)
        );
        let _ = writeln!(s, "tau_max = {}", rounded_list(&tau_max, 4));
    }
    let _ = writeln!(
        s,
        "# The solver's dynamics are diagonal: inertia ∘ q̈ = τ (kg·m², kg for slides). Written is\n# the diagonal of the model's mass matrix M(q) at the start pose (`trajopt dynamics`).{}",
        if inertia.iter().all(|m| m.from_model) {
            String::new()
        } else {
            format!("\n# PLACEHOLDER {INERTIA_PLACEHOLDER} where the model's inertials give none.")
        }
    );
    let values: Vec<f64> = inertia.iter().map(|m| m.value).collect();
    let _ = writeln!(s, "inertia = {}\n", rounded_list(&values, 4));

    waypoints(&mut s, chain, &start, &goal, &moved);
    capsules(&mut s, input);
    let time_max = time_max(chain, &start, &goal, &qd_max, &tau_max, &values);
    footer(&mut s, time_max);
    s
}

/// The top comment, the name and `[robot]`.
fn header(s: &mut String, input: &TemplateInput, seed: &Seed) {
    let _ = writeln!(
        s,
        "# A starting problem for the robot '{}', written by `trajopt init` {} from\n# {}.\n# Values marked PLACEHOLDER or ESTIMATE are not the robot's: replace them. Every key is in\n# docs/problem-format.md; `trajopt check ROBOT` shows the chain, capsules and keyframes.\n",
        input.model.name,
        env!("CARGO_PKG_VERSION"),
        input.model_path
    );
    let _ = writeln!(s, "name = {}\n", quoted(input.name));
    let _ = writeln!(s, "[robot]");
    let _ = writeln!(
        s,
        "model = {}   # relative to this file",
        quoted(input.model_path)
    );
    let _ = writeln!(s, "ee = {}", quoted(input.chain.ee_name()));
    match seed {
        Seed::Keyframe(name) => {
            let _ = writeln!(
                s,
                "ik_seed = {}                # the model's keyframe: the start pose",
                quoted(name)
            );
        }
        Seed::Values(q, note) => {
            let _ = writeln!(s, "ik_seed = {}   # {note}", exact_list(q));
        }
    }
    let _ = writeln!(
        s,
        "# capsules = \"model\"   # instead of [[capsules]]: one capsule per collision geom of the model\n"
    );
}

/// The two `[[waypoints]]`, and a commented orientation window.
fn waypoints(s: &mut String, chain: &Chain, start: &[f64], goal: &[f64], moved: &str) {
    for (name, q, note) in [
        (
            "start",
            start,
            "the end-effector at the start pose".to_string(),
        ),
        ("goal", goal, format!("the start pose with {moved}")),
    ] {
        let pose = kinematics::fk(chain, q);
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let mut quat = so3::quaternion_from_matrix(&r).into_inner();
        if quat.w < 0.0 {
            quat = -quat;
        }
        let t = pose.translation.vector;
        let _ = writeln!(s, "# {note} (forward kinematics).");
        let _ = writeln!(s, "[[waypoints]]\nname = \"{name}\"");
        let _ = writeln!(s, "position = {}", rounded_list(&[t.x, t.y, t.z], 4));
        let _ = writeln!(
            s,
            "orientation_wxyz = {}",
            rounded_list(&[quat.w, quat.i, quat.j, quat.k], 6)
        );
        let _ = writeln!(s, "tolerance = {TOLERANCE}\n");
    }
    let _ = writeln!(
        s,
        "# Examples to adapt: the tool within 30° of its start orientation all the way, a floor under\n# the end-effector, a ball to go around.\n# [[orientation_windows]]\n# from = 0\n# to = 1\n# max_angle_deg = 30.0\n#\n# [floor]\n# z = 0.0\n#\n# [[obstacles]]\n# name = \"ball\"\n# center = [0.5, 0.0, 0.3]\n# radius = 0.05\n"
    );
}

/// `[[capsules]]`, one per stretch between keypoints, and `[self_collision]`.
fn capsules(s: &mut String, input: &TemplateInput) {
    let chain = input.chain;
    let (geoms, _) = link_capsules_lenient(input.model, chain);
    let n = chain.dof();
    let anchor = |k: usize| -> nalgebra::Vector3<f64> {
        match k {
            0 => nalgebra::Vector3::zeros(),
            k if k <= n => chain.joints()[k - 1].anchor_home,
            _ => chain.home().translation.vector,
        }
    };
    let keypoint = |k: usize| match k {
        0 => "base".to_string(),
        k if k <= n => format!("joint{k}"),
        _ => "ee".to_string(),
    };
    let _ = writeln!(
        s,
        "# The collision model: capsules between joint anchors. Radii are the largest of the model's\n# collision capsules on the links each one moves with, or ESTIMATEs where those links have no\n# readable collision geom."
    );
    for k in 0..=n {
        let links: Vec<usize> = (0..chain.links().len())
            .filter(|&l| chain.links()[l].n_joints == k)
            .collect();
        let names: Vec<&str> = links
            .iter()
            .map(|&l| chain.links()[l].name.as_str())
            .collect();
        let largest = geoms
            .iter()
            .filter(|g| links.contains(&g.link))
            .map(|g| g.radius)
            .fold(None, |acc: Option<f64>, r| {
                Some(acc.map_or(r, |a| a.max(r)))
            });
        let length = (anchor(k + 1) - anchor(k)).norm();
        let (radius, note) = match largest {
            Some(r) if r.is_finite() && r > 0.0 => (r, format!("from {}", names.join(", "))),
            _ => (
                (0.15 * length).clamp(0.02, 0.06),
                format!(
                    "ESTIMATE: {} has no readable collision geom; 15 % of the {:.0} mm stretch",
                    if names.is_empty() {
                        "the stretch".to_string()
                    } else {
                        names.join(", ")
                    },
                    length * 1e3
                ),
            ),
        };
        let _ = writeln!(
            s,
            "[[capsules]]\nname = \"{}\"\nfrom = \"{}\"\nto = \"{}\"\nradius = {:.3}   # m, {note}\n",
            names
                .first()
                .map_or_else(|| format!("stretch{k}"), |n| n.to_string()),
            keypoint(k),
            keypoint(k + 1),
            radius
        );
    }
    let _ = writeln!(
        s,
        "# Non-adjacent capsules stay apart; pairs touching at the start pose are skipped and reported.\n[self_collision]\nenabled = true\n"
    );
}

/// `[time]`, `[grid]` and `[output]`.
fn footer(s: &mut String, time_max: f64) {
    let _ = writeln!(
        s,
        "[grid]\nnodes_per_segment = {NODES_PER_SEGMENT}\n\n# max: four times the rest-to-rest time of the straight joint motion at the limits (≥ 1 s).\n[time]\nmax = {time_max:.1}                       # s\nguess = {:.2}\ndilation = [{:.2}, {:.1}]          # s: the shortest and longest durations the grid may take\n\n[output]\nsample_period = 0.01          # s",
        time_max / 2.0,
        time_max / 10.0,
        time_max * 2.0
    );
}

/// Where `ik_seed` comes from.
enum Seed {
    Keyframe(String),
    Values(Vec<f64>, &'static str),
}

/// The chain's ranges, placeholders for unlimited joints, and the names of those joints.
fn ranges(chain: &Chain) -> (Vec<f64>, Vec<f64>, Vec<&str>) {
    let mut unlimited = Vec::new();
    let (mut lo, mut hi) = (Vec::new(), Vec::new());
    for j in chain.joints() {
        match j
            .limits
            .filter(|[a, b]| a.is_finite() && b.is_finite() && a < b)
        {
            Some([a, b]) => {
                lo.push(a);
                hi.push(b);
            }
            None => {
                unlimited.push(j.name.as_str());
                let r = RANGE_PLACEHOLDER * unit_scale(j.kind);
                lo.push(-r);
                hi.push(r);
            }
        }
    }
    (lo, hi, unlimited)
}

/// The start configuration: the `home` keyframe (clipped into the ranges) when it sets every
/// chain joint, else q = 0 with each joint whose range excludes 0 at its range's middle.
fn start_pose(model: &RobotModel, chain: &Chain, lo: &[f64], hi: &[f64]) -> (Vec<f64>, Seed) {
    let home = model.keyframes.iter().find(|k| k.name == "home");
    let from_key: Option<Vec<f64>> = home.and_then(|key| {
        chain
            .joints()
            .iter()
            .map(|j| key.qpos.iter().find(|(n, _)| *n == j.name).map(|(_, v)| *v))
            .collect()
    });
    if let Some(q) = from_key {
        let inside = q
            .iter()
            .zip(lo.iter().zip(hi))
            .all(|(v, (a, b))| a <= v && v <= b);
        if inside {
            return (q, Seed::Keyframe("home".into()));
        }
    }
    let q: Vec<f64> = lo
        .iter()
        .zip(hi)
        .map(|(&a, &b)| {
            if a <= 0.0 && 0.0 <= b {
                0.0
            } else {
                0.5 * (a + b)
            }
        })
        .collect();
    let note = "q = 0, moved to mid-range where 0 is outside a range";
    (q.clone(), Seed::Values(q, note))
}

/// One inertia value and whether the model gave it.
struct Inertia {
    value: f64,
    from_model: bool,
}

/// The diagonal of M(q) at `q`, placeholders where it is not positive.
fn inertia(input: &TemplateInput, q: &[f64]) -> Vec<Inertia> {
    let diagonal: Option<Vec<f64>> = dynamics::Model::new(input.model, input.physics, input.chain)
        .ok()
        .map(|model| {
            let mut data = Data::new(&model);
            let m = dynamics::crba(&model, &mut data, q);
            (0..input.chain.dof()).map(|i| m[(i, i)]).collect()
        });
    (0..input.chain.dof())
        .map(|i| match diagonal.as_ref().map(|d| d[i]) {
            Some(m) if m.is_finite() && m > 0.0 => Inertia {
                value: significant(m, 4),
                from_model: true,
            },
            _ => Inertia {
                value: INERTIA_PLACEHOLDER,
                from_model: false,
            },
        })
        .collect()
}

/// The goal configuration: the first joint that can turn by ±[`TURN`] (or half of it) within
/// its range does; else the first joint moves halfway to its farther limit. Also says which.
fn second_pose(chain: &Chain, start: &[f64], lo: &[f64], hi: &[f64]) -> (String, Vec<f64>) {
    let mut q = start.to_vec();
    for (i, j) in chain.joints().iter().enumerate() {
        let step = TURN * unit_scale(j.kind);
        for delta in [step, -step, 0.5 * step, -0.5 * step] {
            let v = start[i] + delta;
            if lo[i] + 1e-3 <= v && v <= hi[i] - 1e-3 {
                q[i] = v;
                let unit = if j.kind == JointKind::Prismatic {
                    "m"
                } else {
                    "rad"
                };
                return (format!("{} moved by {delta:+} {unit}", j.name), q);
            }
        }
    }
    let Some(i) = (0..chain.dof()).next() else {
        return ("no joint moved".into(), q);
    };
    let far = if hi[i] - start[i] > start[i] - lo[i] {
        hi[i]
    } else {
        lo[i]
    };
    q[i] = 0.5 * (start[i] + far);
    (
        format!("{} moved halfway to its limit", chain.joints()[i].name),
        q,
    )
}

/// Four times the slowest joint's rest-to-rest time from `a` to `b` at its velocity and
/// acceleration (τ/inertia) limits, rounded up to 0.1 s, and at least 1 s.
fn time_max(chain: &Chain, a: &[f64], b: &[f64], qd: &[f64], tau: &[f64], m: &[f64]) -> f64 {
    let slowest = (0..chain.dof())
        .map(|i| {
            let d = (b[i] - a[i]).abs();
            let (v, acc) = (qd[i], tau[i] / m[i]);
            if d * acc <= v * v {
                2.0 * (d / acc).sqrt()
            } else {
                d / v + v / acc
            }
        })
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    ((4.0 * slowest * 10.0).ceil() / 10.0).max(1.0)
}

/// Revolute joints: 1; prismatic: [`PRISMATIC_SCALE`] (m per rad).
fn unit_scale(kind: JointKind) -> f64 {
    if kind == JointKind::Prismatic {
        PRISMATIC_SCALE
    } else {
        1.0
    }
}

/// "every joint" when all `n` are named, else the names.
fn listed(names: &[&str], n: usize) -> String {
    if names.len() == n {
        "any joint".into()
    } else {
        names.join(", ")
    }
}

/// Names after a comment's text, comma-separated, in comment lines of at most 100 characters.
fn wrapped(names: &[&str]) -> String {
    let mut out = String::new();
    let mut width = 24;
    for (i, name) in names.iter().enumerate() {
        let sep = if i == 0 { "" } else { "," };
        if width + name.len() + 2 > 100 {
            let _ = write!(out, "{sep}\n#  {name}");
            width = 3 + name.len();
        } else {
            let _ = write!(out, "{sep} {name}");
            width += name.len() + 2;
        }
    }
    out
}

/// A TOML basic string.
fn quoted(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

/// Values exactly (shortest round-trip form), so that the model's limits are not loosened.
fn exact_list(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
    format!("[{}]", parts.join(", "))
}

/// Values with `decimals` decimals.
fn rounded_list(values: &[f64], decimals: usize) -> String {
    let parts: Vec<String> = values
        .iter()
        .map(|v| {
            let text = format!("{v:.decimals$}");
            // No "-0.0000".
            if text
                .trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                format!("{:.decimals$}", 0.0)
            } else {
                text
            }
        })
        .collect();
    format!("[{}]", parts.join(", "))
}

/// `x` rounded to `digits` significant digits.
fn significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}
