//! `flexspace schur A.mtx [--out-u U.mtx] [--out-t T.mtx]`: the real Schur form `A = U T Uᵀ`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use serde::Serialize;

use super::lqr::Timings;
use crate::input::read_dense_square;
use crate::outln;
use crate::output::{ms, pairs, print_matrix, x_or_file, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// A (Matrix Market, n x n).
    a: PathBuf,
    /// Write U to this Matrix Market file instead of printing it.
    #[arg(long)]
    out_u: Option<PathBuf>,
    /// Write T to this Matrix Market file instead of printing it.
    #[arg(long)]
    out_t: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace schur`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of A.
    n: usize,
    /// The eigenvalues `[re, im]`, block by block down T's diagonal.
    eigenvalues: Vec<[f64; 2]>,
    /// `‖A − U T Uᵀ‖_F / ‖A‖_F` from the data as read.
    residual_rel: f64,
    /// `‖UᵀU − I‖_F`.
    orthogonality: f64,
    /// U row-major (absent with `--out-u`).
    #[serde(skip_serializing_if = "Option::is_none")]
    u: Option<Vec<Vec<f64>>>,
    /// Where U was written (with `--out-u`).
    #[serde(skip_serializing_if = "Option::is_none")]
    u_file: Option<String>,
    /// T row-major (absent with `--out-t`).
    #[serde(skip_serializing_if = "Option::is_none")]
    t: Option<Vec<Vec<f64>>>,
    /// Where T was written (with `--out-t`).
    #[serde(skip_serializing_if = "Option::is_none")]
    t_file: Option<String>,
    /// Milliseconds: reading the file, the decomposition (with its checks).
    timings_ms: Timings,
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "real Schur form of order {}: ||A - U T U^T||_F / ||A||_F = {:.2e}, ||U^T U - I||_F = {:.2e}",
        s.n,
        s.residual_rel,
        s.orthogonality
    );
    outln!(out, "eigenvalues:");
    for [re, im] in &s.eigenvalues {
        outln!(out, "  {re:.12e} {im:+.12e}i");
    }
    print_matrix(out, "U", &s.u, &s.u_file);
    print_matrix(out, "T", &s.t, &s.t_file);
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let a = read_dense_square(&args.a)?;
    let read = ms(t0);
    let t1 = Instant::now();
    let opts = flexspace::linalg::SchurOptions {
        threads: crate::input::threads(),
    };
    let s = flexspace::linalg::real_schur(a.as_ref(), &opts)?;
    let solve = ms(t1);
    // each factor goes to its file (written whole: a failure leaves no partial file) or into
    // the output
    let (u, u_file) = x_or_file(&s.u, args.out_u.as_deref())?;
    let (t, t_file) = x_or_file(&s.t, args.out_t.as_deref())?;
    let summary = Summary {
        n: a.nrows(),
        eigenvalues: pairs(&s.eigenvalues),
        residual_rel: s.relative_residual,
        orthogonality: s.orthogonality,
        u,
        u_file,
        t,
        t_file,
        timings_ms: Timings { read, solve },
    };
    crate::output::emit(out, args.json, &summary, print)
}
