//! The digraph of a square matrix, with the state-space edge convention.

use super::{Pattern, StructureError};

/// The digraph of a square `n × n` pattern `A`, in the **state-space convention**: an edge
/// `j → i` for every nonzero `a_ij` (state `j` drives state `i` in `ẋ = A x`; NASA CR-169360
/// Chapter III, Fig. 1). Self-loops `a_ii ≠ 0` are edges `i → i`.
///
/// Both directions are available (the pattern's rows, borrowed, are the predecessor lists; its
/// transpose's rows the successor lists), so forward and backward searches are both
/// linear-time. O(n + nnz) to build.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Digraph<'a> {
    pred: &'a Pattern,
    succ: Pattern,
}

impl<'a> Digraph<'a> {
    /// The digraph of `a`.
    ///
    /// # Errors
    /// [`StructureError::NotSquare`] when `a` is not square.
    ///
    /// # Examples
    /// ```
    /// use flexspace::structure::{Digraph, Pattern};
    /// // a_10 ≠ 0: state 0 drives state 1
    /// let a = Pattern::from_entries(2, 2, [(1, 0)]).unwrap();
    /// let g = Digraph::from_pattern(&a).unwrap();
    /// assert_eq!(g.successors(0).collect::<Vec<_>>(), vec![1]);
    /// assert_eq!(g.predecessors(1).collect::<Vec<_>>(), vec![0]);
    /// ```
    pub fn from_pattern(a: &'a Pattern) -> Result<Self, StructureError> {
        if !a.is_square() {
            return Err(StructureError::NotSquare {
                what: "matrix of the digraph",
                nrows: a.nrows(),
                ncols: a.ncols(),
            });
        }
        Ok(Digraph {
            pred: a,
            succ: a.transpose(),
        })
    }

    /// Number of vertices (states).
    pub fn order(&self) -> usize {
        self.pred.nrows()
    }

    /// Number of edges (nonzeros of `A`).
    pub fn edge_count(&self) -> usize {
        self.pred.nnz()
    }

    /// The states `i` that `j` drives (`a_ij ≠ 0`), increasing.
    pub fn successors(&self, j: usize) -> impl Iterator<Item = usize> + '_ {
        self.succ.row(j).iter().map(|&i| i as usize)
    }

    /// The states `j` that drive `i` (`a_ij ≠ 0`), increasing.
    pub fn predecessors(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.pred.row(i).iter().map(|&j| j as usize)
    }

    /// The pattern `A` the digraph was built from.
    pub fn pattern(&self) -> &'a Pattern {
        self.pred
    }

    /// The edges `(from, to)`, grouped by `to`.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.pred.entries().map(|(i, j)| (j, i))
    }
}
