//! Arbitrary small patterns: term rank ≤ min(rows, cols), a valid maximum matching with a tight
//! König witness, a valid block order (the same partition from the plain and the core-first
//! search), reachability consistent with Lin's verdict.
#![no_main]

use arbitrary::Arbitrary;
use flexspace::structure::{
    check_block_lower_triangular, dilation_witness, input_reachable_states, maximum_matching,
    min_dedicated_inputs, min_driver_inputs, strongly_connected_components, SccOptions,
    structural_controllability, Pattern, SccMethod,
};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    nrows: u8,
    ncols: u8,
    entries: Vec<(u8, u8)>,
    inputs: Vec<(u8, u8)>,
}

fuzz_target!(|inp: Input| {
    let (r, c) = (inp.nrows as usize % 64, inp.ncols as usize % 64);
    let e = inp.entries.iter().map(|&(i, j)| (i as usize, j as usize));
    let Ok(p) = Pattern::from_entries(r, c, e) else {
        return;
    };
    let m = maximum_matching(&p, &Default::default());
    assert!(m.is_valid_for(&p));
    assert!(m.size <= r.min(c));
    if let Some(d) = dilation_witness(&p, &m) {
        assert_eq!(d.rows.len() - d.cols.len(), r - m.size);
    } else {
        assert_eq!(m.size, r);
    }
    assert_eq!(p.transpose().transpose(), p);
    if r == c {
        let scc = strongly_connected_components(&p, &Default::default()).unwrap();
        assert!(check_block_lower_triangular(&p, &scc).is_ok());
        // the core-first search: the same partition, in a valid order of its own
        let core = strongly_connected_components(&p, &SccOptions::default().with_method(SccMethod::CoreFirst)).unwrap();
        assert!(check_block_lower_triangular(&p, &core).is_ok());
        let sorted = |s: &flexspace::structure::Scc| {
            let mut b = s.to_vecs();
            b.sort();
            b
        };
        assert_eq!(sorted(&scc), sorted(&core));
        let b_entries = inp
            .inputs
            .iter()
            .map(|&(i, k)| (i as usize % r.max(1), k as usize % 4));
        if let Ok(b) = Pattern::from_entries(r, 4, b_entries) {
            let reach = input_reachable_states(&p, &b).unwrap();
            let v = structural_controllability(&p, &b).unwrap();
            assert_eq!(
                v.controllable,
                reach.iter().all(|&x| x) && v.term_rank_ab == r
            );
        }
        let ded = min_dedicated_inputs(&p).unwrap();
        let drv = min_driver_inputs(&p).unwrap();
        assert!(drv.count <= ded.count);
        let bset = Pattern::from_entries(
            r,
            ded.states.len(),
            ded.states.iter().enumerate().map(|(k, &s)| (s, k)),
        )
        .unwrap();
        assert!(structural_controllability(&p, &bset).unwrap().controllable || r == 0);
    }
});
