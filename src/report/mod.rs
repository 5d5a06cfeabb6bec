//! `reproduce`: every published number of NASA CR-169360 implemented so far, recomputed and set
//! beside the published value.
//!
//! The published values, tolerances and notes live in the golden data files under
//! `golden/data/` (embedded in the binary, so `reproduce` runs from any directory); the
//! reproduced values are computed here by the library's kernels. A golden row that nothing
//! computes, or a computed value with no golden row, is an error: the coverage check.

mod chapter3;
pub mod chapter4;
pub mod chapter4_orbit;
mod chapter6;
pub mod control;
pub mod figures;
mod hoop_column;
mod hoop_column_fe;
pub mod plot;
mod table2;
mod witness;

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

/// A published or reproduced value: a number or a text (a set of states, a yes/no).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A number.
    Num(f64),
    /// A text, compared after folding white space.
    Text(String),
}

impl Value {
    fn parse(s: &str) -> Value {
        let t = s.trim();
        match t.parse::<f64>() {
            Ok(x) if t.chars().any(|c| c.is_ascii_digit()) => Value::Num(x),
            _ => Value::Text(t.split_whitespace().collect::<Vec<_>>().join(" ")),
        }
    }
    fn display(&self) -> String {
        match self {
            Value::Num(x) if *x != 0.0 && x.abs() < 1e-4 => format!("{x:.6e}"),
            Value::Num(x) => format!("{x:.10}")
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_string(),
            Value::Text(t) => t.clone(),
        }
    }
}

/// What a golden row claims to show (its `kind` column).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// The published number, recomputed from the report's data by the kernels: `ok` within
    /// tolerance, `differs, explained` with a computed witness, else `FAIL`.
    Reproduction,
    /// Follows by construction from other rows or the model, or is arithmetic on published
    /// values: checked (against the published value, or the pinned one when the row pins one),
    /// shown, never counted as a reproduction.
    Consistency,
    /// Rests on parameters the report does not give (assumed here): published and reproduced
    /// side by side with their ratio; the pinned value guards against change.
    Qualitative,
    /// Not printed in the report (published `-`): the pinned value guards against change.
    Computed,
}

impl Kind {
    fn parse(s: &str) -> Option<Kind> {
        Some(match s {
            "reproduction" => Kind::Reproduction,
            "consistency" => Kind::Consistency,
            "qualitative" => Kind::Qualitative,
            "computed" => Kind::Computed,
            _ => return None,
        })
    }
}

/// The verdict of one row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Status {
    /// A reproduction within tolerance of the published value.
    #[serde(rename = "ok")]
    Ok,
    /// A reproduction that differs from the published value, where an independent computation
    /// (the row's named witness: a closed form, a second algorithm, the report's arithmetic
    /// redone) gives the reproduced value within tolerance and not the published one; when the
    /// witness also reads the published number (transposed digits, an opposite sign), that
    /// reading matches the published value to its printed digits.
    #[serde(rename = "differs, explained")]
    DiffersExplained,
    /// A consistency row that holds.
    #[serde(rename = "consistency")]
    Consistency,
    /// A qualitative row at its pinned value.
    #[serde(rename = "qualitative")]
    Qualitative,
    /// A row not in the report, at its pinned value.
    #[serde(rename = "computed, not in report")]
    NotPublished,
    /// A reproduction that differs without a witness that explains it, a witness that
    /// disagrees, or a value that moved from its pin: a failure.
    #[serde(rename = "FAIL")]
    Fail,
}

impl Status {
    /// The label printed in tables.
    pub fn label(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::DiffersExplained => "differs, explained",
            Status::Consistency => "consistency",
            Status::Qualitative => "qualitative",
            Status::NotPublished => "not in report",
            Status::Fail => "FAIL",
        }
    }
}

/// The witness of a `differs, explained` row, as recorded.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WitnessRecord {
    /// The computation (named in the golden row's `witness` column).
    pub name: String,
    /// What it gives; the reproduced value must equal it within the row's tolerance.
    pub value: Value,
    /// What the explanation makes of the published number (digits transposed, the sign
    /// flipped, a square root taken), when it reads it; it must equal the published value to
    /// its printed digits.
    pub published_reading: Option<Value>,
}

/// One row of the `reproduce` output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Record {
    /// Stable identifier, e.g. `T2.S_3.1.orig`.
    pub id: String,
    /// Where the published value is printed in the report.
    pub source: String,
    /// What the value is.
    pub quantity: String,
    /// What the row shows.
    pub kind: Kind,
    /// The value as published.
    pub published: Value,
    /// The value computed by flexspace.
    pub reproduced: Value,
    /// `|reproduced − published| / |published|` for numbers (never against another scale);
    /// `None` for texts, rows not in the report and a published zero (see `abs_diff`).
    pub rel_diff: Option<f64>,
    /// `|reproduced − published|` for numbers.
    pub abs_diff: Option<f64>,
    /// `reproduced / published` for numbers (shown for qualitative rows).
    pub ratio: Option<f64>,
    /// The tolerance of the row's check, relative (absolute against a zero); `None` for texts,
    /// which must match exactly.
    pub tolerance: Option<f64>,
    /// When the golden row gives the tolerance as `x normwise`: the norm it is relative to (the
    /// difference must be at most `tolerance · norm`; `rel_diff` stays relative to the
    /// published value).
    pub normwise: Option<f64>,
    /// The pinned value as the golden row writes it (`x`, or `<= x` for a bound on |value|): a
    /// regression guard, never an explanation.
    pub pinned: Option<String>,
    /// The witness computation, for rows that name one.
    pub witness: Option<WitnessRecord>,
    /// The verdict.
    pub status: Status,
    /// Why, where it matters.
    pub note: String,
}

/// An independent computation that explains a difference (see [`Status::DiffersExplained`]).
#[derive(Clone, Debug)]
pub(crate) struct Witness {
    pub name: &'static str,
    pub value: Value,
    /// Magnitude the comparison with a zero witness is made against.
    pub scale: f64,
    pub published_reading: Option<Value>,
}

impl Witness {
    pub(crate) fn num(name: &'static str, x: f64) -> Self {
        Witness {
            name,
            value: Value::Num(x),
            scale: 0.0,
            published_reading: None,
        }
    }
    pub(crate) fn text(name: &'static str, t: impl Into<String>) -> Self {
        Witness {
            name,
            value: Value::parse(&t.into()),
            scale: 0.0,
            published_reading: None,
        }
    }
    pub(crate) fn with_scale(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }
    pub(crate) fn reading(mut self, v: f64) -> Self {
        self.published_reading = Some(Value::Num(v));
        self
    }
}

/// A computed value for a golden row.
#[derive(Clone, Debug)]
pub(crate) struct Computed {
    pub value: Value,
    /// The norm a `normwise` tolerance is relative to (0 when the row has none).
    pub norm: f64,
    /// A note from the computation (digits, method).
    pub note: String,
    pub witness: Option<Witness>,
}

impl Computed {
    pub(crate) fn num(x: f64) -> Self {
        Computed {
            value: Value::Num(x),
            norm: 0.0,
            note: String::new(),
            witness: None,
        }
    }
    pub(crate) fn text(t: impl Into<String>) -> Self {
        Computed {
            value: Value::parse(&t.into()),
            norm: 0.0,
            note: String::new(),
            witness: None,
        }
    }
    pub(crate) fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }
    pub(crate) fn with_norm(mut self, norm: f64) -> Self {
        self.norm = norm;
        self
    }
    pub(crate) fn with_witness(mut self, w: Witness) -> Self {
        self.witness = Some(w);
        self
    }
}

/// Errors of the reproduction: a golden file that does not parse, or a computation that failed.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A golden data file is malformed.
    #[error("golden data {file}: {message}")]
    Golden {
        /// Which file.
        file: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A figure could not be drawn.
    #[error("plot: {message}")]
    Plot {
        /// plotters' message.
        message: String,
    },
    /// A kernel failed on the report's data.
    #[error("computing {what}: {message}")]
    Kernel {
        /// Which item.
        what: &'static str,
        /// The kernel's error.
        message: String,
    },
}

impl From<crate::data::DataError> for ReportError {
    fn from(e: crate::data::DataError) -> Self {
        ReportError::Golden {
            file: e.file,
            message: format!("line {}: {}", e.line, e.message),
        }
    }
}

impl From<crate::hoop_column::HoopColumnError> for ReportError {
    fn from(e: crate::hoop_column::HoopColumnError) -> Self {
        ReportError::Kernel {
            what: "Hoop/Column study",
            message: e.to_string(),
        }
    }
}

/// One golden row as stored: `id, source, quantity, published, tolerance, kind, pinned,
/// witness, printed, quote, note` (see docs/reproduction.md).
#[derive(Debug, Deserialize)]
pub(crate) struct GoldenRow {
    pub id: String,
    pub source: String,
    pub quantity: String,
    pub published: String,
    pub tolerance: String,
    pub kind: String,
    pub pinned: String,
    pub witness: String,
    /// The published value as the transcript prints it (checked by the golden tests).
    pub printed: String,
    /// The transcript's words around it, verbatim.
    pub quote: String,
    pub note: String,
}

/// The golden files of `reproduce`, by name.
const GOLDEN_FILES: [(&str, &str); 8] = [
    ("table2.csv", crate::data::golden::TABLE2),
    ("chapter3_eq6_7.csv", crate::data::golden::CHAPTER3),
    ("section_v3.csv", crate::data::golden::SECTION_V3),
    ("chapter4.csv", crate::data::golden::CHAPTER4),
    ("chapter4_orbit.csv", crate::data::golden::CHAPTER4_ORBIT),
    (
        "chapter2_control.csv",
        crate::data::golden::CHAPTER2_CONTROL,
    ),
    ("chapter6.csv", crate::data::golden::CHAPTER6),
    ("hoop_column_fe.csv", crate::data::golden::HOOP_COLUMN_FE),
];

/// One golden row's published value and where the transcript prints it (for the coverage
/// check against the transcript).
#[derive(Clone, Debug)]
pub struct GoldenEntry {
    /// The golden file.
    pub file: &'static str,
    /// The row's id.
    pub id: String,
    /// Where the report prints it.
    pub source: String,
    /// What the row shows.
    pub kind: Kind,
    /// The published value as the golden row holds it (`-` when not printed).
    pub published: String,
    /// The value as the transcript prints it (a token, or `(absent)` for a term an equation
    /// leaves out).
    pub printed: String,
    /// The transcript's words around it, verbatim; empty for table entries.
    pub quote: String,
    /// The witness computation the row names (empty when none).
    pub witness: String,
}

/// Every row of every golden file of `reproduce`.
///
/// # Errors
/// [`ReportError::Golden`] when a file is malformed.
pub fn golden_entries() -> Result<Vec<GoldenEntry>, ReportError> {
    let mut out = Vec::new();
    for (file, text) in GOLDEN_FILES {
        for row in golden_rows(file, text)? {
            let spec = row_spec(file, &row)?;
            out.push(GoldenEntry {
                file,
                id: row.id,
                source: row.source,
                kind: spec.kind,
                published: row.published,
                printed: row.printed,
                quote: row.quote,
                witness: row.witness,
            });
        }
    }
    Ok(out)
}

/// Reads a golden CSV (comment lines start with `#`).
pub(crate) fn golden_rows(file: &'static str, text: &str) -> Result<Vec<GoldenRow>, ReportError> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut rows = Vec::new();
    for r in rdr.deserialize() {
        rows.push(r.map_err(|e| ReportError::Golden {
            file,
            message: e.to_string(),
        })?);
    }
    Ok(rows)
}

/// The published number of row `id` of a golden file: the report's own numbers, where a row
/// redoes its arithmetic.
pub(crate) fn published_number(
    file: &'static str,
    rows: &[GoldenRow],
    id: &str,
) -> Result<f64, ReportError> {
    rows.iter()
        .find(|r| r.id == id)
        .and_then(|r| r.published.parse::<f64>().ok())
        .ok_or_else(|| ReportError::Golden {
            file,
            message: format!("row '{id}' missing or not a number"),
        })
}

/// A pinned value: equal within the row's tolerance, or a bound on the magnitude.
enum Pin {
    Equal(Value),
    AtMost(f64),
}

impl Pin {
    fn holds(&self, x: &Value, tol: Option<f64>) -> bool {
        match (self, x) {
            (Pin::Equal(v), _) => agrees(x, v, tol, 0.0),
            (Pin::AtMost(b), Value::Num(x)) => x.abs() <= *b,
            (Pin::AtMost(_), Value::Text(_)) => false,
        }
    }
}

/// A golden row's columns, parsed and checked against each other.
struct RowSpec {
    kind: Kind,
    published: Value,
    tol: Option<f64>,
    normwise: bool,
    pinned: Option<Pin>,
}

fn row_spec(file: &'static str, row: &GoldenRow) -> Result<RowSpec, ReportError> {
    let bad = |message: String| ReportError::Golden { file, message };
    let kind = Kind::parse(&row.kind).ok_or_else(|| {
        bad(format!(
            "row '{}': kind '{}' is not reproduction, consistency, qualitative or computed",
            row.id, row.kind
        ))
    })?;
    let (tol_text, normwise) = match row.tolerance.strip_suffix("normwise") {
        Some(t) => (t.trim(), true),
        None => (row.tolerance.as_str(), false),
    };
    let tol = if tol_text.is_empty() {
        None
    } else {
        Some(tol_text.parse::<f64>().map_err(|_| {
            bad(format!(
                "row '{}': tolerance '{}' is not a number",
                row.id, row.tolerance
            ))
        })?)
    };
    let pinned = match row.pinned.strip_prefix("<=") {
        _ if row.pinned.is_empty() => None,
        Some(b) => Some(Pin::AtMost(b.trim().parse::<f64>().map_err(|_| {
            bad(format!(
                "row '{}': pinned bound '{}' is not a number",
                row.id, row.pinned
            ))
        })?)),
        None => Some(Pin::Equal(Value::parse(&row.pinned))),
    };
    let unpublished = row.published == "-";
    if unpublished != (kind == Kind::Computed) {
        return Err(bad(format!(
            "row '{}': published '-' goes with kind computed, and only with it",
            row.id
        )));
    }
    if matches!(kind, Kind::Computed | Kind::Qualitative) && pinned.is_none() {
        return Err(bad(format!(
            "row '{}': a {} row needs a pinned value",
            row.id, row.kind
        )));
    }
    if !row.witness.is_empty() && kind != Kind::Reproduction {
        return Err(bad(format!(
            "row '{}': only a reproduction row names a witness",
            row.id
        )));
    }
    Ok(RowSpec {
        kind,
        published: Value::parse(&row.published),
        tol,
        normwise,
        pinned,
    })
}

/// Compares golden rows with computed values (the coverage check included).
pub(crate) fn compare(
    file: &'static str,
    rows: &[GoldenRow],
    mut computed: BTreeMap<String, Computed>,
) -> Result<Vec<Record>, ReportError> {
    let mut out = Vec::with_capacity(rows.len());
    for row in rows {
        let c = computed
            .remove(&row.id)
            .ok_or_else(|| ReportError::Golden {
                file,
                message: format!("row '{}' has no computed value (coverage)", row.id),
            })?;
        let spec = row_spec(file, row)?;
        out.push(judge_row(row, spec, c));
    }
    if let Some(extra) = computed.keys().next() {
        return Err(ReportError::Golden {
            file,
            message: format!("computed value '{extra}' has no golden row (coverage)"),
        });
    }
    Ok(out)
}

/// Within `tol` of `reference` (relative, absolute against a zero reference, or against
/// `scale` when given); texts compare exactly after folding white space.
fn agrees(x: &Value, reference: &Value, tol: Option<f64>, scale: f64) -> bool {
    match (x, reference) {
        (Value::Num(a), Value::Num(b)) => {
            let m = if scale > 0.0 { scale } else { b.abs() };
            let d = (a - b).abs();
            d == 0.0 || d <= tol.unwrap_or(0.0) * if m > 0.0 { m } else { 1.0 }
        }
        _ => x == reference,
    }
}

/// Half a unit in the last printed digit of a number as written (`0.002392` → 5e-7,
/// `2.23e-4` → 5e-7, `12` → 0.5): the precision a print of it carries.
fn half_unit_in_last_place(printed: &str) -> f64 {
    let t = printed.trim().to_ascii_lowercase();
    let (mantissa, exp) = match t.split_once('e') {
        Some((m, e)) => (m.to_string(), e.parse::<i32>().unwrap_or(0)),
        None => (t.clone(), 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    0.5 * 10f64.powi(exp - decimals)
}

fn judge_row(row: &GoldenRow, spec: RowSpec, c: Computed) -> Record {
    let RowSpec {
        kind,
        published,
        tol,
        normwise,
        pinned,
    } = spec;
    let norm = if normwise { c.norm } else { 0.0 };
    let (rel_diff, abs_diff, ratio) = match (&published, &c.value) {
        (Value::Num(p), Value::Num(r)) if kind != Kind::Computed => (
            (*p != 0.0).then(|| (r - p).abs() / p.abs()),
            Some((r - p).abs()),
            (*p != 0.0).then(|| r / p),
        ),
        _ => (None, None, None),
    };
    let pin_ok = pinned.as_ref().is_none_or(|p| p.holds(&c.value, tol));
    let mut note = row.note.clone();
    let mut add = |s: &str| {
        if !s.is_empty() {
            if !note.is_empty() {
                note.push_str(" | ");
            }
            note.push_str(s);
        }
    };
    add(&c.note);
    let mut witness = None;
    let status = match kind {
        Kind::Computed if pin_ok => Status::NotPublished,
        Kind::Qualitative if pin_ok => Status::Qualitative,
        Kind::Consistency if pinned.is_some() && pin_ok => Status::Consistency,
        Kind::Consistency if pinned.is_none() && agrees(&c.value, &published, tol, norm) => {
            Status::Consistency
        }
        Kind::Reproduction if !pin_ok => Status::Fail,
        Kind::Reproduction if agrees(&c.value, &published, tol, norm) => Status::Ok,
        Kind::Reproduction if !row.witness.is_empty() => match &c.witness {
            Some(w) if w.name == row.witness => {
                let explained = agrees(&c.value, &w.value, tol, w.scale)
                    && !agrees(&published, &w.value, tol, w.scale)
                    && w.published_reading.as_ref().is_none_or(|reading| {
                        agrees(
                            reading,
                            &published,
                            Some(1.0),
                            half_unit_in_last_place(&row.published),
                        )
                    });
                witness = Some(WitnessRecord {
                    name: w.name.to_string(),
                    value: w.value.clone(),
                    published_reading: w.published_reading.clone(),
                });
                if explained {
                    Status::DiffersExplained
                } else {
                    add("the witness does not explain the difference");
                    Status::Fail
                }
            }
            Some(w) => {
                add(&format!(
                    "witness '{}' computed, '{}' named",
                    w.name, row.witness
                ));
                Status::Fail
            }
            None => {
                add(&format!("witness '{}' not computed", row.witness));
                Status::Fail
            }
        },
        _ => Status::Fail,
    };
    if !pin_ok {
        add("moved from its pinned value");
    }
    Record {
        id: row.id.clone(),
        source: row.source.clone(),
        quantity: row.quantity.clone(),
        kind,
        published,
        reproduced: c.value,
        rel_diff,
        abs_diff,
        ratio,
        tolerance: tol,
        normwise: normwise.then_some(c.norm),
        pinned: (!row.pinned.is_empty()).then(|| row.pinned.clone()),
        witness,
        status,
        note,
    }
}

/// Recomputes every published number implemented so far.
///
/// # Errors
/// [`ReportError`] when a golden file is malformed or a kernel fails on the report's data.
pub fn reproduce_all() -> Result<Vec<Record>, ReportError> {
    let mut all = table2::reproduce()?;
    all.extend(chapter3::reproduce()?);
    all.extend(hoop_column::reproduce()?);
    all.extend(chapter4::reproduce()?);
    all.extend(chapter4_orbit::reproduce()?);
    all.extend(control::reproduce()?);
    all.extend(chapter6::reproduce()?);
    all.extend(hoop_column_fe::reproduce()?);
    Ok(all)
}

/// The number of records of each status, in the order of the summary line.
pub fn status_counts(records: &[Record]) -> [(Status, usize); 6] {
    let mut out = [
        (Status::Ok, 0),
        (Status::DiffersExplained, 0),
        (Status::Consistency, 0),
        (Status::Qualitative, 0),
        (Status::NotPublished, 0),
        (Status::Fail, 0),
    ];
    for r in records {
        if let Some(e) = out.iter_mut().find(|(s, _)| *s == r.status) {
            e.1 += 1;
        }
    }
    out
}

/// Formats the records as human-readable tables, one per report item (`source`).
pub fn format_table(records: &[Record]) -> String {
    let mut out = String::new();
    let mut groups: Vec<(&str, Vec<&Record>)> = Vec::new();
    for r in records {
        let key = r.source.split(" (").next().unwrap_or(&r.source);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(r),
            None => groups.push((key, vec![r])),
        }
    }
    for (key, rows) in groups {
        let _ = writeln!(out, "\n== {key} ==");
        let _ = writeln!(
            out,
            "{:<44} {:>16} {:>16} {:>9} {:>9} {:>8}  {:<18} note",
            "quantity", "published", "reproduced", "rel_diff", "ratio", "tol", "status"
        );
        for r in rows {
            let mut q = r.quantity.clone();
            if r.source.contains('(') {
                let col = r
                    .source
                    .split('(')
                    .nth(1)
                    .unwrap_or("")
                    .trim_end_matches(')');
                q = format!("{q} [{col}]");
            }
            let mut note = r.note.clone();
            if let Some(w) = &r.witness {
                let reading = w.published_reading.as_ref().map_or(String::new(), |v| {
                    format!("; reads the published as {}", v.display())
                });
                note = format!(
                    "witness {} = {}{reading} | {note}",
                    w.name,
                    w.value.display()
                );
            }
            let rel = match (r.rel_diff, r.abs_diff) {
                (Some(d), _) => format!("{d:.1e}"),
                (None, Some(a)) => format!("|{a:.0e}|"),
                _ => "-".into(),
            };
            let _ = writeln!(
                out,
                "{:<44} {:>16} {:>16} {:>9} {:>9} {:>8}  {:<18} {}",
                q,
                r.published.display(),
                r.reproduced.display(),
                rel,
                r.ratio.map_or("-".into(), |x| format!("{x:.3}")),
                r.tolerance
                    .map_or("exact".into(), |t| if r.normwise.is_some() {
                        format!("{t:.0e}nw")
                    } else {
                        format!("{t:.0e}")
                    }),
                r.status.label(),
                note
            );
        }
    }
    let c = status_counts(records);
    let _ = writeln!(
        out,
        "\n{} rows: {} ok, {} differs (explained), {} consistency, {} qualitative, {} computed (not in report), {} FAIL",
        records.len(),
        c[0].1,
        c[1].1,
        c[2].1,
        c[3].1,
        c[4].1,
        c[5].1
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(kind: &str, published: &str, tol: &str, pinned: &str, witness: &str) -> GoldenRow {
        GoldenRow {
            id: "X".into(),
            source: String::new(),
            quantity: String::new(),
            published: published.into(),
            tolerance: tol.into(),
            kind: kind.into(),
            pinned: pinned.into(),
            witness: witness.into(),
            printed: String::new(),
            quote: String::new(),
            note: String::new(),
        }
    }

    fn status(r: GoldenRow, c: Computed) -> Status {
        let spec = row_spec("test.csv", &r).unwrap();
        judge_row(&r, spec, c).status
    }

    #[test]
    fn a_pinned_value_never_explains_a_difference() {
        // the miss equals the pin, but no witness: FAIL
        let r = row("reproduction", "2.0", "1e-9", "3.0", "");
        assert_eq!(status(r, Computed::num(3.0)), Status::Fail);
        // a named witness that was not computed: FAIL
        let r = row("reproduction", "2.0", "1e-9", "", "w");
        assert_eq!(status(r, Computed::num(3.0)), Status::Fail);
        // computed under another name: FAIL
        let r = row("reproduction", "2.0", "1e-9", "", "w");
        let c = Computed::num(3.0).with_witness(Witness::num("v", 3.0));
        assert_eq!(status(r, c), Status::Fail);
        // a witness that disagrees with the reproduced value: FAIL
        let r = row("reproduction", "2.0", "1e-9", "", "w");
        let c = Computed::num(3.0).with_witness(Witness::num("w", 3.1));
        assert_eq!(status(r, c), Status::Fail);
        // a witness that gives the published value too: FAIL (it explains nothing)
        let r = row("reproduction", "3.0", "0.5", "", "w");
        let c = Computed::num(3.4).with_witness(Witness::num("w", 3.2));
        assert_eq!(status(r, c), Status::Ok);
        let r = row("reproduction", "2.0", "1e-9", "", "w");
        let c =
            Computed::num(2.0 + 1e-6).with_witness(Witness::num("w", 2.0 + 1e-6).with_scale(1e4));
        assert_eq!(status(r, c), Status::Fail);
        // a reading of the published number that does not match its printed digits: FAIL
        let r = row("reproduction", "2.23", "1e-9", "", "w");
        let c = Computed::num(2.32).with_witness(Witness::num("w", 2.32).reading(2.24));
        assert_eq!(status(r, c), Status::Fail);
        let r = row("reproduction", "2.23", "1e-9", "", "w");
        let c = Computed::num(2.32).with_witness(Witness::num("w", 2.32).reading(2.23));
        assert_eq!(status(r, c), Status::DiffersExplained);
    }

    #[test]
    fn kinds_check_what_they_say() {
        let r = row("consistency", "1.0", "1e-3", "", "");
        assert_eq!(status(r, Computed::num(1.0005)), Status::Consistency);
        let r = row("consistency", "1.0", "1e-3", "", "");
        assert_eq!(status(r, Computed::num(1.1)), Status::Fail);
        let r = row("qualitative", "12", "1e-3", "1.07", "");
        assert_eq!(status(r, Computed::num(1.07)), Status::Qualitative);
        let r = row("qualitative", "12", "1e-3", "1.07", "");
        assert_eq!(status(r, Computed::num(1.2)), Status::Fail);
        let r = row("computed", "-", "", "<= 1e-12", "");
        assert_eq!(status(r, Computed::num(f64::NAN)), Status::Fail);
        let r = row("computed", "-", "", "<= 1e-12", "");
        assert_eq!(status(r, Computed::num(-1e-13)), Status::NotPublished);
        // a qualitative or computed row without a pin, a witness on a non-reproduction, and
        // '-' on a reproduction are malformed golden rows
        for r in [
            row("qualitative", "12", "1e-3", "", ""),
            row("computed", "-", "", "", ""),
            row("consistency", "1", "", "", "w"),
            row("reproduction", "-", "", "1", ""),
            row("reproduced", "1", "", "", ""),
        ] {
            assert!(row_spec("test.csv", &r).is_err());
        }
    }

    #[test]
    fn relative_differences_are_against_the_published_value() {
        let r = row("reproduction", "8.27e-10", "1e-12", "", "w");
        let c = Computed::num(0.0).with_witness(Witness::num("w", 1e-20).with_scale(4.6e-4));
        let spec = row_spec("test.csv", &r).unwrap();
        let rec = judge_row(&r, spec, c);
        assert_eq!(rec.rel_diff, Some(1.0));
        assert_eq!(rec.status, Status::DiffersExplained);
        assert_eq!(half_unit_in_last_place("0.002392"), 0.5e-6);
        assert!((half_unit_in_last_place("2.23e-4") - 0.5e-6).abs() < 1e-20);
        assert_eq!(half_unit_in_last_place("12"), 0.5);
    }
}
