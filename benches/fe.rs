//! Finite elements: assembly of K and M and the lowest 34 modes (block shift-invert) for
//! free-free 3-D frame lattices of about 10³, 10⁴ and 10⁵ dof; the dense oracle at 10³ as the
//! baseline; the Hoop/Column-like model's modes and its closed-loop scenario.
//!
//! `cargo bench --bench fe` (`-- hoop_column` for the second group only).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexspace::fe::eigen::{lowest_modes, ModeOptions};
use flexspace::fe::{lattice_model, LATTICE_SECTION};

fn fe(c: &mut Criterion) {
    let mut g = c.benchmark_group("fe");
    g.sample_size(10);
    // the 10⁵-dof eigensolution takes tens of seconds a run: only with FLEXSPACE_BENCH_LARGE=1
    let large = std::env::var("FLEXSPACE_BENCH_LARGE").is_ok_and(|v| v == "1");
    for (nx, ny, nz) in [(3usize, 3usize, 19usize), (5, 5, 67), (10, 10, 167)] {
        let model = lattice_model(nx, ny, nz, 1.0, LATTICE_SECTION);
        let dof = 6 * model.nodes.len();
        g.bench_with_input(BenchmarkId::new("assemble", dof), &dof, |b, _| {
            b.iter(|| model.assemble().unwrap())
        });
        if dof > 50_000 && !large {
            continue;
        }
        let a = model.assemble().unwrap();
        let mut o = ModeOptions::default();
        o.dense_below = 0;
        g.bench_with_input(BenchmarkId::new("lowest_34_modes", dof), &dof, |b, _| {
            b.iter(|| lowest_modes(&a.k, &a.m, 34, &o).unwrap())
        });
        if dof <= 2000 {
            let mut od = ModeOptions::default();
            od.dense_below = usize::MAX;
            g.bench_with_input(BenchmarkId::new("dense_oracle", dof), &dof, |b, _| {
                b.iter(|| lowest_modes(&a.k, &a.m, 34, &od).unwrap())
            });
        }
    }
    g.finish();
}

/// The Hoop/Column-like model (954 dof): build and assemble, the 34 modes with their names, and
/// the shipped closed-loop scenario (LQR on 13 modes, 34-mode simulation of 120 s).
fn hoop_column(c: &mut Criterion) {
    use flexspace::hoop_column::{hoop_column_model, hoop_column_modes, HoopColumnSpec};
    let mut g = c.benchmark_group("hoop_column");
    g.sample_size(10);
    let spec = HoopColumnSpec::default();
    g.bench_function("build_and_assemble", |b| {
        b.iter(|| hoop_column_model(&spec).unwrap().model.assemble().unwrap())
    });
    g.bench_function("modes_34_named", |b| {
        b.iter(|| hoop_column_modes(&spec, 34).unwrap())
    });
    let text = include_str!("../scenarios/closed_loop/hoop_column.toml");
    let sc = flexspace::closed_loop::parse_scenario(text, "scenario").unwrap();
    let st = flexspace::closed_loop::structure(
        &flexspace::closed_loop::StructureSource::HoopColumn(Default::default()),
        sc.model.modes,
    )
    .unwrap();
    g.bench_function("closed_loop_scenario", |b| {
        b.iter(|| flexspace::closed_loop::run(&sc, &st).unwrap())
    });
    g.finish();
}

criterion_group!(benches, fe, hoop_column);
criterion_main!(benches);
