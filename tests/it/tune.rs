//! `peristome tune`'s HTTP API on a real server (the built binary on port 0): its numbers are
//! the CLI's to the bit, foreign and tokenless requests get 403, bad requests a JSON error with
//! the server still answering, a newer request stops an older capture, and saving writes only
//! the allowed file, keeping its comments.

use serde_json::{json, Value};

use crate::support::cli::{json_of, peristome, scratch};
use crate::support::tune::Tuner;

const EXAMPLE: &str = include_str!("../../presets/example.toml");

/// The numbers of `a` and `b` at `key` are the same bits (objects and arrays recursively).
fn same_bits(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: Vec<_> = x.keys().collect();
            assert_eq!(keys, y.keys().collect::<Vec<_>>(), "{at}: keys");
            for k in x.keys() {
                same_bits(&x[k], &y[k], &format!("{at}.{k}"));
            }
        }
        (Value::Number(x), Value::Number(y)) if x.is_f64() || y.is_f64() => assert_eq!(
            x.as_f64().unwrap().to_bits(),
            y.as_f64().unwrap().to_bits(),
            "{at}: {x} != {y}"
        ),
        _ => assert_eq!(a, b, "{at}"),
    }
}

#[test]
fn tune_api_gives_the_clis_numbers_to_the_bit() {
    let tuner = Tuner::start(&["example"]);
    for mu in [None, Some(0.3)] {
        let mut body = json!({ "config": EXAMPLE, "delta": 0.05, "capture": true });
        let mut surface = peristome();
        surface.args(["surface", "presets/example.toml", "--json"]);
        if let Some(mu) = mu {
            body["mu"] = json!(mu);
            surface.args(["--mu", &mu.to_string()]);
        }
        let (status, api) = tuner.post("/api/evaluate", &body);
        assert_eq!(status, 200, "{api}");
        let cli = json_of(&surface.output().unwrap());
        for key in [
            "measures",
            "area",
            "area_error",
            "mu",
            "stable_area",
            "stable_fraction",
        ] {
            same_bits(&api[key], &cli[key], key);
        }
        let mut cli = json_of(
            &peristome()
                .args([
                    "capture",
                    "presets/example.toml",
                    "--delta",
                    "0.05",
                    "--json",
                ])
                .output()
                .unwrap(),
        );
        let mut capture = api["capture"].clone();
        assert_eq!(capture["config"], "presets/example.toml");
        capture["config"] = Value::Null;
        cli["config"] = Value::Null;
        same_bits(&capture, &cli, "capture");
    }
    // The mesh for the page: both halves of a 61 x 21 grid welded on x = 0, fields per
    // vertex: as many vertices as `peristome surface` makes of that grid, and 4 triangles per
    // grid cell (two per half).
    let (status, api) = tuner.post("/api/evaluate", &json!({ "config": EXAMPLE, "mesh": true }));
    assert_eq!(status, 200, "{api}");
    let mesh = &api["mesh"];
    let surface = json_of(
        &peristome()
            .args([
                "surface",
                "presets/example.toml",
                "--grid",
                "61",
                "21",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    let vertices = surface["vertices"].as_u64().unwrap() as usize;
    assert!(vertices < 2 * 61 * 21, "the halves are welded: {vertices}");
    assert_eq!(mesh["positions"].as_array().unwrap().len(), 3 * vertices);
    assert_eq!(mesh["faces"].as_array().unwrap().len(), 3 * 4 * 60 * 20);
    for field in ["height", "friction_ratio", "stable"] {
        assert_eq!(mesh[field].as_array().unwrap().len(), vertices, "{field}");
    }
    assert!(api.get("capture").is_none(), "no capture unless asked");
    assert_eq!(api["controls"]["tables"]["r0"][4], 0.16);
    // The page's capture request after that one reuses its surface numbers: still the CLI's.
    let (status, again) = tuner.post(
        "/api/evaluate",
        &json!({ "config": EXAMPLE, "capture": true, "mesh": true }),
    );
    assert_eq!(status, 200, "{again}");
    let cli = json_of(
        &peristome()
            .args(["surface", "presets/example.toml", "--json"])
            .output()
            .unwrap(),
    );
    for key in ["measures", "area", "stable_fraction"] {
        same_bits(&again[key], &cli[key], key);
    }
    same_bits(&again["mesh"]["positions"], &mesh["positions"], "mesh");
    assert_eq!(again["mesh"]["outcome"].as_array().unwrap().len(), vertices);
}

#[test]
fn tune_refuses_tokenless_and_foreign_requests() {
    let tuner = Tuner::start(&["example"]);
    let host = tuner.host();
    let origin = format!("http://{host}");
    let session = tuner.api("/api/session");
    let wrong =
        "/api/session?token=00000000000000000000000000000000000000000000000000000000deadbeef";
    // (what, path, headers, expected status)
    type Case<'a> = (&'a str, &'a str, Vec<(&'a str, &'a str)>, u16);
    let cases: [Case; 8] = [
        ("the page needs no token", "/", vec![], 200),
        ("with the token", &session, vec![], 200),
        ("its own origin", &session, vec![("origin", &origin)], 200),
        ("no token", "/api/session", vec![], 403),
        ("a wrong token", wrong, vec![], 403),
        (
            "a rebinding page's Host",
            &session,
            vec![("host", "evil.example:80")],
            403,
        ),
        (
            "another port's Host",
            "/",
            vec![("host", "127.0.0.1:1")],
            403,
        ),
        (
            "a foreign origin",
            &session,
            vec![("origin", "http://evil.example")],
            403,
        ),
    ];
    for (what, path, headers, expected) in cases {
        let (status, body) = tuner.send("GET", path, &headers, b"");
        assert_eq!(status, expected, "{what}: {body}");
        if expected == 403 {
            let error: Value = serde_json::from_str(&body).expect("a JSON error");
            assert!(
                error["error"].as_str().unwrap().len() > 20,
                "{what}: {body}"
            );
        }
    }
    // The evaluate call without a token, too.
    let (status, _) = tuner.send("POST", "/api/evaluate", &[], b"{}");
    assert_eq!(status, 403);
    // An embedded preset without --save saves nowhere.
    let (status, error) = tuner.post("/api/save", &json!({ "config": EXAMPLE }));
    assert_eq!(status, 403, "{error}");
    assert!(
        error["error"].as_str().unwrap().contains("--save PATH"),
        "{error}"
    );
}

#[test]
fn tune_answers_bad_requests_with_json_errors_and_goes_on() {
    let tuner = Tuner::start(&["example"]);
    let error_of = |status: u16, body: &str| -> String {
        let v: Value = serde_json::from_str(body).unwrap_or_else(|e| panic!("{body}: {e}"));
        assert!(status >= 400, "{status}: {body}");
        v["error"].as_str().expect("an error message").to_string()
    };
    let evaluate = tuner.api("/api/evaluate");
    let big = vec![b' '; 2 << 20];
    let (status, body) = tuner.send("POST", &evaluate, &[], &big);
    assert_eq!(status, 413, "{body}");
    assert!(error_of(status, &body).contains("over the limit"));
    let (status, body) = tuner.send("POST", &evaluate, &[], b"{\"config\": ");
    assert_eq!(status, 400, "{body}");
    assert!(error_of(status, &body).contains("not an evaluate request"));
    // TOML that does not parse, and a config that parses but fails validation (r0 < 0).
    let (status, body) = tuner.post("/api/evaluate", &json!({ "config": "name = [" }));
    assert_eq!(status, 422, "{body}");
    assert!(
        body["error"]
            .as_str()
            .unwrap()
            .contains("presets/example.toml"),
        "{body}"
    );
    let bad = json!({
        "config": EXAMPLE,
        "edits": [{ "op": "set", "key": "parameters.r0.2", "value": -0.5 }],
    });
    let (status, body) = tuner.post("/api/evaluate", &bad);
    assert_eq!(status, 422, "{body}");
    let message = body["error"].as_str().unwrap();
    assert!(message.contains("r0"), "{message}");
    // The CLI says the same of the same text.
    let file = scratch("tune-invalid").with_extension("toml");
    std::fs::write(&file, body["config"].as_str().unwrap()).unwrap();
    let cli = peristome()
        .args(["surface", file.to_str().unwrap()])
        .output()
        .unwrap();
    let cli_message = String::from_utf8_lossy(&cli.stderr);
    let tail = message.split_once(": ").unwrap().1;
    assert!(cli_message.contains(tail), "{cli_message} vs {message}");
    let (status, body) = tuner.post(
        "/api/evaluate",
        &json!({ "config": EXAMPLE, "edits": [{ "op": "set", "key": "model", "value": 1 }] }),
    );
    assert_eq!(status, 400, "{body}");
    let (status, body) = tuner.post("/api/evaluate", &json!({ "config": EXAMPLE, "delta": -1 }));
    assert_eq!(status, 400, "{body}");
    // Still answering.
    let (status, body) = tuner.post("/api/evaluate", &json!({ "config": EXAMPLE }));
    assert_eq!(status, 200, "{body}");
    let _ = std::fs::remove_file(file);
}

#[test]
fn tune_stops_an_older_capture_for_a_newer_request() {
    let tuner = Tuner::start(&["example"]);
    std::thread::scope(|scope| {
        let slow = scope.spawn(|| {
            tuner.post(
                "/api/evaluate",
                &json!({ "config": EXAMPLE, "delta": 0.01, "capture": true }),
            )
        });
        std::thread::sleep(std::time::Duration::from_millis(300));
        let (status, body) = tuner.post("/api/evaluate", &json!({ "config": EXAMPLE }));
        assert_eq!(status, 200, "{body}");
        let (status, body) = slow.join().unwrap();
        assert_eq!(status, 409, "{body}");
        assert!(body["error"].as_str().unwrap().contains("newer"), "{body}");
    });
}

#[test]
fn tune_saves_only_its_config_and_keeps_its_comments() {
    let dir = scratch("tune-save");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("mine.toml");
    std::fs::write(&file, EXAMPLE).unwrap();
    let tuner = Tuner::start(&[file.to_str().unwrap()]);
    let (status, body) = tuner.post(
        "/api/evaluate",
        &json!({ "config": EXAMPLE, "edits": [
            { "op": "set", "key": "orientation.tilt", "value": 0.625 },
            { "op": "set", "key": "parameters.f.2", "value": 0.35 },
        ] }),
    );
    assert_eq!(status, 200, "{body}");
    let edited = body["config"].as_str().unwrap().to_string();
    // An invalid text is refused and the file stays.
    let (status, body) = tuner.post("/api/save", &json!({ "config": "name = 1" }));
    assert_eq!(status, 422, "{body}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), EXAMPLE);
    let (status, body) = tuner.post("/api/save", &json!({ "config": edited }));
    assert_eq!(status, 200, "{body}");
    assert_eq!(body["saved"], file.to_str().unwrap());
    let saved = std::fs::read_to_string(&file).unwrap();
    let expected = EXAMPLE.replace("tilt = 0.5 ", "tilt = 0.625 ").replace(
        "[0.0, 0.15, 0.30, 0.20, 0.10]",
        "[0.0, 0.15, 0.35, 0.20, 0.10]",
    );
    assert_ne!(expected, EXAMPLE);
    assert_eq!(
        saved, expected,
        "only the two numbers changed, comments kept"
    );
    // The file changed behind the tuner's back: not overwritten.
    std::fs::write(&file, format!("{saved}# edited by hand\n")).unwrap();
    let (status, body) = tuner.post("/api/save", &json!({ "config": EXAMPLE }));
    assert_eq!(status, 409, "{body}");
    assert!(std::fs::read_to_string(&file)
        .unwrap()
        .ends_with("# edited by hand\n"));
    drop(tuner);
    // A preset with --save writes only there.
    let target = dir.join("flared-mine.toml");
    let tuner = Tuner::start(&["flared", "--save", target.to_str().unwrap()]);
    let (status, body) = tuner.post("/api/save", &json!({ "config": EXAMPLE }));
    assert_eq!(status, 200, "{body}");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), EXAMPLE);
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        2,
        "nothing else written"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// SIGTERM (as Ctrl-C) ends the server with status 0 and says it is stopping the server, not
/// that trajectories are being finished or that a run was interrupted.
#[test]
fn a_signal_stops_the_server_with_success() {
    use std::io::{BufRead, BufReader, Read};
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_peristome"))
        .args(["tune", "--no-browser", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The URL line: the server is up.
    let mut url = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut url)
        .unwrap();
    assert!(url.starts_with("http://127.0.0.1:"), "{url}");
    let sent = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(status.success(), "{status:?}: {err}");
    assert!(err.contains("stopping the server"), "{err}");
    assert!(
        !err.contains("trajectories") && !err.contains("interrupted"),
        "{err}"
    );
}
