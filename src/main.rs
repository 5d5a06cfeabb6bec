//! The `flexspace` command line: argument parsing and output formatting only.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `writeln!` into the output buffer (writing to a `String` cannot fail).
macro_rules! outln {
    ($o:expr, $($t:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($o, $($t)*);
    }};
}
use flexspace::report::{format_table, reproduce_all, Status};
use flexspace::Error;

#[derive(Parser)]
#[command(
    name = "flexspace",
    version,
    about = "Verified kernels for large flexible space structures (NASA CR-169360)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Recompute every published number implemented so far, beside the published value.
    Reproduce {
        /// Print the records as a JSON array.
        #[arg(long)]
        json: bool,
        /// Log the report's digraphs, Chapter IV curves and Chapter II pole maps to a rerun recording (needs the
        /// `rerun` feature).
        #[arg(long, value_name = "FILE.rrd")]
        rerun: Option<PathBuf>,
        /// Write the curves of Figs 4.2-4.8 and the time responses of Figs 4.11-4.14, 4.16 as SVG
        /// files (one per figure) into DIR.
        #[arg(long, value_name = "DIR")]
        plots: Option<PathBuf>,
    },
    /// Structural analysis of a system matrix: blocks, term rank, reachability, minimum inputs.
    Structure {
        /// The state matrix A (Matrix Market).
        a: PathBuf,
        /// The input matrix B (Matrix Market, n rows).
        #[arg(long)]
        inputs: Option<PathBuf>,
        /// Entries with |a| <= T count as zero.
        #[arg(
            long,
            default_value_t = 0.0,
            value_name = "T",
            allow_hyphen_values = true
        )]
        zero_tol: f64,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Characteristic polynomial det(lambda I - A), monic, highest degree first.
    Charpoly {
        /// The matrix (Matrix Market).
        a: PathBuf,
        /// leverrier (O(n^4), exact on small integer matrices), hessenberg (O(n^3), stable), eig.
        #[arg(long, value_enum, default_value_t = MethodArg::Hessenberg)]
        method: MethodArg,
        /// Run the kernel this many times and report the fastest (warm timing, for benchmarks).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=10000))]
        repeat: u32,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Numerical controllability of (A, B): staircase verdict, Kalman rank, PBH margins and a
    /// distance-to-uncontrollability estimate.
    Controllability {
        /// The state matrix A (Matrix Market, n x n).
        #[arg(long)]
        a: PathBuf,
        /// The input matrix B (Matrix Market, n x m).
        #[arg(long)]
        b: PathBuf,
        /// Skip the O(n^4) PBH margins and distance estimate.
        #[arg(long)]
        no_pbh: bool,
        /// List every rank decision of the staircase, not only the close ones.
        #[arg(long)]
        all_decisions: bool,
        /// Also time the bare staircase (best of runs totalling 0.2 s), for side-by-side
        /// comparisons with SLICOT.
        #[arg(long)]
        time_staircase: bool,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// A free-free uniform beam mode: its root beta L, symmetry and shape samples (Ch. IV).
    Beam {
        /// Elastic mode number (1, 2, ...).
        #[arg(long)]
        mode: usize,
        /// Number of equally spaced sample points on [0, 1] (at least 2).
        #[arg(long, default_value_t = 11)]
        points: usize,
        /// Normalise to unit deflection at xi = 0 instead of unit modal mass.
        #[arg(long)]
        unit_tip: bool,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// The stabilizing solution X of the continuous algebraic Riccati equation (Ch. II section IV).
    Care {
        #[command(flatten)]
        files: flexspace::app::RiccatiFiles,
        /// sign (matrix sign function + Newton refinement), newton (Newton-Kleinman) or schur
        /// (Laub's ordered Schur form + Newton refinement).
        #[arg(long, value_enum, default_value_t = CareMethodArg::Sign)]
        method: CareMethodArg,
        /// Write X to this Matrix Market file instead of printing it.
        #[arg(long)]
        out: Option<PathBuf>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// LQR gain from the continuous Riccati equation, or gains with a prescribed degree of
    /// stability (Ch. II section IV eq 7, ORACLS pole clustering).
    Lqr {
        #[command(flatten)]
        files: flexspace::app::RiccatiFiles,
        /// Prescribed degree of stability: every closed-loop eigenvalue left of -alpha.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        alpha: f64,
        /// Newton-Kleinman with line search (ORACLS's method) instead of the sign function.
        #[arg(long)]
        newton: bool,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// State feedback K placing the eigenvalues of A - BK (robust KNV method, or Ackermann's
    /// formula for one input).
    Place {
        /// The state matrix A (Matrix Market, n x n).
        #[arg(long)]
        a: PathBuf,
        /// The input matrix B (Matrix Market, n x m).
        #[arg(long)]
        b: PathBuf,
        /// The poles: one `re im` pair a line (`re` alone for a real pole; `#` comments).
        #[arg(long)]
        poles: PathBuf,
        /// knv (robust, any number of inputs) or ackermann (one input, small problems).
        #[arg(long, value_enum, default_value_t = PlaceMethodArg::Knv)]
        method: PlaceMethodArg,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Rigid/flexible coupling coefficients H and L of a lumped-mass modal model (Ch. VI, eqs
    /// 6.12-6.13).
    Coupling {
        /// Mode shapes: NASTRAN punch (.pch), modal CSV (grid,dof,<modes>) or Matrix Market
        /// (.mtx: 6 rows per grid, ids on '% grids:' lines; without ids, 3 or 6 rows per point
        /// in the order of the masses file).
        modes: PathBuf,
        /// Points and masses: CSV with the columns grid, mass and x,y,z or r,theta,z
        /// (cylindrical, theta in degrees). Required: H and L are sums over the lumped masses
        /// at their coordinates, which no mode-shape file carries.
        #[arg(long)]
        masses: Option<PathBuf>,
        /// Punch files: read only this subcase.
        #[arg(long)]
        subcase: Option<u32>,
        /// Log the grid points (coloured by mass) and each mode shape to a rerun recording
        /// (needs the `rerun` feature).
        #[arg(long, value_name = "FILE.rrd")]
        rerun: Option<PathBuf>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// The lowest modes of a 3-D frame/bar finite-element model (TOML), optionally written as a
    /// NASTRAN punch file for `actuators` and `coupling`.
    Fe {
        /// The model: [[node]], [[section]], [[frame]], [[bar]], [[mass_point]], [[support]].
        model: PathBuf,
        /// How many of the lowest modes.
        #[arg(long, default_value_t = 12)]
        modes: usize,
        /// Write the modes as a NASTRAN punch file.
        #[arg(long, value_name = "OUT.pch")]
        pch: Option<PathBuf>,
        /// Log the structure and each mode animated over a period to a rerun recording (needs
        /// the `rerun` feature).
        #[arg(long, value_name = "FILE.rrd")]
        rerun: Option<PathBuf>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// The Hoop/Column-like frame model (report geometry and Table 6.1 masses, assumed
    /// stiffness): its modes named as Fig. 5.3 names them, written as a punch file and run
    /// through `actuators` (Table 5.1) and `coupling`, and the section V.3 study on 13 modes.
    HoopColumn {
        /// A TOML file overriding the model's assumptions (`--print-spec` prints the defaults).
        #[arg(long, value_name = "FILE.toml")]
        spec: Option<PathBuf>,
        /// Print the default assumptions as TOML and exit.
        #[arg(long)]
        print_spec: bool,
        /// How many of the lowest modes (at least 13).
        #[arg(long, default_value_t = 34)]
        modes: usize,
        /// Keep the punch file and the masses CSV in this directory.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Log the structure and each mode animated over a period to a rerun recording (needs
        /// the `rerun` feature).
        #[arg(long, value_name = "FILE.rrd")]
        rerun: Option<PathBuf>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// The Fig. 1 chain: a structure's modes, an LQR on the first r, the full model simulated
    /// under a disturbance; settling, peak force and impulse per actuator, spillover.
    ClosedLoop {
        /// The scenario (TOML): [model], [controller], [disturbance], [simulation].
        scenario: PathBuf,
        /// Write t, the largest grid translation and every actuator force as CSV.
        #[arg(long, value_name = "OUT.csv")]
        csv: Option<PathBuf>,
        /// Log the structure's motion and the forces over time to a rerun recording (needs the
        /// `rerun` feature).
        #[arg(long, value_name = "FILE.rrd")]
        rerun: Option<PathBuf>,
        /// JSON output (without the time histories).
        #[arg(long)]
        json: bool,
    },
    /// phi^T B_c of actuators at (grid, dof) and the structural and numerical controllability of
    /// the modal model (Ch. V eqs 5.3-5.4, section V.3).
    Actuators {
        /// Modal data: NASTRAN punch (.pch), modal CSV with an 'omega' row, or Matrix Market
        /// with '% grids:' and '% omega:' lines.
        modes: PathBuf,
        /// An actuator GRID:DOF (DOF 1-6 or T1..R3), e.g. --actuator 128:2; repeat for more.
        #[arg(long = "actuator", value_name = "GRID:DOF", required = true)]
        actuators: Vec<String>,
        /// Entries of phi^T B_c with |value| <= T count as zero in the structural test (the
        /// report's threshold, section V.3).
        #[arg(
            long,
            default_value_t = 1e-5,
            value_name = "T",
            allow_hyphen_values = true
        )]
        zero_tol: f64,
        /// Punch files: read only this subcase.
        #[arg(long)]
        subcase: Option<u32>,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Run an orbital pitch simulation described by a TOML scenario (Ch. IV sections IV.4-IV.5).
    Simulate {
        /// The scenario file (see scenarios/*.toml).
        file: PathBuf,
        /// Write the time series to this CSV file (tau, [t_s,] state columns).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Log the time series to a rerun recording (needs the `rerun` feature).
        #[arg(long, value_name = "FILE.rrd")]
        rerun: Option<PathBuf>,
        /// JSON output (the series included unless --csv is given).
        #[arg(long)]
        json: bool,
    },
    /// Solar radiation force and moment on a deflected free-free beam (Ch. IV, eqs 4.2-4.15).
    Solar {
        /// Beam length l (m).
        #[arg(long, allow_hyphen_values = true)]
        length: f64,
        /// Elastic mode of the deflected shape (1, 2, ...); repeat for a sum of modes.
        #[arg(long, required = true)]
        mode: Vec<usize>,
        /// Deflection at xi = 0 (m) of the corresponding --mode; repeat once per mode.
        #[arg(long, required = true, allow_hyphen_values = true)]
        tip_deflection: Vec<f64>,
        /// Incidence angle (degrees) between the undeflected beam's normal and the sunlight.
        #[arg(long, allow_hyphen_values = true)]
        incidence: f64,
        /// Reflectivity in [0, 1] (0 absorbing, 1 specular reflecting).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        reflectivity: f64,
        /// Radiation pressure h0 (N/m^2); the report's 4.64e-6 by default.
        #[arg(long, default_value_t = flexspace::solar::H0_REPORT, allow_hyphen_values = true)]
        h0: f64,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Eigenvalues of a square matrix by its strongly connected blocks.
    Eig {
        /// The matrix (Matrix Market).
        a: PathBuf,
        /// Entries with |a| <= T count as zero when finding the blocks.
        #[arg(
            long,
            default_value_t = 0.0,
            value_name = "T",
            allow_hyphen_values = true
        )]
        zero_tol: f64,
        /// JSON output.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
enum PlaceMethodArg {
    Knv,
    Ackermann,
}

#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
enum CareMethodArg {
    Sign,
    Newton,
    Schur,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum MethodArg {
    Leverrier,
    Hessenberg,
    Eig,
}

impl From<MethodArg> for flexspace::linalg::CharpolyMethod {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Leverrier => Self::Leverrier,
            MethodArg::Hessenberg => Self::Hessenberg,
            MethodArg::Eig => Self::Eig,
        }
    }
}

fn print_closed_loop(out: &mut String, r: &flexspace::closed_loop::ClosedLoopResult) {
    outln!(
        out,
        "{} modes ({} rigid), LQR on the first {} with {} actuators, sensing {}: CARE residual {:.1e}; {} outputs by {}",
        r.modes,
        r.rigid,
        r.retained,
        r.actuators.len(),
        r.sensing,
        r.care_residual,
        r.t.len(),
        r.method
    );
    outln!(
        out,
        "peak grid translation {:.4e} m at t = {:.2} s; at the end {:.4e} m; settling ({}): {}",
        r.peak_displacement,
        r.peak_time,
        r.final_displacement,
        "largest grid translation within the band for good",
        r.settling_time
            .map_or("not within the duration".to_string(), |t| format!(
                "{t:.2} s"
            ))
    );
    if let Some(t) = r.unstable_stop {
        outln!(
            out,
            "UNSTABLE closed loop (spillover): simulated to t = {t:.2} s only, where the fastest growing mode has grown by 10^6"
        );
    }
    outln!(out, "actuator        peak force   total impulse   net impulse   (N, N s; N m, N m s for torquers)");
    for d in &r.demand {
        outln!(
            out,
            "  {:<10} {:>13.4e} {:>14.4e} {:>13.4e}",
            d.actuator,
            d.peak,
            d.total_impulse,
            d.net_impulse
        );
    }
    outln!(
        out,
        "spillover: {} residual modes; destabilised {:?}; less damped than open loop {:?} (0-based); largest real part {:.3e}",
        r.residual_modes.len(),
        r.destabilised,
        r.less_damped,
        r.max_real_part
    );
    for m in &r.residual_modes {
        outln!(
            out,
            "  mode {:>2}: open-loop zeta {:.4}, closed-loop least damped pole {:.4e} {:+.4e}i, zeta {:.4}",
            m.mode,
            m.open_loop_damping,
            m.closed_loop[0],
            m.closed_loop[1],
            m.closed_loop_damping
        );
    }
}

fn print_hoop_column(out: &mut String, s: &flexspace::app::HoopColumnSummary) {
    let set = |v: &[usize]| {
        v.iter()
            .map(|k| (k + 1).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    outln!(
        out,
        "Hoop/Column-like model (geometry and Table 6.1 masses from the report, stiffness assumed): {} nodes, {} elements, {:.1} kg; assembly {:.1} ms, {} modes in {:.1} ms (largest residual {:.1e}); rigid-body modes computed at omega <= {:.1e} rad/s, replaced by the canonical basis (outside their span by {:.1e})",
        s.nodes,
        s.elements,
        s.total_mass_kg,
        s.timings_ms[0],
        s.modes.len(),
        s.timings_ms[1],
        s.max_residual,
        s.rigid_computed.iter().fold(0.0_f64, |a, &b| a.max(b)),
        s.rigid_span_error
    );
    outln!(
        out,
        "mode (1-based, as the report)  omega (rad/s)   f (Hz)  name                              torsion  x-z    y-z    axial  deform  dominant group"
    );
    for c in &s.modes {
        outln!(
            out,
            "{:>4} {:>14.6} {:>10.5}  {:<34} {:>6.2} {:>6.2} {:>6.2} {:>6.2} {:>6.2}  {}",
            c.mode + 1,
            c.frequency,
            c.frequency / std::f64::consts::TAU,
            c.label,
            c.torsion,
            c.xz_plane,
            c.yz_plane,
            c.axial,
            c.deformation,
            c.dominant_group
        );
    }
    outln!(
        out,
        "the report's mode list (Fig. 5.3, 1-based) beside the model's:"
    );
    for c in &s.comparison {
        outln!(
            out,
            "  report mode {:>2} {:<24} model: {}",
            c.report_mode + 1,
            c.report_label,
            match (c.model_mode, c.model_frequency) {
                (Some(k), Some(w)) => format!(
                    "mode {} ({w:.4} rad/s){}",
                    k + 1,
                    if c.same_position {
                        ", same position"
                    } else {
                        ""
                    }
                ),
                _ => format!("not among the first {} modes", s.modes.len()),
            }
        );
    }
    let a = &s.actuators;
    outln!(
        out,
        "actuators (Table 5.1, all 13) on the {} modes of the punch file: structural {}, numerical {} (margin {:.3e}, weakest modes {:?} 0-based)",
        a.modes,
        if a.structural.controllable { "controllable" } else { "NOT controllable" },
        if a.numerical.controllable { "controllable" } else { "NOT controllable" },
        a.numerical.margin,
        a.numerical.weakest_modes
    );
    let st = &s.study;
    outln!(
        out,
        "section V.3 on the first {} modes: minimum {} actuators (the report: 6), {} minimum sets; the best by numerical margin (1-based):",
        st.modes,
        st.min_count,
        st.count
    );
    for b in &st.best {
        outln!(
            out,
            "  ({}) margin {:.3e}, weakest modes {:?} (0-based)",
            set(&b.set),
            b.margin,
            b.weakest_modes
        );
    }
    for b in &st.report_sets {
        outln!(
            out,
            "  the report's set ({}): structural {}, numerical {} (margin {:.3e})",
            set(&b.set),
            if b.structural {
                "controllable"
            } else {
                "NOT controllable"
            },
            if b.numerical {
                "controllable"
            } else {
                "NOT controllable"
            },
            b.margin
        );
    }
    let c = &s.coupling;
    outln!(
        out,
        "coupling: {} points matched by {}, total mass {:.1} kg, centre of mass ({:.3}, {:.3}, {:.3}) m; strongest intra-modal couplings:",
        c.points,
        c.matched_by,
        c.total_mass,
        c.center[0],
        c.center[1],
        c.center[2]
    );
    for e in c.largest_intermodal.iter().take(5) {
        outln!(out, "  {}", serde_json::to_string(e).unwrap_or_default());
    }
    for f in &s.files {
        outln!(out, "wrote {f}");
    }
}

fn json<T: serde::Serialize>(v: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(v).map_err(|e| Error::Usage(format!("JSON output failed: {e}")))
}

fn run(cli: Cli, out: &mut String) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Reproduce {
            json: as_json,
            rerun,
            plots,
        } => {
            let records = reproduce_all()?;
            if plots.is_some() || rerun.is_some() {
                let mut figures = flexspace::report::figures::chapter4_figures()?;
                figures.extend(flexspace::report::figures::chapter4_time_figures()?);
                figures.extend(flexspace::report::figures::hoop_column_figures()?);
                if let Some(dir) = plots {
                    let written = flexspace::plot::write_svgs(&figures, &dir)?;
                    for p in written {
                        eprintln!("wrote {}", p.display());
                    }
                }
                if let Some(path) = rerun {
                    log_rerun(&path, &figures)?;
                }
            }
            if as_json {
                outln!(out, "{}", json(&records)?);
            } else {
                out.push_str(&format_table(&records));
            }
            let failed = records.iter().any(|r| r.status == Status::Fail);
            Ok(if failed {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            })
        }
        Command::Structure {
            a,
            inputs,
            zero_tol,
            json: as_json,
        } => {
            let s = flexspace::app::structure_summary(&a, inputs.as_deref(), zero_tol)?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(out, "n = {}, nnz = {}", s.n, s.nnz);
                outln!(
                    out,
                    "term rank = {} (deficiency {})",
                    s.term_rank,
                    s.n - s.term_rank
                );
                let largest = s.blocks.iter().map(Vec::len).max().unwrap_or(0);
                outln!(
                    out,
                    "strongly connected blocks: {} (largest {largest}); states are 0-based",
                    s.blocks.len()
                );
                for (k, b) in s.blocks.iter().enumerate().take(20) {
                    outln!(out, "  block {k}: {b:?}");
                }
                if s.blocks.len() > 20 {
                    outln!(out, "  ... {} more (see --json)", s.blocks.len() - 20);
                }
                if let (Some(c), Some(u), Some(d)) = (
                    s.structurally_controllable,
                    &s.unreachable_states,
                    s.dilation_deficiency,
                ) {
                    outln!(
                        out,
                        "structurally controllable: {}",
                        if c { "yes" } else { "no" }
                    );
                    if !u.is_empty() {
                        outln!(out, "  unreachable states (0-based): {u:?}");
                    }
                    if d > 0 {
                        outln!(out, "  dilation: term rank [A B] falls {d} short of n");
                    }
                }
                outln!(
                    out,
                    "minimum inputs (each may drive any states): {}",
                    s.min_inputs
                );
                outln!(
                    out,
                    "minimum dedicated inputs (one state each): {}",
                    s.min_dedicated_inputs
                );
                outln!(
                    out,
                    "timings (ms): read {:.3}, scc {:.3}, term rank {:.3}{}, min dedicated {:.3}",
                    s.timings.read,
                    s.timings.scc,
                    s.timings.term_rank,
                    s.timings
                        .reachability
                        .map(|r| format!(", reachability {r:.3}"))
                        .unwrap_or_default(),
                    s.timings.min_dedicated_inputs
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Charpoly {
            a,
            method,
            repeat,
            json: as_json,
        } => {
            let s = flexspace::app::charpoly_summary(&a, method.into(), repeat)?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "det(lambda I - A), n = {}, method {:?}, coefficients highest degree first:",
                    s.n,
                    s.method
                );
                for (k, c) in s.coefficients.iter().enumerate() {
                    outln!(out, "  lambda^{:<4} {c:+.16e}", s.n - k);
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Controllability {
            a,
            b,
            no_pbh,
            all_decisions,
            time_staircase,
            json: as_json,
        } => {
            let s = flexspace::app::controllability_summary(
                &a,
                &b,
                !no_pbh,
                all_decisions,
                time_staircase,
            )?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "n = {}, m = {}: {} (controllable subspace {} of {}, from {})",
                    s.n,
                    s.m,
                    if s.controllable {
                        "controllable"
                    } else {
                        "NOT controllable"
                    },
                    s.controllable_dim,
                    s.n,
                    s.verdict_from
                );
                outln!(out, "stairs: {:?}", s.stairs);
                outln!(
                    out,
                    "Kalman rank (ill-conditioned, for comparison): {}",
                    s.kalman_rank
                );
                if let (Some(p), Some(d)) = (s.pbh_min_sv, s.distance_estimate) {
                    outln!(
                        out,
                        "PBH: min over eigenvalues of sigma_min[A - lambda I, B] = {p:.3e}"
                    );
                    outln!(out, "distance to uncontrollability <= {d:.3e} (local minimum near an eigenvalue)");
                }
                if !s.uncontrollable_eigenvalues.is_empty() {
                    outln!(out, "uncontrollable eigenvalues:");
                    for z in &s.uncontrollable_eigenvalues {
                        outln!(out, "  {:+.10e} {:+.10e}i", z[0], z[1]);
                    }
                }
                for d in &s.decisions {
                    outln!(
                        out,
                        "step {} (0-based): rank {}, threshold {:.3e}, singular values {:?}{}, arbiter {:?}",
                        d.step,
                        d.rank,
                        d.threshold,
                        d.singular_values,
                        if d.close { " (close)" } else { "" },
                        d.arbiter
                    );
                }
                outln!(
                    out,
                    "times (ms): read {:.2}, {}verdict {:.3}, Kalman {:.3}{}",
                    s.timings_ms.read,
                    s.timings_ms
                        .staircase
                        .map(|t| format!("bare staircase {t:.3}, "))
                        .unwrap_or_default(),
                    s.timings_ms.verdict,
                    s.timings_ms.kalman,
                    s.timings_ms
                        .pbh
                        .map(|t| format!(", PBH + distance {t:.1}"))
                        .unwrap_or_default()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Beam {
            mode,
            points,
            unit_tip,
            json: as_json,
        } => {
            let s = flexspace::app::beam_summary(mode, points, unit_tip)?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "free-free beam, elastic mode {} (1-based): beta L = {:.15}, {:?}, tip deflection {}",
                    s.mode,
                    s.beta_l,
                    s.symmetry,
                    s.tip_deflection
                );
                outln!(
                    out,
                    "{:>8} {:>22} {:>22} {:>22}",
                    "xi",
                    "phi",
                    "phi'",
                    "phi''"
                );
                for p in &s.samples {
                    outln!(
                        out,
                        "{:>8.4} {:>22.15e} {:>22.15e} {:>22.15e}",
                        p[0],
                        p[1],
                        p[2],
                        p[3]
                    );
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Care {
            files,
            method,
            out: out_file,
            json: as_json,
        } => {
            let s = flexspace::app::care_summary(
                &files,
                match method {
                    CareMethodArg::Sign => flexspace::app::RiccatiMethod::Sign,
                    CareMethodArg::Newton => flexspace::app::RiccatiMethod::Newton,
                    CareMethodArg::Schur => flexspace::app::RiccatiMethod::Schur,
                },
                out_file.as_deref(),
            )?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "CARE by {}: relative residual {:.2e}, {} iterations ({} sign, {} Newton)",
                    s.method,
                    s.residual_rel,
                    s.iterations,
                    s.sign_iterations,
                    s.newton_steps.len()
                );
                match (&s.x, &s.x_file) {
                    (Some(x), _) => {
                        outln!(out, "X:");
                        for row in x {
                            let r: Vec<String> = row.iter().map(|v| format!("{v:.12e}")).collect();
                            outln!(out, "  {}", r.join(" "));
                        }
                    }
                    (None, Some(f)) => outln!(out, "X written to {f}"),
                    _ => {}
                }
                outln!(out, "closed-loop eigenvalues:");
                for z in &s.closed_loop_eigenvalues {
                    outln!(out, "  {:.10e} {:+.10e}i", z[0], z[1]);
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Lqr {
            files,
            alpha,
            newton,
            json: as_json,
        } => {
            let s = flexspace::app::lqr_summary(
                &files,
                alpha,
                if newton {
                    flexspace::app::RiccatiMethod::Newton
                } else {
                    flexspace::app::RiccatiMethod::Sign
                },
            )?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "n = {}, m = {}, method {}, alpha = {}: relative residual {:.2e}, {} sign iterations, {} Newton steps",
                    s.n, s.m, s.method, s.alpha, s.solution.relative_residual, s.solution.sign_iterations, s.solution.newton_steps.len()
                );
                outln!(
                    out,
                    "closed-loop eigenvalues (max real part {:.6e}):",
                    s.max_real_part
                );
                for z in &s.solution.closed_loop_eigenvalues {
                    outln!(out, "  {:.10e} {:+.10e}i", z[0], z[1]);
                }
                outln!(out, "K (row per input, 0-based):");
                for row in &s.solution.k {
                    let r: Vec<String> = row.iter().map(|v| format!("{v:.10e}")).collect();
                    outln!(out, "  {}", r.join(" "));
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Place {
            a,
            b,
            poles,
            method,
            json: as_json,
        } => {
            let s =
                flexspace::app::place_summary(&a, &b, &poles, method == PlaceMethodArg::Ackermann)?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "n = {}, m = {}, method {}: {} sweeps, eigenvector condition {:.3e}, max pole error {:.2e} (tolerance {:.2e})",
                    s.n, s.m, s.placement.method, s.placement.sweeps, s.placement.eigenvector_condition, s.max_error, s.placement.tolerance
                );
                outln!(out, "requested -> achieved (sensitivity), 0-based:");
                for (i, (p, q)) in s
                    .placement
                    .requested
                    .iter()
                    .zip(&s.placement.achieved)
                    .enumerate()
                {
                    outln!(
                        out,
                        "  {i:>3}: {:.10e} {:+.10e}i -> {:.10e} {:+.10e}i ({:.2e})",
                        p[0],
                        p[1],
                        q[0],
                        q[1],
                        s.placement.sensitivities[i]
                    );
                }
                outln!(out, "K (row per input, 0-based):");
                for row in &s.placement.k {
                    let r: Vec<String> = row.iter().map(|v| format!("{v:.10e}")).collect();
                    outln!(out, "  {}", r.join(" "));
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Coupling {
            modes,
            masses,
            subcase,
            rerun,
            json: as_json,
        } => {
            let masses = masses.ok_or_else(|| {
                Error::Usage(format!(
                    "coupling {}: give --masses POINTS.csv (columns grid, mass and x,y,z or r,theta,z): H and L sum over the lumped masses at their coordinates, and neither a punch, CSV nor Matrix Market mode file carries them",
                    modes.display()
                ))
            })?;
            let mut opts = flexspace::io::modal::ModalReadOptions::default();
            opts.subcase = subcase;
            let s = flexspace::app::coupling_summary(&modes, &masses, &opts)?;
            if let Some(path) = rerun {
                log_modal_model(&path, &modes, &masses, &opts)?;
            }
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "{} mass points matched by {} ({} grids in the model, {} without mass), {} modes, total mass {}, centre of mass [{:.6e}, {:.6e}, {:.6e}]",
                    s.points,
                    s.matched_by,
                    s.model_grids,
                    s.massless_grids,
                    s.modes,
                    s.total_mass,
                    s.center[0],
                    s.center[1],
                    s.center[2]
                );
                for (n, h) in s.h.iter().enumerate() {
                    outln!(out, "H for mode {n} (0-based), rows x y z:");
                    for row in h {
                        outln!(out, "  {:.6e} {:.6e} {:.6e}", row[0], row[1], row[2]);
                    }
                }
                outln!(
                    out,
                    "largest intermodal L_ab(m n) (0-based; a, b: 0 = x, 1 = y, 2 = z):"
                );
                for e in &s.largest_intermodal {
                    outln!(
                        out,
                        "  m {} n {} a {} b {}: {:.6e}",
                        e.m,
                        e.n,
                        e.alpha,
                        e.beta,
                        e.value
                    );
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::ClosedLoop {
            scenario,
            csv,
            rerun,
            json: as_json,
        } => {
            let sc = flexspace::closed_loop::read_scenario(&scenario)?;
            let base = scenario
                .parent()
                .map(std::path::Path::to_path_buf)
                .unwrap_or_default();
            let st = flexspace::closed_loop::structure(&sc.model, &base)?;
            let r = flexspace::closed_loop::run(&sc, &st)?;
            if let Some(path) = &csv {
                let mut text = String::from("t,max_displacement");
                for a in &r.actuators {
                    text.push_str(&format!(",u_{}", a.replace(':', "_")));
                }
                text.push('\n');
                for (i, t) in r.t.iter().enumerate() {
                    text.push_str(&format!("{t},{:e}", r.displacement[i]));
                    for f in &r.forces[i] {
                        text.push_str(&format!(",{f:e}"));
                    }
                    text.push('\n');
                }
                flexspace::app::write_atomic(path, &text)?;
            }
            if let Some(path) = rerun {
                log_closed_loop(&path, &st, &r)?;
            }
            if as_json {
                let mut v = serde_json::to_value(&r)
                    .map_err(|e| Error::Usage(format!("JSON output failed: {e}")))?;
                if let Some(o) = v.as_object_mut() {
                    for k in ["t", "displacement", "forces"] {
                        o.remove(k);
                    }
                }
                outln!(out, "{}", json(&v)?);
            } else {
                print_closed_loop(out, &r);
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::HoopColumn {
            spec,
            print_spec,
            modes,
            out: dir,
            rerun,
            json: as_json,
        } => {
            if print_spec {
                let text = toml::to_string(&flexspace::fe::hoop_column::HoopColumnSpec::default())
                    .map_err(|e| Error::Usage(format!("spec: {e}")))?;
                outln!(out, "{text}");
                return Ok(ExitCode::SUCCESS);
            }
            let (s, run) =
                flexspace::app::hoop_column_summary(spec.as_deref(), modes, dir.as_deref())?;
            if let Some(path) = rerun {
                log_fe_modes(&path, &run.hc.model, &run.shapes, &run.frequencies)?;
            }
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                print_hoop_column(out, &s);
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Fe {
            model,
            modes,
            pch,
            rerun,
            json: as_json,
        } => {
            let run = flexspace::app::fe_run(&model, modes, pch.as_deref())?;
            if let Some(path) = rerun {
                log_fe_modes(
                    &path,
                    &run.model,
                    &run.shapes,
                    &run.summary.modes.frequencies,
                )?;
            }
            let s = run.summary;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "{} nodes, {} elements, {} active dof ({} inactive), total mass {:.6e} kg; assembly {:.1} ms, {} modes by {} in {:.1} ms (dimension {}, shift {:e})",
                    s.nodes,
                    s.elements,
                    s.active_dof,
                    s.inactive_dof.len(),
                    s.total_mass,
                    s.timings_ms[0],
                    s.modes.frequencies.len(),
                    s.modes.method,
                    s.timings_ms[1],
                    s.modes.dimension,
                    s.modes.shift
                );
                outln!(
                    out,
                    "mode (0-based)   omega (rad/s)      f (Hz)   relative residual"
                );
                for (i, w) in s.modes.frequencies.iter().enumerate() {
                    outln!(
                        out,
                        "{i:>6} {w:>18.9e} {:>12.6e} {:>10.2e}",
                        s.frequencies_hz[i],
                        s.modes.residuals[i]
                    );
                }
                if let Some(p) = &s.punch {
                    outln!(out, "wrote {p}");
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Actuators {
            modes,
            actuators,
            zero_tol,
            subcase,
            json: as_json,
        } => {
            let acts = actuators
                .iter()
                .map(|a| flexspace::app::parse_actuator(a))
                .collect::<Result<Vec<_>, _>>()
                .map_err(Error::Usage)?;
            let mut opts = flexspace::io::modal::ModalReadOptions::default();
            opts.subcase = subcase;
            let s = flexspace::app::actuators_summary(&modes, &acts, zero_tol, &opts)?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "{} grids, {} modes, {} actuators ({}); modal masses {}",
                    s.grids,
                    s.modes,
                    s.actuators.len(),
                    s.actuators.join(" "),
                    if s.modal_masses_given {
                        "from the file"
                    } else {
                        "1 (mass-normalised shapes)"
                    }
                );
                for note in &s.notes {
                    outln!(out, "note: {note}");
                }
                for (i, l) in &s.rigid_clamped {
                    outln!(
                        out,
                        "note: mode {i} (0-based) eigenvalue {l:e} read as a rigid-body mode"
                    );
                }
                outln!(
                    out,
                    "phi^T B_c (rows: modes, 0-based, with omega in rad/s; columns: actuators):"
                );
                for (i, row) in s.phi_t_bc.iter().enumerate() {
                    let r: Vec<String> = row.iter().map(|v| format!("{v:>13.6e}")).collect();
                    outln!(out, "  {i:>3} {:>11.5e} {}", s.frequencies[i], r.join(" "));
                }
                outln!(
                    out,
                    "structural (|entry| <= {:e} is zero): {}; unreachable states (0-based, {} modal amplitudes then rates): {:?}; term rank [A B] = {}",
                    s.structural.zero_tol,
                    if s.structural.controllable { "controllable" } else { "NOT controllable" },
                    s.modes,
                    s.structural.unreachable_states,
                    s.structural.term_rank_ab
                );
                outln!(
                    out,
                    "numerical: {}; margin {:.4e}{} (weakest modes {:?}, tolerance {:.2e}); staircase: {} (dimension {} of {})",
                    if s.numerical.controllable { "controllable" } else { "NOT controllable" },
                    s.numerical.margin,
                    if s.numerical.margin_exceeds_zero_tol { "" } else { ", NOT above the zero threshold: the data cannot resolve it" },
                    s.numerical.weakest_modes,
                    s.numerical.tolerance,
                    if s.numerical.staircase_controllable { "controllable" } else { "NOT controllable" },
                    s.numerical.staircase_dim,
                    2 * s.modes
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Simulate {
            file,
            csv,
            rerun,
            json: as_json,
        } => {
            let (s, sim) = flexspace::app::simulate_summary(&file, csv.as_deref())?;
            if let Some(path) = rerun {
                log_simulation(&path, &s.name, &sim)?;
            }
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "{} ({}): {} outputs, {} evaluations, {} steps ({} rejected), {:.1} ms",
                    if s.name.is_empty() {
                        "scenario"
                    } else {
                        &s.name
                    },
                    s.model,
                    s.outputs,
                    s.stats.rhs_evaluations,
                    s.stats.steps,
                    s.stats.rejected,
                    s.wall_ms
                );
                if let Some(p) = s.orbit_period_s {
                    outln!(out, "orbit period {:.1} s", p);
                }
                outln!(out, "max |theta| = {:.6} deg", s.max_pitch_deg);
                for (c, v) in &s.max_abs {
                    outln!(out, "max |{c}| = {v:.6e}");
                }
                if let Some(f) = &s.csv {
                    outln!(out, "series written to {f}");
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Solar {
            length,
            mode,
            tip_deflection,
            incidence,
            reflectivity,
            h0,
            json: as_json,
        } => {
            let s = flexspace::app::solar_summary(
                length,
                &mode,
                &tip_deflection,
                incidence,
                reflectivity,
                h0,
            )?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                let shape: Vec<String> = s
                    .modes
                    .iter()
                    .map(|m| format!("{:?} {} m", m.mode, m.tip_deflection))
                    .collect();
                outln!(
                    out,
                    "beam l = {} m deflected in [{}], incidence {} deg, reflectivity {}, h0 = {:e} N/m^2",
                    s.length,
                    shape.join(", "),
                    s.incidence_deg,
                    s.reflectivity,
                    s.h0
                );
                outln!(
                    out,
                    "force  F_x = {:.6e}  F_z = {:.6e} N/m   (absorbing {:.6e} {:.6e}; reflecting {:.6e} {:.6e})",
                    s.force[0], s.force[1], s.absorbing.force[0], s.absorbing.force[1], s.reflecting.force[0], s.reflecting.force[1]
                );
                outln!(
                    out,
                    "moment M_y = {:.6e} N m/m about the centre of mass   (absorbing {:.6e}; reflecting {:.6e})",
                    s.moment, s.absorbing.moment, s.reflecting.moment
                );
                outln!(
                    out,
                    "illuminated fraction {:.6} in {} interval(s) of xi; quadrature error <= {:.1e} N/m, {:.1e} N m/m",
                    s.illuminated_fraction,
                    s.lit_intervals.len(),
                    s.quadrature_error.force,
                    s.quadrature_error.moment
                );
                for (m, e) in s.modes.iter().zip(&s.generalized_forces) {
                    outln!(
                        out,
                        "generalised force on {:?} (unit tip): {:.6e} N/m",
                        m.mode,
                        e
                    );
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Eig {
            a,
            zero_tol,
            json: as_json,
        } => {
            let s = flexspace::app::eig_summary(&a, zero_tol)?;
            if as_json {
                outln!(out, "{}", json(&s)?);
            } else {
                outln!(
                    out,
                    "n = {}, {} blocks (states 0-based)",
                    s.n,
                    s.blocks.len()
                );
                for (b, ev) in s.blocks.iter().zip(&s.block_eigenvalues) {
                    let evs: Vec<String> = ev
                        .iter()
                        .map(|&[re, im]| {
                            if im == 0.0 {
                                format!("{re:.10e}")
                            } else {
                                format!("{re:.10e}{im:+.10e}i")
                            }
                        })
                        .collect();
                    outln!(out, "  {b:?}: {}", evs.join(", "));
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

#[cfg(feature = "rerun")]
fn log_rerun(
    path: &std::path::Path,
    figures: &[flexspace::report::figures::Figure],
) -> Result<(), Error> {
    flexspace::viz::log_report_digraphs(path, figures)
}

#[cfg(feature = "rerun")]
fn log_simulation(
    path: &std::path::Path,
    name: &str,
    sim: &flexspace::orbit::scenario::Simulation,
) -> Result<(), Error> {
    flexspace::viz::log_simulation(path, name, sim)
}

#[cfg(not(feature = "rerun"))]
fn log_simulation(
    _path: &std::path::Path,
    _name: &str,
    _sim: &flexspace::orbit::scenario::Simulation,
) -> Result<(), Error> {
    Err(Error::Usage(
        "--rerun needs the `rerun` feature: cargo run --release --features rerun -- simulate FILE --rerun OUT.rrd".into(),
    ))
}

#[cfg(feature = "rerun")]
fn log_modal_model(
    path: &std::path::Path,
    modes: &std::path::Path,
    masses: &std::path::Path,
    opts: &flexspace::io::modal::ModalReadOptions,
) -> Result<(), Error> {
    flexspace::viz::log_modal_model(path, modes, masses, opts)
}

#[cfg(not(feature = "rerun"))]
fn log_modal_model(
    _path: &std::path::Path,
    _modes: &std::path::Path,
    _masses: &std::path::Path,
    _opts: &flexspace::io::modal::ModalReadOptions,
) -> Result<(), Error> {
    Err(Error::Usage(
        "--rerun needs the `rerun` feature: cargo run --release --features rerun -- coupling MODES --masses POINTS.csv --rerun OUT.rrd".into(),
    ))
}

#[cfg(feature = "rerun")]
fn log_fe_modes(
    path: &std::path::Path,
    model: &flexspace::fe::FeModel,
    shapes: &faer::Mat<f64>,
    frequencies: &[f64],
) -> Result<(), Error> {
    flexspace::viz::log_fe_modes(path, model, shapes, frequencies)
}

#[cfg(feature = "rerun")]
fn log_closed_loop(
    path: &std::path::Path,
    st: &flexspace::closed_loop::Structure,
    r: &flexspace::closed_loop::ClosedLoopResult,
) -> Result<(), Error> {
    flexspace::viz::log_closed_loop(path, st, r)
}

#[cfg(not(feature = "rerun"))]
fn log_closed_loop(
    _path: &std::path::Path,
    _st: &flexspace::closed_loop::Structure,
    _r: &flexspace::closed_loop::ClosedLoopResult,
) -> Result<(), Error> {
    Err(Error::Usage(
        "--rerun needs the `rerun` feature: cargo run --release --features rerun -- closed-loop SCENARIO --rerun OUT.rrd".into(),
    ))
}

#[cfg(not(feature = "rerun"))]
fn log_fe_modes(
    _path: &std::path::Path,
    _model: &flexspace::fe::FeModel,
    _shapes: &faer::Mat<f64>,
    _frequencies: &[f64],
) -> Result<(), Error> {
    Err(Error::Usage(
        "--rerun needs the `rerun` feature: cargo run --release --features rerun -- fe MODEL.toml --rerun OUT.rrd".into(),
    ))
}

#[cfg(not(feature = "rerun"))]
fn log_rerun(
    _path: &std::path::Path,
    _figures: &[flexspace::report::figures::Figure],
) -> Result<(), Error> {
    Err(Error::Usage(
        "--rerun needs the `rerun` feature: cargo run --release --features rerun -- reproduce --rerun FILE.rrd".into(),
    ))
}

fn main() -> ExitCode {
    // Usage errors in one line (what and where), like every other error; help and version print
    // as clap formats them.
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            let text = e.to_string();
            let folded: Vec<&str> = text
                .lines()
                .map(str::trim)
                .filter(|l| {
                    !l.is_empty()
                        && !l.starts_with("Usage:")
                        && !l.starts_with("For more information")
                })
                .collect();
            let mut line = String::new();
            for l in folded {
                if !line.is_empty() {
                    line.push_str(if line.ends_with(':') { " " } else { "; " });
                }
                line.push_str(l);
            }
            eprintln!("{line}");
            return ExitCode::from(2);
        }
    };
    // Output is assembled first and written once: an error leaves stdout empty (no partial
    // output), and a closed pipe (`| head`) ends the program quietly instead of panicking.
    let mut out = String::new();
    match run(cli, &mut out) {
        Ok(code) => {
            use std::io::Write;
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(out.as_bytes())
                .and_then(|()| stdout.flush())
            {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    eprintln!("error: writing the output failed: {e}");
                    ExitCode::from(2)
                }
                _ => code,
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
