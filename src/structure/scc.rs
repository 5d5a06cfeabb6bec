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
    /// The components, each a sorted list of 0-based states, in block-lower-triangular order.
    pub blocks: Vec<Vec<usize>>,
}

impl Scc {
    /// The permutation (new position → old state) listing the blocks in order, each block's
    /// states in increasing order.
    pub fn permutation(&self) -> Vec<usize> {
        self.blocks.iter().flatten().copied().collect()
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.blocks.len()
    }

    /// Whether there is no component (the 0 × 0 matrix).
    pub fn is_empty(&self) -> bool {
        self.blocks.is_empty()
    }

    /// Source components: blocks with no edge entering them from another block (no nonzero
    /// `a_ij` with `i` inside and `j` outside). Every state is reachable from a source component.
    pub fn source_blocks(&self, a: &Pattern) -> Vec<usize> {
        let mut has_entry = vec![false; self.blocks.len()];
        for i in 0..a.nrows() {
            let bi = self.block_of[i];
            if a.row(i).iter().any(|&j| self.block_of[j] != bi) {
                has_entry[bi] = true;
            }
        }
        (0..self.blocks.len()).filter(|&b| !has_entry[b]).collect()
    }
}

/// Strongly connected components of the digraph of the square pattern `a` (edge `j → i` when
/// `a_ij ≠ 0`), listed so that `P A Pᵀ` is block lower triangular.
///
/// # Algorithm
/// Tarjan's algorithm, written iteratively with an explicit stack (no recursion, so `n = 10⁶`
/// chains do not overflow the call stack). It runs over the rows of `a`, i.e. on the *reversed*
/// digraph (`i → j` for `a_ij ≠ 0`); Tarjan emits a component only after every component it
/// reaches, and on the reversed digraph those are the components upstream of it, so the emission
/// order is already the topological order of the original digraph — no transpose is needed.
///
/// # Complexity
/// O(n + nnz) time, O(n) extra memory.
///
/// # Errors
/// [`StructureError::NotSquare`] when `a` is not square.
///
/// # References
/// R. Tarjan, "Depth-first search and linear graph algorithms", SIAM J. Comput. 1 (1972);
/// NASA CR-169360 Chapter II §III (Fig. 3, Tables I–II).
///
/// # Examples
/// ```
/// use flexspace::structure::{Pattern, strongly_connected_components};
/// // 0 → 1 → 2 → 1 (a_10, a_21, a_12 nonzero)
/// let a = Pattern::from_entries(3, 3, [(1, 0), (2, 1), (1, 2)]).unwrap();
/// let scc = strongly_connected_components(&a).unwrap();
/// assert_eq!(scc.blocks, vec![vec![0], vec![1, 2]]);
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
    const UNVISITED: usize = usize::MAX;
    let row_ptr = a.row_ptr();
    let col_idx = a.col_idx();
    let mut index = vec![UNVISITED; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<usize> = Vec::new();
    // call stack frames: (vertex, next edge position)
    let mut call: Vec<(usize, usize)> = Vec::new();
    let mut next_index = 0usize;
    let mut block_of = vec![UNVISITED; n];
    let mut blocks: Vec<Vec<usize>> = Vec::new();

    for root in 0..n {
        if index[root] != UNVISITED {
            continue;
        }
        index[root] = next_index;
        low[root] = next_index;
        next_index += 1;
        stack.push(root);
        on_stack[root] = true;
        call.push((root, row_ptr[root]));
        while let Some(frame) = call.last_mut() {
            let v = frame.0;
            if frame.1 < row_ptr[v + 1] {
                let w = col_idx[frame.1];
                frame.1 += 1;
                if index[w] == UNVISITED {
                    index[w] = next_index;
                    low[w] = next_index;
                    next_index += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    call.push((w, row_ptr[w]));
                } else if on_stack[w] && index[w] < low[v] {
                    low[v] = index[w];
                }
            } else {
                call.pop();
                if let Some(parent) = call.last() {
                    let p = parent.0;
                    if low[v] < low[p] {
                        low[p] = low[v];
                    }
                }
                if low[v] == index[v] {
                    let b = blocks.len();
                    let mut members = Vec::new();
                    loop {
                        let w = stack.pop().expect("Tarjan stack holds the component");
                        on_stack[w] = false;
                        block_of[w] = b;
                        members.push(w);
                        if w == v {
                            break;
                        }
                    }
                    members.sort_unstable();
                    blocks.push(members);
                }
            }
        }
    }
    Ok(Scc { block_of, blocks })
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
