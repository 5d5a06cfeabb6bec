//! Arbitrary text as a closed-loop scenario (first byte even) or a Hoop/Column specification
//! (odd), both TOML: never a panic; every error one line; every accepted scenario runs on the
//! 16-mode Hoop/Column-like model (duration clamped to 1 s, at most 100 outputs) to a typed error
//! or a finite result (displacements, forces, impulses; settling inside the run); every accepted
//! specification builds a valid model or is a typed error.
#![no_main]

use std::sync::OnceLock;

use flexspace::closed_loop::{
    parse_scenario, run, structure, Structure, StructureSource, StructureSpec,
};
use flexspace::hoop_column::{hoop_column_model, HoopColumnSpec};
use libfuzzer_sys::fuzz_target;

fn hoop16() -> &'static Structure {
    static S: OnceLock<Structure> = OnceLock::new();
    S.get_or_init(|| {
        structure(&StructureSource::HoopColumn(Default::default()), 16)
            .expect("the built-in model")
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    if first % 2 == 0 {
        match parse_scenario(text, "fuzz") {
            Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
            Ok(mut sc) => {
                // the model section is fixed (16 built-in modes); keep runs short
                sc.model = StructureSpec {
                    modes: 16,
                    ..Default::default()
                };
                if sc.simulation.duration.is_finite() && sc.simulation.duration > 1.0 {
                    sc.simulation.duration = 1.0;
                }
                if sc.simulation.output_dt.is_finite()
                    && sc.simulation.output_dt > 0.0
                    && sc.simulation.output_dt < 0.01
                {
                    sc.simulation.output_dt = 0.01;
                }
                match run(&sc, hoop16()) {
                    Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
                    Ok(r) => {
                        assert!(r.peak_displacement.is_finite() && r.final_displacement.is_finite());
                        assert!(r.forces.iter().flatten().all(|f| f.is_finite()));
                        for d in &r.demand {
                            assert!(d.peak.is_finite() && d.total_impulse.is_finite());
                            assert!(d.total_impulse >= d.net_impulse.abs() - 1e-9 * (1.0 + d.total_impulse));
                        }
                        if let Some(t) = r.settling_time {
                            assert!(t >= 0.0 && t <= *r.t.last().unwrap_or(&0.0) + 1e-12);
                        }
                    }
                }
            }
        }
    } else {
        match flexspace::io::parse_toml::<HoopColumnSpec>(text, "fuzz") {
            Err(e) => {
                let _ = e.to_string();
            }
            Ok(spec) => match hoop_column_model(&spec) {
                Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
                Ok(hc) => {
                    assert!(hc.model.validate().is_ok());
                    let total: f64 = hc.masses.iter().map(|m| m.1).sum();
                    assert!((total - 9803.0 * 0.453_592_37).abs() < 1e-6);
                }
            },
        }
    }
});
