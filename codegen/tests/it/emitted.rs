//! Differential test of the emitter: random expressions and their derivatives are emitted as
//! Rust, compiled with rustc, run, and compared with the interpreter; plus emitter properties.

#[allow(dead_code)] // Not every test binary uses every helper.
use crate::random_expr;

use std::process::Command;

use peristome_codegen::f64x8::LANES;
use peristome_codegen::{emit, Env, Kernel, Model, Module};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{Config, TestRng, TestRunner};
use random_expr::{expr, model_text, E};

const CASES: usize = 60;
const POINTS: [[f64; 3]; 4] = [
    [0.3, 0.7, 1.1],
    [1.25, 0.45, 0.6],
    [0.8, 1.2, 0.35],
    [0.55, 0.9, 1.3],
];

fn random_exprs(n: usize) -> Vec<E> {
    let config = Config::default();
    let rng = TestRng::from_seed(proptest::test_runner::RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = expr();
    (0..n)
        .map(|_| strategy.new_tree(&mut runner).expect("tree").current())
        .collect()
}

/// The random expressions and their x-derivatives as one kernel with arguments (x, y).
fn module(exprs: &[E]) -> (Model, Module) {
    let mut m = Model::parse(&model_text(exprs), "random").expect("valid");
    let x = m.variable("x").unwrap();
    let y = m.variable("y").unwrap();
    let mut outputs = Vec::new();
    for i in 0..exprs.len() {
        let e = m.scalar(&format!("e{i}")).unwrap();
        let d = m.graph.diff(e, x);
        let d = m.graph.simplify(d);
        outputs.push((format!("e{i}"), e));
        outputs.push((format!("d{i}"), d));
    }
    let module = Module {
        header: "Generated for the emitter's differential test.".into(),
        input_type: "Inputs".into(),
        kernels: vec![Kernel {
            name: "all".into(),
            output_type: "All".into(),
            doc: "Every random expression and its x-derivative.".into(),
            args: vec![x, y],
            outputs,
            lanes: false,
            lanes_of: None,
        }],
    };
    (m, module)
}

/// The lane kernel (`all_lanes`) of the random expressions and their derivatives, compiled
/// for the baseline and (where this CPU has them) for AVX2 and AVX-512, against the scalar kernel at each
/// lane's point: the same bits in every lane, at points where every
/// form is finite and at lanes of NaN, infinite and huge values beside ordinary ones. Any NaN
/// counts as one here: where two NaNs meet (the input's and one made by libm's `tanh`, `ln` or
/// `atan`), IEEE 754 leaves open which one a sum or product passes on, and the compiler may
/// swap the operands of either (seen: two outputs of 120 at the NaN lane differ in their NaN's
/// bits). The root crate's `tests/it/accel_lanes.rs` and `tests/it/metric_lanes.rs` count NaNs
/// as one value likewise; its `tests/it/lanes.rs` compares every bit of every trajectory.
#[test]
fn lane_kernels_give_the_scalar_kernels_bits_in_every_lane() {
    let exprs = random_exprs(CASES);
    let (m, mut module) = module(&exprs);
    module.kernels[0].lanes = true;
    // Also at eight values of y with x and a shared, split in two (what does not read y, then
    // the rest from it).
    module.kernels[0].lanes_of = Some(module.kernels[0].args[1]);
    let emitted = emit(&m.graph, &module).expect("emits");
    let names: Vec<String> = module.kernels[0]
        .outputs
        .iter()
        .map(|(n, _)| n.clone())
        .collect();
    let checks_of = |got: &str, what: &str| -> String {
        names
            .iter()
            .map(|n| {
                format!(
                    "  if bits({got}.{n}.0[l]) != bits(want.{n}) {{ println!(\"{what} {n} lane {{l}}: {{:?}} vs {{:?}}\", {got}.{n}.0[l], want.{n}); bad += 1; }}\n"
                )
            })
            .collect()
    };
    let checks = checks_of("got", "lanes");
    let checks_at = checks_of("from", "split");
    // Eight points a call: the ordinary ones, then the odd ones beside them in either half.
    let odd = [
        [f64::NAN, 0.7, 1.1],
        [1.25, f64::INFINITY, 0.6],
        [0.8, 1.2, 0.35],
        [1.0e6, -0.0, -750.0],
    ];
    let groups: [[[f64; 3]; LANES]; 3] = [
        std::array::from_fn(|l| POINTS[l % 4].map(|v| v + 0.05 * (l / 4) as f64)),
        std::array::from_fn(|l| if l < 4 { odd[l] } else { POINTS[l - 4] }),
        std::array::from_fn(|l| if l < 4 { POINTS[l] } else { odd[l - 4] }),
    ];
    let main = format!(
        "{code}\nfn bits(x: f64) -> u64 {{ if x.is_nan() {{ f64::NAN.to_bits() }} else {{ x.to_bits() }} }}\n\
         fn main() {{\n let groups: [[[f64; 3]; {LANES}]; 3] = {groups:?};\n let mut bad = 0;\n\
         for p in groups {{\n\
          let lane = |c: usize| f64x8::F64x8(std::array::from_fn(|l| p[l][c]));\n\
          let got = all_lanes(&InputsLanes {{ a: lane(2) }}, lane(0), lane(1));\n\
          for l in 0..{LANES} {{\n let want = all(&Inputs {{ a: p[l][2] }}, p[l][0], p[l][1]);\n{checks} }}\n\
          let shared = Inputs {{ a: p[0][2] }};\n\
          let free = all_free_of_arg1_using(sincos::Baseline::default(), &shared, p[0][0]);\n\
          let from = all_lanes_of_arg1_from_using(sincos::Baseline::default(), &shared, &free, p[0][0], lane(1));\n\
          for l in 0..{LANES} {{\n let want = all(&shared, p[0][0], p[l][1]);\n{checks_at} }}\n\
         }}\n println!(\"mismatches: {{bad}}\");\n}}\n",
        code = emitted.code,
        groups = groups.map(|q| q.map(|p| p.map(Lit))),
    );
    let mut flags: Vec<&[&str]> = vec![&[]];
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        flags.push(&["-C", "target-feature=+avx2"]);
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        flags.push(&["-C", "target-feature=+avx512f"]);
    }
    for flags in flags {
        let (dir, bin) = compile_with("lanes", &main, flags);
        let out = Command::new(&bin).output().expect("runs");
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(out.status.success(), "{flags:?}: {text}");
        assert!(text.ends_with("mismatches: 0\n"), "{flags:?}:\n{text}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// A number written as a Rust expression (`f64::NAN` and the infinities by name).
struct Lit(f64);

impl std::fmt::Debug for Lit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            x if x.is_nan() => write!(f, "f64::NAN"),
            x if x == f64::INFINITY => write!(f, "f64::INFINITY"),
            x if x == f64::NEG_INFINITY => write!(f, "f64::NEG_INFINITY"),
            x => write!(f, "{x:?}"),
        }
    }
}

#[test]
fn emitted_code_agrees_with_interpreter() {
    let exprs = random_exprs(CASES);
    let (m, module) = module(&exprs);
    let emitted = emit(&m.graph, &module).expect("emits");
    let main = format!(
        "{}\nfn main() {{\n let v: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();\n let out = all(&Inputs {{ a: v[2] }}, v[0], v[1]);\n println!(\"{{:?}}\", out);\n}}\n",
        emitted.code
    );
    let (dir, bin) = compile("emit", &main);
    let names: Vec<String> = module.kernels[0]
        .outputs
        .iter()
        .map(|(n, _)| n.clone())
        .collect();
    let roots: Vec<_> = module.kernels[0]
        .outputs
        .iter()
        .map(|(_, id)| *id)
        .collect();
    for p in POINTS {
        let out = Command::new(&bin)
            .args(p.iter().map(|v| format!("{v:?}")))
            .output()
            .expect("runs");
        let text = String::from_utf8(out.stdout).unwrap();
        let mut env = Env::new(&m.graph);
        env.set(m.variable("x").unwrap(), p[0])
            .set(m.variable("y").unwrap(), p[1])
            .set(m.graph.symbol_named("a").unwrap(), p[2]);
        let want = m.graph.eval_many(&roots, &env);
        for (name, w) in names.iter().zip(want) {
            let got = field(&text, name);
            assert!(
                (got - w).abs() <= 1e-10 * (1.0 + w.abs()),
                "{name} at {p:?}: compiled {got} vs interpreter {w}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A module with one kernel `k` of the variable `x`, emitting the named scalars of `m`.
fn kernel_of(m: &Model, header: &str, names: &[&str]) -> Module {
    Module {
        header: header.into(),
        input_type: "In".into(),
        kernels: vec![Kernel {
            name: "k".into(),
            output_type: "K".into(),
            doc: header.into(),
            args: vec![m.variable("x").unwrap()],
            outputs: names
                .iter()
                .map(|n| (n.to_string(), m.scalar(n).unwrap()))
                .collect(),
            lanes: false,
            lanes_of: None,
        }],
    }
}

/// A module with one kernel `all` of the variables `x` and `y`, emitting `outputs`.
fn all_of(m: &Model, header: &str, outputs: &[(String, peristome_codegen::Id)]) -> Module {
    Module {
        header: header.into(),
        input_type: "Inputs".into(),
        kernels: vec![Kernel {
            name: "all".into(),
            output_type: "All".into(),
            doc: header.into(),
            args: vec![m.variable("x").unwrap(), m.variable("y").unwrap()],
            outputs: outputs.to_vec(),
            lanes: false,
            lanes_of: None,
        }],
    }
}

/// A model of variables x, y and the outputs `e0, e1, ...` = `exprs`, and the emitted code of
/// one kernel `all(inp, x, y)` of them all.
fn kernel_of_exprs(
    header: &str,
    exprs: &[&str],
) -> (Model, Vec<(String, peristome_codegen::Id)>, String) {
    let mut src = String::from("let x = variable();\nlet y = variable();\n");
    for (i, e) in exprs.iter().enumerate() {
        src.push_str(&format!("let e{i} = {e};\n"));
    }
    let m = Model::parse(&src, header).expect("parses without panicking");
    let outputs: Vec<_> = (0..exprs.len())
        .map(|i| (format!("e{i}"), m.scalar(&format!("e{i}")).unwrap()))
        .collect();
    let module = all_of(&m, header, &outputs);
    let code = emit(&m.graph, &module).expect("emits").code;
    (m, outputs, code)
}

/// Compiles `source` (a program with `main`) with rustc in a fresh directory and returns the
/// directory and the binary.
fn compile(tag: &str, source: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    compile_with(tag, source, &[])
}

/// [`compile`] with extra rustc flags.
fn compile_with(
    tag: &str,
    source: &str,
    flags: &[&str],
) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("peristome-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("main.rs"), source).unwrap();
    let status = Command::new(rustc())
        .args(flags)
        .args(["--edition", "2021", "-O", "-o"])
        .arg(dir.join("bin"))
        .arg(dir.join("main.rs"))
        .status()
        .expect("rustc runs");
    assert!(status.success(), "emitted code did not compile:\n{source}");
    let bin = dir.join("bin");
    (dir, bin)
}

/// The compiler: `$RUSTC`, else the `rustc` beside the `cargo` running the tests, else PATH's.
fn rustc() -> std::path::PathBuf {
    if let Some(r) = std::env::var_os("RUSTC") {
        return r.into();
    }
    if let Some(cargo) = std::env::var_os("CARGO") {
        let sibling = std::path::Path::new(&cargo).with_file_name("rustc");
        if sibling.exists() {
            return sibling;
        }
    }
    "rustc".into()
}

/// The value of `name: value` in a `Debug`-printed struct.
fn field(text: &str, name: &str) -> f64 {
    let key = format!("{name}: ");
    let start = text
        .find(&key)
        .unwrap_or_else(|| panic!("{name} missing in {text}"))
        + key.len();
    let rest = &text[start..];
    let end = rest.find([',', ' ', '}']).unwrap_or(rest.len());
    match &rest[..end] {
        "NaN" => f64::NAN,
        "inf" => f64::INFINITY,
        "-inf" => f64::NEG_INFINITY,
        v => v.parse().unwrap(),
    }
}

#[test]
fn emission_is_deterministic() {
    let exprs = random_exprs(12);
    let (m1, module1) = module(&exprs);
    let (m2, module2) = module(&exprs);
    let a = emit(&m1.graph, &module1).unwrap().code;
    let b = emit(&m2.graph, &module2).unwrap().code;
    assert_eq!(a, b);
}

#[test]
fn common_subexpressions_are_computed_once() {
    let src = "let x = variable();\nlet a = parameter();\nlet s = sin(x * a);\nlet p = s * s + 1.0;\nlet q = s * x;";
    let m = Model::parse(src, "cse").unwrap();
    let module = kernel_of(&m, "cse", &["p", "q"]);
    let e = emit(&m.graph, &module).unwrap();
    assert_eq!(e.code.matches("lanes.sin_cos(").count(), 1, "{}", e.code);
    assert!(!e.code.contains(".sin()"), "{}", e.code);
    // x*a, sin, s^2 (1 pow), +1, s*x
    let count = &e.reports[0].1;
    assert_eq!(
        (count.muls, count.pows, count.adds, count.calls["sin"]),
        (2, 1, 1, 1)
    );
    assert_eq!(count.total(), 5);
}

#[test]
fn integer_powers_become_products() {
    let src = "let x = variable();\nlet p = x.powi(3) + x.powi(4) + x.powi(-2) + sqrt(x).powi(3);";
    let m = Model::parse(src, "pow").unwrap();
    let module = kernel_of(&m, "pow", &["p"]);
    let code = emit(&m.graph, &module).unwrap().code;
    assert!(
        !code.contains(".powi(") && !code.contains("powi::powi(") && !code.contains(".powf("),
        "{code}"
    );
    assert!(code.contains(".sqrt()"), "{code}");
    assert!(
        code.starts_with("// pow\n// Do not edit by hand."),
        "{code}"
    );
}

/// Constants that do not fold (their value is not finite) and folds that would overflow: the
/// generator must not panic, the emitted code must compile, and it must agree with the
/// interpreter (NaN where the interpreter gives NaN).
#[test]
fn unfoldable_and_overflowing_constants_compile_and_agree() {
    let exprs = [
        "ln(0.0) + x",
        "asin(2.0) * x",
        "exp(1000.0) - x",
        "sqrt(-2.0) + x",
        "powf(10.0, 400.0) * x",
        "1e308 * x + 1e308 * x",
        "1e308 + 1e308 + x",
        "1e300 * (1e300 * x + 1e300 * x * x)",
        "1e-300 * x + 1e-300 * y + 1e300 * x * y",
        "1e200 * 1e200 * powf(2.0, x) * powf(2.0, -x)",
    ];
    let (m, outputs, code) = kernel_of_exprs("constants", &exprs);
    let (x, y) = (m.variable("x").unwrap(), m.variable("y").unwrap());
    let main = format!(
        "{code}\nfn main() {{ println!(\"{{:?}}\", all(&Inputs::default(), 0.5, 0.25)); }}\n"
    );
    let (dir, bin) = compile("const", &main);
    let out = String::from_utf8(Command::new(&bin).output().unwrap().stdout).unwrap();
    let mut env = Env::new(&m.graph);
    env.set(x, 0.5).set(y, 0.25);
    for (name, id) in &outputs {
        let want = m.graph.eval(*id, &env);
        let got = field(&out, name);
        let same = (got.is_nan() && want.is_nan())
            || got == want
            || (got - want).abs() <= 1e-12 * want.abs();
        assert!(same, "{name}: compiled {got} vs interpreter {want}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn powers_of_integer_parameters_use_powi_and_share_one_call() {
    let src = "let x = variable();\nlet a = parameter();\nlet m = integer_parameter();\nlet p = x.powf(m) + x.powf(m - 1.0) + x.powf(m - 2.0) + x.powf(a);";
    let m = Model::parse(src, "powi").unwrap();
    let module = kernel_of(&m, "powi", &["p"]);
    let code = emit(&m.graph, &module).unwrap().code;
    assert_eq!(
        code.matches(" as i32)").count(),
        1,
        "one powi for m, m-1, m-2:\n{code}"
    );
    assert_eq!(
        code.matches(".powf(").count(),
        1,
        "one powf for the real exponent:\n{code}"
    );
}

#[test]
fn sines_and_cosines_are_batched_by_nesting_depth_and_agree() {
    // sin and cos of x share a lane; sin(a x) takes a second lane; sin(cos(x) + a) needs cos(x)
    // first, so it goes in a second batch; exp(sin(x)) reads the first batch's result.
    let src = "let x = variable();\nlet y = variable();\nlet a = parameter();\n\
               let p = sin(x) * cos(x) + sin(a * x);\n\
               let q = sin(cos(x) + a) + exp(sin(x));\n\
               let r = cos(y) * y;";
    let m = Model::parse(src, "batches").unwrap();
    let (x, y) = (m.variable("x").unwrap(), m.variable("y").unwrap());
    let names = ["p", "q", "r"];
    let outputs: Vec<_> = names
        .iter()
        .map(|n| (n.to_string(), m.scalar(n).unwrap()))
        .collect();
    let module = all_of(&m, "batches", &outputs);
    let code = emit(&m.graph, &module).expect("emits").code;
    assert_eq!(code.matches("lanes.sin_cos(").count(), 2, "{code}");
    assert!(
        code.contains("let (sin0, cos0) = lanes.sin_cos(["),
        "{code}"
    );
    assert!(code.contains("let (sin1, _) = lanes.sin_cos(["), "{code}");
    assert!(
        !code.contains(".sin()") && !code.contains(".cos()"),
        "{code}"
    );
    let first = code.lines().find(|l| l.contains("sin0, cos0")).unwrap();
    assert_eq!(
        first.matches(',').count(),
        3,
        "three lanes, x, a x and y: {first}"
    );
    let main = format!(
        "{code}\nfn main() {{ println!(\"{{:?}}\", all(&Inputs {{ a: 0.7 }}, 1.3, -0.4)); }}\n"
    );
    let (dir, bin) = compile("batches", &main);
    let out = String::from_utf8(Command::new(&bin).output().unwrap().stdout).unwrap();
    let mut env = Env::new(&m.graph);
    env.set(x, 1.3)
        .set(y, -0.4)
        .set(m.graph.symbol_named("a").unwrap(), 0.7);
    for (name, id) in &outputs {
        let want = m.graph.eval(*id, &env);
        let got = field(&out, name);
        assert!(
            (got - want).abs() <= 4e-16 * want.abs().max(1.0),
            "{name}: compiled {got} vs interpreter {want}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Differences whose sign the lowering moves (`a - b` and `b - a` share one subtraction; even
/// powers drop the sign) under odd powers, products, quotients and functions, compiled and
/// compared with the interpreter; at x = y also the sign of the exact zero (signum, atan2 and
/// 1/0 see it).
#[test]
fn moved_signs_of_differences_keep_the_values() {
    let exprs = [
        "y - x",
        "x + 2.0 * (x - y).powi(3)",
        "(y - x).powi(3) * x",
        "(x - y).powi(2) * (y - x) + (y - x).powi(5)",
        "(x - y).powi(-3) + (y - x).powi(-2)",
        "sin(x - y) * (y - x)",
        "exp(y - x) - (x - y) / 3.0",
        "signum(x - y)",
        "atan2(x - y, -1.0)",
        "1.0 / (x - y)",
    ];
    let (m, outputs, code) = kernel_of_exprs("signs", &exprs);
    let (x, y) = (m.variable("x").unwrap(), m.variable("y").unwrap());
    let main = format!(
        "{code}\nfn main() {{\n let v: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();\n println!(\"{{:?}}\", all(&Inputs::default(), v[0], v[1]));\n}}\n"
    );
    let (dir, bin) = compile("signs", &main);
    for (px, py) in [(0.5, 0.25), (0.3, 1.7), (0.5, 0.5)] {
        let out = Command::new(&bin)
            .args([px.to_string(), py.to_string()])
            .output()
            .unwrap();
        let out = String::from_utf8(out.stdout).unwrap();
        let mut env = Env::new(&m.graph);
        env.set(x, px).set(y, py);
        for ((name, id), text) in outputs.iter().zip(exprs) {
            let want = m.graph.eval(*id, &env);
            let got = field(&out, name);
            let same = got.to_bits() == want.to_bits()
                || (got - want).abs() <= 1e-12 * want.abs() && got.signum() == want.signum();
            assert!(
                same,
                "{text} at ({px}, {py}): compiled {got:e}, interpreter {want:e}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
