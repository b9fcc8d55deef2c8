//! The scheduler on the real models' kernels: a valid order (each value once, after its
//! operands, each batch after its arguments), the one of the list and depth-first orders that
//! keeps fewer values live.

use super::live::live_counts;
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

/// The most values live at once in `steps` for `outputs`.
fn max_live(program: &Program, steps: &[Step], outputs: &[Value]) -> usize {
    live_counts(program, steps, outputs)
        .into_iter()
        .max()
        .unwrap_or(0)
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

#[test]
fn every_kernel_is_scheduled_validly_in_the_order_that_keeps_fewer_values_live() {
    let mut report = String::new();
    let mut list_wins = Vec::new();
    for (name, g, k) in kernels() {
        let (program, outputs) = lower_kernel(&g, &k);
        let (steps, lanes) = schedule(&program, &outputs);
        check_valid(&name, &program, &outputs, &steps);
        let (list, list_lanes) = list_order(&program, &outputs);
        check_valid(&format!("{name} (list)"), &program, &outputs, &list);
        let (depth, depth_lanes) = depth_first(&program, &outputs);
        check_valid(&format!("{name} (depth first)"), &program, &outputs, &depth);
        let [chosen, by_list, by_depth] =
            [&steps, &list, &depth].map(|s| excess(&program, s, &outputs));
        report.push_str(&format!(
            "{name}: at most {} live (list {}, depth first {}), beyond 16 summed over the \
             steps {chosen} (list {by_list}, depth first {by_depth})\n",
            max_live(&program, &steps, &outputs),
            max_live(&program, &list, &outputs),
            max_live(&program, &depth, &outputs),
        ));
        assert!(
            chosen <= by_list && chosen <= by_depth,
            "{name}: the chosen order is not the one with fewer values beyond 16\n{report}"
        );
        // The lanes returned are the chosen order's.
        let want = if steps == list {
            &list_lanes
        } else {
            &depth_lanes
        };
        assert_eq!(&lanes, want, "{name}: lanes of another order");
        if k.name == "accel" && by_list < by_depth {
            list_wins.push(name.clone());
        }
    }
    eprint!("{report}");
    // Measured at this commit: beyond 16, the list order 1,223 against depth first's 1,336 on
    // the peristome's accel and 2,851 against 4,540 on its expanded spelling's; 3,500 against
    // 2,900 on the elliptic model's (there depth first is emitted).
    assert_eq!(
        list_wins,
        ["peristome::accel", "peristome_expanded::accel"],
        "the list order keeps fewer values live on both spellings of the peristome's accel\n{report}"
    );
}
