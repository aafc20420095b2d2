//! Configurations equivalent to a given one: a revolute joint turned by a whole turn (2π)
//! leaves every link where it was, so `q + 2πk` (per joint, within the limits) reaches the same
//! pose. On arms whose joints span more than a turn (the UR5e's ±2π) two draws of the same pose
//! can sit in different parts of the free space, and the nearest equivalent is what a motion
//! would take.

use crate::model::JointKind;
use crate::problem::Problem;

/// Most combinations enumerated; beyond it only the per-joint nearest is returned.
const MAX_COMBINATIONS: usize = 4096;

/// Up to `max` configurations equivalent to `q` within the joint limits (q itself among them),
/// nearest to `near` first (Euclidean), ties in enumeration order.
pub fn equivalents(problem: &Problem, q: &[f64], near: &[f64], max: usize) -> Vec<Vec<f64>> {
    let turn = std::f64::consts::TAU;
    let options: Vec<Vec<f64>> = (0..q.len())
        .map(|j| {
            let (lo, hi) = (problem.limits.q_min[j], problem.limits.q_max[j]);
            let revolute = !matches!(problem.chain.joints()[j].kind, JointKind::Prismatic);
            if !revolute || !q[j].is_finite() {
                return vec![q[j]];
            }
            let k_lo = ((lo - q[j]) / turn).ceil() as i64;
            let k_hi = ((hi - q[j]) / turn).floor() as i64;
            let mut v: Vec<f64> = (k_lo.max(-8)..=k_hi.min(8))
                .map(|k| q[j] + turn * k as f64)
                .filter(|x| *x >= lo && *x <= hi)
                .collect();
            if v.is_empty() {
                v.push(q[j]);
            }
            // Nearest to `near` first, so that the first combination is the nearest overall.
            v.sort_by(|a, b| (a - near[j]).abs().total_cmp(&(b - near[j]).abs()));
            v
        })
        .collect();
    let count = options
        .iter()
        .try_fold(1usize, |n, o| n.checked_mul(o.len()))
        .unwrap_or(usize::MAX);
    if count > MAX_COMBINATIONS {
        return vec![options.iter().map(|o| o[0]).collect()];
    }
    let mut all: Vec<Vec<f64>> = Vec::with_capacity(count);
    let mut index = vec![0usize; q.len()];
    loop {
        all.push(
            index
                .iter()
                .enumerate()
                .map(|(j, &i)| options[j][i])
                .collect(),
        );
        // Odometer over the options.
        let mut j = 0;
        while j < index.len() {
            index[j] += 1;
            if index[j] < options[j].len() {
                break;
            }
            index[j] = 0;
            j += 1;
        }
        if j == index.len() {
            break;
        }
    }
    let distance =
        |c: &Vec<f64>| -> f64 { c.iter().zip(near).map(|(a, b)| (a - b) * (a - b)).sum() };
    // A stable sort keeps the enumeration order among equal distances.
    all.sort_by(|a, b| distance(a).total_cmp(&distance(b)));
    all.truncate(max);
    all
}

/// The equivalent of `q` with each revolute joint turned by whole turns to the value nearest
/// the middle of its range (within the limits): the representation an IK seeded at the middle
/// would give, and one that keeps joints from winding the long way round.
pub fn centered(problem: &Problem, q: &[f64]) -> Vec<f64> {
    let middle: Vec<f64> = (0..q.len())
        .map(|j| 0.5 * (problem.limits.q_min[j] + problem.limits.q_max[j]))
        .collect();
    equivalents(problem, q, &middle, 1)
        .into_iter()
        .next()
        .unwrap_or_else(|| q.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_turns_within_the_limits_keep_the_pose_and_come_nearest_first() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/problems/ur5e_pick_place.toml");
        let (p, _) =
            crate::problem::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"));
        let q = vec![5.0, -1.0, 0.5, -4.0, 1.0, 0.0];
        let near = vec![-1.0, -1.0, 0.5, 2.0, 1.0, 0.0];
        let all = equivalents(&p, &q, &near, usize::MAX);
        // Six joints of range ±2π: two values each, q = 0 has three (−2π, 0, 2π).
        assert_eq!(all.len(), 2 * 2 * 2 * 2 * 2 * 3);
        let turn = std::f64::consts::TAU;
        assert_eq!(all[0], vec![5.0 - turn, -1.0, 0.5, -4.0 + turn, 1.0, 0.0]);
        let pose = crate::kinematics::fk(&p.chain, &q);
        for c in &all {
            for (j, v) in c.iter().enumerate() {
                assert!(*v >= p.limits.q_min[j] && *v <= p.limits.q_max[j]);
            }
            let other = crate::kinematics::fk(&p.chain, c);
            assert!((other.translation.vector - pose.translation.vector).norm() < 1e-12);
            assert!(other.rotation.angle_to(&pose.rotation) < 1e-9);
        }
        let d = |c: &Vec<f64>| {
            c.iter()
                .zip(&near)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
        };
        assert!(all.windows(2).all(|w| d(&w[0]) <= d(&w[1])));
        assert_eq!(equivalents(&p, &q, &near, 3).len(), 3);
        // Centred: every joint within half a turn of 0, the middle of ±2π.
        assert_eq!(
            centered(&p, &q),
            vec![5.0 - turn, -1.0, 0.5, -4.0 + turn, 1.0, 0.0]
        );
    }

    #[test]
    fn joints_within_one_turn_have_no_equivalent() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/problems/fr3v2_pick_place.toml"
        );
        let (p, _) =
            crate::problem::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"));
        let q = vec![0.1, 0.2, 0.3, -1.0, 0.5, 1.5, 0.7];
        assert_eq!(equivalents(&p, &q, &q, 10), vec![q.clone()]);
    }
}
