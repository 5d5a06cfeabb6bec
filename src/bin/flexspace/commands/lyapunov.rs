//! `flexspace lyapunov --a A --q Q [--method auto|schur|sign] [--out X.mtx]`: the solution of
//! the continuous Lyapunov equation `AᵀX + XA + Q = 0`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::linalg::{LyapunovMethod, LyapunovOptions, MatrixEquationRoute, SylvesterMethod};
use serde::Serialize;

use super::lqr::Timings;
use crate::input::{read_dense, read_dense_square};
use crate::outln;
use crate::output::{ms, print_matrix, x_or_file, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// The state matrix A (Matrix Market, n x n).
    #[arg(long)]
    a: PathBuf,
    /// The symmetric Q (Matrix Market, n x n).
    #[arg(long)]
    q: PathBuf,
    /// auto (sign function for a stable A, checked, else Bartels-Stewart), schur
    /// (Bartels-Stewart only) or sign (sign function only).
    #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
    method: MethodArg,
    /// Write X to this Matrix Market file instead of printing it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The route of `flexspace lyapunov` and `flexspace sylvester`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Sign function when it applies and passes its check, else a Schur route.
    Auto,
    /// The Schur routes: Bartels–Stewart (Lyapunov; Sylvester above order 300), Hessenberg–Schur
    /// (Sylvester up to order 300).
    Schur,
    /// The sign function only (fails on a spectrum it does not apply to).
    Sign,
}

impl MethodArg {
    fn library(self) -> LyapunovMethod {
        match self {
            MethodArg::Auto => LyapunovMethod::Auto,
            MethodArg::Schur => LyapunovMethod::BartelsStewart,
            MethodArg::Sign => LyapunovMethod::Sign,
        }
    }

    /// The same route for the Sylvester solver.
    pub(crate) fn sylvester(self) -> SylvesterMethod {
        match self {
            MethodArg::Auto => SylvesterMethod::Auto,
            MethodArg::Schur => SylvesterMethod::BartelsStewart,
            MethodArg::Sign => SylvesterMethod::Sign,
        }
    }
}

/// The output of `flexspace lyapunov`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of A.
    n: usize,
    /// The route taken, with its evidence (smallest pivot, or sign steps).
    route: MatrixEquationRoute,
    /// `‖AᵀX + XA + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)` from the data as read.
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

/// The route of a matrix-equation solve with its evidence, for the text output.
pub(crate) fn route_text(route: MatrixEquationRoute) -> String {
    match route {
        MatrixEquationRoute::BartelsStewart { min_pivot } => {
            format!("Bartels-Stewart (smallest relative pivot {min_pivot:.2e})")
        }
        MatrixEquationRoute::HessenbergSchur { min_pivot } => {
            format!("Hessenberg-Schur (smallest relative pivot {min_pivot:.2e})")
        }
        MatrixEquationRoute::Sign { iterations } => format!("sign function ({iterations} steps)"),
    }
}

fn print(out: &mut String, s: &Summary) {
    let route = route_text(s.route);
    outln!(
        out,
        "Lyapunov equation of order {} by {route}: relative residual {:.2e}",
        s.n,
        s.residual_rel
    );
    print_matrix(out, "X", &s.x, &s.x_file);
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let a = read_dense_square(&args.a)?;
    let q = read_dense(&args.q)?;
    let read = ms(t0);
    let t1 = Instant::now();
    let mut opts = LyapunovOptions::with_method(args.method.library());
    opts.threads = crate::input::threads();
    let sol = flexspace::linalg::lyapunov_with(a.as_ref(), q.as_ref(), &opts)?;
    let solve = ms(t1);
    // X goes to the file (written whole: a failure leaves no partial file) or into the output
    let (x, x_file) = x_or_file(&sol.x, args.out.as_deref())?;
    let s = Summary {
        n: a.nrows(),
        route: sol.route,
        residual_rel: sol.relative_residual,
        x,
        x_file,
        timings_ms: Timings { read, solve },
    };
    crate::output::emit(out, args.json, &s, print)
}
