//! Rigid-body dynamics of a serial chain: inverse dynamics with its analytic derivatives, the
//! mass matrix, gravity, and forward dynamics.
//!
//! τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + damping ∘ q̇, with the joints' armature in M (MuJoCo's
//! convention). As in Pinocchio, a [`Model`] (built once from a kinematic
//! [`crate::kinematics::Chain`] and the robot file's inertials, see [`Model::new`]) is
//! immutable, and the algorithms write into a reusable [`Data`] without allocating:
//!
//! | function | computes | into |
//! |---|---|---|
//! | [`rnea`] | τ(q, q̇, q̈) | `data.tau` |
//! | [`gravity`] | g(q) | `data.gravity` |
//! | [`crba`] | M(q) | `data.mass_matrix` |
//! | [`rnea_derivatives`] | τ, M = ∂τ/∂q̈, g, ∂τ/∂q, ∂τ/∂q̇ | `data.tau`, `…` |
//! | [`aba`] | q̈(q, q̇, τ) | `data.qdd` |
//!
//! Above them, [`models`] are what the solver and the verifier use: one trait,
//! [`DynamicsModel`], with the rigid-body model ([`RigidBody`], these algorithms) and the
//! diagonal stand-in ([`Diagonal`], τ = inertia ∘ q̈) behind it.
//!
//! Conventions: values in chain order (root to end-effector), radians and metres; q is
//! MuJoCo's `qpos` (see [`crate::kinematics`]). Every quantity is in the world frame at the
//! world origin, built on the chain's PoE form: joint i's motion subspace is its world twist
//! Sᵢ(q) = Ad(Π_{j<i} exp(ξⱼqⱼ)) ξᵢ, the body it moves is placed by Π_{j≤i} exp(ξⱼqⱼ), and
//! spatial vectors are [linear; angular] (see [`spatial`]). Not modelled: joint friction
//! (MuJoCo's `frictionloss`), joint springs (`stiffness`), gravity compensation (`gravcomp`),
//! contacts and limits.

mod aba;
mod crba;
mod data;
mod derivatives;
mod model;
pub mod models;
mod rnea;
pub mod spatial;

pub use aba::{Singular, aba};
pub use crba::crba;
pub use data::Data;
pub use derivatives::rnea_derivatives;
pub use model::{BodyInertia, Model};
pub use models::{
    Diagonal, Dynamics, DynamicsData, DynamicsModel, RigidBody, TimeScaling, TorqueDerivatives,
};
pub use rnea::{gravity, rnea};

#[cfg(test)]
mod tests;
