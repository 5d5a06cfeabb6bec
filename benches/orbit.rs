//! The orbit integrators on the report's problems: eq 4.26 over 20 orbits (the SciPy
//! side-by-side of `benches/peers/orbit_peers.py`: DOP853, rtol 1e-10, atol 1e-12, outputs at
//! every step and on 2001 points; Dopri5 and RK4 beside), eq 4.24 and the dumbbell model
//! (eqs 4.28–4.30, assumed hinge) over 30 orbits.
//! Before the timings, one line per case gives evaluations, steps and the maximum error
//! against the closed form.
//!
//! `cargo bench --bench orbit`.

use criterion::{criterion_group, criterion_main, Criterion};
use flexspace::ode::{integrate, OdeMethod, OdeOptions};
use flexspace::orbit::{eq_4_26_forcing, Eq426, ForcedOscillator, LocalVerticalBeam};

fn run(method: OdeMethod, t_eval: &[f64], opts: &OdeOptions) -> flexspace::ode::OdeOutcome {
    let mut s = Eq426 {
        amplitude: 0.18,
        omega1: 10.0,
    };
    integrate(
        &mut s,
        0.0,
        &[0.0, 0.0],
        40.0 * std::f64::consts::PI,
        t_eval,
        &opts.clone().with_method(method),
    )
    .unwrap()
}

fn orbit(c: &mut Criterion) {
    let t_end = 40.0 * std::f64::consts::PI;
    let grid: Vec<f64> = (0..2001).map(|i| t_end * i as f64 / 2000.0).collect();
    let exact = ForcedOscillator::new(3.0, &eq_4_26_forcing(1.8, 0.1, 10.0), 0.0, 0.0).unwrap();
    let tight = OdeOptions::tolerances(1e-10, 1e-12);
    let rk4 = OdeOptions::fixed_step(2e-3);
    let cases: [(&str, OdeMethod, &[f64], &OdeOptions); 5] = [
        (
            "eq4_26_20_orbits_dop853_every_step",
            OdeMethod::Dop853,
            &[],
            &tight,
        ),
        (
            "eq4_26_20_orbits_dop853_2001_points",
            OdeMethod::Dop853,
            &grid,
            &tight,
        ),
        (
            "eq4_26_20_orbits_dopri5_every_step",
            OdeMethod::Dopri5,
            &[],
            &tight,
        ),
        (
            "eq4_26_20_orbits_rk4_h2e-3_2001_points",
            OdeMethod::Rk4,
            &grid,
            &rk4,
        ),
        (
            "eq4_26_20_orbits_dop853_rtol1e-6",
            OdeMethod::Dop853,
            &[],
            &OdeOptions::tolerances(1e-6, 1e-9),
        ),
    ];
    for (name, m, te, o) in &cases {
        let out = run(*m, te, o);
        let err = out
            .t
            .iter()
            .enumerate()
            .map(|(i, &t)| (out.state(i)[0] - exact.theta(t)).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{name}: {} evaluations, {} steps ({} rejected), max error {err:.2e}",
            out.stats.rhs_evaluations, out.stats.steps, out.stats.rejected
        );
    }
    let mut g = c.benchmark_group("orbit");
    for (name, m, te, o) in cases {
        g.bench_function(name, |b| b.iter(|| run(m, te, o)));
    }
    let beam = LocalVerticalBeam::report(10.0);
    let y0 = [0.0, 0.0, 0.1, 0.0, 0.0, 0.0];
    g.bench_function("eq4_24_30_orbits_dop853", |b| {
        b.iter(|| {
            let mut s = beam;
            integrate(
                &mut s,
                0.0,
                &y0,
                60.0 * std::f64::consts::PI,
                &[],
                &tight.clone().with_method(OdeMethod::Dop853),
            )
            .unwrap()
        })
    });
    let db = flexspace::report::chapter4_orbit::assumed_dumbbell(10.0).unwrap();
    // Fig. 4.15's large-amplitude form from eps1(0) = eps2(0) = 0.005
    let mut big = db;
    big.large_amplitude = true;
    for (name, model, y0) in [
        (
            "eq4_28_30_dumbbell_30_orbits_dop853",
            db,
            [0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0],
        ),
        (
            "eq4_28_30_large_amplitude_30_orbits_dop853",
            big,
            [0.0, 0.0, 0.0, 0.0, 0.005, 0.0, 0.005, 0.0],
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut s = model;
                let t_end = 60.0 * std::f64::consts::PI;
                integrate(
                    &mut s,
                    0.0,
                    &y0,
                    t_end,
                    &[],
                    &tight.clone().with_method(OdeMethod::Dop853),
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, orbit);
criterion_main!(benches);
