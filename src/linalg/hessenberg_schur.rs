//! The Hessenberg–Schur route of the Sylvester equation `AX + XB = C` (Golub, Nash and Van
//! Loan, IEEE TAC 24, 1979; SLICOT SB04MD's method): the larger of A and B is reduced to
//! Hessenberg form only, the other to real Schur form, and the transformed equation
//! `H Y + Y T = F` is solved column block by column block of T:
//!
//! * a 1 × 1 block t: `(H + tI) y = f`, a Hessenberg system, by Gaussian elimination with
//!   adjacent-row partial pivoting (m² flops);
//! * a 2 × 2 block with eigenvalues α ± iβ: a rotation and a diagonal scaling P bring it to
//!   `[[α, β], [−β, α]]` (the scaling is a column scaling: it adds no mixing error), and the two
//!   columns of `Z = Y_J P` are the real and imaginary parts of the solution of one complex
//!   Hessenberg system `(H + (α + iβ) I) w = k₁ + i k₂`.
//!
//! Against Bartels–Stewart on two Schur forms it saves one Schur reduction (about 25 m³ flops)
//! for `(10/3 + 4/3) m³` of the Hessenberg reduction, but its column solves run at memory
//! (level-2) rather than matrix-product rate — the reason it is taken up to
//! [`HESSENBERG_SCHUR_MAX`] only.
//!
//! The complex Hessenberg solve ([`complex_hessenberg_solve`], any number of right-hand sides)
//! also serves the per-frequency solves of transfer-function evaluations.

use faer::{c64, Mat, MatRef, Par};

use super::real_schur::blocks;
use super::sylvester::schur_of;
use super::{mul3, LinalgError};

/// The largest order (of the matrix reduced to Hessenberg form) for which the Sylvester solver
/// takes this route; beyond it, Bartels–Stewart on two Schur forms.
pub(super) const HESSENBERG_SCHUR_MAX: usize = 300;

/// X and the smallest pivot of the column solves relative to `‖H‖_F + ‖T‖_F`; `None` when a
/// 2 × 2 block of T's Schur form has real eigenvalues (a form only the fallback Schur routine
/// leaves; the caller then takes Bartels–Stewart).
pub(super) fn hessenberg_schur(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<Option<(Mat<f64>, f64)>, LinalgError> {
    let (m, n) = (a.nrows(), b.nrows());
    if m < n {
        // Bᵀ Xᵀ + Xᵀ Aᵀ = Cᵀ: the larger matrix is the one reduced to Hessenberg form
        return Ok(
            hessenberg_schur(b.transpose(), a.transpose(), c.transpose())?
                .map(|(xt, piv)| (xt.transpose().to_owned(), piv)),
        );
    }
    let mut h = a.to_owned();
    let mut u = Mat::<f64>::identity(m, m);
    super::real_schur::hessenberg_in_place(&mut h, &mut u, Par::Seq);
    let (v, t) = schur_of(b, "Schur form of the Sylvester B")?;
    let mut f = mul3(u.transpose(), c, v.as_ref(), Par::Seq);
    let Some(piv) = solve_columns(&h, &t, &mut f)? else {
        return Ok(None);
    };
    let x = mul3(u.as_ref(), f.as_ref(), v.transpose(), Par::Seq);
    let scale = (h.norm_l2() + t.norm_l2()).max(f64::MIN_POSITIVE);
    Ok(Some((x, piv / scale)))
}

/// `H Y + Y T = F` in place in F (H upper Hessenberg, T upper quasi-triangular): the smallest
/// pivot, `None` for a 2 × 2 block with real eigenvalues.
fn solve_columns(h: &Mat<f64>, t: &Mat<f64>, f: &mut Mat<f64>) -> Result<Option<f64>, LinalgError> {
    let m = h.nrows();
    let mut work = HessenbergWork::new(m);
    let mut min_piv = f64::INFINITY;
    for (j, q) in blocks(t.as_ref()) {
        if j > 0 {
            // F_J −= Y_{<J} T_{<J, J}
            let (done, rest) = f.as_mut().split_at_col_mut(j);
            faer::linalg::matmul::matmul(
                rest.subcols_mut(0, q),
                faer::Accum::Add,
                done.as_ref(),
                t.as_ref().submatrix(0, j, j, q),
                -1.0,
                Par::Seq,
            );
        }
        if q == 1 {
            let rhs: Vec<f64> = f.col_as_slice(j).to_vec();
            let (y, piv) = work.solve_real(h, t[(j, j)], &rhs)?;
            f.col_as_slice_mut(j).copy_from_slice(&y);
            min_piv = min_piv.min(piv);
        } else {
            let Some(p) = Canonical2::of([
                [t[(j, j)], t[(j, j + 1)]],
                [t[(j + 1, j)], t[(j + 1, j + 1)]],
            ]) else {
                return Ok(None);
            };
            // K = F_J P, w = k₁ + i k₂ solves (H + λI) w = K, Y_J = [Re w, Im w] P⁻¹
            let rhs: Vec<c64> = (0..m)
                .map(|i| {
                    let (f1, f2) = (f[(i, j)], f[(i, j + 1)]);
                    c64::new(
                        f1 * p.p[0][0] + f2 * p.p[1][0],
                        f1 * p.p[0][1] + f2 * p.p[1][1],
                    )
                })
                .collect();
            let (w, piv) = work.solve_complex(h, c64::new(p.alpha, p.beta), &rhs)?;
            for (i, wi) in w.iter().enumerate() {
                f[(i, j)] = wi.re * p.inv[0][0] + wi.im * p.inv[1][0];
                f[(i, j + 1)] = wi.re * p.inv[0][1] + wi.im * p.inv[1][1];
            }
            min_piv = min_piv.min(piv);
        }
    }
    Ok(Some(min_piv))
}

/// A real 2 × 2 block with complex eigenvalues α ± iβ in the real canonical form
/// `P⁻¹ T P = [[α, β], [−β, α]]`, P a rotation times a diagonal scaling.
struct Canonical2 {
    alpha: f64,
    beta: f64,
    p: [[f64; 2]; 2],
    inv: [[f64; 2]; 2],
}

impl Canonical2 {
    fn of(t: [[f64; 2]; 2]) -> Option<Self> {
        let [[a, b], [e, d]] = t;
        // the rotation G = [[c, −s], [s, c]] with equal diagonal entries of GᵀTG:
        // tan 2θ = (d − a)/(b + e)
        let theta = 0.5 * (d - a).atan2(b + e);
        let (s, c) = theta.sin_cos();
        let g = [[c, -s], [s, c]];
        let r = |i: usize, j: usize| -> f64 {
            // (Gᵀ T G)_ij
            (0..2)
                .map(|k| (0..2).map(|l| g[k][i] * t[k][l] * g[l][j]).sum::<f64>())
                .sum()
        };
        let (b1, c1) = (r(0, 1), r(1, 0));
        if b1 * c1 >= 0.0 || !(b1 * c1).is_finite() {
            return None;
        }
        let alpha = 0.5 * (r(0, 0) + r(1, 1));
        // D = diag(1, δ), δ² = −c₁/b₁: D⁻¹ (GᵀTG) D = [[α, b₁δ], [c₁/δ, α]] with c₁/δ = −b₁δ
        let delta = (-c1 / b1).sqrt();
        let beta = b1 * delta;
        let p = [[g[0][0], g[0][1] * delta], [g[1][0], g[1][1] * delta]];
        // P⁻¹ = D⁻¹ Gᵀ
        let inv = [[g[0][0], g[1][0]], [g[0][1] / delta, g[1][1] / delta]];
        Some(Canonical2 {
            alpha,
            beta,
            p,
            inv,
        })
    }
}

/// The row-major work copy of `H + shift·I` the Hessenberg solves eliminate in.
struct HessenbergWork {
    m: usize,
    real: Vec<f64>,
    imag: Vec<f64>,
}

impl HessenbergWork {
    fn new(m: usize) -> Self {
        HessenbergWork {
            m,
            real: Vec::new(),
            imag: Vec::new(),
        }
    }

    /// `(H + τI) y = r` for real τ: (y, smallest pivot magnitude).
    fn solve_real(
        &mut self,
        h: &Mat<f64>,
        tau: f64,
        r: &[f64],
    ) -> Result<(Vec<f64>, f64), LinalgError> {
        let m = self.m;
        self.real.resize(m * m, 0.0);
        fill_row_major(&mut self.real, h, tau);
        let mut y = r.to_vec();
        let piv = eliminate(&mut self.real, m, &mut y)?;
        Ok((y, piv))
    }

    /// `(H + λI) w = r` for complex λ: (w, smallest pivot magnitude `|re| + |im|`), by
    /// [`complex_hessenberg_solve`].
    fn solve_complex(
        &mut self,
        h: &Mat<f64>,
        lambda: c64,
        r: &[c64],
    ) -> Result<(Vec<c64>, f64), LinalgError> {
        let m = self.m;
        self.real.resize(m * m, 0.0);
        self.imag.resize(m * m, 0.0);
        fill_row_major(&mut self.real, h, lambda.re);
        self.imag.fill(0.0);
        for j in 0..m {
            self.imag[j * m + j] = lambda.im;
        }
        let mut yr: Vec<f64> = r.iter().map(|z| z.re).collect();
        let mut yi: Vec<f64> = r.iter().map(|z| z.im).collect();
        let min_piv = complex_hessenberg_solve(
            m,
            1,
            [&mut self.real, &mut self.imag],
            [&mut yr, &mut yi],
            "Sylvester equation: A and -B share an eigenvalue",
        )?;
        Ok((
            yr.iter().zip(&yi).map(|(&a, &b)| c64::new(a, b)).collect(),
            min_piv,
        ))
    }
}

/// Rows i of `H + shift·I` from column i − 1 on, row-major into `out`.
fn fill_row_major(out: &mut [f64], h: &Mat<f64>, shift: f64) {
    let m = h.nrows();
    for j in 0..m {
        let col = h.col_as_slice(j);
        for i in 0..(j + 2).min(m) {
            out[i * m + j] = col[i];
        }
        out[j * m + j] += shift;
    }
}

/// Gaussian elimination of the row-major upper Hessenberg `a` (m × m) with adjacent-row
/// partial pivoting, applied to `rhs`, then back substitution: the solution in `rhs` and the
/// smallest pivot magnitude; a zero pivot is [`LinalgError::Singular`].
fn eliminate(a: &mut [f64], m: usize, rhs: &mut [f64]) -> Result<f64, LinalgError> {
    let singular = LinalgError::Singular {
        what: "Sylvester equation: A and -B share an eigenvalue",
    };
    let mut min_piv = f64::INFINITY;
    for k in 0..m.saturating_sub(1) {
        if a[(k + 1) * m + k].abs() > a[k * m + k].abs() {
            let (top, bottom) = a.split_at_mut((k + 1) * m);
            top[k * m + k..(k + 1) * m].swap_with_slice(&mut bottom[k..m]);
            rhs.swap(k, k + 1);
        }
        let pivot = a[k * m + k];
        if pivot == 0.0 {
            return Err(singular);
        }
        min_piv = min_piv.min(pivot.abs());
        let l = a[(k + 1) * m + k] / pivot;
        let (top, bottom) = a.split_at_mut((k + 1) * m);
        let row_k = &top[k * m + k + 1..(k + 1) * m];
        for (x, &p) in bottom[k + 1..m].iter_mut().zip(row_k) {
            *x -= l * p;
        }
        rhs[k + 1] -= l * rhs[k];
    }
    for i in (0..m).rev() {
        let row = &a[i * m..(i + 1) * m];
        let mut s = rhs[i];
        for (&aij, &yj) in row[i + 1..].iter().zip(&rhs[i + 1..]) {
            s -= aij * yj;
        }
        let d = row[i];
        if d == 0.0 {
            return Err(singular);
        }
        min_piv = min_piv.min(d.abs());
        rhs[i] = s / d;
    }
    Ok(min_piv)
}

/// `M X = R` in place for an upper Hessenberg complex M (row-major n × n, real and imaginary
/// parts apart) and R (k columns of length n, one after the other): Gaussian elimination with
/// adjacent-row partial pivoting, then back substitution by rows (each entry one complex dot
/// product of a row of M with a column of X, both contiguous). Returns the smallest pivot
/// `|re| + |im|` (LAPACK's measure, no square root); a zero pivot is [`LinalgError::Singular`]
/// naming `singular`.
pub(crate) fn complex_hessenberg_solve(
    n: usize,
    k: usize,
    [mr, mi]: [&mut [f64]; 2],
    [xr, xi]: [&mut [f64]; 2],
    singular: &'static str,
) -> Result<f64, LinalgError> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA (checked just above).
        return unsafe { hessenberg_solve_avx2(n, k, mr, mi, xr, xi, singular) };
    }
    hessenberg_solve_body(n, k, mr, mi, xr, xi, singular)
}

/// [`complex_hessenberg_solve`] compiled with AVX2 and FMA (four lanes, fused multiply–adds: at least
/// as accurate; the last bit can differ from the baseline build).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn hessenberg_solve_avx2(
    n: usize,
    k: usize,
    mr: &mut [f64],
    mi: &mut [f64],
    xr: &mut [f64],
    xi: &mut [f64],
    singular: &'static str,
) -> Result<f64, LinalgError> {
    hessenberg_solve_body(n, k, mr, mi, xr, xi, singular)
}

/// `Σ (a + ib)(u + iv)` over the slices, in four lanes of independent sums (a single chain
/// of additions cannot be vectorised: IEEE order forbids reassociating it).
#[inline(always)]
fn complex_dot(a: &[f64], b: &[f64], u: &[f64], v: &[f64]) -> (f64, f64) {
    const L: usize = 4;
    let (mut re, mut im) = ([0.0; L], [0.0; L]);
    let split = a.len() / L * L;
    for (((a4, b4), u4), v4) in a[..split]
        .chunks_exact(L)
        .zip(b[..split].chunks_exact(L))
        .zip(u[..split].chunks_exact(L))
        .zip(v[..split].chunks_exact(L))
    {
        for l in 0..L {
            re[l] += a4[l] * u4[l] - b4[l] * v4[l];
            im[l] += a4[l] * v4[l] + b4[l] * u4[l];
        }
    }
    let (mut sr, mut si) = (
        (re[0] + re[1]) + (re[2] + re[3]),
        (im[0] + im[1]) + (im[2] + im[3]),
    );
    for j in split..a.len() {
        sr += a[j] * u[j] - b[j] * v[j];
        si += a[j] * v[j] + b[j] * u[j];
    }
    (sr, si)
}

#[inline(always)]
fn hessenberg_solve_body(
    n: usize,
    k: usize,
    mr: &mut [f64],
    mi: &mut [f64],
    xr: &mut [f64],
    xi: &mut [f64],
    what: &'static str,
) -> Result<f64, LinalgError> {
    let singular = LinalgError::Singular { what };
    let abs1 = |re: f64, im: f64| re.abs() + im.abs();
    let mut min_piv = f64::INFINITY;
    for r in 0..n.saturating_sub(1) {
        let (d, s) = (r * n + r, (r + 1) * n + r);
        if abs1(mr[s], mi[s]) > abs1(mr[d], mi[d]) {
            for a in [&mut *mr, &mut *mi] {
                let (top, bottom) = a.split_at_mut((r + 1) * n);
                top[r * n + r..(r + 1) * n].swap_with_slice(&mut bottom[r..n]);
            }
            for c in 0..k {
                xr.swap(c * n + r, c * n + r + 1);
                xi.swap(c * n + r, c * n + r + 1);
            }
        }
        let piv = c64::new(mr[d], mi[d]);
        if abs1(piv.re, piv.im) == 0.0 {
            return Err(singular);
        }
        min_piv = min_piv.min(abs1(piv.re, piv.im));
        if mr[s] == 0.0 && mi[s] == 0.0 {
            // a zero subdiagonal (a block of a modal or reducible A): nothing to eliminate
            continue;
        }
        let l = c64::new(mr[s], mi[s]) / piv;
        let (tr, br) = mr.split_at_mut((r + 1) * n);
        let (ti, bi) = mi.split_at_mut((r + 1) * n);
        let (pr, pi) = (
            &tr[r * n + r + 1..(r + 1) * n],
            &ti[r * n + r + 1..(r + 1) * n],
        );
        for (((yr, yi), &u), &v) in br[r + 1..n]
            .iter_mut()
            .zip(bi[r + 1..n].iter_mut())
            .zip(pr)
            .zip(pi)
        {
            *yr -= l.re * u - l.im * v;
            *yi -= l.re * v + l.im * u;
        }
        for c in 0..k {
            let (u, v) = (xr[c * n + r], xi[c * n + r]);
            xr[c * n + r + 1] -= l.re * u - l.im * v;
            xi[c * n + r + 1] -= l.re * v + l.im * u;
        }
    }
    for i in (0..n).rev() {
        let dd = c64::new(mr[i * n + i], mi[i * n + i]);
        if abs1(dd.re, dd.im) == 0.0 {
            return Err(singular);
        }
        min_piv = min_piv.min(abs1(dd.re, dd.im));
        let inv = dd.inv();
        let (hr, hi) = (
            &mr[i * n + i + 1..(i + 1) * n],
            &mi[i * n + i + 1..(i + 1) * n],
        );
        for c in 0..k {
            let (cr, ci) = (
                &xr[c * n + i + 1..(c + 1) * n],
                &xi[c * n + i + 1..(c + 1) * n],
            );
            let (re, im) = complex_dot(hr, hi, cr, ci);
            let z = c64::new(xr[c * n + i] - re, xi[c * n + i] - im) * inv;
            xr[c * n + i] = z.re;
            xi[c * n + i] = z.im;
        }
    }
    Ok(min_piv)
}
