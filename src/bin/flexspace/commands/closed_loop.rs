//! `flexspace closed-loop SCENARIO.toml [--csv OUT.csv]`: the Fig. 1 chain — a structure's modes,
//! an LQR on the first r, the full model under a disturbance; settling, the force-impulse
//! requirements per actuator, spillover.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use flexspace::closed_loop::{
    run as run_loop, structure, ClosedLoopOutcome, ClosedLoopScenario, StructureSource,
};

use crate::input::{name, read_fe_model, read_hoop_column_spec, read_text};
use crate::outln;
use crate::output::{json, usage, write_atomic, CliError};

#[derive(clap::Args)]
pub struct Args {
    /// The scenario (TOML): [model], [controller], [disturbance], [simulation].
    scenario: PathBuf,
    /// Write t, the largest grid translation and every actuator force as CSV.
    #[arg(long, value_name = "OUT.csv")]
    csv: Option<PathBuf>,
    /// Log the structure's motion and the forces over time to a rerun recording (needs the
    /// `rerun` feature).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// JSON output (without the time histories).
    #[arg(long)]
    json: bool,
}

/// The structure a scenario names, its files read relative to the scenario's directory.
fn source(sc: &ClosedLoopScenario, base: &Path) -> Result<StructureSource, CliError> {
    Ok(match (&sc.model.fe, &sc.model.hoop_column_spec) {
        (Some(f), _) => StructureSource::Fe(read_fe_model(&base.join(f))?),
        (None, Some(p)) => StructureSource::HoopColumn(read_hoop_column_spec(&base.join(p))?),
        (None, None) => StructureSource::HoopColumn(Default::default()),
    })
}

fn csv_text(r: &ClosedLoopOutcome) -> String {
    let mut text = String::from("t,max_displacement");
    for a in &r.actuators {
        text.push_str(&format!(",u_{}", a.replace(':', "_")));
    }
    text.push('\n');
    for (i, t) in r.t.iter().enumerate() {
        text.push_str(&format!("{t},{:e}", r.displacement[i]));
        for f in &r.forces[i] {
            text.push_str(&format!(",{f:e}"));
        }
        text.push('\n');
    }
    text
}

fn print(out: &mut String, r: &ClosedLoopOutcome) {
    outln!(
        out,
        "{} modes ({} rigid), LQR on the first {} with {} actuators, sensing {}: CARE residual {:.1e}; {} outputs by {}",
        r.modes,
        r.rigid,
        r.retained,
        r.actuators.len(),
        r.sensing,
        r.care_residual,
        r.t.len(),
        r.method
    );
    outln!(
        out,
        "peak grid translation {:.4e} m at t = {:.2} s; at the end {:.4e} m; settling ({}): {}",
        r.peak_displacement,
        r.peak_time,
        r.final_displacement,
        "largest grid translation within the band for good",
        r.settling_time
            .map_or("not within the duration".to_string(), |t| format!(
                "{t:.2} s"
            ))
    );
    if let Some(t) = r.unstable_stop {
        outln!(
            out,
            "UNSTABLE closed loop (spillover): simulated to t = {t:.2} s only, where the fastest growing mode has grown by 10^6"
        );
    }
    outln!(out, "actuator        peak force   total impulse   net impulse   (N, N s; N m, N m s for torquers)");
    for d in &r.demand {
        outln!(
            out,
            "  {:<10} {:>13.4e} {:>14.4e} {:>13.4e}",
            d.actuator,
            d.peak,
            d.total_impulse,
            d.net_impulse
        );
    }
    outln!(
        out,
        "spillover: {} residual modes; destabilised {:?}; less damped than open loop {:?} (0-based); largest real part {:.3e}",
        r.residual_modes.len(),
        r.destabilised,
        r.less_damped,
        r.max_real_part
    );
    for m in &r.residual_modes {
        outln!(
            out,
            "  mode {:>2}: open-loop zeta {:.4}, closed-loop least damped pole {:.4e} {:+.4e}i, zeta {:.4}",
            m.mode,
            m.open_loop_damping,
            m.closed_loop.re,
            m.closed_loop.im,
            m.closed_loop_damping
        );
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let sc =
        flexspace::closed_loop::parse_scenario(&read_text(&args.scenario)?, &name(&args.scenario))?;
    let base = args
        .scenario
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let st = structure(&source(&sc, &base)?, sc.model.modes)?;
    let r = run_loop(&sc, &st)?;
    if let Some(path) = &args.csv {
        write_atomic(path, &csv_text(&r))?;
    }
    if let Some(path) = &args.rerun {
        log_closed_loop(path, &st, &r)?;
    }
    if args.json {
        let mut v =
            serde_json::to_value(&r).map_err(|e| usage(format!("JSON output failed: {e}")))?;
        if let Some(o) = v.as_object_mut() {
            for k in ["t", "displacement", "forces"] {
                o.remove(k);
            }
        }
        outln!(out, "{}", json(&v)?);
    } else {
        print(out, &r);
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(feature = "rerun")]
fn log_closed_loop(
    path: &Path,
    st: &flexspace::closed_loop::Structure,
    r: &ClosedLoopOutcome,
) -> Result<(), CliError> {
    crate::viz::log_closed_loop(path, st, r)
}

#[cfg(not(feature = "rerun"))]
fn log_closed_loop(
    _path: &Path,
    _st: &flexspace::closed_loop::Structure,
    _r: &ClosedLoopOutcome,
) -> Result<(), CliError> {
    Err(crate::output::no_rerun(
        "closed-loop SCENARIO --rerun OUT.rrd",
    ))
}
