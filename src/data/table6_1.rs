//! Table 6.1: the Hoop/Column mass distribution (pounds, as printed) with its subtotals,
//! component totals and the grand total, in pounds and in SI.

use serde::Serialize;

use super::{golden, records, DataError};

/// Pounds to kilograms (exact, international pound).
pub const LB_TO_KG: f64 = 0.453_592_37;
/// The stated weight of the antenna (lb), section VI.4.2.
pub const STATED_WEIGHT_LB: f64 = 10_070.0;
/// The printed grand total (lb).
pub const PRINTED_TOTAL_LB: f64 = 9803.0;
/// The hoop assembly points of the footnote and their mass (lb each).
pub const HOOP_POINTS: [u32; 4] = [1101, 1107, 1113, 1119];
/// Mass per hoop-assembly point (lb).
pub const HOOP_POINT_LB: f64 = 244.5;

/// The component columns, in printed order.
pub const COMPONENTS: [&str; 10] = [
    "mast",
    "feed mast",
    "lower solar panels",
    "upper solar panel",
    "feed panels",
    "S band feed",
    "S band reflector",
    "lower electronics",
    "upper electronics",
    "hoop assembly + mesh + reflector",
];

/// One printed row.
#[derive(Clone, Debug, Serialize)]
pub struct MassRow {
    /// Grid point id or series label.
    pub grid: String,
    /// Component masses (lb), printed order.
    pub components: [f64; 10],
    /// The printed subtotal (lb).
    pub subtotal: f64,
}

/// The column names of the component columns in the shipped file, printed order.
const COLUMNS: [&str; 10] = [
    "mast",
    "feed_mast",
    "lower_solar",
    "upper_solar",
    "feed_panels",
    "sband_feed",
    "sband_reflector",
    "lower_electronics",
    "upper_electronics",
    "hoop_mesh_reflector",
];

/// Table 6.1 as shipped in `golden/data/table6_1.csv` (blank component cells are 0).
///
/// # Errors
/// [`DataError`] naming the line of a malformed row or a header without the expected columns.
pub fn table6_1() -> Result<Vec<MassRow>, DataError> {
    let err = |line: usize, message: String| DataError {
        file: "table6_1.csv",
        line,
        message,
    };
    let mut recs = records(golden::TABLE6_1);
    let (hline, header) = recs.next().ok_or_else(|| err(0, "no header".into()))?;
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| err(hline, format!("no column '{name}'")))
    };
    let grid = col("grid")?;
    let subtotal = col("subtotal")?;
    let comps = COLUMNS
        .iter()
        .map(|c| col(c))
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = Vec::new();
    for (line, rec) in recs {
        if rec.len() != header.len() {
            return Err(err(
                line,
                format!("{} fields, the header has {}", rec.len(), header.len()),
            ));
        }
        let num = |k: usize| -> Result<f64, DataError> {
            let t = rec[k].trim();
            t.parse::<f64>().map_err(|_| {
                err(
                    line,
                    format!("{} = '{t}' is not a number", header[k].trim()),
                )
            })
        };
        let mut components = [0.0; 10];
        for (c, &k) in components.iter_mut().zip(&comps) {
            if !rec[k].trim().is_empty() {
                *c = num(k)?;
            }
        }
        out.push(MassRow {
            grid: rec[grid].trim().to_string(),
            components,
            subtotal: num(subtotal)?,
        });
    }
    Ok(out)
}

/// Sums of the table.
#[derive(Clone, Debug, Serialize)]
pub struct MassTotals {
    /// Per row: the sum of its components (lb), beside the printed subtotal.
    pub row_sums: Vec<(String, f64, f64)>,
    /// Per component (lb).
    pub component_totals: [f64; 10],
    /// Grand total of the components (lb).
    pub total_lb: f64,
    /// The same in kg.
    pub total_kg: f64,
    /// (stated − total)/stated.
    pub discrepancy: f64,
}

/// Row sums, component totals and the grand total.
pub fn totals(rows: &[MassRow]) -> MassTotals {
    let mut comp = [0.0; 10];
    let mut row_sums = Vec::with_capacity(rows.len());
    for r in rows {
        let s: f64 = r.components.iter().sum();
        row_sums.push((r.grid.clone(), s, r.subtotal));
        for (c, v) in comp.iter_mut().zip(&r.components) {
            *c += v;
        }
    }
    let total: f64 = comp.iter().sum();
    MassTotals {
        row_sums,
        component_totals: comp,
        total_lb: total,
        total_kg: total * LB_TO_KG,
        discrepancy: (STATED_WEIGHT_LB - total) / STATED_WEIGHT_LB,
    }
}
