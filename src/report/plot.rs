//! SVG pictures of the report's figures (plotters, SVG backend only: no font or bitmap
//! dependencies). Each [`Figure`] becomes one SVG text with its panels stacked, axes with units,
//! and a legend.

use plotters::prelude::*;

use super::figures::{Figure, Panel};
use super::ReportError;

const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 480;

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn perr(e: impl std::fmt::Display) -> ReportError {
    ReportError::Plot {
        message: e.to_string(),
    }
}

/// The SVG text of one figure.
///
/// # Errors
/// [`ReportError::Plot`]: plotters failing to lay out the chart.
pub fn render_svg(f: &Figure) -> Result<String, ReportError> {
    let mut buf = String::new();
    let notes = wrap(&f.note, 150);
    let header = 40 + 15 * notes.len() as u32;
    let h = header + PANEL_HEIGHT * f.panels.len() as u32;
    {
        let root = SVGBackend::with_string(&mut buf, (WIDTH, h)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let (title, body) = root.split_vertically(header);
        title
            .draw_text(
                &f.title,
                &("sans-serif", 16).into_text_style(&title),
                (10, 10),
            )
            .map_err(perr)?;
        for (k, line) in notes.iter().enumerate() {
            title
                .draw_text(
                    line,
                    &("sans-serif", 11).into_text_style(&title),
                    (10, 34 + 15 * k as i32),
                )
                .map_err(perr)?;
        }
        let areas = body.split_evenly((f.panels.len(), 1));
        for (p, area) in f.panels.iter().zip(areas.iter()) {
            draw_panel(p, area)?;
        }
        root.present().map_err(perr)?;
    }
    Ok(buf)
}

fn wrap(s: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for w in s.split_whitespace() {
        let last = lines.last_mut().unwrap_or_else(|| unreachable!());
        if !last.is_empty() && last.len() + w.len() + 1 > width {
            lines.push(w.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(w);
        }
    }
    lines
}

fn draw_panel<DB: DrawingBackend>(
    p: &Panel,
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), ReportError>
where
    DB::ErrorType: 'static,
{
    let pts = p.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        let y = if p.log_y { y.abs() } else { y };
        if p.log_y && y <= 0.0 {
            continue;
        }
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        return Ok(());
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let mut b = ChartBuilder::on(area);
    b.caption(&p.title, ("sans-serif", 14))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(90);
    if p.log_y {
        let (lo, hi) = (y0 / 2.0, y1 * 2.0);
        let mut chart = b
            .build_cartesian_2d(x0..x1, (lo..hi).log_scale())
            .map_err(perr)?;
        draw_curves(
            &mut chart,
            p,
            |v| format!("{v:.0e}"),
            |y| (y != 0.0).then(|| y.abs()),
        )
    } else {
        let pad = 0.05 * (y1 - y0).max(y1.abs().max(y0.abs()) * 1e-3).max(1e-300);
        let mut chart = b
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(perr)?;
        // a tick at zero computed as a sum of steps comes out as ±1e-17 of the range: print 0
        let tiny = 1e-9 * (y1 - y0).abs().max(y1.abs().max(y0.abs()));
        draw_curves(
            &mut chart,
            p,
            move |v: &f64| {
                if v.abs() <= tiny {
                    "0".to_string()
                } else {
                    format!("{v:.2e}")
                }
            },
            Some,
        )
    }
}

/// Mesh with the panel's axis labels, one coloured line per series (points mapped by `y_of`,
/// `None` dropped: zeros on a log axis) and the legend — the same for linear and log axes.
fn draw_curves<'a, DB, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    p: &Panel,
    y_format: impl Fn(&f64) -> String,
    y_of: fn(f64) -> Option<f64>,
) -> Result<(), ReportError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>
        + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .y_label_formatter(&y_format)
        .draw()
        .map_err(perr)?;
    for (k, s) in p.series.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        if p.markers {
            chart
                .draw_series(
                    s.points
                        .iter()
                        .filter_map(|&(x, y)| y_of(y).map(|y| (x, y)))
                        .map(|pt| Circle::new(pt, 3, c.filled())),
                )
                .map_err(perr)?
                .label(s.label.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
            continue;
        }
        chart
            .draw_series(LineSeries::new(
                s.points
                    .iter()
                    .filter_map(|&(x, y)| y_of(y).map(|y| (x, y))),
                c.stroke_width(2),
            ))
            .map_err(perr)?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 11))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(perr)
}
