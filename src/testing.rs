//! Helpers shared by the unit tests: one central-difference routine for every derivative test
//! (as Pinocchio's `finite-differences.cpp`) — a Jacobian, a derivative, a partial derivative,
//! and the perturbed points themselves for tests that need more than values there — and one way
//! to compare an analytic value with it.

use nalgebra::DMatrix;

/// The central-difference step for an entry of size `x`: `step · max(|x|, 1)`, relative to the
/// entry's size.
pub fn step_for(x: f64, step: f64) -> f64 {
    step * x.abs().max(1.0)
}

/// The pairs of points a central difference in each coordinate of `x` evaluates, for tests that
/// look at more than the function's values there: `(j, h_j, x + h_j e_j, x − h_j e_j)` with
/// `h_j` from [`step_for`].
pub fn perturbations(
    x: &[f64],
    step: f64,
) -> impl Iterator<Item = (usize, f64, Vec<f64>, Vec<f64>)> {
    (0..x.len()).map(move |j| {
        let h = step_for(x[j], step);
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[j] += h;
        minus[j] -= h;
        (j, h, plus, minus)
    })
}

/// `(plus − minus) / 2h`, entry by entry: the central difference of values at `x ± h e_j`.
pub fn central(plus: &[f64], minus: &[f64], h: f64) -> Vec<f64> {
    assert_eq!(plus.len(), minus.len(), "f changed its output length");
    plus.iter()
        .zip(minus)
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect()
}

/// Central-difference Jacobian of `f` at `x`: entry (i, j) ≈ ∂f_i/∂x_j, from
/// `(f(x + h_j e_j) − f(x − h_j e_j)) / 2h_j` (see [`perturbations`]).
pub fn jacobian(mut f: impl FnMut(&[f64]) -> Vec<f64>, x: &[f64], step: f64) -> DMatrix<f64> {
    let m = f(x).len();
    let mut out = DMatrix::zeros(m, x.len());
    for (j, h, plus, minus) in perturbations(x, step) {
        let column = central(&f(&plus), &f(&minus), h);
        assert_eq!(column.len(), m, "f changed its output length");
        for (i, v) in column.into_iter().enumerate() {
            out[(i, j)] = v;
        }
    }
    out
}

/// Central-difference derivative of a scalar function of one variable.
pub fn derivative(mut f: impl FnMut(f64) -> f64, x: f64, step: f64) -> f64 {
    let h = step_for(x, step);
    (f(x + h) - f(x - h)) / (2.0 * h)
}

/// Central-difference partial derivative ∂f/∂x_j of a scalar function of a vector.
pub fn partial(mut f: impl FnMut(&[f64]) -> f64, x: &[f64], j: usize, step: f64) -> f64 {
    let mut at = x.to_vec();
    derivative(
        |v| {
            at[j] = v;
            f(&at)
        },
        x[j],
        step,
    )
}

/// Asserts `|analytic − fd| ≤ rtol · max(|analytic|, |fd|) + atol`, naming `what` on failure.
#[track_caller]
pub fn assert_close(analytic: f64, fd: f64, rtol: f64, atol: f64, what: impl Fn() -> String) {
    let tol = rtol * analytic.abs().max(fd.abs()) + atol;
    assert!(
        (analytic - fd).abs() <= tol && analytic.is_finite(),
        "{}: analytic {analytic:e} vs finite difference {fd:e} (tolerance {tol:e})",
        what()
    );
}

/// [`assert_close`] entry by entry for two matrices of the same shape.
#[track_caller]
pub fn assert_matrix_close(
    analytic: &DMatrix<f64>,
    fd: &DMatrix<f64>,
    rtol: f64,
    atol: f64,
    what: &str,
) {
    assert_eq!(analytic.shape(), fd.shape(), "{what}: shapes differ");
    for i in 0..analytic.nrows() {
        for j in 0..analytic.ncols() {
            assert_close(analytic[(i, j)], fd[(i, j)], rtol, atol, || {
                format!("{what} ({i}, {j})")
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_of_a_known_function() {
        // f(x, y) = (x²y, sin y): J = [[2xy, x²], [0, cos y]].
        let f = |v: &[f64]| vec![v[0] * v[0] * v[1], v[1].sin()];
        let (x, y) = (1.3, -0.4);
        let j = jacobian(f, &[x, y], 1e-6);
        let exact = DMatrix::from_row_slice(2, 2, &[2.0 * x * y, x * x, 0.0, y.cos()]);
        assert_matrix_close(&exact, &j, 1e-8, 1e-9, "f");
        assert_close(
            derivative(f64::exp, 0.5, 1e-6),
            0.5f64.exp(),
            1e-9,
            0.0,
            || "exp".into(),
        );
    }

    #[test]
    fn partials_and_perturbations_agree_with_the_jacobian() {
        let f = |v: &[f64]| v[0] * v[1].exp() + v[2] * v[2];
        let x = [0.7, -1.2, 3.0];
        let j = jacobian(|v| vec![f(v)], &x, 1e-6);
        for k in 0..3 {
            assert_eq!(partial(f, &x, k, 1e-6), j[(0, k)]);
        }
        let exact = [x[1].exp(), x[0] * x[1].exp(), 2.0 * x[2]];
        for (k, h, plus, minus) in perturbations(&x, 1e-6) {
            assert_eq!(h, step_for(x[k], 1e-6));
            assert_eq!((plus[k], minus[k]), (x[k] + h, x[k] - h));
            assert!((0..3).all(|i| i == k || (plus[i], minus[i]) == (x[i], x[i])));
            let fd = central(&[f(&plus)], &[f(&minus)], h)[0];
            assert_close(exact[k], fd, 1e-8, 1e-8, || format!("∂f/∂x{k}"));
        }
    }

    #[test]
    #[should_panic(expected = "finite difference")]
    fn a_wrong_derivative_fails() {
        assert_close(1.0, 1.1, 1e-6, 1e-9, || "wrong".into());
    }
}
