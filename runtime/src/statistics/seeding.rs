//! Seed points spread evenly over the surface (SI section 2A): along each cross-section theta
//! advances by delta / sqrt(G22); the next cross-section is delta / sqrt(G11) further in s,
//! measured at the last seed. Models with ribs (of any height, zero too) are seeded only in
//! the valleys of the rib profile ([`Valleys`]). Seeds can also be read from a CSV of
//! (s, theta).

use crate::numerics::roots::bisect_increasing;
use crate::surface::jets::Surface;
use crate::surface::kernel::SurfaceKernels;

pub use crate::motion::trajectory::Seed;

/// Why seeding failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SeedingError {
    #[error("the seed spacing delta must be a positive number, got {0}")]
    BadDelta(f64),
    #[error("delta = {delta} would place more than {limit} seeds; {advice}")]
    TooMany {
        delta: f64,
        limit: usize,
        /// What brings the count under the limit (checked by seeding with the spacing that
        /// the advice rounds up).
        advice: String,
    },
    #[error("{file}: no seeds: expected lines `s,theta` (after an optional header line; blank lines and # comments are skipped)")]
    NoSeeds { file: String },
    #[error("the metric is degenerate at s = {s}, theta = {theta} ({which} = {value}): the surface folds or collapses there")]
    Degenerate {
        s: f64,
        theta: f64,
        which: &'static str,
        value: f64,
    },
    #[error("{file}:{line}: {reason}")]
    Csv {
        file: String,
        line: usize,
        reason: String,
    },
}

/// Which cross-sections of a ribbed surface are seeded: where the rib term
/// eps cos(omega lambda)^m is smallest.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Valleys {
    /// The true minima of cos(u)^m: u = (2n + 1) pi / 2 for even m, where it is 0, and
    /// u = (2n + 1) pi for odd m, where it is -1 (m = 1 is the sinusoidal profile).
    #[default]
    True,
    /// u = (2n + 1) pi / 2 for every m, as the reference prints it: for odd m these are the
    /// profile's zeros, halfway up its flanks. For comparison with the reference only.
    Reference,
}

impl Valleys {
    /// How the outputs name the rule.
    pub fn name(self) -> &'static str {
        match self {
            Valleys::True => "true",
            Valleys::Reference => "reference",
        }
    }

    /// The first valley and the spacing of the valleys in u = omega lambda, for sharpness `m`.
    pub fn in_phase(self, m: u32) -> (f64, f64) {
        use std::f64::consts::PI;
        match self {
            Valleys::True if m % 2 == 1 => (PI, 2.0 * PI),
            Valleys::True | Valleys::Reference => (0.5 * PI, PI),
        }
    }
}

/// The most seeds a run may place unless the caller asks for more.
pub const DEFAULT_SEED_LIMIT: usize = 2_000_000;

/// Seeds the surface with spacing `delta` (at most `limit` seeds), a ribbed one in its true
/// valleys.
pub fn seed_surface(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    delta: f64,
    limit: usize,
) -> Result<Vec<Seed>, SeedingError> {
    seed_surface_in(surface, kernels, delta, limit, Valleys::True)
}

/// Seeds the surface with spacing `delta` (at most `limit` seeds), a ribbed one in the
/// valleys that `valleys` says.
pub fn seed_surface_in(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    delta: f64,
    limit: usize,
    valleys: Valleys,
) -> Result<Vec<Seed>, SeedingError> {
    if !(delta > 0.0 && delta.is_finite()) {
        return Err(SeedingError::BadDelta(delta));
    }
    match seeds_within(surface, kernels, delta, limit, valleys) {
        Err(Overflow::Limit) => Err(SeedingError::TooMany {
            delta,
            limit,
            advice: advice(surface, kernels, delta, limit, valleys),
        }),
        Err(Overflow::Seeding(e)) => Err(e),
        Ok(seeds) => Ok(seeds),
    }
}

/// Why [`seeds_within`] stopped.
enum Overflow {
    Limit,
    Seeding(SeedingError),
}

impl From<SeedingError> for Overflow {
    fn from(e: SeedingError) -> Overflow {
        Overflow::Seeding(e)
    }
}

/// The number of valley cross-sections of a ribbed surface, each seeded at least once
/// whatever delta (`None` without ribs).
fn valley_count(surface: &Surface, valleys: Valleys) -> Option<f64> {
    let ribs = surface
        .config
        .ribs
        .as_ref()
        .filter(|r| r.wavenumber > 0.0)?;
    let (first, spacing) = valleys.in_phase(ribs.sharpness);
    let length = surface.arc_length.value(surface.sn());
    Some(
        ((length * ribs.wavenumber - first) / spacing)
            .floor()
            .max(-1.0)
            + 1.0,
    )
}

/// Advice that works for a seeding over `limit`: a delta that was tried and fits, or, where
/// the ribs' valleys alone are too many, the wavenumber that fits them.
fn advice(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    delta: f64,
    limit: usize,
    valleys: Valleys,
) -> String {
    if let (Some(count), Some(ribs)) = (valley_count(surface, valleys), &surface.config.ribs) {
        if count > 0.5 * limit as f64 {
            // At most half the limit in valleys, so that a few seeds fit in each.
            let most = significant_down(ribs.wavenumber * 0.5 * limit as f64 / count);
            return format!(
                "the ribs' wavenumber {} puts {count} valley cross-sections on the surface, each \
                 seeded at least once whatever delta, so a larger delta does not help: use a \
                 wavenumber of at most {most}",
                ribs.wavenumber
            );
        }
    }
    if let (Some(count), Some(ribs)) = (valley_count(surface, valleys), &surface.config.ribs) {
        // Each valley is one cross-section: its seeds at a trial delta, counted on a sample of
        // valleys, estimate the total (seeding the whole surface again per trial is slow when
        // the valleys number in the millions); half the limit leaves room for the sample's
        // error.
        let (first, spacing) = valleys.in_phase(ribs.sharpness);
        let (s1, sn) = (surface.s1(), surface.sn());
        let samples: Vec<f64> = (0..64)
            .filter_map(|k| {
                let valley = (k as f64 * count / 64.0).floor();
                invert_arc_length(
                    surface,
                    (first + valley * spacing) / ribs.wavenumber,
                    s1,
                    sn,
                )
            })
            .collect();
        let mut jets = vec![0.0; surface.len()];
        let mut larger = delta;
        for _ in 0..40 {
            larger *= 1.5;
            let mut seeds = 0usize;
            for &s in &samples {
                surface.fill(s, &mut jets);
                let (t1, t2) = surface.edges(s);
                let mut theta = t1;
                while theta <= t2 && seeds < limit {
                    seeds += 1;
                    let g22 = kernels.metric(&jets, s, theta).g22;
                    if !(g22 > 0.0 && g22.is_finite()) {
                        break;
                    }
                    theta += larger / g22.sqrt();
                }
            }
            let estimate = seeds as f64 / samples.len().max(1) as f64 * count;
            if estimate <= 0.5 * limit as f64 {
                return format!("delta = {} fits", significant_up(larger));
            }
        }
        return "no delta fits".to_string();
    }
    let mut larger = delta;
    for _ in 0..16 {
        larger *= 1.5;
        if seeds_within(surface, kernels, larger, limit, valleys).is_ok() {
            return format!("delta = {} fits", significant_up(larger));
        }
    }
    "no delta up to 600 times larger fits; the surface may be degenerate".to_string()
}

/// `x` rounded up to two significant digits.
fn significant_up(x: f64) -> f64 {
    two_digits(x, true)
}

/// `x` rounded down to two significant digits.
fn significant_down(x: f64) -> f64 {
    two_digits(x, false)
}

/// `x` rounded to two significant digits, up or down: a whole number n of units of the
/// second digit (0.0013 is 13 units of 0.0001), as n over a power of ten where the unit is
/// below 1 (a quotient that prints as written, where the product 13 * 0.0001 prints
/// 0.0013000000000000002), and never on the wrong side of `x` (the product that finds n
/// rounds, so one unit more or less is taken where it did). 0 and what is not finite are
/// returned as they are.
fn two_digits(x: f64, up: bool) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let exponent = (x.abs().log10().floor() as i32).saturating_sub(1);
    let of = |n: f64| {
        if exponent < 0 {
            n / 10f64.powi(-exponent)
        } else {
            n * 10f64.powi(exponent)
        }
    };
    let units = if exponent < 0 {
        x * 10f64.powi(-exponent)
    } else {
        x / 10f64.powi(exponent)
    };
    let n = if up { units.ceil() } else { units.floor() };
    match of(n) {
        r if up && r < x => of(n + 1.0),
        r if !up && r > x => of(n - 1.0),
        r => r,
    }
}

/// The seeds of [`seed_surface_in`], or `Overflow::Limit` past `limit`.
fn seeds_within(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    delta: f64,
    limit: usize,
    valleys: Valleys,
) -> Result<Vec<Seed>, Overflow> {
    if valley_count(surface, valleys).is_some_and(|c| c > limit as f64) {
        return Err(Overflow::Limit);
    }
    let knots = &surface.config.parameters.s;
    let (s1, sn) = (knots[0], knots[knots.len() - 1]);
    let mut jets = vec![0.0; surface.len()];
    let mut seeds = Vec::new();
    // Seeds one cross-section and returns the step in s to the next.
    let mut cross_section = |s: f64, seeds: &mut Vec<Seed>| -> Result<f64, Overflow> {
        surface.fill(s, &mut jets);
        let (t1, t2) = surface.edges(s);
        let mut theta = t1;
        while theta <= t2 {
            seeds.push(Seed { s, theta });
            if seeds.len() > limit {
                return Err(Overflow::Limit);
            }
            let g22 = kernels.metric(&jets, s, theta).g22;
            theta += delta / positive_root(g22, s, theta, "G22")?;
        }
        // The step to the next cross-section, from G11 at this one's last seed.
        let last = seeds.last().map_or(t1, |seed| seed.theta);
        let g11 = kernels.metric(&jets, s, last).g11;
        Ok(delta / positive_root(g11, s, last, "G11")?)
    };
    match &surface.config.ribs {
        // A model with ribs, at zero height too: a study over the rib height then starts from
        // the same seeds as its other steps (SI 2A).
        Some(ribs) if ribs.wavenumber > 0.0 => {
            // Valleys: omega lambda(s) at the rule's phases, with lambda(s1) = 0.
            let (first, spacing) = valleys.in_phase(ribs.sharpness);
            let (mut target, step) = (first / ribs.wavenumber, spacing / ribs.wavenumber);
            while let Some(s) = invert_arc_length(surface, target, s1, sn) {
                cross_section(s, &mut seeds)?;
                target += step;
            }
        }
        _ => {
            let mut s = s1;
            while s <= sn {
                s += cross_section(s, &mut seeds)?;
            }
        }
    }
    Ok(seeds)
}

fn positive_root(g: f64, s: f64, theta: f64, which: &'static str) -> Result<f64, SeedingError> {
    if g > 0.0 && g.is_finite() {
        Ok(g.sqrt())
    } else {
        Err(SeedingError::Degenerate {
            s,
            theta,
            which,
            value: g,
        })
    }
}

/// The s in [s1, sn] with lambda(s) = target, by bisection (lambda increases), or `None` past
/// the end.
fn invert_arc_length(surface: &Surface, target: f64, s1: f64, sn: f64) -> Option<f64> {
    if target > surface.arc_length.value(sn) {
        return None;
    }
    Some(bisect_increasing(
        |s| surface.arc_length.value(s),
        target,
        s1,
        sn,
    ))
}

/// Reads seeds from CSV text: one `s,theta` pair per line; an optional header line and blank
/// lines or `#` comments are skipped. Each seed must lie on `surface`: s1 <= s <= sn and
/// theta1(s) <= theta <= theta2(s).
pub fn read_seeds_csv(
    surface: &Surface,
    text: &str,
    file: &str,
) -> Result<Vec<Seed>, SeedingError> {
    let mut seeds = Vec::new();
    let mut table = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    for (k, record) in table.records().enumerate() {
        let record = record.map_err(|e| SeedingError::Csv {
            file: file.to_string(),
            line: e.position().map_or(0, |p| p.line() as usize),
            reason: e.to_string(),
        })?;
        let line = record.position().map_or(k + 1, |p| p.line() as usize);
        let first = record.get(0).unwrap_or("");
        // A header line (`s,theta`) may open the file.
        if k == 0 && first.to_ascii_lowercase().starts_with('s') {
            continue;
        }
        let bad = |reason: String| SeedingError::Csv {
            file: file.to_string(),
            line,
            reason,
        };
        let fields: Vec<&str> = record.iter().collect();
        if fields.len() != 2 {
            return Err(bad(format!(
                "expected two fields `s,theta`, found {}",
                fields.len()
            )));
        }
        let parse = |name: &str, v: &str| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(format!("{name} `{v}` is not a finite number")))
        };
        let seed = Seed {
            s: parse("s", fields[0])?,
            theta: parse("theta", fields[1])?,
        };
        let (s1, sn) = (surface.s1(), surface.sn());
        if !(s1..=sn).contains(&seed.s) {
            return Err(bad(format!(
                "s = {} is off the surface, which runs from s1 = {s1} to sn = {sn}",
                seed.s
            )));
        }
        let (t1, t2) = surface.edges(seed.s);
        if !(t1..=t2).contains(&seed.theta) {
            return Err(bad(format!(
                "theta = {} is off the surface, which at s = {} runs from theta1 = {t1} to \
                 theta2 = {t2}",
                seed.theta, seed.s
            )));
        }
        seeds.push(seed);
    }
    if seeds.is_empty() {
        return Err(SeedingError::NoSeeds {
            file: file.to_string(),
        });
    }
    Ok(seeds)
}

#[cfg(test)]
mod tests {
    use super::{significant_down, significant_up};

    /// The advice's numbers print as two digits (the product with 0.0001 printed
    /// 0.0013000000000000002), rounded the way each is advised.
    #[test]
    fn two_significant_digits_print_as_written() {
        let shown = |x: f64| format!("{x}");
        assert_eq!(shown(significant_up(0.001234)), "0.0013");
        assert_eq!(shown(significant_up(0.0013)), "0.0013");
        assert_eq!(shown(significant_up(0.071)), "0.071");
        assert_eq!(shown(significant_up(5.01)), "5.1");
        assert_eq!(shown(significant_up(1234.0)), "1300");
        assert_eq!(shown(significant_down(0.0987)), "0.098");
        assert_eq!(shown(significant_down(0.0013999)), "0.0013");
        assert_eq!(shown(significant_down(56789.0)), "56000");
        assert_eq!(shown(significant_down(3.0)), "3");
        // One ulp beside a two-digit value: the product that finds the digits rounds onto
        // it, and the result must still be on the side asked for.
        let above = 0.95f64.next_up();
        assert!(significant_up(above) >= above);
        assert_eq!(shown(significant_up(above)), "0.96");
        let below = 1.7e-12f64.next_down();
        assert!(significant_down(below) <= below);
        assert_eq!(significant_down(below), 1.6e-12);
        // Nothing to round: as they are, without a panic.
        assert_eq!(significant_up(0.0), 0.0);
        assert!(significant_down(f64::NAN).is_nan());
        assert_eq!(significant_up(f64::INFINITY), f64::INFINITY);
    }
}
