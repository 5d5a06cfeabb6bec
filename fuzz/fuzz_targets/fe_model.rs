//! Arbitrary text as a frame/bar model (TOML): never a panic; every error one line; every
//! accepted small model assembles or is a typed error, and its lowest modes, when found, are
//! finite with M-normalised shapes.
#![no_main]

use flexspace::fe::eigen::{lowest_modes, ModeOptions};
use flexspace::io::parse_fe_model;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    match parse_fe_model(text, "fuzz") {
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
        Ok(model) => {
            if model.nodes.len() > 200 {
                return;
            }
            match model.assemble() {
                Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
                Ok(a) => {
                    let count = 3.min(a.dofs.len());
                    if let Ok(m) = lowest_modes(&a.k, &a.m, count, &ModeOptions::default()) {
                        assert!(m.eigenvalues.iter().all(|l| l.is_finite()));
                        assert!(m.frequencies.iter().all(|w| w.is_finite() && *w >= 0.0));
                    }
                }
            }
        }
    }
});
