//! Joint-space validity of a [`Problem`]'s configurations and straight segments: joint limits,
//! obstacle clearance and self-collision of its capsules, the end-effector floor, and the
//! orientation windows that apply.
//!
//! # What a passed segment guarantees
//!
//! A segment is checked at evenly spaced configurations dense enough ([`MotionBound`]) that no
//! capsule point moves more than `step` and the end-effector turns no more than `angle_step`
//! between neighbouring checks, so at most `step / 2` and `angle_step / 2` from the nearest
//! check. Distances from a capsule's axis to a fixed shape, and the end-effector height, change
//! at most as much as the points move; a gap between two moving capsules at most twice as much.
//! Every check must clear its bound by `clearance` (m) or `angle_clearance` (rad), so the whole
//! continuous segment keeps
//!
//! - obstacle clearance and floor height ≥ margin + clearance − step/2,
//! - self-collision gaps ≥ margin + clearance − step,
//! - orientation angles ≤ max_angle − angle_clearance + angle_step/2.
//!
//! With the defaults (step 2 mm, clearance 3 mm, angle step 0.01 rad, angle clearance 0.01 rad)
//! that is 2 mm, 1 mm and 0.005 rad of positive margin everywhere, not only at the checks.
//! Joint limits need no density: the box of limits is convex, so a segment between two
//! configurations inside it stays inside.

use nalgebra::{UnitQuaternion, Vector3};

use super::density::MotionBound;
use crate::kinematics::Frames;
// Shape distances: the one place this module names the geometry module.
use crate::geometry::{segment_distance, segment_shape_signed_distance};
use crate::problem::Problem;

/// Density and margins of the checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckSettings {
    /// Largest motion of any capsule point between neighbouring checks (m). Default 2 mm.
    pub step: f64,
    /// Largest end-effector rotation between neighbouring checks (rad). Default 0.01.
    pub angle_step: f64,
    /// Required excess over every distance bound at a check (m). Default 3 mm (1.5 step).
    pub clearance: f64,
    /// Required slack below every orientation window's angle at a check (rad). Default 0.01.
    pub angle_clearance: f64,
}

impl Default for CheckSettings {
    fn default() -> Self {
        CheckSettings {
            step: 2e-3,
            angle_step: 0.01,
            clearance: 3e-3,
            angle_clearance: 0.01,
        }
    }
}

impl CheckSettings {
    /// The margins the continuous segment keeps: (obstacles and floor, self-collision, angle).
    pub fn guaranteed(&self) -> (f64, f64, f64) {
        (
            self.clearance - 0.5 * self.step,
            self.clearance - self.step,
            self.angle_clearance - 0.5 * self.angle_step,
        )
    }
}

/// Every constraint's slack at one configuration (positive = satisfied; +∞ when absent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearance {
    /// Least over joints of the distance inside [q_min, q_max] (rad or m).
    pub limits: f64,
    /// Least over obstacles and capsules of signed distance − capsule radius − obstacle margin (m).
    pub obstacle: f64,
    /// Index of the obstacle that sets `obstacle`.
    pub nearest_obstacle: Option<usize>,
    /// Least over the self-collision pairs of gap − margin (m).
    pub self_gap: f64,
    /// End-effector height above the floor (m).
    pub floor: f64,
    /// Least over the active windows of max_angle − angle (rad).
    pub window: f64,
}

impl Clearance {
    fn free() -> Clearance {
        Clearance {
            limits: f64::INFINITY,
            obstacle: f64::INFINITY,
            nearest_obstacle: None,
            self_gap: f64::INFINITY,
            floor: f64::INFINITY,
            window: f64::INFINITY,
        }
    }

    /// Whether every slack meets the required clearance (NaN never does).
    pub fn valid(&self, s: &CheckSettings) -> bool {
        self.limits >= 0.0
            && self.obstacle >= s.clearance
            && self.self_gap >= s.clearance
            && self.floor >= s.clearance
            && self.window >= s.angle_clearance
    }

    /// The constraints whose slack misses its bound, as `kind slack` phrases.
    pub fn shortfalls(&self, s: &CheckSettings) -> Vec<String> {
        let mut out = Vec::new();
        let mut add = |name: &str, slack: f64, bound: f64, unit: &str| {
            if short(slack, bound) {
                out.push(format!("{name} {slack:.4} {unit}"));
            }
        };
        add("joint limits", self.limits, 0.0, "rad");
        add("obstacle clearance", self.obstacle, s.clearance, "m");
        add("self-collision gap", self.self_gap, s.clearance, "m");
        add("floor height", self.floor, s.clearance, "m");
        add(
            "orientation-window slack",
            self.window,
            s.angle_clearance,
            "rad",
        );
        out
    }

    /// The lesser slack of each kind of two clearances.
    pub fn min(&self, other: &Clearance) -> Clearance {
        let nearest = if other.obstacle < self.obstacle {
            other.nearest_obstacle
        } else {
            self.nearest_obstacle
        };
        Clearance {
            limits: self.limits.min(other.limits),
            obstacle: self.obstacle.min(other.obstacle),
            nearest_obstacle: nearest,
            self_gap: self.self_gap.min(other.self_gap),
            floor: self.floor.min(other.floor),
            window: self.window.min(other.window),
        }
    }
}

/// A collision and constraint checker for one problem (and the windows of one stretch of it).
/// Holds scratch space, so checks take `&mut self`; one checker per thread.
#[derive(Clone, Debug)]
pub struct Checker<'a> {
    problem: &'a Problem,
    /// Indices of the orientation windows enforced.
    windows: Vec<usize>,
    settings: CheckSettings,
    bound: MotionBound,
    frames: Frames,
    /// World capsule segments at the last configuration.
    segments: Vec<[Vector3<f64>; 2]>,
    /// Configurations checked so far.
    checks: u64,
}

impl<'a> Checker<'a> {
    /// A checker of every constraint of `problem` but the orientation windows.
    pub fn new(problem: &'a Problem, settings: CheckSettings) -> Checker<'a> {
        Checker {
            problem,
            windows: Vec::new(),
            settings,
            bound: MotionBound::new(problem),
            frames: Frames::unevaluated(&problem.chain),
            segments: vec![[Vector3::zeros(); 2]; problem.capsules.len()],
            checks: 0,
        }
    }

    /// A checker of the constraints between waypoint `segment` and waypoint `segment + 1`:
    /// everything, with the orientation windows whose node range covers that segment.
    pub fn for_segment(problem: &'a Problem, segment: usize, settings: CheckSettings) -> Self {
        let mut checker = Checker::new(problem, settings);
        if let (Some(a), Some(b)) = (
            problem.waypoints.get(segment),
            problem.waypoints.get(segment + 1),
        ) {
            checker.windows = (problem.orientation_windows.iter().enumerate())
                .filter(|(_, w)| w.start <= a.node && b.node <= w.end)
                .map(|(k, _)| k)
                .collect();
        }
        checker
    }

    /// A checker of every constraint of `problem` with the orientation windows of the given
    /// indices.
    pub fn with_windows(
        problem: &'a Problem,
        windows: Vec<usize>,
        settings: CheckSettings,
    ) -> Self {
        let mut checker = Checker::new(problem, settings);
        checker.windows = windows
            .into_iter()
            .filter(|&k| k < problem.orientation_windows.len())
            .collect();
        checker
    }

    pub fn problem(&self) -> &'a Problem {
        self.problem
    }

    pub fn settings(&self) -> &CheckSettings {
        &self.settings
    }

    /// Indices of the orientation windows this checker enforces.
    pub fn windows(&self) -> &[usize] {
        &self.windows
    }

    /// Configurations checked so far.
    pub fn checks(&self) -> u64 {
        self.checks
    }

    /// Every slack at `q`.
    pub fn clearance(&mut self, q: &[f64]) -> Clearance {
        self.evaluate(q, false)
    }

    /// Whether `q` meets every constraint with the required clearance.
    pub fn valid(&mut self, q: &[f64]) -> bool {
        let s = self.settings;
        self.evaluate(q, true).valid(&s)
    }

    /// The check configurations of the straight segment from `qa` to `qb` (both ends included),
    /// or `None` when the segment is too long to check at the required density.
    pub fn samples(&self, qa: &[f64], qb: &[f64]) -> Option<usize> {
        self.bound
            .intervals(qa, qb, self.settings.step, self.settings.angle_step)
    }

    /// Whether the whole straight segment from `qa` to `qb` is valid (see the module docs for
    /// what that guarantees between the checks). The far end is checked first, then the
    /// interior coarse to fine, so that blocked segments fail early.
    pub fn segment_valid(&mut self, qa: &[f64], qb: &[f64]) -> bool {
        let Some(n) = self.samples(qa, qb) else {
            return false;
        };
        let mut q = vec![0.0; qa.len()];
        let mut at = |checker: &mut Self, k: usize| {
            let s = k as f64 / n as f64;
            for (j, v) in q.iter_mut().enumerate() {
                *v = qa[j] + s * (qb[j] - qa[j]);
            }
            checker.valid(&q)
        };
        if !at(self, n) || !at(self, 0) {
            return false;
        }
        // Van der Corput order over the interior: halves, quarters, eighths…
        let mut stride = n.next_power_of_two();
        while stride > 1 {
            let half = stride / 2;
            let mut k = half;
            while k < n {
                if k % stride != 0 && !at(self, k) {
                    return false;
                }
                k += stride;
            }
            stride = half;
        }
        true
    }

    /// The least slack of each kind along the straight segment at its check configurations
    /// (not stopping at a violation), for reports.
    pub fn segment_clearance(&mut self, qa: &[f64], qb: &[f64]) -> Option<Clearance> {
        let n = self.samples(qa, qb)?;
        let mut least = Clearance::free();
        let mut q = vec![0.0; qa.len()];
        for k in 0..=n {
            let s = k as f64 / n as f64;
            for (j, v) in q.iter_mut().enumerate() {
                *v = qa[j] + s * (qb[j] - qa[j]);
            }
            least = least.min(&self.clearance(&q));
        }
        Some(least)
    }

    /// The largest angle (rad) from each enforced window's target along the straight segment,
    /// at its check configurations, in the order of [`Self::windows`].
    pub fn segment_window_angles(&mut self, qa: &[f64], qb: &[f64]) -> Option<Vec<f64>> {
        let n = self.samples(qa, qb)?;
        let mut worst = vec![0.0f64; self.windows.len()];
        let mut q = vec![0.0; qa.len()];
        for k in 0..=n {
            let s = k as f64 / n as f64;
            for (j, v) in q.iter_mut().enumerate() {
                *v = qa[j] + s * (qb[j] - qa[j]);
            }
            self.frames
                .update_poses(&self.problem.chain, &q, self.problem.nq());
            for (w, &k) in worst.iter_mut().zip(&self.windows) {
                *w = w.max(window_angle(
                    &self.problem.orientation_windows[k].target,
                    &self.frames.ee.rotation,
                ));
            }
        }
        Some(worst)
    }

    fn evaluate(&mut self, q: &[f64], early_exit: bool) -> Clearance {
        self.checks += 1;
        let p = self.problem;
        let s = self.settings;
        let mut c = Clearance::free();
        for (j, &v) in q.iter().enumerate() {
            c.limits = c
                .limits
                .min(v - p.limits.q_min[j])
                .min(p.limits.q_max[j] - v);
        }
        if q.len() != p.nq() || c.limits.is_nan() {
            c.limits = f64::NAN;
        }
        if early_exit && short(c.limits, 0.0) {
            return c;
        }
        self.frames.update_poses(&p.chain, q, p.nq());
        let frames = &self.frames;
        if let Some(z) = p.floor {
            c.floor = frames.ee.translation.vector.z - z;
            if early_exit && short(c.floor, s.clearance) {
                return c;
            }
        }
        for &k in &self.windows {
            let w = &p.orientation_windows[k];
            c.window = c
                .window
                .min(w.max_angle - window_angle(&w.target, &frames.ee.rotation));
        }
        if early_exit && short(c.window, s.angle_clearance) {
            return c;
        }
        for (seg, cap) in self.segments.iter_mut().zip(&p.capsules) {
            *seg = [cap.from.position(frames), cap.to.position(frames)];
        }
        for (o, obstacle) in p.obstacles.iter().enumerate() {
            for (seg, cap) in self.segments.iter().zip(&p.capsules) {
                let d = segment_shape_signed_distance(&seg[0], &seg[1], &obstacle.shape)
                    - cap.radius
                    - obstacle.margin;
                if d < c.obstacle || d.is_nan() {
                    c.obstacle = d;
                    c.nearest_obstacle = Some(o);
                }
            }
            if early_exit && short(c.obstacle, s.clearance) {
                return c;
            }
        }
        for &[a, b] in &p.self_collision {
            let (sa, sb) = (&self.segments[a], &self.segments[b]);
            let gap = segment_distance(&sa[0], &sa[1], &sb[0], &sb[1])
                - p.capsules[a].radius
                - p.capsules[b].radius
                - p.self_collision_margin;
            c.self_gap = if gap.is_nan() {
                f64::NAN
            } else {
                c.self_gap.min(gap)
            };
            if early_exit && short(c.self_gap, s.clearance) {
                return c;
            }
        }
        c
    }
}

/// Whether a slack misses its bound (NaN always does).
fn short(slack: f64, bound: f64) -> bool {
    slack.is_nan() || slack < bound
}

/// angle(R_targetᵀ R) of two unit quaternions (rad, in [0, π]).
pub fn window_angle(target: &UnitQuaternion<f64>, rotation: &UnitQuaternion<f64>) -> f64 {
    target.angle_to(rotation)
}
