//! Shape functions of the Ritz expansion (`docs/method.md` §"Ritz expansion").
//!
//! The expansion is `y(ξ) = a0 + ā0 ξ + Σ a_n y_n(ξ)`, `φ(ξ) = b0 + Σ b_m φ_m(ξ)`. The rigid
//! terms (1, ξ for deflection and 1 for twist) are always present; the elastic functions are an
//! open list of [`ShapeFunction`]s. The only contract an elastic function must meet is the
//! clamped-root geometry (`y(0) = y'(0) = 0` for deflection, `φ(0) = 0` for twist), so that the
//! root motion is carried by the rigid coordinates alone; [`Basis::new`] checks it.

mod error;
pub use error::BasisError;

pub mod enrichment;
mod orthogonal;

use std::f64::consts::PI;

pub use enrichment::{Added, Enrichment};

use crate::model::BasisKind;
use crate::roots::newton;

/// Value and first two derivatives with respect to ξ = x/L.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jet {
    pub v: f64,
    pub d1: f64,
    pub d2: f64,
}

/// One function of the expansion, evaluated at any ξ in 0..1.
pub trait ShapeFunction: Send + Sync {
    /// Value and ξ-derivatives at `xi`.
    fn eval(&self, xi: f64) -> Jet;
    /// Highest spatial rate (oscillation or decay) in radians per unit ξ; sizes the quadrature.
    fn wavenumber(&self) -> f64;
    /// A short label for tables ("y3", "phi2").
    fn label(&self) -> String;
}

/// The n-th bending mode of a uniform cantilever, unit tip deflection:
/// `y_n ∝ cosh βξ − cos βξ − σ(sinh βξ − sin βξ)`, `cos β cosh β = −1`
/// (`docs/method.md` §"Ritz expansion").
///
/// Written with decaying exponentials, `cosh z − σ sinh z = ½[(1+σ)e^{−z} + (1−σ)e^{z}]`, and
/// `(1−σ)e^{βξ} = 2(sin β − cos β − e^{−β}) e^{β(ξ−1)} / (1 − e^{−2β} + 2e^{−β} sin β)`, so nothing
/// of size e^β is ever subtracted and n = 40 keeps ~1e-13 accuracy.
#[derive(Debug, Clone)]
pub struct CantileverBending {
    n: usize,
    beta: f64,
    sigma: f64,
    /// `(sin β − cos β − e^{−β}) / (1 − e^{−2β} + 2e^{−β} sin β)`, the coefficient of e^{β(ξ−1)}.
    tip_coeff: f64,
    /// 1 / W(1), so that the function has unit tip deflection.
    scale: f64,
}

/// Root β_n of `cos β cosh β = −1`, found by Newton's method on the well-scaled
/// `g(β) = cos β + 1/cosh β` (`docs/method.md` §"Ritz expansion"), from the tabulated β_1 or
/// the asymptote (2n − 1)π/2, which is within e^{−β} of the root.
pub fn cantilever_beta(n: usize) -> f64 {
    // Newton converges in a few steps for every n (see the test to n = 400); should it
    // ever not, the start is within e^{-β} of the root.
    cantilever_beta_newton(n).unwrap_or_else(|_| cantilever_beta_start(n))
}

fn cantilever_beta_start(n: usize) -> f64 {
    if n <= 1 {
        1.875_104_068_711_961
    } else {
        (2.0 * n as f64 - 1.0) * PI / 2.0
    }
}

fn cantilever_beta_newton(n: usize) -> Result<f64, crate::roots::RootError> {
    newton(
        |b| (b.cos() + 1.0 / b.cosh(), -b.sin() - b.tanh() / b.cosh()),
        cantilever_beta_start(n),
        50,
        1e-15,
    )
}

impl CantileverBending {
    /// The n-th mode, n = 1, 2, …
    pub fn new(n: usize) -> CantileverBending {
        let n = n.max(1);
        let beta = cantilever_beta(n);
        let e = (-beta).exp();
        let den = 1.0 - e * e + 2.0 * e * beta.sin();
        let sigma = (1.0 + e * e + 2.0 * e * beta.cos()) / den;
        let tip_coeff = (beta.sin() - beta.cos() - e) / den;
        let mut f = CantileverBending {
            n,
            beta,
            sigma,
            tip_coeff,
            scale: 1.0,
        };
        let w1 = f.eval_unscaled(1.0).v;
        f.scale = 1.0 / w1;
        f
    }

    pub fn beta(&self) -> f64 {
        self.beta
    }

    fn eval_unscaled(&self, xi: f64) -> Jet {
        let b = self.beta;
        let z = b * xi;
        let a = 0.5 * (1.0 + self.sigma) * (-z).exp();
        let bb = self.tip_coeff * (b * (xi - 1.0)).exp();
        let (s, c) = z.sin_cos();
        Jet {
            v: a + bb - c + self.sigma * s,
            d1: b * (-a + bb + s + self.sigma * c),
            d2: b * b * (a + bb + c - self.sigma * s),
        }
    }
}

impl ShapeFunction for CantileverBending {
    fn eval(&self, xi: f64) -> Jet {
        let j = self.eval_unscaled(xi);
        Jet {
            v: j.v * self.scale,
            d1: j.d1 * self.scale,
            d2: j.d2 * self.scale,
        }
    }

    fn wavenumber(&self) -> f64 {
        self.beta
    }

    fn label(&self) -> String {
        format!("y{}", self.n)
    }
}

/// The m-th torsion mode of a uniform cantilever, unit tip twist:
/// `φ_m(ξ) = (−1)^{m+1} sin((2m−1)πξ/2)` (`docs/method.md` §"Ritz expansion").
#[derive(Debug, Clone)]
pub struct CantileverTorsion {
    m: usize,
    k: f64,
    sign: f64,
}

impl CantileverTorsion {
    /// The m-th mode, m = 1, 2, …
    pub fn new(m: usize) -> CantileverTorsion {
        let m = m.max(1);
        CantileverTorsion {
            m,
            k: (2.0 * m as f64 - 1.0) * PI / 2.0,
            sign: if m % 2 == 1 { 1.0 } else { -1.0 },
        }
    }
}

impl ShapeFunction for CantileverTorsion {
    fn eval(&self, xi: f64) -> Jet {
        let (s, c) = (self.k * xi).sin_cos();
        Jet {
            v: self.sign * s,
            d1: self.sign * self.k * c,
            d2: -self.sign * self.k * self.k * s,
        }
    }

    fn wavenumber(&self) -> f64 {
        self.k
    }

    fn label(&self) -> String {
        format!("phi{}", self.m)
    }
}

/// Reusable buffers for evaluating the added functions at many points.
#[derive(Debug, Default)]
pub struct Scratch {
    bending: Vec<Jet>,
    twist: Vec<Jet>,
}

/// How far from zero a function's root value (and a bending function's root slope) may be
/// and still count as clamped: rounding in a function of unit tip value, nothing more.
const ROOT_TOLERANCE: f64 = 1e-12;

/// The elastic functions of an expansion; the rigid terms are implicit.
pub struct Basis {
    bending: Vec<Box<dyn ShapeFunction>>,
    torsion: Vec<Box<dyn ShapeFunction>>,
    kind: BasisKind,
    /// The enrichment the functions after the cantilever ones came from (empty otherwise).
    enrichment: Enrichment,
    /// Its functions, after the ones above in each field, evaluated together at each point.
    added: Option<Added>,
    /// The added functions made orthogonal to the cantilever ones and to each other:
    /// (deflection, twist).
    mix: (orthogonal::Mix, orthogonal::Mix),
    /// Cantilever bending and torsion modes among the functions (they come first).
    cantilever: (usize, usize),
}

impl std::fmt::Debug for Basis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Basis")
            .field("kind", &self.kind)
            .field("bending", &self.bending.len())
            .field("torsion", &self.torsion.len())
            .finish()
    }
}

impl Basis {
    /// The paper's basis: N cantilever bending modes and M cantilever torsion modes.
    pub fn cantilever(n: usize, m: usize) -> Basis {
        Basis {
            bending: (1..=n)
                .map(|i| Box::new(CantileverBending::new(i)) as Box<dyn ShapeFunction>)
                .collect(),
            torsion: (1..=m)
                .map(|i| Box::new(CantileverTorsion::new(i)) as Box<dyn ShapeFunction>)
                .collect(),
            kind: BasisKind::Cantilever,
            enrichment: Enrichment::default(),
            added: None,
            mix: Default::default(),
            cantilever: (n, m),
        }
    }

    /// N cantilever bending and M torsion modes followed by the static responses of
    /// `enrichment` (`docs/method.md` §"Enrichment for concentrated masses and steps"): unit
    /// forces, then unit moments, among the bending functions; unit torques among the twist
    /// functions. Adding cantilever modes only adds functions, so the bases are nested.
    ///
    /// Each added function is then made orthogonal to the cantilever functions and to the
    /// added ones before it (`docs/method.md` §"Dependent functions"): the span is the same,
    /// its Gram matrices are well conditioned, and one left with nothing of its own is dropped.
    pub fn enriched(n: usize, m: usize, enrichment: &Enrichment) -> Basis {
        Basis::enriched_like(n, m, enrichment, None)
    }

    /// [`Self::enriched`], reusing the orthogonalization of `like` where its functions sit at
    /// the same places (an edit of EI or GJ values reshapes the static responses but moves
    /// none): the span is the same whatever invertible mix is used, and the old one, computed
    /// for nearly the same functions, keeps the new ones nearly orthogonal
    /// (`docs/method.md` §"Dependent functions").
    pub fn enriched_like(
        n: usize,
        m: usize,
        enrichment: &Enrichment,
        like: Option<&Basis>,
    ) -> Basis {
        let mut b = Basis::cantilever(n, m);
        b.added = (!enrichment.is_empty()).then(|| enrichment.functions());
        b.kind = BasisKind::Enriched;
        b.enrichment = enrichment.clone();
        if let Some(old) = like
            && old.kind == BasisKind::Enriched
            && old.cantilever == b.cantilever
            && old.enrichment.same_places(enrichment)
        {
            b.mix = old.mix.clone();
            return b;
        }
        if let Some(a) = &b.added {
            // A rule that integrates the products of the functions to rounding: breaks at
            // their kinks, graded where their stiffness varies.
            let (ei, gj) = (enrichment.ei_nodes(), enrichment.gj_nodes());
            let rule = crate::quadrature::SpanRule::from_panels(crate::quadrature::SpanRule::plan(
                &[],
                &enrichment.breakpoints(),
                &[&ei, &gj],
                b.max_wavenumber(),
            ));
            let (pts, w) = (rule.points(), rule.weights());
            let cb: Vec<Vec<f64>> = b
                .bending
                .iter()
                .map(|f| orthogonal::samples(f.as_ref(), pts, 2))
                .collect();
            // The added functions a row at a time (they share the stiffness integrals there).
            let (mut ab, mut at) = (
                vec![Vec::with_capacity(pts.len()); a.bending.len()],
                vec![Vec::with_capacity(pts.len()); a.twist.len()],
            );
            let (mut rb, mut rt) = (
                vec![Jet::default(); a.bending.len()],
                vec![Jet::default(); a.twist.len()],
            );
            for &x in pts {
                a.bending_row(x, &mut rb);
                a.twist_row(x, &mut rt);
                for (col, j) in ab.iter_mut().zip(&rb) {
                    col.push(j.d2);
                }
                for (col, j) in at.iter_mut().zip(&rt) {
                    col.push(j.d1);
                }
            }
            let ct: Vec<Vec<f64>> = b
                .torsion
                .iter()
                .map(|f| orthogonal::samples(f.as_ref(), pts, 1))
                .collect();
            b.mix = (
                orthogonal::Mix::new(w, &cb, &ab),
                orthogonal::Mix::new(w, &ct, &at),
            );
        }
        b
    }

    /// Which kind of basis this is.
    pub fn kind(&self) -> BasisKind {
        self.kind
    }

    /// The enrichment of an enriched basis (empty for the cantilever one).
    pub fn enrichment(&self) -> &Enrichment {
        &self.enrichment
    }

    /// The numbers (N, M) of cantilever bending and torsion modes among the functions.
    pub fn cantilever_counts(&self) -> (usize, usize) {
        self.cantilever
    }

    /// Any functions that meet the clamped-root contract (see the module documentation).
    pub fn new(
        bending: Vec<Box<dyn ShapeFunction>>,
        torsion: Vec<Box<dyn ShapeFunction>>,
    ) -> Result<Basis, BasisError> {
        for f in &bending {
            let j = f.eval(0.0);
            if j.v.abs() > ROOT_TOLERANCE || j.d1.abs() > ROOT_TOLERANCE {
                return Err(BasisError::BendingRoot(f.label()));
            }
        }
        for f in &torsion {
            if f.eval(0.0).v.abs() > ROOT_TOLERANCE {
                return Err(BasisError::TorsionRoot(f.label()));
            }
        }
        Ok(Basis {
            bending,
            torsion,
            kind: BasisKind::Cantilever,
            enrichment: Enrichment::default(),
            added: None,
            mix: Default::default(),
            cantilever: (0, 0),
        })
    }

    /// Number of elastic bending functions (cantilever, then enrichment).
    pub fn n_bending(&self) -> usize {
        self.bending.len() + self.mix.0.len()
    }

    /// Number of elastic twist functions.
    pub fn n_torsion(&self) -> usize {
        self.torsion.len() + self.mix.1.len()
    }

    /// The labels of the elastic bending functions, in coordinate order ("y3", "force[0..0.34]";
    /// an added function is its raw static response with the functions before it taken out).
    pub fn bending_labels(&self) -> Vec<String> {
        let added: Vec<String> = self.added.as_ref().map_or(Vec::new(), |a| {
            self.mix
                .0
                .kept
                .iter()
                .map(|&k| a.bending[k].label())
                .collect()
        });
        self.bending
            .iter()
            .map(|f| f.label())
            .chain(added)
            .collect()
    }

    /// The labels of the elastic twist functions, in coordinate order.
    pub fn torsion_labels(&self) -> Vec<String> {
        let added: Vec<String> = self.added.as_ref().map_or(Vec::new(), |a| {
            self.mix
                .1
                .kept
                .iter()
                .map(|&k| a.twist[k].label())
                .collect()
        });
        self.torsion
            .iter()
            .map(|f| f.label())
            .chain(added)
            .collect()
    }

    /// Highest wavenumber of any function (at least 1, for the rigid terms); the static
    /// responses are slowly varying between their kinks, where the rule breaks.
    pub fn max_wavenumber(&self) -> f64 {
        self.bending
            .iter()
            .chain(self.torsion.iter())
            .map(|f| f.wavenumber())
            .fold(1.0, f64::max)
    }

    /// The enrichment functions alone at ξ: bending into `bending`, twist into `twist`.
    pub fn added_rows(&self, xi: f64, bending: &mut [Jet], twist: &mut [Jet]) {
        if self.added.is_none() {
            return;
        }
        let cb: Vec<Jet> = self.bending.iter().map(|f| f.eval(xi)).collect();
        let ct: Vec<Jet> = self.torsion.iter().map(|f| f.eval(xi)).collect();
        let mut scratch = Scratch::default();
        self.added_rows_given(xi, &cb, &ct, &mut scratch, bending, twist);
    }

    /// [`Self::added_rows`] given the cantilever functions' values at ξ (`cantilever_b`,
    /// `cantilever_t`, as a sampled basis already holds them) and reusable buffers.
    pub fn added_rows_given(
        &self,
        xi: f64,
        cantilever_b: &[Jet],
        cantilever_t: &[Jet],
        scratch: &mut Scratch,
        bending: &mut [Jet],
        twist: &mut [Jet],
    ) {
        self.mixed_bending(xi, cantilever_b, &mut scratch.bending, bending);
        self.mixed_twist(xi, cantilever_t, &mut scratch.twist, twist);
    }

    /// The added bending functions at ξ from the cantilever ones' values there.
    fn mixed_bending(&self, xi: f64, cantilever: &[Jet], raw: &mut Vec<Jet>, out: &mut [Jet]) {
        if let Some(a) = &self.added
            && !self.mix.0.is_empty()
        {
            raw.resize(a.bending.len(), Jet::default());
            a.bending_row(xi, raw);
            self.mix.0.apply(raw, cantilever, out);
        }
    }

    /// The added twist functions at ξ from the cantilever ones' values there.
    fn mixed_twist(&self, xi: f64, cantilever: &[Jet], raw: &mut Vec<Jet>, out: &mut [Jet]) {
        if let Some(a) = &self.added
            && !self.mix.1.is_empty()
        {
            raw.resize(a.twist.len(), Jet::default());
            a.twist_row(xi, raw);
            self.mix.1.apply(raw, cantilever, out);
        }
    }

    /// Deflection shapes `Y = (1, ξ, y_1..y_N)` at ξ, written into `out` (length N + 2).
    pub fn deflection_row(&self, xi: f64, out: &mut [Jet]) {
        out[0] = Jet {
            v: 1.0,
            d1: 0.0,
            d2: 0.0,
        };
        out[1] = Jet {
            v: xi,
            d1: 1.0,
            d2: 0.0,
        };
        let nb = self.bending.len();
        for (o, f) in out[2..].iter_mut().zip(&self.bending) {
            *o = f.eval(xi);
        }
        let (head, tail) = out.split_at_mut(2 + nb);
        self.mixed_bending(xi, &head[2..], &mut Vec::new(), tail);
    }

    /// Twist shapes `Ψ = (1, φ_1..φ_M)` at ξ, written into `out` (length M + 1).
    pub fn twist_row(&self, xi: f64, out: &mut [Jet]) {
        out[0] = Jet {
            v: 1.0,
            d1: 0.0,
            d2: 0.0,
        };
        let nt = self.torsion.len();
        for (o, f) in out[1..].iter_mut().zip(&self.torsion) {
            *o = f.eval(xi);
        }
        let (head, tail) = out.split_at_mut(1 + nt);
        self.mixed_twist(xi, &head[1..], &mut Vec::new(), tail);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton converges, to a root of cos β cosh β = −1 that lies within e^{−β} of the
    /// asymptote, for every index a basis could ask for.
    #[test]
    fn cantilever_newton_converges_to_n_400() {
        for n in 1..=400 {
            let beta = cantilever_beta_newton(n).unwrap_or_else(|e| panic!("n = {n}: {e}"));
            assert!((beta.cos() + 1.0 / beta.cosh()).abs() < 1e-12);
            if n >= 3 {
                assert!(
                    (beta - cantilever_beta_start(n)).abs()
                        < (3.0 * (-beta).exp()).max(4.0 * f64::EPSILON * beta)
                );
            }
        }
        assert!((cantilever_beta(2) - 4.694_091_132_974_175).abs() < 1e-12);
    }
}
