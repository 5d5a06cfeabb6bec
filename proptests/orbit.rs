//! The closed-form forced oscillator against its definition: initial conditions exactly, the
//! differential equation by a central difference of θ′ (resonant terms included), and the
//! maximum amplitude between the sampled values and the bound.

use flexspace::orbit::{ForcedOscillator, Sinusoid};
use proptest::prelude::*;

use crate::common::cases;

fn forcing() -> impl Strategy<Value = Vec<(f64, f64)>> {
    proptest::collection::vec((-2.0f64..2.0, -20.0f64..20.0), 0..4)
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn satisfies_the_equation_and_initial_conditions(w2 in 0.1f64..50.0, f in forcing(), th0 in -1.0f64..1.0, dth0 in -1.0f64..1.0, resonant in any::<bool>()) {
        let mut terms: Vec<Sinusoid> = f.iter().map(|&(a, om)| Sinusoid { amplitude: a, frequency: om }).collect();
        if resonant {
            terms.push(Sinusoid { amplitude: 0.7, frequency: -w2.sqrt() });
        }
        let s = ForcedOscillator::new(w2, &terms, th0, dth0).unwrap();
        prop_assert!((s.theta(0.0) - th0).abs() < 1e-14);
        prop_assert!((s.dtheta(0.0) - dth0).abs() < 1e-12 * (1.0 + dth0.abs()));
        let scale: f64 = 1.0 + terms.iter().map(|t| t.amplitude.abs()).sum::<f64>();
        for k in 0..20 {
            let t = 0.37 * k as f64;
            let h = 1e-5;
            let dd = (s.dtheta(t + h) - s.dtheta(t - h)) / (2.0 * h);
            let rhs: f64 = terms.iter().map(|x| x.amplitude * (x.frequency * t).sin()).sum();
            let res = dd + w2 * s.theta(t) - rhs;
            let size = scale * (1.0 + w2) * (1.0 + t);
            prop_assert!(res.abs() < 1e-6 * size, "t = {t}: residual {res}");
        }
        if !resonant {
            let (m, at) = s.max_abs(30.0).unwrap();
            prop_assert!(m <= s.amplitude_bound() * (1.0 + 1e-12));
            prop_assert!((s.theta(at).abs() - m).abs() < 1e-14);
            for k in 0..300 {
                prop_assert!(s.theta(0.1 * k as f64).abs() <= m * (1.0 + 1e-12));
            }
        }
    }
}

#[test]
fn bad_parameters_are_typed_errors() {
    assert!(ForcedOscillator::new(0.0, &[], 0.0, 0.0).is_err());
    assert!(ForcedOscillator::new(f64::NAN, &[], 0.0, 0.0).is_err());
    let bad = [Sinusoid {
        amplitude: f64::INFINITY,
        frequency: 1.0,
    }];
    assert!(ForcedOscillator::new(3.0, &bad, 0.0, 0.0).is_err());
    let s = ForcedOscillator::new(3.0, &[], 0.0, 1.0).unwrap();
    assert!(s.max_abs(-1.0).is_err());
    assert!(s.max_abs(1e12).is_err());
}
