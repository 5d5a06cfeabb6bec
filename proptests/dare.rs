//! The discrete Riccati family against independent oracles: the DARE residual recomputed in
//! double-double from its definition; the Schur stability of the closed loop; the Cayley
//! transform to an equivalent CARE solved by `control::care`; the Stein equation against the
//! Kronecker-product dense solve; the exact solutions of the DAREX collection; and every
//! documented failure.

use faer::linalg::solvers::Solve;
use faer::Mat;
use flexspace::control::darex;
use flexspace::control::{care, dare, CareOptions, ControlError, DareOptions, DareOutcome};
use flexspace::linalg::{stein, LinalgError, SteinRoute};
use proptest::prelude::*;

use crate::common::{cases_skipping_at_most_half, gaussian, rel, skip, spd};
use crate::dd::DdMat;

fn sym(x: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(x.nrows(), x.ncols(), |i, j| 0.5 * (x[(i, j)] + x[(j, i)]))
}

fn abs(x: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)].abs())
}

/// The DARE residual of X from its definition in double-double,
/// `AᵀXA − X − (AᵀXB + N)(R + BᵀXB)⁻¹(BᵀXA + Nᵀ) + Q` (the m × m solve by Gaussian elimination
/// in double-double), from the data and X exactly as f64 holds them: every product of two
/// doubles is exact and each entry's sum of O(n + m) terms errs by O((n + m) u²) of their
/// magnitudes, so this is the residual of the returned X itself, not of an f64 evaluation.
struct DdResidual {
    /// `‖R(X)‖_F / (‖Q‖_F + ‖AᵀXA‖_F + ‖X‖_F + ‖(AᵀXB + N)K‖_F)`
    rel: f64,
    /// the same over the solver's documented denominator
    /// `‖Q‖_F + ‖A‖_F²‖X‖_F + ‖X‖_F + ‖AᵀXB + N‖_F‖K‖_F`
    rel_solver_scale: f64,
    /// that denominator
    den_solver: f64,
}

fn dd_residual(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    nn: Option<&Mat<f64>>,
    x: &Mat<f64>,
) -> DdResidual {
    let (ad, bd, qd, rd, xd) = (
        DdMat::from_mat(a.as_ref()),
        DdMat::from_mat(b.as_ref()),
        DdMat::from_mat(q.as_ref()),
        DdMat::from_mat(r.as_ref()),
        DdMat::from_mat(x.as_ref()),
    );
    let xa = xd.mul(&ad);
    let mut t = bd.transpose().mul(&xa); // BᵀXA + Nᵀ, m × n
    if let Some(nn) = nn {
        t = t.add(&DdMat::from_mat(nn.as_ref()).transpose());
    }
    let s = rd.add(&bd.transpose().mul(&xd).mul(&bd));
    let k = s.solve(&t);
    let quad = t.transpose().mul(&k);
    let axa = ad.transpose().mul(&xa);
    let res = axa.sub(&xd).sub(&quad).add(&qd);
    let (nq, na, nx) = (qd.norm_fro(), ad.norm_fro(), xd.norm_fro());
    let num = res.norm_fro();
    let den = nq + axa.norm_fro() + nx + quad.norm_fro();
    let den_solver = nq + na * na * nx + nx + t.norm_fro() * k.norm_fro();
    let ratio = |d: f64| if d == 0.0 { num } else { num / d };
    DdResidual {
        rel: ratio(den),
        rel_solver_scale: ratio(den_solver),
        den_solver,
    }
}

/// The residual check of every DARE property: the double-double residual of the returned X
/// within `100 n ε κ`, κ = max(‖X‖_F/‖Q‖_F, 1) (the amplification of the Stein operator,
/// estimated as in `riccati.rs`), and the solver's own `relative_residual` equal to the
/// definition's value on the solver's denominator up to the rounding of an f64 evaluation:
/// 8(2n + m + 2)ε(1 + cond(R + BᵀXB)) of the magnitudes of its terms,
/// `|Aᵀ||X||A| + |X| + |Q| + |AᵀXB + N| |K|` with `|K| ≤ |S⁻¹|(|Bᵀ||X||A| + |Nᵀ|)`.
fn check_residual(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    nn: Option<&Mat<f64>>,
    sol: &DareOutcome,
    what: &str,
) -> Result<(), TestCaseError> {
    let (x, n, m) = (&sol.x, a.nrows(), b.ncols());
    let d = dd_residual(a, b, q, r, nn, x);
    let kappa = (x.norm_l2() / q.norm_l2().max(f64::MIN_POSITIVE)).max(1.0);
    let bound = 100.0 * n as f64 * f64::EPSILON * kappa;
    prop_assert!(
        d.rel <= bound,
        "{}: double-double residual {:e} above {:e}",
        what,
        d.rel,
        bound
    );
    let s = sym(&(r + b.transpose() * x * b));
    let sv = s.singular_values().unwrap();
    let cond_s = sv[0] / sv[sv.len() - 1];
    let sinv =
        DdMat::from_mat(s.as_ref()).solve(&DdMat::from_mat(Mat::<f64>::identity(m, m).as_ref()));
    let sinv = Mat::from_fn(m, m, |i, j| sinv.at(i, j).to_f64().abs());
    let mut t_mag = abs(b).transpose() * abs(x) * abs(a);
    let mut axb_n = a.transpose() * x * b;
    if let Some(nn) = nn {
        t_mag += abs(nn).transpose();
        axb_n += nn;
    }
    let terms = (abs(a).transpose() * abs(x) * abs(a)).norm_l2()
        + x.norm_l2()
        + q.norm_l2()
        + (abs(&axb_n) * (&sinv * &t_mag)).norm_l2();
    let slack = 8.0 * (2 * n + m + 2) as f64 * f64::EPSILON * (1.0 + cond_s) * terms
        / d.den_solver.max(f64::MIN_POSITIVE);
    prop_assert!(
        (sol.relative_residual - d.rel_solver_scale).abs() <= slack,
        "{}: the solver reports residual {:e}, the definition gives {:e} (slack {:e})",
        what,
        sol.relative_residual,
        d.rel_solver_scale,
        slack
    );
    Ok(())
}

/// The default DARE, or a counted skip when it is refused on a pair within 1e-3 of losing a
/// mode (its weakest modal certificate below 1e-3): no accurate X exists to return there. Any
/// other error fails the case.
fn dare_or_skip(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    nn: Option<&Mat<f64>>,
) -> Result<DareOutcome, TestCaseError> {
    match dare(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        nn.map(|n| n.as_ref()),
        &DareOptions::default(),
    ) {
        Ok(s) => Ok(s),
        Err(
            e @ (ControlError::UnitCircle { .. }
            | ControlError::NoConvergence { .. }
            | ControlError::NotSchurStable { .. }
            | ControlError::NotPositiveDefinite {
                what: "R + B^T X B",
                ..
            }),
        ) => {
            let c =
                flexspace::control::controllability(a.as_ref(), b.as_ref(), &Default::default())
                    .unwrap();
            let cert = c.min_modal_certificate.unwrap_or(0.0);
            // the product of the unstable moduli squared: the growth the optimal cost must
            // undo, a lower estimate of ‖X‖/‖Q‖ for a single input (measured: 6 states, one
            // input, |λ| from 58 to 108, product 4e23 — SciPy's and SLICOT's solutions have
            // relative residual 0.12 and do not stabilize; 7 states, one input, |λ| from 2.8 to
            // 13, product 6.5e11: SciPy's residual 3.4e-7, SLICOT's 2.1e-8, ours 3.7e-8 is
            // refused as above √ε)
            let growth: f64 = flexspace::linalg::dense_eigenvalues(a.as_ref())
                .unwrap()
                .iter()
                .map(|z| z.norm().max(1.0).powi(2))
                .product();
            // the documented limit (`control::dare`): growth from about 1e9 (seen: n = 8,
            // m = 1, seed 416389192017921016 scaled by 1/0.5, growth 2.9e9, residual 2.4e-3)
            prop_assert!(
                cert < 1e-3 || growth > 1e9,
                "{e} on a pair whose weakest mode has certificate {cert:e} (growth {growth:e})"
            );
            Err(skip(
                "a pair within 1e-3 of losing a mode, or too unstable for f64",
            ))
        }
        Err(e) => Err(TestCaseError::fail(format!("{e}"))),
    }
}

/// Q and N with `[[Q, N], [Nᵀ, R]] ≻ 0`: `Q = N R⁻¹ Nᵀ + Q₀`, Q₀ ≻ 0.
fn cost_with_cross(n: usize, m: usize, seed: u64, r: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
    let nn = Mat::from_fn(n, m, |i, j| 0.5 * gaussian(n, m, seed ^ 4)[(i, j)]);
    let rn = r
        .llt(faer::Side::Lower)
        .unwrap()
        .solve(nn.transpose().to_owned());
    (sym(&(&nn * &rn + spd(n, seed ^ 2, 0.1))), nn)
}

/// The closed loop is Schur stable, and X is the cost of its gain: X solves the Stein equation
/// `(A − BK)ᵀX(A − BK) − X + Q − NK − KᵀNᵀ + KᵀRK = 0` (Hewer's identity), solved here by
/// `linalg::stein`.
fn check_closed_loop(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    nn: Option<&Mat<f64>>,
    sol: &DareOutcome,
) -> Result<(), TestCaseError> {
    let acl = a - b * &sol.k;
    let ev = flexspace::linalg::dense_eigenvalues(acl.as_ref()).unwrap();
    let rho = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
    prop_assert!(rho < 1.0, "closed loop spectral radius {rho}");
    prop_assert!(sol.closed_loop_eigenvalues.iter().all(|z| z.norm() < 1.0));
    let mut cost = q + sol.k.transpose() * r * &sol.k;
    if let Some(nn) = nn {
        let nk = nn * &sol.k;
        cost = cost - &nk - nk.transpose();
    }
    let xs = stein(acl.as_ref(), sym(&cost).as_ref()).unwrap().x;
    let kappa = (sol.x.norm_l2() / q.norm_l2()).max(1.0) / (1.0 - rho).max(1e-3);
    let fwd = (1e4 * a.nrows() as f64 * f64::EPSILON * kappa).max(1e-11);
    prop_assert!(
        rel(&xs, &sol.x) <= fwd,
        "Hewer identity off by {:e} (bound {:e})",
        rel(&xs, &sol.x),
        fwd
    );
    Ok(())
}

/// The CARE equivalent to a DARE under the Cayley transform, for A + I invertible.
///
/// Derivation. For x⁺ = Ax + Bu and symmetric X, `x⁺ᵀXx⁺ − xᵀXx = pᵀXs` with s = x⁺ + x,
/// p = x⁺ − x. With T = (A + I)⁻¹: s = (A + I)x + Bu, so x = T(s − Bu), and
/// p = (A − I)x + Bu = Âs + B̂u with `Â = T(A − I)`, `B̂ = (I − Â)B = 2TB`. Writing z = s,
/// v = u, the change of variables `[x; u] = L[z; v]`, `L = [[T, U], [0, I]]`, U = −TB, turns
/// the DARE's quadratic form `M_d(X) = [Aᵀ; Bᵀ]X[A, B] − diag(X, 0) + [[Q, N], [Nᵀ, R]]` into
/// `LᵀM_d(X)L = ½M_c(X)`, `M_c(X) = [[ÂᵀX + XÂ + Q̂, XB̂ + N̂], [B̂ᵀX + N̂ᵀ, R̂]]` with
/// `Q̂ = 2TᵀQT`, `N̂ = 2Tᵀ(QU + N)`, `R̂ = 2(R + UᵀQU + UᵀN + NᵀU)` (= 2[U; I]ᵀΦ[U; I] ≻ 0 for
/// Φ = [[Q, N], [Nᵀ, R]] ≻ 0). L is invertible, so rank M_d(X) = m ⇔ rank M_c(X) = m: with
/// the (2, 2) blocks invertible, X solves the DARE iff it solves the CARE (the Schur
/// complements vanish). The kernels correspond too, `{(x, −Kx)} = L{(z, −K̂z)}`, so on it
/// z = (I + A − BK)x and ż = (A − BK − I)x: `Â − B̂K̂` is the Cayley transform of `A − BK`,
/// stable iff A − BK is Schur stable. The stabilizing solutions coincide.
struct CayleyCare {
    a: Mat<f64>,
    b: Mat<f64>,
    q: Mat<f64>,
    r: Mat<f64>,
    n: Mat<f64>,
}

fn cayley_care(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    nn: Option<&Mat<f64>>,
) -> CayleyCare {
    let n = a.nrows();
    let m = b.ncols();
    let ap = a + Mat::<f64>::identity(n, n);
    let am = a - Mat::<f64>::identity(n, n);
    let lu = ap.partial_piv_lu();
    let t = lu.solve(Mat::<f64>::identity(n, n));
    let ahat = lu.solve(&am);
    let bhat = Mat::from_fn(n, m, |i, j| 2.0 * (&t * b)[(i, j)]);
    let u = Mat::from_fn(n, m, |i, j| -0.5 * bhat[(i, j)]);
    let nn0 = nn.cloned().unwrap_or_else(|| Mat::zeros(n, m));
    let qhat = sym(&(t.transpose() * q * &t * 2.0));
    let nhat = t.transpose() * (q * &u + &nn0) * 2.0;
    let un = u.transpose() * &nn0;
    let rhat = sym(&((r + u.transpose() * q * &u + &un + un.transpose()) * 2.0));
    CayleyCare {
        a: ahat,
        b: bhat,
        q: qhat,
        r: rhat,
        n: nhat,
    }
}

/// `(I − Aᵀ ⊗ Aᵀ) vec X = vec Q` (column-major vec: vec(AᵀXA) = (Aᵀ ⊗ Aᵀ) vec X) by faer's LU.
fn kronecker_stein(a: &Mat<f64>, q: &Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    let nn = n * n;
    // row (i + n j) of Aᵀ ⊗ Aᵀ, column (k + n l): (Aᵀ)_{j l} (Aᵀ)_{i k} = a_{l j} a_{k i}
    let k = Mat::from_fn(nn, nn, |r, c| {
        let (i, j, kk, l) = (r % n, r / n, c % n, c / n);
        f64::from(u8::from(r == c)) - a[(l, j)] * a[(kk, i)]
    });
    let rhs = Mat::from_fn(nn, 1, |r, _| q[(r % n, r / n)]);
    let v = k.partial_piv_lu().solve(&rhs);
    Mat::from_fn(n, n, |i, j| v[(i + n * j, 0)])
}

/// The Stein residual in double-double over `‖AᵀXA‖ + ‖X‖ + ‖Q‖`.
fn dd_stein_residual(a: &Mat<f64>, q: &Mat<f64>, x: &Mat<f64>) -> f64 {
    let (ad, qd, xd) = (
        DdMat::from_mat(a.as_ref()),
        DdMat::from_mat(q.as_ref()),
        DdMat::from_mat(x.as_ref()),
    );
    let axa = ad.transpose().mul(&xd).mul(&ad);
    let res = axa.sub(&xd).add(&qd);
    let den = axa.norm_fro() + xd.norm_fro() + qd.norm_fro();
    if den == 0.0 {
        res.norm_fro()
    } else {
        res.norm_fro() / den
    }
}

fn spectral_radius(a: &Mat<f64>) -> f64 {
    flexspace::linalg::dense_eigenvalues(a.as_ref())
        .unwrap()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(48))]

    /// Scalar DARE a²x − x − (abx)²/(r + b²x) + q = 0: times (r + b²x)/r it is
    /// gx² − Tx − q = 0 with g = b²/r, T = a² − 1 + qg, whose positive (stabilizing) root is
    /// x = (T + √(T² + 4gq))/(2g).
    #[test]
    fn scalar_closed_form(a in -1e2f64..1e2, b in 1e-2f64..1e2, q in 1e-3f64..1e3, r in 1e-3f64..1e3) {
        let g = b * b / r;
        let t = q * g + a * a - 1.0;
        // the positive root, written without cancellation
        let want = if t >= 0.0 { (t + (t * t + 4.0 * g * q).sqrt()) / (2.0 * g) } else { 2.0 * q / ((t * t + 4.0 * g * q).sqrt() - t) };
        let one = |v: f64| Mat::from_fn(1, 1, |_, _| v);
        let s = dare(one(a).as_ref(), one(b).as_ref(), one(q).as_ref(), one(r).as_ref(), None, &DareOptions::default()).unwrap();
        prop_assert!((s.x[(0, 0)] - want).abs() <= 1e-12 * want.abs(), "{} vs {}", s.x[(0, 0)], want);
        prop_assert!(s.closed_loop_eigenvalues[0].norm() < 1.0);
    }

    /// Random stabilizable problems, with and without the cross term, A scaled over five orders
    /// of magnitude and Q, R over many: the double-double residual, a Schur-stable closed loop,
    /// X ⪰ 0 its cost (Hewer's identity).
    #[test]
    fn random_problems_satisfy_the_definition(n in 1usize..12, m in 1usize..4, seed in any::<u64>(), scale in -3i32..2, wscale in -40i32..40, cross in any::<bool>()) {
        let s = 10f64.powi(scale) / (n as f64).sqrt();
        let a = Mat::from_fn(n, n, |i, j| s * gaussian(n, n, seed)[(i, j)]);
        let b = gaussian(n, m, seed ^ 1);
        // the whole weight [[Q, N], [Nᵀ, R]] scaled by w (X scales with it: the conditioning
        // is unchanged, the magnitudes are not)
        let w = 2f64.powi(wscale);
        let r0 = spd(m, seed ^ 3, 0.5);
        let (q0, nn0) = if cross {
            let (q, nn) = cost_with_cross(n, m, seed, &r0);
            (q, Some(nn))
        } else {
            (spd(n, seed ^ 2, 0.1), None)
        };
        let scaled = |x: &Mat<f64>| Mat::from_fn(x.nrows(), x.ncols(), |i, j| w * x[(i, j)]);
        let (q, r, nn) = (scaled(&q0), scaled(&r0), nn0.as_ref().map(scaled));
        let sol = dare_or_skip(&a, &b, &q, &r, nn.as_ref())?;
        check_residual(&a, &b, &q, &r, nn.as_ref(), &sol, "SDA")?;
        check_closed_loop(&a, &b, &q, &r, nn.as_ref(), &sol)?;
        // X ≻ 0 (Q ≻ 0): its least eigenvalue positive, to the forward-error bound of
        // `check_closed_loop` (with ‖X‖ = 1e11 and Q of order 1e-3 an error of 1e-9 ‖X‖, which
        // the conditioning allows, is larger than X's least eigenvalue)
        let ev = sol.x.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        let acl = &a - &b * &sol.k;
        let rho = flexspace::linalg::dense_eigenvalues(acl.as_ref()).unwrap().iter().map(|z| z.norm()).fold(0.0, f64::max);
        let kappa = (sol.x.norm_l2() / q.norm_l2()).max(1.0) / (1.0 - rho).max(1e-3);
        let floor = -(1e4 * n as f64 * f64::EPSILON * kappa).max(1e-11) * sol.x.norm_l2();
        prop_assert!(ev[0] > floor, "X not positive definite: least eigenvalue {:e} (rounding {:e})", ev[0], floor);
    }

    /// The Cayley transform: the CARE of the bilinearly transformed problem (derivation at
    /// `CayleyCare`), solved by `control::care`, has the DARE's stabilizing X.
    #[test]
    fn cayley_transformed_care_has_the_same_solution(n in 1usize..9, m in 1usize..3, seed in any::<u64>(), cross in any::<bool>()) {
        let a = gaussian(n, n, seed);
        let b = gaussian(n, m, seed ^ 1);
        let r = spd(m, seed ^ 3, 0.5);
        let (q, nn) = if cross {
            let (q, nn) = cost_with_cross(n, m, seed, &r);
            (q, Some(nn))
        } else {
            (spd(n, seed ^ 2, 0.1), None)
        };
        // A + I well away from singular (else the transform itself loses the digits compared)
        let sv = (&a + Mat::<f64>::identity(n, n)).singular_values().unwrap();
        let cond = sv[0] / sv[n - 1];
        if cond > 1e4 {
            return Err(skip("A + I near singular"));
        }
        let d = dare_or_skip(&a, &b, &q, &r, nn.as_ref())?;
        if d.route != flexspace::control::DareRoute::Doubling {
            // X came from this very transform: comparing would check the code with itself
            return Err(skip("the DARE took its Cayley route"));
        }
        let c = cayley_care(&a, &b, &q, &r, nn.as_ref());
        let cs = match care(c.a.as_ref(), c.b.as_ref(), c.q.as_ref(), c.r.as_ref(), Some(c.n.as_ref()), &CareOptions::default()) {
            Ok(s) => s,
            Err(e) => return Err(TestCaseError::fail(format!("transformed CARE: {e}"))),
        };
        let kappa = (d.x.norm_l2() / q.norm_l2()).max(1.0) * cond;
        let tol = (1e3 * n as f64 * f64::EPSILON * kappa).max(1e-11);
        prop_assert!(rel(&cs.x, &d.x) <= tol, "DARE and transformed CARE differ by {:e} (tol {:e})", rel(&cs.x, &d.x), tol);
    }

    /// Stein equation, Schur-stable A: the Smith route, its double-double residual, and the
    /// Kronecker-product dense solve as oracle.
    #[test]
    fn stein_stable_route_against_kronecker(n in 1usize..12, seed in any::<u64>(), radius in 0.0f64..0.999, qscale in -100i32..100) {
        let g = gaussian(n, n, seed);
        let rho = spectral_radius(&g).max(f64::MIN_POSITIVE);
        let a = Mat::from_fn(n, n, |i, j| radius / rho * g[(i, j)]);
        let q = Mat::from_fn(n, n, |i, j| 2f64.powi(qscale) * spd(n, seed ^ 2, 0.1)[(i, j)]);
        let s = stein(a.as_ref(), q.as_ref()).unwrap();
        prop_assert!(matches!(s.route, SteinRoute::Smith { .. }), "{:?}", s.route);
        let sep = 1.0 - radius * radius;
        let bound = 100.0 * n as f64 * f64::EPSILON / sep.max(1e-3);
        let d = dd_stein_residual(&a, &q, &s.x);
        prop_assert!(d <= bound, "double-double residual {:e} above {:e}", d, bound);
        prop_assert!(s.relative_residual <= bound);
        let k = kronecker_stein(&a, &q);
        let kappa = (s.x.norm_l2() / q.norm_l2()).max(1.0);
        let fwd = (1e3 * n as f64 * f64::EPSILON * kappa).max(1e-12);
        prop_assert!(rel(&s.x, &k) <= fwd, "Smith and Kronecker differ by {:e} (bound {:e})", rel(&s.x, &k), fwd);
    }

    /// Stein equation, A with eigenvalues outside the unit circle: the Cayley route, its
    /// double-double residual, and the Kronecker-product solve.
    #[test]
    fn stein_unstable_route_against_kronecker(n in 1usize..10, seed in any::<u64>(), radius in 1.05f64..4.0) {
        let g = gaussian(n, n, seed);
        let rho = spectral_radius(&g).max(f64::MIN_POSITIVE);
        let a = Mat::from_fn(n, n, |i, j| radius / rho * g[(i, j)]);
        let q = spd(n, seed ^ 2, 0.1);
        let ev = flexspace::linalg::dense_eigenvalues(a.as_ref()).unwrap();
        let mut gap = f64::INFINITY;
        for i in 0..n {
            for j in i..n {
                gap = gap.min((ev[i] * ev[j] - faer::c64::new(1.0, 0.0)).norm());
            }
        }
        let cond = {
            let sv = (&a + Mat::<f64>::identity(n, n)).singular_values().unwrap();
            sv[0] / sv[n - 1]
        };
        if gap < 1e-2 || cond > 1e4 {
            return Err(skip("a pair of eigenvalues with product near 1, or A near -I"));
        }
        let s = stein(a.as_ref(), q.as_ref()).unwrap();
        prop_assert!(matches!(s.route, SteinRoute::Cayley { .. }), "{:?}", s.route);
        let kappa = (s.x.norm_l2() / q.norm_l2()).max(1.0) * cond / gap;
        let bound = 100.0 * n as f64 * f64::EPSILON * kappa;
        let d = dd_stein_residual(&a, &q, &s.x);
        prop_assert!(d <= bound, "double-double residual {:e} above {:e}", d, bound);
        let k = kronecker_stein(&a, &q);
        let fwd = (1e2 * bound).max(1e-12);
        prop_assert!(rel(&s.x, &k) <= fwd, "Cayley and Kronecker differ by {:e} (bound {:e})", rel(&s.x, &k), fwd);
    }
}

/// The exact X of each DAREX example satisfies its equation (double-double residual at the
/// rounding of X's entries), and `dare` reproduces it to the forward error the example's
/// conditioning allows.
#[test]
fn darex_exact_solutions() {
    let cases: Vec<(String, darex::DarexExample, f64)> = vec![
        ("1.3".into(), darex::example_1_3(), 1e-14),
        (
            "2.1 r=1e-6".into(),
            darex::example_2_1(1e-6).unwrap(),
            1e-13,
        ),
        ("2.1 r=1".into(), darex::example_2_1(1.0).unwrap(), 1e-13),
        // cond grows like r: measured 5.4e-14 here (SciPy 3.2e-10, SB02OD 2.6e-12)
        ("2.1 r=1e6".into(), darex::example_2_1(1e6).unwrap(), 1e-12),
        (
            "2.3 eps=1e-6".into(),
            darex::example_2_3(1e-6).unwrap(),
            1e-14,
        ),
        ("2.3 eps=1".into(), darex::example_2_3(1.0).unwrap(), 1e-14),
        (
            "2.3 eps=1e6".into(),
            darex::example_2_3(1e6).unwrap(),
            1e-13,
        ),
        (
            "2.4 eps=1e-6".into(),
            darex::example_2_4(1e-6).unwrap(),
            1e-13,
        ),
        ("2.4 eps=1".into(), darex::example_2_4(1.0).unwrap(), 1e-13),
        (
            "2.4 eps=1e6".into(),
            darex::example_2_4(1e6).unwrap(),
            1e-12,
        ),
        (
            "2.5 tau=1e2".into(),
            darex::example_2_5(1e2, 1.0, 1.0, 0.25).unwrap(),
            1e-12,
        ),
        // the default τ = 1e8: the pole α = 1 − 1e-8 and β = 1e-8 make X₁₁ ≈ 1e8 sensitive
        // to ε·1e8 (SciPy's forward error 1.8e-8)
        (
            "2.5 tau=1e8".into(),
            darex::example_2_5(1e8, 1.0, 1.0, 0.25).unwrap(),
            1e-7,
        ),
        ("4.1 n=5".into(), darex::example_4_1(5, 1.0).unwrap(), 1e-14),
        (
            "4.1 n=20 r=0.01".into(),
            darex::example_4_1(20, 0.01).unwrap(),
            1e-13,
        ),
        (
            "4.1 n=100".into(),
            darex::example_4_1(100, 1.0).unwrap(),
            1e-12,
        ),
    ];
    for (name, ex, tol) in cases {
        let d = dd_residual(&ex.a, &ex.b, &ex.q, &ex.r, None, &ex.x);
        assert!(
            d.rel <= 1e-15,
            "DAREX {name}: the exact X has residual {:e}",
            d.rel
        );
        let s = dare(
            ex.a.as_ref(),
            ex.b.as_ref(),
            ex.q.as_ref(),
            ex.r.as_ref(),
            None,
            &DareOptions::default(),
        )
        .unwrap_or_else(|e| panic!("DAREX {name}: {e}"));
        let fwd = rel(&s.x, &ex.x);
        assert!(
            fwd <= tol,
            "DAREX {name}: forward error {fwd:e} above {tol:e}"
        );
        assert!(
            s.closed_loop_eigenvalues.iter().all(|z| z.norm() < 1.0),
            "DAREX {name}"
        );
    }
    // the generators' own refusals
    assert!(darex::example_2_1(0.0).is_err());
    assert!(darex::example_2_3(f64::NAN).is_err());
    assert!(darex::example_2_4(-1.0).is_err());
    assert!(darex::example_2_5(0.0, 1.0, 1.0, 0.25).is_err());
    assert!(darex::example_4_1(0, 1.0).is_err());
}

#[test]
fn documented_failures_are_typed_errors() {
    let i2 = Mat::<f64>::identity(2, 2);
    let one = Mat::from_fn(1, 1, |_, _| 1.0);
    let opts = DareOptions::default();
    let run = |a: &Mat<f64>, b: &Mat<f64>, q: &Mat<f64>, r: &Mat<f64>| {
        dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &opts)
    };
    // not stabilizable: B does not reach the unstable state λ = 2
    let a_unstable = Mat::from_fn(2, 2, |i, j| if i == j { [2.0, 0.5][i] } else { 0.0 });
    let b2 = Mat::from_fn(2, 1, |i, _| if i == 1 { 1.0 } else { 0.0 });
    let e = run(&a_unstable, &b2, &i2, &one).unwrap_err();
    assert!(matches!(e, ControlError::NotStabilizable { .. }), "{e}");
    // a rotation with no cost on it: pencil eigenvalues on the unit circle
    let (c, s) = (0.6f64, 0.8f64);
    let rot = Mat::from_fn(2, 2, |i, j| [[c, -s], [s, c]][i][j]);
    let b_all = Mat::from_fn(2, 1, |_, _| 1.0);
    let zero = Mat::<f64>::zeros(2, 2);
    let e = run(&rot, &b_all, &zero, &one).unwrap_err();
    assert!(matches!(e, ControlError::UnitCircle { .. }), "{e}");
    // R not positive definite
    let mone = Mat::from_fn(1, 1, |_, _| -1.0);
    let e = run(&rot, &b_all, &i2, &mone).unwrap_err();
    assert!(matches!(e, ControlError::NotPositiveDefinite { .. }), "{e}");
    // Q not symmetric, NaN, shapes, empty
    let qns = Mat::from_fn(2, 2, |i, j| if i <= j { 1.0 } else { 0.0 });
    assert!(matches!(
        run(&rot, &b_all, &qns, &one),
        Err(ControlError::NotSymmetric { .. })
    ));
    let nan = Mat::from_fn(2, 2, |i, j| if i == 0 && j == 0 { f64::NAN } else { 0.0 });
    assert!(matches!(
        run(&nan, &b_all, &i2, &one),
        Err(ControlError::Linalg(LinalgError::NonFinite { .. }))
    ));
    let inf_q = Mat::from_fn(
        2,
        2,
        |i, j| if i == 1 && j == 1 { f64::INFINITY } else { 0.0 },
    );
    assert!(matches!(
        run(&rot, &b_all, &inf_q, &one),
        Err(ControlError::Linalg(LinalgError::NonFinite { .. }))
    ));
    assert!(matches!(
        run(&rot, &i2, &i2, &one),
        Err(ControlError::Linalg(LinalgError::ShapeMismatch { .. }))
    ));
    let rect = Mat::<f64>::zeros(2, 3);
    assert!(matches!(
        run(&rect, &b_all, &i2, &one),
        Err(ControlError::Linalg(LinalgError::NotSquare { .. }))
    ));
    let bad_n = Mat::<f64>::zeros(3, 1);
    assert!(matches!(
        dare(
            rot.as_ref(),
            b_all.as_ref(),
            i2.as_ref(),
            one.as_ref(),
            Some(bad_n.as_ref()),
            &opts
        ),
        Err(ControlError::Linalg(LinalgError::ShapeMismatch { .. }))
    ));
    let empty = Mat::<f64>::zeros(0, 0);
    assert!(matches!(
        run(&empty, &Mat::<f64>::zeros(0, 1), &empty, &one),
        Err(ControlError::Linalg(LinalgError::Empty { .. }))
    ));
    assert!(matches!(
        run(
            &rot,
            &Mat::<f64>::zeros(2, 0),
            &i2,
            &Mat::<f64>::zeros(0, 0)
        ),
        Err(ControlError::Linalg(LinalgError::Empty { .. }))
    ));
    // Stein: singular (eigenvalues ±1, or a pair λ, 1/λ), shapes, NaN, asymmetric Q, empty
    let pair = Mat::from_fn(2, 2, |i, j| if i == j { [2.0, 0.5][i] } else { 0.0 });
    for a in [
        i2.clone(),
        Mat::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.0 }),
        pair,
    ] {
        assert!(matches!(
            stein(a.as_ref(), i2.as_ref()),
            Err(LinalgError::Singular { .. })
        ));
    }
    let half = Mat::from_fn(2, 2, |i, j| if i == j { 0.5 } else { 0.0 });
    assert!(matches!(
        stein(half.as_ref(), qns.as_ref()),
        Err(LinalgError::ShapeMismatch { .. })
    ));
    assert!(matches!(
        stein(half.as_ref(), one.as_ref()),
        Err(LinalgError::ShapeMismatch { .. })
    ));
    assert!(matches!(
        stein(nan.as_ref(), i2.as_ref()),
        Err(LinalgError::NonFinite { .. })
    ));
    assert!(matches!(
        stein(rect.as_ref(), i2.as_ref()),
        Err(LinalgError::NotSquare { .. })
    ));
    assert!(matches!(
        stein(empty.as_ref(), empty.as_ref()),
        Err(LinalgError::Empty { .. })
    ));
    // a scalar Stein equation: a²x − x + q = 0, x = q/(1 − a²), both routes
    for a in [0.5, 3.0] {
        let s = stein(Mat::from_fn(1, 1, |_, _| a).as_ref(), one.as_ref()).unwrap();
        let want = 1.0 / (1.0 - a * a);
        assert!(
            (s.x[(0, 0)] - want).abs() <= 1e-15 * want.abs(),
            "{a}: {}",
            s.x[(0, 0)]
        );
    }
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(48))]

    /// A prescribed stability radius ρ: the closed-loop eigenvalues of A − BK, computed by the
    /// test from the returned K, all lie inside |λ| < ρ, and K is optimal for the weighted cost
    /// — its X solves the scaled DARE, whose residual the test recomputes in double-double.
    #[test]
    fn a_prescribed_radius_holds_every_closed_loop_eigenvalue(n in 1usize..9, m in 1usize..3, seed in any::<u64>(), radius in 0.5f64..1.5) {
        let a = gaussian(n, n, seed);
        let b = gaussian(n, m, seed ^ 1);
        let q = spd(n, seed ^ 2, 0.1);
        let r = spd(m, seed ^ 3, 0.5);
        // ρ from 0.5: below it A/ρ of a Gaussian A is unstable enough (moduli² multiplying to
        // 2e9 at ρ = 0.2, n = 8, one input) that neither of the DARE's routes reaches √ε —
        // the solver's limits are the business of `random_problems_satisfy_the_definition`
        let (sa, sb) = (&a / radius, &b / radius);
        // the refusals of the scaled problem are judged like any other DARE's
        dare_or_skip(&sa, &sb, &q, &r, None)?;
        let sol = flexspace::control::prescribed_stability_discrete(
            a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), radius, &DareOptions::default(),
        ).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let ev = flexspace::linalg::dense_eigenvalues((&a - &b * &sol.k).as_ref()).unwrap();
        let worst = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
        prop_assert!(worst < radius, "closed-loop |λ| {worst} not below ρ = {radius}");
        check_residual(&sa, &sb, &q, &r, None, &sol, "scaled DARE")?;
    }
}
