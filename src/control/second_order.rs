//! Second-order structures `ẍ = A x + D′ ẋ + B u` (Chapter III eqs 8–15).

use super::ControlError;
use faer::{Mat, MatRef};
use serde::Serialize;

use super::{check_pair, controllability, ControllabilityOptions, ControllabilityOutcome};
use crate::linalg::{check_finite, LinalgError};

/// The first-order pair of eq 11: `Ā = [0 I; A D′]`, `B̄ = [0; B]`, states `[x; ẋ]`, for
/// `A = −M⁻¹K`, `D′ = −M⁻¹D`, `B = M⁻¹B_p` (see
/// [`second_order_to_state_space`](crate::model::second_order_to_state_space) to form them from
/// M, D, K). `d = None` means `D′ = 0`.
///
/// # Errors
/// Shape errors (A square, D′ of A's shape, B with n rows), empty A, NaN/Inf.
pub fn second_order_pair(
    a: MatRef<'_, f64>,
    d: Option<MatRef<'_, f64>>,
    b: MatRef<'_, f64>,
) -> Result<(Mat<f64>, Mat<f64>), ControlError> {
    check_pair(a, b)?;
    let n = a.nrows();
    if let Some(d) = d {
        if d.nrows() != n || d.ncols() != n {
            return Err(LinalgError::ShapeMismatch {
                what: "damping matrix D'",
                expected: format!("{n} x {n} (the shape of A)"),
                found: format!("{} x {}", d.nrows(), d.ncols()),
            }
            .into());
        }
        check_finite(d, "damping matrix D'")?;
    }
    let m = b.ncols();
    let abar = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => a[(i - n, j)],
        (false, false) => d.map_or(0.0, |d| d[(i - n, j - n)]),
    });
    let bbar = Mat::<f64>::from_fn(2 * n, m, |i, j| if i < n { 0.0 } else { b[(i - n, j)] });
    Ok((abar, bbar))
}

/// The outcome of [`second_order_controllability`].
#[derive(Clone, Debug, Serialize)]
pub struct SecondOrderOutcome {
    /// Whether the 2n-state pair `(Ā, B̄)` is controllable.
    pub controllable: bool,
    /// Dimension of its controllable subspace (out of 2n).
    pub controllable_dim: usize,
    /// Whether the reduction theorem was used (`D′ = 0`): the test ran on the n-state pair
    /// `(A, B)`, whose controllable subspace R gives `R ⊕ R` for `(Ā, B̄)`.
    pub reduced: bool,
    /// The staircase outcome of the pair actually tested (`(A, B)` when `reduced`).
    pub staircase: ControllabilityOutcome,
}

/// Controllability of the second-order structure `ẍ = A x + D′ ẋ + B u` (Chapter III eq 11).
///
/// With `D′ = 0` (absent or all zero) the theorem after eq 15 applies: `([0 I; A 0], [0; B])`
/// is controllable iff `(A, B)` is, and more precisely its controllable subspace is `R ⊕ R`
/// (positions and velocities) for the controllable subspace R of `(A, B)` — because `Ā² =
/// diag(A, A)` and the Kalman columns are `[0; AᵏB]` and `[AᵏB; 0]` (eq 14). So the test runs on
/// the n-state pair: 8× cheaper than the 2n-state staircase. With damping the general test runs
/// on `(Ā, B̄)`: damping that is not proportional (not a combination of the mass and stiffness
/// matrices) mixes the modes, and an actuator at a node of an undamped mode can then control it
/// — the report's "damping gives flexibility to the possible locations of the actuators"
/// (Chapter III abstract), shown on random structures in `proptests/control.rs`.
///
/// # Errors
/// As [`second_order_pair`] and [`controllability`].
pub fn second_order_controllability(
    a: MatRef<'_, f64>,
    d: Option<MatRef<'_, f64>>,
    b: MatRef<'_, f64>,
    opts: &ControllabilityOptions,
) -> Result<SecondOrderOutcome, ControlError> {
    let (abar, bbar) = second_order_pair(a, d, b)?;
    let undamped =
        d.is_none_or(|d| (0..d.ncols()).all(|j| (0..d.nrows()).all(|i| d[(i, j)] == 0.0)));
    if undamped {
        let c = controllability(a, b, opts)?;
        Ok(SecondOrderOutcome {
            controllable: c.controllable,
            controllable_dim: 2 * c.controllable_dim,
            reduced: true,
            staircase: c,
        })
    } else {
        let c = controllability(abar.as_ref(), bbar.as_ref(), opts)?;
        Ok(SecondOrderOutcome {
            controllable: c.controllable,
            controllable_dim: c.controllable_dim,
            reduced: false,
            staircase: c,
        })
    }
}
