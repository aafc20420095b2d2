//! The random content of one task: waypoint configurations and the waypoints they make,
//! tolerances, orientation windows, spheres near the motion and the time-limit factor.
//!
//! Configurations are drawn uniformly within the limits and then centred
//! ([`crate::planning::centered`]: joints turned by whole turns towards the middle of their
//! range, which changes no pose), so that on arms whose joints span more than a turn the
//! waypoints' configurations do not wind apart.
//!
//! Draw order (the same since generator version 1; changing it changes every task): the waypoint count;
//! whether the task has windows, then which segments; for each waypoint its configuration
//! (redrawn until valid; inside its window when the segment that ends there has one) and its
//! tolerance; the sphere count, then each sphere (redrawn until clear); the time factor. Every
//! draw comes from the task's own [`Rng`].
//!
//! # Orientation windows
//!
//! A window over segment i → i + 1 targets the end-effector orientation at waypoint i and
//! allows [`WINDOW_DEG`] (uniform). Configuration i + 1 is then drawn inside it: a uniform
//! configuration projected ([`crate::planning::project`]) to within a uniform fraction
//! [`WINDOW_END`] of the max angle, valid, and reached from configuration i by the planner
//! within the window (redrawn up to [`MAX_WINDOW_DRAWS`] times). Drawing both ends uniformly
//! and sizing the window around them (their angle from the slerp midpoint plus a slack) does
//! not work: between two random configurations, the set that keeps the end-effector within
//! such a cone is usually split, with the ends in different parts (13 of the first 30 tasks of
//! seed 1 on the FR3 v2 were uncertified that way, 12 on a window, even with 20 000 RRT
//! samples and projection; widening those windows in 15° steps up to 180°, with 3000 samples,
//! certified none of them).

use nalgebra::{UnitQuaternion, Vector3};

use super::TaskError;
use crate::geometry::Shape;
use crate::kinematics::Frames;
use crate::planning::{self, CheckSettings, Checker, PlannerSettings, Rng, project, window_angle};
use crate::problem::{Keypoint, Obstacle, Problem};

/// Waypoints per task: uniform in this range (inclusive).
pub const WAYPOINTS: (usize, usize) = (3, 6);
/// Waypoint tolerance (m): uniform.
pub const TOLERANCE: (f64, f64) = (0.005, 0.02);
/// Spheres per task: uniform in this range (inclusive).
pub const SPHERES: (usize, usize) = (0, 2);
/// Sphere radius (m): uniform.
pub const SPHERE_RADIUS: (f64, f64) = (0.03, 0.12);
/// Farthest a sphere's surface starts beyond the capsule point it is placed at (m).
pub const SPHERE_OFFSET: f64 = 0.08;
/// Probability that a task has orientation windows, and then that each segment has one.
pub const WINDOW_TASK: f64 = 1.0 / 3.0;
pub const WINDOW_SEGMENT: f64 = 0.5;
/// A window's max angle (degrees): uniform.
pub const WINDOW_DEG: (f64, f64) = (15.0, 60.0);
/// Where in its window a windowed segment's end is drawn: angle from the target at most this
/// fraction (uniform) of the max angle.
pub const WINDOW_END: (f64, f64) = (0.2, 0.9);
/// Draws of a windowed segment's end before keeping an unconnected one.
pub const MAX_WINDOW_DRAWS: usize = 20;
/// time.max as a multiple of the reference duration: uniform.
pub const TIME_FACTOR: (f64, f64) = (2.0, 3.0);
/// Draws of one configuration or sphere before giving up.
pub const MAX_DRAWS: usize = 10_000;
pub const MAX_SPHERE_DRAWS: usize = 200;

/// Decimals written for lengths (m), tolerances (m), angles (degrees), unit quaternions and
/// times (s). Values checked by the generator are rounded to them first.
pub const DECIMALS_LENGTH: i32 = 6;
pub const DECIMALS_TOLERANCE: i32 = 5;
pub const DECIMALS_ANGLE: i32 = 3;
pub const DECIMALS_QUATERNION: i32 = 9;
pub const DECIMALS_TIME: i32 = 3;

/// `x` rounded to `decimals` decimals (half away from zero), without a negative zero.
pub fn rounded(x: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    let r = (x * scale).round() / scale;
    if r == 0.0 { 0.0 } else { r }
}

/// A sphere and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vector3<f64>,
    pub radius: f64,
    /// Segment (from waypoint `segment` to `segment + 1`) whose straight joint path it is near.
    pub segment: usize,
    /// Fraction along that straight path.
    pub along: f64,
    /// Capsule whose axis point it was placed at.
    pub capsule: String,
    /// Distance from that point to the sphere's centre (m).
    pub offset: f64,
}

/// An orientation window over one segment.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    /// Waypoint index; the window ends at `from + 1`.
    pub from: usize,
    /// The orientation at waypoint `from`, as the file writes it.
    pub target: UnitQuaternion<f64>,
    pub max_angle_deg: f64,
    /// Angle of waypoint `from + 1`'s orientation from the target (degrees).
    pub end_angle_deg: f64,
    /// Whether the planner found a motion within the window (without the spheres, which come
    /// later).
    pub connected: bool,
    /// End configurations drawn and rejected.
    pub redraws: usize,
}

/// One task's random content.
#[derive(Clone, Debug, PartialEq)]
pub struct Content {
    /// The waypoint configurations (rad / m), within the limits and valid.
    pub configs: Vec<Vec<f64>>,
    /// End-effector position and orientation at each configuration.
    pub positions: Vec<Vector3<f64>>,
    pub orientations: Vec<UnitQuaternion<f64>>,
    pub tolerances: Vec<f64>,
    pub spheres: Vec<Sphere>,
    /// Spheres asked for but not placed (no clear spot found).
    pub spheres_dropped: usize,
    pub windows: Vec<Window>,
    pub time_factor: f64,
    /// Configuration draws rejected (in collision, below the floor).
    pub rejected: usize,
}

/// The base problem as the generator uses it: without its own obstacles and windows.
pub fn free_problem(base: &Problem) -> Problem {
    let mut p = base.clone();
    p.obstacles.clear();
    p.orientation_windows.clear();
    p
}

/// Draws one task's content for `base` (the base problem, its obstacles and windows ignored).
/// `start`, when the base fixes one, is the first waypoint's configuration.
pub fn draw(base: &Problem, start: Option<&[f64]>, rng: &mut Rng) -> Result<Content, TaskError> {
    let p = free_problem(base);
    let settings = CheckSettings::default();
    let mut checker = Checker::new(&p, settings);
    let n = rng.between(WAYPOINTS.0, WAYPOINTS.1);
    let mut windowed = vec![false; n - 1];
    if rng.chance(WINDOW_TASK) {
        for w in windowed.iter_mut() {
            *w = rng.chance(WINDOW_SEGMENT);
        }
        if !windowed.contains(&true) {
            windowed[rng.below((n - 1) as u64) as usize] = true;
        }
    }
    let mut configs: Vec<Vec<f64>> = Vec::with_capacity(n);
    let mut tolerances = Vec::with_capacity(n);
    let mut windows = Vec::new();
    let mut rejected = 0;
    for i in 0..n {
        let q = match (i, start) {
            (0, Some(q)) => q.to_vec(),
            _ if i > 0 && windowed[i - 1] => {
                let (q, w) = windowed_end(&p, &configs[i - 1], i - 1, rng)?;
                windows.push(w);
                q
            }
            _ => {
                let mut found = None;
                for _ in 0..MAX_DRAWS {
                    let q = planning::centered(&p, &random_config(&p, rng));
                    if checker.valid(&q) && links_above_floor(&p, &q) {
                        found = Some(q);
                        break;
                    }
                    rejected += 1;
                }
                found.ok_or_else(no_configuration)?
            }
        };
        configs.push(q);
        tolerances.push(rounded(
            rng.range(TOLERANCE.0, TOLERANCE.1),
            DECIMALS_TOLERANCE,
        ));
    }
    let poses: Vec<_> = configs
        .iter()
        .map(|q| crate::kinematics::fk(&p.chain, q))
        .collect();
    let positions = poses.iter().map(|t| t.translation.vector).collect();
    let orientations: Vec<UnitQuaternion<f64>> = poses.iter().map(|t| t.rotation).collect();

    let wanted = rng.between(SPHERES.0, SPHERES.1);
    let mut spheres = Vec::with_capacity(wanted);
    for _ in 0..wanted {
        if let Some(s) = sphere(&p, &configs, rng) {
            spheres.push(s);
        }
    }
    let spheres_dropped = wanted - spheres.len();
    let time_factor = rng.range(TIME_FACTOR.0, TIME_FACTOR.1);
    Ok(Content {
        configs,
        positions,
        orientations,
        tolerances,
        spheres,
        spheres_dropped,
        windows,
        time_factor,
        rejected,
    })
}

fn no_configuration() -> TaskError {
    TaskError::Draw(format!(
        "no valid configuration in {MAX_DRAWS} random draws within the joint limits (every one in self-collision, or a link or the end-effector below the floor)"
    ))
}

fn random_config(p: &Problem, rng: &mut Rng) -> Vec<f64> {
    (0..p.nq())
        .map(|j| rng.range(p.limits.q_min[j], p.limits.q_max[j]))
        .collect()
}

/// The unit quaternion the file will hold for `q`: components rounded as written, normalised
/// as the problem reader does.
pub fn as_written(q: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let r = |x: f64| rounded(x, DECIMALS_QUATERNION);
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(r(q.w), r(q.i), r(q.j), r(q.k)))
}

/// The end of windowed segment `segment` (from configuration `from`) and its window: see the
/// module docs.
fn windowed_end(
    p: &Problem,
    from: &[f64],
    segment: usize,
    rng: &mut Rng,
) -> Result<(Vec<f64>, Window), TaskError> {
    let target = as_written(&crate::kinematics::fk(&p.chain, from).rotation);
    let max_angle_deg = rounded(rng.range(WINDOW_DEG.0, WINDOW_DEG.1), DECIMALS_ANGLE);
    let mut with = p.clone();
    with.orientation_windows = vec![crate::problem::OrientationWindow {
        name: "drawn".into(),
        start: 0,
        end: 0,
        target,
        max_angle: max_angle_deg.to_radians(),
    }];
    let settings = PlannerSettings::default();
    let mut checker = Checker::with_windows(&with, vec![0], settings.check);
    let mut last = None;
    let mut redraws = 0;
    for _ in 0..MAX_DRAWS {
        let aim = rng.range(WINDOW_END.0, WINDOW_END.1) * max_angle_deg.to_radians();
        let drawn = random_config(p, rng);
        let seed = rng.next_u64();
        let Some(q) = project::into_windows(&checker, &drawn, max_angle_deg.to_radians() - aim)
        else {
            continue;
        };
        let q = planning::centered(p, &q);
        if !(checker.valid(&q) && links_above_floor(p, &q)) {
            continue;
        }
        let connected = planning::connect_with(
            &mut checker,
            from,
            &q,
            &PlannerSettings { seed, ..settings },
        )
        .is_ok();
        let end_angle_deg =
            window_angle(&target, &crate::kinematics::fk(&p.chain, &q).rotation).to_degrees();
        let window = Window {
            from: segment,
            target,
            max_angle_deg,
            end_angle_deg,
            connected,
            redraws,
        };
        if connected {
            return Ok((q, window));
        }
        last = Some((q, window));
        redraws += 1;
        if redraws >= MAX_WINDOW_DRAWS {
            break;
        }
    }
    last.ok_or_else(no_configuration)
}

/// Whether a keypoint moves with no joint (the base, the first joint's anchor, a point of a
/// link before the first joint).
fn fixed(k: &Keypoint) -> bool {
    matches!(
        k,
        Keypoint::Base | Keypoint::Joint(0) | Keypoint::Link { n_joints: 0, .. }
    )
}

/// Whether every capsule keeps its whole body above the floor, or (a capsule that reaches below
/// it at the problem's IK seed, such as a base link standing on it) no lower than there. Without
/// a floor, always. The problem constrains only the end-effector; this keeps waypoints
/// physically sensible.
pub fn links_above_floor(p: &Problem, q: &[f64]) -> bool {
    let Some(floor) = p.floor else {
        return true;
    };
    let lowest = |q: &[f64]| -> Vec<f64> {
        let frames = Frames::new(&p.chain, q);
        p.capsules
            .iter()
            .map(|c| {
                let a = c.from.position(&frames).z;
                let b = c.to.position(&frames).z;
                a.min(b) - c.radius
            })
            .collect()
    };
    let at_seed = lowest(&p.ik_seed);
    lowest(q)
        .iter()
        .zip(&at_seed)
        .all(|(low, seed)| *low >= floor.min(seed - 1e-9))
}

/// A sphere near the straight joint path of a random segment: at a random point of a random
/// moving capsule's axis there, moved in a random direction by up to its radius, the capsule's
/// radius and [`SPHERE_OFFSET`]; redrawn until it clears every capsule at every waypoint
/// configuration by the margin and the checker's clearance, and (with a floor) its centre is
/// above the floor. `None` after [`MAX_SPHERE_DRAWS`] draws.
fn sphere(p: &Problem, configs: &[Vec<f64>], rng: &mut Rng) -> Option<Sphere> {
    let moving: Vec<usize> = (0..p.capsules.len())
        .filter(|&i| !(fixed(&p.capsules[i].from) && fixed(&p.capsules[i].to)))
        .collect();
    if moving.is_empty() || configs.len() < 2 {
        return None;
    }
    let settings = CheckSettings::default();
    for _ in 0..MAX_SPHERE_DRAWS {
        let segment = rng.below((configs.len() - 1) as u64) as usize;
        let along = rng.range(0.2, 0.8);
        let capsule = moving[rng.below(moving.len() as u64) as usize];
        let t = rng.uniform();
        let radius = rng.range(SPHERE_RADIUS.0, SPHERE_RADIUS.1);
        let direction = rng.direction();
        let c = &p.capsules[capsule];
        let offset = rng.uniform() * (radius + c.radius + SPHERE_OFFSET);
        let (qa, qb) = (&configs[segment], &configs[segment + 1]);
        let q: Vec<f64> = qa
            .iter()
            .zip(qb)
            .map(|(a, b)| a + along * (b - a))
            .collect();
        let frames = Frames::new(&p.chain, &q);
        let (a, b) = (c.from.position(&frames), c.to.position(&frames));
        // Rounded as the file writes them, so that what is checked here is what the file says.
        let center = (a + t * (b - a) + offset * direction).map(|x| rounded(x, DECIMALS_LENGTH));
        let radius = rounded(radius, DECIMALS_LENGTH);
        if p.floor.is_some_and(|z| center.z < z) {
            continue;
        }
        let mut with = p.clone();
        with.obstacles = vec![Obstacle {
            name: "candidate".into(),
            shape: Shape::Sphere(crate::geometry::Sphere { center, radius }),
            margin: p.self_collision_margin,
        }];
        let mut checker = Checker::new(&with, settings);
        if configs
            .iter()
            .all(|q| checker.clearance(q).obstacle >= settings.clearance)
        {
            return Some(Sphere {
                center,
                radius,
                segment,
                along,
                capsule: c.name.clone(),
                offset,
            });
        }
    }
    None
}
