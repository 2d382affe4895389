//! The characteristic determinant `D(ω) = det(M_r − K_r/ω²)` and its zeros (METHOD.md,
//! "Frequencies, determinant, modes").
//!
//! Its value spans many decades, so it is carried as a sign and a base-10 logarithm
//! ([`SignedLog`]), normalized by `det(M_r)`: `D(ω)/det(M_r) = Π (1 − ω_i²/ω²)`.
//!
//! Two routes evaluate it:
//! * **LU** (the paper's Crout method): factor `M_r − K_r/ω²` at every ω;
//! * **tridiagonal**: reduce `C = L⁻¹ K_r L⁻ᵀ` once to `T = Qᵀ C Q`; then
//!   `D(ω)/det(M_r) = det(I − T/ω²)` is an O(n) recurrence, and the signs of its pivots count
//!   the roots below ω (Sturm sequence), so no root can hide between two sweep points.

use nalgebra::{DMatrix, SymmetricTridiagonal};

use crate::eigen::Pencil;

/// Fraction of the largest eigenvalue below which a root is a rigid-body zero.
const RIGID: f64 = 1e-11;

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

    /// Scientific notation that never overflows: `-1.234567e+450` is printed as such.
    pub fn to_sci(&self, digits: usize) -> String {
        if self.sign == 0.0 {
            return format!("{:.*e}", digits, 0.0);
        }
        let mut e = self.log10.floor();
        let mut mant = 10f64.powf(self.log10 - e);
        let rounded = format!("{:.*}", digits, mant);
        if rounded.starts_with("10") {
            mant /= 10.0;
            e += 1.0;
        }
        let sign = if self.sign < 0.0 { "-" } else { "" };
        format!("{sign}{:.*}e{:+03}", digits, mant, e as i64)
    }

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
        if !(1e-150..=1e150).contains(&prod.abs()) {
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
        let n = p.m.nrows();
        LuRoute {
            n,
            m: p.m.data.as_vec().clone(),
            k: p.k.data.as_vec().clone(),
            log10_det_m: p.ln_det_m() / std::f64::consts::LN_10,
            scratch: std::cell::RefCell::new(vec![0.0; n * n]),
        }
    }

    /// `D(ω)/det(M_r)`.
    pub fn normalized(&self, omega: f64) -> SignedLog {
        let mut a = self.scratch.borrow_mut();
        let s = 1.0 / (omega * omega);
        for ((x, m), k) in a.iter_mut().zip(&self.m).zip(&self.k) {
            *x = m - k * s;
        }
        let d = lu_determinant_in_place(&mut a, self.n);
        SignedLog {
            sign: d.sign,
            log10: d.log10 - self.log10_det_m,
        }
    }
}

/// The tridiagonal route: `T = Qᵀ (L⁻¹ K L⁻ᵀ) Q`, computed once.
#[derive(Debug, Clone)]
pub struct TridiagonalRoute {
    diag: Vec<f64>,
    /// Squares of the off-diagonal entries.
    off2: Vec<f64>,
    /// Gershgorin bound on the largest eigenvalue.
    bound: f64,
}

impl TridiagonalRoute {
    pub fn new(p: &Pencil) -> TridiagonalRoute {
        let c = p.standard_form().clone();
        let n = c.nrows();
        let (diag, off) = if n == 1 {
            (vec![c[(0, 0)]], vec![])
        } else {
            let t = SymmetricTridiagonal::new(c);
            let (d, o) = t.unpack_tridiagonal();
            (d.iter().cloned().collect(), o.iter().cloned().collect())
        };
        let mut bound: f64 = 0.0;
        for i in 0..n {
            let left = if i > 0 { off[i - 1].abs() } else { 0.0 };
            let right = if i < n - 1 { off[i].abs() } else { 0.0 };
            bound = bound.max(diag[i].abs() + left + right);
        }
        TridiagonalRoute {
            diag,
            off2: off.iter().map(|e: &f64| e * e).collect(),
            bound,
        }
    }

    /// `(D(ω)/det(M_r), number of roots ω_i < ω)` by the pivots of `T − ω² I`:
    /// `d_k = (t_kk − ω²) − e²_{k−1}/d_{k−1}`; `det(I − T/ω²) = Π d_k · (−1/ω²)ⁿ`, and the
    /// count of negative pivots is the number of eigenvalues of T below ω² (Sturm).
    pub fn evaluate(&self, omega: f64) -> (SignedLog, usize) {
        self.evaluate_lanes([omega; 1])[0]
    }

    /// [`Self::evaluate`] at many ω: four at a time in interleaved lanes, so the latency of one
    /// recurrence hides behind the others.
    pub fn evaluate_many(&self, omegas: &[f64]) -> Vec<(SignedLog, usize)> {
        let mut out = Vec::with_capacity(omegas.len());
        let mut chunks = omegas.chunks_exact(4);
        for c in &mut chunks {
            out.extend(self.evaluate_lanes([c[0], c[1], c[2], c[3]]));
        }
        out.extend(chunks.remainder().iter().map(|&w| self.evaluate(w)));
        out
    }

    /// The recurrence of [`Self::evaluate`] for `L` values of ω at once.
    #[inline(always)]
    fn evaluate_lanes<const L: usize>(&self, omega: [f64; L]) -> [(SignedLog, usize); L] {
        // Three-term recurrence on the leading minors of (T − ω²I)/ω²:
        // p_k = a_k p_{k−1} − (e²_{k−1}/ω⁴) p_{k−2}, with p_0 = 1; the pivots are
        // d_k = p_k/p_{k−1}, so a sign change between p_{k−1} and p_k is a negative pivot.
        // No division sits in the dependency chain; the pair (p_{k−1}, p_k) is rescaled by an
        // exact power of two when it grows or shrinks too far.
        const BIG: f64 = 1e150;
        const SCALE: f64 = 1.0 / 1.2676506002282294e30; // 2^-100
        const LOG10_2_100: f64 = 30.102_999_566_398_12; // log10(2^100)
        let inv: [f64; L] = omega.map(|w| 1.0 / (w * w));
        let inv2 = inv.map(|x| x * x);
        let tiny = inv.map(|x| f64::EPSILON * (self.bound * x).max(f64::MIN_POSITIVE));
        let mut below = [0usize; L];
        let mut exp10 = [0.0f64; L];
        let mut p_prev = [0.0f64; L];
        let mut p = [1.0f64; L];
        for (i, &t) in self.diag.iter().enumerate() {
            let e2 = if i > 0 { self.off2[i - 1] } else { 0.0 };
            for l in 0..L {
                let mut next = (t * inv[l] - 1.0) * p[l] - e2 * inv2[l] * p_prev[l];
                if next == 0.0 {
                    // A zero pivot counts as negative (T − ω²I singular at rounding level).
                    next = -tiny[l] * p[l];
                }
                below[l] += usize::from((next < 0.0) != (p[l] < 0.0));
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
        // det(I − T/ω²) = (−1)ⁿ det((T − ω²I)/ω²) = (−1)ⁿ p_n
        let odd = self.diag.len() % 2 == 1;
        std::array::from_fn(|l| {
            let sign = if odd { -p[l].signum() } else { p[l].signum() };
            (
                SignedLog {
                    sign,
                    log10: exp10[l] + p[l].abs().log10(),
                },
                below[l],
            )
        })
    }

    /// Number of roots below ω.
    pub fn count_below(&self, omega: f64) -> usize {
        self.evaluate(omega).1
    }

    /// Frequencies below this are rigid-body zeros.
    pub fn rigid_omega(&self) -> f64 {
        (RIGID * self.bound).sqrt()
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
    type Err = String;
    fn from_str(s: &str) -> Result<Method, String> {
        match s {
            "tridiagonal" => Ok(Method::Tridiagonal),
            "lu" => Ok(Method::Lu),
            _ => Err(format!("unknown method '{s}' (expected tridiagonal or lu)")),
        }
    }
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
    pub notes: Vec<String>,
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
    // Start just above the rigid-body zeros, below the first sweep point.
    let w_start = (3.0 * tri.rigid_omega()).min(0.5 * omega_max / points as f64);
    let (start_val, rigid) = match &lu {
        Some(r) => (r.normalized(w_start), tri.count_below(w_start)),
        None => tri.evaluate(w_start),
    };
    let mut s = Sweep {
        omega: Vec::with_capacity(points),
        det: Vec::with_capacity(points),
        roots: Vec::new(),
        rigid,
        expected: 0,
        notes: Vec::new(),
    };
    let grid: Vec<f64> = (1..=points)
        .map(|i| omega_max * i as f64 / points as f64)
        .collect();
    let tri_values = tri.evaluate_many(&grid);
    let mut prev_w = w_start;
    let mut prev_count = rigid;
    let mut prev_val = start_val;
    for (&w, &(tv, count)) in grid.iter().zip(&tri_values) {
        let v = match &lu {
            Some(r) => r.normalized(w),
            None => tv,
        };
        let in_step = count.saturating_sub(prev_count);
        let sign_change = prev_val.sign * v.sign < 0.0;
        if in_step == 1 && sign_change {
            s.roots.push(brent(&value, prev_w, w));
        } else if in_step > 0 || sign_change {
            let found = isolate(&tri, &value, prev_w, w, prev_count, count);
            if in_step >= 2 {
                let hz = 0.5 / std::f64::consts::PI;
                s.notes.push(format!(
                    "{} roots between {:.6} and {:.6} Hz (one sweep step; {} sign change(s) seen): separated by Sturm bisection",
                    in_step,
                    prev_w * hz,
                    w * hz,
                    usize::from(sign_change)
                ));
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
        s.notes.push(format!(
            "found {} roots but the Sturm count is {} below {:.6} Hz",
            s.roots.len(),
            s.expected,
            omega_max * 0.5 / std::f64::consts::PI
        ));
    }
    s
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
        let width_ok = b - a > 1e-14 * b;
        if k == 1 {
            let (va, vb) = (value(a), value(b));
            if va.sign * vb.sign < 0.0 {
                out.push(brent(value, a, b));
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

/// Brent's method on a bracketed sign change of `f` in (a, b).
pub fn brent(f: &dyn Fn(f64) -> SignedLog, a: f64, b: f64) -> f64 {
    let fa0 = f(a);
    // Work with values scaled by the magnitude at a, so nothing overflows.
    let reference = fa0.log10;
    let g = |x: f64| -> f64 {
        let v = f(x);
        if v.sign == 0.0 {
            0.0
        } else {
            v.sign * 10f64.powf((v.log10 - reference).clamp(-300.0, 300.0))
        }
    };
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (g(a), g(b));
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..200 {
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
        let tol = 2.0 * f64::EPSILON * b.abs() + 1e-300;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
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
        b += if d.abs() > tol { d } else { tol * m.signum() };
        fb = g(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sci_notation_beyond_f64_range() {
        let v = SignedLog {
            sign: -1.0,
            log10: 450.0 + 1.234f64.log10(),
        };
        assert_eq!(v.to_sci(3), "-1.234e+450");
        let v = SignedLog {
            sign: 1.0,
            log10: -2.0,
        };
        assert_eq!(v.to_sci(2), "1.00e-02");
    }

    #[test]
    fn brent_finds_a_simple_root() {
        let f = |x: f64| {
            let v: f64 = x * x - 2.0;
            SignedLog {
                sign: v.signum(),
                log10: v.abs().log10(),
            }
        };
        let r = brent(&f, 1.0, 2.0);
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
    }
}
