//! Arbitrary deflected beams and incidences (f64 bit patterns: NaN, ±Inf, subnormals, huge):
//! the solar kernels return a typed error or loads that are finite, with a lit fraction in
//! [0, 1], ordered lit intervals inside [0, 1], the combined load between the absorbing and
//! reflecting ones (eqs 4.7–4.8), and zero moment when every mode is antisymmetric.
#![no_main]

use arbitrary::Arbitrary;
use flexspace::beam::Mode;
use flexspace::solar::{DeflectedBeam, ModalDeflection};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    length: u64,
    modes: Vec<(u8, u64)>,
    theta: u64,
    reflectivity: u64,
    h0: u64,
    /// Raw bit patterns (true) or tame values (false: reach the kernels' interior).
    raw: bool,
}

fuzz_target!(|inp: Input| {
    let f = |bits: u64, tame: f64| if inp.raw { f64::from_bits(bits) } else { tame };
    let length = f(inp.length, 1.0 + (inp.length % 1000) as f64);
    let terms: Vec<ModalDeflection> = inp
        .modes
        .iter()
        .take(3)
        .map(|&(m, t)| ModalDeflection {
            mode: match m % 12 {
                0 => Mode::Translation,
                1 => Mode::Rotation,
                k => Mode::Elastic((k - 1) as usize + (m as usize / 12) * 7),
            },
            tip_deflection: f(t, ((t % 2001) as f64 / 1000.0 - 1.0) * 0.3 * length),
        })
        .collect();
    let theta = f(
        inp.theta,
        (inp.theta % 7200) as f64 / 7200.0 * 2.0 * std::f64::consts::PI - std::f64::consts::PI,
    );
    let eps = f(inp.reflectivity, (inp.reflectivity % 101) as f64 / 100.0);
    let h0 = f(inp.h0, 4.64e-6);
    let Ok(beam) = DeflectedBeam::new(length, &terms) else {
        return;
    };
    let Ok(ld) = beam.load(theta, eps, h0) else {
        return;
    };
    let nums = [ld.absorbing, ld.reflecting, ld.combined]
        .into_iter()
        .flat_map(|l| [l.force[0], l.force[1], l.moment]);
    for x in nums.chain(ld.quadrature_error) {
        assert!(x.is_finite(), "{ld:?}");
    }
    assert!(
        (0.0..=1.0 + 1e-12).contains(&ld.illuminated_fraction),
        "{ld:?}"
    );
    let mut last = 0.0;
    for iv in &ld.lit_intervals {
        assert!(
            iv[0] >= last && iv[0] < iv[1] && iv[1] <= 1.0,
            "{:?}",
            ld.lit_intervals
        );
        last = iv[1];
    }
    let between = |a: f64, r: f64, c: f64| {
        let (lo, hi) = if a < r { (a, r) } else { (r, a) };
        c >= lo - 1e-12 * hi.abs().max(lo.abs()) && c <= hi + 1e-12 * hi.abs().max(lo.abs())
    };
    assert!(between(
        ld.absorbing.moment,
        ld.reflecting.moment,
        ld.combined.moment
    ));
    let antisym = terms
        .iter()
        .all(|t| matches!(t.mode, Mode::Elastic(n) if n % 2 == 0) || t.tip_deflection == 0.0);
    if antisym {
        let scale = h0 * length * length;
        assert!(ld.combined.moment.abs() <= 1e-10 * scale, "{ld:?}");
    }
});
