//! The rule the wing's matrices are integrated with: points placed by the basis, not by the
//! station rows, and weights that integrate a station property exactly
//! (`docs/method.md` §"Integration").
//!
//! # Why not a Gauss rule per station interval
//!
//! A rule with points in every station interval costs as many points as the table has rows: a
//! 2,000-row table from a loads department would cost a hundred times the points its functions
//! need. Here the panels come from the basis alone (its wavenumber, its breaks at point masses,
//! steps and the kinks it follows, and grading toward the soft end of its static responses), so
//! re-tabulating a wing on more rows leaves the rule as it was.
//!
//! # Product integration
//!
//! A station property `p` (m, me, Im, EI or GJ) is linear between rows, so inside a panel it may
//! have kinks and steps at rows the panel does not break at. Each integral the assembly needs is
//! `∫ p F` with `F` a product of two basis functions, smooth on the panel; `F` is replaced by
//! its interpolant at the panel's `n` Gauss–Legendre nodes, `F ≈ Σ_c F(t_c) ℓ_c`, and
//! `∫ p ℓ_c` is computed exactly. With Legendre polynomials, `ℓ_c = w_c Σ_j (j + ½) P_j(t_c) P_j`
//! (the discrete orthogonality of the Gauss nodes), so everything follows from the moments
//! `μ_j = ∫ p P_j`: a linear `p` has only `μ_0` and `μ_1`, a kink of slope change `Δs` at `τ`
//! adds `Δs ∫_τ^1 (t − τ) P_j`, a step `J` adds `J ∫_τ^1 P_j`, both closed forms in the `P_j(τ)`.
//! That costs O(n) per row and O(n²) per panel, and is exact whatever the table; a panel with no
//! row inside gets `w_c p(t_c)`, the plain Gauss rule. The one approximation is the interpolation
//! of `F`, and the panels' orders are chosen to make it rounding (twice the points of a plain
//! Gauss rule for the same phase, only where rows fall inside).

use std::collections::BTreeMap;
use std::sync::{Mutex, OnceLock};

use super::{MAX_PANEL_PHASE, gauss_legendre, grading_cuts, order_for};
use crate::model::table::lerp_near;
use crate::model::{Station, StationTable};

/// Rounding target of the interpolation of a panel's smooth factor.
const INTERPOLATION_TARGET: f64 = 1e-17;
/// Most points a panel gets.
const MAX_ORDER: usize = 40;
/// A row whose step or slope change is below these fractions of the property's largest value
/// (per unit ξ for the slope) is not a break of the property: rounding of the difference
/// quotients, as where a table was re-tabulated on more rows.
const STEP_ROUNDING: f64 = 1e-12;
const SLOPE_ROUNDING: f64 = 1e-10;
/// A table with at most this many breaks gets a panel break at each: cheaper than the higher
/// orders that product integration needs over them, and as exact. More breaks than this (a
/// table of many rows that is not piecewise straight) are integrated over.
const MAX_TABLE_CUTS: usize = 32;

/// One panel: `[a, b]` with an `order`-point Gauss–Legendre rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanPanel {
    pub a: f64,
    pub b: f64,
    pub order: usize,
}

/// Quadrature points over 0 ≤ ξ ≤ 1 placed by the basis, with product-integration weights for
/// the station properties.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanRule {
    panels: Vec<SpanPanel>,
    /// Index of each panel's first point.
    first: Vec<usize>,
    xi: Vec<f64>,
    /// Plain Gauss weights (they sum to 1).
    w: Vec<f64>,
}

/// A piecewise-linear function of ξ: its distinct positions, the values on either side of each
/// (they differ at a step), and the slope between consecutive positions. Outside its first and
/// last position it is zero.
#[derive(Debug, Clone)]
struct Profile {
    x: Vec<f64>,
    left: Vec<f64>,
    right: Vec<f64>,
    slope: Vec<f64>,
    /// The largest magnitude of a value: steps and slope changes below rounding of it are none.
    scale: f64,
}

impl Profile {
    /// From `(x, value)` rows with non-decreasing x; rows at one x make a step (first row
    /// inboard, last row outboard).
    fn of(rows: impl Iterator<Item = (f64, f64)>) -> Profile {
        let mut p = Profile {
            x: Vec::new(),
            left: Vec::new(),
            right: Vec::new(),
            slope: Vec::new(),
            scale: 0.0,
        };
        for (x, v) in rows {
            p.scale = p.scale.max(v.abs());
            if p.x.last() == Some(&x) {
                *p.right.last_mut().expect("a group") = v;
            } else {
                p.x.push(x);
                p.left.push(v);
                p.right.push(v);
            }
        }
        p.slope = (0..p.x.len().saturating_sub(1))
            .map(|g| (p.left[g + 1] - p.right[g]) / (p.x[g + 1] - p.x[g]))
            .collect();
        p
    }

    /// The value just outboard of ξ and the slope there.
    fn outboard(&self, xi: f64) -> (f64, f64) {
        let n = self.x.len();
        if n == 0 || xi < self.x[0] || xi >= self.x[n - 1] {
            return (0.0, 0.0);
        }
        let g = self.x.partition_point(|&x| x <= xi) - 1;
        let (x0, x1) = (self.x[g], self.x[g + 1]);
        let v = if xi == x0 {
            self.right[g]
        } else {
            lerp_near(self.right[g], self.left[g + 1], xi - x0, x1 - xi, x1 - x0)
        };
        (v, self.slope[g])
    }

    /// The positions strictly inside `(a, b)`, as a range of indices.
    fn groups_in(&self, a: f64, b: f64) -> (usize, usize) {
        let start = self.x.partition_point(|&x| x <= a);
        let end = self.x.partition_point(|&x| x < b).max(start);
        (start, end)
    }

    /// The step (outboard minus inboard value) and slope change (outboard minus inboard slope)
    /// at position `g`.
    fn break_at(&self, g: usize) -> (f64, f64) {
        let n = self.x.len();
        let sl = if g > 0 { self.slope[g - 1] } else { 0.0 };
        let sr = if g + 1 < n { self.slope[g] } else { 0.0 };
        let vl = if g > 0 { self.left[g] } else { 0.0 };
        let vr = if g + 1 < n { self.right[g] } else { 0.0 };
        (vr - vl, sr - sl)
    }

    /// Whether a step and slope change are rounding of the difference quotients (a row inside a
    /// straight piece), not a break.
    fn negligible(&self, jump: f64, ds: f64) -> bool {
        jump.abs() <= STEP_ROUNDING * self.scale && ds.abs() <= SLOPE_ROUNDING * self.scale
    }
}

/// `P_0 … P_{m}` at `t`.
fn legendre_values(t: f64, m: usize, out: &mut Vec<f64>) {
    out.clear();
    out.push(1.0);
    if m >= 1 {
        out.push(t);
    }
    for k in 2..=m {
        let k1 = k as f64;
        let v = ((2.0 * k1 - 1.0) * t * out[k - 1] - (k1 - 1.0) * out[k - 2]) / k1;
        out.push(v);
    }
}

/// The interpolation-to-moments matrix of the `n`-point rule on [−1, 1], row-major `n × n`:
/// `V[c][j] = w_c (j + ½) P_j(t_c)`, so that `∫ p ℓ_c = Σ_j V[c][j] μ_j`. Computed once per order.
fn moment_matrix(n: usize) -> &'static [f64] {
    static CACHE: OnceLock<Mutex<BTreeMap<usize, &'static [f64]>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(BTreeMap::new()));
    let mut map = cache.lock().unwrap_or_else(|e| e.into_inner());
    map.entry(n).or_insert_with(|| {
        let gl = gauss_legendre(n);
        let mut v = vec![0.0; n * n];
        let mut p = Vec::with_capacity(n);
        for c in 0..n {
            legendre_values(gl.nodes[c], n - 1, &mut p);
            for j in 0..n {
                v[c * n + j] = gl.weights[c] * (j as f64 + 0.5) * p[j];
            }
        }
        Box::leak(v.into_boxed_slice())
    })
}

/// The moments on [−1, 1] of a unit step and a unit slope change at `τ`, for `j < n`:
/// `D_j = ∫_τ^1 P_j = (P_{j−1} − P_{j+1})/(2j + 1)` (every `P_j(1) = 1`) and
/// `E_j = ∫_τ^1 (t − τ) P_j = ∫_τ^1 D_j = (D_{j−1} − D_{j+1})/(2j + 1)`, with `D_0 = 1 − τ`,
/// `E_0 = (1 − τ)²/2`. A step `J` adds `J D_j` to `μ_j`, a slope change `Δs` adds `Δs E_j`.
/// (Divisions by table: this runs once per row inside a panel.)
fn break_moments(tau: f64, n: usize, d: &mut [f64; MOMENTS], e: &mut [f64; MOMENTS]) {
    let c = coefficients();
    let mut p = [0.0f64; MOMENTS + 2];
    p[0] = 1.0;
    p[1] = tau;
    for k in 2..=n + 1 {
        p[k] = c.a[k] * tau * p[k - 1] - c.b[k] * p[k - 2];
    }
    d[0] = 1.0 - tau;
    for j in 1..=n.min(MOMENTS - 1) {
        d[j] = (p[j - 1] - p[j + 1]) * c.odd[j];
    }
    e[0] = 0.5 * (1.0 - tau) * (1.0 - tau);
    for j in 1..n {
        e[j] = (d[j - 1] - d[j + 1]) * c.odd[j];
    }
}

/// More changed rows than this: [`SpanRule::station_weights_reusing`] computes every panel.
const MAX_REUSE_CHANGES: usize = 64;

/// Room for the moments of the highest order.
const MOMENTS: usize = MAX_ORDER + 2;

/// The recurrence's constants: `P_k = a_k t P_{k−1} − b_k P_{k−2}`, and `1/(2j + 1)`.
struct Coefficients {
    a: [f64; MOMENTS + 2],
    b: [f64; MOMENTS + 2],
    odd: [f64; MOMENTS],
}

fn coefficients() -> &'static Coefficients {
    static C: OnceLock<Coefficients> = OnceLock::new();
    C.get_or_init(|| {
        let mut c = Coefficients {
            a: [0.0; MOMENTS + 2],
            b: [0.0; MOMENTS + 2],
            odd: [0.0; MOMENTS],
        };
        for k in 2..MOMENTS + 2 {
            c.a[k] = (2 * k - 1) as f64 / k as f64;
            c.b[k] = (k - 1) as f64 / k as f64;
        }
        for j in 0..MOMENTS {
            c.odd[j] = 1.0 / (2 * j + 1) as f64;
        }
        c
    })
}

/// The smallest order whose interpolation of `e^{ikξ}` over a panel of `phase = k h` radians is
/// below the target: `2 (phase/4)^n / n!`.
fn interpolation_order(phase: f64) -> usize {
    let a = phase / 4.0;
    let mut bound = 2.0;
    for n in 1..=MAX_ORDER {
        bound *= a / n as f64;
        if bound <= INTERPOLATION_TARGET && n >= 2 {
            return n;
        }
    }
    MAX_ORDER
}

/// `ρ` of the Bernstein ellipse through the pole of `1/s` for a stiffness linear on a panel
/// from `s0` to `s1` (∞ when it is constant): the pole lies `lo/(hi − lo)` panel lengths beyond
/// the soft end. The ratio `hi/lo` is first rounded up to a class (1.25, 1.5, 2, then powers
/// of 2), so that an edit of a few percent does not change a panel's order (and so the rule and
/// every sample) unless it crosses a class.
fn pole_rho(s0: f64, s1: f64) -> f64 {
    let (lo, hi) = (s0.min(s1), s0.max(s1));
    if !(lo > 0.0 && hi > lo) {
        return f64::INFINITY;
    }
    let ratio = hi / lo;
    let class = [1.25, 1.5, 2.0]
        .into_iter()
        .find(|&c| ratio <= c)
        .unwrap_or_else(|| 2f64.powf(ratio.log2().ceil()));
    let x = 1.0 + 2.0 / (class - 1.0);
    x + (x * x - 1.0).sqrt()
}

/// Points so that a function with a pole on the ellipse `ρ` is integrated (`plain`, error like
/// `ρ^{−2n}`) or interpolated (error like `ρ^{−n}`) to rounding.
fn rational_order(rho: f64, plain: bool) -> usize {
    if !rho.is_finite() {
        return 0;
    }
    let digits = 17.5 / rho.log10();
    let n = if plain { digits / 2.0 } else { digits + 1.0 };
    (n.ceil() as usize).min(MAX_ORDER)
}

/// A stiffness the basis divides by, piecewise linear through `(x, value)` nodes (two nodes at
/// one x: a step); its pieces are never cut by rows, only by its own nodes.
pub type Stiffness = [(f64, f64)];

/// The properties a station row carries weights for, in the order of
/// [`SpanRule::station_weights`]: m, me, Im, EI, GJ.
const STATION_PROPERTIES: [fn(&Station) -> f64; 5] =
    [|s| s.m, |s| s.me, |s| s.im, |s| s.ei, |s| s.gj];

/// The positions of the nearest rows with another x than row `r`'s, inboard and outboard (the
/// ends of its hat's support); `None` past the root or the tip.
fn neighbours(rows: &[Station], r: usize) -> (Option<f64>, Option<f64>) {
    let x = rows[r].x;
    let lo = rows[..r].iter().rev().find(|s| s.x < x).map(|s| s.x);
    let hi = rows[r + 1..].iter().find(|s| s.x > x).map(|s| s.x);
    (lo, hi)
}

/// Where the table's properties have breaks worth a change of rule: every row at which one of
/// m, me, Im, EI, GJ steps or changes slope by more than rounding, sorted.
pub fn table_breaks(table: &StationTable) -> Vec<f64> {
    let rows = table.rows();
    let props = STATION_PROPERTIES;
    let scale: [f64; 5] = props.map(|f| rows.iter().map(|s| f(s).abs()).fold(0.0, f64::max));
    // One pass over the distinct positions: rows `i..=j` at x, the last row before and the
    // first row after (the same rule as `Profile::negligible`, without building profiles).
    let mut out = Vec::new();
    let n = rows.len();
    let mut i = 1;
    while i + 1 < n {
        let x = rows[i].x;
        let mut j = i;
        while j + 1 < n && rows[j + 1].x == x {
            j += 1;
        }
        if j + 1 >= n {
            break;
        }
        let (l, r) = (&rows[i - 1], &rows[j + 1]);
        let broken = props.iter().zip(&scale).any(|(f, &sc)| {
            let jump = f(&rows[j]) - f(&rows[i]);
            let sl = (f(&rows[i]) - f(l)) / (x - l.x);
            let sr = (f(r) - f(&rows[j])) / (r.x - x);
            jump.abs() > STEP_ROUNDING * sc || (sr - sl).abs() > SLOPE_ROUNDING * sc
        });
        if broken {
            out.push(x);
        }
        i = j + 1;
    }
    out
}

impl SpanRule {
    /// The panels for a basis of highest wavenumber `basis_wavenumber`: breaks at `breaks` (where
    /// the basis's functions have kinks), at the table's breaks when there are at most
    /// [`MAX_TABLE_CUTS`] of them, and at the nodes of the stiffnesses it divides by, graded
    /// toward their soft ends (so that each changes by at most a factor 2 per panel), cut so that
    /// no panel spans more than [`MAX_PANEL_PHASE`] of the product of two functions; each panel's
    /// order makes the plain rule exact where `table_breaks` puts no row inside, and the
    /// interpolation of the smooth factor exact where it does.
    pub fn plan(
        table_breaks: &[f64],
        breaks: &[f64],
        stiffness: &[&Stiffness],
        basis_wavenumber: f64,
    ) -> Vec<SpanPanel> {
        let mut cuts = vec![0.0, 1.0];
        cuts.extend(breaks.iter().copied().filter(|&x| x > 0.0 && x < 1.0));
        if table_breaks.len() <= MAX_TABLE_CUTS {
            cuts.extend(table_breaks.iter().copied().filter(|&x| x > 0.0 && x < 1.0));
        }
        for s in stiffness {
            for w in s.windows(2) {
                let ((x0, v0), (x1, v1)) = (w[0], w[1]);
                if x1 <= x0 {
                    continue;
                }
                if x0 > 0.0 && x0 < 1.0 {
                    cuts.push(x0);
                }
                let mut t = Vec::new();
                grading_cuts(v0, v1, &mut t);
                cuts.extend(
                    t.iter()
                        .map(|t| x0 + t * (x1 - x0))
                        .filter(|&x| x > x0 && x < x1),
                );
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let k = 2.0 * basis_wavenumber.max(1.0);
        let mut panels = Vec::new();
        for c in cuts.windows(2) {
            let (a, b) = (c[0], c[1]);
            let h = b - a;
            if h <= 0.0 {
                continue;
            }
            let count = ((k * h) / MAX_PANEL_PHASE).ceil().max(1.0) as usize;
            let hp = h / count as f64;
            for p in 0..count {
                let pa = a + p as f64 * hp;
                let pb = if p + 1 == count {
                    b
                } else {
                    a + (p + 1) as f64 * hp
                };
                let rho = stiffness
                    .iter()
                    .map(|s| pole_rho(stiffness_at(s, pa, true), stiffness_at(s, pb, false)))
                    .fold(f64::INFINITY, f64::min);
                let phase = k * (pb - pa);
                let i = table_breaks.partition_point(|&x| x <= pa);
                let inside = i < table_breaks.len() && table_breaks[i] < pb;
                let order = if inside {
                    interpolation_order(phase).max(rational_order(rho, false))
                } else {
                    order_for(phase).max(rational_order(rho, true))
                };
                panels.push(SpanPanel {
                    a: pa,
                    b: pb,
                    order: order.clamp(2, MAX_ORDER),
                });
            }
        }
        panels
    }

    /// The rule for smooth functions of wavenumber up to `basis_wavenumber` (the cantilever
    /// basis) on a table: no breaks but where the table needs them.
    pub fn smooth(table: &StationTable, basis_wavenumber: f64) -> SpanRule {
        SpanRule::from_panels(SpanRule::plan(
            &table_breaks(table),
            &[],
            &[],
            basis_wavenumber,
        ))
    }

    /// The rule of a plan.
    pub fn from_panels(panels: Vec<SpanPanel>) -> SpanRule {
        let mut r = SpanRule {
            panels: Vec::new(),
            first: Vec::with_capacity(panels.len()),
            xi: Vec::new(),
            w: Vec::new(),
        };
        for p in &panels {
            r.first.push(r.xi.len());
            let gl = gauss_legendre(p.order);
            let half = 0.5 * (p.b - p.a);
            for (t, w) in gl.nodes.iter().zip(&gl.weights) {
                r.xi.push(p.a + half * (t + 1.0));
                r.w.push(half * w);
            }
        }
        r.panels = panels;
        r
    }

    /// Point coordinates ξ.
    pub fn points(&self) -> &[f64] {
        &self.xi
    }

    /// The plain Gauss weights (they sum to 1, the length of the span).
    pub fn weights(&self) -> &[f64] {
        &self.w
    }

    pub fn panels(&self) -> &[SpanPanel] {
        &self.panels
    }

    pub fn len(&self) -> usize {
        self.xi.len()
    }

    pub fn is_empty(&self) -> bool {
        self.xi.is_empty()
    }

    /// Whether this rule was made from `panels`.
    pub fn fits(&self, panels: &[SpanPanel]) -> bool {
        self.panels == panels
    }

    /// Weights `W_c = ∫ p ℓ_c` for the station property `p`: `Σ_c W_c F(ξ_c) = ∫₀¹ p F dξ` for
    /// every `F` that the panels' interpolation holds (see the module documentation).
    pub fn weights_for(&self, table: &StationTable, p: impl Fn(&Station) -> f64) -> Vec<f64> {
        let profile = Profile::of(table.rows().iter().map(|s| (s.x, p(s))));
        let mut out = [vec![0.0; self.len()]];
        self.profile_weights(&[&profile], 0..self.panels.len(), &mut out, 0);
        let [w] = out;
        w
    }

    /// [`Self::weights_for`] of m, me, Im, EI and GJ at once (the Legendre values at each row
    /// inside a panel are shared).
    pub fn station_weights(&self, table: &StationTable) -> [Vec<f64>; 5] {
        let rows = table.rows();
        let props = STATION_PROPERTIES;
        let profiles = props.map(|f| Profile::of(rows.iter().map(|s| (s.x, f(s)))));
        let refs: Vec<&Profile> = profiles.iter().collect();
        let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; self.len()]);
        self.profile_weights(&refs, 0..self.panels.len(), &mut out, 0);
        out
    }

    /// [`Self::station_weights`] of `table`, with the panels this rule shares with `prev` copied
    /// from `prev_weights` (the station weights of `prev_table` on `prev`, computed afresh, not
    /// updated in place) wherever no changed row reaches them. The result is the same, to the
    /// bit, as [`Self::station_weights`]: each panel's weights depend only on the panel and on the
    /// properties between the rows around it, and on each property's largest magnitude (which
    /// decides what counts as a break), so a copy is taken only where all of those are the same.
    /// An edit of one station that reshapes the enriched basis then pays for the panels near
    /// the edit, not for every row of a long table.
    pub fn station_weights_reusing(
        &self,
        table: &StationTable,
        prev: &SpanRule,
        prev_table: &StationTable,
        prev_weights: &[Vec<f64>; 5],
    ) -> [Vec<f64>; 5] {
        self.reusing_counted(table, prev, prev_table, prev_weights)
            .0
    }

    /// [`Self::station_weights_reusing`] and the number of panels copied.
    fn reusing_counted(
        &self,
        table: &StationTable,
        prev: &SpanRule,
        prev_table: &StationTable,
        prev_weights: &[Vec<f64>; 5],
    ) -> ([Vec<f64>; 5], usize) {
        let (rows, old) = (table.rows(), prev_table.rows());
        let props = STATION_PROPERTIES;
        let scale = |rows: &[Station], f: fn(&Station) -> f64| {
            rows.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
        };
        let same_rows = rows.len() == old.len()
            && rows.iter().zip(old).all(|(a, b)| a.x == b.x)
            && props.iter().all(|&f| scale(rows, f) == scale(old, f))
            && prev_weights.iter().all(|w| w.len() == prev.len());
        // The supports of the changed rows' hats: from the nearest row with another x on either
        // side to the nearest on the other.
        let mut reach: Vec<(f64, f64)> = Vec::new();
        if same_rows {
            for (r, (a, b)) in rows.iter().zip(old).enumerate() {
                if props.iter().any(|&f| f(a).to_bits() != f(b).to_bits()) {
                    let (lo, hi) = neighbours(rows, r);
                    reach.push((lo.unwrap_or(a.x), hi.unwrap_or(a.x)));
                }
            }
        }
        if !same_rows || reach.len() > MAX_REUSE_CHANGES {
            return (self.station_weights(table), 0);
        }
        let mut copied = 0;
        let profiles = props.map(|f| Profile::of(rows.iter().map(|s| (s.x, f(s)))));
        let refs: Vec<&Profile> = profiles.iter().collect();
        let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; self.len()]);
        let mut j = 0;
        let mut run_start: Option<usize> = None;
        for (i, p) in self.panels.iter().enumerate() {
            while j < prev.panels.len() && prev.panels[j].a < p.a {
                j += 1;
            }
            let shared = prev.panels.get(j) == Some(p);
            let touched = reach.iter().any(|&(lo, hi)| p.b > lo && p.a < hi);
            if shared && !touched {
                if let Some(s) = run_start.take() {
                    self.profile_weights(&refs, s..i, &mut out, 0);
                }
                copied += 1;
                let (to, from) = (self.first[i], prev.first[j]);
                for (o, w) in out.iter_mut().zip(prev_weights) {
                    o[to..to + p.order].copy_from_slice(&w[from..from + p.order]);
                }
            } else if run_start.is_none() {
                run_start = Some(i);
            }
        }
        if let Some(s) = run_start {
            self.profile_weights(&refs, s..self.panels.len(), &mut out, 0);
        }
        (out, copied)
    }

    /// `∂W/∂p_r`: the weights of the hat function of row `r` (1 at that row, on its side of a
    /// step, 0 at every other row): the first point they apply to and one weight per point from
    /// there (the points of the panels that meet the hat's support).
    pub fn hat_weights(&self, table: &StationTable, r: usize) -> (usize, Vec<f64>) {
        let rows = table.rows();
        let x = rows[r].x;
        let (lo, hi) = neighbours(rows, r);
        let same_before = r > 0 && rows[r - 1].x == x;
        let same_after = r + 1 < rows.len() && rows[r + 1].x == x;
        // The hat's own profile: zero at the neighbours, 1 at x on the side(s) this row is.
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(4);
        if let Some(l) = lo {
            pts.push((l, 0.0));
        }
        pts.push((x, if same_before { 0.0 } else { 1.0 }));
        pts.push((x, if same_after { 0.0 } else { 1.0 }));
        if let Some(h) = hi {
            pts.push((h, 0.0));
        }
        let profile = Profile::of(pts.into_iter());
        let (from, to) = (lo.unwrap_or(x), hi.unwrap_or(x));
        let p0 = self.panels.partition_point(|p| p.b <= from);
        let p1 = self.panels.partition_point(|p| p.a < to).max(p0);
        let start = self.first.get(p0).copied().unwrap_or(self.len());
        let end = self.first.get(p1).copied().unwrap_or(self.len());
        let mut out = [vec![0.0; end - start]];
        self.profile_weights(&[&profile], p0..p1, &mut out, start);
        let [w] = out;
        (start, w)
    }

    /// The product weights of each of `profiles` (which share their positions) on the panels
    /// `range`, into `out` (one array per profile, indexed from point `offset`).
    fn profile_weights(
        &self,
        profiles: &[&Profile],
        range: std::ops::Range<usize>,
        out: &mut [Vec<f64>],
        offset: usize,
    ) {
        let Some(&shape) = profiles.first() else {
            return;
        };
        let np = profiles.len();
        let mut dv = [0.0f64; MOMENTS];
        let mut ev = [0.0f64; MOMENTS];
        let mut mu: Vec<Vec<f64>> = vec![Vec::new(); np];
        for i in range {
            let panel = self.panels[i];
            let n = panel.order;
            let half = 0.5 * (panel.b - panel.a);
            let first = self.first[i] - offset;
            let gl = gauss_legendre(n);
            for m in mu.iter_mut() {
                m.clear();
                m.resize(n, 0.0);
            }
            let mut any = vec![false; np];
            let (g0, g1) = shape.groups_in(panel.a, panel.b);
            for g in g0..g1 {
                let x = shape.x[g];
                let mut moments_ready = false;
                for (k, pr) in profiles.iter().enumerate() {
                    let (jump, ds) = pr.break_at(g);
                    if pr.negligible(jump, ds) {
                        continue;
                    }
                    if !moments_ready {
                        let tau = ((x - panel.a) - (panel.b - x)) / (panel.b - panel.a);
                        break_moments(tau, n, &mut dv, &mut ev);
                        moments_ready = true;
                    }
                    any[k] = true;
                    let dst = ds * half;
                    for ((m, d), e) in mu[k].iter_mut().zip(&dv).zip(&ev) {
                        *m += jump * d + dst * e;
                    }
                }
            }
            for (k, pr) in profiles.iter().enumerate() {
                let (va, sa) = pr.outboard(panel.a);
                let o = &mut out[k];
                if !any[k] {
                    // Linear on the panel: the plain rule times the value at each point.
                    for c in 0..n {
                        let t = gl.nodes[c];
                        o[first + c] = half * gl.weights[c] * (va + sa * half * (t + 1.0));
                    }
                    continue;
                }
                // The linear part from the panel's start: p(a) + s (t + 1) in t.
                let st = sa * half;
                let m = &mut mu[k];
                m[0] += 2.0 * va + 2.0 * st;
                if n > 1 {
                    m[1] += 2.0 / 3.0 * st;
                }
                let v = moment_matrix(n);
                for c in 0..n {
                    let row = &v[c * n..(c + 1) * n];
                    o[first + c] = half * row.iter().zip(m.iter()).map(|(a, b)| a * b).sum::<f64>();
                }
            }
        }
    }
}

/// The value of a piecewise-linear stiffness at ξ, from its inboard or outboard side.
fn stiffness_at(s: &Stiffness, xi: f64, outboard: bool) -> f64 {
    if s.is_empty() {
        return 1.0;
    }
    let i = if outboard {
        s.partition_point(|n| n.0 <= xi)
    } else {
        s.partition_point(|n| n.0 < xi)
    };
    if i == 0 {
        return s[0].1;
    }
    if i >= s.len() {
        return s[s.len() - 1].1;
    }
    let ((x0, v0), (x1, v1)) = (s[i - 1], s[i]);
    if x1 <= x0 {
        return if outboard { v1 } else { v0 };
    }
    lerp_near(v0, v1, xi - x0, x1 - xi, x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reusing the panels two rules share gives the weights computed afresh, to the bit: for
    /// edits of one and of several rows (a step among them), on rules whose panels differ near
    /// the edit (a static response's break added, as the enriched basis does) and elsewhere.
    #[test]
    fn reused_station_weights_are_the_fresh_ones_to_the_bit() {
        let n = 301;
        let rows: Vec<Station> = (0..n)
            .map(|i| {
                let x = (i.min(n - 2) as f64 / (n - 2) as f64).min(1.0);
                let c = 1.0 - 0.7 * x;
                Station {
                    x,
                    m: 0.06 * c.powf(1.3),
                    me: -0.6 * c,
                    im: 90.0 * c * c,
                    ei: 6e10 * c.powf(3.6),
                    gj: 4e10 * c.powf(3.4),
                    chord: None,
                    ea: None,
                }
            })
            .collect();
        // A step at the tip (the last two rows share x = 1) and one at 0.4.
        let mut rows = rows;
        rows[120].x = rows[121].x;
        let plan = |t: &StationTable, breaks: &[f64]| {
            SpanRule::from_panels(SpanRule::plan(&table_breaks(t), breaks, &[], 40.0))
        };
        let old_table = StationTable::new(&rows);
        let before = plan(&old_table, &[0.3]);
        let fresh_before = before.station_weights(&old_table);
        let edits: [&[usize]; 3] = [&[150], &[120, 121], &[30, 77, 200, 299]];
        for rows_edited in edits {
            let mut new_rows = rows.clone();
            for &r in rows_edited {
                new_rows[r].ei *= 1.05;
                new_rows[r].m /= 1.05;
            }
            let t = StationTable::new(&new_rows);
            for breaks in [&[0.3][..], &[0.3, 0.5], &[0.3, 0.5, 0.9], &[]] {
                let after = plan(&t, breaks);
                let (reused, copied) =
                    after.reusing_counted(&t, &before, &old_table, &fresh_before);
                // On the same panels every one away from the edited rows is copied; with a
                // break added, those of the cut intervals the break left alone.
                let np = after.panels.len();
                let want = match breaks.len() {
                    0 => 0,
                    1 => np - 2 * rows_edited.len() - 1,
                    _ => 1,
                };
                assert!(copied >= want, "{copied} of {np} copied, breaks {breaks:?}");
                let fresh = after.station_weights(&t);
                for k in 0..5 {
                    assert_eq!(reused[k].len(), fresh[k].len());
                    for (c, (a, b)) in reused[k].iter().zip(&fresh[k]).enumerate() {
                        assert_eq!(
                            a.to_bits(),
                            b.to_bits(),
                            "edit {rows_edited:?}, breaks {breaks:?}, property {k}, point {c}"
                        );
                    }
                }
            }
        }
        // A moved row or a new largest value: everything afresh, still the same weights.
        let mut moved = rows.clone();
        moved[10].x += 1e-4;
        moved[0].ei *= 2.0;
        let t = StationTable::new(&moved);
        let after = plan(&t, &[0.3]);
        let (reused, copied) = after.reusing_counted(&t, &before, &old_table, &fresh_before);
        assert_eq!(copied, 0);
        assert_eq!(reused, after.station_weights(&t));
    }

    fn station(x: f64, m: f64) -> Station {
        Station {
            x,
            m,
            me: 0.0,
            im: 1.0,
            ei: 1.0,
            gj: 1.0,
            chord: None,
            ea: None,
        }
    }

    /// `∫₀¹ p F` by a Gauss rule on every row interval (the row-aligned way).
    fn brute(rows: &[Station], f: &dyn Fn(f64) -> f64) -> f64 {
        let gl = gauss_legendre(30);
        let mut s = 0.0;
        for w in rows.windows(2) {
            let (a, b) = (w[0].x, w[1].x);
            if b <= a {
                continue;
            }
            let half = 0.5 * (b - a);
            for (t, wt) in gl.nodes.iter().zip(&gl.weights) {
                let x = a + half * (t + 1.0);
                let p = w[0].m + (w[1].m - w[0].m) * (x - a) / (b - a);
                s += half * wt * p * f(x);
            }
        }
        s
    }

    #[test]
    fn product_weights_integrate_a_kinked_stepped_property_exactly() {
        // Rows at places no panel breaks at, with kinks and a step, against smooth factors.
        let rows = [
            station(0.0, 3.0),
            station(0.137, 1.0),
            station(0.31, 2.5),
            station(0.31, 0.4),
            station(0.52, 0.9),
            station(0.77, 7.0),
            station(1.0, 0.1),
        ];
        let table = StationTable::new(&rows);
        let tb = table_breaks(&table);
        let panels = SpanRule::plan(&tb, &[], &[], 6.0);
        let rule = SpanRule::from_panels(panels);
        let w = rule.weights_for(&table, |s| s.m);
        for k in [0.5f64, 3.0, 6.0] {
            let f = |x: f64| (k * x).cos() * (1.0 + x * x);
            let got: f64 = rule.points().iter().zip(&w).map(|(&x, w)| w * f(x)).sum();
            let want = brute(&rows, &f);
            assert!(
                (got - want).abs() < 1e-14 * want.abs().max(1.0),
                "k {k}: {got} vs {want}"
            );
        }
        // The hat weights sum to the property's weights.
        let mut sum = vec![0.0; rule.len()];
        for (r, s) in rows.iter().enumerate() {
            let (start, h) = rule.hat_weights(&table, r);
            for (i, v) in h.iter().enumerate() {
                sum[start + i] += s.m * v;
            }
        }
        for (a, b) in sum.iter().zip(&w) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }

    #[test]
    fn a_re_tabulated_property_gets_the_same_rule_and_weights() {
        let rows = [station(0.0, 2.0), station(0.4, 1.0), station(1.0, 3.0)];
        let mut fine = Vec::new();
        for w in rows.windows(2) {
            for j in 0..10 {
                fine.push(w[0].lerp(&w[1], j as f64 / 10.0));
            }
        }
        fine.push(rows[2]);
        let (t1, t2) = (StationTable::new(&rows), StationTable::new(&fine));
        let (b1, b2) = (table_breaks(&t1), table_breaks(&t2));
        assert_eq!(b1, b2, "the inserted rows are not breaks");
        let r = SpanRule::from_panels(SpanRule::plan(&b1, &[], &[], 10.0));
        let (w1, w2) = (r.weights_for(&t1, |s| s.m), r.weights_for(&t2, |s| s.m));
        for (a, b) in w1.iter().zip(&w2) {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
    }
}
