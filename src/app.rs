//! What the `flexspace` subcommands compute, as plain functions returning serialisable
//! summaries: the binary only parses arguments and formats these.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::io::{read_matrix_market, MtxField, MtxMatrix};
use crate::linalg::{eigenvalues_by_blocks, EigOptions};
use crate::structure::{
    maximum_matching, min_dedicated_inputs, strongly_connected_components,
    structural_controllability, Pattern,
};
use crate::Error;

/// Milliseconds spent per stage, so kernel time can be told from file I/O.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Timings {
    /// Reading and parsing the file(s), building the pattern(s).
    pub read: f64,
    /// Strongly connected components.
    pub scc: f64,
    /// Term rank (Hopcroft–Karp on `A`).
    pub term_rank: f64,
    /// Input reachability and Lin's test together (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reachability: Option<f64>,
    /// Minimum dedicated inputs (SCC sources + one more matching).
    pub min_dedicated_inputs: f64,
}

/// The output of `flexspace structure`.
#[derive(Clone, Debug, Serialize)]
pub struct StructureSummary {
    /// Order of `A`.
    pub n: usize,
    /// Structural nonzeros of `A`.
    pub nnz: usize,
    /// Term rank of `A`.
    pub term_rank: usize,
    /// Strongly connected components (0-based states), in block-lower-triangular order.
    pub blocks: Vec<Vec<usize>>,
    /// States no input reaches (0-based; with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unreachable_states: Option<Vec<usize>>,
    /// Lin's verdict (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub structurally_controllable: Option<bool>,
    /// `n − term_rank([A B])` (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dilation_deficiency: Option<usize>,
    /// Minimum number of inputs when each may drive any states, `max(n − |M*|, 1)`.
    pub min_inputs: usize,
    /// Minimum number of dedicated (single-state) inputs.
    pub min_dedicated_inputs: usize,
    /// Milliseconds per stage.
    pub timings: Timings,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Reads a Matrix Market file into a pattern with the zero threshold.
///
/// # Errors
/// File and parse errors, NaN/Inf, a bad threshold.
pub fn read_pattern(path: &Path, zero_tol: f64) -> Result<(MtxMatrix, Pattern), Error> {
    let m = read_matrix_market(path)?;
    let p = Pattern::from_csr(&m.csr, zero_tol)
        .map_err(|e| Error::Usage(format!("{}: {e}", path.display())))?;
    Ok((m, p))
}

/// `flexspace structure A.mtx [--inputs B.mtx] [--zero-tol T]`.
///
/// # Errors
/// File errors; `A` not square; `B` with the wrong number of rows.
pub fn structure_summary(
    a_path: &Path,
    b_path: Option<&Path>,
    zero_tol: f64,
) -> Result<StructureSummary, Error> {
    let t = Instant::now();
    let (_, a) = read_pattern(a_path, zero_tol)?;
    if !a.is_square() {
        return Err(Error::Usage(format!(
            "{}: A must be square, but it is {} x {}",
            a_path.display(),
            a.nrows(),
            a.ncols()
        )));
    }
    let b = match b_path {
        Some(p) => {
            let (_, b) = read_pattern(p, zero_tol)?;
            if b.nrows() != a.nrows() {
                return Err(Error::Usage(format!(
                    "{}: B has {} rows but A is {} x {}: B needs one row per state",
                    p.display(),
                    b.nrows(),
                    a.nrows(),
                    a.ncols()
                )));
            }
            Some(b)
        }
        None => None,
    };
    let mut timings = Timings {
        read: ms(t),
        ..Timings::default()
    };
    let t = Instant::now();
    let scc = strongly_connected_components(&a)?;
    timings.scc = ms(t);
    let t = Instant::now();
    let tr = maximum_matching(&a).size;
    timings.term_rank = ms(t);
    let n = a.nrows();
    let (mut unreachable_states, mut structurally_controllable, mut dilation_deficiency) =
        (None, None, None);
    if let Some(b) = &b {
        let t = Instant::now();
        // Lin's test computes the reachability itself: one call, not two
        let v = structural_controllability(&a, b)?;
        timings.reachability = Some(ms(t));
        unreachable_states = Some(v.unreachable_states);
        structurally_controllable = Some(v.controllable);
        dilation_deficiency = Some(v.dilation_deficiency);
    }
    let t = Instant::now();
    let ded = min_dedicated_inputs(&a)?;
    timings.min_dedicated_inputs = ms(t);
    Ok(StructureSummary {
        n,
        nnz: a.nnz(),
        term_rank: tr,
        blocks: scc.to_vecs(),
        unreachable_states,
        structurally_controllable,
        dilation_deficiency,
        min_inputs: if n == 0 { 0 } else { (n - tr).max(1) },
        min_dedicated_inputs: ded.count,
        timings,
    })
}

/// The output of `flexspace eig`.
#[derive(Clone, Debug, Serialize)]
pub struct EigSummary {
    /// Order of the matrix.
    pub n: usize,
    /// All eigenvalues as `[re, im]`, block by block.
    pub eigenvalues: Vec<[f64; 2]>,
    /// The strongly connected blocks (0-based states), in block-lower-triangular order.
    pub blocks: Vec<Vec<usize>>,
    /// The eigenvalues of each block as `[re, im]`.
    pub block_eigenvalues: Vec<Vec<[f64; 2]>>,
    /// Milliseconds: reading, and the block eigen-solve.
    pub timings: EigTimings,
}

/// Timings of `flexspace eig`.
#[derive(Clone, Debug, Serialize)]
pub struct EigTimings {
    /// Reading the file.
    pub read: f64,
    /// SCC + per-block eigenvalues.
    pub eig: f64,
}

/// `flexspace eig A.mtx [--zero-tol T]`.
///
/// # Errors
/// File errors; a pattern file (no values); non-square matrices; NaN/Inf; no convergence.
pub fn eig_summary(a_path: &Path, zero_tol: f64) -> Result<EigSummary, Error> {
    let t = Instant::now();
    let m = read_matrix_market(a_path)?;
    if m.field == MtxField::Pattern {
        return Err(Error::Usage(format!(
            "{}: a pattern file has no values; eigenvalues need a real or integer matrix",
            a_path.display()
        )));
    }
    let read = ms(t);
    let t = Instant::now();
    let opts = EigOptions { zero_tol };
    let by_block = eigenvalues_by_blocks(&m.csr, &opts)?;
    let eig = ms(t);
    Ok(EigSummary {
        n: m.csr.nrows(),
        eigenvalues: by_block.all().iter().map(|z| [z.re, z.im]).collect(),
        block_eigenvalues: by_block
            .eigenvalues
            .iter()
            .map(|b| b.iter().map(|z| [z.re, z.im]).collect())
            .collect(),
        blocks: by_block.blocks,
        timings: EigTimings { read, eig },
    })
}

/// Largest order accepted for dense kernels from a file (a 10⁴ × 10⁴ dense matrix is 800 MB).
pub const MAX_DENSE_ORDER: usize = 10_000;

/// Reads a square real matrix from a Matrix Market file into a dense faer matrix.
///
/// # Errors
/// File errors; a pattern file; not square; larger than [`MAX_DENSE_ORDER`].
pub fn read_dense_square(path: &Path) -> Result<faer::Mat<f64>, Error> {
    let m = read_matrix_market(path)?;
    if m.field == MtxField::Pattern {
        return Err(Error::Usage(format!(
            "{}: a pattern file has no values; this needs a real or integer matrix",
            path.display()
        )));
    }
    let (r, c) = (m.csr.nrows(), m.csr.ncols());
    if r != c {
        return Err(Error::Usage(format!(
            "{}: the matrix must be square, but it is {r} x {c}",
            path.display()
        )));
    }
    if r > MAX_DENSE_ORDER {
        return Err(Error::Usage(format!(
            "{}: order {r} exceeds the dense limit {MAX_DENSE_ORDER}",
            path.display()
        )));
    }
    let mut a = faer::Mat::<f64>::zeros(r, r);
    for (i, j, &v) in m.csr.triplet_iter() {
        a[(i, j)] = v;
    }
    Ok(a)
}

/// The output of `flexspace charpoly`.
#[derive(Clone, Debug, Serialize)]
pub struct CharpolySummary {
    /// Order of the matrix.
    pub n: usize,
    /// The method used.
    pub method: crate::linalg::CharpolyMethod,
    /// Monic coefficients, highest degree first.
    pub coefficients: Vec<f64>,
}

/// `flexspace charpoly A.mtx [--method …]`.
///
/// # Errors
/// As [`read_dense_square`] and [`crate::linalg::charpoly`].
pub fn charpoly_summary(
    path: &Path,
    method: crate::linalg::CharpolyMethod,
) -> Result<CharpolySummary, Error> {
    let a = read_dense_square(path)?;
    let p = crate::linalg::charpoly(a.as_ref(), method)?;
    Ok(CharpolySummary {
        n: a.nrows(),
        method,
        coefficients: p.coefficients,
    })
}
