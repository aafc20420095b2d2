//! Joint-space dynamics models: what the solver and the verifier ask of a robot's dynamics, one
//! file per model behind one trait, [`DynamicsModel`], dispatched through the enum [`Dynamics`]
//! (as the path constraints are through theirs).
//!
//! A model gives the torque that makes a motion, τ = ID(q, q̇, q̈) (inverse dynamics, with its
//! derivatives for the solver's linearisation), and the motion a torque makes,
//! q̈ = FD(q, q̇, τ) (forward dynamics, for the verifier's replay):
//!
//! | model | τ = ID(q, q̇, q̈) | file |
//! |---|---|---|
//! | `diagonal` | inertia ∘ q̈ (a stand-in: no coupling, no gravity) | `diagonal.rs` |
//! | `rigid_body` | M(q) q̈ + C(q, q̇) q̇ + g(q) + damping ∘ q̇, from the robot file | `rigid_body.rs` |
//!
//! Every model also answers what time scaling does to its torques ([`TimeScaling`]: the same
//! path run α times slower needs τ(α) = A/α² + B/α + G), and names a nominal inertia per
//! joint, the scale in which the solver measures accelerations (see `scp::layout`).
//!
//! As for the rigid-body algorithms, a model is immutable and writes into a reusable
//! [`DynamicsData`] (from [`Dynamics::data`]), one per thread.

mod diagonal;
mod rigid_body;

use nalgebra::DMatrix;

pub use diagonal::Diagonal;
pub use rigid_body::RigidBody;

use super::{Data, Singular};

/// One joint-space dynamics model. Values are in chain order, SI units (N·m or N for torques).
pub trait DynamicsModel {
    /// Number of joints.
    fn dof(&self) -> usize;

    /// Per joint, an inertia (kg·m² or kg) typical of the joint: the diagonal model's own, the
    /// mass matrix's diagonal at a nominal configuration for the rigid body. The solver measures
    /// accelerations as s ∘ q̈, in torque units.
    fn nominal_inertia(&self) -> &[f64];

    /// `Some(inertia)` when τ = inertia ∘ q̈ exactly, whatever q and q̇: the torque is then a
    /// fixed multiple of the acceleration, and limits on it are limits on the acceleration.
    /// Default: not so.
    fn diagonal(&self) -> Option<&[f64]> {
        None
    }

    /// τ = ID(q, q̇, q̈) into `tau`.
    fn torque(&self, data: &mut DynamicsData, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);

    /// τ and its partial derivatives ∂τ/∂q, ∂τ/∂q̇, ∂τ/∂q̈ into `out`.
    fn torque_derivatives(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TorqueDerivatives,
    );

    /// The torque of the motion (q, q̇, q̈) split by how it scales when the same path is run α
    /// times slower (q̇ → q̇/α, q̈ → q̈/α²), into `out`.
    fn time_scaling(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TimeScaling,
    );

    /// q̈ = FD(q, q̇, τ) into `qdd`; `Err` when the mass matrix is singular at q.
    fn acceleration(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), Singular>;
}

/// τ with its partial derivatives, row i the torque of joint i, column j joint j.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueDerivatives {
    pub tau: Vec<f64>,
    pub dq: DMatrix<f64>,
    pub dqd: DMatrix<f64>,
    /// ∂τ/∂q̈: the mass matrix.
    pub dqdd: DMatrix<f64>,
}

impl TorqueDerivatives {
    pub fn zeros(n: usize) -> Self {
        TorqueDerivatives {
            tau: vec![0.0; n],
            dq: DMatrix::zeros(n, n),
            dqd: DMatrix::zeros(n, n),
            dqdd: DMatrix::zeros(n, n),
        }
    }
}

/// The torque of a motion split by its time scaling: run α times slower (q̇/α, q̈/α²), the same
/// path needs τ(α) = `inertial`/α² + `viscous`/α + `static_`, per joint. α = 1 is the motion
/// itself; α → ∞ leaves `static_`, the torque that holds the configuration still.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeScaling {
    /// M(q) q̈ + C(q, q̇) q̇ (A).
    pub inertial: Vec<f64>,
    /// damping ∘ q̇ (B).
    pub viscous: Vec<f64>,
    /// g(q) (G).
    pub static_: Vec<f64>,
}

impl TimeScaling {
    pub fn zeros(n: usize) -> Self {
        TimeScaling {
            inertial: vec![0.0; n],
            viscous: vec![0.0; n],
            static_: vec![0.0; n],
        }
    }

    /// The least α ≥ 0 such that this motion run α′ times slower keeps every joint within
    /// ±`tau_max` for every α′ ≥ α: per joint, A x² + B x + G = ±τ_max first crosses at x* > 0
    /// (x = 1/α), so α ≥ 1/x*. `Err(j)` when gravity alone, |G_j| ≥ τ_max_j, puts joint j out
    /// of reach however slowly the motion runs.
    pub fn least_slowdown(&self, tau_max: &[f64]) -> Result<f64, usize> {
        let mut alpha: f64 = 0.0;
        for (j, &limit) in tau_max.iter().enumerate() {
            let (a, b, g) = (self.inertial[j], self.viscous[j], self.static_[j]);
            if g.abs() >= limit {
                return Err(j);
            }
            let x = first_root(a, b, g - limit).min(first_root(a, b, g + limit));
            alpha = alpha.max(1.0 / x);
        }
        Ok(alpha)
    }
}

/// The smallest x > 0 with a x² + b x + c = 0 (∞ if there is none), for c ≠ 0.
fn first_root(a: f64, b: f64, c: f64) -> f64 {
    let roots = if a == 0.0 {
        [-c / b, f64::NAN]
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return f64::INFINITY;
        }
        // The numerically stable pair.
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        [q / a, c / q]
    };
    roots
        .into_iter()
        .filter(|x| *x > 0.0)
        .fold(f64::INFINITY, f64::min)
}

/// The workspace a model evaluates in (the rigid body's [`Data`], made on first use; the
/// diagonal model needs none). Get one from [`Dynamics::data`].
#[derive(Clone, Debug, Default)]
pub struct DynamicsData {
    rigid: Option<Data>,
}

/// A dynamics model of any kind.
#[derive(Clone, Debug)]
pub enum Dynamics {
    Diagonal(Diagonal),
    /// Boxed: the model is far larger than the diagonal one's inertia vector.
    RigidBody(Box<RigidBody>),
}

/// `$body` with `$m` bound to the model inside a [`Dynamics`].
macro_rules! each_model {
    ($dynamics:expr, $m:ident => $body:expr) => {
        match $dynamics {
            Dynamics::Diagonal($m) => $body,
            Dynamics::RigidBody($m) => $body,
        }
    };
}

impl Dynamics {
    /// A workspace for this model.
    pub fn data(&self) -> DynamicsData {
        DynamicsData::default()
    }

    /// The model's name as the problem file writes it: `diagonal` or `rigid_body`.
    pub fn name(&self) -> &'static str {
        match self {
            Dynamics::Diagonal(_) => "diagonal",
            Dynamics::RigidBody(_) => "rigid_body",
        }
    }
}

/// Forwards every method, the defaults included, so that a model's own answer is the one taken.
#[deny(clippy::missing_trait_methods)]
impl DynamicsModel for Dynamics {
    fn dof(&self) -> usize {
        each_model!(self, m => m.dof())
    }

    fn nominal_inertia(&self) -> &[f64] {
        each_model!(self, m => m.nominal_inertia())
    }

    fn diagonal(&self) -> Option<&[f64]> {
        each_model!(self, m => m.diagonal())
    }

    fn torque(&self, data: &mut DynamicsData, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        each_model!(self, m => m.torque(data, q, qd, qdd, tau))
    }

    fn torque_derivatives(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TorqueDerivatives,
    ) {
        each_model!(self, m => m.torque_derivatives(data, q, qd, qdd, out))
    }

    fn time_scaling(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut TimeScaling,
    ) {
        each_model!(self, m => m.time_scaling(data, q, qd, qdd, out))
    }

    fn acceleration(
        &self,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), Singular> {
        each_model!(self, m => m.acceleration(data, q, qd, tau, qdd))
    }
}

#[cfg(test)]
mod tests;
