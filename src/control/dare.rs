//! The discrete algebraic Riccati equation (DARE) of the sampled-data linear regulator, with a
//! cross term:
//!
//! `AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q = 0`,
//! gain `K = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ)`, closed loop `A − BK` Schur stable (every |λ| < 1).
//!
//! This is SciPy's `solve_discrete_are(a, b, q, r, s=N)` and SLICOT's SB02OD with `DICO = 'D'`.
//!
//! # Reduction
//! With `Ã = A − BR⁻¹Nᵀ`, `G = BR⁻¹Bᵀ`, `Q̃ = Q − NR⁻¹Nᵀ` (R⁻¹ through its Cholesky factor; R not
//! symmetric positive definite is [`ControlError::NotPositiveDefinite`]) the equation is
//! `X = ÃᵀX(I + GX)⁻¹Ã + Q̃`, with closed loop `A − BK = (I + GX)⁻¹Ã`. Its stabilizing solution
//! exists and is unique when (A, B) is stabilizable and the symplectic pencil
//! `[[Ã, 0], [−Q̃, I]] − λ[[I, G], [0, Ãᵀ]]` has no eigenvalue on the unit circle (for `Q̃ ⪰ 0`:
//! no eigenvalue of Ã on the circle hidden from Q̃). An uncontrollable eigenvalue with
//! `|λ| ≥ 1` is [`ControlError::NotStabilizable`], a pencil eigenvalue on the circle (or a
//! doubling that does not converge because of one) [`ControlError::UnitCircle`].
//!
//! # Method
//! The structured doubling algorithm (SDA, Chu, Fan, Lin & Wang 2004): `A₀ = Ã`, `G₀ = G`,
//! `H₀ = Q̃`, and with `Wₖ = I + GₖHₖ`
//! `Aₖ₊₁ = AₖWₖ⁻¹Aₖ`, `Gₖ₊₁ = Gₖ + AₖWₖ⁻¹GₖAₖᵀ`, `Hₖ₊₁ = Hₖ + AₖᵀHₖWₖ⁻¹Aₖ`;
//! `Hₖ → X` quadratically, the error after k steps being of the order of `ρ(A − BK)^(2^k)`.
//! One LU of `Wₖ` and about seven n × n products a step: O(n³) per step, typically 5–12 steps,
//! at most `max_iter`. X is then refined by Newton–Hewer steps (Hewer 1971): with
//! `Kⱼ`, `Aⱼ = A − BKⱼ` from Xⱼ, the correction Δ solves the Stein equation
//! `AⱼᵀΔAⱼ − Δ + R(Xⱼ) = 0` ([`crate::linalg::stein`]), R the residual; steps stop at the
//! tolerance, at `refine_steps`, or after two steps without a new lowest residual, and the
//! best iterate is kept.
//!
//! When that leaves a relative residual above √ε (measured: strongly unstable single-input
//! problems, ‖X‖ of 10¹² and more, where the doubling stalls near 10⁻⁴ and the Stein solves of
//! the refinement cannot recover), X is taken from the CARE the Cayley transform makes of the
//! problem (A + I invertible to 1/√ε), solved by [`care`], and kept when its DARE residual
//! reaches √ε ([`DareRoute::CayleyCare`]; the outcome says which route gave X).
//!
//! # Evidence returned
//! X (symmetric), K, the closed-loop eigenvalues, the doubling steps, the Newton steps, and the
//! relative residual
//! `‖AᵀXA − X − (AᵀXB + N)K + Q‖_F / (‖Q‖_F + ‖A‖_F²‖X‖_F + ‖X‖_F + ‖AᵀXB + N‖_F‖K‖_F)` (the
//! sizes of the terms as computed) from the data as given. A solution whose closed loop is not
//! Schur stable is never returned: [`ControlError::NotSchurStable`].
//!
//! # Accuracy and limits
//! The attainable residual is about n·ε times the conditioning of the equation; a result with
//! relative residual above √ε is [`ControlError::NoConvergence`]. Measured limit: a
//! single-input pair whose unstable eigenvalues' squared moduli multiply to about 10⁹ or more
//! (the growth the optimal cost must undo) can leave both routes above √ε and be refused (an
//! 8-state Gaussian A scaled by 1/0.5, growth 2.9·10⁹, stops at a relative residual of
//! 2.4·10⁻³). R must be positive definite
//! (SDA needs R⁻¹; SciPy and SLICOT also accept a singular R with R + BᵀXB nonsingular).
//!
//! # References
//! E. K.-W. Chu, H.-Y. Fan, W.-W. Lin and C.-S. Wang, "Structure-preserving algorithms for
//! periodic discrete-time algebraic Riccati equations", Int. J. Control 77 (2004);
//! G. A. Hewer, "An iterative technique for the computation of the steady state gains for the
//! discrete optimal regulator", IEEE Trans. Automat. Control 16 (1971).

use faer::linalg::solvers::Solve;
use faer::{c64, Mat, MatRef, Side};

use super::riccati::{check_data, sym};
use super::{care, CareOptions, ControlError, NewtonStep};
use crate::linalg::{dense_eigenvalues, stein, LinalgError};

/// Options of [`dare`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct DareOptions {
    /// Newton refinement stops at this relative residual (default 10·n·ε).
    pub tol: Option<f64>,
    /// Doubling steps at most (default 100).
    pub max_iter: usize,
    /// Newton–Hewer refinement steps after the doubling at most (default 8; 0 for none). They
    /// stop earlier at `tol` or after two steps without a new lowest residual (the best
    /// iterate is kept); with a
    /// large reduced `Ã` (a cross term with a small R) the doubling alone can leave a relative
    /// residual of 10⁻⁴, which three steps bring to ε.
    pub refine_steps: usize,
}

impl Default for DareOptions {
    fn default() -> Self {
        DareOptions {
            tol: None,
            max_iter: 100,
            refine_steps: 8,
        }
    }
}

/// The stabilizing solution of a DARE and its evidence.
#[derive(Clone, Debug)]
pub struct DareOutcome {
    /// X, symmetric.
    pub x: Mat<f64>,
    /// K = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ) (m × n).
    pub k: Mat<f64>,
    /// Eigenvalues of A − BK (all with |λ| < 1).
    pub closed_loop_eigenvalues: Vec<c64>,
    /// Doubling steps.
    pub iterations: usize,
    /// Newton–Hewer steps taken, with their residuals (step length 1).
    pub newton_steps: Vec<NewtonStep>,
    /// The relative residual by the definition (module doc).
    pub relative_residual: f64,
    /// Which route gave X.
    pub route: DareRoute,
}

/// The route that gave a DARE solution (module doc, Method).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DareRoute {
    /// The structured doubling and Newton–Hewer refinement.
    Doubling,
    /// The Cayley-transformed CARE, solved by [`care`], when the doubling stops short of √ε.
    CayleyCare,
}

/// The data of the problem as given, with the reduction of the module doc.
struct Problem<'a> {
    a: MatRef<'a, f64>,
    b: MatRef<'a, f64>,
    q: MatRef<'a, f64>,
    r: MatRef<'a, f64>,
    cross: Option<MatRef<'a, f64>>,
    a_t: Mat<f64>,
    g: Mat<f64>,
    q_t: Mat<f64>,
}

/// Solves the DARE `AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q = 0` for its stabilizing
/// solution (module doc: reduction, method, evidence).
///
/// # Errors
/// Shapes, empty and non-finite entries ([`ControlError::Linalg`]),
/// [`ControlError::NotSymmetric`] (Q, R), [`ControlError::NotPositiveDefinite`] (R, or
/// R + BᵀXB at the computed X), [`ControlError::NotStabilizable`], [`ControlError::UnitCircle`],
/// [`ControlError::NoConvergence`], [`ControlError::NotSchurStable`].
pub fn dare(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    cross: Option<MatRef<'_, f64>>,
    opts: &DareOptions,
) -> Result<DareOutcome, ControlError> {
    check_data(
        ["DARE A", "DARE B", "DARE Q", "DARE R", "DARE N"],
        a,
        b,
        q,
        r,
        cross,
    )?;
    let p = reduce(a, b, q, r, cross)?;
    // stabilizability and the pencil's spectrum are examined only on failure (as `care` does):
    // a verified stabilizing solution proves them
    solve(&p, opts).map_err(|e| diagnose(&p, e))
}

/// The problem with the reduction of the module doc (the continuous equation's: the same Ã,
/// G, Q̃ and the same test of R).
fn reduce<'a>(
    a: MatRef<'a, f64>,
    b: MatRef<'a, f64>,
    q: MatRef<'a, f64>,
    r: MatRef<'a, f64>,
    cross: Option<MatRef<'a, f64>>,
) -> Result<Problem<'a>, ControlError> {
    let red = super::riccati::reduce(a, b, q, r, cross)?;
    Ok(Problem {
        a,
        b,
        q,
        r,
        cross,
        a_t: red.a_t,
        g: red.g,
        q_t: red.q_t,
    })
}

/// X by the doubling and Newton–Hewer refinement: X, the doubling steps, the Newton steps
/// kept, the relative residual.
fn doubling_route(
    p: &Problem<'_>,
    opts: &DareOptions,
) -> Result<(Mat<f64>, usize, Vec<NewtonStep>, f64), ControlError> {
    let n = p.a.nrows();
    let tol = opts
        .tol
        .unwrap_or(10.0 * n as f64 * f64::EPSILON)
        .max(f64::EPSILON);
    let (x0, iterations) = sda(p, opts.max_iter)?;
    // Newton from a stabilizing X is Hewer's iteration on its gain: X + Δ is the cost of K(X),
    // ⪰ the solution, and the iterates then decrease to it quadratically — so the first step may
    // raise the residual; refinement stops after two steps without a new best and keeps the best
    // (measured: on a 7-state single-input problem with ‖X‖ = 5e12 the doubling's 3.7e-8 became
    // 1.9e-6 and then stayed there: the attainable level, the best iterate is the doubling's)
    let mut x = x0;
    let mut steps = Vec::new();
    let mut res = relative_residual(p, &x)?;
    let mut best = (x.clone(), res, 0usize);
    let mut since_best = 0usize;
    while res > tol && steps.len() < opts.refine_steps && since_best < 2 {
        let Some(xn) = newton_hewer_step(p, &x)? else {
            break;
        };
        let rn = relative_residual(p, &xn)?;
        if rn.is_nan() {
            break;
        }
        steps.push(NewtonStep {
            relative_residual: rn,
            step_length: 1.0,
        });
        x = xn;
        res = rn;
        if rn < best.1 {
            best = (x.clone(), rn, steps.len());
            since_best = 0;
        } else {
            since_best += 1;
        }
    }
    let (x, res, taken) = best;
    steps.truncate(taken);
    Ok((x, iterations, steps, res))
}

/// X as the stabilizing solution of the equivalent CARE (the Cayley transform; derivation in
/// `proptests/dare.rs`): with `T = (A + I)⁻¹`, `Â = T(A − I)`, `B̂ = 2TB`, `U = −TB`,
/// `Q̂ = 2TᵀQT`, `N̂ = 2Tᵀ(QU + N)`, `R̂ = 2(R + UᵀQU + UᵀN + NᵀU)`, solved by [`care`]. `None`
/// when A + I is too near singular for the transform to keep digits (condition beyond 1/√ε)
/// or the CARE fails. X and its DARE relative residual.
fn cayley_route(p: &Problem<'_>) -> Option<(Mat<f64>, f64)> {
    let n = p.a.nrows();
    let eye = Mat::<f64>::identity(n, n);
    let ap = p.a + &eye;
    let lu = ap.partial_piv_lu();
    let t = lu.solve(&eye);
    let cond = ap.norm_l2() * t.norm_l2();
    if !(cond.is_finite() && cond < 1.0 / f64::EPSILON.sqrt()) {
        return None;
    }
    let ahat = &t * (p.a - &eye);
    let tb = &t * p.b;
    let bhat = &tb * 2.0;
    let u = &tb * -1.0;
    let mut qu_n = p.q * &u;
    let mut un = Mat::<f64>::zeros(u.ncols(), u.ncols());
    if let Some(nn) = p.cross {
        qu_n += nn;
        un = u.transpose() * nn;
    }
    let qhat = sym(&(t.transpose() * p.q * &t * 2.0));
    let nhat = t.transpose() * &qu_n * 2.0;
    let rhat = sym(&((p.r + u.transpose() * p.q * &u + &un + un.transpose()) * 2.0));
    let sol = care(
        ahat.as_ref(),
        bhat.as_ref(),
        qhat.as_ref(),
        rhat.as_ref(),
        Some(nhat.as_ref()),
        &CareOptions::default(),
    )
    .ok()?;
    let x = sym(&sol.x);
    let res = relative_residual(p, &x).ok()?;
    res.is_finite().then_some((x, res))
}

fn solve(p: &Problem<'_>, opts: &DareOptions) -> Result<DareOutcome, ControlError> {
    let n = p.a.nrows();
    let doubling = doubling_route(p, opts);
    let good = |r: f64| r <= f64::EPSILON.sqrt();
    let (x, iterations, steps, res, route) = match doubling {
        Ok((x, it, st, res)) if good(res) => (x, it, st, res, DareRoute::Doubling),
        // the doubling (or its refinement) short of √ε, or failed: the Cayley route, kept when
        // it reaches √ε
        other => match (cayley_route(p), other) {
            (Some((x, res)), _) if good(res) => (x, 0, Vec::new(), res, DareRoute::CayleyCare),
            (_, Ok((_, iterations, _, res))) => {
                if !res.is_finite() {
                    return Err(LinalgError::Overflow {
                        what: "DARE solution or residual (rescale the data)",
                        index: 0,
                    }
                    .into());
                }
                return Err(ControlError::NoConvergence {
                    what: "structured doubling with Newton-Hewer refinement (and the Cayley-transformed CARE)",
                    iterations,
                    last: res,
                });
            }
            (_, Err(e)) => return Err(e),
        },
    };
    let k = gain(p, &x)?;
    let acl = p.a - p.b * &k;
    let ev = dense_eigenvalues(acl.as_ref())?;
    let worst =
        ev.iter().copied().fold(
            c64::new(0.0, 0.0),
            |w, z| {
                if z.norm() > w.norm() {
                    z
                } else {
                    w
                }
            },
        );
    if worst.norm() >= 1.0 {
        return Err(ControlError::NotSchurStable {
            max_abs: worst.norm(),
        });
    }
    let tol_circle = circle_tol(n);
    if worst.norm() >= 1.0 - tol_circle {
        return Err(ControlError::UnitCircle {
            re: worst.re,
            im: worst.im,
            tol: tol_circle,
        });
    }
    Ok(DareOutcome {
        x,
        k,
        closed_loop_eigenvalues: ev,
        iterations,
        newton_steps: steps,
        relative_residual: res,
        route,
    })
}

/// `||λ| − 1|` at or below this counts as on the unit circle (10³ n ε, as `care`'s axis test).
fn circle_tol(n: usize) -> f64 {
    1e3 * n as f64 * f64::EPSILON
}

/// The structured doubling algorithm (module doc): (X, steps).
fn sda(p: &Problem<'_>, max_iter: usize) -> Result<(Mat<f64>, usize), ControlError> {
    let n = p.a.nrows();
    let mut ak = p.a_t.clone();
    let mut gk = p.g.clone();
    let mut hk = p.q_t.clone();
    let stop = 10.0 * n as f64 * f64::EPSILON;
    let mut last = f64::INFINITY;
    let mut stalled = 0usize;
    for it in 1..=max_iter {
        let mut w = &gk * &hk;
        for i in 0..n {
            w[(i, i)] += 1.0;
        }
        let lu = w.partial_piv_lu();
        let v1 = lu.solve(&ak);
        let v2 = lu.solve(&gk);
        let a_next = &ak * &v1;
        let g_next = sym(&(&gk + &ak * &v2 * ak.transpose()));
        let h_next = sym(&(&hk + ak.transpose() * &hk * &v1));
        let (dn, hn) = ((&h_next - &hk).norm_l2(), h_next.norm_l2());
        if !(dn.is_finite() && hn.is_finite() && a_next.norm_l2().is_finite()) {
            return Err(ControlError::NoConvergence {
                what: "structured doubling (I + G H singular or overflow)",
                iterations: it,
                last: f64::NAN,
            });
        }
        ak = a_next;
        gk = g_next;
        hk = h_next;
        let diff = if hn == 0.0 { dn } else { dn / hn };
        if diff <= stop || ak.norm_l2() == 0.0 {
            return Ok((hk, it));
        }
        // past the quadratic phase the change stops shrinking at the rounding level: the
        // iterate is as good as doubling makes it, and Newton refinement takes over
        if diff < 1e-8 && diff > 0.5 * last {
            stalled += 1;
            if stalled >= 2 {
                return Ok((hk, it));
            }
        }
        last = diff;
    }
    Err(ControlError::NoConvergence {
        what: "structured doubling",
        iterations: max_iter,
        last,
    })
}

/// `R + BᵀXB` by its Cholesky factor, or [`ControlError::NotPositiveDefinite`].
fn gain(p: &Problem<'_>, x: &Mat<f64>) -> Result<Mat<f64>, ControlError> {
    let xb = x * p.b;
    let s = sym(&(p.r + p.b.transpose() * &xb));
    let llt = s
        .llt(Side::Lower)
        .map_err(|e| ControlError::NotPositiveDefinite {
            what: "R + B^T X B",
            why: format!("Cholesky failed ({e:?})"),
        })?;
    let mut rhs = xb.transpose() * p.a;
    if let Some(nn) = p.cross {
        rhs += nn.transpose();
    }
    Ok(llt.solve(rhs))
}

/// The residual matrix `AᵀXA − X − (AᵀXB + N)K + Q` (symmetrised) with K, and the
/// denominator of the relative residual.
fn residual(p: &Problem<'_>, x: &Mat<f64>) -> Result<(Mat<f64>, Mat<f64>, f64), ControlError> {
    let k = gain(p, x)?;
    let xa = x * p.a;
    let axa = p.a.transpose() * &xa;
    let mut axb_n = xa.transpose() * p.b;
    if let Some(nn) = p.cross {
        axb_n += nn;
    }
    let res = sym(&(&axa - x - &axb_n * &k + p.q));
    let (na, nx) = (p.a.norm_l2(), x.norm_l2());
    let den = p.q.norm_l2() + na * na * nx + nx + axb_n.norm_l2() * k.norm_l2();
    Ok((res, k, den))
}

fn relative_residual(p: &Problem<'_>, x: &Mat<f64>) -> Result<f64, ControlError> {
    let (res, _, den) = residual(p, x)?;
    let num = res.norm_l2();
    Ok(if den == 0.0 { num } else { num / den })
}

/// One Newton–Hewer step: `X + Δ` with `(A − BK)ᵀΔ(A − BK) − Δ + R(X) = 0`; `None` when the
/// closed loop of X is not Schur stable (the step would not head for the stabilizing solution).
fn newton_hewer_step(p: &Problem<'_>, x: &Mat<f64>) -> Result<Option<Mat<f64>>, ControlError> {
    let (res, k, _) = residual(p, x)?;
    let acl = p.a - p.b * &k;
    let step = match stein(acl.as_ref(), res.as_ref()) {
        Ok(s) if s.spectral_radius < 1.0 => s.x,
        _ => return Ok(None),
    };
    let xn = sym(&(x + &step));
    Ok(if xn.norm_l2().is_finite() {
        Some(xn)
    } else {
        None
    })
}

/// Names the cause of a failed solve: an uncontrollable eigenvalue with `|λ| ≥ 1`, an
/// eigenvalue of the symplectic pencil on the unit circle; else the original error.
fn diagnose(p: &Problem<'_>, e: ControlError) -> ControlError {
    if matches!(e, ControlError::NotPositiveDefinite { .. }) {
        return e;
    }
    let n = p.a.nrows();
    let norm = p.a.norm_l2().max(p.b.norm_l2());
    let tol = super::pbh_factor() * n as f64 * f64::EPSILON * norm;
    if let Ok(ev) = dense_eigenvalues(p.a) {
        for z in ev {
            if z.norm() >= 1.0 - tol {
                if let Ok((margin, _)) = super::pbh_margin_at(p.a, p.b, z) {
                    if margin <= tol {
                        return ControlError::NotStabilizable {
                            re: z.re,
                            im: z.im,
                            margin,
                            tol,
                        };
                    }
                }
            }
        }
    }
    match nearest_to_circle(p) {
        Some(z) if (z.norm() - 1.0).abs() <= 1e3 * circle_tol(n) => ControlError::UnitCircle {
            re: z.re,
            im: z.im,
            tol: 1e3 * circle_tol(n),
        },
        _ => e,
    }
}

/// The eigenvalue of the symplectic pencil `M − λL`, `M = [[Ã, 0], [−Q̃, I]]`,
/// `L = [[I, G], [0, Ãᵀ]]`, nearest the unit circle: from the eigenvalues ν of
/// `(M − sL)⁻¹L` (λ = s + 1/ν) for a shift s off the circle with `M − sL` invertible.
fn nearest_to_circle(p: &Problem<'_>) -> Option<c64> {
    let n = p.a.nrows();
    let mm = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => p.a_t[(i, j)],
        (true, false) => 0.0,
        (false, true) => -p.q_t[(i - n, j)],
        (false, false) => f64::from(u8::from(i == j)),
    });
    let ll = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => f64::from(u8::from(i == j)),
        (true, false) => p.g[(i, j - n)],
        (false, true) => 0.0,
        (false, false) => p.a_t[(j - n, i - n)],
    });
    for s in [2.5, -3.25, 0.3] {
        let shifted = &mm - Mat::from_fn(2 * n, 2 * n, |i, j| s * ll[(i, j)]);
        let c = shifted.partial_piv_lu().solve(&ll);
        if !c.norm_l2().is_finite() {
            continue;
        }
        let Ok(nu) = dense_eigenvalues(c.as_ref()) else {
            continue;
        };
        return nu
            .iter()
            .filter(|v| v.norm() > f64::EPSILON * c.norm_l2())
            .map(|v| c64::new(s, 0.0) + c64::new(1.0, 0.0) / v)
            .min_by(|x, y| (x.norm() - 1.0).abs().total_cmp(&(y.norm() - 1.0).abs()));
    }
    None
}
