//! `trajopt sweep PROBLEM --grid KEY=V1,V2,… [--grid …] [-o DIR] [-j N] [--set …] [--no-html]`:
//! solve every combination of the grid values (a Cartesian product of `--set` overrides), each
//! into `DIR/run-NNN/` (with every output file of `solve`, `trajectory.html` unless
//! `--no-html`), with one summary line per run (JSON Lines with `--json`) in grid order.

use std::path::{Path, PathBuf};

use trajopt::output::Extras;

use super::solve::{run_batch_with, stem};
use super::{CliError, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Problem file (TOML).
    problem: PathBuf,
    /// A swept key and its values: KEY=V1,V2,… (values separated by `;` instead when they contain
    /// commas, e.g. 'obstacles.0.center=[0.4,0,0.3];[0.5,0,0.3]'). Repeat for more dimensions.
    #[arg(long, value_name = "KEY=VALUES", required = true)]
    grid: Vec<String>,
    /// Overrides applied to every run (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Directory of the runs (default out/<stem>-sweep/).
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Runs solved at once.
    #[arg(short, long, default_value_t = 1, allow_negative_numbers = true,
          value_parser = super::arguments::count::<0>)]
    jobs: usize,
    /// Print one summary.json line per run on stdout.
    #[arg(long)]
    json: bool,
    /// No report lines on stderr.
    #[arg(short, long)]
    quiet: bool,
    /// Do not write trajectory.html in the runs' folders.
    #[arg(long)]
    no_html: bool,
    /// Also write trajectory_ros2.mcap and trajectory.json in the runs' folders.
    #[arg(long)]
    ros2: bool,
    /// Link meshes in trajectory.mcap: embed (inside the file), link (file:// URLs) or none.
    #[arg(long, value_name = "embed|link|none", default_value = "embed")]
    meshes: trajopt::output::Meshes,
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    let axes = args
        .grid
        .iter()
        .map(|g| axis(g))
        .collect::<Result<Vec<_>, _>>()?;
    check_axes(&args.grid, &axes)?;
    let base = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{}-sweep", stem(&args.problem))));
    let jobs: Vec<(PathBuf, PathBuf, Vec<String>)> = product(&axes)
        .into_iter()
        .enumerate()
        .map(|(i, combination)| {
            let mut set = args.set.clone();
            set.extend(combination);
            (args.problem.clone(), base.join(format!("run-{i:03}")), set)
        })
        .collect();
    let extras = Extras {
        html: !args.no_html,
        ros2: args.ros2,
        meshes: args.meshes,
        ..Extras::default()
    };
    run_batch_with(&jobs, args.jobs, args.json, args.quiet, extras)
}

/// `KEY=V1,V2` ⇒ ["KEY=V1", "KEY=V2"].
fn axis(grid: &str) -> Result<Vec<String>, CliError> {
    let (key, values) = grid.split_once('=').ok_or_else(|| {
        CliError::argument(
            format!("--grid {grid}: expected KEY=V1,V2,…"),
            "e.g. --grid obstacles.0.radius=0.04,0.06",
        )
    })?;
    let separator = if values.contains(';') || values.contains('[') {
        ';'
    } else {
        ','
    };
    let key = key.trim();
    if key.is_empty() {
        return Err(CliError::argument(
            format!("--grid {grid}: no key before '='"),
            "e.g. --grid obstacles.0.radius=0.04,0.06",
        ));
    }
    let values: Vec<&str> = values.split(separator).map(str::trim).collect();
    if values.len() > 1 && values.iter().any(|v| v.is_empty()) {
        return Err(CliError::argument(
            format!("--grid {grid}: an empty value between '{separator}'s"),
            format!("remove the extra '{separator}', or write the value"),
        ));
    }
    let values: Vec<String> = values
        .into_iter()
        .filter(|v| !v.is_empty())
        .map(|v| format!("{key}={v}"))
        .collect();
    if values.is_empty() {
        return Err(CliError::argument(
            format!("--grid {grid}: no values given"),
            "e.g. --grid obstacles.0.radius=0.04,0.06",
        ));
    }
    Ok(values)
}

/// The most runs one sweep makes.
const MAX_RUNS: usize = 100_000;

/// No key on two axes (both would set the same value, the later winning), and at most
/// [`MAX_RUNS`] combinations.
fn check_axes(grids: &[String], axes: &[Vec<String>]) -> Result<(), CliError> {
    let key = |grid: &str| {
        grid.split_once('=')
            .map_or("", |(k, _)| k.trim())
            .to_string()
    };
    for (i, grid) in grids.iter().enumerate() {
        if let Some(earlier) = grids[..i].iter().find(|g| key(g) == key(grid)) {
            return Err(CliError::argument(
                format!(
                    "--grid {grid}: the key {} is already swept by --grid {earlier}",
                    key(grid)
                ),
                "give each key one --grid with all its values",
            ));
        }
    }
    let runs = axes
        .iter()
        .try_fold(1usize, |n, axis| n.checked_mul(axis.len()))
        .filter(|&n| n <= MAX_RUNS);
    if runs.is_none() {
        return Err(CliError::argument(
            format!("the --grid values make more than {MAX_RUNS} runs"),
            "sweep fewer values per key, or split the sweep",
        ));
    }
    Ok(())
}

/// Every combination, the first axis varying slowest.
fn product(axes: &[Vec<String>]) -> Vec<Vec<String>> {
    axes.iter().fold(vec![Vec::new()], |combinations, axis| {
        combinations
            .iter()
            .flat_map(|prefix| {
                axis.iter().map(move |value| {
                    let mut next = prefix.clone();
                    next.push(value.clone());
                    next
                })
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_expand_to_their_cartesian_product_in_order() {
        let a = axis("obstacles.0.radius=0.04,0.06").unwrap();
        let b = axis("obstacles.0.center=[0.4,0,0.3];[0.5,0,0.3]").unwrap();
        assert_eq!(
            b,
            vec![
                "obstacles.0.center=[0.4,0,0.3]",
                "obstacles.0.center=[0.5,0,0.3]"
            ]
        );
        let all = product(&[a, b]);
        assert_eq!(all.len(), 4);
        assert_eq!(
            all[1],
            vec!["obstacles.0.radius=0.04", "obstacles.0.center=[0.5,0,0.3]"]
        );
        assert!(axis("nothing").is_err());
        assert!(axis("k=").is_err());
    }
}
