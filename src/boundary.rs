//! Root conditions: which generalized coordinates survive (`docs/method.md` §"Root conditions").
//!
//! Each case and coupling is a linear map `q = T r` onto the free coordinates `r`; the solver
//! reduces `M_r = Tᵀ M T`, `K_r = Tᵀ K T`. The same conditions, written as constraints on the
//! root motion `(y(0), y'(0), φ(0))`, drive the exact solutions in [`crate::exact`].

use nalgebra::DMatrix;

use crate::assembly::Layout;
use crate::error::RigidMotion;
use crate::model::{Case, Coupling};
use crate::solve_error::SolveError;

/// Sweep angles whose sine is below this are treated as unswept where that changes which
/// coordinates exist (torsion-only symmetric, bending-only antisymmetric).
const UNSWEPT: f64 = 1e-12;

/// The map `q = T r` and the names of the free coordinates `r`.
#[derive(Debug, Clone)]
pub struct Reduction {
    /// `size(q) × size(r)`.
    t: DMatrix<f64>,
    /// Free coordinate names, in column order ("a0", "a1", "b0", ...).
    names: Vec<String>,
    /// The columns of `T` as sparse lists `(row, value)`: each has one or two entries.
    columns: Vec<Vec<(usize, f64)>>,
    /// The columns that touch only the rigid coordinates `a0`, `ā0`, `b0`, and the rigid
    /// motion each is (`docs/method.md` §"Rigid-body modes").
    rigid: Vec<(usize, RigidMotion)>,
}

impl Reduction {
    /// `T`, `size(q) × size(r)`.
    pub fn t(&self) -> &DMatrix<f64> {
        &self.t
    }

    /// Free coordinate names, in column order ("a0", "a1", "b0", ...).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of free coordinates.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The columns whose support lies in `{a0, ā0, b0}` (they carry no strain energy), with
    /// the rigid motion each is.
    pub fn rigid(&self) -> &[(usize, RigidMotion)] {
        &self.rigid
    }

    /// The columns of `T` as sparse lists `(row of q, value)`.
    pub fn columns(&self) -> &[Vec<(usize, f64)>] {
        &self.columns
    }

    /// `Tᵀ A T` for symmetric `A`, using the sparsity of `T` (O(r²) instead of O(n² r)).
    pub fn reduce(&self, a: &DMatrix<f64>) -> DMatrix<f64> {
        let r = self.columns.len();
        let mut out = DMatrix::zeros(r, r);
        for (j, cj) in self.columns.iter().enumerate() {
            for (i, ci) in self.columns.iter().enumerate().take(j + 1) {
                let mut v = 0.0;
                for &(p, tp) in ci {
                    for &(q, tq) in cj {
                        v += tp * a[(p, q)] * tq;
                    }
                }
                out[(i, j)] = v;
                out[(j, i)] = v;
            }
        }
        out
    }
}

/// Build `T` for a case and coupling (`docs/method.md` §"Root conditions", the table):
///
/// | case | constraint | free coordinates |
/// | --- | --- | --- |
/// | symmetric | `ā0 = −L tanΛ · b0` | a0, a1..aN, b0, b1..bM |
/// | antisymmetric | `a0 = 0`, `b0 = (tanΛ/L) ā0` | ā0, a1..aN, b1..bM |
/// | cantilever | `a0 = ā0 = b0 = 0` | a1..aN, b1..bM |
///
/// Bending only sets every b to 0 (so ā0 = 0 when symmetric, and when antisymmetric and swept,
/// since the root cannot roll without twisting); torsion only sets every a to 0 and, in the
/// symmetric case, is consistent only for Λ = 0.
pub fn reduction(
    layout: Layout,
    case: Case,
    coupling: Coupling,
    sweep: f64,
    semispan: f64,
) -> Result<Reduction, SolveError> {
    let tan = sweep.tan();
    let swept = sweep.sin().abs() > UNSWEPT;
    let mut cols: Vec<(String, Vec<(usize, f64)>)> = Vec::new();
    let bend = coupling.has_bending();
    let tors = coupling.has_torsion();
    if case == Case::Symmetric && coupling == Coupling::Torsion && swept {
        return Err(SolveError::NeedsUnswept { case, coupling });
    }
    // Rigid deflection coordinates.
    match case {
        Case::Symmetric if bend => cols.push(("a0".into(), vec![(Layout::A0, 1.0)])),
        Case::Antisymmetric if coupling == Coupling::Coupled => cols.push((
            "a0bar".into(),
            vec![(Layout::A0_BAR, 1.0), (layout.b0(), tan / semispan)],
        )),
        Case::Antisymmetric if coupling == Coupling::Bending && !swept => {
            cols.push(("a0bar".into(), vec![(Layout::A0_BAR, 1.0)]))
        }
        _ => {}
    }
    if bend {
        for n in 1..=layout.n_bending {
            cols.push((format!("a{n}"), vec![(layout.a(n), 1.0)]));
        }
    }
    if tors {
        if case == Case::Symmetric {
            let mut c = vec![(layout.b0(), 1.0)];
            if coupling == Coupling::Coupled {
                c.push((Layout::A0_BAR, -semispan * tan));
            }
            cols.push(("b0".into(), c));
        }
        for m in 1..=layout.n_torsion {
            cols.push((format!("b{m}"), vec![(layout.b(m), 1.0)]));
        }
    }
    if cols.is_empty() {
        return Err(SolveError::NoCoordinate {
            case,
            coupling,
            bending: layout.n_bending,
            torsion: layout.n_torsion,
        });
    }
    let mut t = DMatrix::zeros(layout.size(), cols.len());
    for (j, (_, entries)) in cols.iter().enumerate() {
        for &(i, v) in entries {
            t[(i, j)] = v;
        }
    }
    let rigid_rows = [Layout::A0, Layout::A0_BAR, layout.b0()];
    let rigid = cols
        .iter()
        .enumerate()
        .filter(|(_, (_, c))| c.iter().all(|(i, _)| rigid_rows.contains(i)))
        .map(|(j, (name, _))| {
            let motion = match name.as_str() {
                "a0" => RigidMotion::Heave,
                "a0bar" => RigidMotion::Roll,
                _ => RigidMotion::Pitch,
            };
            (j, motion)
        })
        .collect();
    let (names, columns) = cols.into_iter().unzip();
    Ok(Reduction {
        t,
        names,
        columns,
        rigid,
    })
}

/// The geometric root constraints of a case as rows over `(y(0), y'(0), φ(0))`, with `x`
/// derivatives: symmetric `Φ = y'(0) cosΛ + φ(0) sinΛ = 0`; antisymmetric `y(0) = 0` and
/// `θ = φ(0) cosΛ − y'(0) sinΛ = 0`; cantilever `y(0) = y'(0) = φ(0) = 0`
/// (`docs/method.md` §"Physical model" and §"Root conditions").
pub fn root_constraints(case: Case, sweep: f64) -> Vec<[f64; 3]> {
    let (s, c) = sweep.sin_cos();
    match case {
        Case::Symmetric => vec![[0.0, c, s]],
        Case::Antisymmetric => vec![[1.0, 0.0, 0.0], [0.0, -s, c]],
        Case::Cantilever => vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    }
}
