//! Eigenvalues by blocks against faer's dense solver; numerical rank against constructions of
//! known rank.

use faer::c64;
use flexspace::linalg::*;
use flexspace::structure::Pattern;
use proptest::prelude::*;

use crate::common::*;

/// A power of two near 1/x, to keep complex SVDs of tiny or huge matrices in range.
fn flexspace_pow2(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        2f64.powi(-(x.log2().round() as i32) / 2)
            * 2f64.powi(-(x.log2().round() as i32) + (x.log2().round() as i32) / 2)
    }
}

/// A reducible matrix: random blocks on a random lower block-triangular skeleton, then a random
/// symmetric permutation, at a random scale.
fn reducible(max_blocks: usize, max_block: usize) -> impl Strategy<Value = (faer::Mat<f64>, f64)> {
    (
        proptest::collection::vec(1..=max_block, 1..=max_blocks),
        any::<u64>(),
        prop_oneof![
            Just(1.0),
            Just(1e-150),
            Just(1e150),
            Just(1e-8),
            Just(1e-250),
            Just(1e250)
        ],
    )
        .prop_map(|(sizes, seed, scale)| {
            let n: usize = sizes.iter().sum();
            let mut starts = vec![0];
            for s in &sizes {
                starts.push(starts.last().unwrap() + s);
            }
            let full =
                Pattern::from_entries(n, n, (0..n).flat_map(|i| (0..n).map(move |j| (i, j))))
                    .unwrap();
            let g = fill(&full, seed);
            let block = |i: usize| starts.iter().rposition(|&s| s <= i).unwrap();
            let mut m = faer::Mat::<f64>::zeros(n, n);
            let mut s = seed;
            for i in 0..n {
                for j in 0..n {
                    let (bi, bj) = (block(i), block(j));
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let keep = bi == bj || (bi > bj && (s >> 60) < 4);
                    if keep {
                        m[(i, j)] = g[(i, j)] * scale;
                    }
                }
            }
            // random symmetric permutation
            let mut perm: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                perm.swap(i, (s >> 33) as usize % (i + 1));
            }
            let pm = faer::Mat::<f64>::from_fn(n, n, |i, j| m[(perm[i], perm[j])]);
            (pm, scale)
        })
}

proptest! {
    #![proptest_config(cases(128))]

    #[test]
    fn eigenvalues_by_blocks_equal_dense_eigenvalues((m, _scale) in reducible(6, 5)) {
        let n = m.nrows();
        let by_blocks = eigenvalues_by_blocks(sparse_from_dense(m.as_ref()).as_ref(), &EigOptions::default()).unwrap();
        let dense = dense_eigenvalues(m.as_ref()).unwrap();
        let all = by_blocks.all();
        prop_assert_eq!(all.len(), n);
        // max-entry norm times n bounds the 2-norm and, unlike a sum of squares, does not
        // underflow at 1e-250.
        let norm = n as f64 * (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| m[(i, j)].abs()).fold(0.0, f64::max);
        // Backward error, independent of conditioning: every block eigenvalue λ is an exact
        // eigenvalue of A + E with ‖E‖₂ = σ_min(A − λI).
        let tol = 1e2 * n as f64 * f64::EPSILON * norm.max(f64::MIN_POSITIVE);
        for z in &all {
            let shifted = faer::Mat::<c64>::from_fn(n, n, |i, j| c64::new(m[(i, j)], 0.0) - if i == j { *z } else { c64::new(0.0, 0.0) });
            let k = flexspace_pow2(norm);
            let scaled = faer::Mat::<c64>::from_fn(n, n, |i, j| shifted[(i, j)] * k);
            let smin = scaled.singular_values().unwrap().last().copied().unwrap() / k;
            prop_assert!(smin <= tol, "backward error {:e} > {:e} for {}", smin, tol, z);
        }
        // Forward agreement with faer's dense solve, to the accuracy that nearly repeated
        // random eigenvalues allow (their error grows like sqrt(eps ‖A‖ · gap)).
        let d = multiset_distance(&all, &dense);
        prop_assert!(d <= 1e-6 * norm, "distance {:e} > 1e-6 ‖A‖ = {:e}; blocks {:?}, dense {:?}", d, 1e-6 * norm, all, dense);
        // The blocks against the definition, not the kernel's SCC routine: the classes of
        // mutual reachability in Warshall's transitive closure of the pattern's digraph.
        let p = Pattern::from_dense(m.as_ref(), 0.0).unwrap();
        let reach = closure(&p);
        let mut class_of = vec![usize::MAX; n];
        let mut classes: Vec<Vec<usize>> = Vec::new();
        for i in 0..n {
            if class_of[i] == usize::MAX {
                let members: Vec<usize> = (0..n).filter(|&j| reach[i][j] && reach[j][i]).collect();
                for &j in &members {
                    class_of[j] = classes.len();
                }
                classes.push(members);
            }
        }
        let mut got = by_blocks.blocks.clone();
        got.sort();
        classes.sort();
        prop_assert_eq!(&got, &classes, "blocks against the mutual-reachability classes");
        // their order is block lower triangular: an entry a_ij ≠ 0 never lies above the block
        // diagonal (block of i at or after the block of j)
        let mut pos = vec![0usize; n];
        for (k, blk) in by_blocks.blocks.iter().enumerate() {
            for &i in blk {
                pos[i] = k;
            }
        }
        for (i, j) in p.entries() {
            prop_assert!(pos[i] >= pos[j], "entry ({}, {}) above the block diagonal", i, j);
        }
        // each block's eigenvalues are those of its own principal submatrix (faer on the
        // submatrix the test extracts, equilibrated by a power of two as faer needs at 1e±250)
        for (k, blk) in by_blocks.blocks.iter().enumerate() {
            let sub = faer::Mat::<f64>::from_fn(blk.len(), blk.len(), |a, b| m[(blk[a], blk[b])]);
            let big = (0..blk.len()).flat_map(|a| (0..blk.len()).map(move |b| (a, b))).map(|(a, b)| sub[(a, b)].abs()).fold(0.0, f64::max);
            let k2 = flexspace_pow2(big);
            let scaled = faer::Mat::<f64>::from_fn(blk.len(), blk.len(), |a, b| sub[(a, b)] * k2);
            let want: Vec<c64> = scaled.eigenvalues().unwrap().into_iter().map(|z| z / k2).collect();
            let d = multiset_distance(&by_blocks.eigenvalues[k], &want);
            let bnorm = blk.len() as f64 * big;
            prop_assert!(d <= 1e-6 * bnorm.max(f64::MIN_POSITIVE), "block {}: eigenvalues off by {:e}", k, d);
        }
    }

    #[test]
    fn numerical_rank_of_products_of_known_rank(m in 0usize..9, n in 0usize..9, r in 0usize..9, seed in any::<u64>(), e in -250i32..250) {
        let r = r.min(m).min(n);
        // Factors on a grid of 2⁻¹⁸ (|x| ≤ 2, at most 19 bits) and a power-of-two scale: every
        // product, sum and scaling below is exact, so the matrix the kernel sees has rank r
        // exactly. (Random doubles and a decimal scale do not: their rounding perturbs the
        // product by up to ~r·ε·Σ|x||y| per entry, which can exceed the default threshold
        // max(m, n)·ε·σ₁ and give the formed matrix rank r + 1.)
        let grid = |v: f64| (v * 262144.0).round() / 262144.0;
        let full = |rows: usize, cols: usize, s: u64| {
            let f = fill(&Pattern::from_entries(rows, cols, (0..rows).flat_map(|i| (0..cols).map(move |j| (i, j)))).unwrap(), s);
            faer::Mat::<f64>::from_fn(rows, cols, |i, j| grid(f[(i, j)]))
        };
        let x = full(m, r, seed);
        let y = full(r, n, seed ^ 0xabcdef);
        // 10^e rounded to a power of two: the same range of magnitudes, 1e±250
        let scale = 2f64.powi((e as f64 * std::f64::consts::LOG2_10).round() as i32);
        let a = faer::Mat::<f64>::from_fn(m, n, |i, j| (0..r).map(|k| x[(i, k)] * y[(k, j)]).sum::<f64>() * scale);
        let out = numerical_rank(a.as_ref(), RankTolerance::Default).unwrap();
        prop_assert_eq!(out.rank, r, "singular values {:?}", out.singular_values);
        // Scaling by 2^∓332 (≈ 1e∓100, exact) never changes the rank decision (kept inside the
        // normal range: subnormals carry fewer digits, so there the rank may legitimately change).
        let f = if e > 0 { 2f64.powi(-332) } else { 2f64.powi(332) };
        let b = faer::Mat::<f64>::from_fn(m, n, |i, j| a[(i, j)] * f);
        let ob = numerical_rank(b.as_ref(), RankTolerance::Default).unwrap();
        prop_assert_eq!(ob.rank, r, "scaled singular values {:?} thr {:e}", ob.singular_values, ob.threshold);
    }
}

#[test]
fn normal_equations_lose_the_rank_that_the_svd_keeps() {
    // NASA CR-169360 Chapter III eqs 6-7, with u below sqrt(eps).
    let u = 1e-9;
    let a = faer::mat![[1.0, 1.0], [u, 0.0], [0.0, u]];
    let svd = numerical_rank(a.as_ref(), RankTolerance::Default).unwrap();
    assert_eq!(svd.rank, 2);
    let ata = faer::mat![[1.0 + u * u, 1.0], [1.0, 1.0 + u * u]];
    assert_eq!(ata[(0, 0)], 1.0, "1 + u^2 rounds to 1");
    let eig = numerical_rank(ata.as_ref(), RankTolerance::Default).unwrap();
    assert_eq!(eig.rank, 1, "the normal-equations route loses the rank");
}

#[test]
fn bad_input_is_an_error() {
    // a block beyond the limit is refused before its dense storage is allocated
    let mut opts = EigOptions::default();
    opts.max_block = 2;
    let ring = faer::mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]];
    assert!(matches!(
        eigenvalues_by_blocks(sparse_from_dense(ring.as_ref()).as_ref(), &opts),
        Err(LinalgError::TooLarge { n: 3, limit: 2, .. })
    ));
    opts.max_block = 3;
    assert!(eigenvalues_by_blocks(sparse_from_dense(ring.as_ref()).as_ref(), &opts).is_ok());
    // Leverrier beyond its order
    let big = faer::Mat::<f64>::identity(LEVERRIER_MAX_ORDER + 1, LEVERRIER_MAX_ORDER + 1);
    assert!(matches!(
        charpoly(big.as_ref(), &CharpolyMethod::Leverrier.into()),
        Err(LinalgError::TooLarge { .. })
    ));
    let nan = faer::mat![[1.0, f64::NAN]];
    assert!(matches!(
        numerical_rank(nan.as_ref(), RankTolerance::Default),
        Err(LinalgError::NonFinite { row: 0, col: 1, .. })
    ));
    let a = faer::mat![[1.0]];
    assert!(matches!(
        numerical_rank(a.as_ref(), RankTolerance::Absolute(-1.0)),
        Err(LinalgError::BadTolerance { .. })
    ));
    let rect = faer::Mat::<f64>::zeros(2, 3);
    assert!(matches!(
        dense_eigenvalues(rect.as_ref()),
        Err(LinalgError::NotSquare { .. })
    ));
    let rect = sparse_from_dense(faer::mat![[1.0, 2.0]].as_ref());
    assert!(matches!(
        eigenvalues_by_blocks(rect.as_ref(), &EigOptions::default()),
        Err(LinalgError::NotSquare { .. })
    ));
    let mut inf = faer::Mat::<f64>::zeros(2, 2);
    inf[(1, 0)] = f64::INFINITY;
    assert!(matches!(
        eigenvalues_by_blocks(
            sparse_from_dense(inf.as_ref()).as_ref(),
            &EigOptions::default()
        ),
        Err(LinalgError::NonFinite { row: 1, col: 0, .. })
    ));
    assert_eq!(
        numerical_rank(
            faer::Mat::<f64>::zeros(0, 3).as_ref(),
            RankTolerance::Default
        )
        .unwrap()
        .rank,
        0
    );
}
