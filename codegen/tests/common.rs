//! Helpers shared by the codegen test modules: a preamble of symbols and text-form checks.

use peristome_codegen::{Env, Id, Model};

/// Symbols every text case may use: variables `x`, `y`; parameters `a`, `b`, `c`; functions
/// `u(x)`, `w(x)`.
pub const PREAMBLE: &str = "
let x = variable();
let y = variable();
let a = parameter();
let b = parameter();
let c = parameter();
let u = function(x);
let w = function(x);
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

/// An environment with every symbol set from a small deterministic sequence in [0.3, 1.3].
pub fn sample_env(model: &Model, seed: u64) -> Env {
    let mut env = Env::new(&model.graph);
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    for i in 0..model.graph.symbols().len() {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let r = (state >> 11) as f64 / (1u64 << 53) as f64;
        env.set(sym(model, i), 0.3 + r);
    }
    env
}

/// The symbol with index `i`.
pub fn sym(model: &Model, i: usize) -> peristome_codegen::SymId {
    let name = &model.graph.symbols()[i].name;
    model.graph.symbol_named(name).expect("symbol by name")
}
