//! The discrete model: scaled properties, root coordinates, mesh, degrees of freedom and the
//! assembled stiffness and mass.
//!
//! # Scaling
//!
//! With the deflection measured in semispans (`ŷ = y/L`), the station coordinate `ξ` as the
//! variable, and the energies multiplied by `L` (strain) and `1/L` (kinetic), the pencil is
//!
//! ```text
//! strain   ½∫ EI ŷ''² dξ + ½∫ GJ φ'² dξ + ½ α L³ (ŷ(0) + eα φ(0)/(L cosΛ))²
//! kinetic  ½∫ (m L² ŷ² + 2 me L ŷ φ + Im φ²) dξ + fuselage and point masses
//! ```
//!
//! (primes are `d/dξ`, so `ŷ'` is the physical slope), with eigenvalue `ω² L²`. Stiffness is
//! divided by the largest station EI or GJ and inertia by the largest inertia term, so the
//! numbers are of order one whatever the units; `ω = √λ · √(k_ref/j_ref) / L`.
//!
//! # Degrees of freedom
//!
//! Bending: cubic Hermite elements, `ŷ` and `ŷ'` at each node. Twist: quadratic Lagrange
//! elements, `φ` at each node and at each element midpoint (only C⁰, so the twist may kink
//! where a point mass's inertia torque acts). The root node carries no nodal unknowns: its
//! motion is a combination of the free root coordinates allowed by the case, and every other
//! node's unknowns are measured from the rigid motion those coordinates define
//! (`ŷ − ŷ0 − s0 ξ`, `ŷ' − s0`, `φ − φ0`). A rigid motion strains nothing, so the stiffness
//! has no entry on the root coordinates at all (exactly, not to rounding) except the
//! suspension spring's; the mass couples them to every node, which the banded solver carries
//! as a border.
//!
//! An element much shorter than its neighbours (two breakpoints close together) would be a
//! stiff link whose huge entries cancel in the factorization. Its far node is therefore
//! measured from the rigid extrapolation of its near node, so that its stiffness acts on its
//! own unknowns only and nothing cancels.

use super::FemError;
use super::banded::{Bordered, MAX_BORDER};
use crate::model::{Case, Coupling, Model};

/// Breakpoints closer than this (in ξ) are one.
const MERGE: f64 = 1e-12;
/// A base interval shorter than this fraction of the target element length is a single short
/// element, never refined (its share of the discretization error is negligible).
const SHORT: f64 = 0.05;
/// Sines of sweep below this are unswept where that changes which root motions exist (the
/// same rule as the Ritz solver's, so both count the same rigid modes).
const UNSWEPT: f64 = 1e-12;

/// Scaled properties per unit span at one point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Coef {
    /// `m L² / j_ref`
    pub m: f64,
    /// `me L / j_ref`
    pub me: f64,
    /// `Im / j_ref`
    pub im: f64,
    /// `EI / k_ref`
    pub ei: f64,
    /// `GJ / k_ref`
    pub gj: f64,
}

impl Coef {
    fn lerp(&self, o: &Coef, t: f64) -> Coef {
        let l = |a: f64, b: f64| a + (b - a) * t;
        Coef {
            m: l(self.m, o.m),
            me: l(self.me, o.me),
            im: l(self.im, o.im),
            ei: l(self.ei, o.ei),
            gj: l(self.gj, o.gj),
        }
    }
}

/// A point mass, scaled: kinetic form `[[my, myp], [myp, mp]]` over `(ŷ, φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lump {
    pub x: f64,
    pub my: f64,
    pub myp: f64,
    pub mp: f64,
}

/// The free root coordinates of a case and coupling: root motions over `(ŷ0, s0, φ0)` (heave
/// in semispans, physical slope, twist). The first `rigid` are free rigid-body motions; a
/// last one held by the suspension spring has stiffness `spring`.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    pub cols: Vec<[f64; 3]>,
    pub names: Vec<&'static str>,
    pub rigid: usize,
    pub spring: f64,
    /// Whether the model's spring acts in this analysis (symmetric case, and it restrains a
    /// free root motion).
    pub spring_used: bool,
}

/// The model in the scaled form used by the elements.
#[derive(Debug, Clone)]
pub struct Scaled {
    pub stations: Vec<(f64, Coef)>,
    pub lumps: Vec<Lump>,
    /// `[mF L, mF eF, IFP / L, IFR / L] / j_ref`
    pub fuselage: [f64; 4],
    pub sin: f64,
    pub cos: f64,
    pub bending: bool,
    pub torsion: bool,
    pub root: Root,
    /// `ω = √λ · omega_factor`.
    pub omega_factor: f64,
    /// Physical modal mass of a unit scaled vector: `L · j_ref`.
    pub mass_unit: f64,
    pub semispan: f64,
}

fn invalid(field: impl Into<String>, reason: &'static str) -> FemError {
    FemError::InvalidModel {
        field: field.into(),
        reason,
    }
}

/// The checks the algorithm relies on (normally guaranteed by `Model::validate`).
fn check(model: &Model) -> Result<(), FemError> {
    let fin = |v: f64| v.is_finite();
    if !(fin(model.semispan) && model.semispan > 0.0) {
        return Err(invalid("semispan", "must be a finite number > 0"));
    }
    if !(fin(model.sweep_deg) && model.sweep_deg.abs() < 90.0) {
        return Err(invalid("sweep_deg", "must be finite and below 90 degrees"));
    }
    let st = &model.stations;
    if st.len() < 2 || st[0].x != 0.0 || st[st.len() - 1].x != 1.0 {
        return Err(invalid(
            "stations",
            "need at least two rows, the first at x = 0 and the last at x = 1",
        ));
    }
    for (i, s) in st.iter().enumerate() {
        let ok = [s.x, s.m, s.me, s.im, s.ei, s.gj].iter().all(|v| fin(*v))
            && s.m >= 0.0
            && s.im >= 0.0
            && s.ei > 0.0
            && s.gj > 0.0
            && (i == 0 || s.x >= st[i - 1].x);
        if !ok {
            return Err(invalid(
                format!("stations[{i}]"),
                "must be finite, in increasing x, with m, Im >= 0 and EI, GJ > 0",
            ));
        }
    }
    for (i, p) in model.point_masses.iter().enumerate() {
        let ok = [p.x, p.mass, p.me, p.im].iter().all(|v| fin(*v))
            && (0.0..=1.0).contains(&p.x)
            && p.mass >= 0.0
            && p.im >= 0.0;
        if !ok {
            return Err(invalid(
                format!("point_masses[{i}]"),
                "must be finite, at x in 0..1, with mass and Im >= 0",
            ));
        }
    }
    let f = &model.fuselage;
    if ![f.mass, f.e, f.pitch_inertia, f.roll_inertia]
        .iter()
        .all(|v| fin(*v))
        || f.mass < 0.0
        || f.pitch_inertia < 0.0
        || f.roll_inertia < 0.0
    {
        return Err(invalid(
            "fuselage",
            "must be finite with mass and inertias >= 0",
        ));
    }
    let s = &model.suspension;
    if !(fin(s.stiffness) && fin(s.e) && s.stiffness >= 0.0) {
        return Err(invalid("suspension", "must be finite with stiffness >= 0"));
    }
    Ok(())
}

/// The free root motions for a case and coupling (see the module docs of `fem`).
fn root_motions(
    case: Case,
    coupling: Coupling,
    sin: f64,
    cos: f64,
) -> Result<Vec<([f64; 3], &'static str)>, FemError> {
    let swept = sin.abs() > UNSWEPT;
    let tan = sin / cos;
    Ok(match (case, coupling) {
        (Case::Cantilever, _) => vec![],
        // Φ = s0 cosΛ + φ0 sinΛ = 0: heave free, s0 = −tanΛ φ0.
        (Case::Symmetric, Coupling::Coupled) => {
            vec![([1.0, 0.0, 0.0], "heave"), ([0.0, -tan, 1.0], "pitch")]
        }
        // φ ≡ 0, so Φ = 0 clamps the slope.
        (Case::Symmetric, Coupling::Bending) => vec![([1.0, 0.0, 0.0], "heave")],
        (Case::Symmetric, Coupling::Torsion) if swept => {
            return Err(FemError::SweptSymmetricTorsion);
        }
        (Case::Symmetric, Coupling::Torsion) => vec![([0.0, 0.0, 1.0], "pitch")],
        // y(0) = 0 and θ = φ0 cosΛ − s0 sinΛ = 0: φ0 = tanΛ s0.
        (Case::Antisymmetric, Coupling::Coupled) => vec![([0.0, 1.0, tan], "roll")],
        // φ ≡ 0: θ = −s0 sinΛ = 0 clamps the slope of a swept wing.
        (Case::Antisymmetric, Coupling::Bending) if swept => vec![],
        (Case::Antisymmetric, Coupling::Bending) => vec![([0.0, 1.0, 0.0], "roll")],
        // y ≡ 0: θ = φ0 cosΛ = 0 clamps the twist.
        (Case::Antisymmetric, Coupling::Torsion) => vec![],
    })
}

/// A nonzero input that must stay a normal, finite number after scaling.
fn scaled(v: f64, what: &'static str) -> Result<f64, FemError> {
    if !v.is_finite() {
        return Err(FemError::OutOfRange { what });
    }
    Ok(v)
}

fn nonzero_kept(input: f64, out: f64, what: &'static str) -> Result<f64, FemError> {
    if !out.is_finite() || (input != 0.0 && !out.is_normal()) {
        return Err(FemError::OutOfRange { what });
    }
    Ok(out)
}

impl Scaled {
    pub fn new(model: &Model, case: Case, coupling: Coupling) -> Result<Scaled, FemError> {
        check(model)?;
        let l = model.semispan;
        let (sin, cos) = model.sweep_deg.to_radians().sin_cos();
        let motions = root_motions(case, coupling, sin, cos)?;
        // Reference inertia and stiffness: the largest terms of each kind.
        let mut j_ref = 0.0f64;
        let mut k_ref = 0.0f64;
        let l2 = scaled(l * l, "the semispan squared")?;
        for s in &model.stations {
            j_ref = j_ref
                .max(scaled(s.m * l2, "a station's m L²")?)
                .max(scaled(s.me.abs() * l, "a station's me L")?)
                .max(s.im);
            k_ref = k_ref.max(s.ei).max(s.gj);
        }
        for p in &model.point_masses {
            j_ref = j_ref
                .max(scaled(p.mass * l, "a point mass times the semispan")?)
                .max(p.me.abs())
                .max(p.im / l);
        }
        let f = &model.fuselage;
        j_ref = j_ref
            .max(scaled(f.mass * l, "the fuselage mass times the semispan")?)
            .max(scaled((f.mass * f.e).abs(), "the fuselage static moment")?)
            .max(f.pitch_inertia / l)
            .max(f.roll_inertia / l);
        if !(j_ref.is_normal() && k_ref.is_normal()) {
            return Err(FemError::OutOfRange {
                what: "the model's inertia scale",
            });
        }
        let stations = model
            .stations
            .iter()
            .map(|s| {
                let what = "a station property";
                Ok((
                    s.x,
                    Coef {
                        m: nonzero_kept(s.m, s.m * l2 / j_ref, what)?,
                        me: nonzero_kept(s.me, s.me * l / j_ref, what)?,
                        im: nonzero_kept(s.im, s.im / j_ref, what)?,
                        ei: nonzero_kept(s.ei, s.ei / k_ref, what)?,
                        gj: nonzero_kept(s.gj, s.gj / k_ref, what)?,
                    },
                ))
            })
            .collect::<Result<Vec<_>, FemError>>()?;
        let lumps = model
            .point_masses
            .iter()
            .map(|p| {
                let what = "a point mass";
                Ok(Lump {
                    x: p.x,
                    my: nonzero_kept(p.mass, p.mass * l / j_ref, what)?,
                    myp: nonzero_kept(p.me, p.me / j_ref, what)?,
                    mp: nonzero_kept(p.im, p.im / l / j_ref, what)?,
                })
            })
            .collect::<Result<Vec<_>, FemError>>()?;
        let what = "the fuselage";
        let fuselage = [
            nonzero_kept(f.mass, f.mass * l / j_ref, what)?,
            nonzero_kept(f.mass * f.e, f.mass * f.e / j_ref, what)?,
            nonzero_kept(f.pitch_inertia, f.pitch_inertia / l / j_ref, what)?,
            nonzero_kept(f.roll_inertia, f.roll_inertia / l / j_ref, what)?,
        ];
        // The suspension spring acts in the symmetric case only, on g = ŷ0 + (eα/(L cosΛ)) φ0
        // (times L), with scaled stiffness α L³ / k_ref.
        let sp = &model.suspension;
        let mut root = Root {
            cols: motions.iter().map(|m| m.0).collect(),
            names: motions.iter().map(|m| m.1).collect(),
            rigid: motions.len(),
            spring: 0.0,
            spring_used: false,
        };
        if case == Case::Symmetric && sp.stiffness > 0.0 && !root.cols.is_empty() {
            let ge = nonzero_kept(sp.e, sp.e / l / cos, "the suspension offset")?;
            let kappa = nonzero_kept(
                sp.stiffness,
                sp.stiffness * l / k_ref * l2,
                "the suspension stiffness",
            )?;
            let g = [1.0, 0.0, ge];
            let w: Vec<f64> = root
                .cols
                .iter()
                .map(|c| g[0] * c[0] + g[2] * c[2])
                .collect();
            if w.iter().any(|&v| v != 0.0) {
                root.spring_used = true;
                if w.len() == 1 {
                    root.rigid = 0;
                    root.spring = kappa * w[0] * w[0];
                    root.names = vec!["spring-held motion"];
                } else {
                    // Split the plane of free motions into the one the spring does not see
                    // (g·c = 0 exactly: w1 (−w0) + w0 w1 = 0 in any rounding) and the one it holds.
                    let norm = w[0].hypot(w[1]);
                    let (a, b) = (w[0] / norm, w[1] / norm);
                    let (c0, c1) = (root.cols[0], root.cols[1]);
                    let free = [
                        -b * c0[0] + a * c1[0],
                        -b * c0[1] + a * c1[1],
                        -b * c0[2] + a * c1[2],
                    ];
                    let held = [
                        a * c0[0] + b * c1[0],
                        a * c0[1] + b * c1[1],
                        a * c0[2] + b * c1[2],
                    ];
                    root.cols = vec![free, held];
                    root.names = vec![
                        "heave-pitch motion free of the spring",
                        "spring-held motion",
                    ];
                    root.rigid = 1;
                    root.spring =
                        nonzero_kept(1.0, kappa * norm * norm, "the suspension stiffness")?;
                }
            }
        }
        let omega_factor = (k_ref / j_ref).sqrt() / l;
        if !omega_factor.is_normal() {
            return Err(FemError::OutOfRange {
                what: "the frequency scale √(stiffness/inertia)/L",
            });
        }
        Ok(Scaled {
            stations,
            lumps,
            fuselage,
            sin,
            cos,
            bending: coupling.has_bending(),
            torsion: coupling.has_torsion(),
            root,
            omega_factor,
            mass_unit: l * j_ref,
            semispan: l,
        })
    }

    /// Scaled properties at ξ within station interval `st`.
    fn coef(&self, st: usize, xi: f64) -> Coef {
        let (x0, c0) = self.stations[st];
        let (x1, c1) = self.stations[st + 1];
        let t = ((xi - x0) / (x1 - x0)).clamp(0.0, 1.0);
        c0.lerp(&c1, t)
    }
}

/// Breakpoints and the base intervals between them.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Breakpoints, 0 first and 1 last.
    pub breaks: Vec<f64>,
    /// Station interval of each base interval.
    pub station: Vec<usize>,
    /// Point masses (indices into `Scaled::lumps`) at each breakpoint.
    pub lumps_at: Vec<Vec<usize>>,
    /// Elements of each base interval at level 0, and whether it is a short element.
    pub base: Vec<(usize, bool)>,
}

impl Plan {
    /// `elements`: the target number of elements over the span at level 0.
    pub fn new(s: &Scaled, elements: usize) -> Plan {
        let mut cand: Vec<(f64, bool)> = s.stations.iter().map(|st| (st.0, true)).collect();
        cand.extend(s.lumps.iter().map(|p| (p.x, false)));
        cand.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        // Cluster; a station position wins over a point-mass position.
        let mut breaks: Vec<f64> = Vec::new();
        for (x, _) in cand {
            match breaks.last() {
                Some(&b) if x - b <= MERGE => {}
                _ => breaks.push(x),
            }
        }
        // The tip is exactly 1 (a merged cluster keeps its first member, which may be below).
        if let Some(last) = breaks.last_mut() {
            *last = 1.0;
        }
        if breaks.len() < 2 {
            breaks = vec![0.0, 1.0];
        }
        let nearest = |x: f64| -> usize {
            let i = breaks.partition_point(|&b| b < x);
            match i {
                0 => 0,
                i if i >= breaks.len() => breaks.len() - 1,
                i if (breaks[i] - x) < (x - breaks[i - 1]) => i,
                i => i - 1,
            }
        };
        let mut lumps_at = vec![Vec::new(); breaks.len()];
        for (i, p) in s.lumps.iter().enumerate() {
            lumps_at[nearest(p.x)].push(i);
        }
        let xs: Vec<f64> = s.stations.iter().map(|st| st.0).collect();
        let h = 1.0 / elements.max(1) as f64;
        let mut station = Vec::new();
        let mut base = Vec::new();
        for w in breaks.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            // The station interval of positive length that contains the midpoint.
            let st = (0..xs.len() - 1)
                .filter(|&i| xs[i + 1] > xs[i] && xs[i] <= mid && mid <= xs[i + 1])
                .last()
                .or_else(|| (0..xs.len() - 1).rfind(|&i| xs[i + 1] > xs[i] && xs[i] <= mid))
                .unwrap_or(0);
            station.push(st);
            let len = w[1] - w[0];
            if len < SHORT * h {
                base.push((1, true));
            } else {
                base.push((((len / h) - 1e-9).ceil().max(1.0) as usize, false));
            }
        }
        Plan {
            breaks,
            station,
            lumps_at,
            base,
        }
    }
}

/// Polynomial degrees of the elements, named by the order of their eigenvalue error in the
/// element length h.
///
/// Bending is always the cubic Hermite element (deflection and slope at the nodes), enriched
/// for the higher orders by interior bubbles (zero with their slope at both nodes) whose
/// curvatures are Legendre polynomials; twist is the linear element enriched by bubbles whose
/// derivatives are Legendre polynomials (with one bubble it is the quadratic Lagrange
/// element). A polynomial of degree p approximates a fourth-order (bending) problem's
/// eigenvalues to O(h^(2(p−1))) and a second-order (twist) one's to O(h^(2p)), so the pairs
/// are matched: cubic/quadratic h⁴, quartic/cubic h⁶, quintic/quartic h⁸.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Order {
    /// Cubic Hermite bending, quadratic twist.
    H4,
    /// Quartic bending, cubic twist.
    H6,
    /// Quintic bending, quartic twist.
    #[default]
    H8,
}

impl Order {
    /// The exponent of h in the eigenvalue error.
    pub fn exponent(self) -> i32 {
        match self {
            Order::H4 => 4,
            Order::H6 => 6,
            Order::H8 => 8,
        }
    }

    fn bending_bubbles(self) -> usize {
        match self {
            Order::H4 => 0,
            Order::H6 => 1,
            Order::H8 => 2,
        }
    }

    fn twist_bubbles(self) -> usize {
        match self {
            Order::H4 => 1,
            Order::H6 => 2,
            Order::H8 => 3,
        }
    }
}

/// One element: nodes `a` and `a + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elem {
    pub station: usize,
    pub short: bool,
}

/// A linear combination of unknowns: `(index, coefficient)`; indices `≥ n_band` are root
/// coordinates.
pub type Combo = Vec<(usize, f64)>;

/// Most local unknowns of one element: 4 Hermite + 2 bubbles, 2 nodal twists + 3 bubbles.
const LOCAL: usize = 11;
type Local = [[f64; LOCAL]; LOCAL];

/// The assembled system of one mesh.
#[derive(Debug, Clone)]
pub struct System {
    pub nodes: Vec<f64>,
    pub elems: Vec<Elem>,
    /// Absolute nodal values `(ŷ, ŷ', φ)` of each node in terms of the unknowns.
    pub node_combo: Vec<[Combo; 3]>,
    /// Unknowns of each element's bubbles: bending ones, then twist ones (absent fields empty).
    pub bubbles: Vec<(Vec<usize>, Vec<usize>)>,
    pub k: Bordered,
    pub m: Bordered,
    /// The unknowns are `D x`, with `x` the scaled unknowns of `k` and `m`.
    pub d: Vec<f64>,
    pub rigid: usize,
    /// What strains each element, over its local order (see `element`).
    k_combo: Vec<Vec<Combo>>,
    /// `(EI, GJ)` scaled, at the Gauss points of each element.
    rigidity: Vec<Vec<(f64, f64)>>,
    rule: Vec<(f64, f64)>,
    nbb: usize,
    has_bending: bool,
    /// The spring-held root coordinate and its stiffness.
    spring: Option<(usize, f64)>,
}

/// Gauss–Legendre nodes and weights on [0, 1] with `n` points (exact to degree 2n − 1), the
/// nodes found by Newton's method on the Legendre polynomial from Chebyshev-like guesses.
pub fn gauss(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let k = k as f64;
                let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pm = if n == 0 { 0.0 } else { p0 };
            dp = n as f64 * (x * pn - pm) / (x * x - 1.0);
            let step = pn / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (1.0 - x), 0.5 * w));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Shape functions of one element at `t ∈ [0, 1]` (length h in ξ): bending values and
/// second ξ-derivatives over `[ŷa, ŷ'a, ŷb, ŷ'b, bubbles…]`, twist values and first
/// ξ-derivatives over `[φa, φb, bubbles…]`.
struct Shapes {
    n: [f64; 6],
    n2: [f64; 6],
    p: [f64; 5],
    p1: [f64; 5],
}

fn shapes(t: f64, h: f64) -> Shapes {
    let (t2, t3) = (t * t, t * t * t);
    let u = 2.0 * t - 1.0;
    let leg = [
        1.0,
        u,
        0.5 * (3.0 * u * u - 1.0),
        0.5 * (5.0 * u * u * u - 3.0 * u),
    ];
    let w = t2 * (1.0 - t) * (1.0 - t);
    Shapes {
        n: [
            1.0 - 3.0 * t2 + 2.0 * t3,
            h * (t - 2.0 * t2 + t3),
            3.0 * t2 - 2.0 * t3,
            h * (t3 - t2),
            // Curvature P2 and P3 (in ξ), so the values carry h².
            h * h * 0.5 * w,
            h * h * w * (t - 0.5),
        ],
        n2: [
            (12.0 * t - 6.0) / (h * h),
            (6.0 * t - 4.0) / h,
            (6.0 - 12.0 * t) / (h * h),
            (6.0 * t - 2.0) / h,
            leg[2],
            leg[3],
        ],
        p: [
            1.0 - t,
            t,
            0.25 * (u * u - 1.0),
            0.25 * u * (u * u - 1.0),
            (5.0 * u * u - 1.0) * (u * u - 1.0) / 16.0,
        ],
        p1: [-1.0 / h, 1.0 / h, leg[1] / h, leg[2] / h, leg[3] / h],
    }
}

/// Element matrices over the local order `[ŷa, ŷ'a, ŷb, ŷ'b, bending bubbles, φa, φb, twist
/// bubbles]` (bubbles only as many as `order` has): stiffness and mass.
fn element(
    s: &Scaled,
    order: Order,
    st: usize,
    xa: f64,
    h: f64,
    rule: &[(f64, f64)],
) -> (Local, Local) {
    let nbend = 4 + order.bending_bubbles();
    let ntw = 2 + order.twist_bubbles();
    let mut ke = [[0.0; LOCAL]; LOCAL];
    let mut me = [[0.0; LOCAL]; LOCAL];
    for &(t, w) in rule {
        let c = s.coef(st, xa + t * h);
        let wh = w * h;
        let sh = shapes(t, h);
        for i in 0..nbend {
            for j in 0..nbend {
                ke[i][j] += wh * c.ei * sh.n2[i] * sh.n2[j];
                me[i][j] += wh * c.m * sh.n[i] * sh.n[j];
            }
            for j in 0..ntw {
                let v = wh * c.me * sh.n[i] * sh.p[j];
                me[i][nbend + j] += v;
                me[nbend + j][i] += v;
            }
        }
        for i in 0..ntw {
            for j in 0..ntw {
                ke[nbend + i][nbend + j] += wh * c.gj * sh.p1[i] * sh.p1[j];
                me[nbend + i][nbend + j] += wh * c.im * sh.p[i] * sh.p[j];
            }
        }
    }
    (ke, me)
}

/// The combination `Σ f c` of combos.
fn combine(terms: &[(f64, &Combo)]) -> Combo {
    let mut out: Combo = Vec::new();
    for (f, c) in terms {
        if *f == 0.0 {
            continue;
        }
        for &(i, v) in c.iter() {
            match out.iter_mut().find(|e| e.0 == i) {
                Some(e) => e.1 += f * v,
                None => out.push((i, f * v)),
            }
        }
    }
    out.retain(|e| e.1 != 0.0);
    out
}

fn scatter(a: &mut Bordered, combos: &[&Combo], mat: &Local) {
    let dim = combos.len();
    for i in 0..dim {
        for j in 0..dim {
            let v = mat[i][j];
            if v == 0.0 {
                continue;
            }
            for &(p, cp) in combos[i] {
                for &(q, cq) in combos[j] {
                    a.add_ordered(p, q, cp * cq * v);
                }
            }
        }
    }
}

impl System {
    pub fn new(s: &Scaled, plan: &Plan, level: u32, order: Order) -> Result<System, FemError> {
        // Nodes and elements.
        let mut nodes = vec![0.0];
        let mut elems = Vec::new();
        let mut node_of_break = vec![0usize];
        for (i, w) in plan.breaks.windows(2).enumerate() {
            let (n, short) = plan.base[i];
            let n = if short { 1 } else { n << level };
            for e in 1..=n {
                let x = if e == n {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * e as f64 / n as f64
                };
                nodes.push(x);
                elems.push(Elem {
                    station: plan.station[i],
                    short,
                });
            }
            node_of_break.push(nodes.len() - 1);
        }
        let (bend, tors) = (s.bending, s.torsion);
        let nbb = if bend { order.bending_bubbles() } else { 0 };
        let ntb = if tors { order.twist_bubbles() } else { 0 };
        let per_elem = 2 * bend as usize + tors as usize + nbb + ntb;
        let nb = elems.len() * per_elem;
        let kb = s.root.cols.len();
        // The rigid motion of the root coordinates at ξ: component 0 ŷ, 1 ŷ', 2 φ.
        let rigid_at = |comp: usize, xi: f64| -> Combo {
            let on = if comp == 2 { tors } else { bend };
            if !on {
                return Vec::new();
            }
            (0..kb)
                .filter_map(|c| {
                    let col = s.root.cols[c];
                    let v = match comp {
                        0 => col[0] + col[1] * xi,
                        1 => col[1],
                        _ => col[2],
                    };
                    (v != 0.0).then_some((nb + c, v))
                })
                .collect()
        };
        let mut node_combo: Vec<[Combo; 3]> =
            vec![[rigid_at(0, 0.0), rigid_at(1, 0.0), rigid_at(2, 0.0)]];
        let mut bubbles = Vec::with_capacity(elems.len());
        // Stiffness combos per element over the local order of `element`.
        let mut k_combo: Vec<Vec<Combo>> = Vec::with_capacity(elems.len());
        let mut next = 0usize;
        for (e, el) in elems.iter().enumerate() {
            let h = nodes[e + 1] - nodes[e];
            let mut take = |count: usize| -> Vec<usize> {
                next += count;
                (next - count..next).collect()
            };
            let bb = take(nbb);
            let tb = take(ntb);
            let oy = take(bend as usize).first().copied();
            let ot = take(bend as usize).first().copied();
            let op = take(tors as usize).first().copied();
            let unit =
                |o: Option<usize>| -> Combo { o.map(|i| vec![(i, 1.0)]).unwrap_or_default() };
            let a = node_combo[e].clone();
            let nc = if el.short {
                // Measured from the rigid extrapolation of node a.
                [
                    combine(&[(1.0, &a[0]), (h, &a[1]), (1.0, &unit(oy))]),
                    combine(&[(1.0, &a[1]), (1.0, &unit(ot))]),
                    combine(&[(1.0, &a[2]), (1.0, &unit(op))]),
                ]
            } else {
                // Measured from the rigid motion of the root.
                let xb = nodes[e + 1];
                [
                    combine(&[(1.0, &unit(oy)), (1.0, &rigid_at(0, xb))]),
                    combine(&[(1.0, &unit(ot)), (1.0, &rigid_at(1, xb))]),
                    combine(&[(1.0, &unit(op)), (1.0, &rigid_at(2, xb))]),
                ]
            };
            // What strains the element: everything but rigid motions, which are dropped
            // structurally (the root coordinates; for a short element, node a as a whole).
            let band = |c: &Combo| -> Combo { c.iter().copied().filter(|x| x.0 < nb).collect() };
            let (ka, kbn): ([Combo; 3], [Combo; 3]) = if el.short {
                (Default::default(), [unit(oy), unit(ot), unit(op)])
            } else {
                (
                    [band(&a[0]), band(&a[1]), band(&a[2])],
                    [band(&nc[0]), band(&nc[1]), band(&nc[2])],
                )
            };
            let mut kc: Vec<Combo> = Vec::with_capacity(LOCAL);
            if bend {
                kc.extend([ka[0].clone(), ka[1].clone(), kbn[0].clone(), kbn[1].clone()]);
                kc.extend(bb.iter().map(|&i| vec![(i, 1.0)]));
            }
            if tors {
                kc.extend([ka[2].clone(), kbn[2].clone()]);
                kc.extend(tb.iter().map(|&i| vec![(i, 1.0)]));
            }
            k_combo.push(kc);
            node_combo.push(nc);
            bubbles.push((bb, tb));
        }
        if next != nb {
            return Err(FemError::Numerical {
                what: "the unknowns were miscounted",
            });
        }
        // Half-bandwidth: the widest spread of band unknowns any element touches.
        let mut bw = 0usize;
        for e in 0..elems.len() {
            let all = node_combo[e]
                .iter()
                .chain(node_combo[e + 1].iter())
                .flat_map(|c| c.iter().map(|x| x.0))
                .chain(bubbles[e].0.iter().copied())
                .chain(bubbles[e].1.iter().copied())
                .filter(|&i| i < nb);
            let (lo, hi) = all.fold((usize::MAX, 0), |(lo, hi), i| (lo.min(i), hi.max(i)));
            if lo <= hi {
                bw = bw.max(hi - lo);
            }
        }
        let mut k = Bordered::zeros(nb, bw, kb);
        let mut m = Bordered::zeros(nb, bw, kb);
        let rule = gauss(6);
        let mut rigidity = Vec::with_capacity(elems.len());
        for (e, el) in elems.iter().enumerate() {
            let h = nodes[e + 1] - nodes[e];
            rigidity.push(
                rule.iter()
                    .map(|&(t, _)| {
                        let c = s.coef(el.station, nodes[e] + t * h);
                        (c.ei, c.gj)
                    })
                    .collect(),
            );
            let (ke, me) = element(
                s,
                order,
                el.station,
                nodes[e],
                nodes[e + 1] - nodes[e],
                &rule,
            );
            // Mass: absolute values over the same local order as the stiffness.
            let (a, b) = (&node_combo[e], &node_combo[e + 1]);
            let bub: Vec<Combo> = bubbles[e]
                .0
                .iter()
                .chain(bubbles[e].1.iter())
                .map(|&i| vec![(i, 1.0)])
                .collect();
            let mut mc: Vec<&Combo> = Vec::with_capacity(LOCAL);
            if bend {
                mc.extend([&a[0], &a[1], &b[0], &b[1]]);
                mc.extend(bub[..nbb].iter());
            }
            if tors {
                mc.extend([&a[2], &b[2]]);
                mc.extend(bub[nbb..].iter());
            }
            let (ke, me) = compact(&ke, &me, bend, tors, order);
            scatter(&mut m, &mc, &me);
            let kr: Vec<&Combo> = k_combo[e].iter().collect();
            scatter(&mut k, &kr, &ke);
        }
        // Point masses at their nodes: form [[my, myp], [myp, mp]] over (ŷ, φ).
        for (bi, lumps) in plan.lumps_at.iter().enumerate() {
            let c = &node_combo[node_of_break[bi]];
            for &li in lumps {
                let p = s.lumps[li];
                let mut mat = [[0.0; LOCAL]; LOCAL];
                mat[0][0] = p.my;
                mat[0][1] = p.myp;
                mat[1][0] = p.myp;
                mat[1][1] = p.mp;
                scatter(&mut m, &[&c[0], &c[2]], &mat);
            }
        }
        // Fuselage at the root: heave h = ŷ0, pitch θ = φ0 cosΛ − s0 sinΛ, roll Φ = φ0 sinΛ + s0 cosΛ.
        let r = &node_combo[0];
        let theta = combine(&[(s.cos, &r[2]), (-s.sin, &r[1])]);
        let roll = combine(&[(s.sin, &r[2]), (s.cos, &r[1])]);
        let f = s.fuselage;
        let mut mat = [[0.0; LOCAL]; LOCAL];
        mat[0][0] = f[0];
        mat[0][1] = f[1];
        mat[1][0] = f[1];
        mat[1][1] = f[2];
        mat[2][2] = f[3];
        scatter(&mut m, &[&r[0], &theta, &roll], &mat);
        // The suspension spring on the root coordinate it holds.
        let spring = (s.root.rigid < kb).then_some((nb + kb - 1, s.root.spring));
        if let Some((i, v)) = spring {
            k.add_sym(i, i, v);
        }
        let rigid = s.root.rigid;
        check_rigid_mass(&m, rigid, &s.root.names)?;
        // Symmetric diagonal scaling: unit stiffness diagonal on the nodal unknowns, unit mass
        // on the root coordinates.
        let mut d = vec![1.0; nb + kb];
        for (i, di) in d.iter_mut().enumerate() {
            let (kd, md) = (k.diag(i), m.diag(i));
            let v = if i < nb || md <= 0.0 { kd } else { md };
            if !v.is_finite() || (i < nb && v <= 0.0) {
                return Err(FemError::Numerical {
                    what: "a nodal unknown has no stiffness",
                });
            }
            if v > 0.0 {
                *di = 1.0 / v.sqrt();
            }
        }
        k.scale(&d);
        m.scale(&d);
        if k.band
            .iter()
            .chain(m.band.iter())
            .chain(m.border.iter())
            .any(|v| !v.is_finite())
        {
            return Err(FemError::OutOfRange {
                what: "an element matrix",
            });
        }
        Ok(System {
            nodes,
            elems,
            node_combo,
            bubbles,
            k,
            m,
            d,
            rigid,
            k_combo,
            rigidity,
            rule,
            nbb,
            has_bending: bend,
            spring,
        })
    }

    /// The strain energy form `xᵀ K y` of two vectors of scaled unknowns, evaluated from the
    /// curvatures and twist rates at the Gauss points rather than through the matrix: a
    /// smooth field's curvature is a difference of nodal values over h², so it loses digits
    /// like 1/h², while the matrix form loses them like 1/h⁴.
    pub fn strain(&self, x: &[f64], y: &[f64]) -> f64 {
        let nbend = if self.has_bending { 4 + self.nbb } else { 0 };
        let val = |v: &[f64], c: &Combo| c.iter().map(|&(i, f)| f * self.d[i] * v[i]).sum::<f64>();
        let mut total = 0.0;
        let (mut lx, mut ly) = (Vec::with_capacity(LOCAL), Vec::with_capacity(LOCAL));
        for (e, kc) in self.k_combo.iter().enumerate() {
            let h = self.nodes[e + 1] - self.nodes[e];
            lx.clear();
            ly.clear();
            lx.extend(kc.iter().map(|c| val(x, c)));
            ly.extend(kc.iter().map(|c| val(y, c)));
            let mut sum = 0.0;
            for (q, &(t, w)) in self.rule.iter().enumerate() {
                let sh = shapes(t, h);
                let (ei, gj) = self.rigidity[e][q];
                let (mut kx, mut ky) = (0.0, 0.0);
                for i in 0..nbend {
                    kx += sh.n2[i] * lx[i];
                    ky += sh.n2[i] * ly[i];
                }
                let (mut px, mut py) = (0.0, 0.0);
                for j in 0..kc.len() - nbend {
                    px += sh.p1[j] * lx[nbend + j];
                    py += sh.p1[j] * ly[nbend + j];
                }
                sum += w * (ei * kx * ky + gj * px * py);
            }
            total += h * sum;
        }
        if let Some((i, v)) = self.spring {
            total += v * self.d[i] * x[i] * self.d[i] * y[i];
        }
        total
    }

    /// Nodal values `(ŷ, ŷ', φ)` and bubble amplitudes of a vector of scaled unknowns.
    pub fn nodal(&self, x: &[f64]) -> Field {
        let val = |c: &Combo| c.iter().map(|&(i, v)| v * self.d[i] * x[i]).sum::<f64>();
        Field {
            nodes: self.nodes.clone(),
            values: self
                .node_combo
                .iter()
                .map(|c| [val(&c[0]), val(&c[1]), val(&c[2])])
                .collect(),
            bubbles: self
                .bubbles
                .iter()
                .map(|(b, t)| {
                    let g = |i: &usize| self.d[*i] * x[*i];
                    (b.iter().map(g).collect(), t.iter().map(g).collect())
                })
                .collect(),
        }
    }
}

/// Drop the rows and columns of the fields that are absent from the local element matrices,
/// so they match the local order of the combos.
fn compact(ke: &Local, me: &Local, bend: bool, tors: bool, order: Order) -> (Local, Local) {
    let nbend = 4 + order.bending_bubbles();
    let ntw = 2 + order.twist_bubbles();
    let keep: Vec<usize> = (0..nbend)
        .filter(|_| bend)
        .chain((nbend..nbend + ntw).filter(|_| tors))
        .collect();
    let mut k = [[0.0; LOCAL]; LOCAL];
    let mut m = [[0.0; LOCAL]; LOCAL];
    for (a, &i) in keep.iter().enumerate() {
        for (b, &j) in keep.iter().enumerate() {
            k[a][b] = ke[i][j];
            m[a][b] = me[i][j];
        }
    }
    (k, m)
}

/// A discrete displacement field: nodal `(ŷ, ŷ', φ)` and the bubbles of each element.
#[derive(Debug, Clone)]
pub struct Field {
    nodes: Vec<f64>,
    values: Vec<[f64; 3]>,
    bubbles: Vec<(Vec<f64>, Vec<f64>)>,
}

impl Field {
    /// `(ŷ, φ)` at ξ.
    pub fn at(&self, xi: f64) -> (f64, f64) {
        let nodes = &self.nodes;
        let ne = nodes.len() - 1;
        let e = nodes.partition_point(|&x| x <= xi).clamp(1, ne) - 1;
        let (xa, xb) = (nodes[e], nodes[e + 1]);
        let h = xb - xa;
        let t = ((xi - xa) / h).clamp(0.0, 1.0);
        let sh = shapes(t, h);
        let (a, b) = (self.values[e], self.values[e + 1]);
        let (bb, tb) = &self.bubbles[e];
        let mut y = sh.n[0] * a[0] + sh.n[1] * a[1] + sh.n[2] * b[0] + sh.n[3] * b[1];
        for (j, v) in bb.iter().enumerate() {
            y += sh.n[4 + j] * v;
        }
        let mut p = sh.p[0] * a[2] + sh.p[1] * b[2];
        for (j, v) in tb.iter().enumerate() {
            p += sh.p[2 + j] * v;
        }
        (y, p)
    }
}

/// The mass of the free rigid motions must be positive definite.
fn check_rigid_mass(m: &Bordered, rigid: usize, names: &[&'static str]) -> Result<(), FemError> {
    let c = &m.corner;
    for (r, name) in names.iter().enumerate().take(rigid) {
        if c[r][r].is_nan() || c[r][r] <= 0.0 {
            return Err(FemError::MasslessRigidMotion { motion: name });
        }
    }
    if rigid == MAX_BORDER {
        let det = c[0][0] * c[1][1] - c[0][1] * c[1][0];
        if det.is_nan() || det <= 1e-12 * c[0][0] * c[1][1] {
            return Err(FemError::MasslessRigidMotion {
                motion: "a combination of heave and pitch",
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_rules_integrate_polynomials_exactly() {
        for n in 1..=8 {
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

    #[test]
    fn bubbles_vanish_at_the_nodes_and_have_legendre_derivatives() {
        let h = 0.3;
        for t in [0.0, 1.0] {
            let s = shapes(t, h);
            for j in 4..6 {
                assert!(s.n[j].abs() < 1e-15);
            }
            for j in 2..5 {
                assert!(s.p[j].abs() < 1e-15);
            }
        }
        // Derivatives by central differences.
        let (t, d) = (0.37, 1e-4);
        let (a, b, c) = (shapes(t - d, h), shapes(t, h), shapes(t + d, h));
        for j in 0..6 {
            let fd = (a.n[j] - 2.0 * b.n[j] + c.n[j]) / (d * h).powi(2);
            assert!(
                (fd - b.n2[j]).abs() < 1e-5 * (1.0 + b.n2[j].abs()),
                "bending {j}"
            );
        }
        for j in 0..5 {
            let fd = (c.p[j] - a.p[j]) / (2.0 * d * h);
            assert!(
                (fd - b.p1[j]).abs() < 1e-6 * (1.0 + b.p1[j].abs()),
                "twist {j}"
            );
        }
    }
}
