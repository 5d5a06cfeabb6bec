//! The lowest modes of `Kφ = λMφ` (λ = ω²): a sparse shift-invert block Krylov solver with
//! explicit Rayleigh–Ritz, and a dense solver (faer) as its oracle for small models.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::SparseColMat;
use faer::{Accum, Mat, MatRef, Par, Side};
use serde::Serialize;

use super::FeError;

/// Largest number of values of the Krylov basis of [`lowest_modes`] (2²⁸: 2 GiB for the basis,
/// as much again for its image): a request beyond it is refused before anything is allocated.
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
    /// A mode has converged when `‖Kφ − λMφ‖ ≤ tol · |λ| ‖Mφ‖ + 64 √n ε ‖K‖₁ ‖φ‖` — relative
    /// to the eigenvalue, down to the rounding floor of the residual itself. Default 10⁻⁹.
    pub tol: f64,
    /// Largest Krylov dimension before giving up; `None` means `min(n, max(20 · count, 400))`.
    pub max_dim: Option<usize>,
    /// Models with at most this many dof are solved densely. Default 300.
    pub dense_below: usize,
    /// Seed of the random start block.
    pub seed: u64,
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
    (0..phi.ncols())
        .map(|c| {
            let (mut r2, mut p2, mut m2) = (0.0, 0.0, 0.0);
            for i in 0..phi.nrows() {
                let r = kphi[(i, c)] - lam[c] * mphi[(i, c)];
                r2 += r * r;
                p2 += phi[(i, c)] * phi[(i, c)];
                m2 += mphi[(i, c)] * mphi[(i, c)];
            }
            [r2.sqrt(), p2.sqrt(), m2.sqrt()]
        })
        .collect()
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
    let (n, nc) = (phi.nrows(), phi.ncols());
    let mut lam = Vec::with_capacity(nc);
    for c in 0..nc {
        let (mut pk, mut pm) = (0.0, 0.0);
        for i in 0..n {
            pk += phi[(i, c)] * kphi[(i, c)];
            pm += phi[(i, c)] * mphi[(i, c)];
        }
        let inv = 1.0 / pm.max(f64::MIN_POSITIVE).sqrt();
        for i in 0..n {
            phi[(i, c)] *= inv;
            mphi[(i, c)] *= inv;
            kphi[(i, c)] *= inv;
        }
        lam.push(if pm > 0.0 { pk / pm } else { fallback(c) });
    }
    let mut ord: Vec<usize> = (0..nc).collect();
    ord.sort_by(|&x, &y| lam[x].total_cmp(&lam[y]));
    let pick = |a: &Mat<f64>| Mat::<f64>::from_fn(n, nc, |i, c| a[(i, ord[c])]);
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
/// lumped masses without rotary inertia).
///
/// # Algorithm
/// Models up to `dense_below` dof: [`dense_shift_invert`] (σ as below, one pass). Larger ones:
/// a block Krylov space of the
/// shift-invert operator `(K − σM)⁻¹M` (faer's sparse Cholesky of `A = K − σM`, factored
/// once), started from the operator on a random block, each new block orthonormalised in the
/// A-inner product — in which the operator is self-adjoint and which, unlike the M-inner
/// product, stays definite when M is singular — against all previous ones twice (classical
/// Gram–Schmidt, then once more: full reorthogonalisation), and every few blocks a
/// Rayleigh–Ritz step (the eigenvalues θ of QᵀMQ give λ = σ + 1/θ), whose lowest `count` Ritz
/// pairs are accepted when their explicit residuals meet `tol`
/// relative to the eigenvalue (see [`ModeOptions::tol`]).
/// Blocks of b vectors resolve eigenvalues of multiplicity up to b (the rigid-body modes).
/// Cost: one sparse factorisation, then per block b triangular solves and O(n · dim · b) for
/// the orthogonalisation; memory n · dim.
///
/// # Numerical behaviour
/// The Ritz values come from the projected pencil (QᵀKQ, QᵀMQ), not from the recurrence, so
/// their accuracy is limited by the residual, not by the factorisation's rounding (which only
/// slows convergence); residuals are returned. Rigid-body modes come out as λ of order
/// `ε‖K‖/‖M‖` of either sign. The automatic shift σ = −10⁻⁸ tr K/tr M is
/// far below the first elastic eigenvalue for meshes of up to ~10⁴ elements per member; a
/// finer mesh converges more slowly (pass a shift).
///
/// # Errors
/// [`FeError::Request`] (count 0 or more than the dof with mass, a Krylov basis beyond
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
        Some(s) if s.is_finite() => krylov(k, m, count, s, opts),
        Some(s) => Err(FeError::Request {
            what: "shift",
            why: format!("{s} is not finite"),
        }),
        None => {
            // Never σ = 0: a free-free K is singular, yet its Cholesky factorisation may
            // "succeed" on rounding-level pivots and return a useless factor. A first pass with
            // σ₀ = −10⁻⁸ tr K/tr M to 10⁻⁶ (for the lowest 6 + block modes) finds the spectrum's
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
            loose.tol = opts.tol.max(1e-6);
            if loose.tol <= opts.tol {
                return krylov(k, m, count, s0, &loose);
            }
            // the first pass only has to find the first elastic eigenvalue: the rigid-body
            // modes plus a block are enough
            let probe = count.min(6 + opts.block);
            let first = krylov(k, m, probe, s0, &loose)?;
            let top = first
                .eigenvalues
                .iter()
                .fold(0.0_f64, |a, l| a.max(l.abs()));
            let s1 = first
                .eigenvalues
                .iter()
                .find(|&&l| l > 1e-8 * top)
                .map_or(s0, |&l| (-0.5 * l).min(s0));
            krylov(k, m, count, s1, opts)
        }
    }
}

/// `K − σM` and its sparse Cholesky factor.
type Shifted = (
    SparseColMat<usize, f64>,
    faer::sparse::linalg::solvers::Llt<usize, f64>,
);

/// The block shift-invert iteration at the shift `sigma` (see [`lowest_modes`]).
fn krylov(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    count: usize,
    sigma: f64,
    opts: &ModeOptions,
) -> Result<ModesOutcome, FeError> {
    let n = k.nrows();
    let (amat, llt) = factor_shifted(k, m, sigma)?;
    let op = |x: MatRef<'_, f64>| -> Mat<f64> {
        let mut y = spmul(n, m, x);
        llt.solve_in_place(y.as_mut());
        y
    };
    let b = opts.block.min(n);
    let max_dim = opts
        .max_dim
        .unwrap_or_else(|| (20 * count).max(400))
        .min(n)
        .max(count.min(n));
    // Q and AQ hold n × max_dim values each, refused before they are allocated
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
    // amplified into the basis. AQ is kept beside Q.
    let mut q = Mat::<f64>::zeros(n, 0);
    let mut aq = Mat::<f64>::zeros(n, 0);
    let mut block = op(Mat::<f64>::from_fn(n, b, |_, _| rng.next()).as_ref());
    let (nk, nmn) = (norm1(k), norm1(m));
    let ritz = Ritz {
        m,
        count,
        sigma,
        tol: opts.tol,
        nk,
        nmn,
        floor: 64.0 * (n as f64).sqrt() * f64::EPSILON * nk,
    };
    let mut worst = f64::INFINITY;
    let mut check_every = 1usize;
    let mut blocks_added = 0usize;
    // after a block that adds nothing, one fresh random block is tried before the space is
    // declared invariant (a block can cancel numerically without the space being invariant)
    let mut last_was_fresh = false;
    let mut invariant_found = false;
    loop {
        let newq = a_orthonormalise(n, &amat, &q, &aq, &block);
        let added = newq.len();
        if added > 0 {
            append_columns(n, &mut q, &mut aq, &newq);
            blocks_added += 1;
        }
        let dim = q.ncols();
        invariant_found = invariant_found || (added == 0 && last_was_fresh) || dim >= n;
        let exhausted = invariant_found || dim >= max_dim;
        if (added > 0 && dim >= count + b && blocks_added.is_multiple_of(check_every)) || exhausted
        {
            let (w, converged) = ritz.check(&q, &aq, invariant_found)?;
            worst = w;
            if let Some(out) = converged {
                return Ok(out);
            }
            // check less often as the space grows (Rayleigh–Ritz costs O(n dim²))
            check_every = (dim / (4 * b)).max(1);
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
        let d = q.ncols();
        if added == 0 {
            block = op(Mat::<f64>::from_fn(n, b, |_, _| rng.next()).as_ref());
            last_was_fresh = true;
        } else {
            block = op(q.subcols(d - added, added));
            last_was_fresh = false;
        }
    }
}

/// `K − σM` as a sparse matrix (K itself for σ = 0).
fn shifted_matrix(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    sigma: f64,
) -> Result<SparseColMat<usize, f64>, FeError> {
    let n = k.nrows();
    if sigma == 0.0 {
        return Ok(k.clone());
    }
    let mut t: Vec<faer::sparse::Triplet<usize, usize, f64>> = Vec::new();
    for (mat, sc) in [(k, 1.0), (m, -sigma)] {
        let rows = mat.as_ref().symbolic().row_idx();
        let vals = mat.as_ref().val();
        for j in 0..n {
            for p in mat.as_ref().col_range(j) {
                t.push(faer::sparse::Triplet::new(rows[p], j, sc * vals[p]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &t).map_err(|e| FeError::Request {
        what: "K - sigma M",
        why: format!("{e:?}"),
    })
}

/// `K − σM` and its sparse Cholesky factor; an indefinite `K − σM` is an error.
fn factor_shifted(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    sigma: f64,
) -> Result<Shifted, FeError> {
    let a = shifted_matrix(k, m, sigma)?;
    let llt = a
        .sp_cholesky(Side::Lower)
        .map_err(|e| FeError::NotPositiveDefinite {
            what: format!("K - sigma M with sigma = {sigma:e}"),
            why: format!("{e:?}"),
        })?;
    Ok((a, llt))
}

/// The product `a x` of a sparse n × n matrix and a dense block.
fn spmul(n: usize, a: &SparseColMat<usize, f64>, x: MatRef<'_, f64>) -> Mat<f64> {
    let mut y = Mat::<f64>::zeros(n, x.ncols());
    sparse_dense_matmul(y.as_mut(), Accum::Replace, a.as_ref(), x, 1.0, Par::Seq);
    y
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

/// The columns of `block` A-orthonormalised against Q and each other, as `(v, Av)` pairs;
/// columns that are rounding noise after the projection are dropped.
fn a_orthonormalise(
    n: usize,
    amat: &SparseColMat<usize, f64>,
    q: &Mat<f64>,
    aq: &Mat<f64>,
    block: &Mat<f64>,
) -> Vec<(Mat<f64>, Mat<f64>)> {
    // A-orthonormalise the block column by column: classical Gram–Schmidt against Q and the
    // columns kept so far, twice (faer products), A v formed afresh after each pass
    let mut newq: Vec<(Mat<f64>, Mat<f64>)> = Vec::new();
    for c in 0..block.ncols() {
        let mut v = block.subcols(c, 1).to_owned();
        let mut av = spmul(n, amat, v.as_ref());
        let norm0 = (v.transpose() * &av)[(0, 0)].max(0.0).sqrt();
        for _pass in 0..2 {
            if q.ncols() > 0 {
                let h = aq.transpose() * &v;
                v -= q * &h;
            }
            for (qp, aqp) in &newq {
                let h = (aqp.transpose() * &v)[(0, 0)];
                v -= qp * faer::Scale(h);
            }
            av = spmul(n, amat, v.as_ref());
        }
        let nv = (v.transpose() * &av)[(0, 0)].max(0.0).sqrt();
        // below 1e-10 of its length a remainder is rounding noise
        if nv > 1e-10 * norm0 && nv > 0.0 {
            let inv = faer::Scale(1.0 / nv);
            newq.push((&v * inv, &av * inv));
        }
    }
    newq
}

/// Appends the new columns `(v, Av)` to Q and AQ.
fn append_columns(n: usize, q: &mut Mat<f64>, aq: &mut Mat<f64>, newq: &[(Mat<f64>, Mat<f64>)]) {
    let added = newq.len();
    let d0 = q.ncols();
    let mut q2 = Mat::<f64>::zeros(n, d0 + added);
    let mut aq2 = Mat::<f64>::zeros(n, d0 + added);
    q2.subcols_mut(0, d0).copy_from(&*q);
    aq2.subcols_mut(0, d0).copy_from(&*aq);
    for (t, (qv, av)) in newq.iter().enumerate() {
        q2.col_mut(d0 + t).copy_from(qv.col(0));
        aq2.col_mut(d0 + t).copy_from(av.col(0));
    }
    *q = q2;
    *aq = aq2;
}

/// What the Rayleigh–Ritz check needs besides the basis: M, the request, the shift and the
/// acceptance bound's norms and rounding floor.
struct Ritz<'a> {
    m: &'a SparseColMat<usize, f64>,
    count: usize,
    sigma: f64,
    tol: f64,
    nk: f64,
    nmn: f64,
    floor: f64,
}

impl Ritz<'_> {
    /// Rayleigh–Ritz on the basis Q: the worst residual relative to the acceptance bound, and
    /// the modes when the `count` lowest are accepted.
    fn check(
        &self,
        q: &Mat<f64>,
        aq: &Mat<f64>,
        invariant_found: bool,
    ) -> Result<(f64, Option<ModesOutcome>), FeError> {
        let (count, sigma) = (self.count, self.sigma);
        let dim = q.ncols();
        // Rayleigh–Ritz: with QᵀAQ = I, the Ritz values of the operator are the eigenvalues
        // θ of QᵀMQ, and λ = σ + 1/θ
        let mq = spmul(q.nrows(), self.m, q.as_ref());
        let (thetas, ycols) = self.levels(q, aq, &mq)?;
        // largest θ first (smallest λ)
        let mut idx: Vec<usize> = (0..thetas.len()).collect();
        idx.sort_by(|&x, &y| thetas[y].total_cmp(&thetas[x]));
        let take = count.min(idx.len());
        let theta: Vec<f64> = idx[..take].iter().map(|&i| thetas[i]).collect();
        let y = Mat::<f64>::from_fn(dim, take, |r, c| ycols[idx[c]][(r, 0)]);
        // φ = Q y, Kφ = Aφ + σMφ; the eigenvalues of QᵀMQ are accurate to ε/|σ| absolute
        // (the rigid modes' θ = 1/|σ| dominate), so each λ is the Rayleigh quotient
        // φᵀKφ/φᵀMφ — accurate to the square of the vector's error — and φ is
        // M-normalised explicitly
        let phi = q * &y;
        let mphi = &mq * &y;
        let kphi = aq * &y + &mphi * faer::Scale(sigma);
        let (lam, phi, kphi, mphi) = rayleigh_sorted(phi, kphi, mphi, |c| sigma + 1.0 / theta[c]);
        let norms = residual_norms(kphi.as_ref(), mphi.as_ref(), phi.as_ref(), &lam);
        let res: Vec<f64> = norms
            .iter()
            .zip(&lam)
            .map(|(&r, &l)| relative_residual(r, l, self.nk, self.nmn))
            .collect();
        // relative to the eigenvalue, down to the rounding floor of the residual
        let worst = norms
            .iter()
            .zip(&lam)
            .map(|(&[r, p, mp], &l)| {
                r / (self.tol * l.abs() * mp + self.floor * p).max(f64::MIN_POSITIVE)
            })
            .fold(0.0, f64::max);
        // an invariant subspace (or the whole space) makes the Ritz pairs exact up to the
        // rounding of the factorisation: accepted within 10³ of the bound
        if take == count && (worst <= 1.0 || (invariant_found && worst <= 1e3)) {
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
    fn levels(
        &self,
        q: &Mat<f64>,
        aq: &Mat<f64>,
        mq: &Mat<f64>,
    ) -> Result<(Vec<f64>, Vec<Mat<f64>>), FeError> {
        let dim = q.ncols();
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
        let h = q.transpose() * aq;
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
        // QᵀMQ once (O(n dim²)); each level is then O(dim³)
        let gq = q.transpose() * mq;
        loop {
            let g = basis_u.transpose() * &gq * &basis_u;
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
