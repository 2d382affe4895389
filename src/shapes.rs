//! Mode shapes `y(ξ)`, `φ(ξ)` from generalized coordinates (`docs/method.md` §"Mode shapes": a
//! mode is `q = T r`, and the expansion gives the shapes).

use nalgebra::DVector;

use crate::assembly::Layout;
use crate::basis::{Basis, Jet};

/// A field smaller than this fraction of its largest coefficient is zero: at the tip (then
/// the sign is taken where the field is largest) and at a node.
const NEGLIGIBLE: f64 = 1e-9;
/// Samples along the span where the sign of a mode whose tip is a node is decided.
const SIGN_SAMPLES: usize = 41;

/// Deflection and twist sampled along the span.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// ξ = x/L.
    pub x: Vec<f64>,
    /// Deflection of the elastic axis (length units of the model).
    pub y: Vec<f64>,
    /// Twist, radians.
    pub phi: Vec<f64>,
}

/// Evaluates `y(ξ) = a0 + ā0 ξ + Σ a_n y_n(ξ)` and `φ(ξ) = b0 + Σ b_m φ_m(ξ)`, reusing its
/// row buffers from one station to the next.
struct Evaluator<'a> {
    basis: &'a Basis,
    nd: usize,
    yr: Vec<Jet>,
    pr: Vec<Jet>,
}

impl<'a> Evaluator<'a> {
    fn new(basis: &'a Basis, layout: Layout) -> Evaluator<'a> {
        Evaluator {
            basis,
            nd: layout.n_deflection(),
            yr: vec![Jet::default(); layout.n_deflection()],
            pr: vec![Jet::default(); layout.n_twist()],
        }
    }

    fn at(&mut self, q: &DVector<f64>, xi: f64) -> (f64, f64) {
        self.basis.deflection_row(xi, &mut self.yr);
        self.basis.twist_row(xi, &mut self.pr);
        let y = self.yr.iter().enumerate().map(|(i, j)| j.v * q[i]).sum();
        let phi = self
            .pr
            .iter()
            .enumerate()
            .map(|(i, j)| j.v * q[self.nd + i])
            .sum();
        (y, phi)
    }
}

/// The shape at `points` equally spaced stations from root to tip.
pub fn mode_shape(basis: &Basis, layout: Layout, q: &DVector<f64>, points: usize) -> Shape {
    let points = points.max(2);
    let mut eval = Evaluator::new(basis, layout);
    let mut s = Shape {
        x: Vec::with_capacity(points),
        y: Vec::with_capacity(points),
        phi: Vec::with_capacity(points),
    };
    for i in 0..points {
        let xi = i as f64 / (points - 1) as f64;
        let (y, phi) = eval.at(q, xi);
        s.x.push(xi);
        s.y.push(y);
        s.phi.push(phi);
    }
    s
}

/// The shape at the stations `xs` (any ξ in 0..1, in any order).
pub fn shape_at(basis: &Basis, layout: Layout, q: &DVector<f64>, xs: &[f64]) -> Shape {
    let mut eval = Evaluator::new(basis, layout);
    let (mut y, mut phi) = (Vec::with_capacity(xs.len()), Vec::with_capacity(xs.len()));
    for &xi in xs {
        let (a, b) = eval.at(q, xi);
        y.push(a);
        phi.push(b);
    }
    Shape {
        x: xs.to_vec(),
        y,
        phi,
    }
}

/// The tip values of every deflection and twist function, `(Y(1), Ψ(1))`: computed once per
/// basis, they give each mode's tip deflection and twist as dot products.
pub fn tip_rows(basis: &Basis, layout: Layout) -> (DVector<f64>, DVector<f64>) {
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let mut yr = vec![Jet::default(); nd];
    let mut pr = vec![Jet::default(); nt];
    basis.deflection_row(1.0, &mut yr);
    basis.twist_row(1.0, &mut pr);
    (
        DVector::from_iterator(nd, yr.iter().map(|j| j.v)),
        DVector::from_iterator(nt, pr.iter().map(|j| j.v)),
    )
}

/// Choose the sign of a mode so that its dominant field (bending when `bending_fraction ≥ ½`)
/// is positive at the tip, or at its largest value where the tip is a node. `tips` comes from
/// [`tip_rows`].
pub fn fix_sign(
    basis: &Basis,
    layout: Layout,
    tips: &(DVector<f64>, DVector<f64>),
    q: DVector<f64>,
    bending_fraction: f64,
) -> DVector<f64> {
    let nd = layout.n_deflection();
    let bending = bending_fraction >= 0.5;
    let tip = if bending {
        tips.0.dot(&q.rows(0, nd))
    } else {
        tips.1.dot(&q.rows(nd, layout.n_twist()))
    };
    // The tip is a node only by accident; then look along the span (rare, so sampling is fine).
    let scale = q.amax();
    let reference = if tip.abs() > NEGLIGIBLE * scale {
        tip
    } else {
        let s = mode_shape(basis, layout, &q, SIGN_SAMPLES);
        let v = if bending { &s.y } else { &s.phi };
        v.iter()
            .cloned()
            .fold(0.0, |m: f64, x| if x.abs() > m.abs() { x } else { m })
    };
    if reference < 0.0 { -q } else { q }
}

/// Stations where a sampled curve changes sign (linear interpolation between samples); a curve
/// that is zero everywhere has no nodes. The root, where a clamped field is zero, is not a node.
pub fn nodes(x: &[f64], v: &[f64]) -> Vec<f64> {
    let max = v.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    if max == 0.0 {
        return Vec::new();
    }
    let tol = NEGLIGIBLE * max;
    let mut out = Vec::new();
    for i in 1..v.len().min(x.len()) {
        let (a, b) = (v[i - 1], v[i]);
        if a.abs() <= tol {
            continue;
        }
        if a * b < 0.0 || (b.abs() <= tol && i + 1 < v.len() && a * v[i + 1] < 0.0) {
            let t = a / (a - b);
            out.push(x[i - 1] + t * (x[i] - x[i - 1]));
        }
    }
    out
}
