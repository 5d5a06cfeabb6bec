//! `flexspace freqresp --a A --b B --c C [--d D] [--from W0 --to W1 --points N] [--svg FILE]`:
//! the frequency response `G(jω)` on a logarithmic grid by Laub's Hessenberg method, as
//! singular values (and, for one input and one output, magnitude and phase), optionally drawn
//! as an SVG singular-value plot.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use flexspace::report::figures::{Figure, Panel, Series};
use serde::Serialize;

use super::lqr::Timings;
use crate::input::ModelFiles;
use crate::outln;
use crate::output::{ms, usage, CliError};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelFiles,
    /// Lowest frequency (rad per unit time, > 0; default a hundredth of the smallest nonzero
    /// pole modulus).
    #[arg(long)]
    from: Option<f64>,
    /// Highest frequency (default a hundred times the largest pole modulus).
    #[arg(long)]
    to: Option<f64>,
    /// Grid points, logarithmically spaced.
    #[arg(long, default_value_t = 200)]
    points: usize,
    /// Write the singular values against frequency as an SVG plot to FILE.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    json: bool,
}

/// One frequency of `flexspace freqresp`.
#[derive(Clone, Debug, Serialize)]
struct Point {
    /// ω (rad per unit time).
    omega: f64,
    /// `G(jω)`, p rows of m `[re, im]` pairs.
    g: Vec<Vec<[f64; 2]>>,
    /// The singular values of `G(jω)`, non-increasing.
    singular_values: Vec<f64>,
    /// `|G(jω)|` and its phase in degrees, for one input and one output only.
    magnitude: Option<f64>,
    phase_deg: Option<f64>,
}

/// The output of `flexspace freqresp`.
#[derive(Clone, Debug, Serialize)]
struct Summary {
    /// States, inputs, outputs.
    n: usize,
    m: usize,
    p: usize,
    /// The grid's points.
    response: Vec<Point>,
    /// The smallest pivot of the Hessenberg solves relative to `‖A‖_F`.
    min_relative_pivot: f64,
    /// Milliseconds: reading the files, the response.
    timings_ms: Timings,
}

fn print(out: &mut String, s: &Summary) {
    outln!(
        out,
        "frequency response of a model with {} states, {} inputs, {} outputs (smallest relative pivot {:.2e})",
        s.n,
        s.m,
        s.p,
        s.min_relative_pivot
    );
    let siso = s.m == 1 && s.p == 1;
    if siso {
        outln!(out, "  {:>13}  {:>13}  {:>10}", "omega", "|G|", "phase deg");
    } else {
        outln!(out, "  {:>13}  singular values", "omega");
    }
    for pt in &s.response {
        match (pt.magnitude, pt.phase_deg) {
            (Some(g), Some(ph)) => outln!(out, "  {:>13.6e}  {g:>13.6e}  {ph:>10.4}", pt.omega),
            _ => {
                let sv: Vec<String> = pt
                    .singular_values
                    .iter()
                    .map(|v| format!("{v:.6e}"))
                    .collect();
                outln!(out, "  {:>13.6e}  {}", pt.omega, sv.join("  "));
            }
        }
    }
}

/// The default grid ends from the poles' moduli.
fn default_range(a: &faer::Mat<f64>) -> Result<(f64, f64), CliError> {
    let poles = flexspace::linalg::dense_eigenvalues(a.as_ref())?;
    let mods: Vec<f64> = poles
        .iter()
        .map(|z| z.norm())
        .filter(|&r| r > 0.0)
        .collect();
    let lo = mods.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = mods.iter().copied().fold(0.0, f64::max);
    Ok(if lo.is_finite() {
        (lo / 100.0, hi * 100.0)
    } else {
        (1e-2, 1e2)
    })
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let [a, b, c, d] = args.model.read()?;
    let read = ms(t0);
    let t1 = Instant::now();
    let (lo0, hi0) = if args.from.is_none() || args.to.is_none() {
        default_range(&a)?
    } else {
        (0.0, 0.0)
    };
    let (lo, hi) = (args.from.unwrap_or(lo0), args.to.unwrap_or(hi0));
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(usage(format!(
            "--from {lo} --to {hi}: the grid needs 0 < from < to < inf"
        )));
    }
    if args.points < 2 {
        return Err(usage(format!("--points {}: at least 2", args.points)));
    }
    let omegas: Vec<f64> = (0..args.points)
        .map(|k| lo * (hi / lo).powf(k as f64 / (args.points - 1) as f64))
        .collect();
    let fr = flexspace::control::frequency_response(
        a.as_ref(),
        b.as_ref(),
        c.as_ref(),
        d.as_ref(),
        &omegas,
    )?;
    let siso = b.ncols() == 1 && c.nrows() == 1;
    let mut response = Vec::with_capacity(omegas.len());
    for (&omega, g) in omegas.iter().zip(&fr.values) {
        let mut singular_values = g
            .singular_values()
            .map_err(|_| usage("the SVD of G(jw) did not converge"))?;
        singular_values.sort_by(|x, y| y.total_cmp(x));
        let z = g[(0, 0)];
        let rows = (0..g.nrows())
            .map(|i| {
                (0..g.ncols())
                    .map(|j| [g[(i, j)].re, g[(i, j)].im])
                    .collect()
            })
            .collect();
        response.push(Point {
            omega,
            g: rows,
            singular_values,
            magnitude: siso.then(|| z.norm()),
            phase_deg: siso.then(|| z.im.atan2(z.re).to_degrees()),
        });
    }
    let solve = ms(t1);
    let s = Summary {
        n: a.nrows(),
        m: b.ncols(),
        p: c.nrows(),
        response,
        min_relative_pivot: fr.min_relative_pivot,
        timings_ms: Timings { read, solve },
    };
    if let Some(path) = &args.svg {
        let svg = flexspace::report::plot::render_svg(&figure(&s))?;
        crate::output::write_atomic(path, &svg)?;
    }
    crate::output::emit(out, args.json, &s, print)
}

/// The singular values against log10 ω, one curve per singular value.
fn figure(s: &Summary) -> Figure {
    let k = s.m.min(s.p);
    let series = (0..k)
        .map(|i| Series {
            label: format!("sigma_{}", i + 1),
            points: s
                .response
                .iter()
                .map(|pt| (pt.omega.log10(), pt.singular_values[i]))
                .collect(),
        })
        .collect();
    Figure {
        id: "freqresp".into(),
        title: format!(
            "Singular values of G(jw), {} states, {} inputs, {} outputs",
            s.n, s.m, s.p
        ),
        note: "G(jw) = C (jwI - A)^-1 B + D by Hessenberg solves (Laub's method); \
               singular values numbered from 1, largest first."
            .into(),
        panels: vec![Panel {
            title: "sigma_i(G(jw))".into(),
            x_label: "log10 w (w in rad per unit time)".into(),
            y_label: "singular value".into(),
            log_y: true,
            markers: false,
            series,
        }],
    }
}
