//! The declaration forms of the model language: `variable()`, `parameter()`,
//! `integer_parameter()`, `function(s)`, `integral(s, rate)`, `fixed(...)`,
//! `with_derivative(...)` and the frame `let [T, N, B] = frame(s, rates)`.

use super::*;

impl Builder {
    pub(super) fn declaration(
        &mut self,
        name: &str,
        decl: &str,
        call: &syn::ExprCall,
    ) -> Result<Value> {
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
    pub(super) fn with_derivative(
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
                                let component = &frame.names[j];
                                let still =
                                    d.c.iter().all(|c| self.model.graph.as_num(*c) == Some(0.0));
                                let message = if still {
                                    // `fixed`, or a declared derivative of 0.
                                    format!(
                                        "`{name}` is declared not to change, but with these components it turns \
                                         with the frame (its {component} component is constant here, and would \
                                         have to change): a fixed direction has components that change with \
                                         the frame, e.g. `fixed(xs / alpha, -ys / alpha, 0.0)` for the x axis"
                                    )
                                } else {
                                    format!(
                                        "the {component} component is constant, but the declared derivative changes it"
                                    )
                                };
                                return Err(at(span, message));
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
    pub(super) fn check_depends_only_on(&mut self, value: Id, of: SymId, span: Span) -> Result<()> {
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

    pub(super) fn frame_declaration(
        &mut self,
        slice: &syn::PatSlice,
        init: &Expr,
        line: usize,
    ) -> Result<()> {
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
}
