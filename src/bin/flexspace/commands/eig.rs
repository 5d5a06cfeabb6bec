//! `flexspace eig A.mtx [--zero-tol T]`: eigenvalues by strongly connected blocks.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::io::{read_matrix_market, MtxField};
use flexspace::linalg::{eigenvalues_by_blocks, EigOptions};
use serde::Serialize;

use crate::outln;
use crate::output::{ms, pairs, usage, CliError};

#[derive(clap::Args)]
pub struct Args {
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
}

/// The output of `flexspace eig`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of the matrix.
    n: usize,
    /// All eigenvalues as `[re, im]`, block by block.
    eigenvalues: Vec<[f64; 2]>,
    /// The strongly connected blocks (0-based states), in block-lower-triangular order.
    blocks: Vec<Vec<usize>>,
    /// The eigenvalues of each block as `[re, im]`.
    block_eigenvalues: Vec<Vec<[f64; 2]>>,
    /// Milliseconds: reading, and the block eigen-solve.
    timings: Timings,
}

/// Timings of `flexspace eig`.
#[derive(Clone, Debug, Serialize)]
struct Timings {
    /// Reading the file.
    read: f64,
    /// SCC + per-block eigenvalues.
    eig: f64,
}

fn summary(args: &Args) -> Result<Summary, CliError> {
    let t = Instant::now();
    let m = read_matrix_market(&args.a)?;
    if m.field == MtxField::Pattern {
        return Err(usage(format!(
            "{}: a pattern file has no values; eigenvalues need a real or integer matrix",
            args.a.display()
        )));
    }
    let read = ms(t);
    let t = Instant::now();
    let mut opts = EigOptions::default();
    opts.zero_tol = args.zero_tol;
    opts.max_block = crate::input::MAX_DENSE_ORDER;
    let by_block = eigenvalues_by_blocks(m.matrix.as_ref(), &opts)?;
    let eig = ms(t);
    Ok(Summary {
        n: m.matrix.nrows(),
        eigenvalues: pairs(&by_block.all()),
        block_eigenvalues: by_block.eigenvalues.iter().map(|b| pairs(b)).collect(),
        blocks: by_block.blocks,
        timings: Timings { read, eig },
    })
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let s = summary(&args)?;
    crate::output::emit(out, args.json, &s, print)
}

fn print(out: &mut String, s: &Summary) {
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
