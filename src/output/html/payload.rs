//! The data the page is made of: one JSON object, embedded in the page, read by `viewer.js`.
//!
//! ```text
//! { "format": 1,
//!   "run": { problem, problem_file, robot_model, overrides, trajopt_version, status,
//!            status_message, converged, verified, final_time, iterations },
//!   "checks": [ { name, value, limit, passed, unit } ],       // summary.json's, in its order
//!   "waypoints": [ { name, node, time, position, tolerance, position_error, passed } ],
//!   "joints": [ { name, kind, qd_max, tau_max } ],
//!   "capsules": [ { name, from, to, radius } ],              // keypoint names
//!   "obstacles": [ { name, shape, margin, primitives: [see shapes.rs] } ],
//!   "windows": [ { name, start_time, end_time, max_angle_deg, target: [x, y, z, w] } ],
//!   "floor": z | null, "workspace": { min, max } | null,
//!   "self_collision": { pairs, margin } | null,
//!   "extent": { center, radius },                             // what the camera frames
//!   "nodes": { time: f64 array, ee: f32 array },              // the solver's grid on the path
//!   "mesh_links": [ link names ], "meshes": [see meshes.rs],
//!   "notes": [ text ],                                        // meshes left out, thinned samples
//!   "frames": { see frames.rs } }
//! ```
//!
//! Numbers that are not finite are `null`; typed arrays are those of [`super::encode`].

use nalgebra::Vector3;
use serde_json::{Value, json};

use super::frames::{self, Samples};
use super::meshes::MeshSet;
use super::shapes::{self, Extent};
use super::{Report, encode};
use crate::kinematics::{Chain, Frames};
use crate::model::JointKind;
use crate::problem::{Keypoint, Problem};

/// Version of the page's data layout.
pub const FORMAT: u32 = 1;

fn xyz(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

/// The page's JSON for `report`, its link meshes packed in `meshes`.
pub fn payload(report: &Report, meshes: &MeshSet) -> Value {
    let problem = report.problem;
    let chain = &problem.chain;
    let dense = report.dense;
    let samples = frames::samples(problem, dense, &meshes.links);
    let extent = extent(problem, &samples);
    let obstacles: Vec<Value> = problem
        .obstacles
        .iter()
        .map(|o| {
            let (kind, primitives) = shapes::draw(&o.shape, &extent);
            json!({
                "name": o.name,
                "shape": kind,
                "margin": o.margin,
                "primitives": primitives.iter().map(shapes::Primitive::to_json).collect::<Vec<_>>(),
            })
        })
        .collect();
    let node_time = |k: usize| dense.node_time.get(k).copied().unwrap_or(f64::NAN);
    let windows: Vec<Value> = problem
        .orientation_windows
        .iter()
        .map(|w| {
            let q = w.target;
            json!({
                "name": w.name,
                "start_time": node_time(w.start),
                "end_time": node_time(w.end),
                "max_angle_deg": w.max_angle.to_degrees(),
                "target": [q.i, q.j, q.k, q.w],
            })
        })
        .collect();
    let waypoints: Vec<Value> = problem
        .waypoints
        .iter()
        .zip(&report.verification.waypoints)
        .map(|(w, check)| {
            json!({
                "name": w.name,
                "node": w.node,
                "time": check.time,
                "position": xyz(&w.position),
                "tolerance": w.tolerance,
                "position_error": check.position_error,
                "passed": check.passed,
            })
        })
        .collect();
    let node_ee: Vec<f64> = dense
        .node_q
        .iter()
        .flat_map(|q| {
            let p = Frames::new(chain, q).ee.translation.vector;
            [p.x, p.y, p.z]
        })
        .collect();
    json!({
        "format": FORMAT,
        "run": run(report),
        "checks": checks(report),
        "waypoints": waypoints,
        "joints": joints(problem),
        "capsules": problem.capsules.iter().map(|c| json!({
            "name": c.name,
            "from": keypoint_name(chain, c.from),
            "to": keypoint_name(chain, c.to),
            "radius": c.radius,
        })).collect::<Vec<_>>(),
        "obstacles": obstacles,
        "windows": windows,
        "floor": problem.floor,
        "workspace": problem.workspace.map(|w| json!({ "min": xyz(&w.min), "max": xyz(&w.max) })),
        "self_collision": (!problem.self_collision.is_empty()).then(|| json!({
            "pairs": problem.self_collision.len(),
            "margin": problem.self_collision_margin,
        })),
        "extent": { "center": xyz(&extent.center), "radius": extent.radius },
        "nodes": { "time": encode::f64s(&dense.node_time), "ee": encode::f32s(&node_ee) },
        "mesh_links": meshes.links.iter().map(|&l| chain.links()[l].name.clone()).collect::<Vec<_>>(),
        "meshes": meshes.meshes.iter().map(|m| m.to_json()).collect::<Vec<_>>(),
        "notes": notes(dense.time.len(), meshes),
        "frames": samples.to_json(),
    })
}

/// What the page leaves out, to say so on it.
fn notes(samples: usize, meshes: &MeshSet) -> Vec<String> {
    let mut notes = meshes.notes.clone();
    let kept = frames::frame_indices(samples).len();
    if kept < samples {
        notes.push(format!(
            "the page holds {kept} of trajectory.csv's {samples} samples (at most {})",
            frames::MAX_FRAMES
        ));
    }
    notes
}

fn run(report: &Report) -> Value {
    let solution = report.solution;
    let v = report.verification;
    json!({
        "problem": report.problem.name,
        "problem_file": report.problem_file.display().to_string(),
        "robot_model": report.robot_model.display().to_string(),
        "overrides": report.overrides,
        "trajopt_version": env!("CARGO_PKG_VERSION"),
        "status": solution.status.code(),
        "status_message": solution.status.message(),
        "converged": solution.converged(),
        "verified": solution.converged() && v.passed,
        "final_time": v.final_time,
        "iterations": solution.iterations.len(),
    })
}

/// Every check of summary.json with the unit of its value.
fn checks(report: &Report) -> Vec<Value> {
    let joint = joint_units(&report.problem.chain);
    report
        .verification
        .checks
        .iter()
        .map(|c| {
            let name = c.name.as_str();
            let unit = match name.split_once(':').map_or(name, |(kind, _)| kind) {
                "joint_limit" => joint.0.to_string(),
                "velocity" | "start_at_rest" | "end_at_rest" => format!("{}/s", joint.0),
                "torque" => joint.1.to_string(),
                "time_bounds" => "s".into(),
                "floor" | "workspace" | "obstacle" | "self_collision" => "m".into(),
                "orientation" => "°".into(),
                _ => String::new(),
            };
            json!({ "name": c.name, "value": c.value, "limit": c.limit, "passed": c.passed, "unit": unit })
        })
        .collect()
}

/// Units of joint positions and of efforts: by the chain's joint kinds.
fn joint_units(chain: &Chain) -> (&'static str, &'static str) {
    let prismatic = chain
        .joints()
        .iter()
        .filter(|j| j.kind == JointKind::Prismatic)
        .count();
    match prismatic {
        0 => ("rad", "N·m"),
        p if p == chain.dof() => ("m", "N"),
        _ => ("rad or m", "N·m or N"),
    }
}

fn joints(problem: &Problem) -> Vec<Value> {
    problem
        .chain
        .joints()
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            json!({
                "name": joint.name,
                "kind": joint.kind.as_str(),
                "qd_max": problem.limits.qd_max.get(j),
                "tau_max": problem.limits.tau_max.get(j),
            })
        })
        .collect()
}

/// The name a capsule end is given in the problem file.
fn keypoint_name(chain: &Chain, k: Keypoint) -> String {
    match k {
        Keypoint::Base => "base".into(),
        Keypoint::Joint(i) => chain
            .joints()
            .get(i)
            .map_or_else(|| format!("joint{i}"), |j| j.name.clone()),
        Keypoint::Ee => "ee".into(),
        Keypoint::Link { link, .. } => chain
            .links()
            .get(link)
            .map_or_else(|| format!("link{link}"), |l| l.name.clone()),
    }
}

/// The box around everything drawn but unbounded shapes: the base, the capsules over the whole
/// motion, the waypoints with their tolerances and the bounded obstacles; as a centre and the
/// radius of the sphere through its corners (at least 5 cm).
pub fn extent(problem: &Problem, samples: &Samples) -> Extent {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    let mut add = |p: &Vector3<f64>, r: f64| {
        if p.iter().all(|x| x.is_finite()) && r.is_finite() {
            lo = lo.inf(&p.add_scalar(-r));
            hi = hi.sup(&p.add_scalar(r));
        }
    };
    add(&Vector3::zeros(), 0.0);
    let nc = problem.capsules.len();
    for i in 0..samples.time.len() {
        for (c, capsule) in problem.capsules.iter().enumerate() {
            for end in samples.capsule(i, c, nc) {
                add(&end, capsule.radius);
            }
        }
        add(
            &Vector3::from_column_slice(&samples.ee[3 * i..3 * i + 3]),
            0.0,
        );
    }
    for w in &problem.waypoints {
        add(&w.position, w.tolerance);
    }
    for o in &problem.obstacles {
        if let Some(b) = o.shape.bounds() {
            add(&b.lo, 0.0);
            add(&b.hi, 0.0);
        }
    }
    Extent {
        center: (lo + hi) / 2.0,
        radius: ((hi - lo).norm() / 2.0).max(0.05),
    }
}
