//! Successive convexification: the penalised-trust-region (PTR) loop with continuous-time
//! constraint satisfaction (CTCS), convex subproblems solved by Clarabel.

mod settings;
mod status;

pub use settings::ScpSettings;
pub use status::{IterationRecord, NodeTrajectory, ScpStatus, Solution};
mod constraints;
mod interval;
mod layout;
mod quadrature;
