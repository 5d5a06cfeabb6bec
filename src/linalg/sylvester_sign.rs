//! The sign-function route of the Sylvester equation `AX + XB = C`: Newton's iteration for
//! `sign([[A, −C], [0, −B]])` written on the blocks (Roberts 1980).
//!
//! With `A₀ = A`, `B₀ = B`, `F₀ = −C`:
//! `Aₖ₊₁ = (Aₖ/c + cAₖ⁻¹)/2`, `Bₖ₊₁ = (Bₖ/c + cBₖ⁻¹)/2`, `Fₖ₊₁ = (Fₖ/c + cAₖ⁻¹FₖBₖ⁻¹)/2`, with
//! the determinant scaling of the whole block, `c = |det Aₖ det Bₖ|^{1/(m+n)}`. When A and B are
//! both stable, `Aₖ, Bₖ → −I` and `X = F∞/2`; when both are anti-stable, `Aₖ, Bₖ → +I` and
//! `X = −F∞/2` (the block is then similar to `diag(A, −B)` with the signs exchanged). A mixed
//! spectrum has neither limit and the route declines. The iterates, inverses and stopping rule
//! are the Lyapunov route's (`sign_iteration.rs`). Per step: an LU and its inverse of each
//! of A and B (2m³ + 2n³ flops) and two products (2m²n + 2mn²), all at matrix-multiply rate.

use faer::{Accum, Mat, MatRef, Par};

use super::sign_iteration::{halve_sum, SignIterate, Stopping, Verdict, SIGN_CAP};

/// The sign iteration: (X, steps, relative residual), or `None` when A and B do not both reach
/// −I or both +I (a mixed or imaginary-axis spectrum, a singular iterate), or are not headed
/// for one side after the first steps ([`SignIterate::heading`]). `accept`: the
/// residual at which an answer taken one step before convergence is kept (else the iteration
/// goes on to convergence; the rule is [`Stopping`]'s); `residual`: the relative residual of a
/// candidate on the data as given.
pub(super) fn sign(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    accept: f64,
    residual: &dyn Fn(&Mat<f64>) -> f64,
    par: Par,
) -> Option<(Mat<f64>, usize, f64)> {
    let (m, n) = (a.nrows(), b.nrows());
    let mut ai = SignIterate::new(a, par);
    let mut bi = SignIterate::new(b, par);
    let mut f = Mat::<f64>::from_fn(m, n, |i, j| -c[(i, j)]);
    let mut af = Mat::<f64>::zeros(m, n);
    let mut afb = Mat::<f64>::zeros(m, n);
    let mut stop = Stopping::new(m + n, None);
    let one_side = |ai: &SignIterate, bi: &SignIterate, step: usize| matches!((ai.heading(step), bi.heading(step)), (Some(sa), Some(sb)) if sa == sb);
    if !one_side(&ai, &bi, 0) {
        return None;
    }
    for it in 1..=SIGN_CAP {
        let la = ai.invert(par)?;
        let lb = bi.invert(par)?;
        let s = if stop.scaling() {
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
        halve_sum(&mut f, &afb, s);
        let (da, na) = ai.update(s);
        let (db, nb) = bi.update(s);
        let diff = ((da + db) / (na + nb)).sqrt();
        if !diff.is_finite() {
            return None;
        }
        // A and B headed for different sides, or for neither (`SignIterate::heading`): decline
        // now rather than after the many steps of a mixed spectrum
        if !one_side(&ai, &bi, it) {
            return None;
        }
        let verdict = stop.judge(diff);
        if verdict == Verdict::Continue {
            continue;
        }
        let sign = match (ai.limit(), bi.limit()) {
            (Some(sa), Some(sb)) if sa == sb => sa,
            _ if verdict == Verdict::Converged => return None,
            _ => {
                stop.decline_early();
                continue;
            }
        };
        let x = Mat::from_fn(m, n, |i, j| -0.5 * sign * f[(i, j)]);
        let res = residual(&x);
        if verdict == Verdict::Converged || (res.is_finite() && res <= accept) {
            return Some((x, it, res));
        }
        stop.decline_early();
    }
    None
}
