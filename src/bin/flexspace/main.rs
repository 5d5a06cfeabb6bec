//! The `flexspace` command line: one module per subcommand (its arguments, its run, its text),
//! shared file reading in `input`, shared output in `output`. The library computes; this binary
//! reads arguments and files, prints, and shows progress.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod commands;
mod input;
mod output;
#[cfg(feature = "rerun")]
mod viz;

use commands::*;

#[derive(Parser)]
#[command(
    name = "flexspace",
    version,
    about = "Verified kernels for large flexible space structures (NASA CR-169360)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Threads the kernels may use (0: every core the machine offers): the Matrix Market
    /// reader's number parsing (results do not depend on the number) and the dense work of
    /// care, lqr, lyapunov, schur, sylvester and dare (results agree to rounding).
    #[arg(long, global = true, default_value_t = 1, value_name = "N")]
    threads: usize,
}

#[derive(Subcommand)]
enum Command {
    /// Recompute every published number implemented so far, beside the published value.
    Reproduce(reproduce::Args),
    /// Structural analysis of a system matrix: blocks, term rank, reachability, minimum inputs.
    Structure(structure::Args),
    /// Characteristic polynomial det(lambda I - A), monic, highest degree first.
    Charpoly(charpoly::Args),
    /// Numerical controllability of (A, B): staircase verdict, Kalman rank, PBH margins and a
    /// distance-to-uncontrollability estimate.
    Controllability(controllability::Args),
    /// A free-free uniform beam mode: its root beta L, symmetry and shape samples (Ch. IV).
    Beam(beam::Args),
    /// The stabilizing solution X of the continuous algebraic Riccati equation (Ch. II section IV).
    Care(care::Args),
    /// The stabilizing solution X of the discrete algebraic Riccati equation (sampled-data
    /// regulator) by structured doubling with Newton-Hewer refinement, and the discrete LQR
    /// gain (also `dlqr`), optionally with a prescribed stability radius.
    #[command(alias = "dlqr")]
    Dare(dare::Args),
    /// LQR gain from the continuous Riccati equation, or gains with a prescribed degree of
    /// stability (Ch. II section IV eq 7, ORACLS pole clustering).
    Lqr(lqr::Args),
    /// The solution X of the continuous Lyapunov equation A^T X + X A + Q = 0 (the cost and
    /// Gramian equation of Ch. II section IV), by the sign function or Bartels-Stewart.
    Lyapunov(lyapunov::Args),
    /// Hankel singular values and a reduced model of a stable (A, B, C, D) by balanced
    /// truncation or singular perturbation, with the bound ||G - G_r||_inf <= 2 sum of the
    /// discarded Hankel singular values.
    Reduce(reduce::Args),
    /// The H-infinity norm (level-set iteration on the Hamiltonian, with the peak frequency)
    /// and the H2 norm (from the controllability Gramian) of a stable (A, B, C, D).
    Norm(norm::Args),
    /// The frequency response G(jw) = C (jwI - A)^-1 B + D on a logarithmic grid (Hessenberg
    /// solves, Laub's method): singular values, magnitude and phase, an SVG plot.
    Freqresp(freqresp::Args),
    /// The real Schur form A = U T U^T (blocked Hessenberg reduction, multishift QR), with
    /// its backward error.
    Schur(schur::Args),
    /// The solution X of the Sylvester equation A X + X B = C, by the sign function,
    /// Hessenberg-Schur or Bartels-Stewart.
    Sylvester(sylvester::Args),
    /// State feedback K placing the eigenvalues of A - BK (robust KNV method, or Ackermann's
    /// formula for one input).
    Place(place::Args),
    /// Rigid/flexible coupling coefficients H and L of a lumped-mass modal model (Ch. VI, eqs
    /// 6.12-6.13).
    Coupling(coupling::Args),
    /// The lowest modes of a 3-D frame/bar finite-element model (TOML), optionally written as a
    /// NASTRAN punch file for `actuators` and `coupling`.
    Fe(fe::Args),
    /// The lowest modes of K phi = omega^2 M phi for a stiffness and a mass matrix from any FE
    /// code (Matrix Market files), by the block shift-invert solver.
    Modes(modes::Args),
    /// The Hoop/Column-like frame model (report geometry and Table 6.1 masses, assumed
    /// stiffness): its modes named as Fig. 5.3 names them, Table 5.1's actuators (as
    /// `actuators`) and the coupling coefficients (as `coupling`) on its modal model, and the
    /// section V.3 study on 13 modes.
    HoopColumn(hoop_column::Args),
    /// The Fig. 1 chain: a structure's modes, an LQR on the first r, the full model simulated
    /// under a disturbance; settling, peak force and impulse per actuator, spillover.
    ClosedLoop(closed_loop::Args),
    /// phi^T B_c of actuators at (grid, dof) and the structural and numerical controllability of
    /// the modal model (Ch. V eqs 5.3-5.4, section V.3).
    Actuators(actuators::Args),
    /// Run an orbital pitch simulation described by a TOML scenario (Ch. IV sections IV.4-IV.5).
    Simulate(simulate::Args),
    /// Solar radiation force and moment on a deflected free-free beam (Ch. IV, eqs 4.2-4.15).
    Solar(solar::Args),
    /// Eigenvalues of a square matrix by its strongly connected blocks.
    Eig(eig::Args),
}

fn run(command: Command, out: &mut String) -> Result<ExitCode, output::CliError> {
    match command {
        Command::Reproduce(a) => reproduce::run(a, out),
        Command::Structure(a) => structure::run(a, out),
        Command::Charpoly(a) => charpoly::run(a, out),
        Command::Controllability(a) => controllability::run(a, out),
        Command::Beam(a) => beam::run(a, out),
        Command::Care(a) => care::run(a, out),
        Command::Dare(a) => dare::run(a, out),
        Command::Lqr(a) => lqr::run(a, out),
        Command::Lyapunov(a) => lyapunov::run(a, out),
        Command::Reduce(a) => reduce::run(a, out),
        Command::Norm(a) => norm::run(a, out),
        Command::Freqresp(a) => freqresp::run(a, out),
        Command::Schur(a) => schur::run(a, out),
        Command::Sylvester(a) => sylvester::run(a, out),
        Command::Place(a) => place::run(a, out),
        Command::Coupling(a) => coupling::run(a, out),
        Command::Fe(a) => fe::run(a, out),
        Command::Modes(a) => modes::run(a, out),
        Command::HoopColumn(a) => hoop_column::run(a, out),
        Command::ClosedLoop(a) => closed_loop::run(a, out),
        Command::Actuators(a) => actuators::run(a, out),
        Command::Simulate(a) => simulate::run(a, out),
        Command::Solar(a) => solar::run(a, out),
        Command::Eig(a) => eig::run(a, out),
    }
}

/// A clap usage error in one line (what and where), like every other error.
fn one_line(e: &clap::Error) -> String {
    let text = e.to_string();
    let mut line = String::new();
    for l in text.lines().map(str::trim).filter(|l| {
        !l.is_empty() && !l.starts_with("Usage:") && !l.starts_with("For more information")
    }) {
        if !line.is_empty() {
            line.push_str(if line.ends_with(':') { " " } else { "; " });
        }
        line.push_str(l);
    }
    line
}

fn main() -> ExitCode {
    // help and version print as clap formats them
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
            eprintln!("{}", one_line(&e));
            return ExitCode::from(2);
        }
    };
    output::stop_cleanly_on_interrupt();
    // Output is assembled first and written once: an error leaves stdout empty (no partial
    // output), and a closed pipe (`| head`) ends the program quietly instead of panicking.
    let mut out = String::new();
    input::set_threads(cli.threads);
    // what the kernels leave to faer's defaults follows `--threads` too (faer's own default with
    // its rayon feature would be every core)
    faer::set_global_parallelism(input::threads().par());
    match run(cli.command, &mut out) {
        Ok(code) => output::write_stdout(&out, code),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
