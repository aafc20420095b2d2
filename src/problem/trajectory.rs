//! The answer in the problem's terms: joint values, velocities, accelerations and torques at the
//! nodes of the time grid. The solver produces it; the verifier and the outputs read it.

/// The trajectory at the nodes: the solver's answer.
#[derive(Clone, Debug)]
pub struct NodeTrajectory {
    /// Node times (s), `time[0] = 0`.
    pub time: Vec<f64>,
    /// Interval durations (s), N − 1 of them.
    pub durations: Vec<f64>,
    /// Joint values per node.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities per node.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations per node: the motion between nodes has q̈ linear in time
    /// (first-order hold), so q is a cubic.
    pub qdd: Vec<Vec<f64>>,
    /// Joint torques per node, the dynamics model's τ = ID(q, q̇, q̈) (between nodes, the
    /// model's torque of the motion: linear in time only for the diagonal model).
    pub tau: Vec<Vec<f64>>,
}
