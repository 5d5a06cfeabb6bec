//! Characteristic polynomials against exact arithmetic, companion matrices, similarity
//! invariance, faer's eigenvalues and Cayley–Hamilton.

use faer::{c64, Mat};
use flexspace::linalg::*;
use flexspace::structure::Pattern;
use proptest::prelude::*;

use crate::common::*;

/// Berkowitz's division-free algorithm over i128 (the recursion of SymPy's `berkowitz`): the
/// exact oracle for integer matrices, independent of Faddeev–LeVerrier.
fn berkowitz(m: &[Vec<i128>]) -> Vec<i128> {
    let n = m.len();
    if n == 0 {
        return vec![1];
    }
    if n == 1 {
        return vec![1, -m[0][0]];
    }
    let a = m[0][0];
    let r: Vec<i128> = m[0][1..].to_vec();
    let c: Vec<i128> = m[1..].iter().map(|row| row[0]).collect();
    let sub: Vec<Vec<i128>> = m[1..].iter().map(|row| row[1..].to_vec()).collect();
    // diags: 1, -a, -R C, -R A C, -R A^2 C, ...
    let mut diags = vec![1, -a];
    let mut v = c.clone();
    for _ in 0..n - 1 {
        diags.push(-r.iter().zip(&v).map(|(x, y)| x * y).sum::<i128>());
        v = (0..n - 1)
            .map(|i| (0..n - 1).map(|j| sub[i][j] * v[j]).sum())
            .collect();
    }
    let below = berkowitz(&sub); // length n
    (0..=n)
        .map(|i| {
            (0..n)
                .filter(|&j| j <= i)
                .map(|j| diags[i - j] * below[j])
                .sum()
        })
        .collect()
}

fn full(n: usize, seed: u64) -> Mat<f64> {
    fill(
        &Pattern::from_entries(n, n, (0..n).flat_map(|i| (0..n).map(move |j| (i, j)))).unwrap(),
        seed,
    )
}

/// A random orthogonal matrix: Q of a QR factorisation of a random matrix.
fn orthogonal(n: usize, seed: u64) -> Mat<f64> {
    full(n, seed).qr().compute_Q()
}

fn rel_coeff_error(a: &[f64], b: &[f64]) -> f64 {
    let scale = b
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

const METHODS: [CharpolyMethod; 3] = [
    CharpolyMethod::Leverrier,
    CharpolyMethod::Hessenberg,
    CharpolyMethod::Eig,
];

proptest! {
    #![proptest_config(cases(128))]

    #[test]
    fn leverrier_is_exact_on_small_integer_matrices(n in 0usize..7, vals in proptest::collection::vec(-5i64..=5, 36)) {
        let m: Vec<Vec<i128>> = (0..n).map(|i| (0..n).map(|j| vals[i * 6 + j] as i128).collect()).collect();
        let exact = berkowitz(&m);
        let a = Mat::<f64>::from_fn(n, n, |i, j| m[i][j] as f64);
        let lev = leverrier(a.as_ref()).unwrap();
        let got: Vec<i128> = lev.coefficients.iter().map(|&c| c as i128).collect();
        prop_assert!(lev.coefficients.iter().all(|c| c.fract() == 0.0), "{:?}", lev.coefficients);
        prop_assert_eq!(got, exact);
        // Cayley-Hamilton through the Faddeev sequence: A M_n + c_n I = 0 exactly
        if n > 0 {
            let mn = &lev.sequence[n - 1];
            let am = &a * mn;
            for i in 0..n {
                for j in 0..n {
                    let v = am[(i, j)] + if i == j { lev.coefficients[n] } else { 0.0 };
                    prop_assert_eq!(v, 0.0);
                }
            }
        }
    }

    #[test]
    fn companion_matrices_give_back_their_coefficients(c in proptest::collection::vec(-3.0f64..3.0, 1..9)) {
        // companion of λ^n + c1 λ^{n-1} + ... + cn: first row -c, ones on the subdiagonal
        let n = c.len();
        let a = Mat::<f64>::from_fn(n, n, |i, j| if i == 0 { -c[j] } else if i == j + 1 { 1.0 } else { 0.0 });
        let mut want = vec![1.0];
        want.extend_from_slice(&c);
        for m in METHODS {
            let p = charpoly(a.as_ref(), &m.into()).unwrap();
            let tol = if m == CharpolyMethod::Eig { 1e-6 } else { 1e-12 };
            prop_assert!(rel_coeff_error(&p.coefficients, &want) <= tol, "{:?}: {:?} vs {:?}", m, p.coefficients, want);
        }
    }

    #[test]
    fn similarity_invariance_and_roots_are_the_eigenvalues(n in 1usize..9, seed in any::<u64>(), e in -30i32..30) {
        let scale = 10f64.powi(e);
        let a0 = full(n, seed);
        let a = Mat::<f64>::from_fn(n, n, |i, j| a0[(i, j)] * scale);
        let q = orthogonal(n, seed ^ 77);
        let b = &q * &a * q.transpose();
        let pa = charpoly(a.as_ref(), &CharpolyMethod::Hessenberg.into()).unwrap();
        let pb = charpoly(b.as_ref(), &CharpolyMethod::Hessenberg.into()).unwrap();
        // coefficient c_k scales like scale^k: compare each against its own yardstick
        for k in 0..=n {
            let yard = scale.powi(k as i32) * 4f64.powi(k as i32) * (1u64 << n.min(20)) as f64;
            prop_assert!((pa.coefficients[k] - pb.coefficients[k]).abs() <= 1e-11 * yard,
                "c_{}: {} vs {}", k, pa.coefficients[k], pb.coefficients[k]);
        }
        // p(lambda) ~ 0 at faer's eigenvalues, relative to the size of its terms
        for z in dense_eigenvalues(a.as_ref()).unwrap() {
            let (v, terms) = pa.eval(z);
            prop_assert!(v.norm() <= 1e-10 * terms, "|p({})| = {:e}, terms {:e}", z, v.norm(), terms);
        }
    }
}

#[test]
fn methods_agree_and_leverrier_breaks_down_on_large_n() {
    // Q diag(1..n) Q^T: exact coefficients are the elementary symmetric polynomials of 1..n.
    let mut worst_lev_n30 = 0.0;
    for n in [5usize, 10, 20, 30] {
        let q = orthogonal(n, 11);
        let d = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 });
        let a = &q * &d * q.transpose();
        let mut exact = vec![1.0f64];
        for r in 1..=n {
            let mut next = vec![0.0; exact.len() + 1];
            for (k, &c) in exact.iter().enumerate() {
                next[k] += c;
                next[k + 1] -= c * r as f64;
            }
            exact = next;
        }
        let errs: Vec<f64> = METHODS
            .iter()
            .map(|&m| {
                let p = charpoly(a.as_ref(), &m.into()).unwrap();
                // relative error coefficient by coefficient
                p.coefficients
                    .iter()
                    .zip(&exact)
                    .map(|(x, y)| ((x - y) / y).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        eprintln!("n = {n}: max relative coefficient error leverrier {:.1e}, hessenberg {:.1e}, eig {:.1e}", errs[0], errs[1], errs[2]);
        assert!(errs[1] < 1e-6, "hessenberg n={n}: {:e}", errs[1]);
        if n == 30 {
            worst_lev_n30 = errs[0];
        }
    }
    // the documented breakdown: Leverrier loses the small coefficients as n grows
    assert!(
        worst_lev_n30 > 1e-6,
        "Leverrier unexpectedly accurate at n = 30: {worst_lev_n30:e}"
    );
}

#[test]
fn bad_input_is_an_error() {
    let rect = Mat::<f64>::zeros(2, 3);
    for m in METHODS {
        assert!(matches!(
            charpoly(rect.as_ref(), &m.into()),
            Err(LinalgError::NotSquare { .. })
        ));
    }
    let nan = faer::mat![[1.0, f64::NAN], [0.0, 1.0]];
    for m in METHODS {
        assert!(matches!(
            charpoly(nan.as_ref(), &m.into()),
            Err(LinalgError::NonFinite { .. })
        ));
    }
    let empty = Mat::<f64>::zeros(0, 0);
    for m in METHODS {
        assert_eq!(
            charpoly(empty.as_ref(), &m.into()).unwrap().coefficients,
            vec![1.0]
        );
    }
    // overflow is reported, not returned as Inf: c_n = det = 1e200^2
    let huge = faer::mat![[1e200, 0.0], [0.0, 1e200]];
    assert!(matches!(
        charpoly(huge.as_ref(), &CharpolyMethod::Hessenberg.into()),
        Err(LinalgError::Overflow { index: 2, .. })
    ));
    let _ = c64::new(0.0, 0.0);
}

/// Leverrier's polynomial against faer's eigenvalues: the roots of the computed coefficients
/// (companion eigenvalues, polished by Newton's method in double-double on the same
/// coefficients, so that what is measured is the polynomial, not the root finder), matched one
/// to one with faer's eigenvalues of A.
///
/// # The bound
/// For a simple eigenvalue λ of A with unit right and left eigenvectors x, y, the adjugate at λ
/// is `adj(λI − A) = p′(λ) x yᴴ / (yᴴx)`, so `|p′(λ)| = ‖adj(λI − A)‖₂ / κ` with
/// `κ = 1/|yᴴx|`, and `‖adj(λI − A)‖₂ = σ₁ ⋯ σₙ₋₁` of `A − λI`. A perturbation δp of the
/// coefficients moves the root by `δλ = −δp(λ)/p′(λ)` to first order, that is
///
/// `|δλ| ≤ κ · Σₖ |δcₖ| |λ|ⁿ⁻ᵏ / (σ₁ ⋯ σₙ₋₁)`:
///
/// κ times an effective backward error of the polynomial route (a matrix perturbation E moves
/// det(λI − A) by tr(adj · E) to first order, so `|δp(λ)|/‖adj‖₂` is the smallest ‖E‖₂
/// explaining it). The `|δcₖ|` are bounded by a running error analysis of the Faddeev
/// recurrence computed in the test from the returned sequence M̂ₖ (see
/// [`leverrier_coefficient_bounds`]) — a priori in the sense that it uses only the standard
/// model of floating-point products and sums, never the exact coefficients. faer's own error
/// adds `κ · 16 n u ‖A‖_F` (backward-stable QR), and the double-double polish `4u|λ|`. A factor
/// 2 covers the second-order terms of both first-order expansions.
///
/// Returns, per eigenvalue of A, the distance to its matched root and the bound.
fn leverrier_root_check(a: &Mat<f64>) -> (Vec<f64>, Vec<f64>) {
    let n = a.nrows();
    let u = f64::EPSILON / 2.0;
    let lev = leverrier(a.as_ref()).unwrap();
    let beta = leverrier_coefficient_bounds(a, &lev.sequence, &lev.coefficients);
    let roots = polynomial_roots(&lev.coefficients);
    let (lam, kappa) = eigen_with_conditions(a);
    let anorm = a.norm_l2();
    let tol: Vec<f64> = (0..n)
        .map(|i| {
            let z = lam[i];
            let shifted = Mat::<c64>::from_fn(n, n, |p, q| {
                c64::new(a[(p, q)], 0.0) - if p == q { z } else { c64::new(0.0, 0.0) }
            });
            let sv = shifted.singular_values().unwrap();
            let adj: f64 = sv[..n - 1].iter().product();
            let dp: f64 = (1..=n)
                .map(|k| beta[k] * z.norm().powi((n - k) as i32))
                .sum();
            2.0 * kappa[i] * (dp / adj + 16.0 * n as f64 * u * anorm) + 4.0 * u * z.norm()
        })
        .collect();
    (match_roots(&lam, &roots), tol)
}

/// The distance from each λᵢ to its root under a one-to-one matching, closest pairs first.
fn match_roots(lam: &[c64], roots: &[c64]) -> Vec<f64> {
    let n = lam.len();
    let mut pairs: Vec<(f64, usize, usize)> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| ((lam[i] - roots[j]).norm(), i, j))
        .collect();
    pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
    let (mut used_i, mut used_j) = (vec![false; n], vec![false; n]);
    let mut err = vec![f64::INFINITY; n];
    for (d, i, j) in pairs {
        if !used_i[i] && !used_j[j] {
            used_i[i] = true;
            used_j[j] = true;
            err[i] = d;
        }
    }
    err
}

/// First-order bounds βₖ on |ĉₖ − cₖ| for the coefficients Leverrier returns, from its
/// recurrence `Pₖ = A M̂ₖ`, `ĉₖ = −tr(Pₖ)/k`, `M̂ₖ₊₁ = Pₖ + ĉₖ I` in the standard model
/// (`|fl(AB) − AB| ≤ γₙ |A||B|` entrywise for any summation order, `γₙ = nu/(1 − nu)`;
/// u = 2⁻⁵³). With Gₖ ≥ |M̂ₖ − Mₖ| entrywise (G₁ = 0, M₁ = I exactly):
///
/// `βₖ = (Σᵢⱼ |aᵢⱼ| (Gₖ)ⱼᵢ + γₙ tr(|A||M̂ₖ|) + γₙ Σᵢ |(Pₖ)ᵢᵢ|)/k + u|ĉₖ|`,
/// `Gₖ₊₁ = |A| Gₖ + γₙ |A||M̂ₖ| + (βₖ + u |M̂ₖ₊₁|ᵢᵢ) I`.
///
/// Leverrier's exact power-of-two scaling commutes with rounding, so the analysis runs on the
/// unscaled A and sequence. The bound grows like ‖|A|‖ᵏ while |cₖ| grows like the products of
/// the eigenvalues: it is pessimistic by the ratio (that is the method's instability, which the
/// measured errors show as well), yet certifies the roots to 4e-8 κ‖A‖_F at n = 12 (measured).
fn leverrier_coefficient_bounds(a: &Mat<f64>, seq: &[Mat<f64>], c: &[f64]) -> Vec<f64> {
    let n = a.nrows();
    let u = f64::EPSILON / 2.0;
    let gamma = n as f64 * u / (1.0 - n as f64 * u);
    let abs_a = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)].abs());
    let mut g = Mat::<f64>::zeros(n, n);
    let mut beta = vec![0.0; n + 1];
    for k in 1..=n {
        let mk = &seq[k - 1];
        let abs_mk = Mat::<f64>::from_fn(n, n, |i, j| mk[(i, j)].abs());
        let am = &abs_a * &abs_mk;
        let p = a * mk;
        let mut tr_ad = 0.0;
        for i in 0..n {
            for j in 0..n {
                tr_ad += abs_a[(i, j)] * g[(j, i)];
            }
        }
        let tr_am: f64 = (0..n).map(|i| am[(i, i)]).sum();
        let diag_p: f64 = (0..n).map(|i| p[(i, i)].abs()).sum();
        let b = (tr_ad + gamma * tr_am + gamma * diag_p) / k as f64 + u * c[k].abs();
        beta[k] = b;
        if k < n {
            let mut next = &abs_a * &g;
            for i in 0..n {
                for j in 0..n {
                    next[(i, j)] += gamma * am[(i, j)];
                }
                next[(i, i)] += b + u * seq[k][(i, i)].abs();
            }
            g = next;
        }
    }
    beta
}

/// `p(z)` and `p′(z)` by Horner's rule in complex double-double.
fn horner_dd(c: &[f64], z: c64) -> (c64, c64) {
    use crate::dd::Cdd;
    let zz = Cdd::from_c64(z);
    let (mut p, mut dp) = (Cdd::default(), Cdd::default());
    for &ck in c {
        dp = dp * zz + p;
        p = p * zz + Cdd::from_c64(c64::new(ck, 0.0));
    }
    (p.to_c64(), dp.to_c64())
}

/// The roots of the monic `c` (highest degree first): eigenvalues of the companion matrix of
/// the polynomial scaled to roots of geometric-mean size ≈ 1 (z = 2ᵏw, 2ᵏ near |cⱼ|^{1/j} for
/// the last nonzero cⱼ: exact, and it keeps the coefficients of large and small roots alike
/// above the companion's backward error ε‖C‖ — scaling by Fujiwara's bound max |cⱼ|^{1/j}
/// instead was measured to lose roots of order-40 polynomials entirely), each polished by Newton's
/// method on the scaled polynomial with double-double evaluation, keeping the iterate of
/// smallest |p| and never moving a root by half its distance to the nearest other companion
/// eigenvalue or more (so two starts cannot converge to one root).
fn polynomial_roots(c: &[f64]) -> Vec<c64> {
    let n = c.len() - 1;
    if n == 0 {
        return Vec::new();
    }
    // the geometric mean of the nonzero roots' magnitudes, |c_j|^{1/j} for the last nonzero c_j
    let mean = (1..=n)
        .rev()
        .find(|&j| c[j] != 0.0)
        .map_or(1.0, |j| c[j].abs().powf(1.0 / j as f64));
    let k = mean.log2().round() as i32;
    let sc = 2f64.powi(k);
    let cs: Vec<f64> = (0..=n).map(|j| c[j] / sc.powi(j as i32)).collect();
    let comp = Mat::<f64>::from_fn(n, n, |i, j| {
        if i == 0 {
            -cs[j + 1]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let starts = comp.eigenvalues().unwrap();
    (0..n)
        .map(|r| {
            let z0 = starts[r];
            let reach = (0..n)
                .filter(|&q| q != r)
                .map(|q| (starts[q] - z0).norm())
                .fold(f64::INFINITY, f64::min)
                / 2.0;
            let mut z = z0;
            let mut best = (z0, horner_dd(&cs, z0).0.norm());
            for _ in 0..40 {
                let (p, dp) = horner_dd(&cs, z);
                if p.norm() < best.1 {
                    best = (z, p.norm());
                }
                if dp.norm() == 0.0 || p.norm() == 0.0 {
                    break;
                }
                let step = p / dp;
                z -= step;
                if (z - z0).norm() > reach {
                    break;
                }
                if step.norm() <= 1e-18 * z.norm() {
                    let pz = horner_dd(&cs, z).0.norm();
                    if pz < best.1 {
                        best = (z, pz);
                    }
                    break;
                }
            }
            best.0 * sc
        })
        .collect()
}

/// Eigenvalues of A with their condition numbers κᵢ = ‖yᵢ‖‖xᵢ‖ (xᵢ a column of V, yᵢᴴ the row
/// of V⁻¹: the left eigenvector scaled so that yᵢᴴxᵢ = 1, hence κᵢ = 1/|ŷᵢᴴx̂ᵢ| for the unit
/// vectors), from faer's eigendecomposition.
fn eigen_with_conditions(a: &Mat<f64>) -> (Vec<c64>, Vec<f64>) {
    use faer::linalg::solvers::Solve;
    let n = a.nrows();
    let eig = a.eigen().unwrap();
    let v = eig.U();
    let id = Mat::<c64>::from_fn(n, n, |i, j| c64::new(f64::from(u8::from(i == j)), 0.0));
    let vinv = v.partial_piv_lu().solve(&id);
    let lam: Vec<c64> = (0..n).map(|i| eig.S()[i]).collect();
    let kappa = (0..n)
        .map(|i| {
            let r: f64 = (0..n).map(|j| vinv[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            let c: f64 = (0..n).map(|j| v[(j, i)].norm_sqr()).sum::<f64>().sqrt();
            (r * c).max(1.0)
        })
        .collect();
    (lam, kappa)
}

/// The effective backward error of the roots of `coeffs` as eigenvalues of A:
/// maxᵢ |root − λᵢ| / (κᵢ ‖A‖_F) under the one-to-one matching.
fn route_eta(a: &Mat<f64>, coeffs: &[f64]) -> f64 {
    let (lam, kappa) = eigen_with_conditions(a);
    let err = match_roots(&lam, &polynomial_roots(coeffs));
    let anorm = a.norm_l2();
    (0..lam.len())
        .map(|i| err[i] / (kappa[i] * anorm))
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(cases(128))]

    /// Leverrier's roots against faer's eigenvalues on random matrices of order 1–12 (where the
    /// running bound certifies them: measured, its κ-relative size tol/(κ‖A‖_F) is ≤ 4e-8 at
    /// n = 12 and 1.6e-6 at n = 14), each eigenvalue within its own condition-number bound
    /// (see [`leverrier_root_check`]). Gaussian matrices at scales 10^±20, half of them made
    /// non-normal by a graded similarity D G D⁻¹ (D = diag(10^{t i/n}), t ≤ 3), which raises
    /// the κᵢ to 10³ and more without changing the eigenvalues. The scales keep every
    /// coefficient (up to |λ|¹² ≈ 10^±250) in the normal range, where the standard model of
    /// the bound holds: at 10⁻²⁷ and n = 12, cₙ ≈ 10⁻³²⁰ is subnormal and carries a few bits
    /// only (measured: a root off by 1e-7 of its size), which no coefficient bound in
    /// relative precision covers.
    #[test]
    fn leverrier_roots_match_faer_eigenvalues_within_condition_bound(n in 1usize..=12, seed in any::<u64>(), e in -20i32..=20, grade in 0.0f64..3.0, graded in any::<bool>()) {
        let g = gaussian(n, n, seed);
        let t = if graded { grade } else { 0.0 };
        let d = |i: usize| 10f64.powf(t * i as f64 / n as f64);
        let scale = 10f64.powi(e);
        let a = Mat::<f64>::from_fn(n, n, |i, j| scale * g[(i, j)] * d(i) / d(j));
        let (err, tol) = leverrier_root_check(&a);
        for i in 0..n {
            prop_assert!(err[i] <= tol[i], "eigenvalue {}: Leverrier root off by {:e}, bound {:e}", i, err[i], tol[i]);
        }
    }
}

/// Where Leverrier stops being accurate, measured: the effective backward error of its roots,
/// η = maxᵢ |λ̃ᵢ − λᵢ| / (κᵢ ‖A‖_F) (λ̃ the roots of its coefficients, λ faer's eigenvalues; a
/// backward-stable eigensolver has η ≈ 1e-16), on Gaussian matrices of 8 fixed seeds. Measured
/// (faer 0.24, the largest η of the 8): n = 10: 5.7e-16, 20: 1.1e-14, 30: 3.7e-11, 40: 1.6e-9,
/// 44: 2.2e-9, 46: 2.5e-8, 48: 4.2e-7, 50: 2.0e-8, 52: 1.1e-5, 54: 2.9e-6, 56: 1.4e-5,
/// 60: 2.1e-5, 64: 3.4e-4, 80: 6.6e-3. So η ≤ 1e-6 up to n = 50 and above it from n = 52 on:
/// beyond n ≈ 51 the roots are ten digits worse than a backward-stable solver's. The Hessenberg
/// route's coefficients give η ≤ 2e-15 on the same matrices up to n = 80: the loss is
/// Leverrier's, not the polynomial's conditioning. (On Q diag(1, …, n) Qᵀ both routes lose the
/// roots together from n ≈ 16 — η ≈ 1e-6 at n = 16, 0.2 at n = 25 — the Wilkinson
/// conditioning of roots 1, …, n; that family cannot separate the methods.)
#[test]
fn leverrier_roots_lose_accuracy_beyond_order_fifty() {
    let worst = |n: usize, method: CharpolyMethod| {
        (0..8u64)
            .map(|seed| {
                let a = gaussian(n, n, seed);
                route_eta(
                    &a,
                    &charpoly(a.as_ref(), &method.into()).unwrap().coefficients,
                )
            })
            .fold(0.0, f64::max)
    };
    for n in [10usize, 20, 30, 40] {
        let eta = worst(n, CharpolyMethod::Leverrier);
        eprintln!("n = {n}: Leverrier root backward error {eta:.1e}");
        assert!(
            eta <= 1e-8,
            "Leverrier inaccurate already at n = {n}: eta {eta:e}"
        );
    }
    for n in [56usize, 60, 64] {
        let eta = worst(n, CharpolyMethod::Leverrier);
        let hess = worst(n, CharpolyMethod::Hessenberg);
        eprintln!("n = {n}: Leverrier {eta:.1e}, Hessenberg {hess:.1e}");
        assert!(
            eta > 1e-6,
            "Leverrier unexpectedly accurate at n = {n}: eta {eta:e}"
        );
        assert!(
            hess <= 1e-12,
            "the Hessenberg route lost the roots at n = {n}: eta {hess:e}"
        );
    }
}
