//! Assembly of the full mass and stiffness matrices over `q = (a0, ā0, a1..aN, b0, b1..bM)`
//! (`docs/method.md` §"Matrices and assembly").
//!
//! Assembly sees the basis only through its samples at the quadrature points ([`Sampled`]) and
//! its values at point-mass stations, so any functions that meet the basis contract can join.

use nalgebra::{DMatrix, DVector};

use crate::basis::{Basis, Jet};
use crate::model::{Case, Model, Station};
use crate::model::{Side, StationTable};
use crate::quadrature::SpanRule;

/// Where each generalized coordinate sits in `q`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub n_bending: usize,
    pub n_torsion: usize,
}

impl Layout {
    /// Index of a0 (rigid heave).
    pub const A0: usize = 0;
    /// Index of ā0 (root slope times L).
    pub const A0_BAR: usize = 1;

    /// Number of deflection coordinates, N + 2.
    pub fn n_deflection(&self) -> usize {
        self.n_bending + 2
    }

    /// Number of twist coordinates, M + 1.
    pub fn n_twist(&self) -> usize {
        self.n_torsion + 1
    }

    /// Length of `q`.
    pub fn size(&self) -> usize {
        self.n_deflection() + self.n_twist()
    }

    /// Index of a_n, n = 1..N.
    pub fn a(&self, n: usize) -> usize {
        1 + n
    }

    /// Index of b0 (rigid root twist).
    pub fn b0(&self) -> usize {
        self.n_deflection()
    }

    /// Index of b_m, m = 1..M.
    pub fn b(&self, m: usize) -> usize {
        self.n_deflection() + m
    }
}

/// The basis sampled at the points of a quadrature rule: computed once per station layout and
/// basis size, then reused while only property values change.
#[derive(Debug, Clone)]
pub struct Sampled {
    rule: SpanRule,
    layout: Layout,
    /// `Y_i(ξ_p)`: points × (N + 2).
    y: DMatrix<f64>,
    /// `d²Y_i/dξ²(ξ_p)`.
    y_d2: DMatrix<f64>,
    /// `Ψ_j(ξ_p)`: points × (M + 1).
    phi: DMatrix<f64>,
    /// `dΨ_j/dξ(ξ_p)`.
    phi_d1: DMatrix<f64>,
    /// Which samples of the cantilever functions (and rigid terms) these are: equal for a
    /// sample reusing another's ([`Sampled::reusing`]), where only the added columns differ.
    cantilever_id: u64,
    /// The columns before the added ones: (deflection N + 2, twist M + 1).
    fixed: (usize, usize),
}

/// A fresh identity for a sampling of the cantilever functions.
fn next_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl Sampled {
    pub fn new(basis: &Basis, rule: SpanRule) -> Sampled {
        let layout = Layout {
            n_bending: basis.n_bending(),
            n_torsion: basis.n_torsion(),
        };
        let np = rule.len();
        let (nd, nt) = (layout.n_deflection(), layout.n_twist());
        let mut y = DMatrix::zeros(np, nd);
        let mut y_d2 = DMatrix::zeros(np, nd);
        let mut phi = DMatrix::zeros(np, nt);
        let mut phi_d1 = DMatrix::zeros(np, nt);
        let mut yr = vec![Jet::default(); nd];
        let mut pr = vec![Jet::default(); nt];
        for (p, &xi) in rule.points().iter().enumerate() {
            basis.deflection_row(xi, &mut yr);
            basis.twist_row(xi, &mut pr);
            for (i, j) in yr.iter().enumerate() {
                y[(p, i)] = j.v;
                y_d2[(p, i)] = j.d2;
            }
            for (i, j) in pr.iter().enumerate() {
                phi[(p, i)] = j.v;
                phi_d1[(p, i)] = j.d1;
            }
        }
        let (n, m) = basis.cantilever_counts();
        Sampled {
            rule,
            layout,
            y,
            y_d2,
            phi,
            phi_d1,
            cantilever_id: next_id(),
            fixed: (n + 2, m + 1),
        }
    }

    /// `basis` sampled on `prev`'s rule, where `prev` sampled a basis with the same cantilever
    /// functions: their columns (and the rigid ones) are copied, only the enrichment's are
    /// computed, as after an edit of EI or GJ that reshapes the static responses alone.
    pub fn reusing(prev: &Sampled, basis: &Basis) -> Sampled {
        let (n, m) = basis.cantilever_counts();
        let layout = Layout {
            n_bending: basis.n_bending(),
            n_torsion: basis.n_torsion(),
        };
        let np = prev.rule.len();
        let (nd, nt) = (layout.n_deflection(), layout.n_twist());
        let (keep_d, keep_t) = (n + 2, m + 1);
        let copy = |src: &DMatrix<f64>, cols: usize, keep: usize| {
            let mut out = DMatrix::zeros(np, cols);
            out.columns_mut(0, keep).copy_from(&src.columns(0, keep));
            out
        };
        let mut y = copy(&prev.y, nd, keep_d);
        let mut y_d2 = copy(&prev.y_d2, nd, keep_d);
        let mut phi = copy(&prev.phi, nt, keep_t);
        let mut phi_d1 = copy(&prev.phi_d1, nt, keep_t);
        let mut yr = vec![Jet::default(); nd - keep_d];
        let mut pr = vec![Jet::default(); nt - keep_t];
        // The cantilever functions' values are the previous samples' (only the value and the
        // derivative the assembly uses are kept, so only those of the added ones are right).
        let mut cb = vec![Jet::default(); n];
        let mut ct = vec![Jet::default(); m];
        let mut scratch = crate::basis::Scratch::default();
        for (p, &xi) in prev.rule.points().iter().enumerate() {
            for (i, c) in cb.iter_mut().enumerate() {
                *c = Jet {
                    v: prev.y[(p, 2 + i)],
                    d1: 0.0,
                    d2: prev.y_d2[(p, 2 + i)],
                };
            }
            for (i, c) in ct.iter_mut().enumerate() {
                *c = Jet {
                    v: prev.phi[(p, 1 + i)],
                    d1: prev.phi_d1[(p, 1 + i)],
                    d2: 0.0,
                };
            }
            basis.added_rows_given(xi, &cb, &ct, &mut scratch, &mut yr, &mut pr);
            for (i, j) in yr.iter().enumerate() {
                y[(p, keep_d + i)] = j.v;
                y_d2[(p, keep_d + i)] = j.d2;
            }
            for (i, j) in pr.iter().enumerate() {
                phi[(p, keep_t + i)] = j.v;
                phi_d1[(p, keep_t + i)] = j.d1;
            }
        }
        Sampled {
            rule: prev.rule.clone(),
            layout,
            y,
            y_d2,
            phi,
            phi_d1,
            cantilever_id: prev.cantilever_id,
            fixed: (keep_d, keep_t),
        }
    }

    /// The quadrature rule the basis was sampled on.
    pub fn rule(&self) -> &SpanRule {
        &self.rule
    }

    /// The coordinate layout of the sampled basis.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// `Y_i(ξ_p)`, `d²Y_i/dξ²(ξ_p)`, `Ψ_j(ξ_p)`, `dΨ_j/dξ(ξ_p)`: points × functions.
    pub fn columns(&self) -> [&DMatrix<f64>; 4] {
        [&self.y, &self.y_d2, &self.phi, &self.phi_d1]
    }
}

/// Full (unreduced) matrices of the energy equations.
#[derive(Debug, Clone)]
pub struct System {
    layout: Layout,
    m: DMatrix<f64>,
    k: DMatrix<f64>,
}

impl System {
    /// Where each coordinate sits in `q`.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Mass matrix (kinetic energy = ½ ω² qᵀ M q).
    pub fn m(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// Stiffness matrix (strain energy = ½ qᵀ K q, plus the suspension spring).
    pub fn k(&self) -> &DMatrix<f64> {
        &self.k
    }
}

/// `Σ a_i b_i`: the inner loop of assembly. On x86-64 processors with AVX2 and FMA a kernel
/// compiled for them is chosen at run time; elsewhere the portable one runs.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU features the kernel is compiled for were detected just above.
            return unsafe { dot_fma(a, b) };
        }
    }
    dot_portable(a, b)
}

/// `L` partial sums, so the additions vectorize and do not wait on each other; `madd(x, y, acc)`
/// is `acc + x·y`, fused or not.
#[inline(always)]
fn dot_lanes<const L: usize>(a: &[f64], b: &[f64], madd: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let mut acc = [0.0; L];
    let (ca, cb) = (a.chunks_exact(L), b.chunks_exact(L));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..L {
            acc[k] = madd(x[k], y[k], acc[k]);
        }
    }
    acc.iter().sum::<f64>() + tail
}

fn dot_portable(a: &[f64], b: &[f64]) -> f64 {
    dot_lanes::<8>(a, b, |x, y, acc| acc + x * y)
}

/// Compiled for AVX2 + FMA, with fused multiply-adds (Rust never fuses on its own).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn dot_fma(a: &[f64], b: &[f64]) -> f64 {
    dot_lanes::<16>(a, b, f64::mul_add)
}

/// Write the weighted Gram matrix `Aᵀ diag(w) B` of sampled functions into `out` at
/// `(row, col)`, and its transpose at `(col, row)` (so `out` stays symmetric). Columns of the
/// samples are contiguous, so every entry is one contiguous dot product; with `symmetric`
/// (A = B) only the upper triangle is computed.
fn add_gram(
    out: &mut DMatrix<f64>,
    (row, col): (usize, usize),
    a: &DMatrix<f64>,
    w: &[f64],
    b: &DMatrix<f64>,
    symmetric: bool,
) {
    set_gram_changed(out, (row, col), a, 0, w, b, 0, symmetric);
}

/// Build `M` and `K` (`docs/method.md` §"Matrices and assembly"): the integrals
/// `M_yy = ∫m Y Yᵀ dx`, `M_yφ = ∫me Y Ψᵀ dx`, `M_φφ = ∫Im Ψ Ψᵀ dx`, `K_yy = ∫EI Y'' Y''ᵀ dx`,
/// `K_φφ = ∫GJ Ψ' Ψ'ᵀ dx` (with `d/dx = (1/L) d/dξ`), then the fuselage, point masses and — in
/// the symmetric case only — the suspension spring.
pub fn assemble(model: &Model, basis: &Basis, sampled: &Sampled, case: Case) -> System {
    let (m, k) = assemble_wing(model, sampled);
    complete(model, basis, sampled.layout, m, k, case)
}

/// The wing's integrals alone (the distributed mass and stiffness), as [`assemble`] sums them.
pub fn assemble_wing(model: &Model, sampled: &Sampled) -> (DMatrix<f64>, DMatrix<f64>) {
    // Product-integration weights of each property (`docs/method.md` §"Integration").
    let weights = sampled.rule.station_weights(&model.table());
    assemble_with(model.semispan, sampled, &weights)
}

/// The wing's integrals from the product weights of m, me, Im, EI, GJ on the sampled rule.
fn assemble_with(l: f64, sampled: &Sampled, w: &[Vec<f64>; 5]) -> (DMatrix<f64>, DMatrix<f64>) {
    let layout = sampled.layout;
    let n = layout.size();
    let nd = layout.n_deflection();
    let mut m = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    let scaled = |w: &[f64], scale: f64| -> Vec<f64> { w.iter().map(|v| v * scale).collect() };
    let (y, y2, p, p1) = (&sampled.y, &sampled.y_d2, &sampled.phi, &sampled.phi_d1);
    add_gram(&mut m, (0, 0), y, &scaled(&w[0], l), y, true);
    add_gram(&mut m, (0, nd), y, &scaled(&w[1], l), p, false);
    add_gram(&mut m, (nd, nd), p, &scaled(&w[2], l), p, true);
    add_gram(
        &mut k,
        (0, 0),
        y2,
        &scaled(&w[3], 1.0 / l.powi(3)),
        y2,
        true,
    );
    add_gram(&mut k, (nd, nd), p1, &scaled(&w[4], 1.0 / l), p1, true);
    (m, k)
}

/// `out[(row + i, col + j)] = out[(col + j, row + i)] = Σ_p w_p a[p, i] b[p, j]` for the pairs
/// where `i ≥ from_a` or `j ≥ from_b` (the entries that involve a changed column); with
/// `symmetric` (a = b at the same offset) each pair once.
#[allow(clippy::too_many_arguments)]
fn set_gram_changed(
    out: &mut DMatrix<f64>,
    (row, col): (usize, usize),
    a: &DMatrix<f64>,
    from_a: usize,
    w: &[f64],
    b: &DMatrix<f64>,
    from_b: usize,
    symmetric: bool,
) {
    let np = w.len();
    let mut scaled = vec![0.0; np];
    for i in 0..a.ncols() {
        let ai = &a.as_slice()[i * np..(i + 1) * np];
        for ((s, x), wi) in scaled.iter_mut().zip(ai).zip(w) {
            *s = x * wi;
        }
        let start = if symmetric { i } else { 0 };
        for j in start..b.ncols() {
            if i < from_a && j < from_b {
                continue;
            }
            let bj = &b.as_slice()[j * np..(j + 1) * np];
            let v = dot(&scaled, bj);
            out[(row + i, col + j)] = v;
            out[(col + j, row + i)] = v;
        }
    }
}

/// The whole system from the wing's integrals: the fuselage, the point masses and, in the
/// symmetric case, the suspension spring added.
pub fn complete(
    model: &Model,
    basis: &Basis,
    layout: Layout,
    mut m: DMatrix<f64>,
    mut k: DMatrix<f64>,
    case: Case,
) -> System {
    add_fuselage(model, layout, &mut m);
    add_point_masses(model, basis, layout, &mut m);
    if case == Case::Symmetric {
        add_suspension(model, layout, &mut k);
    }
    System { layout, m, k }
}

/// `out += Aᵀ diag(w) B` over the rows `rows` of the samples (at `(row, col)`, and its transpose
/// at `(col, row)`; a diagonal block with `symmetric` gets each entry once).
fn add_gram_rows(
    out: &mut DMatrix<f64>,
    (row, col): (usize, usize),
    a: &DMatrix<f64>,
    rows: std::ops::Range<usize>,
    w: &[f64],
    b: &DMatrix<f64>,
    symmetric: bool,
) {
    let np = a.nrows();
    let mut scaled = vec![0.0; rows.len()];
    for i in 0..a.ncols() {
        let ai = &a.as_slice()[i * np + rows.start..i * np + rows.end];
        for ((s, x), wi) in scaled.iter_mut().zip(ai).zip(w) {
            *s = x * wi;
        }
        let start = if symmetric { i } else { 0 };
        for j in start..b.ncols() {
            let bj = &b.as_slice()[j * np + rows.start..j * np + rows.end];
            let v: f64 = scaled.iter().zip(bj).map(|(x, y)| x * y).sum();
            out[(row + i, col + j)] += v;
            if (row + i, col + j) != (col + j, row + i) {
                out[(col + j, row + i)] += v;
            }
        }
    }
}

/// The wing's integrals kept between solves, updated in place when station values change
/// (`docs/method.md` §"Incremental assembly"): a value of station `k` enters only through its
/// hat function, so a change `Δ` adds `Δ` times the Gram matrix weighted by that hat's product
/// weights, which are non-zero only on the points of the panels that meet its two neighbouring
/// intervals: O(those points) instead of O(all points).
#[derive(Debug, Clone)]
pub struct WingMatrices {
    sampled: std::sync::Arc<Sampled>,
    /// The station table (and semispan) the matrices hold.
    stations: Vec<Station>,
    semispan: f64,
    /// The product weights of m, me, Im, EI, GJ on the sampled rule, kept up to date with the
    /// stations (so that reshaped columns are integrated without the O(rows) weights again).
    weights: [Vec<f64>; 5],
    m: DMatrix<f64>,
    k: DMatrix<f64>,
    /// Incremental updates since the last full assembly.
    updates: usize,
}

/// After this many incremental updates the wing is assembled afresh, so that rounding cannot
/// accumulate (a test holds the two to rounding over a long random edit sequence).
pub const FULL_ASSEMBLY_EVERY: usize = 256;
/// More changed stations than this in one solve: assemble afresh (cheaper than the updates).
const MAX_INCREMENTAL_STATIONS: usize = 8;

impl WingMatrices {
    /// The wing's integrals of `model` on `sampled`, assembled in full.
    pub fn new(model: &Model, sampled: &std::sync::Arc<Sampled>) -> WingMatrices {
        let weights = sampled.rule.station_weights(&model.table());
        let (m, k) = assemble_with(model.semispan, sampled, &weights);
        WingMatrices {
            sampled: sampled.clone(),
            stations: model.stations.clone(),
            semispan: model.semispan,
            weights,
            m,
            k,
            updates: 0,
        }
    }

    /// The mass and stiffness integrals of the wing.
    pub fn matrices(&self) -> (&DMatrix<f64>, &DMatrix<f64>) {
        (&self.m, &self.k)
    }

    /// Bring the matrices to `model` on `sampled`: in place when only station values changed
    /// (few of them), else assembled afresh. When `sampled` reuses this one's cantilever
    /// columns on the same rule (an edit of EI or GJ reshaped the static responses only), the
    /// cantilever part is updated in place and only the entries of the reshaped columns are
    /// integrated again. Returns whether the update was incremental.
    pub fn update(&mut self, model: &Model, sampled: &std::sync::Arc<Sampled>) -> bool {
        let same = std::sync::Arc::ptr_eq(&self.sampled, sampled);
        let reshaped = !same
            && sampled.cantilever_id == self.sampled.cantilever_id
            && sampled.rule == self.sampled.rule
            && sampled.fixed == self.sampled.fixed;
        let same_layout = (same || reshaped)
            && self.semispan == model.semispan
            && self.stations.len() == model.stations.len()
            && self.updates < FULL_ASSEMBLY_EVERY;
        let changed: Option<Vec<usize>> = same_layout
            .then(|| {
                let mut c = Vec::new();
                for (i, (a, b)) in self.stations.iter().zip(&model.stations).enumerate() {
                    if a.x != b.x {
                        return None;
                    }
                    if (a.m, a.me, a.im, a.ei, a.gj) != (b.m, b.me, b.im, b.ei, b.gj) {
                        c.push(i);
                        if c.len() > MAX_INCREMENTAL_STATIONS {
                            return None;
                        }
                    }
                }
                Some(c)
            })
            .flatten();
        let Some(changed) = changed else {
            *self = self.rebuilt(model, sampled);
            return false;
        };
        if reshaped {
            // The new samples: their cantilever columns are the old ones, so the cantilever
            // blocks are updated in place below; the reshaped columns' rows and columns are
            // integrated afresh with the (updated) weights.
            let (nd_old, nt_old) = (
                self.sampled.layout.n_deflection(),
                self.sampled.layout.n_twist(),
            );
            let (fd, ft) = sampled.fixed;
            let layout = sampled.layout;
            let n = layout.size();
            let mut m = DMatrix::zeros(n, n);
            let mut k = DMatrix::zeros(n, n);
            // Keep the cantilever-cantilever blocks.
            let copy = |dst: &mut DMatrix<f64>, src: &DMatrix<f64>| {
                let nd = layout.n_deflection();
                dst.view_mut((0, 0), (fd, fd))
                    .copy_from(&src.view((0, 0), (fd, fd)));
                dst.view_mut((nd, nd), (ft, ft))
                    .copy_from(&src.view((nd_old, nd_old), (ft, ft)));
                dst.view_mut((0, nd), (fd, ft))
                    .copy_from(&src.view((0, nd_old), (fd, ft)));
                dst.view_mut((nd, 0), (ft, fd))
                    .copy_from(&src.view((nd_old, 0), (ft, fd)));
            };
            copy(&mut m, &self.m);
            copy(&mut k, &self.k);
            let _ = nt_old;
            self.m = m;
            self.k = k;
            self.sampled = sampled.clone();
            // The cantilever part, station by station (the reshaped entries are overwritten
            // next).
            for &i in &changed {
                let (old, new) = (self.stations[i], model.stations[i]);
                self.add_station(i, &old, &new);
                self.stations[i] = new;
            }
            let l = self.semispan;
            let nd = layout.n_deflection();
            let s = sampled.clone();
            let scaled = |w: &[f64], c: f64| -> Vec<f64> { w.iter().map(|v| v * c).collect() };
            let (y, y2, p, p1) = (&s.y, &s.y_d2, &s.phi, &s.phi_d1);
            let w = &self.weights;
            set_gram_changed(&mut self.m, (0, 0), y, fd, &scaled(&w[0], l), y, fd, true);
            set_gram_changed(&mut self.m, (0, nd), y, fd, &scaled(&w[1], l), p, ft, false);
            set_gram_changed(&mut self.m, (nd, nd), p, ft, &scaled(&w[2], l), p, ft, true);
            let w3 = scaled(&w[3], 1.0 / (l * l * l));
            set_gram_changed(&mut self.k, (0, 0), y2, fd, &w3, y2, fd, true);
            set_gram_changed(
                &mut self.k,
                (nd, nd),
                p1,
                ft,
                &scaled(&w[4], 1.0 / l),
                p1,
                ft,
                true,
            );
            self.updates += 1;
            return true;
        }
        for &i in &changed {
            let (old, new) = (self.stations[i], model.stations[i]);
            self.add_station(i, &old, &new);
            self.stations[i] = new;
        }
        if !changed.is_empty() {
            self.updates += 1;
        }
        true
    }

    /// The integrals of `model` on `sampled` assembled in full, the station weights of the
    /// panels the two rules share copied from these matrices' when they were computed afresh
    /// (no in-place updates since, so they hold no accumulated rounding): the same matrices as
    /// [`WingMatrices::new`], cheaper on a long table when an edit reshapes the basis.
    fn rebuilt(&self, model: &Model, sampled: &std::sync::Arc<Sampled>) -> WingMatrices {
        if self.updates != 0 {
            return WingMatrices::new(model, sampled);
        }
        let weights = sampled.rule.station_weights_reusing(
            &model.table(),
            &self.sampled.rule,
            &StationTable::new(&self.stations),
            &self.weights,
        );
        let (m, k) = assemble_with(model.semispan, sampled, &weights);
        WingMatrices {
            sampled: sampled.clone(),
            stations: model.stations.clone(),
            semispan: model.semispan,
            weights,
            m,
            k,
            updates: 0,
        }
    }

    /// Add the change of station `i`'s values from `old` to `new` to the matrices.
    fn add_station(&mut self, i: usize, old: &Station, new: &Station) {
        let l = self.semispan;
        let d = [
            (new.m - old.m) * l,
            (new.me - old.me) * l,
            (new.im - old.im) * l,
            (new.ei - old.ei) / (l * l * l),
            (new.gj - old.gj) / l,
        ];
        let s = self.sampled.clone();
        let nd = s.layout.n_deflection();
        // The hat's weights depend on the positions only, which have not changed.
        let (start, hat) = s.rule.hat_weights(&StationTable::new(&self.stations), i);
        let range = start..start + hat.len();
        // The property weights follow the station.
        let raw = [
            new.m - old.m,
            new.me - old.me,
            new.im - old.im,
            new.ei - old.ei,
            new.gj - old.gj,
        ];
        for (wv, dv) in self.weights.iter_mut().zip(raw) {
            if dv != 0.0 {
                for (x, h) in wv[range.clone()].iter_mut().zip(&hat) {
                    *x += dv * h;
                }
            }
        }
        let wd = |f: f64| -> Vec<f64> { hat.iter().map(|h| h * f).collect() };
        let (y, y2, p, p1) = (&s.y, &s.y_d2, &s.phi, &s.phi_d1);
        if d[0] != 0.0 {
            add_gram_rows(&mut self.m, (0, 0), y, range.clone(), &wd(d[0]), y, true);
        }
        if d[1] != 0.0 {
            add_gram_rows(&mut self.m, (0, nd), y, range.clone(), &wd(d[1]), p, false);
        }
        if d[2] != 0.0 {
            add_gram_rows(&mut self.m, (nd, nd), p, range.clone(), &wd(d[2]), p, true);
        }
        if d[3] != 0.0 {
            add_gram_rows(&mut self.k, (0, 0), y2, range.clone(), &wd(d[3]), y2, true);
        }
        if d[4] != 0.0 {
            add_gram_rows(&mut self.k, (nd, nd), p1, range, &wd(d[4]), p1, true);
        }
    }
}

/// A linear functional over `q` with few non-zero entries.
type Sparse = Vec<(usize, f64)>;

/// A 2×2 mass block `[[m, me], [me, Im]]` whose determinant is at most this fraction of
/// `m·Im` is singular: a zero the model states (`m = Im = 0`, or `Im = me²/m` to the
/// validation's own slack), never a small ratio of masses.
pub const STATED_ZERO: f64 = 1e-12;

/// The directions over `(y, φ)` in which the block `[[m, me], [me, Im]]` carries mass: both
/// when it is regular, `y + e φ` (`e = me/m`) when it is singular with `m > 0`, `φ` when only
/// `Im > 0`, none when it is zero (`docs/method.md` §"Massless directions").
fn mass_directions(m: f64, me: f64, im: f64) -> Vec<(f64, f64)> {
    // det/(m Im) = 1 − (me/m)(me/Im), formed without the product m·Im, which overflows or
    // underflows for masses of 1e±200 (the decision must not depend on the scale).
    if m > 0.0 && im > 0.0 && 1.0 - (me / m) * (me / im) > STATED_ZERO {
        vec![(1.0, 0.0), (0.0, 1.0)]
    } else if m > 0.0 {
        vec![(1.0, me / m)]
    } else if im > 0.0 {
        vec![(0.0, 1.0)]
    } else {
        Vec::new()
    }
}

/// Whether the model states a zero of mass: a station interval of positive length whose mass
/// block at its midpoint is singular (a massless stretch, twist without inertia, all the mass
/// on one line). Only then can the mass matrix have a null space, and only then is it sought.
pub fn has_stated_zeros(model: &Model) -> bool {
    model.stations.windows(2).any(|w| {
        w[1].x > w[0].x && {
            let mid = w[0].lerp(&w[1], 0.5);
            mass_directions(mid.m, mid.me, mid.im).len() < 2
        }
    })
}

/// The mass-carrier functionals over `q` (rows): for each quadrature point of a station
/// interval, each point mass and the fuselage, the directions in which its mass block carries
/// mass, applied to the basis rows there and weighted by the quadrature weight only. Their
/// common null space is the null space of `M` (each contribution to `M` is positive
/// semidefinite), and it does not depend on the mass magnitudes.
pub fn carriers(model: &Model, basis: &Basis, sampled: &Sampled) -> DMatrix<f64> {
    let layout = sampled.layout;
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let table = model.table();
    let w = sampled.rule.weights();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let row_at = |y: &dyn Fn(usize) -> f64, phi: &dyn Fn(usize) -> f64, (dy, dp): (f64, f64)| {
        let mut r = vec![0.0; nd + nt];
        for (i, v) in r[..nd].iter_mut().enumerate() {
            *v = dy * y(i);
        }
        for (i, v) in r[nd..].iter_mut().enumerate() {
            *v = dp * phi(i);
        }
        r
    };
    for (p, &xi) in sampled.rule.points().iter().enumerate() {
        let st = table.at(xi, Side::Outboard);
        let sw = w[p].sqrt();
        for d in mass_directions(st.m, st.me, st.im) {
            rows.push(row_at(
                &|i| sw * sampled.y[(p, i)],
                &|i| sw * sampled.phi[(p, i)],
                d,
            ));
        }
    }
    let mut yr = vec![Jet::default(); nd];
    let mut pr = vec![Jet::default(); nt];
    for pm in &model.point_masses {
        basis.deflection_row(pm.x, &mut yr);
        basis.twist_row(pm.x, &mut pr);
        for d in mass_directions(pm.mass, pm.me, pm.im) {
            rows.push(row_at(&|i| yr[i].v, &|i| pr[i].v, d));
        }
    }
    let f = &model.fuselage;
    let [h, theta, roll] = root_functionals(model, layout);
    let dense = |parts: &[(&Sparse, f64)]| {
        let mut r = vec![0.0; nd + nt];
        for (sp, c) in parts {
            for &(i, v) in sp.iter() {
                r[i] += c * v;
            }
        }
        r
    };
    for (dh, dt) in mass_directions(f.mass, f.mass * f.e, f.pitch_inertia) {
        rows.push(dense(&[(&h, dh), (&theta, dt)]));
    }
    if f.roll_inertia > 0.0 {
        rows.push(dense(&[(&roll, 1.0)]));
    }
    DMatrix::from_fn(rows.len(), nd + nt, |i, j| rows[i][j])
}

/// The root functionals `h = y(0)`, `θ = φ(0) cosΛ − y'(0) sinΛ`, `Φ = φ(0) sinΛ + y'(0) cosΛ`
/// over `q` (`docs/method.md` §"Matrices and assembly", fuselage). They involve the rigid
/// coordinates only, since
/// every elastic function vanishes at the root with zero slope (the basis contract).
pub fn root_functionals(model: &Model, layout: Layout) -> [Sparse; 3] {
    let (s, c) = model.sweep().sin_cos();
    let l = model.semispan;
    [
        vec![(Layout::A0, 1.0)],
        vec![(layout.b0(), c), (Layout::A0_BAR, -s / l)],
        vec![(layout.b0(), s), (Layout::A0_BAR, c / l)],
    ]
}

/// `A += s (u vᵀ + v uᵀ)/2` for sparse `u`, `v` (so `u = v` adds `s u uᵀ`).
fn add_sym_outer(a: &mut DMatrix<f64>, u: &Sparse, v: &Sparse, s: f64) {
    for &(i, ui) in u {
        for &(j, vj) in v {
            let x = 0.5 * s * ui * vj;
            a[(i, j)] += x;
            a[(j, i)] += x;
        }
    }
}

/// `M += mF hhᵀ + mF eF (hθᵀ + θhᵀ) + IFP θθᵀ + IFR ΦΦᵀ`
/// (`docs/method.md` §"Matrices and assembly").
fn add_fuselage(model: &Model, layout: Layout, m: &mut DMatrix<f64>) {
    let f = &model.fuselage;
    if f.is_zero() {
        return;
    }
    let [h, theta, roll] = root_functionals(model, layout);
    add_sym_outer(m, &h, &h, f.mass);
    add_sym_outer(m, &h, &theta, 2.0 * f.mass * f.e);
    add_sym_outer(m, &theta, &theta, f.pitch_inertia);
    add_sym_outer(m, &roll, &roll, f.roll_inertia);
}

/// Each point mass: `M_yy += mc Y Yᵀ`, `M_yφ += mc ec Y Ψᵀ`, `M_φφ += Jc Ψ Ψᵀ` at ξc
/// (`docs/method.md` §"Matrices and assembly").
fn add_point_masses(model: &Model, basis: &Basis, layout: Layout, m: &mut DMatrix<f64>) {
    let (nd, nt) = (layout.n_deflection(), layout.n_twist());
    let mut yr = vec![Jet::default(); nd];
    let mut pr = vec![Jet::default(); nt];
    for p in &model.point_masses {
        basis.deflection_row(p.x, &mut yr);
        basis.twist_row(p.x, &mut pr);
        let y = DVector::from_iterator(nd, yr.iter().map(|j| j.v));
        let phi = DVector::from_iterator(nt, pr.iter().map(|j| j.v));
        let yy = &y * y.transpose() * p.mass;
        let yp = &y * phi.transpose() * p.me;
        let pp = &phi * phi.transpose() * p.im;
        let mut b = m.view_mut((0, 0), (nd, nd));
        b += &yy;
        let mut b = m.view_mut((0, nd), (nd, nt));
        b += &yp;
        let mut b = m.view_mut((nd, 0), (nt, nd));
        b += &yp.transpose();
        let mut b = m.view_mut((nd, nd), (nt, nt));
        b += &pp;
    }
}

/// `K += α g gᵀ`, `g = a0 + (eα / cosΛ) b0` (`docs/method.md` §"Matrices and assembly",
/// suspension spring).
fn add_suspension(model: &Model, layout: Layout, k: &mut DMatrix<f64>) {
    let s = &model.suspension;
    if s.stiffness == 0.0 {
        return;
    }
    let g = vec![(Layout::A0, 1.0), (layout.b0(), s.e / model.sweep().cos())];
    add_sym_outer(k, &g, &g, s.stiffness);
}
