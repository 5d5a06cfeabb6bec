//! Output shared by the subcommands: the error type, the text buffer, JSON, files written whole.

use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;

/// An error of the command line: the library's, or a use of the command line that cannot work.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The library's error.
    #[error(transparent)]
    Lib(#[from] flexspace::Error),
    /// A bad combination of arguments, an argument out of range, a file that cannot be read or
    /// written (the message names the flag or the path).
    #[error("{0}")]
    Usage(String),
}

macro_rules! from_lib {
    ($($t:ty),* $(,)?) => {$(
        impl From<$t> for CliError {
            fn from(e: $t) -> Self {
                CliError::Lib(e.into())
            }
        }
    )*};
}

from_lib!(
    flexspace::beam::BeamError,
    flexspace::closed_loop::ClosedLoopError,
    flexspace::control::ControlError,
    flexspace::coupling::CouplingError,
    flexspace::data::DataError,
    flexspace::fe::FeError,
    flexspace::hoop_column::HoopColumnError,
    flexspace::io::IoError,
    flexspace::linalg::LinalgError,
    flexspace::model::ModelError,
    flexspace::ode::OdeError,
    flexspace::orbit::OrbitError,
    flexspace::report::ReportError,
    flexspace::solar::SolarError,
    flexspace::structure::StructureError,
);

/// A usage error.
pub fn usage(message: impl Into<String>) -> CliError {
    CliError::Usage(message.into())
}

/// `writeln!` into the output buffer (writing to a `String` cannot fail).
#[macro_export]
macro_rules! outln {
    ($o:expr, $($t:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($o, $($t)*);
    }};
}

/// Pretty JSON of a summary.
pub fn json<T: serde::Serialize>(v: &T) -> Result<String, CliError> {
    serde_json::to_string_pretty(v).map_err(|e| usage(format!("JSON output failed: {e}")))
}

/// The end of a subcommand: the summary as JSON, or printed by `print`; success.
pub fn emit<T: serde::Serialize>(
    out: &mut String,
    as_json: bool,
    s: &T,
    print: impl FnOnce(&mut String, &T),
) -> Result<ExitCode, CliError> {
    if as_json {
        crate::outln!(out, "{}", json(s)?);
    } else {
        print(out, s);
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes `text` to `path` through a temporary `<name>.<ext>.partial` renamed into place, so that
/// a failure leaves no partial output file behind (removed on error).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), CliError> {
    write_atomic_with(path, |w| w.write_all(text.as_bytes()))
}

/// The `.partial` files being written: an interrupt removes them before the program exits.
static PARTIAL: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

fn partial_files() -> std::sync::MutexGuard<'static, Vec<std::path::PathBuf>> {
    PARTIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// As [`write_atomic`], the content streamed by `fill` into a buffered writer.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), CliError> {
    use std::io::Write as _;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let tmp = path.with_extension(format!("{ext}.partial"));
    partial_files().push(tmp.clone());
    let written = std::fs::File::create(&tmp).and_then(|f| {
        let mut w = std::io::BufWriter::new(f);
        fill(&mut w)?;
        w.flush()
    });
    let result = written
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            usage(format!("{}: {e}", path.display()))
        });
    partial_files().retain(|p| p != &tmp);
    result
}

/// On Ctrl-C (SIGINT): remove the `.partial` files being written, say so, exit with 130. Work
/// stops at once and no partial output is left behind; stdout, written only at the end, stays
/// empty.
pub fn stop_cleanly_on_interrupt() {
    let _ = ctrlc::set_handler(|| {
        for p in partial_files().iter() {
            let _ = std::fs::remove_file(p);
        }
        eprintln!("interrupted");
        std::process::exit(130);
    });
}

/// Writes the assembled output to stdout once; a closed pipe ends quietly.
pub fn write_stdout(out: &str, code: ExitCode) -> ExitCode {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(out.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            eprintln!("error: writing the output failed: {e}");
            ExitCode::from(2)
        }
        _ => code,
    }
}

/// A matrix as row-major nested vectors (JSON summaries).
pub fn rows(m: &faer::Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// X's rows for the output (absent when X went to a file) and the file's name.
pub type XOutput = (Option<Vec<Vec<f64>>>, Option<String>);

/// A solution matrix X for the output: written whole to `path` as Matrix Market (through a
/// temporary file renamed, so a failure leaves no partial file) and named, or kept as rows.
/// Returns (the rows, absent with a file; the file's name).
pub fn x_or_file(x: &faer::Mat<f64>, path: Option<&Path>) -> Result<XOutput, CliError> {
    match path {
        Some(p) => {
            let text = flexspace::io::matrix_market_text(
                flexspace::linalg::sparse_from_dense(x.as_ref()).as_ref(),
            );
            write_atomic(p, &text)?;
            Ok((None, Some(p.display().to_string())))
        }
        None => Ok((Some(rows(x)), None)),
    }
}

/// Prints the matrix `name` row by row (12 significant digits), or the file it was written to.
pub fn print_matrix(
    out: &mut String,
    name: &str,
    m: &Option<Vec<Vec<f64>>>,
    file: &Option<String>,
) {
    match (m, file) {
        (Some(m), _) => {
            crate::outln!(out, "{name}:");
            for row in m {
                let r: Vec<String> = row.iter().map(|v| format!("{v:.12e}")).collect();
                crate::outln!(out, "  {}", r.join(" "));
            }
        }
        (None, Some(f)) => crate::outln!(out, "{name} written to {f}"),
        _ => {}
    }
}

/// Complex numbers as `[re, im]` pairs (JSON summaries).
pub fn pairs(v: &[faer::c64]) -> Vec<[f64; 2]> {
    v.iter().map(|z| [z.re, z.im]).collect()
}

/// Milliseconds since `t`.
pub fn ms(t: std::time::Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// The error for `--rerun` in a build without the `rerun` feature.
#[cfg(not(feature = "rerun"))]
pub fn no_rerun(example: &str) -> CliError {
    usage(format!(
        "--rerun needs the `rerun` feature: cargo run --release --features rerun -- {example}"
    ))
}
