//! peristome-codegen: a hash-consed expression DAG that differentiates formulas written over a
//! moving frame, simplifies them by op count and emits straight-line Rust.
//!
//! It knows nothing of peristomes: a model file declares variables, functions, a frame and
//! formulas; callers pick the outputs they want emitted.

/// The front end: the model language, parsed with `syn`, into named bindings over a graph.
mod front {
    pub mod model;
    pub mod parse;
}

/// The expression graph: hash-consed nodes and symbols, canonical constructors,
/// differentiation (through jets, declared derivatives and a moving frame), simplification by
/// op count, rewriting, the interpreter and the text form.
mod expr {
    pub mod canon;
    pub mod diff;
    pub mod display;
    pub mod fingerprint;
    pub mod frame;
    pub mod graph;
    pub mod interp;
    pub mod node;
    pub mod rewrite;
    pub mod simplify;
    pub mod symbol;
}

/// From P to the surface kernels: generic differential geometry and the Euler-Lagrange
/// equations.
mod mechanics;

/// The back end: hoisting constant calls out of a module's kernels, lowering to SSA,
/// scheduling, emitting Rust, and the typed interface of a generated module. (The simplifier
/// costs its candidates with the lowering: the one dependence of `expr` on `back`.)
mod back {
    pub mod emit;
    pub mod hoist;
    pub mod interface;
    pub mod lower;
    pub mod schedule;
}

/// The elementary functions generated code calls instead of libm's: batched sines and
/// cosines, a table-driven exponential, integer powers and eight f64 lanes (the crate
/// `peristome-math`, which the runtime shares).
pub use peristome_math as math;

mod generate;

pub use math::{exp, f64x8, powi, sincos};

pub use back::emit::{emit, emit_with, EmitError, Emitted, Kernel, MathSource, Module};
pub use back::hoist::{hoist_constant_calls, hoisted_name};
pub use back::interface::{InputKind, InterfaceError, MAX_ORDER};
pub use back::lower::{Checkpoint, OpCount, Program};
pub use expr::display::Show;
pub use expr::frame::{Frame, Vector};
pub use expr::graph::Graph;
pub use expr::interp::Env;
pub use expr::node::{Func, Id, Node, Num, SymId};
pub use expr::simplify::{expand_one_level, factor_sum, Simplifier};
pub use expr::symbol::{Symbol, SymbolKind};
pub use front::model::{Binding, BindingKind, Model, Value};
pub use front::parse::ParseError;
pub use generate::{
    bindings_module, surface_module, surface_module_with, GenerateError, Generated,
};
pub use mechanics::{Surface, SurfaceError};
