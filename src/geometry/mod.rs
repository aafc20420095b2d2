//! Computational geometry: closest points of segments, axis-aligned bounding boxes, the solid
//! shapes of obstacles with the solver's signed distances and their gradients, and enclosing
//! capsules fitted to primitive shapes and point clouds.
//!
//! Pure functions of nalgebra values: nothing here imports the rest of the crate, so every
//! stage from [`crate::kinematics`] on can use it. The verifier keeps its own, independent
//! distance functions (`verify/checks.rs`) on purpose: it re-checks this code's answers.

pub mod aabb;
pub mod capsule_fit;
mod golden;
pub mod segment;
pub mod shape;

pub use aabb::Aabb;
pub use capsule_fit::{fit_box, fit_cylinder, fit_ellipsoid, fit_points};
pub(crate) use golden::{golden_minimum, golden_section};
pub use segment::{closest_parameter, closest_segment_parameters, point_at, segment_distance};
pub use shape::{
    Away, Capsule, Cuboid, Cylinder, HalfSpace, Nearest, Shape, Solid, Sphere,
    segment_shape_distance, segment_shape_signed_distance,
};
