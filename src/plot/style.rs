//! The one style of every figure: type sizes, colour-blind-safe palettes (Okabe–Ito for lines
//! and categories, viridis for fields), tick labels without "-0", and when a series gets
//! markers.

use plotters::style::RGBColor;

/// Type sizes in pixels at the standard figure size (960 x 720).
pub const TITLE: u32 = 26;
pub const AXIS_LABEL: u32 = 22;
pub const TICK: u32 = 18;
pub const LEGEND: u32 = 18;
/// In a grid of panels (1500 x 1200 for 3 x 3): still readable when the figure is shown at
/// half size.
pub const PANEL_TITLE: u32 = 20;
pub const PANEL_AXIS_LABEL: u32 = 18;
pub const PANEL_TICK: u32 = 16;

/// Okabe & Ito's colour-blind-safe set ("Color Universal Design", 2008), without its yellow,
/// which vanishes on white. Eight published colours: written out, no crate needed.
pub const LINES: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

/// The colour of the `i`-th line of a figure.
pub fn line_colour(i: usize) -> RGBColor {
    LINES[i % LINES.len()]
}

/// Colours of the capture outcomes, in the order in, out, retained, failed (Okabe–Ito).
pub const OUTCOME_COLOURS: [RGBColor; 4] = [LINES[0], LINES[1], LINES[2], RGBColor(90, 90, 90)];

/// Colours of the stable set: unstable (slides at rest), stable.
pub const STABLE_COLOURS: [RGBColor; 2] = [RGBColor(190, 190, 190), LINES[2]];

/// The perceptual, colour-blind-safe map of fields (viridis) at t in [0, 1], clamped.
pub fn field_colour(t: f64) -> RGBColor {
    let c = colorous::VIRIDIS.eval_continuous(if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    });
    RGBColor(c.r, c.g, c.b)
}

/// Marker shapes, one per series (so series that overlap stay apart).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
}

impl Marker {
    pub fn of(i: usize) -> Marker {
        [
            Marker::Circle,
            Marker::Square,
            Marker::Triangle,
            Marker::Diamond,
        ][i % 4]
    }
}

/// Series with at most this many points are drawn with markers at the points.
pub const MARKERS_UP_TO: usize = 40;

/// Tick labels for an axis spanning `span`: enough decimals to tell ticks apart, trailing
/// zeros dropped, and never "-0".
pub fn tick_label(value: f64, span: f64) -> String {
    let decimals = if span > 0.0 && span.is_finite() {
        ((-span.log10()).ceil() + 2.0).clamp(0.0, 12.0) as usize
    } else {
        3
    };
    let mut text = format!("{value:.decimals$}");
    if text.contains('.') {
        text = text.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if text == "-0" {
        text = "0".into();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_no_negative_zero_and_no_float_noise() {
        assert_eq!(tick_label(-1e-17, 1.0), "0");
        assert_eq!(tick_label(-0.0, 0.5), "0");
        assert_eq!(tick_label(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick_label(0.005, 0.02), "0.005");
        assert_eq!(tick_label(1500.0, 3000.0), "1500");
        assert_eq!(tick_label(-2.5, 10.0), "-2.5");
    }

    #[test]
    fn viridis_runs_from_dark_purple_to_yellow() {
        // matplotlib's viridis: #440154 at 0 and #fde725 at 1.
        assert_eq!(field_colour(0.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(field_colour(1.0), RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(field_colour(7.0), field_colour(1.0));
    }
}
