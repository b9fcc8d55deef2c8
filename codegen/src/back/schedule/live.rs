//! How many values a kernel body keeps live at each step: the measure by which
//! [`super::schedule`] picks an order (every value beyond the 16 vector registers spills).

use super::{distinct_operands, free, Step};
use crate::back::lower::{Program, Value};

/// The count of values live at each step: a value that takes a register (not an input, a
/// constant, or a lane of a batch's results, which are in memory) is live from its step to its
/// last user's, an output to the end.
pub(super) fn live_counts(program: &Program, steps: &[Step], outputs: &[Value]) -> Vec<usize> {
    let n = program.ops().len();
    let mut last = vec![None; n];
    for (t, step) in steps.iter().enumerate() {
        let used = match step {
            Step::Op(v) => distinct_operands(program.op(*v)),
            Step::SinCos { args, .. } => args.clone(),
        };
        for a in used {
            last[a.0 as usize] = Some(t);
        }
    }
    for &o in outputs {
        last[o.0 as usize] = Some(steps.len());
    }
    // +1 where a value is born, -1 after its last use.
    let mut delta = vec![0i64; steps.len() + 2];
    for (t, step) in steps.iter().enumerate() {
        if let Step::Op(v) = step {
            if free(program.op(*v)) {
                continue;
            }
            if let Some(end) = last[v.0 as usize] {
                delta[t] += 1;
                delta[end + 1] -= 1;
            }
        }
    }
    let mut live = 0i64;
    delta
        .into_iter()
        .map(|d| {
            live += d;
            live as usize
        })
        .collect()
}

/// The values beyond the 16 vector registers, summed over the steps.
pub fn excess(program: &Program, steps: &[Step], outputs: &[Value]) -> usize {
    live_counts(program, steps, outputs)
        .iter()
        .map(|&l| l.saturating_sub(16))
        .sum()
}
