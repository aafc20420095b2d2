use trajopt::scp;
fn main() {
    let (problem, _) =
        trajopt::problem::load(std::path::Path::new("problems/fr3v2_pick_place.toml")).unwrap();
    let mut s = scp::ScpSettings::default();
    for arg in std::env::args().skip(1) {
        let (k, v) = arg.split_once('=').unwrap();
        match k {
            "lam_vb" => s.lam_vb = v.parse().unwrap(),
            "lam_vc" => s.lam_vc = v.parse().unwrap(),
            "lam_cost" => s.lam_cost = v.parse().unwrap(),
            "tw" => s.trust_weight = v.parse().unwrap(),
            "is" => s.interior_samples = v.parse().unwrap(),
            "scan" => s.scan_points = v.parse().unwrap(),
            "it" => s.max_iterations = v.parse().unwrap(),
            "tr" => s.tol_reduction = v.parse().unwrap(),
            "rho2" => s.rho[2] = v.parse().unwrap(),
            "rho1" => s.rho[1] = v.parse().unwrap(),
            _ => panic!("{k}"),
        }
    }
    let t = std::time::Instant::now();
    let verbose = std::env::var("V").is_ok();
    let mut clar = 0.0;
    let sol = scp::solve(&problem, &s, &mut |r| {
        clar += r.ms_clarabel;
        if verbose {
            eprintln!(
                "{:3} tf {:.4} step {:.2e} pred {:.3e} act {:.3e} acc {} w {:.2e} c{:.1}",
                r.iteration,
                r.cost,
                r.trust_step,
                r.predicted_reduction,
                r.actual_reduction,
                r.accepted as u8,
                r.trust_weight,
                r.ms_clarabel
            )
        }
    });
    let dense = trajopt::verify::rollout(&problem, &sol.nodes);
    let v = trajopt::verify::verify(&problem, &sol.nodes, &dense);
    eprintln!(
        "{} it {} in {:.0} ms (clarabel {:.0}), tf {:.4}, verified {} {:?}",
        sol.status.code(),
        sol.iterations.len(),
        t.elapsed().as_secs_f64() * 1e3,
        clar,
        sol.nodes.time.last().unwrap(),
        v.passed,
        v.failures()
    );
}
