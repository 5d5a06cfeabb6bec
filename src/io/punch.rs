//! NASTRAN punch (`.pch`) files of real eigenvectors: the form in which users get mode shapes
//! out of NASTRAN (`DISP(PUNCH) = ALL` or `VECTOR(PUNCH)` in a SOL 103 run), read and written.
//!
//! # The format (SORT1, real output)
//! 80-column card images; columns 73–80 hold a sequence number and are ignored on reading.
//! Each mode opens with a header block of `$` lines,
//! ```text
//! $TITLE   = HOOP/COLUMN                                                         1
//! $SUBTITLE=                                                                     2
//! $LABEL   =                                                                     3
//! $EIGENVECTOR                                                                   4
//! $REAL OUTPUT                                                                   5
//! $SUBCASE ID =           1                                                      6
//! $EIGENVALUE =  1.0000000E+00  MODE =     1                                     7
//! ```
//! then one pair of card images per grid point:
//! ```text
//!        101       G      1.000000E+00      2.000000E+00      3.000000E+00       8
//! -CONT-                 -4.000000E+00      5.000000E+00      6.000000E+00       9
//! ```
//! the grid id in columns 1–10 (I10), the point type in column 18 (`G` grid, `S` scalar point),
//! T1 T2 T3 in three 18-column fields (columns 19–72), and R1 R2 R3 on the `-CONT-` line in the
//! same columns. The eigenvalue is λ = ω² in (rad/s)².
//!
//! # What the reader accepts
//! Every `$EIGENVECTOR` block of the file (one per mode; several subcases are allowed when their
//! mode numbers differ, or select one with [`PunchOptions::subcase`]). Other result blocks that
//! often share the file (`$DISPLACEMENTS`, `$SPCF`, `$ELEMENT STRESSES`, …) are skipped and
//! listed in [`PunchEigenvectors::skipped_blocks`]; scalar points (`S`, one value, no 6-dof
//! shape) are skipped and counted. Complex eigenvectors (`$REAL-IMAGINARY OUTPUT`,
//! `$MAGNITUDE-PHASE OUTPUT` inside an eigenvector block) are an error: the modal models here are
//! real. Every mode must list the same grid points in the same order (NASTRAN writes them so);
//! a mode that does not is an error naming the line. Numbers are read as Rust `f64` (which accepts
//! NASTRAN's `E` format) or, failing that, as a Fortran number without the `E`
//! (`1.234567-03`, as some writers emit for three-digit exponents).
//!
//! # Why by hand
//! No maintained Rust crate reads NASTRAN punch output (the `nastran` crate, 0.0.1, is an
//! experimental bulk-data/OP2 reader); the format is a fixed-column card image that a column
//! slicer reads in one pass, O(file size).

use faer::Mat;

use super::IoError;

/// Columns 1–72 of a card image (the sequence number in 73–80 is not data).
const DATA_COLUMNS: usize = 72;
/// Width of a value field.
const FIELD: usize = 18;
/// Largest number of grid points × modes accepted (2²⁸ values, 2 GiB of `f64`): a file cannot
/// make the reader allocate more than that.
pub const MAX_VALUES: usize = 1 << 28;

/// Options of [`parse_punch`].
#[derive(Clone, Debug, Default)]
#[non_exhaustive]
pub struct PunchOptions {
    /// Read only the eigenvectors of this subcase (`$SUBCASE ID`); `None` reads all.
    pub subcase: Option<u32>,
}

/// The real eigenvectors of a punch file.
#[derive(Clone, Debug, PartialEq)]
pub struct PunchEigenvectors {
    /// `$TITLE` of the first mode read (trimmed).
    pub title: String,
    /// `$SUBTITLE` of the first mode read.
    pub subtitle: String,
    /// `$LABEL` of the first mode read.
    pub label: String,
    /// The subcase of each mode (`None` when the file has no `$SUBCASE ID` line).
    pub subcases: Vec<Option<u32>>,
    /// Mode numbers as printed (`MODE =`, 1-based in NASTRAN).
    pub modes: Vec<u32>,
    /// Eigenvalues λ = ω² ((rad/s)²), one per mode.
    pub eigenvalues: Vec<f64>,
    /// Grid ids in the order of the file.
    pub grids: Vec<u32>,
    /// 6 rows per grid point (T1 T2 T3 R1 R2 R3), one column per mode.
    pub shapes: Mat<f64>,
    /// Result blocks other than real eigenvectors, skipped (their `$` names, once each).
    pub skipped_blocks: Vec<String>,
    /// Scalar-point records skipped (summed over modes).
    pub skipped_scalar_points: usize,
}

/// Reads a punch file.
///
/// # Errors
/// [`IoError::Io`] when the file cannot be read; otherwise as [`parse_punch`].
pub fn read_punch(
    path: &std::path::Path,
    opts: &PunchOptions,
) -> Result<PunchEigenvectors, IoError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| IoError::Io {
        path: name.clone(),
        source: e,
    })?;
    let text = String::from_utf8_lossy(&bytes);
    parse_punch(&text, &name, opts)
}

#[derive(Clone, Copy, PartialEq, Default)]
enum Block {
    #[default]
    None,
    Eigenvector,
    Other,
}

struct ModeBuf {
    line: usize,
    subcase: Option<u32>,
    mode: u32,
    eigenvalue: f64,
    grids: Vec<u32>,
    values: Vec<[f64; 6]>,
}

/// A parse error at 1-based line `line` of `source_name`.
fn line_error(source_name: &str, line: usize, message: String) -> IoError {
    IoError::Parse {
        source_name: source_name.to_string(),
        message: format!("line {line}: {message}"),
    }
}

/// The reader's state between lines: the titles, the current block, subcase and mode, the
/// modes read so far and a grid record waiting for its `-CONT-` line.
#[derive(Default)]
struct PunchReader {
    title: String,
    subtitle: String,
    label: String,
    first_titles: Option<(String, String, String)>,
    subcase: Option<u32>,
    block: Block,
    skipped_blocks: Vec<String>,
    skipped_scalar_points: usize,
    modes: Vec<ModeBuf>,
    current: Option<ModeBuf>,
    seen_in_mode: std::collections::HashSet<u32>,
    total_values: usize,
    // a G record waiting for its -CONT- line: (line, grid, T1 T2 T3)
    pending: Option<(usize, u32, [f64; 3])>,
    pending_scalar: bool,
}

impl PunchReader {
    /// Closes the current mode, if any.
    fn finish(&mut self) {
        if let Some(m) = self.current.take() {
            self.modes.push(m);
        }
    }

    /// A `$` header line (`rest` without the `$`): a title field, the subcase, an eigenvalue
    /// opening a mode, or the start of a block.
    fn header_line(
        &mut self,
        rest: &str,
        ln: usize,
        source_name: &str,
        opts: &PunchOptions,
    ) -> Result<(), IoError> {
        let err = |line: usize, message: String| line_error(source_name, line, message);
        self.pending_scalar = false;
        let upper = rest.trim_end().to_ascii_uppercase();
        let (key, value) = match upper.split_once('=') {
            Some((k, _)) => {
                let v = rest.split_once('=').map_or("", |(_, v)| v).trim();
                (k.trim().to_string(), Some(v.to_string()))
            }
            None => (upper.trim().to_string(), None),
        };
        match (key.as_str(), value) {
            ("TITLE", Some(v)) => self.title = v,
            ("SUBTITLE", Some(v)) => self.subtitle = v,
            ("LABEL", Some(v)) => self.label = v,
            ("SUBCASE ID", Some(v)) => {
                self.subcase =
                    Some(v.trim().parse::<u32>().map_err(|_| {
                        err(ln, format!("'$SUBCASE ID = {v}': not a subcase number"))
                    })?);
            }
            ("EIGENVALUE", Some(_)) => {
                if self.block != Block::Eigenvector {
                    // an eigenvalue header of another block (e.g. $DISPLACEMENTS of a
                    // modal run) belongs to the skipped block
                    return Ok(());
                }
                self.finish();
                self.seen_in_mode.clear();
                if opts.subcase.is_some() && self.subcase != opts.subcase {
                    return Ok(());
                }
                self.open_mode(rest, &upper, ln, source_name)?;
            }
            ("REAL OUTPUT", None) => {}
            ("REAL-IMAGINARY OUTPUT", None) | ("MAGNITUDE-PHASE OUTPUT", None) => {
                if self.block == Block::Eigenvector {
                    return Err(err(
                        ln,
                        format!("'${}': complex eigenvectors are not supported (the modal models here are real)", super::excerpt(rest)),
                    ));
                }
            }
            (k, None) if k == "EIGENVECTOR" || k == "REAL EIGENVECTOR" => {
                self.finish();
                self.block = Block::Eigenvector;
            }
            // other header keys ($ELEMENT TYPE =, $FREQUENCY =, $POINT ID =, …) belong to
            // the block they appear in
            (_, Some(_)) => {}
            (k, None) => {
                self.finish();
                self.block = Block::Other;
                if !self.skipped_blocks.iter().any(|s| s == k) {
                    self.skipped_blocks.push(k.to_string());
                }
            }
        }
        Ok(())
    }

    /// Opens a mode from its `$EIGENVALUE = <λ>  MODE = <n>` line (`upper` upper-cased).
    fn open_mode(
        &mut self,
        rest: &str,
        upper: &str,
        ln: usize,
        source_name: &str,
    ) -> Result<(), IoError> {
        let err = |line: usize, message: String| line_error(source_name, line, message);
        let (lambda, mode) = parse_eigenvalue_line(upper).ok_or_else(|| {
            err(
                ln,
                format!(
                    "'${}': expected '$EIGENVALUE = <number>  MODE = <integer>'",
                    super::excerpt(rest)
                ),
            )
        })?;
        if !lambda.is_finite() {
            return Err(err(
                ln,
                format!("eigenvalue {lambda}: values must be finite"),
            ));
        }
        if self.first_titles.is_none() {
            self.first_titles = Some((
                self.title.clone(),
                self.subtitle.clone(),
                self.label.clone(),
            ));
        }
        self.current = Some(ModeBuf {
            line: ln,
            subcase: self.subcase,
            mode,
            eigenvalue: lambda,
            grids: Vec::new(),
            values: Vec::new(),
        });
        Ok(())
    }

    /// A `-CONT-` line: R1 R2 R3 completing the pending grid record (or the end of a skipped
    /// scalar point).
    fn cont_line(&mut self, line: &str, ln: usize, source_name: &str) -> Result<(), IoError> {
        let err = |line: usize, message: String| line_error(source_name, line, message);
        if self.pending_scalar {
            self.pending_scalar = false;
            return Ok(());
        }
        let (pl, g, t) = self
            .pending
            .take()
            .ok_or_else(|| err(ln, "'-CONT-' line without a grid record before it".into()))?;
        let r = fields(line, ln, source_name)?;
        let m = self
            .current
            .as_mut()
            .ok_or_else(|| err(pl, "grid record before any '$EIGENVALUE' line".into()))?;
        self.total_values += 6;
        if self.total_values > MAX_VALUES {
            return Err(err(ln, format!("more than {MAX_VALUES} values")));
        }
        m.grids.push(g);
        m.values.push([t[0], t[1], t[2], r[0], r[1], r[2]]);
        Ok(())
    }

    /// A grid-point record: the grid id, its point type and (`G`) T1 T2 T3, left pending until
    /// its `-CONT-` line.
    fn record_line(&mut self, line: &str, ln: usize, source_name: &str) -> Result<(), IoError> {
        let err = |line: usize, message: String| line_error(source_name, line, message);
        self.pending_scalar = false;
        if self.current.is_none() {
            return Err(err(ln, "data line before any '$EIGENVALUE' line".into()));
        }
        let id = line.get(..10).unwrap_or(line).trim();
        let grid: u32 = id.parse().map_err(|_| {
            err(
                ln,
                format!(
                    "'{}' in columns 1-10 is not a grid id (a non-negative integer)",
                    super::excerpt(id)
                ),
            )
        })?;
        let kind = line.get(10..FIELD).unwrap_or("").trim();
        match kind {
            "G" => {
                if !self.seen_in_mode.insert(grid) {
                    return Err(err(ln, format!("grid {grid} appears twice in one mode")));
                }
                let t = fields(line, ln, source_name)?;
                self.pending = Some((ln, grid, t));
            }
            "S" => {
                self.skipped_scalar_points += 1;
                self.pending_scalar = true;
            }
            other => {
                return Err(err(
                    ln,
                    format!(
                        "point type '{}' in columns 11-18: expected G (grid) or S (scalar point)",
                        super::excerpt(other)
                    ),
                ))
            }
        }
        Ok(())
    }

    /// After the last line: checks that modes were read, on one grid list with distinct mode
    /// numbers, and assembles the shapes.
    fn assemble(
        mut self,
        source_name: &str,
        opts: &PunchOptions,
    ) -> Result<PunchEigenvectors, IoError> {
        if let Some((pl, g, _)) = self.pending {
            return Err(line_error(
                source_name,
                pl,
                format!("grid {g}: the record has no '-CONT-' line with R1 R2 R3 after it"),
            ));
        }
        self.finish();
        let modes = self.modes;
        if modes.is_empty() {
            return Err(IoError::Parse {
                source_name: source_name.to_string(),
                message: format!(
                    "no real eigenvectors ($EIGENVECTOR blocks with $EIGENVALUE headers){}{}",
                    match opts.subcase {
                        Some(s) => format!(" for subcase {s}"),
                        None => String::new(),
                    },
                    if self.skipped_blocks.is_empty() {
                        String::new()
                    } else {
                        format!("; blocks found: {}", self.skipped_blocks.join(", "))
                    }
                ),
            });
        }
        let grids = common_grids(&modes, source_name)?;
        let n = grids.len();
        let shapes = Mat::<f64>::from_fn(6 * n, modes.len(), |r, c| modes[c].values[r / 6][r % 6]);
        let (title, subtitle, label) = self.first_titles.unwrap_or_default();
        Ok(PunchEigenvectors {
            title,
            subtitle,
            label,
            subcases: modes.iter().map(|m| m.subcase).collect(),
            modes: modes.iter().map(|m| m.mode).collect(),
            eigenvalues: modes.iter().map(|m| m.eigenvalue).collect(),
            grids,
            shapes,
            skipped_blocks: self.skipped_blocks,
            skipped_scalar_points: self.skipped_scalar_points,
        })
    }
}

/// The grid list of the first of `modes` (non-empty), after checking that every mode lists the
/// same grids and that the mode numbers are distinct.
fn common_grids(modes: &[ModeBuf], source_name: &str) -> Result<Vec<u32>, IoError> {
    let err = |line: usize, message: String| line_error(source_name, line, message);
    // every mode on the same grid list; mode numbers distinct
    let grids = modes[0].grids.clone();
    if grids.is_empty() {
        return Err(err(
            modes[0].line,
            format!("mode {} has no grid-point records", modes[0].mode),
        ));
    }
    let mut numbers = std::collections::HashMap::new();
    for m in modes {
        if let Some(first) = numbers.insert(m.mode, m.line) {
            return Err(err(
                m.line,
                format!(
                    "mode {} already read at line {first} (several subcases? select one)",
                    m.mode
                ),
            ));
        }
        if m.grids != grids {
            let at = m
                .grids
                .iter()
                .zip(&grids)
                .position(|(a, b)| a != b)
                .unwrap_or(m.grids.len().min(grids.len()));
            return Err(err(
                m.line,
                format!(
                    "mode {} lists {} grid points, mode {} lists {}; they first differ at position {} (0-based): every mode must list the same grids in the same order",
                    m.mode,
                    m.grids.len(),
                    modes[0].mode,
                    grids.len(),
                    at
                ),
            ));
        }
    }
    Ok(grids)
}

/// Parses punch text; `source_name` names it in error messages, with 1-based line numbers.
///
/// # Algorithm
/// One pass over the lines: `$` lines set the block, the title fields and the current mode;
/// data lines in an eigenvector block are sliced at fixed columns. O(file size) time; memory
/// the shapes (6 values per grid per mode).
///
/// # Errors
/// [`IoError::Parse`] naming the line: a data line outside any mode, a `G` record without its
/// `-CONT-` line (or a `-CONT-` without a record), a short or non-numeric field, a repeated grid
/// within a mode, a repeated mode number, complex output, modes with different grid lists, no
/// real eigenvectors at all, more than [`MAX_VALUES`] values, a value that overflows to infinity.
pub fn parse_punch(
    text: &str,
    source_name: &str,
    opts: &PunchOptions,
) -> Result<PunchEigenvectors, IoError> {
    let mut rd = PunchReader::default();
    for (i, raw) in text.lines().enumerate() {
        let ln = i + 1;
        let line: std::borrow::Cow<'_, str> = if raw.is_ascii() {
            std::borrow::Cow::Borrowed(&raw[..raw.len().min(DATA_COLUMNS)])
        } else {
            std::borrow::Cow::Owned(raw.chars().take(DATA_COLUMNS).collect())
        };
        if line.trim().is_empty() {
            continue;
        }
        let is_cont = line.starts_with("-CONT-");
        if rd.pending.is_some() && !is_cont {
            let (pl, g, _) = rd.pending.take().unwrap_or((0, 0, [0.0; 3]));
            return Err(line_error(
                source_name,
                pl,
                format!("grid {g}: the record has no '-CONT-' line with R1 R2 R3 after it"),
            ));
        }
        if let Some(rest) = line.strip_prefix('$') {
            rd.header_line(rest, ln, source_name, opts)?;
            continue;
        }
        if rd.block != Block::Eigenvector {
            continue;
        }
        if opts.subcase.is_some() && rd.subcase != opts.subcase {
            continue;
        }
        if !line.is_ascii() {
            return Err(line_error(
                source_name,
                ln,
                "non-ASCII characters in a data line".into(),
            ));
        }
        if is_cont {
            rd.cont_line(&line, ln, source_name)?;
        } else {
            rd.record_line(&line, ln, source_name)?;
        }
    }
    rd.assemble(source_name, opts)
}

/// `$EIGENVALUE = <λ>  MODE = <n>` (already upper-cased, without the `$`).
fn parse_eigenvalue_line(upper: &str) -> Option<(f64, u32)> {
    let (_, after) = upper.split_once('=')?;
    let (value, mode) = after.split_once("MODE")?;
    let lambda = parse_number(value.trim())?;
    let mode = mode.trim().strip_prefix('=')?.trim();
    // some writers append the cycle frequency or other fields after the mode number
    let mode = mode.split_whitespace().next()?.parse().ok()?;
    Some((lambda, mode))
}

/// A NASTRAN number: Rust's `f64` syntax (`1.234567E+00`), or a Fortran number whose `E` was
/// dropped (`1.234567-103`, `1.234567+00`).
fn parse_number(s: &str) -> Option<f64> {
    if s.is_empty() {
        return None;
    }
    if let Ok(v) = s.parse::<f64>() {
        // Rust accepts "inf"/"nan" spelled out: punch files never contain them as words
        if s.bytes()
            .any(|c| c.is_ascii_alphabetic() && c != b'E' && c != b'e')
        {
            return None;
        }
        return Some(v);
    }
    // the exponent's sign: the last '+'/'-' after a digit or the decimal point
    let b = s.as_bytes();
    let k = (1..b.len()).rev().find(|&k| {
        matches!(b[k], b'+' | b'-') && (b[k - 1].is_ascii_digit() || b[k - 1] == b'.')
    })?;
    let (m, e) = s.split_at(k);
    if !m
        .bytes()
        .all(|c| c.is_ascii_digit() || matches!(c, b'.' | b'+' | b'-'))
    {
        return None;
    }
    let e: i32 = e.parse().ok()?;
    m.parse::<f64>().ok()?;
    format!("{m}e{e}").parse().ok()
}

/// The three 18-column value fields of a data line (columns 19–72).
fn fields(line: &str, ln: usize, source_name: &str) -> Result<[f64; 3], IoError> {
    let mut out = [0.0; 3];
    for (k, v) in out.iter_mut().enumerate() {
        let a = FIELD * (k + 1);
        let s = line
            .get(a..(a + FIELD).min(line.len()))
            .unwrap_or("")
            .trim();
        let x = parse_number(s).ok_or_else(|| IoError::Parse {
            source_name: source_name.to_string(),
            message: format!(
                "line {ln}: field {} (columns {}-{}) '{}' is not a number",
                k + 1,
                a + 1,
                a + FIELD,
                super::excerpt(s)
            ),
        })?;
        if !x.is_finite() {
            return Err(IoError::Parse {
                source_name: source_name.to_string(),
                message: format!(
                    "line {ln}: field {} (columns {}-{}) is {x}: values must be finite",
                    k + 1,
                    a + 1,
                    a + FIELD
                ),
            });
        }
        *v = x;
    }
    Ok(out)
}

/// NASTRAN's `1P,E18.6`-style number: 7 significant digits, `E`, a signed exponent of at least
/// two digits (`-4.000000E+00`, `1.000000E-100`).
pub fn fortran_e(v: f64, decimals: usize) -> String {
    let mut out = String::new();
    push_e(&mut out, &mut String::new(), v, decimals, 0);
    out
}

/// Appends [`fortran_e`]`(v, decimals)` right-aligned in `width` columns, formatting through
/// the scratch `buf` (no allocation per value once `buf` has grown).
fn push_e(out: &mut String, buf: &mut String, v: f64, decimals: usize, width: usize) {
    use std::fmt::Write;
    buf.clear();
    let _ = write!(buf, "{v:.decimals$E}");
    let (m, e) = buf.split_once('E').unwrap_or((buf.as_str(), "0"));
    let e: i32 = e.parse().unwrap_or(0);
    let len = m.len() + 2 + if e.abs() >= 100 { 3 } else { 2 };
    for _ in len..width {
        out.push(' ');
    }
    out.push_str(m);
    out.push('E');
    out.push(if e < 0 { '-' } else { '+' });
    let _ = write!(out, "{:02}", e.abs());
}

/// Writes real eigenvectors as a punch file (SORT1, the format above; one header block per mode,
/// sequence numbers in columns 73–80 counting every line). Values are printed with 7 significant
/// digits as NASTRAN prints them, so a write–read round trip returns each value to within half a
/// unit of its 7th digit (relative 5 · 10⁻⁷); a read–write round trip of a written file returns
/// the same text.
///
/// # Errors
/// [`IoError::Parse`] (source `punch writer`) for inconsistent sizes, no modes, or a NaN/Inf
/// value (naming the grid, component and mode).
pub fn write_punch(p: &PunchEigenvectors) -> Result<String, IoError> {
    let bad = |message: String| IoError::Parse {
        source_name: "punch writer".into(),
        message,
    };
    let nm = p.modes.len();
    if nm == 0 || p.grids.is_empty() {
        return Err(bad("no modes or no grid points to write".into()));
    }
    if p.eigenvalues.len() != nm || p.shapes.ncols() != nm || p.shapes.nrows() != 6 * p.grids.len()
    {
        return Err(bad(format!(
            "{} modes, {} eigenvalues, {} grids: the shapes must be {} x {}, found {} x {}",
            nm,
            p.eigenvalues.len(),
            p.grids.len(),
            6 * p.grids.len(),
            nm,
            p.shapes.nrows(),
            p.shapes.ncols()
        )));
    }
    const COMPONENTS: [&str; 6] = ["T1", "T2", "T3", "R1", "R2", "R3"];
    for c in 0..nm {
        if !p.eigenvalues[c].is_finite() {
            return Err(bad(format!(
                "eigenvalue of mode {} is not finite",
                p.modes[c]
            )));
        }
        for r in 0..p.shapes.nrows() {
            if !p.shapes[(r, c)].is_finite() {
                return Err(bad(format!(
                    "grid {} {} of mode {} is not finite",
                    p.grids[r / 6],
                    COMPONENTS[r % 6],
                    p.modes[c]
                )));
            }
        }
    }
    let clip = |s: &str| {
        s.chars()
            .filter(|c| !c.is_control())
            .take(60)
            .collect::<String>()
    };
    let mut out = String::with_capacity(nm * (8 + 2 * p.grids.len()) * 81);
    let mut seq = 0usize;
    let card = |out: &mut String, seq: &mut usize, body: &str| {
        *seq += 1;
        let body: String = body.chars().take(DATA_COLUMNS).collect();
        out.push_str(&format!("{body:<72}{:>8}\n", *seq));
    };
    for c in 0..nm {
        card(
            &mut out,
            &mut seq,
            &format!("$TITLE   = {}", clip(&p.title)),
        );
        card(
            &mut out,
            &mut seq,
            &format!("$SUBTITLE= {}", clip(&p.subtitle)),
        );
        card(
            &mut out,
            &mut seq,
            &format!("$LABEL   = {}", clip(&p.label)),
        );
        card(&mut out, &mut seq, "$EIGENVECTOR");
        card(&mut out, &mut seq, "$REAL OUTPUT");
        if let Some(Some(s)) = p.subcases.get(c) {
            card(&mut out, &mut seq, &format!("$SUBCASE ID = {s:>11}"));
        }
        card(
            &mut out,
            &mut seq,
            &format!(
                "$EIGENVALUE = {:>14}  MODE = {:>5}",
                fortran_e(p.eigenvalues[c], 7),
                p.modes[c]
            ),
        );
        // the data cards, written in place: 10 + 8 + 3 x 18 = 72 columns, then the sequence
        let mut buf = String::with_capacity(32);
        for (k, g) in p.grids.iter().enumerate() {
            use std::fmt::Write;
            for (lead, first) in [(true, 0usize), (false, 3)] {
                if lead {
                    let _ = write!(out, "{g:>10}       G");
                } else {
                    out.push_str("-CONT-            ");
                }
                for d in first..first + 3 {
                    push_e(&mut out, &mut buf, p.shapes[(6 * k + d, c)], 6, FIELD);
                }
                seq += 1;
                let _ = writeln!(out, "{seq:>8}");
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "\
$TITLE   = EIGENMODES                                                          1
$SUBTITLE= SUBTITLE                                                            2
$LABEL   =EIGENMODES ANALYSIS                                                  3
$EIGENVECTOR                                                                   4
$REAL OUTPUT                                                                   5
$SUBCASE ID =           1                                                      6
$EIGENVALUE =  1.0000000E+00  MODE =     1                                     7
  00000001       G      1.000000E+00      2.000000E+00      3.000000E+00       8
-CONT-                 -4.000000E+00      5.000000E+00      6.000000E+00       9
";

    #[test]
    fn reads_the_documented_layout() {
        let p = parse_punch(SAMPLE, "sample", &PunchOptions::default()).unwrap();
        assert_eq!(p.grids, vec![1]);
        assert_eq!(p.modes, vec![1]);
        assert_eq!(p.subcases, vec![Some(1)]);
        assert_eq!(p.eigenvalues, vec![1.0]);
        assert_eq!(p.title, "EIGENMODES");
        assert_eq!(p.label, "EIGENMODES ANALYSIS");
        let col: Vec<f64> = (0..6).map(|r| p.shapes[(r, 0)]).collect();
        assert_eq!(col, vec![1.0, 2.0, 3.0, -4.0, 5.0, 6.0]);
    }

    #[test]
    fn fortran_numbers() {
        assert_eq!(fortran_e(-4.0, 6), "-4.000000E+00");
        assert_eq!(fortran_e(1.5e-100, 6), "1.500000E-100");
        assert_eq!(fortran_e(0.0, 7), "0.0000000E+00");
        assert_eq!(parse_number("1.234567-03"), Some(1.234567e-3));
        assert_eq!(parse_number("-1.5+100"), Some(-1.5e100));
        assert_eq!(parse_number("inf"), None);
        assert_eq!(parse_number("1.0E+00x"), None);
    }

    #[test]
    fn write_read_write_is_stable() {
        let p = parse_punch(SAMPLE, "sample", &PunchOptions::default()).unwrap();
        let w = write_punch(&p).unwrap();
        let q = parse_punch(&w, "written", &PunchOptions::default()).unwrap();
        assert_eq!(p.shapes, q.shapes);
        assert_eq!(write_punch(&q).unwrap(), w);
        assert!(w.lines().all(|l| l.len() == 80), "{w}");
    }

    #[test]
    fn errors_name_the_line() {
        let no_cont = SAMPLE.lines().take(8).collect::<Vec<_>>().join("\n");
        let e = parse_punch(&no_cont, "s", &PunchOptions::default()).unwrap_err();
        assert!(e.to_string().contains("line 8"), "{e}");
        let bad = SAMPLE.replace("2.000000E+00", "2.0000x0E+00");
        let e = parse_punch(&bad, "s", &PunchOptions::default()).unwrap_err();
        assert!(
            e.to_string().contains("line 8") && e.to_string().contains("field 2"),
            "{e}"
        );
        let e = parse_punch("", "s", &PunchOptions::default()).unwrap_err();
        assert!(e.to_string().contains("no real eigenvectors"), "{e}");
        let cplx = SAMPLE.replace("$REAL OUTPUT        ", "$REAL-IMAGINARY OUTPUT");
        let e = parse_punch(&cplx, "s", &PunchOptions::default()).unwrap_err();
        assert!(e.to_string().contains("complex"), "{e}");
    }
}
