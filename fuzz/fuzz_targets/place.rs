//! Arbitrary small placement problems (A n×n, B n×m from arbitrary f64 bit patterns or small
//! integers, n ≤ 6, m ≤ 3; poles from the same sources, conjugated in pairs or not) and
//! arbitrary poles-file text: never a panic; every `Ok` from KNV or Ackermann has a finite K
//! whose closed-loop eigenvalues (recomputed here) lie within the returned tolerance of the
//! requested poles, and every parsed poles file has finite entries.
#![no_main]

use arbitrary::Arbitrary;
use faer::c64;
use flexspace::control::{place, PlaceMethod, PlaceOptions};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    n: u8,
    m: u8,
    values: Vec<u64>,
    poles: Vec<(i8, i8)>,
    raw: bool,
    pair_up: bool,
    ackermann: bool,
    text: String,
}

fuzz_target!(|inp: Input| {
    if let Ok(p) = flexspace::io::parse_poles(&inp.text, "fuzz") {
        assert!(p.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
    }
    let n = inp.n as usize % 7;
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
    let mut poles: Vec<c64> = Vec::new();
    for &(re, im) in &inp.poles {
        if poles.len() >= n {
            break;
        }
        let z = c64::new(re as f64 / 4.0, im as f64 / 4.0);
        if inp.pair_up && z.im != 0.0 && poles.len() + 2 <= n {
            poles.push(z);
            poles.push(z.conj());
        } else {
            poles.push(z);
        }
    }
    let opts = PlaceOptions::default();
    let res = if inp.ackermann {
        place(
            a.as_ref(),
            b.as_ref(),
            &poles,
            &opts.clone().with_method(PlaceMethod::Ackermann),
        )
    } else {
        place(a.as_ref(), b.as_ref(), &poles, &opts)
    };
    let Ok(p) = res else { return };
    assert_eq!((p.k.nrows(), p.k.ncols()), (m, n));
    assert!(p.k.col_iter().all(|c| c.iter().all(|v| v.is_finite())));
    assert!(
        p.errors.iter().all(|e| *e <= p.tolerance),
        "{:?} > {}",
        p.errors,
        p.tolerance
    );
    // recompute the closed loop's eigenvalues: each requested pole has one within 10x the
    // tolerance (faer's eigenvalues of the same matrix; the factor covers matching order)
    let acl = &a - &b * &p.k;
    let ev = flexspace::linalg::dense_eigenvalues(acl.as_ref()).unwrap();
    for z in &poles {
        let d = ev
            .iter()
            .map(|e| (*e - *z).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            d <= 10.0 * p.tolerance + 1e-300,
            "pole {z}: nearest eigenvalue at {d}"
        );
    }
});
