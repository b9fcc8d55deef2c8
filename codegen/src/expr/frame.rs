//! 3-vectors over one moving orthonormal right-handed frame {e1, e2, e3} whose derivative in a
//! variable is declared (`e_i' = sum_j rates[i][j] e_j`, e.g. the Frenet rules).

use crate::expr::graph::Graph;
use crate::expr::node::{Id, SymId};

/// A moving orthonormal right-handed frame (e1 x e2 = e3).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Names of the basis vectors, such as `["T", "N", "B"]`.
    pub names: [String; 3],
    /// The variable the frame moves with.
    pub var: SymId,
    /// `rates[i][j]` is the e_j component of d e_i / d var.
    pub rates: [[Id; 3]; 3],
}

/// A vector by its components in the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Vector {
    pub c: [Id; 3],
}

impl Vector {
    /// A vector with the given components.
    pub fn new(c: [Id; 3]) -> Vector {
        Vector { c }
    }
}

impl Frame {
    /// Checks that the declared rates are antisymmetric, as an orthonormal frame requires; returns
    /// the first offending pair `(i, j)` if `rates[i][j] + rates[j][i]` does not simplify to zero.
    pub fn antisymmetry_violation(&self, g: &mut Graph) -> Option<(usize, usize)> {
        for i in 0..3 {
            for j in i..3 {
                let s = g.add(&[self.rates[i][j], self.rates[j][i]]);
                if g.as_num(s) != Some(0.0) {
                    return Some((i, j));
                }
            }
        }
        None
    }

    /// The e_j component of d/d(var) of a vector whose components are `c` *without* the
    /// derivative of the components: `sum_i c_i rates[i][j]`, zero when `var` is not the frame's.
    pub fn rotation(&self, g: &mut Graph, c: [Id; 3], var: SymId) -> [Id; 3] {
        std::array::from_fn(|j| {
            if var != self.var {
                return g.num(0.0);
            }
            let terms: Vec<Id> = (0..3).map(|i| g.mul(&[c[i], self.rates[i][j]])).collect();
            g.add(&terms)
        })
    }

    /// Basis vector `i` (0, 1 or 2).
    pub fn basis(&self, g: &mut Graph, i: usize) -> Vector {
        let zero = g.num(0.0);
        let one = g.num(1.0);
        let mut c = [zero; 3];
        c[i] = one;
        Vector::new(c)
    }
}

impl Graph {
    /// `a + b`.
    pub fn vadd(&mut self, a: Vector, b: Vector) -> Vector {
        Vector::new(std::array::from_fn(|i| self.add(&[a.c[i], b.c[i]])))
    }

    /// `a - b`.
    pub fn vsub(&mut self, a: Vector, b: Vector) -> Vector {
        Vector::new(std::array::from_fn(|i| self.sub(a.c[i], b.c[i])))
    }

    /// `k a` for a scalar `k`.
    pub fn vscale(&mut self, k: Id, a: Vector) -> Vector {
        Vector::new(std::array::from_fn(|i| self.mul(&[k, a.c[i]])))
    }

    /// The dot product in an orthonormal frame.
    pub fn dot(&mut self, a: Vector, b: Vector) -> Id {
        let terms: Vec<Id> = (0..3).map(|i| self.mul(&[a.c[i], b.c[i]])).collect();
        self.add(&terms)
    }

    /// The cross product in a right-handed orthonormal frame.
    pub fn cross(&mut self, a: Vector, b: Vector) -> Vector {
        let [a1, a2, a3] = a.c;
        let [b1, b2, b3] = b.c;
        let mut det = |p: Id, q: Id, r: Id, s: Id| {
            let x = self.mul(&[p, q]);
            let y = self.mul(&[r, s]);
            self.sub(x, y)
        };
        Vector::new([
            det(a2, b3, a3, b2),
            det(a3, b1, a1, b3),
            det(a1, b2, a2, b1),
        ])
    }

    /// The Euclidean norm.
    pub fn norm(&mut self, a: Vector) -> Id {
        let d = self.dot(a, a);
        self.sqrt(d)
    }

    /// The partial derivative of a vector: components differentiated, plus the frame rates
    /// when `var` is the frame's variable.
    pub fn vdiff(&mut self, a: Vector, var: SymId, frame: &Frame) -> Vector {
        let mut c: [Vec<Id>; 3] = std::array::from_fn(|i| vec![self.diff(a.c[i], var)]);
        // The rotation terms again, multiplied into the terms of sum components, so that they
        // can cancel against the components' own derivatives (R' = alpha T, say).
        let mut spread = c.clone();
        if var == frame.var {
            for i in 0..3 {
                for j in 0..3 {
                    let r = frame.rates[i][j];
                    if self.as_num(r) == Some(0.0) {
                        continue;
                    }
                    c[j].push(self.mul(&[a.c[i], r]));
                    match self.node(a.c[i]).clone() {
                        crate::expr::node::Node::Add(terms) => {
                            for t in terms.iter() {
                                spread[j].push(self.mul(&[*t, r]));
                            }
                        }
                        _ => spread[j].push(self.mul(&[a.c[i], r])),
                    }
                }
            }
        }
        Vector::new(std::array::from_fn(|j| {
            let plain = self.add(&c[j]);
            let spread = self.add(&spread[j]);
            let mut cost = crate::expr::simplify::Simplifier::new();
            if cost.cost(self, spread) < cost.cost(self, plain) {
                spread
            } else {
                plain
            }
        }))
    }
}
