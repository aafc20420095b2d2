//! The guesses of the further starts of a multi-start solve ([`super::solve_verified`]), built
//! from the task rather than from one IK seed:
//!
//! 1. per waypoint, the valid configurations IK reaches from several seeds (`waypoints.rs`);
//! 2. the branch sequences through them that move the joints least, best first, never across
//!    a joint wall (a joint value at which the links collide whatever the other joints are:
//!    `walls.rs`) while another sequence avoids it (`branches.rs`);
//! 3. between consecutive waypoints, the straight joint segment when it is valid, else a
//!    shortened RRT-Connect path from [`crate::planning::connect`] (deterministic seed), its
//!    knots spread over the segment's nodes (`paths.rs`); the time scaling is the initial
//!    guess's own ([`super::init::timed_guess`]).
//!
//! Starts alternate between the best sequence with a fresh planner seed and the next-best
//! sequences. Everything is deterministic: seeds are fixed, nothing depends on threads.

mod branches;
mod paths;
mod walls;
mod waypoints;

pub use walls::Walls;

use crate::planning::rng::derive_seed;
use crate::planning::{self, Checker, PlannerSettings, RrtSettings};
use crate::problem::Problem;

/// The root of every seed the starts use.
const ROOT_SEED: u64 = 0x7A0E_5EED;
/// RRT samples per segment for a guess (the benchmark's certificates use 3000).
const RRT_SAMPLES: usize = 1500;
/// Shortcut attempts on a guess's RRT path.
const SHORTCUTS: usize = 60;
/// Cost of crossing a joint wall in a branch sequence (s of travel): more than any travel
/// within joint limits, so a sequence crosses one only when every sequence does.
const WALL_COST: f64 = 1e6;

/// The node configurations of one further start.
#[derive(Clone, Debug, PartialEq)]
pub struct StartPlan {
    /// `branches` (the k-th best branch sequence, k in `rank`).
    pub guess: String,
    /// Seed of the planner that joined its waypoints (1, 2, …; its streams derive from it).
    pub seed: u64,
    /// 1, or the factor of the denser grid the start is solved on first (a continuation: its
    /// solution, sampled back at the problem's nodes, is the guess on the problem's grid).
    pub refine: usize,
    /// One configuration per node of the grid it is solved on first.
    pub nodes_q: Vec<Vec<f64>>,
}

/// The further starts, and the evidence that the task cannot be done when IK found some
/// waypoint out of reach.
#[derive(Clone, Debug, Default)]
pub struct Plans {
    pub starts: Vec<StartPlan>,
    pub evidence: Option<String>,
}

/// Up to `count` further starts for `problem`, then up to `refined` continuations.
pub fn plans(problem: &Problem, count: usize, refined: usize) -> Plans {
    let weights: Vec<f64> = (problem.limits.qd_max.iter())
        .map(|v| 1.0 / v.max(1e-9))
        .collect();
    let found = waypoints::candidates(problem, derive_seed(ROOT_SEED, 0));
    let evidence = (problem.waypoints.iter().zip(&found))
        .find(|(w, c)| c.valid.is_empty() && c.closest_error > w.tolerance)
        .map(|(w, c)| {
            format!(
                "waypoint '{}' is out of reach within the joint limits: IK from {} seeds (orientation free) came no closer than {:.4} m (tolerance {:.4} m)",
                w.name, c.seeds, c.closest_error, w.tolerance
            )
        });
    let layers: Vec<Vec<Vec<f64>>> = (found.iter())
        .map(|c| {
            if c.valid.is_empty() {
                vec![c.closest.clone()]
            } else {
                c.valid.clone()
            }
        })
        .collect();
    let walls = Walls::find(problem);
    let cost = |a: &[f64], b: &[f64]| -> f64 {
        let travel: f64 = (a.iter().zip(b).zip(&weights))
            .map(|((x, y), w)| (y - x).abs() * w)
            .sum();
        travel + WALL_COST * walls.crossings(a, b) as f64
    };
    let sequences = branches::best_sequences(&layers, &cost, count.div_ceil(2) + 1);
    let mut starts: Vec<StartPlan> = Vec::new();
    for k in 0..count {
        // Even starts: the best sequence, another planner seed; odd: the next-best sequences.
        let rank = if k % 2 == 0 {
            0
        } else {
            k.div_ceil(2).min(sequences.len().saturating_sub(1))
        };
        let Some(sequence) = sequences.get(rank) else {
            break;
        };
        let seed = k as u64 + 1;
        let knots: Vec<Vec<f64>> = (sequence.iter().enumerate())
            .map(|(l, &c)| layers[l][c].clone())
            .collect();
        let nodes_q = nodes(problem, &knots, derive_seed(ROOT_SEED, seed), &weights);
        if starts.iter().all(|s| s.nodes_q != nodes_q) {
            starts.push(StartPlan {
                guess: format!("branches#{rank}"),
                seed,
                refine: 1,
                nodes_q,
            });
        }
    }
    // Continuations: the best sequences on a grid twice as dense, where a detour's knots fit.
    for (rank, sequence) in sequences.iter().enumerate().take(refined) {
        let Some(dense) = refine(problem, REFINE) else {
            break;
        };
        let knots: Vec<Vec<f64>> = (sequence.iter().enumerate())
            .map(|(l, &c)| layers[l][c].clone())
            .collect();
        let seed = (count + rank) as u64 + 1;
        let nodes_q = nodes(&dense, &knots, derive_seed(ROOT_SEED, seed), &weights);
        starts.push(StartPlan {
            guess: format!("branches#{rank} on a grid {REFINE}× as dense"),
            seed,
            refine: REFINE,
            nodes_q,
        });
    }
    Plans { starts, evidence }
}

/// Density factor of the continuation starts' grid.
pub const REFINE: usize = 2;

/// `problem` with every node interval split into `factor` (node k becomes node factor · k).
pub fn refine(problem: &Problem, factor: usize) -> Option<Problem> {
    let mut p = problem.clone();
    p.n_nodes = (problem.n_nodes.checked_sub(1)?).checked_mul(factor)? + 1;
    for w in &mut p.waypoints {
        w.node *= factor;
    }
    for window in &mut p.orientation_windows {
        window.start *= factor;
        window.end *= factor;
    }
    Some(p)
}

/// Whether node configurations reach every waypoint within half its tolerance with a valid
/// configuration there ([`waypoints::valid_at`]): a guess fit to go first.
pub fn respects_task(problem: &Problem, nodes_q: &[Vec<f64>]) -> bool {
    (problem.waypoints.iter().enumerate()).all(|(i, w)| {
        nodes_q
            .get(w.node)
            .is_some_and(|q| waypoints::valid_at(problem, i, q))
    })
}

/// One configuration per node through the waypoint configurations `at`: joint paths between
/// them, a fixed start joined to the first when waypoint 0 is not at node 0, the first or last
/// held before the first waypoint and after the last.
fn nodes(problem: &Problem, at: &[Vec<f64>], seed: u64, weights: &[f64]) -> Vec<Vec<f64>> {
    let settings = PlannerSettings {
        rrt: RrtSettings {
            max_samples: RRT_SAMPLES,
            ..RrtSettings::default()
        },
        shortcut_attempts: SHORTCUTS,
        seed,
        ..PlannerSettings::default()
    };
    let waypoints = &problem.waypoints;
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(problem.n_nodes);
    let first = waypoints.first().map_or(0, |w| w.node);
    match (&problem.start, at.first()) {
        (Some(start), Some(q0)) if first > 0 => {
            let mut checker = Checker::new(problem, settings.check);
            let plan = planning::connect_with(&mut checker, start, q0, &settings);
            let path = plan.map_or_else(|_| vec![start.clone(), q0.clone()], |p| p.path);
            out.extend(paths::spread(&path, first, weights));
            out.pop();
        }
        (_, Some(q0)) => out.extend(std::iter::repeat_n(q0.clone(), first)),
        _ => {}
    }
    for i in 0..at.len() {
        let Some(next) = waypoints.get(i + 1) else {
            break;
        };
        let intervals = next.node.saturating_sub(waypoints[i].node);
        let settings = PlannerSettings {
            seed: derive_seed(seed, i as u64),
            ..settings
        };
        let path = planning::connect(problem, i, &at[i], &at[i + 1], &settings)
            .map_or_else(|_| vec![at[i].clone(), at[i + 1].clone()], |p| p.path);
        let mut piece = paths::spread(&path, intervals, weights);
        piece.pop();
        out.extend(piece);
    }
    if let Some(last) = at.last() {
        out.resize(problem.n_nodes.max(out.len() + 1), last.clone());
    }
    out.truncate(problem.n_nodes);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::fk;

    use crate::problem::load_for_test as load;

    /// Every start's waypoint nodes reach their waypoints (forward kinematics) within the
    /// limits, the starts differ, and building them twice gives the same starts.
    #[test]
    fn starts_reach_the_waypoints_within_the_limits() {
        let problem = load("problems/fr3v2_pick_place.toml");
        let plans = plans(&problem, 4, 1);
        assert!(plans.evidence.is_none(), "{:?}", plans.evidence);
        assert!(plans.starts.len() >= 2);
        for start in &plans.starts {
            assert_eq!(
                start.nodes_q.len(),
                (problem.n_nodes - 1) * start.refine + 1
            );
            for w in &problem.waypoints {
                let q = &start.nodes_q[w.node * start.refine];
                let p = fk(&problem.chain, q).translation.vector;
                assert!(
                    (p - w.position).norm() <= w.tolerance,
                    "{} {}",
                    start.guess,
                    w.name
                );
            }
            for q in &start.nodes_q {
                for (j, v) in q.iter().enumerate() {
                    let l = &problem.limits;
                    assert!(*v >= l.q_min[j] && *v <= l.q_max[j]);
                }
            }
        }
        assert_eq!(plans.starts, super::plans(&problem, 4, 1).starts);
    }

    /// A waypoint no configuration reaches is named as the evidence.
    #[test]
    fn an_unreachable_waypoint_is_the_evidence() {
        let problem = load("tests/problems/fr3v2_unreachable.toml");
        let evidence = plans(&problem, 2, 0).evidence.unwrap_or_default();
        assert!(evidence.contains("out of reach"), "{evidence}");
    }

    /// On a UR5e task whose wp2 the home seed reaches only past the elbow's fold (or the
    /// shoulder lift's wall), every waypoint still gets a candidate between the folds, so the
    /// best sequence's start crosses no joint wall from node to node (with one branch per
    /// waypoint and its whole-turn equivalents, every sequence crossed one).
    #[test]
    fn a_ur5e_start_crosses_no_joint_wall() {
        let problem = load("tests/problems/ur5e_elbow_sides.toml");
        let walls = Walls::find(&problem);
        let plans = plans(&problem, 1, 0);
        let start = plans.starts.first().expect("a start");
        for (k, pair) in start.nodes_q.windows(2).enumerate() {
            assert_eq!(
                walls.crossings(&pair[0], &pair[1]),
                0,
                "nodes {k}-{}: {:?} -> {:?}",
                k + 1,
                pair[0],
                pair[1]
            );
        }
    }
}
