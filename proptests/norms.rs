//! Frequency response, H2 and H∞ norms against independent oracles: the response by a dense
//! complex LU solve (not the kernel's Hessenberg solves); the H∞ norm against closed forms of
//! second-order modes, a dense frequency sweep refined by golden-section search (its value can
//! only be below the true norm), the Hankel singular values' bounds `σ₁ ≤ ‖G − D‖_∞ ≤ 2 Σ σᵢ`
//! and, for balanced truncation, `σ_{r+1} ≤ ‖G − G_r‖_∞ ≤ 2 Σ_{i>r} σᵢ`; the H2 norm against
//! closed forms and against quadrature of `‖G(jω)‖_F²` computed by the test; the modal response
//! against the test's dense solve of the first-order form.

use faer::{c64, Mat};
use flexspace::control::{
    balanced_reduction, frequency_response, gramians, h2_norm, hinf_norm, modal_frequency_response,
    ControlError, HinfOptions, ModalModel, ModalSensor, ReductionOptions, NEAR_D_GAP,
};
use flexspace::linalg::LinalgError;
use proptest::prelude::*;

use crate::balanced::{response, sigma_max, stable_model};
use crate::common::{cases, cases_skipping_at_most_half, gaussian, skip};

/// `σ_max(G(jω))` by the test's dense solve.
fn gain(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>, w: f64) -> f64 {
    sigma_max(&response(a, b, c, d, c64::new(0.0, w)))
}

/// The largest `σ_max(G(jω))` the test finds: a log grid over the poles' range, points packed
/// around every pole's modulus at the pole's own width, then golden-section search around the
/// best points. A value of the function, so never above the true norm.
fn sweep_peak(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>) -> f64 {
    let poles = flexspace::linalg::dense_eigenvalues(a.as_ref()).unwrap();
    let mods: Vec<f64> = poles.iter().map(|z| z.norm()).collect();
    let lo = mods.iter().copied().fold(f64::INFINITY, f64::min).max(1e-6) * 1e-3;
    let hi = mods.iter().copied().fold(0.0, f64::max).max(1e-6) * 1e3;
    let mut grid: Vec<f64> = vec![0.0];
    for k in 0..=400 {
        grid.push(lo * (hi / lo).powf(k as f64 / 400.0));
    }
    for z in &poles {
        let (w0, width) = (z.im.abs().max(z.norm() * 0.5), z.re.abs());
        for k in -12..=12 {
            let w = w0 + k as f64 * 0.25 * width;
            if w > 0.0 {
                grid.push(w);
            }
        }
    }
    grid.sort_by(f64::total_cmp);
    let vals: Vec<f64> = grid.iter().map(|&w| gain(a, b, c, d, w)).collect();
    let mut order: Vec<usize> = (0..grid.len()).collect();
    order.sort_by(|&i, &j| vals[j].total_cmp(&vals[i]));
    let mut best = vals[order[0]].max(sigma_max(&Mat::<c64>::from_fn(
        d.nrows(),
        d.ncols(),
        |i, j| c64::new(d[(i, j)], 0.0),
    )));
    for &i in order.iter().take(6) {
        let (mut x0, mut x1) = (grid[i.saturating_sub(1)], grid[(i + 1).min(grid.len() - 1)]);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..120 {
            let (p, q) = (x1 - g * (x1 - x0), x0 + g * (x1 - x0));
            if gain(a, b, c, d, p) > gain(a, b, c, d, q) {
                x1 = q;
            } else {
                x0 = p;
            }
        }
        best = best.max(gain(a, b, c, d, 0.5 * (x0 + x1)));
    }
    best
}

/// Decoupled second-order modes `ẍ + 2ζω ẋ + ω² x = b u`, `y = c x` in first-order form.
fn modes(w: &[f64], z: &[f64], b: &Mat<f64>, c: &Mat<f64>) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let k = w.len();
    let a = Mat::<f64>::from_fn(2 * k, 2 * k, |i, j| match (i / 2 == j / 2, i % 2, j % 2) {
        (true, 0, 1) => 1.0,
        (true, 1, 0) => -w[i / 2] * w[i / 2],
        (true, 1, 1) => -2.0 * z[i / 2] * w[i / 2],
        _ => 0.0,
    });
    let bb = Mat::<f64>::from_fn(2 * k, b.ncols(), |i, j| {
        if i % 2 == 1 {
            b[(i / 2, j)]
        } else {
            0.0
        }
    });
    let cc = Mat::<f64>::from_fn(c.nrows(), 2 * k, |i, j| {
        if j % 2 == 0 {
            c[(i, j / 2)]
        } else {
            0.0
        }
    });
    (a, bb, cc)
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn the_frequency_response_matches_a_dense_solve(
        n in 1usize..16, m in 1usize..4, p in 1usize..4, seed in 0u64..1_000_000,
        skew in prop_oneof![Just(1.0f64), Just(1e3)],
    ) {
        // A need not be stable: a Gaussian A, badly scaled by a diagonal similarity
        let g = gaussian(n, n, seed);
        let s: Vec<f64> = (0..n).map(|i| skew.powf(i as f64 / n as f64)).collect();
        let a = Mat::<f64>::from_fn(n, n, |i, j| g[(i, j)] * s[i] / s[j]);
        let (b, c, d) = (gaussian(n, m, seed + 1), gaussian(p, n, seed + 2), gaussian(p, m, seed + 3));
        let omegas: Vec<f64> = (0..25).map(|k| if k == 0 { 0.0 } else { 10f64.powf(-3.0 + 0.25 * k as f64) }).collect();
        let fr = frequency_response(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &omegas).unwrap();
        prop_assert_eq!(fr.values.len(), omegas.len());
        for (w, gk) in omegas.iter().zip(&fr.values) {
            let want = response(&a, &b, &c, &d, c64::new(0.0, *w));
            let scale = (0..p).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| want[(i, j)].norm()).fold(0.0, f64::max);
            let err = (0..p).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| (gk[(i, j)] - want[(i, j)]).norm()).fold(0.0, f64::max);
            // both solves backward stable: the difference is rounding over the pivot
            let allowed = 1e-11 * skew * (scale + 1.0) / fr.min_relative_pivot.min(1.0);
            prop_assert!(err <= allowed, "at w = {w}: {err:e} (scale {scale:e}, pivot {:e})", fr.min_relative_pivot);
        }
    }

    #[test]
    fn a_lightly_damped_mode_peaks_at_its_closed_form(
        w0 in 0.01f64..100.0, zeta in 1e-4f64..0.6, k in 0.1f64..10.0,
    ) {
        // G(s) = k / (s² + 2ζω₀ s + ω₀²): peak k / (2ζ√(1−ζ²) ω₀²) at ω₀√(1 − 2ζ²)
        let one = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
        let (a, b, c) = modes(&[w0], &[zeta], &Mat::<f64>::from_fn(1, 1, |_, _| k), &one);
        let d = Mat::<f64>::zeros(1, 1);
        let h = hinf_norm(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &HinfOptions::default()).unwrap();
        let exact = k / (2.0 * zeta * (1.0 - zeta * zeta).sqrt() * w0 * w0);
        prop_assert!((h.norm - exact).abs() <= 1e-9 * exact, "norm {} vs {exact}", h.norm);
        let wp = w0 * (1.0 - 2.0 * zeta * zeta).sqrt();
        // the peak is flat to second order: its frequency to about √tol relative
        prop_assert!((h.peak_frequency - wp).abs() <= 1e-3 * w0, "peak at {} vs {wp}", h.peak_frequency);
        if let Some(u) = h.upper_bound {
            prop_assert!(u >= exact * (1.0 - 1e-12) && u <= exact * (1.0 + 1e-8), "upper {u} vs {exact}");
        }
        // H2: ‖G‖₂² = k² / (4ζω₀³)
        let h2 = h2_norm(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        let exact2 = (k * k / (4.0 * zeta * w0 * w0 * w0)).sqrt();
        prop_assert!((h2.norm - exact2).abs() <= 1e-9 * exact2, "H2 {} vs {exact2}", h2.norm);
    }
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn the_modal_response_matches_a_dense_solve_of_the_first_order_form(
        modes in 1usize..12, m in 1usize..4, p in 1usize..4, seed in 0u64..1_000_000,
        undamped in any::<bool>(), rate in any::<bool>(),
    ) {
        let w: Vec<f64> = (0..modes).map(|i| 0.1 * 1000f64.powf(((seed >> (2 * i)) % 101) as f64 / 100.0)).collect();
        let z: Vec<f64> = (0..modes).map(|i| if undamped && i % 3 == 0 { 0.0 } else { 1e-3 + 0.2 * ((seed >> i) % 13) as f64 / 12.0 }).collect();
        let (bm, cm) = (gaussian(modes, m, seed + 1), gaussian(p, modes, seed + 2));
        let model = ModalModel { frequencies: &w, damping: &z, modal_input: bm.as_ref(), modal_output: cm.as_ref() };
        let sensor = if rate { ModalSensor::Rate } else { ModalSensor::Displacement };
        // frequencies between and beside the modes, none on them
        let omegas: Vec<f64> = (0..30).map(|k| 0.013 * 1.37f64.powi(k)).collect();
        let fr = modal_frequency_response(&model, &omegas, sensor).unwrap();
        // the test's first-order form: x = [q; q̇], A = [[0, I], [−Ω², −2ZΩ]]
        let n = 2 * modes;
        let a = Mat::<f64>::from_fn(n, n, |i, j| match (i < modes, j < modes) {
            (true, false) if j - modes == i => 1.0,
            (false, true) if i - modes == j => -w[j] * w[j],
            (false, false) if i == j => -2.0 * z[i - modes] * w[i - modes],
            _ => 0.0,
        });
        let b = Mat::<f64>::from_fn(n, m, |i, k| if i >= modes { bm[(i - modes, k)] } else { 0.0 });
        let c = Mat::<f64>::from_fn(p, n, |l, j| match (rate, j < modes) {
            (false, true) => cm[(l, j)],
            (true, false) => cm[(l, j - modes)],
            _ => 0.0,
        });
        let d = Mat::<f64>::zeros(p, m);
        for (om, g) in omegas.iter().zip(&fr.values) {
            let want = response(&a, &b, &c, &d, c64::new(0.0, *om));
            let scale = (0..p).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| want[(i, j)].norm()).fold(0.0, f64::max);
            let err = (0..p).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| (g[(i, j)] - want[(i, j)]).norm()).fold(0.0, f64::max);
            // the dense solve's own error grows near a mode (its pivot)
            let allowed = 1e-11 * (scale + 1e-300) / fr.min_relative_pivot.min(1.0) + 1e-13 * scale;
            prop_assert!(err <= allowed, "at w = {om}: {err:e} (scale {scale:e}, pivot {:e})", fr.min_relative_pivot);
        }
    }
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(48))]

    #[test]
    fn the_hinf_norm_is_the_sweep_peak_and_within_the_hankel_bounds(
        n in 1usize..12, m in 1usize..4, p in 1usize..4, seed in 0u64..1_000_000,
        skew in prop_oneof![Just(1.0f64), Just(30.0)], with_d in any::<bool>(),
    ) {
        let (a, b, c, d0) = stable_model(n, m, p, seed, skew);
        let d = if with_d { d0 } else { Mat::<f64>::zeros(p, m) };
        let h = hinf_norm(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &HinfOptions::default()).unwrap();
        let sweep = sweep_peak(&a, &b, &c, &d);
        // the kernel's value is a value of σ_max: at its peak frequency the test's solve agrees
        if h.peak_frequency.is_finite() {
            let at = gain(&a, &b, &c, &d, h.peak_frequency);
            prop_assert!((at - h.norm).abs() <= 1e-9 * h.norm, "at the peak {at} vs {}", h.norm);
        }
        prop_assert!(h.norm >= sweep * (1.0 - 1e-9), "norm {} below the sweep's {sweep}", h.norm);
        prop_assert!(h.norm <= sweep * (1.0 + 1e-6), "norm {} above the sweep's {sweep}", h.norm);
        if let Some(u) = h.upper_bound {
            // the documented gap: 2 tol, or NEAR_D_GAP above σ_max(D) for a norm that close to it
            let sd = sigma_max(&Mat::<c64>::from_fn(p, m, |i, j| c64::new(d[(i, j)], 0.0)));
            let allowed = (h.norm * (1.0 + 3e-10)).max(sd * (1.0 + NEAR_D_GAP) * (1.0 + 1e-15));
            prop_assert!(u >= sweep && u <= allowed, "upper {u}, norm {}, sweep {sweep}", h.norm);
        }
        // the Hankel singular values bound the norm of a strictly proper model
        if !with_d {
            let g = gramians(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
            let s = &g.hankel_singular_values;
            prop_assert!(h.norm >= s[0] * (1.0 - 1e-8), "norm {} below sigma_1 {}", h.norm, s[0]);
            prop_assert!(h.norm <= 2.0 * s.iter().sum::<f64>() * (1.0 + 1e-8), "norm {} above 2 sum sigma", h.norm);
        }
    }

    #[test]
    fn the_truncation_error_norm_lies_between_the_hankel_bounds(
        n in 2usize..12, m in 1usize..3, p in 1usize..3, seed in 0u64..1_000_000, pick in 0.0f64..1.0,
    ) {
        let (a, b, c, d) = stable_model(n, m, p, seed, 1.0);
        let g = gramians(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        let s = &g.hankel_singular_values;
        let resolved = s.iter().filter(|&&x| x > 1e-5 * s[0]).count();
        if resolved < 2 {
            return Err(skip("fewer than two resolved sigma"));
        }
        let r = 1 + ((resolved - 2) as f64 * pick) as usize;
        if s[r] > (1.0 - 1e-6) * s[r - 1] {
            return Err(skip("no clean split at the order picked"));
        }
        let mut opts = ReductionOptions::default();
        opts.order = Some(r);
        let red = balanced_reduction(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &opts).unwrap();
        // the error system G − G_r: diag(A, A_r), [B; B_r], [C, −C_r], D − D_r = 0
        let k = n + r;
        let ae = Mat::<f64>::from_fn(k, k, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (false, false) => red.a[(i - n, j - n)],
            _ => 0.0,
        });
        let be = Mat::<f64>::from_fn(k, m, |i, j| if i < n { b[(i, j)] } else { red.b[(i - n, j)] });
        let ce = Mat::<f64>::from_fn(p, k, |i, j| if j < n { c[(i, j)] } else { -red.c[(i, j - n)] });
        let de = Mat::<f64>::zeros(p, m);
        let e = hinf_norm(ae.as_ref(), be.as_ref(), ce.as_ref(), de.as_ref(), &HinfOptions::default()).unwrap();
        prop_assert!(e.norm >= s[r] * (1.0 - 1e-6), "error norm {:e} below sigma_(r+1) {:e}", e.norm, s[r]);
        prop_assert!(e.norm <= red.error_bound * (1.0 + 1e-6), "error norm {:e} above the bound {:e}", e.norm, red.error_bound);
    }

    #[test]
    fn the_h2_norm_is_the_integral_of_the_response(
        n in 1usize..10, m in 1usize..3, p in 1usize..3, seed in 0u64..1_000_000,
    ) {
        let (a, b, c, _) = stable_model(n, m, p, seed, 1.0);
        let d = Mat::<f64>::zeros(p, m);
        let h2 = h2_norm(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        // ‖G‖₂² = (1/π) ∫₀^∞ ‖G(jω)‖_F² dω, ω = ω_s tan θ, composite Simpson on θ ∈ [0, π/2]
        let ws = flexspace::linalg::dense_eigenvalues(a.as_ref()).unwrap().iter().map(|z| z.norm()).fold(0.0, f64::max);
        let min_damp = flexspace::linalg::dense_eigenvalues(a.as_ref()).unwrap().iter().map(|z| -z.re).fold(f64::INFINITY, f64::min);
        if min_damp < 0.1 * ws / 50.0 {
            return Err(skip("a peak too narrow for the fixed quadrature"));
        }
        let steps = 4000;
        let h = std::f64::consts::FRAC_PI_2 / steps as f64;
        let f = |t: f64| -> f64 {
            if t >= std::f64::consts::FRAC_PI_2 {
                // G(jω) ~ CB/(jω): the integrand tends to ‖CB‖_F² / ω_s
                let cb = &c * &b;
                return cb.norm_l2().powi(2) / ws;
            }
            let w = ws * t.tan();
            let g = response(&a, &b, &c, &d, c64::new(0.0, w));
            let fro: f64 = (0..p).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| g[(i, j)].norm_sqr()).sum();
            fro * ws / (t.cos() * t.cos())
        };
        let mut sum = f(0.0) + f(std::f64::consts::FRAC_PI_2);
        for i in 1..steps {
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
        }
        let want = (sum * h / 3.0 / std::f64::consts::PI).sqrt();
        prop_assert!((h2.norm - want).abs() <= 1e-6 * want, "H2 {} vs quadrature {want}", h2.norm);
        prop_assert!(h2.gramian_residual < 1e-12);
    }
}

#[test]
fn bad_inputs_are_errors() {
    let a = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.0 });
    let b = Mat::<f64>::from_fn(2, 1, |_, _| 1.0);
    let c = b.transpose().to_owned();
    let d = Mat::<f64>::zeros(1, 1);
    let shape = |r: Result<(), ControlError>| matches!(r, Err(ControlError::Shape { .. }));
    let hinf = |a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>, o: &HinfOptions| {
        hinf_norm(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), o).map(|_| ())
    };
    let o = HinfOptions::default();
    assert!(shape(hinf(&a, &b, &c, &Mat::zeros(2, 1), &o)));
    assert!(shape(hinf(&a, &Mat::zeros(3, 1), &c, &d, &o)));
    assert!(shape(hinf(&Mat::zeros(2, 3), &b, &c, &d, &o)));
    assert!(shape(
        frequency_response(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &[1.0])
            .map(|_| ())
            .and(h2_norm(a.as_ref(), b.as_ref(), Mat::<f64>::zeros(1, 3).as_ref()).map(|_| ()))
    ));
    let mut nan = a.clone();
    nan[(1, 0)] = f64::NAN;
    assert!(matches!(
        hinf(&nan, &b, &c, &d, &o),
        Err(ControlError::Linalg(LinalgError::NonFinite {
            row: 1,
            col: 0,
            ..
        }))
    ));
    let mut bad = HinfOptions::default();
    bad.tol = 0.0;
    assert!(matches!(
        hinf(&a, &b, &c, &d, &bad),
        Err(ControlError::Linalg(LinalgError::BadTolerance { .. }))
    ));
    // an unstable or marginally stable A has no H∞ or H2 norm
    let osc = Mat::<f64>::from_fn(2, 2, |i, j| [[0.0, 1.0], [-1.0, 0.0]][i][j]);
    assert!(matches!(
        hinf(&osc, &b, &c, &d, &o),
        Err(ControlError::NotStable { .. })
    ));
    assert!(matches!(
        h2_norm(osc.as_ref(), b.as_ref(), c.as_ref()),
        Err(ControlError::NotStable { .. })
    ));
    // the response at a pole on the axis is singular; a frequency that is not finite is refused
    let at_pole = frequency_response(osc.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), &[1.0]);
    assert!(
        matches!(
            at_pole,
            Err(ControlError::Linalg(LinalgError::Singular { .. }))
        ),
        "{at_pole:?}"
    );
    assert!(matches!(
        frequency_response(
            a.as_ref(),
            b.as_ref(),
            c.as_ref(),
            d.as_ref(),
            &[1.0, f64::NAN]
        ),
        Err(ControlError::Linalg(LinalgError::NonFinite { row: 1, .. }))
    ));
    // modal models: shapes, values, an undamped mode at its own frequency
    let one = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
    let modal = |w: &[f64], z: &[f64], om: f64| {
        let model = ModalModel {
            frequencies: w,
            damping: z,
            modal_input: one.as_ref(),
            modal_output: one.as_ref(),
        };
        modal_frequency_response(&model, &[om], ModalSensor::Displacement).map(|_| ())
    };
    assert!(shape(modal(&[1.0], &[0.1, 0.2], 1.0)));
    assert!(shape(modal(&[1.0, 2.0], &[0.1, 0.2], 1.0)));
    assert!(matches!(
        modal(&[1.0], &[-0.1], 1.0),
        Err(ControlError::BadTarget { .. })
    ));
    assert!(matches!(
        modal(&[1.0], &[0.0], 1.0),
        Err(ControlError::Linalg(LinalgError::Singular { .. }))
    ));
    assert!(matches!(
        modal(&[1.0], &[0.1], f64::INFINITY),
        Err(ControlError::Linalg(LinalgError::NonFinite { .. }))
    ));
    assert!(modal(&[1.0], &[0.0], 0.5).is_ok());
    // B = 0: the norm is ‖D‖ at infinite frequency, or 0
    let zb = Mat::<f64>::zeros(2, 1);
    let h = hinf_norm(
        a.as_ref(),
        zb.as_ref(),
        c.as_ref(),
        d.as_ref(),
        &HinfOptions::default(),
    )
    .unwrap();
    assert_eq!(h.norm, 0.0);
    let d3 = Mat::<f64>::from_fn(1, 1, |_, _| 3.0);
    let h = hinf_norm(
        a.as_ref(),
        zb.as_ref(),
        c.as_ref(),
        d3.as_ref(),
        &HinfOptions::default(),
    )
    .unwrap();
    assert_eq!(h.norm, 3.0);
    assert_eq!(h.peak_frequency, f64::INFINITY);
}
