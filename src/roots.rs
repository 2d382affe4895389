//! Scalar root finders shared by the basis, the exact references, the determinant and the
//! flutter solvers: Brent's method on a bracketed sign change (also for costly functions that
//! may fail, with the reason it stopped), bisection to full precision, and Newton's method
//! from a good start.

use crate::error::NotBracketed;

/// Iteration cap of [`brent`]: it converges superlinearly and halves the bracket at worst
/// every few steps, so 200 steps cover any bracket of f64 numbers.
const BRENT_MAX_ITER: usize = 200;

/// A root of `f` in `[a, b]` by Brent's method, to about two units in the last place of the
/// root. `f(a)` and `f(b)` must differ in sign (or one be zero), else the root is not
/// bracketed and nothing is searched.
pub fn brent(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Result<f64, NotBracketed> {
    let (fa, fb) = (f(a), f(b));
    brent_bracketed(|x| Some(f(x)), (a, fa), (b, fb), 0.0).map(|r| r.root)
}

/// Why [`brent_bracketed`] stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The bracket is narrower than the tolerance.
    Converged,
    /// `f` is exactly zero at the root.
    Zero,
    /// The iteration cap was reached (the bracket is still valid).
    Iterations,
    /// `f` could not be evaluated at `x` (it returned `None` or a NaN); the root is the
    /// secant of the last bracket.
    Failed { x: f64 },
}

/// The result of a bracketed search: the root, the last bracket (`lo ≤ root ≤ hi`, with a
/// sign change of `f` across it unless `f` vanished), the evaluations spent and why it stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracketed {
    pub root: f64,
    pub lo: f64,
    pub hi: f64,
    pub evaluations: usize,
    pub stop: Stop,
}

/// Brent's method on a bracket whose end values are already known, for a function that may
/// fail (`None`) and is costly to evaluate: stops when the bracket is below
/// `rel_tol · |x|` (never below about two units in the last place), when `f` vanishes, when
/// it fails, or after [`BRENT_MAX_ITER`] steps, and says which. `fa` and `fb` must differ in
/// sign (or one be zero).
pub fn brent_bracketed(
    mut f: impl FnMut(f64) -> Option<f64>,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    rel_tol: f64,
) -> Result<Bracketed, NotBracketed> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (fa, fb);
    let done = |root: f64, lo: f64, hi: f64, evaluations: usize, stop: Stop| Bracketed {
        root,
        lo: lo.min(hi),
        hi: lo.max(hi),
        evaluations,
        stop,
    };
    if fa == 0.0 {
        return Ok(done(a, a, a, 0, Stop::Zero));
    }
    if fb == 0.0 {
        return Ok(done(b, b, b, 0, Stop::Zero));
    }
    if fa.signum() == fb.signum() || fa.is_nan() || fb.is_nan() {
        return Err(NotBracketed { a, b });
    }
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    let mut evaluations = 0;
    for _ in 0..BRENT_MAX_ITER {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = (2.0 * f64::EPSILON).max(0.5 * rel_tol) * b.abs() + 1e-300;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            let stop = if fb == 0.0 {
                Stop::Zero
            } else {
                Stop::Converged
            };
            return Ok(done(b, b, c, evaluations, stop));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or the secant when only two points differ.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        let x = b + if d.abs() > tol { d } else { tol * m.signum() };
        evaluations += 1;
        match f(x).filter(|v| !v.is_nan()) {
            Some(v) => {
                b = x;
                fb = v;
            }
            None => {
                // The secant of what is left: b (just moved to `a`) and c bracket the root.
                let t = if fa != fc { fa / (fa - fc) } else { 0.5 };
                let root = a + t * (c - a);
                return Ok(done(root, a, c, evaluations, Stop::Failed { x }));
            }
        }
    }
    Ok(done(b, b, c, evaluations, Stop::Iterations))
}

/// A root of `f` in `[a, b]` by bisection until the midpoint no longer moves: slow but exact
/// to the last bit. `f(a)` and `f(b)` must not have the same strict sign.
pub fn bisect(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Result<f64, NotBracketed> {
    let (mut a, mut b) = (a, b);
    let fa = f(a);
    let fb = f(b);
    if (fa > 0.0 && fb > 0.0) || (fa < 0.0 && fb < 0.0) || fa.is_nan() || fb.is_nan() {
        return Err(NotBracketed { a, b });
    }
    // Every halving gains one bit; 200 cover the whole exponent range of f64.
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if mid == a || mid == b {
            break;
        }
        if (f(mid) > 0.0) == (fa > 0.0) {
            a = mid;
        } else {
            b = mid;
        }
    }
    Ok(0.5 * (a + b))
}

/// Newton's method for `g(x) = 0` from `x0`, where `g_dg(x) = (g(x), g'(x))`: steps until one
/// is below `rel_tol · |x|`, at most `max_iter` of them. For roots whose neighbourhood is
/// known (tabulated starts, asymptotes), so no bracket is kept.
pub fn newton(g_dg: impl Fn(f64) -> (f64, f64), x0: f64, max_iter: usize, rel_tol: f64) -> f64 {
    let mut x = x0;
    for _ in 0..max_iter {
        let (g, dg) = g_dg(x);
        let step = g / dg;
        x -= step;
        if step.abs() < rel_tol * x {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bracketed_search_says_why_it_stopped() {
        let f = |x: f64| Some(x * x - 2.0);
        let r = brent_bracketed(f, (1.0, -1.0), (2.0, 2.0), 1e-12).unwrap();
        assert_eq!(r.stop, Stop::Converged);
        assert!((r.root - 2f64.sqrt()).abs() < 2e-12, "{r:?}");
        assert!(r.lo <= r.root && r.root <= r.hi && r.hi - r.lo < 1e-11);
        // Full precision with a zero tolerance, as `brent`.
        let full = brent_bracketed(f, (1.0, -1.0), (2.0, 2.0), 0.0).unwrap();
        assert!((full.root - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON);
        assert_eq!(brent(|x| x * x - 2.0, 1.0, 2.0).unwrap(), full.root);
        // An exact zero, a failure and no bracket.
        let z = brent_bracketed(|x| Some(x - 1.5), (1.0, -0.5), (2.0, 0.5), 0.0).unwrap();
        assert_eq!((z.root, z.stop), (1.5, Stop::Zero));
        let fails = brent_bracketed(
            |x| (x < 1.2).then_some(x - 1.5),
            (1.0, -0.5),
            (2.0, 0.5),
            1e-12,
        )
        .unwrap();
        assert!(
            matches!(fails.stop, Stop::Failed { x } if x >= 1.2),
            "{fails:?}"
        );
        assert!(fails.lo <= fails.root && fails.root <= fails.hi);
        assert!(brent_bracketed(f, (2.0, 2.0), (3.0, 7.0), 0.0).is_err());
    }
}
