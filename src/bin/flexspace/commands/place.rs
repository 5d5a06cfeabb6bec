//! `flexspace place --a A --b B --poles FILE [--method knv|ackermann]`: state feedback placing
//! the eigenvalues of A − BK.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::control::{PlaceMethod, PlaceOptions, PlaceOutcome};
use serde::Serialize;

use super::lqr::Timings;
use crate::input::{read_poles, PairFiles};
use crate::outln;
use crate::output::{ms, pairs, rows, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pair: PairFiles,
    /// The poles: one `re im` pair a line (`re` alone for a real pole; `#` comments).
    #[arg(long)]
    poles: PathBuf,
    /// knv (robust, any number of inputs) or ackermann (one input, small problems).
    #[arg(long, value_enum, default_value_t = MethodArg::Knv)]
    method: MethodArg,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
enum MethodArg {
    Knv,
    Ackermann,
}

/// A placement in JSON.
#[derive(Clone, Debug, Serialize)]
struct PlacementJson {
    /// Method.
    method: &'static str,
    /// K, row-major.
    k: Vec<Vec<f64>>,
    /// `[re, im]`.
    requested: Vec<[f64; 2]>,
    /// `[re, im]`, matched.
    achieved: Vec<[f64; 2]>,
    /// Distances.
    errors: Vec<f64>,
    /// Eigenvalue condition numbers.
    sensitivities: Vec<f64>,
    /// cond₂ of the unit-column eigenvector matrix.
    eigenvector_condition: f64,
    /// KNV sweeps.
    sweeps: usize,
    /// Acceptance bound.
    tolerance: f64,
}

impl From<&PlaceOutcome> for PlacementJson {
    fn from(p: &PlaceOutcome) -> Self {
        PlacementJson {
            method: p.method,
            k: rows(&p.k),
            requested: pairs(&p.requested),
            achieved: pairs(&p.achieved),
            errors: p.errors.clone(),
            sensitivities: p.sensitivities.clone(),
            eigenvector_condition: p.eigenvector_condition,
            sweeps: p.sweeps,
            tolerance: p.tolerance,
        }
    }
}

/// The output of `flexspace place`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// States.
    n: usize,
    /// Inputs.
    m: usize,
    /// Gain, poles and evidence.
    #[serde(flatten)]
    placement: PlacementJson,
    /// Largest pole error.
    max_error: f64,
    /// Milliseconds: reading the files, placing.
    timings_ms: Timings,
}

fn print(out: &mut String, s: &Summary) {
    let p = &s.placement;
    outln!(
        out,
        "n = {}, m = {}, method {}: {} sweeps, eigenvector condition {:.3e}, max pole error {:.2e} (tolerance {:.2e})",
        s.n, s.m, p.method, p.sweeps, p.eigenvector_condition, s.max_error, p.tolerance
    );
    outln!(out, "requested -> achieved (sensitivity), 0-based:");
    for (i, (r, q)) in p.requested.iter().zip(&p.achieved).enumerate() {
        outln!(
            out,
            "  {i:>3}: {:.10e} {:+.10e}i -> {:.10e} {:+.10e}i ({:.2e})",
            r[0],
            r[1],
            q[0],
            q[1],
            p.sensitivities[i]
        );
    }
    outln!(out, "K (row per input, 0-based):");
    for row in &p.k {
        let r: Vec<String> = row.iter().map(|v| format!("{v:.10e}")).collect();
        outln!(out, "  {}", r.join(" "));
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let (a, b) = args.pair.read()?;
    let poles = read_poles(&args.poles)?;
    let read = ms(t0);
    let t1 = Instant::now();
    let method = match args.method {
        MethodArg::Knv => PlaceMethod::Knv,
        MethodArg::Ackermann => PlaceMethod::Ackermann,
    };
    let opts = PlaceOptions::default().with_method(method);
    let pl = flexspace::control::place(a.as_ref(), b.as_ref(), &poles, &opts)?;
    let solve = ms(t1);
    let s = Summary {
        n: a.nrows(),
        m: b.ncols(),
        max_error: pl.errors.iter().cloned().fold(0.0, f64::max),
        placement: PlacementJson::from(&pl),
        timings_ms: Timings { read, solve },
    };
    crate::output::emit(out, args.json, &s, print)
}
