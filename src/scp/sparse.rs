//! Sparse matrices from triplets pushed in a deterministic order: the compressed-column
//! structure is recomputed only when the triplets' coordinates change.

use super::conic::CscMatrix;

/// Triplets (row, column, value) pushed in a deterministic order.
#[derive(Default)]
pub struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl Triplets {
    pub fn push(&mut self, row: usize, col: usize, val: f64) {
        self.rows.push(row);
        self.cols.push(col);
        self.vals.push(val);
    }

    pub fn clear(&mut self) {
        self.rows.clear();
        self.cols.clear();
        self.vals.clear();
    }
}

/// A compressed-column pattern and, for each triplet, the slot its value goes to (duplicates
/// share a slot and add up).
pub struct Pattern {
    n_rows: usize,
    n_cols: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    slot: Vec<usize>,
    /// The triplet coordinates the pattern was built from, to catch a changed structure.
    coordinates: Vec<(usize, usize)>,
}

impl Pattern {
    /// The pattern of `t` (values ignored).
    pub fn new(n_rows: usize, n_cols: usize, t: &Triplets) -> Self {
        // Bucketed by column (stable), then by row within each column: rows are pushed in
        // order, so the buckets are usually sorted already and the comparison sort is skipped.
        let mut start = vec![0; n_cols + 1];
        for &c in &t.cols {
            start[c + 1] += 1;
        }
        for c in 0..n_cols {
            start[c + 1] += start[c];
        }
        let mut order = vec![0; t.rows.len()];
        let mut next = start.clone();
        for (i, &c) in t.cols.iter().enumerate() {
            order[next[c]] = i;
            next[c] += 1;
        }
        for c in 0..n_cols {
            let bucket = &mut order[start[c]..start[c + 1]];
            if !bucket.is_sorted_by_key(|&i| t.rows[i]) {
                bucket.sort_by_key(|&i| t.rows[i]);
            }
        }
        let mut colptr = vec![0; n_cols + 1];
        let mut rowval = Vec::new();
        let mut slot = vec![0; t.rows.len()];
        let mut last: Option<(usize, usize)> = None;
        for &i in &order {
            let key = (t.cols[i], t.rows[i]);
            if last != Some(key) {
                rowval.push(t.rows[i]);
                colptr[t.cols[i] + 1] += 1;
                last = Some(key);
            }
            slot[i] = rowval.len() - 1;
        }
        for c in 0..n_cols {
            colptr[c + 1] += colptr[c];
        }
        let coordinates = t.rows.iter().copied().zip(t.cols.iter().copied()).collect();
        Pattern {
            n_rows,
            n_cols,
            colptr,
            rowval,
            slot,
            coordinates,
        }
    }

    /// Whether `t` has exactly the coordinates this pattern was made from.
    pub fn matches(&self, t: &Triplets) -> bool {
        self.coordinates.len() == t.rows.len()
            && self
                .coordinates
                .iter()
                .zip(t.rows.iter().zip(&t.cols))
                .all(|(&(r, c), (&tr, &tc))| r == tr && c == tc)
    }

    /// The matrix with `t`'s values in this pattern (explicit zeros kept).
    pub fn matrix(&self, t: &Triplets) -> CscMatrix {
        let mut nzval = vec![0.0; self.rowval.len()];
        for (i, &v) in t.vals.iter().enumerate() {
            nzval[self.slot[i]] += v;
        }
        CscMatrix {
            n_rows: self.n_rows,
            n_cols: self.n_cols,
            colptr: self.colptr.clone(),
            rowval: self.rowval.clone(),
            nzval,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_add_and_zeros_stay() {
        let mut t = Triplets::default();
        t.push(1, 0, 2.0);
        t.push(0, 1, 0.0);
        t.push(1, 0, 3.0);
        t.push(0, 0, 1.0);
        let p = Pattern::new(2, 2, &t);
        let m = p.matrix(&t);
        assert_eq!(m.colptr, vec![0, 2, 3]);
        assert_eq!(m.rowval, vec![0, 1, 0]);
        assert_eq!(m.nzval, vec![1.0, 5.0, 0.0]);
        assert!(p.matches(&t));
    }

    #[test]
    fn rows_pushed_out_of_order_are_sorted_within_their_column() {
        let mut t = Triplets::default();
        for (r, c, v) in [
            (2, 1, 1.0),
            (0, 1, 2.0),
            (1, 0, 3.0),
            (2, 1, 4.0),
            (1, 1, 5.0),
        ] {
            t.push(r, c, v);
        }
        let m = Pattern::new(3, 2, &t).matrix(&t);
        assert_eq!(m.colptr, vec![0, 1, 4]);
        assert_eq!(m.rowval, vec![1, 0, 1, 2]);
        assert_eq!(m.nzval, vec![3.0, 2.0, 5.0, 5.0]);
    }
}
