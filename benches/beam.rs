//! Free-free beam kernels: the first 1000 roots, and 1001-point shape curves (φ, φ′, φ″) of
//! modes 1, 10 and 100 — the inner loops of the solar-pressure quadratures (Ch. IV).
//!
//! `cargo bench --bench beam`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexspace::beam::{free_free_root, FreeFreeMode};

fn beam(c: &mut Criterion) {
    let mut g = c.benchmark_group("beam");
    g.bench_function("roots_1_to_1000", |b| {
        b.iter(|| (1..=1000).map(|n| free_free_root(n).unwrap()).sum::<f64>())
    });
    for n in [1usize, 10, 100] {
        let m = FreeFreeMode::elastic(n).unwrap();
        g.bench_with_input(BenchmarkId::new("shape_1001_points", n), &m, |b, m| {
            b.iter(|| {
                (0..=1000)
                    .map(|k| m.shape(k as f64 / 1000.0).unwrap().phi)
                    .sum::<f64>()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, beam);
criterion_main!(benches);
