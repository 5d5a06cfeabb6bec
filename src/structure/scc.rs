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
/// # Complexity
/// O(n + nnz) time; 4 bytes per vertex plus the explicit stacks (8 bytes a frame when
/// nnz < 2³¹: the row pointers are then copied to `u32`). The kernel is memory-latency bound on
/// patterns without locality; the successors' ranks and row pointers are prefetched when a vertex
/// is entered. Measured (README): 0.38 ms / 6.2 ms / 301 ms at n = 10⁴ / 10⁵ / 10⁶ with 5 random
/// nonzeros a row, 1.6–2.3× SciPy's `connected_components(connection='strong')` at 10⁶.
///
/// # Errors
/// [`StructureError::NotSquare`] when `a` is not square, [`StructureError::TooLarge`] for
/// n ≥ 2³¹ (a flag lives in the top bit of the vertex number of a DFS frame).
///
/// # References
/// R. Tarjan, "Depth-first search and linear graph algorithms", SIAM J. Comput. 1 (1972);
/// D. J. Pearce, "A space-efficient algorithm for finding strongly connected components",
/// Inf. Process. Lett. 116 (2016); NASA CR-169360 Chapter II §III (Fig. 3, Tables I–II).
///
/// # Examples
/// ```
/// use flexspace::structure::{Pattern, strongly_connected_components};
/// // 0 → 1 → 2 → 1 (a_10, a_21, a_12 nonzero)
/// let a = Pattern::from_entries(3, 3, [(1, 0), (2, 1), (1, 2)]).unwrap();
/// let scc = strongly_connected_components(&a).unwrap();
/// assert_eq!(scc.to_vecs(), vec![vec![0], vec![1, 2]]);
/// ```
pub fn strongly_connected_components(a: &Pattern) -> Result<Scc, StructureError> {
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
    if n >= (1usize << 31) {
        // the DFS frames keep a flag in the top bit of the vertex number
        return Err(StructureError::TooLarge { nrows: n, ncols: n });
    }
    let col_idx = a.col_idx();
    // With nnz < 2³¹ the row pointers are copied to u32 (half the cache footprint, and 8-byte
    // DFS frames): measured 18 % faster on a random 10⁶ pattern, A/B in one binary.
    let rindex = if a.nnz() < (1usize << 31) {
        let row_ptr: Vec<u32> = a.row_ptr().iter().map(|&p| p as u32).collect();
        pearce(&row_ptr, col_idx, n)
    } else {
        pearce(a.row_ptr(), col_idx, n)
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

/// A row-pointer type for [`pearce`]: `u32` (compact) or `usize`.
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

/// Pearce's algorithm over the rows of a pattern; returns each vertex's component number
/// (counted down from n − 1 in emission order).
fn pearce<P: RowPtr>(row_ptr: &[P], col_idx: &[u32], n: usize) -> Vec<u32> {
    // rindex[v]: 0 = unvisited; 1.. = visit rank while active; once v's component is done,
    // the component's number counted down from n − 1 (always above every active rank).
    let mut rindex = vec![0u32; n];
    let mut index: u32 = 1;
    let mut comp: u32 = (n - 1) as u32;
    let mut waiting: Vec<u32> = Vec::new(); // Pearce's stack of finished non-roots
                                            // Call stack frames: (vertex | NON_ROOT, next edge position): 8 bytes with u32 pointers.
    const NON_ROOT: u32 = 1 << 31;
    let mut call: Vec<(u32, P)> = Vec::new();
    for start in 0..n {
        if rindex[start] != 0 {
            continue;
        }
        rindex[start] = index;
        index += 1;
        call.push((start as u32, row_ptr[start]));
        while let Some(frame) = call.last_mut() {
            let v = (frame.0 & !NON_ROOT) as usize;
            let pos = frame.1.get();
            if pos < row_ptr[v + 1].get() {
                let w = col_idx[pos] as usize;
                frame.1 = P::from_usize(pos + 1);
                if rindex[w] == 0 {
                    rindex[w] = index;
                    index += 1;
                    let (b, e) = (row_ptr[w].get(), row_ptr[w + 1].get());
                    // w's successors are examined next: asking now for their ranks and row
                    // pointers overlaps the cache misses (the kernel is memory-latency bound).
                    for &x in &col_idx[b..e] {
                        crate::prefetch::read(&rindex, x as usize);
                        crate::prefetch::read(row_ptr, x as usize);
                    }
                    call.push((w as u32, row_ptr[w]));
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
/// exactly one block, and `block_of[i] ≥ block_of[j]` for every nonzero `a_ij`. Returns the first
/// offending entry. (Strong connectivity inside each block is checked separately in the tests.)
pub fn check_block_lower_triangular(a: &Pattern, scc: &Scc) -> Result<(), (usize, usize)> {
    for (i, j) in a.entries() {
        if scc.block_of[i] < scc.block_of[j] {
            return Err((i, j));
        }
    }
    Ok(())
}
