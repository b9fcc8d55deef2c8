//! The lowering rules: how a node becomes operations of the program. Sums keep their sign with
//! their term of the smallest value, even powers drop the sign of their base, numeric factors
//! fold into enclosing products, one division per product, integer powers by squaring and
//! `c^m`, `c^(m-1)`, `c^(m-2)` from one `powf`.

use super::*;

impl Program {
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
            Node::Add(_) | Node::Mul(_) => {
                let (k, v) = self.lower_scaled(g, id);
                self.scale(k, v)
            }
            Node::Pow([b, e]) => match g.as_num(*e) {
                Some(k) if k < 0.0 => {
                    let one = self.constant(1.0);
                    let d = self.lower_power(g, *b, -k);
                    self.push(Op::Div(one, d))
                }
                Some(k) => self.lower_power(g, *b, k),
                None => self.lower_symbolic_power(g, *b, *e),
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
        self.lowered_log.push(id);
        v
    }

    /// `k * v` (`v = None` stands for 1).
    fn scale(&mut self, k: f64, v: Option<Value>) -> Value {
        let Some(v) = v else {
            return self.signed_constant(k);
        };
        if k == -1.0 {
            // -(a - b) as b - a: no negation, and the sign of an exact zero stays that of the
            // difference as written (+0 for a = b).
            if let Op::Sub(a, b) = self.op(v) {
                return self.push(Op::Sub(b, a));
            }
        }
        let magnitude = if k.abs() == 1.0 {
            v
        } else {
            let c = self.constant(k.abs());
            self.push(Op::Mul(c, v))
        };
        if k < 0.0 {
            self.push(Op::Neg(magnitude))
        } else {
            magnitude
        }
    }

    fn signed_constant(&mut self, k: f64) -> Value {
        let c = self.constant(k.abs());
        if k < 0.0 {
            self.push(Op::Neg(c))
        } else {
            c
        }
    }

    /// A node as a numeric factor times a value (`None` for a pure number): the coefficient of
    /// a product, and the common numeric content of a sum, are pulled out so that enclosing
    /// products can fold them (`0.5 * (2 a + 2 b)` costs one addition).
    fn lower_scaled(&mut self, g: &Graph, id: Id) -> (f64, Option<Value>) {
        match g.node(id) {
            Node::Num(n) => (n.get(), None),
            Node::Mul(fs) => {
                let fs = fs.to_vec();
                let (c, rest) = match g.as_num(fs[0]) {
                    Some(c) => (c, &fs[1..]),
                    None => (1.0, &fs[..]),
                };
                let (k, v) = self.lower_product(g, rest);
                if (c * k).is_finite() {
                    (c * k, Some(v))
                } else {
                    (c, Some(self.scale(k, Some(v))))
                }
            }
            Node::Add(ts) => {
                let ts = ts.to_vec();
                let (k, v) = self.lower_sum(g, &ts);
                (k, Some(v))
            }
            _ => (1.0, Some(self.lower(g, id))),
        }
    }

    /// A sum as `content * (sum of terms / content)`, with the content chosen to leave the
    /// fewest coefficient multiplications; positive terms are added first, negative ones
    /// subtracted, each group in value order.
    fn lower_sum(&mut self, g: &Graph, terms: &[Id]) -> (f64, Value) {
        let parts: Vec<(f64, Option<Value>)> =
            terms.iter().map(|&t| self.lower_scaled(g, t)).collect();
        let muls = |content: f64| {
            parts
                .iter()
                .filter(|(c, _)| (c / content).abs() != 1.0)
                .count()
                + usize::from(content.abs() != 1.0)
        };
        let divides = |content: f64| {
            parts
                .iter()
                .all(|(c, _)| (c / content).is_finite() && c / content != 0.0)
        };
        let mut content = 1.0;
        for (c, _) in &parts {
            let candidate = c.abs();
            if candidate != 0.0 && divides(candidate) && muls(candidate) < muls(content) {
                content = candidate;
            }
        }
        // The sign goes with the term of the smallest value, so that `a - b` and `b - a` are
        // one subtraction and a sign the enclosing product or sum absorbs.
        let leading = parts
            .iter()
            .filter_map(|(c, v)| v.map(|v| (v, *c)))
            .min_by_key(|(v, _)| *v);
        let negative = match leading {
            Some((_, c)) => c < 0.0,
            None => parts.iter().all(|(c, _)| *c < 0.0),
        };
        if negative {
            content = -content;
        }
        let mut positives = Vec::new();
        let mut negatives = Vec::new();
        for (c, v) in &parts {
            let k = c / content;
            let magnitude = self.scale(k.abs(), *v);
            if k < 0.0 {
                negatives.push(magnitude);
            } else {
                positives.push(magnitude);
            }
        }
        positives.sort();
        negatives.sort();
        let mut acc = positives.first().copied();
        for &v in positives.iter().skip(1) {
            acc = Some(self.push(Op::Add(acc.expect("set"), v)));
        }
        for v in negatives {
            acc = Some(match acc {
                None => self.push(Op::Neg(v)),
                Some(a) => self.push(Op::Sub(a, v)),
            });
        }
        (content, acc.expect("a sum has terms"))
    }

    /// A product of factors without its numeric coefficient, as `(content, num / den)`: the
    /// content is what the sum factors contribute (see [`Program::lower_scaled`]). Integer powers with a common factor are taken together (`a^2 b^2 = (a b)^2`, with
    /// `exp(2 u) = exp(u)^2`), and operands are multiplied in value order so that equal
    /// partial products are shared.
    fn lower_product(&mut self, g: &Graph, factors: &[Id]) -> (f64, Value) {
        let mut coefficient = 1.0;
        let mut num: Vec<Value> = Vec::new();
        let mut den: Vec<Value> = Vec::new();
        let mut powers: Vec<(bool, Power)> = Vec::new();
        for &f in factors {
            if let Some(p) = integer_power(g, f) {
                powers.push(p);
            } else if let Node::Add(ts) = g.node(f) {
                let ts = ts.to_vec();
                let (k, v) = self.lower_sum(g, &ts);
                if (coefficient * k).is_finite() {
                    coefficient *= k;
                    num.push(v);
                } else {
                    num.push(self.scale(k, Some(v)));
                }
            } else {
                num.push(self.lower(g, f));
            }
        }
        for negative in [false, true] {
            let group: Vec<Power> = powers
                .iter()
                .filter(|(n, _)| *n == negative)
                .map(|(_, p)| *p)
                .collect();
            let slot = if negative { &mut den } else { &mut num };
            let common = group.iter().fold(0, |acc, p| gcd(acc, p.n));
            if group.len() >= 2 && common >= 2 {
                let inner: Vec<Value> = group
                    .iter()
                    .map(|p| self.lower_power_base(g, p, p.n / common))
                    .collect();
                let inner = self.product(inner);
                slot.push(self.powi(inner, common));
            } else {
                for p in &group {
                    let v = self.lower_power_base(g, p, p.n);
                    slot.push(v);
                }
            }
        }
        let num = if num.is_empty() {
            self.constant(1.0)
        } else {
            self.product(num)
        };
        if den.is_empty() {
            (coefficient, num)
        } else {
            let d = self.product(den);
            (coefficient, self.push(Op::Div(num, d)))
        }
    }

    /// The product of values, multiplied in value order.
    fn product(&mut self, mut values: Vec<Value>) -> Value {
        values.sort();
        let mut acc = values[0];
        for &v in &values[1..] {
            acc = self.push(Op::Mul(acc, v));
        }
        acc
    }

    fn powi(&mut self, base: Value, n: u32) -> Value {
        match n {
            0 => self.constant(1.0),
            1 => base,
            n => self.push(Op::Powi(base, n)),
        }
    }

    /// `b` or `-b`, whichever costs no negation: for a base raised to an even power.
    fn lower_up_to_sign(&mut self, g: &Graph, b: Id) -> Value {
        match self.lower_scaled(g, b) {
            (-1.0, Some(v)) => v,
            _ => self.lower(g, b),
        }
    }

    /// `base^k` for a factor recognised by [`integer_power`].
    fn lower_power_base(&mut self, g: &Graph, p: &Power, k: u32) -> Value {
        let base = match p.base {
            PowerBase::Node(b) if k.is_multiple_of(2) => self.lower_up_to_sign(g, b),
            PowerBase::Node(b) => self.lower(g, b),
            PowerBase::ExpOf(product, sign) => {
                let (k, arg) = self.lower_product(g, factors_of(g, product));
                let arg = self.scale(k * sign, Some(arg));
                self.push(Op::Call(Func::Exp, arg))
            }
        };
        self.powi(base, k)
    }

    /// Prepares for lowering `roots`: powers of one base whose symbolic exponents differ by
    /// integers (`c^m`, `c^(m-1)`, `c^(m-2)`) will share one `powf`, of the smallest exponent,
    /// times integer powers of the base.
    pub fn prepare(&mut self, g: &Graph, roots: &[Id]) {
        for id in g.reachable(roots) {
            if let Node::Pow([b, e]) = g.node(id) {
                if g.as_num(*e).is_none() {
                    let (k, rest) = split_exponent(g, *e);
                    let entry = self.power_groups.entry((*b, rest)).or_insert(k);
                    *entry = entry.min(k);
                }
            }
        }
    }

    fn lower_symbolic_power(&mut self, g: &Graph, b: Id, e: Id) -> Value {
        let (k, rest) = split_exponent(g, e);
        let base = self.lower(g, b);
        let Some(&low) = self.power_groups.get(&(b, rest)) else {
            let ev = self.lower(g, e);
            return self.symbolic_pow(g, base, ev, e);
        };
        let rest_v = self.lower(g, rest);
        let exponent = if low == 0.0 {
            rest_v
        } else if low > 0.0 {
            let c = self.constant(low);
            self.push(Op::Add(rest_v, c))
        } else {
            let c = self.constant(-low);
            self.push(Op::Sub(rest_v, c))
        };
        let lowest = self.symbolic_pow(g, base, exponent, rest);
        match (k - low) as u32 {
            0 => lowest,
            n => {
                let extra = self.powi(base, n);
                self.push(Op::Mul(lowest, extra))
            }
        }
    }

    /// `base^exponent`, as `powi` when `whole` (the exponent's symbolic part) is integer-valued.
    fn symbolic_pow(&mut self, g: &Graph, base: Value, exponent: Value, whole: Id) -> Value {
        if g.is_integer_valued(whole) {
            self.push(Op::PowiDyn(base, exponent))
        } else {
            self.push(Op::Powf(base, exponent))
        }
    }

    /// `b^k` for a positive numeric exponent.
    fn lower_power(&mut self, g: &Graph, b: Id, k: f64) -> Value {
        let base = if k % 2.0 == 0.0 && k <= 64.0 {
            self.lower_up_to_sign(g, b)
        } else {
            self.lower(g, b)
        };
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
}

/// The base of an integer power found in a product.
#[derive(Clone, Copy, Debug)]
enum PowerBase {
    Node(Id),
    /// `exp(c * rest)` seen as `exp(c / n * rest)^n`: the product node and the coefficient
    /// left in the argument.
    ExpOf(Id, f64),
}

#[derive(Clone, Copy, Debug)]
struct Power {
    base: PowerBase,
    n: u32,
}

/// A factor `b^n` or `b^-n` with integer n >= 2, or `exp(n u)`: `(is it in the denominator, power)`.
fn integer_power(g: &Graph, f: Id) -> Option<(bool, Power)> {
    match g.node(f) {
        Node::Pow([b, e]) => {
            let k = g.as_num(*e)?;
            if k.fract() != 0.0 || k.abs() < 2.0 || k.abs() > 64.0 {
                return None;
            }
            Some((
                k < 0.0,
                Power {
                    base: PowerBase::Node(*b),
                    n: k.abs() as u32,
                },
            ))
        }
        Node::Call(Func::Exp, args) => {
            let Node::Mul(fs) = g.node(args[0]) else {
                return None;
            };
            let c = g.as_num(fs[0])?;
            if c.fract() != 0.0 || c.abs() < 2.0 || c.abs() > 8.0 {
                return None;
            }
            Some((
                false,
                Power {
                    base: PowerBase::ExpOf(args[0], c.signum()),
                    n: c.abs() as u32,
                },
            ))
        }
        _ => None,
    }
}

/// A symbolic exponent as an integer offset and the rest: `m - 2` is `(-2, m)`, `m` is `(0, m)`.
fn split_exponent(g: &Graph, e: Id) -> (f64, Id) {
    if let Node::Add(ts) = g.node(e) {
        if ts.len() == 2 {
            if let Some(k) = g.as_num(ts[0]) {
                if k.fract() == 0.0 && k.abs() <= 16.0 {
                    return (k, ts[1]);
                }
            }
        }
    }
    (0.0, e)
}

/// The factors of a product node after its numeric coefficient.
fn factors_of(g: &Graph, product: Id) -> &[Id] {
    match g.node(product) {
        Node::Mul(fs) if g.as_num(fs[0]).is_some() => &fs[1..],
        Node::Mul(fs) => fs,
        _ => &[],
    }
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
