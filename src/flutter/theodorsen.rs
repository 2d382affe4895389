//! Theodorsen's lift-deficiency function for harmonic motion of a thin aerofoil in
//! incompressible flow (`docs/method.md` §"Section forces"),
//!
//! ```text
//! C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k)),    H_n⁽²⁾ = J_n − i Y_n,
//! ```
//!
//! with `k = ωb/V` the reduced frequency on the semichord `b`. It falls from 1 (steady flow,
//! k = 0) to ½ (k → ∞), with a lagging phase in between.
//!
//! The Bessel functions of the first and second kind, orders 0 and 1, come from the `libm`
//! crate (maintained by the Rust project inside `compiler-builtins`, already in this crate's
//! dependency tree through nalgebra's numeric stack). It ports the FreeBSD/musl `j0`, `j1`, `y0`,
//! `y1`: rational approximations below x = 2 and Hankel's asymptotic form with rational
//! corrections above, correct to about one unit in the last place in absolute terms. The tests
//! below check them against tables and against independent power-series and asymptotic sums
//! (to 1e-12); `tests/all/flutter.rs` checks C(k) against published values.

use nalgebra::Complex;

/// Euler–Mascheroni constant γ.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;
/// Below this reduced frequency the two-term small-k expansion of C(k) is used: its error,
/// of order k² ln²k, is far below rounding there, while the Hankel-function quotient would
/// divide numbers of size 1/k².
const SMALL_K: f64 = 1e-12;

/// Bessel function of the first kind, order 0.
pub fn j0(x: f64) -> f64 {
    libm::j0(x)
}

/// Bessel function of the first kind, order 1.
pub fn j1(x: f64) -> f64 {
    libm::j1(x)
}

/// Bessel function of the second kind (Weber/Neumann), order 0; x > 0.
pub fn y0(x: f64) -> f64 {
    libm::y0(x)
}

/// Bessel function of the second kind (Weber/Neumann), order 1; x > 0.
pub fn y1(x: f64) -> f64 {
    libm::y1(x)
}

/// Theodorsen's function C(k) = F + iG for a reduced frequency k ≥ 0.
///
/// `C(0) = 1` (the steady limit) and `C(∞) = ½`; a negative or NaN argument is treated as 0
/// (callers never pass one), so the result is always finite.
pub fn theodorsen(k: f64) -> Complex<f64> {
    if k.is_nan() || k <= 0.0 {
        return Complex::new(1.0, 0.0);
    }
    if k == f64::INFINITY {
        return Complex::new(0.5, 0.0);
    }
    if k < SMALL_K {
        // C ≈ 1 − πk/2 + i k (ln(k/2) + γ).
        return Complex::new(
            1.0 - std::f64::consts::FRAC_PI_2 * k,
            k * ((0.5 * k).ln() + EULER_GAMMA),
        );
    }
    let (bj0, bj1, by0, by1) = (j0(k), j1(k), y0(k), y1(k));
    // H1 = J1 − iY1; H1 + iH0 = (J1 + Y0) + i(J0 − Y1).
    let num = Complex::new(bj1, -by1);
    let den = Complex::new(bj1 + by0, bj0 - by1);
    let c = num / den;
    if c.re.is_finite() && c.im.is_finite() {
        c
    } else {
        // Only reachable for arguments so large that the Bessel values underflow.
        Complex::new(0.5, 0.0)
    }
}

/// Theodorsen's function and its derivative, `(C(k), dC/dk)`, for `k > 0`. With
/// `H₀' = −H₁` and `H₁' = H₀ − H₁/k`,
/// `C' = i (H₀² + H₁² − H₀H₁/k) / (H₁ + iH₀)²` (`docs/method.md` §"Flutter sensitivities");
/// below [`SMALL_K`] the derivative of the two-term expansion.
pub fn theodorsen_with_derivative(k: f64) -> (Complex<f64>, Complex<f64>) {
    if k.is_nan() || k <= 0.0 || !k.is_finite() {
        return (theodorsen(k), Complex::new(0.0, 0.0));
    }
    if k < SMALL_K {
        let c = theodorsen(k);
        let d = Complex::new(
            -std::f64::consts::FRAC_PI_2,
            (0.5 * k).ln() + EULER_GAMMA + 1.0,
        );
        return (c, d);
    }
    let (bj0, bj1, by0, by1) = (j0(k), j1(k), y0(k), y1(k));
    let h0 = Complex::new(bj0, -by0);
    let h1 = Complex::new(bj1, -by1);
    let i = Complex::new(0.0, 1.0);
    let den = h1 + i * h0;
    let c = h1 / den;
    let d = i * (h0 * h0 + h1 * h1 - h0 * h1 / k) / (den * den);
    if c.re.is_finite() && c.im.is_finite() && d.re.is_finite() && d.im.is_finite() {
        (c, d)
    } else {
        (Complex::new(0.5, 0.0), Complex::new(0.0, 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Power series about 0 (accurate to ~1e-14 absolute for x ≤ 8, a few 1e-12 at 14: the
    /// largest term is about e^x / (πx)).
    fn series(x: f64) -> (f64, f64, f64, f64) {
        let h = 0.5 * x;
        let h2 = h * h;
        let ln = h.ln() + EULER_GAMMA;
        // J0, J1 and the harmonic sums for Y0, Y1.
        let (mut j0s, mut j1s, mut y0s, mut y1s) = (0.0, 0.0, 0.0, 0.0);
        // t0 = (-1)^m h^{2m}/(m!)², t1 = (-1)^m h^{2m+1}/(m!(m+1)!)
        let mut t0 = 1.0;
        let mut t1 = h;
        let mut harm = 0.0; // H_m
        for m in 0..200 {
            let mf = m as f64;
            if m > 0 {
                t0 *= -h2 / (mf * mf);
                t1 *= -h2 / (mf * (mf + 1.0));
                harm += 1.0 / mf;
            }
            j0s += t0;
            j1s += t1;
            // Y0 sum: Σ_{m≥1} (−1)^{m+1} H_m h^{2m}/(m!)² = −Σ H_m t0.
            y0s -= harm * t0;
            // Y1 sum: ψ(m+1) + ψ(m+2) = 2H_m + 1/(m+1) − 2γ.
            y1s += (2.0 * harm + 1.0 / (mf + 1.0) - 2.0 * EULER_GAMMA) * t1;
            if t0.abs() < 1e-30 && t1.abs() < 1e-30 && m > 2 {
                break;
            }
        }
        let y0v = (2.0 / PI) * (ln * j0s + y0s);
        let y1v = -2.0 / (PI * x) + (2.0 / PI) * h.ln() * j1s - y1s / PI;
        (j0s, j1s, y0v, y1v)
    }

    /// Hankel's asymptotic expansion (accurate to ~1e-13 for x ≥ 14).
    fn asymptotic(x: f64) -> (f64, f64, f64, f64) {
        let pq = |nu: f64| {
            let mu = 4.0 * nu * nu;
            let (mut p, mut q) = (0.0, 0.0);
            let mut term = 1.0; // a_k / x^k
            let mut last = f64::MAX;
            for k in 0..200 {
                if k > 0 {
                    let odd = (2 * k - 1) as f64;
                    term *= (mu - odd * odd) / (k as f64 * 8.0 * x);
                }
                if term.abs() > last {
                    break;
                }
                last = term.abs();
                let sign = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
                if k % 2 == 0 {
                    p += sign * term;
                } else {
                    q += sign * term;
                }
            }
            (p, q)
        };
        let amp = (2.0 / (PI * x)).sqrt();
        let f = |nu: f64| {
            let (p, q) = pq(nu);
            let chi = x - (0.5 * nu + 0.25) * PI;
            let (s, c) = chi.sin_cos();
            (amp * (p * c - q * s), amp * (p * s + q * c))
        };
        let (j0v, y0v) = f(0.0);
        let (j1v, y1v) = f(1.0);
        (j0v, j1v, y0v, y1v)
    }

    fn reference(x: f64) -> (f64, f64, f64, f64) {
        if x <= 14.0 { series(x) } else { asymptotic(x) }
    }

    #[test]
    fn bessel_functions_match_tables() {
        let tab = [
            (
                1.0,
                0.765_197_686_6,
                0.440_050_585_7,
                0.088_256_964_2,
                -0.781_212_821_3,
            ),
            (
                10.0,
                -0.245_935_764_5,
                0.043_472_746_2,
                0.055_671_167_3,
                0.249_015_424_2,
            ),
        ];
        for (x, tj0, tj1, ty0, ty1) in tab {
            assert!((j0(x) - tj0).abs() < 1e-10, "J0({x})");
            assert!((j1(x) - tj1).abs() < 1e-10, "J1({x})");
            assert!((y0(x) - ty0).abs() < 1e-10, "Y0({x})");
            assert!((y1(x) - ty1).abs() < 1e-10, "Y1({x})");
        }
    }

    #[test]
    fn bessel_functions_match_independent_sums_from_1e_6_to_100() {
        let n = 400;
        for i in 0..=n {
            let x = 1e-6 * (1e8f64).powf(i as f64 / n as f64);
            let (rj0, rj1, ry0, ry1) = reference(x);
            // Absolute error scaled by the envelope of the function (√(2/πx) for large x,
            // 1/x for Y1 near 0): near a zero "relative" has no meaning.
            let env = (2.0 / (PI * x)).sqrt().min(1.0);
            // The power series itself loses digits as x grows (its largest term is ~e^x/πx);
            // between 8 and 14 neither reference is better than a few 1e-12.
            let tol = if (8.0..=14.0).contains(&x) {
                2e-11
            } else {
                1e-12
            };
            for (got, want, what, scale) in [
                (j0(x), rj0, "J0", env),
                (j1(x), rj1, "J1", env),
                (y0(x), ry0, "Y0", env.max(ry0.abs())),
                (y1(x), ry1, "Y1", env.max(ry1.abs())),
            ] {
                assert!(
                    (got - want).abs() <= tol * scale,
                    "{what}({x}) = {got}, reference {want}"
                );
            }
            // Wronskian J1 Y0 − J0 Y1 = 2/(πx).
            let w = j1(x) * y0(x) - j0(x) * y1(x);
            let exact = 2.0 / (PI * x);
            assert!((w - exact).abs() <= 1e-12 * exact, "Wronskian at {x}");
        }
    }

    #[test]
    fn theodorsen_limits() {
        assert_eq!(theodorsen(0.0), Complex::new(1.0, 0.0));
        let c = theodorsen(1e-9);
        assert!((c - Complex::new(1.0, 0.0)).norm() < 1e-7);
        // Small-k expansion agrees with the Hankel quotient where both are accurate.
        for k in [1e-6, 1e-5] {
            let exact = theodorsen(k);
            let approx = Complex::new(1.0 - PI / 2.0 * k, k * ((0.5 * k).ln() + EULER_GAMMA));
            assert!(
                (exact - approx).norm() < 20.0 * k * k * (k.ln()).powi(2),
                "k = {k}"
            );
        }
        // Continuous across the switch to the expansion.
        let below = theodorsen(SMALL_K * 0.999_999);
        let above = theodorsen(SMALL_K * 1.000_001);
        assert!((below - above).norm() < 1e-15);
        let c = theodorsen(1e4);
        assert!((c - Complex::new(0.5, 0.0)).norm() < 1e-4);
        assert!((theodorsen(f64::INFINITY) - Complex::new(0.5, 0.0)).norm() == 0.0);
        // Large-k behaviour: G ≈ −1/(8k).
        let k = 100.0;
        assert!((theodorsen(k).im + 1.0 / (8.0 * k)).abs() < 1e-5);
    }

    #[test]
    fn the_derivative_is_the_slope_of_the_function() {
        for k in [1e-3, 0.05, 0.3, 1.0, 4.0, 30.0] {
            let (c, d) = theodorsen_with_derivative(k);
            assert!((c - theodorsen(k)).norm() < 1e-15);
            let h = 1e-5 * k;
            let fd = (theodorsen(k + h) - theodorsen(k - h)) / (2.0 * h);
            assert!(
                (d - fd).norm() <= 1e-7 * d.norm().max(1e-3),
                "k {k}: {d} vs {fd}"
            );
        }
    }

    #[test]
    fn theodorsen_from_independent_bessel_sums_to_1e_10() {
        let n = 300;
        for i in 0..=n {
            let k = 1e-6 * (1e8f64).powf(i as f64 / n as f64);
            let (bj0, bj1, by0, by1) = reference(k);
            let c_ref = Complex::new(bj1, -by1) / Complex::new(bj1 + by0, bj0 - by1);
            let c = theodorsen(k);
            assert!(
                (c - c_ref).norm() <= 1e-10 * c_ref.norm(),
                "C({k}) = {c}, reference {c_ref}"
            );
        }
    }
}
