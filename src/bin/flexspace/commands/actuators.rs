//! `flexspace actuators MODES --actuator G:D …`: φᵀB_c for unit actuators at (grid, dof) (Table
//! 5.1's form), the structural verdict of the eq 5.4 pattern (§V.3) and the numerical verdict
//! with its margin (frequency clusters, checked by the staircase).

use std::path::PathBuf;
use std::process::ExitCode;

use flexspace::control::{
    modal_actuators, ActuatorsNumerical, ActuatorsStructural, ModalActuatorsOptions,
    ModalActuatorsOutcome,
};
use flexspace::io::modal::{read_modal_data, ModalFormat, ModalReadOptions};
use flexspace::model::{GridDof, ModalData};
use serde::Serialize;

use crate::outln;
use crate::output::{rows, usage, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// Modal data: NASTRAN punch (.pch), modal CSV with an 'omega' row, or Matrix Market
    /// with '% grids:' and '% omega:' lines.
    modes: PathBuf,
    /// An actuator GRID:DOF (DOF 1-6 or T1..R3), e.g. --actuator 128:2; repeat for more.
    #[arg(long = "actuator", value_name = "GRID:DOF", required = true)]
    actuators: Vec<String>,
    /// Entries of phi^T B_c with |value| <= T count as zero in the structural test (the
    /// report's threshold, section V.3).
    #[arg(
        long,
        default_value_t = 1e-5,
        value_name = "T",
        allow_hyphen_values = true
    )]
    zero_tol: f64,
    /// Punch files: read only this subcase.
    #[arg(long)]
    subcase: Option<u32>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace actuators` (and the `actuators` part of `flexspace hoop-column`).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// The modal data's format (null for a model computed in memory).
    pub format: Option<ModalFormat>,
    /// Grid points of the model.
    pub grids: usize,
    /// Modes.
    pub modes: usize,
    /// The actuators as given, `"grid:dof"`.
    pub actuators: Vec<String>,
    /// Frequencies (rad/s).
    pub frequencies: Vec<f64>,
    /// Whether the modal masses came from the file or the options (else 1: NASTRAN's
    /// mass-normalised shapes).
    pub modal_masses_given: bool,
    /// Modes whose small negative eigenvalue was read as a rigid-body mode, with the eigenvalue.
    pub rigid_clamped: Vec<(usize, f64)>,
    /// φᵀB_c, modes × actuators (row-major).
    pub phi_t_bc: Vec<Vec<f64>>,
    /// The structural verdict.
    pub structural: ActuatorsStructural,
    /// The numerical verdict.
    pub numerical: ActuatorsNumerical,
    /// What the reader skipped.
    pub notes: Vec<String>,
}

impl Summary {
    /// The summary of an outcome on `data` (no file: no format, nothing clamped or skipped).
    pub fn in_memory(data: &ModalData, actuators: &[GridDof], o: &ModalActuatorsOutcome) -> Self {
        Summary {
            format: None,
            grids: data.grids().len(),
            modes: data.modes(),
            actuators: actuators.iter().map(ToString::to_string).collect(),
            frequencies: data.frequencies.clone(),
            modal_masses_given: true,
            rigid_clamped: Vec::new(),
            phi_t_bc: rows(&o.phi_t_bc),
            structural: o.structural.clone(),
            numerical: o.numerical.clone(),
            notes: Vec::new(),
        }
    }
}

/// Prints a summary (shared with `flexspace hoop-column`).
pub fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "{} grids, {} modes, {} actuators ({}); modal masses {}",
        s.grids,
        s.modes,
        s.actuators.len(),
        s.actuators.join(" "),
        if s.modal_masses_given {
            "from the file"
        } else {
            "1 (mass-normalised shapes)"
        }
    );
    for note in &s.notes {
        outln!(out, "note: {note}");
    }
    for (i, l) in &s.rigid_clamped {
        outln!(
            out,
            "note: mode {i} (0-based) eigenvalue {l:e} read as a rigid-body mode"
        );
    }
    outln!(
        out,
        "phi^T B_c (rows: modes, 0-based, with omega in rad/s; columns: actuators):"
    );
    for (i, row) in s.phi_t_bc.iter().enumerate() {
        let r: Vec<String> = row.iter().map(|v| format!("{v:>13.6e}")).collect();
        outln!(out, "  {i:>3} {:>11.5e} {}", s.frequencies[i], r.join(" "));
    }
    let yes = |c: bool| {
        if c {
            "controllable"
        } else {
            "NOT controllable"
        }
    };
    outln!(
        out,
        "structural (|entry| <= {:e} is zero): {}; unreachable states (0-based, {} modal amplitudes then rates): {:?}; term rank [A B] = {}",
        s.structural.zero_tol,
        yes(s.structural.controllable),
        s.modes,
        s.structural.unreachable_states,
        s.structural.term_rank_ab
    );
    outln!(
        out,
        "numerical: {}; margin {:.4e}{} (weakest modes {:?}, tolerance {:.2e}); staircase: {} (dimension {} of {})",
        yes(s.numerical.controllable),
        s.numerical.margin,
        if s.numerical.margin_exceeds_zero_tol { "" } else { ", NOT above the zero threshold: the data cannot resolve it" },
        s.numerical.weakest_modes,
        s.numerical.tolerance,
        yes(s.numerical.staircase_controllable),
        s.numerical.staircase_dim,
        2 * s.modes
    );
}

fn summary(args: &Args) -> Result<Summary, CliError> {
    let acts = args
        .actuators
        .iter()
        .map(|a| {
            a.parse::<GridDof>()
                .map_err(|e| usage(format!("actuator {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if !(args.zero_tol.is_finite() && args.zero_tol >= 0.0) {
        return Err(usage(format!(
            "--zero-tol {}: must be finite and >= 0",
            args.zero_tol
        )));
    }
    let mut opts = ModalReadOptions::default();
    opts.subcase = args.subcase;
    let f = read_modal_data(&args.modes, &opts)?;
    if !f.frequencies_given {
        return Err(usage(format!(
            "{}: the file gives no frequencies (a CSV needs an 'omega' row, a Matrix Market file '% omega:' lines); the controllability of eq 5.4 depends on them",
            args.modes.display()
        )));
    }
    if f.data.modes() > crate::input::MAX_DENSE_ORDER {
        return Err(usage(format!(
            "{}: {} modes exceed the dense limit {} (the staircase check is O(modes^3))",
            args.modes.display(),
            f.data.modes(),
            crate::input::MAX_DENSE_ORDER
        )));
    }
    let mut mo = ModalActuatorsOptions::default();
    mo.zero_tol = args.zero_tol;
    let o = modal_actuators(&f.data, &acts, &mo)?;
    let mut s = Summary::in_memory(&f.data, &acts, &o);
    s.format = Some(f.format);
    s.modal_masses_given = f.modal_masses_given;
    s.rigid_clamped = f.rigid_clamped;
    s.notes = f.notes;
    Ok(s)
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let s = summary(&args)?;
    crate::output::emit(out, args.json, &s, print)
}
