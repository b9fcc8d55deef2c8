//! The uncertainty of a fraction counted from a run's own seeds.
//!
//! A capture fraction is `count / total` over seeds that each end one way or another; read as
//! `total` Bernoulli draws with probability `p`, its standard error is `sqrt(p (1 - p) / total)`.
//! It costs no extra integration. It does not include the discretisation error of the seed
//! lattice itself (compare against a halved delta for that).

/// The binomial standard error of the fraction `count / total`, estimated from the fraction
/// itself: `sqrt(p (1 - p) / total)` with `p = count / total`. `NaN` for an empty run (no
/// fraction exists); `count` above `total` is a caller's bug and also gives `NaN`.
pub fn fraction_standard_error(count: usize, total: usize) -> f64 {
    if total == 0 || count > total {
        return f64::NAN;
    }
    let n = total as f64;
    let p = count as f64 / n;
    (p * (1.0 - p) / n).sqrt()
}

/// The standard error of A_in = p A from `count` of `total` seeds falling in and the area
/// `area` with its quadrature error `area_error`: the two independent parts in quadrature,
/// `sqrt((A se(p))^2 + (p dA)^2)` (the first dominates by many orders of magnitude).
pub fn area_in_standard_error(count: usize, total: usize, area: f64, area_error: f64) -> f64 {
    if total == 0 || count > total {
        return f64::NAN;
    }
    let p = count as f64 / total as f64;
    (area * fraction_standard_error(count, total)).hypot(p * area_error)
}

#[cfg(test)]
mod tests {
    use super::{area_in_standard_error, fraction_standard_error};

    #[test]
    fn area_in_error_by_hand() {
        // 741 of 1020 on A = 2.163614944 with dA = 1.3e-15: A se(p) by hand, the quadrature
        // part far below it.
        let (a, da) = (2.163614944, 1.3e-15);
        let p: f64 = 741.0 / 1020.0;
        let by_hand = a * (p * (1.0 - p) / 1020.0).sqrt();
        let e = area_in_standard_error(741, 1020, a, da);
        assert!((e - by_hand).abs() < 1e-15, "{e} vs {by_hand}");
        // Every seed in: no sampling error left, only the area's own.
        assert_eq!(area_in_standard_error(10, 10, a, 0.25), 0.25);
        assert!(area_in_standard_error(0, 0, a, da).is_nan());
    }

    #[test]
    fn matches_hand_computed_values() {
        // 25 of 100: p (1 - p) / n = 0.1875 / 100, whose root is 0.04330127018922193.
        assert!((fraction_standard_error(25, 100) - 0.043_301_270_189_221_93).abs() < 1e-17);
        // 741 of 1020 (the example at delta 0.05): 0.013960... by the same formula in decimal.
        let p = 741.0 / 1020.0;
        let by_hand: f64 = p * (1.0 - p) / 1020.0;
        assert_eq!(fraction_standard_error(741, 1020), by_hand.sqrt());
        assert_eq!(fraction_standard_error(0, 10), 0.0);
        assert_eq!(fraction_standard_error(10, 10), 0.0);
        assert!(fraction_standard_error(0, 0).is_nan());
        assert!(fraction_standard_error(3, 2).is_nan());
    }

    #[test]
    fn agrees_with_the_spread_of_simulated_runs() {
        // An independent route: the empirical standard deviation of many simulated fractions
        // of `n` Bernoulli(p) draws approaches sqrt(p (1 - p) / n).
        let (p, n, runs) = (0.3_f64, 400_usize, 4000_usize);
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let fractions: Vec<f64> = (0..runs)
            .map(|_| (0..n).filter(|_| next() < p).count() as f64 / n as f64)
            .collect();
        let mean = fractions.iter().sum::<f64>() / runs as f64;
        let var = fractions.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / (runs - 1) as f64;
        let expected = fraction_standard_error((p * n as f64) as usize, n);
        assert!(
            (var.sqrt() - expected).abs() < 0.05 * expected,
            "{} vs {expected}",
            var.sqrt()
        );
    }
}
