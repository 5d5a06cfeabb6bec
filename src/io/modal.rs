//! Finite-element modal data from files: NASTRAN punch (`.pch`), CSV and Matrix Market, into
//! [`ModalData`] addressed by (grid id, dof); and back out as punch.
//!
//! | format | grid ids | frequencies | modal masses |
//! |---|---|---|---|
//! | `.pch` (NASTRAN real eigenvectors) | the records' ids | ω = √λ from `$EIGENVALUE` | 1 (NASTRAN's default `NORM = MASS`), or given |
//! | `.csv` (`grid,dof,<one column per mode>`) | the `grid` column | an optional `omega` row (rad/s) | an optional `modal_mass` row, else 1 |
//! | `.mtx` (6 rows per grid, one column per mode) | `% grids:` comment lines, else 1, 2, … | `% omega:` lines | `% modal_mass:` lines, else 1 |
//!
//! Rigid-body modes come out of eigen solvers with small eigenvalues of either sign
//! (NASTRAN prints −3 · 10⁻⁶ as readily as 3 · 10⁻⁶); an eigenvalue λ < 0 with
//! `|λ| ≤ rigid_tol · max(1, max λ)` is read as ω = 0 and reported in
//! [`ModalFile::rigid_clamped`]; a larger negative eigenvalue (an unstable or buckled model) is
//! an error.

#[cfg(feature = "formats")]
use std::collections::HashMap;
use std::path::Path;

use faer::Mat;

use super::{parse_matrix_market, parse_punch, IoError, PunchEigenvectors, PunchOptions};
#[cfg(feature = "formats")]
use crate::model::Dof;
use crate::model::{ModalData, ModelError, DOF_PER_POINT};

/// Options of the modal readers.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ModalReadOptions {
    /// Punch files: read only this subcase.
    pub subcase: Option<u32>,
    /// Negative eigenvalues down to `−rigid_tol · max(1, max λ)` are rigid-body modes (ω = 0).
    /// Default 10⁻⁶.
    pub rigid_tol: f64,
    /// Modal masses to use instead of the file's (or the default 1), one per mode.
    pub modal_masses: Option<Vec<f64>>,
}

impl Default for ModalReadOptions {
    fn default() -> Self {
        ModalReadOptions {
            subcase: None,
            rigid_tol: 1e-6,
            modal_masses: None,
        }
    }
}

/// The file format of modal data.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModalFormat {
    /// NASTRAN punch.
    Punch,
    /// CSV.
    Csv,
    /// Matrix Market.
    MatrixMarket,
}

/// Modal data read from a file, with what the reader decided.
#[derive(Clone, Debug)]
pub struct ModalFile {
    /// The data.
    pub data: ModalData,
    /// The format read.
    pub format: ModalFormat,
    /// Whether the file named the grid ids (a Matrix Market file without `% grids:` lines is
    /// numbered 1, 2, … in row-block order).
    pub grid_ids_given: bool,
    /// Whether the file gave frequencies (a Matrix Market or CSV file without them reads as all
    /// zero: fine for coupling coefficients, not for a state-space model).
    pub frequencies_given: bool,
    /// Whether the file (or the options) gave modal masses (otherwise 1).
    pub modal_masses_given: bool,
    /// Modes (0-based) whose small negative eigenvalue was read as ω = 0, with the eigenvalue.
    pub rigid_clamped: Vec<(usize, f64)>,
    /// Punch blocks skipped and scalar points skipped, for the record.
    pub notes: Vec<String>,
}

/// Reads modal data, the format chosen by the extension (`.pch`/`.punch`, `.csv`, `.mtx`).
///
/// # Errors
/// [`IoError::Io`], [`IoError::Parse`] naming the file (and the line), an unknown extension;
/// [`IoError::Model`] with the validation errors of [`ModalData::new`].
pub fn read_modal_data(path: &Path, opts: &ModalReadOptions) -> Result<ModalFile, IoError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| IoError::Io {
        path: name.clone(),
        source: e,
    })?;
    let text = String::from_utf8_lossy(&bytes);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "pch" | "punch" => parse_modal_punch(&text, &name, opts),
        #[cfg(feature = "formats")]
        "csv" => parse_modal_csv(&text, &name, opts),
        #[cfg(not(feature = "formats"))]
        "csv" => Err(IoError::Parse {
            source_name: name,
            message: "modal CSV needs the `formats` feature of flexspace".into(),
        }),
        "mtx" => parse_modal_mtx(&text, &name, opts),
        _ => Err(IoError::Parse {
            source_name: name,
            message: format!("unknown modal data format '.{ext}' (expected .pch, .csv or .mtx)"),
        }),
    }
}

/// Modal data from NASTRAN punch text (see [`super::parse_punch`]).
///
/// # Errors
/// As [`super::parse_punch`]; [`IoError::Model`] for a large negative eigenvalue and the errors
/// of [`ModalData::new`].
pub fn parse_modal_punch(
    text: &str,
    name: &str,
    opts: &ModalReadOptions,
) -> Result<ModalFile, IoError> {
    let p = parse_punch(
        text,
        name,
        &PunchOptions {
            subcase: opts.subcase,
        },
    )?;
    let (frequencies, rigid_clamped) =
        frequencies_from_eigenvalues(&p.eigenvalues, opts.rigid_tol).map_err(invalid(name))?;
    let nm = p.modes.len();
    let (modal_masses, given) = masses_or_unit(opts, None, nm).map_err(invalid(name))?;
    let mut notes = Vec::new();
    if !p.skipped_blocks.is_empty() {
        notes.push(format!(
            "skipped punch blocks: {}",
            p.skipped_blocks.join(", ")
        ));
    }
    if p.skipped_scalar_points > 0 {
        notes.push(format!(
            "skipped {} scalar-point records",
            p.skipped_scalar_points
        ));
    }
    Ok(ModalFile {
        data: ModalData::new(p.grids, p.shapes, frequencies, modal_masses)
            .map_err(invalid(name))?,
        format: ModalFormat::Punch,
        grid_ids_given: true,
        frequencies_given: true,
        modal_masses_given: given,
        rigid_clamped,
        notes,
    })
}

/// Wraps a validation error of the data read from `name`.
fn invalid(name: &str) -> impl Fn(ModelError) -> IoError + '_ {
    move |source| IoError::Model {
        source_name: name.to_string(),
        source,
    }
}

/// Modes (0-based) whose small negative eigenvalue was read as ω = 0, with the eigenvalue.
type RigidClamped = Vec<(usize, f64)>;

/// ω = √λ, small negative λ clamped to 0.
fn frequencies_from_eigenvalues(
    lambda: &[f64],
    rigid_tol: f64,
) -> Result<(Vec<f64>, RigidClamped), ModelError> {
    let top = lambda.iter().copied().fold(1.0_f64, f64::max);
    let floor = -rigid_tol.abs() * top;
    let mut clamped = Vec::new();
    let mut w = Vec::with_capacity(lambda.len());
    for (i, &l) in lambda.iter().enumerate() {
        if l >= 0.0 {
            w.push(l.sqrt());
        } else if l >= floor {
            clamped.push((i, l));
            w.push(0.0);
        } else {
            return Err(ModelError::BadMode {
                mode: i,
                what: format!(
                    "eigenvalue {l:e} < 0 beyond the rigid-body tolerance {floor:e}: the model is unstable or the file is wrong"
                ),
            });
        }
    }
    Ok((w, clamped))
}

fn masses_or_unit(
    opts: &ModalReadOptions,
    from_file: Option<Vec<f64>>,
    nm: usize,
) -> Result<(Vec<f64>, bool), ModelError> {
    if let Some(m) = &opts.modal_masses {
        if m.len() != nm {
            return Err(ModelError::Shape {
                what: "modal masses",
                expected: format!("{nm} (one per mode)"),
                found: format!("{}", m.len()),
            });
        }
        return Ok((m.clone(), true));
    }
    Ok(match from_file {
        Some(m) => (m, true),
        None => (vec![1.0; nm], false),
    })
}

#[cfg(feature = "formats")]
/// Modal data from CSV: a header `grid,dof,<mode names…>`, one row per (grid, dof) — dof 1–6
/// or T1 T2 T3 R1 R2 R3, every grid with all six — and optional rows `omega,,…` (rad/s) and
/// `modal_mass,,…`; `#` starts a comment. Grids are kept in the order of first appearance.
///
/// # Errors
/// [`IoError::Parse`] naming the record (1-based line of the file): a non-numeric value, a
/// wrong field count, a grid id that is not a non-negative integer, a dof outside 1–6, a
/// repeated (grid, dof), a grid without all six dof; [`IoError::Model`] ([`ModalData::new`]).
pub fn parse_modal_csv(
    text: &str,
    name: &str,
    opts: &ModalReadOptions,
) -> Result<ModalFile, IoError> {
    let err = |line: u64, m: String| IoError::Parse {
        source_name: name.to_string(),
        message: format!("line {line}: {m}"),
    };
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(false)
        .from_reader(text.as_bytes());
    let header = csv_header(&mut rdr, name)?;
    let nm = header.len() - 2;
    let mut modes = CsvModes::default();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            err(
                line,
                e.to_string()
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" "),
            )
        })?;
        modes.add(&rec, &header, &err)?;
    }
    if modes.grids.is_empty() {
        return Err(IoError::Parse {
            source_name: name.to_string(),
            message: "no grid-point rows (grid,dof,...) after the header".into(),
        });
    }
    let shapes = modes.shapes(nm, &err)?;
    let frequencies_given = modes.omega.is_some();
    let (modal_masses, modal_masses_given) =
        masses_or_unit(opts, modes.masses, nm).map_err(invalid(name))?;
    Ok(ModalFile {
        data: ModalData::new(
            modes.grids,
            shapes,
            modes.omega.unwrap_or_else(|| vec![0.0; nm]),
            modal_masses,
        )
        .map_err(invalid(name))?,
        format: ModalFormat::Csv,
        grid_ids_given: true,
        frequencies_given,
        modal_masses_given,
        rigid_clamped: Vec::new(),
        notes: Vec::new(),
    })
}

/// The header of a modal CSV: `grid,dof,<one column per mode>`.
#[cfg(feature = "formats")]
fn csv_header(rdr: &mut csv::Reader<&[u8]>, name: &str) -> Result<csv::StringRecord, IoError> {
    let header = rdr
        .headers()
        .map_err(|e| IoError::Parse {
            source_name: name.to_string(),
            message: format!("header: {e}"),
        })?
        .clone();
    if header.len() < 3
        || !header[0].eq_ignore_ascii_case("grid")
        || !header[1].eq_ignore_ascii_case("dof")
    {
        return Err(IoError::Parse {
            source_name: name.to_string(),
            message: format!(
                "the header must be 'grid,dof,<one column per mode>', found '{}'",
                super::excerpt(&header.iter().collect::<Vec<_>>().join(","))
            ),
        });
    }
    Ok(header)
}

/// The records of a modal CSV gathered by grid (each grid's six dof rows, in the order of first
/// appearance), with the `omega` and `modal_mass` rows.
#[cfg(feature = "formats")]
#[derive(Default)]
struct CsvModes {
    omega: Option<Vec<f64>>,
    masses: Option<Vec<f64>>,
    grids: Vec<u32>,
    index: HashMap<u32, usize>,
    rows: Vec<[Option<Vec<f64>>; 6]>,
    first_line: Vec<u64>,
}

#[cfg(feature = "formats")]
impl CsvModes {
    /// One record: its values, then as an `omega`/`modal_mass` row or a (grid, dof) row.
    fn add(
        &mut self,
        rec: &csv::StringRecord,
        header: &csv::StringRecord,
        err: &impl Fn(u64, String) -> IoError,
    ) -> Result<(), IoError> {
        let line = rec.position().map_or(0, |p| p.line());
        let values: Vec<f64> = rec
            .iter()
            .skip(2)
            .enumerate()
            .map(|(k, s)| {
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            line,
                            format!(
                                "column '{}' = '{}' is not a finite number",
                                super::excerpt(&header[k + 2]),
                                super::excerpt(s)
                            ),
                        )
                    })
            })
            .collect::<Result<_, _>>()?;
        let key = rec[0].to_ascii_lowercase();
        if key == "omega" || key == "modal_mass" {
            let slot = if key == "omega" {
                &mut self.omega
            } else {
                &mut self.masses
            };
            if slot.replace(values).is_some() {
                return Err(err(line, format!("a second '{key}' row")));
            }
            return Ok(());
        }
        let g: u32 = rec[0].parse().map_err(|_| {
            err(
                line,
                format!(
                    "grid '{}' is not a grid id (a non-negative integer), 'omega' or 'modal_mass'",
                    super::excerpt(&rec[0])
                ),
            )
        })?;
        let d = rec[1].parse::<Dof>().map_err(|_| {
            err(
                line,
                format!(
                    "dof '{}' is not 1-6 or T1 T2 T3 R1 R2 R3",
                    super::excerpt(&rec[1])
                ),
            )
        })?;
        let p = *self.index.entry(g).or_insert_with(|| {
            self.grids.push(g);
            self.rows.push(Default::default());
            self.first_line.push(line);
            self.grids.len() - 1
        });
        if self.rows[p][d.offset()].replace(values).is_some() {
            return Err(err(
                line,
                format!("grid {g} dof {} appears twice", d.number()),
            ));
        }
        Ok(())
    }

    /// The mode shapes, 6 rows per grid; every grid needs all six dof.
    fn shapes(
        &self,
        nm: usize,
        err: &impl Fn(u64, String) -> IoError,
    ) -> Result<Mat<f64>, IoError> {
        let mut shapes = Mat::<f64>::zeros(DOF_PER_POINT * self.grids.len(), nm);
        for (p, r) in self.rows.iter().enumerate() {
            for (d, v) in r.iter().enumerate() {
                let v = v.as_ref().ok_or_else(|| {
                    err(
                        self.first_line[p],
                        format!(
                            "grid {} has no row for dof {} (every grid needs all six)",
                            self.grids[p],
                            d + 1
                        ),
                    )
                })?;
                for (n, &x) in v.iter().enumerate() {
                    shapes[(DOF_PER_POINT * p + d, n)] = x;
                }
            }
        }
        Ok(shapes)
    }
}

/// Numbers following `% key:` comment lines (all such lines, concatenated).
fn directive(text: &str, key: &str) -> Option<Vec<String>> {
    let mut out: Option<Vec<String>> = None;
    for l in text.lines() {
        let Some(rest) = l.trim_start().strip_prefix('%') else {
            continue;
        };
        let rest = rest.trim_start();
        let (Some(head), Some(tail)) = (rest.get(..key.len()), rest.get(key.len()..)) else {
            continue;
        };
        if let (true, Some(values)) = (head.eq_ignore_ascii_case(key), tail.strip_prefix(':')) {
            out.get_or_insert_with(Vec::new)
                .extend(values.split_whitespace().map(String::from));
        }
    }
    out
}

/// Modal data from Matrix Market text: a 6N × modes matrix (rows T1 … R3 of each grid in turn),
/// grid ids on `% grids: 98 99 …` comment lines (numbered 1 … N when absent), and optional
/// `% omega: …` (rad/s) and `% modal_mass: …` lines (several lines concatenate).
///
/// # Errors
/// [`IoError::Parse`]: the Matrix Market reader's errors, a row count that is not a multiple
/// of 6, a directive with a non-numeric entry or the wrong count; [`IoError::Model`]
/// ([`ModalData::new`]).
pub fn parse_modal_mtx(
    text: &str,
    name: &str,
    opts: &ModalReadOptions,
) -> Result<ModalFile, IoError> {
    let ferr = |message: String| IoError::Parse {
        source_name: name.to_string(),
        message,
    };
    let m = parse_matrix_market(text, name)?;
    let (r, nm) = (m.matrix.nrows(), m.matrix.ncols());
    if r % DOF_PER_POINT != 0 || r == 0 {
        return Err(ferr(format!(
            "{r} rows: modal data needs 6 rows per grid point (T1 T2 T3 R1 R2 R3)"
        )));
    }
    if nm == 0 {
        return Err(ferr(
            "no columns: modal data needs one column per mode".into(),
        ));
    }
    if r.saturating_mul(nm) > super::MAX_VALUES {
        return Err(ferr(format!(
            "{r} x {nm} is more than {} values",
            super::MAX_VALUES
        )));
    }
    let npts = r / DOF_PER_POINT;
    let numbers = |key: &str, count: usize| -> Result<Option<Vec<f64>>, IoError> {
        let Some(tokens) = directive(text, key) else {
            return Ok(None);
        };
        if tokens.len() != count {
            return Err(ferr(format!(
                "'% {key}:' lists {} values, {count} expected",
                tokens.len()
            )));
        }
        tokens
            .iter()
            .map(|t| {
                t.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        ferr(format!(
                            "'% {key}:' entry '{}' is not a finite number",
                            super::excerpt(t)
                        ))
                    })
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    };
    let grids = match directive(text, "grids") {
        Some(t) => {
            if t.len() != npts {
                return Err(ferr(format!(
                    "'% grids:' lists {} ids, but {r} rows hold {npts} grid points",
                    t.len()
                )));
            }
            Some(
                t.iter()
                    .map(|s| {
                        s.parse::<u32>().map_err(|_| {
                            ferr(format!(
                                "'% grids:' entry '{}' is not a grid id",
                                super::excerpt(s)
                            ))
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            )
        }
        None => None,
    };
    let omega = numbers("omega", nm)?;
    let masses = numbers("modal_mass", nm)?;
    let mut shapes = Mat::<f64>::zeros(r, nm);
    for (i, j, v) in m.triplets() {
        shapes[(i, j)] = v;
    }
    let grid_ids_given = grids.is_some();
    let frequencies_given = omega.is_some();
    let (modal_masses, modal_masses_given) =
        masses_or_unit(opts, masses, nm).map_err(invalid(name))?;
    Ok(ModalFile {
        data: ModalData::new(
            grids.unwrap_or_else(|| (1..=npts as u32).collect()),
            shapes,
            omega.unwrap_or_else(|| vec![0.0; nm]),
            modal_masses,
        )
        .map_err(invalid(name))?,
        format: ModalFormat::MatrixMarket,
        grid_ids_given,
        frequencies_given,
        modal_masses_given,
        rigid_clamped: Vec::new(),
        notes: Vec::new(),
    })
}

/// Modal data as punch eigenvectors (λ = ω², modes numbered 1, 2, … as NASTRAN numbers them),
/// for [`super::write_punch`]. Modal masses are not part of the format: a punch file holds
/// mass-normalised shapes when NASTRAN wrote it.
pub fn modal_data_to_punch(data: &ModalData, title: &str) -> PunchEigenvectors {
    let nm = data.modes();
    PunchEigenvectors {
        title: title.to_string(),
        subtitle: String::new(),
        label: String::new(),
        subcases: vec![Some(1); nm],
        modes: (1..=nm as u32).collect(),
        eigenvalues: data.frequencies.iter().map(|w| w * w).collect(),
        grids: data.grids().to_vec(),
        shapes: data.shapes.clone(),
        skipped_blocks: Vec::new(),
        skipped_scalar_points: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_reads_and_names_lines() {
        let mut text = String::from("grid,dof,m1,m2\nomega,,0,2.5\n");
        for g in [98, 99] {
            for d in ["T1", "T2", "T3", "R1", "R2", "R3"] {
                text.push_str(&format!("{g},{d},{}.0,-1\n", g));
            }
        }
        let f = parse_modal_csv(&text, "t.csv", &ModalReadOptions::default()).unwrap();
        assert_eq!(f.data.grids(), &[98, 99]);
        assert_eq!(f.data.frequencies, vec![0.0, 2.5]);
        assert_eq!(f.data.phi(1, "99:6".parse().unwrap()).unwrap(), -1.0);
        assert!(f.frequencies_given && !f.modal_masses_given);
        let bad = text.replace("99,R2,99.0", "99,R2,9x");
        let e = parse_modal_csv(&bad, "t.csv", &ModalReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("line 13"), "{e}");
        let missing: String = text
            .lines()
            .filter(|l| !l.starts_with("98,R3"))
            .map(|l| format!("{l}\n"))
            .collect();
        let e = parse_modal_csv(&missing, "t.csv", &ModalReadOptions::default()).unwrap_err();
        assert!(
            e.to_string().contains("grid 98 has no row for dof 6"),
            "{e}"
        );
    }

    #[test]
    fn negative_eigenvalues() {
        let (w, c) = frequencies_from_eigenvalues(&[-1e-5, 4.0, 100.0], 1e-6).unwrap();
        assert_eq!(w, vec![0.0, 2.0, 10.0]);
        assert_eq!(c, vec![(0, -1e-5)]);
        assert!(frequencies_from_eigenvalues(&[-1e-3, 100.0], 1e-6).is_err());
    }

    #[test]
    fn mtx_directives() {
        let text = "%%MatrixMarket matrix array real general\n% grids: 7\n% omega: 3\n6 1\n1\n2\n3\n4\n5\n6\n";
        let f = parse_modal_mtx(text, "t.mtx", &ModalReadOptions::default()).unwrap();
        assert_eq!(f.data.grids(), &[7]);
        assert_eq!(f.data.frequencies, vec![3.0]);
        assert_eq!(f.data.phi(0, "7:4".parse().unwrap()).unwrap(), 4.0);
        let bad = text.replace("% grids: 7", "% grids: 7 8");
        assert!(parse_modal_mtx(&bad, "t.mtx", &ModalReadOptions::default()).is_err());
    }
}
