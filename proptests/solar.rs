//! Solar radiation loads against independent oracles: the closed-form absorbing loads against
//! quadrature; every load against brute-force midpoint sampling of the force density (which
//! finds the lit set by sampling, not by root finding); exact flat-plate loads for undeflected
//! and rigidly moved beams; symmetry (antisymmetric modes, reversal of the beam); linearity in
//! h₀; the small-deflection moments against their exact ratio R(d) = 1 + I₃d² + O(d⁴); and
//! every load against a geometric oracle that finds the lit set, the force density and the
//! integrals without the kernel's routines.

use flexspace::beam::{FreeFreeMode, Mode, Normalisation};
use flexspace::solar::*;
use proptest::prelude::*;

use crate::common::cases;

const L: f64 = 100.0;
const H0: f64 = H0_REPORT;

/// One or two terms: elastic modes 1..=8 (and sometimes a rigid mode) with tips up to ±0.2 l.
fn beam() -> impl Strategy<Value = DeflectedBeam> {
    let term = (0usize..10, -0.2f64..0.2).prop_map(|(m, t)| ModalDeflection {
        mode: match m {
            0 => Mode::Translation,
            1 => Mode::Rotation,
            n => Mode::Elastic(n - 1),
        },
        tip_deflection: t * L,
    });
    prop::collection::vec(term, 1..3).prop_map(|t| DeflectedBeam::new(L, &t).unwrap())
}

/// Midpoint rule with `n` cells on the force and moment densities: (F_x, F_z, M, lit fraction).
fn brute_force(b: &DeflectedBeam, theta: f64, eps: f64, n: usize) -> [f64; 4] {
    let mut r = [0.0; 4];
    let h = 1.0 / n as f64;
    let wbar = b.mean_deflection();
    for i in 0..n {
        let xi = (i as f64 + 0.5) * h;
        let f = b.force_density(theta, eps, H0, xi).unwrap();
        let w = b.shape(xi)[0];
        r[0] += f[0] * L * h;
        r[1] += f[1] * L * h;
        r[2] += ((w - wbar) * f[0] - (xi - 0.5) * L * f[1]) * L * h;
        if f != [0.0, 0.0] {
            r[3] += h;
        }
    }
    r
}

fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale
}

proptest! {
    #![proptest_config(cases(64))]

    /// Every load against [`geometric_oracle`]: the lit set found from the geometry by sampling
    /// and bisection, the force density from the momentum of the light, composite
    /// Gauss–Legendre. Forces within 1e-11 h₀l and moments within 1e-11 h₀l² — the kernel's
    /// reflecting quadrature tolerance QUAD_TOL = 1e-13 of 2h₀l, its boundaries to a few ulps
    /// (where the density vanishes) and the oracle's rule (its error estimate, added) leave
    /// 1e-13 at most — and the lit length within 1e-9 (boundaries agree to ≈ 1e-15; a lit
    /// sliver thinner than both samplings can be missed by either, and contributes its width).
    #[test]
    fn loads_match_the_geometric_oracle(b in beam(), theta in -3.2f64..3.2, eps in 0.0f64..=1.0) {
        let ld = b.load(theta, eps, H0).unwrap();
        let o = geometric_oracle(&b, theta, H0);
        let ftol = 1e-11 * H0 * L + o.error;
        let mtol = 1e-11 * H0 * L * L + o.error;
        for (name, got, want) in [("absorbing", ld.absorbing, o.absorbing), ("reflecting", ld.reflecting, o.reflecting)] {
            prop_assert!((got.force[0] - want[0]).abs() <= ftol, "{} Fx {} vs {}", name, got.force[0], want[0]);
            prop_assert!((got.force[1] - want[1]).abs() <= ftol, "{} Fz {} vs {}", name, got.force[1], want[1]);
            prop_assert!((got.moment - want[2]).abs() <= mtol, "{} M {} vs {}", name, got.moment, want[2]);
        }
        // eqs 4.7–4.8 by the definition: (1 − ε) absorbing + ε reflecting
        for c in 0..3 {
            let want = (1.0 - eps) * o.absorbing[c] + eps * o.reflecting[c];
            let got = [ld.combined.force[0], ld.combined.force[1], ld.combined.moment][c];
            let tol = if c == 2 { mtol } else { ftol };
            prop_assert!((got - want).abs() <= tol, "combined {}: {} vs {}", c, got, want);
        }
        prop_assert!((ld.illuminated_fraction - o.lit_length).abs() <= 1e-9,
            "lit fraction {} vs {} (intervals {:?} vs {:?})", ld.illuminated_fraction, o.lit_length, ld.lit_intervals, o.intervals);
    }

    /// The absorbing closed forms (endpoint values only) equal adaptive quadrature of their
    /// definitions to 1e-12 of the natural scales h₀l (force) and h₀l² (moment), lit or shadowed.
    #[test]
    fn absorbing_closed_form_equals_quadrature(b in beam(), theta in -3.2f64..3.2) {
        let ld = b.load(theta, 0.0, H0).unwrap();
        let (q, _) = b.absorbing_by_quadrature(theta, H0).unwrap();
        for c in 0..2 {
            prop_assert!(close(ld.absorbing.force[c], q.force[c], H0 * L, 1e-12), "F{}: {} vs {}", c, ld.absorbing.force[c], q.force[c]);
        }
        prop_assert!(close(ld.absorbing.moment, q.moment, H0 * L * L, 1e-12), "M: {} vs {}", ld.absorbing.moment, q.moment);
    }

    /// Every load, for any reflectivity (so eqs 4.7–4.8 are checked too), against brute-force
    /// sampling of the force density with 40 000 cells; the lit fraction against the sampled one.
    #[test]
    fn loads_match_brute_force_sampling(b in beam(), theta in -3.2f64..3.2, eps in 0.0f64..=1.0) {
        let ld = b.load(theta, eps, H0).unwrap();
        let n = 40_000;
        let bf = brute_force(&b, theta, eps, n);
        prop_assert!(close(ld.combined.force[0], bf[0], H0 * L, 1e-6), "Fx {} vs {}", ld.combined.force[0], bf[0]);
        prop_assert!(close(ld.combined.force[1], bf[1], H0 * L, 1e-6), "Fz {} vs {}", ld.combined.force[1], bf[1]);
        prop_assert!(close(ld.combined.moment, bf[2], H0 * L * L, 1e-6), "M {} vs {}", ld.combined.moment, bf[2]);
        // each boundary can flip at most one cell
        let slack = (2 * ld.lit_intervals.len() + 2) as f64 / n as f64;
        prop_assert!((ld.illuminated_fraction - bf[3]).abs() <= slack, "lit {} vs {}", ld.illuminated_fraction, bf[3]);
    }

    /// Interior ends of lit intervals are roots of g = |c₀| − a₀·w′ (on the sun-facing face).
    #[test]
    fn shadow_boundaries_are_located_roots(b in beam(), theta in -3.2f64..3.2) {
        let ld = b.load(theta, 0.0, H0).unwrap();
        let (a0, c0) = theta.sin_cos();
        let sign = if c0 < 0.0 { -1.0 } else { 1.0 };
        for iv in &ld.lit_intervals {
            for &x in iv {
                if x > 0.0 && x < 1.0 {
                    let s = sign * b.shape(x)[1];
                    let g = c0.abs() - a0 * s;
                    prop_assert!(g.abs() <= 1e-13 * (1.0 + (a0 * s).abs()), "g({}) = {}", x, g);
                }
            }
            prop_assert!(iv[0] < iv[1]);
        }
    }

    /// An undeflected beam, a rigidly translated one and a rigidly tilted one are flat plates:
    /// exact loads, and zero moment about the centre of mass, for every reflectivity.
    #[test]
    fn flat_plates_have_exact_loads_and_zero_moment(kind in 0usize..3, tip in -0.3f64..0.3, theta in -3.2f64..3.2, eps in 0.0f64..=1.0) {
        let (mode, tip) = match kind { 0 => (Mode::Elastic(1), 0.0), 1 => (Mode::Translation, tip * L), _ => (Mode::Rotation, tip * L) };
        let b = DeflectedBeam::single(L, mode, tip).unwrap();
        let ld = b.load(theta, eps, H0).unwrap();
        let (a0, c0) = theta.sin_cos();
        // the slope of the plate: rotation at unit tip is ψ = 1 − 2ξ
        let s0 = if kind == 2 { -2.0 * tip / L } else { 0.0 };
        let (sg, c) = if c0 < 0.0 { (-1.0, -c0) } else { (1.0, c0) };
        let g = (c - a0 * sg * s0).max(0.0);
        let fa = [H0 * L * g * a0, sg * H0 * L * g * c];
        // on the mirrored problem (other face lit) the slope is sg·s0 and F_z maps back with sg
        let fr = [-2.0 * H0 * L * g * g / (1.0 + s0 * s0) * sg * s0, sg * 2.0 * H0 * L * g * g / (1.0 + s0 * s0)];
        for k in 0..2 {
            prop_assert!(close(ld.absorbing.force[k], fa[k], H0 * L, 1e-13), "Fa{}: {} vs {}", k, ld.absorbing.force[k], fa[k]);
            prop_assert!(close(ld.reflecting.force[k], fr[k], H0 * L, 1e-13), "Fr{}: {} vs {}", k, ld.reflecting.force[k], fr[k]);
        }
        prop_assert!(ld.absorbing.moment.abs() <= 1e-13 * H0 * L * L, "Ma {}", ld.absorbing.moment);
        prop_assert!(ld.reflecting.moment.abs() <= 1e-13 * H0 * L * L, "Mr {}", ld.reflecting.moment);
        prop_assert!(ld.combined.moment.abs() <= 1e-13 * H0 * L * L);
    }

    /// Antisymmetric modes (even n) have zero moment for every reflectivity and angle (the
    /// report's Figs 4.4 and 4.8 statement), alone or summed with each other.
    #[test]
    fn antisymmetric_modes_have_zero_moment(m1 in 1usize..6, m2 in 1usize..6, t1 in -0.2f64..0.2, t2 in -0.2f64..0.2, theta in -3.2f64..3.2, eps in 0.0f64..=1.0) {
        let b = DeflectedBeam::new(L, &[
            ModalDeflection { mode: Mode::Elastic(2 * m1), tip_deflection: t1 * L },
            ModalDeflection { mode: Mode::Elastic(2 * m2), tip_deflection: t2 * L },
        ]).unwrap();
        let ld = b.load(theta, eps, H0).unwrap();
        prop_assert!(ld.combined.moment.abs() <= 1e-12 * H0 * L * L, "M = {:e}", ld.combined.moment);
        prop_assert!(ld.absorbing.moment.abs() <= 1e-12 * H0 * L * L);
        prop_assert!(ld.reflecting.moment.abs() <= 1e-12 * H0 * L * L);
    }

    /// Reversing the beam (ξ ↦ 1 − ξ) maps a symmetric shape to itself and θ to −θ:
    /// F_x and M change sign, F_z does not.
    #[test]
    fn reversal_symmetry_of_symmetric_shapes(m in 0usize..4, t in -0.2f64..0.2, theta in -3.2f64..3.2, eps in 0.0f64..=1.0) {
        let b = DeflectedBeam::single(L, Mode::Elastic(2 * m + 1), t * L).unwrap();
        let p = b.load(theta, eps, H0).unwrap().combined;
        let q = b.load(-theta, eps, H0).unwrap().combined;
        prop_assert!(close(p.force[0], -q.force[0], H0 * L, 1e-12));
        prop_assert!(close(p.force[1], q.force[1], H0 * L, 1e-12));
        prop_assert!(close(p.moment, -q.moment, H0 * L * L, 1e-12));
    }

    /// Loads are linear in h₀.
    #[test]
    fn loads_scale_linearly_with_h0(b in beam(), theta in -3.2f64..3.2, k in 1e-3f64..1e3) {
        let p = b.load(theta, 0.5, H0).unwrap();
        let q = b.load(theta, 0.5, k * H0).unwrap();
        for (x, y) in [(p.combined.force[0], q.combined.force[0]), (p.combined.force[1], q.combined.force[1])] {
            prop_assert!(close(k * x, y, k * H0 * L, 1e-14));
        }
        prop_assert!(close(k * p.combined.moment, q.combined.moment, k * H0 * L * L, 1e-14));
    }

    /// Small deflections of a symmetric mode: M_a = h₀ l a₀c₀ δ₀ exactly while fully lit, and
    /// M_r = 4 h₀ l a₀c₀ δ₀ · R(d) with R(d) computed in the test (see [`small_deflection_ratio`]):
    /// R(d) = 1 + I₃d² + O(d⁴), d = δ₀/l, so the ratio's second-order term is checked, not only
    /// its limit, and a factor-2 error in M_r fails at every d tested (the bound below is at
    /// most 3e-6 at d = 1e-7, θ = 0.05, and far smaller above).
    #[test]
    fn moments_are_linear_in_a_small_deflection(m in 0usize..4, d in 1e-7f64..1e-3, theta in 0.05f64..1.4) {
        let delta = d * L;
        let mode = Mode::Elastic(2 * m + 1);
        let b = DeflectedBeam::single(L, mode, delta).unwrap();
        let ld = b.load(theta, 0.0, H0).unwrap();
        let (a0, c0) = theta.sin_cos();
        let lin = H0 * L * a0 * c0 * delta;
        prop_assert!(ld.illuminated_fraction == 1.0);
        // exact in exact arithmetic; in floating point the moment arms of the uniform load
        // (±l/2) cancel, leaving an absolute error of a few ε h₀l² (the PROPTEST_CASES=10000
        // campaign: 1.4e-18 at δ₀ = 1e-7 l, 6e-9 relative; h₀l² = 4.6e-2): tolerance
        // 1e-10 |lin| + 64 ε h₀ l²
        prop_assert!((ld.absorbing.moment - lin).abs() <= 1e-10 * lin.abs() + 64.0 * f64::EPSILON * H0 * L * L,
            "{} vs {}", ld.absorbing.moment, lin);
        let ratio = ld.reflecting.moment / (4.0 * lin);
        let (r, i3, rem) = small_deflection_ratio(mode, d);
        // the expansion of R itself: |R − 1 − I₃d²| within its derived d⁴ remainder bound
        prop_assert!((r - 1.0 - i3 * d * d).abs() <= rem, "R = {}, 1 + I3 d^2 = {}, remainder bound {:e}", r, 1.0 + i3 * d * d, rem);
        // the kernel against R: the same absolute rounding of the cancelling arms as M_a,
        // 64 ε h₀l², relative to 4|lin| (measured over 2000 cases: at most 0.6 ε h₀l²), plus
        // 1e-12 for the rounding of the test's own rule (≤ 64 ε ∫|integrand| ≈ 1.4e-13)
        let tol = (64.0 * f64::EPSILON * H0 * L * L) / (4.0 * lin.abs()) + 1e-12;
        prop_assert!((ratio - r).abs() <= tol, "ratio {} vs R(d) = {} (1 + I3 d^2 = {}), tolerance {:e}", ratio, r, 1.0 + i3 * d * d, tol);
    }

    /// Modal forces against brute-force sampling; eq 4.22's linear version is zero for elastic
    /// modes (∫ψₙ = 0).
    #[test]
    fn generalized_forces_match_sampling(b in beam(), theta in -3.2f64..3.2, eps in 0.0f64..=1.0, n in 1usize..6) {
        let e = b.generalized_forces(theta, eps, H0, &[Mode::Elastic(n)]).unwrap()[0];
        let psi = flexspace::beam::FreeFreeMode::new(Mode::Elastic(n), flexspace::beam::Normalisation::UnitTipDeflection).unwrap();
        let cells = 40_000;
        let h = 1.0 / cells as f64;
        let mut bf = 0.0;
        for i in 0..cells {
            let xi = (i as f64 + 0.5) * h;
            bf += psi.shape(xi).unwrap().phi * b.force_density(theta, eps, H0, xi).unwrap()[1] * L * h;
        }
        prop_assert!(close(e, bf, H0 * L, 1e-6), "{} vs {}", e, bf);
        let lin = linear_generalized_force(L, Mode::Elastic(n), 0.1 * L, theta, eps, H0).unwrap();
        prop_assert!(lin.abs() <= 1e-14 * H0 * L * 0.1 * L);
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(matches!(
        DeflectedBeam::single(-1.0, Mode::Elastic(1), 1.0),
        Err(SolarError::BadLength(_))
    ));
    assert!(matches!(
        DeflectedBeam::single(f64::NAN, Mode::Elastic(1), 1.0),
        Err(SolarError::BadLength(_))
    ));
    assert!(matches!(
        DeflectedBeam::single(1.0, Mode::Elastic(0), 1.0),
        Err(SolarError::Beam(_))
    ));
    assert!(matches!(
        DeflectedBeam::single(1.0, Mode::Elastic(1), f64::INFINITY),
        Err(SolarError::BadDeflection { index: 0, .. })
    ));
    assert!(matches!(
        DeflectedBeam::new(1.0, &[]),
        Err(SolarError::NoModes)
    ));
    let b = DeflectedBeam::single(L, Mode::Elastic(1), 1.0).unwrap();
    assert!(matches!(
        b.load(f64::NAN, 0.0, H0),
        Err(SolarError::BadIncidence(_))
    ));
    assert!(matches!(
        b.load(0.0, 1.5, H0),
        Err(SolarError::BadReflectivity(_))
    ));
    assert!(matches!(
        b.load(0.0, -0.1, H0),
        Err(SolarError::BadReflectivity(_))
    ));
    assert!(matches!(
        b.load(0.0, f64::NAN, H0),
        Err(SolarError::BadReflectivity(_))
    ));
    assert!(matches!(
        b.load(0.0, 0.5, 0.0),
        Err(SolarError::BadPressure(_))
    ));
    assert!(matches!(
        b.force_density(0.0, 0.5, H0, 1.5),
        Err(SolarError::Beam(_))
    ));
    assert!(gravity_gradient_moment(L, -1.0, 1e-3, 0.1).is_err());
    assert!(orbit_rate(f64::NAN).is_err());
}

/// Grazing incidence on a strongly deflected high mode: many shadow intervals, still converged.
#[test]
fn many_shadow_boundaries_converge() {
    let b = DeflectedBeam::single(L, Mode::Elastic(25), 0.2 * L).unwrap();
    for deg in [60.0, 85.0, 89.9, 90.0, 135.0] {
        let ld = b.load(f64::to_radians(deg), 1.0, H0).unwrap();
        assert!(
            ld.lit_intervals.len() >= 10,
            "{deg}: {:?}",
            ld.lit_intervals.len()
        );
        let bf = brute_force(&b, f64::to_radians(deg), 1.0, 200_000);
        assert!(
            close(ld.combined.moment, bf[2], H0 * L * L, 1e-6),
            "{deg}: {} vs {}",
            ld.combined.moment,
            bf[2]
        );
    }
}

/// Composite 5-point Gauss–Legendre on `panels` equal panels of [p, q], of a vector integrand.
/// Error per panel of width h: `h¹¹ (5!)⁴ / (11 (10!)³) f⁽¹⁰⁾ = 3.9e-13 h¹¹ f⁽¹⁰⁾`; over [p, q],
/// ≤ 3.9e-13 (q − p) h¹⁰ max|f⁽¹⁰⁾|. The integrands here are products of at most five shape
/// factors and 1/(1 + w′²), whose derivatives grow like (5β/l)ᵏ with β ≤ 9π the highest mode's
/// wavenumber (tested modes ≤ 8): with h ≤ 1/(64(n + 1)) that is (5βh)¹⁰ ≤ 0.4¹⁰ → an error
/// below 1e-16 of the integrand's size, which [`gl5_checked`] confirms by halving h.
fn gl5<const K: usize>(f: impl Fn(f64) -> [f64; K], p: f64, q: f64, panels: usize) -> [f64; K] {
    let a = (5.0 - 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0;
    let b = (5.0 + 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0;
    let wa = (322.0 + 13.0 * 70f64.sqrt()) / 900.0;
    let wb = (322.0 - 13.0 * 70f64.sqrt()) / 900.0;
    let rule = [(-b, wb), (-a, wa), (0.0, 128.0 / 225.0), (a, wa), (b, wb)];
    let h = (q - p) / panels as f64;
    let mut out = [0.0; K];
    for k in 0..panels {
        let mid = p + (k as f64 + 0.5) * h;
        for &(x, w) in &rule {
            let v = f(mid + 0.5 * h * x);
            for c in 0..K {
                out[c] += 0.5 * h * w * v[c];
            }
        }
    }
    out
}

/// [`gl5`] with `panels` and `2·panels`: the finer value and the difference (the error estimate;
/// the rule's error falls by 2¹⁰ when h halves, so the finer value errs by ≈ 1/1000 of it).
fn gl5_checked<const K: usize>(
    f: impl Fn(f64) -> [f64; K] + Copy,
    p: f64,
    q: f64,
    panels: usize,
) -> ([f64; K], f64) {
    let coarse = gl5(f, p, q, panels);
    let fine = gl5(f, p, q, 2 * panels);
    let diff = (0..K)
        .map(|c| (fine[c] - coarse[c]).abs())
        .fold(0.0, f64::max);
    (fine, diff)
}

/// The exact reflecting-moment ratio of a fully lit symmetric elastic mode ψ (unit tip
/// deflection, d = δ₀/l), with the d² coefficient and a bound on the rest.
///
/// With ŵ = dψ, w′ = dψ′ (ψ′ = dψ/dξ) and g = c₀ − a₀dψ′, eq. M_r = −2h₀l² ∫ g²/(1 + w′²)
/// (w′ŵ + ξ − ½) dξ. Only g² = (c₀² + a₀²d²ψ′²) − 2a₀c₀dψ′ has a part odd in d; the even part
/// of the integrand is odd about ξ = ½ for a symmetric mode (ψ even, ψ′ odd about ½), so it
/// integrates to zero exactly, and
///
/// `M_r = 4h₀l a₀c₀δ₀ · R(d)`, `R(d) = ∫₀¹ ψ′ (ξ − ½ + d²ψψ′) / (1 + d²ψ′²) dξ`
///
/// for every θ (fully lit). R(0) = ∫ψ′(ξ − ½) = [ψ(ξ − ½)]₀¹ − ∫ψ = 1 (ψ(0) = ψ(1) = 1, ∫ψ = 0),
/// and with 1/(1 + x) = 1 − x + x²/(1 + x), x = d²ψ′²:
///
/// `R(d) = 1 + I₃d² + ρ`, `I₃ = ∫ (ψψ′² − (ξ − ½)ψ′³)`,
/// `|ρ| ≤ d⁴ (∫|ψ|ψ′⁴ + ∫|ψ′|⁵ (½ + d²|ψψ′|))`.
///
/// Returns (R(d), I₃, the bound on |ρ| plus the rounding of the rule), by [`gl5`] on
/// 64·(n + 1) panels.
fn small_deflection_ratio(mode: Mode, d: f64) -> (f64, f64, f64) {
    let psi = FreeFreeMode::new(mode, Normalisation::UnitTipDeflection).unwrap();
    let n = match mode {
        Mode::Elastic(n) => n,
        _ => 1,
    };
    let d2 = d * d;
    let v = gl5(
        |xi| {
            let s = psi.shape(xi).unwrap();
            let (f, fp) = (s.phi, s.slope);
            let e = xi - 0.5;
            [
                fp * (e + d2 * f * fp) / (1.0 + d2 * fp * fp),
                f * fp * fp - e * fp.powi(3),
                f.abs() * fp.powi(4) + fp.abs().powi(5) * (0.5 + d2 * (f * fp).abs()),
                (fp * (e + d2 * f * fp)).abs() + (f * fp * fp).abs() + (e * fp.powi(3)).abs(),
            ]
        },
        0.0,
        1.0,
        64 * (n + 1),
    );
    // the rule's rounding: 5·64(n + 1) terms summed, ≤ 64 ε Σ|terms| in practice (the
    // truncation error is below 1e-16, see `gl5`)
    let rounding = 64.0 * f64::EPSILON * v[3];
    (v[0], v[1], d2 * d2 * v[2] * (1.0 + 1e-12) + rounding)
}

/// The solar loads of a deflected beam found without the kernel's lit-interval routine, its
/// force density or its quadrature.
///
/// Geometry, from the mode shapes (the beam module's ψₖ, summed here): the point ξ of the beam
/// is `P = (ξl, w)`, `w = Σ δₖψₖ(ξ)`, with unit normals ±n, `n = (w′, −1)/√(1 + w′²)`, and
/// sunlight propagates along `s = (sin θ, cos θ)`. The kernel's definition of illumination
/// (src/solar module doc): the face that faces the sun on the undeflected beam (outward normal
/// `ν = n` for cos θ ≥ 0, `ν = −n` otherwise) is lit where its incidence cosine `μ = −s·ν` is
/// positive; the other face is never lit, and one part of the beam shadowing another is
/// neglected. The lit set is found by sampling μ at 4096·(n_max + 1) points and bisecting each
/// sign change to 1e-16 — no monotone pieces, no Newton.
///
/// Force per unit area of a lit element, from the momentum of the light: absorbed, `h₀μ s`;
/// specularly reflected, `2h₀μ² (−ν)`; reflectivity ε mixes them, `(1 − ε)` and `ε`. Per unit
/// length of x the element's area is `√(1 + w′²)`. The moment about the centre of mass
/// `C = (l/2, w̄)` (w̄ the mean of w, by quadrature here) is `(P − C) × f` along y:
/// `(w − w̄) f_x − (x − l/2) f_z`. Integrated by [`gl5_checked`] on every lit interval.
struct GeometricOracle {
    /// [F_x, F_z, M] of the absorbing and of the reflecting surface
    absorbing: [f64; 3],
    reflecting: [f64; 3],
    lit_length: f64,
    intervals: Vec<[f64; 2]>,
    /// the quadrature's error estimate (absolute, N/m and N·m/m)
    error: f64,
}

fn geometric_oracle(b: &DeflectedBeam, theta: f64, h0: f64) -> GeometricOracle {
    let l = b.length();
    let terms: Vec<(FreeFreeMode, f64)> = b
        .terms()
        .map(|t| {
            (
                FreeFreeMode::new(t.mode, Normalisation::UnitTipDeflection).unwrap(),
                t.tip_deflection,
            )
        })
        .collect();
    let n_max = b
        .terms()
        .map(|t| match t.mode {
            Mode::Elastic(n) => n,
            _ => 0,
        })
        .max()
        .unwrap_or(0);
    // w (m) and w′ = dw/dx at ξ
    let shape = |xi: f64| {
        let (mut w, mut wp) = (0.0, 0.0);
        for (m, a) in &terms {
            let v = m.shape(xi).unwrap();
            w += a * v.phi;
            wp += a * v.slope / l;
        }
        (w, wp)
    };
    let panels_per_unit = 64 * (n_max + 1);
    let wbar = gl5(|xi| [shape(xi).0], 0.0, 1.0, panels_per_unit)[0];
    let sun = [theta.sin(), theta.cos()];
    let face = if sun[1] >= 0.0 { 1.0 } else { -1.0 };
    // (μ, ν, √(1 + w′²), w) at ξ
    let optics = |xi: f64| {
        let (w, wp) = shape(xi);
        let j = (1.0 + wp * wp).sqrt();
        let nu = [face * wp / j, -face / j];
        let mu = -(sun[0] * nu[0] + sun[1] * nu[1]);
        (mu, nu, j, w)
    };
    // the lit set: samples, then bisection of every change of sign of μ
    let samples = 4096 * (n_max + 1);
    let lit_at = |xi: f64| optics(xi).0 > 0.0;
    let mut intervals: Vec<[f64; 2]> = Vec::new();
    let mut start: Option<f64> = if lit_at(0.0) { Some(0.0) } else { None };
    let mut prev = (0.0, lit_at(0.0));
    for i in 1..=samples {
        let x = i as f64 / samples as f64;
        let now = lit_at(x);
        if now != prev.1 {
            let (mut lo, mut hi) = (prev.0, x);
            while hi - lo > 1e-16 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if lit_at(mid) == prev.1 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let edge = 0.5 * (lo + hi);
            match start.take() {
                Some(s0) => intervals.push([s0, edge]),
                None => start = Some(edge),
            }
        }
        prev = (x, now);
    }
    if let Some(s0) = start {
        intervals.push([s0, 1.0]);
    }
    // the loads: [F_x, F_z, M] densities per unit ξ of both surfaces
    let density = |xi: f64| {
        let (mu, nu, j, w) = optics(xi);
        if mu <= 0.0 {
            return [0.0; 6];
        }
        let fa = [h0 * mu * j * sun[0], h0 * mu * j * sun[1]];
        let fr = [
            -2.0 * h0 * mu * mu * j * nu[0],
            -2.0 * h0 * mu * mu * j * nu[1],
        ];
        let arm = [w - wbar, (xi - 0.5) * l];
        let ma = arm[0] * fa[0] - arm[1] * fa[1];
        let mr = arm[0] * fr[0] - arm[1] * fr[1];
        [fa[0] * l, fa[1] * l, ma * l, fr[0] * l, fr[1] * l, mr * l]
    };
    let mut total = [0.0; 6];
    let mut error: f64 = 0.0;
    let mut lit_length = 0.0;
    for iv in &intervals {
        let panels = ((iv[1] - iv[0]) * panels_per_unit as f64).ceil().max(1.0) as usize;
        let (v, e) = gl5_checked(density, iv[0], iv[1], panels);
        for c in 0..6 {
            total[c] += v[c];
        }
        error += e;
        lit_length += iv[1] - iv[0];
    }
    GeometricOracle {
        absorbing: [total[0], total[1], total[2]],
        reflecting: [total[3], total[4], total[5]],
        lit_length,
        intervals,
        error,
    }
}

/// The fraction of [0, 1] lit by the kernel's local definition (see [`geometric_oracle`]) that
/// another part of the beam shadows: from each of `samples` points, the ray back towards the
/// sun, `P − t s` (t > 0), is tested against the beam at every sample on the sun's side of P;
/// the point is occluded when the ray reaches the far side of the beam there (for cos θ ≥ 0 the
/// lit face looks down, z < w; for cos θ < 0 up).
fn occluded_fraction(b: &DeflectedBeam, theta: f64, samples: usize) -> f64 {
    let l = b.length();
    let (a0, c0) = theta.sin_cos();
    let face = if c0 >= 0.0 { 1.0 } else { -1.0 };
    let pts: Vec<(f64, f64, f64)> = (0..=samples)
        .map(|i| {
            let xi = i as f64 / samples as f64;
            let s = b.shape(xi);
            (xi * l, s[0], s[1])
        })
        .collect();
    let mut occluded = 0usize;
    for (k, &(x, w, wp)) in pts.iter().enumerate() {
        // locally lit: μ√(1 + w′²) = face·(c₀ − a₀w′) > 0 on the sun-facing face
        let lit = face * (c0 - a0 * wp) > 0.0;
        if !lit || a0 == 0.0 {
            continue;
        }
        // the backward ray at abscissa x′: z = w − (x − x′) c₀/a₀, for x′ on the sun's side
        let hit = pts.iter().enumerate().any(|(j, &(xj, wj, _))| {
            if j == k || (xj - x) * a0 >= 0.0 {
                return false;
            }
            let z = w - (x - xj) * c0 / a0;
            // lit face down (face > 0): the ray runs below the beam until it crosses it
            if face > 0.0 {
                z >= wj + 1e-12 * l
            } else {
                z <= wj - 1e-12 * l
            }
        });
        if hit {
            occluded += 1;
        }
    }
    occluded as f64 / (samples + 1) as f64
}

/// The kernel neglects one part of the beam shadowing another (src/solar module doc: valid
/// while the deflection is small compared with l·tan of the grazing angle). Ray casting
/// against the deflected shape confirms that no locally lit point is shadowed at moderate
/// incidence and small deflection (so there the documented model is the physical one), and
/// measures the neglect where the condition fails: mode 5 at a tip of 0.05 l and 85° incidence
/// (l·tan 5° = 0.087 l, comparable with the crests' height), where the local definition — and
/// the kernel — count 0.541 of the beam lit, of which 0.231 of the beam is in the shadow of
/// other crests (measured, 4001 samples). Not an error of the kernel: its stated model.
#[test]
fn self_shadowing_is_neglected_as_documented() {
    for (mode, tip, deg) in [
        (1, 0.01, 30.0),
        (3, 0.01, 45.0),
        (5, 0.005, 60.0),
        (2, 0.02, -40.0),
        (4, 0.01, 150.0),
    ] {
        let b = DeflectedBeam::single(L, Mode::Elastic(mode), tip * L).unwrap();
        let f = occluded_fraction(&b, f64::to_radians(deg), 4000);
        assert_eq!(
            f, 0.0,
            "mode {mode}, tip {tip} l, {deg} deg: {f} of the beam shadowed"
        );
    }
    let b = DeflectedBeam::single(L, Mode::Elastic(5), 0.05 * L).unwrap();
    let theta = f64::to_radians(85.0);
    let f = occluded_fraction(&b, theta, 4000);
    let ld = b.load(theta, 0.0, H0).unwrap();
    let o = geometric_oracle(&b, theta, H0);
    eprintln!(
        "85 deg, mode 5 at 0.05 l: lit {:.4} (kernel {:.4}), shadowed by the beam itself {f:.4}",
        o.lit_length, ld.illuminated_fraction
    );
    assert!((ld.illuminated_fraction - o.lit_length).abs() <= 1e-9);
    assert!(f > 0.05, "no self-shadowing measured: {f}");
}
