//! One beam element whose shapes follow the stiffness
//! (`docs/method.md` §"Finite-element reference model", Elements).
//!
//! In an element the bending moment `EI y''` and the torque `GJ φ'` of a natural mode are
//! smooth (their derivatives are the shear and the inertia loads, whatever EI and GJ do),
//! while the curvature and the twist rate are those smooth functions divided by a stiffness
//! that may vary steeply. So the element approximates the moment and the torque by
//! polynomials: curvature `y'' = Σ q_j P_j / EI`, twist rate `φ' = Σ q_j P_j / GJ`
//! (Legendre polynomials `P_j` on the element). With constant stiffness these are exactly
//! the polynomial elements (cubic Hermite when the moment is linear, and so on); with any
//! linear stiffness the static solutions under end loads are represented exactly, so a
//! massless stretch between two nodes is exact, as in a stick model.
//!
//! The unknowns are the Hermite nodal values (deflection and slope at both ends, twist at
//! both ends) plus interior bubbles; the moment/torque coefficients follow from them: the
//! part fixed by the nodal values is the static solution (the least strain energy that
//! meets them), the bubbles span the rest, orthonormal in strain energy.
//!
//! The integrals of `1/EI` against polynomials are evaluated with Gauss–Legendre rules on
//! subintervals whose length grows geometrically away from the soft end of the element (where
//! the integrand varies fastest), which is accurate to rounding for any stiffness ratio.

use super::scaled::{Coef, Scaled};

/// Most moment (or torque) coefficients.
pub const NQ: usize = 4;
/// Most local unknowns: 4 Hermite + 2 bubbles, 2 nodal twists + 3 bubbles.
pub const LOCAL: usize = 11;
pub type Local = [[f64; LOCAL]; LOCAL];

/// Points per subinterval of the composite rule: on a subinterval over which `1/EI` changes
/// by up to a factor 2 it integrates to below 1e-18.
const POINTS: usize = 16;

/// Legendre polynomials P_0..P_3 at u = 2t − 1.
fn legendre(t: f64) -> [f64; NQ] {
    let u = 2.0 * t - 1.0;
    [
        1.0,
        u,
        0.5 * (3.0 * u * u - 1.0),
        0.5 * (5.0 * u * u * u - 3.0 * u),
    ]
}

/// Gauss–Legendre nodes and weights on [0, 1] with `n` points (exact to degree 2n − 1): the
/// project's one rule ([`crate::quadrature::gauss_legendre`]) mapped from [-1, 1], nodes in
/// ascending order.
pub fn gauss(n: usize) -> Vec<(f64, f64)> {
    let rule = crate::quadrature::gauss_legendre(n);
    let mut out: Vec<(f64, f64)> = rule
        .nodes
        .iter()
        .zip(&rule.weights)
        .map(|(&x, &w)| (0.5 * (1.0 + x), 0.5 * w))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// The rule of every subinterval, computed once.
fn rule() -> &'static [(f64, f64)] {
    static RULE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    RULE.get_or_init(|| gauss(POINTS))
}

/// A stiffness piecewise linear on [0, 1] (the element's stretch of the station table),
/// normalized to its largest value. Each piece is evaluated from the distance to its nearer
/// end, so that near a soft end of a steep stiffness no digits cancel.
#[derive(Debug, Clone)]
struct Linear {
    /// Piece ends `(t, 1 − t, value)`: two at one t make a step; at least two.
    nodes: Vec<(f64, f64, f64)>,
}

impl Linear {
    /// From `(t, 1 − t, value)` nodes over [0, 1] (first at 0, last at 1), with the scale.
    fn new(nodes: Vec<(f64, f64, f64)>) -> (Linear, f64) {
        let r = nodes.iter().map(|n| n.2).fold(0.0, f64::max);
        let r = if r > 0.0 { r } else { 1.0 };
        (
            Linear {
                nodes: nodes.into_iter().map(|(t, tc, v)| (t, tc, v / r)).collect(),
            },
            r,
        )
    }

    /// The piece holding `t` (the last one starting at or before it).
    fn piece(&self, t: f64) -> usize {
        let n = self.nodes.len();
        let k = self.nodes.partition_point(|p| p.0 <= t).clamp(1, n - 1) - 1;
        // Skip a zero-length piece (a step) to the one of positive length.
        if self.nodes[k + 1].0 <= self.nodes[k].0 && k + 2 < n {
            k + 1
        } else {
            k
        }
    }

    /// The value at `t`, given `t` and `1 − t` (each accurate near its own end).
    fn at(&self, t: f64, tc: f64) -> f64 {
        let k = self.piece(t);
        let (a, b) = (self.nodes[k], self.nodes[k + 1]);
        let h = b.0 - a.0;
        if h <= 0.0 {
            return b.2;
        }
        // Distances to the piece's ends, each from the representation exact there.
        let u = if a.0 < 0.5 { t - a.0 } else { a.1 - tc };
        let v = if b.0 < 0.5 { b.0 - t } else { tc - b.1 };
        crate::model::table::lerp_near(a.2, b.2, u.clamp(0.0, h), v.clamp(0.0, h), h)
    }

    /// Subinterval ends `(t, 1 − t)`: every piece's ends, and within each piece cuts graded
    /// toward its soft end (distances from the stiffness's zero, just outside, doubling).
    fn breaks(&self, out: &mut Vec<(f64, f64)>) {
        for w in self.nodes.windows(2) {
            let (a, b) = (w[0], w[1]);
            out.push((a.0, a.1));
            let h = b.0 - a.0;
            if h <= 0.0 {
                continue;
            }
            let (lo, hi) = (a.2.min(b.2), a.2.max(b.2));
            // `lo > 0` also ends the doubling below (a zero would never double); a stiffness
            // that vanishes at an end is not graded.
            if hi <= 2.0 * lo || lo.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            // Distance (in units of the piece) from the zero of the stiffness to the soft end;
            // one that underflows to 0 would never double.
            let d = lo / (hi - lo);
            if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            let mut dist = 2.0 * d;
            while dist < d + 1.0 {
                let f = dist - d;
                let (t, tc) = if b.2 > a.2 {
                    (a.0 + f * h, a.1 - f * h)
                } else {
                    (b.0 - f * h, b.1 + f * h)
                };
                out.push((t, tc));
                dist *= 2.0;
            }
        }
        if let Some(last) = self.nodes.last() {
            out.push((last.0, last.1));
        }
    }
}

/// Length of the subinterval between two cuts, from whichever representation is exact there.
fn span(a: (f64, f64), b: (f64, f64)) -> f64 {
    if a.0 < 0.5 { b.0 - a.0 } else { a.1 - b.1 }
}

/// The data of one element.
#[derive(Debug, Clone)]
pub struct Element {
    pub h: f64,
    ei: f64,
    gj: f64,
    bend: Linear,
    twist: Linear,
    nq_b: usize,
    nq_t: usize,
    nbb: usize,
    ntb: usize,
    /// Subinterval ends `(t, 1 − t)` of the composite rule, 0 first and 1 last.
    cuts: Vec<(f64, f64)>,
    /// `∫₀^cut` of `P_j/ê`, `s P_j/ê` and `P_j/ĝ` at each cut.
    prefix: Vec<[[f64; NQ]; 3]>,
    /// Moment coefficients per local bending unknown `[ŷa, ŷ'a, ŷb, ŷ'b, bubbles]`: column d.
    qb: [[f64; 6]; NQ],
    qt: [[f64; 5]; NQ],
    /// Strain-energy Gram matrices `∫ P_i P_j / (EI/ei)`.
    eb: [[f64; NQ]; NQ],
    et: [[f64; NQ]; NQ],
}

/// The integrals of the shape functions up to `t`: `G_j = ∫₀ᵗ P_j/ê`, `F_j = ∫₀ᵗ (t − s) P_j/ê`
/// (bending) and `H_j = ∫₀ᵗ P_j/ĝ` (twist).
#[derive(Debug, Clone, Copy, Default)]
struct Integrals {
    g: [f64; NQ],
    f: [f64; NQ],
    h: [f64; NQ],
}

fn solve_small(a: &[[f64; NQ]; NQ], n: usize, b: &[f64; NQ]) -> [f64; NQ] {
    // Cholesky of a symmetric positive definite Gram matrix.
    let mut l = [[0.0; NQ]; NQ];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = if i == j {
                s.max(f64::MIN_POSITIVE).sqrt()
            } else {
                s / l[j][j]
            };
        }
    }
    let mut y = [0.0; NQ];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [0.0; NQ];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}

fn quad(a: &[[f64; NQ]; NQ], n: usize, x: &[f64; NQ], y: &[f64; NQ]) -> f64 {
    let mut s = 0.0;
    for i in 0..n {
        for j in 0..n {
            s += x[i] * a[i][j] * y[j];
        }
    }
    s
}

/// Particular (least-energy) solutions for the constraint rows `c` and an energy-orthonormal
/// basis of the remaining directions: returns (particular columns, bubble columns).
fn split(e: &[[f64; NQ]; NQ], n: usize, c: &[[f64; NQ]]) -> (Vec<[f64; NQ]>, Vec<[f64; NQ]>) {
    let m = c.len();
    // E⁻¹ cᵀ columns.
    let einv_ct: Vec<[f64; NQ]> = c.iter().map(|row| solve_small(e, n, row)).collect();
    // S = C E⁻¹ Cᵀ (m × m, m ≤ 2) and its inverse.
    let mut s = [[0.0; 2]; 2];
    for i in 0..m {
        for j in 0..m {
            s[i][j] = (0..n).map(|k| c[i][k] * einv_ct[j][k]).sum();
        }
    }
    let sinv = if m == 1 {
        [[1.0 / s[0][0], 0.0], [0.0, 0.0]]
    } else {
        let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
        [
            [s[1][1] / det, -s[0][1] / det],
            [-s[1][0] / det, s[0][0] / det],
        ]
    };
    // P = E⁻¹ Cᵀ S⁻¹: column r.
    let part: Vec<[f64; NQ]> = (0..m)
        .map(|r| {
            let mut col = [0.0; NQ];
            for (k, v) in col.iter_mut().enumerate().take(n) {
                *v = (0..m).map(|i| einv_ct[i][k] * sinv[i][r]).sum();
            }
            col
        })
        .collect();
    // Bubbles: the higher Legendre directions with their constraint part removed
    // (e_j − P C e_j), orthonormalized in energy.
    let mut bubbles: Vec<[f64; NQ]> = Vec::new();
    for j in m..n {
        let mut v = [0.0; NQ];
        v[j] = 1.0;
        for (r, pc) in part.iter().enumerate() {
            let ce = c[r][j];
            for k in 0..n {
                v[k] -= pc[k] * ce;
            }
        }
        for b in &bubbles {
            let p = quad(e, n, &v, b);
            for k in 0..n {
                v[k] -= p * b[k];
            }
        }
        let norm = quad(e, n, &v, &v).sqrt();
        for x in v.iter_mut().take(n) {
            *x /= norm;
        }
        bubbles.push(v);
    }
    (part, bubbles)
}

impl Element {
    /// The element on `[xa, xa + h]` of station interval `st`, with `nbb` bending and `ntb`
    /// twist bubbles; its stiffness and mass over the local order `[ŷa, ŷ'a, ŷb, ŷ'b, bending
    /// bubbles, φa, φb, twist bubbles]`.
    pub fn new(s: &Scaled, xa: f64, h: f64, nbb: usize, ntb: usize) -> (Element, Local, Local) {
        // The element's stretch of the table: its ends and every station inside.
        let xb = xa + h;
        let mut pts: Vec<(f64, f64, Coef)> = vec![(0.0, 1.0, s.coef_at(xa, false))];
        let first = s.stations.partition_point(|st| st.0 <= xa);
        let last = s.stations.partition_point(|st| st.0 < xb);
        for st in &s.stations[first..last.max(first)] {
            let t = ((st.0 - xa) / h).clamp(0.0, 1.0);
            let tc = ((xb - st.0) / h).clamp(0.0, 1.0);
            pts.push((t, tc, st.1));
        }
        pts.push((1.0, 0.0, s.coef_at(xb, true)));
        let (bend, ei) = Linear::new(pts.iter().map(|p| (p.0, p.1, p.2.ei)).collect());
        let (twist, gj) = Linear::new(pts.iter().map(|p| (p.0, p.1, p.2.gj)).collect());
        let mut cuts = vec![(0.0, 1.0), (1.0, 0.0)];
        bend.breaks(&mut cuts);
        twist.breaks(&mut cuts);
        cuts.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
        cuts.dedup_by(|a, b| a.0 == b.0 && a.1 == b.1);
        let mut el = Element {
            h,
            ei,
            gj,
            bend,
            twist,
            nq_b: 2 + nbb,
            nq_t: 1 + ntb,
            nbb,
            ntb,
            cuts,
            prefix: Vec::new(),
            qb: [[0.0; 6]; NQ],
            qt: [[0.0; 5]; NQ],
            eb: [[0.0; NQ]; NQ],
            et: [[0.0; NQ]; NQ],
        };
        let rule = rule();
        el.prefix = vec![[[0.0; NQ]; 3]];
        for k in 0..el.cuts.len() - 1 {
            let mut p = el.prefix[k];
            let part = el.partial(el.cuts[k], el.cuts[k + 1]);
            for (a, b) in p.iter_mut().zip(part.iter()) {
                for j in 0..NQ {
                    a[j] += b[j];
                }
            }
            el.prefix.push(p);
        }
        // Quadrature points over the whole element, with their integrals.
        let mut qpts: Vec<(f64, f64, f64, Integrals)> = Vec::new();
        for w in el.cuts.windows(2) {
            let len = span(w[0], w[1]);
            for &(t, wt) in rule {
                let (x, xc) = (w[0].0 + t * len, w[0].1 - t * len);
                qpts.push((x, xc, wt * len, el.integrals_at(x, xc)));
            }
        }
        for &(t, tc, w, _) in &qpts {
            let p = legendre(t);
            let (ib, it) = (1.0 / el.bend.at(t, tc), 1.0 / el.twist.at(t, tc));
            for i in 0..NQ {
                for j in 0..NQ {
                    el.eb[i][j] += w * p[i] * p[j] * ib;
                    el.et[i][j] += w * p[i] * p[j] * it;
                }
            }
        }
        // Constraints at t = 1: slope and deflection (bending), twist (torsion).
        let end = el.integrals_at(1.0, 0.0);
        let cb = [end.g, end.f];
        let ct = [end.h];
        let (pb, bb) = split(&el.eb, el.nq_b, &cb[..]);
        let (pt, bt) = split(&el.et, el.nq_t, &ct[..]);
        // r = [(θb − θa)/h, (yb − ya − h θa)/h²] per unknown [ya, θa, yb, θb].
        let dr = [
            [0.0, -1.0 / (h * h)],
            [-1.0 / h, -1.0 / h],
            [0.0, 1.0 / (h * h)],
            [1.0 / h, 0.0],
        ];
        for (d, r) in dr.iter().enumerate() {
            for k in 0..NQ {
                el.qb[k][d] = pb[0][k] * r[0] + pb[1][k] * r[1];
            }
        }
        for (j, b) in bb.iter().enumerate().take(nbb) {
            for k in 0..NQ {
                el.qb[k][4 + j] = b[k];
            }
        }
        for k in 0..NQ {
            el.qt[k][0] = -pt[0][k] / h;
            el.qt[k][1] = pt[0][k] / h;
        }
        for (j, b) in bt.iter().enumerate().take(ntb) {
            for k in 0..NQ {
                el.qt[k][2 + j] = b[k];
            }
        }
        // Stiffness h·EI·QᵀEQ and h·GJ·QᵀEQ; mass from the values at the quadrature points.
        let nb = 4 + nbb;
        let nt = 2 + ntb;
        let mut ke = [[0.0; LOCAL]; LOCAL];
        let mut me = [[0.0; LOCAL]; LOCAL];
        let col_b = |d: usize| -> [f64; NQ] { std::array::from_fn(|k| el.qb[k][d]) };
        let col_t = |d: usize| -> [f64; NQ] { std::array::from_fn(|k| el.qt[k][d]) };
        for i in 0..nb {
            for j in 0..nb {
                ke[i][j] = h * ei * quad(&el.eb, el.nq_b, &col_b(i), &col_b(j));
            }
        }
        for i in 0..nt {
            for j in 0..nt {
                ke[nb + i][nb + j] = h * gj * quad(&el.et, el.nq_t, &col_t(i), &col_t(j));
            }
        }
        for &(t, _, w, ig) in &qpts {
            let c: Coef = s.coef_at(xa + t * h, false);
            let (vb, vt) = el.values(t, &ig);
            let wh = w * h;
            for i in 0..nb {
                for j in 0..nb {
                    me[i][j] += wh * c.m * vb[i] * vb[j];
                }
                for j in 0..nt {
                    let v = wh * c.me * vb[i] * vt[j];
                    me[i][nb + j] += v;
                    me[nb + j][i] += v;
                }
            }
            for i in 0..nt {
                for j in 0..nt {
                    me[nb + i][nb + j] += wh * c.im * vt[i] * vt[j];
                }
            }
        }
        (el, ke, me)
    }

    /// Shape function values at t: bending `[ŷa, ŷ'a, ŷb, ŷ'b, bubbles]`, twist `[φa, φb,
    /// bubbles]`.
    fn values(&self, t: f64, ig: &Integrals) -> ([f64; 6], [f64; 5]) {
        let h = self.h;
        let mut vb = [0.0; 6];
        for (d, v) in vb.iter_mut().enumerate().take(4 + self.nbb) {
            *v = h * h * (0..self.nq_b).map(|k| self.qb[k][d] * ig.f[k]).sum::<f64>();
        }
        vb[0] += 1.0;
        vb[1] += h * t;
        let mut vt = [0.0; 5];
        for (d, v) in vt.iter_mut().enumerate().take(2 + self.ntb) {
            *v = h * (0..self.nq_t).map(|k| self.qt[k][d] * ig.h[k]).sum::<f64>();
        }
        vt[0] += 1.0;
        (vb, vt)
    }

    /// `∫ₐᵇ` of `P_j/ê`, `s P_j/ê` and `P_j/ĝ` within one subinterval (ends as `(t, 1 − t)`).
    fn partial(&self, a: (f64, f64), b: (f64, f64)) -> [[f64; NQ]; 3] {
        let mut out = [[0.0; NQ]; 3];
        let len = span(a, b);
        for &(u, wt) in rule() {
            let (x, xc) = (a.0 + u * len, a.1 - u * len);
            let p = legendre(x);
            let (ib, it) = (
                wt * len / self.bend.at(x, xc),
                wt * len / self.twist.at(x, xc),
            );
            for k in 0..NQ {
                out[0][k] += p[k] * ib;
                out[1][k] += x * p[k] * ib;
                out[2][k] += p[k] * it;
            }
        }
        out
    }

    /// `∫₀ᵗ` of the curvature and twist-rate basis (see [`Integrals`]), given `t` and `1 − t`.
    fn integrals_at(&self, t: f64, tc: f64) -> Integrals {
        let k = self
            .cuts
            .partition_point(|c| c.0 <= t)
            .clamp(1, self.cuts.len() - 1)
            - 1;
        let mut acc = self.prefix[k];
        if t > self.cuts[k].0 {
            let part = self.partial(self.cuts[k], (t, tc));
            for (a, b) in acc.iter_mut().zip(part.iter()) {
                for j in 0..NQ {
                    a[j] += b[j];
                }
            }
        }
        let mut out = Integrals::default();
        for j in 0..NQ {
            out.g[j] = acc[0][j];
            out.f[j] = t * acc[0][j] - acc[1][j];
            out.h[j] = acc[2][j];
        }
        out
    }

    /// Bending unknowns of the element (4 Hermite plus its bubbles).
    pub fn bending_unknowns(&self) -> usize {
        4 + self.nbb
    }

    /// Deflection (in semispans) and twist at t from local values in the full local order.
    pub fn field(&self, t: f64, local: &[f64; LOCAL]) -> (f64, f64) {
        let (vb, vt) = self.values(t, &self.integrals_at(t, 1.0 - t));
        let nb = 4 + self.nbb;
        let y = (0..nb).map(|d| vb[d] * local[d]).sum();
        let p = (0..2 + self.ntb).map(|d| vt[d] * local[nb + d]).sum();
        (y, p)
    }

    /// The strain energy form of two local vectors (full local order), from the nodal
    /// differences that make the curvature, so that a smooth field loses digits only like
    /// 1/h², not like the matrix form's 1/h⁴.
    pub fn strain(&self, x: &[f64; LOCAL], y: &[f64; LOCAL]) -> f64 {
        let h = self.h;
        let nb = 4 + self.nbb;
        let coefs_b = |v: &[f64; LOCAL]| -> [f64; NQ] {
            let r0 = (v[3] - v[1]) / h;
            let r1 = (v[2] - v[0] - h * v[1]) / (h * h);
            let mut q = [0.0; NQ];
            for (k, qk) in q.iter_mut().enumerate() {
                // The nodal columns are P·dr; recover P from them: column θb is P[:,0]/h and
                // column ŷb is P[:,1]/h².
                let p0 = self.qb[k][3] * h;
                let p1 = self.qb[k][2] * h * h;
                *qk = p0 * r0 + p1 * r1;
                for j in 0..self.nbb {
                    *qk += self.qb[k][4 + j] * v[4 + j];
                }
            }
            q
        };
        let coefs_t = |v: &[f64; LOCAL]| -> [f64; NQ] {
            let r = (v[nb + 1] - v[nb]) / h;
            let mut q = [0.0; NQ];
            for (k, qk) in q.iter_mut().enumerate() {
                *qk = self.qt[k][1] * h * r;
                for j in 0..self.ntb {
                    *qk += self.qt[k][2 + j] * v[nb + 2 + j];
                }
            }
            q
        };
        h * self.ei * quad(&self.eb, self.nq_b, &coefs_b(x), &coefs_b(y))
            + h * self.gj * quad(&self.et, self.nq_t, &coefs_t(x), &coefs_t(y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_rules_integrate_polynomials_exactly() {
        for n in 1..=16 {
            let rule = gauss(n);
            for p in 0..2 * n {
                let got: f64 = rule.iter().map(|(x, w)| w * x.powi(p as i32)).sum();
                let want = 1.0 / (p as f64 + 1.0);
                assert!(
                    (got - want).abs() < 1e-15,
                    "n = {n}, degree {p}: {got} vs {want}"
                );
            }
        }
    }

    /// `∫₀¹ dt / s(t)` for the piecewise-linear stiffness through `nodes`, by the graded
    /// composite rule the elements use.
    fn reciprocal_integral(nodes: Vec<(f64, f64, f64)>) -> f64 {
        let (lin, r) = Linear::new(nodes);
        let mut cuts = vec![(0.0, 1.0), (1.0, 0.0)];
        lin.breaks(&mut cuts);
        cuts.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
        cuts.dedup();
        let mut got = 0.0;
        for w in cuts.windows(2) {
            let len = span(w[0], w[1]);
            for &(u, wt) in rule() {
                got += wt * len / lin.at(w[0].0 + u * len, w[0].1 - u * len);
            }
        }
        got / r
    }

    #[test]
    fn graded_rule_integrates_the_reciprocal_of_a_steep_stiffness() {
        // ∫₀¹ dt / s(t) for s linear from p0 to p1: ln(p1/p0)/(p1 − p0), any ratio.
        for ratio in [1.0, 3.0, 1e3, 1e8, 1e12] {
            for (p0, p1) in [(1.0, ratio), (ratio, 1.0)] {
                let got = reciprocal_integral(vec![(0.0, 1.0, p0), (1.0, 0.0, p1)]);
                let want = if p0 == p1 {
                    1.0 / p0
                } else {
                    (p1 / p0).ln() / (p1 - p0)
                };
                assert!(
                    (got - want).abs() < 1e-14 * want,
                    "{p0} to {p1}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_stretch_of_several_stations_and_a_step_is_integrated_piece_by_piece() {
        // 1/s over [0, 1] for s through (0, 2), (0.3, 1e4), step to 5 at 0.3, (1, 0.01).
        let nodes = vec![
            (0.0, 1.0, 2.0),
            (0.3, 0.7, 1e4),
            (0.3, 0.7, 5.0),
            (1.0, 0.0, 0.01),
        ];
        let got = reciprocal_integral(nodes);
        let piece = |a: f64, b: f64, h: f64| h * (b / a).ln() / (b - a);
        let want = piece(2.0, 1e4, 0.3) + piece(5.0, 0.01, 0.7);
        assert!((got - want).abs() < 1e-13 * want, "{got} vs {want}");
    }
}
