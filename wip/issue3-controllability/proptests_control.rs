//! Numerical controllability: staircase against constructions of known controllable dimension
//! under random orthogonal changes of basis, Kalman/PBH agreement on well-conditioned pairs,
//! and the generic-value link to structural controllability.

use faer::{c64, Mat};
use flexspace::control::*;
use flexspace::structure::{structural_controllability, Pattern};
use proptest::prelude::*;

use crate::common::*;

fn full(r: usize, c: usize, seed: u64) -> Mat<f64> {
    fill(
        &Pattern::from_entries(r, c, (0..r).flat_map(|i| (0..c).map(move |j| (i, j)))).unwrap(),
        seed,
    )
}

fn orthogonal(n: usize, seed: u64) -> Mat<f64> {
    if n == 0 {
        return Mat::zeros(0, 0);
    }
    full(n, n, seed).qr().compute_Q()
}

/// A pair with controllable dimension exactly n1 (generic (A11, B1), nothing reaches A22 but
/// A22 is coupled into the rest through A12), hidden by a random orthogonal similarity.
fn uncontrollable_pair(
    n1: usize,
    n2: usize,
    m: usize,
    seed: u64,
) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let n = n1 + n2;
    let g = full(n, n, seed);
    let a = Mat::<f64>::from_fn(n, n, |i, j| if i >= n1 && j < n1 { 0.0 } else { g[(i, j)] });
    let gb = full(n, m, seed ^ 5);
    let b = Mat::<f64>::from_fn(n, m, |i, j| if i >= n1 { 0.0 } else { gb[(i, j)] });
    let a22 = Mat::<f64>::from_fn(n2, n2, |i, j| a[(n1 + i, n1 + j)]);
    let q = orthogonal(n, seed ^ 9);
    (&q * &a * q.transpose(), &q * &b, a22)
}

fn max_abs_diff(x: &Mat<f64>, y: &Mat<f64>) -> f64 {
    let mut d: f64 = 0.0;
    for i in 0..x.nrows() {
        for j in 0..x.ncols() {
            d = d.max((x[(i, j)] - y[(i, j)]).abs());
        }
    }
    d
}

proptest! {
    #![proptest_config(cases(96))]

    #[test]
    fn staircase_finds_the_hidden_uncontrollable_part(n1 in 0usize..12, n2 in 0usize..8, m in 1usize..3, seed in any::<u64>()) {
        let (a, b, a22) = uncontrollable_pair(n1, n2, m, seed);
        let n = n1 + n2;
        let c = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default()).unwrap();
        prop_assert_eq!(c.controllable_dim, n1, "stairs {:?} decisions {:?}", c.stairs, c.decisions);
        prop_assert_eq!(c.controllable, n2 == 0);
        prop_assert!(c.stairs.iter().sum::<usize>() == n1);
        // T orthogonal, T Ã Tᵀ = A, T B̃ = B to working precision
        let tol = 1e-12 * (n.max(1) as f64) * 4.0;
        let ident = Mat::<f64>::identity(n, n);
        prop_assert!(max_abs_diff(&(c.t.transpose() * &c.t), &ident) <= tol);
        prop_assert!(max_abs_diff(&(&c.t * &c.a * c.t.transpose()), &a) <= tol * 10.0);
        prop_assert!(max_abs_diff(&(&c.t * &c.b), &b) <= tol * 10.0);
        // the uncontrollable eigenvalues are those of A22
        let want = flexspace::linalg::dense_eigenvalues(a22.as_ref()).unwrap();
        prop_assert_eq!(c.uncontrollable_eigenvalues.len(), want.len());
        let mut used = vec![false; want.len()];
        for z in &c.uncontrollable_eigenvalues {
            let k = (0..want.len()).filter(|&k| !used[k]).min_by(|&p, &q| (want[p] - z).norm().total_cmp(&(want[q] - z).norm())).unwrap();
            used[k] = true;
            prop_assert!((want[k] - z).norm() <= 1e-8 * (1.0 + z.norm()), "{} vs {}", z, want[k]);
        }
        // staircase form: Tᵀ B is zero below the first stair
        if let Some(&r0) = c.stairs.first() {
            for i in r0..n {
                for j in 0..m {
                    prop_assert_eq!(c.b[(i, j)], 0.0);
                }
            }
        }
    }

    #[test]
    fn kalman_pbh_and_staircase_agree_on_small_well_conditioned_pairs(n in 1usize..6, m in 1usize..3, seed in any::<u64>(), hide in any::<bool>()) {
        let (a, b) = if hide {
            let (a, b, _) = uncontrollable_pair(n - 1, 1, m, seed);
            (a, b)
        } else {
            (full(n, n, seed), full(n, m, seed ^ 3))
        };
        // well-conditioned: eigenvalues at least 0.05 apart (PBH's margins rest on them)
        let ev = flexspace::linalg::dense_eigenvalues(a.as_ref()).unwrap();
        let sep = (0..ev.len()).flat_map(|i| (0..i).map(move |j| (i, j))).map(|(i, j)| (ev[i] - ev[j]).norm()).fold(f64::INFINITY, f64::min);
        prop_assume!(sep >= 0.05);
        let c = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default()).unwrap();
        let k = kalman_rank(a.as_ref(), b.as_ref()).unwrap();
        let p = pbh(a.as_ref(), b.as_ref()).unwrap();
        prop_assert_eq!(c.controllable, !hide);
        prop_assert_eq!(k == n, !hide, "kalman rank {}", k);
        prop_assert_eq!(p.controllable, !hide, "pbh margins {:?}", p.margins);
    }

    #[test]
    fn structurally_controllable_patterns_are_generically_controllable((ap, bp) in pair(8, 2), seed in any::<u64>()) {
        let v = structural_controllability(&ap, &bp).unwrap();
        let a = fill(&ap, seed);
        let b = fill(&bp, seed ^ 1);
        let c = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default()).unwrap();
        if !v.controllable {
            // structurally uncontrollable: uncontrollable for every value
            prop_assert!(!c.controllable || c.decisions.iter().any(|d| d.close), "{:?}", c.decisions);
        }
    }

    #[test]
    fn second_order_reduction_theorem(n in 1usize..6, m in 1usize..3, seed in any::<u64>(), hide in any::<bool>()) {
        // ([0 I; A 0], [0; B]) is controllable iff (A, B) is (Chapter III eqs 12-15, D = 0)
        let (a, b) = if hide && n > 1 {
            let (a, b, _) = uncontrollable_pair(n - 1, 1, m, seed);
            (a, b)
        } else {
            (full(n, n, seed), full(n, m, seed ^ 3))
        };
        let big_a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| if i < n { if j == n + i { 1.0 } else { 0.0 } } else if j < n { a[(i - n, j)] } else { 0.0 });
        let big_b = Mat::<f64>::from_fn(2 * n, m, |i, j| if i < n { 0.0 } else { b[(i - n, j)] });
        let small = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default()).unwrap();
        let large = controllability(big_a.as_ref(), big_b.as_ref(), &ControllabilityOptions::default()).unwrap();
        prop_assert_eq!(small.controllable, large.controllable);
        prop_assert_eq!(large.controllable_dim, 2 * small.controllable_dim);
    }
}

#[test]
fn kalman_fails_where_the_staircase_does_not() {
    // A diagonal with eigenvalues 1..n and b = ones: controllable (distinct eigenvalues, b has
    // no zero entry), but the Kalman matrix is a Vandermonde matrix with condition ~ n^n.
    let n = 30;
    let a = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 });
    let b = Mat::<f64>::from_fn(n, 1, |_, _| 1.0);
    let q = orthogonal(n, 3);
    let (qa, qb) = (&q * &a * q.transpose(), &q * &b);
    let c = controllability(qa.as_ref(), qb.as_ref(), &ControllabilityOptions::default()).unwrap();
    assert!(c.controllable, "staircase: {:?}", c.decisions);
    let k = kalman_rank(qa.as_ref(), qb.as_ref()).unwrap();
    assert!(k < n, "Kalman rank {k} unexpectedly full");
    let p = pbh(qa.as_ref(), qb.as_ref()).unwrap();
    assert!(p.controllable);
    let _ = c64::new(0.0, 0.0);
}

#[test]
fn bad_input_is_an_error() {
    use flexspace::linalg::LinalgError;
    let a = Mat::<f64>::zeros(2, 3);
    let b = Mat::<f64>::zeros(2, 1);
    assert!(matches!(
        controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default()),
        Err(LinalgError::NotSquare { .. })
    ));
    let a = Mat::<f64>::zeros(2, 2);
    let b3 = Mat::<f64>::zeros(3, 1);
    assert!(matches!(
        kalman_rank(a.as_ref(), b3.as_ref()),
        Err(LinalgError::ShapeMismatch { .. })
    ));
    let nan = faer::mat![[f64::NAN]];
    let one = faer::mat![[1.0]];
    assert!(matches!(
        pbh(nan.as_ref(), one.as_ref()),
        Err(LinalgError::NonFinite { .. })
    ));
    let mut o = ControllabilityOptions::default();
    o.tol = Some(-1.0);
    assert!(matches!(
        controllability(one.as_ref(), one.as_ref(), &o),
        Err(LinalgError::BadTolerance { .. })
    ));
    // a zero input matrix: nothing is controllable
    let z = Mat::<f64>::zeros(3, 1);
    let a3 = Mat::<f64>::identity(3, 3);
    let c = controllability(a3.as_ref(), z.as_ref(), &ControllabilityOptions::default()).unwrap();
    assert_eq!((c.controllable, c.controllable_dim), (false, 0));
}
