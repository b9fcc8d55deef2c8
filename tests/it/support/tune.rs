//! A `peristome tune` server for tests: the built binary on port 0, its URL read from the first
//! line it prints, stopped (by its own process handle) when dropped; and a small HTTP client.

use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use http_body_util::{BodyExt, Full};
use hyper::body::Bytes;
use hyper_util::client::legacy::Client;
use hyper_util::rt::TokioExecutor;

/// A running tuner.
pub struct Tuner {
    child: Child,
    pub address: SocketAddr,
    pub token: String,
    pub url: String,
}

impl Tuner {
    /// `peristome tune ARGS --no-browser --port 0`, once it has printed its URL.
    pub fn start(args: &[&str]) -> Tuner {
        let mut child = Command::new(env!("CARGO_BIN_EXE_peristome"))
            .arg("tune")
            .args(args)
            .args(["--no-browser", "--port", "0"])
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("the peristome binary runs");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("piped"))
            .read_line(&mut line)
            .expect("a first line");
        let url = line.trim().to_string();
        let rest = url
            .strip_prefix("http://127.0.0.1:")
            .unwrap_or_else(|| panic!("the first line is not a loopback URL: `{url}`"));
        let (port, token) = rest
            .split_once("/?token=")
            .unwrap_or_else(|| panic!("no token in `{url}`"));
        assert_eq!(token.len(), 64, "a 256-bit token in hex: `{url}`");
        Tuner {
            address: SocketAddr::from(([127, 0, 0, 1], port.parse().expect("a port"))),
            token: token.to_string(),
            url,
            child,
        }
    }

    /// `path?token=TOKEN` on this server.
    pub fn api(&self, path: &str) -> String {
        format!("{path}?token={}", self.token)
    }

    /// The server's own Host.
    pub fn host(&self) -> String {
        self.address.to_string()
    }

    /// A request with the right Host; `headers` may override it.
    pub fn send(
        &self,
        method: &str,
        path_and_query: &str,
        headers: &[(&str, &str)],
        body: &[u8],
    ) -> (u16, String) {
        let host = self.host();
        let mut all = vec![("host", host.as_str())];
        all.retain(|(k, _)| !headers.iter().any(|(h, _)| h.eq_ignore_ascii_case(k)));
        all.extend_from_slice(headers);
        send(self.address, method, path_and_query, &all, body)
    }

    /// POST of a JSON body with the token; status and parsed JSON answer.
    pub fn post(&self, path: &str, body: &serde_json::Value) -> (u16, serde_json::Value) {
        let (status, text) = self.send(
            "POST",
            &self.api(path),
            &[("content-type", "application/json")],
            body.to_string().as_bytes(),
        );
        let json = serde_json::from_str(&text)
            .unwrap_or_else(|e| panic!("{path} answered {status} with non-JSON `{text}`: {e}"));
        (status, json)
    }
}

impl Drop for Tuner {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One HTTP/1.1 request to `address` with exactly `headers`; status and body text.
pub fn send(
    address: SocketAddr,
    method: &str,
    path_and_query: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> (u16, String) {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a runtime");
    runtime.block_on(async {
        let client: Client<_, Full<Bytes>> = Client::builder(TokioExecutor::new())
            .set_host(false)
            .build_http();
        let mut request = hyper::Request::builder()
            .method(method)
            .uri(format!("http://{address}{path_and_query}"));
        for (k, v) in headers {
            request = request.header(*k, *v);
        }
        let request = request
            .body(Full::new(Bytes::copy_from_slice(body)))
            .expect("a request");
        let response = tokio::time::timeout(Duration::from_secs(120), client.request(request))
            .await
            .expect("an answer within 120 s")
            .expect("the server answers");
        let status = response.status().as_u16();
        let bytes = response
            .into_body()
            .collect()
            .await
            .expect("a body")
            .to_bytes();
        (status, String::from_utf8_lossy(&bytes).into_owned())
    })
}
