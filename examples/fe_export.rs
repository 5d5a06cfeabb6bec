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
        let mut coo = nalgebra_sparse::CooMatrix::<f64>::new(mat.nrows(), mat.ncols());
        let rows = mat.as_ref().symbolic().row_idx();
        for j in 0..mat.ncols() {
            for p in mat.as_ref().col_range(j) {
                coo.push(rows[p], j, mat.as_ref().val()[p]);
            }
        }
        let csr = nalgebra_sparse::CsrMatrix::from(&coo);
        let path = dir.join(format!("lattice_{name}.mtx"));
        flexspace::io::write_matrix_market(&path, &csr).expect("write");
        println!("wrote {}", path.display());
    }
}
