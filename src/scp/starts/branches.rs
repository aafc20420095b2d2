//! The sequence of IK branches through the waypoints that moves the joints least: one
//! candidate configuration per waypoint, minimising Σ cost(q_i, q_{i+1}) with the caller's
//! cost (the starts': the travel Σ_j |b_j − a_j| / qd_max_j, each joint in time at full speed,
//! plus a penalty per joint wall crossed, see `walls.rs`), by
//! dynamic programming over the layers of candidates, keeping the k best partial sequences per
//! candidate (so the 2nd, 3rd… best sequences come out too). Ties go to the earlier candidate.

/// One partial sequence ending at a candidate: its cost and where it came from.
#[derive(Clone, Copy, Debug)]
struct Entry {
    cost: f64,
    /// (candidate, rank) in the previous layer.
    from: Option<(usize, usize)>,
}

/// Up to `k` sequences (one candidate index per layer), cheapest first. Empty when a layer is.
pub fn best_sequences(
    layers: &[Vec<Vec<f64>>],
    cost: &dyn Fn(&[f64], &[f64]) -> f64,
    k: usize,
) -> Vec<Vec<usize>> {
    if layers.is_empty() || layers.iter().any(|l| l.is_empty()) || k == 0 {
        return Vec::new();
    }
    // table[layer][candidate] = up to k entries, cheapest first.
    let mut table: Vec<Vec<Vec<Entry>>> = vec![
        layers[0]
            .iter()
            .map(|_| {
                vec![Entry {
                    cost: 0.0,
                    from: None,
                }]
            })
            .collect(),
    ];
    for l in 1..layers.len() {
        let previous = &table[l - 1];
        let row = layers[l]
            .iter()
            .map(|b| {
                let mut entries: Vec<Entry> = Vec::new();
                for (c, a) in layers[l - 1].iter().enumerate() {
                    let step = cost(a, b);
                    for (rank, e) in previous[c].iter().enumerate() {
                        entries.push(Entry {
                            cost: e.cost + step,
                            from: Some((c, rank)),
                        });
                    }
                }
                // A stable sort keeps ties in candidate order.
                entries.sort_by(|x, y| x.cost.total_cmp(&y.cost));
                entries.truncate(k);
                entries
            })
            .collect();
        table.push(row);
    }
    let last = table.len() - 1;
    let mut ends: Vec<(f64, usize, usize)> = (table[last].iter().enumerate())
        .flat_map(|(c, es)| es.iter().enumerate().map(move |(r, e)| (e.cost, c, r)))
        .collect();
    ends.sort_by(|x, y| x.0.total_cmp(&y.0));
    ends.truncate(k);
    ends.into_iter()
        .map(|(_, c, r)| {
            let mut sequence = vec![0; layers.len()];
            let mut at = Some((c, r));
            for l in (0..layers.len()).rev() {
                let Some((c, r)) = at else { break };
                sequence[l] = c;
                at = table[l][c][r].from;
            }
            sequence
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over every sequence of a small random instance gives the same ranking.
    #[test]
    fn matches_brute_force() {
        let mut rng = crate::planning::Rng::new(7);
        let layers: Vec<Vec<Vec<f64>>> = [2, 3, 1, 3]
            .iter()
            .map(|&n| {
                (0..n)
                    .map(|_| (0..2).map(|_| rng.range(-2.0, 2.0)).collect())
                    .collect()
            })
            .collect();
        let weights = [1.0, 0.5];
        let cost = |s: &[usize]| -> f64 {
            (1..s.len())
                .map(|l| {
                    let (a, b) = (&layers[l - 1][s[l - 1]], &layers[l][s[l]]);
                    (0..2)
                        .map(|j| (b[j] - a[j]).abs() * weights[j])
                        .sum::<f64>()
                })
                .sum()
        };
        let mut all = Vec::new();
        for a in 0..2 {
            for b in 0..3 {
                for d in 0..3 {
                    all.push(vec![a, b, 0, d]);
                }
            }
        }
        all.sort_by(|x, y| cost(x).total_cmp(&cost(y)));
        let travel = |a: &[f64], b: &[f64]| -> f64 {
            (0..2).map(|j| (b[j] - a[j]).abs() * weights[j]).sum()
        };
        let best = best_sequences(&layers, &travel, 4);
        assert_eq!(best.len(), 4);
        for (got, want) in best.iter().zip(&all) {
            assert!(
                (cost(got) - cost(want)).abs() < 1e-12,
                "{got:?} vs {want:?}"
            );
        }
        assert!(best_sequences(&[vec![], vec![vec![0.0]]], &travel, 2).is_empty());
    }
}
