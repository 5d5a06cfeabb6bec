//! `flexspace care --a A --b B [--q Q] [--r R] [--n N] [--method sign|newton|schur] [--out X.mtx]`:
//! the stabilizing solution of the continuous algebraic Riccati equation.

use std::path::PathBuf;
use std::process::ExitCode;

use flexspace::control::{
    CareErrorEstimate, CareMethod, CareOptions, CareOutcome, NewtonStep, ResidualPrecision,
};
use serde::Serialize;

use crate::input::RiccatiFiles;
use crate::outln;
use crate::output::{pairs, print_matrix, rows, x_or_file, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    files: RiccatiFiles,
    /// sign (matrix sign function + Newton refinement), newton (Newton-Kleinman) or schur
    /// (Laub's ordered Schur form + Newton refinement).
    #[arg(long, value_enum, default_value_t = MethodArg::Sign)]
    method: MethodArg,
    /// The residual of the final Newton steps: auto (double-double up to order 32), working
    /// (double only) or double-double (any order; O(n^3) at about 20x a double product).
    #[arg(long, value_enum, default_value_t = ResidualArg::Auto)]
    residual: ResidualArg,
    /// Also estimate the forward error, 1/sep and the condition (1 + 2x3 Lyapunov solves in
    /// the closed loop).
    #[arg(long)]
    error_estimate: bool,
    /// Write X to this Matrix Market file instead of printing it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The residual precision of `flexspace care`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ResidualArg {
    /// Double-double up to order 32, else double.
    Auto,
    /// Double only.
    Working,
    /// Double-double at any order.
    DoubleDouble,
}

impl ResidualArg {
    fn library(self) -> ResidualPrecision {
        match self {
            ResidualArg::Auto => ResidualPrecision::Auto,
            ResidualArg::Working => ResidualPrecision::Working,
            ResidualArg::DoubleDouble => ResidualPrecision::DoubleDouble,
        }
    }
}

/// The CARE method of `flexspace care` (and `lqr`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Matrix sign function + Newton refinement.
    Sign,
    /// Newton–Kleinman with exact line search.
    Newton,
    /// Laub's ordered Schur form + Newton refinement.
    Schur,
}

impl MethodArg {
    /// The name printed and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            MethodArg::Sign => "sign",
            MethodArg::Newton => "newton",
            MethodArg::Schur => "schur",
        }
    }

    /// The library's options for this method.
    pub fn options(self) -> CareOptions {
        let mut o = match self {
            MethodArg::Newton => CareOptions::newton_kleinman(None),
            MethodArg::Sign => CareOptions::default(),
            MethodArg::Schur => {
                let mut o = CareOptions::default();
                o.method = CareMethod::Schur;
                o
            }
        };
        o.threads = crate::input::threads();
        o
    }
}

/// X, K, closed-loop eigenvalues, iterations, residual: a CARE solution in JSON.
#[derive(Clone, Debug, Serialize)]
pub struct SolutionJson {
    /// X, row-major.
    pub x: Vec<Vec<f64>>,
    /// K, row-major.
    pub k: Vec<Vec<f64>>,
    /// `[re, im]` pairs.
    pub closed_loop_eigenvalues: Vec<[f64; 2]>,
    /// Sign iterations.
    pub sign_iterations: usize,
    /// Newton steps.
    pub newton_steps: Vec<NewtonStep>,
    /// Relative residual.
    pub relative_residual: f64,
    /// Newton steps on the double-double residual.
    pub extended_steps: usize,
}

impl From<&CareOutcome> for SolutionJson {
    fn from(s: &CareOutcome) -> Self {
        SolutionJson {
            x: rows(&s.x),
            k: rows(&s.k),
            closed_loop_eigenvalues: pairs(&s.closed_loop_eigenvalues),
            sign_iterations: s.sign_iterations,
            newton_steps: s.newton_steps.clone(),
            relative_residual: s.relative_residual,
            extended_steps: s.extended_steps,
        }
    }
}

/// The output of `flexspace care`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// `sign`, `newton` or `schur`.
    method: &'static str,
    /// Sign iterations plus Newton steps (both kinds).
    iterations: usize,
    /// Sign-function iterations.
    sign_iterations: usize,
    /// Newton steps (residual and step length of each).
    newton_steps: Vec<NewtonStep>,
    /// Newton steps on the double-double residual.
    extended_steps: usize,
    /// The relative residual by the definition.
    residual_rel: f64,
    /// With `--error-estimate`: forward error, ‖Ω⁻¹‖ and condition estimates.
    #[serde(skip_serializing_if = "Option::is_none")]
    error_estimate: Option<CareErrorEstimate>,
    /// Eigenvalues of A − BK, `[re, im]`.
    closed_loop_eigenvalues: Vec<[f64; 2]>,
    /// X row-major (absent with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    x: Option<Vec<Vec<f64>>>,
    /// Where X was written (with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    x_file: Option<String>,
    /// K = R⁻¹(BᵀX + Nᵀ), row per input.
    k: Vec<Vec<f64>>,
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "CARE by {}: relative residual {:.2e}, {} iterations ({} sign, {} Newton, {} on the double-double residual)",
        s.method,
        s.residual_rel,
        s.iterations,
        s.sign_iterations,
        s.newton_steps.len(),
        s.extended_steps
    );
    if let Some(e) = &s.error_estimate {
        outln!(
            out,
            "estimates: forward error {:.1e}, 1/sep {:.2e}, condition {:.2e}",
            e.forward_error,
            e.sep_inverse,
            e.condition
        );
    }
    print_matrix(out, "X", &s.x, &s.x_file);
    outln!(out, "closed-loop eigenvalues:");
    for z in &s.closed_loop_eigenvalues {
        outln!(out, "  {:.10e} {:+.10e}i", z[0], z[1]);
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let d = args.files.read()?;
    let sol = flexspace::control::care(
        d.a.as_ref(),
        d.b.as_ref(),
        d.q.as_ref(),
        d.r.as_ref(),
        d.n.as_ref().map(|x| x.as_ref()),
        &{
            let mut o = args.method.options();
            o.residual = args.residual.library();
            o.error_estimate = args.error_estimate;
            o
        },
    )?;
    // X goes to the file (written whole: a failure leaves no partial file) or into the output
    let (x, x_file) = x_or_file(&sol.x, args.out.as_deref())?;
    let s = Summary {
        method: args.method.name(),
        iterations: sol.sign_iterations + sol.newton_steps.len() + sol.extended_steps,
        sign_iterations: sol.sign_iterations,
        newton_steps: sol.newton_steps.clone(),
        extended_steps: sol.extended_steps,
        residual_rel: sol.relative_residual,
        error_estimate: sol.error_estimate.clone(),
        closed_loop_eigenvalues: pairs(&sol.closed_loop_eigenvalues),
        x,
        x_file,
        k: rows(&sol.k),
    };
    crate::output::emit(out, args.json, &s, print)
}
