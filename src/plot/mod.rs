//! Figures with plotters, each written as PNG and SVG in one style (`style`): line plots with
//! markers and error bars (`lines`), grids of panels (`lines`), filled maps of cells coloured
//! by category or by a field with a colour bar, drawn in the plane of (s, theta) or seen from
//! above with equal scales (`maps`), the rim's outlines and the cells of seeds and grids
//! (`rim`), and shaded pictures of the surface itself (`render`). Legends stand beside the
//! data, never over it. Text uses the DejaVu Sans font shipped in `assets/fonts`, so no system
//! font is needed.

use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::anyhow;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

mod lines;
mod maps;
pub mod render;
pub mod rim;
pub mod style;

pub use lines::{line_plot, panel_grid, Panel, Series};
pub use maps::{map, Cell, Fill, Map, Overlay};
pub use style::OUTCOME_COLOURS;

const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// The standard figure size in pixels.
pub const SIZE: (u32, u32) = (960, 720);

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

/// The range of `values` with a 3 % margin (a unit range around a single value).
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

/// The sizes of a chart's frame: margin, label areas and type.
#[derive(Clone, Copy, Debug)]
struct Frame {
    margin: u32,
    x_label_area: u32,
    y_label_area: u32,
    tick: u32,
    axis_label: u32,
}

const FRAME: Frame = Frame {
    margin: 16,
    x_label_area: 56,
    y_label_area: 84,
    tick: style::TICK,
    axis_label: style::AXIS_LABEL,
};

const PANEL_FRAME: Frame = Frame {
    margin: 10,
    x_label_area: 46,
    y_label_area: 70,
    tick: style::PANEL_TICK,
    axis_label: style::PANEL_AXIS_LABEL,
};

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Widens the narrower of the ranges `x`, `y` about its middle so that one unit is as many
/// pixels along x as along y in `area` framed by `frame` (for anything drawn in space). The
/// plotting area's size is measured by building the frame once (which draws nothing).
fn equal_aspect<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: Frame,
    x: (f64, f64),
    y: (f64, f64),
) -> anyhow::Result<((f64, f64), (f64, f64))>
where
    DB::ErrorType: 'static,
{
    let (pw, ph) = ChartBuilder::on(area)
        .margin(frame.margin)
        .x_label_area_size(frame.x_label_area)
        .y_label_area_size(frame.y_label_area)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(failed)?
        .plotting_area()
        .dim_in_pixel();
    let (pw, ph) = (pw.max(1) as f64, ph.max(1) as f64);
    let (ux, uy) = ((x.1 - x.0) / pw, (y.1 - y.0) / ph);
    let widen = |r: (f64, f64), pixels: f64, unit: f64| {
        let (mid, half) = (0.5 * (r.0 + r.1), 0.5 * unit * pixels);
        (mid - half, mid + half)
    };
    Ok(if ux > uy {
        (x, widen(y, ph, ux))
    } else {
        (widen(x, pw, uy), y)
    })
}

/// Axes with ticks and labels on `area` (no title: the caller draws it).
fn axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    frame: Frame,
    (x_desc, y_desc): (&str, &str),
    x: (f64, f64),
    y: (f64, f64),
) -> anyhow::Result<Chart<'a, DB>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(frame.margin)
        .x_label_area_size(frame.x_label_area)
        .y_label_area_size(frame.y_label_area)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(failed)?;
    let (xs, ys) = (x.1 - x.0, y.1 - y.0);
    let x_format = move |v: &f64| style::tick_label(*v, xs);
    let y_format = move |v: &f64| style::tick_label(*v, ys);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(("sans-serif", frame.tick))
        .axis_desc_style(("sans-serif", frame.axis_label))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()
        .map_err(failed)?;
    Ok(chart)
}

/// A legend entry: its symbol and text.
#[derive(Clone, Debug)]
struct Entry {
    text: String,
    colour: RGBColor,
    symbol: Symbol,
}

#[derive(Clone, Copy, Debug)]
enum Symbol {
    /// A line, with a marker when the series has markers.
    Line(Option<style::Marker>),
    /// A filled square (a category of a map).
    Patch,
    /// A marker alone (a start or an end).
    Marker(style::Marker),
}

/// The width in pixels a legend of `entries` needs at type size `size`.
fn legend_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    size: u32,
) -> u32 {
    let font = TextStyle::from(("sans-serif", size).into_font());
    let widest = entries
        .iter()
        .map(|e| {
            area.estimate_text_size(&e.text, &font)
                .map_or(0, |(w, _)| w)
        })
        .max()
        .unwrap_or(0);
    widest + 3 * size + 24
}

/// The legend drawn in its own area beside the data (hand-drawn: plotters' series labels
/// are placed inside the plotting area, over the data).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    size: u32,
    top: i32,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let line = (1.5 * size as f64) as i32;
    for (k, e) in entries.iter().enumerate() {
        let y = top + k as i32 * line;
        let x = 8;
        let w = 2 * size as i32;
        match e.symbol {
            Symbol::Line(marker) => {
                area.draw(&PathElement::new(
                    [(x, y), (x + w, y)],
                    e.colour.stroke_width(3),
                ))
                .map_err(failed)?;
                if let Some(m) = marker {
                    draw_marker(area, (x + w / 2, y), m, e.colour)?;
                }
            }
            Symbol::Marker(m) => draw_marker(area, (x + w / 2, y), m, e.colour)?,
            Symbol::Patch => {
                let r = size as i32 / 2;
                area.draw(&Rectangle::new(
                    [(x + w / 2 - r, y - r), (x + w / 2 + r, y + r)],
                    e.colour.filled(),
                ))
                .map_err(failed)?;
            }
        }
        area.draw(&Text::new(
            e.text.clone(),
            (x + w + 8, y),
            TextStyle::from(("sans-serif", size).into_font()).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                ),
            ),
        ))
        .map_err(failed)?;
    }
    Ok(())
}

/// A marker of `shape` centred at a pixel of `area`.
fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    shape: style::Marker,
    colour: RGBColor,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let r = 6;
    let style = colour.filled();
    match shape {
        style::Marker::Circle => area.draw(&Circle::new((x, y), r, style)),
        style::Marker::Square => {
            area.draw(&Rectangle::new([(x - r, y - r), (x + r, y + r)], style))
        }
        style::Marker::Triangle => area.draw(&Polygon::new(
            vec![(x, y - r - 1), (x - r - 1, y + r), (x + r + 1, y + r)],
            style,
        )),
        style::Marker::Diamond => area.draw(&Polygon::new(
            vec![
                (x, y - r - 2),
                (x + r + 1, y),
                (x, y + r + 2),
                (x - r - 1, y),
            ],
            style,
        )),
    }
    .map_err(failed)
}

/// A figure's title across the top of `root`; returns the area below it.
fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> anyhow::Result<DrawingArea<DB, Shift>>
where
    DB::ErrorType: 'static,
{
    root.titled(title, ("sans-serif", style::TITLE))
        .map_err(failed)
}
