//! Numerical rank by the singular value decomposition, with an auditable tolerance.

use serde::Serialize;

use super::svd::{thin_svd_checked, SvdCheck};
use super::{check_finite, ldexp, max_abs, pow2_exponent, scaled_by_pow2, LinalgError};

/// How the rank threshold on the singular values is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum RankTolerance {
    /// `σᵢ > max(m, n) · ε · σ₁` — the LAPACK / NumPy `matrix_rank` default: singular values below
    /// the backward error of the SVD itself cannot be told from zero.
    #[default]
    Default,
    /// `σᵢ > tol` for the given absolute `tol ≥ 0`.
    Absolute(f64),
    /// `σᵢ > r · σ₁` for the given relative `r ≥ 0`.
    Relative(f64),
}

/// The numerical rank and everything needed to audit the decision.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RankOutcome {
    /// The numerical rank: the number of singular values above `threshold`.
    pub rank: usize,
    /// All singular values, non-increasing.
    pub singular_values: Vec<f64>,
    /// The absolute threshold used.
    pub threshold: f64,
    /// The gap ratio `σ_rank / σ_{rank+1}` at the decision (∞ when there is no next value, or it
    /// is zero): a large gap means a robust decision, a ratio near 1 a marginal one.
    pub gap: f64,
    /// The check of the SVD the singular values come from.
    pub svd_check: SvdCheck,
}

/// Numerical rank of a dense `m × n` matrix by the SVD (faer), with the tolerance policy `tol`.
///
/// # Numerical behaviour
/// The SVD is backward stable: the computed σᵢ are exact for a matrix within `≈ ε‖A‖₂` of `A`
/// — checked, not assumed: faer's SVD is accepted only when its backward error and the
/// orthonormality of its vectors are within `32 max(m, n) ε`, and otherwise the singular values
/// come from faer's SVD of the transpose, checked too, or nalgebra's QR iteration (`svd_check`
/// says which) — so a rank decision is only meaningful at thresholds above
/// `max(m, n) · ε · σ₁`. Unlike the normal-equations route (eigenvalues of `AᵀA`), which squares the condition number and loses
/// every singular value below `√ε · σ₁`, this keeps singular values down to `ε · σ₁`
/// (NASA CR-169360 Chapter III eqs 6–7).
///
/// The matrix is first scaled by an exact power of two so that its largest entry lies in
/// `[0.5, 1)`: faer's SVD is wrong below about 1e-160 and fails above about 1e200 without it
/// (measured; see `pow2_exponent`).
///
/// # Complexity
/// O(m n min(m, n)): the SVD with vectors and three products for its check.
///
/// # Errors
/// [`LinalgError::NonFinite`] for NaN/±Inf, [`LinalgError::BadTolerance`] for a negative or
/// non-finite tolerance, [`LinalgError::NoConvergence`] if the SVD fails.
///
/// # Examples
/// ```
/// use flexspace::linalg::{numerical_rank, RankTolerance};
/// let a = faer::mat![[1.0, 2.0], [2.0, 4.0]];
/// assert_eq!(numerical_rank(a.as_ref(), RankTolerance::Default).unwrap().rank, 1);
/// ```
pub fn numerical_rank(
    a: faer::MatRef<'_, f64>,
    tol: RankTolerance,
) -> Result<RankOutcome, LinalgError> {
    check_finite(a, "matrix")?;
    let (m, n) = (a.nrows(), a.ncols());
    let (sv, svd_check) = if m.min(n) == 0 {
        (Vec::new(), SvdCheck::default())
    } else {
        // Equilibrate by an exact power of two (see `pow2_exponent`), then undo it on σ.
        let k = pow2_exponent(max_abs(a));
        let scaled = scaled_by_pow2(a, k);
        let svd = thin_svd_checked(scaled.as_ref(), "singular value decomposition")?;
        (svd.s.into_iter().map(|v| ldexp(v, -k)).collect(), svd.check)
    };
    let s1 = sv.first().copied().unwrap_or(0.0);
    let threshold = match tol {
        RankTolerance::Default => m.max(n) as f64 * f64::EPSILON * s1,
        RankTolerance::Absolute(t) | RankTolerance::Relative(t) if !(t.is_finite() && t >= 0.0) => {
            return Err(LinalgError::BadTolerance {
                what: "rank tolerance",
                value: t,
            })
        }
        RankTolerance::Absolute(t) => t,
        RankTolerance::Relative(r) => r * s1,
    };
    let rank = sv.iter().filter(|&&s| s > threshold).count();
    let gap = match (rank.checked_sub(1).map(|k| sv[k]), sv.get(rank)) {
        (Some(a), Some(&b)) if b > 0.0 => a / b,
        _ => f64::INFINITY,
    };
    Ok(RankOutcome {
        rank,
        singular_values: sv,
        threshold,
        gap,
        svd_check,
    })
}
