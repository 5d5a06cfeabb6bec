//! Rigid/flexible coupling coefficients of a lumped-mass model (NASA CR-169360 Chapter VI,
//! eqs 6.12–6.13) and the rigid-body modes computed from geometry and masses.
//!
//! `H_αβ⁽ⁿ⁾ = Σᵢ (ξ_α)ᵢ (φ_β⁽ⁿ⁾)ᵢ mᵢ` couples the rigid rotation to mode n, `L_αβ⁽ᵐⁿ⁾ = Σᵢ (φ_α⁽ᵐ⁾)ᵢ (φ_β⁽ⁿ⁾)ᵢ mᵢ`
//! couples modes m and n; the report evaluated them point by point in loops (its Fig. 6.2); here
//! they are matrix products over all modes at once (faer): 3 products of (3 × k)(k × N) for H
//! and 9 of (N × k)(k × N) for L, O(k N²) in all.

// Index loops mirror the tensor formulas (α, β = x, y, z); `!(x > t)` is true for NaN on purpose.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use serde::Serialize;

pub mod terms;

/// Errors of the coupling kernels.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError {
    /// No points.
    #[error("the mass model has no points")]
    Empty,
    /// Shapes that do not fit.
    #[error("{what}: expected {expected}, found {found}")]
    Shape {
        /// Which operand.
        what: &'static str,
        /// Expected.
        expected: String,
        /// Found.
        found: String,
    },
    /// A NaN/Inf coordinate, mass or mode-shape entry.
    #[error("{what} {index} (0-based) is not finite")]
    NonFinite {
        /// Which operand.
        what: &'static str,
        /// 0-based index (point, or row of the mode matrix).
        index: usize,
    },
    /// A mass that is negative or zero.
    #[error("mass {index} (0-based) = {value} must be > 0")]
    BadMass {
        /// 0-based point.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The points are collinear (or one point): a rotation about the line moves no mass.
    #[error("the inertia about a principal axis is zero to working precision ({moment:e} of {largest:e}): the points are collinear or coincide, so a rigid rotation mode about that axis does not exist")]
    Degenerate {
        /// The smallest principal moment.
        moment: f64,
        /// The largest.
        largest: f64,
    },
}

/// Lumped masses at points (coordinates ξ in the body axes, any consistent units).
#[derive(Clone, Debug, Serialize)]
pub struct MassPoints {
    /// Coordinates.
    pub coords: Vec<[f64; 3]>,
    /// Masses.
    pub masses: Vec<f64>,
}

impl MassPoints {
    /// Validated masses at points.
    ///
    /// # Errors
    /// [`CouplingError::Empty`], [`CouplingError::Shape`], [`CouplingError::NonFinite`],
    /// [`CouplingError::BadMass`].
    pub fn new(coords: Vec<[f64; 3]>, masses: Vec<f64>) -> Result<Self, CouplingError> {
        if coords.is_empty() {
            return Err(CouplingError::Empty);
        }
        if masses.len() != coords.len() {
            return Err(CouplingError::Shape {
                what: "masses",
                expected: format!("{} (one per point)", coords.len()),
                found: format!("{}", masses.len()),
            });
        }
        if let Some(i) = coords.iter().position(|c| c.iter().any(|x| !x.is_finite())) {
            return Err(CouplingError::NonFinite {
                what: "coordinate of point",
                index: i,
            });
        }
        for (i, &m) in masses.iter().enumerate() {
            if !m.is_finite() {
                return Err(CouplingError::NonFinite {
                    what: "mass",
                    index: i,
                });
            }
            if m <= 0.0 {
                return Err(CouplingError::BadMass { index: i, value: m });
            }
        }
        Ok(MassPoints { coords, masses })
    }

    /// Total mass.
    pub fn total(&self) -> f64 {
        self.masses.iter().sum()
    }

    /// Centre of mass.
    pub fn center(&self) -> [f64; 3] {
        let m = self.total();
        let mut c = [0.0; 3];
        for (x, w) in self.coords.iter().zip(&self.masses) {
            for a in 0..3 {
                c[a] += w * x[a] / m;
            }
        }
        c
    }

    /// Inertia tensor about the centre of mass, `I = Σ m (|r|² 𝟙 − r rᵀ)`.
    pub fn inertia(&self) -> [[f64; 3]; 3] {
        let c = self.center();
        let mut s = [[0.0; 3]; 3];
        for (x, w) in self.coords.iter().zip(&self.masses) {
            let r = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
            for a in 0..3 {
                for b in 0..3 {
                    s[a][b] += w * r[a] * r[b];
                }
            }
        }
        let tr = s[0][0] + s[1][1] + s[2][2];
        let mut i = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                i[a][b] = if a == b { tr } else { 0.0 } - s[a][b];
            }
        }
        i
    }
}

/// Mode shapes at the points: translational components only (the rotational dof of a
/// finite-element model carry no lumped mass here), `rows = 3 × points` (row `3i + β` is
/// component β at point i), one column per mode.
#[derive(Clone, Debug)]
pub struct ModeShapes {
    /// The matrix.
    pub phi: Mat<f64>,
}

impl ModeShapes {
    /// Validated shapes for `points` points.
    ///
    /// # Errors
    /// [`CouplingError::Shape`], [`CouplingError::NonFinite`].
    pub fn new(phi: Mat<f64>, points: usize) -> Result<Self, CouplingError> {
        if phi.nrows() != 3 * points {
            return Err(CouplingError::Shape {
                what: "mode shapes",
                expected: format!("{} rows (3 per point)", 3 * points),
                found: format!("{} rows", phi.nrows()),
            });
        }
        for j in 0..phi.ncols() {
            for i in 0..phi.nrows() {
                if !phi[(i, j)].is_finite() {
                    return Err(CouplingError::NonFinite {
                        what: "mode-shape row",
                        index: i,
                    });
                }
            }
        }
        Ok(ModeShapes { phi })
    }

    /// Modes.
    pub fn count(&self) -> usize {
        self.phi.ncols()
    }

    /// Component β (0, 1, 2) at every point: k × N.
    fn component(&self, beta: usize) -> Mat<f64> {
        let k = self.phi.nrows() / 3;
        Mat::from_fn(k, self.phi.ncols(), |i, n| self.phi[(3 * i + beta, n)])
    }
}

fn check(points: &MassPoints, modes: &ModeShapes) -> Result<(), CouplingError> {
    if modes.phi.nrows() != 3 * points.coords.len() {
        return Err(CouplingError::Shape {
            what: "mode shapes",
            expected: format!("{} rows (3 per point)", 3 * points.coords.len()),
            found: format!("{} rows", modes.phi.nrows()),
        });
    }
    Ok(())
}

/// `H_αβ⁽ⁿ⁾` (eq 6.12) for every mode: `out[n][α][β]`, coordinates ξ as given (the report's are
/// about the undeformed centre of mass, along the principal axes).
///
/// # Complexity
/// Three (3 × k)(k × N) products: O(k N).
///
/// # Errors
/// [`CouplingError::Shape`].
pub fn first_moment_coefficients(
    points: &MassPoints,
    modes: &ModeShapes,
) -> Result<Vec<[[f64; 3]; 3]>, CouplingError> {
    check(points, modes)?;
    let k = points.coords.len();
    let nm = modes.count();
    // Wᵀ = (diag(m) Ξ)ᵀ, 3 × k
    let wt = Mat::<f64>::from_fn(3, k, |a, i| points.masses[i] * points.coords[i][a]);
    let mut out = vec![[[0.0; 3]; 3]; nm];
    let mut h = Mat::<f64>::zeros(3, nm);
    for beta in 0..3 {
        let pb = modes.component(beta);
        matmul(
            h.as_mut(),
            Accum::Replace,
            wt.as_ref(),
            pb.as_ref(),
            1.0,
            Par::Seq,
        );
        for (n, o) in out.iter_mut().enumerate() {
            for a in 0..3 {
                o[a][beta] = h[(a, n)];
            }
        }
    }
    Ok(out)
}

/// `L_αβ⁽ᵐⁿ⁾` (eq 6.13) for every pair of modes: `l[α][β]` is the N × N matrix over (m, n).
#[derive(Clone, Debug)]
pub struct ModalCoupling {
    /// `l[α][β][(m, n)]`.
    pub l: [[Mat<f64>; 3]; 3],
}

impl ModalCoupling {
    /// The 3 × 3 tensor of a pair (m, n).
    pub fn pair(&self, m: usize, n: usize) -> [[f64; 3]; 3] {
        let mut t = [[0.0; 3]; 3];
        for (a, row) in t.iter_mut().enumerate() {
            for (b, v) in row.iter_mut().enumerate() {
                *v = self.l[a][b][(m, n)];
            }
        }
        t
    }

    /// `trace L⁽ᵐⁿ⁾ = Σᵢ mᵢ φ⁽ᵐ⁾ᵢ·φ⁽ⁿ⁾ᵢ`: the modal mass matrix of the translational part
    /// (N × N).
    pub fn trace(&self) -> Mat<f64> {
        let n = self.l[0][0].nrows();
        Mat::from_fn(n, n, |m, k| (0..3).map(|a| self.l[a][a][(m, k)]).sum())
    }

    /// The `count` largest `|L_αβ⁽ᵐⁿ⁾|` with m ≠ n, largest first: the strongest couplings
    /// between different modes. O(9 N² log N²).
    pub fn largest_intermodal(&self, count: usize) -> Vec<CouplingEntry> {
        let nm = self.l[0][0].nrows();
        let mut entries = Vec::with_capacity(9 * nm * nm.saturating_sub(1));
        for m in 0..nm {
            for n in (0..nm).filter(|&n| n != m) {
                for alpha in 0..3 {
                    for beta in 0..3 {
                        entries.push(CouplingEntry {
                            m,
                            n,
                            alpha,
                            beta,
                            value: self.l[alpha][beta][(m, n)],
                        });
                    }
                }
            }
        }
        entries.sort_by(|x, y| y.value.abs().total_cmp(&x.value.abs()));
        entries.truncate(count);
        entries
    }
}

/// The mass properties of a lumped-mass model with its coupling coefficients H (eq 6.12) and L
/// (eq 6.13), as [`coefficients`] returns them.
#[derive(Clone, Debug, Serialize)]
pub struct CouplingOutcome {
    /// Mass points.
    pub points: usize,
    /// Modes.
    pub modes: usize,
    /// Total mass (units of the masses).
    pub total_mass: f64,
    /// Centre of mass.
    pub center: [f64; 3],
    /// Inertia tensor about the centre of mass.
    pub inertia: [[f64; 3]; 3],
    /// H⁽ⁿ⁾ per mode, `h[n][α][β]` (eq 6.12), coordinates as given.
    pub h: Vec<[[f64; 3]; 3]>,
    /// trace L⁽ᵐⁿ⁾ = Σ mᵢ φ⁽ᵐ⁾·φ⁽ⁿ⁾ (the modal mass matrix of the translational part).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub l_trace: Mat<f64>,
    /// The largest |L_αβ⁽ᵐⁿ⁾| with m ≠ n (up to 10): the strongest intra-modal couplings.
    pub largest_intermodal: Vec<CouplingEntry>,
}

/// H and L of a lumped-mass model with its total mass, centre of mass and inertia, and the ten
/// strongest couplings between different modes. O(k N²) (see [`modal_coupling_coefficients`]).
///
/// # Errors
/// As [`first_moment_coefficients`] and [`modal_coupling_coefficients`].
pub fn coefficients(
    points: &MassPoints,
    shapes: &ModeShapes,
) -> Result<CouplingOutcome, CouplingError> {
    let h = first_moment_coefficients(points, shapes)?;
    let l = modal_coupling_coefficients(points, shapes)?;
    Ok(CouplingOutcome {
        points: points.coords.len(),
        modes: shapes.count(),
        total_mass: points.total(),
        center: points.center(),
        inertia: points.inertia(),
        h,
        l_trace: l.trace(),
        largest_intermodal: l.largest_intermodal(10),
    })
}

/// One coefficient `L_αβ⁽ᵐⁿ⁾` (see [`ModalCoupling::largest_intermodal`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CouplingEntry {
    /// Mode m (0-based).
    pub m: usize,
    /// Mode n (0-based).
    pub n: usize,
    /// α (0 = x, 1 = y, 2 = z).
    pub alpha: usize,
    /// β.
    pub beta: usize,
    /// L_αβ⁽ᵐⁿ⁾.
    pub value: f64,
}

/// `L_αβ⁽ᵐⁿ⁾` (eq 6.13) for all pairs, as nine products `Φ_αᵀ diag(m) Φ_β`.
///
/// # Complexity
/// O(9 k N²).
///
/// # Errors
/// [`CouplingError::Shape`].
pub fn modal_coupling_coefficients(
    points: &MassPoints,
    modes: &ModeShapes,
) -> Result<ModalCoupling, CouplingError> {
    check(points, modes)?;
    let nm = modes.count();
    let comps: Vec<Mat<f64>> = (0..3).map(|b| modes.component(b)).collect();
    let weighted: Vec<Mat<f64>> = comps
        .iter()
        .map(|c| Mat::from_fn(c.nrows(), c.ncols(), |i, n| points.masses[i] * c[(i, n)]))
        .collect();
    let mk = |a: usize, b: usize| {
        let mut out = Mat::<f64>::zeros(nm, nm);
        matmul(
            out.as_mut(),
            Accum::Replace,
            comps[a].as_ref().transpose(),
            weighted[b].as_ref(),
            1.0,
            Par::Seq,
        );
        out
    };
    Ok(ModalCoupling {
        l: [
            [mk(0, 0), mk(0, 1), mk(0, 2)],
            [mk(1, 0), mk(1, 1), mk(1, 2)],
            [mk(2, 0), mk(2, 1), mk(2, 2)],
        ],
    })
}

/// The six rigid-body modes of a lumped-mass model, mass-normalised (Σ mᵢ φᵢ·φᵢ = 1).
#[derive(Clone, Debug)]
pub struct RigidModes {
    /// Centre of mass.
    pub center: [f64; 3],
    /// Principal moments of inertia about the centre of mass (ascending).
    pub moments: [f64; 3],
    /// Principal axes (columns, right-handed).
    pub axes: [[f64; 3]; 3],
    /// Modes 0–2: translations along the principal axes, 3–5: rotations about them.
    pub shapes: ModeShapes,
}

/// Rigid-body modes from geometry and masses: translations `φᵢ = e/√M` and rotations about the
/// principal axes through the centre of mass `φᵢ = e × (xᵢ − c)/√J_e` (the symmetric
/// eigenproblem of the 3 × 3 inertia tensor, nalgebra).
///
/// # Errors
/// [`CouplingError::Degenerate`] for collinear or coincident points (a principal moment below
/// 1e-12 of the largest).
pub fn rigid_body_modes(points: &MassPoints) -> Result<RigidModes, CouplingError> {
    let c = points.center();
    let it = points.inertia();
    let m = nalgebra::Matrix3::from_fn(|a, b| it[a][b]);
    let eig = nalgebra::SymmetricEigen::new(m);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&p, &q| eig.eigenvalues[p].total_cmp(&eig.eigenvalues[q]));
    let moments = [
        eig.eigenvalues[order[0]],
        eig.eigenvalues[order[1]],
        eig.eigenvalues[order[2]],
    ];
    if !(moments[0] > 1e-12 * moments[2]) {
        return Err(CouplingError::Degenerate {
            moment: moments[0],
            largest: moments[2],
        });
    }
    let mut axes = [[0.0; 3]; 3];
    for (j, &o) in order.iter().enumerate() {
        for a in 0..3 {
            axes[a][j] = eig.eigenvectors[(a, o)];
        }
    }
    // right-handed: e2 = e0 × e1
    let e0 = [axes[0][0], axes[1][0], axes[2][0]];
    let e1 = [axes[0][1], axes[1][1], axes[2][1]];
    let e2 = cross(e0, e1);
    for a in 0..3 {
        axes[a][2] = e2[a];
    }
    let k = points.coords.len();
    let total = points.total();
    let mut phi = Mat::<f64>::zeros(3 * k, 6);
    for i in 0..k {
        let r = [
            points.coords[i][0] - c[0],
            points.coords[i][1] - c[1],
            points.coords[i][2] - c[2],
        ];
        for j in 0..3 {
            let e = [axes[0][j], axes[1][j], axes[2][j]];
            let rot = cross(e, r);
            for a in 0..3 {
                phi[(3 * i + a, j)] = e[a] / total.sqrt();
                phi[(3 * i + a, 3 + j)] = rot[a] / moments[j].sqrt();
            }
        }
    }
    Ok(RigidModes {
        center: c,
        moments,
        axes,
        shapes: ModeShapes { phi },
    })
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub use crate::model::geometry::ring;

/// `MatRef` accessor for benches and tests: the H tensor of mode n as a 3 × 3 faer matrix.
pub fn tensor(t: &[[f64; 3]; 3]) -> Mat<f64> {
    Mat::from_fn(3, 3, |a, b| t[a][b])
}
