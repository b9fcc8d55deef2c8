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

/// Generated code split into its top-level functions by name (`pub fn NAME` to the closing
/// brace) and everything between them (structs, constants, doc comments), without the file's
/// own comments and the op counts (which the counts test and the codegen report cover).
fn split(code: &str) -> (Vec<(String, String)>, String) {
    let mut functions = Vec::new();
    let mut rest = String::new();
    let mut chunks = code.split("\npub fn ");
    rest.push_str(chunks.next().unwrap_or(""));
    for f in chunks {
        let name = f[..f.find(['(', '<']).unwrap()].to_string();
        let end = f.find("\n}\n").map_or(f.len(), |e| e + 2);
        functions.push((name, f[..end].to_string()));
        rest.push_str(&f[end..]);
    }
    let rest = rest
        .lines()
        .filter(|l| !l.starts_with("//") && !l.contains("/// Cost:"))
        .collect::<Vec<_>>()
        .join("\n");
    (functions, rest)
}

#[test]
fn the_base_curve_from_the_fixed_axes_generates_the_peristome_accel() {
    // models/peristome_expanded.model builds R from e_x, e_y, e_z without declaring R' =
    // alpha T, and writes the rotation out: the generator finds the derivative (its
    // components equal alpha and 0 by their fingerprints) and contracts the rotation, so
    // every kernel that reads only derivatives of R is the peristome's code to the byte, and
    // so are the inputs, structs and interface. Position and energy read R itself, which
    // keeps the model's own spelling.
    let peristome = include_str!("../../models/peristome.model");
    let expanded = include_str!("../../models/peristome_expanded.model");
    let a = peristome_codegen::surface_module(peristome, "peristome.model").unwrap();
    let b = peristome_codegen::surface_module(expanded, "peristome_expanded.model").unwrap();
    let (a, a_rest) = split(&a.emitted.code);
    let (b, b_rest) = split(&b.emitted.code);
    assert!(a_rest == b_rest, "the code between the functions differs");
    assert_eq!(
        a.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    let mut same = Vec::new();
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        if !name.starts_with("position") && !name.starts_with("energy") {
            assert!(x == y, "{name} differs between the spellings");
            same.push(name.as_str());
        }
    }
    for kernel in [
        "accel",
        "accel_lanes_using",
        "metric",
        "normal",
        "tangents",
        "axes",
    ] {
        assert!(same.contains(&kernel), "{kernel} compared: {same:?}");
    }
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
    // What build.rs compiles: the same kernels, with sincos, exp, powi and f64x8 taken from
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
    assert!(shared.contains("pub use ::peristome_codegen::math::{exp, f64x8, powi, sincos};"));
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
