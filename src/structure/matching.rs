//! Maximum bipartite matching (Hopcroft–Karp) and the term rank of a pattern.

use super::Pattern;

const NONE: usize = usize::MAX;

/// A matching between the rows and the columns of a pattern: a set of structurally nonzero
/// entries no two of which share a row or a column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Matching {
    /// `row_to_col[i] = Some(j)` when row `i` is matched to column `j`.
    pub row_to_col: Vec<Option<usize>>,
    /// `col_to_row[j] = Some(i)` when column `j` is matched to row `i`.
    pub col_to_row: Vec<Option<usize>>,
    /// Number of matched pairs.
    pub size: usize,
}

impl Matching {
    /// Whether this is a valid matching of `p`: every pair is an entry of `p`, the two maps agree,
    /// and `size` counts the pairs.
    pub fn is_valid_for(&self, p: &Pattern) -> bool {
        if self.row_to_col.len() != p.nrows() || self.col_to_row.len() != p.ncols() {
            return false;
        }
        let mut count = 0;
        for (i, c) in self.row_to_col.iter().enumerate() {
            if let Some(j) = *c {
                if j >= p.ncols() || !p.contains(i, j) || self.col_to_row[j] != Some(i) {
                    return false;
                }
                count += 1;
            }
        }
        let back = self.col_to_row.iter().filter(|r| r.is_some()).count();
        count == self.size && back == self.size
    }

    /// The rows left unmatched.
    pub fn unmatched_rows(&self) -> Vec<usize> {
        (0..self.row_to_col.len())
            .filter(|&i| self.row_to_col[i].is_none())
            .collect()
    }
}

/// A maximum matching of the bipartite graph rows × columns of `p` (an edge per nonzero).
///
/// # Algorithm
/// Greedy initial matching, then Hopcroft–Karp phases: a breadth-first search from the free rows
/// builds the layered graph of shortest augmenting paths, and a depth-first search (iterative, with
/// a per-row edge cursor so each edge is scanned once per phase) augments along a maximal set of
/// vertex-disjoint shortest paths.
///
/// # Complexity
/// O(nnz · √(nrows + ncols)) worst case, O(nrows + ncols) memory. Chain-like patterns, which made
/// early versions of SciPy's `structural_rank` exponential, take a handful of phases here (the
/// greedy start already matches most of a chain; see the `chain` bench).
///
/// # References
/// J. Hopcroft, R. Karp, "An n^{5/2} algorithm for maximum matchings in bipartite graphs",
/// SIAM J. Comput. 2 (1973).
///
/// # Examples
/// ```
/// use flexspace::structure::{Pattern, maximum_matching};
/// let p = Pattern::from_entries(2, 2, [(0, 0), (0, 1), (1, 0)]).unwrap();
/// let m = maximum_matching(&p);
/// assert_eq!(m.size, 2);
/// assert!(m.is_valid_for(&p));
/// ```
pub fn maximum_matching(p: &Pattern) -> Matching {
    let (nr, nc) = (p.nrows(), p.ncols());
    let row_ptr = p.row_ptr();
    let adj = p.col_idx();
    let mut row_match = vec![NONE; nr];
    let mut col_match = vec![NONE; nc];
    let mut size = 0usize;

    // Greedy start.
    for i in 0..nr {
        for &j in &adj[row_ptr[i]..row_ptr[i + 1]] {
            if col_match[j] == NONE {
                col_match[j] = i;
                row_match[i] = j;
                size += 1;
                break;
            }
        }
    }

    let mut dist = vec![NONE; nr];
    let mut queue: Vec<usize> = Vec::with_capacity(nr);
    let mut cursor = vec![0usize; nr];
    let mut stack: Vec<usize> = Vec::new();
    loop {
        // BFS layering from the free rows.
        queue.clear();
        for i in 0..nr {
            if row_match[i] == NONE {
                dist[i] = 0;
                queue.push(i);
            } else {
                dist[i] = NONE;
            }
        }
        let mut found = false;
        let mut limit = NONE;
        let mut head = 0;
        while head < queue.len() {
            let u = queue[head];
            head += 1;
            if dist[u] >= limit {
                continue;
            }
            for &v in &adj[row_ptr[u]..row_ptr[u + 1]] {
                let w = col_match[v];
                if w == NONE {
                    if !found {
                        found = true;
                        limit = dist[u] + 1;
                    }
                } else if dist[w] == NONE {
                    dist[w] = dist[u] + 1;
                    queue.push(w);
                }
            }
        }
        if !found {
            break;
        }
        // DFS augmentation along the layers.
        cursor.copy_from_slice(&row_ptr[..nr]);
        for r in 0..nr {
            if row_match[r] != NONE || dist[r] != 0 {
                continue;
            }
            stack.clear();
            stack.push(r);
            while let Some(&u) = stack.last() {
                if cursor[u] < row_ptr[u + 1] {
                    let v = adj[cursor[u]];
                    cursor[u] += 1;
                    let w = col_match[v];
                    if w == NONE {
                        // Augment along the stack: each row takes the column it last scanned.
                        for &x in stack.iter() {
                            let c = adj[cursor[x] - 1];
                            row_match[x] = c;
                            col_match[c] = x;
                        }
                        size += 1;
                        break;
                    } else if dist[w] != NONE && dist[w] == dist[u] + 1 && dist[w] < limit {
                        stack.push(w);
                    }
                } else {
                    dist[u] = NONE; // dead end for the rest of this phase
                    stack.pop();
                }
            }
        }
    }
    Matching {
        row_to_col: row_match
            .into_iter()
            .map(|c| (c != NONE).then_some(c))
            .collect(),
        col_to_row: col_match
            .into_iter()
            .map(|r| (r != NONE).then_some(r))
            .collect(),
        size,
    }
}

/// The term rank (structural rank) of `p`: the size of a maximum matching, i.e. the largest
/// number of nonzeros no two in one row or column (NASA CR-169360, Chapter III Appendix A).
///
/// The term rank bounds the numerical rank from above for every choice of values on the pattern,
/// and equals it for generic values. O(nnz · √(nrows + ncols)).
pub fn term_rank(p: &Pattern) -> usize {
    maximum_matching(p).size
}

/// A König–Hall witness of a row deficiency: the rows reachable by alternating paths from the
/// unmatched rows of a maximum matching `m` of `p`, and their neighbourhood. Every neighbour
/// column is matched into the row set, so `rows.len() − cols.len()` equals the number of
/// unmatched rows — the "dilation" of Lin's structural-controllability theorem.
///
/// O(nnz + nrows + ncols).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Dilation {
    /// Rows (0-based) of the deficient set, sorted.
    pub rows: Vec<usize>,
    /// Their neighbour columns (0-based), sorted; fewer than `rows`.
    pub cols: Vec<usize>,
}

/// Computes the [`Dilation`] witness for a maximum matching `m` of `p`; `None` when `m` matches
/// every row. The caller must pass a *maximum* matching for the witness to be tight.
pub fn dilation_witness(p: &Pattern, m: &Matching) -> Option<Dilation> {
    let free: Vec<usize> = m.unmatched_rows();
    if free.is_empty() {
        return None;
    }
    let mut row_seen = vec![false; p.nrows()];
    let mut col_seen = vec![false; p.ncols()];
    let mut queue = free;
    for &r in &queue {
        row_seen[r] = true;
    }
    let mut head = 0;
    while head < queue.len() {
        let u = queue[head];
        head += 1;
        for &v in p.row(u) {
            if !col_seen[v] {
                col_seen[v] = true;
                if let Some(w) = m.col_to_row[v] {
                    if !row_seen[w] {
                        row_seen[w] = true;
                        queue.push(w);
                    }
                }
            }
        }
    }
    Some(Dilation {
        rows: (0..p.nrows()).filter(|&i| row_seen[i]).collect(),
        cols: (0..p.ncols()).filter(|&j| col_seen[j]).collect(),
    })
}
