//! Kinematics of a serial chain in Product-of-Exponentials (PoE) form:
//! `T_ee(q) = exp(ξ₁q₁) ⋯ exp(ξₙqₙ) · T_home`, twists ξ = [v; ω] in the space frame.
//!
//! [`Chain`] is derived once from a [`crate::model::RobotModel`] and never changes; functions take
//! it and a configuration (`fk(&chain, q)`), in the manner of Pinocchio's Model/Data split.

pub mod adjacency;
mod chain;
mod fk;
mod jacobian;
pub mod link_capsules;
mod link_meshes;
pub mod se3;
pub mod so3;

pub use adjacency::{
    SelectedPairs, Skip, links_adjacent, non_adjacent_pairs, self_collision_pairs,
};
pub use chain::{Chain, ChainJoint, ChainLink};
pub use fk::{Frames, fk, self_test, tree_fk, tree_fk_ee};
pub use jacobian::{angular_jacobian, point_jacobian, point_jacobian_column, space_jacobian};
pub use link_capsules::{
    CAPSULE_HINT, LinkCapsuleGeom, capsule_gap, link_capsules, link_capsules_lenient,
    primitive_capsule,
};
pub use link_meshes::{LinkMesh, link_meshes};

pub mod ik;
#[cfg(test)]
pub(crate) mod test_chain;
