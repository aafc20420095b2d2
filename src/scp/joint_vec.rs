//! [`JointVec`]: one value per joint, stored inline for the usual chains.

use std::fmt;
use std::ops::{Deref, DerefMut};

/// One value per joint, read as a slice. Stored inline for chains of up to
/// [`JointVec::INLINE`] joints, on the heap beyond: a linearisation makes thousands of rows,
/// and four of these per row were most of its allocations.
#[derive(Clone)]
pub enum JointVec {
    Inline {
        len: usize,
        values: [f64; JointVec::INLINE],
    },
    Heap(Vec<f64>),
}

impl JointVec {
    pub const INLINE: usize = 8;

    pub fn zeros(n: usize) -> Self {
        if n <= Self::INLINE {
            JointVec::Inline {
                len: n,
                values: [0.0; Self::INLINE],
            }
        } else {
            JointVec::Heap(vec![0.0; n])
        }
    }

    pub fn from_slice(values: &[f64]) -> Self {
        let mut out = JointVec::zeros(values.len());
        out.copy_from_slice(values);
        out
    }
}

impl Deref for JointVec {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        match self {
            JointVec::Inline { len, values } => &values[..*len],
            JointVec::Heap(values) => values,
        }
    }
}

impl DerefMut for JointVec {
    fn deref_mut(&mut self) -> &mut [f64] {
        match self {
            JointVec::Inline { len, values } => &mut values[..*len],
            JointVec::Heap(values) => values,
        }
    }
}

impl fmt::Debug for JointVec {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        self.deref().fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::JointVec;

    #[test]
    fn reads_and_writes_like_a_slice_inline_and_on_the_heap() {
        for n in [0, 3, JointVec::INLINE, JointVec::INLINE + 1, 20] {
            let values: Vec<f64> = (0..n).map(|j| j as f64 - 0.5).collect();
            let mut v = JointVec::from_slice(&values);
            assert_eq!(v.len(), n);
            assert_eq!(matches!(v, JointVec::Heap(_)), n > JointVec::INLINE);
            assert_eq!(&v[..], &values[..]);
            v.iter_mut().for_each(|x| *x *= 2.0);
            assert_eq!(v.iter().sum::<f64>(), 2.0 * values.iter().sum::<f64>());
            assert_eq!(
                format!("{v:?}"),
                format!("{:?}", values.iter().map(|x| 2.0 * x).collect::<Vec<_>>())
            );
        }
    }
}
