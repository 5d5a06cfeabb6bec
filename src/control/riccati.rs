//! The continuous algebraic Riccati equation (CARE) of the linear regulator, NASA CR-169360
//! Chapter II §IV eq 7 (ORACLS's Newton–Raphson solver), with a cross term:
//!
//! `AᵀX + XA − (XB + N) R⁻¹ (BᵀX + Nᵀ) + Q = 0`,  gain `K = R⁻¹(BᵀX + Nᵀ)`, closed loop `A − BK`.
//!
//! # Reduction
//! With `Ã = A − BR⁻¹Nᵀ`, `G = BR⁻¹Bᵀ`, `Q̃ = Q − NR⁻¹Nᵀ` the equation is
//! `ÃᵀX + XÃ − XGX + Q̃ = 0` (R⁻¹ through its Cholesky factor; R not symmetric positive definite
//! is [`ControlError::NotPositiveDefinite`]). Its stabilizing solution is the one for which
//! `Ã − GX = A − BK` is stable; it exists and is unique when (A, B) is stabilizable and the
//! Hamiltonian `H = [[Ã, −G], [−Q̃, −Ãᵀ]]` has no eigenvalue on the imaginary axis (for
//! `Q̃ ⪰ 0` this holds when no eigenvalue of Ã on the axis is hidden from Q̃). Each failure is
//! named: an uncontrollable eigenvalue with Re λ ≥ 0 ([`ControlError::NotStabilizable`]), an
//! eigenvalue on the axis that Q̃ does not see ([`ControlError::NotDetectable`]), any other
//! Hamiltonian eigenvalue on the axis ([`ControlError::ImaginaryAxis`],
//! [`ControlError::SignStalled`]). Unstable modes that Q̃ does not see are not an error: the
//! stabilizing solution reflects them (X ⪰ 0, not ≻ 0) and is the optimum over stabilizing
//! controls — the case of a prescribed degree of stability with Q = 0.
//!
//! # Methods
//! * [`CareMethod::Sign`] (default): the matrix sign function of H by Newton's iteration
//!   `Z ← (Z/c + cZ⁻¹)/2` with determinant scaling `c = |det Z|^{1/2n}` (Byers 1987), needing no
//!   starting gain; X from the stable invariant subspace, `[S₁₂; S₂₂ + I] X = −[S₁₁ + I; S₂₁]` in
//!   least squares (QR), then symmetrised and refined by Newton steps. O(n³) per iteration,
//!   typically 6–12 iterations.
//! * [`CareMethod::Schur`]: Laub's method. The real Schur form of the (symplectically scaled)
//!   Hamiltonian ([`crate::linalg::real_schur`]: blocked Hessenberg reduction, multishift QR),
//!   its stable 1 × 1 and 2 × 2 blocks moved first by orthogonal swaps of adjacent blocks
//!   (LAPACK's DTRSEN / DLAEXC), then `X = U₂₁U₁₁⁻¹` from the first n Schur vectors,
//!   symmetrised and refined by Newton steps like the sign method. O(n³): about 25(2n)³ flops
//!   for the Schur form, up to n² swaps of O(n) each for the reordering.
//! * [`CareMethod::NewtonKleinman`]: ORACLS's method. From a stabilizing gain K₀ (given, or
//!   Bass's `K₀ = BᵀZ⁻¹` with `(A + βI)Z + Z(A + βI)ᵀ = 2BBᵀ`, β = ‖A‖_F + 1, when (A, B) is
//!   controllable and Newton converges from it within the iteration cap — else the sign
//!   method's solution: measured, from Bass's gain random single-input pairs of order 8 can need
//!   more than 100 steps, its Gramian being that ill-conditioned), each step solves the
//!   Lyapunov equation
//!   `(Ã − GXₖ)ᵀ Nₖ + Nₖ(Ã − GXₖ) = −R(Xₖ)` for the Newton direction and takes
//!   `Xₖ₊₁ = Xₖ + tNₖ` with Benner–Byers exact line search (t ∈ [0, 2] minimising
//!   `‖R(Xₖ + tNₖ)‖_F`, a quartic, since `R(X + tN) = (1 − t)R(X) − t²NGN`), which keeps the
//!   iteration from the large first steps that plain Newton–Kleinman takes from a poor start;
//!   a minimiser below ½ is replaced by the full step t = 1 (the model is then spoilt by an
//!   inaccurate direction, and the full step is stabilizing by Kleinman's theorem). Steps stop
//!   at the tolerance, after 5 steps without a 10 % gain in ‖R(X)‖_F, or at the cap; the best
//!   iterate is kept, and one whose relative residual exceeds √ε is an error.
//!
//! # Evidence returned
//! X (symmetric), K, the closed-loop eigenvalues, the iterations, and the relative residual
//! `‖AᵀX + XA − (XB + N)K + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖XB + N‖_F‖K‖_F)` (the sizes of the
//! terms as computed)
//! computed from the data as given. A solution whose closed loop is not stable is never
//! returned: [`ControlError::NotStabilizing`].
//!
//! # Extended-precision refinement
//! A residual at working precision does not make X accurate: the error left is about the
//! CARE's condition times ε (CAREX 2.4 at ε = 10⁻⁷, an ill-conditioned Hamiltonian, leaves
//! 10⁻⁹ with every residual at 10⁻¹⁶). With [`ResidualPrecision::DoubleDouble`] (the default
//! [`ResidualPrecision::Auto`] takes it for n ≤ [`DD_AUTO_MAX_ORDER`]) the solution of every
//! method then gets Newton steps whose residual `AᵀX + XA − (XB + N)K + Q` is evaluated in
//! double-double from the data as given (K = R⁻¹(BᵀX + Nᵀ) by one step of iterative refinement
//! on R's Cholesky factor), the direction solved in double: the error contracts by about
//! condition × ε a step, so where that is below one X becomes accurate to working precision.
//! Steps stop when the double-double residual no longer halves, at most
//! [`EXTENDED_STEPS`]; their number is [`CareOutcome::extended_steps`]. Cost: a residual is
//! O(n³) at about 20× the flops of a double product, unvectorised.
//!
//! # Error estimate
//! With [`CareOptions::error_estimate`] the outcome carries [`CareErrorEstimate`]: the
//! forward error of X to first order, `‖Ω⁻¹(R(X))‖_F/‖X‖_F` with `Ω(Z) = A_clᵀZ + ZA_cl`
//! (the Newton correction X would still get: X* − X = −Ω⁻¹(R(X)) + O(‖X − X*‖²)), from the
//! double-double residual, plus X's rounding; an estimate of `‖Ω⁻¹‖ = 1/sep` from below by
//! [`SEP_POWER_STEPS`] steps of the power method on `Ω⁻*Ω⁻¹` (two Lyapunov solves a step, as
//! SLICOT's SB02QD spends its norm estimator's); and the condition bound of Kenney & Hewer
//! built on it. Estimates, not bounds: the Lyapunov solves carry their own error (relative
//! `‖Ω⁻¹‖·ε`), and the power method may stop short of the norm. Measured against the exact
//! operator norms in `proptests/riccati.rs`.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat, MatRef, Par, Side};
use serde::Serialize;

use super::ControlError;
use crate::linalg::dd;
use crate::linalg::lyapunov::lyapunov_direction;
use crate::linalg::{
    check_finite, dense_eigenvalues, dense_eigenvalues_par, lstsq, lyapunov, mul, LinalgError,
    SymmetricInverse,
};

/// How to solve.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum CareMethod {
    /// Matrix sign function of the Hamiltonian, then Newton refinement (no starting gain).
    #[default]
    Sign,
    /// Laub's method: the stable invariant subspace of the Hamiltonian from its ordered Schur
    /// form (the real Schur form of [`crate::linalg::real_schur`], its stable blocks moved
    /// first by orthogonal swaps of adjacent blocks as LAPACK's DTRSEN does), then Newton
    /// refinement.
    Schur,
    /// Newton–Kleinman with exact line search from a stabilizing gain (computed when `None`).
    NewtonKleinman {
        /// K₀ (m × n) with A − BK₀ stable.
        initial_gain: Option<Mat<f64>>,
    },
}

/// Options.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct CareOptions {
    /// The method.
    pub method: CareMethod,
    /// Newton steps stop at this relative residual (default n·ε).
    pub tol: Option<f64>,
    /// Iteration cap for the sign function and for Newton (default 100).
    pub max_iter: usize,
    /// Newton refinement steps after the sign method (default 2; 0 for none).
    pub refine_steps: usize,
    /// Threads for the sign iteration's inverses, the Newton steps' Lyapunov solves, the
    /// residuals and the closed-loop eigenvalues (default one; see [`crate::threads`]). The
    /// Schur method's Schur form and its reordering run on one.
    pub threads: crate::Threads,
    /// The precision of the residual of the final Newton steps (module doc, Extended-precision
    /// refinement).
    pub residual: ResidualPrecision,
    /// Also estimate the forward error and the conditioning ([`CareErrorEstimate`]; default
    /// off: 1 + 2·[`SEP_POWER_STEPS`] Lyapunov solves in the closed loop).
    pub error_estimate: bool,
}

/// Power steps of the estimate of ‖Ω⁻¹‖ in [`CareErrorEstimate`].
pub const SEP_POWER_STEPS: usize = 3;

/// A posteriori accuracy of a CARE solution (module doc, Error estimate).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CareErrorEstimate {
    /// `‖Ω⁻¹(R(X))‖_F / ‖X‖_F + ε/2`: the first-order error of X (the Newton correction it
    /// still has, from the residual R(X) in double-double) plus its rounding.
    pub forward_error: f64,
    /// An estimate (from below) of `‖Ω⁻¹‖`, the inverse of sep: `Ω(Z) = A_clᵀZ + Z A_cl` on
    /// symmetric Z, Frobenius norms.
    pub sep_inverse: f64,
    /// `‖Ω⁻¹‖ (‖Q̃‖_F + 2‖Ã‖_F‖X‖_F + ‖G‖_F‖X‖²_F) / ‖X‖_F`: how much a relative change of
    /// the data's size moves X relative to its own (Kenney–Hewer's bound with the estimate of
    /// ‖Ω⁻¹‖).
    pub condition: f64,
}

/// The precision in which the final Newton steps evaluate the residual.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ResidualPrecision {
    /// [`ResidualPrecision::DoubleDouble`] for n ≤ [`DD_AUTO_MAX_ORDER`], else
    /// [`ResidualPrecision::Working`].
    #[default]
    Auto,
    /// Double precision only: the refinement stops at a residual of working precision.
    Working,
    /// Then Newton steps on the double-double residual (module doc).
    DoubleDouble,
}

/// The largest order at which [`ResidualPrecision::Auto`] refines with double-double
/// residuals (each then costs well under the solve itself).
pub const DD_AUTO_MAX_ORDER: usize = 32;

/// Newton steps on the double-double residual at most.
pub const EXTENDED_STEPS: usize = 3;

impl Default for CareOptions {
    fn default() -> Self {
        CareOptions {
            method: CareMethod::Sign,
            tol: None,
            max_iter: 100,
            refine_steps: 2,
            threads: crate::Threads::default(),
            residual: ResidualPrecision::Auto,
            error_estimate: false,
        }
    }
}

impl CareOptions {
    /// Newton–Kleinman from `initial_gain` (or a computed one).
    pub fn newton_kleinman(initial_gain: Option<Mat<f64>>) -> Self {
        CareOptions {
            method: CareMethod::NewtonKleinman { initial_gain },
            ..Default::default()
        }
    }
}

/// One Newton step's record.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NewtonStep {
    /// Relative residual after the step.
    pub relative_residual: f64,
    /// Step length t (1 = plain Newton).
    pub step_length: f64,
}

/// The stabilizing solution and its evidence.
#[derive(Clone, Debug)]
pub struct CareOutcome {
    /// X, symmetric.
    pub x: Mat<f64>,
    /// K = R⁻¹(BᵀX + Nᵀ) (m × n).
    pub k: Mat<f64>,
    /// Eigenvalues of A − BK (all with Re < 0).
    pub closed_loop_eigenvalues: Vec<c64>,
    /// Sign-function iterations (0 for Newton–Kleinman).
    pub sign_iterations: usize,
    /// Newton steps taken, with their residuals and step lengths.
    pub newton_steps: Vec<NewtonStep>,
    /// The relative residual by the definition (module doc).
    pub relative_residual: f64,
    /// Newton steps taken on the double-double residual (module doc) and kept.
    pub extended_steps: usize,
    /// With [`CareOptions::error_estimate`]: the forward-error and condition estimates.
    pub error_estimate: Option<CareErrorEstimate>,
}

fn frob(a: MatRef<'_, f64>) -> f64 {
    a.norm_l2()
}

pub(super) fn sym(x: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(x.nrows(), x.ncols(), |i, j| 0.5 * (x[(i, j)] + x[(j, i)]))
}

/// The checks a Riccati solver makes of its data: A square, not empty, finite; B, Q, R (and N)
/// of the shapes A and B imply, finite; Q and R symmetric. `labels` name A, B, Q, R and N in
/// the messages ("CARE A", …).
pub(super) fn check_data(
    labels: [&'static str; 5],
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
) -> Result<(), ControlError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinalgError::NotSquare {
            what: labels[0],
            nrows: n,
            ncols: a.ncols(),
        }
        .into());
    }
    if n == 0 {
        return Err(LinalgError::Empty { what: labels[0] }.into());
    }
    check_finite(a, labels[0])?;
    let m = b.ncols();
    if m == 0 {
        return Err(LinalgError::Empty { what: labels[1] }.into());
    }
    shape(labels[1], b, n, m)?;
    shape(labels[2], q, n, n)?;
    shape(labels[3], r, m, m)?;
    if let Some(nn) = cross {
        shape(labels[4], nn, n, m)?;
    }
    check_symmetric(q, "Q")?;
    check_symmetric(r, "R")
}

fn check_symmetric(m: MatRef<'_, f64>, what: &'static str) -> Result<(), ControlError> {
    match crate::linalg::first_asymmetry(m, 100.0 * f64::EPSILON * crate::linalg::max_abs(m)) {
        Some((row, col)) => Err(ControlError::NotSymmetric {
            what,
            row,
            col,
            a: m[(row, col)],
            b: m[(col, row)],
        }),
        None => Ok(()),
    }
}

fn shape(what: &'static str, m: MatRef<'_, f64>, r: usize, c: usize) -> Result<(), ControlError> {
    if m.nrows() != r || m.ncols() != c {
        return Err(LinalgError::ShapeMismatch {
            what,
            expected: format!("{r} x {c}"),
            found: format!("{} x {}", m.nrows(), m.ncols()),
        }
        .into());
    }
    check_finite(m, what)?;
    Ok(())
}

/// The data of a CARE after the reduction (module doc); the discrete equation's reduction is
/// the same (`Ã`, `G`, `Q̃`).
pub(super) struct Reduced {
    n: usize,
    pub(super) a_t: Mat<f64>,
    pub(super) g: Mat<f64>,
    pub(super) q_t: Mat<f64>,
    /// R⁻¹Bᵀ (m × n) and R⁻¹Nᵀ (m × n, zero without N)
    rinv_bt: Mat<f64>,
    rinv_nt: Mat<f64>,
    /// R itself (for the cost of a given gain)
    r: Mat<f64>,
    /// B (for GX = B(R⁻¹BᵀX), which keeps the cancellation inside the small factor)
    b: Mat<f64>,
    /// faer's parallelism for the O(n³) work on these data (one thread from `reduce`)
    pub(super) par: Par,
    /// final Newton steps on double-double residuals (off from `reduce`)
    pub(super) extended: bool,
    /// the error estimate of the outcome (off from `reduce`)
    pub(super) estimate: bool,
}

/// Solves the CARE `AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q = 0` for its stabilizing solution.
///
/// # Errors
/// Shapes and non-finite entries ([`ControlError::Linalg`]), [`ControlError::NotSymmetric`],
/// [`ControlError::NotPositiveDefinite`], [`ControlError::NotStabilizable`],
/// [`ControlError::NotDetectable`], [`ControlError::ImaginaryAxis`],
/// [`ControlError::InitialGainNotStabilizing`], [`ControlError::NoConvergence`],
/// [`ControlError::NotStabilizing`].
pub fn care(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    opts: &CareOptions,
) -> Result<CareOutcome, ControlError> {
    check_data(
        ["CARE A", "CARE B", "CARE Q", "CARE R", "CARE N"],
        a,
        b,
        q,
        r,
        cross,
    )?;
    let mut red = reduce(a, b, q, r, cross)?;
    red.par = opts.threads.par();
    red.estimate = opts.error_estimate;
    red.extended = match opts.residual {
        ResidualPrecision::Auto => red.n <= DD_AUTO_MAX_ORDER,
        ResidualPrecision::Working => false,
        ResidualPrecision::DoubleDouble => true,
    };
    // stabilizability, detectability and the Hamiltonian's spectrum are not tested up front
    // (O(n⁴) PBH and a 2n eigenvalue problem, 3× the whole solve at n = 200): a stabilizing
    // solution found and verified (residual, stable closed loop off the axis) proves them; on
    // failure they are examined to name the cause
    solve(a, b, q, cross, &red, opts).map_err(|e| diagnose(a, b, &red, e))
}

/// Names the cause of a failed solve: an uncontrollable eigenvalue with Re λ ≥ 0, an
/// undetectable one on the axis, a Hamiltonian eigenvalue on the axis; else the original error
/// (a stalled sign iteration gets the Hamiltonian eigenvalue closest to the axis).
fn diagnose(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    red: &Reduced,
    e: ControlError,
) -> ControlError {
    if let Err(cause) = check_stabilizable(a, b) {
        return cause;
    }
    if let Err(cause) = check_detectable(red) {
        return cause;
    }
    let h = hamiltonian(red, 1.0);
    let tol = axis_tol(frob(h.as_ref()), 2 * red.n);
    let Ok(ev) = dense_eigenvalues(h.as_ref()) else {
        return e;
    };
    let closest = ev
        .iter()
        .copied()
        .fold(c64::new(f64::INFINITY, 0.0), |w, z| {
            if z.re.abs() < w.re.abs() {
                z
            } else {
                w
            }
        });
    if closest.re.abs() <= tol {
        return ControlError::ImaginaryAxis {
            re: closest.re,
            im: closest.im,
            tol,
        };
    }
    match e {
        ControlError::SignStalled { iterations, .. } => ControlError::SignStalled {
            re: closest.re,
            im: closest.im,
            iterations,
        },
        e => e,
    }
}

fn solve(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    red: &Reduced,
    opts: &CareOptions,
) -> Result<CareOutcome, ControlError> {
    let n = red.n;
    let m = b.ncols();
    let tol = opts
        .tol
        .unwrap_or(n as f64 * f64::EPSILON)
        .max(f64::EPSILON);
    let (x0, sign_iterations, newton_limit) = match &opts.method {
        CareMethod::Sign | CareMethod::Schur => {
            let (x, it) = if opts.method == CareMethod::Sign {
                sign_solution(red, opts.max_iter)?
            } else {
                (schur_solution(red)?, 0)
            };
            // a stable-subspace solution that refinement cannot bring to the residual
            // tolerance: the Hamiltonian eigenvalue nearest the axis is (numerically) on it
            return finish(a, b, q, cross, red, x, it, opts.refine_steps, tol, false).map_err(
                |e| match e {
                    ControlError::NoConvergence { .. } => ControlError::SignStalled {
                        re: f64::NAN,
                        im: f64::NAN,
                        iterations: it,
                    },
                    e => e,
                },
            );
        }
        CareMethod::NewtonKleinman { initial_gain } => {
            let k0 = match initial_gain {
                Some(k) => {
                    shape("CARE initial gain", k.as_ref(), m, n)?;
                    k.clone()
                }
                None => {
                    // Bass's gain when it gives a usable start; else (not controllable, or
                    // its Gramian too ill-conditioned: the closed loop's eigenvalues all sit at
                    // −β, which makes the first Lyapunov solve ill-conditioned) the sign
                    // method's solution
                    let start = bass_gain(a, b)
                        .and_then(|k| initial_x(red, a, b, &k).ok())
                        .filter(|x0| stabilizing(red, x0).unwrap_or(false));
                    let from_bass = start
                        .map(|x0| finish(a, b, q, cross, red, x0, 0, opts.max_iter, tol, true));
                    match from_bass {
                        Some(Ok(sol)) => return Ok(sol),
                        // Bass's gain can be so poor (its Gramian's condition grows
                        // exponentially with n for few inputs) that Newton needs more than
                        // max_iter halvings: restart from the sign method's gain
                        Some(Err(ControlError::NoConvergence { .. })) | None => {
                            let (x, _) = sign_solution(red, opts.max_iter)?;
                            gain(red, &x)
                        }
                        Some(Err(e)) => return Err(e),
                    }
                }
            };
            (initial_x(red, a, b, &k0)?, 0, opts.max_iter)
        }
    };
    let newton = matches!(opts.method, CareMethod::NewtonKleinman { .. });
    finish(
        a,
        b,
        q,
        cross,
        red,
        x0,
        sign_iterations,
        newton_limit,
        tol,
        newton,
    )
}

/// Newton steps from `x0` (at most `limit`, to `tol`), then the gain, the closed loop and the
/// evidence. `newton`: the method is Newton–Kleinman (whose non-convergence is an error; the
/// sign method's refinement simply stops when it no longer helps).
#[allow(clippy::too_many_arguments)]
fn finish(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    red: &Reduced,
    x0: Mat<f64>,
    sign_iterations: usize,
    newton_limit: usize,
    tol: f64,
    newton: bool,
) -> Result<CareOutcome, ControlError> {
    let mut x = x0;
    let mut steps = Vec::new();
    let mut res = relative_residual(a, b, q, cross, red, &x);
    let mut best = (x.clone(), res);
    let mut since_best = 0usize;
    // progress is judged on the absolute residual ‖R(X)‖_F, which the exact line search makes
    // non-increasing (the relative residual need not fall while a poor start's large X halves
    // towards the solution, ~1 step per factor 2–4); the sign method's refinement stops at the
    // first step that does not help, Newton–Kleinman after 5 steps without a 10 % gain
    let mut rx = reduced_residual(red, &x);
    let mut best_abs = frob(rx.as_ref());
    let patience = if newton { 5 } else { 1 };
    let mut k = 0;
    // Newton from a non-stabilizing X may converge to another solution; from a stabilizing one
    // every step (t ∈ [½, 2], Benner–Byers; t = 1, Kleinman) stays stabilizing, so once suffices.
    // Newton–Kleinman's start is checked here (an eigenvalue problem of order n); the sign and
    // Schur methods' X spans the computed stable subspace, and if rounding had left it
    // non-stabilizing the closed loop checked below refuses the result
    // (`ControlError::NotStabilizing`), refined or not
    let may_refine = res > tol && newton_limit > 0 && (!newton || stabilizing(red, &x)?);
    while may_refine && res > tol && k < newton_limit {
        let (xn, t) = newton_step(red, &x, &rx)?;
        let rn = relative_residual(a, b, q, cross, red, &xn);
        k += 1;
        if rn.is_nan() {
            break;
        }
        steps.push(NewtonStep {
            relative_residual: rn,
            step_length: t,
        });
        x = xn;
        res = rn;
        rx = reduced_residual(red, &x);
        let abs = frob(rx.as_ref());
        if abs < 0.9 * best_abs || rn < 0.9 * best.1 {
            since_best = 0;
        } else {
            since_best += 1;
        }
        best_abs = best_abs.min(abs);
        if rn < best.1 {
            best = (x.clone(), rn);
        }
        if since_best >= patience {
            break;
        }
    }
    let (x, res) = best;
    // products of the data overflowed (entries near the double range): refused, never a NaN
    // residual beside an X (found by the `care` fuzz target: a 1 × 1 problem with A ~ 1e82)
    if !res.is_finite() || x.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(LinalgError::Overflow {
            what: "CARE solution or residual (rescale the data)",
            index: 0,
        }
        .into());
    }
    // the attainable residual grows with the conditioning (n·ε·κ); beyond √ε the iterate is
    // not a solution in any useful sense
    if res > f64::EPSILON.sqrt() {
        return Err(ControlError::NoConvergence {
            what: if newton {
                "Newton-Kleinman"
            } else {
                "sign method with Newton refinement"
            },
            iterations: k,
            last: res,
        });
    }
    let (x, res, extended_steps) = if red.extended {
        refine_extended(a, b, q, cross, red, x, res)?
    } else {
        (x, res, 0)
    };
    let kk = gain(red, &x);
    let acl = a - b * &kk;
    let ev = dense_eigenvalues_par(acl.as_ref(), red.par)?;
    let worst = ev
        .iter()
        .copied()
        .fold(c64::new(f64::NEG_INFINITY, 0.0), |w, z| {
            if z.re > w.re {
                z
            } else {
                w
            }
        });
    if worst.re >= 0.0 {
        return Err(ControlError::NotStabilizing { max_re: worst.re });
    }
    // a closed loop within rounding of the axis: the Hamiltonian's eigenvalue is on it
    let tol_axis = axis_tol(frob(acl.as_ref()), red.n);
    if worst.re >= -tol_axis {
        return Err(ControlError::ImaginaryAxis {
            re: worst.re,
            im: worst.im,
            tol: tol_axis,
        });
    }
    let error_estimate = if red.estimate {
        Some(error_estimate(a, b, q, cross, red, &x, acl.as_ref())?)
    } else {
        None
    };
    Ok(CareOutcome {
        x,
        k: kk,
        closed_loop_eigenvalues: ev,
        sign_iterations,
        newton_steps: steps,
        relative_residual: res,
        extended_steps,
        error_estimate,
    })
}

/// The estimates of [`CareErrorEstimate`] for X with stable closed loop `acl`.
fn error_estimate(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    red: &Reduced,
    x: &Mat<f64>,
    acl: MatRef<'_, f64>,
) -> Result<CareErrorEstimate, ControlError> {
    let nx = frob(x.as_ref());
    let rd = dd_residual(a, b, q, cross, red, x).unwrap_or_else(|| reduced_residual(red, x));
    // Ω(D) = −R(X): the correction Newton would still make
    let d = lyapunov_direction(acl, rd.as_ref(), red.par)?.x;
    let forward_error = if nx == 0.0 {
        0.0
    } else {
        frob(d.as_ref()) / nx + 0.5 * f64::EPSILON
    };
    // ‖Ω⁻¹‖ by the power method on Ω⁻*Ω⁻¹ (Ω* has A_cl for A_clᵀ), from the correction's
    // direction (or the identity when there is none); each ratio ‖Ω⁻¹Z‖/‖Z‖ bounds it below
    let n = red.n;
    let mut z = if frob(d.as_ref()) > 0.0 {
        d
    } else {
        Mat::<f64>::identity(n, n)
    };
    let aclt = acl.transpose().to_owned();
    let mut sep_inverse: f64 = 0.0;
    for _ in 0..SEP_POWER_STEPS {
        let nz = frob(z.as_ref());
        if nz == 0.0 || !nz.is_finite() {
            break;
        }
        let zn = Mat::from_fn(n, n, |i, j| z[(i, j)] / nz);
        let w = lyapunov_direction(acl, zn.as_ref(), red.par)?.x;
        sep_inverse = sep_inverse.max(frob(w.as_ref()));
        z = lyapunov_direction(aclt.as_ref(), w.as_ref(), red.par)?.x;
    }
    let data =
        frob(red.q_t.as_ref()) + 2.0 * frob(red.a_t.as_ref()) * nx + frob(red.g.as_ref()) * nx * nx;
    let condition = if nx == 0.0 {
        0.0
    } else {
        sep_inverse * data / nx
    };
    Ok(CareErrorEstimate {
        forward_error,
        sep_inverse,
        condition,
    })
}

/// The Newton steps of the module doc's extended-precision refinement from `x` (relative
/// residual `res`): (X, its relative residual, the steps kept).
fn refine_extended(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    red: &Reduced,
    x: Mat<f64>,
    res: f64,
) -> Result<(Mat<f64>, f64, usize), ControlError> {
    let (mut x, mut res) = (x, res);
    let Some(mut rd) = dd_residual(a, b, q, cross, red, &x) else {
        return Ok((x, res, 0));
    };
    let mut size = frob(rd.as_ref());
    let mut kept = 0;
    let mut last_step = f64::INFINITY;
    // iterative refinement's rule: corrections must keep shrinking (by half a step; at the
    // accuracy of X's rounding they stop), and a correction that blows the residual up is
    // refused. The residual alone cannot be the judge: near X's rounding it no longer falls
    // while X still approaches the solution (CAREX 2.4, ε = 10⁻⁴: residual 1.4·10⁻¹⁶ before and
    // 1.2·10⁻¹⁶ after a step that took the forward error from 5·10⁻¹⁴ to 3·10⁻¹⁷)
    while kept < EXTENDED_STEPS && size > 0.0 {
        // a failed step (a Lyapunov solve refused) ends the refinement, X as it stands
        let Ok((xn, _)) = newton_step(red, &x, &rd) else {
            break;
        };
        let dx = frob((&xn - &x).as_ref());
        if !(dx > 0.0 && dx <= 0.5 * last_step) {
            break;
        }
        let Some(rn) = dd_residual(a, b, q, cross, red, &xn) else {
            break;
        };
        let sn = frob(rn.as_ref());
        // (a residual below what X's rounding alone leaves, ε times the terms' size, may rise
        // to that level: CAREX 2.4 at ε = 2⁻²² goes from 1.4·10⁻¹⁸ to 10⁻¹⁶ on the step that
        // takes the forward error from 5·10⁻¹³ to 10⁻¹⁷)
        let floor = f64::EPSILON * residual_terms(a, b, q, cross, red, &xn).2;
        if sn.is_nan() || sn > 4.0 * size.max(floor) {
            break;
        }
        x = xn;
        rd = rn;
        size = sn;
        last_step = dx;
        kept += 1;
        if dx <= f64::EPSILON * frob(x.as_ref()) {
            break;
        }
    }
    if kept > 0 {
        res = relative_residual(a, b, q, cross, red, &x);
    }
    Ok((x, res, kept))
}

/// `AᵀX + XA − (XB + N)K + Q` with `K = R⁻¹(BᵀX + Nᵀ)` for a symmetric X, evaluated in
/// double-double from the data as given and rounded to doubles; `None` if R's Cholesky
/// factorization fails here (it succeeded in `reduce`) or a value is not finite.
fn dd_residual(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    red: &Reduced,
    x: &Mat<f64>,
) -> Option<Mat<f64>> {
    let (n, m) = (a.nrows(), b.ncols());
    // AᵀX; XA is its transpose (X symmetric); XB = XᵀB
    let atx = dd::mul_tn(a, x.as_ref());
    let mut xbn = dd::mul_tn(x.as_ref(), b);
    if let Some(nn) = cross {
        xbn = xbn.add(&dd::DdMat::from_mat(nn));
    }
    // K = R⁻¹F, F = (XB + N)ᵀ: K₀ from F rounded, then K₁ from F − RK₀ (in double-double)
    let llt = red.r.llt(Side::Lower).ok()?;
    let f = Mat::from_fn(m, n, |i, j| xbn.get(j, i).to_f64());
    let k0 = llt.solve(&f);
    let mut e = Mat::<f64>::zeros(m, n);
    for j in 0..n {
        for i in 0..m {
            let mut s = xbn.get(j, i).neg();
            for l in 0..m {
                s = s.add_prod(red.r[(i, l)], k0[(l, j)]);
            }
            e[(i, j)] = -s.to_f64();
        }
    }
    let k1 = llt.solve(&e);
    let mut kd = dd::DdMat::zeros(m, n);
    for j in 0..n {
        for i in 0..m {
            kd.set(i, j, dd::Dd::from(k0[(i, j)]).add(dd::Dd::from(k1[(i, j)])));
        }
    }
    let quad = xbn.mul(&kd);
    let out = Mat::from_fn(n, n, |i, j| {
        atx.get(i, j)
            .add(atx.get(j, i))
            .add(quad.get(i, j).neg())
            .add(dd::Dd::from(q[(i, j)]))
            .to_f64()
    });
    let finite = out.col_iter().all(|c| c.iter().all(|v| v.is_finite()));
    finite.then(|| sym(&out))
}

/// The reduction of the module doc: R's Cholesky factor (R not symmetric positive definite, or
/// with a pivot below √ε · 10⁻⁴ of the largest, is [`ControlError::NotPositiveDefinite`]),
/// `Ã = A − BR⁻¹Nᵀ`, `G = BR⁻¹Bᵀ`, `Q̃ = Q − NR⁻¹Nᵀ`.
pub(super) fn reduce(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
) -> Result<Reduced, ControlError> {
    let n = a.nrows();
    let m = b.ncols();
    let llt = r
        .llt(Side::Lower)
        .map_err(|e| ControlError::NotPositiveDefinite {
            what: "R",
            why: format!("Cholesky failed ({e:?})"),
        })?;
    // condition: reject an R whose Cholesky factor has a pivot below √ε of the largest
    let l = llt.L();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..m {
        lo = lo.min(l[(i, i)].abs());
        hi = hi.max(l[(i, i)].abs());
    }
    if lo <= f64::EPSILON.sqrt() * 1e-4 * hi {
        return Err(ControlError::NotPositiveDefinite {
            what: "R",
            why: format!("numerically singular (Cholesky pivots from {lo:e} to {hi:e})"),
        });
    }
    let rinv_bt = llt.solve(b.transpose().to_owned());
    let rinv_nt = match cross {
        Some(nn) => llt.solve(nn.transpose().to_owned()),
        None => Mat::zeros(m, n),
    };
    let g = sym(&(b * &rinv_bt));
    let (a_t, q_t) = match cross {
        Some(nn) => (a - b * &rinv_nt, sym(&(q - nn * &rinv_nt))),
        None => (a.to_owned(), q.to_owned()),
    };
    Ok(Reduced {
        n,
        a_t,
        g,
        q_t,
        rinv_bt,
        rinv_nt,
        r: r.to_owned(),
        b: b.to_owned(),
        par: Par::Seq,
        extended: false,
        estimate: false,
    })
}

/// K = R⁻¹(BᵀX + Nᵀ).
fn gain(red: &Reduced, x: &Mat<f64>) -> Mat<f64> {
    &red.rinv_bt * x + &red.rinv_nt
}

/// `GX = B (R⁻¹BᵀX)`: formed through the n × m factors, whose entries are small where X is
/// large in directions B does not reach — `(XG)X` would round at ε‖X‖²‖G‖ instead (measured:
/// a 3-state single-input problem with ‖X‖ = 5e3 had its Newton refinement stall at a residual
/// of 1e-12 on that rounding).
fn g_times(red: &Reduced, x: &Mat<f64>) -> Mat<f64> {
    &red.b * (&red.rinv_bt * x)
}

/// The residual of the reduced equation, `ÃᵀX + XÃ − XGX + Q̃`.
fn reduced_residual(red: &Reduced, x: &Mat<f64>) -> Mat<f64> {
    let ax = mul(red.a_t.transpose(), x.as_ref(), red.par);
    let xb = x * &red.b;
    let xgx = &xb * (&red.rinv_bt * x);
    sym(&(&ax + ax.transpose() - &xgx + &red.q_t))
}

/// K = R⁻¹(BᵀX + Nᵀ), XB + N, and the size of the residual's terms
/// `‖Q‖_F + 2‖A‖_F‖X‖_F + ‖XB + N‖_F‖K‖_F` (the denominator of the relative residual).
fn residual_terms(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    red: &Reduced,
    x: &Mat<f64>,
) -> (Mat<f64>, Mat<f64>, f64) {
    let k = gain(red, x);
    let xb_n = match cross {
        Some(nn) => x * b + nn,
        None => x * b,
    };
    let den = frob(q) + 2.0 * frob(a) * frob(x.as_ref()) + frob(xb_n.as_ref()) * frob(k.as_ref());
    (k, xb_n, den)
}

fn relative_residual(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    red: &Reduced,
    x: &Mat<f64>,
) -> f64 {
    // from the data as given: AᵀX + XA − (XB + N) K + Q, K = R⁻¹(BᵀX + Nᵀ)
    let (k, xb_n, den) = residual_terms(a, b, q, cross, red, x);
    let ax = mul(a.transpose(), x.as_ref(), red.par);
    let res = &ax + ax.transpose() - &xb_n * &k + q;
    if den == 0.0 {
        return frob(res.as_ref());
    }
    frob(res.as_ref()) / den
}

/// The first eigenvalue z of `a` with `select(z, ‖[a, b]‖)` whose PBH margin σ_min[a − zI, b]
/// is at most the PBH threshold `tol = pbh_factor·n·ε·‖[a, b]‖` (the staircase's judgement):
/// `(z, margin, tol)`.
fn unreached_eigenvalue(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    select: impl Fn(c64, f64) -> bool,
) -> Result<Option<(c64, f64, f64)>, ControlError> {
    let norm = frob(a).max(frob(b));
    let tol = pbh_tol(norm, a.nrows());
    for z in dense_eigenvalues(a)? {
        if select(z, norm) {
            let (margin, _) = super::pbh_margin_at(a, b, z)?;
            if margin <= tol {
                return Ok(Some((z, margin, tol)));
            }
        }
    }
    Ok(None)
}

fn check_stabilizable(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<(), ControlError> {
    let n = a.nrows();
    match unreached_eigenvalue(a, b, |z, norm| z.re >= -pbh_tol(norm, n))? {
        Some((z, margin, tol)) => Err(ControlError::NotStabilizable {
            re: z.re,
            im: z.im,
            margin,
            tol,
        }),
        None => Ok(()),
    }
}

/// The PBH threshold for a pair of norm `norm` and order n (the staircase's).
fn pbh_tol(norm: f64, n: usize) -> f64 {
    super::pbh_factor() * n as f64 * f64::EPSILON * norm
}

/// `|Re λ|` at or below this counts as on the imaginary axis (eigenvalues of a matrix of norm
/// `norm` are computed to about ε·norm, and defective ones to √ε·norm: 10³ n ε is the margin).
fn axis_tol(norm: f64, n: usize) -> f64 {
    1e3 * n as f64 * f64::EPSILON * norm
}

/// Detectability where it decides existence: an eigenvalue of Ã on the imaginary axis that Q̃
/// (⪰ 0) does not see is an eigenvalue of the Hamiltonian on the axis, so no stabilizing
/// solution exists. (An undetectable eigenvalue off the axis does not prevent one: the
/// stabilizing solution then reflects it, X is only semidefinite, and it is the optimum over
/// stabilizing controls — what a prescribed degree of stability with Q = 0 relies on.)
fn check_detectable(red: &Reduced) -> Result<(), ControlError> {
    let n = red.n;
    let qev = dense_eigenvalues(red.q_t.as_ref())?;
    let qmax = qev.iter().map(|z| z.re.abs()).fold(0.0, f64::max);
    if qev
        .iter()
        .any(|z| z.re < -100.0 * n as f64 * f64::EPSILON * qmax.max(f64::MIN_POSITIVE))
    {
        // indefinite cost: detectability is not the criterion; the Hamiltonian check decides
        return Ok(());
    }
    let at = red.a_t.transpose().to_owned();
    // detectability does not depend on the size of Q: judge it on Q̃ scaled to the size of Ã
    let qn = frob(red.q_t.as_ref());
    let an = frob(at.as_ref());
    let qs = if qn > 0.0 {
        Mat::from_fn(n, n, |i, j| {
            red.q_t[(i, j)] * (an.max(f64::MIN_POSITIVE) / qn)
        })
    } else {
        red.q_t.clone()
    };
    match unreached_eigenvalue(at.as_ref(), qs.as_ref(), |z, norm| {
        z.re.abs() <= axis_tol(norm, n)
    })? {
        Some((z, margin, tol)) => Err(ControlError::NotDetectable {
            re: z.re,
            im: z.im,
            margin,
            tol,
        }),
        None => Ok(()),
    }
}

/// `H = [[Ã, −cG], [−Q̃/c, −Ãᵀ]]`: the Hamiltonian of the equation for `Y = X/c` (c = 1: the
/// equation itself).
fn hamiltonian(red: &Reduced, c: f64) -> Mat<f64> {
    let n = red.n;
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => red.a_t[(i, j)],
        (true, false) => -red.g[(i, j - n)] * c,
        (false, true) => -red.q_t[(i - n, j)] / c,
        (false, false) => -red.a_t[(j - n, i - n)],
    })
}

/// The symplectic scaling X = cY, G' = cG, Q' = Q/c with c a power of two near √(‖Q̃‖/‖G‖):
/// both off-diagonal blocks of H become √(‖Q̃‖‖G‖) in size (exact: no rounding).
fn symplectic_scale(red: &Reduced) -> f64 {
    let (gn, qn) = (frob(red.g.as_ref()), frob(red.q_t.as_ref()));
    if gn > 0.0 && qn > 0.0 {
        2f64.powi(((qn / gn).log2() / 2.0).round().clamp(-1000.0, 1000.0) as i32)
    } else {
        1.0
    }
}

/// Laub's method ([`CareMethod::Schur`]): X from the ordered real Schur form of the
/// Hamiltonian.
fn schur_solution(red: &Reduced) -> Result<Mat<f64>, ControlError> {
    let n = red.n;
    let nn = 2 * n;
    let c = symplectic_scale(red);
    let h = hamiltonian(red, c);
    // scale H by an exact power of two into [0.5, 1) first: nalgebra's Schur iteration, the
    // fallback, judges convergence by an absolute threshold (measured: CAREX 2.5 did not
    // converge unscaled)
    let e = crate::linalg::pow2_exponent(crate::linalg::max_abs(h.as_ref()));
    let hs = Mat::<f64>::from_fn(nn, nn, |i, j| crate::linalg::ldexp(h[(i, j)], e));
    let (mut u, mut t) = match crate::linalg::schur_of(hs.as_ref(), "Hamiltonian real Schur form") {
        Ok(ut) => ut,
        // the Francis iterations can stall (measured with nalgebra's: CAREX 2.5 at eps = 1e-6,
        // a 4 × 4 Hamiltonian with eigenvalues ±eps near the axis): the stable eigenvectors
        // (faer) span the same subspace when H is diagonalizable
        Err(_) => return eigenvector_solution(&h, n, c),
    };
    // the eigenvalues' real parts against the axis, relative to the largest modulus
    let eig = crate::linalg::block_eigenvalues(t.as_ref());
    let scale = eig
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let axis_tol = 100.0 * nn as f64 * f64::EPSILON * scale;
    if let Some(z) = eig.iter().find(|z| z.re.abs() <= axis_tol) {
        return Err(ControlError::ImaginaryAxis {
            re: crate::linalg::ldexp(z.re, -e),
            im: crate::linalg::ldexp(z.im, -e),
            tol: crate::linalg::ldexp(axis_tol, -e),
        });
    }
    // the stable eigenvalues first (DTRSEN's adjacent swaps on the real Schur form)
    match crate::linalg::reorder_schur(&mut t, &mut u, |re| re < 0.0) {
        Some(k) if k == n => {}
        _ => return eigenvector_solution(&h, n, c),
    }
    // Y U₁₁ = U₂₁: U₁₁ᵀ Yᵀ = U₂₁ᵀ
    let u11t = u.as_ref().submatrix(0, 0, n, n).transpose().to_owned();
    let u21t = u.as_ref().submatrix(n, 0, n, n).transpose().to_owned();
    let yt = u11t.partial_piv_lu().solve(u21t);
    let x = Mat::<f64>::from_fn(n, n, |i, j| c * yt[(j, i)]);
    check_finite(x.as_ref(), "CARE solution (Schur)")?;
    Ok(sym(&x))
}

/// The stable invariant subspace from the eigenvectors of H (faer) — the fallback of
/// [`schur_solution`]; X = c · V₂₁V₁₁⁻¹ over the n eigenvectors with Re λ < 0.
fn eigenvector_solution(h: &Mat<f64>, n: usize, c: f64) -> Result<Mat<f64>, ControlError> {
    let eig = h.eigen().map_err(|_| LinalgError::NoConvergence {
        what: "Hamiltonian eigenvectors",
        block: None,
    })?;
    let lam: Vec<c64> = (0..2 * n).map(|i| eig.S()[i]).collect();
    let stable: Vec<usize> = (0..2 * n).filter(|&i| lam[i].re < 0.0).collect();
    if stable.len() != n {
        let i = (0..2 * n)
            .min_by(|&p, &q| lam[p].re.abs().total_cmp(&lam[q].re.abs()))
            .unwrap_or(0);
        return Err(ControlError::SignStalled {
            re: lam[i].re,
            im: lam[i].im,
            iterations: 0,
        });
    }
    let u = eig.U();
    // V₁₁ᵀ Yᵀ = V₂₁ᵀ, columns of V the stable eigenvectors
    let v11t = Mat::<c64>::from_fn(n, n, |i, j| u[(j, stable[i])]);
    let v21t = Mat::<c64>::from_fn(n, n, |i, j| u[(n + j, stable[i])]);
    let yt = v11t.partial_piv_lu().solve(v21t);
    let x = Mat::<f64>::from_fn(n, n, |i, j| c * yt[(j, i)].re);
    check_finite(x.as_ref(), "CARE solution (eigenvectors)")?;
    Ok(sym(&x))
}

/// The sign-function solution: (X, iterations).
fn sign_solution(red: &Reduced, max_iter: usize) -> Result<(Mat<f64>, usize), ControlError> {
    let n = red.n;
    let c = symplectic_scale(red);
    let (y, it) = stable_subspace_solution(red, c, max_iter)?;
    Ok((Mat::from_fn(n, n, |i, j| c * y[(i, j)]), it))
}

/// `W = J·H = [[−Q̃/c, −Ãᵀ], [−Ã, cG]]` (J = [[0, I], [−I, 0]]) for the Hamiltonian of
/// [`hamiltonian`]: symmetric, so the sign iteration can run on it with symmetric inverses.
fn hamiltonian_times_j(red: &Reduced, c: f64) -> Mat<f64> {
    let n = red.n;
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => -red.q_t[(i, j)] / c,
        (true, false) => -red.a_t[(j - n, i)],
        (false, true) => -red.a_t[(i - n, j)],
        (false, false) => red.g[(i - n, j - n)] * c,
    })
}

/// The Y with `[I; Y]` spanning the stable invariant subspace of the Hamiltonian of
/// [`hamiltonian`] (scaled by `c`), by the sign iteration: (Y, iterations).
///
/// Newton's iteration `Z ← (Z/s + sZ⁻¹)/2` keeps Z Hamiltonian, so it runs on the symmetric
/// `W = JZ` as `W ← (W/s + s·J W⁻¹ J)/2` (Byers 1987), each inverse a symmetric indefinite
/// one (Bunch–Kaufman, half the flops of LU and its inverse); `det Z = det W` gives the
/// determinant scaling, and the limit is `sign(H) = −J W`.
fn stable_subspace_solution(
    red: &Reduced,
    c: f64,
    max_iter: usize,
) -> Result<(Mat<f64>, usize), ControlError> {
    let n = red.n;
    // the Hamiltonian eigenvalue nearest the axis is filled in by `diagnose`
    let stalled = |iterations: usize| ControlError::SignStalled {
        re: f64::NAN,
        im: f64::NAN,
        iterations,
    };
    let mut w = hamiltonian_times_j(red, c);
    let mut inv = SymmetricInverse::new(2 * n, red.par);
    let mut it = 0;
    let mut scaling = true;
    let mut last = f64::INFINITY;
    loop {
        if it >= max_iter {
            return Err(stalled(it));
        }
        it += 1;
        let (v, logdet) = inv.invert(w.as_ref()).ok_or_else(|| stalled(it))?;
        let s = if scaling {
            (logdet / (2 * n) as f64).exp()
        } else {
            1.0
        };
        // W ← (W/s + s·J V J)/2 in place, J V J = [[−V₂₂, V₂₁], [V₁₂, −V₁₁]]
        // column by column: column j of JVJ is column (j + n) mod 2n of V with its halves
        // swapped, the half from V₂₂ or V₁₁ negated
        let rs = 1.0 / s;
        let (mut dd, mut nn) = (0.0, 0.0);
        for j in 0..2 * n {
            let src = v.col(if j < n { j + n } else { j - n });
            let (top, bottom) = (src.subrows(n, n), src.subrows(0, n));
            let (st, sb) = if j < n { (-s, s) } else { (s, -s) };
            let wc = w.col_as_slice_mut(j);
            let (wt, wb) = wc.split_at_mut(n);
            for (half, from, sg) in [(wt, top, st), (wb, bottom, sb)] {
                for (x, &y) in half.iter_mut().zip(from.iter()) {
                    let new = 0.5 * (*x * rs + sg * y);
                    let d = new - *x;
                    dd += d * d;
                    nn += new * new;
                    *x = new;
                }
            }
        }
        let diff = (dd / nn).sqrt();
        if !diff.is_finite() {
            return Err(stalled(it));
        }
        if diff < 1e-2 {
            // near convergence scaling only slows the quadratic phase
            scaling = false;
        }
        // converged, or (unscaled, so the iteration should converge quadratically) no longer
        // gaining: the attainable accuracy κ·ε is reached, and Newton refinement takes over.
        // (No earlier stop at δ ≤ √(20nε): the error after a step is about κ·δ², not δ², and
        // on an ill-conditioned W that start leads Newton astray.)
        if diff <= 10.0 * (2 * n) as f64 * f64::EPSILON
            || (!scaling && diff < 1e-4 && diff > 0.5 * last)
        {
            break;
        }
        last = diff;
    }
    // S = sign(H) = −J W = [[−W₂₁, −W₂₂], [W₁₁, W₁₂]]
    let z = Mat::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            -w[(i + n, j)]
        } else {
            w[(i - n, j)]
        }
    });
    // [S12; S22 + I] X = −[S11 + I; S21]
    let lhs = Mat::from_fn(2 * n, n, |i, j| {
        let v = z[(i, n + j)];
        if i == n + j {
            v + 1.0
        } else {
            v
        }
    });
    let rhs = Mat::from_fn(2 * n, n, |i, j| {
        let v = z[(i, j)];
        -(if i == j { v + 1.0 } else { v })
    });
    let x = lstsq(lhs, rhs, red.par);
    check_finite(x.as_ref(), "CARE solution")?;
    Ok((sym(&x), it))
}

/// Whether Ã − GX is stable.
fn stabilizing(red: &Reduced, x: &Mat<f64>) -> Result<bool, ControlError> {
    let ak = &red.a_t - g_times(red, x);
    Ok(dense_eigenvalues_par(ak.as_ref(), red.par)?
        .iter()
        .all(|z| z.re < 0.0))
}

/// One Newton step from X with exact line search: (X + tN, t).
/// `rx` is `reduced_residual(red, x)`, which the caller has already formed.
fn newton_step(
    red: &Reduced,
    x: &Mat<f64>,
    rx: &Mat<f64>,
) -> Result<(Mat<f64>, f64), ControlError> {
    let ak = &red.a_t - g_times(red, x);
    // (Ã − GX)ᵀ N + N (Ã − GX) + R(X) = 0
    let nstep = lyapunov_direction(ak.as_ref(), rx.as_ref(), red.par)?.x;
    let ng = mul(nstep.as_ref(), red.g.as_ref(), red.par);
    let v = sym(&mul(ng.as_ref(), nstep.as_ref(), red.par));
    // f(t) = ‖(1 − t)R − t²V‖²: α(1 − t)² − 2β t²(1 − t) + γ t⁴
    let dot = |p: &Mat<f64>, q: &Mat<f64>| -> f64 {
        let mut s = 0.0;
        for j in 0..p.ncols() {
            for i in 0..p.nrows() {
                s += p[(i, j)] * q[(i, j)];
            }
        }
        s
    };
    let (al, be, ga) = (dot(rx, rx), dot(rx, &v), dot(&v, &v));
    let f = |t: f64| al * (1.0 - t).powi(2) - 2.0 * be * t * t * (1.0 - t) + ga * t.powi(4);
    // the exact line search (Benner–Byers) tames the first steps from a poor start; when it
    // asks for a short step (t < ½) the quartic model has been spoilt by an inaccurate
    // direction (seen: t → 0.006 with the residual stuck at 6e-5, from a Bass start), and the
    // full Kleinman step t = 1 is taken instead — stabilizing by Kleinman's theorem, since X + N
    // is the cost of the stabilizing gain K(X)
    let t = match line_search(&f) {
        t if t < 0.5 => 1.0,
        t => t,
    };
    let xn = Mat::from_fn(red.n, red.n, |i, j| x[(i, j)] + t * nstep[(i, j)]);
    check_finite(xn.as_ref(), "Newton iterate")?;
    Ok((sym(&xn), t))
}

/// The minimiser of the quartic f on [0, 2] (Benner–Byers): grid bracket, then golden section.
fn line_search(f: &dyn Fn(f64) -> f64) -> f64 {
    let grid = 200;
    let mut best = (1.0, f(1.0));
    for i in 0..=grid {
        let t = 2.0 * i as f64 / grid as f64;
        let v = f(t);
        if v < best.1 {
            best = (t, v);
        }
    }
    let h = 2.0 / grid as f64;
    let (mut lo, mut hi) = ((best.0 - h).max(0.0), (best.0 + h).min(2.0));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let x1 = hi - g * (hi - lo);
        let x2 = lo + g * (hi - lo);
        if f(x1) < f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let t = 0.5 * (lo + hi);
    if f(t) <= best.1 {
        t
    } else {
        best.0
    }
}

/// Bass's stabilizing gain for the reduced problem is built on (A, B): K₀ = BᵀZ⁻¹ with
/// (A + βI)Z + Z(A + βI)ᵀ = 2BBᵀ. None when Z is not positive definite (not controllable).
fn bass_gain(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Option<Mat<f64>> {
    let n = a.nrows();
    let beta = frob(a) + 1.0;
    // lyapunov solves FᵀZ + ZF + Q = 0: with F = −(A + βI)ᵀ, Q = 2BBᵀ that is
    // −(A + βI)Z − Z(A + βI)ᵀ + 2BBᵀ = 0
    let f = Mat::from_fn(n, n, |i, j| -(a[(j, i)] + if i == j { beta } else { 0.0 }));
    let bbt = b * b.transpose();
    let qq = Mat::from_fn(n, n, |i, j| 2.0 * bbt[(i, j)]);
    let z = lyapunov(f.as_ref(), qq.as_ref()).ok()?.x;
    let llt = z.llt(Side::Lower).ok()?;
    let l = llt.L();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..n {
        lo = lo.min(l[(i, i)].abs());
        hi = hi.max(l[(i, i)].abs());
    }
    if lo <= 1e-6 * hi {
        return None;
    }
    // K₀ = Bᵀ Z⁻¹ = (Z⁻¹ B)ᵀ
    let zb = llt.solve(b.to_owned());
    Some(zb.transpose().to_owned())
}

/// X₀ from the gain K₀: (A − BK₀)ᵀX + X(A − BK₀) + Q̃ + K̃ᵀRK̃ = 0, K̃ = K₀ − R⁻¹Nᵀ, written with
/// the reduced data as (Ã − BK̃)ᵀX + X(Ã − BK̃) + Q̃ + K̃ᵀRK̃.
fn initial_x(
    red: &Reduced,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    k0: &Mat<f64>,
) -> Result<Mat<f64>, ControlError> {
    let acl = a - b * k0;
    let ev = dense_eigenvalues(acl.as_ref())?;
    let max_re = ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if max_re >= 0.0 {
        return Err(ControlError::InitialGainNotStabilizing { max_re });
    }
    let kt = k0 - &red.rinv_nt;
    let cost = sym(&(&red.q_t + kt.transpose() * &red.r * &kt));
    Ok(lyapunov(acl.as_ref(), cost.as_ref())?.x)
}
