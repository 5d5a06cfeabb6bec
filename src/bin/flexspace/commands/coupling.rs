//! `flexspace coupling MODES --masses POINTS.csv`: the rigid/flexible coupling coefficients H and
//! L (eqs 6.12–6.13) of a lumped-mass modal model.

use std::path::PathBuf;
use std::process::ExitCode;

use flexspace::coupling::{coefficients, CouplingOutcome};
use flexspace::io::modal::ModalReadOptions;
use serde::Serialize;

use crate::input::coupling_inputs;
use crate::outln;
use crate::output::{usage, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// Mode shapes: NASTRAN punch (.pch), modal CSV (grid,dof,<modes>) or Matrix Market
    /// (.mtx: 6 rows per grid, ids on '% grids:' lines; without ids, 3 or 6 rows per point
    /// in the order of the masses file).
    modes: PathBuf,
    /// Points and masses: CSV with the columns grid, mass and x,y,z or r,theta,z
    /// (cylindrical, theta in degrees). Required: H and L are sums over the lumped masses
    /// at their coordinates, which no mode-shape file carries.
    #[arg(long)]
    masses: Option<PathBuf>,
    /// Punch files: read only this subcase.
    #[arg(long)]
    subcase: Option<u32>,
    /// Log the grid points (coloured by mass) and each mode shape to a rerun recording
    /// (needs the `rerun` feature).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace coupling` (and the `coupling` part of `flexspace hoop-column`).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// How the mode rows were matched to the mass points: `"grid id"` or `"order"`.
    pub matched_by: &'static str,
    /// Grid points of the modal model.
    pub model_grids: usize,
    /// Grid points of the model without a lumped mass (left out of H and L).
    pub massless_grids: usize,
    /// Points, modes, mass properties, H, trace L and the strongest couplings.
    #[serde(flatten)]
    pub outcome: CouplingOutcome,
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let masses = args.masses.as_ref().ok_or_else(|| {
        usage(format!(
            "coupling {}: give --masses POINTS.csv (columns grid, mass and x,y,z or r,theta,z): H and L sum over the lumped masses at their coordinates, and neither a punch, CSV nor Matrix Market mode file carries them",
            args.modes.display()
        ))
    })?;
    let mut opts = ModalReadOptions::default();
    opts.subcase = args.subcase;
    let c = coupling_inputs(&args.modes, masses, &opts)?;
    let k = c.masses.points.coords.len();
    let s = Summary {
        matched_by: c.matched_by,
        model_grids: c.model_grids,
        massless_grids: c.model_grids - k,
        outcome: coefficients(&c.masses.points, &c.shapes)?,
    };
    if let Some(path) = &args.rerun {
        log_modal_model(path, &c)?;
    }
    crate::output::emit(out, args.json, &s, print)
}

fn print(out: &mut String, s: &Summary) {
    let o = &s.outcome;
    outln!(
        out,
        "{} mass points matched by {} ({} grids in the model, {} without mass), {} modes, total mass {}, centre of mass [{:.6e}, {:.6e}, {:.6e}]",
        o.points,
        s.matched_by,
        s.model_grids,
        s.massless_grids,
        o.modes,
        o.total_mass,
        o.center[0],
        o.center[1],
        o.center[2]
    );
    for (n, h) in o.h.iter().enumerate() {
        outln!(out, "H for mode {n} (0-based), rows x y z:");
        for row in h {
            outln!(out, "  {:.6e} {:.6e} {:.6e}", row[0], row[1], row[2]);
        }
    }
    outln!(
        out,
        "largest intermodal L_ab(m n) (0-based; a, b: 0 = x, 1 = y, 2 = z):"
    );
    for e in &o.largest_intermodal {
        outln!(
            out,
            "  m {} n {} a {} b {}: {:.6e}",
            e.m,
            e.n,
            e.alpha,
            e.beta,
            e.value
        );
    }
}

#[cfg(feature = "rerun")]
fn log_modal_model(
    path: &std::path::Path,
    c: &crate::input::CouplingInputs,
) -> Result<(), CliError> {
    crate::viz::log_modal_points(path, &c.masses.grids, &c.masses.points, &c.shapes)
}

#[cfg(not(feature = "rerun"))]
fn log_modal_model(
    _path: &std::path::Path,
    _c: &crate::input::CouplingInputs,
) -> Result<(), CliError> {
    Err(crate::output::no_rerun(
        "coupling MODES --masses POINTS.csv --rerun OUT.rrd",
    ))
}
