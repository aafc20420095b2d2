//! Using trajopt as a library: read a problem, then solve it again and again with a growing
//! safety margin around every obstacle — changed on the resolved problem, in-process, without a
//! file per variant — and print how the minimum time grows and whether each run verifies.
//!
//! ```sh
//! cargo run --release --example margin_study                      # problems/ur5e_pick_place.toml
//! cargo run --release --example margin_study -- problems/fr3v2_table_box.toml 0 0.01 0.02
//! ```
// An example prints its results.
#![allow(clippy::print_stdout)]

use std::error::Error;
use std::path::PathBuf;

use trajopt::{problem, scp, verify};

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let file = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "problems/ur5e_pick_place.toml".into()),
    );
    let margins: Vec<f64> = match args.map(|a| a.parse()).collect::<Result<Vec<f64>, _>>()? {
        m if m.is_empty() => vec![0.0, 0.01, 0.02, 0.03],
        m => m,
    };

    // Parse, load the robot model (relative to the file) and resolve: errors name the file,
    // line, column and key, as the command line's do.
    let (base, settings) = problem::load(&file)?;
    println!(
        "{}: {} joints, {} waypoints, {} obstacles, {} nodes",
        base.name,
        base.chain.dof(),
        base.waypoints.len(),
        base.obstacles.len(),
        base.n_nodes
    );
    println!("margin m  status      iterations  final time s  verified  clearance beyond margin m");
    for margin in margins {
        let mut variant = base.clone();
        for obstacle in &mut variant.obstacles {
            obstacle.margin = margin;
        }
        let solution = scp::solve(&variant, &settings, &mut |_record| {});
        // The independent check: a dense rollout of the node trajectory against every
        // constraint, in continuous time.
        let dense = verify::rollout(&variant, &solution.nodes);
        let verification = verify::verify(&variant, &solution.nodes, &dense);
        // An obstacle check's value is its worst violation over the rollout: ≤ 0 is clear,
        // by −value metres beyond the margin.
        let clearance = verification
            .checks
            .iter()
            .filter(|c| c.name.starts_with("obstacle:"))
            .map(|c| -c.value)
            .fold(f64::INFINITY, f64::min);
        println!(
            "{margin:>8.3}  {:<10}  {:>10}  {:>12.4}  {:>8}  {clearance:>.4}",
            solution.status.code(),
            solution.iterations.len(),
            verification.final_time,
            verification.passed
        );
    }
    Ok(())
}
