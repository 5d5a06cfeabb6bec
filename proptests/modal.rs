//! Decoupling and spillover against exact cases: the closed-loop eigenvalues of a decoupled
//! structure are exactly the roots of s² + 2ζωs + ω²; residual modes keep their open-loop
//! eigenvalues when nothing feeds them back; colocated rate feedback never destabilises; a
//! non-colocated sensor with the wrong sign does, and is flagged.

use faer::{c64, Mat};
use flexspace::control::CareOptions;
use flexspace::control::{
    care, damping_ratio, modal_decoupling, spillover, state_feedback_decoupling, ControlError,
    ModalModel, ModeTarget,
};
use proptest::prelude::*;

use crate::common::{cases_skipping_at_most_half, gaussian, skip};

/// A structure with `rigid` rigid-body modes: M SPD, K = M Φ diag(0…0, ω²) Φᵀ M for a random
/// M-orthonormal Φ, so the modes are known exactly.
fn structure(n: usize, rigid: usize, seed: u64) -> (Mat<f64>, Mat<f64>, Vec<f64>) {
    let g = gaussian(n, n, seed);
    let mut m = g.transpose() * &g;
    for i in 0..n {
        m[(i, i)] += n as f64;
    }
    // Φ = L⁻ᵀ Q with M = LLᵀ and Q orthogonal: ΦᵀMΦ = I
    let q = gaussian(n, n, seed ^ 5).qr().compute_Q();
    let l = m.llt(faer::Side::Lower).unwrap().L().to_owned();
    let lt = l.transpose().to_owned();
    let phi = lt.partial_piv_lu().solve(q);
    let w: Vec<f64> = (0..n)
        .map(|i| {
            if i < rigid {
                0.0
            } else {
                1.0 + 1.5 * (i - rigid) as f64
            }
        })
        .collect();
    let mphi = &m * &phi;
    let k = Mat::from_fn(n, n, |i, j| {
        (0..n)
            .map(|t| mphi[(i, t)] * w[t] * w[t] * mphi[(j, t)])
            .sum::<f64>()
    });
    let k = Mat::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
    (m, k, w)
}

use faer::linalg::solvers::Solve;

proptest! {
    #![proptest_config(cases_skipping_at_most_half(48))]

    /// At least as many actuators as retained modes: each retained mode closes at exactly the
    /// requested damping ratio and frequency; the other modes keep theirs (±iω).
    #[test]
    fn modal_decoupling_is_exact_with_enough_actuators(n in 2usize..9, rigid in 0usize..3, extra in 0usize..2, seed in any::<u64>(), z in 0.01f64..0.9) {
        let rigid = rigid.min(n - 1);
        let (m, k, w) = structure(n, rigid, seed);
        let r = (rigid + 1).min(n);
        let e = gaussian(n, r + extra, seed ^ 9);
        let targets: Vec<ModeTarget> = (0..r)
            .map(|i| if w[i] == 0.0 { ModeTarget::new(z, 0.5 + i as f64) } else { ModeTarget::damping(z / 2.0) })
            .collect();
        let d = modal_decoupling(m.as_ref(), k.as_ref(), e.as_ref(), &targets).unwrap();
        prop_assert!(d.exact);
        for i in 0..r {
            let want = targets[i].damping_ratio;
            prop_assert!((d.achieved_damping[i] - want).abs() < 1e-8, "mode {i}: {} vs {want}", d.achieved_damping[i]);
            let lam = d.achieved[i];
            let wc = targets[i].frequency.unwrap_or(w[i]);
            prop_assert!((lam.norm() - wc).abs() < 1e-8 * wc.max(1.0), "mode {i}: |λ| {} vs ω {wc}", lam.norm());
        }
        // unretained modes: open loop ±iω (undamped), found among the closed-loop eigenvalues
        for i in r..n {
            let hit = d.closed_loop_eigenvalues.iter().any(|z| z.re.abs() < 1e-8 && (z.im - w[i]).abs() < 1e-8 * w[i]);
            prop_assert!(hit, "mode {i} (ω = {}) moved: {:?}", w[i], d.closed_loop_eigenvalues);
        }
    }

    /// Eqs 1–2 with B square and invertible: D + BK_r = −2ZΩ, E + BK_p = −Ω² and the closed-loop
    /// eigenvalues are the roots of each coordinate's s² + 2ζω s + ω².
    #[test]
    fn coordinate_decoupling_with_square_b(c in 1usize..7, seed in any::<u64>()) {
        let d = gaussian(c, c, seed);
        let e = gaussian(c, c, seed ^ 1);
        let b = gaussian(c, c, seed ^ 2);
        let targets: Vec<ModeTarget> = (0..c).map(|i| ModeTarget::new(0.05 + 0.1 * i as f64, 1.0 + i as f64)).collect();
        let out = state_feedback_decoupling(d.as_ref(), e.as_ref(), b.as_ref(), &targets).unwrap();
        prop_assert!(out.exact);
        let cond = {
            let s = b.singular_values().unwrap();
            s[0] / s[c - 1]
        };
        prop_assert!(out.decoupling_residual < 1e-12 * cond * (1.0 + d.norm_l2() + e.norm_l2()) * 10.0, "{}", out.decoupling_residual);
        for t in &targets {
            let (z, w) = (t.damping_ratio, t.frequency.unwrap());
            let root = c64::new(-z * w, w * (1.0 - z * z).sqrt());
            let hit = out.closed_loop_eigenvalues.iter().any(|p| (p - root).norm() < 1e-6 * w);
            prop_assert!(hit, "root {root} missing");
        }
    }

    /// No observation spillover (the sensors do not see the residual modes): the closed loop
    /// is block triangular, the residual modes keep their open-loop eigenvalues, and the
    /// retained ones are the design's.
    #[test]
    fn residual_modes_unchanged_without_observation_spillover(r in 1usize..4, extra in 1usize..4, seed in any::<u64>()) {
        let nm = r + extra;
        let w: Vec<f64> = (0..nm).map(|i| 1.0 + 2.0 * i as f64).collect();
        let z: Vec<f64> = (0..nm).map(|i| 0.01 * i as f64).collect();
        let bm = gaussian(nm, 2, seed);
        let c_ret = gaussian(r + 1, r, seed ^ 1);
        let cm = Mat::from_fn(r + 1, nm, |i, j| if j < r { c_ret[(i, j)] } else { 0.0 });
        // an LQR design on the truncated model
        let ar = Mat::from_fn(2 * r, 2 * r, |i, j| match (i < r, j < r) {
            (true, false) if j - r == i => 1.0,
            (false, true) if i - r == j => -w[j] * w[j],
            (false, false) if i == j => -2.0 * z[j - r] * w[j - r],
            _ => 0.0,
        });
        let br = Mat::from_fn(2 * r, 2, |i, j| if i < r { 0.0 } else { bm[(i - r, j)] });
        let q = Mat::<f64>::identity(2 * r, 2 * r);
        let rr = Mat::<f64>::identity(2, 2);
        let Ok(sol) = care(ar.as_ref(), br.as_ref(), q.as_ref(), rr.as_ref(), None, &CareOptions::default()) else {
            return Err(skip("no LQR design for the truncated model"));
        };
        let model = ModalModel { frequencies: &w, damping: &z, modal_input: bm.as_ref(), modal_output: cm.as_ref() };
        let s = spillover(&model, r, sol.k.as_ref()).unwrap();
        for i in r..nm {
            let open = c64::new(-z[i] * w[i], w[i] * (1.0 - z[i] * z[i]).sqrt());
            let hit = s.closed_loop.iter().any(|p| (p.eigenvalue - open).norm() < 1e-8 * w[i]);
            prop_assert!(hit, "residual mode {i} moved");
        }
        for d in &s.design_eigenvalues {
            let hit = s.closed_loop.iter().any(|p| (p.eigenvalue - d).norm() < 1e-7 * (1.0 + d.norm()));
            prop_assert!(hit, "design eigenvalue {d:?} missing");
        }
        prop_assert!(s.unstable.is_empty());
    }

    /// Colocated sensors and actuators with rate feedback u = −G ẏ, G SPD (K = [0, G CΦᵣ]):
    /// the structure only loses energy, so no eigenvalue crosses into the right half plane,
    /// whatever the residual modes.
    #[test]
    fn colocated_rate_feedback_never_destabilises(r in 1usize..4, extra in 1usize..5, seed in any::<u64>()) {
        let nm = r + extra;
        let w: Vec<f64> = (0..nm).map(|i| 0.5 + 1.7 * i as f64).collect();
        let z = vec![0.0; nm];
        let bm = gaussian(nm, r, seed); // ΦᵀE, m = r actuators
        let cm = bm.transpose().to_owned(); // colocated: CΦ = (ΦᵀE)ᵀ
        let g0 = gaussian(r, r, seed ^ 3);
        let mut g = g0.transpose() * &g0;
        for i in 0..r {
            g[(i, i)] += 0.1;
        }
        let cr = cm.as_ref().subcols(0, r).to_owned();
        let gc = &g * &cr;
        let k = Mat::from_fn(r, 2 * r, |i, j| if j < r { 0.0 } else { gc[(i, j - r)] });
        let model = ModalModel { frequencies: &w, damping: &z, modal_input: bm.as_ref(), modal_output: cm.as_ref() };
        let Ok(s) = spillover(&model, r, k.as_ref()) else { return Err(skip("sensors rank-deficient on the retained modes")); };
        prop_assert!(s.max_real_part <= s.tolerance, "max Re {} > tol {}", s.max_real_part, s.tolerance);
        prop_assert!(s.unstable.is_empty());
    }
}

/// Two modes, one actuator, one displacement sensor: a PD controller on mode 0 reads mode 1
/// through the sensor (ρ = c₁/c₀) and feeds it back as damping `b₁k_vρ` on mode 1 — negative,
/// so unstable, when b₁ρ < 0; positive when b₁ρ > 0.
#[test]
fn observation_spillover_destabilises_with_the_wrong_sign() {
    let w = [1.0, 5.0];
    let z = [0.0, 0.0];
    let bm = faer::mat![[1.0], [1.0]];
    let k = faer::mat![[1.0, 0.4]];
    for (rho, unstable) in [(-0.5, true), (0.5, false)] {
        let cm = faer::mat![[1.0, rho]];
        let model = ModalModel {
            frequencies: &w,
            damping: &z,
            modal_input: bm.as_ref(),
            modal_output: cm.as_ref(),
        };
        let s = spillover(&model, 1, k.as_ref()).unwrap();
        assert_eq!(!s.unstable.is_empty(), unstable, "{s:?}");
        assert_eq!(s.residual_max_real_part > s.tolerance, unstable);
        // the unstable eigenvalue belongs to the residual mode 1, at about 5i
        for &i in &s.unstable {
            let p = &s.closed_loop[i];
            assert!(p.residual && p.mode == 1, "{p:?}");
            assert!((p.eigenvalue.im.abs() - 5.0).abs() < 0.3);
        }
        // the design closed loop: s² + 0.4 s + 2 (ω² + k_p)
        let d = &s.design_eigenvalues;
        assert!(d.iter().all(|e| (e.re + 0.2).abs() < 1e-12));
    }
}

/// Fewer actuators than retained modes: the modal forces are fitted in least squares, the
/// modes stay coupled, and the flag and the achieved eigenvalues say so.
#[test]
fn modal_decoupling_with_too_few_actuators_is_flagged() {
    let (m, k, _) = structure(6, 0, 3);
    let e = gaussian(6, 2, 4);
    let targets = vec![ModeTarget::damping(0.2); 4];
    let d = modal_decoupling(m.as_ref(), k.as_ref(), e.as_ref(), &targets).unwrap();
    assert!(!d.exact);
    assert_eq!(d.modal_input_rank, 2);
    assert!(d.target_errors.iter().cloned().fold(0.0, f64::max) > 1e-3);
}

/// The report's plate-like case (Chapter II §IV): 3 rigid modes and 3 elastic ones, six
/// actuators, 20 % of critical damping on the rigid and first elastic modes, 10 % on the second
/// and third: every closed-loop mode has exactly its damping ratio.
#[test]
fn plate_like_damping_ratios() {
    let (m, k, w) = structure(6, 3, 21);
    let e = gaussian(6, 6, 22);
    let targets = vec![
        ModeTarget::new(0.2, 0.5),
        ModeTarget::new(0.2, 0.5),
        ModeTarget::new(0.2, 0.5),
        ModeTarget::damping(0.2),
        ModeTarget::damping(0.1),
        ModeTarget::damping(0.1),
    ];
    let d = modal_decoupling(m.as_ref(), k.as_ref(), e.as_ref(), &targets).unwrap();
    assert!(d.exact);
    let want = [0.2, 0.2, 0.2, 0.2, 0.1, 0.1];
    for i in 0..6 {
        assert!(
            (d.achieved_damping[i] - want[i]).abs() < 1e-10,
            "{:?}",
            d.achieved_damping
        );
    }
    // all 12 closed-loop eigenvalues have one of the two ratios
    for z in &d.closed_loop_eigenvalues {
        let r = damping_ratio(*z);
        assert!((r - 0.2).abs() < 1e-9 || (r - 0.1).abs() < 1e-9, "{r}");
    }
    assert!((d.target_frequencies[3] - w[3]).abs() < 1e-9);
}

#[test]
fn decoupling_errors_are_typed() {
    let (m, k, _) = structure(4, 2, 5);
    let e = gaussian(4, 4, 6);
    // a rigid mode needs a frequency
    assert!(matches!(
        modal_decoupling(
            m.as_ref(),
            k.as_ref(),
            e.as_ref(),
            &[ModeTarget::damping(0.2)]
        ),
        Err(ControlError::FrequencyNeeded { index: 0, .. })
    ));
    assert!(matches!(
        modal_decoupling(
            m.as_ref(),
            k.as_ref(),
            e.as_ref(),
            &[ModeTarget::new(-0.1, 1.0)]
        ),
        Err(ControlError::BadTarget { index: 0, .. })
    ));
    assert!(matches!(
        modal_decoupling(m.as_ref(), k.as_ref(), e.as_ref(), &[]),
        Err(ControlError::TargetCount { .. })
    ));
    let mut indefinite = m.clone();
    indefinite[(0, 0)] = -1.0;
    assert!(matches!(
        modal_decoupling(
            indefinite.as_ref(),
            k.as_ref(),
            e.as_ref(),
            &[ModeTarget::new(0.2, 1.0)]
        ),
        Err(ControlError::NotPositiveDefinite { .. })
    ));
    let mut asym = k.clone();
    asym[(0, 1)] += 1.0;
    assert!(matches!(
        modal_decoupling(
            m.as_ref(),
            asym.as_ref(),
            e.as_ref(),
            &[ModeTarget::new(0.2, 1.0)]
        ),
        Err(ControlError::NotSymmetric { .. })
    ));
    let zero = Mat::<f64>::zeros(4, 1);
    assert!(matches!(
        modal_decoupling(
            m.as_ref(),
            k.as_ref(),
            zero.as_ref(),
            &[ModeTarget::new(0.2, 1.0)]
        ),
        Err(ControlError::ModeNotActuated { mode: 0, .. })
    ));
    let mut nan = e.clone();
    nan[(2, 1)] = f64::NAN;
    assert!(matches!(
        modal_decoupling(
            m.as_ref(),
            k.as_ref(),
            nan.as_ref(),
            &[ModeTarget::new(0.2, 1.0)]
        ),
        Err(ControlError::Linalg(_))
    ));
    // coordinate decoupling needs frequencies
    assert!(matches!(
        state_feedback_decoupling(
            m.as_ref(),
            k.as_ref(),
            e.as_ref(),
            &[ModeTarget::damping(0.1); 4]
        ),
        Err(ControlError::FrequencyNeeded { index: 0, .. })
    ));
    // spillover: sensors blind to a retained mode
    let w = [1.0, 2.0];
    let z = [0.0, 0.0];
    let bm = faer::mat![[1.0], [1.0]];
    let cm = faer::mat![[0.0, 1.0]];
    let model = ModalModel {
        frequencies: &w,
        damping: &z,
        modal_input: bm.as_ref(),
        modal_output: cm.as_ref(),
    };
    assert!(matches!(
        spillover(&model, 1, faer::mat![[1.0, 1.0]].as_ref()),
        Err(ControlError::SensorsRankDeficient {
            retained: 1,
            rank: 0
        })
    ));
    assert!(matches!(
        spillover(&model, 1, faer::mat![[1.0, 1.0, 1.0]].as_ref()),
        Err(ControlError::Shape { .. })
    ));
}
