//! The emission order of a kernel: depth first from the outputs, and every sine and cosine
//! gathered into batches, one `lanes.sin_cos` call (see [`crate::math::sincos::SinCos`]) per batch,
//! placed as soon as its arguments are known.
//!
//! A sine or cosine nested in another's argument (`sin(cos(x))`) goes in a later batch: batch k
//! holds the calls whose arguments contain calls of batch k - 1 at most. Sine and cosine of one
//! argument share its lane.

use crate::back::lower::{operands, Op, Program, Value};
use crate::expr::node::Func;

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
    for v in program.live(roots) {
        seen[v.0 as usize] = true;
    }
    seen
}

/// The values `roots` need, in an order that keeps few of them live at once: depth first from
/// each root, the operand that needs more registers (its Ershov number, counting the DAG as a
/// tree) first, so that its result waits while the smaller one is computed.
pub fn pressure_order(program: &Program, roots: &[Value]) -> Vec<Value> {
    let n = program.ops().len();
    let mut need = vec![0u32; n];
    for (i, &op) in program.ops().iter().enumerate() {
        let args = operands(op);
        need[i] = match args.as_slice() {
            [] => 1,
            [a] => need[a.0 as usize],
            [a, b] => {
                let (x, y) = (need[a.0 as usize], need[b.0 as usize]);
                if x == y {
                    x + 1
                } else {
                    x.max(y)
                }
            }
            _ => unreachable!("operations have at most two operands"),
        };
    }
    let mut placed = vec![false; n];
    let mut order = Vec::new();
    // (value, whether its operands are placed)
    let mut stack: Vec<(Value, bool)> = roots.iter().rev().map(|&r| (r, false)).collect();
    while let Some((v, expanded)) = stack.pop() {
        if placed[v.0 as usize] {
            continue;
        }
        if expanded {
            placed[v.0 as usize] = true;
            order.push(v);
            continue;
        }
        stack.push((v, true));
        let mut args = operands(program.op(v));
        // Pushed last is visited first: the larger need goes last.
        args.sort_by_key(|a| need[a.0 as usize]);
        for a in args {
            if !placed[a.0 as usize] {
                stack.push((a, false));
            }
        }
    }
    order
}
