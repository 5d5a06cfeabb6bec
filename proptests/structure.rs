//! Structure kernels against definitions, brute force and numerical rank.

use flexspace::linalg::{numerical_rank, RankTolerance};
use flexspace::structure::*;
use proptest::prelude::*;

use crate::common::*;

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn term_rank_bounds_and_equals_generic_numerical_rank(p in pattern(9, 9), seed in any::<u64>()) {
        let tr = term_rank(&p);
        prop_assert!(tr <= p.nrows().min(p.ncols()));
        let generic = fill(&p, seed);
        let r = numerical_rank(generic.as_ref(), RankTolerance::Default).unwrap().rank;
        prop_assert_eq!(r, tr, "generic values must attain the term rank");
    }

    #[test]
    fn term_rank_bounds_cancelling_values(p in pattern(8, 8), seed in any::<u64>()) {
        // Rank-one values u_i v_j on the pattern: rows are multiples of each other wherever they
        // overlap, so the numerical rank collapses while the term rank does not move.
        let g = fill(&p, seed);
        let mut m = faer::Mat::<f64>::zeros(p.nrows(), p.ncols());
        for (i, j) in p.entries() {
            m[(i, j)] = (1.0 + i as f64) * (2.0 + j as f64) * g[(i, j)].signum();
        }
        let all_ones = faer::Mat::<f64>::from_fn(p.nrows(), p.ncols(), |i, j| if p.contains(i, j) { (1.0 + i as f64) * (2.0 + j as f64) } else { 0.0 });
        for v in [m, all_ones] {
            let r = numerical_rank(v.as_ref(), RankTolerance::Default).unwrap().rank;
            prop_assert!(term_rank(&p) >= r);
        }
    }

    #[test]
    fn matching_is_valid_and_maximum(p in pattern(14, 14)) {
        let m = maximum_matching(&p, &Default::default());
        prop_assert!(m.is_valid_for(&p));
        prop_assert_eq!(m.size, kuhn_matching_size(&p));
        // the pruned searches, the Hopcroft-Karp fallback and plain Hopcroft-Karp agree
        for other in [maximum_matching(&p, &MatchingOptions::default().with_method(MatchingMethod::HopcroftKarp)), maximum_matching(&p, &MatchingOptions::default().with_budget(0))] {
            prop_assert!(other.is_valid_for(&p));
            prop_assert_eq!(other.size, m.size);
        }
        // König: the dilation witness certifies maximality.
        if let Some(d) = dilation_witness(&p, &m) {
            prop_assert_eq!(d.rows.len() - d.cols.len(), p.nrows() - m.size);
            for &r in &d.rows {
                for &c in p.row(r) {
                    prop_assert!(d.cols.binary_search(&(c as usize)).is_ok());
                }
            }
        } else {
            prop_assert_eq!(m.size, p.nrows());
        }
    }

    #[test]
    fn scc_blocks_are_the_mutual_reachability_classes(a in square_pattern(14), m in 0..3usize) {
        let method = [SccMethod::Auto, SccMethod::Dfs, SccMethod::CoreFirst][m];
        let scc = strongly_connected_components(&a, &SccOptions::default().with_method(method)).unwrap();
        prop_assert!(check_block_lower_triangular(&a, &scc).is_ok());
        let r = closure(&a);
        let n = a.nrows();
        for i in 0..n {
            for j in 0..n {
                let same = scc.block_of[i] == scc.block_of[j];
                prop_assert_eq!(same, r[i][j] && r[j][i], "states {} {}", i, j);
            }
        }
        // The permutation makes P A Pᵀ block lower triangular.
        let perm = scc.permutation();
        let pa = a.permute(perm, perm).unwrap();
        let mut pos_block = Vec::new();
        for (b, blk) in scc.blocks().enumerate() {
            pos_block.extend(std::iter::repeat_n(b, blk.len()));
        }
        for (i, j) in pa.entries() {
            prop_assert!(pos_block[i] >= pos_block[j]);
        }
    }

    #[test]
    fn scc_finds_planted_components_with_every_method((a, planted) in planted_components(600)) {
        // Planted components: each a shuffled Hamiltonian cycle plus chords, joined by edges
        // that go one way only in a hidden block order, then all states relabelled at random.
        // The planted partition is the exact answer; the methods must agree with it, list
        // the blocks in a valid block-lower-triangular order, and keep members increasing.
        let mut want: Vec<Vec<usize>> = planted.clone();
        want.sort();
        for method in [SccMethod::Auto, SccMethod::Dfs, SccMethod::CoreFirst] {
            let scc = strongly_connected_components(&a, &SccOptions::default().with_method(method)).unwrap();
            prop_assert!(check_block_lower_triangular(&a, &scc).is_ok(), "{:?}", method);
            let mut got = scc.to_vecs();
            prop_assert!(got.iter().all(|b| b.windows(2).all(|w| w[0] < w[1])));
            got.sort();
            prop_assert_eq!(&got, &want, "{:?}", method);
        }
    }

    #[test]
    fn reachability_equals_boolean_power_definition((a, b) in pair(9, 3)) {
        let fast = input_reachable_states(&a, &b).unwrap();
        prop_assert_eq!(fast, reachability_by_boolean_powers(&a, &b));
    }

    #[test]
    fn structural_controllability_agrees_with_exact_generic_rank((a, b) in pair(8, 3), seed in any::<u64>()) {
        // Lin's verdict against the Kalman rank for random values, computed exactly over
        // GF(2^61 - 1): floating-point PBH/Kalman tests are no oracle here (nilpotent patterns
        // perturb a zero eigenvalue by eps^(1/k), and Kalman matrices are ill-conditioned).
        let v = structural_controllability(&a, &b).unwrap();
        let r = generic_kalman_rank(&a, &b, seed);
        prop_assert_eq!(v.controllable, r == a.nrows(), "generic Kalman rank {} of {}", r, a.nrows());
    }

    #[test]
    fn term_rank_equals_exact_generic_rank(p in pattern(12, 12), seed in any::<u64>()) {
        prop_assert_eq!(term_rank(&p), rank_mod_p(fill_mod_p(&p, seed)));
    }

    #[test]
    fn permuting_states_permutes_every_answer((a, b) in pair(10, 3), seed in any::<u64>()) {
        let n = a.nrows();
        let mut perm: Vec<usize> = (0..n).collect();
        let mut s = seed;
        for i in (1..n).rev() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
            perm.swap(i, (s >> 33) as usize % (i + 1));
        }
        let inv = inverse_permutation(&perm, n, "perm").unwrap();
        let ident: Vec<usize> = (0..b.ncols()).collect();
        let pa = a.permute(&perm, &perm).unwrap();
        let pb = b.permute(&perm, &ident).unwrap();
        prop_assert_eq!(term_rank(&a), term_rank(&pa));
        let (s1, s2) = (strongly_connected_components(&a, &Default::default()).unwrap(), strongly_connected_components(&pa, &Default::default()).unwrap());
        let mut b1: Vec<Vec<usize>> = s1.to_vecs();
        let mut b2: Vec<Vec<usize>> = s2.blocks().map(|blk| { let mut v: Vec<usize> = blk.iter().map(|&i| perm[i]).collect(); v.sort(); v }).collect();
        b1.sort();
        b2.sort();
        prop_assert_eq!(b1, b2);
        let r1 = input_reachable_states(&a, &b).unwrap();
        let r2 = input_reachable_states(&pa, &pb).unwrap();
        for i in 0..n {
            prop_assert_eq!(r1[i], r2[inv[i]]);
        }
        let (v1, v2) = (structural_controllability(&a, &b).unwrap(), structural_controllability(&pa, &pb).unwrap());
        prop_assert_eq!(v1.controllable, v2.controllable);
        prop_assert_eq!(v1.term_rank_ab, v2.term_rank_ab);
        prop_assert_eq!(min_dedicated_inputs(&a).unwrap().count, min_dedicated_inputs(&pa).unwrap().count);
        prop_assert_eq!(min_driver_inputs(&a).unwrap().count, min_driver_inputs(&pa).unwrap().count);
    }

    #[test]
    fn min_dedicated_inputs_equals_brute_force(a in square_pattern(7)) {
        let n = a.nrows();
        let d = min_dedicated_inputs(&a).unwrap();
        // the returned set works
        let bset = Pattern::from_entries(n, d.states.len(), d.states.iter().enumerate().map(|(k, &s)| (s, k))).unwrap();
        prop_assert!(structural_controllability(&a, &bset).unwrap().controllable);
        // and no smaller set does
        let mut best = n;
        for mask in 0u32..(1 << n) {
            let states: Vec<usize> = (0..n).filter(|&i| mask >> i & 1 == 1).collect();
            if states.len() >= best { continue; }
            let b = Pattern::from_entries(n, states.len(), states.iter().enumerate().map(|(k, &s)| (s, k))).unwrap();
            if structural_controllability(&a, &b).unwrap().controllable {
                best = states.len();
            }
        }
        prop_assert_eq!(d.count, best);
    }

    #[test]
    fn min_driver_inputs_equals_brute_force(a in square_pattern(3)) {
        // Smallest p such that SOME n x p input pattern makes (A, B) structurally controllable.
        let n = a.nrows();
        let d = min_driver_inputs(&a).unwrap();
        let mut best = None;
        'p: for p in 0..=n {
            for mask in 0u64..(1u64 << (n * p)) {
                let b = Pattern::from_entries(n, p, (0..n * p).filter(|k| mask >> k & 1 == 1).map(|k| (k / p, k % p))).unwrap();
                if structural_controllability(&a, &b).unwrap().controllable {
                    best = Some(p);
                    break 'p;
                }
            }
        }
        prop_assert_eq!(Some(d.count), best);
    }

    #[test]
    fn minimum_actuator_sets_equal_brute_force((a, b) in pair(6, 7)) {
        let p = b.ncols();
        let mut best: Option<usize> = None;
        let mut sets: Vec<Vec<usize>> = Vec::new();
        for mask in 0u32..(1 << p) {
            let cols: Vec<usize> = (0..p).filter(|&c| mask >> c & 1 == 1).collect();
            let bs = b.select_columns(&cols).unwrap();
            if structural_controllability(&a, &bs).unwrap().controllable {
                match best {
                    Some(k) if cols.len() > k => {}
                    Some(k) if cols.len() == k => sets.push(cols),
                    _ => { best = Some(cols.len()); sets = vec![cols]; }
                }
            }
        }
        sets.sort();
        match minimum_actuator_sets(&a, &b, &ActuatorSearchOptions::default()) {
            Ok(found) => {
                prop_assert_eq!(Some(found.min_count), best);
                prop_assert_eq!(found.count as usize, sets.len());
                prop_assert_eq!(found.subsets, sets);
            }
            Err(StructureError::NotControllableWithAll { .. }) => prop_assert_eq!(best, None),
            Err(e) => prop_assert!(false, "unexpected error {}", e),
        }
    }

    #[test]
    fn pattern_construction_merges_duplicates(p in pattern(8, 8), seed in any::<u64>()) {
        // Every entry given twice, values split so that they sum to the original.
        let v = fill(&p, seed);
        let mut trip = Vec::new();
        for (i, j) in p.entries() {
            trip.push((i, j, 0.25 * v[(i, j)]));
            trip.push((i, j, 0.75 * v[(i, j)]));
        }
        // plus cancelling pairs that must vanish
        trip.push((0, 0, 0.0));
        let q = Pattern::from_triplets(p.nrows().max(1), p.ncols().max(1), &trip, 0.0).unwrap();
        prop_assert_eq!(q.nnz(), p.nnz());
        prop_assert_eq!(p.transpose().transpose(), p.clone());
        let dups: Vec<(usize, usize)> = p.entries().chain(p.entries()).collect();
        prop_assert_eq!(Pattern::from_entries(p.nrows(), p.ncols(), dups).unwrap(), p);
    }
}

#[test]
fn long_chain_does_not_overflow_the_stack_and_matches_fast() {
    // x0 → x1 → … → x(n−1): n blocks, term rank n − 1, one driver, reachable from x0.
    let n = 1_000_000;
    let a = Pattern::from_entries(n, n, (1..n).map(|i| (i, i - 1))).unwrap();
    let scc = strongly_connected_components(&a, &Default::default()).unwrap();
    assert_eq!(scc.len(), n);
    assert_eq!(scc.block(0), &[0]);
    assert_eq!(term_rank(&a), n - 1);
    let b = Pattern::from_entries(n, 1, [(0, 0)]).unwrap();
    assert!(structural_controllability(&a, &b).unwrap().controllable);
    // one big cycle: a single block
    let mut e: Vec<(usize, usize)> = (1..n).map(|i| (i, i - 1)).collect();
    e.push((0, n - 1));
    let c = Pattern::from_entries(n, n, e).unwrap();
    assert_eq!(
        strongly_connected_components(&c, &Default::default())
            .unwrap()
            .len(),
        1
    );
    assert_eq!(min_dedicated_inputs(&c).unwrap().count, 1);
}

#[test]
fn a_search_blocked_by_a_blocked_search_proves_nothing() {
    // A random 100 x 100 pattern, 4 entries a row: with the first phase from the columns, a
    // search that met only the targets of a search that had failed *because it was blocked*
    // was taken for a closed region, and a row with an augmenting path was marked hopeless
    // (97 matched of 98). Every other search of the phase now counts as a blocker.
    let n = 100;
    let mut s: u64 = 1599u64.wrapping_mul(0x9E3779B97F4A7C15) | 1;
    let mut e = Vec::new();
    for i in 0..n {
        for _ in 0..4 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            e.push((i, (s % n as u64) as usize));
        }
    }
    let p = Pattern::from_entries(n, n, e).unwrap();
    let m = maximum_matching(&p, &Default::default());
    assert!(m.is_valid_for(&p));
    assert_eq!(
        m.size,
        maximum_matching(
            &p,
            &MatchingOptions::default().with_method(MatchingMethod::HopcroftKarp)
        )
        .size
    );
    assert_eq!(m.size, 98);
    assert_eq!(
        maximum_matching(&p.transpose(), &Default::default()).size,
        98
    );
}

#[test]
fn bad_shapes_are_errors() {
    let a = Pattern::from_entries(2, 3, [(0, 0)]).unwrap();
    assert!(matches!(
        strongly_connected_components(&a, &Default::default()),
        Err(StructureError::NotSquare { .. })
    ));
    let sq = Pattern::identity(3);
    let b = Pattern::empty(2, 1);
    assert!(matches!(
        structural_controllability(&sq, &b),
        Err(StructureError::ShapeMismatch { .. })
    ));
    assert!(matches!(
        Pattern::from_entries(2, 2, [(2, 0)]),
        Err(StructureError::IndexOutOfRange { .. })
    ));
    assert!(matches!(
        Pattern::from_triplets(2, 2, &[(0, 0, f64::NAN)], 0.0),
        Err(StructureError::NonFinite { .. })
    ));
    assert!(matches!(
        Pattern::from_triplets(2, 2, &[(0, 0, 1.0)], -1.0),
        Err(StructureError::BadZeroTolerance(_))
    ));
    // all candidates insufficient
    let a = Pattern::empty(2, 2);
    let b = Pattern::from_entries(2, 1, [(0, 0)]).unwrap();
    assert!(matches!(
        minimum_actuator_sets(&a, &b, &ActuatorSearchOptions::default()),
        Err(StructureError::NotControllableWithAll { .. })
    ));
}

#[test]
fn actuator_search_budget_is_an_error() {
    let n = 8;
    let a = Pattern::empty(n, n);
    let b = Pattern::identity(n);
    let mut opts = ActuatorSearchOptions::default();
    opts.max_nodes = 3;
    assert!(matches!(
        minimum_actuator_sets(&a, &b, &opts),
        Err(StructureError::SearchBudget { .. })
    ));
    opts.max_nodes = 1_000;
    let s = minimum_actuator_sets(&a, &b, &opts).unwrap();
    assert_eq!((s.min_count, s.count), (n, 1));
}

/// A pattern with planted strongly connected components (see
/// `scc_finds_planted_components_with_every_method`): one large component half the time, so
/// that the core-first search finds a core, shuffled cycles that its sweeps follow only part of
/// the way, and singletons; returns the pattern and the components (sorted members).
fn planted_components(max_n: usize) -> impl Strategy<Value = (Pattern, Vec<Vec<usize>>)> {
    (1..=max_n, any::<u64>(), 0.0f64..3.0, any::<bool>()).prop_map(|(n, seed, chords, giant)| {
        let mut s = seed | 1;
        let mut next = move |k: usize| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % k.max(1) as u64) as usize
        };
        // component sizes in hidden order
        let mut sizes = Vec::new();
        let mut left = n;
        if giant && n >= 4 {
            sizes.push(n / 2 + next(n / 2));
            left -= sizes[0];
        }
        while left > 0 {
            let spread = if next(3) == 0 { 40 } else { 3 };
            let k = (1 + next(spread)).min(left);
            sizes.push(k);
            left -= k;
        }
        let mut label: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            label.swap(i, next(i + 1));
        }
        let mut entries = Vec::new();
        let mut blocks: Vec<Vec<usize>> = Vec::new();
        let mut first = 0;
        for &k in &sizes {
            let members: Vec<usize> = (first..first + k).collect();
            if k > 1 {
                for t in 0..k {
                    entries.push((members[t], members[(t + 1) % k]));
                }
                for _ in 0..((chords * k as f64) as usize) {
                    entries.push((members[next(k)], members[next(k)]));
                }
            } else if next(2) == 0 {
                entries.push((first, first));
            }
            blocks.push(members);
            first += k;
        }
        // one-way edges: from a later hidden block's row to an earlier block's column
        let nb = blocks.len();
        for _ in 0..(n + next(2 * n + 1)) {
            let (b1, b2) = (next(nb), next(nb));
            if b1 != b2 {
                let (hi, lo) = (b1.max(b2), b1.min(b2));
                let i = blocks[hi][next(blocks[hi].len())];
                let j = blocks[lo][next(blocks[lo].len())];
                entries.push((i, j));
            }
        }
        let a = Pattern::from_entries(n, n, entries.iter().map(|&(i, j)| (label[i], label[j])))
            .unwrap();
        let planted = blocks
            .iter()
            .map(|b| {
                let mut v: Vec<usize> = b.iter().map(|&i| label[i]).collect();
                v.sort();
                v
            })
            .collect();
        (a, planted)
    })
}

/// How a large sparse pattern of [`large_sparse`] is built.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Planting {
    /// Independent random entries only.
    Random,
    /// Plus a random transversal of min(r, c) entries: full term rank.
    Transversal,
    /// A transversal, then a block of rows confined to fewer columns than rows (a Hall
    /// violator): structurally rank-deficient although every row and column is non-empty.
    HallViolator,
}

/// A random sparse pattern of up to `max_rows` rows: square, tall, wide or arbitrary shapes,
/// each row with a random number of entries (mean `per_row` ∈ [1, 4]) at random columns,
/// planted as [`Planting`] says. Built from a seed (the pattern is O(nnz), not a bit per
/// position as `common::pattern` draws).
fn large_sparse(max_rows: usize) -> impl Strategy<Value = (Pattern, Planting)> {
    (
        1..=max_rows,
        0usize..4,
        1.0f64..4.0,
        0usize..3,
        any::<u64>(),
    )
        .prop_map(move |(r, shape, per_row, plant, seed)| {
            use rand::{Rng, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let c = match shape {
                0 => r,
                1 => (r / 2).max(1) + rng.random_range(0..=r / 2),
                2 => r + rng.random_range(0..=r),
                _ => rng.random_range(1..=max_rows),
            };
            let plant = [
                Planting::Random,
                Planting::Transversal,
                Planting::HallViolator,
            ][plant];
            let mut entries = Vec::new();
            for i in 0..r {
                // 0 ..= 2·per_row entries, mean per_row
                let k = rng.random_range(0..=(2.0 * per_row).round() as usize);
                for _ in 0..k {
                    entries.push((i, rng.random_range(0..c)));
                }
            }
            if plant != Planting::Random {
                let mut cols: Vec<usize> = (0..c).collect();
                let mut rows: Vec<usize> = (0..r).collect();
                for v in [&mut cols, &mut rows] {
                    for i in (1..v.len()).rev() {
                        let j = rng.random_range(0..=i);
                        v.swap(i, j);
                    }
                }
                for t in 0..r.min(c) {
                    entries.push((rows[t], cols[t]));
                }
                if plant == Planting::HallViolator && r >= 2 && c >= 1 {
                    // s rows (s ≥ 2) keep only entries in s − d columns (d ≥ 1): the term rank
                    // drops by at least d below min(r, c) when those s rows would all be needed
                    let s = rng.random_range(2..=r.clamp(2, 40));
                    let d = rng.random_range(1..s.min(c + 1).max(2));
                    let keep: Vec<usize> = cols[..s.saturating_sub(d).max(1).min(c)].to_vec();
                    let block: Vec<usize> = rows[..s].to_vec();
                    entries.retain(|&(i, j)| !block.contains(&i) || keep.contains(&j));
                    for &i in &block {
                        entries.push((i, keep[rng.random_range(0..keep.len())]));
                    }
                }
            }
            (Pattern::from_entries(r, c, entries).unwrap(), plant)
        })
}

/// The numerical rank of `m` by nalgebra's SVD (one-sided Jacobi-free Golub–Kahan, a code
/// independent of faer's) at `threshold`: the second opinion where `numerical_rank` (faer)
/// disagrees with the term rank.
fn nalgebra_rank(m: &faer::Mat<f64>, threshold: f64) -> usize {
    let nm = nalgebra::DMatrix::<f64>::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    nm.svd(false, false)
        .singular_values
        .iter()
        .filter(|&&s| s > threshold)
        .count()
}

/// `numerical_rank(m)` against the rank `want` it must have; on a disagreement the message
/// carries nalgebra's SVD rank at the same threshold and the kernel's SVD check.
fn check_svd_rank(m: &faer::Mat<f64>, want: usize, what: &str) -> Result<(), TestCaseError> {
    let out = numerical_rank(m.as_ref(), RankTolerance::Default).unwrap();
    prop_assert_eq!(
        out.rank,
        want,
        "{}: numerical_rank against the expected rank (nalgebra's SVD: {}; gap {:e}; check {:?})",
        what,
        nalgebra_rank(m, out.threshold),
        out.gap,
        out.svd_check
    );
    Ok(())
}

/// Term rank equals the numerical (SVD) rank of generic values on random sparse patterns of up
/// to 300 rows, rectangular and square, mean 1–4 entries a row, a third with a planted
/// transversal and a third with a planted Hall violator. The SVD is an oracle independent of
/// the matching: generic values attain the term rank (the determinant of a matched square
/// submatrix is a nonzero polynomial in the values), and the values of `fill` (magnitudes in
/// [0.5, 2], random signs) keep the smallest nonzero singular value far above the rank
/// threshold max(m, n) ε σ₁. Both outcomes must be common: at least a fifth of the cases
/// structurally rank-deficient (term rank < min(r, c)), a fifth of full term rank, and a
/// quarter with 100 rows or more. The kernel's SVD check must catch faer's defective SVDs
/// (see [`numerical_rank_of_a_sparse_matrix_with_a_spurious_singular_value`]): no disagreement
/// is accepted.
#[test]
fn term_rank_equals_svd_rank_on_large_sparse_patterns() {
    use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
    let (total, deficient, full, large) = (
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
    );
    run_cases(
        cases(48),
        (large_sparse(300), any::<u64>()),
        |((p, plant), seed)| {
            let tr = term_rank(&p);
            let (r, c) = (p.nrows(), p.ncols());
            let m = fill(&p, seed);
            check_svd_rank(
                &m,
                tr,
                &format!("{r} x {c}, {} entries ({plant:?})", p.nnz()),
            )?;
            // and the matching oracles: Kuhn's augmenting paths, the planted transversal
            prop_assert_eq!(tr, kuhn_matching_size(&p));
            if plant == Planting::Transversal {
                prop_assert_eq!(tr, r.min(c));
            }
            total.fetch_add(1, Relaxed);
            if tr < r.min(c) {
                deficient.fetch_add(1, Relaxed);
            } else {
                full.fetch_add(1, Relaxed);
            }
            if r >= 100 {
                large.fetch_add(1, Relaxed);
            }
            Ok(())
        },
    );
    let (t, d, f, l) = (
        total.load(Relaxed),
        deficient.load(Relaxed),
        full.load(Relaxed),
        large.load(Relaxed),
    );
    eprintln!(
        "{t} cases: {d} structurally rank-deficient, {f} of full term rank, {l} with >= 100 rows"
    );
    // the counts include shrinking's reruns only on failure, which has panicked already
    if t >= 20 {
        assert!(
            5 * d >= t,
            "only {d} of {t} cases structurally rank-deficient"
        );
        assert!(5 * f >= t, "only {f} of {t} cases of full term rank");
        assert!(4 * l >= t, "only {l} of {t} cases with 100 rows or more");
    }
}

/// Structured cancellation: values that are not generic can only lower the rank, never raise
/// it above the term rank. Rows and columns of a generic matrix M₀ on a random sparse pattern
/// P₀ are duplicated (scaled copies, same pattern): the numerical rank stays rank(M₀) =
/// term rank(P₀) (exact: a scaled copy adds no direction), while the term rank of the enlarged
/// pattern can grow — and must grow strictly in at least a quarter of the cases, so the
/// inequality is exercised, not only equality. Also D_u S D_v on the enlarged pattern (S the
/// 0/1 pattern matrix, the "rank-one values" u_i v_j on the pattern) has rank(S) ≤ term rank.
#[test]
fn term_rank_bounds_the_rank_of_cancelling_values_on_large_patterns() {
    use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
    let (total, strict) = (AtomicUsize::new(0), AtomicUsize::new(0));
    run_cases(
        cases(32),
        (large_sparse(200), any::<u64>(), 1usize..20, 0usize..20),
        |((p0, _), seed, dup_rows, dup_cols)| {
            use rand::{Rng, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
            let m0 = fill(&p0, seed);
            let (r0, c0) = (p0.nrows(), p0.ncols());
            // rows first, then columns of the row-enlarged matrix
            let mut rows: Vec<Vec<f64>> = (0..r0)
                .map(|i| (0..c0).map(|j| m0[(i, j)]).collect())
                .collect();
            for _ in 0..dup_rows {
                let src = rng.random_range(0..rows.len());
                let f = rng.random_range(0.5..2.0) * if rng.random::<bool>() { -1.0 } else { 1.0 };
                let copy: Vec<f64> = rows[src].iter().map(|v| v * f).collect();
                rows.push(copy);
            }
            for _ in 0..dup_cols {
                let src = rng.random_range(0..rows[0].len());
                let f = rng.random_range(0.5..2.0) * if rng.random::<bool>() { -1.0 } else { 1.0 };
                for row in rows.iter_mut() {
                    let v = row[src] * f;
                    row.push(v);
                }
            }
            let (r, c) = (rows.len(), rows[0].len());
            let m = faer::Mat::<f64>::from_fn(r, c, |i, j| rows[i][j]);
            let p = Pattern::from_dense(m.as_ref(), 0.0).unwrap();
            let tr0 = term_rank(&p0);
            let tr = term_rank(&p);
            check_svd_rank(&m, tr0, "duplicated rows and columns")?;
            prop_assert!(
                tr >= tr0,
                "term rank {} below the rank {} of its values",
                tr,
                tr0
            );
            // D_u S D_v on the enlarged pattern
            let u: Vec<f64> = (0..r).map(|_| rng.random_range(0.5..2.0)).collect();
            let v: Vec<f64> = (0..c).map(|_| rng.random_range(0.5..2.0)).collect();
            let s =
                faer::Mat::<f64>::from_fn(
                    r,
                    c,
                    |i, j| if p.contains(i, j) { u[i] * v[j] } else { 0.0 },
                );
            let out = numerical_rank(s.as_ref(), RankTolerance::Default).unwrap();
            prop_assert!(
                tr >= out.rank,
                "term rank {} below rank(D_u S D_v) = {} (nalgebra's SVD: {})",
                tr,
                out.rank,
                nalgebra_rank(&s, out.threshold)
            );
            total.fetch_add(1, Relaxed);
            if tr > tr0 {
                strict.fetch_add(1, Relaxed);
            }
            Ok(())
        },
    );
    let (t, s) = (total.load(Relaxed), strict.load(Relaxed));
    eprintln!("{t} cases: term rank strictly above the numerical rank in {s}");
    if t >= 16 {
        assert!(
            4 * s >= t,
            "term rank strictly above the numerical rank in only {s} of {t} cases"
        );
    }
}

/// A 300 × 300 sparse matrix of rank 224 (term rank 224, exact rank over GF(2⁶¹ − 1) 224,
/// nalgebra's SVD 224 with σ₂₂₅ = 1.2e-15) on which faer 0.24's SVD returns σ₂₂₅ = 9.6e-5,
/// 10¹¹ times the rank threshold: the kernel's SVD check must reject that SVD and give 224.
/// The pattern: 0–4 entries a row at random columns (ChaCha8, seed 8219), values `fill(p, 1)`.
#[test]
fn numerical_rank_of_a_sparse_matrix_with_a_spurious_singular_value() {
    use rand::{Rng, SeedableRng};
    let n = 300;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8219);
    let mut e = Vec::new();
    for i in 0..n {
        for _ in 0..rng.random_range(0..=4) {
            e.push((i, rng.random_range(0..n)));
        }
    }
    let p = Pattern::from_entries(n, n, e).unwrap();
    let m = fill(&p, 1);
    assert_eq!(term_rank(&p), 224);
    assert_eq!(rank_mod_p(fill_mod_p(&p, 1)), 224);
    let out = numerical_rank(m.as_ref(), RankTolerance::Default).unwrap();
    assert_eq!(nalgebra_rank(&m, out.threshold), 224);
    assert_eq!(
        out.rank,
        224,
        "singular values at the rank: {:?}",
        &out.singular_values[222..227]
    );
    // the check rejected faer's SVD of the matrix and took another route
    assert_ne!(
        out.svd_check.route,
        flexspace::linalg::SvdRoute::Faer,
        "{:?}",
        out.svd_check
    );
    assert!(out.svd_check.backward_error <= out.svd_check.bound);
}
