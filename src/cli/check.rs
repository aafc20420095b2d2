//! `trajopt check ROBOT [--ee NAME] [--json]`: what the model is, as trajopt understands it.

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
    /// Print one JSON object instead of the human report.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct CheckJson<'a> {
    format: &'static str,
    ee: &'a str,
    joints: Vec<JointJson<'a>>,
    screw_axes: Vec<[f64; 6]>,
    t_home: [[f64; 4]; 4],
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

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    let (model, chain) = load_chain(&args.robot, args.ee.as_deref())?;
    let worst = kinematics::self_test(&model, &chain, SELF_TEST_SAMPLES);
    if args.json {
        print_line(json::to_string(&check_json(&model, &chain)))?;
    } else {
        print(&report(&model, &chain, worst))?;
    }
    // A PoE/tree disagreement is a bug in trajopt, not in the file; still, never hide it.
    if worst > SELF_TEST_TOLERANCE || !worst.is_finite() {
        note(format_args!(
            "self-test failed: PoE and tree FK differ by {worst:.3e}"
        ));
        return Ok(Outcome::NotVerified);
    }
    Ok(Outcome::Success)
}

fn check_json<'a>(model: &RobotModel, chain: &'a Chain) -> CheckJson<'a> {
    CheckJson {
        format: model.format.as_str(),
        ee: chain.ee_name(),
        joints: chain
            .joints()
            .iter()
            .map(|j| JointJson {
                name: &j.name,
                kind: j.kind.as_str(),
                axis: [j.axis.x, j.axis.y, j.axis.z],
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
    }
}

fn report(model: &RobotModel, chain: &Chain, worst: f64) -> String {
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
    write_tree(&mut out, model, chain, 0, 0);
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
    write_capsules(&mut out, model, chain);
    let verdict = if worst <= SELF_TEST_TOLERANCE {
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

fn write_tree(out: &mut String, model: &RobotModel, chain: &Chain, body: usize, depth: usize) {
    let b = &model.bodies[body];
    let on_chain = body == 0 || chain.links().iter().any(|l| l.body == body);
    let mass = b
        .inertial
        .as_ref()
        .map_or(String::new(), |i| format!("  mass {:.4} kg", i.mass));
    let _ = writeln!(
        out,
        "{}{} {}{}",
        "  ".repeat(depth + 1),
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
            "{}  joint {} {} axis [{:.4} {:.4} {:.4}] limits {limits} {unit} effort {effort}",
            "  ".repeat(depth + 1),
            j.name,
            j.kind.as_str(),
            j.axis.x,
            j.axis.y,
            j.axis.z
        );
    }
    for child in (0..model.bodies.len()).filter(|&c| model.bodies[c].parent == Some(body)) {
        write_tree(out, model, chain, child, depth + 1);
    }
}

/// The collision capsules of the chain's links (from the model's collision geoms) and the gaps of
/// every pair on non-adjacent links at q = 0 and at each keyframe. Geoms that give no capsule
/// (an unreadable mesh) are listed as notes: the rest of the report still stands.
fn write_capsules(out: &mut String, model: &RobotModel, chain: &Chain) {
    let (caps, errors) = kinematics::link_capsules_lenient(model, chain);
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

    let pairs = kinematics::non_adjacent_pairs(chain, &caps);
    let _ = writeln!(
        out,
        "\nself-collision distances (capsules on non-adjacent links; gap = segment distance − radii, mm; * = touching, gap ≤ 0):"
    );
    if pairs.is_empty() {
        let _ = writeln!(out, "  none: no capsules on non-adjacent links");
        return;
    }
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
    for (label, &[i, j]) in labels.iter().zip(&pairs) {
        let pad = label_width.saturating_sub(label.chars().count());
        let mut row = format!("  {label}{}", " ".repeat(pad));
        for (f, w) in frames.iter().zip(&widths) {
            let gap = kinematics::capsule_gap(chain, f, &caps[i], &caps[j]);
            let mark = if gap <= 0.0 { "*" } else { " " };
            let _ = write!(row, "  {:>w$.1}{mark}", gap * 1e3);
        }
        let _ = writeln!(out, "{}", row.trim_end());
    }
}

/// The widest column of a table: a longer name is printed whole and shifts its row (format
/// widths above u16::MAX would panic).
const MAX_COLUMN: usize = 200;
