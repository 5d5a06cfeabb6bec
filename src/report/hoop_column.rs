//! Chapter V: the Hoop/Column φᵀB_c of Table 5.2 and the controllability claims of §V.3.

use std::collections::BTreeMap;

use super::{compare, golden_rows, witness, Computed, Record, ReportError, Witness};
use crate::data::{
    golden, table5_2_matrix, HOOP_COLUMN_RIGID_MODES, V3_SET_INSUFFICIENT as SET_B,
    V3_SET_POSSIBLE as SET_A, V3_ZERO_TOL,
};
use crate::hoop_column::v3::{actuator_set_margins, modal_pattern, SetMargin};
use crate::structure::{
    minimum_actuator_sets, structural_controllability, term_rank, ActuatorSearchOptions, Pattern,
};

fn one_based(v: &[usize]) -> String {
    v.iter()
        .map(|s| (s + 1).to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The witness for the unreachable states: eq 5.4's digraph written out from Table 5.2 — q̇ᵢ →
/// qᵢ for every mode, qᵢ → q̇ᵢ for the elastic modes (ωᵢ² ≠ 0), uₖ → q̇ᵢ where |φᵀB_c| exceeds
/// the report's threshold — and closed by Warshall's algorithm (1-based states).
fn unreachable_witness(phi: &faer::Mat<f64>, cols: &[usize]) -> Witness {
    let m = phi.nrows();
    let mut a = Vec::new();
    for i in 0..m {
        a.push((i, m + i));
        if i >= HOOP_COLUMN_RIGID_MODES {
            a.push((m + i, i));
        }
    }
    let b: Vec<(usize, usize)> = (0..m)
        .flat_map(|i| cols.iter().enumerate().map(move |(k, &j)| (i, k, j)))
        .filter(|&(i, _, j)| phi[(i, j)].abs() > V3_ZERO_TOL)
        .map(|(i, k, _)| (m + i, k))
        .collect();
    let un = witness::unreachable_by_closure(2 * m, cols.len(), &a, &b);
    Witness::text("reachability_by_closure", one_based(&un))
}

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "section_v3.csv";
    let kerr = |e: crate::structure::StructureError| ReportError::Kernel {
        what: "section V.3",
        message: e.to_string(),
    };
    let phi = table5_2_matrix()?;
    let m = phi.nrows();
    let (a, b) = modal_pattern(&phi, HOOP_COLUMN_RIGID_MODES, V3_ZERO_TOL)?;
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
    for (key, cols) in [("set_A", SET_A), ("set_B", SET_B)] {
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
                Computed::text(one_based(&v.unreachable_states))
                    .with_witness(unreachable_witness(&phi, &cols)),
            );
        }
    }
    // numerical margins of every minimum set (the structure search lists them all: 749 ≤ 10 000)
    let margins = actuator_set_margins(&phi, HOOP_COLUMN_RIGID_MODES, V3_ZERO_TOL, &sets.subsets)?;
    let describe = |m: &SetMargin| {
        format!(
            "({}): margin {:.4e} = min(rigid sigma_6 {:.4e}, weakest flexible gain {:.4e} at mode {}); table resolution {:.2e}: {}",
            one_based(&m.set),
            m.margin,
            m.rigid_sv_min,
            m.flexible_min_gain,
            m.weakest_mode + 1,
            m.resolution,
            if m.resolved { "resolved" } else { "NOT resolved by the 6-digit table" }
        )
    };
    let all_numeric = margins.iter().filter(|m| m.staircase_controllable).count();
    let resolved = margins.iter().filter(|m| m.resolved).count();
    if let (Some(best), Some(worst)) = (margins.first(), margins.last()) {
        computed.insert(
            "V3.margin.best".to_string(),
            Computed::text(format!("({})", one_based(&best.set))).with_note(format!(
                "{}; of the {} structurally sufficient minimum sets {all_numeric} are numerically controllable, {resolved} with a margin above the table's resolution",
                describe(best),
                margins.len()
            )),
        );
        computed.insert(
            "V3.margin.worst".to_string(),
            Computed::text(format!("({})", one_based(&worst.set))).with_note(describe(worst)),
        );
    }
    // the ranked table (top ten by margin): not in the report
    for (r, m) in margins.iter().take(10).enumerate() {
        computed.insert(
            format!("V3.ranked.{}", r + 1),
            Computed::text(format!("({})", one_based(&m.set))).with_note(describe(m)),
        );
    }
    // the two sets the report names, computed once (margins are returned sorted, so looked up)
    let named = actuator_set_margins(
        &phi,
        HOOP_COLUMN_RIGID_MODES,
        V3_ZERO_TOL,
        &[SET_A.to_vec(), SET_B.to_vec()],
    )?;
    let named_margin = |set: [usize; 6]| {
        named
            .iter()
            .find(|m| m.set == set)
            .ok_or(ReportError::Kernel {
                what: "section V.3",
                message: format!("no margin computed for ({})", one_based(&set)),
            })
    };
    let report = named_margin(SET_A)?;
    let pos = margins.iter().position(|m| m.set == SET_A);
    computed.insert(
        "V3.margin.report_set".to_string(),
        Computed::num(report.margin).with_note(format!(
            "{}; rank {} of {} minimum sets by margin (1 = largest)",
            describe(report),
            pos.map_or("-".to_string(), |p| (p + 1).to_string()),
            margins.len()
        )),
    );
    for (key, set) in [("set_A", SET_A), ("set_B", SET_B)] {
        let m = named_margin(set)?;
        computed.insert(
            format!("V3.{key}.numerical"),
            Computed::text(if m.staircase_controllable {
                "yes"
            } else {
                "no"
            })
            .with_note(describe(m)),
        );
    }
    let rows = golden_rows(FILE, golden::SECTION_V3)?;
    compare(FILE, &rows, computed)
}
