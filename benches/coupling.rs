//! Coupling coefficients (eqs 6.12–6.13) as matrix products: H and L for the Hoop/Column size
//! (112 points × 34 modes) and a large model (10⁵ points × 100 modes), and the report's
//! point-by-point loop for H at the small size as the baseline.
//!
//! `cargo bench --bench coupling`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexspace::coupling::{
    first_moment_coefficients, modal_coupling_coefficients, MassPoints, ModeShapes,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn model(k: usize, nm: usize) -> (MassPoints, ModeShapes) {
    let mut rng = ChaCha8Rng::seed_from_u64(k as u64 * 31 + nm as u64);
    let coords = (0..k)
        .map(|_| {
            [
                rng.random::<f64>() * 60.0,
                rng.random::<f64>() * 60.0,
                rng.random::<f64>() * 120.0,
            ]
        })
        .collect();
    let masses = (0..k).map(|_| 1.0 + rng.random::<f64>()).collect();
    let phi = faer::Mat::<f64>::from_fn(3 * k, nm, |_, _| rng.random::<f64>() - 0.5);
    (
        MassPoints::new(coords, masses).unwrap(),
        ModeShapes::new(phi, k).unwrap(),
    )
}

fn coupling(c: &mut Criterion) {
    let mut g = c.benchmark_group("coupling");
    g.sample_size(10);
    for (k, nm) in [(112usize, 34usize), (100_000, 100)] {
        let (p, m) = model(k, nm);
        let id = format!("{k}x{nm}");
        g.bench_with_input(BenchmarkId::new("H", &id), &k, |b, _| {
            b.iter(|| first_moment_coefficients(&p, &m).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("L", &id), &k, |b, _| {
            b.iter(|| modal_coupling_coefficients(&p, &m).unwrap())
        });
        if k <= 1000 {
            g.bench_with_input(BenchmarkId::new("L_point_loops", &id), &k, |b, _| {
                b.iter(|| {
                    let mut out = vec![0.0; 9 * nm * nm];
                    for mm in 0..nm {
                        for n in 0..nm {
                            for a in 0..3 {
                                for bb in 0..3 {
                                    let mut s = 0.0;
                                    for i in 0..k {
                                        s += m.phi[(3 * i + a, mm)]
                                            * m.phi[(3 * i + bb, n)]
                                            * p.masses[i];
                                    }
                                    out[((mm * nm + n) * 3 + a) * 3 + bb] = s;
                                }
                            }
                        }
                    }
                    out
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, coupling);
criterion_main!(benches);
