//! peristome-codegen: a hash-consed expression DAG that differentiates formulas written over a
//! moving frame, simplifies them by op count and emits straight-line Rust.
//!
//! It knows nothing of peristomes: a model file declares variables, functions, a frame and
//! formulas; callers pick the outputs they want emitted.

mod canon;
mod diff;
mod display;
mod emit;
pub mod exp;
mod frame;
mod generate;
mod graph;
mod hoist;
mod interface;
mod interp;
mod lower;
mod mechanics;
mod model;
mod node;
mod parse;
pub mod powi;
mod schedule;
mod simplify;
pub mod sincos;
mod symbol;

pub use display::Show;
pub use emit::{emit, EmitError, Emitted, Kernel, Module};
pub use frame::{Frame, Vector};
pub use generate::{bindings_module, surface_module, GenerateError, Generated};
pub use graph::Graph;
pub use hoist::{hoist_constant_calls, hoisted_name};
pub use interface::{InputKind, InterfaceError, MAX_ORDER};
pub use interp::Env;
pub use lower::{Checkpoint, OpCount, Program};
pub use mechanics::{Surface, SurfaceError};
pub use model::{Binding, BindingKind, Model, Value};
pub use node::{Func, Id, Node, Num, SymId};
pub use parse::ParseError;
pub use simplify::{expand_one_level, factor_sum, Simplifier};
pub use symbol::{Symbol, SymbolKind};
