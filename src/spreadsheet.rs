//! Station tables and mode shapes as CSV or TSV: what a spreadsheet holds and takes.
//!
//! In: a header of station quantities by their schema names (`x, m, me, Im, EI, GJ`, and
//! optionally `chord, ea`; in any order, letter case ignored, `x/L` for `x`), one station per
//! row; a column that is not a station quantity is refused by name. `x` is ξ = x/L, as in a
//! model file.
//!
//! Out: the station table in the same form ([`stations_csv`]), and every mode's deflection
//! `y` and twist `φ` at the stations ([`shapes_csv`]).

use std::fmt::Write;

use thiserror::Error;

use crate::model::{Model, Station, StationField, num};
use crate::solver::Solution;

/// What is wrong with a table.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableProblem {
    #[error("the table is empty: it needs a header and at least one row")]
    Empty,
    #[error("column {column} '{name}' is not a station quantity (x, m, me, Im, EI, GJ, chord, ea)")]
    UnknownColumn { column: usize, name: String },
    #[error("column {column} repeats '{name}'")]
    RepeatedColumn { column: usize, name: String },
    #[error("the table has no column {0} (it needs x, m, me, Im, EI and GJ)")]
    MissingColumn(&'static str),
    #[error("{name} is '{text}', not a number")]
    NotANumber { name: &'static str, text: String },
    #[error("has {got} cells, the header {expected}")]
    Cells { got: usize, expected: usize },
    #[error("{0}")]
    Csv(String),
    #[error("the imported model is not valid: {0}")]
    Invalid(crate::model::FieldError),
}

/// A table that cannot be used: `wing.csv:4: EI is 'abc', not a number`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{origin}{}: {problem}", .line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct TableError {
    pub origin: String,
    pub line: Option<usize>,
    pub problem: TableProblem,
}

/// A parsed table: the columns it names and its rows (with their line numbers).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub columns: Vec<StationField>,
    pub rows: Vec<(usize, Vec<f64>)>,
}

impl Table {
    /// Whether the table has every beam quantity (so each row is a whole station).
    pub fn complete(&self) -> bool {
        StationField::BEAM.iter().all(|f| self.columns.contains(f))
    }

    /// The rows as stations; every beam quantity must be a column.
    pub fn stations(&self, origin: &str) -> Result<Vec<Station>, TableError> {
        for f in StationField::BEAM {
            if !self.columns.contains(&f) {
                return Err(TableError {
                    origin: origin.into(),
                    line: None,
                    problem: TableProblem::MissingColumn(f.name()),
                });
            }
        }
        Ok(self
            .rows
            .iter()
            .map(|(_, v)| {
                let mut s = Station {
                    x: 0.0,
                    m: 0.0,
                    me: 0.0,
                    im: 0.0,
                    ei: 0.0,
                    gj: 0.0,
                    chord: None,
                    ea: None,
                };
                for (f, x) in self.columns.iter().zip(v) {
                    s.set(*f, *x);
                }
                s
            })
            .collect())
    }
}

/// The quantity a header names.
fn column_of(name: &str) -> Option<StationField> {
    let n = name.trim().trim_matches('"');
    if n.eq_ignore_ascii_case("x/L") || n.eq_ignore_ascii_case("xi") {
        return Some(StationField::X);
    }
    StationField::ALL
        .into_iter()
        .find(|f| f.name().eq_ignore_ascii_case(n))
}

/// The delimiter of a text: a tab if its first line has one, else a comma, else runs of
/// spaces (a block copied from a fixed-width table).
pub fn sniff_delimiter(text: &str) -> Option<u8> {
    let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    if first.contains('\t') {
        Some(b'\t')
    } else if first.contains(',') {
        Some(b',')
    } else if first.contains(';') {
        Some(b';')
    } else {
        None
    }
}

/// Split a text into records of trimmed cells: with `delimiter` through the csv crate
/// (quotes, CRLF), without by white space. Blank lines and lines starting with `#` are
/// skipped. Each record keeps its line number.
fn records(
    text: &str,
    delimiter: Option<u8>,
    origin: &str,
) -> Result<Vec<(usize, Vec<String>)>, TableError> {
    let mut out = Vec::new();
    match delimiter {
        None => {
            for (i, l) in text.lines().enumerate() {
                let t = l.trim();
                if t.is_empty() || t.starts_with('#') {
                    continue;
                }
                out.push((i + 1, t.split_whitespace().map(str::to_string).collect()));
            }
        }
        Some(d) => {
            let mut r = csv::ReaderBuilder::new()
                .delimiter(d)
                .has_headers(false)
                .flexible(true)
                .comment(Some(b'#'))
                .trim(csv::Trim::All)
                .from_reader(text.as_bytes());
            for rec in r.records() {
                let rec = rec.map_err(|e| TableError {
                    origin: origin.into(),
                    line: e.position().map(|p| p.line() as usize),
                    problem: TableProblem::Csv(e.to_string()),
                })?;
                let line = rec.position().map_or(0, |p| p.line() as usize);
                if rec.iter().all(|c| c.is_empty()) {
                    continue;
                }
                out.push((line, rec.iter().map(str::to_string).collect()));
            }
        }
    }
    Ok(out)
}

/// Parse a table with a header. `delimiter` `None`: guessed from the first line
/// ([`sniff_delimiter`]).
pub fn parse(text: &str, delimiter: Option<u8>, origin: &str) -> Result<Table, TableError> {
    let d = delimiter.or_else(|| sniff_delimiter(text));
    let recs = records(text, d, origin)?;
    let err = |line, problem| TableError {
        origin: origin.into(),
        line,
        problem,
    };
    let Some((hline, header)) = recs.first() else {
        return Err(err(None, TableProblem::Empty));
    };
    let mut columns = Vec::new();
    for (i, h) in header.iter().enumerate() {
        let f = column_of(h).ok_or_else(|| {
            err(
                Some(*hline),
                TableProblem::UnknownColumn {
                    column: i + 1,
                    name: h.clone(),
                },
            )
        })?;
        if columns.contains(&f) {
            return Err(err(
                Some(*hline),
                TableProblem::RepeatedColumn {
                    column: i + 1,
                    name: h.clone(),
                },
            ));
        }
        columns.push(f);
    }
    let rows = values(&recs[1..], &columns, origin)?;
    if rows.is_empty() {
        return Err(err(None, TableProblem::Empty));
    }
    Ok(Table { columns, rows })
}

/// Parse a block of rows, with a header when its first row is one (a cell that is not a
/// number), else with the columns given.
pub fn parse_block(
    text: &str,
    columns: &[StationField],
    origin: &str,
) -> Result<Table, TableError> {
    // A terminal pastes its line breaks as carriage returns: as line breaks they number the
    // rows as the user sees them.
    let text = &text.replace("\r\n", "\n").replace('\r', "\n");
    let d = sniff_delimiter(text);
    let recs = records(text, d, origin)?;
    let Some((_, first)) = recs.first() else {
        return Err(TableError {
            origin: origin.into(),
            line: None,
            problem: TableProblem::Empty,
        });
    };
    if first.iter().any(|c| c.parse::<f64>().is_err()) {
        return parse(text, d, origin);
    }
    let rows = values(&recs, columns, origin)?;
    Ok(Table {
        columns: columns.to_vec(),
        rows,
    })
}

fn values(
    recs: &[(usize, Vec<String>)],
    columns: &[StationField],
    origin: &str,
) -> Result<Vec<(usize, Vec<f64>)>, TableError> {
    let mut rows = Vec::new();
    for (line, cells) in recs {
        let err = |problem| TableError {
            origin: origin.into(),
            line: Some(*line),
            problem,
        };
        if cells.len() != columns.len() {
            return Err(err(TableProblem::Cells {
                got: cells.len(),
                expected: columns.len(),
            }));
        }
        let mut v = Vec::with_capacity(cells.len());
        for (c, f) in cells.iter().zip(columns) {
            let x: f64 = c.trim_matches('"').parse().map_err(|_| {
                err(TableProblem::NotANumber {
                    name: f.name(),
                    text: c.clone(),
                })
            })?;
            v.push(x);
        }
        rows.push((*line, v));
    }
    Ok(rows)
}

/// A model from a station table: the semispan, sweep, units and name are given (the table
/// holds the stations only); validated, an error naming the row's line.
pub fn model_from_table(
    text: &str,
    delimiter: Option<u8>,
    origin: &str,
    semispan: f64,
    sweep_deg: f64,
    units: &str,
    name: &str,
) -> Result<Model, TableError> {
    let t = parse(text, delimiter, origin)?;
    let stations = t.stations(origin)?;
    let model = Model {
        name: name.to_string(),
        units: units.to_string(),
        semispan,
        sweep_deg,
        stations,
        fuselage: Default::default(),
        point_masses: Vec::new(),
        suspension: Default::default(),
        analysis: Default::default(),
        aero: None,
    };
    model.validate().map_err(|e| {
        let line = match e.path {
            crate::model::Field::Station(i, _) => t.rows.get(i).map(|r| r.0),
            _ => None,
        };
        TableError {
            origin: origin.into(),
            line,
            problem: TableProblem::Invalid(e),
        }
    })?;
    Ok(model)
}

/// The station table as CSV: a header of the schema names, one row per station, every
/// number in the shortest form that reads back exactly; chord and ea when every station has
/// them.
pub fn stations_csv(model: &Model) -> String {
    let aero = model
        .stations
        .iter()
        .all(|s| s.chord.is_some() && s.ea.is_some());
    let fields: Vec<StationField> = if aero {
        StationField::ALL.to_vec()
    } else {
        StationField::BEAM.to_vec()
    };
    let mut out = fields
        .iter()
        .map(|f| f.name())
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for s in &model.stations {
        let row: Vec<String> = fields
            .iter()
            .map(|f| num(s.get(*f).unwrap_or(0.0)))
            .collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// The distinct station positions ξ of a model (a step's two rows are one position).
pub fn station_positions(model: &Model) -> Vec<f64> {
    let mut xs: Vec<f64> = model.stations.iter().map(|s| s.x).collect();
    xs.dedup();
    xs
}

/// Every mode's shape at the stations, one row per mode and station:
/// `mode,frequency_hz,rigid,xi,y,phi` (y in the model's length unit, φ in radians, the mode
/// mass-normalized, `qᵀ M q = 1`, as `solve --json --shapes`).
pub fn shapes_csv(model: &Model, sol: &Solution) -> String {
    let xs = station_positions(model);
    let mut out = String::from("mode,frequency_hz,rigid,xi,y,phi\n");
    for (i, m) in sol.modes().iter().enumerate() {
        let s = sol.shape_at(i, &xs);
        for k in 0..s.x.len() {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{}",
                m.n,
                m.hz(),
                m.rigid,
                s.x[k],
                s.y[k],
                s.phi[k]
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pasted block whose lines a terminal ended with carriage returns names the line of
    /// the bad cell as the user counts it.
    #[test]
    fn a_pasted_block_numbers_its_lines_whatever_ends_them() {
        for text in ["x,EI\n0.3,abc\n", "x,EI\r0.3,abc\r", "x,EI\r\n0.3,abc"] {
            let e = parse_block(text, &[StationField::X, StationField::Ei], "paste").unwrap_err();
            assert_eq!(e.line, Some(2), "{text:?}: {e}");
            assert!(e.to_string().starts_with("paste:2: "), "{e}");
        }
    }

    #[test]
    fn columns_in_any_order_and_unknown_ones_refused() {
        let t = parse("GJ,x,EI,m,me,Im\n1,0,2,3,0,4\n1,1,2,3,0,4\n", None, "t.csv").unwrap();
        let s = t.stations("t.csv").unwrap();
        assert_eq!(s[1].x, 1.0);
        assert_eq!(s[0].ei, 2.0);
        assert_eq!(s[0].gj, 1.0);
        let e = parse("x,m,EA2\n0,1,2\n", None, "t.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:1: column 3 'EA2' is not a station quantity (x, m, me, Im, EI, GJ, chord, ea)"
        );
        let e = parse("x\tm\n0\tabc\n", None, "t.tsv").unwrap_err();
        assert_eq!(e.to_string(), "t.tsv:2: m is 'abc', not a number");
        let e = parse("x,m,EI\n0,1,2\n", None, "t.csv")
            .unwrap()
            .stations("t.csv")
            .unwrap_err();
        assert!(e.to_string().contains("no column me"), "{e}");
    }
}
