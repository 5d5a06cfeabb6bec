//! Numerical controllability: the Kalman rank test (eq 2), the PBH test (eq 3), and the
//! orthogonal controllability staircase (NASA CR-169360 Chapter III §I–II).

mod controllability;

pub use controllability::{
    controllability, kalman_rank, pbh, Controllability, ControllabilityOptions, Pbh, RankDecision,
};
