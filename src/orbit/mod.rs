//! Orbital pitch dynamics of flexible beams (NASA CR-169360 Chapter IV §IV.4–IV.5): the closed
//! forms the report derives, to check its printed coefficients and to serve as the oracle of
//! the numerical integrations ([`crate::ode`]).

mod dumbbell;
mod harmonic;
pub mod scenario;
mod vertical;

pub use dumbbell::{free_free_hinge_slopes, DumbbellBeam};
pub use harmonic::{eq_4_26_forcing, ForcedOscillator, Sinusoid};
pub use vertical::{Eq426, LocalVerticalBeam};

/// Errors of the orbit kernels and their scenarios.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrbitError {
    /// A scenario value out of range.
    #[error("scenario: field `{field}` = {value} is invalid: {why}")]
    Scenario {
        /// Dotted path of the field.
        field: String,
        /// The value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
    /// The integration failed.
    #[error("scenario: integration failed: {0}")]
    Ode(#[from] crate::ode::OdeError),
    /// A parameter out of its range.
    #[error("{what} = {value} is invalid: {why}")]
    BadParameter {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
}

pub(crate) fn check(
    what: &'static str,
    value: f64,
    ok: bool,
    why: &'static str,
) -> Result<(), OrbitError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(OrbitError::BadParameter { what, value, why })
    }
}
