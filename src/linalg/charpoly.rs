//! Characteristic polynomials: Faddeev–LeVerrier (the report's Leverrier), the Hessenberg
//! recurrence, and the expansion of the eigenvalues.

use faer::{c64, Mat, MatRef};
use serde::Serialize;

use super::{
    check_finite, dense_eigenvalues, ldexp, max_abs, pow2_exponent, scaled_by_pow2, LinalgError,
};

/// How to compute the characteristic polynomial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum CharpolyMethod {
    /// Faddeev–LeVerrier: O(n⁴), exact on small integer matrices, unstable for large n.
    Leverrier,
    /// Orthogonal reduction to Hessenberg form, then the Hessenberg determinant recurrence:
    /// O(n³), backward stable reduction.
    #[default]
    Hessenberg,
    /// The product of `(λ − λᵢ)` over faer's eigenvalues: O(n³) (eigenvalues) + O(n²).
    Eig,
}

/// Options of [`charpoly`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct CharpolyOptions {
    /// The method (default: Hessenberg).
    pub method: CharpolyMethod,
}

impl From<CharpolyMethod> for CharpolyOptions {
    fn from(method: CharpolyMethod) -> Self {
        CharpolyOptions { method }
    }
}

/// Largest order [`leverrier`] accepts: its n products cost O(n⁴) time and its Faddeev sequence
/// O(n³) memory (1 GiB at n = 512, 128 MiB at this limit), and its coefficients lose accuracy
/// long before (a few digits at n = 30 on random matrices).
pub const LEVERRIER_MAX_ORDER: usize = 256;

/// A monic characteristic polynomial `det(λI − A) = λⁿ + c₁λⁿ⁻¹ + … + cₙ`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CharpolyOutcome {
    /// `[1, c₁, …, cₙ]`, highest degree first (`n + 1` entries).
    pub coefficients: Vec<f64>,
    /// The method used.
    pub method: CharpolyMethod,
}

impl CharpolyOutcome {
    /// `p(z)` by Horner's rule, and the scale `Σ |cₖ| |z|ⁿ⁻ᵏ` of its terms (the natural yardstick
    /// for `|p(z)|`: rounding alone gives `|p(z)| ≈ ε · scale`).
    pub fn eval(&self, z: c64) -> (c64, f64) {
        let mut v = c64::new(0.0, 0.0);
        let mut scale = 0.0;
        let r = z.norm();
        for &c in &self.coefficients {
            v = v * z + c64::new(c, 0.0);
            scale = scale * r + c.abs();
        }
        (v, scale)
    }
}

/// The characteristic polynomial of a square matrix by the chosen method.
///
/// # Errors
/// [`LinalgError::NotSquare`], [`LinalgError::NonFinite`], [`LinalgError::NoConvergence`]
/// (eigenvalue route), [`LinalgError::Overflow`] when a coefficient exceeds the double range,
/// [`LinalgError::TooLarge`] for Leverrier beyond [`LEVERRIER_MAX_ORDER`].
pub fn charpoly(
    a: MatRef<'_, f64>,
    opts: &CharpolyOptions,
) -> Result<CharpolyOutcome, LinalgError> {
    let method = opts.method;
    let coefficients = match method {
        CharpolyMethod::Leverrier => leverrier(a)?.coefficients,
        CharpolyMethod::Hessenberg => hessenberg_charpoly(a)?,
        CharpolyMethod::Eig => eig_charpoly(a)?,
    };
    Ok(CharpolyOutcome {
        coefficients,
        method,
    })
}

/// The outcome of [`leverrier`].
#[derive(Clone, Debug)]
pub struct LeverrierOutcome {
    /// `[1, c₁, …, cₙ]`, highest degree first.
    pub coefficients: Vec<f64>,
    /// The Faddeev sequence `M₁ = I, M_{k+1} = A Mₖ + cₖ I` (k = 1 … n); `M_n` gives the adjugate,
    /// `adj(A) = (−1)ⁿ⁻¹ M_n`, and `A M_n + c_n I = 0` (Cayley–Hamilton) is the built-in check.
    pub sequence: Vec<Mat<f64>>,
}

/// Faddeev–LeVerrier: `M₁ = I`, `cₖ = −tr(A Mₖ)/k`, `M_{k+1} = A Mₖ + cₖ I` (NASA CR-169360
/// Chapter II §III, "an algorithm due to Leverrier … to numerically determine the coefficients in
/// the characteristic equation").
///
/// # Algorithm and complexity
/// `n` dense products: O(n⁴) time, O(n³) memory for the returned sequence. The matrix is scaled
/// by an exact power of two first (cₖ scales by `2^{jk}`, undone exactly at the end).
///
/// # Numerical behaviour
/// For integer matrices whose sequence entries stay below 2⁵³ every step is exact (the `cₖ` are
/// integers and the divisions by `k` are exact), so small integer matrices give exact
/// coefficients — checked against exact Berkowitz arithmetic in `proptests/linalg.rs`. In floating
/// point the method is not backward stable: the error in `cₖ` grows like `ε ‖A‖ᵏ`, not `ε |cₖ|`.
/// Measured (`proptests/charpoly.rs`), largest relative coefficient error on `Q diag(1, …, n) Qᵀ`
/// with a random orthogonal `Q`: n = 10: 3.8e-14, n = 20: 1.3e-9, n = 30: 4.9e-3 (Hessenberg route:
/// ≤ 7e-15 throughout). On the report's own Table I matrix (n = 16, ‖K‖ = 1.7e3, three zero
/// eigenvalues) the leading eleven coefficients agree with the Hessenberg route to 1e-5 but `c₁₃`
/// keeps three digits and `c₁₄ … c₁₆`, exactly zero, come out as −4.6e27, −7.0e30 and −1.1e34
/// (`golden/main.rs`). Use [`CharpolyMethod::Hessenberg`] unless exactness on small integer
/// matrices is the point.
///
/// # Errors
/// As [`charpoly`].
pub fn leverrier(a: MatRef<'_, f64>) -> Result<LeverrierOutcome, LinalgError> {
    check_square(a)?;
    let n = a.nrows();
    if n > LEVERRIER_MAX_ORDER {
        return Err(LinalgError::TooLarge {
            what: "Leverrier's method",
            n,
            limit: LEVERRIER_MAX_ORDER,
            why: "O(n^4) time and O(n^3) memory; use the Hessenberg method",
        });
    }
    check_finite(a, "matrix")?;
    let k = pow2_exponent(max_abs(a));
    let s = scaled_by_pow2(a, k);
    let mut coefficients = vec![1.0];
    let mut sequence = Vec::with_capacity(n);
    let mut m = Mat::<f64>::identity(n, n);
    for step in 1..=n {
        let am = &s * &m;
        let tr: f64 = (0..n).map(|i| am[(i, i)]).sum();
        let c = -tr / step as f64;
        coefficients.push(c);
        sequence.push(m);
        let mut next = am;
        for i in 0..n {
            next[(i, i)] += c;
        }
        m = next;
    }
    // undo the scaling: c_j belongs to λ^{n−j}, scaled by 2^{k j}
    for (j, c) in coefficients.iter_mut().enumerate() {
        *c = ldexp(*c, -k * j as i32);
    }
    for (s_idx, mk) in sequence.iter_mut().enumerate() {
        // M_{s+1} is a polynomial of degree s in A: scaled by 2^{k s}
        let e = -k * s_idx as i32;
        for j in 0..n {
            for i in 0..n {
                mk[(i, j)] = ldexp(mk[(i, j)], e);
            }
        }
    }
    check_coefficients(&coefficients)?;
    Ok(LeverrierOutcome {
        coefficients,
        sequence,
    })
}

/// Characteristic polynomial through the upper Hessenberg form `H = QᵀAQ` (faer's Householder
/// reduction) and the determinant recurrence
/// `p₀ = 1`, `pₖ(λ) = (λ − h_kk) pₖ₋₁(λ) − Σ_{i<k} h_ik (Π_{j=i+1..k} h_{j,j−1}) p_{i−1}(λ)`.
///
/// O(n³) (reduction 10n³/3, recurrence n³/3). The reduction is backward stable; the recurrence is
/// the classical one (Wilkinson; La Budde's method for the Hessenberg case).
///
/// # Errors
/// As [`charpoly`].
pub(crate) fn hessenberg_charpoly(a: MatRef<'_, f64>) -> Result<Vec<f64>, LinalgError> {
    check_square(a)?;
    check_finite(a, "matrix")?;
    let n = a.nrows();
    if n == 0 {
        return Ok(vec![1.0]);
    }
    let k = pow2_exponent(max_abs(a));
    let mut h = scaled_by_pow2(a, k);
    if n > 2 {
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::linalg::evd::hessenberg::{hessenberg_in_place, hessenberg_in_place_scratch};
        let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(n - 1, n - 1);
        let mut householder = Mat::<f64>::zeros(bs, n - 1);
        let par = faer::Par::Seq;
        let mut mem = MemBuffer::new(hessenberg_in_place_scratch::<f64>(
            n,
            bs,
            par,
            Default::default(),
        ));
        hessenberg_in_place(
            h.as_mut(),
            householder.as_mut(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        );
    }
    // p[k] holds p_k in ascending powers (length k + 1)
    let mut p: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
    p.push(vec![1.0]);
    for kk in 1..=n {
        let d = h[(kk - 1, kk - 1)];
        let prev = &p[kk - 1];
        let mut cur = vec![0.0; kk + 1];
        for (e, &c) in prev.iter().enumerate() {
            cur[e + 1] += c;
            cur[e] -= d * c;
        }
        let mut prod = 1.0;
        for i in (1..kk).rev() {
            // 1-based: h_{i+1,i} is the subdiagonal entry below column i
            prod *= h[(i, i - 1)];
            let f = h[(i - 1, kk - 1)] * prod;
            if f != 0.0 {
                for (e, &c) in p[i - 1].iter().enumerate() {
                    cur[e] -= f * c;
                }
            }
        }
        p.push(cur);
    }
    let mut coefficients: Vec<f64> = p[n].iter().rev().copied().collect();
    for (j, c) in coefficients.iter_mut().enumerate() {
        *c = ldexp(*c, -k * j as i32);
    }
    check_coefficients(&coefficients)?;
    Ok(coefficients)
}

/// Characteristic polynomial as `Π (λ − λᵢ)` over faer's eigenvalues (complex expansion, real part
/// kept: the imaginary parts cancel between conjugate pairs up to rounding).
///
/// O(n³) for the eigenvalues + O(n²). Accurate when the eigenvalues are; the expansion itself is
/// forward stable only for eigenvalues of one sign (alternating sums cancel otherwise).
///
/// # Errors
/// As [`charpoly`].
pub(crate) fn eig_charpoly(a: MatRef<'_, f64>) -> Result<Vec<f64>, LinalgError> {
    check_square(a)?;
    let ev = dense_eigenvalues(a)?;
    // ascending powers
    let mut p = vec![c64::new(1.0, 0.0)];
    for z in ev {
        let mut next = vec![c64::new(0.0, 0.0); p.len() + 1];
        for (e, &c) in p.iter().enumerate() {
            next[e + 1] += c;
            next[e] -= z * c;
        }
        p = next;
    }
    let coefficients: Vec<f64> = p.iter().rev().map(|z| z.re).collect();
    check_coefficients(&coefficients)?;
    Ok(coefficients)
}

fn check_square(a: MatRef<'_, f64>) -> Result<(), LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::NotSquare {
            what: "matrix",
            nrows: a.nrows(),
            ncols: a.ncols(),
        });
    }
    Ok(())
}

fn check_coefficients(c: &[f64]) -> Result<(), LinalgError> {
    if let Some(k) = c.iter().position(|v| !v.is_finite()) {
        return Err(LinalgError::Overflow {
            what: "characteristic polynomial coefficient",
            index: k,
        });
    }
    Ok(())
}
