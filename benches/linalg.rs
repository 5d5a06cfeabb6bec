//! Characteristic polynomials by the three routes, n = 10 … 200 (Leverrier is O(n⁴), the
//! others O(n³): the growth shows in the report), and the controllability tests, n = 50 … 400:
//! the bare staircase (the figure to set beside SLICOT AB01ND, see
//! `benches/peers/control_peers.py`), the full verdict (arbiter + modal check), Kalman, and PBH
//! (O(n⁴), to n = 200); Sylvester and Lyapunov equations, n = 10 … 200; CARE; DARE; pole placement,
//! modal decoupling and spillover.
//!
//! `cargo bench --bench linalg`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexspace::linalg::{charpoly, CharpolyMethod};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn charpolys(c: &mut Criterion) {
    let mut g = c.benchmark_group("charpoly");
    g.sample_size(10);
    for n in [10usize, 25, 50, 100, 200] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let a = faer::Mat::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        for (name, m) in [
            ("leverrier", CharpolyMethod::Leverrier),
            ("hessenberg", CharpolyMethod::Hessenberg),
            ("eig", CharpolyMethod::Eig),
        ] {
            g.bench_with_input(BenchmarkId::new(name, n), &a, |b, a| {
                b.iter(|| charpoly(a.as_ref(), &m.into()).unwrap())
            });
        }
    }
    g.finish();
}

fn gaussian(r: usize, c: usize, seed: u64) -> faer::Mat<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    faer::Mat::<f64>::from_fn(r, c, |_, _| {
        let u: f64 = rng.random::<f64>().max(1e-300);
        let v: f64 = rng.random();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    })
}

fn controllability_tests(c: &mut Criterion) {
    use flexspace::control::{controllability, kalman_rank, pbh, ControllabilityOptions};
    let mut g = c.benchmark_group("controllability");
    g.sample_size(10);
    let bare = ControllabilityOptions::staircase_only();
    let full = ControllabilityOptions::default();
    for n in [50usize, 100, 200, 400] {
        // the peers' timing family: standard normal A, single input
        let a = gaussian(n, n, 3000 + n as u64);
        let b = gaussian(n, 1, 3001 + n as u64);
        g.bench_with_input(BenchmarkId::new("staircase", n), &n, |bch, _| {
            bch.iter(|| controllability(a.as_ref(), b.as_ref(), &bare).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("verdict", n), &n, |bch, _| {
            bch.iter(|| controllability(a.as_ref(), b.as_ref(), &full).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("kalman", n), &n, |bch, _| {
            bch.iter(|| kalman_rank(a.as_ref(), b.as_ref()).unwrap())
        });
        if n <= 200 {
            g.bench_with_input(BenchmarkId::new("pbh", n), &n, |bch, _| {
                bch.iter(|| pbh(a.as_ref(), b.as_ref()).unwrap())
            });
        }
        // five inputs
        let b5 = gaussian(n, 5, 4000 + n as u64);
        g.bench_with_input(BenchmarkId::new("staircase_m5", n), &n, |bch, _| {
            bch.iter(|| controllability(a.as_ref(), b5.as_ref(), &bare).unwrap())
        });
    }
    g.finish();
}

fn matrix_equations(c: &mut Criterion) {
    use flexspace::linalg::{
        lyapunov, real_schur, sylvester, sylvester_with, SchurOptions, SylvesterMethod,
        SylvesterOptions,
    };
    let bs = SylvesterOptions::with_method(SylvesterMethod::BartelsStewart);
    let mut g = c.benchmark_group("matrix_equations");
    g.sample_size(10);
    for n in [10usize, 50, 100, 200] {
        // stable A (Lyapunov), A and B shifted apart (Sylvester)
        let gm = gaussian(n, n, 5000 + n as u64);
        let nrm = gm.norm_l2();
        let a = faer::Mat::<f64>::from_fn(n, n, |i, j| gm[(i, j)] - if i == j { nrm } else { 0.0 });
        let q = faer::Mat::<f64>::identity(n, n);
        let b = gaussian(n, n, 6000 + n as u64);
        let cm = gaussian(n, n, 7000 + n as u64);
        g.bench_with_input(BenchmarkId::new("lyapunov", n), &n, |bch, _| {
            bch.iter(|| lyapunov(a.as_ref(), q.as_ref()).unwrap())
        });
        // B with a mixed spectrum: Bartels–Stewart (named, so the automatic route's sign
        // steps are not timed); then A and the stable A as B: the sign route from n = 64
        g.bench_with_input(BenchmarkId::new("sylvester", n), &n, |bch, _| {
            bch.iter(|| sylvester_with(a.as_ref(), b.as_ref(), cm.as_ref(), &bs).unwrap())
        });
        let bst = a.transpose().to_owned();
        g.bench_with_input(BenchmarkId::new("sylvester_sign", n), &n, |bch, _| {
            bch.iter(|| sylvester(a.as_ref(), bst.as_ref(), cm.as_ref()).unwrap())
        });
        // the real Schur form (U and T) of the Gaussian B
        g.bench_with_input(BenchmarkId::new("real_schur", n), &n, |bch, _| {
            bch.iter(|| real_schur(b.as_ref(), &SchurOptions::default()).unwrap())
        });
    }
    g.finish();
}

/// CARE by the sign function (with Newton refinement) and by Newton–Kleinman from a computed
/// gain, as the CLI runs them: random A (about half its eigenvalues unstable), m = n/10 inputs,
/// Q = I, R = I, n = 50 … 400 (Newton–Kleinman to 200: seconds a solve beyond); and the
/// CAREX 4.3 spring–mass–dashpot chain with l = 30 masses (n = 60, 2 inputs).
fn riccati(c: &mut Criterion) {
    use flexspace::control::{care, CareOptions};
    let mut g = c.benchmark_group("care");
    g.sample_size(10);
    for n in [50usize, 100, 200, 400] {
        let a = gaussian(n, n, 8000 + n as u64);
        let m = (n / 10).max(1);
        let b = gaussian(n, m, 9000 + n as u64);
        let q = faer::Mat::<f64>::identity(n, n);
        let r = faer::Mat::<f64>::identity(m, m);
        g.bench_with_input(BenchmarkId::new("sign", n), &n, |bch, _| {
            bch.iter(|| {
                care(
                    a.as_ref(),
                    b.as_ref(),
                    q.as_ref(),
                    r.as_ref(),
                    None,
                    &CareOptions::default(),
                )
                .unwrap()
            })
        });
        if n <= 200 {
            g.bench_with_input(BenchmarkId::new("newton_kleinman", n), &n, |bch, _| {
                bch.iter(|| {
                    care(
                        a.as_ref(),
                        b.as_ref(),
                        q.as_ref(),
                        r.as_ref(),
                        None,
                        &CareOptions::newton_kleinman(None),
                    )
                    .unwrap()
                })
            });
        }
    }
    // CAREX 4.3: mu = 4, kappa = 1, delta = 4
    let (a, b) = flexspace::control::carex::spring_mass_dashpot_chain(30, 4.0, 1.0, 4.0).unwrap();
    let n = a.nrows();
    let q = faer::Mat::<f64>::identity(n, n);
    let r = faer::Mat::<f64>::identity(2, 2);
    g.bench_function("sign_carex_4_3_l30", |bch| {
        bch.iter(|| {
            care(
                a.as_ref(),
                b.as_ref(),
                q.as_ref(),
                r.as_ref(),
                None,
                &CareOptions::default(),
            )
            .unwrap()
        })
    });
    g.finish();
}

/// The discrete Riccati equation by structured doubling + Newton–Hewer refinement on the
/// inputs of `benches/peers/dare_peers.py` (seeded standard normal A scaled to spectral radius
/// about 1, m = n/10 inputs, Q = I, R = I), n = 50 … 400; and DAREX 4.1 with n = 100.
fn discrete_riccati(c: &mut Criterion) {
    use flexspace::control::{dare, DareOptions};
    let mut g = c.benchmark_group("dare");
    g.sample_size(10);
    for n in [50usize, 100, 200, 400] {
        let a0 = gaussian(n, n, 8000 + n as u64);
        let a = faer::Mat::from_fn(n, n, |i, j| a0[(i, j)] / (n as f64).sqrt());
        let m = (n / 10).max(1);
        let b = gaussian(n, m, 9000 + n as u64);
        let q = faer::Mat::<f64>::identity(n, n);
        let r = faer::Mat::<f64>::identity(m, m);
        g.bench_with_input(BenchmarkId::new("sda", n), &n, |bch, _| {
            bch.iter(|| {
                dare(
                    a.as_ref(),
                    b.as_ref(),
                    q.as_ref(),
                    r.as_ref(),
                    None,
                    &DareOptions::default(),
                )
                .unwrap()
            })
        });
    }
    let ex = flexspace::control::darex::example_4_1(100, 1.0).unwrap();
    g.bench_function("sda_darex_4_1_n100", |bch| {
        bch.iter(|| {
            dare(
                ex.a.as_ref(),
                ex.b.as_ref(),
                ex.q.as_ref(),
                ex.r.as_ref(),
                None,
                &DareOptions::default(),
            )
            .unwrap()
        })
    });
    g.finish();
}

/// Pole placement, n = 10 … 200 with m = max(n/10, 2) (the inputs of
/// `benches/peers/place_peers.py`: A's spectrum mirrored into the left half plane): KNV
/// (O(n³ r) subspaces + O(n³) sweeps), and Ackermann for one input to n = 20 (O(n³); beyond,
/// its answers fail the acceptance test); modal decoupling and spillover on a 50-mode model.
fn placement(c: &mut Criterion) {
    use faer::c64;
    use flexspace::control::{place, PlaceMethod, PlaceOptions};
    let mut g = c.benchmark_group("place");
    g.sample_size(10);
    let mirrored = |a: &faer::Mat<f64>| -> Vec<c64> {
        flexspace::linalg::dense_eigenvalues(a.as_ref())
            .unwrap()
            .into_iter()
            .map(|z| c64::new(-z.re.abs() - 0.5, z.im))
            .collect()
    };
    for n in [10usize, 20, 50, 100, 200] {
        let a = gaussian(n, n, 3000 + n as u64);
        let m = (n / 10).max(2);
        let b = gaussian(n, m, 4000 + n as u64);
        let poles = mirrored(&a);
        g.bench_with_input(BenchmarkId::new("knv", n), &n, |bch, _| {
            bch.iter(|| place(a.as_ref(), b.as_ref(), &poles, &PlaceOptions::default()).unwrap())
        });
        if n <= 20 {
            let b1 = gaussian(n, 1, 5000 + n as u64);
            g.bench_with_input(BenchmarkId::new("knv_single_input", n), &n, |bch, _| {
                bch.iter(|| place(a.as_ref(), b1.as_ref(), &poles, &PlaceOptions::default()))
            });
            g.bench_with_input(BenchmarkId::new("ackermann", n), &n, |bch, _| {
                bch.iter(|| {
                    place(
                        a.as_ref(),
                        b1.as_ref(),
                        &poles,
                        &PlaceOptions::default().with_method(PlaceMethod::Ackermann),
                    )
                })
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("modal_control");
    g.sample_size(10);
    {
        use flexspace::control::{modal_decoupling, spillover, ModalModel, ModeTarget};
        let n = 50;
        let h = gaussian(n, n, 1);
        let mut mm = h.transpose() * &h;
        let kk0 = gaussian(n, n, 2);
        let kk = kk0.transpose() * &kk0;
        for i in 0..n {
            mm[(i, i)] += n as f64;
        }
        let e = gaussian(n, 10, 3);
        let targets = vec![ModeTarget::damping(0.1); 10];
        g.bench_function("modal_decoupling_n50_r10", |bch| {
            bch.iter(|| modal_decoupling(mm.as_ref(), kk.as_ref(), e.as_ref(), &targets).unwrap())
        });
        let w: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let z = vec![0.005; n];
        let bm = gaussian(n, 5, 4);
        let cm = gaussian(12, n, 5);
        let k = gaussian(5, 20, 6);
        let model = ModalModel {
            frequencies: &w,
            damping: &z,
            modal_input: bm.as_ref(),
            modal_output: cm.as_ref(),
        };
        g.bench_function("spillover_50_modes_r10", |bch| {
            bch.iter(|| spillover(&model, 10, k.as_ref()).unwrap())
        });
    }
    g.finish();
}

/// Balanced truncation to order 10 of a stable random model (spectrum about −1.5, m = p = 2),
/// n = 50 … 200: two Lyapunov solves, the square roots, the SVD and the projection.
fn model_reduction(c: &mut Criterion) {
    use flexspace::control::{balanced_reduction, ReductionOptions};
    let mut g = c.benchmark_group("model_reduction");
    g.sample_size(10);
    for n in [50usize, 100, 200] {
        let gm = gaussian(n, n, 10_000 + n as u64);
        let s = 1.0 / (n as f64).sqrt();
        let a =
            faer::Mat::<f64>::from_fn(n, n, |i, j| s * gm[(i, j)] - if i == j { 1.5 } else { 0.0 });
        let b = gaussian(n, 2, 11_000 + n as u64);
        let cm = gaussian(2, n, 12_000 + n as u64);
        let d = faer::Mat::<f64>::zeros(2, 2);
        let mut opts = ReductionOptions::default();
        opts.order = Some(10);
        g.bench_with_input(BenchmarkId::new("balanced_truncation", n), &n, |bch, _| {
            bch.iter(|| {
                balanced_reduction(a.as_ref(), b.as_ref(), cm.as_ref(), d.as_ref(), &opts).unwrap()
            })
        });
    }
    g.finish();
}

/// The seeded stable model of the norm benches (m = p = 2): as `benches/peers/norm_peers.py`.
fn norm_model(n: usize) -> [faer::Mat<f64>; 4] {
    let gm = gaussian(n, n, 20_000 + n as u64);
    let s = 1.0 / (n as f64).sqrt();
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| s * gm[(i, j)] - if i == j { 1.5 } else { 0.0 });
    [
        a,
        gaussian(n, 2, 21_000 + n as u64),
        gaussian(2, n, 22_000 + n as u64),
        faer::Mat::<f64>::zeros(2, 2),
    ]
}

fn system_norms(c: &mut Criterion) {
    use flexspace::control::{frequency_response, hinf_norm, HinfOptions};
    let mut g = c.benchmark_group("system_norms");
    g.sample_size(10);
    for n in [50usize, 100, 200] {
        let [a, b, cm, d] = norm_model(n);
        g.bench_with_input(BenchmarkId::new("hinf_norm", n), &n, |bch, _| {
            bch.iter(|| {
                hinf_norm(
                    a.as_ref(),
                    b.as_ref(),
                    cm.as_ref(),
                    d.as_ref(),
                    &HinfOptions::default(),
                )
                .unwrap()
            })
        });
        let omegas: Vec<f64> = (0..100)
            .map(|k| 10f64.powf(-2.0 + 4.0 * k as f64 / 99.0))
            .collect();
        g.bench_with_input(
            BenchmarkId::new("frequency_response_100", n),
            &n,
            |bch, _| {
                bch.iter(|| {
                    frequency_response(a.as_ref(), b.as_ref(), cm.as_ref(), d.as_ref(), &omegas)
                        .unwrap()
                })
            },
        );
    }
    // a modal model of 500 modes (the scale of a large antenna's FE model) on 200 frequencies
    let modes = 500;
    let w: Vec<f64> = (0..modes).map(|i| 0.1 * 1.01f64.powi(i as i32)).collect();
    let z = vec![0.005; modes];
    let (bm, cm) = (gaussian(modes, 2, 23_000), gaussian(2, modes, 24_000));
    let model = flexspace::control::ModalModel {
        frequencies: &w,
        damping: &z,
        modal_input: bm.as_ref(),
        modal_output: cm.as_ref(),
    };
    let omegas: Vec<f64> = (0..200)
        .map(|k| 10f64.powf(-2.0 + 5.0 * k as f64 / 199.0))
        .collect();
    g.bench_function("modal_frequency_response_200/500", |bch| {
        bch.iter(|| {
            flexspace::control::modal_frequency_response(
                &model,
                &omegas,
                flexspace::control::ModalSensor::Displacement,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    charpolys,
    controllability_tests,
    matrix_equations,
    model_reduction,
    system_norms,
    riccati,
    discrete_riccati,
    placement
);
criterion_main!(benches);
