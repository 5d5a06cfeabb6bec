//! The closed-loop chain (src/closed_loop.rs): the simulated response against the closed form
//! `x(t) = V e^{Λt} V⁻¹ x₀` of the closed loop assembled in the test from the model's definition
//! (and the kernel's closed-loop matrices against that assembly), momentum conservation (the actuators' net
//! impulse cancels the disturbance's once the free-free structure is at rest), residual modes
//! keeping their open-loop poles under ideal sensing, and typed errors for bad scenarios.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use flexspace::closed_loop::{
    run, structure, ClosedLoopScenario as Scenario, ControllerSpec, DisturbanceSpec, ImpulseSpec,
    ModeDeflection, Sensing, SimulationSpec, Structure, StructureSource,
    StructureSpec as ModelSpec,
};
use proptest::prelude::*;
use std::sync::OnceLock;

use crate::common::{cases_skipping_at_most_half, max_abs, max_abs_diff, skip};

fn hoop16() -> &'static Structure {
    static S: OnceLock<Structure> = OnceLock::new();
    S.get_or_init(|| structure(&StructureSource::HoopColumn(Default::default()), 16).unwrap())
}

fn scenario(retained: usize, sensing: Sensing, dist: DisturbanceSpec, duration: f64) -> Scenario {
    Scenario {
        model: ModelSpec {
            modes: 16,
            ..Default::default()
        },
        controller: ControllerSpec {
            retained,
            actuators: [
                "128:2", "129:1", "130:2", "131:1", "118:1", "118:2", "1101:2", "98:6", "109:1",
                "109:2", "127:3", "99:1", "99:2",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            q_weight: 1.0,
            r_weight: 1e-3,
            damping: 0.005,
            sensing,
        },
        disturbance: dist,
        simulation: SimulationSpec {
            duration,
            output_dt: 0.01,
            ..Default::default()
        },
    }
}

fn impulse(at: &str, value: f64) -> DisturbanceSpec {
    DisturbanceSpec {
        impulse: Some(ImpulseSpec {
            at: at.into(),
            value,
        }),
        mode: None,
    }
}

proptest! {
    #![proptest_config(cases_skipping_at_most_half(6))]
    /// The simulated trajectory equals the eigen-decomposition solution `V e^{Λt} V⁻¹ x₀` of
    /// the closed loop assembled here from the model's definition, and the kernel's closed-loop
    /// matrices equal that assembly.
    #[test]
    fn simulation_matches_the_closed_form(
        retained in 6usize..14,
        mode in 6usize..16,
        amp in 1e-3_f64..1.0,
        ideal in any::<bool>(),
    ) {
        let st = hoop16();
        let sensing = if ideal { Sensing::Ideal } else { Sensing::Collocated };
        let sc = scenario(
            retained,
            sensing,
            DisturbanceSpec { impulse: None, mode: Some(ModeDeflection { index: mode, amplitude: amp }) },
            3.0,
        );
        let r = match run(&sc, st) {
            Ok(r) => r,
            // the collocated modal filter needs rank(C Phi_r) = r: a typed error otherwise
            Err(e) => { prop_assert!(!ideal, "{}", e); return Err(skip("collocated sensors rank-deficient on the retained modes")); }
        };
        // A_cl assembled here from the model of the module doc, not by closed_loop_matrices:
        // state x = [q; q̇] of all N modes, q̈ + 2ζΩq̇ + Ω²q = ΦᵀE u, u = −K [q̂; q̂̇] with the
        // retained modal states q̂ (ideal: q̂ = q₁..ᵣ; collocated: displacement and rate sensors
        // at the actuators, y = EᵀΦq, and the least-squares modal filter q̂ = (CΦᵣ)⁺y).
        let nm = 16;
        let acts: Vec<(u32, usize)> = sc.controller.actuators.iter().map(|a| {
            let (g, d) = a.split_once(':').unwrap();
            (g.parse().unwrap(), d.parse::<usize>().unwrap() - 1)
        }).collect();
        let m = acts.len();
        // ΦᵀE: row (grid, dof) of the mass-normalised shapes, 6 rows per node
        let bm = Mat::<f64>::from_fn(nm, m, |k, j| {
            let node = st.model.ids.iter().position(|&id| id == acts[j].0).unwrap();
            st.shapes[(6 * node + acts[j].1, k)]
        });
        // the modal filter F (r × N): q̂ = F q
        let f = if ideal {
            Mat::<f64>::from_fn(retained, nm, |i, k| f64::from(u8::from(i == k)))
        } else {
            use faer::linalg::solvers::SolveLstsq;
            // CΦ = (ΦᵀE)ᵀ; F = (CΦᵣ)⁺ CΦ by least squares (CΦᵣ has full column rank here)
            let cphi = bm.transpose().to_owned();
            let cphi_r = Mat::<f64>::from_fn(m, retained, |i, k| cphi[(i, k)]);
            cphi_r.qr().solve_lstsq(&cphi)
        };
        // the gain of the documented LQR design on the first r modes
        let x0 = r.states[0].clone();
        let scale = x0.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        let w = &st.frequencies;
        let zeta = 0.005;
        let gain = {
            let rr = retained;
            let we = w.iter().copied().find(|&x| x > 0.0).unwrap();
            let ar = Mat::<f64>::from_fn(2 * rr, 2 * rr, |p, q| match (p < rr, q < rr) {
                (true, true) => 0.0,
                (true, false) => f64::from(u8::from(q - rr == p)),
                (false, true) => if p - rr == q { -w[q] * w[q] } else { 0.0 },
                (false, false) => if p == q { -2.0 * zeta * w[q - rr] } else { 0.0 },
            });
            let br = Mat::<f64>::from_fn(2 * rr, m, |p, j| if p < rr { 0.0 } else { bm[(p - rr, j)] });
            let q = Mat::<f64>::from_fn(2 * rr, 2 * rr, |p, qq| if p != qq { 0.0 } else if p < rr { (w[p] * w[p]).max(we * we) } else { 1.0 });
            let rm = Mat::<f64>::from_fn(m, m, |i, j| if i == j { 1e-3 } else { 0.0 });
            flexspace::control::care(ar.as_ref(), br.as_ref(), q.as_ref(), rm.as_ref(), None, &Default::default()).unwrap().k
        };
        let n = 2 * nm;
        // K_F = K blockdiag(F, F) (m × 2N); A_cl = [[0, I], [−Ω², −2ZΩ]] − [0; ΦᵀE] K_F
        let kf = Mat::<f64>::from_fn(m, n, |j, c| {
            let (off, col) = if c < nm { (0, c) } else { (retained, c - nm) };
            (0..retained).map(|t| gain[(j, off + t)] * f[(t, col)]).sum()
        });
        let bkf = &bm * &kf;
        let acl = Mat::<f64>::from_fn(n, n, |p, q| {
            let open = match (p < nm, q < nm) {
                (true, true) => 0.0,
                (true, false) => f64::from(u8::from(q - nm == p)),
                (false, true) => if p - nm == q { -w[q] * w[q] } else { 0.0 },
                (false, false) => if p == q { -2.0 * zeta * w[q - nm] } else { 0.0 },
            };
            if p < nm { open } else { open - bkf[(p - nm, q)] }
        });
        // the kernel's matrices agree with the definition to the rounding of two pseudo-inverse
        // algorithms: F errs by ≈ ε cond(CΦᵣ) |F| (the kernel's SVD route and the QR least
        // squares here alike), so K_F by ε cond(CΦᵣ) |K||F| and A_cl by |ΦᵀE| times that
        // (64× for the sums; measured, collocated with r = m = 13: 3.5e-5 on entries of 3.3e4)
        let data = flexspace::model::ModalData::new(
            st.model.ids.clone(), st.shapes.clone(), st.frequencies.clone(), vec![1.0; 16]).unwrap();
        let grid_dofs: Vec<flexspace::model::GridDof> = sc.controller.actuators.iter().map(|a| a.parse().unwrap()).collect();
        prop_assert_eq!(data.modal_input(&grid_dofs).unwrap(), bm.clone());
        let damping = vec![zeta; 16];
        let out = if ideal { f.clone() } else { bm.transpose().to_owned() };
        let mm = flexspace::control::ModalModel {
            frequencies: &st.frequencies, damping: &damping,
            modal_input: bm.as_ref(), modal_output: out.as_ref(),
        };
        let cl = flexspace::control::closed_loop_matrices(&mm, retained, gain.as_ref()).unwrap();
        let cond = if ideal { 1.0 } else {
            let sv = Mat::<f64>::from_fn(m, retained, |i, k| bm[(k, i)]).singular_values().unwrap();
            sv[0] / sv[retained - 1]
        };
        let abs = |x: &Mat<f64>| Mat::<f64>::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)].abs());
        let fabs = abs(&f);
        let kf_mag = Mat::<f64>::from_fn(m, n, |j, c| {
            let (off, col) = if c < nm { (0, c) } else { (retained, c - nm) };
            (0..retained).map(|t| gain[(j, off + t)].abs() * fabs[(t, col)]).sum()
        });
        let a_mag = abs(&bm) * &kf_mag;
        let tol = 64.0 * f64::EPSILON * (1.0 + cond);
        let d_k = max_abs_diff(&cl.feedback, &kf);
        prop_assert!(d_k <= tol * max_abs(&kf_mag), "K_F differs from the definition by {:e} (bound {:e})", d_k, tol * max_abs(&kf_mag));
        let d_a = max_abs_diff(&cl.a, &acl);
        prop_assert!(d_a <= tol * max_abs(&a_mag), "A_cl differs from the definition by {:e} (bound {:e})", d_a, tol * max_abs(&a_mag));
        let eig = acl.eigen().unwrap();
        let v = eig.U();
        let s = eig.S();
        let vinv = {
            let lu = v.partial_piv_lu();
            let id = Mat::<c64>::from_fn(n, n, |i, j| if i == j { c64::new(1.0, 0.0) } else { c64::new(0.0, 0.0) });
            lu.solve(&id)
        };
        let c0: Vec<c64> = (0..n).map(|i| (0..n).map(|j| vinv[(i, j)] * c64::new(x0[j], 0.0)).sum()).collect();
        for &i in &[50usize, 150, 300] {
            if i >= r.t.len() { continue; }
            let t = r.t[i];
            for k in 0..n {
                let exact: f64 = (0..n).map(|j| v[(k, j)] * (s[j] * c64::new(t, 0.0)).exp() * c0[j]).sum::<c64>().re;
                let growth = (0..n).map(|j| (s[j].re * t).exp()).fold(1.0_f64, f64::max);
                let err = (r.states[i][k] - exact).abs();
                prop_assert!(err <= 1e-6 * scale * growth, "t {} state {}: {} vs {} (err {:e})", t, k, r.states[i][k], exact, err);
            }
        }
    }
}

/// A free-free structure brought to rest: the actuators' net force impulse cancels the
/// disturbance's impulse (linear momentum), to the trapezoidal rule's accuracy on the output grid.
#[test]
fn net_actuator_impulse_cancels_the_disturbance() {
    let st = hoop16();
    for (at, value, dir) in [
        ("1101:2", 10.0, 1usize),
        ("118:1", -3.0, 0),
        ("127:3", 2.0, 2),
    ] {
        let r = run(&scenario(13, Sensing::Ideal, impulse(at, value), 150.0), st).unwrap();
        assert!(r.settling_time.is_some(), "{at}: not settled");
        let mut net = [0.0; 3];
        for (a, d) in r.actuators.iter().zip(&r.demand) {
            let at: flexspace::model::GridDof = a.parse().unwrap();
            if !at.dof.is_rotation() {
                net[at.dof.offset()] += d.net_impulse;
            }
        }
        assert!(
            (net[dir] + value).abs() < 2e-3 * value.abs(),
            "{at}: net impulse {net:?} against {value}"
        );
        for (k, v) in net.iter().enumerate().filter(|(k, _)| *k != dir) {
            assert!(v.abs() < 2e-3 * value.abs(), "{at}: direction {k} net {v}");
        }
        // total impulse bounds the net one
        assert!(r
            .demand
            .iter()
            .all(|d| d.total_impulse >= d.net_impulse.abs() - 1e-12));
    }
}

/// Ideal modal-state feedback: no observation spillover, so the residual modes keep their
/// open-loop poles exactly (the closed loop is block triangular) and nothing is flagged.
#[test]
fn ideal_sensing_leaves_residual_modes_alone() {
    let st = hoop16();
    let r = run(
        &scenario(10, Sensing::Ideal, impulse("1101:2", 1.0), 5.0),
        st,
    )
    .unwrap();
    assert!(r.destabilised.is_empty() && r.less_damped.is_empty());
    assert_eq!(r.residual_modes.len(), 6);
    for m in &r.residual_modes {
        assert!(
            (m.closed_loop_damping - 0.005).abs() < 1e-9,
            "mode {}: {}",
            m.mode,
            m.closed_loop_damping
        );
        let w = st.frequencies[m.mode];
        assert!((m.closed_loop.im.abs() - w * (1.0 - 0.005f64.powi(2)).sqrt()).abs() < 1e-9 * w);
    }
}

/// Bad scenarios: typed errors naming the field.
#[test]
fn closed_loop_rejects_bad_scenarios() {
    let st = hoop16();
    let msg = |sc: Scenario| run(&sc, st).unwrap_err().to_string();
    assert!(msg(scenario(4, Sensing::Ideal, impulse("1101:2", 1.0), 1.0)).contains("rigid-body"));
    assert!(msg(scenario(0, Sensing::Ideal, impulse("1101:2", 1.0), 1.0)).contains("retained"));
    assert!(msg(scenario(8, Sensing::Ideal, impulse("1101:9", 1.0), 1.0)).contains("impulse"));
    assert!(msg(scenario(8, Sensing::Ideal, impulse("4242:1", 1.0), 1.0)).contains("4242"));
    assert!(msg(scenario(
        8,
        Sensing::Ideal,
        impulse("1101:2", f64::NAN),
        1.0
    ))
    .contains("value"));
    assert!(
        msg(scenario(8, Sensing::Ideal, DisturbanceSpec::default(), 1.0)).contains("exactly one")
    );
    assert!(msg(scenario(8, Sensing::Ideal, impulse("1101:2", 1.0), -1.0)).contains("duration"));
    let mut sc = scenario(8, Sensing::Ideal, impulse("1101:2", 1.0), 1.0);
    sc.controller.r_weight = 0.0;
    assert!(msg(sc).contains("r_weight"));
    let mut sc = scenario(8, Sensing::Ideal, impulse("1101:2", 1.0), 1.0);
    sc.controller.actuators.clear();
    assert!(msg(sc).contains("actuators"));
    // an unknown sensing is refused when the scenario is read, naming the value and the choices
    let text = include_str!("../scenarios/closed_loop/hoop_column.toml");
    assert!(text.contains("sensing = \"ideal\""));
    let e = flexspace::closed_loop::parse_scenario(
        &text.replace("sensing = \"ideal\"", "sensing = \"psychic\""),
        "t.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("psychic") && e.contains("collocated"), "{e}");
}

/// Fuzz regression (`closed_loop`): the spillover scenario with ζ = 0.001 on the 16-mode model
/// (duration clamped to 1 s, as the fuzz target runs it) grows by 10⁶ in less than one 0.05 s
/// output interval: the last interval must end at the stop time (a full interval grows by e^50
/// and more and overflows the displacement sums), and any overflow left is a typed error.
#[test]
fn regression_violently_unstable_loop_is_finite_or_an_error() {
    let text = include_str!("../scenarios/closed_loop/hoop_column_spillover.toml")
        .replace("damping = 0.005", "damping = 0.001");
    let mut sc = flexspace::closed_loop::parse_scenario(&text, "scenario").unwrap();
    sc.model = ModelSpec {
        modes: 16,
        ..Default::default()
    };
    sc.simulation.duration = 1.0;
    match run(&sc, hoop16()) {
        Ok(r) => {
            assert!(r.unstable_stop.is_some());
            assert!(r.peak_displacement.is_finite() && r.final_displacement.is_finite());
            assert!(r.forces.iter().flatten().all(|f| f.is_finite()));
            // stopped where the growth reached 10^6, not an interval later
            let stop = r.unstable_stop.unwrap();
            assert!(
                *r.t.last().unwrap() <= stop * (1.0 + 1e-12),
                "{:?} vs {stop}",
                r.t.last()
            );
        }
        Err(e) => assert!(e.to_string().contains("overflowed"), "{e}"),
    }
}
