//! How densely a straight joint-space segment must be checked: a bound on how far any capsule
//! point, and the end-effector's orientation, can move per unit of joint motion.
//!
//! # The bound
//!
//! Along q(s) = q_a + s Δq, s ∈ [0, 1], a point p of the chain moves at
//! `dp/ds = Σᵢ Δqᵢ ∂p/∂qᵢ`. For a revolute joint i, `∂p/∂qᵢ = ωᵢ × (p − aᵢ)` with ωᵢ its unit axis
//! and aᵢ its anchor (a point on the axis), so `|∂p/∂qᵢ| ≤ |p − aᵢ|`; for a prismatic joint
//! `|∂p/∂qᵢ| = 1`. The distance |p − aᵢ| depends on the joints between i and p, but is bounded by
//! the chain of home distances between consecutive anchors: the anchor of joint j + 1 is fixed
//! in the frame after joints 0…j, joint j's motion fixes its own anchor (revolute) or shifts
//! everything by at most max|q_j| (prismatic), and rigid motions keep distances. For a point p
//! fixed after the first m joints (home position pʰ, anchors aʰ):
//!
//! ```text
//! H_{m−1} = |pʰ − aʰ_{m−1}|,   H_j = H_{j+1} + c_{j+1} + |aʰ_{j+1} − aʰ_j|,   c_j = 0 (revolute), max|q_j| (prismatic)
//! |dp/ds| ≤ Σ_{i<m} |Δqᵢ| wᵢ(p),   wᵢ = H_i (revolute), 1 (prismatic)
//! ```
//!
//! A capsule's axis is the convex hull of its two keypoints, so each of its points moves at most
//! as fast as the faster end. The end-effector's angular speed is at most `Σ_{revolute} |Δqᵢ|`.
//! Checking at n + 1 evenly spaced s with `n ≥ max_p Σᵢ |Δqᵢ| wᵢ(p) / step` (and
//! `n ≥ Σ |Δqᵢ| / angle_step`) bounds every point's motion between neighbouring checks by
//! `step`, and so by `step / 2` from the nearest check; see [`super::checker`] for what that
//! guarantees between checks.

use crate::model::JointKind;
use crate::problem::{Keypoint, Problem};

/// Per-joint weights of the motion bound, one row per capsule keypoint (and the end-effector).
#[derive(Clone, Debug)]
pub struct MotionBound {
    /// `rows[k][i]` = wᵢ of keypoint k: the largest speed of that point per unit of joint i.
    rows: Vec<Vec<f64>>,
    /// 1 for revolute joints, 0 for prismatic: the end-effector's angular speed per unit.
    angular: Vec<f64>,
}

impl MotionBound {
    /// The bound for every capsule keypoint of `problem` and its end-effector.
    pub fn new(problem: &Problem) -> MotionBound {
        let chain = &problem.chain;
        let joints = chain.joints();
        let n = joints.len();
        let anchor = |i: usize| joints[i].anchor_home;
        // max|q_j| of each joint, for prismatic joints' shifts.
        let reach: Vec<f64> = (0..n)
            .map(|j| match joints[j].kind {
                JointKind::Prismatic => problem.limits.q_min[j]
                    .abs()
                    .max(problem.limits.q_max[j].abs()),
                _ => 0.0,
            })
            .collect();
        let mut points: Vec<Keypoint> = Vec::new();
        for c in &problem.capsules {
            points.push(c.from);
            points.push(c.to);
        }
        points.push(Keypoint::Ee);
        let rows = points
            .iter()
            .map(|k| {
                let (m, home) = match *k {
                    Keypoint::Base => (0, nalgebra::Vector3::zeros()),
                    Keypoint::Joint(i) => (i, anchor(i)),
                    Keypoint::Ee => (n, chain.home().translation.vector),
                    Keypoint::Link { n_joints, home, .. } => (n_joints, home),
                };
                let mut w = vec![0.0; n];
                let mut h = 0.0;
                for j in (0..m.min(n)).rev() {
                    h = if j + 1 == m {
                        (home - anchor(j)).norm()
                    } else {
                        h + reach[j + 1] + (anchor(j + 1) - anchor(j)).norm()
                    };
                    w[j] = match joints[j].kind {
                        JointKind::Prismatic => 1.0,
                        _ => h,
                    };
                }
                w
            })
            .collect();
        let angular = joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Prismatic => 0.0,
                _ => 1.0,
            })
            .collect();
        MotionBound { rows, angular }
    }

    /// The largest distance any capsule point or the end-effector can move along the straight
    /// joint path from `qa` to `qb` (m).
    pub fn point_motion(&self, qa: &[f64], qb: &[f64]) -> f64 {
        self.rows
            .iter()
            .map(|w| {
                w.iter()
                    .zip(qa.iter().zip(qb))
                    .map(|(wi, (a, b))| wi * (b - a).abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    /// The end-effector's weights: `w[i]` bounds its speed per unit of joint i's speed, in
    /// every configuration.
    pub fn ee_weights(&self) -> &[f64] {
        // `new` pushes the end-effector's row last.
        self.rows.last().map_or(&[], Vec::as_slice)
    }

    /// The largest rotation of the end-effector along the same path (rad).
    pub fn rotation(&self, qa: &[f64], qb: &[f64]) -> f64 {
        self.angular
            .iter()
            .zip(qa.iter().zip(qb))
            .map(|(w, (a, b))| w * (b - a).abs())
            .sum()
    }

    /// Intervals n such that checking at s = k/n, k = 0…n, moves no point by more than `step`
    /// and turns the end-effector by no more than `angle_step` between neighbouring checks;
    /// `None` when that would take more than [`MAX_INTERVALS`] (or the input is not finite).
    pub fn intervals(&self, qa: &[f64], qb: &[f64], step: f64, angle_step: f64) -> Option<usize> {
        let n = (self.point_motion(qa, qb) / step)
            .max(self.rotation(qa, qb) / angle_step)
            .ceil()
            .max(1.0);
        (n.is_finite() && n <= MAX_INTERVALS as f64).then_some(n as usize)
    }
}

/// Most checks of one straight segment (a swing of ~10⁴ m of point motion at 1 mm steps).
pub const MAX_INTERVALS: usize = 10_000_000;
