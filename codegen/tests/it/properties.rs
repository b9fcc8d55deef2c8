//! Property tests over random expressions: canonical forms and simplification preserve values,
//! derivatives agree with central finite differences of the interpreter.

use crate::random_expr;

use peristome_codegen::{Env, Model};
use proptest::prelude::*;
use random_expr::{expr, model_text, E};

fn build(e: &E) -> (Model, peristome_codegen::Id) {
    let m = Model::parse(&model_text(std::slice::from_ref(e)), "random").expect("valid text");
    let id = m.scalar("e0").expect("scalar");
    (m, id)
}

fn env(m: &Model, x: f64, y: f64, a: f64) -> Env {
    let mut env = Env::new(&m.graph);
    env.set(m.variable("x").unwrap(), x)
        .set(m.variable("y").unwrap(), y)
        .set(m.graph.symbol_named("a").unwrap(), a);
    env
}

fn close(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * (1.0 + want.abs())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn canonical_form_preserves_value(e in expr(), x in 0.3..1.3f64, y in 0.3..1.3f64, a in 0.3..1.3f64) {
        let (m, id) = build(&e);
        let want = e.eval(x, y, a);
        let got = m.graph.eval(id, &env(&m, x, y, a));
        prop_assert!(close(got, want, 1e-9), "{}: dag {got} vs direct {want}", e.text());
    }

    #[test]
    fn simplification_preserves_value_and_never_costs_more(e in expr(), x in 0.3..1.3f64, y in 0.3..1.3f64, a in 0.3..1.3f64) {
        let (mut m, id) = build(&e);
        let mut s = peristome_codegen::Simplifier::new();
        let simple = s.simplify(&mut m.graph, id);
        let env = env(&m, x, y, a);
        let (got, want) = (m.graph.eval(simple, &env), m.graph.eval(id, &env));
        prop_assert!(close(got, want, 1e-9), "{}: simplified {got} vs {want}", e.text());
        prop_assert!(s.cost(&m.graph, simple) <= s.cost(&m.graph, id));
    }

    #[test]
    fn derivative_matches_central_difference(e in expr(), x in 0.3..1.3f64, y in 0.3..1.3f64, a in 0.3..1.3f64) {
        let (mut m, id) = build(&e);
        let xs = m.variable("x").unwrap();
        let d = m.graph.diff(id, xs);
        let got = m.graph.eval(d, &env(&m, x, y, a));
        let h = 1e-5;
        let fd = (e.eval(x + h, y, a) - e.eval(x - h, y, a)) / (2.0 * h);
        // Central differences lose about 1e-10 to truncation and 1e-11 to rounding here;
        // strongly curved random trees need the looser relative bound.
        let scale = e.eval(x, y, a).abs() + fd.abs();
        prop_assert!((got - fd).abs() <= 1e-6 * (1.0 + scale), "{}: d/dx {got} vs fd {fd}", e.text());
    }

    #[test]
    fn second_derivatives_commute(e in expr(), x in 0.3..1.3f64, y in 0.3..1.3f64, a in 0.3..1.3f64) {
        let (mut m, id) = build(&e);
        let (xs, ys) = (m.variable("x").unwrap(), m.variable("y").unwrap());
        let dx = m.graph.diff(id, xs);
        let dxy = m.graph.diff(dx, ys);
        let dy = m.graph.diff(id, ys);
        let dyx = m.graph.diff(dy, xs);
        let env = env(&m, x, y, a);
        let (p, q) = (m.graph.eval(dxy, &env), m.graph.eval(dyx, &env));
        prop_assert!(close(p, q, 1e-8), "{}: {p} vs {q}", e.text());
    }
}
