//! The Kalman rank test (eq 2), the PBH test (eq 3) and a distance-to-uncontrollability
//! estimate.

use super::ControlError;
use faer::{c64, Mat, MatRef};
use serde::Serialize;

use super::{check_pair, frobenius};
use crate::linalg::{
    dense_eigenvalues, ldexp, max_abs, numerical_rank, pow2_exponent, scaled_by_pow2, LinalgError,
    RankTolerance,
};

/// Constant `c` of the PBH threshold `c · n · ε · max(‖A‖_F, ‖B‖_F)`, for "uncontrollable to
/// working precision". Why 100 and not LAPACK's 1: data are themselves computed. Measured: an
/// actuator placed at a node of a mode, `b = g − (vᵀg) v` with `‖b‖ = 0.018 ‖g‖`, is orthogonal
/// to v only to `ε ‖g‖ = 55 ε ‖b‖`, and the damped 4-state pair built from it had PBH margin
/// 3.1e-15 and modal certificate 7.5e-15 against a threshold of 6.8e-15 at c = 10.
pub(crate) const PBH_FACTOR: f64 = 100.0;

/// Rank of the Kalman matrix `[B, AB, …, Aⁿ⁻¹B]` (eq 2) by the SVD at the default tolerance
/// (`max(n, nm) · ε · σ₁`, as NumPy's `matrix_rank`).
///
/// # Numerical behaviour
/// Implemented because users expect it; it is the ill-conditioned test: the columns `AᵏB` line
/// up with the dominant eigenvectors and the condition number of the Kalman matrix grows
/// exponentially with n, so controllable pairs are reported rank-deficient from modest n on.
/// Measured: `A = Q diag(1, …, 30) Qᵀ`, `b = Q·1` (controllable: distinct eigenvalues, every
/// mode excited) gives Kalman rank < 30 while the staircase says 30 (`proptests/control.rs`);
/// random standard-normal single-input pairs give rank < n from n = 20 on (`benches/peers`).
/// Use [`controllability`](super::controllability) for a verdict.
///
/// Each block `AᵏB` is rescaled by an exact power of two (max entry in [0.5, 1)) before the next
/// product: a column scaling, which leaves the rank unchanged and keeps the powers from
/// overflowing (NumPy's unscaled `ctrb` overflows at n = 400 for standard-normal A), but cannot
/// cure the ill-conditioning.
///
/// # Complexity
/// O(n³ m) to form, O(n³ m²) for the SVD of the n × nm matrix.
///
/// # Errors
/// Shape errors, empty A, NaN/Inf, SVD non-convergence.
pub fn kalman_rank(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<usize, ControlError> {
    check_pair(a, b)?;
    let (n, m) = (a.nrows(), b.ncols());
    if m == 0 {
        return Ok(0);
    }
    let e = pow2_exponent(max_abs(a));
    let sa = scaled_by_pow2(a, e);
    let mut blk = b.to_owned();
    let mut k = Mat::<f64>::zeros(n, n * m);
    for step in 0..n {
        let scaled = scaled_by_pow2(blk.as_ref(), pow2_exponent(max_abs(blk.as_ref())));
        k.as_mut()
            .submatrix_mut(0, step * m, n, m)
            .copy_from(scaled.as_ref());
        if step + 1 < n {
            blk = &sa * &scaled;
        }
    }
    Ok(numerical_rank(k.as_ref(), RankTolerance::Default)?.rank)
}

/// `σ_min[A − λI, B]` and its left singular vector `u` (so that `uᴴ[A − λI, B]` is the
/// smallest-norm combination of rows), for one complex `λ`.
///
/// The matrix is scaled by the exact power of two that brings `max(‖A‖_max, |λ|, ‖B‖_max)`
/// into `[0.5, 1)` before faer's SVD, and the result scaled back.
///
/// # Errors
/// Shape errors, empty A, NaN/Inf (in A, B or λ), SVD non-convergence.
pub fn pbh_margin_at(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    lambda: c64,
) -> Result<(f64, Vec<c64>), ControlError> {
    check_pair(a, b)?;
    if !(lambda.re.is_finite() && lambda.im.is_finite()) {
        return Err(LinalgError::NonFinite {
            what: "PBH point lambda",
            row: 0,
            col: 0,
            value: if lambda.re.is_finite() {
                lambda.im
            } else {
                lambda.re
            },
        }
        .into());
    }
    Ok(margin_unchecked(a, b, lambda)?)
}

pub(crate) fn margin_unchecked(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    lambda: c64,
) -> Result<(f64, Vec<c64>), LinalgError> {
    let (s, u, _) = margin_and_slope(a, b, lambda)?;
    Ok((s, u))
}

/// `σ_min[A − λI, B]`, its left singular vector u and `g = uᴴv₁` (v₁: the first n entries of
/// the right singular vector), so that `dσ = −Re(g · dλ)`.
pub(crate) fn margin_and_slope(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    lambda: c64,
) -> Result<(f64, Vec<c64>, c64), LinalgError> {
    let n = a.nrows();
    let m = b.ncols();
    let scale = max_abs(a)
        .max(max_abs(b))
        .max(lambda.re.abs().max(lambda.im.abs()));
    let e = pow2_exponent(scale);
    let mat = Mat::<c64>::from_fn(n, n + m, |i, j| {
        if j < n {
            let mut z = c64::new(ldexp(a[(i, j)], e), 0.0);
            if i == j {
                z -= c64::new(ldexp(lambda.re, e), ldexp(lambda.im, e));
            }
            z
        } else {
            c64::new(ldexp(b[(i, j - n)], e), 0.0)
        }
    });
    let svd =
        crate::linalg::svd::thin_svd_checked(mat.as_ref(), "PBH singular value decomposition")?;
    // thin SVD of an n × (n + m) matrix: n singular values, non-increasing
    let smin = svd.s[n - 1];
    let u: Vec<c64> = (0..n).map(|i| svd.u[(i, n - 1)]).collect();
    let mut g = c64::new(0.0, 0.0);
    for (i, ui) in u.iter().enumerate() {
        g += ui.conj() * svd.v[(i, n - 1)];
    }
    Ok((ldexp(smin, -e), u, g))
}

/// The PBH test (eq 3): `σ_min[A − λI, B]` at every eigenvalue λ of A.
#[derive(Clone, Debug, Serialize)]
pub struct PbhOutcome {
    /// `(λ, σ_min[A − λI, B])` for every eigenvalue, repeated ones included, as faer orders them.
    #[serde(serialize_with = "ser_margins")]
    pub margins: Vec<(c64, f64)>,
    /// The smallest margin: an upper bound on the distance to uncontrollability.
    pub min_sv: f64,
    /// The threshold `100 · n · ε · max(‖A‖_F, ‖B‖_F)` of the verdict.
    pub tol: f64,
    /// Whether every margin exceeds the threshold.
    pub controllable: bool,
}

fn ser_margins<S: serde::Serializer>(v: &[(c64, f64)], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for (z, m) in v {
        seq.serialize_element(&[z.re, z.im, *m])?;
    }
    seq.end()
}

/// The PBH test (eq 3) in complex arithmetic: `σ_min[A − λI, B]` at every eigenvalue of A,
/// judged against `100 · n · ε · max(‖A‖_F, ‖B‖_F)`.
///
/// # Numerical behaviour
/// The eigenvalues carry errors of about `ε · ‖A‖ · cond(λ)` (and `ε^{1/k}` for a defective
/// eigenvalue of a Jordan block of size k), and `σ_min[A − λI, B]` is 1-Lipschitz in λ, so an
/// uncontrollable mode's margin is lifted by that error: measured, an uncontrollable eigenvalue
/// 0.0095 away from another one had margin 3.0e-14 against a threshold of 5.5e-15. The verdict of
/// this function is therefore one-sided: a margin above the threshold plus the eigenvalue error
/// proves nothing wrong, a margin at the threshold is a near-uncontrollable mode. For a robust
/// number use [`distance_estimate`], which minimises over λ near each eigenvalue.
/// Exactly repeated eigenvalues (a free structure's rigid-body zeros) and conjugate pairs are
/// tested once (the margins of λ and λ̄ agree for real A, B) and listed once per copy.
///
/// # Complexity
/// O(n³) for the eigenvalues plus one complex SVD of n × (n + m), O(n³), per eigenvalue with
/// `Im λ ≥ 0`: O(n⁴) in all.
///
/// # Errors
/// Shape errors, empty A, NaN/Inf, eigenvalue or SVD non-convergence.
pub fn pbh(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<PbhOutcome, ControlError> {
    check_pair(a, b)?;
    let n = a.nrows();
    let norm = frobenius(a).max(frobenius(b));
    let tol = PBH_FACTOR * n as f64 * f64::EPSILON * norm;
    let ev = dense_eigenvalues(a)?;
    let mut margins: Vec<(c64, f64)> = Vec::with_capacity(n);
    for &z in &ev {
        // a repeated eigenvalue, or λ̄ of a real pair: reuse the margin already computed
        if let Some(&(_, s)) = margins.iter().find(|(w, _)| *w == z || *w == z.conj()) {
            margins.push((z, s));
            continue;
        }
        let (s, _) = margin_unchecked(a, b, z)?;
        margins.push((z, s));
    }
    let min_sv = margins.iter().map(|m| m.1).fold(f64::INFINITY, f64::min);
    Ok(PbhOutcome {
        controllable: margins.iter().all(|m| m.1 > tol),
        margins,
        min_sv,
        tol,
    })
}

/// A local minimum of `σ_min[A − λI, B]` over complex λ, started from each eigenvalue.
#[derive(Clone, Debug, Serialize)]
pub struct DistanceOutcome {
    /// The smallest local minimum found: an upper bound on the distance to uncontrollability
    /// `min_λ σ_min[A − λI, B]` (Eising), attained at `lambda`.
    pub distance: f64,
    /// The minimising point, `[re, im]`.
    #[serde(serialize_with = "ser_one")]
    pub lambda: c64,
    /// The PBH margin at the eigenvalue the best minimisation started from (≥ `distance`).
    pub start_margin: f64,
    /// SVDs spent by the refinement over all starts.
    pub iterations: usize,
}

fn ser_one<S: serde::Serializer>(z: &c64, s: S) -> Result<S::Ok, S::Error> {
    [z.re, z.im].serialize(s)
}

/// Steps per start of the local minimisation in [`refine`].
pub(crate) const REFINE_ITERATIONS: usize = 60;

/// The inverse Hessian `σ I` BFGS starts (and restarts after a jump) from: its first step is
/// then the fixed-point step.
fn initial_inverse_hessian(f: f64) -> [[f64; 2]; 2] {
    let d = f.max(f64::MIN_POSITIVE);
    [[d, 0.0], [0.0, d]]
}

/// `uᴴ A u` for a unit vector u.
fn rayleigh(a: MatRef<'_, f64>, u: &[c64]) -> c64 {
    let n = a.nrows();
    let mut q = c64::new(0.0, 0.0);
    for i in 0..n {
        let mut s = c64::new(0.0, 0.0);
        for j in 0..n {
            s += u[j] * a[(i, j)];
        }
        q += u[i].conj() * s;
    }
    q
}

/// Refines one start λ₀ towards a local minimum of `f(λ) = σ_min[A − λI, B]`, stopping once
/// below `stop_below`. Returns (σ at the start, best σ, its λ, SVDs spent).
///
/// Each step first tries the fixed point `λ ← uᴴAu` (u: the left singular vector of σ_min;
/// `uᴴAu − λ = uᴴ(A − λI)u = σ v₁ᴴu`, a descent direction): it is exact at an uncontrollable
/// mode and converges fast near one, where σ_min is a cone `≈ |λ − λ*|` on which curvature
/// models fail (measured: BFGS alone stalled at 2.9e-9 from the defective eigenvalue 1.7e-8·i
/// of a pair with an exactly uncontrollable mode at 0). When that step does not halve σ, the
/// Polyak step `λ − σ ∇σ/|∇σ|²` (exact on a cone with minimum 0, the hypothesis the arbiter
/// tests; measured: it reaches 3.3e-16 where the fixed point stalled at 2.8e-10 next to a
/// defective quadruple zero) is tried; when neither halves σ, a BFGS step on the exact gradient (`dσ = −Re(g dλ)`, `g = uᴴv₁`, so
/// `∇f = (−Re g, Im g)` in (Re λ, Im λ)) with Armijo backtracking is taken instead: far from
/// an uncontrollable mode the fixed point converges only linearly (measured: it left σ 4e-6
/// above a neighbour 1e-3 away after 60 steps). Stops after 60 steps, when the step falls below
/// `1e-15 (1 + |λ|)`, or when the line search fails (a kink of σ_min where two singular values
/// cross).
pub(crate) fn refine(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    start: c64,
    stop_below: f64,
) -> Result<(f64, f64, c64, usize), LinalgError> {
    let (mut f, mut u, g) = margin_and_slope(a, b, start)?;
    let first = f;
    let mut x = start;
    let mut grad = [-g.re, g.im];
    let mut h = initial_inverse_hessian(f);
    let mut svds = 1;
    for _ in 0..REFINE_ITERATIONS {
        if f <= stop_below {
            break;
        }
        // Two jumps, the first that halves σ is taken:
        // 1. the fixed point λ' = uᴴAu: exact at an uncontrollable mode (λ = uᴴAu there), and
        //    σ_min is a cone |λ − λ*| near it, where BFGS's curvature model fails;
        // 2. the Polyak step for a cone with minimum 0, λ − f ∇f/|∇f|² (complex form
        //    λ + f·conj(g)/|g|²): the hypothesis an arbiter tests is that σ_min reaches ~0, and
        //    near a defective uncontrollable eigenvalue u mixes two small singular directions,
        //    so uᴴAu misses λ* while the gradient still points at it.
        let g = c64::new(-grad[0], grad[1]);
        let g2 = g.norm_sqr();
        let polyak = (g2 > 0.0 && g2.is_finite()).then(|| x + g.conj() * (f / g2));
        let mut jumped = false;
        for z in [Some(rayleigh(a, &u)), polyak].into_iter().flatten() {
            if !(z.re.is_finite() && z.im.is_finite()) || z == x {
                continue;
            }
            let (fz, uz, gz) = margin_and_slope(a, b, z)?;
            svds += 1;
            if fz < 0.5 * f {
                x = z;
                f = fz;
                u = uz;
                grad = [-gz.re, gz.im];
                h = initial_inverse_hessian(f);
                jumped = true;
                break;
            }
        }
        if jumped {
            continue;
        }
        // 3. otherwise a BFGS step with Armijo backtracking
        let p = [
            -(h[0][0] * grad[0] + h[0][1] * grad[1]),
            -(h[1][0] * grad[0] + h[1][1] * grad[1]),
        ];
        let slope = grad[0] * p[0] + grad[1] * p[1];
        let plen = p[0].hypot(p[1]);
        if slope.partial_cmp(&0.0) != Some(std::cmp::Ordering::Less)
            || !plen.is_finite()
            || plen <= 1e-15 * (1.0 + x.norm())
        {
            break;
        }
        let mut t = 1.0;
        let mut accepted = None;
        for _ in 0..40 {
            let z = x + c64::new(t * p[0], t * p[1]);
            if z == x {
                break;
            }
            let (fz, uz, gz) = margin_and_slope(a, b, z)?;
            svds += 1;
            if fz <= f + 1e-4 * t * slope {
                accepted = Some((z, fz, uz, gz, t));
                break;
            }
            t *= 0.5;
        }
        let Some((z, fz, uz, gz, t)) = accepted else {
            break;
        };
        let gnew = [-gz.re, gz.im];
        let sv = [t * p[0], t * p[1]];
        let yv = [gnew[0] - grad[0], gnew[1] - grad[1]];
        let sy = sv[0] * yv[0] + sv[1] * yv[1];
        if sy > 1e-300 {
            // BFGS update of the inverse Hessian: H ← (I − ρ s yᵀ) H (I − ρ y sᵀ) + ρ s sᵀ
            let rho = 1.0 / sy;
            let hy = [
                h[0][0] * yv[0] + h[0][1] * yv[1],
                h[1][0] * yv[0] + h[1][1] * yv[1],
            ];
            let yhy = yv[0] * hy[0] + yv[1] * hy[1];
            for i in 0..2 {
                for j in 0..2 {
                    h[i][j] += (1.0 + rho * yhy) * rho * sv[i] * sv[j]
                        - rho * (hy[i] * sv[j] + sv[i] * hy[j]);
                }
            }
        }
        x = z;
        f = fz;
        u = uz;
        grad = gnew;
    }
    Ok((first, f, x, svds))
}

/// Starts refined by [`distance_estimate`]: the eigenvalues with the smallest PBH margins.
pub(crate) const DISTANCE_STARTS: usize = 8;

/// An estimate of the distance to uncontrollability `d(A, B) = min_{λ ∈ ℂ} σ_min[A − λI, B]`
/// (Eising 1984): the smallest norm of a perturbation `[ΔA, ΔB]` that makes the pair
/// uncontrollable.
///
/// # Method
/// The PBH margins at all eigenvalues (one of each conjugate pair) are computed, and from the
/// 8 eigenvalues with the smallest margins `σ_min[A − λI, B]` is minimised locally over
/// complex λ: BFGS on the exact gradient (`dσ = −Re(uᴴv₁ dλ)`, u, v the singular vectors),
/// whose first step is the fixed point `λ ← uᴴ A u` (at a stationary point `uᴴv₁ = 0`, and
/// `σ v₁ = (A − λI)ᴴu` then gives `λ = uᴴAu`). Only decreasing steps are taken, so the result
/// is never above the PBH margin it starts from (at most 60 steps per start). A kink of σ_min
/// (two singular values crossing) can stop the line search early: the best point is then
/// checked against its 8 compass neighbours at σ/8 and σ/64 and, when one is lower, polished
/// by a compass search and one more refinement (16 SVDs when nothing is found).
///
/// # Limits
/// An upper bound: a local minimum near an eigenvalue, not a certified global minimum (Gu's
/// method, O(n⁶) or O(n⁴) per bisection step, would bracket it; not implemented). For
/// uncontrollable modes and well-separated eigenvalues the minimum near the eigenvalue is the
/// one that matters; for a pair whose distance is attained far from every eigenvalue (a
/// strongly non-normal A) it can be an overestimate.
///
/// # Complexity
/// O(n³) per SVD: n/2 … n SVDs for the margins (O(n⁴), like [`pbh`]) plus the refinement's,
/// typically 5–30 per start (the `iterations` field counts them).
///
/// # Errors
/// Shape errors, empty A, NaN/Inf, eigenvalue or SVD non-convergence.
pub fn distance_estimate(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<DistanceOutcome, ControlError> {
    let p = pbh(a, b)?;
    distance_estimate_from_pbh(a, b, &p)
}

/// [`distance_estimate`] started from margins already computed by [`pbh`] for the same pair
/// (the command line needs both; this saves the eigenvalues and one SVD per eigenvalue).
///
/// # Errors
/// As [`distance_estimate`]; a `PbhOutcome` with one margin per eigenvalue is expected (one from a
/// pair of another order is a shape error).
pub fn distance_estimate_from_pbh(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    p: &PbhOutcome,
) -> Result<DistanceOutcome, ControlError> {
    check_pair(a, b)?;
    if p.margins.len() != a.nrows() {
        return Err(LinalgError::ShapeMismatch {
            what: "PBH margins for the distance estimate",
            expected: format!("{} margins (the order of A)", a.nrows()),
            found: format!("{}", p.margins.len()),
        }
        .into());
    }
    let mut out = DistanceOutcome {
        distance: f64::INFINITY,
        lambda: c64::new(0.0, 0.0),
        start_margin: f64::INFINITY,
        iterations: 0,
    };
    let mut starts: Vec<(f64, c64)> = Vec::new();
    for &(z, s) in &p.margins {
        if z.im < 0.0 || starts.iter().any(|t| t.1 == z) {
            continue;
        }
        starts.push((s, z));
    }
    starts.sort_by(|p, q| p.0.total_cmp(&q.0));
    for &(_, z) in starts.iter().take(DISTANCE_STARTS) {
        let (s0, mut s, mut lam, it) = refine(a, b, z, 0.0)?;
        out.iterations += it;
        // a real start stays real (for real A, B the gradient's imaginary part vanishes on the
        // real axis), and a real stationary point can be a saddle: probe off the axis at the
        // scales σ_min's Lipschitz constant 1 allows, and refine again from a lower point
        // (found by the stationarity property test: a 4-state pair whose estimate sat at a
        // real saddle 5e-5 above a neighbour 0.01 away)
        if lam.im == 0.0 && s > 0.0 {
            let mut probe = (s, lam);
            for h in [s, s / 4.0, s / 16.0, s / 256.0] {
                let z2 = c64::new(lam.re, h);
                let (m2, _) = pbh_margin_at(a, b, z2)?;
                if m2 < probe.0 {
                    probe = (m2, z2);
                }
            }
            if probe.0 < s {
                let (_, s2, lam2, it2) = refine(a, b, probe.1, 0.0)?;
                out.iterations += it2;
                if s2 < s {
                    s = s2;
                    lam = lam2;
                }
            }
        }
        if s < out.distance {
            out.distance = s;
            out.lambda = lam;
            out.start_margin = s0;
        }
    }
    polish_at_kink(a, b, &mut out)?;
    Ok(out)
}

/// A kink of σ_min (two singular values crossing) stops [`refine`]'s line search short of the
/// minimum that lies along the kink's valley (found by the `PROPTEST_CASES=10000` campaign: a
/// 4-state pair left 4.2 · 10⁻⁶ above a neighbour 10⁻³ away). Probes the 8 compass directions at
/// σ/8 and σ/64 (σ_min is 1-Lipschitz in λ, so larger steps cannot help); only if one is lower,
/// a compass search (accept any lower neighbour, else halve the step, down to 10⁻⁶ σ, at most 160
/// SVDs) and one more [`refine`] polish the point. The common case costs 16 SVDs.
fn polish_at_kink(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    out: &mut DistanceOutcome,
) -> Result<(), ControlError> {
    let s0 = out.distance;
    if !(s0 > 0.0 && s0.is_finite()) {
        return Ok(());
    }
    let dirs: Vec<c64> = (0..8)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 8.0;
            c64::new(t.cos(), t.sin())
        })
        .collect();
    let mut lower = false;
    'probe: for h in [s0 / 8.0, s0 / 64.0] {
        for d in &dirs {
            let (m, _) = pbh_margin_at(a, b, out.lambda + *d * h)?;
            out.iterations += 1;
            if m < out.distance {
                lower = true;
                break 'probe;
            }
        }
    }
    if !lower {
        return Ok(());
    }
    let mut h = s0 / 8.0;
    let mut budget = 160usize;
    while h > 1e-6 * s0 && budget > 0 {
        let mut moved = false;
        for d in &dirs {
            if budget == 0 {
                break;
            }
            let z = out.lambda + *d * h;
            let (m, _) = pbh_margin_at(a, b, z)?;
            out.iterations += 1;
            budget -= 1;
            if m < out.distance {
                out.distance = m;
                out.lambda = z;
                moved = true;
                break;
            }
        }
        if !moved {
            h *= 0.5;
        }
    }
    let (_, s2, lam2, it2) = refine(a, b, out.lambda, 0.0)?;
    out.iterations += it2;
    if s2 < out.distance {
        out.distance = s2;
        out.lambda = lam2;
    }
    Ok(())
}
