//! The answer in the problem's terms: joint values, velocities and torques at the nodes of the
//! time grid. The solver produces it; the verifier and the outputs read it.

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
    /// Joint torques per node; torque is linear in time between nodes (first-order hold).
    pub tau: Vec<Vec<f64>>,
}
