//! docs/outputs.md stays honest: every key each command prints with `--json` and every column
//! it writes is listed in the document's table for it, and every key listed there is printed or
//! written (one run of each command, at small settings).

use std::collections::BTreeSet;
use std::path::Path;

use crate::support;

use support::cli::{json_of, peristome, scratch};

/// The keys of the table under the `### ` heading that contains `tag`, in the document's order.
fn documented(doc: &str, tag: &str) -> Vec<String> {
    let mut lines = doc
        .lines()
        .skip_while(|l| !(l.starts_with("### ") && l.contains(tag)));
    assert!(
        lines.next().is_some(),
        "docs/outputs.md has no `### ...{tag}...` heading"
    );
    lines
        .take_while(|l| !l.starts_with('#'))
        .filter_map(|l| l.strip_prefix("| `"))
        .map(|l| l.split('`').next().unwrap().to_string())
        .collect()
}

/// Every key of a JSON value as a path: `a.b` for nested objects, `a[].b` inside arrays of
/// objects; a top-level array of objects gives its elements' keys.
fn json_keys(value: &serde_json::Value, prefix: &str, out: &mut BTreeSet<String>) {
    match value {
        serde_json::Value::Object(map) => {
            for (key, v) in map {
                let path = format!("{prefix}{key}");
                match v {
                    serde_json::Value::Object(_) => json_keys(v, &format!("{path}."), out),
                    serde_json::Value::Array(items) if items.iter().any(|i| i.is_object()) => {
                        for item in items {
                            json_keys(item, &format!("{path}[]."), out);
                        }
                    }
                    _ => {
                        out.insert(path);
                    }
                }
            }
        }
        serde_json::Value::Array(items) => {
            for item in items {
                json_keys(item, prefix, out);
            }
        }
        _ => panic!("not an object or an array of objects: {value}"),
    }
}

fn csv_header(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect()
}

fn assert_same(tag: &str, documented: &[String], found: &BTreeSet<String>) {
    let listed: BTreeSet<String> = documented.iter().cloned().collect();
    let missing: Vec<&String> = found.difference(&listed).collect();
    let extra: Vec<&String> = listed.difference(found).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "docs/outputs.md, {tag}: not documented {missing:?}; documented but not in the output {extra:?}"
    );
}

#[test]
fn outputs_md_lists_exactly_the_keys_and_columns_of_every_command() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/outputs.md")).unwrap();
    let dir = scratch("outputs-md");
    let d = |name: &str| dir.join(name).display().to_string();
    let mut checked = Vec::new();
    let mut json = |tag: &'static str, args: &[&str]| {
        let value = json_of(&peristome().args(args).output().unwrap());
        let mut keys = BTreeSet::new();
        json_keys(&value, "", &mut keys);
        assert_same(tag, &documented(&doc, tag), &keys);
        checked.push(tag);
    };
    let sweep = d("sweep");
    json(
        "capture.json",
        &[
            "capture",
            "--delta",
            "0.3",
            "--json",
            "--out",
            &d("capture"),
        ],
    );
    json("surface --json", &["surface", "--grid", "5", "3", "--json"]);
    json(
        "stability --json",
        &[
            "stability",
            "--mu",
            "0.3",
            "--grid",
            "5",
            "3",
            "--json",
            "--out",
            &d("stability"),
        ],
    );
    json(
        "trajectory --json",
        &[
            "trajectory",
            "--s",
            "0.4",
            "--theta",
            "1",
            "--json",
            "--out",
            &d("trajectory"),
        ],
    );
    json(
        "probe.json",
        &["probe", "--s", "1.2", "--theta", "0.5", "--json"],
    );
    json("verify.json", &["verify", "--points", "3", "--json"]);
    let flaring = [
        "sweep", "--param", "flaring", "--from", "0", "--to", "1", "--steps", "2",
    ];
    json(
        "sweep.json, sweep.csv",
        &[&flaring[..], &["--delta", "0.3", "--json", "--out", &sweep]].concat(),
    );
    json(
        "energy.json",
        &["energy", "--sweep", &sweep, "--json", "--out", &d("energy")],
    );
    json(
        "ribs.json",
        &[
            "ribs",
            "--to",
            "0.01",
            "--steps",
            "2",
            "--delta",
            "0.3",
            "--json",
            "--out",
            &d("ribs"),
        ],
    );
    json("prey --json", &["prey", "--json", "--out", &d("prey")]);
    json(
        "fit --json",
        &["fit", "example", "--target", "W2/W1=2", "--json"],
    );
    json(
        "reproduce --json",
        &[
            "reproduce",
            "--flaring-steps",
            "2",
            "--ribs-steps",
            "2",
            "--delta",
            "0.3",
            "--json",
            "--out",
            &d("reproduce"),
        ],
    );
    json("models --json", &["models", "--json"]);
    // The files' columns, in the document's order.
    for (tag, file) in [
        ("capture.csv", "capture/capture.csv"),
        ("stability.csv", "stability/stability.csv"),
        ("trajectory.csv", "trajectory/trajectory.csv"),
        ("sweep.json, sweep.csv", "sweep/sweep.csv"),
        ("energy.csv", "energy/energy.csv"),
        ("ribs.csv", "ribs/ribs.csv"),
        ("prey-theta-c.csv", "prey/prey-theta-c.csv"),
        ("prey-efficiency.csv", "prey/prey-efficiency.csv"),
        ("prey-gain.csv", "prey/prey-gain.csv"),
    ] {
        assert_eq!(
            documented(&doc, tag),
            csv_header(&dir.join(file)),
            "docs/outputs.md, {tag}"
        );
        checked.push(tag);
    }
    // The file a --json prints is the file --out writes.
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("capture/capture.json")).unwrap())
            .unwrap();
    let mut keys = BTreeSet::new();
    json_keys(&written, "", &mut keys);
    assert_same(
        "capture.json (the file)",
        &documented(&doc, "capture.json"),
        &keys,
    );
    // No table in the document goes unchecked.
    for heading in doc.lines().filter(|l| l.starts_with("### ")) {
        let has_table = !documented(&doc, &heading[4..]).is_empty();
        assert!(
            !has_table || checked.iter().any(|tag| heading.contains(tag)),
            "docs/outputs.md: `{heading}` has a table no test checks"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
