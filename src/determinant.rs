//! The characteristic determinant `D(ω) = det(M_r − K_r/ω²)` and its zeros
//! (`docs/method.md` §"Determinant and Sturm count").
//!
//! Its value spans many decades, so it is carried as a sign and a base-10 logarithm
//! ([`SignedLog`]), normalized by `det(M_r)`: `D(ω)/det(M_r) = Π (1 − ω_i²/ω²)`.
//!
//! Two routes evaluate it:
//! * **LU** (the paper's Crout method): factor `M_r − K_r/ω²` at every ω;
//! * **tridiagonal**: reduce the flexibility form `A` (eigenvalues `μ_i = 1/ω_i²`, see
//!   [`crate::eigen`]) once to `T = Qᵀ A Q`; then `D(ω)/det(M_r) = det(T − I/ω²)/det(T)` is an
//!   O(n) recurrence, and the signs of its pivots count the eigenvalues `μ_i < 1/ω²`, so the
//!   roots below ω are the rest (Sturm sequence): no root can hide between two sweep points.
//!
//! Rigid-body roots (ω = 0) contribute the factor 1 and are counted from the structure; the
//! infinite roots of massless directions are not in the pencil at all.

use nalgebra::SymmetricTridiagonal;

use crate::eigen::Pencil;
pub use crate::linalg::{SignedLog, lu_determinant, lu_determinant_in_place};
use crate::model::ParseNameError;
use crate::roots;
use crate::roots::RootError;

/// Halvings at most of the sweep's first point while elastic roots lie below it (every root
/// is positive, and 1100 halvings reach below the smallest positive double).
const MAX_HALVINGS: usize = 1100;
/// Bisection on the Sturm count stops when a piece is narrower than this (relative): the
/// roots left in it are coincident to rounding, a repeated root.
const REPEATED_WIDTH: f64 = 1e-14;

/// The closed form `Π (1 − ω_i²/ω²)` from known eigenvalues ω_i².
pub fn product_form(omega2: &[f64], omega: f64) -> SignedLog {
    let w2 = omega * omega;
    let mut sign = 1.0;
    let mut log10 = 0.0;
    for &l in omega2 {
        let f = 1.0 - l / w2;
        if f == 0.0 {
            return SignedLog::ZERO;
        }
        if f < 0.0 {
            sign = -sign;
        }
        log10 += f.abs().log10();
    }
    SignedLog { sign, log10 }
}

/// The LU route: `det(M − K/ω²) / det(M)` factored afresh at every ω.
#[derive(Debug, Clone)]
pub struct LuRoute {
    n: usize,
    m: Vec<f64>,
    k: Vec<f64>,
    log10_det_m: f64,
    scratch: std::cell::RefCell<Vec<f64>>,
}

impl LuRoute {
    pub fn new(p: &Pencil) -> LuRoute {
        let n = p.len();
        LuRoute {
            n,
            m: p.m().as_slice().to_vec(),
            k: p.k().as_slice().to_vec(),
            log10_det_m: p.ln_det_m() / std::f64::consts::LN_10,
            scratch: std::cell::RefCell::new(vec![0.0; n * n]),
        }
    }

    /// `D(ω)/det(M_r)`. Below ω = 1 (where `1/ω²` could overflow) the matrix is
    /// `ω² M − K`, and the determinant is corrected by `ω^{−2n}`.
    pub fn normalized(&self, omega: f64) -> SignedLog {
        let mut a = self.scratch.borrow_mut();
        let w2 = omega * omega;
        let (cm, ck, log10_c) = if w2 >= 1.0 {
            (1.0, 1.0 / w2, 0.0)
        } else {
            (w2, 1.0, -2.0 * omega.log10())
        };
        for ((x, m), k) in a.iter_mut().zip(&self.m).zip(&self.k) {
            *x = m * cm - k * ck;
        }
        let d = lu_determinant_in_place(&mut a, self.n);
        SignedLog {
            sign: d.sign,
            log10: d.log10 + self.n as f64 * log10_c - self.log10_det_m,
        }
    }
}

/// The tridiagonal route: `T = Qᵀ A Q` of the flexibility form, computed once.
#[derive(Debug, Clone)]
pub struct TridiagonalRoute {
    diag: Vec<f64>,
    /// Squares of the off-diagonal entries.
    off2: Vec<f64>,
    /// Gershgorin bound on the largest eigenvalue `μ`.
    bound: f64,
    /// `log10 det T = Σ log10 μ_i`.
    log10_det: f64,
    /// Rigid-body roots, counted below every ω > 0.
    rigid: usize,
    /// The pencil's shift σ: `T` has the eigenvalues `1/(ω_i² + σ)`.
    shift: f64,
    /// With a shift, every elastic ω_i² (from the pencil's eigen-decomposition): below
    /// [`SHIFT_RESOLUTION`]·σ the recurrence cannot tell `1/(ω² + σ)` from `1/σ`, and the value
    /// and count there come from these (a spring-held motion far below the elastic modes).
    low: Vec<f64>,
}

/// Below `ω² = SHIFT_RESOLUTION · σ` the shifted recurrence is not trusted (see
/// [`TridiagonalRoute`]).
const SHIFT_RESOLUTION: f64 = 1e-6;

impl TridiagonalRoute {
    pub fn new(p: &Pencil) -> TridiagonalRoute {
        let c = p.flexibility().clone();
        let n = c.nrows();
        let (diag, off) = match n {
            0 => (vec![], vec![]),
            1 => (vec![c[(0, 0)]], vec![]),
            _ => {
                let t = SymmetricTridiagonal::new(c);
                let (d, o) = t.unpack_tridiagonal();
                (d.iter().cloned().collect(), o.iter().cloned().collect())
            }
        };
        let mut bound: f64 = 0.0;
        for i in 0..n {
            let left = if i > 0 { off[i - 1].abs() } else { 0.0 };
            let right = if i + 1 < n { off[i].abs() } else { 0.0 };
            bound = bound.max(diag[i].abs() + left + right);
        }
        let mut r = TridiagonalRoute {
            diag,
            off2: off.iter().map(|e: &f64| e * e).collect(),
            bound,
            log10_det: 0.0,
            rigid: p.rigid(),
            shift: p.shift(),
            low: Vec::new(),
        };
        if r.shift > 0.0
            && let Ok(e) = p.eigen()
        {
            r.low = e
                .omega2
                .iter()
                .zip(&e.rigid)
                .filter(|(_, rigid)| !**rigid)
                .map(|(w2, _)| *w2)
                .collect();
        }
        // det T = det(T − 0·I), by the same recurrence with the shift zero.
        if n > 0 {
            let (d, _) = r.minors([0.0; 1], [false; 1])[0];
            r.log10_det = d.log10;
        }
        r
    }

    /// `(D(ω)/det(M_r), number of roots ω_i < ω)`, rigid roots included: the pivots of
    /// `T − I/ω²` by a three-term recurrence; `D/det(M_r) = det(T − I/ω²)/det(T)`, and the
    /// count of negative pivots is the number of `μ_i` below `1/ω²`, so the roots below ω are
    /// the other elastic ones plus the rigid ones (Sturm).
    pub fn evaluate(&self, omega: f64) -> (SignedLog, usize) {
        if self.shift > 0.0 && omega * omega < SHIFT_RESOLUTION * self.shift && !self.low.is_empty()
        {
            let below = self.low.iter().filter(|&&w2| w2 < omega * omega).count();
            return (product_form(&self.low, omega), self.rigid + below);
        }
        self.evaluate_lanes([omega; 1])[0]
    }

    /// [`Self::evaluate`] at many ω: four at a time in interleaved lanes, so the latency of one
    /// recurrence hides behind the others.
    pub fn evaluate_many(&self, omegas: &[f64]) -> Vec<(SignedLog, usize)> {
        let mut out = Vec::with_capacity(omegas.len());
        let mut chunks = omegas.chunks_exact(4);
        for c in &mut chunks {
            if self.shift > 0.0 && c[0] * c[0] < SHIFT_RESOLUTION * self.shift {
                out.extend(c.iter().map(|&w| self.evaluate(w)));
                continue;
            }
            out.extend(self.evaluate_lanes([c[0], c[1], c[2], c[3]]));
        }
        out.extend(chunks.remainder().iter().map(|&w| self.evaluate(w)));
        out
    }

    fn evaluate_lanes<const L: usize>(&self, omega: [f64; L]) -> [(SignedLog, usize); L] {
        // With a shift the recurrence runs at ω_σ = √(ω² + σ): det(T − I/ω_σ²)/det T is
        // Π (ω² − ω_i²)/ω_σ², and Π (1 − ω_i²/ω²) differs from it by (ω_σ²/ω²)^n.
        let shifted: [f64; L] = std::array::from_fn(|l| {
            if self.shift > 0.0 {
                (omega[l] * omega[l] + self.shift).sqrt()
            } else {
                omega[l]
            }
        });
        let res = self.minors(shifted, [true; L]);
        let n = self.diag.len();
        std::array::from_fn(|l| {
            let (d, neg) = res[l];
            let correction = if self.shift > 0.0 {
                2.0 * n as f64 * (shifted[l].log10() - omega[l].log10())
            } else {
                0.0
            };
            (
                SignedLog {
                    sign: d.sign,
                    log10: d.log10 - self.log10_det + correction,
                },
                self.rigid + n - neg,
            )
        })
    }

    /// `det(T − s I)` and its count of negative pivots for `L` shifts at once: `s = 1/ω²` for
    /// the lanes marked `inverse`, `s = ω` (used as the shift itself) for the others.
    #[inline(always)]
    fn minors<const L: usize>(
        &self,
        omega: [f64; L],
        inverse: [bool; L],
    ) -> [(SignedLog, usize); L] {
        // Three-term recurrence on the leading minors of (T − sI)/c with c = max(s, bound):
        // p_k = a_k p_{k−1} − f_k p_{k−2}, a_k = (t_k − s)/c, f_k = e²_{k−1}/c², p_0 = 1. The
        // pivots are d_k = p_k/p_{k−1}, so a sign change between p_{k−1} and p_k is a negative
        // pivot. Where s > bound (low ω) the coefficients are written in ω itself,
        // a_k = t_k ω² − 1 and f_k = e² ω⁴, so that nothing overflows however small ω is. No
        // division sits in the dependency chain; the pair (p_{k−1}, p_k) is rescaled by an
        // exact power of two when it grows or shrinks too far.
        const BIG: f64 = 1e150;
        const SCALE: f64 = 1.0 / 1.2676506002282294e30; // 2^-100
        const LOG10_2_100: f64 = 30.102_999_566_398_12; // log10(2^100)
        let bound = self.bound.max(f64::MIN_POSITIVE);
        // Per lane: (multiplier of t, constant, multiplier of e², log10 c).
        let coef: [(f64, f64, f64, f64); L] = std::array::from_fn(|l| {
            let w = omega[l];
            if inverse[l] {
                let w2 = w * w;
                if w2 * bound < 1.0 {
                    // s = 1/ω² > bound: c = s.
                    (w2, -1.0, w2 * w2, -2.0 * w.log10())
                } else {
                    let s = 1.0 / w2;
                    (
                        1.0 / bound,
                        -s / bound,
                        1.0 / (bound * bound),
                        bound.log10(),
                    )
                }
            } else {
                let s = w;
                let c = s.max(bound);
                (1.0 / c, -s / c, 1.0 / (c * c), c.log10())
            }
        });
        let tiny = f64::EPSILON;
        let mut neg = [0usize; L];
        let mut exp10 = [0.0f64; L];
        let mut p_prev = [0.0f64; L];
        let mut p = [1.0f64; L];
        for (i, &t) in self.diag.iter().enumerate() {
            let e2 = if i > 0 { self.off2[i - 1] } else { 0.0 };
            for l in 0..L {
                let (ct, c0, ce, _) = coef[l];
                let mut next = (t * ct + c0) * p[l] - e2 * ce * p_prev[l];
                if next == 0.0 {
                    // A zero pivot counts as negative (T − sI singular at rounding level).
                    next = -tiny * p[l];
                }
                neg[l] += usize::from((next < 0.0) != (p[l] < 0.0));
                p_prev[l] = p[l];
                p[l] = next;
                let mag = next.abs();
                if !(1.0 / BIG..=BIG).contains(&mag) {
                    let f = if mag > 1.0 { SCALE } else { 1.0 / SCALE };
                    p[l] *= f;
                    p_prev[l] *= f;
                    exp10[l] += if mag > 1.0 { LOG10_2_100 } else { -LOG10_2_100 };
                }
            }
        }
        let n = self.diag.len() as f64;
        std::array::from_fn(|l| {
            (
                SignedLog {
                    sign: p[l].signum(),
                    log10: exp10[l] + p[l].abs().log10() + n * coef[l].3,
                },
                neg[l],
            )
        })
    }

    /// Number of roots below ω (rigid ones included).
    pub fn count_below(&self, omega: f64) -> usize {
        self.evaluate(omega).1
    }

    /// Number of rigid-body roots.
    pub fn rigid(&self) -> usize {
        self.rigid
    }
}

/// Which route evaluates the determinant in a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// O(n) per point after one reduction to tridiagonal form.
    #[default]
    Tridiagonal,
    /// LU factorization at every point (the paper's Crout method).
    Lu,
}

impl Method {
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Tridiagonal => "tridiagonal",
            Method::Lu => "lu",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = ParseNameError;
    fn from_str(s: &str) -> Result<Method, ParseNameError> {
        match s {
            "tridiagonal" => Ok(Method::Tridiagonal),
            "lu" => Ok(Method::Lu),
            _ => Err(ParseNameError {
                what: "method",
                got: s.to_string(),
                expected: "tridiagonal or lu",
            }),
        }
    }
}

/// Something a sweep had to resolve, reported beside its roots. Frequencies are in rad/s;
/// the text for people is in [`crate::report`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SweepNote {
    /// `roots` roots fell in one sweep step `(from, to]` with `sign_changes` sign changes
    /// seen there (close or repeated roots); Sturm bisection separated them.
    Separated {
        roots: usize,
        from: f64,
        to: f64,
        sign_changes: usize,
    },
    /// The roots found do not add up to the Sturm count below `omega_max`.
    CountMismatch {
        found: usize,
        expected: usize,
        omega_max: f64,
    },
}

/// A determinant sweep and the zeros found on it.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub omega: Vec<f64>,
    pub det: Vec<SignedLog>,
    /// Elastic roots in (0, ω_max], ascending, rad/s.
    pub roots: Vec<f64>,
    /// Rigid-body zeros (ω = 0), counted by the Sturm sequence.
    pub rigid: usize,
    /// Roots below ω_max according to the Sturm count (rigid excluded).
    pub expected: usize,
    /// What the sweep had to resolve (close roots between two points, repeated roots).
    pub notes: Vec<SweepNote>,
}

/// Evaluate `D(ω)/det(M_r)` at `points` equally spaced ω in (0, ω_max], find the zeros by sign
/// changes, refine them by Brent's method, and check their number against the Sturm count in
/// every interval; where they disagree (close or repeated roots hiding between two points)
/// bisect on the count until every root is isolated, and say so in `notes`.
pub fn sweep(p: &Pencil, omega_max: f64, points: usize, method: Method) -> Sweep {
    let tri = TridiagonalRoute::new(p);
    let lu = (method == Method::Lu).then(|| LuRoute::new(p));
    let value = |w: f64| match &lu {
        Some(r) => r.normalized(w),
        None => tri.evaluate(w).0,
    };
    let points = points.max(2);
    // Start half a step above zero: the rigid roots (ω = 0) lie below, and any elastic root
    // below the start is isolated from a point halved down until the count holds none.
    let w_start = 0.5 * omega_max / points as f64;
    let (start_val, start_count) = match &lu {
        Some(r) => (r.normalized(w_start), tri.count_below(w_start)),
        None => tri.evaluate(w_start),
    };
    let rigid = tri.rigid();
    let mut s = Sweep {
        omega: Vec::with_capacity(points),
        det: Vec::with_capacity(points),
        roots: Vec::new(),
        rigid,
        expected: 0,
        notes: Vec::new(),
    };
    if start_count > rigid {
        let (mut lo, mut c) = (w_start, start_count);
        for _ in 0..MAX_HALVINGS {
            if c <= rigid || lo <= f64::MIN_POSITIVE {
                break;
            }
            lo *= 0.5;
            c = tri.count_below(lo);
        }
        s.roots
            .extend(isolate(&tri, &value, lo, w_start, c, start_count));
    }
    let grid: Vec<f64> = (1..=points)
        .map(|i| omega_max * i as f64 / points as f64)
        .collect();
    let tri_values = tri.evaluate_many(&grid);
    let mut prev_w = w_start;
    let mut prev_count = start_count;
    let mut prev_val = start_val;
    for (&w, &(tv, count)) in grid.iter().zip(&tri_values) {
        let v = match &lu {
            Some(r) => r.normalized(w),
            None => tv,
        };
        let in_step = count.saturating_sub(prev_count);
        let sign_change = prev_val.sign * v.sign < 0.0;
        let single = (in_step == 1 && sign_change)
            .then(|| brent(&value, prev_w, w).ok())
            .flatten()
            .filter(|&r| certified(&tri, r, prev_count, count));
        if let Some(r) = single {
            // A sign change brackets the root, and the counts on either side of it agree.
            s.roots.push(r);
        } else if in_step > 0 || sign_change {
            let found = isolate(&tri, &value, prev_w, w, prev_count, count);
            if in_step >= 2 {
                s.notes.push(SweepNote::Separated {
                    roots: in_step,
                    from: prev_w,
                    to: w,
                    sign_changes: usize::from(sign_change),
                });
            }
            s.roots.extend(found);
        }
        s.omega.push(w);
        s.det.push(v);
        prev_w = w;
        prev_count = count;
        prev_val = v;
    }
    s.expected = prev_count.saturating_sub(rigid);
    if s.roots.len() != s.expected {
        s.notes.push(SweepNote::CountMismatch {
            found: s.roots.len(),
            expected: s.expected,
            omega_max,
        });
    }
    s
}

/// Whether `r` is the one root between counts `below` and `above`: the Sturm counts just
/// under and just over it say so. A zero of the LU determinant of an ill-conditioned pencil
/// can lie off the true root (by 2e-3 on one random wing of the tests) while the count
/// brackets the right one; such a zero is not taken, and the root is found by bisection on the
/// count instead.
fn certified(tri: &TridiagonalRoute, r: f64, below: usize, above: usize) -> bool {
    const SIDE: f64 = 1e-10;
    tri.count_below(r * (1.0 - SIDE)) == below && tri.count_below(r * (1.0 + SIDE)) == above
}

/// All roots in (a, b] given their Sturm counts at the ends: bisect on the count until each
/// piece holds one root, then refine on the determinant (or keep bisecting on the count where
/// the determinant does not change sign, as at a repeated root).
fn isolate(
    tri: &TridiagonalRoute,
    value: &dyn Fn(f64) -> SignedLog,
    a: f64,
    b: f64,
    ca: usize,
    cb: usize,
) -> Vec<f64> {
    let mut out = Vec::new();
    let mut stack = vec![(a, b, ca, cb)];
    while let Some((a, b, ca, cb)) = stack.pop() {
        let k = cb.saturating_sub(ca);
        if k == 0 {
            continue;
        }
        let width_ok = b - a > REPEATED_WIDTH * b;
        if k == 1 {
            let (va, vb) = (value(a), value(b));
            if va.sign * vb.sign < 0.0
                && let Ok(r) = brent(value, a, b)
                && certified(tri, r, ca, cb)
            {
                out.push(r);
                continue;
            }
        }
        if !width_ok {
            // A repeated root: k coincident zeros.
            out.extend(std::iter::repeat_n(0.5 * (a + b), k));
            continue;
        }
        let mid = 0.5 * (a + b);
        let cm = tri.count_below(mid);
        // Push the upper half first so the lower half is handled first.
        stack.push((mid, b, cm, cb));
        stack.push((a, mid, ca, cm));
    }
    out.sort_by(f64::total_cmp);
    out
}

/// Brent's method ([`roots::brent`]) on a sign change of a determinant in (a, b). Values are
/// scaled by the magnitude at `a` so that nothing overflows however many decades D spans.
pub fn brent(f: &dyn Fn(f64) -> SignedLog, a: f64, b: f64) -> Result<f64, RootError> {
    let reference = f(a).log10;
    roots::brent(
        |x| {
            let v = f(x);
            if v.sign == 0.0 {
                0.0
            } else {
                v.sign * 10f64.powf((v.log10 - reference).clamp(-300.0, 300.0))
            }
        },
        a,
        b,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signed(v: f64) -> SignedLog {
        SignedLog {
            sign: v.signum(),
            log10: v.abs().log10(),
        }
    }

    #[test]
    fn brent_finds_a_simple_root() {
        let f = |x: f64| signed(x * x - 2.0);
        let r = brent(&f, 1.0, 2.0).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn brent_refuses_an_interval_without_a_sign_change() {
        let f = |x: f64| signed(x * x + 1.0);
        assert!(brent(&f, 1.0, 2.0).is_err());
    }
}
