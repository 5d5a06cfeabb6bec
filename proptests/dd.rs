//! Double-double arithmetic (an unevaluated sum `hi + lo` with |lo| ≤ ulp(hi)/2), from the
//! error-free transformations TwoSum (Knuth) and TwoProd (`f64::mul_add`): about 106 bits, the
//! higher-precision oracle for residuals and polynomial values that f64 cannot resolve.
//!
//! Every operation has relative error ≤ 4u² (u = 2⁻⁵³) in the sense of Joldes–Muller–Popescu
//! (2017): sums of n terms therefore carry an absolute error ≤ 4n u² Σ|terms|, which the tests
//! that use it treat as zero next to the f64-level quantities they measure.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `hi + lo`, |lo| ≤ ulp(hi)/2.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

/// s + e = a + b exactly (Knuth's TwoSum, no condition on the magnitudes).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// s + e = a + b exactly when |a| ≥ |b| (Dekker's FastTwoSum).
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// p + e = a · b exactly (barring underflow).
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn abs(self) -> Dd {
        if self.hi < 0.0 {
            -self
        } else {
            self
        }
    }
}

impl From<f64> for Dd {
    fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        // the accurate sum (AccurateDWPlusDW of Joldes et al.)
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = fast_two_sum(s, e + t);
        let (hi, lo) = fast_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = fast_two_sum(p, e);
        Dd { hi, lo }
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        // two Newton corrections of the f64 quotient
        let q1 = self.hi / b.hi;
        let r = self - b * Dd::from(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * Dd::from(q2);
        let q3 = r.hi / b.hi;
        let (hi, lo) = fast_two_sum(q1, q2);
        Dd { hi, lo } + Dd::from(q3)
    }
}

/// A complex number with double-double parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cdd {
    pub re: Dd,
    pub im: Dd,
}

impl Cdd {
    pub fn from_c64(z: faer::c64) -> Cdd {
        Cdd {
            re: z.re.into(),
            im: z.im.into(),
        }
    }

    pub fn to_c64(self) -> faer::c64 {
        faer::c64::new(self.re.to_f64(), self.im.to_f64())
    }
}

impl Add for Cdd {
    type Output = Cdd;
    fn add(self, b: Cdd) -> Cdd {
        Cdd {
            re: self.re + b.re,
            im: self.im + b.im,
        }
    }
}

impl Mul for Cdd {
    type Output = Cdd;
    fn mul(self, b: Cdd) -> Cdd {
        Cdd {
            re: self.re * b.re - self.im * b.im,
            im: self.re * b.im + self.im * b.re,
        }
    }
}

/// A dense matrix of double-doubles (row-major), enough for the residual oracles.
#[derive(Clone, Debug)]
pub struct DdMat {
    pub rows: usize,
    pub cols: usize,
    pub v: Vec<Dd>,
}

impl DdMat {
    pub fn zeros(rows: usize, cols: usize) -> DdMat {
        DdMat {
            rows,
            cols,
            v: vec![Dd::ZERO; rows * cols],
        }
    }

    /// The exact double-double copy of an f64 matrix.
    pub fn from_mat(m: faer::MatRef<'_, f64>) -> DdMat {
        let mut out = DdMat::zeros(m.nrows(), m.ncols());
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                out.v[i * m.ncols() + j] = m[(i, j)].into();
            }
        }
        out
    }

    pub fn at(&self, i: usize, j: usize) -> Dd {
        self.v[i * self.cols + j]
    }

    pub fn set(&mut self, i: usize, j: usize, x: Dd) {
        self.v[i * self.cols + j] = x;
    }

    pub fn transpose(&self) -> DdMat {
        let mut t = DdMat::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t.set(j, i, self.at(i, j));
            }
        }
        t
    }

    pub fn mul(&self, b: &DdMat) -> DdMat {
        assert_eq!(self.cols, b.rows);
        let mut c = DdMat::zeros(self.rows, b.cols);
        for i in 0..self.rows {
            for j in 0..b.cols {
                let mut s = Dd::ZERO;
                for k in 0..self.cols {
                    s = s + self.at(i, k) * b.at(k, j);
                }
                c.set(i, j, s);
            }
        }
        c
    }

    pub fn add(&self, b: &DdMat) -> DdMat {
        assert_eq!((self.rows, self.cols), (b.rows, b.cols));
        DdMat {
            rows: self.rows,
            cols: self.cols,
            v: self.v.iter().zip(&b.v).map(|(x, y)| *x + *y).collect(),
        }
    }

    pub fn sub(&self, b: &DdMat) -> DdMat {
        assert_eq!((self.rows, self.cols), (b.rows, b.cols));
        DdMat {
            rows: self.rows,
            cols: self.cols,
            v: self.v.iter().zip(&b.v).map(|(x, y)| *x - *y).collect(),
        }
    }

    /// `self⁻¹ · rhs` by Gaussian elimination with partial pivoting, in double-double. For the
    /// small symmetric positive definite weights R of the tests (m ≤ 3) the forward error is
    /// ≈ cond(R) · u², far below anything measured in f64.
    pub fn solve(&self, rhs: &DdMat) -> DdMat {
        let n = self.rows;
        assert_eq!(n, self.cols);
        assert_eq!(n, rhs.rows);
        let mut a = self.clone();
        let mut x = rhs.clone();
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a.at(i, c).abs().hi.total_cmp(&a.at(j, c).abs().hi))
                .unwrap();
            for k in 0..n {
                let t = a.at(c, k);
                a.set(c, k, a.at(p, k));
                a.set(p, k, t);
            }
            for k in 0..x.cols {
                let t = x.at(c, k);
                x.set(c, k, x.at(p, k));
                x.set(p, k, t);
            }
            let piv = a.at(c, c);
            for i in c + 1..n {
                let f = a.at(i, c) / piv;
                for k in c..n {
                    a.set(i, k, a.at(i, k) - f * a.at(c, k));
                }
                for k in 0..x.cols {
                    x.set(i, k, x.at(i, k) - f * x.at(c, k));
                }
            }
        }
        for c in (0..n).rev() {
            for k in 0..x.cols {
                let mut s = x.at(c, k);
                for j in c + 1..n {
                    s = s - a.at(c, j) * x.at(j, k);
                }
                x.set(c, k, s / a.at(c, c));
            }
        }
        x
    }

    /// Frobenius norm, rounded to f64 (the sum of squares in double-double).
    pub fn norm_fro(&self) -> f64 {
        let mut s = Dd::ZERO;
        for x in &self.v {
            s = s + *x * *x;
        }
        s.to_f64().sqrt()
    }
}

#[test]
fn double_double_carries_the_bits_that_f64_drops() {
    // (1 + 2⁻⁶⁰) − 1 = 2⁻⁶⁰ exactly, and (1 + 2⁻³⁰)² keeps its 2⁻⁶⁰ term
    let t = Dd::from(1.0) + Dd::from(2f64.powi(-60));
    assert_eq!((t - Dd::from(1.0)).to_f64(), 2f64.powi(-60));
    let s = Dd::from(1.0 + 2f64.powi(-30));
    let sq = s * s - Dd::from(1.0) - Dd::from(2f64.powi(-29));
    assert_eq!(sq.to_f64(), 2f64.powi(-60));
    // 1/3 to about 106 bits: 3 · (1/3) − 1 at the u² level
    let third = Dd::from(1.0) / Dd::from(3.0);
    assert!((Dd::from(3.0) * third - Dd::from(1.0)).to_f64().abs() <= 1e-31);
    // a 2 × 2 solve: [[2, 1], [1, 3]] x = [1, 2] → x = [1/5, 3/5]
    let mut a = DdMat::zeros(2, 2);
    for (k, v) in [2.0, 1.0, 1.0, 3.0].into_iter().enumerate() {
        a.v[k] = v.into();
    }
    let mut b = DdMat::zeros(2, 1);
    b.v[0] = 1.0.into();
    b.v[1] = 2.0.into();
    let x = a.solve(&b);
    assert!((x.at(0, 0) - Dd::from(1.0) / Dd::from(5.0)).to_f64().abs() <= 1e-31);
    assert!((x.at(1, 0) - Dd::from(3.0) / Dd::from(5.0)).to_f64().abs() <= 1e-31);
}
