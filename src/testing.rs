//! Helpers shared by the unit tests: one central-difference routine for every derivative test
//! (as Pinocchio's `finite-differences.cpp`), and one way to compare an analytic value with it.

use nalgebra::DMatrix;

/// Central-difference Jacobian of `f` at `x`: entry (i, j) ≈ ∂f_i/∂x_j, from
/// `(f(x + h_j e_j) − f(x − h_j e_j)) / 2h_j` with the step `h_j = step · max(|x_j|, 1)`
/// relative to the entry's size.
pub fn jacobian(mut f: impl FnMut(&[f64]) -> Vec<f64>, x: &[f64], step: f64) -> DMatrix<f64> {
    let m = f(x).len();
    let mut out = DMatrix::zeros(m, x.len());
    let mut xp = x.to_vec();
    for j in 0..x.len() {
        let h = step * x[j].abs().max(1.0);
        xp[j] = x[j] + h;
        let plus = f(&xp);
        xp[j] = x[j] - h;
        let minus = f(&xp);
        xp[j] = x[j];
        assert_eq!(plus.len(), m, "f changed its output length");
        for i in 0..m {
            out[(i, j)] = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
    out
}

/// Central-difference derivative of a scalar function of one variable.
pub fn derivative(mut f: impl FnMut(f64) -> f64, x: f64, step: f64) -> f64 {
    let h = step * x.abs().max(1.0);
    (f(x + h) - f(x - h)) / (2.0 * h)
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
    #[should_panic(expected = "finite difference")]
    fn a_wrong_derivative_fails() {
        assert_close(1.0, 1.1, 1e-6, 1e-9, || "wrong".into());
    }
}
