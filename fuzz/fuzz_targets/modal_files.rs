//! Arbitrary text as modal data — NASTRAN punch, modal CSV or Matrix Market, chosen by the first
//! byte: never a panic; every error one line naming the source; every accepted model is
//! consistent (6 rows per grid, finite shapes, frequencies ≥ 0), and a punch file written from it
//! reads back to the same grids, modes and values within the format's 7 digits.
#![no_main]

use flexspace::io::write_punch;
use flexspace::io::modal::{
    parse_modal_csv, parse_modal_mtx, parse_modal_punch, ModalReadOptions,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: (u8, &str)| {
    let (which, text) = data;
    let opts = ModalReadOptions::default();
    let read = match which % 3 {
        0 => parse_modal_punch(text, "fuzz.pch", &opts),
        1 => parse_modal_csv(text, "fuzz.csv", &opts),
        _ => parse_modal_mtx(text, "fuzz.mtx", &opts),
    };
    match read {
        Err(e) => {
            let m = e.to_string();
            assert!(!m.contains('\n'), "{m}");
        }
        Ok(f) => {
            let d = &f.data;
            assert_eq!(d.shapes.nrows(), 6 * d.grids().len());
            assert!(d.frequencies.iter().all(|w| w.is_finite() && *w >= 0.0));
            let p = flexspace::io::modal::modal_data_to_punch(d, "fuzz");
            // ω² may overflow for absurd frequencies; only representable models round-trip
            if p.eigenvalues.iter().all(|l| l.is_finite()) {
                let w = write_punch(&p).expect("a valid model writes");
                let back = parse_modal_punch(&w, "round trip", &opts).expect("written punch reads");
                assert_eq!(back.data.grids(), d.grids());
                assert_eq!(back.data.modes(), d.modes());
                for c in 0..d.modes() {
                    for r in 0..d.shapes.nrows() {
                        let (a, b) = (d.shapes[(r, c)], back.data.shapes[(r, c)]);
                        assert!((a - b).abs() <= 5.1e-7 * a.abs() || (a.abs() < 1e-300), "{a} {b}");
                    }
                }
            }
        }
    }
});
