//! The inverse of a symmetric (indefinite) matrix from its Bunch–Kaufman factorization, at about
//! half the flops of an LU-based inverse: the kernel of the structured sign iteration of a
//! Hamiltonian matrix (whose `J·H` is symmetric).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::lblt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::triangular::{matmul, BlockStructure};
use faer::{Accum, Mat, MatRef, Par};

/// The inverse of symmetric matrices of one order, with its work arrays kept from one call to
/// the next (an iteration inverts a matrix of the same order at every step, and fresh
/// allocations of this size cost page faults and zero fills comparable to the flops).
pub(crate) struct SymmetricInverse {
    factor: Mat<f64>,
    subdiag: faer::diag::Diag<f64>,
    fwd: Vec<usize>,
    bwd: Vec<usize>,
    mem: MemBuffer,
    par: Par,
    li: Mat<f64>,
    m: Mat<f64>,
    v: Mat<f64>,
    out: Mat<f64>,
}

impl SymmetricInverse {
    /// Work arrays for order n; the factorization and products run at faer parallelism `par`.
    pub(crate) fn new(n: usize, par: Par) -> Self {
        let z = || Mat::<f64>::zeros(n, n);
        SymmetricInverse {
            factor: z(),
            subdiag: faer::diag::Diag::zeros(n),
            fwd: vec![0; n],
            bwd: vec![0; n],
            mem: MemBuffer::new(cholesky_in_place_scratch::<usize, f64>(
                n,
                par,
                Default::default(),
            )),
            par,
            li: z(),
            m: z(),
            v: z(),
            out: z(),
        }
    }

    /// `W⁻¹` and `ln |det W|` for a symmetric `W` of the order given to [`Self::new`] (only its
    /// lower triangle is read), or `None` when a pivot of the factorization is zero or not
    /// finite (W singular to working precision, or overflow).
    ///
    /// # Algorithm
    /// Bunch–Kaufman `P W Pᵀ = L B Lᵀ` (faer's, L unit lower triangular, B block diagonal with
    /// 1 × 1 and 2 × 2 blocks; N³/3 flops), `L⁻¹` (N³/3), then the lower triangle of
    /// `L⁻ᵀ (B⁻¹ L⁻¹)` by a triangular product (N³/3; the entry a 2 × 2 block of B⁻¹ puts above
    /// the diagonal of `B⁻¹L⁻¹` only reaches the upper triangle), mirrored and permuted back:
    /// N³ in all against 2N³ for LU and its inverse. The determinant is the product of B's
    /// block determinants (P contributes ±1).
    ///
    /// # Accuracy
    /// Bunch–Kaufman is backward stable in practice (its growth factor is bounded by 2.57ⁿ⁻¹
    /// and small in practice); the inverse is exactly symmetric by construction.
    ///
    /// # Reference
    /// J. R. Bunch and L. Kaufman, "Some stable methods for calculating inertia and solving
    /// symmetric linear systems", Math. Comp. 31 (1977); LAPACK `dsytri`.
    pub(crate) fn invert(&mut self, w: MatRef<'_, f64>) -> Option<(MatRef<'_, f64>, f64)> {
        let n = self.factor.nrows();
        assert_eq!((w.nrows(), w.ncols()), (n, n));
        self.factor.copy_from(w);
        // the factorization writes the subdiagonal of 2 × 2 pivots only
        self.subdiag.as_mut().fill(0.0);
        let stack = MemStack::new(&mut self.mem);
        cholesky_in_place(
            self.factor.as_mut(),
            self.subdiag.as_mut(),
            &mut self.fwd,
            &mut self.bwd,
            self.par,
            stack,
            Default::default(),
        );
        let f = &self.factor;
        let sub = self.subdiag.column_vector();
        // B⁻¹ block by block (diagonal, entry to the right), and ln |det B|
        let mut binv = vec![[0.0f64; 2]; n];
        let mut logdet = 0.0;
        let mut k = 0;
        while k < n {
            if k + 1 < n && sub[k] != 0.0 {
                let (a, b, c) = (f[(k, k)], sub[k], f[(k + 1, k + 1)]);
                // det = ac − b² computed as (a/b · c − b) · b, safe from overflow in ac
                let det = (a / b * c - b) * b;
                if det == 0.0 || !det.is_finite() {
                    return None;
                }
                logdet += det.abs().ln();
                binv[k] = [c / det, -b / det];
                binv[k + 1] = [a / det, 0.0];
                k += 2;
            } else {
                let d = f[(k, k)];
                if d == 0.0 || !d.is_finite() {
                    return None;
                }
                logdet += d.abs().ln();
                binv[k] = [1.0 / d, 0.0];
                k += 1;
            }
        }
        faer::linalg::triangular_inverse::invert_unit_lower_triangular(
            self.li.as_mut(),
            f.as_ref(),
            self.par,
        );
        let li = &mut self.li;
        for i in 0..n {
            li[(i, i)] = 1.0;
        }
        // M = B⁻¹ L⁻¹, its lower triangle, column by column: a 2 × 2 block of B⁻¹ also puts
        // one entry above the diagonal, M(k, k+1) = (B⁻¹)_{k,k+1}, whose product with L⁻ᵀ
        // (L⁻ᵀ(i, k) = 0 for i > k) lands above the diagonal only: the lower triangle of L⁻ᵀM
        // does not need it
        let mut starts = Vec::with_capacity(n);
        let mut block_of = vec![0usize; n];
        let mut k = 0;
        while k < n {
            let size = if k + 1 < n && sub[k] != 0.0 { 2 } else { 1 };
            block_of[k..k + size].fill(starts.len());
            starts.push(k);
            k += size;
        }
        for j in 0..n {
            let lc = self.li.col_as_slice(j);
            let mc = self.m.col_as_slice_mut(j);
            for &k in &starts[block_of[j]..] {
                if k + 1 < n && sub[k] != 0.0 {
                    let (p, q, r) = (binv[k][0], binv[k][1], binv[k + 1][0]);
                    // L⁻¹ is unit lower triangular: its (k, k+1) entry is zero
                    let x = if k >= j { lc[k] } else { 0.0 };
                    let y = lc[k + 1];
                    if k >= j {
                        mc[k] = p * x + q * y;
                    }
                    mc[k + 1] = q * x + r * y;
                } else {
                    mc[k] = binv[k][0] * lc[k];
                }
            }
        }
        let (li, m) = (&self.li, &self.m);
        // V' = L⁻ᵀ M, lower triangle
        matmul(
            self.v.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            li.transpose(),
            BlockStructure::UnitTriangularUpper,
            m.as_ref(),
            BlockStructure::TriangularLower,
            1.0,
            self.par,
        );
        // mirror the lower triangle and undo the permutation, W⁻¹ = Pᵀ V' P: column j of V'
        // goes to column fwd[j], its row i to row fwd[i]
        super::tiles::mirror_lower(&mut self.v);
        let (v, out, fwd) = (&self.v, &mut self.out, &self.fwd);
        for j in 0..n {
            let src = v.col_as_slice(j);
            if src.iter().any(|x| !x.is_finite()) {
                return None;
            }
            let dst = out.col_as_slice_mut(fwd[j]);
            for (&x, &r) in src.iter().zip(fwd.iter()) {
                dst[r] = x;
            }
        }
        Some((self.out.as_ref(), logdet))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_by_its_definition_on_indefinite_matrices() {
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        // one thread, and (with the `parallel` feature) two on an order where faer splits work
        let pars = [Par::Seq, crate::Threads::new(2).par()];
        for (n, par) in [1usize, 2, 3, 7, 40, 129, 300]
            .into_iter()
            .flat_map(|n| pars.map(|p| (n, p)))
        {
            let a = Mat::<f64>::from_fn(n, n, |_, _| rnd());
            let w = &a + a.transpose();
            let mut inv = SymmetricInverse::new(n, par);
            let (v, logdet) = inv.invert(w.as_ref()).unwrap();
            let v = v.to_owned();
            let res = (&w * &v - Mat::<f64>::identity(n, n)).norm_l2();
            assert!(
                res < 1e-10 * (n as f64),
                "n = {n} ({par:?}): ‖WV − I‖ = {res:e}"
            );
            let lu = w.partial_piv_lu();
            let u = lu.U();
            let ld: f64 = (0..n).map(|i| u[(i, i)].abs().ln()).sum();
            assert!(
                (ld - logdet).abs() < 1e-9 * (1.0 + ld.abs()),
                "{ld} vs {logdet}"
            );
        }
        // one workspace for a sequence: a matrix with 2 × 2 pivots, then a diagonal one
        // (nothing of the first factorization may leak into the second)
        let mut inv = SymmetricInverse::new(4, Par::Seq);
        let two = Mat::<f64>::from_fn(4, 4, |i, j| if i + j == 3 { 1.0 } else { 0.0 });
        let diag = Mat::<f64>::from_fn(4, 4, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 });
        for w in [&two, &diag, &two, &diag] {
            let v = inv.invert(w.as_ref()).unwrap().0.to_owned();
            let res = (w * &v - Mat::<f64>::identity(4, 4)).norm_l2();
            assert!(res < 1e-15, "{res:e}");
        }
        // a matrix Bunch–Kaufman must pivot in 2 × 2 blocks: zero diagonal
        let w = Mat::<f64>::from_fn(4, 4, |i, j| if i + j == 3 { 1.0 + i as f64 } else { 0.0 });
        let w = &w + w.transpose();
        let mut inv = SymmetricInverse::new(4, Par::Seq);
        let v = inv.invert(w.as_ref()).unwrap().0.to_owned();
        assert!((&w * &v - Mat::<f64>::identity(4, 4)).norm_l2() < 1e-14);
        assert!(SymmetricInverse::new(3, Par::Seq)
            .invert(Mat::<f64>::zeros(3, 3).as_ref())
            .is_none());
    }
}
