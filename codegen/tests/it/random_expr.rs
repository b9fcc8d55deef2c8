//! A proptest strategy for random expressions over `x`, `y` and `a`, with a direct `f64`
//! evaluator used as the reference for the DAG.

use proptest::prelude::*;

/// A random expression tree; every form stays finite for x, y, a in [0.3, 1.3].
#[derive(Clone, Debug)]
pub enum E {
    X,
    Y,
    A,
    Num(i8),
    Add(Box<E>, Box<E>),
    Sub(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    /// `l / (2 + sin(r))`
    Div(Box<E>, Box<E>),
    Neg(Box<E>),
    Sin(Box<E>),
    Cos(Box<E>),
    /// `exp(tanh(e))`
    ExpTanh(Box<E>),
    /// `sqrt(1 + e * e)`
    Hypot(Box<E>),
    /// `ln(1 + e * e)`
    Ln1p(Box<E>),
    Atan(Box<E>),
    /// `e.powi(k)`, k in 2..=3
    Powi(Box<E>, u8),
    /// `(1 + e * e).powi(-1)`
    Recip(Box<E>),
}

impl E {
    /// The expression in model-language text.
    pub fn text(&self) -> String {
        match self {
            E::X => "x".into(),
            E::Y => "y".into(),
            E::A => "a".into(),
            E::Num(n) => format!("({}.0)", n),
            E::Add(l, r) => format!("({} + {})", l.text(), r.text()),
            E::Sub(l, r) => format!("({} - {})", l.text(), r.text()),
            E::Mul(l, r) => format!("({} * {})", l.text(), r.text()),
            E::Div(l, r) => format!("({} / (2.0 + sin({})))", l.text(), r.text()),
            E::Neg(e) => format!("(-{})", e.text()),
            E::Sin(e) => format!("sin({})", e.text()),
            E::Cos(e) => format!("{}.cos()", e.text()),
            E::ExpTanh(e) => format!("exp(tanh({}))", e.text()),
            E::Hypot(e) => format!("sqrt(1.0 + {0} * {0})", e.text()),
            E::Ln1p(e) => format!("ln(1.0 + {}.powi(2))", e.text()),
            E::Atan(e) => format!("atan({})", e.text()),
            E::Powi(e, k) => format!("{}.powi({k})", e.text()),
            E::Recip(e) => format!("(1.0 + {0} * {0}).powi(-1)", e.text()),
        }
    }

    /// Direct evaluation, the reference value.
    pub fn eval(&self, x: f64, y: f64, a: f64) -> f64 {
        let v = |e: &E| e.eval(x, y, a);
        match self {
            E::X => x,
            E::Y => y,
            E::A => a,
            E::Num(n) => f64::from(*n),
            E::Add(l, r) => v(l) + v(r),
            E::Sub(l, r) => v(l) - v(r),
            E::Mul(l, r) => v(l) * v(r),
            E::Div(l, r) => v(l) / (2.0 + v(r).sin()),
            E::Neg(e) => -v(e),
            E::Sin(e) => v(e).sin(),
            E::Cos(e) => v(e).cos(),
            E::ExpTanh(e) => v(e).tanh().exp(),
            E::Hypot(e) => (1.0 + v(e) * v(e)).sqrt(),
            E::Ln1p(e) => (1.0 + v(e).powi(2)).ln(),
            E::Atan(e) => v(e).atan(),
            E::Powi(e, k) => v(e).powi(i32::from(*k)),
            E::Recip(e) => 1.0 / (1.0 + v(e) * v(e)),
        }
    }
}

/// Random trees of depth at most about 5.
pub fn expr() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![
        Just(E::X),
        Just(E::Y),
        Just(E::A),
        (-3i8..=3).prop_map(E::Num),
    ];
    leaf.prop_recursive(5, 48, 2, |inner| {
        let b = |e: E| Box::new(e);
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(move |(l, r)| E::Add(b(l), b(r))),
            (inner.clone(), inner.clone()).prop_map(move |(l, r)| E::Sub(b(l), b(r))),
            (inner.clone(), inner.clone()).prop_map(move |(l, r)| E::Mul(b(l), b(r))),
            (inner.clone(), inner.clone()).prop_map(move |(l, r)| E::Div(b(l), b(r))),
            inner.clone().prop_map(move |e| E::Neg(b(e))),
            inner.clone().prop_map(move |e| E::Sin(b(e))),
            inner.clone().prop_map(move |e| E::Cos(b(e))),
            inner.clone().prop_map(move |e| E::ExpTanh(b(e))),
            inner.clone().prop_map(move |e| E::Hypot(b(e))),
            inner.clone().prop_map(move |e| E::Ln1p(b(e))),
            inner.clone().prop_map(move |e| E::Atan(b(e))),
            (inner.clone(), 2u8..=3).prop_map(move |(e, k)| E::Powi(b(e), k)),
            inner.prop_map(move |e| E::Recip(b(e))),
        ]
    })
}

/// Model text declaring `x`, `y`, `a` and binding each expression to `e0, e1, ...`.
pub fn model_text(exprs: &[E]) -> String {
    let mut src = String::from("let x = variable();\nlet y = variable();\nlet a = parameter();\n");
    for (i, e) in exprs.iter().enumerate() {
        src.push_str(&format!("let e{i} = {};\n", e.text()));
    }
    src
}
