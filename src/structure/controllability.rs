//! Structural controllability of a pair (A, B) by Lin's theorem.

use serde::Serialize;

use super::matching::{dilation_witness, maximum_matching, DilationOutcome};
use super::reach::{check_pair, input_reachable_states};
use super::{Pattern, StructureError};

/// The verdict of [`structural_controllability`], with its reasons.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct StructuralControllabilityOutcome {
    /// Order of the state.
    pub n: usize,
    /// Whether `(A, B)` is structurally controllable: controllable for almost every choice of
    /// values on the pattern.
    pub controllable: bool,
    /// States (0-based) that no input reaches in the digraph.
    pub unreachable_states: Vec<usize>,
    /// Term rank of `[A B]`.
    pub term_rank_ab: usize,
    /// `n − term_rank([A B])`: the dilation deficiency (0 when there is no dilation).
    pub dilation_deficiency: usize,
    /// A witness of the dilation when there is one: a set of rows of `[A B]` with fewer neighbour
    /// columns than rows (columns `≥ n` are inputs).
    pub dilation: Option<DilationOutcome>,
}

/// Structural controllability of `(A, B)` by Lin's theorem: the pair is structurally
/// controllable if and only if (i) every state is reachable from an input and (ii) `[A B]` has
/// no dilation, i.e. term rank `[A B] = n` (NASA CR-169360 Chapter III: "all states … reachable
/// … from at least one input and … a term rank of the order of the state vector").
///
/// # Algorithm
/// A breadth-first search for (i) and a maximum matching of `[A B]` ([`super::maximum_matching`])
/// for (ii); when
/// (ii) fails the König–Hall witness is returned.
///
/// # Complexity
/// O((nnz(A) + nnz(B)) · √n).
///
/// # Errors
/// [`StructureError::NotSquare`] / [`StructureError::ShapeMismatch`] for bad shapes.
///
/// # References
/// C.-T. Lin, "Structural controllability", IEEE TAC 19 (1974); R. Shields, J. Pearson, IEEE TAC 21
/// (1976); NASA CR-169360 Chapter III and its Appendix.
///
/// # Examples
/// ```
/// use flexspace::structure::{Pattern, structural_controllability};
/// // u → x0 → x1 : controllable
/// let a = Pattern::from_entries(2, 2, [(1, 0)]).unwrap();
/// let b = Pattern::from_entries(2, 1, [(0, 0)]).unwrap();
/// assert!(structural_controllability(&a, &b).unwrap().controllable);
/// // u → x0, u → x1, nothing else: a dilation (two states, one input, no edges between them)
/// let a = Pattern::empty(2, 2);
/// let b = Pattern::from_entries(2, 1, [(0, 0), (1, 0)]).unwrap();
/// let v = structural_controllability(&a, &b).unwrap();
/// assert!(!v.controllable);
/// assert_eq!(v.dilation_deficiency, 1);
/// ```
pub fn structural_controllability(
    a: &Pattern,
    b: &Pattern,
) -> Result<StructuralControllabilityOutcome, StructureError> {
    check_pair(a, b)?;
    let n = a.nrows();
    let reach = input_reachable_states(a, b)?;
    let unreachable_states: Vec<usize> = (0..n).filter(|&i| !reach[i]).collect();
    let ab = a.hcat(b)?;
    let m = maximum_matching(&ab, &Default::default());
    let dilation = dilation_witness(&ab, &m);
    Ok(StructuralControllabilityOutcome {
        n,
        controllable: unreachable_states.is_empty() && m.size == n,
        unreachable_states,
        term_rank_ab: m.size,
        dilation_deficiency: n - m.size,
        dilation,
    })
}
