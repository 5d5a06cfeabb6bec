//! Point actuators on a modal model: φᵀB_c of unit actuators at grid-point dof, and the
//! structural and numerical controllability of the modal pair of eqs 5.3–5.4 (NASA CR-169360
//! Chapter V, §V.3).

use faer::Mat;
use serde::Serialize;

use super::{
    modal_controllability, second_order_controllability, ControlError, ControllabilityOptions,
    ModalCluster, ModalControllabilityOptions,
};
use crate::linalg::LinalgError;
use crate::model::{GridDof, ModalData};
use crate::structure::{second_order_pattern, structural_controllability, Pattern};

/// Options of [`modal_actuators`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ModalActuatorsOptions {
    /// Entries of φᵀB_c with |value| ≤ `zero_tol` count as zero, in the structural test and in
    /// the numerical one (the report's 10⁻⁵, §V.3: "less than 10⁻⁵ is treated numerically equal
    /// to zero").
    pub zero_tol: f64,
}

impl Default for ModalActuatorsOptions {
    fn default() -> Self {
        ModalActuatorsOptions { zero_tol: 1e-5 }
    }
}

/// The structural verdict of [`modal_actuators`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ActuatorsStructural {
    /// The zero threshold used.
    pub zero_tol: f64,
    /// Lin's verdict on the 2m-state pattern of eq 5.4.
    pub controllable: bool,
    /// States (0-based; 0..m the modal amplitudes, m..2m their rates) no actuator reaches.
    pub unreachable_states: Vec<usize>,
    /// Term rank of `[A B]` (2m when there is no dilation).
    pub term_rank_ab: usize,
}

/// The numerical verdict of [`modal_actuators`], on `B̃ = diag(1/mᵢ)φᵀB_c` with the entries
/// `|φᵀB_c| ≤ zero_tol` set to zero (as the report treats them, §V.3).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ActuatorsNumerical {
    /// Whether the frequency-cluster test finds every cluster controlled
    /// ([`modal_controllability`]).
    pub controllable: bool,
    /// The margin: the smallest σ_min over the clusters of `B̃`.
    pub margin: f64,
    /// The modes (0-based) of the weakest cluster.
    pub weakest_modes: Vec<usize>,
    /// The rank tolerance used (the SVD's backward error, `max(m, p) · ε · ‖B̃‖₂`).
    pub tolerance: f64,
    /// Whether the margin exceeds the zero threshold too: when it does not, the verdict rests on
    /// entries no larger than those the data says are zero (the report's set (1 2 3 4 5 12):
    /// margin 2.8 · 10⁻⁷ against 10⁻⁵), so a model within the data's precision may not be
    /// controllable.
    pub margin_exceeds_zero_tol: bool,
    /// Every cluster.
    pub clusters: Vec<ModalCluster>,
    /// The staircase on the m-state pair (−Ω², B̃), the independent check (reduction theorem,
    /// Ch. III): its verdict.
    pub staircase_controllable: bool,
    /// Controllable dimension (of 2m) by the staircase.
    pub staircase_dim: usize,
}

/// What [`modal_actuators`] found.
#[derive(Clone, Debug, Serialize)]
pub struct ModalActuatorsOutcome {
    /// φᵀB_c (modes × actuators) for unit actuators (row-major in JSON).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub phi_t_bc: Mat<f64>,
    /// The structural verdict.
    pub structural: ActuatorsStructural,
    /// The numerical verdict.
    pub numerical: ActuatorsNumerical,
}

/// φᵀB_c for unit actuators at grid-point dof (Table 5.1's form), the structural verdict of the
/// eq 5.4 pattern and the numerical verdict with its margin.
///
/// # Algorithm
/// φᵀB_c by addressing ([`ModalData::modal_input`], O(modes · p)). Structural: the pattern of
/// `A = [0 I; −Ω² 0]` (−ωᵢ² on the diagonal where ωᵢ > 0) and `B = [0; φᵀB_c]` with entries
/// `≤ zero_tol` zero, Lin's test ([`structural_controllability`]). Numerical: the frequency
/// clusters of [`modal_controllability`] on `B̃ = diag(1/mᵢ)φᵀB_c` (same zeros), checked by the
/// staircase on `(−Ω², B̃)` ([`second_order_controllability`]). O(m³ + m²p).
///
/// # Errors
/// [`ControlError::Shape`] for no actuators; [`ControlError::Linalg`] for a zero threshold that
/// is negative or not finite; the model's errors for an actuator at a grid the model lacks
/// ([`ControlError::Model`]); the kernels' errors.
pub fn modal_actuators(
    data: &ModalData,
    actuators: &[GridDof],
    opts: &ModalActuatorsOptions,
) -> Result<ModalActuatorsOutcome, ControlError> {
    let zero_tol = opts.zero_tol;
    if actuators.is_empty() {
        return Err(ControlError::Shape {
            what: "actuators",
            expected: "at least one".into(),
            found: "none".into(),
        });
    }
    if !(zero_tol.is_finite() && zero_tol >= 0.0) {
        return Err(LinalgError::BadTolerance {
            what: "zero threshold of phi^T B_c",
            value: zero_tol,
        }
        .into());
    }
    let nm = data.modes();
    let p = actuators.len();
    let pb = data.modal_input(actuators)?;
    let zeroed = |i: usize, j: usize| {
        let v = pb[(i, j)];
        if v.abs() <= zero_tol {
            0.0
        } else {
            v
        }
    };
    // structural: -Omega^2 on the diagonal where omega > 0, B pattern of phi^T B_c
    let w = &data.frequencies;
    let k = Pattern::from_entries(nm, nm, (0..nm).filter(|&i| w[i] > 0.0).map(|i| (i, i)))?;
    let b = Pattern::from_entries(
        nm,
        p,
        (0..nm)
            .flat_map(|i| (0..p).map(move |j| (i, j)))
            .filter(|&(i, j)| zeroed(i, j) != 0.0),
    )?;
    let (pa, pbb) = second_order_pattern(&k, &Pattern::empty(nm, nm), &b)?;
    let sv = structural_controllability(&pa, &pbb)?;
    // numerical: B~ = diag(1/m) phi^T B_c, with the entries the structural test counts as zero
    // set to zero (the report's modelling decision, section V.3, applied to both tests)
    let bt = Mat::<f64>::from_fn(nm, p, |i, j| zeroed(i, j) / data.modal_masses[i]);
    let mc = modal_controllability(w, bt.as_ref(), &ModalControllabilityOptions::default())?;
    let a = Mat::<f64>::from_fn(nm, nm, |i, j| if i == j { -w[i] * w[i] } else { 0.0 });
    let st = second_order_controllability(
        a.as_ref(),
        None,
        bt.as_ref(),
        &ControllabilityOptions::default(),
    )?;
    Ok(ModalActuatorsOutcome {
        phi_t_bc: pb,
        structural: ActuatorsStructural {
            zero_tol,
            controllable: sv.controllable,
            unreachable_states: sv.unreachable_states,
            term_rank_ab: sv.term_rank_ab,
        },
        numerical: ActuatorsNumerical {
            controllable: mc.controllable,
            margin: mc.margin,
            weakest_modes: mc.weakest_modes(),
            tolerance: mc.tolerance,
            margin_exceeds_zero_tol: mc.margin > zero_tol,
            clusters: mc.clusters,
            staircase_controllable: st.controllable,
            staircase_dim: st.controllable_dim,
        },
    })
}
