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

/// The verdict of one row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Status {
    /// Within tolerance of the published value.
    #[serde(rename = "ok")]
    Ok,
    /// Differs from the published value, and equals the value the golden row expects with its
    /// recorded reason.
    #[serde(rename = "differs, explained")]
    DiffersExplained,
    /// Differs without an explanation: a failure.
    #[serde(rename = "FAIL")]
    Fail,
    /// A computed result the report does not print (its golden row's published value is `-`):
    /// shown for the reader, not compared.
    #[serde(rename = "computed, not in report")]
    NotPublished,
}

impl Status {
    /// The label printed in tables.
    pub fn label(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::DiffersExplained => "differs, explained",
            Status::Fail => "FAIL",
            Status::NotPublished => "not in report",
        }
    }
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
    /// The value as published.
    pub published: Value,
    /// The value computed by flexspace.
    pub reproduced: Value,
    /// `|reproduced − published| / max(|published|, scale)` for numbers; `None` for texts.
    pub rel_diff: Option<f64>,
    /// The tolerance on `rel_diff` (`None` for texts, which must match exactly).
    pub tolerance: Option<f64>,
    /// The verdict.
    pub status: Status,
    /// Why, where it matters.
    pub note: String,
}

/// A computed value for a golden row.
#[derive(Clone, Debug)]
pub(crate) struct Computed {
    pub value: Value,
    /// Scale for the relative difference (published values of zero are compared against it).
    pub scale: f64,
    /// A note from the computation (digits, method).
    pub note: String,
}

impl Computed {
    pub(crate) fn num(x: f64) -> Self {
        Computed {
            value: Value::Num(x),
            scale: 0.0,
            note: String::new(),
        }
    }
    pub(crate) fn text(t: impl Into<String>) -> Self {
        Computed {
            value: Value::parse(&t.into()),
            scale: 0.0,
            note: String::new(),
        }
    }
    pub(crate) fn with_scale(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }
    pub(crate) fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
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

#[derive(Debug, Deserialize)]
pub(crate) struct GoldenRow {
    pub id: String,
    pub source: String,
    pub quantity: String,
    pub published: String,
    pub tolerance: String,
    pub expected_if_differs: String,
    pub note: String,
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
        let published = Value::parse(&row.published);
        let tol = if row.tolerance.is_empty() {
            None
        } else {
            Some(
                row.tolerance
                    .parse::<f64>()
                    .map_err(|_| ReportError::Golden {
                        file,
                        message: format!(
                            "row '{}': tolerance '{}' is not a number",
                            row.id, row.tolerance
                        ),
                    })?,
            )
        };
        let expected =
            (!row.expected_if_differs.is_empty()).then(|| Value::parse(&row.expected_if_differs));
        let (rel_diff, status) = if row.published == "-" {
            (None, Status::NotPublished)
        } else {
            judge(&published, &c.value, c.scale, tol, expected.as_ref())
        };
        let mut note = row.note.clone();
        if !c.note.is_empty() {
            if !note.is_empty() {
                note.push_str(" | ");
            }
            note.push_str(&c.note);
        }
        out.push(Record {
            id: row.id.clone(),
            source: row.source.clone(),
            quantity: row.quantity.clone(),
            published,
            reproduced: c.value,
            rel_diff,
            tolerance: tol,
            status,
            note,
        });
    }
    if let Some(extra) = computed.keys().next() {
        return Err(ReportError::Golden {
            file,
            message: format!("computed value '{extra}' has no golden row (coverage)"),
        });
    }
    Ok(out)
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    let d = (a - b).abs();
    if d == 0.0 {
        0.0
    } else {
        d / b.abs().max(scale)
    }
}

fn judge(
    published: &Value,
    reproduced: &Value,
    scale: f64,
    tol: Option<f64>,
    expected: Option<&Value>,
) -> (Option<f64>, Status) {
    match (published, reproduced) {
        (Value::Num(p), Value::Num(r)) => {
            let d = rel(*r, *p, scale);
            let t = tol.unwrap_or(0.0);
            let status = if d <= t {
                Status::Ok
            } else if let Some(Value::Num(e)) = expected {
                if rel(*r, *e, scale) <= t {
                    Status::DiffersExplained
                } else {
                    Status::Fail
                }
            } else {
                Status::Fail
            };
            (Some(d), status)
        }
        _ => {
            let status = if published == reproduced {
                Status::Ok
            } else if expected == Some(reproduced) {
                Status::DiffersExplained
            } else {
                Status::Fail
            };
            (None, status)
        }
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
            "{:<44} {:>16} {:>16} {:>9} {:>8}  {:<18} note",
            "quantity", "published", "reproduced", "rel_diff", "tol", "status"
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
            let _ = writeln!(
                out,
                "{:<44} {:>16} {:>16} {:>9} {:>8}  {:<18} {}",
                q,
                r.published.display(),
                r.reproduced.display(),
                r.rel_diff.map_or("-".into(), |d| format!("{d:.1e}")),
                r.tolerance.map_or("exact".into(), |t| format!("{t:.0e}")),
                r.status.label(),
                r.note
            );
        }
    }
    let (ok, ex, fail, np) = records
        .iter()
        .fold((0, 0, 0, 0), |(a, b, c, d), r| match r.status {
            Status::Ok => (a + 1, b, c, d),
            Status::DiffersExplained => (a, b + 1, c, d),
            Status::Fail => (a, b, c + 1, d),
            Status::NotPublished => (a, b, c, d + 1),
        });
    let _ = writeln!(
        out,
        "\n{} rows: {ok} ok, {ex} differs (explained), {fail} FAIL, {np} computed (not in report)",
        records.len()
    );
    out
}
