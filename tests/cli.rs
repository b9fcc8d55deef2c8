//! Runs the `peristome` binary as a user would.

use assert_cmd::Command;

fn peristome() -> Command {
    Command::cargo_bin("peristome").expect("binary is built")
}

#[test]
fn codegen_prints_parsable_rust_and_op_counts_for_the_default_model() {
    let out = peristome().arg("codegen").output().unwrap();
    assert!(out.status.success());
    let code = String::from_utf8(out.stdout).unwrap();
    syn::parse_file(&code).expect("stdout is Rust");
    assert!(code.starts_with("// Generated from models/peristome.model"));
    for kernel in [
        "fn position",
        "fn metric",
        "fn normal",
        "fn accel",
        "fn energy",
    ] {
        assert!(code.contains(kernel), "missing {kernel}");
    }
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("target") && err.contains("ops:"), "{err}");
}

#[test]
fn codegen_of_a_file_matches_the_library() {
    let out = peristome()
        .args(["codegen", "models/torus.model"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let src = std::fs::read_to_string("models/torus.model").unwrap();
    let lib = peristome_codegen::surface_module(&src, "models/torus.model").unwrap();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), lib.emitted.code);
}

#[test]
fn codegen_reports_bad_models_with_position_and_exit_code() {
    let dir = std::env::temp_dir().join(format!("peristome-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.model");
    std::fs::write(
        &bad,
        "let s = variable();\nlet theta = variable();\nlet P = sin(s, theta);\n",
    )
    .unwrap();
    let out = peristome().arg("codegen").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("bad.model:3:9: `sin` takes 1 argument, found 2"),
        "{err}"
    );
    let missing = peristome()
        .args(["codegen", "no/such.model"])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8(missing.stderr)
        .unwrap()
        .contains("cannot read model file no/such.model"));
    std::fs::remove_dir_all(&dir).ok();
}
