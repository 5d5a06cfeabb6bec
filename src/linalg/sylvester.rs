//! The Sylvester equation `AX + XB = C` by Bartels–Stewart (the linear matrix equations of
//! NASA CR-169360 Chapter II §IV's regulator design), and the real Schur form and
//! quasi-triangular solve the Lyapunov solver shares.

use faer::{Mat, MatRef, Par};
use nalgebra::DMatrix;
use serde::Serialize;

use super::{
    check_finite, finite_result, max_abs, mul3, pow2_exponent, scaled_by_pow2, LinalgError,
};

/// How a Sylvester or Lyapunov equation was solved.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum MatrixEquationRoute {
    /// Bartels–Stewart on the real Schur forms.
    BartelsStewart {
        /// The smallest pivot met in the quasi-triangular solve, relative to `‖S‖_F + ‖T‖_F`:
        /// an (optimistic) indicator of `sep(A, −B)`; near ε the solution is ill-conditioned.
        min_pivot: f64,
    },
    /// The Hessenberg–Schur method (Sylvester equations whose larger matrix has order at most
    /// 300): the larger of A and B in Hessenberg form, the other in real Schur form.
    HessenbergSchur {
        /// The smallest pivot of the Hessenberg column solves, relative to `‖H‖_F + ‖T‖_F`:
        /// the same indicator as Bartels–Stewart's.
        min_pivot: f64,
    },
    /// The matrix sign function (Lyapunov equations with a stable A, Sylvester equations with
    /// A and B both stable or both anti-stable).
    Sign {
        /// Newton steps of the sign iteration.
        iterations: usize,
    },
}

/// The solution of a matrix equation and the evidence that it is one.
#[derive(Clone, Debug)]
pub struct MatrixEquationOutcome {
    /// The solution X.
    pub x: Mat<f64>,
    /// `‖residual‖_F / (‖A‖_F‖X‖_F + ‖X‖_F‖B‖_F + ‖C‖_F)`, the residual by the equation's
    /// definition, computed from the data as given (not from the Schur forms).
    pub relative_residual: f64,
    /// The route taken, with its own evidence.
    pub route: MatrixEquationRoute,
}

impl MatrixEquationOutcome {
    /// The outcome of a route's answer, refused when X has a NaN/±Inf entry
    /// ([`LinalgError::Overflow`] naming the first such column under `what`).
    pub(super) fn finished(
        x: Mat<f64>,
        relative_residual: f64,
        route: MatrixEquationRoute,
        what: &'static str,
    ) -> Result<Self, LinalgError> {
        finite_result(x.as_ref(), what)?;
        Ok(MatrixEquationOutcome {
            x,
            relative_residual,
            route,
        })
    }

    /// The Bartels–Stewart solve's smallest relative pivot (see
    /// [`MatrixEquationRoute::BartelsStewart`]), `None` on the sign route.
    pub fn min_pivot(&self) -> Option<f64> {
        match self.route {
            MatrixEquationRoute::BartelsStewart { min_pivot }
            | MatrixEquationRoute::HessenbergSchur { min_pivot } => Some(min_pivot),
            MatrixEquationRoute::Sign { .. } => None,
        }
    }
}

/// Real Schur form `A = Q S Qᵀ` by [`super::real_schur`] (blocked Hessenberg reduction and
/// multishift QR), with nalgebra's unblocked Francis iteration, then [`schur_fallback`], as
/// the fallbacks should it not converge; subdiagonal entries below
/// `ε (|s_ii| + |s_{i+1,i+1}|)` are set to zero so that the 1 × 1 / 2 × 2 block structure is
/// unambiguous.
pub(crate) fn schur_of(
    a: MatRef<'_, f64>,
    what: &'static str,
) -> Result<(Mat<f64>, Mat<f64>), LinalgError> {
    let n = a.nrows();
    let (q, mut t) =
        match super::real_schur::real_schur_of(a, &super::SchurOptions::default(), what) {
            Ok(ut) => ut,
            Err(LinalgError::NoConvergence { .. }) => {
                let ad = DMatrix::from_fn(n, n, |i, j| a[(i, j)]);
                let (q, t) = match nalgebra::linalg::Schur::try_new(
                    ad.clone(),
                    f64::EPSILON,
                    100 * n.max(10),
                ) {
                    Some(s) => s.unpack(),
                    None => schur_fallback(ad)
                        .ok_or(LinalgError::NoConvergence { what, block: None })?,
                };
                (
                    Mat::from_fn(n, n, |i, j| q[(i, j)]),
                    Mat::from_fn(n, n, |i, j| t[(i, j)]),
                )
            }
            Err(e) => return Err(e),
        };
    for i in 0..n.saturating_sub(1) {
        if t[(i + 1, i)].abs() <= f64::EPSILON * (t[(i, i)].abs() + t[(i + 1, i + 1)].abs()) {
            t[(i + 1, i)] = 0.0;
        }
    }
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
    Ok((q, t))
}

/// When nalgebra's Francis iteration stalls (seen on symmetric matrices with clustered
/// eigenvalues, e.g. the closed loops of the circulant CAREX example): a symmetric matrix gets
/// its eigendecomposition (a real Schur form with T diagonal), any other matrix one retry after
/// an orthogonal similarity by a fixed Householder reflector, which breaks the exact structure
/// the shifts stalled on.
fn schur_fallback(a: DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    let scale = a.amax();
    let symmetric = (0..n)
        .all(|j| (0..j).all(|i| (a[(i, j)] - a[(j, i)]).abs() <= 100.0 * f64::EPSILON * scale));
    if symmetric {
        let s = (&a + a.transpose()) * 0.5;
        let e = nalgebra::linalg::SymmetricEigen::try_new(s, f64::EPSILON, 100 * n.max(10))?;
        let t = DMatrix::from_diagonal(&e.eigenvalues);
        return Some((e.eigenvectors, t));
    }
    // H = I − 2vvᵀ/vᵀv with a fixed, generic v
    let v = DMatrix::from_fn(n, 1, |i, _| {
        1.0 + 0.618_033_988_749_895 * (i as f64 + 1.0).sqrt()
    });
    let h = DMatrix::identity(n, n) - (&v * v.transpose()) * (2.0 / v.norm_squared());
    let b = &h * &a * &h;
    let (q, t) = nalgebra::linalg::Schur::try_new(b, f64::EPSILON, 1000 * n.max(10))?.unpack();
    Some((h * q, t))
}

/// Solves the ≤ 4 × 4 system `M z = r` by Gaussian elimination with complete pivoting;
/// returns the smallest pivot's magnitude, or `None` when a pivot is exactly zero.
// index loops: the elimination reads as the textbook algorithm it is
#[allow(clippy::needless_range_loop)]
fn small_solve(m: &mut [[f64; 4]; 4], r: &mut [f64; 4], k: usize) -> Option<f64> {
    let mut perm: [usize; 4] = [0, 1, 2, 3];
    let mut min_piv = f64::INFINITY;
    for c in 0..k {
        // complete pivoting over the trailing block
        let (mut pi, mut pj, mut best) = (c, c, -1.0);
        for i in c..k {
            for j in c..k {
                if m[i][j].abs() > best {
                    best = m[i][j].abs();
                    pi = i;
                    pj = j;
                }
            }
        }
        if best == 0.0 {
            return None;
        }
        m.swap(c, pi);
        r.swap(c, pi);
        for row in m.iter_mut() {
            row.swap(c, pj);
        }
        perm.swap(c, pj);
        min_piv = min_piv.min(best);
        for i in c + 1..k {
            let f = m[i][c] / m[c][c];
            for j in c..k {
                m[i][j] -= f * m[c][j];
            }
            r[i] -= f * r[c];
        }
    }
    let mut z = [0.0; 4];
    for c in (0..k).rev() {
        let mut s = r[c];
        for j in c + 1..k {
            s -= m[c][j] * z[j];
        }
        z[c] = s / m[c][c];
    }
    for c in 0..k {
        r[perm[c]] = z[c];
    }
    Some(min_piv)
}

/// Solves `S Y + Y T = F` for upper quasi-triangular S (m × m) and T (n × n), in place in F.
/// Returns the smallest pivot, or an error when `S` and `−T` share an eigenvalue exactly.
///
/// Recursive blocking (Jonsson and Kågström, ACM TOMS 28, 2002): the larger of S and T is
/// split at a block boundary near its middle, one half solved, its contribution subtracted from
/// the other half's right-hand side by one matrix product, the other half solved; below order
/// [`QTS_BASE`] the blocks are solved one by one. (m²n + mn²) flops, most in the products.
pub(super) fn quasi_triangular_sylvester(
    s: &Mat<f64>,
    t: &Mat<f64>,
    f: &mut Mat<f64>,
) -> Result<f64, LinalgError> {
    qts_recursive(s.as_ref(), t.as_ref(), f.as_mut())
}

/// Order below which [`quasi_triangular_sylvester`] solves block by block.
const QTS_BASE: usize = 48;

/// A block boundary of the quasi-triangular `q` near its middle (never inside a 2 × 2 block).
fn middle_boundary(q: MatRef<'_, f64>) -> usize {
    let k = q.nrows() / 2;
    if k > 0 && q[(k, k - 1)] != 0.0 {
        k + 1
    } else {
        k
    }
}

fn qts_recursive(
    s: MatRef<'_, f64>,
    t: MatRef<'_, f64>,
    f: faer::MatMut<'_, f64>,
) -> Result<f64, LinalgError> {
    let (m, n) = (s.nrows(), t.nrows());
    if m <= QTS_BASE && n <= QTS_BASE {
        return qts_blocks(s, t, f);
    }
    let matmul = |dst: faer::MatMut<'_, f64>, a: MatRef<'_, f64>, b: MatRef<'_, f64>| {
        faer::linalg::matmul::matmul(dst, faer::Accum::Add, a, b, -1.0, Par::Seq)
    };
    if m >= n {
        // [[S11, S12], [0, S22]]: S22 Y2 + Y2 T = F2, then S11 Y1 + Y1 T = F1 − S12 Y2
        let k = middle_boundary(s);
        let (mut f1, mut f2) = f.split_at_row_mut(k);
        let p2 = qts_recursive(s.submatrix(k, k, m - k, m - k), t, f2.as_mut())?;
        matmul(f1.as_mut(), s.submatrix(0, k, k, m - k), f2.as_ref());
        let p1 = qts_recursive(s.submatrix(0, 0, k, k), t, f1)?;
        Ok(p1.min(p2))
    } else {
        // [[T11, T12], [0, T22]]: S Y1 + Y1 T11 = F1, then S Y2 + Y2 T22 = F2 − Y1 T12
        let k = middle_boundary(t);
        let (mut f1, mut f2) = f.split_at_col_mut(k);
        let p1 = qts_recursive(s, t.submatrix(0, 0, k, k), f1.as_mut())?;
        matmul(f2.as_mut(), f1.as_ref(), t.submatrix(0, k, k, n - k));
        let p2 = qts_recursive(s, t.submatrix(k, k, n - k, n - k), f2)?;
        Ok(p1.min(p2))
    }
}

/// The base case of [`quasi_triangular_sylvester`]: column block by column block of T, first
/// `F_J −= Y_{<J} T_{<J,J}`, then the blocks of S from the bottom, each a ≤ 4 × 4 system whose
/// solution is subtracted from the rows above it along S's columns.
fn qts_blocks(
    s: MatRef<'_, f64>,
    t: MatRef<'_, f64>,
    mut f: faer::MatMut<'_, f64>,
) -> Result<f64, LinalgError> {
    let (sb, tb) = (super::real_schur::blocks(s), super::real_schur::blocks(t));
    let mut min_piv = f64::INFINITY;
    for &(j0, q) in &tb {
        for jj in j0..j0 + q {
            for k in 0..j0 {
                let tkj = t[(k, jj)];
                if tkj != 0.0 {
                    for i in 0..s.nrows() {
                        let v = f[(i, k)];
                        f[(i, jj)] -= v * tkj;
                    }
                }
            }
        }
        for &(i0, p) in sb.iter().rev() {
            let mut r = [0.0; 4];
            for jj in 0..q {
                for ii in 0..p {
                    r[jj * p + ii] = f[(i0 + ii, j0 + jj)];
                }
            }
            // (I_q ⊗ S_II + T_JJᵀ ⊗ I_p) vec(Y_IJ) = vec(rhs), column-major vec
            let mut m = [[0.0; 4]; 4];
            for jj in 0..q {
                for ii in 0..p {
                    let row = jj * p + ii;
                    for kk in 0..p {
                        m[row][jj * p + kk] += s[(i0 + ii, i0 + kk)];
                    }
                    for ll in 0..q {
                        m[row][ll * p + ii] += t[(j0 + ll, j0 + jj)];
                    }
                }
            }
            let piv = small_solve(&mut m, &mut r, p * q).ok_or(LinalgError::Singular {
                what: "Sylvester equation: A and -B share an eigenvalue",
            })?;
            min_piv = min_piv.min(piv);
            for jj in 0..q {
                for ii in 0..p {
                    let y = r[jj * p + ii];
                    f[(i0 + ii, j0 + jj)] = y;
                    // rows above: F_{<I, j} −= S_{<I, i} y
                    for l in 0..i0 {
                        f[(l, j0 + jj)] -= s[(l, i0 + ii)] * y;
                    }
                }
            }
        }
    }
    Ok(min_piv)
}

/// Solves the Sylvester equation `AX + XB = C` (A m × m, B n × n, C m × n) by
/// [`SylvesterMethod::Auto`]; see [`sylvester_with`].
pub fn sylvester(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<MatrixEquationOutcome, LinalgError> {
    sylvester_with(a, b, c, &SylvesterOptions::default())
}

/// How to solve a Sylvester equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SylvesterMethod {
    /// The sign function from order [`super::SIGN_MIN_ORDER`] (the larger of m and n) when A
    /// and B are both stable or both anti-stable and its answer's relative residual is at most
    /// [`super::SIGN_ACCEPT`]; else the Schur routes. The sign iteration declines after at most
    /// two steps when the mean real part of its iterates' eigenvalues (their trace over the
    /// order) shows a mixed spectrum; a spectrum with only a few eigenvalues on the other side
    /// is found at convergence.
    #[default]
    Auto,
    /// The Schur routes only: Hessenberg–Schur up to order 300, Bartels–Stewart beyond.
    BartelsStewart,
    /// The sign function only (A and B both stable or both anti-stable).
    Sign,
}

/// Options of [`sylvester_with`].
#[derive(Clone, Debug, PartialEq, Default)]
#[non_exhaustive]
pub struct SylvesterOptions {
    /// The route.
    pub method: SylvesterMethod,
    /// Threads for the sign route's inverses and products (default one; see
    /// [`crate::threads`]). Bartels–Stewart runs on one.
    pub threads: crate::Threads,
}

impl SylvesterOptions {
    /// Options with the given method.
    pub fn with_method(method: SylvesterMethod) -> Self {
        SylvesterOptions {
            method,
            ..Default::default()
        }
    }
}

/// Solves the Sylvester equation `AX + XB = C` (A m × m, B n × n, C m × n).
///
/// # Algorithm
/// The data are first scaled by one exact power of two (A, B, C alike: the equation is
/// homogeneous), then solved by one of three routes:
/// * **Sign function** (`sylvester_sign.rs`): Newton's iteration for
///   `sign([[A, −C], [0, −B]])` on the blocks, with determinant scaling; about
///   2m³ + 2n³ + 2m²n + 2mn² flops a step at matrix-multiply rate, 5–8 steps for well-separated
///   spectra, then one residual (2m²n + 2mn²). Its accuracy degrades with the non-normality of
///   A and B, so its answer is checked by the residual.
/// * **Hessenberg–Schur** (`hessenberg_schur.rs`, when the larger of m and n is at most 300):
///   the larger of A and B in Hessenberg form, the other in real Schur form, then one
///   Hessenberg system per column of the Schur form — real for a 1 × 1 block, complex for a
///   2 × 2 block brought to `[[α, β], [−β, α]]` by a rotation and a column scaling. Saves one
///   Schur reduction; its column solves run at memory rate (O(m²) each), which is why it stops
///   at order 300 (measured crossover between 200 and 400).
/// * **Bartels–Stewart**: real Schur forms `A = U S Uᵀ`, `B = V T Vᵀ` ([`super::real_schur`]),
///   `F = Uᵀ C V`, then `S Y + Y T = F` by recursive blocking (Jonsson–Kågström: split the
///   larger of S and T at a block boundary, solve one half, update the other by a product),
///   each 1 × 1 / 2 × 2 block pair at the leaves a Kronecker system of order ≤ 4 solved by
///   complete pivoting; `X = U Y Vᵀ`. About 25(m³ + n³) flops for the Schur forms and
///   m²n + mn² for the solve, most at matrix-multiply rate. Any A, B with no eigenvalue pair
///   `λᵢ(A) + μⱼ(B) = 0`.
///
/// # Numerical behaviour
/// Bartels–Stewart is backward stable in the Schur forms; the forward error is bounded by about
/// `ε ‖C‖ / sep(A, −B)`, where `sep` can be far below the smallest `|λ_i(A) + μ_j(B)|` for
/// non-normal data. The relative residual (by the definition, from the data as given) is
/// returned with the route: the sign route's steps, or Bartels–Stewart's smallest pivot (a
/// pivot that is exactly zero — A and −B share an eigenvalue exactly, or to the last bit — is an
/// error).
///
/// # Errors
/// Shape errors, empty A or B, NaN/Inf, Schur non-convergence, [`LinalgError::Singular`],
/// [`LinalgError::NoConvergence`] for [`SylvesterMethod::Sign`] when A and B do not both reach
/// −I or both +I, [`LinalgError::Overflow`].
///
/// # References
/// R. H. Bartels and G. W. Stewart, "Solution of the matrix equation AX + XB = C", CACM 15
/// (1972); LAPACK `dtrsyl`; J. D. Roberts, "Linear model reduction and solution of the
/// algebraic Riccati equation by use of the sign function", Int. J. Control 32 (1980).
pub fn sylvester_with(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    opts: &SylvesterOptions,
) -> Result<MatrixEquationOutcome, LinalgError> {
    for (m, what) in [(a, "Sylvester A"), (b, "Sylvester B")] {
        if m.nrows() != m.ncols() {
            return Err(LinalgError::NotSquare {
                what,
                nrows: m.nrows(),
                ncols: m.ncols(),
            });
        }
        if m.nrows() == 0 {
            return Err(LinalgError::Empty { what });
        }
    }
    if c.nrows() != a.nrows() || c.ncols() != b.nrows() {
        return Err(LinalgError::ShapeMismatch {
            what: "Sylvester C",
            expected: format!("{} x {}", a.nrows(), b.nrows()),
            found: format!("{} x {}", c.nrows(), c.ncols()),
        });
    }
    check_finite(a, "Sylvester A")?;
    check_finite(b, "Sylvester B")?;
    check_finite(c, "Sylvester C")?;
    let e = pow2_exponent(max_abs(a).max(max_abs(b)));
    let try_sign = match opts.method {
        SylvesterMethod::Auto => a.nrows().max(b.nrows()) >= super::SIGN_MIN_ORDER,
        SylvesterMethod::Sign => true,
        SylvesterMethod::BartelsStewart => false,
    };
    // one exact power of two for all three (the equation is homogeneous): both routes solve
    // the scaled data, and X is unchanged
    let (an, bn, cn) = (
        scaled_by_pow2(a, e),
        scaled_by_pow2(b, e),
        scaled_by_pow2(c, e),
    );
    if try_sign {
        let par = opts.threads.par();
        let check = |x: &Mat<f64>| residual(a, b, c, x, par);
        let accept = super::SIGN_ACCEPT;
        let sol =
            super::sylvester_sign::sign(an.as_ref(), bn.as_ref(), cn.as_ref(), accept, &check, par);
        match sol {
            Some((x, iterations, relative_residual))
                if opts.method == SylvesterMethod::Sign
                    || (relative_residual.is_finite() && relative_residual <= accept) =>
            {
                return MatrixEquationOutcome::finished(
                    x,
                    relative_residual,
                    MatrixEquationRoute::Sign { iterations },
                    SOLUTION,
                );
            }
            None if opts.method == SylvesterMethod::Sign => {
                return Err(LinalgError::NoConvergence {
                    what: "sign-function Sylvester iteration (it converges only when A and B are both stable or both anti-stable)",
                    block: None,
                })
            }
            _ => {}
        }
    }
    let hessenberg_schur =
        if a.nrows().max(b.nrows()) <= super::hessenberg_schur::HESSENBERG_SCHUR_MAX {
            super::hessenberg_schur::hessenberg_schur(an.as_ref(), bn.as_ref(), cn.as_ref())?
        } else {
            None
        };
    let (x, route) = match hessenberg_schur {
        Some((x, min_pivot)) => (x, MatrixEquationRoute::HessenbergSchur { min_pivot }),
        None => {
            let (x, min_pivot) = bartels_stewart(an.as_ref(), bn.as_ref(), cn.as_ref())?;
            (x, MatrixEquationRoute::BartelsStewart { min_pivot })
        }
    };
    // X scales like C / A: both were scaled by 2^e, so X is unscaled
    let relative_residual = residual(an.as_ref(), bn.as_ref(), cn.as_ref(), &x, Par::Seq);
    MatrixEquationOutcome::finished(x, relative_residual, route, SOLUTION)
}

/// What a Sylvester solution with a NaN/±Inf entry is called in the error.
const SOLUTION: &str = "Sylvester solution, column";

/// Bartels–Stewart on the two real Schur forms ([`sylvester_with`]'s doc): X and the smallest
/// pivot relative to `‖S‖_F + ‖T‖_F`.
fn bartels_stewart(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<(Mat<f64>, f64), LinalgError> {
    let (u, s) = schur_of(a, "Schur form of the Sylvester A")?;
    let (v, t) = schur_of(b, "Schur form of the Sylvester B")?;
    let mut f = mul3(u.transpose(), c, v.as_ref(), Par::Seq);
    let piv = quasi_triangular_sylvester(&s, &t, &mut f)?;
    let x = mul3(u.as_ref(), f.as_ref(), v.transpose(), Par::Seq);
    Ok((x, piv / (s.norm_l2() + t.norm_l2()).max(f64::MIN_POSITIVE)))
}

/// `‖AX + XB − C‖_F / (‖A‖_F‖X‖_F + ‖X‖_F‖B‖_F + ‖C‖_F)` by faer's products.
fn residual(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    x: &Mat<f64>,
    par: faer::Par,
) -> f64 {
    let mut r = c.to_owned();
    faer::linalg::matmul::matmul(r.as_mut(), faer::Accum::Add, a, x.as_ref(), -1.0, par);
    faer::linalg::matmul::matmul(r.as_mut(), faer::Accum::Add, x.as_ref(), b, -1.0, par);
    let xn = x.norm_l2();
    let den = a.norm_l2() * xn + xn * b.norm_l2() + c.norm_l2();
    if den == 0.0 {
        0.0
    } else {
        r.norm_l2() / den
    }
}
