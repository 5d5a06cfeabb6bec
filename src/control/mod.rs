//! Numerical controllability of a pair `(A, B)`: the Kalman rank test (eq 2), the PBH test
//! (eq 3) with margins and a distance-to-uncontrollability estimate, the orthogonal
//! controllability staircase (the default verdict), and the second-order reduction theorem
//! (NASA CR-169360 Chapter III §I–II, eqs 1–15).
//!
//! Why three tests: the Kalman matrix is exponentially ill-conditioned (NumPy's rank of it is
//! wrong for random standard-normal single-input pairs from n = 20 on, measured in
//! `benches/peers`); PBH needs the eigenvalues, which carry errors of `ε · cond(λ)`; the
//! staircase uses orthogonal transformations only and is the verdict's backbone, with PBH
//! margins at refined eigenvalues settling the rank decisions it cannot tell from rounding
//! noise, and left-eigenvector certificates catching the modes a backward-stable staircase can
//! still miss (see [`ControllabilityOptions::modal_check`]).

pub mod carex;
mod lqr;
mod modal;
mod pbh;
mod place;
mod riccati;
mod second_order;
mod staircase;

pub use lqr::prescribed_stability;
pub(crate) use modal::modal_open_loop;
pub use modal::{
    closed_loop_matrices, damping_ratio, modal_controllability, modal_decoupling, spillover,
    state_feedback_decoupling, ClosedLoopMatrices, ControlError, CoordinateDecoupling,
    ModalCluster, ModalControllability, ModalControllabilityOptions, ModalDecoupling, ModalModel,
    ModeTarget, Spillover, SpilloverPole,
};
pub use pbh::{
    distance_estimate, distance_estimate_from_pbh, kalman_rank, pbh, pbh_margin_at,
    DistanceEstimate, Pbh,
};
pub use place::{ackermann, place, PlaceError, PlaceOptions, Placement, PlacementSummary};
pub use riccati::{
    care, CareMethod, CareOptions, CareSolution, CareSummary, NewtonStep, RiccatiError,
};
pub use second_order::{second_order_controllability, second_order_pair, SecondOrder};
pub use staircase::{
    controllability, Arbiter, Controllability, ControllabilityOptions, RankDecision,
};

use faer::MatRef;

/// The PBH threshold factor (margins ≤ factor · n · ε · ‖[A, B]‖ count as zero), for kernels
/// outside this module that make the same judgement (the Riccati solvers' stabilizability test).
pub(crate) fn pbh_factor() -> f64 {
    pbh::PBH_FACTOR
}

use crate::linalg::{check_finite, max_abs, LinalgError};

/// Validates a pair: A square and non-empty, B with n rows, all entries finite.
pub(crate) fn check_pair(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<(), LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::NotSquare {
            what: "state matrix A",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    if a.nrows() == 0 {
        return Err(LinalgError::Empty {
            what: "state matrix A",
        });
    }
    if b.nrows() != a.nrows() {
        return Err(LinalgError::ShapeMismatch {
            what: "input matrix B",
            expected: format!("{} rows (the order of A)", a.nrows()),
            found: format!("{} rows", b.nrows()),
        });
    }
    check_finite(a, "state matrix A")?;
    check_finite(b, "input matrix B")?;
    Ok(())
}

/// Frobenius norm, scaled so that the squares neither overflow nor underflow.
pub(crate) fn frobenius(a: MatRef<'_, f64>) -> f64 {
    let m = max_abs(a);
    if m == 0.0 {
        return 0.0;
    }
    let mut s = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let x = a[(i, j)] / m;
            s += x * x;
        }
    }
    m * s.sqrt()
}

/// Moore–Penrose pseudo-inverse by the thin SVD (faer): `V₁Σ₁⁻¹U₁ᵀ` over the first `rank`
/// singular values when the caller knows the rank, else over those above `max(r, c) · ε · σ₁`;
/// with the rank used.
pub(crate) fn pseudo_inverse(
    a: MatRef<'_, f64>,
    rank: Option<usize>,
) -> Result<(faer::Mat<f64>, usize), LinalgError> {
    let (r, c) = (a.nrows(), a.ncols());
    if r == 0 || c == 0 {
        return Ok((faer::Mat::zeros(c, r), 0));
    }
    let svd = a.thin_svd().map_err(|_| LinalgError::NoConvergence {
        what: "pseudo-inverse singular value decomposition",
        block: None,
    })?;
    let (u, s, v) = (svd.U(), svd.S(), svd.V());
    let k = r.min(c);
    let rank = rank.map(|q| q.min(k)).unwrap_or_else(|| {
        let tol = r.max(c) as f64 * f64::EPSILON * s[0];
        (0..k).filter(|&t| s[t] > tol).count()
    });
    Ok((
        faer::Mat::from_fn(c, r, |p, q| {
            (0..rank).map(|t| v[(p, t)] * u[(q, t)] / s[t]).sum::<f64>()
        }),
        rank,
    ))
}
