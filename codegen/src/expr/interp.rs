//! The reference interpreter: evaluates DAG nodes in `f64`, the oracle that finite differences
//! and the emitted code are tested against.

use crate::expr::graph::Graph;
use crate::expr::node::{Id, Node, SymId};

/// Values for the symbols of a graph, indexed by [`SymId::index`]; unset symbols are NaN.
#[derive(Clone, Debug, PartialEq)]
pub struct Env {
    values: Vec<f64>,
}

impl Env {
    /// An environment in which every symbol of `graph` is unset (NaN).
    pub fn new(graph: &Graph) -> Env {
        Env {
            values: vec![f64::NAN; graph.symbols().len()],
        }
    }

    /// Sets one symbol.
    pub fn set(&mut self, sym: SymId, value: f64) -> &mut Env {
        if sym.index() >= self.values.len() {
            self.values.resize(sym.index() + 1, f64::NAN);
        }
        self.values[sym.index()] = value;
        self
    }

    /// The value of one symbol (NaN when unset).
    pub fn get(&self, sym: SymId) -> f64 {
        self.values.get(sym.index()).copied().unwrap_or(f64::NAN)
    }
}

impl Graph {
    /// Evaluates every expression of `roots` in `env`.
    pub fn eval_many(&self, roots: &[Id], env: &Env) -> Vec<f64> {
        let order = self.reachable(roots);
        let mut values = vec![f64::NAN; self.len()];
        for id in order {
            values[id.index()] = self.eval_node(self.node(id), &values, env);
        }
        roots.iter().map(|r| values[r.index()]).collect()
    }

    /// Evaluates one expression in `env`.
    pub fn eval(&self, root: Id, env: &Env) -> f64 {
        self.eval_many(&[root], env)[0]
    }

    fn eval_node(&self, node: &Node, values: &[f64], env: &Env) -> f64 {
        let v = |id: &Id| values[id.index()];
        match node {
            Node::Num(n) => n.get(),
            Node::Sym(s) => match self.definition(*s) {
                Some(value) => values[value.index()],
                None => env.get(*s),
            },
            Node::Add(ts) => ts.iter().map(v).sum(),
            Node::Mul(fs) => fs.iter().map(v).product(),
            Node::Pow([b, e]) => {
                let (b, e) = (v(b), v(e));
                if e.fract() == 0.0 && e.abs() < 1024.0 {
                    b.powi(e as i32)
                } else {
                    b.powf(e)
                }
            }
            Node::Call(f, args) => {
                let a: Vec<f64> = args.iter().map(v).collect();
                f.apply(&a)
            }
        }
    }
}
