//! Chapter IV §IV.4: the closed-form pitch response of eqs 4.26–4.27.

use std::collections::BTreeMap;

use super::{compare, golden_rows, witness, Computed, Record, ReportError, Witness};
use crate::data::golden;
use crate::data::scenarios;
use crate::ode::{integrate, OdeMethod, OdeOptions};
use crate::orbit::{
    eq_4_26_forcing, free_free_hinge_slopes, DumbbellBeam, Eq426, ForcedOscillator,
    LocalVerticalBeam,
};

/// The hinge and dumbbell parameters of eqs 4.28–4.30 are in the report's Ref. 2 (Bainum &
/// Kumar 1980), not in the report: these are assumptions, chosen for a statically stable
/// configuration (the 2 × 2 rigid stiffness [[k̄ − 3, −k̄], [−k̄, k̄ + 3/c₁]] is positive definite
/// for k̄ > 3/(1 − c₁) = 6) with moderate hinge damping. Rows built on them are qualitative.
pub const ASSUMED_HINGE_STIFFNESS: f64 = 10.0;
/// c̄ (assumption).
pub const ASSUMED_HINGE_DAMPING: f64 = 1.0;
/// c₁ = J_y/I_d (assumption).
pub const ASSUMED_INERTIA_RATIO: f64 = 0.5;
/// ε₁(0) for "initial tip deflections of 0.01 l in the first mode": the report's §IV.4 pairs
/// the same words (its N_m and Eₙ at δ₀ = 0.01 l) with ε₁(0) = 0.1 in eq 4.27, so 0.1 is taken
/// here too (the normalisation of its shapes is not stated).
pub const DUMBBELL_EPS1: f64 = 0.1;

/// Geosynchronous altitude (km): the report's synchronous orbit.
pub const GEO_ALTITUDE_KM: f64 = 35_786.0;
/// 250 nautical miles (Fig. 4.16), km.
pub const LOW_ORBIT_KM: f64 = 250.0 * 1.852;

/// The dumbbell model with the assumed parameters and the report's forcing coefficients.
///
/// # Errors
/// The beam kernel's, never for modes 1 and 2.
pub fn assumed_dumbbell(omega1: f64) -> Result<DumbbellBeam, crate::beam::BeamError> {
    Ok(DumbbellBeam {
        hinge_stiffness: ASSUMED_HINGE_STIFFNESS,
        hinge_damping: ASSUMED_HINGE_DAMPING,
        inertia_ratio: ASSUMED_INERTIA_RATIO,
        beam_inertia: 1.0 / 12.0,
        slopes: free_free_hinge_slopes()?,
        omega: LocalVerticalBeam::report(omega1).omega,
        pitch_coefficient: 3.6,
        modal_coefficients: [3.001e-2, 1.563e-4],
        sun: (1.0, 0.0),
        large_amplitude: false,
    })
}

/// The report's eq 4.24 pitch coefficient (3.6 ε₁ sin θ₁ cos θ₁ = 1.8 ε₁ sin 2θ₁).
pub const PITCH_COEFFICIENT: f64 = 1.8;
/// ε₀ = ε₁(0) of eq 4.27.
pub const EPS0: f64 = 0.1;
/// ω₁ of eq 4.27.
pub const OMEGA1: f64 = 10.0;
/// Orbits over which the maximum pitch amplitude is taken.
pub const ORBITS: f64 = 20.0;

/// The closed form of eq 4.26 with θ(0) = θ′(0) = 0.
///
/// # Errors
/// Never for the report's constants (the kernel validates them).
pub fn eq_4_27() -> Result<ForcedOscillator, crate::orbit::OrbitError> {
    ForcedOscillator::new(
        3.0,
        &eq_4_26_forcing(PITCH_COEFFICIENT, EPS0, OMEGA1),
        0.0,
        0.0,
    )
}

/// The golden rows' computed values, by id.
type Rows = BTreeMap<String, Computed>;

/// A closed-form (eq 4.27) kernel error.
fn eq427_err(e: crate::orbit::OrbitError) -> ReportError {
    ReportError::Kernel {
        what: "Chapter IV eq 4.27",
        message: e.to_string(),
    }
}

/// An integration error of eqs 4.24/4.26 or the dumbbell model.
fn ode_err(e: crate::ode::OdeError) -> ReportError {
    ReportError::Kernel {
        what: "Chapter IV eq 4.24/4.26 integration",
        message: e.to_string(),
    }
}

/// An orbit-rate error.
fn solar_err(e: crate::solar::SolarError) -> ReportError {
    ReportError::Kernel {
        what: "Chapter IV orbit rates",
        message: e.to_string(),
    }
}

/// A shipped scenario, parsed.
fn scenario(text: &str) -> Result<crate::orbit::scenario::Scenario, ReportError> {
    crate::io::parse_orbit_scenario(text, "shipped scenario").map_err(|e| ReportError::Kernel {
        what: "Chapter IV dumbbell scenarios",
        message: e.to_string(),
    })
}

/// Runs a scenario without progress reports.
fn simulate(
    sc: &crate::orbit::scenario::Scenario,
) -> Result<crate::orbit::scenario::SimulationOutcome, ReportError> {
    sc.run(&mut |_, _| {}).map_err(|e| ReportError::Kernel {
        what: "Chapter IV dumbbell scenarios",
        message: e.to_string(),
    })
}

/// The output grid over [`ORBITS`] orbits and the tolerances the numerical runs share.
struct Grid {
    t_end: f64,
    grid: Vec<f64>,
    opts: OdeOptions,
}

impl Grid {
    /// 4001 points over [`ORBITS`] orbits; SciPy's tolerances.
    fn new() -> Self {
        let t_end = ORBITS * std::f64::consts::TAU;
        let grid: Vec<f64> = (0..=4000).map(|i| t_end * i as f64 / 4000.0).collect();
        let opts = OdeOptions::tolerances(1e-10, 1e-12);
        Grid { t_end, grid, opts }
    }
}

/// The closed form's coefficients, its largest pitch over [`ORBITS`] orbits and its bound.
fn eq427_rows(c: &mut Rows, s: &ForcedOscillator) -> Result<(), ReportError> {
    let coef = |om: f64| {
        s.terms
            .iter()
            .find(|t| (t.0.abs() - om).abs() < 1e-12)
            // sin(−Ωτ) = −sin(Ωτ): report the coefficient of sin(|Ω|τ)
            .map(|t| t.1 * t.0.signum())
            .unwrap_or(f64::NAN)
    };
    // the witness: eq 4.26 solved by undetermined coefficients, forcing 0.9 ε₀ {sin 12τ +
    // sin(−8τ)}; eq 4.27's printed coefficients read as the solution with the opposite sign
    let f = 0.5 * PITCH_COEFFICIENT * EPS0;
    let (p, q) = (2.0 + OMEGA1, 2.0 - OMEGA1);
    let (b, a) = witness::forced_oscillator(&[(f, p), (f, q)]);
    // the printed general solution, '+ 0.9ε₀/(3 − p²) sin pτ − 0.9ε₀/(3 − q²) sin qτ', with the
    // initial conditions
    let (b_printed, _) = witness::forced_oscillator(&[(f, p), (-f, q)]);
    let flip = |name: &'static str, w: f64| Witness::num(name, w).reading(-w);
    c.insert(
        "C4.eq427.sin_sqrt3".to_string(),
        Computed::num(s.c_sin)
            .with_witness(flip("undetermined_coefficients", b))
            .with_note(format!(
                "the printed general solution's signs with theta(0) = theta'(0) = 0 give {b_printed:.6} sin(sqrt(3) tau)"
            )),
    );
    c.insert("C4.eq427.cos_sqrt3".to_string(), Computed::num(s.c_cos));
    c.insert(
        "C4.eq427.sin_12".to_string(),
        Computed::num(coef(12.0)).with_witness(flip("undetermined_coefficients", a[0])),
    );
    // sin(qτ) = −sin(8τ)
    c.insert(
        "C4.eq427.sin_8".to_string(),
        Computed::num(coef(8.0)).with_witness(flip("undetermined_coefficients", -a[1])),
    );
    let (m, at) = s
        .max_abs(ORBITS * std::f64::consts::TAU)
        .map_err(eq427_err)?;
    let (m1, _) = s.max_abs(std::f64::consts::TAU).map_err(eq427_err)?;
    c.insert(
        "C4.eq427.max_pitch_deg".to_string(),
        Computed::num(m.to_degrees()).with_note(format!(
            "at tau = {at:.4} (orbit {:.2}); first orbit {:.4} deg",
            at / std::f64::consts::TAU,
            m1.to_degrees()
        )),
    );
    c.insert(
        "C4.eq427.bound_deg".to_string(),
        Computed::num(s.amplitude_bound().to_degrees()),
    );
    Ok(())
}

/// Eq 4.26's DOP853 error against the closed form, and Fig. 4.11's rows (the full eq 4.24).
fn numerical_rows(c: &mut Rows, s: &ForcedOscillator, g: &Grid) -> Result<(), ReportError> {
    let (t_end, grid, opts) = (g.t_end, &g.grid, &g.opts);
    let mut sys = Eq426 {
        amplitude: PITCH_COEFFICIENT * EPS0,
        omega1: OMEGA1,
    };
    let num = integrate(
        &mut sys,
        0.0,
        &[0.0, 0.0],
        t_end,
        &[],
        &opts.clone().with_method(OdeMethod::Dop853),
    )
    .map_err(ode_err)?;
    let err = (0..num.t.len())
        .map(|i| (num.state(i)[0] - s.theta(num.t[i])).abs())
        .fold(0.0, f64::max);
    c.insert(
        "C4.eq426.dop853_max_error".to_string(),
        Computed::num(err).with_note(format!(
            "{} evaluations, {} steps ({} rejected); SciPy solve_ivp DOP853 on the same problem: 40022 evaluations, 2910 steps, 1.0e-12 (benches/peers/orbit_peers.py)",
            num.stats.rhs_evaluations, num.stats.steps, num.stats.rejected
        )),
    );
    let mut beam = LocalVerticalBeam::report(OMEGA1);
    let full = integrate(
        &mut beam,
        0.0,
        &[0.0, 0.0, EPS0, 0.0, 0.0, 0.0],
        t_end,
        grid,
        &opts.clone().with_method(OdeMethod::Dop853),
    )
    .map_err(ode_err)?;
    let theta = full.component(0);
    let max_full = full.max_abs(0);
    let one_orbit = grid.len() / ORBITS as usize;
    let diff = |upto: usize| {
        (0..upto)
            .map(|i| (theta[i] - s.theta(grid[i])).abs())
            .fold(0.0, f64::max)
            / s.amplitude_bound()
    };
    c.insert(
        "C4.fig411.max_pitch_deg".to_string(),
        Computed::num(max_full.to_degrees()).with_note("4001 output points".to_string()),
    );
    c.insert(
        "C4.fig411.vs_eq427_first_orbit".to_string(),
        Computed::num(diff(one_orbit + 1)),
    );
    c.insert(
        "C4.fig411.vs_eq427_20_orbits".to_string(),
        Computed::num(diff(grid.len())),
    );
    Ok(())
}

/// Figs 4.12–4.13 and the C₂ = 0 run; returns Fig. 4.12's largest pitch and the note naming
/// the assumed parameters.
fn dumbbell_rows(c: &mut Rows, g: &Grid) -> Result<(f64, String), ReportError> {
    let berr = |e: crate::beam::BeamError| ReportError::Kernel {
        what: "Chapter IV dumbbell model",
        message: e.to_string(),
    };
    let y0 = [0.0, 0.0, 0.0, 0.0, DUMBBELL_EPS1, 0.0, 0.0, 0.0];
    let mut peaks = Vec::new();
    for text in [scenarios::FIG4_12, scenarios::FIG4_13] {
        let sim = simulate(&scenario(text)?)?;
        peaks.push((sim.max_abs(0), sim.max_abs(6)));
    }
    let mut cut = assumed_dumbbell(10.0).map_err(berr)?;
    cut.slopes[1] = 0.0;
    let tr = integrate(
        &mut cut,
        0.0,
        &y0,
        g.t_end,
        &g.grid,
        &g.opts.clone().with_method(OdeMethod::Dop853),
    )
    .map_err(ode_err)?;
    let e2_cut = tr.max_abs(6);
    let assumed = format!(
        "assumed k = {ASSUMED_HINGE_STIFFNESS}, c = {ASSUMED_HINGE_DAMPING}, c1 = {ASSUMED_INERTIA_RATIO}, eps1(0) = {DUMBBELL_EPS1}"
    );
    c.insert(
        "C4.fig412.max_pitch_deg".to_string(),
        Computed::num(peaks[0].0.to_degrees()).with_note(assumed.clone()),
    );
    c.insert(
        "C4.fig413.max_pitch_deg".to_string(),
        Computed::num(peaks[1].0.to_degrees()).with_note(assumed.clone()),
    );
    c.insert(
        "C4.fig412.max_eps2".to_string(),
        Computed::num(peaks[0].1).with_note(assumed.clone()),
    );
    c.insert(
        "C4.fig413.pitch_ratio".to_string(),
        Computed::num(peaks[0].0 / peaks[1].0),
    );
    c.insert(
        "C4.fig412.eps2_via_dumbbell".to_string(),
        Computed::text(if e2_cut == 0.0 && peaks[0].1 > 0.0 {
            "yes"
        } else {
            "no"
        })
        .with_note(format!(
            "max |eps2| {:.2e} coupled, {e2_cut:.1e} with C2 = 0",
            peaks[0].1
        )),
    );
    Ok((peaks[0].0, assumed))
}

/// Fig. 4.14's rows; returns the GEO orbit rate.
fn fig414_rows(c: &mut Rows) -> Result<f64, ReportError> {
    let wc_geo = crate::solar::orbit_rate(GEO_ALTITUDE_KM * 1e3).map_err(solar_err)?;
    let drift_sc = scenario(scenarios::FIG4_14)?;
    let mut fixed_sc = drift_sc.clone();
    fixed_sc.sun.annual_drift = false;
    let (fixed, drifting) = (
        simulate(&fixed_sc)?.column(0),
        simulate(&drift_sc)?.column(0),
    );
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let dmax = fixed
        .iter()
        .zip(&drifting)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    c.insert(
        "C4.fig414.max_difference".to_string(),
        Computed::num(dmax / amax(&fixed)).with_note(format!(
            "sun rate 1 - omega_sun/omega_c = {:.6} ({:.4} deg/day at GEO)",
            1.0 - crate::orbit::scenario::OMEGA_SUN / wc_geo,
            crate::orbit::scenario::OMEGA_SUN.to_degrees() * 86_400.0
        )),
    );
    c.insert(
        "C4.fig414.amplitude_change".to_string(),
        Computed::num((amax(&drifting) - amax(&fixed)) / amax(&fixed)),
    );
    Ok(wc_geo)
}

/// Fig. 4.16's rows, against Fig. 4.12's largest pitch `geo_peak`.
fn fig416_rows(c: &mut Rows, wc_geo: f64, geo_peak: f64, assumed: &str) -> Result<(), ReportError> {
    let wc_leo = crate::solar::orbit_rate(LOW_ORBIT_KM * 1e3).map_err(solar_err)?;
    let r2 = (wc_geo / wc_leo).powi(2);
    let leo_max = simulate(&scenario(scenarios::FIG4_16)?)?.max_abs(0);
    c.insert(
        "C4.fig416.max_pitch_deg".to_string(),
        Computed::num(leo_max.to_degrees()).with_note(format!(
            "{assumed}; forcing scaled by (omega_GEO/omega_c)^2 = {r2:.4e}"
        )),
    );
    c.insert(
        "C4.fig416.ratio_to_geo".to_string(),
        Computed::num(leo_max / geo_peak),
    );
    Ok(())
}

/// Fig. 4.15: the large-amplitude equations from eps1(0) = eps2(0) = 0.005, with and without
/// the solar forcing, and the linear equations on the same run.
fn fig415_rows(c: &mut Rows, assumed: &str) -> Result<(), ReportError> {
    let sc15 = scenario(scenarios::FIG4_15)?;
    let with15 = simulate(&sc15)?.max_abs(0);
    let without15 = simulate(&sc15.without_solar())?.max_abs(0);
    let mut linear15 = sc15.without_solar();
    if let crate::orbit::scenario::ModelSpec::Dumbbell {
        large_amplitude, ..
    } = &mut linear15.model
    {
        *large_amplitude = false;
    }
    let lin15 = simulate(&linear15)?.max_abs(0);
    let note15 = format!("{assumed} (here eps1(0) = eps2(0) = 0.005); large-amplitude equations");
    c.insert(
        "C4.fig415.max_pitch_no_solar_deg".to_string(),
        Computed::num(without15.to_degrees()).with_note(note15.clone()),
    );
    c.insert(
        "C4.fig415.max_pitch_solar_deg".to_string(),
        Computed::num(with15.to_degrees()).with_note(note15.clone()),
    );
    c.insert(
        "C4.fig415.solar_difference_deg".to_string(),
        Computed::num((without15 - with15).to_degrees()).with_note(note15),
    );
    c.insert(
        "C4.fig415.linear_no_solar_deg".to_string(),
        Computed::num(lin15.to_degrees()),
    );
    Ok(())
}

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "chapter4_orbit.csv";
    let golden = golden_rows(FILE, golden::CHAPTER4_ORBIT)?;
    let s = eq_4_27().map_err(eq427_err)?;
    let mut c = BTreeMap::new();
    eq427_rows(&mut c, &s)?;
    // numerical: eq 4.26 by DOP853 (SciPy's tolerances) against the closed form, and the full
    // eq 4.24 (ε₁ from its own equation, with the parametric term) against eq 4.27
    let g = Grid::new();
    numerical_rows(&mut c, &s, &g)?;
    // Figs 4.12–4.13: the dumbbell-stabilised beam, assumed hinge parameters (qualitative); the
    // shipped scenarios behind Figs 4.12–4.16 are the single source of these runs' parameters
    let (geo_peak, assumed) = dumbbell_rows(&mut c, &g)?;
    // Fig. 4.14: 30 orbits with and without the annual drift of the incidence (GEO)
    let wc_geo = fig414_rows(&mut c)?;
    // Fig. 4.16: 250 n.mi. (463 km): the solar forcing scaled by (omega_GEO/omega_LEO)^2
    fig416_rows(&mut c, wc_geo, geo_peak, &assumed)?;
    fig415_rows(&mut c, &assumed)?;
    compare(FILE, &golden, c)
}
