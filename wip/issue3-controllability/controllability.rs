//! Controllability tests on a numerical pair (A, B).

use faer::{c64, Mat, MatRef};
use serde::Serialize;

use crate::linalg::{
    check_finite, dense_eigenvalues, ldexp, max_abs, numerical_rank, pow2_exponent,
};
use crate::linalg::{LinalgError, RankTolerance};

/// The constant c of the default staircase threshold `c · n · (j + 1) · ε · ‖[A B]‖_F`.
const NOISE_FACTOR: f64 = 10.0;

/// Options for [`controllability`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ControllabilityOptions {
    /// Absolute threshold on the singular values of the staircase's rank decisions, the same at
    /// every step; `None` for the default, which grows with the step j:
    /// `10 · n · (j + 1) · ε · max(‖A‖_F, ‖B‖_F)`. Why not LAPACK's fixed `n ε ‖·‖`: each stair
    /// applies one more rotation to the whole of A, and the rounding noise in a block that is
    /// exactly zero grows with the number of stairs. Measured on pairs with a hidden
    /// uncontrollable part (`proptests/control.rs`): n = 10, ten stairs of size 1: noise 1.1e-13
    /// ≈ 4.5 n ε ‖A‖_F at step 7; n = 12: 6.6e-13 ≈ 2.4 n (j + 1) ε ‖A‖_F at step 9 — above a
    /// fixed n ε or n² ε threshold (SLICOT's default is of that kind, and fails at order 40).
    pub tol: Option<f64>,
    /// A rank decision is reported as close when the kept or the dropped singular value lies
    /// within this factor of the threshold (default 100).
    pub close_factor: f64,
}

impl Default for ControllabilityOptions {
    fn default() -> Self {
        ControllabilityOptions {
            tol: None,
            close_factor: 100.0,
        }
    }
}

/// One rank decision of the staircase.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RankDecision {
    /// Step (0 = the rank of B).
    pub step: usize,
    /// The rank decided (the stair size).
    pub rank: usize,
    /// Smallest singular value kept (`None` when the rank is 0).
    pub smallest_kept: Option<f64>,
    /// Largest singular value dropped (`None` when none was dropped).
    pub largest_dropped: Option<f64>,
    /// Whether either lies within `close_factor` of the threshold.
    pub close: bool,
}

/// The outcome of [`controllability`].
#[derive(Clone, Debug, Serialize)]
pub struct Controllability {
    /// Order of A.
    pub n: usize,
    /// The verdict of the staircase: all n states reached.
    pub controllable: bool,
    /// Which test gave the verdict (`"staircase"`; see the doc comment on close decisions).
    pub verdict_from: &'static str,
    /// Dimension of the controllable subspace (staircase).
    pub controllable_dim: usize,
    /// Stair sizes `r₀ ≥ r₁ ≥ …` (sum = `controllable_dim`).
    pub stairs: Vec<usize>,
    /// Eigenvalues of the uncontrollable part `Ã₂₂`, as `[re, im]`.
    #[serde(serialize_with = "ser_c64")]
    pub uncontrollable_eigenvalues: Vec<c64>,
    /// The threshold of the last rank decision (the default grows with the step).
    pub tol: f64,
    /// Every rank decision, with its margins.
    pub decisions: Vec<RankDecision>,
    /// The orthogonal `T` with `Tᵀ A T`, `Tᵀ B` in staircase form.
    #[serde(skip)]
    pub t: Mat<f64>,
    /// `Tᵀ A T` (entries decided zero are set to zero).
    #[serde(skip)]
    pub a: Mat<f64>,
    /// `Tᵀ B`.
    #[serde(skip)]
    pub b: Mat<f64>,
}

fn ser_c64<S: serde::Serializer>(v: &[c64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for z in v {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

fn check_pair(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<(), LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::NotSquare {
            what: "state matrix A",
            nrows: a.nrows(),
            ncols: a.ncols(),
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

fn frobenius(a: MatRef<'_, f64>) -> f64 {
    // scaled to avoid overflow/underflow of the squares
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

/// Rank of the Kalman matrix `[B, AB, …, Aⁿ⁻¹B]` (eq 2) by the SVD with the default
/// tolerance.
///
/// # Numerical behaviour
/// Implemented because users expect it; it is the ill-conditioned test: the columns `AᵏB` line
/// up with the dominant eigenvectors, and the condition number of the Kalman matrix grows
/// exponentially with n, so controllable pairs are reported rank-deficient from modest n on
/// (a test in `proptests/control.rs` shows it). Use [`controllability`] for a verdict.
///
/// # Errors
/// Shape errors, NaN/Inf.
pub fn kalman_rank(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<usize, LinalgError> {
    check_pair(a, b)?;
    let (n, m) = (a.nrows(), b.ncols());
    let e = pow2_exponent(max_abs(a));
    let sa = Mat::<f64>::from_fn(n, n, |i, j| ldexp(a[(i, j)], e));
    let mut k = Mat::<f64>::zeros(n, n * m);
    let mut blk = b.to_owned();
    for step in 0..n {
        for i in 0..n {
            for j in 0..m {
                k[(i, step * m + j)] = blk[(i, j)];
            }
        }
        blk = &sa * &blk;
    }
    Ok(numerical_rank(k.as_ref(), RankTolerance::Default)?.rank)
}

/// The PBH test (eq 3): `σ_min[A − λI, B]` at every eigenvalue λ of A.
#[derive(Clone, Debug, Serialize)]
pub struct Pbh {
    /// `(λ, σ_min[A − λI, B])` for every eigenvalue (repeated ones included).
    #[serde(skip)]
    pub margins: Vec<(c64, f64)>,
    /// The smallest of them (∞ for n = 0): an upper bound on the distance to uncontrollability
    /// (the exact distance minimises over all complex λ, not only the eigenvalues).
    pub min_sv: f64,
    /// The threshold `10 · n · ε · max(‖A‖_F, ‖B‖_F)`.
    pub tol: f64,
    /// Whether every margin exceeds the threshold.
    pub controllable: bool,
}

/// The PBH test (eq 3) in complex arithmetic: `rank [A − λI, B] = n` at every eigenvalue, judged
/// by `σ_min` against `10 · n · ε · max(‖A‖_F, ‖B‖_F)`.
///
/// # Numerical behaviour
/// The eigenvalues themselves carry errors: a defective eigenvalue of a Jordan block of size k
/// is perturbed by about `ε^{1/k}`, which can lift `σ_min` of an uncontrollable mode far above
/// the threshold. The staircase does not depend on eigenvalues; PBH is the second opinion for
/// close staircase decisions.
///
/// # Complexity
/// O(n³) for the eigenvalues plus O(n³) per eigenvalue: O(n⁴).
///
/// # Errors
/// Shape errors, NaN/Inf, no convergence.
pub fn pbh(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Pbh, LinalgError> {
    check_pair(a, b)?;
    let n = a.nrows();
    let m = b.ncols();
    let norm = frobenius(a).max(frobenius(b)).max(f64::MIN_POSITIVE);
    let tol = NOISE_FACTOR * (n.max(1) as f64) * f64::EPSILON * norm;
    let ev = dense_eigenvalues(a)?;
    let mut margins = Vec::with_capacity(n);
    for z in ev {
        let mat = Mat::<c64>::from_fn(n, n + m, |i, j| {
            if j < n {
                c64::new(a[(i, j)], 0.0) - if i == j { z } else { c64::new(0.0, 0.0) }
            } else {
                c64::new(b[(i, j - n)], 0.0)
            }
        });
        // scale to O(1) (exactly, by a power of two) before the SVD
        let e = pow2_exponent(norm);
        let scaled = Mat::<c64>::from_fn(n, n + m, |i, j| {
            let w = mat[(i, j)];
            c64::new(ldexp(w.re, e), ldexp(w.im, e))
        });
        let sv = scaled
            .singular_values()
            .map_err(|_| LinalgError::NoConvergence {
                what: "PBH singular value decomposition",
                block: None,
            })?;
        let smin = sv.get(n - 1).copied().unwrap_or(0.0);
        margins.push((z, ldexp(smin, -e)));
    }
    let min_sv = margins.iter().map(|m| m.1).fold(f64::INFINITY, f64::min);
    Ok(Pbh {
        controllable: margins.iter().all(|m| m.1 > tol),
        margins,
        min_sv,
        tol,
    })
}

/// Controllability of `(A, B)` by the orthogonal controllability staircase (as SLICOT AB01OD /
/// MATLAB `ctrbf`), with every rank decision audited.
///
/// # Algorithm
/// `Z₀ = B`. At step j, an SVD of the current block `Zⱼ` (rows: the states not yet reached)
/// gives its numerical rank `rⱼ` against the threshold; the left singular vectors rotate those
/// states so that `Zⱼ` becomes `[Σ Vᵀ; 0]`, the rotation is applied to A from both sides and
/// accumulated in T, and the next block is the part of A coupling the `rⱼ` new states into the
/// rest. The staircase stops when a rank is 0 (the remaining `Ã₂₂` is uncontrollable: its
/// eigenvalues are returned) or all n states are reached. Entries decided zero are set to zero,
/// so `Tᵀ A T` and `Tᵀ B` are exactly in staircase form.
///
/// Every decision is returned with its margins, and flagged `close` when a kept or dropped
/// singular value lies within `close_factor` of the threshold; for such pairs compare with the
/// PBH margins ([`pbh`]). (Overriding the verdict by PBH automatically is not done yet: PBH's
/// margins at defective eigenvalues are themselves unreliable, see [`pbh`].)
///
/// # Complexity
/// O(n³) per step in this implementation (full SVDs and full-width rotations), O(n⁴) in the
/// worst case of n stairs of size 1; single-input pairs are that case.
///
/// # Numerical behaviour
/// Orthogonal transformations only: the computed staircase is exact for a pair within
/// `O(n ε ‖[A B]‖)` of the given one, and the verdict survives an orthogonal change of basis
/// (property-tested). The threshold is the only judgement; the decisions are returned.
///
/// # Errors
/// Shape errors, NaN/Inf, a negative or non-finite `tol`, SVD/eigenvalue non-convergence.
///
/// # References
/// P. Van Dooren, "The generalized eigenstructure problem in linear system theory", IEEE TAC 26
/// (1981); SLICOT AB01OD; NASA CR-169360 Chapter III eqs 1–5.
pub fn controllability(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    opts: &ControllabilityOptions,
) -> Result<Controllability, LinalgError> {
    check_pair(a, b)?;
    let n = a.nrows();
    let m = b.ncols();
    let norm = frobenius(a).max(frobenius(b));
    // Default threshold at step j: c · n · (j + 1) · ε · max(‖A‖_F, ‖B‖_F), the accumulated
    // backward error of j + 1 rotations of the whole matrix (see `ControllabilityOptions::tol`).
    let base = match opts.tol {
        Some(t) if !(t.is_finite() && t >= 0.0) => {
            return Err(LinalgError::BadTolerance {
                what: "controllability tolerance",
                value: t,
            })
        }
        Some(t) => t,
        None => NOISE_FACTOR * n.max(1) as f64 * f64::EPSILON * norm,
    };
    let tol_at = |step: usize| {
        if opts.tol.is_some() {
            base
        } else {
            base * (step + 1) as f64
        }
    };
    let mut tol = base;
    let mut at = a.to_owned();
    let mut bt = b.to_owned();
    let mut t = Mat::<f64>::identity(n, n);
    let mut off = 0usize; // states reached so far
    let mut prev = 0usize; // start of the previous stair
    let mut stairs = Vec::new();
    let mut decisions = Vec::new();
    let mut step = 0usize;
    while off < n {
        // Z: rows off..n, columns = B (step 0) or the previous stair's columns of A
        let (zc0, zc1) = if step == 0 { (0, m) } else { (prev, off) };
        let rows = n - off;
        let z = Mat::<f64>::from_fn(rows, zc1 - zc0, |i, j| {
            if step == 0 {
                bt[(off + i, zc0 + j)]
            } else {
                at[(off + i, zc0 + j)]
            }
        });
        if z.ncols() == 0 {
            break;
        }
        let svd = z.svd().map_err(|_| LinalgError::NoConvergence {
            what: "staircase singular value decomposition",
            block: Some(step),
        })?;
        let s: Vec<f64> = (0..rows.min(z.ncols())).map(|k| svd.S()[k]).collect();
        tol = tol_at(step);
        let r = s.iter().filter(|&&x| x > tol).count();
        let smallest_kept = r.checked_sub(1).map(|k| s[k]);
        let largest_dropped = s.get(r).copied();
        let close = smallest_kept.is_some_and(|x| x <= tol * opts.close_factor)
            || largest_dropped.is_some_and(|x| x * opts.close_factor >= tol);
        decisions.push(RankDecision {
            step,
            rank: r,
            smallest_kept,
            largest_dropped,
            close,
        });
        if r == 0 {
            break;
        }
        // rotate the unreached states by U: A ← diag(I, Uᵀ) A diag(I, U), B likewise, T ← T diag(I, U)
        let u = svd.U().to_owned();
        rotate(&mut at, &mut bt, &mut t, off, u.as_ref());
        // set the entries decided zero to zero: rows off+r.. of the block
        for i in off + r..n {
            for j in zc0..zc1 {
                if step == 0 {
                    bt[(i, j)] = 0.0;
                } else {
                    at[(i, j)] = 0.0;
                }
            }
        }
        stairs.push(r);
        prev = off;
        off += r;
        step += 1;
    }
    let a22 = Mat::<f64>::from_fn(n - off, n - off, |i, j| at[(off + i, off + j)]);
    let uncontrollable_eigenvalues = dense_eigenvalues(a22.as_ref())?;
    let controllable = off == n;
    let verdict_from = "staircase";
    Ok(Controllability {
        n,
        controllable,
        verdict_from,
        controllable_dim: off,
        stairs,
        uncontrollable_eigenvalues,
        tol,
        decisions,
        t,
        a: at,
        b: bt,
    })
}

/// Applies the rotation `U` to the trailing states `off..n`.
fn rotate(a: &mut Mat<f64>, b: &mut Mat<f64>, t: &mut Mat<f64>, off: usize, u: MatRef<'_, f64>) {
    let n = a.nrows();
    let k = n - off;
    // rows: A[off.., :] ← Uᵀ A[off.., :], B likewise
    let ar = Mat::<f64>::from_fn(k, n, |i, j| a[(off + i, j)]);
    let new_ar = u.transpose() * &ar;
    for i in 0..k {
        for j in 0..n {
            a[(off + i, j)] = new_ar[(i, j)];
        }
    }
    let br = Mat::<f64>::from_fn(k, b.ncols(), |i, j| b[(off + i, j)]);
    let new_br = u.transpose() * &br;
    for i in 0..k {
        for j in 0..b.ncols() {
            b[(off + i, j)] = new_br[(i, j)];
        }
    }
    // columns: A[:, off..] ← A[:, off..] U, T likewise
    let ac = Mat::<f64>::from_fn(n, k, |i, j| a[(i, off + j)]);
    let new_ac = &ac * u;
    for i in 0..n {
        for j in 0..k {
            a[(i, off + j)] = new_ac[(i, j)];
        }
    }
    let tc = Mat::<f64>::from_fn(n, k, |i, j| t[(i, off + j)]);
    let new_tc = &tc * u;
    for i in 0..n {
        for j in 0..k {
            t[(i, off + j)] = new_tc[(i, j)];
        }
    }
}
