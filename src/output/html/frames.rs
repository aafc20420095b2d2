//! What the page shows at every dense sample, computed here with the project's own kinematics
//! (the page interpolates between samples and never evaluates the robot itself).
//!
//! Per sample `i` of `trajectory.csv` (same times, same end-effector poses):
//!
//! | array | per sample | meaning |
//! |---|---|---|
//! | `time` | 1 f64 | s |
//! | `ee` | 3 f64 | end-effector position (m), exactly trajectory.csv's `ee_x, ee_y, ee_z` |
//! | `ee_rotation` | 4 f32 | its orientation, quaternion x, y, z, w |
//! | `capsules` | 6 f32 per capsule | world ends `from`, `to` of every problem capsule (m) |
//! | `links` | 7 f32 per mesh link | world pose of every link carrying a mesh: position, quaternion x, y, z, w |
//! | `qd_fraction` | 1 f32 per joint | q̇ / q̇_max |
//! | `tau_fraction` | 1 f32 per joint | τ / τ_max |
//! | `clearance` | 1 f32 per obstacle | least surface distance of any capsule to the obstacle (m; its margin not taken off) |
//! | `self_gap` | 1 f32 | least surface gap of the checked self-collision pairs (m), when there are any |
//! | `window_angle` | 1 f32 per window | angle(R_targetᵀ R_ee) in degrees while the window applies, NaN outside it |
//! | `speed` | 1 f32 | end-effector speed \|J_p q̇\| (m/s) |
//! | `tightest` | 1 f32 | the largest of \|q̇\|/q̇_max, \|τ\|/τ_max and window angle / max angle |
//!
//! A trajectory of more than [`MAX_FRAMES`] samples is thinned to every k-th sample and the last
//! (the page says so), so that a very fine `output.sample_period` cannot make a page too big to
//! open; below that every sample is kept.
//!
//! Clearances are the solver's closed-form segment–shape distances
//! ([`segment_shape_signed_distance`]), sampled: the verifier's dense search (the header's
//! margins) may find a slightly smaller minimum between samples.

use nalgebra::{Isometry3, Vector3};
use serde_json::{Map, Value};

use super::encode;
use crate::geometry::{segment_distance, segment_shape_signed_distance};
use crate::kinematics::{Frames, point_jacobian, so3};
use crate::problem::Problem;
use crate::verify::{DenseTrajectory, TIME_EPS};

/// The per-sample arrays, flattened sample after sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Samples {
    pub time: Vec<f64>,
    pub ee: Vec<f64>,
    pub ee_rotation: Vec<f64>,
    pub capsules: Vec<f64>,
    pub links: Vec<f64>,
    pub qd_fraction: Vec<f64>,
    pub tau_fraction: Vec<f64>,
    pub clearance: Vec<f64>,
    pub self_gap: Vec<f64>,
    pub window_angle: Vec<f64>,
    pub speed: Vec<f64>,
    pub tightest: Vec<f64>,
}

/// Most samples a page holds.
pub const MAX_FRAMES: usize = 20_000;

/// The samples of `n` the page holds: all of them up to [`MAX_FRAMES`], else every k-th for the
/// least k that fits (with the last sample added), in order.
pub fn frame_indices(n: usize) -> Vec<usize> {
    if n <= MAX_FRAMES {
        return (0..n).collect();
    }
    let stride = (n - 1).div_ceil(MAX_FRAMES - 1);
    let mut indices: Vec<usize> = (0..n).step_by(stride).collect();
    if indices.last() != Some(&(n - 1)) {
        indices.push(n - 1);
    }
    indices
}

/// `x / limit`, NaN for a limit that is not positive.
fn fraction(x: f64, limit: f64) -> f64 {
    if limit > 0.0 { x / limit } else { f64::NAN }
}

fn push_pose(out: &mut Vec<f64>, pose: &Isometry3<f64>) {
    let (p, q) = (pose.translation.vector, pose.rotation);
    out.extend_from_slice(&[p.x, p.y, p.z, q.i, q.j, q.k, q.w]);
}

/// Every array at every sample of `dense`; `mesh_links` are the chain links whose poses the
/// meshes need.
pub fn samples(problem: &Problem, dense: &DenseTrajectory, mesh_links: &[usize]) -> Samples {
    let chain = &problem.chain;
    // Every per-sample row of a rollout has the same length; a shorter one ends the page there.
    let n = [
        dense.q.len(),
        dense.qd.len(),
        dense.tau.len(),
        dense.ee.len(),
    ]
    .into_iter()
    .fold(dense.time.len(), usize::min);
    let at = |rows: &[f64], j: usize| rows.get(j).copied().unwrap_or(f64::NAN);
    let mut s = Samples::default();
    let node_time = |k: usize| dense.node_time.get(k).copied().unwrap_or(f64::NAN);
    let spans: Vec<(f64, f64)> = problem
        .orientation_windows
        .iter()
        .map(|w| (node_time(w.start), node_time(w.end)))
        .collect();
    for i in frame_indices(n) {
        let t = dense.time[i];
        let frames = Frames::new(chain, &dense.q[i]);
        let ee = &dense.ee[i];
        let p = ee.translation.vector;
        s.time.push(t);
        s.ee.extend_from_slice(&[p.x, p.y, p.z]);
        let r = ee.rotation;
        s.ee_rotation.extend_from_slice(&[r.i, r.j, r.k, r.w]);

        let ends: Vec<[Vector3<f64>; 2]> = problem
            .capsules
            .iter()
            .map(|c| [c.from.position(&frames), c.to.position(&frames)])
            .collect();
        s.capsules
            .extend(ends.iter().flatten().flat_map(|v| [v.x, v.y, v.z]));
        for &l in mesh_links {
            push_pose(&mut s.links, &frames.link_pose(chain, l));
        }

        let mut tightest = f64::NEG_INFINITY;
        let mut tighter = |x: f64| {
            if x.is_finite() {
                tightest = tightest.max(x.abs());
            }
        };
        for j in 0..problem.nq() {
            let qd = fraction(at(&dense.qd[i], j), at(&problem.limits.qd_max, j));
            let tau = fraction(at(&dense.tau[i], j), at(&problem.limits.tau_max, j));
            s.qd_fraction.push(qd);
            s.tau_fraction.push(tau);
            tighter(qd);
            tighter(tau);
        }
        let r_ee = r.to_rotation_matrix().into_inner();
        for (w, &(t0, t1)) in problem.orientation_windows.iter().zip(&spans) {
            let active = t >= t0 - TIME_EPS && t <= t1 + TIME_EPS;
            let angle = if active {
                so3::angle(&(w.target.to_rotation_matrix().into_inner().transpose() * r_ee))
            } else {
                f64::NAN
            };
            s.window_angle.push(angle.to_degrees());
            tighter(fraction(angle, w.max_angle));
        }
        s.tightest.push(tightest.max(0.0));

        distances(problem, &ends, &mut s);
        let qd = &dense.qd[i];
        s.speed.push(if qd.len() == chain.dof() {
            let qd = nalgebra::DVector::from_column_slice(qd);
            (point_jacobian(&frames, chain.dof(), &p) * qd).norm()
        } else {
            f64::NAN
        });
    }
    s
}

/// The clearance of every obstacle and the self-collision gap at one sample whose capsule
/// segments are `ends`.
fn distances(problem: &Problem, ends: &[[Vector3<f64>; 2]], s: &mut Samples) {
    for o in &problem.obstacles {
        let least = problem
            .capsules
            .iter()
            .zip(ends)
            .fold(f64::INFINITY, |m, (c, [a, b])| {
                m.min(segment_shape_signed_distance(a, b, &o.shape) - c.radius)
            });
        s.clearance.push(least);
    }
    if !problem.self_collision.is_empty() {
        let gap = problem
            .self_collision
            .iter()
            .fold(f64::INFINITY, |m, &[a, b]| {
                let (ca, cb) = (&problem.capsules[a], &problem.capsules[b]);
                let [a0, a1] = &ends[a];
                let [b0, b1] = &ends[b];
                m.min(segment_distance(a0, a1, b0, b1) - ca.radius - cb.radius)
            });
        s.self_gap.push(gap);
    }
}

impl Samples {
    /// The JSON object of the page: one typed array per table row, plus `count`.
    pub fn to_json(&self) -> Value {
        let mut m = Map::new();
        m.insert("count".into(), Value::from(self.time.len()));
        m.insert("time".into(), encode::f64s(&self.time));
        m.insert("ee".into(), encode::f64s(&self.ee));
        let f32_arrays = [
            ("ee_rotation", &self.ee_rotation),
            ("capsules", &self.capsules),
            ("links", &self.links),
            ("qd_fraction", &self.qd_fraction),
            ("tau_fraction", &self.tau_fraction),
            ("clearance", &self.clearance),
            ("self_gap", &self.self_gap),
            ("window_angle", &self.window_angle),
            ("speed", &self.speed),
            ("tightest", &self.tightest),
        ];
        for (name, values) in f32_arrays {
            m.insert(name.into(), encode::f32s(values));
        }
        Value::Object(m)
    }

    /// The world ends of capsule `c` at sample `i`.
    pub fn capsule(&self, i: usize, c: usize, capsules: usize) -> [Vector3<f64>; 2] {
        let at = |k: usize| {
            let o = (i * capsules + c) * 6 + 3 * k;
            Vector3::new(self.capsules[o], self.capsules[o + 1], self.capsules[o + 2])
        };
        [at(0), at(1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::fk;
    use crate::verify::{rollout, test_problem};

    #[test]
    fn samples_follow_the_rollout() {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let s = samples(&problem, &dense, &[2]);
        let n = dense.time.len();
        let (nq, nc) = (problem.nq(), problem.capsules.len());
        assert_eq!(s.time, dense.time);
        assert_eq!(
            (s.ee.len(), s.capsules.len(), s.links.len()),
            (3 * n, 6 * nc * n, 7 * n)
        );
        assert_eq!((s.qd_fraction.len(), s.clearance.len()), (nq * n, n));
        assert!(s.self_gap.is_empty());
        let i = n / 2;
        let q = &dense.q[i];
        // The EE, independently by the PoE product, and its speed by a central difference.
        let ee = fk(&problem.chain, q).translation.vector;
        assert!((Vector3::from_column_slice(&s.ee[3 * i..3 * i + 3]) - ee).norm() < 1e-12);
        let h = 1e-6;
        let moved = |sign: f64| {
            let q: Vec<f64> = q
                .iter()
                .zip(&dense.qd[i])
                .map(|(q, v)| q + sign * h * v)
                .collect();
            fk(&problem.chain, &q).translation.vector
        };
        let speed = ((moved(1.0) - moved(-1.0)) / (2.0 * h)).norm();
        assert!(
            (s.speed[i] - speed).abs() < 1e-6 * speed.max(1.0),
            "{} vs {speed}",
            s.speed[i]
        );
        // Fractions of the limits.
        assert_eq!(
            s.qd_fraction[nq * i + 1],
            dense.qd[i][1] / problem.limits.qd_max[1]
        );
        assert_eq!(
            s.tau_fraction[nq * i],
            dense.tau[i][0] / problem.limits.tau_max[0]
        );
        // The capsule 'fore' ends at the EE; the far ball's clearance is the nearest surface.
        let [_, to] = s.capsule(i, 1, nc);
        assert!((to - ee).norm() < 1e-12);
        let ball = Vector3::new(-1.0, -1.0, 0.3);
        let least = (0..nc)
            .map(|c| {
                let [a, b] = s.capsule(i, c, nc);
                crate::verify::point_segment_distance(&ball, &a, &b)
                    - 0.1
                    - problem.capsules[c].radius
            })
            .fold(f64::INFINITY, f64::min);
        assert!((s.clearance[i] - least).abs() < 1e-9);
        // The window applies throughout: the angle is the EE's turn about z, q1 + q2.
        let turn = (q[0] + q[1]).abs().to_degrees();
        assert!((s.window_angle[i] - turn).abs() < 1e-9);
        let tight = (0..nq)
            .flat_map(|j| {
                [
                    s.qd_fraction[nq * i + j].abs(),
                    s.tau_fraction[nq * i + j].abs(),
                ]
            })
            .chain([turn.to_radians() / 1.0])
            .fold(0.0, f64::max);
        assert!((s.tightest[i] - tight).abs() < 1e-12);
    }

    #[test]
    fn long_trajectories_are_thinned_to_at_most_max_frames_keeping_both_ends() {
        assert_eq!(frame_indices(3), [0, 1, 2]);
        assert_eq!(frame_indices(MAX_FRAMES).len(), MAX_FRAMES);
        for n in [MAX_FRAMES + 1, 45_001, 123_457] {
            let indices = frame_indices(n);
            assert!(indices.len() <= MAX_FRAMES, "{n}: {}", indices.len());
            assert!(indices.len() > MAX_FRAMES / 2, "{n}: {}", indices.len());
            assert_eq!((indices[0], *indices.last().unwrap()), (0, n - 1));
            assert!(indices.windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn windows_are_nan_outside_their_span_and_self_gaps_appear_with_pairs() {
        let (mut problem, nodes) = test_problem::passing_case();
        problem.orientation_windows[0].start = 4;
        problem.self_collision = vec![[0, 2]];
        let dense = rollout(&problem, &nodes);
        let s = samples(&problem, &dense, &[]);
        assert!(s.window_angle[0].is_nan());
        assert!(s.window_angle.last().is_some_and(|a| a.is_finite()));
        assert_eq!(s.self_gap.len(), dense.time.len());
        let [a0, a1] = s.capsule(0, 0, 3);
        let [b0, b1] = s.capsule(0, 2, 3);
        let gap = segment_distance(&a0, &a1, &b0, &b1) - 0.05 - 0.06;
        assert_eq!(s.self_gap[0], gap);
        assert!(s.links.is_empty());
    }
}
