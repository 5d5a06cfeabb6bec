//! Chapter II §IV: the control-law examples. The report prints no gains or eigenvalues here;
//! what it states is checked — the pole-clustering algorithm puts every closed-loop pole on
//! one line parallel to the imaginary axis, and the decoupling design of the free-free plate
//! gives 20 % of critical damping to the rigid and fundamental elastic modes and 10 % to the
//! second and third — and the examples' pole maps (open vs closed loop) are returned for
//! rerun.

use std::collections::BTreeMap;

use faer::{c64, Mat};

use super::{compare, golden_rows, Computed, Record, ReportError};
use crate::beam::{FreeFreeMode, Mode, Normalisation};
use crate::control::CareOptions;
use crate::control::{
    care, modal_decoupling, place, prescribed_stability, spillover, ModalModel, ModeTarget,
    PlaceOptions,
};
use crate::data::golden;
use crate::linalg::dense_eigenvalues;

/// An example's open- and closed-loop eigenvalues.
#[derive(Clone, Debug)]
pub struct PoleMap {
    /// Entity name (`snake_case`).
    pub id: &'static str,
    /// What it shows.
    pub title: String,
    /// Open loop.
    pub open_loop: Vec<c64>,
    /// Closed loop.
    pub closed_loop: Vec<c64>,
}

/// The beam of the examples: free-free, nondimensional (frequencies (βₙL)², unit modal mass),
/// the rigid translation and rotation plus elastic modes 1..=`elastic`, undamped.
pub const BEAM_ELASTIC_MODES: usize = 4;
/// Force actuators along the beam (ξ).
pub const BEAM_ACTUATORS: [f64; 3] = [0.0, 0.35, 1.0];
/// The prescribed degree of stability α of the clustering example (nondimensional, a tenth of
/// the first elastic frequency 22.37).
pub const CLUSTER_ALPHA: f64 = 2.0;

/// Modal frequencies and the modal input matrix of the beam with point forces at `xs`.
fn beam_modes(elastic: usize, xs: &[f64]) -> Result<(Vec<f64>, Mat<f64>), ReportError> {
    let kerr = |e: crate::beam::BeamError| ReportError::Kernel {
        what: "beam modes for the control examples",
        message: e.to_string(),
    };
    let mut modes = vec![Mode::Translation, Mode::Rotation];
    modes.extend((1..=elastic).map(Mode::Elastic));
    let mut w = Vec::new();
    let mut bm = Mat::<f64>::zeros(modes.len(), xs.len());
    for (i, m) in modes.iter().enumerate() {
        let f = FreeFreeMode::new(*m, Normalisation::UnitModalMass).map_err(kerr)?;
        w.push(match m {
            Mode::Elastic(n) => crate::beam::free_free_root(*n).map_err(kerr)?.powi(2),
            _ => 0.0,
        });
        for (j, &x) in xs.iter().enumerate() {
            bm[(i, j)] = f.shape(x).map_err(kerr)?.phi;
        }
    }
    Ok((w, bm))
}

/// `[q; q̇]` state space of undamped modes driven by `bm`.
fn modal_state_space(w: &[f64], bm: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
    let n = w.len();
    let a = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, false) if j - n == i => 1.0,
        (false, true) if i - n == j => -w[j] * w[j],
        _ => 0.0,
    });
    let b = Mat::from_fn(
        2 * n,
        bm.ncols(),
        |i, j| if i < n { 0.0 } else { bm[(i - n, j)] },
    );
    (a, b)
}

/// The plate-like modal model of the decoupling example: three rigid rotations and three
/// elastic modes, unit modal masses, frequencies in units of the fundamental, six actuators.
/// The report's Fig. 4 (actuator positions) and Ref. 10's plate data are not in the
/// transcription: the elastic frequency ratios are those of the first three modes of a
/// free-free square plate (about 13.5 : 19.6 : 24.3, Leissa 1969), the actuator influence
/// matrix is a fixed well-conditioned one, and the rigid modes close at half the fundamental
/// frequency. With six independent actuators on six modes the damping ratios do not depend on
/// any of these choices (`proptests/modal.rs` checks random ones).
fn plate_like() -> (Mat<f64>, Mat<f64>, Mat<f64>, Vec<ModeTarget>) {
    let w = [0.0, 0.0, 0.0, 1.0, 19.6 / 13.5, 24.3 / 13.5];
    let m = Mat::<f64>::identity(6, 6);
    let k = Mat::from_fn(6, 6, |i, j| if i == j { w[i] * w[i] } else { 0.0 });
    // actuator influence: a fixed matrix with entries in [-1, 1] and cond ≈ 5
    let e = Mat::from_fn(6, 6, |i, j| {
        let x = ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0;
        x + if i == j { 2.0 } else { 0.0 }
    });
    let t = vec![
        ModeTarget::new(0.2, 0.5),
        ModeTarget::new(0.2, 0.5),
        ModeTarget::new(0.2, 0.5),
        ModeTarget::damping(0.2),
        ModeTarget::damping(0.1),
        ModeTarget::damping(0.1),
    ];
    (m, k, e, t)
}

/// The examples' pole maps and the numbers the golden rows check.
struct Examples {
    maps: Vec<PoleMap>,
    cluster_spread: f64,
    cluster_real: f64,
    zeta20: f64,
    zeta10: f64,
    spill_max_re: f64,
    spill_unstable: usize,
}

/// A kernel error of the example `what`, as a report error.
fn kerr(what: &'static str) -> impl Fn(crate::Error) -> ReportError {
    move |e: crate::Error| ReportError::Kernel {
        what,
        message: e.to_string(),
    }
}

/// Pole clustering on the beam `(a, b)` with open-loop eigenvalues `open`: its pole map and the
/// spread and mean of the clusters' real parts (both in units of α).
fn pole_clustering_beam(
    a: &Mat<f64>,
    b: &Mat<f64>,
    open: &[c64],
) -> Result<(PoleMap, f64, f64), ReportError> {
    let n = a.nrows();
    // pole clustering: Q = 0, R = I
    let q0 = Mat::<f64>::zeros(n, n);
    let r = Mat::<f64>::identity(b.ncols(), b.ncols());
    let cl = prescribed_stability(
        a.as_ref(),
        b.as_ref(),
        q0.as_ref(),
        r.as_ref(),
        CLUSTER_ALPHA,
        &CareOptions::default(),
    )
    .map_err(|e| kerr("pole clustering on the beam")(e.into()))?;
    // real parts of cluster means: the rigid modes' double zero closes as a 2 × 2 Jordan block
    // at −2α, whose computed eigenvalues are split by about √(ε‖A‖) (3e-6 α here) while their
    // mean, the trace of the block's invariant subspace, is accurate to rounding
    let re = cluster_mean_real_parts(&cl.closed_loop_eigenvalues, 1e-4 * CLUSTER_ALPHA);
    let (lo, hi) = re
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let map = PoleMap {
        id: "pole_clustering_beam",
        title: format!(
            "free-free beam (2 rigid + {BEAM_ELASTIC_MODES} elastic modes, 3 force actuators), prescribed stability alpha = {CLUSTER_ALPHA}, Q = 0"
        ),
        open_loop: open.to_vec(),
        closed_loop: cl.closed_loop_eigenvalues.clone(),
    };
    Ok((
        map,
        (hi - lo) / CLUSTER_ALPHA,
        0.5 * (hi + lo) / CLUSTER_ALPHA,
    ))
}

/// The LQR design on the beam `(a, b)` with R = I: its pole map.
fn lqr_beam(a: &Mat<f64>, b: &Mat<f64>, open: &[c64]) -> Result<PoleMap, ReportError> {
    let n = a.nrows();
    let r = Mat::<f64>::identity(b.ncols(), b.ncols());
    // LQR on the same beam, Q = I: off the line
    let qi = Mat::<f64>::identity(n, n);
    let lq = care(
        a.as_ref(),
        b.as_ref(),
        qi.as_ref(),
        r.as_ref(),
        None,
        &CareOptions::default(),
    )
    .map_err(|e| kerr("LQR on the beam")(e.into()))?;
    Ok(PoleMap {
        id: "lqr_beam",
        title: "free-free beam, LQR with Q = I, R = I".into(),
        open_loop: open.to_vec(),
        closed_loop: lq.closed_loop_eigenvalues.clone(),
    })
}

/// The plate-like decoupling design: its pole map and the achieved damping ratios farthest
/// from 20 % (rigid and fundamental modes) and from 10 % (second and third).
fn modal_decoupling_plate() -> Result<(PoleMap, f64, f64), ReportError> {
    let (pm, pk, pe, targets) = plate_like();
    let dec = modal_decoupling(pm.as_ref(), pk.as_ref(), pe.as_ref(), &targets)
        .map_err(|e| kerr("plate-like modal decoupling")(e.into()))?;
    let worst = |range: std::ops::Range<usize>, want: f64| {
        range
            .map(|i| dec.achieved_damping[i])
            .max_by(|x, y| (x - want).abs().total_cmp(&(y - want).abs()))
            .unwrap_or(f64::NAN)
    };
    let zeta20 = worst(0..4, 0.2);
    let zeta10 = worst(4..6, 0.1);
    let plate_open = {
        let (pa, _) = modal_state_space(&[0.0, 0.0, 0.0, 1.0, 19.6 / 13.5, 24.3 / 13.5], &pe);
        dense_eigenvalues(pa.as_ref()).map_err(|e| kerr("plate eigenvalues")(e.into()))?
    };
    let map = PoleMap {
        id: "modal_decoupling_plate",
        title: "plate-like model (3 rigid + 3 elastic modes, 6 actuators), 20 % / 10 % damping"
            .into(),
        open_loop: plate_open,
        closed_loop: dec.closed_loop_eigenvalues.clone(),
    };
    Ok((map, zeta20, zeta10))
}

/// KNV §4 Example 1: its pole map.
fn knv_example_1() -> Result<PoleMap, ReportError> {
    let ka = faer::mat![
        [1.380, -0.2077, 6.715, -5.676],
        [-0.5814, -4.290, 0.0, 0.6750],
        [1.067, 4.273, -6.654, 5.893],
        [0.0480, 4.273, 1.343, -2.104]
    ];
    let kb = faer::mat![[0.0, 0.0], [5.679, 0.0], [1.136, -3.146], [1.136, 0.0]];
    let kp: Vec<c64> = [-0.2, -0.5, -5.0566, -8.6659]
        .iter()
        .map(|&x| c64::new(x, 0.0))
        .collect();
    let pl = place(ka.as_ref(), kb.as_ref(), &kp, &PlaceOptions::default())
        .map_err(|e| kerr("KNV example 1")(e.into()))?;
    Ok(PoleMap {
        id: "knv_example_1",
        title: format!(
            "KNV (1985) section 4 example 1, eigenvector condition {:.3}",
            pl.eigenvector_condition
        ),
        open_loop: dense_eigenvalues(ka.as_ref()).map_err(|e| kerr("KNV example")(e.into()))?,
        closed_loop: pl.achieved.clone(),
    })
}

/// The spillover example: its pole map, the largest real part of the residual modes' closed-loop
/// eigenvalues and the number of unstable ones.
fn spillover_beam() -> Result<(PoleMap, f64, usize), ReportError> {
    // spillover: LQR on the rigid modes and the first elastic mode of the beam (r = 3), two
    // actuators (ξ = 0, 0.35) and three displacement sensors (ξ = 0.1, 0.5, 0.8), applied to
    // all six modes
    let rmodes = 3;
    let (wf, bf) = beam_modes(BEAM_ELASTIC_MODES, &BEAM_ACTUATORS[..2])?;
    let (_, cf_t) = beam_modes(BEAM_ELASTIC_MODES, &[0.1, 0.5, 0.8])?;
    let cf = cf_t.transpose().to_owned();
    let bfr = Mat::from_fn(rmodes, 2, |i, j| bf[(i, j)]);
    let (ar, br) = modal_state_space(&wf[..rmodes], &bfr);
    let qr = Mat::<f64>::identity(2 * rmodes, 2 * rmodes);
    let rr = Mat::<f64>::identity(2, 2);
    let design = care(
        ar.as_ref(),
        br.as_ref(),
        qr.as_ref(),
        rr.as_ref(),
        None,
        &CareOptions::default(),
    )
    .map_err(|e| kerr("LQR on the truncated beam")(e.into()))?;
    let zeros = vec![0.0; wf.len()];
    let model = ModalModel {
        frequencies: &wf,
        damping: &zeros,
        modal_input: bf.as_ref(),
        modal_output: cf.as_ref(),
    };
    let sp = spillover(&model, rmodes, design.k.as_ref())
        .map_err(|e| kerr("spillover on the beam")(e.into()))?;
    let (fa, _) = modal_state_space(&wf, &bf);
    let map = PoleMap {
        id: "spillover_beam",
        title: format!(
            "LQR on {rmodes} beam modes applied to {} (sensors at xi = 0.1, 0.5, 0.8): {} unstable",
            wf.len(),
            sp.unstable.len()
        ),
        open_loop: dense_eigenvalues(fa.as_ref()).map_err(|e| kerr("beam")(e.into()))?,
        closed_loop: sp.closed_loop.iter().map(|p| p.eigenvalue).collect(),
    };
    Ok((map, sp.residual_max_real_part, sp.unstable.len()))
}

fn examples() -> Result<Examples, ReportError> {
    let (w, bm) = beam_modes(BEAM_ELASTIC_MODES, &BEAM_ACTUATORS)?;
    let (a, b) = modal_state_space(&w, &bm);
    let open = dense_eigenvalues(a.as_ref()).map_err(|e| kerr("beam eigenvalues")(e.into()))?;
    let (cluster, cluster_spread, cluster_real) = pole_clustering_beam(&a, &b, &open)?;
    let lqr = lqr_beam(&a, &b, &open)?;
    // plate-like decoupling
    let (plate, zeta20, zeta10) = modal_decoupling_plate()?;
    let knv = knv_example_1()?;
    let (spill, spill_max_re, spill_unstable) = spillover_beam()?;
    Ok(Examples {
        maps: vec![cluster, lqr, plate, knv, spill],
        cluster_spread,
        cluster_real,
        zeta20,
        zeta10,
        spill_max_re,
        spill_unstable,
    })
}

/// Real parts of the means of clusters of eigenvalues (single linkage within `tol`).
fn cluster_mean_real_parts(ev: &[c64], tol: f64) -> Vec<f64> {
    let n = ev.len();
    let mut label: Vec<usize> = (0..n).collect();
    for i in 0..n {
        for j in 0..i {
            if (ev[i] - ev[j]).norm() <= tol {
                let (a, b) = (label[i], label[j]);
                for l in label.iter_mut() {
                    if *l == a {
                        *l = b;
                    }
                }
            }
        }
    }
    let mut out = Vec::new();
    let mut seen = Vec::new();
    for i in 0..n {
        if seen.contains(&label[i]) {
            continue;
        }
        seen.push(label[i]);
        let members: Vec<f64> = (0..n)
            .filter(|&j| label[j] == label[i])
            .map(|j| ev[j].re)
            .collect();
        out.push(members.iter().sum::<f64>() / members.len() as f64);
    }
    out
}

/// The pole maps of the Chapter II §IV examples (for rerun).
///
/// # Errors
/// A kernel failing on the examples' data.
pub fn pole_maps() -> Result<Vec<PoleMap>, ReportError> {
    Ok(examples()?.maps)
}

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "chapter2_control.csv";
    let golden = golden_rows(FILE, golden::CHAPTER2_CONTROL)?;
    let ex = examples()?;
    let mut c = BTreeMap::new();
    let on_line = ex.cluster_spread <= 1e-6;
    c.insert(
        "C2.cluster.line".to_string(),
        Computed::text(if on_line { "yes" } else { "no" }).with_note(format!(
            "spread of the real parts of the eigenvalue clusters' means {:.1e} alpha",
            ex.cluster_spread
        )),
    );
    c.insert(
        "C2.cluster.real_part".to_string(),
        Computed::num(ex.cluster_real),
    );
    c.insert("C2.decoupling.zeta20".to_string(), Computed::num(ex.zeta20));
    c.insert("C2.decoupling.zeta10".to_string(), Computed::num(ex.zeta10));
    c.insert(
        "C2.spillover.max_re".to_string(),
        Computed::num(ex.spill_max_re)
            .with_note(format!("{} unstable eigenvalue(s)", ex.spill_unstable)),
    );
    compare(FILE, &golden, c)
}
