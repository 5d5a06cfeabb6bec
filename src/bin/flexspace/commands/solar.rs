//! `flexspace solar --length L --mode N --tip-deflection D --incidence DEG --reflectivity E`:
//! solar radiation force and moment on a deflected free-free beam.

use std::process::ExitCode;

use flexspace::beam::Mode;
use flexspace::solar::{DeflectedBeam, DisturbanceModel, Load, ModalDeflection, H0_REPORT};
use serde::Serialize;

use crate::outln;
use crate::output::{usage, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// Beam length l (m).
    #[arg(long, allow_hyphen_values = true)]
    length: f64,
    /// Elastic mode of the deflected shape (1, 2, ...); repeat for a sum of modes.
    #[arg(long, required = true)]
    mode: Vec<usize>,
    /// Deflection at xi = 0 (m) of the corresponding --mode; repeat once per mode.
    #[arg(long, required = true, allow_hyphen_values = true)]
    tip_deflection: Vec<f64>,
    /// Incidence angle (degrees) between the undeflected beam's normal and the sunlight.
    #[arg(long, allow_hyphen_values = true)]
    incidence: f64,
    /// Reflectivity in [0, 1] (0 absorbing, 1 specular reflecting).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    reflectivity: f64,
    /// Radiation pressure h0 (N/m^2); the report's 4.64e-6 by default.
    #[arg(long, default_value_t = H0_REPORT, allow_hyphen_values = true)]
    h0: f64,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace solar`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Beam length l (m).
    length: f64,
    /// The deflected shape: elastic modes (1-based, as the report numbers them) and their tip
    /// deflections at ξ = 0 (m).
    modes: Vec<ModalDeflection>,
    /// Incidence θ (degrees) from the undeflected beam's normal.
    incidence_deg: f64,
    /// Reflectivity εᵣ.
    reflectivity: f64,
    /// h₀ (N/m²).
    h0: f64,
    /// [F_x, F_z] (N per metre of width) in the undeflected beam axes, for εᵣ.
    force: [f64; 2],
    /// M_y about the centre of mass (N·m per metre of width), for εᵣ.
    moment: f64,
    /// The completely absorbing surface (closed form).
    absorbing: Load,
    /// The completely reflecting surface (quadrature).
    reflecting: Load,
    /// Lit length / l of the sun-facing face.
    illuminated_fraction: f64,
    /// Lit intervals of ξ.
    lit_intervals: Vec<[f64; 2]>,
    /// Estimated absolute quadrature error of `force` (N/m) and `moment` (N·m/m): εᵣ times the
    /// reflecting loads' estimate (the absorbing part is a closed form).
    quadrature_error: QuadratureError,
    /// Generalised forces Eₙ = ∫ψₙ f_z dx (N per metre of width) for each mode of the shape
    /// (ψₙ at unit tip deflection), eq 4.19 without linearisation.
    generalized_forces: Vec<f64>,
    /// The disturbance model of eq 4.16 for this shape and reflectivity.
    disturbance: DisturbanceSummary,
}

/// Eq 4.16 for the command line (angles in degrees).
#[derive(Clone, Copy, Debug, Serialize)]
struct DisturbanceSummary {
    /// Largest absorbing moment magnitude (N·m/m).
    n_am: f64,
    /// Where (deg).
    theta_am_deg: f64,
    /// Largest reflecting moment magnitude (N·m/m).
    n_rm: f64,
    /// Where (deg).
    theta_rm_deg: f64,
    /// N_am + εᵣ (N_rm − N_am).
    n_m: f64,
}

/// Absolute error estimates of a load.
#[derive(Clone, Copy, Debug, Serialize)]
struct QuadratureError {
    /// On each force component (N/m).
    force: f64,
    /// On the moment (N·m/m).
    moment: f64,
}

fn summary(args: &Args) -> Result<Summary, CliError> {
    let (modes, tips) = (&args.mode, &args.tip_deflection);
    if modes.len() != tips.len() {
        return Err(usage(format!(
            "{} --mode values but {} --tip-deflection values: give one tip deflection per mode",
            modes.len(),
            tips.len()
        )));
    }
    let terms: Vec<ModalDeflection> = modes
        .iter()
        .zip(tips)
        .map(|(&n, &t)| ModalDeflection {
            mode: Mode::Elastic(n),
            tip_deflection: t,
        })
        .collect();
    let beam = DeflectedBeam::new(args.length, &terms)?;
    if !args.incidence.is_finite() {
        return Err(usage(format!(
            "--incidence {}: the incidence angle must be a finite number of degrees",
            args.incidence
        )));
    }
    let (theta, er, h0) = (args.incidence.to_radians(), args.reflectivity, args.h0);
    let ld = beam.load(theta, er, h0)?;
    let ms: Vec<Mode> = modes.iter().map(|&n| Mode::Elastic(n)).collect();
    let e = beam.generalized_forces(theta, er, h0, &ms)?;
    let d = DisturbanceModel::new(&beam, er, h0)?;
    Ok(Summary {
        length: args.length,
        modes: terms,
        incidence_deg: args.incidence,
        reflectivity: er,
        h0,
        force: ld.combined.force,
        moment: ld.combined.moment,
        absorbing: ld.absorbing,
        reflecting: ld.reflecting,
        illuminated_fraction: ld.illuminated_fraction,
        lit_intervals: ld.lit_intervals,
        quadrature_error: QuadratureError {
            force: er * ld.quadrature_error[0],
            moment: er * ld.quadrature_error[1],
        },
        generalized_forces: e,
        disturbance: DisturbanceSummary {
            n_am: d.n_am,
            theta_am_deg: d.theta_am.to_degrees(),
            n_rm: d.n_rm,
            theta_rm_deg: d.theta_rm.to_degrees(),
            n_m: d.n_m,
        },
    })
}

fn print(out: &mut String, s: &Summary) {
    let shape: Vec<String> = s
        .modes
        .iter()
        .map(|m| format!("{:?} {} m", m.mode, m.tip_deflection))
        .collect();
    outln!(
        out,
        "beam l = {} m deflected in [{}], incidence {} deg, reflectivity {}, h0 = {:e} N/m^2",
        s.length,
        shape.join(", "),
        s.incidence_deg,
        s.reflectivity,
        s.h0
    );
    outln!(
        out,
        "force  F_x = {:.6e}  F_z = {:.6e} N/m   (absorbing {:.6e} {:.6e}; reflecting {:.6e} {:.6e})",
        s.force[0], s.force[1], s.absorbing.force[0], s.absorbing.force[1], s.reflecting.force[0], s.reflecting.force[1]
    );
    outln!(
        out,
        "moment M_y = {:.6e} N m/m about the centre of mass   (absorbing {:.6e}; reflecting {:.6e})",
        s.moment, s.absorbing.moment, s.reflecting.moment
    );
    outln!(
        out,
        "illuminated fraction {:.6} in {} interval(s) of xi; quadrature error <= {:.1e} N/m, {:.1e} N m/m",
        s.illuminated_fraction,
        s.lit_intervals.len(),
        s.quadrature_error.force,
        s.quadrature_error.moment
    );
    for (m, e) in s.modes.iter().zip(&s.generalized_forces) {
        outln!(
            out,
            "generalised force on {:?} (unit tip): {:.6e} N/m",
            m.mode,
            e
        );
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let s = summary(&args)?;
    crate::output::emit(out, args.json, &s, print)
}
