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
//! The file is read in blocks of whole lines (8 MiB), never whole: each block is checked to be
//! UTF-8 and its lines are scanned in place, one pass a line — a quick path for the common
//! spelling (`i j v`, short decimals read exactly by Clinger's fast path), the careful
//! tokeniser of every rule for anything else, which also words every error, so both agree on
//! what they accept. With [`MtxReadOptions::threads`] above one, each block is cut at line ends
//! into parts read by scoped threads and joined in file order: the matrix and the error (its
//! line, its offset) are the same for any number of threads. The entries go to three arrays
//! (row, column as `u32`, value; 16 bytes an entry, 8 for a pattern); then
//! [`read_matrix_market`] builds the compressed columns by a counting sort by column (rows
//! sorted within a column, duplicates summed in file order; at most 28 bytes an entry at the
//! peak), and [`read_matrix_market_pattern`] the row lists of a [`Pattern`] straight from the
//! arrays ([`Pattern::from_coo`]). O(bytes + nnz log d) for d entries in the densest column
//! or row, O(bytes + nnz) when the file's order already sorts them.
//!
//! Written by hand: nalgebra-sparse's reader (pest) needs the whole text as a string and its
//! messages name no line; the property tests keep it as the oracle.

use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};

use super::IoError;
use crate::structure::{CooArrays, CooSummary, Pattern, StructureError};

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

/// A Matrix Market file read as a sparsity pattern ([`read_matrix_market_pattern`]).
#[derive(Clone, Debug)]
pub struct MtxPattern {
    /// The positions whose summed value exceeds the zero threshold.
    pub pattern: Pattern,
    /// The storage of the file.
    pub format: MtxFormat,
    /// The field of the file.
    pub field: MtxField,
    /// The symmetry of the file.
    pub symmetry: MtxSymmetry,
    /// Number of duplicate `(row, col)` entries summed into an earlier one.
    pub duplicates: usize,
    /// Positions dropped because their value is within the zero threshold.
    pub dropped: usize,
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

/// Reads a Matrix Market file (see the module documentation for what is accepted), on one
/// thread.
///
/// # Errors
/// [`IoError::Io`] when the file cannot be read; otherwise as [`parse_matrix_market`].
pub fn read_matrix_market(path: &std::path::Path) -> Result<MtxMatrix, IoError> {
    read_matrix_market_with(path, &MtxReadOptions::default())
}

/// Reads a Matrix Market file with options (the threads that read the text).
///
/// # Errors
/// As [`read_matrix_market`]; the same error whatever the number of threads.
pub fn read_matrix_market_with(
    path: &std::path::Path,
    options: &MtxReadOptions,
) -> Result<MtxMatrix, IoError> {
    let name = path.display().to_string();
    let io_err = |e: std::io::Error| IoError::Io {
        path: name.clone(),
        source: e,
    };
    let (file, size) = open_sized(path, &io_err)?;
    read_stream(file, size, &name, options, &io_err)
}

/// A file opened for reading and its length (0 when unknown: only a hint).
fn open_sized(
    path: &std::path::Path,
    io_err: &dyn Fn(std::io::Error) -> IoError,
) -> Result<(std::fs::File, usize), IoError> {
    let file = std::fs::File::open(path).map_err(io_err)?;
    let size = file
        .metadata()
        .map(|m| usize::try_from(m.len()).unwrap_or(usize::MAX))
        .unwrap_or(0);
    Ok((file, size))
}

/// Reads a Matrix Market file as a sparsity pattern: duplicates summed, then positions with
/// `|a| ≤ zero_tol` dropped — the pattern [`Pattern::from_sparse`] makes of
/// [`read_matrix_market`]'s matrix, without holding that matrix: the peak memory is the
/// entries' arrays (16 bytes an entry, 8 for a pattern file) plus 12 (4) bytes an entry while
/// the rows are built.
///
/// # Errors
/// As [`read_matrix_market_with`]; [`IoError::Structure`] for a negative, NaN or infinite
/// `zero_tol` (before the file is read).
pub fn read_matrix_market_pattern(
    path: &std::path::Path,
    zero_tol: f64,
    options: &MtxReadOptions,
) -> Result<MtxPattern, IoError> {
    let name = path.display().to_string();
    let io_err = |e: std::io::Error| IoError::Io {
        path: name.clone(),
        source: e,
    };
    let (file, size) = open_sized(path, &io_err)?;
    read_pattern_stream(file, size, &name, zero_tol, options, &io_err)
}

/// Parses Matrix Market bytes as a sparsity pattern (see [`read_matrix_market_pattern`]).
///
/// # Errors
/// As [`read_matrix_market_pattern`].
pub fn parse_matrix_market_pattern(
    bytes: &[u8],
    source_name: &str,
    zero_tol: f64,
) -> Result<MtxPattern, IoError> {
    let io_err = |e: std::io::Error| IoError::Io {
        path: source_name.to_string(),
        source: e,
    };
    let options = MtxReadOptions::default();
    read_pattern_stream(bytes, bytes.len(), source_name, zero_tol, &options, &io_err)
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
        let end = memchr::memchr(b'\n', self.rest).unwrap_or(self.rest.len());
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

/// The value of entry (i, j) (0-based) on a line: a number of the field, finite; the message
/// (without the line) otherwise.
fn checked_value(tok: &[u8], field: MtxField, i: usize, j: usize) -> Result<f64, String> {
    let v = value(tok, field).ok_or_else(|| {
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
        )
    })?;
    if !v.is_finite() {
        return Err(format!(
            "entry ({}, {}) = '{}' is not finite (NaN and Inf are not data)",
            i + 1,
            j + 1,
            shown(tok)
        ));
    }
    Ok(v)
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

/// Powers of ten exact in binary64 (10²² is the last).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A finite value token of the field read the quick way, or `None` (the caller then reads the
/// token with [`checked_value`], which also words the error). Decimal tokens with at most 19
/// significant digits whose integer mantissa w ≤ 2⁵³ and decimal exponent |e| ≤ 22 are
/// `w · 10^e` or `w / 10^−e`: both operands are exact, so the one rounding is the correctly
/// rounded value (Clinger's fast path, the first step of every correct decimal reader); every
/// other real token goes to the standard library's correctly rounded reader. The two readers
/// therefore agree bit for bit.
fn quick_value(t: &[u8], field: MtxField) -> Option<f64> {
    let (neg, body) = match t.first()? {
        b'-' => (true, &t[1..]),
        b'+' => (false, &t[1..]),
        _ => (false, t),
    };
    let mut p = 0;
    let mut w: u64 = 0;
    let mut digits = 0usize;
    while p < body.len() && body[p].is_ascii_digit() {
        w = w.wrapping_mul(10).wrapping_add(u64::from(body[p] - b'0'));
        p += 1;
        digits += 1;
    }
    let mut exp10: i64 = 0;
    if field == MtxField::Integer {
        if digits == 0 || p != body.len() || digits > 15 {
            return None;
        }
    } else {
        if p < body.len() && body[p] == b'.' {
            p += 1;
            while p < body.len() && body[p].is_ascii_digit() {
                w = w.wrapping_mul(10).wrapping_add(u64::from(body[p] - b'0'));
                p += 1;
                digits += 1;
                exp10 -= 1;
            }
        }
        if digits == 0 {
            return None;
        }
        if p < body.len() && (body[p] == b'e' || body[p] == b'E') {
            p += 1;
            let eneg = match body.get(p) {
                Some(b'-') => {
                    p += 1;
                    true
                }
                Some(b'+') => {
                    p += 1;
                    false
                }
                _ => false,
            };
            let start = p;
            let mut e: i64 = 0;
            while p < body.len() && body[p].is_ascii_digit() && p - start < 6 {
                e = e * 10 + i64::from(body[p] - b'0');
                p += 1;
            }
            if p == start {
                return None;
            }
            exp10 += if eneg { -e } else { e };
        }
        if p != body.len() {
            return None;
        }
    }
    let v = if digits > 19 || w > (1u64 << 53) || !(-22..=22).contains(&exp10) {
        // the standard library's reader (the token is ASCII here: it was all digits and signs
        // up to its end)
        let s = std::str::from_utf8(t).ok()?;
        let v: f64 = s.parse().ok()?;
        return v.is_finite().then_some(v);
    } else if exp10 >= 0 {
        w as f64 * POW10[exp10 as usize]
    } else {
        w as f64 / POW10[(-exp10) as usize]
    };
    Some(if neg { -v } else { v })
}

/// The (row, col, value) triplets of a file, 0-based, in file order (symmetric storage not yet
/// expanded). `vals` stays empty for a pattern file.
#[derive(Default)]
struct Triplets {
    rows: Vec<u32>,
    cols: Vec<u32>,
    vals: Vec<f64>,
}

/// A coordinate entry line read with every check: the entry, or the message (without the line
/// number) saying what is wrong.
fn coordinate_line(line: &[u8], h: &Header) -> Result<(u32, u32, f64), String> {
    let line = match line {
        [head @ .., b'\r'] => head,
        _ => line,
    };
    let per = if h.field == MtxField::Pattern { 2 } else { 3 };
    let mut fields: [&[u8]; 3] = [&[], &[], &[]];
    let mut count = 0;
    for x in tokens(line) {
        if count < 3 {
            fields[count] = x;
        }
        count += 1;
    }
    if count != per {
        return Err(format!(
            "expected {per} fields (row, column{}), found {count} in '{}'",
            if per == 3 { ", value" } else { "" },
            shown(line)
        ));
    }
    let index = |k: usize, what: &str, bound: usize| -> Result<u32, String> {
        match unsigned(fields[k]) {
            Some(i) if i >= 1 && i <= bound as u64 => Ok((i - 1) as u32),
            Some(i) => Err(format!(
                "{what} index {i} outside 1..={bound} (Matrix Market indices are 1-based)"
            )),
            None => Err(format!(
                "{what} index '{}' is not a positive integer",
                shown(fields[k])
            )),
        }
    };
    let (i, j) = (index(0, "row", h.nrows)?, index(1, "column", h.ncols)?);
    if h.symmetry == MtxSymmetry::SkewSymmetric && i == j {
        return Err(format!(
            "entry ({}, {}) is on the diagonal of a skew-symmetric matrix, which is zero",
            i + 1,
            j + 1
        ));
    }
    let v = if per == 3 {
        checked_value(fields[2], h.field, i as usize, j as usize)?
    } else {
        1.0
    };
    Ok((i, j, v))
}

/// What a part of the body (whole lines) held.
#[derive(Default)]
struct Part {
    /// Lines in the part.
    lines: usize,
    /// Entry lines (coordinate) or values (array) read before the end or the first error.
    entries: usize,
    /// The part's line (1-based) of its last entry line, 0 if none.
    last: usize,
    /// The first malformed line (1-based in the part), the 0-based index of the value it was
    /// reading (array files), and the message.
    error: Option<(usize, usize, String)>,
}

/// The lines of a part: `(1-based number in the part, content without its line end)`.
fn part_lines(text: &[u8]) -> Lines<'_> {
    Lines {
        rest: text,
        number: 0,
    }
}

/// The quick reading of a well-formed coordinate line starting at `p` — `i j [v]`, numbers
/// separated by runs of spaces or tabs, nothing before the first, an optional `\r` before the
/// line end; in range; not on the diagonal of a skew-symmetric matrix — scanned in place: the
/// entry and where the next line starts; `None` sends the line to [`coordinate_line`].
#[inline]
fn quick_line(text: &[u8], mut p: usize, h: &Header) -> Option<((u32, u32, f64), usize)> {
    let n = text.len();
    let index = |p: &mut usize, bound: usize| -> Option<u32> {
        let s = *p;
        let mut v: u64 = 0;
        while *p < n && text[*p].is_ascii_digit() && *p - s < 10 {
            v = v * 10 + u64::from(text[*p] - b'0');
            *p += 1;
        }
        let more = *p < n && text[*p].is_ascii_digit();
        (*p > s && !more && v >= 1 && v <= bound as u64).then(|| (v - 1) as u32)
    };
    let separators = |p: &mut usize| -> bool {
        let s = *p;
        while *p < n && (text[*p] == b' ' || text[*p] == b'\t') {
            *p += 1;
        }
        *p > s
    };
    let i = index(&mut p, h.nrows)?;
    if !separators(&mut p) {
        return None;
    }
    let j = index(&mut p, h.ncols)?;
    let v = if h.field == MtxField::Pattern {
        1.0
    } else {
        if !separators(&mut p) {
            return None;
        }
        let s = p;
        while p < n && text[p] > b' ' {
            p += 1;
        }
        quick_value(&text[s..p], h.field)?
    };
    separators(&mut p);
    if p < n && text[p] == b'\r' {
        p += 1;
    }
    if p < n {
        if text[p] != b'\n' {
            return None;
        }
        p += 1;
    }
    if h.symmetry == MtxSymmetry::SkewSymmetric && i == j {
        return None;
    }
    Some(((i, j, v), p))
}

/// Reads the coordinate entries of a part into `t`.
fn coordinate_part(text: &[u8], h: &Header, t: &mut Triplets) -> Part {
    let mut part = Part::default();
    let values = h.field != MtxField::Pattern;
    let (mut p, mut ln) = (0, 0);
    while p < text.len() {
        ln += 1;
        let entry = match quick_line(text, p, h) {
            Some((e, next)) => {
                p = next;
                e
            }
            None => {
                let end = memchr::memchr(b'\n', &text[p..]).map_or(text.len(), |k| p + k);
                let line = &text[p..end];
                p = (end + 1).min(text.len());
                if skipped(line) {
                    continue;
                }
                match coordinate_line(line, h) {
                    Ok(e) => e,
                    Err(m) => {
                        part.lines = ln;
                        part.error = Some((ln, part.entries, m));
                        // the lines after it are not read
                        return part;
                    }
                }
            }
        };
        t.rows.push(entry.0);
        t.cols.push(entry.1);
        if values {
            t.vals.push(entry.2);
        }
        part.entries += 1;
        part.last = ln;
    }
    part.lines = ln;
    part
}

/// Reads the values of a part of an array file into `vals`. A malformed value's message is
/// worded by the caller, who knows its position in the file.
fn array_part(text: &[u8], h: &Header, vals: &mut Vec<f64>) -> Part {
    let mut part = Part::default();
    for (ln, line) in part_lines(text) {
        part.lines = ln;
        if skipped(line) {
            continue;
        }
        part.last = ln;
        for tok in tokens(line) {
            let v = match quick_value(tok, h.field) {
                Some(v) => v,
                None => match checked_value(tok, h.field, 0, 0) {
                    Ok(v) => v,
                    Err(_) => {
                        part.error = Some((ln, part.entries, String::new()));
                        return part;
                    }
                },
            };
            vals.push(v);
            part.entries += 1;
        }
    }
    part
}

/// The part's line (1-based) holding its `k`-th entry (0-based): entry lines for a coordinate
/// file, values for an array file.
fn line_of_entry(text: &[u8], format: MtxFormat, k: usize) -> usize {
    let mut seen = 0;
    for (ln, line) in part_lines(text) {
        if skipped(line) {
            continue;
        }
        seen += match format {
            MtxFormat::Coordinate => 1,
            MtxFormat::Array => tokens(line).count(),
        };
        if seen > k {
            return ln;
        }
    }
    0
}

/// Bytes read from a file at a time, and the smallest part worth a thread of its own.
const BLOCK: usize = 8 << 20;
const MIN_PART: usize = 1 << 20;

/// Options of the Matrix Market reader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct MtxReadOptions {
    /// Threads that read the entries' text (each a part of every block of lines); the result
    /// and the errors do not depend on it. Default one.
    pub threads: crate::Threads,
}

/// The reading of a body: the header, the blocks read so far, the entries.
struct Body<'h> {
    h: &'h Header,
    name: &'h str,
    threads: usize,
    /// Lines before the current block.
    line: usize,
    /// Bytes before the current block.
    offset: usize,
    /// Entries (coordinate) or values (array) read.
    count: usize,
    /// The line of the last entry.
    last: usize,
    t: Triplets,
    /// The other threads' buffers, kept from block to block.
    scratch: Vec<Triplets>,
}

impl Body<'_> {
    /// Reads one block of whole lines.
    fn block(&mut self, text: &[u8]) -> Result<(), IoError> {
        if let Err(e) = std::str::from_utf8(text) {
            return Err(IoError::Parse {
                source_name: self.name.to_string(),
                message: format!(
                    "not UTF-8 text (invalid byte at offset {})",
                    self.offset + e.valid_up_to()
                ),
            });
        }
        let parts = split_lines(text, self.threads);
        // the first part is read by this thread straight into the file's arrays, the others by
        // scoped threads into buffers kept from block to block (no fresh pages a block)
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.resize_with(parts.len() - 1, Triplets::default);
        let mut first = std::mem::take(&mut self.t);
        let this = &*self;
        let (p0, rest): (Part, Vec<Part>) = std::thread::scope(|s| {
            let handles: Vec<_> = parts[1..]
                .iter()
                .zip(scratch.iter_mut())
                .map(|(&(a, b), t)| {
                    s.spawn(move || {
                        t.rows.clear();
                        t.cols.clear();
                        t.vals.clear();
                        this.part(&text[a..b], t)
                    })
                })
                .collect();
            let p0 = this.part(&text[parts[0].0..parts[0].1], &mut first);
            let rest = handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect();
            (p0, rest)
        });
        self.t = first;
        let (a0, b0) = parts[0];
        self.settle(&text[a0..b0], &p0)?;
        self.line += p0.lines;
        self.count += p0.entries;
        for ((&(a, b), part), t) in parts[1..].iter().zip(rest).zip(&scratch) {
            self.settle(&text[a..b], &part)?;
            self.t.rows.extend_from_slice(&t.rows);
            self.t.cols.extend_from_slice(&t.cols);
            self.t.vals.extend_from_slice(&t.vals);
            self.line += part.lines;
            self.count += part.entries;
        }
        self.scratch = scratch;
        self.offset += text.len();
        Ok(())
    }

    /// Reads a part.
    fn part(&self, text: &[u8], t: &mut Triplets) -> Part {
        match self.h.format {
            MtxFormat::Coordinate => coordinate_part(text, self.h, t),
            MtxFormat::Array => array_part(text, self.h, &mut t.vals),
        }
    }

    /// Checks a part against the declared count and turns its error into the file's.
    fn settle(&mut self, text: &[u8], part: &Part) -> Result<(), IoError> {
        let room = self.h.entries - self.count.min(self.h.entries);
        // entries past the declared count: the first of them is the error, before any later one
        let overflow = part.entries > room || (part.error.is_some() && part.entries == room);
        if overflow {
            let ln = match &part.error {
                Some((ln, _, _)) if part.entries == room => *ln,
                _ => line_of_entry(text, self.h.format, room),
            };
            let what = match self.h.format {
                MtxFormat::Coordinate => "entries",
                MtxFormat::Array => "values",
            };
            return Err(at(
                self.name,
                self.line + ln,
                format!(
                    "more {what} than the {} the size line declares",
                    self.h.entries
                ),
            ));
        }
        if let Some((ln, k, m)) = &part.error {
            // an array value's position depends on the values before it in the file
            let m = match self.h.format {
                MtxFormat::Array => {
                    let (i, j) = array_position(self.h, self.count + k);
                    let line = text_line(text, *ln);
                    let tok = tokens(line).nth(value_on_line(text, *ln, *k));
                    tok.and_then(|t| checked_value(t, self.h.field, i, j).err())
                        .unwrap_or_else(|| m.clone())
                }
                MtxFormat::Coordinate => m.clone(),
            };
            return Err(at(self.name, self.line + ln, m));
        }
        if part.last > 0 {
            self.last = self.line + part.last;
        }
        Ok(())
    }
}

/// The content of a part's line (1-based), without its line end.
fn text_line(text: &[u8], ln: usize) -> &[u8] {
    part_lines(text).nth(ln - 1).map_or(&[], |(_, l)| l)
}

/// Which token of line `ln` of a part holds its `k`-th value (0-based, array files).
fn value_on_line(text: &[u8], ln: usize, k: usize) -> usize {
    let mut before = 0;
    for (l, line) in part_lines(text) {
        if l == ln {
            break;
        }
        if !skipped(line) {
            before += tokens(line).count();
        }
    }
    k - before
}

/// The 0-based (row, column) of an array file's `k`-th stored value (column-major over the
/// stored part: all of it, the lower triangle, or the strictly lower triangle).
fn array_position(h: &Header, k: usize) -> (usize, usize) {
    let n = h.nrows;
    match h.symmetry {
        MtxSymmetry::General => (k % n, k / n),
        MtxSymmetry::Symmetric | MtxSymmetry::SkewSymmetric => {
            let skip = usize::from(h.symmetry == MtxSymmetry::SkewSymmetric);
            // column j stores n − j − skip values
            let (mut j, mut k) = (0, k);
            while j < n && k >= n - j - skip {
                k -= n - j - skip;
                j += 1;
            }
            (j + skip + k, j)
        }
    }
}

/// Splits whole lines into at most `parts` ranges of whole lines, each at least [`MIN_PART`]
/// bytes (one range when the text is short).
fn split_lines(text: &[u8], parts: usize) -> Vec<(usize, usize)> {
    let parts = parts.clamp(1, (text.len() / MIN_PART).max(1));
    let mut out = Vec::with_capacity(parts);
    let mut a = 0;
    for k in 1..parts {
        let target = (text.len() * k / parts).max(a);
        let b = match memchr::memchr(b'\n', &text[target..]) {
            Some(p) => target + p + 1,
            None => text.len(),
        };
        out.push((a, b));
        a = b;
    }
    out.push((a, text.len()));
    out.retain(|&(a, b)| b > a || text.is_empty());
    out
}

/// Reads whole buffers from `src`: fills `buf` from `len` to its end, or to the end of the input
/// (`eof`).
fn fill<R: std::io::Read>(
    src: &mut R,
    buf: &mut [u8],
    len: &mut usize,
    eof: &mut bool,
    io_err: &dyn Fn(std::io::Error) -> IoError,
) -> Result<(), IoError> {
    while !*eof && *len < buf.len() {
        match src.read(&mut buf[*len..]) {
            Ok(0) => *eof = true,
            Ok(k) => *len += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(io_err(e)),
        }
    }
    Ok(())
}

/// The whole lines at the start of `buf[..len]` (all of it at the end of the input).
fn whole_lines(buf: &[u8], eof: bool) -> usize {
    if eof {
        buf.len()
    } else {
        memchr::memrchr(b'\n', buf).map_or(0, |p| p + 1)
    }
}

/// Reads the entries of a Matrix Market text from a stream, a block of lines at a time;
/// `size_hint` (the input's length, when known) bounds the first buffer and the arrays
/// reserved up front.
fn read_entries<R: std::io::Read>(
    mut src: R,
    size_hint: usize,
    name: &str,
    options: &MtxReadOptions,
    io_err: &dyn Fn(std::io::Error) -> IoError,
) -> Result<(Header, Triplets), IoError> {
    let mut buf = vec![0u8; BLOCK.min(size_hint.saturating_add(1)).max(256)];
    let (mut len, mut eof) = (0, false);
    let utf8 = |text: &[u8], offset: usize| {
        std::str::from_utf8(text)
            .map(|_| ())
            .map_err(|e| IoError::Parse {
                source_name: name.to_string(),
                message: format!(
                    "not UTF-8 text (invalid byte at offset {})",
                    offset + e.valid_up_to()
                ),
            })
    };
    let (h, used, lines) = loop {
        fill(&mut src, &mut buf, &mut len, &mut eof, io_err)?;
        let region = &buf[..whole_lines(&buf[..len], eof)];
        utf8(region, 0)?;
        let mut ls = Lines {
            rest: region,
            number: 0,
        };
        match header(&mut ls, name) {
            Ok(h) => break (h, region.len() - ls.rest.len(), ls.number),
            // the header ran out of lines: read more, unless there are no more
            Err(_) if !eof && ls.rest.is_empty() => {
                let grown = buf.len() * 2;
                buf.resize(grown, 0);
            }
            Err(e) => return Err(e),
        }
    };
    buf.copy_within(used..len, 0);
    len -= used;
    // a declared count is not trusted with memory: each entry takes at least 4 bytes of text
    // (an array value 2)
    let cap = match h.format {
        MtxFormat::Coordinate => h.entries.min(size_hint / 4 + 1),
        MtxFormat::Array => h.entries.min(size_hint / 2 + 1),
    };
    let coordinate = h.format == MtxFormat::Coordinate;
    let mut body = Body {
        h: &h,
        name,
        threads: options.threads.get(),
        line: lines,
        offset: used,
        count: 0,
        last: 0,
        t: Triplets {
            rows: Vec::with_capacity(if coordinate { cap } else { 0 }),
            cols: Vec::with_capacity(if coordinate { cap } else { 0 }),
            vals: Vec::with_capacity(if h.field == MtxField::Pattern { 0 } else { cap }),
        },
        scratch: Vec::new(),
    };
    loop {
        fill(&mut src, &mut buf, &mut len, &mut eof, io_err)?;
        let cut = whole_lines(&buf[..len], eof);
        if cut == 0 && !eof {
            // a line longer than the buffer
            let grown = buf.len() * 2;
            buf.resize(grown, 0);
            continue;
        }
        body.block(&buf[..cut])?;
        buf.copy_within(cut..len, 0);
        len -= cut;
        if eof && len == 0 {
            break;
        }
    }
    drop(buf);
    if body.count < h.entries {
        let message = match h.format {
            MtxFormat::Coordinate => format!(
                "{} entries found, the size line declares {}",
                body.count, h.entries
            ),
            MtxFormat::Array => format!(
                "{} values found, the size line declares {} x {} ({} stored)",
                body.count, h.nrows, h.ncols, h.entries
            ),
        };
        return Err(at(name, body.last.max(1), message));
    }
    let t = body.t;
    Ok((h, t))
}

/// Reads a Matrix Market text from a stream (see [`read_entries`]) as a matrix.
fn read_stream<R: std::io::Read>(
    src: R,
    size_hint: usize,
    name: &str,
    options: &MtxReadOptions,
    io_err: &dyn Fn(std::io::Error) -> IoError,
) -> Result<MtxMatrix, IoError> {
    let (h, t) = read_entries(src, size_hint, name, options, io_err)?;
    let (matrix, duplicates) = assemble(&h, t);
    Ok(MtxMatrix {
        matrix,
        format: h.format,
        field: h.field,
        symmetry: h.symmetry,
        duplicates,
    })
}

/// Reads a Matrix Market text from a stream (see [`read_entries`]) as a pattern: coordinate
/// entries go from their arrays to the row lists without a compressed-column matrix between.
fn read_pattern_stream<R: std::io::Read>(
    src: R,
    size_hint: usize,
    name: &str,
    zero_tol: f64,
    options: &MtxReadOptions,
    io_err: &dyn Fn(std::io::Error) -> IoError,
) -> Result<MtxPattern, IoError> {
    let structure = |source: StructureError| IoError::Structure {
        source_name: name.to_string(),
        source,
    };
    if !(zero_tol.is_finite() && zero_tol >= 0.0) {
        return Err(structure(StructureError::BadZeroTolerance(zero_tol)));
    }
    let (h, mut t) = read_entries(src, size_hint, name, options, io_err)?;
    let (pattern, summary) = if h.format == MtxFormat::Coordinate {
        expand_symmetric(&h, &mut t);
        let coo = CooArrays {
            rows: t.rows,
            cols: t.cols,
            vals: t.vals,
        };
        Pattern::from_coo(h.nrows, h.ncols, coo, zero_tol).map_err(structure)?
    } else {
        let (m, duplicates) = assemble(&h, t);
        let p = Pattern::from_sparse(m.as_ref(), zero_tol).map_err(structure)?;
        let dropped = m.val().len() - p.nnz();
        (
            p,
            CooSummary {
                duplicates,
                dropped,
            },
        )
    };
    Ok(MtxPattern {
        pattern,
        format: h.format,
        field: h.field,
        symmetry: h.symmetry,
        duplicates: summary.duplicates,
        dropped: summary.dropped,
    })
}

/// The compressed-column matrix of the entries read (symmetric storage expanded; an array
/// file's positions from its storage order).
fn assemble(h: &Header, mut t: Triplets) -> (SparseColMat<usize, f64>, usize) {
    let (nrows, ncols) = (h.nrows, h.ncols);
    if h.format == MtxFormat::Array {
        if h.symmetry == MtxSymmetry::General {
            // every column whole, in order
            let ptr: Vec<usize> = (0..=ncols).map(|j| j * nrows).collect();
            let rows: Vec<usize> = (0..nrows * ncols).map(|k| k % nrows).collect();
            let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, ptr, None, rows);
            return (SparseColMat::new(symbolic, t.vals), 0);
        }
        let skip = usize::from(h.symmetry == MtxSymmetry::SkewSymmetric);
        for j in 0..ncols {
            for i in j + skip..nrows {
                t.rows.push(i as u32);
                t.cols.push(j as u32);
            }
        }
    }
    expand_symmetric(h, &mut t);
    compress(nrows, ncols, t)
}

/// Symmetric and skew-symmetric storage expanded: the mirror of every off-diagonal entry
/// appended.
fn expand_symmetric(h: &Header, t: &mut Triplets) {
    if h.symmetry == MtxSymmetry::General {
        return;
    }
    let sign = if h.symmetry == MtxSymmetry::SkewSymmetric {
        -1.0
    } else {
        1.0
    };
    let stored = t.rows.len();
    let values = !t.vals.is_empty();
    for k in 0..stored {
        if t.rows[k] != t.cols[k] {
            t.rows.push(t.cols[k]);
            t.cols.push(t.rows[k]);
            if values {
                t.vals.push(sign * t.vals[k]);
            }
        }
    }
}

/// Compressed columns from triplets: a counting sort by column, each column sorted by row
/// (stably: duplicates keep their file order), duplicates summed in place. One array of column
/// pointers. Returns the matrix and the number of duplicates.
fn compress(nrows: usize, ncols: usize, t: Triplets) -> (SparseColMat<usize, f64>, usize) {
    let Triplets {
        rows: trows,
        cols: tcols,
        vals: tvals,
    } = t;
    let nnz = trows.len();
    let mut ptr = vec![0usize; ncols + 1];
    for &j in &tcols {
        ptr[j as usize + 1] += 1;
    }
    for j in 0..ncols {
        ptr[j + 1] += ptr[j];
    }
    // scatter: ptr[j] walks to the end of column j, and is then moved back to its start. The
    // rows first and their triplet array dropped, then the values (a pattern's are ones): the
    // peak is 28 bytes an entry, not 32.
    let unshift = |ptr: &mut Vec<usize>| {
        for j in (1..=ncols).rev() {
            ptr[j] = ptr[j - 1];
        }
        ptr[0] = 0;
    };
    let mut rows = vec![0usize; nnz];
    for (&i, &j) in trows.iter().zip(&tcols) {
        rows[ptr[j as usize]] = i as usize;
        ptr[j as usize] += 1;
    }
    unshift(&mut ptr);
    drop(trows);
    let mut vals = if tvals.is_empty() {
        vec![1.0f64; nnz]
    } else {
        let mut vals = vec![0.0f64; nnz];
        for (&v, &j) in tvals.iter().zip(&tcols) {
            vals[ptr[j as usize]] = v;
            ptr[j as usize] += 1;
        }
        unshift(&mut ptr);
        vals
    };
    drop((tcols, tvals));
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
    let io_err = |e: std::io::Error| IoError::Io {
        path: source_name.to_string(),
        source: e,
    };
    read_stream(
        bytes,
        bytes.len(),
        source_name,
        &MtxReadOptions::default(),
        &io_err,
    )
}

/// The Matrix Market text of a dense `a`: `array real general`, column by column, with 17
/// significant digits (shortest round-trip form), so that reading it back gives the same
/// matrix.
pub fn matrix_market_array_text(a: faer::MatRef<'_, f64>) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(64 + 25 * a.nrows() * a.ncols());
    let _ = writeln!(s, "%%MatrixMarket matrix array real general");
    let _ = writeln!(s, "{} {}", a.nrows(), a.ncols());
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let _ = writeln!(s, "{:e}", a[(i, j)]);
        }
    }
    s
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
