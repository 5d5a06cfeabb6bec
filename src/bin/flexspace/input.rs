//! File reading shared by the subcommands: every reader names the file in its errors.

use std::path::{Path, PathBuf};

use flexspace::coupling::ModeShapes;
use flexspace::io::modal::ModalReadOptions;
use flexspace::io::{
    read_matrix_market_pattern, read_matrix_market_with, GridMasses, MtxField, MtxPattern,
    MtxReadOptions,
};
use flexspace::Threads;

use crate::output::{usage, CliError};

/// Largest order accepted for the dense O(n³) commands (charpoly, controllability, care, lqr,
/// place, eig's blocks, actuators' modes): beyond it a solve no longer finishes in minutes on
/// one core, so the request is refused up front.
pub const MAX_DENSE_ORDER: usize = 4000;

/// The state-space model (A, B, C and an optional D) of the model commands (`reduce`, `norm`,
/// `freqresp`), as Matrix Market files.
#[derive(clap::Args)]
pub struct ModelFiles {
    /// The state matrix A (Matrix Market, n x n).
    #[arg(long)]
    pub a: PathBuf,
    /// The input matrix B (Matrix Market, n x m).
    #[arg(long)]
    pub b: PathBuf,
    /// The output matrix C (Matrix Market, p x n).
    #[arg(long)]
    pub c: PathBuf,
    /// The feedthrough D (Matrix Market, p x m; zero when absent).
    #[arg(long)]
    pub d: Option<PathBuf>,
}

impl ModelFiles {
    /// (A, B, C, D), D zero when its file is absent; the shapes are the kernels' to check.
    pub fn read(&self) -> Result<[faer::Mat<f64>; 4], CliError> {
        let a = read_dense_square(&self.a)?;
        let b = read_dense(&self.b)?;
        let c = read_dense(&self.c)?;
        let d = match &self.d {
            Some(p) => read_dense(p)?,
            None => faer::Mat::zeros(c.nrows(), b.ncols()),
        };
        Ok([a, b, c, d])
    }
}

/// The whole text of a file.
pub fn read_text(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| usage(format!("{}: {e}", path.display())))
}

/// The display name of a path, for the library's messages.
pub fn name(path: &Path) -> String {
    path.display().to_string()
}

/// The threads of `--threads`, set once by `main` before a command runs.
static THREADS: std::sync::OnceLock<Threads> = std::sync::OnceLock::new();

/// Sets the threads of `--threads` (0: every core).
pub fn set_threads(n: usize) {
    let _ = THREADS.set(Threads::new(n));
}

/// The threads of `--threads` (one when unset).
pub fn threads() -> Threads {
    THREADS.get().copied().unwrap_or_default()
}

/// The Matrix Market reader's options: the threads of `--threads`.
fn read_options() -> MtxReadOptions {
    let mut o = MtxReadOptions::default();
    o.threads = threads();
    o
}

/// A Matrix Market file as a pattern with the zero threshold.
pub fn read_pattern(path: &Path, zero_tol: f64) -> Result<MtxPattern, CliError> {
    Ok(read_matrix_market_pattern(path, zero_tol, &read_options())?)
}

/// A real matrix from a Matrix Market file, dense; a pattern file or more than
/// [`MAX_DENSE_ORDER`] rows or columns is refused.
pub fn read_dense(path: &Path) -> Result<faer::Mat<f64>, CliError> {
    let m = read_matrix_market_with(path, &read_options())?;
    if m.field == MtxField::Pattern {
        return Err(usage(format!(
            "{}: a pattern file has no values; this needs a real or integer matrix",
            path.display()
        )));
    }
    let (r, c) = (m.matrix.nrows(), m.matrix.ncols());
    if r > MAX_DENSE_ORDER || c > MAX_DENSE_ORDER {
        return Err(usage(format!(
            "{}: {r} x {c} exceeds the dense limit {MAX_DENSE_ORDER} (O(n^3) work)",
            path.display()
        )));
    }
    Ok(m.to_dense())
}

/// As [`read_dense`], square.
pub fn read_dense_square(path: &Path) -> Result<faer::Mat<f64>, CliError> {
    let a = read_dense(path)?;
    if a.nrows() != a.ncols() {
        return Err(usage(format!(
            "{}: the matrix must be square, but it is {} x {}",
            path.display(),
            a.nrows(),
            a.ncols()
        )));
    }
    Ok(a)
}

/// `A` (square) and `B` (n rows) of a pair.
pub fn read_pair(a: &Path, b: &Path) -> Result<(faer::Mat<f64>, faer::Mat<f64>), CliError> {
    let am = read_dense_square(a)?;
    let bm = read_dense(b)?;
    if bm.nrows() != am.nrows() {
        let n = am.nrows();
        return Err(usage(format!(
            "{}: B has {} rows but A is {n} x {n}",
            b.display(),
            bm.nrows()
        )));
    }
    Ok((am, bm))
}

/// The pair (A, B) of `controllability`, `place`, `care` and `lqr`.
#[derive(Clone, Debug, clap::Args)]
pub struct PairFiles {
    /// The state matrix A (Matrix Market, n x n).
    #[arg(long)]
    pub a: PathBuf,
    /// The input matrix B (Matrix Market, n x m).
    #[arg(long)]
    pub b: PathBuf,
}

impl PairFiles {
    /// Reads A (square) and B (n rows).
    pub fn read(&self) -> Result<(faer::Mat<f64>, faer::Mat<f64>), CliError> {
        read_pair(&self.a, &self.b)
    }
}

/// The data files of `flexspace care` and `flexspace lqr` (one set of options for both).
#[derive(Clone, Debug, clap::Args)]
pub struct RiccatiFiles {
    /// A and B.
    #[command(flatten)]
    pub pair: PairFiles,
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

/// The matrices of a CARE: A, B, Q, R and the cross term N.
pub struct Riccati {
    pub a: faer::Mat<f64>,
    pub b: faer::Mat<f64>,
    pub q: faer::Mat<f64>,
    pub r: faer::Mat<f64>,
    pub n: Option<faer::Mat<f64>>,
}

impl RiccatiFiles {
    /// Reads the files; Q and R default to identities.
    pub fn read(&self) -> Result<Riccati, CliError> {
        let (a, b) = self.pair.read()?;
        let (n, m) = (a.nrows(), b.ncols());
        let q = match &self.q {
            Some(p) => read_dense_square(p)?,
            None => faer::Mat::<f64>::identity(n, n),
        };
        let r = match &self.r {
            Some(p) => read_dense_square(p)?,
            None => faer::Mat::<f64>::identity(m, m),
        };
        let n = match &self.n {
            Some(p) => Some(read_dense(p)?),
            None => None,
        };
        Ok(Riccati { a, b, q, r, n })
    }
}

/// A poles file (see [`flexspace::io::parse_poles`]).
pub fn read_poles(path: &Path) -> Result<Vec<faer::c64>, CliError> {
    Ok(flexspace::io::parse_poles(&read_text(path)?, &name(path))?)
}

/// A mass-points CSV (see [`flexspace::io::parse_grid_masses`]).
pub fn read_masses(path: &Path) -> Result<GridMasses, CliError> {
    Ok(flexspace::io::parse_grid_masses(
        &read_text(path)?,
        &name(path),
    )?)
}

/// A Hoop/Column spec (TOML; unknown fields are errors).
pub fn read_hoop_column_spec(
    path: &Path,
) -> Result<flexspace::hoop_column::HoopColumnSpec, CliError> {
    Ok(flexspace::io::parse_toml(&read_text(path)?, &name(path))?)
}

/// A frame/bar model (TOML).
pub fn read_fe_model(path: &Path) -> Result<flexspace::fe::FeModel, CliError> {
    Ok(flexspace::io::parse_fe_model(
        &read_text(path)?,
        &name(path),
    )?)
}

/// The mass points and matched translational mode shapes of `flexspace coupling` (and its
/// rerun pictures).
pub struct CouplingInputs {
    /// The points file.
    pub masses: GridMasses,
    /// T1 T2 T3 of every mode at the mass points, in the points file's order.
    pub shapes: ModeShapes,
    /// `"grid id"` or `"order"`.
    pub matched_by: &'static str,
    /// Grid points of the modal model.
    pub model_grids: usize,
}

/// The translational mode shapes in `modes` matched to the points and masses of a CSV file.
///
/// When the modal file names its grids (punch, CSV, Matrix Market with `% grids:` lines) the
/// points are matched to them by grid id — the model's other grids carry no lumped mass and are
/// left out; otherwise (a Matrix Market file without ids, 3 or 6 rows per point) the rows are
/// taken in the order of the masses file. Rotations carry no lumped mass and are not used.
pub fn coupling_inputs(
    modes: &Path,
    masses: &Path,
    opts: &ModalReadOptions,
) -> Result<CouplingInputs, CliError> {
    let gm = read_masses(masses)?;
    let k = gm.points.coords.len();
    let is_mtx = modes
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mtx"));
    let by_order = |phi: faer::Mat<f64>| -> Result<faer::Mat<f64>, CliError> {
        let per = if phi.nrows() == 3 * k {
            3
        } else if phi.nrows() == 6 * k {
            6
        } else {
            return Err(usage(format!(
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
        let f = flexspace::io::modal::read_modal_data(modes, opts)?;
        if f.grid_ids_given {
            let ids = gm.ids().ok_or_else(|| {
                usage(format!(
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
    let shapes = ModeShapes::new(t, k)?;
    Ok(CouplingInputs {
        masses: gm,
        shapes,
        matched_by,
        model_grids,
    })
}
