//! Exact references for uniform wings (`docs/method.md` §"Exact references"):
//!
//! * closed forms for uniform cantilever and free-free beams in bending and torsion
//!   (`docs/method.md` §"Uniform beams"; `docs/reference-cases.md` §"Uniform free-free beam");
//! * the boundary determinant of a uniform wing on a rigid half fuselage, for every case and
//!   coupling, with or without mass coupling
//!   ([`UniformWing`], `docs/method.md` §"Boundary determinant");
//! * Ritz frequencies paired with the exact roots ([`compare`]).

mod error;
pub use error::NoExact;

mod compare;
mod count;
mod uniform;

use std::f64::consts::PI;

pub use compare::{Comparison, Unpaired, compare};
pub use count::MAX_MEMBERS;
pub use uniform::{ExactRoots, UniformWing};

use crate::basis::cantilever_beta;
use crate::roots::newton;

/// ω_n of a uniform cantilever in bending: `β_n² √(EI/(m L⁴))`.
pub fn cantilever_bending(n: usize, ei: f64, m: f64, l: f64) -> f64 {
    cantilever_beta(n).powi(2) * (ei / (m * l.powi(4))).sqrt()
}

/// ω_n of a uniform cantilever in torsion: `(2n−1)π/2 · √(GJ/(Im L²))`.
pub fn cantilever_torsion(n: usize, gj: f64, im: f64, l: f64) -> f64 {
    (2.0 * n as f64 - 1.0) * PI / 2.0 * (gj / (im * l * l)).sqrt()
}

/// Root λ_k of `cos λ cosh λ = 1` (k = 1, 2, …; free-free beam), by Newton's method on
/// `cos λ − 1/cosh λ` from the asymptote (2k + 1)π/2.
pub fn free_free_lambda(k: usize) -> f64 {
    // Newton converges in a few steps for every k (see the test to k = 400); should it
    // ever not, the start is within e^{-λ} of the root.
    free_free_newton(k).unwrap_or_else(|_| free_free_start(k))
}

fn free_free_start(k: usize) -> f64 {
    (2.0 * k as f64 + 1.0) * PI / 2.0
}

fn free_free_newton(k: usize) -> Result<f64, crate::roots::RootError> {
    newton(
        |b| (b.cos() - 1.0 / b.cosh(), -b.sin() + b.tanh() / b.cosh()),
        free_free_start(k),
        60,
        1e-15,
    )
}

/// ω_k of a uniform free-free beam of total length 2L in bending: `(λ_k/2)² √(EI/(m L⁴))`.
/// Odd k are symmetric about the centre, even k antisymmetric.
pub fn free_free_bending(k: usize, ei: f64, m: f64, l: f64) -> f64 {
    (free_free_lambda(k) / 2.0).powi(2) * (ei / (m * l.powi(4))).sqrt()
}

/// ω_k of a uniform free-free shaft of total length 2L in torsion: `kπ/(2L) √(GJ/Im)`.
/// Even k are symmetric about the centre, odd k antisymmetric.
pub fn free_free_torsion(k: usize, gj: f64, im: f64, l: f64) -> f64 {
    k as f64 * PI / (2.0 * l) * (gj / im).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_free_newton_converges_to_k_400() {
        for k in 1..=400 {
            let l = free_free_newton(k).unwrap_or_else(|e| panic!("k = {k}: {e}"));
            assert!((l.cos() - 1.0 / l.cosh()).abs() < 1e-12);
            assert!((l - free_free_start(k)).abs() < 0.02);
        }
    }

    #[test]
    fn free_free_lambdas() {
        let want = [
            4.730_040_745,
            7.853_204_624,
            10.995_607_838,
            14.137_165_491,
            17.278_759_657,
        ];
        for (k, w) in want.iter().enumerate() {
            assert!((free_free_lambda(k + 1) - w).abs() < 1e-8);
        }
    }
}
