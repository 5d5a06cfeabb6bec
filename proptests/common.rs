//! Strategies and oracles shared by the property tests.

use flexspace::structure::Pattern;
use proptest::prelude::*;

/// Cases per property: `PROPTEST_CASES` when set, else `default`.
pub fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases: n,
        ..ProptestConfig::default()
    }
}

/// [`cases`] with proptest's global reject limit set to the number of cases: a property that
/// skips more of its generated inputs than it runs (rejects them by `prop_assume!` or
/// [`skip`]) fails with "Too many global rejects" instead of passing on the few it ran. Proptest
/// draws inputs until `cases` have run, so the limit `cases` is a skip rate of one half.
pub fn cases_skipping_at_most_half(default: u32) -> ProptestConfig {
    let c = cases(default);
    ProptestConfig {
        max_global_rejects: c.cases,
        ..c
    }
}

/// Skips the current case (a rejection, counted against `max_global_rejects`): the one way the
/// properties configured by [`cases_skipping_at_most_half`] leave a case early without checking
/// it.
pub fn skip(why: impl Into<String>) -> TestCaseError {
    TestCaseError::reject(why.into())
}

/// Runs `test` on `config.cases` inputs drawn from `strategy` with shrinking on failure (what
/// `proptest!` does), for properties that count their cases and check the counts afterwards.
pub fn run_cases<S: Strategy>(
    config: ProptestConfig,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    // no regression file: a manual runner has no source file to name one after
    let config = ProptestConfig {
        failure_persistence: None,
        ..config
    };
    let mut runner = proptest::test_runner::TestRunner::new(config);
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
}

/// An `r × c` pattern whose entries are each present with probability `d` (at least 1 %).
fn random_bits(r: usize, c: usize, d: f64) -> impl Strategy<Value = Pattern> {
    proptest::collection::vec(proptest::bool::weighted(d.max(0.01)), r * c).prop_map(move |bits| {
        let entries = bits
            .iter()
            .enumerate()
            .filter(|(_, &b)| b)
            .map(|(k, _)| (k / c.max(1), k % c.max(1)));
        Pattern::from_entries(r, c, entries).unwrap()
    })
}

/// A random pattern of the given shape range and density; dimensions include 0 and 1.
pub fn pattern(max_rows: usize, max_cols: usize) -> impl Strategy<Value = Pattern> {
    (0..=max_rows, 0..=max_cols, 0.0f64..0.6).prop_flat_map(|(r, c, d)| random_bits(r, c, d))
}

/// A random square pattern of order `0..=max_n`.
pub fn square_pattern(max_n: usize) -> impl Strategy<Value = Pattern> {
    (0..=max_n, 0.0f64..0.5).prop_flat_map(|(n, d)| random_bits(n, n, d))
}

/// A square pattern with an input pattern of `0..=max_p` columns.
pub fn pair(max_n: usize, max_p: usize) -> impl Strategy<Value = (Pattern, Pattern)> {
    square_pattern(max_n).prop_flat_map(move |a| {
        let n = a.nrows();
        (0..=max_p, 0.0f64..0.5)
            .prop_flat_map(move |(p, d)| random_bits(n, p, d))
            .prop_map(move |b| (a.clone(), b))
    })
}

/// Generic values on a pattern: magnitudes in [0.5, 2], random signs, from a seed.
pub fn fill(p: &Pattern, seed: u64) -> faer::Mat<f64> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut m = faer::Mat::<f64>::zeros(p.nrows(), p.ncols());
    for (i, j) in p.entries() {
        let mag = 0.5 + 1.5 * next();
        m[(i, j)] = if next() < 0.5 { -mag } else { mag };
    }
    m
}

/// Simple O(V·E) augmenting-path (Kuhn) matching size: the oracle for Hopcroft–Karp.
pub fn kuhn_matching_size(p: &Pattern) -> usize {
    fn try_row(p: &Pattern, i: usize, seen: &mut [bool], col_match: &mut [Option<usize>]) -> bool {
        for &j in p.row(i) {
            let j = j as usize;
            if !seen[j] {
                seen[j] = true;
                if col_match[j].is_none_or(|r| try_row(p, r, seen, col_match)) {
                    col_match[j] = Some(i);
                    return true;
                }
            }
        }
        false
    }
    let mut col_match = vec![None; p.ncols()];
    let mut size = 0;
    for i in 0..p.nrows() {
        let mut seen = vec![false; p.ncols()];
        if try_row(p, i, &mut seen, &mut col_match) {
            size += 1;
        }
    }
    size
}

/// Transitive closure of the digraph (edge j → i for a_ij ≠ 0) by Warshall's algorithm:
/// `reach[j][i]` when there is a path of length ≥ 0 from j to i.
pub fn closure(a: &Pattern) -> Vec<Vec<bool>> {
    let n = a.nrows();
    let mut r = vec![vec![false; n]; n];
    for (j, row) in r.iter_mut().enumerate() {
        row[j] = true;
    }
    for (i, j) in a.entries() {
        r[j][i] = true;
    }
    for k in 0..n {
        for j in 0..n {
            if r[j][k] {
                for i in 0..n {
                    if r[k][i] {
                        r[j][i] = true;
                    }
                }
            }
        }
    }
    r
}

/// The report's Boolean-power definition of input–state reachability (Chapter III Appendix B):
/// the top-right block of `C_Bⁿ`, `C_B = [A_B B_B; 0 I]`, by dense Boolean matrix products.
/// Returns, per state, whether its row has a nonzero.
pub fn reachability_by_boolean_powers(a: &Pattern, b: &Pattern) -> Vec<bool> {
    let n = a.nrows();
    let m = b.ncols();
    let size = n + m;
    let mut c = vec![vec![false; size]; size];
    for (i, j) in a.entries() {
        c[i][j] = true;
    }
    for (i, k) in b.entries() {
        c[i][n + k] = true;
    }
    for k in 0..m {
        c[n + k][n + k] = true;
    }
    let mul = |x: &Vec<Vec<bool>>, y: &Vec<Vec<bool>>| {
        let mut z = vec![vec![false; size]; size];
        for i in 0..size {
            for k in 0..size {
                if x[i][k] {
                    for j in 0..size {
                        if y[k][j] {
                            z[i][j] = true;
                        }
                    }
                }
            }
        }
        z
    };
    let mut r = c.clone();
    for _ in 1..n.max(1) {
        r = mul(&r, &c);
    }
    (0..n).map(|i| (0..m).any(|k| r[i][n + k])).collect()
}

/// The Mersenne prime 2⁶¹ − 1: the field for exact generic-rank oracles.
pub const P61: u64 = (1 << 61) - 1;

fn mulmod(a: u64, b: u64) -> u64 {
    ((a as u128 * b as u128) % P61 as u128) as u64
}

fn powmod(mut a: u64, mut e: u64) -> u64 {
    let mut r = 1u64;
    while e > 0 {
        if e & 1 == 1 {
            r = mulmod(r, a);
        }
        a = mulmod(a, a);
        e >>= 1;
    }
    r
}

/// Exact rank over GF(2⁶¹ − 1) by Gaussian elimination.
pub fn rank_mod_p(mut m: Vec<Vec<u64>>) -> usize {
    let rows = m.len();
    let cols = m.first().map_or(0, Vec::len);
    let mut rank = 0;
    for c in 0..cols {
        let Some(piv) = (rank..rows).find(|&r| m[r][c] != 0) else {
            continue;
        };
        m.swap(rank, piv);
        let inv = powmod(m[rank][c], P61 - 2);
        for r in 0..rows {
            if r != rank && m[r][c] != 0 {
                let f = mulmod(m[r][c], inv);
                for k in c..cols {
                    let sub = mulmod(f, m[rank][k]);
                    m[r][k] = (m[r][k] + P61 - sub) % P61;
                }
            }
        }
        rank += 1;
    }
    rank
}

/// Random values in GF(2⁶¹ − 1)* on a pattern (Schwartz–Zippel: generic with probability
/// ≥ 1 − deg/2⁶¹).
pub fn fill_mod_p(p: &Pattern, seed: u64) -> Vec<Vec<u64>> {
    let mut s = seed | 1;
    let mut m = vec![vec![0u64; p.ncols()]; p.nrows()];
    for (i, j) in p.entries() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        m[i][j] = 1 + s % (P61 - 1);
    }
    m
}

/// Exact rank of the Kalman matrix [B, AB, …, Aⁿ⁻¹B] over GF(2⁶¹ − 1) for random values on the
/// patterns: the generic controllability oracle (equals n iff structurally controllable, with
/// overwhelming probability).
pub fn generic_kalman_rank(a: &Pattern, b: &Pattern, seed: u64) -> usize {
    let n = a.nrows();
    let p = b.ncols();
    let am = fill_mod_p(a, seed);
    let mut blk = fill_mod_p(b, seed.rotate_left(17) ^ 0x5555);
    let mut k = vec![Vec::with_capacity(n * p); n];
    for _ in 0..n {
        for i in 0..n {
            k[i].extend_from_slice(&blk[i]);
        }
        let next: Vec<Vec<u64>> = (0..n)
            .map(|i| {
                (0..p)
                    .map(|c| (0..n).fold(0u64, |acc, j| (acc + mulmod(am[i][j], blk[j][c])) % P61))
                    .collect()
            })
            .collect();
        blk = next;
    }
    rank_mod_p(k)
}

/// A matrix of standard normal entries (Box–Muller on ChaCha8), from a seed.
pub fn gaussian(r: usize, c: usize, seed: u64) -> faer::Mat<f64> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    faer::Mat::<f64>::from_fn(r, c, |_, _| {
        let u: f64 = rng.random::<f64>().max(1e-300);
        let v: f64 = rng.random();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    })
}

/// Largest entry of `|x − y|`.
pub fn max_abs_diff(x: &faer::Mat<f64>, y: &faer::Mat<f64>) -> f64 {
    let mut d: f64 = 0.0;
    for i in 0..x.nrows() {
        for j in 0..x.ncols() {
            d = d.max((x[(i, j)] - y[(i, j)]).abs());
        }
    }
    d
}

/// Largest absolute entry.
pub fn max_abs(x: &faer::Mat<f64>) -> f64 {
    max_abs_diff(x, &faer::Mat::zeros(x.nrows(), x.ncols()))
}

/// Multiset distance: greedy nearest pairing; returns the largest pairing distance.
pub fn multiset_distance(a: &[faer::c64], b: &[faer::c64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut used = vec![false; b.len()];
    let mut worst: f64 = 0.0;
    for x in a {
        let (k, d) = b
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, y)| (k, (x - y).norm()))
            .min_by(|p, q| p.1.total_cmp(&q.1))
            .unwrap();
        used[k] = true;
        worst = worst.max(d);
    }
    worst
}

/// A symmetric positive definite matrix `GᵀG + shift·I` (G Gaussian from the seed).
pub fn spd(n: usize, seed: u64, shift: f64) -> faer::Mat<f64> {
    let g = gaussian(n, n, seed);
    let mut s = g.transpose() * &g;
    for i in 0..n {
        s[(i, i)] += shift;
    }
    s
}

/// `‖X − Y‖₂ / ‖Y‖₂` (Y = 0 counts as the smallest positive norm).
pub fn rel(x: &faer::Mat<f64>, y: &faer::Mat<f64>) -> f64 {
    (x - y).norm_l2() / y.norm_l2().max(f64::MIN_POSITIVE)
}
