//! The report's Fig. 1 chain in one program: the Hoop/Column-like structure, its 34 modes, an
//! LQR on the first 13, an impulse on the hoop, the closed-loop response; prints settling, the
//! force-impulse requirements per actuator, the momentum balance (the net impulse of the
//! actuators must cancel the disturbance's once the structure is at rest) and the spillover
//! verdict for ideal and for collocated sensing.
//!
//! `cargo run --release --example closed_loop [SCENARIO.toml]` (default
//! `scenarios/closed_loop/hoop_column.toml`).

use std::path::PathBuf;

use flexspace::closed_loop::Sensing;

fn main() -> Result<(), flexspace::Error> {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/scenarios/closed_loop/hoop_column.toml"
            ))
        });
    let text = std::fs::read_to_string(&path).map_err(|source| flexspace::io::IoError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let mut sc = flexspace::closed_loop::parse_scenario(&text, &path.display().to_string())?;
    // the shipped scenario runs the built-in Hoop/Column-like model
    let source = flexspace::closed_loop::StructureSource::HoopColumn(Default::default());
    let st = flexspace::closed_loop::structure(&source, sc.model.modes)?;
    for sensing in [Sensing::Ideal, Sensing::Collocated] {
        sc.controller.sensing = sensing;
        let r = flexspace::closed_loop::run(&sc, &st)?;
        println!(
            "sensing {sensing}: peak {:.3e} m at {:.2} s, settling {}, destabilised residual modes {:?}",
            r.peak_displacement,
            r.peak_time,
            r.settling_time
                .map_or("none".into(), |t| format!("{t:.2} s")),
            r.destabilised
        );
        if r.unstable_stop.is_some() {
            continue;
        }
        // momentum balance: sum of the net force impulses per direction
        let mut net = [0.0; 3];
        for (a, d) in r.actuators.iter().zip(&r.demand) {
            let at: flexspace::model::GridDof = a.parse().map_err(flexspace::Error::Model)?;
            if !at.dof.is_rotation() {
                net[at.dof.offset()] += d.net_impulse;
            }
        }
        println!("  net actuator impulse (x, y, z) N s: {net:.4?}");
        for d in &r.demand {
            println!(
                "  {:<8} peak {:>10.3e}  total impulse {:>10.3e}",
                d.actuator, d.peak, d.total_impulse
            );
        }
    }
    Ok(())
}
