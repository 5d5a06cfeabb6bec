//! Pole placement by state feedback: the robust multi-input method of Kautsky, Nichols & Van
//! Dooren (KNV, as MATLAB `place` and SciPy `place_poles`) and Ackermann's formula for a single
//! input (NASA CR-169360 Chapter II §IV: the closed-loop requirements of the "pole placement
//! (clustering)" family of control laws).
//!
//! Hand-written because no Rust crate places poles (checked on crates.io, December 2026: the
//! control crates offer LQR at most).

// `!(x > t)` is deliberate throughout: it is true for NaN, which must fail the test.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{c64, Accum, Mat, MatRef, Par};

use super::staircase::{controllability, ControllabilityOptions};
use super::{check_pair, frobenius, ControlError};
use crate::linalg::{dense_eigenvalues, LinalgError};

/// Options for [`place`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct PlaceOptions {
    /// The method (default: KNV).
    pub method: PlaceMethod,
    /// Maximum KNV sweeps (default 30, SciPy's `maxiter`).
    pub max_sweeps: usize,
    /// Stop sweeping when the Frobenius condition number of the eigenvector matrix changes by
    /// less than this fraction in a sweep (default 1e-3, SciPy's `rtol`).
    pub rtol: f64,
    /// Acceptance of the result (default 1e-8): every achieved pole must lie within
    /// `pole_tol · max(‖A‖_F, ‖BK‖_F, |λ|max)` of the requested one, or the call fails with
    /// [`ControlError::Inaccurate`]. Rounding alone moves a pole by about `ε · κ · ‖A − BK‖`, κ its
    /// sensitivity; the default admits κ up to about 10⁷.
    pub pole_tol: f64,
}

impl Default for PlaceOptions {
    fn default() -> Self {
        PlaceOptions {
            method: PlaceMethod::Knv,
            max_sweeps: 30,
            rtol: 1e-3,
            pole_tol: 1e-8,
        }
    }
}

/// How [`place`] computes the gain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlaceMethod {
    /// Kautsky–Nichols–Van Dooren robust assignment (any number of inputs).
    #[default]
    Knv,
    /// Ackermann's formula (one input; small, well-scaled problems: see [`place`]).
    Ackermann,
}

impl PlaceOptions {
    /// With another method.
    pub fn with_method(mut self, method: PlaceMethod) -> Self {
        self.method = method;
        self
    }
    /// With another acceptance tolerance.
    pub fn with_pole_tol(mut self, pole_tol: f64) -> Self {
        self.pole_tol = pole_tol;
        self
    }
    /// With another sweep limit.
    pub fn with_max_sweeps(mut self, max_sweeps: usize) -> Self {
        self.max_sweeps = max_sweeps;
        self
    }
}

/// A placing gain and its evidence.
#[derive(Clone, Debug)]
pub struct PlaceOutcome {
    /// K (m × n): `A − BK` has the requested eigenvalues.
    pub k: Mat<f64>,
    /// The poles requested, in the order given.
    pub requested: Vec<c64>,
    /// The eigenvalues of `A − BK` (faer), matched to `requested` (entry i is nearest pole i).
    pub achieved: Vec<c64>,
    /// `|achieved[i] − requested[i]|`.
    pub errors: Vec<f64>,
    /// Condition number of each closed-loop eigenvalue, `‖xᵢ‖‖yᵢ‖/|yᵢᴴxᵢ|` (right and left
    /// eigenvectors of the design): a perturbation δ of A − BK moves pole i by about κᵢ‖δ‖.
    pub sensitivities: Vec<f64>,
    /// 2-norm condition number of the eigenvector matrix with unit columns (the KNV objective:
    /// it bounds every κᵢ and the closed loop's departure from normality).
    pub eigenvector_condition: f64,
    /// KNV sweeps taken (0 for a single input, where the eigenvectors are determined, and for
    /// Ackermann).
    pub sweeps: usize,
    /// `"knv"` or `"ackermann"`.
    pub method: &'static str,
    /// The acceptance bound every error met.
    pub tolerance: f64,
}

/// One eigenvector slot of the design: a real pole (one column) or a conjugate pair (two
/// columns, x and x̄, with the `im > 0` member stored).
#[derive(Clone, Copy, Debug)]
struct Slot {
    pole: c64,
    pair: bool,
    /// Index into the distinct poles' subspaces.
    space: usize,
    /// First column in X.
    col: usize,
    /// Which occurrence of a repeated pole (picks the initial basis vector).
    occurrence: usize,
}

/// Validated poles grouped into slots; the distinct pole values (im ≥ 0) with their
/// multiplicity.
fn group_poles(poles: &[c64], n: usize) -> Result<(Vec<Slot>, Vec<c64>), ControlError> {
    if poles.len() != n {
        return Err(ControlError::PoleCount {
            expected: n,
            found: poles.len(),
        });
    }
    if let Some(index) = poles
        .iter()
        .position(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return Err(ControlError::NonFinitePole { index });
    }
    // pair every pole with im > 0 to one with im < 0 (relative tolerance 1e-12: poles read from
    // text with 13+ significant digits pair up); the pair then uses the im > 0 member exactly
    let pair_tol = |z: c64| 1e-12 * z.norm();
    let mut used = vec![false; n];
    let mut values: Vec<c64> = Vec::new();
    for (i, z) in poles.iter().enumerate() {
        if z.im == 0.0 {
            used[i] = true;
            values.push(*z);
        }
    }
    for i in 0..n {
        let z = poles[i];
        if used[i] || z.im < 0.0 {
            continue;
        }
        let partner = (0..n)
            .filter(|&j| !used[j] && poles[j].im < 0.0)
            .min_by(|&p, &q| {
                let dp = (poles[p] - z.conj()).norm();
                let dq = (poles[q] - z.conj()).norm();
                dp.total_cmp(&dq)
            })
            .filter(|&j| (poles[j] - z.conj()).norm() <= pair_tol(z));
        match partner {
            Some(j) => {
                used[i] = true;
                used[j] = true;
                values.push(z);
            }
            None => {
                return Err(ControlError::UnpairedComplex {
                    index: i,
                    re: z.re,
                    im: z.im,
                })
            }
        }
    }
    if let Some(index) = used.iter().position(|u| !u) {
        return Err(ControlError::UnpairedComplex {
            index,
            re: poles[index].re,
            im: poles[index].im,
        });
    }
    // distinct values (exact equality), in a fixed order
    values.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
    let mut distinct: Vec<c64> = Vec::new();
    let mut slots = Vec::with_capacity(n);
    let mut col = 0;
    let mut occurrence = 0;
    for z in values {
        if distinct.last() == Some(&z) {
            occurrence += 1;
        } else {
            distinct.push(z);
            occurrence = 0;
        }
        let pair = z.im != 0.0;
        slots.push(Slot {
            pole: z,
            pair,
            space: distinct.len() - 1,
            col,
            occurrence,
        });
        col += if pair { 2 } else { 1 };
    }
    Ok((slots, distinct))
}

/// The staircase form `Ã = TᵀAT`, `B̃ = TᵀB` with the pseudo-inverse and null space of each
/// sub-diagonal coupling block, from which the admissible eigenvector subspace of any λ follows
/// by block back substitution.
struct Stairs {
    a: Mat<f64>,
    b1: Mat<f64>,
    t: Mat<f64>,
    offsets: Vec<usize>,
    sizes: Vec<usize>,
    /// For i ≥ 1: pinv and null space of `Ã[stair i, stair i−1]` (index i − 1).
    pinv: Vec<Mat<f64>>,
    null: Vec<Mat<f64>>,
}

impl Stairs {
    fn new(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Stairs, ControlError> {
        let n = a.nrows();
        let c = controllability(a, b, &ControllabilityOptions::default())?;
        if !c.controllable {
            return Err(ControlError::NotControllable {
                controllable_dim: c.controllable_dim,
                n,
                uncontrollable: c
                    .uncontrollable_eigenvalues
                    .iter()
                    .map(|z| [z.re, z.im])
                    .collect(),
            });
        }
        let sizes = c.stairs.clone();
        let mut offsets = vec![0];
        for s in &sizes {
            offsets.push(offsets.last().unwrap() + s);
        }
        let r = sizes[0];
        let b1 = Mat::from_fn(r, b.ncols(), |i, j| c.b[(i, j)]);
        let mut pinv = Vec::new();
        let mut null = Vec::new();
        for i in 1..sizes.len() {
            let (ni, np) = (sizes[i], sizes[i - 1]);
            let blk = Mat::from_fn(ni, np, |p, q| c.a[(offsets[i] + p, offsets[i - 1] + q)]);
            let svd = blk.svd().map_err(|_| LinalgError::NoConvergence {
                what: "coupling block singular value decomposition",
                block: Some(i),
            })?;
            let (u, s, v) = (svd.U(), svd.S(), svd.V());
            // rank ni by the staircase's decision
            pinv.push(Mat::from_fn(np, ni, |p, q| {
                (0..ni).map(|t| v[(p, t)] * u[(q, t)] / s[t]).sum::<f64>()
            }));
            null.push(Mat::from_fn(np, np - ni, |p, q| v[(p, ni + q)]));
        }
        Ok(Stairs {
            a: c.a,
            b1,
            t: c.t,
            offsets,
            sizes,
            pinv,
            null,
        })
    }

    fn rank_b(&self) -> usize {
        self.sizes[0]
    }

    /// An orthonormal basis (n × r, complex) of `{x : ((Ã − λI)x)ᵢ = 0 for i ≥ r}`, the
    /// eigenvectors x that some gain gives to eigenvalue λ (`(Ã − B̃K̃)x = λx` holds for some K̃
    /// exactly when the rows outside the range of B̃ vanish). Block back substitution up the
    /// staircase, O(n² r), then a QR of the n × r result.
    fn subspace(&self, lambda: c64) -> Result<Mat<c64>, ControlError> {
        let n = self.a.nrows();
        let r = self.rank_b();
        let k = self.sizes.len() - 1;
        let mut xr = Mat::<f64>::zeros(n, r);
        let mut xi = Mat::<f64>::zeros(n, r);
        let mut p = 0;
        for t in 0..self.sizes[k] {
            xr[(self.offsets[k] + t, t)] = 1.0;
        }
        p += self.sizes[k];
        for i in (1..=k).rev() {
            let (oi, ni) = (self.offsets[i], self.sizes[i]);
            let (op, np) = (self.offsets[i - 1], self.sizes[i - 1]);
            let ablk = self.a.as_ref().submatrix(oi, oi, ni, n - oi);
            let cre0 = ablk * xr.as_ref().subrows(oi, n - oi);
            let cim0 = ablk * xi.as_ref().subrows(oi, n - oi);
            let cre = Mat::from_fn(ni, r, |s, q| {
                -cre0[(s, q)] + lambda.re * xr[(oi + s, q)] - lambda.im * xi[(oi + s, q)]
            });
            let cim = Mat::from_fn(ni, r, |s, q| {
                -cim0[(s, q)] + lambda.re * xi[(oi + s, q)] + lambda.im * xr[(oi + s, q)]
            });
            let pre = &self.pinv[i - 1] * &cre;
            let pim = &self.pinv[i - 1] * &cim;
            for q in 0..r {
                for s in 0..np {
                    xr[(op + s, q)] = pre[(s, q)];
                    xi[(op + s, q)] = pim[(s, q)];
                }
            }
            let nb = &self.null[i - 1];
            for t in 0..np - ni {
                for s in 0..np {
                    xr[(op + s, p + t)] += nb[(s, t)];
                }
            }
            p += np - ni;
            // rescale columns (any basis will do) so that growth cannot overflow
            for q in 0..r {
                let mut m: f64 = 0.0;
                for s in op..n {
                    m = m.max(xr[(s, q)].abs()).max(xi[(s, q)].abs());
                }
                if m > 0.0 && !(1e-100..=1e100).contains(&m) {
                    for s in op..n {
                        xr[(s, q)] /= m;
                        xi[(s, q)] /= m;
                    }
                }
            }
        }
        debug_assert_eq!(p, r);
        let x = Mat::<c64>::from_fn(n, r, |s, q| c64::new(xr[(s, q)], xi[(s, q)]));
        if !x.as_ref().is_all_finite() {
            return Err(LinalgError::Overflow {
                what: "eigenvector subspace of pole",
                index: 0,
            }
            .into());
        }
        Ok(x.qr().compute_thin_Q())
    }
}

fn inverse_c(x: &Mat<c64>) -> Result<Mat<c64>, ControlError> {
    let lu = x.partial_piv_lu();
    let rcond = lu_rcond(lu.U());
    if rcond <= f64::EPSILON {
        return Err(ControlError::SingularEigenvectors { rcond });
    }
    let inv = lu.inverse();
    if !inv.as_ref().is_all_finite() {
        return Err(ControlError::SingularEigenvectors { rcond: 0.0 });
    }
    Ok(inv)
}

/// A cheap reciprocal-condition proxy from the U factor: min |uᵢᵢ| / max |uᵢᵢ|.
fn lu_rcond(u: MatRef<'_, c64>) -> f64 {
    let n = u.nrows();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..n {
        let d = u[(i, i)].norm();
        lo = lo.min(d);
        hi = hi.max(d);
    }
    if hi == 0.0 || !lo.is_finite() {
        0.0
    } else {
        lo / hi
    }
}

fn frob_c(m: MatRef<'_, c64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)].norm_sqr();
        }
    }
    s.sqrt()
}

/// Replaces column j of X by `new` and updates `X⁻¹` by Sherman–Morrison (O(n²), faer's
/// products); false (and nothing changed) when the update would make X singular.
fn replace_column(x: &mut Mat<c64>, xinv: &mut Mat<c64>, j: usize, new: &[c64]) -> bool {
    let n = x.nrows();
    let col = Mat::<c64>::from_fn(n, 1, |i, _| new[i]);
    let mut u = Mat::<c64>::zeros(n, 1);
    matmul(
        u.as_mut(),
        Accum::Replace,
        xinv.as_ref(),
        col.as_ref(),
        c64::new(1.0, 0.0),
        Par::Seq,
    );
    let denom = u[(j, 0)];
    if denom.norm() <= 1e-8 {
        return false;
    }
    let row = Mat::<c64>::from_fn(1, n, |_, k| xinv[(j, k)]);
    u[(j, 0)] -= c64::new(1.0, 0.0);
    let inv_d = c64::new(1.0, 0.0) / denom;
    for i in 0..n {
        u[(i, 0)] *= inv_d;
    }
    matmul(
        xinv.as_mut(),
        Accum::Add,
        u.as_ref(),
        row.as_ref(),
        c64::new(-1.0, 0.0),
        Par::Seq,
    );
    for (i, v) in new.iter().enumerate() {
        x[(i, j)] = *v;
    }
    true
}

/// Robust pole placement: a real K with the eigenvalues of `A − BK` at `poles`, chosen by the
/// Kautsky–Nichols–Van Dooren method 0 so that the closed-loop eigenvectors are as well
/// conditioned as the method can make them.
///
/// # Algorithm
/// 1. The orthogonal controllability staircase (`Tᵀ A T`, `Tᵀ B`, [`controllability`]) — it
///    also proves the pair controllable (else [`ControlError::NotControllable`]) and gives
///    r = rank B.
/// 2. For each distinct pole λ, an orthonormal basis Sλ (n × r) of the vectors x for which
///    `(Ã − λI)x` vanishes outside the first stair — exactly the eigenvectors some gain can give
///    λ — by block back substitution up the staircase with the precomputed pseudo-inverses
///    and null spaces of the coupling blocks: O(n² r) per pole instead of the O(n³) SVD or QR of
///    `U₁ᵀ(A − λI)` (SciPy), so O(n³ r) in all.
/// 3. KNV method 0 sweeps: each eigenvector in turn is replaced by the unit vector of Sλ closest
///    to the direction orthogonal to all the others (the column of X⁻ᴴ, kept up to date by
///    Sherman–Morrison in O(n²), refactored every sweep), which drives X towards orthogonality.
///    A conjugate pair shares one vector and its conjugate. Stop when ‖X‖_F‖X⁻¹‖_F changes by
///    less than `rtol` in a sweep, or after `max_sweeps`. A single input has nothing to choose
///    (each Sλ is a line): no sweep.
/// 4. With X real in block form (`[Re x, Im x]` for a pair, `Λ` with the 2 × 2 blocks
///    `[[a, b], [−b, a]]`), `M = XΛX⁻¹`; `K̃ = B̃₁⁺(Ã − M)₁` (first stair rows; minimum norm when
///    B has dependent columns), `K = K̃ Tᵀ`.
/// 5. Evidence: the eigenvalues of `A − BK` (faer), matched to the requested ones (nearest
///    first), their errors and condition numbers; an error above the acceptance bound
///    ([`PlaceOptions::pole_tol`]) is [`ControlError::Inaccurate`].
///
/// # Complexity
/// O(n³ r) for the subspaces plus O(n³) per sweep; memory n² r complex numbers for the
/// subspaces of distinct poles.
///
/// # Numerical behaviour
/// The placement is as good as the eigenvectors' conditioning allows: a pole with sensitivity κ
/// is placed to about `ε κ ‖A − BK‖`. KNV minimises cond(X) heuristically (method 0 is not
/// guaranteed to find the optimum; for complex pairs the pair moves together, a restriction
/// Tits & Yang's rank-2 updates lift). A pole may be repeated up to rank B times (each copy gets
/// its own eigenvector, so the closed loop stays diagonalizable); poles that are distinct but
/// very close behave like a repeated one of too high a multiplicity and fail the acceptance
/// test instead. Poles requested far from A's spectrum need large gains: ‖K‖ grows, and so
/// does `‖A − BK‖` in the error bound.
///
/// # Methods
/// `opts.method` chooses KNV ([`PlaceMethod::Knv`], the default, above) or Ackermann's formula
/// ([`PlaceMethod::Ackermann`]) for a single input: `K = e_nᵀ 𝒞⁻¹ p(A)`, 𝒞 = [b, Ab, …, Aⁿ⁻¹b]
/// and p the monic polynomial with the requested roots, by one LU solve with 𝒞ᵀ and n
/// vector–matrix products (O(n³)). Ackermann's formula is unstable: 𝒞 is exponentially
/// ill-conditioned (the Kalman matrix, see [`kalman_rank`](super::kalman_rank)) and p(A) sums
/// large terms with cancellation. It is right for small well-scaled problems (the oracle the
/// single-input KNV is checked against), and the same acceptance test rejects its failures.
///
/// # Errors
/// [`ControlError`]: bad shapes or non-finite entries, a pole count other than n, non-finite or
/// unpaired complex poles, a multiplicity above rank B, an uncontrollable pair, a singular
/// eigenvector matrix, or an inaccurate result; for Ackermann, more than one input
/// ([`ControlError::SingleInputOnly`]) and a singular 𝒞 ([`ControlError::NotControllable`]).
///
/// # References
/// J. Kautsky, N. K. Nichols, P. Van Dooren, "Robust pole assignment in linear state feedback",
/// Int. J. Control 41 (1985) 1129–1155; A. L. Tits, Y. Yang, IEEE TAC 41 (1996) 1432–1452;
/// NASA CR-169360 Chapter II §IV.
///
/// # Examples
/// ```
/// use faer::{c64, mat};
/// use flexspace::control::{place, PlaceOptions};
/// let a = mat![[0.0, 1.0], [0.0, 0.0]];
/// let b = mat![[0.0], [1.0]];
/// let poles = [c64::new(-1.0, 1.0), c64::new(-1.0, -1.0)];
/// let p = place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()).unwrap();
/// // s² + 2s + 2: K = [2, 2]
/// assert!((p.k[(0, 0)] - 2.0).abs() < 1e-12 && (p.k[(0, 1)] - 2.0).abs() < 1e-12);
/// assert!(p.errors.iter().all(|e| *e < 1e-12));
/// ```
pub fn place(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[c64],
    opts: &PlaceOptions,
) -> Result<PlaceOutcome, ControlError> {
    match opts.method {
        PlaceMethod::Knv => knv(a, b, poles, opts),
        PlaceMethod::Ackermann => ackermann(a, b, poles, opts),
    }
}

/// [`place`] by KNV.
fn knv(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[c64],
    opts: &PlaceOptions,
) -> Result<PlaceOutcome, ControlError> {
    check_pair(a, b)?;
    check_options(opts)?;
    let n = a.nrows();
    let (slots, distinct) = group_poles(poles, n)?;
    let st = Stairs::new(a, b)?;
    let r = st.rank_b();
    check_multiplicity(&slots, r)?;
    let spaces: Vec<Mat<c64>> = distinct
        .iter()
        .map(|&z| st.subspace(z))
        .collect::<Result<_, _>>()?;

    let (mut x, mut xinv) = initial_eigenvectors(n, r, &slots, &spaces)?;
    let sweeps = if r > 1 {
        knv_sweeps(&mut x, &mut xinv, &slots, &spaces, opts)?
    } else {
        0
    };
    let k = gain_from_eigenvectors(&st, &slots, &x)?;
    let sensitivities_by_col = column_sensitivities(&x, &xinv);
    let cond2 = condition_2(&x)?;
    let mut out = verify(a, b, k, poles, opts, "knv", sweeps, cond2)?;
    out.sensitivities = pole_sensitivities(&slots, &sensitivities_by_col, poles);
    accept(out)
}

/// Writes the slot's eigenvector v into X: column `s.col` (real part only for a real pole),
/// and v̄ into the next column for a pair.
fn fill_slot(x: &mut Mat<c64>, s: &Slot, v: &[c64]) {
    for (i, z) in v.iter().enumerate() {
        x[(i, s.col)] = if s.pair { *z } else { c64::new(z.re, 0.0) };
        if s.pair {
            x[(i, s.col + 1)] = z.conj();
        }
    }
}

/// The combination `Σₜ coef[t] · sp[:, t]` of the first r basis vectors of a subspace.
fn combine(sp: &Mat<c64>, coef: &[c64], n: usize, r: usize) -> Vec<c64> {
    (0..n)
        .map(|i| (0..r).map(|t| sp[(i, t)] * coef[t]).sum())
        .collect()
}

/// The starting eigenvector matrix X and its inverse: fixed combinations of each slot's
/// subspace basis, or pseudo-random ones when those are dependent.
fn initial_eigenvectors(
    n: usize,
    r: usize,
    slots: &[Slot],
    spaces: &[Mat<c64>],
) -> Result<(Mat<c64>, Mat<c64>), ControlError> {
    // initial X: the occurrence-th basis vector of each subspace
    let mut x = Mat::<c64>::zeros(n, n);
    for s in slots {
        let sp = &spaces[s.space];
        // SciPy's choice: the sum of the basis vectors (a basis vector alone often has zeros
        // in the same rows for every pole, a slow start); another basis vector for each
        // further copy of a repeated pole
        // further copy of a repeated pole. A complex pair needs x and x̄ independent, which a
        // real combination of a real basis (S = Cⁿ when B has full row rank) is not: its
        // coefficients get distinct phases.
        let coef: Vec<c64> = (0..r)
            .map(|t| {
                if s.pair {
                    let th = std::f64::consts::PI * ((t + 1) * (s.occurrence + 1)) as f64
                        / (r + 1) as f64;
                    c64::new(th.cos(), th.sin())
                } else if s.occurrence == 0 || t == s.occurrence {
                    c64::new(1.0, 0.0)
                } else {
                    c64::new(0.0, 0.0)
                }
            })
            .collect();
        let mut v = combine(sp, &coef, n, r);
        normalize(&mut v, s.pair);
        fill_slot(&mut x, s, &v);
    }
    let xinv = match inverse_c(&x) {
        Ok(inv) => inv,
        Err(_) => {
            // a degenerate start: generic combinations of each basis (fixed pseudo-random
            // coefficients) are independent unless the problem itself is degenerate
            let mut seed = 0x9e37_79b9_7f4a_7c15u64;
            for s in slots {
                let sp = &spaces[s.space];
                let mut next = || {
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                };
                let coef: Vec<c64> = (0..r)
                    .map(|_| c64::new(next(), if s.pair { next() } else { 0.0 }))
                    .collect();
                let mut v = combine(sp, &coef, n, r);
                normalize(&mut v, s.pair);
                fill_slot(&mut x, s, &v);
            }
            inverse_c(&x)?
        }
    };
    Ok((x, xinv))
}

/// The KNV sweeps (at most `opts.max_sweeps`, until the condition number settles); leaves X
/// and X⁻¹ at the best-conditioned X seen and returns the number of sweeps.
fn knv_sweeps(
    x: &mut Mat<c64>,
    xinv: &mut Mat<c64>,
    slots: &[Slot],
    spaces: &[Mat<c64>],
    opts: &PlaceOptions,
) -> Result<usize, ControlError> {
    let n = x.nrows();
    let mut sweeps = 0;
    let mut last = (n as f64).sqrt() * frob_c(xinv.as_ref());
    let mut best = (last, x.clone(), xinv.clone());
    let reals: Vec<usize> = (0..slots.len()).filter(|&i| !slots[i].pair).collect();
    while sweeps < opts.max_sweeps {
        sweeps += 1;
        sweep(x, xinv, slots, spaces, &reals, sweeps)?;
        *xinv = inverse_c(x)?;
        let cond = (n as f64).sqrt() * frob_c(xinv.as_ref());
        let change = (last - cond).abs() / cond;
        last = cond;
        if cond < best.0 {
            best = (cond, x.clone(), xinv.clone());
        }
        if change < opts.rtol {
            break;
        }
    }
    // every step raises |det X| (unit columns), which need not lower the condition
    // number: keep the best-conditioned X seen
    *x = best.1;
    *xinv = best.2;
    Ok(sweeps)
}

/// One sweep (number `sweeps`): every slot's column(s) replaced by KNV's best vector, then
/// Tits–Yang rank-2 steps on pairs of real poles (`reals`, the real slots).
fn sweep(
    x: &mut Mat<c64>,
    xinv: &mut Mat<c64>,
    slots: &[Slot],
    spaces: &[Mat<c64>],
    reals: &[usize],
    sweeps: usize,
) -> Result<(), ControlError> {
    for s in slots {
        let v = if s.pair {
            best_pair_vector(&spaces[s.space], xinv, s.col)?
        } else {
            best_single_vector(&spaces[s.space], xinv, s.col)
        };
        if let Some(v) = v {
            let mut cols = vec![(s.col, v.clone())];
            if s.pair {
                cols.push((s.col + 1, v.iter().map(|z| z.conj()).collect()));
            }
            try_replace(x, xinv, &cols);
        }
    }
    // Tits–Yang rank-2 steps on pairs of real poles, a different pairing every sweep
    if reals.len() >= 2 {
        let d = 1 + (sweeps - 1) % (reals.len() - 1);
        for (idx, &i) in reals.iter().enumerate() {
            let j = reals[(idx + d) % reals.len()];
            let (si, sj) = (&slots[i], &slots[j]);
            if let Some((vi, vj)) =
                best_real_pair(&spaces[si.space], &spaces[sj.space], xinv, si.col, sj.col)?
            {
                try_replace(x, xinv, &[(si.col, vi), (sj.col, vj)]);
            }
        }
    }
    Ok(())
}

/// The sensitivity of each column of X: `‖row j of X⁻¹‖ ‖column j of X‖`.
fn column_sensitivities(x: &Mat<c64>, xinv: &Mat<c64>) -> Vec<f64> {
    let n = x.nrows();
    (0..n)
        .map(|j| {
            let row = (0..n).map(|k| xinv[(j, k)].norm_sqr()).sum::<f64>().sqrt();
            let col = (0..n).map(|i| x[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            row * col
        })
        .collect()
}

/// The 2-norm condition number of X.
fn condition_2(x: &Mat<c64>) -> Result<f64, ControlError> {
    let n = x.nrows();
    let sv = x
        .singular_values()
        .map_err(|_| LinalgError::NoConvergence {
            what: "eigenvector matrix singular values",
            block: None,
        })?;
    Ok(sv[0] / sv[n - 1])
}

/// The sensitivity of each requested pole, from its slot's column (a pole with im < 0 by its
/// conjugate).
fn pole_sensitivities(slots: &[Slot], sensitivities_by_col: &[f64], poles: &[c64]) -> Vec<f64> {
    // sensitivity of each requested pole: its slot's column
    let mut sens_of_value: Vec<(c64, f64)> = Vec::new();
    for s in slots {
        sens_of_value.push((s.pole, sensitivities_by_col[s.col]));
    }
    let sensitivity = |z: c64| -> f64 {
        let zz = if z.im < 0.0 { z.conj() } else { z };
        sens_of_value
            .iter()
            .filter(|(p, _)| (*p - zz).norm() <= 1e-12 * zz.norm() || *p == zz)
            .map(|(_, s)| *s)
            .fold(f64::NAN, f64::max)
    };
    poles.iter().map(|&z| sensitivity(z)).collect()
}

/// Column j of X⁻ᴴ: orthogonal to every column of X but the j-th.
fn dual(xinv: &Mat<c64>, j: usize) -> Vec<c64> {
    (0..xinv.ncols()).map(|k| xinv[(j, k)].conj()).collect()
}

/// KNV method 0 for a real pole: the unit vector of S closest to the dual direction `y`
/// (it maximises |det X| over column j, the others fixed). None when S is (numerically)
/// orthogonal to y.
fn best_single_vector(sp: &Mat<c64>, xinv: &Mat<c64>, j: usize) -> Option<Vec<c64>> {
    let y = dual(xinv, j);
    let (mut v, nc) = project(sp, &y);
    let ny = y.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if !(nc > 1e3 * f64::EPSILON * ny) {
        return None;
    }
    normalize(&mut v, false);
    Some(v)
}

/// `(S Sᴴ y, ‖Sᴴ y‖)` by faer's products.
fn project(sp: &Mat<c64>, y: &[c64]) -> (Vec<c64>, f64) {
    let (n, r) = (sp.nrows(), sp.ncols());
    let ym = Mat::<c64>::from_fn(n, 1, |i, _| y[i]);
    let mut c = Mat::<c64>::zeros(r, 1);
    matmul(
        c.as_mut(),
        Accum::Replace,
        sp.adjoint(),
        ym.as_ref(),
        c64::new(1.0, 0.0),
        Par::Seq,
    );
    let nc = (0..r).map(|t| c[(t, 0)].norm_sqr()).sum::<f64>().sqrt();
    let mut v = Mat::<c64>::zeros(n, 1);
    matmul(
        v.as_mut(),
        Accum::Replace,
        sp.as_ref(),
        c.as_ref(),
        c64::new(1.0, 0.0),
        Par::Seq,
    );
    ((0..n).map(|i| v[(i, 0)]).collect(), nc)
}

/// Orthonormal real basis (Gram–Schmidt, twice) of the span of two real vectors; None when
/// they are dependent.
fn orthonormal_pair(p: &[f64], q: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let nrm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let np = nrm(p);
    if !(np > 0.0) {
        return None;
    }
    let u: Vec<f64> = p.iter().map(|x| x / np).collect();
    let mut w = q.to_vec();
    for _ in 0..2 {
        let d: f64 = u.iter().zip(&w).map(|(a, b)| a * b).sum();
        for (wi, ui) in w.iter_mut().zip(&u) {
            *wi -= d * ui;
        }
    }
    let nw = nrm(&w);
    if !(nw > 1e-8 * nrm(q)) {
        return None;
    }
    Some((u, w.iter().map(|x| x / nw).collect()))
}

/// The optimal eigenvector x ∈ S of a complex pair (columns j and j + 1 = x, x̄), the others
/// fixed (Tits & Yang §6.2): with Q a real orthonormal basis of the complement of the other
/// columns (the span of Re y, Im y, y the dual of column j) and M = QᵀS (2 × r), the pair's
/// share of |det X| is |det[Ma, M̄ā]| = |aᴴHa| for `H = −i MᴴJM` (Hermitian, J the 2 × 2
/// rotation by 90°), maximised over unit a by the eigenvector of H of largest |eigenvalue|.
fn best_pair_vector(
    sp: &Mat<c64>,
    xinv: &Mat<c64>,
    j: usize,
) -> Result<Option<Vec<c64>>, ControlError> {
    let (n, r) = (sp.nrows(), sp.ncols());
    let y = dual(xinv, j);
    let re: Vec<f64> = y.iter().map(|z| z.re).collect();
    let im: Vec<f64> = y.iter().map(|z| z.im).collect();
    let Some((q1, q2)) = orthonormal_pair(&re, &im) else {
        // y is (numerically) real: the KNV0 projection, kept complex
        let (mut v, _) = project(sp, &y);
        if !(v.iter().map(|z| z.norm_sqr()).sum::<f64>() > 0.0) {
            return Ok(None);
        }
        normalize(&mut v, true);
        return Ok(Some(v));
    };
    // M = Qᵀ S (2 × r)
    let m1: Vec<c64> = (0..r)
        .map(|t| (0..n).map(|i| sp[(i, t)] * q1[i]).sum())
        .collect();
    let m2: Vec<c64> = (0..r)
        .map(|t| (0..n).map(|i| sp[(i, t)] * q2[i]).sum())
        .collect();
    // MᴴJM with J = [[0, 1], [−1, 0]]: (MᴴJM)_{st} = conj(m1_s) m2_t − conj(m2_s) m1_t
    let h = Mat::<c64>::from_fn(r, r, |s, t| {
        let w = m1[s].conj() * m2[t] - m2[s].conj() * m1[t];
        c64::new(w.im, -w.re) // −i·w
    });
    let eig = h
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|_| LinalgError::NoConvergence {
            what: "complex-pair update eigenvalues",
            block: None,
        })?;
    let lam: Vec<f64> = (0..r).map(|t| eig.S()[t].re).collect();
    let k = (0..r)
        .max_by(|&p, &q| lam[p].abs().total_cmp(&lam[q].abs()))
        .unwrap_or(0);
    if !(lam[k].abs() > 0.0) {
        return Ok(None);
    }
    let u = eig.U();
    let mut v: Vec<c64> = (0..n)
        .map(|i| (0..r).map(|t| sp[(i, t)] * u[(t, k)]).sum())
        .collect();
    normalize(&mut v, true);
    Ok(Some(v))
}

/// Two eigenvector columns.
type VectorPair = (Vec<c64>, Vec<c64>);

/// The optimal pair of eigenvectors of two real poles (columns i, j), the others fixed (Tits &
/// Yang §6.1): with Q an orthonormal basis of the complement of the other columns,
/// `Mᵢ = QᵀSᵢ`, `Mⱼ = QᵀSⱼ`, the pair's share of |det X| is `|aᵀ MᵢᵀJMⱼ b|`, maximised over
/// unit a, b by the leading singular vectors of `W = MᵢᵀJMⱼ`.
fn best_real_pair(
    si: &Mat<c64>,
    sj: &Mat<c64>,
    xinv: &Mat<c64>,
    i: usize,
    j: usize,
) -> Result<Option<VectorPair>, ControlError> {
    let (n, r) = (si.nrows(), si.ncols());
    let yi: Vec<f64> = dual(xinv, i).iter().map(|z| z.re).collect();
    let yj: Vec<f64> = dual(xinv, j).iter().map(|z| z.re).collect();
    let Some((q1, q2)) = orthonormal_pair(&yi, &yj) else {
        return Ok(None);
    };
    let proj = |sp: &Mat<c64>, q: &[f64]| -> Vec<f64> {
        (0..r)
            .map(|t| (0..n).map(|p| sp[(p, t)].re * q[p]).sum())
            .collect()
    };
    let (mi1, mi2, mj1, mj2) = (proj(si, &q1), proj(si, &q2), proj(sj, &q1), proj(sj, &q2));
    // aᵀ W b = det[Mᵢa, Mⱼb] = (Mᵢa)₁(Mⱼb)₂ − (Mᵢa)₂(Mⱼb)₁
    let w = Mat::<f64>::from_fn(r, r, |s, t| mi1[s] * mj2[t] - mi2[s] * mj1[t]);
    let svd = w.svd().map_err(|_| LinalgError::NoConvergence {
        what: "real-pair update singular value decomposition",
        block: None,
    })?;
    if !(svd.S()[0] > 0.0) {
        return Ok(None);
    }
    let (u, v) = (svd.U(), svd.V());
    let mut xi: Vec<c64> = (0..n)
        .map(|p| c64::new((0..r).map(|t| si[(p, t)].re * u[(t, 0)]).sum(), 0.0))
        .collect();
    let mut xj: Vec<c64> = (0..n)
        .map(|p| c64::new((0..r).map(|t| sj[(p, t)].re * v[(t, 0)]).sum(), 0.0))
        .collect();
    normalize(&mut xi, false);
    normalize(&mut xj, false);
    Ok(Some((xi, xj)))
}

/// Replaces the given columns (all or none) when X stays safely nonsingular.
fn try_replace(x: &mut Mat<c64>, xinv: &mut Mat<c64>, cols: &[(usize, Vec<c64>)]) {
    let mut done: Vec<(usize, Vec<c64>)> = Vec::new();
    for (j, v) in cols {
        let old: Vec<c64> = (0..x.nrows()).map(|i| x[(i, *j)]).collect();
        if !replace_column(x, xinv, *j, v) {
            // undo in reverse order (each undo restores a matrix that was nonsingular)
            for (k, w) in done.iter().rev() {
                replace_column(x, xinv, *k, w);
            }
            return;
        }
        done.push((*j, old));
    }
}

fn normalize(v: &mut [c64], pair: bool) {
    if !pair {
        for z in v.iter_mut() {
            *z = c64::new(z.re, 0.0);
        }
    }
    let nv = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if nv > 0.0 {
        for z in v.iter_mut() {
            *z /= nv;
        }
    }
}

fn check_options(opts: &PlaceOptions) -> Result<(), ControlError> {
    for (what, v) in [("pole_tol", opts.pole_tol), ("rtol", opts.rtol)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(LinalgError::BadTolerance { what, value: v }.into());
        }
    }
    Ok(())
}

fn check_multiplicity(slots: &[Slot], rank_b: usize) -> Result<(), ControlError> {
    for s in slots {
        if s.occurrence + 1 > rank_b {
            let multiplicity = slots.iter().filter(|t| t.space == s.space).count();
            return Err(ControlError::Multiplicity {
                re: s.pole.re,
                im: s.pole.im,
                multiplicity,
                rank_b,
            });
        }
    }
    Ok(())
}

/// `K = B̃₁⁺ (Ã − XΛX⁻¹)₁ Tᵀ` with X, Λ in real block form.
fn gain_from_eigenvectors(
    st: &Stairs,
    slots: &[Slot],
    x: &Mat<c64>,
) -> Result<Mat<f64>, ControlError> {
    let n = x.nrows();
    let mut xr = Mat::<f64>::zeros(n, n);
    let mut g = Mat::<f64>::zeros(n, n);
    for s in slots {
        let j = s.col;
        if s.pair {
            let (a, b) = (s.pole.re, s.pole.im);
            for i in 0..n {
                let (u, v) = (x[(i, j)].re, x[(i, j)].im);
                xr[(i, j)] = u;
                xr[(i, j + 1)] = v;
                g[(i, j)] = a * u - b * v;
                g[(i, j + 1)] = b * u + a * v;
            }
        } else {
            for i in 0..n {
                xr[(i, j)] = x[(i, j)].re;
                g[(i, j)] = s.pole.re * x[(i, j)].re;
            }
        }
    }
    // Mᵀ = X⁻ᵀ Gᵀ
    let lu = xr.transpose().to_owned().partial_piv_lu();
    let mt = lu.solve(g.transpose().to_owned());
    if !mt.as_ref().is_all_finite() {
        return Err(ControlError::SingularEigenvectors { rcond: 0.0 });
    }
    let r = st.rank_b();
    let d = Mat::from_fn(r, n, |i, j| st.a[(i, j)] - mt[(j, i)]);
    // B̃₁⁺ (r × m, rank r by the staircase's decision)
    let (b1p, _) = super::pseudo_inverse(st.b1.as_ref(), Some(r))?;
    let kt = &b1p * &d;
    Ok(&kt * st.t.transpose())
}

/// Matches the eigenvalues of `A − BK` to the requested poles and fills the evidence.
#[allow(clippy::too_many_arguments)]
fn verify(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    k: Mat<f64>,
    poles: &[c64],
    opts: &PlaceOptions,
    method: &'static str,
    sweeps: usize,
    eigenvector_condition: f64,
) -> Result<PlaceOutcome, ControlError> {
    if !k.as_ref().is_all_finite() {
        return Err(LinalgError::Overflow {
            what: "gain matrix K, entry",
            index: 0,
        }
        .into());
    }
    let bk = b * &k;
    let acl = a - &bk;
    let ev = dense_eigenvalues(acl.as_ref())?;
    let n = poles.len();
    // nearest-first matching over all pairs
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(n * n);
    for (i, p) in poles.iter().enumerate() {
        for (j, e) in ev.iter().enumerate() {
            pairs.push(((*p - *e).norm(), i, j));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut achieved = vec![c64::new(f64::NAN, f64::NAN); n];
    let mut errors = vec![f64::NAN; n];
    let (mut pu, mut eu) = (vec![false; n], vec![false; n]);
    for (d, i, j) in pairs {
        if !pu[i] && !eu[j] {
            pu[i] = true;
            eu[j] = true;
            achieved[i] = ev[j];
            errors[i] = d;
        }
    }
    let pmax = poles.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tolerance = opts.pole_tol * frobenius(a).max(frobenius(bk.as_ref())).max(pmax);
    Ok(PlaceOutcome {
        k,
        requested: poles.to_vec(),
        achieved,
        errors,
        sensitivities: vec![f64::NAN; n],
        eigenvector_condition,
        sweeps,
        method,
        tolerance,
    })
}

fn accept(p: PlaceOutcome) -> Result<PlaceOutcome, ControlError> {
    if let Some((index, &error)) = p
        .errors
        .iter()
        .enumerate()
        .filter(|(_, e)| !(**e <= p.tolerance))
        .max_by(|x, y| x.1.total_cmp(y.1))
    {
        return Err(ControlError::Inaccurate {
            index,
            requested_re: p.requested[index].re,
            requested_im: p.requested[index].im,
            achieved_re: p.achieved[index].re,
            achieved_im: p.achieved[index].im,
            error,
            tolerance: p.tolerance,
            sensitivity: p.sensitivities[index],
        });
    }
    Ok(p)
}

/// [`place`] by Ackermann's formula for a single input: `K = e_nᵀ 𝒞⁻¹ p(A)`, 𝒞 = [b, Ab, …, Aⁿ⁻¹b] and p
/// the monic polynomial with the requested roots.
///
/// # Algorithm and complexity
/// The row `w = e_nᵀ𝒞⁻¹` by one LU solve with 𝒞ᵀ, then `K = Σ pₖ wᵀAᵏ` by n vector–matrix
/// products: O(n³).
///
/// # Numerical behaviour
/// Unstable: 𝒞 is exponentially ill-conditioned (the Kalman matrix, see
/// [`kalman_rank`](super::kalman_rank)), and p(A) sums large terms with cancellation. Right for
/// small well-scaled problems (it is the oracle the single-input [`place`] is checked against
/// in `proptests/place.rs`), and the same acceptance test rejects its failures
/// ([`ControlError::Inaccurate`]); use [`place`] otherwise. The sensitivities are those of the
/// closed loop's eigenvectors (faer), and `eigenvector_condition` the condition of their matrix.
///
/// # Errors
/// As [`place`], plus [`ControlError::SingleInputOnly`]; a singular 𝒞 is
/// [`ControlError::NotControllable`] (its dimension unknown: reported as the rank the LU saw).
///
/// # References
/// J. Ackermann, "Der Entwurf linearer Regelungssysteme im Zustandsraum",
/// Regelungstechnik 20 (1972) 297–300.
fn ackermann(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[c64],
    opts: &PlaceOptions,
) -> Result<PlaceOutcome, ControlError> {
    check_pair(a, b)?;
    check_options(opts)?;
    if b.ncols() != 1 {
        return Err(ControlError::SingleInputOnly { inputs: b.ncols() });
    }
    let n = a.nrows();
    let (slots, _) = group_poles(poles, n)?;
    check_multiplicity(&slots, 1)?;
    // characteristic polynomial coefficients, highest first: c[0] = 1
    let mut coef = vec![c64::new(1.0, 0.0)];
    for p in poles {
        let mut next = vec![c64::new(0.0, 0.0); coef.len() + 1];
        for (i, c) in coef.iter().enumerate() {
            next[i] += *c;
            next[i + 1] -= *c * *p;
        }
        coef = next;
    }
    let mut ctrb = Mat::<f64>::zeros(n, n);
    let mut v: Vec<f64> = (0..n).map(|i| b[(i, 0)]).collect();
    for j in 0..n {
        for i in 0..n {
            ctrb[(i, j)] = v[i];
        }
        v = (0..n)
            .map(|i| (0..n).map(|k| a[(i, k)] * v[k]).sum())
            .collect();
    }
    let lu = ctrb.transpose().to_owned().partial_piv_lu();
    let u = lu.U();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..n {
        lo = lo.min(u[(i, i)].abs());
        hi = hi.max(u[(i, i)].abs());
    }
    if !(hi > 0.0 && lo / hi > f64::EPSILON) {
        return Err(ControlError::NotControllable {
            controllable_dim: (0..n)
                .filter(|&i| u[(i, i)].abs() > f64::EPSILON * hi)
                .count(),
            n,
            uncontrollable: Vec::new(),
        });
    }
    let mut en = Mat::<f64>::zeros(n, 1);
    en[(n - 1, 0)] = 1.0;
    let w = lu.solve(en);
    // K = Σ_k c[n−k] wᵀAᵏ
    let mut row: Vec<f64> = (0..n).map(|i| w[(i, 0)]).collect();
    let mut k = Mat::<f64>::zeros(1, n);
    for p in 0..=n {
        let c = coef[n - p].re;
        for j in 0..n {
            k[(0, j)] += c * row[j];
        }
        if p < n {
            row = (0..n)
                .map(|j| (0..n).map(|i| row[i] * a[(i, j)]).sum())
                .collect();
        }
    }
    let mut out = verify(a, b, k, poles, opts, "ackermann", 0, f64::NAN)?;
    // sensitivities from the closed loop's own eigenvectors
    let acl = a - b * &out.k;
    if let Ok(eig) = acl.eigen() {
        let xv = eig.U().to_owned();
        let xn = Mat::<c64>::from_fn(n, n, |i, j| {
            let nj = (0..n).map(|p| xv[(p, j)].norm_sqr()).sum::<f64>().sqrt();
            xv[(i, j)] / nj
        });
        let lams: Vec<c64> = (0..n).map(|i| eig.S()[i]).collect();
        if let Ok(inv) = inverse_c(&xn) {
            let kappa: Vec<f64> = (0..n)
                .map(|j| (0..n).map(|p| inv[(j, p)].norm_sqr()).sum::<f64>().sqrt())
                .collect();
            out.sensitivities = out
                .achieved
                .iter()
                .map(|z| {
                    lams.iter()
                        .enumerate()
                        .min_by(|x, y| (*x.1 - *z).norm().total_cmp(&(*y.1 - *z).norm()))
                        .map(|(j, _)| kappa[j])
                        .unwrap_or(f64::NAN)
                })
                .collect();
            if let Ok(sv) = xn.singular_values() {
                out.eigenvector_condition = sv[0] / sv[n - 1];
            }
        }
    }
    accept(out)
}
