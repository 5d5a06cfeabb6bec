//! Input–state reachability of a pair (A, B).

use super::{Digraph, Pattern, StructureError};

/// Input–state reachability of the pair `(A, B)`: which states are reached, along the digraph of
/// `A` (edge `j → i` when `a_ij ≠ 0`), from at least one input (edge `input k → state i` when
/// `b_ik ≠ 0`).
///
/// This is the row test on the input–state reachability matrix `R_IS` of NASA CR-169360,
/// Chapter III Appendix B: a state is reachable exactly when its row of
/// `(A_Bⁿ⁻¹ + … + A_B + I) B_B` (Boolean) has a nonzero. The Boolean-power definition costs
/// O(n⁴) by dense products; this is one breadth-first search.
///
/// # Algorithm
/// Seed with the states that some input drives directly (nonempty rows of `B`), then a
/// breadth-first search along the out-edges of `A` (the columns of `A`, i.e. the rows of `Aᵀ`).
///
/// # Complexity
/// O(n + nnz(A) + nnz(B)) time and memory.
///
/// # Errors
/// [`StructureError::NotSquare`] when `A` is not square, [`StructureError::ShapeMismatch`] when
/// `B` does not have `n` rows.
///
/// # Examples
/// ```
/// use flexspace::structure::{Pattern, input_reachable_states};
/// // input → 0 → 1, state 2 isolated
/// let a = Pattern::from_entries(3, 3, [(1, 0)]).unwrap();
/// let b = Pattern::from_entries(3, 1, [(0, 0)]).unwrap();
/// assert_eq!(input_reachable_states(&a, &b).unwrap(), vec![true, true, false]);
/// ```
pub fn input_reachable_states(a: &Pattern, b: &Pattern) -> Result<Vec<bool>, StructureError> {
    check_pair(a, b)?;
    let n = a.nrows();
    let g = Digraph::from_pattern(a)?;
    let mut seen = b.nonempty_rows();
    let mut queue: Vec<usize> = (0..n).filter(|&i| seen[i]).collect();
    let mut head = 0;
    while head < queue.len() {
        let j = queue[head];
        head += 1;
        for i in g.successors(j) {
            if !seen[i] {
                seen[i] = true;
                queue.push(i);
            }
        }
    }
    Ok(seen)
}

/// Validates the shapes of a state pair: `A` square `n × n`, `B` with `n` rows.
pub(crate) fn check_pair(a: &Pattern, b: &Pattern) -> Result<(), StructureError> {
    if !a.is_square() {
        return Err(StructureError::NotSquare {
            what: "state matrix A",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    if b.nrows() != a.nrows() {
        return Err(StructureError::ShapeMismatch {
            what: "input matrix B",
            expected: format!("{} rows (the order of A)", a.nrows()),
            found: format!("{} rows", b.nrows()),
        });
    }
    Ok(())
}
