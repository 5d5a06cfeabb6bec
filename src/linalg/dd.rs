//! Double-double accumulation (an unevaluated sum hi + lo, about 106 bits) for residuals that
//! must be exact to working precision when they are much smaller than their terms: the
//! extended-precision refinement of the Riccati solvers.
//!
//! # Algorithm
//! Products of doubles by Dekker's split (exact: `a·b = p + e`, 17 flops, no FMA needed),
//! sums by Knuth's two-sum (6 flops); a double-double product of double-doubles keeps the
//! cross terms in double (Bailey's "sloppy" product, relative error about 2⁻¹⁰⁴). Matrix
//! products are the plain triple loop over these, O(n·m·k) at roughly 20× the flops of a
//! double product and without vectorisation.
//!
//! # Reference
//! T. J. Dekker, "A floating-point technique for extending the available precision", Numer.
//! Math. 18 (1971); D. H. Bailey, QD library (double-double arithmetic).

use faer::MatRef;

/// A double-double number `hi + lo`, `|lo| ≤ ulp(hi)/2`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Dd {
    pub(crate) hi: f64,
    pub(crate) lo: f64,
}

/// Dekker's split constant 2²⁷ + 1.
const SPLIT: f64 = 134_217_729.0;

#[inline]
fn split(a: f64) -> (f64, f64) {
    let t = SPLIT * a;
    let hi = t - (t - a);
    (hi, a - hi)
}

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

#[inline]
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// `a·b = p + e` exactly (for |a·b| below 2⁹⁹⁶, where the split cannot overflow).
#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

impl Dd {
    pub(crate) fn from(x: f64) -> Self {
        Dd { hi: x, lo: 0.0 }
    }

    /// The nearest double.
    pub(crate) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub(crate) fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = fast_two_sum(s, e + t);
        let (hi, lo) = fast_two_sum(s, e + f);
        Dd { hi, lo }
    }

    pub(crate) fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    pub(crate) fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, o.hi);
        let (hi, lo) = fast_two_sum(p, e + (self.hi * o.lo + self.lo * o.hi));
        Dd { hi, lo }
    }

    /// `self + a·b` for doubles a, b.
    #[inline]
    pub(crate) fn add_prod(self, a: f64, b: f64) -> Dd {
        let (p, e) = two_prod(a, b);
        let (s, t) = two_sum(self.hi, p);
        let (hi, lo) = fast_two_sum(s, t + (self.lo + e));
        Dd { hi, lo }
    }
}

/// A dense matrix of double-doubles, column-major.
#[derive(Clone, Debug)]
pub(crate) struct DdMat {
    pub(crate) nrows: usize,
    pub(crate) ncols: usize,
    data: Vec<Dd>,
}

impl DdMat {
    pub(crate) fn zeros(nrows: usize, ncols: usize) -> Self {
        DdMat {
            nrows,
            ncols,
            data: vec![Dd::default(); nrows * ncols],
        }
    }

    pub(crate) fn from_mat(a: MatRef<'_, f64>) -> Self {
        let mut m = DdMat::zeros(a.nrows(), a.ncols());
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                m.set(i, j, Dd::from(a[(i, j)]));
            }
        }
        m
    }

    #[inline]
    pub(crate) fn get(&self, i: usize, j: usize) -> Dd {
        self.data[i + j * self.nrows]
    }

    #[inline]
    pub(crate) fn set(&mut self, i: usize, j: usize, v: Dd) {
        self.data[i + j * self.nrows] = v;
    }

    pub(crate) fn add(&self, o: &DdMat) -> DdMat {
        let mut m = self.clone();
        for (x, y) in m.data.iter_mut().zip(&o.data) {
            *x = x.add(*y);
        }
        m
    }

    /// `self · b`, double-double by double-double.
    pub(crate) fn mul(&self, b: &DdMat) -> DdMat {
        let mut c = DdMat::zeros(self.nrows, b.ncols);
        for j in 0..b.ncols {
            for i in 0..self.nrows {
                let mut s = Dd::default();
                for k in 0..self.ncols {
                    s = s.add(self.get(i, k).mul(b.get(k, j)));
                }
                c.set(i, j, s);
            }
        }
        c
    }
}

/// `aᵀ · b` of doubles, each entry by Ogita–Rump–Oishi's Dot2 (products exact by Dekker's
/// split, made once per matrix; the high parts summed by two-sum, the errors in double): as
/// accurate as a dot product in twice the working precision, then held as a double-double.
pub(crate) fn mul_tn(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> DdMat {
    let k = a.nrows();
    let halves = |m: MatRef<'_, f64>| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut v = Vec::with_capacity(m.nrows() * m.ncols());
        for j in 0..m.ncols() {
            v.extend(m.col(j).iter().copied());
        }
        let (hi, lo): (Vec<f64>, Vec<f64>) = v.iter().map(|&x| split(x)).unzip();
        (v, hi, lo)
    };
    let (av, ah, al) = halves(a);
    let (bv, bh, bl) = halves(b);
    let mut c = DdMat::zeros(a.ncols(), b.ncols());
    for j in 0..b.ncols() {
        let (bvj, bhj, blj) = (&bv[j * k..][..k], &bh[j * k..][..k], &bl[j * k..][..k]);
        for i in 0..a.ncols() {
            let (avi, ahi, ali) = (&av[i * k..][..k], &ah[i * k..][..k], &al[i * k..][..k]);
            let (mut s, mut err) = (0.0f64, 0.0f64);
            for t in 0..k {
                let p = avi[t] * bvj[t];
                let e =
                    ((ahi[t] * bhj[t] - p) + ahi[t] * blj[t] + ali[t] * bhj[t]) + ali[t] * blj[t];
                let (s2, f) = two_sum(s, p);
                s = s2;
                err += f + e;
            }
            let (hi, lo) = fast_two_sum(s, err);
            c.set(i, j, Dd { hi, lo });
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    #[test]
    fn products_and_sums_are_exact_where_doubles_round() {
        // (1 + 2⁻³⁰)² = 1 + 2⁻²⁹ + 2⁻⁶⁰: the last term is lost in double, kept here
        let x = 1.0 + 2f64.powi(-30);
        let p = Dd::from(0.0).add_prod(x, x);
        assert_eq!(p.hi, 1.0 + 2f64.powi(-29));
        assert_eq!(p.lo, 2f64.powi(-60));
        // 1e16 + 1 − 1e16 = 1 (double: 0)
        let s = Dd::from(1e16).add(Dd::from(1.0)).add(Dd::from(-1e16));
        assert_eq!(s.to_f64(), 1.0);
        let m = Dd::from(3.0).mul(Dd {
            hi: 1.0,
            lo: 2f64.powi(-70),
        });
        assert_eq!((m.hi, m.lo), (3.0, 3.0 * 2f64.powi(-70)));
        // aᵀb with cancellation: the exact value of the integer sums
        let a = Mat::<f64>::from_fn(3, 1, |i, _| [1e17, 1.0, -1e17][i]);
        let b = Mat::<f64>::from_fn(3, 1, |_, _| 1.0);
        assert_eq!(mul_tn(a.as_ref(), b.as_ref()).get(0, 0).to_f64(), 1.0);
    }
}
