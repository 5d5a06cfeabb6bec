//! Walks over the pairs of entries (i, j), (j, i) of a square column-major matrix by square
//! tiles of the lower triangle: each tile's transpose is gathered once along the matrix's
//! columns into a small buffer that stays in L1, so neither the reads nor the writes stride
//! across a row of a large matrix (a row walk touches a new cache line at every entry).
//! Symmetry checks, the mirror of a computed triangle and the symmetric residual norms use it.

use faer::{Mat, MatRef};
use std::ops::Range;

/// Edge of the tiles.
pub(crate) const TILE: usize = 32;

/// A tile's transpose: `t[ii + TILE·jj] = m(cols.start + jj, rows.start + ii)`.
pub(crate) type TileBuf = [f64; TILE * TILE];

/// The tiles `(rows, cols)` on and below the diagonal of an n × n matrix (row block ≥ column
/// block), column block by column block and, within one, top to bottom.
pub(crate) fn lower_tiles(n: usize) -> impl Iterator<Item = (Range<usize>, Range<usize>)> {
    (0..n).step_by(TILE).flat_map(move |jb| {
        (jb..n)
            .step_by(TILE)
            .map(move |ib| (ib..(ib + TILE).min(n), jb..(jb + TILE).min(n)))
    })
}

/// Fills `t` with the transpose of the tile `(rows, cols)` of the transposed matrix, i.e.
/// `t[ii + TILE·jj] = m(cols.start + jj, rows.start + ii)` — read down columns `rows` of `m`,
/// any strides.
pub(crate) fn gather_transposed(
    m: MatRef<'_, f64>,
    rows: &Range<usize>,
    cols: &Range<usize>,
    t: &mut TileBuf,
) {
    for (ii, i) in rows.clone().enumerate() {
        let src = m.col(i).subrows(cols.start, cols.len());
        for (jj, &v) in src.iter().enumerate() {
            t[ii + TILE * jj] = v;
        }
    }
}

/// The first (i, j) with i < j, in column order, at which `bad(m_ij, m_ji)` holds.
pub(crate) fn first_pair(
    m: MatRef<'_, f64>,
    bad: impl Fn(f64, f64) -> bool,
) -> Option<(usize, usize)> {
    let n = m.nrows();
    let mut t: TileBuf = [0.0; TILE * TILE];
    let mut best: Option<(usize, usize)> = None;
    // the upper entry of the pair in lower tile (rows, cols) is m(j, i), in column i ∈ rows:
    // row blocks in order visit the upper triangle's column blocks in order
    for ib in (0..n).step_by(TILE) {
        let rows = ib..(ib + TILE).min(n);
        for jb in (0..=ib).step_by(TILE) {
            let cols = jb..(jb + TILE).min(n);
            gather_transposed(m, &rows, &cols, &mut t);
            for (jj, j) in cols.clone().enumerate() {
                let col = m.col(j).subrows(rows.start, rows.len());
                for (ii, &lower) in col.iter().enumerate() {
                    let i = rows.start + ii;
                    // (row j, column i) above the diagonal; column order compares (i, j)
                    if i > j
                        && bad(t[ii + TILE * jj], lower)
                        && best.is_none_or(|(r, c)| (i, j) < (c, r))
                    {
                        best = Some((j, i));
                    }
                }
            }
        }
        if best.is_some() {
            break;
        }
    }
    best
}

/// Copies the lower triangle of a square matrix onto its upper one.
pub(crate) fn mirror_lower(m: &mut Mat<f64>) {
    let n = m.nrows();
    let mut t: TileBuf = [0.0; TILE * TILE];
    for (rows, cols) in lower_tiles(n) {
        for (jj, j) in cols.clone().enumerate() {
            let src = &m.col_as_slice(j)[rows.clone()];
            for (ii, &v) in src.iter().enumerate() {
                t[ii + TILE * jj] = v;
            }
        }
        scatter_transposed(m, &rows, &cols, &t);
    }
}

/// `m(j, i) = t[ii + TILE·jj]` for i in `rows`, j in `cols`, i > j: the tile's transpose
/// written down m's columns `rows`.
fn scatter_transposed(m: &mut Mat<f64>, rows: &Range<usize>, cols: &Range<usize>, t: &TileBuf) {
    for (ii, i) in rows.clone().enumerate() {
        // below the diagonal tile every entry of the tile is below the diagonal
        let len = cols.len().min(i.saturating_sub(cols.start));
        let dst = &mut m.col_as_slice_mut(i)[cols.start..cols.start + len];
        for (jj, d) in dst.iter_mut().enumerate() {
            *d = t[ii + TILE * jj];
        }
    }
}

/// `X ← (X/c + cV)/2` on the lower triangle, mirrored onto the upper one (X and V square).
pub(crate) fn halve_sum_symmetric(x: &mut Mat<f64>, v: &Mat<f64>, c: f64) {
    let n = x.nrows();
    let rc = 1.0 / c;
    let mut t: TileBuf = [0.0; TILE * TILE];
    for (rows, cols) in lower_tiles(n) {
        for (jj, j) in cols.clone().enumerate() {
            // rows from the diagonal down (all of them below the diagonal tile)
            let r0 = rows.start.max(j);
            let vj = &v.col_as_slice(j)[r0..rows.end];
            let xj = &mut x.col_as_slice_mut(j)[r0..rows.end];
            let tj = &mut t[TILE * jj + (r0 - rows.start)..TILE * jj + rows.len()];
            for ((e, &w), te) in xj.iter_mut().zip(vj).zip(tj) {
                *e = 0.5 * (*e * rc + c * w);
                *te = *e;
            }
        }
        scatter_transposed(x, &rows, &cols, &t);
    }
}

/// `‖M + Mᵀ + Q‖_F` for square M and Q (any strides).
pub(crate) fn symmetric_sum_norm(m: MatRef<'_, f64>, q: MatRef<'_, f64>) -> f64 {
    let n = m.nrows();
    let mut mt: TileBuf = [0.0; TILE * TILE];
    let mut qt: TileBuf = [0.0; TILE * TILE];
    let mut sum = [0.0f64; 4];
    for (rows, cols) in lower_tiles(n) {
        gather_transposed(m, &rows, &cols, &mut mt);
        gather_transposed(q, &rows, &cols, &mut qt);
        for (jj, j) in cols.clone().enumerate() {
            let mj = m.col(j).subrows(rows.start, rows.len());
            let qj = q.col(j).subrows(rows.start, rows.len());
            for (ii, (&mij, &qij)) in mj.iter().zip(qj.iter()).enumerate() {
                let i = rows.start + ii;
                // s = m_ij + m_ji, the same for both entries of the pair
                let s = mij + mt[ii + TILE * jj];
                let r = s + qij;
                if i == j {
                    sum[ii % 4] += r * r;
                } else if i > j {
                    let u = s + qt[ii + TILE * jj];
                    sum[ii % 4] += r * r + u * u;
                }
            }
        }
    }
    ((sum[0] + sum[1]) + (sum[2] + sum[3])).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(n: usize, seed: u64) -> Mat<f64> {
        let mut s = seed;
        Mat::from_fn(n, n, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
    }

    #[test]
    fn tile_walks_match_entrywise_definitions() {
        for n in [1usize, 2, 31, 32, 33, 70] {
            let m = sample(n, n as u64);
            let q = sample(n, 7 + n as u64);
            // ‖M + Mᵀ + Q‖_F entry by entry
            let mut want = 0.0;
            for j in 0..n {
                for i in 0..n {
                    let r = m[(i, j)] + m[(j, i)] + q[(i, j)];
                    want += r * r;
                }
            }
            let got = symmetric_sum_norm(m.as_ref(), q.as_ref());
            assert!((got - want.sqrt()).abs() <= 1e-12 * want.sqrt(), "n {n}");
            // the same through a transposed view (strides other than column-major)
            let got_t = symmetric_sum_norm(m.transpose(), q.transpose());
            assert!((got_t - want.sqrt()).abs() <= 1e-12 * want.sqrt(), "n {n}");

            let mut mirrored = m.clone();
            mirror_lower(&mut mirrored);
            let mut halved = m.clone();
            halve_sum_symmetric(&mut halved, &q, 0.75);
            for j in 0..n {
                for i in 0..n {
                    let (lo, hi) = (i.max(j), i.min(j));
                    assert_eq!(mirrored[(i, j)], m[(lo, hi)]);
                    let h = 0.5 * (m[(lo, hi)] * (1.0 / 0.75) + 0.75 * q[(lo, hi)]);
                    assert_eq!(halved[(i, j)], h);
                }
            }

            // first asymmetric pair in column order: plant two, the earlier column wins
            let mut s = mirrored.clone();
            assert_eq!(first_pair(s.as_ref(), |a, b| a != b), None);
            if n >= 3 {
                s[(0, n - 1)] += 1.0;
                s[(n - 2, n - 1)] += 1.0;
                s[(1, n - 2)] += 1.0;
                assert_eq!(first_pair(s.as_ref(), |a, b| a != b), Some((1, n - 2)));
                // planted below the diagonal: reported as its upper partner
                let mut w = mirrored.clone();
                w[(n - 1, 1)] += 1.0;
                assert_eq!(first_pair(w.as_ref(), |a, b| a != b), Some((1, n - 1)));
            }
        }
    }
}
