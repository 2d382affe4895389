//! Where the nodes of the meshes go: breakpoints at stations (all of a short table, the steps
//! and largest kinks of a long one) and point masses, the base intervals between them and their
//! anchoring, and the element degrees (`docs/method.md` §"Finite-element reference model": Mesh).

use super::scaled::{Coef, MERGE, Scaled};

/// The most stations that are all nodes of every mesh. A longer table (one that reads a smooth
/// distribution at many rows) keeps as nodes its steps and its largest kinks (at most
/// [`MAX_KINK_NODES`], each a change of slope of at least [`KINK_NODE`] of a property's scale
/// per unit ξ); its other rows fall inside elements, whose integrals follow every row.
pub const MAX_STATION_NODES: usize = 256;
/// The most kinks a long table keeps as nodes.
pub const MAX_KINK_NODES: usize = 64;
/// A kink of a long table smaller than this (relative slope change per unit ξ) is not a node.
const KINK_NODE: f64 = 0.05;

/// Station positions that are nodes of the mesh: all of them for a table of at most
/// [`MAX_STATION_NODES`] rows; otherwise every step and the largest kinks (relative slope
/// change of any property per unit ξ), at most [`MAX_STATION_NODES`] of them.
fn station_nodes(s: &Scaled) -> Vec<f64> {
    let st = &s.stations;
    if st.len() <= MAX_STATION_NODES {
        return st.iter().map(|p| p.0).collect();
    }
    let props: [fn(&Coef) -> f64; 5] = [|c| c.m, |c| c.me, |c| c.im, |c| c.ei, |c| c.gj];
    let scale: Vec<f64> = props
        .iter()
        .map(|f| st.iter().map(|p| f(&p.1).abs()).fold(0.0, f64::max))
        .collect();
    let mut steps = Vec::new();
    let mut kinks: Vec<(f64, f64)> = Vec::new();
    let mut i = 1;
    while i + 1 < st.len() {
        let x = st[i].0;
        // The rows at this x: i..=j.
        let mut j = i;
        while j + 1 < st.len() && st[j + 1].0 == x {
            j += 1;
        }
        if j + 1 >= st.len() {
            break;
        }
        let (l, r) = (&st[i - 1], &st[j + 1]);
        let mut size = 0.0f64;
        let mut step = false;
        for (f, &sc) in props.iter().zip(&scale) {
            if sc == 0.0 {
                continue;
            }
            if f(&st[i].1) != f(&st[j].1) {
                step = true;
            }
            let sl = (f(&st[i].1) - f(&l.1)) / (x - l.0);
            let sr = (f(&r.1) - f(&st[j].1)) / (r.0 - x);
            size = size.max((sr - sl).abs() / sc);
        }
        if step {
            steps.push(x);
        } else if size >= KINK_NODE {
            kinks.push((x, size));
        }
        i = j + 1;
    }
    kinks.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.total_cmp(&b.0)));
    kinks.truncate(MAX_KINK_NODES);
    let mut out = vec![0.0, 1.0];
    out.extend(steps);
    out.extend(kinks.into_iter().map(|k| k.0));
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// Breakpoints and the base intervals between them.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Point masses (indices into `Scaled::lumps`) at each breakpoint.
    pub lumps_at: Vec<Vec<usize>>,
    /// Nodes of each base interval on the coarsest mesh (both ends included), and whether its
    /// nodes are measured from an anchor (a short interval, or one much stiffer than the rest).
    pub base: Vec<(Vec<f64>, bool)>,
}

/// A base interval shorter than this fraction of the target element length is anchored (see
/// the module docs).
const SHORT: f64 = 0.25;
/// So is one whose elements are stiffer than this many times the softest elements of the wing
/// (bending `EI/h³`, twist `GJ/h`): in absolute unknowns their large entries would cancel
/// against the small effective stiffness of the soft part.
const STIFF: f64 = 1e3;

impl Plan {
    /// `elements`: the target number of elements over the span (for the wave resolution) on
    /// the coarsest mesh.
    pub fn new(s: &Scaled, elements: usize) -> Plan {
        let mut cand: Vec<(f64, bool)> = station_nodes(s).into_iter().map(|x| (x, true)).collect();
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
        let h = 1.0 / elements.max(1) as f64;
        let mut base: Vec<(Vec<f64>, bool)> = breaks
            .windows(2)
            .map(|w| {
                let len = w[1] - w[0];
                if len < SHORT * h {
                    (vec![w[0], w[1]], true)
                } else {
                    let n = ((len / h - 1e-9).ceil() as usize).max(1);
                    let nodes = (0..=n)
                        .map(|k| {
                            if k == n {
                                w[1]
                            } else {
                                w[0] + len * k as f64 / n as f64
                            }
                        })
                        .collect();
                    (nodes, false)
                }
            })
            .collect();
        // Element stiffness scales: the largest in each interval, and the softest anywhere.
        let scales: Vec<(f64, f64)> = base
            .iter()
            .map(|(nodes, _)| {
                let he = (nodes[1] - nodes[0]).max(f64::MIN_POSITIVE);
                let (a, b) = (nodes[0], nodes[nodes.len() - 1]);
                let (ca, cb) = (s.coef_at(a, false), s.coef_at(b, true));
                (ca.ei.max(cb.ei) / he.powi(3), ca.gj.max(cb.gj) / he)
            })
            .collect();
        let soft = base
            .iter()
            .map(|(nodes, _)| {
                let he = nodes[1] - nodes[0];
                let (a, b) = (nodes[0], nodes[nodes.len() - 1]);
                let (ca, cb) = (s.coef_at(a, false), s.coef_at(b, true));
                (ca.ei.min(cb.ei) / he.powi(3), ca.gj.min(cb.gj) / he)
            })
            .fold((f64::INFINITY, f64::INFINITY), |m, v| {
                (m.0.min(v.0), m.1.min(v.1))
            });
        for (b, sc) in base.iter_mut().zip(&scales) {
            if (s.bending && sc.0 > STIFF * soft.0) || (s.torsion && sc.1 > STIFF * soft.1) {
                b.1 = true;
            }
        }
        Plan { lumps_at, base }
    }
}

/// Polynomial degrees of the elements, named by the order of their eigenvalue error in the
/// element length h.
///
/// Bending elements carry deflection and slope at both nodes and a bending moment `EI y''`
/// that is a polynomial of degree 1, 2 or 3 (no, one or two interior bubbles); twist elements
/// carry the twist at both nodes and a torque `GJ φ'` of degree 1, 2 or 3 (one, two or three
/// bubbles: with the torque of degree d the twist of a uniform element has degree d + 1).
/// With constant stiffness these are the polynomial elements of degree p = 3, 4, 5 in
/// bending and 2, 3, 4 in twist, whose eigenvalue errors go as h^(2(p−1)) and h^(2p): the
/// pairs are matched, h⁴, h⁶ and h⁸.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Order {
    /// Linear moment (cubic Hermite bending), linear torque (quadratic twist).
    H4,
    /// Quadratic moment, quadratic torque.
    H6,
    /// Cubic moment, cubic torque.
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

    pub(super) fn bending_bubbles(self) -> usize {
        match self {
            Order::H4 => 0,
            Order::H6 => 1,
            Order::H8 => 2,
        }
    }

    pub(super) fn twist_bubbles(self) -> usize {
        match self {
            Order::H4 => 1,
            Order::H6 => 2,
            Order::H8 => 3,
        }
    }
}
