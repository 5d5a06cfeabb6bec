//! File formats: Matrix Market, NASTRAN punch
//! eigenvectors, modal data files, and the Fortran-style numbers of the report's tables.

#[cfg(feature = "formats")]
mod fe_model;
mod fortran;
#[cfg(feature = "formats")]
mod masses;
pub mod modal;
mod mtx;
mod poles;
mod punch;

#[cfg(feature = "formats")]
pub use fe_model::{parse_fe_model, MAX_ITEMS};
pub use fortran::parse_fortran_lost_d;
#[cfg(feature = "formats")]
pub use masses::{parse_grid_masses, GridMasses};
pub use mtx::{
    matrix_market_array_text, matrix_market_text, parse_matrix_market, parse_matrix_market_bytes,
    parse_matrix_market_pattern, read_matrix_market, read_matrix_market_pattern,
    read_matrix_market_with, triplets, MtxField, MtxFormat, MtxMatrix, MtxPattern, MtxReadOptions,
    MtxSymmetry, MAX_DIMENSION, MAX_ENTRIES,
};
pub use poles::parse_poles;
pub use punch::{
    fortran_e, parse_punch, read_punch, write_punch, PunchEigenvectors, PunchOptions, MAX_VALUES,
};

pub(crate) use crate::text::excerpt;

/// Parses and validates an orbital pitch scenario (TOML; see [`crate::orbit::scenario`]).
///
/// # Errors
/// [`IoError::Parse`] (syntax, unknown or missing fields, types: the line and the field),
/// [`IoError::Orbit`] (a value out of range: the dotted field and the rule).
#[cfg(feature = "formats")]
pub fn parse_orbit_scenario(
    text: &str,
    source_name: &str,
) -> Result<crate::orbit::scenario::Scenario, IoError> {
    let s: crate::orbit::scenario::Scenario = parse_toml(text, source_name)?;
    s.validate().map_err(|source| IoError::Orbit {
        source_name: source_name.to_string(),
        source,
    })?;
    Ok(s)
}

/// Parses TOML text into a serde record (unknown fields are errors where the record denies
/// them); `source_name` names the text in the message.
///
/// # Errors
/// [`IoError::Parse`] with the `toml` crate's message (the line, the column, the field), folded
/// into one line.
#[cfg(feature = "formats")]
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    source_name: &str,
) -> Result<T, IoError> {
    toml::from_str(text).map_err(|e| {
        // one line: the position (1-based line) and toml's message
        let line = e
            .span()
            .map(|sp| text[..sp.start.min(text.len())].matches('\n').count() + 1);
        let msg = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
        IoError::Parse {
            source_name: source_name.to_string(),
            message: match line {
                Some(l) => format!("TOML line {l}: {msg}"),
                None => format!("TOML: {msg}"),
            },
        }
    })
}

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
    /// A frame/bar model that parses but is not valid (a zero-length element, a bad section).
    #[error("{source_name}: {source}")]
    Fe {
        /// Which file or source.
        source_name: String,
        /// What is wrong with the model.
        source: crate::fe::FeError,
    },
    /// A scenario that parses but has a value out of range.
    #[error("{source_name}: {source}")]
    Orbit {
        /// Which file or source.
        source_name: String,
        /// What is wrong with the scenario.
        source: crate::orbit::OrbitError,
    },
    /// Mass points that parse but are not valid (a mass ≤ 0, no points).
    #[error("{source_name}: {source}")]
    Coupling {
        /// Which file or source.
        source_name: String,
        /// What is wrong with the points.
        source: crate::coupling::CouplingError,
    },
    /// A pattern that cannot be made as asked (a bad zero threshold).
    #[error("{source_name}: {source}")]
    Structure {
        /// Which file or source.
        source_name: String,
        /// What is wrong.
        source: crate::structure::StructureError,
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
