//! Dense and block-structured linear algebra: numerical rank by SVD and eigenvalues by blocks.
//!
//! Dense decompositions come from faer; this module adds validation (typed errors instead of
//! NaN), audit trails (singular values and tolerances returned) and the graph-theoretic block
//! decomposition of NASA CR-169360 Chapter II §III.

mod eig;
mod rank;

pub use eig::{dense_eigenvalues, eigenvalues_by_blocks, BlockEigen, EigOptions};
pub use rank::{numerical_rank, RankOutcome, RankTolerance};

/// Errors of the linear-algebra kernels.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinalgError {
    /// A square matrix was required.
    #[error("{what} must be square, but it is {nrows} x {ncols}")]
    NotSquare {
        /// Which operand.
        what: &'static str,
        /// Rows.
        nrows: usize,
        /// Columns.
        ncols: usize,
    },
    /// A NaN or infinite entry.
    #[error("{what}: entry ({row}, {col}) (0-based) is {value}: values must be finite")]
    NonFinite {
        /// Which operand.
        what: &'static str,
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// The value.
        value: f64,
    },
    /// An iterative decomposition did not converge.
    #[error("{what} did not converge{}", block.map(|b| format!(" (block {b})")).unwrap_or_default())]
    NoConvergence {
        /// Which decomposition.
        what: &'static str,
        /// The diagonal block, for block-wise computations.
        block: Option<usize>,
    },
    /// A user-given tolerance is negative or not finite.
    #[error("{what} = {value} is invalid: it must be finite and >= 0")]
    BadTolerance {
        /// Which tolerance.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A structure-level failure (bad zero threshold, …).
    #[error(transparent)]
    Structure(#[from] crate::structure::StructureError),
}

/// Rejects NaN/±Inf entries of a dense matrix, naming the first one.
pub(crate) fn check_finite(
    a: faer::MatRef<'_, f64>,
    what: &'static str,
) -> Result<(), LinalgError> {
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let v = a[(i, j)];
            if !v.is_finite() {
                return Err(LinalgError::NonFinite {
                    what,
                    row: i,
                    col: j,
                    value: v,
                });
            }
        }
    }
    Ok(())
}
