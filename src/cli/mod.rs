//! Command-line interface: argument definitions and dispatch, one file per subcommand.

mod arguments;
mod bench;
mod bench_tasks;
mod check;
mod completions;
mod dynamics;
mod error;
mod fk;
mod init;
mod json;
mod man;
mod print;
pub mod signals;
mod solve;
mod sweep;

use clap::{Parser, Subcommand};

pub use arguments::parse;
pub use error::CliError;
pub use print::note;

/// `--version`: the crate version and the commit it was built from (`build.rs`).
const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("TRAJOPT_COMMIT"), ")");

/// Time-optimal, constraint-satisfying trajectories for robot arms.
#[derive(Parser, Debug)]
#[command(name = "trajopt", version = VERSION, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Inspect a robot model: its tree, chain, screw axes, home pose, collision capsules and a PoE
    /// self-test.
    Check(check::Args),
    /// End-effector pose for joint values.
    Fk(fk::Args),
    /// Rigid-body dynamics at one state: torques, mass matrix, gravity and bias terms.
    Dynamics(dynamics::Args),
    /// Solve a trajectory problem, verify it on the dense rollout and write the results.
    Solve(solve::Args),
    /// Solve a grid of variants of one problem (a Cartesian product of --set overrides).
    Sweep(sweep::Args),
    /// Time `solve`: whole-process runs and a per-iteration breakdown by grid density; with
    /// --tasks N, success rates and times on N random certified tasks made from the problem.
    Bench(bench::Args),
    /// Write a commented starting problem for a robot: limits, capsules and two waypoints from
    /// the model, placeholders marked where the model has none.
    Init(init::Args),
    /// Print a shell completion script (bash, elvish, fish, powershell, zsh).
    Completions(completions::Args),
    /// Print the manual page (roff), e.g. `trajopt man > trajopt.1`.
    Man(man::Args),
}

/// How a command that ran to the end came out, from best to worst.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outcome {
    /// Everything asked for was done and holds.
    Success,
    /// The command ran, but its result did not pass its own checks.
    NotVerified,
    /// Some of the input (of a batch) was bad; the rest ran.
    BadInput,
}

impl Outcome {
    /// Process exit code: 0 success, 1 not verified, 2 bad input.
    pub fn exit_code(&self) -> u8 {
        match self {
            Outcome::Success => 0,
            Outcome::NotVerified => 1,
            Outcome::BadInput => 2,
        }
    }
}

/// Runs the parsed command. `Err` means bad input (exit code 2); the message says what to fix.
pub fn run(cli: Cli) -> Result<Outcome, CliError> {
    match cli.command {
        Command::Check(args) => check::run(&args),
        Command::Fk(args) => fk::run(&args),
        Command::Dynamics(args) => dynamics::run(&args),
        Command::Solve(args) => solve::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Init(args) => init::run(&args),
        Command::Completions(args) => completions::run(&args),
        Command::Man(args) => man::run(&args),
    }
}

/// Loads a model and builds its chain, for the commands that take `ROBOT [--ee NAME]`.
fn load_chain(
    robot: &std::path::Path,
    ee: Option<&str>,
) -> Result<(trajopt::model::RobotModel, trajopt::kinematics::Chain), CliError> {
    let model = trajopt::model::load(robot)?;
    let chain = trajopt::kinematics::Chain::from_model(&model, ee)?;
    Ok((model, chain))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn argument_definitions_are_consistent() {
        Cli::command().debug_assert();
    }
}
