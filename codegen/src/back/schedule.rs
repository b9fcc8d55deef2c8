//! The emission order of a kernel: every sine and cosine gathered into batches, one
//! `lanes.sin_cos` call (see [`crate::math::sincos::SinCos`]) per batch, and before each batch
//! only what its arguments need; the operations between two batches (and after the last) in
//! an order that keeps few values live at once (a bottom-up list scheduler, see [`schedule`]),
//! since the compiler mostly keeps the order of a long straight-line body and every value
//! beyond the 16 vector registers spills.
//!
//! A sine or cosine nested in another's argument (`sin(cos(x))`) goes in a later batch: batch k
//! holds the calls whose arguments contain calls of batch k - 1 at most. Sine and cosine of one
//! argument share its lane.

use crate::back::lower::{operands, Op, Program, Value};
use crate::expr::node::Func;

mod depth_first;
mod live;

pub use depth_first::depth_first;
pub use live::excess;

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

/// The steps computing `outputs` and the lane of every sine and cosine, indexed like the
/// program's ops: the order of [`list_order`] or of [`depth_first`], whichever keeps fewer
/// values beyond the 16 vector registers summed over the steps (ties to the list order). The
/// list order wins on most kernels (on the peristome's accel 1,223 against 1,336), but not on
/// every one (the elliptic model's accel: 3,500 against 2,900); the two orders compute the same
/// operations, so the choice changes no bit of any result.
pub fn schedule(program: &Program, outputs: &[Value]) -> (Vec<Step>, Vec<Option<Lane>>) {
    let list = list_order(program, outputs);
    let depth = depth_first(program, outputs);
    if excess(program, &depth.0, outputs) < excess(program, &list.0, outputs) {
        depth
    } else {
        list
    }
}

/// The bottom-up list order: the steps computing `outputs` and the lane of every sine and
/// cosine, indexed like the program's ops.
///
/// Inputs and constants first (they only name things). Then, from the end backwards (the
/// order is found in reverse, as in bottom-up list scheduling): the operations after the last
/// batch, that batch, the operations its arguments need that no earlier batch needs, and so on.
/// In each stretch, among the operations whose users are all placed, the one that adds the
/// fewest values to those live (its operands not live yet, minus itself); ties go to the one
/// that has been live longest (its last user placed earliest: this closes the longest live
/// ranges first, which halves the values beyond 16 against picking the newest, depth first),
/// then to the lowest index.
pub fn list_order(program: &Program, outputs: &[Value]) -> (Vec<Step>, Vec<Option<Lane>>) {
    let live = program.live(outputs);
    let (batches, lanes) = batches(program, &live);
    let n = program.ops().len();
    // The stretch of a value: the first batch whose arguments need it, else the last stretch.
    let mut stretch = vec![batches.len(); n];
    for (b, args) in batches.iter().enumerate().rev() {
        for v in program.live(args) {
            stretch[v.0 as usize] = b;
        }
    }
    let mut steps: Vec<Step> = live
        .iter()
        .filter(|v| free(program.op(**v)))
        .map(|&v| Step::Op(v))
        .collect();
    // Users not placed yet; whether a value is live (an output, or a user is placed) and when
    // it became so.
    let mut waiting = vec![0u32; n];
    for &v in &live {
        for a in distinct_operands(program.op(v)) {
            waiting[a.0 as usize] += 1;
        }
    }
    let mut since: Vec<Option<usize>> = vec![None; n];
    let mut clock = 0usize;
    for &o in outputs {
        since[o.0 as usize].get_or_insert(0);
    }
    // Places `v` (backwards): its operands' users wait for one fewer, and they are live.
    let place = |v: Value, waiting: &mut [u32], since: &mut [Option<usize>], clock: &mut usize| {
        for a in distinct_operands(program.op(v)) {
            waiting[a.0 as usize] -= 1;
            if since[a.0 as usize].is_none() {
                *clock += 1;
                since[a.0 as usize] = Some(*clock);
            }
        }
    };
    let mut backwards = Vec::with_capacity(live.len() + batches.len());
    for s in (0..=batches.len()).rev() {
        if let Some(args) = batches.get(s) {
            backwards.push(Step::SinCos {
                batch: s,
                args: args.clone(),
            });
            for (i, lane) in lanes.iter().enumerate() {
                if lane.is_some_and(|l| l.batch == s) {
                    place(Value(i as u32), &mut waiting, &mut since, &mut clock);
                }
            }
        }
        let mut todo: Vec<Value> = live
            .iter()
            .copied()
            .filter(|v| {
                let i = v.0 as usize;
                stretch[i] == s && !free(program.op(*v)) && lanes[i].is_none()
            })
            .collect();
        while !todo.is_empty() {
            let mut best: Option<(usize, Option<usize>, usize)> = None;
            for (k, &v) in todo.iter().enumerate() {
                if waiting[v.0 as usize] > 0 {
                    continue;
                }
                let new = distinct_operands(program.op(v))
                    .into_iter()
                    .filter(|a| {
                        let i = a.0 as usize;
                        since[i].is_none() && !free(program.op(*a)) && lanes[i].is_none()
                    })
                    .count();
                // Unplaced values are all live (all their users are placed); `since` is set.
                let key = (new, since[v.0 as usize], k);
                if best.is_none_or(|b| key < b) {
                    best = Some(key);
                }
            }
            let (_, _, k) = best.expect("an operation whose users are all placed");
            let v = todo.remove(k);
            place(v, &mut waiting, &mut since, &mut clock);
            backwards.push(Step::Op(v));
        }
    }
    steps.extend(backwards.into_iter().rev());
    (steps, lanes)
}

/// The batches of sine and cosine arguments and the lane of every sine and cosine (`live` in
/// dependency order).
fn batches(program: &Program, live: &[Value]) -> (Vec<Vec<Value>>, Vec<Option<Lane>>) {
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
    (batches, lanes)
}

/// Whether a value takes no register of its own: an input (read from the inputs struct where
/// it is used) or a constant (a literal).
fn free(op: Op) -> bool {
    matches!(op, Op::Input(_) | Op::Const(_))
}

/// The operands of an operation, each once (`x * x` uses `x` once).
fn distinct_operands(op: Op) -> Vec<Value> {
    let mut args = operands(op);
    args.dedup();
    args
}

#[cfg(test)]
mod tests;
