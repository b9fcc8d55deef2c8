//! Hoisting sines and cosines of parameters out of kernels: the rewritten outputs read new
//! inputs `_sin_p` / `_cos_p`, keep their values (interpreter before and after), and no call
//! of a bare parameter is left, inside defined symbols included.

use peristome_codegen::{hoist_constant_calls, Env, Func, Kernel, Model, Module, Node};

const MODEL: &str = "
let x = variable();
let a = parameter();
let b = parameter();
let u = function(x);
let q = with_derivative(x, sin(a) * x, sin(a));
let e0 = sin(a) * cos(x) + cos(b) * u + q;
let e1 = sin(a + x) + cos(a) * cos(a);
let e2 = exp(cos(a)) - sin(b) / (1.0 + u * u);
";

fn module(m: &Model) -> Module {
    Module {
        header: "hoisting test".into(),
        input_type: "In".into(),
        kernels: vec![Kernel {
            name: "k".into(),
            output_type: "K".into(),
            doc: "test".into(),
            args: vec![m.variable("x").unwrap()],
            outputs: ["e0", "e1", "e2"]
                .iter()
                .map(|n| (n.to_string(), m.scalar(n).unwrap()))
                .collect(),
            lanes: false,
            lanes_of: None,
        }],
    }
}

#[test]
fn hoisted_kernels_keep_their_values_and_call_no_constant() {
    let mut m = Model::parse(MODEL, "hoist").unwrap();
    let mut module = module(&m);
    let before: Vec<_> = module.kernels[0].outputs.iter().map(|o| o.1).collect();
    let sym = |m: &Model, name: &str| m.graph.symbol_named(name).unwrap();
    let (x, a, b, u) = (sym(&m, "x"), sym(&m, "a"), sym(&m, "b"), sym(&m, "u"));
    let points = [
        (0.3, 0.7, -1.1, 0.4),
        (1.9, -0.2, 2.5, -1.3),
        (-0.6, 3.0, 0.1, 0.9),
    ];
    let want: Vec<Vec<f64>> = points
        .iter()
        .map(|&(xv, av, bv, uv)| {
            let mut env = Env::new(&m.graph);
            env.set(x, xv).set(a, av).set(b, bv).set(u, uv);
            m.graph.eval_many(&before, &env)
        })
        .collect();

    let mut hoisted = hoist_constant_calls(&mut m.graph, &mut module);
    hoisted.sort_by(|p, q| p.0.cmp(&q.0));
    let names: Vec<&str> = hoisted.iter().map(|h| h.0.as_str()).collect();
    assert_eq!(names, ["_cos_a", "_cos_b", "_sin_a", "_sin_b"]);
    let after: Vec<_> = module.kernels[0].outputs.iter().map(|o| o.1).collect();
    for node in m.graph.reachable(&after) {
        if let Node::Call(Func::Sin | Func::Cos, args) = m.graph.node(node) {
            assert!(
                m.graph.as_sym(args[0]).is_none_or(|s| s == x),
                "a call of a parameter is left"
            );
        }
    }
    for (&(xv, av, bv, uv), want) in points.iter().zip(&want) {
        let mut env = Env::new(&m.graph);
        env.set(x, xv).set(a, av).set(b, bv).set(u, uv);
        for (name, func, parameter) in &hoisted {
            let value = if parameter == "a" { av } else { bv };
            let v = if *func == Func::Sin {
                value.sin()
            } else {
                value.cos()
            };
            env.set(
                m.graph
                    .symbol_named(&format!("{}({parameter})", func.name()))
                    .unwrap(),
                v,
            );
            assert!(name.ends_with(parameter.as_str()));
        }
        let got = m.graph.eval_many(&after, &env);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-14 * (1.0 + w.abs()), "{g} vs {w}");
        }
    }
}
