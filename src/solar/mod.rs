//! Solar radiation pressure on a flexible free-free beam (NASA CR-169360 Chapter IV §IV.2–IV.3,
//! eqs 4.1–4.22), and the gravity-gradient moment it is compared with (Fig. 4.5).
//!
//! # Geometry and conventions
//! Body axes of the undeflected beam: x along the beam from the end ξ = 0 (ξ = x/l), z
//! transverse, y = z × x (so a positive moment M_y turns +z towards +x). The beam is deflected
//! in its plane, `w(x) = Σ δₖ ψₖ(x/l)` with ψₖ the free-free shapes of [`crate::beam`] at unit
//! tip deflection (ψₖ(0) = 1), so δₖ is mode k's deflection at ξ = 0 in metres (the report's
//! δ₀). Sunlight propagates along `s = (sin θ, cos θ)` (the report's τ = a₀ i + c₀ k, eq 4.11,
//! with a₀ = sin θ, c₀ = cos θ and θ the incidence angle from the undeflected beam's normal).
//! Forces are per metre of beam width (N/m) in the undeflected axes; moments are per metre of
//! width (N·m/m) about the centre of mass `(l/2, w̄)`, `w̄` the mean deflection (zero for
//! elastic modes).
//!
//! # Which surface is lit
//! The beam is a thin strip with identical faces. For cos θ ≥ 0 the face whose outward normal
//! is `n = (w′, −1)/√(1 + w′²)` (eq 4.9) faces the sun; an element of it is lit where the cosine
//! of its incidence is positive, `μ√(1 + w′²) = c₀ − a₀ w′(x) > 0` — the report's condition
//! τ·n ≥ 0 (eq 4.4) written for propagation direction τ. Where the deflected face turns away
//! from the sun (w′ > cot θ) it is in shadow: these **shadow boundaries** are located as roots,
//! not sampled (see [`DeflectedBeam`]). As in the report, one part of the beam shadowing
//! another part is neglected (valid while the deflection is small compared with l·tan of the
//! grazing angle). For cos θ < 0 the other face faces the sun; the problem is mirrored (z ↦ −z)
//! and the results mapped back (F_z ↦ −F_z, M ↦ −M).
//!
//! # The loads (eqs 4.2–4.8, 4.12–4.15 per unit width, over the lit set Λ ⊂ [0, 1])
//! With ŵ = (w − w̄)/l, w′ = dw/dx = dŵ/dξ and g = c₀ − a₀ w′:
//! * absorbing: `F_a = h₀ l s ∫_Λ g dξ`, `M_a = h₀ l² ∫_Λ g (a₀ ŵ − c₀ (ξ − ½)) dξ`;
//! * reflecting (specular): `F_r = 2h₀ l ∫_Λ g²/(1 + w′²) (−w′, 1) dξ`,
//!   `M_r = −2h₀ l² ∫_Λ g²/(1 + w′²) (w′ ŵ + ξ − ½) dξ`;
//! * reflectivity εᵣ: `F = F_a + εᵣ(F_r − F_a)`, `M = M_a + εᵣ(M_r − M_a)` (eqs 4.7–4.8).
//!
//! The absorbing loads have **closed forms**: on a lit interval [p, q], `∫ g dξ = c₀(q − p) −
//! a₀(ŵ(q) − ŵ(p))` (g is linear in w′ = dŵ/dξ), and expanding the moment,
//! `∫ g (a₀ŵ − c₀(ξ−½)) = a₀c₀∫ŵ − a₀²∫ŵŵ′ − c₀²∫(ξ−½) + a₀c₀∫ŵ′(ξ−½)`; integrating the last
//! term by parts, `∫ŵ′(ξ−½) = [ŵ(ξ−½)] − ∫ŵ`, the two `∫ŵ` cancel and
//! `M_a/(h₀l²) = −½a₀²[ŵ²]ₚ^q − ½c₀²[(ξ−½)²]ₚ^q + a₀c₀[ŵ(ξ−½)]ₚ^q` — endpoint values only.
//! Fully lit, a symmetric shape (ŵ(0) = ŵ(1)) gives `F_a = h₀ l c₀ s` (eq 4.12) and
//! `M_a = h₀ l a₀ c₀ (δ₀ − w̄)`, an antisymmetric one `M_a = 0`. The report's eq 4.14 prints
//! `−h₀a₀c₀[δ₀ − 2∫φ]`: its sign and its `2∫φ` term differ from what eq 4.5 gives (the
//! moment arm must be measured from the centre of mass, which moves with a rigid translation);
//! for elastic modes ∫φ = 0 and the magnitudes agree. The reflecting loads have no closed form
//! (the 1/(1 + w′²) factor) and are integrated by [`crate::quad`].

// Component loops index several parallel arrays at once.
#![allow(clippy::needless_range_loop)]

use crate::beam::{BeamError, FreeFreeMode, Mode, Normalisation};
use crate::quad;
use serde::Serialize;

/// The report's solar radiation pressure constant, h₀ = 4.64 × 10⁻⁶ N/m² (below eq 4.3), an
/// input the report states; [`radiation_pressure`] gives it from an irradiance.
pub const H0_REPORT: f64 = 4.64e-6;

/// Speed of light in vacuum, m/s (exact, SI).
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// Nominal total solar irradiance at 1 au, W/m² (IAU 2015 Resolution B3, from Kopp & Lean 2011).
pub const SOLAR_IRRADIANCE_IAU2015: f64 = 1361.0;

/// Radiation pressure on a perfectly absorbing surface at normal incidence, `S/c` (N/m²).
pub fn radiation_pressure(irradiance: f64) -> f64 {
    irradiance / SPEED_OF_LIGHT
}

/// Errors of the solar kernels.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolarError {
    /// Length not positive and finite.
    #[error("beam length must be positive and finite (got {0} m)")]
    BadLength(f64),
    /// A tip deflection that is not finite, or larger than the beam length (outside the
    /// small-deflection model of eqs 4.9–4.15, which neglects longitudinal shortening).
    #[error("tip deflection of mode entry {index} must be finite and at most the beam length in magnitude (got {value} m)")]
    BadDeflection {
        /// 0-based entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A mode beyond [`MAX_SOLAR_MODE`].
    #[error("mode {0} is beyond the solar kernels' range 1..={MAX_SOLAR_MODE} (the shadow-boundary grid grows with the mode number)")]
    ModeTooLarge(usize),
    /// No mode given.
    #[error("a deflected beam needs at least one mode (an undeflected beam: one mode with zero tip deflection)")]
    NoModes,
    /// Incidence angle not finite.
    #[error("incidence angle must be finite (got {0} rad)")]
    BadIncidence(f64),
    /// Reflectivity outside [0, 1].
    #[error("reflectivity must lie in [0, 1] (got {0})")]
    BadReflectivity(f64),
    /// h₀ not positive and finite.
    #[error("radiation pressure h0 must be positive and finite (got {0} N/m^2)")]
    BadPressure(f64),
    /// A bad physical parameter elsewhere.
    #[error("{name} must be {what} (got {value})")]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// The requirement.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The beam kernels refused a mode.
    #[error(transparent)]
    Beam(#[from] BeamError),
    /// The reflecting-load quadrature did not reach its tolerance.
    #[error("reflecting-load quadrature did not converge: error estimate {error:e} above tolerance {tol:e} after {intervals} intervals")]
    NotConverged {
        /// The estimate reached.
        error: f64,
        /// The tolerance.
        tol: f64,
        /// Intervals used.
        intervals: usize,
    },
    /// A result overflowed (h₀ l² beyond the range of doubles).
    #[error("the solar load overflows: h0 = {h0:e} N/m^2 on a beam of length {length:e} m gives loads beyond the range of doubles")]
    Overflow {
        /// h₀.
        h0: f64,
        /// l.
        length: f64,
    },
    /// The integrand was not finite (cannot happen for validated input; reported, not hidden).
    #[error(transparent)]
    NonFinite(#[from] quad::NonFinite),
}

/// One term of a deflected shape: a mode and its deflection at ξ = 0, in metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModalDeflection {
    /// The mode.
    pub mode: Mode,
    /// Deflection at ξ = 0 (m).
    pub tip_deflection: f64,
}

/// Highest elastic mode a [`DeflectedBeam`] accepts: preparing it costs O(n) shape evaluations
/// of O(terms) each (32 grid cells and a few cached pieces per half-wavelength), about 0.1 s at
/// this limit.
pub const MAX_SOLAR_MODE: usize = 10_000;

/// Relative tolerance of the reflecting quadrature, on integrands of size ≤ 1 (the loads divided
/// by 2h₀l and 2h₀l²).
pub const QUAD_TOL: f64 = 1e-13;

/// Largest number of quadrature intervals per monotone piece before
/// [`SolarError::NotConverged`].
const MAX_INTERVALS: usize = 200;

/// A cached monotone piece [a, b] of the slope w′ with its reflecting-load moments.
#[derive(Clone, Debug)]
struct Piece {
    a: f64,
    b: f64,
    /// w′ at a and b
    slope_a: f64,
    slope_b: f64,
    /// ŵ at a and b
    what_a: f64,
    what_b: f64,
    /// K15 values of `w′ᵏ/(1 + w′²) · [−w′, 1, w′ŵ, ξ − ½]` for k = 0, 1, 2 (row k): the
    /// reflecting integrand `q·[…]` with `q = (c₀ − a₀w′)²/(1 + w′²)` is
    /// `c₀²·row0 − 2a₀c₀·row1 + a₀²·row2`, so a fully lit piece costs 12 multiplications per angle.
    moments: [[f64; 4]; 3],
    /// Their error estimates.
    moment_err: [[f64; 4]; 3],
}

impl Piece {
    /// Whether the cached moments are accurate to QUAD_TOL (per unit width) — then so is every
    /// angle's combination, whose coefficients c₀², 2a₀c₀, a₀² are at most 1.
    fn cached_rule_is_accurate(&self) -> bool {
        self.moment_err
            .iter()
            .flatten()
            .all(|&t| t <= QUAD_TOL * (self.b - self.a) / 3.0)
    }

    /// The reflecting integrals of a fully lit piece for light (a0, c0), on the face `sign`,
    /// and their error bound.
    fn reflecting(&self, a0: f64, c0: f64, sign: f64) -> ([f64; 4], [f64; 4]) {
        // w′ ↦ sign·w′, ŵ ↦ sign·ŵ: row k picks up signᵏ from w′ᵏ and the components
        // [−w′, 1, w′ŵ, ξ − ½] pick up [sign, 1, 1, 1]
        let coef = [c0 * c0, -2.0 * a0 * c0 * sign, a0 * a0];
        let comp = [sign, 1.0, 1.0, 1.0];
        let mut v = [0.0; 4];
        let mut e = [0.0; 4];
        for k in 0..3 {
            for c in 0..4 {
                v[c] += coef[k] * comp[c] * self.moments[k][c];
                e[c] += coef[k].abs() * self.moment_err[k][c];
            }
        }
        (v, e)
    }
}

/// `[−q w′, q, q w′ŵ, q (ξ − ½)]`, `q = (c₀ − a₀w′)²/(1 + w′²)`: the reflecting loads' integrand.
#[inline]
fn reflecting_integrand(a0: f64, c0: f64, xi: f64, w_hat: f64, slope: f64) -> [f64; 4] {
    let g = c0 - a0 * slope;
    let q = g * g / (1.0 + slope * slope);
    [-q * slope, q, q * slope * w_hat, q * (xi - 0.5)]
}

/// A free-free beam of length l deflected in a sum of modes, prepared for solar loads.
///
/// # Shadow boundaries
/// Construction splits [0, 1] at the zeros of the curvature w″ into pieces on which the slope w′
/// is monotone (the zeros are bracketed on a grid of 32·(n_max + 1) + 32 cells, n_max the highest
/// elastic mode, then bisected to 1 ulp; a pair of zeros closer than one cell would be missed —
/// for a single mode they are ≈ 1/(n + ½) apart). On a monotone piece the lit condition
/// `c₀ − a₀ w′ > 0` changes at most once, so for each incidence angle the shadow boundaries are
/// found piece by piece from the end values alone, and each one by safeguarded Newton on
/// `g(ξ) = c₀ − a₀ w′(ξ)` (g′ = −a₀ w″ l), to a few ulps. The shape at the Kronrod nodes of each
/// piece is cached, so a fully lit piece costs no shape evaluation at any angle.
#[derive(Clone, Debug)]
pub struct DeflectedBeam {
    length: f64,
    terms: Vec<(FreeFreeMode, f64)>,
    mean: f64,
    pieces: Vec<Piece>,
}

/// Forces (N/m, [F_x, F_z] in the undeflected axes) and moment (N·m/m about the centre of mass).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Default)]
pub struct Load {
    /// [F_x, F_z], N per metre of width.
    pub force: [f64; 2],
    /// M_y about the centre of mass, N·m per metre of width.
    pub moment: f64,
}

impl Load {
    /// The load of the problem mirrored in z (z ↦ −z): F_z and M_y change sign.
    fn mirrored(self) -> Load {
        Load {
            force: [self.force[0], -self.force[1]],
            moment: -self.moment,
        }
    }

    fn lerp(a: Load, r: Load, e: f64) -> Load {
        Load {
            force: [
                a.force[0] + e * (r.force[0] - a.force[0]),
                a.force[1] + e * (r.force[1] - a.force[1]),
            ],
            moment: a.moment + e * (r.moment - a.moment),
        }
    }
}

/// The solar loads at one incidence angle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolarLoadOutcome {
    /// Incidence angle θ (rad).
    pub incidence: f64,
    /// Reflectivity εᵣ.
    pub reflectivity: f64,
    /// Completely absorbing surface (closed form).
    pub absorbing: Load,
    /// Completely reflecting surface (quadrature).
    pub reflecting: Load,
    /// `absorbing + εᵣ (reflecting − absorbing)`.
    pub combined: Load,
    /// Lit length / l of the sun-facing face.
    pub illuminated_fraction: f64,
    /// The lit intervals [p, q] of ξ (0-based order along the beam).
    pub lit_intervals: Vec<[f64; 2]>,
    /// Estimated absolute quadrature error of the reflecting loads: [force N/m, moment N·m/m].
    pub quadrature_error: [f64; 2],
    /// Shape evaluations spent at this angle (cached nodes not counted).
    pub evaluations: usize,
}

impl DeflectedBeam {
    /// The beam of length `length` (m) deflected in `terms`.
    ///
    /// # Errors
    /// [`SolarError::BadLength`], [`SolarError::BadDeflection`], [`SolarError::NoModes`], and
    /// [`BeamError`] for a bad mode number.
    pub fn new(length: f64, terms: &[ModalDeflection]) -> Result<Self, SolarError> {
        if !(length.is_finite() && length > 0.0) {
            return Err(SolarError::BadLength(length));
        }
        if terms.is_empty() {
            return Err(SolarError::NoModes);
        }
        let mut t = Vec::with_capacity(terms.len());
        let mut n_max = 0usize;
        for (index, d) in terms.iter().enumerate() {
            if !(d.tip_deflection.is_finite() && d.tip_deflection.abs() <= length) {
                return Err(SolarError::BadDeflection {
                    index,
                    value: d.tip_deflection,
                });
            }
            if let Mode::Elastic(n) = d.mode {
                if n > MAX_SOLAR_MODE {
                    return Err(SolarError::ModeTooLarge(n));
                }
                n_max = n_max.max(n);
            }
            t.push((
                FreeFreeMode::new(d.mode, Normalisation::UnitTipDeflection)?,
                d.tip_deflection,
            ));
        }
        let mut beam = DeflectedBeam {
            length,
            terms: t,
            mean: 0.0,
            pieces: Vec::new(),
        };
        beam.mean = beam
            .terms
            .iter()
            .map(|(m, a)| a * m.integral(1.0).unwrap_or(0.0))
            .sum();
        beam.pieces = beam.monotone_pieces(n_max);
        Ok(beam)
    }

    /// One mode with the given tip deflection (m).
    ///
    /// # Errors
    /// As [`DeflectedBeam::new`].
    pub fn single(length: f64, mode: Mode, tip_deflection: f64) -> Result<Self, SolarError> {
        Self::new(
            length,
            &[ModalDeflection {
                mode,
                tip_deflection,
            }],
        )
    }

    /// Length l (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Mean deflection w̄ (m): the centre of mass's offset from the undeflected axis.
    pub fn mean_deflection(&self) -> f64 {
        self.mean
    }

    /// The deflected shape's terms.
    pub fn terms(&self) -> impl Iterator<Item = ModalDeflection> + '_ {
        self.terms.iter().map(|(m, a)| ModalDeflection {
            mode: m.mode,
            tip_deflection: *a,
        })
    }

    /// (w in m, w′ = dw/dx, w″ = d²w/dx² in 1/m) at ξ ∈ [0, 1] (clamped).
    pub fn shape(&self, xi: f64) -> [f64; 3] {
        let xi = xi.clamp(0.0, 1.0);
        let mut r = [0.0; 3];
        for (m, a) in &self.terms {
            // ξ is clamped: shape() cannot fail
            if let Ok(s) = m.shape(xi) {
                r[0] += a * s.phi;
                r[1] += a * s.slope;
                r[2] += a * s.curvature;
            }
        }
        let l = self.length;
        [r[0], r[1] / l, r[2] / (l * l)]
    }

    /// (ŵ = (w − w̄)/l, w′) at ξ.
    fn hat(&self, xi: f64) -> [f64; 2] {
        let s = self.shape(xi);
        [(s[0] - self.mean) / self.length, s[1]]
    }

    fn monotone_pieces(&self, n_max: usize) -> Vec<Piece> {
        let cells = 32 * (n_max + 1) + 32;
        let curv = |xi: f64| self.shape(xi)[2];
        let mut cuts = vec![0.0];
        let mut x0 = 0.0;
        let mut c0 = curv(0.0);
        for i in 1..=cells {
            let x1 = i as f64 / cells as f64;
            let c1 = curv(x1);
            // a zero strictly inside (x0, x1]; the ends' own zeros (free ends) are cuts already
            if c0 != 0.0 && c1 != 0.0 && (c0 < 0.0) != (c1 < 0.0) {
                let (mut lo, mut hi, mut clo) = (x0, x1, c0);
                while hi - lo > 4.0 * f64::EPSILON * hi.max(1e-300) {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    let cm = curv(mid);
                    if (cm < 0.0) == (clo < 0.0) {
                        lo = mid;
                        clo = cm;
                    } else {
                        hi = mid;
                    }
                }
                let z = 0.5 * (lo + hi);
                if z > 1e-12 && z < 1.0 - 1e-12 {
                    cuts.push(z);
                }
            }
            if c1 != 0.0 {
                c0 = c1;
            }
            x0 = x1;
        }
        cuts.push(1.0);
        // sub-pieces no wider than a quarter of the highest mode's half-wavelength, then bisected
        // until the cached 15-point rule meets QUAD_TOL for the reflecting integrand at a spread of
        // incidence angles, so fully lit pieces need no refinement (and no evaluation) later
        let max_width = 0.25 / (n_max as f64 + 1.0);
        let mut stack: Vec<(f64, f64, u32)> = Vec::new();
        for w in cuts.windows(2).rev().filter(|w| w[1] > w[0]) {
            let k = ((w[1] - w[0]) / max_width).ceil().max(1.0) as usize;
            for j in (0..k).rev() {
                let a = if j == 0 {
                    w[0]
                } else {
                    w[0] + (w[1] - w[0]) * j as f64 / k as f64
                };
                let b = if j + 1 == k {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * (j + 1) as f64 / k as f64
                };
                stack.push((a, b, 0));
            }
        }
        let mut pieces = Vec::new();
        while let Some((a, b, depth)) = stack.pop() {
            let p = self.piece(a, b);
            if depth < 8 && !p.cached_rule_is_accurate() {
                let m = 0.5 * (a + b);
                stack.push((m, b, depth + 1));
                stack.push((a, m, depth + 1));
            } else {
                pieces.push(p);
            }
        }
        pieces
    }

    fn piece(&self, a: f64, b: f64) -> Piece {
        let x = quad::nodes(a, b);
        let mut samples = [[0.0; 2]; 15];
        for (s, &xi) in samples.iter_mut().zip(x.iter()) {
            *s = self.hat(xi);
        }
        let (ha, hb) = (self.hat(a), self.hat(b));
        let mut moments = [[0.0; 4]; 3];
        let mut moment_err = [[0.0; 4]; 3];
        for k in 0..3 {
            let mut v = [[0.0; 4]; 15];
            for ((vi, sm), &xi) in v.iter_mut().zip(samples.iter()).zip(x.iter()) {
                let (w_hat, slope) = (sm[0], sm[1]);
                let b = slope.powi(k as i32) / (1.0 + slope * slope);
                *vi = [-b * slope, b, b * slope * w_hat, b * (xi - 0.5)];
            }
            let (val, err) = quad::rule_on_samples(&v, 0.5 * (b - a));
            moments[k] = val;
            moment_err[k] = err;
        }
        Piece {
            moments,
            moment_err,
            a,
            b,
            slope_a: ha[1],
            slope_b: hb[1],
            what_a: ha[0],
            what_b: hb[0],
        }
    }

    /// The lit intervals of ξ for light along (a0, c0) with c0 ≥ 0 on the shape `sign·w`,
    /// each with the index of the piece it lies in and whether it is the whole piece.
    fn lit_intervals(
        &self,
        a0: f64,
        c0: f64,
        sign: f64,
        evals: &mut usize,
    ) -> Vec<(usize, f64, f64, bool)> {
        let mut out: Vec<(usize, f64, f64, bool)> = Vec::new();
        for (k, p) in self.pieces.iter().enumerate() {
            let ga = c0 - a0 * sign * p.slope_a;
            let gb = c0 - a0 * sign * p.slope_b;
            if ga >= 0.0 && gb >= 0.0 {
                if ga > 0.0 || gb > 0.0 {
                    out.push((k, p.a, p.b, true));
                }
                continue;
            }
            if ga <= 0.0 && gb <= 0.0 {
                continue;
            }
            let r = self.shadow_root(p, a0, c0, sign, ga, evals);
            if ga > 0.0 {
                out.push((k, p.a, r, false));
            } else {
                out.push((k, r, p.b, false));
            }
        }
        out
    }

    /// The root of g = c0 − a0·sign·w′ in piece p (g changes sign once there).
    fn shadow_root(
        &self,
        p: &Piece,
        a0: f64,
        c0: f64,
        sign: f64,
        ga: f64,
        evals: &mut usize,
    ) -> f64 {
        let g = |xi: f64, evals: &mut usize| {
            *evals += 1;
            let s = self.shape(xi);
            (c0 - a0 * sign * s[1], -a0 * sign * s[2] * self.length)
        };
        let (mut lo, mut hi) = (p.a, p.b);
        let pos_at_lo = ga > 0.0;
        // start where g, linear between the piece's ends, vanishes
        let gb = c0 - a0 * sign * p.slope_b;
        let mut x = lo + ga / (ga - gb) * (hi - lo);
        if !(x > lo && x < hi) {
            x = 0.5 * (lo + hi);
        }
        for _ in 0..100 {
            let (gx, dg) = g(x, evals);
            if gx == 0.0 {
                return x;
            }
            if (gx > 0.0) == pos_at_lo {
                lo = x;
            } else {
                hi = x;
            }
            let mut next = x - gx / dg;
            if !(next > lo && next < hi && next.is_finite()) {
                next = 0.5 * (lo + hi);
            }
            if (next - x).abs() <= 2.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE)
                || hi - lo <= 2.0 * f64::EPSILON
            {
                return next;
            }
            x = next;
        }
        x
    }

    /// Solar loads at incidence `theta` (rad) with reflectivity `reflectivity`, h₀ = `h0`.
    ///
    /// Cost: no shape evaluation on fully lit pieces (cached), a Newton solve per shadow
    /// boundary and 15 evaluations per interval on partly lit pieces; absorbing loads in closed
    /// form, reflecting by G7–K15 to [`QUAD_TOL`] relative to 2h₀l (forces) and 2h₀l² (moment).
    ///
    /// # Errors
    /// [`SolarError::BadIncidence`], [`SolarError::BadReflectivity`], [`SolarError::BadPressure`],
    /// [`SolarError::NotConverged`].
    pub fn load(
        &self,
        theta: f64,
        reflectivity: f64,
        h0: f64,
    ) -> Result<SolarLoadOutcome, SolarError> {
        check_inputs(theta, reflectivity, h0)?;
        let (a0, c0, sign) = light(theta);
        let mut evals = 0usize;
        let lit = self.lit_intervals(a0, c0, sign, &mut evals);
        let l = self.length;
        // absorbing, closed form per interval
        let (mut int_g, mut m_a) = (0.0, 0.0);
        let mut lit_len = 0.0;
        let what = |xi: f64, evals: &mut usize| {
            *evals += 1;
            sign * self.hat(xi)[0]
        };
        for &(k, p, q, _) in &lit {
            let piece = &self.pieces[k];
            let wp = if p == piece.a {
                sign * piece.what_a
            } else {
                what(p, &mut evals)
            };
            let wq = if q == piece.b {
                sign * piece.what_b
            } else {
                what(q, &mut evals)
            };
            lit_len += q - p;
            int_g += c0 * (q - p) - a0 * (wq - wp);
            let (ep, eq) = (p - 0.5, q - 0.5);
            m_a += -0.5 * a0 * a0 * (wq * wq - wp * wp) - 0.5 * c0 * c0 * (eq * eq - ep * ep)
                + a0 * c0 * (wq * eq - wp * ep);
        }
        let absorbing = Load {
            force: [h0 * l * a0 * int_g, h0 * l * c0 * int_g],
            moment: h0 * l * l * m_a,
        };
        // reflecting, quadrature: [∫ −q w′, ∫ q, ∫ q w′ŵ, ∫ q (ξ − ½)], q = g²/(1 + w′²)
        let integrand =
            |xi: f64, w_hat: f64, slope: f64| reflecting_integrand(a0, c0, xi, w_hat, slope);
        let mut r = [0.0; 4];
        let mut err = [0.0; 4];
        for &(k, p, q, whole) in &lit {
            let piece = &self.pieces[k];
            if whole {
                let (val, e) = piece.reflecting(a0, c0, sign);
                for c in 0..4 {
                    r[c] += val[c];
                    err[c] += e[c];
                }
            } else {
                let tol = QUAD_TOL * (q - p).max(1e-3);
                let qd = quad::integrate(
                    |xi| {
                        let h = self.hat(xi);
                        integrand(xi, sign * h[0], sign * h[1])
                    },
                    p,
                    q,
                    tol,
                    MAX_INTERVALS,
                )?;
                evals += qd.evaluations;
                if !qd.converged {
                    let e = qd.error.iter().cloned().fold(0.0, f64::max);
                    return Err(SolarError::NotConverged {
                        error: e,
                        tol,
                        intervals: qd.intervals,
                    });
                }
                for c in 0..4 {
                    r[c] += qd.value[c];
                    err[c] += qd.error[c];
                }
            }
        }
        let reflecting = Load {
            force: [2.0 * h0 * l * r[0], 2.0 * h0 * l * r[1]],
            moment: -2.0 * h0 * l * l * (r[2] + r[3]),
        };
        let mut out = SolarLoadOutcome {
            incidence: theta,
            reflectivity,
            absorbing,
            reflecting,
            combined: Load::lerp(absorbing, reflecting, reflectivity),
            illuminated_fraction: lit_len,
            lit_intervals: merge_intervals(&lit),
            quadrature_error: [
                2.0 * h0 * l * err[0].max(err[1]),
                2.0 * h0 * l * l * (err[2] + err[3]),
            ],
            evaluations: evals,
        };
        if sign < 0.0 {
            for ld in [&mut out.absorbing, &mut out.reflecting, &mut out.combined] {
                *ld = ld.mirrored();
            }
        }
        let all = [out.absorbing, out.reflecting, out.combined];
        if !all
            .iter()
            .flat_map(|ld| [ld.force[0], ld.force[1], ld.moment])
            .chain(out.quadrature_error)
            .all(f64::is_finite)
        {
            return Err(SolarError::Overflow { h0, length: l });
        }
        Ok(out)
    }

    /// The absorbing loads by quadrature (the oracle for the closed form): (load, abs error
    /// estimate [force, moment]).
    ///
    /// # Errors
    /// As [`DeflectedBeam::load`].
    pub fn absorbing_by_quadrature(
        &self,
        theta: f64,
        h0: f64,
    ) -> Result<(Load, [f64; 2]), SolarError> {
        check_inputs(theta, 0.0, h0)?;
        let (a0, c0, sign) = light(theta);
        let mut evals = 0;
        let lit = self.lit_intervals(a0, c0, sign, &mut evals);
        let (mut v, mut e) = ([0.0; 3], [0.0; 3]);
        for &(_, p, q, _) in &lit {
            let qd = quad::integrate(
                |xi| {
                    let h = self.hat(xi);
                    let (w, s) = (sign * h[0], sign * h[1]);
                    let g = c0 - a0 * s;
                    [g, g * a0 * w, -g * c0 * (xi - 0.5)]
                },
                p,
                q,
                1e-15,
                MAX_INTERVALS,
            )?;
            for c in 0..3 {
                v[c] += qd.value[c];
                e[c] += qd.error[c];
            }
        }
        let l = self.length;
        let mut ld = Load {
            force: [h0 * l * a0 * v[0], h0 * l * c0 * v[0]],
            moment: h0 * l * l * (v[1] + v[2]),
        };
        if sign < 0.0 {
            ld = ld.mirrored();
        }
        Ok((ld, [h0 * l * e[0], h0 * l * l * (e[1] + e[2])]))
    }

    /// Force per unit length and width at ξ (N/m²), [f_x, f_z], for reflectivity εᵣ
    /// (0 in shadow): the integrand of the loads, for Fig. 4.3.
    ///
    /// # Errors
    /// As [`DeflectedBeam::load`], and [`BeamError::BadXi`].
    pub fn force_density(
        &self,
        theta: f64,
        reflectivity: f64,
        h0: f64,
        xi: f64,
    ) -> Result<[f64; 2], SolarError> {
        check_inputs(theta, reflectivity, h0)?;
        if !(0.0..=1.0).contains(&xi) {
            return Err(BeamError::BadXi(xi).into());
        }
        let (a0, c0, sign) = light(theta);
        let s = sign * self.shape(xi)[1];
        let g = c0 - a0 * s;
        if g <= 0.0 {
            return Ok([0.0, 0.0]);
        }
        let fa = [h0 * g * a0, h0 * g * c0];
        let q = g * g / (1.0 + s * s);
        let fr = [-2.0 * h0 * q * s, 2.0 * h0 * q];
        let f = [
            fa[0] + reflectivity * (fr[0] - fa[0]),
            fa[1] + reflectivity * (fr[1] - fa[1]),
        ];
        Ok([f[0], sign * f[1]])
    }

    /// Generalised (modal) forces `Eₙ = ∫₀ˡ ψₙ(x/l) f_z(x) dx` (N per metre of width) of the
    /// solar load on this deflected beam, for each of `modes` at unit tip deflection — eq 4.19
    /// without the report's linearisation (the exact lit set, normal and 1/(1 + w′²)).
    ///
    /// # Errors
    /// As [`DeflectedBeam::load`].
    pub fn generalized_forces(
        &self,
        theta: f64,
        reflectivity: f64,
        h0: f64,
        modes: &[Mode],
    ) -> Result<Vec<f64>, SolarError> {
        check_inputs(theta, reflectivity, h0)?;
        let shapes: Vec<FreeFreeMode> = modes
            .iter()
            .map(|&m| FreeFreeMode::new(m, Normalisation::UnitTipDeflection))
            .collect::<Result<_, _>>()?;
        let (a0, c0, sign) = light(theta);
        let mut evals = 0;
        let lit = self.lit_intervals(a0, c0, sign, &mut evals);
        let mut out = vec![0.0; modes.len()];
        for (j, psi) in shapes.iter().enumerate() {
            for &(_, p, q, _) in &lit {
                let qd = quad::integrate(
                    |xi| {
                        let s = sign * self.shape(xi)[1];
                        let g = c0 - a0 * s;
                        let fz = (1.0 - reflectivity) * g * c0
                            + reflectivity * 2.0 * g * g / (1.0 + s * s);
                        [psi.shape(xi).map(|v| v.phi).unwrap_or(0.0) * fz]
                    },
                    p,
                    q,
                    1e-15,
                    MAX_INTERVALS,
                )?;
                out[j] += qd.value[0];
            }
            out[j] *= sign * h0 * self.length;
        }
        Ok(out)
    }
}

/// Contiguous lit pieces joined into maximal intervals.
fn merge_intervals(lit: &[(usize, f64, f64, bool)]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for &(_, p, q, _) in lit {
        match out.last_mut() {
            Some(last) if last[1] == p => last[1] = q,
            _ => out.push([p, q]),
        }
    }
    out
}

/// Light along (a₀, c₀) = (sin θ, cos θ), as seen by the face that faces the sun: `(a₀, |c₀|,
/// sign)` with sign = −1 when that is the other face (cos θ < 0), whose problem is this one
/// mirrored in z.
fn light(theta: f64) -> (f64, f64, f64) {
    let (a0, c0) = theta.sin_cos();
    (a0, c0.abs(), if c0 < 0.0 { -1.0 } else { 1.0 })
}

fn check_inputs(theta: f64, reflectivity: f64, h0: f64) -> Result<(), SolarError> {
    if !theta.is_finite() {
        return Err(SolarError::BadIncidence(theta));
    }
    if !(0.0..=1.0).contains(&reflectivity) {
        return Err(SolarError::BadReflectivity(reflectivity));
    }
    if !(h0.is_finite() && h0 > 0.0) {
        return Err(SolarError::BadPressure(h0));
    }
    Ok(())
}

/// The report's linear generic force, eq 4.22: `Eₙ = h₀ c₀² (1 + εᵣ) l ∫₀¹ ψₙ dξ` (N per metre
/// of width) for mode `mode` deflected by `tip_deflection` m (ψₙ at unit tip deflection, scaled).
/// For every elastic mode ∫ψₙ = 0 (orthogonality to the rigid translation), so this is zero to
/// rounding: the report's linearisation leaves no first-order modal force.
///
/// # Errors
/// [`BeamError`] for a bad mode; [`SolarError::BadReflectivity`], [`SolarError::BadPressure`],
/// [`SolarError::BadIncidence`], [`SolarError::BadLength`].
pub fn linear_generalized_force(
    length: f64,
    mode: Mode,
    tip_deflection: f64,
    theta: f64,
    reflectivity: f64,
    h0: f64,
) -> Result<f64, SolarError> {
    check_inputs(theta, reflectivity, h0)?;
    if !(length.is_finite() && length > 0.0) {
        return Err(SolarError::BadLength(length));
    }
    let psi = FreeFreeMode::new(mode, Normalisation::UnitTipDeflection)?;
    let c0 = theta.cos();
    Ok(h0 * c0 * c0 * (1.0 + reflectivity) * length * tip_deflection * psi.integral(1.0)?)
}

/// Which surface a curve or maximum is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Surface {
    /// εᵣ = 0.
    Absorbing,
    /// εᵣ = 1.
    Reflecting,
}

/// The largest |moment| over incidence θ ∈ [0, 90°] for one surface: (θ in rad, moment N·m/m,
/// signed). A 91-point scan brackets the maximum, then golden-section search refines it to
/// |Δθ| < 1e-9 rad.
///
/// # Errors
/// As [`DeflectedBeam::load`].
pub fn moment_maximum(
    beam: &DeflectedBeam,
    surface: Surface,
    h0: f64,
) -> Result<(f64, f64), SolarError> {
    let m = |t: f64| -> Result<f64, SolarError> {
        let ld = beam.load(t, 0.0, h0)?;
        Ok(match surface {
            Surface::Absorbing => ld.absorbing.moment,
            Surface::Reflecting => ld.reflecting.moment,
        })
    };
    let half_pi = std::f64::consts::FRAC_PI_2;
    let mut best = (0usize, 0.0f64);
    let vals: Vec<f64> = (0..=90)
        .map(|i| m(i as f64 * half_pi / 90.0))
        .collect::<Result<_, _>>()?;
    for (i, v) in vals.iter().enumerate() {
        if v.abs() > best.1.abs() || i == 0 {
            best = (i, *v);
        }
    }
    let (mut lo, mut hi) = (
        (best.0.saturating_sub(1)) as f64 * half_pi / 90.0,
        ((best.0 + 1).min(90)) as f64 * half_pi / 90.0,
    );
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - r * (hi - lo);
    let mut x2 = lo + r * (hi - lo);
    let (mut f1, mut f2) = (m(x1)?.abs(), m(x2)?.abs());
    while hi - lo > 1e-9 {
        if f1 > f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = m(x1)?.abs();
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = m(x2)?.abs();
        }
    }
    let t = 0.5 * (lo + hi);
    let v = m(t)?;
    if v.abs() >= best.1.abs() {
        Ok((t, v))
    } else {
        Ok((best.0 as f64 * half_pi / 90.0, best.1))
    }
}

/// Standard gravitational parameter of the Earth, m³/s² (IERS/WGS 84).
pub const MU_EARTH: f64 = 3.986_004_418e14;
/// Equatorial radius of the Earth, m (WGS 84).
pub const R_EARTH: f64 = 6_378_137.0;

/// Circular-orbit angular rate ω_c = √(μ/r³) at altitude `altitude` m above R_EARTH.
///
/// # Errors
/// [`SolarError::BadParameter`] for a negative or non-finite altitude.
pub fn orbit_rate(altitude: f64) -> Result<f64, SolarError> {
    if !(altitude.is_finite() && altitude >= 0.0) {
        return Err(SolarError::BadParameter {
            name: "altitude",
            what: "finite and >= 0 m",
            value: altitude,
        });
    }
    let r = R_EARTH + altitude;
    Ok((MU_EARTH / (r * r * r)).sqrt())
}

/// Gravity-gradient pitch moment on a rigid thin beam along the local vertical, per metre of
/// width: `M = −3 ω_c² J sin θ cos θ`, `J = ρ_A l³/12` (ρ_A the mass per unit area, kg/m²), θ the
/// pitch from the local vertical (the restoring moment of eq 4.23's `θ″ + 3θ`, before
/// linearisation).
///
/// # Errors
/// [`SolarError::BadParameter`] / [`SolarError::BadLength`] for non-positive or non-finite inputs.
pub fn gravity_gradient_moment(
    length: f64,
    areal_density: f64,
    orbit_rate: f64,
    pitch: f64,
) -> Result<f64, SolarError> {
    if !(length.is_finite() && length > 0.0) {
        return Err(SolarError::BadLength(length));
    }
    for (name, v) in [("areal density", areal_density), ("orbit rate", orbit_rate)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(SolarError::BadParameter {
                name,
                what: "positive and finite",
                value: v,
            });
        }
    }
    if !pitch.is_finite() {
        return Err(SolarError::BadParameter {
            name: "pitch",
            what: "finite",
            value: pitch,
        });
    }
    let j = areal_density * length.powi(3) / 12.0;
    Ok(-3.0 * orbit_rate * orbit_rate * j * pitch.sin() * pitch.cos())
}

/// The disturbance model of eq 4.16 for one deflected beam and reflectivity: the largest moment
/// magnitudes over θ ∈ [0°, 90°] for the completely absorbing (N_am) and completely reflecting
/// (N_rm) surface, and `N_m = N_am + εᵣ (N_rm − N_am)`.
///
/// The report calls N_am, N_rm "maximum moment per unit deflection" and evaluates them at a tip
/// deflection of 1 m; here they are the maxima at the beam's own deflection (divide by δ₀ for the
/// per-metre figure; to first order they are linear in δ₀: N_am = h₀lδ₀/2, N_rm ≈ 2h₀lδ₀). Note
/// that eq 4.16's torque model N = N_m sin θ cos θ, with N_m the maximum, peaks at N_m/2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DisturbanceModel {
    /// max |M_a| (N·m/m).
    pub n_am: f64,
    /// Where (rad).
    pub theta_am: f64,
    /// max |M_r| (N·m/m).
    pub n_rm: f64,
    /// Where (rad).
    pub theta_rm: f64,
    /// εᵣ.
    pub reflectivity: f64,
    /// N_m = N_am + εᵣ (N_rm − N_am) (N·m/m).
    pub n_m: f64,
}

impl DisturbanceModel {
    /// The model for `beam` with reflectivity εᵣ.
    ///
    /// # Errors
    /// As [`DeflectedBeam::load`].
    pub fn new(beam: &DeflectedBeam, reflectivity: f64, h0: f64) -> Result<Self, SolarError> {
        check_inputs(0.0, reflectivity, h0)?;
        let (theta_am, a) = moment_maximum(beam, Surface::Absorbing, h0)?;
        let (theta_rm, r) = moment_maximum(beam, Surface::Reflecting, h0)?;
        let (n_am, n_rm) = (a.abs(), r.abs());
        Ok(DisturbanceModel {
            n_am,
            theta_am,
            n_rm,
            theta_rm,
            reflectivity,
            n_m: n_am + reflectivity * (n_rm - n_am),
        })
    }
}
