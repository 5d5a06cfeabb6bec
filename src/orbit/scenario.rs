//! Simulation scenarios: one run described as a serde record (model and its parameters, initial
//! conditions, duration, output rate, integrator, optional orbit altitude), every unknown field
//! refused by name and every value range-checked by name ([`Scenario::validate`]). The file
//! format (TOML) is read in the file-format layer.

use serde::{Deserialize, Serialize};

use super::dumbbell::{free_free_hinge_slopes, DumbbellBeam};
use super::vertical::{Eq426, LocalVerticalBeam};
use super::OrbitError;
use crate::ode::{integrate_observed, OdeError, OdeMethod, OdeOptions, OdeSystem, Stats};

/// A scenario file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A name for outputs.
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The model.
    pub model: ModelSpec,
    /// Initial state (zeros by default).
    #[serde(default)]
    pub initial: Initial,
    /// Duration, outputs, integrator.
    pub run: RunSpec,
    /// The circular orbit (to give physical time beside τ, and for the options below).
    #[serde(default)]
    pub orbit: Option<OrbitSpec>,
    /// The sun's incidence.
    #[serde(default)]
    pub sun: SunSpec,
}

/// The sun's incidence θ₁ in the orbit frame.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SunSpec {
    /// Include the Earth's motion about the Sun (about 1°/day; Fig. 4.14):
    /// θ₁ = (1 − ω_sun/ω_c) τ + θ₁(0), ω_sun = 2π per sidereal year. Needs `[orbit]`.
    #[serde(default)]
    pub annual_drift: bool,
    /// θ₁(0) in degrees (default 0).
    #[serde(default)]
    pub phase_deg: f64,
}

/// The Earth's mean motion about the Sun, rad/s (2π per sidereal year, 365.256363 days).
pub const OMEGA_SUN: f64 = std::f64::consts::TAU / (365.256_363 * 86_400.0);

/// The model, by `kind`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ModelSpec {
    /// Eq 4.24: the beam along the local vertical, pitch and two modes.
    LocalVertical {
        /// c_θ (default 3.6, the report's).
        #[serde(default = "default_pitch_coefficient")]
        pitch_coefficient: f64,
        /// ω₁ (modal frequency / orbit rate).
        omega1: f64,
        /// ω₂ (default ω₁ (β₂/β₁)², the free-free beam).
        #[serde(default)]
        omega2: Option<f64>,
        /// c₁, c₂ of the modal equations (default the report's 3.001e-2, 1.563e-4).
        #[serde(default = "default_modal_coefficients")]
        modal_coefficients: [f64; 2],
    },
    /// Eqs 4.28–4.30: the dumbbell-stabilised beam along the local horizontal.
    Dumbbell {
        /// ω₁.
        omega1: f64,
        /// ω₂ (default ω₁ (β₂/β₁)²).
        #[serde(default)]
        omega2: Option<f64>,
        /// k̄ = k/(J_y ω_c²) (required: the report does not print it).
        hinge_stiffness: f64,
        /// c̄ = c/(J_y ω_c) (required).
        hinge_damping: f64,
        /// c₁ = J_y/I_d (required).
        inertia_ratio: f64,
        /// j = J_y/(Mₙ l²) (default 1/12: uniform beam, Mₙ = m).
        #[serde(default = "default_beam_inertia")]
        beam_inertia: f64,
        /// Cₙ = dφₙ/dξ at the hinge (default: the free-free modes at ξ = ½, unit modal mass).
        #[serde(default)]
        slopes: Option<[f64; 2]>,
        /// c_θ (default 3.6).
        #[serde(default = "default_pitch_coefficient")]
        pitch_coefficient: f64,
        /// cₙ (default 3.001e-2, 1.563e-4).
        #[serde(default = "default_modal_coefficients")]
        modal_coefficients: [f64; 2],
        /// Exact gravity-gradient, frame-rotation and incidence terms for large pitch (Fig.
        /// 4.15; see [`DumbbellBeam`]); default false, the linear eqs 4.28–4.30.
        #[serde(default)]
        large_amplitude: bool,
    },
    /// Eq 4.26: the pitch equation with the first mode as a free oscillation ε₀ cos ω₁τ.
    #[serde(rename = "eq_4_26")]
    Eq426 {
        /// The coefficient c of c ε₀ cos(ω₁τ) sin 2τ (default 1.8, the report's).
        #[serde(default = "default_eq426_coefficient")]
        coefficient: f64,
        /// ε₀.
        eps0: f64,
        /// ω₁.
        omega1: f64,
    },
}

fn default_pitch_coefficient() -> f64 {
    3.6
}
fn default_modal_coefficients() -> [f64; 2] {
    [3.001e-2, 1.563e-4]
}
fn default_beam_inertia() -> f64 {
    1.0 / 12.0
}
fn default_eq426_coefficient() -> f64 {
    1.8
}

/// Initial conditions (radians, nondimensional modal amplitudes εₙ = Aₙ/l).
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// θ(0).
    #[serde(default)]
    pub theta: f64,
    /// θ′(0).
    #[serde(default)]
    pub dtheta: f64,
    /// εₙ(0) (local_vertical).
    #[serde(default)]
    pub eps: [f64; 2],
    /// εₙ′(0) (local_vertical).
    #[serde(default)]
    pub deps: [f64; 2],
    /// α(0) (dumbbell).
    #[serde(default)]
    pub alpha: f64,
    /// α′(0) (dumbbell).
    #[serde(default)]
    pub dalpha: f64,
}

/// The integrator.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum MethodSpec {
    /// DOP853.
    Dop853,
    /// Dormand–Prince 5(4).
    Dopri5,
    /// RK4 with `step`.
    Rk4,
}

/// Duration and output.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Duration in orbits (τ_end = 2π · orbits).
    pub orbits: f64,
    /// Output points per orbit (default 100).
    #[serde(default = "default_outputs")]
    pub outputs_per_orbit: usize,
    /// Integrator (default dop853).
    #[serde(default = "default_method")]
    pub method: MethodSpec,
    /// Relative tolerance (default 1e-10).
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance (default 1e-12).
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Fixed step in τ (RK4; optional for the others).
    #[serde(default)]
    pub step: Option<f64>,
}

fn default_outputs() -> usize {
    100
}
fn default_method() -> MethodSpec {
    MethodSpec::Dop853
}
fn default_rtol() -> f64 {
    1e-10
}
fn default_atol() -> f64 {
    1e-12
}

/// A circular orbit.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitSpec {
    /// Altitude above the equatorial radius (km).
    pub altitude_km: f64,
    /// The altitude at which the model's solar forcing coefficients hold (default:
    /// `altitude_km`, no rescaling). With r = ω_c(reference)/ω_c(altitude) the solar terms
    /// N/(Jω_c²) and Eₙ/(Mₙlω_c²) — c_θ and cₙ — scale by r²: the same solar pressure against a
    /// stronger or weaker gravity gradient (Fig. 4.16). The structure's nondimensional
    /// parameters (ωₙ, k̄, c̄, c₁) are taken as given for the actual orbit: rescaling them too
    /// would describe a different structure's frequencies relative to the orbit rate.
    #[serde(default)]
    pub reference_altitude_km: Option<f64>,
}

/// Largest number of output points (memory guard: 8 columns × 10⁷ doubles).
pub const MAX_OUTPUTS: f64 = 1e7;

fn range(field: &str, value: f64, ok: bool, why: &'static str) -> Result<(), OrbitError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(OrbitError::Scenario {
            field: field.to_string(),
            value,
            why,
        })
    }
}

/// `model.omega1` > 0 and, when given, `model.omega2` > 0.
fn check_frequencies(omega1: f64, omega2: Option<f64>) -> Result<(), OrbitError> {
    range("model.omega1", omega1, omega1 > 0.0, "must be > 0")?;
    if let Some(w) = omega2 {
        range("model.omega2", w, w > 0.0, "must be > 0")?;
    }
    Ok(())
}

/// Every `model.modal_coefficients[i]` finite.
fn check_modal_coefficients(c: &[f64; 2]) -> Result<(), OrbitError> {
    for (i, v) in c.iter().enumerate() {
        range(
            &format!("model.modal_coefficients[{i}]"),
            *v,
            true,
            "must be finite",
        )?;
    }
    Ok(())
}

/// The model's parameters, by kind: frequencies, coefficients and (dumbbell) hinge values.
fn check_model(model: &ModelSpec) -> Result<(), OrbitError> {
    match model {
        ModelSpec::LocalVertical {
            pitch_coefficient,
            omega1,
            omega2,
            modal_coefficients,
        } => {
            range(
                "model.pitch_coefficient",
                *pitch_coefficient,
                true,
                "must be finite",
            )?;
            check_frequencies(*omega1, *omega2)?;
            check_modal_coefficients(modal_coefficients)?;
        }
        ModelSpec::Dumbbell {
            omega1,
            omega2,
            hinge_stiffness,
            hinge_damping,
            inertia_ratio,
            beam_inertia,
            slopes,
            pitch_coefficient,
            modal_coefficients,
            large_amplitude: _,
        } => {
            check_frequencies(*omega1, *omega2)?;
            check_dumbbell_hinge(
                *hinge_stiffness,
                *hinge_damping,
                *inertia_ratio,
                *beam_inertia,
                slopes,
            )?;
            range(
                "model.pitch_coefficient",
                *pitch_coefficient,
                true,
                "must be finite",
            )?;
            check_modal_coefficients(modal_coefficients)?;
        }
        ModelSpec::Eq426 {
            coefficient,
            eps0,
            omega1,
        } => {
            range("model.coefficient", *coefficient, true, "must be finite")?;
            range(
                "model.eps0",
                *eps0,
                eps0.abs() <= 1.0,
                "must be in [-1, 1] (A/l)",
            )?;
            check_frequencies(*omega1, None)?;
        }
    }
    Ok(())
}

/// The dumbbell's hinge stiffness and damping, inertia ratio, beam inertia and hinge slopes.
fn check_dumbbell_hinge(
    hinge_stiffness: f64,
    hinge_damping: f64,
    inertia_ratio: f64,
    beam_inertia: f64,
    slopes: &Option<[f64; 2]>,
) -> Result<(), OrbitError> {
    range(
        "model.hinge_stiffness",
        hinge_stiffness,
        hinge_stiffness >= 0.0,
        "must be >= 0",
    )?;
    range(
        "model.hinge_damping",
        hinge_damping,
        hinge_damping >= 0.0,
        "must be >= 0",
    )?;
    range(
        "model.inertia_ratio",
        inertia_ratio,
        inertia_ratio > 0.0,
        "must be > 0",
    )?;
    range(
        "model.beam_inertia",
        beam_inertia,
        beam_inertia > 0.0,
        "must be > 0",
    )?;
    if let Some(sl) = slopes {
        for (i, v) in sl.iter().enumerate() {
            range(&format!("model.slopes[{i}]"), *v, true, "must be finite")?;
        }
    }
    Ok(())
}

/// The initial angles within ±π, the modal amplitudes within ±1, the rates finite.
fn check_initial(i: &Initial) -> Result<(), OrbitError> {
    range(
        "initial.alpha",
        i.alpha,
        i.alpha.abs() <= std::f64::consts::PI,
        "must be in [-pi, pi] rad",
    )?;
    range("initial.dalpha", i.dalpha, true, "must be finite")?;
    range(
        "initial.theta",
        i.theta,
        i.theta.abs() <= std::f64::consts::PI,
        "must be in [-pi, pi] rad",
    )?;
    range("initial.dtheta", i.dtheta, true, "must be finite")?;
    for k in 0..2 {
        range(
            &format!("initial.eps[{k}]"),
            i.eps[k],
            i.eps[k].abs() <= 1.0,
            "must be in [-1, 1] (A/l)",
        )?;
        range(
            &format!("initial.deps[{k}]"),
            i.deps[k],
            true,
            "must be finite",
        )?;
    }
    Ok(())
}

/// The run's duration, output count, tolerances and (RK4: required) step.
fn check_run(r: &RunSpec) -> Result<(), OrbitError> {
    range(
        "run.orbits",
        r.orbits,
        r.orbits > 0.0 && r.orbits <= 1e5,
        "must be in (0, 1e5]",
    )?;
    range(
        "run.outputs_per_orbit",
        r.outputs_per_orbit as f64,
        r.outputs_per_orbit >= 1 && (r.outputs_per_orbit as f64) * r.orbits <= MAX_OUTPUTS,
        "must be >= 1, with at most 1e7 outputs in all",
    )?;
    range(
        "run.rtol",
        r.rtol,
        r.rtol >= 1e-15 && r.rtol < 1.0,
        "must be in [1e-15, 1)",
    )?;
    range(
        "run.atol",
        r.atol,
        r.atol > 0.0 && r.atol < 1.0,
        "must be in (0, 1)",
    )?;
    match (r.method, r.step) {
        (MethodSpec::Rk4, None) => {
            return Err(OrbitError::Scenario {
                field: "run.step".into(),
                value: f64::NAN,
                why: "RK4 needs a fixed step",
            })
        }
        (_, Some(h)) => range(
            "run.step",
            h,
            h > 0.0 && h <= 1.0,
            "must be in (0, 1] (tau)",
        )?,
        _ => {}
    }
    Ok(())
}

impl Scenario {
    /// The same run without the solar forcing: every solar coefficient of the model (c_θ, cₙ,
    /// or eq 4.26's coefficient) set to zero — the report's solid lines beside its dashed ones.
    pub fn without_solar(&self) -> Scenario {
        let mut s = self.clone();
        match &mut s.model {
            ModelSpec::LocalVertical {
                pitch_coefficient,
                modal_coefficients,
                ..
            }
            | ModelSpec::Dumbbell {
                pitch_coefficient,
                modal_coefficients,
                ..
            } => {
                *pitch_coefficient = 0.0;
                *modal_coefficients = [0.0, 0.0];
            }
            ModelSpec::Eq426 { coefficient, .. } => *coefficient = 0.0,
        }
        s
    }

    /// Checks every value of the scenario against its range.
    ///
    /// # Errors
    /// [`OrbitError::Scenario`] naming the dotted field and the rule.
    pub fn validate(&self) -> Result<(), OrbitError> {
        check_model(&self.model)?;
        check_initial(&self.initial)?;
        check_run(&self.run)?;
        if let Some(o) = &self.orbit {
            range(
                "orbit.altitude_km",
                o.altitude_km,
                o.altitude_km >= 0.0 && o.altitude_km <= 1e6,
                "must be in [0, 1e6] km",
            )?;
        }
        Ok(())
    }

    /// Column names of the state, in order.
    pub fn columns(&self) -> Vec<&'static str> {
        match self.model {
            ModelSpec::LocalVertical { .. } => {
                vec!["theta", "dtheta", "eps1", "deps1", "eps2", "deps2"]
            }
            ModelSpec::Dumbbell { .. } => {
                vec![
                    "theta", "dtheta", "alpha", "dalpha", "eps1", "deps1", "eps2", "deps2",
                ]
            }
            ModelSpec::Eq426 { .. } => vec!["theta", "dtheta"],
        }
    }

    /// Runs the scenario; `progress(τ, τ_end)` is called after every accepted step.
    ///
    /// # Errors
    /// [`OrbitError::Ode`].
    pub fn run(&self, progress: &mut dyn FnMut(f64, f64)) -> Result<SimulationOutcome, OrbitError> {
        let tau_end = std::f64::consts::TAU * self.run.orbits;
        let n_out = (self.run.outputs_per_orbit as f64 * self.run.orbits)
            .round()
            .max(1.0) as usize;
        let t_eval: Vec<f64> = (0..=n_out)
            .map(|k| tau_end * k as f64 / n_out as f64)
            .collect();
        let method = match self.run.method {
            MethodSpec::Dop853 => OdeMethod::Dop853,
            MethodSpec::Dopri5 => OdeMethod::Dopri5,
            MethodSpec::Rk4 => OdeMethod::Rk4,
        };
        let mut opts = OdeOptions::tolerances(self.run.rtol, self.run.atol);
        opts.step = self.run.step;
        let i = &self.initial;
        let rate = |h_km: f64, field: &str| {
            crate::solar::orbit_rate(h_km * 1e3).map_err(|_| OrbitError::Scenario {
                field: field.to_string(),
                value: h_km,
                why: "must be a finite altitude >= 0",
            })
        };
        let omega_c = match &self.orbit {
            Some(o) => Some(rate(o.altitude_km, "orbit.altitude_km")?),
            None => None,
        };
        // r = ω_c(reference) / ω_c
        let r = match (&self.orbit, omega_c) {
            (Some(o), Some(wc)) => match o.reference_altitude_km {
                Some(h) => rate(h, "orbit.reference_altitude_km")? / wc,
                None => 1.0,
            },
            _ => 1.0,
        };
        let sun = (
            match omega_c {
                Some(wc) if self.sun.annual_drift => 1.0 - OMEGA_SUN / wc,
                _ => 1.0,
            },
            self.sun.phase_deg.to_radians(),
        );
        let mut obs = |t: f64| progress(t, tau_end);
        let t0 = std::time::Instant::now();
        let traj = match self.model {
            ModelSpec::LocalVertical {
                pitch_coefficient,
                omega1,
                omega2,
                modal_coefficients,
            } => {
                let mut sys = LocalVerticalBeam::report(omega1);
                sys.pitch_coefficient = pitch_coefficient * r * r;
                if let Some(w) = omega2 {
                    sys.omega[1] = w;
                }
                sys.modal_coefficients =
                    [modal_coefficients[0] * r * r, modal_coefficients[1] * r * r];
                sys.sun = sun;
                let y0 = [i.theta, i.dtheta, i.eps[0], i.deps[0], i.eps[1], i.deps[1]];
                run_system(&mut sys, method, &y0, tau_end, &t_eval, &opts, &mut obs)?
            }
            ModelSpec::Dumbbell {
                omega1,
                omega2,
                hinge_stiffness,
                hinge_damping,
                inertia_ratio,
                beam_inertia,
                slopes,
                pitch_coefficient,
                modal_coefficients,
                large_amplitude,
            } => {
                let slopes = match slopes {
                    Some(s) => s,
                    None => free_free_hinge_slopes().map_err(|_| OrbitError::Scenario {
                        field: "model.slopes".into(),
                        value: f64::NAN,
                        why: "the free-free modes could not be evaluated",
                    })?,
                };
                let w2 = omega2.unwrap_or(LocalVerticalBeam::report(omega1).omega[1]);
                let mut sys = DumbbellBeam {
                    hinge_stiffness,
                    hinge_damping,
                    inertia_ratio,
                    beam_inertia,
                    slopes,
                    omega: [omega1, w2],
                    pitch_coefficient: pitch_coefficient * r * r,
                    modal_coefficients: [
                        modal_coefficients[0] * r * r,
                        modal_coefficients[1] * r * r,
                    ],
                    sun,
                    large_amplitude,
                };
                let y0 = [
                    i.theta, i.dtheta, i.alpha, i.dalpha, i.eps[0], i.deps[0], i.eps[1], i.deps[1],
                ];
                run_system(&mut sys, method, &y0, tau_end, &t_eval, &opts, &mut obs)?
            }
            ModelSpec::Eq426 {
                coefficient,
                eps0,
                omega1,
            } => {
                let mut sys = Eq426 {
                    amplitude: coefficient * eps0 * r * r,
                    omega1,
                };
                run_system(
                    &mut sys,
                    method,
                    &[i.theta, i.dtheta],
                    tau_end,
                    &t_eval,
                    &opts,
                    &mut obs,
                )?
            }
        };
        let wall_ms = t0.elapsed().as_secs_f64() * 1e3;
        Ok(SimulationOutcome {
            columns: self.columns(),
            tau: traj.t.clone(),
            states: traj.y.clone(),
            stats: traj.stats,
            omega_c,
            wall_ms,
        })
    }
}

fn run_system<S: OdeSystem>(
    sys: &mut S,
    method: OdeMethod,
    y0: &[f64],
    tau_end: f64,
    t_eval: &[f64],
    opts: &OdeOptions,
    obs: &mut dyn FnMut(f64),
) -> Result<crate::ode::OdeOutcome, OdeError> {
    integrate_observed(
        sys,
        0.0,
        y0,
        tau_end,
        t_eval,
        &opts.clone().with_method(method),
        obs,
    )
}

/// The result of a scenario.
#[derive(Clone, Debug, Serialize)]
pub struct SimulationOutcome {
    /// State columns.
    pub columns: Vec<&'static str>,
    /// Output times τ.
    pub tau: Vec<f64>,
    /// States, row-major.
    pub states: Vec<f64>,
    /// Counters.
    pub stats: Stats,
    /// Orbit rate (rad/s) when the scenario gives an altitude.
    pub omega_c: Option<f64>,
    /// Wall time of the integration, ms.
    pub wall_ms: f64,
}

impl SimulationOutcome {
    /// Component k over the outputs.
    pub fn column(&self, k: usize) -> Vec<f64> {
        let d = self.columns.len();
        (0..self.tau.len())
            .map(|i| self.states[i * d + k])
            .collect()
    }
    /// max |column k|.
    pub fn max_abs(&self, k: usize) -> f64 {
        self.column(k).iter().fold(0.0, |m, x| m.max(x.abs()))
    }
}
