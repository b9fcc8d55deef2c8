//! Figures with plotters, each written as PNG and SVG: maps of points coloured by category
//! (capture outcomes) or by a value with a colour bar (F/N), and line plots (trajectories,
//! sweeps). Text uses the DejaVu Sans font shipped in `assets/fonts`, so no system font is
//! needed.

use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::anyhow;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const SIZE: (u32, u32) = (960, 720);

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded file is a valid TrueType font; a failure here is a build defect.
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("assets/fonts/DejaVuSans.ttf is not a usable font"));
    });
}

/// Axis labels and title of a figure.
#[derive(Clone, Debug)]
pub struct Labels<'a> {
    pub title: &'a str,
    pub x: &'a str,
    pub y: &'a str,
}

/// A named set of points drawn in one colour.
pub struct Category<'a> {
    pub name: &'a str,
    pub colour: RGBColor,
    pub points: Vec<(f64, f64)>,
}

/// Colours of the capture outcomes: in, out, retained, failed.
pub const OUTCOME_COLOURS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(60, 60, 60),
];

/// A figure that can be drawn on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static;
}

/// Draws `figure` at `size` into `<stem>.png` and `<stem>.svg`, each written whole (to a
/// temporary file, then renamed) or not at all; returns their paths.
fn render_sized(
    stem: &Path,
    size: (u32, u32),
    figure: &impl Figure,
) -> anyhow::Result<[PathBuf; 2]> {
    register_font();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    crate::output::write_with(&png, |part| {
        let root = BitMapBackend::new(part, size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(failed)
    })?;
    crate::output::write_with(&svg, |part| {
        let root = SVGBackend::new(part, size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(failed)
    })?;
    Ok([png, svg])
}

/// [`render_sized`] at the standard size.
fn render(stem: &Path, figure: &impl Figure) -> anyhow::Result<[PathBuf; 2]> {
    render_sized(stem, SIZE, figure)
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        let mid = if lo.is_finite() { lo } else { 0.0 };
        return (mid - 1.0, mid + 1.0);
    }
    let pad = 0.03 * (hi - lo);
    (lo - pad, hi + pad)
}

fn failed<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

/// The legend of a chart's labelled series, on a white box at the top right.
fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    size: u32,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", size))
        .draw()
        .map_err(failed)?;
    Ok(())
}

/// The chart frame shared by the figures: title, axes, labels.
fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    labels: &Labels,
    x: (f64, f64),
    y: (f64, f64),
) -> anyhow::Result<
    ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .caption(labels.title, ("sans-serif", 26))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(failed)?;
    Ok(chart)
}

struct CategoryMap<'a> {
    labels: &'a Labels<'a>,
    categories: &'a [Category<'a>],
}

impl Figure for CategoryMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let all = || self.categories.iter().flat_map(|c| c.points.iter());
        let x = range(all().map(|p| p.0));
        let y = range(all().map(|p| p.1));
        root.fill(&WHITE).map_err(failed)?;
        let mut chart = frame(root, self.labels, x, y)?;
        for c in self.categories.iter().filter(|c| !c.points.is_empty()) {
            let colour = c.colour;
            chart
                .draw_series(c.points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(failed)?
                .label(format!("{} ({})", c.name, c.points.len()))
                .legend(move |(x, y)| Circle::new((x + 8, y), 5, colour.filled()));
        }
        legend(&mut chart, 16)?;
        Ok(())
    }
}

/// Points of several categories with a legend (e.g. capture outcomes on (s, theta)).
pub fn category_map(
    stem: &Path,
    labels: &Labels,
    categories: &[Category],
) -> anyhow::Result<[PathBuf; 2]> {
    render(stem, &CategoryMap { labels, categories })
}

/// A blue-white-red colour for t in [0, 1].
fn ramp(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |a: [f64; 3], b: [f64; 3], u: f64| {
        RGBColor(
            (a[0] + (b[0] - a[0]) * u).round() as u8,
            (a[1] + (b[1] - a[1]) * u).round() as u8,
            (a[2] + (b[2] - a[2]) * u).round() as u8,
        )
    };
    let (blue, white, red) = ([49.0, 54.0, 149.0], [247.0; 3], [165.0, 0.0, 38.0]);
    if t < 0.5 {
        mix(blue, white, 2.0 * t)
    } else {
        mix(white, red, 2.0 * t - 1.0)
    }
}

struct ValueMap<'a> {
    labels: &'a Labels<'a>,
    value_name: &'a str,
    points: &'a [(f64, f64, f64)],
    bounds: (f64, f64),
    /// A path drawn over the map (for instance an optimum), with its name.
    path: Option<(&'a str, &'a [(f64, f64)])>,
}

impl Figure for ValueMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (lo, hi) = self.bounds;
        let x = range(self.points.iter().map(|p| p.0));
        let y = range(self.points.iter().map(|p| p.1));
        root.fill(&WHITE).map_err(failed)?;
        let (main, bar) = root.split_horizontally(SIZE.0 - 140);
        let mut chart = frame(&main, self.labels, x, y)?;
        chart
            .draw_series(self.points.iter().map(|&(x, y, v)| {
                let t = if v.is_finite() {
                    (v - lo) / (hi - lo)
                } else {
                    1.0
                };
                Circle::new((x, y), 3, ramp(t).filled())
            }))
            .map_err(failed)?;
        if let Some((name, path)) = self.path {
            chart
                .draw_series(LineSeries::new(path.iter().copied(), BLACK.stroke_width(3)))
                .map_err(failed)?
                .label(name)
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(3)));
            legend(&mut chart, 16)?;
        }
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(60)
            .margin_bottom(64)
            .margin_right(16)
            .y_label_area_size(64)
            .caption(self.value_name, ("sans-serif", 18))
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(failed)?;
        scale
            .configure_mesh()
            .disable_x_mesh()
            .disable_y_mesh()
            .disable_x_axis()
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(failed)?;
        let steps = 100;
        scale
            .draw_series((0..steps).map(|i| {
                let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
                Rectangle::new(
                    [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
                    ramp(0.5 * (a + b)).filled(),
                )
            }))
            .map_err(failed)?;
        Ok(())
    }
}

/// Points coloured by a value on [lo, hi] (clipped; non-finite values at hi), with a colour bar.
pub fn value_map(
    stem: &Path,
    labels: &Labels,
    value_name: &str,
    points: &[(f64, f64, f64)],
    bounds: (f64, f64),
) -> anyhow::Result<[PathBuf; 2]> {
    render(
        stem,
        &ValueMap {
            labels,
            value_name,
            points,
            bounds,
            path: None,
        },
    )
}

/// [`value_map`] with a named path drawn over it.
pub fn value_map_with_path(
    stem: &Path,
    labels: &Labels,
    value_name: &str,
    points: &[(f64, f64, f64)],
    bounds: (f64, f64),
    path: (&str, &[(f64, f64)]),
) -> anyhow::Result<[PathBuf; 2]> {
    render(
        stem,
        &ValueMap {
            labels,
            value_name,
            points,
            bounds,
            path: Some(path),
        },
    )
}

struct LinePlot<'a> {
    labels: &'a Labels<'a>,
    series: &'a [(&'a str, Vec<(f64, f64)>)],
}

impl Figure for LinePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let all = || self.series.iter().flat_map(|s| s.1.iter());
        let x = range(all().map(|p| p.0));
        let y = range(all().map(|p| p.1));
        root.fill(&WHITE).map_err(failed)?;
        let mut chart = frame(root, self.labels, x, y)?;
        for (i, (name, points)) in self.series.iter().enumerate() {
            let colour = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(failed)?
                .label(*name)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        if self.series.len() > 1 {
            legend(&mut chart, 16)?;
        }
        Ok(())
    }
}

/// Lines, one per named series, with a legend when there are several.
pub fn line_plot(
    stem: &Path,
    labels: &Labels,
    series: &[(&str, Vec<(f64, f64)>)],
) -> anyhow::Result<[PathBuf; 2]> {
    render(stem, &LinePlot { labels, series })
}

/// One panel of a [`panel_grid`].
pub struct Panel<'a> {
    pub title: String,
    pub series: Vec<(String, Vec<(f64, f64)>)>,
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
        let body = root
            .titled(self.title, ("sans-serif", 26))
            .map_err(failed)?;
        let areas = body.split_evenly((self.rows, self.columns));
        for (area, panel) in areas.iter().zip(self.panels) {
            let all = || panel.series.iter().flat_map(|s| s.1.iter());
            let x = range(all().map(|p| p.0));
            let y = range(all().map(|p| p.1));
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(32)
                .y_label_area_size(48)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)
                .map_err(failed)?;
            chart
                .configure_mesh()
                .x_desc(panel.x)
                .y_desc(panel.y)
                .label_style(("sans-serif", 11))
                .axis_desc_style(("sans-serif", 13))
                .x_labels(5)
                .y_labels(5)
                .draw()
                .map_err(failed)?;
            for (i, (name, points)) in panel.series.iter().enumerate() {
                let colour = Palette99::pick(i).to_rgba();
                chart
                    .draw_series(LineSeries::new(
                        points.iter().copied(),
                        colour.stroke_width(2),
                    ))
                    .map_err(failed)?
                    .label(name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 14, y)], colour.stroke_width(2))
                    });
            }
            legend(&mut chart, 10)?;
        }
        Ok(())
    }
}

/// A rows x columns grid of line-plot panels under one title (1500 x 1200 pixels).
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
    render_sized(stem, (1500, 1200), &figure)
}
