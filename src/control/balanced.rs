//! Gramians, Hankel singular values and balanced model reduction of a stable continuous-time
//! model `ẋ = Ax + Bu, y = Cx + Du`, and of a Schur-stable discrete-time one
//! `x_{k+1} = Ax_k + Bu_k` ([`TimeDomain::Discrete`]: the Gramians from the Stein equations
//! `A W_c Aᵀ − W_c + BBᵀ = 0`, `Aᵀ W_o A − W_o + CᵀC = 0`, the same square-root projection, the
//! same bound on the unit circle — Al-Saggaf & Franklin 1987 — and singular perturbation exact
//! at z = 1).
//!
//! The controllability Gramian `W_c` solves `A W_c + W_c Aᵀ + BBᵀ = 0`, the observability
//! Gramian `W_o` solves `Aᵀ W_o + W_o A + CᵀC = 0` (both by [`crate::linalg::lyapunov`]); the
//! Hankel singular values are `σᵢ = √λᵢ(W_c W_o)`, computed as the singular values of `RᵀS`
//! for square roots `W_c = SSᵀ`, `W_o = RRᵀ` (the square-root method: no product of the two
//! Gramians is formed, so small σ keep their relative accuracy better than through the
//! eigenvalues of `W_c W_o`). The square roots come from symmetric eigendecompositions (a
//! Cholesky factorisation fails on the numerically singular Gramians of models with fast
//! decaying σ, which are the ones worth reducing).
//!
//! Balanced truncation (Moore 1981; square-root form, Tombs & Postlethwaite 1987) keeps the
//! r states of largest σ: with `RᵀS = UΣVᵀ`, `T = S V_r Σ_r^{-1/2}`, `T⁺ = Σ_r^{-1/2} U_rᵀ Rᵀ`,
//! the reduced model is `(T⁺AT, T⁺B, CT, D)`; singular perturbation (Liu & Anderson 1989) sets
//! the derivatives of the discarded states of the balanced minimal realisation to zero instead,
//! which keeps the steady-state gain `G(0)` of that realisation (of the model itself up to the
//! bound of the states beyond it, whose σ the Gramians do not resolve). Both are stable when `σ_r > σ_{r+1}`, and both
//! obey `‖G − G_r‖_∞ ≤ 2 Σ_{i>r} σᵢ` (Enns 1984, Glover 1984), which the outcome returns.

use faer::{Mat, MatRef, Side};
use serde::Serialize;

use super::ControlError;
use crate::linalg::{
    check_finite, dense_eigenvalues, lyapunov_with, LinalgError, LyapunovMethod, LyapunovOptions,
    MatrixEquationOutcome, MatrixEquationRoute, SIGN_ACCEPT,
};

/// The Gramians of a stable model and its Hankel singular values.
#[derive(Clone, Debug, Serialize)]
pub struct Gramians {
    /// `W_c`: `A W_c + W_c Aᵀ + BBᵀ = 0`.
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub controllability: Mat<f64>,
    /// `W_o`: `Aᵀ W_o + W_o A + CᵀC = 0`.
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub observability: Mat<f64>,
    /// `σ₁ ≥ σ₂ ≥ … ≥ 0` (n values).
    pub hankel_singular_values: Vec<f64>,
    /// The relative residuals of the two Lyapunov solves (as
    /// [`crate::linalg::MatrixEquationOutcome::relative_residual`]).
    pub residuals: [f64; 2],
    /// What shows A stable.
    pub stability: StabilityEvidence,
}

/// The evidence that A is stable (the Gramians exist).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum StabilityEvidence {
    /// The controllability Gramian's Lyapunov solve took the sign route: its iterates reached
    /// −I = sign(Aᵀ), which holds exactly when every eigenvalue of A has Re λ < 0 (the
    /// iteration's own checks, [`crate::linalg::lyapunov`]), in this many steps.
    SignFunction {
        /// Sign steps.
        iterations: usize,
    },
    /// The eigenvalues of A (faer), computed when the Lyapunov solve took a Schur route.
    Spectrum {
        /// The largest real part (negative).
        max_real_part: f64,
    },
    /// A discrete-time model's spectral radius (below 1), from the eigenvalues the Stein
    /// solver computes.
    SpectralRadius {
        /// `max |λ|`.
        radius: f64,
    },
}

/// Whether the model is `ẋ = Ax + Bu` or `x_{k+1} = A x_k + B u_k`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum TimeDomain {
    /// Continuous time: A stable (Re λ < 0), Gramians from Lyapunov equations.
    #[default]
    Continuous,
    /// Discrete time: A Schur stable (|λ| < 1), Gramians from Stein equations
    /// `A W_c Aᵀ − W_c + BBᵀ = 0`, `Aᵀ W_o A − W_o + CᵀC = 0`.
    Discrete,
}

/// How the discarded states are removed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum ReductionMethod {
    /// Balanced truncation: the discarded balanced states are dropped (exact at high
    /// frequency: `G_r(∞) = D`).
    #[default]
    Truncation,
    /// Singular perturbation: the discarded balanced states are held at their steady state
    /// (exact at zero frequency: `G_r(0) = G(0)`).
    SingularPerturbation,
}

/// Options of [`balanced_reduction`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ReductionOptions {
    /// The reduced order; `None` means the smallest order whose error bound
    /// `2 Σ_{i>r} σᵢ` is at most `tol · σ₁` and that does not split a cluster of nearly equal
    /// σ (or, when none within the numerically minimal order meets `tol`, that order: the
    /// outcome's `error_bound` then exceeds `tol · σ₁`). An order given here must not split
    /// a cluster either ([`ControlError::OrderSplitsCluster`]).
    pub order: Option<usize>,
    /// The relative error bound used when `order` is `None`. Default 10⁻⁶.
    pub tol: f64,
    /// Truncation or singular perturbation.
    pub method: ReductionMethod,
    /// Continuous (default) or discrete time.
    pub time: TimeDomain,
}

impl Default for ReductionOptions {
    fn default() -> Self {
        ReductionOptions {
            order: None,
            tol: 1e-6,
            method: ReductionMethod::Truncation,
            time: TimeDomain::Continuous,
        }
    }
}

/// A reduced model and its evidence.
#[derive(Clone, Debug, Serialize)]
pub struct ReductionOutcome {
    /// Reduced A (r × r).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub a: Mat<f64>,
    /// Reduced B (r × m).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub b: Mat<f64>,
    /// Reduced C (p × r).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub c: Mat<f64>,
    /// Reduced D (p × m).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub d: Mat<f64>,
    /// The order r.
    pub order: usize,
    /// The Hankel singular values of the full model (n values, non-increasing).
    pub hankel_singular_values: Vec<f64>,
    /// `2 Σ_{i>r} σᵢ`: a bound on `‖G − G_r‖_∞`.
    pub error_bound: f64,
    /// The number of σ above `√(nε) σ₁` (the σ the Gramians resolve): the order of the
    /// numerically minimal part the reduction works within (an order beyond it is refused).
    pub numerical_order: usize,
    /// `max(‖T⁺W_cT⁺ᵀ − Σ_r‖, ‖TᵀW_oT − Σ_r‖) / σ₁` (max norm): how balanced the kept states
    /// are, computed from the Gramians.
    pub balance_error: f64,
    /// The relative residuals of the two Gramians' Lyapunov solves.
    pub gramian_residuals: [f64; 2],
    /// The method used.
    pub method: ReductionMethod,
}

/// The smallest σ/σ₁ the Gramians resolve, `√(nε)`: a σ is accurate to about
/// `ε κ σ₁²/σ` absolute ([`gramians`]), which exceeds σ itself below `√ε σ₁` (κ = 1).
fn resolved(n: usize) -> f64 {
    (n as f64 * f64::EPSILON).sqrt()
}

/// The checks shared by the model kernels ([`gramians`], [`balanced_reduction`], the norms):
/// shapes (A square n ≥ 1, B n × m, C p × n, m, p ≥ 1, D p × m when given) and finite entries.
/// Returns (n, m, p).
pub(crate) fn check_model(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: Option<MatRef<'_, f64>>,
) -> Result<(usize, usize, usize), ControlError> {
    let n = a.nrows();
    let shape = |what: &'static str, expected: String, r: usize, k: usize| ControlError::Shape {
        what,
        expected,
        found: format!("{r} x {k}"),
    };
    if a.ncols() != n || n == 0 {
        return Err(shape(
            "A",
            "a square matrix of order >= 1".into(),
            n,
            a.ncols(),
        ));
    }
    if b.nrows() != n || b.ncols() == 0 {
        return Err(shape("B", format!("{n} x m, m >= 1"), b.nrows(), b.ncols()));
    }
    if c.ncols() != n || c.nrows() == 0 {
        return Err(shape("C", format!("p x {n}, p >= 1"), c.nrows(), c.ncols()));
    }
    let (m, p) = (b.ncols(), c.nrows());
    if let Some(d) = d {
        if d.nrows() != p || d.ncols() != m {
            return Err(shape(
                "D",
                format!("{p} x {m} (outputs x inputs)"),
                d.nrows(),
                d.ncols(),
            ));
        }
    }
    check_finite(a, "A")?;
    check_finite(b, "B")?;
    check_finite(c, "C")?;
    if let Some(d) = d {
        check_finite(d, "D")?;
    }
    Ok((n, m, p))
}

/// A stable by its spectrum, or [`ControlError::NotStable`].
fn spectrum_stable(a: MatRef<'_, f64>) -> Result<StabilityEvidence, ControlError> {
    stable_by_eigenvalues(&dense_eigenvalues(a)?)
}

/// Stability read from the eigenvalues of A, or [`ControlError::NotStable`].
pub(crate) fn stable_by_eigenvalues(
    poles: &[faer::c64],
) -> Result<StabilityEvidence, ControlError> {
    let max_re = poles.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if max_re < 0.0 {
        Ok(StabilityEvidence::Spectrum {
            max_real_part: max_re,
        })
    } else {
        Err(ControlError::NotStable { max_re })
    }
}

/// `S` with `W = SSᵀ` from the symmetric eigendecomposition (negative eigenvalues, rounding
/// of a positive semidefinite W, taken as zero).
fn square_root(w: &Mat<f64>) -> Result<Mat<f64>, ControlError> {
    let n = w.nrows();
    let sym = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (w[(i, j)] + w[(j, i)]));
    let eig = sym
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| LinalgError::NoConvergence {
            what: "Gramian eigendecomposition",
            block: None,
        })?;
    let mut s = eig.U().to_owned();
    for j in 0..n {
        let f = eig.S()[j].max(0.0).sqrt();
        s.col_mut(j).iter_mut().for_each(|x| *x *= f);
    }
    Ok(s)
}

/// A Lyapunov solve by the sign route when it passes [`SIGN_ACCEPT`], else Bartels–Stewart:
/// from order 8, below [`crate::linalg::SIGN_MIN_ORDER`] too, since its success also
/// certifies A stable and spares the eigenvalues.
fn lyapunov_sign_first(
    a: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Result<MatrixEquationOutcome, LinalgError> {
    if a.nrows() >= 8 {
        let sign = LyapunovOptions::with_method(LyapunovMethod::Sign);
        if let Ok(x) = lyapunov_with(a, q, &sign) {
            if x.relative_residual <= SIGN_ACCEPT {
                return Ok(x);
            }
        }
    }
    lyapunov_with(
        a,
        q,
        &LyapunovOptions::with_method(LyapunovMethod::BartelsStewart),
    )
}

/// The Gramians, their square roots S (W_c = SSᵀ) and R (W_o = RRᵀ), the SVD of RᵀS and the
/// Lyapunov residuals.
struct Factors {
    wc: Mat<f64>,
    wo: Mat<f64>,
    s: Mat<f64>,
    r: Mat<f64>,
    svd: crate::linalg::svd::ThinSvd<f64>,
    residuals: [f64; 2],
    stability: StabilityEvidence,
}

/// The controllability Gramian's Lyapunov solve and the evidence that A is stable.
pub(crate) fn controllability_gramian(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<(MatrixEquationOutcome, StabilityEvidence), ControlError> {
    // A W_c + W_c Aᵀ + BBᵀ = 0 is the library's AᵀX + XA + Q = 0 with Aᵀ in place of A; its
    // sign route certifies A stable, a Schur route leaves the spectrum to be checked (and an
    // unstable A may fail the solve itself: the spectrum then says why)
    let wc = match lyapunov_sign_first(a.transpose(), (b * b.transpose()).as_ref()) {
        Ok(wc) => wc,
        Err(e) => {
            spectrum_stable(a)?;
            return Err(e.into());
        }
    };
    let stability = match wc.route {
        MatrixEquationRoute::Sign { iterations } => StabilityEvidence::SignFunction { iterations },
        _ => spectrum_stable(a)?,
    };
    Ok((wc, stability))
}

fn factors(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    time: TimeDomain,
) -> Result<Factors, ControlError> {
    let ((wc, res_c), (wo, res_o), stability) = match time {
        TimeDomain::Continuous => {
            let (wc, stability) = controllability_gramian(a, b)?;
            let wo = lyapunov_sign_first(a, (c.transpose() * c).as_ref())?;
            (
                (wc.x, wc.relative_residual),
                (wo.x, wo.relative_residual),
                stability,
            )
        }
        TimeDomain::Discrete => {
            // A W_c Aᵀ − W_c + BBᵀ = 0 is the library's AᵀXA − X + Q = 0 with Aᵀ in place of A
            // (an A with ρ ≥ 1 may fail the solve itself: its spectrum then says why)
            let wc = match crate::linalg::stein(a.transpose(), (b * b.transpose()).as_ref()) {
                Ok(wc) => wc,
                Err(e) => {
                    let radius = dense_eigenvalues(a)?
                        .iter()
                        .map(|z| z.norm())
                        .fold(0.0, f64::max);
                    if radius >= 1.0 {
                        return Err(ControlError::NotDiscreteStable { radius });
                    }
                    return Err(e.into());
                }
            };
            if wc.spectral_radius >= 1.0 || wc.spectral_radius.is_nan() {
                return Err(ControlError::NotDiscreteStable {
                    radius: wc.spectral_radius,
                });
            }
            let stability = StabilityEvidence::SpectralRadius {
                radius: wc.spectral_radius,
            };
            let wo = crate::linalg::stein(a, (c.transpose() * c).as_ref())?;
            (
                (wc.x, wc.relative_residual),
                (wo.x, wo.relative_residual),
                stability,
            )
        }
    };
    let (s, r) = (square_root(&wc)?, square_root(&wo)?);
    let rs = r.transpose() * &s;
    let svd =
        crate::linalg::svd::thin_svd_checked(rs.as_ref(), "Hankel singular value decomposition")?;
    Ok(Factors {
        residuals: [res_c, res_o],
        wc,
        wo,
        s,
        r,
        svd,
        stability,
    })
}

/// The Gramians and Hankel singular values of the stable model (A, B, C).
///
/// # Algorithm
/// Two Lyapunov solves (O(n³), [`crate::linalg::lyapunov`]'s routes; the first one's sign
/// route is also the stability certificate, else A's eigenvalues are computed), two symmetric
/// eigendecompositions for the square roots and one SVD of `RᵀS` (module doc): O(n³) in all.
/// # Accuracy
/// The Gramians satisfy their equations to the Lyapunov residual (about ε); a σ is then
/// accurate to about `ε κ σ₁²/σ` absolute, κ the condition number of the state coordinates
/// (σ² are the eigenvalues of `W_c W_o`, perturbed by ε κ σ₁² — measured in
/// `proptests/balanced.rs` under random state transformations): the large σ to working
/// accuracy, a σ of `10⁻⁵ σ₁` to about `10⁻⁶ κ` relative, none below `√ε σ₁`. SLICOT's AB09AD
/// computes Cholesky factors of the Gramians directly (Hammarling's method), which keeps the
/// small σ to `ε κ σ₁` absolute; that solver is not here yet.
///
/// # Errors
/// Shapes (A square, B n × m, C p × n, m, p ≥ 1), non-finite entries,
/// [`ControlError::NotStable`] (an eigenvalue of A with Re λ ≥ 0: the Gramians are not
/// defined), a Lyapunov or SVD failure.
///
/// # Example
/// ```
/// use faer::Mat;
/// // ẋ = −x + u, y = x: W_c = W_o = 1/2, σ₁ = 1/2
/// let a = Mat::<f64>::from_fn(1, 1, |_, _| -1.0);
/// let b = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
/// let g = flexspace::control::gramians(a.as_ref(), b.as_ref(), b.transpose())?;
/// assert!((g.hankel_singular_values[0] - 0.5).abs() < 1e-15);
/// # Ok::<(), flexspace::control::ControlError>(())
/// ```
pub fn gramians(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<Gramians, ControlError> {
    check_model(a, b, c, None)?;
    gramians_in(a, b, c, TimeDomain::Continuous)
}

/// The Gramians and Hankel singular values of the Schur-stable discrete-time model
/// `x_{k+1} = A x_k + B u_k`, `y_k = C x_k`: `A W_c Aᵀ − W_c + BBᵀ = 0`,
/// `Aᵀ W_o A − W_o + CᵀC = 0` ([`crate::linalg::stein`]: the squared Smith iteration), then as
/// [`gramians`].
///
/// # Errors
/// As [`gramians`], with [`ControlError::NotDiscreteStable`] for a spectral radius ≥ 1.
///
/// # Example
/// ```
/// use faer::Mat;
/// // x_{k+1} = x_k / 2 + u_k, y = x: W_c = W_o = 1/(1 − 1/4) = 4/3, σ₁ = 4/3
/// let a = Mat::<f64>::from_fn(1, 1, |_, _| 0.5);
/// let b = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
/// let g = flexspace::control::discrete_gramians(a.as_ref(), b.as_ref(), b.transpose())?;
/// assert!((g.hankel_singular_values[0] - 4.0 / 3.0).abs() < 1e-15);
/// # Ok::<(), flexspace::control::ControlError>(())
/// ```
pub fn discrete_gramians(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<Gramians, ControlError> {
    check_model(a, b, c, None)?;
    gramians_in(a, b, c, TimeDomain::Discrete)
}

fn gramians_in(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    time: TimeDomain,
) -> Result<Gramians, ControlError> {
    let f = factors(a, b, c, time)?;
    Ok(Gramians {
        hankel_singular_values: f.svd.s.clone(),
        controllability: f.wc,
        observability: f.wo,
        residuals: f.residuals,
        stability: f.stability,
    })
}

/// A reduced model of the stable model (A, B, C, D) by balanced truncation or singular
/// perturbation (module doc), with the error bound `‖G − G_r‖_∞ ≤ 2 Σ_{i>r} σᵢ`.
///
/// # Algorithm
/// [`gramians`]' square roots and SVD, then the square-root projection `T`, `T⁺` onto the
/// `r` (truncation) or `numerical_order` (singular perturbation, which then eliminates the
/// states beyond r by one solve with the discarded block `A₂₂`) largest σ: O(n³). The order
/// chosen by `tol` is the smallest r with `2 Σ_{i>r} σᵢ ≤ tol · σ₁`. The balance of the kept
/// states is checked against the Gramians (`balance_error`).
///
/// # Errors
/// As [`gramians`]; D not p × m; an order of 0 or above `numerical_order` (states whose σ the
/// Gramians do not resolve are not balanced by anything: [`ControlError::Shape`] names the
/// largest order allowed); a tolerance not in (0, 1); [`crate::linalg::LinalgError::Singular`] when the
/// discarded block of a singular perturbation is singular.
///
/// # Example
/// ```
/// use faer::Mat;
/// // two decoupled first-order modes, one far weaker: order 1 keeps the strong one
/// let a = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { -(1.0 + i as f64) } else { 0.0 });
/// let b = Mat::<f64>::from_fn(2, 1, |i, _| if i == 0 { 1.0 } else { 1e-3 });
/// let c = b.transpose().to_owned();
/// let d = Mat::<f64>::zeros(1, 1);
/// let mut opts = flexspace::control::ReductionOptions::default();
/// opts.order = Some(1);
/// let red = flexspace::control::balanced_reduction(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &opts)?;
/// assert_eq!(red.order, 1);
/// assert!((red.a[(0, 0)] + 1.0).abs() < 1e-5); // the strong mode, perturbed by the weak one
/// assert!(red.error_bound < 1e-6);
/// # Ok::<(), flexspace::control::ControlError>(())
/// ```
pub fn balanced_reduction(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    opts: &ReductionOptions,
) -> Result<ReductionOutcome, ControlError> {
    let (n, _, _) = check_model(a, b, c, Some(d))?;
    if opts.order.is_none() && !(opts.tol > 0.0 && opts.tol < 1.0) {
        return Err(LinalgError::BadTolerance {
            what: "reduction tolerance (in (0, 1))",
            value: opts.tol,
        }
        .into());
    }
    let f = factors(a, b, c, opts.time)?;
    let sigma = f.svd.s.clone();
    let top = sigma[0];
    if top <= 0.0 || top.is_nan() {
        return Err(ControlError::ZeroModel);
    }
    // σ at or below √(nε) σ₁ are not resolved by the Gramians (accuracy in the doc of
    // `gramians`): no state of theirs can be balanced
    let numerical_order = sigma.iter().filter(|&&s| s > resolved(n) * top).count();
    let tail = |r: usize| 2.0 * sigma[r..].iter().sum::<f64>();
    // a clean split: the last kept σ and the first discarded one apart by more than √ε σ
    // (nearly equal σ — the pairs of lightly damped modes — go together or not at all)
    let splits = |r: usize| {
        r >= numerical_order || sigma[r - 1] - sigma[r] > f64::EPSILON.sqrt() * sigma[r - 1]
    };
    let order = match opts.order {
        Some(r) => r,
        None => (1..=numerical_order)
            .find(|&r| tail(r) <= opts.tol * top && splits(r))
            .unwrap_or(numerical_order),
    };
    if order == 0 || order > numerical_order {
        return Err(ControlError::Shape {
            what: "reduced order",
            expected: format!(
                "1 to {numerical_order} (the Hankel singular values above sqrt(n eps) sigma_1)"
            ),
            found: format!("{order}"),
        });
    }
    if !splits(order) {
        return Err(ControlError::OrderSplitsCluster {
            order,
            kept: sigma[order - 1],
            discarded: sigma[order],
        });
    }
    // the projection onto the k largest σ: T = S V_k Σ_k^{-1/2}, T⁺ = Σ_k^{-1/2} U_kᵀ Rᵀ
    let k = match opts.method {
        ReductionMethod::Truncation => order,
        ReductionMethod::SingularPerturbation => numerical_order,
    };
    let mut t = &f.s * f.svd.v.subcols(0, k);
    let mut ti = f.svd.u.subcols(0, k).transpose() * f.r.transpose();
    for (j, &sj) in sigma.iter().enumerate().take(k) {
        let w = 1.0 / sj.sqrt();
        t.col_mut(j).iter_mut().for_each(|x| *x *= w);
        ti.row_mut(j).iter_mut().for_each(|x| *x *= w);
    }
    let (ab, bb, cb) = (&ti * a * &t, &ti * b, c * &t);
    let balance_error = {
        let wc = &ti * &f.wc * ti.transpose();
        let wo = t.transpose() * &f.wo * &t;
        let mut e: f64 = 0.0;
        for j in 0..order {
            for i in 0..order {
                let s = if i == j { sigma[i] } else { 0.0 };
                e = e.max((wc[(i, j)] - s).abs()).max((wo[(i, j)] - s).abs());
            }
        }
        e / top
    };
    let (ar, br, cr, dr) = match opts.method {
        ReductionMethod::Truncation => (ab, bb, cb, d.to_owned()),
        ReductionMethod::SingularPerturbation => {
            singular_perturbation(&ab, &bb, &cb, d, order, opts.time)?
        }
    };
    for (m, what) in [
        (&ar, "reduced A"),
        (&br, "reduced B"),
        (&cr, "reduced C"),
        (&dr, "reduced D"),
    ] {
        crate::linalg::finite_result(m.as_ref(), what)?;
    }
    Ok(ReductionOutcome {
        a: ar,
        b: br,
        c: cr,
        d: dr,
        order,
        error_bound: tail(order),
        hankel_singular_values: sigma,
        numerical_order,
        balance_error,
        gramian_residuals: f.residuals,
        method: opts.method,
    })
}

/// A state-space model's (A, B, C, D).
type StateSpace = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>);

/// The balanced realisation's states beyond r held at steady state: with `X = A₂₂⁻¹`,
/// `(A₁₁ − A₁₂XA₂₁, B₁ − A₁₂XB₂, C₁ − C₂XA₂₁, D − C₂XB₂)`.
fn singular_perturbation(
    a: &Mat<f64>,
    b: &Mat<f64>,
    c: &Mat<f64>,
    d: MatRef<'_, f64>,
    r: usize,
    time: TimeDomain,
) -> Result<StateSpace, ControlError> {
    use faer::linalg::solvers::Solve;
    let k = a.nrows();
    if r == k {
        return Ok((a.clone(), b.clone(), c.clone(), d.to_owned()));
    }
    let q = k - r;
    let (a11, a12) = (a.submatrix(0, 0, r, r), a.submatrix(0, r, r, q));
    // the discarded states at rest: A₂₂ x₂ + … = 0 (continuous), x₂ = A₂₂ x₂ + … (discrete,
    // the same elimination with A₂₂ − I)
    let mut a22 = a.submatrix(r, r, q, q).to_owned();
    if time == TimeDomain::Discrete {
        for i in 0..q {
            a22[(i, i)] -= 1.0;
        }
    }
    let (a21, a22) = (a.submatrix(r, 0, q, r), a22.as_ref());
    let (b1, b2) = (b.subrows(0, r), b.subrows(r, q));
    let (c1, c2) = (c.subcols(0, r), c.subcols(r, q));
    let lu = a22.partial_piv_lu();
    // A₂₂ is stable (a principal block of a balanced stable realisation with σ_r > σ_{r+1}),
    // so nonsingular; a pivot at rounding level (q ε ‖A₂₂‖_max) means it is not, numerically
    let u = lu.U();
    let big = a22.norm_max();
    let small = (0..q)
        .map(|i| u[(i, i)].abs())
        .fold(f64::INFINITY, f64::min);
    let x21 = lu.solve(a21);
    let x2 = lu.solve(b2);
    if small <= q as f64 * f64::EPSILON * big
        || small.is_nan()
        || x21
            .col_iter()
            .chain(x2.col_iter())
            .any(|col| col.iter().any(|v| !v.is_finite()))
    {
        return Err(crate::linalg::LinalgError::Singular {
            what: "the discarded block A22 of the singular perturbation",
        }
        .into());
    }
    Ok((
        a11 - a12 * &x21,
        b1 - a12 * &x2,
        c1 - c2 * &x21,
        d - c2 * &x2,
    ))
}
