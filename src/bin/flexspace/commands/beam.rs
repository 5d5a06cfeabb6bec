//! `flexspace beam --mode N [--points K] [--unit-tip]`: a free-free beam mode.

use std::process::ExitCode;

use flexspace::beam::{FreeFreeMode, Mode, Normalisation, Symmetry};
use serde::Serialize;

use crate::outln;
use crate::output::{usage, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// Elastic mode number (1, 2, ...).
    #[arg(long)]
    mode: usize,
    /// Number of equally spaced sample points on [0, 1] (at least 2).
    #[arg(long, default_value_t = 11)]
    points: usize,
    /// Normalise to unit deflection at xi = 0 instead of unit modal mass.
    #[arg(long)]
    unit_tip: bool,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace beam`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Elastic mode number (1-based, as the report numbers modes).
    mode: usize,
    /// βL, the root of cos x cosh x = 1.
    beta_l: f64,
    /// Symmetric or antisymmetric about the centre.
    symmetry: Symmetry,
    /// The normalisation.
    normalisation: Normalisation,
    /// φ(0).
    tip_deflection: f64,
    /// `[ξ, φ, φ′, φ″]` at equally spaced points.
    samples: Vec<[f64; 4]>,
}

/// Largest number of sample points `flexspace beam` prints.
const MAX_BEAM_POINTS: usize = 1_000_000;

fn summary(args: &Args) -> Result<Summary, CliError> {
    let points = args.points;
    if !(2..=MAX_BEAM_POINTS).contains(&points) {
        return Err(usage(format!(
            "--points {points}: needs 2 ..= {MAX_BEAM_POINTS} sample points"
        )));
    }
    let norm = if args.unit_tip {
        Normalisation::UnitTipDeflection
    } else {
        Normalisation::UnitModalMass
    };
    let m = FreeFreeMode::new(Mode::Elastic(args.mode), norm)?;
    let mut samples = Vec::with_capacity(points);
    for k in 0..points {
        let xi = (k as f64 / (points - 1) as f64).min(1.0);
        let v = m.shape(xi)?;
        samples.push([xi, v.phi, v.slope, v.curvature]);
    }
    Ok(Summary {
        mode: args.mode,
        beta_l: m.beta_l,
        symmetry: m.symmetry(),
        normalisation: norm,
        tip_deflection: m.tip_deflection(),
        samples,
    })
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let s = summary(&args)?;
    crate::output::emit(out, args.json, &s, print)
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "free-free beam, elastic mode {} (1-based): beta L = {:.15}, {:?}, tip deflection {}",
        s.mode,
        s.beta_l,
        s.symmetry,
        s.tip_deflection
    );
    outln!(
        out,
        "{:>8} {:>22} {:>22} {:>22}",
        "xi",
        "phi",
        "phi'",
        "phi''"
    );
    for p in &s.samples {
        outln!(
            out,
            "{:>8.4} {:>22.15e} {:>22.15e} {:>22.15e}",
            p[0],
            p[1],
            p[2],
            p[3]
        );
    }
}
