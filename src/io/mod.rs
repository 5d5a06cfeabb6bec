//! File formats: Matrix Market (through nalgebra-sparse's reader and writer), NASTRAN punch
//! eigenvectors, modal data files, and the Fortran-style numbers of the report's tables.

mod fortran;
pub mod modal;
mod mtx;
mod punch;

pub use fortran::parse_fortran_lost_d;
pub use mtx::{
    matrix_market_text, parse_matrix_market, read_matrix_market, write_matrix_market, MtxField,
    MtxMatrix, MAX_DIMENSION,
};
pub use punch::{
    fortran_e, parse_punch, read_punch, write_punch, PunchEigenvectors, PunchOptions, MAX_VALUES,
};

pub(crate) use crate::text::excerpt;

/// Errors of file input and output. Each names the file (or source) and what was wrong.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The text is not valid Matrix Market (or another format).
    #[error("{source_name}: {message}")]
    Parse {
        /// Which file or source.
        source_name: String,
        /// What is wrong, with the line where known.
        message: String,
    },
    /// A declared dimension is too large to be held.
    #[error(
        "{source_name}: declared size {nrows} x {ncols} exceeds the limit of {limit} rows/columns"
    )]
    TooLarge {
        /// Which file.
        source_name: String,
        /// Declared rows.
        nrows: u64,
        /// Declared columns.
        ncols: u64,
        /// The limit.
        limit: u64,
    },
    /// Data that parse but do not make a valid model (a modal mass ≤ 0, a repeated grid, …).
    #[error("{source_name}: {source}")]
    Model {
        /// Which file or source.
        source_name: String,
        /// What is wrong with the data.
        source: crate::model::ModelError,
    },
    /// A NaN or infinite value.
    #[error("{source_name}: entry ({row}, {col}) (1-based, as in the file) is {value}: values must be finite")]
    NonFinite {
        /// Which file.
        source_name: String,
        /// 1-based row.
        row: usize,
        /// 1-based column.
        col: usize,
        /// The value.
        value: f64,
    },
}
