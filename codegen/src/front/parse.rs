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

mod declarations;
mod derivatives;
mod expressions;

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

/// An error just after the last character before (`line`, `column`) of `src` that is neither
/// white space nor in a line comment (at the start when there is none).
fn after_content_before(src: &str, line: usize, column: usize, message: String) -> Located {
    let mut found = None;
    for (i, text) in src.lines().enumerate().take(line) {
        let text = text.split("//").next().unwrap_or("");
        let chars: Vec<char> = text.chars().collect();
        let end = if i + 1 == line {
            chars.len().min(column.saturating_sub(1))
        } else {
            chars.len()
        };
        if let Some(last) = chars[..end].iter().rposition(|c| !c.is_whitespace()) {
            found = Some((i + 1, last + 2));
        }
    }
    let (line, column) = found.unwrap_or((1, 1));
    Located {
        line,
        column,
        message,
    }
}

/// An error just after the last character of `src` that is neither white space nor in a line
/// comment.
fn end_of(src: &str, message: String) -> Located {
    after_content_before(src, src.lines().count() + 1, 1, message)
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

/// The brackets `()[]{}` of `src`, comments skipped (the model language has no string
/// literals): nested at most [`MAX_BRACKET_DEPTH`] deep (the error where that is first
/// exceeded), and paired, so that an unclosed or stray one is reported where it stands (the
/// token parser only says it cannot parse the file, past its end).
fn check_brackets(src: &str) -> std::result::Result<(), Located> {
    let mut open: Vec<(char, usize, usize)> = Vec::new();
    let mut block_comments = 0usize;
    for (i, line) in src.lines().enumerate() {
        let chars: Vec<char> = line.chars().collect();
        let mut j = 0;
        while j < chars.len() {
            let (c, next) = (chars[j], chars.get(j + 1).copied());
            let (line, column) = (i + 1, j + 1);
            let error = |message: String| Located {
                line,
                column,
                message,
            };
            j += 1;
            // Block comments nest, as in Rust.
            if (c, next) == ('/', Some('*')) {
                block_comments += 1;
                j += 1;
                continue;
            }
            if block_comments > 0 {
                if (c, next) == ('*', Some('/')) {
                    block_comments -= 1;
                    j += 1;
                }
                continue;
            }
            match (c, next) {
                ('/', Some('/')) => break,
                ('(' | '[' | '{', _) => {
                    open.push((c, line, column));
                    if open.len() > MAX_BRACKET_DEPTH {
                        return Err(error(format!(
                            "brackets nest deeper than {MAX_BRACKET_DEPTH} levels; use `let` bindings"
                        )));
                    }
                }
                (')' | ']' | '}', _) => {
                    let want = match c {
                        ')' => '(',
                        ']' => '[',
                        _ => '{',
                    };
                    match open.pop() {
                        Some((o, ..)) if o == want => {}
                        Some((o, l, k)) => {
                            return Err(error(format!(
                                "`{c}` does not close the `{o}` opened at line {l}, column {k}"
                            )))
                        }
                        None => {
                            return Err(error(format!(
                                "`{c}` closes nothing: no `{want}` is open here"
                            )))
                        }
                    }
                }
                _ => {}
            }
        }
    }
    match open.pop() {
        Some((o, line, column)) => Err(Located {
            line,
            column,
            message: format!("this `{o}` is never closed"),
        }),
        None => Ok(()),
    }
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
        } else if e.to_string() == "expected `;`" {
            // Where the `;` belongs: after the statement, not at the next one.
            let at = at(e.span(), message);
            after_content_before(src, at.line, at.column, at.message)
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
        probes: derivatives::Probes::default(),
    };
    // The model's formulas are read with the angle sums contracted, so that a rotation written
    // out and written as `cos(theta + Theta)` are one node; derivation works without them.
    builder.model.graph.angle_sums = true;
    for stmt in &stmts {
        builder.statement(stmt)?;
    }
    builder.model.graph.angle_sums = false;
    Ok(builder.model)
}

struct Builder {
    model: Model,
    depth: usize,
    /// The graph's fingerprints and the probes left (see `parse/derivatives.rs`).
    probes: derivatives::Probes,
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
            None => {
                let value = self.expr(&init.expr)?;
                let value = self.with_found_derivative(&name, value, span)?;
                (value, BindingKind::Definition)
            }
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
