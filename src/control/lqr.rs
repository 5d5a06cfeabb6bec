//! ORACLS's "pole clustering": the linear regulator (NASA CR-169360 Chapter II §IV eq 7) with a
//! prescribed degree of stability. The plain regulator's gain is [`care`]'s `k`.

use faer::{c64, Mat, MatRef};

use super::{care, CareOptions, CareOutcome, ControlError};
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
