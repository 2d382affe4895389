//! The subcommands. Each loads a model, calls the library, and formats the result.

pub mod compare;
pub mod converge;
pub mod export;
pub mod flutter;
pub mod import;
pub mod render;
pub mod solve;
pub mod sweep;
pub mod verify;
pub mod workbench;

use wingmodes::model::FieldError;
use wingmodes::model::{BasisKind, Field, Setting};
use wingmodes::reference::FemError;
use wingmodes::{Analysis, Model, Solution, Solver};

use crate::AnalysisArgs;

/// Exit status for input that cannot be used (a model file, a stream, output that cannot be
/// written) and for a model that cannot be solved.
pub const EXIT_INPUT: u8 = 1;
/// Exit status for a command line that is not understood, or a flag value out of range.
pub const EXIT_USAGE: u8 = 2;

/// Why a command failed: the one-line message and the exit status.
#[derive(Debug)]
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl From<String> for Failure {
    /// Bad input (exit status 1).
    fn from(message: String) -> Failure {
        Failure {
            code: EXIT_INPUT,
            message,
        }
    }
}

/// Why a command's output has no finite-element reference to show. Not a failure: the
/// output says it in place of the reference.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Unreferenced {
    /// `verify`'s comparison.
    #[error("no reference: {0}")]
    Comparison(FemError),
    /// The error estimates of `solve` and `converge`.
    #[error("no error estimate: {0}")]
    Estimate(FemError),
    /// A solution of rigid modes only has nothing to compare.
    #[error("the Ritz solution has no elastic mode to compare")]
    NoElasticMode,
}

/// A flag value that cannot be used (exit status 2).
pub fn usage(message: impl Into<String>) -> Failure {
    Failure {
        code: EXIT_USAGE,
        message: message.into(),
    }
}

/// The command line's flag for each analysis setting. The library names a setting by its
/// schema name (`sweep_points`); a message about a value given on the command line names the
/// flag it came from (`--points`).
pub const SETTING_FLAGS: &[(Setting, &str)] = &[
    (Setting::BendingModes, "--bending-modes"),
    (Setting::TorsionModes, "--torsion-modes"),
    (Setting::OmegaMax, "--omega-max"),
    (Setting::SweepPoints, "--points"),
];

/// The flag of a setting (its schema name if the table had none).
pub fn flag(setting: Setting) -> &'static str {
    SETTING_FLAGS
        .iter()
        .find(|(s, _)| *s == setting)
        .map_or(setting.name(), |(_, f)| f)
}

/// A field error as the command line says it: a setting by its flag, anything else by its
/// schema path.
pub fn field_message(e: &FieldError) -> String {
    match e.path {
        Field::Setting(s) => format!("{}: {}", flag(s), e.reason()),
        _ => e.to_string(),
    }
}

/// A loaded model and the analysis the command line asks for.
pub struct Loaded {
    pub model: Model,
    pub analysis: Analysis,
}

/// Load the model and resolve the analysis: command-line flags over the model's defaults.
pub fn load(args: &AnalysisArgs) -> Result<Loaded, Failure> {
    let model = Model::load(&args.model).map_err(|e| e.to_string())?;
    let mut analysis = Analysis::from_model(&model);
    if let Some(c) = args.case {
        analysis.case = c;
    }
    if let Some(c) = args.coupling {
        analysis.coupling = c;
    }
    if let Some(n) = args.bending_modes {
        analysis.bending_modes = n;
    }
    if let Some(m) = args.torsion_modes {
        analysis.torsion_modes = m;
    }
    if let Some(b) = args.basis {
        analysis.basis = b;
    }
    // The model's own defaults were validated with it: what fails here came from a flag.
    analysis.check().map_err(|e| usage(field_message(&e)))?;
    Ok(Loaded { model, analysis })
}

/// Solve, turning a solver refusal into the one-line message; the solution's warnings go to
/// standard error.
pub fn solve(l: &Loaded) -> Result<Solution, Failure> {
    let sol = Solver::new()
        .solve(&l.model, &l.analysis)
        .map_err(|e| Failure::from(format!("{}: {e}", l.model.name)))?;
    warn(&sol);
    Ok(sol)
}

/// Write a command's output to standard output. A reader that goes away early (`| head`) ends
/// the output quietly; any other write failure is an error, and so is a standard output that
/// is closed or not open for writing (`1>&-`), which std would otherwise ignore.
pub fn emit(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    stdout_writable()?;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(format!("cannot write output: {e}").into()),
    }
}

/// Refuse a standard output that cannot be written at all: closed (`1>&-`) or opened
/// read-only. A closed one never reaches the program as closed: std opens `/dev/null`
/// read-write in its place before `main` (and would also take a write to a closed descriptor
/// as success), so the output would be lost without a word. A shell's `> /dev/null` opens it
/// write-only, so it is still accepted; `1<> /dev/null` is refused like a closed stdout.
#[cfg(unix)]
fn stdout_writable() -> Result<(), Failure> {
    let closed = Err(Failure::from(
        "cannot write output: standard output is closed".to_string(),
    ));
    // SAFETY: F_GETFL on a descriptor number has no memory effects; it fails with EBADF when
    // the descriptor is not open.
    let flags = unsafe { libc::fcntl(libc::STDOUT_FILENO, libc::F_GETFL) };
    if flags == -1 {
        return closed;
    }
    match flags & libc::O_ACCMODE {
        libc::O_RDONLY => Err(Failure::from(
            "cannot write output: standard output is not open for writing".to_string(),
        )),
        libc::O_RDWR if stdout_is_dev_null() => closed,
        _ => Ok(()),
    }
}

/// Whether descriptor 1 is the `/dev/null` device.
#[cfg(unix)]
fn stdout_is_dev_null() -> bool {
    use std::os::unix::fs::MetadataExt;
    let Ok(null) = std::fs::metadata("/dev/null") else {
        return false;
    };
    // SAFETY: fstat writes a `stat` into the zeroed buffer it is given, which lives across
    // the call.
    let mut st: libc::stat = unsafe { std::mem::zeroed() };
    if unsafe { libc::fstat(libc::STDOUT_FILENO, &mut st) } != 0 {
        return false;
    }
    (st.st_mode & libc::S_IFMT) == libc::S_IFCHR && st.st_rdev as u64 == null.rdev()
}

#[cfg(not(unix))]
fn stdout_writable() -> Result<(), Failure> {
    Ok(())
}

/// Write a command's output: to standard output without `-o` or with `-o -`, else atomically
/// to the file named, over an existing one only with `force` and never over `input`, the file
/// the command read (an export or import onto its own source would destroy it). `notes` go to
/// standard error once the output is written.
pub fn write_output(
    out: Option<&std::path::Path>,
    text: &str,
    force: bool,
    input: &std::path::Path,
    notes: &[String],
) -> Result<(), Failure> {
    use wingmodes::model::{Expect, SaveOutcome, save};
    let say = || notes.iter().for_each(|n| note(n));
    let Some(out) = out.filter(|o| o.as_os_str() != "-") else {
        emit(text)?;
        say();
        return Ok(());
    };
    let same = |a: &std::path::Path, b: &std::path::Path| matches!((std::fs::canonicalize(a), std::fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y);
    if same(out, input) {
        return Err(format!(
            "{}: is the file this command reads: name another output file",
            printable(&out.display().to_string())
        )
        .into());
    }
    let expect = if force {
        Expect::Overwrite
    } else {
        Expect::New
    };
    match save(out, text, expect).map_err(|e| e.to_string())? {
        SaveOutcome::Saved(_) => {
            say();
            note(&format!(
                "wingmodes: wrote {}",
                printable(&out.display().to_string())
            ));
            Ok(())
        }
        SaveOutcome::Exists(p) => Err(format!(
            "{}: exists: name another file, or add --force to replace it",
            p.display()
        )
        .into()),
        SaveOutcome::ChangedOnDisk(_) => {
            Err(format!("{}: changed while writing", out.display()).into())
        }
    }
}

/// A line for standard error (diagnostics that must not mix with the data on stdout). A
/// closed stderr is ignored rather than a reason to fail.
pub fn note(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{text}");
}

pub use wingmodes::report::{printable, sig};

/// The header lines of a report.
pub fn header(l: &Loaded, sol: Option<&Solution>) -> String {
    let a = &l.analysis;
    let units = if l.model.units.is_empty() {
        String::new()
    } else {
        format!(" ({})", printable(&l.model.units))
    };
    let coords = sol
        .map(|s| format!(", {} coordinates", s.reduction().len()))
        .unwrap_or_default();
    format!(
        "model: {}{units}\nanalysis: {}, {}, N = {}, M = {}, {}{coords}, sweep {} deg",
        printable(&l.model.name),
        a.case,
        a.coupling,
        a.bending_modes,
        a.torsion_modes,
        basis_text(a.basis, sol),
        wingmodes::model::num(l.model.sweep_deg)
    )
}

/// "cantilever basis", or "enriched basis (+3 bending, +2 twist functions)".
pub fn basis_text(kind: BasisKind, sol: Option<&Solution>) -> String {
    match (kind, sol) {
        (BasisKind::Enriched, Some(s)) => {
            let b = s.basis();
            let (n, m) = b.cantilever_counts();
            format!(
                "enriched basis (+{} bending, +{} twist functions)",
                b.n_bending() - n,
                b.n_torsion() - m
            )
        }
        (k, _) => format!("{k} basis"),
    }
}

/// Print the solution's warnings on standard error, one line each.
pub fn warn(sol: &Solution) {
    for w in sol.warnings() {
        note(&format!("wingmodes: warning: {w}"));
    }
}

/// The solution's warnings as JSON strings.
pub fn warnings_json(sol: &Solution) -> Vec<String> {
    sol.warnings().iter().map(|w| w.to_string()).collect()
}
