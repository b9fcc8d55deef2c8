//! Criterion bench of the generated peristome kernels given their jets (one acceleration
//! evaluation is the integrator's inner call, portable and as dispatched to this CPU's widest
//! instruction set; the metric; the normal), and of filling the jets themselves from a model
//! config (splines, base curve, arc length).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use peristome::generated::peristome as k;
use peristome::kernels::Peristome;
use peristome_runtime::{ModelConfig, Surface};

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
        _sin_phi: 0.5f64.sin(),
        _cos_phi: 0.5f64.cos(),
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
    // What the integrator calls: the same kernel in the widest instruction set this CPU has.
    let fields = j.to_fields();
    c.bench_function("accel_dispatched", |b| {
        b.iter(|| {
            Peristome::dispatched_accel(
                black_box(&fields),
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

    let (file, text) = peristome::presets::DEFAULT;
    let config = ModelConfig::parse(text, file).expect("preset parses");
    let surface = Surface::new(config, file, &Peristome).expect("preset feeds the model");
    let mut jets = vec![0.0; surface.len()];
    c.bench_function("jets", |b| {
        b.iter(|| surface.fill(black_box(1.1), black_box(&mut jets)))
    });
    surface.fill(1.1, &mut jets);
    c.bench_function("jets_varying", |b| {
        b.iter(|| surface.fill_varying(black_box(1.1), black_box(&mut jets)))
    });
    let ss: Vec<f64> = (0..64).map(|i| 0.05 * i as f64).collect();
    c.bench_function("jets_varying_64_points", |b| {
        b.iter(|| {
            for s in &ss {
                surface.fill_varying(black_box(*s), black_box(&mut jets));
            }
        })
    });
    c.bench_function("jets_then_accel", |b| {
        b.iter(|| {
            surface.fill(black_box(1.1), &mut jets);
            let fields = jets.as_slice().try_into().expect("sized");
            Peristome::dispatched_accel(fields, 1.1, black_box(0.4), 0.2, -0.3)
        })
    });
}

criterion_group!(benches, kernels);
criterion_main!(benches);
