//! rerun logging (feature `rerun`): pictures for visual debugging. Nothing in the library depends
//! on this module; it only observes results.

use flexspace::data::{table1_k, table5_2_matrix, HOOP_COLUMN_RIGID_MODES, V3_ZERO_TOL};
use flexspace::hoop_column::v3::modal_pattern;
use flexspace::structure::{strongly_connected_components, Pattern};

use crate::output::{usage, CliError as Error};

fn rr(e: impl std::fmt::Display) -> Error {
    usage(format!("rerun: {e}"))
}

/// A palette of distinguishable colours for blocks.
fn block_color(b: usize) -> rerun::Color {
    const P: [[u8; 3]; 10] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
        [188, 189, 34],
        [23, 190, 207],
    ];
    let c = P[b % P.len()];
    rerun::Color::from_rgb(c[0], c[1], c[2])
}

/// Logs the digraph of a square pattern (edge `j → i` for `a_ij ≠ 0`, self-loops omitted) with
/// nodes coloured by strongly connected block, plus optional input nodes.
fn log_digraph(
    rec: &rerun::RecordingStream,
    entity: &str,
    a: &Pattern,
    b: Option<&Pattern>,
    positions: &[(f32, f32)],
) -> Result<(), Error> {
    let n = a.nrows();
    let scc = strongly_connected_components(a, &Default::default())?;
    let mut ids: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
    let mut labels = ids.clone();
    let mut colors: Vec<rerun::Color> = (0..n).map(|i| block_color(scc.block_of[i])).collect();
    let mut edges: Vec<(String, String)> = a
        .entries()
        .filter(|(i, j)| i != j)
        .map(|(i, j)| (format!("x{}", j + 1), format!("x{}", i + 1)))
        .collect();
    if let Some(b) = b {
        for k in 0..b.ncols() {
            ids.push(format!("u{}", k + 1));
            labels.push(format!("u{}", k + 1));
            colors.push(rerun::Color::from_rgb(0, 0, 0));
        }
        edges.extend(
            b.entries()
                .map(|(i, k)| (format!("u{}", k + 1), format!("x{}", i + 1))),
        );
    }
    rec.log(
        entity,
        &rerun::GraphNodes::new(ids.iter().map(String::as_str))
            .with_labels(labels.iter().map(String::as_str))
            .with_colors(colors)
            .with_positions(positions.iter().copied()),
    )
    .map_err(rr)?;
    rec.log(
        entity,
        &rerun::GraphEdges::new(edges.iter().map(|(s, t)| (s.as_str(), t.as_str())))
            .with_directed_edges(),
    )
    .map_err(rr)?;
    Ok(())
}

/// Writes `path` (.rrd) with the report's digraphs and `figures` ([`log_figures`]): Fig. 3 (the 16 × 16 K of Table I, nodes
/// coloured by the seven blocks of Table II, 1-based labels as in the report) and Fig. 5.5 (the
/// 26-state Hoop/Column pair of eq 5.4 with the 13 actuators of Table 5.1, threshold 1e-5).
///
/// # Errors
/// rerun I/O errors, or the report data failing to load.
pub fn log_report_digraphs(
    path: &std::path::Path,
    figures: &[flexspace::report::figures::Figure],
) -> Result<(), Error> {
    let rec = rerun::RecordingStreamBuilder::new("flexspace_reproduce")
        .save(path)
        .map_err(rr)?;
    let k = table1_k()?;
    let trip = flexspace::io::triplets(k.as_ref());
    let kp = Pattern::from_triplets(16, 16, &trip, 0.0)?;
    let circle: Vec<(f32, f32)> = (0..16)
        .map(|i| {
            let t = i as f32 / 16.0 * std::f32::consts::TAU;
            (300.0 * t.cos(), 300.0 * t.sin())
        })
        .collect();
    log_digraph(&rec, "fig3_table1_K", &kp, None, &circle)?;
    let phi = table5_2_matrix()?;
    let (a, b) = modal_pattern(&phi, HOOP_COLUMN_RIGID_MODES, V3_ZERO_TOL)?;
    let m = phi.nrows();
    let mut pos: Vec<(f32, f32)> = (0..m).map(|i| (i as f32 * 80.0, 0.0)).collect();
    pos.extend((0..m).map(|i| (i as f32 * 80.0, 200.0)));
    pos.extend((0..b.ncols()).map(|k| (k as f32 * 80.0, 400.0)));
    log_digraph(&rec, "fig5_5_hoop_column", &a, Some(&b), &pos)?;
    log_figures(&rec, figures)?;
    log_pole_maps(&rec, &flexspace::report::control::pole_maps()?)?;
    rec.flush_blocking().map_err(rr)?;
    Ok(())
}

/// Logs the report's figures (as computed by [`flexspace::report::figures::chapter4_figures`]) to
/// `rec`: each series as a scalar time series `fig_id/panel_k/series_label` on a sequence
/// timeline `<fig_id>_x` whose steps are the series' points in order (the x values, e.g. the
/// incidence angle in degrees, are logged beside as `…/x`).
///
/// # Errors
/// rerun I/O errors.
pub fn log_figures(
    rec: &rerun::RecordingStream,
    figures: &[flexspace::report::figures::Figure],
) -> Result<(), Error> {
    for f in figures {
        let timeline = rerun::TimelineName::try_new(format!("{}_x", f.id)).map_err(rr)?;
        for (k, p) in f.panels.iter().enumerate() {
            for s in &p.series {
                let label: String = s
                    .label
                    .chars()
                    .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                    .collect();
                let entity = format!("{}/panel_{k}/{label}", f.id);
                for (i, &(x, y)) in s.points.iter().enumerate() {
                    rec.set_time_sequence(timeline, i as i64);
                    rec.log(entity.as_str(), &rerun::Scalars::single(y))
                        .map_err(rr)?;
                    rec.log(format!("{entity}/x"), &rerun::Scalars::single(x))
                        .map_err(rr)?;
                }
            }
        }
    }
    Ok(())
}

/// Logs pole maps (open vs closed loop) as 2-D points (x = Re λ, y = Im λ) under
/// `poles/<id>/open_loop` (grey crosses' stand-in: small grey points) and
/// `poles/<id>/closed_loop` (larger coloured points), with the title as a text log.
///
/// # Errors
/// rerun I/O errors.
pub fn log_pole_maps(
    rec: &rerun::RecordingStream,
    maps: &[flexspace::report::control::PoleMap],
) -> Result<(), Error> {
    for (k, m) in maps.iter().enumerate() {
        let pts = |v: &[faer::c64]| -> Vec<(f32, f32)> {
            v.iter().map(|z| (z.re as f32, z.im as f32)).collect()
        };
        rec.log(
            format!("poles/{}/open_loop", m.id),
            &rerun::Points2D::new(pts(&m.open_loop))
                .with_radii([0.02f32])
                .with_colors([rerun::Color::from_rgb(127, 127, 127)]),
        )
        .map_err(rr)?;
        rec.log(
            format!("poles/{}/closed_loop", m.id),
            &rerun::Points2D::new(pts(&m.closed_loop))
                .with_radii([0.04f32])
                .with_colors([block_color(k)]),
        )
        .map_err(rr)?;
        rec.log(
            format!("poles/{}/title", m.id),
            &rerun::TextDocument::new(m.title.clone()),
        )
        .map_err(rr)?;
    }
    Ok(())
}

/// Logs a simulation's time series to a new recording at `path`: each state column as a scalar
/// series `simulation/<name>/<column>` on the sequence timeline `tau_step` (output index), with
/// τ itself logged as `simulation/<name>/tau`.
///
/// # Errors
/// rerun I/O errors.
pub fn log_simulation(
    path: &std::path::Path,
    name: &str,
    sim: &flexspace::orbit::scenario::SimulationOutcome,
) -> Result<(), Error> {
    let rec = rerun::RecordingStreamBuilder::new("flexspace_simulate")
        .save(path)
        .map_err(rr)?;
    let timeline = rerun::TimelineName::try_new("tau_step").map_err(rr)?;
    let base = if name.is_empty() { "scenario" } else { name };
    let d = sim.columns.len();
    for (i, &t) in sim.tau.iter().enumerate() {
        rec.set_time_sequence(timeline, i as i64);
        rec.log(format!("simulation/{base}/tau"), &rerun::Scalars::single(t))
            .map_err(rr)?;
        for (k, c) in sim.columns.iter().enumerate() {
            rec.log(
                format!("simulation/{base}/{c}"),
                &rerun::Scalars::single(sim.states[i * d + k]),
            )
            .map_err(rr)?;
        }
    }
    rec.flush_blocking().map_err(rr)?;
    Ok(())
}

/// The largest side of the points' bounding box (1 when they coincide): the length the
/// displayed mode shapes are scaled to.
fn extent(points: &[[f64; 3]]) -> f64 {
    let mut e = 0.0_f64;
    for a in 0..3 {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x[a]), h.max(x[a]))
            });
        e = e.max(hi - lo);
    }
    if e > 0.0 {
        e
    } else {
        1.0
    }
}

/// A blue → yellow ramp (viridis-like end points) for a value in [0, 1].
fn ramp(t: f64) -> rerun::Color {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    rerun::Color::from_rgb(lerp(68.0, 253.0), lerp(1.0, 231.0), lerp(84.0, 37.0))
}

/// Logs a lumped-mass modal model to a new recording at `path`: `model/points` (the grid points,
/// coloured and sized by mass, labelled with their grid ids), and for each mode n
/// `model/mode_<n>/displaced` (the points displaced by the mode's translations, scaled so the
/// largest displacement is 10 % of the model's extent) with `model/mode_<n>/motion` arrows from
/// the rest position. Modes are 0-based.
///
/// # Errors
/// rerun I/O errors; shapes that do not fit the points.
pub fn log_modal_points(
    path: &std::path::Path,
    grids: &[String],
    points: &flexspace::coupling::MassPoints,
    shapes: &flexspace::coupling::ModeShapes,
) -> Result<(), Error> {
    let k = points.coords.len();
    if shapes.phi.nrows() != 3 * k {
        return Err(usage(format!(
            "rerun: {} shape rows for {k} points",
            shapes.phi.nrows()
        )));
    }
    let rec = rerun::RecordingStreamBuilder::new("flexspace_coupling")
        .save(path)
        .map_err(rr)?;
    let pos: Vec<[f32; 3]> = points
        .coords
        .iter()
        .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32])
        .collect();
    let (lo, hi) = points
        .masses
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(l, h), &m| (l.min(m), h.max(m)));
    let extent = extent(&points.coords);
    let t = |m: f64| if hi > lo { (m - lo) / (hi - lo) } else { 0.5 };
    rec.log_static(
        "model/points",
        &rerun::Points3D::new(pos.iter().copied())
            .with_colors(points.masses.iter().map(|&m| ramp(t(m))))
            .with_radii(
                points
                    .masses
                    .iter()
                    .map(|&m| (0.005 * extent * (0.5 + t(m))) as f32),
            )
            .with_labels(grids.iter().map(String::as_str)),
    )
    .map_err(rr)?;
    for n in 0..shapes.count() {
        let u: Vec<[f64; 3]> = (0..k)
            .map(|i| {
                [
                    shapes.phi[(3 * i, n)],
                    shapes.phi[(3 * i + 1, n)],
                    shapes.phi[(3 * i + 2, n)],
                ]
            })
            .collect();
        let big = u
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .fold(0.0, f64::max);
        let s = if big > 0.0 { 0.1 * extent / big } else { 0.0 };
        let vec: Vec<[f32; 3]> = u
            .iter()
            .map(|v| [(s * v[0]) as f32, (s * v[1]) as f32, (s * v[2]) as f32])
            .collect();
        let moved: Vec<[f32; 3]> = pos
            .iter()
            .zip(&vec)
            .map(|(p, v)| [p[0] + v[0], p[1] + v[1], p[2] + v[2]])
            .collect();
        rec.log_static(
            format!("model/mode_{n}/displaced"),
            &rerun::Points3D::new(moved).with_radii([(0.004 * extent) as f32]),
        )
        .map_err(rr)?;
        rec.log_static(
            format!("model/mode_{n}/motion"),
            &rerun::Arrows3D::from_vectors(vec).with_origins(pos.iter().copied()),
        )
        .map_err(rr)?;
    }
    rec.flush_blocking().map_err(rr)?;
    Ok(())
}

/// The (node, node) pairs of a model's frames and bars, drawn as lines.
fn element_edges(model: &flexspace::fe::FeModel) -> Vec<[usize; 2]> {
    model
        .frames
        .iter()
        .map(|f| f.nodes)
        .chain(model.bars.iter().map(|b| b.nodes))
        .collect()
}

/// Logs a finite-element model and its modes to a new recording at `path`: `fe/structure` (the
/// elements as lines, at rest), and for each mode n on the sequence timeline `phase` (32 steps
/// over one period) `fe/mode_<n>` — the elements displaced by `sin(2π k/32)` times the mode's
/// translations, scaled so the largest is 10 % of the model's extent — with its frequency as a
/// text label. Modes are 0-based.
///
/// # Errors
/// rerun I/O errors; shapes that do not fit the model.
pub fn log_fe_modes(
    path: &std::path::Path,
    model: &flexspace::fe::FeModel,
    shapes: &faer::Mat<f64>,
    frequencies: &[f64],
) -> Result<(), Error> {
    let n = model.nodes.len();
    if shapes.nrows() != 6 * n || shapes.ncols() != frequencies.len() {
        return Err(usage(format!(
            "rerun: {} x {} shapes for {n} nodes and {} modes",
            shapes.nrows(),
            shapes.ncols(),
            frequencies.len()
        )));
    }
    let rec = rerun::RecordingStreamBuilder::new("flexspace_fe")
        .save(path)
        .map_err(rr)?;
    let edges = element_edges(model);
    let extent = extent(&model.nodes);
    let strips = |disp: &dyn Fn(usize) -> [f64; 3]| -> Vec<Vec<[f32; 3]>> {
        edges
            .iter()
            .map(|e| {
                e.iter()
                    .map(|&i| {
                        let d = disp(i);
                        let x = model.nodes[i];
                        [
                            (x[0] + d[0]) as f32,
                            (x[1] + d[1]) as f32,
                            (x[2] + d[2]) as f32,
                        ]
                    })
                    .collect()
            })
            .collect()
    };
    rec.log_static(
        "fe/structure",
        &rerun::LineStrips3D::new(strips(&|_| [0.0; 3])),
    )
    .map_err(rr)?;
    let timeline = rerun::TimelineName::try_new("phase").map_err(rr)?;
    const STEPS: usize = 32;
    for (m, w) in frequencies.iter().enumerate() {
        let big = (0..n)
            .map(|i| {
                (0..3)
                    .map(|d| shapes[(6 * i + d, m)].powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max);
        let scale = if big > 0.0 { 0.1 * extent / big } else { 0.0 };
        for k in 0..STEPS {
            rec.set_time_sequence(timeline, k as i64);
            let s = scale * (std::f64::consts::TAU * k as f64 / STEPS as f64).sin();
            let disp = |i: usize| {
                [
                    s * shapes[(6 * i, m)],
                    s * shapes[(6 * i + 1, m)],
                    s * shapes[(6 * i + 2, m)],
                ]
            };
            rec.log(
                format!("fe/mode_{m}"),
                &rerun::LineStrips3D::new(strips(&disp)),
            )
            .map_err(rr)?;
        }
        rec.log_static(
            format!("fe/mode_{m}/label"),
            &rerun::TextDocument::new(format!("mode {m}: omega = {w:.6e} rad/s")),
        )
        .map_err(rr)?;
    }
    rec.flush_blocking().map_err(rr)?;
    Ok(())
}

/// Logs a closed-loop run ([`flexspace::closed_loop::run`]): the structure deformed at each output
/// (displacements magnified so that the peak is a tenth of the structure's extent; at most 600
/// frames), the largest grid translation and every actuator force, on one `time` timeline (the
/// output index; the time in seconds is logged as `closed_loop/t`).
///
/// # Errors
/// Recording errors; shapes that do not match the model.
pub fn log_closed_loop(
    path: &std::path::Path,
    st: &flexspace::closed_loop::Structure,
    r: &flexspace::closed_loop::ClosedLoopOutcome,
) -> Result<(), Error> {
    let model = &st.model;
    let n = model.nodes.len();
    let nm = st.frequencies.len();
    if st.shapes.nrows() != 6 * n || st.shapes.ncols() != nm {
        return Err(usage(format!(
            "rerun: {} x {} shapes for {n} nodes and {nm} modes",
            st.shapes.nrows(),
            st.shapes.ncols()
        )));
    }
    let rec = rerun::RecordingStreamBuilder::new("flexspace_closed_loop")
        .save(path)
        .map_err(rr)?;
    let edges = element_edges(model);
    let ext = extent(&model.nodes);
    let mag = if r.peak_displacement > 0.0 {
        0.1 * ext / r.peak_displacement
    } else {
        0.0
    };
    let timeline = rerun::TimelineName::try_new("time").map_err(rr)?;
    let stride = r.t.len().div_ceil(600).max(1);
    for (i, x) in r.states.iter().enumerate() {
        rec.set_time_sequence(timeline, i as i64);
        rec.log("closed_loop/t", &rerun::Scalars::single(r.t[i]))
            .map_err(rr)?;
        rec.log(
            "closed_loop/max_displacement",
            &rerun::Scalars::single(r.displacement[i]),
        )
        .map_err(rr)?;
        for (a, f) in r.actuators.iter().zip(&r.forces[i]) {
            rec.log(
                format!("closed_loop/force/{}", a.replace(':', "_")),
                &rerun::Scalars::single(*f),
            )
            .map_err(rr)?;
        }
        if i % stride != 0 {
            continue;
        }
        let disp = |node: usize| -> [f32; 3] {
            let mut p = [0f32; 3];
            for (a, v) in p.iter_mut().enumerate() {
                let d: f64 = (0..nm).map(|k| st.shapes[(6 * node + a, k)] * x[k]).sum();
                *v = (model.nodes[node][a] + mag * d) as f32;
            }
            p
        };
        let strips: Vec<Vec<[f32; 3]>> =
            edges.iter().map(|e| vec![disp(e[0]), disp(e[1])]).collect();
        rec.log("closed_loop/structure", &rerun::LineStrips3D::new(strips))
            .map_err(rr)?;
    }
    rec.flush_blocking().map_err(rr)?;
    Ok(())
}
