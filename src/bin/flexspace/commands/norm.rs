//! `flexspace norm --a A --b B --c C [--d D] [--tol T]`: the H∞ norm of a stable model with its
//! peak frequency and bounds, and its H2 norm (infinite when D ≠ 0).

use std::process::ExitCode;
use std::time::Instant;

use flexspace::control::HinfOptions;
use serde::Serialize;

use crate::input::ModelFiles;
use crate::outln;
use crate::output::{ms, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelFiles,
    /// The relative gap between the H-infinity bounds at which the level iteration stops.
    #[arg(long, default_value_t = 1e-10)]
    tol: f64,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace norm`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of the model.
    n: usize,
    /// `‖G‖_∞`, a value of `σ_max(G(jω))` at `peak_frequency`.
    hinf: f64,
    /// The peak's frequency (rad per unit time); `null` when the peak is `σ_max(D)` at
    /// infinite frequency.
    peak_frequency: Option<f64>,
    /// A level shown above the norm (no imaginary Hamiltonian eigenvalue), or `null`.
    hinf_upper_bound: Option<f64>,
    /// Level tests taken.
    iterations: usize,
    /// `‖G‖₂`; `null` when D ≠ 0 (the norm is infinite).
    h2: Option<f64>,
    /// The H2 Gramian's relative Lyapunov residual (`null` with the H2 norm).
    h2_gramian_residual: Option<f64>,
    /// The largest real part of A's eigenvalues (negative).
    max_real_part: Option<f64>,
    /// Milliseconds.
    timings_ms: NormTimings,
}

/// Milliseconds of `flexspace norm`.
#[derive(Clone, Debug, Serialize)]
struct NormTimings {
    /// Reading and validating the files.
    read: f64,
    /// The H∞ norm.
    hinf: f64,
    /// The H2 norm (0 when not computed).
    h2: f64,
}

fn print(out: &mut String, s: &Summary) {
    let peak = match s.peak_frequency {
        Some(w) => format!("at omega = {w:.6e} rad/s"),
        None => "at infinite frequency (sigma_max(D))".into(),
    };
    outln!(out, "||G||_inf = {:.12e} {peak}", s.hinf);
    match s.hinf_upper_bound {
        Some(u) => outln!(out, "  shown below {u:.12e} ({} level tests)", s.iterations),
        None => outln!(
            out,
            "  last level inconclusive (near-imaginary eigenvalues raised nothing; {} level tests)",
            s.iterations
        ),
    }
    match s.h2 {
        Some(h) => outln!(out, "||G||_2   = {h:.12e}"),
        None => outln!(out, "||G||_2   = inf (D is not zero)"),
    }
    if let Some(re) = s.max_real_part {
        outln!(out, "largest real part of A's eigenvalues {re:.3e}");
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let [a, b, c, d] = args.model.read()?;
    let read = ms(t0);
    let t1 = Instant::now();
    let mut opts = HinfOptions::default();
    opts.tol = args.tol;
    let h = flexspace::control::hinf_norm(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &opts)?;
    let hinf_ms = ms(t1);
    let t2 = Instant::now();
    let h2 = if d.norm_max() == 0.0 {
        Some(flexspace::control::h2_norm(
            a.as_ref(),
            b.as_ref(),
            c.as_ref(),
        )?)
    } else {
        None
    };
    let h2_ms = ms(t2);
    let max_real_part = match h.stability {
        flexspace::control::StabilityEvidence::Spectrum { max_real_part } => Some(max_real_part),
        _ => None,
    };
    let s = Summary {
        n: a.nrows(),
        hinf: h.norm,
        peak_frequency: h.peak_frequency.is_finite().then_some(h.peak_frequency),
        hinf_upper_bound: h.upper_bound,
        iterations: h.iterations,
        h2: h2.as_ref().map(|x| x.norm),
        h2_gramian_residual: h2.as_ref().map(|x| x.gramian_residual),
        max_real_part,
        timings_ms: NormTimings {
            read,
            hinf: hinf_ms,
            h2: h2_ms,
        },
    };
    crate::output::emit(out, args.json, &s, print)
}
