//! The report's Fig. 1 software chain end to end: a structure ([`crate::fe`]), its modes, an
//! LQR designed on the first r modes ([`crate::control::care`]), the full modal model simulated
//! under a disturbance ([`crate::ode::integrate`], DOP853), and what the report's Chapter VII
//! asks of it: settling, the "force-impulse requirements" (peak force and total impulse per
//! actuator) and spillover from the residual modes ([`crate::control::spillover`]).
//!
//! # The loop
//! Mass-normalised modes: `q̈ᵢ + 2ζωᵢq̇ᵢ + ωᵢ²qᵢ = (ΦᵀE u)ᵢ`, i = 1…N, E the actuators' unit
//! loads at (grid, dof). The design model keeps the first r modes (every rigid-body mode among
//! them: a rigid mode left out drifts for ever); LQR with `Q = q_weight · blockdiag(diag(max(ωᵢ²,
//! ω_e²)), I)` — the modal energy, with the rigid modes' positions weighted at the first elastic
//! frequency ω_e so that (A, Q) is detectable — and `R = r_weight · I`. Sensing:
//! `"collocated"` (displacement and rate sensors at the actuators; the modal states estimated
//! by the least-squares modal filter `q̂ = (CΦᵣ)⁺y`, which sees the residual modes: observation
//! spillover) or `"ideal"` (the r modal states measured exactly: control spillover only). The
//! closed loop of all N modes ([`crate::control::closed_loop_matrices`]) is propagated from the
//! disturbance's initial state by `x_{k+1} = e^{A_cl Δt} x_k` at the output interval Δt — exact
//! for a linear time-invariant loop up to rounding (about k · ε · ‖e^{A_cl Δt}‖ after k steps),
//! O((2N)³) once and O((2N)²) per output; the property tests check it against the
//! eigen-decomposition solution. (The shipped 120 s scenario, 2401 outputs: 29 ms in all with the
//! propagator against 298 ms with DOP853 at rtol 10⁻⁹, 61 808 evaluations; criterion,
//! `cargo bench --bench fe -- closed_loop`.)
//!
//! # Disturbances
//! An impulse J (N·s, or N·m·s for a rotational dof) at a grid dof: `q̇(0) = ΦᵀeJ`; or an initial
//! deflection in one mode with the given largest grid translation (m).
//!
//! # What is measured
//! The largest grid translation `d(t)` over the output times; settling: the first output time
//! after which `d` stays below `settle_band · max d`; per actuator `max|u|`, `∫|u|dt` (total
//! impulse, trapezoidal on the output grid) and `∫u dt` (net impulse); spillover: the residual
//! modes' closed-loop poles against their open-loop ones (unstable, or less damped).

// `!(x < t)` rejects NaN on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::path::Path;

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::Error;

/// A closed-loop scenario (TOML; unknown fields are errors).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The structure.
    #[serde(default)]
    pub model: ModelSpec,
    /// The controller.
    pub controller: ControllerSpec,
    /// The disturbance.
    pub disturbance: DisturbanceSpec,
    /// Duration and output.
    #[serde(default)]
    pub simulation: SimulationSpec,
}

/// Which structure.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelSpec {
    /// A frame/bar model file ([`crate::fe::input`]), relative to the scenario file; absent: the
    /// built-in Hoop/Column-like model ([`crate::fe::hoop_column`]).
    pub fe: Option<String>,
    /// For the built-in model: a file of [`crate::fe::hoop_column::HoopColumnSpec`] overrides.
    pub hoop_column_spec: Option<String>,
    /// Modes of the full model N.
    pub modes: usize,
}

impl Default for ModelSpec {
    fn default() -> Self {
        ModelSpec {
            fe: None,
            hoop_column_spec: None,
            modes: 34,
        }
    }
}

/// The controller.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Modes of the design model r (the first r; every rigid-body mode must be among them).
    pub retained: usize,
    /// Actuators `"GRID:DOF"` (dof 1–6 or T1…R3).
    pub actuators: Vec<String>,
    /// State weight scale.
    #[serde(default = "one")]
    pub q_weight: f64,
    /// Control weight scale.
    #[serde(default = "one")]
    pub r_weight: f64,
    /// Modal damping ratio of the structure (every mode).
    #[serde(default = "default_damping")]
    pub damping: f64,
    /// `"collocated"` or `"ideal"`.
    #[serde(default = "default_sensing")]
    pub sensing: String,
}

fn one() -> f64 {
    1.0
}
fn default_damping() -> f64 {
    0.005
}
fn default_sensing() -> String {
    "collocated".into()
}

/// The disturbance: exactly one of the two.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// An impulse at a grid dof.
    pub impulse: Option<ImpulseSpec>,
    /// An initial deflection in one mode.
    pub mode: Option<ModeDeflection>,
}

/// An impulse at a grid dof.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ImpulseSpec {
    /// `"GRID:DOF"`.
    pub at: String,
    /// N·s (N·m·s for a rotation).
    pub value: f64,
}

/// An initial deflection in one mode.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModeDeflection {
    /// The mode (0-based).
    pub index: usize,
    /// Its largest grid translation (m).
    pub amplitude: f64,
}

/// Duration and output.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Seconds.
    pub duration: f64,
    /// Output interval (s).
    pub output_dt: f64,
    /// Settling band, a fraction of the peak displacement.
    pub settle_band: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            duration: 60.0,
            output_dt: 0.05,
            settle_band: 0.02,
        }
    }
}

/// What one actuator had to give.
#[derive(Clone, Debug, Serialize)]
pub struct ActuatorDemand {
    /// `"GRID:DOF"`.
    pub actuator: String,
    /// max |u| (N or N·m).
    pub peak: f64,
    /// ∫|u| dt (N·s or N·m·s).
    pub total_impulse: f64,
    /// ∫u dt.
    pub net_impulse: f64,
}

/// A residual mode's poles, open and closed loop.
#[derive(Clone, Debug, Serialize)]
pub struct ResidualMode {
    /// Mode (0-based).
    pub mode: usize,
    /// Open-loop damping ratio.
    pub open_loop_damping: f64,
    /// The least damped closed-loop pole labelled with this mode, `[re, im]`.
    pub closed_loop: [f64; 2],
    /// Its damping ratio (negative: unstable).
    pub closed_loop_damping: f64,
}

/// The outcome of [`run`].
#[derive(Clone, Debug, Serialize)]
pub struct ClosedLoopResult {
    /// Modes of the full model N and of the design r.
    pub modes: usize,
    /// See `modes`.
    pub retained: usize,
    /// Rigid-body modes (ω = 0).
    pub rigid: usize,
    /// ω of every mode (rad/s).
    pub frequencies: Vec<f64>,
    /// The actuators.
    pub actuators: Vec<String>,
    /// The sensing.
    pub sensing: String,
    /// The CARE's relative residual.
    pub care_residual: f64,
    /// The design model's closed-loop poles `[re, im]`.
    pub design_poles: Vec<[f64; 2]>,
    /// Every pole of the full closed loop, labelled (see [`crate::control::SpilloverPole`]).
    pub closed_loop: Vec<crate::control::SpilloverPole>,
    /// The residual modes: open- and closed-loop damping.
    pub residual_modes: Vec<ResidualMode>,
    /// Spillover found: residual modes destabilised (indices).
    pub destabilised: Vec<usize>,
    /// Residual modes whose damping the controller reduced (by more than 1 %).
    pub less_damped: Vec<usize>,
    /// Largest real part of the full closed loop.
    pub max_real_part: f64,
    /// Peak of the largest grid translation (m) and when (s).
    pub peak_displacement: f64,
    /// See `peak_displacement`.
    pub peak_time: f64,
    /// The largest grid translation at the end (m).
    pub final_displacement: f64,
    /// Settling time (s), `None` when the response has not settled within the duration.
    pub settling_time: Option<f64>,
    /// When the closed loop is unstable (spillover), the simulation stops where the unstable
    /// mode has grown by 10⁶ (`ln 10⁶ / max Re λ`), and this is that time (s).
    pub unstable_stop: Option<f64>,
    /// Per actuator.
    pub demand: Vec<ActuatorDemand>,
    /// How the response was computed.
    pub method: &'static str,
    /// Output times (s).
    pub t: Vec<f64>,
    /// The largest grid translation at each output (m).
    pub displacement: Vec<f64>,
    /// Actuator forces at each output, `forces[i][j]`.
    pub forces: Vec<Vec<f64>>,
    /// Modal states at each output `[q; q̇]` (not serialised).
    #[serde(skip)]
    pub states: Vec<Vec<f64>>,
}

/// The modal model a scenario runs on: the model, its mass-normalised shapes (6 rows per node)
/// and frequencies.
#[derive(Clone, Debug)]
pub struct Structure {
    /// The frame model.
    pub model: crate::fe::FeModel,
    /// 6 rows per node, one column per mode.
    pub shapes: Mat<f64>,
    /// ω (rad/s).
    pub frequencies: Vec<f64>,
}

fn bad(m: impl Into<String>) -> Error {
    Error::Usage(m.into())
}

/// Reads a scenario file.
///
/// # Errors
/// Unreadable file, TOML errors and unknown fields (named, one line).
pub fn read_scenario(path: &Path) -> Result<Scenario, Error> {
    let text =
        std::fs::read_to_string(path).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    parse_scenario(&text).map_err(|e| bad(format!("{}: {e}", path.display())))
}

/// Parses scenario text (the fuzz target's entry point).
///
/// # Errors
/// The TOML error or unknown field, in one line.
pub fn parse_scenario(text: &str) -> Result<Scenario, String> {
    toml::from_str(text).map_err(|e| e.to_string().lines().collect::<Vec<_>>().join(" "))
}

/// Builds the structure of a scenario and its modes (`base`: the scenario file's directory).
///
/// # Errors
/// Unreadable model files and the model's and solver's errors.
pub fn structure(spec: &ModelSpec, base: &Path) -> Result<Structure, Error> {
    if spec.modes == 0 {
        return Err(bad("model.modes = 0: at least one mode is needed"));
    }
    match &spec.fe {
        None => {
            let hc = match &spec.hoop_column_spec {
                Some(p) => crate::app::read_hoop_column_spec(&base.join(p))?,
                None => Default::default(),
            };
            let r = crate::fe::hoop_column::hoop_column_modes(&hc, spec.modes)?;
            Ok(Structure {
                model: r.hc.model,
                shapes: r.shapes,
                frequencies: r.frequencies,
            })
        }
        Some(f) => {
            let run = crate::app::fe_run(&base.join(f), spec.modes, None)?;
            let mut frequencies = run.summary.modes.frequencies.clone();
            // rigid-body modes come out at rounding level: exactly 0 below 1e-6 of the largest
            let top = frequencies.iter().fold(0.0_f64, |a, &b| a.max(b));
            for w in frequencies.iter_mut() {
                if *w <= 1e-6 * top {
                    *w = 0.0;
                }
            }
            Ok(Structure {
                model: run.model,
                shapes: run.shapes,
                frequencies,
            })
        }
    }
}

fn parse_at(s: &str, what: &str) -> Result<crate::model::GridDof, Error> {
    crate::app::parse_actuator(s).map_err(|e| bad(format!("{what}: {e}")))
}

/// Runs a scenario on a structure.
///
/// # Errors
/// Bad controller, disturbance or simulation values (named), a design that does not retain every
/// rigid-body mode, sensors that cannot see the retained modes, the CARE's and the integrator's
/// errors.
pub fn run(sc: &Scenario, st: &Structure) -> Result<ClosedLoopResult, Error> {
    let c = &sc.controller;
    let sim = &sc.simulation;
    let nm = st.frequencies.len();
    for (what, v, strictly) in [
        ("controller.q_weight", c.q_weight, true),
        ("controller.r_weight", c.r_weight, true),
        ("controller.damping", c.damping, false),
        ("simulation.duration", sim.duration, true),
        ("simulation.output_dt", sim.output_dt, true),
        ("simulation.settle_band", sim.settle_band, true),
    ] {
        let ok = v.is_finite() && if strictly { v > 0.0 } else { v >= 0.0 };
        if !ok {
            return Err(bad(format!(
                "{what} = {v}: must be finite and {}",
                if strictly { "> 0" } else { ">= 0" }
            )));
        }
    }
    if !(c.damping < 1.0) || !(sim.settle_band < 1.0) {
        return Err(bad(format!(
            "controller.damping = {} and simulation.settle_band = {} must be < 1",
            c.damping, sim.settle_band
        )));
    }
    let outputs = (sim.duration / sim.output_dt).floor();
    if outputs > 1e6 {
        return Err(bad(format!(
            "simulation: {outputs} output points (duration / output_dt): at most 10^6"
        )));
    }
    let rigid = st.frequencies.iter().filter(|&&w| w == 0.0).count();
    let r = c.retained;
    if r == 0 || r > nm {
        return Err(bad(format!(
            "controller.retained = {r}: must be between 1 and the model's {nm} modes"
        )));
    }
    if st.frequencies[..r].iter().filter(|&&w| w == 0.0).count() < rigid {
        return Err(bad(format!(
            "controller.retained = {r}: the design must retain all {rigid} rigid-body modes (a rigid mode left out drifts for ever)"
        )));
    }
    if c.actuators.is_empty() {
        return Err(bad("controller.actuators: give at least one GRID:DOF"));
    }
    let acts = c
        .actuators
        .iter()
        .map(|a| parse_at(a, "controller.actuators"))
        .collect::<Result<Vec<_>, _>>()?;
    let data = crate::model::ModalData::new(
        st.model.ids.clone(),
        st.shapes.clone(),
        st.frequencies.clone(),
        vec![1.0; nm],
    )?;
    let bm = data.modal_input(&acts)?; // N × m
    let m = acts.len();
    // initial state
    let n = st.model.nodes.len();
    let mut x0 = vec![0.0; 2 * nm];
    let d = &sc.disturbance;
    match (&d.impulse, &d.mode) {
        (Some(imp), None) => {
            if !imp.value.is_finite() || imp.value == 0.0 {
                return Err(bad(format!(
                    "disturbance.impulse.value = {}: must be finite and non-zero",
                    imp.value
                )));
            }
            let at = parse_at(&imp.at, "disturbance.impulse.at")?;
            for (k, x) in x0[nm..].iter_mut().enumerate() {
                *x = data.phi(k, at)? * imp.value;
            }
        }
        (None, Some(md)) => {
            if md.index >= nm || !md.amplitude.is_finite() || md.amplitude == 0.0 {
                return Err(bad(format!(
                    "disturbance.mode: index {} must be below {nm} and amplitude {} finite and non-zero",
                    md.index, md.amplitude
                )));
            }
            let big = (0..n)
                .map(|i| {
                    (0..3)
                        .map(|a| st.shapes[(6 * i + a, md.index)].powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(0.0, f64::max);
            if !(big > 0.0) {
                return Err(bad(format!(
                    "disturbance.mode: mode {} moves no grid point",
                    md.index
                )));
            }
            x0[md.index] = md.amplitude / big;
        }
        _ => {
            return Err(bad(
                "disturbance: give exactly one of [disturbance.impulse] and [disturbance.mode]",
            ))
        }
    }
    // LQR on the first r modes
    let we = st
        .frequencies
        .iter()
        .copied()
        .find(|&w| w > 0.0)
        .unwrap_or(1.0);
    let damping = vec![c.damping; nm];
    let w = &st.frequencies;
    let ar = crate::control::modal_open_loop(w, &damping, 0, r);
    let br = Mat::<f64>::from_fn(2 * r, m, |p, j| if p < r { 0.0 } else { bm[(p - r, j)] });
    let q = Mat::<f64>::from_fn(2 * r, 2 * r, |p, qq| {
        if p != qq {
            0.0
        } else if p < r {
            c.q_weight * (w[p] * w[p]).max(we * we)
        } else {
            c.q_weight
        }
    });
    let rr = Mat::<f64>::from_fn(m, m, |i, j| if i == j { c.r_weight } else { 0.0 });
    let care = crate::control::care(
        ar.as_ref(),
        br.as_ref(),
        q.as_ref(),
        rr.as_ref(),
        None,
        &Default::default(),
    )?;
    let gain = care.k.clone(); // m × 2r
    let modal_output = match c.sensing.as_str() {
        "collocated" => Mat::<f64>::from_fn(m, nm, |i, k| bm[(k, i)]),
        "ideal" => Mat::<f64>::from_fn(r, nm, |i, k| f64::from(u8::from(i == k))),
        other => {
            return Err(bad(format!(
                "controller.sensing = '{}': 'collocated' or 'ideal'",
                crate::io::excerpt(other)
            )))
        }
    };
    let mm = crate::control::ModalModel {
        frequencies: w,
        damping: &damping,
        modal_input: bm.as_ref(),
        modal_output: modal_output.as_ref(),
    };
    let cl = crate::control::closed_loop_matrices(&mm, r, gain.as_ref())?;
    let sp = crate::control::spillover(&mm, r, gain.as_ref())?;
    let dim = 2 * nm;
    if let Some(v) =
        cl.a.col_iter()
            .flat_map(|c| c.iter().copied())
            .find(|v| !v.is_finite())
    {
        return Err(bad(format!(
            "the closed-loop matrix holds the non-finite value {v}: the gains overflowed (scale the weights)"
        )));
    }
    // an unstable loop (spillover) is simulated until it has grown by 10^6 only
    let unstable_stop = (sp.max_real_part > sp.tolerance)
        .then(|| (1e6_f64.ln() / sp.max_real_part).min(sim.duration));
    let end = unstable_stop.unwrap_or(sim.duration);
    // an unstable loop that grows by 10^6 within one output interval is stepped to the stop in
    // one interval of that length (found by the fuzz target: a 16-mode loop growing e^50 in one
    // 0.05 s step overflowed the displacements)
    let dt = if end < sim.output_dt {
        end
    } else {
        sim.output_dt
    };
    let count = ((end / dt).floor() as usize).max(1);
    // the exact propagator of the LTI closed loop over one output interval, e^{A_cl Δt}
    // (nalgebra's scaling-and-squaring Padé approximant, Higham 2005), applied step by step
    let e = nalgebra::DMatrix::<f64>::from_fn(dim, dim, |i, j| cl.a[(i, j)] * dt).exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(bad(format!(
            "the closed-loop propagator over output_dt = {dt} is not finite: reduce simulation.output_dt"
        )));
    }
    let mut t_out = Vec::with_capacity(count + 1);
    let mut xs: Vec<Vec<f64>> = Vec::with_capacity(count + 1);
    let mut x = nalgebra::DVector::<f64>::from_column_slice(&x0);
    for k in 0..=count {
        t_out.push(k as f64 * dt);
        xs.push(x.as_slice().to_vec());
        x = &e * &x;
    }
    if xs.iter().flatten().any(|v| !v.is_finite()) {
        return Err(bad("the closed-loop response overflowed"));
    }
    // outputs: largest grid translation and the forces
    let mut displacement = Vec::with_capacity(t_out.len());
    let mut forces = Vec::with_capacity(t_out.len());
    let mut states = Vec::with_capacity(t_out.len());
    let trans: Vec<f64> = (0..n)
        .flat_map(|node| (0..3).map(move |ax| 6 * node + ax))
        .flat_map(|row| (0..nm).map(move |k| (row, k)))
        .map(|(row, k)| st.shapes[(row, k)])
        .collect();
    for x in &xs {
        let mut big = 0.0_f64;
        for node_rows in trans.chunks_exact(3 * nm) {
            let s2: f64 = node_rows
                .chunks_exact(nm)
                .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum::<f64>().powi(2))
                .sum();
            big = big.max(s2.sqrt());
        }
        displacement.push(big);
        forces.push(
            (0..m)
                .map(|j| -(0..dim).map(|k| cl.feedback[(j, k)] * x[k]).sum::<f64>())
                .collect::<Vec<f64>>(),
        );
        states.push(x.clone());
    }
    if displacement.iter().any(|v| !v.is_finite())
        || forces.iter().flatten().any(|v| !v.is_finite())
    {
        return Err(bad(
            "the closed-loop response overflowed (displacements or forces beyond 1e308): the loop is violently unstable",
        ));
    }
    let (peak_i, peak) =
        displacement.iter().enumerate().fold(
            (0, 0.0_f64),
            |(bi, b), (i, &v)| if v > b { (i, v) } else { (bi, b) },
        );
    let band = sim.settle_band * peak;
    let last_out = displacement.iter().rposition(|&v| v > band);
    let settling_time = match last_out {
        _ if unstable_stop.is_some() => None,
        Some(i) if i + 1 < t_out.len() => Some(t_out[i + 1]),
        Some(_) => None,
        None => Some(0.0),
    };
    let demand = (0..m)
        .map(|j| {
            let (mut peak, mut tot, mut net) = (0.0_f64, 0.0, 0.0);
            for i in 0..forces.len() {
                peak = peak.max(forces[i][j].abs());
                if i > 0 {
                    let h = t_out[i] - t_out[i - 1];
                    tot += 0.5 * h * (forces[i][j].abs() + forces[i - 1][j].abs());
                    net += 0.5 * h * (forces[i][j] + forces[i - 1][j]);
                }
            }
            ActuatorDemand {
                actuator: c.actuators[j].clone(),
                peak,
                total_impulse: tot,
                net_impulse: net,
            }
        })
        .collect();
    // residual modes: the least damped pole labelled with each
    let zeta = |re: f64, im: f64| {
        let mag = (re * re + im * im).sqrt();
        if mag > 0.0 {
            -re / mag
        } else {
            0.0
        }
    };
    let mut residual_modes = Vec::new();
    for k in r..nm {
        let least = sp
            .closed_loop
            .iter()
            .filter(|p| p.mode == k)
            .min_by(|a, b| {
                zeta(a.eigenvalue[0], a.eigenvalue[1])
                    .total_cmp(&zeta(b.eigenvalue[0], b.eigenvalue[1]))
            });
        if let Some(p) = least {
            residual_modes.push(ResidualMode {
                mode: k,
                open_loop_damping: c.damping,
                closed_loop: p.eigenvalue,
                closed_loop_damping: zeta(p.eigenvalue[0], p.eigenvalue[1]),
            });
        }
    }
    let destabilised = residual_modes
        .iter()
        .filter(|m| m.closed_loop[0] > sp.tolerance)
        .map(|m| m.mode)
        .collect();
    let less_damped = residual_modes
        .iter()
        .filter(|m| m.closed_loop_damping < 0.99 * m.open_loop_damping)
        .map(|m| m.mode)
        .collect();
    Ok(ClosedLoopResult {
        modes: nm,
        retained: r,
        rigid,
        frequencies: w.clone(),
        actuators: c.actuators.clone(),
        sensing: c.sensing.clone(),
        care_residual: care.relative_residual,
        design_poles: sp.design_eigenvalues.clone(),
        closed_loop: sp.closed_loop.clone(),
        residual_modes,
        destabilised,
        less_damped,
        max_real_part: sp.max_real_part,
        peak_displacement: peak,
        peak_time: t_out[peak_i],
        final_displacement: *displacement.last().unwrap_or(&0.0),
        settling_time,
        unstable_stop,
        demand,
        method: "exact propagation: e^(A_cl dt) by nalgebra's scaling-and-squaring Pade approximant, applied per output interval",
        t: t_out.clone(),
        displacement,
        forces,
        states,
    })
}
