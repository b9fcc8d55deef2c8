//! Line plots and grids of line-plot panels: Okabe–Ito colours, a marker shape per series on
//! short series, vertical error bars where a series has them, the legend beside the data.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, line_colour, Marker, MARKERS_UP_TO};
use super::{
    axes, draw_legend, failed, legend_width, range, render, render_sized, titled, Chart, Entry,
    Figure, Labels, Symbol, FRAME, PANEL_FRAME,
};

/// A named series of points, with an optional error (one standard error, say) at each.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub errors: Option<Vec<f64>>,
}

impl Series {
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            errors: None,
        }
    }

    /// The series with error bars of half-length `errors[i]` at point i.
    pub fn with_errors(mut self, errors: Vec<f64>) -> Series {
        debug_assert_eq!(errors.len(), self.points.len());
        self.errors = Some(errors);
        self
    }

    fn marker(&self, i: usize) -> Option<Marker> {
        (self.points.len() <= MARKERS_UP_TO).then(|| Marker::of(i))
    }

    /// The y extent of the series, error bars included.
    fn y_values(&self) -> impl Iterator<Item = f64> + '_ {
        self.points.iter().enumerate().flat_map(move |(k, p)| {
            let e = self
                .errors
                .as_ref()
                .map_or(0.0, |e| e[k].max(0.0))
                .min(f64::MAX);
            let e = if e.is_finite() { e } else { 0.0 };
            [p.1 - e, p.1 + e]
        })
    }
}

/// Legend entries; `note_errors` adds "(+- 1 s.e.)" to series with error bars.
fn entries(series: &[Series], note_errors: bool) -> Vec<Entry> {
    series
        .iter()
        .enumerate()
        .map(|(i, s)| Entry {
            text: if note_errors && s.errors.is_some() {
                format!("{} (+- 1 s.e.)", s.name)
            } else {
                s.name.clone()
            },
            colour: line_colour(i),
            symbol: Symbol::Line(s.marker(i)),
        })
        .collect()
}

/// Whether the error bars of two series overlap at an x they share.
fn bars_overlap(a: &Series, b: &Series) -> bool {
    let (Some(ea), Some(eb)) = (&a.errors, &b.errors) else {
        return false;
    };
    a.points.iter().zip(ea).any(|(p, e)| {
        b.points
            .iter()
            .zip(eb)
            .any(|(q, f)| p.0 == q.0 && (p.1 - q.1).abs() < e + f)
    })
}

/// Draws the series on a chart spanning `x_span` along x: lines, error bars, markers of
/// radius `r`. Where the error bars of series overlap, the series with bars are moved
/// sideways by a little (1.5 % of the span apart), so that they do not hide each other;
/// series without bars stay where they are.
fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &[Series],
    x_span: f64,
    r: i32,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let barred: Vec<usize> = (0..series.len())
        .filter(|&i| series[i].errors.is_some())
        .collect();
    let dodge = barred.iter().enumerate().any(|(k, &i)| {
        barred[k + 1..]
            .iter()
            .any(|&j| bars_overlap(&series[i], &series[j]))
    });
    for (i, s) in series.iter().enumerate() {
        let colour = line_colour(i);
        let shift = match barred.iter().position(|&b| b == i) {
            Some(rank) if dodge => (rank as f64 - 0.5 * (barred.len() - 1) as f64) * 0.015 * x_span,
            _ => 0.0,
        };
        let points: Vec<(f64, f64)> = s.points.iter().map(|&(x, y)| (x + shift, y)).collect();
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(failed)?;
        if let Some(errors) = &s.errors {
            chart
                .draw_series(
                    points
                        .iter()
                        .zip(errors)
                        .filter(|(_, e)| e.is_finite())
                        .map(|(&(x, y), &e)| {
                            ErrorBar::new_vertical(
                                x,
                                y - e,
                                y,
                                y + e,
                                colour.stroke_width(2),
                                2 * r as u32,
                            )
                        }),
                )
                .map_err(failed)?;
        }
        if let Some(marker) = s.marker(i) {
            draw_markers(chart, &points, marker, colour, r)?;
        }
    }
    Ok(())
}

/// Markers of one shape at `points` (a shape a type: one call per shape).
fn draw_markers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: &[(f64, f64)],
    marker: Marker,
    colour: RGBColor,
    r: i32,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let st = colour.filled();
    let at = points.iter().copied();
    match marker {
        Marker::Circle => chart
            .draw_series(at.map(|p| EmptyElement::at(p) + Circle::new((0, 0), r, st)))
            .map(|_| ()),
        Marker::Square => chart
            .draw_series(at.map(|p| EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], st)))
            .map(|_| ()),
        Marker::Triangle => chart
            .draw_series(at.map(|p| EmptyElement::at(p) + TriangleMarker::new((0, 0), r + 2, st)))
            .map(|_| ()),
        Marker::Diamond => chart
            .draw_series(at.map(|p| {
                EmptyElement::at(p)
                    + Polygon::new(vec![(0, -r - 2), (r + 1, 0), (0, r + 2), (-r - 1, 0)], st)
            }))
            .map(|_| ()),
    }
    .map_err(failed)
}

struct LinePlot<'a> {
    labels: &'a Labels<'a>,
    series: &'a [Series],
}

impl Figure for LinePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(failed)?;
        let x = range(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        );
        let y = range(self.series.iter().flat_map(|s| s.y_values()));
        let body = titled(root, self.labels.title)?;
        let legend = entries(self.series, true);
        let (plot, side) = if self.series.len() > 1 {
            let width = legend_width(&body, &legend, style::LEGEND);
            let (w, _) = body.dim_in_pixel();
            body.split_horizontally(w.saturating_sub(width))
        } else {
            let (w, _) = body.dim_in_pixel();
            body.split_horizontally(w)
        };
        let mut chart = axes(&plot, FRAME, (self.labels.x, self.labels.y), x, y)?;
        draw_series(&mut chart, self.series, x.1 - x.0, 6)?;
        if self.series.len() > 1 {
            draw_legend(&side, &legend, style::LEGEND, 2 * FRAME.margin as i32)?;
        }
        Ok(())
    }
}

/// Lines, one per named series, with a legend beside them when there are several.
pub fn line_plot(stem: &Path, labels: &Labels, series: &[Series]) -> anyhow::Result<[PathBuf; 2]> {
    render(stem, &LinePlot { labels, series })
}

/// One panel of a [`panel_grid`]; every panel of a grid has the same series names, in the
/// same order (they share one legend).
pub struct Panel<'a> {
    pub title: String,
    pub series: Vec<Series>,
    pub x: &'a str,
    pub y: &'a str,
}

struct PanelGrid<'a> {
    title: &'a str,
    rows: usize,
    columns: usize,
    panels: &'a [Panel<'a>],
}

impl Figure for PanelGrid<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(failed)?;
        let body = titled(root, self.title)?;
        // One legend for the grid, in a row under the title.
        let legend = self
            .panels
            .first()
            .map(|p| entries(&p.series, false))
            .unwrap_or_default();
        let size = style::LEGEND;
        let (row, grid) = body.split_vertically(2 * size + 8);
        let mut x = 0;
        for e in &legend {
            let width = legend_width(&row, std::slice::from_ref(e), size) as i32;
            let cell = row.clone().shrink((x, 0), (width as u32, 2 * size + 8));
            draw_legend(&cell, std::slice::from_ref(e), size, size as i32)?;
            x += width;
        }
        let areas = grid.split_evenly((self.rows, self.columns));
        for (area, panel) in areas.iter().zip(self.panels) {
            let x = range(
                panel
                    .series
                    .iter()
                    .flat_map(|s| s.points.iter().map(|p| p.0)),
            );
            let y = range(panel.series.iter().flat_map(|s| s.y_values()));
            let inner = area
                .titled(&panel.title, ("sans-serif", style::PANEL_TITLE))
                .map_err(failed)?;
            let mut chart = axes(&inner, PANEL_FRAME, (panel.x, panel.y), x, y)?;
            draw_series(&mut chart, &panel.series, x.1 - x.0, 4)?;
        }
        Ok(())
    }
}

/// A rows x columns grid of line-plot panels under one title and one legend (1500 x 1200
/// pixels for 3 x 3, 1500 x 560 for one row).
pub fn panel_grid(
    stem: &Path,
    title: &str,
    (rows, columns): (usize, usize),
    panels: &[Panel],
) -> anyhow::Result<[PathBuf; 2]> {
    let figure = PanelGrid {
        title,
        rows,
        columns,
        panels,
    };
    let height = (80 + 370 * rows as u32).clamp(560, 1200);
    render_sized(stem, (1500, height), &figure)
}

#[cfg(test)]
mod tests {
    use super::{bars_overlap, Series};

    #[test]
    fn only_overlapping_error_bars_count_as_overlapping() {
        let at =
            |y: f64, e: f64| Series::new("s", vec![(0.0, y), (1.0, y)]).with_errors(vec![e; 2]);
        // Fall-in near 72 % and fall-out near 28 %, bars of 1.4 points: apart.
        assert!(!bars_overlap(&at(72.0, 1.4), &at(28.0, 1.4)));
        // Two families a point apart with bars of 1.8 points: they overlap.
        assert!(bars_overlap(&at(73.0, 1.8), &at(72.0, 1.8)));
        // A series without bars overlaps nothing.
        assert!(!bars_overlap(
            &at(73.0, 1.8),
            &Series::new("s", vec![(0.0, 73.0)])
        ));
    }
}
