//! The scheduler on the real models' kernels: a valid order (each value once, after its
//! operands, each batch after its arguments) that keeps fewer values live than the depth-first
//! order it replaced.

use super::*;
use crate::back::emit::{lower_kernel, Kernel};
use crate::back::hoist::hoist_constant_calls;
use crate::expr::graph::Graph;
use crate::front::model::Model;
use crate::mechanics::Surface;

const MODELS: [(&str, &str); 4] = [
    (
        "peristome",
        include_str!("../../../../models/peristome.model"),
    ),
    (
        "peristome_expanded",
        include_str!("../../../../models/peristome_expanded.model"),
    ),
    (
        "elliptic",
        include_str!("../../../../models/elliptic.model"),
    ),
    ("torus", include_str!("../../../../models/torus.model")),
];

/// Marks every value `roots` depend on, the roots included.
fn closure(program: &Program, roots: &[Value]) -> Vec<bool> {
    let mut seen = vec![false; program.ops().len()];
    for v in program.live(roots) {
        seen[v.0 as usize] = true;
    }
    seen
}

/// The most values live at once in `steps` for `outputs`: a value that takes a register (not
/// an input, a constant, or a lane of a batch's results, which are in memory) is live from its
/// step to its last user's, an output to the end.
fn max_live(program: &Program, steps: &[Step], outputs: &[Value]) -> usize {
    live_counts(program, steps, outputs)
        .into_iter()
        .max()
        .unwrap_or(0)
}

/// The count of values live at each step (see [`max_live`]).
fn live_counts(program: &Program, steps: &[Step], outputs: &[Value]) -> Vec<usize> {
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

/// Every kernel of every model, as the build script emits them (hoisted).
fn kernels() -> Vec<(String, Graph, Kernel)> {
    let mut all = Vec::new();
    for (name, src) in MODELS {
        let mut model = Model::parse(src, name).expect("the model parses");
        let surface = Surface::derive(&mut model).expect("a surface");
        let mut module = surface.module("test");
        hoist_constant_calls(&mut model.graph, &mut module);
        for k in module.kernels {
            all.push((format!("{name}::{}", k.name), model.graph.clone(), k));
        }
    }
    all
}

/// The order this scheduler replaced (commit 56cab13): depth first from each output, the
/// operand with the larger Ershov number first, each batch's arguments then the batch, then
/// the rest in that order.
fn depth_first(program: &Program, outputs: &[Value]) -> Vec<Step> {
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
    steps
}

/// Checks that `steps` computes every value `outputs` need exactly once, each after its
/// operands, sines and cosines by their batch, each batch after its arguments.
fn check_valid(name: &str, program: &Program, outputs: &[Value], steps: &[Step]) {
    let (_, lanes) = batches(program, &program.live(outputs));
    let mut done = vec![false; program.ops().len()];
    for step in steps {
        match step {
            Step::Op(v) => {
                let i = v.0 as usize;
                assert!(lanes[i].is_none(), "{name}: a sine or cosine as an op");
                assert!(!done[i], "{name}: v{i} twice");
                for a in operands(program.op(*v)) {
                    assert!(done[a.0 as usize], "{name}: v{i} before its operand");
                }
                done[i] = true;
            }
            Step::SinCos { batch, args } => {
                for a in args {
                    assert!(
                        done[a.0 as usize],
                        "{name}: batch {batch} before its argument"
                    );
                }
                for (i, l) in lanes.iter().enumerate() {
                    if l.is_some_and(|l| l.batch == *batch) {
                        done[i] = true;
                    }
                }
            }
        }
    }
    for v in program.live(outputs) {
        assert!(done[v.0 as usize], "{name}: v{} never computed", v.0);
    }
}

/// The values beyond the 16 vector registers, summed over the steps.
fn excess(program: &Program, steps: &[Step], outputs: &[Value]) -> usize {
    live_counts(program, steps, outputs)
        .iter()
        .map(|&l| l.saturating_sub(16))
        .sum()
}

#[test]
fn every_kernel_is_scheduled_validly_and_the_accels_keep_fewer_values_live() {
    let mut report = String::new();
    let mut accels = 0;
    for (name, g, k) in kernels() {
        let (program, outputs) = lower_kernel(&g, &k);
        let (steps, _) = schedule(&program, &outputs);
        check_valid(&name, &program, &outputs, &steps);
        let old = depth_first(&program, &outputs);
        check_valid(&format!("{name} (depth first)"), &program, &outputs, &old);
        let (most, most_old) = (
            max_live(&program, &steps, &outputs),
            max_live(&program, &old, &outputs),
        );
        let (beyond, beyond_old) = (
            excess(&program, &steps, &outputs),
            excess(&program, &old, &outputs),
        );
        report.push_str(&format!(
            "{name}: at most {most} live (depth first {most_old}), \
             {beyond} beyond 16 summed over the steps (depth first {beyond_old})\n"
        ));
        // Measured at this commit: the accels of the three peristome-like models at most 38,
        // 46 and 42 live against 43, 65 and 49, and 53 to 60 % of the depth-first excess.
        if k.name == "accel" && most_old > 16 {
            accels += 1;
            assert!(
                most < most_old,
                "{name}: {most} live against {most_old}\n{report}"
            );
            assert!(
                beyond * 3 <= beyond_old * 2,
                "{name}: {beyond} beyond 16 against {beyond_old}\n{report}"
            );
        }
    }
    eprint!("{report}");
    assert_eq!(accels, 3, "three accels beyond 16 registers\n{report}");
}
