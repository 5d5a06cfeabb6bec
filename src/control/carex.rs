//! Generators for the scalable examples of the CAREX benchmark collection (Benner, Laub &
//! Mehrmann 1995; Abels & Benner 1999), as the collection's `carex.m` defines them — for tests,
//! benchmarks and users comparing Riccati solvers on the case closest to our structures.

use super::ControlError;
use faer::Mat;

use crate::linalg::LinalgError;

/// CAREX 4.3 (example 19 of the 1995 report): a chain of `l` masses μ joined by springs κ, each
/// with a damper δ to ground, forces on the first and the last mass. State `[positions;
/// velocities]` (n = 2l), `B` n × 2. Returns (A, B); the collection takes Q = I, R = I.
///
/// # Errors
/// [`LinalgError::Empty`] for `l = 0`; [`LinalgError::BadTolerance`] for μ ≤ 0 or a non-finite
/// parameter.
pub fn spring_mass_dashpot_chain(
    l: usize,
    mu: f64,
    kappa: f64,
    delta: f64,
) -> Result<(Mat<f64>, Mat<f64>), ControlError> {
    if l == 0 {
        return Err(LinalgError::Empty {
            what: "CAREX 4.3 chain (l = 0 masses)",
        }
        .into());
    }
    for (what, v) in [("CAREX 4.3 kappa", kappa), ("CAREX 4.3 delta", delta)] {
        if !v.is_finite() {
            return Err(LinalgError::BadTolerance { what, value: v }.into());
        }
    }
    if !(mu.is_finite() && mu > 0.0) {
        return Err(LinalgError::BadTolerance {
            what: "CAREX 4.3 mass mu (must be > 0)",
            value: mu,
        }
        .into());
    }
    let n = 2 * l;
    let mut a = Mat::<f64>::zeros(n, n);
    for i in 0..l {
        a[(i, l + i)] = 1.0;
        let ends = if i == 0 || i == l - 1 { 1.0 } else { 2.0 };
        a[(l + i, i)] = -kappa * ends / mu;
        if i + 1 < l {
            a[(l + i, i + 1)] = kappa / mu;
            a[(l + i + 1, i)] = kappa / mu;
        }
        a[(l + i, l + i)] = -delta / mu;
    }
    let mut b = Mat::<f64>::zeros(n, 2);
    b[(l, 0)] = 1.0 / mu;
    b[(n - 1, 1)] = -1.0 / mu;
    Ok((a, b))
}
