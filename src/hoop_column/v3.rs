//! The report's §V.3 study on its printed data: Table 5.2's φᵀB_c of the 122 m Hoop/Column
//! antenna at Table 5.1's actuators, as a modal model; the structural pattern of eq 5.4; and the
//! numerical margin of every actuator set.

use faer::Mat;

use super::HoopColumnError;
use crate::data::{table5_1_actuators, table5_2_matrix, HOOP_COLUMN_RIGID_MODES};
use crate::model::ModalData;
use crate::structure::{second_order_pattern, Pattern};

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
/// As [`table5_2_matrix`] and [`table5_1_actuators`]; the model's errors
/// ([`HoopColumnError::Model`]) when an extra grid repeats an actuator grid.
pub fn table5_2_modal_data(extra_grids: &[u32]) -> Result<ModalData, HoopColumnError> {
    let phi = table5_2_matrix()?;
    let acts = table5_1_actuators()?;
    let mut grids: Vec<u32> = acts.iter().map(|a| a.grid).collect();
    grids.sort_unstable();
    grids.dedup();
    let actuated = grids.len();
    grids.extend_from_slice(extra_grids);
    let nm = phi.nrows();
    let mut shapes = Mat::<f64>::zeros(6 * grids.len(), nm);
    for (j, at) in acts.iter().enumerate() {
        // the actuator grids are the sorted, deduplicated prefix: always found
        let p = grids[..actuated].partition_point(|&g| g < at.grid);
        for n in 0..nm {
            shapes[(6 * p + at.dof.offset(), n)] = phi[(n, j)];
        }
    }
    Ok(ModalData::new(
        grids,
        shapes,
        stand_in_frequencies(nm, HOOP_COLUMN_RIGID_MODES),
        vec![1.0; nm],
    )?)
}

/// The 2m-state structural pair of eq 5.4, `A = [0 I; −K₁/m₁ 0]`, `B = [0; φᵀB_c]`, for a modal
/// model whose first `rigid` modes have zero stiffness, with `|φᵀB_c| ≤ zero_tol` counted as zero.
///
/// # Errors
/// [`HoopColumnError::Structure`] when the data has non-finite entries or the threshold is bad.
pub fn modal_pattern(
    phi_t_bc: &Mat<f64>,
    rigid: usize,
    zero_tol: f64,
) -> Result<(Pattern, Pattern), HoopColumnError> {
    let m = phi_t_bc.nrows();
    let k = Pattern::from_entries(m, m, (rigid.min(m)..m).map(|i| (i, i)))?;
    let b = Pattern::from_dense(phi_t_bc.as_ref(), zero_tol)?;
    Ok(second_order_pattern(&k, &Pattern::empty(m, m), &b)?)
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
/// [`HoopColumnError::ActuatorOutOfRange`] when a set names a column out of range; the kernels'
/// errors.
pub fn actuator_set_margins(
    phi_t_bc: &Mat<f64>,
    rigid: usize,
    zero_tol: f64,
    sets: &[Vec<usize>],
) -> Result<Vec<SetMargin>, HoopColumnError> {
    let modes = phi_t_bc.nrows();
    let cols = phi_t_bc.ncols();
    let entry = |i: usize, j: usize| {
        let v = phi_t_bc[(i, j)];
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
        if let Some(&index) = set.iter().find(|&&c| c >= cols) {
            return Err(HoopColumnError::ActuatorOutOfRange {
                index,
                columns: cols,
            });
        }
        let phi_s = faer::Mat::<f64>::from_fn(modes, set.len(), |i, j| entry(i, set[j]));
        // the frequency-cluster test of the control module: the rigid modes (ω = 0) form one
        // cluster, whose σ_min is σ₆ (0 with fewer than six actuators), each stand-in flexible
        // frequency its own, whose σ_min is the row norm
        let mc = crate::control::modal_controllability(
            &w,
            phi_s.as_ref(),
            &crate::control::ModalControllabilityOptions::default(),
        )?;
        let rigid_sv_min = mc
            .clusters
            .iter()
            .find(|c| c.modes.first().is_some_and(|&i| i < rigid))
            .map_or(f64::INFINITY, |c| c.sigma_min);
        let mut res2 = 0.0;
        for i in 0..modes {
            for &c in set {
                let v = phi_t_bc[(i, c)];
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
        )?;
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
