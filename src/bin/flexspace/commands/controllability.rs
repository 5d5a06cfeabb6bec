//! `flexspace controllability --a A.mtx --b B.mtx`: the staircase verdict, the Kalman rank, PBH
//! margins and a distance-to-uncontrollability estimate.

use std::process::ExitCode;
use std::time::Instant;

use flexspace::control::{
    controllability, distance_estimate_from_pbh, kalman_rank, pbh, ControllabilityOptions,
    RankDecision,
};
use serde::Serialize;

use crate::input::PairFiles;
use crate::outln;
use crate::output::{ms, pairs, usage, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pair: PairFiles,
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
}

/// Largest order for which the PBH margins and the distance estimate (O(n⁴)) run by default.
const PBH_MAX_ORDER: usize = 400;

/// The output of `flexspace controllability`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// Order of A.
    n: usize,
    /// Number of inputs (columns of B).
    m: usize,
    /// The verdict (staircase, with its PBH arbiter and modal check).
    controllable: bool,
    /// Dimension of the controllable subspace.
    controllable_dim: usize,
    /// Which tests decided.
    verdict_from: &'static str,
    /// Stair sizes.
    stairs: Vec<usize>,
    /// Rank of the Kalman matrix (the ill-conditioned textbook test, for comparison).
    kalman_rank: usize,
    /// Smallest `σ_min[A − λI, B]` over the eigenvalues λ of A (null with `--no-pbh`).
    pbh_min_sv: Option<f64>,
    /// Local minimum of `σ_min[A − λI, B]` over complex λ near the eigenvalues: an upper bound
    /// on the distance to uncontrollability (null with `--no-pbh`).
    distance_estimate: Option<f64>,
    /// Where the distance estimate is attained, `[re, im]`.
    distance_lambda: Option<[f64; 2]>,
    /// Eigenvalues of the uncontrollable part, `[re, im]`.
    uncontrollable_eigenvalues: Vec<[f64; 2]>,
    /// The rank decisions flagged close (all decisions with `--all-decisions`).
    decisions: Vec<RankDecision>,
    /// Wall-clock times in milliseconds.
    timings_ms: Timings,
}

/// Timings of `flexspace controllability`, in milliseconds.
#[derive(Clone, Debug, Serialize)]
struct Timings {
    /// Reading both files.
    read: f64,
    /// With `--time-staircase`: the staircase alone (no arbiter, no modal check), best of runs
    /// totalling at least 200 ms (at most 1000), the figure to compare with SLICOT AB01ND;
    /// null otherwise (the repeated runs are benchmarking, not part of the answer).
    staircase: Option<f64>,
    /// The full verdict (staircase, arbiter, modal check).
    verdict: f64,
    /// The Kalman rank.
    kalman: f64,
    /// PBH at every eigenvalue and the distance estimate (null with `--no-pbh`).
    pbh: Option<f64>,
}

/// The bare staircase, best of runs totalling at least 200 ms (at most 1000 runs), as the peer
/// harness times SLICOT: a steady figure on a noisy machine.
fn time_staircase(a: &faer::Mat<f64>, b: &faer::Mat<f64>) -> Result<f64, CliError> {
    let bare = ControllabilityOptions::staircase_only();
    let mut best = f64::INFINITY;
    let budget = Instant::now();
    for _ in 0..1000 {
        let t1 = Instant::now();
        controllability(a.as_ref(), b.as_ref(), &bare)?;
        best = best.min(ms(t1));
        if budget.elapsed().as_secs_f64() > 0.2 {
            break;
        }
    }
    Ok(best)
}

fn summary(args: &Args) -> Result<Summary, CliError> {
    let t0 = Instant::now();
    let (a, b) = args.pair.read()?;
    let read = ms(t0);
    if !args.no_pbh && a.nrows() > PBH_MAX_ORDER {
        return Err(usage(format!(
            "{}: n = {} > {PBH_MAX_ORDER}: the PBH margins and the distance estimate take O(n^4) work, beyond reasonable time; give --no-pbh for the staircase verdict alone",
            args.pair.a.display(),
            a.nrows()
        )));
    }
    let staircase = if args.time_staircase {
        Some(time_staircase(&a, &b)?)
    } else {
        None
    };
    let t2 = Instant::now();
    let c = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default())?;
    let verdict = ms(t2);
    let t3 = Instant::now();
    let k = kalman_rank(a.as_ref(), b.as_ref())?;
    let kalman = ms(t3);
    let (pbh_min_sv, dist, pbh_ms) = if args.no_pbh {
        (None, None, None)
    } else {
        let t4 = Instant::now();
        let p = pbh(a.as_ref(), b.as_ref())?;
        let d = distance_estimate_from_pbh(a.as_ref(), b.as_ref(), &p)?;
        (Some(p.min_sv), Some(d), Some(ms(t4)))
    };
    Ok(Summary {
        n: a.nrows(),
        m: b.ncols(),
        controllable: c.controllable,
        controllable_dim: c.controllable_dim,
        verdict_from: c.verdict_from,
        stairs: c.stairs.clone(),
        kalman_rank: k,
        pbh_min_sv,
        distance_estimate: dist.as_ref().map(|d| d.distance),
        distance_lambda: dist.as_ref().map(|d| [d.lambda.re, d.lambda.im]),
        uncontrollable_eigenvalues: pairs(&c.uncontrollable_eigenvalues),
        decisions: c
            .decisions
            .into_iter()
            .filter(|d| args.all_decisions || d.close)
            .collect(),
        timings_ms: Timings {
            read,
            staircase,
            verdict,
            kalman,
            pbh: pbh_ms,
        },
    })
}

fn print(out: &mut String, s: &Summary) {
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
        outln!(
            out,
            "distance to uncontrollability <= {d:.3e} (local minimum near an eigenvalue)"
        );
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

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let s = summary(&args)?;
    crate::output::emit(out, args.json, &s, print)
}
