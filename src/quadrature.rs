//! Spanwise integration: Gauss–Legendre on each station interval, with a panel count and rule
//! order that grow with the highest wavenumber kept (METHOD.md, "Matrices", integration note).
//!
//! The station table is piecewise linear, so each interval between two rows is integrated on
//! its own; a zero-length interval (a step, two rows at one x) contributes nothing.

use std::sync::OnceLock;

/// Largest phase (radians of the integrand's highest wavenumber) one panel may span.
const MAX_PANEL_PHASE: f64 = 5.0;

/// Gauss–Legendre nodes and weights on [-1, 1], found by Newton's method on P_n.
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

fn rule(n: usize) -> &'static (Vec<f64>, Vec<f64>) {
    static R6: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    static R8: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    static R10: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    match n {
        6 => R6.get_or_init(|| gauss_legendre(6)),
        8 => R8.get_or_init(|| gauss_legendre(8)),
        _ => R10.get_or_init(|| gauss_legendre(10)),
    }
}

/// Quadrature points over 0 ≤ ξ ≤ 1 that respect the station intervals.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Point coordinates ξ.
    pub xi: Vec<f64>,
    /// Weights (sum to 1).
    pub w: Vec<f64>,
    /// For each point: the station interval `k` (rows k and k+1) and the local parameter t.
    pub at: Vec<(usize, f64)>,
    /// The station coordinates the rule was built for.
    pub station_x: Vec<f64>,
    /// The integrand wavenumber it was sized for.
    pub wavenumber: f64,
}

impl Rule {
    /// A rule exact to rounding for products of linear properties with two shape functions of
    /// wavenumber up to `basis_wavenumber` each (so the integrand has twice that).
    pub fn new(station_x: &[f64], basis_wavenumber: f64) -> Rule {
        let k = 2.0 * basis_wavenumber.max(1.0);
        let mut r = Rule {
            xi: Vec::new(),
            w: Vec::new(),
            at: Vec::new(),
            station_x: station_x.to_vec(),
            wavenumber: basis_wavenumber,
        };
        for (i, pair) in station_x.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            let h = b - a;
            if h <= 0.0 {
                continue;
            }
            let panels = ((k * h) / MAX_PANEL_PHASE).ceil().max(1.0) as usize;
            let phase = k * h / panels as f64;
            let order = if phase <= 1.0 {
                6
            } else if phase <= 2.5 {
                8
            } else {
                10
            };
            let (gx, gw) = rule(order);
            let hp = h / panels as f64;
            for p in 0..panels {
                let a0 = a + p as f64 * hp;
                for (x, w) in gx.iter().zip(gw) {
                    let xi = a0 + 0.5 * hp * (x + 1.0);
                    r.xi.push(xi);
                    r.w.push(0.5 * hp * w);
                    r.at.push((i, (xi - a) / h));
                }
            }
        }
        r
    }

    pub fn len(&self) -> usize {
        self.xi.len()
    }

    pub fn is_empty(&self) -> bool {
        self.xi.is_empty()
    }

    /// Whether this rule serves stations at `station_x` for a basis of `basis_wavenumber`.
    pub fn fits(&self, station_x: &[f64], basis_wavenumber: f64) -> bool {
        self.wavenumber == basis_wavenumber && self.station_x == station_x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [6, 8, 10] {
            let (x, w) = rule(n);
            for deg in 0..(2 * n) {
                let q: f64 = x.iter().zip(w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!((q - exact).abs() < 1e-14, "n={n} deg={deg}: {q} vs {exact}");
            }
        }
    }

    #[test]
    fn rule_skips_steps_and_weights_sum_to_one() {
        let r = Rule::new(&[0.0, 0.3, 0.3, 1.0], 20.0);
        let total: f64 = r.w.iter().sum();
        assert!((total - 1.0).abs() < 1e-14);
        assert!(r.at.iter().all(|&(k, _)| k != 1));
    }
}
