//! The generalized symmetric eigenproblem `K_r r = ω² M_r r`: `docs/method.md` §"Rigid-body modes",
//! `docs/method.md` §"Flexibility form" and `docs/method.md` §"Massless directions".
//!
//! 1. **Rigid modes from the structure.** The reduced coordinates whose columns of the root map
//!    touch only `a0`, `ā0` and `b0` carry no strain energy: `K_r` is exactly zero on them
//!    (the second derivatives of 1 and ξ and the first derivative of 1 are exactly 0.0), except
//!    for the suspension spring, which within their span is `α c cᵀ`. So the rigid subspace `R`
//!    is their whole span without a spring, and the orthogonal complement of `c` in it with one.
//!    The rest — elastic columns, and a spring-held rigid direction — is `E0`. Then
//!    `K_e = E0ᵀ K_r E0` exactly (`K_r R = 0`), and the elastic mass is the Schur complement
//!    `M_e = M_EE − M_ER M_RR⁻¹ M_RE`, the mass of the `M`-orthogonal complement of `R`; an
//!    elastic mode is `r = (E0 − R M_RR⁻¹ M_RE) x`. No eigenvalue threshold decides "rigid".
//! 2. **Flexibility form.** `K_e`, scaled to a unit diagonal, is factored `K_e = L Lᵀ`, and the
//!    symmetric eigenproblem of `A = L⁻¹ M_e L⁻ᵀ` gives `μ = 1/ω²`: the low frequencies are its
//!    dominant eigenvalues and keep full relative accuracy however stiff the wing is.
//! 3. **Massless directions** only where the model states zeros: then the null space of `M_e`
//!    is found from the mass-carrier functionals (`crate::assembly::carriers`), which do not
//!    depend on the mass magnitudes, and condensed out statically — in the coordinates of `A`
//!    that is the orthogonal complement of `Lᵀ Z`, exact — leaving infinite roots, counted.

use nalgebra::{Cholesky, DMatrix, DVector, QR, SVD, SymmetricEigen};

use crate::error::{Quantity, RigidMotion};
use crate::model::BasisKind;
use crate::solve_error::SolveError;

/// Singular values of the column-normalized carrier matrix below this fraction of the largest
/// mark its null space: a geometric threshold (the rows are basis values at mass points, the
/// columns unit vectors), not a ratio of masses. Exactly dependent rows leave rounding, about
/// 1e-16; distinct mass points leave O(distance) or more.
const MASSLESS_RANK: f64 = 1e-10;
/// A pivot of the unit-diagonal `K + σM` below this marks a function dependent on the others.
const DEPENDENT: f64 = 1e-10;
/// Roots whose `ν` is below this many times `ε ν_max` are known to worse than 6 % and are left
/// out: the top of the spectrum, more than 4e7 times the first root in frequency.
const TRIM: f64 = 16.0;
/// Sweep limit of nalgebra's symmetric QR iteration; it converges in a few sweeps per
/// eigenvalue, so this only stops a pathological input.
const EIGEN_MAX_ITER: usize = 10_000;

/// A linear combination of reduced coordinates, `(index, coefficient)`.
type Col = Vec<(usize, f64)>;

/// What the structure of the model says about the reduced pencil, beyond its numbers.
#[derive(Debug, Clone)]
pub struct Structure {
    /// Reduced coordinates whose root-map column touches only `a0`, `ā0`, `b0`, and the rigid
    /// motion each is.
    pub rigid: Vec<(usize, RigidMotion)>,
    /// The spring's functional over the rigid coordinates (same order) when a spring acts.
    pub spring: Option<Vec<f64>>,
    /// Whether a spring acts (`spring` is `Some`).
    pub spring_used: bool,
    /// Mass-carrier functionals over the reduced coordinates (rows), when the model states
    /// zeros of mass; `None` when every station interval carries mass in deflection and twist.
    pub carriers: Option<DMatrix<f64>>,
    /// For messages: the basis and its function counts.
    pub basis: BasisKind,
    pub bending: usize,
    pub torsion: usize,
}

impl Structure {
    /// The structure of a reduction without a spring, for a model that states no zero of mass
    /// (a pencil built by hand from a basis and a reduction).
    pub fn plain(red: &crate::boundary::Reduction, basis: &crate::basis::Basis) -> Structure {
        Structure {
            rigid: red.rigid().to_vec(),
            spring: None,
            spring_used: false,
            carriers: None,
            basis: basis.kind(),
            bending: basis.n_bending(),
            torsion: basis.n_torsion(),
        }
    }
}

/// `out[i][j] = Σ_p Σ_q left_i[p] a[p, q] right_j[q]` for sparse columns.
fn congruence(a: &DMatrix<f64>, left: &[Col], right: &[Col]) -> DMatrix<f64> {
    DMatrix::from_fn(left.len(), right.len(), |i, j| {
        let mut v = 0.0;
        for &(p, lp) in &left[i] {
            for &(q, rq) in &right[j] {
                v += lp * a[(p, q)] * rq;
            }
        }
        v
    })
}

/// `Σ_j cols_j ⊗ x.row(j)`: the dense `n × c` matrix whose rows are combined by the sparse
/// columns (`out[p, :] += coef · x[j, :]` for `(p, coef)` in `cols[j]`).
fn expand(cols: &[Col], x: &DMatrix<f64>, n: usize) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(n, x.ncols());
    for (j, c) in cols.iter().enumerate() {
        for &(p, coef) in c {
            for k in 0..x.ncols() {
                out[(p, k)] += coef * x[(j, k)];
            }
        }
    }
    out
}

fn symmetrize(a: DMatrix<f64>) -> DMatrix<f64> {
    (&a + a.transpose()) * 0.5
}

fn all_finite(a: &DMatrix<f64>) -> bool {
    a.iter().all(|v| v.is_finite())
}

/// The full orthogonal factor `Q` of a Householder QR of `a` (`n × k`, `k ≤ n`): its first `k`
/// columns span the columns of `a` (when they are independent), the rest the complement.
fn full_q(a: DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let qr = QR::new(a);
    let mut qt = DMatrix::identity(n, n);
    qr.q_tr_mul(&mut qt);
    qt.transpose()
}

/// The orthonormal complement (columns) of the span of the `k` independent columns of `a`.
fn complement(a: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, k) = a.shape();
    if k == 0 {
        return DMatrix::identity(n, n);
    }
    full_q(a.clone()).columns(k, n - k).into_owned()
}

/// Right null space of `f` (columns of the result), with columns normalized first so that the
/// threshold [`MASSLESS_RANK`] is relative and free of the coordinates' units.
fn null_space(f: &DMatrix<f64>) -> DMatrix<f64> {
    let (rows, cols) = f.shape();
    // A column far smaller than the largest (a function that nearly vanishes at every mass
    // point, as a combination orthogonalized against the others can) is kept as it is rather
    // than blown up to unit length: dividing by its tiny norm would amplify rounding in the
    // null vectors by as much (1e15 on a stick model).
    let biggest = (0..cols)
        .map(|j| f.column(j).norm())
        .filter(|n| n.is_finite())
        .fold(0.0, f64::max);
    let floor = MASSLESS_RANK * biggest;
    let norms: Vec<f64> = (0..cols)
        .map(|j| f.column(j).norm())
        .map(|n| {
            if n.is_finite() && n > floor && n > 0.0 {
                n
            } else if floor > 0.0 {
                floor
            } else {
                1.0
            }
        })
        .collect();
    let mut g = f.clone();
    for (j, &n) in norms.iter().enumerate() {
        g.column_mut(j).unscale_mut(n);
    }
    // A square matrix with the same singular values and right vectors: the R of a QR when
    // there are more rows than columns, zero rows added when there are fewer.
    let sq = if rows >= cols {
        QR::new(g).r()
    } else {
        let mut s = DMatrix::zeros(cols, cols);
        s.rows_mut(0, rows).copy_from(&g);
        s
    };
    let svd = SVD::new(sq, false, true);
    let Some(v_t) = svd.v_t else {
        return DMatrix::identity(cols, cols);
    };
    let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    let null: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| smax == 0.0 || svd.singular_values[i] <= MASSLESS_RANK * smax)
        .collect();
    let mut out = DMatrix::zeros(cols, null.len());
    for (c, &i) in null.iter().enumerate() {
        for j in 0..cols {
            out[(j, c)] = v_t[(i, j)] / norms[j];
        }
    }
    out
}

/// The column rank of `f` by the same geometric threshold (for the rigid motions).
fn full_column_rank(f: &DMatrix<f64>) -> bool {
    null_space(f).ncols() == 0
}

/// The elastic pencil in flexibility form, with the rigid-body modes and everything the
/// determinant routes need.
#[derive(Debug, Clone)]
pub struct Pencil {
    /// Number of reduced coordinates `r`.
    n_r: usize,
    /// Rigid-body modes over `r`, `M_r`-orthonormal (columns).
    rigid_vectors: DMatrix<f64>,
    /// `A_c = Qᵀ L⁻¹ M_e L⁻ᵀ Q` (symmetric): eigenvalues `μ = 1/ω²` of the finite elastic roots.
    flex: DMatrix<f64>,
    /// `r = to_r · u / √μ` for an eigenvector `u` of `flex`.
    to_r: DMatrix<f64>,
    /// The condensed elastic pencil in scaled coordinates, for the LU route:
    /// `det(M − K/ω²)/det(M) = Π (1 − ω_i²/ω²)`.
    m: DMatrix<f64>,
    k: DMatrix<f64>,
    ln_det_m: f64,
    /// Infinite roots (massless directions) condensed out.
    infinite: usize,
    /// The shift σ of the factorization `K + σM = L Lᵀ` (0 without a spring): `flex` has the
    /// eigenvalues `ν = 1/(ω² + σ)`.
    sigma: f64,
    /// Nearly dependent functions left out.
    dropped: usize,
    /// `x = to_x u` in the scaled coordinates of `m`/`k` before condensation, with `k_x`, `m_x`
    /// there, for Rayleigh quotients of the roots below σ.
    to_x: DMatrix<f64>,
    k_x: DMatrix<f64>,
    m_x: DMatrix<f64>,
}

/// Eigenvalues in ascending order with their vectors (columns, over the reduced coordinates `r`,
/// normalized to `rᵀ M_r r = 1`); rigid-body modes first, with ω² = 0 exactly.
#[derive(Debug, Clone)]
pub struct Eigen {
    pub omega2: Vec<f64>,
    pub vectors: DMatrix<f64>,
    pub rigid: Vec<bool>,
    /// Roots at the top of the spectrum left out: beyond what double precision resolves next to
    /// the lowest.
    pub trimmed: usize,
}

/// Name the massless rigid motion among the columns of `fr` (carriers on the rigid basis).
fn massless_motion(fr: &DMatrix<f64>, names: &[RigidMotion]) -> RigidMotion {
    if names.len() == 1 {
        return names[0];
    }
    for (j, &n) in names.iter().enumerate() {
        if fr.column(j).iter().all(|&v| v == 0.0) {
            return n;
        }
    }
    RigidMotion::HeaveAndPitch
}

impl Pencil {
    /// Split off the rigid modes, form the elastic pencil, condense massless directions and
    /// factor the flexibility form (see the module documentation).
    pub fn new(m_r: DMatrix<f64>, k_r: DMatrix<f64>, s: &Structure) -> Result<Pencil, SolveError> {
        let n = m_r.nrows();
        if !all_finite(&m_r) {
            return Err(SolveError::NotFinite(Quantity::MassMatrix));
        }
        if !all_finite(&k_r) {
            return Err(SolveError::NotFinite(Quantity::StiffnessMatrix));
        }
        // The rigid span, rotated so that R comes first; E0 is everything else.
        let rigid_idx: Vec<usize> = s.rigid.iter().map(|r| r.0).collect();
        let mut r_cols: Vec<Col> = Vec::new();
        let mut r_names: Vec<RigidMotion> = Vec::new();
        let mut e_cols: Vec<Col> = Vec::new();
        match (&s.spring, rigid_idx.as_slice()) {
            (Some(c), &[i0, i1]) => {
                let norm = c[0].hypot(c[1]);
                let (a, b) = (c[0] / norm, c[1] / norm);
                r_cols.push(vec![(i0, -b), (i1, a)]);
                r_names.push(RigidMotion::FreeOfSpring);
                e_cols.push(vec![(i0, a), (i1, b)]);
            }
            (Some(_), &[i0]) => e_cols.push(vec![(i0, 1.0)]),
            _ => {
                for &(i, name) in &s.rigid {
                    r_cols.push(vec![(i, 1.0)]);
                    r_names.push(name);
                }
            }
        }
        e_cols.extend(
            (0..n)
                .filter(|i| !rigid_idx.contains(i))
                .map(|i| vec![(i, 1.0)]),
        );
        let n_rigid = r_cols.len();

        // Every rigid motion must carry mass: geometrically (carriers) where the model states
        // zeros, and the factorization of M_RR in any case.
        if let Some(f) = &s.carriers
            && n_rigid > 0
        {
            let fr = expand_rows(f, &r_cols);
            if !full_column_rank(&fr) {
                return Err(SolveError::MasslessRigidMotion {
                    motion: massless_motion(&fr, &r_names),
                });
            }
        }
        // The spring-held direction (first of E0 when a spring acts) can be nearly rigid: then
        // the factorization is shifted by an elastic stiffness-to-mass ratio σ, so that its
        // tiny stiffness does not become a huge flexibility. Without a spring σ = 0: the plain
        // flexibility form. (`docs/method.md` §"Suspension spring".)
        let k_full = symmetrize(congruence(&k_r, &e_cols, &e_cols));
        let m_full = congruence(&m_r, &e_cols, &e_cols);
        let sigma = if s.spring_used {
            shift(&k_full, &m_full, 1)
        } else {
            0.0
        };
        // Nearly dependent functions are left out before anything is factored.
        let keep = independent(&k_full, &m_full, sigma)?;
        let dropped = e_cols.len() - keep.len();
        let e_cols: Vec<Col> = keep.iter().map(|&i| e_cols[i].clone()).collect();
        let k_e = select(&k_full, &keep);
        let m_ee = select(&m_full, &keep);
        let m_rr = congruence(&m_r, &r_cols, &r_cols);
        let m_re = congruence(&m_r, &r_cols, &e_cols);
        let (rigid_vectors, g) = if n_rigid == 0 {
            (DMatrix::zeros(n, 0), DMatrix::zeros(0, e_cols.len()))
        } else {
            let named = |m: &DMatrix<f64>| {
                let zero: Vec<RigidMotion> = (0..n_rigid)
                    .filter(|&i| m[(i, i)] <= 0.0)
                    .map(|i| r_names[i])
                    .collect();
                zero.first().copied().unwrap_or(if n_rigid == 1 {
                    r_names[0]
                } else {
                    RigidMotion::HeaveAndPitch
                })
            };
            let chol = Cholesky::new(m_rr.clone()).ok_or(SolveError::MasslessRigidMotion {
                motion: named(&m_rr),
            })?;
            let g = chol.solve(&m_re);
            // Rigid modes: the rigid columns made M-orthonormal in their order (heave, then
            // pitch less its heave part), z = L_RR⁻ᵀ: a canonical basis of the subspace.
            let l_rr = chol.l();
            let z = l_rr
                .transpose()
                .solve_upper_triangular(&DMatrix::identity(n_rigid, n_rigid))
                .ok_or(SolveError::MasslessRigidMotion {
                    motion: named(&m_rr),
                })?;
            (expand(&r_cols, &z, n), g)
        };
        let m_e = symmetrize(&m_ee - m_re.transpose() * &g);
        let ne = e_cols.len();
        // A unit diagonal of K + σM.
        let mut d = Vec::with_capacity(ne);
        for i in 0..ne {
            let kd = k_e[(i, i)] + sigma * m_e[(i, i)].max(0.0);
            if !kd.is_finite() {
                return Err(SolveError::NotFinite(Quantity::StiffnessMatrix));
            }
            if kd <= 0.0 {
                return Err(dependent_of(s));
            }
            d.push(1.0 / kd.sqrt());
        }
        let k_s = DMatrix::from_fn(ne, ne, |i, j| d[i] * k_e[(i, j)] * d[j]);
        let m_s = DMatrix::from_fn(ne, ne, |i, j| d[i] * m_e[(i, j)] * d[j]);
        if !all_finite(&m_s) {
            return Err(SolveError::NotFinite(Quantity::MassMatrix));
        }
        let l = Cholesky::new(&k_s + &m_s * sigma)
            .ok_or_else(|| dependent_of(s))?
            .l();

        // Massless directions (only where the model states zeros), in scaled coordinates.
        let z_s = match &s.carriers {
            Some(f) if ne > 0 => {
                let null = null_space(f);
                // E0ᵀ N, then x_s = D⁻¹ x.
                let mut z = DMatrix::zeros(ne, null.ncols());
                for (j, c) in e_cols.iter().enumerate() {
                    for &(p, coef) in c {
                        for k in 0..null.ncols() {
                            z[(j, k)] += coef * null[(p, k)] / d[j];
                        }
                    }
                }
                if z.ncols() > 0 {
                    // Orthonormal columns (the rigid part of N, if any, is dropped by E0ᵀ).
                    full_q(z.clone()).columns(0, z.ncols()).into_owned()
                } else {
                    z
                }
            }
            _ => DMatrix::zeros(ne, 0),
        };
        let infinite = z_s.ncols();
        if ne - infinite == 0 && n_rigid == 0 {
            return Err(SolveError::NoMass);
        }
        // A = L⁻¹ M_s L⁻ᵀ, restricted to the complement of Lᵀ Z (the static condensation).
        let x = l
            .solve_lower_triangular(&m_s)
            .ok_or_else(|| dependent_of(s))?;
        let a = symmetrize(
            l.solve_lower_triangular(&x.transpose())
                .ok_or_else(|| dependent_of(s))?,
        );
        let q = complement(&(l.transpose() * &z_s));
        let flex = symmetrize(q.transpose() * &a * &q);
        if !all_finite(&flex) {
            return Err(SolveError::NotFinite(Quantity::Flexibility));
        }
        // r = (E0 − R G) D L⁻ᵀ Q u.
        let b = l
            .tr_solve_lower_triangular(&q)
            .ok_or_else(|| dependent_of(s))?;
        let db = DMatrix::from_fn(ne, b.ncols(), |i, j| d[i] * b[(i, j)]);
        let b = if sigma > 0.0 { b } else { DMatrix::zeros(0, 0) };
        let to_r = expand(&e_cols, &db, n) - expand(&r_cols, &(&g * &db), n);
        // The condensed pencil for the LU route, in the scaled coordinates.
        let (k_s_full, m_s_full) = if sigma > 0.0 {
            (k_s.clone(), m_s.clone())
        } else {
            (DMatrix::zeros(0, 0), DMatrix::zeros(0, 0))
        };
        let (m, k) = if infinite == 0 {
            (m_s, k_s)
        } else {
            let w = complement(&z_s);
            let kz = &k_s * &z_s;
            let kzz = Cholesky::new(z_s.transpose() * &kz).ok_or_else(|| dependent_of(s))?;
            let k_c = &k_s - &kz * kzz.solve(&kz.transpose());
            (
                symmetrize(w.transpose() * &m_s * &w),
                symmetrize(w.transpose() * k_c * &w),
            )
        };
        // M is symmetric positive definite here (massless directions condensed out).
        let ln_det_m = crate::linalg::ln_det_spd(m.clone()).unwrap_or_else(|| {
            crate::linalg::lu_determinant(m.clone()).log10 * std::f64::consts::LN_10
        });
        // Rayleigh quotients are needed for the roots below σ only (none without a shift).
        let (to_x, k_x, m_x) = if sigma > 0.0 {
            (b, k_s_full, m_s_full)
        } else {
            (
                DMatrix::zeros(0, 0),
                DMatrix::zeros(0, 0),
                DMatrix::zeros(0, 0),
            )
        };
        Ok(Pencil {
            n_r: n,
            rigid_vectors,
            flex,
            to_r,
            m,
            k,
            ln_det_m,
            infinite,
            sigma,
            dropped,
            to_x,
            k_x,
            m_x,
        })
    }

    /// The shift σ of the flexibility form (0 unless a spring acts): the eigenvalues of
    /// [`Pencil::flexibility`] are `1/(ω² + σ)`.
    pub fn shift(&self) -> f64 {
        self.sigma
    }

    /// Nearly dependent functions left out of the expansion
    /// (`docs/method.md` §"Dependent functions").
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// The condensed elastic mass matrix (scaled coordinates) of the LU route.
    pub fn m(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// The condensed elastic stiffness matrix, in the coordinates of [`Pencil::m`].
    pub fn k(&self) -> &DMatrix<f64> {
        &self.k
    }

    /// `ln det M` of [`Pencil::m`].
    pub fn ln_det_m(&self) -> f64 {
        self.ln_det_m
    }

    /// Number of infinite roots removed by condensation (0 unless the model states zeros of
    /// mass).
    pub fn infinite(&self) -> usize {
        self.infinite
    }

    /// Number of rigid-body modes.
    pub fn rigid(&self) -> usize {
        self.rigid_vectors.ncols()
    }

    /// Number of finite elastic roots.
    pub fn len(&self) -> usize {
        self.flex.nrows()
    }

    pub fn is_empty(&self) -> bool {
        self.flex.nrows() == 0
    }

    /// The condition number of the elastic stiffness in its scaled coordinates (unit diagonal):
    /// rounding in the pencil moves an eigenvalue `μ_i` by about `ε κ μ_max`, so a frequency
    /// `ω_i` by about `ε κ (ω_i/ω_1)²` relative. An eigen-decomposition, for checks only.
    pub fn stiffness_condition(&self) -> f64 {
        if self.k.nrows() == 0 {
            return 1.0;
        }
        let e = SymmetricEigen::new(self.k.clone()).eigenvalues;
        let max = e.iter().cloned().fold(f64::MIN, f64::max);
        let min = e.iter().cloned().fold(f64::MAX, f64::min);
        max / min
    }

    /// The flexibility form `A = Qᵀ L⁻¹ M_e L⁻ᵀ Q`, symmetric, with eigenvalues `1/ω²` of the
    /// finite elastic roots.
    pub fn flexibility(&self) -> &DMatrix<f64> {
        &self.flex
    }

    /// All eigenpairs: the rigid-body modes (ω = 0) first, then the elastic ones ascending;
    /// vectors over the reduced coordinates, mass-normalized.
    pub fn eigen(&self) -> Result<Eigen, SolveError> {
        let nr = self.rigid();
        let ne = self.len();
        let mut cols: Vec<DVector<f64>> = Vec::with_capacity(ne);
        let mut omega2 = vec![0.0; nr];
        let mut rigid = vec![true; nr];
        let mut trimmed = 0;
        if ne > 0 {
            let se = SymmetricEigen::try_new(self.flex.clone(), f64::EPSILON, EIGEN_MAX_ITER)
                .ok_or(SolveError::NoConvergence)?;
            let mut order: Vec<usize> = (0..ne).collect();
            // Descending ν: ascending ω.
            order.sort_by(|&a, &b| se.eigenvalues[b].total_cmp(&se.eigenvalues[a]));
            let top = se.eigenvalues[order[0]];
            if !top.is_finite() {
                return Err(SolveError::NotFinite(Quantity::Frequency));
            }
            for &i in &order {
                let nu = se.eigenvalues[i];
                // Beyond what double precision resolves next to the lowest root (ν is known
                // to about ε ν_max): the top of the spectrum is left out, and counted.
                if nu.is_nan() || nu <= TRIM * f64::EPSILON * top {
                    trimmed += 1;
                    continue;
                }
                let u = se.eigenvectors.column(i);
                let v = &self.to_r * u / nu.sqrt();
                let w2 = if self.sigma > 0.0 && nu * self.sigma > 0.5 {
                    // Below the shift: 1/ν − σ would cancel; the Rayleigh quotient does not.
                    let x = &self.to_x * u;
                    let kx = x.dot(&(&self.k_x * &x)).max(0.0);
                    let mx = x.dot(&(&self.m_x * &x));
                    if mx > 0.0 {
                        kx / mx
                    } else {
                        1.0 / nu - self.sigma
                    }
                } else {
                    1.0 / nu - self.sigma
                };
                cols.push(v);
                omega2.push(w2.max(0.0));
                rigid.push(false);
            }
        }
        let mut vectors = DMatrix::zeros(self.n_r, nr + cols.len());
        vectors.columns_mut(0, nr).copy_from(&self.rigid_vectors);
        for (k, v) in cols.iter().enumerate() {
            vectors.column_mut(nr + k).copy_from(v);
        }
        if !all_finite(&vectors) {
            return Err(SolveError::NotFinite(Quantity::ModeShape));
        }
        if omega2.iter().any(|w| !w.is_finite()) {
            return Err(SolveError::NotFinite(Quantity::Frequency));
        }
        Ok(Eigen {
            omega2,
            vectors,
            rigid,
            trimmed,
        })
    }
}

/// An elastic stiffness-to-mass ratio to shift by: the smallest over the diagonal of the
/// coordinates from `skip` on (a Rayleigh quotient of one function each, so no lower than the
/// lowest root of the elastic part), 0 where there is none.
fn shift(k: &DMatrix<f64>, m: &DMatrix<f64>, skip: usize) -> f64 {
    let mut best = f64::INFINITY;
    for i in skip..k.nrows() {
        let (kd, md) = (k[(i, i)], m[(i, i)]);
        if kd > 0.0 && md > 0.0 && (kd / md).is_finite() {
            best = best.min(kd / md);
        }
    }
    if best.is_finite() { best } else { 0.0 }
}

/// `a` restricted to the rows and columns `keep`.
fn select(a: &DMatrix<f64>, keep: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])])
}

/// The coordinates to keep: a Cholesky factorization of `K + σM`, scaled to a unit diagonal,
/// with symmetric pivoting (the largest remaining diagonal first), stopped where every
/// remaining pivot is below [`DEPENDENT`]: the coordinates left are combinations of the kept
/// ones to within `√DEPENDENT` in energy, and dropping them changes no frequency by more than
/// about that squared (`docs/method.md` §"Dependent functions"). Sorted; all of them for a
/// well-conditioned basis.
fn independent(k: &DMatrix<f64>, m: &DMatrix<f64>, sigma: f64) -> Result<Vec<usize>, SolveError> {
    let n = k.nrows();
    let diag: Vec<f64> = (0..n)
        .map(|i| k[(i, i)] + sigma * m[(i, i)].max(0.0))
        .collect();
    if diag.iter().any(|d| !d.is_finite()) {
        return Err(SolveError::NotFinite(Quantity::StiffnessMatrix));
    }
    let scale: Vec<f64> = diag
        .iter()
        .map(|&d| if d > 0.0 { 1.0 / d.sqrt() } else { 0.0 })
        .collect();
    let mut a = DMatrix::from_fn(n, n, |i, j| {
        (k[(i, j)] + sigma * m[(i, j)]) * scale[i] * scale[j]
    });
    let mut perm: Vec<usize> = (0..n).collect();
    let mut keep = Vec::with_capacity(n);
    for j in 0..n {
        let (p, dmax) = (j..n)
            .map(|i| (i, a[(i, i)]))
            .fold((j, f64::NEG_INFINITY), |b, c| if c.1 > b.1 { c } else { b });
        if dmax.is_nan() || dmax < DEPENDENT {
            break;
        }
        if p != j {
            a.swap_rows(j, p);
            a.swap_columns(j, p);
            perm.swap(j, p);
        }
        let piv = dmax.sqrt();
        a[(j, j)] = piv;
        for i in j + 1..n {
            a[(i, j)] /= piv;
        }
        for c in j + 1..n {
            let l = a[(c, j)];
            if l == 0.0 {
                continue;
            }
            for i in c..n {
                let v = a[(i, j)] * l;
                a[(i, c)] -= v;
            }
        }
        // Keep the lower triangle only in use: mirror the updated column into the upper part
        // of the remaining block so that the diagonal reads stay right.
        for c in j + 1..n {
            for i in c + 1..n {
                a[(c, i)] = a[(i, c)];
            }
        }
        keep.push(perm[j]);
    }
    keep.sort_unstable();
    Ok(keep)
}

fn dependent_of(s: &Structure) -> SolveError {
    SolveError::DependentFunctions {
        basis: s.basis,
        bending: s.bending,
        torsion: s.torsion,
    }
}

/// `f · R` for the sparse columns `R` (rows of `f` are functionals over `r`).
fn expand_rows(f: &DMatrix<f64>, cols: &[Col]) -> DMatrix<f64> {
    DMatrix::from_fn(f.nrows(), cols.len(), |i, j| {
        cols[j].iter().map(|&(p, c)| f[(i, p)] * c).sum()
    })
}
