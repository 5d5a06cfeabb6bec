//! The CAREX benchmark collection (Benner, Laub & Mehrmann 1995, SPC 95_23; Abels & Benner 1999,
//! SLICOT Working Note 1999-14) for the continuous algebraic Riccati equation
//! `0 = Q + AᵀX + XA − XGX`, `G = BR⁻¹Bᵀ`: every example with an analytic solution, over its
//! parameter range, against that solution, with both solvers; the scalable spring–mass–dashpot
//! chain (CAREX 4.3, example 19 of the 1995 report) by its residual and by the two solvers'
//! agreement. Matrices as the collection's `carex.m` defines them.
//!
//! Tolerances: the forward error of a backward-stable CARE solver is about κ_CARE · ε; the
//! parameter-dependent examples are there to drive κ up, so each bound below is stated with the
//! example's growth (the measured error is printed by `cargo test --release --test golden --
//! --nocapture`).

use faer::Mat;
use flexspace::control::carex::spring_mass_dashpot_chain;
use flexspace::control::{care, CareOptions, CareOutcome};

fn m(r: usize, c: usize, v: &[f64]) -> Mat<f64> {
    Mat::from_fn(r, c, |i, j| v[i * c + j])
}

fn rel_err(x: &Mat<f64>, want: &Mat<f64>) -> f64 {
    (x - want).norm_l2() / want.norm_l2()
}

/// The sign method's and Newton–Kleinman's solutions (both must succeed).
fn both_methods(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
) -> (CareOutcome, CareOutcome) {
    let solve =
        |o: &CareOptions| care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, o).unwrap();
    (
        solve(&CareOptions::default()),
        solve(&CareOptions::newton_kleinman(None)),
    )
}

/// Solves with the sign, Newton–Kleinman and Schur methods; returns the worst relative error
/// and the worse residual of the first two (the Schur residual is checked inside).
fn solve_both(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    want: &Mat<f64>,
) -> (f64, f64) {
    let (s, nk) = both_methods(a, b, q, r);
    // Laub's ordered-Schur method too: its X within the same error, its residual within its own
    // refinement tolerance 10 n eps (checked here, not folded into the bounds of the callers)
    let mut so = CareOptions::default();
    so.method = flexspace::control::CareMethod::Schur;
    let sc = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &so).unwrap();
    let n = a.nrows() as f64;
    let best = s.relative_residual.max(nk.relative_residual);
    assert!(
        sc.relative_residual <= (10.0 * n * f64::EPSILON).max(best),
        "Schur residual {:e}",
        sc.relative_residual
    );
    (
        rel_err(&s.x, want)
            .max(rel_err(&nk.x, want))
            .max(rel_err(&sc.x, want)),
        s.relative_residual.max(nk.relative_residual),
    )
}

#[test]
fn carex_1_1_and_1_2_exact() {
    let (e, r) = solve_both(
        &m(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        &m(2, 1, &[0.0, 1.0]),
        &m(2, 2, &[1.0, 0.0, 0.0, 2.0]),
        &m(1, 1, &[1.0]),
        &m(2, 2, &[2.0, 1.0, 1.0, 2.0]),
    );
    println!("CAREX 1.1: error {e:.1e}, residual {r:.1e}");
    assert!(e <= 1e-14 && r <= 1e-15, "1.1: {e:e} {r:e}");
    let s = 1.0 + 2f64.sqrt();
    let (e, r) = solve_both(
        &m(2, 2, &[4.0, 3.0, -4.5, -3.5]),
        &m(2, 1, &[1.0, -1.0]),
        &m(2, 2, &[9.0, 6.0, 6.0, 4.0]),
        &m(1, 1, &[1.0]),
        &m(2, 2, &[9.0 * s, 6.0 * s, 6.0 * s, 4.0 * s]),
    );
    println!("CAREX 1.2: error {e:.1e}, residual {r:.1e}");
    assert!(e <= 1e-13 && r <= 1e-14, "1.2: {e:e} {r:e}");
}

/// 2.1: A = diag(1, −2), B = [ε; 0], Q = 11ᵀ; ill-conditioned as ε → 0 (X₁₁ = (1 + √(1 + ε²))/ε²).
#[test]
fn carex_2_1_over_its_range() {
    for k in 0..=6 {
        let d = 10f64.powi(-k);
        let s = (1.0 + d * d).sqrt();
        let s2 = 2.0 + s;
        let want = m(
            2,
            2,
            &[
                (1.0 + s) / (d * d),
                1.0 / s2,
                1.0 / s2,
                (1.0 - d * d / (s2 * s2)) / 4.0,
            ],
        );
        let (e, r) = solve_both(
            &m(2, 2, &[1.0, 0.0, 0.0, -2.0]),
            &m(2, 1, &[d, 0.0]),
            &m(2, 2, &[1.0, 1.0, 1.0, 1.0]),
            &m(1, 1, &[1.0]),
            &want,
        );
        println!("CAREX 2.1 eps = {d:e}: error {e:.1e}, residual {r:.1e}");
        // ‖X‖ grows as 2/ε²: allow ε·(1/ε²)·16
        assert!(
            e <= 16.0 * f64::EPSILON / (d * d) && r <= 1e-14,
            "2.1 eps {d:e}: {e:e} {r:e}"
        );
    }
}

/// 2.3: A = [[0, ε], [0, 0]], B = e₂, Q = I; ill-conditioned as ε → ∞ (X = [[s/ε, 1], [1, s]]).
#[test]
fn carex_2_3_over_its_range() {
    for k in 0..=6 {
        let d = 10f64.powi(k);
        let s = (1.0 + 2.0 * d).sqrt();
        let (e, r) = solve_both(
            &m(2, 2, &[0.0, d, 0.0, 0.0]),
            &m(2, 1, &[0.0, 1.0]),
            &m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            &m(1, 1, &[1.0]),
            &m(2, 2, &[s / d, 1.0, 1.0, s]),
        );
        println!("CAREX 2.3 eps = {d:e}: error {e:.1e}, residual {r:.1e}");
        assert!(
            e <= 100.0 * f64::EPSILON * d.max(1.0) && r <= 1e-14,
            "2.3 eps {d:e}: {e:e} {r:e}"
        );
    }
}

/// 2.4: A = [[ε + 1, 1], [1, ε + 1]], B = R = I, Q = ε²I; X → a singular limit as ε → 0.
#[test]
fn carex_2_4_over_its_range() {
    for k in 0..=7 {
        let d = 10f64.powi(-k);
        let d1 = d + 1.0;
        let x1 = (2.0 * d1 + (2.0 * d1 * d1 + 2.0).sqrt() + 2f64.sqrt() * d) / 2.0;
        let x2 = x1 / (x1 - d1);
        let (e, r) = solve_both(
            &m(2, 2, &[d1, 1.0, 1.0, d1]),
            &m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            &m(2, 2, &[d * d, 0.0, 0.0, d * d]),
            &m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            &m(2, 2, &[x1, x2, x2, x1]),
        );
        println!("CAREX 2.4 eps = {d:e}: error {e:.1e}, residual {r:.1e}");
        // with the double-double refinement (the default at this order) at working accuracy
        // over the whole range; a working-precision residual alone leaves 10⁻⁹ at ε = 10⁻⁷
        assert!(
            e <= 8.0 * f64::EPSILON && r <= 1e-14,
            "2.4 eps {d:e}: {e:e} {r:e}"
        );
    }
}

/// 2.5: A = [[3 − ε, 1], [4, 2 − ε]], B = 1, Q indefinite, X = [[2, 1], [1, 1]] for every ε,
/// with closed-loop eigenvalues −ε ± i: on the imaginary axis at ε = 0 (a typed error there),
/// ill-conditioned as ε → 0.
#[test]
fn carex_2_5_over_its_range() {
    let at = |d: f64| {
        (
            m(2, 2, &[3.0 - d, 1.0, 4.0, 2.0 - d]),
            m(2, 1, &[1.0, 1.0]),
            m(
                2,
                2,
                &[4.0 * d - 11.0, 2.0 * d - 5.0, 2.0 * d - 5.0, 2.0 * d - 2.0],
            ),
        )
    };
    let (a, b, q) = at(0.0);
    let e = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        m(1, 1, &[1.0]).as_ref(),
        None,
        &CareOptions::default(),
    )
    .unwrap_err();
    println!("CAREX 2.5 eps = 0: {e}");
    assert!(
        matches!(
            e,
            flexspace::control::ControlError::ImaginaryAxis { .. }
                | flexspace::control::ControlError::SignStalled { .. }
        ),
        "{e}"
    );
    for d in [1e-6, 1e-4, 1e-2, 0.5, 1.0, 2.0, 5.0] {
        let (a, b, q) = at(d);
        let (e, r) = solve_both(
            &a,
            &b,
            &q,
            &m(1, 1, &[1.0]),
            &m(2, 2, &[2.0, 1.0, 1.0, 1.0]),
        );
        println!("CAREX 2.5 eps = {d}: error {e:.1e}, residual {r:.1e}");
        // the closed loop sits ε from the axis: the error grows like 1/ε
        assert!(
            e <= 100.0 * f64::EPSILON / d && r <= 1e-14,
            "2.5 eps {d}: {e:e} {r:e}"
        );
    }
}

/// 2.6: 3 × 3, A = ε C diag(1, 2, 3) C, G = I/ε, Q = C diag(1/ε, 1, ε) C, C = I − ⅔11ᵀ;
/// badly scaled as ε → ∞.
#[test]
fn carex_2_6_over_its_range() {
    for k in 0..=6 {
        let d = 10f64.powi(k);
        let c = Mat::from_fn(3, 3, |i, j| if i == j { 1.0 } else { 0.0 } - 2.0 / 3.0);
        let diag = |v: [f64; 3]| Mat::from_fn(3, 3, |i, j| if i == j { v[i] } else { 0.0 });
        let a = Mat::from_fn(3, 3, |i, j| d * (&c * diag([1.0, 2.0, 3.0]) * &c)[(i, j)]);
        let q0 = &c * diag([1.0 / d, 1.0, d]) * &c;
        let q = Mat::from_fn(3, 3, |i, j| 0.5 * (q0[(i, j)] + q0[(j, i)]));
        let dd = d * d;
        let want =
            &c * diag([
                dd + (1.0 + dd * dd).sqrt(),
                2.0 * dd + (d + 4.0 * dd * dd).sqrt(),
                3.0 * dd + d * (1.0 + 9.0 * dd).sqrt(),
            ]) * &c;
        let b = diag([1.0, 1.0, 1.0]);
        let r = diag([d, d, d]);
        let (e, res) = solve_both(&a, &b, &q, &r, &want);
        println!("CAREX 2.6 eps = {d:e}: error {e:.1e}, residual {res:.1e}");
        assert!(
            e <= 1e3 * f64::EPSILON * d.max(1.0) && res <= 1e-14,
            "2.6 eps {d:e}: {e:e} {res:e}"
        );
    }
}

/// Circulant example (1995 no. 16, CAREX 3.2): A = circ(1, −2, 1), G = Q = I; X circulant with
/// eigenvalues λ + √(λ² + 1), λ = −2 + 2cos(2πk/n), so X_ij = (1/n) Σ_k x_k cos(2πk(i − j)/n).
#[test]
fn carex_circulant_exact() {
    for n in [4usize, 16, 64] {
        let a = Mat::from_fn(n, n, |i, j| {
            let d = (i + n - j) % n;
            if d == 0 {
                -2.0
            } else if d == 1 || d == n - 1 {
                1.0
            } else {
                0.0
            }
        });
        let id = Mat::<f64>::identity(n, n);
        let xk: Vec<f64> = (0..n)
            .map(|k| {
                let l = -2.0 + 2.0 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos();
                l + (l * l + 1.0).sqrt()
            })
            .collect();
        let want = Mat::from_fn(n, n, |i, j| {
            let d = (i as f64) - (j as f64);
            xk.iter()
                .enumerate()
                .map(|(k, x)| x * (2.0 * std::f64::consts::PI * k as f64 * d / n as f64).cos())
                .sum::<f64>()
                / n as f64
        });
        let (e, r) = solve_both(&a, &id, &id, &id, &want);
        println!("CAREX circulant n = {n}: error {e:.1e}, residual {r:.1e}");
        assert!(e <= 1e-13 && r <= 1e-14, "n {n}: {e:e} {r:e}");
    }
}

/// CAREX 4.3 (1995 no. 19): l masses μ, springs κ, dampers δ in a chain, n = 2l, forces on the
/// first and last mass, Q = I. No analytic solution: the residual by definition, the two solvers
/// against each other, and X symmetric positive definite with a stable closed loop.
#[test]
fn carex_4_3_spring_mass_dashpot_chain() {
    for (l, mu, kappa, delta) in [
        (5usize, 4.0, 1.0, 4.0),
        (30, 4.0, 1.0, 4.0),
        (30, 1.0, 100.0, 0.01),
    ] {
        let n = 2 * l;
        let (a, b) = spring_mass_dashpot_chain(l, mu, kappa, delta).unwrap();
        let q = Mat::<f64>::identity(n, n);
        let r = Mat::<f64>::identity(2, 2);
        let (s, nk) = both_methods(&a, &b, &q, &r);
        let agree = rel_err(&s.x, &nk.x);
        println!(
            "CAREX 4.3 l = {l} (mu {mu}, kappa {kappa}, delta {delta}): residual sign {:.1e} NK {:.1e}, agreement {agree:.1e}, sign iterations {}, NK steps {}",
            s.relative_residual, nk.relative_residual, s.sign_iterations, nk.newton_steps.len()
        );
        let tol = 10.0 * n as f64 * f64::EPSILON;
        assert!(
            s.relative_residual <= tol && nk.relative_residual <= tol,
            "residuals above 10 n eps = {tol:e}"
        );
        assert!(agree <= 1e-9, "{agree:e}");
        assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        let llt = s.x.llt(faer::Side::Lower);
        assert!(llt.is_ok(), "X not positive definite");
    }
}
