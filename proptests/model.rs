//! Second-order and modal models against their defining equations.

use flexspace::model::*;
use flexspace::structure::Pattern;
use proptest::prelude::*;

use crate::common::*;

fn full(n: usize, m: usize, seed: u64) -> faer::Mat<f64> {
    fill(
        &Pattern::from_entries(n, m, (0..n).flat_map(|i| (0..m).map(move |j| (i, j)))).unwrap(),
        seed,
    )
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn state_space_satisfies_the_second_order_equation(n in 0usize..7, p in 0usize..4, seed in any::<u64>()) {
        // M = L Lᵀ + n I is symmetric positive definite.
        let l = full(n, n, seed);
        let m = faer::Mat::<f64>::from_fn(n, n, |i, j| (0..n).map(|k| l[(i, k)] * l[(j, k)]).sum::<f64>() + if i == j { n as f64 } else { 0.0 });
        let d = full(n, n, seed ^ 1);
        let k = full(n, n, seed ^ 2);
        let bp = full(n, p, seed ^ 3);
        let s = second_order_to_state_space(m.as_ref(), d.as_ref(), k.as_ref(), bp.as_ref()).unwrap();
        // M · (lower blocks of Ā, B̄) reproduces −K, −D and B_p.
        let tol = 1e-10 * (1.0 + n as f64).powi(2);
        for i in 0..n {
            prop_assert_eq!(s.a[(i, n + i)], 1.0);
            for j in 0..n {
                let mk: f64 = (0..n).map(|r| m[(i, r)] * s.a[(n + r, j)]).sum();
                let md: f64 = (0..n).map(|r| m[(i, r)] * s.a[(n + r, n + j)]).sum();
                prop_assert!((mk + k[(i, j)]).abs() <= tol * 10.0);
                prop_assert!((md + d[(i, j)]).abs() <= tol * 10.0);
                prop_assert_eq!(s.a[(i, j)], 0.0);
            }
            for j in 0..p {
                let mb: f64 = (0..n).map(|r| m[(i, r)] * s.b[(n + r, j)]).sum();
                prop_assert!((mb - bp[(i, j)]).abs() <= tol * 10.0);
                prop_assert_eq!(s.b[(i, j)], 0.0);
            }
        }
    }
}

#[test]
fn singular_or_indefinite_mass_is_an_error() {
    let z = faer::Mat::<f64>::zeros(2, 2);
    let b = faer::Mat::<f64>::zeros(2, 1);
    let singular = faer::mat![[1.0, 1.0], [1.0, 1.0]];
    assert!(matches!(
        second_order_to_state_space(singular.as_ref(), z.as_ref(), z.as_ref(), b.as_ref()),
        Err(ModelError::MassNotPositiveDefinite { .. })
    ));
    let unsym = faer::mat![[2.0, 1.0], [0.0, 2.0]];
    assert!(matches!(
        second_order_to_state_space(unsym.as_ref(), z.as_ref(), z.as_ref(), b.as_ref()),
        Err(ModelError::MassNotPositiveDefinite { .. })
    ));
    let i = faer::mat![[1.0, 0.0], [0.0, 1.0]];
    let b3 = faer::Mat::<f64>::zeros(3, 1);
    assert!(matches!(
        second_order_to_state_space(i.as_ref(), z.as_ref(), z.as_ref(), b3.as_ref()),
        Err(ModelError::Shape { .. })
    ));
    let nan = faer::mat![[1.0, 0.0], [0.0, f64::NAN]];
    assert!(matches!(
        second_order_to_state_space(i.as_ref(), z.as_ref(), nan.as_ref(), b.as_ref()),
        Err(ModelError::Linalg(_))
    ));
}

#[test]
fn modal_state_space_matches_eq_5_4() {
    let phi = faer::mat![[1.0, 0.0], [0.5, 2.0]];
    let s = modal_state_space(&[2.0, 4.0], &[0.0, 3.0], phi.as_ref()).unwrap();
    assert_eq!(s.a[(2, 0)], 0.0); // rigid-body mode
    assert_eq!(s.a[(3, 1)], -9.0);
    assert_eq!(s.a[(0, 2)], 1.0);
    assert_eq!(s.b[(2, 0)], 0.5);
    assert_eq!(s.b[(3, 1)], 0.5);
    assert!(matches!(
        modal_state_space(&[0.0, 1.0], &[0.0, 1.0], phi.as_ref()),
        Err(ModelError::BadMode { mode: 0, .. })
    ));
    assert!(matches!(
        modal_state_space(&[1.0, 1.0], &[0.0, -1.0], phi.as_ref()),
        Err(ModelError::BadMode { mode: 1, .. })
    ));
}

mod fe_modal_data {
    use faer::Mat;
    use flexspace::model::ModalData;
    use flexspace::model::{modal_state_space, GridDof, ModelError};
    use proptest::prelude::*;

    use crate::common::{cases, gaussian};

    fn data(k: usize, nm: usize, seed: u64) -> ModalData {
        let grids: Vec<u32> = (0..k as u32).map(|i| 1101 + 6 * i).collect();
        let phi = gaussian(6 * k, nm, seed);
        let w: Vec<f64> = (0..nm)
            .map(|i| if i < 2 { 0.0 } else { i as f64 })
            .collect();
        let m: Vec<f64> = (0..nm).map(|i| 1.0 + i as f64).collect();
        ModalData::new(grids, phi, w, m).unwrap()
    }

    proptest! {
        #![proptest_config(cases(48))]

        /// φᵀB_c by (grid, dof) addressing equals the product with the explicit influence
        /// matrix, and the state pair equals eqs 5.3–5.4 built from it.
        #[test]
        fn addressing_equals_the_product(k in 1usize..12, nm in 1usize..8, seed in any::<u64>(), picks in proptest::collection::vec((0usize..64, 1u8..=6), 1..6)) {
            let d = data(k, nm, seed);
            let acts: Vec<GridDof> = picks.iter().map(|&(p, dof)| GridDof::new(d.grids()[p % k], dof).unwrap()).collect();
            let bc = d.influence(&acts).unwrap();
            let direct = d.modal_input(&acts).unwrap();
            let product = d.modal_input_general(bc.as_ref()).unwrap();
            prop_assert_eq!((direct.nrows(), direct.ncols()), (nm, acts.len()));
            for n in 0..nm {
                for j in 0..acts.len() {
                    prop_assert_eq!(direct[(n, j)], product[(n, j)]);
                    prop_assert_eq!(direct[(n, j)], d.phi(n, acts[j]).unwrap());
                }
            }
            let sp = d.state_pair(&acts).unwrap();
            let want = modal_state_space(&d.modal_masses, &d.frequencies, direct.as_ref()).unwrap();
            prop_assert!(sp.a == want.a && sp.b == want.b);
        }
    }

    #[test]
    fn bad_addresses_and_data_are_typed_errors() {
        let d = data(3, 2, 1);
        let at = |g: u32, dof: u8| GridDof::new(g, dof).unwrap();
        assert!(matches!(d.row(at(9999, 1)), Err(ModelError::Shape { .. })));
        assert!(d
            .row(at(9999, 1))
            .unwrap_err()
            .to_string()
            .contains("grid 9999"));
        assert!(GridDof::new(1101, 7)
            .unwrap_err()
            .to_string()
            .contains("1101:7"));
        assert!(matches!(
            GridDof::new(1101, 0),
            Err(ModelError::BadGridDof { .. })
        ));
        assert!(matches!(
            "1101:R4".parse::<GridDof>(),
            Err(ModelError::BadGridDof { .. })
        ));
        assert_eq!("1101:r3".parse::<GridDof>().unwrap(), at(1101, 6));
        assert_eq!(at(128, 2).to_string(), "128:2");
        assert!(matches!(
            d.phi(5, at(1101, 1)),
            Err(ModelError::BadMode { .. })
        ));
        assert_eq!(d.row(at(1107, 2)).unwrap(), 7);
        assert!(matches!(
            ModalData::new(vec![1, 1], Mat::zeros(12, 1), vec![0.0], vec![1.0]),
            Err(ModelError::Shape { .. })
        ));
        assert!(matches!(
            ModalData::new(vec![1], Mat::zeros(5, 1), vec![0.0], vec![1.0]),
            Err(ModelError::Shape { .. })
        ));
        assert!(matches!(
            ModalData::new(vec![1], Mat::zeros(6, 1), vec![0.0], vec![0.0]),
            Err(ModelError::BadMode { .. })
        ));
        let mut nan = Mat::<f64>::zeros(6, 1);
        nan[(3, 0)] = f64::NAN;
        assert!(matches!(
            ModalData::new(vec![1], nan, vec![0.0], vec![1.0]),
            Err(ModelError::Linalg(_))
        ));
        assert!(matches!(
            d.modal_input_general(Mat::zeros(5, 1).as_ref()),
            Err(ModelError::Shape { .. })
        ));
    }
}

/// Grid coordinates from the report's DCS (a ring of 24 points at 15°, the 122 m hoop) attached
/// to modal data and looked up by grid id; wrong counts and NaN are errors naming the grid.
#[test]
fn modal_data_coordinates_by_grid_id() {
    use flexspace::model::geometry::ring;
    use flexspace::model::ModalData;
    let grids: Vec<u32> = (1101..1125).collect();
    let d = ModalData::new(
        grids.clone(),
        faer::Mat::<f64>::zeros(6 * 24, 1),
        vec![0.0],
        vec![1.0],
    )
    .unwrap();
    assert!(d.coordinate(1101).unwrap().is_none());
    let pts = ring(61.0, 0.0, 24, 0.0);
    let d = d.with_coordinates(pts.clone()).unwrap();
    let c = d.coordinate(1107).unwrap().unwrap(); // 6 x 15 deg = 90 deg
    assert!(c[0].abs() < 1e-13 && (c[1] - 61.0).abs() < 1e-13);
    for (p, q) in pts.iter().zip(d.coordinates().unwrap()) {
        assert!(((p[0] * p[0] + p[1] * p[1]).sqrt() - 61.0).abs() < 1e-12);
        assert_eq!(p, q);
    }
    assert!(d.coordinate(99).is_err());
    let d2 = ModalData::new(
        grids,
        faer::Mat::<f64>::zeros(6 * 24, 1),
        vec![0.0],
        vec![1.0],
    )
    .unwrap();
    assert!(d2.clone().with_coordinates(pts[..23].to_vec()).is_err());
    let mut bad = pts.clone();
    bad[5][2] = f64::NAN;
    let e = d2.with_coordinates(bad).unwrap_err().to_string();
    assert!(e.contains("grid 1106"), "{e}");
}
