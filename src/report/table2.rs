//! Tables I and II: the 16 × 16 plate stiffness matrix and its eigenvalues by blocks.

use std::collections::BTreeMap;

use super::{compare, golden_rows, Computed, Record, ReportError};
use crate::data::golden;
use crate::data::table1_k;
use crate::linalg::{eigenvalues_by_blocks, EigOptions};

fn members_text(states: &[usize]) -> String {
    states
        .iter()
        .map(|s| (s + 1).to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "table2.csv";
    let k = table1_k()?;
    let e = eigenvalues_by_blocks(k.as_ref(), &EigOptions::default()).map_err(|err| {
        ReportError::Kernel {
            what: "Table II eigenvalues by blocks",
            message: err.to_string(),
        }
    })?;
    let scale = e.all().iter().map(|z| z.norm()).fold(0.0, f64::max);
    let rows = golden_rows(FILE, golden::TABLE2)?;
    let mut computed = BTreeMap::new();
    computed.insert("T2.count".to_string(), Computed::num(e.blocks.len() as f64));
    computed.insert(
        "T2.largest".to_string(),
        Computed::num(e.largest_block() as f64),
    );
    // Which computed block is S_k: the one with the members the golden row names.
    let mut block_of_label: BTreeMap<String, Option<usize>> = BTreeMap::new();
    for row in rows.iter().filter(|r| r.id.ends_with(".members")) {
        let label = row
            .id
            .trim_start_matches("T2.")
            .trim_end_matches(".members")
            .to_string();
        // the hand reading of Table I's blocks, pinned (Fig. 3 is not transcribed)
        let wanted: Vec<usize> = row
            .pinned
            .split_whitespace()
            .map(|t| t.parse::<usize>().map(|s| s - 1))
            .collect::<Result<_, _>>()
            .map_err(|_| ReportError::Golden {
                file: FILE,
                message: format!("row '{}': members must be 1-based integers", row.id),
            })?;
        let found = e.blocks.iter().position(|b| *b == wanted);
        // Reproduced membership: the computed block holding the first named state.
        let holder = wanted
            .first()
            .and_then(|&s| e.blocks.iter().find(|b| b.contains(&s)))
            .map(|b| members_text(b))
            .unwrap_or_else(|| "no such state".into());
        computed.insert(row.id.clone(), Computed::text(holder));
        block_of_label.insert(label, found);
    }
    for row in rows
        .iter()
        .filter(|r| r.id.ends_with(".sub") || r.id.ends_with(".orig"))
    {
        let mut parts = row.id.split('.');
        let (_, label, idx) = (
            parts.next(),
            parts.next().unwrap_or(""),
            parts.next().unwrap_or(""),
        );
        let idx: usize = idx.parse().map_err(|_| ReportError::Golden {
            file: FILE,
            message: format!("row '{}': bad eigenvalue index", row.id),
        })?;
        let c = match block_of_label.get(label).copied().flatten() {
            Some(b) => {
                let mut ev = e.eigenvalues[b].clone();
                ev.sort_by(|x, y| x.re.total_cmp(&y.re));
                match ev.get(idx - 1) {
                    Some(z) => {
                        // the whole-matrix rows' tolerance is normwise (see table2.csv)
                        let c = Computed::num(z.re).with_norm(scale);
                        if z.im != 0.0 {
                            c.with_note(format!("imaginary part {:.1e}", z.im))
                        } else {
                            c
                        }
                    }
                    None => Computed::text(format!("block has {} eigenvalues", ev.len())),
                }
            }
            None => Computed::text(format!("no computed block equals {label}")),
        };
        computed.insert(row.id.clone(), c);
    }
    compare(FILE, &rows, computed)
}
