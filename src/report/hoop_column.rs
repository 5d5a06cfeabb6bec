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

/// The report's possible set (1, 2, 3, 4, 5, 12), 0-based.
const SET_A: [usize; 6] = [0, 1, 2, 3, 4, 11];

/// The set the report says is not enough, (1, 2, 3, 4, 6, 7), 0-based.
const SET_B: [usize; 6] = [0, 1, 2, 3, 5, 6];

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

/// Table 5.1, the locations of the 13 actuators as (node, dof), dof 1–6 = T1 T2 T3 R1 R2 R3,
/// in actuator order — read from the column names of Table 5.2's golden file (`a1_128_2`, …), so
/// the two tables cannot drift apart (`golden/main.rs` checks them against the transcript).
///
/// # Errors
/// [`ReportError::Golden`] when a column name does not have the form `a<k>_<node>_<dof>`.
pub fn table5_1_actuators() -> Result<Vec<crate::model::GridDof>, ReportError> {
    const FILE: &str = "table5_2_phiTBc.csv";
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(data::TABLE5_2.as_bytes());
    let header = rdr
        .headers()
        .map_err(|e| ReportError::Golden {
            file: FILE,
            message: e.to_string(),
        })?
        .clone();
    header
        .iter()
        .skip(1)
        .enumerate()
        .map(|(k, h)| {
            let parts: Vec<&str> = h.split('_').collect();
            match parts.as_slice() {
                [a, node, dof] if *a == format!("a{}", k + 1) => {
                    match (node.parse::<u32>(), dof.parse::<u8>()) {
                        (Ok(n), Ok(d)) => crate::model::GridDof::new(n, d).map_err(|_| ()),
                        _ => Err(()),
                    }
                }
                _ => Err(()),
            }
            .map_err(|()| ReportError::Golden {
                file: FILE,
                message: format!("column '{h}' is not a{}_<node>_<dof>", k + 1),
            })
        })
        .collect()
}

/// Stand-in frequencies for a modal model whose frequencies the report does not print: zero
/// for the first `rigid` modes, `ω_k² = k − 5` (k = 7 … m, 1-based) for the others — distinct and
/// nonzero, which is all the §V.3 verdicts need (the Chapter III reduction theorem).
pub fn stand_in_frequencies(modes: usize, rigid: usize) -> Vec<f64> {
    (0..modes)
        .map(|i| {
            if i < rigid {
                0.0
            } else {
                ((i + 1 - rigid) as f64 + 1.0).sqrt()
            }
        })
        .collect()
}

/// The Hoop/Column modal model as far as the report prints it: mode shapes holding Table 5.2's
/// rows at the Table 5.1 (grid, dof) locations and zero elsewhere, on the actuator grids (sorted)
/// followed by `extra_grids`, unit modal masses and [`stand_in_frequencies`] — the input the
/// punch-file tests of §V.3 write and read.
///
/// # Errors
/// As [`table5_2_matrix`] and [`table5_1_actuators`]; [`ReportError::Kernel`] when an extra grid
/// repeats an actuator grid.
pub fn table5_2_modal_data(extra_grids: &[u32]) -> Result<crate::model::ModalData, ReportError> {
    let phi = table5_2_matrix()?;
    let acts = table5_1_actuators()?;
    let mut grids: Vec<u32> = acts.iter().map(|a| a.grid).collect();
    grids.sort_unstable();
    grids.dedup();
    let actuated = grids.len();
    grids.extend_from_slice(extra_grids);
    let nm = phi.len();
    let mut shapes = faer::Mat::<f64>::zeros(6 * grids.len(), nm);
    for (j, at) in acts.iter().enumerate() {
        let g = at.grid;
        let p = grids[..actuated]
            .binary_search(&g)
            .map_err(|_| ReportError::Kernel {
                what: "Table 5.2 modal data",
                message: format!("actuator grid {g} missing from the sorted grid list"),
            })?;
        for (n, row) in phi.iter().enumerate() {
            shapes[(6 * p + at.dof.offset(), n)] = row[j];
        }
    }
    crate::model::ModalData::new(
        grids,
        shapes,
        stand_in_frequencies(nm, HOOP_COLUMN_RIGID_MODES),
        vec![1.0; nm],
    )
    .map_err(|e| ReportError::Kernel {
        what: "Table 5.2 modal data",
        message: e.to_string(),
    })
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

/// The numerical margins of one actuator set of the Hoop/Column modal model (Table 5.2's φᵀB_c,
/// columns restricted to the set, entries `≤ 10⁻⁵` zero as in §V.3).
#[derive(Clone, Debug, serde::Serialize)]
pub struct SetMargin {
    /// The actuators (0-based columns of Table 5.2).
    pub set: Vec<usize>,
    /// σ₆, the smallest singular value of the rigid-body rows (modes 1–6) restricted to the set
    /// (0 when the set has fewer than 6 actuators): the PBH margin at the repeated eigenvalue 0
    /// of the 26-state pair is `min(1, σ₆)`, since the PBH matrix at λ = 0 is
    /// `[[0, I, 0], [0, 0, Φ_r]]` on the rigid states.
    pub rigid_sv_min: f64,
    /// The smallest input gain `‖(φᵀB_c)_{k,S}‖₂` over the flexible modes k: the PBH margin at
    /// `λ = iω_k` when the flexible frequencies are distinct and well separated, up to the
    /// eigenvector normalisation `1/√(1 + ω_k²)` (the report prints no frequencies).
    pub flexible_min_gain: f64,
    /// The flexible mode with that smallest gain (0-based).
    pub weakest_mode: usize,
    /// `min(rigid_sv_min, flexible_min_gain)`: the ranking key.
    pub margin: f64,
    /// What the printed table cannot resolve: `‖Δ‖_F` over the set's columns, Δ the sum of the
    /// printing error (6 significant digits: half a unit of the 6th digit per entry, `0.5e-6 ·
    /// 10^e` for an entry `0.dddddd · 10^e`) and the entries `≤ 10⁻⁵` set to zero. By Weyl's
    /// inequality neither σ₆ nor a row norm moves by more than this under data consistent with
    /// the table.
    pub resolution: f64,
    /// Whether `margin > resolution`: the verdict holds for every matrix the table could stand
    /// for.
    pub resolved: bool,
    /// The verdict of the staircase ([`crate::control::controllability`]) on the modal pair
    /// `(−Ω², Φ_S)` with the stand-in distinct frequencies `ω_k² = k − 5` (k = 7 … 13, 1-based),
    /// which by the reduction theorem decides the 26-state pair.
    pub staircase_controllable: bool,
}

/// The margins of each actuator set, sorted by decreasing margin (margins equal to 4 significant
/// digits tie; ties by decreasing rigid-body margin σ₆, then by the set).
///
/// # Errors
/// [`ReportError::Kernel`] when a set names a column out of range or a kernel fails.
pub fn actuator_set_margins(
    phi_t_bc: &[Vec<f64>],
    rigid: usize,
    zero_tol: f64,
    sets: &[Vec<usize>],
) -> Result<Vec<SetMargin>, ReportError> {
    let kerr = |message: String| ReportError::Kernel {
        what: "actuator set margins",
        message,
    };
    let modes = phi_t_bc.len();
    let cols = phi_t_bc.first().map_or(0, Vec::len);
    let entry = |i: usize, j: usize| {
        let v = phi_t_bc[i][j];
        if v.abs() <= zero_tol {
            0.0
        } else {
            v
        }
    };
    let w = stand_in_frequencies(modes, rigid);
    let om2 =
        faer::Mat::<f64>::from_fn(modes, modes, |i, j| if i == j { -w[i] * w[i] } else { 0.0 });
    let mut out = Vec::with_capacity(sets.len());
    for set in sets {
        if let Some(&bad) = set.iter().find(|&&c| c >= cols) {
            return Err(kerr(format!(
                "actuator {bad} (0-based) out of range ({cols} columns)"
            )));
        }
        let phi_s = faer::Mat::<f64>::from_fn(modes, set.len(), |i, j| entry(i, set[j]));
        // the frequency-cluster test of the control module: the rigid modes (ω = 0) form one
        // cluster, whose σ_min is σ₆ (0 with fewer than six actuators), each stand-in flexible
        // frequency its own, whose σ_min is the row norm
        let mc = crate::control::modal_controllability(
            &w,
            phi_s.as_ref(),
            &crate::control::ModalControllabilityOptions::default(),
        )
        .map_err(|e| kerr(e.to_string()))?;
        let rigid_sv_min = mc
            .clusters
            .iter()
            .find(|c| c.modes.first().is_some_and(|&i| i < rigid))
            .map_or(f64::INFINITY, |c| c.sigma_min);
        let mut res2 = 0.0;
        for row in phi_t_bc {
            for &c in set {
                let v = row[c];
                let printed = if v == 0.0 {
                    0.0
                } else {
                    0.5e-6 * 10f64.powf((v.abs().log10()).floor() + 1.0)
                };
                let zeroed = if v.abs() <= zero_tol { v.abs() } else { 0.0 };
                res2 += (printed + zeroed).powi(2);
            }
        }
        let resolution = res2.sqrt();
        let (mut flexible_min_gain, mut weakest_mode) = (f64::INFINITY, rigid);
        for c in mc.clusters.iter().filter(|c| c.modes[0] >= rigid) {
            if c.sigma_min < flexible_min_gain {
                flexible_min_gain = c.sigma_min;
                weakest_mode = c.modes[0];
            }
        }
        let c = crate::control::controllability(
            om2.as_ref(),
            phi_s.as_ref(),
            &crate::control::ControllabilityOptions::default(),
        )
        .map_err(|e| kerr(e.to_string()))?;
        let margin = rigid_sv_min.min(flexible_min_gain);
        out.push(SetMargin {
            set: set.clone(),
            rigid_sv_min,
            flexible_min_gain,
            weakest_mode,
            margin,
            resolution,
            resolved: margin > resolution,
            staircase_controllable: c.controllable,
        });
    }
    // Margins equal to 4 significant digits tie: many sets share the weakest flexible mode's
    // gain and differ only in the 7th digit, far below what the 6-digit table resolves (about
    // 1e-5 absolute, 1e-4 relative of the best margins). Ties go to the larger rigid-body
    // margin, then to the set. (Rounding each key keeps the order total.)
    let key = |m: f64| -> f64 { format!("{m:.3e}").parse().unwrap_or(m) };
    out.sort_by(|p, q| {
        key(q.margin)
            .total_cmp(&key(p.margin))
            .then_with(|| q.rigid_sv_min.total_cmp(&p.rigid_sv_min))
            .then_with(|| p.set.cmp(&q.set))
    });
    Ok(out)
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
                Computed::text(one_based(&v.unreachable_states)),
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
    let rows = golden_rows(FILE, data::SECTION_V3)?;
    compare(FILE, &rows, computed)
}
