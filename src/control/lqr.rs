//! ORACLS's "pole clustering": the linear regulator (NASA CR-169360 Chapter II §IV eq 7) with a
//! prescribed degree of stability, and its discrete-time twin (a prescribed stability radius).
//! The plain regulators' gains are [`care`]'s and [`dare`]'s `k`.

use faer::{c64, Mat, MatRef};

use super::{care, dare, CareOptions, CareOutcome, ControlError, DareOptions, DareOutcome};
use crate::linalg::dense_eigenvalues;

/// Gains that place every closed-loop eigenvalue left of `−α` (ORACLS's pole clustering, the
/// prescribed degree of stability of Anderson & Moore): the LQR design for `A + αI`, whose
/// closed loop `A + αI − BK` is stable, so `A − BK` has every eigenvalue with `Re λ < −α`. It
/// minimises `∫ e^{2αt}(xᵀQx + uᵀRu)`.
///
/// # When the eigenvalues land on one line
/// With `Q = 0` the stabilizing solution of the shifted equation reflects every eigenvalue of
/// `A + αI` that lies in the right half plane across the imaginary axis and leaves the others:
/// an eigenvalue λ of A with `Re λ > −α` moves to `−2α − λ̄`. For an undamped structure
/// (λ = ±iω) every closed-loop eigenvalue is then `−2α ± iω`: all on the line `Re = −2α`,
/// parallel to the imaginary axis, at the open-loop frequencies — the report's description
/// (property-tested in `proptests/riccati.rs`). It needs every mode controllable; with damping
/// `ζω < α` the modes land at `−2α + ζω`, and a mode already left of `−α` stays where it is.
/// With `Q ≠ 0` the eigenvalues move further left and off the line.
///
/// The returned `closed_loop_eigenvalues` are those of `A − BK` (unshifted); the residual is that
/// of the shifted equation.
///
/// # Errors
/// [`ControlError::Linalg`] for a negative or non-finite α, and as [`care`] (with
/// `Q = 0`, a mode of A on `Re λ = −α` is a Hamiltonian eigenvalue on the axis).
pub fn prescribed_stability(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    alpha: f64,
    opts: &CareOptions,
) -> Result<CareOutcome, ControlError> {
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(crate::linalg::LinalgError::BadTolerance {
            what: "degree of stability alpha",
            value: alpha,
        }
        .into());
    }
    let n = a.nrows();
    let shifted = Mat::from_fn(n, a.ncols(), |i, j| {
        a[(i, j)] + if i == j { alpha } else { 0.0 }
    });
    let mut sol = care(shifted.as_ref(), b, q, r, None, opts)?;
    let acl = a - b * &sol.k;
    let ev: Vec<c64> = dense_eigenvalues(acl.as_ref())?;
    sol.closed_loop_eigenvalues = ev;
    Ok(sol)
}

/// The discrete-time twin of [`prescribed_stability`]: gains that place every closed-loop
/// eigenvalue of `x⁺ = Ax + Bu` inside the circle `|λ| < ρ` — the regulator of the scaled
/// system `(A/ρ, B/ρ)`, which minimises `Σ ρ^{−2k}(xₖᵀQxₖ + uₖᵀRuₖ)`: with `x̃ₖ = ρ^{−k}xₖ`,
/// `ũₖ = ρ^{−k}uₖ` the scaled system is `x̃⁺ = (A/ρ)x̃ + (B/ρ)ũ`, its [`dare`] closed loop
/// `(A − BK)/ρ` is Schur stable, so every eigenvalue of `A − BK` has `|λ| < ρ`. ρ = 1 is the
/// plain discrete LQR ([`dare`]'s `k`); ρ < 1 a prescribed decay rate per step.
///
/// The returned `closed_loop_eigenvalues` are those of `A − BK` (unscaled); the residual is
/// that of the scaled equation.
///
/// # Errors
/// [`ControlError::Linalg`] for a radius that is not finite and positive, and as [`dare`] (a
/// mode of A on `|λ| = ρ` that the weights do not see is a pencil eigenvalue on the circle).
pub fn prescribed_stability_discrete(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    radius: f64,
    opts: &DareOptions,
) -> Result<DareOutcome, ControlError> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(crate::linalg::LinalgError::BadTolerance {
            what: "stability radius rho",
            value: radius,
        }
        .into());
    }
    let (sa, sb) = (a / radius, b / radius);
    let mut sol = dare(sa.as_ref(), sb.as_ref(), q, r, None, opts)?;
    let acl = a - b * &sol.k;
    sol.closed_loop_eigenvalues = dense_eigenvalues(acl.as_ref())?;
    Ok(sol)
}
