//! `flexspace sylvester --a A --b B --c C [--method auto|schur|sign] [--out X.mtx]`: the
//! solution of the Sylvester equation `AX + XB = C`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::linalg::{MatrixEquationRoute, SylvesterOptions};
use serde::Serialize;

use super::lqr::Timings;
use super::lyapunov::MethodArg;
use crate::input::{read_dense, read_dense_square};
use crate::outln;
use crate::output::{ms, print_matrix, x_or_file, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// A (Matrix Market, m x m).
    #[arg(long)]
    a: PathBuf,
    /// B (Matrix Market, n x n).
    #[arg(long)]
    b: PathBuf,
    /// C (Matrix Market, m x n).
    #[arg(long)]
    c: PathBuf,
    /// auto (sign function when A and B are both stable or both anti-stable, checked, else a
    /// Schur route), schur (Hessenberg-Schur up to order 300, Bartels-Stewart beyond) or sign
    /// (sign function only).
    #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
    method: MethodArg,
    /// Write X to this Matrix Market file instead of printing it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace sylvester`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of A.
    m: usize,
    /// Order of B.
    n: usize,
    /// The route taken, with its evidence (smallest pivot, or sign steps).
    route: MatrixEquationRoute,
    /// `‖AX + XB − C‖_F / (‖A‖_F‖X‖_F + ‖X‖_F‖B‖_F + ‖C‖_F)` from the data as read.
    residual_rel: f64,
    /// X row-major (absent with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    x: Option<Vec<Vec<f64>>>,
    /// Where X was written (with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    x_file: Option<String>,
    /// Milliseconds: reading the files, solving.
    timings_ms: Timings,
}

fn print(out: &mut String, s: &Summary) {
    let route = super::lyapunov::route_text(s.route);
    outln!(
        out,
        "Sylvester equation of orders {} and {} by {route}: relative residual {:.2e}",
        s.m,
        s.n,
        s.residual_rel
    );
    print_matrix(out, "X", &s.x, &s.x_file);
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let a = read_dense_square(&args.a)?;
    let b = read_dense_square(&args.b)?;
    let c = read_dense(&args.c)?;
    let read = ms(t0);
    let t1 = Instant::now();
    let mut opts = SylvesterOptions::with_method(args.method.sylvester());
    opts.threads = crate::input::threads();
    let sol = flexspace::linalg::sylvester_with(a.as_ref(), b.as_ref(), c.as_ref(), &opts)?;
    let solve = ms(t1);
    // X goes to the file (written whole: a failure leaves no partial file) or into the output
    let (x, x_file) = x_or_file(&sol.x, args.out.as_deref())?;
    let s = Summary {
        m: a.nrows(),
        n: b.nrows(),
        route: sol.route,
        residual_rel: sol.relative_residual,
        x,
        x_file,
        timings_ms: Timings { read, solve },
    };
    crate::output::emit(out, args.json, &s, print)
}
