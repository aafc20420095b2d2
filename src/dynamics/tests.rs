//! The algorithms against central differences, energy and power balances, and each other, on a
//! hand-built arm with skewed axes, offset anchors, `ref`s, a slide, two joints in one body, a
//! welded tip and an off-chain finger.

use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3,
};

use super::*;
use crate::kinematics::{Chain, test_chain};
use crate::model::{Body, Inertial, Physics, RobotModel};
use crate::testing::{assert_matrix_close, jacobian};

/// A generic inertial: mass `m`, centre `c` in a turned frame, a full inertia tensor.
fn inertial(m: f64, c: [f64; 3], turn: f64) -> Inertial {
    let d = Matrix3::new(
        0.02, 0.003, -0.001, 0.003, 0.015, 0.002, -0.001, 0.002, 0.01,
    );
    Inertial {
        mass: m,
        frame: Isometry3::from_parts(
            Translation3::new(c[0], c[1], c[2]),
            UnitQuaternion::from_euler_angles(turn, -0.5 * turn, 0.3),
        ),
        inertia: d * m,
    }
}

/// The test arm with masses everywhere, armature and damping on some joints, and a finger off
/// the chain (its joint welded at its `ref`).
fn arm() -> (RobotModel, Chain) {
    let (mut robot, _) = test_chain::skewed_arm();
    for (i, body) in robot.bodies.iter_mut().enumerate().skip(1) {
        let k = i as f64;
        body.inertial = Some(inertial(
            0.5 + 0.7 * k,
            [0.02 * k, -0.03, 0.05 * k],
            0.4 * k,
        ));
        for (j, joint) in body.joints.iter_mut().enumerate() {
            joint.armature = 0.01 * (i + j) as f64;
            joint.damping = 0.05 * i as f64;
        }
    }
    let mut finger_joint = robot.bodies[4].joints[0].clone();
    finger_joint.name = "finger".into();
    finger_joint.reference = 0.7;
    finger_joint.anchor = Vector3::new(0.01, 0.0, 0.02);
    let parent = robot.body_index("l4").expect("l4");
    robot.bodies.push(Body {
        name: "finger".into(),
        parent: Some(parent),
        parent_from_body: Isometry3::translation(0.03, 0.1, -0.05),
        joints: vec![finger_joint],
        inertial: Some(inertial(0.3, [0.0, 0.04, 0.01], 1.0)),
        geoms: vec![],
        sites: vec![],
        line: None,
    });
    let chain = Chain::from_model(&robot, Some("tip")).expect("chain");
    (robot, chain)
}

fn model() -> Model {
    let (robot, chain) = arm();
    Model::new(&robot, &Physics::default(), &chain).unwrap_or_else(|e| panic!("{e}"))
}

/// A seeded state: (q, q̇, q̈).
fn state(n: usize, seed: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let f = |k: f64| {
        (0..n)
            .map(|i| ((i as f64 + 1.0) * k * seed).sin())
            .collect::<Vec<_>>()
    };
    let q = f(1.3).iter().map(|x| 1.5 * x).collect();
    let qd = f(2.1).iter().map(|x| 2.0 * x).collect();
    let qdd = f(0.7).iter().map(|x| 3.0 * x).collect();
    (q, qd, qdd)
}

fn tau(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let mut data = Data::new(model);
    rnea(model, &mut data, q, qd, qdd).as_slice().to_vec()
}

#[test]
fn derivatives_match_central_differences() {
    let model = model();
    let n = model.dof();
    let mut data = Data::new(&model);
    for seed in [0.3, 0.8, 1.7] {
        let (q, qd, qdd) = state(n, seed);
        rnea_derivatives(&model, &mut data, &q, &qd, &qdd);
        let dq = jacobian(|x| tau(&model, x, &qd, &qdd), &q, 1e-6);
        let dqd = jacobian(|x| tau(&model, &q, x, &qdd), &qd, 1e-6);
        let dqdd = jacobian(|x| tau(&model, &q, &qd, x), &qdd, 1e-6);
        assert_matrix_close(&data.dtau_dq, &dq, 1e-6, 1e-7, "dtau/dq");
        assert_matrix_close(&data.dtau_dqd, &dqd, 1e-6, 1e-7, "dtau/dqd");
        assert_matrix_close(&data.mass_matrix, &dqdd, 1e-6, 1e-7, "M = dtau/dqdd");
    }
}

#[test]
fn the_fused_call_agrees_with_rnea_crba_and_gravity() {
    let model = model();
    let n = model.dof();
    let (q, qd, qdd) = state(n, 0.45);
    let mut data = Data::new(&model);
    rnea_derivatives(&model, &mut data, &q, &qd, &qdd);
    let mut other = Data::new(&model);
    let t = rnea(&model, &mut other, &q, &qd, &qdd).clone();
    let m = crba(&model, &mut other, &q).clone();
    let g = gravity(&model, &mut other, &q).clone();
    assert!((data.tau.clone() - t).amax() < 1e-12);
    assert!((data.mass_matrix.clone() - m.clone()).amax() < 1e-12);
    assert!((data.gravity.clone() - g.clone()).amax() < 1e-12);
    // τ = M q̈ + bias, with the bias τ(q, q̇, 0); g = τ(q, 0, 0) without damping.
    let bias = DVector::from_vec(tau(&model, &q, &qd, &vec![0.0; n]));
    let mq = &m * DVector::from_row_slice(&qdd);
    assert!((data.tau.clone() - mq - bias).amax() < 1e-12);
    let rest = DVector::from_vec(tau(&model, &q, &vec![0.0; n], &vec![0.0; n]));
    assert!((rest - g).amax() < 1e-12);
    assert!((m.clone() - m.transpose()).amax() == 0.0);
}

/// World centres of mass of the lumped bodies at q (from the PoE prefix, not from the dynamics).
fn potential(model: &Model, q: &[f64]) -> f64 {
    let frames = crate::kinematics::Frames::new(model.chain(), q);
    model
        .bodies()
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let c = frames.prefix[i + 1] * Point3::from(b.com);
            -b.mass * model.gravity().dot(&c.coords)
        })
        .sum()
}

#[test]
fn gravity_is_the_gradient_of_the_potential_energy() {
    let model = model();
    let (q, _, _) = state(model.dof(), 1.1);
    let mut data = Data::new(&model);
    let g = gravity(&model, &mut data, &q).clone();
    let dv = jacobian(|x| vec![potential(&model, x)], &q, 1e-5);
    assert_matrix_close(
        &DMatrix::from_row_slice(1, g.len(), g.as_slice()),
        &dv,
        1e-7,
        1e-7,
        "g",
    );
}

#[test]
fn power_balance_holds() {
    // d/dt ½ q̇ᵀ M q̇ = q̇ᵀ (τ − g − D q̇): checks the Coriolis terms against the mass matrix alone.
    let model = model();
    let n = model.dof();
    let (q, qd, qdd) = state(n, 0.9);
    let mut data = Data::new(&model);
    let t = DVector::from_vec(tau(&model, &q, &qd, &qdd));
    let g = gravity(&model, &mut data, &q).clone();
    let m = crba(&model, &mut data, &q).clone();
    let (qd_v, qdd_v) = (DVector::from_row_slice(&qd), DVector::from_row_slice(&qdd));
    let energy = |x: &[f64]| {
        let mut d = Data::new(&model);
        let m = crba(&model, &mut d, x).clone();
        vec![0.5 * qd_v.dot(&(&m * &qd_v))]
    };
    // ½ q̇ᵀ Ṁ q̇ = Σₖ ∂(½ q̇ᵀ M q̇)/∂qₖ q̇ₖ
    let de = jacobian(energy, &q, 1e-6);
    let half_mdot = (de * &qd_v)[0];
    let damping = DVector::from_row_slice(model.damping()).component_mul(&qd_v);
    let lhs = qd_v.dot(&(t - g - damping));
    let rhs = qd_v.dot(&(m * qdd_v)) + half_mdot;
    assert!(
        (lhs - rhs).abs() < 1e-7 * lhs.abs().max(1.0),
        "{lhs} vs {rhs}"
    );
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let model = model();
    let n = model.dof();
    let mut data = Data::new(&model);
    for seed in [0.2, 1.4] {
        let (q, qd, qdd) = state(n, seed);
        let t = tau(&model, &q, &qd, &qdd);
        let back = aba(&model, &mut data, &q, &qd, &t)
            .expect("regular")
            .clone();
        let err = (back - DVector::from_row_slice(&qdd)).amax();
        assert!(err < 1e-10, "{err}");
        // And the same as CRBA + Cholesky.
        let m = crba(&model, &mut data, &q).clone();
        let bias = DVector::from_vec(tau(&model, &q, &qd, &vec![0.0; n]));
        let chol = m.cholesky().expect("M is positive definite");
        let direct = chol.solve(&(DVector::from_row_slice(&t) - bias));
        assert!((direct - DVector::from_row_slice(&qdd)).amax() < 1e-10);
    }
}

#[test]
fn a_reused_workspace_gives_what_a_fresh_one_gives() {
    let model = model();
    let n = model.dof();
    let mut data = Data::new(&model);
    let (q1, qd1, qdd1) = state(n, 0.3);
    let (q2, qd2, qdd2) = state(n, 2.3);
    rnea_derivatives(&model, &mut data, &q1, &qd1, &qdd1);
    rnea_derivatives(&model, &mut data, &q2, &qd2, &qdd2);
    let mut fresh = Data::new(&model);
    rnea_derivatives(&model, &mut fresh, &q2, &qd2, &qdd2);
    assert_eq!(data.dtau_dq, fresh.dtau_dq);
    assert_eq!(data.dtau_dqd, fresh.dtau_dqd);
    assert_eq!(data.tau, fresh.tau);
}

#[test]
fn off_chain_bodies_are_welded_at_their_default_and_lumped() {
    // Moving the finger's inertial into its chain parent by hand gives the same dynamics.
    let (robot, chain) = arm();
    let lumped = Model::new(&robot, &Physics::default(), &chain).expect("model");
    let mut merged = robot.clone();
    let finger = merged.body_index("finger").expect("finger");
    let parent = merged.body_index("l4").expect("l4");
    let f = merged.bodies[finger].clone();
    // The finger's frame in l4 at its default (its joint at ref: no motion).
    let pose = f.parent_from_body;
    let fi = f.inertial.clone().expect("finger mass");
    let pi = merged.bodies[parent].inertial.clone().expect("l4 mass");
    let place = |i: &Inertial, pose: &Isometry3<f64>| {
        let frame = pose * i.frame;
        let r = frame.rotation.to_rotation_matrix().into_inner();
        (
            i.mass,
            frame.translation.vector,
            r * i.inertia * r.transpose(),
        )
    };
    let (m1, c1, i1) = place(&pi, &Isometry3::identity());
    let (m2, c2, i2) = place(&fi, &pose);
    let c = (m1 * c1 + m2 * c2) / (m1 + m2);
    let shift =
        |m: f64, d: Vector3<f64>| m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    merged.bodies[parent].inertial = Some(Inertial {
        mass: m1 + m2,
        frame: Isometry3::translation(c.x, c.y, c.z),
        inertia: i1 + shift(m1, c1 - c) + i2 + shift(m2, c2 - c),
    });
    merged.bodies[finger].inertial = None;
    let by_hand = Model::new(&merged, &Physics::default(), &chain).expect("model");
    let (q, qd, qdd) = state(lumped.dof(), 0.6);
    let a = tau(&lumped, &q, &qd, &qdd);
    let b = tau(&by_hand, &q, &qd, &qdd);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-12, "{a:?}\n{b:?}");
    }
}

#[test]
fn bodies_fixed_to_the_world_do_not_count() {
    let (mut robot, chain) = arm();
    let base = lumped_tau(&robot, &chain);
    robot.bodies[0].inertial = Some(inertial(100.0, [1.0, 0.0, 0.0], 0.0));
    assert_eq!(lumped_tau(&robot, &chain), base);
}

fn lumped_tau(robot: &RobotModel, chain: &Chain) -> Vec<f64> {
    let model = Model::new(robot, &Physics::default(), chain).expect("model");
    let (q, qd, qdd) = state(model.dof(), 0.6);
    tau(&model, &q, &qd, &qdd)
}

#[test]
fn a_joint_that_moves_no_mass_is_named() {
    let (mut robot, chain) = arm();
    for body in &mut robot.bodies {
        body.inertial = None;
        for j in &mut body.joints {
            j.armature = 0.0;
        }
    }
    let err = Model::new(&robot, &Physics::default(), &chain)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("joint 'j1' moves no mass") && err.contains("'l1'") && err.contains("'tip'"),
        "{err}"
    );
    // Only the last moving body massless: that body is named.
    let (mut robot, chain) = arm();
    let last = robot.body_index("l5").expect("l5");
    robot.bodies[last].inertial = None;
    robot.bodies[last + 1].inertial = None;
    robot.bodies[last].joints[0].armature = 0.0;
    let err = Model::new(&robot, &Physics::default(), &chain)
        .unwrap_err()
        .to_string();
    assert!(err.contains("joint 'j6' moves no mass"), "{err}");
}

#[test]
fn gravity_can_be_replaced_and_damping_switched_off() {
    let (robot, chain) = arm();
    let physics = Physics {
        damping: false,
        ..Physics::default()
    };
    let model = Model::new(&robot, &physics, &chain)
        .expect("model")
        .with_gravity(Vector3::zeros());
    assert!(model.damping().iter().all(|&d| d == 0.0));
    let (q, _, _) = state(model.dof(), 0.5);
    let mut data = Data::new(&model);
    assert_eq!(gravity(&model, &mut data, &q).amax(), 0.0);
}

#[test]
fn a_point_mass_on_the_last_axis_is_a_singular_forward_dynamics() {
    let (mut robot, chain) = arm();
    let last = robot.body_index("l5").expect("l5");
    robot.bodies[last].inertial = Some(Inertial {
        mass: 1.0,
        frame: Isometry3::identity(),
        inertia: Matrix3::zeros(),
    });
    robot.bodies[last + 1].inertial = None;
    robot.bodies[last].joints[0].armature = 0.0;
    let model = Model::new(&robot, &Physics::default(), &chain).expect("model");
    let n = model.dof();
    let mut data = Data::new(&model);
    let err = aba(
        &model,
        &mut data,
        &vec![0.1; n],
        &vec![0.0; n],
        &vec![0.0; n],
    )
    .unwrap_err();
    assert_eq!(err.joint, "j6");
}
