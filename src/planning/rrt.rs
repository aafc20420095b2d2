//! RRT-Connect (Kuffner & LaValle, 2000) in joint space: two trees, one from each end, grown
//! towards uniform samples of the joint-limit box; after each extension of one tree, the other
//! greedily connects to the new node. Every edge is a straight joint segment checked by
//! [`Checker::segment_valid`], so the path found is valid as a whole.
//!
//! Under orientation windows, samples and extension steps are projected into the windows
//! ([`super::project`]) before they are checked, as in CBiRRT.
//!
//! Deterministic: the samples come from [`Rng`] seeded by the caller, nearest neighbours are
//! found by a linear scan that breaks ties by insertion order, and the budget is a count of
//! samples, never a clock.

use super::checker::Checker;
use super::project;
use super::rng::Rng;

/// Settings of [`rrt_connect`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RrtSettings {
    /// Largest joint-space step of one extension (Euclidean norm, rad or m). Default 0.3.
    pub extend: f64,
    /// The same under orientation windows, whose projections need short steps. Default 0.1.
    pub extend_constrained: f64,
    /// Samples drawn before giving up. Default 3000.
    pub max_samples: usize,
}

impl Default for RrtSettings {
    fn default() -> Self {
        RrtSettings {
            extend: 0.3,
            extend_constrained: 0.1,
            max_samples: 3000,
        }
    }
}

/// What [`rrt_connect`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtReport {
    /// The path from start to goal (both included), or `None` when the budget ran out.
    pub path: Option<Vec<Vec<f64>>>,
    pub samples: usize,
    /// Nodes of both trees at the end.
    pub nodes: usize,
}

struct Tree {
    q: Vec<Vec<f64>>,
    parent: Vec<usize>,
}

impl Tree {
    fn new(root: &[f64]) -> Tree {
        Tree {
            q: vec![root.to_vec()],
            parent: vec![0],
        }
    }

    fn nearest(&self, target: &[f64]) -> usize {
        let mut best = (0, f64::INFINITY);
        for (i, q) in self.q.iter().enumerate() {
            let d = distance2(q, target);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    /// Root-to-node configurations.
    fn branch(&self, mut node: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.q[node].clone()];
        while node != 0 {
            node = self.parent[node];
            out.push(self.q[node].clone());
        }
        out.reverse();
        out
    }
}

#[derive(PartialEq)]
enum Step {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Slack below a window's max angle that projections aim at (rad): room for the turn between
/// two projected configurations beyond the checker's own slack.
fn aim(checker: &Checker) -> f64 {
    2.0 * checker.settings().angle_clearance
}

/// One step of at most `extend` from the tree's nearest node towards `target` (projected into
/// the windows when there are any).
fn extend(tree: &mut Tree, target: &[f64], checker: &mut Checker, step: f64) -> Step {
    let near = tree.nearest(target);
    let from = tree.q[near].clone();
    let d = distance2(&from, target).sqrt();
    let (mut to, mut reached) = if d <= step {
        (target.to_vec(), true)
    } else {
        let t = step / d;
        (
            from.iter()
                .zip(target)
                .map(|(a, b)| a + t * (b - a))
                .collect(),
            false,
        )
    };
    if !checker.windows().is_empty() {
        match project::into_windows(checker, &to, aim(checker)) {
            Some(p) => {
                reached &= p == to;
                to = p;
            }
            None => return Step::Trapped,
        }
        // A projection that undoes most of the step makes too little progress (and would let
        // a connection creep on forever).
        if !reached && distance2(&to, target).sqrt() > d - 0.25 * step {
            return Step::Trapped;
        }
    }
    if !checker.segment_valid(&from, &to) {
        return Step::Trapped;
    }
    tree.q.push(to);
    tree.parent.push(near);
    let node = tree.q.len() - 1;
    if reached {
        Step::Reached(node)
    } else {
        Step::Advanced(node)
    }
}

/// Extends towards `target` until it is reached or the way is blocked.
fn connect(tree: &mut Tree, target: &[f64], checker: &mut Checker, step: f64) -> Step {
    loop {
        match extend(tree, target, checker, step) {
            Step::Advanced(_) => continue,
            other => return other,
        }
    }
}

/// A valid joint path from `start` to `goal` (both must be valid), by RRT-Connect.
pub fn rrt_connect(
    checker: &mut Checker,
    start: &[f64],
    goal: &[f64],
    settings: &RrtSettings,
    rng: &mut Rng,
) -> RrtReport {
    let limits = &checker.problem().limits;
    let (lo, hi) = (limits.q_min.clone(), limits.q_max.clone());
    let mut a = Tree::new(start);
    let mut b = Tree::new(goal);
    // `a` is the tree grown from `start` when this is false.
    let mut swapped = false;
    let mut sample = vec![0.0; start.len()];
    let constrained = !checker.windows().is_empty();
    let step = if constrained {
        settings.extend_constrained
    } else {
        settings.extend
    };
    for samples in 1..=settings.max_samples {
        for (j, v) in sample.iter_mut().enumerate() {
            *v = rng.range(lo[j], hi[j]);
        }
        if constrained {
            match project::into_windows(checker, &sample, aim(checker)) {
                Some(p) => sample = p,
                None => {
                    std::mem::swap(&mut a, &mut b);
                    swapped = !swapped;
                    continue;
                }
            }
        }
        if let Step::Reached(new) | Step::Advanced(new) = extend(&mut a, &sample, checker, step) {
            let target = a.q[new].clone();
            if let Step::Reached(joint) = connect(&mut b, &target, checker, step) {
                let (from_start, from_goal) = if swapped {
                    (b.branch(joint), a.branch(new))
                } else {
                    (a.branch(new), b.branch(joint))
                };
                let mut path = from_start;
                // The meeting configuration ends both branches: keep it once.
                path.extend(from_goal.into_iter().rev().skip(1));
                return RrtReport {
                    path: Some(path),
                    samples,
                    nodes: a.q.len() + b.q.len(),
                };
            }
        }
        std::mem::swap(&mut a, &mut b);
        swapped = !swapped;
    }
    RrtReport {
        path: None,
        samples: settings.max_samples,
        nodes: a.q.len() + b.q.len(),
    }
}
