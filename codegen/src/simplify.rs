//! Simplification by measured op counts: bottom-up, each sum or product is also tried in
//! expanded form (one level of distribution, so that the canonical constructors can cancel
//! terms and apply the Pythagorean identity), and the cheaper form is kept. "Cheaper" is the
//! number of operations that lowering the form would add to a context program holding what is
//! computed anyway (common subexpressions already paid for are free).

use std::collections::HashMap;

use crate::graph::Graph;
use crate::lower::Program;
use crate::node::{Id, Node};

/// Largest number of terms one expansion may produce; larger expansions are not tried.
const MAX_EXPANDED_TERMS: usize = 96;

/// Memo tables for [`Graph::simplify`] and the context program costs are measured against;
/// reuse one across outputs that share subexpressions, and [`Simplifier::commit`] what will be
/// computed anyway.
#[derive(Default)]
pub struct Simplifier {
    simplified: HashMap<Id, Id>,
    cost: HashMap<Id, f64>,
    context: Program,
}

impl Simplifier {
    /// Fresh memo tables.
    pub fn new() -> Simplifier {
        Simplifier::default()
    }

    /// Operations to evaluate `id` as a tree (shared subtrees counted each time they occur),
    /// counted like `sympy.count_ops`.
    pub fn tree_cost(&mut self, g: &Graph, id: Id) -> f64 {
        if let Some(&c) = self.cost.get(&id) {
            return c;
        }
        let node = g.node(id);
        let own = match node {
            Node::Num(_) | Node::Sym(_) => 0.0,
            // `-x` costs a negation where `2 x` costs a product: both are one operation.
            Node::Add(ts) => (ts.len() - 1) as f64,
            Node::Mul(fs) => (fs.len() - 1) as f64,
            Node::Pow(_) | Node::Call(..) => 1.0,
        };
        let children: Vec<Id> = node.children().to_vec();
        let total = own + children.iter().map(|&c| self.tree_cost(g, c)).sum::<f64>();
        self.cost.insert(id, total);
        total
    }

    /// Operations that computing `id` adds to the context program.
    pub fn cost(&mut self, g: &Graph, id: Id) -> usize {
        let c = self.context.checkpoint();
        self.context.lower(g, id);
        let n = self.context.added_since(c);
        self.context.rollback(c);
        n
    }

    /// Adds `id` to the context: later costs treat it, and its subexpressions, as computed.
    pub fn commit(&mut self, g: &Graph, id: Id) {
        self.context.lower(g, id);
    }

    /// Simplifies `id`, returning an equal expression that is no more costly.
    pub fn simplify(&mut self, g: &mut Graph, id: Id) -> Id {
        if let Some(&s) = self.simplified.get(&id) {
            return s;
        }
        let node = g.node(id).clone();
        let rebuilt = match &node {
            Node::Num(_) | Node::Sym(_) => id,
            Node::Add(ts) => {
                let ts: Vec<Id> = ts.iter().map(|&t| self.simplify(g, t)).collect();
                g.add(&ts)
            }
            Node::Mul(fs) => {
                let fs: Vec<Id> = fs.iter().map(|&f| self.simplify(g, f)).collect();
                g.mul(&fs)
            }
            Node::Pow([b, e]) => {
                let (b, e) = (self.simplify(g, *b), self.simplify(g, *e));
                g.pow(b, e)
            }
            Node::Call(f, args) => {
                let args: Vec<Id> = args.iter().map(|&a| self.simplify(g, a)).collect();
                g.call(*f, &args)
            }
        };
        let mut best = rebuilt;
        let mut best_cost = None;
        if let Some(expanded) = expand_one_level(g, rebuilt) {
            let (e, r) = (self.cost(g, expanded), self.cost(g, rebuilt));
            if e < r {
                best = expanded;
            }
            best_cost = Some(e.min(r));
        }
        if best != id {
            let best_cost = best_cost.unwrap_or_else(|| self.cost(g, best));
            if best_cost > self.cost(g, id) {
                best = id;
            }
        }
        self.simplified.insert(id, best);
        self.simplified.insert(best, best);
        best
    }
}

impl Graph {
    /// Simplifies one expression with fresh memo tables.
    pub fn simplify(&mut self, id: Id) -> Id {
        Simplifier::new().simplify(self, id)
    }
}

/// The terms of a product or power of sums multiplied out once (the terms of the inner sums
/// are taken as they are); for a sum, each of its terms expanded so. `None` when nothing
/// distributes or the result would exceed [`MAX_EXPANDED_TERMS`] terms.
pub fn expand_one_level(g: &mut Graph, id: Id) -> Option<Id> {
    let terms = match g.node(id).clone() {
        Node::Add(ts) => {
            let mut out = Vec::new();
            let mut changed = false;
            for t in ts.iter() {
                match distribute(g, *t) {
                    Some(expanded) => {
                        changed = true;
                        out.extend(expanded);
                    }
                    None => out.push(*t),
                }
                if out.len() > MAX_EXPANDED_TERMS {
                    return None;
                }
            }
            if !changed {
                return None;
            }
            out
        }
        Node::Mul(_) | Node::Pow(_) => distribute(g, id)?,
        _ => return None,
    };
    Some(g.add(&terms))
}

/// Multiplies out the sum factors of one product term (integer powers of sums included).
fn distribute(g: &mut Graph, term: Id) -> Option<Vec<Id>> {
    let mut sums: Vec<Vec<Id>> = Vec::new();
    let mut others: Vec<Id> = Vec::new();
    for f in g.factors(term) {
        match g.node(f).clone() {
            Node::Add(ts) => sums.push(ts.to_vec()),
            Node::Pow([b, e]) => match (g.node(b).clone(), g.as_num(e)) {
                (Node::Add(ts), Some(k)) if k.fract() == 0.0 && (2.0..=4.0).contains(&k) => {
                    for _ in 0..k as usize {
                        sums.push(ts.to_vec());
                    }
                }
                _ => others.push(f),
            },
            _ => others.push(f),
        }
    }
    if sums.is_empty() {
        return None;
    }
    let count: usize = sums.iter().map(Vec::len).product();
    if count > MAX_EXPANDED_TERMS {
        return None;
    }
    let mut products: Vec<Vec<Id>> = vec![others];
    for sum in &sums {
        let mut next = Vec::with_capacity(products.len() * sum.len());
        for p in &products {
            for &t in sum {
                let mut q = p.clone();
                q.push(t);
                next.push(q);
            }
        }
        products = next;
    }
    Some(products.iter().map(|p| g.mul(p)).collect())
}
