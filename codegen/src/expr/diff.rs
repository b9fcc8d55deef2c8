//! Partial derivatives, memoised per (expression, variable): chain rule through declared
//! functions (jets) and declared derivative rules (integrals).

use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, Node, SymId};
use crate::expr::symbol::SymbolKind;

impl Graph {
    /// The partial derivative of `expr` with respect to the variable `var`.
    pub fn diff(&mut self, expr: Id, var: SymId) -> Id {
        if let Some(&d) = self.derivatives.get(&(expr, var)) {
            return d;
        }
        let d = self.diff_uncached(expr, var);
        self.derivatives.insert((expr, var), d);
        d
    }

    fn diff_uncached(&mut self, expr: Id, var: SymId) -> Id {
        match self.node(expr).clone() {
            Node::Num(_) => self.num(0.0),
            Node::Sym(sym) => self.diff_symbol(sym, var),
            Node::Add(terms) => {
                let ds: Vec<Id> = terms.iter().map(|&t| self.diff(t, var)).collect();
                self.add(&ds)
            }
            Node::Mul(factors) => {
                let mut terms = Vec::with_capacity(factors.len());
                for (i, &f) in factors.iter().enumerate() {
                    let df = self.diff(f, var);
                    if self.as_num(df) == Some(0.0) {
                        continue;
                    }
                    let mut product: Vec<Id> = factors.to_vec();
                    product[i] = df;
                    terms.push(self.mul(&product));
                }
                self.add(&terms)
            }
            Node::Pow([base, exponent]) => {
                let db = self.diff(base, var);
                let de = self.diff(exponent, var);
                if let Some(k) = self.as_num(exponent) {
                    let k1 = self.num(k - 1.0);
                    let p = self.pow(base, k1);
                    let kn = self.num(k);
                    return self.mul(&[kn, p, db]);
                }
                if self.as_num(de) == Some(0.0) {
                    // e b^(e - 1) b': unlike the general rule, finite where b = 0.
                    let m1 = self.num(-1.0);
                    let e1 = self.add(&[exponent, m1]);
                    let p = self.pow(base, e1);
                    return self.mul(&[exponent, p, db]);
                }
                // d(b^e) = b^e (e' ln b + e b' / b)
                let ln_b = self.call1(Func::Ln, base);
                let t1 = self.mul(&[de, ln_b]);
                let inv_b = self.pown(base, -1.0);
                let t2 = self.mul(&[exponent, db, inv_b]);
                let inner = self.add(&[t1, t2]);
                self.mul(&[expr, inner])
            }
            Node::Call(func, args) => self.diff_call(func, &args, var),
        }
    }

    fn diff_symbol(&mut self, sym: SymId, var: SymId) -> Id {
        if sym == var {
            return self.num(1.0);
        }
        match self.symbol(sym).kind.clone() {
            SymbolKind::Variable | SymbolKind::Parameter | SymbolKind::IntegerParameter => {
                self.num(0.0)
            }
            SymbolKind::Jet {
                function,
                of,
                order,
            } => {
                if of != var {
                    return self.num(0.0);
                }
                let next = self.jet(&function, of, order + 1);
                self.sym(next)
            }
            SymbolKind::Integral { of, derivative }
            | SymbolKind::Defined { of, derivative, .. } => {
                if of == var {
                    derivative
                } else {
                    self.num(0.0)
                }
            }
        }
    }

    fn diff_call(&mut self, func: Func, args: &[Id], var: SymId) -> Id {
        let a = args[0];
        let da = self.diff(a, var);
        if func == Func::Atan2 {
            // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
            let x = args[1];
            let dx = self.diff(x, var);
            let t1 = self.mul(&[x, da]);
            let t2 = self.mul(&[a, dx]);
            let num = self.sub(t1, t2);
            let x2 = self.pown(x, 2.0);
            let y2 = self.pown(a, 2.0);
            let den = self.add(&[x2, y2]);
            return self.div(num, den);
        }
        if self.as_num(da) == Some(0.0) {
            return da;
        }
        let outer = match func {
            Func::Sin => self.call1(Func::Cos, a),
            Func::Cos => {
                let s = self.call1(Func::Sin, a);
                self.neg(s)
            }
            Func::Tan => {
                let c = self.call1(Func::Cos, a);
                self.pown(c, -2.0)
            }
            Func::Exp => self.call1(Func::Exp, a),
            Func::Ln => self.pown(a, -1.0),
            Func::Asin | Func::Acos => {
                let a2 = self.pown(a, 2.0);
                let one = self.num(1.0);
                let m = self.sub(one, a2);
                let r = self.pown(m, -0.5);
                if func == Func::Asin {
                    r
                } else {
                    self.neg(r)
                }
            }
            Func::Atan => {
                let a2 = self.pown(a, 2.0);
                let one = self.num(1.0);
                let d = self.add(&[one, a2]);
                self.pown(d, -1.0)
            }
            Func::Sinh => self.call1(Func::Cosh, a),
            Func::Cosh => self.call1(Func::Sinh, a),
            Func::Tanh => {
                let c = self.call1(Func::Cosh, a);
                self.pown(c, -2.0)
            }
            Func::Abs => self.call1(Func::Sign, a),
            Func::Sign => return self.num(0.0),
            Func::Atan2 => unreachable!("handled above"),
        };
        self.mul(&[outer, da])
    }
}
