//! The undamped oscillator under sinusoidal forcing in closed form: the pitch equation of the
//! beam along the local vertical once the modes are replaced by their free oscillations
//! (eqs 4.25–4.27).

use serde::Serialize;

use super::{check, OrbitError};

/// One forcing term `a · sin(Ω τ)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sinusoid {
    /// Amplitude a.
    pub amplitude: f64,
    /// Frequency Ω (rad per unit τ; any sign).
    pub frequency: f64,
}

/// The forcing of eq 4.26, `θ'' + 3θ = c ε₀ cos(ω₁τ) sin 2τ = (c ε₀/2){sin(2 + ω₁)τ + sin(2 − ω₁)τ}`,
/// with the report's pitch coefficient `c` (3.6/2 = 1.8 from eq 4.24's `3.6 ε₁ sin θ₁ cos θ₁`
/// with θ₁ = τ).
pub fn eq_4_26_forcing(coefficient: f64, eps0: f64, omega1: f64) -> [Sinusoid; 2] {
    let a = 0.5 * coefficient * eps0;
    [
        Sinusoid {
            amplitude: a,
            frequency: 2.0 + omega1,
        },
        Sinusoid {
            amplitude: a,
            frequency: 2.0 - omega1,
        },
    ]
}

/// The solution of `θ'' + ω₀²θ = Σ aₖ sin Ωₖτ`, `θ(0) = θ₀`, `θ'(0) = θ̇₀`:
/// `θ = C sin ω₀τ + D cos ω₀τ + Σ Pₖ(τ)` with `Pₖ = aₖ/(ω₀² − Ωₖ²) · sin Ωₖτ`, or at resonance
/// (|Ωₖ| = ω₀) `Pₖ = −aₖ τ cos(Ωₖτ)/(2Ωₖ)`, and C, D from the initial conditions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForcedOscillator {
    /// ω₀ > 0.
    pub omega0: f64,
    /// Coefficient C of `sin ω₀τ`.
    pub c_sin: f64,
    /// Coefficient D of `cos ω₀τ`.
    pub c_cos: f64,
    /// Per forcing term: (Ω, coefficient of `sin Ωτ`, resonant). At resonance the coefficient
    /// is that of `τ cos Ωτ`.
    pub terms: Vec<(f64, f64, bool)>,
}

impl ForcedOscillator {
    /// Solves for the given stiffness ω₀² > 0, forcing and initial state.
    ///
    /// # Numerical behaviour
    /// A term within relative 1e-12 of resonance is treated as resonant (the non-resonant
    /// coefficient would be above 10¹² aₖ/ω₀²).
    ///
    /// # Errors
    /// [`OrbitError::BadParameter`] for ω₀² ≤ 0 or anything non-finite.
    pub fn new(
        omega0_sq: f64,
        forcing: &[Sinusoid],
        theta0: f64,
        dtheta0: f64,
    ) -> Result<Self, OrbitError> {
        check(
            "omega0^2",
            omega0_sq,
            omega0_sq > 0.0,
            "the stiffness must be positive",
        )?;
        check("theta(0)", theta0, true, "must be finite")?;
        check("theta'(0)", dtheta0, true, "must be finite")?;
        let w0 = omega0_sq.sqrt();
        let mut terms = Vec::with_capacity(forcing.len());
        // every particular term vanishes at τ = 0 (sin 0, τ cos 0): only θ′(0) collects them
        let mut dp0 = 0.0;
        for f in forcing {
            check("forcing amplitude", f.amplitude, true, "must be finite")?;
            check("forcing frequency", f.frequency, true, "must be finite")?;
            let om = f.frequency;
            if (om.abs() - w0).abs() <= 1e-12 * w0 {
                // −a τ cos(Ωτ)/(2Ω): value 0 at τ = 0, derivative −a/(2Ω)
                let c = -f.amplitude / (2.0 * om);
                dp0 += c;
                terms.push((om, c, true));
            } else {
                let c = f.amplitude / (omega0_sq - om * om);
                dp0 += c * om;
                terms.push((om, c, false));
            }
        }
        Ok(ForcedOscillator {
            omega0: w0,
            c_sin: (dtheta0 - dp0) / w0,
            c_cos: theta0,
            terms,
        })
    }

    /// θ(τ).
    pub fn theta(&self, tau: f64) -> f64 {
        let w = self.omega0;
        let mut s = self.c_sin * (w * tau).sin() + self.c_cos * (w * tau).cos();
        for &(om, c, res) in &self.terms {
            s += if res {
                c * tau * (om * tau).cos()
            } else {
                c * (om * tau).sin()
            };
        }
        s
    }

    /// θ′(τ).
    pub fn dtheta(&self, tau: f64) -> f64 {
        let w = self.omega0;
        let mut s = w * (self.c_sin * (w * tau).cos() - self.c_cos * (w * tau).sin());
        for &(om, c, res) in &self.terms {
            s += if res {
                c * ((om * tau).cos() - om * tau * (om * tau).sin())
            } else {
                c * om * (om * tau).cos()
            };
        }
        s
    }

    /// `Σ |coefficients|`: the supremum of |θ| over all time when no term is resonant and the
    /// frequencies are incommensurate (approached, never exceeded).
    pub fn amplitude_bound(&self) -> f64 {
        if self.terms.iter().any(|t| t.2) {
            return f64::INFINITY;
        }
        self.c_sin.hypot(self.c_cos) + self.terms.iter().map(|t| t.1.abs()).sum::<f64>()
    }

    /// `max |θ|` over `[0, tau_end]`: samples at 1/32 of the shortest period, each local
    /// maximum of |θ| refined by golden-section search on its bracket. O(τ_end · Ω_max).
    ///
    /// # Errors
    /// [`OrbitError::BadParameter`] for a negative or non-finite end, or more than 10⁸ samples.
    pub fn max_abs(&self, tau_end: f64) -> Result<(f64, f64), OrbitError> {
        check(
            "tau_end",
            tau_end,
            tau_end >= 0.0,
            "must be finite and >= 0",
        )?;
        let fastest = self
            .terms
            .iter()
            .map(|t| t.0.abs())
            .fold(self.omega0, f64::max);
        let h = std::f64::consts::TAU / fastest / 32.0;
        let steps = (tau_end / h).ceil();
        check(
            "samples of tau_end",
            steps,
            steps <= 1e8,
            "the interval needs more than 1e8 samples",
        )?;
        let steps = steps as usize;
        let f = |t: f64| self.theta(t).abs();
        let at = |k: usize| (k as f64 * h).min(tau_end);
        let (mut best, mut best_t) = (f(0.0), 0.0);
        let (mut prev, mut cur) = (f(0.0), f(at(1.min(steps))));
        for k in 1..steps {
            let next = f(at(k + 1));
            if cur >= prev && cur >= next {
                let (t, v) = golden_max(&f, at(k - 1), at(k + 1));
                if v > best {
                    best = v;
                    best_t = t;
                }
            }
            prev = cur;
            cur = next;
        }
        let end = f(tau_end);
        if end > best {
            best = end;
            best_t = tau_end;
        }
        Ok((best, best_t))
    }
}

/// Golden-section search for the maximum of a unimodal f on [a, b] to 1e-12 relative width.
fn golden_max(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if (b - a).abs() <= 1e-12 * (a.abs() + b.abs()).max(1e-300) {
            break;
        }
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let t = 0.5 * (a + b);
    (t, f(t))
}
