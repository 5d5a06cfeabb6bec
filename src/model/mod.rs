//! System models: second-order structural equations to first-order state space, and the modal
//! form of finite-element models (NASA CR-169360 Chapter III eqs 8–11, Chapter V eqs 5.1–5.4).

pub mod geometry;
mod modal;

pub use modal::{Dof, GridDof, ModalData, DOF_PER_POINT};

use faer::{Mat, MatRef, Side};

use crate::linalg::check_finite;

/// Errors of the model builders.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// Operands of inconsistent shapes.
    #[error("{what}: expected {expected}, found {found}")]
    Shape {
        /// Which operand.
        what: &'static str,
        /// Expected shape.
        expected: String,
        /// Given shape.
        found: String,
    },
    /// A NaN/Inf entry.
    #[error(transparent)]
    Linalg(#[from] crate::linalg::LinalgError),
    /// The mass matrix cannot be inverted as a mass matrix must be.
    #[error("mass matrix is not symmetric positive definite: {why}")]
    MassNotPositiveDefinite {
        /// What the check or the factorisation found.
        why: String,
    },
    /// A grid point's degree of freedom that does not parse (`GRID:DOF`, dof 1–6 or T1…R3).
    #[error("'{text}': {why}")]
    BadGridDof {
        /// The text as given (an excerpt).
        text: String,
        /// What is wrong.
        why: &'static str,
    },
    /// A modal mass or frequency out of range.
    #[error("mode {mode} (0-based): {what}")]
    BadMode {
        /// The mode.
        mode: usize,
        /// What is wrong.
        what: String,
    },
}

/// A first-order pair `ẋ = A x + B u`.
#[derive(Clone, Debug)]
pub struct StatePair {
    /// The state matrix.
    pub a: Mat<f64>,
    /// The input matrix.
    pub b: Mat<f64>,
}

/// First-order form of `M ẍ + D ẋ + K x = B_p u` (Chapter III eqs 9–11):
/// `Ā = [0 I; −M⁻¹K −M⁻¹D]`, `B̄ = [0; M⁻¹B_p]`, states `[x; ẋ]`.
///
/// # Algorithm
/// Cholesky factorisation of `M` (faer), then triangular solves for `M⁻¹[K D B_p]`;
/// O(n³ + n² m).
///
/// # Numerical behaviour
/// The solves are backward stable; the error in `M⁻¹K` grows with `cond(M)`. `M` is checked
/// for symmetry to `n · ε · ‖M‖_max` (a mass matrix is symmetric; a non-symmetric input is a data
/// error rather than something to symmetrise silently).
///
/// # Errors
/// [`ModelError::Shape`], [`ModelError::Linalg`] (NaN/Inf, naming the entry),
/// [`ModelError::MassNotPositiveDefinite`] (singular, indefinite or non-symmetric `M`).
///
/// # Examples
/// ```
/// use flexspace::model::second_order_to_state_space;
/// let m = faer::mat![[4.0]];
/// let d = faer::mat![[0.0]];
/// let k = faer::mat![[16.0]];
/// let bp = faer::mat![[4.0]];
/// let s = second_order_to_state_space(m.as_ref(), d.as_ref(), k.as_ref(), bp.as_ref()).unwrap();
/// assert_eq!(s.a[(1, 0)], -4.0);
/// assert_eq!(s.a[(0, 1)], 1.0);
/// assert_eq!(s.b[(1, 0)], 1.0);
/// ```
pub fn second_order_to_state_space(
    m: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
    bp: MatRef<'_, f64>,
) -> Result<StatePair, ModelError> {
    let n = m.nrows();
    let sq = |what: &'static str, x: MatRef<'_, f64>| {
        if x.nrows() != n || x.ncols() != n {
            Err(ModelError::Shape {
                what,
                expected: format!("{n} x {n}"),
                found: format!("{} x {}", x.nrows(), x.ncols()),
            })
        } else {
            Ok(())
        }
    };
    sq("mass matrix M", m)?;
    sq("damping matrix D", d)?;
    sq("stiffness matrix K", k)?;
    if bp.nrows() != n {
        return Err(ModelError::Shape {
            what: "input matrix B_p",
            expected: format!("{n} rows"),
            found: format!("{} rows", bp.nrows()),
        });
    }
    check_finite(m, "mass matrix M")?;
    check_finite(d, "damping matrix D")?;
    check_finite(k, "stiffness matrix K")?;
    check_finite(bp, "input matrix B_p")?;
    let mmax = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)].abs())
        .fold(0.0, f64::max);
    let sym_tol = n as f64 * f64::EPSILON * mmax;
    for i in 0..n {
        for j in 0..i {
            if (m[(i, j)] - m[(j, i)]).abs() > sym_tol {
                return Err(ModelError::MassNotPositiveDefinite {
                    why: format!(
                        "M({i},{j}) = {} but M({j},{i}) = {} (0-based)",
                        m[(i, j)],
                        m[(j, i)]
                    ),
                });
            }
        }
    }
    let p = bp.ncols();
    let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
    let mut b = Mat::<f64>::zeros(2 * n, p);
    if n > 0 {
        let llt = m
            .llt(Side::Lower)
            .map_err(|e| ModelError::MassNotPositiveDefinite {
                why: format!("Cholesky failed: {e:?}"),
            })?;
        use faer::linalg::solvers::Solve;
        let mk = llt.solve(k);
        let md = llt.solve(d);
        let mb = llt.solve(bp);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -md[(i, j)];
            }
            for j in 0..p {
                b[(n + i, j)] = mb[(i, j)];
            }
        }
    }
    Ok(StatePair { a, b })
}

/// The modal state pair of eqs 5.3–5.4: `A = [0 I; −diag(ωᵢ²) 0]`, `B = [0; diag(1/mᵢ) φᵀB_c]`,
/// states `[q; q̇]`, from modal masses `mᵢ > 0`, frequencies `ωᵢ ≥ 0` (rad/s; 0 for rigid-body
/// modes, so `Kᵢ/mᵢ = ωᵢ²`) and the `m × p` modal input matrix `φᵀB_c`.
///
/// O(m² + m p).
///
/// # Errors
/// [`ModelError::BadMode`] for a non-positive or non-finite mass or a negative/non-finite
/// frequency, [`ModelError::Shape`] for inconsistent lengths, [`ModelError::Linalg`] for NaN/Inf
/// in `φᵀB_c`.
pub fn modal_state_space(
    modal_masses: &[f64],
    frequencies: &[f64],
    phi_t_bc: MatRef<'_, f64>,
) -> Result<StatePair, ModelError> {
    let m = modal_masses.len();
    if frequencies.len() != m || phi_t_bc.nrows() != m {
        return Err(ModelError::Shape {
            what: "modal data",
            expected: format!("{m} frequencies and {m} rows of phi^T B_c"),
            found: format!(
                "{} frequencies, {} rows",
                frequencies.len(),
                phi_t_bc.nrows()
            ),
        });
    }
    check_finite(phi_t_bc, "phi^T B_c")?;
    for (i, (&mi, &wi)) in modal_masses.iter().zip(frequencies).enumerate() {
        if !(mi.is_finite() && mi > 0.0) {
            return Err(ModelError::BadMode {
                mode: i,
                what: format!("modal mass {mi} must be finite and > 0"),
            });
        }
        if !(wi.is_finite() && wi >= 0.0) {
            return Err(ModelError::BadMode {
                mode: i,
                what: format!("frequency {wi} must be finite and >= 0"),
            });
        }
    }
    let p = phi_t_bc.ncols();
    let mut a = Mat::<f64>::zeros(2 * m, 2 * m);
    let mut b = Mat::<f64>::zeros(2 * m, p);
    for i in 0..m {
        a[(i, m + i)] = 1.0;
        a[(m + i, i)] = -frequencies[i] * frequencies[i];
        for j in 0..p {
            b[(m + i, j)] = phi_t_bc[(i, j)] / modal_masses[i];
        }
    }
    Ok(StatePair { a, b })
}
