//! Fingerprints: every node of a graph evaluated exactly at [`POINTS`] pseudo-random points
//! over the field GF(p^2), p = 2^62 - 57 (the numbers a + b i with i^2 = -1), so that two
//! nodes with equal fingerprints are, with overwhelming probability, the same function of their
//! symbols (polynomial identity testing: two different rational functions of degree d agree at
//! a random point with probability at most d / p, at all of the points with at most
//! (d / p)^POINTS; the degrees of a model's expressions are far below p).
//!
//! The generator uses them to recognise a derivative that its canonical forms cannot reduce
//! but that equals a node it already has (the derivative of a base curve built from the fixed
//! axes is `alpha T`: its components are sums equal to `alpha` and to 0).
//!
//! What the field sees, so that equal fingerprints never join different real functions:
//! - numbers are m 2^e exactly (2 has an order above 4,400 in GF(p), so the doubles' powers of
//!   two stay apart); symbols independent random elements of GF(p); a defined symbol is its
//!   value (so a found derivative is as right as the model's declared ones);
//! - `u^(k/2)` is `r^k` for a square root `r` of `u` whose sign is drawn at random per point
//!   and per value of `u`: an identity that holds on one branch only (`sqrt(x^2) = x`) fails at
//!   about half of the points. With two or more radicands a wrong identity may hold on all but
//!   one pattern of signs, which random points would rarely visit, so nodes whose radicands
//!   are more than one never match ([`Fingerprints::equal_to`]). Every element of GF(p) has a
//!   root in GF(p^2) (`sqrt(-a) i` where `a` has none in GF(p)), so roots of expressions in the
//!   symbols are always defined; an element of GF(p^2) without a root leaves the point
//!   undefined;
//! - `sin a`, `cos a` are a random point of the unit circle drawn from `a` (so `sin^2 + cos^2 =
//!   1` holds and nothing else about them), `exp a` a random element drawn from `a`, with
//!   `cosh` and `sinh` its even and odd parts; every other function, and a power with any other
//!   exponent, a random element of GF(p) drawn from its arguments (a function of them, nothing
//!   more);
//! - a division by zero leaves the point undefined.
//!
//! Each choice "drawn from" a value is a hash of it and of the point, so equal arguments give
//! equal results: fingerprints are functions of the nodes' values, and equal nodes always
//! match. A fingerprint can miss an identity; it does not invent one but with the
//! probabilities above.
//!
//! Hand-written: no crate evaluates an expression DAG over a finite field.

use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, Node};
use crate::expr::symbol::SymbolKind;
use std::collections::HashMap;

/// Points per fingerprint: a one-branch identity survives all of them with probability 2^-64.
pub const POINTS: usize = 64;

/// The fewest defined points for a fingerprint to count.
const MIN_DEFINED: usize = 56;

/// The prime: 2^62 - 57, which is 3 mod 4 (so -1 has no square root in GF(p), and
/// `u^((p+1)/4)` is a root of `u` whenever one exists).
const P: u64 = (1 << 62) - 57;

/// An element a + b i of GF(p^2).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
struct F {
    a: u64,
    b: u64,
}

/// A node's values at the points; `None` where it is undefined.
type Values = [Option<F>; POINTS];

/// The radicands (bases of half-integer powers) in a node's cone: none, one node, or more.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Radicands {
    None,
    One(Id),
    Many,
}

impl Radicands {
    fn with(self, other: Radicands) -> Radicands {
        match (self, other) {
            (Radicands::None, r) | (r, Radicands::None) => r,
            (Radicands::One(a), Radicands::One(b)) if a == b => self,
            _ => Radicands::Many,
        }
    }
}

/// The fingerprints of a graph's nodes, and the nodes by fingerprint.
#[derive(Default)]
pub struct Fingerprints {
    of: Vec<Values>,
    radicands: Vec<Radicands>,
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
            let radicands = self.radicands_of(g, id);
            if defined_points(&values) >= MIN_DEFINED {
                self.by_value.entry(values).or_default().push(id);
            }
            self.of.push(values);
            self.radicands.push(radicands);
        }
    }

    /// Forgets the nodes from `len` on (a graph put back to its first `len` nodes).
    pub fn truncate(&mut self, len: usize) {
        for i in len..self.of.len() {
            if let Some(ids) = self.by_value.get_mut(&self.of[i]) {
                ids.retain(|id| id.index() < len);
                if ids.is_empty() {
                    self.by_value.remove(&self.of[i]);
                }
            }
        }
        self.of.truncate(len);
        self.radicands.truncate(len);
    }

    /// The other nodes with `id`'s fingerprint whose radicands, with `id`'s, are at most one;
    /// none when too few points are defined to tell. Call [`Fingerprints::update`] first.
    pub fn equal_to(&self, id: Id) -> Vec<Id> {
        let mine = self.radicands[id.index()];
        self.by_value
            .get(&self.of[id.index()])
            .into_iter()
            .flatten()
            .copied()
            .filter(|&other| other != id)
            .filter(|other| mine.with(self.radicands[other.index()]) != Radicands::Many)
            .collect()
    }

    /// Whether `id` is 0 wherever it is defined (at enough points to tell, at most one
    /// radicand in its cone).
    pub fn is_zero(&self, id: Id) -> bool {
        let values = &self.of[id.index()];
        self.radicands[id.index()] != Radicands::Many
            && defined_points(values) >= MIN_DEFINED
            && values.iter().flatten().all(|v| *v == ZERO)
    }

    fn radicands_of(&self, g: &Graph, id: Id) -> Radicands {
        let of = |c: &Id| self.radicands[c.index()];
        match g.node(id) {
            Node::Num(_) => Radicands::None,
            Node::Sym(s) => match &g.symbol(*s).kind {
                SymbolKind::Defined { value, .. } => of(value),
                _ => Radicands::None,
            },
            Node::Add(c) | Node::Mul(c) | Node::Call(_, c) => {
                c.iter().fold(Radicands::None, |r, c| r.with(of(c)))
            }
            Node::Pow([base, exponent]) => {
                let r = of(base).with(of(exponent));
                let half = g
                    .as_num(*exponent)
                    .is_some_and(|x| (2.0 * x).fract() == 0.0 && x.fract() != 0.0);
                if half {
                    r.with(Radicands::One(*base))
                } else {
                    r
                }
            }
        }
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
                                    power(signed_root(b, k)?, t)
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
            let t = opaque(0x5452_4947, &a[..1], k);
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

/// An element of GF(p) drawn from `args` at point `k`: the same arguments always draw the same.
fn opaque(tag: u64, args: &[F], k: usize) -> F {
    let mut words = vec![tag, k as u64];
    for f in args {
        words.extend([f.a, f.b]);
    }
    real(draw(&words))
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

/// `x` exactly: a finite double is m 2^e with |m| < 2^53.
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
    let two = if e < 0 { pow_p(2, P - 2) } else { 2 };
    let v = mul_p(m, pow_p(two, e.unsigned_abs()));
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
    ((u128::from(a) * u128::from(b)) % u128::from(P)) as u64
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

/// A square root of `u` in GF(p), if it has one.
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

/// A square root of `u` with its sign drawn from `u` and the point `k`, or none when `u` has
/// no root in GF(p^2).
fn signed_root(u: F, k: usize) -> Option<F> {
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
    if draw(&[0x5351_5254, k as u64, u.a, u.b]) & 1 == 1 {
        Some(sub(ZERO, r))
    } else {
        Some(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `a` and `b`, built in `g`, match.
    fn same(g: &Graph, a: Id, b: Id) -> bool {
        assert_ne!(
            a, b,
            "two nodes, not one: the test must bypass the canonical forms"
        );
        let mut f = Fingerprints::new();
        f.update(g);
        f.equal_to(a).contains(&b)
    }

    fn zero(g: &Graph, a: Id) -> bool {
        let mut f = Fingerprints::new();
        f.update(g);
        f.is_zero(a)
    }

    /// A sum or product as written, bypassing the canonical constructors.
    fn add(g: &mut Graph, terms: &[Id]) -> Id {
        g.intern(Node::Add(terms.into()))
    }

    fn mul(g: &mut Graph, factors: &[Id]) -> Id {
        g.intern(Node::Mul(factors.into()))
    }

    fn pow(g: &mut Graph, base: Id, exponent: f64) -> Id {
        let e = g.num(exponent);
        g.intern(Node::Pow([base, e]))
    }

    fn symbols<const N: usize>(g: &mut Graph) -> [Id; N] {
        let s = g.variable("s");
        std::array::from_fn(|i| {
            let sym = g.function(&format!("f{i}"), s);
            g.sym(sym)
        })
    }

    #[test]
    fn the_field_arithmetic_is_exact() {
        // P is prime (Miller-Rabin with the bases that decide every 64-bit number) and 3 mod 4.
        assert_eq!(P % 4, 3);
        let (mut d, mut r) = (P - 1, 0);
        while d % 2 == 0 {
            d /= 2;
            r += 1;
        }
        for a in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
            let mut x = pow_p(a, d);
            let witness = x != 1 && x != P - 1 && {
                let mut composite = true;
                for _ in 1..r {
                    x = mul_p(x, x);
                    if x == P - 1 {
                        composite = false;
                        break;
                    }
                }
                composite
            };
            assert!(!witness, "{a} witnesses that P is composite");
        }
        // 2 has an order above the span of doubles' exponents: their powers of two stay apart.
        let mut two = 1;
        for e in 1..=4400 {
            two = mul_p(two, 2);
            assert_ne!(two, 1, "2^{e} = 1");
        }
        assert_ne!(rational(2f64.powi(61)), rational(1.0));
        let x = F {
            a: 123_456_789_012_345,
            b: 987_654_321,
        };
        assert_eq!(super::mul(x, inverse(x).unwrap()), ONE);
        assert_eq!(super::add(sub(ZERO, x), x), ZERO);
        assert_eq!(inverse(ZERO), None);
        // 0.75 = 3/4 and 1.5 = 3/2: their product is 9/8.
        assert_eq!(mul_p(rational(0.75), rational(1.5)), rational(1.125));
        assert_eq!(add_p(rational(-2.5), rational(2.5)), 0);
        // 1e-300 and 1e300 are not exact reciprocals as doubles: the field keeps the gap.
        assert_ne!(mul_p(rational(1e-300), rational(1e300)), 1);
        assert_eq!(mul_p(rational(2f64.powi(-70)), rational(2f64.powi(70))), 1);
        // Every element of GF(p) has a root, and roots of squares are the number or its
        // negative, each at some points; elements off GF(p) have roots about half the time.
        for u in [2u64, 3, 5, 7, 1_000_003, P - 1, P - 5] {
            let r = signed_root(real(u), 0).expect("a root in GF(p^2)");
            assert_eq!(super::mul(r, r), real(u));
            let roots: Vec<F> = (0..POINTS)
                .map(|k| signed_root(super::mul(real(u), real(u)), k).unwrap())
                .collect();
            assert!(roots
                .iter()
                .all(|r| *r == real(u) || *r == sub(ZERO, real(u))));
            assert!(roots.contains(&real(u)) && roots.contains(&sub(ZERO, real(u))));
        }
        let roots = (1..200u64)
            .filter_map(|k| {
                let u = F { a: k, b: 3 * k + 1 };
                signed_root(u, 0).inspect(|r| assert_eq!(super::mul(*r, *r), u))
            })
            .count();
        assert!((60..140).contains(&roots), "{roots} of 199 with a root");
    }

    #[test]
    fn identities_get_one_fingerprint() {
        let mut g = Graph::new();
        let [x, y] = symbols(&mut g);
        let phi = g.parameter("phi");
        let phi = g.sym(phi);
        // (x^2 + y^2) / sqrt(x^2 + y^2) = sqrt(x^2 + y^2)
        let (xx, yy) = (pow(&mut g, x, 2.0), pow(&mut g, y, 2.0));
        let u = add(&mut g, &[xx, yy]);
        let alpha = pow(&mut g, u, 0.5);
        let over = pow(&mut g, u, -0.5);
        let ratio = mul(&mut g, &[u, over]);
        assert!(same(&g, ratio, alpha));
        // u^1.5 = u sqrt(u); u^-0.5 = 1 / sqrt(u)
        let u15 = pow(&mut g, u, 1.5);
        let u_alpha = mul(&mut g, &[u, alpha]);
        assert!(same(&g, u15, u_alpha));
        let inv_alpha = pow(&mut g, alpha, -1.0);
        assert!(same(&g, over, inv_alpha));
        // x (x/alpha) + cos^2 phi y (y/alpha) + sin^2 phi y (y/alpha) = alpha
        let (c, sn) = (g.call1(Func::Cos, phi), g.call1(Func::Sin, phi));
        let ex = mul(&mut g, &[x, over]);
        let ey = mul(&mut g, &[y, over]);
        let t1 = mul(&mut g, &[x, ex]);
        let t2 = mul(&mut g, &[c, c, y, ey]);
        let t3 = mul(&mut g, &[sn, sn, y, ey]);
        let sum = add(&mut g, &[t1, t2, t3]);
        assert!(same(&g, sum, alpha));
        // sin^2 + cos^2 = 1, tan = sin / cos, cosh + sinh = exp
        let (c2, s2) = (pow(&mut g, c, 2.0), pow(&mut g, sn, 2.0));
        let one = g.num(1.0);
        let pythagoras = add(&mut g, &[c2, s2]);
        assert!(same(&g, pythagoras, one));
        let tan = g.call1(Func::Tan, phi);
        let inv_c = pow(&mut g, c, -1.0);
        let ratio = mul(&mut g, &[sn, inv_c]);
        assert!(same(&g, tan, ratio));
        let (ch, sh, ex) = (
            g.call1(Func::Cosh, x),
            g.call1(Func::Sinh, x),
            g.call1(Func::Exp, x),
        );
        let sum = add(&mut g, &[ch, sh]);
        assert!(same(&g, sum, ex));
        // cos phi sin phi y - sin phi cos phi y = 0
        let minus = g.num(-1.0);
        let a = mul(&mut g, &[c, sn, y]);
        let b = mul(&mut g, &[minus, sn, c, y]);
        let difference = add(&mut g, &[a, b]);
        assert!(zero(&g, difference));
        // A defined symbol is its value.
        let s = g.symbol_named("s").unwrap();
        let defined = g.defined("alpha", s, alpha);
        let defined = g.sym(defined);
        assert!(same(&g, defined, alpha));
    }

    #[test]
    fn what_is_not_an_identity_gets_two() {
        let mut g = Graph::new();
        let [x, y, z] = symbols(&mut g);
        // sqrt(x^2) is |x|, not x; abs is a random function: no match either way.
        let xx = pow(&mut g, x, 2.0);
        let root = pow(&mut g, xx, 0.5);
        assert!(!same(&g, root, x));
        let abs = g.call1(Func::Abs, x);
        assert!(!same(&g, root, abs));
        // A constant 4 the canonical forms do not fold: its root is neither 2 nor -2.
        let two = g.num(2.0);
        let x2 = add(&mut g, &[x, two]);
        let square = pow(&mut g, x2, 2.0);
        let minus4 = g.num(-4.0);
        let four_x = mul(&mut g, &[minus4, x]);
        let minus1 = g.num(-1.0);
        let neg_xx = mul(&mut g, &[minus1, xx]);
        let four = add(&mut g, &[square, neg_xx, four_x]);
        let four_root = pow(&mut g, four, 0.5);
        let minus2 = g.num(-2.0);
        assert!(!same(&g, four_root, two) && !same(&g, four_root, minus2));
        // 2^61 x is not x (2 has a large order in GF(p)).
        let big = g.num(2f64.powi(61));
        let bx = mul(&mut g, &[big, x]);
        assert!(!same(&g, bx, x));
        // (x + y)^2 is not x^2 + y^2; a tiny term is not nothing.
        let xpy = add(&mut g, &[x, y]);
        let sq = pow(&mut g, xpy, 2.0);
        let yy = pow(&mut g, y, 2.0);
        let sum = add(&mut g, &[xx, yy]);
        assert!(!same(&g, sq, sum));
        let tiny = g.num(1e-300);
        let tx = mul(&mut g, &[tiny, x]);
        assert!(!zero(&g, tx));
        // A product of (sqrt(v^2) - v), zero unless some v < 0: with several radicands, a
        // wrong zero could hold at nearly every pattern of signs, so it is never judged.
        let mut factors = Vec::new();
        for v in [x, y, z] {
            let vv = pow(&mut g, v, 2.0);
            let r = pow(&mut g, vv, 0.5);
            let neg = mul(&mut g, &[minus1, v]);
            factors.push(add(&mut g, &[r, neg]));
        }
        let product = mul(&mut g, &factors);
        assert!(!zero(&g, product));
        assert!(!zero(&g, factors[0]), "one radicand: judged, and not zero");
    }
}
