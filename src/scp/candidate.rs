//! Judging a subproblem's step on the nonlinear problem: each candidate is corrected (second-order
//! correction), linearised and valued by the merit; an accepted step that held up is tried at
//! twice its length, the first doubling judged on a second thread meanwhile.

use super::ScpSettings;
use super::correction;
use super::discretize::{Discretizer, Linearization, Workspace};
use super::merit;
use super::subproblem::{Scales, Subproblem, Weights};
use crate::dynamics::DynamicsModel;

/// A judged candidate: corrected, linearised, with its merit.
pub(super) struct Candidate {
    pub(super) z: Vec<f64>,
    pub(super) lin: Linearization,
    pub(super) merit: f64,
}

/// What judging the candidates of one iteration needs.
pub(super) struct Judge<'a> {
    pub(super) sub: &'a Subproblem,
    pub(super) scales: &'a Scales,
    pub(super) weights: &'a Weights,
    pub(super) settings: &'a ScpSettings,
    pub(super) inv_inertia: &'a [f64],
}

impl Judge<'_> {
    /// The trajectory `z` after the second-order correction, with its merit.
    fn candidate(&self, disc: &Discretizer, ws: &mut Workspace, mut z: Vec<f64>) -> Candidate {
        let problem = disc.problem;
        if self.settings.second_order_correction {
            let torque_boxes = (problem.dynamics.diagonal()).map(|_| &problem.limits.tau_max[..]);
            correction::make_consistent(&disc.layout, &mut z, self.inv_inertia, torque_boxes);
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
        let lin = disc.linearize(ws, &z);
        let merit = merit::merit(disc, self.sub, &lin, &z, self.scales, self.weights);
        Candidate { z, lin, merit }
    }

    /// The step from `z` to `end` scaled by `scale`, judged; `None` if it would make an
    /// interval's duration non-positive.
    fn trial(
        &self,
        disc: &Discretizer,
        ws: &mut Workspace,
        z: &[f64],
        end: &[f64],
        scale: f64,
    ) -> Option<Candidate> {
        let layout = &disc.layout;
        let trial: Vec<f64> = (z.iter().zip(end))
            .map(|(a, b)| a + scale * (b - a))
            .collect();
        if (0..layout.n_intervals()).any(|k| trial[layout.r(k)] <= 0.0) {
            return None;
        }
        Some(self.candidate(disc, ws, trial))
    }

    /// The step to `end` judged, and, given a spare workspace, the doubled step judged on
    /// another thread meanwhile (most accepted steps try it next: see [`Self::extend`]).
    pub(super) fn candidates(
        &self,
        disc: &Discretizer,
        (ws, spare): (&mut Workspace, Option<&mut Workspace>),
        z: &[f64],
        end: &[f64],
    ) -> (Candidate, Option<Candidate>) {
        let Some(spare) = spare else {
            return (self.candidate(disc, ws, end.to_vec()), None);
        };
        std::thread::scope(|scope| {
            let doubled = scope.spawn(move || self.trial(disc, spare, z, end, 2.0));
            let candidate = self.candidate(disc, ws, end.to_vec());
            (candidate, doubled.join().unwrap_or(None))
        })
    }

    /// Doubles an accepted, well-predicted step from `z` to `end` while the merit keeps
    /// falling, at most `step_doublings` times, and returns the scale taken (1: none); `doubled`
    /// is the first doubling if [`Self::candidates`] judged it already. The trust weight that
    /// keeps the model honest also holds the long descent along the limits to steps the
    /// dynamics would allow twice or four times over; a doubled step costs one linearisation,
    /// where a subproblem costs a few dozen interior-point iterations.
    pub(super) fn extend(
        &self,
        disc: &Discretizer,
        ws: &mut Workspace,
        z: &[f64],
        end: &[f64],
        taken: &mut Candidate,
        mut doubled: Option<Candidate>,
    ) -> f64 {
        let mut scale = 1.0;
        for _ in 0..self.settings.step_doublings {
            let trial = match doubled.take() {
                Some(trial) => trial,
                None => match self.trial(disc, ws, z, end, 2.0 * scale) {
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
