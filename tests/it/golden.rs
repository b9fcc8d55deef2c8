//! Golden copy of the generated code of the torus model: fails when the committed snapshot is
//! stale; `PERISTOME_BLESS=1 cargo test --test it golden` rewrites it after an intended change.

use std::path::Path;

#[test]
fn torus_kernels_match_the_committed_snapshot() {
    let src = std::fs::read_to_string("models/torus.model").expect("torus model");
    let generated =
        peristome_codegen::surface_module(&src, "models/torus.model").expect("generates");
    let golden = Path::new("tests/golden/torus.rs");
    if std::env::var_os("PERISTOME_BLESS").is_some() {
        std::fs::write(golden, &generated.emitted.code).expect("writes snapshot");
        return;
    }
    let committed =
        std::fs::read_to_string(golden).expect("snapshot exists (run with PERISTOME_BLESS=1)");
    assert!(
        committed == generated.emitted.code,
        "tests/golden/torus.rs is stale: rerun with PERISTOME_BLESS=1 if the change is intended"
    );
}

#[test]
fn generation_is_byte_identical_across_runs() {
    let src = include_str!("../../models/peristome.model");
    let a = peristome_codegen::surface_module(src, "models/peristome.model").unwrap();
    let b = peristome_codegen::surface_module(src, "models/peristome.model").unwrap();
    assert_eq!(a.emitted.code, b.emitted.code);
}

#[test]
fn the_rotation_written_out_generates_the_peristome_program() {
    // cos(theta + Theta) and sin(theta + Theta) spelled with the angle-addition formulas: the
    // model's formulas are contracted back, so every kernel is the same code to the byte.
    let src = include_str!("../../models/peristome.model");
    let contracted = "let c = cos(theta + Theta);\nlet sn = sin(theta + Theta);";
    let written_out = "let c = cos(Theta) * cos(theta) - sin(Theta) * sin(theta);\n\
                       let sn = sin(Theta) * cos(theta) + cos(Theta) * sin(theta);";
    assert!(
        src.contains(contracted),
        "the model spells the rotation as expected"
    );
    let expanded = src.replace(contracted, written_out);
    let a = peristome_codegen::surface_module(src, "peristome.model").unwrap();
    let b = peristome_codegen::surface_module(&expanded, "peristome.model").unwrap();
    assert!(
        a.emitted.code == b.emitted.code,
        "the spellings generate different code"
    );
}

#[test]
fn peristome_target_set_stays_within_330_operations() {
    // G11, G12, G22, P_s x P_theta and the two Euler-Lagrange right-hand sides, after CSE,
    // counted as sympy.count_ops counts: 386 with the Christoffel terms from the metric's
    // derivatives, 327 from the second derivatives of P; a regression here is a real one.
    let src = include_str!("../../models/peristome.model");
    let generated = peristome_codegen::surface_module(src, "models/peristome.model").unwrap();
    let target = generated
        .target
        .expect("surface models report the target set");
    assert!(target.total() <= 330, "target set grew to {target}");
}

#[test]
fn the_built_modules_share_one_copy_of_the_elementary_functions() {
    // What build.rs compiles: the same kernels, with sincos, exp, powi and f64x4 taken from
    // peristome_codegen::math instead of copied in.
    use peristome_codegen::{surface_module_with, MathSource};
    let src = include_str!("../../models/peristome.model");
    let alone = peristome_codegen::surface_module(src, "models/peristome.model").unwrap();
    let shared = surface_module_with(
        src,
        "models/peristome.model",
        &MathSource::Path("::peristome_codegen::math".into()),
    )
    .unwrap();
    let (alone, shared) = (&alone.emitted.code, &shared.emitted.code);
    assert!(alone.contains("pub mod sincos {") && alone.contains("pub mod exp {"));
    assert!(!shared.contains("pub mod sincos {") && !shared.contains("pub mod exp {"));
    assert!(shared.contains("pub use ::peristome_codegen::math::{exp, f64x4, powi, sincos};"));
    // Everything before the functions' modules is the same text.
    let kernels = |code: &str| {
        code[..code
            .find("pub mod sincos")
            .or(code.find("pub use ::"))
            .unwrap()]
            .to_string()
    };
    assert_eq!(kernels(alone), kernels(shared));
    // And so is the interface after them.
    let interface = |code: &str| code[code.find("pub mod interface").unwrap()..].to_string();
    assert_eq!(interface(alone), interface(shared));
}
