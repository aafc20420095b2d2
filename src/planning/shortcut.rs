//! Path shortcutting: replace a stretch of a joint path by the straight segment between two of
//! its points whenever that segment is valid (Geraerts & Overmars, 2007, "random shortcuts").
//! Then knots that a straight segment can skip are dropped. Deterministic for a given [`Rng`].

use super::checker::Checker;
use super::rng::Rng;

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Joint-space length of a polyline.
pub fn path_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| distance(&w[0], &w[1])).sum()
}

/// The point at arc length `s` of the polyline, and the index of the knot that ends its piece.
fn point_at(path: &[Vec<f64>], s: f64) -> (Vec<f64>, usize) {
    let mut left = s;
    for i in 1..path.len() {
        let l = distance(&path[i - 1], &path[i]);
        if left <= l || i == path.len() - 1 {
            let t = if l > 0.0 {
                (left / l).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = path[i - 1]
                .iter()
                .zip(&path[i])
                .map(|(a, b)| a + t * (b - a))
                .collect();
            return (q, i);
        }
        left -= l;
    }
    (path[0].clone(), 1)
}

/// Shortens a valid path (first and last knots kept) by `attempts` random shortcuts, then drops
/// every knot the straight segment from the previous kept knot can skip.
pub fn shortcut(
    checker: &mut Checker,
    path: Vec<Vec<f64>>,
    attempts: usize,
    rng: &mut Rng,
) -> Vec<Vec<f64>> {
    let mut path = path;
    for _ in 0..attempts {
        if path.len() < 3 {
            break;
        }
        let total = path_length(&path);
        let (mut s0, mut s1) = (rng.range(0.0, total), rng.range(0.0, total));
        if s0 > s1 {
            std::mem::swap(&mut s0, &mut s1);
        }
        let (p0, i0) = point_at(&path, s0);
        let (p1, i1) = point_at(&path, s1);
        // Only worth it when the two points lie on different pieces. The stubs left of the
        // pieces they cut are checked as they now stand, so that every piece of the result has
        // passed its own check (a piece of a valid segment is valid in the continuous sense,
        // but its own checks sit elsewhere and could see the slack a hair short).
        if i0 == i1
            || !checker.segment_valid(&p0, &p1)
            || !checker.segment_valid(&path[i0 - 1], &p0)
            || !checker.segment_valid(&p1, &path[i1])
        {
            continue;
        }
        let mut next = Vec::with_capacity(path.len());
        next.extend(path[..i0].iter().cloned());
        next.push(p0);
        next.push(p1);
        next.extend(path[i1..].iter().cloned());
        path = next;
    }
    prune(checker, path)
}

/// Greedy knot removal: from each kept knot, jump to the farthest later knot a valid straight
/// segment reaches.
fn prune(checker: &mut Checker, path: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    if path.len() < 3 {
        return path;
    }
    let mut kept = vec![path[0].clone()];
    let mut i = 0;
    while i < path.len() - 1 {
        let mut j = path.len() - 1;
        while j > i + 1 && !checker.segment_valid(&path[i], &path[j]) {
            j -= 1;
        }
        kept.push(path[j].clone());
        i = j;
    }
    kept
}
