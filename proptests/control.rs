//! Numerical controllability: the staircase against constructions of known controllable
//! dimension under random orthogonal changes of basis and scalings, Kalman/PBH/staircase
//! agreement on well-conditioned pairs, the second-order reduction theorem, damping, the
//! distance estimate against exact cases and its own optimality, and structural ⇒ numerical.

use faer::{c64, Mat};
use flexspace::control::*;
use flexspace::linalg::dense_eigenvalues;
use flexspace::structure::structural_controllability;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::*;

fn orthogonal(n: usize, seed: u64) -> Mat<f64> {
    gaussian(n, n, seed).qr().compute_Q()
}

fn scaled(x: &Mat<f64>, s: f64) -> Mat<f64> {
    Mat::<f64>::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)] * s)
}

/// A pair with controllable dimension exactly n1: (A11, B1) generic, A21 = 0, B2 = 0, A22
/// coupled into the rest through A12 — hidden by a random orthogonal similarity.
fn hidden_pair(n1: usize, n2: usize, m: usize, seed: u64) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let n = n1 + n2;
    let g = gaussian(n, n, seed);
    let a = Mat::<f64>::from_fn(n, n, |i, j| if i >= n1 && j < n1 { 0.0 } else { g[(i, j)] });
    let gb = gaussian(n, m, seed ^ 5);
    let b = Mat::<f64>::from_fn(n, m, |i, j| if i >= n1 { 0.0 } else { gb[(i, j)] });
    let a22 = Mat::<f64>::from_fn(n2, n2, |i, j| a[(n1 + i, n1 + j)]);
    let q = orthogonal(n, seed ^ 9);
    (&q * &a * q.transpose(), &q * &b, a22)
}

/// As [`hidden_pair`], hidden by a random permutation similarity instead (exact in floating
/// point: the uncontrollable structure survives to the last bit, so even Kalman's test at
/// NumPy's tolerance must see it — under a rotation it does not, measured at n = 2).
fn hidden_pair_permuted(n1: usize, n2: usize, m: usize, seed: u64) -> (Mat<f64>, Mat<f64>) {
    let n = n1 + n2;
    let g = gaussian(n, n, seed);
    let a = Mat::<f64>::from_fn(n, n, |i, j| if i >= n1 && j < n1 { 0.0 } else { g[(i, j)] });
    let gb = gaussian(n, m, seed ^ 5);
    let b = Mat::<f64>::from_fn(n, m, |i, j| if i >= n1 { 0.0 } else { gb[(i, j)] });
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 13);
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        p.swap(i, rng.random_range(0..=i));
    }
    (
        Mat::<f64>::from_fn(n, n, |i, j| a[(p[i], p[j])]),
        Mat::<f64>::from_fn(n, m, |i, j| b[(p[i], j)]),
    )
}

fn default() -> ControllabilityOptions {
    ControllabilityOptions::default()
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(128))]

    /// The basis-invariance requirement, with A and B scaled by 10^±100 as well.
    #[test]
    fn staircase_finds_the_hidden_uncontrollable_part(
        n1 in 0usize..14, n2 in 0usize..8, m in 1usize..4, seed in any::<u64>(),
        ea in -100i32..100, eb in -100i32..100,
    ) {
        prop_assume!(n1 + n2 > 0);
        let (a, b, a22) = hidden_pair(n1, n2, m, seed);
        let (sa, sb) = (10f64.powi(ea), 10f64.powi(eb));
        let (a, b) = (scaled(&a, sa), scaled(&b, sb));
        let n = n1 + n2;
        let c = controllability(a.as_ref(), b.as_ref(), &default()).unwrap();
        prop_assert_eq!(c.controllable_dim, n1, "stairs {:?} decisions {:?}", c.stairs, c.decisions);
        prop_assert_eq!(c.controllable, n2 == 0);
        prop_assert_eq!(c.stairs.iter().sum::<usize>(), c.staircase_dim);
        prop_assert!(c.stairs.windows(2).all(|w| w[0] >= w[1]));
        // T orthogonal; T Ã Tᵀ = A and T B̃ = B to working precision
        let tol = 1e-13 * n as f64;
        prop_assert!(max_abs_diff(&(c.t.transpose() * &c.t), &Mat::identity(n, n)) <= tol);
        prop_assert!(max_abs_diff(&(&c.t * &c.a * c.t.transpose()), &a) <= 10.0 * tol * max_abs(&a).max(f64::MIN_POSITIVE) * n as f64);
        prop_assert!(max_abs_diff(&(&c.t * &c.b), &b) <= 10.0 * tol * max_abs(&b).max(f64::MIN_POSITIVE) * n as f64);
        // the uncontrollable eigenvalues are those of A22 (in A's units)
        let want: Vec<c64> = dense_eigenvalues(a22.as_ref()).unwrap().into_iter().map(|z| z * sa).collect();
        prop_assert_eq!(c.uncontrollable_eigenvalues.len(), want.len());
        let scale = sa * (1.0 + max_abs(&a22));
        let got: Vec<c64> = c.uncontrollable_eigenvalues.iter().map(|z| z / scale).collect();
        let want: Vec<c64> = want.iter().map(|z| z / scale).collect();
        prop_assert!(multiset_distance(&got, &want) <= 1e-6, "{:?} vs {:?}", got, want);
        // staircase form, exactly: Tᵀ B zero below the first stair, Ã₂₁ zero
        let r0 = c.stairs.first().copied().unwrap_or(0);
        for i in r0..n {
            for j in 0..m {
                prop_assert_eq!(c.b[(i, j)], 0.0);
            }
        }
        let k = c.staircase_dim;
        for i in k..n {
            for j in 0..k {
                prop_assert_eq!(c.a[(i, j)], 0.0);
            }
        }
    }

    #[test]
    fn kalman_pbh_and_staircase_agree_on_small_well_conditioned_pairs(n in 1usize..7, m in 1usize..3, seed in any::<u64>(), hide in any::<bool>()) {
        let (a, b) = if hide {
            hidden_pair_permuted(n - 1, 1, m, seed)
        } else {
            (gaussian(n, n, seed), gaussian(n, m, seed ^ 3))
        };
        // well-conditioned: eigenvalues 0.05 apart, and (if controllable) a margin of 1e-3
        let ev = dense_eigenvalues(a.as_ref()).unwrap();
        let sep = (0..ev.len()).flat_map(|i| (0..i).map(move |j| (i, j))).map(|(i, j)| (ev[i] - ev[j]).norm()).fold(f64::INFINITY, f64::min);
        prop_assume!(sep >= 0.05);
        let p = pbh(a.as_ref(), b.as_ref()).unwrap();
        prop_assume!(hide || p.min_sv >= 1e-3);
        let c = controllability(a.as_ref(), b.as_ref(), &default()).unwrap();
        let k = kalman_rank(a.as_ref(), b.as_ref()).unwrap();
        prop_assert_eq!(c.controllable, !hide);
        prop_assert_eq!(c.controllable_dim, if hide { n - 1 } else { n });
        prop_assert_eq!(k, if hide { n - 1 } else { n }, "kalman rank");
        prop_assert_eq!(p.controllable, !hide, "pbh margins {:?}", p.margins);
        let d = distance_estimate(a.as_ref(), b.as_ref()).unwrap();
        prop_assert!(d.distance <= p.min_sv);
        if hide {
            prop_assert!(d.distance <= 1e-12 * (1.0 + max_abs(&a)), "{:?}", d);
        }
    }

    /// Pattern-level verdicts (the structure module) against numerical verdicts on values:
    /// structurally uncontrollable ⇒ uncontrollable for all values; structurally controllable
    /// ⇒ controllable for generic values.
    #[test]
    fn structural_and_numerical_controllability_agree_on_generic_values((ap, bp) in pair(9, 3), seed in any::<u64>()) {
        if ap.nrows() == 0 {
            return Err(skip("an empty A is an error, tested in bad_input_is_an_error"));
        }
        let v = structural_controllability(&ap, &bp).unwrap();
        let a = fill(&ap, seed);
        let b = fill(&bp, seed ^ 1);
        let c = controllability(a.as_ref(), b.as_ref(), &default()).unwrap();
        prop_assert_eq!(c.controllable, v.controllable, "structural {:?}, decisions {:?}", v, c.decisions);
        // the generic Kalman rank (exact, mod p) is the dimension of the controllable subspace
        prop_assert_eq!(c.controllable_dim, generic_kalman_rank(&ap, &bp, seed));
    }

    /// Chapter III's theorem (eqs 12–15): with D′ = 0 the 2n-state pair has controllable
    /// subspace R ⊕ R — checked against the 2n-state staircase itself.
    #[test]
    fn second_order_reduction_theorem(n1 in 0usize..7, n2 in 0usize..4, m in 1usize..3, seed in any::<u64>()) {
        prop_assume!(n1 + n2 > 0);
        let (a, b, _) = hidden_pair(n1, n2, m, seed);
        let red = second_order_controllability(a.as_ref(), None, b.as_ref(), &default()).unwrap();
        prop_assert!(red.reduced);
        let (abar, bbar) = second_order_pair(a.as_ref(), None, b.as_ref()).unwrap();
        let fullc = controllability(abar.as_ref(), bbar.as_ref(), &default()).unwrap();
        prop_assert_eq!(red.controllable_dim, 2 * n1);
        prop_assert_eq!(fullc.controllable_dim, 2 * n1, "decisions {:?}", fullc.decisions);
        prop_assert_eq!(red.controllable, fullc.controllable);
    }

    /// Damping and actuator locations (Chapter III): an actuator at a node of a mode (bᵀv = 0)
    /// cannot control it without damping or with proportional (Rayleigh) damping, whatever the
    /// structure; random non-proportional damping makes the same location work.
    #[test]
    fn nonproportional_damping_allows_more_actuator_locations(n in 2usize..8, seed in any::<u64>(), alpha in 0.01f64..1.0, beta in 0.001f64..0.1) {
        // K = Q diag(ω²) Qᵀ with distinct frequencies, M = I: A = −K
        let q = orthogonal(n, seed);
        let w2: Vec<f64> = (0..n).map(|i| (1.0 + i as f64) * (1.0 + 0.3 * (i as f64).sin().abs())).collect();
        let k = Mat::<f64>::from_fn(n, n, |i, j| (0..n).map(|p| q[(i, p)] * w2[p] * q[(j, p)]).sum());
        let a = scaled(&k, -1.0);
        // an actuator orthogonal to mode 0's shape: b a combination of the other mode shapes
        // (not g − (vᵀg)v, whose cancellation leaves b ⟂ v only to ε‖g‖ ≫ ε‖b‖)
        let g = gaussian(n, 1, seed ^ 7);
        let b = Mat::<f64>::from_fn(n, 1, |i, _| (1..n).map(|p| q[(i, p)] * g[(p, 0)]).sum());
        let undamped = second_order_controllability(a.as_ref(), None, b.as_ref(), &default()).unwrap();
        prop_assert_eq!(undamped.controllable_dim, 2 * n - 2);
        let rayleigh = Mat::<f64>::from_fn(n, n, |i, j| -(alpha * f64::from(u8::from(i == j)) + beta * k[(i, j)]));
        let prop = second_order_controllability(a.as_ref(), Some(rayleigh.as_ref()), b.as_ref(), &default()).unwrap();
        prop_assert!(!prop.reduced);
        prop_assert_eq!(prop.controllable_dim, 2 * n - 2, "decisions {:?}", prop.staircase.decisions);
        // D = L Lᵀ / n + 0.1 I (symmetric positive definite, not a combination of I and K)
        let l = gaussian(n, n, seed ^ 11);
        let dmat = Mat::<f64>::from_fn(n, n, |i, j| -((0..n).map(|p| l[(i, p)] * l[(j, p)]).sum::<f64>() / n as f64 + 0.1 * f64::from(u8::from(i == j))));
        let damped = second_order_controllability(a.as_ref(), Some(dmat.as_ref()), b.as_ref(), &default()).unwrap();
        let margin = distance_estimate(
            second_order_pair(a.as_ref(), Some(dmat.as_ref()), b.as_ref()).unwrap().0.as_ref(),
            second_order_pair(a.as_ref(), Some(dmat.as_ref()), b.as_ref()).unwrap().1.as_ref(),
        ).unwrap();
        prop_assume!(margin.distance >= 1e-6);
        prop_assert!(damped.controllable, "decisions {:?}", damped.staircase.decisions);
    }

    /// A free structure: repeated zero eigenvalues (rigid-body modes) plus distinct flexible
    /// frequencies, modal input matrix Φ (modes × actuators) with chosen rank and zero rows,
    /// hidden by an orthogonal change of basis: the controllable dimension of (−Ω², Φ) is
    /// rank(Φ_rigid) + #(flexible rows ≠ 0).
    #[test]
    fn rigid_body_modes_repeated_zero_eigenvalue(rigid in 1usize..7, flex in 0usize..6, p in 1usize..5, rank in 0usize..7, dead in 0usize..3, seed in any::<u64>()) {
        let n = rigid + flex;
        let rank = rank.min(rigid).min(p);
        let dead = dead.min(flex);
        let l = gaussian(rigid, rank, seed);
        let r = gaussian(rank, p, seed ^ 1);
        let g = gaussian(n, p, seed ^ 2);
        let phi = Mat::<f64>::from_fn(n, p, |i, j| {
            if i < rigid { (0..rank).map(|t| l[(i, t)] * r[(t, j)]).sum() }
            else if i < rigid + dead { 0.0 } else { g[(i, j)] }
        });
        let om2 = Mat::<f64>::from_fn(n, n, |i, j| if i == j && i >= rigid { -((1 + i - rigid) as f64).powi(2) } else { 0.0 });
        let q = orthogonal(n, seed ^ 3);
        let a = &q * &om2 * q.transpose();
        let b = &q * &phi;
        let c = controllability(a.as_ref(), b.as_ref(), &default()).unwrap();
        prop_assert_eq!(c.controllable_dim, rank + flex - dead, "decisions {:?}", c.decisions);
        let s = second_order_controllability(a.as_ref(), None, b.as_ref(), &default()).unwrap();
        prop_assert_eq!(s.controllable_dim, 2 * (rank + flex - dead));
    }

    /// The distance estimate is a local minimum: no small step in λ lowers σ_min[A − λI, B]
    /// (beyond rounding), it never exceeds the PBH minimum, and it is exact for n = 1 (d = ‖b‖).
    /// The neighbourhood is probed where the kernel's own polish does not look (it tries the 8
    /// compass directions at σ/8 and σ/64): 64 directions of random angle at radii spread
    /// log-uniformly over [1e-4, 1e-1], plus a polar grid of 24 angles × 6 radii, with σ_min
    /// from faer's SVD of [A − λI, B] formed here. Allowed decrease: 1e-3 h at distance h (a
    /// minimum along a kink's valley is flat to first order only inside the valley; a descent
    /// direction would lower σ_min by ≈ h |∇σ|, and |∇σ| ≤ 1 is the Lipschitz constant).
    #[test]
    fn distance_estimate_is_a_local_minimum(n in 1usize..6, m in 1usize..3, seed in any::<u64>()) {
        let a = gaussian(n, n, seed);
        let b = scaled(&gaussian(n, m, seed ^ 1), 0.1);
        let d = distance_estimate(a.as_ref(), b.as_ref()).unwrap();
        let p = pbh(a.as_ref(), b.as_ref()).unwrap();
        prop_assert!(d.distance <= p.min_sv * (1.0 + 1e-12));
        prop_assert!(d.distance >= 0.0);
        if n == 1 {
            let nb = (0..m).map(|j| b[(0, j)].powi(2)).sum::<f64>().sqrt();
            prop_assert!((d.distance - nb).abs() <= 1e-14 * nb.max(1.0));
        }
        let smin = |z: c64| {
            let mat = Mat::<c64>::from_fn(n, n + m, |i, j| {
                if j < n {
                    c64::new(a[(i, j)], 0.0) - if i == j { z } else { c64::new(0.0, 0.0) }
                } else {
                    c64::new(b[(i, j - n)], 0.0)
                }
            });
            *mat.singular_values().unwrap().last().unwrap()
        };
        // the reported distance is σ_min at the reported λ
        prop_assert!((smin(d.lambda) - d.distance).abs() <= 1e-12 * (1.0 + d.distance), "sigma_min at lambda {:e}, reported {:e}", smin(d.lambda), d.distance);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xd15);
        let mut probes: Vec<c64> = (0..64).map(|_| {
            let h = 10f64.powf(rng.random_range(-4.0..-1.0));
            let t = rng.random_range(0.0..std::f64::consts::TAU);
            c64::new(h * t.cos(), h * t.sin())
        }).collect();
        for k in 0..24 {
            let t = std::f64::consts::TAU * (k as f64 + 0.5) / 24.0;
            for h in [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2] {
                probes.push(c64::new(h * t.cos(), h * t.sin()));
            }
        }
        for dz in probes {
            let s = smin(d.lambda + dz);
            prop_assert!(s >= d.distance - 1e-3 * dz.norm(), "step {}: sigma_min {} < {} at lambda {}", dz, s, d.distance, d.lambda);
        }
    }
}

/// Kalman's test fails where the staircase is right: `A = Q diag(1..30) Qᵀ`, `b = Q·1`
/// (controllable: distinct eigenvalues, every mode excited).
#[test]
fn kalman_rank_fails_where_the_staircase_is_right() {
    let n = 30;
    let q = orthogonal(n, 42);
    let d = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 });
    let a = &q * &d * q.transpose();
    let b = &q * Mat::<f64>::from_fn(n, 1, |_, _| 1.0);
    let k = kalman_rank(a.as_ref(), b.as_ref()).unwrap();
    let c = controllability(a.as_ref(), b.as_ref(), &default()).unwrap();
    let p = pbh(a.as_ref(), b.as_ref()).unwrap();
    assert!(k < n, "kalman rank {k}");
    assert!(c.controllable, "{:?}", c.decisions);
    assert!(p.controllable && p.min_sv > 1e-3, "pbh {}", p.min_sv);
}

/// The side-by-side: random controllable single-input pairs (standard normal A, b) of
/// order 10 … 400 are controllable by the staircase; Kalman's rank fails from n = 20 on for
/// unscaled A (see `benches/peers/control_peers.py` for NumPy's and SLICOT's answers).
#[test]
fn random_single_input_pairs_are_controllable() {
    for (n, seed) in [
        (10, 1010u64),
        (20, 1020),
        (40, 1040),
        (80, 1080),
        (200, 1200),
        (400, 1400),
    ] {
        let a = gaussian(n, n, seed);
        let b = gaussian(n, 1, seed ^ 1);
        let c = controllability(a.as_ref(), b.as_ref(), &default()).unwrap();
        assert!(c.controllable, "n = {n}: {:?}", c.decisions);
        assert_eq!(c.stairs, vec![1; n]);
        if n == 80 {
            assert!(kalman_rank(a.as_ref(), b.as_ref()).unwrap() < n);
        }
    }
}

/// Hidden uncontrollable blocks of order 40 and 80 (the family on which SLICOT's AB01ND at
/// its default tolerance says "controllable": measured 40 for 20 + 20 and 80 for 60 + 20).
#[test]
fn hidden_blocks_of_order_40_and_80() {
    for (n1, n2, seed) in [
        (30, 10, 7u64),
        (35, 5, 8),
        (20, 20, 9),
        (60, 20, 10),
        (100, 50, 11),
    ] {
        let (a, b, _) = hidden_pair(n1, n2, 1, seed);
        let c = controllability(a.as_ref(), b.as_ref(), &default()).unwrap();
        assert_eq!(c.controllable_dim, n1, "{n1}+{n2}: {:?}", c.decisions);
    }
}

#[test]
fn bad_input_is_an_error() {
    let o = default();
    let a = Mat::<f64>::zeros(3, 2);
    let b = Mat::<f64>::zeros(3, 1);
    assert!(controllability(a.as_ref(), b.as_ref(), &o)
        .unwrap_err()
        .to_string()
        .contains("square"));
    let a = Mat::<f64>::zeros(3, 3);
    let b2 = Mat::<f64>::zeros(2, 1);
    assert!(controllability(a.as_ref(), b2.as_ref(), &o)
        .unwrap_err()
        .to_string()
        .contains("3 rows"));
    let mut an = Mat::<f64>::zeros(3, 3);
    an[(1, 2)] = f64::NAN;
    let e = controllability(an.as_ref(), b.as_ref(), &o)
        .unwrap_err()
        .to_string();
    assert!(e.contains("(1, 2)") && e.contains("NaN"), "{e}");
    let mut bi = Mat::<f64>::zeros(3, 1);
    bi[(2, 0)] = f64::INFINITY;
    assert!(pbh(a.as_ref(), bi.as_ref()).is_err());
    assert!(kalman_rank(a.as_ref(), bi.as_ref()).is_err());
    assert!(distance_estimate(a.as_ref(), bi.as_ref()).is_err());
    let e0 = Mat::<f64>::zeros(0, 0);
    let b0 = Mat::<f64>::zeros(0, 1);
    assert!(controllability(e0.as_ref(), b0.as_ref(), &o)
        .unwrap_err()
        .to_string()
        .contains("empty"));
    assert!(controllability(a.as_ref(), b.as_ref(), &default().with_tol(-1.0)).is_err());
    assert!(controllability(a.as_ref(), b.as_ref(), &default().with_tol(f64::NAN)).is_err());
    assert!(controllability(a.as_ref(), b.as_ref(), &default().with_close_factor(0.5)).is_err());
    assert!(pbh_margin_at(a.as_ref(), b.as_ref(), c64::new(f64::NAN, 0.0)).is_err());
    let d = Mat::<f64>::zeros(2, 2);
    assert!(second_order_pair(a.as_ref(), Some(d.as_ref()), b.as_ref()).is_err());
    // no inputs: valid, nothing reached
    let b_none = Mat::<f64>::zeros(3, 0);
    let c = controllability(a.as_ref(), b_none.as_ref(), &o).unwrap();
    assert_eq!(c.controllable_dim, 0);
    assert_eq!(kalman_rank(a.as_ref(), b_none.as_ref()).unwrap(), 0);
}

/// A modal model with repeated frequencies (drawn from {0, 1, 2, 3}) and an input matrix whose
/// rows on one cluster may be made dependent (rank-deficient) or zero, over six decades of row
/// scale (the modal masses).
fn modal_case(m: usize, p: usize, seed: u64, defect: u8) -> (Vec<f64>, Mat<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let w: Vec<f64> = (0..m)
        .map(|_| f64::from(rng.random_range(0u8..4)))
        .collect();
    let mut b = gaussian(m, p, seed ^ 9);
    for i in 0..m {
        let s = 10f64.powi(rng.random_range(-3..=3));
        for j in 0..p {
            b[(i, j)] *= s;
        }
    }
    let target = w[0];
    let members: Vec<usize> = (0..m).filter(|&i| w[i] == target).collect();
    match defect {
        // a cluster row made a combination of the others in the cluster
        1 if members.len() >= 2 => {
            let (a, c) = (members[0], members[1]);
            for j in 0..p {
                b[(c, j)] = -2.5 * b[(a, j)];
            }
        }
        // a mode no actuator moves
        2 => {
            for j in 0..p {
                b[(members[0], j)] = 0.0;
            }
        }
        _ => {}
    }
    (w, b)
}

proptest! {
    #![proptest_config(crate::common::cases(200))]

    /// The cluster test against the staircase on the second-order pair (the independent
    /// oracle): the same verdict on every random modal model, controllable or not.
    #[test]
    fn modal_cluster_test_agrees_with_the_staircase(
        m in 1usize..9, p in 1usize..5, seed in any::<u64>(), defect in 0u8..3
    ) {
        let (w, b) = modal_case(m, p, seed, defect);
        let v = modal_controllability(&w, b.as_ref(), &ModalControllabilityOptions::default()).unwrap();
        let a = Mat::<f64>::from_fn(m, m, |i, j| if i == j { -w[i] * w[i] } else { 0.0 });
        let s = second_order_controllability(a.as_ref(), None, b.as_ref(), &default()).unwrap();
        prop_assert_eq!(v.controllable, s.controllable, "clusters {:?}", v.clusters);
        // and the clusters partition the modes, each of one frequency
        let mut all: Vec<usize> = v.clusters.iter().flat_map(|c| c.modes.clone()).collect();
        all.sort_unstable();
        prop_assert_eq!(all, (0..m).collect::<Vec<_>>());
        for c in &v.clusters {
            prop_assert!(c.modes.iter().all(|&i| w[i] == w[c.modes[0]]));
            // a cluster larger than the number of inputs is never controlled
            if c.modes.len() > p {
                prop_assert!(!c.controlled);
            }
        }
        if defect == 2 {
            prop_assert!(!v.controllable);
        }
    }
}

#[test]
fn modal_controllability_rejects_bad_input() {
    let b = Mat::<f64>::from_fn(2, 1, |_, _| 1.0);
    let o = ModalControllabilityOptions::default();
    assert!(modal_controllability(&[1.0], b.as_ref(), &o).is_err());
    assert!(modal_controllability(&[1.0, -1.0], b.as_ref(), &o).is_err());
    assert!(modal_controllability(&[1.0, f64::NAN], b.as_ref(), &o).is_err());
    let mut bn = b.clone();
    bn[(1, 0)] = f64::INFINITY;
    assert!(modal_controllability(&[1.0, 2.0], bn.as_ref(), &o).is_err());
    // two modes at one frequency and one actuator: never controllable
    let v = modal_controllability(&[2.0, 2.0], b.as_ref(), &o).unwrap();
    assert!(!v.controllable && v.margin == 0.0);
}

/// A 401-state nilpotent chain (lower shift) driven at its head is controllable: its modal
/// check works on the 401-fold zero eigenvalue's eigenvector basis, whose faer SVD did not
/// converge; the checked SVD takes another route and the verdict is the staircase's.
#[test]
fn long_nilpotent_chain_is_controllable() {
    let n = 401;
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| if i == j + 1 { 1.0 } else { 0.0 });
    let b = faer::Mat::<f64>::from_fn(n, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
    let c = flexspace::control::controllability(a.as_ref(), b.as_ref(), &Default::default())
        .expect("a verdict, not an error");
    assert!(c.controllable, "{c:?}");
    assert_eq!(c.controllable_dim, n);
}
