//! The thin SVD, checked: faer's result is accepted only when it satisfies its definition to
//! working accuracy; otherwise faer's SVD of the transpose, checked the same way, and last
//! nalgebra's Golub–Kahan–Reinsch QR iteration compute it.
//!
//! faer 0.24's SVD can return singular triplets that are not the matrix's (a singular value of
//! 9.6 · 10⁻⁵ where the matrix has 10⁻¹⁵, with ‖Av − σu‖ = 3.5 · 10⁻⁵, on a 300 × 300 sparse
//! matrix with generic values; `proptests/structure.rs`), and can fail to converge where a QR
//! iteration does not. The thin SVDs whose values or vectors decide something — the numerical
//! rank, the PBH certificate, the modal check, the pseudo-inverse — go through
//! [`thin_svd_checked`]: the check is `max(‖AV − UΣ‖_F / ‖A‖_F, ‖UᴴU − I‖_F, ‖VᴴV − I‖_F) ≤
//! 32 · max(m, n) · ε`, three matrix products on top of the SVD. The full SVDs of the
//! staircase's stairs and of pole placement's coupling blocks are still faer's, unchecked.

use faer::{c64, Mat, MatRef};
use serde::Serialize;

use super::LinalgError;

/// The evidence that the singular values are those of the matrix.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize)]
pub struct SvdCheck {
    /// `max(‖AV − UΣ‖_F / ‖A‖_F, ‖UᴴU − I‖_F, ‖VᴴV − I‖_F)` of the faer SVD accepted, or the
    /// smaller of the two rejected ones (∞ when neither converged).
    pub backward_error: f64,
    /// The acceptance bound, `32 · max(m, n) · ε`.
    pub bound: f64,
    /// Which computation the result comes from.
    pub route: SvdRoute,
}

/// Where a checked SVD comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
pub enum SvdRoute {
    /// faer's SVD of the matrix, within the bound.
    #[default]
    Faer,
    /// faer's SVD of the (conjugate) transpose, within the bound, the first having failed.
    FaerAdjoint,
    /// nalgebra's Golub–Kahan–Reinsch QR iteration, both faer SVDs having failed (its backward
    /// error is not checked; about 10⁻¹³ relative on small matrices, measured).
    QrIteration,
}

/// A thin SVD `A = U diag(s) Vᴴ`, singular values non-increasing, with its check.
pub(crate) struct ThinSvd<T> {
    /// m × k, k = min(m, n).
    pub u: Mat<T>,
    /// k singular values, non-increasing.
    pub s: Vec<f64>,
    /// n × k.
    pub v: Mat<T>,
    /// How the result was obtained.
    pub check: SvdCheck,
}

/// The scalar types the checked SVD works on (real and complex doubles).
pub(crate) trait SvdScalar: faer::traits::ComplexField + Copy {
    /// The same number as nalgebra's scalar.
    type Na: nalgebra::ComplexField<RealField = f64> + Copy;
    fn to_na(self) -> Self::Na;
    fn from_na(x: Self::Na) -> Self;
    fn abs2(self) -> f64;
    fn real(self) -> f64;
    fn from_real(x: f64) -> Self;
    fn conj(self) -> Self;
}

impl SvdScalar for f64 {
    type Na = f64;
    fn to_na(self) -> f64 {
        self
    }
    fn from_na(x: f64) -> f64 {
        x
    }
    fn abs2(self) -> f64 {
        self * self
    }
    fn real(self) -> f64 {
        self
    }
    fn from_real(x: f64) -> f64 {
        x
    }
    fn conj(self) -> f64 {
        self
    }
}

impl SvdScalar for c64 {
    type Na = nalgebra::Complex<f64>;
    fn to_na(self) -> nalgebra::Complex<f64> {
        nalgebra::Complex::new(self.re, self.im)
    }
    fn from_na(x: nalgebra::Complex<f64>) -> c64 {
        c64::new(x.re, x.im)
    }
    fn abs2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    fn real(self) -> f64 {
        self.re
    }
    fn from_real(x: f64) -> c64 {
        c64::new(x, 0.0)
    }
    fn conj(self) -> c64 {
        c64::new(self.re, -self.im)
    }
}

fn frobenius<T: SvdScalar>(m: MatRef<'_, T>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)].abs2();
        }
    }
    s.sqrt()
}

fn off_identity<T: SvdScalar>(g: &Mat<T>) -> f64 {
    let mut s = 0.0;
    for j in 0..g.ncols() {
        for i in 0..g.nrows() {
            let d = if i == j {
                (g[(i, j)].real() - 1.0).powi(2) + (g[(i, j)].abs2() - g[(i, j)].real().powi(2))
            } else {
                g[(i, j)].abs2()
            };
            s += d;
        }
    }
    s.sqrt()
}

/// The thin SVD of `a` (finite entries), checked (see the module documentation).
///
/// # Errors
/// [`LinalgError::NoConvergence`] (naming `what`) when neither faer's SVD passes its check nor
/// nalgebra's converges.
pub(crate) fn thin_svd_checked<T: SvdScalar>(
    a: MatRef<'_, T>,
    what: &'static str,
) -> Result<ThinSvd<T>, LinalgError> {
    let (m, n) = (a.nrows(), a.ncols());
    let bound = 32.0 * m.max(n) as f64 * f64::EPSILON;
    let first = faer_checked(a);
    let e1 = first.as_ref().map_or(f64::INFINITY, |t| t.3);
    if let Some((u, s, v, e)) = first.filter(|t| t.3 <= bound) {
        let check = SvdCheck {
            backward_error: e,
            bound,
            route: SvdRoute::Faer,
        };
        return Ok(ThinSvd { u, s, v, check });
    }
    // Aᴴ = V Σ Uᴴ
    let adjoint = Mat::<T>::from_fn(n, m, |i, j| a[(j, i)].conj());
    let second = faer_checked(adjoint.as_ref());
    let e2 = second.as_ref().map_or(f64::INFINITY, |t| t.3);
    if let Some((u, s, v, e)) = second.filter(|t| t.3 <= bound) {
        let check = SvdCheck {
            backward_error: e,
            bound,
            route: SvdRoute::FaerAdjoint,
        };
        return Ok(ThinSvd {
            u: v,
            s,
            v: u,
            check,
        });
    }
    let (u, s, v) = qr_iteration(a, what)?;
    let check = SvdCheck {
        backward_error: e1.min(e2),
        bound,
        route: SvdRoute::QrIteration,
    };
    Ok(ThinSvd { u, s, v, check })
}

/// U, singular values, V and the backward error.
type Checked<T> = (Mat<T>, Vec<f64>, Mat<T>, f64);

/// faer's thin SVD of `a` and its backward error (see the module documentation); `None` when
/// it does not converge or returns a non-finite value.
fn faer_checked<T: SvdScalar>(a: MatRef<'_, T>) -> Option<Checked<T>> {
    let (m, n) = (a.nrows(), a.ncols());
    let k = m.min(n);
    let svd = a.thin_svd().ok()?;
    let (u, v) = (svd.U().to_owned(), svd.V().to_owned());
    let s: Vec<f64> = (0..k).map(|i| svd.S()[i].real()).collect();
    let mut r = a * &v;
    for j in 0..k {
        for i in 0..m {
            r[(i, j)] -= u[(i, j)] * T::from_real(s[j]);
        }
    }
    let norm_a = frobenius(a);
    let residual = frobenius(r.as_ref()) / if norm_a > 0.0 { norm_a } else { 1.0 };
    let e = residual
        .max(off_identity(&(u.adjoint() * &u)))
        .max(off_identity(&(v.adjoint() * &v)));
    (e.is_finite() && s.iter().all(|x| x.is_finite())).then_some((u, s, v, e))
}

/// U, singular values, V.
type Triplets<T> = (Mat<T>, Vec<f64>, Mat<T>);

/// nalgebra's thin SVD (Golub–Kahan bidiagonalisation, implicit-shift QR iteration), sorted.
fn qr_iteration<T: SvdScalar>(
    a: MatRef<'_, T>,
    what: &'static str,
) -> Result<Triplets<T>, LinalgError> {
    let (m, n) = (a.nrows(), a.ncols());
    let k = m.min(n);
    let dm = nalgebra::DMatrix::<T::Na>::from_fn(m, n, |i, j| a[(i, j)].to_na());
    let svd = nalgebra::linalg::SVD::try_new(dm, true, true, f64::EPSILON, 0)
        .ok_or(LinalgError::NoConvergence { what, block: None })?;
    let (nu, nvt) = match (svd.u, svd.v_t) {
        (Some(u), Some(vt)) => (u, vt),
        _ => return Err(LinalgError::NoConvergence { what, block: None }),
    };
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&x, &y| svd.singular_values[y].total_cmp(&svd.singular_values[x]));
    let s: Vec<f64> = order.iter().map(|&j| svd.singular_values[j]).collect();
    let u = Mat::<T>::from_fn(m, k, |i, j| T::from_na(nu[(i, order[j])]));
    // V = (Vᴴ)ᴴ
    let v = Mat::<T>::from_fn(n, k, |i, j| {
        T::from_na(nalgebra::ComplexField::conjugate(nvt[(order[j], i)]))
    });
    Ok((u, s, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ‖AV − UΣ‖_F / ‖A‖_F and the orthonormality of U and V, computed here.
    fn defect<T: SvdScalar>(a: MatRef<'_, T>, u: &Mat<T>, s: &[f64], v: &Mat<T>) -> f64 {
        let mut r = a * v;
        for j in 0..s.len() {
            for i in 0..a.nrows() {
                r[(i, j)] -= u[(i, j)] * T::from_real(s[j]);
            }
        }
        (frobenius(r.as_ref()) / frobenius(a))
            .max(off_identity(&(u.adjoint() * u)))
            .max(off_identity(&(v.adjoint() * v)))
    }

    #[test]
    fn both_routes_satisfy_the_definition() {
        let c = Mat::<c64>::from_fn(5, 3, |i, j| {
            c64::new((i + 2 * j) as f64, (i * j) as f64 - 1.0)
        });
        let r = Mat::<f64>::from_fn(3, 6, |i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
        let ok = thin_svd_checked(c.as_ref(), "test").unwrap();
        assert!(ok.check.route == SvdRoute::Faer && ok.check.backward_error <= ok.check.bound);
        // nalgebra's QR iteration: orthonormal vectors, a residual of about 10⁻¹³
        let (u, s, v) = qr_iteration(c.as_ref(), "test").unwrap();
        assert!(defect(c.as_ref(), &u, &s, &v) < 1e-12);
        for (x, y) in ok.s.iter().zip(&s) {
            assert!((x - y).abs() <= 1e-13 * s[0]);
        }
        let (u, s, v) = qr_iteration(r.as_ref(), "test").unwrap();
        let d = defect(r.as_ref(), &u, &s, &v);
        assert!(d < 1e-12, "{d:e} {s:?}");
        // the adjoint route gives the same triplets
        let rt = r.transpose().to_owned();
        let t = faer_checked(rt.as_ref()).unwrap();
        assert!(defect(r.as_ref(), &t.2, &t.1, &t.0) < 1e-14);
        assert!(s.windows(2).all(|w| w[0] >= w[1]));
    }
}
