//! Fingerprints: every node of a graph evaluated exactly at [`POINTS`] pseudo-random points
//! over the field GF(p^2), p = 2^61 - 1 (the numbers a + b i with i^2 = -1), so that two nodes with equal fingerprints are, with
//! overwhelming probability, the same function of their symbols (polynomial identity testing:
//! two different rational functions of degree d agree at a random point with probability at
//! most d / 2^61).
//!
//! The generator uses them to recognise a derivative that its canonical forms cannot reduce
//! but that equals a node it already has (the derivative of a base curve built from the fixed
//! axes is `alpha T`: its components are sums equal to `alpha` and to 0).
//!
//! What the field sees, so that equal fingerprints never join different real functions:
//! - numbers are their exact dyadic rationals; symbols independent random elements (a defined
//!   symbol is its value);
//! - `u^(k/2)` is `r^k` for a square root `r` of `u` whose sign is drawn from `u` (a second
//!   random choice): identities that hold for only one branch (`sqrt(x^2) = x`,
//!   `sqrt(u) sqrt(v) = sqrt(u v)`) fail at about half of the points. Every element of GF(p)
//!   has a root in GF(p^2) (so the roots of expressions in the symbols are always defined);
//!   a `u` without one leaves the point undefined;
//! - `sin a`, `cos a` are a random point of the unit circle drawn from `a` (so `sin^2 + cos^2 =
//!   1` holds and nothing else about them), `exp a` a random element drawn from `a`, with
//!   `cosh` and `sinh` its even and odd parts; every other function, and a power with any other
//!   exponent, a random element drawn from its arguments (a function of them, nothing more);
//! - a division by zero leaves the point undefined.
//!
//! Each choice "drawn from" a value is a hash of it, so equal arguments give equal results:
//! fingerprints are functions of the nodes' values, and equal nodes always match.
//!
//! Hand-written: no crate evaluates an expression DAG over a prime field.

use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, Node};
use crate::expr::symbol::SymbolKind;
use std::collections::HashMap;

/// Points per fingerprint. A branch-dependent identity survives all of them with probability
/// 2^-48; two different functions agree at one point with probability below 2^-50.
pub const POINTS: usize = 48;

/// The fewest defined points for a fingerprint to count.
const MIN_DEFINED: usize = 40;

const P: u64 = (1 << 61) - 1;

/// An element a + b i of GF(p^2).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
struct F {
    a: u64,
    b: u64,
}

/// A node's values at the points; `None` where it is undefined.
type Values = [Option<F>; POINTS];

/// The fingerprints of a graph's nodes, and the nodes by fingerprint.
#[derive(Default)]
pub struct Fingerprints {
    of: Vec<Values>,
    by_value: HashMap<Values, Vec<Id>>,
}

impl Fingerprints {
    pub fn new() -> Fingerprints {
        Fingerprints::default()
    }

    /// Fingerprints every node of `g` not seen yet (ids are in topological order).
    pub fn update(&mut self, g: &Graph) {
        for i in self.of.len()..g.len() {
            let id = Id(i as u32);
            let values = self.evaluate(g, id);
            if defined_points(&values) >= MIN_DEFINED {
                self.by_value.entry(values).or_default().push(id);
            }
            self.of.push(values);
        }
    }

    /// The nodes with `id`'s fingerprint (`id` among them), or none when too few points are
    /// defined to tell. Call [`Fingerprints::update`] first.
    pub fn equal_to(&self, id: Id) -> &[Id] {
        self.by_value
            .get(&self.of[id.index()])
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }

    /// Whether `id` is 0 wherever it is defined (at enough points to tell).
    pub fn is_zero(&self, id: Id) -> bool {
        let values = &self.of[id.index()];
        defined_points(values) >= MIN_DEFINED && values.iter().flatten().all(|v| *v == ZERO)
    }

    fn evaluate(&self, g: &Graph, id: Id) -> Values {
        let child = |c: &Id| &self.of[c.index()];
        let mut out = [None; POINTS];
        match g.node(id) {
            Node::Num(n) => out = [Some(real(rational(n.get()))); POINTS],
            Node::Sym(s) => match &g.symbol(*s).kind {
                SymbolKind::Defined { value, .. } => out = self.of[value.index()],
                _ => {
                    for (k, o) in out.iter_mut().enumerate() {
                        *o = Some(real(draw(&[0x5359_4d42, s.index() as u64, k as u64])));
                    }
                }
            },
            Node::Add(terms) => {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = terms
                        .iter()
                        .try_fold(ZERO, |acc, t| Some(add(acc, child(t)[k]?)));
                }
            }
            Node::Mul(factors) => {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = factors
                        .iter()
                        .try_fold(ONE, |acc, f| Some(mul(acc, child(f)[k]?)));
                }
            }
            Node::Pow([base, exponent]) => {
                let (b, e) = (child(base), child(exponent));
                let twice = g.as_num(*exponent).map(|x| 2.0 * x);
                for (k, o) in out.iter_mut().enumerate() {
                    *o = (|| {
                        let (b, e) = (b[k]?, e[k]?);
                        match twice {
                            Some(t) if t.fract() == 0.0 && t.abs() <= 64.0 => {
                                let t = t as i64;
                                if t % 2 == 0 {
                                    power(b, t / 2)
                                } else {
                                    power(signed_root(b)?, t)
                                }
                            }
                            _ => Some(opaque(0x504f_5752, &[b, e], k)),
                        }
                    })();
                }
            }
            Node::Call(func, args) => {
                for (k, o) in out.iter_mut().enumerate() {
                    let a: Option<Vec<F>> = args.iter().map(|a| child(a)[k]).collect();
                    *o = a.and_then(|a| call(*func, &a, k));
                }
            }
        }
        out
    }
}

const ZERO: F = F { a: 0, b: 0 };
const ONE: F = F { a: 1, b: 0 };

fn real(a: u64) -> F {
    F { a, b: 0 }
}

fn defined_points(values: &Values) -> usize {
    values.iter().flatten().count()
}

fn call(func: Func, a: &[F], k: usize) -> Option<F> {
    match func {
        Func::Sin | Func::Cos | Func::Tan => {
            // (cos, sin) = ((1 - t^2), 2 t) / (1 + t^2), a point of the unit circle (t in
            // GF(p), where 1 + t^2 is never 0: -1 has no square root there, as p = 3 mod 4).
            let t = real(opaque(0x5452_4947, &a[..1], k).a);
            let t2 = mul(t, t);
            let d = inverse(add(ONE, t2))?;
            let cos = mul(sub(ONE, t2), d);
            let sin = mul(mul(real(2), t), d);
            match func {
                Func::Sin => Some(sin),
                Func::Cos => Some(cos),
                _ => Some(mul(sin, inverse(cos)?)),
            }
        }
        Func::Exp | Func::Cosh | Func::Sinh | Func::Tanh => {
            let e = opaque(0x4558_5020, &a[..1], k);
            let inv = inverse(e)?;
            let half = inverse(real(2))?;
            let cosh = mul(add(e, inv), half);
            let sinh = mul(sub(e, inv), half);
            match func {
                Func::Exp => Some(e),
                Func::Cosh => Some(cosh),
                Func::Sinh => Some(sinh),
                _ => Some(mul(sinh, inverse(cosh)?)),
            }
        }
        other => Some(opaque(0x4655_4e43 ^ ((other as u64) << 32), a, k)),
    }
}

/// A value drawn from `args` at point `k`: the same arguments always draw the same value.
fn opaque(tag: u64, args: &[F], k: usize) -> F {
    let mut words = vec![tag, k as u64];
    for f in args {
        words.extend([f.a, f.b]);
    }
    let a = draw(&words);
    words.push(1);
    F { a, b: draw(&words) }
}

/// An element of GF(p) from a hash of `words` (splitmix64 steps).
fn draw(words: &[u64]) -> u64 {
    let mut h: u64 = 0x9E37_79B9_7F4A_7C15;
    for &w in words {
        h = mix(h ^ w);
    }
    h % P
}

fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `x` exactly: a finite double is m 2^e with |m| < 2^53, and 2^61 = 1 in GF(p).
fn rational(x: f64) -> u64 {
    if x == 0.0 {
        return 0;
    }
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), exponent - 1075)
    };
    let v = mul_p(m % P, pow_p(2, e.rem_euclid(61) as u64));
    if x < 0.0 {
        sub_p(0, v)
    } else {
        v
    }
}

fn add_p(a: u64, b: u64) -> u64 {
    let s = a + b;
    if s >= P {
        s - P
    } else {
        s
    }
}

fn sub_p(a: u64, b: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + P - b
    }
}

fn mul_p(a: u64, b: u64) -> u64 {
    let x = u128::from(a) * u128::from(b);
    let r = ((x as u64) & P) + ((x >> 61) as u64);
    let r = (r & P) + (r >> 61);
    if r >= P {
        r - P
    } else {
        r
    }
}

fn pow_p(mut b: u64, mut e: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mul_p(r, b);
        }
        b = mul_p(b, b);
        e >>= 1;
    }
    r
}

/// A square root of `u` in GF(p), if it has one (p = 3 mod 4: `u^((p+1)/4)` is then a root).
fn root_p(u: u64) -> Option<u64> {
    let r = pow_p(u, (P + 1) / 4);
    (mul_p(r, r) == u).then_some(r)
}

fn add(x: F, y: F) -> F {
    F {
        a: add_p(x.a, y.a),
        b: add_p(x.b, y.b),
    }
}

fn sub(x: F, y: F) -> F {
    F {
        a: sub_p(x.a, y.a),
        b: sub_p(x.b, y.b),
    }
}

fn mul(x: F, y: F) -> F {
    F {
        a: sub_p(mul_p(x.a, y.a), mul_p(x.b, y.b)),
        b: add_p(mul_p(x.a, y.b), mul_p(x.b, y.a)),
    }
}

/// 1/x, or none for 0: the conjugate over the norm a^2 + b^2 (not 0 unless x is).
fn inverse(x: F) -> Option<F> {
    let norm = add_p(mul_p(x.a, x.a), mul_p(x.b, x.b));
    if norm == 0 {
        return None;
    }
    let n = pow_p(norm, P - 2);
    Some(F {
        a: mul_p(x.a, n),
        b: mul_p(sub_p(0, x.b), n),
    })
}

/// `x^n` for a whole `n` (none for a negative power of 0).
fn power(x: F, n: i64) -> Option<F> {
    let (mut base, mut e, mut r) = (x, n.unsigned_abs(), ONE);
    while e > 0 {
        if e & 1 == 1 {
            r = mul(r, base);
        }
        base = mul(base, base);
        e >>= 1;
    }
    if n < 0 {
        inverse(r)
    } else {
        Some(r)
    }
}

/// A square root of `u` with its sign drawn from `u`, or none when `u` has no root in
/// GF(p^2) (every element of GF(p) has one: `sqrt(-a) i` when `a` has none in GF(p)).
fn signed_root(u: F) -> Option<F> {
    let r = if u.b == 0 {
        match root_p(u.a) {
            Some(r) => real(r),
            None => F {
                a: 0,
                b: root_p(sub_p(0, u.a))?,
            },
        }
    } else {
        // (x + y i)^2 = u: x^2 - y^2 = a, 2 x y = b, x^2 + y^2 = sqrt(a^2 + b^2).
        let norm = root_p(add_p(mul_p(u.a, u.a), mul_p(u.b, u.b)))?;
        let half = pow_p(2, P - 2);
        let x = [add_p(u.a, norm), sub_p(u.a, norm)]
            .into_iter()
            .find_map(|t| root_p(mul_p(t, half)).filter(|x| *x != 0))?;
        let y = mul_p(u.b, pow_p(mul_p(2, x), P - 2));
        F { a: x, b: y }
    };
    debug_assert_eq!(mul(r, r), u, "a square root");
    if draw(&[0x5351_5254, u.a, u.b]) & 1 == 1 {
        Some(sub(ZERO, r))
    } else {
        Some(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `a` and `b`, built in `g`, get one fingerprint.
    fn same(g: &Graph, a: Id, b: Id) -> bool {
        let mut f = Fingerprints::new();
        f.update(g);
        f.equal_to(a).contains(&b)
    }

    #[test]
    fn the_field_arithmetic_is_exact() {
        let x = F {
            a: 123_456_789_012_345,
            b: 987_654_321,
        };
        assert_eq!(mul(x, inverse(x).unwrap()), ONE);
        assert_eq!(add(sub(ZERO, x), x), ZERO);
        assert_eq!(inverse(ZERO), None);
        // 0.75 = 3/4 and 1.5 = 3/2: their product is 9/8.
        assert_eq!(mul_p(rational(0.75), rational(1.5)), rational(1.125));
        assert_eq!(add_p(rational(-2.5), rational(2.5)), 0);
        // 1e-300 and 1e300 are not exact reciprocals as doubles: the field keeps the gap.
        assert_ne!(mul_p(rational(1e-300), rational(1e300)), 1);
        assert_eq!(mul_p(rational(2f64.powi(-70)), rational(2f64.powi(70))), 1);
        // Every element of GF(p) has a root, and roots of squares are the number or its
        // negative; elements off GF(p) have roots half of the time.
        for u in [2u64, 3, 5, 7, 1_000_003, P - 1, P - 5] {
            let r = signed_root(real(u)).expect("a root in GF(p^2)");
            assert_eq!(mul(r, r), real(u));
            let r = signed_root(mul(real(u), real(u))).unwrap();
            assert!(
                r == real(u) || r == sub(ZERO, real(u)),
                "a root of {u}^2 is +-{u}"
            );
        }
        let roots = (1..200u64)
            .filter_map(|k| {
                let u = F { a: k, b: 3 * k + 1 };
                signed_root(u).inspect(|r| assert_eq!(mul(*r, *r), u))
            })
            .count();
        assert!((60..140).contains(&roots), "{roots} of 199 with a root");
    }

    #[test]
    fn identities_get_one_fingerprint() {
        let mut g = Graph::new();
        let s = g.variable("s");
        let x = g.jet("x", s, 1);
        let y = g.jet("y", s, 1);
        let phi = g.parameter("phi");
        let (x, y, phi) = (g.sym(x), g.sym(y), g.sym(phi));
        // (x^2 + y^2) / sqrt(x^2 + y^2) = sqrt(x^2 + y^2)
        let xx = g.mul(&[x, x]);
        let yy = g.mul(&[y, y]);
        let u = g.add(&[xx, yy]);
        let alpha = g.sqrt(u);
        let ratio = g.div(u, alpha);
        assert!(same(&g, ratio, alpha));
        // x (x/alpha) + cos^2 phi y (y/alpha) + sin^2 phi y (y/alpha) = alpha
        let (c, sn) = (g.call1(Func::Cos, phi), g.call1(Func::Sin, phi));
        let ex = g.div(x, alpha);
        let ey = g.div(y, alpha);
        let t1 = g.mul(&[x, ex]);
        let t2 = g.mul(&[c, c, y, ey]);
        let t3 = g.mul(&[sn, sn, y, ey]);
        let sum = g.add(&[t1, t2, t3]);
        assert!(same(&g, sum, alpha));
        // cos phi sin phi y - sin phi cos phi y = 0, written so that canon keeps it a sum
        let a = g.mul(&[c, y]);
        let b = g.mul(&[sn, a]);
        let zero = g.num(0.0);
        let b2 = g.mul(&[c, sn, y]);
        let minus = g.neg(b2);
        let diff = g.add(&[b, minus]);
        assert!(same(&g, diff, zero));
    }

    #[test]
    fn what_holds_only_on_one_branch_or_for_some_points_gets_two() {
        let mut g = Graph::new();
        let s = g.variable("s");
        let (x, y) = (g.function("x", s), g.function("y", s));
        let (x, y) = (g.sym(x), g.sym(y));
        let xx = g.mul(&[x, x]);
        let root = g.sqrt(xx);
        assert!(!same(&g, root, x), "sqrt(x^2) is |x|, not x");
        let abs = g.call1(Func::Abs, x);
        assert!(!same(&g, root, abs), "abs is drawn at random: no match");
        let yy = g.mul(&[y, y]);
        let xy = g.mul(&[xx, yy]);
        let sq_xy = g.sqrt(xy);
        let (sx, sy) = (g.sqrt(xx), g.sqrt(yy));
        let product = g.mul(&[sx, sy]);
        assert!(!same(&g, sq_xy, product));
        // (x + y)^2 against x^2 + y^2; exp(x) exp(y) against exp(x + y) (true, but the field
        // does not know it: a fingerprint only ever misses an identity, never invents one).
        let xpy = g.add(&[x, y]);
        let square = g.pown(xpy, 2.0);
        let sum = g.add(&[xx, yy]);
        assert!(!same(&g, square, sum));
        let (ex, ey, exy) = (
            g.call1(Func::Exp, x),
            g.call1(Func::Exp, y),
            g.call1(Func::Exp, xpy),
        );
        let product = g.mul(&[ex, ey]);
        if g.node(product) != g.node(exy) {
            assert!(!same(&g, product, exy));
        }
        // A tiny term is not nothing.
        let tiny = g.num(1e-300);
        let tx = g.mul(&[tiny, x]);
        let zero = g.num(0.0);
        assert!(!same(&g, tx, zero));
    }
}
