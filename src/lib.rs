//! # flexspace
//!
//! Verified numerical kernels for the dynamics and control of large flexible space structures,
//! after NASA CR-169360, *The Dynamics and Control of Large Flexible Space Structures V*
//! (Howard University, 1982). The layers, each naming only those below it (the rule book is
//! `docs/architecture.md`):
//!
//! **Kernels** (no optional dependency):
//! * [`structure`] — sparsity patterns, digraphs, strongly connected components, term rank,
//!   reachability, structural controllability, minimum actuators (Ch. II §III, Ch. III, Ch. V §3).
//! * [`linalg`] — numerical rank by SVD, eigenvalues by blocks, characteristic polynomials,
//!   Sylvester and Lyapunov equations (Ch. II §III, Ch. III).
//! * [`control`] — numerical controllability (staircase, PBH with margins, a
//!   distance-to-uncontrollability estimate, Kalman), Riccati equations and LQR, pole placement,
//!   modal decoupling and spillover, point actuators on modal models (Ch. II §IV, Ch. III, Ch. V).
//! * [`model`] — second-order systems and modal models to state space; modal data addressed by
//!   grid point and dof (Ch. III, Ch. V).
//! * [`fe`] — 3-D frame and bar finite elements, sparse assembly, the lowest modes (Fig. 1's
//!   structural dynamics).
//! * [`beam`] — the free-free uniform beam: roots, mode shapes (scaled, accurate for any mode),
//!   symmetry, rigid-body modes, normalisations (Ch. IV §IV.2).
//! * [`solar`] — solar radiation forces and moments on a deflected beam, shadow boundaries,
//!   the disturbance model and the gravity-gradient comparison (Ch. IV §IV.2–IV.3).
//! * [`quad`] — adaptive Gauss–Kronrod (G7–K15) quadrature for vector integrands.
//! * [`ode`] — explicit Runge–Kutta integration with dense output and event location.
//! * [`orbit`] — orbital pitch dynamics of flexible beams and their scenarios (Ch. IV §IV.4–IV.5).
//! * [`coupling`] — rigid/flexible coupling coefficients of lumped-mass models (Ch. VI).
//! * [`io`] — file formats: Matrix Market, NASTRAN punch, modal files, poles, the report's
//!   Fortran numbers; with the `formats` feature TOML models and scenarios and mass-point CSV.
//!
//! **The report's data**: [`data`] — its tables, golden files and shipped scenarios, embedded.
//!
//! **Case studies**: [`hoop_column`] — the Hoop/Column antenna as a frame model and the §V.3
//! study; [`closed_loop`] — the Fig. 1 chain from modes to the closed-loop response.
//!
//! **Reproduction** (feature `report`): `report` — `reproduce`, the report's published numbers
//! recomputed, and its figures.
//!
//! The `flexspace` command line is a binary of its own (feature `cli`, on by default).
//!
//! Indices are 0-based everywhere in the API and in JSON output; tables that mirror the report
//! print its 1-based numbering and say so.

#![warn(missing_docs)]

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

// kernels
pub mod beam;
pub mod control;
pub mod coupling;
pub mod fe;
pub mod io;
pub mod linalg;
pub mod model;
pub mod ode;
pub mod orbit;
mod prefetch;
pub mod quad;
pub mod solar;
pub mod structure;
mod text;
pub mod threads;

pub use threads::Threads;

// the report's data
pub mod data;

// case studies
pub mod closed_loop;
pub mod hoop_column;

// the reproduction of the report
#[cfg(feature = "report")]
pub mod report;

/// Any error of the library, for callers (like the command line) that handle them alike.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Structure kernels.
    #[error(transparent)]
    Structure(#[from] structure::StructureError),
    /// Linear algebra.
    #[error(transparent)]
    Linalg(#[from] linalg::LinalgError),
    /// Models.
    #[error(transparent)]
    Model(#[from] model::ModelError),
    /// Beam kernels.
    #[error(transparent)]
    Beam(#[from] beam::BeamError),
    /// Control: controllability, Riccati equations and LQR, pole placement, decoupling and
    /// spillover.
    #[error(transparent)]
    Control(#[from] control::ControlError),
    /// Coupling coefficients.
    #[error(transparent)]
    Coupling(#[from] coupling::CouplingError),
    /// Finite elements and their modes.
    #[error(transparent)]
    Fe(#[from] fe::FeError),
    /// Integration of ordinary differential equations.
    #[error(transparent)]
    Ode(#[from] ode::OdeError),
    /// Orbit dynamics and scenarios.
    #[error(transparent)]
    Orbit(#[from] orbit::OrbitError),
    /// Solar radiation pressure kernels.
    #[error(transparent)]
    Solar(#[from] solar::SolarError),
    /// Files.
    #[error(transparent)]
    Io(#[from] io::IoError),
    /// The report's embedded data.
    #[error(transparent)]
    Data(#[from] data::DataError),
    /// The Hoop/Column case study.
    #[error(transparent)]
    HoopColumn(#[from] hoop_column::HoopColumnError),
    /// The closed-loop chain.
    #[error(transparent)]
    ClosedLoop(#[from] closed_loop::ClosedLoopError),
    /// Reproduction of the report.
    #[cfg(feature = "report")]
    #[error(transparent)]
    Report(#[from] report::ReportError),
}
