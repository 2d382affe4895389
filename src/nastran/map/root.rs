//! The root: masses in basic, the half fuselage summed from the masses at the root grid, and
//! the case the root constraints give.

use std::collections::HashMap;

use nalgebra::Matrix3;

use super::frame::{Geometry, WingFrame};
use crate::model::{Case, Fuselage};
use crate::nastran::bulk::{Bulk, ConstraintDef, MassDef, V3};
use crate::nastran::deck::Deck;
use crate::nastran::{DeckError, DeckLocation, DeckProblem};

/// A CONM2's centre of gravity and inertia tensor (about it), both in basic.
pub(super) fn mass_in_basic(geo: &Geometry, m: &MassDef) -> Option<(V3, Matrix3<f64>)> {
    let [i11, i21, i22, i31, i32, i33] = m.inertia;
    let j = Matrix3::new(i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33);
    let p = geo.position(m.grid)?;
    if m.cid == -1 {
        return Some((m.x, j));
    }
    let r = geo.frame(m.cid)?.axes_at(p);
    Some((p + r * m.x, r * j * r.transpose()))
}

/// The masses at the root grid, summed as the half fuselage
/// (`docs/method.md` §"Physical model"): forward is −x, pitch about y and roll about x through the root point.
#[derive(Default)]
pub(super) struct FuselageSum {
    pub(super) mass: f64,
    pub(super) moment: f64,
    pub(super) pitch: f64,
    pub(super) roll: f64,
    pub(super) lateral: bool,
}

impl FuselageSum {
    pub(super) fn add(&mut self, m: f64, r: V3, j: &Matrix3<f64>) {
        self.mass += m;
        self.moment += m * -r.x;
        self.pitch += j[(1, 1)] + m * (r.x * r.x + r.z * r.z);
        self.roll += j[(0, 0)] + m * (r.y * r.y + r.z * r.z);
        if m != 0.0 && r.y.abs() > 1e-12 * r.norm().max(1.0) {
            self.lateral = true;
        }
    }

    pub(super) fn fuselage(&self) -> Fuselage {
        Fuselage {
            mass: self.mass,
            e: if self.mass > 0.0 {
                self.moment / self.mass
            } else {
                0.0
            },
            pitch_inertia: self.pitch,
            roll_inertia: self.roll,
        }
    }
}

/// The case the root constraints give; `None` when nothing is fixed there.
pub(super) fn root_case(
    deck: &Deck,
    bulk: &Bulk,
    geo: &Geometry,
    root: i64,
    wing: &WingFrame,
    xi_of: &HashMap<i64, f64>,
    carried: &HashMap<i64, (i64, String, usize)>,
) -> Result<Option<Case>, DeckError> {
    let cards = &deck.cards;
    let mut sets: Vec<i64> = bulk.constraints.iter().map(|c| c.sid).collect();
    sets.extend(bulk.spcadd.keys());
    sets.sort_unstable();
    sets.dedup();
    let chosen = match deck.spc_set {
        Some(s) => {
            if !sets.contains(&s) {
                return Err(DeckError {
                    at: DeckLocation {
                        file: deck.name.clone(),
                        ..DeckLocation::default()
                    },
                    problem: DeckProblem::NoSpcSet(s),
                });
            }
            Some(s)
        }
        None => {
            // a set that an SPCADD gathers is not a candidate on its own
            let top: Vec<i64> = sets
                .iter()
                .copied()
                .filter(|s| !bulk.spcadd.values().any(|(l, _)| l.contains(s)))
                .collect();
            match top.len() {
                0 => None,
                1 => Some(top[0]),
                _ => {
                    return Err(DeckError {
                        at: DeckLocation {
                            file: deck.name.clone(),
                            ..DeckLocation::default()
                        },
                        problem: DeckProblem::SpcSets {
                            sets: top
                                .iter()
                                .map(|s| s.to_string())
                                .collect::<Vec<_>>()
                                .join(", "),
                        },
                    });
                }
            }
        }
    };
    let Some(chosen) = chosen else {
        return Ok(None);
    };
    let mut ids = vec![chosen];
    if let Some((l, _)) = bulk.spcadd.get(&chosen) {
        ids = l.clone();
    }
    let active: Vec<&ConstraintDef> = bulk
        .constraints
        .iter()
        .filter(|c| ids.contains(&c.sid))
        .collect();
    let mut heave = false;
    let mut rotations: Vec<V3> = Vec::new();
    let mut any = false;
    for c in active {
        let card = &cards[c.card];
        for &g in &c.grids {
            let Some(axes) = geo.displacement_axes(g) else {
                return Err(card.error(DeckProblem::Undefined {
                    what: "grid",
                    id: g,
                }));
            };
            for d in c.components.chars() {
                let Some(n) = d.to_digit(10).filter(|n| (1..=6).contains(n)) else {
                    continue;
                };
                let n = n as usize;
                let dir = axes.column((n - 1) % 3).into_owned();
                let relevant = if n <= 3 {
                    dir.dot(&wing.up).abs() > 1e-6
                } else {
                    dir.dot(&wing.span).abs() > 1e-6 || dir.dot(&wing.forward).abs() > 1e-6
                };
                if !relevant {
                    continue;
                }
                if g != root {
                    let _ = (xi_of, carried);
                    return Err(card.error(DeckProblem::ConstraintOffRoot { grid: g, root }));
                }
                any = true;
                if n <= 3 {
                    if dir.dot(&V3::z()).abs() > 1.0 - 1e-9 {
                        heave = true;
                    } else {
                        return Err(card.error(DeckProblem::RootConstraint {
                            what: "a translation that is not vertical".into(),
                        }));
                    }
                } else {
                    rotations.push(V3::new(dir.x, dir.y, 0.0));
                }
            }
        }
    }
    if !any {
        return Ok(None);
    }
    // the constrained rotations about horizontal axes: none, roll (x), pitch (y) or both
    let (mut roll, mut pitch) = (false, false);
    let mut basis: Vec<V3> = Vec::new();
    for r in rotations {
        let mut u = r;
        for b in &basis {
            u -= b * u.dot(b);
        }
        if u.norm() > 1e-6 {
            basis.push(u.normalize());
        }
    }
    match basis.len() {
        0 => {}
        1 => {
            let u = basis[0];
            if u.x.abs() > 1.0 - 1e-9 {
                roll = true;
            } else if u.y.abs() > 1.0 - 1e-9 {
                pitch = true;
            } else {
                return Err(DeckError {
                    at: cards[bulk.grids[&root].card].location(),
                    problem: DeckProblem::RootConstraint {
                        what: "a rotation about a horizontal axis that is neither the longitudinal nor the lateral one (the root twist?)".into(),
                    },
                });
            }
        }
        _ => {
            roll = true;
            pitch = true;
        }
    }
    let case = match (heave, pitch, roll) {
        (false, false, true) => Case::Symmetric,
        (true, true, false) => Case::Antisymmetric,
        (true, true, true) => Case::Cantilever,
        (false, false, false) => return Ok(None),
        (h, p, r) => {
            let mut what = Vec::new();
            for (on, n) in [(h, "heave"), (p, "pitch"), (r, "roll")] {
                if on {
                    what.push(n);
                }
            }
            return Err(DeckError {
                at: cards[bulk.grids[&root].card].location(),
                problem: DeckProblem::RootConstraint {
                    what: what.join(" and "),
                },
            });
        }
    };
    Ok(Some(case))
}
