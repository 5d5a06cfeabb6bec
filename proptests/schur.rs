//! The real Schur form against its definition (‖A − UTUᵀ‖ and ‖UᵀU − I‖ computed here with
//! faer's products), its shape (quasi-triangular, every 2 × 2 block a complex pair), each
//! eigenvalue's backward error by faer's SVD (σ_min(A − λI), another algorithm), the exact
//! spectrum of orthogonally similar block-diagonal matrices, and the bad inputs.

use faer::{c64, Mat};
use flexspace::linalg::{real_schur, LinalgError, SchurOptions};
use proptest::prelude::*;

use crate::common::{cases, gaussian, multiset_distance};

/// An orthogonal matrix: the Q of a Gaussian matrix's QR (faer).
fn orthogonal(n: usize, seed: u64) -> Mat<f64> {
    gaussian(n, n, seed).qr().compute_Q()
}

/// The test matrices: (A, its exact eigenvalues when known).
fn matrix(kind: u8, n: usize, seed: u64, e: i32) -> (Mat<f64>, Option<Vec<c64>>) {
    let s = 2f64.powi(e);
    match kind {
        // Gaussian, scaled by 2^e
        0 => (gaussian(n, n, seed) * faer::Scale(s), None),
        // a companion matrix (highly non-normal, eigenvalues the roots of a random polynomial)
        1 => {
            let c = gaussian(n, 1, seed);
            (
                Mat::from_fn(n, n, |i, j| {
                    if i == 0 {
                        -c[(j, 0)] * s
                    } else if i == j + 1 {
                        s
                    } else {
                        0.0
                    }
                }),
                None,
            )
        }
        // Q D Qᵀ with D block diagonal: 1 × 1 blocks and rotation-scaling 2 × 2 blocks with
        // known eigenvalues a ± ib (a normal matrix: its eigenvalues are perfectly conditioned)
        2 => {
            let g = gaussian(n, 2, seed ^ 7);
            let mut d = Mat::<f64>::zeros(n, n);
            let mut exact = Vec::new();
            let mut i = 0;
            while i < n {
                let (a, b) = (g[(i, 0)] * s, g[(i, 1)].abs() * s + s * 1e-3);
                if i + 1 < n && i % 3 != 2 {
                    d[(i, i)] = a;
                    d[(i + 1, i + 1)] = a;
                    d[(i, i + 1)] = b;
                    d[(i + 1, i)] = -b;
                    exact.push(c64::new(a, b));
                    exact.push(c64::new(a, -b));
                    i += 2;
                } else {
                    d[(i, i)] = a;
                    exact.push(c64::new(a, 0.0));
                    i += 1;
                }
            }
            let q = orthogonal(n, seed);
            (&q * &d * q.transpose(), Some(exact))
        }
        // a Jordan block of a repeated eigenvalue under an orthogonal similarity (defective)
        3 => {
            let lam = gaussian(1, 1, seed)[(0, 0)] * s;
            let j = Mat::<f64>::from_fn(n, n, |i, k| {
                if i == k {
                    lam
                } else if k == i + 1 {
                    s
                } else {
                    0.0
                }
            });
            let q = orthogonal(n, seed);
            (&q * &j * q.transpose(), None)
        }
        // already upper triangular, or zero
        _ => {
            let g = gaussian(n, n, seed);
            let zero = seed.is_multiple_of(4);
            (
                Mat::from_fn(
                    n,
                    n,
                    |i, j| if i <= j && !zero { g[(i, j)] * s } else { 0.0 },
                ),
                None,
            )
        }
    }
}

fn frob(m: &Mat<f64>) -> f64 {
    m.norm_l2()
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn real_schur_is_a_schur_form_of_the_matrix(kind in 0u8..5, n in 0usize..170, seed in any::<u64>(), e in -400i32..400) {
        let (a, exact) = matrix(kind, n, seed, e);
        let out = real_schur(a.as_ref(), &SchurOptions::default()).unwrap();
        let (u, t) = (&out.u, &out.t);
        prop_assert_eq!((u.nrows(), u.ncols(), t.nrows(), t.ncols()), (n, n, n, n));
        let eps = f64::EPSILON;
        let na = frob(&a);
        // the definition, by faer's products
        let back = frob(&(u * t * u.transpose() - &a));
        prop_assert!(back <= 50.0 * (n.max(1) as f64) * eps * na, "‖A − UTUᵀ‖ = {:e}, ‖A‖ = {:e}", back, na);
        let orth = frob(&(u.transpose() * u - Mat::<f64>::identity(n, n)));
        prop_assert!(orth <= 50.0 * (n.max(1) as f64) * eps, "‖UᵀU − I‖ = {:e}", orth);
        // quasi-triangular, standardised: zero below the subdiagonal, no two adjacent nonzero
        // subdiagonal entries, every 2 × 2 block a complex pair
        for j in 0..n {
            for i in j + 2..n {
                prop_assert!(t[(i, j)] == 0.0, "T({}, {}) = {:e} below the subdiagonal", i, j, t[(i, j)]);
            }
        }
        for i in 0..n.saturating_sub(1) {
            if t[(i + 1, i)] != 0.0 {
                prop_assert!(i + 2 >= n || t[(i + 2, i + 1)] == 0.0, "adjacent nonzero subdiagonal entries at {}", i);
                let (p, q, r, s) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
                prop_assert!(0.25 * (p - s) * (p - s) + q * r < 0.0, "2 × 2 block at {} has real eigenvalues", i);
            }
        }
        // the returned eigenvalues: n of them, real ones on T's 1 × 1 blocks, each complex one
        // beside its conjugate; checked below by their backward errors
        let eig = out.eigenvalues.clone();
        prop_assert_eq!(eig.len(), n);
        let mut i = 0;
        while i < n {
            if i + 1 < n && t[(i + 1, i)] != 0.0 {
                prop_assert!(eig[i].im != 0.0 && eig[i + 1] == eig[i].conj(), "block {}: {} {}", i, eig[i], eig[i + 1]);
                i += 2;
            } else {
                prop_assert!(eig[i] == c64::new(t[(i, i)], 0.0), "1 × 1 block {}: {}", i, eig[i]);
                i += 1;
            }
        }
        // the evidence the decomposition returns: within the same bounds (both are rounding-level
        // quantities, so they are bounded, not compared digit by digit)
        prop_assert!(out.relative_residual <= 50.0 * (n.max(1) as f64) * eps, "returned residual {:e}", out.relative_residual);
        prop_assert!(out.orthogonality <= 50.0 * (n.max(1) as f64) * eps, "returned orthogonality {:e}", out.orthogonality);
        // each eigenvalue's backward error: σ_min(A − λI) ≤ c n ε ‖A‖ (faer's SVD, on up to
        // six eigenvalues spread over T's diagonal; scaled by a power of two for the SVD)
        let k = 2f64.powi(-e);
        for idx in (0..eig.len()).step_by((eig.len() / 6).max(1)) {
            let z = eig[idx];
            let shifted = Mat::<c64>::from_fn(n, n, |i, j| {
                c64::new(a[(i, j)] * k, 0.0) - if i == j { z * k } else { c64::new(0.0, 0.0) }
            });
            let smin = shifted.singular_values().unwrap().last().copied().unwrap() / k;
            prop_assert!(smin <= 100.0 * (n as f64) * eps * na, "σ_min(A − λI) = {:e} for λ = {}, ‖A‖ = {:e}", smin, z, na);
        }
        if let Some(exact) = exact {
            let d = multiset_distance(&eig, &exact);
            prop_assert!(d <= 100.0 * (n.max(1) as f64) * eps * na, "eigenvalues off by {:e} (‖A‖ = {:e})", d, na);
        }
    }
}

#[test]
fn real_schur_rejects_bad_input() {
    let mut a = gaussian(5, 5, 3);
    a[(2, 4)] = f64::NAN;
    match real_schur(a.as_ref(), &SchurOptions::default()) {
        Err(LinalgError::NonFinite { row: 2, col: 4, .. }) => {}
        other => panic!("NaN entry: {other:?}"),
    }
    a[(2, 4)] = f64::INFINITY;
    assert!(matches!(
        real_schur(a.as_ref(), &SchurOptions::default()),
        Err(LinalgError::NonFinite { row: 2, col: 4, .. })
    ));
    let r = gaussian(3, 4, 1);
    match real_schur(r.as_ref(), &SchurOptions::default()) {
        Err(LinalgError::NotSquare {
            nrows: 3, ncols: 4, ..
        }) => {}
        other => panic!("3 x 4: {other:?}"),
    }
    // order 0 and 1
    let e = real_schur(Mat::<f64>::zeros(0, 0).as_ref(), &SchurOptions::default()).unwrap();
    assert_eq!((e.u.nrows(), e.t.nrows()), (0, 0));
    let one = real_schur(
        Mat::<f64>::from_fn(1, 1, |_, _| -3.5).as_ref(),
        &SchurOptions::default(),
    )
    .unwrap();
    assert_eq!((one.u[(0, 0)], one.t[(0, 0)]), (1.0, -3.5));
}

#[test]
fn real_schur_on_two_threads_is_a_schur_form() {
    let a = gaussian(300, 300, 11);
    let opts = SchurOptions {
        threads: flexspace::Threads::new(2),
    };
    let out = real_schur(a.as_ref(), &opts).unwrap();
    let back = frob(&(&out.u * &out.t * out.u.transpose() - &a));
    assert!(back <= 50.0 * 300.0 * f64::EPSILON * frob(&a), "{back:e}");
}
