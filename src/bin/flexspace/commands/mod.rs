//! One module per subcommand: its arguments (`Args`), its run (`run`) and its text output.

pub mod actuators;
pub mod beam;
pub mod care;
pub mod charpoly;
pub mod closed_loop;
pub mod controllability;
pub mod coupling;
pub mod dare;
pub mod eig;
pub mod fe;
pub mod freqresp;
pub mod hoop_column;
pub mod lqr;
pub mod lyapunov;
pub mod modes;
pub mod norm;
pub mod place;
pub mod reduce;
pub mod reproduce;
pub mod schur;
pub mod simulate;
pub mod solar;
pub mod structure;
pub mod sylvester;
