//! `wingmodes`: the command line. With no subcommand it opens the workbench; the headless
//! subcommands serve scripts and tests. Everything here is a thin layer over the library.

mod cli;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use wingmodes::determinant::Method;
use wingmodes::model::BasisKind;
use wingmodes::{Case, Coupling};

/// The exit statuses, for `--help` (`docs/cli.md` has the same table).
const EXIT_CODES: &str = "\
Exit status:
  0    success (also when the reader of the output goes away early, as with | head)
  1    bad input: a model file or stream that cannot be used, a model that cannot be solved,
       output that cannot be written; the workbench: the terminal went away
  2    usage: an unknown flag, a flag value that is not understood or out of range
  101  the workbench hit an internal error (its edits are in the recovery file)
  128+N  the workbench was ended by signal N: 129 SIGHUP, 130 SIGINT, 131 SIGQUIT, 143 SIGTERM
       (its edits are in the recovery file)
Every error is one line on standard error.";

#[derive(Parser, Debug)]
#[command(
    name = "wingmodes",
    version,
    about = "Coupled bending-torsion modes of swept wings (NACA TN 1747), with a terminal workbench",
    args_conflicts_with_subcommands = true,
    after_help = EXIT_CODES
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Model file to open in the workbench (default: the embedded NACA TN 1747 airplane).
    model: Option<PathBuf>,
    /// Draw charts and borders with ASCII only.
    #[arg(long)]
    ascii: bool,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Natural frequencies, error estimates and the mass summary of a model (and optionally
    /// mode shapes, sensitivities, CSV).
    Solve(SolveArgs),
    /// The characteristic determinant D(ω)/det(M_r) over a frequency range, as CSV.
    Sweep(SweepArgs),
    /// Ritz frequencies against a reference: the exact solution where the model has one, the
    /// converged finite-element reference otherwise.
    Verify(VerifyArgs),
    /// Frequencies as the number of terms grows.
    Converge(ConvergeArgs),
    /// Flutter (p-k) and divergence speeds on the modes, with the V-g branches.
    Flutter(FlutterArgs),
    /// Replay keys in the workbench headlessly and print the final frame.
    Render(RenderArgs),
    /// Match the modes of a model to those of a baseline (mass-weighted MAC) and show the change.
    Compare(CompareArgs),
    /// A Nastran stick model (.bdf, .dat, ...) or a station table (.csv, .tsv) as a model file.
    Import(ImportArgs),
    /// A model as a Nastran SOL 103 deck (--format bdf) or its station table (--format csv).
    Export(ExportArgs),
}

/// `import INPUT --units U`.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// A Nastran deck (bulk data: free, small or large field, INCLUDEs), or a table of
    /// stations with a header (x, m, me, Im, EI, GJ, chord, ea in any order; x is x/L);
    /// - for standard input (a deck unless --format says otherwise).
    pub input: PathBuf,
    /// The deck's or table's consistent units (SI, in-lb-s, ft-slug-s, ...): required, since
    /// neither says, and the model's units label.
    #[arg(long)]
    pub units: Option<String>,
    /// Tables only: the semispan L (x in the table is x/L).
    #[arg(long, allow_negative_numbers = true)]
    pub semispan: Option<f64>,
    /// Tables only: the sweep angle in degrees (default 0).
    #[arg(long, allow_negative_numbers = true)]
    pub sweep: Option<f64>,
    /// The model's name (default: the file name without its extension).
    #[arg(long)]
    pub name: Option<String>,
    /// bdf | csv | tsv (default: from the extension; anything but .csv and .tsv is a deck).
    #[arg(long, value_parser = ["bdf", "csv", "tsv"])]
    pub format: Option<String>,
    /// Write the model to this file instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// With -o: replace the file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// What `export` writes.
#[derive(clap::ValueEnum, Debug, Clone, Copy)]
pub enum ExportFormat {
    /// A Nastran SOL 103 deck (large field) that `import` reads back to the same model.
    Bdf,
    /// The station table (x, m, me, Im, EI, GJ[, chord, ea]) as CSV.
    Csv,
}

/// `export MODEL --format F`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// Model file, or - for standard input.
    pub model: PathBuf,
    /// bdf (a Nastran SOL 103 deck) | csv (the station table)
    #[arg(long)]
    pub format: ExportFormat,
    /// Write to this file instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// With -o: replace the file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Analysis options shared by the commands; each overrides the model's `analysis` block.
#[derive(Args, Debug, Clone)]
pub struct AnalysisArgs {
    /// Model file, or - for standard input.
    pub model: PathBuf,
    /// symmetric | antisymmetric | cantilever
    #[arg(long)]
    pub case: Option<Case>,
    /// coupled | bending | torsion
    #[arg(long)]
    pub coupling: Option<Coupling>,
    /// N, cantilever bending functions (0..40).
    #[arg(long)]
    pub bending_modes: Option<usize>,
    /// M, cantilever torsion functions (0..40).
    #[arg(long)]
    pub torsion_modes: Option<usize>,
    /// cantilever (the paper's functions) | enriched (plus static responses at point masses,
    /// steps and kinks; the default where the model has point masses or steps)
    #[arg(long)]
    pub basis: Option<BasisKind>,
}

#[derive(Args, Debug)]
pub struct SolveArgs {
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Print the modes as CSV instead of a table; with --shapes, every mode's y and phi at
    /// the stations (mode,frequency_hz,rigid,xi,y,phi).
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// The mode shapes: the nodes of y and phi in the table, each mode's shape at 101
    /// stations with --json, every mode at the model's stations with --csv.
    #[arg(long)]
    pub shapes: bool,
    /// The logarithmic sensitivity (p/f)(df/dp) of each elastic frequency to every station,
    /// point-mass, fuselage and spring value: a table per mode, or in each mode's JSON object.
    #[arg(long, conflicts_with = "csv")]
    pub sensitivities: bool,
}

/// `compare BASE NEW`: the analysis flags apply to both models.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The baseline model file.
    pub baseline: PathBuf,
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Upper end of the sweep, rad/s (default: the model's, else automatic).
    #[arg(long, allow_negative_numbers = true)]
    pub omega_max: Option<f64>,
    /// Number of sweep points (default: the model's, else 800).
    #[arg(long)]
    pub points: Option<usize>,
    /// tridiagonal (Sturm-checked, default) | lu (the paper's Crout method at every point)
    #[arg(long, default_value = "tridiagonal")]
    pub method: Method,
}

#[derive(Args, Debug)]
pub struct VerifyArgs {
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// With `--bending-modes N` the study holds N and steps M (with `--torsion-modes M` the
/// other way round); with neither, N = M steps together.
#[derive(Args, Debug)]
pub struct ConvergeArgs {
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Largest term count in the study (2..40); rows are 2, 4, ... up to it.
    #[arg(long, default_value_t = 12)]
    pub max_terms: usize,
    /// Number of elastic modes followed.
    #[arg(long, default_value_t = 4)]
    pub modes: usize,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The model needs aerodynamic data: an `aero` block and `chord`, `ea` on every station.
#[derive(Args, Debug)]
pub struct FlutterArgs {
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Print one JSON object instead of a table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV (one row per speed and branch) instead of a table.
    #[arg(long)]
    pub csv: bool,
    /// Flight conditions by air density, in the model's units, comma-separated
    /// (1.225,0.7361): one flutter result per density, in place of the model's conditions.
    #[arg(
        long,
        value_delimiter = ',',
        conflicts_with = "altitude",
        value_name = "LIST"
    )]
    pub density: Vec<f64>,
    /// Flight conditions by altitude of the standard atmosphere (ISA 1976), metres from 0 to
    /// 20000, comma-separated (0,5000,11000): density and, for a compressible model, speed of
    /// sound in the model's units, which must be SI, in-lb-s or ft-slug-s.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub altitude: Vec<f64>,
    /// With --json: the logarithmic sensitivities (p/V)(dV/dp) of the first instability's
    /// speed to every station, point-mass and fuselage value.
    #[arg(long, requires = "json")]
    pub sensitivities: bool,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Model file, or - for standard input.
    pub model: PathBuf,
    /// Frame size, WxH.
    #[arg(long, default_value = "120x40", allow_hyphen_values = true)]
    pub size: String,
    /// Keys to replay, vim notation: "jj<Enter>1.2e10<Enter>c" (may start with -: --keys -j).
    #[arg(long, default_value = "", allow_hyphen_values = true)]
    pub keys: String,
    /// ASCII glyphs only.
    #[arg(long)]
    pub ascii: bool,
}

fn main() -> ExitCode {
    let argv: Vec<std::ffi::OsString> = std::env::args_os().collect();
    if let Some(e) = unknown_subcommand(&argv) {
        return usage_error(&e);
    }
    let cli = match Cli::try_parse_from(&argv) {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    let result = match cli.command {
        Some(Command::Solve(a)) => cli::solve::run(&a),
        Some(Command::Sweep(a)) => cli::sweep::run(&a),
        Some(Command::Verify(a)) => cli::verify::run(&a),
        Some(Command::Converge(a)) => cli::converge::run(&a),
        Some(Command::Flutter(a)) => cli::flutter::run(&a),
        Some(Command::Render(a)) => cli::render::run(&a),
        Some(Command::Compare(a)) => cli::compare::run(&a),
        Some(Command::Import(a)) => cli::import::run(&a),
        Some(Command::Export(a)) => cli::export::run(&a),
        None => cli::workbench::run(cli.model.as_deref(), cli.ascii),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            let hint = if f.code == cli::EXIT_USAGE {
                " (see wingmodes --help)"
            } else {
                ""
            };
            // One line, whatever the message quotes (a file name with a newline, a model
            // name with an escape sequence).
            cli::note(&format!("wingmodes: {}{hint}", cli::printable(&f.message)));
            ExitCode::from(f.code)
        }
    }
}

/// `wingmodes slove m.yaml`: a first word that is no file and no subcommand but near one is
/// an unknown subcommand (clap's error with its suggestion), not a model for the workbench.
/// Without a near subcommand it stays the workbench's model (which then says it cannot be
/// opened).
fn unknown_subcommand(argv: &[std::ffi::OsString]) -> Option<clap::Error> {
    use clap::Subcommand as _;
    use clap::error::ErrorKind;
    let first = argv.get(1)?.to_str()?;
    if first.starts_with('-') || std::path::Path::new(first).exists() {
        return None;
    }
    let cmd =
        Command::augment_subcommands(clap::Command::new("wingmodes")).subcommand_required(true);
    if cmd.get_subcommands().any(|c| c.get_name() == first) {
        return None;
    }
    let e = cmd.try_get_matches_from(argv).err()?;
    (e.kind() == ErrorKind::InvalidSubcommand && e.to_string().contains("similar")).then_some(e)
}

/// A command line clap did not accept: `--help` and `--version` print as clap does; anything
/// else is one line, clap's first, with its suggestion ("a similar argument exists") and a
/// pointer to `--help`, and exit status 2.
fn usage_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        // A closed stdout cannot show the help; there is nothing better to do.
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    // clap's message is a paragraph (which may name the arguments on its next lines), then a
    // tip and the usage: the first paragraph, on one line.
    let text = e.to_string();
    let first: Vec<&str> = text
        .lines()
        .map(str::trim)
        .skip_while(|l| l.is_empty())
        .take_while(|l| !l.is_empty())
        .collect();
    let mut first = first.join(" ");
    // clap's suggestions: "tip: a similar argument exists: '--json'"
    for tip in text
        .lines()
        .map(str::trim)
        .filter_map(|l| l.strip_prefix("tip: "))
    {
        if tip.contains("similar") || tip.contains("did you mean") {
            first.push_str("; ");
            first.push_str(tip);
        }
    }
    let first = first.replace("unrecognized subcommand", "unknown subcommand");
    let first = first.strip_prefix("error: ").unwrap_or(&first);
    let first = if first.is_empty() {
        "the command line is not understood"
    } else {
        first
    };
    cli::note(&format!(
        "wingmodes: {} (see wingmodes --help)",
        cli::printable(&wingmodes::model::short_numbers(first))
    ));
    ExitCode::from(cli::EXIT_USAGE)
}
