//! The model as a Nastran SOL 103 deck (`docs/method.md` §"Nastran stick models"), in large
//! field (16 characters, so values keep 12 to 15 significant digits and the import reads back
//! the model it came from):
//!
//! - `CORD2R 1`, the axis frame: 1 along the elastic axis (the right wing, swept back for
//!   Λ > 0), 2 forward, 3 up; every grid is given in it;
//! - one `GRID` per station position along the axis (root `1`, displacements in basic there,
//!   in the axis frame elsewhere) and one more where a point mass sits between stations;
//! - one `CBEAM` per interval, with a tapered `PBEAM`: end A and end B are the stations'
//!   values, with `MAT1` E = G = 1 so that I1 = I2 = EI and J = GJ; the mass per length as
//!   nonstructural mass NSM, its offset M2 = −e (element z points aft) and its own inertia
//!   NSI = Im − me²/m; shear flexibility off (K1 = K2 = 0);
//! - each point mass a `CONM2` (in the axis frame, I11 its inertia about its centre and the
//!   span axis, Im − me²/mass) on a grid at its centre, tied to the axis grid by an `RBE2`
//!   (123456);
//! - the half fuselage a `CONM2` at the root grid (basic: X1 = −eF, I11 = IFR, I22 = IFP −
//!   mF eF²);
//! - `SPC1 1`: the axial and in-plane freedoms (126) everywhere, which the beam model does not
//!   have, and at the root what the case fixes (symmetric: roll 4; antisymmetric: heave and
//!   pitch 35; cantilever 345);
//! - `EIGRL 1` and the case control that selects it; `PARAM COUPMASS 1` (consistent mass, as
//!   the beam model's) and `GRDPNT 0` (Nastran's mass summary about the root);
//! - `$wingmodes:` comments with what no card carries (name, analysis settings, aerodynamic
//!   data, point-mass names), which the import reads back.

use std::fmt::Write;

use super::annotate;
use super::number::format_real;
use crate::model::{Case, Model, Station};

/// How many modes the deck's EIGRL asks for.
pub const EIGRL_MODES: usize = 20;

/// A field of a card.
enum F {
    I(i64),
    R(f64),
    T(&'static str),
    B,
}

fn field(f: &F) -> String {
    match f {
        F::I(i) => i.to_string(),
        F::R(v) => format_real(*v, 16),
        F::T(t) => (*t).to_string(),
        F::B => String::new(),
    }
}

/// A card in large field: `NAME*` and four 16-character fields a line, continuation lines
/// starting with `*`.
fn card(out: &mut String, name: &str, fields: &[F]) {
    let mut head = format!("{name}*");
    for (k, chunk) in fields.chunks(4).enumerate() {
        if k > 0 {
            head = "*".into();
        }
        let _ = write!(out, "{head:<8}");
        for f in chunk {
            let _ = write!(out, "{:>16}", field(f));
        }
        out.push('\n');
    }
}

/// Characters of a name or file name kept in a comment line of the deck.
const NAME_CHARS: usize = 200;

/// A name as a deck may hold it: on one line, at most `max` characters (then `…`), with every
/// control character and bidirectional-override mark (an escape sequence, a bell, a NUL, a
/// right-to-left override in a model's name) shown as `?`, so that the deck neither acts on a
/// terminal that prints it nor reads differently from what it holds.
fn printable_name(s: &str, max: usize) -> String {
    let mut out: String = s
        .chars()
        .take(max)
        .map(|c| {
            if c.is_control() || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}') {
                '?'
            } else {
                c
            }
        })
        .collect();
    if s.chars().nth(max).is_some() {
        out.push('…');
    }
    out
}

/// The deck. `source` names where the model came from (a file name), for the comments.
pub fn deck(model: &Model, source: &str) -> String {
    let mut out = String::new();
    let case = model.analysis.case.unwrap_or_default();
    let clean = |s: &str| printable_name(s, NAME_CHARS);
    let _ = writeln!(
        out,
        "$ Nastran SOL 103 deck of the wingmodes model '{}'",
        clean(&model.name)
    );
    let _ = writeln!(
        out,
        "$ written by wingmodes {} from {}",
        env!("CARGO_PKG_VERSION"),
        clean(source)
    );
    let _ = writeln!(
        out,
        "$ one semispan, {} case; units: {}",
        case,
        if model.units.is_empty() {
            "the model's (consistent)".to_string()
        } else {
            clean(&model.units)
        }
    );
    out.push_str("$ CBEAM/PBEAM per station interval (E = G = 1: I1 = EI, J = GJ; mass as NSM),\n");
    out.push_str("$ CONM2 point masses on RBE2, the half fuselage at the root grid 1, axis frame CORD2R 1.\n");
    for l in annotate::lines(model) {
        let _ = writeln!(out, "${l}");
    }
    out.push_str("SOL 103\nCEND\n");
    let _ = writeln!(
        out,
        "TITLE = {}",
        clean(&model.name).chars().take(60).collect::<String>()
    );
    out.push_str("ECHO = NONE\nMETHOD = 1\nSPC = 1\nDISPLACEMENT(PLOT) = ALL\nBEGIN BULK\n");
    out.push_str("PARAM   COUPMASS       1\nPARAM   GRDPNT         0\n");
    card(
        &mut out,
        "EIGRL",
        &[F::I(1), F::B, F::B, F::I(EIGRL_MODES as i64)],
    );
    let (s, c) = model.sweep().sin_cos();
    out.push_str("$ the axis frame: 1 along the elastic axis, 2 forward, 3 up\n");
    card(
        &mut out,
        "CORD2R",
        &[
            F::I(1),
            F::I(0),
            F::R(0.0),
            F::R(0.0),
            F::R(0.0),
            F::R(0.0),
            F::R(0.0),
            F::R(1.0),
            F::R(s),
            F::R(c),
            F::R(0.0),
        ],
    );
    card(&mut out, "MAT1", &[F::I(1), F::R(1.0), F::R(1.0)]);

    // ---- axis grids and elements ----
    let l = model.semispan;
    let rows = &model.stations;
    let table = model.table();
    let mut positions: Vec<f64> = Vec::new();
    // (x at end A, values at A, x at B, values at B)
    let mut elements: Vec<(f64, Station, f64, Station)> = Vec::new();
    for k in 0..rows.len().saturating_sub(1) {
        let (a, b) = (&rows[k], &rows[k + 1]);
        if b.x <= a.x {
            continue;
        }
        let mut cuts: Vec<f64> = model
            .point_masses
            .iter()
            .map(|p| p.x)
            .filter(|&x| x > a.x && x < b.x)
            .collect();
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut prev = *a;
        for x in cuts {
            let mid = table.in_interval(k, x);
            elements.push((prev.x, prev, x, mid));
            prev = mid;
        }
        elements.push((prev.x, prev, b.x, *b));
    }
    for e in &elements {
        for x in [e.0, e.2] {
            if positions.last() != Some(&x) {
                positions.push(x);
            }
        }
    }
    let grid_of = |x: f64| {
        positions
            .iter()
            .position(|&p| p == x)
            .map_or(1, |i| i as i64 + 1)
    };
    out.push_str("$ the elastic axis: grid 1 is the root\n");
    for (i, &x) in positions.iter().enumerate() {
        let cd = if i == 0 { 0 } else { 1 };
        card(
            &mut out,
            "GRID",
            &[
                F::I(i as i64 + 1),
                F::I(1),
                F::R(x * l),
                F::R(0.0),
                F::R(0.0),
                F::I(cd),
            ],
        );
    }
    for (k, (xa, sa, xb, sb)) in elements.iter().enumerate() {
        let id = k as i64 + 1;
        let _ = writeln!(
            out,
            "$ x/L {} to {}",
            crate::model::num(*xa),
            crate::model::num(*xb)
        );
        card(
            &mut out,
            "CBEAM",
            &[
                F::I(id),
                F::I(id),
                F::I(grid_of(*xa)),
                F::I(grid_of(*xb)),
                F::R(0.0),
                F::R(0.0),
                F::R(1.0),
            ],
        );
        let own = |st: &Station| {
            if st.m > 0.0 {
                st.im - st.me * st.me / st.m
            } else {
                0.0
            }
        };
        let offset = |st: &Station| if st.m > 0.0 { -st.me / st.m } else { 0.0 };
        card(
            &mut out,
            "PBEAM",
            &[
                F::I(id),
                F::I(1),
                F::R(1.0),
                F::R(sa.ei),
                F::R(sa.ei),
                F::R(0.0),
                F::R(sa.gj),
                F::R(sa.m),
                F::T("YESA"),
                F::R(1.0),
                F::R(1.0),
                F::R(sb.ei),
                F::R(sb.ei),
                F::R(0.0),
                F::R(sb.gj),
                F::R(sb.m),
                F::R(0.0),
                F::R(0.0),
                F::B,
                F::B,
                F::R(own(sa)),
                F::R(own(sb)),
                F::B,
                F::B,
                F::R(0.0),
                F::R(offset(sa)),
                F::R(0.0),
                F::R(offset(sb)),
            ],
        );
    }

    // ---- point masses and the fuselage ----
    let n_elem = elements.len() as i64;
    let mut next_grid = positions.len() as i64 + 1;
    let mut next_eid = n_elem + 1;
    for p in &model.point_masses {
        let _ = writeln!(out, "$ point mass '{}'", clean(&p.name));
        let axis = grid_of(p.x);
        let (carrier, e) = if p.mass > 0.0 {
            let e = p.me / p.mass;
            let g = next_grid;
            next_grid += 1;
            card(
                &mut out,
                "GRID",
                &[F::I(g), F::I(1), F::R(p.x * l), F::R(e), F::R(0.0), F::I(1)],
            );
            card(
                &mut out,
                "RBE2",
                &[F::I(next_eid), F::I(axis), F::I(123456), F::I(g)],
            );
            next_eid += 1;
            (g, e)
        } else {
            (axis, 0.0)
        };
        let own = if p.mass > 0.0 { p.im - p.me * e } else { p.im };
        card(
            &mut out,
            "CONM2",
            &[
                F::I(next_eid),
                F::I(carrier),
                F::I(1),
                F::R(p.mass),
                F::B,
                F::B,
                F::B,
                F::B,
                F::R(own),
            ],
        );
        next_eid += 1;
    }
    let f = &model.fuselage;
    if !f.is_zero() {
        out.push_str("$ the half fuselage (x aft: its centre of gravity at X1 = -e)\n");
        card(
            &mut out,
            "CONM2",
            &[
                F::I(next_eid),
                F::I(1),
                F::I(0),
                F::R(f.mass),
                F::R(-f.e),
                F::R(0.0),
                F::R(0.0),
                F::B,
                F::R(f.roll_inertia),
                F::R(0.0),
                F::R(f.pitch_inertia - f.mass * f.e * f.e),
            ],
        );
    }

    // ---- constraints ----
    out.push_str("$ axial and in-plane freedoms (not in the beam model), and the root\n");
    let root = match case {
        Case::Symmetric => 1246,
        Case::Antisymmetric => 12356,
        Case::Cantilever => 123456,
    };
    card(&mut out, "SPC1", &[F::I(1), F::I(root), F::I(1)]);
    if positions.len() > 1 {
        let mut fields = vec![F::I(1), F::I(126)];
        fields.push(F::I(2));
        if positions.len() > 2 {
            fields.push(F::T("THRU"));
            fields.push(F::I(positions.len() as i64));
        }
        card(&mut out, "SPC1", &fields);
    }
    out.push_str("ENDDATA\n");
    out
}
