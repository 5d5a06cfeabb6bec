//! Matrix Market files (the NIST exchange format): a reader of every real matrix the format
//! allows, and a writer.
//!
//! # What is read
//! The banner `%%MatrixMarket matrix <format> <field> <symmetry>` (its words in any case),
//! `coordinate` or `array` storage, the fields `real`, `integer` and `pattern` (a pattern's
//! values read as 1), the symmetries `general`, `symmetric` and `skew-symmetric` (expanded to
//! the full matrix). Comment lines (`%`) and blank lines may stand anywhere after the banner;
//! lines may end in LF or CRLF; numbers are separated by spaces or tabs. Refused, each with the
//! line it is on: a `complex` field, `hermitian` symmetry (which needs one), an `array`
//! `pattern`, a symmetric or skew-symmetric matrix that is not square, a diagonal entry of a
//! skew-symmetric matrix, an index outside the declared shape (indices are 1-based), a value
//! that is not a number of the field or is not finite, too many or too few entries, a
//! dimension of 0 or beyond [`MAX_DIMENSION`], and text that is not ASCII where numbers stand.
//!
//! # Algorithm
//! One pass over the bytes: the header, then each entry line tokenised in place (no allocation
//! per entry), the entries stored as (row, col, value) in three arrays; then a counting sort by
//! column and a sort of each column by row, duplicates summed (their count is reported). Memory:
//! 16 bytes per entry for the triplets plus the compressed-column matrix. O(nnz log d) for d
//! entries in the densest column.
//!
//! Written by hand: nalgebra-sparse's reader (pest) needs the whole text as a string and its
//! messages name no line; the property tests keep it as the oracle.

use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};

use super::IoError;

/// Largest number of rows or columns accepted from a file (2²⁶ ≈ 6.7 · 10⁷: the column pointers
/// and the O(n) work arrays of the graph kernels then stay below about 2 GiB). Declared sizes are
/// checked against it *before* anything of that size is allocated, so a file that declares a
/// huge matrix with few entries is an error, not an out-of-memory abort.
pub const MAX_DIMENSION: u64 = 1 << 26;

/// Largest number of stored entries accepted (2³¹: the triplets then take 32 GiB at most; the
/// declared count is checked before anything of that size is allocated).
pub const MAX_ENTRIES: u64 = 1 << 31;

/// The storage of a Matrix Market file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MtxFormat {
    /// `coordinate`: (row, column, value) per line.
    Coordinate,
    /// `array`: every value (or the lower triangle for symmetric storage), column by column.
    Array,
}

/// The field of a Matrix Market file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MtxField {
    /// `real`
    Real,
    /// `integer`
    Integer,
    /// `pattern`: positions only (values read as 1).
    Pattern,
}

/// The symmetry of a Matrix Market file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MtxSymmetry {
    /// Every entry stored.
    General,
    /// `a_ji = a_ij`: one triangle stored.
    Symmetric,
    /// `a_ji = −a_ij`, zero diagonal: the strictly lower triangle stored.
    SkewSymmetric,
}

/// A matrix read from a Matrix Market file.
#[derive(Clone, Debug)]
pub struct MtxMatrix {
    /// The matrix (compressed columns, rows sorted within each column), duplicates summed,
    /// symmetric and skew-symmetric storage expanded. Structural entries whose value is 0 (an
    /// explicit `0` in the file, or duplicates that cancel) are kept.
    pub matrix: SparseColMat<usize, f64>,
    /// The storage of the file.
    pub format: MtxFormat,
    /// The field of the file.
    pub field: MtxField,
    /// The symmetry of the file.
    pub symmetry: MtxSymmetry,
    /// Number of duplicate `(row, col)` entries summed into an earlier one.
    pub duplicates: usize,
}

impl MtxMatrix {
    /// The entries as 0-based `(row, col, value)` triplets, column by column.
    pub fn triplets(&self) -> Vec<(usize, usize, f64)> {
        triplets(self.matrix.as_ref())
    }

    /// The matrix as a dense faer matrix.
    pub fn to_dense(&self) -> faer::Mat<f64> {
        self.matrix.to_dense()
    }
}

/// The entries of a compressed-column matrix as 0-based `(row, col, value)`, column by column.
pub fn triplets(a: SparseColMatRef<'_, usize, f64>) -> Vec<(usize, usize, f64)> {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let mut out = Vec::with_capacity(v.len());
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            out.push((ri[p], j, v[p]));
        }
    }
    out
}

/// Reads a Matrix Market file (see the module documentation for what is accepted).
///
/// # Errors
/// [`IoError::Io`] when the file cannot be read; otherwise as [`parse_matrix_market`].
pub fn read_matrix_market(path: &std::path::Path) -> Result<MtxMatrix, IoError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| IoError::Io {
        path: name.clone(),
        source: e,
    })?;
    parse_matrix_market_bytes(&bytes, &name)
}

/// Parses Matrix Market text. `source_name` names the input in error messages.
///
/// # Errors
/// [`IoError::Parse`] naming the 1-based line: a malformed banner or size line, an unsupported
/// field or symmetry, a malformed entry, an index out of range, too many or too few entries;
/// [`IoError::TooLarge`] for a declared size beyond [`MAX_DIMENSION`] or [`MAX_ENTRIES`];
/// a NaN or infinite value is [`IoError::Parse`] too, naming the entry (1-based, as in the file).
pub fn parse_matrix_market(text: &str, source_name: &str) -> Result<MtxMatrix, IoError> {
    parse_matrix_market_bytes(text.as_bytes(), source_name)
}

/// The lines of a text: `(1-based number, content without the line end)`.
struct Lines<'a> {
    rest: &'a [u8],
    number: usize,
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, &'a [u8]);
    fn next(&mut self) -> Option<Self::Item> {
        if self.rest.is_empty() {
            return None;
        }
        let end = self
            .rest
            .iter()
            .position(|&b| b == b'\n')
            .unwrap_or(self.rest.len());
        let mut line = &self.rest[..end];
        self.rest = self.rest.get(end + 1..).unwrap_or(&[]);
        if let [head @ .., b'\r'] = line {
            line = head;
        }
        self.number += 1;
        Some((self.number, line))
    }
}

/// Whether a line is blank or a comment (skipped anywhere after the banner).
fn skipped(line: &[u8]) -> bool {
    match line.iter().position(|b| !b.is_ascii_whitespace()) {
        None => true,
        Some(k) => line[k] == b'%',
    }
}

/// The whitespace-separated tokens of a line.
fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| *b == b' ' || *b == b'\t' || *b == b'\x0b' || *b == b'\x0c')
        .filter(|t| !t.is_empty())
}

/// A token shown in a message.
fn shown(t: &[u8]) -> String {
    super::excerpt(&String::from_utf8_lossy(t))
}

/// The header of a file.
struct Header {
    format: MtxFormat,
    field: MtxField,
    symmetry: MtxSymmetry,
    nrows: usize,
    ncols: usize,
    /// Entries to read (coordinate: as declared; array: the values stored).
    entries: usize,
}

/// The parse error at a line.
fn at(source_name: &str, line: usize, message: String) -> IoError {
    IoError::Parse {
        source_name: source_name.to_string(),
        message: format!("line {line}: {message}"),
    }
}

/// A non-negative decimal integer token (at most 19 digits).
fn unsigned(t: &[u8]) -> Option<u64> {
    if t.is_empty() || t.len() > 19 || !t.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(t.iter().fold(0u64, |a, &d| a * 10 + u64::from(d - b'0')))
}

/// The banner's words.
fn banner(
    line: usize,
    text: &[u8],
    name: &str,
) -> Result<(MtxFormat, MtxField, MtxSymmetry), IoError> {
    let words: Vec<String> = tokens(text)
        .map(|w| String::from_utf8_lossy(w).to_ascii_lowercase())
        .collect();
    if words.len() != 5 || words[0] != "%%matrixmarket" || words[1] != "matrix" {
        return Err(at(
            name,
            line,
            format!(
                "expected '%%MatrixMarket matrix <coordinate|array> <field> <symmetry>', found '{}'",
                shown(text)
            ),
        ));
    }
    let format = match words[2].as_str() {
        "coordinate" => MtxFormat::Coordinate,
        "array" => MtxFormat::Array,
        other => {
            return Err(at(
                name,
                line,
                format!("unknown format '{}'", super::excerpt(other)),
            ))
        }
    };
    let field = match words[3].as_str() {
        "real" | "double" => MtxField::Real,
        "integer" => MtxField::Integer,
        "pattern" => MtxField::Pattern,
        "complex" => {
            return Err(at(
                name,
                line,
                "complex matrices are not supported (system matrices are real)".into(),
            ))
        }
        other => {
            return Err(at(
                name,
                line,
                format!("unknown field '{}'", super::excerpt(other)),
            ))
        }
    };
    let symmetry = match words[4].as_str() {
        "general" => MtxSymmetry::General,
        "symmetric" => MtxSymmetry::Symmetric,
        "skew-symmetric" => MtxSymmetry::SkewSymmetric,
        "hermitian" => {
            return Err(at(
                name,
                line,
                "hermitian symmetry needs a complex field, which is not supported".into(),
            ))
        }
        other => {
            return Err(at(
                name,
                line,
                format!("unknown symmetry '{}'", super::excerpt(other)),
            ))
        }
    };
    if field == MtxField::Pattern && symmetry == MtxSymmetry::SkewSymmetric {
        return Err(at(
            name,
            line,
            "a pattern has no values to be skew-symmetric".into(),
        ));
    }
    if format == MtxFormat::Array && field == MtxField::Pattern {
        return Err(at(
            name,
            line,
            "an array file cannot have the pattern field".into(),
        ));
    }
    Ok((format, field, symmetry))
}

/// The banner and the size line.
fn header(lines: &mut Lines<'_>, name: &str) -> Result<Header, IoError> {
    let (hline, htext) = loop {
        match lines.next() {
            None => {
                return Err(IoError::Parse {
                    source_name: name.to_string(),
                    message: "empty input: expected a '%%MatrixMarket matrix ...' header".into(),
                })
            }
            Some((_, l)) if l.iter().all(u8::is_ascii_whitespace) => continue,
            Some(l) => break l,
        }
    };
    let (format, field, symmetry) = banner(hline, htext, name)?;
    let (sline, size) = loop {
        match lines.next() {
            None => {
                return Err(IoError::Parse {
                    source_name: name.to_string(),
                    message: "missing size line after the header".into(),
                })
            }
            Some((_, l)) if skipped(l) => continue,
            Some(l) => break l,
        }
    };
    let want = if format == MtxFormat::Coordinate {
        3
    } else {
        2
    };
    let nums: Vec<Option<u64>> = tokens(size).map(unsigned).collect();
    if nums.len() != want || nums.iter().any(Option::is_none) {
        return Err(at(
            name,
            sline,
            format!(
                "expected {want} non-negative integers (rows, columns{}), found '{}'",
                if want == 3 { ", entries" } else { "" },
                shown(size)
            ),
        ));
    }
    let nums: Vec<u64> = nums.into_iter().flatten().collect();
    let (nrows, ncols) = (nums[0], nums[1]);
    let too_large = || IoError::TooLarge {
        source_name: name.to_string(),
        nrows,
        ncols,
        limit: MAX_DIMENSION,
    };
    if nrows > MAX_DIMENSION || ncols > MAX_DIMENSION {
        return Err(too_large());
    }
    if format == MtxFormat::Coordinate && (nrows == 0 || ncols == 0) && nums[2] > 0 {
        return Err(at(
            name,
            sline,
            format!("a {nrows} x {ncols} matrix cannot hold {} entries", nums[2]),
        ));
    }
    if nrows == 0 || ncols == 0 {
        return Err(at(
            name,
            sline,
            format!(
                "the matrix is {nrows} x {ncols}: empty (a system needs at least one row and column)"
            ),
        ));
    }
    if symmetry != MtxSymmetry::General && nrows != ncols {
        return Err(at(
            name,
            sline,
            format!("a {symmetry:?} matrix must be square, but it is declared {nrows} x {ncols}"),
        ));
    }
    let entries = match (format, symmetry) {
        (MtxFormat::Coordinate, _) => nums[2],
        (MtxFormat::Array, MtxSymmetry::General) => nrows * ncols,
        (MtxFormat::Array, MtxSymmetry::Symmetric) => nrows * (nrows + 1) / 2,
        (MtxFormat::Array, MtxSymmetry::SkewSymmetric) => nrows * (nrows - 1) / 2,
    };
    if format == MtxFormat::Array && entries > MAX_DIMENSION {
        return Err(too_large());
    }
    if entries > MAX_ENTRIES {
        return Err(at(
            name,
            sline,
            format!("{entries} entries declared: more than the limit {MAX_ENTRIES}"),
        ));
    }
    Ok(Header {
        format,
        field,
        symmetry,
        nrows: nrows as usize,
        ncols: ncols as usize,
        entries: entries as usize,
    })
}

/// The value of entry (i, j) (0-based) on a line: a number of the field, finite.
fn checked_value(
    tok: &[u8],
    field: MtxField,
    name: &str,
    line: usize,
    i: usize,
    j: usize,
) -> Result<f64, IoError> {
    let v = value(tok, field).ok_or_else(|| {
        at(
            name,
            line,
            format!(
                "entry ({}, {}): '{}' is not {} number",
                i + 1,
                j + 1,
                shown(tok),
                if field == MtxField::Integer {
                    "an integer"
                } else {
                    "a real"
                }
            ),
        )
    })?;
    if !v.is_finite() {
        return Err(not_finite(name, line, i, j, tok));
    }
    Ok(v)
}

/// The error for a NaN or infinite value at (i, j) (0-based) on a line.
fn not_finite(name: &str, line: usize, i: usize, j: usize, tok: &[u8]) -> IoError {
    at(
        name,
        line,
        format!(
            "entry ({}, {}) = '{}' is not finite (NaN and Inf are not data)",
            i + 1,
            j + 1,
            shown(tok)
        ),
    )
}

/// A value token of the field; `None` when it is not a number of the field.
fn value(t: &[u8], field: MtxField) -> Option<f64> {
    let s = std::str::from_utf8(t).ok()?;
    match field {
        MtxField::Integer => {
            let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
            if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            s.parse::<f64>().ok()
        }
        _ => {
            // Rust also reads "inf", "NaN", "infinity": those are refused as non-finite by the
            // caller, with their position
            s.parse::<f64>().ok()
        }
    }
}

/// The (row, col, value) triplets of a file, 0-based, in file order (symmetric storage not yet
/// expanded).
struct Triplets {
    rows: Vec<u32>,
    cols: Vec<u32>,
    vals: Vec<f64>,
}

/// The entries of a coordinate file.
fn coordinate_entries(lines: &mut Lines<'_>, h: &Header, name: &str) -> Result<Triplets, IoError> {
    // a declared count is not trusted with memory: each entry takes at least 4 bytes of text
    let cap = h.entries.min(lines.rest.len() / 4 + 1);
    let mut t = Triplets {
        rows: Vec::with_capacity(cap),
        cols: Vec::with_capacity(cap),
        vals: Vec::with_capacity(if h.field == MtxField::Pattern { 0 } else { cap }),
    };
    let per = if h.field == MtxField::Pattern { 2 } else { 3 };
    let mut last = 0;
    for (ln, line) in lines.by_ref() {
        if skipped(line) {
            continue;
        }
        last = ln;
        if t.rows.len() == h.entries {
            return Err(at(
                name,
                ln,
                format!("more entries than the {} the size line declares", h.entries),
            ));
        }
        let mut tok = tokens(line);
        let mut fields: [&[u8]; 3] = [&[], &[], &[]];
        let mut count = 0;
        for x in tok.by_ref() {
            if count < 3 {
                fields[count] = x;
            }
            count += 1;
        }
        if count != per {
            return Err(at(
                name,
                ln,
                format!(
                    "expected {per} fields (row, column{}), found {count} in '{}'",
                    if per == 3 { ", value" } else { "" },
                    shown(line)
                ),
            ));
        }
        let index = |k: usize, what: &str, bound: usize| -> Result<u32, IoError> {
            match unsigned(fields[k]) {
                Some(i) if i >= 1 && i <= bound as u64 => Ok((i - 1) as u32),
                Some(i) => Err(at(
                    name,
                    ln,
                    format!(
                        "{what} index {i} outside 1..={bound} (Matrix Market indices are 1-based)"
                    ),
                )),
                None => Err(at(
                    name,
                    ln,
                    format!(
                        "{what} index '{}' is not a positive integer",
                        shown(fields[k])
                    ),
                )),
            }
        };
        let (i, j) = (index(0, "row", h.nrows)?, index(1, "column", h.ncols)?);
        if h.symmetry == MtxSymmetry::SkewSymmetric && i == j {
            return Err(at(
                name,
                ln,
                format!(
                    "entry ({}, {}) is on the diagonal of a skew-symmetric matrix, which is zero",
                    i + 1,
                    j + 1
                ),
            ));
        }
        t.rows.push(i);
        t.cols.push(j);
        if per == 3 {
            t.vals.push(checked_value(
                fields[2], h.field, name, ln, i as usize, j as usize,
            )?);
        }
    }
    if t.rows.len() < h.entries {
        return Err(at(
            name,
            last.max(1),
            format!(
                "{} entries found, the size line declares {}",
                t.rows.len(),
                h.entries
            ),
        ));
    }
    if h.field == MtxField::Pattern {
        t.vals = vec![1.0; t.rows.len()];
    }
    Ok(t)
}

/// The values of an array file, column by column (the stored triangle for symmetric storage).
fn array_entries(lines: &mut Lines<'_>, h: &Header, name: &str) -> Result<Triplets, IoError> {
    let n = h.nrows;
    // the next stored position after (i, j), column-major over the stored part
    let first_row = |j: usize| match h.symmetry {
        MtxSymmetry::General => 0,
        MtxSymmetry::Symmetric => j,
        MtxSymmetry::SkewSymmetric => j + 1,
    };
    // each value takes at least 2 bytes of text
    let cap = h.entries.min(lines.rest.len() / 2 + 1);
    let mut t = Triplets {
        rows: Vec::with_capacity(cap),
        cols: Vec::with_capacity(cap),
        vals: Vec::with_capacity(cap),
    };
    let (mut i, mut j) = (first_row(0), 0usize);
    while j < h.ncols && i >= n {
        j += 1;
        i = first_row(j);
    }
    let mut last = 0;
    for (ln, line) in lines.by_ref() {
        if skipped(line) {
            continue;
        }
        last = ln;
        for tok in tokens(line) {
            if t.vals.len() == h.entries {
                return Err(at(
                    name,
                    ln,
                    format!("more values than the {} the size line declares", h.entries),
                ));
            }
            let v = checked_value(tok, h.field, name, ln, i, j)?;
            t.rows.push(i as u32);
            t.cols.push(j as u32);
            t.vals.push(v);
            i += 1;
            while j < h.ncols && i >= n {
                j += 1;
                i = first_row(j);
            }
        }
    }
    if t.vals.len() < h.entries {
        return Err(at(
            name,
            last.max(1),
            format!(
                "{} values found, the size line declares {} x {} ({} stored)",
                t.vals.len(),
                h.nrows,
                h.ncols,
                h.entries
            ),
        ));
    }
    Ok(t)
}

/// Compressed columns from triplets: a counting sort by column, each column sorted by row
/// (stably: duplicates keep their file order), duplicates summed in place. One array of column
/// pointers. Returns the matrix and the number of duplicates.
fn compress(nrows: usize, ncols: usize, t: &Triplets) -> (SparseColMat<usize, f64>, usize) {
    let nnz = t.rows.len();
    let mut ptr = vec![0usize; ncols + 1];
    for &j in &t.cols {
        ptr[j as usize + 1] += 1;
    }
    for j in 0..ncols {
        ptr[j + 1] += ptr[j];
    }
    let mut rows = vec![0usize; nnz];
    let mut vals = vec![0.0f64; nnz];
    // scatter: ptr[j] walks to the end of column j …
    for k in 0..nnz {
        let j = t.cols[k] as usize;
        rows[ptr[j]] = t.rows[k] as usize;
        vals[ptr[j]] = t.vals[k];
        ptr[j] += 1;
    }
    // … so that ptr[j] is now where column j + 1 starts
    for j in (1..=ncols).rev() {
        ptr[j] = ptr[j - 1];
    }
    ptr[0] = 0;
    let mut w = 0;
    let mut duplicates = 0;
    let mut seg: Vec<(usize, f64)> = Vec::new();
    for j in 0..ncols {
        let (a, b) = (ptr[j], ptr[j + 1]);
        ptr[j] = w;
        if !rows[a..b].windows(2).all(|x| x[0] < x[1]) {
            seg.clear();
            seg.extend(rows[a..b].iter().copied().zip(vals[a..b].iter().copied()));
            seg.sort_by_key(|e| e.0);
            for (k, &(r, v)) in seg.iter().enumerate() {
                rows[a + k] = r;
                vals[a + k] = v;
            }
        }
        for p in a..b {
            if w > ptr[j] && rows[w - 1] == rows[p] {
                vals[w - 1] += vals[p];
                duplicates += 1;
            } else {
                rows[w] = rows[p];
                vals[w] = vals[p];
                w += 1;
            }
        }
    }
    ptr[ncols] = w;
    rows.truncate(w);
    vals.truncate(w);
    let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, ptr, None, rows);
    (SparseColMat::new(symbolic, vals), duplicates)
}

/// Parses Matrix Market bytes (see [`parse_matrix_market`]).
///
/// # Errors
/// As [`parse_matrix_market`].
pub fn parse_matrix_market_bytes(bytes: &[u8], source_name: &str) -> Result<MtxMatrix, IoError> {
    if let Err(e) = std::str::from_utf8(bytes) {
        return Err(IoError::Parse {
            source_name: source_name.to_string(),
            message: format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.valid_up_to()
            ),
        });
    }
    let mut lines = Lines {
        rest: bytes,
        number: 0,
    };
    let h = header(&mut lines, source_name)?;
    let mut t = match h.format {
        MtxFormat::Coordinate => coordinate_entries(&mut lines, &h, source_name)?,
        MtxFormat::Array => array_entries(&mut lines, &h, source_name)?,
    };
    if h.symmetry != MtxSymmetry::General {
        let sign = if h.symmetry == MtxSymmetry::SkewSymmetric {
            -1.0
        } else {
            1.0
        };
        let stored = t.rows.len();
        for k in 0..stored {
            if t.rows[k] != t.cols[k] {
                t.rows.push(t.cols[k]);
                t.cols.push(t.rows[k]);
                t.vals.push(sign * t.vals[k]);
            }
        }
    }
    let (matrix, duplicates) = compress(h.nrows, h.ncols, &t);
    Ok(MtxMatrix {
        matrix,
        format: h.format,
        field: h.field,
        symmetry: h.symmetry,
        duplicates,
    })
}

/// The Matrix Market text of `a`: `coordinate real general`, every stored entry (1-based
/// indices) with 17 significant digits, so that reading it back gives the same matrix.
pub fn matrix_market_text(a: SparseColMatRef<'_, usize, f64>) -> String {
    use std::fmt::Write as _;
    let t = triplets(a);
    let mut s = String::with_capacity(64 + 40 * t.len());
    let _ = writeln!(s, "%%MatrixMarket matrix coordinate real general");
    let _ = writeln!(s, "{} {} {}", a.nrows(), a.ncols(), t.len());
    for (i, j, v) in t {
        let _ = writeln!(s, "{} {} {:e}", i + 1, j + 1, v);
    }
    s
}
