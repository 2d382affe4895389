//! The whole Ritz solution of one model under one analysis: basis → quadrature → assembly →
//! boundary reduction → eigenproblem → modes
//! (`docs/method.md` §"Ritz expansion" to §"Mode shapes"). [`Solver`] keeps the sampled basis
//! between solves so an edit that leaves the station positions and term counts alone
//! re-samples nothing.

pub use crate::solve_error::SolveError;

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};

use crate::assembly::{
    Layout, Sampled, System, WingMatrices, carriers, complete, has_stated_zeros,
};
use crate::basis::{Basis, Enrichment};
use crate::boundary::{Reduction, reduction};
use crate::determinant::{self, Method, Sweep};
use crate::eigen::{Pencil, Structure};
use crate::error::Quantity;
use crate::model::{
    BasisKind, Case, Coupling, Field, Model, Setting, check_mode_count, check_sweep_points,
};
use crate::model::{FieldError, Rule, Value};
use crate::quadrature::{SpanPanel, SpanRule, table_breaks};
use crate::shapes::{self, Shape};

/// Default number of cantilever functions per field when a model does not say.
pub const DEFAULT_MODES: usize = 8;
/// Default number of determinant sweep points.
pub const DEFAULT_SWEEP_POINTS: usize = 800;
/// The automatic sweep shows this many elastic roots, with a margin above the last one.
const AUTO_SWEEP_ROOTS: usize = 5;
const AUTO_SWEEP_MARGIN: f64 = 1.25;

/// What to solve: root case, coupling, the number of cantilever functions and the basis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Analysis {
    pub case: Case,
    pub coupling: Coupling,
    /// N, cantilever bending functions.
    pub bending_modes: usize,
    /// M, cantilever torsion functions.
    pub torsion_modes: usize,
    /// The cantilever functions alone, or enriched at point masses and steps.
    pub basis: BasisKind,
}

/// The basis a model gets when it does not say: enriched wherever it has point masses (inside
/// the span) or steps of EI or GJ, else the paper's cantilever functions.
pub fn default_basis(model: &Model) -> BasisKind {
    if Enrichment::has_masses_or_steps(model) {
        BasisKind::Enriched
    } else {
        BasisKind::Cantilever
    }
}

impl Analysis {
    /// The model's stored defaults, or symmetric, coupled, N = M = 8, with
    /// [`default_basis`].
    pub fn from_model(model: &Model) -> Analysis {
        let a = &model.analysis;
        Analysis {
            case: a.case.unwrap_or_default(),
            coupling: a.coupling.unwrap_or_default(),
            bending_modes: a.bending_modes.unwrap_or(DEFAULT_MODES),
            torsion_modes: a.torsion_modes.unwrap_or(DEFAULT_MODES),
            basis: a.basis.unwrap_or_else(|| default_basis(model)),
        }
    }

    /// The term counts within the basis limit (`bending_modes`, `torsion_modes`).
    pub fn check(&self) -> Result<(), FieldError> {
        check_mode_count(Field::Setting(Setting::BendingModes), self.bending_modes)?;
        check_mode_count(Field::Setting(Setting::TorsionModes), self.torsion_modes)
    }
}

/// Sweep settings resolved from the model and the command line.
pub fn sweep_points(model: &Model, override_points: Option<usize>) -> Result<usize, FieldError> {
    let p = override_points
        .or(model.analysis.sweep_points)
        .unwrap_or(DEFAULT_SWEEP_POINTS);
    check_sweep_points(Field::Setting(Setting::SweepPoints), p)?;
    Ok(p)
}

/// One natural mode.
#[derive(Debug, Clone)]
pub struct Mode {
    /// 1-based, ascending in frequency (rigid modes first).
    pub n: usize,
    /// Circular frequency, rad/s (0 for rigid-body modes).
    pub omega: f64,
    pub rigid: bool,
    /// Full generalized coordinates `q = T r`, mass-normalized (`qᵀ M q = 1`).
    pub q: DVector<f64>,
    /// Share of bending in the wing's strain energy (kinetic energy for rigid modes), 0..1.
    pub bending_fraction: f64,
}

impl Mode {
    /// The frequency in Hz.
    pub fn hz(&self) -> f64 {
        crate::units::hz(self.omega)
    }

    /// "bending" or "torsion", whichever dominates.
    pub fn content(&self) -> &'static str {
        if self.bending_fraction >= 0.5 {
            "bending"
        } else {
            "torsion"
        }
    }
}

/// Something a solve did that its reader should know (the text is in [`crate::report`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Warning {
    /// The model has a suspension spring, but it acts in the symmetric case only
    /// (`docs/method.md` §"Physical model"): it was not used in this case.
    SpringUnused { case: Case },
    /// The spring acts on `y(0) + (eα/cosΛ) φ(0)`, which the kept coordinates do not move
    /// (torsion only with the spring on the elastic axis): it was not used.
    SpringNotMoved { coupling: Coupling },
    /// Roots at the top of the spectrum lie beyond what double precision resolves next to the
    /// lowest: they were left out (`docs/method.md` §"Dependent functions").
    Trimmed { modes: usize },
    /// Functions nearly dependent on the others (to 1e-5 in energy) were left out.
    DependentDropped { functions: usize },
    /// Point masses beyond the heaviest [`crate::basis::enrichment::MAX_ENRICHED_MASSES`] are
    /// in the mass matrix but have no functions of their own.
    UnenrichedMasses { count: usize },
}

/// Everything one solve produced.
#[derive(Debug, Clone)]
pub struct Solution {
    analysis: Analysis,
    basis: Arc<Basis>,
    sampled: Arc<Sampled>,
    system: System,
    reduction: Reduction,
    pencil: Pencil,
    modes: Vec<Mode>,
    warnings: Vec<Warning>,
    spring_used: bool,
}

impl Solution {
    /// Every mode, ascending in frequency (rigid-body modes first).
    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    /// The analysis that was solved.
    pub fn analysis(&self) -> &Analysis {
        &self.analysis
    }

    /// The functions of the expansion.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    /// The functions of the expansion, shared (a cache keyed on the basis compares these).
    pub fn basis_arc(&self) -> &Arc<Basis> {
        &self.basis
    }

    /// The basis sampled at the quadrature points the matrices were assembled on.
    pub fn sampled(&self) -> &Sampled {
        &self.sampled
    }

    /// The full matrices `M`, `K` over `q`.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// The root conditions' map `q = T r` and the free coordinates' names.
    pub fn reduction(&self) -> &Reduction {
        &self.reduction
    }

    /// The reduced pencil `(M_r, K_r)` the frequencies and the determinant come from.
    pub fn pencil(&self) -> &Pencil {
        &self.pencil
    }

    pub fn layout(&self) -> Layout {
        self.system.layout()
    }

    /// Elastic modes only.
    pub fn elastic(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| !m.rigid)
    }

    /// A sweep upper end that shows the first few elastic roots: 1.25 × the fifth elastic
    /// frequency (or the highest, when there are fewer).
    pub fn auto_omega_max(&self) -> f64 {
        let el: Vec<f64> = self.elastic().map(|m| m.omega).collect();
        match el.get(AUTO_SWEEP_ROOTS - 1).or(el.last()) {
            Some(&w) if w > 0.0 => AUTO_SWEEP_MARGIN * w,
            _ => 1.0,
        }
    }

    /// The sweep's upper end: the override (command line), else the model's `omega_max`, else
    /// [`Self::auto_omega_max`].
    pub fn omega_max(&self, model: &Model, override_omega: Option<f64>) -> Result<f64, FieldError> {
        match override_omega.or(model.analysis.omega_max) {
            Some(w) if w.is_finite() && w > 0.0 && (1e-150..=1e150).contains(&w) => Ok(w),
            Some(w) if w.is_finite() && w > 0.0 => Err(FieldError::new(
                Field::Setting(Setting::OmegaMax),
                Rule::SquareInRange,
                Some(Value::Real(w)),
            )),
            Some(w) => Err(FieldError::new(
                Field::Setting(Setting::OmegaMax),
                Rule::FinitePositive,
                Some(Value::Real(w)),
            )),
            None => Ok(self.auto_omega_max()),
        }
    }

    /// The determinant sweep of this solution; a value that is not finite (a sweep range
    /// whose numbers overflow) is refused.
    pub fn sweep(
        &self,
        omega_max: f64,
        points: usize,
        method: Method,
    ) -> Result<Sweep, SolveError> {
        let sw = determinant::sweep(&self.pencil, omega_max, points, method);
        let finite = |d: &determinant::SignedLog| d.sign == 0.0 || d.log10.is_finite();
        if !sw.det.iter().all(finite) || !sw.roots.iter().all(|w| w.is_finite()) {
            return Err(SolveError::NotFinite(Quantity::Determinant));
        }
        Ok(sw)
    }

    /// What the reader should know about this solve (an unused spring).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Whether the suspension spring acts in this analysis.
    pub fn spring_used(&self) -> bool {
        self.spring_used
    }

    /// The number of rigid-body modes, from the structure of the root conditions.
    pub fn rigid_count(&self) -> usize {
        self.pencil.rigid()
    }

    /// The shape of mode `i` (0-based) at `points` equally spaced stations.
    pub fn shape(&self, i: usize, points: usize) -> Shape {
        shapes::mode_shape(&self.basis, self.layout(), &self.modes[i].q, points)
    }

    /// The shape of mode `i` (0-based) at the stations `xs`.
    pub fn shape_at(&self, i: usize, xs: &[f64]) -> Shape {
        shapes::shape_at(&self.basis, self.layout(), &self.modes[i].q, xs)
    }

    /// Infinite roots dropped because the mass matrix was singular.
    pub fn infinite_roots(&self) -> usize {
        self.pencil.infinite()
    }
}

/// Solves models, reusing the basis and its samples while they still fit: the basis while
/// its kind, term counts and enrichment (point-mass positions, steps, EI and GJ) are the same,
/// the samples while the basis and the quadrature panels are.
#[derive(Default)]
pub struct Solver {
    basis: Option<Arc<Basis>>,
    sampled: Option<(Arc<Basis>, Arc<Sampled>)>,
    frozen: bool,
    /// The wing's integrals of the last solve, updated in place by the next.
    wing: Option<WingMatrices>,
    /// Whether the last solve updated the wing's integrals in place.
    incremental: bool,
}

impl Solver {
    pub fn new() -> Solver {
        Solver::default()
    }

    /// Keep the basis of the last solve while its kind and term counts stay, even when the
    /// enrichment would change (an edit of EI, GJ or a point mass's position): the frequencies
    /// are then those of a fixed Ritz basis, as the finite-difference checks of the
    /// sensitivities need (`docs/method.md` §"Sensitivities").
    pub fn set_frozen(&mut self, frozen: bool) {
        self.frozen = frozen;
    }

    fn basis(&mut self, model: &Model, a: &Analysis) -> Arc<Basis> {
        let (n, m) = (a.bending_modes, a.torsion_modes);
        let enrichment = match a.basis {
            BasisKind::Enriched => Enrichment::of(model),
            BasisKind::Cantilever => Enrichment::default(),
        };
        if let Some(b) = &self.basis
            && b.kind() == a.basis
            && b.cantilever_counts() == (n, m)
            && (self.frozen || *b.enrichment() == enrichment)
        {
            return b.clone();
        }
        let b = Arc::new(match a.basis {
            BasisKind::Enriched => Basis::enriched_like(n, m, &enrichment, self.basis.as_deref()),
            BasisKind::Cantilever => Basis::cantilever(n, m),
        });
        self.basis = Some(b.clone());
        b
    }

    fn sampled(&mut self, basis: &Arc<Basis>, model: &Model) -> Arc<Sampled> {
        let k = basis.max_wavenumber();
        let breaks = table_breaks(&model.table());
        let panels: Vec<SpanPanel> = match basis.kind() {
            BasisKind::Enriched => {
                let e = basis.enrichment();
                let (ei, gj) = (e.ei_nodes(), e.gj_nodes());
                SpanRule::plan(&breaks, &e.breakpoints(), &[&ei, &gj], k)
            }
            BasisKind::Cantilever => SpanRule::plan(&breaks, &[], &[], k),
        };
        if let Some((b, s)) = &self.sampled
            && s.rule().fits(&panels)
        {
            if Arc::ptr_eq(b, basis) {
                return s.clone();
            }
            // The same cantilever functions on the same panels: only the static responses
            // were reshaped (an edit of EI or GJ).
            if b.kind() == basis.kind() && b.cantilever_counts() == basis.cantilever_counts() {
                let s = Arc::new(Sampled::reusing(s, basis));
                self.sampled = Some((basis.clone(), s.clone()));
                return s;
            }
        }
        let s = Arc::new(Sampled::new(basis, SpanRule::from_panels(panels)));
        self.sampled = Some((basis.clone(), s.clone()));
        s
    }

    /// `M` and `K`, the wing's integrals updated in place where only station values changed
    /// since the last solve (`docs/method.md` §"Incremental assembly").
    fn assemble(
        &mut self,
        model: &Model,
        basis: &Basis,
        sampled: &Arc<Sampled>,
        case: Case,
    ) -> System {
        let wing = match &mut self.wing {
            Some(w) => {
                self.incremental = w.update(model, sampled);
                w
            }
            None => {
                self.incremental = false;
                self.wing.insert(WingMatrices::new(model, sampled))
            }
        };
        let (m, k) = wing.matrices();
        complete(model, basis, sampled.layout(), m.clone(), k.clone(), case)
    }

    /// Whether the last solve updated the wing's integrals in place (an edit of station values
    /// on unchanged samples) rather than assembling them afresh.
    pub fn last_incremental(&self) -> bool {
        self.incremental
    }

    /// Solve a (validated) model.
    pub fn solve(&mut self, model: &Model, analysis: &Analysis) -> Result<Solution, SolveError> {
        analysis.check().map_err(SolveError::Settings)?;
        let basis = self.basis(model, analysis);
        let sampled = self.sampled(&basis, model);
        let system = self.assemble(model, &basis, &sampled, analysis.case);
        let red = reduction(
            system.layout(),
            analysis.case,
            analysis.coupling,
            model.sweep(),
            model.semispan,
        )?;
        let (spring, warnings) = spring_on_rigid(model, analysis, &red, system.layout());
        let structure = Structure {
            rigid: red.rigid().to_vec(),
            spring_used: spring.is_some(),
            spring,
            carriers: has_stated_zeros(model).then(|| carriers(model, &basis, &sampled) * red.t()),
            basis: analysis.basis,
            bending: basis.n_bending(),
            torsion: basis.n_torsion(),
        };
        let pencil = Pencil::new(red.reduce(system.m()), red.reduce(system.k()), &structure)?;
        let eig = pencil.eigen()?;
        let mut warnings = warnings;
        if pencil.dropped() > 0 {
            warnings.push(Warning::DependentDropped {
                functions: pencil.dropped(),
            });
        }
        if eig.trimmed > 0 {
            warnings.push(Warning::Trimmed { modes: eig.trimmed });
        }
        if basis.enrichment().unenriched_masses > 0 {
            warnings.push(Warning::UnenrichedMasses {
                count: basis.enrichment().unenriched_masses,
            });
        }
        let tips = shapes::tip_rows(&basis, system.layout());
        let q_all = red.t() * &eig.vectors;
        let fractions = bending_fractions(&system, &q_all, &eig.rigid);
        let modes = eig
            .omega2
            .iter()
            .enumerate()
            .map(|(i, &w2)| Mode {
                n: i + 1,
                omega: w2.sqrt(),
                rigid: eig.rigid[i],
                q: shapes::fix_sign(
                    &basis,
                    system.layout(),
                    &tips,
                    q_all.column(i).into_owned(),
                    fractions[i],
                ),
                bending_fraction: fractions[i],
            })
            .collect();
        Ok(Solution {
            analysis: *analysis,
            basis,
            sampled,
            system,
            reduction: red,
            pencil,
            modes,
            warnings,
            spring_used: structure.spring_used,
        })
    }
}

/// The spring's functional `g = a0 + (eα/cosΛ) b0` on the rigid reduced coordinates, when the
/// spring acts (symmetric case, and the kept coordinates move `g`), and the warnings for a
/// spring that does not.
fn spring_on_rigid(
    model: &Model,
    a: &Analysis,
    red: &Reduction,
    layout: Layout,
) -> (Option<Vec<f64>>, Vec<Warning>) {
    let sp = &model.suspension;
    if sp.stiffness == 0.0 {
        return (None, Vec::new());
    }
    if a.case != Case::Symmetric {
        return (None, vec![Warning::SpringUnused { case: a.case }]);
    }
    let g = [(Layout::A0, 1.0), (layout.b0(), sp.e / model.sweep().cos())];
    let c: Vec<f64> = red
        .rigid()
        .iter()
        .map(|&(j, _)| {
            red.columns()[j]
                .iter()
                .map(|&(p, t)| {
                    g.iter()
                        .filter(|(q, _)| *q == p)
                        .map(|(_, v)| t * v)
                        .sum::<f64>()
                })
                .sum()
        })
        .collect();
    if c.iter().all(|&v| v == 0.0) {
        return (
            None,
            vec![Warning::SpringNotMoved {
                coupling: a.coupling,
            }],
        );
    }
    (Some(c), Vec::new())
}

/// Solve once without keeping a cache.
pub fn solve(model: &Model, analysis: &Analysis) -> Result<Solution, SolveError> {
    Solver::new().solve(model, analysis)
}

/// Share of bending in the wing strain energy `½∫EI y''²` vs `½∫GJ φ'²` for every mode (the
/// columns of `q`); the rigid coordinates carry no strain (and the spring, which acts on a0 and
/// b0 only, is left out). Rigid-body modes use the kinetic energy of the deflection and twist
/// blocks instead.
fn bending_fractions(sys: &System, q: &DMatrix<f64>, rigid: &[bool]) -> Vec<f64> {
    let l = sys.layout();
    let (nd, nt) = (l.n_deflection(), l.n_twist());
    // Per-column quadratic forms qᵀ A q over one diagonal block.
    let energy = |a: &DMatrix<f64>, start: usize, len: usize| -> Vec<f64> {
        let qb = q.rows(start, len);
        let aq = a.view((start, start), (len, len)) * qb;
        (0..q.ncols())
            .map(|j| qb.column(j).dot(&aq.column(j)))
            .collect()
    };
    let ub = energy(sys.k(), 2, nd - 2);
    let ut = energy(sys.k(), nd + 1, nt - 1);
    let kinetic = rigid
        .iter()
        .any(|&r| r)
        .then(|| (energy(sys.m(), 0, nd), energy(sys.m(), nd, nt)));
    (0..q.ncols())
        .map(|j| {
            let (b, t) = match &kinetic {
                Some((tb, tt)) if rigid[j] => (tb[j], tt[j]),
                _ => (ub[j], ut[j]),
            };
            if b + t > 0.0 { b / (b + t) } else { 0.5 }
        })
        .collect()
}
