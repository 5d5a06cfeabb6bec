//! Arbitrary text as a simulation scenario: never a panic; every parse error and range error is
//! one line naming what is wrong; a valid scenario of at most 2 orbits runs to finite states or
//! a typed integration error.
#![no_main]

use flexspace::io::parse_orbit_scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    match parse_orbit_scenario(text, "fuzz") {
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
        Ok(sc) => {
            if sc.run.orbits <= 2.0 && (sc.run.outputs_per_orbit as f64) * sc.run.orbits <= 1e4 {
                let mut steps = 0usize;
                if let Ok(sim) = sc.run(&mut |_, _| steps += 1) {
                    assert!(sim.states.iter().all(|v| v.is_finite()));
                }
            }
        }
    }
});
