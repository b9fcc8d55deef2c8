//! Rewriting an expression bottom up: every node for which a rule gives a replacement is
//! replaced, inside the values of defined symbols too (hoisting and substitution use it).

use std::collections::HashMap;

use crate::expr::graph::Graph;
use crate::expr::node::{Id, Node};
use crate::expr::symbol::{Symbol, SymbolKind};

/// `id` with every node for which `replace` gives a node replaced by it, bottom up and inside
/// the values of defined symbols (which become new defined symbols named with `suffix`).
pub fn rewrite_with(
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
