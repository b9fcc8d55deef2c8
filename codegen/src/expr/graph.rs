//! The arena of hash-consed nodes and the symbol table: one node per distinct subexpression.

use std::collections::HashMap;

use crate::expr::node::{Func, Id, Node, Num, SymId};
use crate::expr::symbol::{Symbol, SymbolKind};

/// An expression DAG. Nodes are interned, so two structurally equal expressions share one id;
/// together with the canonical forms built in `canon.rs` this makes many equal expressions
/// (`a + b` and `b + a`, `x * x` and `x^2`) compare equal by id.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    memo: HashMap<Node, Id>,
    symbols: Vec<Symbol>,
    symbol_by_name: HashMap<String, SymId>,
    jets: HashMap<(String, u32), SymId>,
    pub(crate) derivatives: HashMap<(Id, SymId), Id>,
    /// Whether sums contract the angle-addition identities (see `Graph::add`): on while a
    /// model's own formulas are read, off while they are differentiated and simplified, where a
    /// contraction could add the sine of a new angle beside those of its parts, which the
    /// simplifier does not cost (on the four shipped models it would not fire there).
    pub(crate) angle_sums: bool,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// Number of nodes in the arena.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the arena holds no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// Interns a node that is already in canonical form.
    /// The id of `node` if the graph has it (nothing is added: probing must not shift the ids
    /// that canonical forms are ordered by).
    pub(crate) fn existing(&self, node: &Node) -> Option<Id> {
        self.memo.get(node).copied()
    }

    pub(crate) fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        debug_assert!(
            node.children().iter().all(|c| c.index() < self.nodes.len()),
            "children must be added before their parents"
        );
        let id = Id(u32::try_from(self.nodes.len()).expect("more than 2^32 nodes"));
        self.nodes.push(node.clone());
        self.memo.insert(node, id);
        id
    }

    /// A numeric constant. Panics on a non-finite value (a bug in the caller); values that come
    /// from user input go through [`Graph::try_num`].
    pub fn num(&mut self, value: f64) -> Id {
        let num = Num::new(value).expect("non-finite constant");
        self.intern(Node::Num(num))
    }

    /// A numeric constant, or `None` when the value is not finite.
    pub fn try_num(&mut self, value: f64) -> Option<Id> {
        Num::new(value).map(|n| self.intern(Node::Num(n)))
    }

    /// The constant value of a node, if it is a number.
    pub fn as_num(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Num(n) => Some(n.get()),
            _ => None,
        }
    }

    /// The symbol of a node, if it is a symbol.
    pub fn as_sym(&self, id: Id) -> Option<SymId> {
        match self.node(id) {
            Node::Sym(s) => Some(*s),
            _ => None,
        }
    }

    /// The node for a symbol.
    pub fn sym(&mut self, sym: SymId) -> Id {
        self.intern(Node::Sym(sym))
    }

    /// All symbols, indexed by [`SymId::index`].
    pub fn symbols(&self) -> &[Symbol] {
        &self.symbols
    }

    /// One symbol.
    pub fn symbol(&self, sym: SymId) -> &Symbol {
        &self.symbols[sym.index()]
    }

    /// Looks a symbol up by its printed name.
    pub fn symbol_named(&self, name: &str) -> Option<SymId> {
        self.symbol_by_name.get(name).copied()
    }

    pub(crate) fn add_symbol(&mut self, symbol: Symbol) -> SymId {
        let id = SymId(u32::try_from(self.symbols.len()).expect("more than 2^32 symbols"));
        self.symbol_by_name.insert(symbol.name.clone(), id);
        self.symbols.push(symbol);
        id
    }

    fn plain_symbol(&mut self, name: &str, kind: SymbolKind) -> SymId {
        self.add_symbol(Symbol {
            name: name.to_string(),
            ident: name.to_string(),
            kind,
        })
    }

    /// Declares an independent variable.
    pub fn variable(&mut self, name: &str) -> SymId {
        self.plain_symbol(name, SymbolKind::Variable)
    }

    /// Declares a runtime parameter (constant in every variable).
    pub fn parameter(&mut self, name: &str) -> SymId {
        self.plain_symbol(name, SymbolKind::Parameter)
    }

    /// Declares a runtime parameter whose values are whole numbers.
    pub fn integer_parameter(&mut self, name: &str) -> SymId {
        self.plain_symbol(name, SymbolKind::IntegerParameter)
    }

    /// True when `id` is a whole number for every value of its symbols: built from integer
    /// constants and integer parameters by sums and products.
    pub fn is_integer_valued(&self, id: Id) -> bool {
        match self.node(id) {
            Node::Num(n) => n.get().fract() == 0.0,
            Node::Sym(s) => self.symbol(*s).kind == SymbolKind::IntegerParameter,
            Node::Add(cs) | Node::Mul(cs) => cs.iter().all(|&c| self.is_integer_valued(c)),
            _ => false,
        }
    }

    /// Declares a function of the variable `of` and returns its value symbol (jet order 0).
    pub fn function(&mut self, name: &str, of: SymId) -> SymId {
        self.jet(name, of, 0)
    }

    /// The `order`-th jet entry of a declared function, created on first use.
    pub fn jet(&mut self, function: &str, of: SymId, order: u32) -> SymId {
        let key = (function.to_string(), order);
        if let Some(&id) = self.jets.get(&key) {
            return id;
        }
        let id = self.add_symbol(Symbol::jet(function, of, order));
        self.jets.insert(key, id);
        id
    }

    /// Declares a symbol whose derivative in `of` is `derivative`.
    pub fn integral(&mut self, name: &str, of: SymId, derivative: Id) -> SymId {
        self.plain_symbol(name, SymbolKind::Integral { of, derivative })
    }

    /// Declares a named function of `of` with the given value; its derivative is set later with
    /// [`Graph::set_defined_derivative`] (zero until then).
    pub fn defined(&mut self, name: &str, of: SymId, value: Id) -> SymId {
        let zero = self.num(0.0);
        self.plain_symbol(
            name,
            SymbolKind::Defined {
                of,
                value,
                derivative: zero,
            },
        )
    }

    /// Sets the declared derivative of a symbol made by [`Graph::defined`].
    pub fn set_defined_derivative(&mut self, sym: SymId, d: Id) {
        if let SymbolKind::Defined { derivative, .. } = &mut self.symbols[sym.index()].kind {
            *derivative = d;
        }
        // Derivatives taken before the rule was known are stale.
        self.derivatives.clear();
    }

    /// The value expression of a defined symbol.
    pub fn definition(&self, sym: SymId) -> Option<Id> {
        match self.symbol(sym).kind {
            SymbolKind::Defined { value, .. } => Some(value),
            _ => None,
        }
    }

    /// Shorthand for a one-argument function call.
    pub fn call1(&mut self, func: Func, arg: Id) -> Id {
        self.call(func, &[arg])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(&[a, nb])
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        let m1 = self.num(-1.0);
        self.mul(&[m1, a])
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let m1 = self.num(-1.0);
        let inv = self.pow(b, m1);
        self.mul(&[a, inv])
    }

    /// `a^n` for a numeric exponent.
    pub fn pown(&mut self, a: Id, n: f64) -> Id {
        let e = self.num(n);
        self.pow(a, e)
    }

    /// `sqrt(a)`, kept as `a^(1/2)`.
    pub fn sqrt(&mut self, a: Id) -> Id {
        self.pown(a, 0.5)
    }

    /// Every node reachable from `roots` (through definitions of defined symbols too), in
    /// increasing id order: children, and definitions, come first.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            let node = self.node(id);
            stack.extend_from_slice(node.children());
            if let Node::Sym(sym) = node {
                stack.extend(self.definition(*sym));
            }
        }
        seen.iter()
            .enumerate()
            .filter(|(_, &s)| s)
            .map(|(i, _)| Id(i as u32))
            .collect()
    }

    /// The symbols whose values the expressions `roots` need (defined symbols are seen through).
    pub fn free_symbols(&self, roots: &[Id]) -> Vec<SymId> {
        let mut syms: Vec<SymId> = self
            .reachable(roots)
            .into_iter()
            .filter_map(|id| self.as_sym(id))
            .filter(|&s| self.definition(s).is_none())
            .collect();
        syms.sort();
        syms
    }
}
