//! Chapter VI §VI.4.2: the Hoop/Column mass distribution of Table 6.1.

use std::collections::BTreeMap;

use super::{compare, golden_rows, published_number, Computed, Record, ReportError, Witness};
use crate::data::golden;
use crate::data::{table6_1, totals, COMPONENTS, HOOP_POINTS, HOOP_POINT_LB, STATED_WEIGHT_LB};

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "chapter6.csv";
    let golden = golden_rows(FILE, golden::CHAPTER6)?;
    let rows = table6_1()?;
    let t = totals(&rows);
    let mut c = BTreeMap::new();
    c.insert("C6.total_lb".to_string(), Computed::num(t.total_lb));
    let bad: Vec<String> = t
        .row_sums
        .iter()
        .filter(|(_, s, printed)| (s - printed).abs() > 0.005)
        .map(|(g, s, p)| format!("{g} ({s:.2} vs {p:.2})"))
        .collect();
    c.insert(
        "C6.subtotals".to_string(),
        Computed::text(if bad.is_empty() {
            "all equal".to_string()
        } else {
            bad.join(", ")
        }),
    );
    // the witness: the text's own numbers, stated weight and printed total, redone; the text's
    // '2%' reads as that percentage truncated to its first digit
    let printed_total = published_number(FILE, &golden, "C6.total_lb")?;
    let w = 100.0 * (STATED_WEIGHT_LB - printed_total) / STATED_WEIGHT_LB;
    c.insert(
        "C6.discrepancy_pct".to_string(),
        Computed::num(100.0 * t.discrepancy)
            .with_witness(Witness::num("report_arithmetic", w).reading(w.trunc()))
            .with_note(format!(
                "{:.1} lb of {STATED_WEIGHT_LB} lb",
                STATED_WEIGHT_LB - t.total_lb
            )),
    );
    c.insert("C6.total_kg".to_string(), Computed::num(t.total_kg));
    let ring1100 = rows
        .iter()
        .find(|r| r.grid == "1100 series")
        .map(|r| r.subtotal)
        .unwrap_or(f64::NAN);
    c.insert(
        "C6.ring1100_remainder_lb".to_string(),
        Computed::num(ring1100 - HOOP_POINTS.len() as f64 * HOOP_POINT_LB),
    );
    // one row per component, in the printed order (names in the golden file's quantities)
    for i in 0..COMPONENTS.len() {
        c.insert(
            format!("C6.component.{i}"),
            Computed::num(t.component_totals[i]),
        );
    }
    compare(FILE, &golden, c)
}
