//! Symbols: independent variables, parameters, jets of declared functions and declared integrals.

use crate::expr::node::{Id, SymId};

/// What a symbol stands for, which decides how it is differentiated.
#[derive(Clone, Debug, PartialEq)]
pub enum SymbolKind {
    /// An independent variable such as `s` or `theta`.
    Variable,
    /// A runtime constant: its derivative with respect to every variable is zero.
    Parameter,
    /// A runtime constant that is always a whole number (such as a rib sharpness): powers with
    /// it in the exponent are emitted as `powi`.
    IntegerParameter,
    /// The `order`-th derivative of the declared function `function` of the variable `of`.
    /// Differentiating it in `of` gives the next entry of the same jet.
    Jet {
        function: String,
        of: SymId,
        order: u32,
    },
    /// A symbol whose derivative in `of` is the expression `derivative` (for example an arc
    /// length `lambda` with `lambda' = alpha`).
    Integral { of: SymId, derivative: Id },
    /// A named function of `of` with a known `value` and a declared `derivative` in `of` (zero in
    /// other variables). The simplifier treats it as an atom; evaluation and emission use `value`.
    Defined {
        of: SymId,
        value: Id,
        derivative: Id,
    },
}

/// An entry of the symbol table.
#[derive(Clone, Debug, PartialEq)]
pub struct Symbol {
    /// Printed name: `r0`, `r0'`, `r0''`, `r0^(4)`.
    pub name: String,
    /// A Rust identifier for the symbol: `r0`, `r0_d1`, `r0_d2`.
    pub ident: String,
    pub kind: SymbolKind,
}

impl Symbol {
    /// Builds the entry for the `order`-th derivative of `function`.
    pub(crate) fn jet(function: &str, of: SymId, order: u32) -> Symbol {
        let name = match order {
            0 => function.to_string(),
            1..=3 => format!("{function}{}", "'".repeat(order as usize)),
            _ => format!("{function}^({order})"),
        };
        let ident = match order {
            0 => function.to_string(),
            _ => format!("{function}_d{order}"),
        };
        Symbol {
            name,
            ident,
            kind: SymbolKind::Jet {
                function: function.to_string(),
                of,
                order,
            },
        }
    }
}
