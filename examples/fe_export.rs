//! Writes K and M of the free-free frame lattice `nx ny nz` as Matrix Market files (for the
//! SciPy peer run, `benches/peers/fe_peers.py`): `cargo run --release --example fe_export -- 5 5 67 DIR`.

use flexspace::fe::{lattice_model, LATTICE_SECTION};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dims: Vec<usize> = args[..3]
        .iter()
        .map(|a| a.parse().expect("nx ny nz"))
        .collect();
    let dir = std::path::PathBuf::from(args.get(3).map_or("/tmp", String::as_str));
    let a = lattice_model(dims[0], dims[1], dims[2], 1.0, LATTICE_SECTION)
        .assemble()
        .expect("assembly");
    for (name, mat) in [("K", &a.k), ("M", &a.m)] {
        let path = dir.join(format!("lattice_{name}.mtx"));
        std::fs::write(&path, flexspace::io::matrix_market_text(mat.as_ref())).expect("write");
        println!("wrote {}", path.display());
    }
}
