//! Feasibility certificates: a timed joint motion through the waypoint configurations that
//! meets every constraint of the task's problem, in continuous time.
//!
//! For each segment, [`crate::planning::connect`] finds a joint path between its two waypoint
//! configurations under that segment's constraints (the straight segment when it is valid, else
//! RRT-Connect and shortcutting), checked at a density that bounds what happens between the
//! checks (see [`crate::planning::Checker`]). Each straight piece is then timed rest to rest by
//! a cubic at the limits ([`crate::planning::timing`]). The motion is certified when every
//! segment has a path, each waypoint configuration puts the end-effector within its tolerance,
//! and the times fit the problem's bounds: each segment spans `n` node intervals of
//! [lo, hi] seconds each, so it may last between n·lo and n·hi; a segment shorter than n·lo is
//! slowed down to it (slowing keeps every limit), none may need more than n·hi, and the total
//! must be within `time.max`.
//!
//! What it proves: the problem as written has a feasible continuous-time motion. It does not
//! prove that the solver's discretisation (N nodes, first-order-hold torques) contains one: a
//! detour may need more nodes than the grid has.

use serde_json::{Value, json};

use crate::planning::{self, CheckSettings, Checker, Clearance, Method, PlannerSettings, rng};
use crate::problem::Problem;

/// One segment's path and timing.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentCertificate {
    /// `None` when no path was found.
    pub method: Option<Method>,
    /// Path knots, first and last the segment's waypoint configurations.
    pub knots: Vec<Vec<f64>>,
    /// Rest-to-rest duration at the limits (s).
    pub duration: f64,
    pub rrt_samples: usize,
    pub checks: u64,
    /// Why no path was found.
    pub error: Option<String>,
}

/// A task's certificate, or what stood in its way.
#[derive(Clone, Debug, PartialEq)]
pub struct Certificate {
    pub segments: Vec<SegmentCertificate>,
    /// The waypoint configurations the motion passes through: the drawn ones, or equivalent
    /// ones (whole turns of a joint).
    pub configs: Vec<Vec<f64>>,
    /// Every constraint holds and the times fit: the task is feasible.
    pub certified: bool,
    /// Why not, when not.
    pub reason: Option<String>,
    /// Least slack of each kind over the check configurations of the whole path.
    pub clearance: Option<Clearance>,
    /// Largest angle from its target per orientation window (rad), problem order.
    pub window_angles: Vec<f64>,
    /// |FK(q_i) − waypoint i| (m).
    pub waypoint_errors: Vec<f64>,
    /// Σ segment durations (s).
    pub duration: f64,
    /// The same with each segment slowed to at least its lower bound (s).
    pub duration_in_bounds: f64,
    pub settings: CheckSettings,
}

impl Certificate {
    /// "straight" when every segment is a straight joint path, "rrt" when one needed the
    /// planner, `None` when uncertified.
    pub fn method(&self) -> Option<Method> {
        if !self.certified {
            return None;
        }
        if self
            .segments
            .iter()
            .all(|s| s.method == Some(Method::Straight))
        {
            Some(Method::Straight)
        } else {
            Some(Method::Rrt)
        }
    }
}

/// The rest-to-rest duration of the straight joint path through `configs` (s): the reference
/// duration of a task without a certificate.
pub fn straight_duration(problem: &Problem, configs: &[Vec<f64>]) -> f64 {
    planning::timing::path_duration(problem, configs)
}

/// Equivalent configurations (whole turns of a joint) tried per waypoint, nearest first.
pub const MAX_TURN_TRIES: usize = 4;
/// Failed segment plans before a task is given up as uncertified.
pub const MAX_FAILED_PLANS: usize = 12;

/// The equivalents of `q` to try after `from`: the centred one ([`planning::centered`]), then
/// the nearest to `from`; [`MAX_TURN_TRIES`] in all.
fn candidates(problem: &Problem, q: &[f64], from: &[f64]) -> Vec<Vec<f64>> {
    let mut out = vec![planning::centered(problem, q)];
    for c in planning::equivalents(problem, q, from, MAX_TURN_TRIES) {
        if out.len() < MAX_TURN_TRIES && !out.contains(&c) {
            out.push(c);
        }
    }
    out
}

/// A path found for one segment.
struct Found {
    to: Vec<f64>,
    plan: planning::Plan,
}

/// The depth-first search for a motion through one equivalent of every waypoint
/// configuration; keeps the deepest failure for the report.
struct Search<'a> {
    problem: &'a Problem,
    configs: &'a [Vec<f64>],
    seed: u64,
    settings: PlannerSettings,
    failures: usize,
    /// (segment, from, to, error) of the failure that got furthest.
    deepest: Option<(usize, Vec<f64>, Vec<f64>, planning::PlanError)>,
    /// The partial motion of that failure, and the first configuration it starts from.
    deepest_partial: Vec<Found>,
    deepest_first: Vec<f64>,
    /// The first configuration of the search under way.
    first: Vec<f64>,
}

impl Search<'_> {
    /// Extends `path` (segments 0…i−1 found, ending at `from`) through segment i onwards.
    fn from(&mut self, i: usize, from: &[f64], path: &mut Vec<Found>) -> bool {
        if i + 1 >= self.configs.len() {
            return true;
        }
        let s = PlannerSettings {
            seed: rng::derive_seed(self.seed, i as u64),
            ..self.settings
        };
        for to in candidates(self.problem, &self.configs[i + 1], from) {
            if self.failures >= MAX_FAILED_PLANS {
                return false;
            }
            match planning::connect(self.problem, i, from, &to, &s) {
                Ok(plan) => {
                    path.push(Found {
                        to: to.clone(),
                        plan,
                    });
                    if self.from(i + 1, &to, path) {
                        return true;
                    }
                    path.pop();
                }
                Err(e) => {
                    self.failures += 1;
                    if self.deepest.as_ref().is_none_or(|d| i > d.0) {
                        self.deepest_partial = path
                            .iter()
                            .map(|f| Found {
                                to: f.to.clone(),
                                plan: f.plan.clone(),
                            })
                            .collect();
                        self.deepest = Some((i, from.to_vec(), to, e));
                        self.deepest_first = self.first.clone();
                    }
                }
            }
        }
        false
    }
}

/// Plans and times every segment of `problem` through the waypoint configurations `configs`
/// — each may be replaced by an equivalent one (a joint turned by whole turns: the centred one,
/// then the nearest to the previous configuration; the first stays when the problem fixes the
/// start), searched depth first — with the planner seeded per segment from `seed`, and checks the result
/// against the problem's waypoints and time bounds.
pub fn certify(problem: &Problem, configs: &[Vec<f64>], seed: u64) -> Certificate {
    certify_with(problem, configs, seed, &PlannerSettings::default())
}

/// [`certify`] with other planner settings (their seed is replaced by per-segment streams of
/// `seed`).
pub fn certify_with(
    problem: &Problem,
    configs: &[Vec<f64>],
    seed: u64,
    settings: &PlannerSettings,
) -> Certificate {
    let (first, found, failed) = search(problem, configs, seed, settings);
    let mut cert = Certificate {
        segments: Vec::new(),
        configs: vec![first],
        certified: false,
        reason: None,
        clearance: None,
        window_angles: vec![0.0; problem.orientation_windows.len()],
        waypoint_errors: Vec::new(),
        duration: f64::NAN,
        duration_in_bounds: f64::NAN,
        settings: settings.check,
    };
    for f in found {
        cert.push_found(problem, f);
    }
    if let Some(failure) = failed {
        cert.push_failure(problem, configs, failure);
    }
    cert.waypoint_errors = problem
        .waypoints
        .iter()
        .zip(&cert.configs)
        .map(|(w, q)| {
            (crate::kinematics::fk(&problem.chain, q).translation.vector - w.position).norm()
        })
        .collect();
    cert.judge(problem);
    cert
}

/// The failed segment that got furthest: (segment, from, to, error).
type Failure = (usize, Vec<f64>, Vec<f64>, planning::PlanError);

/// The depth-first search of [`certify`]: the first configuration and the segments found, and
/// when that is not all of them, the deepest failure (with the partial motion before it).
fn search(
    problem: &Problem,
    configs: &[Vec<f64>],
    seed: u64,
    settings: &PlannerSettings,
) -> (Vec<f64>, Vec<Found>, Option<Failure>) {
    let mut search = Search {
        problem,
        configs,
        seed,
        settings: *settings,
        failures: 0,
        deepest: None,
        deepest_partial: Vec::new(),
        deepest_first: Vec::new(),
        first: Vec::new(),
    };
    let firsts = match (configs.first(), &problem.start) {
        (None, _) => vec![],
        (Some(q), Some(_)) => vec![q.clone()],
        (Some(q), None) => candidates(problem, q, q),
    };
    let mut path = Vec::new();
    for first in firsts {
        search.first = first.clone();
        if search.from(0, &first, &mut path) {
            return (first, path, None);
        }
        if search.failures >= MAX_FAILED_PLANS {
            break;
        }
    }
    let first = if search.deepest.is_some() {
        std::mem::take(&mut search.deepest_first)
    } else {
        configs.first().cloned().unwrap_or_default()
    };
    (first, search.deepest_partial, search.deepest)
}

impl Certificate {
    /// Appends a planned segment, measuring its clearances and window angles.
    fn push_found(&mut self, problem: &Problem, f: Found) {
        let i = self.segments.len();
        let mut checker = Checker::for_segment(problem, i, self.settings);
        for w in f.plan.path.windows(2) {
            if let Some(c) = checker.segment_clearance(&w[0], &w[1]) {
                self.clearance = Some(self.clearance.map_or(c, |old| old.min(&c)));
            }
            if let Some(angles) = checker.segment_window_angles(&w[0], &w[1]) {
                for (&k, a) in checker.windows().iter().zip(angles) {
                    self.window_angles[k] = self.window_angles[k].max(a);
                }
            }
        }
        self.configs.push(f.to);
        self.segments.push(SegmentCertificate {
            method: Some(f.plan.method),
            duration: planning::timing::path_duration(problem, &f.plan.path),
            knots: f.plan.path,
            rrt_samples: f.plan.samples,
            checks: f.plan.checks,
            error: None,
        });
    }

    /// Appends the failed segment, then the rest as the nearest equivalents, not planned.
    fn push_failure(&mut self, problem: &Problem, configs: &[Vec<f64>], failure: Failure) {
        let (_, from, to, e) = failure;
        if self.configs.last() != Some(&from) {
            self.configs.push(from.clone());
        }
        let unplanned = |knots: Vec<Vec<f64>>, samples: usize, error: String| SegmentCertificate {
            method: None,
            knots,
            duration: f64::NAN,
            rrt_samples: samples,
            checks: 0,
            error: Some(error),
        };
        let samples = match e {
            planning::PlanError::NotFound { samples, .. } => samples,
            _ => 0,
        };
        self.segments
            .push(unplanned(vec![from, to.clone()], samples, e.to_string()));
        self.configs.push(to);
        while self.configs.len() < configs.len() {
            let i = self.configs.len();
            let prev = self.configs[i - 1].clone();
            let near = planning::equivalents(problem, &configs[i], &prev, 1)
                .into_iter()
                .next()
                .unwrap_or_else(|| configs[i].clone());
            self.segments
                .push(unplanned(vec![prev, near.clone()], 0, "not tried".into()));
            self.configs.push(near);
        }
    }
}

impl Certificate {
    /// Sets `certified`, `reason` and the durations from the segments and `problem`'s bounds.
    pub fn judge(&mut self, problem: &Problem) {
        let configs = &self.configs;
        self.certified = false;
        self.reason = None;
        if configs.len() != problem.waypoints.len() || self.segments.len() + 1 != configs.len() {
            self.reason = Some("the configurations do not match the waypoints".into());
            return;
        }
        if let Some((i, s)) = self
            .segments
            .iter()
            .enumerate()
            .find(|(_, s)| s.method.is_none())
        {
            self.reason = Some(format!(
                "segment wp{i} → wp{}: {}",
                i + 1,
                s.error.as_deref().unwrap_or("no path")
            ));
            return;
        }
        if let Some((i, e)) = (problem
            .waypoints
            .iter()
            .zip(&self.waypoint_errors)
            .enumerate())
        .find(|(_, (w, e))| e.is_nan() || **e > w.tolerance)
        .map(|(i, (_, e))| (i, *e))
        {
            self.reason = Some(format!(
                "waypoint configuration {i} misses its waypoint by {e:.3e} m"
            ));
            return;
        }
        if let Some(start) = &problem.start
            && start != &configs[0]
        {
            self.reason = Some("the first configuration is not the problem's fixed start".into());
            return;
        }
        let [lo, hi] = problem.interval_bounds();
        self.duration = self.segments.iter().map(|s| s.duration).sum();
        self.duration_in_bounds = 0.0;
        for (i, s) in self.segments.iter().enumerate() {
            let n = (problem.waypoints[i + 1].node - problem.waypoints[i].node) as f64;
            if s.duration > n * hi {
                self.reason = Some(format!(
                    "segment wp{i} → wp{} needs {:.3} s, more than its {n} intervals of at most {hi:.3} s allow",
                    i + 1,
                    s.duration
                ));
                return;
            }
            self.duration_in_bounds += s.duration.max(n * lo);
        }
        if self.duration_in_bounds.is_nan() || self.duration_in_bounds > problem.time.max_duration {
            self.reason = Some(format!(
                "the motion takes {:.3} s within the interval bounds, more than time.max = {} s",
                self.duration_in_bounds, problem.time.max_duration
            ));
            return;
        }
        self.certified = true;
    }

    /// The certificate as JSON (non-finite numbers as null); `drawn` are the generator's
    /// configurations, listed when the motion uses equivalent ones.
    pub fn to_json(&self, problem: &Problem, drawn: &[Vec<f64>]) -> Value {
        let num = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
        let (obstacle_floor, pair, angle) = self.settings.guaranteed();
        let c = self.clearance;
        let pick = |f: fn(&Clearance) -> f64| c.map_or(Value::Null, |c| num(f(&c)));
        json!({
            "certified": self.certified,
            "method": self.method().map(|m| m.name()),
            "reason": self.reason,
            "duration_s": num(self.duration),
            "duration_in_bounds_s": num(self.duration_in_bounds),
            "time_max_s": problem.time.max_duration,
            "interval_bounds_s": problem.interval_bounds(),
            "min_obstacle_clearance_m": pick(|c| c.obstacle),
            "nearest_obstacle": c.and_then(|c| c.nearest_obstacle).map(|o| problem.obstacles[o].name.clone()),
            "min_self_collision_gap_m": pick(|c| c.self_gap),
            "min_floor_height_m": pick(|c| c.floor),
            "windows": problem.orientation_windows.iter().zip(&self.window_angles).map(|(w, a)| json!({
                "name": w.name,
                "max_angle_deg": num(a.to_degrees()),
                "limit_deg": w.max_angle.to_degrees(),
            })).collect::<Vec<_>>(),
            "waypoint_errors_m": self.waypoint_errors,
            "check": {
                "note": "clearances are beyond each constraint's margin, at the check configurations; between checks they stay at least the guaranteed values",
                "step_m": self.settings.step,
                "angle_step_rad": self.settings.angle_step,
                "required_clearance_m": self.settings.clearance,
                "required_angle_slack_rad": self.settings.angle_clearance,
                "guaranteed_obstacle_and_floor_clearance_m": obstacle_floor,
                "guaranteed_self_collision_gap_m": pair,
                "guaranteed_angle_slack_rad": angle,
            },
            "configurations": self.configs,
            "drawn_configurations": if drawn == self.configs.as_slice() { Value::Null } else { json!(drawn) },
            "segments": self.segments.iter().enumerate().map(|(i, s)| json!({
                "from": i,
                "to": i + 1,
                "method": s.method.map(|m| m.name()),
                "duration_s": num(s.duration),
                "rrt_samples": s.rrt_samples,
                "checks": s.checks,
                "error": s.error,
                "knots": s.knots,
            })).collect::<Vec<_>>(),
        })
    }
}
