//! The frequency response `G(jω) = C (jωI − A)⁻¹ B + D` of a state-space model and its system
//! norms: H2 from a Gramian, H∞ by the level-set iteration on the Hamiltonian's imaginary
//! eigenvalues.
//!
//! **Frequency response** (Laub 1981; SLICOT TB05AD): A is reduced once to Hessenberg form
//! `A = U H Uᵀ` (O(n³)), B and C carried along (`Uᵀ B`, `C U`); each frequency is then one
//! complex Hessenberg solve `(jωI − H) X = UᵀB` by Gaussian elimination with adjacent-row
//! pivoting — O(n²) for the elimination and O(n² m) for the m right-hand sides, against
//! O(n³) for a dense solve.
//!
//! **H∞ norm** (Boyd & Balakrishnan 1990, Bruinsma & Steinbuch 1990): for γ above `σ_max(D)`,
//! γ is a singular value of `G(jω)` exactly when `jω` is an eigenvalue of the Hamiltonian
//!
//! ```text
//! H(γ) = [ A − B R⁻¹ Dᵀ C      −γ B R⁻¹ Bᵀ       ]     R = DᵀD − γ² I,
//!        [ γ Cᵀ S⁻¹ C          −Aᵀ + Cᵀ D R⁻¹ Bᵀ ]     S = DDᵀ − γ² I.
//! ```
//!
//! Starting from a lower bound (`σ_max` of D, of `G(0)` and of G at the moduli of the 16 least
//! damped poles), each
//! step tests the level `γ = (1 + 2 tol) γ_lb`: no imaginary eigenvalue means `‖G‖_∞ < γ`
//! (the upper bound); otherwise the midpoints of the imaginary eigenvalues' frequencies are
//! where `σ_max(G(jω)) > γ`, and the largest σ there is the new lower bound. The iteration
//! converges quadratically (Boyd & Balakrishnan), typically in 2–5 steps, each one
//! eigenvalue problem of order 2n (O(n³)).
//!
//! **H2 norm**: `‖G‖₂² = tr(C W_c Cᵀ)`, `W_c` the controllability Gramian (one Lyapunov
//! solve), finite only for a strictly proper model (D = 0).
//!
//! References: A. J. Laub, "Efficient multivariable frequency response computations", IEEE
//! TAC 26 (1981) 407–408; S. Boyd, V. Balakrishnan, "A regularity result for the singular
//! values of a transfer matrix and a quadratically convergent algorithm for computing its
//! L∞-norm", Systems & Control Letters 15 (1990) 1–7; N. A. Bruinsma, M. Steinbuch, "A fast
//! algorithm to compute the H∞-norm of a transfer function matrix", Systems & Control
//! Letters 14 (1990) 287–293.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat, MatRef, Par};
use serde::Serialize;

use super::balanced::{check_model, stable_by_eigenvalues, StabilityEvidence};
use super::ControlError;
use crate::linalg::{dense_eigenvalues, LinalgError};

/// `G(jω)` at a list of frequencies, with the evidence of the solves.
#[derive(Clone, Debug)]
pub struct FrequencyResponse {
    /// The frequencies ω (rad per unit time), as given.
    pub omegas: Vec<f64>,
    /// `G(jω)` for each ω (p × m).
    pub values: Vec<Mat<c64>>,
    /// The smallest pivot of the Hessenberg solves relative to `‖A‖_F` (`|re| + |im|`, as
    /// LAPACK): how close a `jω` came to an eigenvalue of A (small: the response there is
    /// large and its relative accuracy about ε over this figure).
    pub min_relative_pivot: f64,
}

/// A in Hessenberg form with B and C carried along: the state of Laub's method.
pub(crate) struct HessenbergModel {
    /// −H = −Uᵀ A U, row-major (H upper Hessenberg).
    neg_h: Vec<f64>,
    /// Uᵀ B, its columns one after the other.
    b: Vec<f64>,
    /// C U.
    c: Mat<f64>,
    d: Mat<f64>,
    /// ‖A‖_F (at least the smallest positive number).
    scale: f64,
    n: usize,
}

/// The work arrays of [`HessenbergModel::eval`], kept between frequencies.
pub(crate) struct EvalWork {
    mr: Vec<f64>,
    mi: Vec<f64>,
    xr: Vec<f64>,
    xi: Vec<f64>,
}

impl HessenbergModel {
    pub(crate) fn new(
        a: MatRef<'_, f64>,
        b: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        d: MatRef<'_, f64>,
    ) -> Self {
        let n = a.nrows();
        let mut h = a.to_owned();
        let mut u = Mat::<f64>::identity(n, n);
        crate::linalg::hessenberg_in_place(&mut h, &mut u, Par::Seq);
        let ub = u.transpose() * b;
        let m = b.ncols();
        let mut neg_h = vec![0.0; n * n];
        for j in 0..n {
            for (i, &v) in h.col_as_slice(j).iter().enumerate().take((j + 2).min(n)) {
                neg_h[i * n + j] = -v;
            }
        }
        let mut br = vec![0.0; n * m];
        for k in 0..m {
            br[k * n..(k + 1) * n].copy_from_slice(ub.col_as_slice(k));
        }
        HessenbergModel {
            neg_h,
            b: br,
            c: c * &u,
            d: d.to_owned(),
            scale: a.norm_l2().max(f64::MIN_POSITIVE),
            n,
        }
    }

    /// Work arrays for [`Self::eval`].
    pub(crate) fn work(&self) -> EvalWork {
        let (n, m) = (self.n, self.d.ncols());
        EvalWork {
            mr: vec![0.0; n * n],
            mi: vec![0.0; n * n],
            xr: vec![0.0; n * m],
            xi: vec![0.0; n * m],
        }
    }

    /// `G(jω)` and the smallest pivot of its solve (absolute).
    pub(crate) fn eval(
        &self,
        omega: f64,
        w: &mut EvalWork,
    ) -> Result<(Mat<c64>, f64), LinalgError> {
        let (n, m, p) = (self.n, self.d.ncols(), self.c.nrows());
        // M = jωI − H and R = UᵀB, row-major, real and imaginary parts apart
        // (only the Hessenberg part of each row: the solve never reads left of it)
        for i in 0..n {
            let row = i * n + i.saturating_sub(1)..(i + 1) * n;
            w.mr[row.clone()].copy_from_slice(&self.neg_h[row.clone()]);
            w.mi[row].fill(0.0);
            w.mi[i * n + i] = omega;
        }
        w.xr.copy_from_slice(&self.b);
        w.xi.fill(0.0);
        let piv = crate::linalg::complex_hessenberg_solve(
            n,
            m,
            [&mut w.mr, &mut w.mi],
            [&mut w.xr, &mut w.xi],
            "frequency response: jw is an eigenvalue of A (a pole on the imaginary axis)",
        )?;
        let g = Mat::<c64>::from_fn(p, m, |i, k| {
            let (mut re, mut im) = (self.d[(i, k)], 0.0);
            for l in 0..n {
                let cl = self.c[(i, l)];
                re += cl * w.xr[k * n + l];
                im += cl * w.xi[k * n + l];
            }
            c64::new(re, im)
        });
        Ok((g, piv))
    }
}

/// The frequency response `G(jω) = C (jωI − A)⁻¹ B + D` at the frequencies `omegas`.
///
/// # Algorithm
/// Laub's method (module doc): one Hessenberg reduction of A (about (10/3 + 4/3) n³ flops),
/// then per frequency one complex Hessenberg elimination (O(n²)) and the solve of its m
/// right-hand sides (O(n² m)) and the product with C (O(n m p)). A need not be stable.
///
/// # Accuracy
/// Backward stable per frequency (the Hessenberg reduction and the pivoted elimination):
/// `G(jω)` is accurate to about `ε ‖A‖ / pivot` relative, the figure
/// [`FrequencyResponse::min_relative_pivot`] reports.
///
/// # Errors
/// Shapes (A square n ≥ 1, B n × m, C p × n, D p × m), non-finite entries or frequencies,
/// [`LinalgError::Singular`] when a `jω` is an eigenvalue of A (to rounding: an exactly zero
/// pivot).
///
/// # Example
/// ```
/// use faer::Mat;
/// // G(s) = 1/(s + 1): |G(j)| = 1/√2
/// let a = Mat::<f64>::from_fn(1, 1, |_, _| -1.0);
/// let one = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
/// let zero = Mat::<f64>::zeros(1, 1);
/// let g = flexspace::control::frequency_response(
///     a.as_ref(), one.as_ref(), one.as_ref(), zero.as_ref(), &[1.0])?;
/// assert!((g.values[0][(0, 0)].norm() - 0.5f64.sqrt()).abs() < 1e-15);
/// # Ok::<(), flexspace::control::ControlError>(())
/// ```
pub fn frequency_response(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    omegas: &[f64],
) -> Result<FrequencyResponse, ControlError> {
    check_model(a, b, c, Some(d))?;
    check_frequencies(omegas)?;
    let model = HessenbergModel::new(a, b, c, d);
    let mut work = model.work();
    let mut values = Vec::with_capacity(omegas.len());
    let mut min_piv = f64::INFINITY;
    for &w in omegas {
        let (g, piv) = model.eval(w, &mut work)?;
        values.push(g);
        min_piv = min_piv.min(piv);
    }
    Ok(FrequencyResponse {
        omegas: omegas.to_vec(),
        values,
        min_relative_pivot: min_piv / model.scale,
    })
}

/// What the sensors of a modal model read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum ModalSensor {
    /// The displacements `y = CΦ q`.
    #[default]
    Displacement,
    /// The rates `ẏ = CΦ q̇`.
    Rate,
}

/// The frequency response of the modal model `q̈ᵢ + 2ζᵢωᵢq̇ᵢ + ωᵢ²qᵢ = (ΦᵀE u)ᵢ`, `y = CΦ q`
/// (or its rate), summed mode by mode in modal form:
///
/// ```text
/// G(jω) = Σᵢ (CΦ)ᵢ (ΦᵀE)ᵢᵀ / (ωᵢ² − ω² + 2j ζᵢ ωᵢ ω)      (times jω for the rates)
/// ```
///
/// # Algorithm
/// One complex reciprocal per mode and a rank-one update of the p × m response: O(N p m) per
/// frequency for N modes, exact in modal form (no reduction, no solve) — against O(N³) once and
/// O(N² m) per frequency for [`frequency_response`] on the 2N-state first-order form.
///
/// # Accuracy
/// Each term to a few ε relative; the sum loses accuracy only by cancellation between modes
/// (an antiresonance). [`FrequencyResponse::min_relative_pivot`] reports the smallest
/// `|ωᵢ² − ω² + 2jζᵢωᵢω| / max ωᵢ²` (`|re| + |im|`): how close a frequency came to a mode.
///
/// # Errors
/// The modal model's shapes and values ([`super::spillover`]'s checks), non-finite frequencies,
/// [`LinalgError::Singular`] at an undamped mode's own frequency (or ω = 0 with a rigid mode).
///
/// # Example
/// ```
/// use faer::Mat;
/// use flexspace::control::{modal_frequency_response, ModalModel, ModalSensor};
/// // one mode, ω₁ = 2, ζ = 0.05, unit input and output: G(2j) = 1/(2j ζ ω₁²) = −2.5j
/// let one = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
/// let model = ModalModel {
///     frequencies: &[2.0],
///     damping: &[0.05],
///     modal_input: one.as_ref(),
///     modal_output: one.as_ref(),
/// };
/// let g = modal_frequency_response(&model, &[2.0], ModalSensor::Displacement)?;
/// assert!((g.values[0][(0, 0)] - faer::c64::new(0.0, -2.5)).norm() < 1e-14);
/// # Ok::<(), flexspace::control::ControlError>(())
/// ```
pub fn modal_frequency_response(
    model: &super::ModalModel<'_>,
    omegas: &[f64],
    sensor: ModalSensor,
) -> Result<FrequencyResponse, ControlError> {
    let nm = super::modal::check_modal_model(model)?;
    check_frequencies(omegas)?;
    let (bm, cm) = (model.modal_input, model.modal_output);
    let (m, p) = (bm.ncols(), cm.nrows());
    let scale = model
        .frequencies
        .iter()
        .map(|w| w * w)
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut values = Vec::with_capacity(omegas.len());
    let mut min_piv = f64::INFINITY;
    // the modes' input rows and output columns, contiguous
    let rows: Vec<Vec<f64>> = (0..nm)
        .map(|i| (0..m).map(|k| bm[(i, k)]).collect())
        .collect();
    let cols: Vec<Vec<f64>> = (0..nm)
        .map(|i| (0..p).map(|l| cm[(l, i)]).collect())
        .collect();
    for &w in omegas {
        let mut g = Mat::<c64>::zeros(p, m);
        for i in 0..nm {
            let (wi, zi) = (model.frequencies[i], model.damping[i]);
            let den = c64::new(wi * wi - w * w, 2.0 * zi * wi * w);
            let size = den.re.abs() + den.im.abs();
            if size == 0.0 {
                return Err(LinalgError::Singular {
                    what: "modal frequency response: a frequency equals an undamped mode's (a pole on the imaginary axis)",
                }
                .into());
            }
            min_piv = min_piv.min(size);
            let f = match sensor {
                ModalSensor::Displacement => den.inv(),
                ModalSensor::Rate => c64::new(0.0, w) * den.inv(),
            };
            for (k, &b) in rows[i].iter().enumerate() {
                let fb = f * b;
                for (l, &c) in cols[i].iter().enumerate() {
                    g[(l, k)] += fb * c;
                }
            }
        }
        values.push(g);
    }
    Ok(FrequencyResponse {
        omegas: omegas.to_vec(),
        values,
        min_relative_pivot: min_piv / scale,
    })
}

/// Every frequency finite.
fn check_frequencies(omegas: &[f64]) -> Result<(), ControlError> {
    if let Some((i, &w)) = omegas.iter().enumerate().find(|(_, w)| !w.is_finite()) {
        return Err(LinalgError::NonFinite {
            what: "frequency list",
            row: i,
            col: 0,
            value: w,
        }
        .into());
    }
    Ok(())
}

/// The singular values of a complex matrix (faer's SVD).
fn singular_values(g: &Mat<c64>) -> Result<Vec<f64>, LinalgError> {
    if g.nrows() == 0 || g.ncols() == 0 {
        return Ok(Vec::new());
    }
    g.singular_values().map_err(|_| LinalgError::NoConvergence {
        what: "singular values of G(jw)",
        block: None,
    })
}

/// The largest singular value of a complex matrix.
pub(crate) fn sigma_max(g: &Mat<c64>) -> Result<f64, LinalgError> {
    Ok(singular_values(g)?.iter().copied().fold(0.0, f64::max))
}

/// Options of [`hinf_norm`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct HinfOptions {
    /// The relative gap between the bounds at which the iteration stops: the outcome's
    /// `upper_bound ≤ (1 + 2 tol) norm`, or `≤ (1 + NEAR_D_GAP) σ_max(D)` for a norm within
    /// [`NEAR_D_GAP`] of `σ_max(D)`. Default 10⁻¹⁰.
    pub tol: f64,
    /// The most level tests. Default 50.
    pub max_iterations: usize,
}

impl Default for HinfOptions {
    fn default() -> Self {
        HinfOptions {
            tol: 1e-10,
            max_iterations: 50,
        }
    }
}

/// The H∞ norm of a stable model and its evidence.
#[derive(Clone, Debug, Serialize)]
pub struct HinfOutcome {
    /// `‖G‖_∞`: the largest `σ_max(G(jω))` found, attained at `peak_frequency` (a lower bound
    /// that is a value of the function).
    pub norm: f64,
    /// The frequency of the peak (rad per unit time; `f64::INFINITY` when the peak is
    /// `σ_max(D)` at infinite frequency).
    pub peak_frequency: f64,
    /// A level γ with no imaginary eigenvalue of `H(γ)`, so `‖G‖_∞ < γ`; `None` when the last
    /// level still showed eigenvalues near the imaginary axis whose midpoints raised nothing
    /// (they were rounding of eigenvalues off the axis).
    pub upper_bound: Option<f64>,
    /// Level tests (Hamiltonian eigenvalue problems) taken.
    pub iterations: usize,
    /// At the last level, the smallest `|Re λ| / ‖H‖_F` over the eigenvalues (upper half-plane)
    /// not taken as crossings: how clear the last test was ([`IMAGINARY_AXIS`], [`CROSSING`]).
    pub last_level_margin: f64,
    /// The eigenvalues of A show it stable.
    pub stability: StabilityEvidence,
}

/// An eigenvalue λ of `H(γ)` is a candidate crossing when `|Re λ| ≤ IMAGINARY_AXIS · ‖H‖_F`:
/// above the rounding of a well-conditioned eigenvalue (ε‖H‖) by far. A candidate is a
/// crossing when γ is a singular value of `G(j Im λ)` to within [`CROSSING`] relative: the
/// check that removes eigenvalues near the axis that are not crossings (the poles of a lightly
/// damped model, or any eigenvalue when γ is near `σ_max(D)`, where `H` has entries of order
/// `1/(γ² − σ_max(D)²)` and its rounding `ε‖H‖` exceeds the model's scale). An eigenvalue
/// read wrongly as off the axis is a near double root, whose peak exceeds the level by a
/// second-order amount.
pub const IMAGINARY_AXIS: f64 = 1e-8;

/// The relative distance `min_k |σ_k(G(jω)) − γ| / γ` within which a candidate frequency is
/// taken as a crossing of the level γ ([`IMAGINARY_AXIS`]): loose, since a rejected true
/// crossing can hide a peak while an accepted false one costs one evaluation.
pub const CROSSING: f64 = 1e-3;

/// The number of poles (the least damped) at whose moduli the H∞ iteration's lower bound
/// starts, beside ω = 0 and ∞.
const START_POLES: usize = 16;

/// `|Re λ| / |λ|` (1 for λ = 0).
fn damping(z: c64) -> f64 {
    let r = z.norm();
    if r > 0.0 {
        z.re.abs() / r
    } else {
        1.0
    }
}

/// The Hamiltonian `H(γ)` of the module doc.
fn hamiltonian(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    gamma: f64,
) -> Result<Mat<f64>, ControlError> {
    let (n, m, p) = (a.nrows(), b.ncols(), c.nrows());
    let g2 = gamma * gamma;
    let (dtd, ddt) = (d.transpose() * d, d * d.transpose());
    let r = Mat::<f64>::from_fn(m, m, |i, j| dtd[(i, j)] - if i == j { g2 } else { 0.0 });
    let s = Mat::<f64>::from_fn(p, p, |i, j| ddt[(i, j)] - if i == j { g2 } else { 0.0 });
    // R, S negative definite for γ > σ_max(D): R⁻¹ [Dᵀ C, Bᵀ] and S⁻¹ C by LU
    let rl = r.partial_piv_lu();
    let sl = s.partial_piv_lu();
    let rdc = rl.solve(d.transpose() * c);
    let rbt = rl.solve(b.transpose());
    let sc = sl.solve(c);
    let h11 = a - b * &rdc;
    let h12 = (b * &rbt) * (-gamma);
    let h21 = (c.transpose() * &sc) * gamma;
    let h22 = -a.transpose() + c.transpose() * d * &rbt;
    let h = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => h11[(i, j)],
        (true, false) => h12[(i, j - n)],
        (false, true) => h21[(i - n, j)],
        (false, false) => h22[(i - n, j - n)],
    });
    crate::linalg::finite_result(h.as_ref(), "Hamiltonian of the H-infinity level test")?;
    Ok(h)
}

/// The first level tested above `σ_max(D)` sits this far above it (relative), then a hundred
/// times closer at each level that finds no crossing, down to [`NEAR_D_GAP`]: the
/// Hamiltonian's `R⁻¹` has entries of order `1/(γ² − σ_max(D)²)`, and at a relative gap of
/// 10⁻¹⁰ its rounding swamps crossings at the model's own frequencies (measured: a crossing at
/// ω = 6.8 disappears from the computed spectrum at γ = (1 + 2·10⁻¹⁰) σ_max(D)).
const D_GAP_START: f64 = 1e-4;

/// The closest relative gap to `σ_max(D)` a level is tested at: a norm within it of
/// `σ_max(D)` is returned with the bounds this far apart instead of `2 tol`.
pub const NEAR_D_GAP: f64 = 1e-8;

/// The H∞ norm `‖G‖_∞ = sup_ω σ_max(G(jω))` of the stable model (A, B, C, D), with the peak
/// frequency.
///
/// # Algorithm
/// The level-set iteration of Boyd–Balakrishnan and Bruinsma–Steinbuch (module doc): the
/// eigenvalues of A (stability, and the least damped poles' moduli as starting frequencies), then per
/// level the eigenvalues of the 2n × 2n Hamiltonian (faer's dense eigensolver, about
/// 10 (2n)³ flops) and `G` at the midpoints by [`frequency_response`]'s Hessenberg solves.
/// O(n³) per level, quadratic convergence.
///
/// # Accuracy
/// `norm` is a value of `σ_max(G(jω))`, computed to about ε relative; it is below the true
/// norm by at most the stopping gap `2 tol` plus the eigensolver's reading of the axis (a
/// peak is missed only when it exceeds the level by a second-order amount, [`IMAGINARY_AXIS`]).
/// The Hamiltonian's structure is not preserved (SLICOT AB13DD uses a symplectic URV
/// method, MB03XD): eigenvalues near the axis carry errors up to `√ε ‖H‖`, which this
/// threshold absorbs.
///
/// # Errors
/// Shapes, non-finite entries, [`ControlError::NotStable`] (the norm is infinite or the
/// model's L∞ norm is not its H∞ norm), a tolerance not in (0, 0.1), the iteration limit
/// ([`ControlError::NoConvergence`]), an eigensolver failure.
///
/// # Example
/// ```
/// use faer::Mat;
/// // G(s) = 1/(s² + 2ζs + 1), ζ = 0.1: the peak 1/(2ζ√(1−ζ²)) at ω = √(1 − 2ζ²)
/// let z = 0.1;
/// let a = Mat::<f64>::from_fn(2, 2, |i, j| [[0.0, 1.0], [-1.0, -2.0 * z]][i][j]);
/// let b = Mat::<f64>::from_fn(2, 1, |i, _| i as f64);
/// let c = Mat::<f64>::from_fn(1, 2, |_, j| 1.0 - j as f64);
/// let d = Mat::<f64>::zeros(1, 1);
/// let h = flexspace::control::hinf_norm(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(),
///     &Default::default())?;
/// let exact = 1.0 / (2.0 * z * (1.0 - z * z as f64).sqrt());
/// assert!((h.norm - exact).abs() < 1e-9 * exact);
/// assert!((h.peak_frequency - (1.0 - 2.0 * z * z as f64).sqrt()).abs() < 1e-4);
/// # Ok::<(), flexspace::control::ControlError>(())
/// ```
pub fn hinf_norm(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    opts: &HinfOptions,
) -> Result<HinfOutcome, ControlError> {
    check_model(a, b, c, Some(d))?;
    if !(opts.tol > 0.0 && opts.tol < 0.1) {
        return Err(LinalgError::BadTolerance {
            what: "H-infinity tolerance (in (0, 0.1))",
            value: opts.tol,
        }
        .into());
    }
    let poles = dense_eigenvalues(a)?;
    let stability = stable_by_eigenvalues(&poles)?;
    let model = HessenbergModel::new(a, b, c, d);
    let mut work = model.work();
    // the starting lower bound: D (infinite frequency), G(0), and G at the poles' moduli
    let dc = Mat::<c64>::from_fn(d.nrows(), d.ncols(), |i, j| c64::new(d[(i, j)], 0.0));
    let sigma_d = sigma_max(&dc)?;
    let (mut lower, mut peak) = (sigma_d, f64::INFINITY);
    // the least damped poles (smallest |Re λ| / |λ|) are where resonant peaks sit; a bounded
    // number of them keeps the start at O(n² m) per frequency, not O(n³ m) for all n
    let mut resonant: Vec<c64> = poles.iter().copied().filter(|z| z.im >= 0.0).collect();
    resonant.sort_by(|x, y| damping(*x).total_cmp(&damping(*y)));
    let mut starts: Vec<f64> = resonant
        .iter()
        .take(START_POLES)
        .map(|z| z.norm())
        .collect();
    starts.push(0.0);
    starts.sort_by(f64::total_cmp);
    starts.dedup_by(|x, y| (*x - *y).abs() <= 1e-12 * y.abs());
    for w in starts {
        let s = sigma_max(&model.eval(w, &mut work)?.0)?;
        if s > lower {
            (lower, peak) = (s, w);
        }
    }
    if lower <= 0.0 || lower.is_nan() {
        // G ≡ 0 to rounding (B or C zero): the norm is 0
        return Ok(HinfOutcome {
            norm: 0.0,
            peak_frequency: 0.0,
            upper_bound: Some(0.0),
            iterations: 0,
            last_level_margin: f64::INFINITY,
            stability,
        });
    }
    // levels near σ_max(D) are approached from above (D_GAP_START, NEAR_D_GAP)
    let mut d_gap = D_GAP_START;
    for it in 1..=opts.max_iterations {
        let mut gamma = (1.0 + 2.0 * opts.tol) * lower;
        let raised = sigma_d > 0.0 && gamma < (1.0 + d_gap) * sigma_d;
        if raised {
            gamma = (1.0 + d_gap) * sigma_d;
        }
        let h = hamiltonian(a, b, c, d, gamma)?;
        let hn = h.norm_l2();
        let eig = dense_eigenvalues(h.as_ref())?;
        // candidates: eigenvalues within the prefilter of the axis; crossings: the candidates
        // at whose frequency γ is a singular value of G (a computed eigenvalue of a badly
        // scaled H — γ near σ_max(D) — can sit near the axis without being a crossing)
        let mut freqs: Vec<f64> = Vec::new();
        let mut margin = f64::INFINITY;
        for z in &eig {
            let re = z.re.abs() / hn;
            if re <= IMAGINARY_AXIS && z.im > 0.0 {
                let sv = singular_values(&model.eval(z.im, &mut work)?.0)?;
                let off = sv
                    .iter()
                    .map(|&x| (x - gamma).abs())
                    .fold(f64::INFINITY, f64::min);
                if off <= CROSSING * gamma {
                    freqs.push(z.im);
                    continue;
                }
            }
            if z.im >= 0.0 {
                margin = margin.min(re);
            }
        }
        if freqs.is_empty() {
            if raised && d_gap > NEAR_D_GAP {
                d_gap /= 100.0;
                continue;
            }
            return Ok(HinfOutcome {
                norm: lower,
                peak_frequency: peak,
                upper_bound: Some(gamma),
                iterations: it,
                last_level_margin: margin,
                stability,
            });
        }
        freqs.push(0.0);
        freqs.sort_by(f64::total_cmp);
        for pair in freqs.windows(2) {
            let w = 0.5 * (pair[0] + pair[1]);
            let s = sigma_max(&model.eval(w, &mut work)?.0)?;
            if s > lower {
                (lower, peak) = (s, w);
            }
        }
        if (lower <= gamma || lower.is_nan()) && raised && d_gap > NEAR_D_GAP {
            d_gap /= 100.0;
            continue;
        }
        if lower <= gamma || lower.is_nan() {
            // no midpoint rose above the level: the eigenvalues read as imaginary were not
            // crossings of σ_max; the norm is `lower` to the gap, without an upper level
            return Ok(HinfOutcome {
                norm: lower,
                peak_frequency: peak,
                upper_bound: None,
                iterations: it,
                last_level_margin: margin,
                stability,
            });
        }
    }
    Err(ControlError::NoConvergence {
        what: "H-infinity level-set iteration",
        iterations: opts.max_iterations,
        last: lower,
    })
}

/// The H2 norm of a stable strictly proper model and its evidence.
#[derive(Clone, Debug, Serialize)]
pub struct H2Outcome {
    /// `‖G‖₂ = √tr(C W_c Cᵀ)`.
    pub norm: f64,
    /// The relative residual of the Gramian's Lyapunov solve.
    pub gramian_residual: f64,
    /// What shows A stable.
    pub stability: StabilityEvidence,
}

/// The H2 norm `‖G‖₂ = (1/2π ∫ ‖G(jω)‖_F² dω)^{1/2} = √tr(C W_c Cᵀ)` of the stable strictly
/// proper model (A, B, C) (`G(s) = C (sI − A)⁻¹ B`; with a nonzero D the norm is infinite).
///
/// # Algorithm
/// The controllability Gramian by one Lyapunov solve (O(n³), [`super::gramians`]' route: the
/// sign iteration, which certifies A stable, else Bartels–Stewart and A's eigenvalues), then
/// the trace, O(n² p).
///
/// # Accuracy
/// The Gramian to its residual (about ε κ); the trace of the positive semidefinite
/// `C W_c Cᵀ` loses nothing more.
///
/// # Errors
/// Shapes, non-finite entries, [`ControlError::NotStable`], a Lyapunov failure.
///
/// # Example
/// ```
/// use faer::Mat;
/// // G(s) = 1/(s + 2): ‖G‖₂² = ∫₀^∞ e^{−4t} dt = 1/4
/// let a = Mat::<f64>::from_fn(1, 1, |_, _| -2.0);
/// let one = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
/// let h2 = flexspace::control::h2_norm(a.as_ref(), one.as_ref(), one.as_ref())?;
/// assert!((h2.norm - 0.5).abs() < 1e-15);
/// # Ok::<(), flexspace::control::ControlError>(())
/// ```
pub fn h2_norm(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<H2Outcome, ControlError> {
    check_model(a, b, c, None)?;
    let (wc, stability) = super::balanced::controllability_gramian(a, b)?;
    let cw = c * &wc.x;
    let mut t = 0.0;
    for i in 0..c.nrows() {
        for k in 0..a.nrows() {
            t += cw[(i, k)] * c[(i, k)];
        }
    }
    let norm = t.max(0.0).sqrt();
    crate::linalg::finite_result(Mat::<f64>::from_fn(1, 1, |_, _| norm).as_ref(), "H2 norm")?;
    Ok(H2Outcome {
        norm,
        gramian_residual: wc.relative_residual,
        stability,
    })
}
