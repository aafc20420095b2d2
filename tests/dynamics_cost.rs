//! The cost of the solver's dynamics call — τ, M, ∂τ/∂q, ∂τ/∂q̇ at one state of the FR3 v2 into
//! a reused workspace — measured, never asserted (the machine's speed drifts). Run by hand:
//!
//! ```sh
//! cargo test --release --test dynamics_cost -- --ignored --nocapture
//! # instruction counts (stable): the inclusive Ir of rnea_derivatives over its calls
//! valgrind --tool=callgrind --callgrind-out-file=cg.out target/release/deps/dynamics_cost-* --ignored
//! callgrind_annotate --inclusive=yes cg.out | grep rnea_derivatives
//! ```
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::path::Path;
use std::time::Instant;

use trajopt::dynamics::{self, Data, Model};
use trajopt::kinematics::Chain;

#[test]
#[ignore = "a measurement, run by hand"]
fn fr3v2_rnea_derivatives_cost() {
    let (robot, physics) =
        trajopt::model::load_with_physics(Path::new("robots/fr3v2.xml")).expect("model");
    let chain = Chain::from_model(&robot, None).expect("chain");
    let model = Model::new(&robot, &physics, &chain).expect("dynamics");
    let mut data = Data::new(&model);
    let n = model.dof();
    let states: Vec<[Vec<f64>; 3]> = (0..256)
        .map(|k| {
            let f = |s: f64| {
                (0..n)
                    .map(|i| ((k * n + i) as f64 * s).sin())
                    .collect::<Vec<f64>>()
            };
            [f(0.37), f(1.13), f(2.71)]
        })
        .collect();
    let calls: usize = std::env::var("TRAJOPT_DYNAMICS_CALLS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let mut batches = Vec::new();
    let mut sink = 0.0;
    for _ in 0..11 {
        let start = Instant::now();
        for c in 0..calls {
            let [q, qd, qdd] = &states[c % states.len()];
            dynamics::rnea_derivatives(&model, &mut data, q, qd, qdd);
            sink += data.dtau_dq[(1, 2)];
        }
        batches.push(start.elapsed().as_nanos() as f64 / calls as f64);
    }
    batches.sort_by(f64::total_cmp);
    eprintln!(
        "rnea_derivatives (FR3 v2, 7 dof): median {:.0} ns per call over 11 batches of {calls} (min {:.0}, max {:.0}); checksum {sink:.3}",
        batches[5], batches[0], batches[10]
    );
}
