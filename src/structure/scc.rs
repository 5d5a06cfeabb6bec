//! Strongly connected components and the block-triangular permutation of a square pattern.

use super::{Pattern, StructureError};

/// The strongly connected components of the digraph of a square matrix, in an order that makes
/// the permuted matrix block **lower** triangular.
///
/// # Edge convention
/// State-space convention: the digraph of `A` has an edge `j → i` when `a_ij ≠ 0` (state `j`
/// drives state `i` in `ẋ = A x`). The blocks are listed in topological order of the
/// condensation (upstream first), so for every nonzero `a_ij`, `block_of[i] ≥ block_of[j]`:
/// with `P` the permutation that lists the blocks in order, `P A Pᵀ` is block lower triangular
/// and the eigenvalues of `A` are the union of those of its diagonal blocks (Chapter II §III,
/// Table II of NASA CR-169360).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scc {
    /// `block_of[v]` is the index of the component holding state `v`.
    pub block_of: Vec<usize>,
    /// Block `k` is `members[offsets[k]..offsets[k + 1]]` (one allocation for all blocks, so a
    /// matrix of 10⁶ singleton blocks costs no 10⁶ allocations).
    offsets: Vec<usize>,
    /// The states grouped by block in block order, increasing within each block.
    members: Vec<usize>,
}

impl Scc {
    /// The states (0-based, increasing) of block `k`.
    #[track_caller]
    pub fn block(&self, k: usize) -> &[usize] {
        &self.members[self.offsets[k]..self.offsets[k + 1]]
    }

    /// The blocks in block-lower-triangular order.
    pub fn blocks(&self) -> impl ExactSizeIterator<Item = &[usize]> + '_ {
        self.offsets.windows(2).map(|w| &self.members[w[0]..w[1]])
    }

    /// The blocks as owned lists (for output).
    pub fn to_vecs(&self) -> Vec<Vec<usize>> {
        self.blocks().map(<[usize]>::to_vec).collect()
    }

    /// The permutation (new position → old state) listing the blocks in order, each block's
    /// states in increasing order.
    pub fn permutation(&self) -> &[usize] {
        &self.members
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Whether there is no component (the 0 × 0 matrix).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Source components: blocks with no edge entering them from another block (no nonzero
    /// `a_ij` with `i` inside and `j` outside). Every state is reachable from a source component.
    pub fn source_blocks(&self, a: &Pattern) -> Vec<usize> {
        let mut has_entry = vec![false; self.len()];
        for i in 0..a.nrows() {
            let bi = self.block_of[i];
            if a.row(i).iter().any(|&j| self.block_of[j as usize] != bi) {
                has_entry[bi] = true;
            }
        }
        (0..self.len()).filter(|&b| !has_entry[b]).collect()
    }
}

/// How [`strongly_connected_components`] searches. Every method returns the same partition
/// into components, listed in *a* valid block-lower-triangular order; when the condensation has
/// more than one topological order, different methods may list unrelated blocks differently.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SccMethod {
    /// [`SccMethod::CoreFirst`] from order [`CORE_FIRST_MIN_ORDER`] on, [`SccMethod::Dfs`] below.
    #[default]
    Auto,
    /// Pearce's depth-first search over every vertex.
    Dfs,
    /// Find a large strongly connected core by streaming sweeps first, then run Pearce's search
    /// on the digraph with the core collapsed to one vertex (at any order; for tests and benches).
    CoreFirst,
}

/// Options of [`strongly_connected_components`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct SccOptions {
    /// The search (default [`SccMethod::Auto`]).
    pub method: SccMethod,
}

impl SccOptions {
    /// With another search method.
    pub fn with_method(mut self, method: SccMethod) -> Self {
        self.method = method;
        self
    }
}

/// The most sweeps of either kind the core search makes for one pivot.
pub const CORE_SWEEP_LIMIT: usize = 12;

/// The order from which [`SccMethod::Auto`] looks for a strongly connected core first. Below it
/// the pattern's arrays fit in the L2 cache and the plain search is as fast (measured 0.5 ms
/// either way at n = 10⁴).
pub const CORE_FIRST_MIN_ORDER: usize = 1 << 15;

/// Strongly connected components of the digraph of the square pattern `a` (edge `j → i` when
/// `a_ij ≠ 0`), listed so that `P A Pᵀ` is block lower triangular.
///
/// # Algorithm
/// Pearce's space-efficient variant of Tarjan's algorithm (one `u32` rank per vertex instead of
/// Tarjan's index, low-link and on-stack flag), written iteratively with an explicit stack (no
/// recursion, so `n = 10⁶` chains do not overflow the call stack). It runs over the rows of
/// `a`, i.e. on the *reversed* digraph (`i → j` for `a_ij ≠ 0`); Tarjan-type algorithms emit a
/// component only after every component it reaches, and on the reversed digraph those are the
/// components upstream of it, so the emission order is already the topological order of the
/// original digraph — no transpose is needed. The member lists are filled by one counting pass,
/// so they come out sorted without a sort.
///
/// From order [`CORE_FIRST_MIN_ORDER`] on, a strongly connected *core* is found first (see
/// [`SccMethod::CoreFirst`]). From a pivot `p`, the set `F` reached from `p` is grown by push
/// sweeps over the rows (each marked vertex expanded once), then the vertices of `F` that
/// reach `p` are marked by pull sweeps (a vertex is marked when one of its successors is). The
/// sweeps alternate between ascending and descending index order, start at the pivot's word and
/// wrap around (so a cycle through the pivot closes in one sweep in either direction), and are
/// Gauss–Seidel: a mark made early in a sweep is used later in the same sweep. Every marked
/// vertex is reached from `p` and reaches `p`, so the core `M` lies inside `p`'s component even
/// when the sweeps stop early: the push sweeps when one adds nothing, the pull sweeps when one
/// adds nothing, when two in a row add less than 1/64 of the core, or after
/// [`CORE_SWEEP_LIMIT`] sweeps. Collapsing a strongly connected set to one vertex keeps every
/// component and the condensation, so Pearce's search then runs on the collapsed digraph, the
/// core's successors being the deduplicated edges leaving it — or, when both sweeps converged
/// (`M` is the whole component and `F` is closed), none: the search starts from `F \ M`, whose
/// components are all downstream of the core (see `pearce_collapsed`).
///
/// This is the forward–backward idea of Fleischer, Hendrickson and Pinar, with streaming
/// sweeps instead of breadth-first searches (no transpose is needed), used as in Hong, Rodia
/// and Olukotun for the giant component that sparse digraphs with a few nonzeros a row have.
/// The sweeps stream through the rows and their marks (one bit a vertex) stay in cache, while
/// the depth-first search is a chain of dependent cache misses once the pattern leaves the
/// cache. Pivot candidates are the successors of the longest of 64 evenly spaced rows (a
/// successor has an entering edge, so it is no source singleton); a second candidate is tried
/// only when the first reached fewer than n/16 vertices, and the core is used when it holds at
/// least n/16. Otherwise the plain search runs after the wasted sweeps (a lower bidiagonal
/// pattern: 9.6 → 10.3 ms at n = 10⁶).
///
/// # Complexity
/// O(n + nnz) time for the search; the sweeps add at most [`CORE_SWEEP_LIMIT`] pull sweeps
/// over the rows not yet marked, n/64-word scans for each push sweep, and one pass over the
/// rows, per pivot (two pivots at most). Memory: 4 bytes per vertex plus the explicit stacks
/// (8 bytes a frame when nnz < 2³¹: the row pointers are then copied to `u32`) and three bits
/// per vertex for the sweeps. Measured (criterion, `structure -- scc`, this machine): with 5
/// random nonzeros a row 0.42 / 3.8 / 53 ms at n = 10⁴ / 10⁵ / 10⁶, against 0.40 / 6.4 /
/// 239 ms for the plain search (which at 10⁶ waits about one memory latency, 160 ns here, for
/// every vertex it enters); one cycle through 10⁶ states 16 ms either way; the 7-point
/// Laplacian of a 100³ grid 21 ms against 54 ms.
///
/// # Errors
/// [`StructureError::NotSquare`] when `a` is not square, [`StructureError::TooLarge`] for
/// n ≥ 2³¹ − 1 (a flag lives in the top bit of the vertex number of a DFS frame, and the
/// collapsed core takes the number n).
///
/// # References
/// R. Tarjan, "Depth-first search and linear graph algorithms", SIAM J. Comput. 1 (1972);
/// D. J. Pearce, "A space-efficient algorithm for finding strongly connected components",
/// Inf. Process. Lett. 116 (2016); L. Fleischer, B. Hendrickson, A. Pinar, "On identifying
/// strongly connected components in parallel", IPDPS Workshops (2000); S. Hong, N. C. Rodia,
/// K. Olukotun, "On fast parallel detection of strongly connected components (SCC) in
/// small-world graphs", SC'13 (2013); NASA CR-169360 Chapter II §III (Fig. 3, Tables I–II).
///
/// # Examples
/// ```
/// use flexspace::structure::{Pattern, strongly_connected_components};
/// // 0 → 1 → 2 → 1 (a_10, a_21, a_12 nonzero)
/// let a = Pattern::from_entries(3, 3, [(1, 0), (2, 1), (1, 2)]).unwrap();
/// let scc = strongly_connected_components(&a, &Default::default()).unwrap();
/// assert_eq!(scc.to_vecs(), vec![vec![0], vec![1, 2]]);
/// ```
pub fn strongly_connected_components(
    a: &Pattern,
    opts: &SccOptions,
) -> Result<Scc, StructureError> {
    let method = opts.method;
    if !a.is_square() {
        return Err(StructureError::NotSquare {
            what: "matrix of the digraph",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    let n = a.nrows();
    if n == 0 {
        return Ok(Scc {
            block_of: vec![],
            offsets: vec![0],
            members: vec![],
        });
    }
    if n >= (1usize << 31) - 1 {
        // the DFS frames keep a flag in the top bit of the vertex number; the core is vertex n
        return Err(StructureError::TooLarge { nrows: n, ncols: n });
    }
    let core_first = match method {
        SccMethod::Auto => n >= CORE_FIRST_MIN_ORDER,
        SccMethod::Dfs => false,
        SccMethod::CoreFirst => true,
    };
    let col_idx = a.col_idx();
    let rows = Rows {
        row_ptr: a.row_ptr(),
        col_idx,
    };
    // The sweeps stream the row pointers as they are; a core found, the search runs on what
    // is left of the digraph (little, where the core is large).
    let core = if core_first { find_core(rows, n) } else { None };
    let rindex = match core {
        Some((core, _attempt)) => pearce_collapsed(rows, n, &core),
        // With nnz < 2³¹ the plain search copies the row pointers to u32 (half the cache
        // footprint, and 8-byte DFS frames): measured 18 % faster on a random 10⁶ pattern.
        None if a.nnz() < (1usize << 31) => {
            let row_ptr: Vec<u32> = a.row_ptr().iter().map(|&p| p as u32).collect();
            let g = Rows {
                row_ptr: &row_ptr[..],
                col_idx,
            };
            pearce(&Plain(g), n, 0..n)
        }
        None => pearce(&Plain(rows), n, 0..n),
    };
    let comp = rindex.iter().copied().min().unwrap_or(0).wrapping_sub(1);
    // Component k (in emission order) has number n − 1 − k.
    let last = comp.wrapping_add(1) as usize; // smallest number used
    let count = n - last;
    let block_of: Vec<usize> = rindex.iter().map(|&r| n - 1 - r as usize).collect();
    let mut offsets = vec![0usize; count + 1];
    for &b in &block_of {
        offsets[b + 1] += 1;
    }
    for k in 0..count {
        offsets[k + 1] += offsets[k];
    }
    let mut next = offsets.clone();
    let mut members = vec![0usize; n];
    for (v, &b) in block_of.iter().enumerate() {
        members[next[b]] = v;
        next[b] += 1;
    }
    Ok(Scc {
        block_of,
        offsets,
        members,
    })
}

/// A row-pointer type for the search: `u32` (compact) or `usize`.
trait RowPtr: Copy {
    fn get(self) -> usize;
    fn from_usize(x: usize) -> Self;
}
impl RowPtr for u32 {
    #[inline(always)]
    fn get(self) -> usize {
        self as usize
    }
    #[inline(always)]
    fn from_usize(x: usize) -> Self {
        x as u32
    }
}
impl RowPtr for usize {
    #[inline(always)]
    fn get(self) -> usize {
        self
    }
    #[inline(always)]
    fn from_usize(x: usize) -> Self {
        x
    }
}

/// A fixed-size bit set with word access (the sweeps skip 64 settled vertices a word). Written
/// by hand: twenty lines, and the sweeps need the raw words a bit-set crate hides or wraps.
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Self {
        Bits(vec![0; n.div_ceil(64)])
    }
    #[inline(always)]
    fn get(&self, i: usize) -> bool {
        (self.0[i >> 6] >> (i & 63)) & 1 != 0
    }
    #[inline(always)]
    fn set(&mut self, i: usize) {
        self.0[i >> 6] |= 1 << (i & 63);
    }
    /// The members, increasing.
    fn ones(&self) -> impl Iterator<Item = usize> + '_ {
        set_bits(self.0.iter().copied())
    }
    /// The members not in `other` (a set of the same size), increasing.
    fn minus<'a>(&'a self, other: &'a Bits) -> impl Iterator<Item = usize> + 'a {
        debug_assert_eq!(self.0.len(), other.0.len());
        set_bits(self.0.iter().zip(&other.0).map(|(&a, &b)| a & !b))
    }
}

/// The rows of a pattern as a successor list.
#[derive(Clone, Copy)]
struct Rows<'a, P> {
    row_ptr: &'a [P],
    col_idx: &'a [u32],
}

impl<P: RowPtr> Rows<'_, P> {
    #[inline(always)]
    fn row(&self, v: usize) -> &[u32] {
        &self.col_idx[self.row_ptr[v].get()..self.row_ptr[v + 1].get()]
    }
}

/// Word indices in ascending or descending cyclic order from word `start` (a sweep begins
/// where the pivot's marks are: a cycle through the pivot then closes in one sweep in either
/// direction of the index order, wrap-around included).
fn word_order(words: usize, descending: bool, start: usize) -> impl Iterator<Item = usize> {
    (0..words).map(move |k| {
        if descending {
            (start + words - k) % words
        } else {
            (start + k) % words
        }
    })
}

/// Lowest (ascending sweep) or highest (descending) set bit of a nonzero word.
#[inline(always)]
fn pick_bit(word: u64, descending: bool) -> usize {
    if descending {
        63 - word.leading_zeros() as usize
    } else {
        word.trailing_zeros() as usize
    }
}

/// Whether the pull sweeps should stop after a sweep that added `added` (and the sweep before
/// it `before`, in the other direction) to a set of `size`.
fn pull_done(sweep: usize, before: usize, added: usize, size: usize) -> bool {
    added == 0
        || (sweep >= 1 && (before + added).saturating_mul(64) < size)
        || sweep + 1 >= CORE_SWEEP_LIMIT
}

/// A strongly connected set found by [`core_set`].
struct Core {
    /// The members.
    m: Bits,
    /// Their number (0 when the set reached from the pivot was too small to look further).
    size: usize,
    /// The set reached from the pivot (all of it when `complete`).
    reached: Bits,
    /// Whether both sweeps converged: `reached` is closed under successors and `m` is the
    /// pivot's whole component.
    complete: bool,
}

/// A strongly connected set containing `p` (see [`strongly_connected_components`]). When the
/// set reached from `p` has fewer than `min` vertices it is no use as a core: the pull sweeps
/// are skipped and the size is 0.
fn core_set<P: RowPtr>(g: Rows<'_, P>, n: usize, p: usize, min: usize) -> Core {
    let words = n.div_ceil(64);
    // F: reached from p (push sweeps; each vertex expanded once).
    let mut f = Bits::new(n);
    let mut expanded = Bits::new(n);
    f.set(p);
    let mut nf = 1;
    let mut closed = false;
    for sweep in 0..CORE_SWEEP_LIMIT {
        let descending = sweep % 2 == 1;
        let mut added = 0;
        for wi in word_order(words, descending, p / 64) {
            loop {
                let pending = f.0[wi] & !expanded.0[wi];
                if pending == 0 {
                    break;
                }
                let v = wi * 64 + pick_bit(pending, descending);
                expanded.set(v);
                for &w in g.row(v) {
                    let w = w as usize;
                    if !f.get(w) {
                        f.set(w);
                        added += 1;
                    }
                }
            }
        }
        nf += added;
        // An idle push sweep costs n/64 word reads only: stop when nothing was added (then
        // every mark made before the sweep was expanded in it: the set is closed).
        if added == 0 {
            closed = true;
            break;
        }
    }
    if nf < min {
        return Core {
            m: Bits::new(0),
            size: 0,
            reached: f,
            complete: false,
        };
    }
    // M: the vertices of F that reach p (pull sweeps).
    let mut m = Bits::new(n);
    m.set(p);
    let mut nm = 1;
    let mut before = 0;
    let mut converged = false;
    for sweep in 0..CORE_SWEEP_LIMIT {
        let descending = sweep % 2 == 0;
        let mut added = 0;
        for wi in word_order(words, descending, p / 64) {
            let mut cand = f.0[wi] & !m.0[wi];
            while cand != 0 {
                let bit = pick_bit(cand, descending);
                cand &= !(1u64 << bit);
                let v = wi * 64 + bit;
                if g.row(v).iter().any(|&w| m.get(w as usize)) {
                    m.set(v);
                    added += 1;
                }
            }
        }
        nm += added;
        if nm == nf {
            converged = true; // all of F reaches p
            break;
        }
        if pull_done(sweep, before, added, nm) {
            // No vertex of F outside M has a successor in M: M is all of F that reaches p.
            converged = added == 0;
            break;
        }
        before = added;
    }
    Core {
        m,
        size: nm,
        reached: f,
        complete: closed && converged,
    }
}

/// A core of at least n/16 vertices (and the attempt, 0 or 1, that found it), or `None`.
fn find_core<P: RowPtr>(g: Rows<'_, P>, n: usize) -> Option<(Core, usize)> {
    let min = (n / 16).max(2);
    // Pivot candidates: the successors (other than themselves) of 64 evenly spaced rows,
    // longest row first. A successor has an entering edge, so it is no source singleton.
    let step = n.div_ceil(64).max(1);
    let mut samples: Vec<usize> = (0..n).step_by(step).collect();
    samples.sort_by_key(|&v| std::cmp::Reverse(g.row(v).len()));
    let mut candidates = samples.iter().map(|&v| {
        g.row(v)
            .iter()
            .map(|&w| w as usize)
            .find(|&w| w != v)
            .unwrap_or(v)
    });
    // A second pivot only when the first reached little (it sat in a small downstream part):
    // when it reached much but its component is small, the pattern has no large core to find
    // cheaply (a triangular pattern, say), and the plain search runs.
    for attempt in 0..2 {
        let pivot = candidates.next()?;
        let core = core_set(g, n, pivot, min);
        if core.size >= min {
            return Some((core, attempt));
        }
        if core.size > 0 {
            break;
        }
    }
    None
}

/// The positions of the set bits of a sequence of words, increasing.
fn set_bits(words: impl Iterator<Item = u64>) -> impl Iterator<Item = usize> {
    words.enumerate().flat_map(|(wi, word)| {
        let mut bits = word;
        std::iter::from_fn(move || {
            (bits != 0).then(|| {
                let v = wi * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                v
            })
        })
    })
}

/// The successor lists Pearce's search runs on.
trait Succ {
    /// The position type of the DFS frames (`u32` when every position fits).
    type Pos: RowPtr;
    /// Position range of vertex `v`'s successors.
    fn range(&self, v: usize) -> (usize, usize);
    /// The successor at position `pos` of vertex `v`.
    fn target(&self, v: usize, pos: usize) -> usize;
    /// Prefetch the ranks and rows of `w`'s successors.
    fn prefetch(&self, w: usize, rindex: &[u32]);
    /// The search vertex standing for vertex `v` (its core, when collapsed).
    fn vertex(&self, v: usize) -> usize;
}

struct Plain<'a, P>(Rows<'a, P>);

impl<P: RowPtr> Succ for Plain<'_, P> {
    type Pos = P;
    #[inline(always)]
    fn range(&self, v: usize) -> (usize, usize) {
        (self.0.row_ptr[v].get(), self.0.row_ptr[v + 1].get())
    }
    #[inline(always)]
    fn target(&self, _v: usize, pos: usize) -> usize {
        self.0.col_idx[pos] as usize
    }
    #[inline(always)]
    fn prefetch(&self, w: usize, rindex: &[u32]) {
        // w's successors are examined next: asking now for their ranks and row pointers
        // overlaps the cache misses (the search is memory-latency bound).
        for &x in self.0.row(w) {
            crate::prefetch::read(rindex, x as usize);
            crate::prefetch::read(self.0.row_ptr, x as usize);
        }
    }
    #[inline(always)]
    fn vertex(&self, v: usize) -> usize {
        v
    }
}

/// The digraph with the core `m` collapsed to vertex `n`, whose successors are `out`.
struct Collapsed<'a, 'b, P> {
    g: Rows<'a, P>,
    n: usize,
    m: &'b Bits,
    out: Vec<u32>,
}

impl<P: RowPtr> Succ for Collapsed<'_, '_, P> {
    type Pos = P;
    // Every vertex but the core's is the plain digraph's.
    #[inline(always)]
    fn range(&self, v: usize) -> (usize, usize) {
        if v == self.n {
            (0, self.out.len())
        } else {
            Plain(self.g).range(v)
        }
    }
    #[inline(always)]
    fn target(&self, v: usize, pos: usize) -> usize {
        let w = if v == self.n {
            self.out[pos] as usize
        } else {
            Plain(self.g).target(v, pos)
        };
        self.vertex(w)
    }
    #[inline(always)]
    fn prefetch(&self, w: usize, rindex: &[u32]) {
        if w != self.n {
            Plain(self.g).prefetch(w, rindex);
        }
    }
    #[inline(always)]
    fn vertex(&self, v: usize) -> usize {
        if self.m.get(v) {
            self.n
        } else {
            v
        }
    }
}

/// Pearce's search on the digraph with the core collapsed to one vertex; the core's members get
/// the core's number.
///
/// When the core is complete (its whole component, and the reached set `F` closed under
/// successors), the edges leaving it all end in `F \ M`, which is itself closed under successors
/// (an edge from it into `M` would put its tail in the component). The search then starts from
/// `F \ M` first: those components are finished before the core is first reached, so the core
/// needs no successor list and its members' rows are never read again. Otherwise the core's
/// successors are the deduplicated edges leaving it.
fn pearce_collapsed<P: RowPtr>(g: Rows<'_, P>, n: usize, core: &Core) -> Vec<u32> {
    let m = &core.m;
    let mut out: Vec<u32> = Vec::new();
    if !core.complete {
        for v in m.ones() {
            out.extend(g.row(v).iter().filter(|&&w| !m.get(w as usize)));
        }
        out.sort_unstable();
        out.dedup();
    }
    let c = Collapsed { g, n, m, out };
    let mut rindex = if core.complete {
        pearce(&c, n + 1, core.reached.minus(m).chain(0..n))
    } else {
        pearce(&c, n + 1, 0..n)
    };
    // Numbers were counted down from n; the core (at least two members) makes the count of
    // components at most n − 1, so one less keeps them within 0..n as the plain search's.
    // (The core's members were never searched and hold 0: they are overwritten below.)
    for r in &mut rindex {
        *r = r.wrapping_sub(1);
    }
    let number = rindex[n];
    rindex.truncate(n);
    for v in m.ones() {
        rindex[v] = number;
    }
    rindex
}

/// Pearce's algorithm over `size` search vertices, started in turn from the search vertices of
/// `starts` (every search vertex must stand for one of them); returns each search vertex's
/// component number, counted down from `size − 1` in emission order.
fn pearce<S: Succ>(g: &S, size: usize, starts: impl Iterator<Item = usize>) -> Vec<u32> {
    // rindex[v]: 0 = unvisited; 1.. = visit rank while active; once v's component is done,
    // the component's number counted down (always above every active rank).
    let mut rindex = vec![0u32; size];
    let mut index: u32 = 1;
    let mut comp: u32 = (size - 1) as u32;
    let mut waiting: Vec<u32> = Vec::new(); // Pearce's stack of finished non-roots
                                            // Call stack frames: (vertex | NON_ROOT, next edge position): 8 bytes with u32 positions.
    const NON_ROOT: u32 = 1 << 31;
    let mut call: Vec<(u32, S::Pos)> = Vec::new();
    for v0 in starts {
        let start = g.vertex(v0);
        if rindex[start] != 0 {
            continue;
        }
        rindex[start] = index;
        index += 1;
        call.push((start as u32, S::Pos::from_usize(g.range(start).0)));
        while let Some(frame) = call.last_mut() {
            let v = (frame.0 & !NON_ROOT) as usize;
            let pos = frame.1.get();
            if pos < g.range(v).1 {
                let w = g.target(v, pos);
                frame.1 = S::Pos::from_usize(pos + 1);
                if rindex[w] == 0 {
                    rindex[w] = index;
                    index += 1;
                    g.prefetch(w, &rindex);
                    call.push((w as u32, S::Pos::from_usize(g.range(w).0)));
                } else if rindex[w] < rindex[v] {
                    rindex[v] = rindex[w];
                    frame.0 |= NON_ROOT;
                }
                continue;
            }
            let (state, _) = call.pop().expect("frame");
            if state & NON_ROOT == 0 {
                index -= 1;
                while let Some(&top) = waiting.last() {
                    if rindex[v] > rindex[top as usize] {
                        break;
                    }
                    waiting.pop();
                    rindex[top as usize] = comp;
                    index -= 1;
                }
                rindex[v] = comp;
                comp = comp.wrapping_sub(1);
            } else {
                waiting.push(v as u32);
            }
            if let Some(parent) = call.last_mut() {
                let u = (parent.0 & !NON_ROOT) as usize;
                if rindex[v] < rindex[u] {
                    rindex[u] = rindex[v];
                    parent.0 |= NON_ROOT;
                }
            }
        }
    }
    rindex
}

/// Checks that `scc` is a valid block-lower-triangular decomposition of `a`: every state in
/// exactly one block, and `block_of[i] ≥ block_of[j]` for every nonzero `a_ij`.
/// (Strong connectivity inside each block is checked separately in the tests.)
///
/// # Errors
/// [`StructureError::AboveTheBlocks`] naming the first offending entry.
pub fn check_block_lower_triangular(a: &Pattern, scc: &Scc) -> Result<(), StructureError> {
    for (row, col) in a.entries() {
        if scc.block_of[row] < scc.block_of[col] {
            return Err(StructureError::AboveTheBlocks {
                row,
                col,
                row_block: scc.block_of[row],
                col_block: scc.block_of[col],
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(a: &Pattern) -> Rows<'_, usize> {
        Rows {
            row_ptr: a.row_ptr(),
            col_idx: a.col_idx(),
        }
    }

    /// A cycle 0 → 1 → … → n−1 → 0 of the rows' digraph, relabelled by `label`.
    fn cycle(n: usize, label: impl Fn(usize) -> usize) -> Pattern {
        Pattern::from_entries(n, n, (0..n).map(|i| (label(i), label((i + 1) % n)))).unwrap()
    }

    fn shuffle(n: usize, seed: u64) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        let mut s = seed;
        for i in (1..n).rev() {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            p.swap(i, (s >> 33) as usize % (i + 1));
        }
        p
    }

    #[test]
    fn an_ordered_cycle_is_one_complete_core_in_either_direction() {
        let n = 5000;
        for a in [cycle(n, |i| i), cycle(n, |i| n - 1 - i)] {
            let (core, attempt) = find_core(rows(&a), n).expect("core");
            assert_eq!((core.size, core.complete, attempt), (n, true, 0));
            let scc = strongly_connected_components(
                &a,
                &SccOptions::default().with_method(SccMethod::CoreFirst),
            )
            .unwrap();
            assert_eq!(scc.len(), 1);
        }
    }

    #[test]
    fn a_shuffled_cycle_leaves_a_partial_core_and_the_answer_is_unchanged() {
        // A shuffled cycle through every vertex, and a hub (vertex 0) pointing to every vertex:
        // the push sweeps from the hub close at once, but the pull sweeps follow the cycle only
        // while its labels keep the sweep's order, so the sweep limit stops the core short of
        // the cycle and the search runs with the core's out-list.
        let n = 3000;
        let perm = shuffle(n, 11);
        let mut e: Vec<(usize, usize)> = (0..n).map(|i| (perm[i], perm[(i + 1) % n])).collect();
        e.extend((1..n).map(|j| (0, j)));
        let a = Pattern::from_entries(n, n, e).unwrap();
        let g = rows(&a);
        let core = core_set(g, n, 0, 2);
        assert!(
            !core.complete,
            "the pull sweeps must not converge in {CORE_SWEEP_LIMIT} sweeps"
        );
        assert!(
            core.size >= 2 && core.size < n / 2,
            "partial core of {}",
            core.size
        );
        let r = pearce_collapsed(g, n, &core);
        assert!(r.iter().all(|&x| x == r[0]), "one component");
        assert_eq!(
            strongly_connected_components(
                &a,
                &SccOptions::default().with_method(SccMethod::CoreFirst)
            )
            .unwrap()
            .len(),
            1
        );
    }

    #[test]
    fn a_two_state_core_of_a_small_pattern() {
        // fuzz target pattern_invariants: the core's unsearched members held rank 0, and the
        // renumbering underflowed in debug builds
        let a = Pattern::from_entries(36, 36, [(0, 5), (5, 0), (0, 0)]).unwrap();
        let core = strongly_connected_components(
            &a,
            &SccOptions::default().with_method(SccMethod::CoreFirst),
        )
        .unwrap();
        let dfs =
            strongly_connected_components(&a, &SccOptions::default().with_method(SccMethod::Dfs))
                .unwrap();
        assert_eq!(core.len(), 35);
        let sorted = |s: &Scc| {
            let mut b = s.to_vecs();
            b.sort();
            b
        };
        assert_eq!(sorted(&core), sorted(&dfs));
        assert!(check_block_lower_triangular(&a, &core).is_ok());
    }

    #[test]
    fn a_triangular_pattern_has_no_core_and_falls_back() {
        let n = 5000;
        let a = Pattern::from_entries(n, n, (1..n).map(|i| (i, i - 1))).unwrap();
        assert!(find_core(rows(&a), n).is_none());
        let scc = strongly_connected_components(
            &a,
            &SccOptions::default().with_method(SccMethod::CoreFirst),
        )
        .unwrap();
        assert_eq!(scc.len(), n);
        assert!(check_block_lower_triangular(&a, &scc).is_ok());
    }

    #[test]
    fn a_pivot_in_a_small_sink_is_replaced_by_the_next_candidate() {
        // Rows 0..100 form a cycle among themselves (a sink of the rows' digraph); row 0 is the
        // longest sampled row, so the first pivot lies in the sink. Rows 100.. form a cycle
        // that also points into the sink.
        let n = 6400;
        // Samples are the rows 0, 100, 200, …; row 200 is the second longest, and its first
        // successor (201) is on the large cycle.
        let mut e: Vec<(usize, usize)> = (0..100).map(|i| (i, (i + 1) % 100)).collect();
        e.extend((0..5).map(|k| (0, 10 + k)));
        e.extend((100..n).map(|i| (i, if i + 1 == n { 100 } else { i + 1 })));
        e.extend((100..n).filter(|i| i % 7 == 3).map(|i| (i, i % 100)));
        e.extend([(200, 300), (200, 400)]);
        let a = Pattern::from_entries(n, n, e).unwrap();
        let (core, attempt) = find_core(rows(&a), n).expect("core");
        assert_eq!(attempt, 1);
        assert!(
            core.size >= n / 16 && core.size <= n - 100,
            "core of {}",
            core.size
        );
        assert!(
            (0..100).all(|v| !core.m.get(v)),
            "the core lies on the large cycle"
        );
        let scc = strongly_connected_components(
            &a,
            &SccOptions::default().with_method(SccMethod::CoreFirst),
        )
        .unwrap();
        assert_eq!(scc.len(), 2);
        assert!(check_block_lower_triangular(&a, &scc).is_ok());
        // the sink of the rows' digraph is upstream in the state digraph: block 0
        assert_eq!(scc.block(0), (0..100).collect::<Vec<_>>().as_slice());
        assert_eq!(
            scc,
            strongly_connected_components(&a, &SccOptions::default().with_method(SccMethod::Dfs))
                .unwrap()
        );
    }
}
