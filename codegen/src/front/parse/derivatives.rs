//! Derivatives found rather than declared. A vector definition that moves only with the
//! frame's variable is differentiated with the frame's rates; where a component of that
//! derivative is, by its fingerprint, a node the model already has that costs fewer
//! operations (or 0), the vector becomes a function with the cheaper derivative, as if
//! written with `with_derivative`. So a base curve built from the fixed axes,
//! `x e_x + cos(phi) y e_y + sin(phi) y e_z`, has the derivative `alpha T` that the frame
//! defines, which no canonical form of its components shows.

use super::*;
use crate::expr::fingerprint::Fingerprints;
use crate::expr::simplify::Simplifier;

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
        if constant || !self.moves_only_with(&v.c, of) {
            return Ok(value);
        }
        // The probe adds nodes; where it finds nothing, the graph is put back as it was, so
        // that a model without such a derivative generates what it did without the probe
        // (node ids order canonical forms).
        let before = self.model.graph.clone();
        let g = &mut self.model.graph;
        let d = g.vdiff(v, of, &frame);
        let zero = g.num(0.0);
        let mut prints = Fingerprints::new();
        prints.update(g);
        let mut cost = Simplifier::new();
        let mut found = d.c;
        for (j, f) in found.iter_mut().enumerate() {
            let plain = cost.cost(g, d.c[j]);
            let candidates = prints.equal_to(d.c[j]).iter().copied();
            let zero = prints.is_zero(d.c[j]).then_some(zero);
            if let Some((c, id)) = candidates
                .chain(zero)
                .map(|id| (cost.cost(g, id), id))
                .min()
            {
                if c < plain {
                    *f = id;
                }
            }
        }
        if found == d.c {
            self.model.graph = before;
            return Ok(value);
        }
        let found = Value::Vector(Vector::new(found));
        match self.with_derivative(name, of, value, found, span) {
            Ok(value) => Ok(value),
            // A constant component whose found rate the simplifier cannot show to be 0: the
            // vector stays as written.
            Err(_) => {
                self.model.graph = before;
                Ok(value)
            }
        }
    }

    /// Whether none of `parts` changes with a variable other than `of`, read off their
    /// symbols (a derivative would add nodes, and new nodes reorder canonical forms).
    fn moves_only_with(&self, parts: &[Id], of: SymId) -> bool {
        let g = &self.model.graph;
        g.free_symbols(parts)
            .into_iter()
            .all(|s| match g.symbol(s).kind {
                SymbolKind::Variable => s == of,
                SymbolKind::Parameter | SymbolKind::IntegerParameter => true,
                SymbolKind::Jet { of: o, .. } | SymbolKind::Integral { of: o, .. } => o == of,
                SymbolKind::Defined { of: o, .. } => o == of,
            })
    }
}
