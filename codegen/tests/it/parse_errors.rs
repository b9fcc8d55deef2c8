//! Bad model files: every mistake gets a line, a column and a sentence; nothing panics.

use peristome_codegen::Model;
use proptest::prelude::*;

/// Parses `src` and checks the error's position and wording.
fn check(src: &str, line: usize, column: usize, fragment: &str) {
    let e = Model::parse(src, "bad.model").expect_err(src);
    assert!(
        e.message.contains(fragment),
        "for `{src}` expected a message with `{fragment}`, got `{e}`"
    );
    assert_eq!(
        (e.line, e.column),
        (line, column),
        "position for `{src}`: {e}"
    );
    assert!(e
        .to_string()
        .starts_with(&format!("bad.model:{line}:{column}: ")));
}

const X: &str = "let x = variable();\n";

#[test]
fn error_table() {
    let cases: &[(&str, usize, usize, &str)] = &[
        ("let a = b;", 1, 9, "unknown name `b`: define it first, e.g. `let b = parameter();`"),
        ("let a = e_z;", 1, 9, "unknown name `e_z`: define it first, e.g. `let e_z = fixed(a, b, c);`"),
        ("let x = variable();\nlet y = foo(x);", 2, 9, "unknown function `foo`"),
        ("let x = variable();\nlet y = sin(x, x);", 2, 9, "`sin` takes 1 argument, found 2"),
        ("let x = variable();\nlet y = x.powi(2, 3);", 2, 9, "`powi` takes 2 arguments, found 3"),
        ("let x = variable();\nlet y = x.powi(x);", 2, 16, "integer constant exponent"),
        ("let x = variable();\nlet x = parameter();", 2, 5, "already defined on line 1"),
        ("let p = parameter();\nlet q = diff(p, p);", 2, 17, "expected an independent variable"),
        ("let x = variable();\nlet v = vector(x, x, x);", 2, 9, "vectors need a frame"),
        ("let x = variable();\n  let y = x ^ 2;", 2, 13, "`^` is not a power"),
        ("let x = variable();\nlet y = x % 2.0;", 2, 11, "unsupported operator"),
        ("let x = variable();\nlet y = [x];", 2, 9, "unsupported expression"),
        ("let x = variable();\nx + 1.0;", 2, 1, "expected a `let"),
        ("let x = variable()", 1, 19, "not valid model syntax"),
        ("let x = variable() // the rim\n// more\n", 1, 19, "not valid model syntax"),
        ("let x = variable() // the rim\n\nlet y = x;", 1, 19, "not valid model syntax: expected `;`"),
        ("let x = variable();\nlet y = (x + ;", 2, 9, "this `(` is never closed"),
        ("let s = variable();\nlet k = function(s);\nlet [T, N, B] = frame(s, [[0.0, k, 0.0], [-k, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet e_y = fixed(1.0, 0.0, 0.0);", 4, 11, "`e_y` is declared not to change, but with these components it turns with the frame (its N component"),
        ("let x = variable();\nlet y = sin(x));", 2, 15, "`)` closes nothing"),
        ("let x = variable();\nlet y = [x, (x];", 2, 15, "`]` does not close the `(` opened at line 2, column 13"),
        ("let x = variable(); // (\n/* [ /* ( */ { */ let y = (x;", 2, 27, "this `(` is never closed"),
        ("let x = variable();\nlet y: f64 = x;", 2, 6, "type annotations are not allowed"),
        ("let x = variable();\nlet y = 1.0 + variable();", 2, 15, "declares a symbol"),
        ("let sin = parameter();", 1, 5, "built-in name"),
        ("let v3 = parameter();", 1, 5, "reserved for generated code"),
        ("let sin0 = variable();", 1, 5, "reserved for generated code"),
        ("let lanes = variable();", 1, 5, "reserved for generated code"),
        ("let cos12 = parameter();", 1, 5, "reserved for generated code"),
        ("let _s = variable();", 1, 5, "names starting with `_` are reserved"),
        ("let r0_d1 = parameter();", 1, 5, "derivatives of declared functions"),
        ("let x = variable();\nlet y = 2u8 * x;", 2, 9, "unsupported literal suffix"),
        ("let x = variable();\nlet y = 1e999 * x;", 2, 9, "not a finite f64"),
        ("let x = variable();\nlet f = function(x, x);", 2, 9, "`function` takes 1 argument"),
        ("let x = variable();\nlet f = function(2.0);", 2, 18, "expected an independent variable"),
        ("let x = variable();\nlet [T, N] = frame(x, [[0.0]]);", 2, 5, "exactly three vectors"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0]]);", 2, 26, "3x3 array"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet w = T * N;", 3, 11, "cannot multiply two vectors"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet w = sin(T);", 3, 13, "expected a scalar here, found a vector"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet w = dot(T, 1.0);", 3, 16, "expected a vector here, found a scalar"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet w = T + 1.0;", 3, 11, "cannot add or subtract a scalar and a vector"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet [U, V, W] = frame(x, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);", 3, 17, "at most one frame"),
        ("let x = variable();\nlet y = std::f64::consts::NOPE;", 2, 9, "unknown path"),
        ("let x = variable();\nlet y = !x;", 2, 9, "only unary minus"),
        ("let y;", 1, 1, "needs a value"),
        ("let x = variable();\nlet y = variable();\nlet q = with_derivative(x, x * y, y);", 3, 9, "changes with `y`"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet R = with_derivative(x, vector(x, 0.0, 0.0), T);", 3, 9, "the N component is constant"),
        ("let x = variable();\nlet [T, N, B] = frame(x, [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet R = with_derivative(x, x, T);", 3, 9, "both be scalars or both be vectors"),
        ("let (a, b) = (1.0, 2.0);", 1, 5, "expected a plain name"),
    ];
    for &(src, line, column, fragment) in cases {
        check(src, line, column, fragment);
    }
}

#[test]
fn an_alias_of_a_variable_is_not_a_second_variable() {
    let m = Model::parse(
        "let s = variable();\nlet u = s;\nlet y = u * 2.0;",
        "alias.model",
    )
    .unwrap();
    assert_eq!(m.variables().len(), 1);
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let deep = format!("{X}let y = {}x{};", "(".repeat(5000), ")".repeat(5000));
    let e = Model::parse(&deep, "deep.model").unwrap_err();
    assert!(e.message.contains("nest deeper"), "{e}");
    let chain = format!("{X}let y = x{};", ".sin()".repeat(2000));
    let e = Model::parse(&chain, "chain.model").unwrap_err();
    assert!(e.message.contains("nests deeper"), "{e}");
    // Long flat sums are fine.
    let sum = format!("{X}let y = x{};", " + x * 2.0".repeat(3000));
    assert!(Model::parse(&sum, "sum.model").is_ok());
}

const TOKENS: &[&str] = &[
    "let ",
    "x",
    "y",
    " = ",
    "variable()",
    "parameter()",
    "function(x)",
    ";",
    "\n",
    "(",
    ")",
    "[",
    "]",
    "+",
    "-",
    "*",
    "/",
    "1.0",
    "2",
    "sin",
    "powi",
    ".",
    ",",
    "frame",
    "diff",
    "vector",
    "fixed",
    "^",
    "let [T, N, B] = ",
    "T",
    "\"",
    "'",
    "{",
    "}",
    "#",
    "::",
    "PI",
    "1e400",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random text never panics the parser.
    #[test]
    fn random_text_never_panics(src in "\\PC{0,120}") {
        let _ = Model::parse(&src, "fuzz.model");
    }

    /// Random soups of model-language tokens never panic the parser; errors carry a position.
    #[test]
    fn random_token_soup_never_panics(parts in proptest::collection::vec(proptest::sample::select(TOKENS), 0..60)) {
        let src: String = format!("{X}{}", parts.concat());
        if let Err(e) = Model::parse(&src, "fuzz.model") {
            prop_assert!(e.line >= 1 && e.column >= 1);
            prop_assert!(!e.message.is_empty());
        }
    }
}

#[test]
fn duplicate_output_names_are_an_error_not_bad_code() {
    let src = "let s = variable();\nlet t = variable();\nlet [T, N, B] = frame(s, [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);\nlet P = s * T;\nlet P_T = t;";
    let e = peristome_codegen::bindings_module(src, "dup.model")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "dup.model: two outputs of kernel `bindings` are both named `P_T`"
    );
}
