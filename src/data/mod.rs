//! The report's data, embedded at build time so that every program runs from any directory: the
//! golden files (published values with their provenance, `golden/data/`), the tables the case
//! studies are built from (Tables 5.1, 5.2 and 6.1, the mode list of Fig. 5.3) and the shipped
//! scenarios (`scenarios/`).
//!
//! This layer sits above the kernels and below the case studies and the report, so both read the
//! same tables and no kernel holds report data.

mod table6_1;

pub use table6_1::{
    table6_1, totals, MassRow, MassTotals, COMPONENTS, HOOP_POINTS, HOOP_POINT_LB, LB_TO_KG,
    PRINTED_TOTAL_LB, STATED_WEIGHT_LB,
};

use crate::io::parse_fortran_lost_d;
use crate::model::GridDof;

/// The golden data files (`golden/data/`), as text.
pub mod golden {
    /// Table I: the 16 × 16 K matrix (Matrix Market, with the K(6,6) correction).
    pub const TABLE1_K: &str = include_str!("../../golden/data/table1_K.mtx");
    /// Table II: published eigenvalues (both columns) and block membership.
    pub const TABLE2: &str = include_str!("../../golden/data/table2.csv");
    /// Table 5.2: φᵀB_c as printed (lost-D Fortran tokens).
    pub const TABLE5_2: &str = include_str!("../../golden/data/table5_2_phiTBc.csv");
    /// Chapter III eqs 6–7: SVD rank against the normal equations.
    pub const CHAPTER3: &str = include_str!("../../golden/data/chapter3_eq6_7.csv");
    /// §V.3: the published controllability claims.
    pub const SECTION_V3: &str = include_str!("../../golden/data/section_v3.csv");
    /// Chapter IV: solar radiation moments, modal forces, eq 4.24 coefficients.
    pub const CHAPTER4: &str = include_str!("../../golden/data/chapter4.csv");
    /// Chapter VI: the Table 6.1 sums and the text's statements about them.
    pub const CHAPTER6: &str = include_str!("../../golden/data/chapter6.csv");
    /// Chapter VI Table 6.1: the Hoop/Column mass distribution (lb).
    pub const TABLE6_1: &str = include_str!("../../golden/data/table6_1.csv");
    /// Chapter IV §IV.4: the closed form of eqs 4.26–4.27.
    pub const CHAPTER4_ORBIT: &str = include_str!("../../golden/data/chapter4_orbit.csv");
    /// Chapter II §IV: the control-law statements.
    pub const CHAPTER2_CONTROL: &str = include_str!("../../golden/data/chapter2_control.csv");
    /// The Hoop/Column-like frame model beside the report (assumptions and findings).
    pub const HOOP_COLUMN_FE: &str = include_str!("../../golden/data/hoop_column_fe.csv");
}

/// The shipped scenarios (`scenarios/`): the single source of the parameters behind Figs
/// 4.11–4.16 and the closed-loop pictures.
pub mod scenarios {
    /// Fig. 4.11.
    pub const FIG4_11: &str = include_str!("../../scenarios/fig4_11_local_vertical.toml");
    /// Fig. 4.12.
    pub const FIG4_12: &str = include_str!("../../scenarios/fig4_12_dumbbell.toml");
    /// Fig. 4.13.
    pub const FIG4_13: &str = include_str!("../../scenarios/fig4_13_dumbbell.toml");
    /// Fig. 4.14.
    pub const FIG4_14: &str = include_str!("../../scenarios/fig4_14_dumbbell.toml");
    /// Fig. 4.15 (with the solar forcing; `Scenario::without_solar` for the solid line).
    pub const FIG4_15: &str = include_str!("../../scenarios/fig4_15_dumbbell.toml");
    /// Fig. 4.16.
    pub const FIG4_16: &str = include_str!("../../scenarios/fig4_16_dumbbell.toml");
    /// The closed loop of the Hoop/Column-like model (`scenarios/closed_loop/hoop_column.toml`).
    pub const CLOSED_LOOP_HOOP_COLUMN: &str =
        include_str!("../../scenarios/closed_loop/hoop_column.toml");
}

/// Modes 1–6 of the Hoop/Column model are rigid-body modes (NASA CR-169360 §V.2).
pub const HOOP_COLUMN_RIGID_MODES: usize = 6;

/// The report's zero threshold for φᵀB_c in §V.3 ("less than 10⁻⁵ is treated numerically equal
/// to zero").
pub const V3_ZERO_TOL: f64 = 1e-5;

/// The actuator set §V.3 finds possible, (1, 2, 3, 4, 5, 12) in the report's 1-based numbering;
/// 0-based here.
pub const V3_SET_POSSIBLE: [usize; 6] = [0, 1, 2, 3, 4, 11];

/// The actuator set §V.3 says is not enough, (1, 2, 3, 4, 6, 7) 1-based; 0-based here.
pub const V3_SET_INSUFFICIENT: [usize; 6] = [0, 1, 2, 3, 5, 6];

/// The report's names for modes 7–13 (Fig. 5.3), by 0-based mode index (the report numbers them
/// one higher).
pub const FIG5_3_MODES: [(usize, &str); 7] = [
    (6, "yaw / first torsion"),
    (7, "first bending about y"),
    (8, "first bending about x"),
    (9, "surface torsion"),
    (10, "second mast bending"),
    (11, "feed mast torsion"),
    (12, "second mast bending"),
];

/// An embedded table that does not read as it should (a fault of the shipped files, named).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("embedded data {file}, line {line} (1-based): {message}")]
pub struct DataError {
    /// Which file.
    pub file: &'static str,
    /// The line of the file.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// The records of an embedded CSV table: `(1-based line, fields)`, the header first; `#` comment
/// lines and blank lines skipped; fields split at commas, not trimmed. The shipped tables hold
/// no quoted fields, so no quoting rules are needed.
fn records(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines().enumerate().filter_map(|(i, l)| {
        let t = l.trim_start();
        (!t.is_empty() && !t.starts_with('#')).then(|| (i + 1, l.split(',').collect()))
    })
}

/// The Table I stiffness matrix (16 × 16, with the K(6,6) correction recorded in the data file).
///
/// # Errors
/// [`DataError`] if the embedded file does not parse.
pub fn table1_k() -> Result<faer::sparse::SparseColMat<usize, f64>, DataError> {
    crate::io::parse_matrix_market(golden::TABLE1_K, "table1_K.mtx")
        .map(|m| m.matrix)
        .map_err(|e| DataError {
            file: "table1_K.mtx",
            line: 0,
            message: e.to_string(),
        })
}

const TABLE5_2_FILE: &str = "table5_2_phiTBc.csv";

/// The 13 × 13 φᵀB_c of Table 5.2 (rows = modes, columns = actuators), parsed from the
/// transcription's lost-D Fortran tokens ([`parse_fortran_lost_d`]).
///
/// # Errors
/// [`DataError`] naming the line, mode and actuator of a token that does not parse, or a table
/// that is not 13 × 13.
pub fn table5_2_matrix() -> Result<faer::Mat<f64>, DataError> {
    let err = |line: usize, message: String| DataError {
        file: TABLE5_2_FILE,
        line,
        message,
    };
    let mut out = faer::Mat::<f64>::zeros(13, 13);
    let mut rows = 0;
    for (line, rec) in records(golden::TABLE5_2).skip(1) {
        if rows == 13 {
            return Err(err(line, "more than 13 mode rows".into()));
        }
        if rec.len() != 14 {
            return Err(err(
                line,
                format!(
                    "mode {} has {} actuator columns, 13 expected",
                    rows + 1,
                    rec.len() - 1
                ),
            ));
        }
        for (c, tok) in rec[1..].iter().enumerate() {
            out[(rows, c)] = parse_fortran_lost_d(tok)
                .map_err(|e| err(line, format!("mode {} actuator {}: {e}", rows + 1, c + 1)))?;
        }
        rows += 1;
    }
    if rows != 13 {
        return Err(err(0, format!("{rows} mode rows, 13 expected")));
    }
    Ok(out)
}

/// Table 5.1, the locations of the 13 actuators, in actuator order — read from the column names
/// of Table 5.2's golden file (`a1_128_2`, …), so the two tables cannot drift apart (the golden
/// tests check them against the transcript).
///
/// # Errors
/// [`DataError`] when a column name does not have the form `a<k>_<node>_<dof>`.
pub fn table5_1_actuators() -> Result<Vec<GridDof>, DataError> {
    let (line, header) = records(golden::TABLE5_2).next().ok_or(DataError {
        file: TABLE5_2_FILE,
        line: 0,
        message: "no header".into(),
    })?;
    header[1..]
        .iter()
        .enumerate()
        .map(|(k, h)| {
            let parts: Vec<&str> = h.trim().split('_').collect();
            let parsed = match parts.as_slice() {
                [a, node, dof] if *a == format!("a{}", k + 1) => {
                    match (node.parse::<u32>(), dof.parse::<u8>()) {
                        (Ok(n), Ok(d)) => GridDof::new(n, d).ok(),
                        _ => None,
                    }
                }
                _ => None,
            };
            parsed.ok_or_else(|| DataError {
                file: TABLE5_2_FILE,
                line,
                message: format!("column '{h}' is not a{}_<node>_<dof>", k + 1),
            })
        })
        .collect()
}
