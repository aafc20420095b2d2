//! The path constraints at the path-check times: floor, orientation windows, obstacle
//! clearances and self-collision gaps.
//!
//! A clearance or gap is one golden-section search per capsule (or capsule pair) per sample:
//! far too many to run them all. A check reports the least of its searches, so a search whose
//! certified lower bound exceeds a result already found by more than [`SLACK`] cannot be the
//! least and is skipped; the value reported is the exhaustive sweep's, bit for bit. Bounds:
//!
//! - at a sample, the closed-form bounds of [`checks::segment_distance_lower_bound`];
//! - from one sample to the next, the previous bound less how far the segments moved: a point
//!   of a segment moves by at most the larger of its ends' displacements (it is their convex
//!   combination), and a distance changes by at most the displacement of the points it is
//!   measured between (times |n| for a half-space n · x), so the distance between segments, or
//!   from a segment to a fixed shape, loses at most that sum. Far pairs are then skipped for
//!   many samples without any bound computed anew.
//!
//! The best result comes first from a search at the least bound over a coarse subset of the
//! samples, near the answer, so that the bounds rule out nearly everything else.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::checks::{self, LANES, Poses, Search, lesser, worse};
use super::rollout::{Propagation, TIME_EPS};
use crate::geometry::HalfSpace;
use crate::geometry::Shape;
use crate::kinematics::so3;
use crate::problem::Problem;

/// More than the rounding of a search result or a bound (~1e-15 m) and far less than any
/// distance that matters (m): a bound must exceed the best result by this to skip a search.
/// It only decides how many searches run, never the value found.
const SLACK: f64 = 1e-9;

/// The worst case of every path constraint over the samples.
pub(crate) struct PathWorst {
    /// Max of floor − EE z.
    pub floor: f64,
    /// Max distance of the EE outside the workspace box along an axis: of min − p and p − max.
    pub workspace: f64,
    /// Max angle from the target per orientation window (rad); NaN for an unknown span.
    pub windows: Vec<f64>,
    /// Min clearance per obstacle.
    pub clearance: Vec<f64>,
    /// Min self-collision gap minus the margin.
    pub self_gap: f64,
    /// Where `self_gap` was found: the pair's index in `problem.self_collision` and the time.
    pub self_gap_at: Option<(usize, f64)>,
}

pub(crate) fn rotation_matrix(q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    q.to_rotation_matrix().into_inner()
}

/// Every path constraint measured at `times`.
pub(crate) fn path_worst(problem: &Problem, prop: &Propagation, times: &[f64]) -> PathWorst {
    let (mut worst, samples) = sweep(problem, prop, times);
    // The searches are independent: one per obstacle, one for the self-collision pairs.
    let mut searches: Vec<Distance> = (0..worst.clearance.len()).map(Distance::Obstacle).collect();
    if !problem.self_collision.is_empty() {
        searches.push(Distance::SelfCollision);
    }
    let least_of = crate::parallel::map(&searches, crate::parallel::threads(), |&d| {
        least(problem, d, &samples)
    });
    for (d, (value, at)) in searches.into_iter().zip(least_of) {
        match d {
            Distance::Obstacle(o) => worst.clearance[o] = value,
            Distance::SelfCollision => {
                worst.self_gap = value;
                worst.self_gap_at = at.and_then(|(s, i)| Some((i, *times.get(s)?)));
            }
        }
    }
    worst
}

/// The world capsule segments [from, to] at every sample, and how far each capsule moved from
/// the sample before.
struct Samples {
    capsules: usize,
    /// Sample after sample, capsule order.
    ends: Vec<[Vector3<f64>; 2]>,
    /// The larger displacement of a capsule's two ends since the sample before (0 at the first).
    moved: Vec<f64>,
}

impl Samples {
    fn len(&self) -> usize {
        self.ends.len().checked_div(self.capsules).unwrap_or(0)
    }

    fn at(&self, s: usize) -> &[[Vector3<f64>; 2]] {
        &self.ends[s * self.capsules..(s + 1) * self.capsules]
    }

    /// Appends the segments of the next sample.
    fn push(&mut self, ends: impl Iterator<Item = [Vector3<f64>; 2]>) {
        let start = self.ends.len();
        self.ends.extend(ends);
        for c in start..self.ends.len() {
            let moved = match c.checked_sub(self.capsules) {
                Some(before) => {
                    let (a, b) = (self.ends[c], self.ends[before]);
                    worse((a[0] - b[0]).norm_squared(), (a[1] - b[1]).norm_squared()).sqrt()
                }
                None => 0.0,
            };
            self.moved.push(moved);
        }
    }
}

/// The floor, the workspace box and the orientation windows at every sample, and the world capsule segments
/// [from, to] of every sample (sample after sample, capsule order).
fn sweep(problem: &Problem, prop: &Propagation, times: &[f64]) -> (PathWorst, Samples) {
    let chain = &problem.chain;
    let windows = &problem.orientation_windows;
    let at = |n: usize| prop.node_time.get(n).copied().unwrap_or(f64::NAN);
    let spans: Vec<(f64, f64)> = windows.iter().map(|w| (at(w.start), at(w.end))).collect();
    let targets: Vec<Matrix3<f64>> = windows
        .iter()
        .map(|w| rotation_matrix(&w.target).transpose())
        .collect();
    let mut worst = PathWorst {
        floor: f64::NEG_INFINITY,
        workspace: f64::NEG_INFINITY,
        windows: vec![f64::NEG_INFINITY; windows.len()],
        clearance: vec![f64::INFINITY; problem.obstacles.len()],
        self_gap: f64::INFINITY,
        self_gap_at: None,
    };
    let capsules = problem.capsules.len();
    let mut samples = Samples {
        capsules,
        ends: Vec::with_capacity(times.len() * capsules),
        moved: Vec::with_capacity(times.len() * capsules),
    };
    let mut q = Vec::with_capacity(problem.nq());
    let mut poses = Poses::new(chain);
    for &t in times {
        prop.q_into(t, &mut q);
        poses.update(chain, &q);
        if let Some(floor) = problem.floor {
            worst.floor = worse(worst.floor, floor - poses.ee.translation.vector.z);
        }
        if let Some(w) = &problem.workspace {
            let p = poses.ee.translation.vector;
            for i in 0..3 {
                worst.workspace = worse(worst.workspace, worse(w.min[i] - p[i], p[i] - w.max[i]));
            }
        }
        if !windows.is_empty() {
            let r_ee = rotation_matrix(&poses.ee.rotation);
            for (i, &(t0, t1)) in spans.iter().enumerate() {
                if t >= t0 - TIME_EPS && t <= t1 + TIME_EPS {
                    let angle = so3::angle(&(targets[i] * r_ee));
                    worst.windows[i] = worse(worst.windows[i], angle);
                }
            }
        }
        samples.push(
            problem
                .capsules
                .iter()
                .map(|c| [poses.keypoint(chain, c.from), poses.keypoint(chain, c.to)]),
        );
    }
    // A window whose span is unknown (bad node index) or contains no sample is unmeasured.
    for (w, &(t0, t1)) in worst.windows.iter_mut().zip(&spans) {
        if !(t0.is_finite() && t1.is_finite()) {
            *w = f64::NAN;
        }
    }
    (worst, samples)
}

/// Samples apart at which the seed's bounds are computed.
const SEED_STRIDE: usize = 8;

/// The least search result of distance `d` over the samples, with the (sample, item) it was
/// found at (the first such in search order; `None` when nothing was searched or it is NaN):
/// every search at the seed sample, then every search its running bound does not rule out.
fn least(problem: &Problem, d: Distance, samples: &Samples) -> Least {
    let items = d.len(problem);
    let n = samples.len();
    if items == 0 || n == 0 {
        return (f64::INFINITY, None);
    }
    let least_bound = |s: usize| {
        (0..items).fold(f64::INFINITY, |m, i| {
            lesser(m, d.bound(problem, samples.at(s), i))
        })
    };
    let seed = (0..n)
        .step_by(SEED_STRIDE)
        .map(|s| (s, least_bound(s)))
        .filter(|(_, b)| b.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |(s, _)| s);
    let seeded: Vec<(usize, usize)> = (0..items).map(|i| (seed, i)).collect();
    let best = run(problem, d, samples, &seeded);
    // Per item a lower bound at the current sample; NaN (never skips) until one is computed.
    let mut lower = vec![f64::NAN; items];
    let mut jobs = Vec::new();
    for s in 0..n {
        for (i, lower) in lower.iter_mut().enumerate() {
            if s > 0 {
                *lower -= d.drift(problem, samples, s, i);
            }
            if skippable(*lower, best.0) {
                continue;
            }
            *lower = d.bound(problem, samples.at(s), i);
            if s != seed && !skippable(*lower, best.0) {
                jobs.push((s, i));
            }
        }
    }
    let rest = run(problem, d, samples, &jobs);
    (
        lesser(best.0, rest.0),
        if rest.0 < best.0 { rest.1 } else { best.1 },
    )
}

/// A least value and the (sample, item) of the search that found it.
type Least = (f64, Option<(usize, usize)>);

/// The least value of the searches `(sample, item)`, [`LANES`] at a time, and the first search
/// that found it.
fn run(problem: &Problem, d: Distance, samples: &Samples, jobs: &[(usize, usize)]) -> Least {
    jobs.chunks(LANES)
        .fold((f64::INFINITY, None), |best, chunk| {
            // A short last chunk repeats its last search.
            let searches: [Search; LANES] = std::array::from_fn(|l| {
                let (s, i) = chunk[l.min(chunk.len() - 1)];
                d.search(problem, samples.at(s), i)
            });
            let minima = checks::minima(&searches);
            chunk.iter().zip(minima).fold(best, |(v, at), (&job, m)| {
                let value = d.value(problem, job.1, m);
                (lesser(v, value), if value < v { Some(job) } else { at })
            })
        })
}

/// One distance check: an obstacle's clearance of every capsule, or the gap of every checked
/// self-collision pair minus the margin.
#[derive(Clone, Copy)]
enum Distance {
    Obstacle(usize),
    SelfCollision,
}

impl Distance {
    /// Number of searches per sample.
    fn len(self, problem: &Problem) -> usize {
        match self {
            Distance::Obstacle(_) => problem.capsules.len(),
            Distance::SelfCollision => problem.self_collision.len(),
        }
    }

    /// Search `i` on the capsule segments `ends`.
    fn search<'a>(self, problem: &'a Problem, ends: &[[Vector3<f64>; 2]], i: usize) -> Search<'a> {
        match self {
            Distance::Obstacle(o) => Search::shape(&ends[i], &problem.obstacles[o].shape),
            Distance::SelfCollision => {
                let [a, b] = problem.self_collision[i];
                Search::segments(&ends[a], &ends[b])
            }
        }
    }

    /// The value of search `i` whose minimum distance is `d`: less the radii and margins.
    fn value(self, problem: &Problem, i: usize, d: f64) -> f64 {
        match self {
            Distance::Obstacle(o) => d - problem.capsules[i].radius - problem.obstacles[o].margin,
            Distance::SelfCollision => {
                let [a, b] = problem.self_collision[i];
                let (ra, rb) = (problem.capsules[a].radius, problem.capsules[b].radius);
                d - ra - rb - problem.self_collision_margin
            }
        }
    }

    /// How much the value of search `i` can have dropped since the sample before `s`: the
    /// displacements of its capsules (see the module documentation).
    fn drift(self, problem: &Problem, samples: &Samples, s: usize, i: usize) -> f64 {
        let moved = |c: usize| samples.moved[s * samples.capsules + c];
        match self {
            Distance::Obstacle(o) => match &problem.obstacles[o].shape {
                Shape::HalfSpace(HalfSpace { normal, .. }) => moved(i) * normal.norm(),
                _ => moved(i),
            },
            Distance::SelfCollision => {
                let [a, b] = problem.self_collision[i];
                moved(a) + moved(b)
            }
        }
    }

    /// A certified lower bound on [`Self::value`] of search `i` (NaN when it cannot be bounded).
    fn bound(self, problem: &Problem, ends: &[[Vector3<f64>; 2]], i: usize) -> f64 {
        match self {
            Distance::Obstacle(o) => checks::clearance_lower_bound(
                &ends[i],
                problem.capsules[i].radius,
                &problem.obstacles[o],
            ),
            Distance::SelfCollision => {
                let [a, b] = problem.self_collision[i];
                let (ra, rb) = (problem.capsules[a].radius, problem.capsules[b].radius);
                checks::gap_lower_bound(&ends[a], &ends[b], ra, rb) - problem.self_collision_margin
            }
        }
    }
}

/// Whether a search with lower bound `bound` cannot go below `best`.
fn skippable(bound: f64, best: f64) -> bool {
    bound.is_finite() && bound - SLACK > best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::geometry::{Capsule, Cuboid, Sphere};
    use crate::kinematics::Frames;
    use crate::problem::{Keypoint, LinkCapsule, Obstacle};
    use crate::verify::test_problem;

    /// The path sweep without bounds: every search at every sample, one at a time, on frames
    /// from [`Frames::new`] and keypoints from [`Keypoint::position`].
    fn exhaustive(problem: &Problem, prop: &Propagation, times: &[f64]) -> (Vec<f64>, f64) {
        let chain = &problem.chain;
        let mut clearance = vec![f64::INFINITY; problem.obstacles.len()];
        let mut self_gap = f64::INFINITY;
        for &t in times {
            let frames = Frames::new(chain, &prop.state_at(t)[0]);
            let ends: Vec<[Vector3<f64>; 2]> = problem
                .capsules
                .iter()
                .map(|c| [c.from.position(&frames), c.to.position(&frames)])
                .collect();
            let distances = clearance
                .iter_mut()
                .enumerate()
                .map(|(o, c)| (Distance::Obstacle(o), c))
                .chain([(Distance::SelfCollision, &mut self_gap)]);
            for (d, worst) in distances {
                for i in 0..d.len(problem) {
                    let m = checks::minima(&[d.search(problem, &ends, i)])[0];
                    *worst = lesser(*worst, d.value(problem, i, m));
                }
            }
        }
        (clearance, self_gap)
    }

    /// The planar arm swinging back and forth past obstacles of every shape, with a hand
    /// capsule checked against the upper arm and against the still column on the base.
    fn crowded_case() -> (Problem, crate::problem::NodeTrajectory) {
        let (mut problem, _) = test_problem::passing_case();
        let tau = vec![
            vec![8.0, 30.0, 1.0],
            vec![-4.0, 20.0, -2.0],
            vec![2.0, -40.0, 0.5],
            vec![-6.0, -20.0, 1.5],
            vec![0.5, 20.0, -1.0],
        ];
        let nodes = test_problem::nodes_from(&problem, vec![0.1, 0.4, 0.0], tau, vec![0.3; 4]);
        problem.capsules.push(LinkCapsule {
            name: "hand".into(),
            from: Keypoint::Joint(2),
            to: Keypoint::Ee,
            radius: 0.02,
        });
        problem.self_collision = vec![[0, 3], [2, 3], [1, 2]];
        problem.self_collision_margin = 0.01;
        let shapes = [
            Shape::Sphere(Sphere {
                center: Vector3::new(0.6, 0.4, 0.3),
                radius: 0.1,
            }),
            Shape::Capsule(Capsule {
                a: Vector3::new(0.7, -0.3, 0.0),
                b: Vector3::new(0.7, -0.3, 0.6),
                radius: 0.05,
            }),
            Shape::Box(Cuboid {
                center: Vector3::new(0.3, 0.6, 0.35),
                half_extents: Vector3::new(0.1, 0.05, 0.2),
                rotation: nalgebra::Rotation3::from_euler_angles(0.1, 0.2, 0.7),
            }),
            Shape::HalfSpace(HalfSpace {
                point: Vector3::new(0.0, 0.0, 0.2),
                normal: Vector3::z(),
            }),
            // Beside the still column: every sample at (nearly) the same clearance.
            Shape::Sphere(Sphere {
                center: Vector3::new(0.2, 0.0, 0.15),
                radius: 0.05,
            }),
        ];
        problem.obstacles = shapes
            .into_iter()
            .enumerate()
            .map(|(i, shape)| Obstacle {
                name: format!("o{i}"),
                shape,
                margin: 0.005,
            })
            .collect();
        (problem, nodes)
    }

    fn assert_same(problem: &Problem, nodes: &crate::problem::NodeTrajectory) {
        let prop = Propagation::new(problem, nodes);
        let times: Vec<f64> = (0..=1200).map(|i| i as f64 * 1e-3).collect();
        let worst = path_worst(problem, &prop, &times);
        let (clearance, self_gap) = exhaustive(problem, &prop, &times);
        // The same numbers up to rounding: the two evaluate the kinematics by different routes.
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 || (a.is_nan() && b.is_nan());
        assert_eq!(worst.clearance.len(), clearance.len());
        for (a, b) in worst.clearance.iter().zip(&clearance) {
            assert!(close(*a, *b), "{:?} vs {clearance:?}", worst.clearance);
        }
        assert!(
            close(worst.self_gap, self_gap),
            "{} vs {self_gap}",
            worst.self_gap
        );
    }

    #[test]
    fn skipping_searches_by_their_bounds_finds_the_exhaustive_numbers() {
        let (problem, nodes) = crowded_case();
        assert_same(&problem, &nodes);
        // Some obstacles and pairs collide on the way, some never come near.
        let prop = Propagation::new(&problem, &nodes);
        let times: Vec<f64> = (0..=1200).map(|i| i as f64 * 1e-3).collect();
        let worst = path_worst(&problem, &prop, &times);
        assert!(
            worst.clearance.iter().any(|&c| c < 0.0),
            "{:?}",
            worst.clearance
        );
        assert!(
            worst.clearance.iter().any(|&c| c > 0.0),
            "{:?}",
            worst.clearance
        );
        assert!(worst.self_gap < 0.0, "{}", worst.self_gap);
    }

    #[test]
    fn a_distance_drops_by_no_more_than_its_segments_moved() {
        let mut state = 4242u64;
        let mut rng = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut v = |scale: f64| Vector3::new(rng(), rng(), rng()) * scale;
        let box_shape = Shape::Box(Cuboid {
            center: Vector3::new(0.1, -0.2, 0.3),
            half_extents: Vector3::new(0.2, 0.1, 0.3),
            rotation: nalgebra::Rotation3::from_euler_angles(0.4, 0.1, -0.3),
        });
        let moved = |a: &[Vector3<f64>; 2], b: &[Vector3<f64>; 2]| {
            (a[0] - b[0]).norm().max((a[1] - b[1]).norm())
        };
        for case in 0..2000 {
            let a = [v(1.0), v(1.0)];
            let b = [v(1.0), v(1.0)];
            // Small moves, and now and then a large one.
            let step = if case % 10 == 0 { 0.5 } else { 0.01 };
            let a2 = [a[0] + v(step), a[1] + v(step)];
            let b2 = [b[0] + v(step), b[1] + v(step)];
            let gap = |a: &[Vector3<f64>; 2], b| checks::minima(&[Search::segments(a, b)])[0];
            let drop = gap(&a, &b) - gap(&a2, &b2);
            assert!(
                drop <= moved(&a, &a2) + moved(&b, &b2) + 1e-12,
                "case {case}: {drop}"
            );
            let clearance =
                |a: &[Vector3<f64>; 2]| checks::minima(&[Search::shape(a, &box_shape)])[0];
            let drop = clearance(&a) - clearance(&a2);
            assert!(drop <= moved(&a, &a2) + 1e-12, "case {case}: {drop}");
        }
    }

    #[test]
    fn a_nan_anywhere_is_found_too() {
        let (problem, mut nodes) = crowded_case();
        nodes.tau[3][1] = f64::NAN;
        assert_same(&problem, &nodes);
        let prop = Propagation::new(&problem, &nodes);
        let worst = path_worst(&problem, &prop, &[0.0, 0.5, 1.0]);
        assert!(worst.self_gap.is_nan() && worst.clearance[0].is_nan());
    }
}
