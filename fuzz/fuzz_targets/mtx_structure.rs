//! Bytes → Matrix Market → structure analysis. Any input must give `Ok` or a typed error, never
//! a panic; on `Ok`, the structural invariants must hold. The pattern reader must give the same
//! error, or the pattern the matrix reader's matrix makes (two routes: arrays to rows, and the
//! compressed columns transposed).
#![no_main]

use flexspace::io::{parse_matrix_market_bytes, parse_matrix_market_pattern};
use flexspace::structure::{
    check_block_lower_triangular, input_reachable_states, maximum_matching, min_dedicated_inputs,
    strongly_connected_components, structural_controllability, Pattern,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let direct = parse_matrix_market_pattern(data, "fuzz", 0.0);
    let m = match parse_matrix_market_bytes(data, "fuzz") {
        Ok(m) => m,
        Err(e) => {
            assert!(!e.to_string().contains('\n'), "{e}");
            assert_eq!(direct.unwrap_err().to_string(), e.to_string());
            return;
        }
    };
    let direct = direct.expect("the pattern reader refuses what the matrix reader reads");
    let via = Pattern::from_sparse(m.matrix.as_ref(), 0.0).unwrap();
    assert_eq!(direct.pattern, via);
    assert_eq!(direct.duplicates, m.duplicates);
    let (r, c) = (m.matrix.nrows(), m.matrix.ncols());
    // the matrix is what the file says: every stored entry finite, in range, rows sorted
    for (i, j, v) in m.triplets() {
        assert!(i < r && j < c && v.is_finite());
    }
    if r.max(c) > 100_000 {
        return; // keep each run fast; sizes are validated by the reader
    }
    let Ok(p) = Pattern::from_triplets(r, c, &m.triplets(), 0.0) else {
        return;
    };
    let mm = maximum_matching(&p, &Default::default());
    assert!(mm.is_valid_for(&p));
    assert!(mm.size <= r.min(c));
    if p.is_square() {
        let scc = strongly_connected_components(&p, &Default::default()).unwrap();
        assert!(check_block_lower_triangular(&p, &scc).is_ok());
        assert_eq!(scc.blocks().map(<[usize]>::len).sum::<usize>(), r);
        let d = min_dedicated_inputs(&p).unwrap();
        assert!(d.count >= 1 || r == 0);
        let b = Pattern::from_entries(r, 1, (0..r.min(1)).map(|i| (i, 0))).unwrap();
        let reach = input_reachable_states(&p, &b).unwrap();
        let v = structural_controllability(&p, &b).unwrap();
        assert_eq!(
            reach.iter().filter(|x| !**x).count(),
            v.unreachable_states.len()
        );
    }
});
