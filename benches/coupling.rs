//! Coupling coefficients (eqs 6.12–6.13) as matrix products: H and L for the Hoop/Column size
//! (112 points × 34 modes) and a large model (10⁵ points × 100 modes), and the report's
//! point-by-point loop for H at the small size as the baseline; the NASTRAN punch reader and
//! writer; the frequency-cluster controllability test against the staircase.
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

/// The NASTRAN punch writer and reader (the path a user's mode shapes take in), and the
/// frequency-cluster controllability test against the staircase on the same modal pair.
fn modal_files(c: &mut Criterion) {
    use flexspace::control::{
        modal_controllability, second_order_controllability, ControllabilityOptions,
        ModalControllabilityOptions,
    };
    use flexspace::io::modal::{parse_modal_punch, ModalReadOptions};
    use flexspace::model::ModalData;
    let mut g = c.benchmark_group("modal_files");
    g.sample_size(10);
    for (k, nm) in [(112usize, 34usize), (10_000, 100)] {
        let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
        let phi = faer::Mat::<f64>::from_fn(6 * k, nm, |_, _| rng.random::<f64>() - 0.5);
        let w: Vec<f64> = (0..nm).map(|i| i as f64).collect();
        let d = ModalData::new((1..=k as u32).collect(), phi, w, vec![1.0; nm]).unwrap();
        let p = flexspace::io::modal::modal_data_to_punch(&d, "BENCH");
        let text = flexspace::io::write_punch(&p).unwrap();
        let id = format!("{k}x{nm}");
        g.throughput(criterion::Throughput::Bytes(text.len() as u64));
        g.bench_with_input(BenchmarkId::new("write_punch", &id), &k, |b, _| {
            b.iter(|| flexspace::io::write_punch(&p).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("read_punch", &id), &k, |b, _| {
            b.iter(|| parse_modal_punch(&text, "bench", &ModalReadOptions::default()).unwrap())
        });
    }
    g.throughput(criterion::Throughput::Elements(1));
    for nm in [34usize, 200, 800] {
        let mut rng = ChaCha8Rng::seed_from_u64(nm as u64);
        let b = faer::Mat::<f64>::from_fn(nm, 8, |_, _| rng.random::<f64>() - 0.5);
        let w: Vec<f64> = (0..nm)
            .map(|i| if i < 6 { 0.0 } else { i as f64 })
            .collect();
        let a = faer::Mat::<f64>::from_fn(nm, nm, |i, j| if i == j { -w[i] * w[i] } else { 0.0 });
        g.bench_with_input(BenchmarkId::new("modal_clusters", nm), &nm, |bch, _| {
            bch.iter(|| {
                modal_controllability(&w, b.as_ref(), &ModalControllabilityOptions::default())
                    .unwrap()
            })
        });
        g.bench_with_input(BenchmarkId::new("staircase_reduced", nm), &nm, |bch, _| {
            bch.iter(|| {
                second_order_controllability(
                    a.as_ref(),
                    None,
                    b.as_ref(),
                    &ControllabilityOptions::default(),
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, coupling, modal_files);
criterion_main!(benches);
