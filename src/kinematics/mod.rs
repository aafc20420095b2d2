//! Kinematics of a serial chain in Product-of-Exponentials (PoE) form:
//! `T_ee(q) = exp(ξ₁q₁) ⋯ exp(ξₙqₙ) · T_home`, twists ξ = [v; ω] in the space frame.
//!
//! [`Chain`] is derived once from a [`crate::model::RobotModel`] and never changes; functions take
//! it and a configuration (`fk(&chain, q)`), in the manner of Pinocchio's Model/Data split.

pub mod capsules;
mod chain;
mod fk;
mod jacobian;
pub mod se3;
pub mod so3;

pub use capsules::{LinkCapsuleGeom, link_capsules};
pub use chain::{Chain, ChainJoint, ChainLink};
pub use fk::{Frames, fk, self_test, tree_fk, tree_fk_ee};
pub use jacobian::{angular_jacobian, point_jacobian, point_jacobian_column, space_jacobian};

/// The geometry that lived here before [`crate::geometry`], kept so older paths compile.
pub use crate::geometry;

pub mod ik;
#[cfg(test)]
pub(crate) mod test_chain;
