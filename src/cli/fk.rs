//! `trajopt fk ROBOT [--ee NAME] (--q a,b,… | --q-file FILE) [--json]`: end-effector poses.

use std::path::{Path, PathBuf};

use trajopt::diagnostic::Diagnostic;
use trajopt::kinematics::{self, Chain};

use super::json::{self, PoseJson};
use super::print::print_line;
use super::{CliError, Outcome, load_chain};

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
    /// Print JSON Lines: one object per configuration (one for --q, one per line of --q-file).
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    let (_, chain) = load_chain(&args.robot, args.ee.as_deref())?;
    let configurations = match (&args.q, &args.q_file) {
        (Some(q), _) => vec![parse_configuration(q, &chain).map_err(|e| e.on_the_command_line())?],
        (None, Some(file)) => read_configurations(file, &chain)?,
        (None, None) => {
            return Err(CliError::argument(
                "no joint values",
                "give them with --q or --q-file",
            ));
        }
    };
    let poses: Vec<PoseJson> = configurations
        .iter()
        .map(|q| PoseJson::new(&kinematics::fk(&chain, q)))
        .collect();
    if args.json {
        for pose in &poses {
            print_line(json::line(pose))?;
        }
    } else {
        for pose in &poses {
            let [x, y, z] = pose.position;
            let [w, qx, qy, qz] = pose.quaternion_wxyz;
            print_line(format_args!(
                "position [{x:.9} {y:.9} {z:.9}]  quaternion wxyz [{w:.9} {qx:.9} {qy:.9} {qz:.9}]"
            ))?;
        }
    }
    Ok(Outcome::Success)
}

fn read_configurations(file: &Path, chain: &Chain) -> Result<Vec<Vec<f64>>, CliError> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| CliError::unreadable(file, &e, "check the path of the --q-file"))?;
    let mut configurations = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let q = parse_configuration(line, chain).map_err(|e| e.in_file(file, i + 1))?;
        configurations.push(q);
    }
    if configurations.is_empty() {
        return Err(CliError::Input(
            Diagnostic::new(file, "no configurations in the file")
                .with_hint("write one comma-separated configuration per line"),
        ));
    }
    Ok(configurations)
}

/// How joint values are written.
const FORMAT_HINT: &str =
    "write finite numbers in radians/metres separated by commas, e.g. --q 0,-0.5,0,-2.1,0,1.6,0.8";

/// Joint values that cannot be used: what is wrong, where in the text (1-based column), the fix.
struct BadValues {
    column: usize,
    message: String,
    hint: &'static str,
}

impl BadValues {
    /// As the value of `--q`.
    fn on_the_command_line(self) -> CliError {
        CliError::argument(format!("--q: {}", self.message), self.hint)
    }

    /// As line `line` of `file`.
    fn in_file(self, file: &Path, line: usize) -> CliError {
        let clamp = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        CliError::Input(
            Diagnostic::new(file, self.message)
                .at(clamp(line), clamp(self.column))
                .with_hint(self.hint),
        )
    }
}

/// Parses `a,b,…` into one finite value per chain joint.
fn parse_configuration(text: &str, chain: &Chain) -> Result<Vec<f64>, BadValues> {
    let mut q = Vec::new();
    let mut column = 1;
    for (i, raw) in text.split(',').enumerate() {
        let item = raw.trim();
        let at = column + raw.chars().take_while(|c| c.is_whitespace()).count();
        column += raw.chars().count() + 1;
        let bad = |message: String| BadValues {
            column: at,
            message,
            hint: FORMAT_HINT,
        };
        let value: f64 = item
            .parse()
            .map_err(|_| bad(format!("value {} ('{item}') is not a number", i + 1)))?;
        if !value.is_finite() {
            return Err(bad(format!(
                "value {} is {item}, but joint values must be finite",
                i + 1
            )));
        }
        q.push(value);
    }
    if q.len() != chain.dof() {
        let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
        return Err(BadValues {
            column: 1,
            message: format!(
                "{} values given, but the chain to '{}' has {} joints ({})",
                q.len(),
                chain.ee_name(),
                chain.dof(),
                names.join(", ")
            ),
            hint: "give one value per joint, in this order",
        });
    }
    Ok(q)
}
