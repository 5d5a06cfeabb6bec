//! The quick subset tracked from commit to commit (`benches/track.sh`): one kernel of each
//! family at a size that takes milliseconds, beside the reference kernel every figure is
//! divided by — a fixed 256 × 256 faer matrix product on one thread — so that the machine's
//! speed cancels out of the tracked ratios.
//!
//! `cargo bench --bench track` (the script adds the baseline and the short measurement times).

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Par;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn gaussian(r: usize, c: usize, seed: u64) -> faer::Mat<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    faer::Mat::<f64>::from_fn(r, c, |_, _| {
        let u: f64 = rng.random::<f64>().max(1e-300);
        let v: f64 = rng.random();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    })
}

/// The Matrix Market text of an n × n pattern with 5 random columns a row, row by row.
fn pattern_text(n: usize, seed: u64) -> String {
    use std::fmt::Write as _;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = format!(
        "%%MatrixMarket matrix coordinate real general\n{n} {n} {}\n",
        5 * n
    );
    for i in 1..=n {
        for _ in 0..5 {
            let _ = writeln!(s, "{i} {} 1", rng.random_range(1..=n));
        }
    }
    s
}

fn tracked(c: &mut Criterion) {
    let mut g = c.benchmark_group("track");
    g.sample_size(10);
    let (x, y) = (gaussian(256, 256, 1), gaussian(256, 256, 2));
    let mut z = faer::Mat::<f64>::zeros(256, 256);
    g.bench_function("reference_matmul_256", |b| {
        b.iter(|| {
            faer::linalg::matmul::matmul(
                z.as_mut(),
                faer::Accum::Replace,
                x.as_ref(),
                y.as_ref(),
                1.0,
                Par::Seq,
            )
        })
    });
    let text = pattern_text(100_000, 3);
    g.bench_function("mtx_pattern_read_1e5", |b| {
        b.iter(|| flexspace::io::parse_matrix_market_pattern(text.as_bytes(), "t", 0.0).unwrap())
    });
    let p = flexspace::io::parse_matrix_market_pattern(text.as_bytes(), "t", 0.0)
        .unwrap()
        .pattern;
    g.bench_function("scc_1e5", |b| {
        b.iter(|| flexspace::structure::strongly_connected_components(&p, &Default::default()))
    });
    g.bench_function("term_rank_1e5", |b| {
        b.iter(|| flexspace::structure::maximum_matching(&p, &Default::default()).size)
    });
    let a = gaussian(100, 100, 4);
    let a3 = gaussian(300, 300, 8);
    g.bench_function("charpoly_hessenberg_300", |b| {
        let m = flexspace::linalg::CharpolyMethod::Hessenberg;
        b.iter(|| flexspace::linalg::charpoly(a3.as_ref(), &m.into()).unwrap())
    });
    let nrm = a.norm_l2();
    let stable =
        faer::Mat::<f64>::from_fn(100, 100, |i, j| a[(i, j)] - if i == j { nrm } else { 0.0 });
    let q = faer::Mat::<f64>::identity(100, 100);
    g.bench_function("lyapunov_100", |b| {
        b.iter(|| flexspace::linalg::lyapunov(stable.as_ref(), q.as_ref()).unwrap())
    });
    let bm = gaussian(100, 10, 5);
    let r = faer::Mat::<f64>::identity(10, 10);
    g.bench_function("care_sign_100", |b| {
        b.iter(|| {
            flexspace::control::care(
                a.as_ref(),
                bm.as_ref(),
                q.as_ref(),
                r.as_ref(),
                None,
                &Default::default(),
            )
            .unwrap()
        })
    });
    let b1 = gaussian(200, 1, 6);
    let a2 = gaussian(200, 200, 7);
    let bare = flexspace::control::ControllabilityOptions::staircase_only();
    g.bench_function("staircase_200", |b| {
        b.iter(|| flexspace::control::controllability(a2.as_ref(), b1.as_ref(), &bare).unwrap())
    });
    let lattice = flexspace::fe::lattice_model(3, 3, 19, 1.0, flexspace::fe::LATTICE_SECTION)
        .assemble()
        .unwrap();
    let mut fo = flexspace::fe::eigen::ModeOptions::default();
    fo.dense_below = 0;
    g.bench_function("fe_modes_1026", |b| {
        b.iter(|| flexspace::fe::eigen::lowest_modes(&lattice.k, &lattice.m, 34, &fo).unwrap())
    });
    g.finish();
}

criterion_group!(benches, tracked);
criterion_main!(benches);
