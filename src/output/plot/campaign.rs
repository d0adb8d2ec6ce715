//! The plots of `ascent montecarlo` and `ascent merge`: histograms of the insertion
//! errors and the reserve, and a scatter of the runs with the worst runs (smallest
//! reserve, and every run that did not reach the orbit) marked and labelled.

use super::layout::range;
use super::render::{color, draw_header, drawing_error, Area, DrawResult};
use crate::error::Error;
use crate::output::campaign_row::RunRow;
use plotters::prelude::*;

const PANEL_PX: (u32, u32) = (520, 340);
const HEADER_PX: u32 = 64;
/// Bins of a histogram.
const BINS: usize = 30;
/// Runs marked as the worst by reserve.
const WORST: usize = 10;

type Column = fn(&RunRow) -> Option<f64>;

const HISTOGRAMS: [(&str, &str, Column); 6] = [
    ("Radius error", "dr (m)", |r| r.delta_r_m),
    ("Speed error", "dV (m/s)", |r| r.delta_v_mps),
    ("Flight-path angle error", "dgamma (deg)", |r| {
        r.delta_gamma_deg
    }),
    ("Inclination error", "di (deg)", |r| r.delta_i_deg),
    ("Eccentricity error", "de", |r| r.delta_e),
    (
        "Propellant reserve",
        "last-stage propellant left (kg)",
        |r| r.reserve_kg,
    ),
];

/// Histograms of the errors and the reserve (runs flown to cut-off).
pub fn render_histograms(title: &str, rows: &[RunRow]) -> Result<String, Error> {
    let mut svg = String::new();
    {
        let size = (PANEL_PX.0 * 3, HEADER_PX + 2 * PANEL_PX.1);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let draw = || -> DrawResult<()> {
            root.fill(&WHITE)?;
            let (header, body) = root.split_vertically(HEADER_PX);
            let flown = rows.iter().filter(|r| r.delta_r_m.is_some()).count();
            draw_header(
                &header,
                &format!("Dispersion campaign {title}"),
                &[format!("{flown} of {} runs flown to cut-off", rows.len())],
            )?;
            for (&(name, x_label, get), cell) in HISTOGRAMS.iter().zip(body.split_evenly((2, 3))) {
                let v: Vec<f64> = rows
                    .iter()
                    .filter_map(get)
                    .filter(|x| x.is_finite())
                    .collect();
                histogram(&cell, name, x_label, &v)?;
            }
            root.present()?;
            Ok(())
        };
        draw().map_err(drawing_error)?;
    }
    Ok(svg)
}

fn histogram(area: &Area, title: &str, x_label: &str, v: &[f64]) -> DrawResult<()> {
    let (x0, x1) = range(&[v], &[]);
    let width = (x1 - x0) / BINS as f64;
    let mut counts = [0usize; BINS];
    for &x in v {
        let k = (((x - x0) / width) as usize).min(BINS - 1);
        counts[k] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(34)
        .y_label_area_size(50)
        .build_cartesian_2d(x0..x1, 0.0..top)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("runs")
        .x_labels(5)
        .y_labels(5)
        .x_label_formatter(&|x| format!("{x:.3e}"))
        .label_style(("sans-serif", 11))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    chart.draw_series(counts.iter().enumerate().map(|(k, &c)| {
        let a = x0 + k as f64 * width;
        Rectangle::new(
            [(a, 0.0), (a + width, c as f64)],
            color(0).mix(0.7).filled(),
        )
    }))?;
    if v.is_empty() {
        chart.plotting_area().strip_coord_spec().draw(&Text::new(
            "n/a: no run flown to cut-off",
            (10, 10),
            ("sans-serif", 13).into_font().color(&RGBColor(120, 0, 0)),
        ))?;
    }
    Ok(())
}

/// The worst runs: the [`WORST`] smallest reserves and every run that did not reach the
/// orbit (failed runs without a cut-off have no point and are counted in the header).
fn worst(rows: &[RunRow]) -> Vec<&RunRow> {
    let mut by_reserve: Vec<&RunRow> = rows.iter().filter(|r| r.reserve_kg.is_some()).collect();
    by_reserve.sort_by(|a, b| {
        a.reserve_kg
            .partial_cmp(&b.reserve_kg)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut out: Vec<&RunRow> = by_reserve.into_iter().take(WORST).collect();
    for r in rows
        .iter()
        .filter(|r| !r.outcome.success() && r.reserve_kg.is_some())
    {
        if !out.iter().any(|o| o.run == r.run) {
            out.push(r);
        }
    }
    out
}

/// Scatter of dr against dV and of the reserve against peak q, worst runs labelled.
pub fn render_worst(title: &str, rows: &[RunRow]) -> Result<String, Error> {
    let panels: [(&str, &str, &str, Column, Column); 2] = [
        (
            "Insertion errors",
            "dr (m)",
            "dV (m/s)",
            |r| r.delta_r_m,
            |r| r.delta_v_mps,
        ),
        (
            "Reserve and peak q",
            "peak q (Pa)",
            "reserve (kg)",
            |r| r.peak_q_pa,
            |r| r.reserve_kg,
        ),
    ];
    let bad = worst(rows);
    let unflown = rows.iter().filter(|r| r.reserve_kg.is_none()).count();
    let mut svg = String::new();
    {
        let size = (PANEL_PX.0 * 2, HEADER_PX + PANEL_PX.1);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let draw = || -> DrawResult<()> {
            root.fill(&WHITE)?;
            let (header, body) = root.split_vertically(HEADER_PX);
            draw_header(
                &header,
                &format!("Worst runs of {title}"),
                &[format!(
                    "red: the {WORST} smallest reserves and every run that missed; {unflown} run(s) without a cut-off not drawn"
                )],
            )?;
            for (&(name, xl, yl, fx, fy), cell) in panels.iter().zip(body.split_evenly((1, 2))) {
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter_map(|r| Some((fx(r)?, fy(r)?)))
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect();
                let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
                let ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
                let (x0, x1) = range(&[&xs], &[]);
                let (y0, y1) = range(&[&ys], &[]);
                let mut chart = ChartBuilder::on(&cell)
                    .caption(name, ("sans-serif", 16))
                    .margin(10)
                    .x_label_area_size(34)
                    .y_label_area_size(70)
                    .build_cartesian_2d(x0..x1, y0..y1)?;
                chart
                    .configure_mesh()
                    .x_desc(xl)
                    .y_desc(yl)
                    .x_labels(5)
                    .y_labels(5)
                    .x_label_formatter(&|x| format!("{x:.3e}"))
                    .y_label_formatter(&|y| format!("{y:.3e}"))
                    .label_style(("sans-serif", 11))
                    .light_line_style(RGBColor(235, 235, 235))
                    .draw()?;
                chart.draw_series(
                    pts.iter()
                        .map(|&p| Circle::new(p, 2, color(0).mix(0.6).filled())),
                )?;
                for r in &bad {
                    if let (Some(a), Some(b)) = (fx(r), fy(r)) {
                        if a.is_finite() && b.is_finite() {
                            chart.draw_series(std::iter::once(Circle::new(
                                (a, b),
                                4,
                                color(1).filled(),
                            )))?;
                            chart.draw_series(std::iter::once(Text::new(
                                format!("{}", r.run),
                                (a, b),
                                ("sans-serif", 11).into_font().color(&color(1)),
                            )))?;
                        }
                    }
                }
            }
            root.present()?;
            Ok(())
        };
        draw().map_err(drawing_error)?;
    }
    Ok(svg)
}
