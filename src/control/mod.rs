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

mod actuators;
mod balanced;
pub mod carex;
mod dare;
pub mod darex;
mod lqr;
mod modal;
mod norms;
mod pbh;
mod place;
mod riccati;
mod second_order;
mod staircase;

pub use actuators::{
    modal_actuators, ActuatorsNumerical, ActuatorsStructural, ModalActuatorsOptions,
    ModalActuatorsOutcome,
};
pub use balanced::{
    balanced_reduction, discrete_gramians, gramians, Gramians, ReductionMethod, ReductionOptions,
    ReductionOutcome, StabilityEvidence, TimeDomain,
};
pub use dare::{dare, DareOptions, DareOutcome, DareRoute};
pub use lqr::{prescribed_stability, prescribed_stability_discrete};
pub(crate) use modal::modal_open_loop;
pub use modal::{
    closed_loop_matrices, damping_ratio, modal_controllability, modal_decoupling, spillover,
    state_feedback_decoupling, ClosedLoopMatrices, CoordinateDecouplingOutcome, ModalCluster,
    ModalControllabilityOptions, ModalControllabilityOutcome, ModalDecouplingOutcome, ModalModel,
    ModeTarget, SpilloverOutcome, SpilloverPole,
};
pub use norms::{
    frequency_response, h2_norm, hinf_norm, modal_frequency_response, FrequencyResponse, H2Outcome,
    HinfOptions, HinfOutcome, ModalSensor, CROSSING, IMAGINARY_AXIS, NEAR_D_GAP,
};
pub use pbh::{
    distance_estimate, distance_estimate_from_pbh, kalman_rank, pbh, pbh_margin_at,
    DistanceOutcome, PbhOutcome,
};
pub use place::{place, PlaceMethod, PlaceOptions, PlaceOutcome};
pub use riccati::{
    care, CareErrorEstimate, CareMethod, CareOptions, CareOutcome, NewtonStep, ResidualPrecision,
    DD_AUTO_MAX_ORDER, EXTENDED_STEPS, SEP_POWER_STEPS,
};
pub use second_order::{second_order_controllability, second_order_pair, SecondOrderOutcome};
pub use staircase::{
    controllability, Arbiter, ControllabilityOptions, ControllabilityOutcome, RankDecision,
};

use faer::MatRef;

/// Errors of the control kernels: controllability, Riccati equations and LQR, pole placement,
/// modal decoupling and spillover. Each names its cause and where it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// Invalid matrices, or a decomposition that failed.
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// A structural test's failure (a bad pattern or threshold).
    #[error(transparent)]
    Structure(#[from] crate::structure::StructureError),
    /// Modal data that cannot be addressed as asked (a grid the model lacks, a mode out of
    /// range).
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// A matrix that must be symmetric positive definite (a mass matrix, the input weight R) is
    /// not, or is numerically singular.
    #[error("{what} must be symmetric positive definite: {why}")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// What the factorisation found.
        why: String,
    },
    /// Q (or Q − NR⁻¹Nᵀ) is not symmetric.
    #[error(
        "{what} must be symmetric: entry ({row}, {col}) is {a} but ({col}, {row}) is {b} (0-based)"
    )]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// Row.
        row: usize,
        /// Column.
        col: usize,
        /// (row, col).
        a: f64,
        /// (col, row).
        b: f64,
    },
    /// More targets than modes, or none.
    #[error("{found} targets were given for {available} modes/coordinates: give between 1 and {available}")]
    TargetCount {
        /// Modes or coordinates available.
        available: usize,
        /// Targets given.
        found: usize,
    },
    /// A damping ratio or frequency out of range.
    #[error("target {index} (0-based): {what} = {value} is invalid ({why})")]
    BadTarget {
        /// 0-based target.
        index: usize,
        /// Which field.
        what: &'static str,
        /// The value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
    /// A rigid (zero-frequency) mode, or a coordinate, without a target frequency.
    #[error("target {index} (0-based): a closed-loop frequency is needed (the open-loop frequency is {open_loop}: a rigid mode has none to keep)")]
    FrequencyNeeded {
        /// 0-based target.
        index: usize,
        /// The open-loop frequency (rad/s).
        open_loop: f64,
    },
    /// A retained mode no actuator moves: no modal force can be commanded.
    #[error("mode {mode} (0-based) is not actuated: its row of the modal input matrix is zero to working precision (norm {norm:e})")]
    ModeNotActuated {
        /// 0-based mode.
        mode: usize,
        /// Norm of its row of φᵀE.
        norm: f64,
    },
    /// The sensors cannot tell the retained modes apart.
    #[error("the sensors see the {retained} retained modes with rank {rank} only: at least {retained} independent sensor readings of those modes are needed")]
    SensorsRankDeficient {
        /// Retained modes.
        retained: usize,
        /// Rank of the sensor readings of the retained modes.
        rank: usize,
    },
    /// Inconsistent shapes.
    #[error("{what}: expected {expected}, found {found}")]
    Shape {
        /// Which operand.
        what: &'static str,
        /// Expected.
        expected: String,
        /// Found.
        found: String,
    },
    /// An eigenvalue of A with Re λ ≥ 0 (continuous time) or |λ| ≥ 1 (discrete time) is not
    /// controllable: no gain stabilizes the closed loop.
    #[error("(A, B) is not stabilizable: the eigenvalue {re} {im:+}i of A has PBH margin {margin:e} (<= {tol:e}), so no feedback moves it")]
    NotStabilizable {
        /// Re λ.
        re: f64,
        /// Im λ.
        im: f64,
        /// σ_min[A − λI, B].
        margin: f64,
        /// The threshold.
        tol: f64,
    },
    /// An eigenvalue of Ã on the imaginary axis is unobservable through Q̃ (Q̃ ⪰ 0): it stays
    /// an eigenvalue of the Hamiltonian on the axis.
    #[error("(Q, A) is not detectable: the eigenvalue {re} {im:+}i of A - B R^-1 N^T lies on the imaginary axis and has margin {margin:e} (<= {tol:e}) against Q - N R^-1 N^T: the cost does not see it, so no stabilizing solution exists (add cost on it, or use a prescribed degree of stability)")]
    NotDetectable {
        /// Re λ.
        re: f64,
        /// Im λ.
        im: f64,
        /// σ_min[Ãᵀ − λ̄I, Q̃].
        margin: f64,
        /// The threshold.
        tol: f64,
    },
    /// The Hamiltonian has an eigenvalue on (or numerically on) the imaginary axis.
    #[error("the Hamiltonian matrix has the eigenvalue {re:e} {im:+e}i on the imaginary axis (|Re| <= {tol:e}): no stabilizing solution (undamped modes with no cost on them? use a prescribed degree of stability)")]
    ImaginaryAxis {
        /// Re λ.
        re: f64,
        /// Im λ.
        im: f64,
        /// The threshold.
        tol: f64,
    },
    /// The symplectic pencil of a discrete Riccati equation has an eigenvalue on (or
    /// numerically on) the unit circle: no stabilizing solution exists, or none is computable.
    #[error("the symplectic pencil has the eigenvalue {re:e} {im:+e}i on the unit circle (||lambda| - 1| <= {tol:e}): no stabilizing solution (an undamped or marginal mode with no cost on it?)")]
    UnitCircle {
        /// Re λ.
        re: f64,
        /// Im λ.
        im: f64,
        /// The threshold on `||λ| − 1|`.
        tol: f64,
    },
    /// The computed solution of a discrete Riccati equation leaves an eigenvalue of A − BK on
    /// or outside the unit circle: refused rather than returned.
    #[error("the computed solution does not stabilize A - B K (an eigenvalue has modulus {max_abs:e} >= 1): the problem is too ill-conditioned for double precision")]
    NotSchurStable {
        /// The largest closed-loop modulus.
        max_abs: f64,
    },
    /// The sign iteration stalled: the Hamiltonian has an eigenvalue numerically on the axis
    /// (typically a defective one, which the eigenvalue solver places √ε off the axis).
    #[error("the matrix sign iteration stalled after {iterations} iterations: the Hamiltonian eigenvalue {re:e} {im:+e}i is numerically on the imaginary axis, so there is no (computable) stabilizing solution")]
    SignStalled {
        /// Re λ of the Hamiltonian eigenvalue closest to the axis.
        re: f64,
        /// Im λ.
        im: f64,
        /// Iterations made.
        iterations: usize,
    },
    /// The given initial gain does not stabilize A − BK₀.
    #[error("the initial gain does not stabilize A - B K0: an eigenvalue has real part {max_re}")]
    InitialGainNotStabilizing {
        /// The largest real part.
        max_re: f64,
    },
    /// Every Hankel singular value is zero (B or C zero, or no input reaches a state any
    /// output sees): there is nothing to reduce.
    #[error("every Hankel singular value is 0 (no state is both reached by an input and seen by an output): the transfer function is D alone, nothing to reduce")]
    ZeroModel,
    /// The requested reduced order separates two nearly equal Hankel singular values: the
    /// stability of the reduced model and the error bound need `σ_r > σ_{r+1}`.
    #[error("reduced order {order} splits the Hankel singular values {kept:e} (kept) and {discarded:e} (discarded), equal to sqrt(eps): keep both or neither (a lightly damped mode's pair)")]
    OrderSplitsCluster {
        /// The order requested.
        order: usize,
        /// The last σ kept.
        kept: f64,
        /// The first σ discarded.
        discarded: f64,
    },
    /// A discrete-time A has an eigenvalue on or outside the unit circle: the Gramians (sums
    /// over all steps) do not exist.
    #[error("A is not Schur stable: its spectral radius {radius:e} is >= 1, so the discrete Gramians are not defined")]
    NotDiscreteStable {
        /// The spectral radius.
        radius: f64,
    },
    /// A has an eigenvalue in the closed right half-plane: the Gramians (integrals over all
    /// time) do not exist.
    #[error("A is not stable: an eigenvalue has real part {max_re:e} >= 0, so the Gramians are not defined (reduce the stable part, or shift A)")]
    NotStable {
        /// The largest real part.
        max_re: f64,
    },
    /// An iteration did not converge.
    #[error("{what} did not converge in {iterations} iterations (last relative change or residual {last:e})")]
    NoConvergence {
        /// Which iteration.
        what: &'static str,
        /// Iterations made.
        iterations: usize,
        /// The last measure.
        last: f64,
    },
    /// The computed X does not stabilize the closed loop (ill-conditioning at the limit of
    /// double precision): refused rather than returned.
    #[error("the computed solution does not stabilize A - B K (an eigenvalue has real part {max_re:e}): the problem is too ill-conditioned for double precision")]
    NotStabilizing {
        /// The largest closed-loop real part.
        max_re: f64,
    },
    /// The number of poles is not the order of A.
    #[error("{found} poles were given, but A has order {expected}: give one pole per state")]
    PoleCount {
        /// The order of A.
        expected: usize,
        /// Poles given.
        found: usize,
    },
    /// A NaN or infinite pole.
    #[error("pole {index} (0-based) is not finite")]
    NonFinitePole {
        /// 0-based index in the list given.
        index: usize,
    },
    /// A complex pole without its conjugate (a real gain gives a real closed loop).
    #[error("pole {index} (0-based) = {re} {im:+}i has no conjugate in the list: complex poles must come in conjugate pairs")]
    UnpairedComplex {
        /// 0-based index in the list given.
        index: usize,
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// A pole repeated more often than the rank of B: state feedback cannot give an eigenvalue
    /// more independent eigenvectors than there are independent inputs.
    #[error("pole {re} {im:+}i is requested {multiplicity} times, but rank(B) = {rank_b}: a pole's multiplicity cannot exceed the rank of B")]
    Multiplicity {
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
        /// Times requested.
        multiplicity: usize,
        /// Numerical rank of B.
        rank_b: usize,
    },
    /// (A, B) is not controllable: the uncontrollable eigenvalues cannot be moved.
    #[error("(A, B) is not controllable ({controllable_dim} of {n} states reachable; uncontrollable eigenvalues {uncontrollable:?}): those eigenvalues stay where they are whatever the gain")]
    NotControllable {
        /// Dimension of the controllable subspace.
        controllable_dim: usize,
        /// Order of A.
        n: usize,
        /// Uncontrollable eigenvalues as `[re, im]`.
        uncontrollable: Vec<[f64; 2]>,
    },
    /// Ackermann's formula needs one input.
    #[error("Ackermann's formula is for a single input, but B has {inputs} columns: use the robust (KNV) method")]
    SingleInputOnly {
        /// Columns of B.
        inputs: usize,
    },
    /// The eigenvector matrix the method built is singular to working precision.
    #[error("the closed-loop eigenvector matrix is singular to working precision (reciprocal condition {rcond:e}): the requested poles are too close together for this pair")]
    SingularEigenvectors {
        /// Estimated reciprocal condition number.
        rcond: f64,
    },
    /// The computed gain does not place a pole to the tolerance: the problem is too ill
    /// conditioned (see the sensitivity).
    #[error("pole {index} (0-based) was requested at {requested_re} {requested_im:+}i but the closed loop has {achieved_re} {achieved_im:+}i (error {error:e} > tolerance {tolerance:e}; eigenvalue sensitivity {sensitivity:e})")]
    Inaccurate {
        /// 0-based index in the list given.
        index: usize,
        /// Requested, real part.
        requested_re: f64,
        /// Requested, imaginary part.
        requested_im: f64,
        /// Achieved, real part.
        achieved_re: f64,
        /// Achieved, imaginary part.
        achieved_im: f64,
        /// Distance.
        error: f64,
        /// The tolerance it exceeded.
        tolerance: f64,
        /// Condition number of the pole (‖x‖‖y‖/|yᴴx|).
        sensitivity: f64,
    },
}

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
    let svd =
        crate::linalg::svd::thin_svd_checked(a, "pseudo-inverse singular value decomposition")?;
    let (u, s, v) = (&svd.u, &svd.s, &svd.v);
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
