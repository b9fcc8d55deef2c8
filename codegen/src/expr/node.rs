//! The node types of the expression DAG: typed ids, numbers, symbols and elementary functions.

use std::fmt;

/// Index of a node in a [`crate::expr::graph::Graph`]. Children always have smaller ids than their parents.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Id(pub(crate) u32);

impl Id {
    /// The position of the node in the arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for Id {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "n{}", self.0)
    }
}

/// Index of a symbol (variable, parameter, jet entry or integral) in a [`crate::expr::graph::Graph`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct SymId(pub(crate) u32);

impl SymId {
    /// The position of the symbol in the graph's symbol table.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A finite `f64` stored by its bits so that nodes can be hashed; `-0.0` is stored as `0.0`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Num(u64);

impl Num {
    /// Wraps a finite value; returns `None` for NaN and infinities.
    pub fn new(value: f64) -> Option<Num> {
        if !value.is_finite() {
            return None;
        }
        let value = if value == 0.0 { 0.0 } else { value };
        Some(Num(value.to_bits()))
    }

    /// The wrapped value.
    pub fn get(self) -> f64 {
        f64::from_bits(self.0)
    }
}

/// Elementary functions the DAG knows how to differentiate, evaluate and emit.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Abs,
    /// The sign function (derivative of `abs`), as `f64::signum`.
    Sign,
    /// Two-argument arctangent `atan2(y, x)`.
    Atan2,
}

impl Func {
    /// Every function, in a fixed order (used for reports).
    pub const ALL: [Func; 14] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Exp,
        Func::Ln,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sinh,
        Func::Cosh,
        Func::Tanh,
        Func::Abs,
        Func::Sign,
        Func::Atan2,
    ];

    /// The name used in the model language and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Abs => "abs",
            Func::Sign => "signum",
            Func::Atan2 => "atan2",
        }
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 => 2,
            _ => 1,
        }
    }

    /// Looks a function up by its model-language name.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Evaluates the function in `f64`.
    pub fn apply(self, args: &[f64]) -> f64 {
        let a = args[0];
        match self {
            Func::Sin => a.sin(),
            Func::Cos => a.cos(),
            Func::Tan => a.tan(),
            Func::Exp => a.exp(),
            Func::Ln => a.ln(),
            Func::Asin => a.asin(),
            Func::Acos => a.acos(),
            Func::Atan => a.atan(),
            Func::Sinh => a.sinh(),
            Func::Cosh => a.cosh(),
            Func::Tanh => a.tanh(),
            Func::Abs => a.abs(),
            Func::Sign => a.signum(),
            Func::Atan2 => a.atan2(args[1]),
        }
    }
}

/// One node of the DAG. Sums and products are kept in canonical form by [`crate::expr::graph::Graph`]:
/// flattened, a numeric constant (if any) first, the other children ordered by id.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    Num(Num),
    Sym(SymId),
    Add(Box<[Id]>),
    Mul(Box<[Id]>),
    /// `[base, exponent]`.
    Pow([Id; 2]),
    Call(Func, Box<[Id]>),
}

impl Node {
    /// The children of the node, in order.
    pub fn children(&self) -> &[Id] {
        match self {
            Node::Num(_) | Node::Sym(_) => &[],
            Node::Add(c) | Node::Mul(c) | Node::Call(_, c) => c,
            Node::Pow(be) => be,
        }
    }
}
