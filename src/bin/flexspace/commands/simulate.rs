//! `flexspace simulate FILE [--csv OUT]`: an orbital pitch simulation described by a TOML
//! scenario, with a progress bar on a terminal for runs of more than 10 orbits.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

use flexspace::ode::Stats;
use flexspace::orbit::scenario::{ModelSpec, Scenario, SimulationOutcome};
use serde::Serialize;

use crate::input::{name, read_text};
use crate::outln;
use crate::output::CliError;

#[derive(clap::Args)]
pub struct Args {
    /// The scenario file (see scenarios/*.toml).
    file: PathBuf,
    /// Write the time series to this CSV file (tau, [t_s,] state columns).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Log the time series to a rerun recording (needs the `rerun` feature).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// JSON output (the series included unless --csv is given).
    #[arg(long)]
    json: bool,
}

/// The output of `flexspace simulate`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// The scenario's name.
    name: String,
    /// Model kind.
    model: String,
    /// State columns (after `tau`).
    columns: Vec<&'static str>,
    /// Output points.
    outputs: usize,
    /// Integrator counters.
    stats: Stats,
    /// Integration wall time, ms.
    wall_ms: f64,
    /// Orbit rate ω_c (rad/s) when the scenario gives an altitude.
    #[serde(skip_serializing_if = "Option::is_none")]
    omega_c: Option<f64>,
    /// Orbit period, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    orbit_period_s: Option<f64>,
    /// max |column| over the run, in the column's units (radians, A/l).
    max_abs: BTreeMap<&'static str, f64>,
    /// max |θ| in degrees.
    max_pitch_deg: f64,
    /// Where the series went (with `--csv`).
    #[serde(skip_serializing_if = "Option::is_none")]
    csv: Option<String>,
    /// The series, `{"tau": [...], "<column>": [...]}` (without `--csv`).
    #[serde(skip_serializing_if = "Option::is_none")]
    series: Option<BTreeMap<String, Vec<f64>>>,
}

/// Runs the scenario, with a progress bar for runs of more than 10 orbits.
fn simulate(sc: &Scenario) -> Result<SimulationOutcome, CliError> {
    let bar = (sc.run.orbits > 10.0).then(|| {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {percent:>3}% orbit {msg} ({elapsed})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let mut last = 0u64;
    let mut progress = |t: f64, t_end: f64| {
        if let Some(b) = &bar {
            let p = (1000.0 * t / t_end) as u64;
            if p > last {
                last = p;
                b.set_position(p);
                b.set_message(format!("{:.1}", t / std::f64::consts::TAU));
            }
        }
    };
    let sim = sc.run(&mut progress)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok(sim)
}

/// The series as CSV: tau, [t_s,] the state columns, 17 significant digits.
fn write_csv(sim: &SimulationOutcome, w: &mut impl std::io::Write) -> std::io::Result<()> {
    let d = sim.columns.len();
    let mut w = csv::Writer::from_writer(w);
    let mut header = vec!["tau".to_string()];
    if sim.omega_c.is_some() {
        header.push("t_s".into());
    }
    header.extend(sim.columns.iter().map(|c| c.to_string()));
    w.write_record(&header)?;
    for (i, &t) in sim.tau.iter().enumerate() {
        let mut row = vec![format!("{t:.17e}")];
        if let Some(wc) = sim.omega_c {
            row.push(format!("{:.17e}", t / wc));
        }
        row.extend(
            sim.states[i * d..(i + 1) * d]
                .iter()
                .map(|v| format!("{v:.17e}")),
        );
        w.write_record(&row)?;
    }
    w.flush()
}

fn summary(sc: &Scenario, sim: &SimulationOutcome, csv: Option<String>) -> Summary {
    let max_abs = sim
        .columns
        .iter()
        .enumerate()
        .map(|(k, c)| (*c, sim.max_abs(k)))
        .collect();
    let series = csv.is_none().then(|| {
        let mut m = BTreeMap::new();
        m.insert("tau".to_string(), sim.tau.clone());
        for (k, c) in sim.columns.iter().enumerate() {
            m.insert(c.to_string(), sim.column(k));
        }
        m
    });
    let model = match sc.model {
        ModelSpec::LocalVertical { .. } => "local_vertical",
        ModelSpec::Dumbbell { .. } => "dumbbell",
        ModelSpec::Eq426 { .. } => "eq_4_26",
    };
    Summary {
        name: sc.name.clone(),
        model: model.into(),
        columns: sim.columns.clone(),
        outputs: sim.tau.len(),
        stats: sim.stats,
        wall_ms: sim.wall_ms,
        omega_c: sim.omega_c,
        orbit_period_s: sim.omega_c.map(|w| std::f64::consts::TAU / w),
        max_pitch_deg: sim.max_abs(0).to_degrees(),
        max_abs,
        csv,
        series,
    }
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let sc = flexspace::io::parse_orbit_scenario(&read_text(&args.file)?, &name(&args.file))?;
    let sim = simulate(&sc)?;
    let csv = match &args.csv {
        Some(p) => {
            crate::output::write_atomic_with(p, |w| write_csv(&sim, w))?;
            Some(p.display().to_string())
        }
        None => None,
    };
    let s = summary(&sc, &sim, csv);
    if let Some(path) = &args.rerun {
        log_simulation(path, &s.name, &sim)?;
    }
    crate::output::emit(out, args.json, &s, print)
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "{} ({}): {} outputs, {} evaluations, {} steps ({} rejected), {:.1} ms",
        if s.name.is_empty() {
            "scenario"
        } else {
            &s.name
        },
        s.model,
        s.outputs,
        s.stats.rhs_evaluations,
        s.stats.steps,
        s.stats.rejected,
        s.wall_ms
    );
    if let Some(p) = s.orbit_period_s {
        outln!(out, "orbit period {:.1} s", p);
    }
    outln!(out, "max |theta| = {:.6} deg", s.max_pitch_deg);
    for (c, v) in &s.max_abs {
        outln!(out, "max |{c}| = {v:.6e}");
    }
    if let Some(f) = &s.csv {
        outln!(out, "series written to {f}");
    }
}

#[cfg(feature = "rerun")]
fn log_simulation(
    path: &std::path::Path,
    name: &str,
    sim: &SimulationOutcome,
) -> Result<(), CliError> {
    crate::viz::log_simulation(path, name, sim)
}

#[cfg(not(feature = "rerun"))]
fn log_simulation(
    _path: &std::path::Path,
    _name: &str,
    _sim: &SimulationOutcome,
) -> Result<(), CliError> {
    Err(crate::output::no_rerun("simulate FILE --rerun OUT.rrd"))
}
