//! `peristome tune`: a local web server with a page that reshapes a surface live (the
//! reference's Manipulate loop, with capture statistics while a slider moves). `evaluate`: the
//! computation behind `POST /api/evaluate`; `edit`: the page's edits to the config text;
//! `guard`: Host, Origin and token checks; `save`: the one file a session may write; `server`:
//! the axum routes; `assets`: the embedded page.

pub mod assets;
pub mod edit;
pub mod evaluate;
pub mod guard;
pub mod save;
pub mod server;

pub use server::{bind, serve, Session};
