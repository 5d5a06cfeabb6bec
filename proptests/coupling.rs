//! Coupling coefficients against identities: rigid translations give the first moment of mass
//! (zero about the centre of mass); rigid rotations give H = −(½ tr(I) 𝟙 − I)[a]× / √J_a from the
//! inertia tensor; trace L⁽ᵐⁿ⁾ = δₘₙ for mass-normalised modes; every coefficient transforms as
//! a tensor under a rotation of the body axes; linearity in the mode shapes; the products
//! against the report's point-by-point sums (eqs 6.12–6.13).

use faer::Mat;
use flexspace::coupling::{
    first_moment_coefficients, modal_coupling_coefficients, rigid_body_modes, ring, CouplingError,
    MassPoints, ModeShapes,
};
use proptest::prelude::*;

use crate::common::{cases, gaussian};

fn cloud(k: usize, seed: u64) -> MassPoints {
    let g = gaussian(k, 4, seed);
    let coords = (0..k)
        .map(|i| [g[(i, 0)] * 3.0, g[(i, 1)], g[(i, 2)] * 0.5])
        .collect();
    let masses = (0..k).map(|i| 0.1 + g[(i, 3)].abs()).collect();
    MassPoints::new(coords, masses).unwrap()
}

fn cross_matrix(a: [f64; 3]) -> [[f64; 3]; 3] {
    [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]
}

fn rotation(seed: u64) -> [[f64; 3]; 3] {
    let q = gaussian(3, 3, seed).qr().compute_Q();
    let mut r = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            r[a][b] = q[(a, b)];
        }
    }
    r
}

fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn transpose(a: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut t = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            t[i][j] = a[j][i];
        }
    }
    t
}

fn close(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3], tol: f64) -> bool {
    (0..3).all(|i| (0..3).all(|j| (a[i][j] - b[i][j]).abs() <= tol))
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn rigid_modes_identities(k in 3usize..40, seed in any::<u64>()) {
        let p = cloud(k, seed);
        let c = p.center();
        let centred = MassPoints::new(
            p.coords.iter().map(|x| [x[0] - c[0], x[1] - c[1], x[2] - c[2]]).collect(),
            p.masses.clone(),
        ).unwrap();
        let rm = rigid_body_modes(&centred).unwrap();
        let h = first_moment_coefficients(&centred, &rm.shapes).unwrap();
        let l = modal_coupling_coefficients(&centred, &rm.shapes).unwrap();
        let scale = p.total() * 10.0;
        // translations: first moment about the centre of mass = 0
        for n in 0..3 {
            prop_assert!(close(&h[n], &[[0.0; 3]; 3], 1e-12 * scale), "{:?}", h[n]);
        }
        // rotations: H = −(½ tr(I) 𝟙 − I)[a]× / √J_a
        let it = centred.inertia();
        let tr = it[0][0] + it[1][1] + it[2][2];
        let s = {
            let mut s = [[0.0; 3]; 3];
            for i in 0..3 { for j in 0..3 { s[i][j] = if i == j { 0.5 * tr } else { 0.0 } - it[i][j]; } }
            s
        };
        for j in 0..3 {
            let a = [rm.axes[0][j], rm.axes[1][j], rm.axes[2][j]];
            let mut want = mul(&s, &cross_matrix(a));
            for row in want.iter_mut() { for v in row.iter_mut() { *v = -*v / rm.moments[j].sqrt(); } }
            prop_assert!(close(&h[3 + j], &want, 1e-10 * scale), "rotation {j}: {:?} vs {:?}", h[3 + j], want);
        }
        // mass-normalised: trace L^(mn) = δ_mn
        for m in 0..6 {
            for n in 0..6 {
                let t = l.pair(m, n);
                let trace = t[0][0] + t[1][1] + t[2][2];
                let want = if m == n { 1.0 } else { 0.0 };
                prop_assert!((trace - want).abs() < 1e-10, "trace L({m},{n}) = {trace}");
            }
        }
    }

    /// Rotating the body axes by Q (coordinates and shapes) maps H → QHQᵀ and L → QLQᵀ; the
    /// coefficients are linear in the shapes; products equal the point-by-point sums.
    #[test]
    fn tensor_transformation_linearity_and_sums(k in 1usize..30, nm in 1usize..6, seed in any::<u64>(), s in -3.0f64..3.0) {
        let p = cloud(k, seed);
        let phi = gaussian(3 * k, nm, seed ^ 7);
        let modes = ModeShapes::new(phi.clone(), k).unwrap();
        let h = first_moment_coefficients(&p, &modes).unwrap();
        let l = modal_coupling_coefficients(&p, &modes).unwrap();
        // point-by-point sums (eqs 6.12–6.13 as the report's loops)
        for n in 0..nm {
            for a in 0..3 { for b in 0..3 {
                let direct: f64 = (0..k).map(|i| p.coords[i][a] * phi[(3 * i + b, n)] * p.masses[i]).sum();
                prop_assert!((h[n][a][b] - direct).abs() < 1e-12 * (1.0 + direct.abs()) * k as f64);
                for m in 0..nm {
                    let dl: f64 = (0..k).map(|i| phi[(3 * i + a, m)] * phi[(3 * i + b, n)] * p.masses[i]).sum();
                    prop_assert!((l.l[a][b][(m, n)] - dl).abs() < 1e-12 * (1.0 + dl.abs()) * k as f64);
                }
            } }
        }
        // rotation
        let q = rotation(seed ^ 11);
        let rp = MassPoints::new(
            p.coords.iter().map(|x| { let mut y = [0.0; 3]; for a in 0..3 { y[a] = (0..3).map(|b| q[a][b] * x[b]).sum(); } y }).collect(),
            p.masses.clone(),
        ).unwrap();
        let rphi = Mat::<f64>::from_fn(3 * k, nm, |r, n| {
            let (i, a) = (r / 3, r % 3);
            (0..3).map(|b| q[a][b] * phi[(3 * i + b, n)]).sum()
        });
        let rmodes = ModeShapes::new(rphi, k).unwrap();
        let rh = first_moment_coefficients(&rp, &rmodes).unwrap();
        let rl = modal_coupling_coefficients(&rp, &rmodes).unwrap();
        for n in 0..nm {
            let want = mul(&mul(&q, &h[n]), &transpose(&q));
            prop_assert!(close(&rh[n], &want, 1e-10 * (1.0 + k as f64)));
            for m in 0..nm {
                let want = mul(&mul(&q, &l.pair(m, n)), &transpose(&q));
                prop_assert!(close(&rl.pair(m, n), &want, 1e-10 * (1.0 + k as f64)));
            }
        }
        // linearity: H(s φ) = s H(φ), L(s φ) = s² L(φ)
        let sphi = Mat::<f64>::from_fn(3 * k, nm, |r, n| s * phi[(r, n)]);
        let sm = ModeShapes::new(sphi, k).unwrap();
        let sh = first_moment_coefficients(&p, &sm).unwrap();
        let sl = modal_coupling_coefficients(&p, &sm).unwrap();
        for n in 0..nm {
            let mut want = h[n];
            for row in want.iter_mut() { for v in row.iter_mut() { *v *= s; } }
            prop_assert!(close(&sh[n], &want, 1e-11 * (1.0 + k as f64)));
            let mut wl = l.pair(n, n);
            for row in wl.iter_mut() { for v in row.iter_mut() { *v *= s * s; } }
            prop_assert!(close(&sl.pair(n, n), &wl, 1e-10 * (1.0 + k as f64)));
        }
    }
}

#[test]
fn rings_and_bad_input() {
    let r = ring(2.0, 1.5, 24, 0.0);
    assert_eq!(r.len(), 24);
    assert!((r[6][0]).abs() < 1e-15 && (r[6][1] - 2.0).abs() < 1e-15 && r[6][2] == 1.5); // 90°
    assert!(matches!(
        MassPoints::new(vec![], vec![]),
        Err(CouplingError::Empty)
    ));
    assert!(matches!(
        MassPoints::new(vec![[0.0; 3]], vec![0.0]),
        Err(CouplingError::BadMass { index: 0, .. })
    ));
    assert!(matches!(
        MassPoints::new(vec![[f64::NAN, 0.0, 0.0]], vec![1.0]),
        Err(CouplingError::NonFinite { .. })
    ));
    assert!(matches!(
        MassPoints::new(vec![[0.0; 3]], vec![1.0, 2.0]),
        Err(CouplingError::Shape { .. })
    ));
    // collinear points: no rotation mode about the line
    let line = MassPoints::new(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        vec![1.0; 3],
    )
    .unwrap();
    assert!(matches!(
        rigid_body_modes(&line),
        Err(CouplingError::Degenerate { .. })
    ));
    let p = MassPoints::new(r, vec![1.0; 24]).unwrap();
    assert!(matches!(
        ModeShapes::new(Mat::zeros(10, 2), 24),
        Err(CouplingError::Shape { .. })
    ));
    let mut bad = Mat::<f64>::zeros(72, 1);
    bad[(5, 0)] = f64::INFINITY;
    assert!(matches!(
        ModeShapes::new(bad, 24),
        Err(CouplingError::NonFinite { index: 5, .. })
    ));
    let ok = ModeShapes::new(Mat::zeros(72, 2), 24).unwrap();
    let other = MassPoints::new(vec![[0.0; 3], [1.0, 1.0, 0.0]], vec![1.0; 2]).unwrap();
    assert!(matches!(
        first_moment_coefficients(&other, &ok),
        Err(CouplingError::Shape { .. })
    ));
    assert!(first_moment_coefficients(&p, &ok).is_ok());
}

mod terms {
    use flexspace::coupling::terms::*;
    use flexspace::coupling::{
        first_moment_coefficients, modal_coupling_coefficients, rigid_body_modes, MassPoints,
        ModeShapes,
    };
    use proptest::prelude::*;

    use crate::common::{cases, gaussian};

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    fn add(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
        [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
    }
    fn mv(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
        [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
    }
    fn v3(g: &faer::Mat<f64>, r: usize) -> [f64; 3] {
        [g[(r, 0)], g[(r + 1, 0)], g[(r + 2, 0)]]
    }

    proptest! {
        #![proptest_config(cases(48))]

        /// Each component form (eqs 6.6–6.11, corrected where the module doc says) equals the
        /// vector integral of eqs 6.3/6.5 summed point by point.
        #[test]
        fn component_forms_equal_the_vector_integrals(k in 3usize..25, seed in any::<u64>()) {
            let g = gaussian(k, 4, seed);
            let pts: Vec<[f64; 3]> = (0..k).map(|i| [2.0 * g[(i, 0)], g[(i, 1)], 0.7 * g[(i, 2)]]).collect();
            let ms: Vec<f64> = (0..k).map(|i| 0.2 + g[(i, 3)].abs()).collect();
            // principal axes through the centre of mass (eqs 6.6 and 6.8 assume them)
            let p0 = MassPoints::new(pts, ms.clone()).unwrap();
            let rm = rigid_body_modes(&p0).unwrap();
            let c = p0.center();
            let coords: Vec<[f64; 3]> = p0.coords.iter().map(|x| {
                let r = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
                [0, 1, 2].map(|j| (0..3).map(|a| rm.axes[a][j] * r[a]).sum::<f64>())
            }).collect();
            let p = MassPoints::new(coords.clone(), ms.clone()).unwrap();
            let phi = gaussian(3 * k, 2, seed ^ 3);
            let modes = ModeShapes::new(phi.clone(), k).unwrap();
            let h = first_moment_coefficients(&p, &modes).unwrap();
            let l = modal_coupling_coefficients(&p, &modes).unwrap();
            let r = gaussian(14, 1, seed ^ 5);
            let w = [r[(0, 0)], r[(1, 0)], r[(2, 0)]];
            let dw = [r[(3, 0)], r[(4, 0)], r[(5, 0)]];
            let (a, da, dda) = (r[(6, 0)], r[(7, 0)], r[(8, 0)]);
            let m0 = gaussian(3, 3, seed ^ 9);
            let mut mm = [[0.0; 3]; 3];
            for i in 0..3 { for j in 0..3 { mm[i][j] = m0[(i, j)] + m0[(j, i)]; } }
            let scale = 1.0 + ms.iter().sum::<f64>() * 20.0;
            let tol = 1e-11 * scale;
            // direct sums
            let (mut q, mut gv, mut rr, mut gr) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
            let (mut pn, mut pmn, mut gn, mut gmn) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..k {
                let (xi, mi) = (coords[i], ms[i]);
                let f0 = v3(&phi.as_ref().col(0).to_owned().as_mat().to_owned(), 3 * i);
                let f1 = v3(&phi.as_ref().col(1).to_owned().as_mat().to_owned(), 3 * i);
                let t = add(add(add(
                    [0.0; 3], cross(xi, f0), dda),
                    cross(xi, cross(w, f0)), 2.0 * da),
                    add(add(cross(xi, cross(dw, f0)), cross(f0, cross(dw, xi)), 1.0),
                        add(cross(xi, cross(w, cross(w, f0))), cross(f0, cross(w, cross(w, xi))), 1.0), 1.0), a);
                q = add(q, t, mi);
                gv = add(gv, add(cross(xi, mv(&mm, f0)), cross(f0, mv(&mm, xi)), 1.0), a * mi);
                rr = add(rr, add(cross(xi, cross(dw, xi)), cross(xi, cross(w, cross(w, xi))), 1.0), mi);
                gr = add(gr, cross(xi, mv(&mm, xi)), mi);
                pn += mi * (dot(f0, cross(dw, xi)) + dot(f0, cross(w, cross(w, xi))));
                // mode m = 1 into the equation of mode n = 0
                pmn += mi * (2.0 * da * dot(f0, cross(w, f1)) + a * dot(f0, cross(dw, f1)) + a * dot(f0, cross(w, cross(w, f1))));
                gn += mi * dot(f0, mv(&mm, xi));
                gmn += mi * a * dot(f0, mv(&mm, f1));
            }
            let j = rm.moments;
            let close3 = |x: [f64; 3], y: [f64; 3]| (0..3).all(|i| (x[i] - y[i]).abs() <= tol);
            prop_assert!(close3(q_vector(&h[0], a, da, dda, w, dw), q), "Q: {:?} vs {:?}", q_vector(&h[0], a, da, dda, w, dw), q);
            prop_assert!(close3(g_vector(&h[0], a, &mm), gv));
            prop_assert!(close3(r_vector(j, w, dw), rr), "R: {:?} vs {:?}", r_vector(j, w, dw), rr);
            prop_assert!(close3(g_r(j, &mm), gr), "G_R: {:?} vs {:?}", g_r(j, &mm), gr);
            prop_assert!((phi_n(&h[0], w, dw) - pn).abs() <= tol);
            // L^(mn) with m = 1, n = 0: L_αβ = Σ φ_m,α φ_n,β m
            prop_assert!((phi_mn(&l.pair(1, 0), a, da, w, dw) - pmn).abs() <= tol, "{} vs {pmn}", phi_mn(&l.pair(1, 0), a, da, w, dw));
            prop_assert!((g_n(&h[0], &mm) - gn).abs() <= tol);
            prop_assert!((g_mn(&l.pair(1, 0), a, &mm) - gmn).abs() <= tol);
        }
    }
}
