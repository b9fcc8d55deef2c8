//! The depth-first emission order: the order before the list scheduler (commit 56cab13), kept
//! because on some kernels it keeps fewer values live (see [`super::schedule`]).

use super::{batches, Lane, Step};
use crate::back::lower::{operands, Program, Value};

/// Marks every value `roots` depend on, the roots included.
fn closure(program: &Program, roots: &[Value]) -> Vec<bool> {
    let mut seen = vec![false; program.ops().len()];
    for v in program.live(roots) {
        seen[v.0 as usize] = true;
    }
    seen
}

/// Depth first from each output, the
/// operand with the larger Ershov number first, each batch's arguments then the batch, then
/// the rest in that order.
pub fn depth_first(program: &Program, outputs: &[Value]) -> (Vec<Step>, Vec<Option<Lane>>) {
    let n = program.ops().len();
    let mut need = vec![0u32; n];
    for (i, &op) in program.ops().iter().enumerate() {
        need[i] = match operands(op).as_slice() {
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
    let mut live = Vec::new();
    let mut stack: Vec<(Value, bool)> = outputs.iter().rev().map(|&r| (r, false)).collect();
    while let Some((v, expanded)) = stack.pop() {
        if placed[v.0 as usize] {
            continue;
        }
        if expanded {
            placed[v.0 as usize] = true;
            live.push(v);
            continue;
        }
        stack.push((v, true));
        let mut args = operands(program.op(v));
        args.sort_by_key(|a| need[a.0 as usize]);
        for a in args {
            if !placed[a.0 as usize] {
                stack.push((a, false));
            }
        }
    }
    let (batches, lanes) = batches(program, &live);
    let mut emitted = vec![false; n];
    let mut steps = Vec::new();
    for (batch, args) in batches.into_iter().enumerate() {
        let needed = closure(program, &args);
        for &v in &live {
            let i = v.0 as usize;
            if needed[i] && !emitted[i] && lanes[i].is_none() {
                emitted[i] = true;
                steps.push(Step::Op(v));
            }
        }
        steps.push(Step::SinCos { batch, args });
    }
    for &v in &live {
        if !emitted[v.0 as usize] && lanes[v.0 as usize].is_none() {
            steps.push(Step::Op(v));
        }
    }
    (steps, lanes)
}
