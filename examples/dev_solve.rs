use nalgebra::{UnitQuaternion, Vector3, Quaternion};
use trajopt::kinematics::Chain;
use trajopt::problem::*;
use trajopt::scp::{self, ScpSettings};

fn main() {
    let model = trajopt::model::load(std::path::Path::new("robots/fr3v2.xml")).unwrap();
    let chain = Chain::from_model(&model, Some("fr3v2_link8")).unwrap();
    let down = UnitQuaternion::from_quaternion(Quaternion::new(0.0, 1.0, 0.0, 0.0));
    let wp = |name: &str, node, p: [f64; 3]| Waypoint { name: name.into(), node, position: Vector3::from(p), tolerance: 0.01, orientation: down };
    let k = |a, b, r, name: &str| LinkCapsule { name: name.into(), from: a, to: b, radius: r };
    use Keypoint::*;
    let nps: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(2);
    let problem = Problem {
        name: "dev".into(),
        chain,
        limits: JointLimits {
            q_min: vec![-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159],
            q_max: vec![2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159],
            qd_max: vec![2.5; 7],
            tau_max: vec![87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0],
        },
        inertia: vec![0.10, 0.08, 0.07, 0.06, 0.03, 0.02, 0.01],
        n_nodes: 5 * nps + 1,
        waypoints: vec![
            wp("home", 0, [0.45, 0.0, 0.55]),
            wp("pre_grasp", nps, [0.45, -0.25, 0.21]),
            wp("grasp", 2 * nps, [0.45, -0.25, 0.06]),
            wp("pre_grasp", 3 * nps, [0.45, -0.25, 0.21]),
            wp("pre_place", 4 * nps, [0.45, 0.25, 0.21]),
            wp("place", 5 * nps, [0.45, 0.25, 0.06]),
        ],
        start: None,
        ik_seed: vec![0.0, 0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_4],
        orientation_windows: vec![
            OrientationWindow { name: "transit".into(), start: nps, end: 5 * nps, target: down, max_angle: 60f64.to_radians() },
            OrientationWindow { name: "grasp".into(), start: nps, end: 3 * nps, target: down, max_angle: 5f64.to_radians() },
            OrientationWindow { name: "place".into(), start: 4 * nps, end: 5 * nps, target: down, max_angle: 5f64.to_radians() },
        ],
        floor: Some(0.0),
        capsules: vec![
            k(Base, Joint(0), 0.065, "l0"), k(Joint(0), Joint(1), 0.055, "l1"), k(Joint(1), Joint(2), 0.052, "l2"),
            k(Joint(2), Joint(3), 0.048, "l3"), k(Joint(3), Joint(4), 0.042, "l4"), k(Joint(4), Joint(5), 0.038, "l5"),
            k(Joint(5), Joint(6), 0.035, "l6"), k(Joint(6), Ee, 0.032, "l7"),
        ],
        obstacles: vec![SphereObstacle { name: "ball".into(), center: Vector3::new(0.45, 0.0, 0.28), radius: 0.055 }],
        time: TimeBounds { horizon_guess: 5.0, max_duration: 5.0, dilation: [1.5, 15.0] },
        output_period: 0.01,
    };
    let settings = ScpSettings::default();
    let t = std::time::Instant::now();
    let sol = scp::solve(&problem, &settings, &mut |r| {
        eprintln!("{:3} tf {:.4} step {:.2e} vc {:.2e} buf {:.2e} pred {:.3e} act {:.3e} acc {} w {:.2e} {} it{} ms d{:.2} a{:.2} c{:.2}",
            r.iteration, r.cost, r.trust_step, r.virtual_control, r.buffer, r.predicted_reduction, r.actual_reduction, r.accepted as u8,
            r.trust_weight, r.clarabel_status, r.clarabel_iterations, r.ms_discretize, r.ms_assemble, r.ms_clarabel)
    });
    eprintln!("{:?} in {:.1} ms, tf {:.4}", sol.status, t.elapsed().as_secs_f64() * 1e3, sol.nodes.time.last().unwrap());
}
