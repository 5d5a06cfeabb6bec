//! The free-free beam against its defining properties: orthogonality and unit modal mass,
//! zero momentum and angular momentum of elastic modes, the energy identity ∫φ″² = (βL)⁴∫φ²,
//! symmetry classes, derivatives against finite differences, the textbook form where it is
//! accurate, and the roots against the frequency equation and its asymptote.

use flexspace::beam::*;
use proptest::prelude::*;

use crate::common::cases;

/// Composite Simpson on [0, 1] with `panels` (even) panels.
fn simpson(f: impl Fn(f64) -> f64, panels: usize) -> f64 {
    let h = 1.0 / panels as f64;
    let mut s = f(0.0) + f(1.0);
    for k in 1..panels {
        s += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k as f64 * h);
    }
    s * h / 3.0
}

const PANELS: usize = 20_000;

fn mode(m: usize) -> FreeFreeMode {
    match m {
        0 => FreeFreeMode::new(Mode::Translation, Normalisation::UnitModalMass).unwrap(),
        1 => FreeFreeMode::new(Mode::Rotation, Normalisation::UnitModalMass).unwrap(),
        n => FreeFreeMode::elastic(n - 1).unwrap(),
    }
}

proptest! {
    #![proptest_config(cases(48))]

    /// Modes 0 and 1 are the rigid translation and rotation, 2.. the elastic modes 1..
    #[test]
    fn modes_are_orthonormal(p in 0usize..27, q in 0usize..27) {
        let (a, b) = (mode(p), mode(q));
        let ip = simpson(|x| a.shape(x).unwrap().phi * b.shape(x).unwrap().phi, PANELS);
        let want = if p == q { 1.0 } else { 0.0 };
        prop_assert!((ip - want).abs() <= 1e-9, "<{}, {}> = {}", p, q, ip);
    }

    #[test]
    fn elastic_modes_carry_no_momentum_and_satisfy_the_energy_identity(n in 1usize..26) {
        let m = FreeFreeMode::elastic(n).unwrap();
        let x = m.beta_l;
        let lin = simpson(|s| m.shape(s).unwrap().phi, PANELS);
        let ang = simpson(|s| (s - 0.5) * m.shape(s).unwrap().phi, PANELS);
        prop_assert!(lin.abs() <= 1e-10 && ang.abs() <= 1e-10, "{} {}", lin, ang);
        let bend = simpson(|s| m.shape(s).unwrap().curvature.powi(2), PANELS);
        prop_assert!((bend / x.powi(4) - 1.0).abs() <= 1e-8, "{}", bend / x.powi(4));
    }

    #[test]
    fn symmetry_classes_and_free_ends(n in 1usize..2000, xi in 0.0f64..=1.0) {
        let m = FreeFreeMode::elastic(n).unwrap();
        let (a, b) = (m.shape(xi).unwrap(), m.shape(1.0 - xi).unwrap());
        let sign = match m.symmetry() { Symmetry::Symmetric => 1.0, Symmetry::Antisymmetric => -1.0 };
        prop_assert_eq!(m.symmetry() == Symmetry::Symmetric, n % 2 == 1);
        let x = m.beta_l;
        let tol = 64.0 * f64::EPSILON * (1.0 + x);
        prop_assert!((a.phi - sign * b.phi).abs() <= tol, "{} vs {}", a.phi, b.phi);
        prop_assert!((a.slope + sign * b.slope).abs() <= tol * x);
        // free ends: no moment, no shear (φ″ = 0 at both ends), |φ| = 2 there
        for end in [0.0, 1.0] {
            let e = m.shape(end).unwrap();
            prop_assert!(e.curvature.abs() <= tol * x * x, "phi'' = {}", e.curvature);
            prop_assert!((e.phi.abs() - 2.0).abs() <= tol);
        }
        let t = FreeFreeMode::new(Mode::Elastic(n), Normalisation::UnitTipDeflection).unwrap();
        prop_assert!((t.tip_deflection() - 1.0).abs() <= 1e-15);
        prop_assert!((t.shape(xi).unwrap().phi - a.phi / m.tip_deflection()).abs() <= tol);
    }

    #[test]
    fn derivatives_match_finite_differences(n in 1usize..60, xi in 0.01f64..0.99) {
        let m = FreeFreeMode::elastic(n).unwrap();
        let x = m.beta_l;
        let h = 1e-4 / (1.0 + x);
        let f = |s: f64| m.shape(s).unwrap();
        let d1 = (f(xi + h).phi - f(xi - h).phi) / (2.0 * h);
        let d2 = (f(xi + h).slope - f(xi - h).slope) / (2.0 * h);
        let v = f(xi);
        prop_assert!((d1 - v.slope).abs() <= 1e-6 * x * (1.0 + x), "{} vs {}", d1, v.slope);
        prop_assert!((d2 - v.curvature).abs() <= 1e-6 * x * x * (1.0 + x), "{} vs {}", d2, v.curvature);
    }

    #[test]
    fn textbook_form_agrees_where_it_is_accurate(n in 1usize..5, xi in 0.0f64..=1.0) {
        let m = FreeFreeMode::elastic(n).unwrap();
        let d = (textbook_shape(m.beta_l, xi) - m.shape(xi).unwrap().phi).abs();
        prop_assert!(d <= 1e-9, "mode {} xi {}: {}", n, xi, d);
    }

    #[test]
    fn roots_solve_the_frequency_equation(n in 1usize..100_000) {
        let x = free_free_root(n).unwrap();
        let mid = (n as f64 + 0.5) * std::f64::consts::PI;
        // residual of cos x − 1/cosh x, within the rounding of cos at x
        prop_assert!((x.cos() - 1.0 / x.cosh()).abs() <= 4.0 * f64::EPSILON * (1.0 + x));
        // the asymptote: |x − (n + ½)π| ≤ 2.02 e^{−(n+½)π} (+ rounding)
        prop_assert!((x - mid).abs() <= 2.02 * (-mid).exp() + 4.0 * f64::EPSILON * mid);
        prop_assert!(free_free_root(n + 1).unwrap() > x);
    }
}

#[test]
fn bad_input_is_an_error() {
    assert_eq!(free_free_root(0), Err(BeamError::ModeZero));
    assert!(matches!(
        free_free_root(MAX_MODE + 1),
        Err(BeamError::ModeTooLarge(_))
    ));
    let m = FreeFreeMode::elastic(3).unwrap();
    for xi in [-0.1, 1.5, f64::NAN, f64::INFINITY] {
        assert!(m.shape(xi).is_err(), "xi {xi}");
    }
    assert!(FreeFreeMode::elastic(0).is_err());
    assert!(m.shape(0.5).unwrap().phi.is_finite());
    // the largest mode works and is finite everywhere
    let big = FreeFreeMode::elastic(MAX_MODE).unwrap();
    for xi in [0.0, 0.3, 1.0] {
        let v = big.shape(xi).unwrap();
        assert!(v.phi.is_finite() && v.slope.is_finite() && v.curvature.is_finite());
    }
}

proptest! {
    #![proptest_config(cases(48))]

    /// `integral(ξ)` against Simpson on the shape, and ∫₀¹ φ = 0 for elastic modes.
    #[test]
    fn integral_is_the_antiderivative(m in 0usize..42, xi in 0.0f64..=1.0) {
        let a = mode(m);
        let want = simpson_on(|x| a.shape(x).unwrap().phi, xi, 20_000);
        let got = a.integral(xi).unwrap();
        prop_assert!((got - want).abs() <= 1e-10, "mode {}: {} vs {}", m, got, want);
        if m >= 2 {
            prop_assert!(a.integral(1.0).unwrap().abs() <= 1e-15, "mode {}: {:e}", m, a.integral(1.0).unwrap());
        }
    }
}

/// Composite Simpson on [0, b].
fn simpson_on(f: impl Fn(f64) -> f64, b: f64, panels: usize) -> f64 {
    let h = b / panels as f64;
    let mut s = f(0.0) + f(b);
    for k in 1..panels {
        s += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k as f64 * h);
    }
    s * h / 3.0
}
