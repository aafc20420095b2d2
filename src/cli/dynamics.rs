//! `trajopt dynamics ROBOT [--ee NAME] --q a,b,… [--qd …] [--qdd …] [--no-gravity] [--json]`:
//! the rigid-body dynamics at one state — τ, M(q), g(q) and the bias, with
//! τ = M(q) q̈ + bias and bias = C(q, q̇) q̇ + g(q) + damping ∘ q̇.
//!
//! `--json` prints one object on one line (a contract: scripts parse it):
//! `{"joints": [names], "tau": [n], "mass_matrix": [[n×n]], "gravity": [n], "bias": [n]}`,
//! values in chain order (the order of `check`'s joints), SI units.

use std::fmt::Write as _;
use std::path::PathBuf;

use nalgebra::Vector3;
use serde::Serialize;

use trajopt::dynamics::{self, Data, Model};
use trajopt::kinematics::Chain;

use super::print::{print, print_line};
use super::{CliError, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot model file (MJCF .xml or URDF .urdf).
    robot: PathBuf,
    /// End-effector body, link or site (default: the model's unique leaf body).
    #[arg(long)]
    ee: Option<String>,
    /// Joint positions, comma-separated, radians/metres, chain order.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Joint velocities (rad/s, m/s); zeros by default.
    #[arg(long, allow_hyphen_values = true)]
    qd: Option<String>,
    /// Joint accelerations (rad/s², m/s²); zeros by default.
    #[arg(long, allow_hyphen_values = true)]
    qdd: Option<String>,
    /// Leave gravity out: `gravity` is zeros and τ and the bias exclude it.
    #[arg(long)]
    no_gravity: bool,
    /// Print one JSON object on one line instead of the table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct DynamicsJson<'a> {
    joints: Vec<&'a str>,
    tau: Vec<f64>,
    mass_matrix: Vec<Vec<f64>>,
    gravity: Vec<f64>,
    bias: Vec<f64>,
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    let (robot, physics) = trajopt::model::load_with_physics(&args.robot)?;
    let chain = Chain::from_model(&robot, args.ee.as_deref())?;
    let q = values("--q", Some(&args.q), &chain)?;
    let qd = values("--qd", args.qd.as_deref(), &chain)?;
    let qdd = values("--qdd", args.qdd.as_deref(), &chain)?;
    let mut model = Model::new(&robot, &physics, &chain)?;
    if args.no_gravity {
        model = model.with_gravity(Vector3::zeros());
    }
    let mut data = Data::new(&model);
    let n = model.dof();
    let tau = dynamics::rnea(&model, &mut data, &q, &qd, &qdd)
        .as_slice()
        .to_vec();
    let bias = dynamics::rnea(&model, &mut data, &q, &qd, &vec![0.0; n])
        .as_slice()
        .to_vec();
    let gravity = dynamics::gravity(&model, &mut data, &q).as_slice().to_vec();
    let mass = dynamics::crba(&model, &mut data, &q);
    let out = DynamicsJson {
        joints: chain.joints().iter().map(|j| j.name.as_str()).collect(),
        tau,
        mass_matrix: mass
            .row_iter()
            .map(|r| r.iter().copied().collect())
            .collect(),
        gravity,
        bias,
    };
    let finite = out
        .tau
        .iter()
        .chain(&out.gravity)
        .chain(&out.bias)
        .all(|v| v.is_finite())
        && out.mass_matrix.iter().flatten().all(|v| v.is_finite());
    if !finite {
        return Err(CliError::argument(
            "the dynamics overflow at this state (a torque is not finite)",
            format!("{FORMAT_HINT}, of a size a robot can reach"),
        ));
    }
    if args.json {
        print_line(super::json::line(&out))?;
    } else {
        print(&table(&args.robot, &chain, &model, &out, [&q, &qd, &qdd]))?;
    }
    Ok(Outcome::Success)
}

/// How joint values are written.
const FORMAT_HINT: &str = "write finite numbers (radians/metres, per second, per second²) separated by commas, one per joint";

/// Parses the values of option `flag` (zeros when absent): one finite number per chain joint.
fn values(flag: &str, text: Option<&str>, chain: &Chain) -> Result<Vec<f64>, CliError> {
    let Some(text) = text else {
        return Ok(vec![0.0; chain.dof()]);
    };
    let mut out = Vec::new();
    for (i, item) in text.split(',').enumerate() {
        let item = item.trim();
        let value: f64 = item.parse().map_err(|_| {
            CliError::argument(
                format!("{flag}: value {} ('{item}') is not a number", i + 1),
                FORMAT_HINT,
            )
        })?;
        if !value.is_finite() {
            return Err(CliError::argument(
                format!(
                    "{flag}: value {} is {item}, but joint values must be finite",
                    i + 1
                ),
                FORMAT_HINT,
            ));
        }
        out.push(value);
    }
    if out.len() != chain.dof() {
        let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
        return Err(CliError::argument(
            format!(
                "{flag}: {} values given, but the chain to '{}' has {} joints ({})",
                out.len(),
                chain.ee_name(),
                chain.dof(),
                names.join(", ")
            ),
            "give one value per joint, in this order",
        ));
    }
    Ok(out)
}

/// The human report: per joint the state, τ, g and the bias; then M.
fn table(
    robot: &std::path::Path,
    chain: &Chain,
    model: &Model,
    out: &DynamicsJson,
    [q, qd, qdd]: [&[f64]; 3],
) -> String {
    let mut s = String::new();
    let g = model.gravity();
    let _ = writeln!(
        s,
        "{}: chain to '{}', {} joints, gravity [{} {} {}] m/s²\n",
        robot.display(),
        chain.ee_name(),
        chain.dof(),
        g.x,
        g.y,
        g.z
    );
    let width = out
        .joints
        .iter()
        .map(|j| j.len())
        .max()
        .unwrap_or(5)
        .clamp(5, 200); // widths above u16::MAX panic
    let _ = writeln!(
        s,
        "{:width$}  {:>11} {:>11} {:>11}  {:>12} {:>12} {:>12}",
        "joint", "q", "qd", "qdd", "tau", "gravity", "bias"
    );
    for (i, name) in out.joints.iter().enumerate() {
        let _ = writeln!(
            s,
            "{name:width$}  {:>11.5} {:>11.5} {:>11.5}  {:>12.6} {:>12.6} {:>12.6}",
            q[i], qd[i], qdd[i], out.tau[i], out.gravity[i], out.bias[i]
        );
    }
    let _ = writeln!(
        s,
        "\nunits: rad, rad/s, rad/s², N·m (m, m/s, m/s², N for slides)\n\nmass matrix M(q) (armature included):"
    );
    for row in &out.mass_matrix {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:>11.6}")).collect();
        let _ = writeln!(s, "  [{}]", cells.join(" "));
    }
    let _ = writeln!(
        s,
        "\ntau = M(q) qdd + bias,  bias = C(q, qd) qd + g(q) + damping qd  (joint friction not modelled)"
    );
    s
}
