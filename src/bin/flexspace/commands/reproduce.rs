//! `flexspace reproduce`: the report's published numbers recomputed beside the golden files.

use std::path::PathBuf;
use std::process::ExitCode;

use flexspace::report::{format_table, reproduce_all, Status};

use crate::outln;
use crate::output::{json, usage, CliError};

#[derive(clap::Args)]
pub struct Args {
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
}

pub fn run(args: Args, out: &mut String) -> Result<ExitCode, CliError> {
    let records = reproduce_all()?;
    if args.plots.is_some() || args.rerun.is_some() {
        let mut figures = flexspace::report::figures::chapter4_figures()?;
        figures.extend(flexspace::report::figures::chapter4_time_figures()?);
        figures.extend(flexspace::report::figures::hoop_column_figures()?);
        if let Some(dir) = &args.plots {
            std::fs::create_dir_all(dir)
                .map_err(|e| usage(format!("--plots {}: {e}", dir.display())))?;
            for f in &figures {
                let path = dir.join(format!("{}.svg", f.id));
                let svg = flexspace::report::plot::render_svg(f)?;
                crate::output::write_atomic(&path, &svg)?;
                eprintln!("wrote {}", path.display());
            }
        }
        if let Some(path) = &args.rerun {
            log_rerun(path, &figures)?;
        }
    }
    if args.json {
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

#[cfg(feature = "rerun")]
fn log_rerun(
    path: &std::path::Path,
    figures: &[flexspace::report::figures::Figure],
) -> Result<(), CliError> {
    crate::viz::log_report_digraphs(path, figures)
}

#[cfg(not(feature = "rerun"))]
fn log_rerun(
    _path: &std::path::Path,
    _figures: &[flexspace::report::figures::Figure],
) -> Result<(), CliError> {
    Err(crate::output::no_rerun("reproduce --rerun FILE.rrd"))
}
