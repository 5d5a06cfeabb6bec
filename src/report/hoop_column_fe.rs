//! The Hoop/Column-like frame model beside the report's Chapter V mode list and §V.3 verdicts
//! (golden/data/hoop_column_fe.csv says what is assumed and why rows differ).

use std::collections::BTreeMap;

use super::{compare, golden_rows, witness, Computed, Record, ReportError, Witness};
use crate::data::golden;
use crate::data::LB_TO_KG;

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "hoop_column_fe.csv";
    let golden = golden_rows(FILE, golden::HOOP_COLUMN_FE)?;
    let s = crate::hoop_column::hoop_column_study(&Default::default(), 34)?;
    let classes = &s.run.classes;
    let mut c = BTreeMap::new();
    c.insert(
        "HCFE.total_lb".to_string(),
        Computed::num(s.total_mass_kg() / LB_TO_KG),
    );
    let rigid = classes.iter().filter(|m| m.label == "rigid body").count();
    c.insert(
        "HCFE.rigid".to_string(),
        Computed::num(rigid as f64).with_note(format!(
            "computed omega of the rigid modes <= {:.1e} rad/s; first elastic {:.4} rad/s",
            s.run.rigid_computed.iter().fold(0.0_f64, |a, &b| a.max(b)),
            classes.get(6).map_or(f64::NAN, |m| m.frequency)
        )),
    );
    for cmp in &s.comparison {
        let text = cmp
            .model_mode
            .map_or("none".to_string(), |k| format!("mode {}", k + 1));
        let note = match (cmp.model_mode, cmp.model_frequency) {
            (Some(k), Some(w)) => {
                format!("model mode {} at {w:.4} rad/s: {}", k + 1, classes[k].label)
            }
            _ => format!("no mode of this name among the first {}", classes.len()),
        };
        c.insert(
            format!("HCFE.mode{}", cmp.report_mode + 1),
            Computed::text(text).with_note(note),
        );
    }
    c.insert(
        "HCFE.min_actuators".to_string(),
        Computed::num(s.v3.min_count as f64).with_note(format!(
            "{} minimum sets; best by margin ({}) {:.3e}",
            s.v3.count,
            s.v3.best.first().map_or(String::new(), |b| b
                .set
                .iter()
                .map(|k| (k + 1).to_string())
                .collect::<Vec<_>>()
                .join(" ")),
            s.v3.best.first().map_or(f64::NAN, |b| b.margin)
        )),
    );
    let acts = crate::data::table5_1_actuators()?;
    let named = [
        crate::data::V3_SET_POSSIBLE,
        crate::data::V3_SET_INSUFFICIENT,
    ];
    for ((key, set), cols) in ["HCFE.set_A", "HCFE.set_B"]
        .iter()
        .zip(&s.v3.report_sets)
        .zip(named)
    {
        let grid_dofs: Vec<_> = cols.iter().map(|&j| acts[j]).collect();
        let mut v = Computed::text(if set.structural { "yes" } else { "no" });
        if let Some(w) = witness::z_translation_uncontrollable(&grid_dofs) {
            v = v.with_witness(Witness::text("z_force_of_the_set", w));
        }
        c.insert(
            key.to_string(),
            v.with_note(format!(
                "numerical: {} (margin {:.2e})",
                if set.numerical {
                    "controllable"
                } else {
                    "not controllable"
                },
                set.margin
            )),
        );
    }
    compare(FILE, &golden, c)
}
