//! Edits of the station table and the point masses, as the workbench makes them: where a new
//! station goes and what it holds (halfway along an interval, or a second row at one x for a
//! step), which rows may be deleted, the point mass `i` adds, a block of pasted rows merged
//! into the table, and the plain insertions and removals that undo and redo replay. Each
//! check says in one line why an edit cannot be made; none validates the whole model (the
//! caller does, after applying the edit, and takes it back when the model breaks).

use thiserror::Error;

use super::error::{FieldError, Rule, Value};
use super::{Field, Model, PointMass, Side, Station, StationField, StationTable, num};

/// Position (x/L) of a point mass added with [`Model::new_point_mass`]: mid-span.
pub const NEW_POINT_MASS_X: f64 = 0.5;
/// Mass of a point mass added with [`Model::new_point_mass`], as a fraction of the wing's own
/// mass.
pub const NEW_POINT_MASS_SHARE: f64 = 0.01;

/// The shortest interval (a fraction of the span) [`Model::midpoint_station`] splits.
pub const MIN_SPLIT_INTERVAL: f64 = 1e-9;

/// Why an edit of the station rows or of the point masses cannot be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RowEditError {
    /// The table has no row at this index.
    #[error("there is no stations[{row}] (the table has {len} rows)")]
    NoStation { row: usize, len: usize },
    /// A new station goes into an interval of nonzero length; there is none next to the row.
    #[error("no interval to split here (a step: two rows at one x)")]
    NoInterval,
    /// The interval is too short to hold another station.
    #[error(
        "stations[{row}] and stations[{next}] are {} of the span apart: too close to put a station between them",
        num(*.length)
    )]
    TooShortToSplit {
        row: usize,
        next: usize,
        length: f64,
    },
    /// The first and last rows bound the span.
    #[error("the root and tip stations cannot be deleted")]
    RootOrTip,
    /// A step needs wing on both sides of it.
    #[error(
        "a step needs wing on both sides, and stations[{row}] is the {} (x/L = {}): split an inner station",
        if *.row == 0 { "root" } else { "tip" },
        num(*.x)
    )]
    StepAtEnd { row: usize, x: f64 },
    /// The row already shares its x with a neighbour.
    #[error(
        "stations[{row}] and stations[{other}] already make a step at x/L = {} (at most two rows share one x)",
        num(*.x)
    )]
    AlreadyStep { row: usize, other: usize, x: f64 },
    /// The point mass list has no entry at this index.
    #[error("there is no point_masses[{index}] (the model has {len})")]
    NoPointMass { index: usize, len: usize },
    /// Pasted rows without an x column.
    #[error("it has no x column, so its rows belong to no station")]
    PasteWithoutX,
    /// A pasted row at a new x lacks some beam quantity.
    #[error(
        "row {line} is at x = {}, where there is no station, and the paste has not every column (x, m, me, Im, EI, GJ) to insert one",
        num(*.x)
    )]
    PasteIncomplete { line: usize, x: f64 },
}

/// Pasted rows merged into the station table: the new table, and how many of its rows were
/// replaced and inserted.
#[derive(Debug, Clone, PartialEq)]
pub struct MergedRows {
    /// The whole station table after the merge.
    pub stations: Vec<Station>,
    /// Rows of the old table whose columns the paste gave.
    pub replaced: usize,
    /// Rows the paste added at new x.
    pub inserted: usize,
}

impl Model {
    /// The station `i` adds with the cursor on `row`: halfway along the interval after the
    /// row, or before it at the tip (never inside a step, which has no length). Returns where
    /// it goes and the row.
    pub fn midpoint_station(&self, row: usize) -> Result<(usize, Station), RowEditError> {
        let st = &self.stations;
        let r = row.min(st.len().saturating_sub(1));
        let pair = if r + 1 < st.len() && st[r + 1].x > st[r].x {
            Some((r, r + 1))
        } else if r >= 1 && r < st.len() && st[r].x > st[r - 1].x {
            Some((r - 1, r))
        } else {
            None
        };
        let (a, b) = pair.ok_or(RowEditError::NoInterval)?;
        let mid = st[a].lerp(&st[b], 0.5);
        // Halving an interval again and again (`i` held down near the tip) would end in a row
        // at an end's own x, a step nobody asked for; far before that the table describes
        // nothing a shorter one could not.
        if st[b].x - st[a].x < MIN_SPLIT_INTERVAL || !(st[a].x < mid.x && mid.x < st[b].x) {
            return Err(RowEditError::TooShortToSplit {
                row: a,
                next: b,
                length: st[b].x - st[a].x,
            });
        }
        Ok((b, mid))
    }

    /// The row that splits station `row` into a step: a copy of it, to go right after it (the
    /// two rows at one x then end the inboard part and start the outboard one). Refused at
    /// the root and the tip, and where the row already makes a step.
    pub fn step_station(&self, row: usize) -> Result<(usize, Station), RowEditError> {
        let st = &self.stations;
        let r = row.min(st.len().saturating_sub(1));
        let Some(&here) = st.get(r) else {
            return Err(RowEditError::NoStation { row, len: st.len() });
        };
        let x = here.x;
        if r == 0 || r + 1 == st.len() {
            return Err(RowEditError::StepAtEnd { row: r, x });
        }
        if st[r - 1].x == x || st[r + 1].x == x {
            let other = if st[r - 1].x == x { r - 1 } else { r + 1 };
            return Err(RowEditError::AlreadyStep { row: r, other, x });
        }
        Ok((r + 1, here))
    }

    /// Station `row`, if it may be deleted (any but the root and the tip).
    pub fn deletable_station(&self, row: usize) -> Result<Station, RowEditError> {
        let n = self.stations.len();
        if row == 0 || row + 1 >= n {
            return Err(RowEditError::RootOrTip);
        }
        Ok(self.stations[row])
    }

    /// The point mass `i` adds: at mid-span, 1 % of the wing's own mass (of the whole
    /// airplane's when the wing has none) rounded to two figures, `me = Im = 0` (so it
    /// validates whatever the units), named `mass1`, `mass2`, … (the first name not taken).
    pub fn new_point_mass(&self) -> PointMass {
        let carried: f64 =
            self.fuselage.mass + self.point_masses.iter().map(|p| p.mass).sum::<f64>();
        let wing = self.total_mass() - carried;
        let base = if wing > 0.0 { wing } else { self.total_mass() };
        let name = (1..)
            .map(|k| format!("mass{k}"))
            .find(|n| !self.point_masses.iter().any(|p| &p.name == n))
            .unwrap_or_default();
        PointMass {
            name,
            x: NEW_POINT_MASS_X,
            mass: round_figures(NEW_POINT_MASS_SHARE * base, 2),
            me: 0.0,
            im: 0.0,
        }
    }

    /// Point mass `index`, if there is one.
    pub fn point_mass(&self, index: usize) -> Result<&PointMass, RowEditError> {
        self.point_masses
            .get(index)
            .ok_or(RowEditError::NoPointMass {
                index,
                len: self.point_masses.len(),
            })
    }

    /// Rows pasted onto the station table, each given as its line and its values in
    /// `columns`. A row at the x of an existing station replaces the columns it gives there
    /// (rows at a step in order: the first pasted row at that x the inboard one); a row at a
    /// new x is inserted in order, and needs every beam column (its chord and ea come from
    /// the table there).
    pub fn merge_station_rows(
        &self,
        columns: &[StationField],
        rows: &[(usize, Vec<f64>)],
    ) -> Result<MergedRows, RowEditError> {
        let xcol = columns
            .iter()
            .position(|&c| c == StationField::X)
            .ok_or(RowEditError::PasteWithoutX)?;
        let complete = StationField::BEAM.iter().all(|f| columns.contains(f));
        let old = &self.stations;
        let mut new = old.clone();
        let (mut replaced, mut inserted) = (0, 0);
        let mut used: Vec<usize> = Vec::new();
        for (line, values) in rows {
            let Some(&x) = values.get(xcol) else {
                continue;
            };
            let at = new
                .iter()
                .enumerate()
                .position(|(i, s)| s.x == x && !used.contains(&i));
            match at {
                Some(i) => {
                    for (c, v) in columns.iter().zip(values) {
                        new[i].set(*c, *v);
                    }
                    used.push(i);
                    replaced += 1;
                }
                None => {
                    if !complete {
                        return Err(RowEditError::PasteIncomplete { line: *line, x });
                    }
                    let i = new.partition_point(|s| s.x <= x);
                    let mut row = StationTable::new(old).at(x.clamp(0.0, 1.0), Side::Inboard);
                    for (c, v) in columns.iter().zip(values) {
                        row.set(*c, *v);
                    }
                    for u in used.iter_mut() {
                        if *u >= i {
                            *u += 1;
                        }
                    }
                    new.insert(i, row);
                    used.push(i);
                    inserted += 1;
                }
            }
        }
        Ok(MergedRows {
            stations: new,
            replaced,
            inserted,
        })
    }

    /// The validation error of an edit that moved stations (`moved`: each row and its new x),
    /// blamed on a moved row where the rule that broke is about the order of the stations:
    /// moving `stations[1].x` past `stations[2].x` is reported on `stations[1].x` (validation,
    /// which reads the rows in order, finds it at `stations[2]`). `self` is the model before
    /// the edit; any other error is returned as it is.
    pub fn blame_moved_stations(&self, e: FieldError, moved: &[(usize, f64)]) -> FieldError {
        let Field::Station(j, StationField::X) = e.path else {
            return e;
        };
        if moved.iter().any(|&(i, _)| i == j) {
            return e;
        }
        let x_of = |k: usize| {
            moved
                .iter()
                .find(|&&(i, _)| i == k)
                .map(|&(_, x)| x)
                .or_else(|| self.stations.get(k).map(|s| s.x))
        };
        match e.rule {
            // Row j is below row j - 1, which the edit moved past it.
            Rule::NotDecreasing { .. } if j >= 1 && moved.iter().any(|&(i, _)| i == j - 1) => {
                let (Some(x), Some(next)) = (x_of(j - 1), x_of(j)) else {
                    return e;
                };
                FieldError::new(
                    Field::Station(j - 1, StationField::X),
                    Rule::NotAboveNext { next },
                    Some(Value::Real(x)),
                )
            }
            // Three rows at one x: name the first of them the edit moved there.
            Rule::AtMostTwoAtOneX => match moved
                .iter()
                .map(|&(i, _)| i)
                .filter(|&i| i + 2 >= j && i < j)
                .min()
            {
                Some(i) => FieldError::new(Field::Station(i, StationField::X), e.rule, e.value),
                None => e,
            },
            _ => e,
        }
    }

    /// Put `row` into the station table at `index` (at the end when `index` is past it).
    pub fn insert_station(&mut self, index: usize, row: Station) {
        let i = index.min(self.stations.len());
        self.stations.insert(i, row);
    }

    /// Take station `index` out of the table (`None`: there is none).
    pub fn remove_station(&mut self, index: usize) -> Option<Station> {
        (index < self.stations.len()).then(|| self.stations.remove(index))
    }

    /// Put `mass` into the point mass list at `index` (at the end when `index` is past it).
    pub fn insert_point_mass(&mut self, index: usize, mass: PointMass) {
        let i = index.min(self.point_masses.len());
        self.point_masses.insert(i, mass);
    }

    /// Take point mass `index` out of the list (`None`: there is none).
    pub fn remove_point_mass(&mut self, index: usize) -> Option<PointMass> {
        (index < self.point_masses.len()).then(|| self.point_masses.remove(index))
    }

    /// Name point mass `index` `name`; whether there is such a point mass.
    pub fn rename_point_mass(&mut self, index: usize, name: &str) -> bool {
        match self.point_masses.get_mut(index) {
            Some(p) => {
                p.name = name.to_string();
                true
            }
            None => false,
        }
    }
}

/// `v` rounded to `n` significant figures.
fn round_figures(v: f64, n: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    format!("{:.*e}", (n.max(1) - 1) as usize, v)
        .parse()
        .unwrap_or(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error of moving station `row` of `m` to `x`, blamed.
    fn blame_of_moving(m: &Model, row: usize, x: f64) -> FieldError {
        let mut moved = m.clone();
        moved.stations[row].x = x;
        let e = moved.validate().expect_err("an out-of-order table");
        m.blame_moved_stations(e, &[(row, x)])
    }

    /// `i` held down at the tip halves the last interval until it is too short, then says so;
    /// it never makes a row at the tip's own x (a step at the tip).
    #[test]
    fn splitting_the_last_interval_again_and_again_stops_before_a_step() {
        let mut m = stepped();
        let mut refused = None;
        for press in 0..80 {
            let tip = m.stations.len() - 1;
            match m.midpoint_station(tip) {
                Ok((at, st)) => m.stations.insert(at, st),
                Err(e) => {
                    refused = Some((press, e));
                    break;
                }
            }
            m.validate()
                .expect("every accepted split keeps the model valid");
        }
        let (press, e) = refused.expect("refused before 80 presses");
        assert!((25..=40).contains(&press), "{press}");
        assert!(matches!(e, RowEditError::TooShortToSplit { .. }), "{e}");
        let n = m.stations.len();
        assert!(m.stations[n - 2].x < m.stations[n - 1].x);
        assert!(
            e.to_string()
                .contains("too close to put a station between them"),
            "{e}"
        );
    }

    #[test]
    fn a_station_moved_past_the_next_is_blamed_for_it() {
        let m = stepped();
        let e = blame_of_moving(&m, 1, 0.6);
        assert_eq!(e.path, Field::Station(1, StationField::X));
        assert_eq!(e.rule, Rule::NotAboveNext { next: 0.5 });
        assert_eq!(e.value, Some(Value::Real(0.6)));
    }

    #[test]
    fn a_station_moved_onto_a_step_is_blamed_for_the_third_row_at_one_x() {
        let m = stepped();
        let e = blame_of_moving(&m, 1, 0.5);
        assert_eq!(e.path, Field::Station(1, StationField::X));
        assert_eq!(e.rule, Rule::AtMostTwoAtOneX);
    }

    #[test]
    fn an_error_elsewhere_is_left_as_it_is() {
        let m = stepped();
        let e = FieldError::new(
            Field::Station(3, StationField::M),
            Rule::AtMostTwoAtOneX,
            None,
        );
        assert_eq!(m.blame_moved_stations(e.clone(), &[(1, 0.5)]), e);
        let unmoved = FieldError::new(
            Field::Station(3, StationField::X),
            Rule::NotDecreasing { previous: 0.9 },
            None,
        );
        assert_eq!(
            m.blame_moved_stations(unmoved.clone(), &[(1, 0.5)]),
            unmoved
        );
    }

    /// Stations at x = 0, 0.25, 0.5, 0.5, 1 (a step at 0.5), m = 1 + x.
    fn stepped() -> Model {
        let mut m = Model::embedded_example();
        let base = m.stations[0];
        m.stations = [0.0, 0.25, 0.5, 0.5, 1.0]
            .iter()
            .map(|&x| Station {
                x,
                m: 1.0 + x,
                ..base
            })
            .collect();
        m.point_masses.clear();
        m
    }

    #[test]
    fn a_midpoint_station_halves_the_interval_after_the_row_or_before_it_at_the_tip() {
        let m = stepped();
        let (i, s) = m.midpoint_station(0).unwrap();
        assert_eq!((i, s.x, s.m), (1, 0.125, 1.125));
        let (i, s) = m.midpoint_station(4).unwrap();
        assert_eq!((i, s.x), (4, 0.75));
        // Row 2 opens a step: the interval before it.
        let (i, s) = m.midpoint_station(2).unwrap();
        assert_eq!((i, s.x), (2, 0.375));
        // A cursor past the end is the tip's.
        assert_eq!(m.midpoint_station(99).unwrap().0, 4);
    }

    #[test]
    fn no_midpoint_station_without_an_interval() {
        let mut m = stepped();
        m.stations.truncate(1);
        assert_eq!(m.midpoint_station(0), Err(RowEditError::NoInterval));
        m.stations.clear();
        assert_eq!(m.midpoint_station(0), Err(RowEditError::NoInterval));
        assert_eq!(
            RowEditError::NoInterval.to_string(),
            "no interval to split here (a step: two rows at one x)"
        );
    }

    #[test]
    fn a_step_copies_an_inner_row_and_is_refused_at_the_ends_and_at_a_step() {
        let m = stepped();
        let (i, s) = m.step_station(1).unwrap();
        assert_eq!((i, s), (2, m.stations[1]));
        let root = m.step_station(0).unwrap_err();
        assert_eq!(
            root.to_string(),
            "a step needs wing on both sides, and stations[0] is the root (x/L = 0): split an inner station"
        );
        let tip = m.step_station(4).unwrap_err();
        assert_eq!(
            tip.to_string(),
            "a step needs wing on both sides, and stations[4] is the tip (x/L = 1): split an inner station"
        );
        assert_eq!(
            m.step_station(3).unwrap_err().to_string(),
            "stations[3] and stations[2] already make a step at x/L = 0.5 (at most two rows share one x)"
        );
        assert_eq!(
            m.step_station(2),
            Err(RowEditError::AlreadyStep {
                row: 2,
                other: 3,
                x: 0.5
            })
        );
        let mut empty = m.clone();
        empty.stations.clear();
        assert!(matches!(
            empty.step_station(0),
            Err(RowEditError::NoStation { .. })
        ));
    }

    #[test]
    fn only_inner_stations_may_be_deleted() {
        let m = stepped();
        assert_eq!(m.deletable_station(0), Err(RowEditError::RootOrTip));
        assert_eq!(m.deletable_station(4), Err(RowEditError::RootOrTip));
        assert_eq!(m.deletable_station(9), Err(RowEditError::RootOrTip));
        assert_eq!(m.deletable_station(2), Ok(m.stations[2]));
    }

    #[test]
    fn a_new_point_mass_is_one_percent_of_the_wing_with_a_free_name() {
        let mut m = stepped();
        m.fuselage.mass = 0.0;
        let p = m.new_point_mass();
        assert_eq!(p.name, "mass1");
        assert_eq!((p.x, p.me, p.im), (NEW_POINT_MASS_X, 0.0, 0.0));
        let wing = m.total_mass();
        assert_eq!(p.mass, round_figures(NEW_POINT_MASS_SHARE * wing, 2));
        assert!((p.mass / (0.01 * wing) - 1.0).abs() < 0.05);
        // The wing's mass only: a heavy point mass does not change the next one's.
        m.point_masses.push(PointMass {
            name: "mass2".into(),
            mass: 100.0 * wing,
            ..p.clone()
        });
        let q = m.new_point_mass();
        assert_eq!(q.name, "mass1");
        assert_eq!(q.mass, p.mass);
        m.point_masses.push(q);
        assert_eq!(m.new_point_mass().name, "mass3");
    }

    #[test]
    fn rounding_keeps_two_figures() {
        assert_eq!(round_figures(0.012345, 2), 0.012);
        assert_eq!(round_figures(98765.0, 2), 99000.0);
        assert_eq!(round_figures(0.0, 2), 0.0);
        assert!(round_figures(f64::NAN, 2).is_nan());
    }

    #[test]
    fn pasted_rows_replace_at_a_known_x_and_insert_at_a_new_one() {
        let m = stepped();
        use StationField::*;
        // Replacing one column at 0.25 and both rows of the step, in order.
        let rows = vec![
            (1, vec![0.25, 7.0]),
            (2, vec![0.5, 8.0]),
            (3, vec![0.5, 9.0]),
        ];
        let got = m.merge_station_rows(&[X, M], &rows).unwrap();
        assert_eq!((got.replaced, got.inserted), (3, 0));
        let ms: Vec<f64> = got.stations.iter().map(|s| s.m).collect();
        assert_eq!(ms, [1.0, 7.0, 8.0, 9.0, 2.0]);
        // A new x without every beam column is refused, naming the line.
        let err = m
            .merge_station_rows(&[X, M], &[(4, vec![0.75, 1.0])])
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "row 4 is at x = 0.75, where there is no station, and the paste has not every column (x, m, me, Im, EI, GJ) to insert one"
        );
        // With every column it is inserted in order.
        let s = m.stations[0];
        let full = [X, M, Me, Im, Ei, Gj];
        let row = vec![0.75, 5.0, s.me, s.im, s.ei, s.gj];
        let got = m.merge_station_rows(&full, &[(1, row)]).unwrap();
        assert_eq!((got.replaced, got.inserted), (0, 1));
        assert_eq!((got.stations[4].x, got.stations[4].m), (0.75, 5.0));
        assert_eq!(got.stations.len(), 6);
    }

    #[test]
    fn pasted_rows_need_an_x_column() {
        let m = stepped();
        assert_eq!(
            m.merge_station_rows(&[StationField::M], &[(1, vec![1.0])]),
            Err(RowEditError::PasteWithoutX)
        );
        assert_eq!(
            RowEditError::PasteWithoutX.to_string(),
            "it has no x column, so its rows belong to no station"
        );
    }

    #[test]
    fn insertions_and_removals_never_panic_on_an_index_past_the_end() {
        let mut m = stepped();
        let s = m.stations[1];
        m.insert_station(99, s);
        assert_eq!(m.stations.last(), Some(&s));
        assert_eq!(m.remove_station(99), None);
        assert_eq!(m.remove_station(5), Some(s));
        let p = m.new_point_mass();
        m.insert_point_mass(7, p.clone());
        assert_eq!(m.point_masses.len(), 1);
        assert_eq!(m.point_masses[0], p);
        assert!(m.rename_point_mass(0, "engine"));
        assert!(!m.rename_point_mass(1, "tank"));
        assert_eq!(m.point_mass(0).map(|p| p.name.as_str()), Ok("engine"));
        assert!(matches!(
            m.point_mass(1),
            Err(RowEditError::NoPointMass { index: 1, len: 1 })
        ));
        assert_eq!(m.remove_point_mass(1), None);
        assert_eq!(
            m.remove_point_mass(0).map(|p| p.name),
            Some("engine".into())
        );
    }
}
