//! Structure kernels and eigenvalues by blocks.
//!
//! `cargo bench --bench structure` (all), or e.g. `cargo bench --bench structure -- term_rank`.
//! Inputs are seeded: random patterns with about 5 nonzeros a row at n = 10⁴, 10⁵, 10⁶ (time
//! should grow linearly in nnz), an adversarial chain whose greedy start leaves one augmenting
//! path of length n, and a reducible n = 2000 matrix of 40 blocks against faer's dense
//! eigenvalues of the whole matrix.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use flexspace::linalg::{dense_eigenvalues, eigenvalues_by_blocks, EigOptions};
use flexspace::structure::{
    input_reachable_states, maximum_matching, min_dedicated_inputs, strongly_connected_components,
    Pattern, SccMethod, SccOptions,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// n × n, 5 uniformly random columns per row (duplicates merged), seed fixed.
fn random_pattern(n: usize, seed: u64) -> Pattern {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let entries: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (0..5).map(move |_| i))
        .map(|i| (i, rng.random_range(0..n)))
        .collect();
    Pattern::from_entries(n, n, entries).unwrap()
}

/// Row i holds columns {i, i+1}; the last row holds column 0: the greedy start matches rows
/// 0..n−2 diagonally and the last row needs one augmenting path through the whole chain.
fn adversarial_chain(n: usize) -> Pattern {
    let mut e: Vec<(usize, usize)> = (0..n - 1).flat_map(|i| [(i, i), (i, i + 1)]).collect();
    e.push((n - 1, 0));
    Pattern::from_entries(n, n, e).unwrap()
}

/// The 7-point Laplacian pattern of a k × k × k grid, natural ordering.
fn grid_laplacian(k: usize) -> Pattern {
    let idx = |x: usize, y: usize, z: usize| (x * k + y) * k + z;
    let mut e = Vec::new();
    for x in 0..k {
        for y in 0..k {
            for z in 0..k {
                let i = idx(x, y, z);
                e.push((i, i));
                for (dx, dy, dz) in [(1, 0, 0), (0, 1, 0), (0, 0, 1)] {
                    let (x2, y2, z2) = (x + dx, y + dy, z + dz);
                    if x2 < k && y2 < k && z2 < k {
                        let j = idx(x2, y2, z2);
                        e.extend([(i, j), (j, i)]);
                    }
                }
            }
        }
    }
    Pattern::from_entries(k * k * k, k * k * k, e).unwrap()
}

fn sizes() -> Vec<usize> {
    match std::env::var("FLEXSPACE_BENCH_MAX_N")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
    {
        Some(max) => [10_000, 100_000, 1_000_000]
            .into_iter()
            .filter(|&n| n <= max)
            .collect(),
        None => vec![10_000, 100_000, 1_000_000],
    }
}

fn structure(c: &mut Criterion) {
    let mut g = c.benchmark_group("structure");
    g.sample_size(10);
    for n in sizes() {
        let a = random_pattern(n, 42);
        let b = Pattern::from_entries(n, 3, [(0, 0), (n / 2, 1), (n - 1, 2)]).unwrap();
        g.throughput(Throughput::Elements(a.nnz() as u64));
        g.bench_with_input(BenchmarkId::new("scc", n), &a, |bch, a| {
            bch.iter(|| strongly_connected_components(a, &Default::default()).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("scc_dfs_only", n), &a, |bch, a| {
            bch.iter(|| {
                strongly_connected_components(a, &SccOptions::default().with_method(SccMethod::Dfs))
                    .unwrap()
            })
        });
        g.bench_with_input(BenchmarkId::new("term_rank", n), &a, |bch, a| {
            bch.iter(|| maximum_matching(a, &Default::default()).size)
        });
        g.bench_with_input(
            BenchmarkId::new("reachability", n),
            &(a.clone(), b),
            |bch, (a, b)| bch.iter(|| input_reachable_states(a, b).unwrap()),
        );
        g.bench_with_input(BenchmarkId::new("min_dedicated_inputs", n), &a, |bch, a| {
            bch.iter(|| min_dedicated_inputs(a).unwrap().count)
        });
        let chain = adversarial_chain(n);
        g.bench_with_input(BenchmarkId::new("term_rank_chain", n), &chain, |bch, p| {
            bch.iter(|| maximum_matching(p, &Default::default()).size)
        });
        // SCC on structured patterns, the default search beside the plain depth-first one:
        // the cycle of the chain, a lower bidiagonal pattern (n singletons, no core to find)
        // and the 7-point Laplacian of a cubic grid (one component, banded).
        let bidiagonal = Pattern::from_entries(n, n, (1..n).map(|i| (i, i - 1))).unwrap();
        let grid = grid_laplacian((n as f64).cbrt().round() as usize);
        for (name, p) in [
            ("chain", &chain),
            ("bidiagonal", &bidiagonal),
            ("grid", &grid),
        ] {
            for (method, label) in [(SccMethod::Auto, "scc"), (SccMethod::Dfs, "scc_dfs_only")] {
                g.bench_with_input(
                    BenchmarkId::new(format!("{label}_{name}"), n),
                    p,
                    |bch, p| {
                        bch.iter(|| {
                            strongly_connected_components(
                                p,
                                &SccOptions::default().with_method(method),
                            )
                            .unwrap()
                        })
                    },
                );
            }
        }
    }
    g.finish();
}

/// Reducible n × n matrix: `blocks` dense diagonal blocks, sparse couplings below them, then a
/// random symmetric permutation.
fn reducible(
    n: usize,
    blocks: usize,
    seed: u64,
) -> (faer::sparse::SparseColMat<usize, f64>, faer::Mat<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let bs = n / blocks;
    let mut perm: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        perm.swap(i, rng.random_range(0..=i));
    }
    let mut dense = faer::Mat::<f64>::zeros(n, n);
    for i in 0..n {
        let bi = i / bs;
        for j in 0..n {
            let bj = j / bs;
            let keep = bi == bj || (bi > bj && rng.random_bool(0.002));
            if keep {
                let v: f64 = rng.random_range(-1.0..1.0);
                dense[(perm[i], perm[j])] = v;
            }
        }
    }
    (flexspace::linalg::sparse_from_dense(dense.as_ref()), dense)
}

fn eig_blocks(c: &mut Criterion) {
    let mut g = c.benchmark_group("eig_blocks");
    g.sample_size(10);
    let (csr, dense) = reducible(2000, 40, 7);
    // Same accuracy: pair every block eigenvalue with the nearest dense one, and measure both
    // by their backward error on the diagonal block they belong to, sigma_min(A_kk - lambda I).
    let be = eigenvalues_by_blocks(csr.as_ref(), &EigOptions::default()).unwrap();
    let mut full = dense_eigenvalues(dense.as_ref()).unwrap();
    let norm = (0..2000)
        .map(|i| (0..2000).map(|j| dense[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let (mut worst_pair, mut worst_blocks, mut worst_dense): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (members, evs) in be.blocks.iter().zip(&be.eigenvalues) {
        let m = members.len();
        let backward = |z: faer::c64| {
            let shifted = faer::Mat::<faer::c64>::from_fn(m, m, |i, j| {
                faer::c64::new(dense[(members[i], members[j])], 0.0)
                    - if i == j { z } else { faer::c64::new(0.0, 0.0) }
            });
            shifted
                .singular_values()
                .unwrap()
                .last()
                .copied()
                .unwrap_or(0.0)
                / norm
        };
        for &z in evs {
            let (k, d) = full
                .iter()
                .enumerate()
                .map(|(k, y)| (k, (z - y).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            worst_pair = worst_pair.max(d / norm);
            worst_blocks = worst_blocks.max(backward(z));
            worst_dense = worst_dense.max(backward(full[k]));
            full.swap_remove(k);
        }
    }
    eprintln!(
        "eig_blocks n=2000: max |l_blocks - l_dense| / ||A|| = {worst_pair:.2e}; backward error on the blocks / ||A||: by blocks {worst_blocks:.2e}, faer dense {worst_dense:.2e}"
    );
    g.bench_function("by_blocks_n2000_40_blocks", |b| {
        b.iter(|| eigenvalues_by_blocks(csr.as_ref(), &EigOptions::default()).unwrap())
    });
    g.bench_function("faer_dense_n2000", |b| {
        b.iter(|| dense_eigenvalues(dense.as_ref()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, structure, eig_blocks);
criterion_main!(benches);
