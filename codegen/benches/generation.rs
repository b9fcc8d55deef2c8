//! Criterion bench of code generation: model text to formatted Rust, for the peristome model
//! (the product's real workload) and the torus.

use criterion::{criterion_group, criterion_main, Criterion};

const PERISTOME: &str = include_str!("../../models/peristome.model");
const TORUS: &str = include_str!("../../models/torus.model");

fn generation(c: &mut Criterion) {
    let mut group = c.benchmark_group("generate");
    group.sample_size(20);
    group.bench_function("peristome", |b| {
        b.iter(|| {
            peristome_codegen::surface_module(PERISTOME, "models/peristome.model")
                .expect("generates")
        })
    });
    group.bench_function("torus", |b| {
        b.iter(|| {
            peristome_codegen::surface_module(TORUS, "models/torus.model").expect("generates")
        })
    });
    group.bench_function("peristome_parse_only", |b| {
        b.iter(|| {
            peristome_codegen::Model::parse(PERISTOME, "models/peristome.model").expect("parses")
        })
    });
    group.finish();
}

criterion_group!(benches, generation);
criterion_main!(benches);
