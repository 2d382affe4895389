//! Export (`x`): the Modes table and the selected mode's shape as files, beside the model.
//!
//! Four files, named after the model file (`transport_wing.yaml` → `transport_wing`; the
//! embedded example and standard input: in the current directory, `naca_tn1747_swept` and
//! `stdin`):
//!
//! - `NAME.modes.csv`: one row per mode, the columns of [`COLUMNS`];
//! - `NAME.modeN.csv`: the shape of the selected mode N, `xi,y,phi` at 101 equally spaced
//!   stations (ξ = 0, 0.01, …, 1; y in the model's length unit, φ in radians, the mode
//!   mass-normalized, `qᵀ M q = 1`, as `solve --shapes` gives it);
//! - `NAME.modes.json`: the model, units and analysis, the same rows as `modes`, and the
//!   shape as `shape: {mode, frequency_hz, xi, y, phi}`;
//! - `NAME.shapes.csv`: every mode's y and φ at the model's stations,
//!   `mode,frequency_hz,rigid,xi,y,phi` (as `solve --shapes --csv`).
//!
//! A name that exists is never overwritten: the whole set moves to `NAME-2.…`, `NAME-3.…`
//! (the first number for which none of the four exists). This module only builds the
//! contents and the names; the disk side (`tui::session`) writes them, each atomically.
//!
//! The columns of a row come from [`Row::of`]. `error_estimate` is the estimate of the solution
//! exported, empty while it is computed (the JSON's `error_estimates` says `current`,
//! `pending` or why there are none). The baseline columns (`baseline_n`,
//! `baseline_frequency_hz`, `delta_pct`, `mac`) come from one function, [`baseline_match`]:
//! the mode tracking's match, as the Modes panel shows it (matched by shape, with the MAC).

use std::fmt::Write as _;
use std::path::PathBuf;

use serde_json::{Value as Json, json};

use super::state::App;
pub use super::types::{Export, ExportError, ExportFile};
use crate::model::EMBEDDED_NAME;
use crate::solver::Mode;

/// Stations of the exported shape.
pub const SHAPE_POINTS: usize = 101;

/// The columns of the modes table, in order (CSV header and JSON keys).
pub const COLUMNS: [&str; 11] = [
    "n",
    "frequency_hz",
    "omega_rad_s",
    "rigid",
    "content",
    "bending_fraction",
    "error_estimate",
    "baseline_n",
    "baseline_frequency_hz",
    "delta_pct",
    "mac",
];

/// How a mode compares with the baseline: the baseline mode it is matched with, that mode's
/// frequency, the change in percent and the MAC of the match.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaselineMatch {
    pub baseline_n: Option<usize>,
    pub baseline_hz: Option<f64>,
    pub delta_pct: Option<f64>,
    pub mac: Option<f64>,
}

/// The baseline match of mode `i` as the Modes panel shows it: the mode tracking's match
/// (`App::tracking()`: the baseline mode matched by shape, its frequency, the change and the
/// MAC); all empty without a baseline, or with one of another case or coupling.
fn baseline_match(app: &App, i: usize) -> BaselineMatch {
    app.tracking()
        .filter(|t| t.not_compared.is_none())
        .and_then(|t| t.get(i))
        .map(|t| BaselineMatch {
            baseline_n: t.baseline_n,
            baseline_hz: t.baseline_hz,
            delta_pct: t.delta_pct,
            mac: t.mac,
        })
        .unwrap_or_default()
}

/// Whether the error estimates belong to the solution exported: `current`, `pending` (being
/// computed; the columns are empty) or the reason there are none.
fn estimates_state(app: &App) -> String {
    match app.estimates() {
        Some((Ok(_), true)) => "current".into(),
        Some((Err(why), true)) => why.to_string(),
        Some((_, false)) | None => "pending".into(),
    }
}

/// One row of the modes table.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    n: usize,
    hz: f64,
    omega: f64,
    rigid: bool,
    content: &'static str,
    bending_fraction: f64,
    /// Estimated relative error of the frequency against the finite-element reference (only
    /// the estimates of the solution exported: none while they are computed).
    error_estimate: Option<f64>,
    /// The baseline comparison ([`baseline_match`]).
    baseline: BaselineMatch,
}

impl Row {
    fn of(app: &App, i: usize, m: &Mode) -> Row {
        let error_estimate = match app.estimates() {
            Some((Ok(e), true)) if !m.rigid => {
                e.modes.get(i).copied().flatten().and_then(|e| e.error)
            }
            _ => None,
        };
        Row {
            n: m.n,
            hz: m.hz(),
            omega: m.omega,
            rigid: m.rigid,
            content: if m.rigid { "rigid" } else { m.content() },
            bending_fraction: m.bending_fraction,
            error_estimate,
            baseline: baseline_match(app, i),
        }
    }

    fn json(&self) -> Json {
        json!({
            "n": self.n,
            "frequency_hz": self.hz,
            "omega_rad_s": self.omega,
            "rigid": self.rigid,
            "content": self.content,
            "bending_fraction": self.bending_fraction,
            "error_estimate": self.error_estimate,
            "baseline_n": self.baseline.baseline_n,
            "baseline_frequency_hz": self.baseline.baseline_hz,
            "delta_pct": self.baseline.delta_pct,
            "mac": self.baseline.mac,
        })
    }

    fn csv(&self) -> String {
        let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        [
            self.n.to_string(),
            self.hz.to_string(),
            self.omega.to_string(),
            self.rigid.to_string(),
            self.content.to_string(),
            self.bending_fraction.to_string(),
            opt(self.error_estimate),
            self.baseline
                .baseline_n
                .map(|n| n.to_string())
                .unwrap_or_default(),
            opt(self.baseline.baseline_hz),
            opt(self.baseline.delta_pct),
            opt(self.baseline.mac),
        ]
        .join(",")
    }
}

/// The folder and file stem of an export: beside the model file, or in the current folder.
fn place(app: &App) -> (PathBuf, String) {
    match app.path() {
        Some(p) => {
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "wing".into());
            (dir, stem)
        }
        None => {
            let stem = if app.name() == EMBEDDED_NAME {
                "naca_tn1747_swept"
            } else {
                "stdin"
            };
            (PathBuf::from("."), stem.to_string())
        }
    }
}

/// The export of the app's current solution: `None` when there is no solution.
pub fn export(app: &App) -> Option<Export> {
    let sol = app.solution()?;
    let i = app.selected().min(sol.modes().len().checked_sub(1)?);
    let mode = &sol.modes()[i];
    let rows: Vec<Row> = sol
        .modes()
        .iter()
        .enumerate()
        .map(|(k, m)| Row::of(app, k, m))
        .collect();
    let shape = sol.shape(i, SHAPE_POINTS);
    let (dir, stem) = place(app);

    let mut table = COLUMNS.join(",");
    table.push('\n');
    for r in &rows {
        table.push_str(&r.csv());
        table.push('\n');
    }
    let mut shape_csv = String::from("xi,y,phi\n");
    for k in 0..shape.x.len() {
        let _ = writeln!(shape_csv, "{},{},{}", shape.x[k], shape.y[k], shape.phi[k]);
    }
    let a = app.analysis();
    let model = app.model();
    let doc = json!({
        "model": model.name,
        "units": model.units,
        "case": a.case.as_str(),
        "coupling": a.coupling.as_str(),
        "bending_modes": a.bending_modes,
        "torsion_modes": a.torsion_modes,
        "basis": a.basis.as_str(),
        "baseline": app.baseline().is_some(),
        "error_estimates": estimates_state(app),
        "modes": rows.iter().map(Row::json).collect::<Vec<_>>(),
        "shape": {
            "mode": mode.n,
            "frequency_hz": mode.hz(),
            "normalization": "mass-normalized: q^T M q = 1",
            "xi": shape.x,
            "y": shape.y,
            "phi": shape.phi,
        },
    });
    let mut json_text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    json_text.push('\n');
    Some(Export {
        dir,
        stem,
        files: vec![
            ExportFile {
                suffix: "modes.csv".into(),
                text: table,
            },
            ExportFile {
                suffix: "modes.json".into(),
                text: json_text,
            },
            ExportFile {
                suffix: format!("mode{}.csv", mode.n),
                text: shape_csv,
            },
            ExportFile {
                suffix: "shapes.csv".into(),
                text: crate::spreadsheet::shapes_csv(model, sol),
            },
        ],
    })
}
