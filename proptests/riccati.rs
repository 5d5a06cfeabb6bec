//! The Riccati solvers against independent oracles: the scalar closed form; the definition of
//! the residual; the closed-loop Lyapunov identity (A − BK)ᵀX + X(A − BK) + Q + KᵀRK = 0 solved
//! by Bartels–Stewart; the two methods against each other; the cross term against the
//! equivalent problem without it; scaling X(αQ, αR) = αX; and every documented failure.

use faer::Mat;
use flexspace::control::{care, CareOptions, CareOutcome, ControlError};
use flexspace::linalg::lyapunov;
use proptest::prelude::*;

use crate::common::{cases, cases_skipping_at_most_half, gaussian, rel, skip, spd};
use crate::dd::DdMat;

/// The CARE residual of a returned X recomputed from its definition,
/// `R(X) = AᵀX + XA − (XB + N) R⁻¹ (BᵀX + Nᵀ) + Q`, in double-double arithmetic (R⁻¹ applied by
/// Gaussian elimination in double-double), from the data and X exactly as f64 holds them. Every
/// product of two doubles is exact in double-double and each sum of the at most 2n + m terms of
/// an entry errs by ≈ (2n + m) u² of their magnitudes, so this is the residual of the returned
/// X itself to about 30 digits: the rounding of an f64 evaluation (≈ nε of the terms, the size
/// of the residuals being judged) is not in it.
struct DdResidual {
    /// `‖R(X)‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖(XB + N)R⁻¹(BᵀX + Nᵀ)‖_F)`
    rel: f64,
    /// the same residual over the solver's documented denominator
    /// `‖Q‖_F + 2‖A‖_F‖X‖_F + ‖XB + N‖_F‖K‖_F`, K = R⁻¹(BᵀX + Nᵀ)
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
    let mut xb_n = xd.mul(&bd);
    if let Some(nn) = nn {
        xb_n = xb_n.add(&DdMat::from_mat(nn.as_ref()));
    }
    let k = rd.solve(&xb_n.transpose()); // R⁻¹(BᵀX + Nᵀ), m × n
    let quad = xb_n.mul(&k);
    let atx = ad.transpose().mul(&xd);
    let res = atx.add(&xd.mul(&ad)).sub(&quad).add(&qd);
    let (nq, na, nx) = (qd.norm_fro(), ad.norm_fro(), xd.norm_fro());
    let num = res.norm_fro();
    let den = nq + 2.0 * na * nx + quad.norm_fro();
    let den_solver = nq + 2.0 * na * nx + xb_n.norm_fro() * k.norm_fro();
    let ratio = |d: f64| if d == 0.0 { num } else { num / d };
    DdResidual {
        rel: ratio(den),
        rel_solver_scale: ratio(den_solver),
        den_solver,
    }
}

/// The residual check of every CARE property: the double-double residual of the returned X
/// within `100 n ε κ`, κ = max(‖X‖_F/‖Q‖_F, 1) — n·ε times the Lyapunov operator's
/// amplification, estimated by ‖X‖/‖Q‖ (1 for well-conditioned problems; 10⁷ for a 7-state
/// single-input pair with A ~ 10⁻³, whose closed-loop poles sit near 10⁻³). The solver's own
/// `relative_residual` (an f64 evaluation over its own denominator) is then only compared with
/// the independent value: they may differ by the rounding of an f64 evaluation, γ =
/// (2n + m + 2)ε of the magnitudes of its terms, `2|Aᵀ||X| + |Q| + |XB + N| |K|` with
/// `|K| ≤ |R⁻¹|(|Bᵀ||X| + |Nᵀ|)` — K = (R⁻¹Bᵀ)X + R⁻¹Nᵀ rounds at ε of those magnitudes, not
/// of K, when BᵀX cancels (large X) — and by cond(R) ε for R⁻¹, all taken 8×.
fn check_residual(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    nn: Option<&Mat<f64>>,
    sol: &CareOutcome,
    what: &str,
) -> Result<(), TestCaseError> {
    let (x, solver) = (&sol.x, sol.relative_residual);
    let n = a.nrows();
    let m = b.ncols();
    let d = dd_residual(a, b, q, r, nn, x);
    let kappa = (x.norm_l2() / q.norm_l2()).max(1.0);
    let bound = 100.0 * n as f64 * f64::EPSILON * kappa;
    prop_assert!(
        d.rel <= bound,
        "{}: double-double residual {:e} above {:e}",
        what,
        d.rel,
        bound
    );
    let sv = r.singular_values().unwrap();
    let cond_r = sv[0] / sv[sv.len() - 1];
    let abs = |x: &Mat<f64>| Mat::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)].abs());
    let rinv =
        DdMat::from_mat(r.as_ref()).solve(&DdMat::from_mat(Mat::<f64>::identity(m, m).as_ref()));
    let rinv = Mat::from_fn(m, m, |i, j| rinv.at(i, j).to_f64().abs());
    let xb_n = match nn {
        Some(nn) => x * b + nn,
        None => x * b,
    };
    let mut kmag = &rinv * abs(b).transpose() * abs(x);
    if let Some(nn) = nn {
        kmag += &rinv * abs(nn).transpose();
    }
    let terms = 2.0 * (abs(a).transpose() * abs(x)).norm_l2()
        + q.norm_l2()
        + (abs(&xb_n) * &kmag).norm_l2();
    let slack = 8.0 * (2 * n + m + 2) as f64 * f64::EPSILON * (1.0 + cond_r) * terms
        / d.den_solver.max(f64::MIN_POSITIVE);
    prop_assert!(
        (solver - d.rel_solver_scale).abs() <= slack,
        "{}: the solver reports residual {:e}, the definition gives {:e} (slack {:e})",
        what,
        solver,
        d.rel_solver_scale,
        slack
    );
    Ok(())
}

/// The default CARE, or a counted skip when it is refused on a pair within 1e-3 of losing a
/// mode (its weakest modal certificate, by `controllability`, below 1e-3): there is no
/// accurate X to return there. Any other error fails the case.
fn care_or_skip(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<flexspace::control::CareOutcome, TestCaseError> {
    match care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        n.map(|n| n.as_ref()),
        &CareOptions::default(),
    ) {
        Ok(s) => Ok(s),
        Err(e @ (ControlError::SignStalled { .. } | ControlError::NoConvergence { .. })) => {
            let c =
                flexspace::control::controllability(a.as_ref(), b.as_ref(), &Default::default())
                    .unwrap();
            let cert = c.min_modal_certificate.unwrap_or(0.0);
            prop_assert!(
                cert < 1e-3,
                "{e} on a pair whose weakest mode has certificate {cert:e}"
            );
            Err(skip("a pair within 1e-3 of losing a mode"))
        }
        Err(e) => Err(TestCaseError::fail(format!("{e}"))),
    }
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(48))]

    /// Scalar CARE 2ax − gx² + q = 0: the stabilizing root x = (a + √(a² + gq))/g.
    #[test]
    fn scalar_closed_form(a in -1e3f64..1e3, b in 1e-3f64..1e2, q in 1e-6f64..1e3, r in 1e-3f64..1e3) {
        let g = b * b / r;
        let want = if a >= 0.0 { (a + (a * a + g * q).sqrt()) / g } else { q / ((a * a + g * q).sqrt() - a) };
        for opts in [CareOptions::default(), CareOptions::newton_kleinman(None)] {
            let s = care(Mat::from_fn(1, 1, |_, _| a).as_ref(), Mat::from_fn(1, 1, |_, _| b).as_ref(),
                Mat::from_fn(1, 1, |_, _| q).as_ref(), Mat::from_fn(1, 1, |_, _| r).as_ref(), None, &opts).unwrap();
            prop_assert!((s.x[(0, 0)] - want).abs() <= 1e-12 * want.abs(), "{} vs {}", s.x[(0, 0)], want);
        }
    }

    /// Random stabilizable pairs with Q ≻ 0: residual at working precision, X symmetric positive
    /// definite, the closed-loop Lyapunov identity, and the two methods agree.
    #[test]
    fn random_problems_satisfy_the_definition(n in 1usize..12, m in 1usize..4, seed in any::<u64>(), scale in -3i32..4) {
        let s = 10f64.powi(scale);
        let a = Mat::from_fn(n, n, |i, j| s * gaussian(n, n, seed)[(i, j)]);
        let b = gaussian(n, m, seed ^ 1);
        let q = spd(n, seed ^ 2, 0.1);
        let r = spd(m, seed ^ 3, 0.5);
        // refused only when the pair is within 1e-3 of losing a mode (the solution's norm
        // explodes: seed 8327394951473333806, n = 10, single input, has an unstable mode with
        // PBH certificate 4e-5 and ‖X‖ ≈ 1e15, where SciPy's residual is 9e-3 and SLICOT's
        // 4.5e-2 — there is no accurate X to return)
        let sol = care_or_skip(&a, &b, &q, &r, None)?;
        // attainable: n·ε times the Lyapunov operator's amplification, estimated by ‖X‖/‖Q‖
        // (1 for well-conditioned problems; 10⁷ for a 7-state single-input pair with A ~ 10⁻³,
        // whose closed-loop poles sit near 10⁻³)
        let kappa = (sol.x.norm_l2() / q.norm_l2()).max(1.0);
        check_residual(&a, &b, &q, &r, None, &sol, "sign")?;
        prop_assert!(sol.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        prop_assert!(sol.x.llt(faer::Side::Lower).is_ok(), "X not positive definite");
        // closed-loop identity: X solves (A − BK)ᵀX + X(A − BK) + Q + KᵀRK = 0
        let acl = &a - &b * &sol.k;
        let cost = &q + sol.k.transpose() * &r * &sol.k;
        let costs = Mat::from_fn(n, n, |i, j| 0.5 * (cost[(i, j)] + cost[(j, i)]));
        let xl = lyapunov(acl.as_ref(), costs.as_ref()).unwrap().x;
        // forward differences: the same amplification, once more
        let fwd = (1e4 * n as f64 * f64::EPSILON * kappa).max(1e-11);
        prop_assert!(rel(&sol.x, &xl) <= fwd, "Lyapunov identity off by {:e} (bound {:e})", rel(&sol.x, &xl), fwd);
        let nk = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &CareOptions::newton_kleinman(None)).unwrap();
        check_residual(&a, &b, &q, &r, None, &nk, "Newton-Kleinman")?;
        prop_assert!(rel(&sol.x, &nk.x) <= fwd, "methods differ by {:e} (bound {:e})", rel(&sol.x, &nk.x), fwd);
        // Laub's ordered-Schur method: the same X
        let mut so = CareOptions::default();
        so.method = flexspace::control::CareMethod::Schur;
        let sc = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &so).unwrap();
        check_residual(&a, &b, &q, &r, None, &sc, "Schur")?;
        prop_assert!(rel(&sol.x, &sc.x) <= fwd, "sign and Schur differ by {:e} (bound {:e})", rel(&sol.x, &sc.x), fwd);
    }

    /// The cross term N equals the reduced problem without it: (A − BR⁻¹Nᵀ, B, Q − NR⁻¹Nᵀ, R)
    /// has the same X, and K differs by R⁻¹Nᵀ.
    #[test]
    fn cross_term_equals_its_reduction(n in 1usize..8, m in 1usize..3, seed in any::<u64>()) {
        let a = gaussian(n, n, seed);
        let b = gaussian(n, m, seed ^ 1);
        let r = spd(m, seed ^ 3, 1.0);
        let nn = Mat::from_fn(n, m, |i, j| 0.3 * gaussian(n, m, seed ^ 4)[(i, j)]);
        // Q ≥ N R⁻¹ Nᵀ + 0.1 I so that the reduced cost stays positive definite
        let rinv_nt = r.llt(faer::Side::Lower).unwrap();
        use faer::linalg::solvers::Solve;
        let rn = rinv_nt.solve(nn.transpose().to_owned());
        let mut q = &nn * &rn + spd(n, seed ^ 2, 0.1);
        q = Mat::from_fn(n, n, |i, j| 0.5 * (q[(i, j)] + q[(j, i)]));
        // refused as in `random_problems_satisfy_the_definition`, on pairs within 1e-3 of
        // losing a mode (seed 12343183400642561807, n = 6, single input: PBH certificate
        // 4.1e-7, SignStalled by the sign and Schur methods alike)
        let with = care_or_skip(&a, &b, &q, &r, Some(&nn))?;
        let a2 = &a - &b * &rn;
        let q2 = &q - &nn * &rn;
        let q2 = Mat::from_fn(n, n, |i, j| 0.5 * (q2[(i, j)] + q2[(j, i)]));
        let without = care(a2.as_ref(), b.as_ref(), q2.as_ref(), r.as_ref(), None, &CareOptions::default()).unwrap();
        prop_assert!(rel(&with.x, &without.x) <= 1e-9, "{:e}", rel(&with.x, &without.x));
        let k2 = &without.k + &rn;
        prop_assert!(rel(&with.k, &k2) <= 1e-9);
        // the bound of `random_problems_satisfy_the_definition`: 100 n ε κ, κ = ‖X‖/‖Q‖ (a fixed
        // 1e-12 failed in the PROPTEST_CASES=10000 campaign on a 7-state pair with ‖X‖ = 1.3e10:
        // residual 1.4e-12 against a κ-bound of about 1e-3)
        check_residual(&a, &b, &q, &r, Some(&nn), &with, "with N")?;
        check_residual(&a2, &b, &q2, &r, None, &without, "reduced")?;
    }

    /// X(αQ, αR) = αX (K unchanged).
    #[test]
    fn scaling_q_and_r(n in 1usize..8, seed in any::<u64>(), e in -100i32..100) {
        let alpha = 2f64.powi(e);
        let a = gaussian(n, n, seed);
        let b = gaussian(n, 2, seed ^ 1);
        let q = spd(n, seed ^ 2, 0.1);
        let r = spd(2, seed ^ 3, 1.0);
        let s1 = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &CareOptions::default()).unwrap();
        let qa = Mat::from_fn(n, n, |i, j| alpha * q[(i, j)]);
        let ra = Mat::from_fn(2, 2, |i, j| alpha * r[(i, j)]);
        let s2 = care(a.as_ref(), b.as_ref(), qa.as_ref(), ra.as_ref(), None, &CareOptions::default()).unwrap();
        let xs = Mat::from_fn(n, n, |i, j| alpha * s1.x[(i, j)]);
        check_residual(&a, &b, &q, &r, None, &s1, "unscaled")?;
        check_residual(&a, &b, &qa, &ra, None, &s2, "scaled")?;
        prop_assert!(rel(&s2.x, &xs) <= 1e-10, "{:e}", rel(&s2.x, &xs));
        prop_assert!(rel(&s2.k, &s1.k) <= 1e-10);
    }

    /// Newton–Kleinman from a poor stabilizing gain (a large multiple of a stabilizing one)
    /// converges, with the line search taking short steps at first.
    #[test]
    fn newton_kleinman_from_poor_gains(n in 2usize..8, seed in any::<u64>(), big in 10f64..1e4) {
        let a = gaussian(n, n, seed);
        let b = Mat::<f64>::identity(n, n);
        let q = spd(n, seed ^ 2, 0.1);
        let r = Mat::<f64>::identity(n, n);
        // K0 = (‖A‖ + big) I makes A − BK0 stable
        let k0 = Mat::from_fn(n, n, |i, j| if i == j { a.norm_l2() + big } else { 0.0 });
        let s = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &CareOptions::newton_kleinman(Some(k0))).unwrap();
        // the solver's stopping test is 10 n ε on its own residual: the definition's value must
        // be as small (1e-12 is 64 × that at n = 7)
        let d = dd_residual(&a, &b, &q, &r, None, &s.x);
        prop_assert!(d.rel <= 1e-12, "double-double residual {:e}", d.rel);
        check_residual(&a, &b, &q, &r, None, &s, "from a poor gain")?;
        prop_assert!(s.newton_steps.len() <= 40, "{} steps", s.newton_steps.len());
        let sign = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &CareOptions::default()).unwrap();
        prop_assert!(rel(&s.x, &sign.x) <= 1e-9);
    }
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(8))]

    /// Orders where the structured routes run (the sign iteration on J·H with Bunch–Kaufman
    /// inverses, the Newton step's Lyapunov equation by the sign function), with and without a
    /// cross term: the double-double residual, the closed loop stable by eigenvalues computed
    /// here, and Laub's ordered-Schur method (another algorithm) giving the same X.
    #[test]
    fn larger_problems_satisfy_the_definition(n in 64usize..100, wide in any::<bool>(), cross in any::<bool>(), seed in any::<u64>()) {
        let m = if wide { n / 4 } else { n / 10 };
        let a = gaussian(n, n, seed);
        let b = gaussian(n, m, seed ^ 1);
        let q = spd(n, seed ^ 2, 0.1);
        let r = spd(m, seed ^ 3, 0.5);
        // a cross term small enough to keep Q − NR⁻¹Nᵀ ⪰ 0 in the main
        let nn = cross.then(|| Mat::from_fn(n, m, |i, j| 0.05 * gaussian(n, m, seed ^ 4)[(i, j)]));
        let sol = care_or_skip(&a, &b, &q, &r, nn.as_ref())?;
        check_residual(&a, &b, &q, &r, nn.as_ref(), &sol, "sign")?;
        let acl = &a - &b * &sol.k;
        let ev = acl.eigenvalues().unwrap();
        prop_assert!(ev.iter().all(|z| z.re < 0.0), "closed loop not stable");
        let mut so = CareOptions::default();
        so.method = flexspace::control::CareMethod::Schur;
        let sc = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), nn.as_ref().map(|x| x.as_ref()), &so).unwrap();
        check_residual(&a, &b, &q, &r, nn.as_ref(), &sc, "Schur")?;
        let kappa = (sol.x.norm_l2() / q.norm_l2()).max(1.0);
        let fwd = (1e4 * n as f64 * f64::EPSILON * kappa).max(1e-11);
        prop_assert!(rel(&sol.x, &sc.x) <= fwd, "sign and Schur differ by {:e} (bound {:e})", rel(&sol.x, &sc.x), fwd);
        // on two threads: the same solution to rounding, its own residual by the definition
        let mut two = CareOptions::default();
        two.threads = flexspace::Threads::new(2);
        let par = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), nn.as_ref().map(|x| x.as_ref()), &two).unwrap();
        check_residual(&a, &b, &q, &r, nn.as_ref(), &par, "sign, two threads")?;
        prop_assert!(rel(&sol.x, &par.x) <= fwd, "one and two threads differ by {:e} (bound {:e})", rel(&sol.x, &par.x), fwd);
    }
}

#[test]
fn documented_failures_are_typed_errors() {
    let i2 = Mat::<f64>::identity(2, 2);
    let a_unstable = Mat::from_fn(2, 2, |i, j| if i == j { [1.0, -1.0][i] } else { 0.0 });
    // not stabilizable: B does not reach the unstable state
    let b = Mat::from_fn(2, 1, |i, _| if i == 1 { 1.0 } else { 0.0 });
    let one = Mat::from_fn(1, 1, |_, _| 1.0);
    let e = care(
        a_unstable.as_ref(),
        b.as_ref(),
        i2.as_ref(),
        one.as_ref(),
        None,
        &CareOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ControlError::NotStabilizable { .. }), "{e}");
    // not detectable: Q does not see a marginal (zero) eigenvalue
    let b_all = Mat::from_fn(2, 1, |_, _| 1.0);
    let q_blind = Mat::from_fn(2, 2, |i, j| if i == 1 && j == 1 { 1.0 } else { 0.0 });
    let a_marginal = Mat::from_fn(2, 2, |i, j| if i == j { [0.0, -1.0][i] } else { 0.0 });
    let e = care(
        a_marginal.as_ref(),
        b_all.as_ref(),
        q_blind.as_ref(),
        one.as_ref(),
        None,
        &CareOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ControlError::NotDetectable { .. }), "{e}");
    // an unstable mode Q does not see is reflected, not an error: λ = 1 ↦ −1
    let s = care(
        a_unstable.as_ref(),
        b_all.as_ref(),
        q_blind.as_ref(),
        one.as_ref(),
        None,
        &CareOptions::default(),
    )
    .unwrap();
    assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
    // undamped oscillator with no cost: Hamiltonian eigenvalues ±i on the axis
    let osc = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-1.0, 0.0]][i][j]);
    let zero = Mat::<f64>::zeros(2, 2);
    let e = care(
        osc.as_ref(),
        b_all.as_ref(),
        zero.as_ref(),
        one.as_ref(),
        None,
        &CareOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            ControlError::ImaginaryAxis { .. } | ControlError::NotDetectable { .. }
        ),
        "{e}"
    );
    // R not positive definite
    let mone = Mat::from_fn(1, 1, |_, _| -1.0);
    let e = care(
        osc.as_ref(),
        b_all.as_ref(),
        i2.as_ref(),
        mone.as_ref(),
        None,
        &CareOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ControlError::NotPositiveDefinite { .. }), "{e}");
    // Q not symmetric, NaN, shapes, empty
    // upper triangle and diagonal 1, lower 0
    let qns = Mat::from_fn(2, 2, |i, j| if i <= j { 1.0 } else { 0.0 });
    assert!(matches!(
        care(
            osc.as_ref(),
            b_all.as_ref(),
            qns.as_ref(),
            one.as_ref(),
            None,
            &CareOptions::default()
        ),
        Err(ControlError::NotSymmetric { .. })
    ));
    let nan = Mat::from_fn(2, 2, |i, j| if i == 0 && j == 0 { f64::NAN } else { 0.0 });
    assert!(matches!(
        care(
            nan.as_ref(),
            b_all.as_ref(),
            i2.as_ref(),
            one.as_ref(),
            None,
            &CareOptions::default()
        ),
        Err(ControlError::Linalg(_))
    ));
    assert!(matches!(
        care(
            osc.as_ref(),
            i2.as_ref(),
            i2.as_ref(),
            one.as_ref(),
            None,
            &CareOptions::default()
        ),
        Err(ControlError::Linalg(_))
    ));
    let empty = Mat::<f64>::zeros(0, 0);
    assert!(matches!(
        care(
            empty.as_ref(),
            Mat::<f64>::zeros(0, 1).as_ref(),
            empty.as_ref(),
            one.as_ref(),
            None,
            &CareOptions::default()
        ),
        Err(ControlError::Linalg(_))
    ));
    // a gain that does not stabilize
    let k_bad = Mat::from_fn(1, 2, |_, _| 0.0);
    let e = care(
        a_unstable.as_ref(),
        b_all.as_ref(),
        i2.as_ref(),
        one.as_ref(),
        None,
        &CareOptions::newton_kleinman(Some(k_bad)),
    )
    .unwrap_err();
    assert!(
        matches!(e, ControlError::InitialGainNotStabilizing { .. }),
        "{e}"
    );
}

proptest! {
    #![proptest_config(cases(48))]

    /// Pole clustering on an undamped structure with Q = 0: every closed-loop eigenvalue lands
    /// on Re λ = −2α at the open-loop frequency (the report's Chapter II §IV description).
    #[test]
    fn prescribed_stability_on_an_undamped_structure(modes in 1usize..5, m in 1usize..3, seed in any::<u64>(), alpha in 0.01f64..2.0) {
        use flexspace::control::prescribed_stability;
        let n = 2 * modes;
        // distinct frequencies 0.5, 1.3, 2.1, … (every mode controllable for generic B)
        let w: Vec<f64> = (0..modes).map(|k| 0.5 + 0.8 * k as f64).collect();
        let a = Mat::from_fn(n, n, |i, j| {
            if i < modes && j == i + modes { 1.0 } else if i >= modes && j == i - modes { -w[i - modes].powi(2) } else { 0.0 }
        });
        // every mode well excited (|b| ≥ 0.5): weakly controllable modes need huge gains, whose
        // closed-loop eigenvalues no double-precision computation places to 1e-6
        let bp = Mat::from_fn(modes, m, |i, j| {
            let g = gaussian(modes, m, seed)[(i, j)];
            g.signum() * (0.5 + g.abs())
        });
        let b = Mat::from_fn(n, m, |i, j| if i >= modes { bp[(i - modes, j)] } else { 0.0 });
        let q = Mat::<f64>::zeros(n, n);
        let r = Mat::<f64>::identity(m, m);
        let s = prescribed_stability(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), alpha, &CareOptions::default()).unwrap();
        // eigenvalues of a single-input closed loop are ill-conditioned (κ(V) grows with the
        // modes): 1e-6 of the spectrum's size, far below any wrong line (α ≥ 0.01 away), or the
        // first-order bound 100 κᵢ ε ‖A − BK‖_F of eigenvalue i where its condition number κᵢ
        // (‖left‖‖right‖ eigenvector: a row of V⁻¹ against a column of V) is larger — the
        // PROPTEST_CASES=10000 campaign found a 4-mode single-input case with κ = 3.2e6 whose
        // eigenvalue sat 9.1e-6 off the line (the fixed tolerance was 5.8e-6)
        let tol = 1e-6 * (1.0 + alpha + w[modes - 1]);
        let acl = &a - &b * &s.k;
        let eig = acl.eigen().unwrap();
        let v = eig.U();
        let vinv = {
            use faer::linalg::solvers::Solve;
            let id = Mat::<faer::c64>::from_fn(n, n, |i, j| if i == j { faer::c64::new(1.0, 0.0) } else { faer::c64::new(0.0, 0.0) });
            v.partial_piv_lu().solve(&id)
        };
        let anorm = acl.norm_l2();
        for i in 0..n {
            let z = eig.S()[i];
            let kappa = (0..n).map(|j| vinv[(i, j)].norm_sqr()).sum::<f64>().sqrt()
                * (0..n).map(|j| v[(j, i)].norm_sqr()).sum::<f64>().sqrt();
            let ti = tol.max(100.0 * kappa * f64::EPSILON * anorm);
            prop_assert!((z.re + 2.0 * alpha).abs() <= ti, "Re {} vs {} (kappa {:e}, tol {:e})", z.re, -2.0 * alpha, kappa, ti);
            prop_assert!(w.iter().any(|&wk| (z.im.abs() - wk).abs() <= ti), "Im {} not a frequency", z.im);
        }
        // the reflection rule in general: λ ↦ −2α − λ̄, here with light damping (ζω < α)
        let damp = Mat::from_fn(n, n, |i, j| a[(i, j)] - if i >= modes && i == j { 0.2 * alpha } else { 0.0 });
        let s2 = prescribed_stability(damp.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), alpha, &CareOptions::default()).unwrap();
        let open = flexspace::linalg::dense_eigenvalues(damp.as_ref()).unwrap();
        let want: Vec<faer::c64> = open.iter().map(|l| faer::c64::new(-2.0 * alpha - l.re, l.im)).collect();
        let d = crate::common::multiset_distance(&s2.closed_loop_eigenvalues, &want);
        prop_assert!(d <= tol, "reflection off by {:e}", d);
        // and every closed-loop eigenvalue is left of −α with Q ≠ 0 as well
        let s3 = prescribed_stability(a.as_ref(), b.as_ref(), Mat::<f64>::identity(n, n).as_ref(), r.as_ref(), alpha, &CareOptions::default()).unwrap();
        prop_assert!(s3.closed_loop_eigenvalues.iter().all(|z| z.re < -alpha));
    }
}

/// Regression (fuzz target `care`): A ~ 1e82 with subnormal Q returned Ok with a NaN residual
/// (products overflowed); now a typed error or a finite, accepted solution.
#[test]
fn overflowing_data_is_refused_not_returned_with_nan() {
    let a = Mat::from_fn(1, 1, |_, _| f64::from_bits(5835628281902137345));
    let bits = [12638841834658222302u64, 10925502100385711, 1];
    let b = Mat::from_fn(1, 3, |_, j| f64::from_bits(bits[j]));
    let q = Mat::from_fn(1, 1, |_, _| 2.0 * f64::from_bits(1));
    let r = Mat::from_fn(3, 3, |i, j| {
        2.0 * f64::from_bits(1) + if i == j { 1.0 } else { 0.0 }
    });
    match care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        None,
        &CareOptions::default(),
    ) {
        Ok(s) => {
            assert!(s.relative_residual.is_finite() && s.relative_residual <= f64::EPSILON.sqrt())
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// A CAREX example whose data are exact in double (the parameter a power of two) with its
/// closed-form solution (Abels & Benner 1999; the formulas of SLICOT BB01AD) evaluated here:
/// (A, B, Q, R, X).
type CarexCase = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>);

fn carex_exact(family: u8, j: i32) -> CarexCase {
    let m2 = |v: [[f64; 2]; 2]| Mat::from_fn(2, 2, |i, k| v[i][k]);
    let col = |v: [f64; 2]| Mat::from_fn(2, 1, |i, _| v[i]);
    match family {
        // 2.1: A = diag(1, −2), B = [ε; 0], Q = [1 1; 1 1], R = 1
        1 => {
            let e = 2f64.powi(-j);
            let s = (1.0 + e * e).sqrt();
            let x12 = 1.0 / (2.0 + s);
            let x = m2([
                [(1.0 + s) / e / e, x12],
                [x12, (1.0 - e * x12) * (1.0 + e * x12) / 4.0],
            ]);
            (
                m2([[1.0, 0.0], [0.0, -2.0]]),
                col([e, 0.0]),
                m2([[1.0, 1.0], [1.0, 1.0]]),
                Mat::identity(1, 1),
                x,
            )
        }
        // 2.3: A = [0 ε; 0 0], B = [0; 1], Q = I, R = 1
        3 => {
            let e = 2f64.powi(j);
            let s = (1.0 + 2.0 * e).sqrt();
            (
                m2([[0.0, e], [0.0, 0.0]]),
                col([0.0, 1.0]),
                Mat::identity(2, 2),
                Mat::identity(1, 1),
                m2([[s / e, 1.0], [1.0, s]]),
            )
        }
        // 2.4: A = [1+ε 1; 1 1+ε], B = R = I, Q = ε²I: an ill-conditioned Hamiltonian as ε → 0
        4 => {
            let e = 2f64.powi(-j);
            let t = 1.0 + e;
            let x11 = (2.0 * t + 2f64.sqrt() * ((t * t + 1.0).sqrt() + e)) / 2.0;
            let x12 = x11 / (x11 - t);
            (
                m2([[t, 1.0], [1.0, t]]),
                Mat::identity(2, 2),
                Mat::from_fn(2, 2, |i, k| if i == k { e * e } else { 0.0 }),
                Mat::identity(2, 2),
                m2([[x11, x12], [x12, x11]]),
            )
        }
        // 2.5: Hamiltonian eigenvalues ±ε ± i; X = [2 1; 1 1] for every ε
        _ => {
            let e = 2f64.powi(-j);
            let q = m2([
                [4.0 * e - 11.0, 2.0 * e - 5.0],
                [2.0 * e - 5.0, 2.0 * e - 2.0],
            ]);
            (
                m2([[3.0 - e, 1.0], [4.0, 2.0 - e]]),
                col([1.0, 1.0]),
                q,
                Mat::identity(1, 1),
                m2([[2.0, 1.0], [1.0, 1.0]]),
            )
        }
    }
}

/// A drawn CAREX case (`j` clipped to the family's exact range) and the options of method
/// 0 (sign), 1 (Schur) or 2 (Newton–Kleinman).
fn carex_draw(family: u8, j: i32, method: usize) -> (CarexCase, CareOptions) {
    let j = match family {
        3 => j,
        4 => j.min(23),
        _ => j.min(20),
    };
    let (a, b, q, r, x) = carex_exact(family, j);
    let o = match method {
        0 => CareOptions::default(),
        1 => {
            let mut o = CareOptions::default();
            o.method = flexspace::control::CareMethod::Schur;
            o
        }
        _ => CareOptions::newton_kleinman(None),
    };
    ((a, b, q, r, x), o)
}

proptest! {
    #![proptest_config(cases(64))]

    /// The extended-precision refinement (double-double residuals, the default at these
    /// orders) takes every method to the closed-form solution at working precision on the
    /// CAREX examples over their parameter ranges — including the ill-conditioned ends, where
    /// a working-precision residual leaves errors of 10⁻¹¹ (2.4) to 10⁻⁹ (2.5). Bound: 16ε,
    /// the closed form's own evaluation error (a few ε) and X's rounding.
    #[test]
    fn carex_closed_forms_to_working_precision(family in prop::sample::select(vec![1u8, 3, 4, 5]), j in 0i32..24, method in 0usize..3) {
        let ((a, b, q, r, x), mut o) = carex_draw(family, j, method);
        o.residual = flexspace::control::ResidualPrecision::Auto;
        let sol = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &o).unwrap();
        let err = rel(&sol.x, &x);
        prop_assert!(err <= 16.0 * f64::EPSILON, "CAREX 2.{family}, drawn exponent {j}, method {method}: forward error {err:e} ({} extended steps)", sol.extended_steps);
        prop_assert!(sol.extended_steps <= flexspace::control::EXTENDED_STEPS);
    }
}

#[test]
fn extended_refinement_is_what_makes_the_ill_conditioned_case_accurate() {
    use flexspace::control::ResidualPrecision;
    // CAREX 2.4 at ε = 2⁻²⁰: working precision alone leaves a forward error far above ε
    let (a, b, q, r, x) = carex_exact(4, 20);
    let mut o = CareOptions::default();
    o.residual = ResidualPrecision::Working;
    let plain = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &o).unwrap();
    o.residual = ResidualPrecision::DoubleDouble;
    let dd = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &o).unwrap();
    let (ep, ed) = (rel(&plain.x, &x), rel(&dd.x, &x));
    assert_eq!(plain.extended_steps, 0);
    assert!(
        ep > 1e3 * f64::EPSILON,
        "working precision already accurate ({ep:e}): the case no longer tests the refinement"
    );
    assert!(
        ed <= 16.0 * f64::EPSILON && dd.extended_steps >= 1,
        "double-double: {ed:e}, {} steps",
        dd.extended_steps
    );

    // CAREX 3.2 (a ring of n = 40: A circulant −2, 1, 1; B = Q = R = I) above the automatic
    // order, double-double by request; X circulant with eigenvalues λ + √(λ² + 1) at
    // λ = −2 + 2cos(2πk/n), evaluated here by its cosine sums
    let n = 40;
    let a = Mat::<f64>::from_fn(n, n, |i, j| {
        let d = (i + n - j) % n;
        if d == 0 {
            -2.0
        } else if d == 1 || d == n - 1 {
            1.0
        } else {
            0.0
        }
    });
    let th = 2.0 * std::f64::consts::PI / n as f64;
    let c: Vec<f64> = (0..n)
        .map(|d| {
            (0..n)
                .map(|k| {
                    let l = -2.0 + 2.0 * (th * k as f64).cos();
                    (l + (l * l + 1.0).sqrt()) * (th * (k * d) as f64).cos()
                })
                .sum::<f64>()
                / n as f64
        })
        .collect();
    let x = Mat::<f64>::from_fn(n, n, |i, j| c[(i + n - j) % n]);
    let eye = Mat::<f64>::identity(n, n);
    let dd = care(
        a.as_ref(),
        eye.as_ref(),
        eye.as_ref(),
        eye.as_ref(),
        None,
        &o,
    )
    .unwrap();
    let err = rel(&dd.x, &x);
    assert!(
        err <= 64.0 * f64::EPSILON,
        "CAREX 3.2, n = 40: forward error {err:e}"
    );
    o.residual = ResidualPrecision::Auto;
    assert_eq!(
        care(
            a.as_ref(),
            eye.as_ref(),
            eye.as_ref(),
            eye.as_ref(),
            None,
            &o
        )
        .unwrap()
        .extended_steps,
        0,
        "n = 40 is above the automatic order"
    );
}

/// ‖Ω⁻¹‖ on symmetric matrices, Ω(Z) = A_clᵀZ + ZA_cl, from the matrix of Ω in the
/// orthonormal basis {e_ie_iᵀ, (e_ie_jᵀ + e_je_iᵀ)/√2} and its smallest singular value (faer's
/// SVD): the definition, by another algorithm than the solver's power method.
fn sep_inverse_exact(acl: &Mat<f64>) -> f64 {
    let n = acl.nrows();
    let basis: Vec<Mat<f64>> = (0..n)
        .flat_map(|j| (j..n).map(move |i| (i, j)))
        .map(|(i, j)| {
            let w = if i == j {
                1.0
            } else {
                std::f64::consts::FRAC_1_SQRT_2
            };
            Mat::from_fn(n, n, |p, q| {
                if (p, q) == (i, j) || (p, q) == (j, i) {
                    w
                } else {
                    0.0
                }
            })
        })
        .collect();
    let d = basis.len();
    let images: Vec<Mat<f64>> = basis
        .iter()
        .map(|e| acl.transpose() * e + e * acl)
        .collect();
    let m = Mat::<f64>::from_fn(d, d, |p, q| {
        let (e, f) = (&basis[p], &images[q]);
        (0..n)
            .map(|j| (0..n).map(|i| e[(i, j)] * f[(i, j)]).sum::<f64>())
            .sum()
    });
    let s = m.singular_values().unwrap();
    1.0 / s.iter().copied().fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(96))]

    /// The error estimate against the truth: the forward-error estimate within a factor 2 of
    /// the error against the closed form wherever that error is above rounding (CAREX 2.1–2.5
    /// with exact parameters, working-precision residuals so that errors are left), and the
    /// estimate of ‖Ω⁻¹‖ never above the operator norm computed from its definition.
    #[test]
    fn error_estimates_track_the_true_error(family in prop::sample::select(vec![1u8, 3, 4, 5]), j in 0i32..24, method in 0usize..3) {
        let ((a, b, q, r, x), mut o) = carex_draw(family, j, method);
        o.residual = flexspace::control::ResidualPrecision::Working;
        o.error_estimate = true;
        let sol = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &o).unwrap();
        let est = sol.error_estimate.clone().unwrap();
        let err = rel(&sol.x, &x);
        let floor = 32.0 * f64::EPSILON;
        prop_assert!(
            (err <= floor && est.forward_error <= floor) || (est.forward_error <= 2.0 * err && err <= 2.0 * est.forward_error),
            "CAREX 2.{family}, drawn exponent {j}, method {method}: error {err:e}, estimate {:e}", est.forward_error
        );
        let acl = &a - &b * &sol.k;
        let exact = sep_inverse_exact(&acl);
        prop_assert!(est.sep_inverse <= exact * (1.0 + 1e-6), "1/sep estimate {:e} above the norm {exact:e}", est.sep_inverse);
        prop_assert!(est.condition >= est.sep_inverse * q.norm_l2() / sol.x.norm_l2() * (1.0 - 1e-12));
    }

    /// On random problems the power method's ‖Ω⁻¹‖ is a lower bound and, in most cases, within
    /// a factor 3 of the norm computed from its definition (counted).
    #[test]
    fn sep_estimate_on_random_problems(n in 2usize..9, m in 1usize..3, seed in any::<u64>()) {
        let a = gaussian(n, n, seed);
        let b = gaussian(n, m, seed ^ 1);
        let q = spd(n, seed ^ 2, 0.1);
        let r = spd(m, seed ^ 3, 0.5);
        let mut o = CareOptions::default();
        o.error_estimate = true;
        let Ok(sol) = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &o) else {
            return Err(skip("a random pair without a stabilizing solution"));
        };
        let est = sol.error_estimate.unwrap();
        let acl = &a - &b * &sol.k;
        let exact = sep_inverse_exact(&acl);
        // both sides err by about κ·ε, κ = ‖Ω‖‖Ω⁻¹‖ ≤ 2‖A_cl‖_F‖Ω⁻¹‖ (the solves behind the
        // estimate, the smallest singular value behind the norm)
        let kappa = 2.0 * acl.norm_l2() * exact;
        let tol = 1e-6 + 100.0 * kappa * f64::EPSILON;
        prop_assert!(est.sep_inverse <= exact * (1.0 + tol), "estimate {:e} above the norm {exact:e} (κ {kappa:e})", est.sep_inverse);
        SEP_WITHIN.with(|c| { let (mut t, mut w) = c.get(); t += 1; if est.sep_inverse * 3.0 >= exact { w += 1; } c.set((t, w)); });
        let (t, w) = SEP_WITHIN.with(|c| c.get());
        prop_assert!(t < 20 || w * 10 >= t * 9, "within a factor 3 in only {w} of {t} cases");
    }
}

thread_local! {
    static SEP_WITHIN: std::cell::Cell<(u32, u32)> = const { std::cell::Cell::new((0, 0)) };
}
