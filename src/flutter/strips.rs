//! Strip aerodynamics on the structural modes: the generalized aerodynamic matrix `A(k)` of
//! the modal flutter equation (`docs/method.md` §"Aerodynamic model", §"Section forces",
//! `docs/method.md` §"Sweep" and `docs/method.md` §"Generalized aerodynamic matrix")
//!
//! ```text
//! (−ω² (M + A(k)) + K) q = 0,      k = ω b_ref / V,
//! ```
//!
//! over the retained modes (mass-normalized, so `M = I` and `K = diag(ω_i²)`), with `b_ref`
//! the semichord at ξ = 0.75.
//!
//! # Section forces
//!
//! Each strip is a section normal to the elastic axis with semichord `b` (half the chord
//! given at the stations) and Theodorsen's `a = 2·ea − 1` (the EA lies `a·b` aft of
//! mid-chord). Its plunge, positive down, is `h = −y` and its pitch, nose-up, is `α = φ`. In
//! unswept flow the lift (up) and moment about the EA (nose-up) per unit span are Theodorsen's:
//!
//! ```text
//! L = πρb² (ḧ + Vα̇ − baα̈) + a₀ρVb C(k) Q,          Q = ḣ + Vα + b(½ − a)α̇,
//! M = πρb² (baḧ − Vb(½ − a)α̇ − b²(⅛ + a²)α̈) + a₀ρVb²(a + ½) C(k) Q,
//! ```
//!
//! where `Q` is the upwash at the three-quarter chord, `C(k)` Theodorsen's function
//! ([`super::theodorsen()`]) and `a₀` the lift-curve slope (2π in thin-aerofoil theory: `a₀/2π`
//! scales exactly the circulatory terms). The generalized matrix follows from virtual work,
//! `A_ij = ∫ (y_i ℓ_j + φ_i m_j) dx` with `ℓ_j`, `m_j` the lift and moment per `ω²` of unit
//! motion in mode `j`, integrated along the elastic axis over one semispan (the model is half
//! the airplane). The fuselage carries no aerodynamic force: it enters only through its
//! inertia in the modes.
//!
//! # Sweep (after Barmby, Cunningham and Garrick, NACA Report 1014)
//!
//! Report 1014 treats a swept wing by strip theory on the sections normal to the elastic
//! axis: the flow meets them with the normal component `V cosΛ`, and the spanwise component
//! `V sinΛ` enters the section forces through spanwise derivatives of the motion. Here the
//! spanwise flow is carried by following the section's plunge along it: every time derivative
//! of `h` becomes `∂/∂t + V sinΛ ∂/∂s` (`s` along the elastic axis, outboard; `Λ > 0` swept
//! back), to first order. Kept:
//!
//! - all of Theodorsen's terms with the normal velocity `V cosΛ` in place of `V`, the
//!   normal-section `b` and `a`, and C at the normal-section reduced frequency
//!   `ωb / (V cosΛ)`;
//! - the bending-slope terms `V sinΛ ∂h/∂s`: in the three-quarter-chord upwash,
//!   `Q = ḣ + V sinΛ ∂h/∂s + V cosΛ α + b(½ − a)α̇` (in the steady limit the effective angle of
//!   attack `α − tanΛ ∂y/∂s`: the bending-torsion coupling that unloads a swept-back wing and
//!   loads a swept-forward one), and, with the factor 2 of the repeated derivative, in the
//!   apparent-mass lift and moment (`ḧ → ḧ + 2V sinΛ ∂ḣ/∂s`).
//!
//! Dropped, with the reason:
//!
//! - the twist-gradient terms `V sinΛ ∂α/∂s` (in the upwash and the apparent-mass terms):
//!   they are smaller than the kept ones by the ratio of semichord to span, `b/L` — the order
//!   of the finite-span effects that strip theory neglects anyway — and keeping them alone would
//!   break the classical result that an unswept-section torsion problem scales with `cos²Λ`;
//! - terms of second order in the spanwise flow (`V² sin²Λ ∂²h/∂s²`): of relative order
//!   (b/L)²;
//! - spanwise derivatives of the section geometry (`∂b/∂s`, `∂a/∂s`): a tapered wing is
//!   treated as locally uniform strips, the usual strip assumption;
//! - the report's finite-span and root corrections (no tip loss, no induced flow, no modified
//!   root region): plain strip theory from the centre line to the tip.
//!
//! For `Λ = 0` every sweep term vanishes identically, so an unswept model and the same model
//! written with `sweep_deg: 0` give bit-identical matrices.
//!
//! # Structure of A(k)
//!
//! Written out, with `V/ω = b_ref/k`, the matrix is a polynomial in `1/k` on each strip:
//!
//! ```text
//! A(k) = ρ [ N₀ + i N₁/k + Σ_g C(k·r_g) (i R₁,g/k + R₂,g/k²) ]
//! ```
//!
//! with real matrices integrated once. `N` are the apparent-mass (noncirculatory) terms, `R`
//! the circulatory ones, grouped by strips of equal semichord (`r_g = b_g / (b_ref cosΛ)`).
//! When a tapered wing has many distinct semichords, C is interpolated across the semichord
//! range on Chebyshev points (C(k·b) is analytic in `b > 0`), which keeps the cost of one
//! evaluation independent of the strip count at ~1e-12 relative accuracy.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use super::FlutterError;
use crate::assembly::{Layout, root_functionals};
use crate::basis::Jet;
use crate::model::{Case, Model, Side, StationTable};
use crate::quadrature::Rule;
use crate::solver::Solution;

use super::theodorsen::theodorsen;

/// The station ξ whose semichord is the reference `b` of the reduced frequency `k = ωb/V`.
pub const REFERENCE_STATION: f64 = 0.75;
/// Up to this many distinct semichords, the circulatory terms are summed exactly by groups.
const MAX_EXACT_GROUPS: usize = 12;
/// Chebyshev points across the semichord range otherwise.
const CHEBYSHEV_POINTS: usize = 24;

/// Deflection, twist and their ξ-derivatives of the retained modes at a set of stations.
#[derive(Debug, Clone)]
pub struct ModeSamples {
    /// The stations ξ.
    pub xi: Vec<f64>,
    /// `y(ξ)`: points × modes.
    pub y: DMatrix<f64>,
    /// `dy/dξ`.
    pub dy: DMatrix<f64>,
    /// `φ(ξ)`, radians.
    pub phi: DMatrix<f64>,
    /// `dφ/dξ`.
    pub dphi: DMatrix<f64>,
}

/// Evaluate modes `modes` (indices into `solution.modes`) at stations `xi`: the expansion
/// `y = a0 + ā0 ξ + Σ a_n y_n`, `φ = b0 + Σ b_m φ_m` and its ξ-derivatives (divide by the
/// semispan L for x-derivatives).
pub fn sample_modes(solution: &Solution, modes: &[usize], xi: &[f64]) -> ModeSamples {
    let vectors: Vec<&DVector<f64>> = modes.iter().map(|&m| &solution.modes()[m].q).collect();
    sample_vectors(solution, &vectors, xi)
}

/// [`sample_modes`] for any vectors of the solution's generalized coordinates.
pub fn sample_vectors(solution: &Solution, vectors: &[&DVector<f64>], xi: &[f64]) -> ModeSamples {
    let layout = solution.layout();
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let (np, nm) = (xi.len(), vectors.len());
    let mut s = ModeSamples {
        xi: xi.to_vec(),
        y: DMatrix::zeros(np, nm),
        dy: DMatrix::zeros(np, nm),
        phi: DMatrix::zeros(np, nm),
        dphi: DMatrix::zeros(np, nm),
    };
    let mut yr = vec![Jet::default(); nd];
    let mut pr = vec![Jet::default(); nt];
    for (p, &x) in xi.iter().enumerate() {
        solution.basis().deflection_row(x, &mut yr);
        solution.basis().twist_row(x, &mut pr);
        for (j, q) in vectors.iter().enumerate() {
            let (mut y, mut dy, mut f, mut df) = (0.0, 0.0, 0.0, 0.0);
            for (r, jet) in yr.iter().enumerate() {
                y += jet.v * q[r];
                dy += jet.d1 * q[r];
            }
            for (r, jet) in pr.iter().enumerate() {
                f += jet.v * q[nd + r];
                df += jet.d1 * q[nd + r];
            }
            s.y[(p, j)] = y;
            s.dy[(p, j)] = dy;
            s.phi[(p, j)] = f;
            s.dphi[(p, j)] = df;
        }
    }
    s
}

/// What a retained mode is, as its branch is named: an elastic mode by the motion that
/// dominates its strain energy, a rigid-body mode by the motion of the airplane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeKind {
    Bending,
    Torsion,
    /// Vertical translation of the free airplane (symmetric case).
    Heave,
    /// Pitch of the free airplane about its mass centre (symmetric case).
    Pitch,
    /// Roll of the free airplane (antisymmetric case).
    Roll,
    /// A rigid-body motion of another kind (the one a suspension spring leaves free).
    Rigid,
}

impl ModeKind {
    pub fn as_str(self) -> &'static str {
        match self {
            ModeKind::Bending => "bending",
            ModeKind::Torsion => "torsion",
            ModeKind::Heave => "heave",
            ModeKind::Pitch => "pitch",
            ModeKind::Roll => "roll",
            ModeKind::Rigid => "rigid",
        }
    }

    /// The short name of the tables: `B`, `T` for elastic modes, the word for rigid ones.
    pub fn short(self) -> &'static str {
        match self {
            ModeKind::Bending => "B",
            ModeKind::Torsion => "T",
            k => k.as_str(),
        }
    }

    pub fn is_rigid(self) -> bool {
        !matches!(self, ModeKind::Bending | ModeKind::Torsion)
    }
}

impl std::fmt::Display for ModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The retained modes of a solution: every rigid-body mode, then the lowest `elastic` elastic
/// ones. In the symmetric case the two rigid-body modes are taken as pure heave (no pitch at
/// the root) and its mass-orthogonal complement, pitch: the same subspace as the solver's pair
/// (so the same flutter problem), with branches that are named by what they are.
fn retained(
    model: &Model,
    solution: &Solution,
    elastic: usize,
) -> (Vec<usize>, Vec<DVector<f64>>, Vec<ModeKind>) {
    let all = solution.modes();
    let rigid: Vec<usize> = (0..all.len()).filter(|&i| all[i].rigid).collect();
    let mut modes = rigid.clone();
    modes.extend((0..all.len()).filter(|&i| !all[i].rigid).take(elastic));
    let mut vectors: Vec<DVector<f64>> = modes.iter().map(|&i| all[i].q.clone()).collect();
    let mut kinds: Vec<ModeKind> = modes
        .iter()
        .map(|&i| match (all[i].rigid, all[i].content()) {
            (true, _) => ModeKind::Rigid,
            (false, "bending") => ModeKind::Bending,
            _ => ModeKind::Torsion,
        })
        .collect();
    let [_, theta, _] = root_functionals(model, solution.layout());
    let at =
        |f: &Vec<(usize, f64)>, q: &DVector<f64>| f.iter().map(|&(i, v)| v * q[i]).sum::<f64>();
    match (
        solution.analysis().case,
        rigid.len(),
        solution.spring_used(),
    ) {
        (Case::Symmetric, 2, false) => {
            let (q1, q2) = (&all[rigid[0]].q, &all[rigid[1]].q);
            let (t1, t2) = (at(&theta, q1), at(&theta, q2));
            let n = t1.hypot(t2);
            if n > 0.0 {
                // Coefficients (t2, −t1) make θ = 0; (t1, t2) is orthogonal to them, and the
                // modes are mass-orthonormal, so both combinations are too.
                let heave = (q1 * t2 - q2 * t1) / n;
                let heave = if heave[Layout::A0] < 0.0 {
                    -heave
                } else {
                    heave
                };
                let pitch = (q1 * t1 + q2 * t2) / n;
                vectors[0] = heave;
                vectors[1] = pitch;
                kinds[0] = ModeKind::Heave;
                kinds[1] = ModeKind::Pitch;
            }
        }
        (Case::Antisymmetric, 1, _) => kinds[0] = ModeKind::Roll,
        _ => {}
    }
    (modes, vectors, kinds)
}

/// Circulatory terms of the strips that share one value of C.
#[derive(Debug, Clone)]
struct Group {
    /// C is evaluated at `k · ratio` (the normal-section reduced frequency over k).
    ratio: f64,
    /// Coefficient of `i C / k` (per unit density).
    r1: DMatrix<f64>,
    /// Coefficient of `C / k²`.
    r2: DMatrix<f64>,
}

/// One strip of the integration: its section, its weight, where it lies, and the retained
/// modes' deflection, slope and twist there.
#[derive(Debug, Clone)]
pub(crate) struct Strip {
    /// Semichord and Theodorsen's `a`.
    pub(crate) b: f64,
    pub(crate) a: f64,
    /// Quadrature weight times the semispan (length).
    pub(crate) w: f64,
    /// The station interval (rows `interval`, `interval + 1`) and the position in it, 0..1
    /// (the hat functions of its two stations are `1 − t` and `t`).
    pub(crate) interval: usize,
    pub(crate) t: f64,
    pub(crate) xi: f64,
    /// `y`, `dy/dx` and `φ` of each retained mode.
    pub(crate) y: DVector<f64>,
    pub(crate) yp: DVector<f64>,
    pub(crate) f: DVector<f64>,
}

/// Real and imaginary parts of `A(k)` (density included).
#[derive(Debug, Clone)]
pub struct AeroMatrix {
    pub re: DMatrix<f64>,
    pub im: DMatrix<f64>,
}

impl AeroMatrix {
    pub fn to_complex(&self) -> DMatrix<Complex<f64>> {
        DMatrix::from_fn(self.re.nrows(), self.re.ncols(), |i, j| {
            Complex::new(self.re[(i, j)], self.im[(i, j)])
        })
    }
}

/// The march goes no faster than where the lowest elastic mode's reduced frequency
/// `k = ω b_ref / V` falls to this: a `speed_max` beyond it is refused, at once, with the speed
/// it may go to (`docs/method.md` §"Adaptive march"). The flutter of real wings lies at k of
/// 0.01 to 2; for the Goland wing the limit is 4.4e9 m/s.
pub const MIN_REDUCED_FREQUENCY: f64 = 1e-8;

/// The modal aeroelastic system of one solved model: the retained modes, their generalized
/// stiffness, and the strip integrals that give `A(k)` for any reduced frequency.
#[derive(Debug, Clone)]
pub struct ModalAero {
    pub case: Case,
    /// Indices into `Solution::modes` of the retained modes, ascending (rigid first); the
    /// flutter branches start from them in this order.
    pub modes: Vec<usize>,
    /// The retained modes' shapes in the solution's generalized coordinates, mass-normalized
    /// and mass-orthogonal (the solver's, except that the symmetric case's two rigid-body
    /// modes are re-based into heave and pitch).
    pub vectors: Vec<DVector<f64>>,
    /// What each retained mode is (its branch's name).
    pub kinds: Vec<ModeKind>,
    /// Their mode numbers (`Mode::n`, 1-based).
    pub mode_numbers: Vec<usize>,
    /// Their wind-off circular frequencies, rad/s (0 for rigid-body modes).
    pub omega: Vec<f64>,
    pub rigid: Vec<bool>,
    /// Reference semichord: the semichord at ξ = 0.75 (the inboard value at a step there).
    pub b_ref: f64,
    pub density: f64,
    pub lift_slope: f64,
    /// The speed sweep: `speed_points` speeds equally spaced up to `speed_max`.
    pub speed_max: f64,
    pub speed_points: usize,
    /// Λ, radians.
    pub sweep: f64,
    /// The structural damping `g` of each retained mode (0 for the rigid-body ones): the
    /// stiffness is `K_jj (1 + i g_j)` on an oscillating root.
    pub structural_damping: Vec<f64>,
    /// The speed of sound, where the circulatory terms take the Prandtl–Glauert factor of
    /// each speed's Mach number (`None`: incompressible).
    pub speed_of_sound: Option<f64>,
    n0: DMatrix<f64>,
    n1: DMatrix<f64>,
    groups: Vec<Group>,
    /// The strips, for the sensitivities.
    pub(crate) strips: std::sync::Arc<Vec<Strip>>,
    /// `V cosΛ / ω` and `V sinΛ / ω` per `1/k`: `b_ref cosΛ`, `b_ref sinΛ`.
    pub(crate) nu_c: f64,
    pub(crate) tau_c: f64,
    /// Exact sums of the circulatory terms over all strips (for C = 1, the k → 0 limit).
    r1_total: DMatrix<f64>,
    r2_total: DMatrix<f64>,
}

/// `m += alpha · x yᵀ`.
fn outer(m: &mut DMatrix<f64>, alpha: f64, x: &DVector<f64>, y: &DVector<f64>) {
    m.ger(alpha, x, y, 1.0);
}

/// The chord and elastic-axis position at ξ inside station interval `k`, from the station
/// table's one interpolation (the structural assembly's): `NoAero` where a row lacks them.
fn section(table: &StationTable, k: usize, xi: f64) -> Result<(f64, f64), FlutterError> {
    let s = table.in_interval(k, xi);
    match (s.chord, s.ea) {
        (Some(c), Some(e)) => Ok((c, e)),
        _ => Err(FlutterError::NoAero),
    }
}

impl ModalAero {
    /// Build the modal system of a solved model from its aerodynamic data (the `aero` block
    /// and the stations' chord and ea). The model is validated here, so a model changed in
    /// memory cannot reach the solvers with values that break the schema.
    pub fn new(model: &Model, solution: &Solution) -> Result<ModalAero, FlutterError> {
        ModalAero::build(model, solution, MAX_EXACT_GROUPS)
    }

    /// [`Self::new`] with the number of distinct semichords up to which the circulatory terms
    /// are grouped exactly (beyond it, Chebyshev interpolation of C).
    fn build(
        model: &Model,
        solution: &Solution,
        max_exact_groups: usize,
    ) -> Result<ModalAero, FlutterError> {
        let aero = model.aero.as_ref().ok_or(FlutterError::NoAero)?;
        model.validate()?;
        let table = model.table();
        // The rigid-body modes always take part; then the lowest elastic ones, as many as
        // asked for and the analysis has.
        let (modes, vectors, kinds) = retained(model, solution, aero.modes());
        let n = modes.len();

        let l = model.semispan;
        let sweep = model.sweep();
        let (sin, cos) = sweep.sin_cos();
        let b_ref = 0.5
            * table
                .at(REFERENCE_STATION, Side::Inboard)
                .chord
                .ok_or(FlutterError::NoAero)?;
        // V_n/ω = νc/k and V_s/ω = τc/k.
        let nu_c = b_ref * cos;
        let tau_c = b_ref * sin;
        let a0 = aero.lift_slope();

        let xs: Vec<f64> = model.stations.iter().map(|s| s.x).collect();
        let rule = Rule::new(&xs, solution.basis().max_wavenumber());
        // g of each retained mode: the elastic ones in order, none on a rigid-body mode.
        let structural_damping: Vec<f64> = kinds
            .iter()
            .scan(0usize, |elastic, k| {
                Some(if k.is_rigid() {
                    0.0
                } else {
                    *elastic += 1;
                    aero.damping_of_mode(*elastic - 1)
                })
            })
            .collect();
        let refs: Vec<&DVector<f64>> = vectors.iter().collect();
        let samples = sample_vectors(solution, &refs, rule.points());

        let mut n0 = DMatrix::zeros(n, n);
        let mut n1 = DMatrix::zeros(n, n);
        let mut r1_total = DMatrix::zeros(n, n);
        let mut r2_total = DMatrix::zeros(n, n);

        // Per strip: semichord, a, weight and the mode vectors, kept for the grouping pass
        // (and for the sensitivities).
        let mut strips = Vec::with_capacity(rule.len());
        for (p, &(k, xi)) in rule.intervals().iter().enumerate() {
            let (chord, ea) = section(&table, k, xi)?;
            let b = 0.5 * chord;
            let a = 2.0 * ea - 1.0;
            let (x0, x1) = (model.stations[k].x, model.stations[k + 1].x);
            strips.push(Strip {
                b,
                a,
                w: rule.weights()[p] * l,
                interval: k,
                t: ((xi - x0) / (x1 - x0)).clamp(0.0, 1.0),
                xi,
                y: samples.y.row(p).transpose(),
                yp: samples.dy.row(p).transpose() / l,
                f: samples.phi.row(p).transpose(),
            });
        }

        // The circulatory pair of strip s: R₁ = c·u·(−y + b(½−a) f)ᵀ, R₂ = c·u·(−τc y' + νc f)ᵀ,
        // with u = y + b(a+½) f (lift plus moment about the EA) and c = w a₀ b νc.
        let circulatory = |s: &Strip| -> (f64, DVector<f64>, DVector<f64>, DVector<f64>) {
            let c = s.w * a0 * s.b * nu_c;
            let u = &s.y + &s.f * (s.b * (s.a + 0.5));
            let g1 = -&s.y + &s.f * (s.b * (0.5 - s.a));
            let g2 = &s.yp * (-tau_c) + &s.f * nu_c;
            (c, u, g1, g2)
        };

        for s in &strips {
            let (b, a, w) = (s.b, s.a, s.w);
            let cn = w * std::f64::consts::PI * b * b;
            let ba = b * a;
            let bb = b * b * (0.125 + a * a);
            let bh = b * (0.5 - a);
            // Apparent mass: symmetric.
            outer(&mut n0, cn, &s.y, &s.y);
            outer(&mut n0, cn * ba, &s.y, &s.f);
            outer(&mut n0, cn * ba, &s.f, &s.y);
            outer(&mut n0, cn * bb, &s.f, &s.f);
            // i/k terms: lift row y (νc f − 2τc y'), moment row f (−νc b(½−a) f − 2τc ba y').
            outer(&mut n1, cn * nu_c, &s.y, &s.f);
            outer(&mut n1, -cn * nu_c * bh, &s.f, &s.f);
            if tau_c != 0.0 {
                outer(&mut n1, -2.0 * cn * tau_c, &s.y, &s.yp);
                outer(&mut n1, -2.0 * cn * tau_c * ba, &s.f, &s.yp);
            }
            let (c, u, g1, g2) = circulatory(s);
            outer(&mut r1_total, c, &u, &g1);
            outer(&mut r2_total, c, &u, &g2);
        }

        // Group the circulatory terms by semichord.
        let mut distinct: Vec<f64> = strips.iter().map(|s| s.b).collect();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        let ratio = |b: f64| b / (b_ref * cos);
        let groups = if distinct.len() <= max_exact_groups {
            distinct
                .iter()
                .map(|&bg| {
                    let mut g = Group {
                        ratio: ratio(bg),
                        r1: DMatrix::zeros(n, n),
                        r2: DMatrix::zeros(n, n),
                    };
                    for s in strips.iter().filter(|s| s.b == bg) {
                        let (c, u, g1, g2) = circulatory(s);
                        outer(&mut g.r1, c, &u, &g1);
                        outer(&mut g.r2, c, &u, &g2);
                    }
                    g
                })
                .collect()
        } else {
            let (lo, hi) = (distinct[0], distinct[distinct.len() - 1]);
            let nodes = chebyshev_nodes(lo, hi, CHEBYSHEV_POINTS);
            let mut groups: Vec<Group> = nodes
                .iter()
                .map(|&bg| Group {
                    ratio: ratio(bg),
                    r1: DMatrix::zeros(n, n),
                    r2: DMatrix::zeros(n, n),
                })
                .collect();
            for s in &strips {
                let l = lagrange(&nodes, s.b);
                let (c, u, g1, g2) = circulatory(s);
                for (g, lm) in groups.iter_mut().zip(&l) {
                    if *lm != 0.0 {
                        outer(&mut g.r1, c * lm, &u, &g1);
                        outer(&mut g.r2, c * lm, &u, &g2);
                    }
                }
            }
            groups
        };

        let sm = solution.modes();
        let lowest = modes
            .iter()
            .filter(|&&i| !sm[i].rigid && sm[i].omega > 0.0)
            .map(|&i| sm[i].omega)
            .fold(f64::INFINITY, f64::min);
        let limit = lowest * b_ref / MIN_REDUCED_FREQUENCY;
        if limit.is_finite() && aero.speed_max > limit {
            return Err(FlutterError::SpeedBeyondAero {
                speed_max: aero.speed_max,
                limit,
            });
        }
        Ok(ModalAero {
            case: solution.analysis().case,
            mode_numbers: modes.iter().map(|&i| sm[i].n).collect(),
            omega: modes.iter().map(|&i| sm[i].omega).collect(),
            rigid: modes.iter().map(|&i| sm[i].rigid).collect(),
            modes,
            vectors,
            kinds,
            b_ref,
            density: aero.density,
            lift_slope: a0,
            speed_max: aero.speed_max,
            speed_points: aero.speed_points(),
            sweep,
            structural_damping,
            speed_of_sound: aero.speed_of_sound,
            n0,
            n1,
            groups,
            strips: std::sync::Arc::new(strips),
            nu_c,
            tau_c,
            r1_total,
            r2_total,
        })
    }

    /// The speeds of the sweep, `speed_max · i / speed_points` for i = 1..=speed_points.
    pub fn speeds(&self) -> Vec<f64> {
        let n = self.speed_points.max(1);
        (1..=n)
            .map(|i| self.speed_max * i as f64 / n as f64)
            .collect()
    }

    /// Number of retained modes (branches).
    pub fn n(&self) -> usize {
        self.modes.len()
    }

    pub fn rigid_count(&self) -> usize {
        self.rigid.iter().filter(|&&r| r).count()
    }

    /// The modes of the wing in still air (`V → 0⁺`: the apparent mass of the air on the
    /// structure, `K x = ω² (I + ρN₀) x`), as (ω, x) with x mass-normalized on `I + ρN₀`;
    /// `None` in vacuum (they are the wind-off modes) or if the apparent mass is not positive
    /// definite.
    pub fn still_air_modes(&self) -> Option<Vec<(f64, DVector<f64>)>> {
        if self.density == 0.0 {
            return None;
        }
        let n = self.n();
        let m = DMatrix::identity(n, n) + &self.n0 * self.density;
        let l = m.cholesky()?.l();
        let linv = l.try_inverse()?;
        let a = &linv * self.stiffness() * linv.transpose();
        let eig = ((&a + a.transpose()) * 0.5).symmetric_eigen();
        let lt = linv.transpose();
        Some(
            (0..n)
                .map(|i| {
                    let x = &lt * eig.eigenvectors.column(i);
                    (eig.eigenvalues[i].max(0.0).sqrt(), x)
                })
                .collect(),
        )
    }

    /// Generalized stiffness `K = diag(ω_i²)` (exactly zero for rigid-body modes).
    pub fn stiffness(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_iterator(
            self.n(),
            self.omega.iter().map(|w| w * w),
        ))
    }

    /// A frequency scale for tolerances: the highest retained wind-off frequency (1 if all are
    /// zero).
    pub fn omega_scale(&self) -> f64 {
        let w = self.omega.iter().cloned().fold(0.0, f64::max);
        if w > 0.0 { w } else { 1.0 }
    }

    /// Σ_g C(k r_g) R_g: (Re C R₁, Im C R₁, Re C R₂, Im C R₂).
    fn circulatory(&self, k: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let mut out = (
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        );
        for g in &self.groups {
            let c = theodorsen(k * g.ratio);
            out.0 += &g.r1 * c.re;
            out.1 += &g.r1 * c.im;
            out.2 += &g.r2 * c.re;
            out.3 += &g.r2 * c.im;
        }
        out
    }

    /// `A(k)` for a reduced frequency `k > 0` (density included).
    pub fn matrix(&self, k: f64) -> AeroMatrix {
        let (c1r, c1i, c2r, c2i) = self.circulatory(k);
        let (ik, ik2) = (1.0 / k, 1.0 / (k * k));
        let rho = self.density;
        let re = (&self.n0 + &c2r * ik2 - &c1i * ik) * rho;
        let im = ((&self.n1 + &c1r) * ik + &c2i * ik2) * rho;
        AeroMatrix { re, im }
    }

    /// The real matrices of the p-k equation `p² I + p D + E = 0` at speed `v` for a root of
    /// frequency `omega`: `D = −A_I/ω`, `E = K − A_R`, with `ω² A(k) = A_R + i A_I` and
    /// `k = ω b_ref / v`. At `omega = 0` (a real root) the aerodynamics are quasi-steady,
    /// `C = 1`: Theodorsen's damping has a logarithmic singularity as k → 0 (Im C(k)/k ~ ln k),
    /// and a non-oscillatory root is taken in the steady limit.
    pub fn pk_matrices(&self, v: f64, omega: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let (mut d, mut e) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        self.pk_into(v, omega, &mut d, &mut e);
        (d, e)
    }

    /// [`Self::pk_matrices`] into caller's n×n buffers, without allocating (the p-k inner loop).
    pub fn pk_into(&self, v: f64, omega: f64, d: &mut DMatrix<f64>, e: &mut DMatrix<f64>) {
        let n = self.n();
        let rho = self.density;
        let w = v / self.b_ref; // ω/k
        d.fill(0.0);
        e.fill(0.0);
        for i in 0..n {
            e[(i, i)] = self.omega[i] * self.omega[i];
        }
        if rho == 0.0 {
            return;
        }
        let (ds, es) = (d.as_mut_slice(), e.as_mut_slice());
        // The circulatory lift's compressibility factor at this speed (1 if incompressible).
        let pg = self.circulatory_scale(v);
        if omega <= 0.0 {
            // D = −ρW(N₁ + R₁), E = K − ρW² R₂.
            let (sd, se) = (-rho * w, -rho * w * w * pg);
            let terms = self.n1.as_slice().iter().zip(self.r1_total.as_slice());
            for (((dd, ee), (n1, r1)), r2) in ds
                .iter_mut()
                .zip(es.iter_mut())
                .zip(terms)
                .zip(self.r2_total.as_slice())
            {
                *dd = sd * (n1 + pg * r1);
                *ee += se * r2;
            }
            return;
        }
        let k = omega / w;
        // D = −ρ [W (N₁ + Σ Re C R₁) + (W/k) Σ Im C R₂]
        // E = K − ρ [ω² N₀ + W² Σ Re C R₂ − ωW Σ Im C R₁]
        let (sd, se) = (-rho * w, -rho * omega * omega);
        for (((dd, ee), n1), n0) in ds
            .iter_mut()
            .zip(es.iter_mut())
            .zip(self.n1.as_slice())
            .zip(self.n0.as_slice())
        {
            *dd = sd * n1;
            *ee += se * n0;
        }
        for g in &self.groups {
            let c = theodorsen(k * g.ratio) * pg;
            let (d1, d2) = (-rho * w * c.re, -rho * (w / k) * c.im);
            let (e2, e1) = (-rho * w * w * c.re, rho * omega * w * c.im);
            for (((dd, ee), r1), r2) in ds
                .iter_mut()
                .zip(es.iter_mut())
                .zip(g.r1.as_slice())
                .zip(g.r2.as_slice())
            {
                *dd += d1 * r1 + d2 * r2;
                *ee += e2 * r2 + e1 * r1;
            }
        }
    }

    /// The Mach number of speed `v` normal to the elastic axis, `V |cosΛ| / a` (`None`:
    /// incompressible).
    pub fn normal_mach(&self, v: f64) -> Option<f64> {
        self.speed_of_sound.map(|a| v * self.sweep.cos().abs() / a)
    }

    /// The free-stream Mach number `V / a` (`None`: incompressible).
    pub fn mach(&self, v: f64) -> Option<f64> {
        self.speed_of_sound.map(|a| v / a)
    }

    /// The Prandtl–Glauert factor of the circulatory terms at speed `v`,
    /// `1/√(1 − M_n²)` with `M_n` the Mach number normal to the elastic axis
    /// (`docs/method.md` §"Compressibility"); 1 when incompressible. Validation keeps `M_n`
    /// at or below [`crate::model::MACH_LIMIT`] up to `speed_max`; beyond it (a speed asked
    /// for directly) the factor is held at the limit's.
    pub fn circulatory_scale(&self, v: f64) -> f64 {
        match self.normal_mach(v) {
            Some(m) => {
                let m = m.min(crate::model::MACH_LIMIT);
                1.0 / (1.0 - m * m).sqrt()
            }
            None => 1.0,
        }
    }

    /// The incompressible system whose lift slope is this one's at speed `v`: the circulatory
    /// terms scaled by [`Self::circulatory_scale`]`(v)` once, for every speed (the k-method
    /// cross-check of a compressible analysis, at the p-k flutter point's Mach number).
    pub fn frozen_at(&self, v: f64) -> ModalAero {
        let s = self.circulatory_scale(v);
        let mut m = self.clone();
        for g in &mut m.groups {
            g.r1 *= s;
            g.r2 *= s;
        }
        m.r1_total *= s;
        m.r2_total *= s;
        m.lift_slope *= s;
        m.speed_of_sound = None;
        m
    }

    /// The static aerodynamic stiffness per unit dynamic pressure, `A₀` with
    /// `lim_{k→0} ω² A(k) = q A₀` (C = 1), `q = ½ρV²`: the divergence problem is
    /// `det(K − q A₀) = 0`. Independent of the density.
    pub fn static_stiffness(&self) -> DMatrix<f64> {
        &self.r2_total * (2.0 / (self.b_ref * self.b_ref))
    }
}

/// Chebyshev points of the second kind on [lo, hi] (just `lo` when the range is empty).
fn chebyshev_nodes(lo: f64, hi: f64, m: usize) -> Vec<f64> {
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    (0..m)
        .map(|j| mid + half * (std::f64::consts::PI * j as f64 / (m - 1) as f64).cos())
        .collect()
}

/// Lagrange basis values at `x` on Chebyshev points of the second kind (barycentric form).
fn lagrange(nodes: &[f64], x: f64) -> Vec<f64> {
    let m = nodes.len();
    if let Some(j) = nodes.iter().position(|&t| t == x) {
        let mut l = vec![0.0; m];
        l[j] = 1.0;
        return l;
    }
    let w: Vec<f64> = (0..m)
        .map(|j| {
            let s = if j % 2 == 0 { 1.0 } else { -1.0 };
            if j == 0 || j == m - 1 { 0.5 * s } else { s }
        })
        .collect();
    let terms: Vec<f64> = (0..m).map(|j| w[j] / (x - nodes[j])).collect();
    let total: f64 = terms.iter().sum();
    terms.iter().map(|t| t / total).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{Analysis, solve};

    /// The tapered, swept transport wing with a linearly tapered chord (every strip has its own
    /// semichord) and a varying elastic-axis position, at sea level (in-lb-s).
    fn tapered() -> (Model, Solution) {
        let mut model = Model::from_yaml_str(
            include_str!("../../models/transport_wing.yaml"),
            "transport_wing.yaml",
        )
        .unwrap();
        for st in &mut model.stations {
            st.chord = Some(300.0 * (1.0 - 0.72 * st.x));
            st.ea = Some(0.36 + 0.04 * st.x);
        }
        model.aero = Some(crate::model::Aero {
            density: 1.146e-7,
            speed_max: 12_000.0,
            speed_points: None,
            lift_slope: None,
            modes: None,
            structural_damping: None,
            speed_of_sound: None,
            conditions: Vec::new(),
        });
        let s = solve(&model, &Analysis::from_model(&model)).unwrap();
        (model, s)
    }

    fn rel(a: &AeroMatrix, b: &AeroMatrix) -> f64 {
        let d = (&a.re - &b.re).norm() + (&a.im - &b.im).norm();
        d / (b.re.norm() + b.im.norm())
    }

    #[test]
    fn chebyshev_compression_matches_exact_grouping() {
        let (model, s) = tapered();
        let exact = ModalAero::build(&model, &s, usize::MAX).unwrap();
        let compressed = ModalAero::build(&model, &s, 0).unwrap();
        assert!(exact.groups.len() > 100, "{} groups", exact.groups.len());
        assert_eq!(compressed.groups.len(), CHEBYSHEV_POINTS);
        for k in [1e-4, 0.01, 0.1, 0.5, 2.0, 20.0] {
            let e = rel(&compressed.matrix(k), &exact.matrix(k));
            assert!(e < 1e-11, "k = {k}: relative difference {e:e}");
        }
        for (v, w) in [(3000.0, 20.0), (9000.0, 60.0), (9000.0, 0.0)] {
            let (d1, e1) = exact.pk_matrices(v, w);
            let (d2, e2) = compressed.pk_matrices(v, w);
            assert!((&d1 - &d2).norm() <= 1e-11 * d1.norm());
            assert!((&e1 - &e2).norm() <= 1e-11 * e1.norm());
        }
    }

    #[test]
    fn lift_slope_scales_only_the_circulatory_terms() {
        let (mut model, s) = tapered();
        let mut at = |a0: f64| {
            if let Some(a) = model.aero.as_mut() {
                a.lift_slope = Some(a0);
            }
            ModalAero::new(&model, &s).unwrap().matrix(0.3)
        };
        let (a1, a2, a3) = (at(1.0), at(2.0), at(3.0));
        // Affine in a₀: A(3) − A(2) = A(2) − A(1), and the a₀-free part is the apparent mass.
        let lhs = (&a3.re - &a2.re).norm() + (&a3.im - &a2.im).norm();
        let d = (&a3.re - 2.0 * &a2.re + &a1.re).norm() + (&a3.im - 2.0 * &a2.im + &a1.im).norm();
        assert!(d <= 1e-12 * lhs);
        let (model, s) = tapered();
        let m = ModalAero::new(&model, &s).unwrap();
        let big_k = m.matrix(1e9);
        let base = &a1.re - (&a2.re - &a1.re);
        // As k → ∞ only the apparent mass remains (it does not depend on a₀).
        assert!((&big_k.re - &base).norm() <= 1e-6 * big_k.re.norm());
        // The apparent mass is symmetric.
        assert!((&m.n0 - m.n0.transpose()).norm() <= 1e-13 * m.n0.norm());
    }

    #[test]
    fn lagrange_interpolates_smooth_functions_on_chebyshev_points() {
        let nodes = chebyshev_nodes(0.3, 1.0, CHEBYSHEV_POINTS);
        for x in [0.3, 0.31, 0.5, 0.77, 0.999, 1.0] {
            let l = lagrange(&nodes, x);
            let sum: f64 = l.iter().sum();
            assert!((sum - 1.0).abs() < 1e-13);
            // C(k·b) across the range, for small and moderate k.
            for k in [1e-4, 0.3, 3.0] {
                let exact = theodorsen(k * x);
                let interp: Complex<f64> = nodes
                    .iter()
                    .zip(&l)
                    .map(|(&b, &lj)| theodorsen(k * b) * lj)
                    .sum();
                assert!((exact - interp).norm() < 1e-11, "k {k} b {x}");
            }
        }
    }
}
