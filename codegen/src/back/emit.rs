//! The emitter: kernels (named outputs over a shared DAG) become Rust functions of straight-line
//! SSA `let` bindings, built with `quote`, checked with `syn` and formatted with `prettyplease`.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::back::lower::{operands, Op, OpCount, Program, Value};
use crate::back::schedule::{schedule, Step};
use crate::expr::graph::Graph;
use crate::expr::node::{Func, Id, SymId};

/// The elementary functions generated code calls instead of libm's, by module name: copied
/// into every generated file ([`crate::math::sincos`], [`crate::math::exp`], [`crate::math::powi`],
/// [`crate::math::f64x8`]).
const INLINE_MATH: [(&str, &str); 4] = [
    ("sincos", include_str!("../../../math/src/sincos.rs")),
    ("exp", include_str!("../../../math/src/exp.rs")),
    ("powi", include_str!("../../../math/src/powi.rs")),
    ("f64x8", include_str!("../../../math/src/f64x8.rs")),
];

/// One generated function.
#[derive(Clone, Debug)]
pub struct Kernel {
    /// Function name (snake case).
    pub name: String,
    /// Name of the struct it returns (camel case).
    pub output_type: String,
    /// One-line description for the doc comment.
    pub doc: String,
    /// Symbols passed as plain `f64` arguments (such as `s`, `theta`); every other symbol is read
    /// from the inputs struct.
    pub args: Vec<SymId>,
    /// Output field names and their expressions.
    pub outputs: Vec<(String, Id)>,
    /// Also emit `<name>_lanes_using`: the kernel at eight points at once over
    /// [`crate::math::f64x8::F64x8`], each lane the scalar kernel's operations (see
    /// [`Mode::Lanes`]).
    pub lanes: bool,
    /// Also emit the kernel at eight values of this argument (`args[i]`), the inputs and the
    /// other arguments one `f64` each, shared by the lanes (see [`Mode::LanesOf`]), in two
    /// parts: `<name>_free_of_arg<i>_using` and `<name>_lanes_of_arg<i>_from_using` (see
    /// [`split_lanes_of`]).
    pub lanes_of: Option<SymId>,
}

/// Whether a kernel is emitted over `f64` or over eight lanes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Scalar,
    /// Over `f64x8::F64x8`: the same program, every operation element-wise (constants stay
    /// `f64` until an operation meets a lane value), the sines and cosines of a batch as one
    /// `sin_cos` over all their lanes, `exp` and `powi` the scalar functions' operations lane
    /// by lane.
    Lanes,
    /// As [`Mode::Lanes`], but only the argument is eight lanes: the inputs and the other
    /// arguments are `f64`s shared by the lanes, so an operation that does not read the
    /// argument is computed once, as in the scalar kernel (its value is every lane's). The
    /// outputs are [`Mode::Lanes`]'s struct; emitted split in two by [`split_lanes_of`].
    LanesOf(SymId),
}

/// A generated source file: one inputs struct shared by its kernels.
#[derive(Clone, Debug)]
pub struct Module {
    /// First comment line, such as `Generated from models/torus.model by peristome-codegen.`
    pub header: String,
    /// Name of the inputs struct.
    pub input_type: String,
    pub kernels: Vec<Kernel>,
}

/// The emitted source and an op-count report per kernel.
#[derive(Clone, Debug)]
pub struct Emitted {
    pub code: String,
    pub reports: Vec<(String, OpCount)>,
}

/// Errors of the emitter: names that are not Rust identifiers, or a bug caught by `syn`.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum EmitError {
    #[error("`{0}` is not a valid Rust identifier")]
    BadIdent(String),
    #[error("two outputs of kernel `{kernel}` are both named `{name}`")]
    Duplicate { kernel: String, name: String },
    #[error("generated code does not parse ({0}); this is a bug in the emitter")]
    Unparsable(String),
}

fn ident(name: &str) -> Result<Ident, EmitError> {
    match syn::parse_str::<Ident>(name) {
        Ok(i) if !name.starts_with("r#") => Ok(i),
        _ => Err(EmitError::BadIdent(name.to_string())),
    }
}

fn literal(c: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(c);
    quote!(#lit)
}

/// The symbols each kernel of `module` reads from the inputs struct (its arguments excluded).
fn kernel_inputs(g: &Graph, module: &Module) -> Vec<Vec<SymId>> {
    module
        .kernels
        .iter()
        .map(|k| {
            let roots: Vec<Id> = k.outputs.iter().map(|(_, id)| *id).collect();
            g.free_symbols(&roots)
                .into_iter()
                .filter(|s| !k.args.contains(s))
                .collect()
        })
        .collect()
}

/// The fields of the inputs struct of `module`, in their order (`INPUT_FIELDS`).
pub fn module_inputs(g: &Graph, module: &Module) -> Vec<SymId> {
    let mut used: Vec<SymId> = kernel_inputs(g, module).into_iter().flatten().collect();
    used.sort();
    used.dedup();
    used
}

/// Where a generated file takes its elementary functions (`sincos`, `exp`, `powi`) from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MathSource {
    /// Copies of the modules in the file: it needs nothing but `std` (for reading, for a dump,
    /// for compiling it on its own).
    Inline,
    /// `pub use PATH::{exp, f64x8, powi, sincos};`: one compiled copy, such as
    /// `::peristome_codegen::math`, shared by every generated module of a crate.
    Path(String),
}

/// Emits a module of kernels over `g`, self-contained ([`MathSource::Inline`]).
pub fn emit(g: &Graph, module: &Module) -> Result<Emitted, EmitError> {
    emit_with(g, module, &MathSource::Inline)
}

/// Emits a module of kernels over `g`, taking its elementary functions from `math`.
pub fn emit_with(g: &Graph, module: &Module, math: &MathSource) -> Result<Emitted, EmitError> {
    let input_type = ident(&module.input_type)?;
    let mut kernels = Vec::new();
    let per_kernel = kernel_inputs(g, module);
    let used_inputs = module_inputs(g, module);
    let mut reports = Vec::new();
    let lanes_type = format_ident!("{}Lanes", input_type);
    for (k, needs) in module.kernels.iter().zip(&per_kernel) {
        let (tokens, count) = emit_kernel(g, k, &input_type, needs, Mode::Scalar)?;
        reports.push((k.name.clone(), count));
        kernels.push(tokens);
        // Not reported: the same program as the scalar kernel's, op for op.
        if k.lanes {
            kernels.push(emit_kernel(g, k, &lanes_type, needs, Mode::Lanes)?.0);
        }
        if let Some(arg) = k.lanes_of {
            kernels.push(emit_kernel(g, k, &input_type, needs, Mode::LanesOf(arg))?.0);
        }
    }
    let lanes_struct = if module.kernels.iter().any(|k| k.lanes) {
        lanes_inputs(g, &input_type, &lanes_type, &used_inputs)?
    } else {
        TokenStream::new()
    };
    let inline_math = match math {
        MathSource::Inline => inline_math_modules()?,
        MathSource::Path(path) => {
            let path: syn::Path =
                syn::parse_str(path).map_err(|_| EmitError::BadIdent(path.clone()))?;
            quote!(pub use #path::{exp, f64x8, powi, sincos};)
        }
    };
    let fields = used_inputs
        .iter()
        .map(|&s| {
            let sym = g.symbol(s);
            let name = ident(&sym.ident)?;
            let doc = format!(" `{}`", sym.name);
            Ok(quote!(#[doc = #doc] pub #name: f64,))
        })
        .collect::<Result<Vec<_>, EmitError>>()?;
    let field_names: Vec<&str> = used_inputs
        .iter()
        .map(|&s| g.symbol(s).ident.as_str())
        .collect();
    let count = Literal::usize_unsuffixed(used_inputs.len());
    let field_idents = used_inputs
        .iter()
        .map(|&s| ident(&g.symbol(s).ident))
        .collect::<Result<Vec<_>, EmitError>>()?;
    let v_name = if used_inputs.is_empty() {
        format_ident!("_v")
    } else {
        format_ident!("v")
    };
    let from_fields = used_inputs
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let name = ident(&g.symbol(s).ident)?;
            let i = Literal::usize_unsuffixed(i);
            Ok(quote!(#name: v[#i],))
        })
        .collect::<Result<Vec<_>, EmitError>>()?;
    let file = quote! {
        /// Values of the symbols the kernels read (variables passed as arguments excluded).
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #[allow(non_snake_case)] // Model names such as `Theta` are kept as written.
        pub struct #input_type { #(#fields)* }

        /// The fields of the inputs struct, in declaration order.
        pub const INPUT_FIELDS: &[&str] = &[#(#field_names),*];

        impl #input_type {
            /// The inputs from values in [`INPUT_FIELDS`] order.
            #[inline]
            pub fn from_fields(#v_name: &[f64; #count]) -> #input_type {
                #input_type { #(#from_fields)* }
            }

            /// The values in [`INPUT_FIELDS`] order.
            #[inline]
            pub fn to_fields(&self) -> [f64; #count] {
                [#(self.#field_idents),*]
            }
        }

        #lanes_struct

        #(#kernels)*

        #inline_math
    };
    let parsed =
        syn::parse_file(&file.to_string()).map_err(|e| EmitError::Unparsable(e.to_string()))?;
    let mut code = format!("// {}\n// Do not edit by hand.\n\n", module.header);
    code.push_str(&prettyplease::unparse(&parsed));
    Ok(Emitted { code, reports })
}

/// The inputs struct of the lane kernels: each field of `input_type` as eight lanes.
fn lanes_inputs(
    g: &Graph,
    input_type: &Ident,
    lanes_type: &Ident,
    used_inputs: &[SymId],
) -> Result<TokenStream, EmitError> {
    let count = Literal::usize_unsuffixed(used_inputs.len());
    let width = Literal::usize_unsuffixed(crate::math::f64x8::LANES);
    let mut fields = Vec::new();
    let mut from_fields = Vec::new();
    for (i, &s) in used_inputs.iter().enumerate() {
        let sym = g.symbol(s);
        let name = ident(&sym.ident)?;
        let doc = format!(" `{}` of each lane", sym.name);
        fields.push(quote!(#[doc = #doc] pub #name: f64x8::F64x8,));
        let i = Literal::usize_unsuffixed(i);
        from_fields.push(quote!(#name: f64x8::F64x8(v[#i]),));
    }
    let v_name = if used_inputs.is_empty() {
        format_ident!("_v")
    } else {
        format_ident!("v")
    };
    let doc = format!(" [`{input_type}`] at eight points: each field holds one value per lane.");
    Ok(quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #[allow(non_snake_case)]
        pub struct #lanes_type { #(#fields)* }

        impl #lanes_type {
            /// The inputs from values in [`INPUT_FIELDS`] order, one array of lanes each.
            #[inline(always)]
            pub fn from_fields(#v_name: &[[f64; #width]; #count]) -> #lanes_type {
                #lanes_type { #(#from_fields)* }
            }
        }
    })
}

/// A kernel's outputs lowered to one straight-line program.
pub(crate) fn lower_kernel(g: &Graph, k: &Kernel) -> (Program, Vec<Value>) {
    let mut program = Program::new();
    let roots: Vec<Id> = k.outputs.iter().map(|(_, id)| *id).collect();
    program.prepare(g, &roots);
    let outputs: Vec<Value> = k
        .outputs
        .iter()
        .map(|(_, id)| program.lower(g, *id))
        .collect();
    (program, outputs)
}

fn emit_kernel(
    g: &Graph,
    k: &Kernel,
    input_type: &Ident,
    needs: &[SymId],
    mode: Mode,
) -> Result<(TokenStream, OpCount), EmitError> {
    let mut seen = std::collections::BTreeSet::new();
    for (name, _) in &k.outputs {
        if !seen.insert(name) {
            return Err(EmitError::Duplicate {
                kernel: k.name.clone(),
                name: name.clone(),
            });
        }
    }
    let lanes_mode = mode != Mode::Scalar;
    if let Mode::LanesOf(arg) = mode {
        if !k.args.contains(&arg) {
            return Err(EmitError::BadIdent(format!(
                "{}: lanes_of names no argument of the kernel",
                k.name
            )));
        }
    }
    // In lane mode, whether a kernel input or argument is eight lanes.
    let lane_input = |s: SymId| match mode {
        Mode::Scalar => false,
        Mode::Lanes => true,
        Mode::LanesOf(arg) => s == arg,
    };
    let (program, outputs) = lower_kernel(g, k);
    let count = program.count(&outputs);
    let mut names: Vec<Option<TokenStream>> = vec![None; program.ops().len()];
    // In lane mode, whether a value is eight lanes (else an `f64`: a constant, or an operation
    // on constants only, computed as in the scalar kernel).
    let mut is_lane = vec![false; program.ops().len()];
    // Whether a value's name is a variable of its own (`vN`), which the split of a
    // [`Mode::LanesOf`] kernel can hand from one function to the other.
    let mut is_var = vec![false; program.ops().len()];
    // Each `let` with whether it defines a lane value (the split puts the others first).
    let mut lets: Vec<(bool, TokenStream)> = Vec::new();
    let mut next = 0usize;
    let mut uses_sincos = false;
    let mut fresh = || {
        let i = format_ident!("v{}", next);
        next += 1;
        i
    };
    let (steps, lanes) = schedule(&program, &outputs);
    for step in steps {
        let v = match step {
            Step::Op(v) => v,
            Step::SinCos { batch, args } => {
                let batch_lanes = || lanes.iter().flatten().filter(|l| l.batch == batch);
                let sin = format_ident!("sin{}", batch);
                let cos = format_ident!("cos{}", batch);
                let bind = |used: bool, id: &Ident| if used { quote!(#id) } else { quote!(_) };
                let sin_pat = bind(batch_lanes().any(|l| l.sine), &sin);
                let cos_pat = bind(batch_lanes().any(|l| !l.sine), &cos);
                if let Mode::LanesOf(_) = mode {
                    // Two calls: one over the shared arguments (each once: a shared argument's
                    // sine is every lane's) and one over the lanes of the lane arguments. Each
                    // result does not depend on the others (see `sincos`), so the split changes
                    // no bit, and the shared call belongs to what does not read the argument.
                    let mut flat = [Vec::new(), Vec::new()];
                    let mut offset = Vec::new();
                    for &a in args.iter() {
                        let name = names[a.0 as usize].clone().expect("arguments come first");
                        let wide = is_lane[a.0 as usize];
                        let part = &mut flat[usize::from(wide)];
                        offset.push((part.len(), wide));
                        if wide {
                            part.extend((0..crate::math::f64x8::LANES).map(|j| {
                                let j = Literal::usize_unsuffixed(j);
                                quote!(#name.0[#j])
                            }));
                        } else {
                            part.push(name);
                        }
                    }
                    let arrays = |wide: bool| {
                        if wide {
                            (sin.clone(), cos.clone())
                        } else {
                            (
                                format_ident!("sin{}_shared", batch),
                                format_ident!("cos{}_shared", batch),
                            )
                        }
                    };
                    for wide in [false, true] {
                        let part = &flat[usize::from(wide)];
                        if part.is_empty() {
                            continue;
                        }
                        let (sin, cos) = arrays(wide);
                        let used = |sine: bool| {
                            batch_lanes().any(|l| l.sine == sine && offset[l.lane].1 == wide)
                        };
                        let (sin_pat, cos_pat) = (bind(used(true), &sin), bind(used(false), &cos));
                        lets.push((
                            wide,
                            quote!(let (#sin_pat, #cos_pat) = lanes.sin_cos([#(#part),*]);),
                        ));
                    }
                    for (i, lane) in lanes.iter().enumerate() {
                        if let Some(l) = lane.filter(|l| l.batch == batch) {
                            let (at, wide) = offset[l.lane];
                            let (sin, cos) = arrays(wide);
                            let array = if l.sine { &sin } else { &cos };
                            let var = fresh();
                            if wide {
                                let at = (at..at + crate::math::f64x8::LANES)
                                    .map(Literal::usize_unsuffixed);
                                lets.push((
                                    true,
                                    quote!(let #var = f64x8::F64x8([#(#array[#at]),*]);),
                                ));
                            } else {
                                let at = Literal::usize_unsuffixed(at);
                                lets.push((false, quote!(let #var = #array[#at];)));
                            }
                            names[i] = Some(quote!(#var));
                            is_lane[i] = wide;
                            is_var[i] = true;
                        }
                    }
                    uses_sincos = true;
                    continue;
                }
                let n_args = args.len();
                let args = args.iter().map(|&a| {
                    let name = names[a.0 as usize].clone().expect("arguments come first");
                    if lanes_mode && !is_lane[a.0 as usize] {
                        quote!(f64x8::F64x8::splat(#name))
                    } else {
                        name
                    }
                });
                if lanes_mode {
                    let k_args = Literal::usize_unsuffixed(n_args);
                    let n_lanes = Literal::usize_unsuffixed(crate::math::f64x8::LANES * n_args);
                    lets.push((
                        true,
                        quote!(
                            let (#sin_pat, #cos_pat) =
                                f64x8::sin_cos::<_, #k_args, #n_lanes>(lanes, [#(#args),*]);
                        ),
                    ));
                } else {
                    lets.push((
                        false,
                        quote!(let (#sin_pat, #cos_pat) = lanes.sin_cos([#(#args),*]);),
                    ));
                }
                for (i, lane) in lanes.iter().enumerate() {
                    if let Some(l) = lane.filter(|l| l.batch == batch) {
                        let index = Literal::usize_unsuffixed(l.lane);
                        let array = if l.sine { &sin } else { &cos };
                        names[i] = Some(quote!(#array[#index]));
                        is_lane[i] = true;
                    }
                }
                uses_sincos = true;
                continue;
            }
        };
        let name = |v: Value, names: &[Option<TokenStream>]| {
            names[v.0 as usize].clone().expect("operands come first")
        };
        // A method receiver or a negated constant needs a typed literal (`2.0_f64.ln()`).
        let typed = |v: Value, names: &[Option<TokenStream>]| match program.op(v) {
            Op::Const(c) => {
                let lit = Literal::f64_suffixed(c.get());
                quote!(#lit)
            }
            _ => name(v, names),
        };
        // In lane mode: whether any operand is eight lanes (then so is the result), and an
        // operand as eight lanes.
        let op = program.op(v);
        let lane = lanes_mode && operands(op).iter().any(|a| is_lane[a.0 as usize]);
        let wide = |v: Value, names: &[Option<TokenStream>]| {
            let n = typed(v, names);
            if is_lane[v.0 as usize] {
                n
            } else {
                quote!(f64x8::F64x8::splat(#n))
            }
        };
        let rhs = match op {
            Op::Input(s) => {
                let id = ident(&g.symbol(s).ident)?;
                names[v.0 as usize] = Some(if k.args.contains(&s) {
                    quote!(#id)
                } else {
                    quote!(inp.#id)
                });
                is_lane[v.0 as usize] = lane_input(s);
                continue;
            }
            Op::Const(c) => {
                names[v.0 as usize] = Some(literal(c.get()));
                continue;
            }
            Op::Add(a, b) => binary(&names, a, b, quote!(+)),
            Op::Sub(a, b) => binary(&names, a, b, quote!(-)),
            Op::Mul(a, b) => binary(&names, a, b, quote!(*)),
            Op::Div(a, b) => binary(&names, a, b, quote!(/)),
            Op::Neg(a) => {
                let a = typed(a, &names);
                quote!(-#a)
            }
            Op::Powi(a, n) => {
                let a = typed(a, &names);
                match n {
                    2 => quote!(#a * #a),
                    3 => quote!(#a * #a * #a),
                    4 => {
                        let sq = fresh();
                        lets.push((lane, quote!(let #sq = #a * #a;)));
                        quote!(#sq * #sq)
                    }
                    n => {
                        let n = Literal::i32_unsuffixed(n as i32);
                        if lane {
                            quote!(#a.map(|x| x.powi(#n)))
                        } else {
                            quote!(#a.powi(#n))
                        }
                    }
                }
            }
            Op::Sqrt(a) => {
                let a = typed(a, &names);
                quote!(#a.sqrt())
            }
            Op::Powf(a, b) if lane => {
                let (a, b) = (wide(a, &names), wide(b, &names));
                quote!(#a.map2(#b, f64::powf))
            }
            Op::Powf(a, b) => {
                let (a, b) = (typed(a, &names), name(b, &names));
                quote!(#a.powf(#b))
            }
            Op::PowiDyn(a, b) if lane => {
                let (a, b) = (wide(a, &names), wide(b, &names));
                quote!(#a.powi(#b))
            }
            Op::PowiDyn(a, b) => {
                let (a, b) = (name(a, &names), name(b, &names));
                quote!(powi::powi(#a, #b as i32))
            }
            Op::Call(Func::Exp, a) if lane => {
                let a = name(a, &names);
                uses_sincos = true;
                quote!(f64x8::exp(lanes, #a))
            }
            // Through the `SinCos`, which may note its range (`sincos::Speculative`).
            Op::Call(Func::Exp, a) if mode == Mode::Scalar => {
                let a = name(a, &names);
                uses_sincos = true;
                quote!(lanes.exp(#a))
            }
            Op::Call(Func::Exp, a) => {
                let a = name(a, &names);
                quote!(exp::exp(#a))
            }
            Op::Call(f, a) if lane => {
                let a = name(a, &names);
                let m = method(f);
                quote!(#a.map(f64::#m))
            }
            Op::Call(f, a) => {
                let a = typed(a, &names);
                let m = method(f);
                quote!(#a.#m())
            }
            Op::Call2(f, a, b) if lane => {
                let (a, b) = (wide(a, &names), wide(b, &names));
                let m = method(f);
                quote!(#a.map2(#b, f64::#m))
            }
            Op::Call2(f, a, b) => {
                let (a, b) = (typed(a, &names), name(b, &names));
                let m = method(f);
                quote!(#a.#m(#b))
            }
        };
        let var = fresh();
        lets.push((lane, quote!(let #var = #rhs;)));
        names[v.0 as usize] = Some(quote!(#var));
        is_lane[v.0 as usize] = lane;
        is_var[v.0 as usize] = true;
    }
    let (name, out_name) = match mode {
        Mode::Scalar => (k.name.clone(), k.output_type.clone()),
        Mode::Lanes => (
            format!("{}_lanes", k.name),
            format!("{}Lanes", k.output_type),
        ),
        // Emitted by [`split_lanes_of`], under the names it gives.
        Mode::LanesOf(_) => (String::new(), format!("{}Lanes", k.output_type)),
    };
    let value_type = match mode {
        Mode::Scalar => quote!(f64),
        Mode::Lanes | Mode::LanesOf(_) => quote!(f64x8::F64x8),
    };
    let out_type = ident(&out_name)?;
    let mut fields = Vec::new();
    let mut inits = Vec::new();
    for ((field, _), v) in k.outputs.iter().zip(&outputs) {
        let f = ident(field)?;
        let value = names[v.0 as usize].clone().expect("outputs are live");
        let value = if lanes_mode && !is_lane[v.0 as usize] {
            quote!(f64x8::F64x8::splat(#value))
        } else {
            value
        };
        fields.push(quote!(pub #f: #value_type,));
        inits.push(quote!(#f: #value,));
    }
    // Arguments the outputs do not read keep a leading underscore.
    let arg_names = k
        .args
        .iter()
        .map(|&s| {
            let base = &g.symbol(s).ident;
            if needs_arg(&program, &outputs, s) {
                ident(base)
            } else {
                ident(&format!("_{base}"))
            }
        })
        .collect::<Result<Vec<_>, EmitError>>()?;
    let args: Vec<TokenStream> = arg_names
        .iter()
        .zip(&k.args)
        .map(|(id, &s)| {
            if lane_input(s) {
                quote!(#id: f64x8::F64x8)
            } else {
                quote!(#id: f64)
            }
        })
        .collect();
    if let Mode::LanesOf(arg) = mode {
        // The struct is [`Mode::Lanes`]'s when the kernel has that mode too.
        let out_struct = if k.lanes {
            TokenStream::new()
        } else {
            let struct_doc = format!(
                " Outputs of [`{}`] at eight points, one value per lane.",
                k.name
            );
            quote! {
                #[doc = #struct_doc]
                #[derive(Clone, Copy, Debug, Default, PartialEq)]
                #[allow(non_snake_case)]
                pub struct #out_type { #(#fields)* }
            }
        };
        let split = split_lanes_of(
            &program,
            k,
            arg,
            input_type,
            &out_type,
            &lets,
            &names,
            (&is_lane, &is_var),
            &outputs,
            (&args, &arg_names),
            &inits,
        )?;
        return Ok((quote!(#out_struct #split), count));
    }
    let fn_name = ident(&name)?;
    let inp = if needs.is_empty() {
        format_ident!("_inp")
    } else {
        format_ident!("inp")
    };
    let lanes = if uses_sincos {
        format_ident!("lanes")
    } else {
        format_ident!("_lanes")
    };
    let doc = match mode {
        Mode::Scalar => format!(" {}", k.doc),
        Mode::Lanes => format!(
            " [`{}`] at eight points at once, one per lane: each lane performs the scalar \
             kernel's operations in its order, so it equals [`{}`] at that lane's point to \
             the bit.",
            k.name, k.name
        ),
        Mode::LanesOf(_) => unreachable!("emitted above"),
    };
    let counts = format!(" Cost: {count}.");
    let using_name = format_ident!("{}_using", name);
    let using_doc = format!(
        " [`{}`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).",
        name
    );
    let struct_doc = format!(" Outputs of [`{}`].", name);
    let needs_const = format_ident!("{}_INPUTS", k.name.to_uppercase());
    let needs_doc = format!(" The inputs [`{}`] reads.", k.name);
    let need_names: Vec<&str> = needs.iter().map(|&s| g.symbol(s).ident.as_str()).collect();
    let needs_item = match mode {
        Mode::Scalar => quote! {
            #[doc = #needs_doc]
            pub const #needs_const: &[&str] = &[#(#need_names),*];
        },
        Mode::Lanes | Mode::LanesOf(_) => TokenStream::new(),
    };
    let out_struct = quote! {
        #[doc = #struct_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #[allow(non_snake_case)]
        pub struct #out_type { #(#fields)* }
    };
    let all_lets = lets.iter().map(|(_, t)| t);
    let tokens = quote! {
        #out_struct

        #needs_item

        #[doc = #doc]
        #[doc = ""]
        #[doc = #counts]
        #[inline(always)]
        #[allow(non_snake_case)]
        pub fn #fn_name(inp: &#input_type, #(#args),*) -> #out_type {
            #using_name(sincos::Baseline::default(), inp, #(#arg_names),*)
        }

        #[doc = #using_doc]
        #[inline(always)]
        #[allow(clippy::approx_constant, clippy::too_many_lines, clippy::let_and_return, non_snake_case)]
        pub fn #using_name<L: sincos::SinCos>(#lanes: L, #inp: &#input_type, #(#args),*) -> #out_type {
            #(#all_lets)*
            #out_type { #(#inits)* }
        }
    };
    Ok((tokens, count))
}

/// A [`Mode::LanesOf`] kernel split in two: `<kernel>_free_of_arg<i>_using`, what does not read
/// the argument (once per value of the shared inputs and arguments), returning the values the
/// rest reads, and `<kernel>_lanes_of_arg<i>_from_using`, the rest at eight values of the
/// argument. Together they are the whole kernel's `let`s in its order, split by whether they
/// define a lane value, so every lane keeps the kernel's bits.
#[allow(clippy::too_many_arguments)]
fn split_lanes_of(
    program: &Program,
    k: &Kernel,
    arg: SymId,
    input_type: &Ident,
    out_type: &Ident,
    lets: &[(bool, TokenStream)],
    names: &[Option<TokenStream>],
    (is_lane, is_var): (&[bool], &[bool]),
    outputs: &[Value],
    (args, arg_names): (&[TokenStream], &[Ident]),
    inits: &[TokenStream],
) -> Result<TokenStream, EmitError> {
    // The shared values the lane part reads: operands of lane values, and shared outputs.
    let mut free = std::collections::BTreeSet::new();
    for (i, &op) in program.ops().iter().enumerate() {
        if names[i].is_some() && is_lane[i] {
            free.extend(
                operands(op)
                    .into_iter()
                    .filter(|a| !is_lane[a.0 as usize] && is_var[a.0 as usize]),
            );
        }
    }
    free.extend(
        outputs
            .iter()
            .copied()
            .filter(|v| !is_lane[v.0 as usize] && is_var[v.0 as usize]),
    );
    let free: Vec<TokenStream> = free
        .into_iter()
        .map(|v| names[v.0 as usize].clone().expect("emitted"))
        .collect();
    let count = Literal::usize_unsuffixed(free.len());
    let position = k
        .args
        .iter()
        .position(|&a| a == arg)
        .expect("checked above");
    let base = format!("{}_{}_OF_ARG{position}", k.name.to_uppercase(), "FREE");
    let count_name = ident(&base)?;
    let free_name = format_ident!("{}_free_of_arg{}_using", k.name, position);
    let from_name = format_ident!("{}_lanes_of_arg{}_from_using", k.name, position);
    let shared_lets = lets.iter().filter(|(wide, _)| !wide).map(|(_, t)| t);
    let lane_lets = lets.iter().filter(|(wide, _)| *wide).map(|(_, t)| t);
    let shared_args: Vec<&TokenStream> = args
        .iter()
        .zip(&k.args)
        .filter(|(_, &s)| s != arg)
        .map(|(a, _)| a)
        .collect();
    let unpack = free.iter().enumerate().map(|(j, name)| {
        let j = Literal::usize_unsuffixed(j);
        quote!(let #name = free[#j];)
    });
    let count_doc = format!(" How many values [`{free_name}`] hands to [`{from_name}`].");
    let free_doc = format!(
        " The part of [`{}`] that does not read `{}` (see [`{from_name}`]).",
        k.name, arg_names[position]
    );
    let from_doc = format!(
        " [`{}`] at eight values of `{}`, one per lane, from the values [`{free_name}`] \
         computed at the same inputs and shared arguments: each lane the kernel's bits.",
        k.name, arg_names[position]
    );
    Ok(quote! {
        #[doc = #count_doc]
        pub const #count_name: usize = #count;

        #[doc = #free_doc]
        #[inline(always)]
        #[allow(clippy::approx_constant, clippy::too_many_lines, clippy::let_and_return, non_snake_case, unused_variables)]
        pub fn #free_name<L: sincos::SinCos>(lanes: L, inp: &#input_type, #(#shared_args),*) -> [f64; #count] {
            #(#shared_lets)*
            [#(#free),*]
        }

        #[doc = #from_doc]
        #[inline(always)]
        #[allow(clippy::approx_constant, clippy::too_many_lines, clippy::let_and_return, non_snake_case, unused_variables)]
        pub fn #from_name<L: sincos::SinCos>(
            lanes: L,
            inp: &#input_type,
            free: &[f64; #count],
            #(#args),*
        ) -> #out_type {
            #(#unpack)*
            #(#lane_lets)*
            #out_type { #(#inits)* }
        }
    })
}

/// [`INLINE_MATH`] as modules of the generated file (public: callers pick a
/// [`crate::math::sincos::SinCos`] for the `_using` kernels, and nothing is dead code).
fn inline_math_modules() -> Result<TokenStream, EmitError> {
    let mut modules = TokenStream::new();
    for (name, source) in INLINE_MATH {
        let file = syn::parse_file(source).map_err(|e| EmitError::Unparsable(e.to_string()))?;
        let (name, attrs, items) = (format_ident!("{}", name), file.attrs, file.items);
        modules.extend(quote!(pub mod #name { #(#attrs)* #(#items)* }));
    }
    Ok(modules)
}

fn needs_arg(program: &Program, outputs: &[Value], s: SymId) -> bool {
    program
        .live(outputs)
        .into_iter()
        .any(|v| program.op(v) == Op::Input(s))
}

fn binary(names: &[Option<TokenStream>], a: Value, b: Value, op: TokenStream) -> TokenStream {
    let a = names[a.0 as usize].clone().expect("operands come first");
    let b = names[b.0 as usize].clone().expect("operands come first");
    quote!(#a #op #b)
}

fn method(f: Func) -> Ident {
    Ident::new(f.name(), Span::call_site())
}
