//! Table-driven checks of canonical forms, derivatives and simplification, in text form.

use crate::common;
use common::{check_same, check_text};

macro_rules! same {
    ($($name:ident: $lhs:expr => $rhs:expr,)*) => {
        $( #[test] fn $name() { check_same($lhs, $rhs); } )*
    };
}

macro_rules! text {
    ($($name:ident: $lhs:expr => $rhs:expr,)*) => {
        $( #[test] fn $name() { check_text($lhs, $rhs); } )*
    };
}

// Canonical forms: equal expressions get equal ids.
same! {
    commutative_sum: "a + b" => "b + a",
    commutative_product: "a * b * c" => "c * (b * a)",
    folds_constants: "2 + 3 * 4" => "14",
    collects_like_terms: "2 * x + 3 * x" => "5 * x",
    cancels_terms: "x - x" => "0",
    cancels_factors: "x / x" => "1",
    collects_powers: "x * x * x" => "x.powi(3)",
    adds_symbolic_exponents: "x.powf(a) * x.powf(b)" => "x.powf(a + b)",
    merges_exponentials: "exp(a) * exp(b)" => "exp(a + b)",
    exp_of_sum_cancels: "exp(a) * exp(-a)" => "1",
    power_of_power: "x.powi(2).powi(3)" => "x.powi(6)",
    sqrt_squared: "sqrt(x).powi(2)" => "x",
    power_of_product: "(a * x).powi(2)" => "a.powi(2) * x.powi(2)",
    exp_power: "exp(x).powi(2)" => "exp(2 * x)",
    negation_twice: "-(-x)" => "x",
    division_by_constant: "x / 4" => "0.25 * x",
    pythagoras: "sin(x).powi(2) + cos(x).powi(2)" => "1",
    pythagoras_with_coefficient: "3 * sin(x).powi(2) + 3 * cos(x).powi(2)" => "3",
    pythagoras_unequal_coefficients: "3 * sin(x).powi(2) + 2 * cos(x).powi(2)" => "2 + sin(x).powi(2)",
    pythagoras_with_factor: "a * b * sin(x + y).powi(2) + a * b * cos(x + y).powi(2)" => "a * b",
    pythagoras_higher_power: "sin(x).powi(4) + sin(x).powi(2) * cos(x).powi(2)" => "sin(x).powi(2)",
    // A model's formulas contract the angle-addition identities (derivatives do not).
    angle_sum_of_a_cosine: "cos(x) * cos(y) - sin(x) * sin(y)" => "cos(x + y)",
    angle_difference_of_a_cosine: "cos(x) * cos(y) + sin(y) * sin(x)" => "cos(x - y)",
    angle_sum_of_a_sine: "sin(x) * cos(y) + cos(x) * sin(y)" => "sin(x + y)",
    angle_difference_of_a_sine: "sin(x) * cos(y) - cos(x) * sin(y)" => "sin(x - y)",
    angle_sum_with_a_factor: "b + 3 * a * cos(x) * cos(y) - 3 * a * sin(x) * sin(y)" => "b + 3 * a * cos(x + y)",
    angle_sum_of_sums: "cos(x + u) * cos(y) - sin(x + u) * sin(y)" => "cos(x + y + u)",
    angle_sum_of_functions: "a * cos(u) * cos(w) - a * sin(w) * sin(u)" => "a * cos(u + w)",
    exp_ln: "exp(ln(x))" => "x",
    ln_exp: "ln(exp(x))" => "x",
    constant_function: "cos(0)" => "1",
    pi_constant: "sin(PI / 2)" => "1",
    std_path_constant: "std::f64::consts::PI" => "PI",
    // Regressions from review: symbolic exponents must cancel for factoring to terminate.
    symbolic_exponent_cancels: "y.powf(a - 1) / y.powf(a - 1)" => "1",
    number_spreads_over_sum: "-(a - 1)" => "1 - a",
}

// Derivatives.
same! {
    d_constant: "diff(3, x)" => "0",
    d_variable: "diff(x, x)" => "1",
    d_other_variable: "diff(y, x)" => "0",
    d_parameter: "diff(a, x)" => "0",
    d_power: "diff(x.powi(3), x)" => "3 * x.powi(2)",
    d_negative_power: "diff(1 / x, x)" => "-1 / x.powi(2)",
    d_sqrt: "diff(sqrt(x), x)" => "0.5 / sqrt(x)",
    d_product: "diff(x * y, x)" => "y",
    d_sin: "diff(sin(a * x), x)" => "a * cos(a * x)",
    d_cos: "diff(cos(x), x)" => "-sin(x)",
    d_tan: "diff(tan(x), x)" => "1 / cos(x).powi(2)",
    d_exp: "diff(exp(a * x), x)" => "a * exp(a * x)",
    d_ln: "diff(ln(x), x)" => "1 / x",
    d_atan: "diff(atan(x), x)" => "1 / (1 + x * x)",
    d_asin: "diff(asin(x), x)" => "1 / sqrt(1 - x * x)",
    d_acos: "diff(acos(x), x)" => "-1 / sqrt(1 - x * x)",
    d_sinh: "diff(sinh(x), x)" => "cosh(x)",
    d_cosh: "diff(cosh(x), x)" => "sinh(x)",
    d_tanh: "diff(tanh(x), x)" => "1 / cosh(x).powi(2)",
    d_abs: "diff(abs(x), x)" => "signum(x)",
    d_atan2: "diff(atan2(y, x), x)" => "-y / (x * x + y * y)",
    d_general_power: "diff(x.powf(y), y)" => "x.powf(y) * ln(x)",
    d_symbolic_constant_exponent: "diff(x.powf(a), x)" => "a * x.powf(a - 1)",
    d_integral_rule: "diff(l, x)" => "a * u",
    d_chain_through_integral: "diff(sin(b * l), x)" => "b * cos(b * l) * a * u",
    d_integral_other_variable: "diff(l, y)" => "0",
    d_declared_derivative: "diff(q, x)" => "2 * a * x + cos(x)",
    d_declared_second_derivative: "diff(diff(q, x), x)" => "2 * a - sin(x)",
    d_declared_other_variable: "diff(q * y, y)" => "q",
    d_jet: "diff(u, x)" => "diff(u, x)",
    d_jet_second: "diff(diff(u, x), x)" => "diff(diff(u, x) + 5 * y, x)",
    d_jet_other_variable: "diff(u, y)" => "0",
    d_chain_through_jet: "diff(sin(u), x)" => "cos(u) * diff(u, x)",
    d_product_of_jets: "diff(u * w, x)" => "diff(u, x) * w + u * diff(w, x)",
    d_exp_jet: "diff(exp(u * y), x)" => "y * diff(u, x) * exp(u * y)",
    d_linear: "diff(3 * x + 2 * y + 7, x)" => "3",
    d_mixed_partials_commute: "diff(diff(sin(x * y) * u, x), y)" => "diff(diff(sin(x * y) * u, y), x)",
    d_quotient: "diff(u / w, x)" => "diff(u, x) / w - u * diff(w, x) / w.powi(2)",
}

#[test]
fn factoring_symbolic_powers_terminates() {
    let (mut m, ids) = common::parse_all(&[
        "x * y.powf(a - 1) + a * y.powf(a - 1)",
        "y.powf(a - 1) * (x + a)",
    ]);
    let terms = match m.graph.node(ids[0]).clone() {
        peristome_codegen::Node::Add(ts) => ts.to_vec(),
        other => panic!("not a sum: {other:?}"),
    };
    let factored = peristome_codegen::factor_sum(&mut m.graph, terms);
    assert_eq!(factored, ids[1], "{}", m.graph.show(factored));
}

// Simplification by op count, printed.
text! {
    t_pythagoras_in_square_sum: "(a * cos(x) - b * sin(x)).powi(2) + (a * sin(x) + b * cos(x)).powi(2)" => "a^2 + b^2",
    t_rotation_norm: "(sin(y) * (a * cos(x) - b * sin(x))).powi(2) + (cos(y) * (a * cos(x) - b * sin(x))).powi(2) + (a * sin(x) + b * cos(x)).powi(2)" => "a^2 + b^2",
    t_difference_prints_minus: "a - 2 * b * x" => "a - 2*x*b",
    t_keeps_compact_square: "(a + b).powi(2)" => "(a + b)^2",
    t_cancels_after_expansion: "(x + 1) * (x - 1) - x * x" => "-1",
    t_expanded_when_cheaper: "a * (x + y) - a * y" => "x*a",
}

#[test]
fn angle_sums_contract_only_with_matching_coefficients_and_plain_factors() {
    // Unequal coefficients, a power where a plain sine stands, one angle twice: left alone
    // (each is then a different node from the contracted form).
    for (kept, contracted) in [
        ("cos(x) * cos(y) - 2 * sin(x) * sin(y)", "cos(x + y)"),
        ("cos(x) * cos(y) - sin(x).powi(2) * sin(y)", "cos(x + y)"),
        ("cos(x) * cos(x) - sin(x) * sin(x)", "cos(2 * x)"),
    ] {
        let (m, ids) = common::parse_all(&[kept, contracted]);
        assert_ne!(ids[0], ids[1], "{kept} became {}", m.graph.show(ids[0]));
        assert!(
            matches!(m.graph.node(ids[0]), peristome_codegen::Node::Add(_)),
            "{kept} is still a sum: {}",
            m.graph.show(ids[0])
        );
    }
}

/// Operations (sympy style) of lowering `exprs` together into one program.
fn ops_together(exprs: &[&str]) -> usize {
    let (m, ids) = common::parse_all(exprs);
    let mut p = peristome_codegen::Program::new();
    let roots: Vec<_> = ids.iter().map(|&id| p.lower(&m.graph, id)).collect();
    p.count(&roots).total()
}

#[test]
fn a_difference_and_its_negation_share_one_subtraction() {
    // (a - b) x + c and (b - a) y + c: one subtraction, two products, an addition and a
    // subtraction; signing each difference by its own first term would need two subtractions.
    assert_eq!(ops_together(&["c + (a - b) * x", "c + (b - a) * y"]), 5);
    // A square does not care about the sign of its base: no negation.
    assert_eq!(ops_together(&["(b - a).powi(2) + (a - b) * x"]), 4);
    // A difference whose sign nothing absorbs is computed the other way round, not negated.
    assert_eq!(ops_together(&["a", "b - a"]), 1);
    assert_eq!(ops_together(&["a", "sin(b - a)"]), 2);
}
