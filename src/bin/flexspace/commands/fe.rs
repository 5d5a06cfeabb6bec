//! `flexspace fe MODEL.toml --modes N [--pch OUT.pch]`: the lowest modes of a frame/bar model,
//! optionally written as a NASTRAN punch file (all six dof of every node; fixed and inactive dof
//! zero) for `actuators` and `coupling`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::fe::eigen::{lowest_modes, ModeOptions, ModesOutcome};
use flexspace::model::ModalData;
use serde::Serialize;

use crate::input::read_fe_model;
use crate::outln;
use crate::output::{ms, write_atomic, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// The model: [[node]], [[section]], [[frame]], [[bar]], [[mass_point]], [[support]].
    model: PathBuf,
    /// How many of the lowest modes.
    #[arg(long, default_value_t = 12)]
    modes: usize,
    /// Write the modes as a NASTRAN punch file.
    #[arg(long, value_name = "OUT.pch")]
    pch: Option<PathBuf>,
    /// Log the structure and each mode animated over a period to a rerun recording (needs
    /// the `rerun` feature).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace fe`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Nodes.
    nodes: usize,
    /// Frame and bar elements.
    elements: usize,
    /// Active dof (free, stiffened or loaded with mass).
    active_dof: usize,
    /// Free dof dropped as neither stiffened nor loaded (global numbering 6·node + d, 0-based).
    inactive_dof: Vec<usize>,
    /// Total mass (kg).
    total_mass: f64,
    /// The modes: eigenvalues, frequencies (rad/s), residuals, method, shift, dimension.
    modes: ModesOutcome,
    /// Frequencies in Hz.
    frequencies_hz: Vec<f64>,
    /// Milliseconds: assembly, eigensolution.
    timings_ms: [f64; 2],
    /// The punch file written, if any.
    punch: Option<String>,
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "{} nodes, {} elements, {} active dof ({} inactive), total mass {:.6e} kg; assembly {:.1} ms, {} modes by {} in {:.1} ms (dimension {}, shift {:e})",
        s.nodes,
        s.elements,
        s.active_dof,
        s.inactive_dof.len(),
        s.total_mass,
        s.timings_ms[0],
        s.modes.frequencies.len(),
        s.modes.method,
        s.timings_ms[1],
        s.modes.dimension,
        s.modes.shift
    );
    print_modes(out, &s.modes, &s.frequencies_hz);
    if let Some(p) = &s.punch {
        outln!(out, "wrote {p}");
    }
}

/// Frequencies in Hz from ω in rad/s.
pub fn hertz(omega: &[f64]) -> Vec<f64> {
    omega.iter().map(|w| w / std::f64::consts::TAU).collect()
}

/// The table of modes (0-based): ω, f and the relative residual, one line each.
pub fn print_modes(out: &mut String, modes: &ModesOutcome, hz: &[f64]) {
    outln!(
        out,
        "mode (0-based)   omega (rad/s)      f (Hz)   relative residual"
    );
    for (i, w) in modes.frequencies.iter().enumerate() {
        outln!(
            out,
            "{i:>6} {w:>18.9e} {:>12.6e} {:>10.2e}",
            hz[i],
            modes.residuals[i]
        );
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let m = read_fe_model(&args.model)?;
    let t0 = Instant::now();
    let a = m.assemble()?;
    let ta = ms(t0);
    let t1 = Instant::now();
    let mut o = ModeOptions::default();
    o.threads = crate::input::threads();
    let md = lowest_modes(&a.k, &a.m, args.modes, &o)?;
    let tm = ms(t1);
    let shapes = a.nodal_shapes(&md.shapes, m.nodes.len());
    let punch = if let Some(path) = &args.pch {
        let data = ModalData::new(
            m.ids.clone(),
            shapes.clone(),
            md.frequencies.clone(),
            vec![1.0; args.modes],
        )?;
        let title = format!(
            "FLEXSPACE FE {}",
            args.model
                .file_name()
                .and_then(|s| s.to_str())
                .unwrap_or("MODEL")
        );
        let text =
            flexspace::io::write_punch(&flexspace::io::modal::modal_data_to_punch(&data, &title))?;
        write_atomic(path, &text)?;
        Some(path.display().to_string())
    } else {
        None
    };
    if let Some(path) = &args.rerun {
        log_fe_modes(path, &m, &shapes, &md.frequencies)?;
    }
    let s = Summary {
        nodes: m.nodes.len(),
        elements: m.frames.len() + m.bars.len(),
        active_dof: a.dofs.len(),
        inactive_dof: a.inactive.clone(),
        total_mass: a.total_mass,
        frequencies_hz: hertz(&md.frequencies),
        modes: md,
        timings_ms: [ta, tm],
        punch,
    };
    crate::output::emit(out, args.json, &s, print)
}

/// Logs the structure and its modes to a rerun recording (shared with `flexspace hoop-column`).
#[cfg(feature = "rerun")]
pub fn log_fe_modes(
    path: &std::path::Path,
    model: &flexspace::fe::FeModel,
    shapes: &faer::Mat<f64>,
    frequencies: &[f64],
) -> Result<(), CliError> {
    crate::viz::log_fe_modes(path, model, shapes, frequencies)
}

/// Without the `rerun` feature: the error saying how to build with it.
#[cfg(not(feature = "rerun"))]
pub fn log_fe_modes(
    _path: &std::path::Path,
    _model: &flexspace::fe::FeModel,
    _shapes: &faer::Mat<f64>,
    _frequencies: &[f64],
) -> Result<(), CliError> {
    Err(crate::output::no_rerun("fe MODEL.toml --rerun OUT.rrd"))
}
