//! Chapter IV §IV.4: the closed-form pitch response of eqs 4.26–4.27.

use std::collections::BTreeMap;

use super::{compare, data, golden_rows, Computed, Record, ReportError};
use crate::orbit::{eq_4_26_forcing, ForcedOscillator};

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
    ForcedOscillator::new(3.0, &eq_4_26_forcing(PITCH_COEFFICIENT, EPS0, OMEGA1), 0.0, 0.0)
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
    let (m, at) = s
        .max_abs(ORBITS * std::f64::consts::TAU)
        .map_err(kerr)?;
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
    compare(FILE, &golden, c)
}
