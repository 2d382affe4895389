//! Scalar root finders shared by the basis, the exact references, the determinant, the
//! finite-element reference and the flutter solvers: Brent's method on a bracketed sign change
//! (also for costly functions that may fail, with the reason it stopped), the Illinois variant
//! of regula falsi for functions whose evaluation carries state the next one needs (a tracked
//! eigenvector, a Sturm count), bisection to full precision, and Newton's method from a good
//! start. Every finder that can stop short says why ([`Stop`]).

use thiserror::Error;

/// Why a root finder gave no root.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum RootError {
    /// The function has the same strict sign at both ends (or is NaN there): nothing was
    /// searched.
    #[error("no sign change between {a} and {b}: the root is not bracketed")]
    NotBracketed { a: f64, b: f64 },
    /// The iteration cap was reached before the tolerance; `lo ..= hi` is what is known of
    /// the root (the last bracket, or the last two iterates of Newton's method).
    #[error("no convergence after {steps} steps: the root lies near {lo} .. {hi}")]
    NoConvergence { lo: f64, hi: f64, steps: usize },
}

/// Iteration cap of [`brent`]: it converges superlinearly and halves the bracket at worst
/// every few steps, so 200 steps cover any bracket of f64 numbers.
const BRENT_MAX_ITER: usize = 200;

/// A root of `f` in `[a, b]` by Brent's method, to about two units in the last place of the
/// root. `f(a)` and `f(b)` must differ in sign (or one be zero), else the root is not
/// bracketed and nothing is searched; a search that reaches the iteration cap says so.
pub fn brent(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Result<f64, RootError> {
    let (fa, fb) = (f(a), f(b));
    let r = brent_bracketed(|x| Some(f(x)), (a, fa), (b, fb), 0.0)?;
    match r.stop {
        Stop::Iterations => Err(RootError::NoConvergence {
            lo: r.lo,
            hi: r.hi,
            steps: r.evaluations,
        }),
        _ => Ok(r.root),
    }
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
    /// The two starting values have the same strict sign: nothing was searched.
    NotBracketed,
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
) -> Result<Bracketed, RootError> {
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
        return Err(RootError::NotBracketed { a, b });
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

/// One end of an [`illinois`] bracket: the abscissa, the function's value and whatever the
/// caller computed with it (an eigenvector to follow, a factorization's count).
#[derive(Debug, Clone, PartialEq)]
pub struct End<S> {
    pub x: f64,
    pub f: f64,
    pub state: S,
}

/// The result of [`illinois`]: the bracket it ended with (`lo.x ≤ hi.x`, a sign change of `f`
/// across it unless `f` vanished at `last`), the last point evaluated, the evaluations spent and
/// why it stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Illinois<S> {
    pub lo: End<S>,
    pub hi: End<S>,
    pub last: End<S>,
    pub evaluations: usize,
    pub stop: Stop,
}

/// The Illinois variant of regula falsi on a bracket `a`, `b` whose values differ in sign: the
/// false-position point, with the retained end's value halved whenever the same end is kept
/// twice running (which makes it superlinear), a bisection whenever four steps have not halved
/// the bracket, and trial points kept a little inside the bracket. `eval(x, lo, hi)` sees the
/// current bracket ends (and their state) and returns the value and state at `x`, `Ok(None)`
/// when `f` has no value there (the search stops with [`Stop::Failed`]), or an error, which is
/// passed on. Stops when the bracket is below `rel_tol · |x|` (never below a few units in the
/// last place), when `f` vanishes, or after `max_iter` evaluations, and says which.
pub fn illinois<S: Clone, E>(
    mut eval: impl FnMut(f64, &End<S>, &End<S>) -> Result<Option<(f64, S)>, E>,
    a: End<S>,
    b: End<S>,
    rel_tol: f64,
    max_iter: usize,
) -> Result<Illinois<S>, E> {
    let (mut lo, mut hi) = if a.x <= b.x { (a, b) } else { (b, a) };
    let finish = |lo: End<S>, hi: End<S>, last: End<S>, evaluations: usize, stop: Stop| {
        Ok(Illinois {
            lo,
            hi,
            last,
            evaluations,
            stop,
        })
    };
    for end in [&lo, &hi] {
        if end.f == 0.0 {
            let last = end.clone();
            return finish(lo.clone(), hi.clone(), last, 0, Stop::Zero);
        }
    }
    if lo.f.signum() == hi.f.signum() || lo.f.is_nan() || hi.f.is_nan() {
        let last = hi.clone();
        return finish(lo, hi, last, 0, Stop::NotBracketed);
    }
    // Which end was replaced by the last step (-1 low, +1 high), for the Illinois halving.
    let mut side = 0i32;
    let mut width = hi.x - lo.x;
    let mut last = hi.clone();
    for it in 0..max_iter {
        let scale = lo.x.abs().max(hi.x.abs());
        let tol = (4.0 * f64::EPSILON).max(rel_tol) * scale + 1e-300;
        if hi.x - lo.x <= tol {
            return finish(lo, hi, last, it, Stop::Converged);
        }
        let mut x = if hi.f != lo.f {
            hi.x - hi.f * (hi.x - lo.x) / (hi.f - lo.f)
        } else {
            0.5 * (lo.x + hi.x)
        };
        // Every fourth step must have halved the bracket; otherwise bisect.
        if it % 4 == 3 {
            if hi.x - lo.x > 0.5 * width {
                x = 0.5 * (lo.x + hi.x);
            }
            width = hi.x - lo.x;
        }
        let margin = (0.25 * tol).max(1e-3 * (hi.x - lo.x).min(tol));
        if !(x > lo.x + margin && x < hi.x - margin) {
            x = if x <= lo.x + margin {
                lo.x + margin.max(1e-3 * (hi.x - lo.x))
            } else {
                hi.x - margin.max(1e-3 * (hi.x - lo.x))
            };
        }
        let Some((fx, state)) = eval(x, &lo, &hi)?.filter(|(v, _)| !v.is_nan()) else {
            return finish(lo, hi, last, it + 1, Stop::Failed { x });
        };
        last = End { x, f: fx, state };
        if fx == 0.0 {
            return finish(lo, hi, last, it + 1, Stop::Zero);
        }
        if fx.signum() == hi.f.signum() {
            hi = last.clone();
            if side == 1 {
                lo.f *= 0.5;
            }
            side = 1;
        } else {
            lo = last.clone();
            if side == -1 {
                hi.f *= 0.5;
            }
            side = -1;
        }
    }
    finish(lo, hi, last, max_iter, Stop::Iterations)
}

/// Halvings that take any bracket of finite doubles down to adjacent numbers: from a width
/// of 2^1024 to 2^-1074.
const BISECT_MAX_ITER: usize = 2100;

/// A root of `f` in `[a, b]` by bisection until the midpoint no longer moves: slow but exact
/// to the last bit. `f(a)` and `f(b)` must not have the same strict sign.
pub fn bisect(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Result<f64, RootError> {
    let (mut a, mut b) = (a, b);
    let fa = f(a);
    let fb = f(b);
    if (fa > 0.0 && fb > 0.0) || (fa < 0.0 && fb < 0.0) || fa.is_nan() || fb.is_nan() {
        return Err(RootError::NotBracketed { a, b });
    }
    for _ in 0..BISECT_MAX_ITER {
        let mid = 0.5 * (a + b);
        if mid == a || mid == b || !mid.is_finite() {
            return Ok(mid);
        }
        if (f(mid) > 0.0) == (fa > 0.0) {
            a = mid;
        } else {
            b = mid;
        }
    }
    Err(RootError::NoConvergence {
        lo: a.min(b),
        hi: a.max(b),
        steps: BISECT_MAX_ITER,
    })
}

/// Newton's method for `g(x) = 0` from `x0`, where `g_dg(x) = (g(x), g'(x))`: steps until one
/// is below `rel_tol · |x|`, at most `max_iter` of them, else
/// [`RootError::NoConvergence`] with the last two iterates. For roots whose neighbourhood is
/// known (tabulated starts, asymptotes), so no bracket is kept.
pub fn newton(
    g_dg: impl Fn(f64) -> (f64, f64),
    x0: f64,
    max_iter: usize,
    rel_tol: f64,
) -> Result<f64, RootError> {
    let mut x = x0;
    for _ in 0..max_iter {
        let (g, dg) = g_dg(x);
        if g == 0.0 {
            return Ok(x);
        }
        let step = g / dg;
        let next = x - step;
        if !next.is_finite() {
            break;
        }
        x = next;
        if step.abs() <= rel_tol * x.abs() {
            return Ok(x);
        }
    }
    let (g, dg) = g_dg(x);
    let other = x - g / dg;
    Err(RootError::NoConvergence {
        lo: x.min(other),
        hi: x.max(other),
        steps: max_iter,
    })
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

    #[test]
    fn bisection_reaches_adjacent_doubles_across_the_whole_range_and_newton_reports_its_cap() {
        // A root near 1e-300 in a bracket reaching 1e300: about 2,000 halvings.
        let r = bisect(|x| x - 1e-300, 0.0, 1e300).unwrap();
        assert!((r / 1e-300 - 1.0).abs() < 1e-15, "{r:e}");
        assert!(matches!(
            bisect(|x| x - 3.0, 0.0, 1.0),
            Err(RootError::NotBracketed { .. })
        ));
        let sqrt2 = newton(|x| (x * x - 2.0, 2.0 * x), 1.0, 50, 1e-15).unwrap();
        assert!((sqrt2 - 2f64.sqrt()).abs() <= 2.0 * f64::EPSILON);
        // No real root: Newton wanders and says so after its cap.
        let e = newton(|x| (x * x + 1.0, 2.0 * x), 0.5, 30, 1e-15).unwrap_err();
        assert!(
            matches!(e, RootError::NoConvergence { steps: 30, .. }),
            "{e}"
        );
    }

    fn end(x: f64, f: impl Fn(f64) -> f64) -> End<usize> {
        End {
            x,
            f: f(x),
            state: 0,
        }
    }

    #[test]
    fn illinois_converges_superlinearly_carries_state_and_says_why_it_stopped() {
        // A root of a function regula falsi alone creeps towards (strongly convex).
        let f = |x: f64| x.powi(8) - 0.5;
        let root = 0.5f64.powf(1.0 / 8.0);
        let r = illinois(
            |x, lo: &End<usize>, hi: &End<usize>| {
                Ok::<_, ()>(Some((f(x), lo.state.max(hi.state) + 1)))
            },
            end(0.0, f),
            end(1.0, f),
            1e-13,
            100,
        )
        .unwrap();
        assert_eq!(r.stop, Stop::Converged);
        assert!(
            r.lo.x <= root && root <= r.hi.x && r.hi.x - r.lo.x <= 2e-13,
            "{r:?}"
        );
        assert!(r.evaluations < 30, "{} evaluations", r.evaluations);
        // The state is what the evaluations made of it: one more at each step.
        assert_eq!(r.last.state, r.evaluations);
        // The cap, a failure, an error, an exact zero and no bracket.
        let capped = illinois(
            |x, _: &End<usize>, _: &End<usize>| Ok::<_, ()>(Some((f(x), 0))),
            end(0.0, f),
            end(1.0, f),
            0.0,
            3,
        )
        .unwrap();
        assert_eq!((capped.stop, capped.evaluations), (Stop::Iterations, 3));
        let failed = illinois(
            |x, _: &End<usize>, _: &End<usize>| Ok::<_, ()>((x < 0.5).then_some((f(x), 0))),
            end(0.0, f),
            end(1.0, f),
            1e-12,
            100,
        )
        .unwrap();
        assert!(
            matches!(failed.stop, Stop::Failed { x } if x >= 0.5),
            "{failed:?}"
        );
        let err = illinois(
            |_, _: &End<usize>, _: &End<usize>| Err::<Option<(f64, usize)>, _>("no"),
            end(0.0, f),
            end(1.0, f),
            1e-12,
            100,
        );
        assert_eq!(err.unwrap_err(), "no");
        let g = |x: f64| x - 0.25;
        let zero = illinois(
            |x, _: &End<usize>, _: &End<usize>| Ok::<_, ()>(Some((g(x), 0))),
            end(0.0, g),
            end(0.5, g),
            0.0,
            100,
        )
        .unwrap();
        assert_eq!((zero.stop, zero.last.x), (Stop::Zero, 0.25));
        let none = illinois(
            |x, _: &End<usize>, _: &End<usize>| Ok::<_, ()>(Some((f(x), 0))),
            end(0.95, f),
            end(1.0, f),
            0.0,
            100,
        )
        .unwrap();
        assert_eq!((none.stop, none.evaluations), (Stop::NotBracketed, 0));
    }
}
