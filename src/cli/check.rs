//! `trajopt check ROBOT [--ee NAME] [--json]`: what the model is, as trajopt understands it.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde::Serialize;

use trajopt::kinematics::{self, Chain};
use trajopt::model::{JointKind, RobotModel};

use super::json::{self, matrix4};
use super::{Outcome, load_chain};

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

pub fn run(args: &Args) -> Result<Outcome, String> {
    let (model, chain) = load_chain(&args.robot, args.ee.as_deref())?;
    let worst = kinematics::self_test(&model, &chain, SELF_TEST_SAMPLES);
    if args.json {
        println!("{}", json::to_string(&check_json(&model, &chain)));
    } else {
        print!("{}", report(&model, &chain, worst));
    }
    // A PoE/tree disagreement is a bug in trajopt, not in the file; still, never hide it.
    if worst > SELF_TEST_TOLERANCE || !worst.is_finite() {
        eprintln!("self-test failed: PoE and tree FK differ by {worst:.3e}");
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
