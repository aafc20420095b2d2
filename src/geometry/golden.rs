//! Golden-section search: the minimiser of a unimodal function of one variable on an interval,
//! for the two 1-D convex problems of this layer (a box's distance along a segment, the radius
//! of a fitted capsule).

/// Golden-section search for the minimiser of a unimodal `f` inside [lo, hi]; each iteration
/// shrinks the bracket by 0.618.
pub fn golden_section(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64, iterations: usize) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut x1, mut x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..iterations {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - ratio * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + ratio * (hi - lo);
            f2 = f(x2);
        }
    }
    if f1 <= f2 { x1 } else { x2 }
}

/// The minimiser over [0, 1] of a convex function, by golden-section search with the ends.
pub fn golden_minimum(f: &dyn Fn(f64) -> f64) -> f64 {
    let mid = golden_section(f, 0.0, 1.0, 80);
    [0.0, mid, 1.0]
        .into_iter()
        .min_by(|&p, &q| f(p).total_cmp(&f(q)))
        .unwrap_or(mid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_interior_and_end_minima() {
        let x = golden_section(&|x: f64| (x - 0.3).powi(2), -1.0, 2.0, 100);
        assert!((x - 0.3).abs() < 1e-8, "{x}");
        assert!((golden_minimum(&|x: f64| (x - 0.7).abs()) - 0.7).abs() < 1e-12);
        assert_eq!(golden_minimum(&|x: f64| x), 0.0);
        assert_eq!(golden_minimum(&|x: f64| -x), 1.0);
    }
}
