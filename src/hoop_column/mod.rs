//! The Hoop/Column case study (NASA CR-169360 Chapters V–VI): the 122 m Hoop/Column antenna
//! as a frame model with the report's geometry and Table 6.1 masses ([`model`]), its modes
//! named as Fig. 5.3 names them, the study of §V.3 repeated on them ([`study`]), and the §V.3
//! study on the report's printed Table 5.2 ([`v3`]).
//!
//! Everything runs in memory; the command line writes the modal model as a NASTRAN punch file
//! on request, and the test suite checks that the punch round trip gives the same verdicts.

pub mod model;
pub mod study;
pub mod v3;

pub use model::{
    canonical_rigid_modes, classify_modes, hoop_column_model, hoop_column_modes, Group, GroupKind,
    HoopColumn, HoopColumnModesOutcome, HoopColumnSpec, ModeClass,
};
pub use study::{
    hoop_column_study, HoopColumnSet, HoopColumnStudyOutcome, ModeComparison, V3StudyOutcome,
    STUDY_MODES,
};

/// Errors of the Hoop/Column case study.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HoopColumnError {
    /// A value of the [`HoopColumnSpec`] outside its range.
    #[error("{field} = {value}: {why}")]
    Spec {
        /// The field (dotted, with an index where it is an array).
        field: String,
        /// The value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
    /// A row of Table 6.1 the model cannot place.
    #[error("Table 6.1 row '{row}': {why}")]
    Masses {
        /// The row's grid or series.
        row: String,
        /// What is wrong.
        why: &'static str,
    },
    /// The rigid-body modes are not the six the free-free model must have.
    #[error("rigid-body modes: {detail}")]
    RigidModes {
        /// What was found.
        detail: String,
    },
    /// Fewer modes than the study needs.
    #[error("{requested} modes requested: {why} (at least {needed})")]
    TooFewModes {
        /// Modes asked for.
        requested: usize,
        /// The least number.
        needed: usize,
        /// Why.
        why: &'static str,
    },
    /// Operands of the wrong shape.
    #[error("{what}: expected {expected}, found {found}")]
    Shape {
        /// Which operand.
        what: &'static str,
        /// Expected.
        expected: String,
        /// Found.
        found: String,
    },
    /// An actuator set names a column beyond the table.
    #[error("actuator {index} (0-based) out of range ({columns} columns)")]
    ActuatorOutOfRange {
        /// The column.
        index: usize,
        /// Columns of φᵀB_c.
        columns: usize,
    },
    /// The report's embedded tables.
    #[error(transparent)]
    Data(#[from] crate::data::DataError),
    /// The finite-element model or its modes.
    #[error(transparent)]
    Fe(#[from] crate::fe::FeError),
    /// The modal data.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// The structural tests.
    #[error(transparent)]
    Structure(#[from] crate::structure::StructureError),
    /// The numerical tests.
    #[error(transparent)]
    Control(#[from] crate::control::ControlError),
    /// The coupling coefficients.
    #[error(transparent)]
    Coupling(#[from] crate::coupling::CouplingError),
}
