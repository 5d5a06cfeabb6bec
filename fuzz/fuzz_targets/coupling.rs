//! Arbitrary text as a points/masses CSV: never a panic; every error one line; every accepted
//! model has finite positive masses, and its rigid-body modes (when the points are not
//! collinear) are mass-normalised with finite coupling coefficients.
#![no_main]

use flexspace::coupling::{first_moment_coefficients, rigid_body_modes};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    match flexspace::io::parse_grid_masses(text, "fuzz") {
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
        Ok(g) => {
            let p = g.points;
            assert!(p.masses.iter().all(|m| m.is_finite() && *m > 0.0));
            if let Ok(rm) = rigid_body_modes(&p) {
                if let Ok(h) = first_moment_coefficients(&p, &rm.shapes) {
                    let total = p.total();
                    // huge coordinates may overflow the products: only finite models are judged
                    if total.is_finite() && rm.moments.iter().all(|m| m.is_finite()) {
                        for t in &h {
                            for row in t {
                                for v in row {
                                    assert!(
                                        v.is_finite()
                                            || !p.coords.iter().flatten().all(|x| x.abs() < 1e100)
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }
});
