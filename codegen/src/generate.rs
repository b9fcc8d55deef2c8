//! One-call entry points: model text in, formatted Rust and op counts out (used by the build
//! script and by `peristome codegen`).

use crate::back::emit::{
    emit, emit_with, module_inputs, EmitError, Emitted, Kernel, MathSource, Module,
};
use crate::back::interface::{
    declarations, idle_when_zero, input_kinds, interface_tokens, InputKind, InterfaceError,
};
use crate::back::lower::{OpCount, Program};
use crate::front::model::{BindingKind, Model, Value};
use crate::front::parse::ParseError;
use crate::mechanics::{Surface, SurfaceError};

/// Why a model file could not be turned into code.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    #[error(transparent)]
    Parse(#[from] ParseError),
    #[error("{file}: {reason}")]
    Surface { file: String, reason: SurfaceError },
    #[error("{file}: {reason}")]
    Emit { file: String, reason: EmitError },
    #[error("{file}: {reason}")]
    Interface {
        file: String,
        reason: InterfaceError,
    },
}

/// Generated code with its reports.
#[derive(Clone, Debug)]
pub struct Generated {
    pub emitted: Emitted,
    /// Op count of the target set (G_ij, P_s x P_theta, Euler-Lagrange right-hand sides), for
    /// surface models.
    pub target: Option<OpCount>,
    /// Nodes in the DAG after derivation and simplification.
    pub nodes: usize,
    /// What each input of the kernels is, in `INPUT_FIELDS` order (surface models only).
    pub inputs: Vec<InputKind>,
}

fn header(file: &str) -> String {
    format!("Generated from {file} by peristome-codegen.")
}

/// The surface kernels of a model file (see [`Surface`]), self-contained.
pub fn surface_module(src: &str, file: &str) -> Result<Generated, GenerateError> {
    surface_module_with(src, file, &MathSource::Inline)
}

/// The surface kernels of a model file, taking the elementary functions from `math`.
pub fn surface_module_with(
    src: &str,
    file: &str,
    math: &MathSource,
) -> Result<Generated, GenerateError> {
    let mut model = Model::parse(src, file)?;
    let surface = Surface::derive(&mut model).map_err(|reason| GenerateError::Surface {
        file: file.to_string(),
        reason,
    })?;
    let mut module = surface.module(&header(file));
    // The op-count target is measured before hoisting, as SymPy would count it.
    let target = count(&model, &surface.target_kernel());
    let nodes = model.graph.len();
    let hoisted = crate::back::hoist::hoist_constant_calls(&mut model.graph, &mut module);
    let mut emitted =
        emit_with(&model.graph, &module, math).map_err(|reason| GenerateError::Emit {
            file: file.to_string(),
            reason,
        })?;
    let fields = module_inputs(&model.graph, &module);
    let inputs = input_kinds(&mut model.graph, &fields, &hoisted, surface.u).map_err(|reason| {
        GenerateError::Interface {
            file: file.to_string(),
            reason,
        }
    })?;
    let (functions, constants) = declarations(&model, surface.u);
    let roots: Vec<_> = module
        .kernels
        .iter()
        .flat_map(|k| k.outputs.iter().map(|(_, id)| *id))
        .collect();
    let idle = idle_when_zero(&mut model.graph, &roots, &fields, &inputs, &constants);
    let tokens = interface_tokens(&inputs, &functions, &constants, &idle);
    let parsed = syn::parse_file(&tokens.to_string()).map_err(|e| GenerateError::Emit {
        file: file.to_string(),
        reason: EmitError::Unparsable(e.to_string()),
    })?;
    emitted.code.push('\n');
    emitted.code.push_str(&prettyplease::unparse(&parsed));
    Ok(Generated {
        emitted,
        target: Some(target),
        nodes,
        inputs,
    })
}

/// Every scalar definition of a model (vectors by their frame components) as one kernel of all
/// the model's variables: for inspecting models that are not surfaces.
pub fn bindings_module(src: &str, file: &str) -> Result<Generated, GenerateError> {
    let mut model = Model::parse(src, file)?;
    let mut outputs = Vec::new();
    let frame_names = model.frame.as_ref().map(|f| f.names.clone());
    for b in model.bindings() {
        if b.kind != BindingKind::Definition {
            continue;
        }
        match (b.value, &frame_names) {
            (Value::Scalar(id), _) => outputs.push((b.name.clone(), id)),
            (Value::Vector(v), Some(names)) => {
                for (n, c) in names.iter().zip(v.c) {
                    outputs.push((format!("{}_{}", b.name, n), c));
                }
            }
            (Value::Vector(_), None) => {}
        }
    }
    let mut simp = crate::expr::simplify::Simplifier::new();
    for (_, id) in &mut outputs {
        *id = simp.simplify(&mut model.graph, *id);
    }
    let module = Module {
        header: header(file),
        input_type: "Inputs".into(),
        kernels: vec![Kernel {
            name: "bindings".into(),
            output_type: "Bindings".into(),
            doc: "Every definition of the model.".into(),
            args: model.variables(),
            outputs,
            lanes: false,
            lanes_of: None,
        }],
    };
    let emitted = emit(&model.graph, &module).map_err(|reason| GenerateError::Emit {
        file: file.to_string(),
        reason,
    })?;
    Ok(Generated {
        emitted,
        target: None,
        nodes: model.graph.len(),
        inputs: Vec::new(),
    })
}

fn count(model: &Model, kernel: &Kernel) -> OpCount {
    let mut program = Program::new();
    let roots: Vec<_> = kernel
        .outputs
        .iter()
        .map(|(_, id)| program.lower(&model.graph, *id))
        .collect();
    program.count(&roots)
}
