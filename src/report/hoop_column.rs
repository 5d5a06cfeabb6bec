//! Chapter V: the Hoop/Column φᵀB_c of Table 5.2 and the controllability claims of §V.3.

use std::collections::BTreeMap;

use super::{compare, data, golden_rows, Computed, Record, ReportError};
use crate::io::parse_fortran_lost_d;
use crate::structure::{
    minimum_actuator_sets, second_order_pattern, structural_controllability, term_rank,
    ActuatorSearchOptions, Pattern,
};

/// Modes 1–6 of the Hoop/Column model are rigid-body modes (NASA CR-169360 §V.2).
pub const HOOP_COLUMN_RIGID_MODES: usize = 6;

/// The report's zero threshold for φᵀB_c in §V.3 ("less than 10⁻⁵ is treated numerically equal
/// to zero").
const V3_ZERO_TOL: f64 = 1e-5;

/// The 13 × 13 φᵀB_c of Table 5.2 (rows = modes, columns = actuators), parsed from the
/// transcription's lost-D Fortran tokens.
///
/// # Errors
/// [`ReportError::Golden`] naming the row and column of a token that does not parse.
pub fn table5_2_matrix() -> Result<Vec<Vec<f64>>, ReportError> {
    const FILE: &str = "table5_2_phiTBc.csv";
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(data::TABLE5_2.as_bytes());
    let mut rows = Vec::new();
    for (r, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| ReportError::Golden {
            file: FILE,
            message: e.to_string(),
        })?;
        let mut row = Vec::new();
        for (c, tok) in rec.iter().skip(1).enumerate() {
            row.push(parse_fortran_lost_d(tok).map_err(|m| ReportError::Golden {
                file: FILE,
                message: format!("mode {} actuator {}: {m}", r + 1, c + 1),
            })?);
        }
        if row.len() != 13 {
            return Err(ReportError::Golden {
                file: FILE,
                message: format!(
                    "mode {} has {} actuator columns, 13 expected",
                    r + 1,
                    row.len()
                ),
            });
        }
        rows.push(row);
    }
    if rows.len() != 13 {
        return Err(ReportError::Golden {
            file: FILE,
            message: format!("{} mode rows, 13 expected", rows.len()),
        });
    }
    Ok(rows)
}

/// The 2m-state structural pair of eq 5.4, `A = [0 I; −K₁/m₁ 0]`, `B = [0; φᵀB_c]`, for a modal
/// model whose first `rigid` modes have zero stiffness, with `|φᵀB_c| ≤ zero_tol` counted as zero.
///
/// # Errors
/// [`ReportError::Kernel`] when the data is ragged or has non-finite entries.
pub fn hoop_column_modal_pattern(
    phi_t_bc: &[Vec<f64>],
    rigid: usize,
    zero_tol: f64,
) -> Result<(Pattern, Pattern), ReportError> {
    let kerr = |e: crate::structure::StructureError| ReportError::Kernel {
        what: "eq 5.4 pattern",
        message: e.to_string(),
    };
    let m = phi_t_bc.len();
    let k = Pattern::from_entries(m, m, (rigid.min(m)..m).map(|i| (i, i))).map_err(kerr)?;
    let b = Pattern::from_dense(phi_t_bc, zero_tol).map_err(kerr)?;
    second_order_pattern(&k, &Pattern::empty(m, m), &b).map_err(kerr)
}

fn one_based(v: &[usize]) -> String {
    v.iter()
        .map(|s| (s + 1).to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "section_v3.csv";
    let kerr = |e: crate::structure::StructureError| ReportError::Kernel {
        what: "section V.3",
        message: e.to_string(),
    };
    let phi = table5_2_matrix()?;
    let m = phi.len();
    let (a, b) = hoop_column_modal_pattern(&phi, HOOP_COLUMN_RIGID_MODES, V3_ZERO_TOL)?;
    let k =
        Pattern::from_entries(m, m, (HOOP_COLUMN_RIGID_MODES..m).map(|i| (i, i))).map_err(kerr)?;
    let tr = term_rank(&k);
    let mut computed = BTreeMap::new();
    computed.insert("V3.term_rank".to_string(), Computed::num(tr as f64));
    computed.insert("V3.deficiency".to_string(), Computed::num((m - tr) as f64));

    let sets = minimum_actuator_sets(&a, &b, &ActuatorSearchOptions::default()).map_err(kerr)?;
    let listed: Vec<String> = sets
        .subsets
        .iter()
        .take(5)
        .map(|s| format!("({})", one_based(s)))
        .collect();
    computed.insert(
        "V3.min_actuators".to_string(),
        Computed::num(sets.min_count as f64).with_note(format!(
            "{} minimum sets of 6 work (exact search, {} nodes), e.g. {}",
            sets.count,
            sets.nodes,
            listed.join(", ")
        )),
    );
    for (key, cols) in [
        ("set_A", [0usize, 1, 2, 3, 4, 11]),
        ("set_B", [0, 1, 2, 3, 5, 6]),
    ] {
        let bs = b.select_columns(&cols).map_err(kerr)?;
        let v = structural_controllability(&a, &bs).map_err(kerr)?;
        computed.insert(
            format!("V3.{key}.controllable"),
            Computed::text(if v.controllable { "yes" } else { "no" }).with_note(format!(
                "unreachable {:?} (0-based), term rank [A B] = {}",
                v.unreachable_states, v.term_rank_ab
            )),
        );
        if key == "set_B" {
            computed.insert(
                "V3.set_B.unreachable".to_string(),
                Computed::text(one_based(&v.unreachable_states)),
            );
        }
    }
    let rows = golden_rows(FILE, data::SECTION_V3)?;
    compare(FILE, &rows, computed)
}
