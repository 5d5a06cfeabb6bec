//! Arbitrary small pairs (A, B) with arbitrary f64 bit patterns (NaN, ±Inf, subnormals, huge):
//! every control kernel returns a typed error or an outcome whose invariants hold — stairs sum
//! to the staircase dimension, dimensions ≤ n, T orthogonal to working precision, the distance
//! estimate ≤ the PBH minimum, never a NaN in a returned number.
#![no_main]

use arbitrary::Arbitrary;
use flexspace::control::{
    controllability, distance_estimate, kalman_rank, pbh, ControllabilityOptions,
};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    n: u8,
    m: u8,
    values: Vec<u64>,
    /// Use raw bit patterns (true) or small integers (false: structured, exact cases).
    raw: bool,
}

fuzz_target!(|inp: Input| {
    let n = inp.n as usize % 9;
    let m = inp.m as usize % 4;
    let val = |k: usize| {
        let v = inp.values.get(k).copied().unwrap_or(0);
        if inp.raw {
            f64::from_bits(v)
        } else {
            ((v % 7) as f64) - 3.0
        }
    };
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| val(i * n + j));
    let b = faer::Mat::<f64>::from_fn(n, m, |i, j| val(n * n + i * m + j));
    let Ok(c) = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default()) else {
        return;
    };
    assert!(c.controllable_dim <= c.staircase_dim && c.staircase_dim <= n);
    assert_eq!(c.stairs.iter().sum::<usize>(), c.staircase_dim);
    assert_eq!(c.controllable, c.controllable_dim == n);
    for d in &c.decisions {
        assert!(d.singular_values.iter().all(|s| s.is_finite() && *s >= 0.0));
        assert!(d.threshold.is_finite());
    }
    let tt = c.t.transpose() * &c.t;
    for i in 0..n {
        for j in 0..n {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((tt[(i, j)] - want).abs() < 1e-10, "T not orthogonal");
        }
    }
    if let Ok(k) = kalman_rank(a.as_ref(), b.as_ref()) {
        assert!(k <= n);
    }
    if let (Ok(p), Ok(d)) = (
        pbh(a.as_ref(), b.as_ref()),
        distance_estimate(a.as_ref(), b.as_ref()),
    ) {
        assert!(!p.min_sv.is_nan() && !d.distance.is_nan());
        assert!(d.distance <= p.min_sv * (1.0 + 1e-12) || p.min_sv.is_infinite());
    }
});
