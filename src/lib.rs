//! trajopt: time-optimal, constraint-satisfying trajectories for robot arms.
//!
//! The pipeline, one module per stage: [`model`] (MJCF/URDF ⇒ kinematic tree) →
//! [`kinematics`] (screw axes, PoE forward kinematics, Jacobians) and [`dynamics`] (inverse and
//! forward rigid-body dynamics with analytic derivatives) → [`problem`] (TOML ⇒ resolved
//! problem) → [`scp`] (successive convexification) → [`verify`] (dense rollout and checks) →
//! [`output`] (CSV, JSON, MCAP, SVG). Beside them, [`geometry`] (closest points of segments,
//! bounding boxes, the obstacle shapes with their signed distances, enclosing-capsule fits)
//! imports nothing of the crate; everything from [`kinematics`] on uses it.
//!
//! ```
//! use std::path::Path;
//! use trajopt::{kinematics, model};
//!
//! // The FR3 v2 at q = 0: the flange 0.926 m up, 0.088 m forward, pointing down.
//! let robot = model::load(Path::new("robots/fr3v2.xml"))?;
//! let chain = kinematics::Chain::from_model(&robot, Some("fr3v2_link8"))?;
//! let flange = kinematics::fk(&chain, &[0.0; 7]);
//! assert!((flange.translation.vector - nalgebra::Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-12);
//!
//! // The whole job: read a problem, solve it, check the dense rollout.
//! let (problem, settings) = trajopt::problem::load(Path::new("problems/ur5e_pick_place.toml"))?;
//! let solution = trajopt::scp::solve(&problem, &settings, &mut |_| {});
//! let dense = trajopt::verify::rollout(&problem, &solution.nodes);
//! assert!(solution.converged() && trajopt::verify::verify(&problem, &solution.nodes, &dense).passed);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod diagnostic;
pub mod dynamics;
pub mod geometry;
pub mod input;
pub mod kinematics;
pub mod model;
pub mod output;
pub mod parallel;
pub mod planning;
pub mod problem;
pub mod scp;
pub mod tasks;
#[cfg(test)]
pub(crate) mod testing;
pub mod verify;
