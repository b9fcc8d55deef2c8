//! Expressions of the model language: literals and constants, names, `+ - * /`, calls and
//! methods of the elementary functions, and the vector builtins.

use super::*;

impl Builder {
    pub(super) fn need_frame(&self, span: Span) -> Result<&Frame> {
        self.model.frame.as_ref().ok_or_else(|| {
            at(
                span,
                "vectors need a frame: declare one first with `let [T, N, B] = frame(s, rates);`",
            )
        })
    }

    pub(super) fn variable_arg(&mut self, e: &Expr) -> Result<SymId> {
        let v = self.scalar(e)?;
        match self.model.graph.as_sym(v) {
            Some(s) if self.model.graph.symbol(s).kind == SymbolKind::Variable => Ok(s),
            _ => Err(at(
                e.span(),
                "expected an independent variable (declared with `variable()`)",
            )),
        }
    }

    pub(super) fn scalar(&mut self, e: &Expr) -> Result<Id> {
        match self.expr(e)? {
            Value::Scalar(id) => Ok(id),
            Value::Vector(_) => Err(at(e.span(), "expected a scalar here, found a vector")),
        }
    }

    pub(super) fn vector(&mut self, e: &Expr) -> Result<Vector> {
        match self.expr(e)? {
            Value::Vector(v) => Ok(v),
            Value::Scalar(_) => Err(at(e.span(), "expected a vector here, found a scalar")),
        }
    }

    pub(super) fn expr(&mut self, e: &Expr) -> Result<Value> {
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

    pub(super) fn expr_inner(&mut self, e: &Expr) -> Result<Value> {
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

    pub(super) fn literal(&mut self, lit: &Lit) -> Result<Id> {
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

    pub(super) fn path(&mut self, p: &syn::ExprPath) -> Result<Value> {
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
        // The axes are vectors: a scalar parameter would be the wrong advice.
        let example = if matches!(last.as_str(), "e_x" | "e_y" | "e_z") {
            format!("`let {last} = fixed(a, b, c);` (its components in the frame)")
        } else {
            format!("`let {last} = parameter();`")
        };
        Err(at(
            p.span(),
            format!("unknown name `{last}`: define it first, e.g. {example}"),
        ))
    }

    /// A chain of left-associative operators (`a + b - c + ...`) is walked iteratively, so that
    /// long flat sums and products do not count against the nesting limit.
    pub(super) fn binary(&mut self, b: &syn::ExprBinary) -> Result<Value> {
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

    pub(super) fn combine(&mut self, b: &syn::ExprBinary, l: Value, r: Value) -> Result<Value> {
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

    pub(super) fn call(&mut self, c: &syn::ExprCall) -> Result<Value> {
        let name = match &*c.func {
            Expr::Path(p) if p.path.segments.len() == 1 => p.path.segments[0].ident.to_string(),
            other => return Err(at(other.span(), "expected a function name")),
        };
        let args: Vec<&Expr> = c.args.iter().collect();
        self.apply(&name, c.func.span(), c.span(), &args)
    }

    pub(super) fn method(&mut self, m: &syn::ExprMethodCall) -> Result<Value> {
        if let Some(t) = &m.turbofish {
            return Err(at(t.span(), "type arguments are not allowed"));
        }
        let mut args: Vec<&Expr> = vec![&m.receiver];
        args.extend(m.args.iter());
        self.apply(&m.method.to_string(), m.method.span(), m.span(), &args)
    }

    /// A built-in applied to `args` (for a method, the receiver is the first argument).
    pub(super) fn apply(
        &mut self,
        name: &str,
        name_span: Span,
        span: Span,
        args: &[&Expr],
    ) -> Result<Value> {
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
