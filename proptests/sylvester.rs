//! Sylvester and Lyapunov equations against the Kronecker form solved by faer's LU (an
//! independent route), the residual by definition, symmetry, the stable-Lyapunov Gramian
//! (positive definite), and the singular case.

use faer::linalg::solvers::Solve;
use faer::Mat;
use flexspace::linalg::{lyapunov, sylvester, LinalgError};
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
        let tol = 1e-10 * max_abs(&k).max(1e-300) / out.min_pivot.max(1e-6);
        prop_assert!(max_abs(&diff) <= tol, "diff {} tol {} pivot {}", max_abs(&diff), tol, out.min_pivot);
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
