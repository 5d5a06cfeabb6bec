//! Numerical rank by the singular value decomposition, with an auditable tolerance.

use serde::Serialize;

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

/// The evidence that the singular values are those of the matrix: the backward error of faer's
/// SVD, and whether the check sent the computation to the QR-iteration SVD instead.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize)]
pub struct SvdCheck {
    /// `max(‖AV − UΣ‖_F / ‖A‖_F, ‖UᵀU − I‖_F, ‖VᵀV − I‖_F)` of faer's thin SVD.
    pub backward_error: f64,
    /// The acceptance bound, `32 · max(m, n) · ε`.
    pub bound: f64,
    /// faer's SVD failed the check (or did not converge), and the singular values are
    /// nalgebra's Golub–Kahan–Reinsch QR iteration's.
    pub fallback: bool,
}

/// The singular values (non-increasing) of `a`, whose entries must be finite, from faer's thin
/// SVD after checking its backward error and the orthonormality of its singular vectors, or —
/// when the check fails — from nalgebra's QR-iteration SVD.
///
/// faer 0.24's SVD can return a singular value far from any of the matrix's: on a 300 × 300
/// sparse matrix with generic values (`proptests/structure.rs`) it returns σ₂₂₅ = 9.6 · 10⁻⁵
/// where the matrix has rank 224 (σ₂₂₅ ≈ 10⁻¹⁵ by nalgebra, by the transposed matrix, and by
/// the exact rank over a prime field), with ‖Av − σu‖ = 3.5 · 10⁻⁵ for that triplet: a failure
/// of the divide-and-conquer kind LAPACK's gesdd also has. The check costs three matrix
/// products on top of the SVD with vectors; a correct SVD passes it with a wide margin
/// (backward errors of a few ε).
pub(crate) fn checked_singular_values(
    a: faer::MatRef<'_, f64>,
) -> Result<(Vec<f64>, SvdCheck), LinalgError> {
    let (m, n) = (a.nrows(), a.ncols());
    let bound = 32.0 * m.max(n) as f64 * f64::EPSILON;
    let backward_error = match a.thin_svd() {
        Ok(svd) => {
            let (u, v) = (svd.U(), svd.V());
            let k = m.min(n);
            let sv: Vec<f64> = (0..k).map(|i| svd.S()[i]).collect();
            let mut r = a * v;
            for j in 0..k {
                for i in 0..m {
                    r[(i, j)] -= u[(i, j)] * sv[j];
                }
            }
            let norm_a = a.norm_l2();
            let residual = if norm_a > 0.0 {
                r.norm_l2() / norm_a
            } else {
                r.norm_l2()
            };
            let off_identity = |g: faer::Mat<f64>| {
                let mut s = 0.0f64;
                for j in 0..g.ncols() {
                    for i in 0..g.nrows() {
                        let d = g[(i, j)] - if i == j { 1.0 } else { 0.0 };
                        s += d * d;
                    }
                }
                s.sqrt()
            };
            let e = residual
                .max(off_identity(u.transpose() * u))
                .max(off_identity(v.transpose() * v));
            if e <= bound && sv.iter().all(|x| x.is_finite()) {
                return Ok((
                    sv,
                    SvdCheck {
                        backward_error: e,
                        bound,
                        fallback: false,
                    },
                ));
            }
            e
        }
        Err(_) => f64::INFINITY,
    };
    let dm = nalgebra::DMatrix::<f64>::from_fn(m, n, |i, j| a[(i, j)]);
    let svd = nalgebra::linalg::SVD::try_new(dm, false, false, f64::EPSILON, 0).ok_or(
        LinalgError::NoConvergence {
            what: "singular value decomposition",
            block: None,
        },
    )?;
    let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    sv.sort_by(|x, y| y.total_cmp(x));
    Ok((
        sv,
        SvdCheck {
            backward_error,
            bound,
            fallback: true,
        },
    ))
}

/// Numerical rank of a dense `m × n` matrix by the SVD (faer), with the tolerance policy `tol`.
///
/// # Numerical behaviour
/// The SVD is backward stable: the computed σᵢ are exact for a matrix within `≈ ε‖A‖₂` of `A`
/// — checked, not assumed: faer's SVD is accepted only when its backward error and the
/// orthonormality of its vectors are within `32 max(m, n) ε`, and otherwise the singular values
/// come from nalgebra's QR iteration (`svd_check` says which) — so a rank decision is only meaningful at thresholds above `max(m, n) · ε · σ₁`. Unlike the
/// normal-equations route (eigenvalues of `AᵀA`), which squares the condition number and loses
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
        let (sv, check) = checked_singular_values(scaled.as_ref())?;
        (sv.into_iter().map(|v| ldexp(v, -k)).collect(), check)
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
