//! The lowest modes of `Kφ = λMφ` (λ = ω²): a sparse shift-invert block Krylov solver with
//! explicit Rayleigh–Ritz, and a dense solver (faer) as its oracle for small models.

use faer::linalg::solvers::Solve;
use faer::reborrow::ReborrowMut;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::SparseColMat;
use faer::{Accum, Mat, MatRef, Par, Side};
use serde::Serialize;

use super::FeError;

/// Largest number of values of the Krylov basis of [`lowest_modes`] (2²⁸: 2 GiB): a request
/// beyond it is refused before anything is allocated.
pub const MAX_BASIS_VALUES: usize = 1 << 28;

/// Options of [`lowest_modes`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ModeOptions {
    /// The shift σ of `(K − σM)⁻¹M`; `None` means σ = −10⁻⁸ · tr K / tr M (slightly negative:
    /// K − σM is then positive definite for free-free models too).
    pub shift: Option<f64>,
    /// Block size: repeated eigenvalues of multiplicity up to this are resolved (the 6 rigid-body
    /// modes of a free-free model need 6). Default 8.
    pub block: usize,
    /// A mode has converged when `‖Kφ − λMφ‖ ≤ tol · |λ| ‖Mφ‖ + 64 ε ‖K‖₁ ‖φ‖` — relative
    /// to the eigenvalue, down to the rounding floor of the residual itself; residuals that stop
    /// falling (not halved between two checks) are accepted up to √n times that bound (the
    /// floor at 64 √n ε ‖K‖₁ ‖φ‖). Default 10⁻⁹.
    pub tol: f64,
    /// Largest Krylov dimension before giving up; `None` means `min(n, max(20 · count, 400))`.
    pub max_dim: Option<usize>,
    /// Models with at most this many dof are solved densely. Default 300.
    pub dense_below: usize,
    /// Seed of the random start block.
    pub seed: u64,
    /// Threads for the sparse numeric factorisations (default one; see [`crate::threads`]);
    /// the solves and the products with the Krylov basis run on the calling thread.
    pub threads: crate::Threads,
}

impl Default for ModeOptions {
    fn default() -> Self {
        ModeOptions {
            shift: None,
            block: 8,
            tol: 1e-9,
            max_dim: None,
            dense_below: 300,
            seed: 0x5eed,
            threads: crate::Threads::default(),
        }
    }
}

/// The lowest modes of a model and their evidence.
#[derive(Clone, Debug, Serialize)]
pub struct ModesOutcome {
    /// Eigenvalues λ = ω² ((rad/s)²), ascending; rigid-body modes come out at zero to working
    /// precision (of either sign).
    pub eigenvalues: Vec<f64>,
    /// ω = √max(λ, 0) (rad/s).
    pub frequencies: Vec<f64>,
    /// Mass-normalised shapes (`φᵀMφ = I`), one column per mode, rows the active dof.
    #[serde(skip)]
    pub shapes: Mat<f64>,
    /// Relative residuals `‖Kφ − λMφ‖ / ((‖K‖₁ + |λ|‖M‖₁)‖φ‖)`.
    pub residuals: Vec<f64>,
    /// The method used: `"dense shift-invert"` or `"block shift-invert"`.
    pub method: &'static str,
    /// The shift used.
    pub shift: f64,
    /// Krylov dimension at convergence (the order for dense).
    pub dimension: usize,
}

fn to_dense(a: &SparseColMat<usize, f64>) -> Mat<f64> {
    let mut d = Mat::<f64>::zeros(a.nrows(), a.ncols());
    for (j, col) in (0..a.ncols()).map(|j| (j, a.as_ref().col_range(j))) {
        let rows = a.as_ref().symbolic().row_idx();
        let vals = a.as_ref().val();
        for p in col {
            d[(rows[p], j)] += vals[p];
        }
    }
    d
}

/// ‖A‖₁ (max column sum) of a sparse matrix.
fn norm1(a: &SparseColMat<usize, f64>) -> f64 {
    let vals = a.as_ref().val();
    (0..a.ncols())
        .map(|j| a.as_ref().col_range(j).map(|p| vals[p].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// ‖Kφ − λMφ‖₂, ‖φ‖₂ and ‖Mφ‖₂ of each column, from the products Kφ and Mφ.
fn residual_norms(
    kphi: MatRef<'_, f64>,
    mphi: MatRef<'_, f64>,
    phi: MatRef<'_, f64>,
    lam: &[f64],
) -> Vec<[f64; 3]> {
    let mut r = vec![0.0; phi.nrows()];
    (0..phi.ncols())
        .map(|c| {
            let (kc, mc, pc) = (col(kphi, c), col(mphi, c), col(phi, c));
            for ((ri, &k), &m) in r.iter_mut().zip(kc).zip(mc) {
                *ri = k - lam[c] * m;
            }
            [dot(&r, &r).sqrt(), dot(pc, pc).sqrt(), dot(mc, mc).sqrt()]
        })
        .collect()
}

/// Column `j` of a matrix with contiguous columns (every matrix built here).
fn col(a: MatRef<'_, f64>, j: usize) -> &[f64] {
    a.col(j)
        .try_as_col_major()
        .expect("the columns of an owned matrix are contiguous")
        .as_slice()
}

/// The normwise relative residual `‖Kφ − λMφ‖ / ((‖K‖₁ + |λ|‖M‖₁)‖φ‖)` of [`ModesOutcome::residuals`].
fn relative_residual(norms: [f64; 3], lam: f64, nk: f64, nm: f64) -> f64 {
    let [r, p, _] = norms;
    r / ((nk + lam.abs() * nm) * p).max(f64::MIN_POSITIVE)
}

fn residuals(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    lam: &[f64],
    phi: MatRef<'_, f64>,
) -> Vec<f64> {
    let (nk, nm) = (norm1(k), norm1(m));
    let mut kp = Mat::<f64>::zeros(phi.nrows(), phi.ncols());
    let mut mp = Mat::<f64>::zeros(phi.nrows(), phi.ncols());
    sparse_dense_matmul(kp.as_mut(), Accum::Replace, k.as_ref(), phi, 1.0, Par::Seq);
    sparse_dense_matmul(mp.as_mut(), Accum::Replace, m.as_ref(), phi, 1.0, Par::Seq);
    residual_norms(kp.as_ref(), mp.as_ref(), phi, lam)
        .into_iter()
        .zip(lam)
        .map(|(r, &l)| relative_residual(r, l, nk, nm))
        .collect()
}

/// Ritz vectors refined: each column of φ M-normalised (with its products Kφ and Mφ), its
/// eigenvalue the Rayleigh quotient φᵀKφ/φᵀMφ — accurate to the square of the vector's error —
/// or `fallback(c)` (σ + 1/θ) when φᵀMφ is not positive; then all sorted by ascending λ (the
/// quotients may reorder nearly equal values). Returns (λ, φ, Kφ, Mφ).
fn rayleigh_sorted(
    mut phi: Mat<f64>,
    mut kphi: Mat<f64>,
    mut mphi: Mat<f64>,
    fallback: impl Fn(usize) -> f64,
) -> (Vec<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let nc = phi.ncols();
    let mut lam = Vec::with_capacity(nc);
    for c in 0..nc {
        let pk = dot(phi.col_as_slice(c), kphi.col_as_slice(c));
        let pm = dot(phi.col_as_slice(c), mphi.col_as_slice(c));
        let inv = 1.0 / pm.max(f64::MIN_POSITIVE).sqrt();
        for a in [&mut phi, &mut mphi, &mut kphi] {
            a.col_as_slice_mut(c).iter_mut().for_each(|x| *x *= inv);
        }
        lam.push(if pm > 0.0 { pk / pm } else { fallback(c) });
    }
    let mut ord: Vec<usize> = (0..nc).collect();
    ord.sort_by(|&x, &y| lam[x].total_cmp(&lam[y]));
    let pick = |a: &Mat<f64>| {
        let mut out = Mat::<f64>::zeros(a.nrows(), nc);
        for (c, &o) in ord.iter().enumerate() {
            out.col_as_slice_mut(c).copy_from_slice(a.col_as_slice(o));
        }
        out
    };
    (
        ord.iter().map(|&o| lam[o]).collect(),
        pick(&phi),
        pick(&kphi),
        pick(&mphi),
    )
}

/// All modes of a small model by dense linear algebra (faer), the oracle of [`lowest_modes`]:
/// the null space of M (massless motions: the bending rotations of lumped-mass elements, and in
/// general any `x` with `Mx = 0`) is found from M's eigenvectors `M = U diag(μ) Uᵀ` (μ ≤
/// n · ε · μ_max counts as zero) and condensed out exactly — in the coordinates `x = U y`,
/// `K_c = K̃_rr − K̃_rs K̃_ss⁻¹ K̃_sr`, `y_s = −K̃_ss⁻¹K̃_sr y_r` — then the symmetric eigenproblem of
/// `D^{-1/2} K_c D^{-1/2}`, `D = diag(μ_r)`. O(n³). Returns one mode per nonzero μ, ascending,
/// mass-normalised.
///
/// # Errors
/// [`FeError::NotPositiveDefinite`] when K on the massless motions is singular or indefinite
/// (a massless mechanism); [`FeError::Empty`] when M = 0; [`FeError::NoConvergence`].
pub fn dense_modes(
    k: MatRef<'_, f64>,
    m: MatRef<'_, f64>,
) -> Result<(Vec<f64>, Mat<f64>), FeError> {
    let n = k.nrows();
    let no_conv = |what: &'static str| FeError::NoConvergence {
        what,
        detail: format!("order {n}"),
    };
    let ms = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    let em = ms
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| no_conv("dense symmetric eigensolver (mass matrix)"))?;
    let mu: Vec<f64> = (0..n).map(|i| em.S()[i]).collect();
    let mu_max = mu.iter().copied().fold(0.0, f64::max);
    if !(mu_max > 0.0) {
        return Err(FeError::Empty);
    }
    let tol = n as f64 * f64::EPSILON * mu_max;
    if let Some(&neg) = mu.iter().find(|&&x| x < -tol) {
        return Err(FeError::NotPositiveDefinite {
            what: "the mass matrix".into(),
            why: format!("it has the negative eigenvalue {neg:e}"),
        });
    }
    let r: Vec<usize> = (0..n).filter(|&i| mu[i] > tol).collect();
    let sidx: Vec<usize> = (0..n).filter(|&i| mu[i] <= tol).collect();
    let u = em.U();
    let ur = Mat::<f64>::from_fn(n, r.len(), |i, j| u[(i, r[j])]);
    let us = Mat::<f64>::from_fn(n, sidx.len(), |i, j| u[(i, sidx[j])]);
    let krr = ur.transpose() * k * &ur;
    let (kc, ys_map) = if sidx.is_empty() {
        (krr, None)
    } else {
        let kss = us.transpose() * k * &us;
        let ksr = us.transpose() * k * &ur;
        let llt = kss
            .llt(Side::Lower)
            .map_err(|e| FeError::NotPositiveDefinite {
                what: "the stiffness on the massless motions".into(),
                why: format!("{} motions, {e:?}: a massless mechanism", sidx.len()),
            })?;
        let x = llt.solve(&ksr); // K̃_ss⁻¹ K̃_sr
        let kc = &krr - ksr.transpose() * &x;
        (kc, Some(x))
    };
    let nr = r.len();
    let d: Vec<f64> = r.iter().map(|&i| 1.0 / mu[i].sqrt()).collect();
    let c = Mat::<f64>::from_fn(nr, nr, |i, j| 0.5 * (kc[(i, j)] + kc[(j, i)]) * d[i] * d[j]);
    let eig = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| no_conv("dense symmetric eigensolver"))?;
    let lam: Vec<f64> = (0..nr).map(|i| eig.S()[i]).collect();
    let yr = Mat::<f64>::from_fn(nr, nr, |i, j| eig.U()[(i, j)] * d[i]);
    let mut phi = &ur * &yr;
    if let Some(x) = ys_map {
        let ys = -(&x * &yr);
        phi += &us * &ys;
    }
    let mut order: Vec<usize> = (0..nr).collect();
    order.sort_by(|&p, &q| lam[p].total_cmp(&lam[q]));
    let phi = Mat::<f64>::from_fn(n, nr, |i, j| phi[(i, order[j])]);
    Ok((order.iter().map(|&o| lam[o]).collect(), phi))
}

/// All modes of a small model by dense shift-invert (faer): Cholesky `K − σM = LLᵀ`, the
/// symmetric eigenproblem of `L⁻¹ M L⁻ᵀ` (eigenvalues θ = 1/(λ − σ), no need for M to be
/// definite: massless directions come out at θ = 0 and are dropped), `φ = L⁻ᵀu` M-normalised,
/// and λ its Rayleigh quotient `φᵀKφ` (accurate to the square of the vector's error). The low
/// modes come out accurate relative to themselves — unlike [`dense_modes`], whose small
/// eigenvalues carry an absolute error ε·λ_max (10⁻⁵ relative on a finely meshed cantilever,
/// where the bending rotations' small masses make λ_max ≈ 10¹⁴). O(n³).
///
/// # Errors
/// [`FeError::NotPositiveDefinite`] when `K − σM` is not; [`FeError::Empty`];
/// [`FeError::NoConvergence`].
pub fn dense_shift_invert(
    k: MatRef<'_, f64>,
    m: MatRef<'_, f64>,
    sigma: f64,
) -> Result<(Vec<f64>, Mat<f64>), FeError> {
    let n = k.nrows();
    let a = Mat::<f64>::from_fn(n, n, |i, j| {
        0.5 * (k[(i, j)] + k[(j, i)]) - sigma * 0.5 * (m[(i, j)] + m[(j, i)])
    });
    let llt = a
        .llt(Side::Lower)
        .map_err(|e| FeError::NotPositiveDefinite {
            what: format!("K - sigma M with sigma = {sigma:e}"),
            why: format!("{e:?}"),
        })?;
    let l = llt.L().to_owned();
    let lu = l.as_ref().partial_piv_lu();
    let x = lu.solve(m); // L⁻¹ M
    let c = lu.solve(x.transpose()); // L⁻¹ M L⁻ᵀ
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let eig = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| FeError::NoConvergence {
            what: "dense symmetric eigensolver",
            detail: format!("order {n}"),
        })?;
    let top = (0..n).map(|i| eig.S()[i]).fold(0.0, f64::max);
    if !(top > 0.0) {
        return Err(FeError::Empty);
    }
    let keep: Vec<usize> = (0..n)
        .filter(|&i| eig.S()[i] > n as f64 * f64::EPSILON * top)
        .collect();
    let u = Mat::<f64>::from_fn(n, keep.len(), |i, j| eig.U()[(i, keep[j])]);
    let phi = l.transpose().to_owned().partial_piv_lu().solve(&u);
    let kp = k * &phi;
    let mp = m * &phi;
    let (lam, phi, _, _) = rayleigh_sorted(phi, kp, mp, |c| sigma + 1.0 / eig.S()[keep[c]]);
    Ok((lam, phi))
}

/// The lowest `count` modes of `Kφ = λMφ` for symmetric K ⪰ 0 and M ⪰ 0 (M may be singular:
/// lumped masses without rotary inertia), both triangles stored, in any column order.
///
/// # Algorithm
/// Models up to `dense_below` dof: [`dense_shift_invert`] (σ as below, one pass). Larger ones:
/// a block Krylov space of the shift-invert operator `(K − σM)⁻¹M` (faer's supernodal sparse
/// Cholesky of `A = K − σM` with an AMD ordering, factored once per shift; K and M are put on
/// the union of their patterns, so one symbolic factorization serves every shift), started
/// from the operator on a random block. Each new block is orthonormalised in the A-inner
/// product — in which the operator is self-adjoint and which, unlike the M-inner product,
/// stays definite when M is singular — against the whole basis by block classical Gram–Schmidt
/// twice (full reorthogonalisation as matrix products), within the block column by column, and
/// columns that are rounding noise after the projection are dropped. QᵀAQ and QᵀMQ grow by the
/// products of each new block alone. Rayleigh–Ritz steps (the eigenvalues θ of QᵀMQ give
/// λ = σ + 1/θ) accept the lowest `count` Ritz pairs when their explicit residuals meet `tol`
/// relative to the eigenvalue (see [`ModeOptions::tol`]); while some pairs fail, only those are
/// checked, and all of them again before acceptance; the next check is placed where the
/// residuals' geometric decrease between the last two checks predicts convergence.
/// Blocks of b vectors resolve eigenvalues of multiplicity up to b (the rigid-body modes).
/// Cost: one sparse factorisation per shift, then per block b triangular solves, O(nnz · b)
/// sparse products and O(n · dim · b) for the orthogonalisation; per check O(dim³ + n · dim ·
/// count); memory n · dim. The numeric factorisations run on [`ModeOptions::threads`], the rest
/// on the calling thread.
///
/// # Numerical behaviour
/// The Ritz values come from the projected pencil (QᵀKQ, QᵀMQ), not from the recurrence, so
/// their accuracy is limited by the residual, not by the factorisation's rounding (which only
/// slows convergence); residuals are returned. Rigid-body modes come out as λ of order
/// `ε‖K‖/‖M‖` of either sign. Without a given shift two passes are made: the first at
/// σ₀ = −10⁻⁸ tr K/tr M finds the lowest `block` modes (`6 + block` when those are all
/// rigid-body modes) to a residual of 10⁻¹ (Ritz values to about 1 %, enough to place the shift), the second is shifted to half the first elastic eigenvalue found, where
/// K − σM is far better conditioned (cond ≈ λ_max/|σ| bounds the accuracy of every solve).
///
/// # Errors
/// [`FeError::Request`] (K or M not square of one order, not symmetric or stored as one
/// triangle, non-finite entries; count 0 or more than the dof with mass, a Krylov basis beyond
/// [`MAX_BASIS_VALUES`], bad options),
/// [`FeError::NotPositiveDefinite`] (K − σM not positive definite: σ above an eigenvalue, a
/// massless mechanism), [`FeError::NoConvergence`] (the largest residual at `max_dim`).
pub fn lowest_modes(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    count: usize,
    opts: &ModeOptions,
) -> Result<ModesOutcome, FeError> {
    let n = k.nrows();
    if k.ncols() != n || m.nrows() != n || m.ncols() != n {
        return Err(FeError::Request {
            what: "K and M",
            why: format!(
                "K is {} x {}, M {} x {}: both must be square of one order",
                k.nrows(),
                k.ncols(),
                m.nrows(),
                m.ncols()
            ),
        });
    }
    if let Some(v) = k
        .as_ref()
        .val()
        .iter()
        .chain(m.as_ref().val())
        .find(|v| !v.is_finite())
    {
        return Err(FeError::Request {
            what: "K and M",
            why: format!("they hold the non-finite value {v}"),
        });
    }
    let trace = |a: &SparseColMat<usize, f64>| -> f64 {
        let rows = a.as_ref().symbolic().row_idx();
        let vals = a.as_ref().val();
        (0..n)
            .map(|j| {
                a.as_ref()
                    .col_range(j)
                    .filter(|&p| rows[p] == j)
                    .map(|p| vals[p])
                    .sum::<f64>()
            })
            .sum()
    };
    let mut pencil = Pencil::new(k, m)?;
    if count == 0 || count > n {
        return Err(FeError::Request {
            what: "mode count",
            why: format!("{count} modes requested of a model with {n} dof"),
        });
    }
    if !(opts.tol > 0.0 && opts.tol < 1.0) || opts.block == 0 {
        return Err(FeError::Request {
            what: "mode options",
            why: format!(
                "tolerance {} must be in (0, 1) and the block size {} positive",
                opts.tol, opts.block
            ),
        });
    }
    if n <= opts.dense_below {
        let tm = trace(m);
        if !(tm > 0.0) {
            return Err(FeError::Empty);
        }
        let sigma = match opts.shift {
            Some(s) if s.is_finite() => s,
            Some(s) => {
                return Err(FeError::Request {
                    what: "shift",
                    why: format!("{s} is not finite"),
                })
            }
            None => -1e-8 * trace(k) / tm,
        };
        let (lam, phi) = dense_shift_invert(to_dense(k).as_ref(), to_dense(m).as_ref(), sigma)?;
        if count > lam.len() {
            return Err(FeError::Request {
                what: "mode count",
                why: format!(
                    "{count} modes requested, but only {} dof carry mass",
                    lam.len()
                ),
            });
        }
        let lam: Vec<f64> = lam[..count].to_vec();
        let phi = phi.subcols(0, count).to_owned();
        let res = residuals(k, m, &lam, phi.as_ref());
        return Ok(ModesOutcome {
            frequencies: lam.iter().map(|l| l.max(0.0).sqrt()).collect(),
            eigenvalues: lam,
            shapes: phi,
            residuals: res,
            method: "dense shift-invert",
            shift: sigma,
            dimension: n,
        });
    }
    match opts.shift {
        Some(s) if s.is_finite() => krylov(&mut pencil, count, s, opts),
        Some(s) => Err(FeError::Request {
            what: "shift",
            why: format!("{s} is not finite"),
        }),
        None => {
            // Never σ = 0: a free-free K is singular, yet its Cholesky factorisation may
            // "succeed" on rounding-level pivots and return a useless factor. A first pass with
            // σ₀ = −10⁻⁸ tr K/tr M to 10⁻¹ (for the lowest block or 6 + block modes) finds the spectrum's
            // low end; the second is shifted to half the
            // first elastic eigenvalue, below it, where K − σM is far better conditioned
            // (cond ≈ λ_max/|σ| bounds the accuracy of every solve, and at σ₀ it stalled the
            // lattice benches near 10⁻⁷).
            let tm = trace(m);
            if !(tm > 0.0) {
                return Err(FeError::Empty);
            }
            let s0 = -1e-8 * trace(k) / tm;
            let mut loose = *opts;
            loose.tol = opts.tol.max(1e-1);
            if loose.tol <= opts.tol {
                return krylov(&mut pencil, count, s0, &loose);
            }
            // the first pass only has to find the first elastic eigenvalue: a block's worth of
            // modes, and when those are all rigid-body modes, the 6 rigid-body modes plus a
            // block (one symbolic factorization, ordering and supernodes, serves every pass)
            let mut s1 = s0;
            for probe in [count.min(opts.block), count.min(6 + opts.block)] {
                let first = krylov(&mut pencil, probe, s0, &loose)?;
                let top = first
                    .eigenvalues
                    .iter()
                    .fold(0.0_f64, |a, l| a.max(l.abs()));
                if let Some(&l) = first.eigenvalues.iter().find(|&&l| l > 1e-8 * top) {
                    s1 = (-0.5 * l).min(s0);
                    break;
                }
                if probe >= count.min(6 + opts.block) {
                    break;
                }
            }
            krylov(&mut pencil, count, s1, opts)
        }
    }
}

/// The sparsity pattern's symbolic Cholesky factorization (fill-reducing AMD ordering and the
/// supernodal structure), shared by every shift: `K − σM` has one pattern for all σ ≠ 0.
type Symbolic = faer::sparse::linalg::cholesky::SymbolicCholesky<usize>;

/// The numeric Cholesky factor of `A = K − σM` on a shared symbolic factorization.
struct ShiftedFactor<'s> {
    symbolic: &'s Symbolic,
    values: Vec<f64>,
}

impl ShiftedFactor<'_> {
    /// `rhs ← A⁻¹ rhs`.
    fn solve_in_place(&self, rhs: faer::MatMut<'_, f64>, par: Par) {
        let llt = faer::sparse::linalg::cholesky::LltRef::new(self.symbolic, &self.values);
        let mut buf = faer::dyn_stack::MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), par),
        );
        llt.solve_in_place_with_conj(
            faer::Conj::No,
            rhs,
            par,
            faer::dyn_stack::MemStack::new(&mut buf),
        );
    }
}

/// The symbolic factorization of the pattern of `a` (its lower triangle).
fn symbolic_factor(a: &SparseColMat<usize, f64>) -> Result<Symbolic, FeError> {
    faer::sparse::linalg::cholesky::factorize_symbolic_cholesky(
        a.symbolic(),
        Side::Lower,
        faer::sparse::linalg::cholesky::SymmetricOrdering::Amd,
        Default::default(),
    )
    .map_err(|e| FeError::Request {
        what: "K - sigma M",
        why: format!("its symbolic Cholesky factorization failed ({e:?})"),
    })
}

/// The Cholesky factor of `a` on `symbolic`; an indefinite `a` is an error.
fn numeric_factor<'s>(
    symbolic: &'s Symbolic,
    a: &SparseColMat<usize, f64>,
    sigma: f64,
    par: Par,
) -> Result<ShiftedFactor<'s>, FeError> {
    let mut values = vec![0.0; symbolic.len_val()];
    let mut buf = faer::dyn_stack::MemBuffer::new(
        symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
    );
    symbolic
        .factorize_numeric_llt(
            &mut values,
            a.as_ref(),
            Side::Lower,
            Default::default(),
            par,
            faer::dyn_stack::MemStack::new(&mut buf),
            Default::default(),
        )
        .map_err(|e| FeError::NotPositiveDefinite {
            what: format!("K - sigma M with sigma = {sigma:e}"),
            why: format!("{e:?}"),
        })?;
    Ok(ShiftedFactor { symbolic, values })
}

/// The block shift-invert iteration at the shift `sigma` (see [`lowest_modes`]); `symbolic`
/// is the symbolic factorization of `K − σM`'s pattern, computed here when `None` and kept for
/// the next shift.
fn krylov(
    pencil: &mut Pencil,
    count: usize,
    sigma: f64,
    opts: &ModeOptions,
) -> Result<ModesOutcome, FeError> {
    let n = pencil.k.nrows();
    let par = opts.threads.par();
    let amat = pencil.shifted(sigma);
    if pencil.symbolic.is_none() {
        pencil.symbolic = Some(symbolic_factor(&amat)?);
    }
    let pencil = &*pencil;
    let sym = pencil.symbolic.as_ref().expect("set above");
    let llt = numeric_factor(sym, &amat, sigma, par)?;
    // the solves and the block products run on the calling thread: split over threads at a
    // block of a few columns they lose more to synchronisation than they gain
    let par = Par::Seq;
    let (kr, mr, ar) = (Csr::of(&pencil.k), Csr::of(&pencil.m), Csr::of(&amat));
    // the operator on a block given as `M x`: (A⁻¹ M x, M x) — the second is `A` times the
    // first to the accuracy of the solve, which is all the first projection needs
    let op = |mx: Mat<f64>| -> (Mat<f64>, Mat<f64>) {
        let mut y = mx.clone();
        llt.solve_in_place(y.as_mut(), par);
        (y, mx)
    };
    let b = opts.block.min(n);
    let max_dim = opts
        .max_dim
        .unwrap_or_else(|| (20 * count).max(400))
        .min(n)
        .max(count.min(n));
    // Q holds n × max_dim values, refused before it is allocated
    if (n as u128) * (max_dim as u128) > MAX_BASIS_VALUES as u128 {
        return Err(FeError::Request {
            what: "mode count",
            why: format!(
                "{count} modes requested of a model with {n} dof: the Krylov basis of dimension {max_dim} would hold {} values, beyond the limit {MAX_BASIS_VALUES}",
                n as u128 * max_dim as u128
            ),
        });
    }
    let mut rng = SplitMix64 { state: opts.seed };
    // The basis Q is orthonormal in the A-inner product, A = K − σM positive definite: the
    // operator (K − σM)⁻¹M is self-adjoint in it, and — unlike the M-inner product — it is
    // definite even when M is singular, so rounding in the massless directions cannot be
    // amplified into the basis.
    let mut basis = Basis::new(n, 4 * (count + b), max_dim);
    let fresh =
        |rng: &mut SplitMix64| op(mr.mul(Mat::<f64>::from_fn(n, b, |_, _| rng.next()).as_ref()));
    let (mut block, mut hint) = fresh(&mut rng);
    let mut first_h = None;
    let (nk, nmn) = (norm1(&pencil.k), norm1(&pencil.m));
    let ritz = Ritz {
        k: &kr,
        m: &mr,
        count,
        sigma,
        tol: opts.tol,
        nk,
        nmn,
        floor: 64.0 * f64::EPSILON * nk,
        stall_limit: (n as f64).sqrt(),
        par,
    };
    let mut worst = f64::INFINITY;
    // the wanted Ritz pairs (0-based, ascending λ) that failed the last check
    let mut pending: Vec<usize> = Vec::new();
    // the next Rayleigh–Ritz check once the basis has this dimension, and the last failed
    // check's (dimension, worst residual over its bound)
    let mut next_check = count + b;
    let mut last_failed: Option<(usize, f64)> = None;
    // after a block that adds nothing, one fresh random block is tried before the space is
    // declared invariant (a block can cancel numerically without the space being invariant)
    let mut last_was_fresh = false;
    let mut invariant_found = false;
    loop {
        let added = basis.extend(&ar, &mr, block, hint, first_h.take(), par)?;
        let dim = basis.len;
        invariant_found = invariant_found || (added == 0 && last_was_fresh) || dim >= n;
        let exhausted = invariant_found || dim >= max_dim;
        if (added > 0 && dim >= next_check) || exhausted {
            let (w, converged) = ritz.check(
                &basis,
                invariant_found,
                &mut pending,
                last_failed.map(|l| l.1),
            )?;
            worst = w;
            if let Some(out) = converged {
                return Ok(out);
            }
            // The residuals fall about geometrically with the dimension: the next check is
            // placed at 80 % of the dimension that the rate between the last two checks
            // predicts for the worst to reach its bound (at least one block on, at most half
            // the dimension) — each check costs O(dim³ + n · dim · count).
            let step = match last_failed {
                Some((d0, w0)) if w < w0 && d0 < dim && w.is_finite() => {
                    let rate = (w0 / w).ln() / (dim - d0) as f64;
                    let need = w.ln() / rate;
                    ((0.8 * need) as usize).clamp(b, (dim / 2).max(b))
                }
                _ => b,
            };
            last_failed = Some((dim, w));
            next_check = dim + step;
        }
        if exhausted {
            return Err(FeError::NoConvergence {
                what: "block shift-invert eigensolver",
                detail: format!(
                    "Krylov dimension {dim} (limit {max_dim}): the worst residual is {worst:.3e} times the acceptance bound (tolerance {:e})",
                    opts.tol
                ),
            });
        }
        // next block: the operator on the newest vectors, or a fresh random block
        if added == 0 {
            (block, hint) = fresh(&mut rng);
            last_was_fresh = true;
        } else {
            (block, hint) = op(std::mem::replace(&mut basis.last_mw, Mat::zeros(0, 0)));
            first_h = Some(std::mem::replace(&mut basis.last_qmw, Mat::zeros(0, 0)));
            last_was_fresh = false;
        }
    }
}

/// K and M on the union of their patterns (so that `K − σM` has one pattern for every σ and
/// one symbolic factorization serves every shift), checked symmetric.
struct Pencil {
    k: SparseColMat<usize, f64>,
    m: SparseColMat<usize, f64>,
    symbolic: Option<Symbolic>,
}

impl Pencil {
    /// K and M on their union pattern; an error when either is not symmetric (to 10⁻⁸ of its
    /// entries: both triangles must be stored).
    fn new(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>) -> Result<Self, FeError> {
        let n = k.nrows();
        let on_union = |first: &SparseColMat<usize, f64>,
                        second: &SparseColMat<usize, f64>|
         -> Result<SparseColMat<usize, f64>, FeError> {
            let mut t: Vec<faer::sparse::Triplet<usize, usize, f64>> =
                Vec::with_capacity(first.compute_nnz() + second.compute_nnz());
            for (mat, keep) in [(first, 1.0), (second, 0.0)] {
                let rows = mat.as_ref().symbolic().row_idx();
                let vals = mat.as_ref().val();
                for j in 0..n {
                    for p in mat.as_ref().col_range(j) {
                        t.push(faer::sparse::Triplet::new(rows[p], j, keep * vals[p]));
                    }
                }
            }
            SparseColMat::try_new_from_triplets(n, n, &t).map_err(|e| FeError::Request {
                what: "K and M",
                why: format!("{e:?}"),
            })
        };
        let (ku, mu) = match merge_union(k, m) {
            Some(km) => km,
            None => (on_union(k, m)?, on_union(m, k)?),
        };
        for (name, a) in [("K", &ku), ("M", &mu)] {
            check_symmetric(name, a)?;
        }
        Ok(Pencil {
            k: ku,
            m: mu,
            symbolic: None,
        })
    }

    /// `K − σM` on the union pattern.
    fn shifted(&self, sigma: f64) -> SparseColMat<usize, f64> {
        let vals: Vec<f64> = self
            .k
            .val()
            .iter()
            .zip(self.m.val())
            .map(|(k, m)| k - sigma * m)
            .collect();
        SparseColMat::new(
            self.k.symbolic().to_owned().expect("a compact pattern"),
            vals,
        )
    }
}

/// K and M on the union of their patterns by merging their columns, when both store each
/// column's rows strictly increasing (as faer's constructors leave them); `None` otherwise.
fn merge_union(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
) -> Option<(SparseColMat<usize, f64>, SparseColMat<usize, f64>)> {
    let n = k.ncols();
    let (kr, kv, mr, mv) = (
        k.as_ref().symbolic().row_idx(),
        k.as_ref().val(),
        m.as_ref().symbolic().row_idx(),
        m.as_ref().val(),
    );
    let increasing = |a: &SparseColMat<usize, f64>, rows: &[usize]| {
        (0..n).all(|j| {
            let r = a.as_ref().col_range(j);
            rows[r].windows(2).all(|w| w[0] < w[1])
        })
    };
    if !increasing(k, kr) || !increasing(m, mr) {
        return None;
    }
    let cap = k.compute_nnz() + m.compute_nnz();
    let mut ptr = Vec::with_capacity(n + 1);
    let (mut idx, mut ku, mut mu) = (
        Vec::with_capacity(cap),
        Vec::with_capacity(cap),
        Vec::with_capacity(cap),
    );
    ptr.push(0);
    for j in 0..n {
        let (mut p, pe) = (k.as_ref().col_range(j).start, k.as_ref().col_range(j).end);
        let (mut q, qe) = (m.as_ref().col_range(j).start, m.as_ref().col_range(j).end);
        while p < pe || q < qe {
            let rk = if p < pe { kr[p] } else { usize::MAX };
            let rm = if q < qe { mr[q] } else { usize::MAX };
            let r = rk.min(rm);
            idx.push(r);
            ku.push(if rk == r { kv[p] } else { 0.0 });
            mu.push(if rm == r { mv[q] } else { 0.0 });
            if rk == r {
                p += 1;
            }
            if rm == r {
                q += 1;
            }
        }
        ptr.push(idx.len());
    }
    let sym = faer::sparse::SymbolicSparseColMat::new_checked(n, n, ptr, None, idx);
    Some((
        SparseColMat::new(sym.clone(), ku),
        SparseColMat::new(sym, mu),
    ))
}

/// An error unless `a` (square, compact, sorted columns) equals its transpose to 10⁻⁸ of the
/// larger of each pair of entries (plus 10⁻¹⁴ of its largest entry).
fn check_symmetric(name: &'static str, a: &SparseColMat<usize, f64>) -> Result<(), FeError> {
    let t = Csr::new(a);
    let (ptr, rows, vals) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let big = vals.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
    let n = a.ncols();
    for j in 0..n {
        let (lo, hi) = (ptr[j], ptr[j + 1]);
        let (tlo, thi) = (t.ptr[j], t.ptr[j + 1]);
        // column j of a against row j of a (column j of aᵀ): the same rows, the same values
        if hi - lo != thi - tlo || rows[lo..hi] != t.idx[tlo..thi] {
            let missing = rows[lo..hi]
                .iter()
                .find(|i| !t.idx[tlo..thi].contains(i))
                .map(|&i| (i, j))
                .or_else(|| {
                    t.idx[tlo..thi]
                        .iter()
                        .find(|i| !rows[lo..hi].contains(i))
                        .map(|&i| (j, i))
                });
            let (i, jj) = missing.unwrap_or((j, j));
            return Err(FeError::Request {
                what: if name == "K" { "K" } else { "M" },
                why: format!(
                    "not symmetric: entry ({i}, {jj}) (0-based) is stored, ({jj}, {i}) is not (both triangles must be stored)"
                ),
            });
        }
        for (p, q) in (lo..hi).zip(tlo..thi) {
            let (x, y) = (vals[p], t.val[q]);
            if (x - y).abs() > 1e-8 * x.abs().max(y.abs()) + 1e-14 * big {
                return Err(FeError::Request {
                    what: if name == "K" { "K" } else { "M" },
                    why: format!(
                        "not symmetric: entry ({}, {j}) = {x:e} but ({j}, {}) = {y:e} (0-based)",
                        rows[p], rows[p]
                    ),
                });
            }
        }
    }
    Ok(())
}

/// A sparse matrix by rows (compressed sparse rows), for products with blocks of vectors.
struct Csr<'a> {
    ptr: std::borrow::Cow<'a, [usize]>,
    idx: std::borrow::Cow<'a, [usize]>,
    val: std::borrow::Cow<'a, [f64]>,
    /// The products' work rows (the input block and the output by rows, eight columns),
    /// kept from one product to the next.
    work: std::cell::RefCell<(Vec<Lanes>, Vec<Lanes>)>,
}

/// One row of a block of eight columns.
type Lanes = [f64; 8];

impl<'a> Csr<'a> {
    /// A symmetric matrix's columns read as its rows (compact storage).
    fn of(a: &'a SparseColMat<usize, f64>) -> Self {
        Csr {
            ptr: a.symbolic().col_ptr().into(),
            idx: a.symbolic().row_idx().into(),
            val: a.val().into(),
            work: Default::default(),
        }
    }

    /// The rows of a column-compressed matrix (a counting sort of its entries by row).
    fn new(a: &SparseColMat<usize, f64>) -> Csr<'static> {
        let (nr, nc) = (a.nrows(), a.ncols());
        let rows = a.as_ref().symbolic().row_idx();
        let vals = a.as_ref().val();
        let mut ptr = vec![0usize; nr + 1];
        for j in 0..nc {
            for p in a.as_ref().col_range(j) {
                ptr[rows[p] + 1] += 1;
            }
        }
        for i in 0..nr {
            ptr[i + 1] += ptr[i];
        }
        let nnz = ptr[nr];
        let (mut idx, mut val) = (vec![0usize; nnz], vec![0.0; nnz]);
        let mut next = ptr.clone();
        for j in 0..nc {
            for p in a.as_ref().col_range(j) {
                let r = rows[p];
                idx[next[r]] = j;
                val[next[r]] = vals[p];
                next[r] += 1;
            }
        }
        Csr {
            ptr: ptr.into(),
            idx: idx.into(),
            val: val.into(),
            work: Default::default(),
        }
    }

    /// `a x` for a dense block `x`: row by row on the block transposed, eight columns at a
    /// time (each entry of `a` read once for all eight), O(nnz · cols).
    fn mul(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        let mut y = Mat::<f64>::zeros(self.ptr.len() - 1, x.ncols());
        self.mul_into(x, y.as_mut());
        y
    }

    /// [`Csr::mul`] into `y` (every entry written). Compiled for AVX2 with fused
    /// multiply–adds too and chosen at run time (the sums then round once per term, as faer's
    /// own kernels do on such machines).
    fn mul_into(&self, x: MatRef<'_, f64>, y: faer::MatMut<'_, f64>) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU supports AVX2 and FMA (checked just above).
            return unsafe { self.mul_avx2(x, y) };
        }
        self.mul_body::<false>(x, y)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn mul_avx2(&self, x: MatRef<'_, f64>, y: faer::MatMut<'_, f64>) {
        self.mul_body::<true>(x, y)
    }

    #[inline(always)]
    fn mul_body<const FMA: bool>(&self, x: MatRef<'_, f64>, mut y: faer::MatMut<'_, f64>) {
        const W: usize = 8;
        let (n, b) = (self.ptr.len() - 1, x.ncols());
        let mut work = self.work.borrow_mut();
        let (xt, yt) = &mut *work;
        xt.resize(x.nrows(), [0.0; W]);
        yt.resize(n, [0.0; W]);
        for c0 in (0..b).step_by(W) {
            let w = W.min(b - c0);
            for j in 0..W {
                if j < w {
                    for (row, &v) in xt.iter_mut().zip(x.col(c0 + j).iter()) {
                        row[j] = v;
                    }
                } else {
                    xt.iter_mut().for_each(|row| row[j] = 0.0);
                }
            }
            for (i, out) in yt.iter_mut().enumerate() {
                let mut acc = [0.0; W];
                let (lo, hi) = (self.ptr[i], self.ptr[i + 1]);
                for (&a, &col) in self.val[lo..hi].iter().zip(&self.idx[lo..hi]) {
                    let xr = &xt[col];
                    for j in 0..W {
                        acc[j] = if FMA {
                            a.mul_add(xr[j], acc[j])
                        } else {
                            acc[j] + a * xr[j]
                        };
                    }
                }
                *out = acc;
            }
            for j in 0..w {
                for (d, row) in y.rb_mut().col_mut(c0 + j).iter_mut().zip(yt.iter()) {
                    *d = row[j];
                }
            }
        }
    }
}

/// `dst ← beta·dst + alpha·a·b` (dense, `beta` = 0 or 1).
fn gemm(
    dst: faer::MatMut<'_, f64>,
    add: bool,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    alpha: f64,
    par: Par,
) {
    faer::linalg::matmul::matmul(
        dst,
        if add { Accum::Add } else { Accum::Replace },
        a,
        b,
        alpha,
        par,
    );
}

// SplitMix64: a start block needs no statistical quality, only no accidental orthogonality
// to the wanted modes (and a runtime dependency on `rand` for it would be a waste)
/// SplitMix64, uniform in [−0.5, 0.5): the entries of the random start blocks.
struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The next number.
    fn next(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Below this share of its A-norm left after the two passes against Q, a kept column is
/// projected a third time: two passes of classical Gram–Schmidt leave a column orthogonal to
/// the basis to about ε divided by the share kept ("twice is enough": Giraud, Langou,
/// Rozložník, *Numer. Math.* 101, 2005), so above 10⁻³ the loss is at most 10³ ε, and the
/// Rayleigh–Ritz step measures what is left (it works on QᵀAQ as computed, not on I).
const REPROJECT_BELOW: f64 = 1e-3;

/// The Krylov basis: the first `len` columns of `q` (grown by doubling up to `limit` columns), and its
/// projections `ga = QᵀAQ` and `gm = QᵀMQ` (leading len × len), grown block by block from the
/// products of each new block alone.
struct Basis {
    q: Mat<f64>,
    ga: Mat<f64>,
    gm: Mat<f64>,
    len: usize,
    limit: usize,
    /// `M` times the columns appended last (see [`Basis::extend`]).
    last_mw: Mat<f64>,
    /// `QᵀM` times the columns appended last, Q the whole basis after them: the first
    /// projection's coefficients for the block `A⁻¹ M w` (its `A v` taken as `M w`).
    last_qmw: Mat<f64>,
}

impl Basis {
    /// An empty basis with room for `capacity` columns before it grows, growing to at most
    /// `limit`.
    fn new(n: usize, capacity: usize, limit: usize) -> Self {
        let c = capacity.min(limit);
        Basis {
            q: Mat::zeros(n, c),
            ga: Mat::zeros(c, c),
            gm: Mat::zeros(c, c),
            len: 0,
            last_mw: Mat::zeros(0, 0),
            last_qmw: Mat::zeros(0, 0),
            limit,
        }
    }

    /// Room for `extra` more columns (doubling, up to the limit).
    fn reserve(&mut self, extra: usize) {
        let cap = self.q.ncols();
        if self.len + extra <= cap || cap == self.limit {
            return;
        }
        let c = (2 * cap).max(self.len + extra).min(self.limit);
        let (n, d) = (self.q.nrows(), self.len);
        let mut q = Mat::<f64>::zeros(n, c);
        q.subcols_mut(0, d).copy_from(self.q.subcols(0, d));
        self.q = q;
        for g in [&mut self.ga, &mut self.gm] {
            let mut h = Mat::<f64>::zeros(c, c);
            h.submatrix_mut(0, 0, d, d)
                .copy_from(g.submatrix(0, 0, d, d));
            *g = h;
        }
    }

    /// A-orthonormalises the columns of `block` against the basis and each other and appends
    /// those that are not rounding noise after the projection (at most the free capacity);
    /// returns how many were appended, and keeps `M` times them in `last_mw` (the next
    /// block's right-hand side) and `QᵀM` times them in `last_qmw`.
    ///
    /// `av` is `A v` to the accuracy of the solve that made `v` (for `v = A⁻¹ M w`, `M w`
    /// itself): it serves only the first projection and the drop threshold; `first_h`, when
    /// given, is that projection's `Qᵀ av` (for `av = M w`, `last_qmw`). Block classical
    /// Gram–Schmidt against Q, twice (two matrix products each), then within the block column
    /// by column, twice, each column dropped when less than 10⁻¹⁰ of its A-norm remains; the
    /// kept columns once more against Q when one kept less than [`REPROJECT_BELOW`] of its
    /// A-norm, and against each other by the Cholesky factor of their Gram matrix (the columns
    /// amplified by the normalisation carry their rounding with them). `A v` is formed afresh
    /// after every pass against Q.
    fn extend(
        &mut self,
        amat: &Csr<'_>,
        m: &Csr<'_>,
        mut v: Mat<f64>,
        mut av: Mat<f64>,
        first_h: Option<Mat<f64>>,
        par: Par,
    ) -> Result<usize, FeError> {
        self.reserve(v.ncols());
        let (n, d) = (self.q.nrows(), self.len);
        let free = self.q.ncols() - d;
        let b = v.ncols();
        let norm0: Vec<f64> = (0..b)
            .map(|c| dot(v.col_as_slice(c), av.col_as_slice(c)).max(0.0).sqrt())
            .collect();
        // twice before a remainder is judged: after one pass it still holds the rounding of
        // the projection, which lies in span(Q)
        match first_h {
            Some(h) if h.nrows() == d && h.ncols() == b => {
                self.project_by(&mut v, &mut av, h.as_ref(), amat, par)
            }
            _ => self.project(&mut v, &mut av, amat, par),
        }
        self.project(&mut v, &mut av, amat, par);
        // within the block: modified Gram–Schmidt, twice, on the columns kept so far
        let mut kept: Vec<usize> = Vec::new();
        // the smallest share of its A-norm a kept column retained
        let mut least_kept = f64::INFINITY;
        for c in 0..b {
            if kept.len() == free {
                break;
            }
            for _pass in 0..2 {
                for &p in &kept {
                    let h = dot(av.col_as_slice(p), v.col_as_slice(c));
                    let (vp, vc) = two_cols(&mut v, p, c);
                    axpy(vc, -h, vp);
                    let (avp, avc) = two_cols(&mut av, p, c);
                    axpy(avc, -h, avp);
                }
            }
            let nv = dot(v.col_as_slice(c), av.col_as_slice(c)).max(0.0).sqrt();
            // below 1e-10 of its length a remainder is rounding noise
            if nv > 1e-10 * norm0[c] && nv > 0.0 {
                let s = 1.0 / nv;
                v.col_as_slice_mut(c).iter_mut().for_each(|x| *x *= s);
                av.col_as_slice_mut(c).iter_mut().for_each(|x| *x *= s);
                kept.push(c);
                least_kept = least_kept.min(nv / norm0[c]);
            }
        }
        let k = kept.len();
        if k == 0 {
            return Ok(0);
        }
        let mut w = Mat::<f64>::zeros(n, k);
        for (c, &src) in kept.iter().enumerate() {
            w.col_as_slice_mut(c).copy_from_slice(v.col_as_slice(src));
        }
        drop(v);
        // once more against Q when a kept column lost more than REPROJECT_BELOW of its
        // A-norm (its rounding, amplified by the normalisation, may lean into span(Q)); then a
        // Cholesky re-orthonormalisation of the block (its Gram matrix is the identity to the
        // rounding amplified by the normalisation above)
        let mut aw = Mat::<f64>::zeros(n, k);
        amat.mul_into(w.as_ref(), aw.as_mut());
        if least_kept < REPROJECT_BELOW {
            self.project(&mut w, &mut aw, amat, par);
        }
        let mut g = Mat::<f64>::zeros(k, k);
        gemm(g.as_mut(), false, w.transpose(), aw.as_ref(), 1.0, par);
        let g = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
        let l = g.llt(Side::Lower).map_err(|e| FeError::NoConvergence {
            what: "block shift-invert eigensolver",
            detail: format!("a new block lost its A-orthonormality ({e:?})"),
        })?;
        // w ← w L⁻ᵀ and A w ← (A w) L⁻ᵀ, solved on the transposes: wᵀ ← L⁻¹ wᵀ
        for x in [&mut w, &mut aw] {
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                l.L(),
                x.as_mut().transpose_mut(),
                par,
            );
        }
        // [A w, M w] against the whole basis in one product: the new columns of QᵀAQ, QᵀMQ
        let mut img = Mat::<f64>::zeros(n, 2 * k);
        img.subcols_mut(0, k).copy_from(&aw);
        m.mul_into(w.as_ref(), img.as_mut().subcols_mut(k, k));
        self.q.subcols_mut(d, k).copy_from(&w);
        let all = self.q.subcols(0, d + k);
        let mut proj = Mat::<f64>::zeros(d + k, 2 * k);
        gemm(
            proj.as_mut(),
            false,
            all.transpose(),
            img.as_ref(),
            1.0,
            par,
        );
        for (half, g) in [&mut self.ga, &mut self.gm].into_iter().enumerate() {
            let p = proj.subcols(half * k, k);
            g.as_mut().submatrix_mut(0, d, d + k, k).copy_from(p);
            for i in 0..d + k {
                for j in d..d + k {
                    if i < j {
                        g[(j, i)] = g[(i, j)];
                    }
                }
            }
        }
        self.last_mw = img.subcols(k, k).to_owned();
        self.last_qmw = proj.subcols(k, k).to_owned();
        self.len = d + k;
        Ok(k)
    }

    /// One round of block classical Gram–Schmidt of `v` against Q in the A-inner product,
    /// `av = A v` formed afresh after it.
    fn project(&self, v: &mut Mat<f64>, av: &mut Mat<f64>, amat: &Csr<'_>, par: Par) {
        let d = self.len;
        if d == 0 {
            return;
        }
        let mut h = Mat::<f64>::zeros(d, v.ncols());
        gemm(
            h.as_mut(),
            false,
            self.q.subcols(0, d).transpose(),
            av.as_ref(),
            1.0,
            par,
        );
        self.project_by(v, av, h.as_ref(), amat, par);
    }

    /// `v ← v − Q h` (h = Qᵀ av computed by the caller), `av = A v` formed afresh after it.
    fn project_by(
        &self,
        v: &mut Mat<f64>,
        av: &mut Mat<f64>,
        h: MatRef<'_, f64>,
        amat: &Csr<'_>,
        par: Par,
    ) {
        if self.len > 0 {
            gemm(v.as_mut(), true, self.q.subcols(0, self.len), h, -1.0, par);
            amat.mul_into(v.as_ref(), av.as_mut());
        }
    }
}

/// `xᵀy`, in eight independent sums (a single running sum is one dependent chain of
/// additions, which IEEE order forbids the compiler to split).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (xc, yc) = (x.chunks_exact(8), y.chunks_exact(8));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for l in 0..8 {
            acc[l] += a[l] * b[l];
        }
    }
    let mut s = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    for (a, b) in xr.iter().zip(yr) {
        s += a * b;
    }
    s
}

/// `y ← y + a x`.
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    y.iter_mut().zip(x).for_each(|(y, x)| *y += a * x);
}

/// Column `p` (read) and column `c` (written) of one matrix, `p ≠ c`.
fn two_cols(a: &mut Mat<f64>, p: usize, c: usize) -> (&[f64], &mut [f64]) {
    debug_assert!(p != c);
    let (lo, hi) = (p.min(c), p.max(c));
    let (left, right) = a.as_mut().split_at_col_mut(hi);
    let contiguous = "the columns of an owned matrix are contiguous";
    let low = left
        .col_mut(lo)
        .try_as_col_major_mut()
        .expect(contiguous)
        .as_slice_mut();
    let high = right
        .col_mut(0)
        .try_as_col_major_mut()
        .expect(contiguous)
        .as_slice_mut();
    if p < c {
        (low, high)
    } else {
        (high, low)
    }
}

/// What the Rayleigh–Ritz check needs besides the basis: K, M, the request, the shift, the
/// acceptance bound's norms and rounding floor, and the parallelism.
struct Ritz<'a> {
    k: &'a Csr<'a>,
    m: &'a Csr<'a>,
    count: usize,
    sigma: f64,
    tol: f64,
    nk: f64,
    nmn: f64,
    floor: f64,
    /// Residuals that stop falling are accepted up to this multiple of the bound (√n: the
    /// bound with the floor at 64 √n ε ‖K‖₁ ‖φ‖, the worst rounding of the residual's sums).
    stall_limit: f64,
    par: Par,
}

impl Ritz<'_> {
    /// Rayleigh–Ritz on the basis: the worst residual relative to the acceptance bound, and
    /// the modes when the `count` lowest are accepted.
    fn check(
        &self,
        basis: &Basis,
        invariant_found: bool,
        pending: &mut Vec<usize>,
        previous_worst: Option<f64>,
    ) -> Result<(f64, Option<ModesOutcome>), FeError> {
        let (count, sigma) = (self.count, self.sigma);
        // at the rounding level the residuals stop falling: accepted once they did not halve
        // since the last check and are within `stall_limit` of the bound
        let stalled = |w: f64| w <= self.stall_limit && previous_worst.is_some_and(|p| w > 0.5 * p);
        let dim = basis.len;
        let n = basis.q.nrows();
        // Rayleigh–Ritz: with QᵀAQ = I, the Ritz values of the operator are the eigenvalues
        // θ of QᵀMQ, and λ = σ + 1/θ
        let (thetas, ycols) = self.levels(basis)?;
        // largest θ first (smallest λ)
        let mut idx: Vec<usize> = (0..thetas.len()).collect();
        idx.sort_by(|&x, &y| thetas[y].total_cmp(&thetas[x]));
        let take = count.min(idx.len());
        // φ = Q y, and Kφ, Mφ from the sparse matrices; the eigenvalues of QᵀMQ are accurate
        // to ε/|σ| absolute (the rigid modes' θ = 1/|σ| dominate), so each λ is the Rayleigh
        // quotient φᵀKφ/φᵀMφ — accurate to the square of the vector's error — and φ is
        // M-normalised explicitly. Returns (λ, φ, Kφ, Mφ, the residual norms, each residual
        // over its acceptance bound).
        let pairs = |cols: &[usize]| {
            let theta: Vec<f64> = cols.iter().map(|&c| thetas[idx[c]]).collect();
            let y = Mat::<f64>::from_fn(dim, cols.len(), |r, c| ycols[idx[cols[c]]][(r, 0)]);
            let mut phi = Mat::<f64>::zeros(n, cols.len());
            gemm(
                phi.as_mut(),
                false,
                basis.q.subcols(0, dim),
                y.as_ref(),
                1.0,
                self.par,
            );
            let mphi = self.m.mul(phi.as_ref());
            let kphi = self.k.mul(phi.as_ref());
            let (lam, phi, kphi, mphi) =
                rayleigh_sorted(phi, kphi, mphi, |c| sigma + 1.0 / theta[c]);
            let norms = residual_norms(kphi.as_ref(), mphi.as_ref(), phi.as_ref(), &lam);
            // relative to the eigenvalue, down to the rounding floor of the residual
            let ratios: Vec<f64> = norms
                .iter()
                .zip(&lam)
                .map(|(&[r, p, mp], &l)| {
                    r / (self.tol * l.abs() * mp + self.floor * p).max(f64::MIN_POSITIVE)
                })
                .collect();
            (lam, phi, norms, ratios)
        };
        // While some of the wanted pairs failed the last check, only they are checked (they
        // are the ones that converge last); once they all pass, every pair is checked again
        // before the modes are accepted.
        if take == count && !invariant_found && !pending.is_empty() && pending.len() < take {
            let (_, _, _, ratios) = pairs(pending);
            let worst = ratios.iter().copied().fold(0.0, f64::max);
            if worst > 1.0 && !stalled(worst) {
                *pending = pending
                    .iter()
                    .zip(&ratios)
                    .filter(|(_, &r)| r > 1.0)
                    .map(|(&c, _)| c)
                    .collect();
                return Ok((worst, None));
            }
        }
        let all: Vec<usize> = (0..take).collect();
        let (lam, phi, norms, ratios) = pairs(&all);
        let worst = ratios.iter().copied().fold(0.0, f64::max);
        *pending = (0..take).filter(|&c| ratios[c] > 1.0).collect();
        // an invariant subspace (or the whole space) makes the Ritz pairs exact up to the
        // rounding of the factorisation: accepted within 10³ of the bound
        if take == count && (worst <= 1.0 || stalled(worst) || (invariant_found && worst <= 1e3)) {
            let res: Vec<f64> = norms
                .iter()
                .zip(&lam)
                .map(|(&r, &l)| relative_residual(r, l, self.nk, self.nmn))
                .collect();
            let out = ModesOutcome {
                frequencies: lam.iter().map(|l| l.max(0.0).sqrt()).collect(),
                eigenvalues: lam,
                shapes: phi,
                residuals: res,
                method: "block shift-invert",
                shift: sigma,
                dimension: dim,
            };
            return Ok((worst, Some(out)));
        }
        Ok((worst, None))
    }

    /// The Ritz values θ of QᵀMQ, level by level, and their vectors in Q coordinates (until
    /// `count` are found or the space is used up).
    fn levels(&self, basis: &Basis) -> Result<(Vec<f64>, Vec<Mat<f64>>), FeError> {
        let dim = basis.len;
        // Levels: the eigenvalues of QᵀMQ span 1/|σ| (rigid modes) down to 1/λ_max, and an
        // eigensolver resolves the small ones only to ε · 1/|σ| absolute; so the θ within
        // 10⁶ of the largest are taken, the rest of the space (its basis Q·U_low, well
        // defined as the complement of a well-separated invariant subspace) is projected
        // again, and so on — each level accurate relative to its own largest θ.
        let mut thetas: Vec<f64> = Vec::new();
        let mut ycols: Vec<Mat<f64>> = Vec::new();
        // the current level's basis in Q coordinates, starting from L⁻ᵀ for QᵀAQ = LLᵀ: the
        // Gram–Schmidt basis is A-orthonormal only to rounding amplified by cancellation, and
        // the Ritz problem below assumes it exactly
        let h = basis.ga.submatrix(0, 0, dim, dim);
        let h = Mat::<f64>::from_fn(dim, dim, |i, j| 0.5 * (h[(i, j)] + h[(j, i)]));
        let hl = h.llt(Side::Lower).map_err(|e| FeError::NoConvergence {
            what: "block shift-invert eigensolver",
            detail: format!("the basis lost its A-orthonormality ({e:?})"),
        })?;
        let mut basis_u = hl
            .L()
            .transpose()
            .to_owned()
            .partial_piv_lu()
            .solve(Mat::<f64>::identity(dim, dim));
        let gq = basis.gm.submatrix(0, 0, dim, dim);
        loop {
            let g = basis_u.transpose() * gq * &basis_u;
            let d = g.nrows();
            if d == 0 {
                break;
            }
            let g = Mat::<f64>::from_fn(d, d, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
            let eig = g
                .self_adjoint_eigen(Side::Lower)
                .map_err(|_| FeError::NoConvergence {
                    what: "Rayleigh-Ritz eigensolver",
                    detail: format!("dimension {d}"),
                })?;
            let top = (0..d).map(|i| eig.S()[i]).fold(0.0, f64::max);
            if !(top > 0.0) {
                break;
            }
            let split = 1e-6 * top;
            let (hi, lo): (Vec<usize>, Vec<usize>) = (0..d).partition(|&i| eig.S()[i] > split);
            for &i in &hi {
                thetas.push(eig.S()[i]);
                ycols.push(&basis_u * eig.U().subcols(i, 1));
            }
            if lo.is_empty() || thetas.len() >= self.count {
                break;
            }
            basis_u = &basis_u * Mat::<f64>::from_fn(d, lo.len(), |r, c| eig.U()[(r, lo[c])]);
        }
        Ok((thetas, ycols))
    }
}
