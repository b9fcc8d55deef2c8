//! Lowering of DAG nodes to a straight-line SSA program of binary operations, hash-consed again
//! so that common subexpressions across all outputs of a kernel are computed once.

use std::collections::{BTreeMap, HashMap};

mod rules;

use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, Node, Num, SymId};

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
    /// `x^e` for an exponent that is a whole number at run time, emitted as `powi(e as i32)`.
    PowiDyn(Value, Value),
    Call(Func, Value),
    Call2(Func, Value, Value),
}

/// A straight-line program and the DAG nodes it was lowered from.
#[derive(Clone, Default, Debug)]
pub struct Program {
    ops: Vec<Op>,
    memo: HashMap<Op, Value>,
    lowered: HashMap<Id, Value>,
    /// DAG nodes lowered since the program was created, in order (for [`Program::rollback`]).
    lowered_log: Vec<Id>,
    /// Smallest integer offset per (base, symbolic exponent), from [`Program::prepare`].
    power_groups: HashMap<(Id, Id), f64>,
}

/// A point to return to with [`Program::rollback`].
#[derive(Clone, Copy, Debug)]
pub struct Checkpoint {
    ops: usize,
    lowered: usize,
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

    /// The current state, to measure what lowering more would add and to undo it.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            ops: self.ops.len(),
            lowered: self.lowered_log.len(),
        }
    }

    /// Operations added since `c` (every one of them is needed by what was lowered since).
    pub fn added_since(&self, c: Checkpoint) -> usize {
        self.ops[c.ops..]
            .iter()
            .filter(|op| !matches!(op, Op::Input(_) | Op::Const(_)))
            .count()
    }

    /// Forgets everything lowered since `c`.
    pub fn rollback(&mut self, c: Checkpoint) {
        for op in self.ops.drain(c.ops..) {
            self.memo.remove(&op);
        }
        for id in self.lowered_log.drain(c.lowered..) {
            self.lowered.remove(&id);
        }
    }

    fn push(&mut self, op: Op) -> Value {
        // Commutative operations get their operands in a fixed order, so that `a * b` and
        // `b * a` are one value.
        let op = match op {
            Op::Add(a, b) if b < a => Op::Add(b, a),
            Op::Mul(a, b) if b < a => Op::Mul(b, a),
            other => other,
        };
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
                Op::Sqrt(_) | Op::Powf(..) | Op::PowiDyn(..) => c.pows += 1,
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
        Op::Add(a, b)
        | Op::Sub(a, b)
        | Op::Mul(a, b)
        | Op::Div(a, b)
        | Op::Powf(a, b)
        | Op::PowiDyn(a, b) => {
            vec![a, b]
        }
        Op::Call2(_, a, b) => vec![a, b],
        Op::Neg(a) | Op::Powi(a, _) | Op::Sqrt(a) | Op::Call(_, a) => vec![a],
    }
}
