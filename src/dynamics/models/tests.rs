//! Both models through the trait: every derivative against central differences, forward
//! dynamics inverting inverse dynamics, the time-scaling split against the slowed motion itself,
//! and a payload against the kinematics of a point mass.

use std::path::Path;

use nalgebra::{DMatrix, DVector, Vector3};

use super::*;
use crate::dynamics::Model;
use crate::kinematics::{Chain, Frames, point_jacobian};
use crate::testing::{assert_close, assert_matrix_close, jacobian};

/// The FR3 v2 of `robots/`, its chain to the flange.
fn fr3v2() -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/fr3v2.xml");
    let (robot, physics) = crate::model::load_with_physics(&path).expect("the FR3 v2 model");
    let chain = Chain::from_model(&robot, Some("fr3v2_link8")).expect("its chain");
    Model::new(&robot, &physics, &chain).expect("its dynamics")
}

fn rigid(payload: Option<(f64, Vector3<f64>)>) -> Dynamics {
    let mut model = fr3v2();
    if let Some((mass, com)) = payload {
        model = model.with_payload(mass, com);
    }
    let home = [0.0, 0.0, 0.0, -1.57, 0.0, 1.57, -0.78];
    Dynamics::RigidBody(Box::new(RigidBody::new(model, &home)))
}

fn diagonal() -> Dynamics {
    Dynamics::Diagonal(Diagonal::new(vec![0.1, 0.08, 0.07, 0.06, 0.03, 0.02, 0.01]))
}

/// A seeded state (q, q̇, q̈) of 7 joints.
fn state(seed: f64) -> [Vec<f64>; 3] {
    let f = |k: f64, scale: f64| -> Vec<f64> {
        (0..7)
            .map(|i| scale * ((i as f64 + 1.0) * k * seed).sin())
            .collect()
    };
    [f(1.3, 1.2), f(2.1, 1.5), f(0.7, 4.0)]
}

fn torque(model: &Dynamics, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let mut tau = vec![0.0; model.dof()];
    model.torque(&mut model.data(), q, qd, qdd, &mut tau);
    tau
}

#[test]
fn torque_derivatives_match_central_differences() {
    for model in [
        diagonal(),
        rigid(None),
        rigid(Some((1.2, Vector3::new(0.02, -0.01, 0.08)))),
    ] {
        let mut data = model.data();
        let mut out = TorqueDerivatives::zeros(7);
        for seed in [0.4, 1.1] {
            let [q, qd, qdd] = state(seed);
            model.torque_derivatives(&mut data, &q, &qd, &qdd, &mut out);
            let what = model.name();
            assert_eq!(out.tau, torque(&model, &q, &qd, &qdd), "{what}: τ");
            let dq = jacobian(|x| torque(&model, x, &qd, &qdd), &q, 1e-6);
            let dqd = jacobian(|x| torque(&model, &q, x, &qdd), &qd, 1e-6);
            let dqdd = jacobian(|x| torque(&model, &q, &qd, x), &qdd, 1e-6);
            assert_matrix_close(&out.dq, &dq, 1e-6, 1e-7, &format!("{what}: ∂τ/∂q"));
            assert_matrix_close(&out.dqd, &dqd, 1e-6, 1e-7, &format!("{what}: ∂τ/∂q̇"));
            assert_matrix_close(&out.dqdd, &dqdd, 1e-6, 1e-7, &format!("{what}: ∂τ/∂q̈"));
        }
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    for model in [diagonal(), rigid(Some((0.8, Vector3::new(0.0, 0.0, 0.1))))] {
        let mut data = model.data();
        let [q, qd, qdd] = state(0.9);
        let tau = torque(&model, &q, &qd, &qdd);
        let mut back = vec![0.0; 7];
        model
            .acceleration(&mut data, &q, &qd, &tau, &mut back)
            .expect("regular");
        for j in 0..7 {
            assert_close(back[j], qdd[j], 1e-10, 1e-10, || {
                format!("{} q̈ {j}", model.name())
            });
        }
    }
}

/// The split A/α² + B/α + G is the torque of the same path run α times slower.
#[test]
fn the_time_scaling_split_is_the_slowed_motion() {
    for model in [diagonal(), rigid(None)] {
        let mut data = model.data();
        let [q, qd, qdd] = state(1.7);
        let mut split = TimeScaling::zeros(7);
        model.time_scaling(&mut data, &q, &qd, &qdd, &mut split);
        for alpha in [1.0, 1.7, 6.0] {
            let slow_qd: Vec<f64> = qd.iter().map(|v| v / alpha).collect();
            let slow_qdd: Vec<f64> = qdd.iter().map(|a| a / (alpha * alpha)).collect();
            let direct = torque(&model, &q, &slow_qd, &slow_qdd);
            for (j, direct) in direct.iter().enumerate() {
                let scaled = split.inertial[j] / (alpha * alpha)
                    + split.viscous[j] / alpha
                    + split.static_[j];
                assert_close(scaled, *direct, 1e-12, 1e-12, || {
                    format!("{} joint {j} at α = {alpha}", model.name())
                });
            }
        }
        if model.diagonal().is_some() {
            assert!(
                split
                    .static_
                    .iter()
                    .chain(&split.viscous)
                    .all(|v| *v == 0.0)
            );
        }
    }
}

#[test]
fn the_first_positive_root_is_found() {
    // (x − 1)(x − 3) = x² − 4x + 3; (x + 1)(x − 2) = x² − x − 2; 2x − 4; no root.
    assert!((first_root(1.0, -4.0, 3.0) - 1.0).abs() < 1e-15);
    assert!((first_root(1.0, -1.0, -2.0) - 2.0).abs() < 1e-15);
    assert!((first_root(0.0, 2.0, -4.0) - 2.0).abs() < 1e-15);
    assert_eq!(first_root(1.0, 0.0, 1.0), f64::INFINITY);
    assert_eq!(first_root(1.0, 3.0, 2.0), f64::INFINITY);
}

/// The least slowdown puts the slowed torque exactly at the limit, and gravity over a limit is
/// out of reach.
#[test]
fn the_least_slowdown_meets_the_limit() {
    let split = TimeScaling {
        inertial: vec![8.0, -2.0],
        viscous: vec![1.0, 0.5],
        static_: vec![3.0, -1.0],
    };
    let alpha = split.least_slowdown(&[5.0, 5.0]).expect("reachable");
    let slowed = |j: usize| {
        split.inertial[j] / (alpha * alpha) + split.viscous[j] / alpha + split.static_[j]
    };
    assert_close(slowed(0), 5.0, 1e-12, 1e-12, || {
        "joint 0 at the limit".into()
    });
    assert!(slowed(1).abs() < 5.0);
    assert_eq!(split.least_slowdown(&[2.5, 5.0]), Err(0));
}

/// A point mass m at p(q) adds m Jₚᵀ Jₚ to M and Jₚᵀ (−m g) to the torques that hold the arm.
#[test]
fn a_payload_is_a_point_mass_at_the_end_effector() {
    let (mass, com) = (1.5, Vector3::new(0.03, -0.02, 0.11));
    let (bare, loaded) = (rigid(None), rigid(Some((mass, com))));
    let Dynamics::RigidBody(body) = &bare else {
        unreachable!()
    };
    let chain = body.model().chain().clone();
    let gravity = *body.model().gravity();
    let [q, ..] = state(0.6);
    let frames = Frames::new(&chain, &q);
    let p = frames.ee * nalgebra::Point3::from(com);
    let jp = point_jacobian(&frames, 7, &p.coords);
    let mut split = [TimeScaling::zeros(7), TimeScaling::zeros(7)];
    let mut deriv = [TorqueDerivatives::zeros(7), TorqueDerivatives::zeros(7)];
    let zero = vec![0.0; 7];
    for (i, model) in [&bare, &loaded].into_iter().enumerate() {
        let mut data = model.data();
        model.time_scaling(&mut data, &q, &zero, &zero, &mut split[i]);
        model.torque_derivatives(&mut data, &q, &zero, &zero, &mut deriv[i]);
    }
    let holding = jp.transpose() * (-mass * gravity);
    let added_mass: DMatrix<f64> = mass * jp.transpose() * &jp;
    for j in 0..7 {
        let added = split[1].static_[j] - split[0].static_[j];
        assert_close(added, holding[j], 1e-12, 1e-12, || {
            format!("g of joint {j}")
        });
    }
    let mass_change = &deriv[1].dqdd - &deriv[0].dqdd;
    assert_matrix_close(&mass_change, &added_mass, 1e-12, 1e-12, "M of the payload");
    assert!(DVector::from_vec(split[1].static_.clone()).amax() > 1.0);
}
