//! Checks of a parsed model config that serde cannot make: values in range, splines that stay
//! valid between the knots (r0 > 0, theta1 < theta2), a base curve that does not stall, sane
//! integrator settings. Each error names the file, the line and column of the key (found with
//! toml_edit's spans), the key and what was expected. Doubtful but usable inputs (ends off the
//! symmetry plane) are warnings.

// `!(x > 0.0)` is how these checks reject NaN along with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::f64::consts::FRAC_PI_2;

use crate::surface::config::{ConfigError, ModelConfig};

/// Points per spline piece at which the between-knot checks sample.
const SAMPLES_PER_PIECE: usize = 64;

/// Where keys are in the text.
#[derive(Clone, Debug)]
pub(crate) struct Locator {
    document: Option<toml_edit::ImDocument<String>>,
    text: String,
}

impl Locator {
    pub(crate) fn new(text: &str) -> Locator {
        Locator {
            document: toml_edit::ImDocument::parse(text.to_string()).ok(),
            text: text.to_string(),
        }
    }

    /// The positions of a document already parsed.
    pub(crate) fn of(document: toml_edit::ImDocument<String>) -> Locator {
        Locator {
            text: document.raw().to_string(),
            document: Some(document),
        }
    }

    /// The 1-based line and column of `table.key` (or of the table, or the file start).
    pub(crate) fn position(&self, table: &str, key: Option<&str>) -> (usize, usize) {
        let span = self.document.as_ref().and_then(|doc| {
            let table_item = doc.get(table)?;
            let item = match key {
                Some(k) => table_item.get(k).or(Some(table_item))?,
                None => table_item,
            };
            item.span()
                .or_else(|| table_item.as_table().and_then(|t| t.span()))
        });
        let offset = span.map_or(0, |s| s.start).min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rfind('\n').map_or(offset, |i| offset - i - 1) + 1;
        (line, column)
    }
}

/// The 1-based line and column of `table.key` in the config `text` (of `table` when `key` is
/// `None`; a top-level key is a `table` without a key), or 1:1 when it is absent.
pub fn key_position(text: &str, table: &str, key: Option<&str>) -> (usize, usize) {
    Locator::new(text).position(table, key)
}

/// Every key of `[parameters]` but `s` and `end_condition` is a table of values at the knots:
/// the first that is not a list is an error at its line (a mistyped `end_condition` is one).
pub(crate) fn parameter_tables_are_lists(
    document: &toml_edit::ImDocument<String>,
    file: &str,
) -> Result<(), ConfigError> {
    let Some(parameters) = document.get("parameters").and_then(|p| p.as_table_like()) else {
        return Ok(());
    };
    for (key, item) in parameters.iter() {
        if matches!(key, "s" | "end_condition") || item.as_array().is_some() {
            continue;
        }
        let locator = Locator::of(document.clone());
        return Err(invalid(
            file,
            &locator,
            "parameters",
            key,
            format!(
                "a table of values at the knots is a list of numbers, such as [0.1, 0.2]; the \
                 keys of [parameters] that are not tables are `s` and `end_condition`{}",
                if key.starts_with("end") && key != "end_condition" {
                    " (did you mean `end_condition`?)"
                } else {
                    ""
                }
            ),
        ));
    }
    Ok(())
}

/// The error for `table.key`.
fn invalid(file: &str, locator: &Locator, table: &str, key: &str, message: String) -> ConfigError {
    let (line, column) = locator.position(table, Some(key));
    ConfigError::Invalid {
        file: file.to_string(),
        line,
        column,
        key: format!("{table}.{key}"),
        message,
    }
}

/// Samples of s over [s1, sn]: the knots and `SAMPLES_PER_PIECE` points inside each piece.
fn samples(knots: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(knots.len() * SAMPLES_PER_PIECE);
    for w in knots.windows(2) {
        for k in 0..SAMPLES_PER_PIECE {
            out.push(w[0] + (w[1] - w[0]) * k as f64 / SAMPLES_PER_PIECE as f64);
        }
    }
    out.push(knots[knots.len() - 1]);
    out
}

fn check_finite(
    file: &str,
    locator: &Locator,
    table: &str,
    key: &str,
    value: f64,
) -> Result<(), ConfigError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(
            file,
            locator,
            table,
            key,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Validates `config` (parsed from `text`); returns the warnings of a usable config. `text`
/// only locates keys for the messages: a config changed in memory (a sweep step, a fit's
/// candidate) passes the text it was changed from, or `""` for positions of 1:1.
pub fn validate(config: &ModelConfig, text: &str, file: &str) -> Result<Vec<String>, ConfigError> {
    validate_at(config, &Locator::new(text), file)
}

/// [`validate`] with the positions of the parsed text.
pub(crate) fn validate_at(
    config: &ModelConfig,
    locator: &Locator,
    file: &str,
) -> Result<Vec<String>, ConfigError> {
    let mut warnings = Vec::new();
    // Orientation.
    let tilt = config.orientation.tilt;
    check_finite(file, locator, "orientation", "tilt", tilt)?;
    if !(0.0..=FRAC_PI_2).contains(&tilt) {
        return Err(invalid(
            file,
            locator,
            "orientation",
            "tilt",
            format!("the tilt phi must lie in [0, pi/2] radians, got {tilt}"),
        ));
    }
    // Parameter tables: lengths, knots, finiteness (the spline constructor's checks).
    if let Some(edge) = crate::surface::config::EDGES
        .iter()
        .find(|edge| config.parameters.table(edge).is_none())
    {
        let (line, column) = locator.position("parameters", None);
        return Err(ConfigError::Invalid {
            file: file.to_string(),
            line,
            column,
            key: "parameters".to_string(),
            message: format!(
                "missing the table `{edge}`: every config has the edges theta1 and theta2 (one \
                 value per knot)"
            ),
        });
    }
    let splines = config.splines(file).map_err(|e| match e {
        ConfigError::Table { key, reason, .. } => {
            let key = if matches!(
                reason,
                crate::surface::spline::SplineError::NotIncreasing { .. }
            ) {
                "s".to_string()
            } else {
                key
            };
            invalid(file, locator, "parameters", &key, reason.to_string())
        }
        other => other,
    })?;
    // Between the knots: r0 > 0 (where the model has a tube radius) and theta1 < theta2.
    let knots = &config.parameters.s;
    let radius = splines.get("r0");
    for s in samples(knots) {
        if let Some(r0) = radius.map(|spline| spline.value(s)) {
            if !(r0 > 0.0) {
                return Err(invalid(
                    file,
                    locator,
                    "parameters",
                    "r0",
                    format!(
                        "the tube radius must stay positive on [s1, sn], but its spline is \
                         {r0:.6} at s = {s:.6}"
                    ),
                ));
            }
        }
        let (t1, t2) = splines.edges(s);
        if !(t1 < t2) {
            return Err(invalid(
                file,
                locator,
                "parameters",
                "theta1",
                format!(
                    "the inside edge theta1 must stay below the outside edge theta2, but at s = \
                     {s:.6} theta1 = {t1:.6} and theta2 = {t2:.6}"
                ),
            ));
        }
    }
    // Base curve: valid, and never stalling (alpha > 0).
    let curve = config.base_curve(file).map_err(|e| match e {
        ConfigError::BaseCurve { key, reason, .. } => {
            invalid(file, locator, "base_curve", key, reason)
        }
        other => other,
    })?;
    let speeds: Vec<(f64, f64)> = samples(knots)
        .into_iter()
        .map(|s| (s, curve.speed(s)))
        .collect();
    let fastest = speeds.iter().map(|p| p.1).fold(0.0, f64::max);
    if let Some(&(s, alpha)) = speeds.iter().find(|p| !(p.1 > 1e-9 * fastest)) {
        return Err(invalid(
            file,
            locator,
            "base_curve",
            "kind",
            format!(
                "the base curve stalls (its speed |(x', y')| is {alpha:e} at s = {s:.6}), so the \
                 frame is undefined there"
            ),
        ));
    }
    // Ribs and flaring.
    if let Some(ribs) = &config.ribs {
        check_finite(file, locator, "ribs", "height", ribs.height)?;
        check_finite(file, locator, "ribs", "wavenumber", ribs.wavenumber)?;
        if ribs.height < 0.0 {
            return Err(invalid(
                file,
                locator,
                "ribs",
                "height",
                format!("the rib height must not be negative, got {}", ribs.height),
            ));
        }
        if ribs.wavenumber < 0.0 {
            return Err(invalid(
                file,
                locator,
                "ribs",
                "wavenumber",
                format!(
                    "the wavenumber must not be negative, got {}",
                    ribs.wavenumber
                ),
            ));
        }
        if ribs.sharpness < 1 {
            return Err(invalid(
                file,
                locator,
                "ribs",
                "sharpness",
                "the sharpness m must be a whole number of at least 1 (1 sinusoidal, 4 ridges, \
                 40 teeth), got 0"
                    .to_string(),
            ));
        }
    }
    check_finite(file, locator, "flaring", "scale", config.flaring.scale)?;
    // Dynamics.
    let d = &config.dynamics;
    let positive = |key: &str, v: f64| -> Result<(), ConfigError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(invalid(
                file,
                locator,
                "dynamics",
                key,
                format!("must be a positive number, got {v}"),
            ))
        }
    };
    positive("gravity", d.gravity)?;
    positive("rtol", d.rtol)?;
    positive("atol", d.atol)?;
    positive("t_max", d.t_max)?;
    if !(d.friction.is_finite() && d.friction >= 0.0) {
        return Err(invalid(
            file,
            locator,
            "dynamics",
            "friction",
            format!(
                "the friction coefficient must be a non-negative number, got {}",
                d.friction
            ),
        ));
    }
    if d.rtol > 0.01 {
        return Err(invalid(
            file,
            locator,
            "dynamics",
            "rtol",
            format!(
                "a relative tolerance above 0.01 gives meaningless outcomes, got {}",
                d.rtol
            ),
        ));
    }
    if d.max_steps == 0 {
        return Err(invalid(
            file,
            locator,
            "dynamics",
            "max_steps",
            "must be at least 1".into(),
        ));
    }
    // A base curve through points must not cross itself: the surface around it would
    // overlap. (An ellipse run over more than a turn is a ring covered several times, which
    // the tests of reflections use on purpose.)
    let crossing = match curve {
        crate::surface::curve::BaseCurve::Points(_) => base_curve_crossing(&curve, knots),
        crate::surface::curve::BaseCurve::Ellipse { .. } => None,
    };
    if let Some((a, b)) = crossing {
        return Err(invalid(
            file,
            locator,
            "base_curve",
            "kind",
            format!(
                "the base curve crosses itself (near s = {a:.6} and s = {b:.6}), so the surface \
                 around it overlaps itself: move its points (or axes) so that it does not"
            ),
        ));
    }
    // Warnings: ends off the symmetry plane.
    let (s1, sn) = (knots[0], knots[knots.len() - 1]);
    for (end, s) in [("s1", s1), ("sn", sn)] {
        let (x, _) = curve.jets(s);
        if x[0].abs() > 1e-9 * fastest.max(1.0) {
            let (line, column) = locator.position("base_curve", None);
            warnings.push(format!(
                "{file}:{line}:{column}: base_curve: the end {end} = {s} is not on the symmetry \
                 plane (x = {:e}, not 0): reflections there assume a mirror-symmetric surface",
                x[0]
            ));
        }
    }
    Ok(warnings)
}

/// Two parameters s < s' where the base curve (x(s), y(s)) crosses itself, on a polyline of
/// 16 points per spline piece (non-adjacent segments that intersect), or `None`.
fn base_curve_crossing(
    curve: &crate::surface::curve::BaseCurve,
    knots: &[f64],
) -> Option<(f64, f64)> {
    let mut s_values = Vec::with_capacity(16 * knots.len());
    for w in knots.windows(2) {
        for k in 0..16 {
            s_values.push(w[0] + (w[1] - w[0]) * k as f64 / 16.0);
        }
    }
    s_values.push(knots[knots.len() - 1]);
    let points: Vec<(f64, f64)> = s_values
        .iter()
        .map(|&s| {
            let (x, y) = curve.jets(s);
            (x[0], y[0])
        })
        .collect();
    let side = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
    };
    let n = points.len();
    for i in 0..n.saturating_sub(1) {
        for j in i + 2..n - 1 {
            let (p, q, r, t) = (points[i], points[i + 1], points[j], points[j + 1]);
            // Proper crossings only: a closed curve touching at its ends is not refused here.
            let d1 = side(p, q, r) * side(p, q, t);
            let d2 = side(r, t, p) * side(r, t, q);
            if d1 < 0.0 && d2 < 0.0 {
                return Some((s_values[i], s_values[j]));
            }
        }
    }
    None
}

/// A surface whose metric is degenerate somewhere, or that overlaps itself.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "the surface is degenerate near s = {s:.6}, theta = {theta:.6}, between the knots {interval} \
     ({what}): {hint}"
)]
pub struct DegenerateSurface {
    pub s: f64,
    pub theta: f64,
    pub what: String,
    /// The knot interval, as `s[i] = a and s[i+1] = b`.
    pub interval: String,
    /// What goes wrong there and which parameters to look at.
    pub hint: String,
}

/// What is wrong where, for [`check_metric`].
enum Fault {
    /// det G near 0, with G11 and G22 relative to their largest values on the cross-section.
    Collapse {
        g11: f64,
        g22: f64,
    },
    FoldAround,
    /// The cross-section turns through more than a full turn.
    Winding {
        turn: f64,
    },
}

/// The error for a fault near (s, theta): the knot interval, and the parameters that shape
/// the surface there with their values at its two knots.
fn degenerate(
    surface: &crate::surface::jets::Surface,
    s: f64,
    theta: f64,
    what: String,
    fault: Fault,
) -> DegenerateSurface {
    let knots = &surface.config.parameters.s;
    let i = knots
        .windows(2)
        .position(|w| s <= w[1])
        .unwrap_or(knots.len().saturating_sub(2));
    let interval = format!("s[{i}] = {} and s[{}] = {}", knots[i], i + 1, knots[i + 1]);
    let at_knots = |names: &mut dyn Iterator<Item = &String>| -> String {
        let listed: Vec<String> = names
            .filter_map(|name| {
                let table = surface.config.parameters.table(name)?;
                Some(format!(
                    "{name} = {} and {}",
                    table.get(i)?,
                    table.get(i + 1)?
                ))
            })
            .collect();
        listed.join("; ")
    };
    let shape = at_knots(
        &mut surface
            .config
            .parameters
            .tables
            .keys()
            .filter(|k| !crate::surface::config::EDGES.contains(&k.as_str())),
    );
    let edges = at_knots(
        &mut surface
            .config
            .parameters
            .tables
            .keys()
            .filter(|k| crate::surface::config::EDGES.contains(&k.as_str())),
    );
    let hint = match fault {
        Fault::Winding { turn } => format!(
            "the cross-section turns through {turn:.3} rad, more than a full turn, so the surface \
             overlaps itself: narrow the edges theta1, theta2 there ({edges})"
        ),
        Fault::Collapse { g22, .. } if g22 < 1e-6 => format!(
            "the cross-section collapses to a point: look at the tables that set its size at \
             these knots ({shape})"
        ),
        Fault::Collapse { g11, .. } if g11 < 1e-6 => format!(
            "the surface collapses along s: the base curve turns tighter there than the \
             cross-section is wide: look at the base curve near s = {s:.6} and at the tables \
             at these knots ({shape})"
        ),
        Fault::Collapse { .. } => format!(
            "the tangents P_s and P_theta become parallel: the cross-section folds onto the \
             base curve's direction; look at the tables at these knots ({shape}) and the base \
             curve near s = {s:.6}"
        ),
        Fault::FoldAround => format!(
            "the cross-section folds back onto itself (its normal turns over): look at the \
             tables at these knots ({shape}) and the edges ({edges})"
        ),
    };
    DegenerateSurface {
        s,
        theta,
        what,
        interval,
        hint,
    }
}

/// Checks, before any integration, that the surface is regular on a grid (64 points per
/// spline piece along s, 64 around each cross-section): det G = |P_s x P_theta|^2 is never
/// near 0 and the normal P_s x P_theta never turns over between neighbouring points of a
/// cross-section, as it does where the cross-section folds (det G touches 0 there without
/// going negative). Along s the normal may turn fast on teeth, so it is not compared there.
pub fn check_metric(
    surface: &crate::surface::jets::Surface,
    kernels: &dyn crate::surface::kernel::SurfaceKernels,
) -> Result<(), DegenerateSurface> {
    use rayon::prelude::*;
    let all = samples(&surface.config.parameters.s);
    // The cross-sections are independent: checked in parallel, the error of the first in s
    // that fails reported (the one the cross-sections in order would meet first).
    (0..all.len())
        .into_par_iter()
        .map_init(
            || Scratch {
                jets: vec![0.0; surface.len()],
                tangents: Vec::new(),
                metric: Vec::new(),
            },
            |scratch, index| check_cross_section(surface, kernels, scratch, &all, index),
        )
        .find_first(Result::is_err)
        .unwrap_or(Ok(()))
}

/// What [`check_cross_section`] reuses from one cross-section to the next: the jets and what
/// the tangents and the metric compute whatever theta is.
struct Scratch {
    jets: Vec<f64>,
    tangents: Vec<f64>,
    metric: Vec<f64>,
}

/// [`check_metric`] on the cross-section at `all[index]`. The tangents and the metric come
/// eight thetas at a time (each lane the scalar kernel's bits, what does not read theta once per
/// cross-section), the checks run theta by theta in order.
fn check_cross_section(
    surface: &crate::surface::jets::Surface,
    kernels: &dyn crate::surface::kernel::SurfaceKernels,
    scratch: &mut Scratch,
    all: &[f64],
    index: usize,
) -> Result<(), DegenerateSurface> {
    use crate::surface::kernel::LANES;
    const POINTS: usize = 65;
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let s = all[index];
    surface.fill(s, &mut scratch.jets);
    let jets = &scratch.jets[..];
    kernels.tangents_free_at_s(jets, s, &mut scratch.tangents);
    kernels.metric_free_at_s(jets, s, &mut scratch.metric);
    let (t1, t2) = surface.edges(s);
    let last = (POINTS - 1) as f64;
    let theta_at = |k: usize| t1 + (t2 - t1) * k as f64 / last;
    // Four cross-sections per spline piece (and the last) keep their P_theta for the winding.
    let winding = index.is_multiple_of(SAMPLES_PER_PIECE / 4) || index + 1 == all.len();
    let mut along: Vec<[f64; 3]> = Vec::with_capacity(if winding { POINTS } else { 0 });
    let mut before: Option<[f64; 3]> = None;
    for first in (0..POINTS).step_by(LANES) {
        // The last batch repeats its last point in the lanes past the cross-section's end.
        let theta: [f64; LANES] =
            std::array::from_fn(|lane| theta_at((first + lane).min(POINTS - 1)));
        let tangents = kernels.tangents_lanes_from(jets, s, &scratch.tangents, theta);
        let metric = kernels.metric_lanes_from(jets, s, &scratch.metric, theta);
        for lane in 0..LANES.min(POINTS - first) {
            let theta = theta[lane];
            let ps = tangents.ps.map(|c| c[lane]);
            let pt = tangents.pt.map(|c| c[lane]);
            let n = cross(ps, pt);
            let (g11, g12, g22) = (metric.g11[lane], metric.g12[lane], metric.g22[lane]);
            let det = g11 * g22 - g12 * g12;
            let fail = |what: String, fault| Err(degenerate(surface, s, theta, what, fault));
            if !(det.is_finite() && det > 1e-12 * (g11 * g22).abs()) {
                // G11 and G22 against their largest values on this cross-section say which
                // way the surface collapses (computed only here, on the way to the error).
                let largest = |f: fn(&crate::surface::kernel::Metric) -> f64| {
                    (0..POINTS)
                        .map(|j| f(&kernels.metric(jets, s, theta_at(j))))
                        .filter(|x| x.is_finite())
                        .fold(0.0, f64::max)
                };
                let collapse = Fault::Collapse {
                    g11: g11 / largest(|m| m.g11),
                    g22: g22 / largest(|m| m.g22),
                };
                return fail(format!("det G = {det:e}"), collapse);
            }
            if let Some(before) = before {
                if dot(before, n) <= 0.0 {
                    return fail(
                        "the normal turns over around the cross-section".into(),
                        Fault::FoldAround,
                    );
                }
            }
            before = Some(n);
            if winding {
                along.push(pt);
            }
        }
    }
    // The turning of the cross-section's tangent about the axis it turns around: more than a
    // full turn means it winds over itself (as theta2 - theta1 > 2 pi does on a circle), which
    // the local checks above cannot see. A global property, which changes slowly along s: four
    // cross-sections per spline piece and the last (the atan2s of every one would cost as much
    // as the rest of the check).
    if !winding {
        return Ok(());
    }
    let axis = along
        .windows(2)
        .map(|w| cross(w[0], w[1]))
        .fold([0.0; 3], |a, c| [a[0] + c[0], a[1] + c[1], a[2] + c[2]]);
    let norm = dot(axis, axis).sqrt();
    if norm > 0.0 {
        let axis = axis.map(|x| x / norm);
        let turn: f64 = along
            .windows(2)
            .map(|w| dot(cross(w[0], w[1]), axis).atan2(dot(w[0], w[1])))
            .sum();
        if turn.abs() > 2.0 * std::f64::consts::PI + 1e-6 {
            return Err(degenerate(
                surface,
                s,
                t1,
                format!("theta1 = {t1:.6}, theta2 = {t2:.6}"),
                Fault::Winding { turn: turn.abs() },
            ));
        }
    }
    Ok(())
}
