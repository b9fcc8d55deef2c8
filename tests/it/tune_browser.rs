//! `peristome tune` in a real headless Chromium (Debian's chromium and chromium-driver;
//! `scripts/browser-up.sh` installs them, `.ci/run` calls it): load the page, move a slider,
//! see the measures and the picture change, save, and check the saved file. The screenshots
//! stay in target/tmp as artefacts. Skipped (loudly) without chromedriver; fails under CI=true.

use std::net::TcpListener;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use fantoccini::{ClientBuilder, Locator};
use hyper_util::client::legacy::connect::HttpConnector;
use serde_json::json;

use crate::support::cli::scratch;
use crate::support::tune::Tuner;

const EXAMPLE: &str = include_str!("../../presets/example.toml");

/// chromedriver on a free loopback port, killed (by its handle) when dropped.
struct Driver(Child, u16);

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn chromedriver() -> Option<Driver> {
    let found = Command::new("chromedriver")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "chromedriver is not on PATH under CI=true: .ci/run installs it with \
             scripts/browser-up.sh"
        );
        eprintln!(
            "\n*** SKIPPED tune_page_in_headless_chromium: chromedriver is not on PATH. Install \
             Debian's chromium and chromium-driver with `sudo bash scripts/browser-up.sh`. ***\n"
        );
        return None;
    }
    let port = TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
        .port();
    let child = Command::new("chromedriver")
        .args([format!("--port={port}"), "--allowed-ips=127.0.0.1".into()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver starts");
    Some(Driver(child, port))
}

/// Distinct colours of a PNG screenshot, and its pixels.
fn decode(png: &[u8]) -> (usize, Vec<[u8; 3]>) {
    let image = image::load_from_memory(png).expect("a PNG").to_rgb8();
    let pixels: Vec<[u8; 3]> = image.pixels().map(|p| p.0).collect();
    let mut distinct = pixels.clone();
    distinct.sort_unstable();
    distinct.dedup();
    (distinct.len(), pixels)
}

#[test]
fn tune_page_in_headless_chromium() {
    let Some(driver) = chromedriver() else {
        return;
    };
    let dir = scratch("tune-browser");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("example.toml");
    std::fs::write(&file, EXAMPLE).unwrap();
    let tuner = Tuner::start(&[file.to_str().unwrap()]);
    let artefacts = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let shown = runtime.block_on(async {
        let mut capabilities = serde_json::Map::new();
        capabilities.insert(
            "goog:chromeOptions".into(),
            json!({ "args": [
                "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader", "--window-size=1400,900",
                "--disable-dev-shm-usage",
            ] }),
        );
        let webdriver = format!("http://127.0.0.1:{}", driver.1);
        let start = Instant::now();
        let client = loop {
            match ClientBuilder::new(HttpConnector::new())
                .capabilities(capabilities.clone())
                .connect(&webdriver)
                .await
            {
                Ok(client) => break client,
                Err(e) if start.elapsed() < Duration::from_secs(20) => {
                    let _ = e;
                    tokio::time::sleep(Duration::from_millis(200)).await;
                }
                Err(e) => panic!("no browser session from chromedriver: {e}"),
            }
        };
        // The counters the page keeps of drawn evaluations (all, and with a capture).
        let counter = |name: &'static str| {
            let client = client.clone();
            async move {
                let v = client
                    .execute(
                        &format!("return +(document.body.dataset.{name} || 0)"),
                        vec![],
                    )
                    .await
                    .expect("a script runs");
                v.as_u64().unwrap_or(0)
            }
        };
        let wait_for = |name: &'static str, above: u64| {
            let counter = &counter;
            async move {
                let start = Instant::now();
                loop {
                    let n = counter(name).await;
                    if n > above {
                        return n;
                    }
                    assert!(
                        start.elapsed() < Duration::from_secs(60),
                        "the page drew no new {name} within 60 s"
                    );
                    tokio::time::sleep(Duration::from_millis(100)).await;
                }
            }
        };
        let text_of = |id: &'static str| {
            let client = client.clone();
            async move {
                client
                    .find(Locator::Id(id))
                    .await
                    .unwrap_or_else(|e| panic!("#{id}: {e}"))
                    .text()
                    .await
                    .unwrap()
            }
        };
        let text_of_css = |css: &'static str| {
            let client = client.clone();
            async move {
                client
                    .find(Locator::Css(css))
                    .await
                    .unwrap_or_else(|e| panic!("{css}: {e}"))
                    .text()
                    .await
                    .unwrap()
            }
        };
        client.goto(&tuner.url).await.expect("the page loads");
        let captured = wait_for("captured", 0).await;
        let width_before = text_of("m-max-width").await;
        let fell_in_before = text_of("c-in").await;
        tokio::time::sleep(Duration::from_millis(300)).await;
        let before = client.screenshot().await.unwrap();
        std::fs::write(artefacts.join("tune-browser-before.png"), &before).unwrap();
        // Move the slider of f at the middle knot with the keyboard, as a person would.
        let slider = client
            .find(Locator::Css(
                r#"input[type=range][data-key="parameters.f.2"]"#,
            ))
            .await
            .expect("a slider for f at knot 2");
        slider.click().await.unwrap();
        slider.send_keys(&"\u{E014}".repeat(60)).await.unwrap();
        let shown: f64 = client
            .find(Locator::Css(
                r#"input[type=number][data-key="parameters.f.2"]"#,
            ))
            .await
            .unwrap()
            .prop("value")
            .await
            .unwrap()
            .expect("a value")
            .parse()
            .unwrap();
        assert!(shown > 0.3, "the slider moved f[2] up from 0.30: {shown}");
        wait_for("captured", captured).await;
        // The last change's capture drawn: wait until no request is under way.
        tokio::time::sleep(Duration::from_millis(1500)).await;
        let width_after = text_of("m-max-width").await;
        assert_ne!(width_before, width_after, "W2 changed with f");
        let fell_in_after = text_of("c-in").await;
        let after = client.screenshot().await.unwrap();
        let shot = artefacts.join("tune-browser.png");
        std::fs::write(&shot, &after).unwrap();
        let (colours, pixels_after) = decode(&after);
        assert!(colours > 100, "{}: only {colours} colours", shot.display());
        let (_, pixels_before) = decode(&before);
        let changed = pixels_before
            .iter()
            .zip(&pixels_after)
            .filter(|(a, b)| a != b)
            .count();
        assert!(changed > 500, "the picture changed ({changed} pixels)");
        eprintln!(
            "tune browser test: W2 {width_before} -> {width_after}, fell in {fell_in_before} -> \
             {fell_in_after}, {colours} colours, {changed} pixels changed; {}",
            shot.display()
        );
        // A value that fails validation (r0 < 0): the CLI's message beside its control, the
        // last valid surface kept; then undo.
        let r0 = client
            .find(Locator::Css(
                r#"input[type=number][data-key="parameters.r0.2"]"#,
            ))
            .await
            .expect("a number field for r0 at knot 2");
        r0.clear().await.unwrap();
        r0.send_keys("-0.5\u{E007}").await.unwrap();
        let start = Instant::now();
        let message = loop {
            let text = text_of_css(r#".row[data-key="parameters.r0.2"] .error"#).await;
            if !text.is_empty() {
                break text;
            }
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "no error shown for r0 < 0"
            );
            tokio::time::sleep(Duration::from_millis(100)).await;
        };
        assert!(
            message.contains("example.toml:") && message.contains("r0"),
            "{message}"
        );
        assert_eq!(
            text_of("m-max-width").await,
            width_after,
            "the last valid surface stays"
        );
        client
            .find(Locator::Id("undo"))
            .await
            .unwrap()
            .click()
            .await
            .unwrap();
        let start = Instant::now();
        while r0.prop("value").await.unwrap().as_deref() != Some("0.12") {
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "undo restores r0[2] = 0.12"
            );
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
        let f2_after_undo = client
            .find(Locator::Css(
                r#"input[type=number][data-key="parameters.f.2"]"#,
            ))
            .await
            .unwrap()
            .prop("value")
            .await
            .unwrap();
        assert_eq!(
            f2_after_undo.as_deref().and_then(|v| v.parse::<f64>().ok()),
            Some(shown),
            "undo went back one step only"
        );
        // Save, and read the file back.
        client
            .find(Locator::Id("save"))
            .await
            .unwrap()
            .click()
            .await
            .unwrap();
        let start = Instant::now();
        loop {
            let status = text_of("save-status").await;
            if status.starts_with("saved") {
                eprintln!("tune browser test: {status}");
                break;
            }
            assert!(
                start.elapsed() < Duration::from_secs(20) && !status.starts_with("not saved"),
                "save: {status}"
            );
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
        client.close().await.unwrap();
        shown
    });
    let saved = std::fs::read_to_string(&file).unwrap();
    let f_line = saved.lines().find(|l| l.starts_with("f ")).unwrap();
    let f2: f64 = f_line
        .split(['[', ','])
        .nth(3)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert_eq!(
        f2, shown,
        "the saved f[2] is the value the page shows: {f_line}"
    );
    for (a, b) in EXAMPLE.lines().zip(saved.lines()) {
        if !a.starts_with("f ") {
            assert_eq!(a, b, "every other line (and comment) kept");
        }
    }
    drop(tuner);
    let _ = std::fs::remove_dir_all(dir);
}
