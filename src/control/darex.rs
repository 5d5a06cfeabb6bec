//! The examples of the DAREX benchmark collection (Abels & Benner 1999, SLICOT routine BB02AD)
//! whose stabilizing solution is known in closed form, with that solution — for tests,
//! benchmarks and users measuring a discrete Riccati solver's forward error.
//!
//! Each example is the DARE `AᵀXA − X − AᵀXB(R + BᵀXB)⁻¹BᵀXA + Q = 0` (no cross term) as
//! BB02AD builds it (Q = CᵀQ₀C formed). The collection's other exactly-solved examples, 1.1
//! and 1.4, have a singular R, which [`dare`](super::dare) does not accept (it needs R⁻¹).
//!
//! # Reference
//! J. Abels and P. Benner, "DAREX — a collection of benchmark examples for discrete-time
//! algebraic Riccati equations (version 2.0)", SLICOT Working Note 1999-16 (1999).

use faer::Mat;

use super::ControlError;
use crate::linalg::LinalgError;

/// One DAREX example: the data and the exact stabilizing solution.
#[derive(Clone, Debug)]
pub struct DarexExample {
    /// A (n × n).
    pub a: Mat<f64>,
    /// B (n × m).
    pub b: Mat<f64>,
    /// Q (n × n).
    pub q: Mat<f64>,
    /// R (m × m).
    pub r: Mat<f64>,
    /// The exact stabilizing X, rounded once per entry.
    pub x: Mat<f64>,
}

fn positive(what: &'static str, v: f64) -> Result<(), ControlError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(LinalgError::BadTolerance { what, value: v }.into())
    }
}

fn mat<const R: usize, const C: usize>(v: [[f64; C]; R]) -> Mat<f64> {
    Mat::from_fn(R, C, |i, j| v[i][j])
}

/// DAREX 1.3 (Jonckheere 1981): `A = [[0, 1], [0, 0]]`, `B = e₂`, `Q = [[1, 2], [2, 4]]`,
/// `R = 1`; `X = [[1, 2], [2, 2 + √5]]`. (AᵀXA = diag(0, x₁₁) and AᵀXB = (0, x₁₂)ᵀ reduce the
/// equation to x₁₁ = 1, x₁₂ = 2 and x₂₂² − 4x₂₂ − 1 = 0.)
pub fn example_1_3() -> DarexExample {
    DarexExample {
        a: mat([[0.0, 1.0], [0.0, 0.0]]),
        b: mat([[0.0], [1.0]]),
        q: mat([[1.0, 2.0], [2.0, 4.0]]),
        r: mat([[1.0]]),
        x: mat([[1.0, 2.0], [2.0, 2.0 + 5f64.sqrt()]]),
    }
}

/// DAREX 2.1 (Laub 1979, Ex. 2; default r = 10⁶): `A = [[4, 3], [−4.5, −3.5]]`, `B = [1; −1]`,
/// `Q = ccᵀ`, c = (3, 2), `R = r`; `X = t·Q`, `t = (1 + √(1 + 4r))/2`. (cᵀA = cᵀ and cᵀB = 1,
/// so X = tccᵀ turns the equation into t² − t − r = 0.) A has the eigenvalues 1 and −½; the
/// condition of the equation grows with r.
///
/// # Errors
/// [`LinalgError::BadTolerance`] unless r is finite and > 0.
pub fn example_2_1(r: f64) -> Result<DarexExample, ControlError> {
    positive("DAREX 2.1 r (must be > 0)", r)?;
    let q = mat([[9.0, 6.0], [6.0, 4.0]]);
    let t = (1.0 + (1.0 + 4.0 * r).sqrt()) / 2.0;
    Ok(DarexExample {
        a: mat([[4.0, 3.0], [-4.5, -3.5]]),
        b: mat([[1.0], [-1.0]]),
        x: Mat::from_fn(2, 2, |i, j| t * q[(i, j)]),
        q,
        r: mat([[r]]),
    })
}

/// DAREX 2.3 (increasingly badly scaled as ε → ∞; default ε = 10⁶): `A = [[0, ε], [0, 0]]`,
/// `B = e₂`, `Q = I`, `R = 1`; `X = diag(1, 1 + ε²)` (AᵀXA = diag(0, ε²x₁₁), AᵀXB = 0).
///
/// # Errors
/// [`LinalgError::BadTolerance`] unless ε is finite.
pub fn example_2_3(eps: f64) -> Result<DarexExample, ControlError> {
    if !eps.is_finite() {
        return Err(LinalgError::BadTolerance {
            what: "DAREX 2.3 epsilon",
            value: eps,
        }
        .into());
    }
    Ok(DarexExample {
        a: mat([[0.0, eps], [0.0, 0.0]]),
        b: mat([[0.0], [1.0]]),
        q: Mat::identity(2, 2),
        r: mat([[1.0]]),
        x: mat([[1.0, 0.0], [0.0, 1.0 + eps * eps]]),
    })
}

/// DAREX 2.4 (Petkov et al. 1989; default ε = 10⁶): `A = V diag(0, 1, 3) V`,
/// `V = I − (2/3)𝟙𝟙ᵀ` (symmetric orthogonal), `B = I₃`, `Q = R = εI₃`;
/// `X = V diag(x(0), x(1), x(3)) V` with `x(a) = ε(a² + √(a⁴ + 4))/2`, the positive root of the
/// decoupled scalar equations `x² − a²εx − ε² = 0`.
///
/// # Errors
/// [`LinalgError::BadTolerance`] unless ε is finite and > 0.
pub fn example_2_4(eps: f64) -> Result<DarexExample, ControlError> {
    positive("DAREX 2.4 epsilon (must be > 0)", eps)?;
    let v = Mat::from_fn(3, 3, |i, j| f64::from(u8::from(i == j)) - 2.0 / 3.0);
    let diag = |d: [f64; 3]| Mat::from_fn(3, 3, |i, j| if i == j { d[i] } else { 0.0 });
    let x = |a: f64| eps * (a * a + (a.powi(4) + 4.0).sqrt()) / 2.0;
    Ok(DarexExample {
        a: &v * diag([0.0, 1.0, 3.0]) * &v,
        b: Mat::identity(3, 3),
        q: Mat::from_fn(3, 3, |i, j| if i == j { eps } else { 0.0 }),
        r: Mat::from_fn(3, 3, |i, j| if i == j { eps } else { 0.0 }),
        x: &v * diag([x(0.0), x(1.0), x(3.0)]) * &v,
    })
}

/// DAREX 2.5 (Pappas et al. 1980, paper machine; defaults τ = 10⁸, D = K = 1, r = 0.25):
/// n = 4, `A = αe₁e₁ᵀ + Σ eᵢ₊₁eᵢᵀ` with α = 1 − D/τ, `B = βe₁` with β = KD/τ, `Q = e₄e₄ᵀ`,
/// `R = r`; `X = diag(x, 1, 1, 1)` with x the positive root of
/// `β²x² − (r(α² − 1) + β²)x − r = 0`.
///
/// # Errors
/// [`LinalgError::BadTolerance`] unless τ, D, K are finite and non-zero and r > 0.
pub fn example_2_5(tau: f64, d: f64, k: f64, r: f64) -> Result<DarexExample, ControlError> {
    for (what, v) in [
        ("DAREX 2.5 tau (must be finite and non-zero)", tau),
        ("DAREX 2.5 D (must be finite and non-zero)", d),
        ("DAREX 2.5 K (must be finite and non-zero)", k),
    ] {
        if !v.is_finite() || v == 0.0 {
            return Err(LinalgError::BadTolerance { what, value: v }.into());
        }
    }
    positive("DAREX 2.5 r (must be > 0)", r)?;
    let t = d / tau;
    let (alpha, beta) = (1.0 - t, k * t);
    let b2 = beta * beta;
    let tt = r * (alpha + 1.0) * (alpha - 1.0) + b2;
    let x11 = (tt + (tt * tt + 4.0 * b2 * r).sqrt()) / (2.0 * b2);
    Ok(DarexExample {
        a: Mat::from_fn(4, 4, |i, j| {
            if i == 0 && j == 0 {
                alpha
            } else {
                f64::from(u8::from(i == j + 1))
            }
        }),
        b: Mat::from_fn(4, 1, |i, _| if i == 0 { beta } else { 0.0 }),
        q: Mat::from_fn(4, 4, |i, j| f64::from(u8::from(i == 3 && j == 3))),
        r: mat([[r]]),
        x: Mat::from_fn(4, 4, |i, j| match (i, j) {
            (0, 0) => x11,
            (i, j) if i == j => 1.0,
            _ => 0.0,
        }),
    })
}

/// DAREX 4.1 (Pappas et al. 1980, Ex. 3; scalable, default n = 100, r = 1): the upper shift
/// `A = Σ eᵢeᵢ₊₁ᵀ`, `B = eₙ`, `Q = I`, `R = r`; `X = diag(1, 2, …, n)` for every r
/// (AᵀXA = diag(0, 1, …, n − 1) and AᵀXB = 0).
///
/// # Errors
/// [`LinalgError::Empty`] for n = 0; [`LinalgError::BadTolerance`] unless r is finite and > 0.
pub fn example_4_1(n: usize, r: f64) -> Result<DarexExample, ControlError> {
    if n == 0 {
        return Err(LinalgError::Empty {
            what: "DAREX 4.1 (n = 0)",
        }
        .into());
    }
    positive("DAREX 4.1 r (must be > 0)", r)?;
    Ok(DarexExample {
        a: Mat::from_fn(n, n, |i, j| f64::from(u8::from(j == i + 1))),
        b: Mat::from_fn(n, 1, |i, _| f64::from(u8::from(i == n - 1))),
        q: Mat::identity(n, n),
        r: mat([[r]]),
        x: Mat::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 }),
    })
}
