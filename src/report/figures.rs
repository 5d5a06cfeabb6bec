//! The curves of Chapter IV's Figs 4.2–4.8, computed by the solar kernels, as data that
//! [`super::plot`] renders as SVG and the command line logs to rerun recordings.
//!
//! The report's beam: l = 100 m, tip deflections 0.01 l and 0.1 l, h₀ = 4.64e-6 N/m², elastic
//! modes 1–4 (1-based, as the report numbers them). Assumptions the text does not state are in
//! each figure's `note`.

use serde::Serialize;

use super::ReportError;
use crate::beam::Mode;
use crate::solar::{gravity_gradient_moment, orbit_rate, DeflectedBeam, SolarError, H0_REPORT};

/// One curve.
#[derive(Clone, Debug, Serialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
}

/// One panel: axes and curves.
#[derive(Clone, Debug, Serialize)]
pub struct Panel {
    /// Panel title (the report's "(i) Horizontal Component", …).
    pub title: String,
    /// x-axis label with units.
    pub x_label: String,
    /// y-axis label with units.
    pub y_label: String,
    /// Logarithmic y axis (|y| plotted).
    pub log_y: bool,
    /// Points drawn as markers, not joined (pole maps, frequency lists).
    pub markers: bool,
    /// The curves.
    pub series: Vec<Series>,
}

/// One figure: one SVG file.
#[derive(Clone, Debug, Serialize)]
pub struct Figure {
    /// File stem, e.g. `fig4_2`.
    pub id: String,
    /// The report's caption, and what is plotted.
    pub title: String,
    /// Assumptions and readings.
    pub note: String,
    /// Panels, stacked vertically.
    pub panels: Vec<Panel>,
}

const L: f64 = 100.0;
const TIPS: [(f64, &str); 2] = [(0.01, "0.01 l"), (0.1, "0.1 l")];
/// Incidence angles 0, 1, …, 90 degrees.
const ANGLES: usize = 91;

/// Mass per unit area of the beam for Fig. 4.5 (kg/m²): the report gives none; this is the value
/// its eq 4.24 coefficients imply at synchronous altitude (the altitude of Figs 4.11–4.13), see
/// golden row C4.eq424_ctheta.
pub const FIG4_5_AREAL_DENSITY: f64 = 10.0;
/// "Low orbit" altitude for Fig. 4.5 (m): not stated in the report; 500 km chosen.
pub const FIG4_5_LOW_ALTITUDE: f64 = 500e3;
/// Geosynchronous altitude (m).
pub const GEO_ALTITUDE: f64 = 35_786e3;

/// The loads of modes 1–4 at θ = 0°, 1°, …, 90° for each tip deflection of [`TIPS`], computed
/// once: every curve of Figs 4.2, 4.4, 4.6–4.8 is a column of this table (one `load` gives the
/// absorbing and the reflecting surface together).
struct LoadTable {
    /// `loads[tip][mode − 1][angle]`
    loads: Vec<Vec<Vec<crate::solar::SolarLoadOutcome>>>,
}

impl LoadTable {
    fn new() -> Result<Self, SolarError> {
        let mut loads = Vec::with_capacity(TIPS.len());
        for (tip, _) in TIPS {
            let mut per_mode = Vec::with_capacity(4);
            for n in 1..=4 {
                let b = DeflectedBeam::single(L, Mode::Elastic(n), tip * L)?;
                let curve = (0..ANGLES)
                    .map(|i| b.load((i as f64).to_radians(), 0.0, H0_REPORT))
                    .collect::<Result<Vec<_>, _>>()?;
                per_mode.push(curve);
            }
            loads.push(per_mode);
        }
        Ok(LoadTable { loads })
    }

    /// One series per (tip of `tips`, mode of `modes`), each point `(θ in degrees, q(load))`.
    fn curves(&self, q: Quantity, modes: &[usize], tips: &[usize]) -> Vec<Series> {
        let mut out = Vec::new();
        for &t in tips {
            for &n in modes {
                let points = self.loads[t][n - 1]
                    .iter()
                    .enumerate()
                    .map(|(i, ld)| {
                        let y = match q {
                            Quantity::AbsorbingFx => ld.absorbing.force[0],
                            Quantity::AbsorbingFz => ld.absorbing.force[1],
                            Quantity::AbsorbingM => ld.absorbing.moment,
                            Quantity::ReflectingFx => ld.reflecting.force[0],
                            Quantity::ReflectingFz => ld.reflecting.force[1],
                            Quantity::ReflectingM => ld.reflecting.moment,
                        };
                        (i as f64, y)
                    })
                    .collect();
                out.push(Series {
                    label: format!("mode {n}, tip {}", TIPS[t].1),
                    points,
                });
            }
        }
        out
    }
}

/// What to plot of a load at one angle.
#[derive(Clone, Copy)]
enum Quantity {
    AbsorbingFx,
    AbsorbingFz,
    AbsorbingM,
    ReflectingFx,
    ReflectingFz,
    ReflectingM,
}

fn panel(title: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "incidence angle theta (deg)".into(),
        y_label: y_label.into(),
        log_y: false,
        markers: false,
        series,
    }
}

/// Figs 4.2–4.8, computed.
///
/// # Errors
/// A solar kernel failing (cannot happen for these fixed, valid inputs; reported, not hidden).
pub fn chapter4_figures() -> Result<Vec<Figure>, SolarError> {
    use Quantity::*;
    let all = [1, 2, 3, 4];
    let sym = [1, 3];
    let table = LoadTable::new()?;
    let curves = |q, modes: &[usize], tips: &[usize]| table.curves(q, modes, tips);
    let (both, small, large) = ([0, 1], [0], [1]);
    let f_unit = "force per metre of width (N/m)";
    let m_unit = "moment about the centre of mass (N m/m)";
    let mut figs = vec![
        Figure {
            id: "fig4_2".into(),
            title: "Fig. 4.2 Solar force components vs incidence angle, totally absorbing surface, free-free beam l = 100 m".into(),
            note: "Closed form; the absorbing force depends on the mode only through the end deflections (antisymmetric modes: F = h0 l (c0 + 2 a0 delta0/l) s).".into(),
            panels: vec![
                panel("(i) Horizontal component F_x", f_unit, curves(AbsorbingFx, &all, &both)),
                panel("(ii) Normal component F_z", f_unit, curves(AbsorbingFz, &all, &both)),
            ],
        },
        Figure {
            id: "fig4_4".into(),
            title: "Fig. 4.4 Pitch moment due to solar radiation pressure, completely absorbing surface".into(),
            note: "Symmetric modes 1 and 3; antisymmetric modes give zero moment (property-tested). Fully lit, M = h0 l delta0 sin(theta) cos(theta) for every symmetric mode; the curves part only where shadow sets in (0.1 l, high angles).".into(),
            panels: vec![panel("moment", m_unit, curves(AbsorbingM, &sym, &both))],
        },
        Figure {
            id: "fig4_6".into(),
            title: "Fig. 4.6 Solar force components vs incidence angle, totally reflecting surface, tip deflection 0.01 l".into(),
            note: "The report's Figs 4.6 and 4.7 have the same caption; here 4.6 is drawn at 0.01 l and 4.7 at 0.1 l, where the mode dependence the text describes shows.".into(),
            panels: vec![
                panel("(i) Horizontal component F_x", f_unit, curves(ReflectingFx, &all, &small)),
                panel("(ii) Normal component F_z", f_unit, curves(ReflectingFz, &all, &small)),
            ],
        },
        Figure {
            id: "fig4_7".into(),
            title: "Fig. 4.7 Solar force components vs incidence angle, totally reflecting surface, tip deflection 0.1 l".into(),
            note: "See Fig. 4.6's note.".into(),
            panels: vec![
                panel("(i) Horizontal component F_x", f_unit, curves(ReflectingFx, &all, &large)),
                panel("(ii) Normal component F_z", f_unit, curves(ReflectingFz, &all, &large)),
            ],
        },
        Figure {
            id: "fig4_8".into(),
            title: "Fig. 4.8 Pitch moment due to solar radiation pressure, completely reflecting surface".into(),
            note: "Symmetric modes 1 and 3 (antisymmetric modes: zero). First order, M_r = 4 h0 l delta0 sin(theta) cos(theta); at 0.1 l the higher mode's moment drops, as the report says.".into(),
            panels: vec![panel("moment", m_unit, curves(ReflectingM, &sym, &both))],
        },
    ];
    figs.insert(1, fig4_3()?);
    figs.insert(3, fig4_5()?);
    Ok(figs)
}

/// Fig. 4.3: force per unit length and width along the beam at 45°, modes 1 and 2, absorbing
/// (along the sunlight, so one magnitude: `h₀ (c₀ − a₀ w′)`).
fn fig4_3() -> Result<Figure, SolarError> {
    let theta = 45f64.to_radians();
    let mut series = Vec::new();
    for (tip, tip_label) in TIPS {
        for n in [1usize, 2] {
            let b = DeflectedBeam::single(L, Mode::Elastic(n), tip * L)?;
            let mut pts = Vec::new();
            for i in 0..=200 {
                let xi = i as f64 / 200.0;
                let f = b.force_density(theta, 0.0, H0_REPORT, xi)?;
                pts.push((xi, f[0].hypot(f[1])));
            }
            series.push(Series {
                label: format!("mode {n}, tip {tip_label}"),
                points: pts,
            });
        }
    }
    Ok(Figure {
        id: "fig4_3".into(),
        title: "Fig. 4.3 Solar radiation force distribution on the first two modes, theta = 45 deg, completely absorbing surface".into(),
        note: "The absorbing force per unit length acts along the sunlight with magnitude h0 (c0 - a0 w'). Asymmetric about the centre for mode 1 (a moment), symmetric for mode 2 (none). The report does not say which tip deflection it drew; both are shown.".into(),
        panels: vec![Panel {
            title: "force per unit length along the sunlight".into(),
            x_label: "xi = x / l".into(),
            y_label: "force per unit length and width (N/m^2)".into(),
            log_y: false,
            markers: false,
            series,
        }],
    })
}

/// Fig. 4.5: gravity-gradient moment vs pitch for a 100 m rigid beam, low orbit and
/// geosynchronous, beside the largest solar (absorbing) moments at 0.01 l and 0.1 l.
fn fig4_5() -> Result<Figure, SolarError> {
    let mut series = Vec::new();
    for (alt, name) in [
        (FIG4_5_LOW_ALTITUDE, "low orbit (500 km)"),
        (GEO_ALTITUDE, "geosynchronous"),
    ] {
        let w = orbit_rate(alt)?;
        let mut pts = Vec::new();
        for i in 1..=100 {
            let deg = i as f64 * 0.1;
            let m = gravity_gradient_moment(L, FIG4_5_AREAL_DENSITY, w, deg.to_radians())?;
            pts.push((deg, m.abs()));
        }
        series.push(Series {
            label: format!("gravity gradient, {name}"),
            points: pts,
        });
    }
    for (tip, label) in TIPS {
        let b = DeflectedBeam::single(L, Mode::Elastic(1), tip * L)?;
        let (_, m) = crate::solar::moment_maximum(&b, crate::solar::Surface::Absorbing, H0_REPORT)?;
        series.push(Series {
            label: format!("largest solar moment, absorbing, mode 1, tip {label}"),
            points: vec![(0.1, m.abs()), (10.0, m.abs())],
        });
    }
    Ok(Figure {
        id: "fig4_5".into(),
        title: "Fig. 4.5 Moment due to gravity-gradient force as a function of pitch angle (100 m rigid beam)".into(),
        note: format!(
            "|M_gg| = 3 w_c^2 (rho_A l^3 / 12) sin(theta) cos(theta) per metre of width, rho_A = {FIG4_5_AREAL_DENSITY} kg/m^2 (the report gives no mass; this is what its eq 4.24 coefficients imply at synchronous altitude), low orbit taken as 500 km. Where the solar line lies above a gravity-gradient curve the solar moment dominates."
        ),
        panels: vec![Panel {
            title: "moment magnitude".into(),
            x_label: "pitch angle (deg)".into(),
            y_label: "moment per metre of width (N m/m)".into(),
            log_y: true,
            markers: false,
            series,
        }],
    })
}

/// Figs 4.11–4.16, the time responses, from the shipped scenarios: θ in degrees and the other
/// states against orbits (τ/2π). Fig. 4.15 runs the large-amplitude form of eqs 4.28–4.30
/// (derived here: Ref. 2's nonlinear equations are not printed), with and without the solar
/// forcing.
///
/// # Errors
/// A scenario failing to parse or run (reported, not hidden).
pub fn chapter4_time_figures() -> Result<Vec<Figure>, crate::Error> {
    use crate::data::scenarios;
    let parse = |text: &str| crate::io::parse_orbit_scenario(text, "shipped scenario");
    let run = |text: &str| -> Result<crate::orbit::scenario::SimulationOutcome, crate::Error> {
        Ok(parse(text)?.run(&mut |_, _| {})?)
    };
    let series =
        |sim: &crate::orbit::scenario::SimulationOutcome, k: usize, label: &str, deg: bool| {
            let col = sim.column(k);
            Series {
                label: label.into(),
                points: sim
                    .tau
                    .iter()
                    .zip(col)
                    .map(|(t, y)| {
                        (
                            t / std::f64::consts::TAU,
                            if deg { y.to_degrees() } else { y },
                        )
                    })
                    .collect(),
            }
        };
    let tpanel = |title: &str, y: &str, s: Vec<Series>| Panel {
        title: title.into(),
        x_label: "orbits (tau / 2 pi)".into(),
        y_label: y.into(),
        log_y: false,
        markers: false,
        series: s,
    };
    // the solar pitch torque N/(J w_c^2) = c_theta eps1 sin(theta1) cos(theta1), theta1 = tau
    let torque = |sim: &crate::orbit::scenario::SimulationOutcome, k_eps1: usize| {
        let e = sim.column(k_eps1);
        Series {
            label: "N / (J w_c^2)".into(),
            points: sim
                .tau
                .iter()
                .zip(e)
                .map(|(t, e1)| (t / std::f64::consts::TAU, 3.6 * e1 * t.sin() * t.cos()))
                .collect(),
        }
    };
    let assumed = "Dumbbell, hinge k = 10, c = 1, c1 = 0.5: ASSUMED (the report does not print them; qualitative reproduction).";
    let mut figs = Vec::new();
    let s11 = run(scenarios::FIG4_11)?;
    figs.push(Figure {
        id: "fig4_11".into(),
        title: "Fig. 4.11 Beam along the local vertical under solar pressure, eq 4.24, w1 = 10, eps1(0) = 0.1".into(),
        note: "DOP853, rtol 1e-10; the report's coefficients 3.6, 3.001e-2, 1.563e-4 (scenarios/fig4_11_local_vertical.toml).".into(),
        panels: vec![
            tpanel("(i) Pitch", "theta (deg)", vec![series(&s11, 0, "theta", true)]),
            tpanel("(ii) First mode", "eps1 = A1 / l", vec![series(&s11, 2, "eps1", false)]),
            tpanel("(iii) Solar pitch torque (c_theta = 3.6)", "N / (J w_c^2)", vec![torque(&s11, 2)]),
        ],
    });
    for (id, text, w) in [
        ("fig4_12", scenarios::FIG4_12, 10),
        ("fig4_13", scenarios::FIG4_13, 20),
    ] {
        let s = run(text)?;
        figs.push(Figure {
            id: id.into(),
            title: format!(
                "Fig. 4.{} Dumbbell-stabilised beam along the local horizontal, eqs 4.28-4.30, w1 = {w}",
                &id[5..]
            ),
            note: assumed.into(),
            panels: vec![
                tpanel("(i) Pitch", "theta (deg)", vec![series(&s, 0, "theta", true)]),
                tpanel("(ii) Dumbbell", "alpha (deg)", vec![series(&s, 2, "alpha", true)]),
                tpanel("(iii) First mode", "eps1", vec![series(&s, 4, "eps1", false)]),
                tpanel("(iv) Second mode", "eps2", vec![series(&s, 6, "eps2", false)]),
                tpanel("(v) Solar pitch torque (c_theta = 3.6)", "N / (J w_c^2)", vec![torque(&s, 4)]),
            ],
        });
    }
    let drift_sc = parse(scenarios::FIG4_14)?;
    let mut fixed_sc = drift_sc.clone();
    fixed_sc.sun.annual_drift = false;
    let (d, f) = (drift_sc.run(&mut |_, _| {})?, fixed_sc.run(&mut |_, _| {})?);
    figs.push(Figure {
        id: "fig4_14".into(),
        title: "Fig. 4.14 Dumbbell-stabilised beam over 30 orbits, with and without the annual change of the solar incidence (about 1 deg/day)".into(),
        note: assumed.into(),
        panels: vec![tpanel(
            "Pitch",
            "theta (deg)",
            vec![
                series(&f, 0, "incidence theta1 = tau", true),
                series(&d, 0, "with the annual drift", true),
            ],
        )],
    });
    let sc15 = parse(scenarios::FIG4_15)?;
    let (with15, without15) = (
        sc15.run(&mut |_, _| {})?,
        sc15.without_solar().run(&mut |_, _| {})?,
    );
    // state k in degrees, without and with the solar forcing
    let both = |k: usize| {
        vec![
            series(&without15, k, "without solar pressure", true),
            series(&with15, k, "with solar pressure", true),
        ]
    };
    figs.push(Figure {
        id: "fig4_15".into(),
        title: "Fig. 4.15 Effect of solar radiation pressure on the pitch response, initial condition in the second mode included (large-amplitude equations)".into(),
        note: format!("{assumed} eps1(0) = eps2(0) = 0.005; gravity-gradient, frame-rotation and incidence terms exact (src/orbit/dumbbell.rs)."),
        panels: vec![
            tpanel("(i) Pitch", "theta (deg)", both(0)),
            tpanel("(ii) Dumbbell", "alpha (deg)", both(2)),
            tpanel("(iii) Second mode", "eps2", vec![series(&with15, 6, "with solar pressure", false)]),
        ],
    });
    let s16 = run(scenarios::FIG4_16)?;
    figs.push(Figure {
        id: "fig4_16".into(),
        title: "Fig. 4.16 Dumbbell-stabilised beam at 250 n.mi. (463 km): solar forcing against the low orbit's gravity gradient".into(),
        note: format!("{assumed} Solar terms scaled by (w_GEO/w_c)^2."),
        panels: vec![tpanel("Pitch", "theta (deg)", vec![series(&s16, 0, "theta", true)])],
    });
    Ok(figs)
}

/// The Hoop/Column-like model's pictures for `reproduce --plots`: its frequency list coloured by
/// the modes' names, and the closed-loop pole map of the shipped scenarios
/// (`scenarios/closed_loop/hoop_column.toml`, ideal sensing, and `hoop_column_spillover.toml`,
/// collocated sensing) beside the open-loop poles and the design model's.
///
/// # Errors
/// The kernels' errors (as [`ReportError::Kernel`]).
pub fn hoop_column_figures() -> Result<Vec<Figure>, ReportError> {
    let kerr = |e: crate::closed_loop::ClosedLoopError| ReportError::Kernel {
        what: "Hoop/Column figures",
        message: e.to_string(),
    };
    let s = crate::hoop_column::hoop_column_study(&Default::default(), 34)?;
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for m in &s.run.classes {
        let kind = if m.label == "rigid body" {
            "rigid body"
        } else if m.label.contains("torsion") {
            "torsion"
        } else if m.label.contains("about y") {
            "bending about y"
        } else if m.label.contains("about x") {
            "bending about x"
        } else if m.label.starts_with("axial") {
            "axial"
        } else {
            "deformation of a ring"
        };
        let pt = ((m.mode + 1) as f64, m.frequency);
        match groups.iter_mut().find(|(k, _)| k == kind) {
            Some((_, v)) => v.push(pt),
            None => groups.push((kind.to_string(), vec![pt])),
        }
    }
    let freq = Figure {
        id: "hoop_column_frequencies".into(),
        title: "Hoop/Column-like frame model: the lowest 34 frequencies, named as Fig. 5.3 names modes".into(),
        note: "Report geometry and Table 6.1 masses; stiffness assumed (Reference 2 is unpublished): see golden/data/hoop_column_fe.csv. Mode numbers 1-based as the report's.".into(),
        panels: vec![Panel {
            title: "omega by mode".into(),
            x_label: "mode (1-based)".into(),
            y_label: "omega (rad/s)".into(),
            log_y: false,
            markers: true,
            series: groups
                .into_iter()
                .map(|(label, points)| Series { label, points })
                .collect(),
        }],
    };
    let mut sc = crate::closed_loop::parse_scenario(
        crate::data::scenarios::CLOSED_LOOP_HOOP_COLUMN,
        "scenarios/closed_loop/hoop_column.toml",
    )
    .map_err(|e| ReportError::Golden {
        file: "scenarios/closed_loop/hoop_column.toml",
        message: e.to_string(),
    })?;
    let source = crate::closed_loop::StructureSource::HoopColumn(Default::default());
    let st = crate::closed_loop::structure(&source, sc.model.modes).map_err(kerr)?;
    let ideal = crate::closed_loop::run(&sc, &st).map_err(kerr)?;
    sc.controller.sensing = crate::closed_loop::Sensing::Collocated;
    sc.simulation.duration = 1.0;
    let coll = crate::closed_loop::run(&sc, &st).map_err(kerr)?;
    let open: Vec<(f64, f64)> = st
        .frequencies
        .iter()
        .flat_map(|&w| {
            let z = sc.controller.damping;
            let (re, im) = (-z * w, w * (1.0 - z * z).sqrt());
            [(re, im), (re, -im)]
        })
        .collect();
    let pts = |v: &[faer::c64]| v.iter().map(|p| (p.re, p.im)).collect::<Vec<_>>();
    let poles = Figure {
        id: "hoop_column_poles".into(),
        title: "Hoop/Column-like model: closed-loop poles, LQR on the first 13 of 34 modes with Table 5.1's 13 actuators".into(),
        note: format!(
            "Ideal modal-state feedback leaves the 21 residual modes where they were (no observation spillover); the collocated modal filter destabilises modes {:?} (0-based), largest Re = {:.3} 1/s.",
            coll.destabilised, coll.max_real_part
        ),
        panels: vec![Panel {
            title: "poles in the complex plane".into(),
            x_label: "Re (1/s)".into(),
            y_label: "Im (rad/s)".into(),
            log_y: false,
            markers: true,
            series: vec![
                Series {
                    label: "open loop (zeta 0.005)".into(),
                    points: open,
                },
                Series {
                    label: "design model (13 modes)".into(),
                    points: pts(&ideal.design_poles),
                },
                Series {
                    label: "full loop, ideal sensing".into(),
                    points: ideal.closed_loop.iter().map(|p| (p.eigenvalue.re, p.eigenvalue.im)).collect(),
                },
                Series {
                    label: "full loop, collocated sensors".into(),
                    points: coll.closed_loop.iter().map(|p| (p.eigenvalue.re, p.eigenvalue.im)).collect(),
                },
            ],
        }],
    };
    // the same near the imaginary axis, where the structure's poles are
    let near: Vec<Series> = poles.panels[0]
        .series
        .iter()
        .map(|s| Series {
            label: s.label.clone(),
            points: s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.abs() <= 1.0)
                .collect(),
        })
        .collect();
    let mut poles = poles;
    poles.panels.push(Panel {
        title: "near the imaginary axis (|Re| <= 1 1/s)".into(),
        x_label: "Re (1/s)".into(),
        y_label: "Im (rad/s)".into(),
        log_y: false,
        markers: true,
        series: near,
    });
    Ok(vec![freq, poles])
}
