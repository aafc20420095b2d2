//! `[time]` and `[output]`: the bounds of the free final time and its dilation, and the sample
//! period of the dense output.

use super::super::TimeBounds;
use super::super::error::ProblemError;
use super::{Resolver, not_positive};
use crate::diagnostic::Num;

/// Default output sample period (s).
pub const DEFAULT_SAMPLE_PERIOD: f64 = 0.01;
/// Default time-dilation bounds, as fractions of `time.guess`. The lower one is far below
/// any duration the limits allow on a motion worth optimising, so that the robot's limits, not
/// the bound, set the final time (0.3 pinned most solutions to 0.3 · guess: issue 11); it
/// still keeps every node interval positive and bounded away from zero.
pub const DEFAULT_DILATION: [f64; 2] = [0.02, 3.0];

impl Resolver<'_> {
    /// The time bounds of a grid of `n_nodes` nodes.
    pub(super) fn time(&self, n_nodes: usize) -> Result<TimeBounds, ProblemError> {
        let t = &self.file.time;
        let max = Num(t.max);
        if not_positive(t.max) {
            return Err(self
                .error("time.max", format!("must be > 0 (got {max})"))
                .with_hint("the longest allowed duration, in seconds"));
        }
        let guess = t.guess.unwrap_or(t.max);
        if not_positive(guess) {
            let guess = Num(guess);
            return Err(self
                .error("time.guess", format!("must be > 0 (got {guess})"))
                .with_hint("the guessed duration, in seconds, within time.max"));
        }
        if guess > t.max {
            return Err(self
                .error(
                    "time.guess",
                    format!("{} s exceeds time.max = {max} s", Num(guess)),
                )
                .with_hint("the initial guess of the duration must be within time.max"));
        }
        let dilation = t
            .dilation
            .unwrap_or([DEFAULT_DILATION[0] * guess, DEFAULT_DILATION[1] * guess]);
        let [lo, hi] = dilation;
        if !(lo > 0.0 && lo < hi) {
            return Err(self
                .error("time.dilation", format!("[{}, {}]: need 0 < lower < upper", Num(lo), Num(hi)))
                .with_hint(
                    "bounds on the total duration the dilation allows, in seconds, e.g. [1.5, 15.0]",
                ));
        }
        if lo > t.max {
            let intervals = n_nodes - 1;
            return Err(self
                .error(
                    "time.dilation",
                    format!(
                        "impossible limits: every one of the {intervals} node intervals lasts at least dilation[0]/(N − 1) = {} s, so the trajectory takes at least {} s, more than time.max = {max} s",
                        Num(lo / intervals as f64),
                        Num(lo)
                    ),
                )
                .with_hint(format!(
                    "lower time.dilation[0] to at most {max} or raise time.max to at least {}",
                    Num(lo)
                )));
        }
        if guess < lo || guess > hi {
            return Err(self
                .error(
                    "time.guess",
                    format!(
                        "{} s is outside the dilation bounds [{}, {}] s",
                        Num(guess),
                        Num(lo),
                        Num(hi)
                    ),
                )
                .with_hint("the guessed duration must be one the dilation bounds allow"));
        }
        Ok(TimeBounds {
            horizon_guess: guess,
            max_duration: t.max,
            dilation,
        })
    }

    /// `output.sample_period` (default [`DEFAULT_SAMPLE_PERIOD`]).
    pub(super) fn output_period(&self) -> Result<f64, ProblemError> {
        let period = self
            .file
            .output
            .as_ref()
            .and_then(|o| o.sample_period)
            .unwrap_or(DEFAULT_SAMPLE_PERIOD);
        if not_positive(period) {
            return Err(self
                .error(
                    "output.sample_period",
                    format!("must be > 0 (got {})", Num(period)),
                )
                .with_hint("the period of the dense output trajectory, in seconds, e.g. 0.01"));
        }
        Ok(period)
    }
}
