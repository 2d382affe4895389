//! `wingmodes import DECK.bdf | TABLE.csv | TABLE.tsv --units U`: a Nastran stick model or a
//! spreadsheet's station table as a model file (`wingmodes::nastran`,
//! `wingmodes::spreadsheet`). The model goes to standard output or `-o FILE` (never over a
//! file that exists unless `--force`); what the beam model left out of a deck is one line on
//! standard error.

use std::path::Path;

use wingmodes::model::read_source;
use wingmodes::{Model, nastran, spreadsheet};

use super::{Failure, printable, usage, write_output};
use crate::ImportArgs;

/// What an input file is, by its extension (or `--format`).
fn format_of(args: &ImportArgs) -> &'static str {
    if let Some(f) = &args.format {
        return match f.as_str() {
            "csv" => "csv",
            "tsv" => "tsv",
            _ => "bdf",
        };
    }
    match args
        .input
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .as_deref()
    {
        Some("csv") => "csv",
        Some("tsv") | Some("tab") => "tsv",
        _ => "bdf",
    }
}

pub fn run(args: &ImportArgs) -> Result<(), Failure> {
    let Some(units) = args.units.as_deref().filter(|u| !u.trim().is_empty()) else {
        return Err(usage(
            "import needs --units: a deck or a table does not say which consistent system it uses (SI, in-lb-s, ft-slug-s, ...), and none is guessed",
        ));
    };
    let name_of = |p: &Path| {
        p.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "imported".into())
    };
    // What the import says goes out once the model is written.
    let mut notes: Vec<String> = Vec::new();
    let model: Model = match format_of(args) {
        "bdf" => {
            if args.semispan.is_some() || args.sweep.is_some() {
                return Err(usage(
                    "--semispan and --sweep are for tables: a deck's geometry comes from its grids",
                ));
            }
            let imported = if args.input.as_os_str() == "-" {
                // standard input: through the bounded input path, INCLUDEs from here
                let src = read_source(&args.input).map_err(|e| e.to_string())?;
                nastran::import_text(&src.text, &src.origin.name(), units)
            } else {
                nastran::import(&args.input, units)
            }
            .map_err(|e| e.to_string())?;
            let m = &imported.model;
            notes.push(format!(
                "wingmodes: imported {}: semispan {}, sweep {} deg, {} stations, {} point masses{}, {} case",
                printable(&args.input.display().to_string()),
                wingmodes::model::num(m.semispan),
                wingmodes::model::num(m.sweep_deg),
                m.stations.len(),
                m.point_masses.len(),
                if m.fuselage.is_zero() {
                    ""
                } else {
                    ", fuselage"
                },
                m.analysis.case.unwrap_or_default()
            ));
            if !imported.ignored.is_empty() {
                notes.push(format!(
                    "wingmodes: ignored: {}",
                    imported.ignored.join("; ")
                ));
            }
            imported.model
        }
        kind => {
            let Some(l) = args.semispan else {
                return Err(usage(
                    "a table needs --semispan: its x column is x/L, so the length is not in it",
                ));
            };
            let src = read_source(&args.input).map_err(|e| e.to_string())?;
            let d = if kind == "tsv" { b'\t' } else { b',' };
            let origin = src.origin.name();
            spreadsheet::model_from_table(
                &src.text,
                Some(d),
                &origin,
                l,
                args.sweep.unwrap_or(0.0),
                units,
                &args.name.clone().unwrap_or_else(|| name_of(&args.input)),
            )
            .map_err(|e| e.to_string())?
        }
    };
    let mut model = model;
    if let Some(n) = &args.name {
        model.name = n.clone();
    }
    let text = model.to_yaml();
    write_output(
        args.output.as_deref(),
        &text,
        args.force,
        &args.input,
        &notes,
    )
}
