//! The model language: Rust-expression syntax parsed with `syn` into a [`Model`].
//!
//! A model file is a sequence of `let` statements:
//!
//! ```text
//! let s = variable();                 // an independent variable
//! let g = parameter();                // a runtime constant
//! let m = integer_parameter();        // a runtime constant that is a whole number
//! let r0 = function(s);               // a declared function of s; diff gives r0', r0'', ...
//! let lambda = integral(s, alpha);    // a symbol with lambda' = alpha
//! let [T, N, B] = frame(s, [[0.0, k, 0.0], [-k, 0.0, 0.0], [0.0, 0.0, 0.0]]);
//! let e_z = fixed(a, b, c);           // a constant direction by its frame components
//! let R = with_derivative(s, value, alpha * T); // a function of s with a declared derivative
//! let P = R + rho * cos(theta) * N;   // any scalar or vector expression
//! ```
//!
//! Expressions use `+ - * /`, unary minus, parentheses, number literals, the constants `PI`,
//! `TAU`, `E` (also as `std::f64::consts::PI`), the functions `sin cos tan exp ln sqrt abs asin
//! acos atan atan2 sinh cosh tanh signum powi powf` (as calls or as methods: `x.sin()`,
//! `x.powi(2)`), and `diff(e, var)`, `vector(a, b, c)`, `dot(u, v)`, `cross(u, v)`, `norm(u)`.

use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, Pat, Stmt, UnOp};

use crate::expr::frame::{Frame, Vector};
use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, SymId};
use crate::expr::symbol::SymbolKind;
use crate::front::model::{Binding, BindingKind, Model, Value};

/// Deepest bracket nesting accepted before parsing (protects the parser's stack).
const MAX_BRACKET_DEPTH: usize = 96;
/// Deepest expression nesting accepted while building the graph.
const MAX_EXPR_DEPTH: usize = 400;

/// A model file that could not be read, with the position of the problem.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}")]
pub struct ParseError {
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    pub message: String,
}

/// An error before its file name is known.
struct Located {
    line: usize,
    column: usize,
    message: String,
}

type Result<T> = std::result::Result<T, Located>;

/// An error at `span` (of the wrapped source, whose first line is the opening brace).
fn at(span: Span, message: impl Into<String>) -> Located {
    let start = span.start();
    Located {
        line: start.line.saturating_sub(1).max(1),
        column: start.column + 1,
        message: message.into(),
    }
}

/// An error just after the last character of `src` that is not white space.
fn end_of(src: &str, message: String) -> Located {
    let content = src.trim_end();
    let line = content.lines().count().max(1);
    let column = content.lines().last().map_or(0, |l| l.chars().count()) + 1;
    Located {
        line,
        column,
        message,
    }
}

const DECLARATIONS: [&str; 8] = [
    "variable",
    "parameter",
    "integer_parameter",
    "function",
    "integral",
    "frame",
    "fixed",
    "with_derivative",
];
const VECTOR_BUILTINS: [&str; 4] = ["vector", "dot", "cross", "norm"];
const OTHER_BUILTINS: [&str; 4] = ["diff", "sqrt", "powi", "powf"];

fn constant(name: &str) -> Option<f64> {
    use std::f64::consts;
    Some(match name {
        "PI" => consts::PI,
        "TAU" => consts::TAU,
        "E" => consts::E,
        "FRAC_PI_2" => consts::FRAC_PI_2,
        "FRAC_PI_4" => consts::FRAC_PI_4,
        "SQRT_2" => consts::SQRT_2,
        "LN_2" => consts::LN_2,
        _ => return None,
    })
}

fn reserved(name: &str) -> Option<String> {
    if DECLARATIONS.contains(&name)
        || VECTOR_BUILTINS.contains(&name)
        || OTHER_BUILTINS.contains(&name)
        || Func::from_name(name).is_some()
        || constant(name).is_some()
    {
        return Some(format!(
            "`{name}` is a built-in name and cannot be redefined"
        ));
    }
    let digits_after = |prefix: &str| {
        name.strip_prefix(prefix)
            .is_some_and(|rest| !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit()))
    };
    if name.starts_with('_') {
        return Some(format!(
            "`{name}`: names starting with `_` are reserved for generated code"
        ));
    }
    // `v<n>` name values, `sin<n>` and `cos<n>` the batched sines and cosines of a kernel,
    // `inp` its inputs and `lanes` who computes its sines.
    if name == "inp"
        || name == "lanes"
        || digits_after("v")
        || digits_after("sin")
        || digits_after("cos")
    {
        return Some(format!(
            "`{name}` is reserved for generated code; choose another name"
        ));
    }
    if let Some(i) = name.rfind("_d") {
        if digits_after(&name[..i + 2]) {
            return Some(format!(
                "`{name}` is reserved: names ending in `_d<number>` denote derivatives of declared functions"
            ));
        }
    }
    if name.starts_with("r#") {
        return Some(format!("raw identifier `{name}` is not allowed"));
    }
    None
}

/// Deepest nesting of `()[]{}` in `src`, with the position where it is first exceeded.
fn check_brackets(src: &str) -> std::result::Result<(), Located> {
    let mut depth = 0usize;
    let (mut line, mut column) = (1usize, 1usize);
    for ch in src.chars() {
        match ch {
            '(' | '[' | '{' => {
                depth += 1;
                if depth > MAX_BRACKET_DEPTH {
                    return Err(Located {
                        line,
                        column,
                        message: format!(
                            "brackets nest deeper than {MAX_BRACKET_DEPTH} levels; use `let` bindings"
                        ),
                    });
                }
            }
            ')' | ']' | '}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        if ch == '\n' {
            line += 1;
            column = 1;
        } else {
            column += 1;
        }
    }
    Ok(())
}

impl Model {
    /// Parses a model file; `file` names it in error messages.
    pub fn parse(src: &str, file: &str) -> std::result::Result<Model, ParseError> {
        let located = |e: Located| ParseError {
            file: file.to_string(),
            line: e.line,
            column: e.column,
            message: e.message,
        };
        check_brackets(src).map_err(located)?;
        // syn parses, and drops, nested expressions recursively: give it a stack of its own so
        // that a pathological file is an error message, never a stack overflow.
        std::thread::scope(|scope| {
            std::thread::Builder::new()
                .name("model-parser".into())
                .stack_size(PARSER_STACK)
                .spawn_scoped(scope, || parse_statements(src))
                .map_err(|e| Located {
                    line: 1,
                    column: 1,
                    message: format!("could not start the parser: {e}"),
                })
                .and_then(|handle| {
                    handle.join().unwrap_or_else(|_| {
                        Err(Located {
                            line: 1,
                            column: 1,
                            message:
                                "internal error: the parser panicked (please report this file)"
                                    .into(),
                        })
                    })
                })
        })
        .map_err(located)
    }
}

/// Stack for the parser thread.
const PARSER_STACK: usize = 64 << 20;

fn parse_statements(src: &str) -> Result<Model> {
    // Wrapped in a block on lines of their own: spans are one line down (see `at`), and an
    // error at the closing brace means the file ended too early.
    let wrapped = format!("{{\n{src}\n}}");
    let block: syn::Block = syn::parse_str(&wrapped).map_err(|e| {
        let message = format!("not valid model syntax: {e}");
        let start = e.span().start();
        if start.line >= src.lines().count() + 2 || start.line == 0 {
            end_of(src, message)
        } else {
            at(e.span(), message)
        }
    })?;
    let stmts = block.stmts;
    let mut builder = Builder {
        model: Model {
            graph: Graph::new(),
            frame: None,
            bindings: Vec::new(),
        },
        depth: 0,
    };
    for stmt in &stmts {
        builder.statement(stmt)?;
    }
    Ok(builder.model)
}

struct Builder {
    model: Model,
    depth: usize,
}

impl Builder {
    fn g(&mut self) -> &mut Graph {
        &mut self.model.graph
    }

    fn statement(&mut self, stmt: &Stmt) -> Result<()> {
        let local = match stmt {
            Stmt::Local(local) => local,
            other => return Err(at(other.span(), "expected a `let NAME = ...;` statement")),
        };
        if !local.attrs.is_empty() {
            return Err(at(local.attrs[0].span(), "attributes are not allowed here"));
        }
        let Some(init) = &local.init else {
            return Err(at(local.span(), "a `let` needs a value: `let NAME = ...;`"));
        };
        if let Some((_, diverge)) = &init.diverge {
            return Err(at(
                diverge.span(),
                "`let ... else` is not part of the model language",
            ));
        }
        let line = local.let_token.span.start().line.saturating_sub(1).max(1);
        if let Pat::Slice(slice) = &local.pat {
            return self.frame_declaration(slice, &init.expr, line);
        }
        let (name, span) = binding_name(&local.pat)?;
        self.check_new_name(&name, span)?;
        let (value, kind) = match declaration_call(&init.expr) {
            Some((decl, call)) => (
                self.declaration(&name, decl, call)?,
                BindingKind::Declaration,
            ),
            None => (self.expr(&init.expr)?, BindingKind::Definition),
        };
        self.model.bindings.push(Binding {
            name,
            value,
            kind,
            line,
        });
        Ok(())
    }

    fn check_new_name(&self, name: &str, span: Span) -> Result<()> {
        if let Some(why) = reserved(name) {
            return Err(at(span, why));
        }
        if let Some(b) = self.model.get(name) {
            return Err(at(
                span,
                format!("`{name}` is already defined on line {}", b.line),
            ));
        }
        if self.model.graph.symbol_named(name).is_some() {
            return Err(at(span, format!("`{name}` is already a symbol name")));
        }
        Ok(())
    }

    fn declaration(&mut self, name: &str, decl: &str, call: &syn::ExprCall) -> Result<Value> {
        let args: Vec<&Expr> = call.args.iter().collect();
        let arity = |n: usize| -> Result<()> {
            if args.len() == n {
                Ok(())
            } else {
                Err(at(
                    call.span(),
                    format!(
                        "`{decl}` takes {n} argument{}, found {}",
                        plural(n),
                        args.len()
                    ),
                ))
            }
        };
        let value = match decl {
            "variable" => {
                arity(0)?;
                let s = self.g().variable(name);
                Value::Scalar(self.g().sym(s))
            }
            "integer_parameter" => {
                arity(0)?;
                let s = self.g().integer_parameter(name);
                Value::Scalar(self.g().sym(s))
            }
            "parameter" => {
                arity(0)?;
                let s = self.g().parameter(name);
                Value::Scalar(self.g().sym(s))
            }
            "function" => {
                arity(1)?;
                let of = self.variable_arg(args[0])?;
                let s = self.g().function(name, of);
                Value::Scalar(self.g().sym(s))
            }
            "integral" => {
                arity(2)?;
                let of = self.variable_arg(args[0])?;
                let derivative = self.scalar(args[1])?;
                let s = self.g().integral(name, of, derivative);
                Value::Scalar(self.g().sym(s))
            }
            "fixed" => {
                arity(3)?;
                let of = self.need_frame(call.span())?.var;
                let c = [
                    self.scalar(args[0])?,
                    self.scalar(args[1])?,
                    self.scalar(args[2])?,
                ];
                let zero = self.g().num(0.0);
                let value = Value::Vector(Vector::new(c));
                let derivative = Value::Vector(Vector::new([zero; 3]));
                self.with_derivative(name, of, value, derivative, call.span())?
            }
            "with_derivative" => {
                arity(3)?;
                let of = self.variable_arg(args[0])?;
                let value = self.expr(args[1])?;
                let derivative = self.expr(args[2])?;
                self.with_derivative(name, of, value, derivative, call.span())?
            }
            "frame" => {
                return Err(at(
                    call.span(),
                    "a frame binds three names: `let [T, N, B] = frame(s, rates);`",
                ))
            }
            _ => unreachable!("declaration names are listed in DECLARATIONS"),
        };
        Ok(value)
    }

    /// A function of `of` with a known value and a declared derivative; a vector becomes one
    /// defined symbol per non-constant component, with the frame rotation taken out of its rate.
    fn with_derivative(
        &mut self,
        name: &str,
        of: SymId,
        value: Value,
        derivative: Value,
        span: Span,
    ) -> Result<Value> {
        let parts: Vec<Id> = match value {
            Value::Scalar(v) => vec![v],
            Value::Vector(v) => v.c.to_vec(),
        };
        for &p in &parts {
            self.check_depends_only_on(p, of, span)?;
        }
        match (value, derivative) {
            (Value::Scalar(v), Value::Scalar(d)) => {
                let sym = self.g().defined(name, of, v);
                self.g().set_defined_derivative(sym, d);
                Ok(Value::Scalar(self.g().sym(sym)))
            }
            (Value::Vector(v), Value::Vector(d)) => {
                let frame = self.need_frame(span)?.clone();
                let mut atoms = v.c;
                let mut syms = [None; 3];
                for j in 0..3 {
                    if self.model.graph.as_num(v.c[j]).is_none() {
                        let label = format!("{name}.{}", frame.names[j]);
                        let sym = self.g().defined(&label, of, v.c[j]);
                        syms[j] = Some(sym);
                        atoms[j] = self.g().sym(sym);
                    }
                }
                let rotation = frame.rotation(self.g(), atoms, of);
                for j in 0..3 {
                    let rate = self.g().sub(d.c[j], rotation[j]);
                    match syms[j] {
                        Some(sym) => self.g().set_defined_derivative(sym, rate),
                        None => {
                            let rate = self.g().simplify(rate);
                            if self.model.graph.as_num(rate) != Some(0.0) {
                                return Err(at(
                                    span,
                                    format!(
                                        "the {} component is constant, but the declared derivative changes it",
                                        frame.names[j]
                                    ),
                                ));
                            }
                        }
                    }
                }
                Ok(Value::Vector(Vector::new(atoms)))
            }
            _ => Err(at(
                span,
                "the value and its derivative must both be scalars or both be vectors",
            )),
        }
    }

    /// Checks that `value` does not change with any variable other than `of`.
    fn check_depends_only_on(&mut self, value: Id, of: SymId, span: Span) -> Result<()> {
        for w in self.model.variables() {
            if w == of {
                continue;
            }
            let d = self.g().diff(value, w);
            let d = self.g().simplify(d);
            if self.model.graph.as_num(d) != Some(0.0) {
                let (a, b) = (
                    self.model.graph.symbol(of).name.clone(),
                    self.model.graph.symbol(w).name.clone(),
                );
                return Err(at(
                    span,
                    format!("this is declared a function of `{a}` only, but it changes with `{b}`"),
                ));
            }
        }
        Ok(())
    }

    fn frame_declaration(&mut self, slice: &syn::PatSlice, init: &Expr, line: usize) -> Result<()> {
        let Some(("frame", call)) = declaration_call(init) else {
            return Err(at(
                init.span(),
                "only `frame(VAR, RATES)` can be bound to `[E1, E2, E3]`",
            ));
        };
        if slice.elems.len() != 3 {
            return Err(at(
                slice.span(),
                "a frame has exactly three vectors: `[T, N, B]`",
            ));
        }
        if self.model.frame.is_some() {
            return Err(at(call.span(), "a model has at most one frame"));
        }
        let mut names = Vec::with_capacity(3);
        for p in &slice.elems {
            let (name, span) = binding_name(p)?;
            self.check_new_name(&name, span)?;
            if names.contains(&name) {
                return Err(at(span, format!("`{name}` appears twice in the frame")));
            }
            names.push(name);
        }
        if call.args.len() != 2 {
            return Err(at(
                call.span(),
                format!(
                    "`frame` takes 2 arguments (a variable and a 3x3 array of rates), found {}",
                    call.args.len()
                ),
            ));
        }
        let var = self.variable_arg(&call.args[0])?;
        let rows = array_elems(
            &call.args[1],
            3,
            "the rates must be a 3x3 array `[[..], [..], [..]]`",
        )?;
        let zero = self.g().num(0.0);
        let mut rates = [[zero; 3]; 3];
        for (i, row) in rows.iter().enumerate() {
            let entries = array_elems(row, 3, "each row of the rates must have three entries")?;
            for (j, e) in entries.iter().enumerate() {
                rates[i][j] = self.scalar(e)?;
            }
        }
        let names: [String; 3] = [names[0].clone(), names[1].clone(), names[2].clone()];
        let frame = Frame {
            names: names.clone(),
            var,
            rates,
        };
        if let Some((i, j)) = frame.antisymmetry_violation(self.g()) {
            return Err(at(
                call.args[1].span(),
                format!(
                    "the rates of an orthonormal frame must be antisymmetric, but rate[{i}][{j}] + rate[{j}][{i}] is not zero"
                ),
            ));
        }
        for (i, name) in names.iter().enumerate() {
            let v = frame.basis(self.g(), i);
            self.model.bindings.push(Binding {
                name: name.clone(),
                value: Value::Vector(v),
                kind: BindingKind::Declaration,
                line,
            });
        }
        self.model.frame = Some(frame);
        Ok(())
    }

    fn need_frame(&self, span: Span) -> Result<&Frame> {
        self.model.frame.as_ref().ok_or_else(|| {
            at(
                span,
                "vectors need a frame: declare one first with `let [T, N, B] = frame(s, rates);`",
            )
        })
    }

    fn variable_arg(&mut self, e: &Expr) -> Result<SymId> {
        let v = self.scalar(e)?;
        match self.model.graph.as_sym(v) {
            Some(s) if self.model.graph.symbol(s).kind == SymbolKind::Variable => Ok(s),
            _ => Err(at(
                e.span(),
                "expected an independent variable (declared with `variable()`)",
            )),
        }
    }

    fn scalar(&mut self, e: &Expr) -> Result<Id> {
        match self.expr(e)? {
            Value::Scalar(id) => Ok(id),
            Value::Vector(_) => Err(at(e.span(), "expected a scalar here, found a vector")),
        }
    }

    fn vector(&mut self, e: &Expr) -> Result<Vector> {
        match self.expr(e)? {
            Value::Vector(v) => Ok(v),
            Value::Scalar(_) => Err(at(e.span(), "expected a vector here, found a scalar")),
        }
    }

    fn expr(&mut self, e: &Expr) -> Result<Value> {
        self.depth += 1;
        if self.depth > MAX_EXPR_DEPTH {
            self.depth -= 1;
            return Err(at(
                e.span(),
                format!("expression nests deeper than {MAX_EXPR_DEPTH} levels; use `let` bindings"),
            ));
        }
        let r = self.expr_inner(e);
        self.depth -= 1;
        r
    }

    fn expr_inner(&mut self, e: &Expr) -> Result<Value> {
        match e {
            Expr::Lit(lit) => self.literal(&lit.lit).map(Value::Scalar),
            Expr::Paren(p) => self.expr(&p.expr),
            Expr::Group(g) => self.expr(&g.expr),
            Expr::Path(p) => self.path(p),
            Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => match self.expr(&u.expr)? {
                    Value::Scalar(a) => Ok(Value::Scalar(self.g().neg(a))),
                    Value::Vector(v) => {
                        let m1 = self.g().num(-1.0);
                        Ok(Value::Vector(self.g().vscale(m1, v)))
                    }
                },
                _ => Err(at(u.op.span(), "only unary minus is supported")),
            },
            Expr::Binary(b) => self.binary(b),
            Expr::Call(c) => self.call(c),
            Expr::MethodCall(m) => self.method(m),
            other => Err(at(
                other.span(),
                "unsupported expression: expected numbers, names, `+ - * /`, calls or method calls",
            )),
        }
    }

    fn literal(&mut self, lit: &Lit) -> Result<Id> {
        let (value, suffix) = match lit {
            Lit::Int(i) => (i.base10_digits().parse::<f64>().ok(), i.suffix()),
            Lit::Float(f) => (f.base10_digits().parse::<f64>().ok(), f.suffix()),
            other => return Err(at(other.span(), "expected a number")),
        };
        if !(suffix.is_empty() || suffix == "f64") {
            return Err(at(
                lit.span(),
                format!("unsupported literal suffix `{suffix}`; numbers are f64"),
            ));
        }
        value
            .and_then(|v| self.g().try_num(v))
            .ok_or_else(|| at(lit.span(), "number is not a finite f64"))
    }

    fn path(&mut self, p: &syn::ExprPath) -> Result<Value> {
        let segments: Vec<String> = p
            .path
            .segments
            .iter()
            .map(|s| s.ident.to_string())
            .collect();
        let last = segments.last().cloned().unwrap_or_default();
        if segments.len() > 1 {
            let prefix_ok = matches!(
                segments[..segments.len() - 1].join("::").as_str(),
                "std::f64::consts" | "core::f64::consts" | "f64::consts" | "consts"
            );
            return match constant(&last) {
                Some(c) if prefix_ok => Ok(Value::Scalar(self.g().num(c))),
                _ => Err(at(
                    p.span(),
                    format!("unknown path `{}`", segments.join("::")),
                )),
            };
        }
        if let Some(b) = self.model.get(&last) {
            return Ok(b.value);
        }
        if let Some(c) = constant(&last) {
            return Ok(Value::Scalar(self.g().num(c)));
        }
        Err(at(
            p.span(),
            format!("unknown name `{last}`: define it first, e.g. `let {last} = parameter();`"),
        ))
    }

    /// A chain of left-associative operators (`a + b - c + ...`) is walked iteratively, so that
    /// long flat sums and products do not count against the nesting limit.
    fn binary(&mut self, b: &syn::ExprBinary) -> Result<Value> {
        let class = |op: &BinOp| match op {
            BinOp::Add(_) | BinOp::Sub(_) => 1,
            BinOp::Mul(_) | BinOp::Div(_) => 2,
            _ => 0,
        };
        let mut chain = vec![b];
        let mut left = &*b.left;
        while let Expr::Binary(inner) = left {
            if class(&inner.op) == 0 || class(&inner.op) != class(&b.op) {
                break;
            }
            chain.push(inner);
            left = &inner.left;
        }
        let mut acc = self.expr(left)?;
        for node in chain.iter().rev() {
            let r = self.expr(&node.right)?;
            acc = self.combine(node, acc, r)?;
        }
        Ok(acc)
    }

    fn combine(&mut self, b: &syn::ExprBinary, l: Value, r: Value) -> Result<Value> {
        let g = &mut self.model.graph;
        use Value::{Scalar as S, Vector as V};
        let out = match (b.op, l, r) {
            (BinOp::Add(_), S(x), S(y)) => S(g.add(&[x, y])),
            (BinOp::Sub(_), S(x), S(y)) => S(g.sub(x, y)),
            (BinOp::Mul(_), S(x), S(y)) => S(g.mul(&[x, y])),
            (BinOp::Div(_), S(x), S(y)) => S(g.div(x, y)),
            (BinOp::Add(_), V(x), V(y)) => V(g.vadd(x, y)),
            (BinOp::Sub(_), V(x), V(y)) => V(g.vsub(x, y)),
            (BinOp::Mul(_), S(k), V(v)) | (BinOp::Mul(_), V(v), S(k)) => V(g.vscale(k, v)),
            (BinOp::Div(_), V(v), S(k)) => {
                let m1 = g.num(-1.0);
                let inv = g.pow(k, m1);
                V(g.vscale(inv, v))
            }
            (BinOp::Add(_) | BinOp::Sub(_), _, _) => {
                return Err(at(
                    b.op.span(),
                    "cannot add or subtract a scalar and a vector",
                ))
            }
            (BinOp::Mul(_), V(_), V(_)) => {
                return Err(at(
                    b.op.span(),
                    "cannot multiply two vectors: use `dot(u, v)` or `cross(u, v)`",
                ))
            }
            (BinOp::Div(_), _, V(_)) => return Err(at(b.op.span(), "cannot divide by a vector")),
            (BinOp::BitXor(_), _, _) => {
                return Err(at(
                    b.op.span(),
                    "`^` is not a power here (it is xor in Rust): use `x.powi(n)` or `x.powf(y)`",
                ))
            }
            _ => {
                return Err(at(
                    b.op.span(),
                    "unsupported operator: expected `+`, `-`, `*` or `/`",
                ))
            }
        };
        Ok(out)
    }

    fn call(&mut self, c: &syn::ExprCall) -> Result<Value> {
        let name = match &*c.func {
            Expr::Path(p) if p.path.segments.len() == 1 => p.path.segments[0].ident.to_string(),
            other => return Err(at(other.span(), "expected a function name")),
        };
        let args: Vec<&Expr> = c.args.iter().collect();
        self.apply(&name, c.func.span(), c.span(), &args)
    }

    fn method(&mut self, m: &syn::ExprMethodCall) -> Result<Value> {
        if let Some(t) = &m.turbofish {
            return Err(at(t.span(), "type arguments are not allowed"));
        }
        let mut args: Vec<&Expr> = vec![&m.receiver];
        args.extend(m.args.iter());
        self.apply(&m.method.to_string(), m.method.span(), m.span(), &args)
    }

    /// A built-in applied to `args` (for a method, the receiver is the first argument).
    fn apply(&mut self, name: &str, name_span: Span, span: Span, args: &[&Expr]) -> Result<Value> {
        let want = |n: usize| -> Result<()> {
            if args.len() == n {
                Ok(())
            } else {
                Err(at(
                    span,
                    format!(
                        "`{name}` takes {n} argument{}, found {}",
                        plural(n),
                        args.len()
                    ),
                ))
            }
        };
        if DECLARATIONS.contains(&name) {
            return Err(at(
                name_span,
                format!("`{name}(..)` declares a symbol and may only appear as `let NAME = {name}(..);`"),
            ));
        }
        let scalar = match name {
            "diff" => {
                want(2)?;
                let var = self.variable_arg(args[1])?;
                return match self.expr(args[0])? {
                    Value::Scalar(e) => Ok(Value::Scalar(self.g().diff(e, var))),
                    Value::Vector(v) => {
                        let frame = self.need_frame(span)?.clone();
                        Ok(Value::Vector(self.g().vdiff(v, var, &frame)))
                    }
                };
            }
            "vector" => {
                want(3)?;
                self.need_frame(span)?;
                let c = [
                    self.scalar(args[0])?,
                    self.scalar(args[1])?,
                    self.scalar(args[2])?,
                ];
                return Ok(Value::Vector(Vector::new(c)));
            }
            "dot" => {
                want(2)?;
                let (a, b) = (self.vector(args[0])?, self.vector(args[1])?);
                self.g().dot(a, b)
            }
            "cross" => {
                want(2)?;
                let (a, b) = (self.vector(args[0])?, self.vector(args[1])?);
                return Ok(Value::Vector(self.g().cross(a, b)));
            }
            "norm" => {
                want(1)?;
                let a = self.vector(args[0])?;
                self.g().norm(a)
            }
            "sqrt" => {
                want(1)?;
                let a = self.scalar(args[0])?;
                self.g().sqrt(a)
            }
            "powi" => {
                want(2)?;
                let base = self.scalar(args[0])?;
                let n = self.scalar(args[1])?;
                match self.model.graph.as_num(n) {
                    Some(k) if k.fract() == 0.0 && k.abs() <= 1.0e6 => self.g().pow(base, n),
                    _ => {
                        return Err(at(
                            args[1].span(),
                            "`powi` needs an integer constant exponent",
                        ))
                    }
                }
            }
            "powf" => {
                want(2)?;
                let base = self.scalar(args[0])?;
                let e = self.scalar(args[1])?;
                self.g().pow(base, e)
            }
            _ => {
                let Some(func) = Func::from_name(name) else {
                    return Err(at(name_span, format!("unknown function `{name}`")));
                };
                want(func.arity())?;
                let ids = args
                    .iter()
                    .map(|a| self.scalar(a))
                    .collect::<Result<Vec<Id>>>()?;
                self.g().call(func, &ids)
            }
        };
        Ok(Value::Scalar(scalar))
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

fn binding_name(pat: &Pat) -> Result<(String, Span)> {
    match pat {
        Pat::Ident(p) if p.by_ref.is_none() && p.mutability.is_none() && p.subpat.is_none() => {
            Ok((p.ident.to_string(), p.ident.span()))
        }
        Pat::Type(t) => Err(at(
            t.colon_token.span,
            "type annotations are not allowed: every value is an f64 or a vector",
        )),
        other => Err(at(other.span(), "expected a plain name after `let`")),
    }
}

/// `Some((name, call))` when `e` is a call of one of the declaration forms.
fn declaration_call(e: &Expr) -> Option<(&'static str, &syn::ExprCall)> {
    let Expr::Call(call) = e else { return None };
    let Expr::Path(p) = &*call.func else {
        return None;
    };
    if p.path.segments.len() != 1 {
        return None;
    }
    let name = p.path.segments[0].ident.to_string();
    DECLARATIONS
        .iter()
        .find(|d| **d == name)
        .map(|d| (*d, call))
}

fn array_elems<'a>(e: &'a Expr, n: usize, what: &str) -> Result<Vec<&'a Expr>> {
    match e {
        Expr::Array(a) if a.elems.len() == n => Ok(a.elems.iter().collect()),
        other => Err(at(other.span(), what)),
    }
}
