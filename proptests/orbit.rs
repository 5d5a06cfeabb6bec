//! The closed-form forced oscillator against its definition: initial conditions exactly, the
//! differential equation by a central difference of θ′ (resonant terms included), and the
//! maximum amplitude between the sampled values and the bound.

use flexspace::orbit::{ForcedOscillator, Sinusoid};
use proptest::prelude::*;

use crate::common::cases;

fn forcing() -> impl Strategy<Value = Vec<(f64, f64)>> {
    proptest::collection::vec((-2.0f64..2.0, -20.0f64..20.0), 0..4)
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn satisfies_the_equation_and_initial_conditions(w2 in 0.1f64..50.0, f in forcing(), th0 in -1.0f64..1.0, dth0 in -1.0f64..1.0, resonant in any::<bool>()) {
        let mut terms: Vec<Sinusoid> = f.iter().map(|&(a, om)| Sinusoid { amplitude: a, frequency: om }).collect();
        if resonant {
            terms.push(Sinusoid { amplitude: 0.7, frequency: -w2.sqrt() });
        }
        let s = ForcedOscillator::new(w2, &terms, th0, dth0).unwrap();
        prop_assert!((s.theta(0.0) - th0).abs() < 1e-14);
        prop_assert!((s.dtheta(0.0) - dth0).abs() < 1e-12 * (1.0 + dth0.abs()));
        let scale: f64 = 1.0 + terms.iter().map(|t| t.amplitude.abs()).sum::<f64>();
        for k in 0..20 {
            let t = 0.37 * k as f64;
            let h = 1e-5;
            let dd = (s.dtheta(t + h) - s.dtheta(t - h)) / (2.0 * h);
            let rhs: f64 = terms.iter().map(|x| x.amplitude * (x.frequency * t).sin()).sum();
            let res = dd + w2 * s.theta(t) - rhs;
            let size = scale * (1.0 + w2) * (1.0 + t);
            prop_assert!(res.abs() < 1e-6 * size, "t = {t}: residual {res}");
        }
        if !resonant {
            let (m, at) = s.max_abs(30.0).unwrap();
            prop_assert!(m <= s.amplitude_bound() * (1.0 + 1e-12));
            prop_assert!((s.theta(at).abs() - m).abs() < 1e-14);
            for k in 0..300 {
                prop_assert!(s.theta(0.1 * k as f64).abs() <= m * (1.0 + 1e-12));
            }
        }
    }
}

#[test]
fn bad_parameters_are_typed_errors() {
    assert!(ForcedOscillator::new(0.0, &[], 0.0, 0.0).is_err());
    assert!(ForcedOscillator::new(f64::NAN, &[], 0.0, 0.0).is_err());
    let bad = [Sinusoid {
        amplitude: f64::INFINITY,
        frequency: 1.0,
    }];
    assert!(ForcedOscillator::new(3.0, &bad, 0.0, 0.0).is_err());
    let s = ForcedOscillator::new(3.0, &[], 0.0, 1.0).unwrap();
    assert!(s.max_abs(-1.0).is_err());
    assert!(s.max_abs(1e12).is_err());
}

mod integrators {
    use flexspace::ode::{integrate, FnSystem, OdeError, OdeMethod, OdeOptions};
    use flexspace::orbit::{ForcedOscillator, Sinusoid};
    use proptest::prelude::*;

    use crate::common::cases;

    fn oscillator() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
        FnSystem {
            dim: 2,
            f: |_t: f64, y: &[f64], dy: &mut [f64]| {
                dy[0] = y[1];
                dy[1] = -y[0];
            },
        }
    }

    /// Error at t = 2 of the fixed-step method on y'' = −y from (1, 0).
    fn fixed_step_error(m: OdeMethod, h: f64) -> f64 {
        let mut s = oscillator();
        let out = integrate(
            &mut s,
            0.0,
            &[1.0, 0.0],
            2.0,
            &[2.0],
            &OdeOptions::fixed_step(h).with_method(m),
        )
        .unwrap();
        (out.y[0] - 2f64.cos()).hypot(out.y[1] + 2f64.sin())
    }

    /// Observed order log₂(e(h)/e(h/2)) matches the method's order (4, 5, 8).
    #[test]
    fn observed_order_of_convergence() {
        for (m, p, h) in [
            (OdeMethod::Rk4, 4.0, 0.1),
            (OdeMethod::Dopri5, 5.0, 0.2),
            (OdeMethod::Dop853, 8.0, 0.5),
        ] {
            let (e1, e2) = (fixed_step_error(m, h), fixed_step_error(m, h / 2.0));
            let order = (e1 / e2).log2();
            assert!(
                (order - p).abs() < 0.35,
                "{m:?}: observed order {order} (errors {e1:e}, {e2:e})"
            );
        }
    }

    proptest! {
        #![proptest_config(cases(32))]

        /// Quadrature of a polynomial of degree < order is exact (to rounding), with any step.
        #[test]
        fn low_degree_polynomials_exactly(c in proptest::collection::vec(-3.0f64..3.0, 1..5), h in 0.05f64..0.7) {
            for (m, order) in [(OdeMethod::Rk4, 4usize), (OdeMethod::Dopri5, 5), (OdeMethod::Dop853, 8)] {
                let deg = (c.len() - 1).min(order - 1);
                let cc: Vec<f64> = c[..=deg].to_vec();
                let cf = cc.clone();
                let mut s = FnSystem { dim: 1, f: move |t: f64, _y: &[f64], dy: &mut [f64]| {
                    dy[0] = cf.iter().rev().fold(0.0, |a, x| a * t + x);
                } };
                let out = integrate(&mut s, 0.0, &[0.0], 3.0, &[3.0], &OdeOptions::fixed_step(h).with_method(m)).unwrap();
                let exact: f64 = cc.iter().enumerate().map(|(k, x)| x * 3f64.powi(k as i32 + 1) / (k + 1) as f64).sum();
                let scale = 1.0 + cc.iter().enumerate().map(|(k, x)| (x * 3f64.powi(k as i32 + 1)).abs()).sum::<f64>();
                prop_assert!((out.y[0] - exact).abs() < 1e-12 * scale, "{m:?}: {} vs {exact}", out.y[0]);
            }
        }

        /// Dense output agrees with integrating to each output point (both within tolerance of
        /// the truth; compared against the forced oscillator's closed form too).
        #[test]
        fn dense_output_agrees_with_stepping(w2 in 0.5f64..10.0, a in -1.0f64..1.0, om in 0.3f64..6.0, dop in any::<bool>()) {
            let m = if dop { OdeMethod::Dop853 } else { OdeMethod::Dopri5 };
            let exact = ForcedOscillator::new(w2, &[Sinusoid { amplitude: a, frequency: om }], 0.1, 0.0).unwrap();
            let mk = || FnSystem { dim: 2, f: move |t: f64, y: &[f64], dy: &mut [f64]| {
                dy[0] = y[1];
                dy[1] = -w2 * y[0] + a * (om * t).sin();
            } };
            let ts: Vec<f64> = (1..=15).map(|k| 0.61 * k as f64).collect();
            let opts = OdeOptions::tolerances(1e-10, 1e-12);
            let mut s = mk();
            let dense = integrate(&mut s, 0.0, &[0.1, 0.0], 10.0, &ts, &opts.clone().with_method(m)).unwrap();
            prop_assert_eq!(dense.t.len(), ts.len());
            for (i, &te) in ts.iter().enumerate() {
                let mut s2 = mk();
                let direct = integrate(&mut s2, 0.0, &[0.1, 0.0], te, &[te], &opts.clone().with_method(m)).unwrap();
                let d = (dense.state(i)[0] - direct.y[0]).abs();
                prop_assert!(d < 1e-8, "t = {te}: dense {} vs direct {}", dense.state(i)[0], direct.y[0]);
                let e = (dense.state(i)[0] - exact.theta(te)).abs();
                prop_assert!(e < 1e-8, "t = {te}: dense {} vs exact {}", dense.state(i)[0], exact.theta(te));
            }
        }
    }

    /// y'' = −y over 1000 periods: the energy stays within the tolerance's reach.
    #[test]
    fn harmonic_oscillator_energy_over_1000_periods() {
        for (m, rtol, bound) in [
            (OdeMethod::Dop853, 1e-12, 1e-8),
            (OdeMethod::Dopri5, 1e-11, 1e-6),
        ] {
            let mut s = oscillator();
            let t_end = 1000.0 * std::f64::consts::TAU;
            let ts: Vec<f64> = (1..=1000)
                .map(|k| k as f64 * std::f64::consts::TAU)
                .collect();
            let out = integrate(
                &mut s,
                0.0,
                &[1.0, 0.0],
                t_end,
                &ts,
                &OdeOptions::tolerances(rtol, rtol * 1e-2).with_method(m),
            )
            .unwrap();
            let worst = (0..ts.len())
                .map(|i| {
                    let y = out.state(i);
                    (0.5 * (y[0] * y[0] + y[1] * y[1]) - 0.5).abs() / 0.5
                })
                .fold(0.0, f64::max);
            assert!(worst < bound, "{m:?}: energy drift {worst:e}");
        }
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let opts = OdeOptions::default();
        let mut s = oscillator();
        assert!(matches!(
            integrate(
                &mut s,
                0.0,
                &[1.0],
                1.0,
                &[],
                &opts.clone().with_method(OdeMethod::Dop853)
            ),
            Err(OdeError::Dimension { .. })
        ));
        assert!(matches!(
            integrate(
                &mut s,
                0.0,
                &[1.0, 0.0],
                -1.0,
                &[],
                &opts.clone().with_method(OdeMethod::Dop853)
            ),
            Err(OdeError::BadParameter { .. })
        ));
        assert!(matches!(
            integrate(
                &mut s,
                0.0,
                &[1.0, 0.0],
                1.0,
                &[],
                &opts.clone().with_method(OdeMethod::Rk4)
            ),
            Err(OdeError::BadParameter { what: "step", .. })
        ));
        assert!(matches!(
            integrate(
                &mut s,
                0.0,
                &[1.0, 0.0],
                1.0,
                &[0.5, 0.2],
                &opts.clone().with_method(OdeMethod::Dop853)
            ),
            Err(OdeError::BadOutputTime { index: 1, .. })
        ));
        assert!(matches!(
            integrate(
                &mut s,
                0.0,
                &[f64::NAN, 0.0],
                1.0,
                &[],
                &opts.clone().with_method(OdeMethod::Dop853)
            ),
            Err(OdeError::NonFinite { .. })
        ));
        // blow-up: y' = y², y(0) = 1, singular at t = 1
        let mut blow = FnSystem {
            dim: 1,
            f: |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0],
        };
        let r = integrate(
            &mut blow,
            0.0,
            &[1.0],
            2.0,
            &[],
            &opts.clone().with_method(OdeMethod::Dop853),
        );
        assert!(
            matches!(
                r,
                Err(OdeError::StepTooSmall { .. }) | Err(OdeError::NonFinite { .. })
            ),
            "{r:?}"
        );
        let mut o = OdeOptions::default();
        o.max_steps = 3;
        assert!(matches!(
            integrate(
                &mut s,
                0.0,
                &[1.0, 0.0],
                100.0,
                &[],
                &o.clone().with_method(OdeMethod::Dop853)
            ),
            Err(OdeError::TooManySteps { .. })
        ));
    }
}

mod scenarios {
    use flexspace::io::{parse_orbit_scenario, IoError};
    use flexspace::orbit::{eq_4_26_forcing, ForcedOscillator};

    fn read(name: &str) -> String {
        std::fs::read_to_string(format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
    }

    /// The shipped eq 4.26 scenario against the closed form at every output.
    #[test]
    fn eq_4_26_scenario_matches_the_closed_form() {
        let sc = parse_orbit_scenario(&read("eq4_26.toml"), "scenario").unwrap();
        let sim = sc.run(&mut |_, _| {}).unwrap();
        let exact = ForcedOscillator::new(3.0, &eq_4_26_forcing(1.8, 0.1, 10.0), 0.0, 0.0).unwrap();
        let th = sim.column(0);
        let err = sim
            .tau
            .iter()
            .zip(&th)
            .map(|(t, y)| (y - exact.theta(*t)).abs())
            .fold(0.0, f64::max);
        assert!(err < 5e-12, "{err:e}");
        assert_eq!(sim.tau.len(), 2001);
        assert!((sim.omega_c.unwrap() - 7.2921e-5).abs() < 1e-8);
    }

    #[test]
    fn every_shipped_scenario_runs() {
        let dir = format!("{}/scenarios", env!("CARGO_MANIFEST_DIR"));
        let mut n = 0;
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                let sc = parse_orbit_scenario(&std::fs::read_to_string(&p).unwrap(), "scenario")
                    .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                let sim = sc.run(&mut |_, _| {}).unwrap();
                assert!(sim.states.iter().all(|v| v.is_finite()));
                n += 1;
            }
        }
        assert!(n >= 2);
    }

    /// Rescaling the solar forcing to another orbit multiplies the (linear) pitch response by
    /// (ω_ref/ω_c)², and the annual drift leaves the first orbit nearly unchanged.
    #[test]
    fn altitude_rescaling_and_annual_drift() {
        let geo = parse_orbit_scenario(&read("fig4_12_dumbbell.toml"), "scenario").unwrap();
        let leo = parse_orbit_scenario(&read("fig4_16_dumbbell.toml"), "scenario").unwrap();
        let (g, l) = (
            geo.run(&mut |_, _| {}).unwrap(),
            leo.run(&mut |_, _| {}).unwrap(),
        );
        let r2 = (flexspace::solar::orbit_rate(35_786e3).unwrap()
            / flexspace::solar::orbit_rate(463e3).unwrap())
        .powi(2);
        let ratio = l.max_abs(0) / g.max_abs(0);
        assert!((ratio / r2 - 1.0).abs() < 0.02, "ratio {ratio} vs r^2 {r2}");
        let drift = parse_orbit_scenario(&read("fig4_14_dumbbell.toml"), "scenario").unwrap();
        assert!(drift.sun.annual_drift);
        let d = drift.run(&mut |_, _| {}).unwrap();
        // same first orbit to within the drift's 1 deg of incidence
        let n = 200;
        let diff = (0..n)
            .map(|i| (d.column(0)[i] - g.column(0)[i]).abs())
            .fold(0.0, f64::max);
        assert!(diff < 0.05 * g.max_abs(0), "{diff}");
    }

    /// `Scenario::without_solar`: on the beam along the local vertical the pitch is driven by the
    /// solar torque alone (eq 4.24), so without it θ stays exactly zero; the modes still move.
    /// On Fig. 4.15's run the solar forcing changes the pitch, and the same run is otherwise kept.
    #[test]
    fn without_solar_removes_the_forcing_and_nothing_else() {
        let sc = parse_orbit_scenario(&read("fig4_11_local_vertical.toml"), "scenario").unwrap();
        let (with, without) = (
            sc.run(&mut |_, _| {}).unwrap(),
            sc.without_solar().run(&mut |_, _| {}).unwrap(),
        );
        assert!(with.max_abs(0) > 1e-4);
        assert_eq!(without.max_abs(0), 0.0);
        assert!(without.max_abs(2) > 0.09, "eps1 keeps its free oscillation");
        let f15 = parse_orbit_scenario(&read("fig4_15_dumbbell.toml"), "scenario").unwrap();
        let (a, b) = (
            f15.run(&mut |_, _| {}).unwrap(),
            f15.without_solar().run(&mut |_, _| {}).unwrap(),
        );
        assert_eq!(a.tau, b.tau);
        assert!(a.max_abs(0) != b.max_abs(0));
        assert!((a.max_abs(0) / b.max_abs(0) - 1.0).abs() < 0.1);
    }

    #[test]
    fn errors_name_the_field() {
        let base = "[model]\nkind = \"local_vertical\"\nomega1 = 10.0\n[run]\norbits = 1\n";
        let cases = [
            (format!("{base}[extra]\nx = 1\n"), "unknown field `extra`"),
            (
                base.replace("omega1 = 10.0", "omega1 = 10.0\nomega3 = 1.0"),
                "unknown field `omega3`",
            ),
            (base.replace("orbits = 1", "orbits = -1"), "run.orbits"),
            (
                base.replace("orbits = 1", "orbits = 1\nrtol = 0.0"),
                "run.rtol",
            ),
            (
                format!("{base}[initial]\neps = [2.0, 0.0]\n"),
                "initial.eps[0]",
            ),
            (
                base.replace("omega1 = 10.0", "omega1 = 0.0"),
                "model.omega1",
            ),
            (
                base.replace("local_vertical", "dumbell"),
                "unknown variant `dumbell`",
            ),
            (
                base.replace("orbits = 1", "orbits = 1\nmethod = \"rk4\""),
                "run.step",
            ),
            (
                base.replace("[run]\norbits = 1\n", ""),
                "missing field `run`",
            ),
            (
                format!("{base}[orbit]\naltitude_km = -5.0\n"),
                "orbit.altitude_km",
            ),
        ];
        for (text, needle) in cases {
            match parse_orbit_scenario(&text, "scenario") {
                Err(e @ (IoError::Parse { .. } | IoError::Orbit { .. })) => {
                    let m = e.to_string();
                    assert!(m.contains(needle), "'{needle}' not in '{m}'");
                    assert!(!m.contains('\n'), "not one line: {m}");
                }
                other => panic!("{needle}: {other:?}"),
            }
        }
    }
}

mod dumbbell {
    use faer::c64;
    use faer::linalg::solvers::Solve;
    use faer::Mat;
    use flexspace::ode::{integrate, integrate_events, Event, OdeMethod, OdeOptions};
    use flexspace::orbit::{free_free_hinge_slopes, DumbbellBeam};
    use proptest::prelude::*;

    use crate::common::cases;

    fn model(k: f64, c: f64, c1: f64, w1: f64) -> DumbbellBeam {
        DumbbellBeam {
            hinge_stiffness: k,
            hinge_damping: c,
            inertia_ratio: c1,
            beam_inertia: 1.0 / 12.0,
            slopes: free_free_hinge_slopes().unwrap(),
            omega: [w1, 2.757 * w1],
            pitch_coefficient: 0.0,
            modal_coefficients: [0.0, 0.0],
            sun: (1.0, 0.0),
            large_amplitude: false,
        }
    }

    proptest! {
        #![proptest_config(cases(24))]
        /// Unforced, the model is linear and time-invariant: the integrated free response
        /// equals the matrix exponential by eigen-decomposition (faer), an independent route.
        #[test]
        fn free_response_equals_the_matrix_exponential(k in 6.5f64..20.0, c in 0.0f64..2.0, c1 in 0.1f64..0.5, w1 in 5.0f64..20.0, seed in any::<u64>()) {
            let m = model(k, c, c1, w1);
            let a = m.unforced_matrix();
            let am = Mat::<f64>::from_fn(8, 8, |i, j| a[i][j]);
            let eig = am.eigen().unwrap();
            let v = eig.U().to_owned();
            let lam: Vec<c64> = (0..8).map(|i| eig.S()[i]).collect();
            let g = crate::common::gaussian(8, 1, seed);
            let x0: Vec<f64> = (0..8).map(|i| 1e-3 * g[(i, 0)]).collect();
            let x0c = Mat::<c64>::from_fn(8, 1, |i, _| c64::new(x0[i], 0.0));
            let coef = v.partial_piv_lu().solve(x0c);
            let t = 7.5;
            let mut sys = m;
            let out = integrate(&mut sys, 0.0, &x0, t, &[t], &OdeOptions::tolerances(1e-12, 1e-16).with_method(OdeMethod::Dop853)).unwrap();
            let scale = x0.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..8 {
                let mut z = c64::new(0.0, 0.0);
                for p in 0..8 {
                    z += v[(i, p)] * (lam[p] * t).exp() * coef[(p, 0)];
                }
                prop_assert!((out.y[i] - z.re).abs() < 1e-8 * scale * (1.0 + w1 * w1), "component {i}: {} vs {}", out.y[i], z.re);
            }
        }
    }

    /// The large-amplitude form agrees with eqs 4.28–4.30 to second order: from initial states
    /// of size a, the largest difference over 5 orbits scales as a² (a = 10⁻³ against 10⁻⁴:
    /// a ratio near 100; first-order agreement would give 10, a missing nonlinearity 0).
    #[test]
    fn large_amplitude_form_agrees_with_the_linear_one_to_second_order() {
        let lin = {
            let mut m = model(10.0, 1.0, 0.5, 10.0);
            m.pitch_coefficient = 3.6;
            m.modal_coefficients = [3.001e-2, 1.563e-4];
            m
        };
        let mut big = lin;
        big.large_amplitude = true;
        let t = 5.0 * std::f64::consts::TAU;
        let grid: Vec<f64> = (1..=500).map(|k| t * k as f64 / 500.0).collect();
        let diff = |a: f64| {
            let y0 = [a, -0.5 * a, 0.7 * a, 0.2 * a, a, 0.0, -a, 0.3 * a];
            let opts = OdeOptions::tolerances(1e-12, 1e-18);
            let (mut l, mut b) = (lin, big);
            let p = integrate(
                &mut l,
                0.0,
                &y0,
                t,
                &grid,
                &opts.clone().with_method(OdeMethod::Dop853),
            )
            .unwrap();
            let q = integrate(
                &mut b,
                0.0,
                &y0,
                t,
                &grid,
                &opts.clone().with_method(OdeMethod::Dop853),
            )
            .unwrap();
            p.y.iter()
                .zip(&q.y)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let (d3, d4) = (diff(1e-3), diff(1e-4));
        assert!(d4 > 0.0, "the nonlinear terms must act");
        let ratio = d3 / d4;
        assert!(
            (50.0..200.0).contains(&ratio),
            "d(1e-3) = {d3:e}, d(1e-4) = {d4:e}, ratio {ratio}"
        );
    }

    proptest! {
        #![proptest_config(cases(64))]
        /// The large-amplitude modal stiffness against vectors: for a transverse deflection ε t of
        /// a beam pitched by θ (t = (−sin θ, cos θ) with the local vertical r̂ = (0, 1)), the
        /// tidal acceleration 3 (r̂·ρ) r̂ − ρ plus the centrifugal Ω² ρ of the beam frame turning
        /// at Ω = 1 + θ′, projected on t, is what the modal equation adds to −ω²ε.
        #[test]
        fn large_amplitude_modal_softening_is_tide_plus_centrifugal(th in -1.5f64..1.5, dth in -2.0f64..2.0, e in -0.01f64..0.01) {
            use flexspace::ode::OdeSystem;
            let mut m = model(0.0, 0.0, 0.5, 10.0);
            m.large_amplitude = true;
            let y = [th, dth, 0.0, 0.0, e, 0.0, 0.0, 0.0];
            let mut dy = [0.0; 8];
            m.rhs(0.0, &y, &mut dy);
            let t = [-th.sin(), th.cos()];
            let rho = [e * t[0], e * t[1]];
            let rr = rho[1]; // r̂·ρ
            let tide = [-rho[0], 3.0 * rr - rho[1]];
            let omega = 1.0 + dth;
            let acc = [tide[0] + omega * omega * rho[0], tide[1] + omega * omega * rho[1]];
            let along_t = acc[0] * t[0] + acc[1] * t[1];
            let want = -m.omega[0].powi(2) * e + along_t;
            prop_assert!((dy[5] - want).abs() <= 1e-12 * (1.0 + want.abs()), "{} vs {}", dy[5], want);
        }
    }

    /// With the hinge free (k̄ = c̄ = 0) the dumbbell is an exact pendulum in the gravity-gradient
    /// field, 2α″ = −3 sin 2α: its energy α′²/2 − (3/4) cos 2α is conserved and its period is
    /// 4 K(sin α₀)/√3 (K by the arithmetic–geometric mean), at a 57° swing where the linear
    /// period 2π/√3 is 18 % short.
    #[test]
    fn a_free_dumbbell_swings_as_the_exact_pendulum() {
        let mut m = model(0.0, 0.0, 0.5, 10.0);
        m.large_amplitude = true;
        let a0 = 1.0f64;
        let y0 = [0.0, 0.0, a0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let t = 20.0;
        let grid: Vec<f64> = (1..=4000).map(|k| t * k as f64 / 4000.0).collect();
        // the maxima of α: α′ falling through zero, located on the dense output
        let mut falling = |_t: f64, y: &[f64]| y[3];
        let mut ev = [Event {
            g: &mut falling,
            direction: -1.0,
            terminal: false,
        }];
        let (out, hits) = integrate_events(
            &mut m,
            0.0,
            &y0,
            t,
            &grid,
            &OdeOptions::tolerances(1e-12, 1e-15).with_method(OdeMethod::Dop853),
            &mut ev,
            &mut |_| {},
        )
        .unwrap();
        let (al, dal) = (out.component(2), out.component(3));
        let e0 = -0.75 * (2.0 * a0).cos();
        for (a, da) in al.iter().zip(&dal) {
            let e = 0.5 * da * da - 0.75 * (2.0 * a).cos();
            assert!((e - e0).abs() < 1e-9, "energy {e} vs {e0}");
        }
        // period from the first two maxima after the start
        let peaks: Vec<f64> = hits.iter().map(|h| h.t).collect();
        assert!(peaks.len() >= 2, "{peaks:?}");
        let period = peaks[1] - peaks[0];
        let k = a0.sin();
        let (mut x, mut y) = (1.0f64, (1.0 - k * k).sqrt());
        for _ in 0..30 {
            (x, y) = (0.5 * (x + y), (x * y).sqrt());
        }
        let exact = 4.0 * (std::f64::consts::PI / (2.0 * x)) / 3f64.sqrt();
        assert!(
            (period - exact).abs() < 1e-5 * exact,
            "period {period} vs {exact}"
        );
        assert!(exact > 1.15 * std::f64::consts::TAU / 3f64.sqrt());
    }

    /// The second mode is reached only through the hinge: with C₂ = 0 it stays at rest, with the
    /// free-free slope it moves.
    #[test]
    fn second_mode_is_excited_through_the_dumbbell() {
        let mut m = model(10.0, 1.0, 0.5, 10.0);
        m.pitch_coefficient = 3.6;
        m.modal_coefficients = [3.001e-2, 1.563e-4];
        let y0 = [0.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0];
        let t = 20.0 * std::f64::consts::TAU;
        let mut coupled = m;
        let a = integrate(
            &mut coupled,
            0.0,
            &y0,
            t,
            &[],
            &OdeOptions::default().with_method(OdeMethod::Dop853),
        )
        .unwrap();
        let mut cut = m;
        cut.slopes[1] = 0.0;
        let b = integrate(
            &mut cut,
            0.0,
            &y0,
            t,
            &[],
            &OdeOptions::default().with_method(OdeMethod::Dop853),
        )
        .unwrap();
        let max_e2 = |tr: &flexspace::ode::OdeOutcome| {
            tr.component(6).iter().fold(0.0f64, |s, v| s.max(v.abs()))
        };
        assert!(max_e2(&a) > 1e-7, "{}", max_e2(&a));
        assert_eq!(max_e2(&b), 0.0);
        // mode 1 is symmetric: no slope at the centre
        assert!(free_free_hinge_slopes().unwrap()[0].abs() < 1e-12);
    }
}

/// Event location on the dense output (`ode::integrate_events`): zeros of closed-form
/// solutions, directions, terminal stops, the evaluation cost.
mod events {
    use flexspace::ode::{
        integrate, integrate_events, Event, EventHit, FnSystem, OdeError, OdeMethod, OdeOptions,
        OdeOutcome,
    };
    use proptest::prelude::*;

    use crate::common::cases;

    fn oscillator(w: f64) -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
        FnSystem {
            dim: 2,
            f: move |_t: f64, y: &[f64], dy: &mut [f64]| {
                dy[0] = y[1];
                dy[1] = -w * w * y[0];
            },
        }
    }

    proptest! {
        #![proptest_config(cases(64))]
        /// y = sin(w t + p): every zero of y (both directions) and of y' found, in order, within
        /// 1e-9 of the exact times, by both adaptive methods.
        #[test]
        fn zeros_of_a_harmonic_oscillator(w in 0.3_f64..20.0, p in 0.1_f64..3.0, dop853 in any::<bool>()) {
            let method = if dop853 { OdeMethod::Dop853 } else { OdeMethod::Dopri5 };
            let t_end = 10.0 * std::f64::consts::PI / w;
            let mut sys = oscillator(w);
            let mut g0 = |_t: f64, y: &[f64]| y[0];
            let mut g1 = |_t: f64, y: &[f64]| y[1];
            let mut ev = [
                Event { g: &mut g0, direction: 0.0, terminal: false },
                Event { g: &mut g1, direction: 0.0, terminal: false },
            ];
            let (_, hits) = integrate_events(&mut sys, 0.0, &[p.sin(), w * p.cos()], t_end, &[],
                &OdeOptions::tolerances(1e-12, 1e-14).with_method(method), &mut ev, &mut |_| {}).unwrap();
            // exact zeros of sin(w t + p) are (k pi - p)/w, of cos at ((k + 1/2) pi - p)/w
            let mut want: Vec<(usize, f64)> = Vec::new();
            for k in 1..12 {
                let a = (k as f64 * std::f64::consts::PI - p) / w;
                let b = ((k as f64 - 0.5) * std::f64::consts::PI - p) / w;
                if a > 0.0 && a <= t_end { want.push((0, a)); }
                if b > 0.0 && b <= t_end { want.push((1, b)); }
            }
            want.sort_by(|x, y| x.1.total_cmp(&y.1));
            prop_assert_eq!(hits.len(), want.len(), "{:?}", hits.iter().map(|h| h.t).collect::<Vec<_>>());
            for (h, (e, t)) in hits.iter().zip(&want) {
                prop_assert_eq!(h.event, *e);
                prop_assert!((h.t - t).abs() < 1e-9 * (1.0 + t), "{} vs {}", h.t, t);
                // the state at the event is on the zero
                prop_assert!(h.y[*e].abs() < 1e-8 * w.max(1.0));
            }
        }
    }

    /// y = sin(w t) (y(0) = 0, y′(0) = w) up to `t_end` with the single event `g`.
    #[allow(clippy::too_many_arguments)]
    fn sine_with_event(
        w: f64,
        method: OdeMethod,
        t_end: f64,
        t_eval: &[f64],
        opts: &OdeOptions,
        g: &mut dyn FnMut(f64, &[f64]) -> f64,
        direction: f64,
        terminal: bool,
    ) -> Result<(OdeOutcome, Vec<EventHit>), OdeError> {
        let mut sys = oscillator(w);
        let mut ev = [Event {
            g,
            direction,
            terminal,
        }];
        integrate_events(
            &mut sys,
            0.0,
            &[0.0, w],
            t_end,
            t_eval,
            &opts.clone().with_method(method),
            &mut ev,
            &mut |_| {},
        )
    }

    /// Directions filter crossings; a terminal event ends the trajectory at the event, outputs
    /// after it are not produced, and the path up to it equals the run without events.
    #[test]
    fn directions_and_terminal_events() {
        let w = 2.0;
        let t_end = 20.0;
        let grid: Vec<f64> = (0..=200).map(|i| i as f64 * 0.1).collect();
        let opts = OdeOptions::tolerances(1e-11, 1e-13);
        let mut rising = |_t: f64, y: &[f64]| y[0];
        let (_, hits) = sine_with_event(
            w,
            OdeMethod::Dop853,
            t_end,
            &grid,
            &opts,
            &mut rising,
            1.0,
            false,
        )
        .unwrap();
        // sin(2t) rises through 0 at t = k pi (k >= 1)
        assert_eq!(hits.len(), 6);
        for (k, h) in hits.iter().enumerate() {
            assert!((h.t - (k + 1) as f64 * std::f64::consts::PI).abs() < 1e-9);
        }
        // terminal: stop where y reaches 0.5 on the way down (sin 2t = 0.5, falling: 2t = 5 pi/6)
        let mut half = |_t: f64, y: &[f64]| y[0] - 0.5;
        let (tr, hits) = sine_with_event(
            w,
            OdeMethod::Dop853,
            t_end,
            &grid,
            &opts,
            &mut half,
            -1.0,
            true,
        )
        .unwrap();
        let te = 5.0 * std::f64::consts::PI / 12.0;
        assert_eq!(hits.len(), 1);
        assert!((hits[0].t - te).abs() < 1e-10, "{}", hits[0].t);
        assert!(tr.t.iter().all(|&t| t <= hits[0].t));
        assert_eq!(tr.t.len(), grid.iter().filter(|&&t| t <= hits[0].t).count());
        let mut sys = oscillator(w);
        let plain = integrate(
            &mut sys,
            0.0,
            &[0.0, w],
            t_end,
            &grid,
            &opts.clone().with_method(OdeMethod::Dop853),
        )
        .unwrap();
        for i in 0..tr.t.len() {
            assert_eq!(tr.state(i), plain.state(i));
        }
        // with no output grid the event state is the last output
        let (tr, hits) = sine_with_event(
            w,
            OdeMethod::Dopri5,
            t_end,
            &[],
            &opts,
            &mut half,
            -1.0,
            true,
        )
        .unwrap();
        assert_eq!(*tr.t.last().unwrap(), hits[0].t);
        assert!((tr.state(tr.t.len() - 1)[0] - 0.5).abs() < 1e-9);
        // a start exactly on the zero is not a crossing; a NaN event value is an error
        let mut g = |_t: f64, y: &[f64]| y[0];
        let (_, hits) =
            sine_with_event(w, OdeMethod::Dop853, 1.0, &[], &opts, &mut g, 0.0, false).unwrap();
        assert!(hits.is_empty(), "{hits:?}");
        let mut g = |t: f64, _y: &[f64]| if t > 0.5 { f64::NAN } else { 1.0 };
        assert!(
            sine_with_event(w, OdeMethod::Dop853, 1.0, &[], &opts, &mut g, 0.0, false).is_err()
        );
    }

    /// Event location costs DOP853 three evaluations per step with a crossing (the dense
    /// output), nothing for Dopri5, and nothing in steps without one.
    #[test]
    fn event_cost_in_evaluations() {
        let w = 3.0;
        let opts = OdeOptions::tolerances(1e-10, 1e-12);
        for (method, extra) in [(OdeMethod::Dop853, 3), (OdeMethod::Dopri5, 0)] {
            let mut sys = oscillator(w);
            let plain = integrate(
                &mut sys,
                0.0,
                &[0.0, w],
                30.0,
                &[],
                &opts.clone().with_method(method),
            )
            .unwrap();
            let mut g = |_t: f64, y: &[f64]| y[0];
            let (tr, hits) =
                sine_with_event(w, method, 30.0, &[], &opts, &mut g, 0.0, false).unwrap();
            assert_eq!(tr.stats.steps, plain.stats.steps);
            assert_eq!(
                tr.stats.rhs_evaluations,
                plain.stats.rhs_evaluations + extra * hits.len(),
                "{method:?}"
            );
        }
    }
}
