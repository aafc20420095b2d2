//! `trajopt fk ROBOT [--ee NAME] (--q a,b,… | --q-file FILE) [--json]`: end-effector poses.

use std::path::PathBuf;

use trajopt::kinematics::{self, Chain};

use super::json::{self, PoseJson};
use super::{Outcome, load_chain};

#[derive(clap::Args, Debug)]
#[command(group = clap::ArgGroup::new("input").required(true).args(["q", "q_file"]))]
pub struct Args {
    /// Robot model file (MJCF .xml or URDF .urdf).
    robot: PathBuf,
    /// End-effector body, link or site (default: the model's unique leaf body).
    #[arg(long)]
    ee: Option<String>,
    /// Joint values, comma-separated, radians/metres, chain order (e.g. `--q -0.4,0.1,…`).
    #[arg(long, allow_hyphen_values = true)]
    q: Option<String>,
    /// File with one comma-separated configuration per line.
    #[arg(long)]
    q_file: Option<PathBuf>,
    /// Print JSON (one object for --q, an array for --q-file).
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<Outcome, String> {
    let (_, chain) = load_chain(&args.robot, args.ee.as_deref())?;
    let configurations = match (&args.q, &args.q_file) {
        (Some(q), _) => vec![parse_configuration(q, &chain).map_err(|e| format!("--q: {e}"))?],
        (None, Some(file)) => read_configurations(file, &chain)?,
        (None, None) => return Err("give joint values with --q or --q-file".into()),
    };
    let poses: Vec<PoseJson> = configurations
        .iter()
        .map(|q| PoseJson::new(&kinematics::fk(&chain, q)))
        .collect();
    if args.json {
        match (&args.q, poses.as_slice()) {
            (Some(_), [one]) => println!("{}", json::to_string(one)),
            _ => println!("{}", json::to_string(&poses)),
        }
    } else {
        for pose in &poses {
            let [x, y, z] = pose.position;
            let [w, qx, qy, qz] = pose.quaternion_wxyz;
            println!(
                "position [{x:.9} {y:.9} {z:.9}]  quaternion wxyz [{w:.9} {qx:.9} {qy:.9} {qz:.9}]"
            );
        }
    }
    Ok(Outcome::Success)
}

fn read_configurations(file: &PathBuf, chain: &Chain) -> Result<Vec<Vec<f64>>, String> {
    let text = std::fs::read_to_string(file).map_err(|e| {
        format!(
            "{}: cannot read the file: {e}\n  hint: check the path of the --q-file",
            file.display()
        )
    })?;
    let mut configurations = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let q = parse_configuration(line, chain)
            .map_err(|e| format!("{}:{}: {e}", file.display(), i + 1))?;
        configurations.push(q);
    }
    if configurations.is_empty() {
        return Err(format!(
            "{}: no configurations in the file\n  hint: write one comma-separated configuration per line",
            file.display()
        ));
    }
    Ok(configurations)
}

/// How joint values are written.
const FORMAT_HINT: &str =
    "write finite numbers in radians/metres separated by commas, e.g. --q 0,-0.5,0,-2.1,0,1.6,0.8";

/// Parses `a,b,…` into one finite value per chain joint.
fn parse_configuration(text: &str, chain: &Chain) -> Result<Vec<f64>, String> {
    let mut q = Vec::new();
    for (i, item) in text.split(',').enumerate() {
        let item = item.trim();
        let value: f64 = item.parse().map_err(|_| {
            format!(
                "value {} ('{item}') is not a number\n  hint: {FORMAT_HINT}",
                i + 1
            )
        })?;
        if !value.is_finite() {
            return Err(format!(
                "value {} is {item}, but joint values must be finite\n  hint: {FORMAT_HINT}",
                i + 1
            ));
        }
        q.push(value);
    }
    if q.len() != chain.dof() {
        let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
        return Err(format!(
            "{} values given, but the chain to '{}' has {} joints ({})\n  hint: give one value per joint, in this order",
            q.len(),
            chain.ee_name(),
            chain.dof(),
            names.join(", ")
        ));
    }
    Ok(q)
}
