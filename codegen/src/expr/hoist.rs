//! Hoisting: sines and cosines of real parameters (such as the tilt: `sin(phi)`; integer
//! parameters are left alone) become inputs of their own, `_sin_phi` and `_cos_phi`, which the
//! caller computes once per set of parameters instead of at every evaluation of a kernel.

use std::collections::HashMap;

use crate::back::emit::Module;
use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, Node};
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

/// `id` with every node for which `replace` gives a node replaced by it, bottom up and inside
/// the values of defined symbols (which become new defined symbols named with `suffix`).
pub(crate) fn rewrite_with(
    g: &mut Graph,
    id: Id,
    memo: &mut HashMap<Id, Id>,
    suffix: &str,
    replace: &mut dyn FnMut(&mut Graph, Id) -> Option<Id>,
) -> Id {
    if let Some(&done) = memo.get(&id) {
        return done;
    }
    let new = if let Some(new) = replace(g, id) {
        new
    } else if let Some(sym) = g.as_sym(id).filter(|&sym| g.definition(sym).is_some()) {
        // A defined symbol is emitted as its value: rewrite inside that, into a new symbol
        // (whose node comes after its value's, as evaluation in id order needs).
        let symbol = g.symbol(sym).clone();
        let SymbolKind::Defined {
            of,
            value,
            derivative,
        } = symbol.kind
        else {
            unreachable!("filtered on a definition");
        };
        let new_value = rewrite_with(g, value, memo, suffix, replace);
        if new_value == value {
            id
        } else {
            let new = g.add_symbol(Symbol {
                name: format!("{} ({suffix})", symbol.name),
                ident: format!("{}_{suffix}", symbol.ident),
                kind: SymbolKind::Defined {
                    of,
                    value: new_value,
                    // Left as it was: kernels are not differentiated after rewriting, and a
                    // derivative may refer back to its own symbol.
                    derivative,
                },
            });
            g.sym(new)
        }
    } else {
        let node = g.node(id).clone();
        let children: Vec<Id> = node
            .children()
            .iter()
            .map(|&c| rewrite_with(g, c, memo, suffix, replace))
            .collect();
        if children.as_slice() == node.children() {
            id
        } else {
            match node {
                Node::Add(_) => g.add(&children),
                Node::Mul(_) => g.mul(&children),
                Node::Pow(_) => g.pow(children[0], children[1]),
                Node::Call(func, _) => g.call(func, &children),
                Node::Num(_) | Node::Sym(_) => unreachable!("leaves have no children"),
            }
        }
    };
    memo.insert(id, new);
    new
}
