//! Filled maps: cells (polygons) coloured by category or by a field, with outlines, paths and
//! markers over them, on (s, theta) or seen from above with equal scales; the legend and the
//! colour bar stand beside the map. A colour bar whose field goes beyond its range ends in an
//! arrow and says so.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, field_colour, Marker};
use super::{
    axes, draw_legend, equal_aspect, failed, legend_width, range, render, titled, Entry, Figure,
    Labels, Symbol, FRAME,
};

/// A polygon of the map and its value (a category's index, or the field).
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub polygon: Vec<(f64, f64)>,
    pub value: f64,
}

/// How cells are coloured.
#[derive(Clone, Debug, PartialEq)]
pub enum Fill {
    /// Cell value k is category k: its name, colour and the count the legend shows.
    Categories(Vec<(String, RGBColor, usize)>),
    /// Viridis over `bounds`; values beyond are clipped, and the colour bar says so, naming
    /// the upper bound as `upper` (for instance "2 mu").
    Field {
        name: String,
        bounds: (f64, f64),
        upper: Option<String>,
    },
}

/// What is drawn over the cells.
#[derive(Clone, Debug, PartialEq)]
pub enum Overlay {
    /// A thin line (the rim's edges), in the legend when named.
    Outline {
        name: Option<String>,
        points: Vec<(f64, f64)>,
        colour: RGBColor,
    },
    /// A named thick line (pieces with the same name share one legend entry).
    Path {
        name: String,
        points: Vec<(f64, f64)>,
        colour: RGBColor,
    },
    /// A named marker (a start, an end).
    Point {
        name: String,
        at: (f64, f64),
        colour: RGBColor,
        marker: Marker,
    },
}

/// A map: cells, overlays, and whether x and y share one scale (anything drawn in space).
#[derive(Clone, Debug)]
pub struct Map<'a> {
    pub labels: Labels<'a>,
    pub equal_aspect: bool,
    pub cells: Vec<Cell>,
    pub fill: Fill,
    pub overlays: Vec<Overlay>,
    /// The x and y ranges to show (widened to equal scales when asked), overlays cut at
    /// them; `None`: everything.
    pub focus: Option<((f64, f64), (f64, f64))>,
}

impl Map<'_> {
    fn colour(&self, value: f64) -> RGBColor {
        match &self.fill {
            Fill::Categories(c) => c
                .get(value as usize)
                .map_or(RGBColor(128, 128, 128), |c| c.1),
            Fill::Field {
                bounds: (lo, hi), ..
            } => field_colour(if value.is_finite() {
                (value - lo) / (hi - lo)
            } else {
                1.0
            }),
        }
    }

    fn entries(&self) -> Vec<Entry> {
        let mut out = Vec::new();
        if let Fill::Categories(c) = &self.fill {
            for (name, colour, count) in c.iter().filter(|c| c.2 > 0) {
                out.push(Entry {
                    text: format!("{name} ({count})"),
                    colour: *colour,
                    symbol: Symbol::Patch,
                });
            }
        }
        for o in &self.overlays {
            let (text, colour, symbol) = match o {
                Overlay::Outline { name: None, .. } => continue,
                Overlay::Outline {
                    name: Some(name),
                    colour,
                    ..
                } => (name, *colour, Symbol::Line(None)),
                Overlay::Path { name, colour, .. } => (name, *colour, Symbol::Line(None)),
                Overlay::Point {
                    name,
                    colour,
                    marker,
                    ..
                } => (name, *colour, Symbol::Marker(*marker)),
            };
            if !out.iter().any(|e: &Entry| e.text == *text) {
                out.push(Entry {
                    text: text.clone(),
                    colour,
                    symbol,
                });
            }
        }
        out
    }

    fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let cells = self.cells.iter().flat_map(|c| c.polygon.iter().copied());
        let overlays = self.overlays.iter().flat_map(|o| match o {
            Overlay::Outline { points: p, .. } | Overlay::Path { points: p, .. } => p.clone(),
            Overlay::Point { at, .. } => vec![*at],
        });
        cells.chain(overlays)
    }
}

/// The parts of a polyline inside the box x by y, each segment cut at the box's sides
/// (Liang-Barsky; hand-written because plotters draws lines past a chart's edges).
fn clip(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut inside = true;
        for (den, num) in [
            (-dx, p.0 - x.0),
            (dx, x.1 - p.0),
            (-dy, p.1 - y.0),
            (dy, y.1 - p.1),
        ] {
            if den == 0.0 {
                inside &= num >= 0.0;
            } else if den < 0.0 {
                t0 = t0.max(num / den);
            } else {
                t1 = t1.min(num / den);
            }
        }
        if !inside || t0 >= t1 {
            open = false;
            continue;
        }
        let a = (p.0 + t0 * dx, p.1 + t0 * dy);
        let b = (p.0 + t1 * dx, p.1 + t1 * dy);
        match pieces.last_mut() {
            Some(piece) if open && t0 == 0.0 => piece.push(b),
            _ => pieces.push(vec![a, b]),
        }
        // The next segment continues this piece only if this one reached its own end.
        open = t1 == 1.0;
    }
    pieces
}

/// Where the field leaves the colour bar's range: below it, above it (or not finite).
fn clipped(map: &Map) -> (bool, bool) {
    match &map.fill {
        Fill::Field {
            bounds: (lo, hi), ..
        } => (
            map.cells.iter().any(|c| c.value < *lo),
            map.cells
                .iter()
                .any(|c| !c.value.is_finite() || c.value > *hi),
        ),
        Fill::Categories(_) => (false, false),
    }
}

impl Figure for Map<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(failed)?;
        let body = titled(root, self.labels.title)?;
        let legend = self.entries();
        let bar = matches!(self.fill, Fill::Field { .. });
        let mut side = legend_width(&body, &legend, style::LEGEND);
        if legend.is_empty() {
            side = 0;
        }
        if bar {
            side = side.max(170);
        }
        let (w, _) = body.dim_in_pixel();
        let (plot, right) = body.split_horizontally(w.saturating_sub(side));
        let (x, y) = self.focus.unwrap_or_else(|| {
            (
                range(self.points().map(|p| p.0)),
                range(self.points().map(|p| p.1)),
            )
        });
        let (x, y) = if self.equal_aspect {
            equal_aspect(&plot, FRAME, x, y)?
        } else {
            (x, y)
        };
        let mut chart = axes(&plot, FRAME, (self.labels.x, self.labels.y), x, y)?;
        chart
            .draw_series(self.cells.iter().map(|c| {
                let colour = self.colour(c.value);
                Polygon::new(c.polygon.clone(), colour.filled())
            }))
            .map_err(failed)?;
        // The cells' own edges in their colour: no white seams between neighbours.
        chart
            .draw_series(self.cells.iter().map(|c| {
                let mut ring = c.polygon.clone();
                ring.extend(c.polygon.first().copied());
                PathElement::new(ring, self.colour(c.value).stroke_width(1))
            }))
            .map_err(failed)?;
        let cut = |points: &[(f64, f64)]| match self.focus {
            Some(_) => clip(points, x, y),
            None => vec![points.to_vec()],
        };
        for o in &self.overlays {
            match o {
                Overlay::Outline { points, colour, .. } => chart
                    .draw_series(
                        cut(points)
                            .into_iter()
                            .map(|piece| PathElement::new(piece, colour.stroke_width(2))),
                    )
                    .map(|_| ()),
                Overlay::Path { points, colour, .. } => chart
                    .draw_series(
                        cut(points)
                            .into_iter()
                            .map(|piece| PathElement::new(piece, colour.stroke_width(3))),
                    )
                    .map(|_| ()),
                Overlay::Point {
                    at, colour, marker, ..
                } => {
                    let st = colour.filled();
                    let ring = BLACK.stroke_width(1);
                    match marker {
                        Marker::Circle => chart
                            .draw_series([EmptyElement::at(*at)
                                + Circle::new((0, 0), 8, st)
                                + Circle::new((0, 0), 8, ring)])
                            .map(|_| ()),
                        _ => chart
                            .draw_series([EmptyElement::at(*at)
                                + Rectangle::new([(-7, -7), (7, 7)], st)
                                + Rectangle::new([(-7, -7), (7, 7)], ring)])
                            .map(|_| ()),
                    }
                }
            }
            .map_err(failed)?;
        }
        let mut top = 2 * FRAME.margin as i32;
        if !legend.is_empty() {
            draw_legend(&right, &legend, style::LEGEND, top)?;
            top += (1.5 * style::LEGEND as f64) as i32 * legend.len() as i32 + 16;
        }
        if let Fill::Field {
            name,
            bounds,
            upper,
        } = &self.fill
        {
            let (_, h) = right.dim_in_pixel();
            let area = right.shrink((0, top.max(0) as u32), (170, h.saturating_sub(top as u32)));
            colour_bar(&area, name, *bounds, upper.as_deref(), clipped(self))?;
        }
        Ok(())
    }
}

/// A vertical viridis bar over `bounds` with its ticks; an arrow at an end the field passes.
pub(super) fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    (lo, hi): (f64, f64),
    upper: Option<&str>,
    (below, above): (bool, bool),
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let span = hi - lo;
    let arrow = 0.07 * span;
    let (bottom, top) = (
        if below { lo - arrow } else { lo },
        if above { hi + arrow } else { hi },
    );
    let area = area
        .titled(name, ("sans-serif", style::AXIS_LABEL))
        .map_err(failed)?;
    let area = if above {
        let bound = upper.map_or_else(|| style::tick_label(hi, span), str::to_string);
        area.titled(
            &format!("arrow: ≥ {bound}"),
            ("sans-serif", style::LEGEND - 2),
        )
        .map_err(failed)?
    } else {
        area
    };
    let mut scale = ChartBuilder::on(&area)
        .margin_top(12)
        .margin_bottom(FRAME.x_label_area + FRAME.margin)
        .margin_left(20)
        .margin_right(12)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, bottom..top)
        .map_err(failed)?;
    let format = move |v: &f64| {
        if *v < lo - 1e-9 * span || *v > hi + 1e-9 * span {
            String::new()
        } else {
            style::tick_label(*v, span)
        }
    };
    scale
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_label_formatter(&format)
        .label_style(("sans-serif", style::TICK))
        .draw()
        .map_err(failed)?;
    let steps = 100;
    scale
        .draw_series((0..steps).map(|i| {
            let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, lo + a * span), (1.0, lo + b * span)],
                field_colour(0.5 * (a + b)).filled(),
            )
        }))
        .map_err(failed)?;
    if above {
        scale
            .draw_series([Polygon::new(
                vec![(0.0, hi), (1.0, hi), (0.5, hi + arrow)],
                field_colour(1.0).filled(),
            )])
            .map_err(failed)?;
    }
    if below {
        scale
            .draw_series([Polygon::new(
                vec![(0.0, lo), (1.0, lo), (0.5, lo - arrow)],
                field_colour(0.0).filled(),
            )])
            .map_err(failed)?;
    }
    Ok(())
}

/// Draws `map` into `<stem>.png` and `<stem>.svg`.
pub fn map(stem: &Path, map: &Map) -> anyhow::Result<[PathBuf; 2]> {
    render(stem, map)
}

#[cfg(test)]
mod tests {
    use super::clip;

    #[test]
    fn polylines_are_cut_at_the_box() {
        // A line from (-1, 0.5) to (3, 0.5) through the unit box: only (0, 0.5) to (1, 0.5).
        let pieces = clip(
            &[(-1.0, 0.5), (1.0, 0.5), (3.0, 0.5)],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert_eq!(pieces, vec![vec![(0.0, 0.5), (1.0, 0.5)]]);
        // Leaving and coming back makes two pieces; a segment wholly outside is dropped.
        let pieces = clip(
            &[(0.5, 0.5), (0.5, 2.0), (0.9, 2.0), (0.9, 0.5)],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert_eq!(
            pieces,
            vec![vec![(0.5, 0.5), (0.5, 1.0)], vec![(0.9, 1.0), (0.9, 0.5)]]
        );
    }
}
