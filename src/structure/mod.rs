//! Graph-theoretic (structural) analysis of system matrices: sparsity patterns, digraphs,
//! strongly connected components and the block-triangular form, term rank by maximum matching,
//! input–state reachability, structural controllability and minimum actuator sets.
//!
//! NASA CR-169360 Chapter II §III (Fig. 3, Tables I–II), Chapter III (Appendix A–B) and
//! Chapter V §V.3.
//!
//! Everything here works on a [`Pattern`] — which entries are nonzero, never their values — and
//! runs in (near-)linear time in the number of nonzeros, except the exact minimum-actuator
//! search, which is exponential in the worst case and bounded by a node budget.

mod actuators;
mod controllability;
mod digraph;
mod matching;
mod pattern;
mod reach;
mod scc;

pub use actuators::{
    min_dedicated_inputs, min_driver_inputs, minimum_actuator_sets, ActuatorSearchOptions,
    ActuatorSetsOutcome, DedicatedInputsOutcome, DriverInputsOutcome,
};
pub use controllability::{structural_controllability, StructuralControllabilityOutcome};
pub use digraph::Digraph;
pub use matching::{
    dilation_witness, maximum_matching, term_rank, DilationOutcome, Matching, MatchingMethod,
    MatchingOptions,
};
pub use pattern::{inverse_permutation, CooArrays, CooSummary, Pattern, MAX_PATTERN_DIM};
pub use reach::input_reachable_states;
pub use scc::{
    check_block_lower_triangular, strongly_connected_components, Scc, SccMethod, SccOptions,
    CORE_FIRST_MIN_ORDER, CORE_SWEEP_LIMIT,
};

/// Errors of the structure kernels. Every variant names what was wrong and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StructureError {
    /// An entry lies outside the declared shape.
    #[error("entry ({row}, {col}) (0-based) lies outside the {nrows} x {ncols} matrix")]
    IndexOutOfRange {
        /// 0-based row of the entry.
        row: usize,
        /// 0-based column of the entry.
        col: usize,
        /// Declared rows.
        nrows: usize,
        /// Declared columns.
        ncols: usize,
    },
    /// A NaN or infinite value.
    #[error("entry ({row}, {col}) (0-based) is {value}: values must be finite")]
    NonFinite {
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A dimension beyond [`MAX_PATTERN_DIM`].
    #[error(
        "a {nrows} x {ncols} pattern exceeds the limit of {} rows/columns",
        MAX_PATTERN_DIM
    )]
    TooLarge {
        /// Rows.
        nrows: usize,
        /// Columns.
        ncols: usize,
    },
    /// An entry above the block diagonal of a block-lower-triangular order: the order is not
    /// the one the blocks claim.
    #[error("entry ({row}, {col}) (0-based) couples block {row_block} to the later block {col_block}: the order is not block lower triangular")]
    AboveTheBlocks {
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// The row's block.
        row_block: usize,
        /// The column's block.
        col_block: usize,
    },
    /// The zero threshold is negative, NaN or infinite.
    #[error("zero tolerance {0} is invalid: it must be finite and >= 0")]
    BadZeroTolerance(f64),
    /// Two operands whose shapes do not fit.
    #[error("{what}: expected {expected}, found {found}")]
    ShapeMismatch {
        /// Which operand.
        what: &'static str,
        /// What was expected.
        expected: String,
        /// What was given.
        found: String,
    },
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
    /// A vector that should be a permutation is not.
    #[error("{what} is not a permutation: {detail}")]
    NotAPermutation {
        /// Which vector.
        what: &'static str,
        /// What is wrong with it.
        detail: String,
    },
    /// Even all candidate actuators together do not make the pair structurally controllable.
    #[error(
        "not structurally controllable even with all candidate actuators: unreachable states \
         {unreachable_states:?} (0-based), term-rank deficiency {deficiency}"
    )]
    NotControllableWithAll {
        /// States no candidate reaches (0-based).
        unreachable_states: Vec<usize>,
        /// `n − term_rank([A B])` with all candidates.
        deficiency: usize,
    },
    /// The exact minimum-actuator search ran out of its node budget.
    #[error(
        "minimum-actuator search gave up after {nodes} nodes while trying subsets of size {size}"
    )]
    SearchBudget {
        /// The budget.
        nodes: u64,
        /// The subset size being searched.
        size: usize,
    },
}

/// The pattern of the first-order pair of a second-order system `M ẍ + D ẋ + K x = B_p u`
/// (NASA CR-169360 Chapter III eqs 9–11): `Ā = [0 I; A D']`, `B̄ = [0; B]`, given the patterns
/// of `A = −M⁻¹K`, `D' = −M⁻¹D` and `B = M⁻¹B_p` (each `n × n`, `n × n`, `n × m`).
/// States `0..n` are the positions, `n..2n` the velocities.
///
/// # Errors
/// [`StructureError::ShapeMismatch`] / [`StructureError::NotSquare`] for inconsistent shapes.
pub fn second_order_pattern(
    a: &Pattern,
    d: &Pattern,
    b: &Pattern,
) -> Result<(Pattern, Pattern), StructureError> {
    let n = a.nrows();
    if !a.is_square() {
        return Err(StructureError::NotSquare {
            what: "stiffness block A = -M^-1 K",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    if d.nrows() != n || d.ncols() != n {
        return Err(StructureError::ShapeMismatch {
            what: "damping block D' = -M^-1 D",
            expected: format!("{n} x {n}"),
            found: format!("{} x {}", d.nrows(), d.ncols()),
        });
    }
    if b.nrows() != n {
        return Err(StructureError::ShapeMismatch {
            what: "input block B = M^-1 B_p",
            expected: format!("{n} rows"),
            found: format!("{} rows", b.nrows()),
        });
    }
    let mut ea: Vec<(usize, usize)> = (0..n).map(|i| (i, n + i)).collect();
    ea.extend(a.entries().map(|(i, j)| (n + i, j)));
    ea.extend(d.entries().map(|(i, j)| (n + i, n + j)));
    let abar = Pattern::from_entries(2 * n, 2 * n, ea)?;
    let bbar = Pattern::from_entries(2 * n, b.ncols(), b.entries().map(|(i, j)| (n + i, j)))?;
    Ok((abar, bbar))
}
