//! Who may talk to the tuner: requests must name the loopback address it serves in `Host` (and
//! in `Origin`, when a browser sends one), so a DNS-rebinding page gets 403; every `/api/` call
//! must carry the session's token (`?token=`), which only the printed URL holds.

use axum::extract::{Request, State};
use axum::http::{header, StatusCode};
use axum::middleware::Next;
use axum::response::Response;

use super::server::{json_error, Shared};

/// A fresh token: 32 bytes from the operating system's generator, as hex.
pub fn new_token() -> anyhow::Result<String> {
    let mut bytes = [0u8; 32];
    getrandom::fill(&mut bytes).map_err(|e| anyhow::anyhow!("no random token: {e}"))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// Equal without an early exit, so the time taken says nothing of where a guess goes wrong
/// (a few lines; no crate needed).
fn same(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// The `token` of a query string.
fn token_of(query: Option<&str>) -> Option<&str> {
    query?
        .split('&')
        .find_map(|pair| pair.strip_prefix("token="))
}

/// Middleware: 403 with a JSON error unless Host, Origin and (for `/api/`) the token are right.
pub async fn guard(State(shared): State<Shared>, request: Request, next: Next) -> Response {
    let headers = request.headers();
    let host = headers.get(header::HOST).and_then(|h| h.to_str().ok());
    if host != Some(shared.host.as_str()) {
        return json_error(
            StatusCode::FORBIDDEN,
            &format!(
                "the Host header must be {} (this server answers only its loopback address), \
                 got {}",
                shared.host,
                host.map_or("none".to_string(), |h| format!("`{h}`"))
            ),
        );
    }
    if let Some(origin) = headers.get(header::ORIGIN) {
        let expected = format!("http://{}", shared.host);
        if origin.to_str().ok() != Some(expected.as_str()) {
            return json_error(
                StatusCode::FORBIDDEN,
                &format!(
                    "requests from other pages are refused: the Origin must be {expected}, got \
                     `{}`",
                    String::from_utf8_lossy(origin.as_bytes())
                ),
            );
        }
    }
    if request.uri().path().starts_with("/api/") {
        let token = token_of(request.uri().query());
        if !token.is_some_and(|t| same(t.as_bytes(), shared.token.as_bytes())) {
            return json_error(
                StatusCode::FORBIDDEN,
                if token.is_none() {
                    "this API needs the token of the URL that `peristome tune` printed \
                     (?token=...)"
                } else {
                    "wrong token: use the URL that `peristome tune` printed"
                },
            );
        }
    }
    next.run(request).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_are_64_hex_digits_and_differ() {
        let (a, b) = (new_token().unwrap(), new_token().unwrap());
        assert_eq!(a.len(), 64);
        assert!(a.bytes().all(|c| c.is_ascii_hexdigit()));
        assert_ne!(a, b);
    }

    #[test]
    fn token_comparison_and_query() {
        assert!(same(b"abc", b"abc"));
        assert!(!same(b"abc", b"abd"));
        assert!(!same(b"abc", b"abcd"));
        assert_eq!(token_of(Some("x=1&token=ff&y=2")), Some("ff"));
        assert_eq!(token_of(Some("tokens=ff")), None);
        assert_eq!(token_of(None), None);
    }
}
