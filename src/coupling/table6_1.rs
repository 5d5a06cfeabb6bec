//! Table 6.1: the Hoop/Column mass distribution (pounds, as printed) with its subtotals,
//! component totals and the grand total, in pounds and in SI.

use serde::{Deserialize, Serialize};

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
#[derive(Clone, Debug, Deserialize, Serialize)]
pub struct MassRow {
    /// Grid point id or series label.
    pub grid: String,
    /// Component masses (lb), printed order.
    pub components: [f64; 10],
    /// The printed subtotal (lb).
    pub subtotal: f64,
}

#[derive(Deserialize)]
struct Raw {
    grid: String,
    mast: Option<f64>,
    feed_mast: Option<f64>,
    lower_solar: Option<f64>,
    upper_solar: Option<f64>,
    feed_panels: Option<f64>,
    sband_feed: Option<f64>,
    sband_reflector: Option<f64>,
    lower_electronics: Option<f64>,
    upper_electronics: Option<f64>,
    hoop_mesh_reflector: Option<f64>,
    subtotal: f64,
}

/// Table 6.1 as shipped in `golden/data/table6_1.csv`.
///
/// # Errors
/// A malformed row (the message names it).
pub fn table6_1() -> Result<Vec<MassRow>, String> {
    let text = crate::report::data::TABLE6_1;
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut out = Vec::new();
    for (i, r) in rdr.deserialize::<Raw>().enumerate() {
        let r = r.map_err(|e| format!("table6_1.csv row {}: {e}", i + 1))?;
        let c = [
            r.mast,
            r.feed_mast,
            r.lower_solar,
            r.upper_solar,
            r.feed_panels,
            r.sband_feed,
            r.sband_reflector,
            r.lower_electronics,
            r.upper_electronics,
            r.hoop_mesh_reflector,
        ]
        .map(|v| v.unwrap_or(0.0));
        out.push(MassRow {
            grid: r.grid,
            components: c,
            subtotal: r.subtotal,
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
