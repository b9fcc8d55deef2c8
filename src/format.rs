//! Numbers in printed lines at every magnitude: plain decimals where they read well, scientific
//! notation beyond (Rust's `{}` writes 1e308 as a 309-digit integer, `{:.9}` likewise). No
//! formatting crate covers "shortest round-trip digits, switched to an exponent by magnitude",
//! so these few lines are hand-written.

/// Below this magnitude (and above 0) and from [`LARGE`] up, numbers get an exponent.
pub const SMALL: f64 = 1e-4;
/// See [`SMALL`].
pub const LARGE: f64 = 1e6;

fn plain(x: f64) -> bool {
    !x.is_finite() || x == 0.0 || (SMALL..LARGE).contains(&x.abs())
}

/// `x` in its shortest form that reads back to the same bits (as `{}` writes it), with an
/// exponent when |x| >= 1e6 or 0 < |x| < 1e-4: `0.5`, `1`, `1e308`, `2.5e-7`.
pub fn shortest(x: f64) -> String {
    if plain(x) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `x` to `digits` significant digits (at least 1): `0.7854`, `2.414`, `1.000e308`.
pub fn number(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if !plain(x) {
        return format!("{x:.*e}", digits - 1);
    }
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i64;
    let decimals = (digits as i64 - 1 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

/// `x` with `decimals` decimals as `{:.N}` writes it, but with an exponent (and `decimals`
/// digits after the point) when |x| >= 1e6, where `{:.N}` would write every digit.
pub fn fixed(x: f64, decimals: usize) -> String {
    if x.is_finite() && x.abs() >= LARGE {
        format!("{x:.decimals$e}")
    } else {
        format!("{x:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_numbers_read_as_rust_writes_them() {
        assert_eq!(shortest(0.5), "0.5");
        assert_eq!(shortest(1.0), "1");
        assert_eq!(shortest(-12.25), "-12.25");
        assert_eq!(shortest(0.0), "0");
        assert_eq!(number(std::f64::consts::FRAC_PI_4, 4), "0.7854");
        assert_eq!(number(2.414213, 4), "2.414");
        assert_eq!(number(123.456, 4), "123.5");
        assert_eq!(number(5000.0, 2), "5000");
        assert_eq!(fixed(2.163614944, 3), "2.164");
    }

    #[test]
    fn extreme_numbers_get_an_exponent() {
        assert_eq!(shortest(1e308), "1e308");
        assert_eq!(shortest(-2.5e-7), "-2.5e-7");
        assert_eq!(shortest(f64::MIN_POSITIVE), "2.2250738585072014e-308");
        assert_eq!(number(1e308, 4), "1.000e308");
        assert_eq!(number(3.0e-9, 2), "3.0e-9");
        assert_eq!(fixed(1e308, 9), "1.000000000e308");
        assert!(fixed(-1e300, 6).len() < 20);
        assert_eq!(shortest(f64::INFINITY), "inf");
    }
}
