//! `flexspace lqr --a A --b B [--q Q] [--r R] [--n N] [--alpha α] [--newton]`: the LQR gain, or
//! gains with a prescribed degree of stability.

use std::process::ExitCode;
use std::time::Instant;

use serde::Serialize;

use super::care::{MethodArg, SolutionJson};
use crate::input::RiccatiFiles;
use crate::outln;
use crate::output::{ms, usage, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    files: RiccatiFiles,
    /// Prescribed degree of stability: every closed-loop eigenvalue left of -alpha.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    alpha: f64,
    /// Newton-Kleinman with line search (ORACLS's method) instead of the sign function.
    #[arg(long)]
    newton: bool,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// Milliseconds of `flexspace lqr`, `care` and `place`.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Timings {
    /// Reading and validating the files.
    pub read: f64,
    /// The solve (and eigenvalues of the closed loop).
    pub solve: f64,
}

/// The output of `flexspace lqr`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// States.
    n: usize,
    /// Inputs.
    m: usize,
    /// The prescribed degree of stability α (0: plain LQR).
    alpha: f64,
    /// `sign` or `newton`.
    method: &'static str,
    /// X, K, closed-loop eigenvalues, iterations, residual.
    #[serde(flatten)]
    solution: SolutionJson,
    /// Largest closed-loop real part (< −α).
    max_real_part: f64,
    /// Milliseconds: reading the files, solving.
    timings_ms: Timings,
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let method = if args.newton {
        MethodArg::Newton
    } else {
        MethodArg::Sign
    };
    let t0 = Instant::now();
    let d = args.files.read()?;
    let read = ms(t0);
    let opts = method.options();
    let alpha = args.alpha;
    let t1 = Instant::now();
    let sol = if alpha != 0.0 || !alpha.is_finite() {
        if d.n.is_some() {
            return Err(usage(
                "--n (cross term) and --alpha together are not supported: give one",
            ));
        }
        flexspace::control::prescribed_stability(
            d.a.as_ref(),
            d.b.as_ref(),
            d.q.as_ref(),
            d.r.as_ref(),
            alpha,
            &opts,
        )?
    } else {
        flexspace::control::care(
            d.a.as_ref(),
            d.b.as_ref(),
            d.q.as_ref(),
            d.r.as_ref(),
            d.n.as_ref().map(|x| x.as_ref()),
            &opts,
        )?
    };
    let solve = ms(t1);
    let max_real_part = sol
        .closed_loop_eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let s = Summary {
        n: d.a.nrows(),
        m: d.b.ncols(),
        alpha,
        method: method.name(),
        solution: SolutionJson::from(&sol),
        max_real_part,
        timings_ms: Timings { read, solve },
    };
    crate::output::emit(out, args.json, &s, print)
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "n = {}, m = {}, method {}, alpha = {}: relative residual {:.2e}, {} sign iterations, {} Newton steps",
        s.n, s.m, s.method, s.alpha, s.solution.relative_residual, s.solution.sign_iterations, s.solution.newton_steps.len()
    );
    outln!(
        out,
        "closed-loop eigenvalues (max real part {:.6e}):",
        s.max_real_part
    );
    for z in &s.solution.closed_loop_eigenvalues {
        outln!(out, "  {:.10e} {:+.10e}i", z[0], z[1]);
    }
    outln!(out, "K (row per input, 0-based):");
    for row in &s.solution.k {
        let r: Vec<String> = row.iter().map(|v| format!("{v:.10e}")).collect();
        outln!(out, "  {}", r.join(" "));
    }
}
