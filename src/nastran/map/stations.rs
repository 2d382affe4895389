//! The element ends as stations: section properties per element end, rounding to the
//! digits a deck holds, and the merging of ends that add nothing.

use std::collections::HashMap;

use nalgebra::Matrix3;

use super::frame::{Geometry, WingFrame};
use super::{COLLINEAR, ORIENTATION_TOLERANCE, short};
use crate::model::{Station, StationField};
use crate::nastran::bulk::{BeamDef, BeamKind, Bulk, Orientation, SectionStation, V3};
use crate::nastran::deck::Deck;
use crate::nastran::{DeckError, DeckProblem};

/// Significant digits an imported value keeps.
pub const DIGITS: usize = 13;

/// The value rounded to [`DIGITS`] significant digits: a large field holds 12 to 15, and a
/// value derived from two fields (a static moment from a mass and its offset, a position
/// from the axis frame's direction) carries their rounding, so what lies below is rounding
/// (0.09999999999999996 is 0.1, -0.9408000000000027 is -0.9408).
pub fn tidy(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    format!("{v:.*e}", DIGITS - 1).parse().unwrap_or(v)
}

pub(super) fn tidy_station(s: Station) -> Station {
    Station {
        x: tidy(s.x),
        m: tidy(s.m),
        me: tidy(s.me),
        im: tidy(s.im),
        ei: tidy(s.ei),
        gj: tidy(s.gj),
        chord: s.chord,
        ea: s.ea,
    }
}

/// Whether two stations at one grid have the same values (to rounding: 1e-12 of the larger),
/// so that the grid is no step.
pub(super) fn same_values(a: &Station, b: &Station) -> bool {
    StationField::BEAM.iter().all(|&f| {
        let (va, vb) = (a.get(f).unwrap_or(0.0), b.get(f).unwrap_or(0.0));
        (va - vb).abs() <= 1e-12 * va.abs().max(vb.abs())
    })
}

/// Whether b's values are the straight line between a's and c's.
pub(super) fn collinear(a: &Station, b: &Station, c: &Station) -> bool {
    let t = (b.x - a.x) / (c.x - a.x);
    [
        StationField::M,
        StationField::Me,
        StationField::Im,
        StationField::Ei,
        StationField::Gj,
    ]
    .iter()
    .all(|&f| {
        let (va, vb, vc) = (
            a.get(f).unwrap_or(0.0),
            b.get(f).unwrap_or(0.0),
            c.get(f).unwrap_or(0.0),
        );
        let line = va * (1.0 - t) + vc * t;
        let scale = va.abs().max(vb.abs()).max(vc.abs());
        (vb - line).abs() <= COLLINEAR * scale
    })
}

/// The stations of one element, inboard first.
pub(super) fn element_stations(
    geo: &Geometry,
    deck: &Deck,
    bulk: &Bulk,
    b: &BeamDef,
    wing: &WingFrame,
    wt: f64,
    xi_of: &HashMap<i64, f64>,
) -> Result<Vec<Station>, DeckError> {
    let c = &deck.cards[b.card];
    let sec = bulk.sections.get(&b.pid).ok_or_else(|| {
        c.field_error(
            1,
            "PID",
            DeckProblem::Undefined {
                what: "property",
                id: b.pid,
            },
        )
    })?;
    let pc = &deck.cards[sec.card];
    let expected = match b.kind {
        BeamKind::Bar => "PBAR",
        BeamKind::Beam => "PBEAM",
    };
    if pc.name != expected {
        return Err(c.field_error(
            1,
            "PID",
            DeckProblem::Property(if b.kind == BeamKind::Bar {
                "a CBAR needs a PBAR"
            } else {
                "a CBEAM needs a PBEAM"
            }),
        ));
    }
    let mat = bulk.materials.get(&sec.mid).ok_or_else(|| {
        pc.field_error(
            1,
            "MID",
            DeckProblem::Undefined {
                what: "material",
                id: sec.mid,
            },
        )
    })?;
    let mc = &deck.cards[mat.card];
    let (e, g) = match (mat.e, mat.g, mat.nu) {
        (Some(e), Some(g), _) => (e, g),
        (Some(e), None, Some(nu)) => (e, e / (2.0 * (1.0 + nu))),
        (None, Some(g), Some(nu)) => (2.0 * (1.0 + nu) * g, g),
        (Some(_), None, None) => return Err(mc.error(DeckProblem::NoShearModulus { mid: sec.mid })),
        _ => return Err(mc.field_error(1, "E", DeckProblem::Missing)),
    };
    let pa = geo.position(b.ga).unwrap_or_else(V3::zeros);
    let pb = geo.position(b.gb).unwrap_or_else(V3::zeros);
    let len = (pb - pa).norm();
    if !(len > 0.0 && len.is_finite()) {
        return Err(c.error(DeckProblem::ZeroLength { a: b.ga, b: b.gb }));
    }
    let ex = (pb - pa) / len;
    let v = match b.orientation {
        Orientation::Grid(g0) => {
            let p = geo.position(g0).ok_or_else(|| {
                c.field_error(
                    4,
                    "G0",
                    DeckProblem::Undefined {
                        what: "grid",
                        id: g0,
                    },
                )
            })?;
            p - pa
        }
        Orientation::Vector { v, basic } => {
            if basic {
                v
            } else {
                geo.displacement_axes(b.ga)
                    .unwrap_or_else(Matrix3::identity)
                    * v
            }
        }
    };
    let vp = v - ex * v.dot(&ex);
    if vp.norm() <= 1e-9 * v.norm().max(1e-300) {
        return Err(c.error(DeckProblem::OrientationAlongAxis));
    }
    let ey = vp.normalize();
    let ez = ex.cross(&ey);
    let cy = ey.dot(&wing.up).abs();
    let cz = ez.dot(&wing.up).abs();
    let vertical_is_1 = if cy >= ORIENTATION_TOLERANCE.cos() {
        true
    } else if cz >= ORIENTATION_TOLERANCE.cos() {
        false
    } else {
        let angle = cy.max(cz).clamp(-1.0, 1.0).acos().to_degrees();
        return Err(c.error(DeckProblem::Oblique {
            angle: short((angle * 1e3).round() / 1e3),
        }));
    };
    for s in &sec.stations {
        if s.i12 != 0.0 {
            return Err(pc.error(DeckProblem::ProductOfInertia {
                value: short(s.i12),
            }));
        }
    }
    let offset = |o: [f64; 2]| ey * o[0] + ez * o[1];
    let station = |s: &SectionStation| -> Station {
        let t = s.xb;
        let lin = |a: f64, b: f64| a * (1.0 - t) + b * t;
        let nsi = lin(sec.nsi[0], sec.nsi[1]);
        let mo = offset([
            lin(sec.m_offset[0][0], sec.m_offset[1][0]),
            lin(sec.m_offset[0][1], sec.m_offset[1][1]),
        ]);
        let no = offset([
            lin(sec.n_offset[0][0], sec.n_offset[1][0]),
            lin(sec.n_offset[0][1], sec.n_offset[1][1]),
        ]);
        let structural = mat.rho * s.a;
        let i_vert = if vertical_is_1 { s.i1 } else { s.i2 };
        Station {
            x: 0.0,
            m: wt * (structural + s.nsm),
            me: wt * (structural * no.dot(&wing.forward) + s.nsm * mo.dot(&wing.forward)),
            im: wt
                * (mat.rho * (s.i1 + s.i2)
                    + structural * no.norm_squared()
                    + nsi
                    + s.nsm * mo.norm_squared()),
            ei: e * i_vert,
            gj: g * s.j,
            chord: None,
            ea: None,
        }
    };
    let xa = xi_of.get(&b.ga).copied().unwrap_or(0.0);
    let xb = xi_of.get(&b.gb).copied().unwrap_or(0.0);
    let mut out: Vec<Station> = sec
        .stations
        .iter()
        .map(|s| {
            let mut st = station(s);
            st.x = xa + s.xb * (xb - xa);
            st
        })
        .collect();
    if xa > xb {
        out.reverse();
    }
    Ok(out)
}
