//! Dense linear algebra the solver's routes share: the signed logarithm of a determinant
//! (`docs/method.md` §"Determinant and Sturm count"), its LU evaluation (the paper's Crout
//! method), and the log-determinant of a symmetric positive definite matrix by Cholesky.
//! Everything else is nalgebra's: this module only adds what it does not have.

use nalgebra::{Cholesky, DMatrix};

/// The LU route folds its running product of pivots into the logarithm whenever it leaves
/// this range, far inside f64's so that one more pivot cannot overflow it.
const PRODUCT_RANGE: std::ops::RangeInclusive<f64> = 1e-150..=1e150;
/// `sign · 10^log10`; `sign` is −1, 0 or +1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedLog {
    pub sign: f64,
    pub log10: f64,
}

impl SignedLog {
    pub const ZERO: SignedLog = SignedLog {
        sign: 0.0,
        log10: f64::NEG_INFINITY,
    };

    /// The signed logarithmic chart coordinate `sign · log10(1 + |D|/ε)`.
    pub fn chart(&self, eps_log10: f64) -> f64 {
        if self.sign == 0.0 {
            return 0.0;
        }
        let x = self.log10 - eps_log10;
        // log10(1 + 10^x), stable for either sign of x.
        let y = if x > 0.0 {
            x + (1.0 + 10f64.powf(-x)).log10()
        } else {
            (1.0 + 10f64.powf(x)).log10()
        };
        self.sign * y
    }
}

/// `log10|det A|` and the sign of `det A` by LU with partial pivoting (the paper's Crout
/// method up to ordering).
pub fn lu_determinant(a: DMatrix<f64>) -> SignedLog {
    let n = a.nrows();
    let mut data = a.data.as_vec().clone();
    lu_determinant_in_place(&mut data, n)
}

/// LU with partial pivoting of a column-major `n × n` matrix, overwriting it; returns the
/// determinant. Only what the determinant needs is computed: columns left of the pivot are never
/// touched again, and the inner loop runs down contiguous columns.
pub fn lu_determinant_in_place(a: &mut [f64], n: usize) -> SignedLog {
    let mut sign = 1.0;
    let mut log10 = 0.0;
    let mut prod = 1.0f64;
    for k in 0..n {
        let col = k * n;
        let (mut p, mut big) = (k, a[col + k].abs());
        for i in k + 1..n {
            let v = a[col + i].abs();
            if v > big {
                p = i;
                big = v;
            }
        }
        if big == 0.0 || !big.is_finite() {
            return SignedLog::ZERO;
        }
        if p != k {
            sign = -sign;
            for j in k..n {
                a.swap(j * n + k, j * n + p);
            }
        }
        let pivot = a[col + k];
        prod *= pivot;
        if !PRODUCT_RANGE.contains(&prod.abs()) {
            log10 += prod.abs().log10();
            prod = prod.signum();
        }
        let inv = 1.0 / pivot;
        for i in k + 1..n {
            a[col + i] *= inv;
        }
        let (left, right) = a.split_at_mut((k + 1) * n);
        let lcol = &left[col + k + 1..col + n];
        for c in right.chunks_exact_mut(n) {
            let akj = c[k];
            for (x, l) in c[k + 1..].iter_mut().zip(lcol) {
                *x -= l * akj;
            }
        }
    }
    SignedLog {
        sign: sign * prod.signum(),
        log10: log10 + prod.abs().log10(),
    }
}

/// `ln det A` of a symmetric positive definite `A` by Cholesky (`Σ 2 ln L_ii`, no overflow
/// whatever the magnitudes); `None` when `A` is not positive definite.
pub fn ln_det_spd(a: DMatrix<f64>) -> Option<f64> {
    let l = Cholesky::new(a)?.l();
    Some((0..l.nrows()).map(|i| 2.0 * l[(i, i)].ln()).sum())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_log_determinants_agree_on_an_spd_matrix() {
        let a = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let lu = lu_determinant(a.clone());
        let ch = ln_det_spd(a).unwrap();
        assert_eq!(lu.sign, 1.0);
        assert!((lu.log10 * std::f64::consts::LN_10 - ch).abs() < 1e-13);
    }
}
