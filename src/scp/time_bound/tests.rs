//! The time lower bound against analytic cases: a one-joint arm, whose true minimum is known in
//! closed form, and the speed bound against finite-difference end-effector velocities.

use std::f64::consts::FRAC_PI_2;

use nalgebra::DVector;

use super::*;
use crate::kinematics::fk;
use crate::planning::Rng;
use crate::testing::jacobian;

use crate::problem::load_for_test as load;

/// The end-effector velocity at `q` for joint speeds `qd`, by central differences of FK.
fn ee_velocity(problem: &Problem, q: &[f64], qd: &[f64]) -> f64 {
    let j = jacobian(
        |x| fk(&problem.chain, x).translation.vector.as_slice().to_vec(),
        q,
        1e-6,
    );
    (j * DVector::from_column_slice(qd)).norm()
}

/// The one-joint arm (tip r = 0.5 m from the axis, ω = 2 rad/s) from angle 0 to θ with
/// tolerances ta, tb: the bound is (2 r sin(θ/2) − ta − tb) / (ω r), and the true minimum turns
/// θ − 2 asin(ta / 2r) − 2 asin(tb / 2r) (each ball covers that arc of the tip's circle) at ω.
#[test]
fn one_joint_bound_is_the_hand_value_and_below_the_true_minimum() {
    let (r, omega) = (0.5, 2.0);
    let mut problem = load("tests/problems/one_joint_time.toml");
    let b = time_bound(&problem).expect("a bound");
    assert!((b.speed - 1.0).abs() < 1e-12, "{b:?}");
    let hand = 0.5 * 2f64.sqrt() - 0.02;
    assert!((b.distance - hand).abs() < 1e-9, "{b:?}");
    assert!((b.seconds - hand).abs() < 1e-9, "{b:?}");
    assert_eq!(b.gaps.len(), 1);
    for theta in [0.1, 0.5, 1.0, FRAC_PI_2, 2.5, 2.95] {
        for (ta, tb) in [(0.005, 0.005), (0.01, 0.02), (0.05, 0.001)] {
            problem.waypoints[1].position = fk(&problem.chain, &[theta]).translation.vector;
            problem.waypoints[0].tolerance = ta;
            problem.waypoints[1].tolerance = tb;
            let truth = (theta - 2.0 * (ta / (2.0 * r)).asin() - 2.0 * (tb / (2.0 * r)).asin())
                .max(0.0)
                / omega;
            let expected = (2.0 * r * (theta / 2.0).sin() - ta - tb) / (omega * r);
            match time_bound(&problem) {
                Some(b) => {
                    assert!((b.seconds - expected).abs() < 1e-9, "θ {theta}: {b:?}");
                    assert!(b.seconds <= truth + 1e-12, "θ {theta}: {b:?} > {truth}");
                }
                None => assert!(expected <= 0.0, "θ {theta}: no bound, expected {expected}"),
            }
        }
    }
}

/// Overlapping tolerance balls rule out no duration.
#[test]
fn overlapping_balls_give_no_bound() {
    let mut problem = load("tests/problems/one_joint_time.toml");
    problem.waypoints[1].position = fk(&problem.chain, &[0.02]).translation.vector;
    assert_eq!(time_bound(&problem), None);
    assert_eq!(evidence(&problem), None);
}

/// The planar two-link arm: 3 × (0.5 + 0.4) + 3 × 0.4 = 3.9 m/s, reached stretched out with
/// both joints at +3 rad/s; no configuration and joint speeds within the limits go faster.
#[test]
fn two_link_speed_bound_is_reached_stretched_and_never_exceeded() {
    let problem = load("tests/problems/two_link_time.toml");
    let b = time_bound(&problem).expect("a bound");
    assert!((b.speed - 3.9).abs() < 1e-12, "{b:?}");
    let stretched = ee_velocity(&problem, &[0.0, 0.0], &[3.0, 3.0]);
    assert!((stretched - 3.9).abs() < 1e-6, "{stretched}");
    speed_never_exceeded(&problem, b.speed, 200);
}

/// The FR3 v2 (7 joints): at random configurations, every vertex of the joint-speed box.
#[test]
fn fr3_speed_bound_is_never_exceeded() {
    let problem = load("problems/fr3v2_pick_place.toml");
    let b = time_bound(&problem).expect("a bound");
    speed_never_exceeded(&problem, b.speed, 30);
    // The reference problem's time limit is far above the bound.
    assert!(problem.time.max_duration > 2.0 * b.seconds, "{b:?}");
    assert_eq!(evidence(&problem), None);
}

/// |v_ee| is convex in q̇, so its largest value over the box |q̇ⱼ| ≤ qd_maxⱼ is at a vertex.
fn speed_never_exceeded(problem: &Problem, speed: f64, configurations: usize) {
    let n = problem.nq();
    let l = &problem.limits;
    let mut rng = Rng::new(11);
    for _ in 0..configurations {
        let q: Vec<f64> = (0..n).map(|j| rng.range(l.q_min[j], l.q_max[j])).collect();
        for signs in 0..(1u32 << n) {
            let qd: Vec<f64> = (0..n)
                .map(|j| {
                    if signs >> j & 1 == 1 {
                        l.qd_max[j]
                    } else {
                        -l.qd_max[j]
                    }
                })
                .collect();
            let v = ee_velocity(problem, &q, &qd);
            assert!(v <= speed * (1.0 + 1e-7), "{v} > {speed} at {q:?}");
        }
    }
}

/// Just under the bound: the evidence names the waypoints, the distance, the speed, the
/// bound and the fix; just over it, none.
#[test]
fn evidence_names_the_waypoints_and_the_fix() {
    let mut problem = load("tests/problems/one_joint_time.toml");
    problem.time.max_duration = 0.68;
    let e = evidence(&problem).expect("evidence");
    for part in [
        "east → north 0.687 m",
        "at least 0.687 m",
        "at most 1.000 m/s",
        "at least 0.687 s",
        "raise time.max to at least 0.688 s",
    ] {
        assert!(e.contains(part), "{part:?} not in {e}");
    }
    problem.time.max_duration = 0.6872;
    assert_eq!(evidence(&problem), None);
}
