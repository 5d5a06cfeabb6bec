//! The lowest modes of a free-free frame lattice mast, with timings and residuals:
//! `cargo run --release --example fe_lattice -- 10 10 167`.

use flexspace::fe::eigen::{lowest_modes, ModeOptions};
use flexspace::fe::{lattice_model, Section};

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("three integers nx ny nz"))
        .collect();
    let (nx, ny, nz) = match args.as_slice() {
        [a, b, c] => (*a, *b, *c),
        _ => (3, 3, 19),
    };
    let section = Section {
        e: 7e10,
        g: 2.6e10,
        area: 1e-4,
        iy: 1e-8,
        iz: 1e-8,
        j: 2e-8,
        density: 2700.0,
    };
    let model = lattice_model(nx, ny, nz, 1.0, section);
    let t = std::time::Instant::now();
    let a = model.assemble().expect("assembly");
    let ta = t.elapsed();
    let mut o = ModeOptions::default();
    o.dense_below = 0;
    if let Ok(t) = std::env::var("FE_TOL") {
        o.tol = t.parse().expect("FE_TOL: a number");
    }
    if let Ok(b) = std::env::var("FE_BLOCK") {
        o.block = b.parse().expect("FE_BLOCK: an integer");
    }
    let t = std::time::Instant::now();
    let m = lowest_modes(&a.k, &a.m, 34, &o).expect("modes");
    let tm = t.elapsed();
    println!(
        "{} dof: assembly {:.1} ms, 34 modes {:.1} ms (Krylov dimension {}, shift {:e})",
        a.dofs.len(),
        ta.as_secs_f64() * 1e3,
        tm.as_secs_f64() * 1e3,
        m.dimension,
        m.shift
    );
    let worst = m.residuals.iter().copied().fold(0.0, f64::max);
    println!("frequencies (rad/s): {:.4?}", &m.frequencies);
    println!("worst relative residual {worst:e}");
}
