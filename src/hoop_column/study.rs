//! The Hoop/Column-like model's study, in memory: its modes beside the report's mode list
//! (Fig. 5.3), Table 5.1's actuators on its modal model (as `flexspace actuators` analyses a
//! punch file), its coupling coefficients (as `flexspace coupling`), and the report's §V.3 study
//! repeated on its first 13 modes.

use faer::Mat;
use serde::Serialize;

use super::{
    hoop_column_modes, HoopColumnError, HoopColumnModesOutcome, HoopColumnSpec, ModeClass,
};
use crate::control::{
    modal_actuators, modal_controllability, ModalActuatorsOptions, ModalActuatorsOutcome,
};
use crate::coupling::{coefficients, CouplingOutcome, MassPoints, ModeShapes};
use crate::data::{
    table5_1_actuators, FIG5_3_MODES, HOOP_COLUMN_RIGID_MODES, V3_SET_INSUFFICIENT,
    V3_SET_POSSIBLE, V3_ZERO_TOL,
};
use crate::model::{GridDof, ModalData};
use crate::structure::{minimum_actuator_sets, structural_controllability};

/// Modes of the §V.3 study (the report's 13).
pub const STUDY_MODES: usize = 13;

/// One of the report's named modes (Fig. 5.3) beside the Hoop/Column-like model's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModeComparison {
    /// The report's mode (0-based; the report numbers it one higher).
    pub report_mode: usize,
    /// The report's name.
    pub report_label: String,
    /// The first not yet matched mode of the model with that name (0-based), if any of the
    /// computed modes has it.
    pub model_mode: Option<usize>,
    /// Its frequency (rad/s).
    pub model_frequency: Option<f64>,
    /// Whether it is at the report's position.
    pub same_position: bool,
}

/// One actuator set of the 13-mode study, with its numerical margin.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HoopColumnSet {
    /// Table 5.1's actuators (0-based).
    pub set: Vec<usize>,
    /// Lin's structural verdict on the 26-state pattern of eq 5.4 (zero threshold 10⁻⁵).
    pub structural: bool,
    /// The frequency-cluster test on `diag(1/mᵢ)φᵀB_c` (entries ≤ 10⁻⁵ zero).
    pub numerical: bool,
    /// Its margin (smallest σ_min over the clusters).
    pub margin: f64,
    /// The modes (0-based) of the weakest cluster.
    pub weakest_modes: Vec<usize>,
}

/// The report's §V.3 study repeated on the model's first 13 modes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct V3StudyOutcome {
    /// Modes used (13, as the report).
    pub modes: usize,
    /// Minimum number of Table 5.1's actuators for structural controllability.
    pub min_count: usize,
    /// How many sets of that size work.
    pub count: u64,
    /// The ten minimum sets of largest numerical margin.
    pub best: Vec<HoopColumnSet>,
    /// The report's two sets, (1 2 3 4 5 12) and (1 2 3 4 6 7) (1-based).
    pub report_sets: Vec<HoopColumnSet>,
    /// φᵀB_c (13 × 13; modes × actuators) with the shapes normalised to max |φ| = 1, as Table
    /// 5.2, row-major.
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub phi_t_bc: Mat<f64>,
}

/// Everything the study computed.
#[derive(Clone, Debug)]
pub struct HoopColumnStudyOutcome {
    /// The model and its modes (mass-normalised shapes on all six dof of every node).
    pub run: HoopColumnModesOutcome,
    /// The modal model the analyses ran on: each shape scaled to max |φ| = 1 (NASTRAN's
    /// `NORM=MAX`, as the report's Table 5.2 reads), the modal masses then `1/max²`, with the
    /// grid coordinates.
    pub data: ModalData,
    /// The report's mode list beside the model's.
    pub comparison: Vec<ModeComparison>,
    /// Table 5.1's 13 actuators on every computed mode.
    pub actuators: Vec<GridDof>,
    /// Their φᵀB_c and the structural and numerical verdicts.
    pub actuator_outcome: ModalActuatorsOutcome,
    /// The coupling coefficients at Table 6.1's masses.
    pub coupling: CouplingOutcome,
    /// Table 6.1's masses at the grids as points (the order of `run.hc.masses`).
    pub mass_points: MassPoints,
    /// §V.3 on the first 13 modes.
    pub v3: V3StudyOutcome,
}

impl HoopColumnStudyOutcome {
    /// The total mass of the model (kg): Table 6.1's 9803 lb.
    pub fn total_mass_kg(&self) -> f64 {
        self.run.hc.masses.iter().map(|m| m.1).sum()
    }
}

/// The modal model of `run` with each shape scaled to max |φ| = 1 and the modal masses `1/s²`.
fn normalised_modal_data(run: &HoopColumnModesOutcome) -> Result<ModalData, HoopColumnError> {
    let hc = &run.hc;
    let rows = run.shapes.nrows();
    let modes = run.shapes.ncols();
    let mut shapes = run.shapes.clone();
    let mut masses = Vec::with_capacity(modes);
    for c in 0..modes {
        let s = (0..rows).fold(0.0_f64, |a, r| a.max(shapes[(r, c)].abs()));
        for r in 0..rows {
            shapes[(r, c)] /= s;
        }
        masses.push(1.0 / (s * s));
    }
    Ok(ModalData::new(
        hc.model.ids.clone(),
        shapes,
        run.frequencies.clone(),
        masses,
    )?
    .with_coordinates(hc.model.nodes.clone())?)
}

/// The report's mode list (Fig. 5.3) matched to the model's names, in order.
fn compare_modes(classes: &[ModeClass], frequencies: &[f64]) -> Vec<ModeComparison> {
    let mut used = vec![false; frequencies.len()];
    FIG5_3_MODES
        .iter()
        .map(|&(rm, label)| {
            let found = classes
                .iter()
                .find(|c| !used[c.mode] && c.label.starts_with(label))
                .map(|c| c.mode);
            if let Some(k) = found {
                used[k] = true;
            }
            ModeComparison {
                report_mode: rm,
                report_label: label.to_string(),
                model_mode: found,
                model_frequency: found.map(|k| frequencies[k]),
                same_position: found == Some(rm),
            }
        })
        .collect()
}

/// §V.3 on the first [`STUDY_MODES`] modes of a modal model with Table 5.1's actuators: the
/// minimum actuator sets of the eq 5.4 pattern, the ten with the largest numerical margin, and
/// the report's two sets.
///
/// # Errors
/// [`HoopColumnError::TooFewModes`] below 13 modes; the kernels' errors.
pub fn model_v3_study(
    data: &ModalData,
    phi_t_bc: &Mat<f64>,
) -> Result<V3StudyOutcome, HoopColumnError> {
    if phi_t_bc.nrows() < STUDY_MODES {
        return Err(HoopColumnError::TooFewModes {
            requested: phi_t_bc.nrows(),
            needed: STUDY_MODES,
            why: "the report's study is on 13 modes",
        });
    }
    let phi = phi_t_bc.subrows(0, STUDY_MODES).to_owned();
    let (pa, pb) = super::v3::modal_pattern(&phi, HOOP_COLUMN_RIGID_MODES, V3_ZERO_TOL)?;
    let sets = minimum_actuator_sets(&pa, &pb, &Default::default())?;
    let w = &data.frequencies[..STUDY_MODES];
    let judge = |set: &[usize]| -> Result<HoopColumnSet, HoopColumnError> {
        let bs = pb.select_columns(set)?;
        let sv = structural_controllability(&pa, &bs)?;
        let bt = Mat::<f64>::from_fn(STUDY_MODES, set.len(), |i, j| {
            let v = phi[(i, set[j])];
            if v.abs() <= V3_ZERO_TOL {
                0.0
            } else {
                v / data.modal_masses[i]
            }
        });
        let mc = modal_controllability(w, bt.as_ref(), &Default::default())?;
        Ok(HoopColumnSet {
            set: set.to_vec(),
            structural: sv.controllable,
            numerical: mc.controllable,
            margin: mc.margin,
            weakest_modes: mc.weakest_modes(),
        })
    };
    let mut best = sets
        .subsets
        .iter()
        .map(|s| judge(s))
        .collect::<Result<Vec<_>, _>>()?;
    best.sort_by(|p, q| {
        q.margin
            .total_cmp(&p.margin)
            .then_with(|| p.set.cmp(&q.set))
    });
    best.truncate(10);
    let report_sets = [V3_SET_POSSIBLE, V3_SET_INSUFFICIENT]
        .iter()
        .map(|s| judge(s))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(V3StudyOutcome {
        modes: STUDY_MODES,
        min_count: sets.min_count,
        count: sets.count,
        best,
        report_sets,
        phi_t_bc: phi,
    })
}

/// Builds the Hoop/Column-like model of `spec`, computes its lowest `modes` modes and studies
/// them: the names beside Fig. 5.3, Table 5.1's actuators on the modal model normalised as
/// Table 5.2 (zero threshold 10⁻⁵), the coupling coefficients at Table 6.1's masses, and §V.3 on
/// the first 13 modes.
///
/// # Errors
/// [`HoopColumnError::TooFewModes`] below 13 modes; the model's and the kernels' errors.
pub fn hoop_column_study(
    spec: &HoopColumnSpec,
    modes: usize,
) -> Result<HoopColumnStudyOutcome, HoopColumnError> {
    if modes < STUDY_MODES {
        return Err(HoopColumnError::TooFewModes {
            requested: modes,
            needed: STUDY_MODES,
            why: "the report's study is on 13 modes",
        });
    }
    let run = hoop_column_modes(spec, modes)?;
    let data = normalised_modal_data(&run)?;
    let actuators = table5_1_actuators()?;
    let actuator_outcome = modal_actuators(
        &data,
        &actuators,
        &ModalActuatorsOptions {
            zero_tol: V3_ZERO_TOL,
        },
    )?;
    let grids: Vec<u32> = run.hc.masses.iter().map(|m| m.0).collect();
    let coords = grids
        .iter()
        .map(|&g| Ok(data.coordinate(g)?.unwrap_or([0.0; 3])))
        .collect::<Result<Vec<_>, HoopColumnError>>()?;
    let mass_points = MassPoints::new(coords, run.hc.masses.iter().map(|m| m.1).collect())?;
    let shapes = ModeShapes::new(data.translations_at(&grids)?, grids.len())?;
    let coupling = coefficients(&mass_points, &shapes)?;
    let v3 = model_v3_study(&data, &actuator_outcome.phi_t_bc)?;
    let comparison = compare_modes(&run.classes, &run.frequencies);
    Ok(HoopColumnStudyOutcome {
        run,
        data,
        comparison,
        actuators,
        actuator_outcome,
        coupling,
        mass_points,
        v3,
    })
}
