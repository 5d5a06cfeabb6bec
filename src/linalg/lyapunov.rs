//! The continuous Lyapunov equation `AᵀX + XA + Q = 0`: the Gramian / cost equation of the
//! regulator problems (X is the cost-to-go of `ẋ = Ax` with running cost `xᵀQx` when A is
//! stable) and the linear equation of every Newton step of the Riccati solvers (NASA
//! CR-169360 Chapter II §IV).
//!
//! # Routes
//! * **Sign function** (A stable): Newton's iteration for `sign([[Aᵀ, Q], [0, −A]])` written on
//!   the blocks (Roberts 1980), `A₀ = A`, `Q₀ = Q`,
//!   `Aₖ₊₁ = (Aₖ/c + cAₖ⁻¹)/2`, `Qₖ₊₁ = (Qₖ/c + cAₖ⁻ᵀQₖAₖ⁻¹)/2` with determinant scaling
//!   `c = |det Aₖ|^{1/n}`; `Aₖ → −I` and `X = Q∞/2`. About 5n³ flops a step (an LU and its
//!   inverse, one product and the lower half of another), all at matrix-multiply rate;
//!   5–7 steps for a well-conditioned A, more as eigenvalues approach the axis (the step that
//!   would only confirm convergence is left out when the answer passes the residual check,
//!   [`SIGN_ACCEPT`]), then one product for that residual (2n³). Its accuracy
//!   degrades with the non-normality of A (measured in `proptests/sylvester.rs` on orders
//!   64–124: a triangular A with eigenvalues in [−2.2, −0.2] under an orthogonal similarity
//!   gives residuals of 10⁻¹⁷–10⁻¹⁶ when its upper entries are of size 2/√n, 10⁻⁴–10⁻³ at
//!   6/√n, and from 12/√n the iterates no longer reach −I), so its answer is checked.
//! * **Bartels–Stewart**: one real Schur form `A = U S Uᵀ` ([`super::real_schur`]: blocked
//!   Hessenberg reduction and multishift QR), which also gives `Aᵀ = (UP)(P SᵀP)(UP)ᵀ` with P
//!   the reversal (P SᵀP is upper quasi-triangular), then the recursive blocked quasi-triangular
//!   Sylvester solve. Backward stable in the Schur form; any A with no eigenvalue pair
//!   `λᵢ + λⱼ = 0`. About 25n³ flops for the Schur form, 2n³ for the solve, 8n³ for the
//!   transformations.
//!
//! [`LyapunovMethod::Auto`] takes the sign route for n ≥ [`SIGN_MIN_ORDER`] and keeps its
//! answer when the iteration reaches −I and the relative residual is at most
//! [`SIGN_ACCEPT`]; otherwise (A not stable, or too non-normal) it solves by Bartels–Stewart.

use faer::linalg::matmul::triangular::BlockStructure;
use faer::{Accum, Mat, MatRef, Par};

use super::sign_iteration::{SignIterate, Stopping, Verdict, SIGN_CAP};
use super::sylvester::{quasi_triangular_sylvester, schur_of};
use super::tiles::{halve_sum_symmetric, symmetric_sum_norm};
use super::{
    check_finite, first_asymmetry, max_abs, pow2_exponent, scaled_by_pow2, LinalgError,
    MatrixEquationOutcome, MatrixEquationRoute,
};

/// How to solve a Lyapunov equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LyapunovMethod {
    /// The sign function when it applies and its answer passes the check, else
    /// Bartels–Stewart (module doc).
    #[default]
    Auto,
    /// Bartels–Stewart only.
    BartelsStewart,
    /// The sign function only (A must be stable).
    Sign,
}

/// Options of [`lyapunov_with`].
#[derive(Clone, Debug, PartialEq, Default)]
#[non_exhaustive]
pub struct LyapunovOptions {
    /// The route.
    pub method: LyapunovMethod,
    /// Threads for the sign route's inverses and products (default one; see
    /// [`crate::threads`]). Bartels–Stewart runs on one.
    pub threads: crate::Threads,
}

impl LyapunovOptions {
    /// Options with the given method.
    pub fn with_method(method: LyapunovMethod) -> Self {
        LyapunovOptions {
            method,
            ..Default::default()
        }
    }
}

/// The order from which [`LyapunovMethod::Auto`] tries the sign function (below it the Schur
/// form is cheap and its solve the more accurate).
pub const SIGN_MIN_ORDER: usize = 64;

/// The largest relative residual at which [`LyapunovMethod::Auto`] keeps the sign route's
/// answer: 16ε, the size of Bartels–Stewart's residuals on data of order 10²–10³ (measured in
/// `proptests/sylvester.rs`: 10⁻¹⁷–10⁻¹⁵).
pub const SIGN_ACCEPT: f64 = 16.0 * f64::EPSILON;

/// Solves the continuous Lyapunov equation `AᵀX + XA + Q = 0` (A n × n, Q n × n symmetric) by
/// [`LyapunovMethod::Auto`]; see [`lyapunov_with`].
pub fn lyapunov(
    a: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Result<MatrixEquationOutcome, LinalgError> {
    lyapunov_with(a, q, &LyapunovOptions::default())
}

/// Solves the continuous Lyapunov equation `AᵀX + XA + Q = 0` (A n × n, Q n × n symmetric).
///
/// # Algorithm
/// The data are scaled by one exact power of two (A and Q alike: X is unchanged), then solved
/// by the route of the module doc; X is symmetrised (the exact solution is symmetric), and the
/// relative residual `‖AᵀX + XA + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)` is computed from the data as
/// given.
///
/// # Errors
/// A not square or empty, Q not of A's order or not symmetric to `n ε ‖Q‖_max`, NaN/Inf,
/// Schur non-convergence, [`LinalgError::Singular`] (A and −A share an eigenvalue),
/// [`LinalgError::NoConvergence`] for [`LyapunovMethod::Sign`] when the iteration does not
/// reach −I (A not stable, or so far from normal that rounding keeps it away),
/// [`LinalgError::Overflow`].
pub fn lyapunov_with(
    a: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    opts: &LyapunovOptions,
) -> Result<MatrixEquationOutcome, LinalgError> {
    check(a, q)?;
    solve(a, q, opts.method, None, opts.threads.par())
}

/// [`lyapunov`] for the direction of a Newton step: the sign iteration stops once its
/// quadratic phase has changed the iterate by at most 10⁻⁴ (error about 10⁻⁸ after that step),
/// and its answer is kept up to a relative residual of 10⁻⁶. Newton with a direction of
/// relative error δ contracts the error to about δ·e + e² (inexact Newton), so the refinement's
/// last steps, where e ≲ 10⁻¹⁰, lose nothing; the step's own residual is recomputed by the
/// caller.
pub(crate) fn lyapunov_direction(
    a: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    par: Par,
) -> Result<MatrixEquationOutcome, LinalgError> {
    check(a, q)?;
    solve(a, q, LyapunovMethod::Auto, Some(DIRECTION_STOP), par)
}

/// The sign iteration's stop for a Newton direction (see [`lyapunov_direction`]).
const DIRECTION_STOP: f64 = 1e-4;

/// The largest relative residual of a Newton direction from the sign route.
const DIRECTION_ACCEPT: f64 = 1e-6;

/// The checks of [`lyapunov_with`].
fn check(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<(), LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::NotSquare {
            what: "Lyapunov A",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    if a.nrows() == 0 {
        return Err(LinalgError::Empty { what: "Lyapunov A" });
    }
    if q.nrows() != a.nrows() || q.ncols() != a.nrows() {
        return Err(LinalgError::ShapeMismatch {
            what: "Lyapunov Q",
            expected: format!("{0} x {0} (the order of A)", a.nrows()),
            found: format!("{} x {}", q.nrows(), q.ncols()),
        });
    }
    check_finite(a, "Lyapunov A")?;
    check_finite(q, "Lyapunov Q")?;
    let n = q.nrows();
    if let Some((i, j)) = first_asymmetry(q, n as f64 * f64::EPSILON * max_abs(q)) {
        return Err(LinalgError::ShapeMismatch {
            what: "Lyapunov Q",
            expected: "a symmetric matrix".into(),
            found: format!(
                "Q({i}, {j}) = {} but Q({j}, {i}) = {} (0-based)",
                q[(i, j)],
                q[(j, i)]
            ),
        });
    }
    Ok(())
}

/// The solve on checked data; `direction`: the sign iteration's early stop for a Newton
/// direction (and the looser acceptance that goes with it), `None` for full accuracy; `par`:
/// the sign route's parallelism.
fn solve(
    a: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    method: LyapunovMethod,
    direction: Option<f64>,
    par: Par,
) -> Result<MatrixEquationOutcome, LinalgError> {
    let accept = if direction.is_some() {
        DIRECTION_ACCEPT
    } else {
        SIGN_ACCEPT
    };
    let n = a.nrows();
    let e = pow2_exponent(max_abs(a));
    let (an, qn) = (scaled_by_pow2(a, e), scaled_by_pow2(q, e));
    let try_sign = match method {
        LyapunovMethod::Auto => n >= SIGN_MIN_ORDER,
        LyapunovMethod::Sign => true,
        LyapunovMethod::BartelsStewart => false,
    };
    if try_sign {
        let check = |x: &Mat<f64>| residual(a, q, x, par);
        match sign(an.as_ref(), qn.as_ref(), direction, accept, &check, par) {
            Some((x, iterations, relative_residual))
                if method == LyapunovMethod::Sign
                    || (relative_residual.is_finite() && relative_residual <= accept) =>
            {
                return MatrixEquationOutcome::finished(
                    x,
                    relative_residual,
                    MatrixEquationRoute::Sign { iterations },
                    SOLUTION,
                );
            }
            Some(_) => {}
            None if method == LyapunovMethod::Sign => {
                return Err(LinalgError::NoConvergence {
                    what: "sign-function Lyapunov iteration (it reaches -I only for a stable A not too far from normal)",
                    block: None,
                })
            }
            None => {}
        }
    }
    let (x, min_pivot) = bartels_stewart(an.as_ref(), qn.as_ref())?;
    let relative_residual = residual(a, q, &x, Par::Seq);
    MatrixEquationOutcome::finished(
        x,
        relative_residual,
        MatrixEquationRoute::BartelsStewart { min_pivot },
        SOLUTION,
    )
}

/// What a Lyapunov solution with a NaN/±Inf entry is called in the error.
const SOLUTION: &str = "Lyapunov solution, column";

/// `‖AᵀX + XA + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)` (X symmetric, so AᵀX = (XA)ᵀ).
fn residual(a: MatRef<'_, f64>, q: MatRef<'_, f64>, x: &Mat<f64>, par: Par) -> f64 {
    let xa = super::mul(x.as_ref(), a, par);
    let den = 2.0 * a.norm_l2() * x.norm_l2() + q.norm_l2();
    if den == 0.0 {
        0.0
    } else {
        symmetric_sum_norm(xa.as_ref(), q) / den
    }
}

/// The sign iteration of the module doc: (X, steps, relative residual), or `None` when Aₖ does
/// not reach −I (A not stable, an eigenvalue on the axis, or a singular iterate) or is not
/// headed for it after the first steps ([`SignIterate::heading`]). `early`: stop
/// in the quadratic phase at a change of at most this size; `accept`: the residual at which an
/// answer taken one step before convergence is kept (else the iteration goes on to
/// convergence; the rule is [`Stopping`]'s); `residual`: the relative residual of a candidate
/// X on the data as given; `par`: the parallelism of the LU, the inverse and the products.
fn sign(
    a: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    early: Option<f64>,
    accept: f64,
    residual: &dyn Fn(&Mat<f64>) -> f64,
    par: Par,
) -> Option<(Mat<f64>, usize, f64)> {
    let n = a.nrows();
    let mut ai = SignIterate::new(a, par);
    let mut qk = q.to_owned();
    let mut y = Mat::<f64>::zeros(n, n);
    let mut z = Mat::<f64>::zeros(n, n);
    let mut stop = Stopping::new(n, early);
    if ai.heading(0) != Some(-1.0) {
        return None;
    }
    for it in 1..=SIGN_CAP {
        let logdet = ai.invert(par)?;
        let c = if stop.scaling() {
            (logdet / n as f64).exp()
        } else {
            1.0
        };
        // Qₖ₊₁ = (Qₖ/c + c Aₖ⁻ᵀ Qₖ Aₖ⁻¹)/2: Y = QₖAₖ⁻¹, then the lower half of Aₖ⁻ᵀY
        faer::linalg::matmul::matmul(
            y.as_mut(),
            Accum::Replace,
            qk.as_ref(),
            ai.inv.as_ref(),
            1.0,
            par,
        );
        faer::linalg::matmul::triangular::matmul(
            z.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            ai.inv.transpose(),
            BlockStructure::Rectangular,
            y.as_ref(),
            BlockStructure::Rectangular,
            1.0,
            par,
        );
        halve_sum_symmetric(&mut qk, &z, c);
        let (dd, nn) = ai.update(c);
        let diff = (dd / nn).sqrt();
        // not finite, or not headed for −I (`SignIterate::heading`): decline now
        if !diff.is_finite() || ai.heading(it) != Some(-1.0) {
            return None;
        }
        let verdict = stop.judge(diff);
        if verdict == Verdict::Continue {
            continue;
        }
        // the limit is sign(A): −I exactly when A is stable
        if ai.limit() != Some(-1.0) {
            if verdict == Verdict::Converged {
                return None;
            }
            stop.decline_early();
            continue;
        }
        let mut x = qk.clone();
        for j in 0..n {
            x.col_as_slice_mut(j).iter_mut().for_each(|v| *v *= 0.5);
        }
        let res = residual(&x);
        if verdict == Verdict::Converged || (res.is_finite() && res <= accept) {
            return Some((x, it, res));
        }
        stop.decline_early();
    }
    None
}

/// Bartels–Stewart on one Schur form (module doc): (X, the smallest relative pivot).
fn bartels_stewart(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<(Mat<f64>, f64), LinalgError> {
    let n = a.nrows();
    let (u, s) = schur_of(a, "Schur form of the Lyapunov A")?;
    // Aᵀ = (UP) Ŝ (UP)ᵀ with Ŝ = P Sᵀ P upper quasi-triangular; Y = Uᵀ X U solves
    // Sᵀ Y + Y S = F = −Uᵀ Q U, and Ỹ = P Y solves Ŝ Ỹ + Ỹ S = P F
    let s_hat = Mat::from_fn(n, n, |i, j| s[(n - 1 - j, n - 1 - i)]);
    let f = super::mul3(u.transpose(), q, u.as_ref(), Par::Seq);
    let mut pf = Mat::from_fn(n, n, |i, j| -f[(n - 1 - i, j)]);
    let piv = quasi_triangular_sylvester(&s_hat, &s, &mut pf)?;
    let y = Mat::from_fn(n, n, |i, j| pf[(n - 1 - i, j)]);
    let x = super::mul3(u.as_ref(), y.as_ref(), u.transpose(), Par::Seq);
    let scale = s.norm_l2() * 2.0;
    Ok((
        Mat::from_fn(n, n, |i, j| 0.5 * (x[(i, j)] + x[(j, i)])),
        piv / scale.max(f64::MIN_POSITIVE),
    ))
}
