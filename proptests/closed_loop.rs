//! The closed-loop chain (src/closed_loop.rs): the simulated response against the closed form
//! `x(t) = V e^{Λt} V⁻¹ x₀` of the same closed loop, momentum conservation (the actuators' net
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

use crate::common::cases;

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
    #![proptest_config(cases(6))]
    /// The DOP853 trajectory equals the eigen-decomposition solution of the same closed loop.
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
            Err(e) => { prop_assert!(!ideal, "{}", e); return Ok(()); }
        };
        // rebuild A_cl from the public kernel and solve exactly
        let data = flexspace::model::ModalData::new(
            st.model.ids.clone(), st.shapes.clone(), st.frequencies.clone(), vec![1.0; 16]).unwrap();
        let acts: Vec<flexspace::model::GridDof> = sc.controller.actuators.iter()
            .map(|a| a.parse().unwrap()).collect();
        let bm = data.modal_input(&acts).unwrap();
        let damping = vec![0.005; 16];
        let out = if ideal {
            Mat::<f64>::from_fn(retained, 16, |i, k| f64::from(u8::from(i == k)))
        } else {
            Mat::<f64>::from_fn(acts.len(), 16, |i, k| bm[(k, i)])
        };
        let mm = flexspace::control::ModalModel {
            frequencies: &st.frequencies, damping: &damping,
            modal_input: bm.as_ref(), modal_output: out.as_ref(),
        };
        // the gain from the result's design: recompute through the same public path
        let x0 = r.states[0].clone();
        let scale = x0.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        let gain = {
            let w = &st.frequencies;
            let rr = retained;
            let we = w.iter().copied().find(|&x| x > 0.0).unwrap();
            let ar = Mat::<f64>::from_fn(2 * rr, 2 * rr, |p, q| match (p < rr, q < rr) {
                (true, true) => 0.0,
                (true, false) => f64::from(u8::from(q - rr == p)),
                (false, true) => if p - rr == q { -w[q] * w[q] } else { 0.0 },
                (false, false) => if p == q { -0.01 * w[q - rr] } else { 0.0 },
            });
            let br = Mat::<f64>::from_fn(2 * rr, acts.len(), |p, j| if p < rr { 0.0 } else { bm[(p - rr, j)] });
            let q = Mat::<f64>::from_fn(2 * rr, 2 * rr, |p, qq| if p != qq { 0.0 } else if p < rr { (w[p] * w[p]).max(we * we) } else { 1.0 });
            let rm = Mat::<f64>::from_fn(acts.len(), acts.len(), |i, j| if i == j { 1e-3 } else { 0.0 });
            flexspace::control::care(ar.as_ref(), br.as_ref(), q.as_ref(), rm.as_ref(), None, &Default::default()).unwrap().k
        };
        let cl = flexspace::control::closed_loop_matrices(&mm, retained, gain.as_ref()).unwrap();
        let eig = cl.a.eigen().unwrap();
        let v = eig.U();
        let s = eig.S();
        let n = 32;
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
