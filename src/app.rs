//! What the `flexspace` subcommands compute, as plain functions returning serialisable
//! summaries: the binary only parses arguments and formats these.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::io::{read_matrix_market, MtxField, MtxMatrix};
use crate::linalg::{eigenvalues_by_blocks, EigOptions};
use crate::structure::{
    maximum_matching, min_dedicated_inputs, strongly_connected_components,
    structural_controllability, Pattern,
};
use crate::Error;

/// Milliseconds spent per stage, so kernel time can be told from file I/O.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Timings {
    /// Reading and parsing the file(s), building the pattern(s).
    pub read: f64,
    /// Strongly connected components.
    pub scc: f64,
    /// Term rank (Hopcroft–Karp on `A`).
    pub term_rank: f64,
    /// Input reachability and Lin's test together (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reachability: Option<f64>,
    /// Minimum dedicated inputs (SCC sources + one more matching).
    pub min_dedicated_inputs: f64,
}

/// The output of `flexspace structure`.
#[derive(Clone, Debug, Serialize)]
pub struct StructureSummary {
    /// Order of `A`.
    pub n: usize,
    /// Structural nonzeros of `A`.
    pub nnz: usize,
    /// Term rank of `A`.
    pub term_rank: usize,
    /// Strongly connected components (0-based states), in block-lower-triangular order.
    pub blocks: Vec<Vec<usize>>,
    /// States no input reaches (0-based; with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unreachable_states: Option<Vec<usize>>,
    /// Lin's verdict (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub structurally_controllable: Option<bool>,
    /// `n − term_rank([A B])` (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dilation_deficiency: Option<usize>,
    /// Minimum number of inputs when each may drive any states, `max(n − |M*|, 1)`.
    pub min_inputs: usize,
    /// Minimum number of dedicated (single-state) inputs.
    pub min_dedicated_inputs: usize,
    /// Milliseconds per stage.
    pub timings: Timings,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Reads a Matrix Market file into a pattern with the zero threshold.
///
/// # Errors
/// File and parse errors, NaN/Inf, a bad threshold.
pub fn read_pattern(path: &Path, zero_tol: f64) -> Result<(MtxMatrix, Pattern), Error> {
    let m = read_matrix_market(path)?;
    let p = Pattern::from_csr(&m.csr, zero_tol)
        .map_err(|e| Error::Usage(format!("{}: {e}", path.display())))?;
    Ok((m, p))
}

/// `flexspace structure A.mtx [--inputs B.mtx] [--zero-tol T]`.
///
/// # Errors
/// File errors; `A` not square; `B` with the wrong number of rows.
pub fn structure_summary(
    a_path: &Path,
    b_path: Option<&Path>,
    zero_tol: f64,
) -> Result<StructureSummary, Error> {
    let t = Instant::now();
    let (_, a) = read_pattern(a_path, zero_tol)?;
    if !a.is_square() {
        return Err(Error::Usage(format!(
            "{}: A must be square, but it is {} x {}",
            a_path.display(),
            a.nrows(),
            a.ncols()
        )));
    }
    let b = match b_path {
        Some(p) => {
            let (_, b) = read_pattern(p, zero_tol)?;
            if b.nrows() != a.nrows() {
                return Err(Error::Usage(format!(
                    "{}: B has {} rows but A is {} x {}: B needs one row per state",
                    p.display(),
                    b.nrows(),
                    a.nrows(),
                    a.ncols()
                )));
            }
            Some(b)
        }
        None => None,
    };
    let mut timings = Timings {
        read: ms(t),
        ..Timings::default()
    };
    let t = Instant::now();
    let scc = strongly_connected_components(&a)?;
    timings.scc = ms(t);
    let t = Instant::now();
    let tr = maximum_matching(&a).size;
    timings.term_rank = ms(t);
    let n = a.nrows();
    let (mut unreachable_states, mut structurally_controllable, mut dilation_deficiency) =
        (None, None, None);
    if let Some(b) = &b {
        let t = Instant::now();
        // Lin's test computes the reachability itself: one call, not two
        let v = structural_controllability(&a, b)?;
        timings.reachability = Some(ms(t));
        unreachable_states = Some(v.unreachable_states);
        structurally_controllable = Some(v.controllable);
        dilation_deficiency = Some(v.dilation_deficiency);
    }
    let t = Instant::now();
    let ded = min_dedicated_inputs(&a)?;
    timings.min_dedicated_inputs = ms(t);
    Ok(StructureSummary {
        n,
        nnz: a.nnz(),
        term_rank: tr,
        blocks: scc.to_vecs(),
        unreachable_states,
        structurally_controllable,
        dilation_deficiency,
        min_inputs: if n == 0 { 0 } else { (n - tr).max(1) },
        min_dedicated_inputs: ded.count,
        timings,
    })
}

/// The output of `flexspace eig`.
#[derive(Clone, Debug, Serialize)]
pub struct EigSummary {
    /// Order of the matrix.
    pub n: usize,
    /// All eigenvalues as `[re, im]`, block by block.
    pub eigenvalues: Vec<[f64; 2]>,
    /// The strongly connected blocks (0-based states), in block-lower-triangular order.
    pub blocks: Vec<Vec<usize>>,
    /// The eigenvalues of each block as `[re, im]`.
    pub block_eigenvalues: Vec<Vec<[f64; 2]>>,
    /// Milliseconds: reading, and the block eigen-solve.
    pub timings: EigTimings,
}

/// Timings of `flexspace eig`.
#[derive(Clone, Debug, Serialize)]
pub struct EigTimings {
    /// Reading the file.
    pub read: f64,
    /// SCC + per-block eigenvalues.
    pub eig: f64,
}

/// `flexspace eig A.mtx [--zero-tol T]`.
///
/// # Errors
/// File errors; a pattern file (no values); non-square matrices; NaN/Inf; no convergence.
pub fn eig_summary(a_path: &Path, zero_tol: f64) -> Result<EigSummary, Error> {
    let t = Instant::now();
    let m = read_matrix_market(a_path)?;
    if m.field == MtxField::Pattern {
        return Err(Error::Usage(format!(
            "{}: a pattern file has no values; eigenvalues need a real or integer matrix",
            a_path.display()
        )));
    }
    let read = ms(t);
    let t = Instant::now();
    let opts = EigOptions { zero_tol };
    let by_block = eigenvalues_by_blocks(&m.csr, &opts)?;
    let eig = ms(t);
    Ok(EigSummary {
        n: m.csr.nrows(),
        eigenvalues: by_block.all().iter().map(|z| [z.re, z.im]).collect(),
        block_eigenvalues: by_block
            .eigenvalues
            .iter()
            .map(|b| b.iter().map(|z| [z.re, z.im]).collect())
            .collect(),
        blocks: by_block.blocks,
        timings: EigTimings { read, eig },
    })
}

/// Largest order accepted for dense kernels from a file (a 10⁴ × 10⁴ dense matrix is 800 MB).
pub const MAX_DENSE_ORDER: usize = 10_000;

/// Reads a real matrix from a Matrix Market file into a dense faer matrix.
///
/// # Errors
/// File errors; a pattern file; more than [`MAX_DENSE_ORDER`] rows or columns.
pub fn read_dense(path: &Path) -> Result<faer::Mat<f64>, Error> {
    let m = read_matrix_market(path)?;
    if m.field == MtxField::Pattern {
        return Err(Error::Usage(format!(
            "{}: a pattern file has no values; this needs a real or integer matrix",
            path.display()
        )));
    }
    let (r, c) = (m.csr.nrows(), m.csr.ncols());
    if r > MAX_DENSE_ORDER || c > MAX_DENSE_ORDER {
        return Err(Error::Usage(format!(
            "{}: {r} x {c} exceeds the dense limit {MAX_DENSE_ORDER}",
            path.display()
        )));
    }
    let mut a = faer::Mat::<f64>::zeros(r, c);
    for (i, j, &v) in m.csr.triplet_iter() {
        a[(i, j)] = v;
    }
    Ok(a)
}

/// Reads a square real matrix from a Matrix Market file into a dense faer matrix.
///
/// # Errors
/// As [`read_dense`]; not square.
pub fn read_dense_square(path: &Path) -> Result<faer::Mat<f64>, Error> {
    let a = read_dense(path)?;
    if a.nrows() != a.ncols() {
        return Err(Error::Usage(format!(
            "{}: the matrix must be square, but it is {} x {}",
            path.display(),
            a.nrows(),
            a.ncols()
        )));
    }
    Ok(a)
}

/// The output of `flexspace controllability`.
#[derive(Clone, Debug, Serialize)]
pub struct ControllabilitySummary {
    /// Order of A.
    pub n: usize,
    /// Number of inputs (columns of B).
    pub m: usize,
    /// The verdict (staircase, with its PBH arbiter and modal check).
    pub controllable: bool,
    /// Dimension of the controllable subspace.
    pub controllable_dim: usize,
    /// Which tests decided (see [`crate::control::Controllability::verdict_from`]).
    pub verdict_from: &'static str,
    /// Stair sizes.
    pub stairs: Vec<usize>,
    /// Rank of the Kalman matrix (the ill-conditioned textbook test, for comparison).
    pub kalman_rank: usize,
    /// Smallest `σ_min[A − λI, B]` over the eigenvalues λ of A (null with `--no-pbh`).
    pub pbh_min_sv: Option<f64>,
    /// Local minimum of `σ_min[A − λI, B]` over complex λ near the eigenvalues: an upper bound
    /// on the distance to uncontrollability (null with `--no-pbh`).
    pub distance_estimate: Option<f64>,
    /// Where the distance estimate is attained, `[re, im]`.
    pub distance_lambda: Option<[f64; 2]>,
    /// Eigenvalues of the uncontrollable part, `[re, im]`.
    pub uncontrollable_eigenvalues: Vec<[f64; 2]>,
    /// The rank decisions flagged close (all decisions with `--all-decisions`).
    pub decisions: Vec<crate::control::RankDecision>,
    /// Wall-clock times in milliseconds.
    pub timings_ms: ControllabilityTimings,
}

/// Timings of `flexspace controllability`, in milliseconds.
#[derive(Clone, Debug, Serialize)]
pub struct ControllabilityTimings {
    /// Reading both files.
    pub read: f64,
    /// With `--time-staircase`: the staircase alone (no arbiter, no modal check), best of runs
    /// totalling at least 200 ms (at most 1000), the figure to compare with SLICOT AB01ND;
    /// null otherwise (the repeated runs are benchmarking, not part of the answer).
    pub staircase: Option<f64>,
    /// The full verdict (staircase, arbiter, modal check).
    pub verdict: f64,
    /// The Kalman rank.
    pub kalman: f64,
    /// PBH at every eigenvalue and the distance estimate (null with `--no-pbh`).
    pub pbh: Option<f64>,
}

/// `flexspace controllability --a A.mtx --b B.mtx`.
///
/// # Errors
/// File errors, shape errors (B must have n rows), NaN/Inf, non-convergence.
pub fn controllability_summary(
    a_path: &Path,
    b_path: &Path,
    with_pbh: bool,
    all_decisions: bool,
    time_staircase: bool,
) -> Result<ControllabilitySummary, Error> {
    use crate::control::{
        controllability, distance_estimate_from_pbh, kalman_rank, pbh, ControllabilityOptions,
    };
    let t0 = Instant::now();
    let a = read_dense_square(a_path)?;
    let b = read_dense(b_path)?;
    if b.nrows() != a.nrows() {
        return Err(Error::Usage(format!(
            "{}: B has {} rows, but A ({}) is {} x {}",
            b_path.display(),
            b.nrows(),
            a_path.display(),
            a.nrows(),
            a.ncols()
        )));
    }
    let read = ms(t0);
    // best of runs totalling at least 200 ms (at most 1000 runs), as the peer harness times
    // SLICOT: a steady figure on a noisy machine
    let staircase = if time_staircase {
        let bare = ControllabilityOptions::staircase_only();
        let mut best = f64::INFINITY;
        let budget = Instant::now();
        for _ in 0..1000 {
            let t1 = Instant::now();
            controllability(a.as_ref(), b.as_ref(), &bare)?;
            best = best.min(ms(t1));
            if budget.elapsed().as_secs_f64() > 0.2 {
                break;
            }
        }
        Some(best)
    } else {
        None
    };
    let t2 = Instant::now();
    let c = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default())?;
    let verdict = ms(t2);
    let t3 = Instant::now();
    let k = kalman_rank(a.as_ref(), b.as_ref())?;
    let kalman = ms(t3);
    let (pbh_min_sv, dist, pbh_ms) = if with_pbh {
        let t4 = Instant::now();
        let p = pbh(a.as_ref(), b.as_ref())?;
        let d = distance_estimate_from_pbh(a.as_ref(), b.as_ref(), &p)?;
        (Some(p.min_sv), Some(d), Some(ms(t4)))
    } else {
        (None, None, None)
    };
    Ok(ControllabilitySummary {
        n: a.nrows(),
        m: b.ncols(),
        controllable: c.controllable,
        controllable_dim: c.controllable_dim,
        verdict_from: c.verdict_from,
        stairs: c.stairs.clone(),
        kalman_rank: k,
        pbh_min_sv,
        distance_estimate: dist.as_ref().map(|d| d.distance),
        distance_lambda: dist.as_ref().map(|d| [d.lambda.re, d.lambda.im]),
        uncontrollable_eigenvalues: c
            .uncontrollable_eigenvalues
            .iter()
            .map(|z| [z.re, z.im])
            .collect(),
        decisions: c
            .decisions
            .into_iter()
            .filter(|d| all_decisions || d.close)
            .collect(),
        timings_ms: ControllabilityTimings {
            read,
            staircase,
            verdict,
            kalman,
            pbh: pbh_ms,
        },
    })
}

/// The output of `flexspace charpoly`.
#[derive(Clone, Debug, Serialize)]
pub struct CharpolySummary {
    /// Order of the matrix.
    pub n: usize,
    /// The method used.
    pub method: crate::linalg::CharpolyMethod,
    /// Monic coefficients, highest degree first.
    pub coefficients: Vec<f64>,
    /// Milliseconds of the kernel alone (file reading excluded; the fastest of `--repeat` runs).
    pub kernel_ms: f64,
}

/// `flexspace charpoly A.mtx [--method …] [--repeat N]`.
///
/// # Errors
/// As [`read_dense_square`] and [`crate::linalg::charpoly`].
pub fn charpoly_summary(
    path: &Path,
    method: crate::linalg::CharpolyMethod,
    repeat: u32,
) -> Result<CharpolySummary, Error> {
    let a = read_dense_square(path)?;
    let mut kernel_ms = f64::INFINITY;
    let mut p = None;
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        p = Some(crate::linalg::charpoly(a.as_ref(), method)?);
        kernel_ms = kernel_ms.min(ms(t));
    }
    let p = p.ok_or_else(|| Error::Usage("charpoly: no run".into()))?;
    Ok(CharpolySummary {
        n: a.nrows(),
        method,
        coefficients: p.coefficients,
        kernel_ms,
    })
}

/// The output of `flexspace beam`.
#[derive(Clone, Debug, Serialize)]
pub struct BeamSummary {
    /// Elastic mode number (1-based, as the report numbers modes).
    pub mode: usize,
    /// βL, the root of cos x cosh x = 1.
    pub beta_l: f64,
    /// Symmetric or antisymmetric about the centre.
    pub symmetry: crate::beam::Symmetry,
    /// The normalisation.
    pub normalisation: crate::beam::Normalisation,
    /// φ(0).
    pub tip_deflection: f64,
    /// `[ξ, φ, φ′, φ″]` at equally spaced points.
    pub samples: Vec<[f64; 4]>,
}

/// Largest number of sample points `flexspace beam` prints.
pub const MAX_BEAM_POINTS: usize = 1_000_000;

/// `flexspace beam --mode N [--points K] [--unit-tip]`.
///
/// # Errors
/// Mode 0 or beyond [`crate::beam::MAX_MODE`]; fewer than 2 or more than [`MAX_BEAM_POINTS`]
/// points.
pub fn beam_summary(mode: usize, points: usize, unit_tip: bool) -> Result<BeamSummary, Error> {
    use crate::beam::{FreeFreeMode, Mode, Normalisation};
    if !(2..=MAX_BEAM_POINTS).contains(&points) {
        return Err(Error::Usage(format!(
            "--points {points}: needs 2 ..= {MAX_BEAM_POINTS} sample points"
        )));
    }
    let norm = if unit_tip {
        Normalisation::UnitTipDeflection
    } else {
        Normalisation::UnitModalMass
    };
    let m = FreeFreeMode::new(Mode::Elastic(mode), norm)?;
    let mut samples = Vec::with_capacity(points);
    for k in 0..points {
        let xi = (k as f64 / (points - 1) as f64).min(1.0);
        let v = m.shape(xi)?;
        samples.push([xi, v.phi, v.slope, v.curvature]);
    }
    Ok(BeamSummary {
        mode,
        beta_l: m.beta_l,
        symmetry: m.symmetry(),
        normalisation: norm,
        tip_deflection: m.tip_deflection(),
        samples,
    })
}

/// The output of `flexspace solar`.
#[derive(Clone, Debug, Serialize)]
pub struct SolarSummary {
    /// Beam length l (m).
    pub length: f64,
    /// The deflected shape: elastic modes (1-based, as the report numbers them) and their tip
    /// deflections at ξ = 0 (m).
    pub modes: Vec<crate::solar::ModalDeflection>,
    /// Incidence θ (degrees) from the undeflected beam's normal.
    pub incidence_deg: f64,
    /// Reflectivity εᵣ.
    pub reflectivity: f64,
    /// h₀ (N/m²).
    pub h0: f64,
    /// [F_x, F_z] (N per metre of width) in the undeflected beam axes, for εᵣ.
    pub force: [f64; 2],
    /// M_y about the centre of mass (N·m per metre of width), for εᵣ.
    pub moment: f64,
    /// The completely absorbing surface (closed form).
    pub absorbing: crate::solar::Load,
    /// The completely reflecting surface (quadrature).
    pub reflecting: crate::solar::Load,
    /// Lit length / l of the sun-facing face.
    pub illuminated_fraction: f64,
    /// Lit intervals of ξ.
    pub lit_intervals: Vec<[f64; 2]>,
    /// Estimated absolute quadrature error of `force` (N/m) and `moment` (N·m/m): εᵣ times the
    /// reflecting loads' estimate (the absorbing part is a closed form).
    pub quadrature_error: QuadratureError,
    /// Generalised forces Eₙ = ∫ψₙ f_z dx (N per metre of width) for each mode of the shape
    /// (ψₙ at unit tip deflection), eq 4.19 without linearisation.
    pub generalized_forces: Vec<f64>,
    /// The disturbance model of eq 4.16 for this shape and reflectivity (N_am, N_rm, N_m: largest
    /// moments over 0–90°, N·m/m; angles in degrees).
    pub disturbance: DisturbanceSummary,
}

/// Eq 4.16 for the command line (angles in degrees).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DisturbanceSummary {
    /// Largest absorbing moment magnitude (N·m/m).
    pub n_am: f64,
    /// Where (deg).
    pub theta_am_deg: f64,
    /// Largest reflecting moment magnitude (N·m/m).
    pub n_rm: f64,
    /// Where (deg).
    pub theta_rm_deg: f64,
    /// N_am + εᵣ (N_rm − N_am).
    pub n_m: f64,
}

/// Absolute error estimates of a load.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct QuadratureError {
    /// On each force component (N/m).
    pub force: f64,
    /// On the moment (N·m/m).
    pub moment: f64,
}

/// `flexspace solar --length L --mode N --tip-deflection D --incidence DEG --reflectivity E`;
/// `modes` and `tips` pair up by position (one tip deflection per mode).
///
/// # Errors
/// Unequal numbers of modes and tip deflections, and every [`crate::solar::SolarError`]
/// (bad length, mode 0, non-finite values, reflectivity outside [0, 1], h₀ ≤ 0).
pub fn solar_summary(
    length: f64,
    modes: &[usize],
    tips: &[f64],
    incidence_deg: f64,
    reflectivity: f64,
    h0: f64,
) -> Result<SolarSummary, Error> {
    use crate::beam::Mode;
    use crate::solar::{DeflectedBeam, ModalDeflection};
    if modes.len() != tips.len() {
        return Err(Error::Usage(format!(
            "{} --mode values but {} --tip-deflection values: give one tip deflection per mode",
            modes.len(),
            tips.len()
        )));
    }
    let terms: Vec<ModalDeflection> = modes
        .iter()
        .zip(tips)
        .map(|(&n, &t)| ModalDeflection {
            mode: Mode::Elastic(n),
            tip_deflection: t,
        })
        .collect();
    let beam = DeflectedBeam::new(length, &terms)?;
    if !incidence_deg.is_finite() {
        return Err(Error::Usage(format!(
            "--incidence {incidence_deg}: the incidence angle must be a finite number of degrees"
        )));
    }
    let theta = incidence_deg.to_radians();
    let ld = beam.load(theta, reflectivity, h0)?;
    let ms: Vec<Mode> = modes.iter().map(|&n| Mode::Elastic(n)).collect();
    let e = beam.generalized_forces(theta, reflectivity, h0, &ms)?;
    let d = crate::solar::DisturbanceModel::new(&beam, reflectivity, h0)?;
    Ok(SolarSummary {
        length,
        modes: terms,
        incidence_deg,
        reflectivity,
        h0,
        force: ld.combined.force,
        moment: ld.combined.moment,
        absorbing: ld.absorbing,
        reflecting: ld.reflecting,
        illuminated_fraction: ld.illuminated_fraction,
        lit_intervals: ld.lit_intervals,
        quadrature_error: QuadratureError {
            force: reflectivity * ld.quadrature_error[0],
            moment: reflectivity * ld.quadrature_error[1],
        },
        generalized_forces: e,
        disturbance: DisturbanceSummary {
            n_am: d.n_am,
            theta_am_deg: d.theta_am.to_degrees(),
            n_rm: d.n_rm,
            theta_rm_deg: d.theta_rm.to_degrees(),
            n_m: d.n_m,
        },
    })
}

/// The output of `flexspace lqr`.
#[derive(Clone, Debug, Serialize)]
pub struct LqrSummary {
    /// States.
    pub n: usize,
    /// Inputs.
    pub m: usize,
    /// The prescribed degree of stability α (0: plain LQR).
    pub alpha: f64,
    /// `sign` or `newton`.
    pub method: &'static str,
    /// X, K, closed-loop eigenvalues, iterations, residual.
    #[serde(flatten)]
    pub solution: crate::control::CareSummary,
    /// Largest closed-loop real part (< −α).
    pub max_real_part: f64,
    /// Milliseconds: reading the files, solving.
    pub timings_ms: LqrTimings,
}

/// Timings of `flexspace lqr`.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct LqrTimings {
    /// Reading and validating the files.
    pub read: f64,
    /// The Riccati solve (and eigenvalues of the closed loop).
    pub solve: f64,
}

/// The data files of `flexspace care` and `flexspace lqr` (one set of options for both).
#[derive(Clone, Debug, clap::Args)]
pub struct RiccatiFiles {
    /// The state matrix A (Matrix Market, n x n).
    #[arg(long)]
    pub a: PathBuf,
    /// The input matrix B (Matrix Market, n x m).
    #[arg(long)]
    pub b: PathBuf,
    /// State weight Q (n x n, symmetric); the identity by default.
    #[arg(long)]
    pub q: Option<PathBuf>,
    /// Input weight R (m x m, symmetric positive definite); the identity by default.
    #[arg(long)]
    pub r: Option<PathBuf>,
    /// Cross weight N (n x m) of 2 x'N u.
    #[arg(long)]
    pub n: Option<PathBuf>,
}

/// The CARE method of `flexspace care`/`lqr`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RiccatiMethod {
    /// Matrix sign function + Newton refinement.
    Sign,
    /// Newton–Kleinman with exact line search.
    Newton,
    /// Laub's ordered Schur form + Newton refinement.
    Schur,
}

impl RiccatiMethod {
    fn name(self) -> &'static str {
        match self {
            RiccatiMethod::Sign => "sign",
            RiccatiMethod::Newton => "newton",
            RiccatiMethod::Schur => "schur",
        }
    }
}

/// `flexspace lqr --a A --b B [--q Q] [--r R] [--n N] [--alpha α] [--newton]`;
/// Q and R default to identities.
///
/// # Errors
/// Unreadable files, shapes, and every [`crate::control::RiccatiError`] (R not positive
/// definite, not stabilizable, Hamiltonian eigenvalues on the imaginary axis, …); a cross term
/// together with α > 0 is a usage error (the shifted design has no cross term).
pub fn lqr_summary(
    files: &RiccatiFiles,
    alpha: f64,
    method: RiccatiMethod,
) -> Result<LqrSummary, Error> {
    use crate::control::CareOptions;
    let (b, q, r, n_cross) = (
        files.b.as_path(),
        files.q.as_deref(),
        files.r.as_deref(),
        files.n.as_deref(),
    );
    let t0 = Instant::now();
    let am = read_dense_square(&files.a)?;
    let bm = read_dense(b)?;
    let n = am.nrows();
    if bm.nrows() != n {
        return Err(Error::Usage(format!(
            "{}: B has {} rows but A is {n} x {n}",
            b.display(),
            bm.nrows()
        )));
    }
    let m = bm.ncols();
    let qm = match q {
        Some(p) => read_dense_square(p)?,
        None => faer::Mat::<f64>::identity(n, n),
    };
    let rm = match r {
        Some(p) => read_dense_square(p)?,
        None => faer::Mat::<f64>::identity(m, m),
    };
    let nm = match n_cross {
        Some(p) => Some(read_dense(p)?),
        None => None,
    };
    let read = t0.elapsed().as_secs_f64() * 1e3;
    let opts = match method {
        RiccatiMethod::Newton => CareOptions::newton_kleinman(None),
        RiccatiMethod::Sign => CareOptions::default(),
        RiccatiMethod::Schur => CareOptions {
            method: crate::control::CareMethod::Schur,
            ..Default::default()
        },
    };
    let t1 = Instant::now();
    let sol = if alpha != 0.0 || !alpha.is_finite() {
        if nm.is_some() {
            return Err(Error::Usage(
                "--n (cross term) and --alpha together are not supported: give one".into(),
            ));
        }
        crate::control::prescribed_stability(
            am.as_ref(),
            bm.as_ref(),
            qm.as_ref(),
            rm.as_ref(),
            alpha,
            &opts,
        )?
    } else {
        crate::control::care(
            am.as_ref(),
            bm.as_ref(),
            qm.as_ref(),
            rm.as_ref(),
            nm.as_ref().map(|x| x.as_ref()),
            &opts,
        )?
    };
    let solve = t1.elapsed().as_secs_f64() * 1e3;
    let max_real_part = sol
        .closed_loop_eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(LqrSummary {
        n,
        m,
        alpha,
        method: method.name(),
        solution: sol.summary(),
        max_real_part,
        timings_ms: LqrTimings { read, solve },
    })
}

/// The output of `flexspace care`.
#[derive(Clone, Debug, Serialize)]
pub struct CareCliSummary {
    /// `sign` or `newton`.
    pub method: &'static str,
    /// Sign iterations plus Newton steps.
    pub iterations: usize,
    /// Sign-function iterations.
    pub sign_iterations: usize,
    /// Newton steps (residual and step length of each).
    pub newton_steps: Vec<crate::control::NewtonStep>,
    /// The relative residual by the definition.
    pub residual_rel: f64,
    /// Eigenvalues of A − BK, `[re, im]`.
    pub closed_loop_eigenvalues: Vec<[f64; 2]>,
    /// X row-major (absent with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<Vec<Vec<f64>>>,
    /// Where X was written (with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_file: Option<String>,
    /// K = R⁻¹(BᵀX + Nᵀ), row per input.
    pub k: Vec<Vec<f64>>,
}

/// `flexspace care --a A --b B [--q Q] [--r R] [--n N] [--method sign|newton|schur] [--out X.mtx]`.
/// X goes to `out` (Matrix Market, written to a temporary file and renamed, so a failure leaves
/// no partial file) or into the JSON.
///
/// # Errors
/// As [`lqr_summary`]; the output file cannot be written.
pub fn care_summary(
    files: &RiccatiFiles,
    method: RiccatiMethod,
    out: Option<&Path>,
) -> Result<CareCliSummary, Error> {
    let s = lqr_summary(files, 0.0, method)?;
    let sol = s.solution;
    let x_file = match out {
        Some(p) => {
            let n = sol.x.len();
            let mut coo = nalgebra_sparse::CooMatrix::<f64>::new(n, n);
            for (i, row) in sol.x.iter().enumerate() {
                for (j, &v) in row.iter().enumerate() {
                    if v != 0.0 {
                        coo.push(i, j, v);
                    }
                }
            }
            let csr = nalgebra_sparse::CsrMatrix::from(&coo);
            let tmp = p.with_extension("mtx.partial");
            crate::io::write_matrix_market(&tmp, &csr)?;
            std::fs::rename(&tmp, p).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                Error::Usage(format!("{}: {e}", p.display()))
            })?;
            Some(p.display().to_string())
        }
        None => None,
    };
    Ok(CareCliSummary {
        method: s.method,
        iterations: sol.sign_iterations + sol.newton_steps.len(),
        sign_iterations: sol.sign_iterations,
        newton_steps: sol.newton_steps,
        residual_rel: sol.relative_residual,
        closed_loop_eigenvalues: sol.closed_loop_eigenvalues,
        x: if x_file.is_some() { None } else { Some(sol.x) },
        x_file,
        k: sol.k,
    })
}

/// Reads a poles file: one pole a line, `re im` (or `re` alone for a real pole), separated by
/// white space or a comma; blank lines and `#` comments are skipped.
///
/// # Errors
/// An unreadable file, or a line that is not one or two finite numbers (named by its 1-based
/// line number).
pub fn read_poles(path: &Path) -> Result<Vec<faer::c64>, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Usage(format!("{}: {e}", path.display())))?;
    parse_poles(&text).map_err(|e| Error::Usage(format!("{}: {e}", path.display())))
}

/// The parser of [`read_poles`], on text (the fuzz target's entry point).
///
/// # Errors
/// A message naming the 1-based line.
pub fn parse_poles(text: &str) -> Result<Vec<faer::c64>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let body = line.split('#').next().unwrap_or("").trim();
        if body.is_empty() {
            continue;
        }
        let fields: Vec<&str> = body
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|f| !f.is_empty())
            .collect();
        if fields.is_empty() || fields.len() > 2 {
            return Err(format!(
                "line {} (1-based): expected `re im` or `re`, found {:?}",
                i + 1,
                body
            ));
        }
        let mut v = [0.0; 2];
        for (k, f) in fields.iter().enumerate() {
            v[k] = f
                .parse::<f64>()
                .map_err(|_| format!("line {} (1-based): {:?} is not a number", i + 1, f))?;
            if !v[k].is_finite() {
                return Err(format!("line {} (1-based): {:?} is not finite", i + 1, f));
            }
        }
        out.push(faer::c64::new(v[0], v[1]));
    }
    if out.is_empty() {
        return Err("no poles found".into());
    }
    Ok(out)
}

/// The output of `flexspace place`.
#[derive(Clone, Debug, Serialize)]
pub struct PlaceCliSummary {
    /// States.
    pub n: usize,
    /// Inputs.
    pub m: usize,
    /// Gain, poles and evidence.
    #[serde(flatten)]
    pub placement: crate::control::PlacementSummary,
    /// Largest pole error.
    pub max_error: f64,
    /// Milliseconds: reading the files, placing.
    pub timings_ms: LqrTimings,
}

/// `flexspace place --a A --b B --poles FILE [--method knv|ackermann]`.
///
/// # Errors
/// Unreadable files, shapes, and every [`crate::control::PlaceError`].
pub fn place_summary(
    a: &Path,
    b: &Path,
    poles: &Path,
    ackermann: bool,
) -> Result<PlaceCliSummary, Error> {
    let t0 = Instant::now();
    let am = read_dense_square(a)?;
    let bm = read_dense(b)?;
    let n = am.nrows();
    if bm.nrows() != n {
        return Err(Error::Usage(format!(
            "{}: B has {} rows but A is {n} x {n}",
            b.display(),
            bm.nrows()
        )));
    }
    let p = read_poles(poles)?;
    let read = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = Instant::now();
    let opts = crate::control::PlaceOptions::default();
    let pl = if ackermann {
        crate::control::ackermann(am.as_ref(), bm.as_ref(), &p, &opts)?
    } else {
        crate::control::place(am.as_ref(), bm.as_ref(), &p, &opts)?
    };
    let solve = t1.elapsed().as_secs_f64() * 1e3;
    Ok(PlaceCliSummary {
        n,
        m: bm.ncols(),
        max_error: pl.errors.iter().cloned().fold(0.0, f64::max),
        placement: pl.summary(),
        timings_ms: LqrTimings { read, solve },
    })
}

/// The output of `flexspace simulate`.
#[derive(Clone, Debug, Serialize)]
pub struct SimulateSummary {
    /// The scenario's name.
    pub name: String,
    /// Model kind.
    pub model: String,
    /// State columns (after `tau`).
    pub columns: Vec<&'static str>,
    /// Output points.
    pub outputs: usize,
    /// Integrator counters.
    pub stats: crate::ode::Stats,
    /// Integration wall time, ms.
    pub wall_ms: f64,
    /// Orbit rate ω_c (rad/s) and period (s) when the scenario gives an altitude.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_c: Option<f64>,
    /// Orbit period, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orbit_period_s: Option<f64>,
    /// max |column| over the run, in the column's units (radians, A/l).
    pub max_abs: std::collections::BTreeMap<&'static str, f64>,
    /// max |θ| in degrees.
    pub max_pitch_deg: f64,
    /// Where the series went (with `--csv`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub csv: Option<String>,
    /// The series, `{"tau": [...], "<column>": [...]}` (without `--csv`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub series: Option<std::collections::BTreeMap<String, Vec<f64>>>,
}

/// `flexspace simulate FILE [--csv OUT]`: parses and runs a scenario, with a progress bar on a
/// terminal for runs of more than 10 orbits; returns the summary and the simulation (for rerun).
///
/// # Errors
/// Unreadable file, every [`crate::orbit::scenario::ScenarioError`], an unwritable CSV.
pub fn simulate_summary(
    path: &Path,
    csv_out: Option<&Path>,
) -> Result<(SimulateSummary, crate::orbit::scenario::Simulation), Error> {
    use crate::orbit::scenario::{ModelSpec, Scenario};
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Usage(format!("{}: {e}", path.display())))?;
    let sc =
        Scenario::from_toml(&text).map_err(|e| Error::Usage(format!("{}: {e}", path.display())))?;
    let bar = if sc.run.orbits > 10.0 {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {percent:>3}% orbit {msg} ({elapsed})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let mut last = 0u64;
    let mut progress = |t: f64, t_end: f64| {
        if let Some(b) = &bar {
            let p = (1000.0 * t / t_end) as u64;
            if p > last {
                last = p;
                b.set_position(p);
                b.set_message(format!("{:.1}", t / std::f64::consts::TAU));
            }
        }
    };
    let sim = sc.run(&mut progress)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let d = sim.columns.len();
    let mut max_abs = std::collections::BTreeMap::new();
    for (k, c) in sim.columns.iter().enumerate() {
        max_abs.insert(*c, sim.max_abs(k));
    }
    let period = sim.omega_c.map(|w| std::f64::consts::TAU / w);
    let csv = match csv_out {
        Some(p) => {
            let tmp = p.with_extension("csv.partial");
            let write = || -> Result<(), Box<dyn std::error::Error>> {
                let mut w = csv::Writer::from_path(&tmp)?;
                let mut header = vec!["tau".to_string()];
                if sim.omega_c.is_some() {
                    header.push("t_s".into());
                }
                header.extend(sim.columns.iter().map(|c| c.to_string()));
                w.write_record(&header)?;
                for (i, &t) in sim.tau.iter().enumerate() {
                    let mut row = vec![format!("{t:.17e}")];
                    if let Some(wc) = sim.omega_c {
                        row.push(format!("{:.17e}", t / wc));
                    }
                    row.extend(
                        sim.states[i * d..(i + 1) * d]
                            .iter()
                            .map(|v| format!("{v:.17e}")),
                    );
                    w.write_record(&row)?;
                }
                w.flush()?;
                Ok(())
            };
            write()
                .and_then(|()| std::fs::rename(&tmp, p).map_err(|e| e.into()))
                .map_err(|e| {
                    let _ = std::fs::remove_file(&tmp);
                    Error::Usage(format!("{}: {e}", p.display()))
                })?;
            Some(p.display().to_string())
        }
        None => None,
    };
    let series = if csv.is_none() {
        let mut m = std::collections::BTreeMap::new();
        m.insert("tau".to_string(), sim.tau.clone());
        for (k, c) in sim.columns.iter().enumerate() {
            m.insert(c.to_string(), sim.column(k));
        }
        Some(m)
    } else {
        None
    };
    let model = match sc.model {
        ModelSpec::LocalVertical { .. } => "local_vertical",
        ModelSpec::Dumbbell { .. } => "dumbbell",
        ModelSpec::Eq426 { .. } => "eq_4_26",
    };
    Ok((
        SimulateSummary {
            name: sc.name.clone(),
            model: model.into(),
            columns: sim.columns.clone(),
            outputs: sim.tau.len(),
            stats: sim.stats,
            wall_ms: sim.wall_ms,
            omega_c: sim.omega_c,
            orbit_period_s: period,
            max_pitch_deg: sim.max_abs(0).to_degrees(),
            max_abs,
            csv,
            series,
        },
        sim,
    ))
}

/// One entry of the coupling ranking.
#[derive(Clone, Debug, Serialize)]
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

/// The output of `flexspace coupling`.
#[derive(Clone, Debug, Serialize)]
pub struct CouplingSummary {
    /// How the mode rows were matched to the mass points: `"grid id"` or `"order"`.
    pub matched_by: &'static str,
    /// Grid points of the modal model.
    pub model_grids: usize,
    /// Grid points of the model without a lumped mass (left out of H and L).
    pub massless_grids: usize,
    /// Mass points.
    pub points: usize,
    /// Modes.
    pub modes: usize,
    /// Total mass (units of the masses file).
    pub total_mass: f64,
    /// Centre of mass.
    pub center: [f64; 3],
    /// Inertia tensor about the centre of mass.
    pub inertia: [[f64; 3]; 3],
    /// H⁽ⁿ⁾ per mode, `h[n][α][β]` (eq 6.12), coordinates as given.
    pub h: Vec<[[f64; 3]; 3]>,
    /// trace L⁽ᵐⁿ⁾ = Σ mᵢ φ⁽ᵐ⁾·φ⁽ⁿ⁾ (the modal mass matrix of the translational part), row-major.
    pub l_trace: Vec<Vec<f64>>,
    /// The largest |L_αβ⁽ᵐⁿ⁾| with m ≠ n (up to 10): the strongest intra-modal couplings.
    pub largest_intermodal: Vec<CouplingEntry>,
}

/// Lumped masses at grid points, as read from a points file.
#[derive(Clone, Debug)]
pub struct GridMasses {
    /// The `grid` column of each point, as written.
    pub grids: Vec<String>,
    /// Coordinates (Cartesian) and masses.
    pub points: crate::coupling::MassPoints,
    /// Whether the file gave cylindrical coordinates (`r,theta,z`, θ in degrees), converted
    /// with [`crate::model::geometry::cylindrical_to_cartesian`] (the report's DCS).
    pub cylindrical: bool,
}

impl GridMasses {
    /// The grid ids, when every `grid` entry is a non-negative integer.
    pub fn ids(&self) -> Option<Vec<u32>> {
        self.grids.iter().map(|g| g.parse().ok()).collect()
    }
}

/// Parses a points/masses CSV into validated [`crate::coupling::MassPoints`] (the fuzz
/// target's entry point): a header naming the columns `grid`, `mass` and either `x,y,z` or
/// `r,theta,z` (cylindrical, θ in degrees, as Reference 2 lists the Hoop/Column nodes), in any
/// order; `#` comments.
///
/// # Errors
/// A message naming the record (1-based, after the header) or the invalid point.
pub fn parse_mass_points(text: &str) -> Result<crate::coupling::MassPoints, String> {
    parse_grid_masses(text).map(|g| g.points)
}

/// As [`parse_mass_points`], keeping the grid column.
///
/// # Errors
/// As [`parse_mass_points`].
pub fn parse_grid_masses(text: &str) -> Result<GridMasses, String> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = rdr.headers().map_err(|e| format!("header: {e}"))?.clone();
    let col = |name: &str| header.iter().position(|h| h.eq_ignore_ascii_case(name));
    let (grid, mass) = match (col("grid"), col("mass")) {
        (Some(g), Some(m)) => (g, m),
        _ => {
            return Err(format!(
                "the header must name the columns grid, mass and x,y,z or r,theta,z; found '{}'",
                crate::io::excerpt(&header.iter().collect::<Vec<_>>().join(","))
            ))
        }
    };
    let (coords_cols, cylindrical) = match (col("x"), col("y"), col("z"), col("r"), col("theta")) {
        (Some(x), Some(y), Some(z), None, None) => ([x, y, z], false),
        (None, None, Some(z), Some(r), Some(t)) => ([r, t, z], true),
        _ => {
            return Err(format!(
                "the header must name either x,y,z or r,theta,z (not both); found '{}'",
                crate::io::excerpt(&header.iter().collect::<Vec<_>>().join(","))
            ))
        }
    };
    let (mut grids, mut coords, mut ms) = (Vec::new(), Vec::new(), Vec::new());
    for (i, r) in rdr.records().enumerate() {
        let rec = i + 1;
        let r = r.map_err(|e| {
            let msg = e
                .to_string()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ");
            format!("record {rec} (1-based, after the header): {msg}")
        })?;
        let num = |c: usize| -> Result<f64, String> {
            let s = r.get(c).unwrap_or("");
            s.parse::<f64>().map_err(|_| {
                format!(
                    "record {rec} (1-based, after the header): {} = '{}' is not a number",
                    crate::io::excerpt(&header[c]),
                    crate::io::excerpt(s)
                )
            })
        };
        let (a, b, c) = (
            num(coords_cols[0])?,
            num(coords_cols[1])?,
            num(coords_cols[2])?,
        );
        coords.push(if cylindrical {
            crate::model::geometry::cylindrical_to_cartesian(a, b, c)
        } else {
            [a, b, c]
        });
        ms.push(num(mass)?);
        grids.push(r.get(grid).unwrap_or("").to_string());
    }
    let points = crate::coupling::MassPoints::new(coords, ms).map_err(|e| e.to_string())?;
    Ok(GridMasses {
        grids,
        points,
        cylindrical,
    })
}

/// The mass points and matched translational mode shapes of `flexspace coupling` (and its
/// rerun pictures).
#[derive(Clone, Debug)]
pub struct CouplingInputs {
    /// The points file.
    pub masses: GridMasses,
    /// T1 T2 T3 of every mode at the mass points, in the points file's order.
    pub shapes: crate::coupling::ModeShapes,
    /// `"grid id"` or `"order"`.
    pub matched_by: &'static str,
    /// Grid points of the modal model.
    pub model_grids: usize,
}

/// The inputs of `flexspace coupling MODES --masses POINTS.csv`: the translational mode shapes
/// in MODES matched to the points and masses of a CSV file (see [`parse_mass_points`]).
///
/// MODES is a NASTRAN punch file, a modal CSV or a Matrix Market file (see
/// [`crate::io::modal`]). When it names its grids (punch, CSV, Matrix Market with
/// `% grids:` lines) the points are matched to them by grid id — the model's other grids carry
/// no lumped mass and are left out; otherwise (a Matrix Market file without ids, 3 or 6 rows per
/// point) the rows are taken in the order of the masses file. Rotations (R1 R2 R3) carry no
/// lumped mass and are not used.
///
/// # Errors
/// Unreadable or malformed files (the line is named), a masses grid the model lacks, shapes,
/// every [`crate::coupling::CouplingError`].
pub fn coupling_inputs(
    modes: &Path,
    masses: &Path,
    opts: &crate::io::modal::ModalReadOptions,
) -> Result<CouplingInputs, Error> {
    let text = std::fs::read_to_string(masses)
        .map_err(|e| Error::Usage(format!("{}: {e}", masses.display())))?;
    let gm =
        parse_grid_masses(&text).map_err(|e| Error::Usage(format!("{}: {e}", masses.display())))?;
    let k = gm.points.coords.len();
    let is_mtx = modes
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mtx"));
    let by_order = |phi: faer::Mat<f64>| -> Result<faer::Mat<f64>, Error> {
        let per = if phi.nrows() == 3 * k {
            3
        } else if phi.nrows() == 6 * k {
            6
        } else {
            return Err(Error::Usage(format!(
                "{}: {} rows, but {} points need 3 or 6 rows each ({} or {})",
                modes.display(),
                phi.nrows(),
                k,
                3 * k,
                6 * k
            )));
        };
        Ok(faer::Mat::<f64>::from_fn(3 * k, phi.ncols(), |r, n| {
            phi[(per * (r / 3) + r % 3, n)]
        }))
    };
    let three_rows = if is_mtx {
        Some(read_dense(modes)?).filter(|d| d.nrows() == 3 * k)
    } else {
        None
    };
    let (t, matched_by, model_grids) = if let Some(d) = three_rows {
        (by_order(d)?, "order", k)
    } else {
        let f = crate::io::modal::read_modal_data(modes, opts)?;
        if f.grid_ids_given {
            let ids = gm.ids().ok_or_else(|| {
                Error::Usage(format!(
                    "{}: the grid column must hold integer grid ids to match the grids of {}",
                    masses.display(),
                    modes.display()
                ))
            })?;
            (
                f.data.translations_at(&ids)?,
                "grid id",
                f.data.grids().len(),
            )
        } else {
            (by_order(f.data.shapes.clone())?, "order", k)
        }
    };
    let shapes = crate::coupling::ModeShapes::new(t, k)?;
    Ok(CouplingInputs {
        masses: gm,
        shapes,
        matched_by,
        model_grids,
    })
}

/// `flexspace coupling MODES --masses POINTS.csv`: H and L (eqs 6.12–6.13); see
/// [`coupling_inputs`] for how the files are read and matched.
///
/// # Errors
/// As [`coupling_inputs`]; every [`crate::coupling::CouplingError`].
pub fn coupling_summary(
    modes: &Path,
    masses: &Path,
    opts: &crate::io::modal::ModalReadOptions,
) -> Result<CouplingSummary, Error> {
    use crate::coupling::{first_moment_coefficients, modal_coupling_coefficients};
    let CouplingInputs {
        masses: gm,
        shapes,
        matched_by,
        model_grids,
    } = coupling_inputs(modes, masses, opts)?;
    let pts = gm.points;
    let k = pts.coords.len();
    let h = first_moment_coefficients(&pts, &shapes)?;
    let l = modal_coupling_coefficients(&pts, &shapes)?;
    let nm = shapes.count();
    let l_trace = (0..nm)
        .map(|m| {
            (0..nm)
                .map(|n| (0..3).map(|a| l.l[a][a][(m, n)]).sum())
                .collect()
        })
        .collect();
    let mut entries = Vec::new();
    for m in 0..nm {
        for n in 0..nm {
            if m == n {
                continue;
            }
            for a in 0..3 {
                for b in 0..3 {
                    entries.push(CouplingEntry {
                        m,
                        n,
                        alpha: a,
                        beta: b,
                        value: l.l[a][b][(m, n)],
                    });
                }
            }
        }
    }
    entries.sort_by(|x, y| y.value.abs().total_cmp(&x.value.abs()));
    entries.truncate(10);
    Ok(CouplingSummary {
        matched_by,
        model_grids,
        massless_grids: model_grids - k,
        points: k,
        modes: nm,
        total_mass: pts.total(),
        center: pts.center(),
        inertia: pts.inertia(),
        h,
        l_trace,
        largest_intermodal: entries,
    })
}

/// Parses an actuator `GRID:DOF` (or `GRID,DOF`), DOF 1–6 or T1 T2 T3 R1 R2 R3, as Table 5.1
/// lists them (`128:2`).
///
/// # Errors
/// A message naming the text.
pub fn parse_actuator(text: &str) -> Result<crate::model::GridDof, String> {
    text.parse().map_err(|e| format!("actuator {e}"))
}

/// The structural verdict of `flexspace actuators`.
#[derive(Clone, Debug, Serialize)]
pub struct ActuatorsStructural {
    /// Entries of φᵀB_c with |value| ≤ this count as zero (the report's 10⁻⁵ by default, §V.3).
    pub zero_tol: f64,
    /// Lin's verdict on the 2m-state pattern of eq 5.4.
    pub controllable: bool,
    /// States (0-based; 0..m the modal amplitudes, m..2m their rates) no actuator reaches.
    pub unreachable_states: Vec<usize>,
    /// Term rank of `[A B]` (2m when there is no dilation).
    pub term_rank_ab: usize,
}

/// The numerical verdict of `flexspace actuators`, on `B̃ = diag(1/mᵢ)φᵀB_c` with the entries
/// `|φᵀB_c| ≤ zero_tol` set to zero (as the report treats them, §V.3).
#[derive(Clone, Debug, Serialize)]
pub struct ActuatorsNumerical {
    /// Whether the frequency-cluster test finds every cluster controlled
    /// ([`crate::control::modal_controllability`]).
    pub controllable: bool,
    /// The margin: the smallest σ_min over the clusters of `B̃ = diag(1/mᵢ)φᵀB_c`.
    pub margin: f64,
    /// The modes (0-based) of the weakest cluster.
    pub weakest_modes: Vec<usize>,
    /// The rank tolerance used (the SVD's backward error, `max(m, p) · ε · ‖B̃‖₂`).
    pub tolerance: f64,
    /// Whether the margin exceeds the zero threshold too: when it does not, the verdict rests on
    /// entries no larger than those the data says are zero (the report's set (1 2 3 4 5 12):
    /// margin 2.8 · 10⁻⁷ against 10⁻⁵), so a model within the data's precision may not be
    /// controllable.
    pub margin_exceeds_zero_tol: bool,
    /// Every cluster.
    pub clusters: Vec<crate::control::ModalCluster>,
    /// The staircase on the m-state pair (−Ω², B̃), the independent check (reduction theorem,
    /// Ch. III): its verdict and the controllable dimension of the 2m-state pair.
    pub staircase_controllable: bool,
    /// Controllable dimension (of 2m) by the staircase.
    pub staircase_dim: usize,
}

/// The output of `flexspace actuators`.
#[derive(Clone, Debug, Serialize)]
pub struct ActuatorsSummary {
    /// The modal data's format.
    pub format: crate::io::modal::ModalFormat,
    /// Grid points of the model.
    pub grids: usize,
    /// Modes.
    pub modes: usize,
    /// The actuators as given, `"grid:dof"`.
    pub actuators: Vec<String>,
    /// Frequencies (rad/s).
    pub frequencies: Vec<f64>,
    /// Whether the modal masses came from the file or the options (else 1: NASTRAN's
    /// mass-normalised shapes).
    pub modal_masses_given: bool,
    /// Modes whose small negative eigenvalue was read as a rigid-body mode, with the eigenvalue.
    pub rigid_clamped: Vec<(usize, f64)>,
    /// φᵀB_c, modes × actuators (row-major).
    pub phi_t_bc: Vec<Vec<f64>>,
    /// The structural verdict.
    pub structural: ActuatorsStructural,
    /// The numerical verdict.
    pub numerical: ActuatorsNumerical,
    /// What the reader skipped.
    pub notes: Vec<String>,
}

/// `flexspace actuators MODES --actuator G:D …`: φᵀB_c for unit actuators at (grid, dof)
/// (Table 5.1's form), the structural verdict of the eq 5.4 pattern (§V.3) and the numerical
/// verdict with its margin (frequency clusters, checked by the staircase).
///
/// # Errors
/// File errors, an actuator at a grid or dof the model lacks, no actuators, a modal file
/// without frequencies (a CSV without an `omega` row, a Matrix Market file without `% omega:`),
/// kernel errors.
pub fn actuators_summary(
    modes: &Path,
    actuators: &[crate::model::GridDof],
    zero_tol: f64,
    opts: &crate::io::modal::ModalReadOptions,
) -> Result<ActuatorsSummary, Error> {
    use crate::control::{
        modal_controllability, second_order_controllability, ControllabilityOptions,
        ModalControllabilityOptions,
    };
    if actuators.is_empty() {
        return Err(Error::Usage("give at least one --actuator GRID:DOF".into()));
    }
    if !(zero_tol.is_finite() && zero_tol >= 0.0) {
        return Err(Error::Usage(format!(
            "--zero-tol {zero_tol}: must be finite and >= 0"
        )));
    }
    let f = crate::io::modal::read_modal_data(modes, opts)?;
    if !f.frequencies_given {
        return Err(Error::Usage(format!(
            "{}: the file gives no frequencies (a CSV needs an 'omega' row, a Matrix Market file '% omega:' lines); the controllability of eq 5.4 depends on them",
            modes.display()
        )));
    }
    let d = &f.data;
    let nm = d.modes();
    let pb = d.modal_input(actuators)?;
    let p = actuators.len();
    let rows_pb: Vec<Vec<f64>> = (0..nm)
        .map(|i| (0..p).map(|j| pb[(i, j)]).collect())
        .collect();
    // structural: -Omega^2 on the diagonal where omega > 0, B pattern of phi^T B_c
    let k = Pattern::from_entries(
        nm,
        nm,
        (0..nm).filter(|&i| d.frequencies[i] > 0.0).map(|i| (i, i)),
    )?;
    let b = Pattern::from_dense(&rows_pb, zero_tol)?;
    let (pa, pbb) = crate::structure::second_order_pattern(&k, &Pattern::empty(nm, nm), &b)?;
    let sv = structural_controllability(&pa, &pbb)?;
    // numerical: B~ = diag(1/m) phi^T B_c, with the entries the structural test counts as zero
    // set to zero (the report's modelling decision, section V.3, applied to both tests)
    let bt = faer::Mat::<f64>::from_fn(nm, p, |i, j| {
        let v = pb[(i, j)];
        if v.abs() <= zero_tol {
            0.0
        } else {
            v / d.modal_masses[i]
        }
    });
    let mc = modal_controllability(
        &d.frequencies,
        bt.as_ref(),
        &ModalControllabilityOptions::default(),
    )?;
    let a = faer::Mat::<f64>::from_fn(nm, nm, |i, j| {
        if i == j {
            -d.frequencies[i] * d.frequencies[i]
        } else {
            0.0
        }
    });
    let st = second_order_controllability(
        a.as_ref(),
        None,
        bt.as_ref(),
        &ControllabilityOptions::default(),
    )?;
    Ok(ActuatorsSummary {
        format: f.format,
        grids: d.grids().len(),
        modes: nm,
        actuators: actuators.iter().map(ToString::to_string).collect(),
        frequencies: d.frequencies.clone(),
        modal_masses_given: f.modal_masses_given,
        rigid_clamped: f.rigid_clamped.clone(),
        phi_t_bc: rows_pb,
        structural: ActuatorsStructural {
            zero_tol,
            controllable: sv.controllable,
            unreachable_states: sv.unreachable_states,
            term_rank_ab: sv.term_rank_ab,
        },
        numerical: ActuatorsNumerical {
            controllable: mc.controllable,
            margin: mc.margin,
            weakest_modes: mc.weakest_modes(),
            tolerance: mc.tolerance,
            margin_exceeds_zero_tol: mc.margin > zero_tol,
            clusters: mc.clusters,
            staircase_controllable: st.controllable,
            staircase_dim: st.controllable_dim,
        },
        notes: f.notes,
    })
}

/// The output of `flexspace fe`.
#[derive(Clone, Debug, Serialize)]
pub struct FeSummary {
    /// Nodes.
    pub nodes: usize,
    /// Frame and bar elements.
    pub elements: usize,
    /// Active dof (free, stiffened or loaded with mass).
    pub active_dof: usize,
    /// Free dof dropped as neither stiffened nor loaded (global numbering 6·node + d, 0-based).
    pub inactive_dof: Vec<usize>,
    /// Total mass (kg).
    pub total_mass: f64,
    /// The modes: eigenvalues, frequencies (rad/s), residuals, method, shift, dimension.
    pub modes: crate::fe::eigen::Modes,
    /// Frequencies in Hz.
    pub frequencies_hz: Vec<f64>,
    /// Milliseconds: assembly, eigensolution.
    pub timings_ms: [f64; 2],
    /// The punch file written, if any.
    pub punch: Option<String>,
}

/// `flexspace fe MODEL.toml --modes N [--pch OUT.pch]`: assembles the frame/bar model
/// ([`crate::fe::input`]), computes its lowest N modes, and optionally writes them as a NASTRAN
/// punch file (all six dof of every node; fixed and inactive dof zero) for `actuators` and
/// `coupling`.
///
/// # Errors
/// Unreadable or malformed model files (the item is named), [`crate::fe::FeError`], write
/// errors.
pub fn fe_summary(model: &Path, modes: usize, pch: Option<&Path>) -> Result<FeSummary, Error> {
    fe_run(model, modes, pch).map(|r| r.summary)
}

/// What `flexspace fe` computed: the summary, the model and the mode shapes on all six dof of
/// every node (fixed and inactive dof zero), for the rerun pictures.
#[derive(Clone, Debug)]
pub struct FeRun {
    /// The summary.
    pub summary: FeSummary,
    /// The model.
    pub model: crate::fe::FeModel,
    /// 6 rows per node, one column per mode.
    pub shapes: faer::Mat<f64>,
}

/// [`fe_summary`], keeping the model and the full shapes.
///
/// # Errors
/// As [`fe_summary`].
pub fn fe_run(model: &Path, modes: usize, pch: Option<&Path>) -> Result<FeRun, Error> {
    let text = std::fs::read_to_string(model)
        .map_err(|e| Error::Usage(format!("{}: {e}", model.display())))?;
    let m = crate::fe::input::parse_fe_model(&text)
        .map_err(|e| Error::Usage(format!("{}: {e}", model.display())))?;
    let t0 = Instant::now();
    let a = m.assemble()?;
    let ta = ms(t0);
    let t1 = Instant::now();
    let md = crate::fe::eigen::lowest_modes(&a.k, &a.m, modes, &Default::default())?;
    let tm = ms(t1);
    let n = m.nodes.len();
    let mut shapes = faer::Mat::<f64>::zeros(6 * n, modes);
    for (r, &g) in a.dofs.iter().enumerate() {
        for c in 0..modes {
            shapes[(g, c)] = md.shapes[(r, c)];
        }
    }
    let punch = if let Some(path) = pch {
        let data = crate::model::ModalData::new(
            m.ids.clone(),
            shapes.clone(),
            md.frequencies.clone(),
            vec![1.0; modes],
        )?;
        let text = crate::io::write_punch(&crate::io::modal::modal_data_to_punch(
            &data,
            &format!(
                "FLEXSPACE FE {}",
                model
                    .file_name()
                    .and_then(|s| s.to_str())
                    .unwrap_or("MODEL")
            ),
        ))?;
        write_atomic(path, &text)?;
        Some(path.display().to_string())
    } else {
        None
    };
    let summary = FeSummary {
        nodes: m.nodes.len(),
        elements: m.frames.len() + m.bars.len(),
        active_dof: a.dofs.len(),
        inactive_dof: a.inactive.clone(),
        total_mass: a.total_mass,
        frequencies_hz: md
            .frequencies
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect(),
        modes: md,
        timings_ms: [ta, tm],
        punch,
    };
    Ok(FeRun {
        summary,
        model: m,
        shapes,
    })
}

/// One of the report's named modes (Fig. 5.3) beside the Hoop/Column-like model's.
#[derive(Clone, Debug, Serialize)]
pub struct ModeComparison {
    /// The report's mode (0-based; the report numbers it one higher).
    pub report_mode: usize,
    /// The report's name.
    pub report_label: String,
    /// The first not yet matched mode of the model with that name (0-based), if any of the
    /// computed modes has it.
    pub model_mode: Option<usize>,
    /// Its frequency (rad/s).
    pub model_frequency: Option<f64>,
    /// Whether it is at the report's position.
    pub same_position: bool,
}

/// One actuator set of the 13-mode study, with its numerical margin.
#[derive(Clone, Debug, Serialize)]
pub struct HoopColumnSet {
    /// Table 5.1's actuators (0-based).
    pub set: Vec<usize>,
    /// Lin's structural verdict on the 26-state pattern of eq 5.4 (zero threshold 10⁻⁵).
    pub structural: bool,
    /// The frequency-cluster test on `diag(1/mᵢ)φᵀB_c` (entries ≤ 10⁻⁵ zero).
    pub numerical: bool,
    /// Its margin (smallest σ_min over the clusters).
    pub margin: f64,
    /// The modes (0-based) of the weakest cluster.
    pub weakest_modes: Vec<usize>,
}

/// The report's §V.3 study repeated on the model's first 13 modes.
#[derive(Clone, Debug, Serialize)]
pub struct HoopColumnStudy {
    /// Modes used (13, as the report).
    pub modes: usize,
    /// Minimum number of Table 5.1's actuators for structural controllability.
    pub min_count: usize,
    /// How many sets of that size work.
    pub count: u64,
    /// The ten minimum sets of largest numerical margin.
    pub best: Vec<HoopColumnSet>,
    /// The report's two sets, (1 2 3 4 5 12) and (1 2 3 4 6 7) (1-based).
    pub report_sets: Vec<HoopColumnSet>,
    /// φᵀB_c (13 × 13; modes × actuators) with the shapes normalised to max |φ| = 1, as Table 5.2.
    pub phi_t_bc: Vec<Vec<f64>>,
}

/// The output of `flexspace hoop-column`.
#[derive(Clone, Debug, Serialize)]
pub struct HoopColumnSummary {
    /// The assumptions used.
    pub spec: crate::fe::hoop_column::HoopColumnSpec,
    /// Nodes, elements, active dof.
    pub nodes: usize,
    /// Frame and bar elements.
    pub elements: usize,
    /// Total mass (kg): Table 6.1's 9803 lb.
    pub total_mass_kg: f64,
    /// Milliseconds: assembly, eigensolution.
    pub timings_ms: [f64; 2],
    /// The largest relative residual of the computed modes.
    pub max_residual: f64,
    /// The computed ω of the six rigid-body modes (rad/s), before the canonical basis replaced
    /// them, and how far that basis lies outside their span.
    pub rigid_computed: Vec<f64>,
    /// See `rigid_computed`.
    pub rigid_span_error: f64,
    /// Every mode named.
    pub modes: Vec<crate::fe::hoop_column::ModeClass>,
    /// The report's mode list beside the model's.
    pub comparison: Vec<ModeComparison>,
    /// The files written (punch, masses), when `--out` was given.
    pub files: Vec<String>,
    /// `flexspace actuators` on the punch file with Table 5.1's actuators (all modes).
    pub actuators: ActuatorsSummary,
    /// The §V.3 study on the first 13 modes.
    pub study: HoopColumnStudy,
    /// `flexspace coupling` on the punch file and the masses file.
    pub coupling: CouplingSummary,
}

/// Writes `text` to `path` through a temporary `<name>.<ext>.partial` renamed into place, so that
/// a failure leaves no partial output file behind (removed on error).
///
/// # Errors
/// The write or rename error, naming the path.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), Error> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let tmp = path.with_extension(format!("{ext}.partial"));
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            Error::Usage(format!("{}: {e}", path.display()))
        })
}

/// Reads a [`crate::fe::hoop_column::HoopColumnSpec`] TOML file (unknown fields are errors).
///
/// # Errors
/// An unreadable file, a TOML error or unknown field, in one line naming the file.
pub fn read_hoop_column_spec(path: &Path) -> Result<crate::fe::hoop_column::HoopColumnSpec, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Usage(format!("{}: {e}", path.display())))?;
    toml::from_str(&text).map_err(|e| {
        Error::Usage(format!(
            "{}: {}",
            path.display(),
            e.to_string().lines().collect::<Vec<_>>().join(" ")
        ))
    })
}

/// `flexspace hoop-column [--spec FILE.toml] [--modes N] [--out DIR]`: builds the
/// Hoop/Column-like model ([`crate::fe::hoop_column`]), computes its lowest `modes` modes,
/// writes them as a NASTRAN punch file (shapes normalised to max |φ| = 1 as the report's
/// Table 5.2 reads, the modal masses then `1/max²`) with a grid-masses CSV, and runs both files
/// through `actuators` (Table 5.1's 13 actuators) and `coupling`; then repeats the report's
/// §V.3 study (minimum actuator sets, the two named sets) on the first 13 modes. Without
/// `out`, the files go to a temporary directory that is removed afterwards.
///
/// # Errors
/// An unreadable spec file or one with an unknown field or bad value (named), fewer than 13
/// modes, the model's and kernels' errors, write errors.
pub fn hoop_column_summary(
    spec: Option<&Path>,
    modes: usize,
    out: Option<&Path>,
) -> Result<(HoopColumnSummary, crate::fe::hoop_column::HoopColumnModes), Error> {
    use crate::fe::hoop_column::{hoop_column_modes, HoopColumnSpec, REPORT_MODE_LIST};
    let spec: HoopColumnSpec = match spec {
        Some(p) => read_hoop_column_spec(p)?,
        None => HoopColumnSpec::default(),
    };
    const STUDY: usize = 13;
    if modes < STUDY {
        return Err(Error::Usage(format!(
            "--modes {modes}: the report's study needs at least {STUDY}"
        )));
    }
    let run = hoop_column_modes(&spec, modes)?;
    let hc = &run.hc;
    let n = hc.model.nodes.len();
    // NORM=MAX: each shape scaled to max |phi| = 1, modal mass 1/s^2
    let mut shapes = run.shapes.clone();
    let mut masses = Vec::with_capacity(modes);
    for c in 0..modes {
        let s = (0..6 * n).fold(0.0_f64, |a, r| a.max(shapes[(r, c)].abs()));
        for r in 0..6 * n {
            shapes[(r, c)] /= s;
        }
        masses.push(1.0 / (s * s));
    }
    let data = crate::model::ModalData::new(
        hc.model.ids.clone(),
        shapes,
        run.frequencies.clone(),
        masses.clone(),
    )?
    .with_coordinates(hc.model.nodes.clone())?;
    let punch = crate::io::write_punch(&crate::io::modal::modal_data_to_punch(
        &data,
        "FLEXSPACE HOOP/COLUMN-LIKE MODEL",
    ))?;
    let mut csv_text =
        String::from("# Table 6.1 masses (kg) at the model's grid points (m)\ngrid,mass,x,y,z\n");
    for &(g, kg) in &hc.masses {
        let p = data.coordinate(g)?.unwrap_or([0.0; 3]);
        csv_text.push_str(&format!("{g},{kg:e},{:e},{:e},{:e}\n", p[0], p[1], p[2]));
    }
    let (dir, temporary) = match out {
        Some(d) => {
            std::fs::create_dir_all(d)
                .map_err(|e| Error::Usage(format!("{}: {e}", d.display())))?;
            (d.to_path_buf(), false)
        }
        None => {
            let d =
                std::env::temp_dir().join(format!("flexspace-hoop-column-{}", std::process::id()));
            std::fs::create_dir_all(&d)
                .map_err(|e| Error::Usage(format!("{}: {e}", d.display())))?;
            (d, true)
        }
    };
    let pch = dir.join("hoop_column.pch");
    let mcsv = dir.join("hoop_column_masses.csv");
    let result = (|| -> Result<(ActuatorsSummary, CouplingSummary), Error> {
        write_atomic(&pch, &punch)?;
        write_atomic(&mcsv, &csv_text)?;
        let actuators = crate::report::table5_1_actuators()?;
        let opts = crate::io::modal::ModalReadOptions {
            modal_masses: Some(masses.clone()),
            ..Default::default()
        };
        let a = actuators_summary(&pch, &actuators, 1e-5, &opts)?;
        let c = coupling_summary(&pch, &mcsv, &Default::default())?;
        Ok((a, c))
    })();
    if temporary {
        let _ = std::fs::remove_dir_all(&dir);
    }
    let (act, coupling) = result?;
    // the 13-mode study, from what `actuators` read back
    let phi: Vec<Vec<f64>> = act.phi_t_bc[..STUDY].to_vec();
    let (pa, pb) = crate::report::hoop_column_modal_pattern(&phi, 6, 1e-5)?;
    let sets = crate::structure::minimum_actuator_sets(&pa, &pb, &Default::default())?;
    let w = &act.frequencies[..STUDY];
    let judge = |set: &[usize]| -> Result<HoopColumnSet, Error> {
        let bs = pb.select_columns(set)?;
        let sv = structural_controllability(&pa, &bs)?;
        let bt = faer::Mat::<f64>::from_fn(STUDY, set.len(), |i, j| {
            let v = phi[i][set[j]];
            if v.abs() <= 1e-5 {
                0.0
            } else {
                v / masses[i]
            }
        });
        let mc = crate::control::modal_controllability(w, bt.as_ref(), &Default::default())?;
        Ok(HoopColumnSet {
            set: set.to_vec(),
            structural: sv.controllable,
            numerical: mc.controllable,
            margin: mc.margin,
            weakest_modes: mc.weakest_modes(),
        })
    };
    let mut judged = sets
        .subsets
        .iter()
        .map(|s| judge(s))
        .collect::<Result<Vec<_>, _>>()?;
    judged.sort_by(|p, q| {
        q.margin
            .total_cmp(&p.margin)
            .then_with(|| p.set.cmp(&q.set))
    });
    judged.truncate(10);
    let report_sets = [vec![0, 1, 2, 3, 4, 11], vec![0, 1, 2, 3, 5, 6]]
        .iter()
        .map(|s| judge(s))
        .collect::<Result<Vec<_>, _>>()?;
    // the report's mode list
    let mut used = vec![false; modes];
    let comparison = REPORT_MODE_LIST
        .iter()
        .map(|&(rm, label)| {
            let found = run
                .classes
                .iter()
                .find(|c| !used[c.mode] && c.label.starts_with(label))
                .map(|c| c.mode);
            if let Some(k) = found {
                used[k] = true;
            }
            ModeComparison {
                report_mode: rm,
                report_label: label.to_string(),
                model_mode: found,
                model_frequency: found.map(|k| run.frequencies[k]),
                same_position: found == Some(rm),
            }
        })
        .collect();
    let summary = HoopColumnSummary {
        spec,
        nodes: n,
        elements: hc.model.frames.len() + hc.model.bars.len(),
        total_mass_kg: hc.masses.iter().map(|m| m.1).sum(),
        timings_ms: run.timings_ms,
        max_residual: run.residuals.iter().fold(0.0_f64, |a, &b| a.max(b)),
        rigid_computed: run.rigid_computed.clone(),
        rigid_span_error: run.rigid_span_error,
        modes: run.classes.clone(),
        comparison,
        files: if temporary {
            Vec::new()
        } else {
            vec![pch.display().to_string(), mcsv.display().to_string()]
        },
        actuators: act,
        study: HoopColumnStudy {
            modes: STUDY,
            min_count: sets.min_count,
            count: sets.count,
            best: judged,
            report_sets,
            phi_t_bc: phi,
        },
        coupling,
    };
    Ok((summary, run))
}
