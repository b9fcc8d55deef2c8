//! Hoisting: sines and cosines of real parameters (such as the tilt: `sin(phi)`; integer
//! parameters are left alone) become inputs of their own, `_sin_phi` and `_cos_phi`, which the
//! caller computes once per set of parameters instead of at every evaluation of a kernel.

use std::collections::HashMap;

use crate::back::emit::Module;
use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, Node};
use crate::expr::rewrite::rewrite_with;
use crate::expr::symbol::{Symbol, SymbolKind};

/// The input name of `func(parameter)`: `_sin_phi`. Names starting with `_` are reserved for
/// generated code, so no model name can clash with it.
pub fn hoisted_name(func: Func, parameter: &str) -> String {
    format!("_{}_{parameter}", func.name())
}

/// Replaces, in every output of `module` and in the values of the defined symbols they read,
/// `sin(p)` and `cos(p)` of a parameter `p` by a parameter symbol named [`hoisted_name`]. Returns the hoisted inputs as (name, function,
/// parameter).
pub fn hoist_constant_calls(g: &mut Graph, module: &mut Module) -> Vec<(String, Func, String)> {
    let mut memo: HashMap<Id, Id> = HashMap::new();
    let mut hoisted = Vec::new();
    for kernel in &mut module.kernels {
        for (_, id) in &mut kernel.outputs {
            *id = rewrite(g, *id, &mut memo, &mut hoisted);
        }
    }
    hoisted
}

/// The parameter `p` of a node `sin(p)` or `cos(p)`, if it is one.
fn constant_call(g: &Graph, id: Id) -> Option<(Func, String)> {
    let Node::Call(func @ (Func::Sin | Func::Cos), args) = g.node(id) else {
        return None;
    };
    let [arg] = args.as_ref() else {
        return None;
    };
    let sym = g.as_sym(*arg)?;
    let symbol = g.symbol(sym);
    (symbol.kind == SymbolKind::Parameter).then(|| (*func, symbol.ident.clone()))
}

fn rewrite(
    g: &mut Graph,
    id: Id,
    memo: &mut HashMap<Id, Id>,
    hoisted: &mut Vec<(String, Func, String)>,
) -> Id {
    let mut replace = |g: &mut Graph, id: Id| {
        let (func, parameter) = constant_call(g, id)?;
        let name = hoisted_name(func, &parameter);
        let sym = match g.symbol_named(&format!("{}({parameter})", func.name())) {
            Some(sym) => sym,
            None => {
                hoisted.push((name.clone(), func, parameter.clone()));
                g.add_symbol(Symbol {
                    name: format!("{}({parameter})", func.name()),
                    ident: name.clone(),
                    kind: SymbolKind::Parameter,
                })
            }
        };
        Some(g.sym(sym))
    };
    rewrite_with(g, id, memo, "hoisted", &mut replace)
}
