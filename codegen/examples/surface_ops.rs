//! Prints op counts of the surface kernels of a model file (a development aid).
use peristome_codegen::{emit, Model, Surface};
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let src = std::fs::read_to_string(&path).unwrap();
    let t = std::time::Instant::now();
    let mut m = Model::parse(&src, &path).unwrap_or_else(|e| panic!("{e}"));
    let surf = Surface::derive(&mut m).unwrap();
    let mut module = surf.module("x");
    module.kernels.push(surf.target_kernel());
    let out = emit(&m.graph, &module).unwrap();
    eprintln!("generated in {:?}, {} nodes", t.elapsed(), m.graph.len());
    for (k, c) in &out.reports {
        println!("{k}: {c}");
    }
    if std::env::args().nth(2).is_some() {
        println!("{}", out.code);
    }
    for (n, id) in [
        ("g11", surf.g11),
        ("g12", surf.g12),
        ("g22", surf.g22),
        ("c_t", surf.cross.c[0]),
        ("c_n", surf.cross.c[1]),
        ("c_b", surf.cross.c[2]),
        ("ps_t", surf.p_u.c[0]),
        ("ps_n", surf.p_u.c[1]),
        ("ps_b", surf.p_u.c[2]),
        ("pt_t", surf.p_v.c[0]),
        ("pt_n", surf.p_v.c[1]),
        ("pt_b", surf.p_v.c[2]),
    ] {
        eprintln!("{n} = {}", m.graph.show(id));
    }
}
#[allow(dead_code)]
fn unused() {}
