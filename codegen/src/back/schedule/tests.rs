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
    ("peristome", include_str!("../../../../models/peristome.model")),
    (
        "peristome_expanded",
        include_str!("../../../../models/peristome_expanded.model"),
    ),
    ("elliptic", include_str!("../../../../models/elliptic.model")),
    ("torus", include_str!("../../../../models/torus.model")),
];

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
                    assert!(done[a.0 as usize], "{name}: batch {batch} before its argument");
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

#[test]
fn every_kernel_is_scheduled_validly_with_fewer_values_live() {
    let mut report = String::new();
    for (name, g, k) in kernels() {
        let (program, outputs) = lower_kernel(&g, &k);
        let (steps, _) = schedule(&program, &outputs);
        check_valid(&name, &program, &outputs, &steps);
        let old_steps = depth_first(&program, &outputs);
        check_valid(&format!("{name} (depth first)"), &program, &outputs, &old_steps);
        let (new, old) = (
            max_live(&program, &steps, &outputs),
            max_live(&program, &old_steps, &outputs),
        );
        let excess = |steps: &[Step]| -> usize {
            live_counts(&program, steps, &outputs)
                .iter()
                .map(|&l| l.saturating_sub(16))
                .sum()
        };
        report.push_str(&format!(
            "{name}: {new} live at most, depth first {old}; excess {} against {}\n",
            excess(&steps),
            excess(&old_steps)
        ));
    }
    eprintln!("{report}");
    panic!();
}

#[test]
fn dump_peak() {
    for (name, g, k) in kernels() {
        if name != "peristome::accel" {
            continue;
        }
        let (program, outputs) = lower_kernel(&g, &k);
        let (steps, _) = schedule(&program, &outputs);
        let counts = live_counts(&program, &steps, &outputs);
        let peak = (0..counts.len()).max_by_key(|&t| counts[t]).unwrap();
        let mut def = vec![None; program.ops().len()];
        let mut uses = vec![Vec::new(); program.ops().len()];
        for (t, s) in steps.iter().enumerate() {
            if let Step::Op(v) = s {
                def[v.0 as usize] = Some(t);
                for a in distinct_operands(program.op(*v)) {
                    uses[a.0 as usize].push(t);
                }
            }
        }
        eprintln!("steps {} peak {} at {}", steps.len(), counts[peak], peak);
        for (i, d) in def.iter().enumerate() {
            if let Some(d) = *d {
                if free(program.ops()[i]) { continue; }
                let last = uses[i].last().copied().unwrap_or(steps.len());
                if d <= peak && last >= peak {
                    eprintln!("v{i} {:?} def {d} uses {:?}", program.ops()[i], uses[i]);
                }
            }
        }
    }
    panic!();
}
