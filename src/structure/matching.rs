//! Maximum bipartite matching (Hopcroft–Karp) and the term rank of a pattern.

use super::Pattern;

/// "No mate" in the `u32` work arrays.
const NIL: u32 = u32::MAX;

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
/// 1. A greedy start (each row takes its first free column).
/// 2. Pothen–Fan phases: a depth-first search for an augmenting path from every free vertex of
///    one side, each vertex of the other side visited at most once per phase, with a persistent
///    lookahead pointer (a column once matched is never free again, so lookahead costs O(nnz) in
///    all) and the scan direction alternating between phases. A search that fails without
///    meeting the tree of any other search of its phase still standing (one that augmented, or
///    one that failed because it met such a tree) has explored a closed alternating region
///    without a free vertex; everything in it is marked dead **for good** and its source
///    hopeless (augmenting elsewhere never changes such a region: an augmenting path through it
///    would extend to one from that source). Counting only augmenting searches as blockers
///    would be unsound: a search meeting only a blocked search's targets could mark a live row
///    hopeless (regression test `a_search_blocked_by_a_blocked_search_proves_nothing`).
/// 3. The first phase runs from the side (rows, or columns on the transpose) with more lines
///    of at most one entry; the driver stays on a side while its phases at least halve in
///    cost, else tries the other side once and then takes whichever side's last phase was
///    cheaper. The side matters: the alternating regions of the two sides are the horizontal
///    and vertical parts of the Dulmage–Mendelsohn decomposition, and one can be the whole
///    matrix while the other is tiny (on a random square pattern with 5 nonzeros a row the
///    columns' side needs about half the edge scans of the rows').
/// 4. A phase that augments nothing proves the matching maximum. After a work budget of
///    `8 (nnz + rows + cols)` edge scans, Hopcroft–Karp phases finish from the current matching
///    (dead columns excluded), which keeps the worst case at Hopcroft–Karp's bound.
///
/// # Complexity
/// O(nnz · √(rows + cols)) worst case (Hopcroft–Karp), O(nnz) for steps 1–2 within their
/// budget. Memory O(rows + cols). Timings: `cargo bench --bench structure`, and BENCHMARKS.md
/// beside SciPy.
///
/// # References
/// J. Hopcroft, R. Karp, "An n^{5/2} algorithm for maximum matchings in bipartite graphs",
/// SIAM J. Comput. 2 (1973); I. Duff, K. Kaya, B. Uçar, "Design, implementation, and analysis of
/// maximum transversal algorithms", ACM TOMS 38 (2011) (Pothen–Fan with lookahead and
/// fairness).
///
/// # Examples
/// ```
/// use flexspace::structure::{Pattern, maximum_matching};
/// let p = Pattern::from_entries(2, 2, [(0, 0), (0, 1), (1, 0)]).unwrap();
/// let m = maximum_matching(&p, &Default::default());
/// assert_eq!(m.size, 2);
/// assert!(m.is_valid_for(&p));
/// ```
pub fn maximum_matching(p: &Pattern, opts: &MatchingOptions) -> Matching {
    match opts.method {
        MatchingMethod::PothenFan => pothen_fan(
            p,
            opts.budget.unwrap_or(8 * (p.nnz() + p.nrows() + p.ncols())),
        ),
        MatchingMethod::HopcroftKarp => hopcroft_karp_alone(p),
    }
}

/// How [`maximum_matching`] searches. Both return a maximum matching (the same size; the
/// matched pairs may differ).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MatchingMethod {
    /// Pothen–Fan phases with lookahead, the side chosen per phase, Hopcroft–Karp after the work
    /// budget (the algorithm above).
    #[default]
    PothenFan,
    /// Hopcroft–Karp alone (greedy start, then phases): the textbook algorithm, kept as the
    /// second implementation the property tests check the default against.
    HopcroftKarp,
}

/// Options of [`maximum_matching`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct MatchingOptions {
    /// The search (default Pothen–Fan).
    pub method: MatchingMethod,
    /// Edge scans of the Pothen–Fan phases before Hopcroft–Karp takes over (default
    /// `8 (nnz + rows + cols)`; `Some(0)` hands everything after the first phase to
    /// Hopcroft–Karp, for tests of both paths).
    pub budget: Option<usize>,
}

impl MatchingOptions {
    /// With another search.
    pub fn with_method(mut self, method: MatchingMethod) -> Self {
        self.method = method;
        self
    }
    /// With another work budget.
    pub fn with_budget(mut self, budget: usize) -> Self {
        self.budget = Some(budget);
        self
    }
}

/// [`maximum_matching`] by Pothen–Fan with the given work budget.
fn pothen_fan(p: &Pattern, budget: usize) -> Matching {
    let (nr, nc) = (p.nrows(), p.ncols());
    if p.nnz() >= u32::MAX as usize {
        // the Pothen–Fan state keeps adjacency positions in u32
        return hopcroft_karp_alone(p);
    }
    let mut row_match = vec![NIL; nr];
    let mut col_match = vec![NIL; nc];
    let mut size = greedy(p.row_ptr(), p.col_idx(), &mut row_match, &mut col_match);
    // u32 copies of the row pointers: half the cache footprint of the searches' hottest array
    let ptr32 = |q: &Pattern| -> Vec<u32> { q.row_ptr().iter().map(|&x| x as u32).collect() };
    let p_ptr = ptr32(p);
    let mut rows = Side::new(nr, nc, &p_ptr);
    let mut cols: Option<(Pattern, Vec<u32>, Side)> = None; // the transpose, built when needed
                                                            // The first phase runs from the side with more lines of at most one entry: structural
                                                            // deficiency often comes from such lines, and the searches from their side stay short.
    let mut side = {
        let rows_low = p.row_ptr().windows(2).filter(|w| w[1] - w[0] <= 1).count();
        let mut col_deg = vec![0u32; nc];
        for &j in p.col_idx() {
            col_deg[j as usize] = col_deg[j as usize].saturating_add(1);
        }
        let cols_low = col_deg.iter().filter(|&&d| d <= 1).count();
        usize::from(cols_low > rows_low)
    };
    let mut last_cost: [Option<usize>; 2] = [None, None];
    let mut work = 0usize;
    let mut phase = 0usize;
    let mut proven = false;
    while size < nr.min(nc) && work <= budget {
        let forward = phase.is_multiple_of(2);
        let (aug, cost) = if side == 0 {
            rows.phase(&p_ptr, p.col_idx(), &mut row_match, &mut col_match, forward)
        } else {
            let (t, t_ptr, st) = cols.get_or_insert_with(|| {
                let t = p.transpose();
                let t_ptr = ptr32(&t);
                let st = Side::new(nc, nr, &t_ptr);
                (t, t_ptr, st)
            });
            st.phase(t_ptr, t.col_idx(), &mut col_match, &mut row_match, forward)
        };
        phase += 1;
        work += cost;
        size += aug;
        let before = last_cost[side].replace(cost);
        if aug == 0 {
            // A phase that augments nothing proves the matching maximum: every augmenting path
            // joins a free row to a free column, so it would have been found from either side.
            proven = true;
            break;
        }
        // Stay on a side while its phases at least halve in cost (its first phase included);
        // else try the other side once, then take whichever side's last phase was cheaper.
        let shrinking = before.is_none_or(|b| 2 * cost <= b);
        if !shrinking {
            side = match last_cost[1 - side] {
                None => 1 - side,
                Some(other) if other < cost => 1 - side,
                Some(_) => side,
            };
        }
    }
    if !proven && size < nr.min(nc) {
        size = hopcroft_karp(
            p,
            &mut row_match,
            &mut col_match,
            size,
            &rows.hopeless,
            &rows.dead(),
        );
    }
    finish(row_match, col_match, size)
}

/// Hopcroft–Karp alone (greedy start, then phases): [`MatchingMethod::HopcroftKarp`].
fn hopcroft_karp_alone(p: &Pattern) -> Matching {
    let (nr, nc) = (p.nrows(), p.ncols());
    let mut row_match = vec![NIL; nr];
    let mut col_match = vec![NIL; nc];
    let size = greedy(p.row_ptr(), p.col_idx(), &mut row_match, &mut col_match);
    let size = hopcroft_karp(
        p,
        &mut row_match,
        &mut col_match,
        size,
        &vec![false; nr],
        &vec![false; nc],
    );
    finish(row_match, col_match, size)
}

fn finish(row_match: Vec<u32>, col_match: Vec<u32>, size: usize) -> Matching {
    Matching {
        row_to_col: row_match
            .into_iter()
            .map(|c| (c != NIL).then_some(c as usize))
            .collect(),
        col_to_row: col_match
            .into_iter()
            .map(|r| (r != NIL).then_some(r as usize))
            .collect(),
        size,
    }
}

/// Each row takes its first free column. Returns the number matched.
fn greedy(row_ptr: &[usize], adj: &[u32], row_match: &mut [u32], col_match: &mut [u32]) -> usize {
    let mut size = 0;
    for i in 0..row_match.len() {
        for &j in &adj[row_ptr[i]..row_ptr[i + 1]] {
            if col_match[j as usize] == NIL {
                col_match[j as usize] = i as u32;
                row_match[i] = j;
                size += 1;
                break;
            }
        }
    }
    size
}

/// Stamp of a dead target (see [`Side::stamp`]).
const DEAD: u32 = u32::MAX;

/// A depth-first search frame: the source, the target through which it was entered, and the next
/// adjacency position to scan. Keeping these on the stack (each source is entered at most once per
/// phase) saves two random-access arrays.
#[derive(Clone, Copy)]
struct Frame {
    v: u32,
    via: u32,
    cursor: u32,
}

/// The search state of one side (rows, or columns through the transpose) for Pothen–Fan phases.
/// "Source" vertices are this side's, "targets" the other side's.
struct Side {
    /// Next adjacency position of each source to test for a free target. Targets never become
    /// free again, so each source's lookahead costs O(degree) over the whole run.
    lookahead: Vec<u32>,
    /// Search id that last visited each target, or [`DEAD`] for a target in a closed alternating
    /// region without a free target (never on an augmenting path).
    stamp: Vec<u32>,
    search: u32,
    /// Free sources with no augmenting path, for good.
    hopeless: Vec<bool>,
    stack: Vec<Frame>,
    touched: Vec<u32>,
}

impl Side {
    fn new(nsrc: usize, ndst: usize, ptr: &[u32]) -> Self {
        Side {
            lookahead: ptr[..nsrc].to_vec(),
            stamp: vec![0; ndst],
            search: 0,
            hopeless: vec![false; nsrc],
            stack: Vec::new(),
            touched: Vec::new(),
        }
    }

    /// The dead targets.
    fn dead(&self) -> Vec<bool> {
        self.stamp.iter().map(|&s| s == DEAD).collect()
    }

    /// One Pothen–Fan phase: a depth-first search from every free, non-hopeless source, each
    /// target visited at most once per phase, lookahead first. Returns (augmentations, edge scans).
    fn phase(
        &mut self,
        ptr: &[u32],
        adj: &[u32],
        src_mate: &mut [u32],
        dst_mate: &mut [u32],
        forward: bool,
    ) -> (usize, usize) {
        let nsrc = src_mate.len();
        if self.search as usize + nsrc + 2 >= DEAD as usize {
            for st in self.stamp.iter_mut() {
                if *st != DEAD {
                    *st = 0;
                }
            }
            self.search = 0;
        }
        let phase_start = self.search + 1;
        let (mut aug, mut work) = (0usize, 0usize);
        let start = |u: usize| if forward { ptr[u] } else { ptr[u + 1] };
        let at = |i: u32| adj[i as usize];
        for r in 0..nsrc {
            if src_mate[r] != NIL || self.hopeless[r] {
                continue;
            }
            self.search += 1;
            let search = self.search;
            let mut blocked = false;
            let mut success = false;
            self.stack.clear();
            self.touched.clear();
            self.stack.push(Frame {
                v: r as u32,
                via: NIL,
                cursor: start(r),
            });
            while let Some(frame) = self.stack.last_mut() {
                let u = frame.v as usize;
                let end = ptr[u + 1];
                let mut free = NIL;
                while self.lookahead[u] < end {
                    let c = at(self.lookahead[u]);
                    self.lookahead[u] += 1;
                    work += 1;
                    if dst_mate[c as usize] == NIL && self.stamp[c as usize] != DEAD {
                        free = c;
                        break;
                    }
                }
                if free != NIL {
                    // u takes `free`; each source on the stack takes the target through which
                    // the next one was entered.
                    let mut c = free;
                    for f in self.stack.iter().rev() {
                        src_mate[f.v as usize] = c;
                        dst_mate[c as usize] = f.v;
                        c = f.via;
                    }
                    success = true;
                    break;
                }
                let mut next = NIL;
                loop {
                    let pos = if forward {
                        if frame.cursor >= end {
                            break;
                        }
                        frame.cursor += 1;
                        frame.cursor - 1
                    } else {
                        if frame.cursor <= ptr[u] {
                            break;
                        }
                        frame.cursor -= 1;
                        frame.cursor
                    };
                    let c = at(pos);
                    work += 1;
                    let st = self.stamp[c as usize];
                    if st >= phase_start {
                        // Dead, or visited in this phase by another search: one that
                        // augmented, or one that failed but was itself blocked (a cleanly
                        // failed search's targets are dead already). Either may have changed
                        // or hidden the region beyond, so this search proves nothing if it
                        // fails. (Counting only augmenting searches as blockers marked live
                        // rows hopeless: found with the first phase from the columns.)
                        if st != DEAD && st != search {
                            blocked = true;
                        }
                        continue;
                    }
                    self.stamp[c as usize] = search;
                    self.touched.push(c);
                    next = c;
                    break;
                }
                if next == NIL {
                    self.stack.pop();
                    continue;
                }
                let w = dst_mate[next as usize];
                debug_assert!(w != NIL, "lookahead saw every target of u matched");
                let (b, e) = (ptr[w as usize], ptr[w as usize + 1]);
                let (b, e) = (b as usize, e as usize);
                // w's targets are tested one by one next: ask for their mates and stamps now so
                // that the cache misses overlap (the kernel is memory-latency bound).
                for &x in &adj[(self.lookahead[w as usize] as usize).max(b)..e] {
                    crate::prefetch::read(dst_mate, x as usize);
                    crate::prefetch::read(&self.stamp, x as usize);
                }
                self.stack.push(Frame {
                    v: w,
                    via: next,
                    cursor: if forward { b as u32 } else { e as u32 },
                });
            }
            if success {
                aug += 1;
            } else if !blocked {
                // A closed region without a free target: dead for good. (Only the searches of
                // this phase that augmented or were blocked leave live stamps, and meeting
                // either blocks.)
                for &c in &self.touched {
                    self.stamp[c as usize] = DEAD;
                }
                self.hopeless[r] = true;
            }
        }
        (aug, work)
    }
}

/// Hopcroft–Karp phases from the given matching, skipping hopeless rows and dead columns.
/// Returns the new size.
fn hopcroft_karp(
    p: &Pattern,
    row_match: &mut [u32],
    col_match: &mut [u32],
    mut size: usize,
    hopeless: &[bool],
    dead: &[bool],
) -> usize {
    let nr = p.nrows();
    let (row_ptr, adj) = (p.row_ptr(), p.col_idx());
    let mut dist = vec![NIL; nr];
    let mut queue: Vec<u32> = Vec::with_capacity(nr);
    let mut cursor = vec![0usize; nr];
    let mut stack: Vec<u32> = Vec::new();
    loop {
        queue.clear();
        for i in 0..nr {
            if row_match[i] == NIL && !hopeless[i] {
                dist[i] = 0;
                queue.push(i as u32);
            } else {
                dist[i] = NIL;
            }
        }
        if queue.is_empty() {
            return size;
        }
        let mut limit = NIL;
        let mut head = 0;
        while head < queue.len() {
            let u = queue[head] as usize;
            head += 1;
            if dist[u] >= limit {
                continue;
            }
            for &v in &adj[row_ptr[u]..row_ptr[u + 1]] {
                if dead[v as usize] {
                    continue;
                }
                let w = col_match[v as usize];
                if w == NIL {
                    if limit == NIL {
                        limit = dist[u] + 1;
                    }
                } else if dist[w as usize] == NIL {
                    dist[w as usize] = dist[u] + 1;
                    queue.push(w);
                }
            }
        }
        if limit == NIL {
            return size;
        }
        cursor.copy_from_slice(&row_ptr[..nr]);
        for r in 0..nr {
            if row_match[r] != NIL || dist[r] != 0 {
                continue;
            }
            stack.clear();
            stack.push(r as u32);
            while let Some(&top) = stack.last() {
                let u = top as usize;
                if cursor[u] < row_ptr[u + 1] {
                    let v = adj[cursor[u]];
                    cursor[u] += 1;
                    if dead[v as usize] {
                        continue;
                    }
                    let w = col_match[v as usize];
                    if w == NIL {
                        for &x in stack.iter() {
                            let c = adj[cursor[x as usize] - 1];
                            row_match[x as usize] = c;
                            col_match[c as usize] = x;
                        }
                        size += 1;
                        break;
                    } else if dist[w as usize] != NIL
                        && dist[w as usize] == dist[u] + 1
                        && dist[w as usize] < limit
                    {
                        stack.push(w);
                    }
                } else {
                    dist[u] = NIL;
                    stack.pop();
                }
            }
        }
    }
}

/// The term rank (structural rank) of `p`: the size of a maximum matching, i.e. the largest
/// number of nonzeros no two in one row or column (NASA CR-169360, Chapter III Appendix A).
///
/// The term rank bounds the numerical rank from above for every choice of values on the pattern,
/// and equals it for generic values. O(nnz · √(nrows + ncols)).
pub fn term_rank(p: &Pattern) -> usize {
    maximum_matching(p, &MatchingOptions::default()).size
}

/// A König–Hall witness of a row deficiency: the rows reachable by alternating paths from the
/// unmatched rows of a maximum matching `m` of `p`, and their neighbourhood. Every neighbour
/// column is matched into the row set, so `rows.len() − cols.len()` equals the number of
/// unmatched rows — the "dilation" of Lin's structural-controllability theorem.
///
/// O(nnz + nrows + ncols).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct DilationOutcome {
    /// Rows (0-based) of the deficient set, sorted.
    pub rows: Vec<usize>,
    /// Their neighbour columns (0-based), sorted; fewer than `rows`.
    pub cols: Vec<usize>,
}

/// Computes the [`DilationOutcome`] witness for a maximum matching `m` of `p`; `None` when `m` matches
/// every row. The caller must pass a *maximum* matching for the witness to be tight.
pub fn dilation_witness(p: &Pattern, m: &Matching) -> Option<DilationOutcome> {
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
            let v = v as usize;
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
    Some(DilationOutcome {
        rows: (0..p.nrows()).filter(|&i| row_seen[i]).collect(),
        cols: (0..p.ncols()).filter(|&j| col_seen[j]).collect(),
    })
}
