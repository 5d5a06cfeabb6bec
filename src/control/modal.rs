//! Decoupling control laws and control spillover (NASA CR-169360 Chapter II §IV eqs 1–5): the
//! state-feedback decoupling of eqs 1–2, the independent modal space control of eqs 3–5 mapped
//! back to actuator commands, and the closed loop of a truncated-model controller applied to the
//! full modal model.

// `!(x > t)` is deliberate throughout: it is true for NaN, which must fail the test.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use faer::{c64, Mat, MatRef, Side};
use serde::Serialize;

use super::{pseudo_inverse, ControlError};
use crate::linalg::{check_finite, dense_eigenvalues, first_asymmetry, max_abs, LinalgError};

/// The closed-loop behaviour requested of one mode (or coordinate):
/// `q̈ + 2ζω q̇ + ω² q = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModeTarget {
    /// Damping ratio ζ ≥ 0 (0.2 = 20 % of critical damping).
    pub damping_ratio: f64,
    /// Closed-loop natural frequency ω > 0 (rad/s); `None` keeps the open-loop frequency
    /// (needed for rigid modes, whose open-loop frequency is zero, and for coordinates).
    pub frequency: Option<f64>,
}

impl ModeTarget {
    /// ζ with the open-loop frequency kept.
    pub fn damping(damping_ratio: f64) -> Self {
        ModeTarget {
            damping_ratio,
            frequency: None,
        }
    }
    /// ζ and ω.
    pub fn new(damping_ratio: f64, frequency: f64) -> Self {
        ModeTarget {
            damping_ratio,
            frequency: Some(frequency),
        }
    }
}

/// Damping ratio of an eigenvalue, `−Re λ / |λ|` (1 for λ = 0, which has no oscillation).
pub fn damping_ratio(z: c64) -> f64 {
    let r = z.norm();
    if r == 0.0 {
        1.0
    } else {
        -z.re / r
    }
}

/// The eigenvalues of `s² + 2ζω s + ω²`, the upper-half-plane (or larger) one first.
fn target_roots(zeta: f64, omega: f64) -> [c64; 2] {
    if zeta < 1.0 {
        let d = omega * (1.0 - zeta * zeta).sqrt();
        [c64::new(-zeta * omega, d), c64::new(-zeta * omega, -d)]
    } else {
        let d = omega * (zeta * zeta - 1.0).sqrt();
        [
            c64::new(-zeta * omega + d, 0.0),
            c64::new(-zeta * omega - d, 0.0),
        ]
    }
}

fn check_target(i: usize, t: &ModeTarget) -> Result<(), ControlError> {
    if !(t.damping_ratio.is_finite() && t.damping_ratio >= 0.0) {
        return Err(ControlError::BadTarget {
            index: i,
            what: "damping_ratio",
            value: t.damping_ratio,
            why: "it must be finite and >= 0",
        });
    }
    if let Some(w) = t.frequency {
        if !(w.is_finite() && w > 0.0) {
            return Err(ControlError::BadTarget {
                index: i,
                what: "frequency",
                value: w,
                why: "it must be finite and > 0",
            });
        }
    }
    Ok(())
}

/// ω² (ascending), φ (columns), and the Cholesky factor L of M.
type Modes = (Vec<f64>, Mat<f64>, Mat<f64>);

/// Mass-normalised modes of `M q̈ + K q = 0`: `Kφ = ω²Mφ`, `φᵀMφ = I`, ascending ω²
/// (signed: a negative value is an unstable, statically divergent mode). Cholesky `M = LLᵀ`,
/// the symmetric eigenproblem of `L⁻¹KL⁻ᵀ` (faer), `φ = L⁻ᵀV`: O(n³). Returns L too (for
/// later solves with M).
fn modes(m: MatRef<'_, f64>, k: MatRef<'_, f64>) -> Result<Modes, ControlError> {
    let n = m.nrows();
    let scale = max_abs(m).max(f64::MIN_POSITIVE);
    if let Some((row, col)) = first_asymmetry(m, n as f64 * f64::EPSILON * scale) {
        return Err(ControlError::NotSymmetric {
            what: "mass matrix M",
            row,
            col,
            a: m[(row, col)],
            b: m[(col, row)],
        });
    }
    let ks = max_abs(k).max(f64::MIN_POSITIVE);
    if let Some((row, col)) = first_asymmetry(k, n as f64 * f64::EPSILON * ks) {
        return Err(ControlError::NotSymmetric {
            what: "stiffness matrix K",
            row,
            col,
            a: k[(row, col)],
            b: k[(col, row)],
        });
    }
    let llt = m
        .llt(Side::Lower)
        .map_err(|e| ControlError::NotPositiveDefinite {
            what: "mass matrix M",
            why: format!("{e:?}"),
        })?;
    let l = llt.L().to_owned();
    // C = L⁻¹ K L⁻ᵀ by two triangular solves
    let linv_k = solve_lower(&l, k.to_owned());
    let c = solve_lower(&l, linv_k.transpose().to_owned());
    let c = Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let eig = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| LinalgError::NoConvergence {
            what: "symmetric eigenvalue iteration",
            block: None,
        })?;
    let lam: Vec<f64> = (0..n).map(|i| eig.S()[i]).collect();
    let v = eig.U().to_owned();
    // φ = L⁻ᵀ V: solve Lᵀ φ = V
    let phi = solve_upper_t(&l, v);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&p, &q| lam[p].total_cmp(&lam[q]));
    let lam_sorted = order.iter().map(|&p| lam[p]).collect();
    let phi_sorted = Mat::from_fn(n, n, |i, j| phi[(i, order[j])]);
    Ok((lam_sorted, phi_sorted, l))
}

/// `L⁻ᵀ rhs` by faer's triangular solve.
fn solve_upper_t(l: &Mat<f64>, mut rhs: Mat<f64>) -> Mat<f64> {
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.as_ref().transpose(),
        rhs.as_mut(),
        faer::Par::Seq,
    );
    rhs
}

/// `L⁻¹ rhs` by faer's triangular solve.
fn solve_lower(l: &Mat<f64>, mut rhs: Mat<f64>) -> Mat<f64> {
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(
        l.as_ref(),
        rhs.as_mut(),
        faer::Par::Seq,
    );
    rhs
}

/// The independent modal space controller of eqs 3–5 and its evidence.
#[derive(Clone, Debug, Serialize)]
pub struct ModalDecouplingOutcome {
    /// Open-loop ω² of the retained modes (ascending; ≈ 0 for rigid modes).
    pub open_loop_omega_squared: Vec<f64>,
    /// Closed-loop natural frequencies used (rad/s).
    pub target_frequencies: Vec<f64>,
    /// Requested damping ratios.
    pub target_damping: Vec<f64>,
    /// Modal position gains gᵢ = ωᵢ,c² − ωᵢ² (modal force −gᵢqᵢ).
    pub modal_position_gains: Vec<f64>,
    /// Modal rate gains hᵢ = 2ζᵢωᵢ,c (modal force −hᵢq̇ᵢ).
    pub modal_rate_gains: Vec<f64>,
    /// u = −G_p Z − G_v Ż: G_p (m × n).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub position_gain: Mat<f64>,
    /// G_v (m × n).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub rate_gain: Mat<f64>,
    /// Whether the actuators realise the modal forces exactly (φᵀE of full row rank r).
    pub exact: bool,
    /// Rank of the modal input matrix φᵣᵀE.
    pub modal_input_rank: usize,
    /// Eigenvalues of the whole closed loop `M Z̈ + K Z = −E(G_p Z + G_v Ż)` (2n).
    #[serde(serialize_with = "crate::linalg::serialize_pairs")]
    pub closed_loop_eigenvalues: Vec<c64>,
    /// Per retained mode, the closed-loop eigenvalue nearest its target (upper half plane).
    #[serde(serialize_with = "crate::linalg::serialize_pairs")]
    pub achieved: Vec<c64>,
    /// Damping ratio of `achieved`.
    pub achieved_damping: Vec<f64>,
    /// |achieved − target| per retained mode.
    pub target_errors: Vec<f64>,
}

/// Modal decoupling (NASA CR-169360 Chapter II §IV eqs 3–5): for `M Z̈ + K Z = E u`, transform
/// to mass-normalised modal coordinates `Z = φq` (`q̈ᵢ + ωᵢ² qᵢ = (φᵀE u)ᵢ`), choose for each of
/// the first r modes the modal force `F′ᵢ = −gᵢqᵢ − hᵢq̇ᵢ` with `gᵢ = ωc² − ωᵢ²`, `hᵢ = 2ζωc` so
/// that mode i closes at damping ratio ζ and frequency ωc (`targets[i]`), and command the
/// actuators with `u = (φᵣᵀE)⁺ F′` — the report's `U = B⁻¹(φᵀ)⁻¹F′` when `φᵣᵀE` is square and
/// invertible. The modal states are read from the physical ones by the modal filter
/// `q = φᵣᵀ M Z`, so `u = −G_p Z − G_v Ż` with `G_p = (φᵣᵀE)⁺ diag(g) φᵣᵀM` and likewise G_v.
///
/// # When the modes decouple exactly
/// With `φᵣᵀE` of full row rank r (at least as many independent actuators as retained modes —
/// m = r is the report's case), `φᵣᵀE (φᵣᵀE)⁺ = I`: every retained mode closes at exactly its
/// target, whatever the actuator placement. With fewer (m < r), `u` is the least-squares
/// (minimum-norm) fit of the modal forces, the modes stay coupled, and the achieved eigenvalues
/// (returned, `exact = false`) differ from the targets. The unretained modes are driven by
/// `u` (control spillover) but not fed back (the modal filter sees only the retained ones), so
/// the closed loop is block triangular and they keep their open-loop eigenvalues.
///
/// Targets are given for modes 0..r in ascending order of frequency, rigid modes first;
/// `frequency: None` keeps the open-loop frequency (an error for a rigid mode, which has none).
///
/// # Complexity
/// O(n³): one Cholesky, one symmetric eigenproblem, and the 2n eigenvalues of the closed loop.
///
/// # Errors
/// [`ControlError`]: shapes, NaN/Inf, M not SPD, M or K not symmetric, a target count outside
/// 1..=n, a bad target, a rigid mode without a frequency, a retained mode no actuator reaches.
///
/// # References
/// NASA CR-169360 Chapter II §IV eqs 3–5; L. Meirovitch, H. Baruh, "Control of self-adjoint
/// distributed-parameter systems", J. Guidance 5 (1982) 60–66 (independent modal space control).
pub fn modal_decoupling(
    m: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
    e: MatRef<'_, f64>,
    targets: &[ModeTarget],
) -> Result<ModalDecouplingOutcome, ControlError> {
    let n = m.nrows();
    square(m, "mass matrix M")?;
    same_shape(k, n, n, "stiffness matrix K")?;
    if e.nrows() != n {
        return Err(ControlError::Shape {
            what: "actuator matrix E",
            expected: format!("{n} rows"),
            found: format!("{} rows", e.nrows()),
        });
    }
    check_finite(m, "mass matrix M")?;
    check_finite(k, "stiffness matrix K")?;
    check_finite(e, "actuator matrix E")?;
    let r = targets.len();
    if r == 0 || r > n {
        return Err(ControlError::TargetCount {
            available: n,
            found: r,
        });
    }
    for (i, t) in targets.iter().enumerate() {
        check_target(i, t)?;
    }
    let (lam, phi, l) = modes(m, k)?;
    let lam_scale = lam.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let rigid_tol = 1e3 * n as f64 * f64::EPSILON * lam_scale;
    let mut wc = Vec::with_capacity(r);
    for (i, t) in targets.iter().enumerate() {
        let w = match t.frequency {
            Some(w) => w,
            None if lam[i] > rigid_tol => lam[i].sqrt(),
            None => {
                return Err(ControlError::FrequencyNeeded {
                    index: i,
                    open_loop: lam[i].max(0.0).sqrt(),
                })
            }
        };
        wc.push(w);
    }
    let g: Vec<f64> = (0..r).map(|i| wc[i] * wc[i] - lam[i]).collect();
    let h: Vec<f64> = (0..r)
        .map(|i| 2.0 * targets[i].damping_ratio * wc[i])
        .collect();
    let phir = phi.as_ref().subcols(0, r);
    let bm = phir.transpose() * e; // r × m
    let bscale = crate::control::frobenius(bm.as_ref());
    for i in 0..r {
        let nrm = (0..e.ncols())
            .map(|j| bm[(i, j)].powi(2))
            .sum::<f64>()
            .sqrt();
        if !(nrm > 1e3 * n as f64 * f64::EPSILON * bscale) {
            return Err(ControlError::ModeNotActuated { mode: i, norm: nrm });
        }
    }
    let (bmp, rank) = pseudo_inverse(bm.as_ref(), None)?; // m × r
    let filter = phir.transpose() * m; // r × n
    let gp = &bmp * Mat::from_fn(r, n, |i, j| g[i] * filter[(i, j)]);
    let gv = &bmp * Mat::from_fn(r, n, |i, j| h[i] * filter[(i, j)]);
    // the whole closed loop, first order: [Z; Ż]' = [0 I; −M⁻¹(K + E G_p), −M⁻¹E G_v]
    // M⁻¹ = L⁻ᵀL⁻¹ with the factor modes() computed
    let kp = k + e * &gp;
    let kv = e * &gv;
    let mk = solve_upper_t(&l, solve_lower(&l, kp));
    let mv = solve_upper_t(&l, solve_lower(&l, kv));
    let acl = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mv[(i - n, j - n)],
    });
    let ev = dense_eigenvalues(acl.as_ref())?;
    let mut used = vec![false; ev.len()];
    let mut achieved = Vec::with_capacity(r);
    let mut errors = Vec::with_capacity(r);
    for i in 0..r {
        let t = target_roots(targets[i].damping_ratio, wc[i])[0];
        let (j, d) = ev
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .map(|(j, z)| (j, (*z - t).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap_or((0, f64::NAN));
        used[j] = true;
        achieved.push(ev[j]);
        errors.push(d);
    }
    Ok(ModalDecouplingOutcome {
        open_loop_omega_squared: lam[..r].to_vec(),
        target_frequencies: wc,
        target_damping: targets.iter().map(|t| t.damping_ratio).collect(),
        modal_position_gains: g,
        modal_rate_gains: h,
        position_gain: gp,
        rate_gain: gv,
        exact: rank == r,
        modal_input_rank: rank,
        achieved_damping: achieved.iter().map(|z| damping_ratio(*z)).collect(),
        closed_loop_eigenvalues: ev,
        achieved,
        target_errors: errors,
    })
}

fn square(a: MatRef<'_, f64>, what: &'static str) -> Result<(), ControlError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::NotSquare {
            what,
            nrows: a.nrows(),
            ncols: a.ncols(),
        }
        .into());
    }
    if a.nrows() == 0 {
        return Err(LinalgError::Empty { what }.into());
    }
    Ok(())
}

fn same_shape(
    a: MatRef<'_, f64>,
    r: usize,
    c: usize,
    what: &'static str,
) -> Result<(), ControlError> {
    if a.nrows() != r || a.ncols() != c {
        return Err(ControlError::Shape {
            what,
            expected: format!("{r} x {c}"),
            found: format!("{} x {}", a.nrows(), a.ncols()),
        });
    }
    Ok(())
}

/// The coordinate decoupling of eqs 1–2 and its evidence.
#[derive(Clone, Debug, Serialize)]
pub struct CoordinateDecouplingOutcome {
    /// K_r (m × c) of `U = K_r Ż + K_p Z`.
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub rate_gain: Mat<f64>,
    /// K_p (m × c).
    #[serde(serialize_with = "crate::linalg::serialize_rows")]
    pub position_gain: Mat<f64>,
    /// Whether `B` realises the decoupled closed loop exactly (rank B = c).
    pub exact: bool,
    /// Rank of B.
    pub input_rank: usize,
    /// Eigenvalues of the closed loop (2c).
    #[serde(serialize_with = "crate::linalg::serialize_pairs")]
    pub closed_loop_eigenvalues: Vec<c64>,
    /// `‖(D + BK_r) + 2ZΩ‖_F + ‖(E + BK_p) + Ω²‖_F`: zero when the closed loop is the
    /// requested diagonal one.
    pub decoupling_residual: f64,
}

/// State-feedback decoupling (NASA CR-169360 Chapter II §IV eqs 1–2): for
/// `Z̈ = D Ż + E Z + B U` with c coordinates (the report's r rigid plus n elastic ones), the
/// feedback `U = K_r Ż + K_p Z` with `K_r = B⁺(−2ZΩ − D)`, `K_p = B⁺(−Ω² − E)` makes
/// `D + BK_r = −2ZΩ` and `E + BK_p = −Ω²` diagonal: coordinate i closes as
/// `z̈ᵢ + 2ζᵢωᵢżᵢ + ωᵢ²zᵢ = 0`. Every target needs its frequency.
///
/// # Exactness
/// As the report says, the number of actuators must equal the number of coordinates (B square
/// and invertible) to avoid pseudo-inverses. With rank B = c (more actuators allowed) the
/// decoupling is exact; with fewer, `B⁺` gives the least-squares gains, `exact = false`, and the
/// residual and eigenvalues returned show how far the closed loop is from the request.
///
/// # Complexity
/// O(c³ + c² m).
///
/// # Errors
/// Shapes, NaN/Inf, a target count other than c, a bad target or a missing frequency.
pub fn state_feedback_decoupling(
    d: MatRef<'_, f64>,
    e: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    targets: &[ModeTarget],
) -> Result<CoordinateDecouplingOutcome, ControlError> {
    let c = d.nrows();
    square(d, "damping-like matrix D")?;
    same_shape(e, c, c, "stiffness-like matrix E")?;
    if b.nrows() != c {
        return Err(ControlError::Shape {
            what: "input matrix B",
            expected: format!("{c} rows"),
            found: format!("{} rows", b.nrows()),
        });
    }
    check_finite(d, "damping-like matrix D")?;
    check_finite(e, "stiffness-like matrix E")?;
    check_finite(b, "input matrix B")?;
    if targets.len() != c {
        return Err(ControlError::TargetCount {
            available: c,
            found: targets.len(),
        });
    }
    let mut w = Vec::with_capacity(c);
    for (i, t) in targets.iter().enumerate() {
        check_target(i, t)?;
        w.push(t.frequency.ok_or(ControlError::FrequencyNeeded {
            index: i,
            open_loop: f64::NAN,
        })?);
    }
    let (bp, rank) = pseudo_inverse(b, None)?;
    let rd = Mat::from_fn(c, c, |i, j| {
        -d[(i, j)]
            - if i == j {
                2.0 * targets[i].damping_ratio * w[i]
            } else {
                0.0
            }
    });
    let re = Mat::from_fn(c, c, |i, j| {
        -e[(i, j)] - if i == j { w[i] * w[i] } else { 0.0 }
    });
    let kr = &bp * &rd;
    let kp = &bp * &re;
    let dc = d + b * &kr;
    let ec = e + b * &kp;
    let res_d = crate::control::frobenius(
        Mat::from_fn(c, c, |i, j| {
            dc[(i, j)]
                + if i == j {
                    2.0 * targets[i].damping_ratio * w[i]
                } else {
                    0.0
                }
        })
        .as_ref(),
    );
    let res_e = crate::control::frobenius(
        Mat::from_fn(c, c, |i, j| {
            ec[(i, j)] + if i == j { w[i] * w[i] } else { 0.0 }
        })
        .as_ref(),
    );
    let acl = Mat::from_fn(2 * c, 2 * c, |i, j| match (i < c, j < c) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - c == i)),
        (false, true) => ec[(i - c, j)],
        (false, false) => dc[(i - c, j - c)],
    });
    let ev = dense_eigenvalues(acl.as_ref())?;
    Ok(CoordinateDecouplingOutcome {
        rate_gain: kr,
        position_gain: kp,
        exact: rank == c,
        input_rank: rank,
        closed_loop_eigenvalues: ev,
        decoupling_residual: res_d + res_e,
    })
}

/// A modal model for spillover analysis: `q̈ᵢ + 2ζᵢωᵢq̇ᵢ + ωᵢ²qᵢ = (Φᵀ E u)ᵢ`, sensors
/// `y = C Φ q` (displacements; the rates ẏ are read at the same points).
#[derive(Clone, Copy, Debug)]
pub struct ModalModel<'a> {
    /// Modal frequencies ωᵢ ≥ 0 (rad/s), N modes, the controller's modes first.
    pub frequencies: &'a [f64],
    /// Open-loop modal damping ratios ζᵢ ≥ 0 (structures: 0 to a few per cent).
    pub damping: &'a [f64],
    /// Modal input matrix Φᵀ E (N × m).
    pub modal_input: MatRef<'a, f64>,
    /// Modal output matrix C Φ (p × N): sensor readings of each mode.
    pub modal_output: MatRef<'a, f64>,
}

/// One closed-loop eigenvalue of a spillover analysis.
#[derive(Clone, Debug, Serialize)]
pub struct SpilloverPole {
    /// The eigenvalue.
    #[serde(serialize_with = "crate::linalg::serialize_pair")]
    pub eigenvalue: c64,
    /// The mode (0-based) with the largest share of the eigenvector's modal displacements.
    pub mode: usize,
    /// That share, `|qₘₒ𝒹ₑ| / ‖q‖` (1: a pure mode).
    pub participation: f64,
    /// Whether that mode is a residual (unmodelled) one.
    pub residual: bool,
    /// The mode's open-loop eigenvalue (upper half plane).
    #[serde(serialize_with = "crate::linalg::serialize_pair")]
    pub open_loop: c64,
    /// `"stable"`, `"marginal"` (|Re λ| ≤ tolerance) or `"unstable"`.
    pub stability: &'static str,
}

/// The outcome of [`spillover`].
#[derive(Clone, Debug, Serialize)]
pub struct SpilloverOutcome {
    /// Modes the controller was designed on.
    pub retained: usize,
    /// Modes in the full model.
    pub modes: usize,
    /// Eigenvalues of the design model's closed loop (the first r modes only).
    #[serde(serialize_with = "crate::linalg::serialize_pairs")]
    pub design_eigenvalues: Vec<c64>,
    /// Every eigenvalue of the full closed loop, labelled by mode.
    pub closed_loop: Vec<SpilloverPole>,
    /// Largest real part of the full closed loop.
    pub max_real_part: f64,
    /// Largest real part among eigenvalues labelled residual.
    pub residual_max_real_part: f64,
    /// Indices into `closed_loop` of the unstable eigenvalues.
    pub unstable: Vec<usize>,
    /// The stability tolerance on Re λ: `100 · 2N · ε · ‖A_cl‖_F`.
    pub tolerance: f64,
}

/// `[[0, I], [−Ω², −2ZΩ]]` of the `dim` modes from mode `i` on.
pub(crate) fn modal_open_loop(w: &[f64], z: &[f64], i: usize, dim: usize) -> Mat<f64> {
    Mat::from_fn(2 * dim, 2 * dim, |p, q| match (p < dim, q < dim) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(q - dim == p)),
        (false, true) => {
            if p - dim == q {
                -w[i + q] * w[i + q]
            } else {
                0.0
            }
        }
        (false, false) => {
            if p - dim == q - dim {
                -2.0 * z[i + q - dim] * w[i + q - dim]
            } else {
                0.0
            }
        }
    })
}

/// The checks of a [`ModalModel`]: one damping ratio per frequency, at least one mode, finite
/// frequencies and damping ratios ≥ 0, the modal input matrix with a row and the modal output
/// matrix with a column per mode, finite entries. Returns the number of modes.
pub(crate) fn check_modal_model(model: &ModalModel<'_>) -> Result<usize, ControlError> {
    let nm = model.frequencies.len();
    if model.damping.len() != nm {
        return Err(ControlError::Shape {
            what: "modal damping ratios",
            expected: format!("{nm} (one per frequency)"),
            found: format!("{}", model.damping.len()),
        });
    }
    if nm == 0 {
        return Err(LinalgError::Empty {
            what: "modal model",
        }
        .into());
    }
    for (i, (&w, &z)) in model.frequencies.iter().zip(model.damping).enumerate() {
        for (what, v) in [("frequency", w), ("damping ratio", z)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ControlError::BadTarget {
                    index: i,
                    what,
                    value: v,
                    why: "modal frequencies and damping ratios must be finite and >= 0",
                });
            }
        }
    }
    let (bm, cm) = (model.modal_input, model.modal_output);
    if bm.nrows() != nm {
        return Err(ControlError::Shape {
            what: "modal input matrix",
            expected: format!("{nm} rows (one per mode)"),
            found: format!("{} rows", bm.nrows()),
        });
    }
    if cm.ncols() != nm {
        return Err(ControlError::Shape {
            what: "modal output matrix",
            expected: format!("{nm} columns (one per mode)"),
            found: format!("{} columns", cm.ncols()),
        });
    }
    check_finite(bm, "modal input matrix")?;
    check_finite(cm, "modal output matrix")?;
    Ok(nm)
}

/// The matrices of the closed loop that [`spillover`] analyses: `A_cl` (2N × 2N, state
/// `[q; q̇]` of all N modes), the feedback `K_F = K blockdiag(F, F)` (m × 2N: the actuator forces
/// are `u = −K_F x`) and the modal filter `F = (CΦᵣ)⁺CΦ` (r × N), for simulations of the
/// closed loop.
///
/// # Errors
/// As [`spillover`].
pub fn closed_loop_matrices(
    model: &ModalModel<'_>,
    retained: usize,
    gain: MatRef<'_, f64>,
) -> Result<ClosedLoopMatrices, ControlError> {
    let nm = check_modal_model(model)?;
    let bm = model.modal_input;
    let cm = model.modal_output;
    if retained == 0 || retained > nm {
        return Err(ControlError::TargetCount {
            available: nm,
            found: retained,
        });
    }
    let r = retained;
    let m = bm.ncols();
    same_shape(gain, m, 2 * r, "gain K (inputs x 2 retained modes)")?;
    check_finite(gain, "gain K")?;
    let (cr_pinv, rank) = pseudo_inverse(cm.subcols(0, r), None)?;
    if rank < r {
        return Err(ControlError::SensorsRankDeficient { retained: r, rank });
    }
    let f = &cr_pinv * cm; // r × N
    let w = model.frequencies;
    let z = model.damping;
    let open = |i: usize, dim: usize| modal_open_loop(w, z, i, dim);
    // full: A − [0; ΦᵀE] K blockdiag(F, F)
    let mut acl = open(0, nm);
    let kf = Mat::from_fn(m, 2 * nm, |p, q| {
        if q < nm {
            (0..r).map(|t| gain[(p, t)] * f[(t, q)]).sum::<f64>()
        } else {
            (0..r)
                .map(|t| gain[(p, r + t)] * f[(t, q - nm)])
                .sum::<f64>()
        }
    });
    let bkf = bm * &kf; // N × 2N
    for p in 0..nm {
        for q in 0..2 * nm {
            acl[(nm + p, q)] -= bkf[(p, q)];
        }
    }
    Ok(ClosedLoopMatrices {
        a: acl,
        feedback: kf,
        filter: f,
    })
}

/// See [`closed_loop_matrices`].
#[derive(Clone, Debug)]
pub struct ClosedLoopMatrices {
    /// `A_cl`, 2N × 2N.
    pub a: Mat<f64>,
    /// `K_F`, m × 2N: `u = −K_F x`.
    pub feedback: Mat<f64>,
    /// `F`, r × N.
    pub filter: Mat<f64>,
}

/// Control and observation spillover (NASA CR-169360 Chapter II §IV): a controller designed on
/// the first r modes — full modal-state feedback `u = −K[q̂; q̂̇]` (K is m × 2r, e.g. from
/// [`care`](super::care) or [`place`](super::place) on the truncated model) with the modal states
/// estimated from the sensors by the least-squares modal filter `q̂ = (CΦᵣ)⁺ y` — is applied to
/// the full N-mode model. The residual modes are driven through `Φ_resᵀE` (control spillover)
/// and leak into the estimate through `(CΦᵣ)⁺CΦ_res` (observation spillover); with both present
/// they can be destabilised. Every eigenvalue of the 2N closed loop is returned with the mode
/// that dominates its eigenvector, and the unstable ones are flagged.
///
/// # Algorithm
/// `A_cl = [[0, I], [−Ω², −2ZΩ]] − [0; ΦᵀE] K [[F, 0], [0, F]]`, `F = (CΦᵣ)⁺CΦ` (r × N); its
/// eigenvalues and eigenvectors (faer, O(N³)); eigenvalue λ is labelled with the mode i that
/// maximises `|vᵢ|` over the displacement part of its eigenvector (the rate part is λ times it).
///
/// # Numerical behaviour
/// The labels are a heuristic: when a controller mixes modes strongly an eigenvalue has no
/// single dominant mode (its `participation` says how dominant the label is). An undamped
/// residual mode that nothing couples to stays on the imaginary axis up to rounding: within
/// `tolerance` it is `"marginal"`, not unstable. With no observation spillover (CΦ_res = 0) or no
/// control spillover (Φ_resᵀE = 0) the closed loop is block triangular and the residual modes
/// keep their open-loop eigenvalues (property-tested).
///
/// # Errors
/// Shapes, NaN/Inf, negative frequencies or damping, r outside 1..=N, and
/// [`ControlError::SensorsRankDeficient`] when the sensors cannot separate the retained modes.
///
/// # References
/// M. J. Balas, "Active control of flexible systems", J. Optim. Theory Appl. 25 (1978) 415–436;
/// NASA CR-169360 Chapter II §IV.
pub fn spillover(
    model: &ModalModel<'_>,
    retained: usize,
    gain: MatRef<'_, f64>,
) -> Result<SpilloverOutcome, ControlError> {
    let ClosedLoopMatrices { a: acl, .. } = closed_loop_matrices(model, retained, gain)?;
    let nm = model.frequencies.len();
    let r = retained;
    let bm = model.modal_input;
    let w = model.frequencies;
    let z = model.damping;
    let open = |i: usize, dim: usize| modal_open_loop(w, z, i, dim);
    // design: A_r − [0; B_r] K
    let mut ar = open(0, r);
    let bk_r = bm.subrows(0, r) * gain; // r × 2r
    for p in 0..r {
        for q in 0..2 * r {
            ar[(r + p, q)] -= bk_r[(p, q)];
        }
    }
    let design = dense_eigenvalues(ar.as_ref())?;
    let eig = acl.eigen().map_err(|_| LinalgError::NoConvergence {
        what: "closed-loop eigenvalue iteration",
        block: None,
    })?;
    let tolerance =
        100.0 * (2 * nm) as f64 * f64::EPSILON * crate::control::frobenius(acl.as_ref());
    let u = eig.U();
    let mut poles = Vec::with_capacity(2 * nm);
    for j in 0..2 * nm {
        let lam = eig.S()[j];
        let norms: Vec<f64> = (0..nm).map(|i| u[(i, j)].norm()).collect();
        let total = norms.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (mode, big) = norms
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, v)| (i, *v))
            .unwrap_or((0, 0.0));
        let ol = target_roots(z[mode], w[mode])[0];
        poles.push(SpilloverPole {
            eigenvalue: lam,
            mode,
            participation: if total > 0.0 { big / total } else { 0.0 },
            residual: mode >= r,
            open_loop: ol,
            stability: if lam.re > tolerance {
                "unstable"
            } else if lam.re >= -tolerance {
                "marginal"
            } else {
                "stable"
            },
        });
    }
    poles.sort_by(|a, b| {
        a.mode
            .cmp(&b.mode)
            .then(b.eigenvalue.im.total_cmp(&a.eigenvalue.im))
    });
    let max_real_part = poles
        .iter()
        .map(|p| p.eigenvalue.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let residual_max_real_part = poles
        .iter()
        .filter(|p| p.residual)
        .map(|p| p.eigenvalue.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let unstable = poles
        .iter()
        .enumerate()
        .filter(|(_, p)| p.stability == "unstable")
        .map(|(i, _)| i)
        .collect();
    Ok(SpilloverOutcome {
        retained: r,
        modes: nm,
        design_eigenvalues: design.clone(),
        closed_loop: poles,
        max_real_part,
        residual_max_real_part,
        unstable,
        tolerance,
    })
}

/// Options of [`modal_controllability`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ModalControllabilityOptions {
    /// Frequencies within `cluster_rtol · max(ωᵢ, ωⱼ)` of each other (chained in sorted order)
    /// form one cluster, tested as a repeated eigenvalue. Default 10⁻⁶: finite-element solvers
    /// return the frequencies of symmetric structures' repeated modes equal to about 6 digits.
    pub cluster_rtol: f64,
    /// A cluster is controlled when its smallest singular value exceeds this absolute value;
    /// `None` means `max(modes, inputs) · ε · ‖B̃‖₂`, the SVD's own backward error.
    pub tolerance: Option<f64>,
}

impl Default for ModalControllabilityOptions {
    fn default() -> Self {
        ModalControllabilityOptions {
            cluster_rtol: 1e-6,
            tolerance: None,
        }
    }
}

/// One frequency cluster of [`modal_controllability`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModalCluster {
    /// Its modes (0-based), in increasing frequency.
    pub modes: Vec<usize>,
    /// The smallest and largest frequency in it (rad/s).
    pub frequency: [f64; 2],
    /// σ_min of the cluster's rows of B̃ (0 when it has more modes than there are inputs).
    pub sigma_min: f64,
    /// Whether `sigma_min` exceeds the tolerance.
    pub controlled: bool,
}

/// The verdict of [`modal_controllability`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModalControllabilityOutcome {
    /// Whether every cluster is controlled.
    pub controllable: bool,
    /// The clusters, in increasing frequency.
    pub clusters: Vec<ModalCluster>,
    /// The smallest σ_min over the clusters: the margin.
    pub margin: f64,
    /// The cluster (index into `clusters`) attaining it.
    pub weakest: usize,
    /// The tolerance used.
    pub tolerance: f64,
}

impl ModalControllabilityOutcome {
    /// The modes (0-based) of the weakest cluster (empty when there are no clusters).
    pub fn weakest_modes(&self) -> Vec<usize> {
        self.clusters
            .get(self.weakest)
            .map(|c| c.modes.clone())
            .unwrap_or_default()
    }
}

/// Controllability of the undamped modal model `q̈ᵢ + ωᵢ² qᵢ = (B̃u)ᵢ` (eq 5.3; `B̃ = diag(1/mᵢ)
/// φᵀB_c`) from the modal input matrix alone: the pair of eq 5.4 is controllable iff, for each
/// distinct frequency ω, the rows of `B̃` of the modes with that frequency have full row rank.
///
/// # Why
/// A left null vector `[u; v]` of `A − λI` for `A = [0 I; −Ω² 0]` has `u = λv` and
/// `(Ω² + λ²)v = 0`, so `λ = ±iω` and `v` lives on exactly the modes of frequency ω (at ω = 0,
/// the rigid modes); `[u; v]ᵀ[0; B̃] = vᵀB̃`. The PBH test at λ therefore asks `vᵀB̃_c ≠ 0` for
/// every nonzero `v` over the cluster — full row rank of the cluster's rows `B̃_c`. A single mode needs a nonzero row; a cluster of k
/// repeated modes needs at least k independent actuators (the six rigid modes of the
/// Hoop/Column need six: §V.3's minimum). σ_min(B̃_c) is then the modal gain of the weakest
/// direction of the cluster: how hard the actuators must push to move it. The staircase on the
/// 2m-state pair ([`super::second_order_controllability`]) is the independent check
/// (`proptests/control.rs`).
///
/// # Algorithm
/// Sort the frequencies, chain neighbours within `cluster_rtol`, one SVD per cluster (faer):
/// O(m log m + Σ kᵢ² p) — for distinct frequencies O(m p), against O(m³) for the staircase on the
/// m-state pair.
///
/// # Numerical behaviour
/// Exact in the cluster assignment it is given: frequencies closer than the clustering
/// tolerance but distinct are treated as repeated, which is the practically meaningful verdict
/// (a pair with ω₁ − ω₂ = 10⁻⁹ ω and one actuator is controllable in exact arithmetic, with a
/// PBH margin of order 10⁻⁹). The singular values are accurate to `ε‖B̃‖₂`.
///
/// # Errors
/// [`ControlError::Shape`] (a frequency per row of `B̃`), [`ControlError::Linalg`] (NaN/Inf in
/// either, a negative frequency, an SVD failure).
///
/// # Examples
/// ```
/// use flexspace::control::{modal_controllability, ModalControllabilityOptions};
/// // two rigid modes and one elastic mode, two actuators
/// let b = faer::mat![[1.0, 0.0], [1.0, 1e-3], [0.0, 2.0]];
/// let v = modal_controllability(&[0.0, 0.0, 3.0], b.as_ref(), &ModalControllabilityOptions::default()).unwrap();
/// assert!(v.controllable);
/// assert_eq!(v.clusters[0].modes, vec![0, 1]);
/// assert!((v.margin - 7.07e-4).abs() < 1e-6);
/// ```
///
/// # References
/// NASA CR-169360 Chapter V §V.3 (structural version), Chapter III eqs 8–15 (reduction); Hautus
/// (1969) for the PBH test.
pub fn modal_controllability(
    frequencies: &[f64],
    b: MatRef<'_, f64>,
    opts: &ModalControllabilityOptions,
) -> Result<ModalControllabilityOutcome, ControlError> {
    let m = b.nrows();
    if frequencies.len() != m {
        return Err(ControlError::Shape {
            what: "frequencies",
            expected: format!("{m} (one per row of the modal input matrix)"),
            found: format!("{}", frequencies.len()),
        });
    }
    check_finite(b, "modal input matrix")?;
    if let Some(i) = frequencies
        .iter()
        .position(|w| !(w.is_finite() && *w >= 0.0))
    {
        return Err(ControlError::Shape {
            what: "frequency",
            expected: "finite and >= 0 (rad/s)".into(),
            found: format!("{} at mode {i} (0-based)", frequencies[i]),
        });
    }
    let p = b.ncols();
    let norm2 = if m == 0 || p == 0 {
        0.0
    } else {
        crate::linalg::numerical_rank(b, crate::linalg::RankTolerance::Default)?
            .singular_values
            .first()
            .copied()
            .unwrap_or(0.0)
    };
    let tol = opts
        .tolerance
        .unwrap_or(m.max(p) as f64 * f64::EPSILON * norm2);
    if !(tol >= 0.0 && tol.is_finite()) {
        return Err(ControlError::Shape {
            what: "tolerance",
            expected: "finite and >= 0".into(),
            found: format!("{tol}"),
        });
    }
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| frequencies[i].total_cmp(&frequencies[j]).then(i.cmp(&j)));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for &i in &order {
        match groups.last_mut() {
            Some(g)
                if {
                    let last = frequencies[*g.last().unwrap_or(&i)];
                    frequencies[i] - last <= opts.cluster_rtol * frequencies[i].max(last)
                } =>
            {
                g.push(i)
            }
            _ => groups.push(vec![i]),
        }
    }
    let mut clusters = Vec::with_capacity(groups.len());
    for g in groups {
        let k = g.len();
        let sigma_min = if k > p {
            0.0
        } else {
            let rows_c = Mat::<f64>::from_fn(k, p, |r, c| b[(g[r], c)]);
            crate::linalg::numerical_rank(rows_c.as_ref(), crate::linalg::RankTolerance::Default)?
                .singular_values
                .get(k - 1)
                .copied()
                .unwrap_or(0.0)
        };
        clusters.push(ModalCluster {
            frequency: [frequencies[g[0]], frequencies[g[k - 1]]],
            modes: g,
            sigma_min,
            controlled: sigma_min > tol,
        });
    }
    let (weakest, margin) = clusters
        .iter()
        .enumerate()
        .map(|(i, c)| (i, c.sigma_min))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, f64::INFINITY));
    Ok(ModalControllabilityOutcome {
        controllable: clusters.iter().all(|c| c.controlled),
        clusters,
        margin,
        weakest,
        tolerance: tol,
    })
}
