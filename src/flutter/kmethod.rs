//! The k-method (V-g method) as a cross-check of the p-k flutter speed, cantilever case
//! (`docs/method.md` §"k-method").
//!
//! The harmonic flutter equation with an artificial structural damping `g` on the stiffness,
//! `(−ω² (M + A(k)) + (1 + ig) K) q = 0`, is, for each reduced frequency `k`, the linear
//! eigenproblem `(M + A(k)) q = Z K q` with `Z = (1 + ig)/ω²`. With the model's own
//! structural damping `K` is `K diag(1 + i g_j)` (`docs/method.md` §"Structural damping"),
//! so that the artificial `g` is what the structure would need beyond its own. Each eigenvalue gives
//! `ω = 1/√Re Z`, `g = Im Z / Re Z` and the speed `V = ω b_ref / k`. Only the points with
//! `g = 0` are physical (there the p-k root has σ = 0 and the two methods coincide); `g > 0`
//! is the damping the structure would need to be neutral, so a branch whose `g` crosses zero
//! from negative to positive as the speed increases is a flutter point.
//!
//! The problem is solved in the symmetric scaling `K^{-1/2} (M + A) K^{-1/2}`, on a logarithmic
//! grid of k from high (low speed) to low (high speed). Roots are tracked from one k to the
//! next by eigenvector continuity (MAC, optimal one-to-one assignment), and each crossing is
//! refined by the Illinois iteration on `g(k)` of that branch, the root at each trial `k`
//! being the one whose eigenvector correlates best with the branch's.

use super::FlutterError;
use super::pk::FlutterPoint;
use super::strips::ModalAero;
use super::track::{C64, CMatrix, CVector, assign, eigenvalues_complex, mac, null_vector};
use crate::model::{AeroField, Field};
use crate::model::{FieldError, Rule, Value};
use crate::roots;

/// Default number of reduced frequencies.
pub const DEFAULT_K_POINTS: usize = 400;
/// |g| below this is neutral.
const G_TOL: f64 = 1e-9;
/// The k range ([`k_range`]): its ends relative to the modes, and its density.
const K_HIGH: f64 = 20.0;
const K_LOW: f64 = 0.01;
const POINTS_PER_DECADE: f64 = 80.0;

/// One k-method branch over the k grid; `None` where the eigenvalue has `Re Z ≤ 0` (no real
/// frequency).
#[derive(Debug, Clone, PartialEq)]
pub struct KBranch {
    /// The wind-off mode it starts from (`Mode::n`).
    pub mode: usize,
    pub wind_off_omega: f64,
    /// rad/s.
    pub omega: Vec<Option<f64>>,
    pub speed: Vec<Option<f64>>,
    /// Artificial damping g.
    pub damping: Vec<Option<f64>>,
}

/// The k-method sweep.
#[derive(Debug, Clone)]
pub struct KMethod {
    /// The reduced frequencies, descending.
    pub k: Vec<f64>,
    pub branches: Vec<KBranch>,
    /// The lowest-speed crossing of g = 0 from negative to positive with increasing speed, at
    /// or below `speed_max`.
    pub flutter: Option<FlutterPoint>,
}

struct KSystem<'a> {
    modal: &'a ModalAero,
    /// K^{-1/2} (diagonal).
    s: Vec<f64>,
}

/// One eigenpair at one k.
#[derive(Debug, Clone)]
struct KRoot {
    z: C64,
    /// Modal coordinates, unit norm.
    q: CVector,
}

impl<'a> KSystem<'a> {
    fn roots(&self, k: f64) -> Result<Vec<KRoot>, FlutterError> {
        let n = self.modal.n();
        let a = self.modal.matrix(k).to_complex();
        // With structural damping the stiffness is K diag(1 + i g): row i of the scaled
        // problem is divided by (1 + i g_i), so that g = 0 of the eigenvalue is the neutral
        // point of the damped structure.
        let g = CMatrix::from_fn(n, n, |i, j| {
            let m = if i == j {
                C64::new(1.0, 0.0)
            } else {
                C64::new(0.0, 0.0)
            };
            let damped = C64::new(1.0, self.modal.structural_damping[i]);
            (m + a[(i, j)]) * (self.s[i] * self.s[j]) / damped
        });
        let z = eigenvalues_complex(g.clone(), "k-method eigenproblem")?;
        z.into_iter()
            .map(|zi| {
                let shifted = &g - CMatrix::identity(n, n) * zi;
                let y = null_vector(&shifted).ok_or(FlutterError::NonFinite {
                    what: "a k-method eigenvector",
                })?;
                let mut q = CVector::from_fn(n, |i, _| y[i] * self.s[i]);
                let norm = q.norm();
                q /= C64::new(norm, 0.0);
                Ok(KRoot { z: zi, q })
            })
            .collect()
    }
}

fn point(z: C64, k: f64, b_ref: f64) -> Option<(f64, f64, f64)> {
    if z.re > 0.0 && z.re.is_finite() && z.im.is_finite() {
        let omega = 1.0 / z.re.sqrt();
        Some((omega, omega * b_ref / k, z.im / z.re))
    } else {
        None
    }
}

/// Run the k-method on at least `k_points` reduced frequencies spanning the range given by the
/// modes ([`k_range`]) and report its lowest crossing at or below `speed_max`.
pub fn k_method(
    modal: &ModalAero,
    speed_max: f64,
    k_points: usize,
) -> Result<KMethod, FlutterError> {
    k_method_around(modal, speed_max, k_points, None)
}

/// The reduced frequencies searched: from `K_HIGH · ω_max/ω_min` (where every branch is at a
/// small fraction of the speed `ω_min b_ref` the modes set) down to `K_LOW · ω_min/ω_max` (a
/// speed a hundred times `ω_max b_ref`), widened to a factor 4 either side of `anchor` (the
/// p-k flutter point's k) when it lies outside. Nothing depends on the highest speed of the
/// sweep.
pub fn k_range(modal: &ModalAero, anchor: Option<f64>) -> (f64, f64) {
    let w_lo = modal.omega.iter().cloned().fold(f64::MAX, f64::min);
    let w_hi = modal.omega.iter().cloned().fold(0.0, f64::max);
    let ratio = (w_hi / w_lo).max(1.0);
    let (mut lo, mut hi) = (K_LOW / ratio, K_HIGH * ratio);
    if let Some(k) = anchor.filter(|k| k.is_finite() && *k > 0.0) {
        lo = lo.min(0.25 * k);
        hi = hi.max(4.0 * k);
    }
    (lo, hi)
}

/// [`k_method`] with the range widened around `anchor`, the reduced frequency of the p-k
/// flutter point if there is one.
pub fn k_method_around(
    modal: &ModalAero,
    speed_max: f64,
    k_points: usize,
    anchor: Option<f64>,
) -> Result<KMethod, FlutterError> {
    let rigid = modal.rigid_count();
    if rigid > 0 {
        return Err(FlutterError::NeedsCantilever {
            what: "the k-method",
            case: modal.case,
            rigid,
        });
    }
    if !(speed_max.is_finite() && speed_max > 0.0) {
        return Err(FlutterError::Field(FieldError::new(
            Field::Aero(AeroField::SpeedMax),
            Rule::FinitePositive,
            Some(Value::Real(speed_max)),
        )));
    }
    let n = modal.n();
    let sys = KSystem {
        modal,
        s: modal.omega.iter().map(|w| 1.0 / w).collect(),
    };
    let b = modal.b_ref;
    let (k_lo, k_hi) = k_range(modal, anchor);
    let decades = (k_hi / k_lo).log10();
    let m = k_points
        .max((POINTS_PER_DECADE * decades).ceil() as usize)
        .max(2);
    let ks: Vec<f64> = (0..m)
        .map(|i| k_hi * (k_lo / k_hi).powf(i as f64 / (m - 1) as f64))
        .collect();

    // Track.
    let mut prev: Vec<CVector> = (0..n)
        .map(|b| CVector::from_fn(n, |i, _| C64::new(if i == b { 1.0 } else { 0.0 }, 0.0)))
        .collect();
    let mut tracked: Vec<Vec<KRoot>> = Vec::with_capacity(m);
    for &k in &ks {
        let roots = sys.roots(k)?;
        let cost: Vec<Vec<f64>> = prev
            .iter()
            .map(|p| roots.iter().map(|r| 1.0 - mac(p, &r.q)).collect())
            .collect();
        let a = assign(&cost);
        let ordered: Vec<KRoot> = a.iter().map(|&c| roots[c].clone()).collect();
        prev = ordered.iter().map(|r| r.q.clone()).collect();
        tracked.push(ordered);
    }

    let branches: Vec<KBranch> = (0..n)
        .map(|br| {
            let pts: Vec<Option<(f64, f64, f64)>> = tracked
                .iter()
                .zip(&ks)
                .map(|(r, &k)| point(r[br].z, k, b))
                .collect();
            KBranch {
                mode: modal.mode_numbers[br],
                wind_off_omega: modal.omega[br],
                omega: pts.iter().map(|p| p.map(|v| v.0)).collect(),
                speed: pts.iter().map(|p| p.map(|v| v.1)).collect(),
                damping: pts.iter().map(|p| p.map(|v| v.2)).collect(),
            }
        })
        .collect();

    // Crossings of g = 0, stable to unstable with increasing speed.
    let mut flutter: Option<FlutterPoint> = None;
    for (br, branch) in branches.iter().enumerate() {
        for j in 0..m - 1 {
            let (Some(g0), Some(g1), Some(v0), Some(v1)) = (
                branch.damping[j],
                branch.damping[j + 1],
                branch.speed[j],
                branch.speed[j + 1],
            ) else {
                continue;
            };
            let crosses =
                (g0 < -G_TOL && g1 > G_TOL && v1 > v0) || (g0 > G_TOL && g1 < -G_TOL && v1 < v0);
            if !crosses {
                continue;
            }
            if let Some(fp) = refine(
                &sys,
                br,
                (ks[j], &tracked[j][br]),
                (ks[j + 1], &tracked[j + 1][br]),
            )? && fp.speed <= speed_max
                && flutter.is_none_or(|f| fp.speed < f.speed)
            {
                flutter = Some(fp);
            }
        }
    }
    Ok(KMethod {
        k: ks,
        branches,
        flutter,
    })
}

/// g(k) = 0 between two tracked roots of one branch: the Illinois iteration
/// ([`roots::illinois`]) on g of the root that continues the branch at each trial `k`, the
/// one best correlated (MAC) with the roots at both ends of the current bracket.
fn refine(
    sys: &KSystem,
    branch: usize,
    (ka, ra): (f64, &KRoot),
    (kb, rb): (f64, &KRoot),
) -> Result<Option<FlutterPoint>, FlutterError> {
    let g = |r: &KRoot| r.z.im / r.z.re;
    let a = roots::End {
        x: ka,
        f: g(ra),
        state: ra.clone(),
    };
    let b = roots::End {
        x: kb,
        f: g(rb),
        state: rb.clone(),
    };
    let found = roots::illinois(
        |k, lo: &roots::End<KRoot>, hi: &roots::End<KRoot>| {
            let roots = sys.roots(k)?;
            let rc = roots.into_iter().filter(|r| r.z.re > 0.0).max_by(|x, y| {
                let sx = mac(&lo.state.q, &x.q) + mac(&hi.state.q, &x.q);
                let sy = mac(&lo.state.q, &y.q) + mac(&hi.state.q, &y.q);
                sx.total_cmp(&sy)
            });
            Ok::<_, FlutterError>(rc.map(|r| (g(&r), r)))
        },
        a,
        b,
        1e-13,
        100,
    )?;
    // The branch lost (no root continues it), or no sign change to refine.
    if matches!(
        found.stop,
        roots::Stop::Failed { .. } | roots::Stop::NotBracketed
    ) {
        return Ok(None);
    }
    let (b, best) = (found.last.x, found.last.state);
    let Some((omega, speed, _)) = point(best.z, b, sys.modal.b_ref) else {
        return Ok(None);
    };
    Ok(Some(FlutterPoint {
        reduced_frequency: b,
        ..FlutterPoint::new(sys.modal, branch, speed, omega)
    }))
}
