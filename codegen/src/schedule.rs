//! The emission order of a kernel: every sine and cosine is gathered into batches, one
//! [`crate::sincos::sin_cos`] call per batch, placed as soon as its arguments are known.
//!
//! A sine or cosine nested in another's argument (`sin(cos(x))`) goes in a later batch: batch k
//! holds the calls whose arguments contain calls of batch k - 1 at most. Sine and cosine of one
//! argument share its lane.

use crate::lower::{operands, Op, Program, Value};
use crate::node::Func;

/// One step of a kernel body.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// An operation, emitted as one `let`.
    Op(Value),
    /// Batch `batch`: sine and cosine of each argument, one lane per argument.
    SinCos { batch: usize, args: Vec<Value> },
}

/// Where a sine or cosine is found after scheduling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lane {
    pub batch: usize,
    pub lane: usize,
    pub sine: bool,
}

/// The steps for the live values `live` (in dependency order) and the lane of every sine and
/// cosine, indexed like the program's ops.
pub fn schedule(program: &Program, live: &[Value]) -> (Vec<Step>, Vec<Option<Lane>>) {
    let n = program.ops().len();
    // depth: how many sine/cosine calls are nested at or below a value.
    let mut depth = vec![0usize; n];
    let mut batches: Vec<Vec<Value>> = Vec::new();
    let mut lanes = vec![None; n];
    for &v in live {
        let op = program.op(v);
        let below = operands(op)
            .into_iter()
            .map(|a| depth[a.0 as usize])
            .max()
            .unwrap_or(0);
        depth[v.0 as usize] = below;
        if let Op::Call(f @ (Func::Sin | Func::Cos), arg) = op {
            depth[v.0 as usize] = below + 1;
            if batches.len() <= below {
                batches.resize(below + 1, Vec::new());
            }
            let args = &mut batches[below];
            let lane = args.iter().position(|&a| a == arg).unwrap_or_else(|| {
                args.push(arg);
                args.len() - 1
            });
            lanes[v.0 as usize] = Some(Lane {
                batch: below,
                lane,
                sine: f == Func::Sin,
            });
        }
    }
    // Emit each batch's arguments (what is not emitted yet), then the batch, then the rest.
    let mut emitted = vec![false; n];
    let mut steps = Vec::with_capacity(live.len() + batches.len());
    for (batch, args) in batches.into_iter().enumerate() {
        let needed = closure(program, &args);
        for &v in live {
            let i = v.0 as usize;
            if needed[i] && !emitted[i] && lanes[i].is_none() {
                emitted[i] = true;
                steps.push(Step::Op(v));
            }
        }
        steps.push(Step::SinCos { batch, args });
    }
    for &v in live {
        if !emitted[v.0 as usize] && lanes[v.0 as usize].is_none() {
            steps.push(Step::Op(v));
        }
    }
    (steps, lanes)
}

/// Marks every value `roots` depend on, the roots included.
fn closure(program: &Program, roots: &[Value]) -> Vec<bool> {
    let mut seen = vec![false; program.ops().len()];
    let mut stack = roots.to_vec();
    while let Some(v) = stack.pop() {
        if !std::mem::replace(&mut seen[v.0 as usize], true) {
            stack.extend(operands(program.op(v)));
        }
    }
    seen
}
