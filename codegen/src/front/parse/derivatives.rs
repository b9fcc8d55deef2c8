//! Derivatives found rather than declared. A vector definition that moves only with the
//! frame's variable is differentiated with the frame's rates; where a component of that
//! derivative is, by its fingerprint and at random real points, a node the model already has
//! that costs fewer operations (or 0), the vector becomes a function with the cheaper
//! derivative, as if written with `with_derivative`. So a base curve built from the fixed
//! axes, `x e_x + cos(phi) y e_y + sin(phi) y e_z`, has the derivative `alpha T` that the frame
//! defines, which no canonical form of its components shows.

use super::*;
use crate::expr::fingerprint::Fingerprints;
use crate::expr::interp::Env;
use crate::expr::simplify::Simplifier;

/// Definitions probed per model at most: each probe copies the graph (to put it back if
/// nothing is found), so a model of many vector definitions stays quick to read.
const MAX_PROBES: usize = 64;

/// The graph's fingerprints, kept across probes, and how many probes are left.
pub(super) struct Probes {
    prints: Fingerprints,
    left: usize,
}

impl Default for Probes {
    fn default() -> Probes {
        Probes {
            prints: Fingerprints::new(),
            left: MAX_PROBES,
        }
    }
}

impl Builder {
    /// `value` (the definition `name`), or the same vector with a found derivative.
    pub(super) fn with_found_derivative(
        &mut self,
        name: &str,
        value: Value,
        span: Span,
    ) -> Result<Value> {
        let (Value::Vector(v), Some(frame)) = (value, self.model.frame.clone()) else {
            return Ok(value);
        };
        let of = frame.var;
        let g = &self.model.graph;
        let constant = v.c.iter().all(|c| g.as_num(*c).is_some());
        if constant || self.probes.left == 0 || !self.moves_only_with(&v.c, of) {
            return Ok(value);
        }
        self.probes.left -= 1;
        // The probe adds nodes; where it finds nothing, the graph is put back as it was, so
        // that a model without such a derivative generates what it did without the probe
        // (node ids order canonical forms). Derivatives are taken without the angle sums, as
        // everywhere else.
        let before = self.model.graph.clone();
        let g = &mut self.model.graph;
        let angle_sums = std::mem::replace(&mut g.angle_sums, false);
        let d = g.vdiff(v, of, &frame);
        let zero = g.num(0.0);
        g.angle_sums = angle_sums;
        let prints = &mut self.probes.prints;
        prints.update(g);
        let mut cost = Simplifier::new();
        let mut found = d.c;
        for (j, f) in found.iter_mut().enumerate() {
            let plain = cost.cost(g, d.c[j]);
            let zero = prints.is_zero(d.c[j]).then_some(zero);
            let best = prints
                .equal_to(d.c[j])
                .into_iter()
                .chain(zero)
                .map(|id| (cost.cost(g, id), id))
                .filter(|&(c, id)| c < plain && agree_in_the_reals(g, d.c[j], id))
                .min();
            if let Some((_, id)) = best {
                *f = id;
            }
        }
        let put_back = |builder: &mut Builder| {
            builder.probes.prints.truncate(before.len());
            builder.model.graph = before;
            Ok(value)
        };
        if found == d.c {
            return put_back(self);
        }
        let found = Value::Vector(Vector::new(found));
        match self.with_derivative(name, of, value, found, span) {
            Ok(value) => Ok(value),
            // A constant component whose found rate the simplifier cannot show to be 0: the
            // vector stays as written.
            Err(_) => put_back(self),
        }
    }

    /// Whether none of `parts` changes with a variable other than `of`, read off their
    /// symbols (defined symbols are seen through; a derivative would add nodes).
    fn moves_only_with(&self, parts: &[Id], of: SymId) -> bool {
        let g = &self.model.graph;
        g.free_symbols(parts)
            .into_iter()
            .all(|s| match g.symbol(s).kind {
                SymbolKind::Variable => s == of,
                SymbolKind::Parameter | SymbolKind::IntegerParameter => true,
                // (Defined symbols are seen through, so never listed.)
                SymbolKind::Jet { of: o, .. }
                | SymbolKind::Integral { of: o, .. }
                | SymbolKind::Defined { of: o, .. } => o == of,
            })
    }
}

/// Whether `a` and `b` agree in `f64` at 16 random real points (symbols of either sign, whole
/// numbers for integer parameters), at 8 or more of which both are finite: the fingerprints'
/// verdict checked where the model is evaluated.
fn agree_in_the_reals(g: &Graph, a: Id, b: Id) -> bool {
    let symbols = g.free_symbols(&[a, b]);
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = || {
        // xorshift64*: a fixed sequence, so generation stays deterministic.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        state.wrapping_mul(0x2545_F491_4F6C_DD1D)
    };
    let mut finite = 0;
    for _ in 0..16 {
        let mut env = Env::new(g);
        for &s in &symbols {
            let r = next();
            let value = match g.symbol(s).kind {
                SymbolKind::IntegerParameter => (1 + r % 6) as f64,
                _ => {
                    let magnitude = 0.25 + 1.75 * ((r >> 11) as f64 / (1u64 << 53) as f64);
                    if r & 1 == 1 {
                        -magnitude
                    } else {
                        magnitude
                    }
                }
            };
            env.set(s, value);
        }
        let (x, y) = (g.eval(a, &env), g.eval(b, &env));
        if x.is_finite() && y.is_finite() {
            if (x - y).abs() > 1e-8 * (1.0 + x.abs() + y.abs()) {
                return false;
            }
            finite += 1;
        }
    }
    finite >= 8
}

#[cfg(test)]
mod tests {
    use crate::expr::interp::Env;
    use crate::front::model::{Model, Value};

    #[test]
    fn a_found_derivative_is_the_derivative() {
        // L = |(2x/r, 2y/r, 0)| = 2 everywhere; with the frame fixed, V' = 2 z' T. (A root's
        // sign once drawn per value rather than per point made sqrt of a constant 4 look like
        // -2 here, and V' like -2 z' T.)
        let src = "let s = variable();\n\
                   let x = function(s);\n\
                   let y = function(s);\n\
                   let z = function(s);\n\
                   let [T, N, B] = frame(s, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\n\
                   let r = sqrt(x * x + y * y);\n\
                   let L = norm(vector(2.0 * x / r, 2.0 * y / r, 0.0));\n\
                   let W = -2.0 * diff(z, s);\n\
                   let V = L * z * T;\n";
        let mut model = Model::parse(src, "found.model").expect("the model parses");
        let Some(Value::Vector(v)) = model.get("V").map(|b| b.value) else {
            panic!("V is a vector")
        };
        let g = &mut model.graph;
        let s = g.symbol_named("s").unwrap();
        let d = g.diff(v.c[0], s);
        let mut env = Env::new(g);
        for (name, value) in [("x", 0.7), ("y", -0.4), ("z", 1.3), ("z'", 1.0)] {
            env.set(g.symbol_named(name).expect(name), value);
        }
        let got = g.eval(d, &env);
        assert!((got - 2.0).abs() < 1e-12, "V'.T = {got}, not 2 z'");
    }

    #[test]
    fn the_base_curve_from_the_fixed_axes_gets_alpha_t() {
        let src = include_str!("../../../../models/peristome_expanded.model");
        let model = Model::parse(src, "peristome_expanded.model").expect("the model parses");
        let Some(Value::Vector(r)) = model.get("R").map(|b| b.value) else {
            panic!("R is a vector")
        };
        let g = &model.graph;
        // R's components became defined symbols whose declared derivative was found.
        for c in &r.c[..2] {
            let sym = g.as_sym(*c).expect("a defined component");
            assert!(
                g.definition(sym).is_some(),
                "{} defined",
                g.symbol(sym).name
            );
        }
    }
}
