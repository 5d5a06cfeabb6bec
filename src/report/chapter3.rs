//! Chapter III eqs 6–7: numerical rank by the SVD against the normal equations.

use std::collections::BTreeMap;

use super::{compare, golden_rows, witness, Computed, Record, ReportError, Witness};
use crate::data::golden;
use crate::linalg::{dense_eigenvalues, numerical_rank, RankTolerance};

/// The report's u is unspecified; any u below √ε shows the effect (the golden file says why 1e-9).
const U: f64 = 1e-9;

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "chapter3_eq6_7.csv";
    let kerr = |e: crate::linalg::LinalgError| ReportError::Kernel {
        what: "Chapter III eqs 6-7",
        message: e.to_string(),
    };
    let a = faer::mat![[1.0, 1.0], [U, 0.0], [0.0, U]];
    let svd = numerical_rank(a.as_ref(), RankTolerance::Default).map_err(kerr)?;
    // fl(AᵀA), formed in floating point as the normal-equations route does
    let ata = a.transpose() * &a;
    let normal = numerical_rank(ata.as_ref(), RankTolerance::Default).map_err(kerr)?;
    let mut ev: Vec<f64> = dense_eigenvalues(ata.as_ref())
        .map_err(kerr)?
        .iter()
        .map(|z| z.re)
        .collect();
    ev.sort_by(|x, y| y.total_cmp(x));
    let mut c = BTreeMap::new();
    c.insert(
        "C3.rank_svd".to_string(),
        Computed::num(svd.rank as f64).with_note(format!(
            "singular values {:?}, threshold {:.1e}",
            svd.singular_values, svd.threshold
        )),
    );
    c.insert(
        "C3.rank_normal".to_string(),
        Computed::num(normal.rank as f64).with_note(format!(
            "fl(A^T A) = [[{}, {}], [{}, {}]]",
            ata[(0, 0)],
            ata[(0, 1)],
            ata[(1, 0)],
            ata[(1, 1)]
        )),
    );
    // the witness: fl(AᵀA) formed entry by entry from A's columns (1, u, 0) and (1, 0, u), its
    // larger eigenvalue in closed form; the printed √2 is that eigenvalue's square root
    let (d, off) = (1.0 * 1.0 + U * U + 0.0 * 0.0, 1.0 * 1.0 + U * 0.0 + 0.0 * U);
    let w = witness::sym2x2_largest_eigenvalue(d, off, d);
    c.insert(
        "C3.approx_lambda1".to_string(),
        Computed::num(ev[0]).with_witness(Witness::num("eig2x2_closed_form", w).reading(w.sqrt())),
    );
    c.insert("C3.approx_lambda2".to_string(), Computed::num(ev[1]));
    c.insert(
        "C3.precise_1".to_string(),
        Computed::num(svd.singular_values[0]),
    );
    c.insert(
        "C3.precise_2".to_string(),
        Computed::num(svd.singular_values[1]),
    );
    let rows = golden_rows(FILE, golden::CHAPTER3)?;
    compare(FILE, &rows, c)
}
