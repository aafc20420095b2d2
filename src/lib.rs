//! trajopt: time-optimal, constraint-satisfying trajectories for robot arms.
//!
//! The pipeline, one module per stage: [`model`] (MJCF/URDF ⇒ kinematic tree) →
//! [`kinematics`] (screw axes, PoE forward kinematics, Jacobians).

pub mod kinematics;
pub mod model;
