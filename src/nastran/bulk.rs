//! The bulk data a stick model is made of, typed: coordinate systems (CORD2R, CORD2C, CORD2S),
//! GRID, CBAR/CBEAM, PBAR/PBEAM, MAT1, CONM2, RBE2/RBAR, SPC1/SPC/SPCADD and PARAM WTMASS.
//! Cards that carry stiffness or mass and are not among these are refused by name (they would
//! change the answer); every other card is counted as ignored.

use std::collections::{BTreeMap, HashMap};

use nalgebra::Vector3;

use super::deck::{Card, Deck};
use crate::nastran::{DeckError, DeckProblem};

pub type V3 = Vector3<f64>;

/// Cards that carry stiffness or mass which the beam model cannot take.
const UNMAPPED: &[(&str, &str)] = &[
    ("CELAS1", "spring stiffness"),
    ("CELAS2", "spring stiffness"),
    ("CELAS3", "spring stiffness"),
    ("CELAS4", "spring stiffness"),
    ("CBUSH", "spring stiffness"),
    ("CBUSH1D", "spring stiffness"),
    ("CBUSH2D", "spring stiffness"),
    ("CGAP", "gap stiffness"),
    ("CROD", "axial and torsion stiffness"),
    ("CONROD", "axial and torsion stiffness"),
    ("CTUBE", "axial and torsion stiffness"),
    ("CBEND", "curved-beam stiffness"),
    ("CSHEAR", "shear-panel stiffness"),
    ("CQUAD4", "shell stiffness and mass"),
    ("CQUAD8", "shell stiffness and mass"),
    ("CQUADR", "shell stiffness and mass"),
    ("CTRIA3", "shell stiffness and mass"),
    ("CTRIA6", "shell stiffness and mass"),
    ("CTRIAR", "shell stiffness and mass"),
    ("CHEXA", "solid stiffness and mass"),
    ("CPENTA", "solid stiffness and mass"),
    ("CTETRA", "solid stiffness and mass"),
    ("CMASS1", "scalar mass"),
    ("CMASS2", "scalar mass"),
    ("CMASS3", "scalar mass"),
    ("CMASS4", "scalar mass"),
    ("CONM1", "a 6x6 mass matrix"),
    ("GENEL", "general stiffness"),
    ("DMIG", "direct matrix input"),
    ("CWELD", "connector stiffness"),
    ("CFAST", "connector stiffness"),
    ("PBARL", "a bar section by dimensions (give it as PBAR)"),
    ("PBEAML", "a beam section by dimensions (give it as PBEAM)"),
    ("PBEAM3", "a three-node beam section"),
    ("CBEAM3", "three-node beam stiffness"),
];

/// A coordinate-system card, as given.
#[derive(Debug, Clone)]
pub struct CoordDef {
    pub kind: CoordKind,
    pub rid: i64,
    pub a: V3,
    pub b: V3,
    pub c: V3,
    pub card: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordKind {
    Rectangular,
    Cylindrical,
    Spherical,
}

#[derive(Debug, Clone)]
pub struct GridDef {
    pub cp: i64,
    pub x: V3,
    pub cd: i64,
    pub card: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BeamKind {
    Bar,
    Beam,
}

/// The orientation vector of a CBAR/CBEAM.
#[derive(Debug, Clone, Copy)]
pub enum Orientation {
    /// Components, in the displacement system of GA (or basic, OFFT `B..`).
    Vector { v: V3, basic: bool },
    /// From GA towards grid G0.
    Grid(i64),
}

#[derive(Debug, Clone)]
pub struct BeamDef {
    pub kind: BeamKind,
    pub pid: i64,
    pub ga: i64,
    pub gb: i64,
    pub orientation: Orientation,
    pub card: usize,
}

/// One station of a beam section: at `xb` (0 at end A, 1 at end B) along the element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionStation {
    pub xb: f64,
    pub a: f64,
    pub i1: f64,
    pub i2: f64,
    pub i12: f64,
    pub j: f64,
    pub nsm: f64,
}

/// PBAR or PBEAM: the stations (one for a PBAR, two or more for a PBEAM), and the end values
/// of the nonstructural inertia and of the mass and neutral-axis offsets (element y, z).
#[derive(Debug, Clone)]
pub struct SectionDef {
    pub mid: i64,
    pub stations: Vec<SectionStation>,
    pub nsi: [f64; 2],
    pub m_offset: [[f64; 2]; 2],
    pub n_offset: [[f64; 2]; 2],
    /// Shear factors K1, K2 that are not zero (PBEAM: shear flexibility, which the beam model
    /// neglects).
    pub shear_flexible: bool,
    pub card: usize,
}

#[derive(Debug, Clone)]
pub struct MaterialDef {
    pub e: Option<f64>,
    pub g: Option<f64>,
    pub nu: Option<f64>,
    pub rho: f64,
    pub card: usize,
}

#[derive(Debug, Clone)]
pub struct MassDef {
    pub eid: i64,
    pub grid: i64,
    pub cid: i64,
    pub m: f64,
    pub x: V3,
    /// I11, I21, I22, I31, I32, I33.
    pub inertia: [f64; 6],
    pub card: usize,
}

/// A rigid link: `dependent` grids follow `independent` in the components given.
#[derive(Debug, Clone)]
pub struct RigidDef {
    pub independent: i64,
    pub dependents: Vec<(i64, String)>,
    pub card: usize,
}

/// A constraint of one SPC set: components at grids.
#[derive(Debug, Clone)]
pub struct ConstraintDef {
    pub sid: i64,
    pub components: String,
    pub grids: Vec<i64>,
    pub card: usize,
}

/// The typed bulk data, and what was ignored.
#[derive(Debug, Clone, Default)]
pub struct Bulk {
    pub coords: HashMap<i64, CoordDef>,
    pub grids: BTreeMap<i64, GridDef>,
    pub beams: Vec<BeamDef>,
    pub sections: HashMap<i64, SectionDef>,
    pub materials: HashMap<i64, MaterialDef>,
    pub masses: Vec<MassDef>,
    pub rigids: Vec<RigidDef>,
    pub constraints: Vec<ConstraintDef>,
    pub spcadd: HashMap<i64, (Vec<i64>, usize)>,
    pub wtmass: f64,
    /// Cards not used, by name, with their count.
    pub ignored: BTreeMap<String, usize>,
}

fn vec3(card: &Card, i: usize, names: [&'static str; 3]) -> Result<V3, DeckError> {
    Ok(V3::new(
        card.real_or(i, names[0], 0.0)?,
        card.real_or(i + 1, names[1], 0.0)?,
        card.real_or(i + 2, names[2], 0.0)?,
    ))
}

/// Integer list fields from `start` on, with `G1 THRU G2` ranges; stops at the first blank
/// after the list (or at a real, such as RBE2's ALPHA).
fn id_list(card: &Card, start: usize, what: &'static str) -> Result<Vec<i64>, DeckError> {
    let mut out = Vec::new();
    let mut i = start;
    while i < card.len() {
        let t = card.text(i);
        if t.is_empty() {
            i += 1;
            continue;
        }
        if t.eq_ignore_ascii_case("THRU") {
            let lo = *out
                .last()
                .ok_or_else(|| card.field_error(i, what, DeckProblem::Missing))?;
            let hi = card.req_int(i + 1, what)?;
            if hi - lo > 1_000_000 {
                return Err(card.field_error(
                    i + 1,
                    what,
                    DeckProblem::BadNumber {
                        text: card.text(i + 1).into(),
                        expected: "a range of at most 1,000,000 grids",
                    },
                ));
            }
            out.extend(lo + 1..=hi);
            i += 2;
            continue;
        }
        if t.contains('.') {
            break;
        }
        out.push(card.req_int(i, what)?);
        i += 1;
    }
    Ok(out)
}

impl Bulk {
    pub fn of(deck: &Deck) -> Result<Bulk, DeckError> {
        let mut b = Bulk {
            wtmass: 1.0,
            ..Bulk::default()
        };
        let cards = &deck.cards;
        let dup = |what: &'static str, id: i64, here: &Card, other: &Card| {
            here.error(DeckProblem::Duplicate {
                what,
                id,
                other: other.location().to_string(),
            })
        };
        for (k, c) in cards.iter().enumerate() {
            match c.name.as_str() {
                "GRID" => {
                    let id = c.req_int(0, "ID")?;
                    let g = GridDef {
                        cp: c.int(1, "CP")?.unwrap_or(0),
                        x: vec3(c, 2, ["X1", "X2", "X3"])?,
                        cd: c.int(5, "CD")?.unwrap_or(0),
                        card: k,
                    };
                    if let Some(o) = b.grids.insert(id, g) {
                        return Err(dup("grid", id, c, &cards[o.card]));
                    }
                }
                "CORD2R" | "CORD2C" | "CORD2S" => {
                    let id = c.req_int(0, "CID")?;
                    let kind = match c.name.as_str() {
                        "CORD2R" => CoordKind::Rectangular,
                        "CORD2C" => CoordKind::Cylindrical,
                        _ => CoordKind::Spherical,
                    };
                    let d = CoordDef {
                        kind,
                        rid: c.int(1, "RID")?.unwrap_or(0),
                        a: vec3(c, 2, ["A1", "A2", "A3"])?,
                        b: vec3(c, 5, ["B1", "B2", "B3"])?,
                        c: vec3(c, 8, ["C1", "C2", "C3"])?,
                        card: k,
                    };
                    if let Some(o) = b.coords.insert(id, d) {
                        return Err(dup("coordinate system", id, c, &cards[o.card]));
                    }
                }
                "CBAR" | "CBEAM" => {
                    let eid = c.req_int(0, "EID")?;
                    let kind = if c.name == "CBAR" {
                        BeamKind::Bar
                    } else {
                        BeamKind::Beam
                    };
                    let offt = c.text(7).to_ascii_uppercase();
                    let orientation = if !c.is_blank(4) && !c.text(4).contains('.') {
                        Orientation::Grid(c.req_int(4, "G0")?)
                    } else {
                        let v = vec3(c, 4, ["X1", "X2", "X3"])?;
                        let basic = offt.starts_with('B');
                        Orientation::Vector { v, basic }
                    };
                    // PA, PB (pin flags) and the offsets W1A..W3B
                    if !c.is_blank(8) || !c.is_blank(9) {
                        return Err(c.error(DeckProblem::Offsets {
                            what: "pin flags PA/PB",
                        }));
                    }
                    for i in 10..16 {
                        if c.real_or(i, "offset", 0.0)? != 0.0 {
                            return Err(c.error(DeckProblem::Offsets {
                                what: "offsets W1A..W3B",
                            }));
                        }
                    }
                    b.beams.push(BeamDef {
                        kind,
                        pid: c.int(1, "PID")?.unwrap_or(eid),
                        ga: c.req_int(2, "GA")?,
                        gb: c.req_int(3, "GB")?,
                        orientation,
                        card: k,
                    });
                }
                "PBAR" => {
                    let pid = c.req_int(0, "PID")?;
                    let i12 = c.real_or(18, "I12", 0.0)?;
                    let s = SectionStation {
                        xb: 0.0,
                        a: c.real_or(2, "A", 0.0)?,
                        i1: c.real_or(3, "I1", 0.0)?,
                        i2: c.real_or(4, "I2", 0.0)?,
                        i12,
                        j: c.real_or(5, "J", 0.0)?,
                        nsm: c.real_or(6, "NSM", 0.0)?,
                    };
                    let d = SectionDef {
                        mid: c.req_int(1, "MID")?,
                        stations: vec![s, SectionStation { xb: 1.0, ..s }],
                        nsi: [0.0; 2],
                        m_offset: [[0.0; 2]; 2],
                        n_offset: [[0.0; 2]; 2],
                        shear_flexible: false,
                        card: k,
                    };
                    if let Some(o) = b.sections.insert(pid, d) {
                        return Err(dup("property", pid, c, &cards[o.card]));
                    }
                }
                "PBEAM" => {
                    let pid = c.req_int(0, "PID")?;
                    let d = pbeam(c, k)?;
                    if let Some(o) = b.sections.insert(pid, d) {
                        return Err(dup("property", pid, c, &cards[o.card]));
                    }
                }
                "MAT1" => {
                    let mid = c.req_int(0, "MID")?;
                    let d = MaterialDef {
                        e: c.real(1, "E")?,
                        g: c.real(2, "G")?,
                        nu: c.real(3, "NU")?,
                        rho: c.real_or(4, "RHO", 0.0)?,
                        card: k,
                    };
                    if let Some(o) = b.materials.insert(mid, d) {
                        return Err(dup("material", mid, c, &cards[o.card]));
                    }
                }
                "CONM2" => {
                    let mut inertia = [0.0; 6];
                    for (n, slot) in inertia.iter_mut().enumerate() {
                        *slot =
                            c.real_or(8 + n, ["I11", "I21", "I22", "I31", "I32", "I33"][n], 0.0)?;
                    }
                    b.masses.push(MassDef {
                        eid: c.req_int(0, "EID")?,
                        grid: c.req_int(1, "G")?,
                        cid: c.int(2, "CID")?.unwrap_or(0),
                        m: c.real_or(3, "M", 0.0)?,
                        x: vec3(c, 4, ["X1", "X2", "X3"])?,
                        inertia,
                        card: k,
                    });
                }
                "RBE2" => {
                    let gn = c.req_int(1, "GN")?;
                    let cm = c.req_int(2, "CM")?.to_string();
                    let gms = id_list(c, 3, "GM")?;
                    b.rigids.push(RigidDef {
                        independent: gn,
                        dependents: gms.into_iter().map(|g| (g, cm.clone())).collect(),
                        card: k,
                    });
                }
                "RBAR" => {
                    let ga = c.req_int(1, "GA")?;
                    let gb = c.req_int(2, "GB")?;
                    let comp = |i, what| -> Result<String, DeckError> {
                        Ok(c.int(i, what)?.map(|v| v.to_string()).unwrap_or_default())
                    };
                    let (cna, cnb, cma, cmb) = (
                        comp(3, "CNA")?,
                        comp(4, "CNB")?,
                        comp(5, "CMA")?,
                        comp(6, "CMB")?,
                    );
                    let all = |s: &str| (1..=6).all(|d| s.contains(char::from(b'0' + d)));
                    let (ind, dep, cm) = if all(&cna) && cnb.is_empty() {
                        (ga, gb, cmb)
                    } else if all(&cnb) && cna.is_empty() {
                        (gb, ga, cma)
                    } else {
                        return Err(c.error(DeckProblem::RigidComponents {
                            grid: gb,
                            components: format!("CNA {cna}, CNB {cnb}"),
                        }));
                    };
                    b.rigids.push(RigidDef {
                        independent: ind,
                        dependents: vec![(dep, cm)],
                        card: k,
                    });
                }
                "SPC1" => {
                    b.constraints.push(ConstraintDef {
                        sid: c.req_int(0, "SID")?,
                        components: c.req_int(1, "C")?.to_string(),
                        grids: id_list(c, 2, "G")?,
                        card: k,
                    });
                }
                "SPC" => {
                    let sid = c.req_int(0, "SID")?;
                    for pair in [1usize, 4] {
                        if c.is_blank(pair) {
                            continue;
                        }
                        b.constraints.push(ConstraintDef {
                            sid,
                            components: c
                                .int(pair + 1, "C")?
                                .map(|v| v.to_string())
                                .unwrap_or_default(),
                            grids: vec![c.req_int(pair, "G")?],
                            card: k,
                        });
                    }
                }
                "SPCADD" => {
                    let sid = c.req_int(0, "SID")?;
                    b.spcadd.insert(sid, (id_list(c, 1, "S")?, k));
                }
                "PARAM" if c.text(0).eq_ignore_ascii_case("WTMASS") => {
                    b.wtmass = c
                        .real(1, "WTMASS")?
                        .ok_or_else(|| c.field_error(1, "WTMASS", DeckProblem::Missing))?;
                }
                name => {
                    if let Some((_, what)) = UNMAPPED.iter().find(|(n, _)| *n == name) {
                        return Err(c.error(DeckProblem::Unmapped {
                            card: name.to_string(),
                            what,
                        }));
                    }
                    *b.ignored.entry(name.to_string()).or_default() += 1;
                }
            }
        }
        Ok(b)
    }
}

/// PBEAM: the first line (end A), an optional stress line, station lines (`SO`, X/XB, A, I1,
/// I2, I12, J, NSM; `YES` is followed by its stress line), then optionally the K1 line (K1
/// K2 S1 S2 NSI(A) NSI(B) CW(A) CW(B)) and the M1 line (M1(A) M2(A) M1(B) M2(B) N1(A) N2(A)
/// N1(B) N2(B)). Blank values at end B are end A's.
fn pbeam(c: &Card, k: usize) -> Result<SectionDef, DeckError> {
    let line = |n: usize| -> Vec<&str> { (0..8).map(|j| c.text(8 * n + j)).collect() };
    let lines = c.len().div_ceil(8);
    let a = SectionStation {
        xb: 0.0,
        a: c.real_or(2, "A(A)", 0.0)?,
        i1: c.real_or(3, "I1(A)", 0.0)?,
        i2: c.real_or(4, "I2(A)", 0.0)?,
        i12: c.real_or(5, "I12(A)", 0.0)?,
        j: c.real_or(6, "J(A)", 0.0)?,
        nsm: c.real_or(7, "NSM(A)", 0.0)?,
    };
    let mut stations = vec![a];
    let is_so = |t: &str| matches!(t.to_ascii_uppercase().as_str(), "YES" | "YESA" | "NO");
    let mut n = 1;
    // the optional stress-recovery line of end A
    if n < lines && !is_so(line(n)[0]) && lines > n + 1 && is_so(line(n + 1)[0]) {
        n += 1;
    }
    while n < lines && is_so(line(n)[0]) {
        let base = 8 * n;
        let prev = *stations.last().unwrap_or(&a);
        let xb = c
            .real(base + 1, "X/XB")?
            .ok_or_else(|| c.field_error(base + 1, "X/XB", DeckProblem::Missing))?;
        let value = |i: usize, what, fallback: f64| c.real_or(base + i, what, fallback);
        stations.push(SectionStation {
            xb,
            a: value(2, "A", prev.a)?,
            i1: value(3, "I1", prev.i1)?,
            i2: value(4, "I2", prev.i2)?,
            i12: value(5, "I12", prev.i12)?,
            j: value(6, "J", prev.j)?,
            nsm: value(7, "NSM", prev.nsm)?,
        });
        let so = line(n)[0].to_ascii_uppercase();
        n += if so == "YES" { 2 } else { 1 };
    }
    if stations.last().is_none_or(|s| s.xb != 1.0) {
        // no end B given: end B is end A
        if stations.len() > 1 {
            return Err(c.error(DeckProblem::Property(
                "PBEAM: the last station must be at X/XB = 1.0",
            )));
        }
        stations.push(SectionStation { xb: 1.0, ..a });
    }
    if stations.windows(2).any(|w| w[1].xb <= w[0].xb) || stations.iter().any(|s| s.xb < 0.0) {
        return Err(c.error(DeckProblem::Property(
            "PBEAM: the stations' X/XB must increase from 0 to 1",
        )));
    }
    let (mut k1, mut k2) = (1.0, 1.0);
    let mut nsi = [0.0; 2];
    let mut cw = [0.0; 2];
    let mut m_offset = [[0.0; 2]; 2];
    let mut n_offset = [[0.0; 2]; 2];
    if n < lines {
        let b = 8 * n;
        k1 = c.real_or(b, "K1", 1.0)?;
        k2 = c.real_or(b + 1, "K2", 1.0)?;
        nsi[0] = c.real_or(b + 4, "NSI(A)", 0.0)?;
        nsi[1] = c.real_or(b + 5, "NSI(B)", nsi[0])?;
        cw[0] = c.real_or(b + 6, "CW(A)", 0.0)?;
        cw[1] = c.real_or(b + 7, "CW(B)", cw[0])?;
        n += 1;
    }
    if n < lines {
        let b = 8 * n;
        m_offset[0] = [c.real_or(b, "M1(A)", 0.0)?, c.real_or(b + 1, "M2(A)", 0.0)?];
        m_offset[1] = [
            c.real_or(b + 2, "M1(B)", m_offset[0][0])?,
            c.real_or(b + 3, "M2(B)", m_offset[0][1])?,
        ];
        n_offset[0] = [
            c.real_or(b + 4, "N1(A)", 0.0)?,
            c.real_or(b + 5, "N2(A)", 0.0)?,
        ];
        n_offset[1] = [
            c.real_or(b + 6, "N1(B)", n_offset[0][0])?,
            c.real_or(b + 7, "N2(B)", n_offset[0][1])?,
        ];
    }
    let _ = cw; // warping is outside St-Venant torsion: ignored
    Ok(SectionDef {
        mid: c.req_int(1, "MID")?,
        stations,
        nsi,
        m_offset,
        n_offset,
        shear_flexible: k1 != 0.0 || k2 != 0.0,
        card: k,
    })
}
