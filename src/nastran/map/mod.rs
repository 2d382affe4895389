//! A stick model's bulk data mapped onto the beam model
//! (`docs/method.md` §"Nastran stick models"): the elastic axis is the straight chain of CBAR/CBEAM elements from the root;
//! semispan and sweep follow from its ends; every element end is a station (EI from the
//! section's inertia for bending normal to the wing plane, chosen against the element's
//! orientation vector; GJ = G·J; mass per length RHO·A + NSM with the offsets and inertias of
//! the nonstructural mass); each CONM2 on the axis, or hung from it by RBE2/RBAR, is a point
//! mass with its static moment and its polar inertia about the axis; masses at the root grid
//! make the half fuselage; the root's SPC set chooses the case.
//!
//! Axes: the basic system's x points aft, z up (the usual aircraft axes); the span is the
//! axis's direction, either side. "Forward" is the horizontal direction normal to the axis
//! that points to −x; "vertical" the direction normal to the axis in the plane of the axis
//! and z.

mod frame;
mod root;
mod stations;

use std::collections::{BTreeMap, HashMap};

use super::bulk::{Bulk, V3};
use super::deck::Deck;
use crate::model::{
    AnalysisDefaults, Case, Field, Fuselage, Model, PointMass, PointMassField, Station,
    StationField,
};
use crate::nastran::{DeckError, DeckLocation, DeckProblem};
use frame::{Geometry, WingFrame};
use root::{FuselageSum, mass_in_basic, root_case};
use stations::{collinear, element_stations, same_values, tidy, tidy_station};

/// The largest grid coordinate (and distance from the root) a deck may have: beyond it the
/// squares of lengths overflow double precision.
pub const MAX_COORDINATE: f64 = 1e150;
/// How straight the axis must be: a grid may lie this fraction of the semispan off the line.
pub const STRAIGHTNESS: f64 = 1e-5;
/// How far an orientation vector may lean off the wing's vertical or chordwise direction
/// (radians) before vertical and in-plane bending are taken as coupled.
pub const ORIENTATION_TOLERANCE: f64 = 1e-3;
/// Relative tolerance under which an interior element end whose values are the straight line
/// between its neighbours' is not a station of its own.
pub const COLLINEAR: f64 = 1e-11;

/// What an import gives: the model and the one line of what was left out.
#[derive(Debug, Clone)]
pub struct Imported {
    pub model: Model,
    /// What the beam model does not take, each part a phrase (joined with "; " on one line).
    pub ignored: Vec<String>,
}

/// Short form of a number for messages.
pub(super) fn short(v: f64) -> String {
    crate::model::num(v)
}

/// Map the typed bulk data onto a model. `name` names the model (an annotation may say
/// otherwise), `units` is its units label.
pub fn map(deck: &Deck, bulk: &Bulk, name: &str, units: &str) -> Result<Imported, DeckError> {
    let geo = Geometry::new(deck, bulk)?;
    let cards = &deck.cards;
    let deck_at = || DeckLocation {
        file: deck.name.clone(),
        ..DeckLocation::default()
    };
    let mut ignored: Vec<String> = Vec::new();

    // Every grid a card names must exist, and its systems too.
    for (id, g) in &bulk.grids {
        let c = &cards[g.card];
        if geo.frame(g.cp).is_none() {
            return Err(c.field_error(
                1,
                "CP",
                DeckProblem::Undefined {
                    what: "coordinate system",
                    id: g.cp,
                },
            ));
        }
        if geo.frame(g.cd).is_none() {
            return Err(c.field_error(
                5,
                "CD",
                DeckProblem::Undefined {
                    what: "coordinate system",
                    id: g.cd,
                },
            ));
        }
        let _ = id;
    }

    // ---- the elastic axis ----
    if bulk.beams.is_empty() {
        return Err(DeckError {
            at: deck_at(),
            problem: DeckProblem::NoAxis,
        });
    }
    let mut adjacency: BTreeMap<i64, Vec<usize>> = BTreeMap::new();
    for (k, b) in bulk.beams.iter().enumerate() {
        let c = &cards[b.card];
        for (i, g, what) in [(2, b.ga, "GA"), (3, b.gb, "GB")] {
            if !bulk.grids.contains_key(&g) {
                return Err(c.field_error(
                    i,
                    what,
                    DeckProblem::Undefined {
                        what: "grid",
                        id: g,
                    },
                ));
            }
        }
        if b.ga == b.gb {
            return Err(c.error(DeckProblem::ZeroLength { a: b.ga, b: b.gb }));
        }
        adjacency.entry(b.ga).or_default().push(k);
        adjacency.entry(b.gb).or_default().push(k);
    }
    for (g, els) in &adjacency {
        if els.len() > 2 {
            let names: Vec<String> = els
                .iter()
                .map(|&k| cards[bulk.beams[k].card].label())
                .collect();
            return Err(cards[bulk.grids[g].card].error(DeckProblem::Branched {
                grid: *g,
                count: els.len(),
                elements: names.join(", "),
            }));
        }
    }
    let pos = |g: i64| geo.position(g).unwrap_or_else(V3::zeros);
    // The ends of the chains; the root is the end nearest the plane of symmetry (y = 0).
    let ends: Vec<i64> = adjacency
        .iter()
        .filter(|(_, e)| e.len() == 1)
        .map(|(g, _)| *g)
        .collect();
    let Some(&root) = ends
        .iter()
        .min_by(|a, b| pos(**a).y.abs().total_cmp(&pos(**b).y.abs()).then(a.cmp(b)))
    else {
        return Err(cards[bulk.beams[0].card].error(DeckProblem::Loop));
    };
    // Walk the chain from the root.
    let mut chain = vec![root];
    let mut elements: Vec<usize> = Vec::new();
    let mut used = vec![false; bulk.beams.len()];
    let mut at = root;
    loop {
        let next = adjacency[&at].iter().copied().find(|&k| !used[k]);
        let Some(k) = next else { break };
        used[k] = true;
        elements.push(k);
        let b = &bulk.beams[k];
        at = if b.ga == at { b.gb } else { b.ga };
        chain.push(at);
    }
    if let Some(k) = used.iter().position(|u| !u) {
        return Err(cards[bulk.beams[k].card].error(DeckProblem::Disconnected { root }));
    }
    let tip = *chain.last().unwrap_or(&root);
    let p0 = pos(root);
    // Positions whose differences or squares overflow would make lengths infinite or zero.
    for &g in &chain {
        let d = (pos(g) - p0).amax().max(pos(g).amax());
        if d.is_nan() || d > MAX_COORDINATE {
            return Err(cards[bulk.grids[&g].card].error(DeckProblem::OutOfRange {
                grid: g,
                distance: short(d),
                root,
            }));
        }
    }
    let length = (pos(tip) - p0).norm();
    if length == 0.0 {
        return Err(
            cards[bulk.grids[&root].card].error(DeckProblem::ZeroLength { a: root, b: tip })
        );
    }
    let span = (pos(tip) - p0) / length;
    let mut xi_of: HashMap<i64, f64> = HashMap::new();
    let mut last = -1.0;
    for &g in &chain {
        let r = pos(g) - p0;
        let along = r.dot(&span);
        let off = (r - span * along).norm();
        if along < last && off <= STRAIGHTNESS * length {
            return Err(cards[bulk.grids[&g].card].error(DeckProblem::FoldsBack {
                grid: g,
                along: short(along),
                previous: short(last),
                root,
            }));
        }
        if off > STRAIGHTNESS * length || along < last {
            return Err(cards[bulk.grids[&g].card].error(DeckProblem::Curved {
                grid: g,
                distance: short(off),
                root,
                tip,
            }));
        }
        last = along;
        xi_of.insert(g, (along / length).clamp(0.0, 1.0));
    }
    xi_of.insert(root, 0.0);
    xi_of.insert(tip, 1.0);

    // ---- the wing's frame, sweep and dihedral ----
    let z = V3::z();
    let up = z - span * z.dot(&span);
    if up.norm() < 1e-6 {
        return Err(cards[bulk.grids[&tip].card].error(DeckProblem::Property(
            "the elastic axis is vertical: the beam model's wing lies in the horizontal plane",
        )));
    }
    let up = up.normalize();
    let mut forward = span.cross(&up).normalize();
    if forward.x > 0.0 {
        forward = -forward;
    }
    let wing = WingFrame { span, forward, up };
    let lateral = (span.y * span.y + span.z * span.z).sqrt();
    let sweep_deg = span.x.atan2(lateral).to_degrees();
    let dihedral = span.z.atan2(span.y.abs()).to_degrees();
    if dihedral.abs() > 1e-9 {
        ignored.push(format!(
            "dihedral {} deg (the beam model's wing is flat)",
            short((dihedral * 1e6).round() / 1e6)
        ));
    }

    // ---- stations ----
    let wt = bulk.wtmass;
    let mut stations: Vec<(Station, DeckLocation)> = Vec::new();
    let mut in_plane = 0usize;
    let mut shear = 0usize;
    for &k in &elements {
        let b = &bulk.beams[k];
        let ends = element_stations(&geo, deck, bulk, b, &wing, wt, &xi_of)?;
        in_plane += 1;
        if bulk.sections.get(&b.pid).is_some_and(|s| s.shear_flexible) {
            shear += 1;
        }
        let loc = cards[b.card].location();
        for (i, s) in ends.into_iter().enumerate() {
            let s = tidy_station(s);
            if i == 0
                && let Some((prev, _)) = stations.last()
                && same_values(prev, &s)
            {
                continue;
            }
            stations.push((s, loc.clone()));
        }
    }
    // Interior element ends on the straight line between their neighbours are no stations.
    let mut k = 1;
    while k + 1 < stations.len() {
        let (a, b, c) = (&stations[k - 1].0, &stations[k].0, &stations[k + 1].0);
        if a.x < b.x && b.x < c.x && collinear(a, b, c) {
            stations.remove(k);
        } else {
            k += 1;
        }
    }
    if let Some(f) = stations.first_mut() {
        f.0.x = 0.0;
    }
    if let Some(l) = stations.last_mut() {
        l.0.x = 1.0;
    }
    if in_plane > 0 {
        ignored.push(format!(
            "in-plane bending and axial stiffness of {in_plane} beam elements, and their modes"
        ));
    }
    if shear > 0 {
        ignored.push(format!(
            "shear flexibility (K1, K2) of {shear} PBEAM elements (the beam model is Euler-Bernoulli)"
        ));
    }

    // ---- masses ----
    let on_axis = |g: i64| xi_of.get(&g).copied();
    // dependent grid -> (independent grid, components, rigid card)
    let mut carried: HashMap<i64, (i64, String, usize)> = HashMap::new();
    for r in &bulk.rigids {
        for (g, cm) in &r.dependents {
            carried.insert(*g, (r.independent, cm.clone(), r.card));
        }
    }
    let mut fus = FuselageSum::default();
    let mut point_masses: Vec<(i64, PointMass, DeckLocation)> = Vec::new();
    let mut spanwise = 0usize;
    let mut rotary = 0usize;
    for m in &bulk.masses {
        let c = &cards[m.card];
        if !bulk.grids.contains_key(&m.grid) {
            return Err(c.field_error(
                1,
                "G",
                DeckProblem::Undefined {
                    what: "grid",
                    id: m.grid,
                },
            ));
        }
        // follow the rigid links to the axis
        let mut g = m.grid;
        let mut hops = 0;
        let axis_grid = loop {
            if on_axis(g).is_some() {
                break g;
            }
            let Some((ind, cm, rc)) = carried.get(&g) else {
                return Err(c.error(DeckProblem::MassOffAxis { grid: m.grid }));
            };
            if !"123".chars().all(|d| cm.contains(d)) {
                return Err(cards[*rc].error(DeckProblem::RigidComponents {
                    grid: g,
                    components: cm.clone(),
                }));
            }
            hops += 1;
            if hops > 100 || !bulk.grids.contains_key(ind) {
                return Err(c.error(DeckProblem::MassOffAxis { grid: m.grid }));
            }
            g = *ind;
        };
        let (cg, inertia) = mass_in_basic(&geo, m).ok_or_else(|| {
            c.field_error(
                2,
                "CID",
                DeckProblem::Undefined {
                    what: "coordinate system",
                    id: m.cid,
                },
            )
        })?;
        let mass = wt * m.m;
        let inertia = inertia * wt;
        let r = cg - pos(axis_grid);
        if axis_grid == root {
            fus.add(mass, r, &inertia);
            continue;
        }
        if mass == 0.0 && (inertia.norm() != 0.0 || m.x.norm() != 0.0) {
            return Err(c.error(DeckProblem::MasslessInertia));
        }
        let along = r.dot(&wing.span);
        if along.abs() > 1e-9 * length {
            spanwise += 1;
        }
        let about_axis = wing.span.dot(&(inertia * wing.span));
        let rest = inertia - wing.span * wing.span.transpose() * about_axis;
        if rest.norm() > 1e-12 * inertia.norm() {
            rotary += 1;
        }
        let pm = PointMass {
            name: format!("CONM2 {}", m.eid),
            x: tidy(on_axis(axis_grid).unwrap_or(0.0)),
            mass: tidy(mass),
            me: tidy(mass * r.dot(&wing.forward)),
            im: tidy(about_axis + mass * (r.norm_squared() - along * along)),
        };
        point_masses.push((m.eid, pm, c.location()));
    }
    point_masses.sort_by_key(|p| p.0);
    if spanwise > 0 {
        ignored.push(format!(
            "spanwise offsets of {spanwise} masses (each is placed at the station of its axis grid)"
        ));
    }
    if rotary > 0 {
        ignored.push(format!(
            "rotary inertia of {rotary} masses about axes other than the elastic axis (beam theory)"
        ));
    }
    if fus.lateral {
        ignored.push("lateral offsets of masses at the root grid".into());
    }

    // ---- the root constraints: the case ----
    let case = root_case(deck, bulk, &geo, root, &wing, &xi_of, &carried)?;
    if case.is_none() {
        ignored.push("no constraint at the root: the free airplane, case symmetric (the antisymmetric case is the same model)".into());
    }

    // ---- what else was ignored ----
    let unused = bulk
        .grids
        .keys()
        .filter(|g| {
            !xi_of.contains_key(g)
                && !carried.contains_key(g)
                && !bulk.masses.iter().any(|m| m.grid == **g)
        })
        .count();
    if unused > 0 {
        ignored.push(format!(
            "{unused} {} neither on the axis nor carrying a mass",
            if unused == 1 { "grid" } else { "grids" }
        ));
    }
    if !bulk.ignored.is_empty() {
        let list: Vec<String> = bulk
            .ignored
            .iter()
            .map(|(n, c)| {
                if *c > 1 {
                    format!("{n} ({c})")
                } else {
                    n.clone()
                }
            })
            .collect();
        ignored.push(format!("cards {}", list.join(", ")));
    }

    let fuselage = fus.fuselage();
    let fuselage = Fuselage {
        mass: tidy(fuselage.mass),
        e: tidy(fuselage.e),
        pitch_inertia: tidy(fuselage.pitch_inertia),
        roll_inertia: tidy(fuselage.roll_inertia),
    };
    let mut model = Model {
        name: name.to_string(),
        units: units.to_string(),
        semispan: tidy(length),
        sweep_deg: tidy(sweep_deg),
        stations: stations.iter().map(|s| s.0).collect(),
        fuselage,
        point_masses: point_masses.iter().map(|p| p.1.clone()).collect(),
        suspension: Default::default(),
        analysis: AnalysisDefaults {
            case: case.or(Some(Case::Symmetric)),
            ..AnalysisDefaults::default()
        },
        aero: None,
    };
    // The locations of what the model's fields came from, for a message.
    let locate = |f: Field| -> DeckLocation {
        match f {
            Field::Station(i, _) => stations.get(i).map(|s| s.1.clone()),
            Field::PointMass(i, _) => point_masses.get(i).map(|p| p.2.clone()),
            _ => None,
        }
        .unwrap_or_else(deck_at)
    };
    super::annotate::apply(deck, &mut model, &mut ignored)?;
    model.validate().map_err(|e| DeckError {
        at: locate(e.path),
        problem: DeckProblem::Invalid(e),
    })?;
    let _ = (StationField::X, PointMassField::X);
    Ok(Imported { model, ignored })
}
