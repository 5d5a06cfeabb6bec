//! Solar radiation loads (Ch. IV): one 91-angle curve (θ = 0°, 1°, …, 90°) for the first four
//! elastic modes, absorbing and reflecting loads together (one `load` call gives both), at tip
//! deflections 0.01 l and 0.1 l; with and without preparing the beams (the monotone pieces and
//! their cached moments), and one load.
//!
//! `cargo bench --bench solar`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexspace::beam::Mode;
use flexspace::solar::{DeflectedBeam, H0_REPORT};

const L: f64 = 100.0;

fn prepare(tip: f64) -> Vec<DeflectedBeam> {
    (1..=4)
        .map(|n| DeflectedBeam::single(L, Mode::Elastic(n), tip * L).unwrap())
        .collect()
}

fn curve(beams: &[DeflectedBeam]) -> f64 {
    let mut s = 0.0;
    for b in beams {
        for i in 0..=90 {
            let ld = b.load((i as f64).to_radians(), 0.5, H0_REPORT).unwrap();
            s += ld.absorbing.moment + ld.reflecting.moment + ld.reflecting.force[0];
        }
    }
    s
}

fn solar(c: &mut Criterion) {
    let mut g = c.benchmark_group("solar");
    for tip in [0.01, 0.1] {
        let beams = prepare(tip);
        g.bench_with_input(
            BenchmarkId::new("curve_91_angles_4_modes", tip),
            &beams,
            |b, beams| b.iter(|| curve(beams)),
        );
        g.bench_with_input(
            BenchmarkId::new("prepare_and_curve_91_angles_4_modes", tip),
            &tip,
            |b, &tip| b.iter(|| curve(&prepare(tip))),
        );
        g.bench_with_input(
            BenchmarkId::new("one_load_mode4_80deg", tip),
            &beams[3],
            |b, beam| {
                b.iter(|| {
                    beam.load(80f64.to_radians(), 0.5, H0_REPORT)
                        .unwrap()
                        .combined
                        .moment
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, solar);
criterion_main!(benches);
