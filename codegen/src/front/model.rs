//! A parsed model: the graph, the frame and the named bindings of a model file.

use crate::expr::frame::{Frame, Vector};
use crate::expr::graph::Graph;
use crate::expr::node::{Id, SymId};

/// The value of a name in a model: a scalar expression or a vector in the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Scalar(Id),
    Vector(Vector),
}

/// What a `let` introduced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingKind {
    /// `variable()`, `parameter()`, `function(..)`, `integral(..)`, `frame(..)`, `fixed(..)`,
    /// `with_derivative(..)`.
    Declaration,
    /// Any other `let NAME = EXPR;`.
    Definition,
}

/// One name of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub name: String,
    pub value: Value,
    pub kind: BindingKind,
    /// 1-based line of the `let`.
    pub line: usize,
}

/// A model file after parsing.
#[derive(Clone, Debug)]
pub struct Model {
    pub graph: Graph,
    pub frame: Option<Frame>,
    pub(crate) bindings: Vec<Binding>,
}

impl Model {
    /// Every name, in file order.
    pub fn bindings(&self) -> &[Binding] {
        &self.bindings
    }

    /// The binding of `name`.
    pub fn get(&self, name: &str) -> Option<&Binding> {
        self.bindings.iter().find(|b| b.name == name)
    }

    /// The scalar bound to `name`.
    pub fn scalar(&self, name: &str) -> Option<Id> {
        match self.get(name)?.value {
            Value::Scalar(id) => Some(id),
            Value::Vector(_) => None,
        }
    }

    /// The vector bound to `name`.
    pub fn vector(&self, name: &str) -> Option<Vector> {
        match self.get(name)?.value {
            Value::Vector(v) => Some(v),
            Value::Scalar(_) => None,
        }
    }

    /// The independent variable bound to `name`.
    pub fn variable(&self, name: &str) -> Option<SymId> {
        let id = self.scalar(name)?;
        let sym = self.graph.as_sym(id)?;
        matches!(
            self.graph.symbol(sym).kind,
            crate::expr::symbol::SymbolKind::Variable
        )
        .then_some(sym)
    }

    /// The independent variables, in declaration order.
    pub fn variables(&self) -> Vec<SymId> {
        self.bindings
            .iter()
            .filter(|b| b.kind == BindingKind::Declaration)
            .filter_map(|b| self.variable(&b.name))
            .collect()
    }
}
