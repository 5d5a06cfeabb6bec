//! The `flexspace` command line: argument parsing and output formatting only.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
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
        /// Log the report's digraphs to a rerun recording (needs the `rerun` feature).
        #[arg(long, value_name = "FILE.rrd")]
        rerun: Option<PathBuf>,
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

fn json<T: serde::Serialize>(v: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(v).map_err(|e| Error::Usage(format!("JSON output failed: {e}")))
}

fn run(cli: Cli) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Reproduce {
            json: as_json,
            rerun,
        } => {
            let records = reproduce_all()?;
            if let Some(path) = rerun {
                log_rerun(&path)?;
            }
            if as_json {
                println!("{}", json(&records)?);
            } else {
                print!("{}", format_table(&records));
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
                println!("{}", json(&s)?);
            } else {
                println!("n = {}, nnz = {}", s.n, s.nnz);
                println!(
                    "term rank = {} (deficiency {})",
                    s.term_rank,
                    s.n - s.term_rank
                );
                let largest = s.blocks.iter().map(Vec::len).max().unwrap_or(0);
                println!(
                    "strongly connected blocks: {} (largest {largest}); states are 0-based",
                    s.blocks.len()
                );
                for (k, b) in s.blocks.iter().enumerate().take(20) {
                    println!("  block {k}: {b:?}");
                }
                if s.blocks.len() > 20 {
                    println!("  ... {} more (see --json)", s.blocks.len() - 20);
                }
                if let (Some(c), Some(u), Some(d)) = (
                    s.structurally_controllable,
                    &s.unreachable_states,
                    s.dilation_deficiency,
                ) {
                    println!(
                        "structurally controllable: {}",
                        if c { "yes" } else { "no" }
                    );
                    if !u.is_empty() {
                        println!("  unreachable states (0-based): {u:?}");
                    }
                    if d > 0 {
                        println!("  dilation: term rank [A B] falls {d} short of n");
                    }
                }
                println!(
                    "minimum inputs (each may drive any states): {}",
                    s.min_inputs
                );
                println!(
                    "minimum dedicated inputs (one state each): {}",
                    s.min_dedicated_inputs
                );
                println!(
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
        Command::Eig {
            a,
            zero_tol,
            json: as_json,
        } => {
            let s = flexspace::app::eig_summary(&a, zero_tol)?;
            if as_json {
                println!("{}", json(&s)?);
            } else {
                println!("n = {}, {} blocks (states 0-based)", s.n, s.blocks.len());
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
                    println!("  {b:?}: {}", evs.join(", "));
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

#[cfg(feature = "rerun")]
fn log_rerun(path: &std::path::Path) -> Result<(), Error> {
    flexspace::viz::log_report_digraphs(path)
}

#[cfg(not(feature = "rerun"))]
fn log_rerun(_path: &std::path::Path) -> Result<(), Error> {
    Err(Error::Usage(
        "--rerun needs the `rerun` feature: cargo run --release --features rerun -- reproduce --rerun FILE.rrd".into(),
    ))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
