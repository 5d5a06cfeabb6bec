//! `flexspace dare --a A --b B [--q Q] [--r R] [--n N] [--radius ρ] [--method sda] [--out X.mtx]`
//! (also `flexspace dlqr`): the stabilizing solution of the discrete algebraic Riccati equation
//! and the discrete LQR gain, or gains with a prescribed stability radius.

use std::path::PathBuf;
use std::process::ExitCode;

use flexspace::control::{DareOptions, NewtonStep};
use serde::Serialize;

use crate::input::RiccatiFiles;
use crate::outln;
use crate::output::{pairs, print_matrix, rows, x_or_file, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    files: RiccatiFiles,
    /// sda (structured doubling + Newton-Hewer refinement).
    #[arg(long, value_enum, default_value_t = MethodArg::Sda)]
    method: MethodArg,
    /// Prescribed stability radius: every closed-loop eigenvalue inside |lambda| < rho (the
    /// regulator of (A/rho, B/rho); 1 is the plain discrete LQR).
    #[arg(long, default_value_t = 1.0, value_name = "RHO")]
    radius: f64,
    /// Write X to this Matrix Market file instead of printing it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The DARE method of `flexspace dare`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Structured doubling + Newton–Hewer refinement.
    Sda,
}

impl MethodArg {
    /// The name printed and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            MethodArg::Sda => "sda",
        }
    }

    /// The library's options for this method.
    pub fn options(self) -> DareOptions {
        match self {
            MethodArg::Sda => DareOptions::default(),
        }
    }
}

/// The output of `flexspace dare`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// `sda`.
    method: &'static str,
    /// The prescribed stability radius ρ (1: plain discrete LQR).
    radius: f64,
    /// Largest closed-loop eigenvalue modulus (< ρ).
    max_abs_eigenvalue: f64,
    /// Doubling steps plus Newton steps.
    iterations: usize,
    /// Doubling steps.
    doubling_iterations: usize,
    /// Newton–Hewer steps (residual and step length of each).
    newton_steps: Vec<NewtonStep>,
    /// The relative residual by the definition.
    residual_rel: f64,
    /// Eigenvalues of A − BK, `[re, im]`.
    closed_loop_eigenvalues: Vec<[f64; 2]>,
    /// X row-major (absent with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    x: Option<Vec<Vec<f64>>>,
    /// Where X was written (with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    x_file: Option<String>,
    /// K = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ), row per input.
    k: Vec<Vec<f64>>,
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "DARE by {}: relative residual {:.2e}, {} iterations ({} doubling, {} Newton)",
        s.method,
        s.residual_rel,
        s.iterations,
        s.doubling_iterations,
        s.newton_steps.len()
    );
    print_matrix(out, "X", &s.x, &s.x_file);
    outln!(
        out,
        "closed-loop eigenvalues (radius {}, largest modulus {:.6e}):",
        s.radius,
        s.max_abs_eigenvalue
    );
    for z in &s.closed_loop_eigenvalues {
        outln!(out, "  {:.10e} {:+.10e}i", z[0], z[1]);
    }
    outln!(out, "K (row per input, 0-based):");
    for row in &s.k {
        let r: Vec<String> = row.iter().map(|v| format!("{v:.10e}")).collect();
        outln!(out, "  {}", r.join(" "));
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let d = args.files.read()?;
    let sol = if args.radius != 1.0 {
        if d.n.is_some() {
            return Err(crate::output::usage(
                "--n (cross term) and --radius together are not supported: give one",
            ));
        }
        flexspace::control::prescribed_stability_discrete(
            d.a.as_ref(),
            d.b.as_ref(),
            d.q.as_ref(),
            d.r.as_ref(),
            args.radius,
            &args.method.options(),
        )?
    } else {
        flexspace::control::dare(
            d.a.as_ref(),
            d.b.as_ref(),
            d.q.as_ref(),
            d.r.as_ref(),
            d.n.as_ref().map(|x| x.as_ref()),
            &args.method.options(),
        )?
    };
    let max_abs_eigenvalue = sol
        .closed_loop_eigenvalues
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    // X goes to the file (written whole: a failure leaves no partial file) or into the output
    let (x, x_file) = x_or_file(&sol.x, args.out.as_deref())?;
    let s = Summary {
        method: args.method.name(),
        radius: args.radius,
        max_abs_eigenvalue,
        iterations: sol.iterations + sol.newton_steps.len(),
        doubling_iterations: sol.iterations,
        newton_steps: sol.newton_steps.clone(),
        residual_rel: sol.relative_residual,
        closed_loop_eigenvalues: pairs(&sol.closed_loop_eigenvalues),
        x,
        x_file,
        k: rows(&sol.k),
    };
    crate::output::emit(out, args.json, &s, print)
}
