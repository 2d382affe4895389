//! The discrete model of one mesh: degrees of freedom and the assembled stiffness and mass
//! (`docs/method.md` §"Finite-element reference model": Mesh, Root).
//!
//! # Degrees of freedom
//!
//! Per node `ŷ` and `ŷ'` (bending) and `φ` (twist); per element the bubbles of its moment
//! and torque polynomials (see `element`). The root node carries no nodal unknowns: its
//! motion is a combination of the free root coordinates allowed by the case, and every other
//! node's unknowns are measured from the rigid motion those coordinates define
//! (`ŷ − ŷ0 − s0 ξ`, `ŷ' − s0`, `φ − φ0`). A rigid motion strains nothing, so the stiffness
//! has no entry on the root coordinates at all (exactly, not to rounding) except the
//! suspension spring's; the mass couples them to every node, which the banded solver carries
//! as a border.
//!
//! A run of base intervals much shorter than the elements around it (breakpoints close
//! together) would make stiff links whose large entries cancel in the factorization. The
//! nodes of such a run are measured from the rigid extrapolation of an anchor node at its
//! start, whose own unknowns join the border: the stiffness of the short elements then acts
//! on their small relative unknowns only, and nothing cancels.

use super::FemError;
use super::banded::{Bordered, MAX_BORDER};
use super::element::{Element, LOCAL, Local};
use super::plan::{Order, Plan};
use super::scaled::Scaled;
use crate::error::RigidMotion;

/// One element: nodes `a` and `a + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elem;

/// A linear combination of unknowns: `(index, coefficient)`; indices `≥ n_band` are root
/// coordinates.
pub type Combo = Vec<(usize, f64)>;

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
    /// The shortest element measured from the root's rigid motion (elements measured from an
    /// anchor lose no digits to their size).
    pub shortest_regular: f64,
    /// What strains each element, over its compact local order.
    k_combo: Vec<Vec<Combo>>,
    /// The elements' shapes.
    elements: Vec<Element>,
    /// Positions in the full local order of the compact local unknowns.
    keep: Vec<usize>,
    /// The spring-held root coordinate and its stiffness.
    spring: Option<(usize, f64)>,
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
        // Nodes and elements; every coarse element is split 2^level times.
        let mut nodes = vec![0.0];
        let mut elems = Vec::new();
        let mut node_of_break = vec![0usize];
        for (coarse, _) in plan.base.iter() {
            let split = 1usize << level;
            for c in coarse.windows(2) {
                for e in 1..=split {
                    let x = if e == split {
                        c[1]
                    } else {
                        c[0] + (c[1] - c[0]) * e as f64 / split as f64
                    };
                    nodes.push(x);
                    elems.push(Elem);
                }
            }
            node_of_break.push(nodes.len() - 1);
        }
        let (bend, tors) = (s.bending, s.torsion);
        let nbb = if bend { order.bending_bubbles() } else { 0 };
        let ntb = if tors { order.twist_bubbles() } else { 0 };
        let per_node = 2 * bend as usize + tors as usize;
        let k_root = s.root.cols.len();
        // Anchors: the near node of each run of short base intervals (not at the root, whose
        // motion is the reference of every node already). Every node of the run is measured
        // from the anchor's rigid extrapolation, and the anchor's unknowns join the border.
        let mut star: Vec<Option<usize>> = vec![None; nodes.len()];
        let mut anchors: Vec<usize> = Vec::new();
        let max_anchors = (MAX_BORDER - k_root) / per_node.max(1);
        let mut bi = 0;
        while bi < plan.base.len() {
            if !plan.base[bi].1 {
                bi += 1;
                continue;
            }
            let start = bi;
            while bi < plan.base.len() && plan.base[bi].1 {
                bi += 1;
            }
            if start == 0 || anchors.len() >= max_anchors {
                continue;
            }
            let j = anchors.len();
            let a = node_of_break[start];
            anchors.push(a);
            for slot in star.iter_mut().take(node_of_break[bi] + 1).skip(a) {
                *slot = Some(j);
            }
        }
        let kb = k_root + anchors.len() * per_node;
        let nb = elems.len() * (nbb + ntb) + (nodes.len() - 1 - anchors.len()) * per_node;
        // The rigid motion of the root coordinates at ξ: component 0 ŷ, 1 ŷ', 2 φ.
        let rigid_at = |comp: usize, xi: f64| -> Combo {
            let on = if comp == 2 { tors } else { bend };
            if !on {
                return Vec::new();
            }
            (0..k_root)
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
        let anchor_range = |j: usize| nb + k_root + j * per_node..nb + k_root + (j + 1) * per_node;
        let mut node_combo: Vec<[Combo; 3]> =
            vec![[rigid_at(0, 0.0), rigid_at(1, 0.0), rigid_at(2, 0.0)]];
        let mut bubbles = Vec::with_capacity(elems.len());
        // Stiffness combos per element over the local order of `element`.
        let mut k_combo: Vec<Vec<Combo>> = Vec::with_capacity(elems.len());
        let mut next = 0usize;
        for e in 0..elems.len() {
            let b = e + 1;
            let xb = nodes[b];
            let mut take = |count: usize| -> Vec<usize> {
                next += count;
                (next - count..next).collect()
            };
            let bb = take(nbb);
            let tb = take(ntb);
            let anchor_of_b = anchors.iter().position(|&a| a == b);
            let own: Vec<usize> = match anchor_of_b {
                Some(j) => anchor_range(j).collect(),
                None => take(per_node),
            };
            let mut it = own.iter().copied();
            let oy = if bend { it.next() } else { None };
            let ot = if bend { it.next() } else { None };
            let op = if tors { it.next() } else { None };
            let unit =
                |o: Option<usize>| -> Combo { o.map(|i| vec![(i, 1.0)]).unwrap_or_default() };
            let nc = match (star[b], anchor_of_b) {
                (Some(j), None) => {
                    // Measured from the rigid extrapolation of the anchor.
                    let a = node_combo[anchors[j]].clone();
                    let d = xb - nodes[anchors[j]];
                    [
                        combine(&[(1.0, &a[0]), (d, &a[1]), (1.0, &unit(oy))]),
                        combine(&[(1.0, &a[1]), (1.0, &unit(ot))]),
                        combine(&[(1.0, &a[2]), (1.0, &unit(op))]),
                    ]
                }
                _ => [
                    // Measured from the rigid motion of the root.
                    combine(&[(1.0, &unit(oy)), (1.0, &rigid_at(0, xb))]),
                    combine(&[(1.0, &unit(ot)), (1.0, &rigid_at(1, xb))]),
                    combine(&[(1.0, &unit(op)), (1.0, &rigid_at(2, xb))]),
                ],
            };
            // What strains the element: everything but rigid motions, which are dropped
            // structurally: the root's (common to every node), and an anchor's when both
            // nodes are measured from it.
            let common = match (star[e], star[b]) {
                (Some(i), Some(j)) if i == j => Some(anchor_range(j)),
                _ => None,
            };
            let strain_part = |c: &Combo| -> Combo {
                c.iter()
                    .copied()
                    .filter(|x| {
                        !(nb..nb + k_root).contains(&x.0)
                            && !common.as_ref().is_some_and(|r| r.contains(&x.0))
                    })
                    .collect()
            };
            let a = &node_combo[e];
            let mut kc: Vec<Combo> = Vec::with_capacity(LOCAL);
            if bend {
                kc.extend([
                    strain_part(&a[0]),
                    strain_part(&a[1]),
                    strain_part(&nc[0]),
                    strain_part(&nc[1]),
                ]);
                kc.extend(bb.iter().map(|&i| vec![(i, 1.0)]));
            }
            if tors {
                kc.extend([strain_part(&a[2]), strain_part(&nc[2])]);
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
        let nbend = 4 + order.bending_bubbles();
        let keep: Vec<usize> = (0..nbend)
            .filter(|_| bend)
            .chain((nbend..nbend + 2 + order.twist_bubbles()).filter(|_| tors))
            .collect();
        let mut elements = Vec::with_capacity(elems.len());
        for e in 0..elems.len() {
            let (element, ke, me) = Element::new(
                s,
                nodes[e],
                nodes[e + 1] - nodes[e],
                order.bending_bubbles(),
                order.twist_bubbles(),
            );
            elements.push(element);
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
            let (ke, me) = compact(&ke, &me, &keep);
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
        let spring = (s.root.rigid < k_root).then_some((nb + k_root - 1, s.root.spring));
        if let Some((i, v)) = spring {
            k.add_sym(i, i, v);
        }
        let rigid = s.root.rigid;
        check_rigid_mass(&m, rigid, &s.root.motions)?;
        // Symmetric diagonal scaling: unit stiffness diagonal on the nodal unknowns, unit mass
        // on the root coordinates.
        let mut d = vec![1.0; nb + kb];
        for (i, di) in d.iter_mut().enumerate() {
            let (kd, md) = (k.diag(i), m.diag(i));
            let root = (nb..nb + k_root).contains(&i);
            let v = if !root || md <= 0.0 { kd } else { md };
            if !v.is_finite() || (!root && v <= 0.0) {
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
        let shortest_regular = (0..elems.len())
            .filter(|&e| star[e].is_none() || star[e + 1].is_none())
            .map(|e| nodes[e + 1] - nodes[e])
            .fold(1.0f64, f64::min);
        Ok(System {
            shortest_regular,
            nodes,
            elems,
            node_combo,
            bubbles,
            k,
            m,
            d,
            rigid,
            k_combo,
            elements,
            keep,
            spring,
        })
    }

    /// The strain energy form `xᵀ K y` of two vectors of scaled unknowns, evaluated element
    /// by element from the nodal differences that make the curvature and twist rate rather
    /// than through the matrix: a smooth field loses digits like 1/h² that way, like 1/h⁴
    /// through the matrix.
    pub fn strain(&self, x: &[f64], y: &[f64]) -> f64 {
        let val = |v: &[f64], c: &Combo| c.iter().map(|&(i, f)| f * self.d[i] * v[i]).sum::<f64>();
        let mut total = 0.0;
        for (e, kc) in self.k_combo.iter().enumerate() {
            let mut lx = [0.0; LOCAL];
            let mut ly = [0.0; LOCAL];
            for (c, &slot) in kc.iter().zip(&self.keep) {
                lx[slot] = val(x, c);
                ly[slot] = val(y, c);
            }
            total += self.elements[e].strain(&lx, &ly);
        }
        if let Some((i, v)) = self.spring {
            total += v * self.d[i] * x[i] * self.d[i] * y[i];
        }
        total
    }

    /// The displacement field of a vector of scaled unknowns.
    pub fn nodal(&self, x: &[f64]) -> Field {
        let val = |c: &Combo| c.iter().map(|&(i, v)| v * self.d[i] * x[i]).sum::<f64>();
        let values: Vec<[f64; 3]> = self
            .node_combo
            .iter()
            .map(|c| [val(&c[0]), val(&c[1]), val(&c[2])])
            .collect();
        let locals = self
            .bubbles
            .iter()
            .enumerate()
            .map(|(e, (b, t))| {
                let el = &self.elements[e];
                let nb = el.bending_unknowns();
                let mut l = [0.0; LOCAL];
                let (a, c) = (values[e], values[e + 1]);
                l[..4].copy_from_slice(&[a[0], a[1], c[0], c[1]]);
                for (j, &i) in b.iter().enumerate() {
                    l[4 + j] = self.d[i] * x[i];
                }
                l[nb] = a[2];
                l[nb + 1] = c[2];
                for (j, &i) in t.iter().enumerate() {
                    l[nb + 2 + j] = self.d[i] * x[i];
                }
                l
            })
            .collect();
        Field {
            nodes: self.nodes.clone(),
            elements: self.elements.clone(),
            locals,
        }
    }
}

/// Drop the rows and columns of the fields that are absent from the local element matrices,
/// so they match the local order of the combos.
fn compact(ke: &Local, me: &Local, keep: &[usize]) -> (Local, Local) {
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

/// A discrete displacement field: the local values of every element.
#[derive(Debug, Clone)]
pub struct Field {
    nodes: Vec<f64>,
    elements: Vec<Element>,
    locals: Vec<[f64; LOCAL]>,
}

impl Field {
    /// `(ŷ, φ)` at ξ.
    pub fn at(&self, xi: f64) -> (f64, f64) {
        let nodes = &self.nodes;
        let ne = nodes.len() - 1;
        let e = nodes.partition_point(|&x| x <= xi).clamp(1, ne) - 1;
        let (xa, xb) = (nodes[e], nodes[e + 1]);
        let t = ((xi - xa) / (xb - xa)).clamp(0.0, 1.0);
        self.elements[e].field(t, &self.locals[e])
    }
}

/// The mass of the free rigid motions must be positive definite.
fn check_rigid_mass(m: &Bordered, rigid: usize, motions: &[RigidMotion]) -> Result<(), FemError> {
    let c = &m.corner;
    for (r, &motion) in motions.iter().enumerate().take(rigid) {
        if c[r][r].is_nan() || c[r][r] <= 0.0 {
            return Err(FemError::MasslessRigidMotion { motion });
        }
    }
    if rigid == 2 {
        let det = c[0][0] * c[1][1] - c[0][1] * c[1][0];
        if det.is_nan() || det <= 1e-12 * c[0][0] * c[1][1] {
            return Err(FemError::MasslessRigidMotion {
                motion: RigidMotion::HeaveAndPitch,
            });
        }
    }
    Ok(())
}
