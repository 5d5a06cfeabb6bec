//! Boolean sparsity patterns in compressed sparse row (CSR) form.

use super::StructureError;

/// A Boolean sparsity pattern of an `nrows × ncols` matrix, stored as CSR with sorted, unique
/// column indices in every row.
///
/// A pattern is what the graph-theoretic kernels of Chapter III of NASA CR-169360 work on: which
/// entries of a system matrix are (structurally) nonzero, never their values.
///
/// # Construction
/// * [`Pattern::from_entries`] — from `(row, col)` pairs; duplicates are merged.
/// * [`Pattern::from_triplets`] — from numeric `(row, col, value)` triplets with a zero threshold:
///   duplicates are **summed first** (the usual COO convention, as nalgebra-sparse and SciPy do),
///   then `|a| ≤ zero_tol` counts as zero. NaN and ±Inf are rejected with their position.
/// * [`Pattern::from_sparse`] — from a faer compressed-column matrix with a zero threshold.
/// * [`Pattern::from_dense`] — from a dense faer matrix with a zero threshold.
///
/// # Complexity
/// Construction is a counting sort: O(nnz + nrows) time and memory; no dense `nrows × ncols`
/// storage is ever allocated.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pattern {
    nrows: usize,
    ncols: usize,
    row_ptr: Vec<usize>,
    col_idx: Vec<u32>,
}

/// Largest number of rows or columns of a [`Pattern`]: column indices are stored as `u32`
/// (half the memory traffic of `usize` in the graph kernels, which are memory-bound).
pub const MAX_PATTERN_DIM: usize = u32::MAX as usize - 1;

fn check_dims(nrows: usize, ncols: usize) -> Result<(), StructureError> {
    if nrows > MAX_PATTERN_DIM || ncols > MAX_PATTERN_DIM {
        return Err(StructureError::TooLarge { nrows, ncols });
    }
    Ok(())
}

impl Pattern {
    /// The empty (all-zero) pattern of the given shape.
    ///
    /// # Panics
    /// When a dimension exceeds [`MAX_PATTERN_DIM`].
    #[track_caller]
    pub fn empty(nrows: usize, ncols: usize) -> Self {
        assert!(
            nrows <= MAX_PATTERN_DIM && ncols <= MAX_PATTERN_DIM,
            "pattern dimension too large"
        );
        Pattern {
            nrows,
            ncols,
            row_ptr: vec![0; nrows + 1],
            col_idx: Vec::new(),
        }
    }

    /// The identity pattern of order `n`.
    ///
    /// # Panics
    /// When `n` exceeds [`MAX_PATTERN_DIM`].
    #[track_caller]
    pub fn identity(n: usize) -> Self {
        assert!(n <= MAX_PATTERN_DIM, "pattern dimension too large");
        Pattern {
            nrows: n,
            ncols: n,
            row_ptr: (0..=n).collect(),
            col_idx: (0..n as u32).collect(),
        }
    }

    /// Builds a pattern from `(row, col)` pairs (0-based). Duplicates are merged.
    ///
    /// # Errors
    /// [`StructureError::IndexOutOfRange`] naming the first pair outside the shape.
    pub fn from_entries<I>(nrows: usize, ncols: usize, entries: I) -> Result<Self, StructureError>
    where
        I: IntoIterator<Item = (usize, usize)>,
    {
        check_dims(nrows, ncols)?;
        let entries: Vec<(usize, usize)> = entries.into_iter().collect();
        for &(i, j) in &entries {
            if i >= nrows || j >= ncols {
                return Err(StructureError::IndexOutOfRange {
                    row: i,
                    col: j,
                    nrows,
                    ncols,
                });
            }
        }
        Ok(Self::from_valid_entries(nrows, ncols, &entries))
    }

    /// Counting-sort construction from in-range pairs.
    fn from_valid_entries(nrows: usize, ncols: usize, entries: &[(usize, usize)]) -> Self {
        let mut count = vec![0usize; nrows + 1];
        for &(i, _) in entries {
            count[i + 1] += 1;
        }
        for i in 0..nrows {
            count[i + 1] += count[i];
        }
        let mut next = count.clone();
        let mut cols = vec![0u32; entries.len()];
        for &(i, j) in entries {
            cols[next[i]] = j as u32;
            next[i] += 1;
        }
        // Sort and dedup each row, compacting in place.
        let mut row_ptr = vec![0usize; nrows + 1];
        let mut out = 0usize;
        for i in 0..nrows {
            let (s, e) = (count[i], count[i + 1]);
            let row = &mut cols[s..e];
            row.sort_unstable();
            let mut last = u32::MAX;
            for k in s..e {
                let j = cols[k];
                if j != last {
                    cols[out] = j;
                    out += 1;
                    last = j;
                }
            }
            row_ptr[i + 1] = out;
        }
        cols.truncate(out);
        Pattern {
            nrows,
            ncols,
            row_ptr,
            col_idx: cols,
        }
    }

    /// Builds a pattern from numeric triplets `(row, col, value)`.
    ///
    /// Duplicate positions are summed, then an entry is structurally nonzero when
    /// `|sum| > zero_tol` (so `zero_tol = 0` keeps every exact nonzero; the report uses `1e-5`
    /// for Table 5.2).
    ///
    /// # Errors
    /// * [`StructureError::NonFinite`] for a NaN/±Inf value or a negative/NaN `zero_tol`;
    /// * [`StructureError::IndexOutOfRange`] for a position outside the shape.
    pub fn from_triplets(
        nrows: usize,
        ncols: usize,
        triplets: &[(usize, usize, f64)],
        zero_tol: f64,
    ) -> Result<Self, StructureError> {
        check_zero_tol(zero_tol)?;
        check_dims(nrows, ncols)?;
        let mut summed: Vec<(usize, usize, f64)> = Vec::with_capacity(triplets.len());
        for &(i, j, v) in triplets {
            if i >= nrows || j >= ncols {
                return Err(StructureError::IndexOutOfRange {
                    row: i,
                    col: j,
                    nrows,
                    ncols,
                });
            }
            if !v.is_finite() {
                return Err(StructureError::NonFinite {
                    row: i,
                    col: j,
                    value: v,
                });
            }
            summed.push((i, j, v));
        }
        summed.sort_unstable_by_key(|&(i, j, _)| (i, j));
        let mut merged: Vec<(usize, usize, f64)> = Vec::with_capacity(summed.len());
        for (i, j, v) in summed {
            match merged.last_mut() {
                Some(last) if last.0 == i && last.1 == j => last.2 += v,
                _ => merged.push((i, j, v)),
            }
        }
        // (a sum of finite values can overflow to ±Inf: from_values reports it)
        Self::from_values(nrows, ncols, merged, zero_tol)
    }

    /// Builds a pattern from a faer compressed-column matrix, with `|a| ≤ zero_tol` counting as
    /// zero (a compressed matrix has no duplicate positions; explicit zeros are dropped).
    ///
    /// Algorithm: the transpose by a counting sort by row, the columns visited in order so each
    /// row comes out sorted. O(nnz + nrows + ncols); 4 bytes an entry beside the matrix.
    ///
    /// # Errors
    /// [`StructureError::NonFinite`] for NaN/±Inf, [`StructureError::BadZeroTolerance`],
    /// [`StructureError::TooLarge`].
    pub fn from_sparse(
        a: faer::sparse::SparseColMatRef<'_, usize, f64>,
        zero_tol: f64,
    ) -> Result<Self, StructureError> {
        check_zero_tol(zero_tol)?;
        let (nrows, ncols) = (a.nrows(), a.ncols());
        check_dims(nrows, ncols)?;
        let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        let mut row_ptr = vec![0usize; nrows + 1];
        for j in 0..ncols {
            for p in cp[j]..cp[j + 1] {
                if !v[p].is_finite() {
                    return Err(StructureError::NonFinite {
                        row: ri[p],
                        col: j,
                        value: v[p],
                    });
                }
                if v[p].abs() > zero_tol {
                    row_ptr[ri[p] + 1] += 1;
                }
            }
        }
        for i in 0..nrows {
            row_ptr[i + 1] += row_ptr[i];
        }
        let mut next = row_ptr.clone();
        let mut col_idx = vec![0u32; row_ptr[nrows]];
        for j in 0..ncols {
            for p in cp[j]..cp[j + 1] {
                if v[p].abs() > zero_tol {
                    col_idx[next[ri[p]]] = j as u32;
                    next[ri[p]] += 1;
                }
            }
        }
        Ok(Pattern {
            nrows,
            ncols,
            row_ptr,
            col_idx,
        })
    }

    /// The shared tail of the numeric constructors: rejects NaN/±Inf (naming the entry), drops
    /// `|a| ≤ zero_tol`, and builds the pattern from in-range positions without duplicates.
    fn from_values<I>(
        nrows: usize,
        ncols: usize,
        values: I,
        zero_tol: f64,
    ) -> Result<Self, StructureError>
    where
        I: IntoIterator<Item = (usize, usize, f64)>,
    {
        check_zero_tol(zero_tol)?;
        check_dims(nrows, ncols)?;
        let mut entries = Vec::new();
        for (i, j, v) in values {
            if !v.is_finite() {
                return Err(StructureError::NonFinite {
                    row: i,
                    col: j,
                    value: v,
                });
            }
            if v.abs() > zero_tol {
                entries.push((i, j));
            }
        }
        Ok(Self::from_valid_entries(nrows, ncols, &entries))
    }

    /// Builds a pattern from a dense faer matrix, with `|a| ≤ zero_tol` counting as zero.
    ///
    /// # Errors
    /// [`StructureError::NonFinite`] for NaN/±Inf.
    pub fn from_dense(a: faer::MatRef<'_, f64>, zero_tol: f64) -> Result<Self, StructureError> {
        let values = (0..a.nrows()).flat_map(|i| (0..a.ncols()).map(move |j| (i, j, a[(i, j)])));
        Self::from_values(a.nrows(), a.ncols(), values, zero_tol)
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.nrows
    }
    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.ncols
    }
    /// Number of structurally nonzero entries.
    pub fn nnz(&self) -> usize {
        self.col_idx.len()
    }
    /// Whether the pattern is square.
    pub fn is_square(&self) -> bool {
        self.nrows == self.ncols
    }
    /// The sorted column indices of row `i` (as `u32`; see [`MAX_PATTERN_DIM`]).
    #[track_caller]
    pub fn row(&self, i: usize) -> &[u32] {
        &self.col_idx[self.row_ptr[i]..self.row_ptr[i + 1]]
    }
    /// CSR row pointers (length `nrows + 1`).
    pub fn row_ptr(&self) -> &[usize] {
        &self.row_ptr
    }
    /// CSR column indices.
    pub fn col_idx(&self) -> &[u32] {
        &self.col_idx
    }
    /// Whether entry `(i, j)` is structurally nonzero (binary search, O(log row length)).
    pub fn contains(&self, i: usize, j: usize) -> bool {
        i < self.nrows && j < self.ncols && self.row(i).binary_search(&(j as u32)).is_ok()
    }
    /// All `(row, col)` entries in row-major order.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.nrows).flat_map(move |i| self.row(i).iter().map(move |&j| (i, j as usize)))
    }

    /// The transposed pattern, O(nnz + n).
    pub fn transpose(&self) -> Pattern {
        let mut count = vec![0usize; self.ncols + 1];
        for &j in &self.col_idx {
            count[j as usize + 1] += 1;
        }
        for j in 0..self.ncols {
            count[j + 1] += count[j];
        }
        let mut next = count.clone();
        let mut rows = vec![0u32; self.col_idx.len()];
        for i in 0..self.nrows {
            for &j in self.row(i) {
                let j = j as usize;
                rows[next[j]] = i as u32;
                next[j] += 1;
            }
        }
        // Rows were visited in increasing order, so every transposed row is already sorted.
        Pattern {
            nrows: self.ncols,
            ncols: self.nrows,
            row_ptr: count,
            col_idx: rows,
        }
    }

    /// Horizontal concatenation `[self other]`.
    ///
    /// # Errors
    /// [`StructureError::ShapeMismatch`] when the row counts differ.
    pub fn hcat(&self, other: &Pattern) -> Result<Pattern, StructureError> {
        if self.nrows != other.nrows {
            return Err(StructureError::ShapeMismatch {
                what: "horizontal concatenation [A B]",
                expected: format!("{} rows", self.nrows),
                found: format!("{} rows", other.nrows),
            });
        }
        check_dims(self.nrows, self.ncols + other.ncols)?;
        let mut row_ptr = Vec::with_capacity(self.nrows + 1);
        let mut col_idx = Vec::with_capacity(self.nnz() + other.nnz());
        let shift = self.ncols as u32;
        row_ptr.push(0);
        for i in 0..self.nrows {
            col_idx.extend_from_slice(self.row(i));
            col_idx.extend(other.row(i).iter().map(|&j| j + shift));
            row_ptr.push(col_idx.len());
        }
        Ok(Pattern {
            nrows: self.nrows,
            ncols: self.ncols + other.ncols,
            row_ptr,
            col_idx,
        })
    }

    /// The submatrix made of the given columns, in the given order.
    ///
    /// # Errors
    /// [`StructureError::IndexOutOfRange`] for a column outside the pattern.
    pub fn select_columns(&self, cols: &[usize]) -> Result<Pattern, StructureError> {
        let mut new_index = vec![usize::MAX; self.ncols];
        for (k, &c) in cols.iter().enumerate() {
            if c >= self.ncols {
                return Err(StructureError::IndexOutOfRange {
                    row: 0,
                    col: c,
                    nrows: self.nrows,
                    ncols: self.ncols,
                });
            }
            new_index[c] = k;
        }
        let mut entries = Vec::new();
        for i in 0..self.nrows {
            for &j in self.row(i) {
                if new_index[j as usize] != usize::MAX {
                    // a column listed twice keeps its last position; list each column once
                    entries.push((i, new_index[j as usize]));
                }
            }
        }
        Ok(Self::from_valid_entries(self.nrows, cols.len(), &entries))
    }

    /// The pattern of `P A Qᵀ` where row `i` of the result is row `row_perm[i]` of `self` and
    /// column `j` of the result is column `col_perm[j]` of `self` (both permutations given as
    /// "new position → old index").
    ///
    /// # Errors
    /// [`StructureError::NotAPermutation`] when either vector is not a permutation of the right
    /// length.
    pub fn permute(
        &self,
        row_perm: &[usize],
        col_perm: &[usize],
    ) -> Result<Pattern, StructureError> {
        let row_inv = inverse_permutation(row_perm, self.nrows, "row permutation")?;
        let col_inv = inverse_permutation(col_perm, self.ncols, "column permutation")?;
        let entries: Vec<(usize, usize)> = self
            .entries()
            .map(|(i, j)| (row_inv[i], col_inv[j]))
            .collect();
        Ok(Self::from_valid_entries(self.nrows, self.ncols, &entries))
    }

    /// The rows that have at least one nonzero.
    pub fn nonempty_rows(&self) -> Vec<bool> {
        (0..self.nrows).map(|i| !self.row(i).is_empty()).collect()
    }
}

/// Inverts a permutation given as "new position → old index".
///
/// # Errors
/// [`StructureError::NotAPermutation`] when `perm` is not a permutation of `0..n`.
pub fn inverse_permutation(
    perm: &[usize],
    n: usize,
    what: &'static str,
) -> Result<Vec<usize>, StructureError> {
    if perm.len() != n {
        return Err(StructureError::NotAPermutation {
            what,
            detail: format!("length {} but {} expected", perm.len(), n),
        });
    }
    let mut inv = vec![usize::MAX; n];
    for (new, &old) in perm.iter().enumerate() {
        if old >= n || inv[old] != usize::MAX {
            return Err(StructureError::NotAPermutation {
                what,
                detail: format!("entry {new} = {old} is out of range or repeated"),
            });
        }
        inv[old] = new;
    }
    Ok(inv)
}
/// Coordinate (COO) arrays of a sparse matrix: entry k at (`rows[k]`, `cols[k]`) (0-based) with
/// value `vals[k]`, or 1 for every entry when `vals` is empty (a pattern); duplicates allowed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CooArrays {
    /// Rows (0-based).
    pub rows: Vec<u32>,
    /// Columns (0-based).
    pub cols: Vec<u32>,
    /// Values: one per entry, or none.
    pub vals: Vec<f64>,
}

/// What [`Pattern::from_coo`] did with the entries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct CooSummary {
    /// Entries summed into an earlier entry at the same position.
    pub duplicates: usize,
    /// Positions dropped because their (summed) value is within the zero threshold.
    pub dropped: usize,
}

impl Pattern {
    /// The pattern of coordinate arrays, consuming them: duplicates summed, then positions with
    /// `|sum| ≤ zero_tol` dropped (the same pattern as [`Pattern::from_sparse`] of the summed
    /// matrix).
    ///
    /// Algorithm: a counting sort by row (two scatters, the columns' and then the values', each
    /// array freed once read) — none when the arrays already run row by row, as a file written
    /// by rows does: the arrays are then the row lists — each row sorted by column only when it
    /// is not already increasing, duplicates merged in place. O(nnz + nrows)
    /// for rows already in order, O(nnz log d) for d entries in the densest row. Peak memory: the
    /// arrays given (16 bytes an entry with values, 8 without) plus 12 bytes an entry with
    /// values (4 without); the pattern keeps 4 bytes an entry.
    ///
    /// # Errors
    /// [`StructureError::ShapeMismatch`] when the arrays' lengths differ,
    /// [`StructureError::IndexOutOfRange`], [`StructureError::NonFinite`] (the first such
    /// entry in the arrays' order), [`StructureError::BadZeroTolerance`],
    /// [`StructureError::TooLarge`].
    pub fn from_coo(
        nrows: usize,
        ncols: usize,
        coo: CooArrays,
        zero_tol: f64,
    ) -> Result<(Self, CooSummary), StructureError> {
        check_zero_tol(zero_tol)?;
        check_dims(nrows, ncols)?;
        let CooArrays { rows, cols, vals } = coo;
        let nnz = rows.len();
        if cols.len() != nnz || !(vals.is_empty() || vals.len() == nnz) {
            return Err(StructureError::ShapeMismatch {
                what: "coordinate arrays",
                expected: format!("{nnz} columns and {nnz} or no values"),
                found: format!("{} columns and {} values", cols.len(), vals.len()),
            });
        }
        let mut ptr = vec![0usize; nrows + 1];
        let mut in_row_order = true;
        let mut last_row = 0u32;
        for (k, (&i, &j)) in rows.iter().zip(&cols).enumerate() {
            in_row_order &= i >= last_row;
            last_row = i;
            if i as usize >= nrows || j as usize >= ncols {
                return Err(StructureError::IndexOutOfRange {
                    row: i as usize,
                    col: j as usize,
                    nrows,
                    ncols,
                });
            }
            if let Some(&v) = vals.get(k) {
                if !v.is_finite() {
                    return Err(StructureError::NonFinite {
                        row: i as usize,
                        col: j as usize,
                        value: v,
                    });
                }
            }
            ptr[i as usize + 1] += 1;
        }
        for i in 0..nrows {
            ptr[i + 1] += ptr[i];
        }
        if in_row_order {
            // the arrays already list the entries row by row (a file written by rows): the
            // columns and values are the row lists as they stand
            drop(rows);
            let (mut col_idx, mut v) = (cols, vals);
            let summary = merge_rows(&mut ptr, &mut col_idx, &mut v, zero_tol);
            return Ok((
                Pattern {
                    nrows,
                    ncols,
                    row_ptr: ptr,
                    col_idx,
                },
                summary,
            ));
        }
        // scatter: ptr[i] walks to the end of row i, then is moved back to its start
        let unshift = |ptr: &mut Vec<usize>| {
            for i in (1..=nrows).rev() {
                ptr[i] = ptr[i - 1];
            }
            ptr[0] = 0;
        };
        let mut col_idx = vec![0u32; nnz];
        for (&i, &j) in rows.iter().zip(&cols) {
            col_idx[ptr[i as usize]] = j;
            ptr[i as usize] += 1;
        }
        unshift(&mut ptr);
        drop(cols);
        let mut v = Vec::new();
        if !vals.is_empty() {
            v = vec![0.0f64; nnz];
            for (&i, &x) in rows.iter().zip(&vals) {
                v[ptr[i as usize]] = x;
                ptr[i as usize] += 1;
            }
            unshift(&mut ptr);
        }
        drop((rows, vals));
        let summary = merge_rows(&mut ptr, &mut col_idx, &mut v, zero_tol);
        Ok((
            Pattern {
                nrows,
                ncols,
                row_ptr: ptr,
                col_idx,
            },
            summary,
        ))
    }
}

/// Sorts each row of a row-compressed array by column (only rows not already increasing), sums
/// the values of equal columns, keeps the positions whose sum exceeds `zero_tol` in magnitude
/// (every position when `v` is empty), compacting `ptr` and `col` in place.
fn merge_rows(
    ptr: &mut [usize],
    col: &mut Vec<u32>,
    v: &mut Vec<f64>,
    zero_tol: f64,
) -> CooSummary {
    let values = !v.is_empty();
    let mut summary = CooSummary::default();
    let mut seg: Vec<(u32, f64)> = Vec::new();
    let mut w = 0;
    let nrows = ptr.len() - 1;
    for i in 0..nrows {
        let (a, b) = (ptr[i], ptr[i + 1]);
        ptr[i] = w;
        if !col[a..b].windows(2).all(|x| x[0] < x[1]) {
            seg.clear();
            if values {
                seg.extend(col[a..b].iter().copied().zip(v[a..b].iter().copied()));
            } else {
                seg.extend(col[a..b].iter().map(|&c| (c, 1.0)));
            }
            // stable: duplicates are summed in the arrays' order
            seg.sort_by_key(|e| e.0);
            for (k, &(c, x)) in seg.iter().enumerate() {
                col[a + k] = c;
                if values {
                    v[a + k] = x;
                }
            }
        }
        let mut p = a;
        while p < b {
            let c = col[p];
            let mut sum = if values { v[p] } else { 1.0 };
            p += 1;
            while p < b && col[p] == c {
                // a pattern's entries are ones: duplicates count
                sum += if values { v[p] } else { 1.0 };
                summary.duplicates += 1;
                p += 1;
            }
            if sum.abs() <= zero_tol {
                summary.dropped += 1;
            } else {
                col[w] = c;
                w += 1;
            }
        }
    }
    ptr[nrows] = w;
    col.truncate(w);
    col.shrink_to_fit();
    *v = Vec::new();
    summary
}

fn check_zero_tol(zero_tol: f64) -> Result<(), StructureError> {
    if zero_tol.is_nan() || zero_tol < 0.0 || zero_tol.is_infinite() {
        return Err(StructureError::BadZeroTolerance(zero_tol));
    }
    Ok(())
}
