//! Any surface model runs end to end: every file in models/ is compiled and listed, a config
//! selects one and gives exactly what it declares (or gets an error at its line), and the same
//! surface written as different models ends every seed alike.

use crate::support;

use peristome::loaded::Loaded;
use peristome_runtime::{run_trajectories, seed_surface, Outcome, Seed};
use support::cli::{assert_success, json_of, peristome};

const EXAMPLE: &str = include_str!("../../presets/example.toml");

/// The model files in models/, read from the folder (not from the registry).
fn model_files() -> Vec<String> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/models");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "model"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn every_model_file_is_compiled_and_listed_with_its_tables() {
    let files = model_files();
    assert!(files.len() >= 4, "{files:?}");
    let registered: Vec<&str> = peristome::models::MODELS.iter().map(|m| m.name).collect();
    assert_eq!(registered, files);
    let listed = json_of(&peristome().args(["models", "--json"]).output().unwrap());
    let listed = listed.as_array().unwrap();
    let names: Vec<&str> = listed.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(names, files);
    let entry = |name: &str| listed.iter().find(|m| m["name"] == name).unwrap().clone();
    let strings = |v: &serde_json::Value| -> Vec<String> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap().to_string())
            .collect()
    };
    // What the model files say (read by eye): elliptic declares `bulge` and `k`, the torus
    // `a` and `r` and no ribs.
    let elliptic = entry("elliptic");
    assert!(strings(&elliptic["parameters"]).contains(&"bulge".to_string()));
    assert_eq!(strings(&elliptic["constants"]), ["k"]);
    assert_eq!(elliptic["ribs"], true);
    let torus = entry("torus");
    assert_eq!(strings(&torus["parameters"]), ["theta1", "theta2"]);
    assert_eq!(strings(&torus["constants"]), ["a", "r"]);
    assert_eq!(torus["ribs"], false);
    assert_eq!(torus["base_curve"], false);
    let text = peristome().arg("models").output().unwrap();
    assert_success(&text);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("torus (models/torus.model)"), "{text}");
}

/// The 1-based line of the first line of `text` that starts with `prefix`.
fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starts with {prefix}"))
        + 1
}

/// The error of loading `text`, which must fail.
fn error_of(text: &str) -> String {
    format!("{:#}", Loaded::from_text(text, "my.toml").unwrap_err())
}

#[test]
fn a_config_selects_a_model_by_name_and_an_unknown_name_lists_the_models() {
    let text = EXAMPLE.replace("name = \"example\"", "name = \"x\"\nmodel = \"nosuch\"");
    let e = error_of(&text);
    let line = line_of(&text, "model =");
    assert!(e.starts_with(&format!("my.toml:{line}:")), "{e}");
    assert!(e.contains("`nosuch`"), "{e}");
    for name in model_files() {
        assert!(e.contains(&name), "{e} should list {name}");
    }
    // Without the key: the peristome.
    assert_eq!(
        Loaded::from_text(EXAMPLE, "e.toml").unwrap().model.name,
        "peristome"
    );
}

#[test]
fn a_config_gives_exactly_what_its_model_declares_or_the_error_says_where() {
    let elliptic = include_str!("../../presets/elliptic.toml");
    let torus = include_str!("../../presets/torus.toml");
    // (config text, the line the error is at, words the message has)
    let cases: Vec<(String, usize, Vec<&str>)> = vec![
        {
            let t = elliptic.replace("bulge  = [0.0, 0.5, 1.0, 0.5, 0.0]", "");
            let line = line_of(&t, "[parameters]");
            (t, line, vec!["missing the table `bulge`", "h2, r0"])
        },
        {
            let t = EXAMPLE.replace("[flaring]", "bulge = [0.0, 0.0, 0.0, 0.0, 0.0]\n[flaring]");
            let line = line_of(&t, "bulge");
            (
                t,
                line,
                vec!["declares no function `bulge`", "model `peristome`"],
            )
        },
        {
            let t = format!("{EXAMPLE}\n[constants]\nk = 1.0\n");
            let line = line_of(&t, "k = 1.0");
            (t, line, vec!["declares no scalar `k`", "[constants] none"])
        },
        {
            let t = elliptic.replace("k = -0.2", "");
            let line = line_of(&t, "[constants]");
            (t, line, vec!["missing the scalar `k`", "[constants] k"])
        },
        {
            let t = elliptic.replace("k = -0.2", "k = -0.2\nphi = 0.3");
            let line = line_of(&t, "phi = 0.3");
            (t, line, vec!["`phi` is set by [orientation] tilt"])
        },
        {
            let t = format!("{torus}\n[ribs]\nheight = 0.01\nwavenumber = 10.0\nsharpness = 4\n");
            let line = line_of(&t, "[ribs]");
            (t, line, vec!["model `torus` has no ribs"])
        },
        {
            let t = format!("{torus}\n[flaring]\nscale = 2.0\n");
            let line = line_of(&t, "scale = 2.0");
            (t, line, vec!["multiplies the function `f`"])
        },
        {
            let t = torus.replace("theta2 = [2.6, 2.6, 2.6]", "");
            let line = line_of(&t, "[parameters]");
            (t, line, vec!["missing the table `theta2`"])
        },
    ];
    for (text, line, words) in cases {
        let e = error_of(&text);
        assert!(e.starts_with(&format!("my.toml:{line}:")), "{e}");
        for w in words {
            assert!(e.contains(w), "`{e}` should say `{w}`");
        }
    }
}

/// The outcome of every seed at spacing `delta` on `text` (seeds with their positions).
fn outcomes(text: &str, delta: f64) -> Vec<(Seed, Outcome)> {
    let loaded = Loaded::from_text(text, "case.toml").unwrap();
    let (surface, settings) = loaded.surface().unwrap();
    let seeds = seed_surface(&surface, loaded.kernels(), delta, 100_000).unwrap();
    let runs = run_trajectories(&surface, loaded.kernels(), &seeds, &settings).unwrap();
    seeds
        .into_iter()
        .zip(runs.iter().map(|r| r.outcome()))
        .collect()
}

/// Every seed of `b` is where `a` has it (to rounding) and ends the same way.
fn assert_same_outcomes(what: &str, a: &[(Seed, Outcome)], b: &[(Seed, Outcome)]) {
    assert_eq!(a.len(), b.len(), "{what}: seed counts");
    for (k, ((sa, oa), (sb, ob))) in a.iter().zip(b).enumerate() {
        assert!(
            (sa.s - sb.s).abs() < 1e-12 && (sa.theta - sb.theta).abs() < 1e-12,
            "{what}: seed {k} at {sa:?} and {sb:?}"
        );
        assert_eq!(oa, ob, "{what}: seed {k} at {sa:?}");
    }
}

/// A preset of the peristome as a config of another model: `model` and `extra` lines added.
fn as_model(text: &str, model: &str, extra_parameters: &str, constants: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        out.push_str(line);
        out.push('\n');
        if line.starts_with("name =") {
            out.push_str(&format!("model = \"{model}\"\n"));
        }
        if line.starts_with("[parameters]") {
            out.push_str(extra_parameters);
        }
    }
    out.push_str(constants);
    out
}

const PERISTOME_PRESETS: [&str; 7] = [
    "example",
    "cylindrical",
    "flared",
    "ribbed",
    "toothed",
    "steep",
    "raised",
];

#[test]
fn the_peristome_written_another_way_ends_every_seed_alike() {
    for name in PERISTOME_PRESETS {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        let expanded = as_model(text, "peristome_expanded", "", "");
        assert_same_outcomes(name, &outcomes(text, 0.1), &outcomes(&expanded, 0.1));
    }
}

#[test]
fn a_cross_section_stretched_by_one_ends_every_seed_as_the_peristome() {
    for name in PERISTOME_PRESETS {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        let unstretched = as_model(
            text,
            "elliptic",
            "bulge = [0.3, 0.5, 1.0, 0.5, 0.2]\n",
            "\n[constants]\nk = 0.0\n",
        );
        assert_same_outcomes(name, &outcomes(text, 0.1), &outcomes(&unstretched, 0.1));
    }
    // And a real stretch changes the surface: the elliptic preset is not the example.
    let stretched = outcomes(include_str!("../../presets/elliptic.toml"), 0.1);
    assert_ne!(stretched.len(), outcomes(EXAMPLE, 0.1).len());
}

#[test]
fn the_torus_model_ends_every_seed_as_the_peristome_with_a_round_tube() {
    // The peristome with h2 = f = varphi = Theta = 0 and r0 = r is the torus translated by r
    // along B, which changes no trajectory.
    let peristome = "name = \"round\"\n[base_curve]\nkind = \"ellipse\"\na = 1.0\nb = 1.0\n\
        [orientation]\ntilt = 0.6\n[parameters]\ns = [0.0, 1.5707963267948966, 3.141592653589793]\n\
        h2 = [0.0, 0.0, 0.0]\nr0 = [0.25, 0.25, 0.25]\nf = [0.0, 0.0, 0.0]\n\
        varphi = [0.0, 0.0, 0.0]\nTheta = [0.0, 0.0, 0.0]\ntheta1 = [-1.4, -1.4, -1.4]\n\
        theta2 = [2.6, 2.6, 2.6]\n";
    let torus = include_str!("../../presets/torus.toml");
    assert_same_outcomes("torus", &outcomes(peristome, 0.1), &outcomes(torus, 0.1));
}

// The hash the summaries use, written again here: FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in bytes {
        hash ^= u64::from(*byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{hash:016x}")
}

#[test]
fn capture_verify_and_probe_run_a_model_with_a_new_scalar_and_function() {
    let root = env!("CARGO_MANIFEST_DIR");
    let capture = json_of(
        &peristome()
            .args(["capture", "elliptic", "--delta", "0.1", "--json"])
            .output()
            .unwrap(),
    );
    assert_eq!(capture["model"], "elliptic");
    let model = std::fs::read(format!("{root}/models/elliptic.model")).unwrap();
    let config = std::fs::read(format!("{root}/presets/elliptic.toml")).unwrap();
    assert_eq!(capture["model_hash"], fnv1a(&model).as_str());
    assert_eq!(capture["config_hash"], fnv1a(&config).as_str());
    let seeds = capture["seeds"].as_u64().unwrap();
    assert!(seeds > 100, "{capture}");
    assert_eq!(capture["failed"], 0);
    let verify = peristome()
        .args(["verify", "elliptic", "--points", "50"])
        .output()
        .unwrap();
    assert_success(&verify);
    let probe = json_of(
        &peristome()
            .args([
                "probe",
                "elliptic",
                "--s",
                "1.5707963267948966",
                "--theta",
                "0.0",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    assert_eq!(probe["model"], "elliptic");
    // At s = pi/2 the stretch is 1 + k bulge = 0.8, so the N component of P - R is 0.8 times
    // the peristome's there; B components agree.
    let plain = json_of(
        &peristome()
            .args([
                "probe",
                "example",
                "--s",
                "1.5707963267948966",
                "--theta",
                "0.0",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    let (pe, pp) = (&probe["p_frame"], &plain["p_frame"]);
    // R at s = pi / 2 of the ellipse (1, 1.5): its N component is (x' y - x y') / alpha = -1.
    let r_n = -1.0;
    let (ne, np) = (pe[1].as_f64().unwrap() - r_n, pp[1].as_f64().unwrap() - r_n);
    assert!((ne - 0.8 * np).abs() < 1e-12, "{ne} against 0.8 x {np}");
    assert!((pe[2].as_f64().unwrap() - pp[2].as_f64().unwrap()).abs() < 1e-12);
}

#[test]
fn an_input_the_generator_finds_idle_at_zero_changes_nothing_there() {
    use peristome::kernels::Peristome;
    use peristome_runtime::{Input, Lcg, SurfaceKernels};
    let interface = Peristome.interface();
    let lambda = interface
        .inputs
        .iter()
        .position(|i| *i == Input::ArcLength)
        .unwrap();
    assert!(interface.idle_when_zero.contains(&(lambda, "eps")));
    // The smooth example: lambda is filled with 0. With its true value every kernel gives the
    // same bits.
    let loaded = Loaded::from_text(EXAMPLE, "example.toml").unwrap();
    let (surface, _) = loaded.surface().unwrap();
    let mut rng = Lcg(7);
    let (mut idle, mut real) = (vec![0.0; surface.len()], vec![0.0; surface.len()]);
    for _ in 0..200 {
        let s = surface.sn() * rng.next_f64();
        let (t1, t2) = surface.edges(s);
        let theta = t1 + (t2 - t1) * rng.next_f64();
        surface.fill(s, &mut idle);
        assert_eq!(idle[lambda], 0.0);
        real.copy_from_slice(&idle);
        real[lambda] = surface.arc_length.value(s);
        assert!(s < 1e-3 || real[lambda] > 0.0);
        let k = &Peristome;
        assert_eq!(
            k.accel(&idle, s, theta, 0.3, -0.2),
            k.accel(&real, s, theta, 0.3, -0.2)
        );
        assert_eq!(k.position(&idle, s, theta), k.position(&real, s, theta));
        assert_eq!(k.metric(&idle, s, theta), k.metric(&real, s, theta));
        assert_eq!(k.normal(&idle, s, theta), k.normal(&real, s, theta));
    }
}
