//! The tuner's HTTP server (axum on tokio, bound to 127.0.0.1 only): the page and its assets,
//! and the JSON API (`GET /api/session`, `POST /api/evaluate`, `POST /api/save`), every route
//! behind [`super::guard::guard`]. A bad request gets a JSON error (`{"error": "..."}`) and
//! the server goes on; an evaluation runs on a blocking thread, and a newer one stops the
//! capture of an older one still running (the generation counter).

use std::future::Future;
use std::net::{Ipv4Addr, SocketAddr};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use serde::{Deserialize, Serialize};

use super::assets::{asset, INDEX};
use super::evaluate::{evaluate_body, EvaluateError, Reuse};
use super::guard::guard;
use super::save::{SaveError, SaveTarget};
use crate::models::{ModelInfo, MODELS};
use crate::study::control::Watch;

/// The largest request body accepted (a config is a few kilobytes).
pub const BODY_LIMIT: usize = 1 << 20;

/// What a session tunes: the config's name and text, and where it may save.
#[derive(Debug)]
pub struct Session {
    pub file: String,
    pub text: String,
    /// None: an embedded preset without `--save` (download only).
    pub save: Option<SaveTarget>,
}

/// The server's state.
#[derive(Debug)]
pub struct Inner {
    /// `127.0.0.1:PORT`, what Host must say.
    pub host: String,
    pub token: String,
    pub session: Session,
    generation: AtomicU64,
    reuse: Reuse,
}

pub type Shared = Arc<Inner>;

/// A listener on 127.0.0.1:`port` (0: a free port).
pub async fn bind(port: u16) -> anyhow::Result<tokio::net::TcpListener> {
    let address = SocketAddr::from((Ipv4Addr::LOCALHOST, port));
    tokio::net::TcpListener::bind(address)
        .await
        .map_err(|e| anyhow::anyhow!("cannot listen on {address}: {e}"))
}

/// The routes, guarded, with the body limit.
pub fn router(shared: Shared) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/assets/{*path}", get(static_asset))
        .route("/api/session", get(session))
        .route("/api/evaluate", post(evaluate))
        .route("/api/save", post(save))
        .fallback(|| async { json_error(StatusCode::NOT_FOUND, "no such page or API call") })
        .layer(DefaultBodyLimit::max(BODY_LIMIT))
        .layer(axum::middleware::from_fn_with_state(shared.clone(), guard))
        .with_state(shared)
}

/// Serves `session` on `listener` with `token` until `shutdown` completes.
pub async fn serve(
    listener: tokio::net::TcpListener,
    session: Session,
    token: String,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> anyhow::Result<()> {
    let shared = Arc::new(Inner {
        host: listener.local_addr()?.to_string(),
        token,
        session,
        generation: AtomicU64::new(0),
        reuse: Reuse::default(),
    });
    axum::serve(listener, router(shared))
        .with_graceful_shutdown(shutdown)
        .await?;
    Ok(())
}

/// `{"error": message}` with `status`.
pub fn json_error(status: StatusCode, message: &str) -> Response {
    json(status, &serde_json::json!({ "error": message }))
}

fn json(status: StatusCode, value: &impl Serialize) -> Response {
    match serde_json::to_vec(value) {
        Ok(bytes) => (
            status,
            [
                (header::CONTENT_TYPE, "application/json"),
                (header::CACHE_CONTROL, "no-store"),
            ],
            bytes,
        )
            .into_response(),
        Err(e) => (
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("cannot write the answer as JSON: {e}"),
        )
            .into_response(),
    }
}

/// The page may only load what this server serves (and images the user picks).
const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; script-src 'self' 'unsafe-inline'; \
     style-src 'self' 'unsafe-inline'; img-src 'self' blob: data:; connect-src 'self'";

async fn index() -> Response {
    (
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CONTENT_SECURITY_POLICY, CONTENT_SECURITY_POLICY),
        ],
        INDEX,
    )
        .into_response()
}

async fn static_asset(Path(path): Path<String>) -> Response {
    match asset(&path) {
        Some((kind, bytes)) => ([(header::CONTENT_TYPE, kind)], bytes).into_response(),
        None => json_error(StatusCode::NOT_FOUND, &format!("no asset `{path}`")),
    }
}

#[derive(Serialize)]
struct SessionView<'a> {
    file: &'a str,
    text: &'a str,
    /// Where a save writes; null: download only.
    save: Option<String>,
    models: Vec<ModelInfo>,
    body_limit: usize,
}

async fn session(State(shared): State<Shared>) -> Response {
    let s = &shared.session;
    json(
        StatusCode::OK,
        &SessionView {
            file: &s.file,
            text: &s.text,
            save: s.save.as_ref().map(|t| t.path.display().to_string()),
            models: MODELS.iter().map(ModelInfo::of).collect(),
            body_limit: BODY_LIMIT,
        },
    )
}

/// The body, or the JSON error for one over the limit or unreadable.
fn body_or_error(body: Result<Bytes, BytesRejection>) -> Result<Bytes, Response> {
    body.map_err(|e| {
        let status = e.status();
        let message = if status == StatusCode::PAYLOAD_TOO_LARGE {
            format!("the request body is over the limit of {BODY_LIMIT} bytes")
        } else {
            format!("cannot read the request body: {}", e.body_text())
        };
        json_error(status, &message)
    })
}

/// Stops an evaluation once a newer one has started.
struct Latest<'a> {
    generation: &'a AtomicU64,
    mine: u64,
}

impl Watch for Latest<'_> {
    fn stop(&self) -> bool {
        self.generation.load(Ordering::SeqCst) != self.mine
    }
}

async fn evaluate(State(shared): State<Shared>, body: Result<Bytes, BytesRejection>) -> Response {
    let body = match body_or_error(body) {
        Ok(body) => body,
        Err(response) => return response,
    };
    let mine = shared.generation.fetch_add(1, Ordering::SeqCst) + 1;
    let inner = shared.clone();
    let result = tokio::task::spawn_blocking(move || {
        let watch = Latest {
            generation: &inner.generation,
            mine,
        };
        evaluate_body(&body, &inner.session.file, &watch, &inner.reuse)
    })
    .await;
    match result {
        Ok(Ok(evaluation)) => json(StatusCode::OK, &evaluation),
        Ok(Err(EvaluateError::Request(message))) => json_error(StatusCode::BAD_REQUEST, &message),
        Ok(Err(EvaluateError::Config { message, config })) => json(
            StatusCode::UNPROCESSABLE_ENTITY,
            &serde_json::json!({ "error": message, "config": config }),
        ),
        Ok(Err(EvaluateError::Superseded)) => json_error(
            StatusCode::CONFLICT,
            "stopped: a newer evaluate request came in",
        ),
        Err(e) => json_error(
            StatusCode::INTERNAL_SERVER_ERROR,
            &format!("the evaluation failed (a bug; the server goes on): {e}"),
        ),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SaveRequest {
    config: String,
}

async fn save(State(shared): State<Shared>, body: Result<Bytes, BytesRejection>) -> Response {
    let body = match body_or_error(body) {
        Ok(body) => body,
        Err(response) => return response,
    };
    let request: SaveRequest = match serde_json::from_slice(&body) {
        Ok(r) => r,
        Err(e) => {
            return json_error(
                StatusCode::BAD_REQUEST,
                &format!("the body is not a save request ({{\"config\": \"<TOML>\"}}): {e}"),
            )
        }
    };
    let inner = shared.clone();
    let result = tokio::task::spawn_blocking(move || {
        let Some(target) = &inner.session.save else {
            return Err((
                StatusCode::FORBIDDEN,
                format!(
                    "{} is an embedded preset: this session saves nowhere (download the TOML, \
                     or restart with `peristome tune {} --save PATH`)",
                    inner.session.file, inner.session.file
                ),
            ));
        };
        target
            .save(&request.config)
            .map(|()| target.path.display().to_string())
            .map_err(|e| match e {
                SaveError::Invalid(m) => (StatusCode::UNPROCESSABLE_ENTITY, m),
                SaveError::Changed(m) => (StatusCode::CONFLICT, m),
                SaveError::Io(m) => (StatusCode::INTERNAL_SERVER_ERROR, m),
            })
    })
    .await;
    match result {
        Ok(Ok(path)) => json(StatusCode::OK, &serde_json::json!({ "saved": path })),
        Ok(Err((status, message))) => json_error(status, &message),
        Err(e) => json_error(
            StatusCode::INTERNAL_SERVER_ERROR,
            &format!("the save failed (a bug; the server goes on): {e}"),
        ),
    }
}
