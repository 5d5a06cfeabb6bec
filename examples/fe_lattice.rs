//! The lowest modes of a free-free frame lattice mast, with timings and residuals:
//! `cargo run --release --example fe_lattice -- 10 10 167`.

use flexspace::fe::eigen::{lowest_modes, ModeOptions};
use flexspace::fe::{lattice_model, LATTICE_SECTION};

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("three integers nx ny nz"))
        .collect();
    let (nx, ny, nz) = match args.as_slice() {
        [a, b, c] => (*a, *b, *c),
        _ => (3, 3, 19),
    };
    let model = lattice_model(nx, ny, nz, 1.0, LATTICE_SECTION);
    let t = std::time::Instant::now();
    let a = model.assemble().expect("assembly");
    let ta = t.elapsed();
    let mut o = ModeOptions::default();
    o.dense_below = 0;
    if let Ok(t) = std::env::var("FE_TOL") {
        o.tol = t.parse().expect("FE_TOL: a number");
    }
    if let Ok(s) = std::env::var("FE_SHIFT") {
        o.shift = Some(s.parse().expect("FE_SHIFT: a number"));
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
    if std::env::var("FE_FACTOR_TIME").is_ok() {
        // K + 1·M is positive definite for this free-free model: the cost of one factorisation
        let mut t2: Vec<faer::sparse::Triplet<usize, usize, f64>> = Vec::new();
        for (mat, s) in [(&a.k, 1.0), (&a.m, 1.0)] {
            for j in 0..mat.ncols() {
                let rows = mat.as_ref().symbolic().row_idx();
                for p in mat.as_ref().col_range(j) {
                    t2.push(faer::sparse::Triplet::new(
                        rows[p],
                        j,
                        s * mat.as_ref().val()[p],
                    ));
                }
            }
        }
        let km = faer::sparse::SparseColMat::<usize, f64>::try_new_from_triplets(
            a.k.nrows(),
            a.k.ncols(),
            &t2,
        )
        .unwrap();
        let t = std::time::Instant::now();
        let llt = km.sp_cholesky(faer::Side::Lower);
        println!(
            "one sparse Cholesky of K: {:.1} ms (ok: {})",
            t.elapsed().as_secs_f64() * 1e3,
            llt.is_ok()
        );
    }
    let worst = m.residuals.iter().copied().fold(0.0, f64::max);
    println!(
        "omega[6] {:.10}, omega[33] {:.10}",
        m.frequencies[6.min(m.frequencies.len() - 1)],
        m.frequencies[m.frequencies.len() - 1]
    );
    println!("frequencies (rad/s): {:.4?}", &m.frequencies);
    println!("worst relative residual {worst:e}");
}
