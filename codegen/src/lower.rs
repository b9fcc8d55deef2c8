//! Lowering of DAG nodes to a straight-line SSA program of binary operations, hash-consed again
//! so that common subexpressions across all outputs of a kernel are computed once.

use std::collections::{BTreeMap, HashMap};

use crate::graph::Graph;
use crate::node::{Func, Id, Node, Num, SymId};

/// A value of the SSA program.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Value(pub(crate) u32);

/// One SSA operation.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Op {
    Input(SymId),
    Const(Num),
    Add(Value, Value),
    Sub(Value, Value),
    Mul(Value, Value),
    Div(Value, Value),
    Neg(Value),
    /// An integer power `x^n`, n >= 2, emitted as repeated multiplication.
    Powi(Value, u32),
    Sqrt(Value),
    Powf(Value, Value),
    Call(Func, Value),
    Call2(Func, Value, Value),
}

/// A straight-line program and the DAG nodes it was lowered from.
#[derive(Default, Debug)]
pub struct Program {
    ops: Vec<Op>,
    memo: HashMap<Op, Value>,
    lowered: HashMap<Id, Value>,
}

/// Operation counts of a program, counted as `sympy.count_ops` counts them: each binary
/// arithmetic operation, negation, power and function call is one.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub adds: usize,
    pub muls: usize,
    pub divs: usize,
    pub negs: usize,
    /// Powers (integer powers, square roots, general powers), one each.
    pub pows: usize,
    /// Function calls by name.
    pub calls: BTreeMap<&'static str, usize>,
    /// Multiplications the emitted code spends on integer powers (not in `total`).
    pub power_muls: usize,
}

impl OpCount {
    /// All operations, sympy style.
    pub fn total(&self) -> usize {
        self.adds
            + self.muls
            + self.divs
            + self.negs
            + self.pows
            + self.calls.values().sum::<usize>()
    }
}

impl std::fmt::Display for OpCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ops: {} add, {} mul, {} div, {} neg, {} pow",
            self.total(),
            self.adds,
            self.muls,
            self.divs,
            self.negs,
            self.pows
        )?;
        for (name, n) in &self.calls {
            write!(f, ", {n} {name}")?;
        }
        Ok(())
    }
}

impl Program {
    /// An empty program.
    pub fn new() -> Program {
        Program::default()
    }

    /// The operations, in order (operands before uses).
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// One operation.
    pub fn op(&self, v: Value) -> Op {
        self.ops[v.0 as usize]
    }

    fn push(&mut self, op: Op) -> Value {
        if let Some(&v) = self.memo.get(&op) {
            return v;
        }
        let v = Value(u32::try_from(self.ops.len()).expect("more than 2^32 operations"));
        self.ops.push(op);
        self.memo.insert(op, v);
        v
    }

    fn constant(&mut self, c: f64) -> Value {
        let n = Num::new(c).expect("finite constant");
        self.push(Op::Const(n))
    }

    /// The SSA value of a DAG node.
    pub fn lower(&mut self, g: &Graph, id: Id) -> Value {
        if let Some(&v) = self.lowered.get(&id) {
            return v;
        }
        let v = match g.node(id) {
            Node::Num(n) => {
                let c = n.get();
                if c < 0.0 {
                    let m = self.constant(-c);
                    self.push(Op::Neg(m))
                } else {
                    self.push(Op::Const(*n))
                }
            }
            Node::Sym(s) => match g.definition(*s) {
                Some(value) => self.lower(g, value),
                None => self.push(Op::Input(*s)),
            },
            Node::Add(ts) => {
                let ts = ts.to_vec();
                self.lower_sum(g, &ts)
            }
            Node::Mul(_) => {
                let (negative, v) = self.lower_term(g, id);
                if negative {
                    self.push(Op::Neg(v))
                } else {
                    v
                }
            }
            Node::Pow([b, e]) => match g.as_num(*e) {
                Some(k) if k < 0.0 => {
                    let one = self.constant(1.0);
                    let d = self.lower_power(g, *b, -k);
                    self.push(Op::Div(one, d))
                }
                Some(k) => self.lower_power(g, *b, k),
                None => {
                    let (b, e) = (self.lower(g, *b), self.lower(g, *e));
                    self.push(Op::Powf(b, e))
                }
            },
            Node::Call(f, args) => {
                let a = self.lower(g, args[0]);
                if args.len() == 2 {
                    let b = self.lower(g, args[1]);
                    self.push(Op::Call2(*f, a, b))
                } else {
                    self.push(Op::Call(*f, a))
                }
            }
        };
        self.lowered.insert(id, v);
        v
    }

    /// A sum: positive terms added first, negative ones subtracted.
    fn lower_sum(&mut self, g: &Graph, terms: &[Id]) -> Value {
        let signed: Vec<(bool, Value)> = terms.iter().map(|&t| self.lower_term(g, t)).collect();
        let mut positives = signed.iter().filter(|(n, _)| !n).map(|&(_, v)| v);
        let negatives = signed.iter().filter(|(n, _)| *n).map(|&(_, v)| v);
        let mut acc = positives.next();
        for v in positives {
            acc = Some(self.push(Op::Add(acc.expect("set"), v)));
        }
        for v in negatives {
            acc = Some(match acc {
                None => self.push(Op::Neg(v)),
                Some(a) => self.push(Op::Sub(a, v)),
            });
        }
        acc.expect("a sum has terms")
    }

    /// A term as a sign and a magnitude (the coefficient's absolute value folded in).
    fn lower_term(&mut self, g: &Graph, id: Id) -> (bool, Value) {
        match g.node(id) {
            Node::Num(n) => {
                let c = n.get();
                (c < 0.0, self.constant(c.abs()))
            }
            Node::Mul(fs) => {
                let fs = fs.to_vec();
                let (c, rest) = match g.as_num(fs[0]) {
                    Some(c) => (c, &fs[1..]),
                    None => (1.0, &fs[..]),
                };
                (c < 0.0, self.lower_product(g, rest, c.abs()))
            }
            _ => (false, self.lower(g, id)),
        }
    }

    /// `coefficient * factors` as `num / den`, the coefficient leading the numerator.
    fn lower_product(&mut self, g: &Graph, factors: &[Id], coefficient: f64) -> Value {
        let mut num: Option<Value> = (coefficient != 1.0).then(|| self.constant(coefficient));
        let mut den: Option<Value> = None;
        for &f in factors {
            let (slot, v) = match g.node(f) {
                Node::Pow([b, e]) if g.as_num(*e).is_some_and(|k| k < 0.0) => {
                    let k = -g.as_num(*e).expect("checked");
                    (&mut den, self.lower_power(g, *b, k))
                }
                _ => (&mut num, self.lower(g, f)),
            };
            *slot = Some(match *slot {
                None => v,
                Some(acc) => self.push(Op::Mul(acc, v)),
            });
        }
        match (num, den) {
            (Some(n), None) => n,
            (n, Some(d)) => {
                let n = n.unwrap_or_else(|| self.constant(1.0));
                self.push(Op::Div(n, d))
            }
            (None, None) => self.constant(1.0),
        }
    }

    /// `b^k` for a positive numeric exponent.
    fn lower_power(&mut self, g: &Graph, b: Id, k: f64) -> Value {
        let base = self.lower(g, b);
        let whole = k.trunc();
        let frac = k - whole;
        let int_part = |p: &mut Program, n: f64| match n as u32 {
            0 => None,
            1 => Some(base),
            n => Some(p.push(Op::Powi(base, n))),
        };
        if frac == 0.0 && whole <= 64.0 {
            return int_part(self, whole).expect("k > 0");
        }
        if frac == 0.5 && whole <= 64.0 {
            let root = self.push(Op::Sqrt(base));
            return match int_part(self, whole) {
                None => root,
                Some(p) => self.push(Op::Mul(p, root)),
            };
        }
        let e = self.constant(k);
        self.push(Op::Powf(base, e))
    }

    /// The values reachable from `roots`, in program order.
    pub fn live(&self, roots: &[Value]) -> Vec<Value> {
        let mut seen = vec![false; self.ops.len()];
        let mut stack = roots.to_vec();
        while let Some(v) = stack.pop() {
            if std::mem::replace(&mut seen[v.0 as usize], true) {
                continue;
            }
            stack.extend(operands(self.op(v)));
        }
        (0..self.ops.len() as u32)
            .map(Value)
            .filter(|v| seen[v.0 as usize])
            .collect()
    }

    /// Operation counts of everything reachable from `roots`.
    pub fn count(&self, roots: &[Value]) -> OpCount {
        let mut c = OpCount::default();
        for v in self.live(roots) {
            match self.op(v) {
                Op::Input(_) | Op::Const(_) => {}
                Op::Add(..) | Op::Sub(..) => c.adds += 1,
                Op::Mul(..) => c.muls += 1,
                Op::Div(..) => c.divs += 1,
                Op::Neg(_) => c.negs += 1,
                Op::Powi(_, n) => {
                    c.pows += 1;
                    c.power_muls += powi_muls(n);
                }
                Op::Sqrt(_) | Op::Powf(..) => c.pows += 1,
                Op::Call(f, _) | Op::Call2(f, ..) => *c.calls.entry(f.name()).or_insert(0) += 1,
            }
        }
        c
    }
}

/// Multiplications spent on `x^n` by the emitter (2 and 3 by repeated products, 4 by squaring
/// twice, higher powers by `powi`, counted as zero here).
pub fn powi_muls(n: u32) -> usize {
    match n {
        2 => 1,
        3 | 4 => 2,
        _ => 0,
    }
}

/// The operands of an operation.
pub fn operands(op: Op) -> Vec<Value> {
    match op {
        Op::Input(_) | Op::Const(_) => vec![],
        Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) | Op::Powf(a, b) => {
            vec![a, b]
        }
        Op::Call2(_, a, b) => vec![a, b],
        Op::Neg(a) | Op::Powi(a, _) | Op::Sqrt(a) | Op::Call(_, a) => vec![a],
    }
}
