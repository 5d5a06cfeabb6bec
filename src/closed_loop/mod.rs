//! The report's Fig. 1 software chain end to end: a structure ([`crate::fe`]), its modes, an
//! LQR designed on the first r modes ([`crate::control::care`]), the full modal model propagated
//! exactly from a disturbance, and what the report's Chapter VII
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
//! eigen-decomposition solution.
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

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::control::{ControlError, SpilloverPole};
use crate::model::{GridDof, ModalData, ModelError};

/// A closed-loop scenario (a serde record; in TOML, unknown fields are errors).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ClosedLoopScenario {
    /// The structure.
    #[serde(default)]
    pub model: StructureSpec,
    /// The controller.
    pub controller: ControllerSpec,
    /// The disturbance.
    pub disturbance: DisturbanceSpec,
    /// Duration and output.
    #[serde(default)]
    pub simulation: SimulationSpec,
}

/// Which structure, as a scenario file names it (the files are read by the caller, which turns
/// this into a [`StructureSource`]).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct StructureSpec {
    /// A frame/bar model file (TOML, see [`crate::fe::FeModel`]), relative to the scenario
    /// file; absent: the built-in Hoop/Column-like model ([`crate::hoop_column`]).
    pub fe: Option<String>,
    /// For the built-in model: a file of [`crate::hoop_column::HoopColumnSpec`] overrides.
    pub hoop_column_spec: Option<String>,
    /// Modes of the full model N.
    pub modes: usize,
}

impl Default for StructureSpec {
    fn default() -> Self {
        StructureSpec {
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
    /// How the controller sees the modes.
    #[serde(default)]
    pub sensing: Sensing,
}

/// How the controller of a closed-loop scenario sees the retained modes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sensing {
    /// Displacement and rate sensors at the actuators; the modal states estimated by the
    /// least-squares modal filter `q̂ = (CΦᵣ)⁺y`, which sees the residual modes (observation
    /// spillover).
    #[default]
    Collocated,
    /// The retained modal states measured exactly (control spillover only).
    Ideal,
}

impl std::fmt::Display for Sensing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Sensing::Collocated => "collocated",
            Sensing::Ideal => "ideal",
        })
    }
}

fn one() -> f64 {
    1.0
}
fn default_damping() -> f64 {
    0.005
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
    /// The least damped closed-loop pole labelled with this mode.
    #[serde(serialize_with = "crate::linalg::serialize_pair")]
    pub closed_loop: faer::c64,
    /// Its damping ratio (negative: unstable).
    pub closed_loop_damping: f64,
}

/// The outcome of [`run`].
#[derive(Clone, Debug, Serialize)]
pub struct ClosedLoopOutcome {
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
    pub sensing: Sensing,
    /// The CARE's relative residual.
    pub care_residual: f64,
    /// The design model's closed-loop poles.
    #[serde(serialize_with = "crate::linalg::serialize_pairs")]
    pub design_poles: Vec<faer::c64>,
    /// Every pole of the full closed loop, labelled (see [`crate::control::SpilloverPole`]).
    pub closed_loop: Vec<SpilloverPole>,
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

/// Where the structure of a scenario comes from, its files read.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // one value per scenario run
pub enum StructureSource {
    /// The built-in Hoop/Column-like model with these assumptions.
    HoopColumn(crate::hoop_column::HoopColumnSpec),
    /// A frame/bar model.
    Fe(crate::fe::FeModel),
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

/// Errors of the closed-loop chain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClosedLoopError {
    /// A scenario value outside its range.
    #[error("{field} = {value}: {why}")]
    Spec {
        /// The field, dotted as in the scenario file.
        field: &'static str,
        /// The value as given.
        value: String,
        /// The rule.
        why: String,
    },
    /// A `GRID:DOF` that does not parse, or names a grid the model lacks.
    #[error("{field}: {source}")]
    GridDof {
        /// The field.
        field: &'static str,
        /// What is wrong.
        source: ModelError,
    },
    /// The loop's numbers overflowed (a violently unstable loop, or gains beyond the range).
    #[error("the closed-loop {what} overflowed: {advice}")]
    Overflow {
        /// What overflowed.
        what: &'static str,
        /// What to do.
        advice: String,
    },
    /// The design or the spillover analysis.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The modal model.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A frame/bar model's modes.
    #[error(transparent)]
    Fe(#[from] crate::fe::FeError),
    /// The built-in Hoop/Column-like model.
    #[error(transparent)]
    HoopColumn(#[from] crate::hoop_column::HoopColumnError),
}

/// Most modes of a scenario's structure (the propagator `e^{A_cl Δt}` is a dense 2N × 2N matrix:
/// 4000² values and O(N³) work).
pub const MAX_MODES: usize = 2000;

fn spec(field: &'static str, value: impl ToString, why: impl Into<String>) -> ClosedLoopError {
    ClosedLoopError::Spec {
        field,
        value: value.to_string(),
        why: why.into(),
    }
}

/// Parses scenario text (TOML; unknown fields are errors). `source_name` names the text in
/// the message.
///
/// # Errors
/// [`crate::io::IoError::Parse`]: the TOML error or unknown field, in one line.
#[cfg(feature = "formats")]
pub fn parse_scenario(
    text: &str,
    source_name: &str,
) -> Result<ClosedLoopScenario, crate::io::IoError> {
    crate::io::parse_toml(text, source_name)
}

/// The modes of a scenario's structure: `modes` of them, mass-normalised, on all six dof of every
/// node; rigid-body modes (ω at most 10⁻⁶ of the largest) exactly 0.
///
/// # Errors
/// [`ClosedLoopError::Spec`] for `modes = 0` or above [`MAX_MODES`]; the model's and the
/// eigensolver's errors.
pub fn structure(source: &StructureSource, modes: usize) -> Result<Structure, ClosedLoopError> {
    if modes == 0 {
        return Err(spec("model.modes", 0, "at least one mode is needed"));
    }
    if modes > MAX_MODES {
        return Err(spec(
            "model.modes",
            modes,
            format!("at most {MAX_MODES}: the closed loop is propagated by a dense 2N x 2N matrix"),
        ));
    }
    match source {
        StructureSource::HoopColumn(hc) => {
            let r = crate::hoop_column::hoop_column_modes(hc, modes)?;
            Ok(Structure {
                model: r.hc.model,
                shapes: r.shapes,
                frequencies: r.frequencies,
            })
        }
        StructureSource::Fe(model) => {
            let a = model.assemble()?;
            let md = crate::fe::eigen::lowest_modes(&a.k, &a.m, modes, &Default::default())?;
            let shapes = a.nodal_shapes(&md.shapes, model.nodes.len());
            let mut frequencies = md.frequencies;
            // rigid-body modes come out at rounding level: exactly 0 below 1e-6 of the largest
            let top = frequencies.iter().fold(0.0_f64, |a, &b| a.max(b));
            for w in frequencies.iter_mut() {
                if *w <= 1e-6 * top {
                    *w = 0.0;
                }
            }
            Ok(Structure {
                model: model.clone(),
                shapes,
                frequencies,
            })
        }
    }
}

fn parse_at(s: &str, field: &'static str) -> Result<GridDof, ClosedLoopError> {
    s.parse()
        .map_err(|source| ClosedLoopError::GridDof { field, source })
}

/// The scenario's numbers against the structure: weights, damping, durations, the design size.
fn validate(sc: &ClosedLoopScenario, nm: usize, rigid: &[usize]) -> Result<(), ClosedLoopError> {
    let c = &sc.controller;
    let sim = &sc.simulation;
    for (field, v, strictly) in [
        ("controller.q_weight", c.q_weight, true),
        ("controller.r_weight", c.r_weight, true),
        ("controller.damping", c.damping, false),
        ("simulation.duration", sim.duration, true),
        ("simulation.output_dt", sim.output_dt, true),
        ("simulation.settle_band", sim.settle_band, true),
    ] {
        let ok = v.is_finite() && if strictly { v > 0.0 } else { v >= 0.0 };
        if !ok {
            let rule = if strictly { "> 0" } else { ">= 0" };
            return Err(spec(field, v, format!("must be finite and {rule}")));
        }
    }
    for (field, v) in [
        ("controller.damping", c.damping),
        ("simulation.settle_band", sim.settle_band),
    ] {
        if !(v < 1.0) {
            return Err(spec(field, v, "must be < 1"));
        }
    }
    let outputs = (sim.duration / sim.output_dt).floor();
    if outputs > 1e6 {
        return Err(spec(
            "simulation.output_dt",
            sim.output_dt,
            format!("{outputs} output points (duration / output_dt): at most 10^6"),
        ));
    }
    let r = c.retained;
    if r == 0 || r > nm {
        return Err(spec(
            "controller.retained",
            r,
            format!("must be between 1 and the model's {nm} modes"),
        ));
    }
    if rigid.iter().any(|&k| k >= r) {
        return Err(spec(
            "controller.retained",
            r,
            format!(
                "the design must retain all {} rigid-body modes (a rigid mode left out drifts for ever)",
                rigid.len()
            ),
        ));
    }
    if c.actuators.is_empty() {
        return Err(spec(
            "controller.actuators",
            "[]",
            "give at least one GRID:DOF",
        ));
    }
    Ok(())
}

/// The initial modal state `[q; q̇]` of the disturbance.
fn initial_state(
    d: &DisturbanceSpec,
    st: &Structure,
    data: &ModalData,
) -> Result<Vec<f64>, ClosedLoopError> {
    let nm = st.frequencies.len();
    let mut x0 = vec![0.0; 2 * nm];
    match (&d.impulse, &d.mode) {
        (Some(imp), None) => {
            if !imp.value.is_finite() || imp.value == 0.0 {
                return Err(spec(
                    "disturbance.impulse.value",
                    imp.value,
                    "must be finite and non-zero",
                ));
            }
            let at = parse_at(&imp.at, "disturbance.impulse.at")?;
            for (k, x) in x0[nm..].iter_mut().enumerate() {
                *x = data.phi(k, at)? * imp.value;
            }
        }
        (None, Some(md)) => {
            if md.index >= nm || !md.amplitude.is_finite() || md.amplitude == 0.0 {
                return Err(spec(
                    "disturbance.mode",
                    format!("index {}, amplitude {}", md.index, md.amplitude),
                    format!("the index must be below {nm} and the amplitude finite and non-zero"),
                ));
            }
            let big = (0..st.model.nodes.len())
                .map(|i| {
                    (0..3)
                        .map(|a| st.shapes[(6 * i + a, md.index)].powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(0.0, f64::max);
            if !(big > 0.0) {
                return Err(spec(
                    "disturbance.mode.index",
                    md.index,
                    "the mode moves no grid point",
                ));
            }
            x0[md.index] = md.amplitude / big;
        }
        _ => {
            return Err(spec(
                "disturbance",
                "",
                "give exactly one of [disturbance.impulse] and [disturbance.mode]",
            ))
        }
    }
    Ok(x0)
}

/// The LQR on the first r modes: `Q = q_weight · blockdiag(diag(max(ωᵢ², ω_e²)), I)`,
/// `R = r_weight · I` (module doc). Returns the CARE outcome (the gain is its `k`, m × 2r).
fn design(
    c: &ControllerSpec,
    w: &[f64],
    damping: &[f64],
    bm: &Mat<f64>,
) -> Result<crate::control::CareOutcome, ClosedLoopError> {
    let r = c.retained;
    let m = bm.ncols();
    let we = w.iter().copied().find(|&x| x > 0.0).unwrap_or(1.0);
    let ar = crate::control::modal_open_loop(w, damping, 0, r);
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
    Ok(crate::control::care(
        ar.as_ref(),
        br.as_ref(),
        q.as_ref(),
        rr.as_ref(),
        None,
        &Default::default(),
    )?)
}

/// `x_{k+1} = e^{A Δt} x_k` from `x0` over `count` intervals of `dt`: the output times and
/// states.
fn propagate(
    a: &Mat<f64>,
    x0: &[f64],
    dt: f64,
    count: usize,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), ClosedLoopError> {
    let dim = x0.len();
    // the exact propagator of the LTI closed loop over one output interval, e^{A_cl Δt}
    // (nalgebra's scaling-and-squaring Padé approximant, Higham 2005), applied step by step
    let e = nalgebra::DMatrix::<f64>::from_fn(dim, dim, |i, j| a[(i, j)] * dt).exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(spec(
            "simulation.output_dt",
            dt,
            "the closed-loop propagator over one interval is not finite: reduce it",
        ));
    }
    let mut t_out = Vec::with_capacity(count + 1);
    let mut xs: Vec<Vec<f64>> = Vec::with_capacity(count + 1);
    let mut x = nalgebra::DVector::<f64>::from_column_slice(x0);
    for k in 0..=count {
        t_out.push(k as f64 * dt);
        xs.push(x.as_slice().to_vec());
        x = &e * &x;
    }
    if xs.iter().flatten().any(|v| !v.is_finite()) {
        return Err(ClosedLoopError::Overflow {
            what: "response",
            advice: "the loop is violently unstable".into(),
        });
    }
    Ok((t_out, xs))
}

/// The largest grid translation of each state, and the actuator forces `u = −F x`.
fn outputs(
    st: &Structure,
    feedback: &Mat<f64>,
    xs: &[Vec<f64>],
) -> Result<(Vec<f64>, Vec<Vec<f64>>), ClosedLoopError> {
    let nm = st.frequencies.len();
    let n = st.model.nodes.len();
    let (m, dim) = (feedback.nrows(), feedback.ncols());
    let trans: Vec<f64> = (0..n)
        .flat_map(|node| (0..3).map(move |ax| 6 * node + ax))
        .flat_map(|row| (0..nm).map(move |k| (row, k)))
        .map(|(row, k)| st.shapes[(row, k)])
        .collect();
    let mut displacement = Vec::with_capacity(xs.len());
    let mut forces = Vec::with_capacity(xs.len());
    for x in xs {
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
                .map(|j| -(0..dim).map(|k| feedback[(j, k)] * x[k]).sum::<f64>())
                .collect::<Vec<f64>>(),
        );
    }
    if displacement.iter().any(|v| !v.is_finite())
        || forces.iter().flatten().any(|v| !v.is_finite())
    {
        return Err(ClosedLoopError::Overflow {
            what: "response",
            advice: "displacements or forces beyond 1e308: the loop is violently unstable".into(),
        });
    }
    Ok((displacement, forces))
}

/// Peak, total and net impulse per actuator (trapezoidal on the output grid).
fn demands(actuators: &[String], t: &[f64], forces: &[Vec<f64>]) -> Vec<ActuatorDemand> {
    (0..actuators.len())
        .map(|j| {
            let (mut peak, mut tot, mut net) = (0.0_f64, 0.0, 0.0);
            for i in 0..forces.len() {
                peak = peak.max(forces[i][j].abs());
                if i > 0 {
                    let h = t[i] - t[i - 1];
                    tot += 0.5 * h * (forces[i][j].abs() + forces[i - 1][j].abs());
                    net += 0.5 * h * (forces[i][j] + forces[i - 1][j]);
                }
            }
            ActuatorDemand {
                actuator: actuators[j].clone(),
                peak,
                total_impulse: tot,
                net_impulse: net,
            }
        })
        .collect()
}

/// The damping ratio of a pole `re + i im`.
fn zeta(re: f64, im: f64) -> f64 {
    let mag = (re * re + im * im).sqrt();
    if mag > 0.0 {
        -re / mag
    } else {
        0.0
    }
}

/// Each residual mode's least damped closed-loop pole.
fn residual_modes(
    sp: &crate::control::SpilloverOutcome,
    r: usize,
    nm: usize,
    open: f64,
) -> Vec<ResidualMode> {
    (r..nm)
        .filter_map(|k| {
            sp.closed_loop
                .iter()
                .filter(|p| p.mode == k)
                .min_by(|a, b| {
                    zeta(a.eigenvalue.re, a.eigenvalue.im)
                        .total_cmp(&zeta(b.eigenvalue.re, b.eigenvalue.im))
                })
                .map(|p| ResidualMode {
                    mode: k,
                    open_loop_damping: open,
                    closed_loop: p.eigenvalue,
                    closed_loop_damping: zeta(p.eigenvalue.re, p.eigenvalue.im),
                })
        })
        .collect()
}

/// Runs a scenario on a structure.
///
/// # Errors
/// Bad controller, disturbance or simulation values ([`ClosedLoopError::Spec`], named), a design
/// that does not retain every rigid-body mode, an actuator the model lacks
/// ([`ClosedLoopError::GridDof`]), sensors that cannot see the retained modes, the CARE's
/// errors, an overflowing response ([`ClosedLoopError::Overflow`]).
pub fn run(sc: &ClosedLoopScenario, st: &Structure) -> Result<ClosedLoopOutcome, ClosedLoopError> {
    let c = &sc.controller;
    let sim = &sc.simulation;
    let nm = st.frequencies.len();
    let rigid_modes: Vec<usize> = (0..nm).filter(|&k| st.frequencies[k] == 0.0).collect();
    validate(sc, nm, &rigid_modes)?;
    let r = c.retained;
    let acts = c
        .actuators
        .iter()
        .map(|a| parse_at(a, "controller.actuators"))
        .collect::<Result<Vec<_>, _>>()?;
    let data = ModalData::new(
        st.model.ids.clone(),
        st.shapes.clone(),
        st.frequencies.clone(),
        vec![1.0; nm],
    )?;
    let bm = data.modal_input(&acts)?; // N × m
    let m = acts.len();
    let x0 = initial_state(&sc.disturbance, st, &data)?;
    let damping = vec![c.damping; nm];
    let w = &st.frequencies;
    let care = design(c, w, &damping, &bm)?;
    let modal_output = match c.sensing {
        Sensing::Collocated => Mat::<f64>::from_fn(m, nm, |i, k| bm[(k, i)]),
        Sensing::Ideal => Mat::<f64>::from_fn(r, nm, |i, k| f64::from(u8::from(i == k))),
    };
    let mm = crate::control::ModalModel {
        frequencies: w,
        damping: &damping,
        modal_input: bm.as_ref(),
        modal_output: modal_output.as_ref(),
    };
    let cl = crate::control::closed_loop_matrices(&mm, r, care.k.as_ref())?;
    let sp = crate::control::spillover(&mm, r, care.k.as_ref())?;
    if let Some(v) =
        cl.a.col_iter()
            .flat_map(|c| c.iter().copied())
            .find(|v| !v.is_finite())
    {
        return Err(ClosedLoopError::Overflow {
            what: "matrix",
            advice: format!("it holds the non-finite value {v}: scale the weights"),
        });
    }
    // an unstable loop (spillover) is simulated until it has grown by 10^6 only
    let unstable_stop = (sp.max_real_part > sp.tolerance)
        .then(|| (1e6_f64.ln() / sp.max_real_part).min(sim.duration));
    let end = unstable_stop.unwrap_or(sim.duration);
    // an unstable loop that grows by 10^6 within one output interval is stepped to the stop in
    // one interval of that length (a 16-mode loop growing e^50 in one 0.05 s step overflowed the
    // displacements otherwise)
    let dt = end.min(sim.output_dt);
    let count = ((end / dt).floor() as usize).max(1);
    let (t_out, states) = propagate(&cl.a, &x0, dt, count)?;
    let (displacement, forces) = outputs(st, &cl.feedback, &states)?;
    let (peak_i, peak) =
        displacement.iter().enumerate().fold(
            (0, 0.0_f64),
            |(bi, b), (i, &v)| if v > b { (i, v) } else { (bi, b) },
        );
    let band = sim.settle_band * peak;
    let settling_time = match displacement.iter().rposition(|&v| v > band) {
        _ if unstable_stop.is_some() => None,
        Some(i) if i + 1 < t_out.len() => Some(t_out[i + 1]),
        Some(_) => None,
        None => Some(0.0),
    };
    let demand = demands(&c.actuators, &t_out, &forces);
    let residual_modes = residual_modes(&sp, r, nm, c.damping);
    let destabilised = residual_modes
        .iter()
        .filter(|m| m.closed_loop.re > sp.tolerance)
        .map(|m| m.mode)
        .collect();
    let less_damped = residual_modes
        .iter()
        .filter(|m| m.closed_loop_damping < 0.99 * m.open_loop_damping)
        .map(|m| m.mode)
        .collect();
    Ok(ClosedLoopOutcome {
        modes: nm,
        retained: r,
        rigid: rigid_modes.len(),
        frequencies: w.clone(),
        actuators: c.actuators.clone(),
        sensing: c.sensing,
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
        t: t_out,
        displacement,
        forces,
        states,
    })
}
