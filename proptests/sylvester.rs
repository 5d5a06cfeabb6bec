//! Sylvester and Lyapunov equations against the Kronecker form solved by faer's LU (an
//! independent route), the residual by definition (computed here), symmetry, the
//! stable-Lyapunov Gramian (positive definite), the Lyapunov and Sylvester solvers' two routes
//! against each other, and the singular, unstable and mixed-spectrum cases.

use faer::linalg::solvers::Solve;
use faer::Mat;
use flexspace::linalg::{
    lyapunov, lyapunov_with, sylvester, sylvester_with, LinalgError, LyapunovMethod,
    LyapunovOptions, MatrixEquationRoute, SylvesterMethod, SylvesterOptions, SIGN_ACCEPT,
    SIGN_MIN_ORDER,
};
use proptest::prelude::*;

use crate::common::{cases, gaussian, max_abs};

/// vec(X) from (I_n ⊗ A + Bᵀ ⊗ I_m) vec X = vec C, by faer's partial-pivoting LU.
fn kronecker_solve(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>) -> Mat<f64> {
    let (m, n) = (a.nrows(), b.nrows());
    let k = Mat::<f64>::from_fn(m * n, m * n, |r, s| {
        let (i, j) = (r % m, r / m);
        let (p, q) = (s % m, s / m);
        let mut v = 0.0;
        if j == q {
            v += a[(i, p)];
        }
        if i == p {
            v += b[(q, j)];
        }
        v
    });
    let rhs = Mat::<f64>::from_fn(m * n, 1, |r, _| c[(r % m, r / m)]);
    let z = k.partial_piv_lu().solve(&rhs);
    Mat::<f64>::from_fn(m, n, |i, j| z[(j * m + i, 0)])
}

proptest! {
    #![proptest_config(cases(128))]

    #[test]
    fn sylvester_matches_the_kronecker_solution(m in 1usize..8, n in 1usize..8, seed in any::<u64>(), shift in 0.5f64..4.0, e in -100i32..100) {
        // A + shift I and B + shift I with |shift| keeping λ(A) + μ(B) away from 0 on average
        let s = 10f64.powi(e);
        let a = Mat::<f64>::from_fn(m, m, |i, j| s * (gaussian(m, m, seed)[(i, j)] + if i == j { shift } else { 0.0 }));
        let b = Mat::<f64>::from_fn(n, n, |i, j| s * (gaussian(n, n, seed ^ 1)[(i, j)] + if i == j { shift } else { 0.0 }));
        let c = gaussian(m, n, seed ^ 2);
        let out = sylvester(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        prop_assert!(out.relative_residual <= 1e-13, "residual {}", out.relative_residual);
        let k = kronecker_solve(&a, &b, &c);
        let diff = &out.x - &k;
        // forward error: both routes are backward stable; compare relative to the pivot
        let tol = 1e-10 * max_abs(&k).max(1e-300) / out.min_pivot().unwrap().max(1e-6);
        prop_assert!(max_abs(&diff) <= tol, "diff {} tol {} pivot {:?}", max_abs(&diff), tol, out.min_pivot());
    }

    #[test]
    fn stable_lyapunov_gives_the_positive_definite_gramian(n in 1usize..10, seed in any::<u64>()) {
        // A stable: A = G − (‖G‖ + 0.1) I
        let g = gaussian(n, n, seed);
        let nrm = g.norm_l2();
        let a = Mat::<f64>::from_fn(n, n, |i, j| g[(i, j)] - if i == j { nrm + 0.1 } else { 0.0 });
        let l = gaussian(n, n, seed ^ 3);
        let q = &l * l.transpose() + Mat::<f64>::identity(n, n);
        let out = lyapunov(a.as_ref(), q.as_ref()).unwrap();
        prop_assert!(out.relative_residual <= 1e-13, "{}", out.relative_residual);
        for i in 0..n {
            for j in 0..n {
                prop_assert_eq!(out.x[(i, j)], out.x[(j, i)]);
            }
        }
        // X = ∫ e^{Aᵀt} Q e^{At} dt is positive definite
        let ev = out.x.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        prop_assert!(ev.iter().all(|&v| v > 0.0), "{:?}", ev);
    }
}

/// `‖AᵀX + XA + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)`, computed here.
fn lyapunov_residual(a: &Mat<f64>, q: &Mat<f64>, x: &Mat<f64>) -> f64 {
    let r = a.transpose() * x + x * a + q;
    r.norm_l2() / (2.0 * a.norm_l2() * x.norm_l2() + q.norm_l2())
}

/// A stable A of order n whose non-normality grows with `skew`: a stable diagonal (the
/// eigenvalues), the strict upper triangle of a Gaussian matrix times `skew`, then an orthogonal
/// similarity (a Householder reflector) so that no route sees a triangular matrix.
fn stable_nonnormal(n: usize, seed: u64, skew: f64) -> Mat<f64> {
    let g = gaussian(n, n, seed);
    let t = Mat::<f64>::from_fn(n, n, |i, j| {
        if i == j {
            -0.2 - 2.0 * (i as f64) / (n as f64)
        } else if j > i {
            skew * g[(i, j)] / (n as f64).sqrt()
        } else {
            0.0
        }
    });
    let v = gaussian(n, 1, seed ^ 9);
    let h = Mat::<f64>::identity(n, n)
        - &v * v.transpose() * faer::Scale(2.0 / (v.norm_l2() * v.norm_l2()));
    &h * t * &h
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn lyapunov_routes_match_the_kronecker_solution(n in 1usize..8, seed in any::<u64>(), shift in 0.1f64..3.0, e in -100i32..100, route in 0usize..3) {
        let method = [LyapunovMethod::Auto, LyapunovMethod::BartelsStewart, LyapunovMethod::Sign][route];
        let s = 10f64.powi(e);
        let g = gaussian(n, n, seed);
        let nrm = g.norm_l2();
        // stable: G − (‖G‖ + shift) I
        let a = Mat::<f64>::from_fn(n, n, |i, j| s * (g[(i, j)] - if i == j { nrm + shift } else { 0.0 }));
        let l = gaussian(n, n, seed ^ 3);
        let q = &l * l.transpose();
        let out = lyapunov_with(a.as_ref(), q.as_ref(), &LyapunovOptions::with_method(method)).unwrap();
        let res = lyapunov_residual(&a, &q, &out.x);
        prop_assert!(res <= 1e-13, "{method:?}: residual {res:e}");
        let mq = Mat::<f64>::from_fn(n, n, |i, j| -q[(i, j)]);
        let k = kronecker_solve(&a.transpose().to_owned(), &a, &mq);
        let err = max_abs(&(&out.x - &k)) / max_abs(&k).max(1e-300);
        prop_assert!(err <= 1e-9, "{method:?} ({:?}): relative difference from the Kronecker solution {err:e}", out.route);
    }
}

#[test]
fn lyapunov_sign_route_agrees_with_bartels_stewart() {
    // orders from the sign route's threshold up, non-normality from none to strong
    let mut sign_cases = 0;
    let mut cases = 0;
    for (k, skew) in [0.0, 0.5, 1.0, 2.0, 6.0, 12.0, 50.0]
        .into_iter()
        .enumerate()
    {
        for seed in 0..2u64 {
            let n = SIGN_MIN_ORDER + 17 * (k + seed as usize) % 60;
            let a = stable_nonnormal(n, 100 * k as u64 + seed, skew);
            let l = gaussian(n, n, seed ^ 5);
            let q = &l * l.transpose() + Mat::<f64>::identity(n, n);
            let auto = lyapunov(a.as_ref(), q.as_ref()).unwrap();
            // two threads: the same route, its residual recomputed here, X equal to rounding
            let mut two = LyapunovOptions::default();
            two.threads = flexspace::Threads::new(2);
            let par = lyapunov_with(a.as_ref(), q.as_ref(), &two).unwrap();
            assert_eq!(
                std::mem::discriminant(&par.route),
                std::mem::discriminant(&auto.route),
                "n {n} skew {skew}: routes on one and two threads"
            );
            let rp = lyapunov_residual(&a, &q, &par.x);
            let dp = (&par.x - &auto.x).norm_l2() / auto.x.norm_l2();
            assert!(
                rp <= 1e-13 && dp <= 1e-10,
                "n {n} skew {skew}: two threads residual {rp:e}, difference {dp:e}"
            );
            let bs = lyapunov_with(
                a.as_ref(),
                q.as_ref(),
                &LyapunovOptions::with_method(LyapunovMethod::BartelsStewart),
            )
            .unwrap();
            let (ra, rb) = (
                lyapunov_residual(&a, &q, &auto.x),
                lyapunov_residual(&a, &q, &bs.x),
            );
            // the sign answer is kept only at the size of Bartels–Stewart's residuals
            assert!(rb <= 1e-13, "n {n} skew {skew}: Bartels–Stewart {rb:e}");
            match auto.route {
                MatrixEquationRoute::Sign { .. } => assert!(
                    ra <= SIGN_ACCEPT,
                    "n {n} skew {skew}: sign route kept at {ra:e}"
                ),
                MatrixEquationRoute::BartelsStewart { .. }
                | MatrixEquationRoute::HessenbergSchur { .. } => assert_eq!(ra, rb),
            }
            cases += 1;
            if let MatrixEquationRoute::Sign { .. } = auto.route {
                sign_cases += 1;
                let d = (&auto.x - &bs.x).norm_l2() / bs.x.norm_l2();
                let pivot = bs.min_pivot().unwrap();
                assert!(
                    d <= 1e-12 / pivot.max(1e-4),
                    "n {n} skew {skew}: routes differ by {d:e} (pivot {pivot:e})"
                );
            } else {
                // the fast route must be the one taken on mildly non-normal data
                assert!(skew > 2.0, "n {n} skew {skew}: Bartels–Stewart taken");
            }
        }
    }
    assert!(
        sign_cases >= 8 && sign_cases < cases,
        "the sign route was taken in {sign_cases} of {cases} cases"
    );
}

/// An upper triangular matrix with eigenvalues on both sides of the axis: `right + 0.01 i` on
/// the even diagonal entries, `−1.5 − 0.01 i` on the odd ones, Gaussian entries of size
/// 0.3/√n above the diagonal.
fn two_sided(n: usize, right: f64, seed: u64) -> Mat<f64> {
    let g = gaussian(n, n, seed);
    Mat::<f64>::from_fn(n, n, |i, j| {
        if i == j {
            if i % 2 == 0 {
                right + 0.01 * i as f64
            } else {
                -1.5 - 0.01 * i as f64
            }
        } else if j > i {
            0.3 * g[(i, j)] / (n as f64).sqrt()
        } else {
            0.0
        }
    })
}

#[test]
fn lyapunov_on_an_unstable_a_takes_bartels_stewart_and_the_sign_route_refuses() {
    let n = SIGN_MIN_ORDER + 6;
    // eigenvalues ±(1 … 2)-ish in both half planes, none with λᵢ + λⱼ = 0
    let a = two_sided(n, 1.0, 7);
    let q = Mat::<f64>::identity(n, n);
    let out = lyapunov(a.as_ref(), q.as_ref()).unwrap();
    assert!(
        matches!(out.route, MatrixEquationRoute::BartelsStewart { .. }),
        "{:?}",
        out.route
    );
    assert!(lyapunov_residual(&a, &q, &out.x) <= 1e-13);
    let err = lyapunov_with(
        a.as_ref(),
        q.as_ref(),
        &LyapunovOptions::with_method(LyapunovMethod::Sign),
    )
    .unwrap_err();
    assert!(matches!(err, LinalgError::NoConvergence { .. }), "{err}");
    // a strongly non-normal stable A: the sign answer fails the check and Bartels–Stewart is
    // taken, or it passes at Bartels–Stewart's residual size
    let a = stable_nonnormal(n, 11, 60.0);
    let out = lyapunov(a.as_ref(), q.as_ref()).unwrap();
    assert!(
        lyapunov_residual(&a, &q, &out.x) <= 1e-13,
        "{:?}",
        out.route
    );
}

#[test]
fn singular_sylvester_is_an_error_and_bad_shapes_are_rejected() {
    // A = 1, B = −1: λ + μ = 0 exactly
    let a = faer::mat![[1.0]];
    let b = faer::mat![[-1.0]];
    let c = faer::mat![[1.0]];
    assert!(matches!(
        sylvester(a.as_ref(), b.as_ref(), c.as_ref()),
        Err(LinalgError::Singular { .. })
    ));
    let a2 = Mat::<f64>::zeros(2, 3);
    assert!(sylvester(a2.as_ref(), b.as_ref(), c.as_ref()).is_err());
    let c2 = Mat::<f64>::zeros(2, 2);
    assert!(sylvester(a.as_ref(), b.as_ref(), c2.as_ref()).is_err());
    let mut an = faer::mat![[1.0]];
    an[(0, 0)] = f64::NAN;
    assert!(sylvester(an.as_ref(), b.as_ref(), c.as_ref()).is_err());
    let e = Mat::<f64>::zeros(0, 0);
    assert!(sylvester(e.as_ref(), b.as_ref(), c.as_ref()).is_err());
    // Lyapunov: non-symmetric Q names the entry
    let a = faer::mat![[-1.0, 0.0], [0.0, -2.0]];
    let q = faer::mat![[1.0, 2.0], [0.0, 1.0]];
    let err = lyapunov(a.as_ref(), q.as_ref()).unwrap_err().to_string();
    assert!(err.contains("Q(0, 1)"), "{err}");
    // exact case: A = −I, Q = 2I → X = I
    let a = faer::mat![[-1.0, 0.0], [0.0, -1.0]];
    let q = faer::mat![[2.0, 0.0], [0.0, 2.0]];
    let x = lyapunov(a.as_ref(), q.as_ref()).unwrap().x;
    assert!((x[(0, 0)] - 1.0).abs() < 1e-15 && x[(0, 1)].abs() < 1e-15);
}

/// The Sylvester solution by one named method (it must succeed).
fn solve_by(
    a: &Mat<f64>,
    b: &Mat<f64>,
    c: &Mat<f64>,
    method: SylvesterMethod,
) -> flexspace::linalg::MatrixEquationOutcome {
    sylvester_with(
        a.as_ref(),
        b.as_ref(),
        c.as_ref(),
        &SylvesterOptions::with_method(method),
    )
    .unwrap()
}

/// `‖AX + XB − C‖_F / (‖A‖_F‖X‖_F + ‖X‖_F‖B‖_F + ‖C‖_F)`, computed here.
fn sylvester_residual(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, x: &Mat<f64>) -> f64 {
    let r = a * x + x * b - c;
    r.norm_l2() / (a.norm_l2() * x.norm_l2() + x.norm_l2() * b.norm_l2() + c.norm_l2())
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn sylvester_routes_match_the_kronecker_solution(m in 1usize..8, n in 1usize..8, seed in any::<u64>(), shift in 0.1f64..3.0, e in -100i32..100, route in 0usize..3, flip in any::<bool>()) {
        // A and B both stable (or, flipped, both anti-stable): every route applies
        let method = [SylvesterMethod::Auto, SylvesterMethod::BartelsStewart, SylvesterMethod::Sign][route];
        let s = 10f64.powi(e) * if flip { -1.0 } else { 1.0 };
        let stable = |k: usize, seed: u64| {
            let g = gaussian(k, k, seed);
            let nrm = g.norm_l2();
            Mat::<f64>::from_fn(k, k, |i, j| s * (g[(i, j)] - if i == j { nrm + shift } else { 0.0 }))
        };
        let (a, b) = (stable(m, seed), stable(n, seed ^ 1));
        let c = gaussian(m, n, seed ^ 2);
        let out = sylvester_with(a.as_ref(), b.as_ref(), c.as_ref(), &SylvesterOptions::with_method(method)).unwrap();
        let res = sylvester_residual(&a, &b, &c, &out.x);
        prop_assert!(res <= 1e-13, "{method:?}: residual {res:e}");
        let k = kronecker_solve(&a, &b, &c);
        let err = max_abs(&(&out.x - &k)) / max_abs(&k).max(1e-300);
        prop_assert!(err <= 1e-9, "{method:?} ({:?}): relative difference from the Kronecker solution {err:e}", out.route);
    }
}

#[test]
fn sylvester_sign_route_agrees_with_bartels_stewart() {
    // orders from the sign route's threshold up, A and B of different orders, non-normality
    // from none to strong, both stable and both anti-stable
    let (mut sign_cases, mut cases) = (0, 0);
    for (k, skew) in [0.0, 0.5, 1.0, 2.0, 6.0, 50.0].into_iter().enumerate() {
        for seed in 0..2u64 {
            let m = SIGN_MIN_ORDER + 13 * (k + seed as usize) % 50;
            let n = SIGN_MIN_ORDER / 2 + 29 * (k + 2 * seed as usize) % 70;
            let flip = if seed == 1 { -1.0 } else { 1.0 };
            let a = stable_nonnormal(m, 100 * k as u64 + seed, skew) * faer::Scale(flip);
            let b = stable_nonnormal(n, 200 * k as u64 + seed, skew) * faer::Scale(flip);
            let c = gaussian(m, n, seed ^ 7);
            let auto = sylvester(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
            let bs = solve_by(&a, &b, &c, SylvesterMethod::BartelsStewart);
            let (ra, rb) = (
                sylvester_residual(&a, &b, &c, &auto.x),
                sylvester_residual(&a, &b, &c, &bs.x),
            );
            assert!(rb <= 1e-13, "{m} x {n} skew {skew}: Bartels–Stewart {rb:e}");
            cases += 1;
            match auto.route {
                MatrixEquationRoute::Sign { .. } => {
                    sign_cases += 1;
                    assert!(
                        ra <= SIGN_ACCEPT,
                        "{m} x {n} skew {skew}: sign route kept at {ra:e}"
                    );
                    let d = (&auto.x - &bs.x).norm_l2() / bs.x.norm_l2();
                    let pivot = bs.min_pivot().unwrap();
                    assert!(
                        d <= 1e-12 / pivot.max(1e-4),
                        "{m} x {n} skew {skew}: routes differ by {d:e} (pivot {pivot:e})"
                    );
                }
                MatrixEquationRoute::BartelsStewart { .. }
                | MatrixEquationRoute::HessenbergSchur { .. } => {
                    assert_eq!(ra, rb);
                    // the fast route must be the one taken on mildly non-normal data
                    assert!(skew > 2.0, "{m} x {n} skew {skew}: Bartels–Stewart taken");
                }
            }
        }
    }
    assert!(
        sign_cases >= 8 && sign_cases < cases,
        "the sign route was taken in {sign_cases} of {cases} cases"
    );
}

#[test]
fn sylvester_on_a_mixed_spectrum_takes_hessenberg_schur_and_the_sign_route_refuses() {
    let n = SIGN_MIN_ORDER + 6;
    // A stable, B with eigenvalues in both half planes (none with λ + μ = 0)
    let a = stable_nonnormal(n, 3, 0.5);
    let b = two_sided(n, 3.0, 8);
    let c = gaussian(n, n, 9);
    let out = sylvester(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
    assert!(
        matches!(out.route, MatrixEquationRoute::HessenbergSchur { .. }),
        "{:?}",
        out.route
    );
    assert!(sylvester_residual(&a, &b, &c, &out.x) <= 1e-13);
    let err = sylvester_with(
        a.as_ref(),
        b.as_ref(),
        c.as_ref(),
        &SylvesterOptions::with_method(SylvesterMethod::Sign),
    )
    .unwrap_err();
    assert!(matches!(err, LinalgError::NoConvergence { .. }), "{err}");
    // one stable, one anti-stable matrix: the sign route must refuse, not return a wrong X
    let bneg = stable_nonnormal(n, 4, 0.5) * faer::Scale(-1.0);
    assert!(sylvester_with(
        a.as_ref(),
        bneg.as_ref(),
        c.as_ref(),
        &SylvesterOptions::with_method(SylvesterMethod::Sign),
    )
    .is_err());
}

proptest! {
    #![proptest_config(cases(64))]

    /// B's complex pairs in 2 × 2 blocks far from normal (|b/c| up to 10¹⁰ before the
    /// similarity): the Hessenberg–Schur route's rotation and column scaling against the
    /// Kronecker solution, for m ≥ n and (transposed) m < n.
    #[test]
    fn hessenberg_schur_on_non_normal_complex_pairs_matches_the_kronecker_solution(m in 1usize..9, n in 2usize..9, seed in any::<u64>(), k in 0i32..6, shift in 0.5f64..3.0) {
        let r = 10f64.powi(k);
        let g = gaussian(n, 2, seed ^ 3);
        let mut d = Mat::<f64>::zeros(n, n);
        let mut i = 0;
        while i < n {
            if i + 1 < n {
                let (al, be) = (g[(i, 0)], 0.2 + g[(i, 1)].abs());
                d[(i, i)] = al;
                d[(i + 1, i + 1)] = al;
                d[(i, i + 1)] = be * r;
                d[(i + 1, i)] = -be / r;
                i += 2;
            } else {
                d[(i, i)] = g[(i, 0)];
                i += 1;
            }
        }
        let q = gaussian(n, n, seed ^ 4).qr().compute_Q();
        let b = &q * &d * q.transpose();
        let ga = gaussian(m, m, seed);
        let a = Mat::<f64>::from_fn(m, m, |i, j| ga[(i, j)] + if i == j { shift + ga.norm_l2() } else { 0.0 });
        let c = gaussian(m, n, seed ^ 2);
        let out = sylvester_with(a.as_ref(), b.as_ref(), c.as_ref(), &SylvesterOptions::with_method(SylvesterMethod::BartelsStewart)).unwrap();
        prop_assert!(matches!(out.route, MatrixEquationRoute::HessenbergSchur { .. }), "{:?}", out.route);
        let res = sylvester_residual(&a, &b, &c, &out.x);
        prop_assert!(res <= 1e-13, "residual {res:e}");
        let kx = kronecker_solve(&a, &b, &c);
        let err = max_abs(&(&out.x - &kx)) / max_abs(&kx).max(1e-300);
        let tol = 1e-10 / out.min_pivot().unwrap().max(1e-6);
        prop_assert!(err <= tol, "relative difference from the Kronecker solution {err:e} > {tol:e}");
    }
}

/// Beyond the Hessenberg–Schur route's order: Bartels–Stewart on two Schur forms (the
/// recursive quasi-triangular solve) against the sign route on both-stable data, and on a
/// mixed spectrum by its residual.
#[test]
fn large_sylvester_takes_two_schur_forms_and_agrees_with_the_sign_route() {
    let (m, n) = (310, 304);
    let a = stable_nonnormal(m, 21, 0.5);
    let b = stable_nonnormal(n, 22, 0.5);
    let c = gaussian(m, n, 23);
    let bs = solve_by(&a, &b, &c, SylvesterMethod::BartelsStewart);
    assert!(
        matches!(bs.route, MatrixEquationRoute::BartelsStewart { .. }),
        "{:?}",
        bs.route
    );
    let sign = solve_by(&a, &b, &c, SylvesterMethod::Sign);
    let (rb, rs) = (
        sylvester_residual(&a, &b, &c, &bs.x),
        sylvester_residual(&a, &b, &c, &sign.x),
    );
    assert!(rb <= 1e-13 && rs <= 1e-13, "residuals {rb:e} / {rs:e}");
    let d = (&bs.x - &sign.x).norm_l2() / bs.x.norm_l2();
    assert!(
        d <= 1e-12 / bs.min_pivot().unwrap().max(1e-4),
        "routes differ by {d:e}"
    );
    // B with eigenvalues on both sides: the sign route declines, Bartels–Stewart answers
    let g = gaussian(n, n, 24);
    let bm = Mat::<f64>::from_fn(n, n, |i, j| {
        g[(i, j)] / (n as f64).sqrt() + if i == j { 0.3 } else { 0.0 }
    });
    let out = sylvester(a.as_ref(), bm.as_ref(), c.as_ref()).unwrap();
    assert!(
        matches!(out.route, MatrixEquationRoute::BartelsStewart { .. }),
        "{:?}",
        out.route
    );
    let r = sylvester_residual(&a, &bm, &c, &out.x);
    assert!(r <= 1e-13, "mixed spectrum: residual {r:e}");
}
