//! README.md's examples and the `--help` examples run as tests, so that neither can drift.
//!
//! A fenced block of README.md whose first line is `$ peristome ...` is a command and its
//! output: the command runs (with the binary cargo built, from a scratch folder that sees the
//! repository's `presets/` and `models/`) and every following line of the block must equal a
//! line it printed (stdout, then stderr), in order, to the digits shown. A line that ends in
//! ` (varies)` is a timing or a thread count: its words must match, its numbers may differ.
//! The `Examples:` of every command's `--help` run likewise and must succeed. A line or
//! example needing a cluster or a browser would be skipped loudly; none does today.

use std::path::{Path, PathBuf};

use crate::support;

use support::cli::scratch;

const REPOSITORY: &str = env!("CARGO_MANIFEST_DIR");

/// A line's marker for numbers that differ from run to run.
const VARIES: &str = " (varies)";

/// A scratch folder to run examples in, with the repository's presets and models beside them
/// and the files the `--help` examples name (`my.toml`, `my.model`, `seeds.csv`).
fn workdir(name: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    for folder in ["presets", "models"] {
        std::os::unix::fs::symlink(Path::new(REPOSITORY).join(folder), dir.join(folder)).unwrap();
    }
    std::fs::copy(
        Path::new(REPOSITORY).join("presets/example.toml"),
        dir.join("my.toml"),
    )
    .unwrap();
    std::fs::copy(
        Path::new(REPOSITORY).join("models/torus.model"),
        dir.join("my.model"),
    )
    .unwrap();
    std::fs::write(
        dir.join("seeds.csv"),
        "s,theta\n0.5,0.0\n1.0,1.0\n1.5,0.2\n",
    )
    .unwrap();
    dir
}

/// Runs one `peristome ...` command line in `dir`; returns its exit code and its stdout then
/// stderr, as lines.
fn run(line: &str, dir: &Path) -> (Option<i32>, Vec<String>) {
    let words = shlex::split(line).unwrap_or_else(|| panic!("cannot split `{line}`"));
    assert_eq!(words[0], "peristome", "`{line}` does not run peristome");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_peristome"))
        .args(&words[1..])
        .current_dir(dir)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (
        out.status.code(),
        text.lines().map(str::to_string).collect(),
    )
}

/// A `peristome tune` example, which serves until stopped: started without opening a browser
/// and on a free port (so that a busy 8080 cannot fail it), it must print the page's URL as its
/// first line; then it is stopped.
fn serve_once(line: &str, dir: &Path) -> Result<(), String> {
    use std::io::BufRead;
    let mut words = shlex::split(line).unwrap_or_else(|| panic!("cannot split `{line}`"));
    if let Some(at) = words.iter().position(|w| w == "--port") {
        words[at + 1] = "0".to_string();
    }
    if !words.iter().any(|w| w == "--no-browser") {
        words.push("--no-browser".to_string());
    }
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_peristome"))
        .args(&words[1..])
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut first = String::new();
    let read = std::io::BufReader::new(child.stdout.take().unwrap()).read_line(&mut first);
    let _ = child.kill();
    let _ = child.wait();
    match read {
        Ok(_) if first.starts_with("http://127.0.0.1:") && first.contains("/?token=") => Ok(()),
        _ => Err(format!(
            "`{line}` printed {first:?} first, not the page's URL"
        )),
    }
}

/// Digits masked, for lines whose numbers vary.
fn words_of(line: &str) -> String {
    let mut out = String::new();
    for c in line.chars() {
        if c.is_ascii_digit() || c == '.' {
            if !out.ends_with('#') {
                out.push('#');
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// Whether `shown` (a README line) stands for `printed`.
fn matches(shown: &str, printed: &str) -> bool {
    match shown.strip_suffix(VARIES) {
        Some(shown) => words_of(shown) == words_of(printed),
        None => shown == printed,
    }
}

/// The README's command blocks: (line number, command, shown output).
fn readme_blocks() -> Vec<(usize, String, Vec<String>)> {
    let text = std::fs::read_to_string(Path::new(REPOSITORY).join("README.md")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let fence = lines[i].trim_start();
        if fence.starts_with("```") {
            let indent = lines[i].len() - fence.len();
            let end = (i + 1..lines.len())
                .find(|&j| lines[j].trim_start().starts_with("```"))
                .expect("an unclosed fence in README.md");
            let body: Vec<String> = lines[i + 1..end]
                .iter()
                .map(|l| l.get(indent..).unwrap_or("").to_string())
                .collect();
            if let Some(command) = body.first().and_then(|l| l.strip_prefix("$ ")) {
                blocks.push((i + 2, command.to_string(), body[1..].to_vec()));
            }
            i = end;
        }
        i += 1;
    }
    blocks
}

#[test]
fn every_readme_example_prints_what_readme_shows() {
    let blocks = readme_blocks();
    assert!(
        blocks.len() >= 10,
        "README.md has only {} command blocks",
        blocks.len()
    );
    let dir = workdir("readme");
    let mut failures = Vec::new();
    for (line, command, shown) in &blocks {
        let (code, printed) = run(command, &dir);
        // A block that shows an error line is one that fails on purpose.
        let expect_failure = shown.iter().any(|l| l.starts_with("error: "));
        if expect_failure == (code == Some(0)) {
            failures.push(format!(
                "README.md:{line}: `{command}` exited with {code:?}\n{}",
                printed.join("\n")
            ));
            continue;
        }
        let mut next = printed.iter();
        for s in shown {
            if !next.any(|p| matches(s, p)) {
                failures.push(format!(
                    "README.md:{line}: `{command}` did not print\n  {s}\nit printed:\n{}",
                    printed.join("\n")
                ));
                break;
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The example command lines of one `--help` text: `peristome ...` lines after `Examples:`,
/// `\` continuations joined, `# comments` dropped, `&&` chains split in order.
fn help_examples(help: &str) -> Vec<String> {
    let mut lines = help.lines().skip_while(|l| l.trim() != "Examples:").skip(1);
    let mut examples = Vec::new();
    let mut current = String::new();
    for line in lines.by_ref() {
        let line = line.trim();
        if current.is_empty() && !line.starts_with("peristome ") {
            break;
        }
        let line = match line.find(" # ") {
            Some(at) if !line[..at].contains('"') || line[..at].matches('"').count() % 2 == 0 => {
                &line[..at]
            }
            _ => line,
        };
        match line.trim_end().strip_suffix('\\') {
            Some(start) => current.push_str(start),
            None => {
                current.push_str(line);
                examples.extend(current.split("&&").map(|c| c.trim().to_string()));
                current.clear();
            }
        }
    }
    examples
}

#[test]
fn every_help_example_runs() {
    let dir = workdir("help-examples");
    let (_, top) = run("peristome --help", &dir);
    let commands: Vec<String> = top
        .iter()
        .skip_while(|l| l.trim() != "Commands:")
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        // Commands at two spaces; a wrapped description is indented further.
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect();
    assert!(commands.len() >= 15, "{commands:?}");
    let mut failures = Vec::new();
    let mut count = 0;
    for command in &commands {
        let (_, help) = run(&format!("peristome {command} --help"), &dir);
        let examples = help_examples(&help.join("\n"));
        if examples.is_empty() {
            failures.push(format!("`peristome {command} --help` shows no examples"));
        }
        for example in examples {
            count += 1;
            if command == "tune" {
                if let Err(e) = serve_once(&example, &dir) {
                    failures.push(e);
                }
                continue;
            }
            let (code, printed) = run(&example, &dir);
            if code != Some(0) {
                failures.push(format!(
                    "`{example}` exited with {code:?}:\n{}",
                    printed.join("\n")
                ));
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(count >= 30, "only {count} examples found");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
