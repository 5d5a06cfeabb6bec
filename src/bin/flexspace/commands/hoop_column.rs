//! `flexspace hoop-column [--spec FILE.toml] [--modes N] [--out DIR]`: the Hoop/Column-like
//! model ([`flexspace::hoop_column`]), its lowest modes named as Fig. 5.3 names them, Table 5.1's
//! 13 actuators and the coupling coefficients on its modal model (shapes normalised to max |φ| =
//! 1 as the report's Table 5.2 reads), and the report's §V.3 study on the first 13 modes. With
//! `--out`, the modal model is written as a NASTRAN punch file with a grid-masses CSV, the inputs
//! of `flexspace actuators` and `flexspace coupling`.

use std::path::PathBuf;
use std::process::ExitCode;

use flexspace::hoop_column::{
    hoop_column_study, HoopColumnSpec, HoopColumnStudyOutcome, ModeClass, ModeComparison,
    V3StudyOutcome, STUDY_MODES,
};
use serde::Serialize;

use super::{actuators, coupling};
use crate::input::read_hoop_column_spec;
use crate::outln;
use crate::output::{usage, write_atomic, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// A TOML file overriding the model's assumptions (`--print-spec` prints the defaults).
    #[arg(long, value_name = "FILE.toml")]
    spec: Option<PathBuf>,
    /// Print the default assumptions as TOML and exit.
    #[arg(long)]
    print_spec: bool,
    /// How many of the lowest modes (at least 13).
    #[arg(long, default_value_t = 34)]
    modes: usize,
    /// Write the modal model as a punch file and the masses as CSV into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Log the structure and each mode animated over a period to a rerun recording (needs
    /// the `rerun` feature).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace hoop-column`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// The assumptions used.
    spec: HoopColumnSpec,
    /// Nodes.
    nodes: usize,
    /// Frame and bar elements.
    elements: usize,
    /// Total mass (kg): Table 6.1's 9803 lb.
    total_mass_kg: f64,
    /// Milliseconds: assembly, eigensolution.
    timings_ms: [f64; 2],
    /// The largest relative residual of the computed modes.
    max_residual: f64,
    /// The computed ω of the six rigid-body modes (rad/s), before the canonical basis replaced
    /// them, and how far that basis lies outside their span.
    rigid_computed: Vec<f64>,
    /// See `rigid_computed`.
    rigid_span_error: f64,
    /// Every mode named.
    modes: Vec<ModeClass>,
    /// The report's mode list beside the model's.
    comparison: Vec<ModeComparison>,
    /// The files written (punch, masses), when `--out` was given.
    files: Vec<String>,
    /// Table 5.1's actuators on the modal model (all modes), as `flexspace actuators`.
    actuators: actuators::Summary,
    /// The §V.3 study on the first 13 modes.
    study: V3StudyOutcome,
    /// The coupling coefficients at Table 6.1's masses, as `flexspace coupling`.
    coupling: coupling::Summary,
}

/// Writes the modal model (punch) and the masses (CSV) into `dir`; returns the paths.
fn write_files(s: &HoopColumnStudyOutcome, dir: &std::path::Path) -> Result<Vec<String>, CliError> {
    std::fs::create_dir_all(dir).map_err(|e| usage(format!("{}: {e}", dir.display())))?;
    let punch = flexspace::io::write_punch(&flexspace::io::modal::modal_data_to_punch(
        &s.data,
        "FLEXSPACE HOOP/COLUMN-LIKE MODEL",
    ))?;
    let mut csv =
        String::from("# Table 6.1 masses (kg) at the model's grid points (m)\ngrid,mass,x,y,z\n");
    for (&(g, kg), p) in s.run.hc.masses.iter().zip(&s.mass_points.coords) {
        csv.push_str(&format!("{g},{kg:e},{:e},{:e},{:e}\n", p[0], p[1], p[2]));
    }
    let pch = dir.join("hoop_column.pch");
    let mcsv = dir.join("hoop_column_masses.csv");
    write_atomic(&pch, &punch)?;
    write_atomic(&mcsv, &csv)?;
    Ok(vec![pch.display().to_string(), mcsv.display().to_string()])
}

fn summary(spec: HoopColumnSpec, s: &HoopColumnStudyOutcome, files: Vec<String>) -> Summary {
    let run = &s.run;
    let points = s.mass_points.coords.len();
    Summary {
        nodes: run.hc.model.nodes.len(),
        elements: run.hc.model.frames.len() + run.hc.model.bars.len(),
        total_mass_kg: s.total_mass_kg(),
        timings_ms: run.timings_ms,
        max_residual: run.residuals.iter().fold(0.0_f64, |a, &b| a.max(b)),
        rigid_computed: run.rigid_computed.clone(),
        rigid_span_error: run.rigid_span_error,
        modes: run.classes.clone(),
        comparison: s.comparison.clone(),
        files,
        actuators: actuators::Summary::in_memory(&s.data, &s.actuators, &s.actuator_outcome),
        study: s.v3.clone(),
        coupling: coupling::Summary {
            matched_by: "grid id",
            model_grids: s.data.grids().len(),
            massless_grids: s.data.grids().len() - points,
            outcome: s.coupling.clone(),
        },
        spec,
    }
}

fn print(out: &mut String, s: &Summary) {
    let set = |v: &[usize]| {
        v.iter()
            .map(|k| (k + 1).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    outln!(
        out,
        "Hoop/Column-like model (geometry and Table 6.1 masses from the report, stiffness assumed): {} nodes, {} elements, {:.1} kg; assembly {:.1} ms, {} modes in {:.1} ms (largest residual {:.1e}); rigid-body modes computed at omega <= {:.1e} rad/s, replaced by the canonical basis (outside their span by {:.1e})",
        s.nodes,
        s.elements,
        s.total_mass_kg,
        s.timings_ms[0],
        s.modes.len(),
        s.timings_ms[1],
        s.max_residual,
        s.rigid_computed.iter().fold(0.0_f64, |a, &b| a.max(b)),
        s.rigid_span_error
    );
    outln!(
        out,
        "mode (1-based, as the report)  omega (rad/s)   f (Hz)  name                              torsion  x-z    y-z    axial  deform  dominant group"
    );
    for c in &s.modes {
        outln!(
            out,
            "{:>4} {:>14.6} {:>10.5}  {:<34} {:>6.2} {:>6.2} {:>6.2} {:>6.2} {:>6.2}  {}",
            c.mode + 1,
            c.frequency,
            c.frequency / std::f64::consts::TAU,
            c.label,
            c.torsion,
            c.xz_plane,
            c.yz_plane,
            c.axial,
            c.deformation,
            c.dominant_group
        );
    }
    outln!(
        out,
        "the report's mode list (Fig. 5.3, 1-based) beside the model's:"
    );
    for c in &s.comparison {
        let model = match (c.model_mode, c.model_frequency) {
            (Some(k), Some(w)) => format!(
                "mode {} ({w:.4} rad/s){}",
                k + 1,
                if c.same_position {
                    ", same position"
                } else {
                    ""
                }
            ),
            _ => format!("not among the first {} modes", s.modes.len()),
        };
        outln!(
            out,
            "  report mode {:>2} {:<24} model: {model}",
            c.report_mode + 1,
            c.report_label
        );
    }
    let yes = |c: bool| {
        if c {
            "controllable"
        } else {
            "NOT controllable"
        }
    };
    let a = &s.actuators;
    outln!(
        out,
        "actuators (Table 5.1, all 13) on the {} modes of the modal model: structural {}, numerical {} (margin {:.3e}, weakest modes {:?} 0-based)",
        a.modes,
        yes(a.structural.controllable),
        yes(a.numerical.controllable),
        a.numerical.margin,
        a.numerical.weakest_modes
    );
    let st = &s.study;
    outln!(
        out,
        "section V.3 on the first {} modes: minimum {} actuators (the report: 6), {} minimum sets; the best by numerical margin (1-based):",
        st.modes,
        st.min_count,
        st.count
    );
    for b in &st.best {
        outln!(
            out,
            "  ({}) margin {:.3e}, weakest modes {:?} (0-based)",
            set(&b.set),
            b.margin,
            b.weakest_modes
        );
    }
    for b in &st.report_sets {
        outln!(
            out,
            "  the report's set ({}): structural {}, numerical {} (margin {:.3e})",
            set(&b.set),
            yes(b.structural),
            yes(b.numerical),
            b.margin
        );
    }
    let c = &s.coupling;
    outln!(
        out,
        "coupling: {} points matched by {}, total mass {:.1} kg, centre of mass ({:.3}, {:.3}, {:.3}) m; strongest intra-modal couplings:",
        c.outcome.points,
        c.matched_by,
        c.outcome.total_mass,
        c.outcome.center[0],
        c.outcome.center[1],
        c.outcome.center[2]
    );
    for e in c.outcome.largest_intermodal.iter().take(5) {
        outln!(out, "  {}", serde_json::to_string(e).unwrap_or_default());
    }
    for f in &s.files {
        outln!(out, "wrote {f}");
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    if args.print_spec {
        let text =
            toml::to_string(&HoopColumnSpec::default()).map_err(|e| usage(format!("spec: {e}")))?;
        outln!(out, "{text}");
        return Ok(ExitCode::SUCCESS);
    }
    let spec = match &args.spec {
        Some(p) => read_hoop_column_spec(p)?,
        None => HoopColumnSpec::default(),
    };
    if args.modes < STUDY_MODES {
        return Err(usage(format!(
            "--modes {}: the report's study needs at least {STUDY_MODES}",
            args.modes
        )));
    }
    let study = hoop_column_study(&spec, args.modes)?;
    let files = match &args.out {
        Some(dir) => write_files(&study, dir)?,
        None => Vec::new(),
    };
    if let Some(path) = &args.rerun {
        let r = &study.run;
        super::fe::log_fe_modes(path, &r.hc.model, &r.shapes, &r.frequencies)?;
    }
    let s = summary(spec, &study, files);
    crate::output::emit(out, args.json, &s, print)
}
