//! Criterion bench of the generated peristome kernels given their jets: one acceleration
//! evaluation (the integrator's inner call), the metric and the normal.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use peristome::generated::peristome as k;

fn jets() -> k::Jets {
    // A point of an ellipse base curve with mild flare, tilt and ribs (values, not a fit).
    k::Jets {
        x: 0.9,
        y: -0.6,
        x_d1: 0.5,
        y_d1: 1.2,
        x_d2: -0.9,
        y_d2: 0.6,
        x_d3: -0.5,
        y_d3: -1.2,
        phi: 0.5,
        h2: 0.02,
        h2_d1: 0.01,
        h2_d2: 0.0,
        r0: 0.12,
        r0_d1: 0.01,
        r0_d2: -0.002,
        f: 0.3,
        f_d1: 0.05,
        f_d2: -0.01,
        varphi: 0.04,
        varphi_d1: 0.01,
        varphi_d2: 0.0,
        Theta: 0.1,
        Theta_d1: 0.02,
        Theta_d2: 0.0,
        eps: 0.01,
        omega: 60.0,
        m: 4.0,
        g: 1.0,
        lambda: 0.8,
    }
}

fn kernels(c: &mut Criterion) {
    let j = jets();
    c.bench_function("accel", |b| {
        b.iter(|| {
            k::accel(
                black_box(&j),
                black_box(1.1),
                black_box(0.4),
                black_box(0.2),
                black_box(-0.3),
            )
        })
    });
    c.bench_function("metric", |b| {
        b.iter(|| k::metric(black_box(&j), black_box(1.1), black_box(0.4)))
    });
    c.bench_function("normal", |b| {
        b.iter(|| k::normal(black_box(&j), black_box(1.1), black_box(0.4)))
    });
}

criterion_group!(benches, kernels);
criterion_main!(benches);
