//! Forward kinematics: PoE poses of the end-effector and every link, and an independent tree walk
//! over the model's body transforms to check them against.

use nalgebra::{Isometry3, Point3, Quaternion, UnitQuaternion, Vector3, Vector6};

use super::chain::{Chain, joint_motion, path_from_root};
use super::se3;
use crate::model::{JointKind, RobotModel};

/// The PoE products of one configuration, from which poses and Jacobians are read.
///
/// `prefix[i] = Π_{j<i} exp(ξⱼ qⱼ)` (so `prefix[0] = I`, `prefix[n]` the whole product), and
/// `twists[i] = Ad_{prefix[i]} ξᵢ`, the i-th column of the space Jacobian.
#[derive(Clone, Debug)]
pub struct Frames {
    pub prefix: Vec<Isometry3<f64>>,
    pub twists: Vec<Vector6<f64>>,
    /// World position of each joint's anchor, `prefix[i] · anchor_homeᵢ` (it stays on the axis,
    /// so joint i itself does not move it).
    pub anchors: Vec<Vector3<f64>>,
    /// End-effector pose `prefix[n] · T_home`.
    pub ee: Isometry3<f64>,
}

impl Frames {
    /// Evaluates the chain at joint values `q` (radians / metres, one per chain joint).
    pub fn new(chain: &Chain, q: &[f64]) -> Frames {
        let mut frames = Frames::unevaluated(chain);
        frames.update(chain, q, chain.dof());
        frames
    }

    /// Storage for [`Self::update`] to fill: sized for `chain`, holding no configuration yet.
    pub fn unevaluated(chain: &Chain) -> Frames {
        let n = chain.dof();
        Frames {
            prefix: vec![Isometry3::identity(); n + 1],
            twists: vec![Vector6::zeros(); n],
            anchors: vec![Vector3::zeros(); n],
            ee: *chain.home(),
        }
    }

    /// Re-evaluates in place (no allocation), through the first `joints` joints only:
    /// `prefix[..=joints]`, `twists[..joints]`, `anchors[..=joints]`, and `ee` when that is the
    /// whole chain. The rest is left as it was, so callers that stop short must read nothing
    /// beyond.
    pub fn update(&mut self, chain: &Chain, q: &[f64], joints: usize) {
        self.update_poses(chain, q, joints);
        self.update_twists(chain, joints);
    }

    /// [`Self::update`] but for the twists, for a point whose Jacobian may not be needed.
    ///
    /// Each joint is applied by its own form rather than by the general twist exponential (this
    /// is the solver's inner loop): with a′ = prefix · a its anchor in the world, a turn by θ
    /// about ω gives `R ← R · (cos θ/2, sin θ/2 ω)` and `p ← a′ − R a`; a slide along v gives
    /// `p ← p + θ R v`.
    pub fn update_poses(&mut self, chain: &Chain, q: &[f64], joints: usize) {
        let n = chain.dof();
        debug_assert_eq!(q.len(), n, "one joint value per chain joint");
        debug_assert!(joints <= n);
        let mut product = Isometry3::identity();
        self.prefix[0] = product;
        let joint_data = chain.joints().iter().zip(chain.screw_axes()).zip(q);
        for (i, ((joint, xi), &theta)) in joint_data.take(joints).enumerate() {
            let anchor = (product * Point3::from(joint.anchor_home)).coords;
            let (v, w) = se3::split(xi);
            match joint.kind {
                JointKind::Prismatic => product.translation.vector += product.rotation * v * theta,
                _ => {
                    let (sin, cos) = (0.5 * theta).sin_cos();
                    let turn = UnitQuaternion::new_unchecked(Quaternion::from_parts(cos, w * sin));
                    product.rotation *= turn;
                    product.translation.vector = anchor - product.rotation * joint.anchor_home;
                }
            }
            self.anchors[i] = anchor;
            self.prefix[i + 1] = product;
        }
        if joints < n {
            self.anchors[joints] =
                (product * Point3::from(chain.joints()[joints].anchor_home)).coords;
        } else {
            self.ee = product * chain.home();
        }
    }

    /// The twists of the first `joints` joints from the poses and anchors of
    /// [`Self::update_poses`]: `(a′ × ω′, ω′)` with ω′ = R ω for a turn, `(R v, 0)` for a slide.
    pub fn update_twists(&mut self, chain: &Chain, joints: usize) {
        let joint_data = chain.joints().iter().zip(chain.screw_axes());
        for (i, (joint, xi)) in joint_data.take(joints).enumerate() {
            let (v, w) = se3::split(xi);
            let rotation = &self.prefix[i].rotation;
            self.twists[i] = match joint.kind {
                JointKind::Prismatic => se3::join(&(rotation * v), &Vector3::zeros()),
                _ => {
                    let axis = rotation * w;
                    se3::join(&self.anchors[i].cross(&axis), &axis)
                }
            };
        }
    }

    /// World pose of chain link `link` (index into [`Chain::links`]).
    pub fn link_pose(&self, chain: &Chain, link: usize) -> Isometry3<f64> {
        let l = &chain.links()[link];
        self.prefix[l.n_joints] * l.home
    }
}

/// End-effector pose at joint values `q`, by the product of exponentials.
pub fn fk(chain: &Chain, q: &[f64]) -> Isometry3<f64> {
    Frames::new(chain, q).ee
}

/// World poses of every chain link, found by walking the model's body transforms and joint
/// motions directly (no screw axes): the independent reference for [`fk`].
pub fn tree_fk(model: &RobotModel, chain: &Chain, q: &[f64]) -> Vec<Isometry3<f64>> {
    let last = chain.links().last().map_or(0, |l| l.body);
    let mut poses = Vec::with_capacity(chain.links().len());
    let mut world_from_body = Isometry3::identity();
    let mut qi = q.iter();
    for b in path_from_root(model, last) {
        let body = &model.bodies[b];
        world_from_body *= body.parent_from_body;
        for joint in &body.joints {
            let value = qi.next().copied().unwrap_or(0.0);
            world_from_body *= joint_motion(joint, value - joint.reference);
        }
        poses.push(world_from_body);
    }
    poses
}

/// End-effector pose by [`tree_fk`].
pub fn tree_fk_ee(model: &RobotModel, chain: &Chain, q: &[f64]) -> Isometry3<f64> {
    let last = tree_fk(model, chain, q)
        .pop()
        .unwrap_or_else(Isometry3::identity);
    last * chain.link_from_ee()
}

/// Worst element-wise difference between PoE and tree-walk poses of every chain link and the
/// end-effector over `samples` pseudo-random configurations (within limits, or ±π / ±0.5 m when
/// unlimited). Deterministic: the same chain gives the same number.
pub fn self_test(model: &RobotModel, chain: &Chain, samples: usize) -> f64 {
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut worst: f64 = 0.0;
    for _ in 0..samples {
        let q: Vec<f64> = chain
            .joints()
            .iter()
            .map(|j| {
                let [lo, hi] = j.limits.unwrap_or(match j.kind {
                    crate::model::JointKind::Prismatic => [-0.5, 0.5],
                    _ => [-std::f64::consts::PI, std::f64::consts::PI],
                });
                lo + (hi - lo) * unit_random(&mut state)
            })
            .collect();
        let frames = Frames::new(chain, &q);
        for (i, tree) in tree_fk(model, chain, &q).iter().enumerate() {
            let diff = frames.link_pose(chain, i).to_homogeneous() - tree.to_homogeneous();
            worst = worst.max(diff.abs().max());
        }
        let diff = frames.ee.to_homogeneous() - tree_fk_ee(model, chain, &q).to_homogeneous();
        worst = worst.max(diff.abs().max());
    }
    worst
}

/// SplitMix64 step mapped to [0, 1).
fn unit_random(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::test_chain;

    #[test]
    fn poe_matches_the_tree_walk_for_every_link() {
        let (model, q) = test_chain::skewed_arm();
        let chain = Chain::from_model(&model, None).expect("test chain");
        let frames = Frames::new(&chain, &q);
        let tree = tree_fk(&model, &chain, &q);
        assert_eq!(tree.len(), chain.links().len());
        for (i, reference) in tree.iter().enumerate() {
            let poe = frames.link_pose(&chain, i);
            let err = (poe.to_homogeneous() - reference.to_homogeneous())
                .abs()
                .max();
            assert!(err < 1e-14, "link {i}: {err}");
        }
        let err = (fk(&chain, &q).to_homogeneous()
            - tree_fk_ee(&model, &chain, &q).to_homogeneous())
        .abs()
        .max();
        assert!(err < 1e-14);
    }

    #[test]
    fn twists_and_anchors_are_the_moved_screw_axes_and_anchors() {
        let (model, q) = test_chain::skewed_arm();
        let chain = Chain::from_model(&model, None).expect("test chain");
        let frames = Frames::new(&chain, &q);
        let mut product = Isometry3::identity();
        for (i, (joint, xi)) in chain.joints().iter().zip(chain.screw_axes()).enumerate() {
            let twist = se3::adjoint(&frames.prefix[i], xi);
            assert!((frames.twists[i] - twist).norm() < 1e-14, "twist {i}");
            let anchor = frames.prefix[i] * Point3::from(joint.anchor_home);
            assert!(
                (frames.anchors[i] - anchor.coords).norm() < 1e-14,
                "anchor {i}"
            );
            product *= se3::exp(xi, q[i]);
            let err = (frames.prefix[i + 1].to_homogeneous() - product.to_homogeneous())
                .abs()
                .max();
            assert!(err < 1e-14, "prefix {}: {err}", i + 1);
        }
    }

    #[test]
    fn at_the_reference_values_the_model_is_in_its_modelled_pose() {
        let (model, _) = test_chain::skewed_arm();
        let chain = Chain::from_model(&model, None).expect("test chain");
        let refs: Vec<f64> = model
            .bodies
            .iter()
            .flat_map(|b| b.joints.iter().map(|j| j.reference))
            .collect();
        let mut expected = Isometry3::identity();
        for body in &model.bodies[1..] {
            expected *= body.parent_from_body;
        }
        let err = (fk(&chain, &refs).to_homogeneous() - expected.to_homogeneous())
            .abs()
            .max();
        assert!(err < 1e-14, "{err}");
    }
}
