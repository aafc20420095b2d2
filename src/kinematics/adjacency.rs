//! Which capsule pairs self-collision keeps apart: not those on adjacent links, which touch by
//! design (a joint sits between them), nor pairs a problem excludes, nor pairs already touching
//! where the trajectory starts, which are reported instead of enforced.
//!
//! Links are adjacent when they are the same, parent and child, or joined without a joint:
//! welded links move as one rigid group, so a link is adjacent to everything welded to its
//! parent and its child.

use super::chain::Chain;
use super::link_capsules::LinkCapsuleGeom;

/// Index of the rigid group of chain link `link` (links with no joint between them), root
/// first: the rank of its joint count among the chain's distinct joint counts.
fn rigid_group(chain: &Chain, link: usize) -> usize {
    let n = chain.links()[link].n_joints;
    let mut counts: Vec<usize> = chain.links().iter().map(|l| l.n_joints).collect();
    counts.dedup();
    counts.iter().position(|&c| c == n).unwrap_or(0)
}

/// Whether two chain links are adjacent (see the module docs).
pub fn links_adjacent(chain: &Chain, i: usize, j: usize) -> bool {
    rigid_group(chain, i).abs_diff(rigid_group(chain, j)) <= 1
}

/// Why a capsule pair is not kept apart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Skip {
    /// The capsules are adjacent (adjacent links, or a shared keypoint).
    Adjacent,
    /// The problem excludes the pair.
    Excluded,
    /// The pair already touches where the trajectory starts, with this gap (m, ≤ 0).
    Touching(f64),
}

/// The capsule pairs kept apart, and the skipped ones with their reason.
pub type SelectedPairs = (Vec<[usize; 2]>, Vec<([usize; 2], Skip)>);

/// Pairs `[a, b]`, a < b, of `n` capsules that self-collision keeps apart, in order, and the
/// others with the first reason that applies: [`Skip::Adjacent`] when `adjacent(a, b)`,
/// [`Skip::Excluded`] when `[a, b]` is in `excluded`, [`Skip::Touching`] when `touching(a, b)`
/// gives the gap of a pair that already touches (`None`: clear, or not asked).
pub fn self_collision_pairs(
    n: usize,
    adjacent: impl Fn(usize, usize) -> bool,
    excluded: &[[usize; 2]],
    touching: impl Fn(usize, usize) -> Option<f64>,
) -> SelectedPairs {
    let (mut pairs, mut skipped) = (Vec::new(), Vec::new());
    for a in 0..n {
        for b in a + 1..n {
            let skip = if adjacent(a, b) {
                Some(Skip::Adjacent)
            } else if excluded.contains(&[a, b]) {
                Some(Skip::Excluded)
            } else {
                touching(a, b).map(Skip::Touching)
            };
            match skip {
                Some(why) => skipped.push(([a, b], why)),
                None => pairs.push([a, b]),
            }
        }
    }
    (pairs, skipped)
}

/// The pairs of a model's link capsules on non-adjacent links ([`self_collision_pairs`] with
/// nothing excluded and nothing touching): those `trajopt check` reports gaps for.
pub fn non_adjacent_pairs(chain: &Chain, capsules: &[LinkCapsuleGeom]) -> Vec<[usize; 2]> {
    let adjacent = |a: usize, b: usize| links_adjacent(chain, capsules[a].link, capsules[b].link);
    self_collision_pairs(capsules.len(), adjacent, &[], |_, _| None).0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Frames;
    use crate::kinematics::link_capsules::{capsule_gap, link_capsules, tests::test_model};

    #[test]
    fn the_first_reason_wins_and_pairs_come_in_order() {
        // 0–1 adjacent and excluded and touching: adjacent; 0–2 excluded and touching:
        // excluded; 1–3 touching; the rest kept.
        let adjacent = |a: usize, b: usize| (a, b) == (0, 1);
        let touching = |a: usize, b: usize| match (a, b) {
            (0, 1) | (0, 2) => Some(-0.01),
            (1, 3) => Some(0.0),
            _ => None,
        };
        let (pairs, skipped) = self_collision_pairs(4, adjacent, &[[0, 2], [0, 1]], touching);
        assert_eq!(pairs, [[0, 3], [1, 2], [2, 3]]);
        assert_eq!(
            skipped,
            [
                ([0, 1], Skip::Adjacent),
                ([0, 2], Skip::Excluded),
                ([1, 3], Skip::Touching(0.0))
            ]
        );
        assert!(
            self_collision_pairs(1, adjacent, &[], touching)
                .0
                .is_empty()
        );
    }

    #[test]
    fn pairs_skip_adjacent_and_welded_links() {
        let (model, chain) = test_model("mesh_arm.xml");
        let caps = link_capsules(&model, &chain).unwrap();
        let pairs = non_adjacent_pairs(&chain, &caps);
        let names: Vec<(&str, &str)> = pairs
            .iter()
            .map(|&[i, j]| (caps[i].name.as_str(), caps[j].name.as_str()))
            .collect();
        // base–link2 and base/link1–link3 only: link1 is adjacent to base and link2, etc.
        assert!(names.contains(&("base_cube", "link2_obj")));
        assert!(names.contains(&("link1_cyl", "hand_box")));
        assert!(
            !names.iter().any(|(a, b)| a.starts_with("link2")
                && (b.starts_with("link3") || b.starts_with("hand")))
        );
        assert!(!names.contains(&("base_cube", "link1_cyl")));
        assert_eq!(names.len(), 2 + 4 + 4);
        // At the folded keyframe the tool comes back towards the base: gaps shrink.
        let straight = Frames::new(&chain, &[0.0; 3]);
        let folded = Frames::new(&chain, &[0.0, 1.5, 2.5]);
        let [i, j] = pairs[names
            .iter()
            .position(|n| *n == ("base_cube", "hand_box"))
            .unwrap()];
        assert!(
            capsule_gap(&chain, &folded, &caps[i], &caps[j])
                < capsule_gap(&chain, &straight, &caps[i], &caps[j])
        );
    }
}
