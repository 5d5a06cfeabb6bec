//! Chapter IV §IV.4: the closed-form pitch response of eqs 4.26–4.27.

use std::collections::BTreeMap;

use super::{compare, data, golden_rows, Computed, Record, ReportError};
use crate::orbit::{
    eq_4_26_forcing, integrate, Eq426, ForcedOscillator, LocalVerticalBeam, Method, OdeOptions,
};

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

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "chapter4_orbit.csv";
    let kerr = |e: crate::orbit::OrbitError| ReportError::Kernel {
        what: "Chapter IV eq 4.27",
        message: e.to_string(),
    };
    let golden = golden_rows(FILE, data::CHAPTER4_ORBIT)?;
    let s = eq_4_27().map_err(kerr)?;
    let coef = |om: f64| {
        s.terms
            .iter()
            .find(|t| (t.0.abs() - om).abs() < 1e-12)
            // sin(−Ωτ) = −sin(Ωτ): report the coefficient of sin(|Ω|τ)
            .map(|t| t.1 * t.0.signum())
            .unwrap_or(f64::NAN)
    };
    let mut c = BTreeMap::new();
    c.insert("C4.eq427.sin_sqrt3".to_string(), Computed::num(s.c_sin));
    c.insert(
        "C4.eq427.cos_sqrt3".to_string(),
        Computed::num(s.c_cos).with_scale(1.0),
    );
    c.insert("C4.eq427.sin_12".to_string(), Computed::num(coef(12.0)));
    c.insert("C4.eq427.sin_8".to_string(), Computed::num(coef(8.0)));
    let (m, at) = s.max_abs(ORBITS * std::f64::consts::TAU).map_err(kerr)?;
    let (m1, _) = s.max_abs(std::f64::consts::TAU).map_err(kerr)?;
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
    // numerical: eq 4.26 by DOP853 (SciPy's tolerances) against the closed form, and the full
    // eq 4.24 (ε₁ from its own equation, with the parametric term) against eq 4.27
    let t_end = ORBITS * std::f64::consts::TAU;
    let grid: Vec<f64> = (0..=4000).map(|i| t_end * i as f64 / 4000.0).collect();
    let oerr = |e: crate::orbit::OdeError| ReportError::Kernel {
        what: "Chapter IV eq 4.24/4.26 integration",
        message: e.to_string(),
    };
    let opts = OdeOptions::tolerances(1e-10, 1e-12);
    let mut sys = Eq426 {
        amplitude: PITCH_COEFFICIENT * EPS0,
        omega1: OMEGA1,
    };
    let num = integrate(
        &mut sys,
        Method::Dop853,
        0.0,
        &[0.0, 0.0],
        t_end,
        &[],
        &opts,
    )
    .map_err(oerr)?;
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
        Method::Dop853,
        0.0,
        &[0.0, 0.0, EPS0, 0.0, 0.0, 0.0],
        t_end,
        &grid,
        &opts,
    )
    .map_err(oerr)?;
    let theta = full.component(0);
    let max_full = theta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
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
    compare(FILE, &golden, c)
}
