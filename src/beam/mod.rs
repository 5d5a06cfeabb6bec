//! The free-free uniform Euler–Bernoulli beam: frequency roots, mode shapes and their
//! derivatives in a form that stays accurate for any mode, symmetry classes, rigid-body modes and
//! normalisations (NASA CR-169360 Chapter IV §IV.2, the shapes φ of eqs 4.9–4.15).
//!
//! Coordinates: ξ ∈ [0, 1] along the beam (x/L); φ is the transverse deflection.

use serde::Serialize;

/// Errors of the beam kernels.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BeamError {
    /// Elastic modes are numbered from 1.
    #[error("elastic mode numbers start at 1 (mode 0 was asked; the rigid-body modes are `Mode::Translation` and `Mode::Rotation`)")]
    ModeZero,
    /// Beyond the range where the root is representable to full precision.
    #[error("mode {0} is beyond the supported range 1..={MAX_MODE}")]
    ModeTooLarge(usize),
    /// ξ outside [0, 1] or not finite.
    #[error("xi = {0} is outside [0, 1] (the beam's nondimensional coordinate)")]
    BadXi(f64),
}

/// Largest elastic mode number accepted: βL ≈ (n + ½)π stays exact to well below one unit in
/// the last place up to here (the root is found in double precision; beyond 10⁷ the spacing of
/// doubles near (n + ½)π exceeds 10⁻⁹ relative to the mode's wavelength).
pub const MAX_MODE: usize = 10_000_000;

/// Symmetry of a mode shape about the beam's centre ξ = ½.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    /// φ(1 − ξ) = φ(ξ): elastic modes 1, 3, 5, … and the rigid translation.
    Symmetric,
    /// φ(1 − ξ) = −φ(ξ): elastic modes 2, 4, 6, … and the rigid rotation.
    Antisymmetric,
}

/// How a mode shape is scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Normalisation {
    /// `∫₀¹ φ² dξ = 1` (unit modal mass for a uniform beam of unit mass per length and length).
    /// For the elastic modes this is the classical form `cosh + cos − σ(sinh + sin)`, with
    /// `|φ(0)| = |φ(1)| = 2`.
    #[default]
    UnitModalMass,
    /// `φ(0) = 1`: unit deflection at the end ξ = 0 (the report's δ₀ = φ(0), eq 4.12).
    UnitTipDeflection,
}

/// A mode of the free-free beam.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Rigid translation, φ = const.
    Translation,
    /// Rigid rotation about the centre, φ ∝ ξ − ½.
    Rotation,
    /// Elastic mode n ≥ 1.
    Elastic(usize),
}

/// The n-th positive root x = βₙL of `cos x · cosh x = 1` (n ≥ 1): β₁L = 4.730040744862704,
/// β₂L = 7.853204624095838, …, βₙL → (2n + 1)π/2.
///
/// # Algorithm
/// The equation is solved as `g(x) = cos x − 1/cosh x = 0`, which never overflows (`1/cosh x`
/// underflows harmlessly to 0 beyond x ≈ 710, where the root is (n + ½)π to the last bit).
/// The root lies within `2e^{−x}·1.01` of `(n + ½)π`, so the bracket `(n + ½)π ± π/4` holds
/// exactly one sign change; safeguarded Newton (bisection whenever a step leaves the bracket)
/// converges, and the double within 3 ulps with the smallest |g| is returned (measured against
/// 120-digit roots, modes 1–40: the nearest double every time; without the polish Newton's
/// stopping rule left β₁L 2 ulps high).
///
/// # Errors
/// [`BeamError::ModeZero`], [`BeamError::ModeTooLarge`].
///
/// # Examples
/// ```
/// let x = flexspace::beam::free_free_root(1).unwrap();
/// assert!((x - 4.730040744862704).abs() < 1e-14);
/// ```
pub fn free_free_root(n: usize) -> Result<f64, BeamError> {
    if n == 0 {
        return Err(BeamError::ModeZero);
    }
    if n > MAX_MODE {
        return Err(BeamError::ModeTooLarge(n));
    }
    let mid = (n as f64 + 0.5) * std::f64::consts::PI;
    let g = |x: f64| x.cos() - 1.0 / x.cosh();
    let dg = |x: f64| -x.sin() + x.tanh() / x.cosh();
    let (mut lo, mut hi) = (
        mid - std::f64::consts::FRAC_PI_4,
        mid + std::f64::consts::FRAC_PI_4,
    );
    let glo = g(lo);
    let mut x = mid;
    for _ in 0..200 {
        let gx = g(x);
        if gx == 0.0 {
            break;
        }
        if (gx < 0.0) == (glo < 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        let mut next = x - gx / dg(x);
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        let done = (next - x).abs() <= 2.0 * f64::EPSILON * x.abs();
        x = next;
        if done {
            break;
        }
    }
    // polish: the neighbour within 3 ulps with the smallest |g| (g's own rounding is about a
    // third of its change per ulp near the first roots, so this is the nearest double to the
    // root: measured, the nearest double to the 120-digit root for every mode 1–40)
    let mut best = (g(x).abs(), x);
    let mut y = x;
    let mut z = x;
    for _ in 0..3 {
        y = next_down(y);
        z = next_up(z);
        for c in [y, z] {
            let gc = g(c).abs();
            if gc < best.0 {
                best = (gc, c);
            }
        }
    }
    Ok(best.1)
}

fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

fn next_down(x: f64) -> f64 {
    f64::from_bits(x.to_bits() - 1)
}

/// A free-free mode shape with its root, evaluated in the scaled form (see [`FreeFreeMode::shape`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FreeFreeMode {
    /// Which mode.
    pub mode: Mode,
    /// βL (0 for the rigid-body modes).
    pub beta_l: f64,
    /// The normalisation.
    pub normalisation: Normalisation,
    /// `1 − σ = (cos x − sin x − e^{−x}) / (sinh x − sin x)`, σ the textbook ratio
    /// `(cosh x − cos x)/(sinh x − sin x)`; exact-ish even where σ rounds to 1.
    one_minus_sigma: f64,
    /// Scale factor of the normalisation (1 for unit modal mass).
    scale: f64,
    /// `c = cos x − sin x − e^{−x}` and `den = 1 − e^{−2x} − 2 sin x e^{−x}` of the scaled form,
    /// computed once (they depend on the root only).
    #[serde(skip)]
    c: f64,
    #[serde(skip)]
    den: f64,
}

/// `φ`, `dφ/dξ`, `d²φ/dξ²` at one point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShapeValue {
    /// φ(ξ).
    pub phi: f64,
    /// φ′(ξ) = dφ/dξ.
    pub slope: f64,
    /// φ″(ξ) = d²φ/dξ².
    pub curvature: f64,
}

impl FreeFreeMode {
    /// The mode with the given normalisation.
    ///
    /// # Errors
    /// As [`free_free_root`] for elastic modes.
    pub fn new(mode: Mode, normalisation: Normalisation) -> Result<Self, BeamError> {
        let (beta_l, one_minus_sigma) = match mode {
            Mode::Elastic(n) => {
                let x = free_free_root(n)?;
                (x, one_minus_sigma(x))
            }
            _ => (0.0, 0.0),
        };
        let (c, den) = if beta_l > 0.0 {
            let x = beta_l;
            (
                x.cos() - x.sin() - (-x).exp(),
                1.0 - (-2.0 * x).exp() - 2.0 * x.sin() * (-x).exp(),
            )
        } else {
            (0.0, 1.0)
        };
        let mut m = FreeFreeMode {
            mode,
            beta_l,
            normalisation,
            one_minus_sigma,
            scale: 1.0,
            c,
            den,
        };
        if normalisation == Normalisation::UnitTipDeflection {
            m.scale = 1.0 / m.raw(0.0).phi;
        }
        Ok(m)
    }

    /// Elastic mode n with unit modal mass.
    ///
    /// # Errors
    /// As [`free_free_root`].
    pub fn elastic(n: usize) -> Result<Self, BeamError> {
        Self::new(Mode::Elastic(n), Normalisation::UnitModalMass)
    }

    /// Symmetric (odd elastic n, translation) or antisymmetric (even n, rotation) about ξ = ½.
    pub fn symmetry(&self) -> Symmetry {
        match self.mode {
            Mode::Translation => Symmetry::Symmetric,
            Mode::Rotation => Symmetry::Antisymmetric,
            Mode::Elastic(n) if n % 2 == 1 => Symmetry::Symmetric,
            Mode::Elastic(_) => Symmetry::Antisymmetric,
        }
    }

    /// Deflection at the end ξ = 0 (the report's δ₀): 2 for elastic modes at unit modal mass,
    /// 1 at unit tip deflection.
    pub fn tip_deflection(&self) -> f64 {
        self.raw(0.0).phi * self.scale
    }

    /// φ, φ′, φ″ at ξ ∈ [0, 1].
    ///
    /// # Algorithm (the scaled form)
    /// With u = xξ, x = βL, the textbook shape `cosh u + cos u − σ(sinh u + sin u)` subtracts two
    /// terms of size `e^u / 2` to leave a result of size 1, losing about `log₁₀(e^x / 2)` digits
    /// at ξ near 1 (measured against 120-digit values, `golden/data/beam_free_free_mp.csv`,
    /// largest absolute error of the textbook form in doubles over ξ ∈ {0, 0.1, …, 1}: mode 1
    /// 6.9e-15, mode 2 2.9e-13, 3 3.6e-12, 4 1.2e-10, 5 1.9e-9, 8 3.1e-5, and from mode 12 on
    /// 2.0 — no correct digit, on a shape of size 2). Writing `cosh u − σ sinh u = e^{−u} + (1 − σ) sinh u` and
    /// `(1 − σ) sinh u = c · S(u)` with `c = cos x − sin x − e^{−x}` and
    /// `S(u) = sinh u / (sinh x − sin x) = e^{u−x}(1 − e^{−2u}) / (1 − e^{−2x} − 2 sin x e^{−x})`,
    /// every term is O(1) and nothing overflows:
    /// `φ = cos u − σ sin u + e^{−u} + c S(u)`,
    /// `φ′ = x(−sin u − σ cos u − e^{−u} + c S′(u))`, `φ″ = x²(−cos u + σ sin u + e^{−u} + c S(u))`,
    /// `S′(u) = e^{u−x}(1 + e^{−2u}) / (…)`. Measured over the golden points up to mode 40
    /// (`golden/main.rs`): |error| ≤ 2.0e-16 (1 + x) for φ, 1.6e-16 x(1 + x) for φ′ and
    /// 1.1e-16 x²(1 + x) for φ″ — the conditioning of the argument u = xξ, whose rounding is
    /// ε·x, and nothing more.
    ///
    /// # Errors
    /// [`BeamError::BadXi`] for ξ outside [0, 1] or NaN.
    pub fn shape(&self, xi: f64) -> Result<ShapeValue, BeamError> {
        if !(0.0..=1.0).contains(&xi) {
            return Err(BeamError::BadXi(xi));
        }
        let r = self.raw(xi);
        Ok(ShapeValue {
            phi: r.phi * self.scale,
            slope: r.slope * self.scale,
            curvature: r.curvature * self.scale,
        })
    }

    /// `∫₀^ξ φ(t) dt`, in the same scaled form as [`FreeFreeMode::shape`] (so it stays accurate
    /// for any mode): with u = xξ,
    /// `x·∫₀^ξ φ = sin u + σ(cos u − 1) + (1 − e^{−u}) + c (S′(u) − S′(0))`, using
    /// `∫ S du = cosh u / (sinh x − sin x) = S′(u)`. `integral(1) = 0` for every elastic mode
    /// (orthogonality to the rigid translation); measured ≤ 2.0e-16 for modes 1–40 and 1.4e-16 at modes 100, 1000 and 10⁵
    /// (`proptests/beam.rs`).
    ///
    /// # Errors
    /// [`BeamError::BadXi`] for ξ outside [0, 1] or NaN.
    pub fn integral(&self, xi: f64) -> Result<f64, BeamError> {
        if !(0.0..=1.0).contains(&xi) {
            return Err(BeamError::BadXi(xi));
        }
        Ok(self.raw_integral(xi) * self.scale)
    }

    fn raw_integral(&self, xi: f64) -> f64 {
        match self.mode {
            Mode::Translation => xi,
            Mode::Rotation => 12f64.sqrt() * 0.5 * xi * (xi - 1.0),
            Mode::Elastic(_) => {
                let x = self.beta_l;
                let u = x * xi;
                let sigma = 1.0 - self.one_minus_sigma;
                let (c, den) = (self.c, self.den);
                let emu = (-u).exp();
                let sp = (u - x).exp() * (1.0 + emu * emu) / den;
                let sp0 = 2.0 * (-x).exp() / den;
                let su = u.sin();
                // cos u − 1 = −2 sin²(u/2) and 1 − e^{−u} = −expm1(−u): no cancellation at small u
                let h = (0.5 * u).sin();
                (su - sigma * 2.0 * h * h - (-u).exp_m1() + c * (sp - sp0)) / x
            }
        }
    }

    fn raw(&self, xi: f64) -> ShapeValue {
        match self.mode {
            Mode::Translation => ShapeValue {
                phi: 1.0,
                slope: 0.0,
                curvature: 0.0,
            },
            Mode::Rotation => {
                // √12 (ξ − ½): unit modal mass
                let k = 12f64.sqrt();
                ShapeValue {
                    phi: k * (xi - 0.5),
                    slope: k,
                    curvature: 0.0,
                }
            }
            Mode::Elastic(_) => {
                let x = self.beta_l;
                let u = x * xi;
                let sigma = 1.0 - self.one_minus_sigma;
                let (c, den) = (self.c, self.den);
                let e = (u - x).exp();
                let emu = (-u).exp();
                let e2 = emu * emu;
                let s = e * (1.0 - e2) / den;
                let sp = e * (1.0 + e2) / den;
                let (su, cu) = u.sin_cos();
                ShapeValue {
                    phi: cu - sigma * su + emu + c * s,
                    slope: x * (-su - sigma * cu - emu + c * sp),
                    curvature: x * x * (-cu + sigma * su + emu + c * s),
                }
            }
        }
    }
}

/// `1 − σ` for the textbook `σ = (cosh x − cos x)/(sinh x − sin x)`, without cancellation.
fn one_minus_sigma(x: f64) -> f64 {
    // (sinh x − sin x − cosh x + cos x)/(sinh x − sin x) = (cos x − sin x − e^{−x})/(sinh x − sin x)
    let num = x.cos() - x.sin() - (-x).exp();
    // sinh x − sin x, as e^x/2 (1 − e^{−2x} − 2 sin x e^{−x}) without overflow for large x
    let den_scaled = 1.0 - (-2.0 * x).exp() - 2.0 * x.sin() * (-x).exp();
    // num / (e^x / 2 · den_scaled) = 2 e^{−x} num / den_scaled
    2.0 * (-x).exp() * num / den_scaled
}

/// The textbook form `cosh u + cos u − σ(sinh u + sin u)`, u = xξ, evaluated directly: kept to
/// measure where it fails (see [`FreeFreeMode::shape`]) and as a cross-check for low modes.
pub fn textbook_shape(beta_l: f64, xi: f64) -> f64 {
    let x = beta_l;
    let sigma = (x.cosh() - x.cos()) / (x.sinh() - x.sin());
    let u = x * xi;
    u.cosh() + u.cos() - sigma * (u.sinh() + u.sin())
}
