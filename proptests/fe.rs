//! Finite elements and their modes: the free-free beam against the βL roots of the beam module
//! (at the element's theoretical rate, measured), the cantilever against its closed form,
//! mass-orthonormality and Rayleigh quotients, invariance under rigid motions of the mesh,
//! monotone convergence under refinement, and the sparse block shift-invert solver against the
//! dense oracle (with singular lumped mass matrices).

use faer::Mat;
use flexspace::fe::eigen::{dense_modes, lowest_modes, ModeOptions};
use flexspace::fe::*;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::cases;

/// A slender steel-like tube: bending far below torsion and axial modes.
fn tube() -> Section {
    Section {
        e: 7.0e10,
        g: 2.6e10,
        area: 1e-3,
        iy: 1e-6,
        iz: 1e-6,
        j: 2e-6,
        density: 2700.0,
    }
}

fn dense(a: &faer::sparse::SparseColMat<usize, f64>) -> Mat<f64> {
    let mut d = Mat::<f64>::zeros(a.nrows(), a.ncols());
    let rows = a.as_ref().symbolic().row_idx();
    let vals = a.as_ref().val();
    for j in 0..a.ncols() {
        for p in a.as_ref().col_range(j) {
            d[(rows[p], j)] += vals[p];
        }
    }
    d
}

/// The lowest bending frequency (rad/s) of a free-free line model of `n` elements, and ω₁
/// exact: (β₁L)² √(EI/(ρA L⁴)).
fn free_free_first_bending(n: usize, kind: MassKind) -> (f64, f64) {
    let s = tube();
    let l = 10.0;
    let mut model = line_model([0.0; 3], [l, 0.0, 0.0], n, s, [0.0, 1.0, 0.0], 1);
    model.mass_kind = kind;
    let a = model.assemble().unwrap();
    let modes = lowest_modes(&a.k, &a.m, 8, &ModeOptions::default()).unwrap();
    // 6 rigid modes, then the first bending pair (iy = iz)
    for w in &modes.frequencies[..6] {
        assert!(*w < 1e-3, "rigid frequency {w}");
    }
    let b1 = flexspace::beam::free_free_root(1).unwrap();
    let exact = b1 * b1 * (s.e * s.iz / (s.density * s.area * l.powi(4))).sqrt();
    (modes.frequencies[6], exact)
}

#[test]
fn free_free_beam_converges_at_the_element_rate() {
    let mut last = (f64::NAN, f64::NAN);
    let mut rates = Vec::new();
    for (n, kind) in [4usize, 8, 16, 32]
        .iter()
        .flat_map(|&n| [(n, MassKind::Consistent), (n, MassKind::Lumped)])
    {
        let (w, exact) = free_free_first_bending(n, kind);
        let err = ((w - exact) / exact).abs();
        let prev = if kind == MassKind::Consistent {
            &mut last.0
        } else {
            &mut last.1
        };
        if prev.is_finite() {
            rates.push((kind, n, (*prev / err).log2()));
        }
        *prev = err;
        if kind == MassKind::Consistent {
            // consistent mass: Rayleigh–Ritz, from above
            assert!(w >= exact * (1.0 - 1e-12), "n {n}: {w} below {exact}");
        }
    }
    eprintln!("free-free beam, first bending: observed rates {rates:?}");
    for (kind, n, r) in &rates {
        let want = if *kind == MassKind::Consistent {
            4.0
        } else {
            2.0
        };
        assert!(
            (r - want).abs() < 0.3,
            "{kind:?} n {n}: observed rate {r}, theory {want}"
        );
    }
    let (w, exact) = free_free_first_bending(32, MassKind::Consistent);
    assert!(((w - exact) / exact).abs() < 1e-6);
}

#[test]
fn cantilever_against_the_closed_form() {
    let s = tube();
    let l = 4.0;
    let mut model = line_model([0.0; 3], [0.0, 0.0, l], 40, s, [1.0, 0.0, 0.0], 100);
    for d in 0..6 {
        model.supports.push((0, d));
    }
    let a = model.assemble().unwrap();
    let modes = lowest_modes(&a.k, &a.m, 2, &ModeOptions::default()).unwrap();
    let b1 = 1.875_104_068_711_961_2_f64;
    let exact = b1 * b1 * (s.e * s.iy / (s.density * s.area * l.powi(4))).sqrt();
    for w in &modes.frequencies {
        assert!(((w - exact) / exact).abs() < 1e-7, "{w} vs {exact}");
    }
}

/// A random 3-D frame: a random tree over `n` nodes plus a few extra members, random sections,
/// point masses, and `bars` bars.
fn random_frame(n: usize, extra: usize, bars: usize, seed: u64, kind: MassKind) -> FeModel {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let nodes: Vec<[f64; 3]> = (0..n)
        .map(|_| {
            [
                rng.random_range(-5.0..5.0),
                rng.random_range(-5.0..5.0),
                rng.random_range(-5.0..5.0),
            ]
        })
        .collect();
    let sections: Vec<Section> = (0..3)
        .map(|_| Section {
            e: 10f64.powf(rng.random_range(9.0..11.5)),
            g: 10f64.powf(rng.random_range(9.0..11.0)),
            area: 10f64.powf(rng.random_range(-4.0..-2.0)),
            iy: 10f64.powf(rng.random_range(-8.0..-5.0)),
            iz: 10f64.powf(rng.random_range(-8.0..-5.0)),
            j: 10f64.powf(rng.random_range(-8.0..-5.0)),
            density: rng.random_range(1000.0..8000.0),
        })
        .collect();
    let mut frames = Vec::new();
    let orient = |rng: &mut ChaCha8Rng| {
        [
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ]
    };
    for i in 1..n {
        let j = rng.random_range(0..i);
        frames.push(Frame {
            nodes: [j, i],
            section: rng.random_range(0..3),
            orientation: orient(&mut rng),
        });
    }
    for _ in 0..extra {
        let (i, j) = (rng.random_range(0..n), rng.random_range(0..n));
        if i != j {
            frames.push(Frame {
                nodes: [i, j],
                section: rng.random_range(0..3),
                orientation: orient(&mut rng),
            });
        }
    }
    let mut bar_list = Vec::new();
    for _ in 0..bars {
        let (i, j) = (rng.random_range(0..n), rng.random_range(0..n));
        if i != j {
            bar_list.push(Bar {
                nodes: [i, j],
                ea: 10f64.powf(rng.random_range(5.0..8.0)),
                mass_per_length: rng.random_range(0.0..2.0),
            });
        }
    }
    let point_masses = (0..n / 3)
        .map(|_| PointMass {
            node: rng.random_range(0..n),
            mass: rng.random_range(0.0..50.0),
            inertia: [0.0, rng.random_range(0.0..5.0), 0.0],
        })
        .collect();
    FeModel {
        ids: (1..=n as u32).collect(),
        nodes,
        sections,
        frames,
        bars: bar_list,
        point_masses,
        supports: Vec::new(),
        mass_kind: kind,
    }
}

fn rotation(seed: u64) -> [[f64; 3]; 3] {
    let q = crate::common::gaussian(3, 3, seed).qr().compute_Q();
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = q[(i, j)];
        }
    }
    r
}

fn apply(r: &[[f64; 3]; 3], x: [f64; 3], t: [f64; 3]) -> [f64; 3] {
    let mut y = t;
    for i in 0..3 {
        for j in 0..3 {
            y[i] += r[i][j] * x[j];
        }
    }
    y
}

proptest! {
    #![proptest_config(cases(24))]

    /// The sparse solver against the dense oracle, consistent and lumped (singular M), and the
    /// defining identities φᵀMφ = I, φᵀKφ = diag(λ).
    #[test]
    fn block_solver_agrees_with_the_dense_oracle(n in 4usize..14, extra in 0usize..4, bars in 0usize..4, seed in any::<u64>(), lumped in any::<bool>()) {
        let kind = if lumped { MassKind::Lumped } else { MassKind::Consistent };
        let model = random_frame(n, extra, bars, seed, kind);
        let a = model.assemble().unwrap();
        let (kd, md) = (dense(&a.k), dense(&a.m));
        let (lam, phi) = dense_modes(kd.as_ref(), md.as_ref()).unwrap();
        let count = 10.min(lam.len());
        let mut o = ModeOptions::default();
        o.dense_below = 0;
        let s = lowest_modes(&a.k, &a.m, count, &o).unwrap();
        prop_assert_eq!(s.method, "block shift-invert");
        let scale = lam[lam.len() - 1].abs().max(1.0);
        for i in 0..count {
            // relative to λ, down to the dense oracle's own floor (ε λ_max, with margin)
            prop_assert!((s.eigenvalues[i] - lam[i]).abs() <= 1e-7 * lam[i].abs() + 1e-12 * scale,
                "mode {}: {} vs {}", i, s.eigenvalues[i], lam[i]);
        }
        // identities on the dense oracle's modes
        let ptmp = phi.transpose() * &md * &phi;
        let ptkp = phi.transpose() * &kd * &phi;
        // to 1e-8 for the wanted modes; the highest modes (tiny torsional inertias of lumped
        // elements) carry the rounding of the M^{-1/2} scaling: n ε cond(M) on the part of M
        // the oracle keeps (eigenvalues above n ε ‖M‖, as dense_modes splits them), with a
        // margin of 64, and never below 1e-6
        let mev = md.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        let mmax = mev.iter().fold(0.0_f64, |a, &b| a.max(b));
        let kept = mev.len() as f64 * f64::EPSILON * mmax;
        let mmin = mev.iter().filter(|&&v| v > kept).fold(f64::INFINITY, |a, &b| a.min(b));
        let high = (64.0 * lam.len() as f64 * f64::EPSILON * mmax / mmin).max(1e-6);
        for i in 0..lam.len() {
            for j in 0..lam.len() {
                let t = if i < count && j < count { 1e-8 } else { high };
                let id = if i == j { 1.0 } else { 0.0 };
                prop_assert!((ptmp[(i, j)] - id).abs() < t, "M-orthonormality {} {}: {}", i, j, ptmp[(i, j)]);
                let d = if i == j { lam[i] } else { 0.0 };
                prop_assert!((ptkp[(i, j)] - d).abs() < t * scale, "K-diagonal {} {}", i, j);
            }
        }
        // the sparse solver's shapes are M-orthonormal too, and its Rayleigh quotients are its λ
        let sm = s.shapes.transpose() * &md * &s.shapes;
        let sk = s.shapes.transpose() * &kd * &s.shapes;
        for i in 0..count {
            prop_assert!((sm[(i, i)] - 1.0).abs() < 1e-8);
            prop_assert!((sk[(i, i)] / sm[(i, i)] - s.eigenvalues[i]).abs() <= 1e-8 * scale);
        }
        // a free structure: six rigid-body modes (the tree connects every node) ...
        for i in 0..6 {
            prop_assert!(lam[i].abs() <= 1e-8 * scale, "rigid {}: {}", i, lam[i]);
        }
        // ... because every rigid motion is in the null space of K: translations t and small
        // rotations r (u = t + r × x at each node, rotations r)
        let nn = model.nodes.len();
        let mut rig = Mat::<f64>::zeros(a.dofs.len(), 6);
        for (row, &g) in a.dofs.iter().enumerate() {
            let (node, d) = (g / 6, g % 6);
            let x = model.nodes[node];
            for c in 0..6 {
                rig[(row, c)] = if c < 3 {
                    if d == c { 1.0 } else { 0.0 }
                } else {
                    let r = c - 3;
                    if d >= 3 {
                        if d - 3 == r { 1.0 } else { 0.0 }
                    } else {
                        // (e_r × x)_d
                        let e = [(r == 0) as u8 as f64, (r == 1) as u8 as f64, (r == 2) as u8 as f64];
                        let cr = [e[1] * x[2] - e[2] * x[1], e[2] * x[0] - e[0] * x[2], e[0] * x[1] - e[1] * x[0]];
                        cr[d]
                    }
                };
            }
        }
        let kr = &kd * &rig;
        let knorm = (0..kd.nrows()).map(|i| (0..kd.ncols()).map(|j| kd[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max);
        let _ = nn;
        for i in 0..kr.nrows() {
            for c in 0..6 {
                prop_assert!(kr[(i, c)].abs() <= 1e-11 * knorm * 10.0, "K R ({}, {}) = {}", i, c, kr[(i, c)]);
            }
        }
    }

    /// Frequencies do not depend on where the mesh is or how it is turned.
    #[test]
    fn frequencies_are_invariant_under_rigid_motions(n in 3usize..10, seed in any::<u64>()) {
        let model = random_frame(n, 2, 1, seed, MassKind::Consistent);
        let r = rotation(seed ^ 77);
        let t = [3.0, -7.5, 120.0];
        let mut moved = model.clone();
        for x in &mut moved.nodes {
            *x = apply(&r, *x, t);
        }
        for f in &mut moved.frames {
            f.orientation = apply(&r, f.orientation, [0.0; 3]);
        }
        // point-mass inertias are about the global axes: keep them isotropic for the test
        for p in &mut moved.point_masses {
            p.inertia = [0.0; 3];
        }
        let mut base = model.clone();
        for p in &mut base.point_masses {
            p.inertia = [0.0; 3];
        }
        let a = base.assemble().unwrap();
        let b = moved.assemble().unwrap();
        let (la, _) = dense_modes(dense(&a.k).as_ref(), dense(&a.m).as_ref()).unwrap();
        let (lb, _) = dense_modes(dense(&b.k).as_ref(), dense(&b.m).as_ref()).unwrap();
        prop_assert_eq!(la.len(), lb.len());
        let scale = la[la.len() - 1].abs();
        for (x, y) in la.iter().zip(&lb) {
            // the dense oracle scales by M^{-1/2}, whose torsional-inertia entries are 10⁻⁶ of
            // the translational ones: rounding of order ε·cond(M) ≈ 10⁻⁹ relative in the largest
            prop_assert!((x - y).abs() <= 1e-12 * scale.max(1.0) + 1e-7 * x.abs(), "{} vs {}", x, y);
        }
    }
}

/// Refinement by bisection nests the consistent-mass spaces, so the lowest frequency never
/// rises (and stays above the exact value).
#[test]
fn refinement_never_raises_the_lowest_frequency() {
    let mut prev = f64::INFINITY;
    for n in [1usize, 2, 4, 8, 16, 32, 64] {
        let mut model = line_model([0.0; 3], [0.0, 6.0, 0.0], n, tube(), [0.0, 0.0, 1.0], 1);
        for d in 0..6 {
            model.supports.push((0, d));
        }
        let a = model.assemble().unwrap();
        let w = lowest_modes(&a.k, &a.m, 1, &ModeOptions::default())
            .unwrap()
            .frequencies[0];
        assert!(w <= prev * (1.0 + 1e-12), "n {n}: {w} > {prev}");
        prev = w;
    }
}

#[test]
fn bad_models_are_errors() {
    // a Krylov basis beyond its limit is refused before it is allocated
    let lat = flexspace::fe::lattice_model(4, 4, 200, 1.0, flexspace::fe::LATTICE_SECTION);
    let a = lat.assemble().unwrap();
    let n = a.dofs.len();
    assert!(n * n > flexspace::fe::eigen::MAX_BASIS_VALUES);
    let mut o = flexspace::fe::eigen::ModeOptions::default();
    o.max_dim = Some(n);
    let e = flexspace::fe::eigen::lowest_modes(&a.k, &a.m, 10, &o).unwrap_err();
    assert!(e.to_string().contains("Krylov basis"), "{e}");
    let s = tube();
    let good = line_model([0.0; 3], [1.0, 0.0, 0.0], 2, s, [0.0, 1.0, 0.0], 1);
    let mut m = good.clone();
    m.frames[0].orientation = [2.0, 0.0, 0.0];
    assert!(m.assemble().unwrap_err().to_string().contains("parallel"));
    let mut m = good.clone();
    m.nodes[1] = m.nodes[0];
    assert!(m.assemble().unwrap_err().to_string().contains("coincide"));
    let mut m = good.clone();
    m.sections[0].e = f64::NAN;
    assert!(m.assemble().unwrap_err().to_string().contains("E = NaN"));
    let mut m = good.clone();
    m.ids[2] = 1;
    assert!(m.assemble().unwrap_err().to_string().contains("node id 1"));
    let mut m = good.clone();
    m.frames[1].nodes = [1, 9];
    assert!(m.assemble().is_err());
    let mut m = good.clone();
    m.supports.push((0, 6));
    assert!(m.assemble().is_err());
    let mut m = good.clone();
    m.sections[0].density = 0.0;
    assert!(matches!(m.assemble(), Err(FeError::Empty)));
    let a = good.assemble().unwrap();
    assert!(lowest_modes(&a.k, &a.m, 0, &ModeOptions::default()).is_err());
    assert!(lowest_modes(&a.k, &a.m, 1000, &ModeOptions::default()).is_err());
    let mut o = ModeOptions::default();
    o.shift = Some(1e12); // above eigenvalues: K − σM indefinite
    o.dense_below = 0;
    assert!(matches!(
        lowest_modes(&a.k, &a.m, 2, &o),
        Err(FeError::NotPositiveDefinite { .. })
    ));
    // a bar-only node's rotations are inactive and reported, not a singular factorisation
    let mut m = good.clone();
    m.ids.push(4);
    m.nodes.push([0.5, 1.0, 0.0]);
    m.bars.push(Bar {
        nodes: [3, 0],
        ea: 1e6,
        mass_per_length: 1.0,
    });
    m.bars.push(Bar {
        nodes: [3, 2],
        ea: 1e6,
        mass_per_length: 1.0,
    });
    let a = m.assemble().unwrap();
    assert_eq!(a.inactive, vec![21, 22, 23]);
}

// ---------------------------------------------------------------------------------------------
// The Hoop/Column-like model (src/fe/hoop_column.rs)

use flexspace::hoop_column::{
    classify_modes, hoop_column_model, hoop_column_modes, GroupKind, HoopColumnSpec,
};

fn point_mass_diag(m: &FeModel) -> Vec<f64> {
    let mut d = vec![0.0; 6 * m.nodes.len()];
    for p in &m.point_masses {
        for x in 0..3 {
            d[6 * p.node + x] += p.mass;
            d[6 * p.node + 3 + x] += p.inertia[x];
        }
    }
    d
}

/// Table 6.1's total on the model, six rigid modes, mass-orthonormal shapes (the canonical rigid
/// basis included) and every computed pair an eigenpair of the assembled K, M.
#[test]
fn hoop_column_masses_rigid_modes_and_orthonormality() {
    let r = hoop_column_modes(&HoopColumnSpec::default(), 20).unwrap();
    let total: f64 = r.hc.model.point_masses.iter().map(|p| p.mass).sum();
    let lb = total / flexspace::data::LB_TO_KG;
    assert!((lb - 9803.0).abs() < 1e-9, "{lb}");
    assert_eq!(
        r.classes.iter().filter(|c| c.label == "rigid body").count(),
        6
    );
    assert!(r.classes[6..].iter().all(|c| c.label != "rigid body"));
    assert!(r.rigid_span_error < 1e-6);
    let d = point_mass_diag(&r.hc.model);
    let nm = r.frequencies.len();
    for i in 0..nm {
        for j in 0..nm {
            let g: f64 = (0..d.len())
                .map(|k| d[k] * r.shapes[(k, i)] * r.shapes[(k, j)])
                .sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((g - want).abs() < 1e-8, "phi_{i}^T M phi_{j} = {g}");
        }
    }
    // K phi = omega^2 M phi on the assembled matrices, rigid modes (omega = 0) included
    let a = r.hc.model.assemble().unwrap();
    let kd = dense(&a.k);
    let md = dense(&a.m);
    let knorm = (0..kd.ncols())
        .map(|j| (0..kd.nrows()).map(|i| kd[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    for c in 0..nm {
        let phi = Mat::<f64>::from_fn(a.dofs.len(), 1, |i, _| r.shapes[(a.dofs[i], c)]);
        let res = &kd * &phi - &md * &phi * r.frequencies[c].powi(2);
        let rn = res.norm_l2() / (knorm * phi.norm_l2());
        assert!(rn < 1e-9, "mode {c}: relative residual {rn:e}");
    }
}

proptest! {
    #![proptest_config(cases(8))]
    /// Scaling every stiffness (E, G, EA) by α scales every frequency by √α exactly and leaves
    /// the names unchanged, for perturbed geometries (ring radii, mast length) too: nothing in
    /// the solver or the classifier may depend on the units.
    #[test]
    fn hoop_column_frequencies_scale_with_stiffness(
        log_alpha in -3.0_f64..3.0,
        ring_scale in 0.9_f64..1.05,
        top in 45.0_f64..70.0,
    ) {
        let alpha = 10f64.powf(log_alpha);
        let mut s = HoopColumnSpec::default();
        for r in s.ring_radii.iter_mut() {
            *r *= ring_scale;
        }
        s.mast_top_z = top;
        let base = hoop_column_modes(&s, 16).unwrap();
        let mut t = s.clone();
        for sec in [&mut t.mast, &mut t.hoop, &mut t.feed_mast, &mut t.arm, &mut t.spoke] {
            sec.e *= alpha;
            sec.g *= alpha;
        }
        t.hoop_cable_ea *= alpha;
        t.cord_ea *= alpha;
        t.tie_ea *= alpha;
        let scaled = hoop_column_modes(&t, 16).unwrap();
        for k in 6..16 {
            let want = base.frequencies[k] * alpha.sqrt();
            let got = scaled.frequencies[k];
            prop_assert!(((got - want) / want).abs() < 1e-7, "mode {}: {} vs {}", k, got, want);
            prop_assert_eq!(&base.classes[k].label, &scaled.classes[k].label);
        }
    }
}

/// The classifier on displacement fields whose names are known: a rigid motion, the hoop alone
/// turning about z, the mast alone bent in the x–z plane, one ring alone deformed.
#[test]
fn hoop_column_classifier_on_known_fields() {
    let hc = hoop_column_model(&HoopColumnSpec::default()).unwrap();
    let n = hc.model.nodes.len();
    let group = |k: GroupKind| hc.groups.iter().find(|g| g.kind == k).unwrap();
    let mut fields = Mat::<f64>::zeros(6 * n, 4);
    // 0: rigid rotation of everything about x through the origin, plus a y translation
    for i in 0..n {
        let p = hc.model.nodes[i];
        fields[(6 * i + 1, 0)] = 0.3 - p[2];
        fields[(6 * i + 2, 0)] = p[1];
    }
    // 1: the hoop alone turning about z
    for &i in &group(GroupKind::Hoop).nodes {
        let p = hc.model.nodes[i];
        fields[(6 * i, 1)] = -p[1];
        fields[(6 * i + 1, 1)] = p[0];
    }
    // 2: the mast alone bent in x (one half sine: no sign change)
    let (z0, z1) = (
        hc.model.nodes[hc.mast[0]][2],
        hc.model.nodes[*hc.mast.last().unwrap()][2],
    );
    for &i in &hc.mast {
        let z = hc.model.nodes[i][2];
        fields[(6 * i, 2)] = (std::f64::consts::PI * (z - z0) / (z1 - z0)).sin();
    }
    // the solar panels translate with the mast nodes that carry them (99 and 127)
    let id = |g: u32| hc.model.ids.iter().position(|&x| x == g).unwrap();
    for (panel, carrier) in [(100, 99), (101, 99), (135, 127)] {
        fields[(6 * id(panel), 2)] = fields[(6 * id(carrier), 2)];
    }
    // 3: one ring alone ovalised (harmonic 2, radial)
    let ring = group(GroupKind::Surface);
    for &i in &ring.nodes {
        let p = hc.model.nodes[i];
        let th = p[1].atan2(p[0]);
        let r = (2.0 * th).cos();
        fields[(6 * i, 3)] = r * th.cos();
        fields[(6 * i + 1, 3)] = r * th.sin();
    }
    let c = classify_modes(&hc, &fields, &[0.0, 1.0, 2.0, 3.0]).unwrap();
    assert_eq!(c[0].label, "rigid body", "{:?}", c[0]);
    assert_eq!(c[1].label, "yaw / first torsion", "{:?}", c[1]);
    assert_eq!(c[1].dominant_group, "hoop");
    assert!(c[1].torsion > 0.999999);
    assert_eq!(c[2].label, "first bending about y", "{:?}", c[2]);
    assert_eq!(c[2].mast_nodes, 0);
    assert!(c[2].xz_plane > 0.999999);
    assert_eq!(
        c[3].label,
        format!("deformation ({})", ring.name),
        "{:?}",
        c[3]
    );
    assert!(c[3].deformation > 0.999999);
    // shape checks
    assert!(classify_modes(&hc, &Mat::zeros(6 * n - 1, 1), &[1.0]).is_err());
}

/// Bad specifications: a typed error naming the field.
#[test]
fn hoop_column_rejects_bad_specs() {
    let mut s = HoopColumnSpec::default();
    s.ring_radii[2] = 40.0;
    let e = hoop_column_model(&s).unwrap_err().to_string();
    assert!(e.contains("ring_radii[2]"), "{e}");
    let s = HoopColumnSpec {
        mast_top_z: -50.0,
        ..Default::default()
    };
    assert!(hoop_column_model(&s)
        .unwrap_err()
        .to_string()
        .contains("mast_top_z"));
    let s = HoopColumnSpec {
        cord_ea: f64::NAN,
        ..Default::default()
    };
    assert!(hoop_column_model(&s)
        .unwrap_err()
        .to_string()
        .contains("cord_ea"));
    let mut s = HoopColumnSpec::default();
    s.mast.iy = 0.0;
    assert!(hoop_column_model(&s).is_err());
    assert!(hoop_column_modes(&HoopColumnSpec::default(), 5).is_err());
}

/// `a` with its dof renumbered by `perm` (new index of old `i` is `perm[i]`), each column's
/// entries stored in decreasing row order (unsorted, as faer allows).
fn permuted_unsorted(
    a: &faer::sparse::SparseColMat<usize, f64>,
    perm: &[usize],
) -> faer::sparse::SparseColMat<usize, f64> {
    let n = a.ncols();
    let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    let rows = a.as_ref().symbolic().row_idx();
    let vals = a.as_ref().val();
    for j in 0..n {
        for p in a.as_ref().col_range(j) {
            cols[perm[j]].push((perm[rows[p]], vals[p]));
        }
    }
    let (mut ptr, mut idx, mut val) = (vec![0usize], Vec::new(), Vec::new());
    for c in &mut cols {
        c.sort_by_key(|x| std::cmp::Reverse(x.0));
        for &(r, v) in c.iter() {
            idx.push(r);
            val.push(v);
        }
        ptr.push(idx.len());
    }
    let sym = faer::sparse::SymbolicSparseColMat::new_unsorted_checked(n, n, ptr, None, idx);
    faer::sparse::SparseColMat::new(sym, val)
}

proptest! {
    #![proptest_config(cases(16))]

    /// The same model renumbered, with unsorted columns, on one or two threads: the same
    /// eigenvalues as the dense oracle of the original numbering, and residuals recomputed here
    /// from the renumbered K and M.
    #[test]
    fn block_solver_on_renumbered_unsorted_input(n in 4usize..12, extra in 0usize..3, seed in any::<u64>(), lumped in any::<bool>(), two in any::<bool>()) {
        let kind = if lumped { MassKind::Lumped } else { MassKind::Consistent };
        let model = random_frame(n, extra, 1, seed, kind);
        let a = model.assemble().unwrap();
        let (lam, _) = dense_modes(dense(&a.k).as_ref(), dense(&a.m).as_ref()).unwrap();
        let nd = a.k.nrows();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37);
        let mut perm: Vec<usize> = (0..nd).collect();
        for i in (1..nd).rev() {
            perm.swap(i, rng.random_range(0..=i));
        }
        let (k, m) = (permuted_unsorted(&a.k, &perm), permuted_unsorted(&a.m, &perm));
        let count = 8.min(lam.len());
        let mut o = ModeOptions::default();
        o.dense_below = 0;
        o.threads = flexspace::Threads::new(if two { 2 } else { 1 });
        let s = lowest_modes(&k, &m, count, &o).unwrap();
        let scale = lam[lam.len() - 1].abs().max(1.0);
        let (kd, md) = (dense(&k), dense(&m));
        for i in 0..count {
            prop_assert!((s.eigenvalues[i] - lam[i]).abs() <= 1e-7 * lam[i].abs() + 1e-12 * scale,
                "mode {}: {} vs {}", i, s.eigenvalues[i], lam[i]);
            let phi = s.shapes.col(i);
            let r = &kd * phi - (&md * phi) * faer::Scale(s.eigenvalues[i]);
            let bound = 1e-8 * (s.eigenvalues[i].abs() * (&md * phi).norm_l2() + scale * phi.norm_l2());
            prop_assert!(r.norm_l2() <= bound, "mode {}: residual {:e} > {:e}", i, r.norm_l2(), bound);
        }
    }
}

/// K or M stored with one triangle only, or with (i, j) ≠ (j, i): a typed error naming the
/// entry, before anything is factored.
#[test]
fn unsymmetric_matrices_are_errors() {
    let model = random_frame(6, 1, 1, 7, MassKind::Consistent);
    let a = model.assemble().unwrap();
    let n = a.k.nrows();
    let mut o = ModeOptions::default();
    o.dense_below = 0;
    let lower = |x: &faer::sparse::SparseColMat<usize, f64>| {
        let rows = x.as_ref().symbolic().row_idx();
        let vals = x.as_ref().val();
        let t: Vec<faer::sparse::Triplet<usize, usize, f64>> = (0..n)
            .flat_map(|j| x.as_ref().col_range(j).map(move |p| (j, p)))
            .filter(|&(j, p)| rows[p] >= j)
            .map(|(j, p)| faer::sparse::Triplet::new(rows[p], j, vals[p]))
            .collect();
        faer::sparse::SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    };
    for dense_below in [0, usize::MAX] {
        o.dense_below = dense_below;
        let e = lowest_modes(&lower(&a.k), &a.m, 4, &o).unwrap_err();
        assert!(
            matches!(e, FeError::Request { what: "K", .. })
                && e.to_string().contains("not symmetric"),
            "{e}"
        );
        let e = lowest_modes(&a.k, &lower(&a.m), 4, &o).unwrap_err();
        assert!(matches!(e, FeError::Request { what: "M", .. }), "{e}");
        // one off-diagonal entry changed on one side only
        let mut k2 = a.k.clone();
        let (rows, j) = (k2.as_ref().symbolic().row_idx().to_vec(), 3usize);
        let p = k2.as_ref().col_range(j).find(|&p| rows[p] != j).unwrap();
        k2.val_mut()[p] *= 1.0 + 1e-6;
        let e = lowest_modes(&k2, &a.m, 4, &o).unwrap_err();
        assert!(
            e.to_string().contains(&format!("({}, {j})", rows[p])),
            "{e}"
        );
    }
}
