//! The real Schur decomposition `A = U T Uᵀ`: U orthogonal, T upper quasi-triangular with
//! 1 × 1 blocks for the real eigenvalues and standardised 2 × 2 blocks (equal diagonal,
//! off-diagonals of opposite sign) for the complex pairs.
//!
//! Algorithm: faer's blocked Householder reduction to upper Hessenberg form
//! (`hessenberg_in_place`, its reflectors accumulated into U), then the small-bulge
//! multishift Francis QR with aggressive early deflation of Braman, Byers and Mathias (LAPACK
//! xLAQR0; the code in [`francis`] is faer's, which keeps it crate-private). About 10 n³
//! flops for T alone and 25 n³ with U, most of them in matrix products; backward stable:
//! `‖A − U T Uᵀ‖_F ≤ c n ε ‖A‖_F` and `‖UᵀU − I‖_F ≤ c n ε`.
//!
//! Reference: K. Braman, R. Byers, R. Mathias, "The multishift QR algorithm. Parts I and
//! II", SIAM J. Matrix Anal. Appl. 23 (2002) 929–973; LAPACK Users' Guide §2.4.8.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::evd::hessenberg;
use faer::linalg::evd::SchurParams;
use faer::linalg::householder;
use faer::{Mat, MatRef};

use super::LinalgError;

/// A zeroed m × n matrix on the stack (faer's internal `stack_mat!`).
macro_rules! stack_mat {
    ($name:ident, $m:expr, $n:expr, $A:expr, $N:expr, $T:ty $(,)?) => {
        let mut __tmp = {
            #[repr(align(64))]
            struct __Col<T, const A: usize>([T; A]);
            struct __Mat<T, const A: usize, const N: usize>([__Col<T, A>; N]);
            core::mem::MaybeUninit::<__Mat<$T, $A, $N>>::uninit()
        };
        let __stack = faer::dyn_stack::MemStack::new_any(core::slice::from_mut(&mut __tmp));
        let mut $name = faer::linalg::temp_mat_zeroed::<$T, _, _>($m, $n, __stack).0;
        let mut $name = faer::mat::AsMatMut::as_mat_mut(&mut $name);
    };
    ($name:ident, $m:expr, $n:expr, $T:ty $(,)?) => {
        stack_mat!($name, $m, $n, $m, $n, $T)
    };
}

mod francis;

/// What the adapted Francis code names from faer's internal prelude, spelled with faer's
/// public paths.
mod prelude {
    pub use core::{assert, debug_assert};
    pub use faer::dyn_stack::MemStack;
    pub use faer::linalg;
    pub use faer::linalg::evd::SchurParams;
    pub use faer::linalg::temp_mat_uninit;
    pub use faer::mat::AsMatMut;
    pub use faer::prelude::*;
    pub use faer::traits::ext::*;
    pub use faer::traits::math_utils::*;
    pub use faer::traits::RealField;
    pub use faer::{unzip, zip as z, Accum, ColMut, Conj, MatMut, MatRef, Par};
}

/// Options of [`real_schur`].
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SchurOptions {
    /// Threads for the Hessenberg reduction and the QR sweeps' products (default one; see
    /// [`crate::threads`]).
    pub threads: crate::Threads,
}

/// A real Schur decomposition `A = U T Uᵀ` with its evidence.
#[derive(Clone, Debug)]
pub struct RealSchur {
    /// The orthogonal factor U.
    pub u: Mat<f64>,
    /// The upper quasi-triangular factor T (zero below its subdiagonal; a nonzero
    /// subdiagonal entry marks a 2 × 2 block).
    pub t: Mat<f64>,
    /// The eigenvalues, block by block down T's diagonal (a 2 × 2 block's pair `α ± iβ`).
    pub eigenvalues: Vec<faer::c64>,
    /// `‖A − U T Uᵀ‖_F / ‖A‖_F` (0 for A = 0), by faer's products on the data as given.
    pub relative_residual: f64,
    /// `‖UᵀU − I‖_F`.
    pub orthogonality: f64,
}

/// The real Schur form `A = U T Uᵀ` of a square matrix (see the module documentation for
/// the algorithm, its cost and accuracy), with its backward error and U's orthogonality
/// measured (two more products, about 6 n³ flops).
///
/// Errors: [`LinalgError::NotSquare`], [`LinalgError::NonFinite`] for a NaN/Inf entry,
/// [`LinalgError::NoConvergence`] when the QR iteration has not deflated every eigenvalue
/// after `30 · max(10, n)` sweeps (LAPACK's cap).
///
/// ```
/// use flexspace::linalg::{real_schur, SchurOptions};
/// let a = faer::mat![[0.0, 1.0], [-2.0, -3.0]];
/// let s = real_schur(a.as_ref(), &SchurOptions::default()).unwrap();
/// let mut re: Vec<f64> = s.eigenvalues.iter().map(|z| z.re).collect();
/// re.sort_by(f64::total_cmp);
/// assert!((re[0] + 2.0).abs() < 1e-14 && (re[1] + 1.0).abs() < 1e-14);
/// assert!(s.relative_residual < 1e-15);
/// ```
pub fn real_schur(a: MatRef<'_, f64>, options: &SchurOptions) -> Result<RealSchur, LinalgError> {
    let (u, t) = real_schur_of(a, options, "real Schur form")?;
    let n = a.nrows();
    let par = options.threads.par();
    let ut = super::mul(u.as_ref(), t.as_ref(), par);
    let mut r = a.to_owned();
    faer::linalg::matmul::matmul(
        r.as_mut(),
        faer::Accum::Add,
        ut.as_ref(),
        u.transpose(),
        -1.0,
        par,
    );
    let na = a.norm_l2();
    let relative_residual = if na == 0.0 { 0.0 } else { r.norm_l2() / na };
    let mut g = super::mul(u.transpose(), u.as_ref(), par);
    for i in 0..n {
        g[(i, i)] -= 1.0;
    }
    Ok(RealSchur {
        eigenvalues: block_eigenvalues(t.as_ref()),
        u,
        t,
        relative_residual,
        orthogonality: g.norm_l2(),
    })
}

/// The diagonal blocks of a quasi-triangular matrix: (start, size ∈ {1, 2}), a nonzero
/// subdiagonal entry marking a 2 × 2 block.
pub(crate) fn blocks(t: MatRef<'_, f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        let size = if i + 1 < n && t[(i + 1, i)] != 0.0 {
            2
        } else {
            1
        };
        out.push((i, size));
        i += size;
    }
    out
}

/// The eigenvalues of a quasi-triangular T, block by block (a complex pair `α + iβ` first).
pub(crate) fn block_eigenvalues(t: MatRef<'_, f64>) -> Vec<faer::c64> {
    let mut out = Vec::with_capacity(t.nrows());
    for (i, size) in blocks(t) {
        if size == 1 {
            out.push(faer::c64::new(t[(i, i)], 0.0));
            continue;
        }
        let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
        let mean = 0.5 * (a + d);
        let disc = 0.25 * (a - d) * (a - d) + b * c;
        if disc < 0.0 {
            let im = (-disc).sqrt();
            out.push(faer::c64::new(mean, im));
            out.push(faer::c64::new(mean, -im));
        } else {
            out.push(faer::c64::new(mean + disc.sqrt(), 0.0));
            out.push(faer::c64::new(mean - disc.sqrt(), 0.0));
        }
    }
    out
}

/// [`real_schur`] with `what` naming the operand in its errors.
pub(crate) fn real_schur_of(
    a: MatRef<'_, f64>,
    options: &SchurOptions,
    what: &'static str,
) -> Result<(Mat<f64>, Mat<f64>), LinalgError> {
    let par = options.threads.par();
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinalgError::NotSquare {
            what,
            nrows: n,
            ncols: a.ncols(),
        });
    }
    super::check_finite(a, what)?;
    let mut t = a.to_owned();
    let mut u = Mat::<f64>::identity(n, n);
    if n <= 1 {
        return Ok((u, t));
    }
    let params: SchurParams = faer::auto!(f64);
    hessenberg_in_place(&mut t, &mut u, par);
    let mut buf = MemBuffer::new(faer::linalg::evd::schur::multishift_qr_scratch::<f64>(
        n, n, true, true, par, params,
    ));
    let stack = MemStack::new(&mut buf);
    let mut w_re = faer::Col::<f64>::zeros(n);
    let mut w_im = faer::Col::<f64>::zeros(n);
    let (info, _, _) = francis::multishift_qr(
        true,
        t.as_mut(),
        Some(u.as_mut()),
        w_re.as_mut(),
        w_im.as_mut(),
        0,
        n,
        par,
        stack,
        params,
    );
    if info != 0 {
        return Err(LinalgError::NoConvergence { what, block: None });
    }
    // the iteration leaves rounding-level entries below the subdiagonal untouched
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
    super::finite_result(t.as_ref(), what)?;
    Ok((u, t))
}

/// The Hessenberg form `A = U H Uᵀ` (faer's blocked Householder reduction, its reflectors
/// accumulated into U): `t` holds A on entry and H on exit (zero below the subdiagonal), `u`
/// the identity on entry and U on exit. About (10/3 + 4/3) n³ flops.
pub(crate) fn hessenberg_in_place(t: &mut Mat<f64>, u: &mut Mat<f64>, par: faer::Par) {
    let n = t.nrows();
    if n <= 2 {
        return;
    }
    let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(n - 1, n - 1);
    let req = StackReq::any_of(&[
        hessenberg::hessenberg_in_place_scratch::<f64>(n, bs, par, Default::default()),
        householder::apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(
            n - 1,
            bs,
            n,
        ),
    ]);
    let mut buf = MemBuffer::new(req);
    let stack = MemStack::new(&mut buf);
    let mut reflectors = Mat::<f64>::zeros(bs, n - 1);
    hessenberg::hessenberg_in_place(
        t.as_mut(),
        reflectors.as_mut(),
        par,
        stack,
        Default::default(),
    );
    householder::apply_block_householder_sequence_on_the_right_in_place_with_conj(
        t.as_ref().submatrix(1, 0, n - 1, n - 1),
        reflectors.as_ref(),
        faer::Conj::No,
        u.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
        par,
        stack,
    );
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
}

/// Reorders a real Schur form `A = U T Uᵀ` in place so that the diagonal blocks (1 × 1, or
/// 2 × 2 for a complex pair, judged by the real part of their eigenvalues) with
/// `select(re)` come first, keeping `A = U T Uᵀ` (LAPACK's DTRSEN by adjacent swaps, DTREXC /
/// DLAEXC: each selected block is carried up past the unselected ones before it by orthogonal
/// swaps of neighbouring blocks, O(n²) per swap). Returns the order of the leading selected
/// part, or `None` when a swap splits or merges blocks so that the selection can no longer be
/// read off (the caller takes another route).
pub(crate) fn reorder_schur(
    t: &mut Mat<f64>,
    u: &mut Mat<f64>,
    select: impl Fn(f64) -> bool,
) -> Option<usize> {
    let n = t.nrows();
    let size_at = |t: &Mat<f64>, k: usize| {
        if k + 1 < n && t[(k + 1, k)] != 0.0 {
            2
        } else {
            1
        }
    };
    let re_at = |t: &Mat<f64>, k: usize, nb: usize| {
        if nb == 1 {
            t[(k, k)]
        } else {
            0.5 * (t[(k, k)] + t[(k + 1, k + 1)])
        }
    };
    let mut ks = 0;
    let mut k = 0;
    while k < n {
        let nb = size_at(t, k);
        if select(re_at(t, k, nb)) {
            // carry the block at k up to ks
            let mut pos = k;
            while pos > ks {
                let prev = if pos >= 2 && t[(pos - 1, pos - 2)] != 0.0 {
                    2
                } else {
                    1
                };
                francis::schur_swap(t.as_mut(), Some(u.as_mut()), pos - prev, prev, nb);
                pos -= prev;
                if size_at(t, pos) != nb {
                    return None;
                }
            }
            ks += nb;
        }
        k += nb;
    }
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
    Some(ks)
}
