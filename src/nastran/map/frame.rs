//! Coordinate systems and the wing's axes: the deck's frames resolved to basic, grid
//! positions, and the span, forward and vertical directions of the wing.

use std::collections::HashMap;

use nalgebra::Matrix3;

use crate::nastran::bulk::{Bulk, CoordKind, V3};
use crate::nastran::deck::Deck;
use crate::nastran::{DeckError, DeckLocation, DeckProblem};

/// A resolved coordinate system: origin and axes (columns) in basic.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    pub(super) kind: CoordKind,
    pub(super) origin: V3,
    pub(super) axes: Matrix3<f64>,
}

impl Frame {
    pub(super) const BASIC: Frame = Frame {
        kind: CoordKind::Rectangular,
        origin: V3::new(0.0, 0.0, 0.0),
        axes: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
    };

    /// The local rectangular coordinates of a point given in this system's own coordinates
    /// (angles in degrees).
    pub(super) fn local(&self, p: V3) -> V3 {
        match self.kind {
            CoordKind::Rectangular => p,
            CoordKind::Cylindrical => {
                let t = p.y.to_radians();
                V3::new(p.x * t.cos(), p.x * t.sin(), p.z)
            }
            CoordKind::Spherical => {
                let (t, f) = (p.y.to_radians(), p.z.to_radians());
                V3::new(
                    p.x * t.sin() * f.cos(),
                    p.x * t.sin() * f.sin(),
                    p.x * t.cos(),
                )
            }
        }
    }

    pub(super) fn to_basic(self, p: V3) -> V3 {
        self.origin + self.axes * self.local(p)
    }

    /// The displacement axes (columns, in basic) at a point given in basic.
    pub(super) fn axes_at(&self, basic: V3) -> Matrix3<f64> {
        let l = self.axes.transpose() * (basic - self.origin);
        match self.kind {
            CoordKind::Rectangular => self.axes,
            CoordKind::Cylindrical => {
                let t = l.y.atan2(l.x);
                let er = V3::new(t.cos(), t.sin(), 0.0);
                let et = V3::new(-t.sin(), t.cos(), 0.0);
                self.axes * Matrix3::from_columns(&[er, et, V3::z()])
            }
            CoordKind::Spherical => {
                let r = l.norm();
                let t = if r > 0.0 {
                    (l.z / r).clamp(-1.0, 1.0).acos()
                } else {
                    0.0
                };
                let f = l.y.atan2(l.x);
                let er = V3::new(t.sin() * f.cos(), t.sin() * f.sin(), t.cos());
                let et = V3::new(t.cos() * f.cos(), t.cos() * f.sin(), -t.sin());
                let ef = V3::new(-f.sin(), f.cos(), 0.0);
                self.axes * Matrix3::from_columns(&[er, et, ef])
            }
        }
    }
}

pub(super) struct Geometry<'a> {
    pub(super) bulk: &'a Bulk,
    pub(super) deck: &'a Deck,
    pub(super) frames: HashMap<i64, Frame>,
}

impl<'a> Geometry<'a> {
    pub(super) fn new(deck: &'a Deck, bulk: &'a Bulk) -> Result<Geometry<'a>, DeckError> {
        let mut g = Geometry {
            bulk,
            deck,
            frames: HashMap::new(),
        };
        let ids: Vec<i64> = bulk.coords.keys().copied().collect();
        for id in ids {
            g.frame_of(id, 0)?;
        }
        Ok(g)
    }

    pub(super) fn frame_of(&mut self, id: i64, depth: usize) -> Result<Frame, DeckError> {
        if id == 0 {
            return Ok(Frame::BASIC);
        }
        if let Some(f) = self.frames.get(&id) {
            return Ok(*f);
        }
        let d = self.bulk.coords.get(&id).ok_or(DeckError {
            at: DeckLocation {
                file: self.deck.name.clone(),
                ..DeckLocation::default()
            },
            problem: DeckProblem::Undefined {
                what: "coordinate system",
                id,
            },
        })?;
        let card = &self.deck.cards[d.card];
        if depth > 50 {
            return Err(card.error(DeckProblem::CoordinateLoop));
        }
        let r = if d.rid == 0 {
            Frame::BASIC
        } else if self.bulk.coords.contains_key(&d.rid) {
            self.frame_of(d.rid, depth + 1)?
        } else {
            return Err(card.field_error(
                1,
                "RID",
                DeckProblem::Undefined {
                    what: "coordinate system",
                    id: d.rid,
                },
            ));
        };
        let (a, b, c) = (r.to_basic(d.a), r.to_basic(d.b), r.to_basic(d.c));
        let e3 = b - a;
        let ac = c - a;
        if e3.norm() == 0.0 {
            return Err(card.error(DeckProblem::DegenerateCoordinates));
        }
        let e3 = e3.normalize();
        let e1 = ac - e3 * ac.dot(&e3);
        if e1.norm() <= 1e-12 * ac.norm().max(1e-300) {
            return Err(card.error(DeckProblem::DegenerateCoordinates));
        }
        let e1 = e1.normalize();
        let e2 = e3.cross(&e1);
        let f = Frame {
            kind: d.kind,
            origin: a,
            axes: Matrix3::from_columns(&[e1, e2, e3]),
        };
        self.frames.insert(id, f);
        Ok(f)
    }

    pub(super) fn frame(&self, id: i64) -> Option<Frame> {
        if id == 0 {
            Some(Frame::BASIC)
        } else {
            self.frames.get(&id).copied()
        }
    }

    /// A grid's position in basic.
    pub(super) fn position(&self, grid: i64) -> Option<V3> {
        let g = self.bulk.grids.get(&grid)?;
        Some(self.frame(g.cp)?.to_basic(g.x))
    }

    /// A grid's displacement axes (columns) in basic.
    pub(super) fn displacement_axes(&self, grid: i64) -> Option<Matrix3<f64>> {
        let g = self.bulk.grids.get(&grid)?;
        let p = self.position(grid)?;
        Some(self.frame(g.cd)?.axes_at(p))
    }
}

/// The frame of the wing: span (root to tip), forward and vertical unit vectors in basic.
#[derive(Debug, Clone, Copy)]
pub(super) struct WingFrame {
    pub(super) span: V3,
    pub(super) forward: V3,
    pub(super) up: V3,
}
