//! Human-readable printing of expressions (`2*x + sin(u)^2`, jets as `r0'`).

use std::fmt;

use crate::expr::graph::Graph;
use crate::expr::node::{Id, Node};

/// An expression together with its graph, for printing.
pub struct Show<'a> {
    graph: &'a Graph,
    id: Id,
}

impl Graph {
    /// A printable view of `id`.
    pub fn show(&self, id: Id) -> Show<'_> {
        Show { graph: self, id }
    }

    /// `id` printed as text.
    pub fn to_text(&self, id: Id) -> String {
        self.show(id).to_string()
    }
}

/// Binding strength, for parentheses.
#[derive(Clone, Copy, PartialEq, PartialOrd)]
enum Prec {
    Sum,
    Product,
    Power,
    Atom,
}

/// A term with a negative coefficient, printed after a minus sign.
enum Negated<'a> {
    Num(f64),
    Product(f64, &'a [Id]),
}

impl Show<'_> {
    fn negated(&self, t: Id) -> Option<Negated<'_>> {
        match self.graph.node(t) {
            Node::Num(n) if n.get() < 0.0 => Some(Negated::Num(-n.get())),
            Node::Mul(fs) => match self.graph.as_num(fs[0]) {
                Some(c) if c < 0.0 => Some(Negated::Product(-c, &fs[1..])),
                _ => None,
            },
            _ => None,
        }
    }

    fn prec(&self, id: Id) -> Prec {
        match self.graph.node(id) {
            Node::Add(_) => Prec::Sum,
            Node::Mul(_) => Prec::Product,
            Node::Num(n) if n.get() < 0.0 => Prec::Sum,
            Node::Pow(_) => Prec::Power,
            _ => Prec::Atom,
        }
    }

    fn write(&self, f: &mut fmt::Formatter<'_>, id: Id, min: Prec) -> fmt::Result {
        if self.prec(id) < min {
            write!(f, "(")?;
            self.write(f, id, Prec::Sum)?;
            return write!(f, ")");
        }
        match self.graph.node(id) {
            Node::Num(n) => write!(f, "{}", n.get()),
            Node::Sym(s) => write!(f, "{}", self.graph.symbol(*s).name),
            Node::Add(ts) => {
                for (i, &t) in ts.iter().enumerate() {
                    let negated = self.negated(t);
                    match (i, negated.is_some()) {
                        (0, true) => write!(f, "-")?,
                        (0, false) => {}
                        (_, true) => write!(f, " - ")?,
                        (_, false) => write!(f, " + ")?,
                    }
                    match negated {
                        Some(Negated::Num(c)) => write!(f, "{c}")?,
                        Some(Negated::Product(c, rest)) => {
                            if c != 1.0 {
                                write!(f, "{c}*")?;
                            }
                            for (k, &r) in rest.iter().enumerate() {
                                if k > 0 {
                                    write!(f, "*")?;
                                }
                                self.write(f, r, Prec::Power)?;
                            }
                        }
                        None => self.write(f, t, Prec::Product)?,
                    }
                }
                Ok(())
            }
            Node::Mul(fs) => {
                for (i, &t) in fs.iter().enumerate() {
                    if i > 0 {
                        write!(f, "*")?;
                    }
                    if i == 0 && self.graph.as_num(t) == Some(-1.0) && fs.len() > 1 {
                        write!(f, "-")?;
                        self.write(f, fs[1], Prec::Power)?;
                        for &rest in &fs[2..] {
                            write!(f, "*")?;
                            self.write(f, rest, Prec::Power)?;
                        }
                        return Ok(());
                    }
                    self.write(f, t, Prec::Power)?;
                }
                Ok(())
            }
            Node::Pow([b, e]) => {
                self.write(f, *b, Prec::Atom)?;
                write!(f, "^")?;
                self.write(f, *e, Prec::Atom)
            }
            Node::Call(func, args) => {
                write!(f, "{}(", func.name())?;
                for (i, &a) in args.iter().enumerate() {
                    if i > 0 {
                        write!(f, ", ")?;
                    }
                    self.write(f, a, Prec::Sum)?;
                }
                write!(f, ")")
            }
        }
    }
}

impl fmt::Display for Show<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write(f, self.id, Prec::Sum)
    }
}
