//! Small dense helpers for the flutter solvers: eigenvector correlation (MAC), the optimal
//! one-to-one assignment of roots to branches, complex Gaussian elimination, null vectors and
//! eigenvalues of general matrices.

use nalgebra::{Complex, DMatrix, DVector, Dyn, Schur};

use super::FlutterError;

pub type C64 = Complex<f64>;
pub type CVector = DVector<C64>;
pub type CMatrix = DMatrix<C64>;

/// Modal assurance criterion `|aᴴb|² / (|a|² |b|²)`: 1 for parallel vectors, 0 for
/// orthogonal ones, independent of scale and phase. 0 when either vector is zero.
pub fn mac(a: &CVector, b: &CVector) -> f64 {
    let ab = a.dotc(b).norm_sqr();
    let aa = a.norm_squared();
    let bb = b.norm_squared();
    if aa > 0.0 && bb > 0.0 {
        (ab / (aa * bb)).min(1.0)
    } else {
        0.0
    }
}

pub use crate::assignment::minimize as assign;

/// Solve `a x = b` in place (`a` is n×n) by Gaussian elimination with partial pivoting; `b`
/// becomes `x`. `false` if a pivot is exactly zero or the result is not finite. Works on the
/// column-major storage directly: every inner loop runs down a contiguous column.
pub fn solve(a: &mut CMatrix, b: &mut CVector) -> bool {
    let n = a.nrows();
    let zero = C64::new(0.0, 0.0);
    let m = a.as_mut_slice();
    let rhs = b.as_mut_slice();
    for k in 0..n {
        let col = &m[k * n..(k + 1) * n];
        let mut piv = k;
        let mut best = col[k].norm_sqr();
        for (r, z) in col.iter().enumerate().skip(k + 1) {
            let v = z.norm_sqr();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if piv != k {
            for c in 0..n {
                m.swap(c * n + k, c * n + piv);
            }
            rhs.swap(k, piv);
        }
        let inv = C64::new(1.0, 0.0) / m[k * n + k];
        for r in k + 1..n {
            m[k * n + r] *= inv;
        }
        let (left, right) = m.split_at_mut((k + 1) * n);
        let lcol = &left[k * n..(k + 1) * n];
        for c in 0..n - k - 1 {
            let colc = &mut right[c * n..(c + 1) * n];
            let akc = colc[k];
            if akc != zero {
                for r in k + 1..n {
                    colc[r] -= lcol[r] * akc;
                }
            }
        }
        let bk = rhs[k];
        if bk != zero {
            for r in k + 1..n {
                rhs[r] -= lcol[r] * bk;
            }
        }
    }
    for k in (0..n).rev() {
        let xk = rhs[k] / m[k * n + k];
        rhs[k] = xk;
        let col = &m[k * n..(k + 1) * n];
        for r in 0..k {
            rhs[r] -= col[r] * xk;
        }
    }
    rhs.iter().all(|z| z.re.is_finite() && z.im.is_finite())
}

/// A null vector of the (nearly) singular matrix `f` by two steps of inverse iteration, unit
/// norm. `None` only when the solves fail.
pub fn null_vector(f: &CMatrix) -> Option<CVector> {
    let n = f.nrows();
    let scale = f.iter().map(|z| z.norm_sqr()).fold(0.0, f64::max).sqrt();
    // A fixed, generic start vector; the shift keeps the factorization from an exact zero pivot.
    let mut x = CVector::from_fn(n, |i, _| C64::new(1.0 + 0.37 * i as f64, 0.11 * i as f64));
    if n == 1 || scale < f64::MIN_POSITIVE {
        // One unknown, or a zero matrix (as `F − λ` is exactly for a 1×1 problem): every
        // vector is a null vector.
        let norm = x.norm();
        return Some(x / C64::new(norm, 0.0));
    }
    let shifted = f + CMatrix::identity(n, n) * C64::new(1e-13 * scale, 0.0);
    for _ in 0..2 {
        let mut a = shifted.clone();
        if !solve(&mut a, &mut x) {
            return None;
        }
        let norm = x.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        x /= C64::new(norm, 0.0);
    }
    Some(x)
}

/// All eigenvalues of a real square matrix (Schur decomposition, capped iterations).
pub fn eigenvalues_real(m: DMatrix<f64>, what: &'static str) -> Result<Vec<C64>, FlutterError> {
    let n = m.nrows();
    if m.iter().any(|v| !v.is_finite()) {
        return Err(FlutterError::NonFinite { what });
    }
    let schur = Schur::<f64, Dyn>::try_new(m, f64::EPSILON, 2000 * n.max(1))
        .ok_or(FlutterError::Eigen { what })?;
    Ok(schur.complex_eigenvalues().iter().cloned().collect())
}

/// All eigenvalues of a complex square matrix (complex Schur form, capped iterations).
pub fn eigenvalues_complex(m: CMatrix, what: &'static str) -> Result<Vec<C64>, FlutterError> {
    let n = m.nrows();
    if m.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
        return Err(FlutterError::NonFinite { what });
    }
    let schur = Schur::<C64, Dyn>::try_new(m, f64::EPSILON, 2000 * n.max(1))
        .ok_or(FlutterError::Eigen { what })?;
    let (_, t) = schur.unpack();
    Ok((0..n).map(|i| t[(i, i)]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignment_is_optimal() {
        let cost = vec![
            vec![4.0, 1.0, 3.0, 9.0],
            vec![2.0, 0.0, 5.0, 9.0],
            vec![3.0, 2.0, 2.0, 9.0],
        ];
        let a = assign(&cost);
        // Brute force over all injections.
        let mut best = f64::MAX;
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..4 {
                    if i != j && j != k && i != k {
                        best = best.min(cost[0][i] + cost[1][j] + cost[2][k]);
                    }
                }
            }
        }
        let total: f64 = a.iter().enumerate().map(|(r, &c)| cost[r][c]).sum();
        assert_eq!(total, best);
        let mut cols = a.clone();
        cols.sort();
        cols.dedup();
        assert_eq!(cols.len(), 3);
    }

    #[test]
    fn complex_solve_and_null_vector() {
        let a = CMatrix::from_fn(4, 4, |i, j| {
            C64::new(
                1.0 / (1.0 + i as f64 + j as f64),
                (i as f64 - j as f64) * 0.1,
            )
        });
        let x = CVector::from_fn(4, |i, _| C64::new(i as f64 - 1.5, 0.5));
        let mut b = &a * &x;
        let mut a2 = a.clone();
        assert!(solve(&mut a2, &mut b));
        assert!((b - &x).norm() < 1e-10);
        // Singular matrix: a rank-one deflation of a.
        let eig = eigenvalues_complex(a.clone(), "test").unwrap();
        let s = &a - CMatrix::identity(4, 4) * eig[0];
        let v = null_vector(&s).unwrap();
        assert!((&s * &v).norm() < 1e-9);
    }

    #[test]
    fn mac_is_scale_and_phase_free() {
        let a = CVector::from_vec(vec![C64::new(1.0, 0.0), C64::new(0.0, 2.0)]);
        let b = &a * C64::new(0.0, -3.0);
        assert!((mac(&a, &b) - 1.0).abs() < 1e-15);
        // aᴴc = 1·2i + (−2i)·1 = 0.
        let c = CVector::from_vec(vec![C64::new(0.0, 2.0), C64::new(1.0, 0.0)]);
        assert!(mac(&a, &c) < 1e-15);
        assert_eq!(mac(&a, &CVector::zeros(2)), 0.0);
    }
}
