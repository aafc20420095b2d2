//! Successive convexification: the penalised-trust-region (PTR) loop with continuous-time
//! constraint satisfaction (CTCS), convex subproblems solved by Clarabel.

mod constraints;
mod correction;
mod discretize;
mod init;
mod interval;
mod layout;
mod quadrature;
mod sparse;
mod status;
mod subproblem;
mod trust_region;

use std::time::Instant;

pub use crate::problem::ScpSettings;
pub use status::{IterationRecord, NodeTrajectory, ScpStatus, Solution};

use discretize::{Discretizer, Linearization};
use layout::Layout;
use subproblem::{Scales, Subproblem, Weights};
use trust_region::Verdict;

use crate::problem::Problem;

/// Largest factor the penalty weights may grow to, relative to their initial values.
const PENALTY_GROWTH_LIMIT: f64 = 1e4;

/// Solves `problem`, calling `observe` after every iteration. Never fails: how it ended is the
/// solution's [`ScpStatus`].
pub fn solve(
    problem: &Problem,
    settings: &ScpSettings,
    observe: &mut dyn FnMut(&IterationRecord),
) -> Solution {
    let clock = Instant::now();
    let disc = Discretizer::new(problem, settings);
    // A second discretiser (its own evaluation storage) judges a doubled step on another
    // processor while this one judges the step itself.
    let mut spare = (settings.step_doublings > 0 && crate::parallel::threads() > 1)
        .then(|| Discretizer::new(problem, settings));
    let layout = disc.layout;
    let guess = init::initial_guess(problem, &layout);
    let ms_initial_guess = ms(clock);
    let inv_inertia: Vec<f64> = problem.inertia.iter().map(|i| 1.0 / i).collect();
    let mut subproblem = Subproblem::new(&disc, settings, &guess.start);
    let mut weights = Weights {
        cost: settings.lam_cost,
        virtual_control: settings.lam_vc,
        buffer: settings.lam_vb,
        trust: settings.trust_weight,
    };
    let mut z = guess.z;
    let mut lin = disc.linearize(&z);
    let mut records = Vec::new();
    // The step expected next, for the screening to look ahead along.
    let mut trend: Option<Vec<f64>> = None;
    let mut status = None;
    for iteration in 1..=settings.max_iterations {
        let mut record = IterationRecord {
            iteration,
            trust_weight: weights.trust,
            ..Default::default()
        };
        let scales = scales(problem, &layout, &z);
        let merit = self::merit(&disc, &subproblem, &lin, &z, &scales, &weights);
        let t = Instant::now();
        subproblem.assemble(&disc, &z, trend.as_deref(), &lin);
        record.ms_assemble = ms(t);
        let t = Instant::now();
        let step = subproblem.solve(&disc, &z, &lin, &scales, &weights);
        record.ms_clarabel = ms(t);
        record.clarabel_status = step.status.clone();
        record.clarabel_iterations = step.iterations;
        if !step.solved {
            observe(&record);
            records.push(record);
            status = Some(ScpStatus::SubproblemFailed {
                clarabel_status: step.status,
            });
            break;
        }
        let t = Instant::now();
        let judged = Judged {
            sub: &subproblem,
            scales: &scales,
            weights: &weights,
            settings,
            inv_inertia: &inv_inertia,
        };
        let (candidate, doubled) = judged.candidates(&disc, spare.as_mut(), &z, &step.z);
        record.ms_discretize = ms(t);
        let predicted = merit - step.model_merit;
        let actual = merit - candidate.merit;
        record.cost = total_time(&layout, &candidate.z);
        record.trust_step = step.trust_step;
        record.virtual_control = step_defect(&disc, &step.z, &scales);
        record.buffer = step.buffer;
        record.predicted_reduction = predicted;
        record.actual_reduction = actual;
        record.step_scale = 1.0;
        // Stationary for the penalised problem: done if feasible, else weigh violations more.
        let stationary = predicted.abs() <= settings.tol_reduction * merit.abs().max(1.0);
        let (verdict, mut next_trust) =
            trust_region::judge(settings, predicted, actual, weights.trust);
        record.accepted = verdict == Verdict::Accept;
        if record.accepted {
            let mut taken = candidate;
            if actual > settings.rho[1] * predicted {
                let t = Instant::now();
                record.step_scale = judged.extend(&disc, &z, &step.z, &mut taken, doubled);
                record.ms_discretize += ms(t);
                // A step that held up at s times its length was s times too short, and the
                // trust term's step goes as 1/weight.
                next_trust = (next_trust / record.step_scale).max(settings.trust_weight_bounds[0]);
                record.cost = total_time(&layout, &taken.z);
            }
            // The next step, expected as long as the subproblem's step at the next weight:
            // the one taken, times the weight it was solved at over the next.
            let growth = weights.trust / (next_trust * record.step_scale);
            trend = Some(
                (taken.z.iter().zip(&z))
                    .map(|(a, b)| growth * (a - b))
                    .collect(),
            );
            z = taken.z;
            lin = taken.lin;
        }
        observe(&record);
        records.push(record);
        let violation = violations(&disc, &subproblem, &lin, &z, settings);
        if stationary {
            match violation {
                None => {
                    status = Some(ScpStatus::Converged);
                    break;
                }
                Some(_) if weights.buffer < settings.lam_vb * PENALTY_GROWTH_LIMIT => {
                    weights.virtual_control *= 10.0;
                    weights.buffer *= 10.0;
                }
                Some(violated) => {
                    status = Some(ScpStatus::Infeasible { violated });
                    break;
                }
            }
        } else if verdict == Verdict::Reject && weights.trust >= settings.trust_weight_bounds[1] {
            status = Some(ScpStatus::TrustRegionCollapsed {
                violated: violation
                    .unwrap_or_else(|| "nothing (feasible, but not stationary)".into()),
            });
            break;
        }
        weights.trust = next_trust;
    }
    let status = status.unwrap_or_else(|| ScpStatus::IterationLimit {
        violated: violations(&disc, &subproblem, &lin, &z, settings)
            .unwrap_or_else(|| "nothing (feasible, but not stationary)".into()),
    });
    Solution {
        status,
        nodes: node_trajectory(&layout, &z),
        iterations: records,
        ms_initial_guess,
    }
}

/// A judged candidate: corrected, linearised, with its merit.
struct Candidate {
    z: Vec<f64>,
    lin: Linearization,
    merit: f64,
}

/// What judging candidates of one iteration needs.
struct Judged<'a> {
    sub: &'a Subproblem,
    scales: &'a Scales,
    weights: &'a Weights,
    settings: &'a ScpSettings,
    inv_inertia: &'a [f64],
}

impl Judged<'_> {
    /// The trajectory `z` after the second-order correction, with its merit.
    fn candidate(&self, disc: &Discretizer, mut z: Vec<f64>) -> Candidate {
        let problem = disc.problem;
        if self.settings.second_order_correction {
            correction::make_consistent(
                &disc.layout,
                &mut z,
                self.inv_inertia,
                &problem.limits.tau_max,
            );
            let layout = &disc.layout;
            let [h_min, h_max] = problem.interval_bounds();
            let longest = (0..layout.n_intervals())
                .map(|k| z[layout.r(k)])
                .fold(0.0, f64::max);
            correction::slow_down_to_limits(
                layout,
                &mut z,
                self.inv_inertia,
                &problem.limits.qd_max,
                h_min,
                problem.time.max_duration.min(h_max / longest),
            );
        }
        let lin = disc.linearize(&z);
        let merit = self::merit(disc, self.sub, &lin, &z, self.scales, self.weights);
        Candidate { z, lin, merit }
    }

    /// The step from `z` to `end` scaled by `scale`, judged; `None` if it would make an
    /// interval's duration non-positive.
    fn trial(&self, disc: &Discretizer, z: &[f64], end: &[f64], scale: f64) -> Option<Candidate> {
        let layout = &disc.layout;
        let trial: Vec<f64> = (z.iter().zip(end))
            .map(|(a, b)| a + scale * (b - a))
            .collect();
        if (0..layout.n_intervals()).any(|k| trial[layout.r(k)] <= 0.0) {
            return None;
        }
        Some(self.candidate(disc, trial))
    }

    /// The step to `end` judged, and, given a spare discretiser, the doubled step judged on
    /// another thread meanwhile (most accepted steps try it next: see [`Self::extend`]).
    fn candidates(
        &self,
        disc: &Discretizer,
        spare: Option<&mut Discretizer>,
        z: &[f64],
        end: &[f64],
    ) -> (Candidate, Option<Candidate>) {
        let Some(spare) = spare else {
            return (self.candidate(disc, end.to_vec()), None);
        };
        std::thread::scope(|scope| {
            let doubled = scope.spawn(move || self.trial(spare, z, end, 2.0));
            let candidate = self.candidate(disc, end.to_vec());
            (candidate, doubled.join().unwrap_or(None))
        })
    }

    /// Doubles an accepted, well-predicted step from `z` to `end` while the merit keeps
    /// falling, at most `step_doublings` times, and returns the scale taken (1: none); `doubled`
    /// is the first doubling if [`Self::candidates`] judged it already. The trust weight that
    /// keeps the model honest also holds the long descent along the limits to steps the
    /// dynamics would allow twice or four times over; a doubled step costs one linearisation,
    /// where a subproblem costs a few dozen Clarabel iterations.
    fn extend(
        &self,
        disc: &Discretizer,
        z: &[f64],
        end: &[f64],
        taken: &mut Candidate,
        mut doubled: Option<Candidate>,
    ) -> f64 {
        let mut scale = 1.0;
        for _ in 0..self.settings.step_doublings {
            let trial = match doubled.take() {
                Some(trial) => trial,
                None => match self.trial(disc, z, end, 2.0 * scale) {
                    Some(trial) => trial,
                    None => break,
                },
            };
            if trial.merit >= taken.merit {
                break;
            }
            *taken = trial;
            scale *= 2.0;
        }
        scale
    }
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

fn total_time(layout: &Layout, z: &[f64]) -> f64 {
    z[layout.t_final()]
}

/// Scales of the trust region and of the dynamics defects at the reference z: half the joint
/// range, the velocity and torque limits in scaled units (T̄ q̇_max, T̄² τ_max), and the
/// reference's own time fractions and final time (relative trust region: the linearisation
/// error in r grows with δr/r).
fn scales(problem: &Problem, layout: &Layout, z: &[f64]) -> Scales {
    let n = layout.nq;
    let limits = &problem.limits;
    let t_final = z[layout.t_final()];
    let range = |j: usize| (0.5 * (limits.q_max[j] - limits.q_min[j])).max(1e-3);
    let mut trajectory = vec![0.0; layout.n_trajectory()];
    for k in 0..layout.n_nodes {
        for j in 0..n {
            trajectory[layout.q(k, j)] = range(j);
            trajectory[layout.w(k, j)] = limits.qd_max[j] * t_final;
            trajectory[layout.a(k, j)] = limits.tau_max[j] * t_final * t_final;
        }
    }
    for k in 0..layout.n_intervals() {
        trajectory[layout.r(k)] = z[layout.r(k)];
    }
    trajectory[layout.t_final()] = t_final;
    let mut state: Vec<f64> = (0..n).map(range).collect();
    state.extend(limits.qd_max.iter().map(|v| v * t_final));
    Scales { trajectory, state }
}

/// The virtual control the subproblem's step would need: the L1 norm of its scaled defects on
/// the exact dynamics (the subproblem holds only their linearisation in r).
fn step_defect(disc: &Discretizer, z: &[f64], scales: &Scales) -> f64 {
    let layout = &disc.layout;
    let n = layout.nq;
    let mut total = 0.0;
    for k in 0..layout.n_intervals() {
        let end = disc.interval(z, k).point(1.0);
        for j in 0..n {
            total += (z[layout.q(k + 1, j)] - end.q[j]).abs() / scales.state[j]
                + (z[layout.w(k + 1, j)] - end.qd[j]).abs() / scales.state[n + j];
        }
    }
    total
}

/// The exact-penalty merit Φ = λ_cost t_f + λ_vc Σ |defect|/S + λ_vb Σ max(0, g).
fn merit(
    disc: &Discretizer,
    sub: &Subproblem,
    lin: &Linearization,
    z: &[f64],
    scales: &Scales,
    w: &Weights,
) -> f64 {
    let ns = 2 * disc.layout.nq;
    let defects: f64 = lin
        .defects
        .iter()
        .enumerate()
        .map(|(i, d)| d.abs() / scales.state[i % ns])
        .sum();
    let path: f64 = lin.path_violation()
        + lin
            .ctcs
            .iter()
            .map(|(delta, _)| (delta - sub.ctcs_epsilon()).max(0.0))
            .sum::<f64>();
    let waypoints: f64 = waypoint_excess(disc, sub, lin)
        .iter()
        .map(|e| e.max(0.0))
        .sum();
    w.cost * total_time(&disc.layout, z)
        + w.virtual_control * defects
        + w.buffer * (path + waypoints)
}

/// Distance beyond the solver's target radius, per waypoint (≤ 0 inside).
fn waypoint_excess(disc: &Discretizer, sub: &Subproblem, lin: &Linearization) -> Vec<f64> {
    disc.problem
        .waypoints
        .iter()
        .zip(&lin.waypoints)
        .map(|(w, at)| (at.position - w.position).norm() - sub.waypoint_target(w.tolerance))
        .collect()
}

/// `None` if z is feasible to tolerance, else a description of the worst violation.
fn violations(
    disc: &Discretizer,
    sub: &Subproblem,
    lin: &Linearization,
    z: &[f64],
    s: &ScpSettings,
) -> Option<String> {
    let layout = &disc.layout;
    let mut worst: Option<(f64, String)> = None;
    let mut note = |amount: f64, what: String| {
        if worst.as_ref().is_none_or(|(a, _)| amount > *a) {
            worst = Some((amount, what));
        }
    };
    let ns = 2 * layout.nq;
    for (i, d) in lin.defects.iter().enumerate() {
        let component = i % ns;
        let scale = if component < layout.nq {
            0.5 * (disc.problem.limits.q_max[component] - disc.problem.limits.q_min[component])
        } else {
            disc.problem.limits.qd_max[component - layout.nq] * z[layout.t_final()]
        };
        if d.abs() / scale > s.tol_defect {
            note(
                d.abs() / scale / s.tol_defect,
                format!("dynamics on interval {} (defect {:.2e})", i / ns, d.abs()),
            );
        }
    }
    for row in &lin.path {
        if row.value > s.tol_constraint {
            let what = disc.constraints[row.constraint].describe(disc.problem);
            note(
                row.value / s.tol_constraint,
                format!(
                    "{what} at t = {:.3} s (by {:.3e})",
                    z[layout.t_final()]
                        * ((0..row.interval).map(|k| z[layout.r(k)]).sum::<f64>()
                            + row.sigma * z[layout.r(row.interval)]),
                    row.value
                ),
            );
        }
    }
    for row in &lin.nodes {
        if row.value > s.tol_constraint {
            let what = disc.constraints[row.constraint].describe(disc.problem);
            note(
                row.value / s.tol_constraint,
                format!("{what} at node {} (by {:.3e})", row.node, row.value),
            );
        }
    }
    for (w, excess) in disc
        .problem
        .waypoints
        .iter()
        .zip(waypoint_excess(disc, sub, lin))
    {
        if excess > s.tol_constraint {
            note(
                excess / s.tol_constraint,
                format!(
                    "waypoint '{}' at node {} (missed by {:.3e} m)",
                    w.name, w.node, excess
                ),
            );
        }
    }
    worst.map(|(_, what)| what)
}

/// The physical node trajectory: q̇ = w / T, τ = a / T², h = T r.
fn node_trajectory(layout: &Layout, z: &[f64]) -> NodeTrajectory {
    let n = layout.nq;
    let t_final = z[layout.t_final()];
    let durations: Vec<f64> = (0..layout.n_intervals())
        .map(|k| t_final * z[layout.r(k)])
        .collect();
    let mut time = vec![0.0];
    for d in &durations {
        time.push(time.last().copied().unwrap_or(0.0) + d);
    }
    let column = |offset: usize, scale: f64| -> Vec<Vec<f64>> {
        (0..layout.n_nodes)
            .map(|k| {
                z[layout.node(k)][offset..offset + n]
                    .iter()
                    .map(|v| v / scale)
                    .collect()
            })
            .collect()
    };
    NodeTrajectory {
        time,
        durations,
        q: column(0, 1.0),
        qd: column(n, t_final),
        tau: column(2 * n, t_final * t_final),
    }
}

/// The reference problem of the repository, for the solver's unit tests.
#[cfg(test)]
fn reference_problem() -> (Problem, ScpSettings) {
    crate::problem::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/problems/fr3v2_pick_place.toml"
    )))
    .unwrap_or_else(|e| panic!("{e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step's virtual control (iterations.csv) is the L1 norm of the defects the
    /// linearisation reports, each in its state component's scale.
    #[test]
    fn step_defect_is_the_scaled_l1_norm_of_the_defects() {
        let (problem, settings) = reference_problem();
        let disc = Discretizer::new(&problem, &settings);
        let l = disc.layout;
        let mut z = init::initial_guess(&problem, &l).z;
        // Break the dynamics everywhere: shift every node's w and a by different amounts.
        for k in 0..l.n_nodes {
            for j in 0..l.nq {
                z[l.w(k, j)] += 0.01 * (k + j) as f64;
                z[l.a(k, j)] -= 0.3 * (k * j) as f64;
            }
        }
        let scales = scales(&problem, &l, &z);
        let lin = disc.linearize(&z);
        let ns = 2 * l.nq;
        let from_flow: f64 = (lin.defects.iter().enumerate())
            .map(|(i, d)| d.abs() / scales.state[i % ns])
            .sum();
        let reported = step_defect(&disc, &z, &scales);
        assert!(from_flow > 1e-2, "the fixture must break the dynamics");
        assert!(
            (reported - from_flow).abs() < 1e-12 * from_flow,
            "{reported} vs {from_flow}"
        );
    }
}
