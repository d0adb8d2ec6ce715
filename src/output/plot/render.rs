//! Drawing the sheet of `ascent plot` with plotters' SVG backend: a header with the title
//! and the legend, then the panels of [`super::layout::SHEET`]; events are dashed vertical
//! lines, the q limit a dashed red horizontal line, a missing quantity an "n/a" note.

use super::layout::{needs, range, values, Panel, Quantity, COLUMNS, SHEET};
use super::run::Run;
use crate::error::Error;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Width and height of one panel (px).
pub const PANEL_PX: (u32, u32) = (640, 300);
/// Height of the header (title and legend, px).
pub const HEADER_PX: u32 = 64;

/// Run colours, in legend order (cycled past eight runs).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

pub(crate) type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// What the sheet needs besides the runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheetOptions {
    /// Dynamic-pressure limit (Pa) drawn on the q panel, when known.
    pub q_limit_pa: Option<f64>,
    /// Planet rotation rate (rad/s) for the Earth-fixed longitude of the ground track.
    pub rotation_rad_s: f64,
}

/// The colour of run `k`.
pub fn color(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// Runs of consecutive points with both coordinates finite (NaN fields are gaps).
pub(crate) fn segments(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            if let Some(s) = out.last_mut() {
                s.push((a, b));
            }
        } else if out.last().is_some_and(|s| !s.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// Turn a plotters failure into the crate error.
pub(crate) fn drawing_error(e: Box<dyn std::error::Error>) -> Error {
    Error::Output(format!("drawing the plot: {e}"))
}

/// Header: a title line and a legend line (one coloured stroke and name per run).
pub(crate) fn draw_header(area: &Area, title: &str, names: &[String]) -> DrawResult<()> {
    area.draw(&Text::new(
        title.to_string(),
        (12, 10),
        ("sans-serif", 20).into_font(),
    ))?;
    let mut x = 12;
    for (k, name) in names.iter().enumerate() {
        area.draw(&PathElement::new(
            vec![(x, 46), (x + 28, 46)],
            color(k).stroke_width(3),
        ))?;
        area.draw(&Text::new(
            name.clone(),
            (x + 34, 39),
            ("sans-serif", 14).into_font(),
        ))?;
        x += 44 + 8 * name.chars().count() as i32;
    }
    Ok(())
}

/// The legend name of a run: its label, and the mission name when that differs.
fn legend_name(run: &Run) -> String {
    if run.mission == run.label {
        run.label.clone()
    } else {
        format!("{} ({})", run.label, run.mission)
    }
}

/// Render the whole sheet to an SVG document.
pub fn render_sheet(runs: &[Run], opts: &SheetOptions) -> Result<String, Error> {
    let rows = SHEET.len().div_ceil(COLUMNS) as u32;
    let size = (PANEL_PX.0 * COLUMNS as u32, HEADER_PX + PANEL_PX.1 * rows);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let draw = || -> DrawResult<()> {
            root.fill(&WHITE)?;
            let (header, body) = root.split_vertically(HEADER_PX);
            let mut missions: Vec<&str> = Vec::new();
            for r in runs {
                if !missions.contains(&r.mission.as_str()) {
                    missions.push(&r.mission);
                }
            }
            let title = format!(
                "Ascent profiles: {} (dashed verticals: events; Figs. 6.1-6.6)",
                missions.join(", ")
            );
            let names: Vec<String> = runs.iter().map(legend_name).collect();
            draw_header(&header, &title, &names)?;
            for (panel, cell) in SHEET
                .iter()
                .zip(body.split_evenly((rows as usize, COLUMNS)))
            {
                draw_panel(&cell, panel, runs, opts)?;
            }
            root.present()?;
            Ok(())
        };
        draw().map_err(drawing_error)?;
    }
    Ok(svg)
}

/// One panel: every run's curve, the events, the q limit and "n/a" notes.
fn draw_panel(area: &Area, panel: &Panel, runs: &[Run], opts: &SheetOptions) -> DrawResult<()> {
    let mut curves = Vec::new();
    let mut notes = Vec::new();
    for (k, run) in runs.iter().enumerate() {
        match (
            values(run, panel.x, opts.rotation_rad_s),
            values(run, panel.y, opts.rotation_rad_s),
        ) {
            (Some(x), Some(y)) => curves.push((k, run, x, y)),
            _ => notes.push(format!(
                "n/a: {} has no {}",
                run.label,
                if values(run, panel.x, 0.0).is_none() {
                    needs(panel.x)
                } else {
                    needs(panel.y)
                }
            )),
        }
    }
    let timed = panel.x == Quantity::Time;
    let limit_kpa = opts.q_limit_pa.filter(|_| panel.q_limit).map(|q| q * 1e-3);
    let event_times: Vec<f64> = if timed {
        runs.iter()
            .flat_map(|r| r.events.iter().map(|e| e.t_s))
            .collect()
    } else {
        Vec::new()
    };
    let xs: Vec<&[f64]> = curves.iter().map(|c| c.2.as_slice()).collect();
    let ys: Vec<&[f64]> = curves.iter().map(|c| c.3.as_slice()).collect();
    let (x0, x1) = range(&xs, &event_times);
    let (y0, y1) = range(&ys, limit_kpa.as_slice());
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(58)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label)
        .y_desc(panel.y_label)
        .x_labels(8)
        .y_labels(6)
        .label_style(("sans-serif", 11))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (k, run, x, y) in &curves {
        for seg in segments(x, y) {
            chart.draw_series(LineSeries::new(seg, color(*k).stroke_width(2)))?;
        }
        if timed {
            draw_events(&mut chart, run, *k, (y0, y1))?;
        } else {
            // Events as dots on the track (the profile has a row at every event).
            let t = &run.profile.t_s;
            let dots = run.events.iter().filter_map(|e| {
                let i = (0..t.len())
                    .min_by(|&a, &b| (t[a] - e.t_s).abs().total_cmp(&(t[b] - e.t_s).abs()))?;
                (x[i].is_finite() && y[i].is_finite()).then_some((x[i], y[i]))
            });
            chart.draw_series(dots.map(|p| Circle::new(p, 3, color(*k).filled())))?;
        }
    }
    if let Some(q) = limit_kpa {
        let red = RGBColor(200, 0, 0);
        chart.draw_series(DashedLineSeries::new(
            vec![(x0, q), (x1, q)],
            6,
            4,
            red.stroke_width(2),
        ))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((x0 + 0.4 * (x1 - x0), q))
                + Text::new(
                    format!("q limit {q:.3} kPa"),
                    (6, 4),
                    ("sans-serif", 11).into_font().color(&red),
                ),
        ))?;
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

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A run's events as dashed verticals, labelled at the top (labels of run k stacked k
/// lines down so overlays stay readable).
fn draw_events(chart: &mut Chart, run: &Run, k: usize, (y0, y1): (f64, f64)) -> DrawResult<()> {
    for e in &run.events {
        chart.draw_series(DashedLineSeries::new(
            vec![(e.t_s, y0), (e.t_s, y1)],
            4,
            4,
            color(k).mix(0.7).stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((e.t_s, y1))
                + Text::new(
                    e.label.clone(),
                    (3, 3 + 12 * k as i32),
                    ("sans-serif", 10).into_font().color(&color(k)),
                ),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_split_at_gaps() {
        let n = f64::NAN;
        let s = segments(&[0.0, 1.0, 2.0, 3.0, 4.0], &[1.0, n, 2.0, 3.0, n]);
        assert_eq!(s, vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
        assert!(segments(&[n], &[1.0]).is_empty());
    }
}
