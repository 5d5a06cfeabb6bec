//! Property tests against independent oracles (definitions, brute force, other algorithms).
//!
//! `PROPTEST_CASES=N cargo test --release --test proptests` raises the number of cases for a
//! campaign; the default run stays fast.

// Oracles are written as the textbook index loops they mirror.
#![allow(clippy::needless_range_loop)]

mod audit;
mod balanced;
mod beam;
mod charpoly;
mod cli;
mod closed_loop;
mod common;
mod control;
mod coupling;
mod dare;
mod dd;
mod fe;
mod layers;
mod linalg;
mod matrix_market;
mod modal;
mod modal_files;
mod model;
mod norms;
mod orbit;
mod place;
mod riccati;
mod schur;
mod solar;
mod structure;
mod sylvester;
