//! Characteristic polynomials by the three routes, n = 10 … 200 (Leverrier is O(n⁴), the
//! others O(n³): the growth shows in the report).
//!
//! `cargo bench --bench linalg`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexspace::linalg::{charpoly, CharpolyMethod};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn charpolys(c: &mut Criterion) {
    let mut g = c.benchmark_group("charpoly");
    g.sample_size(10);
    for n in [10usize, 25, 50, 100, 200] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let a = faer::Mat::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        for (name, m) in [
            ("leverrier", CharpolyMethod::Leverrier),
            ("hessenberg", CharpolyMethod::Hessenberg),
            ("eig", CharpolyMethod::Eig),
        ] {
            g.bench_with_input(BenchmarkId::new(name, n), &a, |b, a| {
                b.iter(|| charpoly(a.as_ref(), m).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, charpolys);
criterion_main!(benches);
