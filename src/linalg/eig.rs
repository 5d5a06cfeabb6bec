//! Eigenvalues of reducible matrices by their diagonal blocks.

use faer::c64;
use faer::sparse::SparseColMatRef;
use serde::Serialize;

use super::{check_finite, ldexp, max_abs, pow2_exponent, LinalgError};
use crate::structure::{strongly_connected_components, Pattern, StructureError};

/// Options for [`eigenvalues_by_blocks`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct EigOptions {
    /// Entries with `|a| ≤ zero_tol` are dropped from the *pattern* that decides the blocks
    /// (default 0: only exact zeros). Dropping a nonzero coupling perturbs the eigenvalues by up to
    /// its size divided by the separation of the blocks' spectra; inside a block the exact values
    /// are used.
    pub zero_tol: f64,
    /// Largest order of a strongly connected block (default 10 000: 800 MB of dense storage
    /// and O(b³) work): a larger block is refused before it is allocated.
    pub max_block: usize,
}

impl Default for EigOptions {
    fn default() -> Self {
        EigOptions {
            zero_tol: 0.0,
            max_block: 10_000,
        }
    }
}

/// The eigenvalues of a matrix as the union of those of its diagonal blocks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BlockEigenOutcome {
    /// The blocks (0-based states, sorted), in block-lower-triangular order.
    pub blocks: Vec<Vec<usize>>,
    /// `eigenvalues[k]` are the eigenvalues of block `k` (as faer returns them, sorted by real
    /// part then imaginary part).
    #[serde(serialize_with = "ser_complex_blocks")]
    pub eigenvalues: Vec<Vec<c64>>,
}

impl BlockEigenOutcome {
    /// All eigenvalues, block by block.
    pub fn all(&self) -> Vec<c64> {
        self.eigenvalues.iter().flatten().copied().collect()
    }
    /// The order of the largest block.
    pub fn largest_block(&self) -> usize {
        self.blocks.iter().map(Vec::len).max().unwrap_or(0)
    }
}

fn ser_complex_blocks<S: serde::Serializer>(v: &[Vec<c64>], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for block in v {
        let pairs: Vec<[f64; 2]> = block.iter().map(|z| [z.re, z.im]).collect();
        seq.serialize_element(&pairs)?;
    }
    seq.end()
}

/// Eigenvalues of a sparse square matrix by the graph-theoretic block decomposition: the
/// strongly connected components of its digraph give a permutation `P` with `P A Pᵀ` block
/// lower triangular, and the spectrum of `A` is the union, with multiplicity, of the spectra of
/// the diagonal blocks (NASA CR-169360 Chapter II §III, Fig. 3 and Table II).
///
/// # Algorithm
/// Pattern (with `zero_tol`), SCC (Pearce, linear), then per block a dense eigenvalue solve with
/// faer (Hessenberg QR); 1 × 1 blocks are read off the diagonal.
///
/// # Complexity
/// O(n + nnz + Σ b_k³) instead of O(n³): for an `n = 2000` matrix of 40 blocks of 50 the dense
/// work drops by a factor of ≈ 40² = 1600 (see the `eig_blocks` bench).
///
/// # Numerical behaviour
/// Each block's eigenvalues are computed backward-stably for that block; with `zero_tol = 0` the
/// decomposition is exact, so the result is at least as accurate as a dense solve of the whole
/// matrix, and often more accurate (smaller blocks, smaller norms). Ill-conditioned eigenvalues
/// (non-normal blocks, Jordan structure) are as sensitive as they are in any dense solver.
///
/// # Errors
/// [`LinalgError::NotSquare`], [`LinalgError::NonFinite`] (naming the entry),
/// [`LinalgError::BadTolerance`], [`LinalgError::NoConvergence`] (naming the block),
/// [`LinalgError::TooLarge`] for a block beyond [`EigOptions::max_block`].
///
/// # Examples
/// ```
/// use faer::sparse::{SparseColMat, Triplet};
/// use flexspace::linalg::{eigenvalues_by_blocks, EigOptions};
/// let t = [Triplet::new(0, 0, 2.0), Triplet::new(1, 0, 5.0), Triplet::new(1, 1, 3.0)];
/// let a = SparseColMat::<usize, f64>::try_new_from_triplets(2, 2, &t).unwrap();
/// let e = eigenvalues_by_blocks(a.as_ref(), &EigOptions::default()).unwrap();
/// assert_eq!(e.blocks, vec![vec![0], vec![1]]);
/// assert_eq!(e.all().iter().map(|z| z.re).collect::<Vec<_>>(), vec![2.0, 3.0]);
/// ```
pub fn eigenvalues_by_blocks(
    a: SparseColMatRef<'_, usize, f64>,
    opts: &EigOptions,
) -> Result<BlockEigenOutcome, LinalgError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinalgError::NotSquare {
            what: "matrix",
            nrows: n,
            ncols: a.ncols(),
        });
    }
    if !(opts.zero_tol.is_finite() && opts.zero_tol >= 0.0) {
        return Err(LinalgError::BadTolerance {
            what: "zero tolerance",
            value: opts.zero_tol,
        });
    }
    let (offsets, rows, vals) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    // one pass validates and builds the pattern; a NaN stays a linear-algebra error naming the entry
    let pattern = Pattern::from_sparse(a, opts.zero_tol).map_err(|e| match e {
        StructureError::NonFinite { row, col, value } => LinalgError::NonFinite {
            what: "matrix",
            row,
            col,
            value,
        },
        other => other.into(),
    })?;
    let scc = strongly_connected_components(&pattern, &Default::default())?;
    let mut local = vec![usize::MAX; n];
    let mut eigenvalues = Vec::with_capacity(scc.len());
    for (b, members) in scc.blocks().enumerate() {
        let m = members.len();
        if m > opts.max_block {
            return Err(LinalgError::TooLarge {
                what: "the dense eigenvalue solve of one strongly connected block",
                n: m,
                limit: opts.max_block,
                why: "O(b^3) time and O(b^2) memory for a block of order b (EigOptions::max_block)",
            });
        }
        for (k, &s) in members.iter().enumerate() {
            local[s] = k;
        }
        let mut block = faer::Mat::<f64>::zeros(m, m);
        for (c, &j) in members.iter().enumerate() {
            for k in offsets[j]..offsets[j + 1] {
                let r = local[rows[k]];
                if r != usize::MAX {
                    block[(r, c)] += vals[k];
                }
            }
        }
        for &s in members {
            local[s] = usize::MAX;
        }
        let ev = if m == 1 {
            vec![c64::new(block[(0, 0)], 0.0)]
        } else {
            scaled_eigenvalues(block.as_ref(), faer::Par::Seq).map_err(|_| {
                LinalgError::NoConvergence {
                    what: "eigenvalue iteration",
                    block: Some(b),
                }
            })?
        };
        eigenvalues.push(ev);
    }
    Ok(BlockEigenOutcome {
        blocks: scc.to_vecs(),
        eigenvalues,
    })
}

/// Eigenvalues of a dense square matrix (faer), validated: the oracle for
/// [`eigenvalues_by_blocks`] and the baseline of its bench.
///
/// # Errors
/// [`LinalgError::NotSquare`], [`LinalgError::NonFinite`], [`LinalgError::NoConvergence`].
pub fn dense_eigenvalues(a: faer::MatRef<'_, f64>) -> Result<Vec<c64>, LinalgError> {
    dense_eigenvalues_par(a, faer::Par::Seq)
}

/// [`dense_eigenvalues`] at faer parallelism `par`.
pub(crate) fn dense_eigenvalues_par(
    a: faer::MatRef<'_, f64>,
    par: faer::Par,
) -> Result<Vec<c64>, LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::NotSquare {
            what: "matrix",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    check_finite(a, "matrix")?;
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    scaled_eigenvalues(a, par).map_err(|_| LinalgError::NoConvergence {
        what: "eigenvalue iteration",
        block: None,
    })
}

/// faer's eigenvalues of `a` scaled by an exact power of two into `[0.5, 1)` and scaled back
/// (see `pow2_exponent`: the same equilibration as the SVD).
fn scaled_eigenvalues(
    a: faer::MatRef<'_, f64>,
    par: faer::Par,
) -> Result<Vec<c64>, faer::linalg::evd::EvdError> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{evd_real, evd_scratch, ComputeEigenvectors};
    let k = pow2_exponent(max_abs(a));
    let scaled = super::scaled_by_pow2(a, k);
    let n = a.nrows();
    let mut re = faer::diag::Diag::<f64>::zeros(n);
    let mut im = faer::diag::Diag::<f64>::zeros(n);
    let mut mem = MemBuffer::new(evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        par,
        Default::default(),
    ));
    evd_real(
        scaled.as_ref(),
        re.as_mut(),
        im.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )?;
    let (re, im) = (re.column_vector(), im.column_vector());
    Ok((0..n)
        .map(|i| c64::new(ldexp(re[i], -k), ldexp(im[i], -k)))
        .collect())
}
