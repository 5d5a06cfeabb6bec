//! The beam along the local vertical (NASA CR-169360 eqs 4.23–4.26), in the report's
//! nondimensional time τ = ω_c t.

use crate::ode::OdeSystem;

/// Eq 4.24 with the report's coefficients as parameters: pitch θ and the first two modal
/// amplitudes εₙ = Aₙ/l, the sun's incidence θ₁ = s·τ + θ₁(0) (eq 4.18 with θ small: s = 1;
/// the Earth's motion about the Sun, about 1°/day, makes s = 1 − ω_sun/ω_c, Fig. 4.14):
///
/// `θ″ + 3θ = c_θ ε₁ sin θ₁ cos θ₁`, `εₙ″ + ωₙ²εₙ = cₙ εₙ cos²θ₁` (n = 1, 2).
///
/// State `[θ, θ′, ε₁, ε₁′, ε₂, ε₂′]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalVerticalBeam {
    /// c_θ (the report: 3.6).
    pub pitch_coefficient: f64,
    /// ω₁, ω₂ (modal frequency / orbit rate).
    pub omega: [f64; 2],
    /// c₁, c₂ (the report: 3.001e-2, 1.563e-4).
    pub modal_coefficients: [f64; 2],
    /// Sun incidence θ₁ = `sun.0` · τ + `sun.1` (rate, phase; the report: (1, 0)).
    pub sun: (f64, f64),
}

impl LocalVerticalBeam {
    /// The report's eq 4.24 with ω₁ given and ω₂ = ω₁ (β₂/β₁)² (free-free beam).
    pub fn report(omega1: f64) -> Self {
        let r = (7.853_204_624_095_838f64 / 4.730_040_744_862_704).powi(2);
        LocalVerticalBeam {
            pitch_coefficient: 3.6,
            omega: [omega1, omega1 * r],
            modal_coefficients: [3.001e-2, 1.563e-4],
            sun: (1.0, 0.0),
        }
    }
}

impl OdeSystem for LocalVerticalBeam {
    fn dim(&self) -> usize {
        6
    }
    fn rhs(&mut self, tau: f64, y: &[f64], dy: &mut [f64]) {
        let (s, c) = (self.sun.0 * tau + self.sun.1).sin_cos();
        dy[0] = y[1];
        dy[1] = -3.0 * y[0] + self.pitch_coefficient * y[2] * s * c;
        for n in 0..2 {
            let (e, de) = (y[2 + 2 * n], y[3 + 2 * n]);
            dy[2 + 2 * n] = de;
            dy[3 + 2 * n] = -self.omega[n].powi(2) * e + self.modal_coefficients[n] * e * c * c;
        }
    }
}

/// Eq 4.26: `θ″ + 3θ = 2a cos(ω₁τ) sin 2τ` (the report's 2a = 1.8 ε₀), state `[θ, θ′]` — the
/// pitch equation with the first mode replaced by its free oscillation ε₀ cos ω₁τ; its closed
/// form is [`super::ForcedOscillator`] with [`super::eq_4_26_forcing`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eq426 {
    /// The coefficient 1.8 ε₀.
    pub amplitude: f64,
    /// ω₁.
    pub omega1: f64,
}

impl OdeSystem for Eq426 {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, tau: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -3.0 * y[0] + self.amplitude * (self.omega1 * tau).cos() * (2.0 * tau).sin();
    }
}
