//! Step acceptance and weight adaptation of the penalised trust region.
//!
//! ρ = actual / predicted reduction of the merit. The predicted reduction of an exactly solved
//! subproblem is never negative (the zero step is feasible and its model merit equals the
//! merit), so a non-positive one means the step is numerically meaningless: it is rejected.

use super::ScpSettings;

/// What to do with a candidate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    Accept,
    Reject,
}

/// Decides on a candidate and returns the next trust weight.
pub fn judge(
    settings: &ScpSettings,
    predicted: f64,
    actual: f64,
    trust_weight: f64,
) -> (Verdict, f64) {
    let [lo, hi] = settings.trust_weight_bounds;
    let [reject, grow, shrink] = settings.rho;
    if predicted.is_nan() || predicted <= 0.0 || !actual.is_finite() {
        return (Verdict::Reject, (trust_weight * 4.0).min(hi));
    }
    let rho = actual / predicted;
    if rho < reject {
        (Verdict::Reject, (trust_weight * 4.0).min(hi))
    } else if rho < grow {
        (Verdict::Accept, (trust_weight * 2.0).min(hi))
    } else if rho > shrink {
        (Verdict::Accept, (trust_weight * 0.5).max(lo))
    } else {
        (Verdict::Accept, trust_weight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_predictions_are_rejected_and_good_steps_widen_the_region() {
        let s = ScpSettings::default();
        assert_eq!(judge(&s, -1.0, 5.0, 1.0), (Verdict::Reject, 4.0));
        assert_eq!(judge(&s, 0.0, 0.0, 1.0).0, Verdict::Reject);
        assert_eq!(judge(&s, 1.0, -0.5, 1.0).0, Verdict::Reject);
        // Default thresholds: grow below ρ = 0.1, shrink above ρ = 0.9.
        assert_eq!(judge(&s, 1.0, 0.05, 1.0), (Verdict::Accept, 2.0));
        assert_eq!(judge(&s, 1.0, 0.5, 1.0), (Verdict::Accept, 1.0));
        assert_eq!(judge(&s, 1.0, 0.95, 1.0), (Verdict::Accept, 0.5));
    }
}
