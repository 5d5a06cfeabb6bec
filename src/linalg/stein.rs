//! The discrete Lyapunov (Stein) equation `AᵀXA − X + Q = 0`: the cost-to-go `X` of
//! `x_{k+1} = A x_k` with running cost `x_kᵀQx_k` when A is Schur stable, and the linear
//! equation of each Newton step of the discrete Riccati solver.
//!
//! # Convention
//! `AᵀXA − X + Q = 0`, the transpose of SciPy's `solve_discrete_lyapunov(a, q)` (which solves
//! `A X Aᴴ − X + Q = 0`): `stein(A, Q)` equals SciPy's `solve_discrete_lyapunov(Aᵀ, Q)`. It is
//! the convention of [`lyapunov`](super::lyapunov) (`AᵀX + XA + Q = 0`) and of the discrete
//! Riccati equation.

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Mat, MatRef};
use serde::Serialize;

use super::{check_finite, dense_eigenvalues, first_asymmetry, lyapunov, max_abs, LinalgError};

/// How a Stein equation was solved.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum SteinRoute {
    /// Squared Smith iteration (A Schur stable).
    Smith {
        /// Doubling steps taken.
        iterations: usize,
    },
    /// Cayley transform to a continuous Lyapunov equation (solved by [`lyapunov`](super::lyapunov)).
    Cayley {
        /// How the continuous Lyapunov equation was solved.
        lyapunov: super::MatrixEquationRoute,
    },
}

/// The solution of a Stein equation and the evidence that it is one.
#[derive(Clone, Debug)]
pub struct SteinOutcome {
    /// X, symmetric.
    pub x: Mat<f64>,
    /// `‖AᵀXA − X + Q‖_F / (‖A‖_F²‖X‖_F + ‖X‖_F + ‖Q‖_F)`, from the data as given.
    pub relative_residual: f64,
    /// The spectral radius of A (from its computed eigenvalues).
    pub spectral_radius: f64,
    /// The route taken.
    pub route: SteinRoute,
}

/// Doubling steps of the Smith iteration at most: `ρ^(2^64)` underflows for every ρ < 1 that
/// differs from 1 in double precision.
const SMITH_CAP: usize = 64;

/// Solves the Stein equation `AᵀXA − X + Q = 0` (A n × n, Q n × n symmetric).
///
/// # Algorithm
/// The eigenvalues of A decide the route (O(n³)).
/// * ρ(A) < 1: the squared Smith iteration (Smith 1968), `X₀ = Q`, `A₀ = A`,
///   `Xₖ₊₁ = Xₖ + AₖᵀXₖAₖ`, `Aₖ₊₁ = Aₖ²`, so that `Xₖ = Σ_{j<2^k} (Aᵀ)ʲQAʲ`; it stops when the
///   increment is below `ε‖Xₖ‖_F` (about `log₂(log ε / log ρ)` steps: 6 for ρ = 0.9, 19 for
///   ρ = 0.9999), capped at 64 steps. Three n × n products per step.
/// * otherwise: the Cayley transform `Â = (A + I)⁻¹(A − I)`, under which
///   `(A + I)⁻ᵀ(AᵀXA − X)(A + I)⁻¹ = (ÂᵀX + XÂ)/2` for symmetric X, so X solves the continuous
///   equation `ÂᵀX + XÂ + 2(A + I)⁻ᵀQ(A + I)⁻¹ = 0`, by [`lyapunov`](super::lyapunov).
///   The map λ ↦ (λ − 1)/(λ + 1) sends `λᵢλⱼ = 1` to `μᵢ + μⱼ = 0`: the two equations are
///   singular together.
///
/// A Smith solution whose residual exceeds `√ε` (a highly non-normal A whose powers overflow
/// before they decay) is replaced by the Cayley route's.
///
/// # Accuracy and limits
/// The equation has a unique solution iff no two eigenvalues of A (a repeated one included)
/// have `λᵢλⱼ = 1`; an eigenvalue at ±1 or a pair `λ, 1/λ` within `10³ n ε` is
/// [`LinalgError::Singular`]. The forward error grows like `ε / sep_d(A)`, with
/// `sep_d ≤ min |1 − λᵢλⱼ|`; the Cayley route also loses `cond(A + I)`.
///
/// # Errors
/// [`LinalgError::NotSquare`], [`LinalgError::Empty`], [`LinalgError::ShapeMismatch`] (Q's
/// shape, or Q not symmetric to `n ε ‖Q‖_max`), [`LinalgError::NonFinite`],
/// [`LinalgError::Singular`], [`LinalgError::Overflow`], and the errors of the eigenvalue and
/// Lyapunov solvers.
///
/// # References
/// R. A. Smith, "Matrix equation XA + BX = C", SIAM J. Appl. Math. 16 (1968); T. Penzl, "A
/// cyclic low-rank Smith method for large sparse Lyapunov equations", SIAM J. Sci. Comput. 21
/// (2000) (the squared form).
pub fn stein(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<SteinOutcome, LinalgError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinalgError::NotSquare {
            what: "Stein A",
            nrows: n,
            ncols: a.ncols(),
        });
    }
    if n == 0 {
        return Err(LinalgError::Empty { what: "Stein A" });
    }
    if q.nrows() != n || q.ncols() != n {
        return Err(LinalgError::ShapeMismatch {
            what: "Stein Q",
            expected: format!("{n} x {n} (the order of A)"),
            found: format!("{} x {}", q.nrows(), q.ncols()),
        });
    }
    check_finite(a, "Stein A")?;
    check_finite(q, "Stein Q")?;
    if let Some((i, j)) = first_asymmetry(q, n as f64 * f64::EPSILON * max_abs(q)) {
        return Err(LinalgError::ShapeMismatch {
            what: "Stein Q",
            expected: "a symmetric matrix".into(),
            found: format!(
                "Q({i}, {j}) = {} but Q({j}, {i}) = {} (0-based)",
                q[(i, j)],
                q[(j, i)]
            ),
        });
    }
    let ev = dense_eigenvalues(a)?;
    let rho = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
    // λᵢλⱼ = 1 (i = j included: an eigenvalue at ±1)
    let tol = 1e3 * n as f64 * f64::EPSILON;
    for (i, &li) in ev.iter().enumerate() {
        for &lj in &ev[i..] {
            if (li * lj - faer::c64::new(1.0, 0.0)).norm() <= tol * (1.0 + (li * lj).norm()) {
                return Err(LinalgError::Singular {
                    what: "Stein equation: A has eigenvalues with product 1 (an eigenvalue at \
                           +1 or -1, or a pair lambda, 1/lambda): no unique solution",
                });
            }
        }
    }
    let qs = Mat::from_fn(n, n, |i, j| 0.5 * (q[(i, j)] + q[(j, i)]));
    if rho < 1.0 {
        if let Some((x, it)) = smith(a, &qs) {
            let res = stein_residual(a, q, &x);
            if res <= f64::EPSILON.sqrt() {
                return Ok(SteinOutcome {
                    x,
                    relative_residual: res,
                    spectral_radius: rho,
                    route: SteinRoute::Smith { iterations: it },
                });
            }
        }
    }
    let (x, lyapunov) = cayley(a, &qs)?;
    super::finite_result(x.as_ref(), "Stein solution, column")?;
    let res = stein_residual(a, q, &x);
    Ok(SteinOutcome {
        x,
        relative_residual: res,
        spectral_radius: rho,
        route: SteinRoute::Cayley { lyapunov },
    })
}

/// The squared Smith iteration from `X₀ = Q`: (X, steps), or `None` when it overflows or does
/// not settle within [`SMITH_CAP`] steps.
fn smith(a: MatRef<'_, f64>, q: &Mat<f64>) -> Option<(Mat<f64>, usize)> {
    let n = a.nrows();
    let mut x = q.clone();
    let mut ak = a.to_owned();
    for it in 1..=SMITH_CAP {
        let inc = ak.transpose() * &x * &ak;
        x = Mat::from_fn(n, n, |i, j| x[(i, j)] + 0.5 * (inc[(i, j)] + inc[(j, i)]));
        let (ni, nx) = (inc.norm_l2(), x.norm_l2());
        if !(ni.is_finite() && nx.is_finite()) {
            return None;
        }
        if ni <= f64::EPSILON * nx || ni == 0.0 {
            return Some((x, it));
        }
        ak = &ak * &ak;
    }
    None
}

/// The Cayley route (see [`stein`]): (X, the Lyapunov solve's route).
fn cayley(
    a: MatRef<'_, f64>,
    q: &Mat<f64>,
) -> Result<(Mat<f64>, super::MatrixEquationRoute), LinalgError> {
    let n = a.nrows();
    let ap = Mat::from_fn(n, n, |i, j| a[(i, j)] + if i == j { 1.0 } else { 0.0 });
    let am = Mat::from_fn(n, n, |i, j| a[(i, j)] - if i == j { 1.0 } else { 0.0 });
    let lu = ap.partial_piv_lu();
    let t = lu.inverse();
    check_finite(t.as_ref(), "Stein (A + I)^-1")?;
    let ahat = lu.solve(&am);
    let qh = t.transpose() * q * &t;
    let qhat = Mat::from_fn(n, n, |i, j| qh[(i, j)] + qh[(j, i)]);
    let out = lyapunov(ahat.as_ref(), qhat.as_ref())?;
    Ok((out.x, out.route))
}

/// `‖AᵀXA − X + Q‖_F / (‖A‖_F²‖X‖_F + ‖X‖_F + ‖Q‖_F)`.
fn stein_residual(a: MatRef<'_, f64>, q: MatRef<'_, f64>, x: &Mat<f64>) -> f64 {
    let axa = a.transpose() * x * a;
    let res = &axa - x + q;
    let (na, nx) = (a.norm_l2(), x.norm_l2());
    let den = na * na * nx + nx + q.norm_l2();
    if den == 0.0 {
        0.0
    } else {
        res.norm_l2() / den
    }
}
