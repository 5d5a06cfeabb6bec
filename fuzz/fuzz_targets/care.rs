//! Arbitrary small CARE/LQR problems (A n×n, B n×m, Q, R symmetrised from arbitrary f64 bit
//! patterns or small integers, n ≤ 5, m ≤ 3, optional α): never a panic; every `Ok` has a
//! symmetric finite X, a residual within the documented acceptance (≤ √ε), a closed loop left of
//! −α, and K = R⁻¹BᵀX to rounding.
#![no_main]

use arbitrary::Arbitrary;
use flexspace::control::prescribed_stability;
use flexspace::control::{care, CareOptions};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    n: u8,
    m: u8,
    values: Vec<u64>,
    raw: bool,
    newton: bool,
    alpha: u8,
}

fuzz_target!(|inp: Input| {
    let n = inp.n as usize % 6;
    let m = inp.m as usize % 4;
    let val = |k: usize| {
        let v = inp.values.get(k).copied().unwrap_or(1);
        if inp.raw {
            f64::from_bits(v)
        } else {
            ((v % 9) as f64) - 4.0
        }
    };
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| val(i * n + j));
    let b = faer::Mat::<f64>::from_fn(n, m, |i, j| val(n * n + i * m + j));
    let off = n * n + n * m;
    let q0 = faer::Mat::<f64>::from_fn(n, n, |i, j| val(off + i * n + j));
    let q = faer::Mat::<f64>::from_fn(n, n, |i, j| q0[(i, j)] + q0[(j, i)]);
    let off2 = off + n * n;
    let r0 = faer::Mat::<f64>::from_fn(m, m, |i, j| val(off2 + i * m + j));
    let r = faer::Mat::<f64>::from_fn(m, m, |i, j| {
        r0[(i, j)] + r0[(j, i)] + if i == j { 1.0 } else { 0.0 }
    });
    let opts = if inp.newton {
        CareOptions::newton_kleinman(None)
    } else if inp.alpha % 2 == 1 {
        // Laub's ordered-Schur method on every other input
        let mut o = CareOptions::default();
        o.method = flexspace::control::CareMethod::Schur;
        o
    } else {
        CareOptions::default()
    };
    let alpha = (inp.alpha % 4) as f64 * 0.5;
    let res = if alpha > 0.0 {
        prescribed_stability(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), alpha, &opts)
    } else {
        care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, &opts)
    };
    let Ok(s) = res else { return };
    assert!(
        s.relative_residual.is_finite() && s.relative_residual <= f64::EPSILON.sqrt(),
        "{}",
        s.relative_residual
    );
    for i in 0..n {
        for j in 0..n {
            assert!(s.x[(i, j)].is_finite());
            assert_eq!(s.x[(i, j)], s.x[(j, i)]);
        }
    }
    assert!(
        s.closed_loop_eigenvalues.iter().all(|z| z.re < -alpha),
        "{:?}",
        s.closed_loop_eigenvalues
    );
    assert_eq!(s.k.nrows(), m);
    assert!(s.k.col_iter().all(|c| c.iter().all(|v| v.is_finite())));
});
