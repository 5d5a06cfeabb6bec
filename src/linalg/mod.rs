//! Dense and block-structured linear algebra: numerical rank by SVD, eigenvalues by blocks,
//! characteristic polynomials, Sylvester, Lyapunov and Stein equations.
//!
//! Dense decompositions come from faer; this module adds validation (typed errors instead of
//! NaN), audit trails (singular values and tolerances returned) and the graph-theoretic block
//! decomposition of NASA CR-169360 Chapter II §III.

mod charpoly;
pub(crate) mod dd;
mod eig;
mod hessenberg_schur;
pub(crate) mod lyapunov;
mod rank;
mod real_schur;
mod sign_iteration;
mod stein;
pub(crate) mod svd;
mod sylvester;
mod sylvester_sign;
mod sym_inverse;
mod tiles;

pub use charpoly::{
    charpoly, leverrier, CharpolyMethod, CharpolyOptions, CharpolyOutcome, LeverrierOutcome,
    LEVERRIER_MAX_ORDER,
};
pub(crate) use eig::dense_eigenvalues_par;
pub use eig::{dense_eigenvalues, eigenvalues_by_blocks, BlockEigenOutcome, EigOptions};
pub(crate) use hessenberg_schur::complex_hessenberg_solve;
pub use lyapunov::{
    lyapunov, lyapunov_with, LyapunovMethod, LyapunovOptions, SIGN_ACCEPT, SIGN_MIN_ORDER,
};
pub use rank::{numerical_rank, RankOutcome, RankTolerance};
pub(crate) use real_schur::{block_eigenvalues, hessenberg_in_place, reorder_schur};
pub use real_schur::{real_schur, RealSchur, SchurOptions};
pub use stein::{stein, SteinOutcome, SteinRoute};
pub use svd::{SvdCheck, SvdRoute};
pub(crate) use sylvester::schur_of;
pub use sylvester::{
    sylvester, sylvester_with, MatrixEquationOutcome, MatrixEquationRoute, SylvesterMethod,
    SylvesterOptions,
};
pub(crate) use sym_inverse::SymmetricInverse;

/// Errors of the linear-algebra kernels.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinalgError {
    /// A square matrix was required.
    #[error("{what} must be square, but it is {nrows} x {ncols}")]
    NotSquare {
        /// Which operand.
        what: &'static str,
        /// Rows.
        nrows: usize,
        /// Columns.
        ncols: usize,
    },
    /// A NaN or infinite entry.
    #[error("{what}: entry ({row}, {col}) (0-based) is {value}: values must be finite")]
    NonFinite {
        /// Which operand.
        what: &'static str,
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// The value.
        value: f64,
    },
    /// An iterative decomposition did not converge.
    #[error("{what} did not converge{}", block.map(|b| format!(" (block {b})")).unwrap_or_default())]
    NoConvergence {
        /// Which decomposition.
        what: &'static str,
        /// The diagonal block, for block-wise computations.
        block: Option<usize>,
    },
    /// Two operands whose shapes do not fit.
    #[error("{what}: expected {expected}, found {found}")]
    ShapeMismatch {
        /// Which operand.
        what: &'static str,
        /// Expected shape.
        expected: String,
        /// Given shape.
        found: String,
    },
    /// A result exceeds the double range.
    #[error("{what} {index} overflows the double range")]
    Overflow {
        /// Which quantity.
        what: &'static str,
        /// Its index.
        index: usize,
    },
    /// A problem larger than the method accepts (its time or memory would not be reasonable).
    #[error("{what} accepts order up to {limit}, but the matrix has order {n}: {why}")]
    TooLarge {
        /// Which method.
        what: &'static str,
        /// The order given.
        n: usize,
        /// The largest accepted.
        limit: usize,
        /// Why, and what to use instead.
        why: &'static str,
    },
    /// A user-given tolerance is negative or not finite.
    #[error("{what} = {value} is invalid: it must be finite and >= 0")]
    BadTolerance {
        /// Which tolerance.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A singular problem (no unique solution).
    #[error("{what}")]
    Singular {
        /// What is singular, and why.
        what: &'static str,
    },
    /// An empty operand where a non-empty one is needed.
    #[error("{what} is empty (0 x 0): there is nothing to test")]
    Empty {
        /// Which operand.
        what: &'static str,
    },
    /// A structure-level failure (bad zero threshold, …).
    #[error(transparent)]
    Structure(#[from] crate::structure::StructureError),
}

/// The exponent `k` such that `2^k · max_abs` lies in `[0.5, 1)` (0 for zero or non-finite):
/// the equilibration applied before every faer SVD and eigenvalue call, by [`ldexp`].
///
/// Measured with faer 0.24: for a 6 × 6 matrix of rank 2 scaled by `10^e`, the SVD returns wrong
/// singular values for `e ≤ −163` (σ₁ off by a factor 1.8, σ₃/σ₁ = 3 · 10⁻¹⁵, so the rank reads 3)
/// and fails to converge for `e = 250`; after scaling by a power of two (exact: no rounding) it is
/// right over the whole double range. `proptests/linalg.rs` covers scales 10^±250.
pub(crate) fn pow2_exponent(max_abs: f64) -> i32 {
    if max_abs == 0.0 || !max_abs.is_finite() {
        return 0;
    }
    // exponent of max_abs in [0.5, 1) form, computed from the bits (exact, subnormals included)
    let bits = max_abs.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let e = if biased == 0 {
        // subnormal: value = mantissa · 2^-1074
        let mant = bits & ((1u64 << 52) - 1);
        -1074 + (64 - mant.leading_zeros() as i32)
    } else {
        biased - 1022
    };
    -e
}

/// `x · 2^k`, in two steps so that `2^k` itself never overflows or underflows.
pub(crate) fn ldexp(x: f64, k: i32) -> f64 {
    let h = k / 2;
    x * 2f64.powi(h) * 2f64.powi(k - h)
}

/// `a · 2^k`, entry by entry, with the factor computed once (`ldexp` per entry costs two `powi`
/// calls: measured 6 % of the whole single-input staircase at n = 80).
pub(crate) fn scaled_by_pow2(a: faer::MatRef<'_, f64>, k: i32) -> faer::Mat<f64> {
    let h = k / 2;
    let (f1, f2) = (2f64.powi(h), 2f64.powi(k - h));
    let mut out = faer::Mat::<f64>::zeros(a.nrows(), a.ncols());
    for j in 0..a.ncols() {
        let dst = out.col_as_slice_mut(j);
        let src = a.col(j);
        for (i, d) in dst.iter_mut().enumerate() {
            *d = src[i] * f1 * f2;
        }
    }
    out
}

/// The nonzero entries of a dense matrix as a compressed-column sparse matrix (the one sparse
/// type of the API; the other way is faer's `to_dense`). O(rows · cols).
pub fn sparse_from_dense(a: faer::MatRef<'_, f64>) -> faer::sparse::SparseColMat<usize, f64> {
    let mut col_ptr = Vec::with_capacity(a.ncols() + 1);
    let (mut rows, mut vals) = (Vec::new(), Vec::new());
    col_ptr.push(0);
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let v = a[(i, j)];
            if v != 0.0 {
                rows.push(i);
                vals.push(v);
            }
        }
        col_ptr.push(rows.len());
    }
    let symbolic =
        faer::sparse::SymbolicSparseColMat::new_checked(a.nrows(), a.ncols(), col_ptr, None, rows);
    faer::sparse::SparseColMat::new(symbolic, vals)
}

/// Serialises a matrix as row-major nested sequences, for `#[serde(serialize_with = …)]` on
/// outcome fields that hold a matrix (JSON output).
///
/// # Errors
/// The serializer's.
pub(crate) fn serialize_rows<S: serde::Serializer>(
    m: &faer::Mat<f64>,
    s: S,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(m.nrows()))?;
    for i in 0..m.nrows() {
        let row: Vec<f64> = (0..m.ncols()).map(|j| m[(i, j)]).collect();
        seq.serialize_element(&row)?;
    }
    seq.end()
}

/// Serialises complex numbers as `[re, im]` pairs, for `#[serde(serialize_with = …)]` (JSON
/// output).
///
/// # Errors
/// The serializer's.
pub(crate) fn serialize_pairs<S: serde::Serializer>(
    v: &[faer::c64],
    s: S,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for z in v {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

/// Serialises one complex number as an `[re, im]` pair.
///
/// # Errors
/// The serializer's.
pub(crate) fn serialize_pair<S: serde::Serializer>(z: &faer::c64, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[z.re, z.im], s)
}

/// `a · b · c` by faer's matmul at parallelism `par` (`(a · b) · c`).
pub(crate) fn mul3(
    a: faer::MatRef<'_, f64>,
    b: faer::MatRef<'_, f64>,
    c: faer::MatRef<'_, f64>,
    par: faer::Par,
) -> faer::Mat<f64> {
    mul(mul(a, b, par).as_ref(), c, par)
}

/// `a · b` by faer's matmul at parallelism `par`.
pub(crate) fn mul(
    a: faer::MatRef<'_, f64>,
    b: faer::MatRef<'_, f64>,
    par: faer::Par,
) -> faer::Mat<f64> {
    let mut c = faer::Mat::zeros(a.nrows(), b.ncols());
    faer::linalg::matmul::matmul(c.as_mut(), faer::Accum::Replace, a, b, 1.0, par);
    c
}

/// The least-squares solution of `a x = rhs` (a tall, full column rank) by faer's Householder
/// QR (no pivoting) at parallelism `par`: `a.ncols() × rhs.ncols()`.
pub(crate) fn lstsq(
    mut a: faer::Mat<f64>,
    mut rhs: faer::Mat<f64>,
    par: faer::Par,
) -> faer::Mat<f64> {
    use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
    use faer::linalg::qr::no_pivoting::{factor, solve};
    let (m, n, k) = (a.nrows(), a.ncols(), rhs.ncols());
    let bs = factor::recommended_block_size::<f64>(m, n);
    let mut coeff = faer::Mat::<f64>::zeros(bs, m.min(n));
    let mut mem = MemBuffer::new(StackReq::any_of(&[
        factor::qr_in_place_scratch::<f64>(m, n, bs, par, Default::default()),
        solve::solve_lstsq_in_place_scratch::<f64>(m, n, bs, k, par),
    ]));
    factor::qr_in_place(
        a.as_mut(),
        coeff.as_mut(),
        par,
        MemStack::new(&mut mem),
        Default::default(),
    );
    // the Householder basis (unit lower trapezoidal) and R apart, as faer's `Qr` keeps them
    let size = m.min(n);
    let r = faer::Mat::<f64>::from_fn(size, n, |i, j| if i <= j { a[(i, j)] } else { 0.0 });
    for j in 0..n {
        for i in 0..=j.min(m - 1) {
            a[(i, j)] = if i == j { 1.0 } else { 0.0 };
        }
    }
    solve::solve_lstsq_in_place_with_conj(
        a.as_ref(),
        coeff.as_ref(),
        r.as_ref(),
        faer::Conj::No,
        rhs.as_mut(),
        par,
        MemStack::new(&mut mem),
    );
    faer::Mat::from_fn(n, k, |i, j| rhs[(i, j)])
}

/// Largest absolute entry.
pub(crate) fn max_abs(a: faer::MatRef<'_, f64>) -> f64 {
    let mut m: f64 = 0.0;
    for j in 0..a.ncols() {
        for &v in a.col(j).iter() {
            m = m.max(v.abs());
        }
    }
    m
}

/// The first (i, j), i < j (column by column), with `|m_ij − m_ji| > tol`: where a matrix that
/// must be symmetric is not.
pub(crate) fn first_asymmetry(m: faer::MatRef<'_, f64>, tol: f64) -> Option<(usize, usize)> {
    tiles::first_pair(m, |a, b| (a - b).abs() > tol)
}

/// Refuses a computed result with a NaN/±Inf entry ([`LinalgError::Overflow`], naming the
/// first such column under `what`): a solution is returned finite or not at all.
pub(crate) fn finite_result(
    x: faer::MatRef<'_, f64>,
    what: &'static str,
) -> Result<(), LinalgError> {
    match (0..x.ncols()).find(|&j| x.col(j).iter().any(|v| !v.is_finite())) {
        Some(index) => Err(LinalgError::Overflow { what, index }),
        None => Ok(()),
    }
}

/// Rejects NaN/±Inf entries of a dense matrix, naming the first one.
pub(crate) fn check_finite(
    a: faer::MatRef<'_, f64>,
    what: &'static str,
) -> Result<(), LinalgError> {
    for j in 0..a.ncols() {
        for (i, &v) in a.col(j).iter().enumerate() {
            if !v.is_finite() {
                return Err(LinalgError::NonFinite {
                    what,
                    row: i,
                    col: j,
                    value: v,
                });
            }
        }
    }
    Ok(())
}
