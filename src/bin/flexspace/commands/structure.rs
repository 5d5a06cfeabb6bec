//! `flexspace structure A.mtx [--inputs B.mtx] [--zero-tol T]`: blocks, term rank, reachability,
//! minimum inputs.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::structure::{
    maximum_matching, min_dedicated_inputs, strongly_connected_components,
    structural_controllability,
};
use serde::Serialize;

use crate::input::read_pattern;
use crate::outln;
use crate::output::{ms, usage, CliError};

#[derive(clap::Args)]
pub struct Args {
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
}

/// Milliseconds spent per stage, so kernel time can be told from file I/O.
#[derive(Clone, Debug, Default, Serialize)]
struct Timings {
    /// Reading and parsing the file(s), building the pattern(s).
    read: f64,
    /// Strongly connected components.
    scc: f64,
    /// Term rank (maximum matching on `A`).
    term_rank: f64,
    /// Input reachability and Lin's test together (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    reachability: Option<f64>,
    /// Minimum dedicated inputs (SCC sources + one more matching).
    min_dedicated_inputs: f64,
}

/// The output of `flexspace structure`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of `A`.
    n: usize,
    /// Structural nonzeros of `A`.
    nnz: usize,
    /// Term rank of `A`.
    term_rank: usize,
    /// Strongly connected components (0-based states), in block-lower-triangular order.
    blocks: Vec<Vec<usize>>,
    /// States no input reaches (0-based; with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    unreachable_states: Option<Vec<usize>>,
    /// Lin's verdict (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    structurally_controllable: Option<bool>,
    /// `n − term_rank([A B])` (with `--inputs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    dilation_deficiency: Option<usize>,
    /// Minimum number of inputs when each may drive any states, `max(n − |M*|, 1)`.
    min_inputs: usize,
    /// Minimum number of dedicated (single-state) inputs.
    min_dedicated_inputs: usize,
    /// Milliseconds per stage.
    timings: Timings,
}

fn summary(args: &Args) -> Result<Summary, CliError> {
    let t = Instant::now();
    let a = read_pattern(&args.a, args.zero_tol)?.pattern;
    if !a.is_square() {
        return Err(usage(format!(
            "{}: A must be square, but it is {} x {}",
            args.a.display(),
            a.nrows(),
            a.ncols()
        )));
    }
    let b = match &args.inputs {
        Some(p) => {
            let b = read_pattern(p, args.zero_tol)?.pattern;
            if b.nrows() != a.nrows() {
                return Err(usage(format!(
                    "{}: B has {} rows but A is {} x {}: B needs one row per state",
                    p.display(),
                    b.nrows(),
                    a.nrows(),
                    a.ncols()
                )));
            }
            Some(b)
        }
        None => None,
    };
    let mut timings = Timings {
        read: ms(t),
        ..Timings::default()
    };
    let t = Instant::now();
    let blocks = strongly_connected_components(&a, &Default::default())?.to_vecs();
    timings.scc = ms(t);
    let t = Instant::now();
    let tr = maximum_matching(&a, &Default::default()).size;
    timings.term_rank = ms(t);
    let n = a.nrows();
    let (mut unreachable_states, mut structurally_controllable, mut dilation_deficiency) =
        (None, None, None);
    if let Some(b) = &b {
        let t = Instant::now();
        // Lin's test computes the reachability itself: one call, not two
        let v = structural_controllability(&a, b)?;
        timings.reachability = Some(ms(t));
        unreachable_states = Some(v.unreachable_states);
        structurally_controllable = Some(v.controllable);
        dilation_deficiency = Some(v.dilation_deficiency);
    }
    let t = Instant::now();
    let ded = min_dedicated_inputs(&a)?;
    timings.min_dedicated_inputs = ms(t);
    Ok(Summary {
        n,
        nnz: a.nnz(),
        term_rank: tr,
        blocks,
        unreachable_states,
        structurally_controllable,
        dilation_deficiency,
        min_inputs: if n == 0 { 0 } else { (n - tr).max(1) },
        min_dedicated_inputs: ded.count,
        timings,
    })
}

fn print(out: &mut String, s: &Summary) {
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

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let s = summary(&args)?;
    crate::output::emit(out, args.json, &s, print)
}
