//! Pole placement against independent oracles: the characteristic polynomial of A − BK
//! (Hessenberg, no eigen solver) against the polynomial of the requested poles; the unique
//! single-input gain against Ackermann's formula; the eigenvalue condition numbers against
//! their bound cond₂(X); scaling; KNV's §4 Example 1 beside SciPy's figures; every documented
//! failure.

use faer::{c64, mat, Mat};
use flexspace::control::{place, ControlError, PlaceMethod, PlaceOptions, PlaceOutcome};
use flexspace::linalg::{charpoly, CharpolyMethod};
use proptest::prelude::*;

use crate::common::{cases_skipping_at_most_half, gaussian, skip};

/// Coefficients of ∏(s − pᵢ), highest first (the oracle's polynomial).
fn poly_of(poles: &[c64]) -> Vec<f64> {
    let mut c = vec![c64::new(1.0, 0.0)];
    for p in poles {
        let mut next = vec![c64::new(0.0, 0.0); c.len() + 1];
        for (i, v) in c.iter().enumerate() {
            next[i] += *v;
            next[i + 1] -= *v * *p;
        }
        c = next;
    }
    c.iter().map(|z| z.re).collect()
}

/// Random poles: `n` of them, complex pairs with probability ½, one pole repeated up to
/// `max_mult` times.
fn random_poles(n: usize, seed: u64, max_mult: usize) -> Vec<c64> {
    let g = gaussian(2 * n + 2, 1, seed);
    let mut out = Vec::new();
    let mut k = 0;
    while out.len() < n {
        let re = -0.5 - g[(k, 0)].abs();
        let im = g[(k + 1, 0)];
        k += 2;
        if n - out.len() >= 2 && im > 0.0 {
            out.push(c64::new(re, 2.0 * im));
            out.push(c64::new(re, -2.0 * im));
        } else {
            out.push(c64::new(re, 0.0));
        }
    }
    // repeat the first real pole (if any) up to max_mult times
    if let Some(i) = out.iter().position(|z| z.im == 0.0) {
        let p = out[i];
        let mut copies = 1;
        for z in out.iter_mut() {
            if copies >= max_mult {
                break;
            }
            if z.im == 0.0 && *z != p {
                *z = p;
                copies += 1;
            }
        }
    }
    out
}

/// The characteristic polynomial of A − BK (Hessenberg reduction) against that of the poles,
/// coefficient by coefficient relative to the largest.
fn charpoly_error(a: &Mat<f64>, b: &Mat<f64>, p: &PlaceOutcome) -> f64 {
    let acl = a - b * &p.k;
    let got = charpoly(acl.as_ref(), &CharpolyMethod::Hessenberg.into())
        .unwrap()
        .coefficients;
    let want = poly_of(&p.requested);
    let scale = want.iter().chain(&got).fold(1.0f64, |m, v| m.max(v.abs()));
    got.iter()
        .zip(&want)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max)
}

fn check_evidence(p: &PlaceOutcome) {
    let n = p.requested.len();
    assert_eq!(p.achieved.len(), n);
    for i in 0..n {
        assert!(
            p.errors[i] <= p.tolerance,
            "pole {i}: {} > {}",
            p.errors[i],
            p.tolerance
        );
        assert!(
            (p.achieved[i] - p.requested[i]).norm() == p.errors[i],
            "error is the distance"
        );
        // κᵢ ≥ 1 and κᵢ ≤ ‖X‖₂‖X⁻¹‖₂ for unit columns
        let s = p.sensitivities[i];
        assert!(s >= 1.0 - 1e-9, "sensitivity {s} < 1");
        if p.eigenvector_condition.is_finite() {
            assert!(
                s <= p.eigenvector_condition * (1.0 + 1e-8),
                "sensitivity {s} above cond {}",
                p.eigenvector_condition
            );
        }
    }
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(64))]

    /// Random controllable pairs and poles (real, complex pairs, a pole repeated up to rank B
    /// times): the closed loop's characteristic polynomial is the requested one.
    #[test]
    fn random_placements_have_the_requested_polynomial(n in 1usize..11, m in 1usize..5, seed in any::<u64>()) {
        let m = m.min(n);
        let a = gaussian(n, n, seed);
        let b = gaussian(n, m, seed ^ 1);
        let poles = random_poles(n, seed ^ 2, m);
        let p = match place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()) {
            Ok(p) => p,
            // a random pair can be near-uncontrollable; the error must then say why
            Err(ControlError::Inaccurate { sensitivity, .. }) => {
                prop_assert!(sensitivity > 1e5, "inaccurate at sensitivity {sensitivity}");
                return Err(skip("a near-uncontrollable pair"));
            }
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        check_evidence(&p);
        let kappa = p.sensitivities.iter().cloned().fold(1.0, f64::max);
        let err = charpoly_error(&a, &b, &p);
        prop_assert!(err <= 1e-10 * kappa.max(1.0) * (n as f64), "charpoly error {err:e} (kappa {kappa:e})");
    }

    /// One input: the gain is unique, so KNV (no freedom, no sweep) and Ackermann's formula
    /// must agree on small well-conditioned problems.
    #[test]
    fn single_input_agrees_with_ackermann(n in 1usize..7, seed in any::<u64>()) {
        let a = gaussian(n, n, seed);
        let b = gaussian(n, 1, seed ^ 1);
        let poles = random_poles(n, seed ^ 2, 1);
        let (Ok(p), Ok(q)) = (
            place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()),
            place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default().with_method(PlaceMethod::Ackermann)),
        ) else {
            return Err(skip("a placement refused"));
        };
        prop_assert_eq!(p.sweeps, 0);
        let scale = p.k.norm_l2().max(1.0);
        let diff = (&p.k - &q.k).norm_l2() / scale;
        let kappa = p.sensitivities.iter().cloned().fold(1.0, f64::max);
        prop_assert!(diff <= 1e-9 * kappa, "KNV and Ackermann differ by {diff:e} (kappa {kappa:e})");
    }

    /// Scaling A and the poles by 2^e scales the gain by 2^e (B fixed) and leaves the
    /// eigenvector condition unchanged; huge and tiny scales included.
    #[test]
    fn scaling_a_and_the_poles(n in 2usize..7, seed in any::<u64>(), e in -300i32..300) {
        let a = gaussian(n, n, seed);
        let b = gaussian(n, 2, seed ^ 1);
        let poles = random_poles(n, seed ^ 2, 2);
        let s = 2f64.powi(e);
        let as_ = Mat::from_fn(n, n, |i, j| s * a[(i, j)]);
        let ps: Vec<c64> = poles.iter().map(|z| *z * s).collect();
        let (Ok(p), Ok(q)) = (
            place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()),
            place(as_.as_ref(), b.as_ref(), &ps, &PlaceOptions::default()),
        ) else {
            return Err(skip("a placement refused"));
        };
        let ks = Mat::from_fn(p.k.nrows(), n, |i, j| s * p.k[(i, j)]);
        let diff = (&q.k - &ks).norm_l2() / ks.norm_l2();
        prop_assert!(diff < 1e-8, "scaled gain differs by {diff:e}");
        prop_assert!((q.eigenvector_condition / p.eigenvector_condition - 1.0).abs() < 1e-6);
        for z in &q.errors {
            prop_assert!(z.is_finite());
        }
    }
}

/// KNV (1985) §4 Example 1 (A, B as printed there; SciPy's test suite has B in a transposed
/// reading, so its figures below were measured on the printed B). SciPy 1.x place_poles on the
/// same data (2026-12-12): KNV0 cond₂(X) = 4.2794, YT 4.5127 (real poles); YT 5.5484 for the
/// complex poles −1 ± 2i, −3 ± i; YT 28.021 for 2, 2, 3, 3.
#[test]
fn knv_example_1_beside_scipy() {
    let a = mat![
        [1.380, -0.2077, 6.715, -5.676],
        [-0.5814, -4.290, 0.0, 0.6750],
        [1.067, 4.273, -6.654, 5.893],
        [0.0480, 4.273, 1.343, -2.104]
    ];
    let b = mat![[0.0, 0.0], [5.679, 0.0], [1.136, -3.146], [1.136, 0.0]];
    let real = |v: &[f64]| v.iter().map(|&x| c64::new(x, 0.0)).collect::<Vec<_>>();
    let cases: [(Vec<c64>, f64); 3] = [
        (real(&[-0.2, -0.5, -5.0566, -8.6659]), 4.2794),
        (
            vec![
                c64::new(-1.0, 2.0),
                c64::new(-1.0, -2.0),
                c64::new(-3.0, 1.0),
                c64::new(-3.0, -1.0),
            ],
            5.5484,
        ),
        (real(&[2.0, 2.0, 3.0, 3.0]), 28.021),
    ];
    for (poles, scipy) in cases {
        let p = place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()).unwrap();
        check_evidence(&p);
        assert!(charpoly_error(&a, &b, &p) < 1e-13);
        assert!(p.errors.iter().all(|e| *e < 1e-12), "{:?}", p.errors);
        // no worse than SciPy's best (1 % slack for the last digit printed)
        assert!(
            p.eigenvector_condition <= 1.01 * scipy,
            "cond {} vs SciPy {scipy}",
            p.eigenvector_condition
        );
    }
}

/// B square and invertible: every eigenvector is admissible, and KNV makes X orthogonal for
/// distinct real poles (cond → 1).
#[test]
fn full_rank_input_gives_orthogonal_eigenvectors() {
    let n = 6;
    let a = gaussian(n, n, 7);
    let b = gaussian(n, n, 8);
    let poles: Vec<c64> = (0..n).map(|i| c64::new(-1.0 - i as f64, 0.0)).collect();
    let p = place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()).unwrap();
    check_evidence(&p);
    assert!(
        p.eigenvector_condition < 1.0 + 1e-6,
        "{}",
        p.eigenvector_condition
    );
}

#[test]
fn documented_failures_are_typed_errors() {
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 2.0, 3.0]];
    let b = mat![[0.0], [0.0], [1.0]];
    let o = PlaceOptions::default();
    let re = |v: &[f64]| v.iter().map(|&x| c64::new(x, 0.0)).collect::<Vec<_>>();
    assert!(matches!(
        place(a.as_ref(), b.as_ref(), &re(&[-1.0, -2.0]), &o),
        Err(ControlError::PoleCount {
            expected: 3,
            found: 2
        })
    ));
    assert!(matches!(
        place(a.as_ref(), b.as_ref(), &re(&[-1.0, -1.0, -2.0]), &o),
        Err(ControlError::Multiplicity {
            multiplicity: 2,
            rank_b: 1,
            ..
        })
    ));
    assert!(matches!(
        place(
            a.as_ref(),
            b.as_ref(),
            &re(&[-1.0, -1.0, -2.0]),
            &o.clone().with_method(PlaceMethod::Ackermann)
        ),
        Err(ControlError::Multiplicity { .. })
    ));
    assert!(matches!(
        place(
            a.as_ref(),
            b.as_ref(),
            &[
                c64::new(-1.0, 1.0),
                c64::new(-1.0, 2.0),
                c64::new(-3.0, 0.0)
            ],
            &o
        ),
        Err(ControlError::UnpairedComplex { index: 0, .. })
    ));
    assert!(matches!(
        place(
            a.as_ref(),
            b.as_ref(),
            &[
                c64::new(f64::NAN, 0.0),
                c64::new(-1.0, 0.0),
                c64::new(-3.0, 0.0)
            ],
            &o
        ),
        Err(ControlError::NonFinitePole { index: 0 })
    ));
    // an uncontrollable pair: the third state is not reached
    let a2 = mat![[-1.0, 1.0, 0.0], [0.0, -2.0, 0.0], [0.0, 0.0, 5.0]];
    let b2 = mat![[0.0], [1.0], [0.0]];
    match place(a2.as_ref(), b2.as_ref(), &re(&[-1.0, -2.0, -3.0]), &o) {
        Err(ControlError::NotControllable {
            controllable_dim: 2,
            n: 3,
            uncontrollable,
        }) => assert!((uncontrollable[0][0] - 5.0).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        place(
            a2.as_ref(),
            b2.as_ref(),
            &re(&[-1.0, -2.0, -3.0]),
            &o.clone().with_method(PlaceMethod::Ackermann)
        ),
        Err(ControlError::NotControllable { .. })
    ));
    let b3 = Mat::<f64>::zeros(3, 2);
    assert!(matches!(
        place(a.as_ref(), b3.as_ref(), &re(&[-1.0, -2.0, -3.0]), &o),
        Err(ControlError::NotControllable {
            controllable_dim: 0,
            ..
        })
    ));
    assert!(matches!(
        place(
            a.as_ref(),
            gaussian(3, 2, 1).as_ref(),
            &re(&[-1.0, -2.0, -3.0]),
            &o.clone().with_method(PlaceMethod::Ackermann)
        ),
        Err(ControlError::SingleInputOnly { inputs: 2 })
    ));
    let mut bad = a.clone();
    bad[(1, 2)] = f64::INFINITY;
    assert!(matches!(
        place(bad.as_ref(), b.as_ref(), &re(&[-1.0, -2.0, -3.0]), &o),
        Err(ControlError::Linalg(_))
    ));
    // an ill-conditioned request: 12 states, one input, poles far from A's spectrum: the
    // Ackermann gain misplaces them and says so
    let n = 12;
    let a4 = gaussian(n, n, 3);
    let b4 = gaussian(n, 1, 4);
    let far: Vec<c64> = (0..n)
        .map(|i| c64::new(-100.0 - 10.0 * i as f64, 0.0))
        .collect();
    match place(
        a4.as_ref(),
        b4.as_ref(),
        &far,
        &o.clone().with_method(PlaceMethod::Ackermann),
    ) {
        Err(ControlError::Inaccurate {
            error, tolerance, ..
        }) => assert!(error > tolerance),
        Ok(p) => check_evidence(&p),
        Err(e) => panic!("{e}"),
    }
}

/// Rank-deficient B (a repeated actuator): the dependent column gets the minimum-norm share.
#[test]
fn dependent_input_columns() {
    let n = 5;
    let a = gaussian(n, n, 11);
    let g = gaussian(n, 2, 12);
    let b = Mat::from_fn(n, 3, |i, j| if j < 2 { g[(i, j)] } else { g[(i, 0)] });
    let poles: Vec<c64> = (0..n)
        .map(|i| c64::new(-1.0 - 0.5 * i as f64, 0.0))
        .collect();
    let p = place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()).unwrap();
    check_evidence(&p);
    assert!(charpoly_error(&a, &b, &p) < 1e-10);
    // minimum norm: columns 0 and 2 share the load equally
    for j in 0..n {
        assert!((p.k[(0, j)] - p.k[(2, j)]).abs() < 1e-10 * p.k.norm_l2());
    }
}
