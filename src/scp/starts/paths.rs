//! Node configurations along joint paths: a waypoint segment of m node intervals gets the
//! path's knots as nodes where it can (each straight piece gets a share of the m intervals in
//! proportion to its length, at least one, by largest remainder), evenly spaced along each
//! piece; with more pieces than intervals, nodes at evenly spaced lengths along the polyline.

/// `intervals + 1` configurations from the first knot of `path` to its last; lengths are
/// Σ_j w_j |Δq_j|.
pub fn spread(path: &[Vec<f64>], intervals: usize, weights: &[f64]) -> Vec<Vec<f64>> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    if path.len() == 1 || intervals == 0 {
        return vec![first.clone(); intervals + 1];
    }
    let length = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .zip(weights)
            .map(|((x, y), w)| (y - x).abs() * w)
            .sum()
    };
    let pieces: Vec<f64> = path.windows(2).map(|p| length(&p[0], &p[1])).collect();
    let total: f64 = pieces.iter().sum();
    if total <= 0.0 {
        return vec![first.clone(); intervals + 1];
    }
    if pieces.len() > intervals {
        return along(path, &pieces, total, intervals);
    }
    let counts = shares(&pieces, total, intervals);
    let mut out = vec![first.clone()];
    for (p, &c) in counts.iter().enumerate() {
        for s in 1..=c {
            out.push(lerp(&path[p], &path[p + 1], s as f64 / c as f64));
        }
    }
    out
}

/// `intervals` split over the pieces: one each, the rest by largest remainder of the
/// proportional share (ties to the earlier piece).
fn shares(pieces: &[f64], total: f64, intervals: usize) -> Vec<usize> {
    let spare = intervals - pieces.len();
    let exact: Vec<f64> = pieces.iter().map(|l| spare as f64 * l / total).collect();
    let mut counts: Vec<usize> = exact.iter().map(|x| 1 + x.floor() as usize).collect();
    let mut left = intervals - counts.iter().sum::<usize>();
    let mut order: Vec<usize> = (0..pieces.len()).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (exact[a] - exact[a].floor(), exact[b] - exact[b].floor());
        rb.total_cmp(&ra)
    });
    for &p in order.iter().cycle() {
        if left == 0 {
            break;
        }
        counts[p] += 1;
        left -= 1;
    }
    counts
}

/// Nodes at evenly spaced lengths along the polyline.
fn along(path: &[Vec<f64>], pieces: &[f64], total: f64, intervals: usize) -> Vec<Vec<f64>> {
    (0..=intervals)
        .map(|k| {
            let mut s = total * k as f64 / intervals as f64;
            for (p, &l) in pieces.iter().enumerate() {
                if s <= l || p + 1 == pieces.len() {
                    let u = if l > 0.0 {
                        (s / l).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    return lerp(&path[p], &path[p + 1], u);
                }
                s -= l;
            }
            path[path.len() - 1].clone()
        })
        .collect()
}

fn lerp(a: &[f64], b: &[f64], u: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + (y - x) * u).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knots_become_nodes_when_there_are_enough_intervals() {
        let path = vec![vec![0.0], vec![1.0], vec![4.0]];
        let nodes = spread(&path, 5, &[1.0]);
        // Lengths 1 and 3: one interval each; the three spare by share (0.75, 2.25) give 0 and
        // 2, and the last goes to the larger remainder (0.75): 2 and 3 intervals.
        let want = [0.0, 0.5, 1.0, 2.0, 3.0, 4.0].map(|x| vec![x]);
        assert_eq!(nodes, want.to_vec());
        let coarse = spread(&path, 2, &[1.0]);
        assert_eq!(coarse, vec![vec![0.0], vec![1.0], vec![4.0]]);
        let fewer = spread(&[vec![0.0], vec![1.0], vec![2.0], vec![4.0]], 2, &[1.0]);
        assert_eq!(fewer, vec![vec![0.0], vec![2.0], vec![4.0]]);
        assert_eq!(spread(&[vec![1.0]], 2, &[1.0]).len(), 3);
    }
}
