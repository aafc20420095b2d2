//! trajopt: time-optimal, constraint-satisfying trajectories for robot arms.
//!
//! The pipeline, one module per stage: [`model`] (MJCF/URDF ⇒ kinematic tree) →
//! [`kinematics`] (screw axes, PoE forward kinematics, Jacobians) → [`problem`] (TOML ⇒ resolved
//! problem) → [`scp`] (successive convexification) → [`verify`] (dense rollout and checks) →
//! [`output`] (CSV, JSON).

pub mod kinematics;
pub mod model;
pub mod output;
pub mod problem;
pub mod scp;
pub mod verify;
