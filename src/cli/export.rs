//! `wingmodes export MODEL --format bdf|csv`: the model as a Nastran SOL 103 deck that
//! `import` reads back to the same model (`wingmodes::nastran::export`), or its station table
//! as CSV. To standard output (also `-o -`), or `-o FILE` (never over a file that exists unless
//! `--force`, never over the model itself).

use wingmodes::Model;

use wingmodes::{nastran, spreadsheet};

use super::{Failure, write_output};
use crate::{ExportArgs, ExportFormat};

pub fn run(args: &ExportArgs) -> Result<(), Failure> {
    let model = Model::load(&args.model).map_err(|e| e.to_string())?;
    let source = args.model.display().to_string();
    let text = match args.format {
        ExportFormat::Bdf => nastran::export(&model, &source),
        ExportFormat::Csv => spreadsheet::stations_csv(&model),
    };
    write_output(args.output.as_deref(), &text, args.force, &args.model, &[])
}
