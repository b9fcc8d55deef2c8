//! Gauss-Legendre quadrature: the 4- and 8-point rules on [-1, 1] and their composite sums.

/// A Gauss-Legendre rule on [-1, 1].
#[derive(Clone, Copy, Debug)]
pub struct Rule<const N: usize> {
    pub nodes: [f64; N],
    pub weights: [f64; N],
}

/// The 4-point rule (exact for polynomials of degree 7).
pub const GAUSS_LEGENDRE_4: Rule<4> = Rule {
    nodes: [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856_3,
        0.339_981_043_584_856_3,
        0.861_136_311_594_052_6,
    ],
    weights: [
        0.347_854_845_137_453_85,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_85,
    ],
};

/// The 8-point rule (exact for polynomials of degree 15).
pub const GAUSS_LEGENDRE_8: Rule<8> = Rule {
    nodes: [
        -0.960_289_856_497_536_3,
        -0.796_666_477_413_626_7,
        -0.525_532_409_916_329,
        -0.183_434_642_495_649_8,
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ],
    weights: [
        0.101_228_536_290_376_26,
        0.222_381_034_453_374_47,
        0.313_706_645_877_887_3,
        0.362_683_783_378_362,
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_47,
        0.101_228_536_290_376_26,
    ],
};

impl<const N: usize> Rule<N> {
    /// The weighted sum of `f` at the nodes mapped to the cell of width `h` about `mid`; the
    /// cell's integral is `0.5 * h` times it.
    pub fn cell(&self, mid: f64, h: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        self.nodes
            .iter()
            .zip(self.weights)
            .map(|(x, w)| w * f(mid + 0.5 * h * x))
            .sum()
    }

    /// The composite rule: the integral of `f` on [a, b] over `panels` equal panels.
    pub fn integrate(&self, a: f64, b: f64, panels: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
        let h = (b - a) / panels as f64;
        let mut total = 0.0;
        for p in 0..panels {
            let mid = a + (p as f64 + 0.5) * h;
            for (x, w) in self.nodes.iter().zip(self.weights) {
                total += w * f(mid + 0.5 * h * x);
            }
        }
        0.5 * h * total
    }

    /// [`Rule::integrate`] with `f` taking `L` nodes at once: the same nodes in the same order
    /// (panel by panel), `L` per call (a last call's spare lanes repeat its last node and are
    /// dropped), their weighted values summed in that order, so that the result is
    /// `integrate`'s to the bit when each lane of `f` is the scalar `f` at that lane's node.
    pub fn integrate_lanes<const L: usize>(
        &self,
        a: f64,
        b: f64,
        panels: usize,
        mut f: impl FnMut([f64; L]) -> [f64; L],
    ) -> f64 {
        let h = (b - a) / panels as f64;
        let count = panels * N;
        let node = |k: usize| {
            let (p, i) = (k / N, k % N);
            let mid = a + (p as f64 + 0.5) * h;
            mid + 0.5 * h * self.nodes[i]
        };
        let mut total = 0.0;
        for first in (0..count).step_by(L.max(1)) {
            let values = f(std::array::from_fn(|j| node((first + j).min(count - 1))));
            for (j, value) in values.iter().enumerate().take(count - first) {
                total += self.weights[(first + j) % N] * value;
            }
        }
        0.5 * h * total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A function with no closed form the rule could hit exactly, so that any other order of
    /// the sum would show in the last bits.
    fn f(x: f64) -> f64 {
        (1.3 * x).sin() * (0.7 * x).exp() + 1.0 / (2.0 + x * x)
    }

    #[test]
    fn the_lanes_give_the_scalar_composite_rule_to_the_bit() {
        for panels in [1, 3, 5, 16] {
            let scalar = GAUSS_LEGENDRE_8.integrate(-0.4, 2.9, panels, f);
            // 8 lanes (the runtime's) and 4 fill whole calls; 3 leave a last call with spare
            // lanes.
            let eight = GAUSS_LEGENDRE_8.integrate_lanes(-0.4, 2.9, panels, |x: [f64; 8]| x.map(f));
            assert_eq!(
                eight.to_bits(),
                scalar.to_bits(),
                "{panels} panels, 8 lanes"
            );
            let four = GAUSS_LEGENDRE_8.integrate_lanes(-0.4, 2.9, panels, |x: [f64; 4]| x.map(f));
            let three = GAUSS_LEGENDRE_8.integrate_lanes(-0.4, 2.9, panels, |x: [f64; 3]| x.map(f));
            assert_eq!(four.to_bits(), scalar.to_bits(), "{panels} panels");
            assert_eq!(three.to_bits(), scalar.to_bits(), "{panels} panels");
            let four = GAUSS_LEGENDRE_4.integrate_lanes(-0.4, 2.9, panels, |x: [f64; 4]| x.map(f));
            let scalar = GAUSS_LEGENDRE_4.integrate(-0.4, 2.9, panels, f);
            assert_eq!(
                four.to_bits(),
                scalar.to_bits(),
                "{panels} panels, 4-point rule"
            );
        }
        // And the integral itself, against its value by an independent route (the same
        // integrand on a 2,000-panel 4-point rule).
        let reference = GAUSS_LEGENDRE_4.integrate(-0.4, 2.9, 2000, f);
        let four = GAUSS_LEGENDRE_8.integrate_lanes(-0.4, 2.9, 16, |x: [f64; 4]| x.map(f));
        assert!(
            (four - reference).abs() < 1e-12,
            "{four} against {reference}"
        );
    }
}
