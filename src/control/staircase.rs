//! The orthogonal controllability staircase with audited rank decisions and a PBH arbiter.

use super::ControlError;
use faer::linalg::matmul::matmul;
use faer::{c64, Accum, Mat, MatRef, Par};
use serde::Serialize;

use super::pbh::{refine, PBH_FACTOR};
use super::{check_pair, frobenius};
use crate::linalg::{
    dense_eigenvalues, ldexp, max_abs, pow2_exponent, scaled_by_pow2, LinalgError,
};

/// The constant c of the default staircase threshold `c · n · (j + 1) · ε · ‖·‖_F`.
const NOISE_FACTOR: f64 = 10.0;

/// Cap on the amplification factor of the close band (see [`ControllabilityOptions`]).
const MAX_AMPLIFICATION: f64 = 1e6;

/// Options for [`controllability`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ControllabilityOptions {
    /// Relative threshold `t` on the singular values of every rank decision: a singular value of
    /// step 0 (the rank of B) counts when it exceeds `t · ‖B‖_F`, one of a later step when it
    /// exceeds `t · ‖A‖_F`. `None` for the default, which grows with the step j:
    /// `t_j = 10 · n · (j + 1) · ε`. Why not LAPACK's fixed `n ε`: each stair applies one more
    /// rotation to the whole of A, and the rounding noise in a block that is exactly zero grows
    /// with the number of stairs (measured, pairs with a hidden uncontrollable part, one input:
    /// n = 10, noise 1.1e-13 ≈ 4.5 n ε ‖A‖_F at step 7; n = 12, 6.6e-13 ≈ 2.4 n (j + 1) ε ‖A‖_F
    /// at step 9 — above a fixed `n ε` or even `n² ε` threshold).
    pub tol: Option<f64>,
    /// Width of the band of close decisions (default 100): a kept singular value is close when
    /// it lies below `close_factor · τ_j · a_j` — `a_j = max(1, max_{i<j} N_i / σ_kept,i)` is
    /// the first-order amplification of rounding noise by the earlier stairs' rotations, which
    /// are ill-determined when their smallest kept singular value `σ_kept,i` is small against
    /// the block's norm `N_i` (measured: noise 1.0e-12 right after a stair with σ_kept = 6.9e-4;
    /// capped at 1e6) — and a dropped one is close when it lies above `τ_j / close_factor`.
    pub close_factor: f64,
    /// Settle close decisions by PBH (default true): when every kept singular value of a step
    /// is close, or nothing is kept and the largest dropped one is close, the hypothesis "the
    /// staircase stops here" is tested: each eigenvalue λ of the remaining block is refined
    /// by minimising `σ_min[A − λI, B]` near it (the fixed point of
    /// [`distance_estimate`](super::distance_estimate)); if every refined margin is at most
    /// `100 · n · ε · max(‖A‖_F, ‖B‖_F)`, the remaining states are uncontrollable (the pair is
    /// within rounding of a pair for which they are), otherwise the close singular values are
    /// kept.
    pub arbiter: bool,
    /// Check the staircase's controllable part `(Ã₁₁, B̃₁)` mode by mode (default true): its
    /// left eigenvectors w (faer, O(k³)) give for every eigenvalue λ the certificate
    /// `c = ‖wᴴ[Ã₁₁ − λI, B̃₁]‖ / ‖w‖`, an upper bound on `σ_min[Ã₁₁ − λI, B̃₁]` (the
    /// perturbation `−w wᴴ[Ã₁₁ − λI, B̃₁] / ‖w‖²` of that norm makes λ uncontrollable, and with
    /// it the whole pair loses a controllable state). A mode with `c ≤ 100 · n · ε · max(‖A‖_F, ‖B‖_F)`
    /// is uncontrollable to working precision, whatever the staircase said; it is counted out of
    /// the controllable dimension. Why this is needed: the staircase is backward stable, but a
    /// pair within rounding of an uncontrollable one can have a staircase with no small
    /// coupling at all (Paige 1981): measured, a hidden 50-state block of a 150-state single
    /// input pair gave the coupling 0.52 at step 100 while every hidden mode's PBH margin was
    /// below 4e-15.
    pub modal_check: bool,
}

impl ControllabilityOptions {
    /// The bare staircase: no PBH arbiter, no modal check (what SLICOT AB01ND computes; the
    /// figure to time against it).
    pub fn staircase_only() -> Self {
        ControllabilityOptions {
            arbiter: false,
            modal_check: false,
            ..Self::default()
        }
    }

    /// The same options with the relative threshold `tol` (see [`Self::tol`]).
    pub fn with_tol(self, tol: f64) -> Self {
        ControllabilityOptions {
            tol: Some(tol),
            ..self
        }
    }

    /// The same options with the close band `close_factor` (see [`Self::close_factor`]).
    pub fn with_close_factor(self, close_factor: f64) -> Self {
        ControllabilityOptions {
            close_factor,
            ..self
        }
    }
}

impl Default for ControllabilityOptions {
    fn default() -> Self {
        ControllabilityOptions {
            tol: None,
            close_factor: 100.0,
            arbiter: true,
            modal_check: true,
        }
    }
}

/// What the PBH arbiter did at a rank decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Arbiter {
    /// Not consulted.
    None,
    /// PBH confirmed that the remaining states are uncontrollable: the staircase stops here
    /// (whether the threshold had kept or dropped the close singular values).
    ConfirmedStop,
    /// PBH found a remaining mode controllable: the close singular values were kept.
    RefutedStop,
}

/// One rank decision of the staircase (singular values in the units of the pair as given).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RankDecision {
    /// Step (0 = the rank of B).
    pub step: usize,
    /// The rank decided (the stair size).
    pub rank: usize,
    /// The singular values of the step's block, non-increasing.
    pub singular_values: Vec<f64>,
    /// The threshold τ_j of the step.
    pub threshold: f64,
    /// Whether a kept or dropped singular value lies in the close band.
    pub close: bool,
    /// What the PBH arbiter did.
    pub arbiter: Arbiter,
    /// The largest refined PBH margin the arbiter found (when consulted), in the units of the
    /// pair after the power-of-two scaling of A and B (max entries in [0.5, 1)).
    pub arbiter_margin: Option<f64>,
}

/// The outcome of [`controllability`].
#[derive(Clone, Debug, Serialize)]
pub struct ControllabilityOutcome {
    /// Order of A.
    pub n: usize,
    /// The verdict: all n states reached.
    pub controllable: bool,
    /// `"staircase"`, with `+pbh` when the PBH arbiter settled a close decision and `+modal`
    /// when the modal check found modes the staircase had counted controllable.
    pub verdict_from: &'static str,
    /// Dimension of the controllable subspace: the staircase's, less the modes the modal check
    /// certified uncontrollable.
    pub controllable_dim: usize,
    /// The staircase's own dimension (the size of the reached part of `Tᵀ A T`).
    pub staircase_dim: usize,
    /// The smallest modal certificate among the modes counted controllable (scaled units, like
    /// `pbh_tol`), when the modal check ran: the mode closest to uncontrollable, an upper bound
    /// on its PBH margin.
    pub min_modal_certificate: Option<f64>,
    /// Stair sizes `r₀ ≥ r₁ ≥ …` (sum = `controllable_dim`).
    pub stairs: Vec<usize>,
    /// Eigenvalues of the uncontrollable part `Ã₂₂`, then those of the modes the modal check
    /// certified, as `[re, im]`.
    #[serde(serialize_with = "crate::linalg::serialize_pairs")]
    pub uncontrollable_eigenvalues: Vec<c64>,
    /// Every rank decision, with its margins.
    pub decisions: Vec<RankDecision>,
    /// The PBH threshold the arbiter used (scaled units, see [`RankDecision::arbiter_margin`]).
    pub pbh_tol: f64,
    /// The orthogonal `T` with `Tᵀ A T`, `Tᵀ B` in staircase form.
    #[serde(skip)]
    pub t: Mat<f64>,
    /// `Tᵀ A T`, in staircase form: the coupling of each stair into the states below the next
    /// stair, and of the reached states into the uncontrollable ones, is exactly zero.
    #[serde(skip)]
    pub a: Mat<f64>,
    /// `Tᵀ B`: rows below the first stair exactly zero.
    #[serde(skip)]
    pub b: Mat<f64>,
}

impl ControllabilityOutcome {
    /// Whether any rank decision was close.
    pub fn any_close(&self) -> bool {
        self.decisions.iter().any(|d| d.close)
    }
}

/// Euclidean norm, scaled against underflow and overflow.
fn norm2(x: &[f64]) -> f64 {
    let m = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    // scale by a power of two near 1/m (exact; no division per entry)
    let k = pow2_exponent(m);
    let h = k / 2;
    let (f1, f2) = (2f64.powi(h), 2f64.powi(k - h));
    let mut acc = [0.0f64; 4];
    let chunks = x.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for t in 0..4 {
            let y = c[t] * f1 * f2;
            acc[t] += y * y;
        }
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for &v in rest {
        let y = v * f1 * f2;
        s += y * y;
    }
    ldexp(s.sqrt(), -k)
}

/// A Householder reflector `H = I − τ v vᵀ` (v₀ = 1) with `H x = β e₀` (LAPACK `dlarfg`).
/// Returns `(τ, β, v)`; `τ = 0` when x is already a multiple of e₀.
fn reflector(x: &[f64]) -> (f64, f64, Vec<f64>) {
    let alpha = x[0];
    let xn = norm2(&x[1..]);
    let mut v = x.to_vec();
    v[0] = 1.0;
    if xn == 0.0 {
        return (0.0, alpha, v);
    }
    let beta = -alpha.signum() * norm2(&[alpha, xn]);
    let tau = (beta - alpha) / beta;
    let scal = 1.0 / (alpha - beta);
    for w in &mut v[1..] {
        *w *= scal;
    }
    (tau, beta, v)
}

/// The hand loops compiled twice: for the baseline target and, on x86-64, with AVX2 and FMA
/// (chosen at run time by `is_x86_feature_detected!`): the same source, four lanes instead of
/// two, and fused multiply–adds (one rounding instead of two: at least as accurate; results can
/// differ in the last bit between machines with and without FMA, as faer's own kernels do).
fn apply_left_loops(
    m: &mut Mat<f64>,
    r0: usize,
    cols: std::ops::Range<usize>,
    v: &[f64],
    tau: f64,
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA (checked just above).
        return unsafe { apply_left_avx2(m, r0, cols, v, tau) };
    }
    apply_left_loops_body::<false>(m, r0, cols, v, tau)
}

fn apply_right_loops(m: &mut Mat<f64>, c0: usize, v: &[f64], tau: f64, w: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA (checked just above).
        return unsafe { apply_right_avx2(m, c0, v, tau, w) };
    }
    apply_right_loops_body::<false>(m, c0, v, tau, w)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn apply_left_avx2(
    m: &mut Mat<f64>,
    r0: usize,
    cols: std::ops::Range<usize>,
    v: &[f64],
    tau: f64,
) {
    apply_left_loops_body::<true>(m, r0, cols, v, tau)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn apply_right_avx2(m: &mut Mat<f64>, c0: usize, v: &[f64], tau: f64, w: &mut [f64]) {
    apply_right_loops_body::<true>(m, c0, v, tau, w)
}

/// Below this many entries a reflector is applied by the hand loops, above by faer's products
/// (faer's dispatch cost dominates small updates). Measured, single input, ms per staircase
/// with thresholds 1024 / 4096 / 16384: n = 40: 0.054 / 0.039 / 0.039; n = 80: 0.269 / 0.236 /
/// 0.230; n = 200: 3.79 / 2.73 / 2.80.
const SMALL_UPDATE: usize = 4096;

/// Dot product with eight independent accumulators: a plain `zip().sum()` is one dependent
/// chain of additions (IEEE order forbids the compiler to reassociate it), four cycles per
/// element; this one vectorises (measured: the single-input staircase at n = 100 went from
/// 1.19 ms to 1.13 ms — the loops are memory-bound beyond n ≈ 100).
#[inline(always)]
fn dot<const FMA: bool>(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let xc = x.chunks_exact(8);
    let yc = y.chunks_exact(8);
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for k in 0..8 {
            acc[k] = fmadd::<FMA>(a[k], b[k], acc[k]);
        }
    }
    let mut s = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    for (a, b) in xr.iter().zip(yr) {
        s = fmadd::<FMA>(*a, *b, s);
    }
    s
}

/// `a · b + c`, fused (one rounding) when `FMA` — only ever instantiated so inside functions
/// compiled with the `fma` target feature, where `mul_add` is one instruction (elsewhere it is a
/// slow library call).
#[inline(always)]
fn fmadd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// `M[r0.., cols] ← H M[r0.., cols]`.
#[inline(always)]
fn apply_left_loops_body<const FMA: bool>(
    m: &mut Mat<f64>,
    r0: usize,
    cols: std::ops::Range<usize>,
    v: &[f64],
    tau: f64,
) {
    for j in cols {
        let col = &mut m.col_as_slice_mut(j)[r0..r0 + v.len()];
        let w = dot::<FMA>(col, v);
        if w != 0.0 {
            let w = -tau * w;
            for (x, y) in col.iter_mut().zip(v) {
                *x = fmadd::<FMA>(w, *y, *x);
            }
        }
    }
}

/// Rows per block of [`apply_right`]: 64 rows of up to a few hundred columns stay in L2 between
/// the two passes.
const ROW_BLOCK: usize = 64;

/// `M[:, c0..c0+len(v)] ← M[:, c0..] H`, by blocks of rows so that the second pass (the
/// update) finds the block the first pass (`w = M v`) read still in cache.
#[inline(always)]
fn apply_right_loops_body<const FMA: bool>(
    m: &mut Mat<f64>,
    c0: usize,
    v: &[f64],
    tau: f64,
    w: &mut [f64],
) {
    let nrows = m.nrows();
    let mut r = 0;
    while r < nrows {
        let re = (r + ROW_BLOCK).min(nrows);
        let wb = &mut w[r..re];
        wb.fill(0.0);
        for (t, &vt) in v.iter().enumerate() {
            if vt != 0.0 {
                for (x, y) in wb.iter_mut().zip(&m.col_as_slice(c0 + t)[r..re]) {
                    *x = fmadd::<FMA>(vt, *y, *x);
                }
            }
        }
        for (t, &vt) in v.iter().enumerate() {
            let f = -tau * vt;
            if f != 0.0 {
                for (x, y) in m.col_as_slice_mut(c0 + t)[r..re].iter_mut().zip(wb.iter()) {
                    *x = fmadd::<FMA>(f, *y, *x);
                }
            }
        }
        r = re;
    }
}

/// `M[r0.., cols] ← H M[r0.., cols]` (`wᵀ = vᵀM`, `M −= τ v wᵀ`), by faer's matrix products,
/// which dispatch to the machine's widest SIMD at run time (the hand loops they replace were
/// 1.3× slower than SLICOT's BLAS-backed AB01ND at n = 50…100, measured).
fn apply_left(m: &mut Mat<f64>, r0: usize, cols: std::ops::Range<usize>, v: &[f64], tau: f64) {
    if cols.is_empty() {
        return;
    }
    if v.len() * cols.len() < SMALL_UPDATE {
        return apply_left_loops(m, r0, cols, v, tau);
    }
    let len = v.len();
    let vr = MatRef::from_row_major_slice(v, 1, len);
    let vc = MatRef::from_column_major_slice(v, len, 1);
    let mut sub = m.as_mut().submatrix_mut(r0, cols.start, len, cols.len());
    let mut w = Mat::<f64>::zeros(1, cols.len());
    matmul(w.as_mut(), Accum::Replace, vr, sub.as_ref(), 1.0, Par::Seq);
    matmul(sub.as_mut(), Accum::Add, vc, w.as_ref(), -tau, Par::Seq);
}

/// `M[:, c0..c0+len(v)] ← M[:, c0..] H` (`w = Mv`, `M −= τ w vᵀ`), by faer's products.
fn apply_right(m: &mut Mat<f64>, c0: usize, v: &[f64], tau: f64, w: &mut [f64]) {
    let len = v.len();
    let nrows = m.nrows();
    if len * nrows < SMALL_UPDATE {
        return apply_right_loops(m, c0, v, tau, w);
    }
    let vr = MatRef::from_row_major_slice(v, 1, len);
    let vc = MatRef::from_column_major_slice(v, len, 1);
    let mut sub = m.as_mut().submatrix_mut(0, c0, nrows, len);
    let mut wm = faer::MatMut::from_column_major_slice_mut(&mut w[..nrows], nrows, 1);
    matmul(wm.as_mut(), Accum::Replace, sub.as_ref(), vc, 1.0, Par::Seq);
    matmul(sub.as_mut(), Accum::Add, wm.as_ref(), vr, -tau, Par::Seq);
}

/// Controllability of `(A, B)` by the orthogonal controllability staircase (SLICOT AB01ND /
/// MATLAB `ctrbf`), every rank decision audited and the close ones settled by PBH.
///
/// # Algorithm
/// A and B are first scaled by exact powers of two (max entries in [0.5, 1); the verdict does
/// not depend on the scaling of A or of B). `Z₀ = B`. At step j the block `Zⱼ` (rows: the
/// states not yet reached; columns: B, or the previous stair's columns of A) is reduced by
/// Householder reflectors to `[R; 0]`, and `R` by its SVD to `[Σ Vᵀ; 0]`; every transformation
/// is applied to A from both sides and accumulated in T. The rank `rⱼ` is the number of
/// singular values above `τⱼ` ([`ControllabilityOptions::tol`]); the dropped ones are set to
/// zero. The staircase stops when a rank is 0 (the remaining `Ã₂₂` is uncontrollable: its
/// eigenvalues are returned) or all n states are reached. Close decisions are settled by the
/// PBH arbiter ([`ControllabilityOptions::arbiter`]) and reported.
///
/// # Complexity
/// O(n³) overall (each reflector costs O(n · rows) on A and T; a full stair of size r costs
/// O(n · rows · r)), plus O(n r²) per SVD of a stair's `R`. The arbiter, when consulted, costs
/// one eigenvalue decomposition of the remaining block and a few complex SVDs of n × (n + m).
///
/// # Numerical behaviour
/// Orthogonal transformations only: the computed form is the exact staircase of a pair within
/// `O(n ε ‖[A B]‖)` of the given one. The only judgements are the thresholds, and all of them are
/// returned. Measured (`proptests/control.rs`, `benches/peers`): pairs with a hidden
/// uncontrollable block (coupled into the rest, then a random orthogonal similarity) are found
/// uncontrollable with the right dimension where SLICOT's AB01ND at its default tolerance calls
/// some of them controllable (order 40, 20 + 20: AB01ND 40, here 20); random standard-normal
/// single-input pairs up to n = 400 are found controllable, where NumPy's Kalman rank is wrong
/// from n = 20 on.
/// Limit: a pair whose distance to uncontrollability is between rounding level and the
/// thresholds is genuinely ambiguous; the decisions are then flagged `close`.
///
/// # Errors
/// Shape errors, empty A, NaN/Inf, a negative or non-finite `tol` or `close_factor < 1`,
/// SVD/eigenvalue non-convergence.
///
/// # References
/// P. Van Dooren, "The generalized eigenstructure problem in linear system theory", IEEE TAC 26
/// (1981); C. C. Paige, "Properties of numerical algorithms related to computing
/// controllability", IEEE TAC 26 (1981); SLICOT AB01ND; NASA CR-169360 Chapter III eqs 1–5.
///
/// # Examples
/// ```
/// use flexspace::control::{controllability, ControllabilityOptions};
/// // two decoupled integrators, only the first driven
/// let a = faer::mat![[0.0, 0.0], [0.0, 0.0]];
/// let b = faer::mat![[1.0], [0.0]];
/// let c = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default()).unwrap();
/// assert!(!c.controllable);
/// assert_eq!(c.controllable_dim, 1);
/// ```
pub fn controllability(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    opts: &ControllabilityOptions,
) -> Result<ControllabilityOutcome, ControlError> {
    check_pair(a, b)?;
    check_options(opts)?;
    let sc = ScaledPair::new(a, b, opts);
    let (n, m) = (sc.n, sc.m);
    let mut st = Staircase::new(&sc);
    while st.off < n {
        let (zc0, zc1) = if st.step == 0 {
            (0, m)
        } else {
            (st.prev, st.off)
        };
        let cols = zc1 - zc0;
        if cols == 0 {
            break;
        }
        let rows = n - st.off;
        let k = rows.min(cols);
        st.householder_qr(zc0, k);
        let sv = st.stair_singular_values(zc0, k, cols)?;
        let r = st.decide_rank(&sv)?;
        // the entries decided zero: rows off + r .. of the block
        {
            let off = st.off;
            let host = if st.step == 0 { &mut st.bt } else { &mut st.at };
            for j in zc0..zc1 {
                host.col_as_slice_mut(j)[off + r..].fill(0.0);
            }
        }
        if r == 0 {
            break;
        }
        let nrm = if st.step == 0 { sc.norm_b } else { sc.norm_a };
        st.amplification = st.amplification.max(nrm / sv[r - 1]).min(MAX_AMPLIFICATION);
        st.stairs.push(r);
        st.prev = st.off;
        st.off += r;
        st.step += 1;
    }
    st.finish()
}

/// Checks `tol` (finite, ≥ 0) and `close_factor` (finite, ≥ 1).
fn check_options(opts: &ControllabilityOptions) -> Result<(), ControlError> {
    if let Some(t) = opts.tol {
        if !(t.is_finite() && t >= 0.0) {
            return Err(LinalgError::BadTolerance {
                what: "controllability tolerance",
                value: t,
            }
            .into());
        }
    }
    if !(opts.close_factor.is_finite() && opts.close_factor >= 1.0) {
        return Err(LinalgError::BadTolerance {
            what: "controllability close_factor (must be >= 1)",
            value: opts.close_factor,
        }
        .into());
    }
    Ok(())
}

/// The pair scaled by powers of two, with its norms and the PBH threshold.
struct ScaledPair<'a> {
    opts: &'a ControllabilityOptions,
    n: usize,
    m: usize,
    ea: i32,
    eb: i32,
    a0: Mat<f64>,
    b0: Mat<f64>,
    norm_a: f64,
    norm_b: f64,
    pbh_tol: f64,
}

impl<'a> ScaledPair<'a> {
    /// A and B scaled to max entries in [0.5, 1), their Frobenius norms and the PBH threshold.
    fn new(a: MatRef<'_, f64>, b: MatRef<'_, f64>, opts: &'a ControllabilityOptions) -> Self {
        let n = a.nrows();
        let m = b.ncols();
        let ea = pow2_exponent(max_abs(a));
        let eb = pow2_exponent(max_abs(b));
        let a0 = scaled_by_pow2(a, ea);
        let b0 = scaled_by_pow2(b, eb);
        let norm_a = frobenius(a0.as_ref());
        let norm_b = frobenius(b0.as_ref());
        let pbh_tol = PBH_FACTOR * n as f64 * f64::EPSILON * norm_a.max(norm_b);
        ScaledPair {
            opts,
            n,
            m,
            ea,
            eb,
            a0,
            b0,
            norm_a,
            norm_b,
            pbh_tol,
        }
    }

    /// The rank threshold τⱼ of step j.
    fn threshold(&self, step: usize) -> f64 {
        let n = self.n;
        let nrm = if step == 0 { self.norm_b } else { self.norm_a };
        match self.opts.tol {
            Some(t) => t * nrm,
            None => NOISE_FACTOR * n as f64 * (step + 1) as f64 * f64::EPSILON * nrm,
        }
    }
}

/// The staircase in progress: the transformed pair, the transformations so far, the stairs and
/// decisions, and the arbiter's state.
struct Staircase<'a> {
    sc: &'a ScaledPair<'a>,
    at: Mat<f64>,
    bt: Mat<f64>,
    ops: Vec<TOp>,
    w: Vec<f64>,
    off: usize,
    prev: usize,
    stairs: Vec<usize>,
    decisions: Vec<RankDecision>,
    amplification: f64,
    consulted: bool,
    eig_a: Option<Vec<c64>>,
    step: usize,
}

impl<'a> Staircase<'a> {
    /// The staircase's start: the scaled pair, nothing reached.
    fn new(sc: &'a ScaledPair<'a>) -> Self {
        Staircase {
            sc,
            at: sc.a0.clone(),
            bt: sc.b0.clone(),
            // T = O₁ O₂ ⋯ (reflectors and stair rotations, in order), accumulated backwards at
            // the end (see `accumulate_t`)
            ops: Vec::new(),
            w: vec![0.0; sc.n],
            off: 0,  // states reached so far
            prev: 0, // first column of the previous stair
            stairs: Vec::new(),
            decisions: Vec::new(),
            amplification: 1.0,
            consulted: false,
            eig_a: None,
            step: 0,
        }
    }

    /// Reduces the block Z (first column `zc0`, k reflectors) to `[R; 0]` by Householder
    /// reflectors, each applied to the pair from both sides and recorded for T.
    fn householder_qr(&mut self, zc0: usize, k: usize) {
        let (n, m, step, off) = (self.sc.n, self.sc.m, self.step, self.off);
        // Householder QR of Z, every reflector applied to the whole pair
        for c in 0..k {
            let r0 = off + c;
            let x: Vec<f64> = if step == 0 {
                self.bt.col_as_slice(zc0 + c)[r0..].to_vec()
            } else {
                self.at.col_as_slice(zc0 + c)[r0..].to_vec()
            };
            let (tau, beta, v) = reflector(&x);
            {
                let host = if step == 0 {
                    &mut self.bt
                } else {
                    &mut self.at
                };
                let col = host.col_as_slice_mut(zc0 + c);
                col[r0] = beta;
                col[r0 + 1..].fill(0.0);
            }
            if tau == 0.0 {
                continue;
            }
            if step == 0 {
                apply_left(&mut self.bt, r0, zc0 + c + 1..m, &v, tau);
                apply_left(&mut self.at, r0, 0..n, &v, tau);
            } else {
                // columns before the previous stair are zero in these rows
                apply_left(&mut self.at, r0, zc0 + c + 1..n, &v, tau);
            }
            apply_right(&mut self.at, r0, &v, tau, &mut self.w);
            self.ops.push(TOp::Reflector {
                step_start: off,
                r0,
                tau,
                v,
            });
        }
    }

    /// The singular values of the stair's R (k × cols); for more than one column its SVD
    /// rotation U is applied to the pair and recorded for T.
    fn stair_singular_values(
        &mut self,
        zc0: usize,
        k: usize,
        cols: usize,
    ) -> Result<Vec<f64>, ControlError> {
        let (step, off) = (self.step, self.off);
        // singular values of R (k × cols) and, for more than one column, its rotation U
        let sv: Vec<f64> = if cols == 1 {
            let host = if step == 0 { &self.bt } else { &self.at };
            vec![host[(off, zc0)].abs()]
        } else {
            let host = if step == 0 { &self.bt } else { &self.at };
            let r = Mat::<f64>::from_fn(k, cols, |i, j| host[(off + i, zc0 + j)]);
            let svd = r.svd().map_err(|_| LinalgError::NoConvergence {
                what: "staircase singular value decomposition",
                block: Some(step),
            })?;
            let u = svd.U().to_owned();
            rotate_rows(
                &mut self.at,
                off,
                u.as_ref(),
                if step == 0 { 0 } else { zc0 },
            );
            if step == 0 {
                rotate_rows(&mut self.bt, off, u.as_ref(), 0);
            }
            rotate_cols(&mut self.at, off, u.as_ref());
            self.ops.push(TOp::Rotation { off, u: u.clone() });
            (0..k).map(|i| svd.S()[i]).collect()
        };
        Ok(sv)
    }

    /// The rank of the step from its singular values `sv`: the threshold's count, settled by
    /// the PBH arbiter when close; the decision is recorded.
    fn decide_rank(&mut self, sv: &[f64]) -> Result<usize, ControlError> {
        let (sc, opts, step) = (self.sc, self.sc.opts, self.step);
        let tau_j = sc.threshold(step);
        let mut r = sv.iter().filter(|&&x| x > tau_j).count();
        let close_hi = opts.close_factor * tau_j * self.amplification;
        let close_lo = tau_j / opts.close_factor;
        let kept_close = r > 0 && sv[r - 1] <= close_hi;
        let dropped_close = r < sv.len() && sv[r] >= close_lo && sv[r] > 0.0;
        let mut arbiter = Arbiter::None;
        let mut arbiter_margin = None;
        let all_kept_close = r > 0 && sv[0] <= close_hi;
        if opts.arbiter && (all_kept_close || (r == 0 && dropped_close)) {
            self.consulted = true;
            if self.eig_a.is_none() {
                self.eig_a = Some(dense_eigenvalues(sc.a0.as_ref())?);
            }
            let ev_a = self.eig_a.as_deref().unwrap_or(&[]);
            let (stop, margin) =
                remaining_uncontrollable(&sc.a0, &sc.b0, ev_a, &self.at, self.off, sc.pbh_tol)?;
            arbiter_margin = Some(margin);
            if stop {
                arbiter = Arbiter::ConfirmedStop;
                r = 0;
            } else if r == 0 {
                arbiter = Arbiter::RefutedStop;
                r = sv.iter().filter(|&&x| x >= close_lo && x > 0.0).count();
            } else {
                arbiter = Arbiter::RefutedStop;
            }
        }
        let unit = if step == 0 { sc.eb } else { sc.ea };
        self.decisions.push(RankDecision {
            step,
            rank: r,
            singular_values: sv.iter().map(|&x| ldexp(x, -unit)).collect(),
            threshold: ldexp(tau_j, -unit),
            close: kept_close || dropped_close,
            arbiter,
            arbiter_margin,
        });
        Ok(r)
    }

    /// The outcome: the uncontrollable part's eigenvalues, the modal check, T, and the form
    /// back in the units of the pair as given.
    fn finish(self) -> Result<ControllabilityOutcome, ControlError> {
        let (sc, opts, n, off) = (self.sc, self.sc.opts, self.sc.n, self.off);
        let (at, bt, consulted) = (self.at, self.bt, self.consulted);
        let (ea, eb) = (sc.ea, sc.eb);
        let a22 = Mat::<f64>::from_fn(n - off, n - off, |i, j| at[(off + i, off + j)]);
        let mut unc = dense_eigenvalues(a22.as_ref())?;
        let mut verdict = if consulted {
            "staircase+pbh"
        } else {
            "staircase"
        };
        let mut min_cert = None;
        let mut dim = off;
        if opts.modal_check && off > 0 {
            let (missed, smallest) = modal_check(&at, &bt, off, sc.pbh_tol)?;
            min_cert = smallest;
            if !missed.is_empty() {
                verdict = if consulted {
                    "staircase+pbh+modal"
                } else {
                    "staircase+modal"
                };
                dim = off.saturating_sub(missed.len());
                unc.extend(missed);
            }
        }
        let uncontrollable_eigenvalues = unc
            .into_iter()
            .map(|z| c64::new(ldexp(z.re, -ea), ldexp(z.im, -ea)))
            .collect();
        let t = accumulate_t(n, &self.ops);
        // back to the units of the pair as given (exact: powers of two)
        let a_out = scaled_by_pow2(at.as_ref(), -ea);
        let b_out = scaled_by_pow2(bt.as_ref(), -eb);
        Ok(ControllabilityOutcome {
            n,
            controllable: dim == n,
            verdict_from: verdict,
            controllable_dim: dim,
            staircase_dim: off,
            min_modal_certificate: min_cert,
            stairs: self.stairs,
            uncontrollable_eigenvalues,
            decisions: self.decisions,
            pbh_tol: sc.pbh_tol,
            t,
            a: a_out,
            b: b_out,
        })
    }
}

/// The modal check ([`ControllabilityOptions::modal_check`]), on the staircase's controllable
/// part `(Ã₁₁, B̃₁)` (the first `k` states of the form): its left eigenvectors are the right
/// eigenvectors x of `Ã₁₁ᵀ` (`wᴴ = xᵀ`), and every mode gets the certificate
/// `cᵢ = ‖xᵢᵀ[Ã₁₁ − λᵢI, B̃₁]‖ / ‖xᵢ‖`. Why the part and not the whole pair: the controllable
/// subspace of the pair is that of `(Ã₁₁, B̃₁)` (`Ã₂₁ = 0`, `B̃₂ = 0`), so a perturbation of
/// norm `cᵢ` (in the orthogonal coordinates T, which preserve norms) that makes λᵢ
/// uncontrollable for the part lowers the pair's controllable dimension — no matching against
/// the uncontrollable part's eigenvalues is needed. Repeated and clustered eigenvalues (within
/// `1e-6 · max(1, ‖Ã₁₁‖_F)`, single linkage) are judged as a subspace, because their computed
/// eigenvectors are an arbitrary basis of the eigenspace (measured: a double semisimple zero
/// of which one direction is uncontrollable had no single certified eigenvector): with W an
/// orthonormal basis of the cluster's eigenvectors (rank-revealing at 1e-6), every singular
/// value of `Wᵀ[Ã₁₁ − λ_c I, B̃₁]` at most `tol` is one uncontrollable direction. The
/// computed eigenvectors of a defective eigenvalue are nearly parallel and span fewer
/// dimensions than its multiplicity, so a missed Jordan block counts as its number of
/// eigenvectors (the dimension is then overestimated; the verdict is right). Limit: the eigenvectors of a
/// defective eigenvalue are only accurate to about `√ε`, so their certificates are too, and a
/// missed uncontrollable Jordan block is not certified here (measured: 1.3e-8 for an exactly
/// uncontrollable double zero); the PBH arbiter, whose refinement does not depend on
/// eigenvector accuracy, is what settles those at close decisions. Returns the missed modes and
/// the smallest certificate above `tol`.
fn modal_check(
    at: &Mat<f64>,
    bt: &Mat<f64>,
    k: usize,
    tol: f64,
) -> Result<(Vec<c64>, Option<f64>), LinalgError> {
    let m = bt.ncols();
    let a11t = Mat::<f64>::from_fn(k, k, |i, j| at[(j, i)]);
    let eig = a11t.eigen().map_err(|_| LinalgError::NoConvergence {
        what: "eigenvectors for the modal controllability check",
        block: None,
    })?;
    let x = eig.U();
    let lam: Vec<c64> = (0..k).map(|i| eig.S()[i]).collect();
    let ac = Mat::<c64>::from_fn(k, k, |i, j| c64::new(at[(i, j)], 0.0));
    let bc = Mat::<c64>::from_fn(k, m, |i, j| c64::new(bt[(i, j)], 0.0));
    let xa = x.transpose() * &ac; // row i: x_iᵀ Ã₁₁
    let xb = x.transpose() * &bc;
    let cert: Vec<(f64, usize)> = (0..k)
        .map(|i| {
            let xn = (0..k).map(|p| x[(p, i)].norm_sqr()).sum::<f64>().sqrt();
            let mut s = 0.0;
            for p in 0..k {
                s += (xa[(i, p)] - lam[i] * x[(p, i)]).norm_sqr();
            }
            for p in 0..m {
                s += xb[(i, p)].norm_sqr();
            }
            let c = s.sqrt() / xn;
            (if c.is_finite() { c } else { f64::INFINITY }, i)
        })
        .collect();
    // clusters of (nearly) equal eigenvalues, single linkage: a repeated eigenvalue's computed
    // eigenvectors are an arbitrary basis of its eigenspace, so it is judged as a subspace
    let delta = 1e-6 * frobenius(a11t.as_ref()).max(1.0);
    let mut parent: Vec<usize> = (0..k).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for i in 0..k {
        for j in 0..i {
            if (lam[i] - lam[j]).norm() <= delta {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                parent[ri.max(rj)] = ri.min(rj);
            }
        }
    }
    let roots: Vec<usize> = (0..k).map(|i| root(&mut parent, i)).collect();
    let mut missed = Vec::new();
    let mut smallest: Option<f64> = None;
    let note = |c: f64, smallest: &mut Option<f64>| {
        if c > tol && c.is_finite() {
            *smallest = Some(smallest.map_or(c, |v: f64| v.min(c)));
        }
    };
    for r in (0..k).filter(|&r| roots[r] == r) {
        let members: Vec<usize> = (0..k).filter(|&i| roots[i] == r).collect();
        if members.len() == 1 {
            let (c, i) = cert[members[0]];
            note(c, &mut smallest);
            if c <= tol {
                missed.push(lam[i]);
            }
            continue;
        }
        // orthonormal basis W of the cluster's eigenvectors (rank-revealing, 1e-6), then the
        // singular values of Wᵀ[Ã₁₁ − λ_c I, B̃₁]: each one ≤ tol is an uncontrollable
        // direction y = W s of the cluster (‖yᵀ[Ã₁₁ − λ_c I, B̃₁]‖ = σ, ‖y‖ = 1)
        // eigenvectors faer could not compute (non-finite: a defective eigenvalue) certify
        // nothing, as a single one's infinite certificate above does
        let members: Vec<usize> = members
            .into_iter()
            .filter(|&i| (0..k).all(|p| x[(p, i)].re.is_finite() && x[(p, i)].im.is_finite()))
            .collect();
        if members.is_empty() {
            continue;
        }
        let xc = Mat::<c64>::from_fn(k, members.len(), |p, j| x[(p, members[j])]);
        let svd = crate::linalg::svd::thin_svd_checked(
            xc.as_ref(),
            "modal check: basis of a cluster's eigenvectors",
        )?;
        let s0 = svd.s[0];
        let rank = (0..members.len()).filter(|&j| svd.s[j] > 1e-6 * s0).count();
        let lc = members.iter().map(|&i| lam[i]).sum::<c64>() / members.len() as f64;
        let wm = Mat::<c64>::from_fn(rank, k + m, |i, j| {
            let mut z = c64::new(0.0, 0.0);
            for p in 0..k {
                let w = svd.u[(p, i)];
                let mpj = if j < k {
                    let d = if p == j { lc } else { c64::new(0.0, 0.0) };
                    c64::new(at[(p, j)], 0.0) - d
                } else {
                    c64::new(bt[(p, j - k)], 0.0)
                };
                z += w * mpj;
            }
            z
        });
        let sv =
            crate::linalg::svd::thin_svd_checked(wm.as_ref(), "modal check: cluster certificate")?
                .s;
        for &c in &sv {
            note(c, &mut smallest);
            if c <= tol {
                missed.push(lc);
            }
        }
    }
    Ok((missed, smallest))
}

/// One orthogonal factor of T, acting on a trailing range of coordinates.
enum TOp {
    /// `I − τ v vᵀ` on coordinates `r0..r0 + len(v)`; `step_start` is the first coordinate of
    /// its stair (the factors after it are the identity on coordinates before that).
    Reflector {
        step_start: usize,
        r0: usize,
        tau: f64,
        v: Vec<f64>,
    },
    /// The stair's SVD rotation U on coordinates `off..off + k`.
    Rotation { off: usize, u: Mat<f64> },
}

/// `T = O₁ O₂ ⋯ O_L` accumulated backwards, `X ← O_l X` for l = L … 1 from `X = I` (as LAPACK's
/// `dorgqr`): when `O_l` is applied, X is the identity outside the coordinates at or after
/// `O_l`'s stair, so only those columns are touched — 4(n − j)² flops for the reflector of
/// step j instead of 4n(n − j) for the forward product (counted: the single-input staircase
/// with T goes from 5.3n³ to 4.7n³ flops).
fn accumulate_t(n: usize, ops: &[TOp]) -> Mat<f64> {
    let mut x = Mat::<f64>::identity(n, n);
    for op in ops.iter().rev() {
        match op {
            TOp::Reflector {
                step_start,
                r0,
                tau,
                v,
            } => apply_left(&mut x, *r0, *step_start..n, v, *tau),
            TOp::Rotation { off, u } => {
                let ut = u.transpose().to_owned();
                rotate_rows(&mut x, *off, ut.as_ref(), *off);
            }
        }
    }
    x
}

/// `M[off..off+k, c0..] ← Uᵀ M[off..off+k, c0..]`.
fn rotate_rows(m: &mut Mat<f64>, off: usize, u: MatRef<'_, f64>, c0: usize) {
    let k = u.nrows();
    let mut tmp = vec![0.0; k];
    for j in c0..m.ncols() {
        let col = &mut m.col_as_slice_mut(j)[off..off + k];
        for (i, x) in tmp.iter_mut().enumerate() {
            *x = (0..k).map(|p| u[(p, i)] * col[p]).sum();
        }
        col.copy_from_slice(&tmp);
    }
}

/// `M[:, off..off+k] ← M[:, off..off+k] U`.
fn rotate_cols(m: &mut Mat<f64>, off: usize, u: MatRef<'_, f64>) {
    let k = u.nrows();
    let rows = m.nrows();
    let old = Mat::<f64>::from_fn(rows, k, |i, j| m[(i, off + j)]);
    for j in 0..k {
        let col = m.col_as_slice_mut(off + j);
        col.fill(0.0);
        for p in 0..k {
            let f = u[(p, j)];
            if f != 0.0 {
                for (x, y) in col.iter_mut().zip(old.col_as_slice(p)) {
                    *x += f * y;
                }
            }
        }
    }
}

/// The arbiter's hypothesis test: are the states `off..n` of the current form uncontrollable?
///
/// The eigenvalues μ of the remaining block are only as accurate as the staircase's split,
/// which is as sensitive as the invariant subspace it approximates (measured: coupling noise
/// 1.7e-9 at step 60 of a 60 + 20 hidden pair, where the uncontrollable modes' PBH margins are
/// 1e-15), so each μ is replaced by the nearest eigenvalue of A itself (accurate to
/// `ε ‖A‖ cond(λ)`), and that start is refined as a PBH point of the original (scaled) pair.
/// The answer is yes when every refined margin is at most `pbh_tol`. Returns (answer, the
/// largest refined margin examined).
fn remaining_uncontrollable(
    a0: &Mat<f64>,
    b0: &Mat<f64>,
    eig_a: &[c64],
    at: &Mat<f64>,
    off: usize,
    pbh_tol: f64,
) -> Result<(bool, f64), LinalgError> {
    let n = at.nrows();
    let rest = Mat::<f64>::from_fn(n - off, n - off, |i, j| at[(off + i, off + j)]);
    let ev = dense_eigenvalues(rest.as_ref())?;
    // greedy multiset matching of the μ to A's eigenvalues, each used once
    let mut used = vec![false; eig_a.len()];
    let mut starts: Vec<c64> = Vec::new();
    for mu in ev {
        let k = (0..eig_a.len())
            .filter(|&k| !used[k])
            .min_by(|&p, &q| (eig_a[p] - mu).norm().total_cmp(&(eig_a[q] - mu).norm()));
        let z = match k {
            Some(k) => {
                used[k] = true;
                eig_a[k]
            }
            None => mu,
        };
        let z = if z.im < 0.0 { z.conj() } else { z };
        if !starts.contains(&z) {
            starts.push(z);
        }
    }
    let mut worst = 0.0f64;
    for z in starts {
        let (_, s, _, _) = refine(a0.as_ref(), b0.as_ref(), z, pbh_tol)?;
        worst = worst.max(s);
        if s > pbh_tol {
            return Ok((false, worst));
        }
    }
    Ok((true, worst))
}
