//! The typed interface of a generated surface module: what each input of the kernels is (a jet
//! of which function to which order, the arc length, a scalar, the hoisted sine or cosine of a
//! scalar) and what the model declares, emitted as constants beside the kernels so that the
//! runtime fills the inputs without reading their names.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::expr::graph::Graph;
use crate::expr::node::{Func, SymId};
use crate::expr::rewrite::rewrite_with;
use crate::expr::symbol::SymbolKind;
use crate::front::model::{BindingKind, Model, Value};

/// What one input of the kernels is.
#[derive(Clone, Debug, PartialEq)]
pub enum InputKind {
    /// Derivative `order` of the declared function `function` of the first variable.
    Jet { function: String, order: u32 },
    /// The arc length of the base curve (x(s), y(s)).
    ArcLength,
    /// A declared scalar.
    Constant(String),
    /// The hoisted sine of a declared scalar.
    Sin(String),
    /// The hoisted cosine of a declared scalar.
    Cos(String),
}

/// A model whose inputs the runtime could not supply.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum InterfaceError {
    #[error(
        "the integral `{0}` is not the arc length of the base curve, \
         integral(s, sqrt(diff(x, s)^2 + diff(y, s)^2)), the only integral the runtime supplies"
    )]
    Integral(String),
    #[error(
        "`{function}` is a function of `{of}`; the runtime supplies functions of `{first}` only"
    )]
    Variable {
        function: String,
        of: String,
        first: String,
    },
    #[error("the kernels read derivative {order} of `{function}`; splines give three")]
    Order { function: String, order: u32 },
}

/// Highest derivative of a function of s that the runtime's splines and curves provide.
pub const MAX_ORDER: u32 = 3;

/// What each of `inputs` (the fields of the inputs struct, in order) is. `hoisted` lists the
/// hoisted calls as (input name, function, scalar); `first` is the variable along the rim.
pub fn input_kinds(
    g: &mut Graph,
    inputs: &[SymId],
    hoisted: &[(String, Func, String)],
    first: SymId,
) -> Result<Vec<InputKind>, InterfaceError> {
    let first_name = g.symbol(first).name.clone();
    let mut kinds = Vec::with_capacity(inputs.len());
    for &sym in inputs {
        let symbol = g.symbol(sym).clone();
        let kind = match symbol.kind {
            SymbolKind::Jet {
                function,
                of,
                order,
            } => {
                if of != first {
                    return Err(InterfaceError::Variable {
                        function,
                        of: g.symbol(of).name.clone(),
                        first: first_name,
                    });
                }
                if order > MAX_ORDER {
                    return Err(InterfaceError::Order { function, order });
                }
                InputKind::Jet { function, order }
            }
            SymbolKind::Integral { of, derivative } => {
                if of != first || Some(derivative) != base_curve_speed(g, first) {
                    return Err(InterfaceError::Integral(symbol.name));
                }
                InputKind::ArcLength
            }
            SymbolKind::Parameter | SymbolKind::IntegerParameter => {
                match hoisted.iter().find(|(name, _, _)| *name == symbol.ident) {
                    Some((_, Func::Sin, p)) => InputKind::Sin(p.clone()),
                    Some((_, Func::Cos, p)) => InputKind::Cos(p.clone()),
                    Some((_, _, p)) => unreachable!("only sines and cosines are hoisted ({p})"),
                    None => InputKind::Constant(symbol.ident),
                }
            }
            SymbolKind::Variable | SymbolKind::Defined { .. } => {
                unreachable!("variables are arguments and defined symbols are emitted as values")
            }
        };
        kinds.push(kind);
    }
    Ok(kinds)
}

/// sqrt(x'^2 + y'^2) of the functions `x` and `y` of `first`, when the model declares them.
fn base_curve_speed(g: &mut Graph, first: SymId) -> Option<crate::expr::node::Id> {
    let declared = |g: &Graph, name: &str| {
        g.symbols().iter().any(|s| {
            matches!(&s.kind, SymbolKind::Jet { function, of, order: 0 } if function == name && *of == first)
        })
    };
    if !(declared(g, "x") && declared(g, "y")) {
        return None;
    }
    let xs = g.jet("x", first, 1);
    let ys = g.jet("y", first, 1);
    let (xs, ys) = (g.sym(xs), g.sym(ys));
    let two = g.num(2.0);
    let half = g.num(0.5);
    let squares = [g.pow(xs, two), g.pow(ys, two)];
    let sum = g.add(&squares);
    Some(g.pow(sum, half))
}

/// The inputs that no kernel reads once a scalar is zero, as (input index, scalar): for each
/// arc-length input (the one costly to fill), each declared scalar `p` for which the outputs
/// `roots` with `p = 0` substituted no longer contain it. The runtime then fills it with 0
/// instead of looking it up (for the peristome: lambda, when the rib height eps is 0).
pub fn idle_when_zero(
    g: &mut Graph,
    roots: &[crate::expr::node::Id],
    inputs: &[SymId],
    kinds: &[InputKind],
    constants: &[(String, bool)],
) -> Vec<(usize, String)> {
    let mut idle = Vec::new();
    for (k, (&input, kind)) in inputs.iter().zip(kinds).enumerate() {
        if *kind != InputKind::ArcLength {
            continue;
        }
        for (name, _) in constants {
            let Some(p) = g.symbol_named(name) else {
                continue;
            };
            let zero = g.num(0.0);
            let mut memo = std::collections::HashMap::new();
            let mut replace = |g: &mut Graph, id| (g.as_sym(id) == Some(p)).then_some(zero);
            let substituted: Vec<_> = roots
                .iter()
                .map(|&r| rewrite_with(g, r, &mut memo, "at_zero", &mut replace))
                .collect();
            if !g.free_symbols(&substituted).contains(&input) {
                idle.push((k, name.clone()));
            }
        }
    }
    idle
}

/// The functions of `first` and the scalars (name, whole number or not) that the model's
/// `let` statements declare, in file order.
pub fn declarations(model: &Model, first: SymId) -> (Vec<String>, Vec<(String, bool)>) {
    let (mut functions, mut constants) = (Vec::new(), Vec::new());
    for binding in model.bindings() {
        let Value::Scalar(id) = binding.value else {
            continue;
        };
        if binding.kind != BindingKind::Declaration {
            continue;
        }
        let Some(sym) = model.graph.as_sym(id) else {
            continue;
        };
        let symbol = model.graph.symbol(sym);
        match &symbol.kind {
            SymbolKind::Jet { function, of, .. } if *of == first => {
                functions.push(function.clone())
            }
            SymbolKind::Parameter => constants.push((symbol.ident.clone(), false)),
            SymbolKind::IntegerParameter => constants.push((symbol.ident.clone(), true)),
            _ => {}
        }
    }
    (functions, constants)
}

/// The `interface` module of a generated file.
pub fn interface_tokens(
    kinds: &[InputKind],
    functions: &[String],
    constants: &[(String, bool)],
    idle: &[(usize, String)],
) -> TokenStream {
    let idle = idle.iter().map(|(k, p)| {
        let k = Literal::usize_unsuffixed(*k);
        quote!((#k, #p))
    });
    let inputs = kinds.iter().map(|k| match k {
        InputKind::Jet { function, order } => {
            let order = Literal::u32_unsuffixed(*order);
            quote!(Input::Jet { function: #function, order: #order })
        }
        InputKind::ArcLength => quote!(Input::ArcLength),
        InputKind::Constant(name) => quote!(Input::Constant(#name)),
        InputKind::Sin(name) => quote!(Input::Sin(#name)),
        InputKind::Cos(name) => quote!(Input::Cos(#name)),
    });
    let constants = constants
        .iter()
        .map(|(name, integer)| quote!(Constant { name: #name, integer: #integer }));
    quote! {
        /// What the kernels read and what the model declares, as typed data: the runtime fills
        /// the inputs from [`interface::INPUTS`] and checks configs against the declarations.
        pub mod interface {
            /// One input of the kernels.
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub enum Input {
                /// Derivative `order` of the declared function `function` of s.
                Jet { function: &'static str, order: u32 },
                /// The arc length of the base curve (x(s), y(s)).
                ArcLength,
                /// A declared scalar.
                Constant(&'static str),
                /// The sine of a declared scalar, computed once per surface.
                Sin(&'static str),
                /// The cosine of a declared scalar, computed once per surface.
                Cos(&'static str),
            }

            /// A scalar the model declares.
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub struct Constant {
                pub name: &'static str,
                /// Declared with `integer_parameter()`: a whole number.
                pub integer: bool,
            }

            /// The inputs, in the order of `INPUT_FIELDS`.
            pub const INPUTS: &[Input] = &[#(#inputs),*];

            /// The functions of s the model declares, in declaration order.
            pub const FUNCTIONS: &[&str] = &[#(#functions),*];

            /// The scalars the model declares, in declaration order.
            pub const CONSTANTS: &[Constant] = &[#(#constants),*];

            /// (input index, scalar): the input that no kernel reads while the scalar is 0.
            pub const IDLE_WHEN_ZERO: &[(usize, &str)] = &[#(#idle),*];
        }
    }
}
