//! Characteristic polynomials against exact arithmetic, companion matrices, similarity
//! invariance, faer's eigenvalues and Cayley–Hamilton.

use faer::{c64, Mat};
use flexspace::linalg::*;
use flexspace::structure::Pattern;
use proptest::prelude::*;

use crate::common::*;

/// Berkowitz's division-free algorithm over i128 (the recursion of SymPy's `berkowitz`): the
/// exact oracle for integer matrices, independent of Faddeev–LeVerrier.
fn berkowitz(m: &[Vec<i128>]) -> Vec<i128> {
    let n = m.len();
    if n == 0 {
        return vec![1];
    }
    if n == 1 {
        return vec![1, -m[0][0]];
    }
    let a = m[0][0];
    let r: Vec<i128> = m[0][1..].to_vec();
    let c: Vec<i128> = m[1..].iter().map(|row| row[0]).collect();
    let sub: Vec<Vec<i128>> = m[1..].iter().map(|row| row[1..].to_vec()).collect();
    // diags: 1, -a, -R C, -R A C, -R A^2 C, ...
    let mut diags = vec![1, -a];
    let mut v = c.clone();
    for _ in 0..n - 1 {
        diags.push(-r.iter().zip(&v).map(|(x, y)| x * y).sum::<i128>());
        v = (0..n - 1)
            .map(|i| (0..n - 1).map(|j| sub[i][j] * v[j]).sum())
            .collect();
    }
    let below = berkowitz(&sub); // length n
    (0..=n)
        .map(|i| {
            (0..n)
                .filter(|&j| j <= i)
                .map(|j| diags[i - j] * below[j])
                .sum()
        })
        .collect()
}

fn full(n: usize, seed: u64) -> Mat<f64> {
    fill(
        &Pattern::from_entries(n, n, (0..n).flat_map(|i| (0..n).map(move |j| (i, j)))).unwrap(),
        seed,
    )
}

/// A random orthogonal matrix: Q of a QR factorisation of a random matrix.
fn orthogonal(n: usize, seed: u64) -> Mat<f64> {
    full(n, seed).qr().compute_Q()
}

fn rel_coeff_error(a: &[f64], b: &[f64]) -> f64 {
    let scale = b
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

const METHODS: [CharpolyMethod; 3] = [
    CharpolyMethod::Leverrier,
    CharpolyMethod::Hessenberg,
    CharpolyMethod::Eig,
];

proptest! {
    #![proptest_config(cases(128))]

    #[test]
    fn leverrier_is_exact_on_small_integer_matrices(n in 0usize..7, vals in proptest::collection::vec(-5i64..=5, 36)) {
        let m: Vec<Vec<i128>> = (0..n).map(|i| (0..n).map(|j| vals[i * 6 + j] as i128).collect()).collect();
        let exact = berkowitz(&m);
        let a = Mat::<f64>::from_fn(n, n, |i, j| m[i][j] as f64);
        let lev = leverrier(a.as_ref()).unwrap();
        let got: Vec<i128> = lev.coefficients.iter().map(|&c| c as i128).collect();
        prop_assert!(lev.coefficients.iter().all(|c| c.fract() == 0.0), "{:?}", lev.coefficients);
        prop_assert_eq!(got, exact);
        // Cayley-Hamilton through the Faddeev sequence: A M_n + c_n I = 0 exactly
        if n > 0 {
            let mn = &lev.sequence[n - 1];
            let am = &a * mn;
            for i in 0..n {
                for j in 0..n {
                    let v = am[(i, j)] + if i == j { lev.coefficients[n] } else { 0.0 };
                    prop_assert_eq!(v, 0.0);
                }
            }
        }
    }

    #[test]
    fn companion_matrices_give_back_their_coefficients(c in proptest::collection::vec(-3.0f64..3.0, 1..9)) {
        // companion of λ^n + c1 λ^{n-1} + ... + cn: first row -c, ones on the subdiagonal
        let n = c.len();
        let a = Mat::<f64>::from_fn(n, n, |i, j| if i == 0 { -c[j] } else if i == j + 1 { 1.0 } else { 0.0 });
        let mut want = vec![1.0];
        want.extend_from_slice(&c);
        for m in METHODS {
            let p = charpoly(a.as_ref(), &m.into()).unwrap();
            let tol = if m == CharpolyMethod::Eig { 1e-6 } else { 1e-12 };
            prop_assert!(rel_coeff_error(&p.coefficients, &want) <= tol, "{:?}: {:?} vs {:?}", m, p.coefficients, want);
        }
    }

    #[test]
    fn similarity_invariance_and_roots_are_the_eigenvalues(n in 1usize..9, seed in any::<u64>(), e in -30i32..30) {
        let scale = 10f64.powi(e);
        let a0 = full(n, seed);
        let a = Mat::<f64>::from_fn(n, n, |i, j| a0[(i, j)] * scale);
        let q = orthogonal(n, seed ^ 77);
        let b = &q * &a * q.transpose();
        let pa = charpoly(a.as_ref(), &CharpolyMethod::Hessenberg.into()).unwrap();
        let pb = charpoly(b.as_ref(), &CharpolyMethod::Hessenberg.into()).unwrap();
        // coefficient c_k scales like scale^k: compare each against its own yardstick
        for k in 0..=n {
            let yard = scale.powi(k as i32) * 4f64.powi(k as i32) * (1u64 << n.min(20)) as f64;
            prop_assert!((pa.coefficients[k] - pb.coefficients[k]).abs() <= 1e-11 * yard,
                "c_{}: {} vs {}", k, pa.coefficients[k], pb.coefficients[k]);
        }
        // p(lambda) ~ 0 at faer's eigenvalues, relative to the size of its terms
        for z in dense_eigenvalues(a.as_ref()).unwrap() {
            let (v, terms) = pa.eval(z);
            prop_assert!(v.norm() <= 1e-10 * terms, "|p({})| = {:e}, terms {:e}", z, v.norm(), terms);
        }
    }
}

#[test]
fn methods_agree_and_leverrier_breaks_down_on_large_n() {
    // Q diag(1..n) Q^T: exact coefficients are the elementary symmetric polynomials of 1..n.
    let mut worst_lev_n30 = 0.0;
    for n in [5usize, 10, 20, 30] {
        let q = orthogonal(n, 11);
        let d = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 });
        let a = &q * &d * q.transpose();
        let mut exact = vec![1.0f64];
        for r in 1..=n {
            let mut next = vec![0.0; exact.len() + 1];
            for (k, &c) in exact.iter().enumerate() {
                next[k] += c;
                next[k + 1] -= c * r as f64;
            }
            exact = next;
        }
        let errs: Vec<f64> = METHODS
            .iter()
            .map(|&m| {
                let p = charpoly(a.as_ref(), &m.into()).unwrap();
                // relative error coefficient by coefficient
                p.coefficients
                    .iter()
                    .zip(&exact)
                    .map(|(x, y)| ((x - y) / y).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        eprintln!("n = {n}: max relative coefficient error leverrier {:.1e}, hessenberg {:.1e}, eig {:.1e}", errs[0], errs[1], errs[2]);
        assert!(errs[1] < 1e-6, "hessenberg n={n}: {:e}", errs[1]);
        if n == 30 {
            worst_lev_n30 = errs[0];
        }
    }
    // the documented breakdown: Leverrier loses the small coefficients as n grows
    assert!(
        worst_lev_n30 > 1e-6,
        "Leverrier unexpectedly accurate at n = 30: {worst_lev_n30:e}"
    );
}

#[test]
fn bad_input_is_an_error() {
    let rect = Mat::<f64>::zeros(2, 3);
    for m in METHODS {
        assert!(matches!(
            charpoly(rect.as_ref(), &m.into()),
            Err(LinalgError::NotSquare { .. })
        ));
    }
    let nan = faer::mat![[1.0, f64::NAN], [0.0, 1.0]];
    for m in METHODS {
        assert!(matches!(
            charpoly(nan.as_ref(), &m.into()),
            Err(LinalgError::NonFinite { .. })
        ));
    }
    let empty = Mat::<f64>::zeros(0, 0);
    for m in METHODS {
        assert_eq!(
            charpoly(empty.as_ref(), &m.into()).unwrap().coefficients,
            vec![1.0]
        );
    }
    // overflow is reported, not returned as Inf: c_n = det = 1e200^2
    let huge = faer::mat![[1e200, 0.0], [0.0, 1e200]];
    assert!(matches!(
        charpoly(huge.as_ref(), &CharpolyMethod::Hessenberg.into()),
        Err(LinalgError::Overflow { index: 2, .. })
    ));
    let _ = c64::new(0.0, 0.0);
}
