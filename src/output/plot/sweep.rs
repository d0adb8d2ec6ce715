//! The plot of `ascent sweep --plot FILE.svg`: final mass, coast time and stage-3 burn
//! against the swept value (the columns of Tables 6.2-6.3), one panel each. Failed cases
//! are left out and counted in a note.

use super::layout::range;
use super::render::{color, draw_header, drawing_error, segments, Area, DrawResult};
use crate::error::Error;
use crate::output::sweep::SweepRow;
use plotters::prelude::*;

/// Size of one panel (px); the three panels stand side by side.
const PANEL_PX: (u32, u32) = (520, 380);
const HEADER_PX: u32 = 64;

/// How a panel's quantity is read from a row.
type Column = fn(&SweepRow) -> Option<f64>;

/// Render the sweep plot to an SVG document.
pub fn render_sweep(mission: &str, rows: &[SweepRow]) -> Result<String, Error> {
    let key = rows.first().map_or("value", |r| r.key.as_str());
    let panels: [(&str, &str, Column); 3] = [
        ("Final mass", "m(tau_f) (kg)", |r| r.final_mass_kg),
        ("Coast time", "coast (s)", |r| r.coast_s),
        ("Stage-3 burn", "tau_f - tau_oms (s)", |r| r.stage3_burn_s),
    ];
    let failed = rows.iter().filter(|r| !r.converged).count();
    let mut svg = String::new();
    {
        let size = (PANEL_PX.0 * 3, HEADER_PX + PANEL_PX.1);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let draw = || -> DrawResult<()> {
            root.fill(&WHITE)?;
            let (header, body) = root.split_vertically(HEADER_PX);
            let title = format!("Sweep of {mission} over {key}: {} cases", rows.len());
            draw_header(&header, &title, &[mission.to_string()])?;
            for (&(title, y_label, get), cell) in panels.iter().zip(body.split_evenly((1, 3))) {
                let x: Vec<f64> = rows.iter().map(|r| r.value).collect();
                let y: Vec<f64> = rows
                    .iter()
                    .map(|r| get(r).filter(|_| r.converged).unwrap_or(f64::NAN))
                    .collect();
                draw_panel(&cell, title, key, y_label, &x, &y, failed)?;
            }
            root.present()?;
            Ok(())
        };
        draw().map_err(drawing_error)?;
    }
    Ok(svg)
}

fn draw_panel(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    y: &[f64],
    failed: usize,
) -> DrawResult<()> {
    let (x0, x1) = range(&[x], &[]);
    let (y0, y1) = range(&[y], &[]);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(34)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(6)
        .y_labels(6)
        .label_style(("sans-serif", 11))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for seg in segments(x, y) {
        chart.draw_series(LineSeries::new(seg, color(0).stroke_width(2)))?;
    }
    chart.draw_series(
        x.iter()
            .zip(y)
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .map(|(&a, &b)| Circle::new((a, b), 4, color(0).filled())),
    )?;
    let mut notes = Vec::new();
    if failed > 0 {
        notes.push(format!("{failed} failed case(s) left out"));
    }
    if !y.iter().any(|v| v.is_finite()) {
        notes.push("n/a: no converged case".to_string());
    }
    let plot = chart.plotting_area().strip_coord_spec();
    for (i, note) in notes.iter().enumerate() {
        plot.draw(&Text::new(
            note.clone(),
            (10, 10 + 16 * i as i32),
            ("sans-serif", 13).into_font().color(&RGBColor(120, 0, 0)),
        ))?;
    }
    Ok(())
}
