//! The finite-element reference: one beam, meshed ever finer, extrapolated
//! (`docs/method.md` §"Finite-element reference model", Convergence).
//!
//! # The model
//!
//! The same beam as the Ritz solver (one semispan on a straight elastic axis at sweep Λ,
//! Euler–Bernoulli bending, St-Venant torsion, properties linear between stations, point
//! masses, a rigid half fuselage, an optional suspension spring in the symmetric case), with
//! the same energies, discretized by elements instead of global functions:
//!
//! * the mesh has a node at every station and every point mass (coincident ones merged), and
//!   each interval between them is split into equal elements, about `4 (modes/2 + 2)` over
//!   the span on the coarsest mesh;
//! * bending: Hermite elements (deflection and slope at the nodes, so the slope is
//!   continuous and the shear may jump at a node) whose bending moment `EI y''` is a
//!   polynomial: linear (the cubic Hermite element when EI is constant), quadratic or cubic
//!   with one or two interior bubbles; twist: elements with the twist at the nodes
//!   (continuous, free to kink at a point mass's node, where its inertia torque makes the
//!   torque jump) whose torque `GJ φ'` is a polynomial of degree 1 to 3 (one to three
//!   bubbles; with constant GJ the quadratic, cubic or quartic Lagrange element). See
//!   [`Order`]: the default is the cubic-moment pair, with eigenvalue errors of order h⁸;
//! * since the moment and the torque, not the curvature and the twist rate, are the
//!   polynomials, a stretch without mass is represented exactly however EI and GJ vary along
//!   it (lumped stick models are exact on any mesh), and a steep stiffness costs no extra
//!   elements;
//! * consistent mass and stiffness with the `me` coupling, integrated by Gauss rules graded
//!   toward the soft end of each element (accurate to rounding for any stiffness ratio);
//! * point masses at their nodes, the fuselage on the root motion;
//! * the root conditions as a change of variables on the root only: the root moves by the
//!   free combinations of heave `y(0)`, slope `y'(0)` and twist `φ(0)` the case allows
//!   (symmetric: fuselage roll `Φ = y'(0) cosΛ + φ(0) sinΛ = 0`; antisymmetric: `y(0) = 0`
//!   and pitch `θ = φ(0) cosΛ − y'(0) sinΛ = 0`; cantilever: clamped), and the rest of the
//!   wing is measured from the rigid motion they define. Bending only sets `φ ≡ 0` before the
//!   conditions apply, torsion only `y ≡ 0` (inconsistent for a swept wing in the symmetric
//!   case, which is refused).
//!
//! # Rigid-body modes
//!
//! The free root motions that the spring does not hold are exactly the rigid-body modes (they
//! strain nothing), so their number comes from the case, coupling, sweep and spring, never
//! from an eigenvalue: coupled symmetric 2 (heave, pitch), antisymmetric 1 (roll),
//! cantilever 0; bending only: symmetric 1, antisymmetric 1 unswept and 0 swept; torsion
//! only: symmetric 1 (unswept), otherwise 0; a spring that acts holds one. Each must carry
//! mass, or the model is refused.
//!
//! # Eigenvalues
//!
//! By Sturm counts (see `eigen`): bisection and regula falsi on the inertia of `K − σM`,
//! then a Rayleigh quotient whose strain energy is computed from the element strains. On a
//! refined mesh the coarser mesh's eigenvalues (upper bounds, nested spaces) start inverse
//! iteration directly, and two counts per eigenvalue certify that each result is the one of
//! its index (the full search runs when they do not).
//!
//! # Convergence
//!
//! The reference solves three or more nested meshes (each element halved from one to the
//! next) and extrapolates each eigenvalue with Richardson's rule for the order of the
//! elements, `λ ≈ λ_h + (λ_h − λ_2h)/(2^p − 1)`, from the last two pairs. When the ratio of
//! successive changes is that of the order (within a factor 2), the reported value is the
//! finer extrapolation and its uncertainty the difference between the two extrapolations
//! (about 2^p times the error of the finer one when the next term of the error is smaller by
//! a power of h). Before that regime the value is the finest mesh's minus the geometric tail
//! with the observed ratio, and the uncertainty twice that tail; without monotone
//! convergence, the last two changes. A floor for rounding is added (1e-12, and the noise of
//! a mesh discarded for losing digits: a refined mesh whose eigenvalues rise above the
//! coarser one's, which nested spaces forbid, or whose Rayleigh quotients fail their check).
//! Meshes are added until every uncertainty is below the target (1e-10) or the limit (6).

use std::f64::consts::PI;

use super::FemError;
use super::eigen::Sturm;
use super::mesh::System;
pub use super::plan::Order;
use super::plan::Plan;
use super::scaled::Scaled;
use crate::model::{Case, Coupling, Model};

/// Rounding floor of a relative frequency uncertainty.
const ROUNDING: f64 = 1e-12;

/// The most stations [`solve`] takes. Elements span as many station rows as fall inside them
/// (their integrals follow every row), so the meshes are sized by the modes, not the table, and
/// the cost grows linearly with the rows (2,001 stations: see the benchmarks in `docs/development.md`); past
/// this a model gets a clear refusal at once.
pub const MAX_STATIONS: usize = 50_000;

/// The most graded quadrature pieces a table's stiffness may ask for on one mesh
/// ([`graded_pieces`]). Each piece is 16 points of every element's integrals on every mesh: a
/// smooth table asks for none, a realistic one with a few steep intervals (a tip whose EI falls
/// by decades) for tens; a 201-row table whose EI and GJ alternate between 1e-3 and 1e12 asks
/// for 20,000 and would take seconds. Past this the reference is refused at once.
pub const MAX_GRADED_PIECES: usize = 8_000;

/// The graded pieces the reference's composite rule puts in the table's station intervals
/// (`docs/method.md` §"Finite-element reference model"): in an interval where EI (or GJ)
/// changes by a factor r > 2, about log2 r, the cuts doubling their distance from the soft end.
/// Returns the total and the steepest interval `(field, row, ratio)`.
pub fn graded_pieces(model: &Model) -> (usize, Option<(&'static str, usize, f64)>) {
    let mut total = 0usize;
    let mut steepest: Option<(&'static str, usize, f64)> = None;
    for (row, w) in model.stations.windows(2).enumerate() {
        if w[1].x <= w[0].x {
            continue;
        }
        for (field, a, b) in [("EI", w[0].ei, w[1].ei), ("GJ", w[0].gj, w[1].gj)] {
            let (lo, hi) = (a.min(b), a.max(b));
            if !(lo > 0.0 && hi > 2.0 * lo) {
                continue;
            }
            let ratio = hi / lo;
            let n = ratio.log2().min(2100.0) as usize;
            total = total.saturating_add(n);
            if steepest.is_none_or(|s| ratio > s.2) {
                steepest = Some((field, row, ratio));
            }
        }
    }
    (total, steepest)
}

/// The most unknowns a refined mesh may have (see [`solve_with`]).
pub const MAX_UNKNOWNS: usize = 6_000;

/// Refinement settings of [`solve_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Target number of elements over the span on the coarsest mesh; `None` chooses it from
    /// the number of modes.
    pub elements: Option<usize>,
    /// Nested meshes solved at least (3 or more: Richardson needs two extrapolations).
    pub min_levels: u32,
    /// Most nested meshes solved.
    pub max_levels: u32,
    /// Stop refining once every relative frequency uncertainty is below this.
    pub tolerance: f64,
    /// Element degrees.
    pub order: Order,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            elements: None,
            min_levels: 3,
            max_levels: 6,
            tolerance: 1e-11,
            order: Order::default(),
        }
    }
}

/// One mesh of a refinement: `elements` over the span at level 0, each interval's count
/// doubled `level` times (short intervals excepted).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeshSpec {
    pub elements: usize,
    pub level: u32,
    pub order: Order,
}

/// The elements on the coarsest mesh for `modes` elastic modes: a few per half-wave of the
/// highest one (about `modes/2 + 1` half-waves in each of bending and twist).
fn default_elements(modes: usize) -> usize {
    (4 * (modes / 2 + 2)).max(8)
}

/// One mesh's solution.
#[derive(Debug, Clone)]
pub struct MeshSolution {
    /// Rigid-body modes (ω = 0), from the structure of the root conditions.
    pub rigid: usize,
    /// Elastic circular frequencies, rad/s, ascending. Fewer than asked when the model has
    /// no more finite modes (all its mass in a few points).
    pub omega: Vec<f64>,
    pub elements: usize,
    /// Unknowns of the discrete problem (nodal plus free root coordinates).
    pub unknowns: usize,
    /// Whether the suspension spring acts (symmetric case only).
    pub spring_used: bool,
    /// Sturm counts (LDLᵀ factorizations) spent on the eigenvalues.
    pub factorizations: usize,
    /// Rounding noise of the Sturm counts relative to the first eigenvalue: ε times the
    /// ratio of the largest diagonal stiffness-to-mass ratio to it.
    pub noise: f64,
    /// Eigenvalues whose polish failed its check (their value is the Sturm bracket's
    /// midpoint, good to the rounding of the count).
    pub unpolished: usize,
    lambda: Vec<f64>,
    /// Rounding allowance of each eigenvalue, relative.
    rounding: Vec<f64>,
    /// Relative error of ω that refinement does not remove: unrefined short elements, and
    /// strains computed from nodal values on the shortest element.
    floor: f64,
    vectors: Vec<Vec<f64>>,
    system: System,
    scaled: Scaled,
}

/// A mode shape on a grid of stations: deflection `y` (the model's length unit) and twist `φ`
/// (radians), normalized to unit generalized mass (`∫(m y² + 2 me y φ + Im φ²) dx` plus the
/// fuselage and point masses = 1), with the sign that makes the largest of `|y|/L` and `|φ|`
/// over the grid positive.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    pub omega: f64,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub phi: Vec<f64>,
}

/// The converged finite-element reference.
#[derive(Debug, Clone)]
pub struct Reference {
    /// Rigid-body modes (ω = 0), from the structure of the root conditions.
    pub rigid: usize,
    /// Elastic circular frequencies, rad/s, ascending (the extrapolated values).
    pub omega: Vec<f64>,
    /// Relative uncertainty of each frequency (a bound on |ω − ω_exact|/ω, conservative).
    pub uncertainty: Vec<f64>,
    /// Whether the suspension spring acts (symmetric case only).
    pub spring_used: bool,
    /// The frequencies of every mesh, coarsest first.
    pub levels: Vec<LevelSummary>,
    finest: MeshSolution,
}

/// One mesh of a refinement.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelSummary {
    pub elements: usize,
    pub unknowns: usize,
    pub omega: Vec<f64>,
}

impl Reference {
    /// Frequencies in Hz.
    pub fn hz(&self) -> Vec<f64> {
        self.omega.iter().map(|w| w / (2.0 * PI)).collect()
    }

    /// The mesh whose vectors give the mode shapes (the finest).
    pub fn finest(&self) -> &MeshSolution {
        &self.finest
    }

    /// Elastic mode `index` (0-based) sampled at the stations `grid` (ξ in 0..=1), from the
    /// finest mesh.
    pub fn shape(&self, index: usize, grid: &[f64]) -> Result<ModeShape, FemError> {
        let mut s = self.finest.shape(index, grid)?;
        if let Some(&w) = self.omega.get(index) {
            s.omega = w;
        }
        Ok(s)
    }
}

impl MeshSolution {
    /// Elastic mode `index` (0-based) sampled at the stations `grid` (ξ in 0..=1).
    pub fn shape(&self, index: usize, grid: &[f64]) -> Result<ModeShape, FemError> {
        let Some(x) = self.vectors.get(index) else {
            return Err(FemError::NoSuchMode {
                index,
                available: self.vectors.len(),
            });
        };
        if let Some(&bad) = grid
            .iter()
            .find(|v| !(v.is_finite() && (0.0..=1.0).contains(*v)))
        {
            return Err(FemError::BadGrid { value: bad });
        }
        let field = self.system.nodal(x);
        let l = self.scaled.semispan;
        let norm = 1.0 / self.scaled.mass_unit.sqrt();
        let mut y = Vec::with_capacity(grid.len());
        let mut phi = Vec::with_capacity(grid.len());
        let mut big = (0.0f64, 1.0f64);
        for &xi in grid {
            let (yh, p) = field.at(xi);
            for v in [yh, p] {
                if v.abs() > big.0 {
                    big = (v.abs(), v.signum());
                }
            }
            y.push(yh * l * norm);
            phi.push(p * norm);
        }
        let sign = big.1;
        y.iter_mut().for_each(|v| *v *= sign);
        phi.iter_mut().for_each(|v| *v *= sign);
        if y.iter().chain(phi.iter()).any(|v| !v.is_finite()) {
            return Err(FemError::OutOfRange {
                what: "a mass-normalized mode shape",
            });
        }
        Ok(ModeShape {
            omega: self.omega[index],
            x: grid.to_vec(),
            y,
            phi,
        })
    }
}

fn mesh_solve(
    scaled: &Scaled,
    plan: &Plan,
    level: u32,
    order: Order,
    modes: usize,
    coarser: &[MeshSolution],
) -> Result<MeshSolution, FemError> {
    let system = System::new(scaled, plan, level, order)?;
    let modes = scaled.finite_modes().map_or(modes, |n| n.min(modes));
    let mut st = Sturm::new(&system);
    // With a coarser mesh, its eigenvalues bound these from above and are close: inverse
    // iteration from them, then two counts per eigenvalue prove the index of each result.
    // Otherwise (or when that proof fails) the full Sturm search.
    let mut fast = None;
    if let Some(prev) = coarser
        .last()
        .filter(|p| p.lambda.len() >= modes && modes > 0)
    {
        let before = coarser.len().checked_sub(2).map(|i| &coarser[i]);
        let brackets: Vec<(f64, f64)> = (0..modes)
            .map(|k| {
                let l = prev.lambda[k];
                let change = before
                    .and_then(|b| b.lambda.get(k))
                    .map_or(0.05, |&b| ((b - l) / l).abs());
                (
                    l * (1.0 - (4.0 * change).clamp(1e-6, 0.5)),
                    l * (1.0 + 1e-9),
                )
            })
            .collect();
        let polished = st.polish(&brackets)?;
        // Counts just outside each run of close values, far enough (1e-6) to be clear of the
        // counts' rounding; closer eigenvalues are certified as a group.
        if !polished.fallback.iter().any(|&f| f) && st.certify(&polished.values, 1e-6)? {
            fast = Some((brackets, polished));
        }
    }
    let (brackets, polished) = match fast {
        Some(f) => f,
        None => {
            let brackets = st.lowest(modes, &seeds(coarser))?;
            let polished = st.polish(&brackets)?;
            (brackets, polished)
        }
    };
    let noise = f64::EPSILON * st.diagonal_ratio() / brackets.first().map_or(1.0, |b| b.0);
    let factorizations = st.evaluations;
    let lambda = polished.values;
    let rounding = brackets
        .iter()
        .zip(&polished.fallback)
        .map(|(b, &f)| if f { (b.1 - b.0) / b.1 + 1e-9 } else { 0.0 })
        .collect();
    let unpolished = polished.fallback.iter().filter(|&&f| f).count();
    let floor = 4.0 * f64::EPSILON / system.shortest_regular.max(f64::MIN_POSITIVE);
    let omega = lambda
        .iter()
        .map(|&l| {
            let w = l.sqrt() * scaled.omega_factor;
            if w.is_finite() && w > 0.0 {
                Ok(w)
            } else {
                Err(FemError::OutOfRange {
                    what: "a natural frequency",
                })
            }
        })
        .collect::<Result<Vec<f64>, FemError>>()?;
    Ok(MeshSolution {
        rigid: system.rigid,
        omega,
        elements: system.elems.len(),
        unknowns: system.k.order(),
        spring_used: scaled.root.spring_used,
        factorizations,
        unpolished,
        noise,
        lambda,
        rounding,
        floor,
        vectors: polished.vectors,
        system,
        scaled: scaled.clone(),
    })
}

/// One mesh, for studies of the discretization itself (such as its order of convergence).
pub fn solve_mesh(
    model: &Model,
    case: Case,
    coupling: Coupling,
    modes: usize,
    mesh: MeshSpec,
) -> Result<MeshSolution, FemError> {
    let scaled = Scaled::new(model, case, coupling)?;
    let plan = Plan::new(&scaled, mesh.elements);
    mesh_solve(&scaled, &plan, mesh.level.min(20), mesh.order, modes, &[])
}

/// The converged reference for the first `modes` elastic modes, with default refinement.
pub fn solve(
    model: &Model,
    case: Case,
    coupling: Coupling,
    modes: usize,
) -> Result<Reference, FemError> {
    solve_with(model, case, coupling, modes, &Options::default())
}

/// [`solve`] with explicit refinement settings.
pub fn solve_with(
    model: &Model,
    case: Case,
    coupling: Coupling,
    modes: usize,
    options: &Options,
) -> Result<Reference, FemError> {
    if model.stations.len() > MAX_STATIONS {
        return Err(FemError::TooManyStations {
            stations: model.stations.len(),
            max: MAX_STATIONS,
        });
    }
    let (pieces, steepest) = graded_pieces(model);
    if pieces > MAX_GRADED_PIECES
        && let Some((field, row, ratio)) = steepest
    {
        return Err(FemError::SteepTable {
            pieces,
            max: MAX_GRADED_PIECES,
            field,
            row,
            ratio,
        });
    }
    let scaled = Scaled::new(model, case, coupling)?;
    let elements = options
        .elements
        .unwrap_or_else(|| default_elements(modes))
        .max(1);
    let plan = Plan::new(&scaled, elements);
    // A stick model (no distributed inertia) is exact on any mesh, the element space holding
    // the static solutions between the masses: two meshes only check the rounding.
    let stick = scaled.finite_modes().is_some();
    let (min_levels, max_levels) = if stick {
        (2, 2)
    } else {
        let min = options.min_levels.max(3);
        (min, options.max_levels.clamp(min, 12))
    };
    let mut meshes: Vec<MeshSolution> = Vec::new();
    // Rounding noise seen on a mesh that was too fine to trust (its eigenvalues rose above
    // the coarser mesh's, which nested spaces forbid): a floor for the ones before it.
    let mut noise = 0.0f64;
    for level in 0..max_levels {
        // A mesh twice the last one's size beyond the budget is not solved: the levels so far
        // give the value and its uncertainty (a pathological table converges slowly, and must
        // not take seconds on every pause of the workbench).
        if meshes.len() >= 3 && meshes.last().is_some_and(|m| 2 * m.unknowns > MAX_UNKNOWNS) {
            break;
        }
        // The previous mesh's eigenvalues bound these from above (nested spaces), and the
        // change from the one before predicts how far below they lie.
        let want = meshes.last().map_or(modes, |m| m.lambda.len());
        let sol = mesh_solve(&scaled, &plan, level, options.order, want, &meshes)?;
        if let Some(prev) = meshes.last() {
            let rise = prev
                .lambda
                .iter()
                .zip(&sol.lambda)
                .map(|(a, b)| (b - a) / a)
                .fold(0.0f64, f64::max);
            // A mesh whose Rayleigh quotients failed their check has lost digits to rounding:
            // the coarser meshes are the better answer.
            let lost = sol.unpolished > 0 && meshes.len() >= 2;
            if lost || rise > 1e-9 || sol.lambda.len() < prev.lambda.len() {
                noise = noise.max(rise);
                break;
            }
            // A rise at the rounding level of the Rayleigh quotients: keep the mesh, and
            // count the rise as noise.
            noise = noise.max(rise);
        }
        meshes.push(sol);
        if meshes.len() >= 3 {
            let done = extrapolate(&meshes, options.order.exponent())
                .1
                .iter()
                .all(|&u| u <= options.tolerance);
            if meshes.len() as u32 >= min_levels && done {
                break;
            }
        }
        if stick && meshes.len() as u32 >= max_levels {
            break;
        }
    }
    if meshes.len() < 2 && !stick {
        return Err(FemError::Numerical {
            what: "the meshes lost digits before two of them could be compared",
        });
    }
    let (lambda, mut rel) = if meshes.len() == 1 {
        // A stick model whose refined mesh lost digits: the coarse one, good to the change.
        let c = &meshes[0];
        let unc = c
            .rounding
            .iter()
            .map(|r| 0.5 * r + c.floor + ROUNDING)
            .collect();
        (c.lambda.clone(), unc)
    } else {
        extrapolate(&meshes, options.order.exponent())
    };
    for u in &mut rel {
        // A mesh 2× coarser in each direction has about 1/16 of the noise, but be generous.
        *u += noise;
    }
    let omega = lambda
        .iter()
        .map(|&l| {
            let w = l.max(0.0).sqrt() * scaled.omega_factor;
            if w.is_finite() && w > 0.0 {
                Ok(w)
            } else {
                Err(FemError::OutOfRange {
                    what: "a natural frequency",
                })
            }
        })
        .collect::<Result<Vec<f64>, FemError>>()?;
    let levels = meshes
        .iter()
        .map(|m| LevelSummary {
            elements: m.elements,
            unknowns: m.unknowns,
            omega: m.omega.clone(),
        })
        .collect();
    let finest = meshes.pop().ok_or(FemError::Numerical {
        what: "no mesh was solved",
    })?;
    Ok(Reference {
        rigid: finest.rigid,
        omega,
        uncertainty: rel,
        spring_used: finest.spring_used,
        levels,
        finest,
    })
}

/// Trial shifts for the next mesh: just above each eigenvalue of the last one (an upper
/// bound), and below it by a few times the last change.
fn seeds(meshes: &[MeshSolution]) -> Vec<f64> {
    let Some(last) = meshes.last() else {
        return Vec::new();
    };
    let prev = meshes.len().checked_sub(2).map(|i| &meshes[i]);
    let mut out = Vec::new();
    for (i, &l) in last.lambda.iter().enumerate() {
        out.push(l * (1.0 + 1e-12));
        let change = prev
            .and_then(|p| p.lambda.get(i))
            .map_or(0.05, |&p| ((p - l) / l).abs());
        let below = (0.5 * change).clamp(1e-13, 0.2);
        out.push(l * (1.0 - below));
    }
    out
}

/// Richardson extrapolation (error ∝ h⁴) of every eigenvalue over the last three meshes:
/// the extrapolated eigenvalue and the relative uncertainty of its frequency.
fn extrapolate(meshes: &[MeshSolution], exponent: i32) -> (Vec<f64>, Vec<f64>) {
    let gain = 2f64.powi(exponent);
    let n = meshes.len();
    if n == 2 {
        // Only two usable meshes: the finer one, good to twice the change.
        let (b, c) = (&meshes[0], &meshes[1]);
        let count = b.lambda.len().min(c.lambda.len());
        let lam = c.lambda[..count].to_vec();
        let unc = (0..count)
            .map(|i| {
                (b.lambda[i] - c.lambda[i]).abs() / c.lambda[i]
                    + 0.5 * c.rounding[i]
                    + c.floor
                    + ROUNDING
            })
            .collect();
        return (lam, unc);
    }
    let (a, b, c) = (&meshes[n - 3], &meshes[n - 2], &meshes[n - 1]);
    let count = a.lambda.len().min(b.lambda.len()).min(c.lambda.len());
    let mut lam = Vec::with_capacity(count);
    let mut unc = Vec::with_capacity(count);
    for i in 0..count {
        let (la, lb, lc) = (a.lambda[i], b.lambda[i], c.lambda[i]);
        let (d1, d2) = (la - lb, lb - lc);
        let r1 = lb + d1 / (gain - 1.0);
        let r2 = lc + d2 / (gain - 1.0);
        let ratio = d1 / d2;
        let (value, e) = if d2.abs() <= 1e-13 * lc.abs() && d1.abs() <= 1e-11 * lc.abs() {
            // Converged to rounding.
            (lc, d2.abs() + d1.abs() / gain)
        } else if (0.5 * gain..=2.0 * gain).contains(&ratio) {
            // The h^p regime: the extrapolation, good to the change between the last two.
            (r2, (r2 - r1).abs())
        } else if ratio > 2.0 * gain {
            // Converging faster than h^p (the leading term is vanishing): the last correction.
            (r2, (r2 - r1).abs() + d2.abs() / gain)
        } else if ratio > 1.0 {
            // Not yet in the h^p regime (the mesh does not resolve the mode's scale): the
            // geometric tail with the observed ratio, which the true one only exceeds.
            let tail = d2 / (ratio - 1.0);
            (lc - tail, 2.0 * tail.abs())
        } else {
            // Not converging monotonically: the finest mesh, with the last two changes.
            (lc, d1.abs() + d2.abs())
        };
        lam.push(value);
        // Relative in ω = √λ: half the relative change in λ.
        let round = a.rounding[i].max(b.rounding[i]).max(c.rounding[i]);
        unc.push(0.5 * (e / value.abs() + round) + c.floor + ROUNDING);
    }
    (lam, unc)
}
