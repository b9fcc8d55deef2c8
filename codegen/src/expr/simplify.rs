//! Simplification by measured op counts: bottom-up, each sum or product is also tried in
//! expanded form (one level of distribution, so that the canonical constructors can cancel
//! terms and apply the Pythagorean identity), and the cheaper form is kept. "Cheaper" is the
//! number of operations that lowering the form would add to a context program holding what is
//! computed anyway (common subexpressions already paid for are free).

use std::collections::HashMap;

use crate::back::lower::Program;
use crate::expr::graph::Graph;
use crate::expr::node::{Id, Node};

/// Largest number of terms one expansion may produce; larger expansions are not tried.
const MAX_EXPANDED_TERMS: usize = 96;

/// Memo tables for [`Graph::simplify`] and the context program costs are measured against;
/// reuse one across outputs that share subexpressions, and [`Simplifier::commit`] what will be
/// computed anyway.
#[derive(Default)]
pub struct Simplifier {
    simplified: HashMap<Id, Id>,
    factored: HashMap<Id, Id>,
    context: Program,
}

impl Simplifier {
    /// Fresh memo tables.
    pub fn new() -> Simplifier {
        Simplifier::default()
    }

    /// Operations that computing `id` adds to the context program.
    pub fn cost(&mut self, g: &Graph, id: Id) -> usize {
        let c = self.context.checkpoint();
        self.context.lower(g, id);
        let n = self.context.added_since(c);
        self.context.rollback(c);
        n
    }

    /// `id` rebuilt through the canonical constructors from its children mapped by `f`.
    fn rebuild(
        &mut self,
        g: &mut Graph,
        id: Id,
        f: fn(&mut Simplifier, &mut Graph, Id) -> Id,
    ) -> Id {
        let node = g.node(id).clone();
        let mut map =
            |g: &mut Graph, ids: &[Id]| -> Vec<Id> { ids.iter().map(|&c| f(self, g, c)).collect() };
        match &node {
            Node::Num(_) | Node::Sym(_) => id,
            Node::Add(ts) => {
                let ts = map(g, ts);
                g.add(&ts)
            }
            Node::Mul(fs) => {
                let fs = map(g, fs);
                g.mul(&fs)
            }
            Node::Pow(be) => {
                let be = map(g, be);
                g.pow(be[0], be[1])
            }
            Node::Call(func, args) => {
                let args = map(g, args);
                g.call(*func, &args)
            }
        }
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
        let rebuilt = self.rebuild(g, id, Simplifier::simplify);
        let mut candidates = vec![rebuilt];
        if let Some(expanded) = expand_one_level(g, rebuilt) {
            candidates.push(expanded);
        }
        if !candidates.contains(&id) {
            candidates.push(id);
        }
        let mut best = rebuilt;
        if candidates.len() > 1 {
            let mut best_cost = usize::MAX;
            for c in candidates {
                let cost = self.cost(g, c);
                if cost < best_cost || (cost == best_cost && c == rebuilt) {
                    best = c;
                    best_cost = cost;
                }
            }
        }
        self.simplified.insert(id, best);
        self.simplified.insert(best, best);
        best
    }
}

impl Simplifier {
    /// Takes common factors out of the sums of `id`, bottom-up, where that lowers the cost
    /// (a final pass: factoring creates no cancellations, so it comes after simplification).
    pub fn factor(&mut self, g: &mut Graph, id: Id) -> Id {
        if let Some(&f) = self.factored.get(&id) {
            return f;
        }
        let rebuilt = self.rebuild(g, id, Simplifier::factor);
        let mut best = rebuilt;
        if let Node::Add(ts) = g.node(rebuilt).clone() {
            let f = factor_sum(g, ts.to_vec());
            if f != rebuilt && self.cost(g, f) < self.cost(g, rebuilt) {
                best = f;
            }
        }
        self.factored.insert(id, best);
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

/// Takes common factors out of a sum, greedily (the factor shared by most terms first, then
/// recursively inside and outside the group): `a x + a y + b = a (x + y) + b`. A square counts
/// as containing its base.
pub fn factor_sum(g: &mut Graph, terms: Vec<Id>) -> Id {
    factor_sum_within(g, terms, MAX_FACTOR_DEPTH)
}

/// Deepest nesting of common factors taken out (a guard: each level removes one factor from
/// each grouped term, so real sums stop long before).
const MAX_FACTOR_DEPTH: usize = 48;

fn factor_sum_within(g: &mut Graph, terms: Vec<Id>, depth: usize) -> Id {
    if depth == 0 {
        return g.add(&terms);
    }
    let mut counts: std::collections::BTreeMap<Id, usize> = std::collections::BTreeMap::new();
    let keys = |g: &Graph, t: Id| -> Vec<Id> {
        let mut ks = Vec::new();
        for f in g.factors(t) {
            if g.as_num(f).is_some() {
                continue;
            }
            ks.push(f);
            if let Node::Pow([b, e]) = g.node(f) {
                if g.as_num(*e).is_some_and(|k| k >= 2.0 && k.fract() == 0.0) {
                    ks.push(*b);
                }
            }
        }
        ks.sort();
        ks.dedup();
        ks
    };
    for &t in &terms {
        for k in keys(g, t) {
            *counts.entry(k).or_insert(0) += 1;
        }
    }
    let Some((&f, _)) = counts
        .iter()
        .filter(|(_, &n)| n >= 2)
        .max_by_key(|(&k, &n)| (n, std::cmp::Reverse(k)))
    else {
        return g.add(&terms);
    };
    let (with, without): (Vec<Id>, Vec<Id>) = terms.iter().partition(|&&t| keys(g, t).contains(&f));
    let inv = g.pown(f, -1.0);
    let quotients: Vec<Id> = with.iter().map(|&t| g.mul(&[t, inv])).collect();

    let inner = factor_sum_within(g, quotients, depth - 1);
    let grouped = g.mul(&[f, inner]);
    if without.is_empty() {
        return grouped;
    }
    let rest = factor_sum_within(g, without, depth - 1);
    g.add(&[grouped, rest])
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
