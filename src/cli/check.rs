//! `trajopt check ROBOT [--ee NAME] [--json]`: what the model is, as trajopt understands it —
//! the tree, the chain, its screw axes and home pose, the collision capsules with their
//! self-collision gaps, and a PoE self-test — as a report or, with `--json`, as one JSON line
//! with the same content.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde::Serialize;

use trajopt::kinematics::{self, Chain, Frames};
use trajopt::model::{JointKind, RobotModel};

use super::json::{self, matrix4};
use super::print::{note, print, print_line};
use super::{CliError, Outcome, load_chain};

/// Configurations the PoE-vs-tree self-test samples.
const SELF_TEST_SAMPLES: usize = 100;
/// Largest PoE-vs-tree disagreement the self-test accepts.
const SELF_TEST_TOLERANCE: f64 = 1e-9;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot model file (MJCF .xml or URDF .urdf).
    robot: PathBuf,
    /// End-effector body, link or site (default: the model's unique leaf body).
    #[arg(long)]
    ee: Option<String>,
    /// Print the report as one JSON object on one line.
    #[arg(long)]
    json: bool,
}

/// `check --json`: everything the human report shows, in its order, on one line.
#[derive(Serialize)]
struct CheckJson<'a> {
    robot: &'a str,
    format: &'static str,
    source: String,
    ee: &'a str,
    dof: usize,
    /// The whole tree, bodies in file order.
    bodies: Vec<BodyJson<'a>>,
    keyframes: Vec<KeyframeJson<'a>>,
    /// The chain's joints, root to tip.
    joints: Vec<JointJson<'a>>,
    screw_axes: Vec<[f64; 6]>,
    t_home: [[f64; 4]; 4],
    capsules: Vec<CapsuleJson<'a>>,
    /// Collision geoms that gave no capsule (an unreadable mesh), with the fix.
    capsule_notes: Vec<NoteJson<'a>>,
    self_collision: SelfCollisionJson<'a>,
    self_test: SelfTestJson,
}

#[derive(Serialize)]
struct BodyJson<'a> {
    name: &'a str,
    parent: Option<&'a str>,
    on_chain: bool,
    /// kg; `null` without an inertial.
    mass: Option<f64>,
    joints: Vec<JointJson<'a>>,
}

#[derive(Serialize)]
struct JointJson<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    kind: &'static str,
    axis: [f64; 3],
    limits: Option<[f64; 2]>,
    effort: Option<f64>,
}

#[derive(Serialize)]
struct KeyframeJson<'a> {
    name: &'a str,
    /// Chain order (a joint the keyframe does not set is 0).
    q: &'a [f64],
}

#[derive(Serialize)]
struct CapsuleJson<'a> {
    name: &'a str,
    /// The chain link it is fixed to.
    link: &'a str,
    /// Segment ends in the link frame (m).
    a: [f64; 3],
    b: [f64; 3],
    length: f64,
    radius: f64,
}

#[derive(Serialize)]
struct NoteJson<'a> {
    element: Option<&'a str>,
    message: &'a str,
    hint: Option<&'a str>,
}

#[derive(Serialize)]
struct SelfCollisionJson<'a> {
    /// Column labels of `gaps`: "q = 0", then the keyframes.
    configurations: Vec<&'a str>,
    pairs: Vec<PairJson<'a>>,
}

#[derive(Serialize)]
struct PairJson<'a> {
    a: &'a str,
    b: &'a str,
    /// Gap (segment distance − radii, m) per configuration; ≤ 0 when touching.
    gaps: &'a [f64],
}

#[derive(Serialize)]
struct SelfTestJson {
    samples: usize,
    worst_error: f64,
    tolerance: f64,
    passed: bool,
}

/// The collision capsules and their self-collision gaps, for both reports.
struct CapsuleReport {
    caps: Vec<kinematics::LinkCapsuleGeom>,
    errors: Vec<trajopt::model::ModelError>,
    pairs: Vec<[usize; 2]>,
    /// "q = 0" and each keyframe, with its chain configuration.
    configs: Vec<(String, Vec<f64>)>,
    /// `gaps[pair][config]` (m).
    gaps: Vec<Vec<f64>>,
}

impl CapsuleReport {
    fn new(model: &RobotModel, chain: &Chain) -> Self {
        let (caps, errors) = kinematics::link_capsules_lenient(model, chain);
        let pairs = kinematics::non_adjacent_pairs(chain, &caps);
        let mut configs: Vec<(String, Vec<f64>)> = vec![("q = 0".into(), vec![0.0; chain.dof()])];
        for key in &model.keyframes {
            let q = chain
                .joints()
                .iter()
                .map(|j| {
                    key.qpos
                        .iter()
                        .find(|(name, _)| *name == j.name)
                        .map_or(0.0, |(_, v)| *v)
                })
                .collect();
            configs.push((key.name.clone(), q));
        }
        let frames: Vec<Frames> = configs.iter().map(|(_, q)| Frames::new(chain, q)).collect();
        let gaps = pairs
            .iter()
            .map(|&[i, j]| {
                frames
                    .iter()
                    .map(|f| kinematics::capsule_gap(chain, f, &caps[i], &caps[j]))
                    .collect()
            })
            .collect();
        CapsuleReport {
            caps,
            errors,
            pairs,
            configs,
            gaps,
        }
    }
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    let (model, chain) = load_chain(&args.robot, args.ee.as_deref())?;
    let worst = kinematics::self_test(&model, &chain, SELF_TEST_SAMPLES);
    let capsules = CapsuleReport::new(&model, &chain);
    if args.json {
        print_line(json::line(&check_json(&model, &chain, &capsules, worst)))?;
    } else {
        print(&report(&model, &chain, &capsules, worst))?;
    }
    // A PoE/tree disagreement is a bug in trajopt, not in the file; still, never hide it.
    if !self_test_passed(worst) {
        note(format_args!(
            "self-test failed: PoE and tree FK differ by {worst:.3e}"
        ));
        return Ok(Outcome::NotVerified);
    }
    Ok(Outcome::Success)
}

fn self_test_passed(worst: f64) -> bool {
    worst.is_finite() && worst <= SELF_TEST_TOLERANCE
}

fn joint_json(j: &trajopt::model::Joint) -> JointJson<'_> {
    JointJson {
        name: &j.name,
        kind: j.kind.as_str(),
        axis: [j.axis.x, j.axis.y, j.axis.z],
        limits: j.limits.filter(|l| l.iter().all(|v| v.is_finite())),
        effort: j.effort.filter(|e| e.is_finite()),
    }
}

fn check_json<'a>(
    model: &'a RobotModel,
    chain: &'a Chain,
    capsules: &'a CapsuleReport,
    worst: f64,
) -> CheckJson<'a> {
    let xyz = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
    CheckJson {
        robot: &model.name,
        format: model.format.as_str(),
        source: model.source.display().to_string(),
        ee: chain.ee_name(),
        dof: chain.dof(),
        bodies: model
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| BodyJson {
                name: &b.name,
                parent: b.parent.map(|p| model.bodies[p].name.as_str()),
                on_chain: i == 0 || chain.links().iter().any(|l| l.body == i),
                mass: b.inertial.as_ref().map(|i| i.mass),
                joints: b.joints.iter().map(joint_json).collect(),
            })
            .collect(),
        keyframes: capsules.configs[1..]
            .iter()
            .map(|(name, q)| KeyframeJson { name, q })
            .collect(),
        joints: chain
            .joints()
            .iter()
            .map(|j| JointJson {
                name: &j.name,
                kind: j.kind.as_str(),
                axis: xyz(j.axis.as_ref()),
                limits: j.limits.filter(|l| l.iter().all(|v| v.is_finite())),
                effort: j.effort.filter(|e| e.is_finite()),
            })
            .collect(),
        screw_axes: chain
            .screw_axes()
            .iter()
            .map(|s| [s[0], s[1], s[2], s[3], s[4], s[5]])
            .collect(),
        t_home: matrix4(&chain.home().to_homogeneous()),
        capsules: capsules
            .caps
            .iter()
            .map(|c| CapsuleJson {
                name: &c.name,
                link: &chain.links()[c.link].name,
                a: xyz(&c.a),
                b: xyz(&c.b),
                length: c.length(),
                radius: c.radius,
            })
            .collect(),
        capsule_notes: capsules
            .errors
            .iter()
            .map(|e| {
                let d = e.diagnostic();
                NoteJson {
                    element: d.context.as_deref(),
                    message: &d.message,
                    hint: d.hint.as_deref(),
                }
            })
            .collect(),
        self_collision: SelfCollisionJson {
            configurations: capsules.configs.iter().map(|(n, _)| n.as_str()).collect(),
            pairs: capsules
                .pairs
                .iter()
                .zip(&capsules.gaps)
                .map(|(&[i, j], gaps)| PairJson {
                    a: &capsules.caps[i].name,
                    b: &capsules.caps[j].name,
                    gaps,
                })
                .collect(),
        },
        self_test: SelfTestJson {
            samples: SELF_TEST_SAMPLES,
            worst_error: worst,
            tolerance: SELF_TEST_TOLERANCE,
            passed: self_test_passed(worst),
        },
    }
}

fn report(model: &RobotModel, chain: &Chain, capsules: &CapsuleReport, worst: f64) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "robot '{}' ({}) from {}",
        model.name,
        model.format.as_str(),
        model.source.display()
    );
    let _ = writeln!(
        out,
        "end-effector '{}', {} joints on the chain\n",
        chain.ee_name(),
        chain.dof()
    );
    let _ = writeln!(out, "tree (* = on the chain):");
    write_tree(&mut out, model, chain);
    if !model.keyframes.is_empty() {
        let names: Vec<&str> = model.keyframes.iter().map(|k| k.name.as_str()).collect();
        let _ = writeln!(out, "\nkeyframes: {}", names.join(", "));
    }
    let _ = writeln!(out, "\nscrew axes ξ = [v; ω] (space frame, q = 0):");
    for (joint, xi) in chain.joints().iter().zip(chain.screw_axes()) {
        let _ = writeln!(
            out,
            "  {:<20} v [{:>9.6} {:>9.6} {:>9.6}]  ω [{:>9.6} {:>9.6} {:>9.6}]",
            joint.name, xi[0], xi[1], xi[2], xi[3], xi[4], xi[5]
        );
    }
    let _ = writeln!(out, "\nT_home (end-effector at q = 0):");
    let m = chain.home().to_homogeneous();
    for i in 0..4 {
        let _ = writeln!(
            out,
            "  [{:>10.6} {:>10.6} {:>10.6} {:>10.6}]",
            m[(i, 0)],
            m[(i, 1)],
            m[(i, 2)],
            m[(i, 3)]
        );
    }
    write_capsules(&mut out, chain, capsules);
    let verdict = if self_test_passed(worst) {
        "ok"
    } else {
        "FAILED"
    };
    let _ = writeln!(
        out,
        "\nself-test: PoE FK vs tree FK at {SELF_TEST_SAMPLES} random configurations, worst error {worst:.2e} ({verdict})"
    );
    out
}

/// Indentation stops growing at this depth: deeper bodies print their depth as a number instead,
/// so the report of a long chain grows linearly with the number of bodies, not quadratically.
const MAX_INDENT_DEPTH: usize = 32;

/// The body tree, depth first in model order. The walk keeps its own stack (no recursion, so no
/// nesting depth overflows the call stack) and an index of each body's children (linear time).
fn write_tree(out: &mut String, model: &RobotModel, chain: &Chain) {
    let mut children = vec![Vec::new(); model.bodies.len()];
    for (c, b) in model.bodies.iter().enumerate() {
        if let Some(p) = b.parent.filter(|&p| c != 0 && p < children.len() && p != c) {
            children[p].push(c);
        }
    }
    let mut stack = vec![(0usize, 0usize)];
    while let Some((body, depth)) = stack.pop() {
        write_body(out, model, chain, body, depth);
        stack.extend(children[body].iter().rev().map(|&c| (c, depth + 1)));
    }
}

fn write_body(out: &mut String, model: &RobotModel, chain: &Chain, body: usize, depth: usize) {
    let b = &model.bodies[body];
    let on_chain = body == 0 || chain.links().iter().any(|l| l.body == body);
    let mass = b
        .inertial
        .as_ref()
        .map_or(String::new(), |i| format!("  mass {:.4} kg", i.mass));
    let indent = if depth <= MAX_INDENT_DEPTH {
        "  ".repeat(depth + 1)
    } else {
        format!("{}[depth {depth}] ", "  ".repeat(MAX_INDENT_DEPTH + 1))
    };
    let _ = writeln!(
        out,
        "{indent}{} {}{}",
        if on_chain { "*" } else { "-" },
        b.name,
        mass
    );
    for j in &b.joints {
        let limits = match j.limits {
            Some([lo, hi]) => format!("[{lo:.4}, {hi:.4}]"),
            None => "unlimited".into(),
        };
        let effort = j.effort.map_or("-".into(), |e| format!("{e}"));
        let unit = if j.kind == JointKind::Prismatic {
            "m"
        } else {
            "rad"
        };
        let _ = writeln!(
            out,
            "{indent}  joint {} {} axis [{:.4} {:.4} {:.4}] limits {limits} {unit} effort {effort}",
            j.name,
            j.kind.as_str(),
            j.axis.x,
            j.axis.y,
            j.axis.z
        );
    }
}

/// The collision capsules of the chain's links (from the model's collision geoms) and the gaps of
/// every pair on non-adjacent links at q = 0 and at each keyframe. Geoms that give no capsule
/// (an unreadable mesh) are listed as notes: the rest of the report still stands.
fn write_capsules(out: &mut String, chain: &Chain, report: &CapsuleReport) {
    let CapsuleReport {
        caps,
        errors,
        pairs,
        configs,
        gaps,
    } = report;
    let _ = writeln!(
        out,
        "\ncollision capsules (enclosing the model's collision geoms, fixed to links):"
    );
    if caps.is_empty() && errors.is_empty() {
        let _ = writeln!(out, "  none: no collision geoms on the chain");
    }
    let width = caps
        .iter()
        .map(|c| c.name.len())
        .max()
        .unwrap_or(0)
        .min(MAX_COLUMN);
    for (link, l) in chain.links().iter().enumerate() {
        let mine: Vec<_> = caps.iter().filter(|c| c.link == link).collect();
        if mine.is_empty() {
            continue;
        }
        let _ = writeln!(out, "  {}", l.name);
        for c in mine {
            let _ = writeln!(
                out,
                "    {:<width$}  length {:>6.1} mm  radius {:>5.1} mm",
                c.name,
                c.length() * 1e3,
                c.radius * 1e3
            );
        }
    }
    for e in errors.iter().map(|e| e.diagnostic()) {
        let element = e
            .context
            .as_deref()
            .map_or(String::new(), |el| format!("{el}: "));
        let _ = writeln!(out, "  note: {element}{}", e.message);
    }
    if let Some(hint) = errors.first().and_then(|e| e.diagnostic().hint.as_deref()) {
        let _ = writeln!(out, "  hint: {hint}");
    }

    let _ = writeln!(
        out,
        "\nself-collision distances (capsules on non-adjacent links; gap = segment distance − radii, mm; * = touching, gap ≤ 0):"
    );
    if pairs.is_empty() {
        let _ = writeln!(out, "  none: no capsules on non-adjacent links");
        return;
    }
    let labels: Vec<String> = pairs
        .iter()
        .map(|&[i, j]| format!("{} – {}", caps[i].name, caps[j].name))
        .collect();
    let label_width = labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0)
        .min(MAX_COLUMN);
    let widths: Vec<usize> = configs
        .iter()
        .map(|(name, _)| name.chars().count().clamp(8, MAX_COLUMN))
        .collect();
    let mut header = format!("  {:<label_width$}", "pair");
    for ((name, _), w) in configs.iter().zip(&widths) {
        let _ = write!(header, "  {name:>w$} ");
    }
    let _ = writeln!(out, "{}", header.trim_end());
    for (label, row_gaps) in labels.iter().zip(gaps) {
        let pad = label_width.saturating_sub(label.chars().count());
        let mut row = format!("  {label}{}", " ".repeat(pad));
        for (&gap, w) in row_gaps.iter().zip(&widths) {
            let mark = if gap <= 0.0 { "*" } else { " " };
            let _ = write!(row, "  {:>w$.1}{mark}", gap * 1e3);
        }
        let _ = writeln!(out, "{}", row.trim_end());
    }
}

/// The widest column of a table: a longer name is printed whole and shifts its row (format
/// widths above u16::MAX would panic).
const MAX_COLUMN: usize = 200;
