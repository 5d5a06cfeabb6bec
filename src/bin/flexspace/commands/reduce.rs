//! `flexspace reduce --a A --b B --c C [--d D] [--order R | --tol T] [--method truncation|spa]
//! [--discrete]`:
//! the Hankel singular values of a stable model and a reduced model by balanced truncation or
//! singular perturbation, with the error bound `‖G − G_r‖_∞ ≤ 2 Σ_{i>r} σᵢ`.

use std::process::ExitCode;
use std::time::Instant;

use flexspace::control::{ReductionMethod, ReductionOptions};
use serde::Serialize;

use super::lqr::Timings;
use crate::input::ModelFiles;
use crate::outln;
use crate::output::{ms, rows, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelFiles,
    /// The reduced order (default: the smallest whose error bound is within --tol).
    #[arg(long)]
    order: Option<usize>,
    /// The error bound 2 sum_{i>r} sigma_i relative to sigma_1 that chooses the order.
    #[arg(long, default_value_t = 1e-6, conflicts_with = "order")]
    tol: f64,
    /// truncation (exact at high frequency) or spa, singular perturbation (exact at zero
    /// frequency).
    #[arg(long, value_enum, default_value_t = MethodArg::Truncation)]
    method: MethodArg,
    /// The model is discrete time (x_{k+1} = A x_k + B u_k, A Schur stable): Gramians from
    /// Stein equations, the error bound on the unit circle.
    #[arg(long)]
    discrete: bool,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum MethodArg {
    /// Balanced truncation.
    Truncation,
    /// Singular perturbation approximation.
    Spa,
}

/// The output of `flexspace reduce`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of the model.
    n: usize,
    /// The reduced order.
    order: usize,
    /// `"balanced truncation"` or `"singular perturbation"`.
    method: &'static str,
    /// The Hankel singular values, non-increasing.
    hankel_singular_values: Vec<f64>,
    /// `2 Σ_{i>r} σᵢ`.
    error_bound: f64,
    /// The σ above √(nε) σ₁.
    numerical_order: usize,
    /// How balanced the kept states are (relative to σ₁).
    balance_error: f64,
    /// The relative residuals of the two Gramians' Lyapunov solves.
    gramian_residuals: [f64; 2],
    /// The reduced A, B, C, D, row-major.
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    d: Vec<Vec<f64>>,
    /// Milliseconds: reading the files, reducing.
    timings_ms: Timings,
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "{} of a model of order {} to order {} (numerically minimal order {}): ||G - G_r||_inf <= {:.3e}",
        s.method,
        s.n,
        s.order,
        s.numerical_order,
        s.error_bound
    );
    outln!(
        out,
        "Gramian residuals {:.2e} / {:.2e}, balance error {:.2e}",
        s.gramian_residuals[0],
        s.gramian_residuals[1],
        s.balance_error
    );
    outln!(out, "Hankel singular values:");
    for (i, v) in s.hankel_singular_values.iter().enumerate() {
        let kept = if i < s.order { "kept" } else { "" };
        outln!(out, "  {i:>4}  {v:.6e}  {kept}");
    }
    for (name, m) in [("A_r", &s.a), ("B_r", &s.b), ("C_r", &s.c), ("D_r", &s.d)] {
        crate::output::print_matrix(out, name, &Some(m.clone()), &None);
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let [a, b, c, d] = args.model.read()?;
    let read = ms(t0);
    let t1 = Instant::now();
    let mut opts = ReductionOptions::default();
    opts.order = args.order;
    opts.tol = args.tol;
    if args.discrete {
        opts.time = flexspace::control::TimeDomain::Discrete;
    }
    opts.method = match args.method {
        MethodArg::Truncation => ReductionMethod::Truncation,
        MethodArg::Spa => ReductionMethod::SingularPerturbation,
    };
    let red = flexspace::control::balanced_reduction(
        a.as_ref(),
        b.as_ref(),
        c.as_ref(),
        d.as_ref(),
        &opts,
    )?;
    let solve = ms(t1);
    let s = Summary {
        n: a.nrows(),
        order: red.order,
        method: match red.method {
            ReductionMethod::Truncation => "balanced truncation",
            ReductionMethod::SingularPerturbation => "singular perturbation",
        },
        hankel_singular_values: red.hankel_singular_values,
        error_bound: red.error_bound,
        numerical_order: red.numerical_order,
        balance_error: red.balance_error,
        gramian_residuals: red.gramian_residuals,
        a: rows(&red.a),
        b: rows(&red.b),
        c: rows(&red.c),
        d: rows(&red.d),
        timings_ms: Timings { read, solve },
    };
    crate::output::emit(out, args.json, &s, print)
}
