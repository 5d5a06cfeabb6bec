//! `flexspace modes K.mtx M.mtx [--count N] [--shift S] [--tol T] [--block B]`: the lowest modes
//! of `Kφ = ω²Mφ` for a stiffness and a mass matrix from any finite-element code (Matrix Market,
//! both triangles or symmetric storage), optionally the shapes as a Matrix Market array.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::fe::eigen::{lowest_modes, ModeOptions, ModesOutcome};
use flexspace::io::{read_matrix_market, MtxField};
use serde::Serialize;

use crate::outln;
use crate::output::{ms, usage, write_atomic, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// The stiffness matrix K (Matrix Market, real, symmetric positive semidefinite).
    k: PathBuf,
    /// The mass matrix M (Matrix Market, real, symmetric positive semidefinite).
    m: PathBuf,
    /// How many of the lowest modes.
    #[arg(long, default_value_t = 12)]
    count: usize,
    /// The shift sigma of (K - sigma M)^-1 M (rad^2/s^2); default: automatic (two passes).
    #[arg(long, allow_hyphen_values = true)]
    shift: Option<f64>,
    /// Residual tolerance relative to the eigenvalue.
    #[arg(long, default_value_t = ModeOptions::default().tol)]
    tol: f64,
    /// Block size (resolves eigenvalues of multiplicity up to it).
    #[arg(long, default_value_t = ModeOptions::default().block)]
    block: usize,
    /// Models up to this many dof are solved densely.
    #[arg(long, default_value_t = ModeOptions::default().dense_below)]
    dense_below: usize,
    /// Write the mass-normalised shapes (dof x modes) as a Matrix Market array.
    #[arg(long, value_name = "OUT.mtx")]
    shapes: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace modes`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// The order of K and M (dof).
    dof: usize,
    /// Stored entries of K and M.
    nnz: [usize; 2],
    /// The modes: eigenvalues, frequencies (rad/s), residuals, method, shift, dimension.
    modes: ModesOutcome,
    /// Frequencies in Hz.
    frequencies_hz: Vec<f64>,
    /// Milliseconds: reading both files, the eigensolution.
    timings_ms: [f64; 2],
    /// The shapes file written, if any.
    shapes: Option<String>,
}

fn read(path: &std::path::Path) -> Result<faer::sparse::SparseColMat<usize, f64>, CliError> {
    let m = read_matrix_market(path)?;
    if m.field == MtxField::Pattern {
        return Err(usage(format!(
            "{}: a pattern file has no values; modes need a real matrix",
            path.display()
        )));
    }
    Ok(m.matrix)
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let (k, m) = (read(&args.k)?, read(&args.m)?);
    let tr = ms(t0);
    let mut o = ModeOptions::default();
    o.shift = args.shift;
    o.tol = args.tol;
    o.block = args.block;
    o.dense_below = args.dense_below;
    o.threads = crate::input::threads();
    let t1 = Instant::now();
    let md = lowest_modes(&k, &m, args.count, &o)?;
    let te = ms(t1);
    let shapes = match &args.shapes {
        Some(path) => {
            write_atomic(
                path,
                &flexspace::io::matrix_market_array_text(md.shapes.as_ref()),
            )?;
            Some(path.display().to_string())
        }
        None => None,
    };
    let s = Summary {
        dof: k.nrows(),
        nnz: [k.compute_nnz(), m.compute_nnz()],
        frequencies_hz: super::fe::hertz(&md.frequencies),
        modes: md,
        timings_ms: [tr, te],
        shapes,
    };
    crate::output::emit(out, args.json, &s, print)
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "{} dof ({} + {} entries); read {:.1} ms, {} modes by {} in {:.1} ms (dimension {}, shift {:e})",
        s.dof,
        s.nnz[0],
        s.nnz[1],
        s.timings_ms[0],
        s.modes.frequencies.len(),
        s.modes.method,
        s.timings_ms[1],
        s.modes.dimension,
        s.modes.shift
    );
    super::fe::print_modes(out, &s.modes, &s.frequencies_hz);
    if let Some(p) = &s.shapes {
        outln!(out, "wrote {p}");
    }
}
