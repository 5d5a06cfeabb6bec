//! Gramians and balanced reduction against independent oracles: the closed-form Gramians of
//! diagonal models (`W_ij = (BBᵀ)_ij / (a_i + a_j)`), the Hankel singular values' invariance
//! under a state transformation (against √λ(W_c W_o) of the closed forms, by faer's eigen
//! solver), the a-priori bound `‖G − G_r‖_∞ ≤ 2 Σ_{i>r} σᵢ` on a frequency sweep of the two
//! transfer functions computed here by complex solves, the steady-state gain kept by singular
//! perturbation, the full-order reduction reproducing the model, and the bad inputs.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use flexspace::control::{
    balanced_reduction, discrete_gramians, gramians, ControlError, ReductionMethod,
    ReductionOptions, TimeDomain,
};
use flexspace::linalg::LinalgError;
use proptest::prelude::*;

use crate::common::{cases_skipping_at_most_half, gaussian};

/// `G(s) = C (sI − A)⁻¹ B + D` by a complex LU solve.
pub(crate) fn response(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>, s: c64) -> Mat<c64> {
    let n = a.nrows();
    let m = Mat::<c64>::from_fn(n, n, |i, j| {
        let v = c64::new(-a[(i, j)], 0.0);
        if i == j {
            v + s
        } else {
            v
        }
    });
    let bc = Mat::<c64>::from_fn(n, b.ncols(), |i, j| c64::new(b[(i, j)], 0.0));
    let x = m.partial_piv_lu().solve(&bc);
    Mat::<c64>::from_fn(c.nrows(), b.ncols(), |i, j| {
        let mut v = c64::new(d[(i, j)], 0.0);
        for k in 0..n {
            v += x[(k, j)] * c[(i, k)];
        }
        v
    })
}

/// The largest singular value of a complex matrix (faer's SVD).
pub(crate) fn sigma_max(g: &Mat<c64>) -> f64 {
    let s = g.singular_values().expect("SVD of a small matrix");
    s.iter().copied().fold(0.0, f64::max)
}

/// A stable test model: Gaussian A shifted left of its spectral abscissa by a random margin,
/// and optionally made non-normal by a similarity with a badly scaled diagonal.
pub(crate) fn stable_model(
    n: usize,
    m: usize,
    p: usize,
    seed: u64,
    skew: f64,
) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let g = gaussian(n, n, seed);
    let abscissa = flexspace::linalg::dense_eigenvalues(g.as_ref())
        .unwrap()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let shift = abscissa + 0.05 + (seed % 7) as f64 * 0.2;
    let scale: Vec<f64> = (0..n)
        .map(|i| skew.powf(i as f64 / n.max(1) as f64))
        .collect();
    let a = Mat::<f64>::from_fn(n, n, |i, j| {
        (g[(i, j)] - if i == j { shift } else { 0.0 }) * scale[i] / scale[j]
    });
    (
        a,
        gaussian(n, m, seed + 1),
        gaussian(p, n, seed + 2),
        gaussian(p, m, seed + 3),
    )
}

fn rel(x: &Mat<f64>, y: &Mat<f64>) -> f64 {
    (x - y).norm_max() / y.norm_max().max(f64::MIN_POSITIVE)
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(96))]

    #[test]
    fn gramians_of_diagonal_models_have_closed_forms(
        n in 1usize..12, m in 1usize..4, p in 1usize..4, seed in 0u64..1_000_000,
    ) {
        let rates: Vec<f64> = (0..n).map(|i| 0.1 * 100f64.powf(((seed >> i) % 97) as f64 / 96.0)).collect();
        let a = Mat::<f64>::from_fn(n, n, |i, j| if i == j { -rates[i] } else { 0.0 });
        let (b, c) = (gaussian(n, m, seed), gaussian(p, n, seed + 7));
        let (bb, cc) = (&b * b.transpose(), c.transpose() * &c);
        let wc = Mat::<f64>::from_fn(n, n, |i, j| bb[(i, j)] / (rates[i] + rates[j]));
        let wo = Mat::<f64>::from_fn(n, n, |i, j| cc[(i, j)] / (rates[i] + rates[j]));
        let g = gramians(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        prop_assert!(rel(&g.controllability, &wc) < 1e-10, "W_c {}", rel(&g.controllability, &wc));
        prop_assert!(rel(&g.observability, &wo) < 1e-10, "W_o {}", rel(&g.observability, &wo));
        // σ² = λ(W_c W_o) of the closed forms, by faer's (unsymmetric) eigen solver
        let mut want: Vec<f64> = (&wc * &wo)
            .eigenvalues()
            .unwrap()
            .iter()
            .map(|z| z.re.max(0.0).sqrt())
            .collect();
        want.sort_by(|x, y| y.total_cmp(x));
        // the documented accuracy: ε κ σ₁²/σ absolute, κ the condition of the coordinates
        let top = want[0].max(f64::MIN_POSITIVE);
        let bound = |kappa: f64, w: f64| 1e-10 * top + 1e3 * f64::EPSILON * kappa * top * top / w.max(1e-300);
        for (i, (&s, &w)) in g.hankel_singular_values.iter().zip(&want).enumerate() {
            prop_assert!((s - w).abs() <= bound(1.0, w), "diagonal: sigma {i}: {s} vs {w} (top {top})");
        }
        // a random state transformation leaves the σ alone
        let t = gaussian(n, n, seed + 11) + Mat::<f64>::identity(n, n) * faer::Scale(3.0);
        let sv = t.singular_values().unwrap();
        let kappa = sv.iter().copied().fold(0.0, f64::max) / sv.iter().copied().fold(f64::INFINITY, f64::min);
        let ti = t.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
        let (at, bt, ct) = (&t * &a * &ti, &t * &b, &c * &ti);
        let gt = gramians(at.as_ref(), bt.as_ref(), ct.as_ref()).unwrap();
        for (i, (&s, &w)) in gt.hankel_singular_values.iter().zip(&want).enumerate() {
            prop_assert!((s - w).abs() <= bound(kappa * kappa, w), "sigma {i}: {s} vs {w} (top {top}, cond(T) {kappa})");
        }
        prop_assert!(gt.residuals[0] < 1e-12 && gt.residuals[1] < 1e-12);
    }

    #[test]
    fn reduction_error_is_within_the_bound_on_a_frequency_sweep(
        n in 2usize..14, m in 1usize..3, p in 1usize..3, seed in 0u64..1_000_000,
        skew in prop_oneof![Just(1.0f64), Just(30.0)], spa in any::<bool>(), pick in 0.0f64..1.0,
    ) {
        let (a, b, c, d) = stable_model(n, m, p, seed, skew);
        let full = gramians(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        let sigma = &full.hankel_singular_values;
        let minimal = sigma.iter().filter(|&&s| s > 1e-7 * sigma[0]).count();
        let r = 1 + ((minimal - 1) as f64 * pick) as usize;
        // the bound needs a strict split σ_r > σ_{r+1}
        prop_assume!(r == n || sigma[r] < (1.0 - 1e-6) * sigma[r - 1]);
        let mut opts = ReductionOptions::default();
        opts.order = Some(r);
        opts.method = if spa { ReductionMethod::SingularPerturbation } else { ReductionMethod::Truncation };
        let red = balanced_reduction(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &opts).unwrap();
        prop_assert_eq!(red.order, r);
        prop_assert_eq!(red.a.nrows(), r);
        prop_assert!(red.balance_error < 1e-6, "balance {}", red.balance_error);
        // the reduced model is stable
        let re = flexspace::linalg::dense_eigenvalues(red.a.as_ref()).unwrap().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        prop_assert!(re < 0.0, "reduced A has an eigenvalue with real part {re}");
        // the bound, on a sweep (a lower estimate of the H∞ norm: it must not exceed it)
        let scale = sigma_max(&response(&a, &b, &c, &d, c64::new(0.0, 0.0))).max(sigma[0]);
        let mut worst: f64 = 0.0;
        for k in 0..=120 {
            let w = if k == 0 { 0.0 } else { 10f64.powf(-3.0 + 6.0 * (k - 1) as f64 / 119.0) };
            let s = c64::new(0.0, w);
            let e = response(&a, &b, &c, &d, s) - response(&red.a, &red.b, &red.c, &red.d, s);
            worst = worst.max(sigma_max(&e));
        }
        prop_assert!(worst <= red.error_bound * (1.0 + 1e-6) + 1e-9 * scale,
            "sweep {worst:e} > bound {:e} (order {r} of {n})", red.error_bound);
        if spa {
            // singular perturbation keeps G(0) of the numerically minimal part; the states
            // beyond it (σ the Gramians do not resolve) are truncated, within their own bound
            let z = c64::new(0.0, 0.0);
            let e = sigma_max(&(response(&a, &b, &c, &d, z) - response(&red.a, &red.b, &red.c, &red.d, z)));
            let beyond = 2.0 * sigma[red.numerical_order..].iter().sum::<f64>();
            prop_assert!(e <= beyond * (1.0 + 1e-6) + 1e-8 * scale, "G(0) moved by {e:e} (beyond {beyond:e})");
        } else {
            prop_assert_eq!(&red.d, &d);
        }
    }

    #[test]
    fn lightly_damped_modes_have_the_closed_form_hankel_pairs(
        modes in 1usize..6, m in 1usize..3, p in 1usize..3, seed in 0u64..1_000_000,
    ) {
        // q̈ᵢ + 2ζᵢωᵢq̇ᵢ + ωᵢ²qᵢ = bᵢᵀu, y = Σ cᵢ qᵢ, frequencies at least 1.5 apart in ratio,
        // ζ ≤ 10⁻²: to first order in ζ the Gramians are block diagonal with
        // W_c,i = ‖bᵢ‖²/(4ζᵢωᵢ) diag(1/ωᵢ², 1), W_o,i = ‖cᵢ‖²/(4ζᵢωᵢ) diag(1, 1/ωᵢ²), so each mode
        // gives a pair of nearly equal σ ≈ ‖bᵢ‖‖cᵢ‖/(4ζᵢωᵢ²) (Gawronski)
        let mut w = vec![0.5];
        for i in 1..modes {
            let ratio = 1.5 + ((seed >> (3 * i)) % 5) as f64 * 0.25;
            w.push(w[i - 1] * ratio);
        }
        let z: Vec<f64> = (0..modes).map(|i| 1e-4 * 100f64.powf(((seed >> (2 * i + 1)) % 11) as f64 / 10.0)).collect();
        let (bm, cm) = (gaussian(modes, m, seed + 3), gaussian(p, modes, seed + 4));
        let n = 2 * modes;
        let a = Mat::<f64>::from_fn(n, n, |i, j| match (i / 2 == j / 2, i % 2, j % 2) {
            (true, 0, 1) => 1.0,
            (true, 1, 0) => -w[i / 2] * w[i / 2],
            (true, 1, 1) => -2.0 * z[i / 2] * w[i / 2],
            _ => 0.0,
        });
        let b = Mat::<f64>::from_fn(n, m, |i, k| if i % 2 == 1 { bm[(i / 2, k)] } else { 0.0 });
        let c = Mat::<f64>::from_fn(p, n, |l, j| if j % 2 == 0 { cm[(l, j / 2)] } else { 0.0 });
        let g = gramians(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        let norm = |v: Vec<f64>| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut want: Vec<f64> = (0..modes)
            .flat_map(|i| {
                let s = norm((0..m).map(|k| bm[(i, k)]).collect()) * norm((0..p).map(|l| cm[(l, i)]).collect()) / (4.0 * z[i] * w[i] * w[i]);
                [s, s]
            })
            .collect();
        want.sort_by(|x, y| y.total_cmp(x));
        // first order in ζ: the neglected terms are O(ζ) relative for separated modes; σ below
        // 10⁻⁵ σ₁ are left out (the Gramians resolve them to ε σ₁²/σ only)
        let zmax = z.iter().copied().fold(0.0, f64::max);
        for (i, (&s, &e)) in g.hankel_singular_values.iter().zip(&want).enumerate() {
            if e < 1e-5 * want[0] {
                break;
            }
            prop_assert!((s - e).abs() <= 30.0 * zmax * e, "sigma {i}: {s:e} vs closed form {e:e} (zeta max {zmax:e})");
        }
    }

    #[test]
    fn the_full_minimal_order_reproduces_the_model(
        n in 1usize..10, seed in 0u64..1_000_000, skew in prop_oneof![Just(1.0f64), Just(10.0)],
    ) {
        let (a, b, c, d) = stable_model(n, 2, 2, seed, skew);
        let full = gramians(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        let sigma = &full.hankel_singular_values;
        // well inside double precision: every state kept and every σ well above rounding
        prop_assume!(sigma[n - 1] > 1e-6 * sigma[0]);
        let mut opts = ReductionOptions::default();
        opts.order = Some(n);
        let red = balanced_reduction(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &opts).unwrap();
        prop_assert!(red.error_bound == 0.0);
        for &w in &[0.0, 0.1, 1.0, 10.0] {
            let s = c64::new(0.0, w);
            let g = response(&a, &b, &c, &d, s);
            let e = sigma_max(&(g.clone() - response(&red.a, &red.b, &red.c, &red.d, s)));
            prop_assert!(e <= 1e-8 * sigma_max(&g).max(sigma[0]), "at {w}: {e:e}");
        }
    }
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(64))]

    #[test]
    fn discrete_gramians_have_closed_forms_and_match_the_continuous_ones_under_tustin(
        n in 1usize..10, m in 1usize..3, p in 1usize..3, seed in 0u64..1_000_000,
    ) {
        // diagonal A, |aᵢ| < 1 of both signs: W_c,ij = (BBᵀ)ij / (1 − aᵢaⱼ)
        let diag: Vec<f64> = (0..n).map(|i| 0.98 * (((seed >> (2 * i)) % 41) as f64 / 20.0 - 1.0)).collect();
        let ad = Mat::<f64>::from_fn(n, n, |i, j| if i == j { diag[i] } else { 0.0 });
        let (b, c) = (gaussian(n, m, seed), gaussian(p, n, seed + 1));
        let (bb, cc) = (&b * b.transpose(), c.transpose() * &c);
        let wc = Mat::<f64>::from_fn(n, n, |i, j| bb[(i, j)] / (1.0 - diag[i] * diag[j]));
        let wo = Mat::<f64>::from_fn(n, n, |i, j| cc[(i, j)] / (1.0 - diag[i] * diag[j]));
        let g = discrete_gramians(ad.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        prop_assert!(rel(&g.controllability, &wc) < 1e-11, "W_c {}", rel(&g.controllability, &wc));
        prop_assert!(rel(&g.observability, &wo) < 1e-11, "W_o {}", rel(&g.observability, &wo));
        // Tustin: A_d = (I + A)(I − A)⁻¹, B_d = √2 (I − A)⁻¹B, C_d = √2 C(I − A)⁻¹ has the
        // continuous model's Gramians, so its σ (Lyapunov against Stein solves)
        let (a, bc, cc, _) = stable_model(n, m, p, seed + 5, 1.0);
        let i_n = Mat::<f64>::identity(n, n);
        let inv = (&i_n - &a).partial_piv_lu().solve(&i_n);
        let adt = (&i_n + &a) * &inv;
        let bdt = &inv * &bc * faer::Scale(2f64.sqrt());
        let cdt = &cc * &inv * faer::Scale(2f64.sqrt());
        let gc = gramians(a.as_ref(), bc.as_ref(), cc.as_ref()).unwrap();
        let gd = discrete_gramians(adt.as_ref(), bdt.as_ref(), cdt.as_ref()).unwrap();
        let top = gc.hankel_singular_values[0];
        for (i, (&x, &y)) in gc.hankel_singular_values.iter().zip(&gd.hankel_singular_values).enumerate() {
            prop_assert!((x - y).abs() <= 1e-9 * top + 1e-7 * x, "sigma {i}: continuous {x:e}, Tustin {y:e}");
        }
        let radius_ok = matches!(gd.stability, flexspace::control::StabilityEvidence::SpectralRadius { radius } if radius < 1.0);
        prop_assert!(radius_ok, "stability evidence {:?}", gd.stability);
    }

    #[test]
    fn discrete_reduction_is_within_the_bound_on_the_unit_circle(
        n in 2usize..12, seed in 0u64..1_000_000, spa in any::<bool>(), pick in 0.0f64..1.0,
    ) {
        // a Schur-stable A: a Gaussian scaled to spectral radius in (0.3, 0.95)
        let g0 = gaussian(n, n, seed);
        let rho = flexspace::linalg::dense_eigenvalues(g0.as_ref()).unwrap().iter().map(|z| z.norm()).fold(0.0, f64::max);
        let target = 0.3 + 0.65 * ((seed % 97) as f64 / 96.0);
        let a = Mat::<f64>::from_fn(n, n, |i, j| g0[(i, j)] * target / rho);
        let (b, c, d) = (gaussian(n, 2, seed + 1), gaussian(2, n, seed + 2), gaussian(2, 2, seed + 3));
        let full = discrete_gramians(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        let sigma = &full.hankel_singular_values;
        let minimal = sigma.iter().filter(|&&s| s > 1e-7 * sigma[0]).count();
        let r = 1 + ((minimal - 1) as f64 * pick) as usize;
        if r < n && sigma[r] >= (1.0 - 1e-6) * sigma[r - 1] {
            return Err(crate::common::skip("no clean split at the order picked"));
        }
        let mut opts = ReductionOptions::default();
        opts.order = Some(r);
        opts.time = TimeDomain::Discrete;
        opts.method = if spa { ReductionMethod::SingularPerturbation } else { ReductionMethod::Truncation };
        let red = balanced_reduction(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &opts).unwrap();
        let rad = flexspace::linalg::dense_eigenvalues(red.a.as_ref()).unwrap().iter().map(|z| z.norm()).fold(0.0, f64::max);
        prop_assert!(rad < 1.0, "reduced A has spectral radius {rad}");
        // G(z) = C (zI − A)⁻¹ B + D on the unit circle, by the test's dense solves
        let scale = sigma_max(&response(&a, &b, &c, &d, c64::new(1.0, 0.0))).max(sigma[0]);
        let mut worst: f64 = 0.0;
        for k in 0..=120 {
            let t = std::f64::consts::PI * k as f64 / 120.0;
            let z = c64::new(t.cos(), t.sin());
            let e = response(&a, &b, &c, &d, z) - response(&red.a, &red.b, &red.c, &red.d, z);
            worst = worst.max(sigma_max(&e));
        }
        prop_assert!(worst <= red.error_bound * (1.0 + 1e-6) + 1e-9 * scale, "sweep {worst:e} > bound {:e}", red.error_bound);
        if spa {
            // singular perturbation keeps G(1) (the discrete steady state) of the minimal part
            let one = c64::new(1.0, 0.0);
            let e = sigma_max(&(response(&a, &b, &c, &d, one) - response(&red.a, &red.b, &red.c, &red.d, one)));
            let beyond = 2.0 * sigma[red.numerical_order..].iter().sum::<f64>();
            prop_assert!(e <= beyond * (1.0 + 1e-6) + 1e-8 * scale, "G(1) moved by {e:e}");
        }
    }
}

#[test]
fn the_order_chosen_by_tolerance_is_the_smallest_within_it() {
    let (a, b, c, d) = stable_model(12, 1, 1, 42, 1.0);
    for tol in [1e-1, 1e-3, 1e-6] {
        let mut opts = ReductionOptions::default();
        opts.tol = tol;
        let red =
            balanced_reduction(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &opts).unwrap();
        let s = &red.hankel_singular_values;
        let tail = |r: usize| 2.0 * s[r..].iter().sum::<f64>();
        assert!(tail(red.order) <= tol * s[0] || red.order == red.numerical_order);
        assert!(
            red.order == 1 || tail(red.order - 1) > tol * s[0],
            "order {} not the smallest",
            red.order
        );
        assert_eq!(red.error_bound, tail(red.order));
    }
}

#[test]
fn bad_inputs_are_errors() {
    let (a, b, c, d) = stable_model(4, 1, 1, 5, 1.0);
    let unstable = Mat::<f64>::from_fn(4, 4, |i, j| a[(i, j)] + if i == j { 100.0 } else { 0.0 });
    let err = gramians(unstable.as_ref(), b.as_ref(), c.as_ref()).unwrap_err();
    assert!(
        matches!(err, ControlError::NotStable { max_re } if max_re > 0.0),
        "{err}"
    );
    // an eigenvalue on the axis: the integrator ẋ = u
    let zero = Mat::<f64>::zeros(1, 1);
    let one = Mat::<f64>::identity(1, 1);
    assert!(matches!(
        gramians(zero.as_ref(), one.as_ref(), one.as_ref()),
        Err(ControlError::NotStable { .. })
    ));
    let shape = |r: Result<_, ControlError>| matches!(r, Err(ControlError::Shape { .. }));
    assert!(shape(
        gramians(a.as_ref(), b.transpose(), c.as_ref()).map(|_| ())
    ));
    assert!(shape(
        gramians(a.as_ref(), b.as_ref(), c.transpose()).map(|_| ())
    ));
    assert!(shape(
        gramians(a.subcols(0, 3), b.as_ref(), c.as_ref()).map(|_| ())
    ));
    let empty = Mat::<f64>::zeros(4, 0);
    assert!(shape(
        gramians(a.as_ref(), empty.as_ref(), c.as_ref()).map(|_| ())
    ));
    let mut nan = b.clone();
    nan[(2, 0)] = f64::NAN;
    let msg = gramians(a.as_ref(), nan.as_ref(), c.as_ref())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("B"), "{msg}");
    let red = |order: Option<usize>, tol: f64, d: &Mat<f64>| {
        let mut o = ReductionOptions::default();
        o.order = order;
        o.tol = tol;
        balanced_reduction(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &o).map(|_| ())
    };
    assert!(shape(red(Some(0), 1e-6, &d)));
    assert!(shape(red(Some(5), 1e-6, &d)));
    let bad_tol = |r: Result<(), ControlError>| {
        matches!(
            r,
            Err(ControlError::Linalg(LinalgError::BadTolerance { .. }))
        )
    };
    assert!(bad_tol(red(None, 0.0, &d)));
    assert!(bad_tol(red(None, f64::NAN, &d)));
    // a given order makes the tolerance irrelevant
    assert!(red(Some(1), f64::NAN, &d).is_ok());
    assert!(shape(red(None, 1e-6, &Mat::<f64>::zeros(2, 1))));
    // B = 0: every σ is 0, nothing to reduce
    let zero_b = Mat::<f64>::zeros(4, 1);
    let z = balanced_reduction(
        a.as_ref(),
        zero_b.as_ref(),
        c.as_ref(),
        d.as_ref(),
        &ReductionOptions::default(),
    );
    assert!(matches!(z, Err(ControlError::ZeroModel)), "{z:?}");
    // the square test models below have C = B and D = 0
    let symmetric = |a: &Mat<f64>, b: &Mat<f64>, o: &ReductionOptions| {
        let n = a.nrows();
        balanced_reduction(
            a.as_ref(),
            b.as_ref(),
            b.as_ref(),
            Mat::<f64>::zeros(n, n).as_ref(),
            o,
        )
    };
    // two identical decoupled modes seen alike: σ = (1/2, 1/2); order 1 would split the pair
    let a3 = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.0 });
    let i2 = Mat::<f64>::identity(2, 2);
    let mut o1 = ReductionOptions::default();
    o1.order = Some(1);
    let split = symmetric(&a3, &i2, &o1);
    assert!(
        matches!(
            split,
            Err(ControlError::OrderSplitsCluster { order: 1, .. })
        ),
        "{split:?}"
    );
    // chosen by the tolerance, the pair stays together
    let mut loose = ReductionOptions::default();
    loose.tol = 0.9;
    let both = symmetric(&a3, &i2, &loose).unwrap();
    assert_eq!(both.order, 2);
    // σ = (1, 0.01, 0.01): the tolerance 0.03 is met from order 2, which would split the
    // equal pair, so the order chosen is 3
    let a4 = Mat::<f64>::from_fn(3, 3, |i, j| if i == j { -1.0 } else { 0.0 });
    let w = [2f64.sqrt(), 0.02f64.sqrt(), 0.02f64.sqrt()];
    let b4 = Mat::<f64>::from_fn(3, 3, |i, j| if i == j { w[i] } else { 0.0 });
    let mut o3 = ReductionOptions::default();
    o3.tol = 0.03;
    let r3 = symmetric(&a4, &b4, &o3).unwrap();
    assert_eq!(r3.order, 3, "{:?}", r3.hankel_singular_values);
    o3.tol = 0.05;
    let r1 = symmetric(&a4, &b4, &o3).unwrap();
    assert_eq!(r1.order, 1);
    // a discrete A with an eigenvalue outside the unit circle
    let big = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { 1.5 - i as f64 } else { 0.0 });
    assert!(matches!(
        discrete_gramians(big.as_ref(), i2.as_ref(), i2.as_ref()),
        Err(ControlError::NotDiscreteStable { .. })
    ));
    // a state no input reaches has σ = 0: keeping it is refused, naming the largest order
    let a2 = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { -1.0 - i as f64 } else { 0.0 });
    let b2 = Mat::<f64>::from_fn(2, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
    let c2 = Mat::<f64>::from_fn(1, 2, |_, _| 1.0);
    let mut o = ReductionOptions::default();
    o.order = Some(2);
    let err = balanced_reduction(
        a2.as_ref(),
        b2.as_ref(),
        c2.as_ref(),
        Mat::<f64>::zeros(1, 1).as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(err.to_string().contains("1 to 1"), "{err}");
}
