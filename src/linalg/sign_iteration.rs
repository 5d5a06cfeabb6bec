//! The pieces the sign-function routes of the Lyapunov and Sylvester solvers share: one
//! matrix's scaled Newton iterate `Xₖ₊₁ = (Xₖ/c + cXₖ⁻¹)/2` with its LU, inverse and
//! determinant, the halved sums of the coupled blocks, and the stopping rule (scaling while the
//! iterate moves by 1 % or more, the quadratic phase from 10⁻⁴, and the step that would only
//! confirm convergence left out — Higham, *Functions of Matrices*, 2008, §5.3 — when the answer
//! passes its caller's residual check).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, inverse};
use faer::{Mat, MatRef, Par};

/// Steps of a sign iteration at most.
pub(super) const SIGN_CAP: usize = 100;

/// One matrix's share of a sign iteration: the iterate, its LU in place and its inverse (the
/// work arrays kept from one step to the next).
pub(super) struct SignIterate {
    /// The iterate Xₖ.
    pub(super) x: Mat<f64>,
    /// Xₖ⁻¹ after [`SignIterate::invert`].
    pub(super) inv: Mat<f64>,
    lu: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
}

impl SignIterate {
    /// The iteration from X₀ = `a`, its factorisations at parallelism `par`.
    pub(super) fn new(a: MatRef<'_, f64>, par: Par) -> Self {
        let n = a.nrows();
        SignIterate {
            x: a.to_owned(),
            inv: Mat::zeros(n, n),
            lu: Mat::zeros(n, n),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            mem: MemBuffer::new(StackReq::any_of(&[
                factor::lu_in_place_scratch::<usize, f64>(n, n, par, Default::default()),
                inverse::inverse_scratch::<usize, f64>(n, par),
            ])),
        }
    }

    /// Xₖ⁻¹ into `inv` (partial-pivoting LU and its inverse) and `ln |det Xₖ|`, or `None` when
    /// a pivot is zero or not finite.
    pub(super) fn invert(&mut self, par: Par) -> Option<f64> {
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
        // L (unit lower) and U share the in-place factor; each inverse reads its own triangle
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

    /// `Xₖ₊₁ = (Xₖ/c + cXₖ⁻¹)/2` in place: (‖ΔX‖²_F, ‖Xₖ₊₁‖²_F), the sums in eight lanes
    /// (compiled for AVX2 too and chosen at run time: the same operations, four lanes a
    /// register, no fused multiply–adds, so the same rounding on every machine).
    pub(super) fn update(&mut self, c: f64) -> (f64, f64) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { update_avx2(&mut self.x, &self.inv, c) };
        }
        update_body(&mut self.x, &self.inv, c)
    }

    /// `‖Xₖ − sI‖_F`.
    pub(super) fn distance_to(&self, s: f64) -> f64 {
        let mut off = 0.0;
        for j in 0..self.x.ncols() {
            for (i, &v) in self.x.col_as_slice(j).iter().enumerate() {
                let d = v - if i == j { s } else { 0.0 };
                off += d * d;
            }
        }
        off.sqrt()
    }

    /// The side of the imaginary axis the iteration heads for, judged after `step` steps from
    /// `t = tr(Xₖ)/n`, the mean real part of the iterate's eigenvalues. The scaled Newton map
    /// keeps every eigenvalue in its half-plane, so `t < 0` at any step excludes an
    /// anti-stable X₀ and `t > 0` a stable one (`None` at `t = 0`: neither). From the second
    /// step on the answer also needs `|t| ≥ ½`: the eigenvalues away from the axis are near
    /// ±1 by then (the first determinant-scaled step already maps them close to the unit
    /// circle), so a mean still inside (−½, ½) means a mixed spectrum or most eigenvalues near
    /// the axis — a limit other than ±I, or many more steps. `t` depends on the spectrum
    /// alone (the maps and the determinant scaling are functions of the eigenvalues), not on
    /// the non-normality.
    pub(super) fn heading(&self, step: usize) -> Option<f64> {
        let n = self.x.nrows();
        if n == 0 {
            return None;
        }
        let t = (0..n).map(|i| self.x[(i, i)]).sum::<f64>() / n as f64;
        let margin = if step >= 2 { 0.5 } else { 0.0 };
        if t < -margin {
            Some(-1.0)
        } else if t > margin {
            Some(1.0)
        } else {
            None
        }
    }

    /// `Some(±1)` when the iterate is within 10⁻⁶ √n (Frobenius) of ±I: the limit sign(X₀) of a
    /// matrix with all its eigenvalues on one side of the imaginary axis.
    pub(super) fn limit(&self) -> Option<f64> {
        let tol = 1e-6 * (self.x.nrows() as f64).sqrt();
        [-1.0, 1.0]
            .into_iter()
            .find(|&s| self.distance_to(s) <= tol)
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn update_avx2(x: &mut Mat<f64>, inv: &Mat<f64>, c: f64) -> (f64, f64) {
    update_body(x, inv, c)
}

/// The loop of [`SignIterate::update`].
#[inline(always)]
fn update_body(x: &mut Mat<f64>, inv: &Mat<f64>, c: f64) -> (f64, f64) {
    let rc = 1.0 / c;
    let (mut dd, mut nn) = ([0.0f64; 8], [0.0f64; 8]);
    for j in 0..x.ncols() {
        let vj = inv.col_as_slice(j);
        let mut xc = x.col_as_slice_mut(j).chunks_exact_mut(8);
        let mut vc = vj.chunks_exact(8);
        for (xs, vs) in (&mut xc).zip(&mut vc) {
            for l in 0..8 {
                let new = 0.5 * (xs[l] * rc + c * vs[l]);
                let d = new - xs[l];
                dd[l] += d * d;
                nn[l] += new * new;
                xs[l] = new;
            }
        }
        for (x, &y) in xc.into_remainder().iter_mut().zip(vc.remainder()) {
            let new = 0.5 * (*x * rc + c * y);
            let d = new - *x;
            dd[0] += d * d;
            nn[0] += new * new;
            *x = new;
        }
    }
    (dd.iter().sum(), nn.iter().sum())
}

/// `X ← (X/c + cV)/2` on every entry.
pub(super) fn halve_sum(x: &mut Mat<f64>, v: &Mat<f64>, c: f64) {
    let rc = 1.0 / c;
    for j in 0..x.ncols() {
        for (e, &w) in x.col_as_slice_mut(j).iter_mut().zip(v.col_as_slice(j)) {
            *e = 0.5 * (*e * rc + c * w);
        }
    }
}

/// What the stopping rule makes of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Verdict {
    /// Iterate on.
    Continue,
    /// Converged, or no longer gaining in the quadratic phase: the answer is final.
    Converged,
    /// One step before convergence: the answer is kept if it passes the residual check, else
    /// call [`Stopping::decline_early`] and iterate on.
    Early,
}

/// The stopping rule of a sign iteration on matrices of total order n.
pub(super) struct Stopping {
    tol: f64,
    early: Option<f64>,
    scaling: bool,
    one_early: bool,
    last: f64,
}

impl Stopping {
    /// Convergence at a relative change of 10nε; `early`: stop in the quadratic phase at a
    /// change of at most this size (a Newton direction, whose accuracy need not be full; the
    /// one-step-early stop is then not tried).
    pub(super) fn new(n: usize, early: Option<f64>) -> Self {
        Stopping {
            tol: 10.0 * n as f64 * f64::EPSILON,
            early,
            scaling: true,
            one_early: early.is_none(),
            last: f64::INFINITY,
        }
    }

    /// Whether the next step is scaled (determinant scaling; near convergence it only slows
    /// the quadratic phase).
    pub(super) fn scaling(&self) -> bool {
        self.scaling
    }

    /// The verdict on a step whose relative change is `diff` (finite).
    pub(super) fn judge(&mut self, diff: f64) -> Verdict {
        if diff < 1e-2 {
            self.scaling = false;
        }
        let quadratic = !self.scaling && diff < 1e-4;
        let converged = diff <= self.tol
            || (quadratic && (diff > 0.5 * self.last || self.early.is_some_and(|e| diff <= e)));
        // in the quadratic phase the next step would change the iterate by about diff²
        let skip = self.one_early && quadratic && diff * diff <= self.tol;
        self.last = diff;
        if converged {
            Verdict::Converged
        } else if skip {
            Verdict::Early
        } else {
            Verdict::Continue
        }
    }

    /// The early answer failed its check: no further early stop, iterate to convergence.
    pub(super) fn decline_early(&mut self) {
        self.one_early = false;
    }
}
