//! Canonical constructors: sums and products flattened, constants folded, like terms and like
//! powers collected, `exp(a) exp(b) = exp(a + b)` and `c M sin^2 u + c M cos^2 u = c M`; in a
//! model's own formulas also `cos u cos w - sin u sin w = cos(u + w)` and its kin.

use std::collections::BTreeMap;

use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, Node};

/// The children of a sum (`product = false`) or product, nested ones of the same kind flattened.
fn flatten(g: &Graph, items: &[Id], product: bool) -> Vec<Id> {
    let mut flat = Vec::with_capacity(items.len());
    for &t in items {
        match (g.node(t), product) {
            (Node::Add(children), false) | (Node::Mul(children), true) => {
                flat.extend_from_slice(children)
            }
            _ => flat.push(t),
        }
    }
    flat
}

impl Graph {
    /// The sum of `terms` in canonical form.
    pub fn add(&mut self, terms: &[Id]) -> Id {
        let flat = flatten(self, terms, false);
        let mut constant = 0.0;
        let mut coefficients: BTreeMap<Id, f64> = BTreeMap::new();
        for t in flat {
            let (c, base) = self.split_coefficient(t);
            match base {
                None => constant += c,
                Some(b) => *coefficients.entry(b).or_insert(0.0) += c,
            }
        }
        if !constant.is_finite() || coefficients.values().any(|c| !c.is_finite()) {
            // Folding overflowed: keep the terms as they are, so that evaluation and the
            // emitted code meet the same infinity.
            return self.unfolded(false, flatten(self, terms, false));
        }
        while self.pythagoras(&mut coefficients, &mut constant) {}
        while self.angle_sums && self.angle_sum(&mut coefficients, &mut constant) {}
        if !constant.is_finite() || coefficients.values().any(|c| !c.is_finite()) {
            // The identity's sums can overflow too.
            return self.unfolded(false, flatten(self, terms, false));
        }
        let mut children = Vec::with_capacity(coefficients.len() + 1);
        for (base, c) in coefficients {
            if c != 0.0 {
                children.push(self.scaled(c, base));
            }
        }
        children.sort();
        if constant != 0.0 {
            children.insert(0, self.num(constant));
        }
        match children.len() {
            0 => self.num(0.0),
            1 => children[0],
            _ => self.intern(Node::Add(children.into_boxed_slice())),
        }
    }

    /// A sum (`product = false`) or product of `items` exactly as given (sorted): the
    /// representation of folds that would overflow.
    fn unfolded(&mut self, product: bool, mut items: Vec<Id>) -> Id {
        items.sort();
        match (items.len(), product) {
            (0, false) => self.num(0.0),
            (0, true) => self.num(1.0),
            (1, _) => items[0],
            (_, false) => self.intern(Node::Add(items.into_boxed_slice())),
            (_, true) => self.intern(Node::Mul(items.into_boxed_slice())),
        }
    }

    /// `c * base` for a base that carries no numeric coefficient of its own.
    fn scaled(&mut self, c: f64, base: Id) -> Id {
        if c == 1.0 {
            return base;
        }
        let cn = self.num(c);
        let mut factors = vec![cn];
        match self.node(base) {
            Node::Mul(fs) => factors.extend_from_slice(fs),
            _ => factors.push(base),
        }
        self.intern(Node::Mul(factors.into_boxed_slice()))
    }

    /// Splits a term into its numeric coefficient and the rest (`None` for a pure number).
    pub(crate) fn split_coefficient(&mut self, t: Id) -> (f64, Option<Id>) {
        match self.node(t) {
            Node::Num(n) => (n.get(), None),
            Node::Mul(fs) => match self.node(fs[0]) {
                Node::Num(n) => {
                    let c = n.get();
                    let rest: Vec<Id> = fs[1..].to_vec();
                    let base = if rest.len() == 1 {
                        rest[0]
                    } else {
                        self.intern(Node::Mul(rest.into_boxed_slice()))
                    };
                    (c, Some(base))
                }
                _ => (1.0, Some(t)),
            },
            _ => (1.0, Some(t)),
        }
    }

    /// Splits a factor into base and exponent (`x` is `x^1`).
    fn split_power(&mut self, f: Id) -> (Id, Id) {
        match self.node(f) {
            Node::Pow([b, e]) => (*b, *e),
            _ => (f, self.num(1.0)),
        }
    }

    /// The factors of a product (a single factor for anything else).
    pub(crate) fn factors(&self, t: Id) -> Vec<Id> {
        match self.node(t) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![t],
        }
    }

    /// One step of the Pythagorean identity over collected terms: finds `a M sin^2 u` and
    /// `b M cos^2 u` and rewrites them as `b M + (a - b) M sin^2 u`. Returns whether it fired.
    fn pythagoras(&mut self, terms: &mut BTreeMap<Id, f64>, constant: &mut f64) -> bool {
        let candidates = nonzero(terms);
        for (base, a) in candidates {
            for f in self.factors(base) {
                let Node::Pow([trig, e]) = *self.node(f) else {
                    continue;
                };
                let Node::Call(Func::Sin, ref args) = *self.node(trig) else {
                    continue;
                };
                let u = args[0];
                match self.as_num(e) {
                    Some(k) if k >= 2.0 && k.fract() == 0.0 => {}
                    _ => continue,
                }
                let minus_two = self.num(-2.0);
                let sin_m2 = self.pow(trig, minus_two);
                let m = self.mul(&[base, sin_m2]);
                let cos_u = self.call1(Func::Cos, u);
                let two = self.num(2.0);
                let cos2 = self.pow(cos_u, two);
                let partner = self.mul(&[m, cos2]);
                let Some(&b) = terms.get(&partner) else {
                    continue;
                };
                if b == 0.0 || partner == base {
                    continue;
                }
                terms.remove(&partner);
                *terms.get_mut(&base).expect("base is a term") = a - b;
                let (c, rest) = self.split_coefficient(m);
                match rest {
                    None => *constant += b * c,
                    Some(r) => *terms.entry(r).or_insert(0.0) += b * c,
                }
                return true;
            }
        }
        false
    }

    /// One step of the angle-addition identities over collected terms: `a M cos u cos w` with
    /// `-a M sin u sin w` is `a M cos(u + w)` (with `+a`, `a M cos(u - w)`), and `a M sin u cos w`
    /// with `a M cos u sin w` is `a M sin(u + w)` (with `-a`, `a M sin(u - w)`), for sines and
    /// cosines that are plain factors (not powers) of distinct arguments. So a rotation written
    /// out, `cos(Theta) cos(theta) - sin(Theta) sin(theta)`, is the same node as
    /// `cos(theta + Theta)`. Returns whether it fired.
    fn angle_sum(&mut self, terms: &mut BTreeMap<Id, f64>, constant: &mut f64) -> bool {
        let candidates = nonzero(terms);
        for (base, a) in candidates {
            let factors = self.factors(base);
            let trig = |g: &Graph, f: Id| match *g.node(f) {
                Node::Call(func @ (Func::Sin | Func::Cos), ref args) => Some((func, args[0])),
                _ => None,
            };
            for i in 0..factors.len() {
                for j in 0..factors.len() {
                    if i == j {
                        continue;
                    }
                    let (Some((fi, u)), Some((fj, w))) =
                        (trig(self, factors[i]), trig(self, factors[j]))
                    else {
                        continue;
                    };
                    // cos u cos w (each pair once) or sin u cos w.
                    let cosines = fi == Func::Cos && fj == Func::Cos && i < j;
                    let mixed = fi == Func::Sin && fj == Func::Cos;
                    if u == w || !(cosines || mixed) {
                        continue;
                    }
                    // The partner's factors, found without adding a node (node ids order
                    // canonical forms, so probing must not shift them).
                    let call = |g: &Graph, func: Func, x: Id| {
                        g.existing(&Node::Call(func, vec![x].into_boxed_slice()))
                    };
                    let (pu, pw) = if cosines {
                        (call(self, Func::Sin, u), call(self, Func::Sin, w))
                    } else {
                        (call(self, Func::Cos, u), call(self, Func::Sin, w))
                    };
                    let (Some(pu), Some(pw)) = (pu, pw) else {
                        continue;
                    };
                    if factors.contains(&pu) || factors.contains(&pw) {
                        continue; // the partner would hold a power: not this pattern
                    }
                    let mut swapped = factors.clone();
                    swapped[i] = pu;
                    swapped[j] = pw;
                    swapped.sort();
                    let Some(partner) = self.existing(&Node::Mul(swapped.into_boxed_slice()))
                    else {
                        continue;
                    };
                    let Some(&b) = terms.get(&partner) else {
                        continue;
                    };
                    if partner == base || (b != a && b != -a) {
                        continue;
                    }
                    let rest: Vec<Id> = factors
                        .iter()
                        .enumerate()
                        .filter(|&(k, _)| k != i && k != j)
                        .map(|(_, &f)| f)
                        .collect();
                    let m = self.mul(&rest);
                    // cos: -a pairs to u + w, +a to u - w; sin: +a to u + w, -a to u - w.
                    let plus = if cosines { b == -a } else { b == a };
                    let arg = if plus {
                        self.add(&[u, w])
                    } else {
                        self.sub(u, w)
                    };
                    let f = self.call1(if cosines { Func::Cos } else { Func::Sin }, arg);
                    let term = self.mul(&[m, f]);
                    terms.remove(&partner);
                    terms.remove(&base);
                    // (u + w can fold to a number, and its cosine with it.)
                    match self.split_coefficient(term) {
                        (c, None) => *constant += a * c,
                        (c, Some(rest)) => *terms.entry(rest).or_insert(0.0) += a * c,
                    }
                    return true;
                }
            }
        }
        false
    }

    /// The product of `factors` in canonical form.
    pub fn mul(&mut self, factors: &[Id]) -> Id {
        let mut pending: Vec<Id> = factors.to_vec();
        loop {
            let mut coefficient = 1.0;
            let mut exponents: BTreeMap<Id, Vec<Id>> = BTreeMap::new();
            let mut exp_args: Vec<Id> = Vec::new();
            let mut stack = pending;
            while let Some(f) = stack.pop() {
                match self.node(f) {
                    Node::Mul(fs) => stack.extend_from_slice(fs),
                    Node::Num(n) => coefficient *= n.get(),
                    Node::Call(Func::Exp, args) => exp_args.push(args[0]),
                    _ => {
                        let (b, e) = self.split_power(f);
                        exponents.entry(b).or_default().push(e);
                    }
                }
            }
            if !coefficient.is_finite() {
                return self.unfolded(true, flatten(self, factors, true));
            }
            if coefficient == 0.0 {
                return self.num(0.0);
            }
            let mut out: Vec<Id> = Vec::new();
            let mut again = false;
            for (b, es) in exponents {
                let e = self.add(&es);
                let p = self.pow(b, e);
                if matches!(self.node(p), Node::Mul(_) | Node::Num(_)) {
                    again = true;
                }
                out.push(p);
            }
            if !exp_args.is_empty() {
                let e = self.add(&exp_args);
                let p = self.call1(Func::Exp, e);
                if matches!(self.node(p), Node::Num(_)) {
                    again = true;
                }
                out.push(p);
            }
            if again {
                out.push(self.num(coefficient));
                pending = out;
                continue;
            }
            out.retain(|&f| self.as_num(f) != Some(1.0));
            out.sort();
            if coefficient != 1.0 {
                // A number times one sum is spread over its terms, as in `-(m - 1) = 1 - m`,
                // so that exponents and quotients cancel.
                if let [single] = out[..] {
                    if let Node::Add(terms) = self.node(single).clone() {
                        let c = self.num(coefficient);
                        let spread: Vec<Id> = terms.iter().map(|&t| self.mul(&[c, t])).collect();
                        return self.add(&spread);
                    }
                }
                let c = self.num(coefficient);
                if out.is_empty() {
                    return c;
                }
                out.insert(0, c);
            }
            return match out.len() {
                0 => self.num(1.0),
                1 => out[0],
                _ => self.intern(Node::Mul(out.into_boxed_slice())),
            };
        }
    }

    /// `base^exponent` in canonical form.
    pub fn pow(&mut self, base: Id, exponent: Id) -> Id {
        let e = self.as_num(exponent);
        if e == Some(0.0) {
            return self.num(1.0);
        }
        if e == Some(1.0) {
            return base;
        }
        let integer = e.filter(|k| k.fract() == 0.0);
        match self.node(base).clone() {
            Node::Num(b) => {
                let b = b.get();
                if b == 1.0 {
                    return base;
                }
                if let Some(k) = e {
                    if b > 0.0 || (integer.is_some() && b != 0.0) || (b == 0.0 && k > 0.0) {
                        if let Some(r) = self.try_num(b.powf(k)) {
                            return r;
                        }
                    }
                }
            }
            Node::Pow([inner, e2]) if integer.is_some() => {
                let product = self.mul(&[e2, exponent]);
                return self.pow(inner, product);
            }
            Node::Mul(fs) if integer.is_some() => {
                let powered: Vec<Id> = fs.iter().map(|&f| self.pow(f, exponent)).collect();
                return self.mul(&powered);
            }
            Node::Call(Func::Exp, args) => {
                let product = self.mul(&[args[0], exponent]);
                return self.call1(Func::Exp, product);
            }
            _ => {}
        }
        self.intern(Node::Pow([base, exponent]))
    }

    /// A call of an elementary function, folded when every argument is a number.
    pub fn call(&mut self, func: Func, args: &[Id]) -> Id {
        assert_eq!(args.len(), func.arity(), "wrong arity for {}", func.name());
        let values: Option<Vec<f64>> = args.iter().map(|&a| self.as_num(a)).collect();
        if let Some(values) = values {
            if let Some(r) = self.try_num(func.apply(&values)) {
                return r;
            }
        }
        match (func, self.node(args[0]).clone()) {
            (Func::Exp, Node::Call(Func::Ln, inner)) => return inner[0],
            (Func::Ln, Node::Call(Func::Exp, inner)) => return inner[0],
            _ => {}
        }
        self.intern(Node::Call(func, args.to_vec().into_boxed_slice()))
    }
}

/// The terms with a coefficient other than 0, in id order (a copy: the identities rewrite
/// `terms` while they walk these).
fn nonzero(terms: &BTreeMap<Id, f64>) -> Vec<(Id, f64)> {
    terms
        .iter()
        .filter(|(_, &c)| c != 0.0)
        .map(|(&b, &c)| (b, c))
        .collect()
}
