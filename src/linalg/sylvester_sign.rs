//! The sign-function route of the Sylvester equation `AX + XB = C`: Newton's iteration for
//! `sign([[A, −C], [0, −B]])` written on the blocks (Roberts 1980).
//!
//! With `A₀ = A`, `B₀ = B`, `F₀ = −C`:
//! `Aₖ₊₁ = (Aₖ/c + cAₖ⁻¹)/2`, `Bₖ₊₁ = (Bₖ/c + cBₖ⁻¹)/2`, `Fₖ₊₁ = (Fₖ/c + cAₖ⁻¹FₖBₖ⁻¹)/2`, with
//! the determinant scaling of the whole block, `c = |det Aₖ det Bₖ|^{1/(m+n)}`. When A and B are
//! both stable, `Aₖ, Bₖ → −I` and `X = F∞/2`; when both are anti-stable, `Aₖ, Bₖ → +I` and
//! `X = −F∞/2` (the block is then similar to `diag(A, −B)` with the signs exchanged). A mixed
//! spectrum has neither limit and the route declines. Per step: an LU and its inverse of each
//! of A and B (2m³ + 2n³ flops) and two products (2m²n + 2mn²), all at matrix-multiply rate.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, inverse};
use faer::{Accum, Mat, MatRef, Par};

/// Steps of the sign iteration at most.
const SIGN_CAP: usize = 100;

/// One matrix's share of the iteration: the iterate, its LU in place and its inverse.
struct Iterate {
    x: Mat<f64>,
    lu: Mat<f64>,
    inv: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
}

impl Iterate {
    fn new(a: MatRef<'_, f64>, par: Par) -> Self {
        let n = a.nrows();
        Iterate {
            x: a.to_owned(),
            lu: Mat::zeros(n, n),
            inv: Mat::zeros(n, n),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            mem: MemBuffer::new(StackReq::any_of(&[
                factor::lu_in_place_scratch::<usize, f64>(n, n, par, Default::default()),
                inverse::inverse_scratch::<usize, f64>(n, par),
            ])),
        }
    }

    /// The inverse of the iterate in `inv` and `ln |det|`, or `None` when a pivot is zero or
    /// not finite.
    fn invert(&mut self, par: Par) -> Option<f64> {
        self.lu.copy_from(&self.x);
        let (_, p) = factor::lu_in_place(
            self.lu.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            par,
            MemStack::new(&mut self.mem),
            Default::default(),
        );
        let mut logdet = 0.0;
        for i in 0..self.lu.nrows() {
            let d = self.lu[(i, i)].abs();
            if d == 0.0 || !d.is_finite() {
                return None;
            }
            logdet += d.ln();
        }
        inverse::inverse(
            self.inv.as_mut(),
            self.lu.as_ref(),
            self.lu.as_ref(),
            p,
            par,
            MemStack::new(&mut self.mem),
        );
        Some(logdet)
    }

    /// `X ← (X/c + cX⁻¹)/2`: (‖ΔX‖²_F, ‖X_new‖²_F).
    fn update(&mut self, c: f64) -> (f64, f64) {
        let rc = 1.0 / c;
        let (mut dd, mut nn) = (0.0, 0.0);
        for j in 0..self.x.ncols() {
            let vj = self.inv.col_as_slice(j);
            for (x, &v) in self.x.col_as_slice_mut(j).iter_mut().zip(vj) {
                let new = 0.5 * (*x * rc + c * v);
                let d = new - *x;
                dd += d * d;
                nn += new * new;
                *x = new;
            }
        }
        (dd, nn)
    }

    /// `Some(±1)` when the iterate is within `tol` (Frobenius, relative to √n) of ±I.
    fn limit(&self, tol: f64) -> Option<f64> {
        let n = self.x.nrows();
        [-1.0, 1.0].into_iter().find(|&s| {
            let mut off = 0.0;
            for j in 0..n {
                for (i, &v) in self.x.col_as_slice(j).iter().enumerate() {
                    let d = v - if i == j { s } else { 0.0 };
                    off += d * d;
                }
            }
            off.sqrt() <= tol * (n as f64).sqrt()
        })
    }
}

/// The sign iteration: (X, steps, relative residual), or `None` when A and B do not both reach
/// −I or both +I (a mixed or imaginary-axis spectrum, a singular iterate). `accept`: the
/// residual at which an answer taken one step before convergence is kept (in the quadratic
/// phase a step changes the iterates by about the square of the previous change, so from a
/// change of √(10(m+n)ε) the step that would only confirm convergence is left out, as in the
/// Lyapunov route); `residual`: the relative residual of a candidate on the data as given.
pub(super) fn sign(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    accept: f64,
    residual: &dyn Fn(&Mat<f64>) -> f64,
    par: Par,
) -> Option<(Mat<f64>, usize, f64)> {
    let (m, n) = (a.nrows(), b.nrows());
    let mut ai = Iterate::new(a, par);
    let mut bi = Iterate::new(b, par);
    let mut f = Mat::<f64>::from_fn(m, n, |i, j| -c[(i, j)]);
    let mut af = Mat::<f64>::zeros(m, n);
    let mut afb = Mat::<f64>::zeros(m, n);
    let tol = 10.0 * (m + n) as f64 * f64::EPSILON;
    let mut scaling = true;
    let mut one_early = true;
    let mut last = f64::INFINITY;
    for it in 1..=SIGN_CAP {
        let la = ai.invert(par)?;
        let lb = bi.invert(par)?;
        let s = if scaling {
            ((la + lb) / (m + n) as f64).exp()
        } else {
            1.0
        };
        // Fₖ₊₁ = (Fₖ/c + c Aₖ⁻¹ Fₖ Bₖ⁻¹)/2
        faer::linalg::matmul::matmul(
            af.as_mut(),
            Accum::Replace,
            ai.inv.as_ref(),
            f.as_ref(),
            1.0,
            par,
        );
        faer::linalg::matmul::matmul(
            afb.as_mut(),
            Accum::Replace,
            af.as_ref(),
            bi.inv.as_ref(),
            1.0,
            par,
        );
        let rs = 1.0 / s;
        for j in 0..n {
            let src = afb.col_as_slice(j);
            for (x, &v) in f.col_as_slice_mut(j).iter_mut().zip(src) {
                *x = 0.5 * (*x * rs + s * v);
            }
        }
        let (da, na) = ai.update(s);
        let (db, nb) = bi.update(s);
        let diff = ((da + db) / (na + nb)).sqrt();
        if !diff.is_finite() {
            return None;
        }
        if diff < 1e-2 {
            // near convergence scaling only slows the quadratic phase
            scaling = false;
        }
        let quadratic = !scaling && diff < 1e-4;
        let converged = diff <= tol || (quadratic && diff > 0.5 * last);
        let skip = one_early && quadratic && diff * diff <= tol;
        last = diff;
        if !(converged || skip) {
            continue;
        }
        let sign = match (ai.limit(1e-6), bi.limit(1e-6)) {
            (Some(sa), Some(sb)) if sa == sb => sa,
            _ if converged => return None,
            _ => {
                one_early = false;
                continue;
            }
        };
        let x = Mat::from_fn(m, n, |i, j| -0.5 * sign * f[(i, j)]);
        let res = residual(&x);
        if converged || (res.is_finite() && res <= accept) {
            return Some((x, it, res));
        }
        one_early = false;
    }
    None
}
