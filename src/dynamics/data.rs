//! [`Data`]: the workspace the algorithms fill (Pinocchio's `Data`). Sized once for a model;
//! no algorithm allocates.

use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

use super::model::Model;
use super::spatial::{inertia_matrix, join};
use crate::kinematics::Frames;

/// Results and intermediate quantities of the dynamics algorithms, world frame, per joint.
#[derive(Clone, Debug)]
pub struct Data {
    /// τ (N·m, N) of the last [`super::rnea`] or [`super::rnea_derivatives`].
    pub tau: DVector<f64>,
    /// g(q), the torques that hold the chain still against gravity.
    pub gravity: DVector<f64>,
    /// M(q), armature included.
    pub mass_matrix: DMatrix<f64>,
    /// ∂τ/∂q (row: torque, column: joint).
    pub dtau_dq: DMatrix<f64>,
    /// ∂τ/∂q̇, damping included.
    pub dtau_dqd: DMatrix<f64>,
    /// q̈ of the last [`super::aba`].
    pub qdd: DVector<f64>,
    pub(super) frames: Frames,
    /// Sᵢ: the joint's twist (its motion subspace).
    pub(super) s: Vec<Vector6<f64>>,
    /// Iᵢ: the spatial inertia of the body joint i moves.
    pub(super) inertia: Vec<Matrix6<f64>>,
    /// vᵢ: the body's spatial velocity.
    pub(super) v: Vec<Vector6<f64>>,
    /// aᵢ: its spatial acceleration, gravity included as an upward acceleration of the base.
    pub(super) a: Vec<Vector6<f64>>,
    /// uᵢ = Sᵢ × vᵢ₋₁ (so that Ṡᵢ = −uᵢ).
    pub(super) u: Vec<Vector6<f64>>,
    /// Fᵢ: the force joint i transmits (the body's and everything beyond).
    pub(super) force: Vec<Vector6<f64>>,
    /// Iᶜᵢ: the composite inertia of the bodies i..n.
    pub(super) composite: Vec<Matrix6<f64>>,
    /// Bᶜᵢ: the composite Coriolis matrix of the bodies i..n.
    pub(super) coriolis: Vec<Matrix6<f64>>,
    /// rⱼ = Iᶜⱼ Sⱼ and pⱼ = Bᶜⱼᵀ Sⱼ, the rows of the derivatives on and below the diagonal.
    pub(super) r: Vec<Vector6<f64>>,
    pub(super) p: Vec<Vector6<f64>>,
    /// ABA: articulated inertias, bias forces, Uᵢ = Iᴬᵢ Sᵢ, Dᵢ, uᵢ.
    pub(super) articulated: Vec<Matrix6<f64>>,
    pub(super) bias: Vec<Vector6<f64>>,
    pub(super) big_u: Vec<Vector6<f64>>,
    pub(super) d: Vec<f64>,
    pub(super) small_u: Vec<f64>,
}

impl Data {
    /// A workspace for `model`.
    pub fn new(model: &Model) -> Data {
        let n = model.dof();
        let zero6 = vec![Vector6::zeros(); n];
        let zero66 = vec![Matrix6::zeros(); n];
        Data {
            tau: DVector::zeros(n),
            gravity: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            dtau_dq: DMatrix::zeros(n, n),
            dtau_dqd: DMatrix::zeros(n, n),
            qdd: DVector::zeros(n),
            frames: Frames::unevaluated(model.chain()),
            s: zero6.clone(),
            inertia: zero66.clone(),
            v: zero6.clone(),
            a: zero6.clone(),
            u: zero6.clone(),
            force: zero6.clone(),
            composite: zero66.clone(),
            coriolis: zero66.clone(),
            r: zero6.clone(),
            p: zero6.clone(),
            articulated: zero66,
            bias: zero6.clone(),
            big_u: zero6,
            d: vec![0.0; n],
            small_u: vec![0.0; n],
        }
    }

    /// The configuration-dependent quantities at `q`: every joint's twist Sᵢ and the spatial
    /// inertia Iᵢ of the body it moves, placed by the PoE prefix Π_{j ≤ i} exp(ξⱼ qⱼ).
    pub(super) fn place(&mut self, model: &Model, q: &[f64]) {
        let n = model.dof();
        debug_assert_eq!(q.len(), n, "one joint value per chain joint");
        self.frames.update(model.chain(), q, n);
        for (i, body) in model.bodies().iter().enumerate().take(n) {
            self.s[i] = self.frames.twists[i];
            let pose = &self.frames.prefix[i + 1];
            let r = pose.rotation.to_rotation_matrix().into_inner();
            let com = r * body.com + pose.translation.vector;
            self.inertia[i] = inertia_matrix(body.mass, &com, &(r * body.inertia * r.transpose()));
        }
    }

    /// The composite inertias Iᶜᵢ = Σ_{k ≥ i} Iₖ of the placed bodies.
    pub(super) fn composites(&mut self) {
        let n = self.s.len();
        for i in (0..n).rev() {
            self.composite[i] = self.inertia[i];
            if i + 1 < n {
                let next = self.composite[i + 1];
                self.composite[i] += next;
            }
        }
    }
}

/// The base's spatial acceleration that stands for gravity: [−g; 0].
pub(super) fn base_acceleration(model: &Model) -> Vector6<f64> {
    join(&(-model.gravity()), &nalgebra::Vector3::zeros())
}
