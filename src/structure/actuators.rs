//! Minimum numbers of actuators (inputs) for structural controllability.

use serde::Serialize;

use super::matching::maximum_matching;
use super::reach::check_pair;
use super::scc::strongly_connected_components;
use super::{Pattern, StructureError};

/// Minimum number of independent inputs when each input may drive any set of states
/// (Liu–Slotine–Barabási): `max(n − |M*|, 1)` with `M*` a maximum matching of the digraph of `A`
/// (equivalently `n − term_rank(A)`, at least one input for `n ≥ 1`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct DriverInputsOutcome {
    /// The minimum number of inputs (0 only for the empty system).
    pub count: usize,
    /// A set of driver states (0-based): the states left unmatched by a maximum matching, or
    /// state 0 when the matching is perfect. Driving these (with one input reaching every source
    /// component as well) makes the pair structurally controllable.
    pub driver_states: Vec<usize>,
}

/// The minimum number of inputs `max(n − |M*|, 1)` when an input may drive any states.
///
/// # Algorithm
/// One maximum matching ([`super::maximum_matching`]) of the pattern of `A` (rows = states
/// receiving an edge).
/// O(nnz · √n).
///
/// # Errors
/// [`StructureError::NotSquare`] when `A` is not square.
///
/// # References
/// Y.-Y. Liu, J.-J. Slotine, A.-L. Barabási, "Controllability of complex networks", Nature 473
/// (2011).
pub fn min_driver_inputs(a: &Pattern) -> Result<DriverInputsOutcome, StructureError> {
    if !a.is_square() {
        return Err(StructureError::NotSquare {
            what: "state matrix A",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    let n = a.nrows();
    if n == 0 {
        return Ok(DriverInputsOutcome {
            count: 0,
            driver_states: vec![],
        });
    }
    let m = maximum_matching(a, &Default::default());
    let mut driver_states = m.unmatched_rows();
    if driver_states.is_empty() {
        driver_states.push(0);
    }
    Ok(DriverInputsOutcome {
        count: driver_states.len(),
        driver_states,
    })
}

/// Minimum number of *dedicated* inputs (each driving a single state), with one optimal set.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct DedicatedInputsOutcome {
    /// The minimum number of dedicated inputs.
    pub count: usize,
    /// States (0-based, sorted) that an optimal set of dedicated inputs drives.
    pub states: Vec<usize>,
    /// Term-rank deficiency `n − term_rank(A)` (the right-unmatched states).
    pub deficiency: usize,
    /// Number of source strongly connected components of the digraph of `A`.
    pub source_components: usize,
}

/// Minimum number of dedicated inputs (each actuating one state) that make `(A, B)` structurally
/// controllable, and an optimal set of actuated states (Pequito–Kar–Aguiar).
///
/// # Math
/// A set `S` of actuated states works iff (i) `S` meets every source component (reachability)
/// and (ii) the rows outside `S` can be matched in `A` (no dilation). The minimum is
/// `δ + β − α`: `δ = n − term_rank(A)`, `β` the number of source components and `α` the largest
/// number of source components that can each hold a right-unmatched state of one maximum matching.
/// `α` is a matroid intersection (a partition matroid with the dual transversal matroid of `A`);
/// by the matroid union theorem it equals `term_rank([A C]) − term_rank(A)`, where `C` has one
/// column per source component with nonzeros on all of that component's states. Hence the
/// count is `n + β − term_rank([A C])`, computed with a single matching.
///
/// # Algorithm
/// SCC for the source components, one maximum matching of `[A C]`; the optimal set is the unmatched
/// rows, the rows matched to a `C` column, and one state of each source component whose `C`
/// column stayed unmatched.
///
/// # Complexity
/// O(nnz · √n) (`C` adds `n` nonzeros at most).
///
/// # Errors
/// [`StructureError::NotSquare`] when `A` is not square.
///
/// # References
/// S. Pequito, S. Kar, A. P. Aguiar, "A framework for structural input/output and control
/// configuration selection in large-scale systems", IEEE TAC 61 (2016). The brute-force oracle in
/// `proptests/structure.rs` checks the count on every pattern with up to 7 states it draws.
pub fn min_dedicated_inputs(a: &Pattern) -> Result<DedicatedInputsOutcome, StructureError> {
    let scc = strongly_connected_components(a, &Default::default())?;
    let n = a.nrows();
    if n == 0 {
        return Ok(DedicatedInputsOutcome {
            count: 0,
            states: vec![],
            deficiency: 0,
            source_components: 0,
        });
    }
    // the deficiency first: one matching's work arrays alive at a time
    let deficiency = n - maximum_matching(a, &Default::default()).size;
    let sources = scc.source_blocks(a);
    let mut extra = Vec::new();
    for (k, &b) in sources.iter().enumerate() {
        for &s in scc.block(b) {
            extra.push((s, k));
        }
    }
    let c = Pattern::from_entries(n, sources.len(), extra)?;
    let aug = a.hcat(&c)?;
    drop(c);
    let m = maximum_matching(&aug, &Default::default());
    drop(aug);
    let mut chosen = vec![false; n];
    for (c, r) in chosen.iter_mut().zip(&m.row_to_col) {
        // unmatched, or matched to a source-component column: needs its own input
        *c = r.is_none_or(|col| col >= n);
    }
    for (k, &b) in sources.iter().enumerate() {
        if m.col_to_row[n + k].is_none() {
            chosen[scc.block(b)[0]] = true;
        }
    }
    let states: Vec<usize> = (0..n).filter(|&i| chosen[i]).collect();
    debug_assert_eq!(states.len(), n + sources.len() - m.size);
    Ok(DedicatedInputsOutcome {
        count: states.len(),
        states,
        deficiency,
        source_components: sources.len(),
    })
}

/// Options for [`minimum_actuator_sets`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ActuatorSearchOptions {
    /// At most this many minimum subsets are listed (all are counted).
    pub max_listed: usize,
    /// Search-tree nodes allowed before giving up with [`StructureError::SearchBudget`]: the
    /// problem is NP-hard in general, so the exact search is bounded rather than left to hang.
    pub max_nodes: u64,
}

impl Default for ActuatorSearchOptions {
    fn default() -> Self {
        ActuatorSearchOptions {
            max_listed: 10_000,
            max_nodes: 50_000_000,
        }
    }
}

/// The minimum subsets of candidate actuators found by [`minimum_actuator_sets`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ActuatorSetsOutcome {
    /// The minimum number of candidate columns that make the pair structurally controllable.
    pub min_count: usize,
    /// How many subsets of that size work.
    pub count: u64,
    /// The first `max_listed` of them, each a sorted list of 0-based candidate columns, in
    /// lexicographic order.
    pub subsets: Vec<Vec<usize>>,
    /// Search-tree nodes visited (the cost of the exact search).
    pub nodes: u64,
    /// The lower bound the search started from: `max(n − term_rank(A), 1)`.
    pub lower_bound: usize,
}

/// All minimum subsets of the candidate actuator columns of `B` for which `(A, B_S)` is
/// structurally controllable (NASA CR-169360 §V.3: the minimum number of the 13 Hoop/Column
/// actuators, and which sets of that size work).
///
/// # Algorithm
/// Exact branch and bound over subsets in increasing size `k`, starting from the lower bound
/// `max(n − term_rank(A), 1)` (each column raises the term rank of `[A B_S]` by at most one).
/// Subsets are extended in increasing column order; a branch is cut when (a) the term-rank
/// deficiency of `[A B_S]` exceeds the columns still to be added, or (b) some source component of
/// `A` is met by neither the chosen nor any remaining candidate column (reachability holds iff
/// every source component holds a state driven directly by a chosen input). Leaves are checked
/// with the full Lin test. Checked against brute force (all `2^p` subsets) in the property tests.
///
/// # Complexity
/// Exponential in the worst case (the problem is NP-hard for arbitrary candidate columns);
/// each node costs one matching, O((nnz(A) + nnz(B)) · √n). The Hoop/Column case (26 states, 13
/// candidates) visits a few thousand nodes. The search stops with
/// [`StructureError::SearchBudget`] after `max_nodes` nodes.
///
/// # Errors
/// * shape errors as for [`super::structural_controllability`];
/// * [`StructureError::NotControllableWithAll`] when even all candidates together fail;
/// * [`StructureError::SearchBudget`] when the node budget runs out.
pub fn minimum_actuator_sets(
    a: &Pattern,
    candidates: &Pattern,
    opts: &ActuatorSearchOptions,
) -> Result<ActuatorSetsOutcome, StructureError> {
    check_pair(a, candidates)?;
    let n = a.nrows();
    let p = candidates.ncols();
    let all = super::structural_controllability(a, candidates)?;
    if !all.controllable {
        return Err(StructureError::NotControllableWithAll {
            unreachable_states: all.unreachable_states,
            deficiency: all.dilation_deficiency,
        });
    }
    if n == 0 {
        return Ok(ActuatorSetsOutcome {
            min_count: 0,
            count: 1,
            subsets: vec![vec![]],
            nodes: 0,
            lower_bound: 0,
        });
    }
    let scc = strongly_connected_components(a, &Default::default())?;
    let sources = scc.source_blocks(a);
    let mut source_index = vec![usize::MAX; scc.len()];
    for (k, &b) in sources.iter().enumerate() {
        source_index[b] = k;
    }
    // hits[c] = source components that candidate column c drives directly
    let bt = candidates.transpose();
    let hits: Vec<Vec<usize>> = (0..p)
        .map(|c| {
            let mut h: Vec<usize> = bt
                .row(c)
                .iter()
                .filter_map(|&i| {
                    let k = source_index[scc.block_of[i as usize]];
                    (k != usize::MAX).then_some(k)
                })
                .collect();
            h.sort_unstable();
            h.dedup();
            h
        })
        .collect();
    // suffix_hits[c][k] = number of candidates ≥ c hitting source k
    let mut suffix = vec![vec![0u32; sources.len()]; p + 1];
    for c in (0..p).rev() {
        suffix[c] = suffix[c + 1].clone();
        for &k in &hits[c] {
            suffix[c][k] += 1;
        }
    }
    let lower_bound = (n - maximum_matching(a, &Default::default()).size).max(1);
    let mut search = Search {
        a,
        candidates,
        hits: &hits,
        suffix: &suffix,
        n,
        p,
        k: 0,
        chosen: Vec::new(),
        hit_count: vec![0u32; sources.len()],
        found: Vec::new(),
        count: 0,
        nodes: 0,
        opts,
    };
    for k in lower_bound..=p {
        search.k = k;
        search.dfs(0)?;
        if search.count > 0 {
            return Ok(ActuatorSetsOutcome {
                min_count: k,
                count: search.count,
                subsets: search.found,
                nodes: search.nodes,
                lower_bound,
            });
        }
    }
    unreachable!("all candidates together are controllable, so k = p succeeds")
}

struct Search<'a> {
    a: &'a Pattern,
    candidates: &'a Pattern,
    hits: &'a [Vec<usize>],
    suffix: &'a [Vec<u32>],
    n: usize,
    p: usize,
    k: usize,
    chosen: Vec<usize>,
    hit_count: Vec<u32>,
    found: Vec<Vec<usize>>,
    count: u64,
    nodes: u64,
    opts: &'a ActuatorSearchOptions,
}

impl Search<'_> {
    fn term_rank_with(&self, cols: &[usize]) -> Result<usize, StructureError> {
        let b = self.candidates.select_columns(cols)?;
        Ok(maximum_matching(&self.a.hcat(&b)?, &Default::default()).size)
    }

    fn dfs(&mut self, start: usize) -> Result<(), StructureError> {
        self.nodes += 1;
        if self.nodes > self.opts.max_nodes {
            return Err(StructureError::SearchBudget {
                nodes: self.opts.max_nodes,
                size: self.k,
            });
        }
        let slots = self.k - self.chosen.len();
        // (b) reachability: every source component must still be coverable.
        for (k, &h) in self.hit_count.iter().enumerate() {
            if h == 0 && self.suffix[start][k] == 0 {
                return Ok(());
            }
        }
        // (a) term-rank deficiency must be closable with the remaining slots.
        let tr = self.term_rank_with(&self.chosen)?;
        if self.n - tr > slots {
            return Ok(());
        }
        if slots == 0 {
            if tr == self.n && self.hit_count.iter().all(|&h| h > 0) {
                self.count += 1;
                if self.found.len() < self.opts.max_listed {
                    self.found.push(self.chosen.clone());
                }
            }
            return Ok(());
        }
        for c in start..self.p {
            if self.p - c < slots {
                break;
            }
            self.chosen.push(c);
            for &k in &self.hits[c] {
                self.hit_count[k] += 1;
            }
            let r = self.dfs(c + 1);
            for &k in &self.hits[c] {
                self.hit_count[k] -= 1;
            }
            self.chosen.pop();
            r?;
        }
        Ok(())
    }
}
