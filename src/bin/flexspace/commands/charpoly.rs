//! `flexspace charpoly A.mtx [--method …] [--repeat N]`: det(λI − A), monic, highest degree first.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::linalg::CharpolyMethod;
use serde::Serialize;

use crate::input::read_dense_square;
use crate::outln;
use crate::output::{json, ms, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// The matrix (Matrix Market).
    a: PathBuf,
    /// leverrier (O(n^4), exact on small integer matrices), hessenberg (O(n^3), stable), eig.
    #[arg(long, value_enum, default_value_t = MethodArg::Hessenberg)]
    method: MethodArg,
    /// Run the kernel this many times and report the fastest (warm timing, for benchmarks).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=10000))]
    repeat: u32,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum MethodArg {
    Leverrier,
    Hessenberg,
    Eig,
}

impl From<MethodArg> for CharpolyMethod {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Leverrier => Self::Leverrier,
            MethodArg::Hessenberg => Self::Hessenberg,
            MethodArg::Eig => Self::Eig,
        }
    }
}

/// The output of `flexspace charpoly`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of the matrix.
    n: usize,
    /// The method used.
    method: CharpolyMethod,
    /// Monic coefficients, highest degree first.
    coefficients: Vec<f64>,
    /// Milliseconds of the kernel alone (file reading excluded; the fastest of `--repeat` runs).
    kernel_ms: f64,
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let a = read_dense_square(&args.a)?;
    let method: CharpolyMethod = args.method.into();
    let opts = flexspace::linalg::CharpolyOptions::from(method);
    let mut kernel_ms = f64::INFINITY;
    let mut coefficients = Vec::new();
    for _ in 0..args.repeat {
        let t = Instant::now();
        coefficients = flexspace::linalg::charpoly(a.as_ref(), &opts)?.coefficients;
        kernel_ms = kernel_ms.min(ms(t));
    }
    let s = Summary {
        n: a.nrows(),
        method,
        coefficients,
        kernel_ms,
    };
    if args.json {
        outln!(out, "{}", json(&s)?);
    } else {
        outln!(
            out,
            "det(lambda I - A), n = {}, method {:?}, coefficients highest degree first:",
            s.n,
            s.method
        );
        for (k, c) in s.coefficients.iter().enumerate() {
            outln!(out, "  lambda^{:<4} {c:+.16e}", s.n - k);
        }
    }
    Ok(ExitCode::SUCCESS)
}
