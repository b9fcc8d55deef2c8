//! Helpers shared by the codegen test modules: a preamble of symbols and text-form checks.

use peristome_codegen::{Id, Model};

/// Symbols every text case may use: variables `x`, `y`; parameters `a`, `b`, `c`; functions
/// `u(x)`, `w(x)`; an integral `l` with `l' = a u`; `q = a x^2 + sin x` with a declared
/// derivative.
pub const PREAMBLE: &str = "
let x = variable();
let y = variable();
let a = parameter();
let b = parameter();
let c = parameter();
let u = function(x);
let w = function(x);
let l = integral(x, a * u);
let q = with_derivative(x, a * x.powi(2) + sin(x), 2.0 * a * x + cos(x));
";

/// Parses `exprs` after the preamble and returns the model with the ids of `e0, e1, ...`.
pub fn parse_all(exprs: &[&str]) -> (Model, Vec<Id>) {
    let mut src = PREAMBLE.to_string();
    for (i, e) in exprs.iter().enumerate() {
        src.push_str(&format!("let e{i} = {e};\n"));
    }
    let model = Model::parse(&src, "case").unwrap_or_else(|e| panic!("{e}\n{src}"));
    let ids = (0..exprs.len())
        .map(|i| model.scalar(&format!("e{i}")).expect("scalar case"))
        .collect();
    (model, ids)
}

/// Asserts that `lhs` and `rhs` build the same node (canonical forms make equal expressions
/// share an id).
pub fn check_same(lhs: &str, rhs: &str) {
    let (m, ids) = parse_all(&[lhs, rhs]);
    assert_eq!(
        ids[0],
        ids[1],
        "`{lhs}` gave `{}` but `{rhs}` gave `{}`",
        m.graph.show(ids[0]),
        m.graph.show(ids[1])
    );
}

/// Asserts that `expr`, simplified, prints as `text`.
pub fn check_text(expr: &str, text: &str) {
    let (mut m, ids) = parse_all(&[expr]);
    let s = m.graph.simplify(ids[0]);
    assert_eq!(m.graph.to_text(s), text, "simplifying `{expr}`");
}
